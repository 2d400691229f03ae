//! The singularity report (MODEL.md §7): determinants, ranks with the
//! tolerance used, condition numbers and smallest singular values. Every
//! rank and singularity flag follows the one rule of
//! [`numeric`](super::numeric); the singular values and condition numbers
//! reported are those of the unscaled matrices.

use nalgebra::{Matrix3, Matrix6};

use super::jacobian::Jacobians;
use super::numeric::{is_singular, rank, singular_values};

/// How much looser than the singularity tolerance "near a singularity" is.
pub const NEAR_FACTOR: f64 = 1e3;

/// Distances to every kind of singularity at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// Relative singular-value tolerance used for ranks and flags.
    pub tolerance: f64,
    /// det(Jac) = Π z_B·m: zero at an inverse-kinematic singularity.
    pub det_jac: f64,
    /// rank(JMS): below 3 at a direct singularity.
    pub rank_jms: usize,
    /// rank(Jc): below 3 at a constraint singularity.
    pub rank_jc: usize,
    /// det(JFIJM) (0 when Jac is singular).
    pub det_jfijm: f64,
    /// JFIJM is singular (or undefined).
    pub jfijm_singular: bool,
    /// Singular values of JFIJM, largest first (zeros when undefined).
    pub sigma_jfijm: [f64; 6],
    /// det of the mode matrix: zero at an IKS of the mode.
    pub det_mode: f64,
    /// The mode matrix is singular (an IKS of the mode).
    pub mode_singular: bool,
    /// The mode matrix is singular at [`NEAR_FACTOR`] × the tolerance.
    pub mode_near_singular: bool,
    /// Singular values of the mode matrix, largest first.
    pub sigma_mode: [f64; 3],
}

fn sorted<const N: usize>(mut v: [f64; N]) -> [f64; N] {
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

impl SingularityReport {
    /// The report for `j` and mode matrix `mode` (`None`: direct singular).
    pub fn new(j: &Jacobians, mode: Option<&Matrix3<f64>>, tolerance: f64) -> SingularityReport {
        let jf = j.jfijm.unwrap_or_else(Matrix6::zeros);
        let sv_jf = singular_values(&jf);
        let m = mode.copied().unwrap_or_else(Matrix3::zeros);
        let svm = singular_values(&m);
        SingularityReport {
            tolerance,
            det_jac: j.jac.determinant(),
            rank_jms: rank(&j.jms, tolerance),
            rank_jc: rank(&j.jc, tolerance),
            det_jfijm: jf.determinant(),
            jfijm_singular: is_singular(&jf, tolerance),
            sigma_jfijm: sorted(std::array::from_fn(|k| sv_jf[k])),
            det_mode: m.determinant(),
            mode_singular: is_singular(&m, tolerance),
            mode_near_singular: is_singular(&m, NEAR_FACTOR * tolerance),
            sigma_mode: sorted([svm[0], svm[1], svm[2]]),
        }
    }

    /// Condition number σ_max/σ_min of JFIJM (`None`: singular).
    pub fn cond_jfijm(&self) -> Option<f64> {
        (!self.jfijm_singular).then(|| self.sigma_jfijm[0] / self.sigma_jfijm[5])
    }

    /// Condition number of the mode matrix (`None` at an IKS of the mode).
    pub fn cond_mode(&self) -> Option<f64> {
        (!self.mode_singular).then(|| self.sigma_mode[0] / self.sigma_mode[2])
    }

    /// True at an inverse-kinematic singularity (z_B · m = 0 on a leg):
    /// |det Jac| = Π |z_B · m| (unit-free) at most the tolerance.
    pub fn inverse_kinematic(&self) -> bool {
        self.det_jac.abs() <= self.tolerance
    }

    /// True at a direct singularity (rank JMS < 3).
    pub fn direct(&self) -> bool {
        self.rank_jms < 3
    }

    /// True at a constraint singularity (rank Jc < 3).
    pub fn constraint(&self) -> bool {
        self.rank_jc < 3
    }

    /// True at an IKS of the mode (the criterion sweeps use too).
    pub fn mode_iks(&self) -> bool {
        self.mode_singular
    }

    /// Close to an IKS of the mode: the mode matrix is singular at
    /// [`NEAR_FACTOR`] times the tolerance (with the default 1e-9: its
    /// scaled condition number above 10⁶).
    pub fn near_singular(&self) -> bool {
        self.mode_near_singular
    }
}
