//! Response types of the `specification` task: the guaranteed actuator
//! tolerance of a pose spec, the paper's index beside it, the exact check
//! and the Monte-Carlo (MODEL.md §11, §13). SI units and radians; `null`
//! where a value is unbounded or was not computed.

use serde::{Deserialize, Serialize};

use super::request::{DistributionName, PoseSpecInput};
use super::response::RobotEcho;

/// A pose spec at one pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecificationResult {
    /// The robot.
    pub robot: RobotEcho,
    /// Mode variables.
    pub mode: [String; 3],
    /// Input values.
    pub inputs: [f64; 3],
    /// The branch of the solution used.
    pub branch: String,
    /// Its pose (x, y, z, α, β, γ).
    pub pose: [f64; 6],
    /// ∂pose/∂q, 6×3 (rows x, y, z, α, β, γ; Euler-rate rows for angles).
    pub pose_jacobian: Vec<Vec<f64>>,
    /// The actuator weights used.
    pub weights: [f64; 3],
    /// The spec used: all six components, `null` where not constrained.
    pub pose_spec: PoseSpecInput,
    /// The guaranteed (inscribed) actuator tolerance.
    pub guaranteed: GuaranteedOut,
    /// The paper's Algorithm 2 index; `null` unless all three mode inputs
    /// are constrained.
    pub paper_index: Option<PaperIndexOut>,
    /// The actuator box the exact check and the Monte-Carlo used; `null`
    /// when there is none (see `uncheckedReason`).
    pub checked: Option<CheckedOut>,
    /// Why `checked` (and so `exact`, `monteCarlo`) is `null`.
    pub unchecked_reason: Option<String>,
    /// The exact worst case over the checked box (`null` if not asked or
    /// no box).
    pub exact: Option<ExactOut>,
    /// The Monte-Carlo over the checked box (`null` if not asked or no box).
    pub monte_carlo: Option<MonteCarloOut>,
}

/// s*, its box and every component's first-order extent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GuaranteedOut {
    /// s* (`null`: unbounded, no constrained component moves to first
    /// order).
    pub scale: Option<f64>,
    /// The box s*·w, m.
    pub actuator_tolerance: Option<[f64; 3]>,
    /// The component whose bound s* reaches.
    pub binding: Option<String>,
    /// All six components in pose order.
    pub components: Vec<SpecComponentOut>,
}

/// One pose component under the guaranteed box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecComponentOut {
    /// `x` … `gamma`.
    pub name: String,
    /// Its half-width (`null`: not constrained).
    pub spec: Option<f64>,
    /// Σ_j |J_kj| w_j: the extent per unit of s.
    pub per_scale: f64,
    /// The extent at the guaranteed box (`null` when s* is unbounded).
    pub linear: Option<f64>,
    /// spec − linear (`null` when either is).
    pub margin: Option<f64>,
}

/// The paper's inverse index (Algorithm 2) for the mode inputs' spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PaperIndexOut {
    /// The mode inputs' half-widths, in mode order.
    pub pose_tolerance: [f64; 3],
    /// max |δq_i| over J⁻¹(pose box) (`null` at an IKS of the mode).
    pub max_actuator_error: Option<[f64; 3]>,
    /// maxActuatorError_j / (s* w_j): how far the paper's index exceeds
    /// the guaranteed box.
    pub ratio: Option<[f64; 3]>,
    /// Why it is no guarantee.
    pub note: String,
}

/// Where the checked box came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum BoxSource {
    /// The guaranteed box s*·w.
    Guaranteed,
    /// The request's `actuatorTolerance`.
    Given,
}

/// The checked actuator box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CheckedOut {
    /// Half-widths, m.
    pub actuator_tolerance: [f64; 3],
    /// `guaranteed` or `given`.
    pub source: BoxSource,
}

/// The exact worst case per pose component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ExactOut {
    /// Largest exact |error| found, m or rad.
    pub worst: [f64; 6],
    /// The first-order bound Σ_j |J_kj| e_j.
    pub linear: [f64; 6],
    /// worst / linear (`null` where the linear bound vanishes).
    pub ratio: [Option<f64>; 6],
    /// The δq (m) attaining each worst case.
    pub worst_at: [[f64; 3]; 6],
    /// No solve failed and every constrained component's worst ≤ its
    /// spec (to 10⁻⁶ of it and 10⁻¹⁵: `defaults::within_spec`).
    pub holds: bool,
    /// Every constrained component's first-order bound `linear` is within
    /// its spec (the same rule): false only for a given box larger than
    /// the guaranteed one, which fails to first order already.
    pub linear_holds: bool,
    /// How far the exact worst goes past the spec: the largest
    /// (worst_k − t_k) / t_k over the constrained components (negative:
    /// the smallest margin). Where `linearHolds`, the box divided by
    /// 1 + excess keeps the spec to second order: with the worst error
    /// L s + Q s² of a box of size s, L s ≤ t and L s + Q s² = (1 + excess) t
    /// give L s' + Q s'² ≤ t at s' = s / (1 + excess).
    pub excess: f64,
    /// Solves that failed (the box leaves the branch there).
    pub failed_solves: usize,
}

/// A Monte-Carlo run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct MonteCarloOut {
    /// Samples drawn.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// `uniform` or `normal`.
    pub distribution: DistributionName,
    /// σ per actuator of the normal draw, m (`null` for uniform).
    pub sigma: Option<[f64; 3]>,
    /// Samples whose solve failed; the statistics are over the others.
    pub failed_solves: usize,
    /// All six components in pose order.
    pub components: Vec<MonteCarloComponentOut>,
}

/// One component's statistics (`null` when no sample solved).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct MonteCarloComponentOut {
    /// `x` … `gamma`.
    pub name: String,
    /// Mean signed error.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std: Option<f64>,
    /// 95 % quantile of |error|.
    pub q95: Option<f64>,
    /// 99 % quantile of |error|.
    pub q99: Option<f64>,
    /// 99.9 % quantile of |error|.
    pub q999: Option<f64>,
    /// Fraction of the solved samples outside the spec (`null`: not
    /// constrained).
    pub outside: Option<f64>,
    /// The signed error's histogram.
    pub histogram: HistogramOut,
}

/// Equal bins over [min, max] = ±max |error|.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramOut {
    /// Lower end.
    pub min: f64,
    /// Upper end (the last bin includes it).
    pub max: f64,
    /// Counts per bin from `min` up.
    pub counts: Vec<u64>,
}
