//! The `sweep` task: a grid over a workspace plane (Algorithms 1 and 2),
//! answered as a [`SweepResult`] or packed flat ([`PackedSweep`]).

use nalgebra::Vector3;

use super::super::defaults::{default_fixed_index, DEFAULT_RANK_TOLERANCE};
use super::super::error::ApiError;
use super::super::packed::PackedSweep;
use super::super::request::{ModeMatrixKind, SweepTask};
use super::super::response::{CoverageOut, Extreme, RefinedOut, SweepGuaranteeOut, SweepMeta, SweepResult};
use super::super::validate;
use super::{echo, finite, mode_names, planar_pair};
use crate::model::{
    self, sweep_with_progress, Branch, CellSpec, CellStatus, Geometry, Guarantee, Limits, Mode, Objective, Plane,
    PoseVar, Refinement,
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
        Ok(Sweep {
            mode,
            plane: Plane { fixed, value, u, v },
            branch: validate::branch(&format!("{F}.branch"), t.branch.as_deref())?,
            pose_rates: t.mode_matrix.unwrap_or_default() == ModeMatrixKind::PoseRates,
            actuator_tolerance: validate::actuator_tolerance(F, t.actuator_tolerance)?,
            pose_tolerance: validate::pose_tolerance(F, t.pose_tolerance)?,
            refine: Refinement {
                boundary: t.refine_boundary.unwrap_or(true),
                extremes: t.refine_extremes.unwrap_or(true),
            },
            guarantee: validate::guarantee(F, t.pose_spec.as_ref(), t.weights)?,
            require_reachable: t.require_reachable.unwrap_or(false),
        })
    }

    /// Runs the sweep: its small part and the core's per-cell arrays.
    ///
    /// # Errors
    /// `task.sweep.u` / `task.sweep.v` when the core refuses the grid.
    fn parts(
        &self,
        g: &Geometry,
        l: &Limits,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(SweepMeta, model::Sweep), ApiError> {
        let spec = CellSpec {
            geometry: g,
            limits: l,
            mode: self.mode,
            branch: self.branch,
            pose_rates: self.pose_rates,
            actuator_tolerance: self.actuator_tolerance,
            pose_tolerance: self.pose_tolerance,
            singular_tolerance: DEFAULT_RANK_TOLERANCE,
            guarantee: self.guarantee,
        };
        let s =
            sweep_with_progress(&spec, &self.plane, self.refine, progress).map_err(|e| ApiError::from_core(F, e))?;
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
            u: axis_out(u),
            v: axis_out(v),
            u_values: (0..u.count).map(|k| u.value(k)).collect(),
            v_values: (0..v.count).map(|k| v.value(k)).collect(),
            maximax: [0, 1, 2].map(|k| ext(Objective::DirectMax(k))),
            maximax_planar_norm: ext(Objective::PlanarNorm),
            minimax: [0, 1, 2].map(|k| ext(Objective::InverseMax(k))),
            reachable_count: coverage.reachable,
            singular_count: coverage.by_status[CellStatus::Singular as usize],
            guarantee: self.guarantee.map(|g| self.guaranteed(&g, &s, ext(Objective::Guaranteed), &coverage)),
            coverage,
        };
        Ok((meta, s))
    }

    /// The guaranteed tolerance over the region: the minimum of s* (refined
    /// when asked), its binding component and box, and whether the region
    /// meets `requireReachable`.
    fn guaranteed(&self, g: &Guarantee, s: &model::Sweep, min: Option<Extreme>, c: &CoverageOut) -> SweepGuaranteeOut {
        let refined = s.refined(Objective::Guaranteed);
        let binding = refined.and_then(|r| r.binding).or(s.guaranteed_binding);
        let scale = min.map(|e| e.refined.map_or(e.value, |r| r.value));
        let unreachable = c.cells - c.reachable;
        let failure = (self.require_reachable && unreachable > 0).then(|| {
            let why: Vec<String> = CellStatus::ALL
                .iter()
                .zip(&c.by_status)
                .filter(|(s, &n)| n > 0 && !s.reachable())
                .map(|(s, n)| format!("{n} {}", s.name()))
                .collect();
            format!("the region is not all reachable: {unreachable} of {} cells are not ({})", c.cells, why.join(", "))
        });
        SweepGuaranteeOut {
            min,
            binding: binding.map(|b: PoseVar| b.name().into()),
            pose_spec: PoseVar::ALL.map(|v| g.spec.get(v)),
            weights: g.weights.into(),
            actuator_tolerance: scale.map(|s| (g.weights * s).into()),
            require_reachable: self.require_reachable,
            region_ok: failure.is_none(),
            failure,
        }
    }

    /// The sweep with `null` for every undefined cell value.
    ///
    /// # Errors
    /// As [`Sweep::parts`].
    pub(crate) fn run(&self, g: &Geometry, l: &Limits, progress: &mut dyn FnMut(f64)) -> Result<SweepResult, ApiError> {
        let (meta, s) = self.parts(g, l, progress)?;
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
        })
    }

    /// The sweep packed flat; `guard` checks the meta (the packed values
    /// hold NaN for `null` by design).
    ///
    /// # Errors
    /// As [`Sweep::parts`], or the guard's error.
    pub(crate) fn run_packed(
        &self,
        g: &Geometry,
        l: &Limits,
        progress: &mut dyn FnMut(f64),
        guard: impl FnOnce(SweepMeta) -> Result<SweepMeta, ApiError>,
    ) -> Result<PackedSweep, ApiError> {
        let (meta, s) = self.parts(g, l, progress)?;
        Ok(PackedSweep::from_core(guard(meta)?, &s))
    }
}

/// The axis as the response echoes it.
fn axis_out(a: model::Axis) -> super::super::request::AxisInput {
    super::super::request::AxisInput { min: a.min, max: a.max, count: a.count }
}

/// Cells per status over the region, every status listed.
fn coverage(status: &[CellStatus]) -> CoverageOut {
    let mut by_status = vec![0; CellStatus::ALL.len()];
    for &c in status {
        by_status[c as usize] += 1;
    }
    let reachable = status.iter().filter(|c| c.reachable()).count();
    let cells = status.len();
    CoverageOut { cells, reachable, fraction: reachable as f64 / cells.max(1) as f64, by_status }
}
