//! Where a heatmap's cells landed: [`PlotFrame`] maps backend pixels to
//! (u, v) and to grid cells, by the one rule the raster uses too.

use serde::{Deserialize, Serialize};

use super::super::units::{Kind, Unit};
use super::super::PlotError;
use crate::api::AxisInput;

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

    /// The flat index `iv · u.count + iu` of the cell under a pixel.
    pub fn index_at(&self, px: f64, py: f64) -> Option<usize> {
        let (iu, iv) = self.cell_at(px, py)?;
        Some(iv * self.u.count + iu)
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
        }
    }

    fn axis(count: usize) -> AxisInput {
        AxisInput { min: 0.0, max: 1.0, count }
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
