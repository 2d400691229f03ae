//! Guaranteed (inscribed) actuator tolerances (MODEL.md §11): the largest
//! actuator error box whose first-order image stays inside a pose spec.
//!
//! The image of the box |δq_j| ≤ e_j under the 6×3 ∂pose/∂q is a zonotope
//! whose extent along pose component k is Σ_j |J_kj| e_j, so the box
//! guarantees the spec (half-widths t_k on the components k ∈ K) to first
//! order iff that sum is at most t_k for every k ∈ K. With e = s·w the
//! largest scale is s* = min_k t_k / Σ_j |J_kj| w_j.
//!
//! The paper's inverse index (Algorithm 2, [`inverse_sensitivity`]) is the
//! bounding box of J⁻¹(pose box) instead: it holds actuator errors whose
//! image leaves the pose box, so it is no guarantee.
//!
//! [`inverse_sensitivity`]: super::sensitivity::inverse_sensitivity

use nalgebra::Vector3;

use super::error::Error;
use super::jacobian::Matrix6x3;
use super::pose::PoseVar;
use super::sensitivity::box_max;

/// Half-widths t_k on any non-empty subset of the six pose components
/// (x, y, z in m; α, β, γ in rad, the Euler angles of [`Pose`]).
///
/// [`Pose`]: super::pose::Pose
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSpec {
    half_widths: [Option<f64>; 6],
}

impl PoseSpec {
    /// The spec with `half_widths[k]` on component k (pose-vector order;
    /// `None`: not constrained).
    ///
    /// # Errors
    /// [`Error::InvalidSpec`] when no component is constrained, or a
    /// half-width is not finite and positive.
    pub fn new(half_widths: [Option<f64>; 6]) -> Result<PoseSpec, Error> {
        for (v, t) in PoseVar::ALL.iter().zip(half_widths) {
            if let Some(t) = t {
                if !(t.is_finite() && t > 0.0) {
                    return Err(Error::InvalidSpec {
                        component: v.name(),
                        reason: format!("a half-width must be finite and positive, got {t}"),
                    });
                }
            }
        }
        if half_widths.iter().all(Option::is_none) {
            return Err(Error::InvalidSpec {
                component: "any",
                reason: "constrain at least one pose component".into(),
            });
        }
        Ok(PoseSpec { half_widths })
    }

    /// The half-width on `v`, if constrained.
    pub fn get(&self, v: PoseVar) -> Option<f64> {
        self.half_widths[v.index()]
    }

    /// The constrained components and their half-widths, in pose order.
    pub fn constrained(&self) -> impl Iterator<Item = (PoseVar, f64)> + '_ {
        PoseVar::ALL.into_iter().filter_map(|v| self.get(v).map(|t| (v, t)))
    }
}

/// What a guaranteed tolerance is asked for: the pose spec and the actuator
/// weights w (finite, > 0: the relative sizes of the actuator box s·w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guarantee {
    /// The pose spec.
    pub spec: PoseSpec,
    /// Actuator weights w.
    pub weights: Vector3<f64>,
}

impl Guarantee {
    /// [`inscribed`] for this spec and these weights at the 6×3 ∂pose/∂q `p`.
    pub fn at(&self, p: &Matrix6x3) -> Inscribed {
        inscribed(p, &self.spec, &self.weights)
    }
}

/// How the first-order errors of several sources add up in one pose
/// component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stack {
    /// Worst case: Σ |∂pose_k/∂source| · tolerance.
    WorstCase,
    /// Statistical: [`STATISTICAL_COVERAGE`] σ_k, with σ_k² = Σ
    /// (|∂pose_k/∂source| · σ_source)² for independent sources uniform in
    /// their boxes, σ = tolerance · [`UNIFORM_SIGMA_PER_TOLERANCE`].
    Statistical,
}

/// σ of an error uniform in [−t, t], per unit t: 1/√3.
pub const UNIFORM_SIGMA_PER_TOLERANCE: f64 = 0.577_350_269_189_625_8;
/// The statistical error bound in σ: 3σ (about 99.7 % of a normal error,
/// the sum of many independent sources tends to one).
pub const STATISTICAL_COVERAGE: f64 = 3.0;

/// The guaranteed actuator tolerance at one pose, or more generally the
/// largest scale s of the free error sources' tolerances under which the
/// spec holds to first order ([`fit_scale`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inscribed {
    /// s*: the box s*·w guarantees the spec to first order. `+∞` when no
    /// constrained component moves with the free sources (to first order);
    /// 0 when the fixed sources alone break the spec.
    pub scale: f64,
    /// The component whose bound s* reaches (`None` when s* is infinite).
    pub binding: Option<PoseVar>,
    /// Per pose component, the linear extent Σ_j |J_kj| w_j per unit scale
    /// (m or rad per unit of s), constrained or not; for
    /// [`Stack::Statistical`] the sum of the squares instead.
    pub per_scale: [f64; 6],
    /// Per pose component, the extent of the fixed sources (0 without; for
    /// [`Stack::Statistical`] the sum of the squares).
    pub fixed: [f64; 6],
    /// How the extents add.
    pub stack: Stack,
}

impl Inscribed {
    /// The guaranteed box s*·w (`None` when s* is infinite).
    pub fn box_for(&self, weights: &Vector3<f64>) -> Option<Vector3<f64>> {
        self.scale.is_finite().then(|| weights * self.scale)
    }

    /// The first-order error bound of component `v` at scale `s`: fixed +
    /// s · per-scale (worst case), or [`STATISTICAL_COVERAGE`] σ.
    pub fn extent(&self, v: PoseVar, s: f64) -> f64 {
        let (f, p) = (self.fixed[v.index()], self.per_scale[v.index()]);
        match self.stack {
            Stack::WorstCase => f + p * s,
            Stack::Statistical => STATISTICAL_COVERAGE * UNIFORM_SIGMA_PER_TOLERANCE * (f + p * s * s).sqrt(),
        }
    }
}

/// The largest scale s ≥ 0 with [`Inscribed::extent`] ≤ t_k for every
/// constrained k, and the component that binds (ties go to the first in
/// pose order). Worst case: s_k = (t_k − fixed_k) / per_scale_k.
/// Statistical, with σ_k = [`UNIFORM_SIGMA_PER_TOLERANCE`] √(fixed_k +
/// s² per_scale_k) and the bound [`STATISTICAL_COVERAGE`] σ_k:
/// s_k = √((t_k / (coverage · σ per tolerance))² − fixed_k) / √per_scale_k.
/// 0 where the fixed part alone exceeds t_k. The one home of "the largest
/// uniform scale that fits the spec".
pub fn fit_scale(fixed: &[f64; 6], per_scale: &[f64; 6], spec: &PoseSpec, stack: Stack) -> Inscribed {
    let mut out = Inscribed { scale: f64::INFINITY, binding: None, per_scale: *per_scale, fixed: *fixed, stack };
    for (v, t) in spec.constrained() {
        let s = component_scale(fixed[v.index()], per_scale[v.index()], t, stack);
        if s < out.scale {
            out.scale = s;
            out.binding = Some(v);
        }
    }
    out
}

/// The largest scale s ≥ 0 at which one component's bound under `stack`
/// (fixed extent `fixed`, `per_scale` per unit scale, as in
/// [`fit_scale`]) stays within `t`: +∞ when it does not grow with s
/// (the budget's sums hold no rounding of a zero sensitivity:
/// `budget::ROUNDING_FRACTION`), 0 when the fixed part alone exceeds `t`.
fn component_scale(fixed: f64, per_scale: f64, t: f64, stack: Stack) -> f64 {
    let room = component_limit(t, stack) - fixed;
    if per_scale <= 0.0 {
        return if room >= 0.0 { f64::INFINITY } else { 0.0 };
    }
    let s = match stack {
        Stack::WorstCase => room / per_scale,
        Stack::Statistical => (room / per_scale).sqrt(),
    };
    if s.is_nan() || s < 0.0 {
        0.0
    } else {
        s
    }
}

/// What the fixed extent of one component may reach under `stack` at the
/// half-width `t`: `t` itself (worst case) or the square of σ's limit,
/// (t / (coverage · σ per tolerance))² (statistical: `fixed` holds sums of
/// squares).
fn component_limit(t: f64, stack: Stack) -> f64 {
    match stack {
        Stack::WorstCase => t,
        Stack::Statistical => (t / (STATISTICAL_COVERAGE * UNIFORM_SIGMA_PER_TOLERANCE)).powi(2),
    }
}

/// The largest scale s ≥ 0 at which the statistical bound capped at the
/// worst case ([`statistical_bound`](super::budget::statistical_bound):
/// the smaller of 3σ and the worst case) stays within t_k for every
/// constrained k, from the worst case's extents (`worst`: fixed, per unit
/// scale) and the squares' (`squares`). Each of the two bounds grows with
/// s, so component k fits up to the larger of its two scales; s is the
/// smallest of those over the components. The answer is the [`Inscribed`]
/// of the stack that governs the binding component, with s and that
/// binding component (ties go to the first in pose order): its `extent`
/// is the capped bound for the binding component only (t there at s).
/// `+∞` and no binding component when no constrained component's capped
/// bound grows with the scale.
pub fn fit_scale_capped(worst: [&[f64; 6]; 2], squares: [&[f64; 6]; 2], spec: &PoseSpec) -> Inscribed {
    let mut out = Inscribed {
        scale: f64::INFINITY,
        binding: None,
        per_scale: *worst[1],
        fixed: *worst[0],
        stack: Stack::WorstCase,
    };
    for (v, t) in spec.constrained() {
        let k = v.index();
        let w = component_scale(worst[0][k], worst[1][k], t, Stack::WorstCase);
        let q = component_scale(squares[0][k], squares[1][k], t, Stack::Statistical);
        let (s, stack) = if q > w { (q, Stack::Statistical) } else { (w, Stack::WorstCase) };
        if s < out.scale {
            let (fixed, per_scale) = match stack {
                Stack::WorstCase => (*worst[0], *worst[1]),
                Stack::Statistical => (*squares[0], *squares[1]),
            };
            out = Inscribed { scale: s, binding: Some(v), per_scale, fixed, stack };
        }
    }
    out
}

/// The extent per unit scale of every pose component over the box
/// |δq_j| ≤ w_j: Σ_j |J_kj| w_j (the zonotope's half-width along k).
pub fn zonotope_extent(p: &Matrix6x3, weights: &Vector3<f64>) -> [f64; 6] {
    box_max(p, weights).into()
}

/// s* = min over the constrained k of t_k / Σ_j |J_kj| w_j, with its
/// binding component, for the 6×3 ∂pose/∂q `p` (Euler-rate rows for the
/// angles, [`pose_jacobian`](super::jacobian::pose_jacobian)) and
/// actuator weights `weights` (> 0, relative sizes of the actuator box).
/// Ties go to the first component in pose order.
pub fn inscribed(p: &Matrix6x3, spec: &PoseSpec, weights: &Vector3<f64>) -> Inscribed {
    fit_scale(&[0.0; 6], &zonotope_extent(p, weights), spec, Stack::WorstCase)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(t: [Option<f64>; 6]) -> PoseSpec {
        PoseSpec::new(t).unwrap()
    }

    #[test]
    fn a_capped_scale_that_nothing_bounds_has_no_binding_component() {
        // x moved by fixed sources only: worst case 12 > the spec 10 (its
        // own scale 0), 3σ = 3 √(12/3) = 6 < 10, so the capped bound (6)
        // never reaches the spec: no scale binds.
        let spec = spec([Some(10.0), None, None, None, None, None]);
        let fixed = [12.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let (worst, squares) = ([&fixed, &[0.0; 6]], [&fixed, &[0.0; 6]]);
        assert_eq!(fit_scale(worst[0], worst[1], &spec, Stack::WorstCase).binding, Some(PoseVar::X));
        let s = fit_scale_capped(worst, squares, &spec);
        assert_eq!((s.scale, s.binding), (f64::INFINITY, None));
    }

    #[test]
    fn a_component_at_its_spec_that_nothing_grows_fits_every_scale() {
        // Worst case: fixed 10 = t, nothing per scale: 10 ≤ 10 at every s.
        // Any extent per scale is a dependence: with fixed 5 and 10⁻⁸ per
        // scale, s = (10 − 5) / 10⁻⁸ = 5·10⁸.
        let spec = spec([Some(10.0), None, None, None, None, None]);
        let at = |fixed: f64, per: f64| {
            fit_scale(&[fixed, 0.0, 0.0, 0.0, 0.0, 0.0], &[per, 0.0, 0.0, 0.0, 0.0, 0.0], &spec, Stack::WorstCase)
        };
        let s = at(10.0, 0.0);
        assert_eq!((s.scale, s.binding), (f64::INFINITY, None));
        let s = at(5.0, 1e-8);
        assert!((s.scale - 5e8).abs() < 1e-6 * 5e8, "{}", s.scale);
        assert_eq!(s.binding, Some(PoseVar::X));
        assert_eq!(at(10.5, 0.0).scale, 0.0);
    }

    #[test]
    fn diagonal_by_hand() {
        // δx = 2 δq1, δy = 0.5 δq2, δz = δq3 (the other rows zero); spec
        // t = (1, 1, 3) on x, y, z, weights 1: s* = min(1/2, 1/0.5, 3/1) =
        // 0.5, bound by x.
        let mut p = Matrix6x3::zeros();
        p[(0, 0)] = 2.0;
        p[(1, 1)] = -0.5;
        p[(2, 2)] = 1.0;
        let s = inscribed(&p, &spec([Some(1.0), Some(1.0), Some(3.0), None, None, None]), &Vector3::repeat(1.0));
        assert_eq!(s.scale, 0.5);
        assert_eq!(s.binding, Some(PoseVar::X));
        // Weights (1, 10, 1): y's extent is 5 per unit scale: s* = 1/5, y.
        let s =
            inscribed(&p, &spec([Some(1.0), Some(1.0), Some(3.0), None, None, None]), &Vector3::new(1.0, 10.0, 1.0));
        assert!((s.scale - 0.2).abs() < 1e-15);
        assert_eq!(s.binding, Some(PoseVar::Y));
        assert_eq!(s.box_for(&Vector3::new(1.0, 10.0, 1.0)), Some(Vector3::new(0.2, 2.0, 0.2)));
    }

    #[test]
    fn two_coupled_by_hand() {
        // δx = δq1 − 2 δq2, δz = 3 δq1 + δq2 + δq3: extents 3 and 5 per unit
        // of the weights (1, 1, 1); spec x: 6, z: 5 → s* = min(2, 1) = 1 at z.
        // Only x constrained: s* = 2. The paper's index for the same pair
        // would invert a 3×3; here the unconstrained rows do not matter.
        let mut p = Matrix6x3::zeros();
        p.set_row(0, &nalgebra::RowVector3::new(1.0, -2.0, 0.0));
        p.set_row(2, &nalgebra::RowVector3::new(3.0, 1.0, 1.0));
        let w = Vector3::repeat(1.0);
        let s = inscribed(&p, &spec([Some(6.0), None, Some(5.0), None, None, None]), &w);
        assert_eq!((s.scale, s.binding), (1.0, Some(PoseVar::Z)));
        assert_eq!(s.extent(PoseVar::X, s.scale), 3.0);
        let s = inscribed(&p, &spec([Some(6.0), None, None, None, None, None]), &w);
        assert_eq!((s.scale, s.binding), (2.0, Some(PoseVar::X)));
        // A constrained row that does not move: unbounded, no binding.
        let s = inscribed(&p, &spec([None, Some(1.0), None, None, None, None]), &w);
        assert_eq!((s.scale, s.binding), (f64::INFINITY, None));
        assert_eq!(s.box_for(&w), None);
    }

    #[test]
    fn bad_specs_name_the_component() {
        assert!(matches!(PoseSpec::new([None; 6]), Err(Error::InvalidSpec { component: "any", .. })));
        let e = PoseSpec::new([None, None, None, Some(0.0), None, None]).unwrap_err();
        assert!(matches!(e, Error::InvalidSpec { component: "alpha", .. }), "{e}");
        assert!(PoseSpec::new([Some(f64::NAN), None, None, None, None, None]).is_err());
    }
}
