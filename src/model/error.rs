//! The core's error type: each variant names the condition and carries the
//! numbers that show it.

use thiserror::Error;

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
    /// A sweep grid is out of its domain.
    #[error("{axis}: {reason}")]
    InvalidGrid {
        /// The axis, `u` or `v`.
        axis: &'static str,
        /// What is wrong and what is allowed.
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
    /// The requested inverse-position branch has no solution at this pose.
    #[error("no solution on branch `{branch}`: {reason}")]
    NoSolution {
        /// Branch name.
        branch: String,
        /// Why.
        reason: String,
    },
    /// The requested branch name is not among the solutions found.
    #[error("unknown branch `{name}`; solutions found: {available:?}")]
    UnknownBranch {
        /// Requested name.
        name: String,
        /// Names of the solutions that exist here.
        available: Vec<String>,
    },
    /// The mode cannot be used as an input set.
    #[error("operational mode {mode} is not feasible: {reason}")]
    InfeasibleMode {
        /// Mode name.
        mode: String,
        /// Why.
        reason: String,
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
