//! The fast path for sweeps on the symmetric layout (XYZ and Zαβ with the
//! pose-rate mode matrix): closed forms with analytic derivatives, no 9×9
//! solves, no allocation.
//!
//! Two facts of MODEL.md §3 make it cheap: the MS normal is
//! m = R z_B = (sin β, −sin α cos β, cos α cos β) once γ(α, β) is
//! substituted, so the tool tip moves in the plane as
//! tip_xy(α, β) = t_xy(α, β) + h (sin β, −sin α cos β); and
//! ∂γ/∂α = sin β / (1 + cos α cos β), ∂γ/∂β = sin α / (1 + cos α cos β).
//! The actuator Jacobian K = ∂q/∂(z, α, β) follows from
//! q_i = t_z + b_i (R u_i)_z; the Zαβ mode matrix is K⁻¹ and the XYZ one is
//! ∂(x, y, z)/∂(z, α, β) · K⁻¹.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::branch::Branch;
use super::closed_form::small_tilt;
use super::geometry::Geometry;

/// Sines and cosines of a tilt (α, β), computed once and shared by every
/// closed form of a cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    /// sin α.
    pub sa: f64,
    /// cos α.
    pub ca: f64,
    /// sin β.
    pub sb: f64,
    /// cos β.
    pub cb: f64,
}

impl Trig {
    /// The sines and cosines of (α, β).
    pub fn new(alpha: f64, beta: f64) -> Trig {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        Trig { sa, ca, sb, cb }
    }
}

/// tip_xy(α, β) and its Jacobian (columns ∂/∂α, ∂/∂β) for base radius `a`
/// and tool length `h`.
pub fn tip_xy(a: f64, h: f64, alpha: f64, beta: f64) -> (Vector2<f64>, Matrix2<f64>) {
    let t = Trig::new(alpha, beta);
    let (txy, tj) = t_xy(a, &t);
    (txy + tool_offset(h, &t), tj + tool_offset_jacobian(h, &t))
}

/// The MS centre's plane position t_xy(α, β) (MODEL.md §3) and its
/// Jacobian, from the sines and cosines alone.
fn t_xy(a: f64, t: &Trig) -> (Vector2<f64>, Matrix2<f64>) {
    let Trig { sa, ca, sb, cb } = *t;
    let d = 1.0 + ca * cb;
    let (da, db) = (-sa * cb, -ca * sb);
    let s = ca + cb;
    // t_x = a N / (2 ca D²)
    let n = (cb - ca) * s * s - sa * sa * sb * sb * (ca + 3.0 * cb);
    let n_a =
        sa * s * s - 2.0 * (cb - ca) * s * sa - (2.0 * sa * ca * sb * sb * (ca + 3.0 * cb) - sa * sa * sb * sb * sa);
    let n_b = -sb * s * s
        - 2.0 * (cb - ca) * s * sb
        - (2.0 * sb * cb * sa * sa * (ca + 3.0 * cb) - 3.0 * sa * sa * sb * sb * sb);
    let d2 = d * d;
    let tx = a * n / (2.0 * ca * d2);
    let tx_a = a / 2.0 * (n_a / (ca * d2) + n * sa / (ca * ca * d2) - 2.0 * n * da / (ca * d2 * d));
    let tx_b = a / 2.0 * (n_b / (ca * d2) - 2.0 * n * db / (ca * d2 * d));
    // t_y = a sb tan α M / (2 D²)
    let ta = sa / ca;
    let m = 4.0 * cb * cb - 3.0 * ca * ca * cb * cb - 2.0 * ca * cb - 3.0;
    let m_a = 6.0 * ca * sa * cb * cb + 2.0 * sa * cb;
    let m_b = -8.0 * cb * sb + 6.0 * ca * ca * cb * sb + 2.0 * ca * sb;
    let ty = a * sb * ta * m / (2.0 * d2);
    let ty_a = a / 2.0 * (sb * m / (ca * ca * d2) + sb * ta * m_a / d2 - 2.0 * sb * ta * m * da / (d2 * d));
    let ty_b = a / 2.0 * (cb * ta * m / d2 + sb * ta * m_b / d2 - 2.0 * sb * ta * m * db / (d2 * d));
    (Vector2::new(tx, ty), Matrix2::new(tx_a, tx_b, ty_a, ty_b))
}

/// The tool's plane offset h (m_x, m_y) = h (sin β, −sin α cos β).
fn tool_offset(h: f64, t: &Trig) -> Vector2<f64> {
    Vector2::new(h * t.sb, -h * t.sa * t.cb)
}

/// ∂/∂(α, β) of [`tool_offset`].
fn tool_offset_jacobian(h: f64, t: &Trig) -> Matrix2<f64> {
    Matrix2::new(0.0, h * t.cb, -h * t.ca * t.cb, h * t.sa * t.sb)
}

/// Newton steps below this (rad) end [`solve_tilt`]: Newton converges
/// quadratically there, so the last step leaves an error of order its
/// square, far below 1e-14 m at the tip.
pub const STEP_TOLERANCE: f64 = 1e-8;

/// Newton on tip_xy(α, β) = `target` from `start`: the tilt, and the tip
/// Jacobian at the last point evaluated (within [`STEP_TOLERANCE`] of the
/// tilt; good for its sign). `None` unless it converges (residual below
/// 1e-14 m or a step below [`STEP_TOLERANCE`]) within 16 steps with the
/// residual shrinking at every step, and stays within |α|, |β| < 89.5°.
pub fn solve_tilt(a: f64, h: f64, target: Vector2<f64>, start: Vector2<f64>) -> Option<(Vector2<f64>, Matrix2<f64>)> {
    let mut x = start;
    let limit = 89.5f64.to_radians();
    let mut last = f64::INFINITY;
    for _ in 0..16 {
        let (f, j) = tip_xy(a, h, x.x, x.y);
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
        if x.x.abs() > limit || x.y.abs() > limit {
            return None;
        }
        if size < STEP_TOLERANCE {
            return Some((x, j));
        }
    }
    None
}

/// XYZ tilt (α, β) on `branch` for the tip at `target` (symmetric layout).
///
/// h = 0: `principal`/`mirror` are ±(α, β); the principal one is the
/// continuation from the centre along the ray, i.e. the one whose α − iβ
/// lies in the half-plane of √(x + iy). h ≠ 0: `flat`, continuous with the
/// flat pose, where det ∂tip/∂(α, β) keeps the sign h² it has at the centre.
/// `warm` is a nearby solution on the same branch (a neighbouring cell).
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
            .or_else(|| ray(a, 0.0, target, |s| seed * s.sqrt(), 1.0 / 16.0))?;
        // Orient by the half-plane of √(x + iy): Re((α − iβ) conj(seed)) > 0.
        let along = x.x * seed.x + x.y * seed.y;
        return Some(if along >= 0.0 { x * sign } else { -x * sign });
    }
    if branch != Branch::Flat {
        return None;
    }
    if let Some(w) = warm {
        if let Some((x, j)) = solve_tilt(a, h, target, w) {
            if j.determinant() > 0.0 && (x - w).amax() < 0.2 {
                return Some(x);
            }
        }
    }
    ray(a, h, target, |_| Vector2::zeros(), 0.0)
}

/// Continuation along the ray from `s0 · target` to `target`, step halving
/// on failure or, for h ≠ 0, on a fold (det ∂tip/∂(α, β) leaving the sign
/// h² it has at the centre).
fn ray(a: f64, h: f64, target: Vector2<f64>, seed: impl Fn(f64) -> Vector2<f64>, s0: f64) -> Option<Vector2<f64>> {
    let mut x = if s0 > 0.0 { solve_tilt(a, h, target * s0, seed(s0))?.0 } else { seed(0.0) };
    let (mut s, mut ds) = (s0, (1.0 - s0) / 4.0);
    while s < 1.0 {
        let next = (s + ds).min(1.0);
        match solve_tilt(a, h, target * next, x) {
            Some((y, j)) if (y - x).amax() < 0.3 && (h == 0.0 || j.determinant() > 0.0) => {
                x = y;
                s = next;
                ds = (ds * 2.0).min(0.5);
            }
            _ if ds > 1.0 / 64.0 => ds *= 0.5,
            _ => return None,
        }
    }
    Some(x)
}

/// Where the XYZ `flat` branch ends along rays from the centre (h ≠ 0): the
/// fold radius at 720 directions, found once per robot (the tip's plane
/// motion tip_xy(α, β) does not depend on z). Used only to reject cells
/// that lie clearly beyond the fold without continuing a ray to each of
/// them; every other cell is still decided by [`xyz_tilt`].
#[derive(Debug, Clone, PartialEq)]
pub struct FoldTable {
    radius: Vec<f64>,
}

/// Directions of a [`FoldTable`]: a 0.5° step.
const FOLD_DIRECTIONS: usize = 720;
/// Relative margin over the larger of the two bracketing radii. Near a cusp
/// the fold radius falls off linearly with the angle; at a 0.5° step that
/// loses well under 1 % (0.2 % for the FUM robot at h = 0.08 m).
const FOLD_MARGIN: f64 = 1.03;

impl FoldTable {
    /// The table for base radius `a` and tool length `h ≠ 0`.
    ///
    /// The symmetric layout is unchanged by a 120° turn that relabels the
    /// legs, so the fold radius has period 120°: one third of the rays are
    /// marched and repeated.
    pub fn new(a: f64, h: f64) -> FoldTable {
        let third: Vec<f64> = (0..FOLD_DIRECTIONS / 3)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / FOLD_DIRECTIONS as f64;
                fold_radius(a, h, Vector2::new(t.cos(), t.sin()))
            })
            .collect();
        FoldTable { radius: third.repeat(3) }
    }

    /// True when `target` lies beyond the fold by more than the margin, so
    /// the flat branch certainly has no solution there.
    pub fn surely_outside(&self, target: Vector2<f64>) -> bool {
        let r = target.norm();
        let t = target.y.atan2(target.x).rem_euclid(2.0 * std::f64::consts::PI);
        let x = t / (2.0 * std::f64::consts::PI) * FOLD_DIRECTIONS as f64;
        let k = (x.floor() as usize) % FOLD_DIRECTIONS;
        let bound = self.radius[k].max(self.radius[(k + 1) % FOLD_DIRECTIONS]);
        r > FOLD_MARGIN * bound
    }
}

/// Marches the flat branch outward along `dir` until it ends (fold, or the
/// tilt limit) and returns that radius (at most 1 m), to 10 µm: far inside
/// the table's 3 % margin.
fn fold_radius(a: f64, h: f64, dir: Vector2<f64>) -> f64 {
    let (mut r, mut dr, mut x) = (0.0, 0.004, Vector2::zeros());
    while dr > 1e-5 && r < 1.0 {
        match solve_tilt(a, h, dir * (r + dr), x) {
            Some((y, j)) if (y - x).amax() < 0.3 && j.determinant() > 0.0 => {
                x = y;
                r += dr;
                dr = (dr * 1.5).min(0.01);
            }
            _ => dr *= 0.5,
        }
    }
    r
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
}

/// The [`Kernel`] at tool-tip height `z_tip` and tilt (α, β).
///
/// Derivatives of b̂_i = R u_i use ∂R/∂α = R `[x̂]×`, ∂R/∂β = R `[Rxᵀŷ]×`,
/// ∂R/∂γ = `[ẑ]×` R for R = Rz Ry Rx.
pub fn kernel(g: &Geometry, z_tip: f64, alpha: f64, beta: f64) -> Kernel {
    let trig = Trig::new(alpha, beta);
    let Trig { sa, ca, sb, cb } = trig;
    let d = 1.0 + ca * cb;
    let (cg, sg) = ((ca + cb) / d, sa * sb / d);
    let r = Matrix3::new(
        cg * cb,
        cg * sb * sa - sg * ca,
        cg * sb * ca + sg * sa,
        sg * cb,
        sg * sb * sa + cg * ca,
        sg * sb * ca - cg * sa,
        -sb,
        cb * sa,
        cb * ca,
    );
    let gamma_d = [sb / d, sa / d];
    let (txy, tj) = t_xy(g.a(), &trig);
    let h = g.h();
    let tz = z_tip - h * ca * cb;
    let tz_d = [h * sa * cb, h * ca * sb]; // ∂t_z/∂(α, β) = −h ∂(cα cβ)
    let col2 = r.column(2).into_owned();
    let mut out = Kernel {
        q: Vector3::zeros(),
        b: Vector3::zeros(),
        k: Matrix3::zeros(),
        cos_tilt: ca * cb,
        tip_jac: tj + tool_offset_jacobian(h, &trig),
    };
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
        let b = s_ / n;
        out.b[i] = b;
        out.q[i] = tz + b * w.z;
        out.k[(i, 0)] = 1.0;
        for (t, w_t) in [w_a, w_b].iter().enumerate() {
            let dw = w_t + w_g * gamma_d[t];
            let dwxy = Vector2::new(dw.x, dw.y);
            let dt = Vector2::new(tj[(0, t)], tj[(1, t)]);
            let ds = -dt.dot(&wxy) + dvec.dot(&dwxy);
            let dn = 2.0 * wxy.dot(&dwxy);
            let db = (ds * n - s_ * dn) / (n * n);
            out.k[(i, 1 + t)] = tz_d[t] + db * w.z + b * dw.z;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::closed_form::configuration;

    #[test]
    fn tip_jacobian_matches_central_differences() {
        for (h, al, be) in [(0.0, 0.3, -0.2), (0.08, -0.5, 0.4), (-0.05, 0.7, 0.6)] {
            let (_, j) = tip_xy(0.181, h, al, be);
            let e = 1e-6;
            let da = (tip_xy(0.181, h, al + e, be).0 - tip_xy(0.181, h, al - e, be).0) / (2.0 * e);
            let db = (tip_xy(0.181, h, al, be + e).0 - tip_xy(0.181, h, al, be - e).0) / (2.0 * e);
            assert!((j.column(0) - da).amax() < 1e-8 && (j.column(1) - db).amax() < 1e-8, "h={h}");
        }
    }

    #[test]
    fn fold_table_brackets_the_cusps_and_rejects_only_outside() {
        let (a, h) = (0.181, 0.08);
        let table = FoldTable::new(a, h);
        // MODEL §7: the cusps of the h = 0.08 m fold lie at r ≈ 0.0645 m.
        let max = table.radius.iter().copied().fold(0.0, f64::max);
        assert!((max - 0.0645).abs() < 1e-3, "largest fold radius {max}");
        // No cell the ray continuation reaches is rejected.
        for k in 0..360 {
            let t = (k as f64).to_radians() + 0.0013;
            let dir = Vector2::new(t.cos(), t.sin());
            let r = fold_radius(a, h, dir);
            assert!(!table.surely_outside(dir * (r * 0.999)), "direction {k}°");
            assert!(table.surely_outside(dir * (r * 1.05 + 1e-3)), "direction {k}°");
        }
    }

    #[test]
    fn tip_matches_the_configuration() {
        let g = Geometry::fum(0.08);
        let c = configuration(&g, 0.2, 0.4, -0.3);
        let (t, _) = tip_xy(g.a(), g.h(), 0.4, -0.3);
        assert!((t.x - c.pose.position.x).abs() < 1e-15 && (t.y - c.pose.position.y).abs() < 1e-15);
    }

    #[test]
    fn kernel_matches_the_closed_form_and_central_differences() {
        let g = Geometry::fum(0.08);
        let (z, al, be) = (0.2, 0.35, -0.25);
        let kern = kernel(&g, z, al, be);
        let c = configuration(&g, z, al, be);
        assert!((kern.q - c.q).amax() < 1e-15 && (kern.b - c.b).amax() < 1e-15);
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
