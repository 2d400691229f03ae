//! Extremes between the grid's cells: each extreme of a sweep refined by a
//! local search on the continuous plane, inside the plane's rectangle and
//! the reachable region.
//!
//! The search is Hooke–Jeeves' pattern search: try the 8 neighbours
//! (axes and diagonals) at the current step, move to the best one that
//! improves and keep moving the same way while that improves, else halve
//! the step. It needs no gradient and brackets the optimum at every step
//! (no neighbour at distance h improves on it), so it converges where a
//! field has a kink (the sums of |·| of Algorithms 1 and 2, the minimum over
//! components of s*) and where a step would leave the reachable region.

use nalgebra::Vector2;

use super::cell::{evaluate, CellSpec, FastCells};
use super::extremes::{Extreme, Objective};
use super::grid::Plane;
use crate::model::pose::PoseVar;

/// The search stops when the step is below this fraction of the grid step.
const RESOLUTION: f64 = 1e-9;
/// Largest number of point evaluations per extreme.
const MAX_EVALUATIONS: usize = 800;

/// A refined extreme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refined {
    /// The refined value and where it is.
    pub extreme: Extreme,
    /// For [`Objective::Guaranteed`], the component that binds there.
    pub binding: Option<PoseVar>,
    /// Points evaluated.
    pub evaluations: usize,
}

/// One evaluated point of the search.
#[derive(Clone, Copy)]
struct Point {
    u: f64,
    v: f64,
    value: f64,
    binding: Option<PoseVar>,
    tilt: Option<Vector2<f64>>,
}

/// Refines the extreme `start` of `o` by pattern search (module docs),
/// from the fast route's tilt `warm` at `start` when there is one. Never
/// worse than `start`: the value there is recomputed, and only improving
/// points are accepted.
pub(crate) fn refine(
    spec: &CellSpec<'_>,
    fast: Option<&FastCells>,
    plane: &Plane,
    o: Objective,
    start: Extreme,
    warm: Option<Vector2<f64>>,
) -> Refined {
    let (hu, hv) = (plane.u.step(), plane.v.step());
    let inside = |u: f64, v: f64| within(u, &plane.u) && within(v, &plane.v);
    let evaluations = std::cell::Cell::new(0);
    let eval = |u: f64, v: f64, warm: Option<Vector2<f64>>| -> Option<Point> {
        if !inside(u, v) {
            return None;
        }
        evaluations.set(evaluations.get() + 1);
        let (m, tilt) = match fast {
            Some(f) => f.evaluate(spec, plane.inputs(u, v), warm, None),
            None => (evaluate(spec, plane.inputs(u, v)), None),
        };
        let value = o.value(&m);
        (m.status.reachable() && value.is_finite()).then_some(Point { u, v, value, binding: m.binding, tilt })
    };
    let Some(mut best) = eval(start.u, start.v, warm) else {
        return Refined { extreme: start, binding: None, evaluations: evaluations.get() };
    };
    let better = |p: &Point, than: &Point| o.better(p.value, Some(than.value));
    const DIRS: [(f64, f64); 8] =
        [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    let mut h = 1.0;
    while h > RESOLUTION && evaluations.get() < MAX_EVALUATIONS {
        let here = best;
        let mut moved: Option<Point> = None;
        for (du, dv) in DIRS {
            if let Some(p) = eval(here.u + du * h * hu, here.v + dv * h * hv, here.tilt) {
                if better(&p, moved.as_ref().unwrap_or(&here)) {
                    moved = Some(p);
                }
            }
        }
        let Some(mut next) = moved else {
            h *= 0.5;
            continue;
        };
        // The pattern move: on along the improving direction while it
        // improves.
        let (mut du, mut dv) = (next.u - here.u, next.v - here.v);
        while evaluations.get() < MAX_EVALUATIONS {
            match eval(next.u + du, next.v + dv, next.tilt) {
                Some(p) if better(&p, &next) => {
                    next = p;
                    (du, dv) = (2.0 * du, 2.0 * dv);
                }
                _ => break,
            }
        }
        best = next;
    }
    // `best` started at the recomputed start and only ever improved; if
    // the recomputed start came out a rounding worse than `start` and
    // nothing improved on it, `start` stands.
    let evaluations = evaluations.get();
    if best.value == start.value || o.better(best.value, Some(start.value)) {
        Refined { extreme: Extreme { value: best.value, u: best.u, v: best.v }, binding: best.binding, evaluations }
    } else {
        Refined { extreme: start, binding: None, evaluations }
    }
}

/// True when `x` lies between the axis's ends.
fn within(x: f64, a: &super::grid::Axis) -> bool {
    let (lo, hi) = if a.min <= a.max { (a.min, a.max) } else { (a.max, a.min) };
    (lo..=hi).contains(&x)
}
