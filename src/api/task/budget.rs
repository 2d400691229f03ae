//! The `budget` task: at one pose, the first-order pose error of every
//! error source (the actuators and the 39 part parameters, MODEL.md §12),
//! worst case and statistical, each group's contribution ranked, the
//! tolerance synthesis, and its exact checks. The pieces a sweep's budget
//! shares live here too.

use super::super::budget_response::*;
use super::super::defaults::{within_spec, BUDGET_SWEEP_MONTE_CARLO_SAMPLES};
use super::super::error::ApiError;
use super::super::request::{BudgetTask, PoseSpecInput};
use super::super::response::Extreme;
use super::super::validate;
use super::specification::{monte_carlo_options, monte_carlo_out};
use super::{echo, mode_names, rows, solve_pose};
use crate::model::{
    box_max, error_jacobian, exact_error, first_order_ratio, linear_map, monte_carlo_sources, source_group,
    source_jacobian, source_leg, Branch, Budget, Configuration, Error, Geometry, Limits, Matrix6x42, Mode,
    MonteCarloOptions, PoseBudget, PoseSpec, PoseVar, SourceVector, GROUPS, MAX_DEVIATION, SOURCE_COUNT,
    STATISTICAL_COVERAGE, UNIFORM_SIGMA_PER_TOLERANCE,
};

const F: &str = "task.budget";

/// What `statistical.note` says.
const STATISTICAL_NOTE: &str = "Every source independent and uniform in its box (σ = tolerance/√3); the bound is \
3σ of the summed first-order error, about 99.7 % when many sources add (central limit), capped at the worst case \
(which 3σ exceeds when one or two sources dominate). Not a guarantee: the worst case is.";

/// A validated budget request.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BudgetAtPose {
    mode: Mode,
    inputs: [f64; 3],
    branch: Option<Branch>,
    budget: Budget,
    spec: Option<PoseSpec>,
    echo: Option<PoseSpecInput>,
    exact: bool,
    monte_carlo: Option<MonteCarloOptions>,
}

impl BudgetAtPose {
    /// Checks `t` against the robot `g`.
    ///
    /// # Errors
    /// The first field at fault, under `task.budget`.
    pub(crate) fn validate(t: &BudgetTask, g: &Geometry) -> Result<BudgetAtPose, ApiError> {
        let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
        let spec = t.pose_spec.as_ref().map(|p| validate::pose_spec(F, p)).transpose()?;
        Ok(BudgetAtPose {
            mode,
            inputs: validate::inputs(&format!("{F}.inputs"), mode, &t.inputs)?,
            branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
            budget: validate::budget(F, g, &t.tolerances, t.free.as_deref(), spec)?,
            spec,
            echo: t.pose_spec,
            exact: t.exact.unwrap_or(true),
            monte_carlo: t.monte_carlo.map(|m| monte_carlo_options(F, &m)).transpose()?,
        })
    }

    /// Solves the pose, then the budget.
    ///
    /// # Errors
    /// `task.budget.inputs` when no solution exists or the Jacobians are
    /// undefined there, `…branch` when the named branch has none.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits) -> Result<BudgetResult, ApiError> {
        let sol = solve_pose(F, g, self.mode, self.inputs, self.branch)?;
        let c = sol.solved.config;
        let at_inputs = |e: Error| ApiError::new(format!("{F}.inputs"), e.to_string());
        let j = linear_map(g, &c).map_err(at_inputs)?;
        let gm = error_jacobian(g, &c).map_err(at_inputs)?;
        let sj = source_jacobian(&j, &gm);
        let b = self.budget.at(&sj);
        let synthesis = b.synthesis.map(|s| synthesis_out(&self.budget, s.map(|i| (i.scale, i.binding)), [None, None]));
        // The checks run at the tolerances the answer recommends: the
        // worst-case synthesis's where there is one, else the given ones.
        let checked = match b.synthesis {
            Some([w, _]) if w.scale.is_finite() => self.budget.scaled(w.scale),
            _ => self.budget.tolerances,
        };
        let exact = match self.spec {
            Some(spec) if self.exact => Some(vertex_checks(g, &c, &sj, &checked, &spec)),
            _ => None,
        };
        let monte_carlo = self
            .monte_carlo
            .map(|o| monte_carlo_out(&monte_carlo_sources(g, &c, &checked, self.spec.as_ref(), &o), &o));
        Ok(BudgetResult {
            robot: echo(g, l),
            mode: mode_names(self.mode),
            inputs: self.inputs,
            branch: sol.branch.name(),
            pose: c.pose.to_array(),
            pose_jacobian: rows(&j),
            error_jacobian: rows(&gm),
            parameters: (3..SOURCE_COUNT).map(source_out).collect(),
            groups: groups_out(&self.budget.tolerances, &b),
            components: components_out(&b, self.spec.as_ref()),
            statistical: statistical_out(),
            pose_spec: self.echo,
            synthesis,
            exact,
            monte_carlo,
        })
    }
}

/// Error source `k` (a column of [J | G]).
fn source_out(k: usize) -> SourceOut {
    SourceOut { group: GROUPS[source_group(k)].name.into(), leg: source_leg(k).map(|i| i + 1) }
}

fn unit(g: usize) -> &'static str {
    if GROUPS[g].angle {
        "rad"
    } else {
        "m"
    }
}

/// Group `g`'s tolerances in `tol`: per leg, or the tool's one.
fn group_tolerance(tol: &SourceVector, g: usize) -> Vec<f64> {
    crate::model::group_sources(g).map(|p| tol[p]).collect()
}

/// Every group's tolerance in `tol`.
pub(crate) fn tolerances_out(tol: &SourceVector) -> Vec<GroupToleranceOut> {
    (0..GROUPS.len())
        .map(|g| GroupToleranceOut { name: GROUPS[g].name.into(), tolerance: group_tolerance(tol, g) })
        .collect()
}

fn groups_out(tol: &SourceVector, b: &PoseBudget) -> Vec<GroupBudgetOut> {
    GROUPS
        .iter()
        .enumerate()
        .map(|(g, group)| GroupBudgetOut {
            name: group.name.into(),
            label: group.label.into(),
            unit: unit(g).into(),
            tolerance: group_tolerance(tol, g),
            contribution: b.groups[g],
        })
        .collect()
}

fn components_out(b: &PoseBudget, spec: Option<&PoseSpec>) -> Vec<ComponentBudgetOut> {
    let statistical = b.statistical();
    PoseVar::ALL
        .iter()
        .map(|&v| {
            let k = v.index();
            let t = spec.and_then(|s| s.get(v));
            let mut ranking: Vec<RankOut> = (0..GROUPS.len())
                .filter(|&g| b.groups[g][k] > 0.0)
                .map(|g| RankOut {
                    group: GROUPS[g].name.into(),
                    label: GROUPS[g].label.into(),
                    contribution: b.groups[g][k],
                    share: b.groups[g][k] / b.worst[k],
                })
                .collect();
            ranking.sort_by(|a, b| b.contribution.total_cmp(&a.contribution));
            ComponentBudgetOut {
                name: v.name().into(),
                unit: if v.is_angle() { "rad" } else { "m" }.into(),
                worst: b.worst[k],
                sigma: b.sigma[k],
                statistical: statistical[k],
                spec: t,
                holds: t.map(|t| b.worst[k] <= t),
                holds_statistical: t.map(|t| statistical[k] <= t),
                dominant: b.dominant[k].map(|g| GROUPS[g].name.into()),
                ranking,
            }
        })
        .collect()
}

/// The statistical assumptions, stated.
pub(crate) fn statistical_out() -> StatisticalOut {
    StatisticalOut {
        distribution: "uniform".into(),
        sigma_per_tolerance: UNIFORM_SIGMA_PER_TOLERANCE,
        coverage: STATISTICAL_COVERAGE,
        note: STATISTICAL_NOTE.into(),
    }
}

/// A synthesis's result from its scale and binding component, worst case
/// and statistical (`at`: where each binds over a sweep). An unbounded
/// scale (no free source moves a constrained component) binds nowhere:
/// the scale's rules give it no binding component and no place.
pub(crate) fn synthesis_out(budget: &Budget, s: [(f64, Option<PoseVar>); 2], at: [Option<Extreme>; 2]) -> SynthesisOut {
    let free = budget.synthesis.map(|x| x.free).unwrap_or([false; SOURCE_COUNT]);
    let [worst_case, statistical] = [0, 1].map(|k| {
        let (scale, binding) = s[k];
        SynthesisScaleOut {
            scale: scale.is_finite().then_some(scale),
            feasible: scale > 0.0,
            binding: binding.map(|v| v.name().into()),
            at: at[k],
            tolerances: tolerances_out(&if scale.is_finite() { budget.scaled(scale) } else { budget.tolerances }),
        }
    });
    SynthesisOut {
        free: (0..GROUPS.len())
            .filter(|&g| crate::model::group_sources(g).any(|p| free[p]))
            .map(|g| GROUPS[g].name.into())
            .collect(),
        worst_case,
        statistical,
    }
}

/// Most passes of [`vertex_checks`]' sign flips.
const FLIP_PASSES: usize = 4;
/// Up to this many sources without a first-order sign, [`vertex_checks`]
/// tries every sign of them (2⁶ vertices on each side).
const EXHAUSTIVE_SIGNS: usize = 6;

/// Per constrained component of `spec`, the largest exact |error| at the
/// first-order worst vertices of the tolerances `tol`, solved on the built
/// machine ([`exact_error`]): every source at ± its tolerance, signed as
/// its coefficient in [J | G] `sj`, and the opposite vertex (both have the
/// linear bound; the larger |error| of the two adds the second-order term
/// to it whatever its sign), with the signs of the sources that have no
/// first-order coefficient searched. `None` when a vertex does not solve.
pub(crate) fn vertex_checks(
    g: &Geometry,
    c: &Configuration,
    sj: &Matrix6x42,
    tol: &SourceVector,
    spec: &PoseSpec,
) -> Vec<VertexCheckOut> {
    let worst = box_max(sj, tol);
    spec.constrained()
        .map(|(v, t)| {
            let k = v.index();
            let e = SourceVector::from_fn(|p, _| tol[p] * sj[(k, p)].signum());
            let linear = worst[k];
            let at = |e: &SourceVector| exact_error(g, c, e).map(|x| x[k].abs());
            // A source that does not move the component to first order
            // has no sign to take: every sign of up to EXHAUSTIVE_SIGNS of
            // them is tried (their second-order terms), more of them are
            // flipped one at a time, kept where the error grows, in passes
            // until none does (at most FLIP_PASSES).
            let unsigned: Vec<usize> =
                (0..tol.len()).filter(|&p| tol[p] > 0.0 && (sj[(k, p)] * tol[p]).abs() <= 1e-9 * linear).collect();
            let signed = |mut v: SourceVector, bits: usize| {
                for (i, &p) in unsigned.iter().enumerate() {
                    if bits >> i & 1 == 1 {
                        v[p] = -v[p];
                    }
                }
                v
            };
            let combos = if unsigned.len() <= EXHAUSTIVE_SIGNS { 1 << unsigned.len() } else { 1 };
            let mut best: Option<(f64, SourceVector)> = None;
            let mut failed = false;
            for start in [e, -e] {
                for bits in 0..combos {
                    let v = signed(start, bits);
                    match at(&v) {
                        Some(x) if best.is_none_or(|(b, _)| x > b) => best = Some((x, v)),
                        Some(_) => {}
                        None => failed = true,
                    }
                }
            }
            if let (1, Some((mut b, mut v))) = (combos, best) {
                for _ in 0..FLIP_PASSES {
                    let mut grew = false;
                    for &p in &unsigned {
                        let mut f = v;
                        f[p] = -f[p];
                        if let Some(x) = at(&f).filter(|&x| x > b) {
                            (b, v, grew) = (x, f, true);
                        }
                    }
                    if !grew {
                        break;
                    }
                }
                best = Some((b, v));
            }
            let exact = best.filter(|_| !failed).map(|(x, _)| x);
            VertexCheckOut {
                component: v.name().into(),
                linear,
                exact,
                ratio: exact.and_then(|x| first_order_ratio(x, linear)),
                spec: Some(t),
                holds: exact.map(|x| within_spec(x, t)),
            }
        })
        .collect()
}

/// What `describe` says of the error sources.
pub(crate) fn budget_info() -> BudgetInfo {
    let [max_length_fraction, max_angle] = MAX_DEVIATION;
    BudgetInfo {
        groups: GROUPS
            .iter()
            .map(|g| GroupInfo {
                name: g.name.into(),
                label: g.label.into(),
                kind: if g.angle { "angle" } else { "length" }.into(),
                per_leg: g.per_leg,
            })
            .collect(),
        max_length_fraction,
        max_angle,
        statistical: statistical_out(),
        sweep_monte_carlo_samples: BUDGET_SWEEP_MONTE_CARLO_SAMPLES,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PARAMETER_COUNT;

    #[test]
    fn every_parameter_has_a_column_name() {
        let names: Vec<SourceOut> = (3..SOURCE_COUNT).map(source_out).collect();
        assert_eq!(names.len(), PARAMETER_COUNT);
        assert_eq!((names[0].group.as_str(), names[0].leg), ("basePoint.radial", Some(1)));
        assert_eq!((names[38].group.as_str(), names[38].leg), ("tool.z", None));
    }
}
