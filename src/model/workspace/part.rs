//! A sweep shared among workers that share no memory (the page's pool of
//! web workers): each evaluates a part — every `of`-th block of the
//! sweep's rows, from block `index` — and hands it over as plain numbers
//! ([`SweepPart::to_values`]); one assembles the parts, recording the
//! blocks in grid order and refining. The result is [`sweep`] on one
//! thread, bit for bit: each block of rows is warm-started on its own
//! whichever worker evaluates it.
//!
//! [`sweep`]: super::sweep()

use nalgebra::Vector2;

use super::cell::{CellSpec, CellStatus, FastCells};
use super::extremes::{Extreme, Objective};
use super::grid::Plane;
use super::sweep::{blocks, Assembly, Block, Refinement, Sweep, BLOCK_ROWS};
use crate::model::error::Error;
use crate::model::parts::GROUPS;
use crate::model::pose::PoseVar;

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
    let fast = FastCells::new(spec, plane);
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
    let fast = FastCells::new(spec, plane);
    let mut a = Assembly::new(spec, plane, refine, fast.is_some());
    for (b, block) in order.into_iter().flatten().enumerate() {
        a.record_block(block);
        progress((b + 1) as f64 / n as f64);
    }
    Ok(a.finish(spec, fast.as_ref(), None).0)
}

impl SweepPart {
    /// The part as plain numbers: the number of blocks, then per block its
    /// index, its number of cells n, and whether it has the guaranteed
    /// scale, κ, a budget and the synthesis's scales (1 or 0); then its
    /// cells column by column (status, det, directMax ×3, planar norm,
    /// direct volume, inverseMax ×3, inverse volume, s* if it has it, κ if
    /// it has it, tilt ×2; NaN for none), its extremes (value, u, v per
    /// objective, NaN for none; s*'s binding component), and with a budget
    /// its columns (worst ×6, statistical ×6, dominant ×6, the scale ×2
    /// with a synthesis), then the maximax, the scale minima and their
    /// bindings.
    pub fn to_values(&self) -> Vec<f64> {
        let mut w = vec![self.blocks.len() as f64];
        for (b, block) in &self.blocks {
            let s = &block.sweep;
            let n = s.status.len();
            let syn = s.budget.as_ref().is_some_and(|sb| !sb.scale[0].is_empty());
            let flags = [!s.guaranteed.is_empty(), !s.kappa.is_empty(), s.budget.is_some(), syn];
            w.extend([*b as f64, n as f64]);
            w.extend(flags.map(f64::from));
            w.extend(s.status.iter().map(|&c| c as usize as f64));
            for col in [&s.det, &s.direct_max[0], &s.direct_max[1], &s.direct_max[2], &s.planar_norm] {
                w.extend(col);
            }
            for col in [&s.direct_volume, &s.inverse_max[0], &s.inverse_max[1], &s.inverse_max[2], &s.inverse_volume] {
                w.extend(col);
            }
            w.extend(&s.guaranteed);
            w.extend(&s.kappa);
            w.extend(block.tilts.iter().map(|t| t.map_or(f64::NAN, |t| t.x)));
            w.extend(block.tilts.iter().map(|t| t.map_or(f64::NAN, |t| t.y)));
            for o in Objective::ALL {
                push_extreme(&mut w, s.extreme(o));
            }
            w.push(var_value(s.guaranteed_binding));
            if let Some(sb) = &s.budget {
                for c in 0..6 {
                    w.extend(&sb.worst[c]);
                }
                for c in 0..6 {
                    w.extend(&sb.statistical[c]);
                }
                for c in 0..6 {
                    w.extend(sb.dominant[c].iter().map(|d| d.map_or(f64::NAN, f64::from)));
                }
                w.extend(sb.scale.iter().flatten());
                for e in sb.maximax.iter().flatten() {
                    push_extreme(&mut w, *e);
                }
                for e in sb.scale_min {
                    push_extreme(&mut w, e);
                }
                w.extend(sb.binding.map(var_value));
            }
        }
        w
    }

    /// A part of the sweep of `plane` for `spec` from
    /// [`SweepPart::to_values`].
    ///
    /// # Errors
    /// [`Error::InvalidPart`] when `values` is not such a part of this
    /// sweep (another grid, another spec's fields, cut short or too long).
    pub fn from_values(spec: &CellSpec<'_>, plane: &Plane, values: &[f64]) -> Result<SweepPart, Error> {
        let bad = |why: &str| Error::InvalidPart { reason: format!("not a part of this sweep: {why}") };
        let mut r = Reader { values, at: 0 };
        let count = r.index(blocks(plane) + 1).ok_or_else(|| bad("block count"))?;
        let nu = plane.u.count;
        let mut parts = Vec::with_capacity(count);
        for _ in 0..count {
            let b = r.index(blocks(plane)).ok_or_else(|| bad("block index"))?;
            let first = b * BLOCK_ROWS * nu;
            let n = BLOCK_ROWS.min(plane.v.count - b * BLOCK_ROWS) * nu;
            r.index(n + 1).filter(|&c| c == n).ok_or_else(|| bad("cell count"))?;
            let mut block = Block::empty(spec, plane, first, n);
            let s = &mut block.sweep;
            let want = [
                !s.guaranteed.is_empty(),
                !s.kappa.is_empty(),
                s.budget.is_some(),
                s.budget.as_ref().is_some_and(|sb| !sb.scale[0].is_empty()),
            ];
            for want in want {
                (r.index(2) == Some(usize::from(want))).then_some(()).ok_or_else(|| bad("fields"))?;
            }
            for c in &mut s.status {
                *c = CellStatus::ALL[r.index(CellStatus::ALL.len()).ok_or_else(|| bad("status"))?];
            }
            let [d0, d1, d2] = &mut s.direct_max;
            let [i0, i1, i2] = &mut s.inverse_max;
            for col in [&mut s.det, d0, d1, d2, &mut s.planar_norm, &mut s.direct_volume, i0, i1, i2] {
                r.column(col).ok_or_else(|| bad("cells"))?;
            }
            for col in [&mut s.inverse_volume, &mut s.guaranteed, &mut s.kappa] {
                r.column(col).ok_or_else(|| bad("cells"))?;
            }
            let (mut tx, mut ty) = (vec![0.0; n], vec![0.0; n]);
            r.column(&mut tx).and_then(|_| r.column(&mut ty)).ok_or_else(|| bad("tilts"))?;
            for (t, (x, y)) in block.tilts.iter_mut().zip(tx.into_iter().zip(ty)) {
                *t = (!x.is_nan()).then(|| Vector2::new(x, y));
            }
            let s = &mut block.sweep;
            for o in Objective::ALL {
                *s.extreme_mut(o) = r.extreme().ok_or_else(|| bad("extremes"))?;
            }
            s.guaranteed_binding = r.var().ok_or_else(|| bad("binding"))?;
            if let Some(sb) = &mut s.budget {
                for col in sb.worst.iter_mut().chain(sb.statistical.iter_mut()) {
                    r.column(col).ok_or_else(|| bad("budget"))?;
                }
                for col in &mut sb.dominant {
                    for d in col.iter_mut() {
                        *d = r.group().ok_or_else(|| bad("dominant group"))?;
                    }
                }
                for col in &mut sb.scale {
                    r.column(col).ok_or_else(|| bad("budget"))?;
                }
                for e in sb.maximax.iter_mut().flatten().chain(sb.scale_min.iter_mut()) {
                    *e = r.extreme().ok_or_else(|| bad("budget extremes"))?;
                }
                for b in &mut sb.binding {
                    *b = r.var().ok_or_else(|| bad("budget binding"))?;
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

fn push_extreme(w: &mut Vec<f64>, e: Option<Extreme>) {
    let e = e.unwrap_or(Extreme { value: f64::NAN, u: f64::NAN, v: f64::NAN });
    w.extend([e.value, e.u, e.v]);
}

fn var_value(p: Option<PoseVar>) -> f64 {
    p.map_or(f64::NAN, |p| p.index() as f64)
}

/// Reads [`SweepPart::to_values`] back.
struct Reader<'a> {
    values: &'a [f64],
    at: usize,
}

impl Reader<'_> {
    fn next(&mut self) -> Option<f64> {
        let x = *self.values.get(self.at)?;
        self.at += 1;
        Some(x)
    }

    /// A whole number below `below`.
    fn index(&mut self, below: usize) -> Option<usize> {
        self.optional_index(below)?
    }

    /// A whole number below `below`, or NaN for none (`Some(None)`);
    /// `None` for anything else.
    fn optional_index(&mut self, below: usize) -> Option<Option<usize>> {
        let x = self.next()?;
        if x.is_nan() {
            return Some(None);
        }
        (x >= 0.0 && x.fract() == 0.0 && x < below as f64).then_some(Some(x as usize))
    }

    /// `col.len()` numbers into `col`.
    fn column(&mut self, col: &mut [f64]) -> Option<()> {
        let from = self.values.get(self.at..self.at + col.len())?;
        col.copy_from_slice(from);
        self.at += col.len();
        Some(())
    }

    fn extreme(&mut self) -> Option<Option<Extreme>> {
        let (value, u, v) = (self.next()?, self.next()?, self.next()?);
        Some((!value.is_nan()).then_some(Extreme { value, u, v }))
    }

    /// A pose component, NaN for none.
    fn var(&mut self) -> Option<Option<PoseVar>> {
        Some(self.optional_index(PoseVar::ALL.len())?.map(|k| PoseVar::ALL[k]))
    }

    /// A source group's index, NaN for none.
    fn group(&mut self) -> Option<Option<u8>> {
        // 16 groups: every index fits a u8.
        Some(self.optional_index(GROUPS.len())?.map(|k| k as u8))
    }
}
