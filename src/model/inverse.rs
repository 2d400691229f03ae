//! Inverse position for every feasible mode (MODEL.md §3) and forward
//! kinematics q → pose.
//!
//! The continued branches ([`branch`](super::branch): Zαβ `principal`, XYZ
//! `flat` or `principal`/`mirror`) follow one rule on every geometry; the
//! closed forms compute it on the symmetric layout, the 9 loop equations
//! continued along the path from the flat pose elsewhere. Every further
//! solution comes from a multi-start Newton off the flat pose.

use nalgebra::{Matrix3, Vector2, Vector3};

use super::branch::Branch;
use super::closed_form;
use super::closure::{block, complement, jacobian, residual_norm, Configuration};
use super::continuation::{follow, MAX_TILT_JUMP};
use super::error::Error;
use super::fast::{xyz_tilt, RAY_START};
use super::geometry::Geometry;
use super::mode::Mode;
use super::pose::{Pose, PoseVar};
use super::route::{continued_branches, default_branch, route, Route};
use super::solver::{solve, Solved};

/// One inverse-position solution with its branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The branch.
    pub branch: Branch,
    /// The configuration and its residual.
    pub solved: Solved,
}

/// Every solution found for `mode` at `inputs` (m, rad, in mode order):
/// the continued branches first (the default one first of all), then the
/// multi-start's.
///
/// # Errors
/// [`Error::NoSolution`] when nothing converges; the reason says why the
/// default branch failed or the last Newton failure.
pub fn solve_all(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Result<Vec<Solution>, Error> {
    let mut last_err = None;
    let mut found = match continued(g, mode, inputs) {
        Ok(sols) => sols,
        Err(e) => {
            last_err = Some(e);
            Vec::new()
        }
    };
    let numbered = !continued_branches(g, mode).is_empty();
    for seed in seeds(g, mode, inputs) {
        match solve(g, &seed, &mode.unknown_coords()) {
            Ok(s) if principal_region(&s.config) => {
                if !found.iter().any(|f| same(&f.solved.config, &s.config)) {
                    let others = found.iter().filter(|f| matches!(f.branch, Branch::Other(_))).count();
                    let branch = if !numbered && found.is_empty() { Branch::Newton } else { Branch::Other(others + 1) };
                    found.push(Solution { branch, solved: s });
                }
            }
            Ok(_) => {}
            Err(e) => last_err = last_err.or(Some(e)),
        }
    }
    if found.is_empty() {
        return Err(match last_err {
            Some(e @ Error::NoSolution { .. }) => e,
            Some(e) => Error::NoSolution {
                branch: default_branch(g, mode),
                reason: format!("no start of the multi-start search converged ({e})"),
            },
            None => Error::NoSolution {
                branch: default_branch(g, mode),
                reason: "no start of the multi-start search converged".into(),
            },
        });
    }
    Ok(found)
}

/// The solution on `branch` (`None`: the default branch). A continued
/// branch is computed on its own, without the multi-start.
///
/// # Errors
/// [`Error::NoSolution`] when the branch does not exist at these inputs,
/// [`Error::UnknownBranch`] when no solution is on that branch here.
pub fn solve_branch(g: &Geometry, mode: Mode, inputs: [f64; 3], branch: Option<Branch>) -> Result<Solution, Error> {
    let want = branch.unwrap_or_else(|| default_branch(g, mode));
    let sols = if continued_branches(g, mode).contains(&want) {
        continued(g, mode, inputs)?
    } else {
        solve_all(g, mode, inputs)?
    };
    let available: Vec<Branch> = sols.iter().map(|s| s.branch).collect();
    sols.into_iter().find(|s| s.branch == want).ok_or(Error::UnknownBranch { name: want, available })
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

/// The continued branches of `mode` at `inputs` (module docs), in
/// [`continued_branches`] order; empty for a mode that has none.
///
/// # Errors
/// [`Error::NoSolution`] when the branch ends before the inputs (a fold)
/// or a tilt input is beyond ±90°.
fn continued(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Result<Vec<Solution>, Error> {
    let branches = continued_branches(g, mode);
    let Some(&first) = branches.first() else { return Ok(Vec::new()) };
    let get = |v: PoseVar| mode.position(v).map(|k| inputs[k]).unwrap_or(0.0);
    let half = std::f64::consts::FRAC_PI_2;
    if mode.is_zab() && (get(PoseVar::Alpha).abs() >= half || get(PoseVar::Beta).abs() >= half) {
        return Err(Error::NoSolution { branch: first, reason: "|α| and |β| must be below 90°".into() });
    }
    let c = match route(g, mode) {
        Route::ClosedForm if mode.is_zab() => {
            closed_form::configuration(g, get(PoseVar::Z), get(PoseVar::Alpha), get(PoseVar::Beta))
        }
        Route::ClosedForm => {
            let target = Vector2::new(get(PoseVar::X), get(PoseVar::Y));
            let tilt = xyz_tilt(g, target, first, None).ok_or_else(|| Error::NoSolution {
                branch: first,
                reason:
                    "the branch does not reach these inputs from the flat pose (beyond its fold: the mode's IKS locus)"
                        .into(),
            })?;
            closed_form::configuration(g, get(PoseVar::Z), tilt.x, tilt.y)
        }
        Route::Generic => return continue_generic(g, mode, inputs),
    };
    let solved = Solved { config: c, residual: residual_norm(g, &c), iterations: 0 };
    let mut out = vec![Solution { branch: first, solved }];
    if branches.contains(&Branch::Mirror) && (c.pose.alpha, c.pose.beta) != (0.0, 0.0) {
        let m = mirror(&c);
        out.push(Solution {
            branch: Branch::Mirror,
            solved: Solved { config: m, residual: residual_norm(g, &m), iterations: 0 },
        });
    }
    Ok(out)
}

/// The flat pose (α = β = 0) with the tool tip at height `z`: the Zαβ loop
/// system solved from the symmetric layout's flat pose (γ near 0).
///
/// # Errors
/// [`Error::NotConverged`] when Newton fails (a far from symmetric layout).
pub fn flat_pose(g: &Geometry, z: f64) -> Result<Solved, Error> {
    let start = Configuration {
        pose: Pose { position: Vector3::new(0.0, 0.0, z), alpha: 0.0, beta: 0.0, gamma: 0.0 },
        q: Vector3::repeat(z - g.h()),
        b: Vector3::repeat(g.a()),
    };
    solve(g, &start, &Mode::ZAB.unknown_coords())
}

/// The generic route of [`continued`]: the 9 loop equations continued
/// along the straight path in the mode's inputs from the flat pose's to
/// `inputs`, keeping the sign of the 9×9 determinant ([`follow`]).
fn continue_generic(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Result<Vec<Solution>, Error> {
    let branches = continued_branches(g, mode);
    let branch = branches[0];
    let unknowns = mode.unknown_coords();
    let z = mode.position(PoseVar::Z).map(|k| inputs[k]).unwrap_or(0.0);
    let flat = flat_pose(g, z)?;
    let from = mode.vars().map(|v| flat.config.pose.get(v));
    let at = |s: f64| std::array::from_fn::<f64, 3, _>(|k| from[k] + s * (inputs[k] - from[k]));
    let mut iterations = flat.iterations;
    let (start, s0) = if branches.contains(&Branch::Mirror) {
        if at(1.0) == from {
            // At the centre the two mirror sheets meet in the flat pose.
            return Ok(vec![Solution { branch, solved: flat }]);
        }
        (principal_start(g, mode, &flat.config, at(RAY_START), &mut iterations)?, RAY_START)
    } else {
        (flat.config, 0.0)
    };
    let sign0 = det_sign(g, &start, &unknowns);
    let advance = |s: f64, c: &Configuration| {
        let r = solve_near(g, mode, at(s), c).ok()?;
        let jump = (r.config.pose.alpha - c.pose.alpha).abs().max((r.config.pose.beta - c.pose.beta).abs());
        (jump < MAX_TILT_JUMP && (sign0 == 0.0 || det_sign(g, &r.config, &unknowns) == sign0)).then_some(r.config)
    };
    let end = follow(start, s0, advance).map_err(|s| Error::NoSolution {
        branch,
        reason: format!(
            "the branch ends at {:.1} % of the way from the flat pose (a fold: the mode's IKS locus)",
            100.0 * s
        ),
    })?;
    // One Newton at the end: the residual and iteration count reported.
    let last = solve_near(g, mode, inputs, &end)?;
    iterations += last.iterations;
    let mut out = vec![Solution { branch, solved: Solved { iterations, ..last } }];
    if branches.contains(&Branch::Mirror) {
        let m = mirror(&last.config);
        out.push(Solution {
            branch: Branch::Mirror,
            solved: Solved { config: m, residual: residual_norm(g, &m), iterations },
        });
    }
    Ok(out)
}

/// XYZ with h = 0, generic route: the `principal` solution at `inputs`, a
/// small fraction of the way from the flat pose, where the two mirror
/// sheets are ±(α, β). Newton from the small-angle estimate of the
/// symmetric layout, turned in steps of 45° until one converges off the flat
/// pose; oriented by that estimate ([`Branch::Principal`]).
fn principal_start(
    g: &Geometry,
    mode: Mode,
    flat: &Configuration,
    inputs: [f64; 3],
    iterations: &mut usize,
) -> Result<Configuration, Error> {
    let get = |v: PoseVar| mode.position(v).map(|k| inputs[k]).unwrap_or(0.0);
    let d = Vector2::new(get(PoseVar::X), get(PoseVar::Y)) - flat.pose.position.xy();
    let (alpha, beta) = closed_form::small_tilt(g.a(), d.x, d.y);
    let estimate = Vector2::new(alpha, beta);
    let mut last_err = None;
    for k in 0..8 {
        let turn = nalgebra::Rotation2::new(std::f64::consts::FRAC_PI_4 * k as f64) * estimate;
        let mut c = *flat;
        (c.pose.alpha, c.pose.beta) = (turn.x, turn.y);
        match solve_near(g, mode, inputs, &c) {
            Ok(s) if principal_region(&s.config) && (s.config.pose.alpha, s.config.pose.beta) != (0.0, 0.0) => {
                *iterations += s.iterations;
                let along = s.config.pose.alpha * estimate.x + s.config.pose.beta * estimate.y;
                return Ok(if along >= 0.0 { s.config } else { mirror(&s.config) });
            }
            Ok(_) => {}
            Err(e) => last_err = Some(e),
        }
    }
    Err(Error::NoSolution {
        branch: Branch::Principal,
        reason: match last_err {
            Some(e) => format!("no solution off the flat pose near the centre ({e})"),
            None => "no solution off the flat pose near the centre".into(),
        },
    })
}

/// The mirror image (−α, −β) of a configuration with h = 0: the same tool
/// tip, γ, b_i, and q_i ↦ 2 z − q_i. Exact on every layout: at fixed γ,
/// (R u)_xy is even and (R u)_z odd in (α, β) for u in the MS plane, so the
/// x, y loop rows are unchanged and the z rows flip about t_z = z.
fn mirror(c: &Configuration) -> Configuration {
    let z = c.pose.position.z;
    Configuration {
        pose: Pose { alpha: -c.pose.alpha, beta: -c.pose.beta, ..c.pose },
        q: c.q.map(|q| 2.0 * z - q),
        b: c.b,
    }
}

/// Forward kinematics: the pose for actuator coordinates `q` (m), on the
/// branch continuous with the flat pose at equal q (or near `start`).
///
/// # Errors
/// [`Error::NotConverged`] when neither the direct start nor the
/// continuation from equal actuators converges.
pub fn forward(g: &Geometry, q: [f64; 3], start: Option<Pose>) -> Result<Solution, Error> {
    let unknowns = complement([0, 1, 2]);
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
    if route(g, Mode::ZAB) == Route::ClosedForm {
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

/// The sign of det of the mode's 9×9 loop system at `c` (0 when singular).
fn det_sign(g: &Geometry, c: &Configuration, unknowns: &[usize; 9]) -> f64 {
    let d = block(&jacobian(g, c), unknowns).determinant();
    if d == 0.0 {
        0.0
    } else {
        d.signum()
    }
}

/// Writes the input values into a configuration.
fn set_inputs(c: &mut Configuration, mode: Mode, inputs: [f64; 3]) {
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
    let closed = route(g, Mode::ZAB) == Route::ClosedForm;
    let mut out = Vec::new();
    for &a in free(PoseVar::Alpha) {
        for &b in free(PoseVar::Beta) {
            let mut p = [0.0, 0.0, 0.2, a, b, closed_form::gamma(a, b)];
            for (k, v) in mode.vars().iter().enumerate() {
                p[v.index()] = inputs[k];
            }
            let pose = Pose::from_array(p);
            let mut c = if closed {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// On the symmetric layout the closed forms implement the branch rule:
    /// the generic route (9×9 continuation from the flat pose) finds the
    /// same configuration on every continued branch.
    #[test]
    fn the_closed_forms_implement_the_continuation_rule() {
        for (h, mode, points) in [
            (0.0, Mode::XYZ, vec![[0.03, -0.02, 0.2], [-0.05, 0.01, 0.25], [0.0, 0.04, 0.2], [-0.04, 0.0, 0.2]]),
            (0.08, Mode::XYZ, vec![[0.015, -0.01, 0.2], [-0.01, 0.02, 0.25], [0.0, 0.0, 0.2]]),
            (0.05, Mode::ZAB, vec![[0.2, 0.3, -0.4], [0.22, -0.9, 0.7]]),
        ] {
            let g = Geometry::fum(h);
            assert_eq!(route(&g, mode), Route::ClosedForm);
            for x in points {
                let closed = continued(&g, mode, x).unwrap();
                let generic = continue_generic(&g, mode, x).unwrap();
                assert_eq!(closed.len(), generic.len());
                for (c, s) in closed.iter().zip(&generic) {
                    assert_eq!(c.branch, s.branch);
                    let d = (c.solved.config.coords() - s.solved.config.coords()).amax();
                    assert!(d < 1e-10, "h = {h}, {} at {x:?} on {}: differ by {d}", mode.name(), c.branch);
                }
            }
        }
    }

    #[test]
    fn the_mirror_closes_the_loop_on_any_layout() {
        let g = Geometry::new(0.2, [0.1, 2.0, 4.3], [0.0, 2.2, 4.1], 0.0).unwrap();
        let c = solve_all(&g, Mode::ZAB, [0.2, 0.3, -0.2]).unwrap()[0].solved.config;
        let m = mirror(&c);
        assert!(residual_norm(&g, &c) < 1e-12 && residual_norm(&g, &m) < 1e-12, "{}", residual_norm(&g, &m));
        assert_eq!(m.pose.position, c.pose.position);
    }
}
