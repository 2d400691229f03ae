//! The numerical core: pure nalgebra + std, no serde, no I/O.
//!
//! Units: metres, radians, seconds. Frames: {B} the base (z_B along the
//! actuators), {T} the moving star. Twist order (vx, vy, vz, ωx, ωy, ωz),
//! velocity of the tool tip P and angular velocity of the MS, in {B}.
//!
//! The modules are private; their contract is re-exported here, flat. They
//! are layered, each importing only from the ones listed before it
//! (checked by `tests/architecture.rs`):
//!
//! parallel → branch → error → pose → parts → geometry → closure → limits → numeric → mode →
//! closed_form → solver → continuation → route → jacobian → fast → fold →
//! inverse → classify → motion → singularity → status → sensitivity → tolerance →
//! budget → exact → workspace → design → trajectory.

mod branch;
mod budget;
mod classify;
mod closed_form;
mod closure;
mod continuation;
mod design;
mod error;
mod exact;
mod fast;
mod fold;
mod geometry;
mod inverse;
mod jacobian;
mod limits;
mod mode;
mod motion;
mod numeric;
mod parallel;
mod parts;
mod pose;
mod route;
mod sensitivity;
mod singularity;
mod solver;
mod status;
mod tolerance;
mod trajectory;
mod workspace;

pub use branch::{Branch, BRANCH_NAMES, OTHER_PREFIX};
pub use budget::{
    error_jacobian, source_jacobian, source_jacobian_at, statistical_bound, Budget, BudgetCell, Matrix6x39, Matrix6x42,
    PoseBudget, Synthesis,
};
pub use classify::{classify, classify_all, generic_configuration, system_rank, ModeClass};
pub use closed_form::{
    centre_xy as parasitic_centre_xy, configuration as closed_form_configuration, gamma as parasitic_gamma, small_tilt,
    tip_xy,
};
pub use closure::{
    acceleration_bias as loop_acceleration_bias, block as loop_block, complement, jacobian as loop_jacobian,
    leg_parameter_jacobian, parameter_jacobian, residual as loop_residual, residual_norm, ClosureJacobian,
    Configuration, Coord, Coords,
};
pub use design::{design_chart, global_conditioning_index, DesignAxis, DesignIndices, DesignParameter, DesignRow};
pub use error::Error;
pub use exact::{
    exact_error, exact_worst, first_order_ratio, linear_map, monte_carlo, monte_carlo_sources, ComponentStats,
    Distribution, ExactWorst, Histogram, MonteCarlo, MonteCarloOptions, NORMAL_SIGMAS_PER_TOLERANCE,
    QUANTILES_PER_MILLE,
};
pub use geometry::{Geometry, BASE_RADIUS_RANGE, FUM_A, FUM_LEG_ANGLES, MAX_ANGLE, MAX_DEVIATION};
pub use inverse::{flat_pose, forward, solve_all, solve_branch, solve_near, Solution};
pub use jacobian::{
    actuator_forces, homogeneous_mode_matrix, jac_jms_jc, jdjm, jfijm, mode_matrix, mode_row_names, mode_rows,
    pose_jacobian, Jacobians, LegVectors, Matrix3x6, Matrix6x3, Matrix9, Matrix9x3,
};
pub use limits::{first_violation, tilt, violations, LimitKind, Limits, Violation};
pub use mode::Mode;
pub use motion::{
    coordinate_accelerations, coordinate_rates, direct_acceleration, direct_velocity, twist_dot_from_accelerations,
    twist_from_rates,
};
pub use numeric::{
    condition, condition3, is_singular, rank, Conditioning, DEFAULT_TOLERANCE, ILL_CONDITIONED, NEAR_FACTOR,
};
pub use parts::{
    group_sources, source_group, source_leg, Deviations, Group, SourceVector, ACTUATOR_DIRECTION, BASE_POINT,
    BRANCH_DIRECTION, BRANCH_OFFSET, GROUPS, JOINT_OFFSET, PARAMETER_COUNT, PER_LEG, SOURCE_COUNT, TOOL,
};
pub use pose::{euler_rate_matrix, euler_rate_matrix_dot, rotation, rotation_from, Pose, PoseVar, RotationJet, Trig};
pub use route::{continued_branches, default_branch, route, Route};
pub use sensitivity::{
    box_max, box_vertices, box_volume, direct_sensitivity, inverse_sensitivity, planar_norm, vertex, DirectSensitivity,
    InverseSensitivity,
};
pub use singularity::{SingularSet, SingularityReport};
pub use solver::{solve, Solved, MAX_ITERATIONS, RESIDUAL_TOLERANCE};
pub use status::PoseStatus;
pub use tolerance::{
    fit_scale, fit_scale_capped, inscribed, zonotope_extent, Guarantee, Inscribed, PoseSpec, Stack,
    STATISTICAL_COVERAGE, UNIFORM_SIGMA_PER_TOLERANCE,
};
pub use trajectory::{sample_path, solve_path, InputPath, PathSample, TimeLaw, TrajectoryPoint};
pub use workspace::{
    assemble, evaluate, evaluate_config, metrics, sweep, sweep_cached, sweep_part, sweep_with_progress, Axis,
    CellMetrics, CellSpec, CellStatus, Extreme, Objective, Plane, Refined, Refinement, Sweep, SweepBudget, SweepCache,
    SweepPart, MAX_CELLS,
};

/// The closed-form route's building blocks, for benchmarks and tests that
/// time or check them on their own. Not part of the contract: it may change
/// with the fast path.
#[doc(hidden)]
pub mod internals {
    pub use super::fast::{forward_near, kernel, solve_tilt, xyz_tilt, Kernel, STEP_TOLERANCE};
    pub use super::fold::FoldTable;
}
