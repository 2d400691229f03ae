//! Which operational modes are feasible (MODEL.md §2, Table 1): the rank of
//! each mode's 9×9 loop system at a generic configuration.

use super::closed_form;
use super::closure::{block, jacobian, Configuration};
use super::error::Error;
use super::geometry::Geometry;
use super::inverse::forward;
use super::mode::Mode;
use super::numeric::{rank, DEFAULT_TOLERANCE};
use super::pose::PoseVar;
use super::route::{route, Route};

/// A mode's classification.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeClass {
    /// The mode.
    pub mode: Mode,
    /// Regular 9×9 system at a generic pose.
    pub feasible: bool,
    /// Numerical rank of the 9×9 system there.
    pub rank: usize,
    /// Why, in words.
    pub reason: String,
}

/// Rank of the mode's 9×9 inverse-position system at `c`, by the rule of
/// [`rank`] at its default tolerance.
pub fn system_rank(g: &Geometry, mode: Mode, c: &Configuration) -> usize {
    rank(&block(&jacobian(g, c), &mode.unknown_coords()), DEFAULT_TOLERANCE)
}

/// Classifies `mode` from the rank of its 9×9 system at the generic
/// configuration `c` (not on any special locus).
pub fn classify(g: &Geometry, mode: Mode, c: &Configuration) -> ModeClass {
    let rank = system_rank(g, mode, c);
    let has = |v| mode.vars().contains(&v);
    let feasible = rank == 9;
    let reason = if feasible {
        let mut r = String::from("regular 9×9 loop system at generic poses");
        if mode.is_xyz() {
            r.push_str(
                "; inverse-kinematics singular at the flat pose (the centre when h = 0, the fold curve when h ≠ 0)",
            );
        }
        if has(PoseVar::Gamma) {
            r.push_str(
                "; γ is parasitic (tan γ = sin α sin β/(cos α + cos β)), so it is set through the free tilt angle and the mode \
                 is singular where γ does not depend on it (e.g. α = 0 for Zαγ, β = 0 for Zβγ); the paper excludes modes with γ",
            );
        }
        r
    } else if has(PoseVar::Alpha) && has(PoseVar::Beta) && has(PoseVar::Gamma) {
        format!(
            "pure rotational (R3): given the orientation the 9 equations are linear in (q, P, b) with infinitely many \
             solutions, and γ cannot be set independently of α, β (rank {rank})"
        )
    } else if !has(PoseVar::Z) {
        let mut r = format!(
            "z is not an input and the MS translation along z_B is free: infinitely many solutions (rank {rank})"
        );
        if has(PoseVar::Gamma) {
            r.push_str("; also γ is not independently controllable");
        }
        r
    } else {
        format!("singular 9×9 loop system at generic poses (rank {rank})")
    };
    ModeClass { mode, feasible, rank, reason }
}

/// Classifies all 20 modes (Table 1) for geometry `g`.
///
/// # Errors
/// When no generic configuration of `g` can be found.
pub fn classify_all(g: &Geometry) -> Result<Vec<ModeClass>, Error> {
    let c = generic_configuration(g)?;
    Ok(Mode::all().into_iter().map(|m| classify(g, m, &c)).collect())
}

/// A configuration away from every special locus (tilted, off-centre), for
/// classifying modes: the Zαβ closed form at (0.2 m, 0.23, −0.17 rad) where
/// it applies, else the forward kinematics of q = (0.21, 0.18, 0.2) m
/// scaled with the robot (a / 0.181 m).
///
/// # Errors
/// [`Error::NotConverged`] if the forward kinematics fails for this geometry.
pub fn generic_configuration(g: &Geometry) -> Result<Configuration, Error> {
    if route(g, Mode::ZAB) == Route::ClosedForm {
        return Ok(closed_form::configuration(g, 0.2, 0.23, -0.17));
    }
    let s = g.a() / super::geometry::FUM_A;
    forward(g, [0.21 * s, 0.18 * s, 0.2 * s], None).map(|s| s.solved.config)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::FUM_LEG_ANGLES;

    /// Table 1 of the paper: exactly the ten modes with z are feasible.
    /// The ranks do not depend on the robot's size (the rank rule scales
    /// rows and columns), from a 1 mm to a 100 m robot.
    #[test]
    fn feasibility_and_ranks_do_not_depend_on_the_robot_size() {
        let fum = classify_all(&Geometry::fum(0.0)).unwrap();
        assert_eq!(fum.iter().filter(|c| c.feasible).count(), 10);
        assert!(fum.iter().all(|c| c.feasible == c.mode.position(PoseVar::Z).is_some()));
        for a in [1e-3, 1.0, 100.0] {
            let g = Geometry::new(a, FUM_LEG_ANGLES, FUM_LEG_ANGLES, 0.0).unwrap();
            let scaled = classify_all(&g).unwrap();
            for (s, f) in scaled.iter().zip(&fum) {
                assert_eq!((s.feasible, s.rank), (f.feasible, f.rank), "a = {a} m, mode {}", s.mode.name());
            }
        }
    }
}
