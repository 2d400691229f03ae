//! 3D view of the robot at the chosen solution, with the direct error
//! parallelepiped (the paper's Figs. 9, 11, 14 and 16).

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::units::{self, kind_of, symbol, DisplayUnits, Kind, Unit};
use super::{centred_note, draw_legend, legend_height, PlotError, Scale, Swatch};
use crate::api::{AnalysisResult, RobotPointsOut};

/// What [`draw_robot`] reads of an analysis: the mode and its inputs, the
/// robot's points and size, the chosen solution's branch and actuator
/// coordinates, and the direct error parallelepiped. SI units.
///
/// It deserialises from an `AnalysisResult`'s JSON, whose other fields are
/// ignored (error paths name the JSON fields, e.g. `points.tip[2]`), so the
/// page hands over a response as it came and the wasm module holds no
/// deserialiser for the whole response; natively, convert with
/// `From<&AnalysisResult>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(from = "AnalysisJson")]
pub struct RobotData {
    /// Mode variables.
    pub mode: [String; 3],
    /// The mode inputs.
    pub inputs: [f64; 3],
    /// Base radius `robot.a` (m): scales the tool arrow and the error box.
    pub a: f64,
    /// Top of the actuator stroke `robot.stroke[1]` (m): the rods' length.
    pub q_max: f64,
    /// The robot's points.
    pub points: RobotPointsOut,
    /// Branch name and q of `solutions[chosen]`, if there is that solution.
    pub chosen: Option<(String, [f64; 3])>,
    /// `sensitivity.direct.vertices`, in the mode's input coordinates;
    /// `None` at a direct singularity (no `direct`).
    pub error_box: Option<Vec<[f64; 3]>>,
    /// Per leg: whether `solutions[chosen].violations` names it (the leg
    /// is drawn in the error colour).
    pub violating: [bool; 3],
}

impl From<&AnalysisResult> for RobotData {
    fn from(a: &AnalysisResult) -> Self {
        RobotData {
            mode: a.mode.clone(),
            inputs: a.inputs,
            a: a.robot.a,
            q_max: a.robot.stroke[1],
            points: a.points.clone(),
            chosen: a.solutions.get(a.chosen).map(|c| (c.branch.clone(), c.q)),
            error_box: a.sensitivity.direct.as_ref().map(|d| d.vertices.clone()),
            violating: a.solutions.get(a.chosen).map_or([false; 3], |c| legs_of(c.violations.iter().map(|v| v.leg))),
        }
    }
}

/// Which of the three legs (numbered 1..3) `legs` names.
fn legs_of(legs: impl Iterator<Item = usize>) -> [bool; 3] {
    let mut out = [false; 3];
    for leg in legs {
        if let Some(v) = leg.checked_sub(1).and_then(|i| out.get_mut(i)) {
            *v = true;
        }
    }
    out
}

/// The parts of an `AnalysisResult`'s JSON that [`RobotData`] reads, at
/// their JSON paths.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct AnalysisJson {
    mode: [String; 3],
    inputs: [f64; 3],
    robot: RobotJson,
    points: RobotPointsOut,
    chosen: usize,
    solutions: Vec<SolutionJson>,
    sensitivity: SensitivityJson,
}

#[derive(Deserialize)]
struct RobotJson {
    a: f64,
    stroke: [f64; 2],
}

#[derive(Deserialize)]
struct SolutionJson {
    branch: String,
    q: [f64; 3],
    #[serde(default)]
    violations: Vec<ViolationJson>,
}

#[derive(Deserialize)]
struct ViolationJson {
    leg: usize,
}

#[derive(Deserialize)]
struct SensitivityJson {
    direct: Option<DirectJson>,
}

#[derive(Deserialize)]
struct DirectJson {
    vertices: Vec<[f64; 3]>,
}

impl From<AnalysisJson> for RobotData {
    fn from(j: AnalysisJson) -> Self {
        let mut solutions = j.solutions;
        let chosen = (j.chosen < solutions.len()).then(|| solutions.swap_remove(j.chosen));
        RobotData {
            mode: j.mode,
            inputs: j.inputs,
            a: j.robot.a,
            q_max: j.robot.stroke[1],
            points: j.points,
            violating: chosen.as_ref().map_or([false; 3], |c| legs_of(c.violations.iter().map(|v| v.leg))),
            chosen: chosen.map(|c| (c.branch, c.q)),
            error_box: j.sensitivity.direct.map(|d| d.vertices),
        }
    }
}

/// How to look at the robot. In JSON: `{"yaw": 0.6, "pitch": 0.35,
/// "errorScale": null, "inset": true, "pixelRatio": 1, "units": {"length":
/// "mm", "angle": "°"}}`, all optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct RobotView {
    /// Rotation about the vertical (robot z) axis in rad, plotters' yaw
    /// (default 0.6).
    pub yaw: f64,
    /// Elevation in rad, plotters' pitch (default 0.35).
    pub pitch: f64,
    /// Magnification of the error vectors drawn at the tool tip (m per m
    /// of error); `None` (default): the largest error is drawn as a quarter
    /// of the base radius. Used only for modes whose three inputs are
    /// lengths (x, y, z): only those errors live in the robot's space.
    pub error_scale: Option<f64>,
    /// Draw the parallelepiped in the mode's input coordinates (in
    /// `units`) in an inset at the top right, for every mode (default true).
    pub inset: bool,
    /// Device pixels per CSS pixel (see
    /// [`HeatmapOptions::pixel_ratio`](super::HeatmapOptions::pixel_ratio)).
    pub pixel_ratio: f64,
    /// Display units of the axes, the inputs and the inset (`{"length":
    /// "µm", "angle": "″"}`, names of `describe`'s `units.*.choices`);
    /// default: mm, °.
    pub units: DisplayUnits,
}

impl Default for RobotView {
    fn default() -> Self {
        RobotView {
            yaw: 0.6,
            pitch: 0.35,
            error_scale: None,
            inset: true,
            pixel_ratio: 1.0,
            units: DisplayUnits::default(),
        }
    }
}

type P3 = [f64; 3];

fn add(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn mul(k: f64, a: P3) -> P3 {
    [k * a[0], k * a[1], k * a[2]]
}

fn norm(a: P3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Robot point (m, {B}) → chart point (in `length`): plotters' y axis is
/// up, so chart (x, y, z) = robot (X, Z, Y).
fn chart_point(p: P3, length: &Unit) -> (f64, f64, f64) {
    (length.show(p[0]), length.show(p[2]), length.show(p[1]))
}

/// The 12 edges of a parallelepiped given by its 8 vertices in any order:
/// a pair is an edge iff its difference vector (up to sign) occurs for
/// exactly four pairs. Falls back to binary order (vertex index bit j =
/// sign of δq_j) if that does not give 12 edges (a degenerate box).
fn box_edges(v: &[P3]) -> Vec<(usize, usize)> {
    let binary =
        || (0..8_usize).flat_map(|i| (0..3).map(move |j| (i, i ^ (1 << j)))).filter(|(a, b)| a < b).collect::<Vec<_>>();
    if v.len() != 8 {
        return Vec::new();
    }
    let size = v.iter().map(|p| norm(*p)).fold(0.0, f64::max);
    if !(size.is_finite() && size > 0.0) {
        return binary();
    }
    let tol = 1e-6 * size;
    let pairs: Vec<(usize, usize)> = (0..8).flat_map(|a| (a + 1..8).map(move |b| (a, b))).collect();
    let diff = |(a, b): (usize, usize)| sub(v[a], v[b]);
    let same = |d: P3, e: P3| norm(sub(d, e)) <= tol || norm(add(d, e)) <= tol;
    let edges: Vec<(usize, usize)> =
        pairs.iter().copied().filter(|&p| pairs.iter().filter(|&&q| same(diff(p), diff(q))).count() == 4).collect();
    if edges.len() == 12 {
        edges
    } else {
        binary()
    }
}

const LEG_RGB: [RGBColor; 3] = [RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44)];
const TOOL_RGB: RGBColor = RGBColor(148, 0, 211);
const ERROR_RGB: RGBColor = RGBColor(220, 20, 60);

/// Draws the robot at its chosen solution in 3D, axes in the view's length
/// unit (robot z up), on `area` filled white.
///
/// Drawn: the base triangle through `points.base`; each rod along z_B from
/// A_i to A_i + q_max z_B (thin grey, [`RobotData::q_max`]) with its
/// extended part A_i → S_i in the leg's colour (a leg that violates a
/// limit, [`RobotData::violating`], in the error colour, thicker, and so
/// named in the legend); the spherical joints S_i;
/// the moving star T → S_i; the tool T → P (or a short normal arrow if the
/// tool length is 0). The direct error parallelepiped
/// ([`RobotData::error_box`], in the mode's input coordinates): for a
/// mode whose inputs are all lengths, at the tip, magnified by
/// [`RobotView::error_scale`]; for every mode, in an inset with axes δ(input)
/// in mm / deg ([`RobotView::inset`]). At a direct singularity (no
/// error box) the inset says so.
///
/// # Errors
///
/// [`PlotError::Data`] if a point is not finite; [`PlotError::Backend`] if
/// drawing fails.
pub fn draw_robot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &RobotData,
    view: &RobotView,
) -> Result<(), PlotError> {
    let s = Scale::new(view.pixel_ratio);
    let pts = &data.points;
    let q_max = data.q_max;
    let z_b = [0.0, 0.0, 1.0];

    let rod_tops: Vec<P3> = (0..3)
        .map(|i| {
            let q_i = (pts.spherical[i][2] - pts.base[i][2]).max(q_max);
            add(pts.base[i], mul(q_i, z_b))
        })
        .collect();
    let tool_len = norm(sub(pts.tip, pts.centre));
    let arrow = if tool_len > 1e-9 { pts.tip } else { add(pts.centre, mul(0.3 * data.a.abs().max(1e-3), pts.normal)) };

    // Errors at the tip, for modes in x, y, z only.
    let direct = data.error_box.as_ref();
    let axes: Option<[usize; 3]> = {
        let pos = |name: &str| data.mode.iter().position(|m| m == name);
        match (pos("x"), pos("y"), pos("z")) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        }
    };
    let tip_box: Option<(Vec<P3>, f64)> = match (direct, axes) {
        (Some(vertices), Some([ix, iy, iz])) if vertices.len() == 8 => {
            let as_xyz: Vec<P3> = vertices.iter().map(|e| [e[ix], e[iy], e[iz]]).collect();
            let largest = as_xyz.iter().map(|e| norm(*e)).fold(0.0, f64::max);
            let scale = match view.error_scale {
                Some(k) if k.is_finite() && k > 0.0 => k,
                _ if largest > 0.0 => 0.25 * data.a.abs().max(1e-3) / largest,
                _ => 1.0,
            };
            let corners = as_xyz.iter().map(|e| add(pts.tip, mul(scale, *e))).collect();
            Some((corners, scale))
        }
        _ => None,
    };

    // A cube around everything, so the three axes have the same scale.
    let mut all: Vec<P3> = Vec::new();
    all.extend(pts.base);
    all.extend(pts.spherical);
    all.extend(rod_tops.iter().copied());
    all.extend([pts.centre, pts.tip, arrow]);
    if let Some((corners, _)) = &tip_box {
        all.extend(corners.iter().copied());
    }
    if all.iter().flatten().any(|x| !x.is_finite()) {
        return Err(PlotError::Data("a robot point is not finite".into()));
    }
    let lo = (0..3).map(|k| all.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min));
    let hi = (0..3).map(|k| all.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max));
    let (lo, hi): (Vec<f64>, Vec<f64>) = (lo.collect(), hi.collect());
    let half = (0..3).map(|k| (hi[k] - lo[k]) / 2.0).fold(0.0, f64::max).max(1e-3) * 1.08;
    let mid = |k: usize| (lo[k] + hi[k]) / 2.0;
    let length = view.units.of(Kind::Length);
    let range = |k: usize| length.show(mid(k) - half)..length.show(mid(k) + half);

    let chosen = data.chosen.as_ref();
    let inputs: Vec<String> = data
        .mode
        .iter()
        .zip(data.inputs)
        .map(|(name, x)| {
            let u = view.units.of(kind_of(name));
            format!("{} = {} {}", symbol(name), units::tick(u.show(x)), u.label)
        })
        .collect();
    let title = format!(
        "{} mode{}: {}",
        units::mode_name(&data.mode),
        chosen.map(|(branch, _)| format!(", {branch} branch")).unwrap_or_default(),
        inputs.join(", ")
    );

    let base_style = RGBColor(80, 80, 80).stroke_width(s.px(2.0));
    let rod_style = RGBColor(190, 190, 190).stroke_width(s.px(3.0));
    // A leg that violates a limit is drawn in the error colour, thicker.
    let leg_style = |i: usize| {
        if data.violating[i] {
            ERROR_RGB.stroke_width(s.px(6.0))
        } else {
            LEG_RGB[i].stroke_width(s.px(4.0))
        }
    };
    let star_style = BLACK.stroke_width(s.px(2.0));
    let tool_style = TOOL_RGB.stroke_width(s.px(2.0));
    let error_style = ERROR_RGB.stroke_width(s.px(1.5));
    let mut legend: Vec<(Swatch, String)> =
        vec![(Swatch::Line(base_style), "base".into()), (Swatch::Line(rod_style), "rods (stroke)".into())];
    for i in 0..3 {
        let q =
            chosen.map_or_else(String::new, |(_, q)| format!(" = {} {}", units::tick(length.show(q[i])), length.label));
        let flag = if data.violating[i] { " — violates a limit" } else { "" };
        legend.push((Swatch::Line(leg_style(i)), format!("q{}{q}{flag}", i + 1)));
    }
    legend.push((Swatch::Line(star_style), "moving star".into()));
    legend.push((Swatch::Line(tool_style), if tool_len > 1e-9 { "tool" } else { "normal m" }.into()));
    if let Some((_, scale)) = &tip_box {
        legend.push((Swatch::Line(error_style), format!("direct errors ×{}", units::tick(*scale))));
    }
    area.fill(&WHITE)?;
    let (_, h) = area.dim_in_pixel();
    let legend_x = s.ipx(8.0);
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (chart_area, legend_area) = area.split_vertically(h.saturating_sub(legend_h));

    let mut chart = ChartBuilder::on(&chart_area).caption(title, s.font(16.0)).margin(s.px(10.0)).build_cartesian_3d(
        range(0),
        range(2),
        range(1),
    )?;
    let (yaw, pitch) =
        (if view.yaw.is_finite() { view.yaw } else { 0.6 }, if view.pitch.is_finite() { view.pitch } else { 0.35 });
    chart.with_projection(|mut p| {
        p.yaw = yaw;
        p.pitch = pitch;
        p.scale = 0.85;
        p.into_matrix()
    });
    let fmt = |x: &f64| units::tick(*x);
    chart
        .configure_axes()
        .label_style(s.font(11.0))
        .x_formatter(&fmt)
        .y_formatter(&fmt)
        .z_formatter(&fmt)
        .max_light_lines(2)
        .tick_size(s.px(4.0))
        .draw()?;

    let line = |points: Vec<P3>, style: ShapeStyle| {
        PathElement::new(points.into_iter().map(|p| chart_point(p, &length)).collect::<Vec<_>>(), style)
    };

    let mut triangle = pts.base.to_vec();
    triangle.push(pts.base[0]);
    chart.draw_series(std::iter::once(line(triangle, base_style)))?;
    chart.draw_series((0..3).map(|i| line(vec![pts.base[i], rod_tops[i]], rod_style)))?;
    for (i, colour) in LEG_RGB.iter().enumerate() {
        chart.draw_series([line(vec![pts.base[i], pts.spherical[i]], leg_style(i))])?;
        chart.draw_series([Circle::new(chart_point(pts.spherical[i], &length), s.px(4.0), colour.filled())])?;
    }
    chart.draw_series((0..3).map(|i| line(vec![pts.centre, pts.spherical[i]], star_style)))?;
    chart.draw_series([Circle::new(chart_point(pts.centre, &length), s.px(3.0), BLACK.filled())])?;
    chart.draw_series([line(vec![pts.centre, arrow], tool_style)])?;
    chart.draw_series([Circle::new(chart_point(arrow, &length), s.px(3.0), TOOL_RGB.filled())])?;
    if let Some((corners, _)) = &tip_box {
        chart.draw_series(
            box_edges(corners).into_iter().map(|(a, b)| line(vec![corners[a], corners[b]], error_style)),
        )?;
    }

    let axis_font = s.font(13.0);
    let (xr, yr, zr) = (range(0), range(2), range(1));
    chart.draw_series([
        Text::new(format!("X{}", length.bracket()), (xr.end, yr.start, zr.start), axis_font.clone()),
        Text::new(format!("Y{}", length.bracket()), (xr.start, yr.start, zr.end), axis_font.clone()),
        Text::new(format!("Z{}", length.bracket()), (xr.start, yr.end, zr.start), axis_font),
    ])?;
    draw_legend(&legend_area, &legend, legend_x, s)?;

    if view.inset {
        draw_inset(&chart_area, data, &view.units, s)?;
    }
    Ok(())
}

/// The direct error parallelepiped in the mode's input coordinates, in a
/// box at the top right of `area`.
fn draw_inset<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &RobotData,
    units: &DisplayUnits,
    s: Scale,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let (iw, ih) = ((w as f64 * 0.34) as u32, (h as f64 * 0.4) as u32);
    if iw < s.px(60.0) || ih < s.px(60.0) {
        return Ok(());
    }
    let top = s.px(30.0);
    let inset = area.clone().shrink((w - iw - s.px(6.0), top), (iw, ih));
    inset.fill(&WHITE)?;
    inset.draw(&Rectangle::new([(0, 0), (iw as i32 - 1, ih as i32 - 1)], BLACK.stroke_width(1)))?;
    let names: Vec<String> = data.mode.iter().map(|m| format!("δ{}", symbol(m))).collect();
    let Some(vertices) = data.error_box.as_ref() else {
        return centred_note(&inset, "direct singularity: errors unbounded", s);
    };
    if vertices.len() != 8 {
        return centred_note(&inset, "no error parallelepiped", s);
    }
    let unit: Vec<Unit> = data.mode.iter().map(|m| units.of(kind_of(m))).collect();
    let shown: Vec<P3> =
        vertices.iter().map(|e| [unit[0].show(e[0]), unit[1].show(e[1]), unit[2].show(e[2])]).collect();
    if shown.iter().flatten().any(|x| !x.is_finite()) {
        return Err(PlotError::Data("an error vertex is not finite".into()));
    }
    // Input k on chart axis: z (if an input) up, the others across.
    let up = data.mode.iter().position(|m| m == "z").unwrap_or(2);
    let across: Vec<usize> = (0..3).filter(|&k| k != up).collect();
    let order = [across[0], up, across[1]];
    let mut r: Vec<f64> = order
        .iter()
        .map(|&k| shown.iter().map(|p| p[k].abs()).fold(0.0, f64::max) * 1.15)
        .map(|x| if x > 0.0 { x } else { 1.0 })
        .collect();
    let kinds: Vec<Kind> = data.mode.iter().map(|m| kind_of(m)).collect();
    if kinds.iter().all(|k| *k == kinds[0]) {
        // Same units: keep the true shape.
        let m = r.iter().copied().fold(0.0, f64::max);
        r = vec![m; 3];
    }
    let mut chart = ChartBuilder::on(&inset)
        .caption(format!("direct errors ({})", names.join(", ")), s.font(12.0))
        .margin(s.px(4.0))
        .build_cartesian_3d(-r[0]..r[0], -r[1]..r[1], -r[2]..r[2])?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.75;
        p.into_matrix()
    });
    let fmt = |x: &f64| units::tick(*x);
    chart
        .configure_axes()
        .label_style(s.font(10.0))
        .x_formatter(&fmt)
        .y_formatter(&fmt)
        .z_formatter(&fmt)
        .x_labels(3)
        .y_labels(3)
        .z_labels(3)
        .max_light_lines(0)
        .draw()?;
    let at = |p: P3| (p[order[0]], p[order[1]], p[order[2]]);
    let style = ERROR_RGB.stroke_width(s.px(1.5));
    chart.draw_series(
        box_edges(&shown).into_iter().map(|(a, b)| PathElement::new(vec![at(shown[a]), at(shown[b])], style)),
    )?;
    let label = |k: usize| format!("{}{}", names[k], unit[k].bracket());
    let font = s.font(11.0);
    chart.draw_series([
        Text::new(label(order[0]), (r[0], -r[1], -r[2]), font.clone()),
        Text::new(label(order[1]), (-r[0], r[1], -r[2]), font.clone()),
        Text::new(label(order[2]), (-r[0], -r[1], r[2]), font),
    ])?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheared_box() -> Vec<P3> {
        let e = [[1.0, 0.2, 0.0], [0.3, 2.0, 0.1], [0.0, -0.4, 0.5]];
        (0..8)
            .map(|i| {
                let s = |j: usize| if i & (1 << j) != 0 { 1.0 } else { -1.0 };
                (0..3).fold([0.0; 3], |acc, j| add(acc, mul(s(j), e[j])))
            })
            .collect()
    }

    #[test]
    fn edges_of_a_box_in_binary_order() {
        let mut edges = box_edges(&sheared_box());
        edges.sort_unstable();
        let mut expected: Vec<(usize, usize)> =
            (0..8_usize).flat_map(|i| (0..3).map(move |j| (i, i ^ (1 << j)))).filter(|(a, b)| a < b).collect();
        expected.sort_unstable();
        assert_eq!(edges, expected);
    }

    #[test]
    fn edges_do_not_depend_on_vertex_order() {
        let v = sheared_box();
        let perm = [5, 2, 7, 0, 3, 6, 1, 4];
        let shuffled: Vec<P3> = perm.iter().map(|&i| v[i]).collect();
        let edges = box_edges(&shuffled);
        assert_eq!(edges.len(), 12);
        for (a, b) in edges {
            let (i, j) = (perm[a], perm[b]);
            assert_eq!((i ^ j).count_ones(), 1, "{i} {j} is not an edge");
        }
    }
}
