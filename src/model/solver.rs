//! Newton's method on the 9 loop equations for any 9 of the 12 coordinates,
//! the other 3 held fixed: the generic inverse position (any mode, any
//! geometry) and the forward kinematics.

use nalgebra::SVector;

use super::closure::{block, jacobian, residual, Configuration, Coords};
use super::error::Error;
use super::geometry::Geometry;

/// Loop residual (m) below which Newton stops.
pub const RESIDUAL_TOLERANCE: f64 = 1e-13;
/// Newton iterations before giving up.
pub const MAX_ITERATIONS: usize = 60;
/// Largest change of an angle (rad) or length (m, relative to a) per step.
const MAX_STEP: f64 = 0.25;

/// A solved configuration and how it was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solved {
    /// The configuration.
    pub config: Configuration,
    /// Largest |loop equation|, m.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// Solves the loop equations for the coordinates `unknowns` (9 distinct
/// indices into the 12-vector), starting from `start`; the other three
/// coordinates keep their values from `start`.
///
/// # Errors
/// [`Error::NotConverged`] with the last residual when the residual does not
/// fall below [`RESIDUAL_TOLERANCE`] within [`MAX_ITERATIONS`] steps or the
/// 9×9 system becomes singular.
pub fn solve(g: &Geometry, start: &Configuration, unknowns: &[usize; 9]) -> Result<Solved, Error> {
    let mut x = start.coords();
    let scale = g.a();
    let mut res = residual(g, start);
    let mut norm = res.amax();
    for it in 0..=MAX_ITERATIONS {
        if !norm.is_finite() {
            break;
        }
        if norm < RESIDUAL_TOLERANCE * scale.max(1.0) {
            return Ok(Solved { config: Configuration::from_coords(&x), residual: norm, iterations: it });
        }
        if it == MAX_ITERATIONS {
            break;
        }
        let c = Configuration::from_coords(&x);
        let full = jacobian(g, &c);
        let j = block(&full, unknowns);
        let Some(step) = j.lu().solve(&(-res)) else { break };
        let worst = (0..9).map(|k| step[k].abs() / step_scale(unknowns[k], scale)).fold(0.0, f64::max);
        let damp = if worst > MAX_STEP { MAX_STEP / worst } else { 1.0 };
        let mut trial = x;
        apply(&mut trial, unknowns, &step, damp);
        // Backtrack when a full step makes things worse (far from the root).
        let mut t_res = residual(g, &Configuration::from_coords(&trial));
        let mut t_norm = t_res.amax();
        let mut lambda = damp;
        while t_norm.partial_cmp(&norm) != Some(std::cmp::Ordering::Less) && lambda > 1e-3 && norm > 1e-9 * scale {
            lambda *= 0.5;
            trial = x;
            apply(&mut trial, unknowns, &step, lambda);
            t_res = residual(g, &Configuration::from_coords(&trial));
            t_norm = t_res.amax();
        }
        x = trial;
        res = t_res;
        norm = t_norm;
    }
    Err(Error::NotConverged { iterations: MAX_ITERATIONS, residual: if norm.is_finite() { norm } else { f64::MAX } })
}

fn step_scale(index: usize, a: f64) -> f64 {
    if (6..9).contains(&index) {
        1.0
    } else {
        a
    }
}

fn apply(x: &mut Coords, unknowns: &[usize; 9], step: &SVector<f64, 9>, lambda: f64) {
    for k in 0..9 {
        x[unknowns[k]] += lambda * step[k];
    }
}
