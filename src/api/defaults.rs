//! The api's defaults and limits: the one home of every value a request
//! may omit and every size bound it is held to. The page reads them through
//! the `describe` task; nothing else re-types them.

use crate::model::{DesignParameter, Distribution, Mode, PoseVar};

/// Relative tolerance for ranks and singularity flags when a request gives
/// none.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;
/// The paper's actuator error bound δq_i, m (Section 8).
pub const DEFAULT_ACTUATOR_TOLERANCE: f64 = 1e-3;
/// The paper's pose error bound per input, m or rad (Section 8).
pub const DEFAULT_POSE_TOLERANCE: f64 = 1e-5;
/// Trajectory duration when a request gives none, s.
pub const DEFAULT_DURATION: f64 = 1.0;
/// Trajectory samples when a request gives none.
pub const DEFAULT_SAMPLES: usize = 101;
/// Turns of a circle or helix when a request gives none.
pub const DEFAULT_TURNS: f64 = 1.0;
/// Largest number of trajectory samples.
pub const MAX_SAMPLES: usize = 100_001;
/// Largest number of values on one sweep axis.
pub const MAX_GRID: usize = 1000;
/// Largest number of values on one design-chart axis.
pub const MAX_DESIGN_GRID: usize = 101;
/// Values per axis of the coarse map a client draws at once while an input
/// changes continuously (a slider dragged, an arrow key held), before the
/// full map when the value settles (`describe.defaults.coarseCount`).
pub const COARSE_COUNT: usize = 51;
/// Workers a client's map shares its sweep among unless told otherwise:
/// one. Sharing a 201² map between two workers (parts, then one worker
/// assembles, refines and runs the exact checks) took 0.85–0.91 × the
/// time of one on a 2-core machine (BENCHMARKS.md, "The page"): the
/// serial assembly and the extra round trips cost more than the halved
/// cells save. Design charts share their rows among every worker
/// (independent rows, nothing to assemble).
pub const MAP_WORKERS: usize = 1;
/// Values per axis of a map a client starts with (`describe.defaults.mapCount`).
pub const MAP_COUNT: usize = 61;
/// The range a map over pose variable `v` starts with, m or rad
/// (`describe.variables[k].mapRange`): z from 50 to 350 mm (about the
/// paper's figures' heights), x and y within ±150 mm, the angles within
/// ±40°.
pub fn map_range(v: PoseVar) -> [f64; 2] {
    match v {
        PoseVar::Z => [0.05, 0.35],
        PoseVar::X | PoseVar::Y => [-0.15, 0.15],
        PoseVar::Alpha | PoseVar::Beta | PoseVar::Gamma => [-40f64.to_radians(), 40f64.to_radians()],
    }
}
/// A trajectory's starting size along pose variable `v`, m or rad
/// (`describe.variables[k].pathRadius`): a line's length or a circle's
/// radius, 20 mm for a position, 10° for an angle.
pub fn path_radius(v: PoseVar) -> f64 {
    if v.is_angle() {
        10f64.to_radians()
    } else {
        0.02
    }
}
/// A helix's starting rise per turn along pose variable `v`, m or rad
/// (`describe.variables[k].pathPitch`): 20 mm, or 5° for an angle.
pub fn path_pitch(v: PoseVar) -> f64 {
    if v.is_angle() {
        5f64.to_radians()
    } else {
        0.02
    }
}
/// Values per axis of a design chart the page starts with.
pub const DESIGN_COUNT: usize = 11;
/// The range a design chart over `p` starts with (m or rad): about the
/// FUM robot's value (a = 181 mm, legs 120° apart, a 0.4 m stroke), where
/// every design is a robot.
pub fn design_range(p: DesignParameter) -> [f64; 2] {
    use std::f64::consts::PI;
    match p {
        DesignParameter::BaseRadius => [0.12, 0.26],
        DesignParameter::ToolLength => [0.0, 0.1],
        DesignParameter::LegAngle(i) | DesignParameter::BranchAngle(i) => {
            let at = 2.0 * PI / 3.0 * i as f64;
            [at - 0.3, at + 0.3]
        }
        DesignParameter::StrokeMax => [0.25, 0.5],
        DesignParameter::MaxTilt => [0.3, 1.2],
    }
}
/// Largest number of threads a design chart asks for.
pub const MAX_THREADS: usize = 256;
/// Most workers a client (the page) should share one computation among — a
/// map's sweep parts or a design chart's rows (`describe.limits.maxWorkers`):
/// each worker holds its own copy of the wasm module, so more than this
/// costs memory for little speed.
pub const MAX_WORKERS: usize = 8;
/// Threads a design chart runs on when a request gives none: every core
/// the machine reports (1 in wasm).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}
/// Largest number of workspace cells a design chart sweeps in all
/// (designs × cells per design): 10⁸, about a minute natively.
pub const MAX_DESIGN_CELLS: usize = 100_000_000;
/// Range of a pose spec's half-widths, m or rad: a picometre (or 10⁻¹²
/// rad) keeps s* and the boxes built from it well above underflow.
pub const HALF_WIDTH_RANGE: [f64; 2] = [1e-12, MAX_TOLERANCE];
/// An actuator weight w_j of a guaranteed box s·w (specification and sweep)
/// when a request gives none: equal weights, so s* is the accuracy every
/// actuator needs, m.
pub const DEFAULT_WEIGHT: f64 = 1.0;
/// Range of the actuator weights (relative sizes).
pub const WEIGHT_RANGE: [f64; 2] = [1e-6, 1e6];
/// Whether a specification runs the exact check when a request does not say.
pub const DEFAULT_EXACT: bool = true;
/// `exact.holds` allows the exact worst case to exceed a half-width by
/// this fraction of it ([`within_spec`]): far below any physical meaning,
/// so that a component linear in δq does not fail its own guaranteed
/// bound by rounding.
pub const HOLDS_RELATIVE_SLACK: f64 = 1e-6;
/// …and by this much, m or rad ([`within_spec`]): the exact error is the
/// difference of two solved poses (coordinates of about 0.1 m, angles up
/// to about 1 rad), which rounding leaves uncertain by some 10⁻¹⁷ to
/// 10⁻¹⁶, so at the smallest half-widths (10⁻¹²) a relative slack alone
/// failed every component by noise. It does not cover a solve's own
/// convergence: a built machine (a budget's vertex checks) is solved by
/// Newton to a loop residual of 10⁻¹³ m, so its exact checks resolve
/// errors no finer than that, whatever the spec.
pub const HOLDS_ABSOLUTE_SLACK: f64 = 1e-15;

/// Whether an exact error `worst` is within the half-width `t`, to
/// [`HOLDS_RELATIVE_SLACK`] of it and [`HOLDS_ABSOLUTE_SLACK`]: the one
/// home of `holds` in the exact checks (a specification's worst case, a
/// budget's vertex checks).
pub fn within_spec(worst: f64, t: f64) -> bool {
    worst <= t * (1.0 + HOLDS_RELATIVE_SLACK) + HOLDS_ABSOLUTE_SLACK
}
/// Above this exact/linear ratio of a box's worst error the first-order
/// bound is flagged unreliable (issue 10).
pub const FIRST_ORDER_RATIO_LIMIT: f64 = 1.05;
/// How many cells next to an IKS or the workspace boundary (a fold) a
/// sweep checks exactly, at most, spread evenly over them.
pub const EXACT_CHECK_CELLS: usize = 16;
/// The Monte-Carlo distribution when a request names none.
pub const DEFAULT_DISTRIBUTION: Distribution = Distribution::Uniform;
/// Monte-Carlo samples when a request gives none.
pub const DEFAULT_MONTE_CARLO_SAMPLES: usize = 10_000;
/// Largest number of Monte-Carlo samples (each is one exact solve).
pub const MAX_MONTE_CARLO_SAMPLES: usize = 1_000_000;
/// Monte-Carlo seed when a request gives none.
pub const DEFAULT_SEED: u64 = 1;
/// Largest seed: 2⁵³ − 1, the largest integer a JavaScript number holds
/// exactly, so that the page echoes every seed it sends.
pub const MAX_SEED: u64 = (1 << 53) - 1;
/// Monte-Carlo histogram bins when a request gives none (odd: a bin
/// centred on zero).
pub const DEFAULT_BINS: usize = 41;
/// Monte-Carlo samples of a sweep's budget check at its binding cell
/// (every source drawn, each sample one exact solve of the built machine).
pub const BUDGET_SWEEP_MONTE_CARLO_SAMPLES: usize = 2_000;
/// Largest number of histogram bins.
pub const MAX_BINS: usize = 1000;

// Physical ranges. Far beyond any 3-PSP robot, they keep every product the
// api forms of them (volumes, rates squared, forces) finite, so a response
// never holds ∞ or NaN from an absurd but finite input.

/// Largest |length| a request may give, m: length inputs, path centres,
/// radii and pitches, sweep axes, actuator coordinates, initial poses.
pub const MAX_LENGTH: f64 = 1e3;
/// Largest error bound in `actuatorTolerance` and `poseTolerance`, m or rad.
pub const MAX_TOLERANCE: f64 = 1.0;
/// Largest |input rate| in `inputRates`, m/s or rad/s.
pub const MAX_RATE: f64 = 1e3;
/// Largest |input acceleration| in `inputAccelerations`, m/s² or rad/s².
pub const MAX_ACCELERATION: f64 = 1e6;
/// Largest |wrench component|, N or N·m.
pub const MAX_WRENCH: f64 = 1e9;
/// Range of a trajectory's duration, of its sample times' magnitudes, and
/// (lower end) of the step between two given samples, s.
pub const TIME_RANGE: [f64; 2] = [1e-6, 1e6];
/// Most turns of a circle or helix.
pub const MAX_TURNS: f64 = 1e3;

/// The input a sweep holds fixed when a request names none: z, the height
/// of the workspace plane; `None` when z is not an input (the request must
/// then say).
pub fn default_fixed_index(mode: Mode) -> Option<usize> {
    mode.position(PoseVar::Z)
}
