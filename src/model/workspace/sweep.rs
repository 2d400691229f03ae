//! Sweeps over a workspace plane: every cell of the grid by the fast
//! route where it serves, else the generic one, then the extremes.
//!
//! A sweep never fails as a whole: each cell gets a [`CellStatus`], and the
//! per-cell metrics are NaN where the status says there is no value (the
//! api maps NaN to `null`).

use std::ops::Range;

use nalgebra::Vector2;

use super::budget_map::SweepBudget;
use super::cache::Recording;
use super::cell::{cell_kinematics, BudgetSlot, CellKinematics, CellMetrics, CellSpec, CellStatus, FastCells};
use super::extremes::{BoundaryPoint, Extreme, Objective};
use super::grid::Plane;
use super::refine::{refine as refine_extreme, Refined};
use crate::model::budget::BudgetCell;
use crate::model::error::Error;
use crate::model::parallel::Pool;
use crate::model::pose::PoseVar;

/// What a sweep refines beyond its grid.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Refinement {
    /// The extremes also consider the workspace boundary, located by
    /// bisection between each reachable cell and its unreachable
    /// neighbours.
    pub boundary: bool,
    /// Each extreme is then refined on the continuous plane
    /// ([`Sweep::refined`]).
    pub extremes: bool,
}

/// A sweep: per-cell arrays (index `iv · u.count + iu`) and extremes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The plane.
    pub plane: Plane,
    /// Status per cell.
    pub status: Vec<CellStatus>,
    /// det of the mode matrix.
    pub det: Vec<f64>,
    /// Direct max error per input.
    pub direct_max: [Vec<f64>; 3],
    /// Direct planar norm.
    pub planar_norm: Vec<f64>,
    /// Direct error volume.
    pub direct_volume: Vec<f64>,
    /// Inverse max actuator error.
    pub inverse_max: [Vec<f64>; 3],
    /// Inverse error volume.
    pub inverse_volume: Vec<f64>,
    /// Maximax of the direct max error per input (Algorithm 1).
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of the inverse max actuator error (Algorithm 2).
    pub minimax: [Option<Extreme>; 3],
    /// The guaranteed tolerance's scale s* per cell (NaN without a
    /// guarantee or a value, `+∞` where unbounded).
    pub guaranteed: Vec<f64>,
    /// κ per cell ([`CellMetrics::kappa`](super::cell::CellMetrics::kappa); empty unless
    /// [`CellSpec::conditioning`]).
    pub kappa: Vec<f64>,
    /// The minimum of s* over the reachable cells.
    pub guaranteed_min: Option<Extreme>,
    /// The component that binds at [`Sweep::guaranteed_min`].
    pub guaranteed_binding: Option<PoseVar>,
    /// Each extreme refined on the continuous plane, indexed by
    /// [`Objective::index`] (`None` without refinement or an extreme).
    pub refined: [Option<Refined>; 8],
    /// The error budget's fields, with a budget in the spec (over the
    /// grid's cells; not refined).
    pub budget: Option<SweepBudget>,
}

impl Sweep {
    /// The refined extreme of `o`, if refined.
    pub fn refined(&self, o: Objective) -> Option<Refined> {
        self.refined[o.index()]
    }
}

/// Rows of the grid evaluated together: the unit of a sweep's work on
/// several threads. The fast XYZ route warm-starts each cell from its
/// neighbours in its block (to the left, else above); a block starts
/// afresh, so it is computed the same whichever thread runs it and
/// whatever ran before it.
pub(super) const BLOCK_ROWS: usize = 8;

/// Blocks handed to each thread at once on several threads: enough to
/// balance the rows' unequal costs, few enough that the evaluated cells
/// kept until they are recorded in order stay in the caches (a 201-row
/// grid in batches of 8 blocks on two threads; 16 a thread, the whole grid
/// at once, ran 1.5 times slower, 2 no faster: BENCHMARKS.md).
const BLOCKS_PER_THREAD: usize = 4;

/// Sweeps `plane` cell by cell on one thread, then refines as `refine`
/// asks.
///
/// # Errors
/// [`Error::InvalidGrid`] when the grid fails [`Plane::check`]; a cell
/// never fails the sweep.
pub fn sweep(spec: &CellSpec<'_>, plane: &Plane, refine: Refinement) -> Result<Sweep, Error> {
    sweep_with_progress(spec, plane, refine, 1, &mut |_| {})
}

/// [`sweep`] on `threads` threads (natively; the wasm build runs on one),
/// calling `progress` on the caller's thread with the fraction of rows
/// done (0 to 1) as blocks of rows are recorded.
///
/// The cells are evaluated in blocks of 8 rows, each warm-started on its
/// own, and recorded in grid order, so the sweep is bit for bit the same on any number of
/// threads. The refinements run on the caller's thread.
///
/// # Errors
/// As [`sweep`].
pub fn sweep_with_progress(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine: Refinement,
    threads: usize,
    progress: &mut dyn FnMut(f64),
) -> Result<Sweep, Error> {
    sweep_by(spec, plane, refine, threads, progress, FastCells::new(spec, plane), None)
}

/// [`sweep_with_progress`] by the fast route `fast` (`None`: the generic
/// route); given `recording`, on one thread, its cells recorded into it.
pub(super) fn sweep_by(
    spec: &CellSpec<'_>,
    plane: &Plane,
    refine: Refinement,
    threads: usize,
    progress: &mut dyn FnMut(f64),
    fast: Option<FastCells>,
    mut recording: Option<&mut Recording>,
) -> Result<Sweep, Error> {
    plane.check()?;
    let nv = plane.v.count;
    let mut a = Assembly::new(spec, plane, refine, fast.is_some());
    let pool = Pool::new(if recording.is_some() { 1 } else { threads });
    let on_fast_route = fast.is_some();
    let at_once = if pool.is_serial() { 1 } else { BLOCKS_PER_THREAD * threads };
    let blocks = blocks(plane);
    let mut first = 0;
    while first < blocks {
        let count = at_once.min(blocks - first);
        if pool.is_serial() {
            // Straight into the sweep, in grid order.
            evaluate_rows(
                spec,
                plane,
                fast.as_ref(),
                block_rows(plane, first),
                &mut |k, u, v, m, kin, tilt, budget| {
                    if let Some(r) = recording.as_deref_mut() {
                        r.cells.push(*kin);
                        if on_fast_route {
                            r.tilts.push(tilt);
                        }
                    }
                    a.record(k, u, v, m, tilt, budget)
                },
            );
        } else {
            let done = pool.map(count, &|b| Block::evaluate(spec, plane, fast.as_ref(), first + b));
            done.iter().for_each(|block| a.record_block(block));
        }
        first += count;
        progress((first * BLOCK_ROWS).min(nv) as f64 / nv as f64);
    }
    let (s, boundary) = a.finish(spec, fast.as_ref(), None);
    if let Some(r) = recording {
        r.boundary = boundary;
    }
    Ok(s)
}

/// The number of blocks of rows of `plane`.
pub(super) fn blocks(plane: &Plane) -> usize {
    plane.v.count.div_ceil(BLOCK_ROWS)
}

/// The rows of block `b` of `plane`.
fn block_rows(plane: &Plane, b: usize) -> Range<usize> {
    b * BLOCK_ROWS..((b + 1) * BLOCK_ROWS).min(plane.v.count)
}

/// A sweep being recorded, cell by cell in grid order, and then refined.
pub(super) struct Assembly {
    s: Sweep,
    refine: Refinement,
    /// Every cell's tilt on the fast route, kept to warm-start the
    /// refinements (empty without them or the fast route).
    tilts: Vec<Option<Vector2<f64>>>,
}

impl Assembly {
    /// An empty sweep of `plane` for `spec`; `fast`: by the fast route.
    pub(super) fn new(spec: &CellSpec<'_>, plane: &Plane, refine: Refinement, fast: bool) -> Assembly {
        let tilts = (refine.boundary || refine.extremes) && fast;
        Assembly {
            s: empty(spec, plane, plane.cells()),
            refine,
            tilts: if tilts { vec![None; plane.cells()] } else { Vec::new() },
        }
    }

    /// Records cell `k` at (u, v): metrics `m`, tilt, budget.
    pub(super) fn record(
        &mut self,
        k: usize,
        u: f64,
        v: f64,
        m: &CellMetrics,
        tilt: Option<Vector2<f64>>,
        budget: Option<&BudgetCell>,
    ) {
        if let Some(t) = self.tilts.get_mut(k) {
            *t = tilt;
        }
        self.s.record(k, u, v, m, budget);
    }

    /// Records `block` (the blocks must come in grid order): its cells'
    /// arrays copied in place, its extremes merged into the sweep's by the
    /// rule [`Sweep::record`] applies cell by cell (a strict improvement
    /// replaces), so that the blocks recorded in order give the extremes
    /// of the cells recorded in order.
    pub(super) fn record_block(&mut self, block: &Block) {
        let (s, b) = (&mut self.s, &block.sweep);
        let at = block.first..block.first + b.status.len();
        let copy = |to: &mut Vec<f64>, from: &Vec<f64>| {
            if let Some(to) = to.get_mut(at.clone()) {
                to.copy_from_slice(from);
            }
        };
        s.status[at.clone()].copy_from_slice(&b.status);
        copy(&mut s.det, &b.det);
        copy(&mut s.planar_norm, &b.planar_norm);
        copy(&mut s.direct_volume, &b.direct_volume);
        copy(&mut s.inverse_volume, &b.inverse_volume);
        copy(&mut s.guaranteed, &b.guaranteed);
        copy(&mut s.kappa, &b.kappa);
        for k in 0..3 {
            copy(&mut s.direct_max[k], &b.direct_max[k]);
            copy(&mut s.inverse_max[k], &b.inverse_max[k]);
        }
        if let Some(t) = self.tilts.get_mut(at.clone()) {
            t.copy_from_slice(&block.tilts);
        }
        for o in Objective::ALL {
            let Some(e) = b.extreme(o) else { continue };
            if o.better(e.value, s.extreme(o).map(|x| x.value)) {
                *s.extreme_mut(o) = Some(e);
                if o == Objective::Guaranteed {
                    s.guaranteed_binding = b.guaranteed_binding;
                }
            }
        }
        if let (Some(to), Some(from)) = (&mut s.budget, &b.budget) {
            to.merge(at, from);
        }
    }

    /// The sweep, refined as asked (by the fast route `fast` if any), and
    /// the boundary points its extremes considered: `boundary` when given
    /// (a [`Recording`]'s, of the same sweep), else those the boundary
    /// refinement found (none without it).
    pub(super) fn finish(
        self,
        spec: &CellSpec<'_>,
        fast: Option<&FastCells>,
        boundary: Option<Vec<BoundaryPoint>>,
    ) -> (Sweep, Vec<BoundaryPoint>) {
        let Assembly { mut s, refine, tilts } = self;
        let plane = s.plane;
        // The refinements need no budget.
        let spec = &CellSpec { budget: None, ..*spec };
        let boundary = match boundary {
            Some(points) => points,
            None if refine.boundary => s.boundary_points(spec, fast, &tilts),
            None => Vec::new(),
        };
        for p in &boundary {
            s.consider(&p.kinematics.metrics(spec), p.u, p.v);
        }
        if refine.extremes {
            for o in Objective::ALL {
                let Some(start) = s.extreme(o) else { continue };
                let warm = nearest_cell(&plane, start.u, start.v).and_then(|k| tilts.get(k).copied().flatten());
                let mut r = refine_extreme(spec, fast, &plane, o, start, warm);
                if o == Objective::Guaranteed && r.binding.is_none() {
                    r.binding = s.guaranteed_binding;
                }
                s.refined[o.index()] = Some(r);
            }
        }
        (s, boundary)
    }
}

/// One evaluated cell handed to a sink: its index and (u, v), metrics,
/// kinematics, tilt on the fast route and budget.
type Sink<'s> =
    dyn FnMut(usize, f64, f64, &CellMetrics, &CellKinematics, Option<Vector2<f64>>, Option<&BudgetCell>) + 's;

/// Evaluates `rows` of `plane` in grid order into `sink`, by the fast
/// route `fast` (`None`: the generic route). On the fast route a cell's
/// tilt is warm-started from the line through the two cells to its left
/// when both have one (an error of second order in the grid step), else
/// from the nearest neighbour in these rows, left or above.
fn evaluate_rows(
    spec: &CellSpec<'_>,
    plane: &Plane,
    fast: Option<&FastCells>,
    rows: Range<usize>,
    sink: &mut Sink<'_>,
) {
    let nu = plane.u.count;
    let mut slot = spec.budget.map(|_| BudgetSlot::new());
    let mut above: Vec<Option<Vector2<f64>>> = vec![None; nu];
    for iv in rows {
        let (mut left, mut left2): (Option<Vector2<f64>>, Option<Vector2<f64>>) = (None, None);
        for (iu, up) in above.iter_mut().enumerate() {
            let (u, v) = (plane.u.value(iu), plane.v.value(iv));
            let (kin, tilt) = match fast {
                Some(f) => {
                    let warm = match (left, left2) {
                        (Some(l), Some(l2)) => Some(2.0 * l - l2),
                        (l, _) => l.or(*up),
                    };
                    let cell = f.kinematics(spec, plane.inputs(u, v), warm, slot.as_mut());
                    (left, left2) = (cell.1, left);
                    *up = cell.1;
                    cell
                }
                None => (cell_kinematics(spec, plane.inputs(u, v), slot.as_mut()), None),
            };
            let budget = slot.as_mut().and_then(|b| b.cell.take());
            sink(iv * nu + iu, u, v, &kin.metrics(spec), &kin, tilt, budget.as_ref());
        }
    }
}

/// A block of rows evaluated and recorded on its own (on a pool thread, or
/// by another worker), to be recorded into the whole sweep in order: its
/// cells as a sweep of its own (arrays over the block's cells, the
/// block's extremes, budget fields) and their tilts on the fast route.
pub(super) struct Block {
    /// The index of the block's first cell in the whole grid.
    pub(super) first: usize,
    /// The block's cells, indexed from 0.
    pub(super) sweep: Sweep,
    /// The tilt of each of its cells (`None` off the fast route).
    pub(super) tilts: Vec<Option<Vector2<f64>>>,
}

impl Block {
    /// Block `b` of `plane`, evaluated by [`evaluate_rows`] and recorded.
    pub(super) fn evaluate(spec: &CellSpec<'_>, plane: &Plane, fast: Option<&FastCells>, b: usize) -> Block {
        let rows = block_rows(plane, b);
        let (first, n) = (rows.start * plane.u.count, rows.len() * plane.u.count);
        let mut block = Block::empty(spec, plane, first, n);
        evaluate_rows(spec, plane, fast, rows, &mut |k, u, v, m, _, tilt, budget| {
            block.tilts[k - first] = tilt;
            block.sweep.record(k - first, u, v, m, budget);
        });
        block
    }

    /// An empty block of `n` cells from cell `first`, its arrays shaped as
    /// `spec` asks.
    pub(super) fn empty(spec: &CellSpec<'_>, plane: &Plane, first: usize, n: usize) -> Block {
        Block { first, sweep: empty(spec, plane, n), tilts: vec![None; n] }
    }
}

/// An empty sweep of `plane` for `spec` over `n` cells (all of the plane's,
/// or a block's).
fn empty(spec: &CellSpec<'_>, plane: &Plane, n: usize) -> Sweep {
    let nan = || vec![f64::NAN; n];
    Sweep {
        plane: *plane,
        status: vec![CellStatus::NoSolution; n],
        det: nan(),
        direct_max: [nan(), nan(), nan()],
        planar_norm: nan(),
        direct_volume: nan(),
        inverse_max: [nan(), nan(), nan()],
        inverse_volume: nan(),
        maximax: [None; 3],
        maximax_planar_norm: None,
        minimax: [None; 3],
        guaranteed: if spec.guarantee.is_some() { nan() } else { Vec::new() },
        kappa: if spec.conditioning { nan() } else { Vec::new() },
        guaranteed_min: None,
        guaranteed_binding: None,
        refined: [None; 8],
        budget: spec.budget.map(|b| SweepBudget::new(n, b.synthesis.is_some())),
    }
}

impl Sweep {
    /// Stores cell `k` at (u, v), its metrics `m` and its budget `budget`,
    /// into the per-cell arrays, the extremes and the budget's fields.
    fn record(&mut self, k: usize, u: f64, v: f64, m: &CellMetrics, budget: Option<&BudgetCell>) {
        self.status[k] = m.status;
        self.det[k] = m.det;
        self.planar_norm[k] = m.planar_norm;
        self.direct_volume[k] = m.direct_volume;
        self.inverse_volume[k] = m.inverse_volume;
        for a in 0..3 {
            self.direct_max[a][k] = m.direct_max[a];
            self.inverse_max[a][k] = m.inverse_max[a];
        }
        if let Some(g) = self.guaranteed.get_mut(k) {
            *g = m.guaranteed;
        }
        if let Some(x) = self.kappa.get_mut(k) {
            *x = m.kappa;
        }
        self.consider(m, u, v);
        if let (Some(fields), Some(b)) = (&mut self.budget, budget) {
            fields.record(k, u, v, m.status.reachable(), b);
        }
    }
}

/// The index of the grid cell nearest (u, v).
fn nearest_cell(plane: &Plane, u: f64, v: f64) -> Option<usize> {
    let at = |a: &super::grid::Axis, x: f64| {
        let t = (x - a.min) / (a.max - a.min) * (a.count - 1) as f64;
        t.is_finite().then(|| (t.round().max(0.0) as usize).min(a.count - 1))
    };
    Some(at(&plane.v, v)? * plane.u.count + at(&plane.u, u)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::workspace::{evaluate, Axis};
    use crate::model::{Branch, Geometry, Limits, Mode, PoseVar};
    use nalgebra::Vector3;

    const BOUNDARY: Refinement = Refinement { boundary: true, extremes: false };

    /// The fast path (closed forms, analytic K) and the generic path (the
    /// 9×9 / 6×6 solves of `evaluate`) are independent routes: every cell's
    /// status and metrics must agree.
    #[test]
    fn fast_path_agrees_with_the_generic_route() {
        let limits = Limits::default();
        for (h, mode, branch, range) in [
            (0.0, Mode::XYZ, None, 0.07),
            (0.0, Mode::XYZ, Some(Branch::Mirror), 0.07),
            (0.08, Mode::XYZ, None, 0.07),
            (0.0, Mode::ZAB, None, 0.8),
            (0.08, Mode::new([PoseVar::Beta, PoseVar::Z, PoseVar::Alpha]).unwrap(), None, 0.8),
        ] {
            let g = Geometry::fum(h);
            let spec = CellSpec {
                geometry: &g,
                limits: &limits,
                mode,
                branch,
                pose_rates: true,
                actuator_tolerance: Vector3::new(1e-3, 2e-3, 0.5e-3),
                pose_tolerance: Vector3::new(1e-5, 2e-5, 3e-5),
                singular_tolerance: 1e-9,
                guarantee: None,
                budget: None,
                conditioning: false,
            };
            let fixed = mode.position(PoseVar::Z).unwrap();
            let axis = Axis { min: -range, max: range * 0.9, count: 15 };
            let plane = Plane { fixed, value: 0.2, u: axis, v: axis };
            let fast = FastCells::new(&spec, &plane).expect("the fast route serves this spec");
            let mut compared = 0;
            for iv in 0..15 {
                for iu in 0..15 {
                    let x = plane.inputs(axis.value(iu), axis.value(iv));
                    let (f, _) = fast.evaluate(&spec, x, None, None);
                    let s = evaluate(&spec, x);
                    assert_eq!(f.status, s.status, "h={h} {} at {x:?}", mode.name());
                    if !f.status.reachable() {
                        continue;
                    }
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-3);
                    assert!(close(f.det, s.det), "det {} vs {} at {x:?}", f.det, s.det);
                    for k in 0..3 {
                        assert!(close(f.direct_max[k], s.direct_max[k]), "directMax[{k}] at {x:?}");
                        if f.status == CellStatus::Reachable {
                            assert!(close(f.inverse_max[k], s.inverse_max[k]), "inverseMax[{k}] at {x:?}");
                        }
                    }
                    assert!(close(f.planar_norm, s.planar_norm) && close(f.direct_volume, s.direct_volume));
                    compared += 1;
                }
            }
            assert!(compared >= 30, "only {compared} reachable cells compared");
        }
    }

    /// Whole sweeps with boundary refinement: the fast path (warm-started
    /// cells and bisections) and the generic route (every point solved on
    /// its own) find the same extremes.
    #[test]
    fn refined_extremes_agree_between_the_routes() {
        let limits = Limits::new([0.05, 0.3], [0.0, f64::INFINITY], Some(0.5)).unwrap();
        for (h, mode, range) in [(0.0, Mode::XYZ, 0.07), (0.08, Mode::XYZ, 0.07), (0.0, Mode::ZAB, 0.6)] {
            let g = Geometry::fum(h);
            let spec = CellSpec {
                geometry: &g,
                limits: &limits,
                mode,
                branch: None,
                pose_rates: true,
                actuator_tolerance: Vector3::new(1e-3, 2e-3, 0.5e-3),
                pose_tolerance: Vector3::new(1e-5, 2e-5, 3e-5),
                singular_tolerance: 1e-9,
                guarantee: None,
                budget: None,
                conditioning: false,
            };
            let axis = Axis { min: -range, max: range * 0.93, count: 13 };
            let plane = Plane { fixed: mode.position(PoseVar::Z).unwrap(), value: 0.2, u: axis, v: axis };
            let fast = sweep_by(&spec, &plane, BOUNDARY, 1, &mut |_| {}, FastCells::new(&spec, &plane), None).unwrap();
            let slow = sweep_by(&spec, &plane, BOUNDARY, 1, &mut |_| {}, None, None).unwrap();
            assert_eq!(fast.status, slow.status, "h = {h}, {}", mode.name());
            assert!(fast.status.iter().any(|c| !c.reachable()), "no boundary to refine");
            let coarse =
                sweep_by(&spec, &plane, Refinement::default(), 1, &mut |_| {}, FastCells::new(&spec, &plane), None)
                    .unwrap();
            assert_ne!(coarse.maximax, fast.maximax, "h = {h}: the refinement found nothing beyond the grid");
            let pairs = fast.maximax.iter().zip(&slow.maximax).chain(fast.minimax.iter().zip(&slow.minimax));
            for (f, s) in pairs.chain([(&fast.maximax_planar_norm, &slow.maximax_planar_norm)]) {
                let (f, s) = (f.unwrap(), s.unwrap());
                let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1e-3);
                // Values only: where the maximum ties (the Zαβ map's z
                // error is flat along lines) the two may name other places.
                assert!(close(f.value, s.value, 1e-8), "h = {h}: {f:?} vs {s:?}");
            }
        }
    }

    #[test]
    fn statuses_are_listed_in_code_order() {
        for (k, s) in CellStatus::ALL.iter().enumerate() {
            assert_eq!(*s as usize, k, "{}", s.name());
        }
    }

    /// Near the fold of the h = 0.08 m flat branch (cusps at r ≈ 0.0645 m)
    /// the fast path with its fold table and the generic 9×9 continuation
    /// must agree on which cells have a solution.
    #[test]
    fn fast_path_agrees_with_the_generic_route_at_the_fold() {
        let g = Geometry::fum(0.08);
        let limits = Limits::new([-1.0, 1.0], [0.0, f64::INFINITY], None).unwrap();
        let spec = CellSpec {
            geometry: &g,
            limits: &limits,
            mode: Mode::XYZ,
            branch: None,
            pose_rates: true,
            actuator_tolerance: Vector3::repeat(1e-3),
            pose_tolerance: Vector3::repeat(1e-5),
            singular_tolerance: 1e-9,
            guarantee: None,
            budget: None,
            conditioning: false,
        };
        // Cells off any grid: the plane only sizes the route's tables.
        let axis = Axis { min: -0.08, max: 0.08, count: 3 };
        let fast = FastCells::new(&spec, &Plane { fixed: 2, value: 0.2, u: axis, v: axis }).unwrap();
        let (mut inside, mut outside) = (0, 0);
        for k in 0..72 {
            let t = (5.0 * k as f64 + 0.37).to_radians();
            for r in [0.030, 0.040, 0.050, 0.058, 0.062, 0.064, 0.066, 0.070, 0.080] {
                let x = [r * t.cos(), r * t.sin(), 0.2];
                let f = fast.evaluate(&spec, x, None, None).0.status;
                let s = evaluate(&spec, x).status;
                let reach = |c: CellStatus| c != CellStatus::NoSolution;
                assert_eq!(reach(f), reach(s), "at r = {r}, θ = {:.2}°: fast {f:?}, generic {s:?}", t.to_degrees());
                if reach(f) {
                    inside += 1
                } else {
                    outside += 1
                }
            }
        }
        assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside");
    }
}
