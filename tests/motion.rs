//! Velocities and accelerations (MODEL.md §4–5) along trajectories: the
//! coordinate-rate route (differentiated loop equations) and the paper's
//! twist route (JODJM, Eq. 39) against each other and against central
//! finite differences in time of the solved positions; plus a hand check
//! on a pure vertical translation.

use nalgebra::{Vector3, Vector6};
use psp3::model::{
    coordinate_accelerations, coordinate_rates, direct_acceleration, direct_velocity, sample_path as sample,
    solve_path as solve, twist_dot_from_accelerations, twist_from_rates, Branch, Configuration, Coords, Geometry,
    InputPath as Path, Jacobians, LegVectors, Mode, PathSample, TimeLaw as Timing,
};

mod common;
use common::{skew_geometry, vee};

/// Duration (s) and sample count: Δt = 1e-4 s. With Newton stopping at a
/// residual of 1e-13 m the rounding error of a position difference is
/// ~1e-9; the truncation error is Δt²/6 · (third derivative) ≲ 1e-6 for
/// these paths.
const DURATION: f64 = 2.0;
const SAMPLES: usize = 20_001;
const DT: f64 = DURATION / (SAMPLES - 1) as f64;

struct Case {
    name: &'static str,
    g: Geometry,
    mode: Mode,
    path: Path,
    branch: Option<Branch>,
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "XYZ circle, h = 0.08 flat branch",
            g: Geometry::fum(0.08),
            mode: Mode::XYZ,
            // Radius 0.02 m: inside the fold (nearest point ≈ 0.03 m).
            path: Path::Circle { center: [0.0, 0.0, 0.2], radius: 0.02, axes: [0, 1], turns: 1.0, pitch: 0.0 },
            branch: Some(Branch::Flat),
        },
        Case {
            name: "XYZ helix, h = 0 principal",
            g: Geometry::fum(0.0),
            mode: Mode::XYZ,
            // Stays ≥ 0.01 m from the IKS at the centre (tilts up to ~40°).
            path: Path::Circle { center: [0.005, 0.0, 0.18], radius: 0.015, axes: [0, 1], turns: 1.0, pitch: 0.04 },
            branch: Some(Branch::Principal),
        },
        Case {
            name: "Zαβ helix, h = 0.08",
            g: Geometry::fum(0.08),
            mode: Mode::ZAB,
            path: Path::Circle { center: [0.2, 0.05, -0.05], radius: 0.3, axes: [1, 2], turns: 1.0, pitch: 0.03 },
            branch: None,
        },
        Case {
            name: "Zαβ circle, skew robot h = 0.05",
            g: skew_geometry(0.05),
            mode: Mode::ZAB,
            path: Path::Circle { center: [0.22, 0.0, 0.1], radius: 0.25, axes: [1, 2], turns: 1.0, pitch: 0.0 },
            branch: None,
        },
    ]
}

/// A solved sample: configuration, coordinate rates, accelerations.
type State = (Configuration, Coords, Coords);

/// The three solved samples k−1, k, k+1 (warm-started from each other).
fn triple(case: &Case, samples: &[PathSample], k: usize) -> [State; 3] {
    let pts = solve(&case.g, case.mode, &samples[k - 1..=k + 1], case.branch);
    std::array::from_fn(|i| pts[i].solved().unwrap_or_else(|e| panic!("{} at sample {}: {e}", case.name, k - 1 + i)))
}

/// Indices away from the ends (where the cycloidal law is at rest).
fn probes() -> impl Iterator<Item = usize> {
    (1..8).map(|j| j * (SAMPLES - 1) / 8 + 37)
}

fn close(a: &[f64], b: &[f64], rel: f64) -> bool {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= rel * scale)
}

#[test]
fn path_sampling_rates_are_the_derivatives_of_the_path() {
    for case in cases() {
        for law in [Timing::Cycloidal, Timing::Uniform] {
            let s = sample(&case.path, DURATION, SAMPLES, law);
            assert_eq!(s.len(), SAMPLES);
            assert!((s[SAMPLES - 1].t - DURATION).abs() < 1e-12);
            if law == Timing::Cycloidal {
                // At rest at both ends.
                assert!(s[0].dx.iter().chain(&s[SAMPLES - 1].dx).all(|v| v.abs() < 1e-12));
            }
            for k in probes() {
                let d: Vec<f64> = (0..3).map(|i| (s[k + 1].x[i] - s[k - 1].x[i]) / (2.0 * DT)).collect();
                let dd: Vec<f64> = (0..3).map(|i| (s[k + 1].dx[i] - s[k - 1].dx[i]) / (2.0 * DT)).collect();
                assert!(close(&s[k].dx, &d, 1e-6), "{}: dx {:?} vs FD {d:?}", case.name, s[k].dx);
                assert!(close(&s[k].ddx, &dd, 1e-6), "{}: ddx {:?} vs FD {dd:?}", case.name, s[k].ddx);
            }
        }
    }
}

#[test]
fn whole_trajectories_solve_continuously() {
    for case in cases() {
        let s = sample(&case.path, DURATION, 201, Timing::Cycloidal);
        let pts = solve(&case.g, case.mode, &s, case.branch);
        let dt = s[1].t - s[0].t;
        let mut prev: Option<(Configuration, Coords)> = None;
        for (k, p) in pts.iter().enumerate() {
            let (c, r, _) = &p.solved().unwrap_or_else(|e| panic!("{} sample {k}: {e}", case.name));
            for (i, v) in case.mode.vars().iter().enumerate() {
                assert!((c.pose.get(*v) - p.sample.x[i]).abs() < 1e-12, "{} sample {k}", case.name);
            }
            if let Some((cq, rq)) = prev {
                // Continuous: each step is what the rates predict (a branch
                // jump would be of the order of the branches' distance).
                let step = (c.coords() - cq.coords()).amax();
                let speed = r.amax().max(rq.amax());
                assert!(step < 1.5 * speed * dt + 1e-9, "{} jumps at sample {k}: {step} m or rad", case.name);
            }
            prev = Some((*c, *r));
        }
    }
}

#[test]
fn coordinate_rates_and_accelerations_match_finite_differences_in_time() {
    for case in cases() {
        let s = sample(&case.path, DURATION, SAMPLES, Timing::Cycloidal);
        for k in probes() {
            let [(cm, rm, _), (_, r, a), (cp, rp, _)] = triple(&case, &s, k);
            let fd_rates = (cp.coords() - cm.coords()) / (2.0 * DT);
            assert!(close(r.as_slice(), fd_rates.as_slice(), 2e-6), "{} k={k}: rates {r} vs FD {fd_rates}", case.name);
            let fd_acc = (rp - rm) / (2.0 * DT);
            assert!(close(a.as_slice(), fd_acc.as_slice(), 2e-6), "{} k={k}: acc {a} vs FD {fd_acc}", case.name);
            // The inputs' rates are the path's.
            for (i, idx) in case.mode.known_coords().iter().enumerate() {
                assert_eq!(r[*idx], s[k].dx[i]);
                assert_eq!(a[*idx], s[k].ddx[i]);
            }
        }
    }
}

#[test]
fn twist_route_agrees_with_the_coordinate_route() {
    for case in cases() {
        let s = sample(&case.path, DURATION, SAMPLES, Timing::Cycloidal);
        for k in probes() {
            let [_, (c, r, a), _] = triple(&case, &s, k);
            let j = Jacobians::new(&case.g, &c);
            let lv = LegVectors::new(&case.g, &c);
            let qd = Vector3::new(r[0], r[1], r[2]);
            let qdd = Vector3::new(a[0], a[1], a[2]);
            let (t, bd) = direct_velocity(&j, &qd).unwrap();
            let t_coord = twist_from_rates(&c, &r);
            assert!(close(t.as_slice(), t_coord.as_slice(), 1e-10), "{} k={k}: {t} vs {t_coord}", case.name);
            assert!(close(bd.as_slice(), &[r[9], r[10], r[11]], 1e-10), "{}", case.name);
            // Direct route: JDJM q̇ is the same twist.
            assert!(close((j.jdjm.unwrap() * qd).as_slice(), t.as_slice(), 1e-10));
            let (td, bdd) = direct_acceleration(&j, &lv, &qd, &qdd).unwrap();
            let td_coord = twist_dot_from_accelerations(&c, &r, &a);
            assert!(close(td.as_slice(), td_coord.as_slice(), 1e-9), "{} k={k}: ṫ {td} vs {td_coord}", case.name);
            assert!(close(bdd.as_slice(), &[a[9], a[10], a[11]], 1e-9), "{}", case.name);

            // The coordinate route driven by q instead of the mode inputs
            // (the direct problem) gives the same pose rates back.
            let rq = coordinate_rates(&case.g, &c, [0, 1, 2], qd.into()).unwrap();
            assert!(close(rq.as_slice(), r.as_slice(), 1e-9), "{}", case.name);
            let aq = coordinate_accelerations(&case.g, &c, &rq, [0, 1, 2], qdd.into()).unwrap();
            assert!(close(aq.as_slice(), a.as_slice(), 1e-9), "{}", case.name);
        }
    }
}

#[test]
fn twist_route_matches_finite_differences_of_the_motion() {
    for case in cases() {
        let s = sample(&case.path, DURATION, SAMPLES, Timing::Cycloidal);
        for k in probes() {
            let states = triple(&case, &s, k);
            let twist = |st: &State| {
                let j = Jacobians::new(&case.g, &st.0);
                direct_velocity(&j, &Vector3::new(st.1[0], st.1[1], st.1[2])).unwrap()
            };
            let [(cm, _, _), (c, r, a), (cp, _, _)] = &states;
            // Twist from the positions: v = Ṗ, [ω]× = Ṙ Rᵀ.
            let v = (cp.pose.position - cm.pose.position) / (2.0 * DT);
            let w = vee(&((cp.pose.rotation() - cm.pose.rotation()) / (2.0 * DT) * c.pose.rotation().transpose()));
            let fd_t = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            let fd_bd = (cp.b - cm.b) / (2.0 * DT);
            let (t, bd) = twist(&states[1]);
            assert!(close(t.as_slice(), fd_t.as_slice(), 2e-6), "{} k={k}: t {t} vs FD {fd_t}", case.name);
            assert!(close(bd.as_slice(), fd_bd.as_slice(), 2e-6), "{} k={k}", case.name);
            // Twist rate: the derivative of the base-frame twist components.
            let (tp, bp) = twist(&states[2]);
            let (tm, bm) = twist(&states[0]);
            let fd_td = (tp - tm) / (2.0 * DT);
            let fd_bdd = (bp - bm) / (2.0 * DT);
            let j = Jacobians::new(&case.g, c);
            let lv = LegVectors::new(&case.g, c);
            let (td, bdd) =
                direct_acceleration(&j, &lv, &Vector3::new(r[0], r[1], r[2]), &Vector3::new(a[0], a[1], a[2])).unwrap();
            assert!(close(td.as_slice(), fd_td.as_slice(), 2e-6), "{} k={k}: ṫ {td} vs FD {fd_td}", case.name);
            assert!(close(bdd.as_slice(), fd_bdd.as_slice(), 2e-6), "{} k={k}", case.name);
        }
    }
}

/// z(t) = 0.2 + 0.01 t² at α = β = 0: the pose stays flat, so every leg
/// moves with the tip, q_i = z − h (R = Rz(γ₀), (R u_i)_z = 0): q̇_i = 0.02 t,
/// q̈_i = 0.02, and nothing else moves.
#[test]
fn vertical_translation_by_hand() {
    let z = |t: f64| 0.2 + 0.01 * t * t;
    let times = [0.0, 0.5, 1.3, 2.0];
    for g in [Geometry::fum(0.0), Geometry::fum(0.08), skew_geometry(0.05)] {
        // Exact derivatives, given directly.
        let exact: Vec<PathSample> = times
            .iter()
            .map(|&t| PathSample { t, x: [z(t), 0.0, 0.0], dx: [0.02 * t, 0.0, 0.0], ddx: [0.02, 0.0, 0.0] })
            .collect();
        // The same motion as raw samples (the quadratic fit is exact).
        let raw = sample(
            &Path::Samples { times: times.to_vec(), inputs: times.iter().map(|&t| [z(t), 0.0, 0.0]).collect() },
            0.0,
            0,
            Timing::Uniform,
        );
        for samples in [exact, raw] {
            for p in solve(&g, Mode::ZAB, &samples, None) {
                let t = p.sample.t;
                let (c, r, a) = p.solved().unwrap();
                assert!((c.q - Vector3::repeat(z(t) - g.h())).amax() < 1e-12, "q = {}", c.q);
                for i in 0..3 {
                    assert!((r[i] - 0.02 * t).abs() < 1e-10, "q̇_{i} = {}", r[i]);
                    assert!((a[i] - 0.02).abs() < 1e-10, "q̈_{i} = {}", a[i]);
                }
                for idx in [3, 4, 6, 7, 8, 9, 10, 11] {
                    assert!(r[idx].abs() < 1e-10 && a[idx].abs() < 1e-10, "coordinate {idx} moves");
                }
                let j = Jacobians::new(&g, &c);
                let lv = LegVectors::new(&g, &c);
                let (td, _) = direct_acceleration(&j, &lv, &Vector3::repeat(0.02 * t), &Vector3::repeat(0.02)).unwrap();
                assert!((td - Vector6::new(0.0, 0.0, 0.02, 0.0, 0.0, 0.0)).amax() < 1e-10, "ṫ = {td}");
            }
        }
    }
}
