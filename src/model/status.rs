//! The status of one analysed pose: what a reader must know before
//! trusting its numbers — whether the machine can be there (the limits of
//! MODEL §9) and how far it is from a singularity (the grade of
//! [`Conditioning`] of the mode matrix and of JFIJM).

use super::limits::Violation;
use super::numeric::Conditioning;
use super::singularity::{SingularSet, SingularityReport};

/// An analysed pose's status, the most severe condition first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseStatus {
    /// Within every limit, well-conditioned.
    Ok,
    /// Within every limit, [`Conditioning::IllConditioned`].
    IllConditioned,
    /// Within every limit, [`Conditioning::NearSingular`].
    NearSingular,
    /// Within every limit, at a singularity.
    Singular,
    /// The solution violates a workspace limit (stroke, branch range or
    /// tilt cone): the machine cannot be there, whatever the numbers say.
    OutOfLimits,
}

impl PoseStatus {
    /// Every status, in the order of [`PoseStatus::name`]'s table.
    pub const ALL: [PoseStatus; 5] = [
        PoseStatus::Ok,
        PoseStatus::IllConditioned,
        PoseStatus::NearSingular,
        PoseStatus::Singular,
        PoseStatus::OutOfLimits,
    ];

    /// The status of a pose with limit `violations` and conditioning `grade`.
    pub fn of(violations: &[Violation], grade: Conditioning) -> PoseStatus {
        if !violations.is_empty() {
            return PoseStatus::OutOfLimits;
        }
        match grade {
            Conditioning::WellConditioned => PoseStatus::Ok,
            Conditioning::IllConditioned => PoseStatus::IllConditioned,
            Conditioning::NearSingular => PoseStatus::NearSingular,
            Conditioning::Singular => PoseStatus::Singular,
        }
    }

    /// The name in JSON.
    pub fn name(self) -> &'static str {
        match self {
            PoseStatus::Ok => "ok",
            PoseStatus::IllConditioned => "illConditioned",
            PoseStatus::NearSingular => "nearSingular",
            PoseStatus::Singular => "singular",
            PoseStatus::OutOfLimits => "outOfLimits",
        }
    }

    /// What the status means, in one sentence.
    pub fn meaning(self) -> &'static str {
        match self {
            PoseStatus::Ok => "within every workspace limit and well-conditioned",
            PoseStatus::IllConditioned => {
                "within the limits but ill-conditioned: errors and rates are amplified unevenly (see the conditioning)"
            }
            PoseStatus::NearSingular => {
                "within the limits but next to a singularity: first-order figures hold only very close to this pose, and rates are not given"
            }
            PoseStatus::Singular => "within the limits but at a singularity (see which in the singularity report)",
            PoseStatus::OutOfLimits => {
                "the solution violates a workspace limit: the machine cannot reach this pose, and its figures are those of an unreachable configuration"
            }
        }
    }
}

impl SingularityReport {
    /// The pose's conditioning: the worse grade of the mode matrix and of
    /// JFIJM, with the singular set it measures the distance to
    /// ([`SingularSet::ModeIks`] for the mode matrix,
    /// [`SingularSet::Direct`] for JFIJM) and that matrix's condition
    /// number κ in homogeneous units (+∞ when singular). Ties go to the
    /// mode matrix.
    pub fn conditioning(&self) -> (Conditioning, SingularSet, f64) {
        if self.jfijm_conditioning > self.mode_conditioning {
            (self.jfijm_conditioning, SingularSet::Direct, self.jfijm_kappa)
        } else {
            (self.mode_conditioning, SingularSet::ModeIks, self.mode_kappa)
        }
    }
}
