//! Heatmap of one sweep grid over the (u, v) plane, with the det = 0 locus,
//! unreachable cells, the maximax/minimax point and the current pose.
//!
//! The cells are one raster blit (one pixel buffer the size of the plot
//! area), not one rectangle per cell. The returned [`PlotFrame`] maps pixels
//! to (u, v) and grid cells, so the page can hover and click.
//!
//! This file lays the plot out and draws it; the parts each have a module:
//! `data` (what is read of a sweep), `field` (which grid, its names and
//! labels), `options`, `frame` (pixels ↔ cells), `colour`, `contour`,
//! `grid` (what the layout reads of its data: a sweep's or a design
//! chart's cells), `categorical` (a per-cell field of category indices,
//! e.g. the dominant error source, drawn in a discrete palette by the same
//! layout) and `design` (a design chart's index over its two parameters,
//! by the same layout and colour scale).

use plotters::backend::RGBPixel;
use plotters::coord::Shift;
use plotters::prelude::*;

mod bar;
mod categorical;
mod colour;
mod contour;
mod data;
mod design;
mod field;
mod frame;
mod grid;
mod options;

use categorical::draw_dominant;
pub use categorical::{draw_categorical_heatmap, CategoricalField, CategoricalOptions, CATEGORY_RGB};
pub use colour::{
    DIRECT_SINGULAR_RGB, EXTREME_RGB, FAIL_RGB, NO_VALUE_RGB, PASS_RGB, POSE_RGB, SINGULAR_RGB, THRESHOLD_RGB,
    UNREACHABLE_RGB,
};
pub use data::{field_value, HeatmapData};
pub use design::{design_cell, draw_design_chart, DesignCell, DesignChartOptions};
pub use field::HeatmapField;
pub use frame::{CellReadout, ColourRange, PlotFrame};
pub use options::{HeatmapOptions, Marks, ValueRange};

use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::units::{self, symbol, DisplayUnits};
use super::{
    centred_note, draw_extreme_marker, draw_legend, draw_pose_marker, legend_height, rgb, PlotError, Scale, Swatch,
};
use bar::{bar_ticks, bar_width, description, draw_colour_bar};
use colour::{cell_colour, constant_value, pass_fail_colour, unreachable, ColourScale, Fit};
use contour::{det_contour, level_contour};
use field::{describe, FieldInfo};
use frame::edges;
use grid::CellGrid;

use crate::api::Extreme;

/// Width of the y label area in CSS pixels.
const LEFT_LABELS: f64 = 70.0;

/// Blits an RGB image (`w × h`, computed per pixel) at the top-left of
/// `area`.
fn blit<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (w, h): (usize, usize),
    pixel: impl Fn(usize, usize) -> Option<[u8; 3]>,
) -> Result<(), PlotError> {
    if w == 0 || h == 0 {
        return Ok(());
    }
    let mut buf = vec![255_u8; w * h * 3];
    for j in 0..h {
        for i in 0..w {
            if let Some(c) = pixel(i, j) {
                let o = 3 * (j * w + i);
                buf[o..o + 3].copy_from_slice(&c);
            }
        }
    }
    let image = BitMapElement::<_, RGBPixel>::with_owned_buffer((0, 0), (w as u32, h as u32), buf)
        .ok_or_else(|| PlotError::Backend("raster buffer too small".into()))?;
    area.draw(&image)?;
    Ok(())
}

/// Draws a heatmap of `options.field` over the sweep's (u, v) grid and
/// returns where the cells are.
///
/// Fills `area` white (after checking the data), then lays out: the title
/// on top (wrapped onto more lines, and smaller, when the canvas is too
/// narrow for it); the cells (u to the right, v up, axes in
/// `options.units` after `sweep.axisNames`, as many ticks as the width and
/// height hold); a colour bar on the right whose label names the quantity
/// and its unit (every field states one: mm or ° for direct errors after
/// the input's kind, µm and µm³ for inverse errors by default, the
/// chosen units with `options.units`, the SI unit of
/// [`mode_det_unit`](crate::api::units::mode_det_unit) for det, `1` for a
/// plain number); a legend row at the bottom for the categories that
/// occur. Cell colours: status 2..=5 [`UNREACHABLE_RGB`], status 1
/// [`SINGULAR_RGB`], status 6 [`DIRECT_SINGULAR_RGB`], a `null` value in a
/// status-0 cell [`NO_VALUE_RGB`], else the colour scale (blue–white–red
/// about 0 for det, viridis otherwise) over the reachable cells' values,
/// their full range or with `range: robust` their 2nd to 98th percentile
/// (the clipped ends marked on the bar). A constant field (every
/// reachable value equal to within a relative 1e-12 or an absolute
/// 1e-300) is one colour, its bar says `constant: <value> <unit>`, no
/// extreme is marked and the frame's `constant` is true. A log scale's
/// ticks are decades (and 2·, 5·10^k over few decades). The det = 0
/// contour is drawn in [`SINGULAR_RGB`] whatever the field. With
/// `marks.threshold` (on `guaranteed` an actuator accuracy, drawn at
/// a / min w: [`Marks::threshold`]) the contour field = threshold is drawn in
/// [`THRESHOLD_RGB`], and with `passFail` too the cells with a value are
/// [`PASS_RGB`] (at least the threshold) or [`FAIL_RGB`] (below), the
/// legend says which, and the colour bar is left out. The pose marker is
/// an outline, so the cell under it (a singular one too) shows its colour.
///
/// # Errors
///
/// [`PlotError::InvalidOption`] for a `directMax`/`inverseMax` index above
/// 2; [`PlotError::Data`] if a grid's length is not u.count × v.count or an
/// axis range is not finite; [`PlotError::Backend`] if drawing fails.
pub fn draw_heatmap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweep: &HeatmapData,
    options: &HeatmapOptions,
) -> Result<PlotFrame, PlotError> {
    if let HeatmapField::Dominant(k) = options.field {
        return draw_dominant(area, sweep, k, options);
    }
    let s = Scale::new(options.pixel_ratio);
    let info = describe(sweep, options.field, &options.units)?;
    sweep.cell_count(info.grid)?;
    let grid = sweep.cells(&options.units);
    let colouring = Colouring {
        log_scale: options.log_scale,
        range: options.range,
        threshold: field::threshold_level(sweep, options.field, options.marks.threshold),
        pass_fail: options.pass_fail,
        extreme: options.marks.extreme,
        field: options.field.name(),
    };
    let paint = continuous(&grid, &info, &colouring, s);
    draw_cells(area, &grid, paint, &options.marks, &options.units, s)
}

/// How [`continuous`] colours a field's values.
struct Colouring {
    /// Colour by log10 of the value.
    log_scale: bool,
    /// The colour scale's range.
    range: ValueRange,
    /// A level whose contour is drawn (SI).
    threshold: Option<f64>,
    /// Colour by pass/fail at the threshold.
    pass_fail: bool,
    /// Mark the field's extreme.
    extreme: bool,
    /// The field's name for the [`PlotFrame`].
    field: String,
}

/// The paint of a continuous field `info` over `grid` (whose cells it has,
/// checked by the caller), as [`draw_heatmap`] documents it: the colour
/// scale over the reachable cells' values, a constant field one colour,
/// pass/fail at a threshold, the threshold's contour and the extreme.
fn continuous<'a>(grid: &CellGrid<'_>, info: &'a FieldInfo<'a>, c: &Colouring, s: Scale) -> Paint<'a> {
    let n = info.grid.len();
    let status = grid.status;
    let reachable = |i: &usize| status[*i] <= 1;
    let values = || (0..n).filter(reachable).filter_map(|i| info.grid[i]);
    let constant = constant_value(values());
    let fit = match constant {
        Some(c) => Some(Fit {
            scale: ColourScale::Flat { value: info.unit.show(c), diverging: info.diverging },
            clipped_low: false,
            clipped_high: false,
        }),
        None => ColourScale::fit(
            values().map(|x| info.unit.show(x)),
            info.diverging,
            c.log_scale,
            c.range == ValueRange::Robust,
        ),
    };

    let threshold = c.threshold.filter(|t| t.is_finite());
    let pass_fail = threshold.filter(|_| c.pass_fail);
    let level = threshold.map(|t| level_contour(grid, info.grid, t)).unwrap_or_default();
    let unit_suffix = info.unit.suffix();
    let mut legend: Vec<(Swatch, String)> = Vec::new();
    if let Some(t) = pass_fail {
        let t = units::tick(info.unit.show(t));
        legend.push((Swatch::Square(PASS_RGB), format!("≥ {t}{unit_suffix} (pass)")));
        legend.push((Swatch::Square(FAIL_RGB), format!("< {t}{unit_suffix} (fail)")));
    }
    if let Some(t) = threshold.filter(|_| !level.is_empty()) {
        let style = rgb(THRESHOLD_RGB).stroke_width(s.px(2.0));
        legend.push((
            Swatch::Line(style),
            format!("{} = {}{unit_suffix}", info.quantity, units::tick(info.unit.show(t))),
        ));
    }
    // A constant field has no place of its own: no extreme is marked.
    let extreme = info.extreme.filter(|_| c.extreme && constant.is_none()).map(|(e, name)| {
        let value = units::tick(info.unit.show(e.value));
        (e, format!("{name} {value}{unit_suffix}"))
    });
    let colours: Vec<[u8; 3]> = (0..n)
        .map(|i| match pass_fail {
            Some(t) => pass_fail_colour(status[i], info.grid[i], t),
            None => cell_colour(status[i], info.grid[i].map(|x| info.unit.show(x)), fit.as_ref().map(|f| &f.scale)),
        })
        .collect();
    let colour_range = fit.as_ref().filter(|_| pass_fail.is_none()).map(|f| {
        let (min, max) = f.scale.value_range();
        ColourRange { min, max, log: f.scale.is_log(), clipped_low: f.clipped_low, clipped_high: f.clipped_high }
    });
    Paint {
        title: info.title.clone(),
        colours,
        legend,
        no_value: (0..n).any(|i| status[i] == 0 && info.grid[i].filter(|x| x.is_finite()).is_none()),
        level,
        extreme,
        bar: ColourBar::Scale { fit, info, drawn: pass_fail.is_none() },
        value: (info.unit.factor, info.unit.label.clone(), info.quantity.clone()),
        categories: None,
        field: Some(c.field.clone()),
        constant: constant.is_some(),
        colour_range,
    }
}

/// What a heatmap's cells show: their colours (one per cell), what
/// explains them (legend entries, a colour bar) and what a hover reads.
struct Paint<'a> {
    /// The title before the mode and fixed input.
    title: String,
    /// Per cell, index `iv · u.count + iu`.
    colours: Vec<[u8; 3]>,
    /// Legend entries before the status entries.
    legend: Vec<(Swatch, String)>,
    /// Whether a status-0 cell has no value ("no value" in the legend).
    no_value: bool,
    /// The threshold contour, drawn in [`THRESHOLD_RGB`].
    level: Vec<[(f64, f64); 2]>,
    /// The extreme to mark, with its legend text.
    extreme: Option<(Extreme, String)>,
    /// The colour bar on the right.
    bar: ColourBar<'a>,
    /// The [`PlotFrame`]'s value factor, unit and label.
    value: (f64, String, String),
    /// The [`PlotFrame`]'s category names (a categorical field).
    categories: Option<Vec<String>>,
    /// The [`PlotFrame`]'s field name.
    field: Option<String>,
    /// The [`PlotFrame`]'s `constant`.
    constant: bool,
    /// The [`PlotFrame`]'s colour range.
    colour_range: Option<ColourRange>,
}

/// The right-hand side of a heatmap.
enum ColourBar<'a> {
    /// A colour bar of this fit ("no data" without one); not `drawn`, its
    /// room is left blank (the legend explains the colours), so the plot
    /// area stays where it was.
    Scale { fit: Option<Fit>, info: &'a FieldInfo<'a>, drawn: bool },
    /// No bar: the cells take the width but for a margin for the last
    /// tick label.
    None,
}

/// The title in lines that fit `width` device pixels, and their font size
/// (CSS px): whole at 16 px if it fits; else split before the parenthesis
/// and wrapped at spaces; at 13 px if a line still does not fit.
fn title_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    width: u32,
    s: Scale,
) -> Result<(Vec<String>, f64), PlotError> {
    let fits = |text: &str, size: f64| -> Result<bool, PlotError> {
        Ok(area.estimate_text_size(text, &s.font(size))?.0 <= width)
    };
    if fits(title, 16.0)? {
        return Ok((vec![title.to_owned()], 16.0));
    }
    let parts: Vec<&str> = match title.find(" (") {
        Some(k) => vec![&title[..k], &title[k + 1..]],
        None => vec![title],
    };
    for size in [16.0, 13.0, 11.0] {
        let mut lines: Vec<String> = Vec::new();
        for part in &parts {
            let mut line = String::new();
            for word in part.split(' ') {
                let candidate = if line.is_empty() { word.to_owned() } else { format!("{line} {word}") };
                if line.is_empty() || fits(&candidate, size)? {
                    line = candidate;
                } else {
                    lines.push(std::mem::replace(&mut line, word.to_owned()));
                }
            }
            lines.push(line);
        }
        let all_fit = lines.iter().map(|l| fits(l, size)).collect::<Result<Vec<_>, _>>()?.iter().all(|b| *b);
        if all_fit || size == 11.0 {
            return Ok((lines, size));
        }
    }
    Ok((vec![title.to_owned()], 11.0))
}

/// Lays out and draws a heatmap whose cells `paint` colours: the title,
/// the raster, the det = 0 contour (if `marks.contour`), the threshold
/// contour, the extreme and pose markers, the axes (in `units`), the
/// colour bar and the legend (`paint`'s entries, the statuses that occur,
/// "no value", the extreme, the pose). Fills `area` white.
fn draw_cells<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweep: &CellGrid<'_>,
    paint: Paint<'_>,
    marks: &Marks,
    units: &DisplayUnits,
    s: Scale,
) -> Result<PlotFrame, PlotError> {
    let n = paint.colours.len();
    let [u_kind, v_kind] = sweep.kinds;
    let (uu, vu) = (units.of(u_kind), units.of(v_kind));
    let (u_left, u_right) = edges(&sweep.u, u_kind)?;
    let (v_bottom, v_top) = edges(&sweep.v, v_kind)?;
    let segments = if marks.contour { det_contour(sweep) } else { Vec::new() };

    let mut legend = paint.legend;
    if sweep.status.iter().any(|&st| unreachable(st)) {
        legend.push((Swatch::Square(UNREACHABLE_RGB), "unreachable".into()));
    }
    if !segments.is_empty() || sweep.status.contains(&1) {
        legend.push((Swatch::Square(SINGULAR_RGB), "IKS (det = 0)".into()));
    }
    if sweep.status.contains(&6) {
        legend.push((Swatch::Square(DIRECT_SINGULAR_RGB), "direct singularity".into()));
    }
    if paint.no_value {
        legend.push((Swatch::Square(NO_VALUE_RGB), "no value".into()));
    }
    if let Some((_, text)) = &paint.extreme {
        legend.push((Swatch::Extreme, text.clone()));
    }
    if marks.pose.is_some() {
        legend.push((Swatch::Pose, "pose".into()));
    }

    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    let legend_x = if w > s.px(560.0) { s.ipx(LEFT_LABELS + 8.0) } else { s.ipx(8.0) };
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (upper, legend_area) = area.split_vertically(h.saturating_sub(legend_h));

    let title = format!("{} {}", paint.title, sweep.context);
    let (lines, title_size) = title_lines(area, &title, w.saturating_sub(s.px(16.0)), s)?;
    let line_h = s.px(title_size * 1.3);
    let title_h = line_h * lines.len() as u32 + s.px(6.0);
    let (title_area, body) = upper.split_vertically(title_h);
    let title_font = s.font(title_size).pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in lines.iter().enumerate() {
        let y = s.ipx(4.0) + (k as u32 * line_h) as i32;
        title_area.draw(&Text::new(line.clone(), (w as i32 / 2, y), title_font.clone()))?;
    }

    // The bar's ticks and width, for the plot height the chart will get.
    let (margin, x_labels_h) = (s.px(8.0), s.px(46.0));
    let plot_h = f64::from(body.dim_in_pixel().1.saturating_sub(2 * margin + x_labels_h));
    let (ticks, bar_w) = match &paint.bar {
        ColourBar::Scale { fit: Some(fit), .. } => {
            let ticks = bar_ticks(fit, plot_h, s);
            let bar_w = bar_width(area, &ticks, s)?;
            (ticks, bar_w)
        }
        ColourBar::Scale { fit: None, .. } => (Vec::new(), s.px(70.0)),
        ColourBar::None => (Vec::new(), s.px(16.0)),
    };
    let (chart_area, bar_area) = body.split_horizontally(w.saturating_sub(bar_w));
    let left_labels = s.px(if w > s.px(560.0) { LEFT_LABELS } else { LEFT_LABELS - 14.0 });
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(margin)
        .x_label_area_size(x_labels_h)
        .y_label_area_size(left_labels)
        .build_cartesian_2d(uu.show(u_left)..uu.show(u_right), vu.show(v_bottom)..vu.show(v_top))?;

    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (value_factor, value_unit, value_label) = paint.value;
    let frame = PlotFrame {
        left: xr.start,
        right: xr.end - 1,
        top: yr.start,
        bottom: yr.end - 1,
        u_left,
        u_right,
        v_top,
        v_bottom,
        u: sweep.u,
        v: sweep.v,
        u_name: sweep.names[0].clone(),
        v_name: sweep.names[1].clone(),
        u_factor: uu.factor,
        u_unit: uu.label.clone(),
        v_factor: vu.factor,
        v_unit: vu.label.clone(),
        value_factor,
        value_unit,
        value_label,
        categories: paint.categories,
        field: paint.field,
        constant: paint.constant,
        colour_range: paint.colour_range,
    };

    // Cells: one blit.
    let colours = paint.colours;
    let pw = usize::try_from(frame.right - frame.left + 1).unwrap_or(0);
    let ph = usize::try_from(frame.bottom - frame.top + 1).unwrap_or(0);
    let cols: Vec<Option<usize>> = (0..pw).map(|i| frame.column_cell(f64::from(frame.left + i as i32))).collect();
    let rows: Vec<Option<usize>> = (0..ph).map(|j| frame.row_cell(f64::from(frame.top + j as i32))).collect();
    let plot = chart.plotting_area().strip_coord_spec();
    if n > 0 {
        blit(&plot, (pw, ph), |i, j| Some(colours[rows[j]? * sweep.u.count + cols[i]?]))?;
    } else {
        centred_note(&plot, "empty grid", s)?;
    }

    let show = |(u, v): (f64, f64)| (uu.show(u), vu.show(v));
    let style = rgb(SINGULAR_RGB).stroke_width(s.px(2.0));
    chart.draw_series(segments.iter().map(|[a, b]| PathElement::new(vec![show(*a), show(*b)], style)))?;
    let style = rgb(THRESHOLD_RGB).stroke_width(s.px(2.0));
    chart.draw_series(paint.level.iter().map(|[a, b]| PathElement::new(vec![show(*a), show(*b)], style)))?;

    let inside = |u: f64, v: f64| {
        let (px, py) = frame.pixel_of(u, v);
        let (px, py) = (px.round(), py.round());
        frame.contains(px, py).then(|| (px as i32 - frame.left, py as i32 - frame.top))
    };
    if let Some((e, _)) = &paint.extreme {
        if let Some(p) = inside(e.u, e.v) {
            draw_extreme_marker(&plot, p, s)?;
        }
    }
    if let Some([u, v]) = marks.pose {
        match inside(u, v) {
            Some(p) => draw_pose_marker(&plot, p, s)?,
            None => {
                if let Some(last) = legend.last_mut() {
                    last.1 = "pose (outside)".into();
                }
            }
        }
    }

    let u_desc = format!("{}{}", symbol(&sweep.names[0]), uu.bracket());
    let v_desc = format!("{}{}", symbol(&sweep.names[1]), vu.bracket());
    let (u_span, v_span) = (uu.show(u_right) - uu.show(u_left), vu.show(v_top) - vu.show(v_bottom));
    let (u_fmt, v_fmt) = (|x: &f64| units::axis_tick(*x, u_span), |x: &f64| units::axis_tick(*x, v_span));
    // As many ticks as fit: one per 64 CSS px across, one per 36 up.
    let count = |pixels: usize, per: f64| ((pixels as f64 / f64::from(s.px(per))) as usize).clamp(2, 7);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(u_desc)
        .y_desc(v_desc)
        .x_labels(count(pw, 64.0))
        .y_labels(count(ph, 36.0))
        .x_label_formatter(&u_fmt)
        .y_label_formatter(&v_fmt)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .draw()?;

    if let ColourBar::Scale { fit, info, drawn: true } = &paint.bar {
        let text = description(fit.as_ref(), &info.quantity, &info.unit);
        draw_colour_bar(&bar_area, &frame, fit.as_ref(), &ticks, &text, s)?;
    }
    draw_legend(&legend_area, &legend, legend_x, s)?;
    Ok(frame)
}
