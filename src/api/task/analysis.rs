//! The `analysis` task: everything at one pose — the inverse-position
//! solutions, the Jacobians, the singularity report, both sensitivities,
//! and statics, velocities and accelerations when asked for.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::super::defaults::{DEFAULT_RANK_TOLERANCE, MAX_ACCELERATION, MAX_RATE, MAX_WRENCH};
use super::super::error::ApiError;
use super::super::request::{AnalysisTask, ModeMatrixKind};
use super::super::response::*;
use super::super::units::{mode_det_unit, Quantity};
use super::super::validate::{self, Unit};
use super::{arr3, configuration_out, echo, finite, mode_names, planar_kind, planar_pair, rows};
use crate::model::{
    actuator_forces, coordinate_accelerations, coordinate_rates, direct_sensitivity, inverse_sensitivity, mode_matrix,
    mode_row_names, solve_all, twist_dot_from_accelerations, twist_from_rates, violations, Branch, Conditioning,
    Configuration, Geometry, Jacobians, LegVectors, LimitKind, Limits, Mode, PoseStatus, SingularSet,
    SingularityReport,
};

const F: &str = "task.analysis";

/// The units of a wrench's six components (forces, then moments).
const WRENCH_UNITS: [Unit; 6] = [Unit::FORCE, Unit::FORCE, Unit::FORCE, Unit::MOMENT, Unit::MOMENT, Unit::MOMENT];

/// A validated analysis request.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Analysis {
    mode: Mode,
    inputs: [f64; 3],
    branch: Option<Branch>,
    /// The pose-rate (true) or twist (false) mode matrix.
    pose_rates: bool,
    actuator_tolerance: Vector3<f64>,
    pose_tolerance: Vector3<f64>,
    rank_tolerance: f64,
    wrench: Option<Vector6<f64>>,
    rates: Option<[f64; 3]>,
    accelerations: Option<[f64; 3]>,
}

impl Analysis {
    /// Checks `t` against the robot `g` (the mode must be feasible for it).
    ///
    /// # Errors
    /// The first field at fault, under `task.analysis`.
    pub(crate) fn validate(t: &AnalysisTask, g: &Geometry) -> Result<Analysis, ApiError> {
        let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
        let rates = t
            .input_rates
            .map(|r| validate::bounded_all(&format!("{F}.inputRates"), &r, MAX_RATE, Unit::of_mode(mode, 1)));
        let accelerations = t.input_accelerations.map(|a| {
            validate::bounded_all(&format!("{F}.inputAccelerations"), &a, MAX_ACCELERATION, Unit::of_mode(mode, 2))
        });
        let a = Analysis {
            mode,
            inputs: validate::inputs(&format!("{F}.inputs"), mode, &t.inputs)?,
            branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
            pose_rates: t.mode_matrix.unwrap_or_default() == ModeMatrixKind::PoseRates,
            actuator_tolerance: validate::actuator_tolerance(F, t.actuator_tolerance)?,
            pose_tolerance: validate::pose_tolerance(F, mode, t.pose_tolerance)?,
            rank_tolerance: validate::rank_tolerance(
                &format!("{F}.rankTolerance"),
                t.rank_tolerance,
                DEFAULT_RANK_TOLERANCE,
            )?,
            wrench: t
                .wrench
                .map(|w| validate::bounded_all(&format!("{F}.wrench"), &w, MAX_WRENCH, WRENCH_UNITS).map(Vector6::from))
                .transpose()?,
            rates: rates.transpose()?,
            accelerations: accelerations.transpose()?,
        };
        if a.accelerations.is_some() && a.rates.is_none() {
            return Err(ApiError::new(format!("{F}.inputRates"), "the acceleration analysis needs inputRates too"));
        }
        Ok(a)
    }

    /// Solves, then analyses the chosen solution.
    ///
    /// # Errors
    /// `task.analysis.inputs` when no solution exists, `…branch` when the
    /// named one does not, `…wrench` at a direct singularity. Rates at or
    /// next to a singularity are no error: `status.ratesUndefined` says so.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits) -> Result<AnalysisResult, ApiError> {
        let mode = self.mode;
        let all = solve_all(g, mode, self.inputs).map_err(|e| ApiError::new(format!("{F}.inputs"), e.to_string()))?;
        let chosen = match self.branch {
            None => 0,
            Some(b) => all.iter().position(|s| s.branch == b).ok_or_else(|| {
                let names: Vec<String> = all.iter().map(|s| s.branch.name()).collect();
                ApiError::new(
                    format!("{F}.branch"),
                    format!("no solution named `{b}` here; solutions found: {names:?}"),
                )
            })?,
        };
        let c = all[chosen].solved.config;
        let j = Jacobians::new(g, &c);
        let m = j.jdjm.as_ref().and_then(|jd| mode_matrix(jd, &c, mode, self.pose_rates));
        let other = j.jdjm.as_ref().and_then(|jd| mode_matrix(jd, &c, mode, !self.pose_rates));
        let report = SingularityReport::new(g, &j, m.as_ref(), mode, self.rank_tolerance);
        let m_inv = m.filter(|_| !report.mode_iks()).and_then(|m| m.try_inverse());

        let statics = match (&self.wrench, &j.jdjm) {
            (Some(w), Some(jd)) => Some(StaticsOut { wrench: (*w).into(), forces: arr3(&actuator_forces(jd, w)) }),
            (Some(_), None) => {
                return Err(ApiError::new(format!("{F}.wrench"), "JDJM is undefined here (direct singularity)"))
            }
            _ => None,
        };
        let (grade, nearest, kappa) = report.conditioning();
        let (velocity, acceleration) = if grade.rates_given() { self.motion(g, &c) } else { (None, None) };
        let rates_undefined = self.rates.is_some() && velocity.is_none();
        let status = AnalysisStatusOut {
            code: PoseStatus::of(&violations(l, &c), grade).name().into(),
            conditioning: ConditioningOut {
                grade: grade.name().into(),
                kappa: finite(kappa).filter(|_| grade < Conditioning::Singular),
                nearest: nearest.name().into(),
            },
            rates_undefined,
        };
        let kind = if self.pose_rates { ModeMatrixKind::PoseRates } else { ModeMatrixKind::Twist };
        Ok(AnalysisResult {
            robot: echo(g, l),
            mode: mode_names(mode),
            inputs: self.inputs,
            solutions: all.iter().map(|s| configuration_out(g, l, s)).collect(),
            points: points(g, &c),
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
                    rows: mode_row_names(mode, self.pose_rates).map(String::from),
                    matrix: m.as_ref().map(rows),
                    inverse: m_inv.as_ref().map(rows),
                    other: other.as_ref().map(rows),
                },
            },
            singularity: singularity_out(&report, self.rank_tolerance, mode),
            status,
            sensitivity: self.sensitivity(m.as_ref(), m_inv.as_ref()),
            statics,
            velocity,
            acceleration,
        })
    }

    /// Both sensitivities from the mode matrix `m` and its inverse.
    fn sensitivity(&self, m: Option<&Matrix3<f64>>, m_inv: Option<&Matrix3<f64>>) -> SensitivityOut {
        let (dq, dx, mode) = (&self.actuator_tolerance, &self.pose_tolerance, self.mode);
        let direct = m.map(|m| {
            let d = direct_sensitivity(m, dq, mode);
            DirectSensitivityOut {
                actuator_tolerance: arr3(dq),
                planar_pair: planar_pair(mode),
                planar_kind: planar_kind(mode),
                max_error: arr3(&d.max_error),
                planar_norm: d.planar_norm,
                volume: d.volume,
                vertices: vertices(&d.vertices),
                ball_position: d.ball_position,
                ball_rotation: d.ball_rotation,
            }
        });
        let inv = m_inv.map(|mi| inverse_sensitivity(mi, dx, mode));
        let inverse = InverseSensitivityOut {
            pose_tolerance: arr3(dx),
            bounded: inv.is_some(),
            max_actuator_error: inv.map(|s| arr3(&s.max_actuator_error)),
            volume: inv.map(|s| s.volume),
            vertices: inv.map(|s| vertices(&s.vertices)),
            ball_position: inv.and_then(|s| s.ball_position),
            ball_rotation: inv.and_then(|s| s.ball_rotation),
        };
        SensitivityOut { direct, inverse }
    }

    /// Velocities and accelerations at `c`, when asked for (the caller
    /// asks only where [`Conditioning::rates_given`], the rule a trajectory
    /// follows too); `None` where the rate system is singular.
    fn motion(&self, g: &Geometry, c: &Configuration) -> (Option<VelocityOut>, Option<AccelerationOut>) {
        let Some(input_rates) = self.rates else { return (None, None) };
        let known = self.mode.known_coords();
        let Some(r) = coordinate_rates(g, c, known, input_rates) else { return (None, None) };
        let velocity = VelocityOut {
            input_rates,
            q_dot: [r[0], r[1], r[2]],
            twist: twist_from_rates(c, &r).into(),
            pose_rates: [r[3], r[4], r[5], r[6], r[7], r[8]],
            b_dot: [r[9], r[10], r[11]],
        };
        let Some(input_accelerations) = self.accelerations else { return (Some(velocity), None) };
        let Some(acc) = coordinate_accelerations(g, c, &r, known, input_accelerations) else {
            return (None, None);
        };
        let acceleration = AccelerationOut {
            input_accelerations,
            q_ddot: [acc[0], acc[1], acc[2]],
            twist_dot: twist_dot_from_accelerations(c, &r, &acc).into(),
            pose_accelerations: [acc[3], acc[4], acc[5], acc[6], acc[7], acc[8]],
            b_ddot: [acc[9], acc[10], acc[11]],
        };
        (Some(velocity), Some(acceleration))
    }
}

fn singularity_out(report: &SingularityReport, rank_tolerance: f64, mode: Mode) -> SingularityOut {
    let singular = report.sets().iter().map(|s| s.name().to_owned()).collect();
    SingularityOut {
        rank_tolerance,
        det_jac: report.det_jac,
        rank_jms: report.rank_jms,
        rank_jc: report.rank_jc,
        det_jfijm: report.det_jfijm,
        cond_jfijm: report.cond_jfijm(),
        sigma_min_jfijm: report.sigma_jfijm[5],
        det_mode: report.det_mode,
        det_mode_unit: mode_det_unit(mode),
        cond_mode: report.cond_mode(),
        sigma_min_mode: report.sigma_mode[2],
        singular,
        near_singular: report.near_singular(),
    }
}

/// The joint points of `c`, for drawing the robot.
fn points(g: &Geometry, c: &Configuration) -> RobotPointsOut {
    let lv = LegVectors::new(g, c);
    RobotPointsOut {
        base: [0, 1, 2].map(|i| arr3(&g.base_point(i))),
        spherical: [0, 1, 2].map(|i| arr3(&c.spherical(g, i))),
        centre: arr3(&c.centre(g)),
        tip: arr3(&c.pose.position),
        normal: arr3(&lv.m),
        branches: lv.bhat.map(|b| arr3(&b)),
    }
}

fn vertices(v: &[Vector3<f64>; 8]) -> Vec<[f64; 3]> {
    v.iter().map(arr3).collect()
}

/// The facts of `describe.analysis`, from their homes in the core.
pub(crate) fn analysis_info() -> AnalysisInfo {
    let named = |name: &str, meaning: &str| NameMeaning { name: name.into(), meaning: meaning.into() };
    AnalysisInfo {
        statuses: PoseStatus::ALL.iter().map(|s| named(s.name(), s.meaning())).collect(),
        singular_sets: SingularSet::ALL.iter().map(|s| named(s.name(), s.meaning())).collect(),
        conditioning: Conditioning::ALL
            .iter()
            .map(|g| GradeInfo {
                name: g.name().into(),
                meaning: g.meaning().into(),
                above: g.above(DEFAULT_RANK_TOLERANCE),
            })
            .collect(),
        limits: LimitKind::ALL
            .iter()
            .map(|k| LimitInfo { name: k.name().into(), unit: limit_unit(*k).into() })
            .collect(),
    }
}

/// The kind of a limit's values: a key of `describe.units`.
pub(crate) fn limit_unit(k: LimitKind) -> &'static str {
    Quantity::angle_or_length(k.is_angle()).name()
}
