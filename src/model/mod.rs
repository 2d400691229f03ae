//! The numerical core: pure nalgebra + std, no serde, no I/O.
//!
//! Units: metres, radians, seconds. Frames: {B} the base (z_B along the
//! actuators), {T} the moving star. Twist order (vx, vy, vz, ωx, ωy, ωz),
//! velocity of the tool tip P and angular velocity of the MS, in {B}.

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
