//! A sweep in flat arrays, for handing to JavaScript as typed arrays
//! without a per-cell JSON round trip: the sweep's [`SweepMeta`], the
//! statuses as bytes, and the per-cell fields ([`PACKED_FIELDS`]) as one
//! `f64` array in which NaN stands for `null`.
//!
//! The budget's fields (with a `budget` request) come after the eleven of
//! every sweep: the worst-case and the statistical error per pose
//! component, the dominant group per component (its index into
//! `budget.groups`, as a number) and the synthesis scales.

use super::budget_response::SweepBudgetCells;
use super::error::ApiError;
use super::response::{SweepMeta, SweepResult};
use crate::model::Sweep;

/// The per-cell fields of [`SweepResult`] in the packed order, each
/// `cells` long: det, directMax[0..3], planarNorm, directVolume,
/// inverseMax[0..3], inverseVolume, guaranteed (all NaN without a pose
/// spec), then the budget's 20 (module docs; NaN without a budget).
pub const PACKED_FIELDS: [&str; 31] = [
    "det",
    "directMax0",
    "directMax1",
    "directMax2",
    "planarNorm",
    "directVolume",
    "inverseMax0",
    "inverseMax1",
    "inverseMax2",
    "inverseVolume",
    "guaranteed",
    "budgetWorstX",
    "budgetWorstY",
    "budgetWorstZ",
    "budgetWorstAlpha",
    "budgetWorstBeta",
    "budgetWorstGamma",
    "budgetStatisticalX",
    "budgetStatisticalY",
    "budgetStatisticalZ",
    "budgetStatisticalAlpha",
    "budgetStatisticalBeta",
    "budgetStatisticalGamma",
    "dominantX",
    "dominantY",
    "dominantZ",
    "dominantAlpha",
    "dominantBeta",
    "dominantGamma",
    "synthesisScale",
    "synthesisScaleStatistical",
];

/// The fields every sweep has, before the budget's.
const SWEEP_FIELDS: usize = 11;

/// The budget's 20 columns of `cells` values (NaN without a budget).
fn budget_columns(b: Option<&SweepBudgetCells>, cells: usize) -> Vec<Vec<f64>> {
    let nan = || vec![f64::NAN; cells];
    let Some(b) = b else { return (SWEEP_FIELDS..PACKED_FIELDS.len()).map(|_| nan()).collect() };
    let col =
        |v: &Vec<Option<f64>>| if v.is_empty() { nan() } else { v.iter().map(|x| x.unwrap_or(f64::NAN)).collect() };
    let dom = |v: &Vec<Option<u8>>| v.iter().map(|x| x.map_or(f64::NAN, f64::from)).collect();
    b.worst
        .iter()
        .chain(&b.statistical)
        .map(col)
        .chain(b.dominant.iter().map(dom))
        .chain(b.scale.iter().map(col))
        .collect()
}

/// The budget's cells back from its 20 columns (`synthesis`: the scale
/// columns hold values).
fn budget_cells(columns: &[f64], cells: usize, synthesis: bool) -> SweepBudgetCells {
    let col = |k: usize| -> Vec<Option<f64>> {
        columns[k * cells..(k + 1) * cells].iter().map(|v| v.is_finite().then_some(*v)).collect()
    };
    SweepBudgetCells {
        worst: std::array::from_fn(col),
        statistical: std::array::from_fn(|k| col(6 + k)),
        dominant: std::array::from_fn(|k| col(12 + k).into_iter().map(|v| v.map(|x| x as u8)).collect()),
        scale: std::array::from_fn(|k| if synthesis { col(18 + k) } else { Vec::new() }),
    }
}

/// A sweep split into its small part and two flat arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedSweep {
    /// The grid, the extremes and the counts.
    pub meta: SweepMeta,
    /// Status per cell (as `SweepResult::status`).
    pub status: Vec<u8>,
    /// [`PACKED_FIELDS`] one after the other, NaN for `null`.
    pub values: Vec<f64>,
}

fn fields_mut(s: &mut SweepResult) -> [&mut Vec<Option<f64>>; 11] {
    let [d0, d1, d2] = &mut s.direct_max;
    let [i0, i1, i2] = &mut s.inverse_max;
    [
        &mut s.det,
        d0,
        d1,
        d2,
        &mut s.planar_norm,
        &mut s.direct_volume,
        i0,
        i1,
        i2,
        &mut s.inverse_volume,
        &mut s.guaranteed,
    ]
}

impl PackedSweep {
    /// Packs the core's sweep `s` under its `meta`; non-finite values
    /// become NaN (`null`).
    pub(crate) fn from_core(meta: SweepMeta, s: &Sweep) -> PackedSweep {
        let [d0, d1, d2] = &s.direct_max;
        let [i0, i1, i2] = &s.inverse_max;
        let fields = [&s.det, d0, d1, d2, &s.planar_norm, &s.direct_volume, i0, i1, i2, &s.inverse_volume];
        let cells = s.status.len();
        let mut values = Vec::with_capacity(PACKED_FIELDS.len() * cells);
        for field in fields {
            values.extend(field.iter().map(|&v| if v.is_finite() { v } else { f64::NAN }));
        }
        // Without a guarantee the core keeps no s* grid.
        match s.guaranteed.len() {
            0 => values.resize(values.len() + cells, f64::NAN),
            _ => values.extend(s.guaranteed.iter().map(|&v| if v.is_finite() { v } else { f64::NAN })),
        }
        let b = s.budget.as_ref().map(|b| {
            let col = |v: &Vec<f64>| v.iter().map(|&x| x.is_finite().then_some(x)).collect::<Vec<_>>();
            SweepBudgetCells {
                worst: b.worst.each_ref().map(col),
                statistical: b.statistical.each_ref().map(col),
                dominant: b.dominant.clone(),
                scale: b.scale.each_ref().map(col),
            }
        });
        values.extend(budget_columns(b.as_ref(), cells).into_iter().flatten());
        PackedSweep { meta, status: s.status.iter().map(|&c| c as u8).collect(), values }
    }

    /// Packs a sweep.
    pub fn pack(mut sweep: SweepResult) -> PackedSweep {
        let status = std::mem::take(&mut sweep.status);
        let mut values = Vec::with_capacity(PACKED_FIELDS.len() * status.len());
        for field in fields_mut(&mut sweep) {
            let start = values.len();
            values.extend(std::mem::take(field).into_iter().map(|v| v.unwrap_or(f64::NAN)));
            // An absent grid (`guaranteed` without a pose spec) packs as NaN.
            values.resize(start + status.len(), f64::NAN);
        }
        values.extend(budget_columns(sweep.budget_cells.as_ref(), status.len()).into_iter().flatten());
        PackedSweep { meta: sweep.meta, status, values }
    }

    /// Unpacks into a [`SweepResult`]; non-finite values become `null`.
    ///
    /// # Errors
    /// When the lengths do not match the grid of `meta` (`field` names the
    /// array at fault).
    pub fn unpack(self) -> Result<SweepResult, ApiError> {
        let PackedSweep { meta, status, values } = self;
        let cells = check_lengths(meta.u.count, meta.v.count, status.len(), values.len())?;
        let mut sweep = SweepResult {
            meta,
            status,
            det: Vec::new(),
            direct_max: Default::default(),
            planar_norm: Vec::new(),
            direct_volume: Vec::new(),
            inverse_max: Default::default(),
            inverse_volume: Vec::new(),
            guaranteed: Vec::new(),
            budget_cells: None,
        };
        for (k, field) in fields_mut(&mut sweep).into_iter().enumerate() {
            *field = values[k * cells..(k + 1) * cells].iter().map(|v| v.is_finite().then_some(*v)).collect();
        }
        // Without a pose spec the s* grid is absent, as in `SweepResult`.
        if sweep.meta.guarantee.is_none() {
            sweep.guaranteed.clear();
        }
        if let Some(b) = &sweep.meta.budget {
            let synthesis = b.synthesis.is_some();
            sweep.budget_cells = Some(budget_cells(&values[SWEEP_FIELDS * cells..], cells, synthesis));
        }
        Ok(sweep)
    }
}

/// Checks packed arrays of `status_len` statuses and `values_len` values
/// against a `nu` × `nv` grid; returns the number of cells.
///
/// # Errors
/// `status` or `values` (the array at fault) with the lengths found and
/// needed.
pub fn check_lengths(nu: usize, nv: usize, status_len: usize, values_len: usize) -> Result<usize, ApiError> {
    let cells = nu.saturating_mul(nv);
    if status_len != cells {
        return Err(ApiError::new("status", format!("{status_len} statuses for a grid of {cells} cells")));
    }
    if values_len != PACKED_FIELDS.len().saturating_mul(cells) {
        return Err(ApiError::new("values", format!("{values_len} values; need {} × {cells}", PACKED_FIELDS.len())));
    }
    Ok(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::{Response, Task};

    #[test]
    fn pack_then_unpack_is_the_identity() {
        // Without and with a pose spec (the `guaranteed` grid absent, then
        // present).
        for spec in ["", r#", "poseSpec": {"x": 1e-5, "z": 2e-5}"#] {
            let task = format!(
                r#"{{"mode": ["x","y","z"], "fixedValue": 0.2{spec},
                    "u": {{"min": -0.07, "max": 0.07, "count": 9}}, "v": {{"min": -0.07, "max": 0.07, "count": 7}}}}"#
            );
            let req = crate::api::Request {
                geometry: Default::default(),
                limits: Default::default(),
                task: Task::Sweep(serde_json::from_str(&task).unwrap()),
            };
            let Ok(Response::Sweep(s)) = crate::run(&req) else { panic!("sweep failed") };
            // The grid has reachable, IKS and unreachable cells, so nulls too.
            assert!(s.status.contains(&0) && s.status.contains(&1) && s.status.iter().any(|&c| c >= 2));
            assert_eq!(s.guaranteed.is_empty(), spec.is_empty());
            let packed = PackedSweep::pack((*s).clone());
            assert_eq!(packed.values.len(), PACKED_FIELDS.len() * 63);
            assert_eq!(packed.meta, s.meta);
            // The direct route from the core packs the same arrays.
            let direct = crate::api::run_sweep_packed(&req, &mut |_| {}).unwrap();
            assert_eq!(direct.meta, packed.meta);
            assert_eq!(direct.status, packed.status);
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            assert!(direct.values.iter().zip(&packed.values).all(|(&a, &b)| same(a, b)));
            assert_eq!(packed.unpack().unwrap(), *s);
        }
    }

    #[test]
    fn unpack_checks_lengths() {
        let req: crate::api::Request = serde_json::from_str(
            r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
                "u": {"min": -0.1, "max": 0.1, "count": 3}, "v": {"min": -0.1, "max": 0.1, "count": 3}}}}"#,
        )
        .unwrap();
        let Ok(Response::Sweep(s)) = crate::run(&req) else { panic!("sweep failed") };
        let mut p = PackedSweep::pack(*s);
        p.values.pop();
        assert_eq!(p.unpack().unwrap_err().field, "values");
    }
}
