//! Horizontal bar chart of an error budget: the ranked contributions of
//! the error sources to one pose component, the largest at the top, each
//! bar labelled with its source's label and its value in the display unit
//! of small errors (µm, ″), with the spec half-width t and the totals as
//! vertical lines.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use super::units::{self, kind_of, symbol, DisplayUnits, Kind};
use super::{centred_note, draw_legend, legend_height, rgb, PlotError, Scale, Swatch, BAR_RGB, SPEC_RGB};

/// Colour of the worst-case total's line.
pub const TOTAL_RGB: [u8; 3] = [90, 40, 150];
/// Colour of the statistical total's line.
pub const STATISTICAL_RGB: [u8; 3] = [0, 150, 136];

/// What [`draw_bars`] draws: one pose component of an error budget. It
/// deserialises from a budget response's component as it comes (other
/// fields ignored), e.g.
/// `{"name": "x", "worst": 1.2e-5, "statistical": 8e-6, "spec": 1e-5,
/// "ranking": [{"group": "basePoint.tangential", "label": "base point,
/// tangential", "contribution": 6.7e-6, "share": 0.55}, …]}`:
/// `ranking` is read as `bars`, `contribution` as `value` and `worst` as
/// `total`. SI units (m or rad) throughout.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BarsData {
    /// The component's name: a pose variable (`x` … `gamma`), whose
    /// symbol the title and axis use, or any other name.
    pub name: String,
    /// The chart's title; default `Error budget of δ<symbol>`.
    #[serde(default)]
    pub title: Option<String>,
    /// What the values measure; default the kind of the pose variable
    /// `name` (plain numbers for any other name).
    #[serde(default)]
    pub kind: Option<BarsKind>,
    /// The sources' contributions, in any order (the chart ranks them).
    #[serde(default, alias = "ranking")]
    pub bars: Vec<Bar>,
    /// The spec's half-width t, if the component has one.
    #[serde(default)]
    pub spec: Option<f64>,
    /// The worst-case total (the sum of the worst-case contributions).
    #[serde(default, alias = "worst")]
    pub total: Option<f64>,
    /// The statistical total (root sum of squares).
    #[serde(default)]
    pub statistical: Option<f64>,
}

/// One bar: a source (group) and its contribution.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Bar {
    /// The source's label, shown beside its bar.
    pub label: String,
    /// Its contribution (SI); `null`: no value (a label without a bar).
    #[serde(alias = "contribution")]
    pub value: Option<f64>,
    /// Its share of the total (0..=1), shown after the value if given.
    #[serde(default)]
    pub share: Option<f64>,
}

/// What the values of a [`BarsData`] measure, as the api's `describe`
/// names unit kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum BarsKind {
    /// Metres, shown in µm.
    Length,
    /// Radians, shown in arc-seconds (″).
    Angle,
}

/// Options of [`draw_bars`]. In JSON: `{"pixelRatio": 1}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct BarsOptions {
    /// Device pixels per CSS pixel (default 1).
    #[serde(default = "super::one")]
    pub pixel_ratio: f64,
    /// Display units per kind (`{"length": "µm", "angle": "″"}`, names of
    /// `describe`'s `units.*.choices`); default: the plot's defaults.
    #[serde(default)]
    pub units: DisplayUnits,
}

impl Default for BarsOptions {
    fn default() -> Self {
        BarsOptions { pixel_ratio: 1.0, units: DisplayUnits::default() }
    }
}

/// What [`draw_budget_bars`] reads of a `budget` result (its JSON; the
/// other fields are ignored): the components, each a [`BarsData`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BudgetBarsData {
    /// Per pose component, x … γ.
    pub components: Vec<BarsData>,
}

/// Options of [`draw_budget_bars`]. In JSON: `{"component": "x",
/// "pixelRatio": 1}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct BudgetBarsOptions {
    /// The pose component to show (`x` … `gamma`).
    pub component: String,
    /// Device pixels per CSS pixel (default 1).
    #[serde(default = "super::one")]
    pub pixel_ratio: f64,
    /// Display units per kind (`{"length": "µm", "angle": "″"}`, names of
    /// `describe`'s `units.*.choices`); default: the plot's defaults.
    #[serde(default)]
    pub units: DisplayUnits,
}

/// Where [`draw_bars`] drew: the plot area's pixels, the shown value at
/// its left and right edges, and the bars' order, so a test or the page
/// can find a bar.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct BarsFrame {
    /// Leftmost pixel column of the plot area.
    pub left: i32,
    /// Rightmost pixel column.
    pub right: i32,
    /// Top pixel row.
    pub top: i32,
    /// Bottom pixel row.
    pub bottom: i32,
    /// Shown value at `left`.
    pub x_left: f64,
    /// Shown value at `right`.
    pub x_right: f64,
    /// Shown value = SI value × this.
    pub factor: f64,
    /// The shown unit (`µm`, `″`, or empty).
    pub unit: String,
    /// Indices into `bars`, top to bottom.
    pub order: Vec<usize>,
}

/// A finite value, or none.
fn finite(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// `text` shortened with `…` until it is at most `max` pixels wide.
fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    font: &TextStyle<'_>,
    max: u32,
) -> Result<String, PlotError> {
    let mut chars: Vec<char> = text.chars().collect();
    let mut out = text.to_owned();
    while area.estimate_text_size(&out, font)?.0 > max && chars.len() > 1 {
        chars.pop();
        out = format!("{}…", chars.iter().collect::<String>().trim_end());
    }
    Ok(out)
}

/// Plots the ranked contributions of `data` on `area` filled white: one
/// horizontal bar per source in [`BAR_RGB`], the largest at the top (ties
/// keep their order, sources without a value last), its label on the left
/// and its value (and share) at its end, in µm for lengths and
/// arc-seconds for angles; the spec t in [`SPEC_RGB`], the worst-case
/// total in [`TOTAL_RGB`] and the statistical total in
/// [`STATISTICAL_RGB`] as vertical lines, named in the legend with their
/// values. No bars: a labelled note.
///
/// # Errors
///
/// [`PlotError::Backend`] if drawing fails.
pub fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &BarsData,
    options: &BarsOptions,
) -> Result<BarsFrame, PlotError> {
    let s = Scale::new(options.pixel_ratio);
    let kind = match data.kind {
        Some(BarsKind::Length) => Kind::Length,
        Some(BarsKind::Angle) => Kind::Angle,
        None => kind_of(&data.name),
    };
    let unit = options.units.fine(kind);
    let sym = symbol(&data.name);
    let title = data.title.clone().unwrap_or_else(|| format!("Error budget of δ{sym}"));
    let (spec, total, statistical) = (finite(data.spec), finite(data.total), finite(data.statistical));

    let mut order: Vec<usize> = (0..data.bars.len()).collect();
    let key = |i: &usize| finite(data.bars[*i].value);
    order.sort_by(|a, b| match (key(a), key(b)) {
        (Some(x), Some(y)) => y.total_cmp(&x),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => std::cmp::Ordering::Equal,
    });
    let n = order.len();

    let with_unit = |v: f64| {
        let t = units::tick(unit.show(v));
        if unit.label.is_empty() {
            t
        } else {
            format!("{t} {}", unit.label)
        }
    };
    let line = |c: [u8; 3]| Swatch::Line(rgb(c).stroke_width(s.px(2.0)));
    let mut legend: Vec<(Swatch, String)> = Vec::new();
    let mut lines: Vec<(f64, [u8; 3])> = Vec::new();
    for (value, colour, name) in
        [(spec, SPEC_RGB, "spec ±"), (total, TOTAL_RGB, "worst case "), (statistical, STATISTICAL_RGB, "statistical ")]
    {
        if let Some(v) = value {
            legend.push((line(colour), format!("{name}{}", with_unit(v))));
            lines.push((unit.show(v), colour));
        }
    }

    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    let legend_x = s.ipx(10.0);
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (chart_area, legend_area) = area.split_vertically(h.saturating_sub(legend_h));

    // The label area: as wide as the widest label, at most 45 % of the plot.
    let label_font = s.font(12.0).pos(Pos::new(HPos::Right, VPos::Center));
    let max_label = (f64::from(w) * 0.45) as u32;
    let mut labels = Vec::with_capacity(n);
    let mut widest = 0;
    for &i in &order {
        let text = fit_text(area, &data.bars[i].label, &label_font, max_label)?;
        widest = widest.max(area.estimate_text_size(&text, &label_font)?.0);
        labels.push(text);
    }
    let label_area = (widest + s.px(12.0)).max(s.px(40.0));

    // x range: zero, every value and every line, with room for a value
    // label after the longest bar.
    let shown: Vec<f64> = order.iter().filter_map(|&i| key(&i)).map(|v| unit.show(v)).collect();
    let (lo, hi) =
        shown.iter().chain(lines.iter().map(|(x, _)| x)).fold((0.0_f64, 0.0_f64), |(a, b), x| (a.min(*x), b.max(*x)));
    let (x0, x1) = if hi > lo { (lo, hi + 0.12 * (hi - lo)) } else { (lo, lo + 1.0) };

    let mut chart = ChartBuilder::on(&chart_area)
        .caption(title, s.font(16.0))
        .margin(s.px(10.0))
        .x_label_area_size(s.px(40.0))
        .y_label_area_size(label_area)
        .build_cartesian_2d(x0..x1, 0.0..(n.max(1) as f64))?;
    let fmt = |x: &f64| units::tick(*x);
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_desc(format!("contribution to δ{sym}{}", unit.bracket()))
        .x_label_formatter(&fmt)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let frame = BarsFrame {
        left: xr.start,
        right: xr.end - 1,
        top: yr.start,
        bottom: yr.end - 1,
        x_left: x0,
        x_right: x1,
        factor: unit.factor,
        unit: unit.label.clone(),
        order: order.clone(),
    };
    if n == 0 {
        centred_note(&chart.plotting_area().strip_coord_spec(), "no error sources", s)?;
    }

    // Rank r (0 = largest) spans y = n − r − 1 .. n − r, the bar its
    // middle 70 %.
    let row = |r: usize| (n - r - 1) as f64;
    chart.draw_series(order.iter().enumerate().filter_map(|(r, &i)| {
        let v = unit.show(key(&i)?);
        // Upper-left corner first: a backend draws [p0, p1] as given.
        Some(Rectangle::new([(0.0, row(r) + 0.85), (v, row(r) + 0.15)], rgb(BAR_RGB).filled()))
    }))?;
    let vline =
        |x: f64, c: [u8; 3]| PathElement::new(vec![(x, 0.0), (x, n.max(1) as f64)], rgb(c).stroke_width(s.px(2.0)));
    chart.draw_series(lines.iter().map(|&(x, c)| vline(x, c)))?;

    // Labels left of the axis, values at the bars' ends (inside the bar,
    // in white, when the text would leave the plot).
    // `backend_coord` and the pixel ranges are the backend's; `area` may
    // be a part of it.
    let base = area.get_base_pixel();
    let at = |(x, y): (i32, i32)| (x - base.0, y - base.1);
    let value_font = s.font(12.0).pos(Pos::new(HPos::Left, VPos::Center));
    let inside_font = s.font(12.0).color(&WHITE).pos(Pos::new(HPos::Right, VPos::Center));
    for (r, &i) in order.iter().enumerate() {
        let bar = &data.bars[i];
        let (_, y) = chart.backend_coord(&(0.0, row(r) + 0.5));
        area.draw(&Text::new(labels[r].clone(), at((xr.start - s.ipx(6.0), y)), label_font.clone()))?;
        let Some(v) = key(&i) else {
            let x = chart.backend_coord(&(0.0, 0.0)).0 + s.ipx(4.0);
            area.draw(&Text::new("—".to_owned(), at((x, y)), value_font.clone()))?;
            continue;
        };
        let share = finite(bar.share).map(|f| format!(" ({} %)", units::tick(100.0 * f))).unwrap_or_default();
        let text = format!("{}{share}", with_unit(v));
        let (end, _) = chart.backend_coord(&(unit.show(v).max(x0), 0.0));
        let (tw, _) = area.estimate_text_size(&text, &value_font)?;
        if end + s.ipx(4.0) + (tw as i32) < xr.end || end - s.ipx(4.0) - (tw as i32) < xr.start {
            area.draw(&Text::new(text, at((end + s.ipx(4.0), y)), value_font.clone()))?;
        } else {
            area.draw(&Text::new(text, at((end - s.ipx(4.0), y)), inside_font.clone()))?;
        }
    }
    draw_legend(&legend_area, &legend, legend_x, s)?;
    Ok(frame)
}

/// [`draw_bars`] of pose component `options.component` of a budget result.
///
/// # Errors
///
/// [`PlotError::InvalidOption`] for a component the result does not have;
/// as [`draw_bars`] otherwise.
pub fn draw_budget_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &BudgetBarsData,
    options: &BudgetBarsOptions,
) -> Result<BarsFrame, PlotError> {
    let name = options.component.as_str();
    let component =
        data.components.iter().find(|c| c.name == name).ok_or_else(|| {
            PlotError::InvalidOption(format!("component {name:?} is not a pose component of the budget"))
        })?;
    draw_bars(area, component, &BarsOptions { pixel_ratio: options.pixel_ratio, units: options.units })
}
