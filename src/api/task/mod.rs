//! One module per task: each validates its request part into a task type
//! that holds core types only, runs the core, and builds its response.
//! This file holds the response pieces several tasks share.

pub(crate) mod analysis;
pub(crate) mod budget;
pub(crate) mod design;
pub(crate) mod forward;
pub(crate) mod modes;
pub(crate) mod specification;
pub(crate) mod sweep;
pub(crate) mod trajectory;

use nalgebra::{SMatrix, Vector3};

use super::error::ApiError;
use super::response::{ConfigurationOut, PoseOut, RobotEcho, Violation};
use crate::model::{residual_norm, solve_branch, violations, Branch, Error, Geometry, Limits, Mode, Solution};

/// The geometry and limits actually used.
pub(crate) fn echo(g: &Geometry, l: &Limits) -> RobotEcho {
    let [b_min, b_max] = l.branch_length();
    RobotEcho {
        a: g.a(),
        leg_angles: g.leg_angles(),
        branch_angles: g.branch_angles(),
        h: g.h(),
        stroke: l.stroke(),
        branch_length: (b_min, finite(b_max)),
        max_tilt: finite(l.max_tilt()),
        deviations: deviations_echo(g),
    }
}

/// The part groups of `g` with a deviation, as a request gives them.
fn deviations_echo(g: &Geometry) -> Vec<super::request::DeviationInput> {
    use super::request::{DeviationInput, GroupValue};
    use crate::model::{group_sources, GROUPS};
    let d = g.deviations();
    (1..GROUPS.len())
        .filter_map(|k| {
            let v: Vec<f64> = group_sources(k).map(|p| d[p - 3]).collect();
            let value = match v[..] {
                [x] => GroupValue::Same(x),
                [a, b, c] if a == b && b == c => GroupValue::Same(a),
                [a, b, c] => GroupValue::PerLeg([a, b, c]),
                _ => return None,
            };
            v.iter().any(|&x| x != 0.0).then(|| DeviationInput { name: GROUPS[k].name.into(), value })
        })
        .collect()
}

/// The pose of a one-pose task under `task` (`task.budget` …): the
/// inverse position on the branch; a missing branch is the fault of
/// `{task}.branch`, any other failure of `{task}.inputs`.
pub(crate) fn solve_pose(
    task: &str,
    g: &Geometry,
    mode: Mode,
    inputs: [f64; 3],
    branch: Option<Branch>,
) -> Result<Solution, ApiError> {
    solve_branch(g, mode, inputs, branch).map_err(|e| match e {
        Error::UnknownBranch { .. } => ApiError::new(format!("{task}.branch"), e.to_string()),
        e => ApiError::new(format!("{task}.inputs"), e.to_string()),
    })
}

/// A matrix as an array of rows.
pub(crate) fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R).map(|r| (0..C).map(|c| m[(r, c)]).collect()).collect()
}

pub(crate) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// `Some(x)` when finite: a response holds `null`, never NaN or infinity.
pub(crate) fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The names of the mode's input variables.
pub(crate) fn mode_names(mode: Mode) -> [String; 3] {
    mode.vars().map(|v| v.name().to_string())
}

/// The names of the two inputs of the planar norm.
pub(crate) fn planar_pair(mode: Mode) -> [String; 2] {
    mode.planar_pair().map(|k| mode.vars()[k].name().to_string())
}

/// The quantity the planar pair's two inputs share (`length`, `angle`):
/// the planar norm's unit kind; `None` for a length and an angle, whose
/// norm is not defined ([`Mode::planar_norm_pair`]).
pub(crate) fn planar_kind(mode: Mode) -> Option<String> {
    mode.planar_norm_pair().map(|p| crate::api::units::Quantity::of(mode.vars()[p[0]]).name().to_string())
}

/// A solution with its loop residual and the limits it violates.
pub(crate) fn configuration_out(g: &Geometry, l: &Limits, s: &Solution) -> ConfigurationOut {
    let c = &s.solved.config;
    let violations: Vec<Violation> = violations(l, c)
        .into_iter()
        .map(|v| Violation {
            limit: v.kind.name().into(),
            leg: v.leg + 1,
            value: v.value,
            min: finite(v.range[0]),
            max: finite(v.range[1]),
            excess: v.excess(),
            unit: analysis::limit_unit(v.kind).into(),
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
