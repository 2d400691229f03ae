//! Heatmap of one sweep grid over the (u, v) plane, with the det = 0 locus,
//! unreachable cells, the maximax/minimax point and the current pose.
//!
//! The cells are one raster blit (one pixel buffer the size of the plot
//! area), not one rectangle per cell. The returned [`PlotFrame`] maps pixels
//! to (u, v) and grid cells, so the page can hover and click.

use plotters::backend::RGBPixel;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::units::{self, kind_of, symbol, Kind, Unit};
use super::{
    centred_note, draw_extreme_marker, draw_legend, draw_pose_marker, legend_height, rgb, PlotError, Scale, Swatch,
};
use crate::api::{AxisInput, Extreme, SweepResult};

/// What [`draw_heatmap`] reads of a sweep: the grid, the per-cell fields
/// and the extremes, named and laid out as in [`SweepResult`] (cell (iu,
/// iv) at index `iv · u.count + iu`). A heatmap reads only the grid it
/// shows, `det` (the IKS contour) and `status`; the other grids may be
/// left empty.
///
/// It deserialises from a `SweepResult`'s JSON, whose other fields are
/// ignored, or from a `SweepMeta`'s (grids empty), so the page hands over a response as it came and the wasm
/// module holds no deserialiser for the whole response; natively, convert
/// with `From<SweepResult>` or `From<&SweepResult>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HeatmapData {
    /// Mode variables.
    pub mode: [String; 3],
    /// Index of the fixed input.
    pub fixed_index: usize,
    /// Its value (SI).
    pub fixed_value: f64,
    /// Names of u and v.
    pub axis_names: [String; 2],
    /// The u axis.
    pub u: AxisInput,
    /// The v axis.
    pub v: AxisInput,
    /// Status per cell, as [`SweepResult::status`].
    #[serde(default)]
    pub status: Vec<u8>,
    /// det of the mode matrix per cell.
    #[serde(default)]
    pub det: Vec<Option<f64>>,
    /// Direct max error per input, 3 grids.
    #[serde(default)]
    pub direct_max: [Vec<Option<f64>>; 3],
    /// Direct max planar norm.
    #[serde(default)]
    pub planar_norm: Vec<Option<f64>>,
    /// Direct error volume.
    #[serde(default)]
    pub direct_volume: Vec<Option<f64>>,
    /// Inverse max actuator error, 3 grids.
    #[serde(default)]
    pub inverse_max: [Vec<Option<f64>>; 3],
    /// Inverse error volume.
    #[serde(default)]
    pub inverse_volume: Vec<Option<f64>>,
    /// Maximax of `directMax` per input.
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of `inverseMax` per actuator.
    pub minimax: [Option<Extreme>; 3],
}

impl From<SweepResult> for HeatmapData {
    fn from(s: SweepResult) -> Self {
        let m = s.meta;
        HeatmapData {
            mode: m.mode,
            fixed_index: m.fixed_index,
            fixed_value: m.fixed_value,
            axis_names: m.axis_names,
            u: m.u,
            v: m.v,
            status: s.status,
            det: s.det,
            direct_max: s.direct_max,
            planar_norm: s.planar_norm,
            direct_volume: s.direct_volume,
            inverse_max: s.inverse_max,
            inverse_volume: s.inverse_volume,
            maximax: m.maximax,
            maximax_planar_norm: m.maximax_planar_norm,
            minimax: m.minimax,
        }
    }
}

impl From<&SweepResult> for HeatmapData {
    fn from(s: &SweepResult) -> Self {
        s.clone().into()
    }
}

impl HeatmapData {
    /// The per-cell grid of `field`, to fill it (e.g. from packed arrays);
    /// `None` for a `directMax`/`inverseMax` index above 2.
    pub fn grid_mut(&mut self, field: HeatmapField) -> Option<&mut Vec<Option<f64>>> {
        Some(match field {
            HeatmapField::Det => &mut self.det,
            HeatmapField::DirectMax(k) => self.direct_max.get_mut(k)?,
            HeatmapField::PlanarNorm => &mut self.planar_norm,
            HeatmapField::DirectVolume => &mut self.direct_volume,
            HeatmapField::InverseMax(k) => self.inverse_max.get_mut(k)?,
            HeatmapField::InverseVolume => &mut self.inverse_volume,
        })
    }
}

/// Colour of cells with status 2..=5 (no solution or a limit violated) and
/// any status this plot does not know.
pub const UNREACHABLE_RGB: [u8; 3] = [150, 150, 150];
/// Colour of cells with status 1 (IKS of the mode) and of the det = 0
/// contour.
pub const SINGULAR_RGB: [u8; 3] = [0, 0, 0];
/// Colour of cells with status 6 (direct singularity: JDJM undefined).
pub const DIRECT_SINGULAR_RGB: [u8; 3] = [190, 0, 190];
/// Colour of status-0 cells where the field is `null`.
pub const NO_VALUE_RGB: [u8; 3] = [96, 96, 96];
/// Fill of the maximax/minimax marker (a circle with a white ring).
pub const EXTREME_RGB: [u8; 3] = [255, 40, 40];
/// Fill of the current-pose marker (a square with a black border).
pub const POSE_RGB: [u8; 3] = [255, 255, 255];

/// Which sweep grid a heatmap shows. In JSON a name: `"det"`,
/// `"directMax0"`..`"directMax2"`, `"planarNorm"`, `"directVolume"`,
/// `"inverseMax0"`..`"inverseMax2"`, `"inverseVolume"`; the tagged forms
/// `{"directMax": k}` and `{"inverseMax": k}` are accepted too.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeatmapField {
    /// det of the mode matrix (diverging colours, zero = IKS locus).
    Det,
    /// `directMax[k]`: max |error| of input k (mm or deg).
    DirectMax(usize),
    /// `planarNorm`: max norm of the planar pair's errors (the inputs other
    /// than z: (δx, δy) for XYZ, (δα, δβ) for Zαβ).
    PlanarNorm,
    /// `directVolume` (mm³, or mm·deg² etc. for modes with angles).
    DirectVolume,
    /// `inverseMax[k]`: max |δq_k| in µm.
    InverseMax(usize),
    /// `inverseVolume` in µm³.
    InverseVolume,
}

impl HeatmapField {
    /// The JSON name, e.g. `directMax1`.
    pub fn name(&self) -> String {
        match self {
            HeatmapField::Det => "det".into(),
            HeatmapField::DirectMax(k) => format!("directMax{k}"),
            HeatmapField::PlanarNorm => "planarNorm".into(),
            HeatmapField::DirectVolume => "directVolume".into(),
            HeatmapField::InverseMax(k) => format!("inverseMax{k}"),
            HeatmapField::InverseVolume => "inverseVolume".into(),
        }
    }

    /// The field called `name` (see [`HeatmapField::name`]); the index is
    /// not range-checked here ([`draw_heatmap`] does).
    pub fn from_name(name: &str) -> Option<Self> {
        let indexed = |prefix: &str| name.strip_prefix(prefix).and_then(|k| k.parse().ok());
        Some(match name {
            "det" => HeatmapField::Det,
            "planarNorm" => HeatmapField::PlanarNorm,
            "directVolume" => HeatmapField::DirectVolume,
            "inverseVolume" => HeatmapField::InverseVolume,
            _ => {
                if let Some(k) = indexed("directMax") {
                    HeatmapField::DirectMax(k)
                } else {
                    HeatmapField::InverseMax(indexed("inverseMax")?)
                }
            }
        })
    }
}

impl Serialize for HeatmapField {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.name())
    }
}

/// What [`HeatmapField`]'s JSON may be, for error messages.
const FIELD_NAMES: &str = "det, directMax0..2, planarNorm, directVolume, inverseMax0..2, inverseVolume, \
                           or {\"directMax\": k} / {\"inverseMax\": k}";

/// Reads a name or a one-key map by hand (no untagged enum, which would
/// buffer the value and lose where in the text a bad name was).
struct FieldVisitor;

impl<'de> serde::de::Visitor<'de> for FieldVisitor {
    type Value = HeatmapField;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a heatmap field: {FIELD_NAMES}")
    }

    fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<HeatmapField, E> {
        HeatmapField::from_name(name)
            .ok_or_else(|| E::custom(format!("unknown heatmap field {name:?}; expected {FIELD_NAMES}")))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<HeatmapField, A::Error> {
        use serde::de::Error;
        const TAGS: &[&str] = &["directMax", "inverseMax"];
        let field = match map.next_key::<String>()?.as_deref() {
            Some("directMax") => HeatmapField::DirectMax(map.next_value()?),
            Some("inverseMax") => HeatmapField::InverseMax(map.next_value()?),
            Some(other) => return Err(A::Error::unknown_variant(other, TAGS)),
            None => return Err(A::Error::invalid_length(0, &self)),
        };
        match map.next_key::<serde::de::IgnoredAny>()? {
            None => Ok(field),
            Some(_) => Err(A::Error::invalid_length(2, &self)),
        }
    }
}

impl<'de> Deserialize<'de> for HeatmapField {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(FieldVisitor)
    }
}

/// What to draw over the cells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct Marks {
    /// The field's maximax (`directMax[k]`, `planarNorm`) or minimax
    /// (`inverseMax[k]`) point from the sweep, if it has one (default true).
    pub extreme: bool,
    /// The current pose as `[u, v]` in SI units (m, rad), or none
    /// (`current` is accepted as another name).
    #[serde(alias = "current")]
    pub pose: Option<[f64; 2]>,
    /// The det = 0 contour of the mode matrix (default true).
    pub contour: bool,
}

impl Default for Marks {
    fn default() -> Self {
        Marks { extreme: true, pose: None, contour: true }
    }
}

/// Options of [`draw_heatmap`]. In JSON: `{"field": ..., "marks": {...},
/// "logScale": false, "pixelRatio": 1}`; all but `field` optional.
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
    /// Device pixels per CSS pixel: fonts, lines and markers scale by it,
    /// so a canvas whose backing store is `devicePixelRatio` × its CSS size
    /// looks the same as at ratio 1, only sharper. Default 1.
    #[serde(default = "super::one")]
    pub pixel_ratio: f64,
}

impl HeatmapOptions {
    /// `field` with the default marks, linear colours, pixel ratio 1.
    pub fn new(field: HeatmapField) -> Self {
        HeatmapOptions { field, marks: Marks::default(), log_scale: false, pixel_ratio: 1.0 }
    }
}

/// Where the cells landed: maps backend pixels to (u, v) and grid cells.
///
/// Pixels are the backend's (canvas backing-store pixels on the page, so
/// multiply a mouse event's `offsetX/offsetY` by `devicePixelRatio`). The
/// plot area spans pixel columns `left..=right` and rows `top..=bottom`;
/// with `px`, `py` in those pixels:
///
/// ```text
/// u(px) = uLeft + (px − left) / (right − left) · (uRight − uLeft)
/// v(py) = vTop  + (py − top)  / (bottom − top) · (vBottom − vTop)
/// iu    = round((u − u.min) / (u.max − u.min) · (u.count − 1))   (0 if count = 1)
/// iv    likewise; the cell is valid if 0 ≤ iu < u.count, 0 ≤ iv < v.count
/// index = iv · u.count + iu   (as in SweepResult and HeatmapData)
/// ```
///
/// `uLeft`/`uRight` are the outer edges of the first and last cells (grid
/// values ∓ half a step), so each cell is centred on its grid value.
/// [`PlotFrame::cell_at`] does exactly this; the raster uses it too, so
/// the colour at a cell's centre pixel is that cell's. Shown value = SI
/// value × `*Factor`, in `*Unit`.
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

    /// Whether pixel (`px`, `py`) is inside the plot area (half a pixel of
    /// slack at each edge).
    pub fn contains(&self, px: f64, py: f64) -> bool {
        px >= f64::from(self.left) - 0.5
            && px <= f64::from(self.right) + 0.5
            && py >= f64::from(self.top) - 0.5
            && py <= f64::from(self.bottom) + 0.5
    }

    /// (u, v) in SI at a pixel inside the plot area.
    pub fn uv_at(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        self.contains(px, py).then(|| (self.u_at(px), self.v_at(py)))
    }

    /// The grid cell `(iu, iv)` under a pixel, if any.
    pub fn cell_at(&self, px: f64, py: f64) -> Option<(usize, usize)> {
        let (u, v) = self.uv_at(px, py)?;
        Some((axis_index(&self.u, u)?, axis_index(&self.v, v)?))
    }

    /// The flat index `iv · u.count + iu` of the cell under a pixel.
    pub fn index_at(&self, px: f64, py: f64) -> Option<usize> {
        let (iu, iv) = self.cell_at(px, py)?;
        Some(iv * self.u.count + iu)
    }
}

/// The grid index of value `x` on `axis`: the nearest grid value's, or
/// `None` more than half a step outside.
fn axis_index(axis: &AxisInput, x: f64) -> Option<usize> {
    if axis.count == 0 || !x.is_finite() {
        return None;
    }
    let last = (axis.count - 1) as f64;
    let step = if axis.count >= 2 { (axis.max - axis.min) / last } else { 0.0 };
    let k = if step != 0.0 && step.is_finite() { (x - axis.min) / step } else { 0.0 };
    if !(-0.5 - 1e-9..=last + 0.5 + 1e-9).contains(&k) {
        return None;
    }
    Some(k.round().clamp(0.0, last) as usize)
}

/// The grid value of index `i` on `axis` (SI).
fn axis_value(axis: &AxisInput, i: usize) -> f64 {
    if axis.count >= 2 {
        axis.min + i as f64 * (axis.max - axis.min) / (axis.count - 1) as f64
    } else {
        axis.min
    }
}

/// The value of `field` at cell (`iu`, `iv`) in SI units, if the cell
/// exists and the value is a finite number.
pub fn field_value(sweep: &HeatmapData, field: HeatmapField, iu: usize, iv: usize) -> Option<f64> {
    if iu >= sweep.u.count || iv >= sweep.v.count {
        return None;
    }
    let grid = grid_of(sweep, field).ok()?;
    grid.get(iv * sweep.u.count + iu).copied().flatten().filter(|x| x.is_finite())
}

fn grid_of(sweep: &HeatmapData, field: HeatmapField) -> Result<&[Option<f64>], PlotError> {
    let bad = |name: &str, k: usize| PlotError::InvalidOption(format!("{name} index {k} is not 0, 1 or 2"));
    Ok(match field {
        HeatmapField::Det => &sweep.det,
        HeatmapField::DirectMax(k) => sweep.direct_max.get(k).ok_or_else(|| bad("directMax", k))?,
        HeatmapField::PlanarNorm => &sweep.planar_norm,
        HeatmapField::DirectVolume => &sweep.direct_volume,
        HeatmapField::InverseMax(k) => sweep.inverse_max.get(k).ok_or_else(|| bad("inverseMax", k))?,
        HeatmapField::InverseVolume => &sweep.inverse_volume,
    })
}

/// How a field is labelled, converted and coloured.
struct FieldInfo<'a> {
    grid: &'a [Option<f64>],
    /// Short name for the colour bar, e.g. `max |δx|`.
    quantity: String,
    /// Longer name for the title.
    title: String,
    unit: Unit,
    diverging: bool,
    extreme: Option<(Extreme, &'static str)>,
}

fn describe(sweep: &HeatmapData, field: HeatmapField) -> Result<FieldInfo<'_>, PlotError> {
    let grid = grid_of(sweep, field)?;
    let kinds: Vec<Kind> = sweep.mode.iter().map(|v| kind_of(v)).collect();
    let sym = |k: usize| symbol(&sweep.mode[k]).to_owned();
    let info = |quantity: String, title: String, unit: Unit| FieldInfo {
        grid,
        quantity,
        title,
        unit,
        diverging: false,
        extreme: None,
    };
    Ok(match field {
        HeatmapField::Det => {
            let n = kinds.iter().filter(|k| **k == Kind::Angle).count();
            let unit = if n == 0 {
                Unit::raw("")
            } else {
                let p = units::power(n);
                Unit::raw(&format!("rad{p}/m{p}"))
            };
            FieldInfo { diverging: true, ..info("det".into(), "det of the mode matrix".into(), unit) }
        }
        HeatmapField::DirectMax(k) => FieldInfo {
            extreme: sweep.maximax[k].map(|e| (e, "maximax")),
            ..info(format!("max |δ{}|", sym(k)), format!("Direct sensitivity: max |δ{}|", sym(k)), Unit::of(kinds[k]))
        },
        HeatmapField::PlanarNorm => {
            // The planar pair: the two inputs other than z (the first two
            // if z is not an input).
            let pair: Vec<usize> = match sweep.mode.iter().position(|m| m == "z") {
                Some(iz) => (0..3).filter(|&k| k != iz).collect(),
                None => vec![0, 1],
            };
            let (a, b) = (pair[0], pair[1]);
            let unit = if kinds[a] == kinds[b] { Unit::of(kinds[a]) } else { Unit::raw("m, rad") };
            FieldInfo {
                extreme: sweep.maximax_planar_norm.map(|e| (e, "maximax")),
                ..info(format!("max |(δ{}, δ{})|", sym(a), sym(b)), "Direct sensitivity: planar norm".into(), unit)
            }
        }
        HeatmapField::DirectVolume => {
            let mut factor = 1.0;
            let (mut nl, mut na) = (0, 0);
            for k in &kinds {
                factor *= Unit::of(*k).factor;
                match k {
                    Kind::Length => nl += 1,
                    Kind::Angle => na += 1,
                    Kind::Other => {}
                }
            }
            let mut parts = Vec::new();
            if nl > 0 {
                parts.push(format!("mm{}", units::power(nl)));
            }
            if na > 0 {
                parts.push(format!("deg{}", units::power(na)));
            }
            let unit = Unit { factor, label: parts.join("·") };
            info("volume".into(), "Direct sensitivity: error volume".into(), unit)
        }
        HeatmapField::InverseMax(k) => FieldInfo {
            extreme: sweep.minimax[k].map(|e| (e, "minimax")),
            ..info(format!("max |δq{}|", k + 1), format!("Inverse sensitivity: max |δq{}|", k + 1), Unit::um())
        },
        HeatmapField::InverseVolume => info(
            "volume".into(),
            "Inverse sensitivity: error volume".into(),
            Unit { factor: 1e18, label: "µm³".into() },
        ),
    })
}

const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Blue (negative) – white (zero) – red (positive), ColorBrewer RdBu.
const DIVERGING: [[u8; 3]; 5] = [[33, 102, 172], [103, 169, 207], [247, 247, 247], [239, 138, 98], [178, 24, 43]];

/// Piecewise-linear colour ramp at `t` in 0..=1 (clamped; NaN → 0).
fn ramp(stops: &[[u8; 3]], t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (stops.len() - 1) as f64;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])]
}

/// Value (shown units) → colour.
#[derive(Debug, Clone, Copy)]
enum ColourScale {
    /// Symmetric about zero: −m..m.
    Diverging { m: f64 },
    /// lo..hi.
    Linear { lo: f64, hi: f64 },
    /// log10 range lo..hi.
    Log { lo: f64, hi: f64 },
}

impl ColourScale {
    /// Fits a scale to the values; `None` if there is no finite value.
    fn fit(values: impl Iterator<Item = f64>, diverging: bool, log: bool) -> Option<Self> {
        let values: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        if values.is_empty() {
            return None;
        }
        if diverging {
            let m = values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            return Some(ColourScale::Diverging { m: if m > 0.0 { m } else { 1.0 } });
        }
        if log {
            let pos = values.iter().copied().filter(|x| *x > 0.0);
            let lo = pos.clone().fold(f64::INFINITY, f64::min);
            let hi = pos.fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() && hi.is_finite() {
                let (lo, hi) = (lo.log10(), hi.log10());
                let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) };
                return Some(ColourScale::Log { lo, hi });
            }
        }
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            (lo - pad, hi + pad)
        };
        Some(ColourScale::Linear { lo, hi })
    }

    /// The colour-bar axis range (log10 of the value for a log scale).
    fn axis(&self) -> (f64, f64) {
        match *self {
            ColourScale::Diverging { m } => (-m, m),
            ColourScale::Linear { lo, hi } | ColourScale::Log { lo, hi } => (lo, hi),
        }
    }

    /// Colour at a colour-bar axis value.
    fn colour_at_axis(&self, y: f64) -> [u8; 3] {
        let (lo, hi) = self.axis();
        let t = (y - lo) / (hi - lo);
        match self {
            ColourScale::Diverging { .. } => ramp(&DIVERGING, t),
            _ => ramp(&VIRIDIS, t),
        }
    }

    /// Colour of a shown value.
    fn colour(&self, x: f64) -> [u8; 3] {
        match self {
            ColourScale::Log { lo, .. } => {
                let y = if x > 0.0 { x.log10() } else { *lo };
                self.colour_at_axis(y)
            }
            _ => self.colour_at_axis(x),
        }
    }

    fn is_log(&self) -> bool {
        matches!(self, ColourScale::Log { .. })
    }
}

/// Width of the y label area in CSS pixels.
const LEFT_LABELS: f64 = 70.0;
/// Width of the colour bar and its labels in CSS pixels.
const BAR_WIDTH: f64 = 120.0;

/// Outer edges (SI, sorted) of the first and last cells of an axis.
fn edges(axis: &AxisInput, kind: Kind) -> Result<(f64, f64), PlotError> {
    if !(axis.min.is_finite() && axis.max.is_finite()) {
        return Err(PlotError::Data(format!("axis range {}..{} is not finite", axis.min, axis.max)));
    }
    let (lo, hi) = (axis.min.min(axis.max), axis.min.max(axis.max));
    let half = if axis.count >= 2 { (hi - lo) / (axis.count - 1) as f64 / 2.0 } else { 0.0 };
    let half = if half > 0.0 {
        half
    } else {
        // One value or a zero range: a cell half a mm / half a degree wide.
        match kind {
            Kind::Length => 5e-4,
            Kind::Angle => 0.5_f64.to_radians(),
            Kind::Other => 0.5,
        }
    };
    Ok((lo - half, hi + half))
}

/// Checks that every grid has u.count × v.count cells; returns that count.
fn cell_count(sweep: &HeatmapData, grid: &[Option<f64>]) -> Result<usize, PlotError> {
    let n = sweep.u.count.checked_mul(sweep.v.count).ok_or_else(|| PlotError::Data("grid size overflows".into()))?;
    let check = |name: &str, len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(PlotError::Data(format!(
                "{name} has {len} cells, expected {} × {} = {n}",
                sweep.u.count, sweep.v.count
            )))
        }
    };
    check("status", sweep.status.len())?;
    check("det", sweep.det.len())?;
    check("the field", grid.len())?;
    Ok(n)
}

fn cell_colour(status: u8, value: Option<f64>, scale: Option<&ColourScale>) -> [u8; 3] {
    match status {
        0 => match (value.filter(|x| x.is_finite()), scale) {
            (Some(x), Some(scale)) => scale.colour(x),
            _ => NO_VALUE_RGB,
        },
        1 => SINGULAR_RGB,
        6 => DIRECT_SINGULAR_RGB,
        _ => UNREACHABLE_RGB,
    }
}

/// Whether a cell status is one of the unreachable ones (2..=5, or a
/// status this plot does not know).
fn unreachable(status: u8) -> bool {
    !matches!(status, 0 | 1 | 6)
}

/// Line segments (SI (u, v) pairs) of the det = 0 contour between cell
/// centres, by marching squares with linear interpolation. Only squares
/// whose four corners have status 0, 1 or 6 and a finite det take part; det = 0
/// counts as positive, so a zero grid line is drawn once.
fn det_contour(sweep: &HeatmapData) -> Vec<[(f64, f64); 2]> {
    let (nu, nv) = (sweep.u.count, sweep.v.count);
    let det = |iu: usize, iv: usize| -> Option<f64> {
        let i = iv * nu + iu;
        if unreachable(sweep.status.get(i).copied().unwrap_or(2)) {
            return None;
        }
        sweep.det.get(i).copied().flatten().filter(|d| d.is_finite())
    };
    let mut segments = Vec::new();
    for iv in 0..nv.saturating_sub(1) {
        for iu in 0..nu.saturating_sub(1) {
            let corners = [(iu, iv), (iu + 1, iv), (iu + 1, iv + 1), (iu, iv + 1)];
            let mut d = [0.0; 4];
            let mut ok = true;
            for (k, (a, b)) in corners.iter().enumerate() {
                match det(*a, *b) {
                    Some(x) => d[k] = x,
                    None => ok = false,
                }
            }
            if !ok {
                continue;
            }
            let at = |k: usize| {
                let (a, b) = corners[k];
                (axis_value(&sweep.u, a), axis_value(&sweep.v, b))
            };
            // Crossing on edge k (corner k → corner k+1), if any.
            let crossing = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (d[k], d[(k + 1) % 4]);
                if (a >= 0.0) == (b >= 0.0) {
                    return None;
                }
                let t = a / (a - b);
                let (pa, pb) = (at(k), at((k + 1) % 4));
                Some((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)))
            };
            let e: Vec<Option<(f64, f64)>> = (0..4).map(crossing).collect();
            let found: Vec<(f64, f64)> = e.iter().flatten().copied().collect();
            match found.len() {
                2 => segments.push([found[0], found[1]]),
                4 => {
                    // Saddle: the centre's sign decides which corners join.
                    let centre = d.iter().sum::<f64>() / 4.0;
                    let pairs = if (centre >= 0.0) == (d[0] >= 0.0) { [(0, 1), (2, 3)] } else { [(3, 0), (1, 2)] };
                    for (a, b) in pairs {
                        if let (Some(p), Some(q)) = (e[a], e[b]) {
                            segments.push([p, q]);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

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
/// Fills `area` white (after checking the data), then lays out: title on top; the cells (u to the right, v up, axes in mm or
/// deg after `sweep.axisNames`); a colour bar on the right whose label
/// names the quantity and its unit (mm or deg for direct errors after the
/// input's kind, µm and µm³ for inverse errors, `rad^n/m^n` for det); a
/// legend row at the bottom for the categories that occur. Cell colours:
/// status 2..=5 [`UNREACHABLE_RGB`], status 1 [`SINGULAR_RGB`], status 6
/// [`DIRECT_SINGULAR_RGB`], a `null` value in a status-0 cell
/// [`NO_VALUE_RGB`], else the colour scale
/// (blue–white–red about 0 for det, viridis otherwise). The det = 0
/// contour is drawn in [`SINGULAR_RGB`] whatever the field.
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
    let s = Scale::new(options.pixel_ratio);
    let info = describe(sweep, options.field)?;
    let n = cell_count(sweep, info.grid)?;
    let (u_kind, v_kind) = (kind_of(&sweep.axis_names[0]), kind_of(&sweep.axis_names[1]));
    let (uu, vu) = (Unit::of(u_kind), Unit::of(v_kind));
    let (u_left, u_right) = edges(&sweep.u, u_kind)?;
    let (v_bottom, v_top) = edges(&sweep.v, v_kind)?;

    let reachable = |i: usize| sweep.status[i] <= 1;
    let scale = ColourScale::fit(
        (0..n).filter(|&i| reachable(i)).filter_map(|i| info.grid[i].map(|x| info.unit.show(x))),
        info.diverging,
        options.log_scale,
    );

    let segments = if options.marks.contour { det_contour(sweep) } else { Vec::new() };
    let unit_suffix = if info.unit.label.is_empty() { String::new() } else { format!(" {}", info.unit.label) };
    let mut legend: Vec<(Swatch, String)> = Vec::new();
    if sweep.status.iter().any(|&st| unreachable(st)) {
        legend.push((Swatch::Square(UNREACHABLE_RGB), "unreachable".into()));
    }
    if !segments.is_empty() || sweep.status.contains(&1) {
        legend.push((Swatch::Square(SINGULAR_RGB), "IKS (det = 0)".into()));
    }
    if sweep.status.contains(&6) {
        legend.push((Swatch::Square(DIRECT_SINGULAR_RGB), "direct singularity".into()));
    }
    if (0..n).any(|i| sweep.status[i] == 0 && info.grid[i].filter(|x| x.is_finite()).is_none()) {
        legend.push((Swatch::Square(NO_VALUE_RGB), "no value".into()));
    }
    let extreme = info.extreme.filter(|_| options.marks.extreme);
    if let Some((e, name)) = extreme {
        let value = units::tick(info.unit.show(e.value));
        legend.push((Swatch::Extreme, format!("{name} {value}{unit_suffix}")));
    }
    if options.marks.pose.is_some() {
        legend.push((Swatch::Pose, "pose".into()));
    }

    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    let legend_x = s.ipx(LEFT_LABELS + 8.0);
    let legend_h = legend_height(area, &legend, legend_x, s)?;
    let (upper, legend_area) = area.split_vertically(h.saturating_sub(legend_h));
    let (chart_area, bar_area) = upper.split_horizontally(w.saturating_sub(s.px(BAR_WIDTH)));

    let fixed_name = sweep.mode.get(sweep.fixed_index).map(String::as_str).unwrap_or("?");
    let fixed_unit = Unit::of(kind_of(fixed_name));
    let title = format!(
        "{} ({}, {} = {}{})",
        info.title,
        units::mode_name(&sweep.mode),
        symbol(fixed_name),
        units::tick(fixed_unit.show(sweep.fixed_value)),
        if fixed_unit.label.is_empty() { String::new() } else { format!(" {}", fixed_unit.label) },
    );
    let mut chart = ChartBuilder::on(&chart_area)
        .caption(title, s.font(16.0))
        .margin(s.px(8.0))
        .x_label_area_size(s.px(46.0))
        .y_label_area_size(s.px(LEFT_LABELS))
        .build_cartesian_2d(uu.show(u_left)..uu.show(u_right), vu.show(v_bottom)..vu.show(v_top))?;

    let (xr, yr) = chart.plotting_area().get_pixel_range();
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
        u_name: sweep.axis_names[0].clone(),
        v_name: sweep.axis_names[1].clone(),
        u_factor: uu.factor,
        u_unit: uu.label.clone(),
        v_factor: vu.factor,
        v_unit: vu.label.clone(),
        value_factor: info.unit.factor,
        value_unit: info.unit.label.clone(),
        value_label: info.quantity.clone(),
    };

    // Cells: one blit.
    let colours: Vec<[u8; 3]> =
        (0..n).map(|i| cell_colour(sweep.status[i], info.grid[i].map(|x| info.unit.show(x)), scale.as_ref())).collect();
    let pw = usize::try_from(frame.right - frame.left + 1).unwrap_or(0);
    let ph = usize::try_from(frame.bottom - frame.top + 1).unwrap_or(0);
    let cols: Vec<Option<usize>> =
        (0..pw).map(|i| axis_index(&sweep.u, frame.u_at((frame.left + i as i32).into()))).collect();
    let rows: Vec<Option<usize>> =
        (0..ph).map(|j| axis_index(&sweep.v, frame.v_at((frame.top + j as i32).into()))).collect();
    let plot = chart.plotting_area().strip_coord_spec();
    if n > 0 {
        blit(&plot, (pw, ph), |i, j| Some(colours[rows[j]? * sweep.u.count + cols[i]?]))?;
    } else {
        centred_note(&plot, "empty grid", s)?;
    }

    let show = |(u, v): (f64, f64)| (uu.show(u), vu.show(v));
    let style = rgb(SINGULAR_RGB).stroke_width(s.px(2.0));
    chart.draw_series(segments.iter().map(|[a, b]| PathElement::new(vec![show(*a), show(*b)], style)))?;

    let inside = |u: f64, v: f64| {
        let (px, py) = frame.pixel_of(u, v);
        frame.contains(px, py).then(|| (px.round() as i32 - frame.left, py.round() as i32 - frame.top))
    };
    if let Some((e, _)) = extreme {
        if let Some(p) = inside(e.u, e.v) {
            draw_extreme_marker(&plot, p, s)?;
        }
    }
    if let Some([u, v]) = options.marks.pose {
        match inside(u, v) {
            Some(p) => draw_pose_marker(&plot, p, s)?,
            None => {
                if let Some(last) = legend.last_mut() {
                    last.1 = "pose (outside)".into();
                }
            }
        }
    }

    let u_desc = format!("{}{}", symbol(&sweep.axis_names[0]), uu.bracket());
    let v_desc = format!("{}{}", symbol(&sweep.axis_names[1]), vu.bracket());
    let fmt = |x: &f64| units::tick(*x);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(u_desc)
        .y_desc(v_desc)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .draw()?;

    draw_colour_bar(&bar_area, &frame, scale.as_ref(), &info, s)?;
    draw_legend(&legend_area, &legend, legend_x, s)?;
    Ok(frame)
}

fn draw_colour_bar<DB: DrawingBackend>(
    bar_area: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    scale: Option<&ColourScale>,
    info: &FieldInfo<'_>,
    s: Scale,
) -> Result<(), PlotError> {
    let Some(scale) = scale else {
        return centred_note(bar_area, "no data", s);
    };
    let (bx, by) = bar_area.get_pixel_range();
    let top = u32::try_from(frame.top - by.start).unwrap_or(0);
    let bottom = u32::try_from(by.end - 1 - frame.bottom).unwrap_or(0);
    let (lo, hi) = scale.axis();
    let mut bar = ChartBuilder::on(bar_area)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left(s.px(8.0))
        .margin_right(s.px(2.0))
        .set_label_area_size(LabelAreaPosition::Right, s.px(84.0).min(bx.len() as u32 / 2 + 1))
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    let (pr, yr) = bar.plotting_area().get_pixel_range();
    let (w, h) = (pr.len(), yr.len());
    blit(&bar.plotting_area().strip_coord_spec(), (w, h), |_, j| {
        let t = if h > 1 { j as f64 / (h - 1) as f64 } else { 0.0 };
        Some(scale.colour_at_axis(hi + t * (lo - hi)))
    })?;
    let label = format!("{}{}{}", if scale.is_log() { "log scale: " } else { "" }, info.quantity, info.unit.bracket());
    let log = scale.is_log();
    let fmt = move |y: &f64| {
        if log {
            units::tick(10_f64.powf(*y))
        } else {
            units::tick(*y)
        }
    };
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&fmt)
        .y_desc(label)
        .label_style(s.font(12.0))
        .axis_desc_style(s.font(13.0))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_hits_its_stops() {
        assert_eq!(ramp(&VIRIDIS, 0.0), VIRIDIS[0]);
        assert_eq!(ramp(&VIRIDIS, 1.0), VIRIDIS[8]);
        assert_eq!(ramp(&DIVERGING, 0.5), [247, 247, 247]);
        assert_eq!(ramp(&VIRIDIS, f64::NAN), VIRIDIS[0]);
    }

    #[test]
    fn sentinel_colours_are_not_on_the_ramps() {
        for k in 0..=1000 {
            let t = f64::from(k) / 1000.0;
            for c in [ramp(&VIRIDIS, t), ramp(&DIVERGING, t)] {
                for s in [UNREACHABLE_RGB, SINGULAR_RGB, NO_VALUE_RGB, DIRECT_SINGULAR_RGB] {
                    assert_ne!(c, s, "t = {t}");
                }
            }
        }
    }

    #[test]
    fn axis_index_rounds_to_the_nearest_grid_value() {
        let a = AxisInput { min: -0.1, max: 0.1, count: 5 };
        assert_eq!(axis_index(&a, -0.1), Some(0));
        assert_eq!(axis_index(&a, 0.024), Some(2));
        assert_eq!(axis_index(&a, 0.026), Some(3));
        assert_eq!(axis_index(&a, 0.124), Some(4));
        assert_eq!(axis_index(&a, 0.13), None);
        let reversed = AxisInput { min: 0.1, max: -0.1, count: 5 };
        assert_eq!(axis_index(&reversed, -0.1), Some(4));
        let single = AxisInput { min: 0.2, max: 0.2, count: 1 };
        assert_eq!(axis_index(&single, 0.2), Some(0));
    }

    #[test]
    fn zero_range_scale_is_padded() {
        let s = ColourScale::fit([2.0, 2.0].into_iter(), false, false);
        let Some(ColourScale::Linear { lo, hi }) = s else { panic!("{s:?}") };
        assert!(lo < 2.0 && hi > 2.0);
        assert!(ColourScale::fit(std::iter::empty(), false, false).is_none());
    }
}
