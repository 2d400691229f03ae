//! The `design` task's response: per design of the chart's grid, the
//! workspace indices of its sweep, or why it has none.

use serde::{Deserialize, Serialize};

use super::response::RobotEcho;

/// A design chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignResult {
    /// The base robot (the request's geometry and limits).
    pub robot: RobotEcho,
    /// The mode every design is swept in.
    pub mode: [String; 3],
    /// The two parameters (`describe.design.parameters`), u then v.
    pub parameters: [String; 2],
    /// Their kinds, `length` (m) or `angle` (rad).
    pub units: [String; 2],
    /// The values of u.
    pub u: Vec<f64>,
    /// The values of v.
    pub v: Vec<f64>,
    /// One row per design, u fastest (index = iv · |u| + iu).
    pub designs: Vec<DesignRowOut>,
}

/// One design's workspace indices (`null` where the design has none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignRowOut {
    /// Its u value.
    pub u: f64,
    /// Its v value.
    pub v: f64,
    /// Why this design has no indices (it is not a robot, or its sweep was
    /// refused); `null` when it has them.
    pub error: Option<String>,
    /// Cells of the swept region.
    pub cells: usize,
    /// Reachable cells (regular or at an IKS of the mode).
    pub reachable: usize,
    /// `reachable / cells`.
    pub reachable_fraction: Option<f64>,
    /// Maximax of the direct max error per input (Algorithm 1), m or rad.
    pub maximax: [Option<f64>; 3],
    /// The paper's minimax of the inverse max actuator error per input
    /// (Algorithm 2), m.
    pub minimax: [Option<f64>; 3],
    /// The guaranteed actuator tolerance s*·w over the region's reachable
    /// cells (with a `poseSpec`), m.
    pub guaranteed_tolerance: Option<[f64; 3]>,
    /// The pose component binding it.
    pub binding: Option<String>,
    /// The smallest |det| of the mode matrix over the reachable cells.
    pub min_abs_det: Option<f64>,
    /// The global conditioning index (Gosselin & Angeles): the mean of
    /// 1/κ over the reachable cells, κ as `status.conditioning.kappa` of
    /// an analysis (0 at an IKS); 0 to 1, larger is better.
    pub conditioning_index: Option<f64>,
}

/// What `describe.design` says: the parameters a chart may vary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignInfo {
    /// Every parameter: its `name` and `kind` (`length` or `angle`).
    pub parameters: Vec<DesignParameterInfo>,
    /// The largest number of values on one axis.
    pub max_grid: usize,
    /// The largest number of cells a chart sweeps in all.
    pub max_cells: usize,
}

/// One design parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignParameterInfo {
    /// As `task.design.u.parameter` takes it.
    pub name: String,
    /// `length` (m) or `angle` (rad).
    pub kind: String,
}
