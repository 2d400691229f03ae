//! Operational modes (MODEL.md §2): which three pose variables are the
//! inputs, and whether that choice makes the 9×9 loop system regular.

use super::closure::{block, jacobian, Configuration, Coord};
use super::error::Error;
use super::geometry::Geometry;
use super::pose::PoseVar;
use super::solver::complement;

/// An operational mode: three distinct input pose variables, in the order
/// the caller gives them (inputs, mode-matrix rows and tolerances follow it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Mode {
    vars: [PoseVar; 3],
}

impl Mode {
    /// The non-pure translational mode XYZ.
    pub const XYZ: Mode = Mode { vars: [PoseVar::X, PoseVar::Y, PoseVar::Z] };
    /// The coupled mixed-type mode Zαβ.
    pub const ZAB: Mode = Mode { vars: [PoseVar::Z, PoseVar::Alpha, PoseVar::Beta] };

    /// A mode from three distinct variables.
    ///
    /// # Errors
    /// [`Error::InfeasibleMode`] when a variable repeats.
    pub fn new(vars: [PoseVar; 3]) -> Result<Mode, Error> {
        if vars[0] == vars[1] || vars[0] == vars[2] || vars[1] == vars[2] {
            return Err(Error::InfeasibleMode {
                mode: vars.map(|v| v.symbol()).concat(),
                reason: "the three input variables must be distinct".into(),
            });
        }
        Ok(Mode { vars })
    }

    /// The input variables.
    pub fn vars(&self) -> [PoseVar; 3] {
        self.vars
    }

    /// The paper's name, e.g. `XYZ`, `Zαβ`.
    pub fn name(&self) -> String {
        self.vars.map(|v| v.symbol()).concat()
    }

    /// Index of `var` among the inputs.
    pub fn position(&self, var: PoseVar) -> Option<usize> {
        self.vars.iter().position(|&v| v == var)
    }

    /// True when the inputs are {x, y, z} in any order.
    pub fn is_xyz(&self) -> bool {
        self.same_set(Mode::XYZ)
    }

    /// True when the inputs are {z, α, β} in any order.
    pub fn is_zab(&self) -> bool {
        self.same_set(Mode::ZAB)
    }

    fn same_set(&self, other: Mode) -> bool {
        other.vars.iter().all(|v| self.vars.contains(v))
    }

    /// The two inputs whose joint error is the "planar" norm of §8: the
    /// inputs other than z (XYZ: x, y; Zαβ: α, β), or the first two when z
    /// is not an input. Also the default swept pair of a sweep.
    pub fn planar_pair(&self) -> [usize; 2] {
        match self.position(PoseVar::Z) {
            Some(0) => [1, 2],
            Some(1) => [0, 2],
            _ => [0, 1],
        }
    }

    /// Indices (into the 12 coordinates) of the inputs.
    pub fn known_coords(&self) -> [usize; 3] {
        self.vars.map(|v| Coord::Pose(v).index())
    }

    /// Indices of the 9 coordinates the inverse position solves for.
    pub fn unknown_coords(&self) -> [usize; 9] {
        complement(self.known_coords())
    }

    /// All 20 modes, lexicographic in (x, y, z, α, β, γ) as in Table 1.
    pub fn all() -> Vec<Mode> {
        let v = PoseVar::ALL;
        let mut out = Vec::with_capacity(20);
        for i in 0..6 {
            for j in i + 1..6 {
                for k in j + 1..6 {
                    out.push(Mode { vars: [v[i], v[j], v[k]] });
                }
            }
        }
        out
    }
}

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

/// Relative singular-value tolerance for the generic-pose rank.
const RANK_TOLERANCE: f64 = 1e-9;

/// Rank of the mode's 9×9 inverse-position system at `c`.
pub fn system_rank(g: &Geometry, mode: Mode, c: &Configuration) -> usize {
    let full = jacobian(g, c);
    let u = mode.unknown_coords();
    let j = block(&full, &u);
    let sv = super::singularity::singular_values(&j);
    let max = sv.iter().copied().fold(0.0, f64::max);
    sv.iter().filter(|&&s| s > RANK_TOLERANCE * max).count()
}

/// Classifies `mode` from the rank of its 9×9 system at the generic
/// configuration `c` (not on any special locus).
pub fn classify(g: &Geometry, mode: Mode, c: &Configuration) -> ModeClass {
    let rank = system_rank(g, mode, c);
    let has = |v| mode.vars.contains(&v);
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
    let c = super::inverse::generic_configuration(g)?;
    Ok(Mode::all().into_iter().map(|m| classify(g, m, &c)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_distinct_modes() {
        let all = Mode::all();
        assert_eq!(all.len(), 20);
        assert_eq!(all[0].name(), "XYZ");
        assert!(all.iter().any(|m| m.is_zab()));
        assert!(Mode::new([PoseVar::X, PoseVar::X, PoseVar::Z]).is_err());
    }
}
