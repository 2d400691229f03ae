//! The extremes of a sweep (the paper's Algorithms 1 and 2, and the
//! guaranteed tolerance of MODEL.md §11): the maximax of the direct errors,
//! the minimax of the inverse ones and the minimum of s*, each with where
//! it occurs, over the grid and, refined, along the workspace boundary
//! between the grid's cells.

use nalgebra::Vector2;

use super::cell::{cell_kinematics, CellKinematics, CellMetrics, CellSpec, FastCells};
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

/// A boundary point found by the boundary refinement: (u, v) and its
/// kinematics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoundaryPoint {
    pub(crate) u: f64,
    pub(crate) v: f64,
    pub(crate) kinematics: CellKinematics,
}

/// What an extreme of a sweep is of, and whether it is a maximum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// The maximax of `directMax[k]` (Algorithm 1).
    DirectMax(usize),
    /// The maximax of the planar norm.
    PlanarNorm,
    /// The minimax of `inverseMax[k]` (Algorithm 2: the paper's index).
    InverseMax(usize),
    /// The minimum of the guaranteed tolerance's scale s* (MODEL.md §11).
    Guaranteed,
}

impl Objective {
    /// Every objective, in the order of [`Sweep::refined`].
    pub const ALL: [Objective; 8] = [
        Objective::DirectMax(0),
        Objective::DirectMax(1),
        Objective::DirectMax(2),
        Objective::PlanarNorm,
        Objective::InverseMax(0),
        Objective::InverseMax(1),
        Objective::InverseMax(2),
        Objective::Guaranteed,
    ];

    /// Position in [`Objective::ALL`].
    pub fn index(self) -> usize {
        match self {
            Objective::DirectMax(k) => k,
            Objective::PlanarNorm => 3,
            Objective::InverseMax(k) => 4 + k,
            Objective::Guaranteed => 7,
        }
    }

    /// The cell's value of this objective (NaN or ∞ where it has none).
    pub fn value(self, m: &CellMetrics) -> f64 {
        match self {
            Objective::DirectMax(k) => m.direct_max[k],
            Objective::PlanarNorm => m.planar_norm,
            Objective::InverseMax(k) => m.inverse_max[k],
            Objective::Guaranteed => m.guaranteed,
        }
    }

    /// True for the maxima (Algorithm 1), false for the minima.
    pub fn maximises(self) -> bool {
        matches!(self, Objective::DirectMax(_) | Objective::PlanarNorm)
    }

    /// True when the finite value `x` improves on `than` (any finite value
    /// improves on none).
    pub(crate) fn better(self, x: f64, than: Option<f64>) -> bool {
        x.is_finite() && than.is_none_or(|t| if self.maximises() { x > t } else { x < t })
    }
}

impl Sweep {
    /// The grid (and, refined at the boundary, the boundary's) extreme of
    /// `o`.
    pub fn extreme(&self, o: Objective) -> Option<Extreme> {
        match o {
            Objective::DirectMax(k) => self.maximax[k],
            Objective::PlanarNorm => self.maximax_planar_norm,
            Objective::InverseMax(k) => self.minimax[k],
            Objective::Guaranteed => self.guaranteed_min,
        }
    }

    pub(super) fn extreme_mut(&mut self, o: Objective) -> &mut Option<Extreme> {
        match o {
            Objective::DirectMax(k) => &mut self.maximax[k],
            Objective::PlanarNorm => &mut self.maximax_planar_norm,
            Objective::InverseMax(k) => &mut self.minimax[k],
            Objective::Guaranteed => &mut self.guaranteed_min,
        }
    }

    /// Takes the cell metrics `m` at (u, v) into the extremes.
    pub(crate) fn consider(&mut self, m: &CellMetrics, u: f64, v: f64) {
        if !m.status.reachable() {
            return;
        }
        for o in Objective::ALL {
            let x = o.value(m);
            let slot = self.extreme_mut(o);
            if o.better(x, slot.map(|e| e.value)) {
                *slot = Some(Extreme { value: x, u, v });
                if o == Objective::Guaranteed {
                    self.guaranteed_binding = m.binding;
                }
            }
        }
    }

    /// The boundary points for refining the extremes along the workspace
    /// boundary: between every reachable cell and each unreachable
    /// neighbour, the last reachable point by bisection. `tilts` holds every
    /// cell's tilt on the fast route (empty otherwise), to warm-start the
    /// bisections.
    pub(crate) fn boundary_points(
        &self,
        spec: &CellSpec<'_>,
        fast: Option<&FastCells>,
        tilts: &[Option<Vector2<f64>>],
    ) -> Vec<BoundaryPoint> {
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
        pairs
            .into_iter()
            .filter_map(|((inside, outside), warm)| boundary_point(spec, fast, &plane, inside, outside, warm))
            .collect()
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
) -> Option<BoundaryPoint> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let at = |t: f64| (inside.0 + (outside.0 - inside.0) * t, inside.1 + (outside.1 - inside.1) * t);
    let mut best = None;
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let (u, v) = at(mid);
        let (kinematics, tilt) = match fast {
            Some(f) => f.kinematics(spec, plane.inputs(u, v), warm, None),
            None => (cell_kinematics(spec, plane.inputs(u, v), None), None),
        };
        if matches!(kinematics, CellKinematics::Reached { .. }) {
            lo = mid;
            best = Some(BoundaryPoint { u, v, kinematics });
            warm = tilt;
        } else {
            hi = mid;
        }
    }
    best
}
