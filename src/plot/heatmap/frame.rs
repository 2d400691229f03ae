//! Where a heatmap's cells landed: [`PlotFrame`] maps backend pixels to
//! (u, v) and to grid cells, by the one rule the raster uses too.

use serde::{Deserialize, Serialize};

use super::super::units::{self, symbol, Kind, Unit};
use super::super::PlotError;
use super::{HeatmapData, HeatmapField};
use crate::api::AxisInput;
use crate::model::CellStatus;

/// Where the cells landed: maps backend pixels to (u, v) and grid cells.
///
/// Pixels are the backend's (canvas backing-store pixels on the page, so
/// multiply a pointer's CSS offset by `devicePixelRatio`). The plot area
/// spans pixel columns `left..=right` and rows `top..=bottom`; the
/// continuous map from a pixel coordinate to the axes is
///
/// ```text
/// u(px) = uLeft + (px − left) / (right − left) · (uRight − uLeft)
/// v(py) = vTop  + (py − top)  / (bottom − top) · (vBottom − vTop)
/// ```
///
/// where `uLeft`/`uRight` (`vBottom`/`vTop`) are the outer edges of the
/// first and last cells (the extreme grid values ∓ half a step), so each
/// cell is centred on its grid value. Shown value = SI value × `*Factor`,
/// in `*Unit`.
///
/// # Which cell a pixel belongs to
///
/// [`PlotFrame::cell_at`] is the rule, and the raster is painted with it,
/// so the cell it names is the one whose colour the pixel shows. A
/// fractional coordinate (a pointer position) first becomes the pixel that
/// contains it, `(⌊px⌋, ⌊py⌋)`; a pixel outside `left..=right` ×
/// `top..=bottom` has no cell. Inside, with `n = u.count` cells across,
///
/// ```text
/// j  = min(⌊(⌊px⌋ − left) · n / (right − left)⌋, n − 1)   (0 if right = left)
/// iu = j if u.min ≤ u.max, else n − 1 − j
/// ```
///
/// i.e. the cell whose centre, `left + (j + ½)(right − left)/n`, is
/// nearest. A pixel exactly on the border between two cells belongs to
/// the one with the larger pixel coordinate: the cell to the right for
/// columns, the cell below for rows. Column `right` is the outer edge of
/// the last cell and belongs to it. Rows count the same way from `top`
/// (`k` below, over `v.count` cells), but v grows upwards: `iv = v.count −
/// 1 − k` if `v.min ≤ v.max`, else `k`. The flat index is `iv · u.count +
/// iu`, as in `SweepResult` and `HeatmapData`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlotFrame {
    /// First pixel column of the plot area.
    pub left: i32,
    /// Last pixel column of the plot area (inclusive).
    pub right: i32,
    /// First pixel row of the plot area.
    pub top: i32,
    /// Last pixel row of the plot area (inclusive).
    pub bottom: i32,
    /// u at column `left` (SI).
    pub u_left: f64,
    /// u at column `right` (SI).
    pub u_right: f64,
    /// v at row `top` (SI).
    pub v_top: f64,
    /// v at row `bottom` (SI).
    pub v_bottom: f64,
    /// The sweep's u axis.
    pub u: AxisInput,
    /// The sweep's v axis.
    pub v: AxisInput,
    /// Name of u (`x`, `alpha`, ...).
    pub u_name: String,
    /// Name of v.
    pub v_name: String,
    /// SI → shown factor for u (1000 for mm, 180/π for deg).
    pub u_factor: f64,
    /// Shown unit of u.
    pub u_unit: String,
    /// SI → shown factor for v.
    pub v_factor: f64,
    /// Shown unit of v.
    pub v_unit: String,
    /// SI → shown factor for the field's values.
    pub value_factor: f64,
    /// Shown unit of the field's values (may be empty).
    pub value_unit: String,
    /// What the field is, e.g. `max |δx|`.
    pub value_label: String,
    /// For a categorical map, category k's name: a cell's value is an
    /// index into it. Absent for a continuous field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub categories: Option<Vec<String>>,
    /// The drawn field's packed name (`directMax0`); absent for a
    /// categorical map of the caller's own values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// Every reachable cell with a value has the same value (to within a
    /// relative 1e-12 or an absolute 1e-300): the map is one colour and no
    /// extreme is marked, since no place is more extreme than another.
    #[serde(default)]
    pub constant: bool,
    /// The colour scale's range in shown units; `null` without a colour
    /// bar (no data, pass/fail, a categorical map).
    #[serde(default)]
    pub colour_range: Option<ColourRange>,
}

/// The range a heatmap's colours span, in shown units (the values, not
/// their log10, on a log scale).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ColourRange {
    /// The value of the lowest colour.
    pub min: f64,
    /// The value of the highest colour.
    pub max: f64,
    /// A log10 colour scale.
    pub log: bool,
    /// Some value lies below `min` and has `min`'s colour (robust range).
    pub clipped_low: bool,
    /// Some value lies above `max` and has `max`'s colour.
    pub clipped_high: bool,
}

/// What a hover reads of a heatmap cell ([`PlotFrame::readout_at`]):
/// where it is and, given the sweep, its status and value, in the units
/// the map was drawn in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CellReadout {
    /// Column of the cell.
    pub iu: usize,
    /// Row of the cell.
    pub iv: usize,
    /// `iv · u.count + iu`.
    pub index: usize,
    /// The cell's u grid value, shown (in the frame's `uUnit`).
    pub u: f64,
    /// The cell's v grid value, shown (in `vUnit`).
    pub v: f64,
    /// The cell's status code (`describe`'s `statuses`), with the sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub status: Option<u8>,
    /// The status's name (`noSolution`), with the sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub status_name: Option<String>,
    /// Whether the status carries metrics, with the sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reachable: Option<bool>,
    /// What the status means, the core's words, with the sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The field's value, shown (in `valueUnit`); `null` where the cell
    /// has none or without the sweep.
    pub value: Option<f64>,
    /// A categorical map's category name of the cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub category: Option<String>,
    /// One line for a hover: `x = 10 mm, y = -5 mm: max |δx| = 2 mm`, with
    /// the status's meaning for a cell that is not regular.
    pub text: String,
}

impl PlotFrame {
    /// u (SI) at pixel column `px` (any real number; extrapolates).
    pub fn u_at(&self, px: f64) -> f64 {
        let span = f64::from((self.right - self.left).max(1));
        self.u_left + (px - f64::from(self.left)) / span * (self.u_right - self.u_left)
    }

    /// v (SI) at pixel row `py`.
    pub fn v_at(&self, py: f64) -> f64 {
        let span = f64::from((self.bottom - self.top).max(1));
        self.v_top + (py - f64::from(self.top)) / span * (self.v_bottom - self.v_top)
    }

    /// The pixel (column, row) of (u, v) in SI; the inverse of
    /// [`PlotFrame::u_at`], [`PlotFrame::v_at`].
    pub fn pixel_of(&self, u: f64, v: f64) -> (f64, f64) {
        let sx = f64::from((self.right - self.left).max(1));
        let sy = f64::from((self.bottom - self.top).max(1));
        let du = self.u_right - self.u_left;
        let dv = self.v_bottom - self.v_top;
        let px = f64::from(self.left) + if du != 0.0 { (u - self.u_left) / du * sx } else { 0.0 };
        let py = f64::from(self.top) + if dv != 0.0 { (v - self.v_top) / dv * sy } else { 0.0 };
        (px, py)
    }

    /// Whether the pixel containing (`px`, `py`), `(⌊px⌋, ⌊py⌋)`, is in the
    /// plot area `left..=right` × `top..=bottom`: exactly where
    /// [`PlotFrame::cell_at`] finds a cell (if the grid has any).
    pub fn contains(&self, px: f64, py: f64) -> bool {
        in_pixels(px, self.left, self.right) && in_pixels(py, self.top, self.bottom)
    }

    /// (u, v) in SI at (`px`, `py`) if [`PlotFrame::contains`] it.
    pub fn uv_at(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        self.contains(px, py).then(|| (self.u_at(px), self.v_at(py)))
    }

    /// The grid cell `(iu, iv)` under a pixel, if any, by the rule in the
    /// type's documentation (nearest cell centre; a border pixel belongs to
    /// the cell right of it or below it).
    pub fn cell_at(&self, px: f64, py: f64) -> Option<(usize, usize)> {
        Some((self.column_cell(px)?, self.row_cell(py)?))
    }

    /// Where cell `(iu, iv)` is drawn, in canvas pixels: `[left, top,
    /// width, height]`, the inverse of [`PlotFrame::cell_at`] (every pixel
    /// whose top-left corner lies in the rectangle, the plot's last pixel
    /// column and row included, is that cell's). `None` outside the grid.
    pub fn cell_rect(&self, iu: usize, iv: usize) -> Option<[f64; 4]> {
        let (nu, nv) = (self.u.count, self.v.count);
        if iu >= nu || iv >= nv {
            return None;
        }
        let j = if self.u.min <= self.u.max { iu } else { nu - 1 - iu };
        let k = if self.v.min <= self.v.max { nv - 1 - iv } else { iv };
        let [x0, x1] = nth_span(j, self.left, self.right, nu);
        let [y0, y1] = nth_span(k, self.top, self.bottom, nv);
        Some([x0, y0, x1 - x0, y1 - y0])
    }

    /// The flat index `iv · u.count + iu` of the cell under a pixel.
    pub fn index_at(&self, px: f64, py: f64) -> Option<usize> {
        let (iu, iv) = self.cell_at(px, py)?;
        Some(iv * self.u.count + iu)
    }

    /// What a hover reads at pixel (`px`, `py`): the cell, its grid
    /// values and, when `lookup` gives the cell's status code and SI value
    /// (of the field this frame drew) by its flat index, the status with
    /// its meaning and the value in the units the map shows, so the hover
    /// says what the colour bar says. `None` outside the grid.
    pub fn readout_at(
        &self,
        px: f64,
        py: f64,
        lookup: impl FnOnce(usize) -> Option<(u8, Option<f64>)>,
    ) -> Option<CellReadout> {
        let (iu, iv) = self.cell_at(px, py)?;
        let index = iv * self.u.count + iu;
        let (u, v) = (axis_value(&self.u, iu) * self.u_factor, axis_value(&self.v, iv) * self.v_factor);
        let with = units::value_suffix;
        let mut text = format!(
            "{} = {}{}, {} = {}{}",
            symbol(&self.u_name),
            units::tick(u),
            with(&self.u_unit),
            symbol(&self.v_name),
            units::tick(v),
            with(&self.v_unit)
        );
        let mut out = CellReadout {
            iu,
            iv,
            index,
            u,
            v,
            status: None,
            status_name: None,
            reachable: None,
            reason: None,
            value: None,
            category: None,
            text: String::new(),
        };
        if let Some((code, si)) = lookup(index) {
            let status = CellStatus::ALL.get(usize::from(code)).copied();
            let value = si.filter(|x| x.is_finite()).map(|x| x * self.value_factor);
            let category = match (&self.categories, value) {
                (Some(names), Some(k)) if k >= 0.0 && k.fract() == 0.0 => names.get(k as usize).cloned(),
                _ => None,
            };
            let mut parts = Vec::new();
            match (&category, value) {
                (Some(c), _) => parts.push(format!("{}: {c}", self.value_label)),
                (None, Some(x)) => {
                    parts.push(format!("{} = {}{}", self.value_label, units::tick(x), with(&self.value_unit)))
                }
                (None, None) if code == 0 => parts.push(format!("{}: no value", self.value_label)),
                _ => {}
            }
            if code != 0 {
                parts.push(status.map_or_else(|| format!("status {code}"), |s| s.meaning().to_owned()));
            }
            text = format!("{text}: {}", parts.join("; "));
            out.status = Some(code);
            out.status_name = status.map(|s| s.name().to_owned());
            out.reachable = Some(status.is_some_and(|s| s.reachable()));
            out.reason = status.map(|s| s.meaning().to_owned());
            out.value = value;
            out.category = category;
        }
        out.text = text;
        Some(out)
    }

    /// [`PlotFrame::readout_at`] with the status and value read from
    /// `sweep` (the data the map was drawn from; its `field`).
    pub fn readout(&self, sweep: &HeatmapData, px: f64, py: f64) -> Option<CellReadout> {
        let field = self.field.as_deref().and_then(HeatmapField::from_name);
        self.readout_at(px, py, |i| {
            let status = *sweep.status.get(i)?;
            let value = field.and_then(|f| sweep.grid(f).ok()).and_then(|g| g.get(i).copied().flatten());
            Some((status, value))
        })
    }

    /// `iu` of the cells in pixel column `px`.
    pub(crate) fn column_cell(&self, px: f64) -> Option<usize> {
        let j = nth_cell(px, self.left, self.right, self.u.count)?;
        Some(if self.u.min <= self.u.max { j } else { self.u.count - 1 - j })
    }

    /// `iv` of the cells in pixel row `py`.
    pub(crate) fn row_cell(&self, py: f64) -> Option<usize> {
        let k = nth_cell(py, self.top, self.bottom, self.v.count)?;
        Some(if self.v.min <= self.v.max { self.v.count - 1 - k } else { k })
    }
}

/// Whether the pixel containing coordinate `p`, `⌊p⌋`, is one of
/// `first..=last` (false for NaN and ±∞).
fn in_pixels(p: f64, first: i32, last: i32) -> bool {
    (f64::from(first)..f64::from(last) + 1.0).contains(&p)
}

/// Which of `n` equal cells spanning pixels `first..=last` holds the pixel
/// containing coordinate `p`, counted from `first`; `None` outside. The
/// product and quotient of small integers are exact in `f64`, so a pixel on
/// a border lands in the higher cell exactly, not by rounding noise.
fn nth_cell(p: f64, first: i32, last: i32, n: usize) -> Option<usize> {
    if n == 0 || !in_pixels(p, first, last) {
        return None;
    }
    let pixel = p.floor();
    if last == first {
        return Some(0);
    }
    let t = (pixel - f64::from(first)) * n as f64 / f64::from(last - first);
    Some((t.floor() as usize).min(n - 1))
}

/// The pixel span `[from, to)` of the `j`-th of `n` equal cells over
/// pixels `first..=last` by the rule of [`nth_cell`]: the pixels whose
/// left (top) edge p has ⌊(p − first) n / (last − first)⌋ = j, the last
/// cell ending past pixel `last`.
fn nth_span(j: usize, first: i32, last: i32, n: usize) -> [f64; 2] {
    let (first, span) = (f64::from(first), f64::from(last - first));
    let edge = |j: usize| first + (j as f64 * span / n as f64).ceil();
    let to = if j + 1 == n { first + span + 1.0 } else { edge(j + 1) };
    [edge(j), to]
}

/// The grid value of index `i` on `axis` (SI).
pub(super) fn axis_value(axis: &AxisInput, i: usize) -> f64 {
    if axis.count >= 2 {
        axis.min + i as f64 * (axis.max - axis.min) / (axis.count - 1) as f64
    } else {
        axis.min
    }
}

/// Outer edges (SI, sorted) of the first and last cells of an axis whose
/// values are of `kind`. One value or a zero range gets a cell one shown
/// unit wide (1 mm, 1°).
pub(super) fn edges(axis: &AxisInput, kind: Kind) -> Result<(f64, f64), PlotError> {
    if !(axis.min.is_finite() && axis.max.is_finite()) {
        return Err(PlotError::Data(format!("axis range {}..{} is not finite", axis.min, axis.max)));
    }
    let (lo, hi) = (axis.min.min(axis.max), axis.min.max(axis.max));
    let half = if axis.count >= 2 { (hi - lo) / (axis.count - 1) as f64 / 2.0 } else { 0.0 };
    let half = if half > 0.0 { half } else { 0.5 / Unit::of(kind).factor };
    Ok((lo - half, hi + half))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame over columns 10..=110 and rows 20..=80 (100 and 60 pixels
    /// between the outer edges), `nu` × `nv` cells.
    fn frame(u: AxisInput, v: AxisInput) -> PlotFrame {
        PlotFrame {
            left: 10,
            right: 110,
            top: 20,
            bottom: 80,
            u_left: 0.0,
            u_right: 1.0,
            v_top: 1.0,
            v_bottom: 0.0,
            u,
            v,
            u_name: "x".into(),
            v_name: "y".into(),
            u_factor: 1e3,
            u_unit: "mm".into(),
            v_factor: 1e3,
            v_unit: "mm".into(),
            value_factor: 1.0,
            value_unit: String::new(),
            value_label: "det".into(),
            categories: None,
            field: None,
            constant: false,
            colour_range: None,
        }
    }

    fn axis(count: usize) -> AxisInput {
        AxisInput { min: 0.0, max: 1.0, count }
    }

    #[test]
    fn cell_rects_hold_exactly_the_pixels_cell_at_gives_their_cell() {
        // Uneven splits (7 columns over 100 pixels, 3 rows over 60) and a
        // reversed v axis: every pixel of the plot is in the rectangle of
        // the cell cell_at names, and in no other.
        for v in [axis(3), AxisInput { min: 1.0, max: 0.0, count: 3 }] {
            let f = frame(axis(7), v);
            for py in 20..=80 {
                for px in 10..=110 {
                    let (x, y) = (f64::from(px), f64::from(py));
                    let (iu, iv) = f.cell_at(x, y).unwrap();
                    for ju in 0..7 {
                        for jv in 0..3 {
                            let [l, t, w, h] = f.cell_rect(ju, jv).unwrap();
                            let inside = x >= l && x < l + w && y >= t && y < t + h;
                            assert_eq!(inside, (ju, jv) == (iu, iv), "pixel ({px}, {py}), cell ({ju}, {jv})");
                        }
                    }
                }
            }
            assert_eq!(f.cell_rect(7, 0), None);
        }
    }

    #[test]
    fn columns_go_to_the_nearest_centre_and_borders_to_the_right() {
        // 4 cells over 100 pixels: 25 pixels each, centres at 22.5, 47.5,
        // 72.5, 97.5 (pixel coordinates), borders at 35, 60, 85.
        let f = frame(axis(4), axis(3));
        let iu = |px: f64| f.column_cell(px);
        assert_eq!(iu(10.0), Some(0), "the first column, the outer edge");
        assert_eq!(iu(34.0), Some(0), "last pixel left of the first border");
        assert_eq!(iu(35.0), Some(1), "on the border: the cell to the right");
        assert_eq!(iu(34.99), Some(0), "a pointer inside pixel 34");
        assert_eq!(iu(59.0), Some(1));
        assert_eq!(iu(60.0), Some(2));
        assert_eq!(iu(85.0), Some(3));
        assert_eq!(iu(110.0), Some(3), "column right is the last cell's outer edge");
        assert_eq!(iu(110.9), Some(3), "a pointer inside column right");
        assert_eq!(iu(111.0), None);
        assert_eq!(iu(9.99), None, "pixel 9 is outside");
        assert_eq!(iu(f64::NAN), None);
    }

    #[test]
    fn rows_count_from_the_top_and_v_grows_upwards() {
        // 3 cells over 60 pixels: 20 each, borders at rows 40 and 60. The
        // top band is the highest v, iv = 2.
        let f = frame(axis(4), axis(3));
        let iv = |py: f64| f.row_cell(py);
        assert_eq!(iv(20.0), Some(2));
        assert_eq!(iv(39.0), Some(2));
        assert_eq!(iv(40.0), Some(1), "on the border: the cell below");
        assert_eq!(iv(60.0), Some(0));
        assert_eq!(iv(80.0), Some(0));
        assert_eq!(iv(81.0), None);
        assert_eq!(iv(19.5), None);
        assert_eq!(f.cell_at(35.0, 40.0), Some((1, 1)));
        assert_eq!(f.index_at(35.0, 40.0), Some(4 + 1));
        assert_eq!(f.index_at(110.0, 20.0), Some(2 * 4 + 3));
        assert_eq!(f.cell_at(111.0, 40.0), None);
    }

    #[test]
    fn reversed_axes_and_single_cells() {
        let reversed = AxisInput { min: 1.0, max: 0.0, count: 4 };
        let f = frame(reversed, reversed);
        assert_eq!(f.column_cell(10.0), Some(3), "u.min is at the right");
        assert_eq!(f.column_cell(35.0), Some(2));
        assert_eq!(f.row_cell(20.0), Some(0), "v.min is at the top");
        let f = frame(axis(1), axis(1));
        assert_eq!(f.cell_at(10.0, 20.0), Some((0, 0)));
        assert_eq!(f.cell_at(110.0, 80.0), Some((0, 0)));
        let f = frame(axis(0), axis(3));
        assert_eq!(f.cell_at(50.0, 50.0), None);
        let mut narrow = frame(axis(5), axis(5));
        narrow.right = narrow.left;
        assert_eq!(narrow.column_cell(10.5), Some(0));
    }

    #[test]
    fn single_values_get_a_cell_one_shown_unit_wide() {
        let one = AxisInput { min: 0.2, max: 0.2, count: 1 };
        let (lo, hi) = edges(&one, Kind::Length).unwrap();
        assert!((hi - lo - 1e-3).abs() < 1e-15);
        let (lo, hi) = edges(&one, Kind::Angle).unwrap();
        assert!((hi - lo - std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert!(edges(&AxisInput { min: f64::NAN, max: 0.0, count: 2 }, Kind::Length).is_err());
    }
}
