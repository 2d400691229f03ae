//! Workspace sweeps (MODEL.md §8–9, the paper's Algorithms 1 and 2): the
//! per-cell metrics over a plane of the mode's inputs and their extremes.
//! The limits themselves are [`limits`](super::limits).

mod budget_map;
mod cache;
mod cell;
mod extremes;
mod grid;
mod part;
mod refine;
mod sweep;

pub use budget_map::SweepBudget;
pub use cache::{sweep_cached, SweepCache};
pub use cell::{evaluate, evaluate_config, metrics, CellMetrics, CellSpec, CellStatus};
pub use extremes::{Extreme, Objective};
pub use grid::{Axis, Plane, MAX_CELLS};
pub use part::{assemble, sweep_part, SweepPart};
pub use refine::Refined;
pub use sweep::{sweep, sweep_with_progress, Refinement, Sweep};
