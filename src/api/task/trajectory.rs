//! The `trajectory` task: a path of the mode inputs → actuators, parasitic
//! motions, passive lengths and their rates, sample by sample.

use super::super::defaults::{
    DEFAULT_DURATION, DEFAULT_SAMPLES, DEFAULT_TURNS, MAX_LENGTH, MAX_SAMPLES, MAX_TURNS, TIME_RANGE,
};
use super::super::error::ApiError;
use super::super::request::{PathInput, Timing as TimingInput, TrajectoryTask};
use super::super::response::TrajectoryResult;
use super::super::validate::{self, Unit};
use super::{echo, finite, mode_names};
use crate::model::{
    sample_path, solve_path, violations, Branch, Geometry, InputPath as Path, Limits, Mode, PathSample,
    TimeLaw as Timing,
};

const F: &str = "task.trajectory";

/// A validated trajectory request: the mode, the path sampled, the branch.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Trajectory {
    mode: Mode,
    /// Every sample's inputs checked as mode inputs.
    samples: Vec<PathSample>,
    branch: Option<Branch>,
}

impl Trajectory {
    /// Checks `t` against the robot `g`, then samples the path and checks
    /// every sample's inputs (a circle may leave the ±90° of an angle).
    ///
    /// # Errors
    /// The first field at fault, under `task.trajectory`; a sample out of
    /// range is an error on `task.trajectory.path` whose message names the
    /// sample.
    pub(crate) fn validate(t: &TrajectoryTask, g: &Geometry) -> Result<Trajectory, ApiError> {
        let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
        let p = path(&t.path, mode)?;
        let duration =
            validate::within(&format!("{F}.duration"), t.duration.unwrap_or(DEFAULT_DURATION), TIME_RANGE, Unit::TIME)?;
        let n = t.samples.unwrap_or(DEFAULT_SAMPLES);
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(ApiError::new(format!("{F}.samples"), format!("need 2 to {MAX_SAMPLES} samples, got {n}")));
        }
        let law = match t.timing.unwrap_or_default() {
            TimingInput::Uniform => Timing::Uniform,
            TimingInput::Cycloidal => Timing::Cycloidal,
        };
        let branch = validate::branch(&format!("{F}.branch"), t.branch.as_deref())?;
        let samples = sample_path(&p, duration, n, law);
        for (k, s) in samples.iter().enumerate() {
            validate::inputs("", mode, &s.x).map_err(|e| {
                ApiError::new(format!("{F}.path"), format!("sample {k} (t = {} s): {}", s.t, e.message))
            })?;
        }
        Ok(Trajectory { mode, samples, branch })
    }

    /// Solves every sample, following the branch from the first.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits) -> TrajectoryResult {
        let points = solve_path(g, self.mode, &self.samples, self.branch);
        let len = points.len();
        let empty3 = || [vec![None; len], vec![None; len], vec![None; len]];
        let empty6 = || std::array::from_fn::<_, 6, _>(|_| vec![None; len]);
        let mut out = TrajectoryResult {
            robot: echo(g, l),
            mode: mode_names(self.mode),
            times: points.iter().map(|p| p.sample.t).collect(),
            failures: vec![None; len],
            conditioning: vec![None; len],
            in_workspace: vec![false; len],
            inputs: std::array::from_fn(|i| points.iter().map(|p| p.sample.x[i]).collect()),
            q: empty3(),
            pose: empty6(),
            b: empty3(),
            q_dot: empty3(),
            q_ddot: empty3(),
            pose_rates: empty6(),
            pose_accelerations: empty6(),
        };
        for (k, p) in points.iter().enumerate() {
            out.conditioning[k] = p.conditioning.map(|c| c.name().to_owned());
            let c = match (&p.state, &p.motion) {
                (Err(e), _) | (Ok(_), Err(e)) => {
                    out.failures[k] = Some(e.to_string());
                    p.state.as_ref().ok()
                }
                (Ok(c), Ok(_)) => Some(c),
            };
            if let Some(c) = c {
                out.in_workspace[k] = violations(l, c).is_empty();
                let x = c.coords();
                for i in 0..3 {
                    out.q[i][k] = finite(x[i]);
                    out.b[i][k] = finite(x[9 + i]);
                }
                for i in 0..6 {
                    out.pose[i][k] = finite(x[3 + i]);
                }
            }
            if let Ok((r, a)) = &p.motion {
                for i in 0..3 {
                    out.q_dot[i][k] = finite(r[i]);
                    out.q_ddot[i][k] = finite(a[i]);
                }
                for i in 0..6 {
                    out.pose_rates[i][k] = finite(r[3 + i]);
                    out.pose_accelerations[i][k] = finite(a[3 + i]);
                }
            }
        }
        out
    }
}

/// The path, its sizes within the physical ranges of `defaults`.
fn path(p: &PathInput, mode: Mode) -> Result<Path, ApiError> {
    let f = format!("{F}.path");
    let axes = |kind: &str, a: Option<[usize; 2]>| {
        let a = a.unwrap_or([0, 1]);
        if a[0] > 2 || a[1] > 2 || a[0] == a[1] {
            return Err(ApiError::new(
                format!("{f}.{kind}.axes"),
                format!("need two distinct input indices in 0..=2, got {a:?}"),
            ));
        }
        Ok(a)
    };
    // A circle's radius is in the unit of its plane's two inputs (mixed:
    // plain); a helix's pitch in that of the third input, per turn.
    let axes_of = |a: Option<[usize; 2]>| a.filter(|a| a[0] < 3 && a[1] < 3 && a[0] != a[1]).unwrap_or([0, 1]);
    let plane_unit = |a: Option<[usize; 2]>| {
        let [u, v] = axes_of(a).map(|k| Unit::of(mode.vars()[k], 0));
        if u == v {
            u
        } else {
            Unit::PLAIN
        }
    };
    let pitch_unit = |a: Option<[usize; 2]>| {
        let [u, v] = axes_of(a);
        Unit::of(mode.vars()[3 - u - v], 0)
    };
    let turns = |kind: &str, t: Option<f64>| {
        validate::positive(&format!("{f}.{kind}.turns"), t.unwrap_or(DEFAULT_TURNS), MAX_TURNS, Unit::PLAIN)
    };
    let centre = |kind: &str, c: &[f64; 3]| validate::inputs(&format!("{f}.{kind}.center"), mode, c);
    Ok(match p {
        PathInput::Line { start, end } => Path::Line {
            start: validate::inputs(&format!("{f}.line.start"), mode, start)?,
            end: validate::inputs(&format!("{f}.line.end"), mode, end)?,
        },
        PathInput::Circle { center, radius, axes: a, turns: n } => Path::Circle {
            center: centre("circle", center)?,
            radius: validate::positive(&format!("{f}.circle.radius"), *radius, MAX_LENGTH, plane_unit(*a))?,
            axes: axes("circle", *a)?,
            turns: turns("circle", *n)?,
            pitch: 0.0,
        },
        PathInput::Helix { center, radius, axes: a, pitch, turns: n } => Path::Circle {
            center: centre("helix", center)?,
            radius: validate::positive(&format!("{f}.helix.radius"), *radius, MAX_LENGTH, plane_unit(*a))?,
            axes: axes("helix", *a)?,
            pitch: validate::bounded(&format!("{f}.helix.pitch"), *pitch, MAX_LENGTH, pitch_unit(*a))?,
            turns: turns("helix", *n)?,
        },
        PathInput::Samples { times, inputs } => {
            let f = format!("{f}.samples");
            if times.len() != inputs.len() {
                return Err(ApiError::new(
                    format!("{f}.inputs"),
                    format!("{} inputs for {} times", inputs.len(), times.len()),
                ));
            }
            // Rates are finite differences between samples: two at least.
            if times.len() < 2 || times.len() > MAX_SAMPLES {
                return Err(ApiError::new(
                    format!("{f}.times"),
                    format!(
                        "need 2 to {MAX_SAMPLES} samples (rates are differences between samples), got {}",
                        times.len()
                    ),
                ));
            }
            for (k, &t) in times.iter().enumerate() {
                validate::bounded(&format!("{f}.times[{k}]"), t, TIME_RANGE[1], Unit::TIME)?;
            }
            for (k, w) in times.windows(2).enumerate() {
                let increasing = w[1] - w[0] >= TIME_RANGE[0];
                if !increasing {
                    return Err(ApiError::new(
                        format!("{f}.times[{}]", k + 1),
                        format!("times must increase by at least {} s from one sample to the next", TIME_RANGE[0]),
                    ));
                }
            }
            for (k, x) in inputs.iter().enumerate() {
                validate::inputs(&format!("{f}.inputs[{k}]"), mode, x)?;
            }
            Path::Samples { times: times.clone(), inputs: inputs.clone() }
        }
    })
}
