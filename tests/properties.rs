//! Property tests (proptest) of the kinematic invariants over random robots
//! and random reachable poses: FK∘IK = id, the loop closes, the two Jacobian
//! routes agree, JDJM is a right inverse of JFIJM, and the three legs are
//! interchangeable (rotating the robot by 120° permutes the actuators).
//!
//! Case count: proptest's default (256), overridable with PROPTEST_CASES.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, SMatrix, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;
use psp3::model::closure::{block, jacobian, residual_norm};
use psp3::model::inverse::{forward, solve_all};
use psp3::model::solver::RESIDUAL_TOLERANCE;
use psp3::model::{Configuration, Geometry, Jacobians, Mode};

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Random robot: a ∈ [0.1, 0.3] m, legs within ±15° of 0/120/240°,
/// branches perturbed independently by up to ±15°, h ∈ [−0.1, 0.1] m.
#[derive(Debug, Clone, Copy)]
struct Robot {
    a: f64,
    legs: [f64; 3],
    branches: [f64; 3],
    h: f64,
}

impl Robot {
    fn geometry(&self) -> Geometry {
        Geometry::new(self.a, self.legs, self.branches, self.h).unwrap()
    }

    /// The same robot turned by 120° about z_B and relabelled so that leg i
    /// of the new robot is leg i − 1 of the old (indices mod 3): θ'_i =
    /// θ_{i−1} + 120°, φ'_i = φ_{i−1} + 120°.
    fn turned(&self) -> Robot {
        let t = 2.0 * PI / 3.0;
        let r = |v: [f64; 3]| [v[2] + t, v[0] + t, v[1] + t];
        Robot { legs: r(self.legs), branches: r(self.branches), ..*self }
    }
}

fn robot() -> impl Strategy<Value = Robot> {
    let pert = || prop::array::uniform3(-15.0..=15.0f64);
    (0.1..=0.3f64, pert(), pert(), -0.1..=0.1f64).prop_map(|(a, dl, db, h)| {
        let base = [0.0, 120.0, 240.0];
        Robot {
            a,
            legs: std::array::from_fn(|i| deg(base[i] + dl[i])),
            branches: std::array::from_fn(|i| deg(base[i] + db[i])),
            h,
        }
    })
}

/// Zαβ inputs (z, α, β): z ∈ [0.1, 0.3] m, |α|, |β| ≤ 40°.
fn zab() -> impl Strategy<Value = [f64; 3]> {
    (0.1..=0.3f64, -40.0..=40.0f64, -40.0..=40.0f64).prop_map(|(z, a, b)| [z, deg(a), deg(b)])
}

fn config() -> Config {
    // No regression files in the source tree; failures print the shrunk case.
    // Rejections (prop_assume) scale with the case count, so do not cap them.
    Config { failure_persistence: None, max_global_rejects: u32::MAX, ..Config::default() }
}

/// The default-branch Zαβ inverse position.
/// How far FK's pose and b may be from the exact ones: forward kinematics
/// stops once the loop residual is below [`RESIDUAL_TOLERANCE`], which
/// leaves the unknowns off by up to that over σ_min of the 9×9 loop
/// Jacobian in (pose, b) — 1e-12 at a well-conditioned pose, more near a
/// direct singularity (factor 10 for the norm and the solver's scale).
fn fk_tolerance(g: &Geometry, c: &Configuration) -> f64 {
    let j = block(&jacobian(g, c), &[3, 4, 5, 6, 7, 8, 9, 10, 11]);
    1e-12f64.max(10.0 * RESIDUAL_TOLERANCE / j.singular_values().min())
}

fn ik(g: &Geometry, x: [f64; 3]) -> Result<Configuration, TestCaseError> {
    let sols = solve_all(g, Mode::ZAB, x).map_err(|e| TestCaseError::fail(format!("IK failed: {e}")))?;
    Ok(sols[0].solved.config)
}

/// Smallest σ_min/σ_max of the XYZ mode matrix for the XYZ property.
const MIN_XYZ_CONDITION: f64 = 0.05;

fn rotz(t: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), t).matrix()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn forward_of_inverse_is_the_identity(rb in robot(), x in zab()) {
        let g = rb.geometry();
        let c = ik(&g, x)?;
        let res = residual_norm(&g, &c);
        prop_assert!(res < 1e-12, "IK residual {res}");
        prop_assert!((c.pose.position.z - x[0]).abs() < 1e-12);
        prop_assert!((c.pose.alpha - x[1]).abs() < 1e-12 && (c.pose.beta - x[2]).abs() < 1e-12);
        let back = forward(&g, c.q.into(), None).map_err(|e| TestCaseError::fail(format!("FK failed: {e}")))?;
        let fc = back.solved.config;
        prop_assert!(residual_norm(&g, &fc) < 1e-12);
        let (pa, pb) = (fc.pose.to_array(), c.pose.to_array());
        let tol = fk_tolerance(&g, &c);
        for k in 0..6 {
            prop_assert!((pa[k] - pb[k]).abs() < tol, "pose[{}]: FK {} vs IK {} (tolerance {:e})", k, pa[k], pb[k], tol);
        }
        prop_assert!((fc.b - c.b).amax() < tol);
    }

    #[test]
    fn jacobian_routes_agree(rb in robot(), x in zab()) {
        let g = rb.geometry();
        let c = ik(&g, x)?;
        let j = Jacobians::new(&g, &c);
        let jdjm = j.jdjm.ok_or_else(|| TestCaseError::fail("JDJM undefined"))?;
        let jodjm = j.jodjm.ok_or_else(|| TestCaseError::fail("JODJM undefined"))?;
        let scale = jdjm.amax().max(1.0);
        let mut i0 = SMatrix::<f64, 6, 3>::zeros();
        i0.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
        let e = (j.jfijm.unwrap() * jdjm - i0).amax();
        prop_assert!(e < 1e-10, "JFIJM·JDJM − [I; 0] = {e}");
        let d = (jodjm.fixed_rows::<6>(0) - jdjm).amax();
        prop_assert!(d < 1e-10 * scale, "JODJM[0..6] − JDJM = {d} (|JDJM| {scale})");
        // det Jac = (cos α cos β)³ (MODEL §7).
        let want = (c.pose.alpha.cos() * c.pose.beta.cos()).powi(3);
        prop_assert!((j.jac.determinant() - want).abs() < 1e-13);
    }

    /// Turning the robot and the pose by Q = Rz(120°) maps the loop
    /// A_i + q_i z_B = P + R (b_i u_i − h_T) onto
    /// Q A_i + q_i z_B = QP + (Q R Qᵀ)(b_i Q u_i − h_T); with the relabelling
    /// of Robot::turned the new leg i is the old leg i − 1, so
    /// q' = (q3, q1, q2) and b' = (b3, b1, b2).
    #[test]
    fn turning_the_robot_permutes_the_legs(rb in robot(), x in zab()) {
        let g = rb.geometry();
        let c = ik(&g, x)?;
        let g2 = rb.turned().geometry();
        let perm = |v: Vector3<f64>| Vector3::new(v[2], v[0], v[1]);
        let back = forward(&g2, perm(c.q).into(), None)
            .map_err(|e| TestCaseError::fail(format!("FK on the turned robot failed: {e}")))?;
        let c2 = back.solved.config;
        let q = rotz(2.0 * PI / 3.0);
        let dp = (c2.pose.position - q * c.pose.position).amax();
        prop_assert!(dp < 1e-10, "P' − QP = {dp}");
        let dr = (c2.pose.rotation() - q * c.pose.rotation() * q.transpose()).amax();
        prop_assert!(dr < 1e-10, "R' − QRQᵀ = {dr}");
        prop_assert!((c2.b - perm(c.b)).amax() < 1e-10);
    }
}

/// The symmetric layout with random a and h: the closed-form branches.
fn symmetric_robot() -> impl Strategy<Value = Robot> {
    (0.1..=0.3f64, -0.1..=0.1f64).prop_map(|(a, h)| Robot {
        a,
        legs: [0.0, deg(120.0), deg(240.0)],
        branches: [0.0, deg(120.0), deg(240.0)],
        h,
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn symmetric_layout_round_trips_and_turns(rb in symmetric_robot(), x in zab()) {
        let g = rb.geometry();
        prop_assert!(g.is_symmetric());
        let c = ik(&g, x)?;
        prop_assert!(residual_norm(&g, &c) < 1e-12);
        let fc = forward(&g, c.q.into(), None)
            .map_err(|e| TestCaseError::fail(format!("FK failed: {e}")))?
            .solved
            .config;
        let (pa, pb) = (fc.pose.to_array(), c.pose.to_array());
        for k in 0..6 {
            prop_assert!((pa[k] - pb[k]).abs() < 1e-12, "pose[{}]: FK {} vs IK {}", k, pa[k], pb[k]);
        }
        // MODEL §7: det JFIJM never vanishes and Zαβ has no IKS below 90°
        // of tilt: both keep the sign they have at home, where by hand
        // det JFIJM = 6.75 a³ > 0 and det J_Zαβ = 2/(3√3 a²) > 0.
        let j = Jacobians::new(&g, &c);
        prop_assert!(j.jfijm.unwrap().determinant() > 0.0);
        let jz = psp3::model::jacobian::mode_matrix(&j.jdjm.unwrap(), &c, Mode::ZAB, true).unwrap();
        prop_assert!(jz.determinant() > 0.0);
        // Turning the symmetric robot gives the same robot: the turned pose
        // through the Zαβ closed form has the permuted actuators.
        let q = rotz(2.0 * PI / 3.0);
        let r2 = q * c.pose.rotation() * q.transpose();
        let (a2, b2) = (r2[(2, 1)].atan2(r2[(2, 2)]), -r2[(2, 0)].asin());
        let c2 = ik(&g, [x[0], a2, b2])?;
        prop_assert!((c2.q - Vector3::new(c.q[2], c.q[0], c.q[1])).amax() < 1e-10);
        prop_assert!((c2.pose.rotation() - r2).amax() < 1e-10);
    }

    #[test]
    fn xyz_inverse_finds_the_pose(rb in robot(), x in zab()) {
        let g = rb.geometry();
        let c = ik(&g, x)?;
        // Newton's basin of a solution shrinks to nothing at a fold of the
        // XYZ map (its IKS), where two solutions merge; the multi-start
        // cannot be expected to find a solution there. Keep poses whose XYZ
        // mode matrix ∂(x, y, z)/∂q is well conditioned.
        let jdjm = Jacobians::new(&g, &c).jdjm.unwrap();
        let sv = psp3::model::jacobian::mode_matrix(&jdjm, &c, Mode::XYZ, true).unwrap().singular_values();
        prop_assume!(sv.min() > MIN_XYZ_CONDITION * sv.max());
        let p = c.pose.position;
        let sols = solve_all(&g, Mode::XYZ, [p.x, p.y, p.z])
            .map_err(|e| TestCaseError::fail(format!("XYZ IK failed: {e}")))?;
        for s in &sols {
            prop_assert!(residual_norm(&g, &s.solved.config) < 1e-12);
            prop_assert!((s.solved.config.pose.position - p).amax() < 1e-12);
        }
        prop_assert!(
            sols.iter().any(|s| (s.solved.config.q - c.q).amax() < 1e-9),
            "the Zαβ configuration is not among the {} XYZ solutions {:?}",
            sols.len(),
            sols.iter()
                .map(|s| (s.branch, s.solved.config.pose.alpha, s.solved.config.pose.beta))
                .collect::<Vec<_>>()
        );
    }
}
