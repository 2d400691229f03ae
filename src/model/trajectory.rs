//! Trajectories of the mode inputs (the paper's Figs. 2–3): actuator
//! values, parasitic motions, b_i and their rates along a path.

use std::f64::consts::PI;

use super::branch::Branch;
use super::closure::{Configuration, Coords};
use super::error::Error;
use super::geometry::Geometry;
use super::inverse::{solve_branch, solve_near};
use super::jacobian::{mode_matrix, Jacobians};
use super::mode::Mode;
use super::motion::{coordinate_accelerations, coordinate_rates};
use super::numeric::{Conditioning, DEFAULT_TOLERANCE};
use super::singularity::SingularityReport;

/// A path in the space of the mode inputs.
#[derive(Debug, Clone, PartialEq)]
pub enum InputPath {
    /// Straight line.
    Line {
        /// At t = 0.
        start: [f64; 3],
        /// At t = duration.
        end: [f64; 3],
    },
    /// Circle in the plane of inputs `axes`; with `pitch`, a helix whose
    /// remaining input advances by `pitch` per turn.
    Circle {
        /// Centre at t = 0.
        center: [f64; 3],
        /// Radius.
        radius: f64,
        /// The two inputs that turn.
        axes: [usize; 2],
        /// Number of turns.
        turns: f64,
        /// Advance of the third input per turn (0: a circle).
        pitch: f64,
    },
    /// Given samples (strictly increasing times).
    Samples {
        /// Times, s.
        times: Vec<f64>,
        /// Inputs at each time.
        inputs: Vec<[f64; 3]>,
    },
}

/// Time law s(τ), τ = t/T ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeLaw {
    /// s = τ.
    Uniform,
    /// s = τ − sin(2πτ)/2π: at rest at both ends.
    Cycloidal,
}

/// Inputs and their first two time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Time, s.
    pub t: f64,
    /// Inputs.
    pub x: [f64; 3],
    /// First derivatives.
    pub dx: [f64; 3],
    /// Second derivatives.
    pub ddx: [f64; 3],
}

fn timing(law: TimeLaw, tau: f64, duration: f64) -> (f64, f64, f64) {
    match law {
        TimeLaw::Uniform => (tau, 1.0 / duration, 0.0),
        TimeLaw::Cycloidal => {
            let w = 2.0 * PI;
            (tau - (w * tau).sin() / w, (1.0 - (w * tau).cos()) / duration, w * (w * tau).sin() / (duration * duration))
        }
    }
}

/// Samples `path` at `n` instants over `duration` (ignored for samples,
/// whose rates come from second-order finite differences in time).
pub fn sample_path(path: &InputPath, duration: f64, n: usize, law: TimeLaw) -> Vec<PathSample> {
    match path {
        InputPath::Samples { times, inputs } => finite_difference_samples(times, inputs),
        _ => (0..n)
            .map(|k| {
                let tau = if n > 1 { k as f64 / (n - 1) as f64 } else { 0.0 };
                let (s, sd, sdd) = timing(law, tau, duration);
                let (x, dxs, ddxs) = along(path, s);
                let dx = std::array::from_fn(|i| dxs[i] * sd);
                let ddx = std::array::from_fn(|i| ddxs[i] * sd * sd + dxs[i] * sdd);
                PathSample { t: tau * duration, x, dx, ddx }
            })
            .collect(),
    }
}

/// Position, d/ds and d²/ds² of the path at path parameter s ∈ [0, 1].
fn along(path: &InputPath, s: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    match path {
        InputPath::Line { start, end } => {
            let d: [f64; 3] = std::array::from_fn(|i| end[i] - start[i]);
            (std::array::from_fn(|i| start[i] + s * d[i]), d, [0.0; 3])
        }
        InputPath::Circle { center, radius, axes, turns, pitch } => {
            let w = 2.0 * PI * turns;
            let (sn, cs) = (w * s).sin_cos();
            let third = 3 - axes[0] - axes[1];
            let mut x = *center;
            let mut dx = [0.0; 3];
            let mut ddx = [0.0; 3];
            x[axes[0]] += radius * cs;
            x[axes[1]] += radius * sn;
            dx[axes[0]] = -radius * w * sn;
            dx[axes[1]] = radius * w * cs;
            ddx[axes[0]] = -radius * w * w * cs;
            ddx[axes[1]] = -radius * w * w * sn;
            x[third] += pitch * turns * s;
            dx[third] = pitch * turns;
            (x, dx, ddx)
        }
        InputPath::Samples { .. } => unreachable!("samples are not parametrised"),
    }
}

fn finite_difference_samples(times: &[f64], inputs: &[[f64; 3]]) -> Vec<PathSample> {
    let n = times.len();
    (0..n)
        .map(|k| {
            let (dx, ddx) = if n < 3 {
                let d = if n == 2 {
                    std::array::from_fn(|i| (inputs[1][i] - inputs[0][i]) / (times[1] - times[0]))
                } else {
                    [0.0; 3]
                };
                (d, [0.0; 3])
            } else {
                let j = k.clamp(1, n - 2);
                let (t0, t1, t2) = (times[j - 1], times[j], times[j + 1]);
                let (h1, h2) = (t1 - t0, t2 - t1);
                let t = times[k];
                // Derivatives of the quadratic through the three samples.
                let mut d = [0.0; 3];
                let mut dd = [0.0; 3];
                for i in 0..3 {
                    let (y0, y1, y2) = (inputs[j - 1][i], inputs[j][i], inputs[j + 1][i]);
                    let a = 2.0 * (y0 / (h1 * (h1 + h2)) - y1 / (h1 * h2) + y2 / (h2 * (h1 + h2)));
                    let slope_mid = (y1 - y0) / h1 + (y2 - y1) / h2 - (y2 - y0) / (h1 + h2);
                    d[i] = slope_mid + a * (t - t1);
                    dd[i] = a;
                }
                (d, dd)
            };
            PathSample { t: times[k], x: inputs[k], dx, ddx }
        })
        .collect()
}

/// One solved trajectory sample.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryPoint {
    /// The path sample.
    pub sample: PathSample,
    /// The configuration, or why this sample could not be solved.
    pub state: Result<Configuration, Error>,
    /// Coordinate rates and accelerations (12-vectors ordered q, pose, b),
    /// or why there are none: an unsolved sample, or a rate system at or
    /// next to an IKS of the mode (the rule of
    /// [`coordinate_rates`], the same as an analysis's).
    pub motion: Result<(Coords, Coords), Error>,
    /// The pose's conditioning grade, as an analysis grades it (the worse
    /// of the pose-rate mode matrix and JFIJM, at the default tolerance:
    /// [`SingularityReport::conditioning`]); `None` where unsolved.
    pub conditioning: Option<Conditioning>,
}

impl TrajectoryPoint {
    /// The configuration with its coordinate rates and accelerations, or
    /// why not all of them are given.
    pub fn solved(&self) -> Result<(Configuration, Coords, Coords), Error> {
        let c = self.state.clone()?;
        let (r, a) = self.motion.clone()?;
        Ok((c, r, a))
    }
}

/// Solves the inverse position, velocity and acceleration along the path;
/// each sample starts from the previous solution, so the branch chosen at
/// the first sample is followed continuously.
pub fn solve_path(g: &Geometry, mode: Mode, samples: &[PathSample], branch: Option<Branch>) -> Vec<TrajectoryPoint> {
    let known = mode.known_coords();
    let mut prev: Option<Configuration> = None;
    samples
        .iter()
        .map(|s| {
            let state = match prev {
                Some(c) => solve_near(g, mode, s.x, &c)
                    .map(|r| r.config)
                    .or_else(|_| solve_branch(g, mode, s.x, branch).map(|r| r.solved.config)),
                None => solve_branch(g, mode, s.x, branch).map(|r| r.solved.config),
            };
            let (motion, conditioning) = match &state {
                Ok(c) => {
                    prev = Some(*c);
                    let grade = conditioning(g, c, mode);
                    let undefined = || Error::RatesUndefined { grade: grade.name() };
                    let motion = grade
                        .rates_given()
                        .then(|| coordinate_rates(g, c, known, s.dx))
                        .flatten()
                        .and_then(|rates| Some((rates, coordinate_accelerations(g, c, &rates, known, s.ddx)?)))
                        .ok_or_else(undefined);
                    (motion, Some(grade))
                }
                Err(e) => (Err(e.clone()), None),
            };
            TrajectoryPoint { sample: *s, state, motion, conditioning }
        })
        .collect()
}

/// The conditioning grade an analysis gives `c` with the default mode
/// matrix (pose rates) and tolerance.
fn conditioning(g: &Geometry, c: &Configuration, mode: Mode) -> Conditioning {
    let j = Jacobians::new(g, c);
    let m = j.jdjm.as_ref().and_then(|jd| mode_matrix(jd, c, mode, true));
    SingularityReport::new(g, &j, m.as_ref(), mode, DEFAULT_TOLERANCE).conditioning().0
}
