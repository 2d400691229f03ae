//! Validation: request DTOs → core types, every failure naming its field.

use nalgebra::Vector3;

use super::defaults::MAX_GRID;
use super::error::ApiError;
use super::request::{AxisInput, GeometryInput, LimitsInput};
use crate::model::{
    classify_all, Axis, Branch, Geometry, Limits, Mode, PoseVar, BRANCH_NAMES, FUM_A, FUM_LEG_ANGLES, OTHER_PREFIX,
};

/// The geometry, FUM defaults filled in.
pub(crate) fn geometry(g: &GeometryInput) -> Result<Geometry, ApiError> {
    let legs = g.leg_angles.unwrap_or(FUM_LEG_ANGLES);
    Geometry::new(g.a.unwrap_or(FUM_A), legs, g.branch_angles.unwrap_or(legs), g.h.unwrap_or(0.0))
        .map_err(|e| ApiError::from_core("geometry", e))
}

/// The limits, defaults filled in.
pub(crate) fn limits(l: &LimitsInput) -> Result<Limits, ApiError> {
    let d = Limits::default();
    let branch = l.branch_length.map(|(lo, hi)| [lo, hi.unwrap_or(f64::INFINITY)]).unwrap_or(d.branch_length());
    Limits::new(l.stroke.unwrap_or(d.stroke()), branch, l.max_tilt).map_err(|e| ApiError::from_core("limits", e))
}

/// A feasible mode from its variable names.
pub(crate) fn mode(field: &str, names: &[String], g: &Geometry) -> Result<Mode, ApiError> {
    let allowed = "allowed names: x, y, z, alpha, beta, gamma";
    if names.len() != 3 {
        return Err(ApiError::new(
            field,
            format!("a mode has exactly 3 input variables, got {} ({allowed})", names.len()),
        ));
    }
    let mut vars = [PoseVar::X; 3];
    for (k, n) in names.iter().enumerate() {
        vars[k] = PoseVar::from_name(n).ok_or_else(|| {
            ApiError::new(format!("{field}[{k}]"), format!("unknown pose variable `{n}` ({allowed})"))
        })?;
    }
    let m = Mode::new(vars).map_err(|e| ApiError::new(field, e.to_string()))?;
    let classes = classify_all(g)
        .map_err(|e| ApiError::new("geometry", format!("cannot classify the modes of this geometry: {e}")))?;
    match classes.into_iter().find(|c| c.mode.vars().iter().all(|v| vars.contains(v))) {
        Some(c) if c.feasible => Ok(m),
        Some(c) => Err(ApiError::new(
            field,
            format!("mode {} is not feasible: {}; feasible modes contain z", m.name(), c.reason),
        )),
        None => Err(ApiError::new(field, "unknown mode")),
    }
}

/// Checks that every entry is finite.
pub(crate) fn finite<const N: usize>(field: &str, v: &[f64; N], unit: &str) -> Result<(), ApiError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(k) => {
            Err(ApiError::new(format!("{field}[{k}]"), format!("must be a finite number ({unit}), got {}", v[k])))
        }
        None => Ok(()),
    }
}

/// Mode inputs: finite, angles within ±90°.
pub(crate) fn inputs(field: &str, mode: Mode, x: &[f64; 3]) -> Result<(), ApiError> {
    finite(field, x, "m or rad")?;
    for (k, v) in mode.vars().iter().enumerate() {
        if v.is_angle() && x[k].abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(ApiError::new(
                format!("{field}[{k}]"),
                format!("{} = {} rad is beyond ±90° (±π/2 rad); the moving star cannot tilt that far", v.name(), x[k]),
            ));
        }
    }
    Ok(())
}

/// Positive finite tolerances, defaulting to `default`.
pub(crate) fn tolerance(field: &str, v: Option<[f64; 3]>, default: f64) -> Result<Vector3<f64>, ApiError> {
    let t = v.unwrap_or([default; 3]);
    match t.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
        Some(k) => {
            Err(ApiError::new(format!("{field}[{k}]"), format!("a tolerance must be finite and > 0, got {}", t[k])))
        }
        None => Ok(Vector3::from(t)),
    }
}

/// A sweep axis.
pub(crate) fn axis(field: &str, a: &AxisInput) -> Result<Axis, ApiError> {
    if !(a.min.is_finite() && a.max.is_finite()) || a.min >= a.max {
        return Err(ApiError::new(field, format!("need finite min < max, got [{}, {}]", a.min, a.max)));
    }
    if !(2..=MAX_GRID).contains(&a.count) {
        return Err(ApiError::new(
            format!("{field}.count"),
            format!("need 2 to {MAX_GRID} grid values, got {}", a.count),
        ));
    }
    Ok(Axis { min: a.min, max: a.max, count: a.count })
}

/// A branch name, parsed once (`None`: the mode's default branch).
pub(crate) fn branch(field: &str, name: Option<&str>) -> Result<Option<Branch>, ApiError> {
    name.map(|n| {
        Branch::parse(n).ok_or_else(|| {
            ApiError::new(
                field,
                format!(
                    "unknown branch `{n}`; branches are {} or {OTHER_PREFIX}N (N = 1, 2, …)",
                    BRANCH_NAMES.join(", ")
                ),
            )
        })
    })
    .transpose()
}
