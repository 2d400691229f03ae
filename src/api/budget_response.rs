//! Response types of the error budget (MODEL.md §12): the `budget` task at
//! one pose, and the budget a sweep carries over its region. SI units and
//! radians; `null` where a value is unbounded or was not computed.

use serde::{Deserialize, Serialize};

use super::request::PoseSpecInput;
use super::response::{Extreme, RobotEcho};
use super::spec_response::MonteCarloOut;

/// The error budget at one pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BudgetResult {
    /// The robot used.
    pub robot: RobotEcho,
    /// The mode's input names.
    pub mode: [String; 3],
    /// The inputs (m, rad).
    pub inputs: [f64; 3],
    /// The branch solved.
    pub branch: String,
    /// The pose (x, y, z, α, β, γ).
    pub pose: [f64; 6],
    /// J: 6×3 ∂pose/∂q, rows x, y, z, α, β, γ (Euler rates).
    pub pose_jacobian: Vec<Vec<f64>>,
    /// G: 6×39 ∂pose/∂(part parameters) at fixed actuators, columns as
    /// `parameters`.
    pub error_jacobian: Vec<Vec<f64>>,
    /// The 39 columns of G: group and leg.
    pub parameters: Vec<SourceOut>,
    /// Every group ([`GROUPS`](crate::model::GROUPS) order), its tolerance
    /// and its worst-case contribution per pose component.
    pub groups: Vec<GroupBudgetOut>,
    /// Per pose component (x … γ): the worst-case and statistical error
    /// and the groups ranked by contribution.
    pub components: Vec<ComponentBudgetOut>,
    /// What the statistical figures assume.
    pub statistical: StatisticalOut,
    /// The pose spec, echoed (`null`: none given).
    pub pose_spec: Option<PoseSpecInput>,
    /// The synthesis, with free groups and a pose spec.
    pub synthesis: Option<SynthesisOut>,
    /// The exact checks at the first-order worst vertices (with a pose
    /// spec and `exact`), one per constrained component.
    pub exact: Option<Vec<VertexCheckOut>>,
    /// The Monte-Carlo run over every source, if asked for.
    pub monte_carlo: Option<MonteCarloOut>,
}

/// One error source (a column of [J | G]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SourceOut {
    /// The group's name.
    pub group: String,
    /// The leg, 1-based (`null` for the tool).
    pub leg: Option<usize>,
}

/// A group's tolerance and contribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GroupBudgetOut {
    /// Name, `part.component` or `actuator`.
    pub name: String,
    /// In words.
    pub label: String,
    /// `m` or `rad`.
    pub unit: String,
    /// Half-width per leg (one value for the tool's groups).
    pub tolerance: Vec<f64>,
    /// Worst-case contribution per pose component (m or rad).
    pub contribution: [f64; 6],
}

/// One pose component's budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ComponentBudgetOut {
    /// `x` … `gamma`.
    pub name: String,
    /// `m` or `rad`.
    pub unit: String,
    /// Σ|J||δq| + Σ|G||δg|.
    pub worst: f64,
    /// σ for independent sources uniform in their boxes.
    pub sigma: f64,
    /// The statistical bound, `statistical.coverage` σ.
    pub statistical: f64,
    /// The spec's half-width, if constrained.
    pub spec: Option<f64>,
    /// worst ≤ spec (`null` without a spec on this component).
    pub holds: Option<bool>,
    /// statistical ≤ spec.
    pub holds_statistical: Option<bool>,
    /// The group contributing most (`null` when nothing moves it).
    pub dominant: Option<String>,
    /// The groups with a contribution above 0, largest first.
    pub ranking: Vec<RankOut>,
}

/// A group's place in a component's ranking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RankOut {
    /// The group's name.
    pub group: String,
    /// In words.
    pub label: String,
    /// Its worst-case contribution, m or rad.
    pub contribution: f64,
    /// Its share of the worst case (0 to 1).
    pub share: f64,
}

/// The statistical assumptions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StatisticalOut {
    /// `uniform`: every source independent and uniform in its box.
    pub distribution: String,
    /// σ per unit tolerance of one source: 1/√3.
    pub sigma_per_tolerance: f64,
    /// The statistical bound in σ.
    pub coverage: f64,
    /// In words.
    pub note: String,
}

/// A tolerance synthesis (MODEL.md §12, issue 11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SynthesisOut {
    /// The free groups.
    pub free: Vec<String>,
    /// Worst-case stacking.
    pub worst_case: SynthesisScaleOut,
    /// Statistical stacking: the statistical bound (3σ capped at the worst
    /// case) within the spec ([`fit_scale_capped`](crate::model::fit_scale_capped)).
    pub statistical: SynthesisScaleOut,
}

/// The largest scale of the free tolerances and the tolerances it gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SynthesisScaleOut {
    /// s*: the free tolerances × s* fit the spec (`null`: unbounded, no
    /// constrained component moves with them).
    pub scale: Option<f64>,
    /// s* > 0: the fixed groups alone leave room.
    pub feasible: bool,
    /// The component that binds.
    pub binding: Option<String>,
    /// Where it binds, over a sweep (`null` at one pose).
    pub at: Option<Extreme>,
    /// Every group's tolerance after the synthesis (the free ones × s*).
    pub tolerances: Vec<GroupToleranceOut>,
}

/// A group's tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GroupToleranceOut {
    /// The group's name.
    pub name: String,
    /// Per leg (one value for the tool's groups), m or rad.
    pub tolerance: Vec<f64>,
}

/// The exact error at the first-order worst vertex of one component: every
/// source at ± its tolerance with the sign that adds up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct VertexCheckOut {
    /// The pose component.
    pub component: String,
    /// The first-order worst case Σ|coefficient| tolerance.
    pub linear: f64,
    /// |exact error| there (`null` when the built machine does not solve).
    pub exact: Option<f64>,
    /// exact / linear.
    pub ratio: Option<f64>,
    /// The spec's half-width.
    pub spec: Option<f64>,
    /// exact ≤ spec (to 10⁻⁶ of it and 10⁻¹⁵: `defaults::within_spec`).
    pub holds: Option<bool>,
}

/// A sweep's error budget over its region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SweepBudgetOut {
    /// Every group's tolerance, echoed.
    pub tolerances: Vec<GroupToleranceOut>,
    /// The group names in category order: `dominant` per cell is an index
    /// into it.
    pub groups: Vec<String>,
    /// Per pose component, the largest worst-case error over the reachable
    /// cells and where.
    pub maximax: [Option<Extreme>; 6],
    /// The same for the statistical bound.
    pub maximax_statistical: [Option<Extreme>; 6],
    /// What the statistical figures assume.
    pub statistical: StatisticalOut,
    /// The synthesis over the region, with free groups and a pose spec.
    pub synthesis: Option<SynthesisOut>,
    /// The exact checks of the worst-case synthesis at its binding cell.
    pub exact: Option<Vec<VertexCheckOut>>,
    /// A Monte-Carlo over every source at the binding cell, at the
    /// worst-case synthesis's tolerances.
    pub monte_carlo: Option<MonteCarloOut>,
}

/// A sweep's per-cell budget fields (index `iv · u.count + iu`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SweepBudgetCells {
    /// Per pose component, the worst-case error.
    pub worst: [Vec<Option<f64>>; 6],
    /// Per pose component, the statistical bound.
    pub statistical: [Vec<Option<f64>>; 6],
    /// Per pose component, the dominant group (index into
    /// `budget.groups`).
    pub dominant: [Vec<Option<u8>>; 6],
    /// The synthesis scale per cell, worst case then statistical (empty
    /// without a synthesis).
    pub scale: [Vec<Option<f64>>; 2],
}

/// What `describe` says of the error sources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BudgetInfo {
    /// The groups, in category order (the dominant-source fields index it).
    pub groups: Vec<GroupInfo>,
    /// The part parameters' largest deviation: lengths as a fraction of
    /// the base radius a, angles in rad (a group's tolerance is held to
    /// it; the actuators to `specification.limits.maxTolerance`).
    pub max_length_fraction: f64,
    /// As above, for angles, rad.
    pub max_angle: f64,
    /// What the statistical figures assume.
    pub statistical: StatisticalOut,
    /// The Monte-Carlo samples of a sweep's check at its binding cell.
    pub sweep_monte_carlo_samples: usize,
}

/// One group of error sources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GroupInfo {
    /// Its name in requests (`basePoint.radial`).
    pub name: String,
    /// In words.
    pub label: String,
    /// `length` or `angle`, a key of `describe.specification.units`.
    pub kind: String,
    /// One source per leg (a value or three), else one (the tool's).
    pub per_leg: bool,
}
