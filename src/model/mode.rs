//! Operational modes (MODEL.md §2): which three pose variables are the
//! inputs. A value type; whether a mode is feasible is
//! [`classify`](super::classify()).

use super::closure::{complement, Coord};
use super::error::Error;
use super::pose::PoseVar;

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

    /// The planar pair where its norm means something: its two inputs are
    /// of one kind (XYZ: x, y, two lengths; Zαβ: α, β, two angles).
    /// `None` for a length and an angle (XZα: x, α), whose errors no norm
    /// adds (MODEL.md §8 defines the norm for XYZ and Zαβ).
    pub fn planar_norm_pair(&self) -> Option<[usize; 2]> {
        let p = self.planar_pair();
        (self.vars[p[0]].is_angle() == self.vars[p[1]].is_angle()).then_some(p)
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
