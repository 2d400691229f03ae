//! The `sweep` task: a grid over a workspace plane (Algorithms 1 and 2),
//! answered as a [`SweepResult`] or packed flat ([`PackedSweep`]).

use nalgebra::Vector3;

use super::super::defaults::{default_fixed_index, DEFAULT_RANK_TOLERANCE};
use super::super::error::ApiError;
use super::super::packed::PackedSweep;
use super::super::request::{ModeMatrixKind, SweepTask};
use super::super::response::{Extreme, SweepMeta, SweepResult};
use super::super::validate;
use super::{echo, finite, mode_names, planar_pair};
use crate::model::{self, sweep_with_progress, Branch, CellSpec, CellStatus, Geometry, Limits, Mode, Plane};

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
    refine_boundary: bool,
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
            refine_boundary: t.refine_boundary.unwrap_or(true),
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
        };
        let s = sweep_with_progress(&spec, &self.plane, self.refine_boundary, progress)
            .map_err(|e| ApiError::from_core(F, e))?;
        let ext = |e: &Option<model::Extreme>| e.map(|e| Extreme { value: e.value, u: e.u, v: e.v });
        let (u, v) = (self.plane.u, self.plane.v);
        let vars = self.mode.vars();
        let [iu, iv] = self.plane.swept();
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
            maximax: s.maximax.each_ref().map(ext),
            maximax_planar_norm: ext(&s.maximax_planar_norm),
            minimax: s.minimax.each_ref().map(ext),
            reachable_count: s.status.iter().filter(|c| c.reachable()).count(),
            singular_count: s.status.iter().filter(|&&c| c == CellStatus::Singular).count(),
        };
        Ok((meta, s))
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
