//! The `modes` task: the classification of all 20 operational modes.

use super::super::error::ApiError;
use super::super::response::{ModeInfo, ModesResult};
use super::super::validate;
use super::{echo, mode_names};
use crate::model::{Geometry, Limits};

/// Classifies every mode of `g` (Table 1).
///
/// # Errors
/// `geometry` when the generic pose of the classification cannot be found.
pub(crate) fn run(g: &Geometry, l: &Limits) -> Result<ModesResult, ApiError> {
    let modes = validate::mode_classes(g)?
        .into_iter()
        .map(|c| ModeInfo {
            variables: mode_names(c.mode),
            name: c.mode.name(),
            feasible: c.feasible,
            rank: c.rank,
            reason: c.reason,
        })
        .collect();
    Ok(ModesResult { robot: echo(g, l), modes })
}
