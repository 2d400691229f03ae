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
    /// The values of v: of the rows computed (`rows`, default all).
    pub v: Vec<f64>,
    /// One row per design, u fastest (index = iv · |u| + iu, iv counted
    /// from the first row computed).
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
    /// cells (with a `poseSpec`), m; `null` with `guaranteeFailure`.
    pub guaranteed_tolerance: Option<[f64; 3]>,
    /// The pose component binding it.
    pub binding: Option<String>,
    /// Why no actuator box guarantees the spec over this design's region
    /// (with `requireReachable`: the region is not all reachable, as a
    /// sweep's `guarantee.failure` says); `null` otherwise.
    pub guarantee_failure: Option<String>,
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
    /// Every index a chart can show ([`DesignIndex`]), in its order.
    pub indices: Vec<DesignIndexInfo>,
    /// The largest number of values on one axis.
    pub max_grid: usize,
    /// The largest number of cells a chart sweeps in all.
    pub max_cells: usize,
    /// Values per axis a chart starts with.
    pub default_count: usize,
}

/// One index of `describe.design.indices`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignIndexInfo {
    /// As a design chart's `index` option takes it ([`DesignIndex::name`]).
    pub name: String,
    /// A short label, e.g. `reachable fraction`.
    pub label: String,
    /// The kind of its values ([`DesignIndex::unit`]).
    pub unit: String,
    /// What it is and which way is better.
    pub meaning: String,
}

/// One workspace index of a design row, as a design chart shows it. In
/// JSON its name: `reachableFraction`, `maximax0`..`maximax2`,
/// `minimax0`..`minimax2`, `guaranteedTolerance0`..`guaranteedTolerance2`,
/// `minAbsDet`, `conditioningIndex`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum DesignIndex {
    /// `reachableFraction`.
    ReachableFraction,
    /// `maximax[k]`.
    Maximax(usize),
    /// `minimax[k]`.
    Minimax(usize),
    /// `guaranteedTolerance[k]`.
    GuaranteedTolerance(usize),
    /// `minAbsDet`.
    MinAbsDet,
    /// `conditioningIndex`.
    ConditioningIndex,
}

impl DesignIndex {
    /// Every index, in the order of `describe.design.indices`.
    pub const ALL: [DesignIndex; 12] = [
        DesignIndex::ReachableFraction,
        DesignIndex::ConditioningIndex,
        DesignIndex::GuaranteedTolerance(0),
        DesignIndex::GuaranteedTolerance(1),
        DesignIndex::GuaranteedTolerance(2),
        DesignIndex::Maximax(0),
        DesignIndex::Maximax(1),
        DesignIndex::Maximax(2),
        DesignIndex::Minimax(0),
        DesignIndex::Minimax(1),
        DesignIndex::Minimax(2),
        DesignIndex::MinAbsDet,
    ];

    /// The JSON name: the row's key, with the input's index for the
    /// per-input indices (`maximax1`).
    pub fn name(self) -> String {
        match self {
            DesignIndex::ReachableFraction => "reachableFraction".into(),
            DesignIndex::Maximax(k) => format!("maximax{k}"),
            DesignIndex::Minimax(k) => format!("minimax{k}"),
            DesignIndex::GuaranteedTolerance(k) => format!("guaranteedTolerance{k}"),
            DesignIndex::MinAbsDet => "minAbsDet".into(),
            DesignIndex::ConditioningIndex => "conditioningIndex".into(),
        }
    }

    /// The index called `name`, one of [`DesignIndex::ALL`]'s names.
    pub fn from_name(name: &str) -> Option<DesignIndex> {
        DesignIndex::ALL.into_iter().find(|i| i.name() == name)
    }

    /// Its value in `row` (SI), if the row has one.
    pub fn value(self, row: &DesignRowOut) -> Option<f64> {
        let x = match self {
            DesignIndex::ReachableFraction => row.reachable_fraction,
            DesignIndex::Maximax(k) => row.maximax.get(k).copied().flatten(),
            DesignIndex::Minimax(k) => row.minimax.get(k).copied().flatten(),
            DesignIndex::GuaranteedTolerance(k) => row.guaranteed_tolerance.and_then(|t| t.get(k).copied()),
            DesignIndex::MinAbsDet => row.min_abs_det,
            DesignIndex::ConditioningIndex => row.conditioning_index,
        };
        x.filter(|x| x.is_finite())
    }

    /// A short label (`maximax of input 1`: the inputs counted from 1).
    pub fn label(self) -> String {
        match self {
            DesignIndex::ReachableFraction => "reachable fraction".into(),
            DesignIndex::Maximax(k) => format!("maximax of input {}", k + 1),
            DesignIndex::Minimax(k) => format!("minimax of actuator {}", k + 1),
            DesignIndex::GuaranteedTolerance(k) => format!("guaranteed tolerance of actuator {}", k + 1),
            DesignIndex::MinAbsDet => "min |det|".into(),
            DesignIndex::ConditioningIndex => "conditioning index".into(),
        }
    }

    /// The kind of its values: `1` (a plain number), `input` (the kind of
    /// the mode's input k: `length` or `angle`), `length` (m), or `det`
    /// (the mode matrix's determinant, whose unit the mode decides).
    pub fn unit(self) -> &'static str {
        match self {
            DesignIndex::ReachableFraction | DesignIndex::ConditioningIndex => "1",
            DesignIndex::Maximax(_) => "input",
            DesignIndex::Minimax(_) | DesignIndex::GuaranteedTolerance(_) => "length",
            DesignIndex::MinAbsDet => "det",
        }
    }

    /// What it is, and which way is better.
    pub fn meaning(self) -> &'static str {
        match self {
            DesignIndex::ReachableFraction => "the share of the swept region the design reaches; larger is better",
            DesignIndex::Maximax(_) => {
                "the largest direct max error of the input over the reachable cells (Algorithm 1); smaller is better"
            }
            DesignIndex::Minimax(_) => {
                "the paper's minimax of the inverse max actuator error (Algorithm 2); larger is better"
            }
            DesignIndex::GuaranteedTolerance(_) => {
                "the actuator tolerance that keeps the pose spec over every reachable cell; larger is better"
            }
            DesignIndex::MinAbsDet => {
                "the smallest |det| of the mode matrix over the reachable cells; larger is better"
            }
            DesignIndex::ConditioningIndex => {
                "the global conditioning index, the mean of 1/κ over the reachable cells (0 to 1); larger is better"
            }
        }
    }
}

impl From<DesignIndex> for String {
    fn from(i: DesignIndex) -> String {
        i.name()
    }
}

impl TryFrom<String> for DesignIndex {
    type Error = String;

    fn try_from(name: String) -> Result<DesignIndex, String> {
        DesignIndex::from_name(&name).ok_or_else(|| {
            let names: Vec<String> = DesignIndex::ALL.iter().map(|i| i.name()).collect();
            format!("unknown design index `{name}` (indices: {})", names.join(", "))
        })
    }
}

/// One design parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignParameterInfo {
    /// As `task.design.u.parameter` takes it.
    pub name: String,
    /// `length` (m) or `angle` (rad).
    pub kind: String,
    /// The range a chart over it starts with, m or rad.
    pub default_range: [f64; 2],
}
