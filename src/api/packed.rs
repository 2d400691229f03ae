//! A sweep in flat arrays, for handing to JavaScript as typed arrays
//! without a per-cell JSON round trip: the sweep's [`SweepMeta`], the
//! statuses as bytes, and the per-cell fields ([`PACKED_FIELDS`]) as one
//! `f64` array in which NaN stands for `null`.
//!
//! A sweep packs only the fields it computes ([`packed_fields`]): the ten
//! of every sweep, `guaranteed` with a pose spec, and with a `budget`
//! request the budget's: the worst-case and the statistical error per pose
//! component, the dominant group per component (its index into
//! `budget.groups`, as a number) and the synthesis scales.

use super::budget_response::SweepBudgetCells;
use super::error::ApiError;
use super::response::{SweepMeta, SweepResult};
use super::task::finite;
use crate::model::Sweep;

/// The per-cell fields of [`SweepResult`] in the packed order: det,
/// directMax[0..3], planarNorm, directVolume, inverseMax[0..3],
/// inverseVolume, guaranteed, then the budget's 20 (module docs). A packed
/// sweep holds those of them its sweep computes ([`packed_fields`]), each
/// `cells` long.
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

/// The fields every sweep has: det to inverseVolume.
const SWEEP_FIELDS: usize = 10;
/// The budget's fields without the synthesis: worst case, statistical,
/// dominant group, six each.
const BUDGET_FIELDS: usize = 18;

/// Which of the optional groups of fields a sweep under its meta computed:
/// the one rule [`packed_fields`], the packing and the unpacking follow.
struct Groups {
    /// `guaranteed`, with a pose spec (`meta.guarantee`).
    guaranteed: bool,
    /// The budget's eighteen, with a budget.
    budget: bool,
    /// The synthesis's two scales, with a synthesis.
    synthesis: bool,
}

impl Groups {
    fn of(meta: &SweepMeta) -> Groups {
        let budget = meta.budget.as_ref();
        Groups {
            guaranteed: meta.guarantee.is_some(),
            budget: budget.is_some(),
            synthesis: budget.is_some_and(|b| b.synthesis.is_some()),
        }
    }
}

/// The names of the fields a packed sweep under `meta` holds, in the order
/// of [`PACKED_FIELDS`]: the ten of every sweep, then `guaranteed` with a
/// pose spec (`meta.guarantee`), the budget's eighteen with a budget, and
/// the synthesis's two scales with a synthesis. A field a sweep does not
/// compute is not packed.
pub fn packed_fields(meta: &SweepMeta) -> Vec<&'static str> {
    let g = Groups::of(meta);
    let groups = [
        (true, 0..SWEEP_FIELDS),
        (g.guaranteed, SWEEP_FIELDS..SWEEP_FIELDS + 1),
        (g.budget, SWEEP_FIELDS + 1..SWEEP_FIELDS + 1 + BUDGET_FIELDS),
        (g.synthesis, SWEEP_FIELDS + 1 + BUDGET_FIELDS..PACKED_FIELDS.len()),
    ];
    groups.into_iter().filter(|(has, _)| *has).flat_map(|(_, r)| PACKED_FIELDS[r].iter().copied()).collect()
}

/// A value as packed: NaN for a value a response holds as `null`
/// ([`finite`]).
fn packed(v: f64) -> f64 {
    finite(v).unwrap_or(f64::NAN)
}

/// The budget's columns of `cells` values, 18, or 20 with a `synthesis`
/// (NaN where a column is absent).
fn budget_columns(b: Option<&SweepBudgetCells>, synthesis: bool, cells: usize) -> Vec<Vec<f64>> {
    let n = BUDGET_FIELDS + if synthesis { 2 } else { 0 };
    let Some(b) = b else { return vec![vec![f64::NAN; cells]; n] };
    let col = |v: &Vec<Option<f64>>| {
        if v.is_empty() {
            vec![f64::NAN; cells]
        } else {
            v.iter().map(|x| x.unwrap_or(f64::NAN)).collect()
        }
    };
    let dom = |v: &Vec<Option<u8>>| v.iter().map(|x| x.map_or(f64::NAN, f64::from)).collect();
    let scales = b.scale.iter().take(if synthesis { 2 } else { 0 }).map(col);
    b.worst.iter().chain(&b.statistical).map(col).chain(b.dominant.iter().map(dom)).chain(scales).collect()
}

/// The budget's cells back from its columns (`synthesis`: the two scale
/// columns follow the eighteen).
fn budget_cells(columns: &[f64], cells: usize, synthesis: bool) -> SweepBudgetCells {
    let col =
        |k: usize| -> Vec<Option<f64>> { columns[k * cells..(k + 1) * cells].iter().copied().map(finite).collect() };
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
    /// The fields of [`packed_fields`]`(&meta)` one after the other, NaN
    /// for `null`.
    pub values: Vec<f64>,
}

fn fields_mut(s: &mut SweepResult) -> [&mut Vec<Option<f64>>; SWEEP_FIELDS] {
    let [d0, d1, d2] = &mut s.direct_max;
    let [i0, i1, i2] = &mut s.inverse_max;
    [&mut s.det, d0, d1, d2, &mut s.planar_norm, &mut s.direct_volume, i0, i1, i2, &mut s.inverse_volume]
}

impl PackedSweep {
    /// The names of the fields [`values`](Self::values) holds, in order:
    /// [`packed_fields`] of the meta.
    pub fn fields(&self) -> Vec<&'static str> {
        packed_fields(&self.meta)
    }

    /// Packs the core's sweep `s` under its `meta`; non-finite values
    /// become NaN (`null`).
    pub(crate) fn from_core(meta: SweepMeta, s: &Sweep) -> PackedSweep {
        let [d0, d1, d2] = &s.direct_max;
        let [i0, i1, i2] = &s.inverse_max;
        let fields = [&s.det, d0, d1, d2, &s.planar_norm, &s.direct_volume, i0, i1, i2, &s.inverse_volume];
        let cells = s.status.len();
        let mut values = Vec::with_capacity(packed_fields(&meta).len() * cells);
        let g = Groups::of(&meta);
        for field in fields {
            values.extend(field.iter().copied().map(packed));
        }
        if g.guaranteed {
            match s.guaranteed.len() {
                0 => values.resize(values.len() + cells, f64::NAN),
                _ => values.extend(s.guaranteed.iter().copied().map(packed)),
            }
        }
        if g.budget {
            let cells_of = s.budget.as_ref().map(|b| {
                let col = |v: &Vec<f64>| v.iter().copied().map(finite).collect::<Vec<_>>();
                SweepBudgetCells {
                    worst: b.worst.each_ref().map(col),
                    statistical: b.statistical.each_ref().map(col),
                    dominant: b.dominant.clone(),
                    scale: b.scale.each_ref().map(col),
                }
            });
            let columns = budget_columns(cells_of.as_ref(), g.synthesis, cells);
            values.extend(columns.into_iter().flatten());
        }
        PackedSweep { meta, status: s.status.iter().map(|&c| c as u8).collect(), values }
    }

    /// Packs a sweep.
    pub fn pack(mut sweep: SweepResult) -> PackedSweep {
        let status = std::mem::take(&mut sweep.status);
        let cells = status.len();
        let mut values = Vec::with_capacity(packed_fields(&sweep.meta).len() * cells);
        let mut column = |field: Vec<Option<f64>>| {
            let start = values.len();
            values.extend(field.into_iter().map(|v| v.unwrap_or(f64::NAN)));
            values.resize(start + cells, f64::NAN);
        };
        for field in fields_mut(&mut sweep) {
            column(std::mem::take(field));
        }
        let g = Groups::of(&sweep.meta);
        if g.guaranteed {
            // An s* grid left out of the JSON packs as NaN.
            column(std::mem::take(&mut sweep.guaranteed));
        }
        if g.budget {
            values.extend(budget_columns(sweep.budget_cells.as_ref(), g.synthesis, cells).into_iter().flatten());
        }
        PackedSweep { meta: sweep.meta, status, values }
    }

    /// Unpacks into a [`SweepResult`]; non-finite values become `null`.
    ///
    /// # Errors
    /// When the lengths do not match the grid of `meta` (`field` names the
    /// array at fault).
    pub fn unpack(self) -> Result<SweepResult, ApiError> {
        let fields = self.fields().len();
        let PackedSweep { meta, status, values } = self;
        let cells = check_lengths(meta.u.count, meta.v.count, fields, status.len(), values.len())?;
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
        let column = |k: usize| values[k * cells..(k + 1) * cells].iter().copied().map(finite).collect();
        for (k, field) in fields_mut(&mut sweep).into_iter().enumerate() {
            *field = column(k);
        }
        // Without a pose spec the s* grid is absent, as in `SweepResult`.
        let g = Groups::of(&sweep.meta);
        let mut next = SWEEP_FIELDS;
        if g.guaranteed {
            sweep.guaranteed = column(next);
            next += 1;
        }
        if g.budget {
            sweep.budget_cells = Some(budget_cells(&values[next * cells..], cells, g.synthesis));
        }
        Ok(sweep)
    }
}

/// Checks packed arrays of `status_len` statuses and `values_len` values
/// against a `nu` × `nv` grid of `fields` packed fields; returns the
/// number of cells.
///
/// # Errors
/// `status` or `values` (the array at fault) with the lengths found and
/// needed.
pub fn check_lengths(
    nu: usize,
    nv: usize,
    fields: usize,
    status_len: usize,
    values_len: usize,
) -> Result<usize, ApiError> {
    let cells = nu.saturating_mul(nv);
    if status_len != cells {
        return Err(ApiError::new("status", format!("{status_len} statuses for a grid of {cells} cells")));
    }
    if values_len != fields.saturating_mul(cells) {
        return Err(ApiError::new("values", format!("{values_len} values; need {fields} fields × {cells} cells")));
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
            // The ten fields of every sweep, and s* with a pose spec.
            let want = if spec.is_empty() { 10 } else { 11 };
            assert_eq!(packed.fields(), PACKED_FIELDS[..want]);
            assert_eq!(packed.values.len(), want * 63);
            assert_eq!(packed.meta, s.meta);
            // The direct route from the core packs the same arrays.
            let direct = crate::api::run_sweep_packed(&req, &mut |_| {}, None).unwrap();
            assert_eq!(direct.meta, packed.meta);
            assert_eq!(direct.status, packed.status);
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            assert!(direct.values.iter().zip(&packed.values).all(|(&a, &b)| same(a, b)));
            assert_eq!(packed.unpack().unwrap(), *s);
        }
    }

    #[test]
    fn a_budget_packs_its_columns_and_a_synthesis_its_scales() {
        // A budget without a synthesis (no pose spec), then with one.
        let tolerances = r#""tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "basePoint.radial", "tolerance": 1e-5}]"#;
        for (extra, want) in [
            (format!(r#""budget": {{{tolerances}}}"#), 10 + 18),
            (format!(r#""poseSpec": {{"x": 1e-5}}, "budget": {{{tolerances}, "free": ["basePoint.radial"]}}"#), 31),
        ] {
            let task = format!(
                r#"{{"mode": ["x","y","z"], "fixedValue": 0.2, {extra},
                    "u": {{"min": -0.07, "max": 0.07, "count": 5}}, "v": {{"min": -0.07, "max": 0.07, "count": 4}}}}"#
            );
            let req = crate::api::Request {
                geometry: Default::default(),
                limits: Default::default(),
                task: Task::Sweep(serde_json::from_str(&task).unwrap()),
            };
            let Ok(Response::Sweep(s)) = crate::run(&req) else { panic!("sweep failed") };
            let direct = crate::api::run_sweep_packed(&req, &mut |_| {}, None).unwrap();
            let names = direct.fields();
            assert_eq!(names.len(), want, "{extra}");
            assert_eq!(direct.values.len(), want * 20);
            // The budget's columns follow the sweep's in PACKED_FIELDS order.
            let at = |name: &str| PACKED_FIELDS.iter().position(|n| *n == name).unwrap();
            assert!(names.windows(2).all(|w| at(w[0]) < at(w[1])));
            assert!(names.contains(&"dominantGamma"));
            assert_eq!(names.contains(&"synthesisScale"), want == 31);
            // The worst x error of cell 7 sits in its column.
            let k = names.iter().position(|n| *n == "budgetWorstX").unwrap();
            let cells = s.budget_cells.as_ref().unwrap();
            let same = |a: f64, b: Option<f64>| b.map_or(a.is_nan(), |b| a == b);
            assert!(same(direct.values[k * 20 + 7], cells.worst[0][7]));
            // The core's direct packing writes what packing the response writes, column by column.
            let packed = PackedSweep::pack((*s).clone());
            assert_eq!(packed.fields(), names);
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            assert!(direct.values.iter().zip(&packed.values).all(|(&a, &b)| same(a, b)), "{extra}");
            assert_eq!(direct.unpack().unwrap(), *s);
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
        assert_eq!(check_lengths(3, 3, 10, 9, 90), Ok(9));
        assert_eq!(check_lengths(3, 3, 11, 9, 90).unwrap_err().field, "values");
        assert_eq!(check_lengths(3, 3, 10, 8, 90).unwrap_err().field, "status");
    }
}
