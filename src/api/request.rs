//! Request types: the JSON a caller sends to [`run`](crate::run).
//!
//! Every struct is `camelCase` and `deny_unknown_fields`, so a misspelt
//! field is an error rather than a silently ignored input. Optional fields
//! take the documented default (the paper's FUM robot and tolerances); the
//! response echoes the values actually used. SI units and radians.

use serde::{Deserialize, Serialize};

/// One request: the robot, its limits, and what to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Request {
    /// The robot; omitted fields take the FUM robot's values.
    #[serde(default)]
    pub geometry: GeometryInput,
    /// Workspace limits; omitted fields take the defaults.
    #[serde(default)]
    pub limits: LimitsInput,
    /// What to compute.
    pub task: Task,
}

/// Geometry of the 3-PSP robot (MODEL.md §1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct GeometryInput {
    /// Base radius `a` in m (default 0.181).
    pub a: Option<f64>,
    /// Leg angles θ_i in rad (default 0, 2π/3, 4π/3).
    pub leg_angles: Option<[f64; 3]>,
    /// Moving-star branch angles in rad, in {T} (default: the leg angles).
    pub branch_angles: Option<[f64; 3]>,
    /// Tool length `h` in m along the MS normal (default 0).
    pub h: Option<f64>,
    /// A built machine: its parts' deviations from this design by group
    /// (MODEL.md §12, `describe.budget.groups` but `actuator`; signed, m or
    /// rad), each group at most once. Omitted: the design itself.
    pub deviations: Option<Vec<DeviationInput>>,
}

/// One group's deviation of a built machine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DeviationInput {
    /// The group (`basePoint.radial` …).
    pub name: String,
    /// The same for every leg, or one per leg (the tool's groups: one).
    pub value: GroupValue,
}

/// Workspace limits (MODEL.md §9).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct LimitsInput {
    /// Actuator stroke `[q_min, q_max]` in m (default `[0, 0.4]`).
    pub stroke: Option<[f64; 2]>,
    /// Passive prismatic range `[b_min, b_max]` in m; `null` for no upper
    /// bound (default `[0, null]`: b_i > 0 only).
    pub branch_length: Option<(f64, Option<f64>)>,
    /// Largest angle in rad between the rod axis z_B and the MS normal
    /// (spherical-joint cone); `null` or omitted for none.
    pub max_tilt: Option<f64>,
}

/// What to compute. Externally tagged: `{"analysis": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub enum Task {
    /// Classify all 20 operational modes: `{"modes": {}}`.
    Modes {},
    /// Everything at one pose.
    Analysis(AnalysisTask),
    /// Forward kinematics q → pose.
    Forward(ForwardTask),
    /// A path of the mode inputs → actuators, parasitic motions, rates.
    Trajectory(TrajectoryTask),
    /// A grid over a workspace plane (Algorithms 1 and 2).
    Sweep(SweepTask),
    /// A pose spec at one pose: the guaranteed actuator tolerance, the
    /// paper's index beside it, the exact check and a Monte-Carlo.
    Specification(SpecificationTask),
    /// The error budget of every source at one pose, ranked, and its
    /// tolerance synthesis (MODEL.md §12).
    Budget(BudgetTask),
    /// What a client needs to show the answers: `{"describe": {}}`.
    Describe {},
    /// A chart over two design parameters: a sweep per design and its
    /// workspace indices.
    Design(Box<DesignTask>),
}

/// Which 3×3 mode matrix to use (MODEL.md §4).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum ModeMatrixKind {
    /// ∂(inputs)/∂q: derivatives of the pose variables themselves (Euler
    /// rates for angles). Reproduces the paper's Tables 5 and 8. Default.
    #[default]
    PoseRates,
    /// Rows of JDJM for the inputs' twist components (x→vx … α→ωx, β→ωy,
    /// γ→ωz): the paper's Eq. 21 for Zαβ.
    Twist,
}

/// Analysis at one pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct AnalysisTask {
    /// The three input pose variables, from `x y z alpha beta gamma`,
    /// e.g. `["z", "alpha", "beta"]`; `inputs` are in this order.
    pub mode: Vec<String>,
    /// Values of the inputs (m, rad).
    pub inputs: [f64; 3],
    /// Inverse-position branch by name (`principal`, `mirror`, `flat`,
    /// `newton`, `other1`…); omitted: the mode's default branch.
    pub branch: Option<String>,
    /// Mode matrix kind (default `poseRates`).
    pub mode_matrix: Option<ModeMatrixKind>,
    /// Actuator error bounds δq_i in m (default 0.001 each).
    pub actuator_tolerance: Option<[f64; 3]>,
    /// Pose error bounds per input in m or rad (default 1e-5 each).
    pub pose_tolerance: Option<[f64; 3]>,
    /// External wrench (F, M about P) in {B}, N and N·m, for statics.
    pub wrench: Option<[f64; 6]>,
    /// Rates of the inputs (m/s, rad/s) for the velocity analysis.
    pub input_rates: Option<[f64; 3]>,
    /// Second derivatives of the inputs for the acceleration analysis
    /// (needs `inputRates`).
    pub input_accelerations: Option<[f64; 3]>,
    /// Relative singular-value tolerance for ranks and singularity flags
    /// (default 1e-9).
    pub rank_tolerance: Option<f64>,
}

/// Forward kinematics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct ForwardTask {
    /// Actuator coordinates q_i in m.
    pub q: [f64; 3],
    /// Optional starting pose `[x, y, z, alpha, beta, gamma]`.
    pub initial_pose: Option<[f64; 6]>,
}

/// A path in the space of the mode inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub enum PathInput {
    /// Straight line from `start` to `end`.
    Line {
        /// Inputs at t = 0.
        start: [f64; 3],
        /// Inputs at t = duration.
        end: [f64; 3],
    },
    /// Circle in the plane of two inputs.
    Circle {
        /// Centre (all three inputs).
        center: [f64; 3],
        /// Radius in the units of the two inputs.
        radius: f64,
        /// Indices of the two inputs that turn (default `[0, 1]`).
        axes: Option<[usize; 2]>,
        /// Number of turns (default 1).
        turns: Option<f64>,
    },
    /// Helix: a circle whose third input advances by `pitch` per turn.
    Helix {
        /// Centre at t = 0.
        center: [f64; 3],
        /// Radius.
        radius: f64,
        /// Indices of the two inputs that turn (default `[0, 1]`); the
        /// remaining one advances.
        axes: Option<[usize; 2]>,
        /// Advance of the third input per turn.
        pitch: f64,
        /// Number of turns (default 1).
        turns: Option<f64>,
    },
    /// Given samples; rates come from finite differences.
    Samples {
        /// Strictly increasing times in s.
        times: Vec<f64>,
        /// Inputs at each time.
        inputs: Vec<[f64; 3]>,
    },
}

/// Time law along `line`, `circle` and `helix` paths.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Timing {
    /// Constant speed.
    #[default]
    Uniform,
    /// Cycloidal s(τ) = τ − sin(2πτ)/2π: at rest at both ends.
    Cycloidal,
}

/// Trajectory of the mode inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct TrajectoryTask {
    /// Mode, as in [`AnalysisTask::mode`].
    pub mode: Vec<String>,
    /// The path.
    pub path: PathInput,
    /// Duration in s for `line`/`circle`/`helix` (default 1).
    pub duration: Option<f64>,
    /// Number of samples for `line`/`circle`/`helix` (default 101).
    pub samples: Option<usize>,
    /// Time law (default `uniform`).
    pub timing: Option<Timing>,
    /// Branch at the first sample (later samples follow continuously).
    pub branch: Option<String>,
}

/// One swept axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct AxisInput {
    /// First grid value.
    pub min: f64,
    /// Last grid value.
    pub max: f64,
    /// Number of grid values (≥ 2).
    pub count: usize,
}

/// One axis of a design chart: a design or limit parameter and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DesignAxisInput {
    /// `a`, `h`, `legAngles[i]`, `branchAngles[i]`, `stroke[1]` or
    /// `maxTilt` (`describe.design.parameters`), m or rad.
    pub parameter: String,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (≥ 2).
    pub count: usize,
}

/// A design chart: the request's robot with two parameters on a grid, each
/// design swept as `sweep` says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DesignTask {
    /// The first parameter (the chart's horizontal axis).
    pub u: DesignAxisInput,
    /// The second parameter (vertical).
    pub v: DesignAxisInput,
    /// The workspace sweep of every design, as the `sweep` task takes it,
    /// but without `threads` or `budget` (`refineBoundary` and
    /// `refineExtremes` default to false here, and the exact checks are
    /// not run).
    pub sweep: SweepTask,
    /// Threads to sweep the designs on, natively (default: every core; 1:
    /// serial; the answer is the same bit for bit). The wasm build has
    /// one.
    pub threads: Option<usize>,
    /// Only the rows `start..end` of the v axis (default: every row), each
    /// design at exactly the value it has in the whole chart, so the
    /// parts of a chart concatenated are the whole chart bit for bit (the
    /// page shares a chart's rows among its workers this way).
    pub rows: Option<DesignRows>,
}

/// A block of a design chart's rows: the v indices `start..end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DesignRows {
    /// The first row (0-based).
    pub start: usize,
    /// One past the last row (≤ `v.count`).
    pub end: usize,
}

/// A sweep over a workspace plane: two inputs vary, one is fixed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct SweepTask {
    /// Mode, as in [`AnalysisTask::mode`].
    pub mode: Vec<String>,
    /// Index in `mode` of the fixed input (default: the index of `z`).
    pub fixed_index: Option<usize>,
    /// Value of the fixed input.
    pub fixed_value: f64,
    /// The first varying input (the lower index of the two).
    pub u: AxisInput,
    /// The second varying input.
    pub v: AxisInput,
    /// Branch (default: the mode's default branch).
    pub branch: Option<String>,
    /// Mode matrix kind (default `poseRates`).
    pub mode_matrix: Option<ModeMatrixKind>,
    /// Actuator error bounds δq_i in m (default 0.001 each).
    pub actuator_tolerance: Option<[f64; 3]>,
    /// Pose error bounds per input (default 1e-5 each).
    pub pose_tolerance: Option<[f64; 3]>,
    /// Refine the extremes at the workspace boundary (default true).
    pub refine_boundary: Option<bool>,
    /// Refine each extreme on the continuous plane, between the grid's
    /// cells (default true).
    pub refine_extremes: Option<bool>,
    /// The pose spec of the guaranteed actuator tolerance (MODEL.md §11):
    /// adds the per-cell field `guaranteed` and its minimum.
    pub pose_spec: Option<PoseSpecInput>,
    /// Actuator weights w of the guaranteed box s·w (default equal).
    pub weights: Option<[f64; 3]>,
    /// With a pose spec: an unreachable cell inside the region fails the
    /// spec ("the region is not all reachable") instead of being left out
    /// (default false).
    pub require_reachable: Option<bool>,
    /// Check the first-order figures exactly (the forward kinematics over
    /// the actuator box) at the guaranteed tolerance's binding point, the
    /// direct extremes and some cells next to an IKS or a fold (default
    /// true).
    pub exact_checks: Option<bool>,
    /// The error budget of every source per cell (MODEL.md §12), and with
    /// free groups and a pose spec its synthesis over the region.
    pub budget: Option<BudgetInput>,
    /// Threads to sweep the rows on, natively (default: every core; 1:
    /// serial; the answer is the same bit for bit). The wasm build has
    /// one. Not for a design chart's sweep (its `threads` shares the
    /// designs).
    pub threads: Option<usize>,
}

/// A group's tolerance: one half-width for every leg, or one per leg (the
/// tool's groups take one). m or rad by the group. In JSON a number or an
/// array of three numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GroupValue {
    /// The same for every leg.
    Same(f64),
    /// Legs 1, 2, 3.
    PerLeg([f64; 3]),
}

impl<'de> Deserialize<'de> for GroupValue {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Value;
        impl<'de> serde::de::Visitor<'de> for Value {
            type Value = GroupValue;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "a half-width (a number) or three, one per leg")
            }

            fn visit_f64<E: serde::de::Error>(self, x: f64) -> Result<GroupValue, E> {
                Ok(GroupValue::Same(x))
            }

            fn visit_u64<E: serde::de::Error>(self, x: u64) -> Result<GroupValue, E> {
                Ok(GroupValue::Same(x as f64))
            }

            fn visit_i64<E: serde::de::Error>(self, x: i64) -> Result<GroupValue, E> {
                Ok(GroupValue::Same(x as f64))
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<GroupValue, A::Error> {
                let mut legs = [0.0; 3];
                for (k, leg) in legs.iter_mut().enumerate() {
                    *leg = seq.next_element()?.ok_or_else(|| serde::de::Error::invalid_length(k, &self))?;
                }
                match seq.next_element::<f64>()? {
                    None => Ok(GroupValue::PerLeg(legs)),
                    Some(_) => Err(serde::de::Error::invalid_length(4, &self)),
                }
            }
        }
        deserializer.deserialize_any(Value)
    }
}

/// One group's tolerance in a request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct GroupToleranceInput {
    /// The group (`describe.budget.groups`: `actuator`, `basePoint.radial` …).
    pub name: String,
    /// Its half-width, m or rad by the group.
    pub tolerance: GroupValue,
}

/// The tolerances of the error sources (MODEL.md §12) and, for a
/// synthesis, which groups are free.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct BudgetInput {
    /// Half-widths by group, each group at most once; a group not named
    /// has tolerance 0 (an exact part), and the response echoes every
    /// group.
    #[serde(default)]
    pub tolerances: Vec<GroupToleranceInput>,
    /// The groups whose tolerances a synthesis scales (each must have a
    /// tolerance above 0 somewhere); the others stay fixed. Needs a pose
    /// spec. Omitted: no synthesis.
    pub free: Option<Vec<String>>,
}

/// The error budget at one pose (MODEL.md §12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct BudgetTask {
    /// Mode, as in [`AnalysisTask::mode`].
    pub mode: Vec<String>,
    /// Values of the inputs (m, rad).
    pub inputs: [f64; 3],
    /// Inverse-position branch (default: the mode's default branch).
    pub branch: Option<String>,
    /// Half-widths by group, as in [`BudgetInput::tolerances`].
    #[serde(default)]
    pub tolerances: Vec<GroupToleranceInput>,
    /// The free groups of a synthesis, as in [`BudgetInput::free`].
    pub free: Option<Vec<String>>,
    /// The spec the budget is compared with and a synthesis fits; omitted:
    /// none.
    pub pose_spec: Option<PoseSpecInput>,
    /// Check the worst case exactly at its first-order vertex per
    /// constrained component (default true; needs a pose spec).
    pub exact: Option<bool>,
    /// A Monte-Carlo run over every source (with a synthesis, at its
    /// tolerances); omitted: none.
    pub monte_carlo: Option<MonteCarloInput>,
}

/// Half-widths on any of the six pose components (m for x, y, z; rad for
/// α, β, γ); omitted or `null`: not constrained. At least one is needed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct PoseSpecInput {
    /// Tool tip x, m.
    pub x: Option<f64>,
    /// Tool tip y, m.
    pub y: Option<f64>,
    /// Tool tip z, m.
    pub z: Option<f64>,
    /// Roll α, rad.
    pub alpha: Option<f64>,
    /// Pitch β, rad.
    pub beta: Option<f64>,
    /// Yaw γ (parasitic), rad.
    pub gamma: Option<f64>,
}

impl PoseSpecInput {
    /// The half-widths in pose order (x, y, z, α, β, γ).
    pub fn to_array(&self) -> [Option<f64>; 6] {
        [self.x, self.y, self.z, self.alpha, self.beta, self.gamma]
    }
}

/// How Monte-Carlo actuator errors are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DistributionName {
    /// Uniform in the actuator box (the default).
    Uniform,
    /// Normal, σ = tolerance / 3, not truncated.
    Normal,
}

/// A Monte-Carlo run at the pose.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct MonteCarloInput {
    /// Number of samples (default 10 000, at most 10⁶).
    pub samples: Option<usize>,
    /// Seed (default 1; at most 2⁵³ − 1, so JavaScript holds it exactly).
    pub seed: Option<u64>,
    /// `uniform` (default) or `normal`.
    pub distribution: Option<DistributionName>,
    /// Histogram bins (default 41, at most 1000).
    pub bins: Option<usize>,
}

/// A pose spec at one pose (MODEL.md §11, §13).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct SpecificationTask {
    /// Mode, as in [`AnalysisTask::mode`].
    pub mode: Vec<String>,
    /// Values of the inputs (m, rad).
    pub inputs: [f64; 3],
    /// Inverse-position branch (default: the mode's default branch).
    pub branch: Option<String>,
    /// The half-widths the pose must stay within.
    pub pose_spec: PoseSpecInput,
    /// Relative sizes of the actuator box (default equal; each > 0).
    pub weights: Option<[f64; 3]>,
    /// An actuator box to check, m (default: the guaranteed box s*·w).
    pub actuator_tolerance: Option<[f64; 3]>,
    /// Run the exact worst-case check (default true).
    pub exact: Option<bool>,
    /// A Monte-Carlo run; omitted: none.
    pub monte_carlo: Option<MonteCarloInput>,
}
