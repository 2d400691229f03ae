//! Response types: the JSON that [`run`](crate::run) returns.
//!
//! Matrices are arrays of rows. SI units and radians. A quantity that is
//! unbounded or undefined (at a singularity) is `null` next to a flag that
//! says why; no response ever holds NaN or infinity.

use serde::{Deserialize, Serialize};

pub use super::analysis_response::*;

/// The result of a request. Externally tagged like the task:
/// `{"analysis": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Response {
    /// Mode classification.
    Modes(ModesResult),
    /// One-pose analysis.
    Analysis(Box<super::analysis_response::AnalysisResult>),
    /// Forward kinematics.
    Forward(ForwardResult),
    /// Trajectory.
    Trajectory(Box<TrajectoryResult>),
    /// Workspace sweep.
    Sweep(Box<SweepResult>),
    /// A pose spec at one pose.
    Specification(Box<super::spec_response::SpecificationResult>),
    /// The error budget at one pose.
    Budget(Box<super::budget_response::BudgetResult>),
    /// Status codes, sweep fields, limits and defaults.
    Describe(Box<super::describe::DescribeResult>),
    /// A design chart.
    Design(Box<super::design_response::DesignResult>),
}

/// The geometry and limits actually used (defaults filled in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RobotEcho {
    /// Base radius in m.
    pub a: f64,
    /// Leg angles in rad.
    pub leg_angles: [f64; 3],
    /// Branch angles in rad.
    pub branch_angles: [f64; 3],
    /// Tool length in m.
    pub h: f64,
    /// Actuator stroke in m.
    pub stroke: [f64; 2],
    /// Passive prismatic range in m (`null`: unbounded above).
    pub branch_length: (f64, Option<f64>),
    /// Spherical-joint cone in rad (`null`: none).
    pub max_tilt: Option<f64>,
    /// The part deviations of a built machine, the groups with one
    /// (empty for the design).
    pub deviations: Vec<super::request::DeviationInput>,
}

/// Classification of all 20 operational modes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ModesResult {
    /// The robot.
    pub robot: RobotEcho,
    /// One entry per mode, in Table 1 order (lexicographic in x y z α β γ).
    pub modes: Vec<ModeInfo>,
}

/// One operational mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ModeInfo {
    /// The three input variables.
    pub variables: [String; 3],
    /// Short name, e.g. `XYZ`, `Zαβ`.
    pub name: String,
    /// Whether the 9×9 loop system of this mode is regular at generic poses.
    pub feasible: bool,
    /// Numerical rank of that 9×9 system at a generic pose.
    pub rank: usize,
    /// Why it is (in)feasible, in words.
    pub reason: String,
}

/// A pose: tool tip P in {B} (m) and the MS orientation R = Rz(γ)Ry(β)Rx(α)
/// (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PoseOut {
    /// x of P.
    pub x: f64,
    /// y of P.
    pub y: f64,
    /// z of P.
    pub z: f64,
    /// Roll α.
    pub alpha: f64,
    /// Pitch β.
    pub beta: f64,
    /// Yaw γ.
    pub gamma: f64,
}

/// A workspace limit that a configuration violates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Violation {
    /// `stroke`, `branchLength` or `tilt`.
    pub limit: String,
    /// Leg 1..3.
    pub leg: usize,
    /// The offending value (m or rad).
    pub value: f64,
    /// Allowed minimum (`null`: none).
    pub min: Option<f64>,
    /// Allowed maximum (`null`: none).
    pub max: Option<f64>,
    /// How far `value` lies beyond the range (> 0, m or rad).
    pub excess: f64,
    /// The kind of `value`, `min`, `max` and `excess`: `length` (m) or
    /// `angle` (rad), a key of `describe.units`.
    pub unit: String,
}

/// A configuration: the 12 coordinates and how well they close the loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ConfigurationOut {
    /// Branch name (`principal`, `mirror`, `flat`, `newton`, `otherN`,
    /// `forward`).
    pub branch: String,
    /// Pose.
    pub pose: PoseOut,
    /// Actuator coordinates q_i in m.
    pub q: [f64; 3],
    /// Passive prismatic lengths b_i in m.
    pub b: [f64; 3],
    /// Largest |component| of the 9 loop-closure equations, in m.
    pub residual: f64,
    /// Newton iterations used (0 for a closed form).
    pub iterations: usize,
    /// All limits hold.
    pub in_workspace: bool,
    /// Limits that fail.
    pub violations: Vec<Violation>,
}

/// Forward kinematics result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ForwardResult {
    /// The robot.
    pub robot: RobotEcho,
    /// The configuration (branch `forward`).
    pub configuration: ConfigurationOut,
}

/// A trajectory, as series (one array per quantity component).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct TrajectoryResult {
    /// The robot.
    pub robot: RobotEcho,
    /// Mode variables.
    pub mode: [String; 3],
    /// Sample times in s.
    pub times: Vec<f64>,
    /// Per sample: `null` if every value is given, else why some are
    /// `null` (the position could not be solved: all are; the rates are not
    /// given at or next to a singularity: q̇, q̈ and the pose rates are).
    pub failures: Vec<Option<String>>,
    /// Per sample: the pose's conditioning grade (`describe.conditioning`),
    /// as an analysis grades it; `null` where the position is not solved.
    pub conditioning: Vec<Option<String>>,
    /// Per sample: all limits hold.
    pub in_workspace: Vec<bool>,
    /// Inputs, 3 series.
    pub inputs: [Vec<f64>; 3],
    /// q_i, 3 series (m).
    pub q: [Vec<Option<f64>>; 3],
    /// Pose (x, y, z, α, β, γ), 6 series.
    pub pose: [Vec<Option<f64>>; 6],
    /// b_i, 3 series.
    pub b: [Vec<Option<f64>>; 3],
    /// q̇_i, 3 series.
    pub q_dot: [Vec<Option<f64>>; 3],
    /// q̈_i, 3 series.
    pub q_ddot: [Vec<Option<f64>>; 3],
    /// Pose rates, 6 series.
    pub pose_rates: [Vec<Option<f64>>; 6],
    /// Pose accelerations, 6 series.
    pub pose_accelerations: [Vec<Option<f64>>; 6],
}

/// One extreme over a sweep and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
    /// The same extreme refined on the continuous plane, between the
    /// grid's cells (with `refineExtremes`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refined: Option<RefinedOut>,
}

/// An extreme refined on the continuous plane (pattern search from the
/// grid's or the boundary's extreme; never worse than it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RefinedOut {
    /// The refined value.
    pub value: f64,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
    /// Points the search evaluated.
    pub evaluations: usize,
}

/// The guaranteed actuator tolerance over a sweep's region (MODEL.md §11):
/// the minimum over the reachable cells of s*, the scale of the largest
/// actuator box s·w whose first-order pose errors stay within the spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SweepGuaranteeOut {
    /// The minimum of s* over the reachable cells and where it is (with
    /// `refined`, between cells); `null` when no reachable cell bounds it.
    pub min: Option<Extreme>,
    /// The pose component that binds there (`x` … `gamma`); `null`
    /// without a guaranteed box (`regionOk` false).
    pub binding: Option<String>,
    /// The pose spec, echoed as the specification task echoes it (every
    /// component, `null` where not constrained), m or rad.
    pub pose_spec: super::request::PoseSpecInput,
    /// The actuator weights w.
    pub weights: [f64; 3],
    /// The guaranteed actuator box s*·w at the (refined) minimum, m;
    /// `null` when the region fails `requireReachable` (no box guarantees
    /// the spec where the robot cannot reach) or nothing bounds s*.
    pub actuator_tolerance: Option<[f64; 3]>,
    /// Whether an unreachable cell fails the spec (`requireReachable`).
    pub require_reachable: bool,
    /// False when `requireReachable` and some cell of the region is not
    /// reachable: then `failure` says why.
    pub region_ok: bool,
    /// Why the region fails the spec, if it does.
    pub failure: Option<String>,
    /// The exact worst case over the box s*·w at the (refined) minimum
    /// (with `exactChecks`, when there is a box): whether the spec holds
    /// exactly there.
    pub exact: Option<super::ExactOut>,
}

/// One exact check of a sweep's first-order figures: the exact worst error
/// over an actuator box at a point, against the linear bound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct FirstOrderCheckOut {
    /// What was checked: `guarantee` (the box s*·w at its minimum),
    /// `maximax0`…`maximax2`, `maximaxPlanarNorm` (the sweep's
    /// `actuatorTolerance` at those extremes), `nearSingular`, `nearFold`
    /// (cells next to an IKS or to a cell without a solution); the
    /// `describe` task's `firstOrderChecks` says what each means.
    pub at: String,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
    /// The actuator box checked, m.
    pub actuator_tolerance: [f64; 3],
    /// The pose components that matter there, whose ratios `ratio` is the
    /// largest of: the spec's constrained ones for `guarantee`, the
    /// extreme's own for a maximax, the mode's inputs next to an IKS or a
    /// fold.
    pub components: Vec<String>,
    /// The largest exact/linear ratio over the components that matter
    /// there (the constrained ones, the extreme's own, or the mode's
    /// inputs); `null` where it is unbounded (a linear bound vanishes, the
    /// exact error does not: at an IKS), where no solution was found, or
    /// where no linear bound is non-zero.
    pub ratio: Option<f64>,
    /// False when `ratio` exceeds the limit (`describe`:
    /// `limits.firstOrderRatio`) or a solve failed: the first-order figure
    /// is not to be trusted there.
    pub reliable: bool,
}

/// What a sweep's exact check is made at ([`FirstOrderCheckOut::at`]):
/// the one home of the names and their meanings (the `describe` task's
/// `firstOrderChecks`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CheckedAt {
    /// The guaranteed box s*·w at its (refined) minimum.
    Guarantee,
    /// The sweep's actuator box at the maximax of the mode's input k.
    Maximax(usize),
    /// The sweep's actuator box at the maximax of the planar pair's norm.
    MaximaxPlanarNorm,
    /// The sweep's actuator box at a cell at or next to an IKS.
    NearSingular,
    /// The sweep's actuator box at a cell next to one without a solution.
    NearFold,
}

impl CheckedAt {
    /// Every check, in the order a sweep makes them.
    pub(crate) const ALL: [CheckedAt; 7] = [
        CheckedAt::Guarantee,
        CheckedAt::Maximax(0),
        CheckedAt::Maximax(1),
        CheckedAt::Maximax(2),
        CheckedAt::MaximaxPlanarNorm,
        CheckedAt::NearSingular,
        CheckedAt::NearFold,
    ];

    /// The name in JSON.
    pub(crate) fn name(self) -> String {
        match self {
            CheckedAt::Guarantee => "guarantee".into(),
            CheckedAt::Maximax(k) => format!("maximax{k}"),
            CheckedAt::MaximaxPlanarNorm => "maximaxPlanarNorm".into(),
            CheckedAt::NearSingular => "nearSingular".into(),
            CheckedAt::NearFold => "nearFold".into(),
        }
    }

    /// What is checked there, in a phrase.
    pub(crate) fn meaning(self) -> String {
        match self {
            CheckedAt::Guarantee => "the guaranteed actuator box s*·w, where it is smallest".into(),
            CheckedAt::Maximax(k) => {
                format!("the actuator box where the first-order error of the mode's input {} is largest", k + 1)
            }
            CheckedAt::MaximaxPlanarNorm => {
                "the actuator box where the first-order error of the planar pair is largest".into()
            }
            CheckedAt::NearSingular => "the actuator box at cells at or next to an IKS".into(),
            CheckedAt::NearFold => {
                "the actuator box at cells next to one without a solution (a fold of the branch)".into()
            }
        }
    }
}

/// How much of a sweep's region is reachable, and why the rest is not.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CoverageOut {
    /// Cells in the region.
    pub cells: usize,
    /// Reachable cells (status `reachable` or `singular`).
    pub reachable: usize,
    /// `reachable / cells`.
    pub fraction: f64,
    /// Cells per status, indexed by status code (the `describe` task's
    /// `statuses`), zero counts included.
    pub by_status: Vec<usize>,
}

/// The small part of a sweep: the grid, the extremes and the counts,
/// everything but the per-cell arrays. A [`SweepResult`] is this plus the
/// per-cell arrays; a [`PackedSweep`](super::PackedSweep) is this plus the
/// same arrays packed flat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SweepMeta {
    /// The robot.
    pub robot: RobotEcho,
    /// Mode variables.
    pub mode: [String; 3],
    /// Index of the fixed input.
    pub fixed_index: usize,
    /// Its value.
    pub fixed_value: f64,
    /// Names of u and v (input variable names).
    pub axis_names: [String; 2],
    /// The two inputs of `planarNorm` (those other than z).
    pub planar_pair: [String; 2],
    /// The quantity they share (`length`, `angle`: the planar norm's unit
    /// kind); `null` where they are a length and an angle, whose norm is
    /// not defined (`planarNorm` is null in every cell).
    pub planar_kind: Option<String>,
    /// The SI unit of `det` (of the mode matrix: `rad²/m²` for Zαβ, `1`
    /// for XYZ; the analysis's `detModeUnit`).
    pub det_unit: String,
    /// The u axis.
    pub u: super::request::AxisInput,
    /// The v axis.
    pub v: super::request::AxisInput,
    /// The u grid values, `u.count` of them.
    pub u_values: Vec<f64>,
    /// The v grid values, `v.count` of them.
    pub v_values: Vec<f64>,
    /// Maximax of `directMax` per input.
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of `inverseMax` per actuator.
    pub minimax: [Option<Extreme>; 3],
    /// Cells with status 0 or 1.
    pub reachable_count: usize,
    /// Cells with status 1.
    pub singular_count: usize,
    /// Which fraction of the region is reachable, and why the rest is not.
    pub coverage: CoverageOut,
    /// The guaranteed actuator tolerance over the region, with a
    /// `poseSpec` (the per-cell s* is the field `guaranteed`).
    pub guarantee: Option<SweepGuaranteeOut>,
    /// The exact checks of the first-order figures (with `exactChecks`).
    #[serde(default)]
    pub first_order_checks: Vec<FirstOrderCheckOut>,
    /// The error budget over the region, with a `budget` request.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<super::budget_response::SweepBudgetOut>,
}

/// A workspace sweep as a compact grid: its [`SweepMeta`] (flattened into
/// the same JSON object) and one array per per-cell field. Cell (iu, iv)
/// is at index `iv * u.count + iu`; u = u.min + iu·(u.max − u.min)/(u.count − 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SweepResult {
    /// The grid, the extremes and the counts.
    #[serde(flatten)]
    pub meta: SweepMeta,
    /// Per cell: 0 reachable, 1 reachable at a mode singularity (IKS),
    /// 2 no inverse solution, 3 stroke, 4 branch length, 5 tilt limit,
    /// 6 direct singularity (JDJM undefined).
    pub status: Vec<u8>,
    /// det of the mode matrix per cell.
    pub det: Vec<Option<f64>>,
    /// Direct max error per input, 3 grids.
    pub direct_max: [Vec<Option<f64>>; 3],
    /// Direct max planar norm.
    pub planar_norm: Vec<Option<f64>>,
    /// Direct error volume.
    pub direct_volume: Vec<Option<f64>>,
    /// Inverse max actuator error, 3 grids (`null` where unbounded or
    /// unreachable).
    pub inverse_max: [Vec<Option<f64>>; 3],
    /// Inverse error volume.
    pub inverse_volume: Vec<Option<f64>>,
    /// The guaranteed tolerance's scale s* per cell, m for unit weights
    /// (`null` where unreachable or unbounded); absent without a
    /// `poseSpec`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub guaranteed: Vec<Option<f64>>,
    /// The budget's per-cell fields, with a `budget` request.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget_cells: Option<super::budget_response::SweepBudgetCells>,
}
