//! A categorical per-cell field of a sweep (e.g. the dominant error source
//! of each cell): small integers naming categories, drawn in a discrete
//! palette with a legend of the category names that occur.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::super::units::{symbol, DisplayUnits};
use super::super::{PlotError, Scale, Swatch};
use super::colour::cell_colour;
use super::{draw_cells, ColourBar, HeatmapData, HeatmapField, HeatmapOptions, Marks, Paint, PlotFrame, NO_VALUE_RGB};
use crate::model::{PoseVar, GROUPS};

/// The categories' colours, category k in `CATEGORY_RGB[k % 16]`:
/// Tableau 20 without its greys, which mean "unreachable" and "no value"
/// here.
pub const CATEGORY_RGB: [[u8; 3]; 16] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [188, 189, 34],
    [23, 190, 207],
    [174, 199, 232],
    [255, 187, 120],
    [152, 223, 138],
    [255, 152, 150],
    [197, 176, 213],
    [196, 156, 148],
    [219, 219, 141],
];

/// A categorical per-cell field: `values[i]` is the index into `names` of
/// cell i's category (cell (iu, iv) at `iv · u.count + iu`, as in
/// [`HeatmapData`]), `null` (or NaN) where the cell has none. In JSON:
/// `{"title": "dominant error source", "names": ["actuators", "base
/// point, tangential", …], "values": [0, 1, null, …]}`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CategoricalField {
    /// What the categories are, for the title and the hover read-out.
    pub title: String,
    /// Category k's name, for the legend.
    pub names: Vec<String>,
    /// Per cell, a category index.
    #[serde(default)]
    pub values: Vec<Option<f64>>,
}

/// Options of [`draw_categorical_heatmap`]. In JSON: `{"marks": {...},
/// "pixelRatio": 1}`, both optional; of the marks only `pose` and
/// `contour` apply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct CategoricalOptions {
    /// The current pose and the det = 0 contour.
    #[serde(default)]
    pub marks: Marks,
    /// Device pixels per CSS pixel (default 1).
    #[serde(default = "super::super::one")]
    pub pixel_ratio: f64,
    /// Display units of the axes (default mm, °).
    #[serde(default)]
    pub units: DisplayUnits,
}

impl Default for CategoricalOptions {
    fn default() -> Self {
        CategoricalOptions { marks: Marks::default(), pixel_ratio: 1.0, units: DisplayUnits::default() }
    }
}

/// The category of a cell value: `None` for no value.
///
/// # Errors
///
/// [`PlotError::Data`] for a value that is not an index into `count`
/// names.
fn category(value: Option<f64>, count: usize, cell: usize) -> Result<Option<usize>, PlotError> {
    let Some(x) = value.filter(|x| !x.is_nan()) else {
        return Ok(None);
    };
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < count as f64 {
        Ok(Some(x as usize))
    } else {
        Err(PlotError::Data(format!("cell {cell}: {x} is not a category index below {count}")))
    }
}

/// Draws `field`, a categorical per-cell field over `sweep`'s grid, as
/// [`draw_heatmap`](super::draw_heatmap) draws a continuous one (title,
/// axes, det = 0 contour, pose marker, statuses and returned frame the
/// same), but a status-0 cell of category k is coloured
/// [`CATEGORY_RGB`]`[k % 16]`, one without a category [`NO_VALUE_RGB`],
/// and there is no colour bar: the legend names each category that occurs
/// in a status-0 cell, in index order. The frame's value factor is 1, its
/// unit empty, its label `field.title` and its `categories` the names.
///
/// # Errors
///
/// [`PlotError::Data`] if `field.values` or the sweep's `status` or `det`
/// do not have u.count × v.count cells, if a value is not an index into
/// `field.names`, or if an axis range is not finite;
/// [`PlotError::Backend`] if drawing fails.
pub fn draw_categorical_heatmap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweep: &HeatmapData,
    field: &CategoricalField,
    options: &CategoricalOptions,
) -> Result<PlotFrame, PlotError> {
    let s = Scale::new(options.pixel_ratio);
    let n = sweep.cell_count(&field.values)?;
    let cats = (0..n).map(|i| category(field.values[i], field.names.len(), i)).collect::<Result<Vec<_>, _>>()?;
    let colours: Vec<[u8; 3]> = (0..n)
        .map(|i| match (sweep.status[i], cats[i]) {
            (0, Some(k)) => CATEGORY_RGB[k % CATEGORY_RGB.len()],
            (0, None) => NO_VALUE_RGB,
            (st, _) => cell_colour(st, None, None),
        })
        .collect();
    let mut seen = vec![false; field.names.len()];
    for (&st, cat) in sweep.status.iter().zip(&cats) {
        if let (0, Some(k)) = (st, *cat) {
            seen[k] = true;
        }
    }
    let legend = field
        .names
        .iter()
        .enumerate()
        .filter(|(k, _)| seen[*k])
        .map(|(k, name)| (Swatch::Square(CATEGORY_RGB[k % CATEGORY_RGB.len()]), name.clone()))
        .collect();
    let paint = Paint {
        title: field.title.clone(),
        colours,
        legend,
        no_value: (0..n).any(|i| sweep.status[i] == 0 && cats[i].is_none()),
        level: Vec::new(),
        extreme: None,
        bar: ColourBar::None,
        value: (1.0, String::new(), field.title.clone()),
        categories: Some(field.names.clone()),
        field: None,
        constant: false,
        colour_range: None,
    };
    draw_cells(area, &sweep.cells(&options.units), paint, &options.marks, &options.units, s)
}

/// The heatmap of `dominant{X…Gamma}` (pose component `k`): the sweep's
/// dominant error source per cell as a categorical map, its categories the
/// labels of the sweep's `budget.groups` (the core's group labels).
///
/// # Errors
///
/// As [`draw_categorical_heatmap`]; [`PlotError::InvalidOption`] for a
/// sweep without a budget or `k` past γ.
pub(super) fn draw_dominant<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweep: &HeatmapData,
    k: usize,
    options: &HeatmapOptions,
) -> Result<PlotFrame, PlotError> {
    let field = HeatmapField::Dominant(k);
    let values = sweep.grid(field)?.to_vec();
    let var = PoseVar::ALL
        .get(k)
        .ok_or_else(|| PlotError::InvalidOption(format!("{}: no such pose component", field.name())))?;
    let label = |name: &String| GROUPS.iter().find(|g| g.name == name).map_or_else(|| name.clone(), |g| g.label.into());
    let names = sweep.budget.as_ref().map(|b| b.groups.iter().map(label).collect()).unwrap_or_default();
    let field = CategoricalField { title: format!("Dominant error source of δ{}", symbol(var.name())), names, values };
    let options = CategoricalOptions { marks: options.marks, pixel_ratio: options.pixel_ratio, units: options.units };
    let mut frame = draw_categorical_heatmap(area, sweep, &field, &options)?;
    frame.field = Some(HeatmapField::Dominant(k).name());
    Ok(frame)
}

#[cfg(test)]
mod tests {
    use super::super::colour::{DIRECT_SINGULAR_RGB, FAIL_RGB, PASS_RGB, SINGULAR_RGB, THRESHOLD_RGB, UNREACHABLE_RGB};
    use super::*;

    #[test]
    fn categories_are_indices_and_their_colours_are_distinct() {
        assert_eq!(category(Some(2.0), 3, 0), Ok(Some(2)));
        assert_eq!(category(None, 3, 0), Ok(None));
        assert_eq!(category(Some(f64::NAN), 3, 0), Ok(None));
        for bad in [3.0, -1.0, 0.5, f64::INFINITY] {
            assert!(matches!(category(Some(bad), 3, 7), Err(PlotError::Data(m)) if m.contains("cell 7")), "{bad}");
        }
        for (k, c) in CATEGORY_RGB.iter().enumerate() {
            assert!(!CATEGORY_RGB[..k].contains(c), "colour {k} repeats");
            for sentinel in
                [UNREACHABLE_RGB, SINGULAR_RGB, NO_VALUE_RGB, DIRECT_SINGULAR_RGB, PASS_RGB, FAIL_RGB, THRESHOLD_RGB]
            {
                assert_ne!(*c, sentinel, "colour {k}");
            }
        }
    }
}
