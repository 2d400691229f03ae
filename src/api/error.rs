//! The api's error: which field, and what is wrong with it.

use serde::{Deserialize, Serialize};

use super::units::Quantity;
use crate::model::Error;

/// A request that cannot be answered: the JSON path of the field at fault
/// (e.g. `task.analysis.inputs[1]`, or `task` for the computation as a
/// whole) and a message saying what was wrong and what is allowed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "camelCase")]
#[error("{field}: {message}")]
pub struct ApiError {
    /// JSON path of the offending field.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// For a number out of its range: the number and the range, in SI
    /// units, with their kind, so that a client can phrase the error in
    /// its own display units. Absent for other errors.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<Bound>,
}

/// A number out of its range, as numbers (SI units, kind `unit`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Bound {
    /// The value given.
    pub value: f64,
    /// The smallest allowed value (`null`: none).
    pub min: Option<f64>,
    /// The largest allowed value (`null`: none).
    pub max: Option<f64>,
    /// Whether `min` itself is allowed (`false`: the value must be above it).
    pub min_inclusive: bool,
    /// Whether `max` itself is allowed (`false`: the value must be below it).
    pub max_inclusive: bool,
    /// The kind of the numbers: a key of `describe.units` (`length`,
    /// `angle`, `force`, `moment`), optionally per second (`length/s`,
    /// `angle/s²`), or `time` (s) or `plain` (no unit).
    pub unit: String,
}

impl ApiError {
    /// An error on `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> ApiError {
        ApiError { field: field.into(), message: message.into(), bound: None }
    }

    /// An error on `field` for a number out of its range `bound`.
    pub fn out_of_range(field: impl Into<String>, message: impl Into<String>, bound: Bound) -> ApiError {
        ApiError { bound: bound.value.is_finite().then_some(bound), ..ApiError::new(field, message) }
    }

    /// The JSON error object `{"error": {"field": …, "message": …}}`.
    pub fn to_json(&self) -> String {
        serde_json::json!({ "error": self }).to_string()
    }

    /// A core error on the request part at `field`: a parameter error
    /// names its parameter below `field` (`geometry.a`, `limits.stroke`),
    /// a grid error its axis (`task.sweep.u`); any other error is on
    /// `field` itself.
    pub(crate) fn from_core(field: &str, e: Error) -> ApiError {
        match e {
            Error::InvalidGeometry { field: name, reason } => ApiError::new(format!("{field}.{name}"), reason),
            Error::OutOfRange { field: name, value, range, open, angle, reason } => {
                let end = |x: f64| x.is_finite().then_some(x);
                let bound = Bound {
                    value,
                    min: end(range[0]),
                    max: end(range[1]),
                    min_inclusive: !open[0],
                    max_inclusive: !open[1],
                    unit: Quantity::angle_or_length(angle).name().to_owned(),
                };
                ApiError::out_of_range(format!("{field}.{name}"), reason, bound)
            }
            Error::InvalidGrid { axis, reason } => ApiError::new(format!("{field}.{axis}"), reason),
            Error::InvalidSpec { component: "any", reason } => ApiError::new(field, reason),
            Error::InvalidSpec { component, reason } => ApiError::new(format!("{field}.{component}"), reason),
            other => ApiError::new(field, other.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn core_errors_map_by_variant() {
        let grid = Error::InvalidGrid { axis: "v", reason: "too many cells".into() };
        assert_eq!(ApiError::from_core("task.sweep", grid), ApiError::new("task.sweep.v", "too many cells"));
        let param = Error::InvalidGeometry { field: "stroke", reason: "q_min < q_max".into() };
        assert_eq!(ApiError::from_core("limits", param).field, "limits.stroke");
        let spec = Error::InvalidSpec { component: "beta", reason: "must be positive".into() };
        assert_eq!(ApiError::from_core("task.sweep.poseSpec", spec).field, "task.sweep.poseSpec.beta");
        let none = Error::InvalidSpec { component: "any", reason: "constrain one".into() };
        assert_eq!(ApiError::from_core("task.sweep.poseSpec", none).field, "task.sweep.poseSpec");
        let other = Error::NotConverged { iterations: 60, residual: 1e-3 };
        let e = ApiError::from_core("task.forward.q", other.clone());
        assert_eq!((e.field.as_str(), e.message), ("task.forward.q", other.to_string()));
    }
}
