//! The Jacobians of MODEL.md §4 against numbers from outside the code under
//! test: central finite differences of the forward and inverse position, the
//! independent 9×9 overall route, hand derivations at the home pose, and an
//! independent force-balance route for the statics of §6.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};
use psp3::model::closure::residual_norm;
use psp3::model::inverse::{forward, solve_all, solve_branch, solve_near};
use psp3::model::jacobian::{actuator_forces, mode_matrix};
use psp3::model::{Branch, Configuration, Geometry, Jacobians, Mode, Pose};

type Matrix6x3 = SMatrix<f64, 6, 3>;

/// Step in the actuator coordinates (m) and in the mode inputs for the
/// central differences. The solvers stop at a loop residual of 1e-13 m, so
/// the rounding part of the error is ~1e-13/h ≈ 1e-8, the truncation part
/// ~h² · (third derivative) ≈ 1e-10 · 10³.
const H: f64 = 1e-5;
/// Step in the mode inputs for the inverse position: smaller, because
/// near the XYZ IKS (h = 0, small tilt) q(x) bends sharply (square-root
/// like), so the truncation error dominates.
const H_INV: f64 = 1e-6;
/// Tolerance for a finite-difference derivative (entries are O(1)–O(10)).
const FD_TOL: f64 = 5e-7;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// The axial vector of the skew part of `m`.
fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) / 2.0
}

/// A robot and one of its configurations.
struct Case {
    name: &'static str,
    g: Geometry,
    c: Configuration,
}

/// A non-symmetric robot: legs at 0°, 110°, 235°, branches at 20°, 100°,
/// 250° (different from the legs), a = 0.2 m, tool length `h`.
fn skew_geometry(h: f64) -> Geometry {
    Geometry::new(0.2, [0.0, deg(110.0), deg(235.0)], [deg(20.0), deg(100.0), deg(250.0)], h).unwrap()
}

fn first_solution(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Configuration {
    let sols = solve_all(g, mode, inputs).unwrap();
    let c = sols[0].solved.config;
    assert!(residual_norm(g, &c) < 1e-12);
    c
}

fn cases() -> Vec<Case> {
    let fum0 = Geometry::fum(0.0);
    let fum8 = Geometry::fum(0.08);
    let skew5 = skew_geometry(0.05);
    let skew0 = skew_geometry(0.0);
    vec![
        Case { name: "FUM h=0 Zαβ", g: fum0, c: first_solution(&fum0, Mode::ZAB, [0.2, deg(12.0), deg(-8.0)]) },
        Case {
            name: "FUM h=0 XYZ principal",
            g: fum0,
            c: solve_branch(&fum0, Mode::XYZ, [0.012, -0.018, 0.2], Some(Branch::Principal)).unwrap().solved.config,
        },
        Case {
            name: "FUM h=0.08 XYZ flat (Eq. 47 pose)",
            g: fum8,
            c: solve_branch(&fum8, Mode::XYZ, [0.0214, 0.0370, 0.2], Some(Branch::Flat)).unwrap().solved.config,
        },
        Case {
            name: "FUM h=0.08 Zαβ tilted",
            g: fum8,
            c: first_solution(&fum8, Mode::ZAB, [0.22, deg(-17.41), deg(30.15)]),
        },
        Case {
            name: "skew h=0.05 forward",
            g: skew5,
            c: forward(&skew5, [0.21, 0.18, 0.2], None).unwrap().solved.config,
        },
        Case { name: "skew h=0 Zαβ", g: skew0, c: first_solution(&skew0, Mode::ZAB, [0.25, deg(-10.0), deg(15.0)]) },
    ]
}

/// Forward kinematics warm-started at `near`; asserts it stayed on the
/// branch of `near` (the displacement is small).
fn fk(g: &Geometry, q: Vector3<f64>, near: &Pose) -> Configuration {
    let s = forward(g, q.into(), Some(*near)).unwrap();
    let c = s.solved.config;
    let jump = (c.pose.to_array().iter()).zip(near.to_array().iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(jump < 1e-2, "forward kinematics jumped branch by {jump}");
    c
}

/// Twist and ḃ of the configuration path q(s) = q0 + s d at s = 0, by
/// central differences of the forward kinematics. ω from Ṙ Rᵀ.
fn fd_twist(g: &Geometry, c: &Configuration, d: &Vector3<f64>) -> (Vector6<f64>, Vector3<f64>) {
    let cp = fk(g, c.q + d * H, &c.pose);
    let cm = fk(g, c.q - d * H, &c.pose);
    let v = (cp.pose.position - cm.pose.position) / (2.0 * H);
    let rdot = (cp.pose.rotation() - cm.pose.rotation()) / (2.0 * H);
    let w = vee(&(rdot * c.pose.rotation().transpose()));
    let bdot = (cp.b - cm.b) / (2.0 * H);
    (Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z), bdot)
}

/// ∂(x, y, z, α, β, γ)/∂q by central differences of the forward kinematics.
fn fd_pose_jacobian(g: &Geometry, c: &Configuration) -> Matrix6x3 {
    let mut out = Matrix6x3::zeros();
    for j in 0..3 {
        let d = Vector3::ith(j, 1.0);
        let p = fk(g, c.q + d * H, &c.pose).pose.to_array();
        let m = fk(g, c.q - d * H, &c.pose).pose.to_array();
        for k in 0..6 {
            out[(k, j)] = (p[k] - m[k]) / (2.0 * H);
        }
    }
    out
}

/// The 6×3 twist matrix by central differences (columns: q̇ = e_j).
fn fd_direct(g: &Geometry, c: &Configuration) -> (Matrix6x3, Matrix3<f64>) {
    let mut t = Matrix6x3::zeros();
    let mut b = Matrix3::zeros();
    for j in 0..3 {
        let (tw, bd) = fd_twist(g, c, &Vector3::ith(j, 1.0));
        t.set_column(j, &tw);
        b.set_column(j, &bd);
    }
    (t, b)
}

fn mode_inputs(c: &Configuration, mode: Mode) -> [f64; 3] {
    mode.vars().map(|v| c.pose.get(v))
}

/// ∂q/∂(inputs) by central differences of the inverse position: the named
/// branch on the symmetric layout, warm-started Newton elsewhere.
fn fd_inverse(g: &Geometry, c: &Configuration, mode: Mode, branch: Option<Branch>) -> Matrix3<f64> {
    let x0 = mode_inputs(c, mode);
    let solve = |x: [f64; 3]| -> Vector3<f64> {
        let s = match branch {
            Some(b) => solve_branch(g, mode, x, Some(b)).unwrap().solved.config,
            None => solve_near(g, mode, x, c).unwrap().config,
        };
        assert!((s.q - c.q).amax() < 1e-3, "inverse position jumped branch");
        s.q
    };
    let mut out = Matrix3::zeros();
    for k in 0..3 {
        let mut xp = x0;
        let mut xm = x0;
        xp[k] += H_INV;
        xm[k] -= H_INV;
        out.set_column(k, &((solve(xp) - solve(xm)) / (2.0 * H_INV)));
    }
    out
}

#[test]
fn inverse_jacobian_and_constraints_annihilate_a_finite_difference_twist() {
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        for d in [Vector3::new(0.3, -0.7, 0.5), Vector3::new(-1.0, 0.2, 0.9)] {
            let (t, _) = fd_twist(&case.g, &case.c, &d);
            let qdot = j.jijm.unwrap() * t;
            assert!((qdot - d).amax() < FD_TOL, "{}: JIJM t = {qdot:?}, q̇ = {d:?}", case.name);
            let c = j.jc * t;
            assert!(c.amax() < FD_TOL, "{}: Jc t = {c:?}", case.name);
            // [q̇; 0] = JFIJM t (Eq. 16).
            let full = j.jfijm.unwrap() * t;
            let want = Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0);
            assert!((full - want).amax() < FD_TOL, "{}: JFIJM t = {full:?}", case.name);
        }
    }
}

#[test]
fn direct_jacobian_matches_finite_differences_of_the_forward_kinematics() {
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        let (fd, _) = fd_direct(&case.g, &case.c);
        let jdjm = j.jdjm.unwrap();
        assert!((jdjm - fd).amax() < FD_TOL, "{}: JDJM {jdjm} vs FD {fd}", case.name);
        // And along a general direction.
        let d = Vector3::new(0.4, 1.1, -0.6);
        let (t, _) = fd_twist(&case.g, &case.c, &d);
        assert!((jdjm * d - t).amax() < FD_TOL, "{}", case.name);
    }
}

#[test]
fn overall_route_agrees_with_the_6x6_route_and_gives_branch_rates() {
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        let jodjm = j.jodjm.unwrap();
        let jdjm = j.jdjm.unwrap();
        let top = jodjm.fixed_rows::<6>(0).into_owned();
        let scale = jdjm.amax();
        assert!((top - jdjm).amax() < 1e-12 * scale, "{}: JODJM[0..6] {top} vs JDJM {jdjm}", case.name);
        let (_, bdot) = fd_direct(&case.g, &case.c);
        let bottom = jodjm.fixed_rows::<3>(6).into_owned();
        assert!((bottom - bdot).amax() < FD_TOL, "{}: JODJM[6..9] {bottom} vs FD ḃ {bdot}", case.name);
        // JOIJM [t; ḃ] = Jac,overall q̇ for an FD motion (Eqs. 25–26).
        let d = Vector3::new(0.2, -0.5, 0.8);
        let (t, bd) = fd_twist(&case.g, &case.c, &d);
        let x = nalgebra::SVector::<f64, 9>::from_fn(|k, _| if k < 6 { t[k] } else { bd[k - 6] });
        let lhs = j.joijm * x;
        let rhs = j.jac_overall * d;
        assert!((lhs - rhs).amax() < FD_TOL, "{}: JOIJM [t; ḃ] {lhs} vs Jac,overall q̇ {rhs}", case.name);
    }
}

#[test]
fn direct_jacobian_is_a_right_inverse_of_the_full_inverse_jacobian() {
    let mut i_0 = Matrix6x3::zeros();
    i_0.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        let jdjm = j.jdjm.unwrap();
        assert!((j.jfijm.unwrap() * jdjm - i_0).amax() < 1e-11, "{}", case.name);
        assert!((j.jijm.unwrap() * jdjm - Matrix3::identity()).amax() < 1e-11, "{}", case.name);
        assert!((j.jc * jdjm).amax() < 1e-11, "{}", case.name);
    }
}

#[test]
fn pose_rate_mode_matrix_is_the_derivative_of_the_inputs_wrt_q() {
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        let jdjm = j.jdjm.unwrap();
        let fd = fd_pose_jacobian(&case.g, &case.c);
        for (mode, rows) in [(Mode::XYZ, [0, 1, 2]), (Mode::ZAB, [2, 3, 4])] {
            let m = mode_matrix(&jdjm, &case.c, mode, true).unwrap();
            let want = Matrix3::from_fn(|r, k| fd[(rows[r], k)]);
            assert!((m - want).amax() < FD_TOL, "{} {}: {m} vs FD {want}", case.name, mode.name());
        }
    }
}

#[test]
fn inverse_mode_matrix_is_the_derivative_of_q_wrt_the_inputs() {
    let branch = |case: &Case, mode: Mode| -> Option<Branch> {
        if !case.g.is_symmetric() {
            None
        } else if mode.is_xyz() && case.g.h() != 0.0 {
            Some(Branch::Flat)
        } else {
            Some(Branch::Principal)
        }
    };
    for case in cases() {
        let jdjm = Jacobians::new(&case.g, &case.c).jdjm.unwrap();
        for mode in [Mode::XYZ, Mode::ZAB] {
            // The closed-form branches only take the inputs they were built
            // for: the XYZ branches only at the XYZ cases.
            let b = branch(&case, mode);
            if case.g.is_symmetric() && mode.is_xyz() && !case.name.contains("XYZ") {
                continue;
            }
            let inv = mode_matrix(&jdjm, &case.c, mode, true).unwrap().try_inverse().unwrap();
            let fd = fd_inverse(&case.g, &case.c, mode, b);
            let tol = FD_TOL * fd.amax().max(1.0);
            assert!((inv - fd).amax() < tol, "{} {}: J⁻¹ {inv} vs FD {fd}", case.name, mode.name());
        }
    }
}

#[test]
fn twist_mode_matrix_is_rows_vz_wx_wy_and_differs_from_euler_rates_off_home() {
    let g = Geometry::fum(0.0);
    // Home pose: β = γ = 0 so E = I and both matrices agree.
    let home = first_solution(&g, Mode::ZAB, [0.2, 0.0, 0.0]);
    let jd = Jacobians::new(&g, &home).jdjm.unwrap();
    let tw = mode_matrix(&jd, &home, Mode::ZAB, false).unwrap();
    let pr = mode_matrix(&jd, &home, Mode::ZAB, true).unwrap();
    assert!((tw - pr).amax() < 1e-12);

    for h in [0.0, 0.08] {
        let g = Geometry::fum(h);
        let c = first_solution(&g, Mode::ZAB, [0.2, deg(-17.41), deg(30.15)]);
        let jd = Jacobians::new(&g, &c).jdjm.unwrap();
        let (fd, _) = fd_direct(&g, &c);
        let tw = mode_matrix(&jd, &c, Mode::ZAB, false).unwrap();
        assert_eq!(tw, Matrix3::from_fn(|r, k| jd[(2 + r, k)]), "rows (vz, ωx, ωy) of JDJM");
        let want = Matrix3::from_fn(|r, k| fd[(2 + r, k)]);
        assert!((tw - want).amax() < FD_TOL, "h={h}: twist mode matrix {tw} vs FD rows (vz, ωx, ωy) {want}");
        let pr = mode_matrix(&jd, &c, Mode::ZAB, true).unwrap();
        // ω ≠ Euler rates at β = 30°: the difference is O(1 − cos β)·|J|,
        // far above the FD tolerance.
        assert!((tw - pr).amax() > 0.05 * tw.amax(), "h={h}: the two Zαβ matrices should differ here");
    }
}

#[test]
fn det_jac_is_cos_alpha_cos_beta_cubed() {
    for case in cases() {
        let j = Jacobians::new(&case.g, &case.c);
        let p = case.c.pose;
        let want = (p.alpha.cos() * p.beta.cos()).powi(3);
        assert!((j.jac.determinant() - want).abs() < 1e-14, "{}", case.name);
    }
}

/// At the home pose (h = 0, P = T = (0, 0, z), R = I) r_i = a u_i,
/// m = z_B, b̂_i = u_i, e_i = z_B × u_i = (−s_i, c_i, 0) with
/// (c_i, s_i) = (cos θ_i, sin θ_i). Then u_i × z_B = (s_i, −c_i, 0) and
/// u_i × e_i = z_B, so
///   JIJM row i = [0, 0, 1,  a s_i, −a c_i, 0]
///   Jc   row i = [−s_i, c_i, 0,  0, 0, a].
/// (vz, ωx, ωy) appear only in JIJM and (vx, vy, ωz) only in Jc; the column
/// permutation (vz, ωx, ωy, vx, vy, ωz) is the 5-cycle (0 2 4 1 3), even, so
/// det JFIJM = det A · det B with
///   A = [1, a s_i, −a c_i]_i,  det A = (3√3/2) a²,
///   B = [−s_i, c_i, a]_i,      det B = (3√3/2) a,
/// i.e. det JFIJM = (27/4) a³ = 6.75 a³ (0.0400 for a = 0.181 m).
///
/// Inverting: Jc t = 0 gives −s_i vx + c_i vy + a ωz = 0 for all i; summing
/// (Σ s_i = Σ c_i = 0) gives ωz = 0, then vx = vy = 0. JIJM gives
/// q̇_i = vz + a (ωx s_i − ωy c_i): Σ q̇_i = 3 vz; q̇2 − q̇3 = √3 a ωx;
/// Σ c_i q̇_i = −(3/2) a ωy. Hence the JDJM rows
///   vz = (1/3, 1/3, 1/3), ωx = (0, 1, −1)/(√3 a), ωy = (−2, 1, 1)/(3a),
/// and the rows vx, vy, ωz vanish. det of the Zαβ rows = 2/(3√3 a²).
#[test]
fn home_pose_by_hand() {
    let g = Geometry::fum(0.0);
    let a = g.a();
    for z in [0.15, 0.2, 0.3] {
        let c = first_solution(&g, Mode::ZAB, [z, 0.0, 0.0]);
        let j = Jacobians::new(&g, &c);
        let det = j.jfijm.unwrap().determinant();
        assert!((det - 6.75 * a.powi(3)).abs() < 1e-14, "det JFIJM = {det}");
        assert!((det - 0.0400).abs() < 5e-5, "MODEL §7: det JFIJM ≈ 0.040 at home");
        let k = 1.0 / (3f64.sqrt() * a);
        let l = 1.0 / (3.0 * a);
        #[rustfmt::skip]
        let want = Matrix6x3::from_row_slice(&[
            0.0, 0.0, 0.0,
            0.0, 0.0, 0.0,
            1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0,
            0.0, k, -k,
            -2.0 * l, l, l,
            0.0, 0.0, 0.0,
        ]);
        let jd = j.jdjm.unwrap();
        assert!((jd - want).amax() < 1e-12, "JDJM at home: {jd}");
        // The paper's printed values (§10) to their 4 digits.
        assert!((jd[(3, 1)] - 3.1898).abs() < 1e-4 && (jd[(4, 0)] + 3.6832).abs() < 1e-4);
        let det_zab = mode_matrix(&jd, &c, Mode::ZAB, true).unwrap().determinant();
        assert!((det_zab - 2.0 / (3.0 * 3f64.sqrt() * a * a)).abs() < 1e-10);
        assert!((det_zab - 11.75).abs() < 5e-3, "paper: det(JDJM_Zαβ) = 11.75");
    }
}

/// Independent statics: leg i pushes the MS at S_i with a force F_i that has
/// no component along b̂_i (frictionless passive slider) and no moment
/// (spherical joint): F_i = μ_i n_i + λ_i e_i with n_i = b̂_i × e_i. The
/// legs' forces sum to the wrench W = (F, M about P) that the MS exerts,
/// and the actuator force is the component along the rod, f_i = F_i · z_B
/// (the power the rod delivers is F_i · Ṡ_i = F_i · z_B q̇_i).
fn statics_by_force_balance(g: &Geometry, c: &Configuration, w: &Vector6<f64>) -> Vector3<f64> {
    let r = c.pose.rotation();
    let mut a = Matrix6::zeros();
    let mut dirs = [[Vector3::zeros(); 2]; 3];
    for i in 0..3 {
        let bhat = r * g.branch_dir(i);
        let e = Vector3::z().cross(&bhat).normalize();
        let n = bhat.cross(&e);
        let ri = g.base_point(i) + Vector3::z() * c.q[i] - c.pose.position;
        for (k, d) in [n, e].into_iter().enumerate() {
            let m = ri.cross(&d);
            for row in 0..3 {
                a[(row, 2 * i + k)] = d[row];
                a[(3 + row, 2 * i + k)] = m[row];
            }
            dirs[i][k] = d;
        }
    }
    let x = a.lu().solve(w).unwrap();
    Vector3::from_fn(|i, _| (dirs[i][0] * x[2 * i] + dirs[i][1] * x[2 * i + 1]).z)
}

#[test]
fn statics_by_hand_at_home_and_at_the_xyz_iks() {
    let g = Geometry::fum(0.0);
    for z in [0.15, 0.2, 0.28] {
        // The home pose is also the XYZ IKS when h = 0 (x = y = 0).
        let c = solve_branch(&g, Mode::XYZ, [0.0, 0.0, z], None).unwrap().solved.config;
        let jd = Jacobians::new(&g, &c).jdjm.unwrap();
        // 3 N straight up shared equally by the three rods.
        let f = actuator_forces(&jd, &Vector6::new(0.0, 0.0, 3.0, 0.0, 0.0, 0.0));
        assert!((f - Vector3::repeat(1.0)).amax() < 1e-12, "f = {f}");
        // Fx, Fy, Mz are carried by the rods' guides, not the actuators.
        for k in [0, 1, 5] {
            let f = actuator_forces(&jd, &Vector6::ith(k, 1.0));
            assert!(f.amax() < 1e-12, "wrench component {k}: f = {f}");
        }
        // A moment about x: by the hand JDJM, f = Mx (0, 1, −1)/(√3 a).
        let f = actuator_forces(&jd, &Vector6::new(0.0, 0.0, 0.0, 0.5, 0.0, 0.0));
        let k = 0.5 / (3f64.sqrt() * g.a());
        assert!((f - Vector3::new(0.0, k, -k)).amax() < 1e-12, "f = {f}");
    }
}

#[test]
fn statics_agree_with_an_independent_force_balance() {
    for case in cases() {
        let jd = Jacobians::new(&case.g, &case.c).jdjm.unwrap();
        for w in [Vector6::new(0.0, 0.0, 3.0, 0.0, 0.0, 0.0), Vector6::new(1.5, -2.0, 4.0, 0.3, -0.2, 0.1)] {
            let f = actuator_forces(&jd, &w);
            let want = statics_by_force_balance(&case.g, &case.c, &w);
            assert!((f - want).amax() < 1e-10 * want.amax().max(1.0), "{}: f = {f}, balance gives {want}", case.name);
        }
        // Virtual work with a displacement from the forward kinematics:
        // f · δq = F · δP + M · δφ.
        let w = Vector6::new(0.7, 0.4, -2.0, 0.05, 0.2, -0.1);
        let f = actuator_forces(&jd, &w);
        let d = Vector3::new(0.5, -0.3, 0.8);
        let (t, _) = fd_twist(&case.g, &case.c, &d);
        assert!((f.dot(&d) - w.dot(&t)).abs() < 1e-5, "{}", case.name);
    }
}

#[test]
fn cases_are_off_special_loci() {
    // Guard on the cases themselves: the chosen poses are genuinely tilted
    // and off-centre, so the checks above are not on special loci.
    for case in cases() {
        let p = case.c.pose;
        assert!(p.alpha.abs() + p.beta.abs() > deg(3.0), "{}", case.name);
        assert!(p.alpha.abs() < PI / 2.0 && p.beta.abs() < PI / 2.0);
    }
}
