//! A design chart (the `design` task's answer) as a heatmap: one cell per
//! design over the two parameters, coloured by one of its workspace
//! indices ([`DesignIndex`]) through the same layout and colour scale as a
//! sweep's heatmap. A design that is not a robot, or has no value of the
//! index, is a no-value cell; the hover ([`design_cell`]) reads why.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::super::units::{self, kind_of, symbol, DisplayUnits, Kind, Unit};
use super::super::{PlotError, Scale};
use super::field::{det_unit, FieldInfo};
use super::grid::CellGrid;
use super::{continuous, draw_cells, Colouring, Marks, PlotFrame, ValueRange};
use crate::api::{AxisInput, DesignIndex, DesignResult, DesignRowOut};

/// Options of [`draw_design_chart`]. In JSON: `{"index":
/// "reachableFraction", "logScale": false, "pixelRatio": 1, "units":
/// {...}, "range": "full"}`, all but `index` optional (as
/// [`HeatmapOptions`](super::HeatmapOptions)'s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct DesignChartOptions {
    /// The index to show (`describe.design.indices`).
    pub index: DesignIndex,
    /// Colour by log10 of the value (default false).
    #[serde(default)]
    pub log_scale: bool,
    /// Device pixels per CSS pixel (default 1).
    #[serde(default = "super::super::one")]
    pub pixel_ratio: f64,
    /// Display units of the axes and the values.
    #[serde(default)]
    pub units: DisplayUnits,
    /// The colour scale's range: `full` (default) or `robust`.
    #[serde(default)]
    pub range: ValueRange,
}

impl DesignChartOptions {
    /// `index` with the defaults.
    pub fn new(index: DesignIndex) -> Self {
        DesignChartOptions {
            index,
            log_scale: false,
            pixel_ratio: 1.0,
            units: DisplayUnits::default(),
            range: ValueRange::Full,
        }
    }
}

/// What a hover reads of a design chart's cell ([`design_cell`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignCell {
    /// Column of the cell (the u index).
    pub iu: usize,
    /// Row of the cell (the v index).
    pub iv: usize,
    /// `iv · u.count + iu`: the design's index in `designs`.
    pub index: usize,
    /// The two parameters' names (`describe.design.parameters`).
    pub parameters: [String; 2],
    /// The design's parameter values, SI (m or rad): what to set to load
    /// the design.
    pub values: [f64; 2],
    /// u, shown (in the frame's `uUnit`).
    pub u: f64,
    /// v, shown (in `vUnit`).
    pub v: f64,
    /// The index's value, shown (in `valueUnit`); `null` without one.
    pub value: Option<f64>,
    /// Why the design has no value (not a robot: the core's message; or
    /// no reachable cell); `null` with a value.
    pub reason: Option<String>,
    /// One line for a hover: `a = 150 mm, h = 50 mm: reachable fraction =
    /// 0.989`.
    pub text: String,
}

/// The kind of a design parameter's values, from the chart's `units`.
fn kind(name: &str) -> Result<Kind, PlotError> {
    match name {
        "length" => Ok(Kind::Length),
        "angle" => Ok(Kind::Angle),
        other => Err(PlotError::Data(format!("units: `{other}` is not length or angle"))),
    }
}

/// The axis of a chart's values (first, last, count).
fn axis(name: &str, values: &[f64]) -> Result<AxisInput, PlotError> {
    match (values.first(), values.last()) {
        (Some(&min), Some(&max)) if min.is_finite() && max.is_finite() => {
            Ok(AxisInput { min, max, count: values.len() })
        }
        _ => Err(PlotError::Data(format!("{name}: needs finite values"))),
    }
}

/// The quantity (colour bar), title and shown unit of `index` on a chart
/// of `mode`.
fn labels(index: DesignIndex, mode: &[String; 3], units: &DisplayUnits) -> Result<(String, Unit), PlotError> {
    let input = |k: usize| mode.get(k).map(String::as_str).unwrap_or("?");
    Ok(match index {
        DesignIndex::ReachableFraction | DesignIndex::ConditioningIndex => (index.label(), Unit::raw("1")),
        DesignIndex::Maximax(k) => (format!("maximax |δ{}|", symbol(input(k))), units.of(kind_of(input(k)))),
        DesignIndex::Minimax(k) => (format!("minimax |δq{}|", k + 1), units.fine(Kind::Length)),
        DesignIndex::GuaranteedTolerance(k) => (format!("tolerance of q{}", k + 1), units.fine(Kind::Length)),
        DesignIndex::MinAbsDet => ("min |det|".into(), det_unit(mode)?),
    })
}

/// Draws `chart`, a `design` task's answer, as a heatmap of
/// `options.index` over the two parameters (u to the right, v up, in
/// `options.units`: lengths in mm, angles in ° by default), laid out and
/// coloured as [`draw_heatmap`](super::draw_heatmap) draws a sweep field
/// (viridis over the designs' values, or their robust range; a constant
/// index one colour). A design without a value (its `error`, or its sweep
/// has none) is [`NO_VALUE_RGB`](super::NO_VALUE_RGB), "no value" in the
/// legend. No contour and no extreme are drawn. The frame's `field` is the
/// index's name, `uName`/`vName` the parameters'.
///
/// # Errors
///
/// [`PlotError::Data`] if `designs` does not have |u| × |v| rows, an axis
/// has no finite values, a unit is neither `length` nor `angle` or the
/// mode is not a mode (for `minAbsDet`); [`PlotError::Backend`] if
/// drawing fails.
pub fn draw_design_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &DesignResult,
    options: &DesignChartOptions,
) -> Result<PlotFrame, PlotError> {
    let s = Scale::new(options.pixel_ratio);
    let (u, v) = (axis("u", &chart.u)?, axis("v", &chart.v)?);
    let n = u.count * v.count;
    if chart.designs.len() != n {
        return Err(PlotError::Data(format!(
            "designs has {} rows, expected {} × {} = {n}",
            chart.designs.len(),
            u.count,
            v.count
        )));
    }
    let values: Vec<Option<f64>> = chart.designs.iter().map(|d| options.index.value(d)).collect();
    let status = vec![0_u8; n];
    let grid = CellGrid {
        names: chart.parameters.clone(),
        kinds: [kind(&chart.units[0])?, kind(&chart.units[1])?],
        u,
        v,
        status: &status,
        det: None,
        context: format!("({}, one sweep per design)", units::mode_name(&chart.mode)),
    };
    let (quantity, unit) = labels(options.index, &chart.mode, &options.units)?;
    let info = FieldInfo {
        grid: &values,
        quantity,
        title: format!("Design chart: {}", options.index.label()),
        unit,
        diverging: false,
        extreme: None,
    };
    let colouring = Colouring {
        log_scale: options.log_scale,
        range: options.range,
        threshold: None,
        pass_fail: false,
        extreme: false,
        field: options.index.name(),
    };
    let paint = continuous(&grid, &info, &colouring, s);
    let marks = Marks { extreme: false, pose: None, contour: false, threshold: None };
    draw_cells(area, &grid, paint, &marks, &options.units, s)
}

/// What a hover reads at pixel (`px`, `py`) of a design chart drawn with
/// `frame`: the cell by the frame's rule ([`PlotFrame::cell_at`], the one
/// the raster is painted by) and, from `row` (the design at a flat index
/// of the chart's `designs`), its parameter values, the value of the index
/// the frame drew (`frame.field`) in the frame's units, and why it has
/// none. `None` outside the grid, without that row, or for a frame that
/// is not a design chart's.
pub fn design_cell(
    frame: &PlotFrame,
    px: f64,
    py: f64,
    row: impl FnOnce(usize) -> Option<DesignRowOut>,
) -> Option<DesignCell> {
    let index = DesignIndex::from_name(frame.field.as_deref()?)?;
    let (iu, iv) = frame.cell_at(px, py)?;
    let flat = iv * frame.u.count + iu;
    let design = row(flat)?;
    let value = index.value(&design).map(|x| x * frame.value_factor);
    let guarantee = matches!(index, DesignIndex::GuaranteedTolerance(_));
    let reason = match (&design.error, value) {
        (_, Some(_)) => None,
        (Some(e), None) => Some(e.clone()),
        (None, None) if design.reachable == 0 => Some("no reachable cell in the swept region".into()),
        (None, None) if guarantee && design.guarantee_failure.is_some() => design.guarantee_failure.clone(),
        (None, None) => Some(format!("the design's sweep gives no {}", index.label())),
    };
    let (u, v) = (design.u * frame.u_factor, design.v * frame.v_factor);
    let with = units::value_suffix;
    let at = format!(
        "{} = {}{}, {} = {}{}",
        symbol(&frame.u_name),
        units::tick(u),
        with(&frame.u_unit),
        symbol(&frame.v_name),
        units::tick(v),
        with(&frame.v_unit)
    );
    let what = match (value, &reason) {
        (Some(x), _) => format!("{} = {}{}", frame.value_label, units::tick(x), with(&frame.value_unit)),
        (None, Some(r)) => format!("{}: no value ({r})", frame.value_label),
        (None, None) => format!("{}: no value", frame.value_label),
    };
    Some(DesignCell {
        iu,
        iv,
        index: flat,
        parameters: [frame.u_name.clone(), frame.v_name.clone()],
        values: [design.u, design.v],
        u,
        v,
        value,
        reason,
        text: format!("{at}: {what}"),
    })
}
