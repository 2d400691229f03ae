//! Line plots of a trajectory's series over time; `null` samples break
//! the lines.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::units::{self, kind_of, symbol, DisplayUnits, Kind, Unit};
use super::{draw_legend, legend_height, PlotError, Scale, Swatch};
use crate::api::TrajectoryResult;

/// What [`draw_series`] reads of a trajectory: the mode, the times and
/// the series, named and laid out as in [`TrajectoryResult`] (SI units,
/// `None` where a sample has no value).
///
/// It deserialises from a `TrajectoryResult`'s JSON, whose other fields
/// are ignored, so the page hands over a response as it came and the wasm
/// module holds no deserialiser for the whole response; natively, convert
/// with `From<TrajectoryResult>` or `From<&TrajectoryResult>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SeriesData {
    /// Mode variables.
    pub mode: [String; 3],
    /// Sample times in s.
    pub times: Vec<f64>,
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

impl From<TrajectoryResult> for SeriesData {
    fn from(t: TrajectoryResult) -> Self {
        SeriesData {
            mode: t.mode,
            times: t.times,
            inputs: t.inputs,
            q: t.q,
            pose: t.pose,
            b: t.b,
            q_dot: t.q_dot,
            q_ddot: t.q_ddot,
            pose_rates: t.pose_rates,
            pose_accelerations: t.pose_accelerations,
        }
    }
}

impl From<&TrajectoryResult> for SeriesData {
    fn from(t: &TrajectoryResult) -> Self {
        t.clone().into()
    }
}

/// Which series of a trajectory to plot. In JSON the names of
/// [`SeriesData`]'s (and [`TrajectoryResult`]'s) fields plus `parasitic`: `"inputs"`, `"q"`,
/// `"pose"`, `"parasitic"`, `"b"`, `"qDot"`, `"qDdot"`, `"poseRates"`,
/// `"poseAccelerations"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum SeriesQuantity {
    /// The three mode inputs (mm or deg).
    Inputs,
    /// Actuator coordinates q1..q3 (mm).
    Q,
    /// All six pose variables x, y, z (mm, left axis), α, β, γ (deg,
    /// right axis).
    Pose,
    /// The three pose variables not in the mode: the parasitic motion.
    Parasitic,
    /// Passive prismatic lengths b1..b3 (mm).
    B,
    /// Actuator rates (mm/s).
    QDot,
    /// Actuator accelerations (mm/s²).
    QDdot,
    /// All six pose rates (mm/s left, deg/s right).
    PoseRates,
    /// All six pose accelerations (mm/s² left, deg/s² right).
    PoseAccelerations,
}

/// Options of [`draw_series`]. In JSON: `{"quantity": "q", "pixelRatio":
/// 1}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct SeriesOptions {
    /// What to plot.
    pub quantity: SeriesQuantity,
    /// Device pixels per CSS pixel (default 1).
    #[serde(default = "super::one")]
    pub pixel_ratio: f64,
    /// Display units per kind (`{"length": "µm", "angle": "″"}`, names of
    /// `describe`'s `units.*.choices`); default: the plot's defaults.
    #[serde(default)]
    pub units: DisplayUnits,
}

impl SeriesOptions {
    /// `quantity` at pixel ratio 1.
    pub fn new(quantity: SeriesQuantity) -> Self {
        SeriesOptions { quantity, pixel_ratio: 1.0, units: DisplayUnits::default() }
    }
}

const POSE: [&str; 6] = ["x", "y", "z", "alpha", "beta", "gamma"];

/// One line: legend name, kind (selects the axis), SI samples.
struct Line {
    name: String,
    kind: Kind,
    values: Vec<Option<f64>>,
}

fn line(name: String, kind: Kind, values: Vec<Option<f64>>) -> Line {
    Line { name, kind, values }
}

/// The lines of a quantity, its title and its time-derivative order.
fn lines(traj: &SeriesData, q: SeriesQuantity) -> (Vec<Line>, &'static str, u32) {
    let legs = |prefix: &str, suffix: &str, series: &[Vec<Option<f64>>; 3]| -> Vec<Line> {
        (0..3).map(|i| line(format!("{prefix}{}{suffix}", i + 1), Kind::Length, series[i].clone())).collect()
    };
    let pose = |which: &[usize], order: u32, series: &[Vec<Option<f64>>; 6]| -> Vec<Line> {
        which
            .iter()
            .map(|&k| {
                let s = symbol(POSE[k]);
                let name = match order {
                    0 => s.to_owned(),
                    1 => format!("d{s}/dt"),
                    _ => format!("d²{s}/dt²"),
                };
                line(name, kind_of(POSE[k]), series[k].clone())
            })
            .collect()
    };
    let all: Vec<usize> = (0..6).collect();
    match q {
        SeriesQuantity::Inputs => (
            traj.mode
                .iter()
                .zip(&traj.inputs)
                .map(|(name, xs)| line(symbol(name).to_owned(), kind_of(name), xs.iter().map(|x| Some(*x)).collect()))
                .collect(),
            "Mode inputs",
            0,
        ),
        SeriesQuantity::Q => (legs("q", "", &traj.q), "Actuator coordinates", 0),
        SeriesQuantity::B => (legs("b", "", &traj.b), "Passive prismatic lengths", 0),
        SeriesQuantity::QDot => (legs("dq", "/dt", &traj.q_dot), "Actuator rates", 1),
        SeriesQuantity::QDdot => (legs("d²q", "/dt²", &traj.q_ddot), "Actuator accelerations", 2),
        SeriesQuantity::Pose => (pose(&all, 0, &traj.pose), "Pose", 0),
        SeriesQuantity::Parasitic => {
            let which: Vec<usize> = (0..6).filter(|&k| !traj.mode.iter().any(|m| m == POSE[k])).collect();
            (pose(&which, 0, &traj.pose), "Parasitic motion", 0)
        }
        SeriesQuantity::PoseRates => (pose(&all, 1, &traj.pose_rates), "Pose rates", 1),
        SeriesQuantity::PoseAccelerations => (pose(&all, 2, &traj.pose_accelerations), "Pose accelerations", 2),
    }
}

/// Range of finite values, padded by 5 %; a zero range is widened and no
/// value at all gives −1..1.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|x| x.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// Runs of consecutive finite samples as (t, shown value) points.
fn runs(times: &[f64], values: &[Option<f64>], unit: &Unit) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (t, v) in times.iter().zip(values) {
        match v.filter(|x| x.is_finite()) {
            Some(x) if t.is_finite() => current.push((*t, unit.show(x))),
            _ => {
                if !current.is_empty() {
                    out.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Plots `options.quantity` of a trajectory against time (s), on `area`
/// filled white.
///
/// Lengths are in mm (mm/s, mm/s²) on the left axis, angles in deg (deg/s,
/// deg/s²) on the right axis when both occur (their legend names end in
/// "(right)"), otherwise everything is on the left axis. A `null` sample
/// breaks its line; an isolated sample is a dot. `pose` shows all six
/// variables, `parasitic` the three the mode does not control.
///
/// # Errors
///
/// [`PlotError::Backend`] if drawing fails. Series shorter or longer than
/// `times` are cut to the shorter length.
pub fn draw_series<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    traj: &SeriesData,
    options: &SeriesOptions,
) -> Result<(), PlotError> {
    let s = Scale::new(options.pixel_ratio);
    let (lines, title, order) = lines(traj, options.quantity);
    let has = |k: Kind| lines.iter().any(|l| l.kind == k);
    // Left axis: lengths (or whatever there is); right axis: angles when
    // lengths are there too.
    let dual = has(Kind::Length) && has(Kind::Angle);
    let left_kind = if has(Kind::Length) || !has(Kind::Angle) { Kind::Length } else { Kind::Angle };
    let on_right = |l: &Line| dual && l.kind == Kind::Angle;
    let units = options.units;
    let unit_of = |l: &Line| units.of(l.kind).per_time(order);
    let left_unit = units.of(left_kind).per_time(order);
    let right_unit = units.of(Kind::Angle).per_time(order);

    let shown = |right: bool| {
        lines.iter().filter(move |l| on_right(l) == right).flat_map(move |l| {
            let u = unit_of(l);
            l.values.iter().flatten().map(move |x| u.show(*x)).collect::<Vec<_>>()
        })
    };
    let (t0, t1) = {
        let (lo, hi) = traj
            .times
            .iter()
            .filter(|t| t.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| (lo.min(*t), hi.max(*t)));
        if !(lo.is_finite() && hi.is_finite()) {
            (0.0, 1.0)
        } else if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        }
    };
    let (y0, y1) = padded_range(shown(false));
    let (r0, r1) = padded_range(shown(true));

    area.fill(&WHITE)?;
    // The legend is drawn below the chart by the module's own legend code:
    // plotters' series labels measure text through a styled DOM <span> on
    // wasm, which the page's Content-Security-Policy blocks.
    let legend: Vec<(Swatch, String)> = lines
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let style = PALETTE[k % PALETTE.len()].stroke_width(s.px(2.0));
            let name = if on_right(l) { format!("{} (right)", l.name) } else { l.name.clone() };
            let label = if l.values.iter().flatten().next().is_none() { format!("{name} (no data)") } else { name };
            (Swatch::Line(style), label)
        })
        .collect();
    let legend_x = s.ipx(64.0 + 10.0);
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (_, h) = area.dim_in_pixel();
    let (area, legend_area) = area.split_vertically(h.saturating_sub(legend_h));
    let area = &area;
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{title} ({} mode)", units::mode_name(&traj.mode)), s.font(16.0))
        .margin(s.px(10.0))
        .x_label_area_size(s.px(40.0))
        .y_label_area_size(s.px(64.0))
        .right_y_label_area_size(if dual { s.px(64.0) } else { 0 })
        .build_cartesian_2d(t0..t1, y0..y1)?
        .set_secondary_coord(t0..t1, r0..r1);
    let fmt = |x: &f64| units::tick(*x);
    // Legs' quantities are named after the leg variable; mixed pose
    // variables after their kind.
    let legs_name = match options.quantity {
        SeriesQuantity::Q => Some("q"),
        SeriesQuantity::B => Some("b"),
        SeriesQuantity::QDot => Some("dq/dt"),
        SeriesQuantity::QDdot => Some("d²q/dt²"),
        _ => None,
    };
    let quantity = match legs_name {
        Some(name) => name,
        None if left_kind == Kind::Angle => "angles",
        None => "lengths",
    };
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(format!("{quantity}{}", left_unit.bracket()))
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    if dual {
        chart
            .configure_secondary_axes()
            .y_desc(format!("angles{}", right_unit.bracket()))
            .y_label_formatter(&fmt)
            .label_style(s.font(12.0))
            .axis_desc_style(s.font(13.0))
            .draw()?;
    }

    let n = traj.times.len();
    for (k, l) in lines.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let style = colour.stroke_width(s.px(2.0));
        let u = unit_of(l);
        let values = &l.values[..l.values.len().min(n)];
        let pieces = runs(&traj.times, values, &u);
        let dot = s.px(2.5);
        // Each run is a line (or a dot if it has one sample).
        let elements: Vec<DynElement<'static, DB, (f64, f64)>> = pieces
            .into_iter()
            .map(|run| {
                if run.len() == 1 {
                    Circle::new(run[0], dot, colour.filled()).into_dyn()
                } else {
                    PathElement::new(run, style).into_dyn()
                }
            })
            .collect();
        if on_right(l) {
            chart.draw_secondary_series(elements)?;
        } else {
            chart.draw_series(elements)?;
        }
    }
    draw_legend(&legend_area, &legend, legend_x, s)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nulls_break_runs() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let v = [Some(1e-3), Some(2e-3), None, Some(4e-3), None, None];
        let r = runs(&t, &v, &Unit::of(Kind::Length));
        assert_eq!(r, vec![vec![(0.0, 1.0), (1.0, 2.0)], vec![(3.0, 4.0)]]);
    }

    #[test]
    fn ranges_are_padded() {
        assert_eq!(padded_range(std::iter::empty()), (-1.0, 1.0));
        assert_eq!(padded_range([0.0, 0.0].into_iter()), (-1.0, 1.0));
        let (lo, hi) = padded_range([1.0, 3.0].into_iter());
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 3.1).abs() < 1e-12);
    }
}
