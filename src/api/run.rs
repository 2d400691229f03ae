//! The entry points: a request in, a validated task run, a response out
//! that holds no NaN or ∞. Each task lives in its own module (`task/`).

use super::error::ApiError;
use super::finite_json::Refused;
use super::packed::PackedSweep;
use super::request::{Request, Task};
use super::response::{Response, SweepMeta};
use super::task::analysis::Analysis;
use super::task::budget::BudgetAtPose;
use super::task::design::Design;
use super::task::forward::Forward;
use super::task::modes;
use super::task::specification::Specification;
use super::task::sweep::Sweep;
use super::task::trajectory::Trajectory;
use super::validate;
use crate::model::{Geometry, Limits, SweepCache};

/// Answers a request.
///
/// # Errors
/// An [`ApiError`] naming the field at fault when the request is invalid or
/// the computation has no answer (e.g. an unreachable pose).
pub fn run(request: &Request) -> Result<Response, ApiError> {
    run_with_progress(request, &mut |_| {})
}

/// [`run`], reporting the fraction done (0 to 1) of a sweep after each grid
/// row through `progress` (other tasks do not call it).
///
/// # Errors
/// As [`run`].
pub fn run_with_progress(request: &Request, progress: &mut dyn FnMut(f64)) -> Result<Response, ApiError> {
    all_finite(answer(request, progress)?)
}

/// Answers a sweep request straight into flat arrays ([`PackedSweep`]), as
/// a page's worker hands them to JavaScript: the same sweep as [`run`]
/// without building a `null`-able array per field. Progress as in
/// [`run_with_progress`].
///
/// With a `cache`, a sweep on one thread without a budget keeps its
/// kinematics there, and a later request that differs from a kept one only
/// in what enters after the cells' kinematics (the tolerances, the pose
/// spec's values, the actuator weights, `refineExtremes`, `exactChecks`,
/// `requireReachable`) is answered from them ([`SweepCache`]): the same
/// answer bit for bit, without solving the cells again.
///
/// # Errors
/// As [`run`]; `task` when the request is not a sweep.
pub fn run_sweep_packed(
    request: &Request,
    progress: &mut dyn FnMut(f64),
    cache: Option<&mut SweepCache>,
) -> Result<PackedSweep, ApiError> {
    let (sweep, g, l) = sweep_request(request)?;
    sweep.run_packed(&g, &l, None, progress, cache, meta_finite)
}

/// Part `index` of `of` of a sweep request's cells, as plain numbers: what
/// one worker of a pool computes for [`run_sweep_assembled`] (every
/// `of`-th block of 8 rows from block `index`).
///
/// # Errors
/// As [`run`]; `task` when the request is not a sweep; `part` unless
/// `index < of`.
pub fn run_sweep_part(request: &Request, index: usize, of: usize) -> Result<Vec<f64>, ApiError> {
    let (sweep, g, l) = sweep_request(request)?;
    sweep.part(&g, &l, index, of)
}

/// [`run_sweep_packed`] with the cells assembled from `parts` (each from
/// [`run_sweep_part`] on the same request, all of them, in any order): the
/// same answer bit for bit. Progress is the fraction of rows recorded.
///
/// # Errors
/// As [`run_sweep_packed`]; `parts[k]` when a part is not one of this
/// sweep's, `parts` when a block is missing or given twice.
pub fn run_sweep_assembled(
    request: &Request,
    parts: &[Vec<f64>],
    progress: &mut dyn FnMut(f64),
) -> Result<PackedSweep, ApiError> {
    let (sweep, g, l) = sweep_request(request)?;
    sweep.run_packed(&g, &l, Some(parts), progress, None, meta_finite)
}

/// The validated sweep of a sweep request, with its robot.
///
/// # Errors
/// `task` when the request is not a sweep; else as [`run`].
fn sweep_request(request: &Request) -> Result<(Sweep, Geometry, Limits), ApiError> {
    let Task::Sweep(t) = &request.task else {
        return Err(ApiError::new("task", "packed answers and sweep parts are for sweep requests only"));
    };
    let g = validate::geometry(&request.geometry)?;
    let l = validate::limits(&request.limits)?;
    Ok((Sweep::validate(t, &g)?, g, l))
}

/// Parses a JSON request, answers it, and serialises the response.
///
/// # Errors
/// An [`ApiError`] whose `field` is the JSON path of a malformed value
/// (e.g. `task.analysis.inputs[1]`), or the error of [`run`].
pub fn run_json(request: &str) -> Result<String, ApiError> {
    run_json_with_progress(request, &mut |_| {})
}

/// [`run_json`] with the progress reports of [`run_with_progress`].
///
/// # Errors
/// As [`run_json`].
pub fn run_json_with_progress(request: &str, progress: &mut dyn FnMut(f64)) -> Result<String, ApiError> {
    let req: Request = super::from_json(request)
        .map_err(|e| ApiError::new(if e.path.is_empty() { "request".into() } else { e.path }, e.message))?;
    // The guard of `run_with_progress`, applied while writing the text.
    super::finite_json::to_json(&answer(&req, progress)?).map_err(|e| match e {
        Refused::NonFinite(path) => non_finite(&path),
        Refused::Json(e) => ApiError::new("response", e.to_string()),
    })
}

/// Validates the robot, then dispatches to the task's module.
fn answer(request: &Request, progress: &mut dyn FnMut(f64)) -> Result<Response, ApiError> {
    let g = validate::geometry(&request.geometry)?;
    let l = validate::limits(&request.limits)?;
    Ok(match &request.task {
        Task::Modes {} => Response::Modes(modes::run(&g, &l)?),
        Task::Describe {} => Response::Describe(Box::new(super::describe::describe())),
        Task::Analysis(t) => Response::Analysis(Box::new(Analysis::validate(t, &g)?.run(&g, &l)?)),
        Task::Forward(t) => Response::Forward(Forward::try_from(t)?.run(&g, &l)?),
        Task::Trajectory(t) => Response::Trajectory(Box::new(Trajectory::validate(t, &g)?.run(&g, &l))),
        Task::Sweep(t) => Response::Sweep(Box::new(Sweep::validate(t, &g)?.run(&g, &l, progress)?)),
        Task::Specification(t) => Response::Specification(Box::new(Specification::validate(t, &g)?.run(&g, &l)?)),
        Task::Budget(t) => Response::Budget(Box::new(BudgetAtPose::validate(t, &g)?.run(&g, &l)?)),
        Task::Design(t) => Response::Design(Box::new(Design::validate(t, &g)?.run(&g, &l, progress))),
    })
}

/// serde_json would print NaN or ∞ as `null`, silently: refuse instead.
/// Validation bounds every input so that this never fires; when it does,
/// it is a bug, and the fuzzer (`tests/fuzz.rs`) fails on it.
fn all_finite<T: serde::Serialize>(response: T) -> Result<T, ApiError> {
    match super::finite::first_non_finite(&response) {
        None => Ok(response),
        Some(path) => Err(non_finite(&path)),
    }
}

/// [`all_finite`] for a packed sweep's meta, by [`to_json`]'s guard (its
/// text dropped; the meta's per-cell arrays are empty, so it is short):
/// the wasm face writes the meta by that serializer too, so the module
/// holds one `Serialize` instance of it, not a second one for the guard
/// (BENCHMARKS.md, "Shipped size").
///
/// [`to_json`]: super::finite_json::to_json
fn meta_finite(meta: SweepMeta) -> Result<SweepMeta, ApiError> {
    match super::finite_json::to_json(&meta) {
        Ok(_) => Ok(meta),
        Err(Refused::NonFinite(path)) => Err(non_finite(&path)),
        Err(Refused::Json(e)) => Err(ApiError::new("response", e.to_string())),
    }
}

/// The error of a non-finite number at `path` in the response.
fn non_finite(path: &str) -> ApiError {
    ApiError::new(
        "task",
        format!("the result holds a non-finite number at response{path}; this is a bug, please report the request"),
    )
}
