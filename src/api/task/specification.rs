//! The `specification` task: at one pose, the actuator tolerance that
//! guarantees a pose spec to first order (MODEL.md §11), the paper's index
//! beside it, and the exact checks of a box (MODEL.md §13): the worst case
//! and a Monte-Carlo.

use nalgebra::Vector3;

use super::super::defaults::{
    within_spec, DEFAULT_BINS, DEFAULT_DISTRIBUTION, DEFAULT_EXACT, DEFAULT_MONTE_CARLO_SAMPLES, DEFAULT_SEED,
    MAX_BINS, MAX_MONTE_CARLO_SAMPLES, MAX_SEED, MAX_TOLERANCE,
};
use super::super::error::ApiError;
use super::super::request::{DistributionName, PoseSpecInput, SpecificationTask};
use super::super::spec_response::*;
use super::super::validate;
use super::{arr3, echo, finite, mode_names, rows, solve_pose};
use crate::model::{
    exact_worst, inscribed, inverse_sensitivity, is_singular, linear_map, mode_rows, monte_carlo, Branch, Distribution,
    ExactWorst, Geometry, Inscribed, Limits, Matrix6x3, Mode, MonteCarlo, MonteCarloOptions, PoseSpec, PoseVar,
    DEFAULT_TOLERANCE,
};

const F: &str = "task.specification";

/// Why the paper's index is not an allowable tolerance (`paperIndex.note`).
pub(crate) const PAPER_INDEX_NOTE: &str = "The paper's Algorithm 2 index: the largest |δq_i| over J⁻¹ of the pose \
box of the mode inputs, i.e. the bounding box of that image in actuator space. It is not a guarantee: actuator \
errors that large, together, move the pose outside the spec. The box that guarantees the spec to first order is \
the guaranteed box s*·w (MODEL §11).";

/// A validated specification request.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Specification {
    mode: Mode,
    inputs: [f64; 3],
    branch: Option<Branch>,
    echo: PoseSpecInput,
    spec: PoseSpec,
    weights: Vector3<f64>,
    given: Option<Vector3<f64>>,
    exact: bool,
    monte_carlo: Option<MonteCarloOptions>,
}

impl Specification {
    /// Checks `t` against the robot `g`.
    ///
    /// # Errors
    /// The first field at fault, under `task.specification`.
    pub(crate) fn validate(t: &SpecificationTask, g: &Geometry) -> Result<Specification, ApiError> {
        let mode = validate::mode(&format!("{F}.mode"), &t.mode, g)?;
        let spec = validate::pose_spec(F, &t.pose_spec)?;
        let weights = validate::weights(F, t.weights)?;
        let given = match t.actuator_tolerance {
            Some(v) => {
                Some(validate::tolerance(&format!("{F}.actuatorTolerance"), Some(v), 0.0, [validate::Unit::LENGTH; 3])?)
            }
            None => None,
        };
        let monte_carlo = t.monte_carlo.map(|m| monte_carlo_options(F, &m)).transpose()?;
        Ok(Specification {
            mode,
            inputs: validate::inputs(&format!("{F}.inputs"), mode, &t.inputs)?,
            branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
            echo: t.pose_spec,
            spec,
            weights,
            given,
            exact: t.exact.unwrap_or(DEFAULT_EXACT),
            monte_carlo,
        })
    }

    /// Solves the pose, then the guaranteed tolerance and the checks.
    ///
    /// # Errors
    /// `task.specification.inputs` when no solution exists or ∂pose/∂q is
    /// undefined there, `…branch` when the named branch has none.
    pub(crate) fn run(&self, g: &Geometry, l: &Limits) -> Result<SpecificationResult, ApiError> {
        let sol = solve_pose(F, g, self.mode, self.inputs, self.branch)?;
        let c = sol.solved.config;
        let p = linear_map(g, &c).map_err(|e| ApiError::new(format!("{F}.inputs"), e.to_string()))?;
        let ins = inscribed(&p, &self.spec, &self.weights);
        let guaranteed_box = ins.box_for(&self.weights);
        let (checked, unchecked_reason) = match (self.given, guaranteed_box) {
            (Some(b), _) => (Some((b, BoxSource::Given)), None),
            (None, Some(b)) if b.max() <= MAX_TOLERANCE => (Some((b, BoxSource::Guaranteed)), None),
            (None, Some(_)) => (
                None,
                Some(format!(
                    "the guaranteed box exceeds {MAX_TOLERANCE} m; give actuatorTolerance to check a box exactly"
                )),
            ),
            (None, None) => (
                None,
                Some(
                    "the guaranteed tolerance is unbounded: no constrained component moves with the actuators to \
                     first order here; give actuatorTolerance to check a box exactly"
                        .into(),
                ),
            ),
        };
        let exact = match (&checked, self.exact) {
            (Some((b, _)), true) => Some(
                exact_worst(g, &c, b)
                    .map(|w| exact_out(&self.spec, &w))
                    .map_err(|e| ApiError::new(format!("{F}.inputs"), e.to_string()))?,
            ),
            _ => None,
        };
        let monte_carlo = match (&checked, &self.monte_carlo) {
            (Some((b, _)), Some(opts)) => Some(monte_carlo_out(&monte_carlo(g, &c, b, Some(&self.spec), opts), opts)),
            _ => None,
        };
        Ok(SpecificationResult {
            robot: echo(g, l),
            mode: mode_names(self.mode),
            inputs: self.inputs,
            branch: sol.branch.name(),
            pose: c.pose.to_array(),
            pose_jacobian: rows(&p),
            weights: arr3(&self.weights),
            pose_spec: self.echo,
            guaranteed: self.guaranteed_out(&ins, guaranteed_box),
            paper_index: self.paper_index(&p, &ins),
            checked: checked.map(|(b, source)| CheckedOut { actuator_tolerance: arr3(&b), source }),
            unchecked_reason,
            exact,
            monte_carlo,
        })
    }

    /// The spec with every component present (`null`: not constrained).
    fn guaranteed_out(&self, ins: &Inscribed, b: Option<Vector3<f64>>) -> GuaranteedOut {
        let s = finite(ins.scale);
        GuaranteedOut {
            scale: s,
            actuator_tolerance: b.map(|b| arr3(&b)),
            binding: ins.binding.map(|v| v.name().to_owned()),
            components: PoseVar::ALL
                .iter()
                .map(|&v| {
                    let spec = self.spec.get(v);
                    let linear = s.map(|s| ins.extent(v, s));
                    SpecComponentOut {
                        name: v.name().to_owned(),
                        spec,
                        per_scale: ins.per_scale[v.index()],
                        linear,
                        margin: spec.zip(linear).map(|(t, l)| t - l),
                    }
                })
                .collect(),
        }
    }

    /// The paper's index for the mode inputs' half-widths (all three
    /// constrained), through the same mode matrix and formula as an
    /// analysis.
    fn paper_index(&self, p: &Matrix6x3, ins: &Inscribed) -> Option<PaperIndexOut> {
        let vars = self.mode.vars();
        let dx = vars.map(|v| self.spec.get(v));
        let dx = Vector3::new(dx[0]?, dx[1]?, dx[2]?);
        let m = mode_rows(p, self.mode);
        let m_inv = (!is_singular(&m, DEFAULT_TOLERANCE)).then(|| m.try_inverse()).flatten();
        let max = m_inv.map(|mi| inverse_sensitivity(&mi, &dx, self.mode).max_actuator_error);
        let ratio = max
            .zip(ins.box_for(&self.weights))
            .map(|(m, b)| m.component_div(&b))
            .filter(|r| r.iter().all(|x| x.is_finite()));
        let ratio = ratio.map(|r| arr3(&r));
        Some(PaperIndexOut {
            pose_tolerance: arr3(&dx),
            max_actuator_error: max.map(|m| arr3(&m)),
            ratio,
            note: PAPER_INDEX_NOTE.to_owned(),
        })
    }
}

/// A Monte-Carlo run as a response gives it.
pub(crate) fn monte_carlo_out(mc: &MonteCarlo, opts: &MonteCarloOptions) -> MonteCarloOut {
    MonteCarloOut {
        samples: mc.samples,
        seed: opts.seed,
        distribution: match opts.distribution {
            Distribution::Uniform => DistributionName::Uniform,
            Distribution::Normal => DistributionName::Normal,
        },
        sigma: mc.sigma.map(|s| arr3(&s)),
        failed_solves: mc.failed_solves,
        components: PoseVar::ALL
            .iter()
            .zip(&mc.components)
            .map(|(v, s)| {
                let [q95, q99, q999] = s.quantiles.map(finite);
                MonteCarloComponentOut {
                    name: v.name().to_owned(),
                    mean: finite(s.mean),
                    std: finite(s.std).filter(|_| s.mean.is_finite()),
                    q95,
                    q99,
                    q999,
                    outside: s.outside,
                    histogram: HistogramOut {
                        min: s.histogram.min,
                        max: s.histogram.max,
                        counts: s.histogram.counts.clone(),
                    },
                }
            })
            .collect(),
    }
}

/// The Monte-Carlo options at `{task}.monteCarlo`, defaults filled in,
/// each bound checked.
pub(crate) fn monte_carlo_options(
    task: &str,
    m: &super::super::request::MonteCarloInput,
) -> Result<MonteCarloOptions, ApiError> {
    let f = format!("{task}.monteCarlo");
    let samples = m.samples.unwrap_or(DEFAULT_MONTE_CARLO_SAMPLES);
    if !(1..=MAX_MONTE_CARLO_SAMPLES).contains(&samples) {
        return Err(ApiError::new(
            format!("{f}.samples"),
            format!("need 1 to {MAX_MONTE_CARLO_SAMPLES} samples, got {samples}"),
        ));
    }
    let seed = m.seed.unwrap_or(DEFAULT_SEED);
    if seed > MAX_SEED {
        return Err(ApiError::new(
            format!("{f}.seed"),
            format!("need a seed from 0 to {MAX_SEED} (2⁵³ − 1), got {seed}"),
        ));
    }
    let bins = m.bins.unwrap_or(DEFAULT_BINS);
    if !(1..=MAX_BINS).contains(&bins) {
        return Err(ApiError::new(format!("{f}.bins"), format!("need 1 to {MAX_BINS} bins, got {bins}")));
    }
    let distribution = match m.distribution {
        None => DEFAULT_DISTRIBUTION,
        Some(DistributionName::Uniform) => Distribution::Uniform,
        Some(DistributionName::Normal) => Distribution::Normal,
    };
    Ok(MonteCarloOptions { samples, seed, distribution, bins })
}

/// The exact worst case `w` against the pose spec `spec`: it holds when no
/// solve failed and every constrained component's worst case is within
/// its half-width ([`within_spec`]). The sweep's check
/// at its binding cell reads the same.
pub(crate) fn exact_out(spec: &PoseSpec, w: &ExactWorst) -> ExactOut {
    let within = |x: &[f64; 6]| spec.constrained().all(|(v, t)| within_spec(x[v.index()], t));
    ExactOut {
        worst: w.worst,
        linear: w.linear,
        ratio: w.ratio,
        worst_at: w.worst_at.map(|d| arr3(&d)),
        holds: within(&w.worst) && w.failed_solves == 0,
        linear_holds: within(&w.linear),
        excess: spec.constrained().map(|(v, t)| (w.worst[v.index()] - t) / t).fold(f64::NEG_INFINITY, f64::max),
        failed_solves: w.failed_solves,
    }
}
