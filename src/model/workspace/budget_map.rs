//! The error budget over a sweep (MODEL.md §12): per cell the worst-case
//! and statistical pose error of every source, the dominant source group,
//! the synthesis's scale, and their extremes over the reachable cells of
//! the grid.

use super::extremes::Extreme;
use crate::model::budget::BudgetCell;
use crate::model::pose::PoseVar;

/// A sweep's budget fields (index `iv · u.count + iu`, NaN or `None` where
/// a cell has no value).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepBudget {
    /// Per pose component, the worst-case error (m, rad).
    pub worst: [Vec<f64>; 6],
    /// Per pose component, the statistical bound 3σ (m, rad).
    pub statistical: [Vec<f64>; 6],
    /// Per pose component, the dominant group (an index into
    /// [`GROUPS`](crate::model::GROUPS)).
    pub dominant: [Vec<Option<u8>>; 6],
    /// The synthesis's scale per cell, worst case and statistical (empty
    /// without a synthesis).
    pub scale: [Vec<f64>; 2],
    /// Per stack (worst case, statistical) and component, the largest
    /// error over the reachable cells and where.
    pub maximax: [[Option<Extreme>; 6]; 2],
    /// Per stack, the smallest finite synthesis scale over the reachable
    /// cells (the scale that fits the whole region) and where; `None`
    /// where every cell is unbounded.
    pub scale_min: [Option<Extreme>; 2],
    /// Per stack, the component that binds at `scale_min`.
    pub binding: [Option<PoseVar>; 2],
}

impl SweepBudget {
    /// Empty fields for `n` cells; `synthesis`: keep the scale grids.
    pub(crate) fn new(n: usize, synthesis: bool) -> SweepBudget {
        let nan = || vec![f64::NAN; n];
        let scale = if synthesis { [nan(), nan()] } else { [Vec::new(), Vec::new()] };
        SweepBudget {
            worst: std::array::from_fn(|_| nan()),
            statistical: std::array::from_fn(|_| nan()),
            dominant: std::array::from_fn(|_| vec![None; n]),
            scale,
            maximax: [[None; 6]; 2],
            scale_min: [None; 2],
            binding: [None; 2],
        }
    }

    /// Records the budget `b` of cell `k` at (u, v); its extremes count
    /// when the cell is `reachable`.
    pub(crate) fn record(&mut self, k: usize, u: f64, v: f64, reachable: bool, b: &BudgetCell) {
        for c in 0..6 {
            self.worst[c][k] = b.worst[c];
            self.statistical[c][k] = b.statistical[c];
            self.dominant[c][k] = b.dominant[c].map(|g| g as u8);
            for (stack, x) in [b.worst[c], b.statistical[c]].into_iter().enumerate() {
                let slot = &mut self.maximax[stack][c];
                if reachable && x.is_finite() && slot.is_none_or(|e| x > e.value) {
                    *slot = Some(Extreme { value: x, u, v });
                }
            }
        }
        let Some(syn) = b.synthesis else { return };
        for (stack, (s, binding)) in syn.into_iter().enumerate() {
            if let Some(cell) = self.scale[stack].get_mut(k) {
                *cell = s;
            }
            let slot = &mut self.scale_min[stack];
            // An unbounded cell (s = ∞: no free source moves a
            // constrained component) bounds nothing: not a place.
            if reachable && s.is_finite() && slot.is_none_or(|e| s < e.value) {
                *slot = Some(Extreme { value: s, u, v });
                self.binding[stack] = binding;
            }
        }
    }

    /// Takes the fields of a block of cells `at` (`from`, indexed from 0)
    /// into these, and merges the block's extremes by the rule of
    /// [`SweepBudget::record`] (a strict improvement replaces), so that
    /// blocks merged in grid order give the extremes of their cells
    /// recorded in that order.
    pub(crate) fn merge(&mut self, at: std::ops::Range<usize>, from: &SweepBudget) {
        for c in 0..6 {
            self.worst[c][at.clone()].copy_from_slice(&from.worst[c]);
            self.statistical[c][at.clone()].copy_from_slice(&from.statistical[c]);
            self.dominant[c][at.clone()].copy_from_slice(&from.dominant[c]);
            for stack in 0..2 {
                let slot = &mut self.maximax[stack][c];
                if let Some(e) = from.maximax[stack][c] {
                    if slot.is_none_or(|x| e.value > x.value) {
                        *slot = Some(e);
                    }
                }
            }
        }
        for stack in 0..2 {
            if let Some(to) = self.scale[stack].get_mut(at.clone()) {
                to.copy_from_slice(&from.scale[stack]);
            }
            let slot = &mut self.scale_min[stack];
            if let Some(e) = from.scale_min[stack] {
                if slot.is_none_or(|x| e.value < x.value) {
                    *slot = Some(e);
                    self.binding[stack] = from.binding[stack];
                }
            }
        }
    }
}
