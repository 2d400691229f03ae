//! Sweeps that differ only in their tolerances share their kinematics: a
//! [`SweepCache`] keeps what the last sweeps' cells were before any
//! tolerance entered (each cell's status or mode matrix and ∂pose/∂q, its
//! tilt, the boundary points of the boundary refinement), so that a sweep
//! with new actuator or pose tolerances, a new pose spec or new actuator
//! weights computes only the metrics ([`metrics`](super::metrics)) of
//! those same matrices. The answer is that of [`sweep`](super::sweep())
//! bit for bit: the same formulas on the same matrices, in the same order.

use nalgebra::Vector2;

use super::cell::{CellKinematics, CellSpec, FastCells};
use super::extremes::BoundaryPoint;
use super::grid::Plane;
use super::sweep::{sweep_by, Assembly, Refinement, Sweep};
use crate::model::branch::Branch;
use crate::model::error::Error;
use crate::model::geometry::Geometry;
use crate::model::limits::Limits;
use crate::model::mode::Mode;
use crate::model::parallel::Pool;

/// How many sweeps a [`SweepCache`] keeps: the page's map and its coarse
/// version while a value is dragged.
const KEPT: usize = 2;

/// What a sweep's cells were before any tolerance entered, in grid order,
/// recorded for [`SweepCache`]: each cell's kinematics, its tilt (on the
/// fast route only; empty on the generic one), and the boundary points
/// that the boundary refinement found.
#[derive(Debug, Clone, Default)]
pub(super) struct Recording {
    pub(super) cells: Vec<CellKinematics>,
    pub(super) tilts: Vec<Option<Vector2<f64>>>,
    pub(super) boundary: Vec<BoundaryPoint>,
}

/// The kinematics of the last sweeps, most recent first (at most 2; about
/// 250 bytes a cell: 10 MB for a 201² grid).
#[derive(Debug, Clone, Default)]
pub struct SweepCache {
    kept: Vec<(Basis, Recording)>,
}

/// Everything a sweep's kinematics depend on: not the tolerances, the pose
/// spec's values, the actuator weights, the IKS tolerance or κ, which
/// enter only the metrics, nor what is computed after the cells (the
/// extremes' refinement, the exact checks). The generic route computes
/// ∂pose/∂q only for a guarantee, so there whether one is asked for is part
/// of the basis; the fast route always has it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Basis {
    geometry: Geometry,
    limits: Limits,
    mode: Mode,
    branch: Branch,
    pose_rates: bool,
    pose_jacobian: bool,
    plane: Plane,
    boundary: bool,
}

impl Basis {
    fn of(spec: &CellSpec<'_>, plane: &Plane, refine: Refinement, fast: bool) -> Basis {
        Basis {
            geometry: *spec.geometry,
            limits: *spec.limits,
            mode: spec.mode,
            branch: spec.branch(),
            pose_rates: spec.pose_rates,
            pose_jacobian: fast || spec.guarantee.is_some(),
            plane: *plane,
            boundary: refine.boundary,
        }
    }
}

impl SweepCache {
    /// An empty cache.
    pub fn new() -> SweepCache {
        SweepCache::default()
    }

    /// The number of sweeps kept.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    /// True when no sweep is kept.
    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }
}

/// [`sweep_with_progress`](super::sweep_with_progress), from `cache` where
/// it holds this sweep's kinematics (then `progress` is called once, with
/// 1), else computed on one thread and kept there. Not kept, and computed
/// as [`sweep_with_progress`](super::sweep_with_progress) computes it: a
/// sweep on more than one thread (natively; the wasm build has one), and a
/// sweep with a budget (its cells need more than their matrices).
///
/// # Errors
/// As [`sweep`](super::sweep()).
pub fn sweep_cached(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine: Refinement,
    threads: usize,
    progress: &mut dyn FnMut(f64),
    cache: &mut SweepCache,
) -> Result<Sweep, Error> {
    let fast = FastCells::new(spec, plane);
    if spec.budget.is_some() || !Pool::surely_serial(threads) {
        return sweep_by(spec, plane, refine, threads, progress, fast, None);
    }
    plane.check()?;
    let basis = Basis::of(spec, plane, refine, fast.is_some());
    if let Some(k) = cache.kept.iter().position(|(b, _)| *b == basis) {
        let (basis, recording) = cache.kept.remove(k);
        let (s, recording) = replay(spec, plane, refine, fast.as_ref(), recording);
        cache.kept.insert(0, (basis, recording));
        progress(1.0);
        return Ok(s);
    }
    let n = plane.cells();
    let tilts = Vec::with_capacity(if fast.is_some() { n } else { 0 });
    let mut recording = Recording { cells: Vec::with_capacity(n), tilts, boundary: Vec::new() };
    let s = sweep_by(spec, plane, refine, 1, progress, fast, Some(&mut recording))?;
    cache.kept.truncate(KEPT - 1);
    cache.kept.insert(0, (basis, recording));
    Ok(s)
}

/// The sweep of `plane` for `spec` from the kinematics `r` recorded for
/// it: each cell recorded in grid order with its metrics, then refined
/// with the recorded boundary points; and `r` back.
fn replay(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine: Refinement,
    fast: Option<&FastCells>,
    mut r: Recording,
) -> (Sweep, Recording) {
    let mut a = Assembly::new(spec, plane, refine, fast.is_some());
    let nu = plane.u.count;
    for (k, kin) in r.cells.iter().enumerate() {
        let (u, v) = (plane.u.value(k % nu), plane.v.value(k / nu));
        a.record(k, u, v, &kin.metrics(spec), r.tilts.get(k).copied().flatten(), None);
    }
    let (s, boundary) = a.finish(spec, fast, Some(std::mem::take(&mut r.boundary)));
    r.boundary = boundary;
    (s, r)
}
