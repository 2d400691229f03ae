//! The api's error: which field, and what is wrong with it.

use serde::{Deserialize, Serialize};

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
}

impl ApiError {
    /// An error on `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> ApiError {
        ApiError { field: field.into(), message: message.into() }
    }

    /// The JSON error object `{"error": {"field": …, "message": …}}`.
    pub fn to_json(&self) -> String {
        serde_json::json!({ "error": self }).to_string()
    }

    /// A core error, attributed to `field` (or to the geometry field it names).
    pub(crate) fn from_core(field: &str, e: Error) -> ApiError {
        match e {
            Error::InvalidGeometry { field: f, reason } => {
                let path = match f {
                    "stroke" | "branchLength" | "maxTilt" => format!("limits.{f}"),
                    _ => format!("geometry.{f}"),
                };
                ApiError::new(path, reason)
            }
            Error::InvalidGrid { axis, reason } => ApiError::new(format!("{field}.{axis}"), reason),
            other => ApiError::new(field, other.to_string()),
        }
    }
}
