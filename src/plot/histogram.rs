//! Histogram of one pose-error component of a specification's Monte-Carlo
//! run, with the spec ±t and the first-order (linear) bound ±L marked as
//! vertical lines, in the display units of small errors (µm, ″).

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::units::{self, kind_of, symbol, DisplayUnits};
use super::{centred_note, draw_legend, legend_height, rgb, PlotError, Scale, Swatch};

/// Fill of the histogram's bars.
pub const BAR_RGB: [u8; 3] = [70, 130, 180];
/// Colour of the spec lines ±t.
pub const SPEC_RGB: [u8; 3] = [200, 30, 30];
/// Colour of the linear-bound lines ±L.
pub const LINEAR_RGB: [u8; 3] = [230, 140, 0];

/// What [`draw_histogram`] reads of a specification result (the
/// `specification` response's JSON; its other fields are ignored): per
/// pose component the spec and the linear bound, the exact check's linear
/// bounds if it ran, and the Monte-Carlo histograms. SI units throughout.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramData {
    /// The guaranteed tolerance's per-component facts.
    pub guaranteed: HistogramGuaranteed,
    /// The exact check, if it ran.
    #[serde(default)]
    pub exact: Option<HistogramExact>,
    /// The Monte-Carlo run, if it ran.
    #[serde(default)]
    pub monte_carlo: Option<HistogramMonteCarlo>,
}

/// What a histogram reads of `guaranteed`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramGuaranteed {
    /// The six pose components, in pose order.
    pub components: Vec<HistogramSpec>,
}

/// One pose component of `guaranteed.components`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramSpec {
    /// Pose variable name (`x` … `gamma`).
    pub name: String,
    /// Its half-width t in the spec, if it has one.
    #[serde(default)]
    pub spec: Option<f64>,
    /// The first-order worst error over the guaranteed box.
    #[serde(default)]
    pub linear: Option<f64>,
}

/// What a histogram reads of `exact`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramExact {
    /// The first-order worst error per pose component over the checked box.
    pub linear: Vec<f64>,
}

/// What a histogram reads of `monteCarlo`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramMonteCarlo {
    /// Number of samples.
    pub samples: usize,
    /// `uniform` or `normal`.
    pub distribution: String,
    /// Per pose component.
    pub components: Vec<HistogramComponent>,
}

/// One pose component of `monteCarlo.components`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramComponent {
    /// Pose variable name.
    pub name: String,
    /// Fraction of the samples outside the spec, if the component has one.
    #[serde(default)]
    pub outside: Option<f64>,
    /// The binned errors.
    pub histogram: HistogramBins,
}

/// Equal bins over `min..max`: bin k spans `min + k·w .. min + (k+1)·w`,
/// `w = (max − min) / counts.len()`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramBins {
    /// Lower edge of the first bin (SI).
    pub min: f64,
    /// Upper edge of the last bin (SI).
    pub max: f64,
    /// Samples per bin.
    pub counts: Vec<u64>,
}

/// Options of [`draw_histogram`]. In JSON: `{"component": "z",
/// "pixelRatio": 1}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct HistogramOptions {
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

impl HistogramOptions {
    /// `component` at pixel ratio 1.
    pub fn new(component: &str) -> Self {
        HistogramOptions { component: component.to_owned(), pixel_ratio: 1.0, units: DisplayUnits::default() }
    }
}

/// Where [`draw_histogram`] drew the bars: pixels of the plot area and the
/// shown x range, so a test or the page can find a value's column.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct HistogramFrame {
    /// Leftmost pixel column of the plot area.
    pub left: i32,
    /// Rightmost pixel column.
    pub right: i32,
    /// Top pixel row.
    pub top: i32,
    /// Bottom pixel row (the zero count).
    pub bottom: i32,
    /// Shown x value at `left`.
    pub x_left: f64,
    /// Shown x value at `right`.
    pub x_right: f64,
    /// Count at `top`.
    pub y_top: f64,
    /// Shown value = SI value × this.
    pub factor: f64,
}

/// Plots the Monte-Carlo histogram of `options.component` on `area` filled
/// white: one bar per bin (height = count), the spec ±t in [`SPEC_RGB`]
/// and the linear bound ±L in [`LINEAR_RGB`] as vertical lines, the x axis
/// the component's error in µm (x, y, z) or arc-seconds ″ (α, β, γ), the y axis
/// the number of samples. The linear bound is the exact check's over the
/// checked box when it ran, else the guaranteed box's. Without a
/// Monte-Carlo run (or without this component in it) a labelled note.
///
/// # Errors
///
/// [`PlotError::InvalidOption`] for a component that is not a pose
/// variable of the result; [`PlotError::Data`] for a bin range that is not
/// finite or not increasing; [`PlotError::Backend`] if drawing fails.
pub fn draw_histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &HistogramData,
    options: &HistogramOptions,
) -> Result<Option<HistogramFrame>, PlotError> {
    let s = Scale::new(options.pixel_ratio);
    let name = options.component.as_str();
    let k =
        data.guaranteed.components.iter().position(|c| c.name == name).ok_or_else(|| {
            PlotError::InvalidOption(format!("component {name:?} is not a pose component of the result"))
        })?;
    let spec = data.guaranteed.components[k].spec.filter(|t| t.is_finite());
    let linear = match &data.exact {
        Some(e) => e.linear.get(k).copied(),
        None => data.guaranteed.components[k].linear,
    }
    .filter(|l| l.is_finite());
    let unit = options.units.fine(kind_of(name));
    let sym = symbol(name);
    area.fill(&WHITE)?;
    let Some((mc, comp)) =
        data.monte_carlo.as_ref().and_then(|mc| mc.components.iter().find(|c| c.name == name).map(|c| (mc, c)))
    else {
        centred_note(area, &format!("no Monte-Carlo run for δ{sym}"), s)?;
        return Ok(None);
    };
    let bins = &comp.histogram;
    if !(bins.min.is_finite() && bins.max.is_finite() && bins.max >= bins.min) {
        return Err(PlotError::Data(format!("histogram of {name}: range {} .. {} is not a range", bins.min, bins.max)));
    }
    let n = bins.counts.len();
    let (lo, hi) = (unit.show(bins.min), unit.show(bins.max));
    let width = if n > 0 { (hi - lo) / n as f64 } else { 0.0 };

    // x range: the bins and every mark, padded by 5 %.
    let marks: Vec<f64> = [spec, linear].iter().flatten().flat_map(|m| [unit.show(-m), unit.show(*m)]).collect();
    let (x0, x1) = marks.iter().fold((lo, hi), |(a, b), m| (a.min(*m), b.max(*m)));
    let (x0, x1) = if x1 > x0 {
        let pad = 0.05 * (x1 - x0);
        (x0 - pad, x1 + pad)
    } else {
        let pad = if x0 == 0.0 { 1.0 } else { 0.1 * x0.abs() };
        (x0 - pad, x1 + pad)
    };
    let top = bins.counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.08;

    let unit_suffix = |v: f64| format!("{} {}", units::tick(unit.show(v)), unit.label);
    let mut legend: Vec<(Swatch, String)> = vec![(Swatch::Square(BAR_RGB), format!("{} samples", mc.samples))];
    if let Some(t) = spec {
        let outside = comp.outside.map(|f| format!(", {} % outside", units::tick(100.0 * f))).unwrap_or_default();
        legend
            .push((Swatch::Line(rgb(SPEC_RGB).stroke_width(s.px(2.0))), format!("spec ±{}{outside}", unit_suffix(t))));
    }
    if let Some(l) = linear {
        legend
            .push((Swatch::Line(rgb(LINEAR_RGB).stroke_width(s.px(2.0))), format!("linear bound ±{}", unit_suffix(l))));
    }
    let legend_x = s.ipx(64.0 + 10.0);
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (_, h) = area.dim_in_pixel();
    let (chart_area, legend_area) = area.split_vertically(h.saturating_sub(legend_h));
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(format!("Monte-Carlo: δ{sym} ({} samples, {})", mc.samples, mc.distribution), s.font(16.0))
        .margin(s.px(10.0))
        .x_label_area_size(s.px(40.0))
        .y_label_area_size(s.px(64.0))
        .build_cartesian_2d(x0..x1, 0.0..top)?;
    let fmt = |x: &f64| units::tick(*x);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc(format!("δ{sym}{}", unit.bracket()))
        .y_desc("samples")
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()?;
    if n == 0 || mc.samples == 0 {
        centred_note(&chart.plotting_area().strip_coord_spec(), "no samples", s)?;
    }
    chart.draw_series(bins.counts.iter().enumerate().filter(|(_, c)| **c > 0).map(|(i, c)| {
        let a = lo + i as f64 * width;
        // Upper-left corner first: a backend draws [p0, p1] as given.
        Rectangle::new([(a, *c as f64), (a + width, 0.0)], rgb(BAR_RGB).filled())
    }))?;
    let vline =
        |x: f64, colour: [u8; 3]| PathElement::new(vec![(x, 0.0), (x, top)], rgb(colour).stroke_width(s.px(2.0)));
    for (m, colour) in [(linear, LINEAR_RGB), (spec, SPEC_RGB)] {
        if let Some(m) = m {
            chart.draw_series([vline(unit.show(-m), colour), vline(unit.show(m), colour)])?;
        }
    }
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    draw_legend(&legend_area, &legend, legend_x, s)?;
    Ok(Some(HistogramFrame {
        left: xr.start,
        right: xr.end - 1,
        top: yr.start,
        bottom: yr.end - 1,
        x_left: x0,
        x_right: x1,
        y_top: top,
        factor: unit.factor,
    }))
}
