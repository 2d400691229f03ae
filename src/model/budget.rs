//! The geometric error budget (MODEL.md §12): the error Jacobian G of the
//! 39 part parameters, each error source's first-order contribution to the
//! pose error, worst case and statistical, and the tolerance synthesis
//! that scales the free sources' tolerances to fit a pose spec.
//!
//! With F(q, pose, b; g) = 0 the loop equations ([`residual`]) and M =
//! ∂F/∂(pose, b) the 9×9 block at fixed q, the implicit function theorem
//! gives ∂(pose, b)/∂g = −M⁻¹ ∂F/∂g; G is its pose rows (x, y, z in m,
//! α, β, γ as the Euler angles, per m or rad of the parameter). Only
//! W = the pose rows of M⁻¹ (6×9) is formed, from a 6×6 system
//! ([`error_jacobian`]); leg i's parameters enter its 3 equations only, so
//! G's columns for leg i are −W_i ∂F_i/∂g_i.
//!
//! [`residual`]: super::closure::residual

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use super::closure::{arm, leg_parameter_block, Configuration};
use super::error::Error;
use super::geometry::Geometry;
use super::jacobian::Matrix6x3;
use super::numeric::inverse;
use super::parts::{source_group, SourceVector, GROUPS, PARAMETER_COUNT, PER_LEG, SOURCE_COUNT, TOOL};
use super::pose::{euler_rate_from, rotation_from, PoseVar, Trig};
use super::tolerance::{
    fit_scale, fit_scale_capped, Inscribed, PoseSpec, Stack, STATISTICAL_COVERAGE, UNIFORM_SIGMA_PER_TOLERANCE,
};

/// 6×39: pose errors per unit part parameter.
pub type Matrix6x39 = SMatrix<f64, 6, PARAMETER_COUNT>;
/// 6×42: pose errors per unit error source (the 3 actuators, then the 39
/// parameters), [J | G].
pub type Matrix6x42 = SMatrix<f64, 6, SOURCE_COUNT>;

/// The error Jacobian G at `c` on `g` (module docs).
///
/// W comes from the 6×6 system left when each leg's equations are
/// projected on the plane ⟂ b̂_i = R u_i, which removes δb_i: with P_i (2×3)
/// an orthonormal basis of that plane, s_i = S_i − P = R (c_i + b_i u_i −
/// p_T) and E the Euler-rate matrix (∂(R v)/∂θ_j = E_j × R v),
/// K = [P_i, P_i (E_j × s_i)_j] (rows of legs 1–3) and W = K⁻¹ ·
/// blockdiag(P_1, P_2, P_3) (the pose rows of M⁻¹, as M's b columns are
/// the b̂_i).
///
/// # Errors
/// [`Error::Singular`] where K has no inverse (a direct singularity).
pub fn error_jacobian(g: &Geometry, c: &Configuration) -> Result<Matrix6x39, Error> {
    Ok(source_jacobian_at(g, c, &Matrix6x3::zeros())?.fixed_columns::<PARAMETER_COUNT>(3).into_owned())
}

/// [J | G] at `c` from the 6×3 ∂pose/∂q `j`, G written in place
/// ([`error_jacobian`]).
///
/// # Errors
/// As [`error_jacobian`].
pub fn source_jacobian_at(g: &Geometry, c: &Configuration, j: &Matrix6x3) -> Result<Matrix6x42, Error> {
    let mut out = Matrix6x42::zeros();
    write_source_jacobian(g, &LoopPoint::of(c), j, &mut out)?;
    Ok(out)
}

/// What the error Jacobian reads of a configuration: R, the Euler-rate
/// matrix E (ω = E θ̇), the actuators q and the passive lengths b. A fast
/// route that has them at hand builds it without a [`Configuration`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LoopPoint {
    /// R = [`rotation`](super::pose::rotation) of the pose.
    pub(crate) r: Matrix3<f64>,
    /// E = [`euler_rate_matrix`](super::pose::euler_rate_matrix) at the pose's β, γ.
    pub(crate) e: Matrix3<f64>,
    /// q_i, m.
    pub(crate) q: Vector3<f64>,
    /// b_i, m.
    pub(crate) b: Vector3<f64>,
}

impl LoopPoint {
    /// The loop point of `c` (one sin/cos per angle for R and E).
    pub(crate) fn of(c: &Configuration) -> LoopPoint {
        let t = Trig::new(c.pose.alpha, c.pose.beta);
        let (sg, cg) = c.pose.gamma.sin_cos();
        LoopPoint { r: rotation_from(&t, sg, cg), e: euler_rate_from(t.sb, t.cb, sg, cg), q: c.q, b: c.b }
    }
}

/// [J | G] at the loop point `at` into `out`, every column written: J from
/// the 6×3 ∂pose/∂q `j`, G by the formula of [`error_jacobian`] (what a
/// sweep cell calls, with no matrix returned by value).
///
/// # Errors
/// As [`error_jacobian`] (`out` is then partly written).
pub(crate) fn write_source_jacobian(
    g: &Geometry,
    at: &LoopPoint,
    j: &Matrix6x3,
    out: &mut Matrix6x42,
) -> Result<(), Error> {
    let (r, e) = (&at.r, &at.e);
    let mut k = Matrix6::zeros();
    let mut planes = [[Vector3::zeros(); 2]; 3];
    for (i, plane) in planes.iter_mut().enumerate() {
        let bhat = r * g.branch_dir(i);
        let a1 = bhat.cross(&Vector3::z()).normalize();
        let a2 = bhat.cross(&a1);
        let s = r * arm(g, i, at.b[i]);
        *plane = [a1, a2];
        for (row, a) in plane.iter().enumerate() {
            // The row [aᵀ, (s × a)ᵀ E].
            k.fixed_view_mut::<1, 3>(2 * i + row, 0).copy_from(&a.transpose());
            k.fixed_view_mut::<1, 3>(2 * i + row, 3).copy_from(&e.tr_mul(&s.cross(a)).transpose());
        }
    }
    let singular = || Error::Singular { what: "the loop system at fixed actuators", det: 0.0, tolerance: 0.0 };
    let k_inv = inverse(&k).ok_or_else(singular)?;
    out.fixed_columns_mut::<3>(0).copy_from(j);
    // W_i = K⁻¹'s columns 2i, 2i+1 times P_i, applied as those columns
    // times P_i v for each column v of the leg's ∂F_i/∂g_i (and of R).
    let mut tool = Matrix6x3::zeros();
    for (i, [a1, a2]) in planes.iter().enumerate() {
        let (w1, w2) = (-k_inv.column(2 * i), -k_inv.column(2 * i + 1));
        let block = leg_parameter_block(g, r, i, at.q[i], at.b[i]);
        for (c, v) in block.column_iter().enumerate() {
            out.set_column(3 + PER_LEG * i + c, &(w1 * a1.dot(&v) + w2 * a2.dot(&v)));
        }
        // ∂F_i/∂p_T = −R for every leg: G_tool = −Σ_i W_i (−R).
        for (c, v) in r.column_iter().enumerate() {
            tool.set_column(c, &(tool.column(c) - w1 * a1.dot(&v) - w2 * a2.dot(&v)));
        }
    }
    out.fixed_columns_mut::<3>(3 + TOOL).copy_from(&tool);
    Ok(())
}

/// [J | G] from the 6×3 ∂pose/∂q `j` and the error Jacobian `gm`.
pub fn source_jacobian(j: &Matrix6x3, gm: &Matrix6x39) -> Matrix6x42 {
    let mut out = Matrix6x42::zeros();
    out.fixed_columns_mut::<3>(0).copy_from(j);
    out.fixed_columns_mut::<PARAMETER_COUNT>(3).copy_from(gm);
    out
}

/// Which sources a synthesis scales: the free ones' tolerances are
/// multiplied by the scale s (they act as weights), the others stay fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    /// The pose spec to fit.
    pub spec: PoseSpec,
    /// Per source, true when free.
    pub free: [bool; SOURCE_COUNT],
}

/// A budget: the tolerance (half-width, m or rad) of every error source,
/// and optionally a synthesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Per source (3 actuators, then the 39 parameters), ≥ 0.
    pub tolerances: SourceVector,
    /// The synthesis to run, if any.
    pub synthesis: Option<Synthesis>,
}

/// A budget at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseBudget {
    /// Per pose component (rows) and source (columns): |∂pose_k/∂source| ·
    /// tolerance, the source's worst-case contribution.
    pub contributions: Matrix6x42,
    /// Per component, the worst-case error Σ contributions.
    pub worst: [f64; 6],
    /// Per component, σ of the error for independent sources uniform in
    /// their boxes ([`Stack::Statistical`]).
    pub sigma: [f64; 6],
    /// Per component and group ([`GROUPS`]), the sum of its sources'
    /// contributions.
    pub groups: [[f64; 6]; GROUPS.len()],
    /// Per component, the group with the largest contribution (`None`
    /// where nothing contributes); ties go to the first group.
    pub dominant: [Option<usize>; 6],
    /// The synthesis, worst case and statistical, when asked for. The
    /// statistical one is never below the worst case's (its bound is
    /// capped at the worst case, [`PoseBudget::statistical`]).
    pub synthesis: Option<[Inscribed; 2]>,
}

/// What a sweep keeps of a [`PoseBudget`] per cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BudgetCell {
    /// Per component, the worst-case error.
    pub worst: [f64; 6],
    /// Per component, the statistical bound [`STATISTICAL_COVERAGE`] σ.
    pub statistical: [f64; 6],
    /// Per component, the dominant group (an index into [`GROUPS`]).
    pub dominant: [Option<usize>; 6],
    /// The synthesis's scale and binding component, worst case and
    /// statistical, when asked for.
    pub synthesis: Option<[(f64, Option<PoseVar>); 2]>,
}

impl PoseBudget {
    /// Per component, the statistical bound ([`statistical_bound`]).
    pub fn statistical(&self) -> [f64; 6] {
        std::array::from_fn(|k| statistical_bound(self.sigma[k], self.worst[k]))
    }
}

/// The statistical bound of a component with σ `sigma` and worst case
/// `worst`: [`STATISTICAL_COVERAGE`] σ, capped at the worst case (which no
/// error exceeds; 3σ does when a few sources dominate: one uniform source
/// has 3σ = √3 · its bound).
pub fn statistical_bound(sigma: f64, worst: f64) -> f64 {
    (STATISTICAL_COVERAGE * sigma).min(worst)
}

/// A sensitivity ∂pose_k/∂source below this fraction of the source's
/// largest (over the six components) is the rounding of a zero, not a
/// lever: a tool offset never turns the platform, yet ∂α/∂tool.x comes
/// out of the 9×9 solve as 10⁻¹⁶ of ∂x/∂tool.x, which would make tool.x
/// α's dominant source. The rows' units (m/m, rad/m) differ by 1/a, far
/// from this fraction.
const ROUNDING_FRACTION: f64 = 1e-12;

/// The group of each source, as an index into [`GROUPS`].
const SOURCE_GROUPS: [usize; SOURCE_COUNT] = {
    let mut out = [0; SOURCE_COUNT];
    let mut p = 0;
    while p < SOURCE_COUNT {
        out[p] = source_group(p);
        p += 1;
    }
    out
};

/// The sums every budget figure is made of, from one pass over the
/// sources ([`Budget::sums`]): each is a sum of non-negative terms, so the
/// figures that add two of them (the worst case, σ) differ from a sum in
/// source order by rounding only.
struct Sums {
    /// Per group and component, Σ contributions.
    groups: [[f64; 6]; GROUPS.len()],
    /// Per component, Σ over the fixed and over the free sources of the
    /// contributions, then of their squares: [fixed, free, fixed², free²].
    split: [[f64; 6]; 4],
}

/// What [`Budget::at`] and [`Budget::cell`] share.
struct Figures {
    worst: [f64; 6],
    sigma: [f64; 6],
    groups: [[f64; 6]; GROUPS.len()],
    dominant: [Option<usize>; 6],
    synthesis: Option<[Inscribed; 2]>,
}

impl Budget {
    /// One pass over the sources with a tolerance: the contributions
    /// |∂pose_k/∂source p| · tolerance_p of source p, k = x … γ, are handed
    /// to `each(p, c)` and summed.
    fn sums(&self, sj: &Matrix6x42, mut each: impl FnMut(usize, &[f64; 6])) -> Sums {
        let mut s = Sums { groups: [[0.0; 6]; GROUPS.len()], split: [[0.0; 6]; 4] };
        let free = self.synthesis.map_or([false; SOURCE_COUNT], |x| x.free);
        // The fixed sources, then the free ones: each pass sums into its
        // own side, which stays in registers.
        for side in [false, true] {
            let (mut sum, mut squares) = ([0.0; 6], [0.0; 6]);
            for (p, column) in sj.as_slice().chunks_exact(6).enumerate() {
                let t = self.tolerances[p];
                if t == 0.0 || free[p] != side {
                    continue;
                }
                // A sensitivity below ROUNDING_FRACTION of the column's
                // largest is the rounding of a zero: no contribution.
                let floor = ROUNDING_FRACTION * column.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                let c: [f64; 6] =
                    std::array::from_fn(|k| if column[k].abs() > floor { column[k].abs() * t } else { 0.0 });
                each(p, &c);
                let group = &mut s.groups[SOURCE_GROUPS[p]];
                for k in 0..6 {
                    group[k] += c[k];
                    sum[k] += c[k];
                    squares[k] += c[k] * c[k];
                }
            }
            s.split[usize::from(side)] = sum;
            s.split[2 + usize::from(side)] = squares;
        }
        s
    }

    /// The worst case, σ, the group sums, the dominant groups and the
    /// synthesis from the sums.
    #[inline]
    fn figures(&self, s: &Sums) -> Figures {
        let [fixed, free, fixed2, free2] = &s.split;
        let worst = std::array::from_fn(|k| fixed[k] + free[k]);
        let sigma = std::array::from_fn(|k| (fixed2[k] + free2[k]).sqrt() * UNIFORM_SIGMA_PER_TOLERANCE);
        let groups = s.groups;
        // The first group with the largest sum (none where all are 0).
        let (mut best, mut at) = ([0.0; 6], [GROUPS.len(); 6]);
        for (g, v) in groups.iter().enumerate() {
            for k in 0..6 {
                if v[k] > best[k] {
                    (best[k], at[k]) = (v[k], g);
                }
            }
        }
        let dominant = at.map(|g| (g < GROUPS.len()).then_some(g));
        let synthesis = self.synthesis.map(|x| {
            [
                fit_scale(fixed, free, &x.spec, Stack::WorstCase),
                fit_scale_capped([fixed, free], [fixed2, free2], &x.spec),
            ]
        });
        Figures { worst, sigma, groups, dominant, synthesis }
    }

    /// The budget at a pose with sensitivities `sj` = [J | G]
    /// ([`source_jacobian`]).
    pub fn at(&self, sj: &Matrix6x42) -> PoseBudget {
        let mut contributions = Matrix6x42::zeros();
        let s = self.sums(sj, |p, c| contributions.set_column(p, &Vector6::from(*c)));
        let f = self.figures(&s);
        PoseBudget {
            contributions,
            worst: f.worst,
            sigma: f.sigma,
            groups: f.groups,
            dominant: f.dominant,
            synthesis: f.synthesis,
        }
    }

    /// What a sweep keeps of [`Budget::at`], without the per-source
    /// contributions.
    pub fn cell(&self, sj: &Matrix6x42) -> BudgetCell {
        let f = self.figures(&self.sums(sj, |_, _| {}));
        BudgetCell {
            worst: f.worst,
            statistical: std::array::from_fn(|k| statistical_bound(f.sigma[k], f.worst[k])),
            dominant: f.dominant,
            synthesis: f.synthesis.map(|x| x.map(|i| (i.scale, i.binding))),
        }
    }

    /// The tolerances after a synthesis at scale `s`: the free ones × s.
    pub fn scaled(&self, s: f64) -> SourceVector {
        let free = self.synthesis.map(|x| x.free).unwrap_or([false; SOURCE_COUNT]);
        SourceVector::from_fn(|p, _| if free[p] { self.tolerances[p] * s } else { self.tolerances[p] })
    }

    /// The actuator tolerances (sources 0–2).
    pub fn actuators(&self) -> Vector3<f64> {
        self.tolerances.fixed_rows::<3>(0).into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PoseVar;

    #[test]
    fn budget_and_synthesis_by_hand() {
        // Two sources move x: actuator 1 by 2 per unit, parameter 0 (leg 1's
        // radial base point) by −1 per unit; tolerances 1 and 3:
        // contributions 2 and 3, worst 5, σ = √(4 + 9)/√3; the base point
        // dominates. Spec x ±10 with the base point free: worst case
        // 2 + 3 s ≤ 10 → s = 8/3; statistical 3σ ≤ 10 with σ² =
        // (4 + 9 s²)/3 → 4 + 9 s² ≤ 100/3 → s = √(88/27) = 1.81, below
        // 8/3: two sources, 3σ exceeds the worst case, and the capped
        // statistical bound is the worst case (s = 8/3 too).
        let mut sj = Matrix6x42::zeros();
        sj[(0, 0)] = 2.0;
        sj[(0, 3)] = -1.0;
        let mut tolerances = SourceVector::zeros();
        tolerances[0] = 1.0;
        tolerances[3] = 3.0;
        let mut free = [false; SOURCE_COUNT];
        free[3] = true;
        let spec = PoseSpec::new([Some(10.0), None, None, None, None, None]).unwrap();
        let b = Budget { tolerances, synthesis: Some(Synthesis { spec, free }) }.at(&sj);
        assert_eq!(b.worst[0], 5.0);
        assert!((b.sigma[0] - (13.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!((b.groups[0][0], b.groups[1][0]), (2.0, 3.0));
        assert_eq!(b.dominant, [Some(1), None, None, None, None, None]);
        let [w, s] = b.synthesis.unwrap();
        assert!((w.scale - 8.0 / 3.0).abs() < 1e-15 && w.binding == Some(PoseVar::X));
        assert_eq!(s, w);
        assert!((w.extent(PoseVar::X, w.scale) - 10.0).abs() < 1e-14);
        let two =
            fit_scale(&[4.0, 0.0, 0.0, 0.0, 0.0, 0.0], &[9.0, 0.0, 0.0, 0.0, 0.0, 0.0], &spec, Stack::Statistical);
        assert!((two.scale - (88.0f64 / 27.0).sqrt()).abs() < 1e-15, "{}", two.scale);
        assert!((two.extent(PoseVar::X, two.scale) - 10.0).abs() < 1e-14);
        // Nine equal sources (coefficient 1, tolerance 1, all free): worst
        // case 9 s ≤ 10 → s = 10/9; 3σ = 3 √(9 s²/3) = 3√3 s ≤ 10 → s =
        // 10/(3√3), above 10/9; the bound 3√3 stays below the worst case 9.
        let (mut sj9, mut tol9, mut free9) = (Matrix6x42::zeros(), SourceVector::zeros(), [false; SOURCE_COUNT]);
        for p in 0..9 {
            (sj9[(0, 3 + p)], tol9[3 + p], free9[3 + p]) = (1.0, 1.0, true);
        }
        let b = Budget { tolerances: tol9, synthesis: Some(Synthesis { spec, free: free9 }) }.at(&sj9);
        assert!((b.statistical()[0] - 27.0f64.sqrt()).abs() < 1e-14 && b.worst[0] == 9.0);
        let [w, s] = b.synthesis.unwrap();
        assert!((w.scale - 10.0 / 9.0).abs() < 1e-15);
        assert!((s.scale - 10.0 / 27.0f64.sqrt()).abs() < 1e-15, "{}", s.scale);
        // The cap per component: x moved by one free source (coefficient
        // 1, tolerance 1), z by nine. x: worst case s, 3σ = √3 s, capped
        // s: s ≤ 2 for ±2 (3σ alone: 2/√3). z: worst case 9 s, 3σ = 3√3
        // s, capped 3√3 s: s ≤ 12/(3√3) = 2.309 for ±12 (worst case alone:
        // 4/3). The capped bound fits both up to s = min(2, 2.309) = 2,
        // bound by x; the better of the two stacks' own answers, max(2/√3,
        // 4/3), would be 4/3, bound by z.
        let (mut sj2, mut tol, mut free2) = (Matrix6x42::zeros(), SourceVector::zeros(), [false; SOURCE_COUNT]);
        (sj2[(0, 3)], tol[3], free2[3]) = (1.0, 1.0, true);
        for p in 0..9 {
            (sj2[(2, 4 + p)], tol[4 + p], free2[4 + p]) = (1.0, 1.0, true);
        }
        let xz = PoseSpec::new([Some(2.0), None, Some(12.0), None, None, None]).unwrap();
        let b = Budget { tolerances: tol, synthesis: Some(Synthesis { spec: xz, free: free2 }) }.at(&sj2);
        let [w, s] = b.synthesis.unwrap();
        assert!((w.scale - 4.0 / 3.0).abs() < 1e-15 && w.binding == Some(PoseVar::Z), "{w:?}");
        assert!((s.scale - 2.0).abs() < 1e-15 && s.binding == Some(PoseVar::X), "{s:?}");
        assert!((s.extent(PoseVar::X, s.scale) - 2.0).abs() < 1e-15);
        // At that scale both capped bounds hold, x exactly.
        let at = Budget { tolerances: tol * s.scale, synthesis: None }.at(&sj2).statistical();
        assert!((at[0] - 2.0).abs() < 1e-15 && at[2] <= 12.0, "{at:?}");
        // The fixed source alone over the spec: no scale fits.
        let spec = PoseSpec::new([Some(1.5), None, None, None, None, None]).unwrap();
        let b = Budget { tolerances, synthesis: Some(Synthesis { spec, free }) }.at(&sj);
        assert_eq!(b.synthesis.unwrap()[0].scale, 0.0);
    }
}
