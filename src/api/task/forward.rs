//! The `forward` task: forward kinematics q → pose.

use super::super::defaults::MAX_LENGTH;
use super::super::error::ApiError;
use super::super::request::ForwardTask;
use super::super::response::ForwardResult;
use super::super::validate;
use super::{configuration_out, echo};
use crate::model::{forward, Geometry, Limits, Pose, PoseVar};

const F: &str = "task.forward";

/// A validated forward-kinematics request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Forward {
    /// Actuator coordinates, m.
    q: [f64; 3],
    /// Where Newton starts (`None`: the flat pose at equal q).
    start: Option<Pose>,
}

impl TryFrom<&ForwardTask> for Forward {
    type Error = ApiError;

    /// `q` within ±[`MAX_LENGTH`]; each entry of `initialPose` a value of
    /// its pose variable (`validate::pose_value`).
    fn try_from(t: &ForwardTask) -> Result<Forward, ApiError> {
        let q = validate::bounded_all(&format!("{F}.q"), &t.q, MAX_LENGTH, [validate::Unit::LENGTH; 3])?;
        let start = match &t.initial_pose {
            Some(p) => {
                for (k, var) in PoseVar::ALL.into_iter().enumerate() {
                    validate::pose_value(&format!("{F}.initialPose[{k}]"), var, p[k])?;
                }
                Some(Pose::from_array(*p))
            }
            None => None,
        };
        Ok(Forward { q, start })
    }
}

impl Forward {
    /// Solves for the pose.
    ///
    /// # Errors
    /// `task.forward.q` when Newton finds no pose for these actuators.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits) -> Result<ForwardResult, ApiError> {
        let s = forward(g, self.q, self.start).map_err(|e| ApiError::new(format!("{F}.q"), e.to_string()))?;
        Ok(ForwardResult { robot: echo(g, l), configuration: configuration_out(g, l, &s) })
    }
}
