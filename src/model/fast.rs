//! The closed-form route ([`Route::ClosedForm`](super::route::Route)):
//! XYZ and Zαβ on the symmetric layout from the closed forms of
//! [`closed_form`](super::closed_form) with analytic derivatives, no 9×9
//! solves, no allocation. Used by the inverse position and, cell by cell,
//! by sweeps.
//!
//! The XYZ inverse position is the 2-unknown root problem
//! tip_xy(α, β) = (x, y), continued from the flat pose by the rule of
//! [`Branch`] ([`xyz_tilt`]); a sweep warm-starts it from a neighbour's
//! tilt except across the cuts of its [`FoldTable`](super::fold::FoldTable),
//! so that a warm start does not carry a mirror solution across a cut (on
//! fine grids in thin wedges beside a cut a cell may still reach the other
//! sheet: ARCHITECTURE.md, "Known limits"). The actuator Jacobian
//! K = ∂q/∂(z, α, β) follows from q_i = t_z + b_i (R u_i)_z ([`kernel`]);
//! its inverse, with the tip Jacobian and ∂γ/∂(α, β), gives the 6×3
//! ∂pose/∂q that every downstream formula reads ([`Kernel::pose_jacobian`]).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::branch::Branch;
use super::closed_form::{centre_xy, gamma_gradient, gamma_sin_cos, small_tilt, tip_xy, tool_offset_xy};
use super::continuation::{follow, MAX_TILT_JUMP};
use super::geometry::Geometry;
use super::jacobian::Matrix6x3;
use super::pose::{rotation_from, Trig};

/// Newton steps below this (rad) end [`solve_tilt`]: Newton converges
/// quadratically there, so the last step leaves an error of order its
/// square, far below 1e-14 m at the tip.
pub const STEP_TOLERANCE: f64 = 1e-8;

/// The tilt bound of the closed-form route's Newton solves, degrees: an
/// iterate with |α| or |β| beyond it has left the solutions the route
/// continues (the 9×9 solver's Euler angles are singular at 90°).
pub(crate) const TILT_LIMIT_DEG: f64 = 89.5;

/// 89.5° (`TILT_LIMIT_DEG`) in rad (as `f64::to_radians` computes it).
pub(crate) const TILT_LIMIT: f64 = TILT_LIMIT_DEG * (std::f64::consts::PI / 180.0);

/// Newton on tip_xy(α, β) = `target` from `start`: the tilt, and the tip
/// Jacobian at the last point evaluated (within [`STEP_TOLERANCE`] of the
/// tilt; good for its sign). `None` unless it converges (residual below
/// 1e-14 m or a step below [`STEP_TOLERANCE`]) within 16 steps with the
/// residual shrinking at every step, and stays within |α|, |β| <
/// 89.5° (`TILT_LIMIT_DEG`).
pub fn solve_tilt(a: f64, h: f64, target: Vector2<f64>, start: Vector2<f64>) -> Option<(Vector2<f64>, Matrix2<f64>)> {
    let mut x = start;
    let mut last = f64::INFINITY;
    for _ in 0..16 {
        let (f, j) = tip_xy(a, h, &Trig::new(x.x, x.y));
        let r = f - target;
        let norm = r.amax();
        if norm < 1e-14 {
            return Some((x, j));
        }
        // From a start near the root Newton shrinks the residual every step;
        // growth means a fold is in the way: give up early, the caller
        // shortens its step.
        if norm >= last {
            return None;
        }
        last = norm;
        let step = j.try_inverse()? * r;
        let size = step.amax();
        x -= step / (size / 0.2).max(1.0);
        if x.x.abs() > TILT_LIMIT || x.y.abs() > TILT_LIMIT {
            return None;
        }
        if size < STEP_TOLERANCE {
            return Some((x, j));
        }
    }
    None
}

/// XYZ tilt (α, β) on `branch` for the tip at `target` (symmetric
/// layout), by the rule of [`Branch`]: continuation along
/// the ray from the centre (`None` where the branch has no solution).
///
/// h = 0: `principal`/`mirror` are ±(α, β), the principal one oriented by
/// the small-angle estimate at the target (along a ray its direction does
/// not change, so this is the orientation at the start of the path).
/// h ≠ 0: `flat`, where det ∂tip/∂(α, β) keeps the sign h² it has at the
/// centre. `warm` is a nearby solution on the same branch (a neighbouring
/// cell); it is used when Newton from it stays on the sheet.
pub fn xyz_tilt(
    g: &Geometry,
    target: Vector2<f64>,
    branch: Branch,
    warm: Option<Vector2<f64>>,
) -> Option<Vector2<f64>> {
    let (a, h) = (g.a(), g.h());
    if h == 0.0 {
        let sign = match branch {
            Branch::Principal => 1.0,
            Branch::Mirror => -1.0,
            _ => return None,
        };
        if target == Vector2::zeros() {
            return Some(Vector2::zeros());
        }
        let (alpha, beta) = small_tilt(a, target.x, target.y);
        let seed = Vector2::new(alpha, beta);
        let x = warm
            .and_then(|w| solve_tilt(a, 0.0, target, w))
            .map(|(x, _)| x)
            .or_else(|| ray(a, 0.0, target, seed * RAY_START.sqrt(), RAY_START))?;
        // Orient by the half-plane of √(x + iy): Re((α − iβ) conj(seed)) > 0.
        let along = x.x * seed.x + x.y * seed.y;
        return Some(if along >= 0.0 { x * sign } else { -x * sign });
    }
    if branch != Branch::Flat {
        return None;
    }
    if let Some(w) = warm {
        if let Some((x, j)) = solve_tilt(a, h, target, w) {
            if j.determinant() > 0.0 && (x - w).amax() < MAX_TILT_JUMP {
                return Some(x);
            }
        }
    }
    ray(a, h, target, Vector2::zeros(), 0.0)
}

/// Where the h = 0 continuation starts, as a fraction of the ray: the flat
/// pose is singular, so the path starts off it, from the small-angle seed.
pub(crate) const RAY_START: f64 = 1.0 / 16.0;

/// The tilt-problem step of a continuation along the tip path `target(s)`:
/// Newton from `x`, accepted on the same sheet (a tilt jump below
/// [`MAX_TILT_JUMP`], and for h ≠ 0 det ∂tip/∂(α, β) > 0 as at the centre).
pub(super) fn tilt_step(a: f64, h: f64, target: Vector2<f64>, x: &Vector2<f64>) -> Option<Vector2<f64>> {
    let (y, j) = solve_tilt(a, h, target, *x)?;
    ((y - x).amax() < MAX_TILT_JUMP && (h == 0.0 || j.determinant() > 0.0)).then_some(y)
}

/// Continuation of the tilt problem along the ray from `s0 · target` to
/// `target`, from the tilt `start` there (solved first when `s0 > 0`).
fn ray(a: f64, h: f64, target: Vector2<f64>, start: Vector2<f64>, s0: f64) -> Option<Vector2<f64>> {
    let x0 = if s0 > 0.0 { solve_tilt(a, h, target * s0, start)?.0 } else { start };
    follow(x0, s0, |s, x| tilt_step(a, h, target * s, x)).ok()
}

/// Actuators, passive lengths and K = ∂q/∂(z, α, β) at one tilt, from the
/// sines and cosines alone (γ enters through cos γ = (cα + cβ)/D,
/// sin γ = sα sβ/D, D = 1 + cα cβ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kernel {
    /// q_i, m.
    pub q: Vector3<f64>,
    /// b_i, m.
    pub b: Vector3<f64>,
    /// K = ∂q/∂(z, α, β), columns in that order.
    pub k: Matrix3<f64>,
    /// cos α cos β = z_B · m (cosine of the tilt).
    pub cos_tilt: f64,
    /// ∂tip_xy/∂(α, β), the tool tip's plane Jacobian (columns ∂/∂α, ∂/∂β).
    pub tip_jac: Matrix2<f64>,
    /// ∂γ/∂(α, β).
    pub gamma_grad: [f64; 2],
    /// The sines and cosines of the tilt.
    pub trig: Trig,
    /// sin γ and cos γ of the parasitic yaw.
    pub gamma_sin_cos: (f64, f64),
}

impl Kernel {
    /// ∂pose/∂q, the 6×3 map from actuator rates to the pose rates
    /// (ẋ, ẏ, ż, α̇, β̇, γ̇): K⁻¹ = ∂(z, α, β)/∂q, with x, y through the tip
    /// Jacobian and γ through ∂γ/∂(α, β). `None` where K is singular (a
    /// direct singularity).
    #[inline]
    pub fn pose_jacobian(&self) -> Option<Matrix6x3> {
        let k_inv = self.k.try_inverse()?;
        let tilt = k_inv.fixed_rows::<2>(1);
        let xy = self.tip_jac * tilt;
        let gamma = nalgebra::RowVector2::new(self.gamma_grad[0], self.gamma_grad[1]) * tilt;
        let mut p = Matrix6x3::zeros();
        p.fixed_rows_mut::<2>(0).copy_from(&xy);
        p.fixed_rows_mut::<3>(2).copy_from(&k_inv);
        p.fixed_rows_mut::<1>(5).copy_from(&gamma);
        Some(p)
    }
}

/// The [`Kernel`] at tool-tip height `z_tip` and tilt (α, β).
///
/// Derivatives of b̂_i = R u_i use ∂R/∂α = R `[x̂]×`, ∂R/∂β = R `[Rxᵀŷ]×`,
/// ∂R/∂γ = `[ẑ]×` R for R = Rz Ry Rx.
pub fn kernel(g: &Geometry, z_tip: f64, alpha: f64, beta: f64) -> Kernel {
    kernel_at(g, z_tip, Trig::new(alpha, beta))
}

/// The [`Kernel`] of [`kernel`] from the tilt's sines and cosines `trig`
/// (a sweep's cells look them up: their angles are the grid's values).
pub(crate) fn kernel_at(g: &Geometry, z_tip: f64, trig: Trig) -> Kernel {
    let Trig { sa, ca, sb, cb } = trig;
    let (sg, cg) = gamma_sin_cos(&trig);
    let r = rotation_from(&trig, sg, cg);
    let gamma_d = gamma_gradient(&trig);
    let (txy, tj) = centre_xy(g.a(), &trig);
    let h = g.h();
    let tz = z_tip - h * ca * cb;
    let tz_d = [h * sa * cb, h * ca * sb]; // ∂t_z/∂(α, β) = −h ∂(cα cβ)
    let col2 = r.column(2).into_owned();
    let (mut q, mut b, mut k) = (Vector3::zeros(), Vector3::zeros(), Matrix3::zeros());
    for i in 0..3 {
        let u = g.branch_dir(i);
        let (ct, st) = (u.x, u.y);
        let w = r.column(0) * ct + r.column(1) * st;
        let w_a = col2 * st;
        let w_b = r * Vector3::new(sa * st, -sa * ct, -ca * ct);
        let w_g = Vector3::new(-w.y, w.x, 0.0);
        let wxy = Vector2::new(w.x, w.y);
        let ai = g.base_point(i);
        let dvec = Vector2::new(ai.x - txy.x, ai.y - txy.y);
        let (s_, n) = (dvec.dot(&wxy), wxy.norm_squared());
        b[i] = s_ / n;
        q[i] = tz + b[i] * w.z;
        k[(i, 0)] = 1.0;
        for (t, w_t) in [w_a, w_b].iter().enumerate() {
            let dw = w_t + w_g * gamma_d[t];
            let dwxy = Vector2::new(dw.x, dw.y);
            let dt = Vector2::new(tj[(0, t)], tj[(1, t)]);
            let ds = -dt.dot(&wxy) + dvec.dot(&dwxy);
            let dn = 2.0 * wxy.dot(&dwxy);
            let db = (ds * n - s_ * dn) / (n * n);
            k[(i, 1 + t)] = tz_d[t] + db * w.z + b[i] * dw.z;
        }
    }
    Kernel {
        q,
        b,
        k,
        cos_tilt: ca * cb,
        tip_jac: tj + tool_offset_xy(h, &trig).1,
        gamma_grad: gamma_d,
        trig,
        gamma_sin_cos: (sg, cg),
    }
}

/// Newton steps of [`forward_near`] before it gives up.
const FORWARD_STEPS: usize = 12;

/// Forward kinematics on the symmetric layout from a nearby solution: the
/// (z, α, β) (tool-tip height, tilt) whose [`kernel`] actuators are `q`,
/// by Newton on q(z, α, β) = `q` with K = ∂q/∂(z, α, β), from `near` (the
/// (z, α, β) of a solved configuration close by). It stops when every
/// |q_i(z, α, β) − q_i| is below the 9×9 solver's [`RESIDUAL_TOLERANCE`]
/// (× max(a, 1), as there). `None` unless it converges within 12 steps and
/// stays within |α|, |β| < 89.5° (`TILT_LIMIT_DEG`): the caller then falls back on the 9×9
/// solve. The warm-started 3×3 counterpart of that solve (the 9 loop
/// equations with the actuators known), for callers that solve thousands
/// of nearby actuator positions (Monte-Carlo).
///
/// [`RESIDUAL_TOLERANCE`]: super::solver::RESIDUAL_TOLERANCE
pub fn forward_near(g: &Geometry, q: &Vector3<f64>, near: &Vector3<f64>) -> Option<Vector3<f64>> {
    let tol = super::solver::RESIDUAL_TOLERANCE * g.a().max(1.0);
    let mut x = *near;
    for _ in 0..FORWARD_STEPS {
        let k = kernel(g, x.x, x.y, x.z);
        let r = k.q - q;
        if r.amax() < tol {
            return Some(x);
        }
        x -= k.k.lu().solve(&r)?;
        if !(x.y.abs() < TILT_LIMIT && x.z.abs() < TILT_LIMIT && x.x.is_finite()) {
            return None;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::closed_form::configuration;

    #[test]
    fn kernel_matches_the_closed_form_and_central_differences() {
        let g = Geometry::fum(0.08);
        let (z, al, be) = (0.2, 0.35, -0.25);
        let kern = kernel(&g, z, al, be);
        let c = configuration(&g, z, al, be);
        assert!((kern.q - c.q).amax() < 1e-15 && (kern.b - c.b).amax() < 1e-15);
        // ∂pose/∂q against central differences of the configuration in q:
        // the pose moves by P δ for q moved by K δ (a column of K each).
        let p = kern.pose_jacobian().unwrap();
        let pose = |z, a, b| {
            let c = configuration(&g, z, a, b);
            nalgebra::Vector6::from(c.pose.to_array())
        };
        let e = 1e-6;
        let dpose = [
            (pose(z + e, al, be) - pose(z - e, al, be)) / (2.0 * e),
            (pose(z, al + e, be) - pose(z, al - e, be)) / (2.0 * e),
            (pose(z, al, be + e) - pose(z, al, be - e)) / (2.0 * e),
        ];
        for (t, d) in dpose.iter().enumerate() {
            assert!((p * kern.k.column(t) - d).amax() < 1e-8, "∂pose/∂ of input {t}: {} vs {d}", p * kern.k.column(t));
        }
        let k = kern.k;
        let e = 1e-6;
        let q = |z, a, b| configuration(&g, z, a, b).q;
        let cols = [
            (q(z + e, al, be) - q(z - e, al, be)) / (2.0 * e),
            (q(z, al + e, be) - q(z, al - e, be)) / (2.0 * e),
            (q(z, al, be + e) - q(z, al, be - e)) / (2.0 * e),
        ];
        for (t, col) in cols.iter().enumerate() {
            assert!((k.column(t) - col).amax() < 1e-8, "column {t}: {} vs {col}", k.column(t));
        }
    }
}
