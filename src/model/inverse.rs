//! Inverse position for every feasible mode (MODEL.md §3) and forward
//! kinematics q → pose.
//!
//! Strategy: the Zαβ closed form on the symmetric layout; for XYZ on the
//! symmetric layout, continuation along the ray from the centre (the mirror
//! pair `principal`/`mirror` when h = 0, the `flat` branch when h ≠ 0) plus a
//! multi-start search for the others; for every other case Newton on the 9
//! loop equations from several starts off the flat pose.

use nalgebra::{Matrix3, Vector3};

use super::branch::Branch;
use super::closed_form;
use super::closure::{block, jacobian, residual_norm, Configuration};
use super::error::Error;
use super::geometry::Geometry;
use super::mode::Mode;
use super::pose::{Pose, PoseVar};
use super::solver::{solve, Solved};

/// One inverse-position solution with its branch name.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Which branch.
    pub branch: Branch,
    /// The configuration and its residual.
    pub solved: Solved,
}

/// Name of the branch used when the caller names none.
pub fn default_branch(g: &Geometry, mode: Mode) -> Branch {
    if g.is_symmetric() && mode.is_zab() {
        Branch::Principal
    } else if g.is_symmetric() && mode.is_xyz() {
        if g.h() == 0.0 {
            Branch::Principal
        } else {
            Branch::Flat
        }
    } else {
        Branch::Newton
    }
}

/// Every solution found for `mode` at `inputs` (m, rad, in mode order), the
/// default branch first.
///
/// # Errors
/// [`Error::NoSolution`] when no start converges; the last Newton failure
/// is described in the reason.
pub fn solve_all(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Result<Vec<Solution>, Error> {
    let mut found: Vec<Solution> = Vec::new();
    let mut last_err = None;
    match primary(g, mode, inputs) {
        Ok(sols) => found.extend(sols),
        Err(e) => last_err = Some(e),
    }
    for seed in seeds(g, mode, inputs) {
        match solve(g, &seed, &mode.unknown_coords()) {
            Ok(s) if principal_region(&s.config) => {
                if !found.iter().any(|f| same(&f.solved.config, &s.config)) {
                    let name = if found.is_empty() && default_branch(g, mode) == Branch::Newton {
                        Branch::Newton
                    } else {
                        Branch::Other(found.iter().filter(|f| matches!(f.branch, Branch::Other(_))).count() + 1)
                    };
                    found.push(Solution { branch: name, solved: s });
                }
            }
            Ok(_) => {}
            Err(e) => last_err = Some(e),
        }
    }
    if found.is_empty() {
        return Err(Error::NoSolution {
            branch: default_branch(g, mode).name(),
            reason: match last_err {
                Some(e) => format!("no start converged ({e})"),
                None => "no start converged".into(),
            },
        });
    }
    Ok(found)
}

/// The solution on `branch` (`None`: the default branch). Faster than
/// [`solve_all`] for the named branches, which need no multi-start.
///
/// # Errors
/// [`Error::NoSolution`] when the branch does not exist at these inputs,
/// [`Error::UnknownBranch`] when no solution has that name.
pub fn solve_branch(g: &Geometry, mode: Mode, inputs: [f64; 3], branch: Option<Branch>) -> Result<Solution, Error> {
    let want = branch.unwrap_or_else(|| default_branch(g, mode));
    let has_primary = g.is_symmetric() && (mode.is_xyz() || mode.is_zab());
    if has_primary && matches!(want, Branch::Principal | Branch::Mirror | Branch::Flat) {
        let sols = primary(g, mode, inputs)?;
        let names: Vec<String> = sols.iter().map(|s| s.branch.name()).collect();
        return sols
            .into_iter()
            .find(|s| s.branch == want)
            .ok_or(Error::UnknownBranch { name: want.name(), available: names });
    }
    let all = solve_all(g, mode, inputs)?;
    let names: Vec<String> = all.iter().map(|s| s.branch.name()).collect();
    all.into_iter().find(|s| s.branch == want).ok_or(Error::UnknownBranch { name: want.name(), available: names })
}

/// Newton for `mode` at `inputs` from a nearby configuration (warm start
/// along a trajectory or across a sweep).
///
/// # Errors
/// [`Error::NotConverged`] when Newton fails from `near`.
pub fn solve_near(g: &Geometry, mode: Mode, inputs: [f64; 3], near: &Configuration) -> Result<Solved, Error> {
    let mut start = *near;
    set_inputs(&mut start, mode, inputs);
    solve(g, &start, &mode.unknown_coords())
}

/// Forward kinematics: the pose for actuator coordinates `q` (m), on the
/// branch continuous with the flat pose at equal q (or near `start`).
///
/// # Errors
/// [`Error::NotConverged`] when neither the direct start nor the
/// continuation from equal actuators converges.
pub fn forward(g: &Geometry, q: [f64; 3], start: Option<Pose>) -> Result<Solution, Error> {
    let known = [0usize, 1, 2];
    let unknowns = super::solver::complement(known);
    let q = Vector3::from(q);
    let seed = match start {
        Some(p) => Configuration { pose: p, q, b: Vector3::repeat(g.a()) },
        None => forward_seed(g, &q),
    };
    if let Ok(s) = solve(g, &seed, &unknowns) {
        if principal_region(&s.config) {
            return Ok(Solution { branch: Branch::Forward, solved: s });
        }
    }
    // Continuation from equal actuators at the mean.
    let mean = q.mean();
    let mut current = solve(g, &forward_seed(g, &Vector3::repeat(mean)), &unknowns)?;
    let steps = 16;
    for k in 1..=steps {
        let s = k as f64 / steps as f64;
        let mut c = current.config;
        c.q = Vector3::repeat(mean) + (q - Vector3::repeat(mean)) * s;
        current = solve(g, &c, &unknowns)?;
    }
    Ok(Solution { branch: Branch::Forward, solved: current })
}

/// Small-angle start for the forward kinematics:
/// q_i ≈ t_z + a (α sin θ_i − β cos θ_i).
fn forward_seed(g: &Geometry, q: &Vector3<f64>) -> Configuration {
    let th = g.leg_angles();
    let m = Matrix3::from_fn(|i, k| match k {
        0 => 1.0,
        1 => g.a() * th[i].sin(),
        _ => -g.a() * th[i].cos(),
    });
    let sol = m.lu().solve(q).unwrap_or(Vector3::new(q.mean(), 0.0, 0.0));
    let (tz, alpha, beta) = (sol[0], sol[1].clamp(-1.2, 1.2), sol[2].clamp(-1.2, 1.2));
    if g.is_symmetric() {
        let mut c = closed_form::configuration(g, tz + g.h() * alpha.cos() * beta.cos(), alpha, beta);
        c.q = *q;
        c
    } else {
        Configuration {
            pose: Pose { position: Vector3::new(0.0, 0.0, tz + g.h()), alpha, beta, gamma: 0.0 },
            q: *q,
            b: Vector3::repeat(g.a()),
        }
    }
}

/// Solutions from the closed forms / continuation (symmetric XYZ and Zαβ).
fn primary(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Result<Vec<Solution>, Error> {
    if !g.is_symmetric() {
        return Ok(Vec::new());
    }
    let get = |v: PoseVar| mode.position(v).map(|k| inputs[k]).unwrap_or(0.0);
    if mode.is_zab() {
        let (z, alpha, beta) = (get(PoseVar::Z), get(PoseVar::Alpha), get(PoseVar::Beta));
        if alpha.abs() >= std::f64::consts::FRAC_PI_2 || beta.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::NoSolution {
                branch: Branch::Principal.name(),
                reason: "|α| and |β| must be below 90°".into(),
            });
        }
        let c = closed_form::configuration(g, z, alpha, beta);
        let residual = residual_norm(g, &c);
        return Ok(vec![Solution { branch: Branch::Principal, solved: Solved { config: c, residual, iterations: 0 } }]);
    }
    if mode.is_xyz() {
        let target = Vector3::new(get(PoseVar::X), get(PoseVar::Y), get(PoseVar::Z));
        return xyz_branches(g, target);
    }
    Ok(Vec::new())
}

/// XYZ on the symmetric layout by continuation from the centre.
fn xyz_branches(g: &Geometry, target: Vector3<f64>) -> Result<Vec<Solution>, Error> {
    let r = target.xy().norm();
    if g.h() == 0.0 {
        if r == 0.0 {
            let c = closed_form::configuration(g, target.z, 0.0, 0.0);
            let s = Solved { config: c, residual: residual_norm(g, &c), iterations: 0 };
            return Ok(vec![Solution { branch: Branch::Principal, solved: s }]);
        }
        // α − iβ ≈ √(4 (x + iy)/a) at a small fraction of the ray.
        let s0 = 1.0 / 16.0;
        let (alpha, beta) = closed_form::small_tilt(g.a(), s0 * target.x, s0 * target.y);
        let start = closed_form::configuration(g, target.z, alpha, beta);
        let p = continue_ray(g, target, start, s0, Branch::Principal)?;
        let (alpha, beta) = (p.solved.config.pose.alpha, p.solved.config.pose.beta);
        let m = closed_form::configuration(g, target.z, -alpha, -beta);
        let mirror = Solved { config: m, residual: residual_norm(g, &m), iterations: 0 };
        return Ok(vec![p, Solution { branch: Branch::Mirror, solved: mirror }]);
    }
    let start = closed_form::configuration(g, target.z, 0.0, 0.0);
    Ok(vec![continue_ray(g, target, start, 0.0, Branch::Flat)?])
}

/// Follows the XYZ solution from the tip at `s0 · target_xy` (config
/// `start`) to `target`, halving the step where Newton fails or the 9×9
/// determinant changes sign (a fold of the branch: the IKS locus).
fn continue_ray(
    g: &Geometry,
    target: Vector3<f64>,
    start: Configuration,
    s0: f64,
    branch: Branch,
) -> Result<Solution, Error> {
    let unknowns = Mode::XYZ.unknown_coords();
    let at = |s: f64| Vector3::new(target.x * s, target.y * s, target.z);
    let mut current = start;
    set_inputs(&mut current, Mode::XYZ, at(s0).into());
    let first = solve(g, &current, &unknowns)?;
    current = first.config;
    let sign0 = det_sign(g, &current, &unknowns);
    let (mut s, mut ds, mut iterations) = (s0, (1.0 - s0) / 8.0, first.iterations);
    let mut last = first;
    while s < 1.0 {
        let next = (s + ds).min(1.0);
        let mut trial = current;
        set_inputs(&mut trial, Mode::XYZ, at(next).into());
        let ok = solve(g, &trial, &unknowns).ok().filter(|r| {
            let jump =
                (r.config.pose.alpha - current.pose.alpha).abs() + (r.config.pose.beta - current.pose.beta).abs();
            jump < 0.35 && (sign0 == 0.0 || det_sign(g, &r.config, &unknowns) == sign0)
        });
        match ok {
            Some(r) => {
                iterations += r.iterations;
                current = r.config;
                last = r;
                s = next;
                ds = (ds * 1.5).min(0.25);
            }
            None if ds > 1e-4 => ds *= 0.5,
            None => {
                return Err(Error::NoSolution {
                    branch: branch.name(),
                    reason: format!(
                        "the branch ends at {:.1} % of the way from the centre (a fold: the mode's IKS locus)",
                        100.0 * s
                    ),
                })
            }
        }
    }
    Ok(Solution { branch, solved: Solved { iterations, ..last } })
}

fn det_sign(g: &Geometry, c: &Configuration, unknowns: &[usize; 9]) -> f64 {
    let full = jacobian(g, c);
    let j = block(&full, unknowns);
    let d = j.determinant();
    if d == 0.0 {
        0.0
    } else {
        d.signum()
    }
}

/// Writes the input values into a configuration.
pub(crate) fn set_inputs(c: &mut Configuration, mode: Mode, inputs: [f64; 3]) {
    let mut p = c.pose.to_array();
    for (k, v) in mode.vars().iter().enumerate() {
        p[v.index()] = inputs[k];
    }
    c.pose = Pose::from_array(p);
}

/// Multi-start seeds off the flat pose: a grid over the tilt angles that
/// are not inputs.
fn seeds(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Vec<Configuration> {
    const TILTS: [f64; 6] = [0.08, -0.08, 0.35, -0.35, 0.7, -0.7];
    let free = |v| if mode.position(v).is_some() { &TILTS[..1] } else { &TILTS[..] };
    let mut out = Vec::new();
    for &a in free(PoseVar::Alpha) {
        for &b in free(PoseVar::Beta) {
            let mut p = [0.0, 0.0, 0.2, a, b, closed_form::gamma(a, b)];
            for (k, v) in mode.vars().iter().enumerate() {
                p[v.index()] = inputs[k];
            }
            let pose = Pose::from_array(p);
            let mut c = if g.is_symmetric() {
                closed_form::configuration(g, pose.position.z, pose.alpha, pose.beta)
            } else {
                // Close the loop at the seed tilt first (the Zαβ system),
                // so Newton for the mode starts on the solution manifold.
                let crude = Configuration { pose, q: Vector3::repeat(pose.position.z), b: Vector3::repeat(g.a()) };
                solve(g, &crude, &Mode::ZAB.unknown_coords()).map(|s| s.config).unwrap_or(crude)
            };
            set_inputs(&mut c, mode, inputs);
            out.push(c);
        }
    }
    out
}

/// |α|, |β|, |γ| < 90°: the physically meaningful sheet.
fn principal_region(c: &Configuration) -> bool {
    let h = std::f64::consts::FRAC_PI_2;
    c.pose.alpha.abs() < h && c.pose.beta.abs() < h && c.pose.gamma.abs() < h && c.b.iter().all(|b| b.is_finite())
}

fn same(a: &Configuration, b: &Configuration) -> bool {
    (a.coords() - b.coords()).amax() < 1e-5
}

/// A configuration away from every special locus (tilted, off-centre), for
/// classifying modes: the Zαβ closed form at (0.2 m, 0.23, −0.17 rad) on the
/// symmetric layout, else the forward kinematics of q = (0.21, 0.18, 0.2) m.
///
/// # Errors
/// [`Error::NotConverged`] if the forward kinematics fails for this geometry.
pub fn generic_configuration(g: &Geometry) -> Result<Configuration, Error> {
    if g.is_symmetric() {
        return Ok(closed_form::configuration(g, 0.2, 0.23, -0.17));
    }
    forward(g, [0.21, 0.18, 0.2], None).map(|s| s.solved.config)
}
