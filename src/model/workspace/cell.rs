//! One sweep cell: its status and the paper's per-cell metrics (MODEL.md
//! §8), by the generic route (the inverse position and JDJM of an analysis)
//! or by the closed-form route ([`FastCells`]). Both routes hand their mode
//! matrix to the same [`metrics`], which calls the sensitivity formulas of
//! [`box_max`], [`planar_norm`] and [`box_volume`].

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::model::branch::Branch;
use crate::model::budget::{write_source_jacobian, Budget, BudgetCell, LoopPoint, Matrix6x42};
use crate::model::closure::Configuration;
use crate::model::fast::{kernel, xyz_tilt, FoldTable};
use crate::model::geometry::Geometry;
use crate::model::inverse::solve_branch;
use crate::model::jacobian::{
    homogeneous_mode_matrix, jdjm, mode_matrix, mode_rows, pose_jacobian, LegVectors, Matrix6x3,
};
use crate::model::limits::{first_violation, LimitKind, Limits};
use crate::model::mode::Mode;
use crate::model::numeric::{condition3, is_singular};
use crate::model::pose::{euler_rate_from, rotation_from, PoseVar};
use crate::model::route::{continued_branches, default_branch, route, Route};
use crate::model::sensitivity::{box_max, box_volume, planar_norm};
use crate::model::tolerance::Guarantee;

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
    /// Direct planar norm.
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
        planar_norm: planar_norm(m, dq, spec.mode.planar_pair()),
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
    /// XYZ with h ≠ 0: the table that rejects cells beyond the fold.
    fold: Option<FoldTable>,
    /// [`Limits::min_cos_tilt`], once per sweep.
    min_cos_tilt: f64,
}

impl FastCells {
    /// The fast route for `spec`, if it serves it.
    pub(crate) fn new(spec: &CellSpec<'_>) -> Option<FastCells> {
        let (g, branch) = (spec.geometry, spec.branch());
        let serves = route(g, spec.mode) == Route::ClosedForm
            && spec.pose_rates
            && continued_branches(g, spec.mode).contains(&branch);
        let flat = spec.mode.is_xyz() && branch == Branch::Flat;
        serves.then(|| FastCells {
            branch,
            fold: flat.then(|| FoldTable::new(g.a(), g.h())),
            min_cos_tilt: spec.limits.min_cos_tilt(),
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
            if self.fold.as_ref().is_some_and(|f| f.surely_outside(target)) {
                return (Unreachable(CellStatus::NoSolution), None);
            }
            xyz_tilt(g, target, self.branch, warm)
        };
        let Some(tilt) = tilt else { return (Unreachable(CellStatus::NoSolution), None) };
        let kern = kernel(g, at(PoseVar::Z), tilt.x, tilt.y);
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
