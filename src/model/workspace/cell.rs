//! One sweep cell: its status and the paper's per-cell metrics (MODEL.md
//! §8), by the generic route (the inverse position and JDJM of an analysis)
//! or by the closed-form route ([`FastCells`]). Both routes hand their mode
//! matrix to the same [`metrics`], which calls the sensitivity formulas of
//! [`box_max`], [`planar_norm`] and [`box_volume`].

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::model::branch::Branch;
use crate::model::budget::{write_source_jacobian, Budget, BudgetCell, LoopPoint, Matrix6x42};
use crate::model::closure::Configuration;
use crate::model::fast::{kernel, kernel_at, xyz_tilt};
use crate::model::fold::FoldTable;
use crate::model::geometry::Geometry;
use crate::model::inverse::solve_branch;
use crate::model::jacobian::{
    homogeneous_mode_matrix, jdjm, mode_matrix, mode_rows, pose_jacobian, LegVectors, Matrix6x3,
};
use crate::model::limits::{first_violation, LimitKind, Limits};
use crate::model::mode::Mode;
use crate::model::numeric::{condition3, is_singular};
use crate::model::pose::{euler_rate_from, rotation_from, PoseVar, Trig};
use crate::model::route::{continued_branches, default_branch, route, Route};
use crate::model::sensitivity::{box_max, box_volume, planar_norm};
use crate::model::tolerance::Guarantee;

use super::grid::Plane;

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

    /// How many cells of `status` have each status, indexed by code (a
    /// sweep's coverage, a design's region).
    pub fn counts(status: &[CellStatus]) -> [usize; CellStatus::ALL.len()] {
        let mut n = [0; CellStatus::ALL.len()];
        for &c in status {
            n[c as usize] += 1;
        }
        n
    }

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

impl From<LimitKind> for CellStatus {
    fn from(k: LimitKind) -> CellStatus {
        match k {
            LimitKind::Stroke => CellStatus::Stroke,
            LimitKind::BranchLength => CellStatus::BranchLength,
            LimitKind::Tilt => CellStatus::Tilt,
        }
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
    /// Branch (`None`: the mode's default branch).
    pub branch: Option<Branch>,
    /// Pose-rate (true) or twist (false) mode matrix.
    pub pose_rates: bool,
    /// Actuator error bounds δq, m.
    pub actuator_tolerance: Vector3<f64>,
    /// Pose error bounds per input.
    pub pose_tolerance: Vector3<f64>,
    /// Relative tolerance for the IKS flag.
    pub singular_tolerance: f64,
    /// The pose spec and actuator weights of the guaranteed tolerance
    /// (MODEL.md §11), if one is asked for.
    pub guarantee: Option<Guarantee>,
    /// The error budget of every source (MODEL.md §12) and its synthesis,
    /// if one is asked for.
    pub budget: Option<&'a Budget>,
    /// Whether each cell computes κ, the mode matrix's condition number in
    /// homogeneous units (an SVD per cell: asked for by design charts).
    pub conditioning: bool,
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
    /// Direct planar norm (NaN where the mode's pair mixes a length and
    /// an angle: [`Mode::planar_norm_pair`](crate::model::Mode::planar_norm_pair)).
    pub planar_norm: f64,
    /// Direct error volume.
    pub direct_volume: f64,
    /// Inverse max actuator error.
    pub inverse_max: [f64; 3],
    /// Inverse error volume.
    pub inverse_volume: f64,
    /// The guaranteed tolerance's scale s* ([`Inscribed::scale`]; `+∞`
    /// when no constrained component moves; NaN without a guarantee).
    ///
    /// [`Inscribed::scale`]: crate::model::Inscribed::scale
    pub guaranteed: f64,
    /// The pose component that binds s*.
    pub binding: Option<PoseVar>,
    /// κ of the mode matrix in homogeneous units
    /// ([`homogeneous_mode_matrix`], by `condition3`; +∞ at an IKS; NaN unless
    /// [`CellSpec::conditioning`]).
    pub kappa: f64,
}

impl CellMetrics {
    /// A cell without values (all NaN) and with status `status`.
    pub(crate) fn empty(status: CellStatus) -> CellMetrics {
        CellMetrics {
            status,
            det: f64::NAN,
            direct_max: [f64::NAN; 3],
            planar_norm: f64::NAN,
            direct_volume: f64::NAN,
            inverse_max: [f64::NAN; 3],
            inverse_volume: f64::NAN,
            guaranteed: f64::NAN,
            binding: None,
            kappa: f64::NAN,
        }
    }
}

impl CellSpec<'_> {
    /// The branch the cells are on: the requested one or the default.
    pub fn branch(&self) -> Branch {
        self.branch.unwrap_or_else(|| default_branch(self.geometry, self.mode))
    }
}

/// Evaluates one cell at `inputs` (mode order) by the generic route.
pub fn evaluate(spec: &CellSpec<'_>, inputs: [f64; 3]) -> CellMetrics {
    evaluate_with_budget(spec, inputs, None)
}

/// Where a sweep's cells put their error budgets: [J | G], a scratch kept
/// from cell to cell (so that no cell clears its 2 kB), and the budget of
/// the cell last evaluated into it.
pub(crate) struct BudgetSlot {
    sj: Matrix6x42,
    /// The last cell's budget; a cell without one leaves it alone.
    pub(crate) cell: Option<BudgetCell>,
}

impl BudgetSlot {
    /// An empty slot.
    pub(crate) fn new() -> BudgetSlot {
        BudgetSlot { sj: Matrix6x42::zeros(), cell: None }
    }
}

/// [`evaluate`]; with a budget in `spec` and a `slot`, also the cell's
/// error budget, written to the slot where the cell has one (reachable,
/// with a regular loop system at fixed actuators).
pub(crate) fn evaluate_with_budget(
    spec: &CellSpec<'_>,
    inputs: [f64; 3],
    slot: Option<&mut BudgetSlot>,
) -> CellMetrics {
    cell_kinematics(spec, inputs, slot).metrics(spec)
}

/// [`evaluate_with_budget`] up to the cell's [`CellKinematics`].
pub(crate) fn cell_kinematics(spec: &CellSpec<'_>, inputs: [f64; 3], slot: Option<&mut BudgetSlot>) -> CellKinematics {
    let Ok(sol) = solve_branch(spec.geometry, spec.mode, inputs, Some(spec.branch())) else {
        return CellKinematics::Unreachable(CellStatus::NoSolution);
    };
    config_kinematics(spec, &sol.solved.config, slot)
}

/// Evaluates one cell at a solved configuration by the generic route
/// (JDJM from the 6×6 JFIJM, then the mode matrix).
pub fn evaluate_config(spec: &CellSpec<'_>, c: &Configuration) -> CellMetrics {
    config_kinematics(spec, c, None).metrics(spec)
}

/// The [`CellKinematics`] of a solved configuration by the generic route,
/// with the budget as in [`evaluate_with_budget`].
fn config_kinematics(spec: &CellSpec<'_>, c: &Configuration, slot: Option<&mut BudgetSlot>) -> CellKinematics {
    let cos_tilt = c.pose.alpha.cos() * c.pose.beta.cos();
    let min_cos_tilt = spec.limits.min_cos_tilt();
    if let Some(kind) = first_violation(spec.limits, &c.q, &c.b, cos_tilt, min_cos_tilt) {
        return CellKinematics::Unreachable(kind.into());
    }
    let lv = LegVectors::new(spec.geometry, c);
    let Some(jd) = jdjm(&lv) else { return CellKinematics::Unreachable(CellStatus::DirectSingular) };
    let pose = (spec.guarantee.is_some() || spec.budget.is_some()).then(|| pose_jacobian(&jd, c)).flatten();
    let Some(m) = mode_matrix(&jd, c, spec.mode, spec.pose_rates) else {
        return CellKinematics::Unreachable(CellStatus::DirectSingular);
    };
    if let Some(p) = &pose {
        cell_budget(spec, &LoopPoint::of(c), p, slot);
    }
    CellKinematics::Reached { m, pose }
}

/// What a cell's metrics are computed from, before any tolerance enters:
/// the status of a cell without metrics, or the mode matrix and, where the
/// route computed it, ∂pose/∂q. A sweep that differs from another only in
/// its tolerances has the same cell kinematics ([`SweepCache`]).
///
/// [`SweepCache`]: super::SweepCache
// Unboxed: a sweep holds one per cell in a Vec and hands them on by
// reference; a box would be an allocation per cell.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CellKinematics {
    /// Not reachable, for this reason.
    Unreachable(CellStatus),
    /// Reachable (regular or at an IKS, which [`metrics`] decides).
    Reached {
        /// The mode matrix (q̇ → input rates).
        m: Matrix3<f64>,
        /// ∂pose/∂q (6×3), where the route computed it: always on the fast
        /// route, with a guarantee or a budget on the generic one.
        pose: Option<Matrix6x3>,
    },
}

impl CellKinematics {
    /// The cell's metrics for `spec`'s tolerances ([`metrics`]).
    pub(crate) fn metrics(&self, spec: &CellSpec<'_>) -> CellMetrics {
        match self {
            CellKinematics::Unreachable(status) => CellMetrics::empty(*status),
            CellKinematics::Reached { m, pose } => metrics(spec, m, pose.as_ref()),
        }
    }
}

/// The cell's error budget into `slot` when `spec` asks for one: [J | G]
/// from the 6×3 ∂pose/∂q `pose` and the error Jacobian at the loop point
/// `at` ([`Budget::cell`]); the slot is left alone where the loop system
/// at fixed actuators is singular. Both routes end here.
fn cell_budget(spec: &CellSpec<'_>, at: &LoopPoint, pose: &Matrix6x3, slot: Option<&mut BudgetSlot>) {
    let (Some(b), Some(slot)) = (spec.budget, slot) else { return };
    if write_source_jacobian(spec.geometry, at, pose, &mut slot.sj).is_ok() {
        slot.cell = Some(b.cell(&slot.sj));
    }
}

/// Cell metrics from the mode matrix `m` (q̇ → input rates): the direct
/// and inverse sensitivity of MODEL.md §8, by the formulas of
/// [`box_max`], [`planar_norm`] and [`box_volume`]; the inverse ones only where
/// `m` is regular by the rule of [`is_singular`].
/// With a guarantee in `spec` and the 6×3 ∂pose/∂q `pose`, also the
/// guaranteed tolerance ([`Guarantee::at`](crate::model::Guarantee::at)).
pub fn metrics(spec: &CellSpec<'_>, m: &Matrix3<f64>, pose: Option<&Matrix6x3>) -> CellMetrics {
    let dq = &spec.actuator_tolerance;
    let det = m.determinant();
    let mut out = CellMetrics {
        status: CellStatus::Reachable,
        det,
        direct_max: box_max(m, dq).into(),
        planar_norm: spec.mode.planar_norm_pair().map_or(f64::NAN, |p| planar_norm(m, dq, p)),
        direct_volume: box_volume(det, dq),
        ..CellMetrics::empty(CellStatus::Reachable)
    };
    match m.try_inverse().filter(|_| !is_singular(m, spec.singular_tolerance)) {
        Some(inv) => {
            out.inverse_max = box_max(&inv, &spec.pose_tolerance).into();
            out.inverse_volume = box_volume(1.0 / det, &spec.pose_tolerance);
        }
        None => out.status = CellStatus::Singular,
    }
    if let (Some(g), Some(p)) = (&spec.guarantee, pose) {
        let s = g.at(p);
        (out.guaranteed, out.binding) = (s.scale, s.binding);
    }
    if spec.conditioning {
        out.kappa = condition3(&homogeneous_mode_matrix(m, spec.mode, spec.geometry.a()));
    }
    out
}

/// The closed-form route for a sweep's cells ([`Route::ClosedForm`], the
/// pose-rate mode matrix, a continued branch), with what it precomputes
/// once per sweep.
pub(crate) struct FastCells {
    /// The branch of every cell.
    branch: Branch,
    /// XYZ with h ≠ 0: the table that rejects cells beyond the fold and
    /// refuses warm starts across its cuts.
    fold: Option<FoldTable>,
    /// How far from a cell its warm start may have been extrapolated: three
    /// grid steps (the sweep's line through the two cells to the left).
    warm_reach: f64,
    /// [`Limits::min_cos_tilt`], once per sweep.
    min_cos_tilt: f64,
    /// Zαβ: the sines and cosines of the plane's tilt angles.
    angles: Option<AngleTable>,
}

impl FastCells {
    /// The fast route for `spec`'s cells on `plane`, if it serves it.
    pub(crate) fn new(spec: &CellSpec<'_>, plane: &Plane) -> Option<FastCells> {
        let (g, branch) = (spec.geometry, spec.branch());
        let serves = route(g, spec.mode) == Route::ClosedForm
            && spec.pose_rates
            && continued_branches(g, spec.mode).contains(&branch);
        let flat = spec.mode.is_xyz() && branch == Branch::Flat;
        serves.then(|| FastCells {
            branch,
            fold: flat.then(|| FoldTable::new(g.a(), g.h())),
            warm_reach: 3.0 * plane.u.step().max(plane.v.step()),
            min_cos_tilt: spec.limits.min_cos_tilt(),
            angles: spec.mode.is_zab().then(|| AngleTable::new(plane, spec.mode)),
        })
    }

    /// Evaluates one cell, warm-started from a neighbour's tilt; also
    /// returns this cell's tilt for its neighbours. With a budget in
    /// `spec`, the cell's error budget goes to `slot` as in
    /// [`evaluate_with_budget`].
    pub(crate) fn evaluate(
        &self,
        spec: &CellSpec<'_>,
        inputs: [f64; 3],
        warm: Option<Vector2<f64>>,
        slot: Option<&mut BudgetSlot>,
    ) -> (CellMetrics, Option<Vector2<f64>>) {
        let (kin, tilt) = self.kinematics(spec, inputs, warm, slot);
        (kin.metrics(spec), tilt)
    }

    /// [`FastCells::evaluate`] up to the cell's [`CellKinematics`].
    pub(crate) fn kinematics(
        &self,
        spec: &CellSpec<'_>,
        inputs: [f64; 3],
        warm: Option<Vector2<f64>>,
        slot: Option<&mut BudgetSlot>,
    ) -> (CellKinematics, Option<Vector2<f64>>) {
        use CellKinematics::Unreachable;
        let g = spec.geometry;
        let at = |v| spec.mode.position(v).map(|k| inputs[k]).unwrap_or(0.0);
        let tilt = if spec.mode.is_zab() {
            Some(Vector2::new(at(PoseVar::Alpha), at(PoseVar::Beta)))
        } else {
            let target = Vector2::new(at(PoseVar::X), at(PoseVar::Y));
            let warm = match &self.fold {
                Some(f) if f.surely_outside(target) => return (Unreachable(CellStatus::NoSolution), None),
                Some(f) => f.warm_start(target, warm, self.warm_reach),
                None => warm,
            };
            xyz_tilt(g, target, self.branch, warm)
        };
        let Some(tilt) = tilt else { return (Unreachable(CellStatus::NoSolution), None) };
        let kern = match &self.angles {
            Some(t) => {
                let ((sa, ca), (sb, cb)) = (t.sin_cos(tilt.x), t.sin_cos(tilt.y));
                kernel_at(g, at(PoseVar::Z), Trig { sa, ca, sb, cb })
            }
            None => kernel(g, at(PoseVar::Z), tilt.x, tilt.y),
        };
        if let Some(kind) = first_violation(spec.limits, &kern.q, &kern.b, kern.cos_tilt, self.min_cos_tilt) {
            return (Unreachable(kind.into()), Some(tilt));
        }
        let Some(p) = kern.pose_jacobian() else {
            return (Unreachable(CellStatus::DirectSingular), Some(tilt));
        };
        if spec.budget.is_some() {
            // The kernel's R, trigonometry, actuators and passive lengths:
            // the configuration's, without solving it again.
            let (t, (sg, cg)) = (&kern.trig, kern.gamma_sin_cos);
            let point =
                LoopPoint { r: rotation_from(t, sg, cg), e: euler_rate_from(t.sb, t.cb, sg, cg), q: kern.q, b: kern.b };
            cell_budget(spec, &point, &p, slot);
        }
        (CellKinematics::Reached { m: mode_rows(&p, spec.mode), pose: Some(p) }, Some(tilt))
    }
}

/// The sines and cosines of a plane's tilt angles (α, β of a Zαβ sweep):
/// every cell's kernel needs them, and its angles take one of the axis's
/// few hundred values or the fixed one, so they are computed once per
/// sweep (11–13 % of a wasm sweep's time was `sin` and `cos`). Looked up
/// by the value's bits in an open-addressed hash table (a multiply, a
/// shift, a compare: cheaper than glibc's `sincos`, which a binary search
/// was not): a cell gets what [`f64::sin_cos`] gives for its angle; any
/// other angle (a refinement's) is computed.
struct AngleTable {
    /// (bits of the angle, sin, cos) per slot; [`EMPTY`] bits: a free slot.
    slots: Vec<(u64, f64, f64)>,
    /// The hash's shift: 64 − log₂ of the slot count.
    shift: u32,
}

/// A free slot's bits: a NaN's, never a grid angle's.
const EMPTY: u64 = u64::MAX;

impl AngleTable {
    /// The table of α and β's values on `plane` for `mode`'s inputs.
    fn new(plane: &Plane, mode: Mode) -> AngleTable {
        let [iu, _] = plane.swept();
        let mut values = Vec::new();
        for k in [PoseVar::Alpha, PoseVar::Beta].into_iter().filter_map(|v| mode.position(v)) {
            if k == plane.fixed {
                values.push(plane.value);
            } else {
                // Not fixed: swept along u or v.
                let axis = if k == iu { plane.u } else { plane.v };
                values.extend((0..axis.count).map(|i| axis.value(i)));
            }
        }
        // At most half full, so a probe ends soon.
        let size = (2 * values.len()).next_power_of_two().max(2);
        let mut t = AngleTable { slots: vec![(EMPTY, 0.0, 0.0); size], shift: 64 - size.trailing_zeros() };
        for x in values.into_iter().filter(|x| x.is_finite()) {
            let k = t.slot(x.to_bits());
            let (s, c) = x.sin_cos();
            t.slots[k] = (x.to_bits(), s, c);
        }
        t
    }

    /// The slot that holds `bits`, or the free one where it would go.
    fn slot(&self, bits: u64) -> usize {
        let mask = self.slots.len() - 1;
        let mut k = (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> self.shift) as usize;
        while self.slots[k].0 != bits && self.slots[k].0 != EMPTY {
            k = (k + 1) & mask;
        }
        k
    }

    /// (sin x, cos x), as [`f64::sin_cos`] gives them.
    fn sin_cos(&self, x: f64) -> (f64, f64) {
        match self.slots[self.slot(x.to_bits())] {
            (bits, s, c) if bits != EMPTY => (s, c),
            _ => x.sin_cos(),
        }
    }

    /// The angles kept (for tests).
    #[cfg(test)]
    fn len(&self) -> usize {
        self.slots.iter().filter(|s| s.0 != EMPTY).count()
    }

    /// Whether `x` is kept (for tests).
    #[cfg(test)]
    fn holds(&self, x: f64) -> bool {
        self.slots[self.slot(x.to_bits())].0 != EMPTY
    }
}

#[cfg(test)]
mod tests {
    use super::super::grid::Axis;
    use super::*;

    fn bits((s, c): (f64, f64)) -> (u64, u64) {
        (s.to_bits(), c.to_bits())
    }

    #[test]
    fn the_angle_table_gives_what_sin_cos_gives_on_and_off_the_grid() {
        let (u, v) = (Axis { min: -0.7, max: 0.7, count: 201 }, Axis { min: -0.5, max: 0.3, count: 7 });
        // Zαβ with z fixed: α along u, β along v.
        let t = AngleTable::new(&Plane { fixed: 0, value: 0.2, u, v }, Mode::ZAB);
        let on: Vec<f64> = (0..201).map(|i| u.value(i)).chain((0..7).map(|i| v.value(i))).collect();
        assert!(on.iter().all(|&x| t.holds(x)), "a grid angle is not kept");
        assert!(t.len() <= 208 && !t.holds(0.2), "the fixed z is not an angle");
        // Between the grid's values, ±0 (distinct bits) and far off it.
        let off = on.iter().map(|x| x + 1e-3).chain([0.0, -0.0, 1.5, -3.0, f64::MIN_POSITIVE]);
        for x in on.iter().copied().chain(off) {
            assert_eq!(bits(t.sin_cos(x)), bits(x.sin_cos()), "at {x:e}");
        }
        // α fixed: its value is kept, with β's axis (v); z's axis (u) is not.
        let t =
            AngleTable::new(&Plane { fixed: 1, value: 0.25, u: Axis { min: 0.1, max: 0.3, count: 5 }, v }, Mode::ZAB);
        assert_eq!(t.len(), 1 + 7);
        assert!(t.holds(0.25) && !t.holds(0.1));
    }
}
