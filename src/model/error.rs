//! The core's error type: each variant names the condition and carries the
//! numbers that show it.

use thiserror::Error;

use super::branch::Branch;

/// Why a core computation could not give an answer.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// A geometry or limit parameter is out of its domain.
    #[error("{field}: {reason}")]
    InvalidGeometry {
        /// The parameter (`a`, `legAngles`, `stroke` …).
        field: &'static str,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A geometry or limit parameter is a number out of its range.
    #[error("{field}: {reason}")]
    OutOfRange {
        /// The parameter (`a`, `h`, `legAngles`, `maxTilt` …).
        field: &'static str,
        /// The value given (m or rad).
        value: f64,
        /// The allowed range (m or rad); `open` says whether its ends are
        /// excluded.
        range: [f64; 2],
        /// `[lower, upper]` end excluded.
        open: [bool; 2],
        /// The value is an angle (rad), else a length (m).
        angle: bool,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A sweep grid is not usable (too few values, too many cells).
    #[error("{axis}: {reason}")]
    InvalidGrid {
        /// The axis at fault: `u` or `v`.
        axis: &'static str,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A part of a shared sweep does not fit the sweep being assembled.
    #[error("{reason}")]
    InvalidPart {
        /// What is wrong.
        reason: String,
    },
    /// Newton's method stopped before the loop closed.
    #[error("not converged after {iterations} iterations: loop residual {residual:.3e} m")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Largest |loop equation| at the last iterate, m.
        residual: f64,
    },
    /// The requested inverse-position branch has no solution at this pose
    /// (for [`Branch::Newton`], a mode without a continued branch: the
    /// multi-start search found none, said so rather than by the branch's
    /// name).
    #[error("{}", no_solution(*branch, reason))]
    NoSolution {
        /// The branch.
        branch: Branch,
        /// Why.
        reason: String,
    },
    /// The requested branch name is not among the solutions found.
    #[error("no solution on branch `{name}` here; solutions found: {}", list(available))]
    UnknownBranch {
        /// The requested branch.
        name: Branch,
        /// The branches of the solutions that exist here.
        available: Vec<Branch>,
    },
    /// The mode cannot be used as an input set.
    #[error("operational mode {mode} is not feasible: {reason}")]
    InfeasibleMode {
        /// Mode name.
        mode: String,
        /// Why.
        reason: String,
    },
    /// A pose spec is not usable (nothing constrained, a bad half-width).
    #[error("{component}: {reason}")]
    InvalidSpec {
        /// The pose component at fault (`x` … `gamma`), or `any`.
        component: &'static str,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// Rates are not given: the rate system is singular or near-singular
    /// (at or next to an IKS of the mode, or a direct singularity for
    /// actuator rates).
    #[error("rates are not given here: the pose is {grade} (at or next to a singularity)")]
    RatesUndefined {
        /// The name of the pose's conditioning grade, one for which
        /// `Conditioning::rates_given` is false.
        grade: &'static str,
    },
    /// A matrix needed for the answer is singular.
    #[error("{what} is singular here (|det| = {det:.3e}, relative tolerance {tolerance:.1e})")]
    Singular {
        /// Which matrix.
        what: &'static str,
        /// Its determinant.
        det: f64,
        /// The relative tolerance used.
        tolerance: f64,
    },
}

/// [`Error::NoSolution`]'s message.
fn no_solution(branch: Branch, reason: &str) -> String {
    match branch {
        Branch::Newton => format!("no inverse solution found: {reason}"),
        _ => format!("no solution on branch `{branch}`: {reason}"),
    }
}

/// `a, b, c` (or `none`).
fn list(branches: &[Branch]) -> String {
    if branches.is_empty() {
        return "none".into();
    }
    branches.iter().map(Branch::name).collect::<Vec<_>>().join(", ")
}
