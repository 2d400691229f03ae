//! The `sweep` task: a grid over a workspace plane (Algorithms 1 and 2),
//! answered as a [`SweepResult`] or packed flat ([`PackedSweep`]).

use nalgebra::Vector3;

use super::super::budget_response::{SweepBudgetCells, SweepBudgetOut};
use super::super::defaults::{
    default_fixed_index, BUDGET_SWEEP_MONTE_CARLO_SAMPLES, DEFAULT_BINS, DEFAULT_DISTRIBUTION, DEFAULT_RANK_TOLERANCE,
    DEFAULT_SEED, EXACT_CHECK_CELLS, FIRST_ORDER_RATIO_LIMIT,
};
use super::super::error::ApiError;
use super::super::packed::PackedSweep;
use super::super::request::{ModeMatrixKind, PoseSpecInput, SweepTask};
use super::super::response::{
    CheckedAt, CoverageOut, Extreme, FirstOrderCheckOut, RefinedOut, SweepGuaranteeOut, SweepMeta, SweepResult,
};
use super::super::units::mode_det_unit;
use super::super::validate;
use super::budget::{statistical_out, synthesis_out, tolerances_out, vertex_checks};
use super::specification::{exact_out, monte_carlo_out};
use super::{arr3, echo, finite, mode_names, planar_kind, planar_pair};
use crate::model::{
    self, assemble, error_jacobian, exact_worst, linear_map, monte_carlo_sources, solve_branch, source_jacobian,
    sweep_cached, sweep_part, sweep_with_progress, Branch, Budget, CellSpec, CellStatus, ExactWorst, Geometry,
    Guarantee, Limits, Mode, MonteCarloOptions, Objective, Plane, PoseVar, Refinement, SweepCache, SweepPart, GROUPS,
};

const F: &str = "task.sweep";

/// A validated sweep request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sweep {
    mode: Mode,
    plane: Plane,
    branch: Option<Branch>,
    /// The pose-rate (true) or twist (false) mode matrix.
    pose_rates: bool,
    actuator_tolerance: Vector3<f64>,
    pose_tolerance: Vector3<f64>,
    refine: Refinement,
    guarantee: Option<Guarantee>,
    require_reachable: bool,
    exact_checks: bool,
    budget: Option<Budget>,
    /// Threads to sweep the rows on.
    threads: usize,
}

impl Sweep {
    /// Checks `t` against the robot `g`: the fixed input and both axes are
    /// values of their pose variables (`validate::pose_value`).
    ///
    /// # Errors
    /// The first field at fault, under `task.sweep`.
    pub(crate) fn validate(t: &SweepTask, g: &Geometry) -> Result<Sweep, ApiError> {
        let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
        let fixed = match t.fixed_index {
            Some(k) => validate::input_index(&format!("{F}.fixedIndex"), k)?,
            None => default_fixed_index(mode)
                .ok_or_else(|| ApiError::new(format!("{F}.fixedIndex"), "required when z is not an input"))?,
        };
        let vars = mode.vars();
        let value = validate::pose_value(&format!("{F}.fixedValue"), vars[fixed], t.fixed_value)?;
        // Which inputs u and v are: the plane's, whatever its axes.
        let any = model::Axis { min: 0.0, max: 1.0, count: 2 };
        let [iu, iv] = Plane { fixed, value, u: any, v: any }.swept();
        let u = validate::axis(&format!("{F}.u"), vars[iu], &t.u)?;
        let v = validate::axis(&format!("{F}.v"), vars[iv], &t.v)?;
        let guarantee = validate::guarantee(F, t.pose_spec.as_ref(), t.weights)?;
        let budget = match &t.budget {
            Some(b) => Some(validate::budget(
                &format!("{F}.budget"),
                g,
                &b.tolerances,
                b.free.as_deref(),
                guarantee.map(|gu| gu.spec),
            )?),
            None => None,
        };
        Ok(Sweep {
            mode,
            plane: Plane { fixed, value, u, v },
            branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
            pose_rates: t.mode_matrix.unwrap_or_default() == ModeMatrixKind::PoseRates,
            actuator_tolerance: validate::actuator_tolerance(F, t.actuator_tolerance)?,
            pose_tolerance: validate::pose_tolerance(F, mode, t.pose_tolerance)?,
            refine: Refinement {
                boundary: t.refine_boundary.unwrap_or(true),
                extremes: t.refine_extremes.unwrap_or(true),
            },
            guarantee,
            budget,
            require_reachable: t.require_reachable.unwrap_or(false),
            exact_checks: t.exact_checks.unwrap_or(true),
            threads: validate::threads(&format!("{F}.threads"), t.threads)?,
        })
    }

    /// What every cell of this sweep computes, on robot `g` within `l`.
    pub(crate) fn cell_spec<'a>(&'a self, g: &'a Geometry, l: &'a Limits) -> CellSpec<'a> {
        CellSpec {
            geometry: g,
            limits: l,
            mode: self.mode,
            branch: self.branch,
            pose_rates: self.pose_rates,
            actuator_tolerance: self.actuator_tolerance,
            pose_tolerance: self.pose_tolerance,
            singular_tolerance: DEFAULT_RANK_TOLERANCE,
            guarantee: self.guarantee,
            budget: self.budget.as_ref(),
            conditioning: false,
        }
    }

    /// The swept plane.
    pub(crate) fn plane(&self) -> Plane {
        self.plane
    }

    /// The mode.
    pub(crate) fn mode(&self) -> Mode {
        self.mode
    }

    /// The guarantee asked for, if any.
    pub(crate) fn guarantee(&self) -> Option<Guarantee> {
        self.guarantee
    }

    /// Part `index` of `of` of this sweep's cells ([`model::sweep_part`]),
    /// as plain numbers for another worker to assemble.
    ///
    /// # Errors
    /// `task.sweep.u` / `task.sweep.v` when the core refuses the grid;
    /// `part` unless `index < of`.
    pub(crate) fn part(&self, g: &Geometry, l: &Limits, index: usize, of: usize) -> Result<Vec<f64>, ApiError> {
        let part = sweep_part(&self.cell_spec(g, l), &self.plane, index, of).map_err(|e| match e {
            model::Error::InvalidPart { reason } => ApiError::new("part", reason),
            e => ApiError::from_core(F, e),
        })?;
        Ok(part.to_values())
    }

    /// Runs the sweep: its small part and the core's per-cell arrays, the
    /// cells evaluated here (on `self.threads`; with `cache`, from and
    /// into it on one thread: [`model::sweep_cached`]) or, given
    /// `parts`, assembled from them ([`model::assemble`]).
    ///
    /// # Errors
    /// `task.sweep.u` / `task.sweep.v` when the core refuses the grid;
    /// `parts[k]` when a part is not one of this sweep, `parts` when a
    /// block is missing or twice.
    fn parts(
        &self,
        g: &Geometry,
        l: &Limits,
        parts: Option<&[Vec<f64>]>,
        progress: &mut dyn FnMut(f64),
        cache: Option<&mut SweepCache>,
    ) -> Result<(SweepMeta, model::Sweep), ApiError> {
        let spec = self.cell_spec(g, l);
        let part_error = |field: String, e: model::Error| match e {
            model::Error::InvalidPart { reason } => ApiError::new(field, reason),
            e => ApiError::from_core(F, e),
        };
        let s = match (parts, cache) {
            (None, Some(cache)) => sweep_cached(&spec, &self.plane, self.refine, self.threads, progress, cache)
                .map_err(|e| ApiError::from_core(F, e))?,
            (None, _) => sweep_with_progress(&spec, &self.plane, self.refine, self.threads, progress)
                .map_err(|e| ApiError::from_core(F, e))?,
            (Some(values), _) => {
                let parts = values
                    .iter()
                    .enumerate()
                    .map(|(k, v)| {
                        SweepPart::from_values(&spec, &self.plane, v).map_err(|e| part_error(format!("parts[{k}]"), e))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                assemble(&spec, &self.plane, self.refine, &parts, progress)
                    .map_err(|e| part_error("parts".into(), e))?
            }
        };
        let ext = |o: Objective| {
            s.extreme(o).map(|e| Extreme {
                value: e.value,
                u: e.u,
                v: e.v,
                refined: s.refined(o).map(|r| RefinedOut {
                    value: r.extreme.value,
                    u: r.extreme.u,
                    v: r.extreme.v,
                    evaluations: r.evaluations,
                }),
            })
        };
        let (u, v) = (self.plane.u, self.plane.v);
        let vars = self.mode.vars();
        let [iu, iv] = self.plane.swept();
        let coverage = coverage(&s.status);
        let meta = SweepMeta {
            robot: echo(g, l),
            mode: mode_names(self.mode),
            fixed_index: self.plane.fixed,
            fixed_value: self.plane.value,
            axis_names: [vars[iu].name().into(), vars[iv].name().into()],
            planar_pair: planar_pair(self.mode),
            planar_kind: planar_kind(self.mode),
            det_unit: mode_det_unit(self.mode),
            u: axis_out(u),
            v: axis_out(v),
            u_values: (0..u.count).map(|k| u.value(k)).collect(),
            v_values: (0..v.count).map(|k| v.value(k)).collect(),
            maximax: [0, 1, 2].map(|k| ext(Objective::DirectMax(k))),
            maximax_planar_norm: ext(Objective::PlanarNorm),
            minimax: [0, 1, 2].map(|k| ext(Objective::InverseMax(k))),
            reachable_count: coverage.reachable,
            singular_count: coverage.by_status[CellStatus::Singular as usize],
            guarantee: self.guarantee.map(|gu| self.guaranteed(g, &gu, &s, ext(Objective::Guaranteed), &coverage)),
            first_order_checks: if self.exact_checks { self.first_order_checks(g, &s) } else { Vec::new() },
            coverage,
            budget: self.budget.as_ref().zip(s.budget.as_ref()).map(|(b, sb)| self.budget_out(g, b, sb)),
        };
        Ok((meta, s))
    }

    /// The guaranteed tolerance over the region: the minimum of s* (refined
    /// when asked), its binding component and box, and whether the region
    /// meets `requireReachable`. A region that does not has no guaranteed
    /// box (nor binding, nor exact check of one): the minimum over its
    /// reachable cells stays, for information.
    fn guaranteed(
        &self,
        robot: &Geometry,
        g: &Guarantee,
        s: &model::Sweep,
        min: Option<Extreme>,
        c: &CoverageOut,
    ) -> SweepGuaranteeOut {
        let refined = s.refined(Objective::Guaranteed);
        let binding = refined.and_then(|r| r.binding).or(s.guaranteed_binding);
        let failure = self.region_failure(c.cells, c.reachable, &c.by_status);
        let scale = min.filter(|_| failure.is_none()).map(|e| e.refined.map_or(e.value, |r| r.value));
        let at = min.map(|e| e.refined.map_or((e.u, e.v), |r| (r.u, r.v)));
        let exact = match (at, scale) {
            (Some((u, v)), Some(sc)) if self.exact_checks => {
                self.exact_at(robot, u, v, &(g.weights * sc)).map(|w| exact_out(&g.spec, &w))
            }
            _ => None,
        };
        SweepGuaranteeOut {
            exact,
            min,
            binding: binding.filter(|_| failure.is_none()).map(|b: PoseVar| b.name().into()),
            pose_spec: pose_spec_echo(&g.spec),
            weights: g.weights.into(),
            actuator_tolerance: scale.map(|s| (g.weights * s).into()),
            require_reachable: self.require_reachable,
            region_ok: failure.is_none(),
            failure,
        }
    }

    /// Why the region fails the spec under `requireReachable` (some of its
    /// `cells` are not reachable), from the cells per status; `None`
    /// when it does not fail.
    pub(crate) fn region_failure(&self, cells: usize, reachable: usize, by_status: &[usize]) -> Option<String> {
        let unreachable = cells - reachable;
        (self.require_reachable && unreachable > 0).then(|| {
            let why: Vec<String> = CellStatus::ALL
                .iter()
                .zip(by_status)
                .filter(|(s, &n)| n > 0 && !s.reachable())
                .map(|(s, n)| format!("{n} {}", s.name()))
                .collect();
            format!("the region is not all reachable: {unreachable} of {cells} cells are not ({})", why.join(", "))
        })
    }

    /// The budget over the region: the maximax per component, the
    /// synthesis's scale and where it binds, and its exact checks there (a
    /// vertex check per constrained component and a Monte-Carlo over every
    /// source, with `exactChecks`).
    fn budget_out(&self, g: &Geometry, b: &Budget, sb: &model::SweepBudget) -> SweepBudgetOut {
        let ext = |e: Option<model::Extreme>| e.map(|e| Extreme { value: e.value, u: e.u, v: e.v, refined: None });
        let synthesis = b.synthesis.map(|_| {
            let s = [0, 1].map(|k| (sb.scale_min[k].map_or(f64::INFINITY, |e| e.value), sb.binding[k]));
            synthesis_out(b, s, sb.scale_min.map(ext))
        });
        let checks = match (b.synthesis, sb.scale_min[0]) {
            (Some(syn), Some(at)) if self.exact_checks => {
                let c = solve_branch(g, self.mode, self.plane.inputs(at.u, at.v), self.branch).ok();
                c.map(|c| c.solved.config).and_then(|c| {
                    let sj = source_jacobian(&linear_map(g, &c).ok()?, &error_jacobian(g, &c).ok()?);
                    let tol = b.scaled(at.value);
                    let opts = MonteCarloOptions {
                        samples: BUDGET_SWEEP_MONTE_CARLO_SAMPLES,
                        seed: DEFAULT_SEED,
                        distribution: DEFAULT_DISTRIBUTION,
                        bins: DEFAULT_BINS,
                    };
                    let mc = monte_carlo_sources(g, &c, &tol, Some(&syn.spec), &opts);
                    Some((vertex_checks(g, &c, &sj, &tol, &syn.spec), monte_carlo_out(&mc, &opts)))
                })
            }
            _ => None,
        };
        let (exact, monte_carlo) = checks.unzip();
        SweepBudgetOut {
            tolerances: tolerances_out(&b.tolerances),
            groups: GROUPS.iter().map(|g| g.name.into()).collect(),
            maximax: sb.maximax[0].map(ext),
            maximax_statistical: sb.maximax[1].map(ext),
            statistical: statistical_out(),
            synthesis,
            exact,
            monte_carlo,
        }
    }

    /// The exact worst case over the box `tol` at (u, v) on the sweep's
    /// branch (`None` where there is no solution or no linear map).
    fn exact_at(&self, g: &Geometry, u: f64, v: f64, tol: &Vector3<f64>) -> Option<ExactWorst> {
        let c = solve_branch(g, self.mode, self.plane.inputs(u, v), self.branch).ok()?.solved.config;
        exact_worst(g, &c, tol).ok()
    }

    /// The exact checks of the first-order figures: the guaranteed box at
    /// its minimum, the sweep's actuator box at the direct extremes, and at
    /// most [`EXACT_CHECK_CELLS`] cells next to an IKS or a fold.
    fn first_order_checks(&self, g: &Geometry, s: &model::Sweep) -> Vec<FirstOrderCheckOut> {
        let vars = self.mode.vars();
        let point = |o: Objective| s.refined(o).map(|r| r.extreme).or(s.extreme(o)).map(|e| (e.u, e.v));
        let mut checks: Vec<Check> = Vec::new();
        if let (Some(gu), Some(at)) = (&self.guarantee, point(Objective::Guaranteed)) {
            let scale =
                s.refined(Objective::Guaranteed).map_or(s.guaranteed_min.map(|e| e.value), |r| Some(r.extreme.value));
            if let Some(sc) = scale {
                let constrained = gu.spec.constrained().map(|(v, _)| v).collect();
                checks.push((CheckedAt::Guarantee, at, gu.weights * sc, constrained));
            }
        }
        let dq = self.actuator_tolerance;
        for (k, &var) in vars.iter().enumerate() {
            if let Some(at) = point(Objective::DirectMax(k)) {
                checks.push((CheckedAt::Maximax(k), at, dq, vec![var]));
            }
        }
        if let Some(at) = point(Objective::PlanarNorm) {
            let pair = self.mode.planar_pair().map(|k| vars[k]).to_vec();
            checks.push((CheckedAt::MaximaxPlanarNorm, at, dq, pair));
        }
        for (name, k) in self.near_cells(s) {
            let (iu, iv) = (k % self.plane.u.count, k / self.plane.u.count);
            let at = (self.plane.u.value(iu), self.plane.v.value(iv));
            checks.push((name, at, dq, vars.to_vec()));
        }
        checks
            .into_iter()
            .map(|(at, (u, v), tol, components)| {
                let w = self.exact_at(g, u, v, &tol);
                let ratio =
                    w.as_ref().and_then(|w| components.iter().filter_map(|c| w.ratio[c.index()]).reduce(f64::max));
                // A component whose linear bound vanishes while its exact
                // error does not (at an IKS: second order) has an unbounded
                // ratio.
                let unbounded = w.as_ref().is_none_or(|w| {
                    let scale = w.linear.iter().copied().fold(0.0, f64::max);
                    components.iter().any(|c| w.ratio[c.index()].is_none() && w.worst[c.index()] > 1e-6 * scale)
                });
                let solved = w.as_ref().is_some_and(|w| w.failed_solves == 0);
                FirstOrderCheckOut {
                    at: at.name(),
                    u,
                    v,
                    actuator_tolerance: arr3(&tol),
                    components: components.iter().map(|c| c.name().into()).collect(),
                    ratio: ratio.filter(|_| !unbounded),
                    reliable: solved && !unbounded && ratio.is_none_or(|r| r <= FIRST_ORDER_RATIO_LIMIT),
                }
            })
            .collect()
    }

    /// Reachable cells next to an IKS (status `singular`) or to a cell
    /// without a solution (a fold of the branch), at most
    /// [`EXACT_CHECK_CELLS`], spread evenly over them.
    fn near_cells(&self, s: &model::Sweep) -> Vec<(CheckedAt, usize)> {
        let (nu, nv) = (self.plane.u.count, self.plane.v.count);
        let status = |iu: usize, iv: usize| (iu < nu && iv < nv).then(|| s.status[iv * nu + iu]);
        let mut near = Vec::new();
        for k in 0..s.status.len() {
            let (iu, iv) = (k % nu, k / nu);
            if !s.status[k].reachable() {
                continue;
            }
            let around = [(iu.wrapping_sub(1), iv), (iu + 1, iv), (iu, iv.wrapping_sub(1)), (iu, iv + 1)];
            let next_to = |c: CellStatus| around.iter().any(|&(a, b)| status(a, b) == Some(c));
            if s.status[k] == CellStatus::Singular || next_to(CellStatus::Singular) {
                near.push((CheckedAt::NearSingular, k));
            } else if next_to(CellStatus::NoSolution) {
                near.push((CheckedAt::NearFold, k));
            }
        }
        let step = near.len().div_ceil(EXACT_CHECK_CELLS).max(1);
        near.into_iter().step_by(step).collect()
    }

    /// The sweep with `null` for every undefined cell value.
    ///
    /// # Errors
    /// As [`Sweep::parts`].
    pub(crate) fn run(&self, g: &Geometry, l: &Limits, progress: &mut dyn FnMut(f64)) -> Result<SweepResult, ApiError> {
        let (meta, s) = self.parts(g, l, None, progress, None)?;
        let opt = |v: &Vec<f64>| v.iter().map(|&x| finite(x)).collect::<Vec<_>>();
        Ok(SweepResult {
            meta,
            status: s.status.iter().map(|&c| c as u8).collect(),
            det: opt(&s.det),
            direct_max: s.direct_max.each_ref().map(opt),
            planar_norm: opt(&s.planar_norm),
            direct_volume: opt(&s.direct_volume),
            inverse_max: s.inverse_max.each_ref().map(opt),
            inverse_volume: opt(&s.inverse_volume),
            guaranteed: opt(&s.guaranteed),
            budget_cells: s.budget.as_ref().map(|b| SweepBudgetCells {
                worst: b.worst.each_ref().map(opt),
                statistical: b.statistical.each_ref().map(opt),
                dominant: b.dominant.clone(),
                scale: b.scale.each_ref().map(opt),
            }),
        })
    }

    /// The sweep packed flat; `guard` checks the meta (the packed values
    /// hold NaN for `null` by design).
    ///
    /// # Errors
    /// As [`Sweep::parts`], or the guard's error.
    /// [`Sweep::run`] packed flat; with `parts`, assembled from them, else
    /// with `cache` as [`Sweep::parts`] uses it.
    pub(crate) fn run_packed(
        &self,
        g: &Geometry,
        l: &Limits,
        parts: Option<&[Vec<f64>]>,
        progress: &mut dyn FnMut(f64),
        cache: Option<&mut SweepCache>,
        guard: impl FnOnce(SweepMeta) -> Result<SweepMeta, ApiError>,
    ) -> Result<PackedSweep, ApiError> {
        let (meta, s) = self.parts(g, l, parts, progress, cache)?;
        Ok(PackedSweep::from_core(guard(meta)?, &s))
    }
}

/// One exact check to make: what it is, the point (u, v), the actuator box
/// and the pose components whose ratio counts.
type Check = (CheckedAt, (f64, f64), Vector3<f64>, Vec<PoseVar>);

/// The pose spec as a response echoes it: every component, `null` where
/// not constrained.
fn pose_spec_echo(spec: &model::PoseSpec) -> PoseSpecInput {
    let [x, y, z, alpha, beta, gamma] = PoseVar::ALL.map(|v| spec.get(v));
    PoseSpecInput { x, y, z, alpha, beta, gamma }
}

/// The axis as the response echoes it.
fn axis_out(a: model::Axis) -> super::super::request::AxisInput {
    super::super::request::AxisInput { min: a.min, max: a.max, count: a.count }
}

/// Cells per status over the region, every status listed.
fn coverage(status: &[CellStatus]) -> CoverageOut {
    let by_status = CellStatus::counts(status);
    let reachable = status.iter().filter(|c| c.reachable()).count();
    let cells = status.len();
    CoverageOut { cells, reachable, fraction: reachable as f64 / cells.max(1) as f64, by_status: by_status.to_vec() }
}
