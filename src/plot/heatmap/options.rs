//! Options of a heatmap ([`HeatmapOptions`], [`Marks`]) and their JSON.

use serde::{Deserialize, Serialize};

use super::super::units::DisplayUnits;
use super::HeatmapField;

/// Which values the colour scale spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum ValueRange {
    /// From the smallest to the largest value of the reachable cells.
    #[default]
    Full,
    /// From the 2nd to the 98th percentile of the reachable cells' finite
    /// values (linear interpolation between order statistics: the
    /// p-quantile of n sorted values x₀ ≤ … ≤ xₙ₋₁ is x_⌊h⌋ + (h − ⌊h⌋)
    /// (x_⌊h⌋₊₁ − x_⌊h⌋) at h = (n − 1) p), taken of log10 of the positive
    /// values on a log scale and of |det| (symmetric) for det. Cells beyond
    /// an end take its colour; an end that clips a value is marked on the
    /// colour bar (a triangle and a `≤` / `≥` label).
    Robust,
}

/// What to draw over the cells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct Marks {
    /// The field's maximax (`directMax[k]`, `planarNorm`) or minimax
    /// (`inverseMax[k]`) point from the sweep, if it has one (default true).
    pub extreme: bool,
    /// The current pose as `[u, v]` in SI units (m, rad), or none.
    pub pose: Option<[f64; 2]>,
    /// The det = 0 contour of the mode matrix (default true).
    pub contour: bool,
    /// A level of the shown field (SI, in the field's unit) whose contour
    /// is drawn, e.g. the actuator tolerance the user has on an actuator
    /// field; default none. On `guaranteed` (s*, the scale of the box s·w)
    /// it is an actuator accuracy a on every leg, drawn at s* = a / min w
    /// with the sweep's `guarantee.weights` (where the box of a lies inside
    /// s*·w: a sufficient test, exact for equal weights).
    pub threshold: Option<f64>,
}

impl Default for Marks {
    fn default() -> Self {
        Marks { extreme: true, pose: None, contour: true, threshold: None }
    }
}

/// Options of [`draw_heatmap`](super::draw_heatmap). In JSON:
/// `{"field": ..., "marks": {...}, "logScale": false, "passFail": false,
/// "pixelRatio": 1, "units": {"length": "µm", "angle": "″"}, "range":
/// "full"}`; all but `field` optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct HeatmapOptions {
    /// The grid to show.
    pub field: HeatmapField,
    /// Markers and contour.
    #[serde(default)]
    pub marks: Marks,
    /// Colour by log10 of the value (ignored for `det`; values ≤ 0 get the
    /// lowest colour). Default false.
    #[serde(default)]
    pub log_scale: bool,
    /// Colour the cells with a value by whether it reaches
    /// `marks.threshold`: at least the threshold [`PASS_RGB`](super::PASS_RGB),
    /// below it [`FAIL_RGB`](super::FAIL_RGB). Ignored without a
    /// threshold. Default false.
    #[serde(default)]
    pub pass_fail: bool,
    /// Device pixels per CSS pixel: fonts, lines and markers scale by it,
    /// so a canvas whose backing store is `devicePixelRatio` × its CSS size
    /// looks the same as at ratio 1, only sharper. Default 1.
    #[serde(default = "super::super::one")]
    pub pixel_ratio: f64,
    /// Display units (default: axes in mm and °, each field in its own
    /// default; see [`DisplayUnits`]).
    #[serde(default)]
    pub units: DisplayUnits,
    /// The colour scale's range: `full` (default) or `robust`.
    #[serde(default)]
    pub range: ValueRange,
}

impl HeatmapOptions {
    /// `field` with the default marks, linear colours over the full range,
    /// pixel ratio 1, default units.
    pub fn new(field: HeatmapField) -> Self {
        HeatmapOptions {
            field,
            marks: Marks::default(),
            log_scale: false,
            pass_fail: false,
            pixel_ratio: 1.0,
            units: DisplayUnits::default(),
            range: ValueRange::Full,
        }
    }
}
