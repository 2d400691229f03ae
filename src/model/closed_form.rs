//! Closed forms of MODEL.md §3 for the symmetric layout (legs and branches
//! at 0°, 120°, 240°): the parasitic yaw γ(α, β), the parasitic MS-centre
//! motion t_xy(α, β), and the whole configuration from (t_z, α, β).

use nalgebra::{Vector2, Vector3};

use super::closure::Configuration;
use super::geometry::Geometry;
use super::pose::{rotation, Pose};

/// Parasitic yaw on the principal branch |γ| < 90°:
/// tan γ = sin α sin β / (cos α + cos β).
pub fn gamma(alpha: f64, beta: f64) -> f64 {
    (alpha.sin() * beta.sin()).atan2(alpha.cos() + beta.cos())
}

/// Parasitic in-plane position of the MS centre T for base radius `a`.
pub fn centre_xy(a: f64, alpha: f64, beta: f64) -> Vector2<f64> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let d = 1.0 + ca * cb;
    let tx = a * ((cb - ca) * (ca + cb).powi(2) - sa * sa * sb * sb * (ca + 3.0 * cb)) / (2.0 * ca * d * d);
    let ty = a * sb * (sa / ca) * (4.0 * cb * cb - 3.0 * ca * ca * cb * cb - 2.0 * ca * cb - 3.0) / (2.0 * d * d);
    Vector2::new(tx, ty)
}

/// The small-angle inverse of [`centre_xy`]: from x + iy ≈ (a/4)(α − iβ)²,
/// the tilt (α, β) with α − iβ = √(4 (x + iy)/a) on the principal square
/// root (α ≥ 0). The seed of the XYZ `principal` branch for h = 0; the
/// `mirror` branch is its negative.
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
/// Only meaningful when `g.is_symmetric()` and |α|, |β| < 90°.
pub fn configuration(g: &Geometry, z_tip: f64, alpha: f64, beta: f64) -> Configuration {
    let gam = gamma(alpha, beta);
    let r = rotation(alpha, beta, gam);
    let txy = centre_xy(g.a(), alpha, beta);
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
    Configuration { pose: Pose { position: t + tool, alpha, beta, gamma: gam }, q, b }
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
    fn small_tilt_inverts_the_centre_motion_to_leading_order() {
        let a = 0.181;
        for (x, y) in [(1e-6, 0.0), (-1e-6, 0.0), (3e-7, -8e-7), (-5e-7, 4e-7)] {
            let (al, be) = small_tilt(a, x, y);
            assert!(al >= 0.0);
            let t = centre_xy(a, al, be);
            assert!((t.x - x).abs() < 1e-3 * 1e-6 && (t.y - y).abs() < 1e-3 * 1e-6, "({x}, {y}) → {t:?}");
        }
    }

    #[test]
    fn small_angle_limit() {
        // x + i y ≈ (a/4)(α − iβ)² for small tilts.
        let (a, al, be) = (0.181, 1e-3, 2e-3);
        let t = centre_xy(a, al, be);
        assert!((t.x - a / 4.0 * (al * al - be * be)).abs() < 1e-11);
        assert!((t.y + a / 2.0 * al * be).abs() < 1e-11);
    }
}
