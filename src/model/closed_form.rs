//! Closed forms of MODEL.md §3 for the symmetric layout (legs and branches
//! at 0°, 120°, 240°): the parasitic yaw γ(α, β), the parasitic MS-centre
//! motion t_xy(α, β) with its Jacobian, the tool tip's plane motion, and the
//! whole configuration from (z, α, β).
//!
//! Two facts make them cheap: with γ(α, β) substituted the MS normal is
//! m = R z_B = (sin β, −sin α cos β, cos α cos β), so the tool tip moves in
//! the plane as tip_xy(α, β) = t_xy(α, β) + h (sin β, −sin α cos β); and
//! everything follows from one sin/cos pair per tilt angle ([`Trig`]).
//! Valid for |α|, |β| < 90° on the symmetric layout
//! ([`route`](super::route::route) decides when they apply).

use nalgebra::{Matrix2, Vector2, Vector3};

use super::closure::Configuration;
use super::geometry::Geometry;
use super::pose::{rotation_from, Pose, Trig};

/// sin γ and cos γ of the parasitic yaw on the principal branch |γ| < 90°:
/// cos γ = (cα + cβ)/D, sin γ = sα sβ/D, D = 1 + cα cβ.
pub(crate) fn gamma_sin_cos(t: &Trig) -> (f64, f64) {
    let d = 1.0 + t.ca * t.cb;
    (t.sa * t.sb / d, (t.ca + t.cb) / d)
}

/// Parasitic yaw on the principal branch |γ| < 90°:
/// tan γ = sin α sin β / (cos α + cos β).
pub fn gamma(alpha: f64, beta: f64) -> f64 {
    let (sg, cg) = gamma_sin_cos(&Trig::new(alpha, beta));
    sg.atan2(cg)
}

/// ∂γ/∂(α, β) = (sin β, sin α) / (1 + cos α cos β).
pub(crate) fn gamma_gradient(t: &Trig) -> [f64; 2] {
    let d = 1.0 + t.ca * t.cb;
    [t.sb / d, t.sa / d]
}

/// The MS centre's plane position t_xy(α, β) for base radius `a`
/// (MODEL.md §3) and its Jacobian (columns ∂/∂α, ∂/∂β).
pub fn centre_xy(a: f64, t: &Trig) -> (Vector2<f64>, Matrix2<f64>) {
    let Trig { sa, ca, sb, cb } = *t;
    let d = 1.0 + ca * cb;
    let (da, db) = (-sa * cb, -ca * sb);
    let s = ca + cb;
    // t_x = a N / (2 cα D²)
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
    // t_y = a sβ tan α M / (2 D²)
    let ta = sa / ca;
    let m = 4.0 * cb * cb - 3.0 * ca * ca * cb * cb - 2.0 * ca * cb - 3.0;
    let m_a = 6.0 * ca * sa * cb * cb + 2.0 * sa * cb;
    let m_b = -8.0 * cb * sb + 6.0 * ca * ca * cb * sb + 2.0 * ca * sb;
    let ty = a * sb * ta * m / (2.0 * d2);
    let ty_a = a / 2.0 * (sb * m / (ca * ca * d2) + sb * ta * m_a / d2 - 2.0 * sb * ta * m * da / (d2 * d));
    let ty_b = a / 2.0 * (cb * ta * m / d2 + sb * ta * m_b / d2 - 2.0 * sb * ta * m * db / (d2 * d));
    (Vector2::new(tx, ty), Matrix2::new(tx_a, tx_b, ty_a, ty_b))
}

/// The tool's plane offset h (m_x, m_y) = h (sin β, −sin α cos β) and its
/// Jacobian (columns ∂/∂α, ∂/∂β).
pub(crate) fn tool_offset_xy(h: f64, t: &Trig) -> (Vector2<f64>, Matrix2<f64>) {
    (Vector2::new(h * t.sb, -h * t.sa * t.cb), Matrix2::new(0.0, h * t.cb, -h * t.ca * t.cb, h * t.sa * t.sb))
}

/// The tool tip's plane position tip_xy(α, β) = t_xy + h (m_x, m_y) for base
/// radius `a` and tool length `h`, and its Jacobian.
pub fn tip_xy(a: f64, h: f64, t: &Trig) -> (Vector2<f64>, Matrix2<f64>) {
    let (c, cj) = centre_xy(a, t);
    let (o, oj) = tool_offset_xy(h, t);
    (c + o, cj + oj)
}

/// The small-angle inverse of [`centre_xy`]: from x + iy ≈ (a/4)(α − iβ)²,
/// the tilt (α, β) with α − iβ = √(4 (x + iy)/a) on the principal square
/// root (α ≥ 0). Seeds the XYZ `principal` branch for h = 0 and orients it
/// ([`Branch::Principal`](super::branch::Branch::Principal)).
pub fn small_tilt(a: f64, x: f64, y: f64) -> (f64, f64) {
    let (re, im) = (4.0 * x / a, 4.0 * y / a);
    let m = re.hypot(im);
    let (sr, si) = ((0.5 * (m + re)).sqrt(), (0.5 * (m - re)).sqrt().copysign(if im == 0.0 { 1.0 } else { im }));
    (sr, -si)
}

/// The configuration with MS tilt (α, β) whose tool tip is at height
/// `z_tip`, for the symmetric layout: γ, t_xy from the closed forms, b_i
/// from the x, y rows of the loop, q_i = t_z + b_i (R u_i)_z.
///
/// Only meaningful on the symmetric layout and for |α|, |β| < 90°.
pub fn configuration(g: &Geometry, z_tip: f64, alpha: f64, beta: f64) -> Configuration {
    let trig = Trig::new(alpha, beta);
    let (sg, cg) = gamma_sin_cos(&trig);
    let r = rotation_from(&trig, sg, cg);
    let (txy, _) = centre_xy(g.a(), &trig);
    let tool = r * g.tool();
    let t = Vector3::new(txy.x, txy.y, z_tip - tool.z);
    let mut q = Vector3::zeros();
    let mut b = Vector3::zeros();
    for i in 0..3 {
        let bhat = r * g.branch_dir(i);
        let w = Vector2::new(bhat.x, bhat.y);
        let ai = g.base_point(i);
        let bi = (Vector2::new(ai.x, ai.y) - txy).dot(&w) / w.norm_squared();
        b[i] = bi;
        q[i] = t.z + bi * bhat.z;
    }
    Configuration { pose: Pose { position: t + tool, alpha, beta, gamma: sg.atan2(cg) }, q, b }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::closure::residual_norm;

    #[test]
    fn closes_the_loop() {
        for h in [0.0, 0.08, -0.05] {
            let g = Geometry::fum(h);
            for (a, b) in [(0.0, 0.0), (0.3, -0.2), (-0.5, 0.6), (0.9, 0.1)] {
                let c = configuration(&g, 0.2, a, b);
                assert!(residual_norm(&g, &c) < 1e-14, "h={h} α={a} β={b}: {}", residual_norm(&g, &c));
                assert!((c.pose.position.z - 0.2).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_yaw_matches_its_tangent_form() {
        for (a, b) in [(0.3, -0.2), (-0.5, 0.6), (1.2, 1.1)] {
            let want = (f64::sin(a) * f64::sin(b)).atan2(f64::cos(a) + f64::cos(b));
            assert!((gamma(a, b) - want).abs() < 1e-15);
        }
    }

    #[test]
    fn jacobians_match_central_differences() {
        let e = 1e-6;
        for (h, al, be) in [(0.0, 0.3, -0.2), (0.08, -0.5, 0.4), (-0.05, 0.7, 0.6)] {
            let f = |al: f64, be: f64| tip_xy(0.181, h, &Trig::new(al, be)).0;
            let (_, j) = tip_xy(0.181, h, &Trig::new(al, be));
            let da = (f(al + e, be) - f(al - e, be)) / (2.0 * e);
            let db = (f(al, be + e) - f(al, be - e)) / (2.0 * e);
            assert!((j.column(0) - da).amax() < 1e-8 && (j.column(1) - db).amax() < 1e-8, "h={h}");
            let [ga, gb] = gamma_gradient(&Trig::new(al, be));
            assert!((ga - (gamma(al + e, be) - gamma(al - e, be)) / (2.0 * e)).abs() < 1e-8);
            assert!((gb - (gamma(al, be + e) - gamma(al, be - e)) / (2.0 * e)).abs() < 1e-8);
        }
    }

    #[test]
    fn tip_matches_the_configuration() {
        let g = Geometry::fum(0.08);
        let c = configuration(&g, 0.2, 0.4, -0.3);
        let (t, _) = tip_xy(g.a(), g.h(), &Trig::new(0.4, -0.3));
        assert!((t.x - c.pose.position.x).abs() < 1e-15 && (t.y - c.pose.position.y).abs() < 1e-15);
    }

    #[test]
    fn small_tilt_inverts_the_centre_motion_to_leading_order() {
        let a = 0.181;
        for (x, y) in [(1e-6, 0.0), (-1e-6, 0.0), (3e-7, -8e-7), (-5e-7, 4e-7)] {
            let (al, be) = small_tilt(a, x, y);
            assert!(al >= 0.0);
            let (t, _) = centre_xy(a, &Trig::new(al, be));
            assert!((t.x - x).abs() < 1e-3 * 1e-6 && (t.y - y).abs() < 1e-3 * 1e-6, "({x}, {y}) → {t:?}");
        }
    }

    #[test]
    fn small_angle_limit() {
        // x + i y ≈ (a/4)(α − iβ)² for small tilts.
        let (a, al, be) = (0.181, 1e-3, 2e-3);
        let (t, _) = centre_xy(a, &Trig::new(al, be));
        assert!((t.x - a / 4.0 * (al * al - be * be)).abs() < 1e-11);
        assert!((t.y + a / 2.0 * al * be).abs() < 1e-11);
    }
}
