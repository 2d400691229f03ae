//! The extremes of a sweep (the paper's Algorithms 1 and 2): the maximax
//! of the direct errors and the minimax of the inverse ones, each with
//! where it occurs, over the grid and, refined, along the workspace
//! boundary between the grid's cells.

use nalgebra::Vector2;

use super::cell::{evaluate, CellMetrics, CellSpec, FastCells};
use super::grid::Plane;
use super::sweep::Sweep;

/// An extreme value and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
}

impl Sweep {
    /// Takes the cell metrics `m` at (u, v) into the extremes.
    pub(crate) fn consider(&mut self, m: &CellMetrics, u: f64, v: f64) {
        if !m.status.reachable() {
            return;
        }
        let bigger = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x > e.value);
        let smaller = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x < e.value);
        for a in 0..3 {
            if bigger(&self.maximax[a], m.direct_max[a]) {
                self.maximax[a] = Some(Extreme { value: m.direct_max[a], u, v });
            }
            if smaller(&self.minimax[a], m.inverse_max[a]) {
                self.minimax[a] = Some(Extreme { value: m.inverse_max[a], u, v });
            }
        }
        if bigger(&self.maximax_planar_norm, m.planar_norm) {
            self.maximax_planar_norm = Some(Extreme { value: m.planar_norm, u, v });
        }
    }

    /// Refines the extremes along the workspace boundary: between every
    /// reachable cell and each unreachable neighbour, the last reachable
    /// point by bisection. `tilts` holds every cell's tilt on the fast
    /// route (empty otherwise), to warm-start the bisections.
    pub(crate) fn refine_boundary(
        &mut self,
        spec: &CellSpec<'_>,
        fast: Option<&FastCells>,
        tilts: &[Option<Vector2<f64>>],
    ) {
        let plane = self.plane;
        let (nu, nv) = (plane.u.count, plane.v.count);
        let mut pairs = Vec::new();
        for iv in 0..nv {
            for iu in 0..nu {
                if !self.status[iv * nu + iu].reachable() {
                    continue;
                }
                let neighbours = [(iu.wrapping_sub(1), iv), (iu + 1, iv), (iu, iv.wrapping_sub(1)), (iu, iv + 1)];
                for (ju, jv) in neighbours {
                    if ju < nu && jv < nv && !self.status[jv * nu + ju].reachable() {
                        let warm = tilts.get(iv * nu + iu).copied().flatten();
                        let ends = ((plane.u.value(iu), plane.v.value(iv)), (plane.u.value(ju), plane.v.value(jv)));
                        pairs.push((ends, warm));
                    }
                }
            }
        }
        for ((inside, outside), warm) in pairs {
            if let Some((m, u, v)) = boundary_point(spec, fast, &plane, inside, outside, warm) {
                self.consider(&m, u, v);
            }
        }
    }
}

/// Bisection steps between a reachable cell and its unreachable
/// neighbour: the boundary is located to 2⁻¹² of the grid step.
const BISECTIONS: usize = 12;

/// The last reachable point between `inside` and `outside` (bisection);
/// the fast route warm-starts from `warm`, the inside cell's tilt, and then
/// from the last reachable point's.
fn boundary_point(
    spec: &CellSpec<'_>,
    fast: Option<&FastCells>,
    plane: &Plane,
    inside: (f64, f64),
    outside: (f64, f64),
    mut warm: Option<Vector2<f64>>,
) -> Option<(CellMetrics, f64, f64)> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let at = |t: f64| (inside.0 + (outside.0 - inside.0) * t, inside.1 + (outside.1 - inside.1) * t);
    let mut best = None;
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let (u, v) = at(mid);
        let (m, tilt) = match fast {
            Some(f) => f.evaluate(spec, plane.inputs(u, v), warm),
            None => (evaluate(spec, plane.inputs(u, v)), None),
        };
        if m.status.reachable() {
            lo = mid;
            best = Some((m, u, v));
            warm = tilt;
        } else {
            hi = mid;
        }
    }
    best
}
