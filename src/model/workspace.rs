//! Workspace limits (MODEL.md §9) and sweeps over a workspace plane
//! (Algorithms 1 and 2 of the paper).
//!
//! A sweep never fails as a whole: each cell gets a [`CellStatus`], and the
//! per-cell metrics are NaN where the status says there is no value (the
//! api maps NaN to `null`).

use nalgebra::{Matrix3, Vector2, Vector3};

use super::branch::Branch;
use super::closure::Configuration;
use super::error::Error;
use super::fast;
use super::geometry::{Geometry, Limits};
use super::inverse::solve_branch;
use super::jacobian::{jdjm, mode_matrix, LegVectors};
use super::mode::Mode;
use super::pose::PoseVar;
use super::sensitivity;
use super::singularity::is_singular;

/// Which limit a configuration violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Actuator stroke q_min ≤ q_i ≤ q_max.
    Stroke,
    /// Passive prismatic range b_min ≤ b_i ≤ b_max.
    BranchLength,
    /// Spherical-joint cone: angle(z_B, m) ≤ max tilt.
    Tilt,
}

impl LimitKind {
    /// JSON name: `stroke`, `branchLength`, `tilt`.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Stroke => "stroke",
            LimitKind::BranchLength => "branchLength",
            LimitKind::Tilt => "tilt",
        }
    }
}

/// One violated limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Which limit.
    pub kind: LimitKind,
    /// Leg, 0-based.
    pub leg: usize,
    /// The offending value (m or rad).
    pub value: f64,
    /// Allowed range (may be infinite).
    pub range: [f64; 2],
}

/// Angle between the rod axis z_B and the MS normal m = R z_B: acos(cos α cos β).
pub fn tilt(c: &Configuration) -> f64 {
    (c.pose.alpha.cos() * c.pose.beta.cos()).clamp(-1.0, 1.0).acos()
}

/// Every limit that `c` violates, stroke first, then branch length, tilt.
pub fn violations(limits: &Limits, c: &Configuration) -> Vec<Violation> {
    let mut out = Vec::new();
    let outside = |v: f64, r: [f64; 2]| !(v >= r[0] && v <= r[1]);
    for i in 0..3 {
        if outside(c.q[i], limits.stroke()) {
            out.push(Violation { kind: LimitKind::Stroke, leg: i, value: c.q[i], range: limits.stroke() });
        }
    }
    for i in 0..3 {
        if outside(c.b[i], limits.branch_length()) {
            out.push(Violation { kind: LimitKind::BranchLength, leg: i, value: c.b[i], range: limits.branch_length() });
        }
    }
    let t = tilt(c);
    if t > limits.max_tilt() {
        for leg in 0..3 {
            out.push(Violation { kind: LimitKind::Tilt, leg, value: t, range: [0.0, limits.max_tilt()] });
        }
    }
    out
}

/// The first violated limit (stroke, then branch length, then tilt), without
/// allocating or an inverse cosine: the per-cell check of a sweep.
/// `min_cos_tilt` is [`Limits::min_cos_tilt`], passed in so a sweep
/// computes it once.
pub fn first_violation(
    limits: &Limits,
    q: &Vector3<f64>,
    b: &Vector3<f64>,
    cos_tilt: f64,
    min_cos_tilt: f64,
) -> Option<LimitKind> {
    let inside = |v: f64, r: [f64; 2]| v >= r[0] && v <= r[1];
    if !q.iter().all(|&v| inside(v, limits.stroke())) {
        Some(LimitKind::Stroke)
    } else if !b.iter().all(|&v| inside(v, limits.branch_length())) {
        Some(LimitKind::BranchLength)
    } else if cos_tilt < min_cos_tilt {
        Some(LimitKind::Tilt)
    } else {
        None
    }
}

/// The state of one sweep cell. The discriminant is the JSON status code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum CellStatus {
    /// Reachable and regular.
    Reachable = 0,
    /// Reachable at an IKS of the mode (inverse metrics unbounded).
    Singular = 1,
    /// No inverse-position solution on the branch.
    NoSolution = 2,
    /// Outside the actuator stroke.
    Stroke = 3,
    /// Outside the passive prismatic range.
    BranchLength = 4,
    /// Outside the spherical-joint cone.
    Tilt = 5,
    /// JDJM undefined (direct singularity).
    DirectSingular = 6,
}

impl CellStatus {
    /// Every status, in code order (`ALL[k] as u8 == k`).
    pub const ALL: [CellStatus; 7] = [
        CellStatus::Reachable,
        CellStatus::Singular,
        CellStatus::NoSolution,
        CellStatus::Stroke,
        CellStatus::BranchLength,
        CellStatus::Tilt,
        CellStatus::DirectSingular,
    ];

    /// The status's name in JSON and on the page: `reachable`, `singular`,
    /// `noSolution`, `stroke`, `branchLength`, `tilt`, `directSingular`.
    pub fn name(self) -> &'static str {
        match self {
            CellStatus::Reachable => "reachable",
            CellStatus::Singular => "singular",
            CellStatus::NoSolution => "noSolution",
            CellStatus::Stroke => "stroke",
            CellStatus::BranchLength => "branchLength",
            CellStatus::Tilt => "tilt",
            CellStatus::DirectSingular => "directSingular",
        }
    }

    /// What the status means, in words, for a legend or a tooltip.
    pub fn meaning(self) -> &'static str {
        match self {
            CellStatus::Reachable => "reachable and regular",
            CellStatus::Singular => {
                "reachable at an inverse-kinematic singularity of the mode (inverse errors unbounded)"
            }
            CellStatus::NoSolution => "no inverse-position solution on the branch",
            CellStatus::Stroke => "outside the actuator stroke",
            CellStatus::BranchLength => "outside the passive prismatic range",
            CellStatus::Tilt => "outside the spherical-joint cone",
            CellStatus::DirectSingular => "direct singularity (JDJM undefined)",
        }
    }

    /// True for cells that carry metrics.
    pub fn reachable(self) -> bool {
        matches!(self, CellStatus::Reachable | CellStatus::Singular)
    }
}

/// What to compute per cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSpec<'a> {
    /// Robot.
    pub geometry: &'a Geometry,
    /// Limits.
    pub limits: &'a Limits,
    /// Mode.
    pub mode: Mode,
    /// Branch (`None`: default).
    pub branch: Option<Branch>,
    /// Pose-rate (true) or twist (false) mode matrix.
    pub pose_rates: bool,
    /// Actuator error bounds δq, m.
    pub actuator_tolerance: Vector3<f64>,
    /// Pose error bounds per input.
    pub pose_tolerance: Vector3<f64>,
    /// Relative tolerance for the IKS flag.
    pub singular_tolerance: f64,
}

/// Metrics of one cell (NaN where undefined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellMetrics {
    /// Status.
    pub status: CellStatus,
    /// det of the mode matrix.
    pub det: f64,
    /// Direct max error per input.
    pub direct_max: [f64; 3],
    /// Direct planar norm.
    pub planar_norm: f64,
    /// Direct error volume.
    pub direct_volume: f64,
    /// Inverse max actuator error.
    pub inverse_max: [f64; 3],
    /// Inverse error volume.
    pub inverse_volume: f64,
}

impl CellMetrics {
    fn empty(status: CellStatus) -> CellMetrics {
        CellMetrics {
            status,
            det: f64::NAN,
            direct_max: [f64::NAN; 3],
            planar_norm: f64::NAN,
            direct_volume: f64::NAN,
            inverse_max: [f64::NAN; 3],
            inverse_volume: f64::NAN,
        }
    }
}

/// Evaluates one cell at `inputs` (mode order) by the generic route.
pub fn evaluate(spec: &CellSpec<'_>, inputs: [f64; 3]) -> CellMetrics {
    let Ok(sol) = solve_branch(spec.geometry, spec.mode, inputs, spec.branch) else {
        return CellMetrics::empty(CellStatus::NoSolution);
    };
    evaluate_config(spec, &sol.solved.config)
}

/// Evaluates one cell at a solved configuration by the generic route
/// (JDJM from the 6×6 JFIJM, then the mode matrix).
pub fn evaluate_config(spec: &CellSpec<'_>, c: &Configuration) -> CellMetrics {
    if let Some(status) = limit_status(spec.limits, c) {
        return CellMetrics::empty(status);
    }
    let lv = LegVectors::new(spec.geometry, c);
    match jdjm(&lv).and_then(|jd| mode_matrix(&jd, c, spec.mode, spec.pose_rates)) {
        Some(m) => metrics(spec, &m),
        None => CellMetrics::empty(CellStatus::DirectSingular),
    }
}

/// The status of the first violated limit, if any.
fn limit_status(limits: &Limits, c: &Configuration) -> Option<CellStatus> {
    let cos_tilt = c.pose.alpha.cos() * c.pose.beta.cos();
    first_violation(limits, &c.q, &c.b, cos_tilt, limits.min_cos_tilt()).map(CellStatus::from)
}

impl From<LimitKind> for CellStatus {
    fn from(k: LimitKind) -> CellStatus {
        match k {
            LimitKind::Stroke => CellStatus::Stroke,
            LimitKind::BranchLength => CellStatus::BranchLength,
            LimitKind::Tilt => CellStatus::Tilt,
        }
    }
}

/// Cell metrics from the mode matrix `m` (q̇ → input rates).
pub fn metrics(spec: &CellSpec<'_>, m: &Matrix3<f64>) -> CellMetrics {
    let [a, b] = spec.mode.planar_pair();
    let dq = &spec.actuator_tolerance;
    // The box is symmetric (vertex 7 − k = −vertex k), so four vertices
    // give the largest planar norm; compare squares, one root at the end.
    let planar_sq = (0..4).map(|k| {
        let v = m * sensitivity::vertex(k, dq);
        v[a] * v[a] + v[b] * v[b]
    });
    let det = m.determinant();
    let mut out = CellMetrics {
        status: CellStatus::Reachable,
        det,
        direct_max: sensitivity::box_max(m, dq).into(),
        planar_norm: planar_sq.fold(0.0, f64::max).sqrt(),
        direct_volume: det.abs() * 8.0 * dq.product(),
        ..CellMetrics::empty(CellStatus::Reachable)
    };
    match m.try_inverse().filter(|_| !is_singular(m, spec.singular_tolerance)) {
        Some(inv) => {
            out.inverse_max = sensitivity::box_max(&inv, &spec.pose_tolerance).into();
            out.inverse_volume = 8.0 * spec.pose_tolerance.product() / det.abs();
        }
        None => out.status = CellStatus::Singular,
    }
    out
}

/// Whether the fast path serves `spec`: the symmetric layout, the
/// pose-rate mode matrix, XYZ or Zαβ, and a branch that path knows.
fn fast_path(spec: &CellSpec<'_>) -> bool {
    let g = spec.geometry;
    let branch_ok = |names: &[Branch]| spec.branch.is_none_or(|b| names.contains(&b));
    g.is_symmetric()
        && spec.pose_rates
        && ((spec.mode.is_zab() && branch_ok(&[Branch::Principal]))
            || (spec.mode.is_xyz()
                && if g.h() == 0.0 {
                    branch_ok(&[Branch::Principal, Branch::Mirror])
                } else {
                    branch_ok(&[Branch::Flat])
                }))
}

/// What the fast path precomputes per sweep: for XYZ with h ≠ 0 on the
/// flat branch, the fold table that rejects cells beyond the IKS locus.
struct FastContext {
    fold: Option<fast::FoldTable>,
    /// [`Limits::min_cos_tilt`], once per sweep.
    min_cos_tilt: f64,
}

impl FastContext {
    fn new(spec: &CellSpec<'_>) -> FastContext {
        let g = spec.geometry;
        let flat = spec.mode.is_xyz() && g.h() != 0.0 && spec.branch.is_none_or(|b| b == Branch::Flat);
        FastContext { fold: flat.then(|| fast::FoldTable::new(g.a(), g.h())), min_cos_tilt: spec.limits.min_cos_tilt() }
    }
}

/// Evaluates one cell by the fast path, warm-started from a neighbour's
/// tilt; also returns this cell's tilt for its neighbours.
fn evaluate_fast(
    spec: &CellSpec<'_>,
    ctx: &FastContext,
    inputs: [f64; 3],
    warm: Option<Vector2<f64>>,
) -> (CellMetrics, Option<Vector2<f64>>) {
    let g = spec.geometry;
    let at = |v| spec.mode.position(v).map(|k| inputs[k]).unwrap_or(0.0);
    let z = at(PoseVar::Z);
    let tilt = if spec.mode.is_zab() {
        Some(Vector2::new(at(PoseVar::Alpha), at(PoseVar::Beta)))
    } else {
        let target = Vector2::new(at(PoseVar::X), at(PoseVar::Y));
        if ctx.fold.as_ref().is_some_and(|f| f.surely_outside(target)) {
            return (CellMetrics::empty(CellStatus::NoSolution), None);
        }
        let default = if g.h() == 0.0 { Branch::Principal } else { Branch::Flat };
        fast::xyz_tilt(g, target, spec.branch.unwrap_or(default), warm)
    };
    let Some(tilt) = tilt else { return (CellMetrics::empty(CellStatus::NoSolution), None) };
    let kern = fast::kernel(g, z, tilt.x, tilt.y);
    if let Some(kind) = first_violation(spec.limits, &kern.q, &kern.b, kern.cos_tilt, ctx.min_cos_tilt) {
        return (CellMetrics::empty(kind.into()), Some(tilt));
    }
    // K⁻¹ = ∂(z, α, β)/∂q; rows of the mode matrix in the caller's order,
    // x and y through the tip Jacobian ∂(x, y)/∂(α, β).
    let Some(k_inv) = kern.k.try_inverse() else { return (CellMetrics::empty(CellStatus::DirectSingular), Some(tilt)) };
    let t = &kern.tip_jac;
    let row = |v: PoseVar| -> nalgebra::RowVector3<f64> {
        match v {
            PoseVar::Z => k_inv.row(0).into_owned(),
            PoseVar::Alpha => k_inv.row(1).into_owned(),
            PoseVar::Beta => k_inv.row(2).into_owned(),
            PoseVar::X => k_inv.row(1) * t[(0, 0)] + k_inv.row(2) * t[(0, 1)],
            PoseVar::Y => k_inv.row(1) * t[(1, 0)] + k_inv.row(2) * t[(1, 1)],
            PoseVar::Gamma => unreachable!("fast_path admits only XYZ and Zαβ"),
        }
    };
    let vars = spec.mode.vars();
    let m = Matrix3::from_rows(&[row(vars[0]), row(vars[1]), row(vars[2])]);
    (metrics(spec, &m), Some(tilt))
}

/// A swept axis: `count` values from `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values, ≥ 2.
    pub count: usize,
}

impl Axis {
    /// The k-th value.
    pub fn value(&self, k: usize) -> f64 {
        self.min + (self.max - self.min) * k as f64 / (self.count - 1) as f64
    }
}

/// A plane of the mode's inputs: input `fixed` held at `value`, the other
/// two (lower index first) swept over `u` and `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Index of the fixed input.
    pub fixed: usize,
    /// Its value.
    pub value: f64,
    /// First swept input.
    pub u: Axis,
    /// Second swept input.
    pub v: Axis,
}

impl Plane {
    /// Indices of the swept inputs (u, v).
    pub fn swept(&self) -> [usize; 2] {
        match self.fixed {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }

    /// Mode inputs at (u, v).
    pub fn inputs(&self, u: f64, v: f64) -> [f64; 3] {
        let mut x = [0.0; 3];
        let [iu, iv] = self.swept();
        x[self.fixed] = self.value;
        x[iu] = u;
        x[iv] = v;
        x
    }
}

/// An extreme value and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
}

/// A sweep: per-cell arrays (index `iv · u.count + iu`) and extremes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The plane.
    pub plane: Plane,
    /// Status per cell.
    pub status: Vec<CellStatus>,
    /// det of the mode matrix.
    pub det: Vec<f64>,
    /// Direct max error per input.
    pub direct_max: [Vec<f64>; 3],
    /// Direct planar norm.
    pub planar_norm: Vec<f64>,
    /// Direct error volume.
    pub direct_volume: Vec<f64>,
    /// Inverse max actuator error.
    pub inverse_max: [Vec<f64>; 3],
    /// Inverse error volume.
    pub inverse_volume: Vec<f64>,
    /// Maximax of the direct max error per input (Algorithm 1).
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of the inverse max actuator error (Algorithm 2).
    pub minimax: [Option<Extreme>; 3],
}

/// Largest number of cells a sweep may have.
pub const MAX_CELLS: usize = 1_000_000;

/// Sweeps `plane` cell by cell; with `refine_boundary`, the extremes also
/// consider the workspace boundary, located by bisection between each
/// reachable cell and its unreachable neighbours.
///
/// # Errors
/// [`Error::InvalidGrid`] (axis `u`/`v`) when an axis has fewer than 2
/// values or the grid exceeds [`MAX_CELLS`]; a cell never fails the sweep.
pub fn sweep(spec: &CellSpec<'_>, plane: &Plane, refine_boundary: bool) -> Result<Sweep, Error> {
    sweep_with_progress(spec, plane, refine_boundary, &mut |_| {})
}

/// [`sweep`], calling `progress` with the fraction of rows done (0 to 1)
/// after each row of the grid.
///
/// # Errors
/// As [`sweep`].
pub fn sweep_with_progress(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine_boundary: bool,
    progress: &mut dyn FnMut(f64),
) -> Result<Sweep, Error> {
    sweep_by(spec, plane, refine_boundary, progress, fast_path(spec))
}

/// [`sweep_with_progress`] by the fast path (when `fast`, which the caller
/// checked with [`fast_path`]) or the generic route.
fn sweep_by(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine_boundary: bool,
    progress: &mut dyn FnMut(f64),
    fast: bool,
) -> Result<Sweep, Error> {
    for (name, a) in [("u", plane.u), ("v", plane.v)] {
        if a.count < 2 {
            return Err(Error::InvalidGrid {
                axis: name,
                reason: format!("need at least 2 grid values, got {}", a.count),
            });
        }
    }
    let (nu, nv) = (plane.u.count, plane.v.count);
    if nu.saturating_mul(nv) > MAX_CELLS {
        return Err(Error::InvalidGrid {
            axis: "u",
            reason: format!("{nu} × {nv} cells exceed the limit of {MAX_CELLS}"),
        });
    }
    let n = nu * nv;
    let nan = || vec![f64::NAN; n];
    let mut s = Sweep {
        plane: *plane,
        status: vec![CellStatus::NoSolution; n],
        det: nan(),
        direct_max: [nan(), nan(), nan()],
        planar_norm: nan(),
        direct_volume: nan(),
        inverse_max: [nan(), nan(), nan()],
        inverse_volume: nan(),
        maximax: [None; 3],
        maximax_planar_norm: None,
        minimax: [None; 3],
    };
    let fast = fast.then(|| FastContext::new(spec));
    // Tilt of each cell of the previous row and of the two previous cells,
    // to warm-start the fast XYZ inverse position: from the line through
    // the two cells to the left when both have one (an error of second
    // order in the grid step), else from the nearest neighbour.
    let mut above: Vec<Option<Vector2<f64>>> = vec![None; nu];
    // Every cell's tilt, kept to warm-start the boundary bisections.
    let mut tilts: Vec<Option<Vector2<f64>>> =
        if refine_boundary && fast.is_some() { vec![None; n] } else { Vec::new() };
    for iv in 0..nv {
        let (mut left, mut left2): (Option<Vector2<f64>>, Option<Vector2<f64>>) = (None, None);
        for (iu, up) in above.iter_mut().enumerate() {
            let (u, v) = (plane.u.value(iu), plane.v.value(iv));
            let m = if let Some(ctx) = &fast {
                let warm = match (left, left2) {
                    (Some(l), Some(l2)) => Some(2.0 * l - l2),
                    (l, _) => l.or(*up),
                };
                let (m, tilt) = evaluate_fast(spec, ctx, plane.inputs(u, v), warm);
                (left, left2) = (tilt, left);
                *up = tilt;
                if let Some(t) = tilts.get_mut(iv * nu + iu) {
                    *t = tilt;
                }
                m
            } else {
                evaluate(spec, plane.inputs(u, v))
            };
            let k = iv * nu + iu;
            s.status[k] = m.status;
            s.det[k] = m.det;
            s.planar_norm[k] = m.planar_norm;
            s.direct_volume[k] = m.direct_volume;
            s.inverse_volume[k] = m.inverse_volume;
            for a in 0..3 {
                s.direct_max[a][k] = m.direct_max[a];
                s.inverse_max[a][k] = m.inverse_max[a];
            }
            s.consider(&m, u, v);
        }
        progress((iv + 1) as f64 / nv as f64);
    }
    if refine_boundary {
        let mut extra = Vec::new();
        for iv in 0..nv {
            for iu in 0..nu {
                if !s.status[iv * nu + iu].reachable() {
                    continue;
                }
                let neighbours = [(iu.wrapping_sub(1), iv), (iu + 1, iv), (iu, iv.wrapping_sub(1)), (iu, iv + 1)];
                for (ju, jv) in neighbours {
                    if ju < nu && jv < nv && !s.status[jv * nu + ju].reachable() {
                        let warm = tilts.get(iv * nu + iu).copied().flatten();
                        let ends = ((plane.u.value(iu), plane.v.value(iv)), (plane.u.value(ju), plane.v.value(jv)));
                        extra.push((ends, warm));
                    }
                }
            }
        }
        for ((inside, outside), warm) in extra {
            if let Some((m, u, v)) = boundary_point(spec, fast.as_ref(), plane, inside, outside, warm) {
                s.consider(&m, u, v);
            }
        }
    }
    Ok(s)
}

/// The last reachable point between `inside` and `outside` (bisection);
/// the fast path warm-starts from `warm`, the inside cell's tilt, and then
/// from the last reachable point's.
fn boundary_point(
    spec: &CellSpec<'_>,
    fast: Option<&FastContext>,
    plane: &Plane,
    inside: (f64, f64),
    outside: (f64, f64),
    mut warm: Option<Vector2<f64>>,
) -> Option<(CellMetrics, f64, f64)> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let at = |t: f64| (inside.0 + (outside.0 - inside.0) * t, inside.1 + (outside.1 - inside.1) * t);
    let mut best = None;
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        let (u, v) = at(mid);
        let (m, tilt) = match fast {
            Some(ctx) => evaluate_fast(spec, ctx, plane.inputs(u, v), warm),
            None => (evaluate(spec, plane.inputs(u, v)), None),
        };
        if m.status.reachable() {
            lo = mid;
            best = Some((m, u, v));
            warm = tilt;
        } else {
            hi = mid;
        }
    }
    best
}

impl Sweep {
    fn consider(&mut self, m: &CellMetrics, u: f64, v: f64) {
        if !m.status.reachable() {
            return;
        }
        let bigger = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x > e.value);
        let smaller = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x < e.value);
        for a in 0..3 {
            if bigger(&self.maximax[a], m.direct_max[a]) {
                self.maximax[a] = Some(Extreme { value: m.direct_max[a], u, v });
            }
            if smaller(&self.minimax[a], m.inverse_max[a]) {
                self.minimax[a] = Some(Extreme { value: m.inverse_max[a], u, v });
            }
        }
        if bigger(&self.maximax_planar_norm, m.planar_norm) {
            self.maximax_planar_norm = Some(Extreme { value: m.planar_norm, u, v });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast path (closed forms, analytic K) and the generic path (the
    /// 9×9 / 6×6 solves of `evaluate`) are independent routes: every cell's
    /// status and metrics must agree.
    #[test]
    fn fast_path_agrees_with_the_generic_route() {
        let limits = Limits::default();
        for (h, mode, branch, range) in [
            (0.0, Mode::XYZ, None, 0.07),
            (0.0, Mode::XYZ, Some(Branch::Mirror), 0.07),
            (0.08, Mode::XYZ, None, 0.07),
            (0.0, Mode::ZAB, None, 0.8),
            (0.08, Mode::new([PoseVar::Beta, PoseVar::Z, PoseVar::Alpha]).unwrap(), None, 0.8),
        ] {
            let g = Geometry::fum(h);
            let spec = CellSpec {
                geometry: &g,
                limits: &limits,
                mode,
                branch,
                pose_rates: true,
                actuator_tolerance: Vector3::new(1e-3, 2e-3, 0.5e-3),
                pose_tolerance: Vector3::new(1e-5, 2e-5, 3e-5),
                singular_tolerance: 1e-9,
            };
            assert!(fast_path(&spec));
            let ctx = FastContext::new(&spec);
            let fixed = mode.position(PoseVar::Z).unwrap();
            let axis = Axis { min: -range, max: range * 0.9, count: 15 };
            let plane = Plane { fixed, value: 0.2, u: axis, v: axis };
            let mut compared = 0;
            for iv in 0..15 {
                for iu in 0..15 {
                    let x = plane.inputs(axis.value(iu), axis.value(iv));
                    let (f, _) = evaluate_fast(&spec, &ctx, x, None);
                    let s = evaluate(&spec, x);
                    assert_eq!(f.status, s.status, "h={h} {} at {x:?}", mode.name());
                    if !f.status.reachable() {
                        continue;
                    }
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-3);
                    assert!(close(f.det, s.det), "det {} vs {} at {x:?}", f.det, s.det);
                    for k in 0..3 {
                        assert!(close(f.direct_max[k], s.direct_max[k]), "directMax[{k}] at {x:?}");
                        if f.status == CellStatus::Reachable {
                            assert!(close(f.inverse_max[k], s.inverse_max[k]), "inverseMax[{k}] at {x:?}");
                        }
                    }
                    assert!(close(f.planar_norm, s.planar_norm) && close(f.direct_volume, s.direct_volume));
                    compared += 1;
                }
            }
            assert!(compared >= 30, "only {compared} reachable cells compared");
        }
    }

    /// Whole sweeps with boundary refinement: the fast path (warm-started
    /// cells and bisections) and the generic route (every point solved on
    /// its own) find the same extremes.
    #[test]
    fn refined_extremes_agree_between_the_routes() {
        let limits = Limits::new([0.05, 0.3], [0.0, f64::INFINITY], Some(0.5)).unwrap();
        for (h, mode, range) in [(0.0, Mode::XYZ, 0.07), (0.08, Mode::XYZ, 0.07), (0.0, Mode::ZAB, 0.6)] {
            let g = Geometry::fum(h);
            let spec = CellSpec {
                geometry: &g,
                limits: &limits,
                mode,
                branch: None,
                pose_rates: true,
                actuator_tolerance: Vector3::new(1e-3, 2e-3, 0.5e-3),
                pose_tolerance: Vector3::new(1e-5, 2e-5, 3e-5),
                singular_tolerance: 1e-9,
            };
            let axis = Axis { min: -range, max: range * 0.93, count: 13 };
            let plane = Plane { fixed: mode.position(PoseVar::Z).unwrap(), value: 0.2, u: axis, v: axis };
            let fast = sweep_by(&spec, &plane, true, &mut |_| {}, true).unwrap();
            let slow = sweep_by(&spec, &plane, true, &mut |_| {}, false).unwrap();
            assert_eq!(fast.status, slow.status, "h = {h}, {}", mode.name());
            assert!(fast.status.iter().any(|c| !c.reachable()), "no boundary to refine");
            let coarse = sweep_by(&spec, &plane, false, &mut |_| {}, true).unwrap();
            assert_ne!(coarse.maximax, fast.maximax, "h = {h}: the refinement found nothing beyond the grid");
            let pairs = fast.maximax.iter().zip(&slow.maximax).chain(fast.minimax.iter().zip(&slow.minimax));
            for (f, s) in pairs.chain([(&fast.maximax_planar_norm, &slow.maximax_planar_norm)]) {
                let (f, s) = (f.unwrap(), s.unwrap());
                let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1e-3);
                // Values only: where the maximum ties (the Zαβ map's z
                // error is flat along lines) the two may name other places.
                assert!(close(f.value, s.value, 1e-8), "h = {h}: {f:?} vs {s:?}");
            }
        }
    }

    #[test]
    fn statuses_are_listed_in_code_order() {
        for (k, s) in CellStatus::ALL.iter().enumerate() {
            assert_eq!(*s as usize, k, "{}", s.name());
        }
    }

    /// The cone test by cosines (`min_cos_tilt`) flags exactly the
    /// configurations whose tilt acos(cos α cos β) exceeds the cone.
    #[test]
    fn the_cone_by_cosines_agrees_with_the_tilt_angle() {
        let g = Geometry::fum(0.0);
        let limits = Limits::new([-1.0, 1.0], [-1.0, f64::INFINITY], Some(0.4)).unwrap();
        let mut flagged = 0;
        for i in -20..=20 {
            for j in -20..=20 {
                let (alpha, beta) = (0.03 * i as f64, 0.0301 * j as f64);
                let c = crate::model::closed_form::configuration(&g, 0.2, alpha, beta);
                let by_angle = violations(&limits, &c).iter().any(|v| v.kind == LimitKind::Tilt);
                let cos_tilt = alpha.cos() * beta.cos();
                let by_cos = first_violation(&limits, &c.q, &c.b, cos_tilt, limits.min_cos_tilt());
                assert_eq!(by_cos == Some(LimitKind::Tilt), by_angle, "α = {alpha}, β = {beta}");
                flagged += usize::from(by_angle);
            }
        }
        assert!(flagged > 100 && flagged < 41 * 41 - 100, "{flagged} cells beyond the cone");
        assert_eq!(Limits::default().min_cos_tilt(), f64::NEG_INFINITY);
    }

    /// Near the fold of the h = 0.08 m flat branch (cusps at r ≈ 0.0645 m)
    /// the fast path with its fold table and the generic 9×9 continuation
    /// must agree on which cells have a solution.
    #[test]
    fn fast_path_agrees_with_the_generic_route_at_the_fold() {
        let g = Geometry::fum(0.08);
        let limits = Limits::new([-1.0, 1.0], [0.0, f64::INFINITY], None).unwrap();
        let spec = CellSpec {
            geometry: &g,
            limits: &limits,
            mode: Mode::XYZ,
            branch: None,
            pose_rates: true,
            actuator_tolerance: Vector3::repeat(1e-3),
            pose_tolerance: Vector3::repeat(1e-5),
            singular_tolerance: 1e-9,
        };
        let ctx = FastContext::new(&spec);
        let (mut inside, mut outside) = (0, 0);
        for k in 0..72 {
            let t = (5.0 * k as f64 + 0.37).to_radians();
            for r in [0.030, 0.040, 0.050, 0.058, 0.062, 0.064, 0.066, 0.070, 0.080] {
                let x = [r * t.cos(), r * t.sin(), 0.2];
                let f = evaluate_fast(&spec, &ctx, x, None).0.status;
                let s = evaluate(&spec, x).status;
                let reach = |c: CellStatus| c != CellStatus::NoSolution;
                assert_eq!(reach(f), reach(s), "at r = {r}, θ = {:.2}°: fast {f:?}, generic {s:?}", t.to_degrees());
                if reach(f) {
                    inside += 1
                } else {
                    outside += 1
                }
            }
        }
        assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside");
    }
}
