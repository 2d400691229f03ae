//! The numerical core: pure nalgebra + std, no serde, no I/O.
//!
//! Units: metres, radians, seconds. Frames: {B} the base (z_B along the
//! actuators), {T} the moving star. Twist order (vx, vy, vz, ωx, ωy, ωz),
//! velocity of the tool tip P and angular velocity of the MS, in {B}.

mod branch;
pub mod closed_form;
pub mod closure;
mod error;
pub mod fast;
pub mod geometry;
pub mod inverse;
pub mod jacobian;
pub mod mode;
pub mod motion;
pub mod pose;
pub mod sensitivity;
pub mod singularity;
pub mod solver;
pub mod trajectory;
pub mod workspace;

pub use closure::{Configuration, Coord, Coords};
pub use error::Error;
pub use geometry::{Geometry, Limits};
pub use jacobian::Jacobians;
pub use mode::Mode;
pub use pose::{Pose, PoseVar};

// SHIM: the flat surface the api codes against (the lead's refactor makes
// the submodules private and re-exports every item flat).
pub use branch::Branch;
pub use closure::residual_norm;
pub use geometry::{FUM_A, FUM_LEG_ANGLES};
pub use inverse::{default_branch, forward, solve_all, solve_branch, Solution};
pub use jacobian::{actuator_forces, mode_matrix, mode_row_names, LegVectors};
pub use mode::{classify_all, ModeClass};
pub use motion::{coordinate_accelerations, coordinate_rates, twist_dot_from_accelerations, twist_from_rates};
pub use sensitivity::{direct as direct_sensitivity, inverse as inverse_sensitivity};
pub use singularity::SingularityReport;
pub use trajectory::{sample as sample_path, solve as solve_trajectory, Path, PathSample, Timing, TrajectoryPoint};
pub use workspace::{sweep_with_progress, violations, Axis, CellSpec, CellStatus, Extreme, Plane, Sweep};
