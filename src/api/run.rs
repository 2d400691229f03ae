//! The one entry point: a validated request in, a response out.

use nalgebra::{SMatrix, Vector3, Vector6};

use super::defaults::*;
use super::error::ApiError;
use super::packed::PackedSweep;
use super::request::*;
use super::response::*;
use super::validate;
use crate::model::{
    self as core, actuator_forces, classify_all, coordinate_accelerations, coordinate_rates, direct_sensitivity,
    forward, inverse_sensitivity, mode_matrix, mode_row_names, residual_norm, solve_all, twist_dot_from_accelerations,
    twist_from_rates, CellSpec, Configuration, Geometry, Jacobians, LegVectors, Limits, Plane, SingularityReport,
    Solution,
};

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

/// serde_json would print NaN or ∞ as `null`, silently: refuse instead.
fn all_finite<T: serde::Serialize>(response: T) -> Result<T, ApiError> {
    match super::finite::first_non_finite(&response) {
        None => Ok(response),
        Some(path) => Err(ApiError::new(
            "task",
            format!("the result holds a non-finite number at response{path}; this is a bug, please report the request"),
        )),
    }
}

/// Answers a sweep request straight into flat arrays ([`PackedSweep`]), as
/// a page's worker hands them to JavaScript: the same sweep as [`run`]
/// without building a `null`-able array per field. Progress as in
/// [`run_with_progress`].
///
/// # Errors
/// As [`run`]; `task` when the request is not a sweep.
pub fn run_sweep_packed(request: &Request, progress: &mut dyn FnMut(f64)) -> Result<PackedSweep, ApiError> {
    let Task::Sweep(t) = &request.task else {
        return Err(ApiError::new("task", "a packed answer is for sweep requests only"));
    };
    let g = validate::geometry(&request.geometry)?;
    let limits = validate::limits(&request.limits)?;
    let (meta, s) = sweep_parts(&g, &limits, echo(&g, &limits), t, progress)?;
    Ok(PackedSweep::from_core(all_finite(meta)?, &s))
}

fn answer(request: &Request, progress: &mut dyn FnMut(f64)) -> Result<Response, ApiError> {
    let g = validate::geometry(&request.geometry)?;
    let limits = validate::limits(&request.limits)?;
    let robot = echo(&g, &limits);
    match &request.task {
        Task::Modes {} => modes(&g, robot),
        Task::Analysis(t) => analysis(&g, &limits, robot, t).map(|r| Response::Analysis(Box::new(r))),
        Task::Forward(t) => forward_task(&g, &limits, robot, t),
        Task::Trajectory(t) => trajectory_task(&g, &limits, robot, t),
        Task::Sweep(t) => sweep_task(&g, &limits, robot, t, progress),
        Task::Describe {} => Ok(Response::Describe(Box::new(super::describe::describe()))),
    }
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
    let resp = run_with_progress(&req, progress)?;
    serde_json::to_string(&resp).map_err(|e| ApiError::new("response", e.to_string()))
}

fn echo(g: &Geometry, l: &Limits) -> RobotEcho {
    RobotEcho {
        a: g.a(),
        leg_angles: g.leg_angles(),
        branch_angles: g.branch_angles(),
        h: g.h(),
        stroke: l.stroke(),
        branch_length: (l.branch_length()[0], l.branch_length()[1].is_finite().then_some(l.branch_length()[1])),
        max_tilt: l.max_tilt().is_finite().then_some(l.max_tilt()),
    }
}

fn modes(g: &Geometry, robot: RobotEcho) -> Result<Response, ApiError> {
    let classes = classify_all(g).map_err(|e| ApiError::new("geometry", e.to_string()))?;
    let modes = classes
        .into_iter()
        .map(|c| ModeInfo {
            variables: c.mode.vars().map(|v| v.name().to_string()),
            name: c.mode.name(),
            feasible: c.feasible,
            rank: c.rank,
            reason: c.reason,
        })
        .collect();
    Ok(Response::Modes(ModesResult { robot, modes }))
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R).map(|r| (0..C).map(|c| m[(r, c)]).collect()).collect()
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// `Some(x)` when finite: the response never holds NaN or infinity.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn configuration_out(g: &Geometry, l: &Limits, s: &Solution) -> ConfigurationOut {
    let c = &s.solved.config;
    let violations: Vec<Violation> = core::violations(l, c)
        .into_iter()
        .map(|v| Violation {
            limit: v.kind.name().into(),
            leg: v.leg + 1,
            value: v.value,
            min: finite(v.range[0]),
            max: finite(v.range[1]),
        })
        .collect();
    let p = c.pose.to_array();
    ConfigurationOut {
        branch: s.branch.name(),
        pose: PoseOut { x: p[0], y: p[1], z: p[2], alpha: p[3], beta: p[4], gamma: p[5] },
        q: arr3(&c.q),
        b: arr3(&c.b),
        residual: residual_norm(g, c),
        iterations: s.solved.iterations,
        in_workspace: violations.is_empty(),
        violations,
    }
}

fn points(g: &Geometry, c: &Configuration, lv: &LegVectors) -> RobotPointsOut {
    RobotPointsOut {
        base: [0, 1, 2].map(|i| arr3(&g.base_point(i))),
        spherical: [0, 1, 2].map(|i| arr3(&c.spherical(g, i))),
        centre: arr3(&c.centre(g)),
        tip: arr3(&c.pose.position),
        normal: arr3(&lv.m),
        branches: lv.bhat.map(|b| arr3(&b)),
    }
}

fn planar_pair(mode: core::Mode) -> [String; 2] {
    mode.planar_pair().map(|k| mode.vars()[k].name().to_string())
}

fn vertices(v: &[Vector3<f64>; 8]) -> Vec<[f64; 3]> {
    v.iter().map(arr3).collect()
}

fn analysis(g: &Geometry, l: &Limits, robot: RobotEcho, t: &AnalysisTask) -> Result<AnalysisResult, ApiError> {
    const F: &str = "task.analysis";
    let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
    validate::inputs(&format!("{F}.inputs"), mode, &t.inputs)?;
    let dq = validate::tolerance(&format!("{F}.actuatorTolerance"), t.actuator_tolerance, DEFAULT_ACTUATOR_TOLERANCE)?;
    let dx = validate::tolerance(&format!("{F}.poseTolerance"), t.pose_tolerance, DEFAULT_POSE_TOLERANCE)?;
    let tol = match t.rank_tolerance {
        None => DEFAULT_RANK_TOLERANCE,
        Some(x) if x.is_finite() && x > 0.0 && x < 1.0 => x,
        Some(x) => {
            return Err(ApiError::new(
                format!("{F}.rankTolerance"),
                format!("need a relative tolerance in (0, 1), got {x}"),
            ))
        }
    };
    if let Some(w) = &t.wrench {
        validate::finite(&format!("{F}.wrench"), w, "N, N·m")?;
    }
    if let Some(r) = &t.input_rates {
        validate::finite(&format!("{F}.inputRates"), r, "m/s, rad/s")?;
    }
    if let Some(a) = &t.input_accelerations {
        validate::finite(&format!("{F}.inputAccelerations"), a, "m/s², rad/s²")?;
        if t.input_rates.is_none() {
            return Err(ApiError::new(format!("{F}.inputRates"), "the acceleration analysis needs inputRates too"));
        }
    }
    let kind = t.mode_matrix.unwrap_or_default();
    let pose_rates = kind == ModeMatrixKind::PoseRates;

    let all = solve_all(g, mode, t.inputs).map_err(|e| ApiError::new(format!("{F}.inputs"), e.to_string()))?;
    let chosen = match validate::branch(&format!("{F}.branch"), t.branch.as_deref())? {
        None => 0,
        Some(b) => all.iter().position(|s| s.branch == b).ok_or_else(|| {
            let names: Vec<String> = all.iter().map(|s| s.branch.name()).collect();
            ApiError::new(
                format!("{F}.branch"),
                format!("no solution on branch `{b}` here; solutions found: {}", names.join(", ")),
            )
        })?,
    };
    let c = all[chosen].solved.config;
    let solutions: Vec<ConfigurationOut> = all.iter().map(|s| configuration_out(g, l, s)).collect();

    let lv = LegVectors::new(g, &c);
    let j = Jacobians::new(g, &c);
    let m = j.jdjm.as_ref().and_then(|jd| mode_matrix(jd, &c, mode, pose_rates));
    let other = j.jdjm.as_ref().and_then(|jd| mode_matrix(jd, &c, mode, !pose_rates));
    let report = SingularityReport::new(&j, m.as_ref(), tol);
    let m_inv = m.filter(|_| !report.mode_iks()).and_then(|m| m.try_inverse());
    let mut singular = Vec::new();
    for (flag, name) in [
        (report.inverse_kinematic(), "inverseKinematic"),
        (report.direct(), "direct"),
        (report.constraint(), "constraint"),
        (report.mode_iks(), "modeIks"),
    ] {
        if flag {
            singular.push(name.to_string());
        }
    }

    let direct = m.map(|m| {
        let d = direct_sensitivity(&m, &dq, mode);
        DirectSensitivityOut {
            actuator_tolerance: arr3(&dq),
            planar_pair: planar_pair(mode),
            max_error: arr3(&d.max_error),
            planar_norm: d.planar_norm,
            volume: d.volume,
            vertices: vertices(&d.vertices),
            ball_position: d.ball_position,
            ball_rotation: d.ball_rotation,
        }
    });
    let inv = m_inv.map(|mi| inverse_sensitivity(&mi, &dx, mode));
    let inverse = InverseSensitivityOut {
        pose_tolerance: arr3(&dx),
        bounded: inv.is_some(),
        max_actuator_error: inv.map(|s| arr3(&s.max_actuator_error)),
        volume: inv.map(|s| s.volume),
        vertices: inv.map(|s| vertices(&s.vertices)),
        ball_position: inv.and_then(|s| s.ball_position),
        ball_rotation: inv.and_then(|s| s.ball_rotation),
    };

    let statics = match (&t.wrench, &j.jdjm) {
        (Some(w), Some(jd)) => {
            Some(StaticsOut { wrench: *w, forces: arr3(&actuator_forces(jd, &Vector6::from_column_slice(w))) })
        }
        (Some(_), None) => {
            return Err(ApiError::new(format!("{F}.wrench"), "JDJM is undefined here (direct singularity)"))
        }
        _ => None,
    };
    let known = mode.known_coords();
    let rates = match &t.input_rates {
        Some(r) => Some(coordinate_rates(g, &c, known, *r).ok_or_else(|| {
            ApiError::new(
                format!("{F}.inputRates"),
                "the rates are undefined at an inverse-kinematics singularity of this mode",
            )
        })?),
        None => None,
    };
    let velocity = rates.as_ref().map(|r| VelocityOut {
        input_rates: t.input_rates.unwrap_or_default(),
        q_dot: [r[0], r[1], r[2]],
        twist: twist_from_rates(&c, r).into(),
        pose_rates: [r[3], r[4], r[5], r[6], r[7], r[8]],
        b_dot: [r[9], r[10], r[11]],
    });
    let acceleration = match (&t.input_accelerations, &rates) {
        (Some(a), Some(r)) => {
            let acc = coordinate_accelerations(g, &c, r, known, *a).ok_or_else(|| {
                ApiError::new(
                    format!("{F}.inputAccelerations"),
                    "undefined at an inverse-kinematics singularity of this mode",
                )
            })?;
            Some(AccelerationOut {
                input_accelerations: *a,
                q_ddot: [acc[0], acc[1], acc[2]],
                twist_dot: twist_dot_from_accelerations(&c, r, &acc).into(),
                pose_accelerations: [acc[3], acc[4], acc[5], acc[6], acc[7], acc[8]],
                b_ddot: [acc[9], acc[10], acc[11]],
            })
        }
        _ => None,
    };

    Ok(AnalysisResult {
        robot,
        mode: mode.vars().map(|v| v.name().to_string()),
        inputs: t.inputs,
        solutions,
        points: points(g, &c, &lv),
        chosen,
        jacobians: JacobiansOut {
            jac: rows(&j.jac),
            jms: rows(&j.jms),
            jijm: j.jijm.as_ref().map(rows),
            jc: rows(&j.jc),
            jfijm: j.jfijm.as_ref().map(rows),
            jdjm: j.jdjm.as_ref().map(rows),
            jac_overall: rows(&j.jac_overall),
            joijm: rows(&j.joijm),
            jodjm: j.jodjm.as_ref().map(rows),
            mode: ModeMatrixOut {
                kind,
                rows: mode_row_names(mode, pose_rates).map(String::from),
                matrix: m.as_ref().map(rows),
                inverse: m_inv.as_ref().map(rows),
                other: other.as_ref().map(rows),
            },
        },
        singularity: SingularityOut {
            rank_tolerance: tol,
            det_jac: report.det_jac,
            rank_jms: report.rank_jms,
            rank_jc: report.rank_jc,
            det_jfijm: report.det_jfijm,
            cond_jfijm: report.cond_jfijm(),
            sigma_min_jfijm: report.sigma_jfijm[5],
            det_mode: report.det_mode,
            cond_mode: report.cond_mode(),
            sigma_min_mode: report.sigma_mode[2],
            singular,
            near_singular: report.near_singular(),
        },
        sensitivity: SensitivityOut { direct, inverse },
        statics,
        velocity,
        acceleration,
    })
}

fn forward_task(g: &Geometry, l: &Limits, robot: RobotEcho, t: &ForwardTask) -> Result<Response, ApiError> {
    validate::finite("task.forward.q", &t.q, "m")?;
    if let Some(p) = &t.initial_pose {
        validate::finite("task.forward.initialPose", p, "m, rad")?;
    }
    let start = t.initial_pose.map(core::Pose::from_array);
    let s = forward(g, t.q, start).map_err(|e| ApiError::new("task.forward.q", e.to_string()))?;
    Ok(Response::Forward(ForwardResult { robot, configuration: configuration_out(g, l, &s) }))
}

fn path(t: &TrajectoryTask) -> Result<core::InputPath, ApiError> {
    const F: &str = "task.trajectory.path";
    let axes = |field: &str, a: Option<[usize; 2]>| {
        let a = a.unwrap_or([0, 1]);
        if a[0] > 2 || a[1] > 2 || a[0] == a[1] {
            return Err(ApiError::new(
                format!("{F}.{field}.axes"),
                format!("need two distinct input indices in 0..=2, got {a:?}"),
            ));
        }
        Ok(a)
    };
    let positive = |field: String, x: f64| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(ApiError::new(field, format!("must be finite and > 0, got {x}")))
        }
    };
    Ok(match &t.path {
        PathInput::Line { start, end } => {
            validate::finite(&format!("{F}.line.start"), start, "m or rad")?;
            validate::finite(&format!("{F}.line.end"), end, "m or rad")?;
            core::InputPath::Line { start: *start, end: *end }
        }
        PathInput::Circle { center, radius, axes: a, turns } => {
            validate::finite(&format!("{F}.circle.center"), center, "m or rad")?;
            core::InputPath::Circle {
                center: *center,
                radius: positive(format!("{F}.circle.radius"), *radius)?,
                axes: axes("circle", *a)?,
                turns: positive(format!("{F}.circle.turns"), turns.unwrap_or(DEFAULT_TURNS))?,
                pitch: 0.0,
            }
        }
        PathInput::Helix { center, radius, axes: a, pitch, turns } => {
            validate::finite(&format!("{F}.helix.center"), center, "m or rad")?;
            if !pitch.is_finite() {
                return Err(ApiError::new(format!("{F}.helix.pitch"), format!("must be finite, got {pitch}")));
            }
            core::InputPath::Circle {
                center: *center,
                radius: positive(format!("{F}.helix.radius"), *radius)?,
                axes: axes("helix", *a)?,
                turns: positive(format!("{F}.helix.turns"), turns.unwrap_or(DEFAULT_TURNS))?,
                pitch: *pitch,
            }
        }
        PathInput::Samples { times, inputs } => {
            let f = format!("{F}.samples");
            if times.len() != inputs.len() {
                return Err(ApiError::new(
                    format!("{f}.inputs"),
                    format!("{} inputs for {} times", inputs.len(), times.len()),
                ));
            }
            if times.is_empty() || times.len() > MAX_SAMPLES {
                return Err(ApiError::new(
                    format!("{f}.times"),
                    format!("need 1 to {MAX_SAMPLES} samples, got {}", times.len()),
                ));
            }
            for (k, w) in times.windows(2).enumerate() {
                if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                    return Err(ApiError::new(
                        format!("{f}.times[{}]", k + 1),
                        "times must be finite and strictly increasing",
                    ));
                }
            }
            for (k, x) in inputs.iter().enumerate() {
                validate::finite(&format!("{f}.inputs[{k}]"), x, "m or rad")?;
            }
            core::InputPath::Samples { times: times.clone(), inputs: inputs.clone() }
        }
    })
}

fn trajectory_task(g: &Geometry, l: &Limits, robot: RobotEcho, t: &TrajectoryTask) -> Result<Response, ApiError> {
    const F: &str = "task.trajectory";
    let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
    let p = path(t)?;
    let duration = t.duration.unwrap_or(DEFAULT_DURATION);
    if !(duration.is_finite() && duration > 0.0) {
        return Err(ApiError::new(format!("{F}.duration"), format!("must be finite and > 0 s, got {duration}")));
    }
    let n = t.samples.unwrap_or(DEFAULT_SAMPLES);
    if !(2..=MAX_SAMPLES).contains(&n) {
        return Err(ApiError::new(format!("{F}.samples"), format!("need 2 to {MAX_SAMPLES} samples, got {n}")));
    }
    let law = match t.timing.unwrap_or_default() {
        Timing::Uniform => core::TimeLaw::Uniform,
        Timing::Cycloidal => core::TimeLaw::Cycloidal,
    };
    let samples = core::sample_path(&p, duration, n, law);
    for (k, s) in samples.iter().enumerate() {
        validate::inputs(&format!("{F}.path (sample {k})"), mode, &s.x)?;
    }
    let branch = validate::branch(&format!("{F}.branch"), t.branch.as_deref())?;
    let points = core::solve_path(g, mode, &samples, branch);
    let len = points.len();
    let empty3 = || [vec![None; len], vec![None; len], vec![None; len]];
    let empty6 = || std::array::from_fn::<_, 6, _>(|_| vec![None; len]);
    let mut out = TrajectoryResult {
        robot,
        mode: mode.vars().map(|v| v.name().to_string()),
        times: points.iter().map(|p| p.sample.t).collect(),
        failures: vec![None; len],
        in_workspace: vec![false; len],
        inputs: std::array::from_fn(|i| points.iter().map(|p| p.sample.x[i]).collect()),
        q: empty3(),
        pose: empty6(),
        b: empty3(),
        q_dot: empty3(),
        q_ddot: empty3(),
        pose_rates: empty6(),
        pose_accelerations: empty6(),
    };
    for (k, p) in points.iter().enumerate() {
        match &p.state {
            Err(e) => out.failures[k] = Some(e.to_string()),
            Ok((c, r, a)) => {
                out.in_workspace[k] = core::violations(l, c).is_empty();
                let x = c.coords();
                for i in 0..3 {
                    out.q[i][k] = finite(x[i]);
                    out.b[i][k] = finite(x[9 + i]);
                    out.q_dot[i][k] = finite(r[i]);
                    out.q_ddot[i][k] = finite(a[i]);
                }
                for i in 0..6 {
                    out.pose[i][k] = finite(x[3 + i]);
                    out.pose_rates[i][k] = finite(r[3 + i]);
                    out.pose_accelerations[i][k] = finite(a[3 + i]);
                }
            }
        }
    }
    Ok(Response::Trajectory(Box::new(out)))
}

fn sweep_task(
    g: &Geometry,
    l: &Limits,
    robot: RobotEcho,
    t: &SweepTask,
    progress: &mut dyn FnMut(f64),
) -> Result<Response, ApiError> {
    let (mut out, s) = sweep_parts(g, l, robot, t, progress)?;
    let opt = |v: &Vec<f64>| v.iter().map(|x| finite(*x)).collect::<Vec<_>>();
    out.status = s.status.iter().map(|&c| c as u8).collect();
    out.det = opt(&s.det);
    out.direct_max = [opt(&s.direct_max[0]), opt(&s.direct_max[1]), opt(&s.direct_max[2])];
    out.planar_norm = opt(&s.planar_norm);
    out.direct_volume = opt(&s.direct_volume);
    out.inverse_max = [opt(&s.inverse_max[0]), opt(&s.inverse_max[1]), opt(&s.inverse_max[2])];
    out.inverse_volume = opt(&s.inverse_volume);
    Ok(Response::Sweep(Box::new(out)))
}

/// Validates and runs a sweep: the [`SweepResult`] with its per-cell arrays
/// left empty, and the core's sweep that fills them.
fn sweep_parts(
    g: &Geometry,
    l: &Limits,
    robot: RobotEcho,
    t: &SweepTask,
    progress: &mut dyn FnMut(f64),
) -> Result<(SweepResult, core::Sweep), ApiError> {
    const F: &str = "task.sweep";
    let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
    let fixed = match t.fixed_index {
        Some(k) if k < 3 => k,
        Some(k) => return Err(ApiError::new(format!("{F}.fixedIndex"), format!("need an input index 0..=2, got {k}"))),
        None => default_fixed_index(mode)
            .ok_or_else(|| ApiError::new(format!("{F}.fixedIndex"), "required when z is not an input"))?,
    };
    if !t.fixed_value.is_finite() {
        return Err(ApiError::new(format!("{F}.fixedValue"), format!("must be finite, got {}", t.fixed_value)));
    }
    let u = validate::axis(&format!("{F}.u"), &t.u)?;
    let v = validate::axis(&format!("{F}.v"), &t.v)?;
    let plane = Plane { fixed, value: t.fixed_value, u, v };
    let [iu, iv] = plane.swept();
    let vars = mode.vars();
    for (name, k, a) in [
        ("u", iu, u),
        ("v", iv, v),
        ("fixedValue", fixed, core::Axis { min: t.fixed_value, max: t.fixed_value, count: 2 }),
    ] {
        if vars[k].is_angle() && a.min.abs().max(a.max.abs()) >= std::f64::consts::FRAC_PI_2 {
            return Err(ApiError::new(
                format!("{F}.{name}"),
                format!("{} must stay within ±90° (±π/2 rad)", vars[k].name()),
            ));
        }
    }
    let spec = CellSpec {
        geometry: g,
        limits: l,
        mode,
        branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
        pose_rates: t.mode_matrix.unwrap_or_default() == ModeMatrixKind::PoseRates,
        actuator_tolerance: validate::tolerance(
            &format!("{F}.actuatorTolerance"),
            t.actuator_tolerance,
            DEFAULT_ACTUATOR_TOLERANCE,
        )?,
        pose_tolerance: validate::tolerance(&format!("{F}.poseTolerance"), t.pose_tolerance, DEFAULT_POSE_TOLERANCE)?,
        singular_tolerance: DEFAULT_RANK_TOLERANCE,
    };
    let s = core::sweep_with_progress(&spec, &plane, t.refine_boundary.unwrap_or(true), progress)
        .map_err(|e| ApiError::from_core(F, e))?;
    let ext = |e: &Option<core::Extreme>| e.map(|e| Extreme { value: e.value, u: e.u, v: e.v });
    let reachable_count = s.status.iter().filter(|c| c.reachable()).count();
    let singular_count = s.status.iter().filter(|&&c| c == core::CellStatus::Singular).count();
    let meta = SweepResult {
        robot,
        mode: vars.map(|v| v.name().to_string()),
        fixed_index: fixed,
        fixed_value: t.fixed_value,
        axis_names: [vars[iu].name().into(), vars[iv].name().into()],
        planar_pair: planar_pair(mode),
        u: t.u,
        v: t.v,
        u_values: (0..u.count).map(|k| u.value(k)).collect(),
        v_values: (0..v.count).map(|k| v.value(k)).collect(),
        status: Vec::new(),
        det: Vec::new(),
        direct_max: Default::default(),
        planar_norm: Vec::new(),
        direct_volume: Vec::new(),
        inverse_max: Default::default(),
        inverse_volume: Vec::new(),
        maximax: [ext(&s.maximax[0]), ext(&s.maximax[1]), ext(&s.maximax[2])],
        maximax_planar_norm: ext(&s.maximax_planar_norm),
        minimax: [ext(&s.minimax[0]), ext(&s.minimax[1]), ext(&s.minimax[2])],
        reachable_count,
        singular_count,
    };
    Ok((meta, s))
}
