//! The `describe` task: the facts a client needs to show the api's answers
//! (status codes, the sweep's per-cell fields and their units, limits,
//! defaults, variable kinds, display units), read from their one home in
//! the core and the api, so that the page re-types none of them.

use serde::{Deserialize, Serialize};

use super::defaults::{
    default_fixed_index, DEFAULT_ACTUATOR_TOLERANCE, DEFAULT_DURATION, DEFAULT_POSE_TOLERANCE, DEFAULT_RANK_TOLERANCE,
    DEFAULT_SAMPLES, DEFAULT_TURNS, FIRST_ORDER_RATIO_LIMIT, MAX_GRID, MAX_SAMPLES,
};
use super::defaults::{map_range, path_pitch, path_radius, COARSE_COUNT, MAP_COUNT, MAP_WORKERS, MAX_WORKERS};
use super::defaults::{
    DEFAULT_BINS, DEFAULT_DISTRIBUTION, DEFAULT_EXACT, DEFAULT_MONTE_CARLO_SAMPLES, DEFAULT_SEED, DEFAULT_WEIGHT,
    HALF_WIDTH_RANGE, MAX_BINS, MAX_MONTE_CARLO_SAMPLES, MAX_SEED, MAX_TOLERANCE, WEIGHT_RANGE,
};
use super::packed::PACKED_FIELDS;
use super::response::CheckedAt;
use super::task::specification::PAPER_INDEX_NOTE;
use super::units::{unit, Quantity, UnitInfo};
use crate::model::{CellStatus, BRANCH_NAMES, MAX_CELLS, OTHER_PREFIX};
use crate::model::{Distribution, Mode, PoseVar, NORMAL_SIGMAS_PER_TOLERANCE, QUANTILES_PER_MILLE};

/// The answer to `{"task": {"describe": {}}}`. It does not depend on the
/// request's geometry or limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DescribeResult {
    /// Every sweep cell status, in code order (`statuses[k].code == k`).
    pub statuses: Vec<StatusInfo>,
    /// Every per-cell field a sweep may have, in the packed order of
    /// `run_sweep_packed` (a packed sweep's `fields` name those it holds,
    /// in this order).
    pub fields: Vec<FieldInfo>,
    /// The six pose variables in pose-vector order.
    pub variables: Vec<VariableInfo>,
    /// SI unit, display unit and factor per kind of quantity.
    pub units: Units,
    /// Size bounds a request is held to.
    pub limits: LimitsInfo,
    /// The values a request may omit.
    pub defaults: DefaultsInfo,
    /// Branch names of the inverse position.
    pub branches: BranchesInfo,
    /// What the `specification` task takes and answers.
    pub specification: SpecificationInfo,
    /// The error sources of a budget (`budget` task, a sweep's `budget`).
    pub budget: super::budget_response::BudgetInfo,
    /// An analysis's statuses, conditioning grades and limits.
    pub analysis: super::analysis_response::AnalysisInfo,
    /// The `design` task's parameters and size limits.
    pub design: super::design_response::DesignInfo,
    /// What a sweep's exact checks (`firstOrderChecks[k].at`) are made
    /// at, in the order a sweep makes them.
    pub first_order_checks: Vec<super::analysis_response::NameMeaning>,
}

/// Facts of the `specification` task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecificationInfo {
    /// The `poseSpec` keys, in pose order (see `variables` for kinds).
    pub components: Vec<String>,
    /// The units a spec is typed and shown in: µm and arc-seconds.
    pub units: SpecUnits,
    /// The Monte-Carlo distributions.
    pub distributions: Vec<DistributionInfo>,
    /// The box half-width in σ of the normal distribution (σ = e / 3).
    pub normal_sigmas_per_tolerance: f64,
    /// The quantiles of |error| reported (`q95`, `q99`, `q999`).
    pub quantiles: Vec<f64>,
    /// The values a request may omit.
    pub defaults: SpecDefaults,
    /// The bounds a request is held to.
    pub limits: SpecLimits,
    /// `paperIndex.note`.
    pub paper_index_note: String,
}

/// The display units of a pose spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecUnits {
    /// x, y, z and actuator tolerances: m → µm.
    pub length: UnitInfo,
    /// α, β, γ: rad → arc-seconds.
    pub angle: UnitInfo,
}

/// A Monte-Carlo distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DistributionInfo {
    /// `uniform`, `normal`.
    pub name: String,
    /// What it draws.
    pub meaning: String,
}

/// The specification's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecDefaults {
    /// Each actuator weight.
    pub weight: f64,
    /// Run the exact check.
    pub exact: bool,
    /// Monte-Carlo samples.
    pub samples: usize,
    /// Monte-Carlo seed.
    pub seed: u64,
    /// Monte-Carlo distribution.
    pub distribution: String,
    /// Histogram bins.
    pub bins: usize,
}

/// The specification's bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SpecLimits {
    /// Range of each half-width, m or rad.
    pub half_width_range: [f64; 2],
    /// Largest actuator tolerance, m.
    pub max_tolerance: f64,
    /// Range of each weight.
    pub weight_range: [f64; 2],
    /// Largest number of samples.
    pub max_samples: usize,
    /// Largest seed (2⁵³ − 1).
    pub max_seed: u64,
    /// Largest number of bins.
    pub max_bins: usize,
}

/// One sweep cell status.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StatusInfo {
    /// The code in `SweepResult::status`.
    pub code: u8,
    /// Its name, e.g. `noSolution`.
    pub name: String,
    /// What it means, in words.
    pub meaning: String,
    /// Whether a cell with this status carries metrics.
    pub reachable: bool,
}

/// The unit of a per-cell field, relative to the sweep's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum FieldUnit {
    /// The SI unit of det of the sweep mode's mode matrix: the product of
    /// the mode's inputs' SI units over m³ (`rad²/m²` for Zαβ, `1` for
    /// XYZ; [`mode_det_unit`](super::units::mode_det_unit)).
    ModeDet,
    /// The unit of the mode's input `index` (m or rad).
    Input,
    /// The unit the two inputs of the sweep's `planarPair` share (where
    /// one is a length and the other an angle the norm is not defined:
    /// its values are null).
    PlanarPair,
    /// The product of the units of the mode's three inputs.
    InputProduct,
    /// The unit of an actuator displacement q (a length).
    Actuator,
    /// The cube of the actuator unit.
    ActuatorProduct,
    /// The unit of pose component `index` (x, y, z: m; α, β, γ: rad).
    Component,
    /// A category: an index into the sweep's `budget.groups`.
    Group,
    /// A plain factor (a synthesis scale).
    Scale,
}

/// One per-cell field of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct FieldInfo {
    /// Its packed name, as `HeatmapOptions::field` takes it (`directMax1`).
    pub name: String,
    /// The `SweepResult` key that holds it (`directMax`), a dotted path
    /// for the budget's (`budgetCells.worst`).
    pub key: String,
    /// The index within that key's array (`directMax[1]`), if it is one.
    pub index: Option<usize>,
    /// A short label; `input`/`actuator` fields name their variable after
    /// it (`direct max error δα`, `inverse max error δq2`).
    pub label: String,
    /// The unit of its values.
    pub unit: FieldUnit,
    /// What it is.
    pub meaning: String,
    /// Its value is a scale s of the actuator box s·w with the sweep's
    /// `guarantee.weights` (the guaranteed tolerance s*): a box of a on
    /// every leg lies inside it where s ≥ a / min w.
    pub weighted: bool,
}

/// A pose variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct VariableInfo {
    /// The JSON name (`alpha`).
    pub name: String,
    /// The symbol to show (`x`, `α`).
    pub symbol: String,
    /// `length` or `angle`, a key of [`Units`].
    pub kind: String,
    /// The range a map over it starts with, m or rad.
    pub map_range: [f64; 2],
    /// A trajectory's starting size along it (a line's length, a
    /// circle's radius), m or rad.
    pub path_radius: f64,
    /// A helix's starting rise per turn along it, m or rad.
    pub path_pitch: f64,
}

/// The display units per kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Units {
    /// x, y, z, q, b: m → mm.
    pub length: UnitInfo,
    /// α, β, γ: rad → degrees.
    pub angle: UnitInfo,
    /// Wrench forces and actuator forces, N.
    pub force: UnitInfo,
    /// Wrench moments, N·m.
    pub moment: UnitInfo,
}

/// Size bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct LimitsInfo {
    /// Largest number of values on one sweep axis.
    pub max_grid: usize,
    /// Largest number of cells of a sweep.
    pub max_cells: usize,
    /// Largest number of trajectory samples.
    pub max_samples: usize,
    /// The most workers a client should share one sweep's parts or one
    /// design chart's rows among.
    pub max_workers: usize,
    /// Above this exact/linear ratio a sweep's first-order figure is
    /// flagged unreliable (`firstOrderChecks`).
    pub first_order_ratio: f64,
}

/// The values a request may omit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DefaultsInfo {
    /// Relative rank tolerance.
    pub rank_tolerance: f64,
    /// δq_i, m.
    pub actuator_tolerance: f64,
    /// Pose error bound per input, m or rad.
    pub pose_tolerance: f64,
    /// Trajectory duration, s.
    pub duration: f64,
    /// Trajectory samples.
    pub samples: usize,
    /// Turns of a circle or helix.
    pub turns: f64,
    /// Values per axis of the coarse map drawn while an input changes
    /// continuously (the full map follows when the value settles).
    pub coarse_count: usize,
    /// Workers a client's map shares its sweep among unless asked for
    /// more (the cap is `limits.maxWorkers`).
    pub map_workers: usize,
    /// Values per axis of a map a client starts with.
    pub map_count: usize,
    /// The input a sweep holds fixed when a request names none, per mode
    /// (all 20, Table 1 order); `null` where the request must say.
    pub sweep_fixed_index: Vec<ModeFixedIndex>,
}

/// The default fixed input of one mode's sweeps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ModeFixedIndex {
    /// The mode's inputs.
    pub mode: [String; 3],
    /// The index into `mode`, or `null`.
    pub fixed_index: Option<usize>,
}

/// Branch names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BranchesInfo {
    /// The named branches.
    pub named: Vec<String>,
    /// Further solutions of the multi-start search are this prefix and
    /// 1, 2, … (`other1`).
    pub numbered_prefix: String,
}

/// The facts of a packed field name, or `None` for a name it does not know.
pub(crate) fn field_info(name: &str) -> Option<FieldInfo> {
    if let Some(f) = budget_field_info(name) {
        return Some(f);
    }
    let key = name.trim_end_matches(|c: char| c.is_ascii_digit());
    let index = name[key.len()..].parse::<usize>().ok();
    let (label, unit, meaning) = match key {
        "det" => ("det of the mode matrix", FieldUnit::ModeDet, "determinant of the 3×3 mode matrix (0 at an IKS)"),
        "directMax" => (
            "direct max error",
            FieldUnit::Input,
            "largest |error| of the input over the actuator tolerance box (Section 8)",
        ),
        "planarNorm" => (
            "direct max planar norm",
            FieldUnit::PlanarPair,
            "largest Euclidean norm of the errors of the planar pair over the tolerance box",
        ),
        "directVolume" => (
            "direct error volume",
            FieldUnit::InputProduct,
            "volume of the inputs' error box for the actuator tolerances",
        ),
        "inverseMax" => (
            "inverse max error",
            FieldUnit::Actuator,
            "largest |δq| of the actuator over the pose tolerance box (null at an IKS)",
        ),
        "inverseVolume" => (
            "inverse error volume",
            FieldUnit::ActuatorProduct,
            "volume of the actuators' error box for the pose tolerances (null at an IKS)",
        ),
        "guaranteed" => (
            "guaranteed actuator tolerance s*",
            FieldUnit::Actuator,
            "scale s* of the largest actuator box s·w whose first-order pose errors stay within the pose spec \
             (MODEL §11; null without a poseSpec, where unreachable or unbounded)",
        ),
        _ => return None,
    };
    Some(FieldInfo {
        name: name.to_owned(),
        key: key.to_owned(),
        index,
        label: label.to_owned(),
        unit,
        meaning: meaning.to_owned(),
        weighted: name == "guaranteed",
    })
}

/// The facts of a budget field (`budgetWorstX` …, `synthesisScale`).
fn budget_field_info(name: &str) -> Option<FieldInfo> {
    let info = |key: &str, index: usize, label: String, unit: FieldUnit, meaning: &str| FieldInfo {
        name: name.to_owned(),
        key: format!("budgetCells.{key}"),
        index: Some(index),
        label,
        unit,
        meaning: meaning.to_owned(),
        weighted: false,
    };
    if let Some(how) = name.strip_prefix("synthesisScale") {
        let k = ["", "Statistical"].iter().position(|s| *s == how)?;
        let meaning = "scale of the free tolerances that fits the pose spec at the cell (MODEL §12; null without a \
                       synthesis)";
        let label = format!("synthesis scale ({})", ["worst case", "statistical"][k]);
        return Some(info("scale", k, label, FieldUnit::Scale, meaning));
    }
    const FAMILIES: [(&str, &str, &str, FieldUnit, &str); 3] = [
        (
            "budgetWorst",
            "worst",
            "budget worst-case error",
            FieldUnit::Component,
            "Σ|J||δq| + Σ|G||δg| of the component over every error source (MODEL §12)",
        ),
        (
            "budgetStatistical",
            "statistical",
            "budget statistical error",
            FieldUnit::Component,
            "3σ of the component's error for independent sources uniform in their boxes",
        ),
        (
            "dominant",
            "dominant",
            "dominant error source",
            FieldUnit::Group,
            "the group contributing most to the component's worst case (an index into budget.groups)",
        ),
    ];
    FAMILIES.iter().find_map(|&(prefix, key, label, unit, meaning)| {
        let c = name.strip_prefix(prefix)?;
        let k =
            PoseVar::ALL.iter().position(|v| c.eq_ignore_ascii_case(v.name()) && c.starts_with(char::is_uppercase))?;
        let v = PoseVar::ALL[k];
        let symbol = if v.is_angle() { v.symbol() } else { v.name() };
        Some(info(key, k, format!("{label} δ{symbol}"), unit, meaning))
    })
}

fn names(mode: Mode) -> [String; 3] {
    mode.vars().map(|v| v.name().to_owned())
}

/// The describe result.
pub(crate) fn describe() -> DescribeResult {
    DescribeResult {
        statuses: CellStatus::ALL
            .iter()
            .map(|&s| StatusInfo {
                code: s as u8,
                name: s.name().to_owned(),
                meaning: s.meaning().to_owned(),
                reachable: s.reachable(),
            })
            .collect(),
        fields: PACKED_FIELDS.iter().filter_map(|name| field_info(name)).collect(),
        variables: PoseVar::ALL
            .iter()
            .map(|&v| VariableInfo {
                name: v.name().to_owned(),
                // The paper writes lengths upper case (X, Y, Z) in mode
                // names; as variables they are x, y, z.
                symbol: if v.is_angle() { v.symbol().to_owned() } else { v.name().to_owned() },
                kind: if v.is_angle() { "angle" } else { "length" }.to_owned(),
                map_range: map_range(v),
                path_radius: path_radius(v),
                path_pitch: path_pitch(v),
            })
            .collect(),
        units: Units {
            length: unit(Quantity::Length, Quantity::Length.default_unit()),
            angle: unit(Quantity::Angle, Quantity::Angle.default_unit()),
            force: unit(Quantity::Force, Quantity::Force.default_unit()),
            moment: unit(Quantity::Moment, Quantity::Moment.default_unit()),
        },
        limits: LimitsInfo {
            max_grid: MAX_GRID,
            max_cells: MAX_CELLS,
            max_samples: MAX_SAMPLES,
            max_workers: MAX_WORKERS,
            first_order_ratio: FIRST_ORDER_RATIO_LIMIT,
        },
        defaults: DefaultsInfo {
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            actuator_tolerance: DEFAULT_ACTUATOR_TOLERANCE,
            pose_tolerance: DEFAULT_POSE_TOLERANCE,
            duration: DEFAULT_DURATION,
            samples: DEFAULT_SAMPLES,
            turns: DEFAULT_TURNS,
            coarse_count: COARSE_COUNT,
            map_workers: MAP_WORKERS,
            map_count: MAP_COUNT,
            sweep_fixed_index: Mode::all()
                .into_iter()
                .map(|m| ModeFixedIndex { mode: names(m), fixed_index: default_fixed_index(m) })
                .collect(),
        },
        branches: BranchesInfo {
            named: BRANCH_NAMES.iter().map(|&s| s.to_owned()).collect(),
            numbered_prefix: OTHER_PREFIX.to_owned(),
        },
        specification: specification(),
        budget: super::task::budget::budget_info(),
        analysis: super::task::analysis::analysis_info(),
        design: super::task::design::design_info(),
        first_order_checks: CheckedAt::ALL
            .iter()
            .map(|c| super::analysis_response::NameMeaning { name: c.name(), meaning: c.meaning() })
            .collect(),
    }
}

fn specification() -> SpecificationInfo {
    let meaning = |d: Distribution| match d {
        Distribution::Uniform => "independent, uniform in the actuator box".to_owned(),
        Distribution::Normal => {
            format!("independent normals, σ = tolerance / {NORMAL_SIGMAS_PER_TOLERANCE}, not truncated to the box")
        }
    };
    SpecificationInfo {
        components: PoseVar::ALL.iter().map(|v| v.name().to_owned()).collect(),
        units: SpecUnits {
            length: unit(Quantity::Length, Quantity::Length.small_unit()),
            angle: unit(Quantity::Angle, Quantity::Angle.small_unit()),
        },
        distributions: Distribution::ALL
            .iter()
            .map(|&d| DistributionInfo { name: d.name().to_owned(), meaning: meaning(d) })
            .collect(),
        normal_sigmas_per_tolerance: NORMAL_SIGMAS_PER_TOLERANCE,
        quantiles: QUANTILES_PER_MILLE.iter().map(|&p| p as f64 / 1000.0).collect(),
        defaults: SpecDefaults {
            weight: DEFAULT_WEIGHT,
            exact: DEFAULT_EXACT,
            samples: DEFAULT_MONTE_CARLO_SAMPLES,
            seed: DEFAULT_SEED,
            distribution: DEFAULT_DISTRIBUTION.name().to_owned(),
            bins: DEFAULT_BINS,
        },
        limits: SpecLimits {
            half_width_range: HALF_WIDTH_RANGE,
            max_tolerance: MAX_TOLERANCE,
            weight_range: WEIGHT_RANGE,
            max_samples: MAX_MONTE_CARLO_SAMPLES,
            max_seed: MAX_SEED,
            max_bins: MAX_BINS,
        },
        paper_index_note: PAPER_INDEX_NOTE.to_owned(),
    }
}
