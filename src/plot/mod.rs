//! Plots of api results, generic over plotters' [`DrawingBackend`]: a
//! workspace heatmap, a 3D view of the robot, trajectory series, the
//! Monte-Carlo histogram of a specification check, and the ranked bars of
//! an error budget.
//!
//! A face, not a ring: it reads what it draws of the api's response types
//! ([`HeatmapData`] of a sweep, [`RobotData`] of an analysis, [`SeriesData`]
//! of a trajectory: each converts from the response type and deserialises
//! from its JSON) and does no numerics beyond unit conversion (m → mm,
//! rad → °, [`units`]) and colour mapping. The page passes a canvas backend, the tests and the CLI an SVG
//! or bitmap backend, each wrapped in a [`PlotBackend`] that says what the
//! backend cannot do well (see there).
//!
//! Every function draws into the `&DrawingArea<DB, Shift>` it is given and
//! never panics on data: an empty grid, an all-`null` field or a zero range
//! still give a labelled plot; inconsistent array lengths give
//! [`PlotError::Data`].

use plotters::prelude::*;
use plotters::style::{FontFamily, TextStyle};

mod backend;
mod bars;
mod heatmap;
mod histogram;
mod robot3d;
mod series;
mod units;

pub use units::DisplayUnits;

#[cfg(target_arch = "wasm32")]
pub(crate) use backend::font_px;
pub use backend::{BlitHook, CanvasText, PlotBackend};
pub use bars::{
    draw_bars, draw_budget_bars, Bar, BarsData, BarsFrame, BarsKind, BarsOptions, BudgetBarsData, BudgetBarsOptions,
    STATISTICAL_RGB, TOTAL_RGB,
};
pub use heatmap::{
    design_cell, draw_categorical_heatmap, draw_design_chart, draw_heatmap, field_value, CategoricalField,
    CategoricalOptions, CellReadout, ColourRange, DesignCell, DesignChartOptions, HeatmapData, HeatmapField,
    HeatmapOptions, Marks, PlotFrame, ValueRange, CATEGORY_RGB, DIRECT_SINGULAR_RGB, EXTREME_RGB, FAIL_RGB,
    NO_VALUE_RGB, PASS_RGB, POSE_RGB, SINGULAR_RGB, THRESHOLD_RGB, UNREACHABLE_RGB,
};
pub use histogram::{
    draw_histogram, HistogramBins, HistogramComponent, HistogramData, HistogramExact, HistogramFrame,
    HistogramGuaranteed, HistogramMonteCarlo, HistogramOptions, HistogramSpec, BAR_RGB, LINEAR_RGB, SPEC_RGB,
};
pub use robot3d::{draw_robot, RobotData, RobotView};
pub use series::{draw_series, SeriesData, SeriesOptions, SeriesQuantity};

/// Why a plot could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The drawing backend failed (its message).
    #[error("drawing failed: {0}")]
    Backend(String),
    /// The data are inconsistent, e.g. a grid with the wrong number of
    /// cells.
    #[error("inconsistent plot data: {0}")]
    Data(String),
    /// An option is out of range, e.g. `directMax` index 3.
    #[error("invalid plot option: {0}")]
    InvalidOption(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Backend(e.to_string())
    }
}

/// Sizes in device pixels: CSS-pixel sizes × the device pixel ratio.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale(f64);

impl Scale {
    /// A ratio outside 0.25..=8 (or not finite) is taken as 1.
    pub(crate) fn new(pixel_ratio: f64) -> Self {
        if pixel_ratio.is_finite() && (0.25..=8.0).contains(&pixel_ratio) {
            Scale(pixel_ratio)
        } else {
            Scale(1.0)
        }
    }

    /// `css` CSS pixels in device pixels, at least 1.
    pub(crate) fn px(self, css: f64) -> u32 {
        (css * self.0).round().max(1.0) as u32
    }

    /// [`Scale::px`] as `i32`.
    pub(crate) fn ipx(self, css: f64) -> i32 {
        self.px(css) as i32
    }

    /// The sans-serif font at `css` pixels.
    pub(crate) fn font(self, css: f64) -> TextStyle<'static> {
        TextStyle::from((FontFamily::SansSerif, css * self.0)).color(&BLACK)
    }
}

/// The default pixel ratio for serde.
pub(crate) fn one() -> f64 {
    1.0
}

/// A short text in the middle of `area` (for "no data" and the like).
pub(crate) fn centred_note<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    text: &str,
    s: Scale,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let style = s.font(13.0).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    area.draw(&Text::new(text.to_owned(), (w as i32 / 2, h as i32 / 2), style))?;
    Ok(())
}

/// A legend entry's swatch.
pub(crate) enum Swatch {
    /// A filled square with a black border.
    Square([u8; 3]),
    /// A short line.
    Line(ShapeStyle),
    /// The heatmap's maximax/minimax marker.
    Extreme,
    /// The heatmap's current-pose marker.
    Pose,
}

/// Height of one legend row in CSS pixels.
const LEGEND_ROW: f64 = 22.0;

fn legend_font(s: Scale) -> TextStyle<'static> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    s.font(13.0).pos(Pos::new(HPos::Left, VPos::Center))
}

/// Positions `(x, row)` of legend entries laid out left to right from `x0`
/// and wrapped at `width`, and the number of rows.
fn legend_layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Swatch, String)],
    x0: i32,
    s: Scale,
) -> Result<(Vec<(i32, usize)>, usize), PlotError> {
    let (width, _) = area.dim_in_pixel();
    let font = legend_font(s);
    let mut out = Vec::with_capacity(entries.len());
    let (mut x, mut row) = (x0, 0);
    for (_, text) in entries {
        let (tw, _) = area.estimate_text_size(text, &font)?;
        let w = s.ipx(19.0) + tw as i32;
        if x > x0 && x + w > width as i32 {
            x = x0;
            row += 1;
        }
        out.push((x, row));
        x += w + s.ipx(16.0);
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    Ok((out, rows))
}

/// Height in pixels that [`draw_legend`] needs in an area as wide as
/// `area`.
pub(crate) fn legend_height<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Swatch, String)],
    x0: i32,
    s: Scale,
) -> Result<u32, PlotError> {
    let (_, rows) = legend_layout(area, entries, x0, s)?;
    Ok(rows as u32 * s.px(LEGEND_ROW) + if rows > 0 { s.px(4.0) } else { 0 })
}

/// Draws legend rows into `area` (its own coordinates), starting at `x0`.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Swatch, String)],
    x0: i32,
    s: Scale,
) -> Result<(), PlotError> {
    let (places, _) = legend_layout(area, entries, x0, s)?;
    let font = legend_font(s);
    let row_h = s.ipx(LEGEND_ROW);
    for ((swatch, text), (x, row)) in entries.iter().zip(places) {
        let y = row as i32 * row_h + row_h / 2;
        let c = (x + s.ipx(6.0), y);
        match swatch {
            Swatch::Square(colour) => {
                let a = s.ipx(6.0);
                let corners = [(c.0 - a, c.1 - a), (c.0 + a, c.1 + a)];
                area.draw(&Rectangle::new(corners, rgb(*colour).filled()))?;
                area.draw(&Rectangle::new(corners, BLACK.stroke_width(1)))?;
            }
            Swatch::Line(style) => {
                area.draw(&PathElement::new(vec![(x, y), (x + s.ipx(13.0), y)], *style))?;
            }
            Swatch::Extreme => draw_extreme_marker(area, c, s)?,
            Swatch::Pose => draw_pose_marker(area, c, s)?,
        }
        area.draw(&Text::new(text.clone(), (x + s.ipx(19.0), y), font.clone()))?;
    }
    Ok(())
}

/// An `[r, g, b]` as a plotters colour.
pub(crate) fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// The maximax/minimax marker: a [`EXTREME_RGB`] disc in a white ring.
pub(crate) fn draw_extreme_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    at: (i32, i32),
    s: Scale,
) -> Result<(), PlotError> {
    area.draw(&Circle::new(at, s.px(6.5), BLACK.filled()))?;
    area.draw(&Circle::new(at, s.px(5.5), WHITE.filled()))?;
    area.draw(&Circle::new(at, s.px(4.5), rgb(EXTREME_RGB).filled()))?;
    Ok(())
}

/// The current-pose marker: an outline, so the cell under it (a singular
/// one too) stays visible: a hollow square ring of [`POSE_RGB`] between two
/// black borders, 16 CSS px across with a 7 px window, and four short black
/// crosshair ticks outside it.
pub(crate) fn draw_pose_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    at: (i32, i32),
    s: Scale,
) -> Result<(), PlotError> {
    let (a, t, ring, tick) = (s.ipx(8.0), s.ipx(1.0), s.ipx(2.0), s.ipx(4.0));
    let square = |d: i32, c: RGBColor| {
        let r = a - d;
        Rectangle::new([(at.0 - r, at.1 - r), (at.0 + r, at.1 + r)], c.stroke_width(1))
    };
    for d in 0..2 * t + ring {
        let c = if (t..t + ring).contains(&d) { rgb(POSE_RGB) } else { BLACK };
        area.draw(&square(d, c))?;
    }
    for k in 0..t {
        let o = k - t / 2;
        for (dx, dy) in [(1_i32, 0_i32), (-1, 0), (0, 1), (0, -1)] {
            let from = (at.0 + dx * a + dy.abs() * o, at.1 + dy * a + dx.abs() * o);
            let to = (from.0 + dx * tick, from.1 + dy * tick);
            area.draw(&PathElement::new(vec![from, to], BLACK.stroke_width(1)))?;
        }
    }
    Ok(())
}
