//! Workspace limits (MODEL.md §9) and sweeps over a workspace plane
//! (Algorithms 1 and 2 of the paper).
//!
//! A sweep never fails as a whole: each cell gets a [`CellStatus`], and the
//! per-cell metrics are NaN where the status says there is no value (the
//! api maps NaN to `null`).

use nalgebra::{Matrix3, Vector3};

use super::closure::Configuration;
use super::error::Error;
use super::geometry::{Geometry, Limits};
use super::inverse::solve_branch;
use super::jacobian::{jdjm, mode_matrix, LegVectors};
use super::mode::Mode;
use super::sensitivity;

/// Which limit a configuration violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Actuator stroke q_min ≤ q_i ≤ q_max.
    Stroke,
    /// Passive prismatic range b_min ≤ b_i ≤ b_max.
    BranchLength,
    /// Spherical-joint cone: angle(z_B, m) ≤ max tilt.
    Tilt,
}

impl LimitKind {
    /// JSON name: `stroke`, `branchLength`, `tilt`.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Stroke => "stroke",
            LimitKind::BranchLength => "branchLength",
            LimitKind::Tilt => "tilt",
        }
    }
}

/// One violated limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Which limit.
    pub kind: LimitKind,
    /// Leg, 0-based.
    pub leg: usize,
    /// The offending value (m or rad).
    pub value: f64,
    /// Allowed range (may be infinite).
    pub range: [f64; 2],
}

/// Angle between the rod axis z_B and the MS normal m = R z_B: acos(cos α cos β).
pub fn tilt(c: &Configuration) -> f64 {
    (c.pose.alpha.cos() * c.pose.beta.cos()).clamp(-1.0, 1.0).acos()
}

/// Every limit that `c` violates, stroke first, then branch length, tilt.
pub fn violations(limits: &Limits, c: &Configuration) -> Vec<Violation> {
    let mut out = Vec::new();
    let outside = |v: f64, r: [f64; 2]| !(v >= r[0] && v <= r[1]);
    for i in 0..3 {
        if outside(c.q[i], limits.stroke) {
            out.push(Violation { kind: LimitKind::Stroke, leg: i, value: c.q[i], range: limits.stroke });
        }
    }
    for i in 0..3 {
        if outside(c.b[i], limits.branch_length) {
            out.push(Violation { kind: LimitKind::BranchLength, leg: i, value: c.b[i], range: limits.branch_length });
        }
    }
    let t = tilt(c);
    if t > limits.max_tilt {
        for leg in 0..3 {
            out.push(Violation { kind: LimitKind::Tilt, leg, value: t, range: [0.0, limits.max_tilt] });
        }
    }
    out
}

/// The state of one sweep cell. The discriminant is the JSON status code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum CellStatus {
    /// Reachable and regular.
    Reachable = 0,
    /// Reachable at an IKS of the mode (inverse metrics unbounded).
    Singular = 1,
    /// No inverse-position solution on the branch.
    NoSolution = 2,
    /// Outside the actuator stroke.
    Stroke = 3,
    /// Outside the passive prismatic range.
    BranchLength = 4,
    /// Outside the spherical-joint cone.
    Tilt = 5,
    /// JDJM undefined (direct singularity).
    DirectSingular = 6,
}

impl CellStatus {
    /// True for cells that carry metrics.
    pub fn reachable(self) -> bool {
        matches!(self, CellStatus::Reachable | CellStatus::Singular)
    }
}

/// What to compute per cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSpec<'a> {
    /// Robot.
    pub geometry: &'a Geometry,
    /// Limits.
    pub limits: &'a Limits,
    /// Mode.
    pub mode: Mode,
    /// Branch (`None`: default).
    pub branch: Option<&'a str>,
    /// Pose-rate (true) or twist (false) mode matrix.
    pub pose_rates: bool,
    /// Actuator error bounds δq, m.
    pub actuator_tolerance: Vector3<f64>,
    /// Pose error bounds per input.
    pub pose_tolerance: Vector3<f64>,
    /// Relative tolerance for the IKS flag.
    pub singular_tolerance: f64,
}

/// Metrics of one cell (NaN where undefined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellMetrics {
    /// Status.
    pub status: CellStatus,
    /// det of the mode matrix.
    pub det: f64,
    /// Direct max error per input.
    pub direct_max: [f64; 3],
    /// Direct planar norm.
    pub planar_norm: f64,
    /// Direct error volume.
    pub direct_volume: f64,
    /// Inverse max actuator error.
    pub inverse_max: [f64; 3],
    /// Inverse error volume.
    pub inverse_volume: f64,
}

impl CellMetrics {
    fn empty(status: CellStatus) -> CellMetrics {
        CellMetrics {
            status,
            det: f64::NAN,
            direct_max: [f64::NAN; 3],
            planar_norm: f64::NAN,
            direct_volume: f64::NAN,
            inverse_max: [f64::NAN; 3],
            inverse_volume: f64::NAN,
        }
    }
}

/// Relative size of the mode matrix' smallest singular value (σ_min/σ_max).
fn relative_sigma_min(m: &Matrix3<f64>) -> f64 {
    let sv = m.singular_values();
    let max = sv.max();
    if max > 0.0 {
        sv.min() / max
    } else {
        0.0
    }
}

/// Evaluates one cell at `inputs` (mode order).
pub fn evaluate(spec: &CellSpec<'_>, inputs: [f64; 3]) -> CellMetrics {
    let Ok(sol) = solve_branch(spec.geometry, spec.mode, inputs, spec.branch) else {
        return CellMetrics::empty(CellStatus::NoSolution);
    };
    evaluate_config(spec, &sol.solved.config)
}

/// Evaluates one cell at a solved configuration.
pub fn evaluate_config(spec: &CellSpec<'_>, c: &Configuration) -> CellMetrics {
    if let Some(v) = violations(spec.limits, c).first() {
        return CellMetrics::empty(match v.kind {
            LimitKind::Stroke => CellStatus::Stroke,
            LimitKind::BranchLength => CellStatus::BranchLength,
            LimitKind::Tilt => CellStatus::Tilt,
        });
    }
    let lv = LegVectors::new(spec.geometry, c);
    let Some(jd) = jdjm(&lv) else { return CellMetrics::empty(CellStatus::DirectSingular) };
    let Some(m) = mode_matrix(&jd, c, spec.mode, spec.pose_rates) else {
        return CellMetrics::empty(CellStatus::DirectSingular);
    };
    let d = sensitivity::direct(&m, &spec.actuator_tolerance, spec.mode);
    let mut out = CellMetrics {
        status: CellStatus::Reachable,
        det: m.determinant(),
        direct_max: d.max_error.into(),
        planar_norm: d.planar_norm,
        direct_volume: d.volume,
        ..CellMetrics::empty(CellStatus::Reachable)
    };
    match m.try_inverse().filter(|_| relative_sigma_min(&m) > spec.singular_tolerance) {
        Some(inv) => {
            let s = sensitivity::inverse(&inv, &spec.pose_tolerance, spec.mode);
            out.inverse_max = s.max_actuator_error.into();
            out.inverse_volume = s.volume;
        }
        None => out.status = CellStatus::Singular,
    }
    out
}

/// A swept axis: `count` values from `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values, ≥ 2.
    pub count: usize,
}

impl Axis {
    /// The k-th value.
    pub fn value(&self, k: usize) -> f64 {
        self.min + (self.max - self.min) * k as f64 / (self.count - 1) as f64
    }
}

/// A plane of the mode's inputs: input `fixed` held at `value`, the other
/// two (lower index first) swept over `u` and `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Index of the fixed input.
    pub fixed: usize,
    /// Its value.
    pub value: f64,
    /// First swept input.
    pub u: Axis,
    /// Second swept input.
    pub v: Axis,
}

impl Plane {
    /// Indices of the swept inputs (u, v).
    pub fn swept(&self) -> [usize; 2] {
        match self.fixed {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }

    /// Mode inputs at (u, v).
    pub fn inputs(&self, u: f64, v: f64) -> [f64; 3] {
        let mut x = [0.0; 3];
        let [iu, iv] = self.swept();
        x[self.fixed] = self.value;
        x[iu] = u;
        x[iv] = v;
        x
    }
}

/// An extreme value and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// u there.
    pub u: f64,
    /// v there.
    pub v: f64,
}

/// A sweep: per-cell arrays (index `iv · u.count + iu`) and extremes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The plane.
    pub plane: Plane,
    /// Status per cell.
    pub status: Vec<CellStatus>,
    /// det of the mode matrix.
    pub det: Vec<f64>,
    /// Direct max error per input.
    pub direct_max: [Vec<f64>; 3],
    /// Direct planar norm.
    pub planar_norm: Vec<f64>,
    /// Direct error volume.
    pub direct_volume: Vec<f64>,
    /// Inverse max actuator error.
    pub inverse_max: [Vec<f64>; 3],
    /// Inverse error volume.
    pub inverse_volume: Vec<f64>,
    /// Maximax of the direct max error per input (Algorithm 1).
    pub maximax: [Option<Extreme>; 3],
    /// Maximax of the planar norm.
    pub maximax_planar_norm: Option<Extreme>,
    /// Minimax of the inverse max actuator error (Algorithm 2).
    pub minimax: [Option<Extreme>; 3],
}

/// Largest number of cells a sweep may have.
pub const MAX_CELLS: usize = 1_000_000;

/// Sweeps `plane` cell by cell; with `refine_boundary`, the extremes also
/// consider the workspace boundary, located by bisection between each
/// reachable cell and its unreachable neighbours.
///
/// # Errors
/// [`Error::InvalidGeometry`] (field `u`/`v`) when an axis has fewer than 2
/// values or the grid exceeds [`MAX_CELLS`]; a cell never fails the sweep.
pub fn sweep(spec: &CellSpec<'_>, plane: &Plane, refine_boundary: bool) -> Result<Sweep, Error> {
    for (name, a) in [("u", plane.u), ("v", plane.v)] {
        if a.count < 2 {
            return Err(Error::InvalidGeometry {
                field: name,
                reason: format!("need at least 2 grid values, got {}", a.count),
            });
        }
    }
    let (nu, nv) = (plane.u.count, plane.v.count);
    if nu.saturating_mul(nv) > MAX_CELLS {
        return Err(Error::InvalidGeometry {
            field: "u",
            reason: format!("{nu} × {nv} cells exceed the limit of {MAX_CELLS}"),
        });
    }
    let n = nu * nv;
    let nan = || vec![f64::NAN; n];
    let mut s = Sweep {
        plane: *plane,
        status: vec![CellStatus::NoSolution; n],
        det: nan(),
        direct_max: [nan(), nan(), nan()],
        planar_norm: nan(),
        direct_volume: nan(),
        inverse_max: [nan(), nan(), nan()],
        inverse_volume: nan(),
        maximax: [None; 3],
        maximax_planar_norm: None,
        minimax: [None; 3],
    };
    for iv in 0..nv {
        for iu in 0..nu {
            let (u, v) = (plane.u.value(iu), plane.v.value(iv));
            let m = evaluate(spec, plane.inputs(u, v));
            let k = iv * nu + iu;
            s.status[k] = m.status;
            s.det[k] = m.det;
            s.planar_norm[k] = m.planar_norm;
            s.direct_volume[k] = m.direct_volume;
            s.inverse_volume[k] = m.inverse_volume;
            for a in 0..3 {
                s.direct_max[a][k] = m.direct_max[a];
                s.inverse_max[a][k] = m.inverse_max[a];
            }
            s.consider(&m, u, v);
        }
    }
    if refine_boundary {
        let mut extra = Vec::new();
        for iv in 0..nv {
            for iu in 0..nu {
                if !s.status[iv * nu + iu].reachable() {
                    continue;
                }
                let neighbours = [(iu.wrapping_sub(1), iv), (iu + 1, iv), (iu, iv.wrapping_sub(1)), (iu, iv + 1)];
                for (ju, jv) in neighbours {
                    if ju < nu && jv < nv && !s.status[jv * nu + ju].reachable() {
                        extra.push(((plane.u.value(iu), plane.v.value(iv)), (plane.u.value(ju), plane.v.value(jv))));
                    }
                }
            }
        }
        for (inside, outside) in extra {
            if let Some((m, u, v)) = boundary_point(spec, plane, inside, outside) {
                s.consider(&m, u, v);
            }
        }
    }
    Ok(s)
}

/// The last reachable point between `inside` and `outside` (bisection).
fn boundary_point(
    spec: &CellSpec<'_>,
    plane: &Plane,
    inside: (f64, f64),
    outside: (f64, f64),
) -> Option<(CellMetrics, f64, f64)> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let at = |t: f64| (inside.0 + (outside.0 - inside.0) * t, inside.1 + (outside.1 - inside.1) * t);
    let mut best = None;
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        let (u, v) = at(mid);
        let m = evaluate(spec, plane.inputs(u, v));
        if m.status.reachable() {
            lo = mid;
            best = Some((m, u, v));
        } else {
            hi = mid;
        }
    }
    best
}

impl Sweep {
    fn consider(&mut self, m: &CellMetrics, u: f64, v: f64) {
        if !m.status.reachable() {
            return;
        }
        let bigger = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x > e.value);
        let smaller = |e: &Option<Extreme>, x: f64| x.is_finite() && e.is_none_or(|e| x < e.value);
        for a in 0..3 {
            if bigger(&self.maximax[a], m.direct_max[a]) {
                self.maximax[a] = Some(Extreme { value: m.direct_max[a], u, v });
            }
            if smaller(&self.minimax[a], m.inverse_max[a]) {
                self.minimax[a] = Some(Extreme { value: m.inverse_max[a], u, v });
            }
        }
        if bigger(&self.maximax_planar_norm, m.planar_norm) {
            self.maximax_planar_norm = Some(Extreme { value: m.planar_norm, u, v });
        }
    }
}
