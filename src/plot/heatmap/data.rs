//! What a heatmap reads of a sweep ([`HeatmapData`]) and how a field's grid
//! is found in it and checked.

use serde::Deserialize;

use super::super::PlotError;
use super::HeatmapField;
use crate::api::{AxisInput, Extreme, SweepBudgetOut, SweepGuaranteeOut, SweepResult};

/// What [`draw_heatmap`](super::draw_heatmap) reads of a sweep: the grid,
/// the per-cell fields and the extremes, named and laid out as in
/// [`SweepResult`] (cell (iu, iv) at index `iv · u.count + iu`). A heatmap
/// reads only the grid it shows, `det` (the IKS contour) and `status`; the
/// other grids may be left empty.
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
    /// The guaranteed tolerance's scale s* (with a pose spec).
    #[serde(default)]
    pub guaranteed: Vec<Option<f64>>,
    /// Maximax of `directMax` per input.
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of `inverseMax` per actuator.
    pub minimax: [Option<Extreme>; 3],
    /// The guaranteed tolerance over the region (its minimum), with a pose
    /// spec.
    #[serde(default)]
    pub guarantee: Option<SweepGuaranteeOut>,
    /// The error budget over the region, with a budget.
    #[serde(default)]
    pub budget: Option<SweepBudgetOut>,
    /// The budget's per-cell grids, with a budget (`budgetCells`).
    #[serde(default)]
    pub budget_cells: Option<HeatmapBudgetCells>,
}

/// The budget's per-cell grids as a heatmap reads them (the dominant group
/// as a number).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HeatmapBudgetCells {
    /// Worst-case error per pose component.
    #[serde(default)]
    pub worst: [Vec<Option<f64>>; 6],
    /// Statistical bound per pose component.
    #[serde(default)]
    pub statistical: [Vec<Option<f64>>; 6],
    /// Dominant group index per pose component.
    #[serde(default)]
    pub dominant: [Vec<Option<f64>>; 6],
    /// Synthesis scale, worst case and statistical.
    #[serde(default)]
    pub scale: [Vec<Option<f64>>; 2],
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
            guaranteed: s.guaranteed,
            maximax: m.maximax,
            maximax_planar_norm: m.maximax_planar_norm,
            minimax: m.minimax,
            guarantee: m.guarantee,
            budget: m.budget,
            budget_cells: s.budget_cells.map(|b| HeatmapBudgetCells {
                worst: b.worst,
                statistical: b.statistical,
                dominant: b.dominant.map(|d| d.into_iter().map(|x| x.map(f64::from)).collect()),
                scale: b.scale,
            }),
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
            HeatmapField::Guaranteed => &mut self.guaranteed,
            HeatmapField::BudgetWorst(k) => self.budget_cells_mut().worst.get_mut(k)?,
            HeatmapField::BudgetStatistical(k) => self.budget_cells_mut().statistical.get_mut(k)?,
            HeatmapField::Dominant(k) => self.budget_cells_mut().dominant.get_mut(k)?,
            HeatmapField::SynthesisScale(k) => self.budget_cells_mut().scale.get_mut(k)?,
        })
    }

    /// The budget's grids, created empty when absent.
    fn budget_cells_mut(&mut self) -> &mut HeatmapBudgetCells {
        self.budget_cells.get_or_insert_with(Default::default)
    }

    /// The per-cell grid of `field`.
    ///
    /// # Errors
    ///
    /// [`PlotError::InvalidOption`] for a `directMax`/`inverseMax` index
    /// above 2.
    pub(super) fn grid(&self, field: HeatmapField) -> Result<&[Option<f64>], PlotError> {
        let bad = |name: &str, k: usize| PlotError::InvalidOption(format!("{name} index {k} is not 0, 1 or 2"));
        Ok(match field {
            HeatmapField::Det => &self.det,
            HeatmapField::DirectMax(k) => self.direct_max.get(k).ok_or_else(|| bad("directMax", k))?,
            HeatmapField::PlanarNorm => &self.planar_norm,
            HeatmapField::DirectVolume => &self.direct_volume,
            HeatmapField::InverseMax(k) => self.inverse_max.get(k).ok_or_else(|| bad("inverseMax", k))?,
            HeatmapField::InverseVolume => &self.inverse_volume,
            HeatmapField::Guaranteed => &self.guaranteed,
            HeatmapField::BudgetWorst(k) => self.budget_grid(field, |b| b.worst.get(k))?,
            HeatmapField::BudgetStatistical(k) => self.budget_grid(field, |b| b.statistical.get(k))?,
            HeatmapField::Dominant(k) => self.budget_grid(field, |b| b.dominant.get(k))?,
            HeatmapField::SynthesisScale(k) => self.budget_grid(field, |b| b.scale.get(k))?,
        })
    }

    /// A budget grid of `field`, chosen by `pick`.
    fn budget_grid<'a>(
        &'a self,
        field: HeatmapField,
        pick: impl FnOnce(&'a HeatmapBudgetCells) -> Option<&'a Vec<Option<f64>>>,
    ) -> Result<&'a [Option<f64>], PlotError> {
        let b = self
            .budget_cells
            .as_ref()
            .ok_or_else(|| PlotError::InvalidOption(format!("{} needs a sweep with a budget", field.name())))?;
        pick(b).map(Vec::as_slice).ok_or_else(|| PlotError::InvalidOption(format!("{}: no such grid", field.name())))
    }

    /// Checks that `status`, `det` and `grid` have u.count × v.count cells;
    /// returns that count.
    ///
    /// # Errors
    ///
    /// [`PlotError::Data`] naming the array whose length is wrong.
    pub(super) fn cell_count(&self, grid: &[Option<f64>]) -> Result<usize, PlotError> {
        let n = self.u.count.checked_mul(self.v.count).ok_or_else(|| PlotError::Data("grid size overflows".into()))?;
        let check = |name: &str, len: usize| {
            if len == n {
                Ok(())
            } else {
                Err(PlotError::Data(format!(
                    "{name} has {len} cells, expected {} × {} = {n}",
                    self.u.count, self.v.count
                )))
            }
        };
        check("status", self.status.len())?;
        check("det", self.det.len())?;
        check("the field", grid.len())?;
        Ok(n)
    }
}

/// The value of `field` at cell (`iu`, `iv`) in SI units, if the cell
/// exists and the value is a finite number.
pub fn field_value(sweep: &HeatmapData, field: HeatmapField, iu: usize, iv: usize) -> Option<f64> {
    if iu >= sweep.u.count || iv >= sweep.v.count {
        return None;
    }
    let grid = sweep.grid(field).ok()?;
    grid.get(iv * sweep.u.count + iu).copied().flatten().filter(|x| x.is_finite())
}
