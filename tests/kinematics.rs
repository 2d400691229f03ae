//! Position kinematics (MODEL.md §1–3) against references from outside the
//! code under test: round trips through the forward kinematics, the generic
//! 9-equation Newton, an independent re-derivation of the parasitic yaw by
//! bisection on the concurrency of the three branch lines, symmetries derived
//! by hand, and the fold of the XYZ flat branch.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use psp3::model::closed_form;
use psp3::model::closure::residual_norm;
use psp3::model::inverse::{forward, solve_all, solve_branch};
use psp3::model::mode::classify_all;
use psp3::model::solver;
use psp3::model::{Branch, Configuration, Error, Geometry, Mode, PoseVar};

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// R = Rz(γ) Ry(β) Rx(α) built from nalgebra's axis-angle rotations, not
/// from the crate.
fn rot(alpha: f64, beta: f64, gamma: f64) -> Matrix3<f64> {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), gamma)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), beta)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
    *r.matrix()
}

/// (α, β, γ) of R = Rz(γ) Ry(β) Rx(α) for |β| < 90°.
fn euler(r: &Matrix3<f64>) -> (f64, f64, f64) {
    ((r[(2, 1)]).atan2(r[(2, 2)]), -(r[(2, 0)]).asin(), (r[(1, 0)]).atan2(r[(0, 0)]))
}

fn skew_geometry(h: f64) -> Geometry {
    Geometry::new(0.2, [0.0, deg(110.0), deg(235.0)], [deg(20.0), deg(100.0), deg(250.0)], h).unwrap()
}

fn assert_pose_eq(a: &Configuration, b: &Configuration, tol: f64, what: &str) {
    let (pa, pb) = (a.pose.to_array(), b.pose.to_array());
    for k in 0..6 {
        assert!((pa[k] - pb[k]).abs() < tol, "{what}: pose[{k}] {} vs {}", pa[k], pb[k]);
    }
}

fn assert_config_eq(a: &Configuration, b: &Configuration, tol: f64, what: &str) {
    assert_pose_eq(a, b, tol, what);
    assert!((a.q - b.q).amax() < tol, "{what}: q {} vs {}", a.q, b.q);
    assert!((a.b - b.b).amax() < tol, "{what}: b {} vs {}", a.b, b.b);
}

fn assert_inputs(c: &Configuration, mode: Mode, inputs: [f64; 3], tol: f64, what: &str) {
    for (k, v) in mode.vars().iter().enumerate() {
        assert!((c.pose.get(*v) - inputs[k]).abs() < tol, "{what}: {} = {} ≠ {}", v.name(), c.pose.get(*v), inputs[k]);
    }
}

/// Forward kinematics from a cold start must give back the pose (and b).
fn round_trip(g: &Geometry, c: &Configuration, what: &str) {
    let back = forward(g, c.q.into(), None).unwrap().solved.config;
    assert_config_eq(&back, c, 1e-12, what);
}

#[test]
fn forward_of_inverse_is_the_identity() {
    let g0 = Geometry::fum(0.0);
    for x in [[0.01, 0.02, 0.2], [-0.03, 0.015, 0.25], [0.04, -0.035, 0.15], [0.0, 0.0, 0.2]] {
        let sols = solve_all(&g0, Mode::XYZ, x).unwrap();
        let names: Vec<String> = sols.iter().map(|s| s.branch.name()).collect();
        if x[0] != 0.0 {
            assert!(
                names.contains(&"principal".to_string()) && names.contains(&"mirror".to_string()),
                "{x:?}: {names:?}"
            );
        }
        for s in &sols {
            assert_inputs(&s.solved.config, Mode::XYZ, x, 1e-12, "XYZ h=0");
            round_trip(&g0, &s.solved.config, &format!("XYZ h=0 {x:?} {}", s.branch));
        }
    }
    let g8 = Geometry::fum(0.08);
    for x in [[0.0214, 0.0370, 0.2], [-0.02, 0.01, 0.18], [0.02, -0.015, 0.22], [0.0, 0.0, 0.2]] {
        let c = solve_branch(&g8, Mode::XYZ, x, Some(Branch::Flat)).unwrap().solved.config;
        assert_inputs(&c, Mode::XYZ, x, 1e-12, "XYZ h=0.08 flat");
        round_trip(&g8, &c, &format!("XYZ h=0.08 flat {x:?}"));
    }
    for h in [0.0, 0.08, -0.05] {
        let g = Geometry::fum(h);
        for x in [[0.2, deg(20.0), deg(-30.0)], [0.25, deg(-35.0), deg(10.0)], [0.15, deg(5.0), deg(40.0)]] {
            let c = solve_branch(&g, Mode::ZAB, x, None).unwrap().solved.config;
            assert_inputs(&c, Mode::ZAB, x, 1e-15, "Zαβ");
            round_trip(&g, &c, &format!("Zαβ h={h} {x:?}"));
        }
    }
}

/// For h = 0 the (α, β) → (−α, −β) map keeps (R u_i)_xy (so T_xy, γ and b_i)
/// and flips (R u_i)_z, hence q_i − z.
#[test]
fn xyz_branches_are_mirror_images_when_h_is_zero() {
    let g = Geometry::fum(0.0);
    for x in [[0.01, 0.02, 0.2], [-0.03, 0.015, 0.25], [0.04, -0.035, 0.15]] {
        let p = solve_branch(&g, Mode::XYZ, x, Some(Branch::Principal)).unwrap().solved.config;
        let m = solve_branch(&g, Mode::XYZ, x, Some(Branch::Mirror)).unwrap().solved.config;
        assert!(p.pose.alpha.abs() > 1e-3, "the two branches must be distinct");
        assert!((p.pose.alpha + m.pose.alpha).abs() < 1e-12);
        assert!((p.pose.beta + m.pose.beta).abs() < 1e-12);
        assert!((p.pose.gamma - m.pose.gamma).abs() < 1e-12);
        assert!((p.centre(&g) - m.centre(&g)).amax() < 1e-12);
        assert!((p.b - m.b).amax() < 1e-12);
        let z = Vector3::repeat(x[2]);
        assert!(((p.q - z) + (m.q - z)).amax() < 1e-12);
        for c in [p, m] {
            assert_inputs(&c, Mode::XYZ, x, 1e-12, "mirror pair");
            assert!(residual_norm(&g, &c) < 1e-12);
        }
    }
}

/// The concurrency determinant of the three lines t_xy + s w_i through
/// A_i (symmetric layout), with w_i = (R u_i)_xy built independently.
fn concurrency(a: f64, alpha: f64, beta: f64, gamma: f64) -> f64 {
    let r = rot(alpha, beta, gamma);
    let m = Matrix3::from_fn(|i, k| {
        let th = 2.0 * PI * i as f64 / 3.0;
        let w = r * Vector3::new(th.cos(), th.sin(), 0.0);
        let n = Vector2::new(-w.y, w.x);
        let ai = Vector2::new(a * th.cos(), a * th.sin());
        [n.x, n.y, n.dot(&ai)][k]
    });
    m.determinant()
}

/// The γ root of the concurrency determinant in (−60°, 60°), by bisection,
/// checking on a fine scan that it is the only sign change there.
fn gamma_by_bisection(a: f64, alpha: f64, beta: f64) -> f64 {
    let (lo, hi) = (-PI / 3.0, PI / 3.0);
    let n = 600;
    let f = |g: f64| concurrency(a, alpha, beta, g);
    let xs: Vec<f64> = (0..=n).map(|k| lo + (hi - lo) * k as f64 / n as f64).collect();
    let changes: Vec<usize> = (0..n).filter(|&k| f(xs[k]).signum() != f(xs[k + 1]).signum()).collect();
    assert_eq!(changes.len(), 1, "α={alpha} β={beta}: {} sign changes", changes.len());
    let (mut l, mut h) = (xs[changes[0]], xs[changes[0] + 1]);
    for _ in 0..200 {
        let mid = 0.5 * (l + h);
        if mid <= l || mid >= h {
            break;
        }
        if f(mid).signum() == f(l).signum() {
            l = mid;
        } else {
            h = mid;
        }
    }
    0.5 * (l + h)
}

/// Intersection of the lines through A_1 and A_2 along w_1, w_2.
fn meeting_point(a: f64, alpha: f64, beta: f64, gamma: f64) -> Vector2<f64> {
    let r = rot(alpha, beta, gamma);
    let line = |i: usize| {
        let th = 2.0 * PI * i as f64 / 3.0;
        let w = r * Vector3::new(th.cos(), th.sin(), 0.0);
        (Vector2::new(a * th.cos(), a * th.sin()), Vector2::new(w.x, w.y))
    };
    let ((p1, w1), (p2, w2)) = (line(0), line(1));
    // p1 + s w1 = p2 + t w2.
    let m = nalgebra::Matrix2::new(w1.x, -w2.x, w1.y, -w2.y);
    let st = m.lu().solve(&(p2 - p1)).unwrap();
    p1 + w1 * st[0]
}

#[test]
fn parasitic_yaw_and_centre_rederived_by_bisection() {
    let a = 0.181;
    for (al, be) in [(0.0, 0.0), (0.3, -0.2), (-0.5, 0.6), (0.7, 0.7), (deg(-17.41), deg(30.15)), (0.1, 0.9)] {
        let gb = gamma_by_bisection(a, al, be);
        let gc = closed_form::gamma(al, be);
        assert!((gb - gc).abs() < 1e-12, "α={al} β={be}: bisection {gb}, closed form {gc}");
        let t = meeting_point(a, al, be, gb);
        let tc = closed_form::centre_xy(a, al, be);
        assert!((t - tc).amax() < 1e-12, "α={al} β={be}: lines meet at {t}, closed form {tc}");
    }
}

#[test]
fn closed_form_agrees_with_generic_newton_from_a_perturbed_start() {
    for h in [0.0, 0.08, -0.06] {
        let g = Geometry::fum(h);
        for (z, al, be) in [(0.2, 0.3, -0.2), (0.25, -0.5, 0.6), (0.15, deg(-17.41), deg(30.15)), (0.2, 0.05, 0.02)] {
            let start = Configuration {
                pose: psp3::model::Pose { position: Vector3::new(0.012, -0.009, z), alpha: al, beta: be, gamma: 0.07 },
                q: Vector3::new(z + 0.01, z - 0.02, z + 0.015),
                b: Vector3::new(0.16, 0.2, 0.19),
            };
            let s = solver::solve(&g, &start, &Mode::ZAB.unknown_coords()).unwrap();
            let newton = s.config;
            assert!(s.iterations > 0 && s.residual < 1e-12);
            let cf = closed_form::configuration(&g, z, al, be);
            assert_config_eq(&newton, &cf, 1e-12, &format!("h={h} α={al} β={be}"));
            assert!((newton.pose.gamma - closed_form::gamma(al, be)).abs() < 1e-12);
            let t = newton.centre(&g);
            assert!((t.xy() - closed_form::centre_xy(g.a(), al, be)).amax() < 1e-12);
        }
    }
}

#[test]
fn every_solution_closes_the_loop() {
    let cases: Vec<(Geometry, Mode, [f64; 3])> = vec![
        (Geometry::fum(0.0), Mode::XYZ, [0.02, -0.01, 0.2]),
        (Geometry::fum(0.08), Mode::XYZ, [0.0214, 0.037, 0.2]),
        (Geometry::fum(0.08), Mode::XYZ, [-0.01, 0.015, 0.25]),
        (Geometry::fum(-0.08), Mode::XYZ, [0.01, 0.01, 0.2]),
        (Geometry::fum(0.0), Mode::ZAB, [0.2, 0.3, -0.4]),
        (Geometry::fum(0.08), Mode::ZAB, [0.2, deg(-17.41), deg(30.15)]),
        (skew_geometry(0.05), Mode::ZAB, [0.2, 0.1, -0.2]),
        (skew_geometry(0.05), Mode::XYZ, [0.01, 0.005, 0.2]),
        (skew_geometry(0.0), Mode::XYZ, [0.01, 0.02, 0.2]),
    ];
    for (g, mode, x) in cases {
        let sols = solve_all(&g, mode, x).unwrap();
        assert!(!sols.is_empty());
        for s in &sols {
            let res = residual_norm(&g, &s.solved.config);
            assert!(res < 1e-12, "{} {x:?} {}: residual {res}", mode.name(), s.branch);
            assert!((s.solved.residual - res).abs() < 1e-15, "reported residual is the real one");
            assert_inputs(&s.solved.config, mode, x, 1e-12, &mode.name());
        }
    }
}

/// Q = Rz(120°) maps A_i → A_{i+1} and u_i → u_{i+1}. Applying Q to the
/// loop A_i + q_i z_B = P + R (b_i u_i − h_T) gives
/// A_{i+1} + q_i z_B = QP + (Q R Qᵀ)(b_i u_{i+1} − h_T): the rotated pose
/// (QP, QRQᵀ) has q'_{i+1} = q_i, i.e. q' = (q3, q1, q2), and b' likewise.
#[test]
fn rotating_the_pose_by_120_degrees_permutes_the_actuators() {
    let q120 = rot(0.0, 0.0, 2.0 * PI / 3.0);
    let perm = |v: Vector3<f64>| Vector3::new(v[2], v[0], v[1]);
    for h in [0.0, 0.08] {
        let g = Geometry::fum(h);
        // Zαβ: rotate the tilt.
        for (z, al, be) in [(0.2, 0.3, -0.2), (0.22, deg(-17.41), deg(30.15))] {
            let c = solve_branch(&g, Mode::ZAB, [z, al, be], None).unwrap().solved.config;
            let r2 = q120 * c.pose.rotation() * q120.transpose();
            let (a2, b2, g2) = euler(&r2);
            let c2 = solve_branch(&g, Mode::ZAB, [z, a2, b2], None).unwrap().solved.config;
            assert!((c2.pose.gamma - g2).abs() < 1e-12, "the rotated yaw is the parasitic one");
            assert!((c2.pose.position - q120 * c.pose.position).amax() < 1e-12);
            assert!((c2.q - perm(c.q)).amax() < 1e-12, "h={h}: q' = {} vs (q3, q1, q2) = {}", c2.q, perm(c.q));
            assert!((c2.b - perm(c.b)).amax() < 1e-12);
        }
        // XYZ: rotate the tip. For h = 0 the principal/mirror labels may
        // swap under the rotation, so look among all solutions.
        let x0 = if h == 0.0 { [0.02, -0.01, 0.2] } else { [0.0214, 0.037, 0.2] };
        let branch = if h == 0.0 { Branch::Principal } else { Branch::Flat };
        let c = solve_branch(&g, Mode::XYZ, x0, Some(branch)).unwrap().solved.config;
        let p2 = q120 * c.pose.position;
        let sols = solve_all(&g, Mode::XYZ, [p2.x, p2.y, p2.z]).unwrap();
        let hit = sols.iter().find(|s| (s.solved.config.q - perm(c.q)).amax() < 1e-10);
        let hit = hit.unwrap_or_else(|| panic!("h={h}: no XYZ solution with q = {}", perm(c.q)));
        let r2 = q120 * c.pose.rotation() * q120.transpose();
        assert!((hit.solved.config.pose.rotation() - r2).amax() < 1e-10);
        assert!((hit.solved.config.b - perm(c.b)).amax() < 1e-10);
        if h != 0.0 {
            assert_eq!(hit.branch, Branch::Flat, "the flat branch maps to itself");
        }
    }
}

/// MODEL §1: h → −h is (α, β) → (−α, −β) with q_i − z_P mirrored. With
/// (α, β) negated, (R u_i)_xy is unchanged (same T_xy, γ, b_i), (R u_i)_z
/// and (R z_T)_xy flip; so P_xy = T_xy + h (R z_T)_xy is the same for −h,
/// and z_T = z_P − h cα cβ moves to z_P + h cα cβ: q_i − z_P flips.
#[test]
fn negating_h_mirrors_the_tilt_and_the_actuators() {
    let mirrored = |q: Vector3<f64>, z: f64| Vector3::repeat(2.0 * z) - q;
    for h in [0.08, 0.12] {
        let (gp, gm) = (Geometry::fum(h), Geometry::fum(-h));
        for (z, al, be) in [(0.2, 0.3, -0.2), (0.25, deg(-17.41), deg(30.15))] {
            let cp = closed_form::configuration(&gp, z, al, be);
            let cm = closed_form::configuration(&gm, z, -al, -be);
            assert!((cp.pose.position - cm.pose.position).amax() < 1e-15);
            assert!((cp.pose.gamma - cm.pose.gamma).abs() < 1e-15);
            assert!((cp.b - cm.b).amax() < 1e-15);
            assert!((mirrored(cp.q, z) - cm.q).amax() < 1e-15);
            assert!(residual_norm(&gm, &cm) < 1e-14);
        }
        // Through the XYZ flat branches (same P for ±h, so the same fold):
        // radius 0.02 m is inside it (it scales like h²/a; for 0.08 m its
        // nearest point is beyond 0.03 m, see flat_branch_ends_at_the_fold),
        // and so is the Eq. 47 point in the cusp direction 60°.
        for x in [[0.02, 0.0, 0.2], [-0.01, 0.015, 0.22], [0.0, -0.02, 0.18], [0.0214, 0.037, 0.2]] {
            let cp = solve_branch(&gp, Mode::XYZ, x, Some(Branch::Flat)).unwrap().solved.config;
            let cm = solve_branch(&gm, Mode::XYZ, x, Some(Branch::Flat)).unwrap().solved.config;
            assert!(cp.pose.alpha.abs() + cp.pose.beta.abs() > 1e-3);
            assert!((cp.pose.alpha + cm.pose.alpha).abs() < 1e-12 && (cp.pose.beta + cm.pose.beta).abs() < 1e-12);
            assert!((cp.pose.gamma - cm.pose.gamma).abs() < 1e-12);
            assert!((mirrored(cp.q, x[2]) - cm.q).amax() < 1e-12, "h={h} {x:?}");
            assert!((cp.b - cm.b).amax() < 1e-12);
        }
    }
    // The claim does not need the symmetric layout: check it through the
    // generic forward kinematics on a non-symmetric robot.
    for h in [0.05, -0.04] {
        let (gp, gm) = (skew_geometry(h), skew_geometry(-h));
        for q in [[0.21, 0.18, 0.2], [0.16, 0.22, 0.19]] {
            let cp = forward(&gp, q, None).unwrap().solved.config;
            let z = cp.pose.position.z;
            let qm = mirrored(Vector3::from(q), z);
            let cm = forward(&gm, qm.into(), None).unwrap().solved.config;
            assert!((cp.pose.position - cm.pose.position).amax() < 1e-12, "h={h} {q:?}");
            assert!((cp.pose.alpha + cm.pose.alpha).abs() < 1e-12 && (cp.pose.beta + cm.pose.beta).abs() < 1e-12);
            assert!((cp.pose.gamma - cm.pose.gamma).abs() < 1e-12);
            assert!((cp.b - cm.b).amax() < 1e-12);
        }
    }
}

#[test]
fn forward_kinematics_round_trips_through_the_generic_inverse_on_a_skew_robot() {
    for h in [0.0, 0.05, -0.07] {
        let g = skew_geometry(h);
        assert!(!g.is_symmetric());
        for q in [[0.21, 0.18, 0.2], [0.25, 0.2, 0.22], [0.15, 0.19, 0.17], [0.2, 0.2, 0.2]] {
            // Equal actuators give the flat pose, which for h = 0 is the
            // XYZ IKS: skip XYZ there.
            let flat_iks = h == 0.0 && q[0] == q[1] && q[1] == q[2];
            let c = forward(&g, q, None).unwrap().solved.config;
            assert!(residual_norm(&g, &c) < 1e-12);
            assert!((c.q - Vector3::from(q)).amax() == 0.0, "forward keeps q");
            for mode in [Mode::ZAB, Mode::XYZ] {
                if flat_iks && mode.is_xyz() {
                    continue;
                }
                let x = mode.vars().map(|v| c.pose.get(v));
                let sols = solve_all(&g, mode, x).unwrap();
                let hit = sols.iter().find(|s| (s.solved.config.q - c.q).amax() < 1e-10);
                let hit =
                    hit.unwrap_or_else(|| panic!("h={h} {q:?} {}: q not among {} solutions", mode.name(), sols.len()));
                assert_config_eq(&hit.solved.config, &c, 1e-10, &format!("h={h} {q:?} {}", mode.name()));
            }
        }
    }
}

#[test]
fn exactly_the_ten_z_modes_are_feasible_and_each_solves() {
    for g in [Geometry::fum(0.0), Geometry::fum(0.08), skew_geometry(0.05)] {
        let classes = classify_all(&g).unwrap();
        assert_eq!(classes.len(), 20);
        let mut names: Vec<String> = classes.iter().map(|c| c.mode.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 20, "20 distinct modes");
        for cl in &classes {
            let has_z = cl.mode.position(PoseVar::Z).is_some();
            assert_eq!(cl.feasible, has_z, "{}: feasible = {}, rank {}", cl.mode.name(), cl.feasible, cl.rank);
            assert_eq!(cl.rank, if has_z { 9 } else { 8 }, "{}", cl.mode.name());
            assert!(!cl.reason.is_empty());
        }
        assert_eq!(classes.iter().filter(|c| c.feasible).count(), 10);

        // A generic configuration (tilted, off-centre), then each feasible
        // mode's inverse position at its inputs.
        let generic = forward(&g, [0.24, 0.17, 0.2], None).unwrap().solved.config;
        assert!(generic.pose.alpha.abs() > 0.05 && generic.pose.beta.abs() > 0.05);
        for cl in classes.iter().filter(|c| c.feasible) {
            let x = cl.mode.vars().map(|v| generic.pose.get(v));
            let sols = solve_all(&g, cl.mode, x).unwrap_or_else(|e| panic!("{}: {e}", cl.mode.name()));
            for s in &sols {
                assert!(residual_norm(&g, &s.solved.config) < 1e-12, "{}", cl.mode.name());
                assert_inputs(&s.solved.config, cl.mode, x, 1e-12, &cl.mode.name());
            }
            assert!(
                sols.iter().any(|s| (s.solved.config.q - generic.q).amax() < 1e-9),
                "{}: the generic configuration is not among the solutions",
                cl.mode.name()
            );
        }
    }
}

/// Small-angle analysis of the flat branch (h ≠ 0): with w = α − iβ the
/// centre moves by (a/4) w² and the tool adds h (R z_T)_xy ≈ −i h w̄, so
/// p ≈ (a/4) w² − i h w̄. The fold is |∂p/∂w| = |∂p/∂w̄|, |w| = 2h/a, whose
/// image (h²/a)(e^{2iφ} − 2i e^{−iφ}) is a deltoid with cusps where
/// e^{3iφ} = −i, i.e. in the directions 60°, 180°, 300° of the tip plane.
/// h → −h with w → −w leaves p unchanged: the same fold for either sign
/// (MODEL §1). MODEL §7 puts the cusps at radius ≈ 0.0645 m for h = 0.08 m;
/// they are the farthest points of the fold, so nothing beyond is on the
/// flat branch.
#[test]
fn flat_branch_ends_at_the_fold() {
    for h in [0.08, -0.08] {
        flat_branch_ends_at_the_fold_for(h);
    }
}

fn flat_branch_ends_at_the_fold_for(h: f64) {
    let g = Geometry::fum(h);
    let at = |r: f64, th: f64| [r * deg(th).cos(), r * deg(th).sin(), 0.2];
    for th in [60.0, 180.0, 300.0] {
        for r in [0.05, 0.063] {
            let c = solve_branch(&g, Mode::XYZ, at(r, th), Some(Branch::Flat))
                .unwrap_or_else(|e| panic!("r={r} θ={th}: {e}"))
                .solved
                .config;
            assert_inputs(&c, Mode::XYZ, at(r, th), 1e-12, "inside the fold");
            assert!(residual_norm(&g, &c) < 1e-12);
        }
        for r in [0.066, 0.07] {
            match solve_branch(&g, Mode::XYZ, at(r, th), Some(Branch::Flat)) {
                Err(Error::NoSolution { branch, .. }) => assert_eq!(branch, "flat"),
                other => panic!("r={r} θ={th}: expected NoSolution, got {other:?}"),
            }
        }
    }
    for k in 0..12 {
        let th = 30.0 * k as f64;
        assert!(
            matches!(solve_branch(&g, Mode::XYZ, at(0.07, th), Some(Branch::Flat)), Err(Error::NoSolution { .. })),
            "θ={th}: 0.07 m is beyond every cusp"
        );
    }
    // Approaching a cusp along its ray the XYZ mode determinant tends to 0
    // with one sign (no fold crossed before).
    let det = |r: f64| {
        let c = solve_branch(&g, Mode::XYZ, at(r, 60.0), Some(Branch::Flat)).unwrap().solved.config;
        let j = psp3::model::Jacobians::new(&g, &c);
        psp3::model::jacobian::mode_matrix(&j.jdjm.unwrap(), &c, Mode::XYZ, true).unwrap().determinant()
    };
    let d0 = det(0.0);
    let d_near = det(0.0644);
    assert!(d0 * d_near > 0.0 && d_near.abs() < 0.25 * d0.abs(), "det {d0} at the centre, {d_near} near the cusp");
}

/// Regression: on a skew robot the XYZ multi-start used to miss a solution
/// close to a fold of the XYZ map (σ_min/σ_max of ∂(x, y, z)/∂q ≈ 0.0066
/// here), where a second solution 3° away attracted every seed started off
/// the loop manifold. Found by `properties::xyz_inverse_finds_the_pose` at
/// 10⁴ cases; fixed by closing the loop at each seed tilt first.
#[test]
fn xyz_multistart_misses_a_near_fold_solution() {
    let g = Geometry::new(
        0.1694753435698878,
        [-0.2545357246696585, 1.8862654625222153, 4.419339009702893],
        [-0.16898081336292348, 2.3209985603529466, 4.24694629631547],
        0.03431203378161252,
    )
    .unwrap();
    let c = solve_all(&g, Mode::ZAB, [0.1, 0.6023645397681645, -0.32183628690404226]).unwrap()[0].solved.config;
    assert!(residual_norm(&g, &c) < 1e-12);
    let p = c.pose.position;
    let sols = solve_all(&g, Mode::XYZ, [p.x, p.y, p.z]).unwrap();
    assert!(
        sols.iter().any(|s| (s.solved.config.q - c.q).amax() < 1e-9),
        "the configuration (α, β) = ({}, {}) is a valid XYZ solution but is not among {:?}",
        c.pose.alpha,
        c.pose.beta,
        sols.iter().map(|s| (s.branch, s.solved.config.pose.alpha, s.solved.config.pose.beta)).collect::<Vec<_>>()
    );
}
