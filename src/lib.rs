//! psp3 — kinematics, Jacobians, singularities and kinematic sensitivity of
//! the 3-PSP parallel robot (Rezaei & Akbarzadeh, Mechanism and Machine
//! Theory 86, 2015).
//!
//! Three rings, dependencies pointing inward: the numerical core
//! [`model`] (nalgebra, no serde, no I/O), the [`api`] (JSON request and
//! response types, validation, the one entry point [`run`]), and the faces
//! (the `psp3` CLI, the wasm bindings, plotting).
//!
//! Units and frames, stated once: SI (m, rad, s) everywhere in the core and
//! in JSON; {B} is the base frame with z_B along the actuators, {T} the
//! moving star (MS); pose = tool tip P in {B} and R = Rz(γ)Ry(β)Rx(α);
//! twists are (vx, vy, vz, ωx, ωy, ωz) of P and of the MS, in {B}.
//!
//! ```
//! let response = psp3::run_json(r#"{"task": {"analysis": {"mode": ["z", "alpha", "beta"], "inputs": [0.2, 0, 0]}}}"#).unwrap();
//! assert!(response.contains("\"jdjm\""));
//! ```

pub mod api;
pub mod model;
mod plot;
#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use api::{run, run_json, ApiError};
pub use plot::{
    design_cell, draw_bars, draw_budget_bars, draw_categorical_heatmap, draw_design_chart, draw_heatmap,
    draw_histogram, draw_robot, draw_series, field_value, Bar, BarsData, BarsFrame, BarsKind, BarsOptions, BlitHook,
    BudgetBarsData, BudgetBarsOptions, CanvasText, CategoricalField, CategoricalOptions, CellReadout, ColourRange,
    DesignCell, DesignChartOptions, DisplayUnits, HeatmapData, HeatmapField, HeatmapOptions, HistogramBins,
    HistogramComponent, HistogramData, HistogramExact, HistogramFrame, HistogramGuaranteed, HistogramMonteCarlo,
    HistogramOptions, HistogramSpec, Marks, PlotBackend, PlotError, PlotFrame, RobotData, RobotView, SeriesData,
    SeriesOptions, SeriesQuantity, ValueRange, BAR_RGB, CATEGORY_RGB, DIRECT_SINGULAR_RGB, EXTREME_RGB, FAIL_RGB,
    LINEAR_RGB, NO_VALUE_RGB, PASS_RGB, POSE_RGB, SINGULAR_RGB, SPEC_RGB, STATISTICAL_RGB, THRESHOLD_RGB, TOTAL_RGB,
    UNREACHABLE_RGB,
};
