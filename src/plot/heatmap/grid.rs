//! What a heatmap's layout reads of its data, whatever the data is
//! ([`CellGrid`]): a grid of cells over two named axes with their units, a
//! status per cell, the IKS contour's grid and the title's context. A
//! sweep is one ([`HeatmapData::cells`]), a design chart another
//! (`design.rs`); both are drawn by the same `draw_cells`.

use super::super::units::{self, kind_of, symbol, DisplayUnits, Kind};
use super::HeatmapData;
use crate::api::AxisInput;

/// A grid of cells as the heatmap's layout reads it (cell (iu, iv) at
/// index `iv · u.count + iu`).
pub(super) struct CellGrid<'a> {
    /// Names of u and v: their symbols label the axes and the hover.
    pub(super) names: [String; 2],
    /// The kinds of u's and v's values (their display units).
    pub(super) kinds: [Kind; 2],
    /// The u axis (SI).
    pub(super) u: AxisInput,
    /// The v axis (SI).
    pub(super) v: AxisInput,
    /// A status code per cell (`describe`'s statuses): which cells count
    /// as reachable, the status colours and legend entries. A grid whose
    /// cells are all values or no values (a design chart) has all 0.
    pub(super) status: &'a [u8],
    /// det of the mode matrix per cell, for the det = 0 contour; `None`:
    /// no such contour.
    pub(super) det: Option<&'a [Option<f64>]>,
    /// What follows the field's title, e.g. `(Zαβ, z = 200 mm)`.
    pub(super) context: String,
}

impl HeatmapData {
    /// The sweep as a [`CellGrid`], its title's context (mode and fixed
    /// input) in `units`.
    pub(super) fn cells(&self, units: &DisplayUnits) -> CellGrid<'_> {
        let fixed_name = self.mode.get(self.fixed_index).map(String::as_str).unwrap_or("?");
        let fixed_unit = units.of(kind_of(fixed_name));
        let context = format!(
            "({}, {} = {}{})",
            units::mode_name(&self.mode),
            symbol(fixed_name),
            units::tick(fixed_unit.show(self.fixed_value)),
            fixed_unit.suffix(),
        );
        CellGrid {
            names: self.axis_names.clone(),
            kinds: [kind_of(&self.axis_names[0]), kind_of(&self.axis_names[1])],
            u: self.u,
            v: self.v,
            status: &self.status,
            det: Some(&self.det),
            context,
        }
    }
}
