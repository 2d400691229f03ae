//! The api's defaults and limits: the one home of every value a request
//! may omit and every size bound it is held to. The page reads them through
//! the `describe` task; nothing else re-types them.

use crate::model::{Mode, PoseVar};

/// Relative tolerance for ranks and singularity flags when a request gives
/// none.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;
/// The paper's actuator error bound δq_i, m (Section 8).
pub const DEFAULT_ACTUATOR_TOLERANCE: f64 = 1e-3;
/// The paper's pose error bound per input, m or rad (Section 8).
pub const DEFAULT_POSE_TOLERANCE: f64 = 1e-5;
/// Actuator weight w_j of a guaranteed box s·w when a request gives none
/// (equal weights: s* is then the required accuracy of every actuator, m).
pub const DEFAULT_WEIGHT: f64 = 1.0;
/// Largest ratio of the largest actuator weight to the smallest.
pub const MAX_WEIGHT_RATIO: f64 = 1e6;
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
