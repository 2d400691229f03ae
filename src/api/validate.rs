//! Validation: request DTOs → core types, every failure naming its field
//! (a JSON path) and the allowed range. The task modules build their
//! validated task types from these checks; no check is written twice.

use std::f64::consts::FRAC_PI_2;

use nalgebra::Vector3;

use super::defaults::{
    default_threads, DEFAULT_ACTUATOR_TOLERANCE, DEFAULT_POSE_TOLERANCE, DEFAULT_WEIGHT, HALF_WIDTH_RANGE,
    MAX_DESIGN_GRID, MAX_GRID, MAX_LENGTH, MAX_THREADS, MAX_TOLERANCE, WEIGHT_RANGE,
};
use super::error::{ApiError, Bound};
use super::request::{
    AxisInput, DesignAxisInput, DeviationInput, GeometryInput, GroupToleranceInput, GroupValue, LimitsInput,
    PoseSpecInput,
};
use super::units::Quantity;
use crate::model::{
    classify, classify_all, generic_configuration, group_sources, source_leg, Axis, Branch, Budget, DesignAxis,
    DesignParameter, Deviations, Geometry, Guarantee, Limits, Mode, ModeClass, PoseSpec, PoseVar, SourceVector,
    Synthesis, FUM_A, FUM_LEG_ANGLES, GROUPS, MAX_ANGLE, MAX_DEVIATION, SOURCE_COUNT,
};

/// The geometry, FUM defaults filled in, built with its deviations
/// (`geometry.deviations[k]`: a part group at most once, per-leg values
/// for per-leg groups only; the core checks the sizes).
pub(crate) fn geometry(g: &GeometryInput) -> Result<Geometry, ApiError> {
    let legs = g.leg_angles.unwrap_or(FUM_LEG_ANGLES);
    let design = Geometry::new(g.a.unwrap_or(FUM_A), legs, g.branch_angles.unwrap_or(legs), g.h.unwrap_or(0.0))
        .map_err(|e| ApiError::from_core("geometry", e))?;
    let Some(list) = &g.deviations else { return Ok(design) };
    let mut d = Deviations::zeros();
    let mut seen = [false; GROUPS.len()];
    for (k, DeviationInput { name, value }) in list.iter().enumerate() {
        let f = format!("geometry.deviations[{k}]");
        let group = GROUPS.iter().position(|g| g.name == name && g.name != "actuator").ok_or_else(|| {
            let names: Vec<&str> = GROUPS[1..].iter().map(|g| g.name).collect();
            ApiError::new(format!("{f}.name"), format!("unknown part group `{name}` (groups: {})", names.join(", ")))
        })?;
        if std::mem::replace(&mut seen[group], true) {
            return Err(ApiError::new(format!("{f}.name"), format!("group `{name}` given twice")));
        }
        let values = match (value, GROUPS[group].per_leg) {
            (GroupValue::Same(x), _) => [*x; 3],
            (GroupValue::PerLeg(x), true) => *x,
            (GroupValue::PerLeg(_), false) => {
                return Err(ApiError::new(format!("{f}.value"), "the tool's groups take one value, not one per leg"))
            }
        };
        for p in group_sources(group) {
            d[p - 3] = values[source_leg(p).unwrap_or(0)];
        }
    }
    design.built(&d).map_err(|e| ApiError::from_core("geometry", e))
}

/// The limits, defaults filled in.
pub(crate) fn limits(l: &LimitsInput) -> Result<Limits, ApiError> {
    let d = Limits::default();
    let branch = l.branch_length.map(|(lo, hi)| [lo, hi.unwrap_or(f64::INFINITY)]).unwrap_or(d.branch_length());
    Limits::new(l.stroke.unwrap_or(d.stroke()), branch, l.max_tilt).map_err(|e| ApiError::from_core("limits", e))
}

/// The classification of all 20 modes of `g`.
pub(crate) fn mode_classes(g: &Geometry) -> Result<Vec<ModeClass>, ApiError> {
    classify_all(g).map_err(unclassified)
}

/// The classification of `mode` of `g`: what [`mode_classes`] says of it,
/// at the same generic configuration, without the other 19 rank checks
/// (every analysis and sweep validates its mode).
fn mode_class(g: &Geometry, mode: Mode) -> Result<ModeClass, ApiError> {
    generic_configuration(g).map(|c| classify(g, mode, &c)).map_err(unclassified)
}

/// A geometry whose modes cannot be classified.
fn unclassified(e: crate::model::Error) -> ApiError {
    ApiError::new("geometry", format!("cannot classify the modes of this geometry: {e}"))
}

/// A feasible mode from its variable names.
pub(crate) fn mode(field: &str, names: &[String], g: &Geometry) -> Result<Mode, ApiError> {
    let allowed = format!("allowed names: {}", PoseVar::ALL.map(PoseVar::name).join(", "));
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
    let c = mode_class(g, m)?;
    if c.feasible {
        Ok(m)
    } else {
        Err(ApiError::new(field, format!("mode {} is not feasible: {}; feasible modes contain z", m.name(), c.reason)))
    }
}

/// An inverse-position branch by name (`None`: the mode's default).
pub(crate) fn branch(field: &str, name: Option<&str>) -> Result<Option<Branch>, ApiError> {
    let Some(name) = name else { return Ok(None) };
    match Branch::parse(name) {
        Some(Branch::Forward) | None => {
            let named = [Branch::Principal, Branch::Mirror, Branch::Flat, Branch::Newton].map(|b| b.name());
            Err(ApiError::new(
                field,
                format!(
                    "unknown branch `{name}`; inverse-position branches are {}, other1, other2, …",
                    named.join(", ")
                ),
            ))
        }
        b => Ok(b),
    }
}

/// The unit of a validated number: its kind for [`Bound::unit`] and its SI
/// label for the message, both from [`Quantity`] (the one home of unit
/// names), per second to a power.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Unit {
    base: Base,
    /// 0, 1 or 2: the number is per s, per s².
    per_s: usize,
}

/// What a [`Unit`] is a rate of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Base {
    /// A kind of `describe.units`.
    Of(Quantity),
    /// Seconds.
    Time,
    /// A plain number.
    Plain,
}

/// The suffix of a rate, in a kind and in an SI label alike.
const PER_S: [&str; 3] = ["", "/s", "/s²"];

impl Unit {
    /// Metres.
    pub(crate) const LENGTH: Unit = Unit { base: Base::Of(Quantity::Length), per_s: 0 };
    /// Radians.
    pub(crate) const ANGLE: Unit = Unit { base: Base::Of(Quantity::Angle), per_s: 0 };
    /// Newtons.
    pub(crate) const FORCE: Unit = Unit { base: Base::Of(Quantity::Force), per_s: 0 };
    /// Newton-metres.
    pub(crate) const MOMENT: Unit = Unit { base: Base::Of(Quantity::Moment), per_s: 0 };
    /// Seconds.
    pub(crate) const TIME: Unit = Unit { base: Base::Time, per_s: 0 };
    /// A plain number.
    pub(crate) const PLAIN: Unit = Unit { base: Base::Plain, per_s: 0 };

    /// The unit of pose variable `var`, per second to the power `per_s`
    /// (0, 1 or 2).
    pub(crate) fn of(var: PoseVar, per_s: usize) -> Unit {
        Unit { base: Base::Of(Quantity::of(var)), per_s: per_s.min(2) }
    }

    /// The units of a mode's three inputs, per second to the power `per_s`.
    pub(crate) fn of_mode(mode: Mode, per_s: usize) -> [Unit; 3] {
        mode.vars().map(|v| Unit::of(v, per_s))
    }

    /// The kind in [`Bound::unit`]: `length`, `angle/s`, `time`, `plain`.
    fn kind(self) -> String {
        let base = match self.base {
            Base::Of(q) => q.name(),
            Base::Time => "time",
            Base::Plain => "plain",
        };
        format!("{base}{}", PER_S[self.per_s])
    }

    /// The SI label in messages: `m`, `rad/s`, `s`, `` (plain).
    fn si(self) -> String {
        match self.base {
            Base::Of(q) => format!("{}{}", q.si(), PER_S[self.per_s]),
            Base::Time => "s".into(),
            Base::Plain => String::new(),
        }
    }

    /// `x` followed by the SI label, if the unit has one: `0.001 m`, `5`.
    fn with(self, x: f64) -> String {
        let si = self.si();
        if si.is_empty() {
            x.to_string()
        } else {
            format!("{x} {si}")
        }
    }

    /// The bound of `value` against `[min, max]` in this unit.
    /// `inclusive`: whether `[min, max]` themselves are allowed.
    fn bound(self, value: f64, min: Option<f64>, max: Option<f64>, inclusive: [bool; 2]) -> Bound {
        let [min_inclusive, max_inclusive] = inclusive;
        Bound { value, min, max, min_inclusive, max_inclusive, unit: self.kind() }
    }
}

/// One value of pose variable `var`: finite; a length within ±
/// [`MAX_LENGTH`], an angle within ±90° (the moving star cannot tilt or
/// turn that far).
pub(crate) fn pose_value(field: &str, var: PoseVar, x: f64) -> Result<f64, ApiError> {
    let name = var.name();
    if var.is_angle() {
        if x.abs() < FRAC_PI_2 {
            return Ok(x);
        }
        Err(ApiError::out_of_range(
            field,
            format!("{name} = {x} rad is beyond ±90° (±π/2 rad); the moving star cannot tilt that far"),
            Unit::ANGLE.bound(x, Some(-FRAC_PI_2), Some(FRAC_PI_2), [false; 2]),
        ))
    } else if x.abs() <= MAX_LENGTH {
        Ok(x)
    } else {
        Err(ApiError::out_of_range(
            field,
            format!("{name} = {x} m is beyond ±{MAX_LENGTH} m"),
            Unit::LENGTH.bound(x, Some(-MAX_LENGTH), Some(MAX_LENGTH), [true; 2]),
        ))
    }
}

/// The values of a mode's inputs, each checked by [`pose_value`].
pub(crate) fn inputs(field: &str, mode: Mode, x: &[f64; 3]) -> Result<[f64; 3], ApiError> {
    for (k, &v) in mode.vars().iter().enumerate() {
        pose_value(&format!("{field}[{k}]"), v, x[k])?;
    }
    Ok(*x)
}

/// One number within [-max, max] in `unit`.
pub(crate) fn bounded(field: &str, x: f64, max: f64, unit: Unit) -> Result<f64, ApiError> {
    if x.abs() <= max {
        Ok(x)
    } else {
        Err(ApiError::out_of_range(
            field,
            format!("must be a number within ±{}, got {x}", unit.with(max)),
            unit.bound(x, Some(-max), Some(max), [true; 2]),
        ))
    }
}

/// Every entry within [-max, max] in its unit, checked by [`bounded`].
pub(crate) fn bounded_all<const N: usize>(
    field: &str,
    v: &[f64; N],
    max: f64,
    units: [Unit; N],
) -> Result<[f64; N], ApiError> {
    for (k, &x) in v.iter().enumerate() {
        bounded(&format!("{field}[{k}]"), x, max, units[k])?;
    }
    Ok(*v)
}

/// One number in (0, max] in `unit`.
pub(crate) fn positive(field: &str, x: f64, max: f64, unit: Unit) -> Result<f64, ApiError> {
    if x > 0.0 && x <= max {
        Ok(x)
    } else {
        Err(ApiError::out_of_range(
            field,
            format!("must be > 0 and ≤ {}, got {x}", unit.with(max)),
            unit.bound(x, Some(0.0), Some(max), [false, true]),
        ))
    }
}

/// One number in [min, max] in `unit`.
pub(crate) fn within(field: &str, x: f64, [min, max]: [f64; 2], unit: Unit) -> Result<f64, ApiError> {
    if (min..=max).contains(&x) {
        Ok(x)
    } else {
        Err(ApiError::out_of_range(
            field,
            format!("must be from {min} to {}, got {x}", unit.with(max)),
            unit.bound(x, Some(min), Some(max), [true; 2]),
        ))
    }
}

/// Error bounds, each in (0, [`MAX_TOLERANCE`]] in its unit, defaulting to
/// `default`.
pub(crate) fn tolerance(
    field: &str,
    v: Option<[f64; 3]>,
    default: f64,
    units: [Unit; 3],
) -> Result<Vector3<f64>, ApiError> {
    let t = v.unwrap_or([default; 3]);
    for (k, &x) in t.iter().enumerate() {
        if !(x > 0.0 && x <= MAX_TOLERANCE) {
            return Err(ApiError::out_of_range(
                format!("{field}[{k}]"),
                format!("a tolerance must be > 0 and ≤ {}, got {x}", units[k].with(MAX_TOLERANCE)),
                units[k].bound(x, Some(0.0), Some(MAX_TOLERANCE), [false, true]),
            ));
        }
    }
    Ok(Vector3::from(t))
}

/// The actuator error bounds δq of task `task` (`task.analysis` …), at
/// `{task}.actuatorTolerance`, the paper's 1 mm when omitted.
pub(crate) fn actuator_tolerance(task: &str, v: Option<[f64; 3]>) -> Result<Vector3<f64>, ApiError> {
    tolerance(&format!("{task}.actuatorTolerance"), v, DEFAULT_ACTUATOR_TOLERANCE, [Unit::LENGTH; 3])
}

/// The pose error bounds per input of `mode` of task `task`, at
/// `{task}.poseTolerance`, the paper's 1e-5 when omitted.
pub(crate) fn pose_tolerance(task: &str, mode: Mode, v: Option<[f64; 3]>) -> Result<Vector3<f64>, ApiError> {
    tolerance(&format!("{task}.poseTolerance"), v, DEFAULT_POSE_TOLERANCE, Unit::of_mode(mode, 0))
}

/// A relative singular-value tolerance in (0, 1), defaulting to `default`.
pub(crate) fn rank_tolerance(field: &str, v: Option<f64>, default: f64) -> Result<f64, ApiError> {
    match v {
        None => Ok(default),
        Some(x) if x > 0.0 && x < 1.0 => Ok(x),
        Some(x) => Err(ApiError::out_of_range(
            field,
            format!("need a relative tolerance in (0, 1), got {x}"),
            Unit::PLAIN.bound(x, Some(0.0), Some(1.0), [false; 2]),
        )),
    }
}

/// A sweep axis over pose variable `var`: `min` and `max` checked by
/// [`pose_value`], `min < max`, 2 to [`MAX_GRID`] values.
pub(crate) fn axis(field: &str, var: PoseVar, a: &AxisInput) -> Result<Axis, ApiError> {
    let ordered = a.min < a.max;
    if !ordered {
        return Err(ApiError::new(field, format!("need min < max, got [{}, {}]", a.min, a.max)));
    }
    pose_value(&format!("{field}.min"), var, a.min)?;
    pose_value(&format!("{field}.max"), var, a.max)?;
    if !(2..=MAX_GRID).contains(&a.count) {
        return Err(ApiError::new(
            format!("{field}.count"),
            format!("need 2 to {MAX_GRID} grid values, got {}", a.count),
        ));
    }
    Ok(Axis { min: a.min, max: a.max, count: a.count })
}

/// One axis of a design chart: a parameter [`DesignParameter::parse`]
/// knows, min < max within ±[`MAX_LENGTH`] (lengths) or ±[`MAX_ANGLE`]
/// (angles), 2 to [`MAX_DESIGN_GRID`] values. Whether each value makes a
/// robot is the design's own answer, not a request error.
pub(crate) fn design_axis(field: &str, a: &DesignAxisInput) -> Result<DesignAxis, ApiError> {
    let parameter = DesignParameter::parse(&a.parameter).ok_or_else(|| {
        let names: Vec<String> = DesignParameter::ALL.iter().map(|p| p.name()).collect();
        ApiError::new(
            format!("{field}.parameter"),
            format!("unknown design parameter `{}` (parameters: {})", a.parameter, names.join(", ")),
        )
    })?;
    let (range, unit) = if parameter.is_angle() { (MAX_ANGLE, Unit::ANGLE) } else { (MAX_LENGTH, Unit::LENGTH) };
    within(&format!("{field}.min"), a.min, [-range, range], unit)?;
    within(&format!("{field}.max"), a.max, [-range, range], unit)?;
    if a.min >= a.max {
        return Err(ApiError::new(field, format!("need min < max, got [{}, {}]", a.min, a.max)));
    }
    if !(2..=MAX_DESIGN_GRID).contains(&a.count) {
        return Err(ApiError::new(
            format!("{field}.count"),
            format!("need 2 to {MAX_DESIGN_GRID} values, got {}", a.count),
        ));
    }
    Ok(DesignAxis { parameter, axis: Axis { min: a.min, max: a.max, count: a.count } })
}

/// Threads to run on (natively): 1 to [`MAX_THREADS`], every core the
/// machine reports ([`default_threads`]) when none is given.
pub(crate) fn threads(field: &str, n: Option<usize>) -> Result<usize, ApiError> {
    match n {
        None => Ok(default_threads()),
        Some(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        Some(n) => Err(ApiError::new(field, format!("need 1 to {MAX_THREADS} threads, got {n}"))),
    }
}

/// An index into the three mode inputs.
pub(crate) fn input_index(field: &str, k: usize) -> Result<usize, ApiError> {
    if k < 3 {
        Ok(k)
    } else {
        Err(ApiError::new(field, format!("need an input index 0..=2, got {k}")))
    }
}

/// The pose spec at `{task}.poseSpec`: half-widths within
/// [`HALF_WIDTH_RANGE`] m or rad, at least one.
pub(crate) fn pose_spec(task: &str, p: &PoseSpecInput) -> Result<PoseSpec, ApiError> {
    let field = format!("{task}.poseSpec");
    let half_widths = p.to_array();
    for (v, t) in PoseVar::ALL.iter().zip(half_widths) {
        if let Some(t) = t {
            within(&format!("{field}.{}", v.name()), t, HALF_WIDTH_RANGE, Unit::of(*v, 0))?;
        }
    }
    PoseSpec::new(half_widths).map_err(|e| ApiError::from_core(&field, e))
}

/// The actuator weights at `{task}.weights`, each within [`WEIGHT_RANGE`];
/// [`DEFAULT_WEIGHT`] each when omitted.
pub(crate) fn weights(task: &str, w: Option<[f64; 3]>) -> Result<Vector3<f64>, ApiError> {
    let w = w.unwrap_or([DEFAULT_WEIGHT; 3]);
    for (k, &x) in w.iter().enumerate() {
        within(&format!("{task}.weights[{k}]"), x, WEIGHT_RANGE, Unit::PLAIN)?;
    }
    Ok(Vector3::from(w))
}

/// The guarantee of `{task}` from its pose spec and weights (`None`
/// without a pose spec; weights without one are an error).
pub(crate) fn guarantee(
    task: &str,
    spec: Option<&PoseSpecInput>,
    w: Option<[f64; 3]>,
) -> Result<Option<Guarantee>, ApiError> {
    match spec {
        Some(p) => Ok(Some(Guarantee { spec: pose_spec(task, p)?, weights: weights(task, w)? })),
        None if w.is_some() => Err(ApiError::new(format!("{task}.weights"), "weights need a poseSpec")),
        None => Ok(None),
    }
}

/// The largest tolerance of group `g` (an index into [`GROUPS`]) on `robot`:
/// [`MAX_TOLERANCE`] for the actuators, [`MAX_DEVIATION`] for the parts
/// (lengths as a fraction of a), with its unit.
pub(crate) fn group_limit(g: usize, robot: &Geometry) -> (f64, Unit) {
    let [length, angle] = MAX_DEVIATION;
    match (g, GROUPS[g].angle) {
        (0, _) => (MAX_TOLERANCE, Unit::LENGTH),
        (_, true) => (angle, Unit::ANGLE),
        (_, false) => (length * robot.a(), Unit::LENGTH),
    }
}

/// The budget at `{field}` (`tolerances[k]`, `free`): every group named
/// is one of [`GROUPS`], at most once, each value within [0,
/// [`group_limit`]]; groups not named have tolerance 0. A synthesis needs
/// `spec` and a free source with a tolerance above 0.
pub(crate) fn budget(
    field: &str,
    robot: &Geometry,
    tolerances: &[GroupToleranceInput],
    free: Option<&[String]>,
    spec: Option<PoseSpec>,
) -> Result<Budget, ApiError> {
    let group = |f: String, name: &str| {
        GROUPS.iter().position(|g| g.name == name).ok_or_else(|| {
            let names: Vec<&str> = GROUPS.iter().map(|g| g.name).collect();
            ApiError::new(f, format!("unknown error-source group `{name}` (groups: {})", names.join(", ")))
        })
    };
    let mut tol = SourceVector::zeros();
    let mut seen = [false; GROUPS.len()];
    for (k, GroupToleranceInput { name, tolerance: value }) in tolerances.iter().enumerate() {
        let g = group(format!("{field}.tolerances[{k}].name"), name)?;
        if std::mem::replace(&mut seen[g], true) {
            return Err(ApiError::new(format!("{field}.tolerances[{k}].name"), format!("group `{name}` given twice")));
        }
        let f = format!("{field}.tolerances[{k}].tolerance");
        let (max, unit) = group_limit(g, robot);
        let values = match (value, GROUPS[g].per_leg) {
            (GroupValue::Same(x), _) => [*x; 3],
            (GroupValue::PerLeg(x), true) => *x,
            (GroupValue::PerLeg(_), false) => {
                return Err(ApiError::new(f, "the tool's groups take one half-width, not one per leg"))
            }
        };
        for (k, x) in values.iter().enumerate() {
            let at = if matches!(value, GroupValue::PerLeg(_)) { format!("{f}[{k}]") } else { f.clone() };
            if !(x.is_finite() && *x >= 0.0 && *x <= max) {
                return Err(ApiError::out_of_range(
                    at,
                    format!("a tolerance must be from 0 to {}, got {x}", unit.with(max)),
                    unit.bound(*x, Some(0.0), Some(max), [true; 2]),
                ));
            }
        }
        for p in group_sources(g) {
            tol[p] = values[source_leg(p).unwrap_or(0)];
        }
    }
    let synthesis = match (free, spec) {
        (None, _) => None,
        (Some(_), None) => return Err(ApiError::new(format!("{field}.free"), "a synthesis needs a poseSpec")),
        (Some(names), Some(spec)) => {
            let mut mask = [false; SOURCE_COUNT];
            for (k, name) in names.iter().enumerate() {
                for p in group_sources(group(format!("{field}.free[{k}]"), name)?) {
                    mask[p] = true;
                }
            }
            if !(0..SOURCE_COUNT).any(|p| mask[p] && tol[p] > 0.0) {
                return Err(ApiError::new(
                    format!("{field}.free"),
                    "no free group has a tolerance above 0: a synthesis scales the free tolerances, give them one",
                ));
            }
            Some(Synthesis { spec, free: mask })
        }
    };
    Ok(Budget { tolerances: tol, synthesis })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every mode, its inputs in every order, on the paper's robot and a
    /// tilted, offset one: `mode` accepts exactly the modes that the full
    /// classification (the `modes` task's) calls feasible, and refuses the
    /// others with its reason.
    #[test]
    fn a_mode_is_accepted_exactly_when_the_full_classification_calls_it_feasible() {
        let tilted = Geometry::new(0.2, [0.0, 2.0, 4.3], [0.3, 2.2, 4.1], 0.05).unwrap();
        for g in [Geometry::fum(0.0), tilted] {
            let classes = mode_classes(&g).unwrap();
            assert_eq!(classes.len(), 20);
            for c in &classes {
                let [a, b, d] = c.mode.vars();
                for vars in [[a, b, d], [a, d, b], [b, a, d], [b, d, a], [d, a, b], [d, b, a]] {
                    let names: Vec<String> = vars.iter().map(|v| v.name().to_owned()).collect();
                    match mode("task.mode", &names, &g) {
                        Ok(m) => assert!(c.feasible && m.vars() == vars, "{names:?} accepted, classified {c:?}"),
                        Err(e) => {
                            assert!(!c.feasible, "{names:?} refused ({e:?}), classified feasible");
                            assert!(
                                e.message.contains(&c.reason),
                                "{names:?}: {} without the reason {}",
                                e.message,
                                c.reason
                            );
                        }
                    }
                }
            }
        }
    }
}
