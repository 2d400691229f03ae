//! The api ring: JSON request/response types, validation, and the one entry
//! point [`run()`]. Only this module (and the faces above it) knows serde.

mod analysis_response;
mod budget_response;
pub mod defaults;
mod describe;
mod design_response;
mod error;
mod finite;
mod finite_json;
mod json_objects;
mod json_path;
mod packed;
mod request;
mod response;
mod run;
mod spec_response;
mod task;
pub mod units;
mod validate;

/// The kinematics [`run_sweep_packed`] keeps for a sweep that differs from
/// a kept one only in its tolerances (the core's).
pub use crate::model::SweepCache;
pub use budget_response::*;
pub use defaults::{MAX_GRID, MAX_SAMPLES};
#[cfg(target_arch = "wasm32")]
pub(crate) use describe::field_info;
pub use describe::{
    BranchesInfo, DefaultsInfo, DescribeResult, FieldInfo, FieldUnit, LimitsInfo, ModeFixedIndex, StatusInfo, Units,
    VariableInfo,
};
pub use design_response::*;
pub use error::ApiError;
#[cfg(target_arch = "wasm32")]
pub(crate) use finite_json::to_json_with_nulls;
pub use json_objects::Objects;
pub use json_path::{from_json, JsonError};
pub use packed::{check_lengths as check_packed_lengths, packed_fields, PackedSweep, PACKED_FIELDS};
pub use request::*;
pub use response::*;
pub use run::{
    run, run_json, run_json_with_progress, run_sweep_assembled, run_sweep_packed, run_sweep_part, run_with_progress,
};
pub use spec_response::*;
pub use units::{UnitChoice, UnitInfo};
