//! The `design` task: a chart over two design or limit parameters, a
//! workspace sweep per design (`model::design_chart`), and each design's
//! workspace indices.

use std::ops::Range;

use super::super::defaults::{design_range, DESIGN_COUNT, MAX_DESIGN_CELLS};
use super::super::design_response::{
    DesignIndex, DesignIndexInfo, DesignInfo, DesignParameterInfo, DesignResult, DesignRowOut,
};
use super::super::error::ApiError;
use super::super::request::DesignTask;
use super::super::units::Quantity;
use super::super::validate::{self, Unit};
use super::sweep::Sweep;
use super::{arr3, echo, mode_names};
use crate::model::{design_chart, DesignAxis, DesignParameter, Geometry, Limits, Refinement};

const F: &str = "task.design";

/// A validated design chart.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Design {
    axes: [DesignAxis; 2],
    sweep: Sweep,
    refine: Refinement,
    threads: usize,
    /// The v rows to compute.
    rows: Range<usize>,
}

impl Design {
    /// Checks `t` against the base robot `g`: two different parameters,
    /// the sweep as the `sweep` task checks it, at most
    /// [`MAX_DESIGN_CELLS`] cells in all (the whole chart's, whatever
    /// `rows` asks for), and `rows` within the v axis: `start` from 0 to
    /// `v.count − 1`, `end` from `start + 1` to `v.count`.
    ///
    /// # Errors
    /// The first field at fault, under `task.design`.
    pub(crate) fn validate(t: &DesignTask, g: &Geometry) -> Result<Design, ApiError> {
        let u = validate::design_axis(&format!("{F}.u"), &t.u)?;
        let v = validate::design_axis(&format!("{F}.v"), &t.v)?;
        if u.parameter == v.parameter {
            return Err(ApiError::new(format!("{F}.v.parameter"), "the two axes must vary different parameters"));
        }
        let sweep = Sweep::validate(&t.sweep, g)
            .map_err(|e| ApiError { field: e.field.replacen("task.sweep", &format!("{F}.sweep"), 1), ..e })?;
        let plane = sweep.plane();
        let cells = u.axis.count * v.axis.count * plane.u.count * plane.v.count;
        if cells > MAX_DESIGN_CELLS {
            return Err(ApiError::new(
                F,
                format!("{cells} cells in all (designs × cells per design); at most {MAX_DESIGN_CELLS}"),
            ));
        }
        let refine = Refinement {
            boundary: t.sweep.refine_boundary.unwrap_or(false),
            extremes: t.sweep.refine_extremes.unwrap_or(false),
        };
        if t.sweep.budget.is_some() {
            return Err(ApiError::new(
                format!("{F}.sweep.budget"),
                "a design chart has no budget index: chart the budget's map with the sweep task, or leave budget out",
            ));
        }
        if t.sweep.threads.is_some() {
            return Err(ApiError::new(
                format!("{F}.sweep.threads"),
                "a design chart sweeps each design on one thread and the designs on many: give threads on the design task",
            ));
        }
        let threads = validate::threads(&format!("{F}.threads"), t.threads)?;
        let rows = match t.rows {
            None => 0..v.axis.count,
            Some(r) => {
                let last = (v.axis.count - 1) as f64;
                validate::within(&format!("{F}.rows.start"), r.start as f64, [0.0, last], Unit::PLAIN)?;
                let end = [(r.start + 1) as f64, v.axis.count as f64];
                validate::within(&format!("{F}.rows.end"), r.end as f64, end, Unit::PLAIN)?;
                r.start..r.end
            }
        };
        Ok(Design { axes: [u, v], sweep, refine, threads, rows })
    }

    /// The chart, `progress` called with the fraction of designs done.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits, progress: &mut dyn FnMut(f64)) -> DesignResult {
        let base = self.sweep.cell_spec(g, l);
        let rows =
            design_chart(&base, self.axes, &self.sweep.plane(), self.refine, self.threads, self.rows.clone(), progress);
        let weights = self.sweep.guarantee().map(|gu| gu.weights);
        let designs = rows
            .iter()
            .map(|r| {
                let [u, v] = r.at;
                match &r.indices {
                    Ok(d) => {
                        // Only a spec has a guarantee to fail.
                        let failure =
                            weights.and_then(|_| self.sweep.region_failure(d.cells, d.reachable, &d.by_status));
                        DesignRowOut {
                            u,
                            v,
                            error: None,
                            cells: d.cells,
                            reachable: d.reachable,
                            reachable_fraction: Some(d.reachable_fraction()),
                            maximax: d.maximax.map(|e| e.map(|e| e.value)),
                            minimax: d.minimax.map(|e| e.map(|e| e.value)),
                            guaranteed_tolerance: d
                                .guaranteed
                                .zip(weights)
                                .filter(|((e, _), _)| e.value.is_finite() && failure.is_none())
                                .map(|((e, _), w)| arr3(&(w * e.value))),
                            binding: d
                                .guaranteed
                                .filter(|_| failure.is_none())
                                .and_then(|(_, b)| b)
                                .map(|b| b.name().into()),
                            guarantee_failure: failure,
                            min_abs_det: d.min_abs_det,
                            conditioning_index: d.conditioning_index,
                        }
                    }
                    Err(e) => DesignRowOut {
                        u,
                        v,
                        error: Some(e.to_string()),
                        cells: 0,
                        reachable: 0,
                        reachable_fraction: None,
                        maximax: [None; 3],
                        minimax: [None; 3],
                        guaranteed_tolerance: None,
                        binding: None,
                        guarantee_failure: None,
                        min_abs_det: None,
                        conditioning_index: None,
                    },
                }
            })
            .collect();
        let values = |a: &DesignAxis| (0..a.axis.count).map(|k| a.axis.value(k)).collect();
        DesignResult {
            robot: echo(g, l),
            mode: mode_names(self.sweep.mode()),
            parameters: self.axes.map(|a| a.parameter.name()),
            units: self.axes.map(|a| kind(a.parameter).into()),
            u: values(&self.axes[0]),
            v: self.rows.clone().map(|k| self.axes[1].axis.value(k)).collect(),
            designs,
        }
    }
}

/// The kind of a parameter's values: a key of `describe.units`.
fn kind(p: DesignParameter) -> &'static str {
    Quantity::angle_or_length(p.is_angle()).name()
}

/// The facts of `describe.design`.
pub(crate) fn design_info() -> DesignInfo {
    DesignInfo {
        parameters: DesignParameter::ALL
            .iter()
            .map(|&p| DesignParameterInfo { name: p.name(), kind: kind(p).into(), default_range: design_range(p) })
            .collect(),
        indices: DesignIndex::ALL
            .iter()
            .map(|&i| DesignIndexInfo {
                name: i.name(),
                label: i.label(),
                unit: i.unit().into(),
                meaning: i.meaning().into(),
            })
            .collect(),
        max_grid: super::super::defaults::MAX_DESIGN_GRID,
        max_cells: MAX_DESIGN_CELLS,
        default_count: DESIGN_COUNT,
    }
}
