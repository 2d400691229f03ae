//! A sweep shared among workers that share no memory (the page's pool of
//! web workers): each evaluates a part — every `of`-th block of the
//! sweep's rows, from block `index` — and hands it over as plain numbers
//! ([`SweepPart::to_values`]); one assembles the parts, recording the
//! blocks in grid order and refining. The result is [`sweep`] on one
//! thread, bit for bit: each block of rows is warm-started on its own
//! whichever worker evaluates it.
//!
//! [`sweep`]: super::sweep

use nalgebra::Vector2;

use super::cell::{CellMetrics, CellSpec, CellStatus, FastCells};
use super::grid::Plane;
use super::sweep::{blocks, Assembly, Block, Refinement, Sweep, BLOCK_ROWS};
use crate::model::budget::BudgetCell;
use crate::model::error::Error;
use crate::model::pose::PoseVar;

/// Numbers per cell in [`SweepPart::to_values`]: status, det, directMax
/// (3), planar norm, direct volume, inverseMax (3), inverse volume, s*,
/// its binding component (index, NaN for none), κ, tilt (2, NaN for none).
const CELL_VALUES: usize = 16;

/// Numbers per cell's budget: present (1 or 0), worst (6), statistical
/// (6), dominant group (6, NaN for none), synthesis present, then the
/// worst-case and statistical scale with their binding components.
const BUDGET_VALUES: usize = 24;

/// The evaluated blocks of one part of a sweep.
pub struct SweepPart {
    blocks: Vec<(usize, Block)>,
}

/// Part `index` of `of` of the sweep of `plane` for `spec`: blocks
/// `index`, `index + of`, … (interleaved, so that the parts cost about the
/// same).
///
/// # Errors
/// [`Error::InvalidGrid`] when the grid fails [`Plane::check`];
/// [`Error::InvalidPart`] unless `index < of`.
pub fn sweep_part(spec: &CellSpec<'_>, plane: &Plane, index: usize, of: usize) -> Result<SweepPart, Error> {
    plane.check()?;
    if index >= of {
        return Err(Error::InvalidPart {
            reason: format!("need a part index below the number of parts, got {index} of {of}"),
        });
    }
    let fast = FastCells::new(spec);
    let blocks = (index..blocks(plane)).step_by(of).map(|b| (b, Block::evaluate(spec, plane, fast.as_ref(), b)));
    Ok(SweepPart { blocks: blocks.collect() })
}

/// The sweep of `plane` for `spec` from `parts` (each block exactly once,
/// in any order of parts), refined as `refine` asks; `progress` is called
/// with the fraction of rows recorded.
///
/// # Errors
/// [`Error::InvalidGrid`] when the grid fails [`Plane::check`];
/// [`Error::InvalidPart`] when a block is missing or given twice.
pub fn assemble(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine: Refinement,
    parts: &[SweepPart],
    progress: &mut dyn FnMut(f64),
) -> Result<Sweep, Error> {
    plane.check()?;
    let n = blocks(plane);
    let mut order: Vec<Option<&Block>> = vec![None; n];
    for (b, block) in parts.iter().flat_map(|p| &p.blocks) {
        match order.get_mut(*b) {
            Some(slot @ None) => *slot = Some(block),
            Some(Some(_)) => return Err(Error::InvalidPart { reason: format!("block {b} is in two parts") }),
            None => return Err(Error::InvalidPart { reason: format!("block {b} is not in a {n}-block sweep") }),
        }
    }
    if let Some(b) = order.iter().position(Option::is_none) {
        return Err(Error::InvalidPart { reason: format!("block {b} of {n} is in no part") });
    }
    let fast = FastCells::new(spec);
    let mut a = Assembly::new(spec, plane, refine, fast.is_some());
    for (b, block) in order.into_iter().flatten().enumerate() {
        a.record_block(block);
        progress((b + 1) as f64 / n as f64);
    }
    Ok(a.finish(spec, fast.as_ref()))
}

impl SweepPart {
    /// The part as plain numbers: the number of blocks, then per block its
    /// index, its number of cells, whether it has budgets (1 or 0) and its
    /// cells (16 numbers each, then 24 per budget).
    pub fn to_values(&self) -> Vec<f64> {
        let mut out = vec![self.blocks.len() as f64];
        for (b, block) in &self.blocks {
            out.extend([*b as f64, block.cells.len() as f64, f64::from(!block.budgets.is_empty())]);
            for (_, _, _, m, tilt) in &block.cells {
                out.extend(cell_values(m, *tilt));
            }
            for budget in &block.budgets {
                out.extend(budget_values(budget.as_ref()));
            }
        }
        out
    }

    /// A part of the sweep of `plane` from [`SweepPart::to_values`].
    ///
    /// # Errors
    /// [`Error::InvalidPart`] when `values` is not such a part of this
    /// plane's sweep.
    pub fn from_values(plane: &Plane, values: &[f64]) -> Result<SweepPart, Error> {
        let bad = |why: &str| Error::InvalidPart { reason: format!("not a part of this sweep: {why}") };
        let mut r = Reader { values, at: 0 };
        let count = r.index(blocks(plane) + 1).ok_or_else(|| bad("block count"))?;
        let nu = plane.u.count;
        let mut parts = Vec::with_capacity(count);
        for _ in 0..count {
            let b = r.index(blocks(plane)).ok_or_else(|| bad("block index"))?;
            let first = b * BLOCK_ROWS;
            let rows = BLOCK_ROWS.min(plane.v.count - first);
            let cells = r.index(rows * nu + 1).filter(|&c| c == rows * nu).ok_or_else(|| bad("cell count"))?;
            let budgets = r.index(2).ok_or_else(|| bad("budget flag"))? == 1;
            let mut block = Block { cells: Vec::with_capacity(cells), budgets: Vec::new() };
            for j in 0..cells {
                let k = first * nu + j;
                let (u, v) = (plane.u.value(k % nu), plane.v.value(k / nu));
                let (m, tilt) = r.cell().ok_or_else(|| bad("cell"))?;
                block.cells.push((k, u, v, m, tilt));
            }
            if budgets {
                for _ in 0..cells {
                    block.budgets.push(r.budget().ok_or_else(|| bad("budget"))?);
                }
            }
            parts.push((b, block));
        }
        if r.at != values.len() {
            return Err(bad("numbers past its end"));
        }
        Ok(SweepPart { blocks: parts })
    }
}

fn cell_values(m: &CellMetrics, tilt: Option<Vector2<f64>>) -> [f64; CELL_VALUES] {
    let t = tilt.unwrap_or(Vector2::repeat(f64::NAN));
    let [d0, d1, d2] = m.direct_max;
    let [i0, i1, i2] = m.inverse_max;
    let binding = m.binding.map_or(f64::NAN, |p| p.index() as f64);
    [
        m.status as usize as f64,
        m.det,
        d0,
        d1,
        d2,
        m.planar_norm,
        m.direct_volume,
        i0,
        i1,
        i2,
        m.inverse_volume,
        m.guaranteed,
        binding,
        m.kappa,
        t.x,
        t.y,
    ]
}

fn budget_values(b: Option<&BudgetCell>) -> [f64; BUDGET_VALUES] {
    let mut out = [f64::NAN; BUDGET_VALUES];
    out[0] = 0.0;
    let Some(b) = b else { return out };
    out[0] = 1.0;
    out[1..7].copy_from_slice(&b.worst);
    out[7..13].copy_from_slice(&b.statistical);
    for (o, d) in out[13..19].iter_mut().zip(b.dominant) {
        *o = d.map_or(f64::NAN, |g| g as f64);
    }
    out[19] = 0.0;
    if let Some(syn) = b.synthesis {
        out[19] = 1.0;
        for (k, (scale, binding)) in syn.into_iter().enumerate() {
            out[20 + 2 * k] = scale;
            out[21 + 2 * k] = binding.map_or(f64::NAN, |p| p.index() as f64);
        }
    }
    out
}

/// Reads [`SweepPart::to_values`] back.
struct Reader<'a> {
    values: &'a [f64],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Option<[f64; N]> {
        let x = self.values.get(self.at..self.at + N)?.try_into().ok()?;
        self.at += N;
        Some(x)
    }

    /// A whole number below `below`.
    fn index(&mut self, below: usize) -> Option<usize> {
        let [x] = self.take()?;
        (x >= 0.0 && x.fract() == 0.0 && x < below as f64).then_some(x as usize)
    }

    fn cell(&mut self) -> Option<(CellMetrics, Option<Vector2<f64>>)> {
        let v: [f64; CELL_VALUES] = self.take()?;
        let status = *CellStatus::ALL.get(whole(v[0])?)?;
        let binding = if v[12].is_nan() { None } else { Some(*PoseVar::ALL.get(whole(v[12])?)?) };
        let tilt = (!v[14].is_nan()).then(|| Vector2::new(v[14], v[15]));
        let m = CellMetrics {
            status,
            det: v[1],
            direct_max: [v[2], v[3], v[4]],
            planar_norm: v[5],
            direct_volume: v[6],
            inverse_max: [v[7], v[8], v[9]],
            inverse_volume: v[10],
            guaranteed: v[11],
            binding,
            kappa: v[13],
        };
        Some((m, tilt))
    }

    fn budget(&mut self) -> Option<Option<BudgetCell>> {
        let v: [f64; BUDGET_VALUES] = self.take()?;
        if v[0] == 0.0 {
            return Some(None);
        }
        let pose_var = |x: f64| if x.is_nan() { Some(None) } else { PoseVar::ALL.get(whole(x)?).map(|p| Some(*p)) };
        let mut dominant = [None; 6];
        for (d, x) in dominant.iter_mut().zip(&v[13..19]) {
            *d = if x.is_nan() { None } else { Some(whole(*x)?) };
        }
        let synthesis = if v[19] == 1.0 { Some([(v[20], pose_var(v[21])?), (v[22], pose_var(v[23])?)]) } else { None };
        Some(Some(BudgetCell {
            worst: v[1..7].try_into().ok()?,
            statistical: v[7..13].try_into().ok()?,
            dominant,
            synthesis,
        }))
    }
}

/// `x` as an index, if it is a whole number ≥ 0.
fn whole(x: f64) -> Option<usize> {
    (x >= 0.0 && x.fract() == 0.0 && x < usize::MAX as f64).then_some(x as usize)
}
