//! The singularity report (MODEL.md §7): determinants, ranks with the
//! tolerance used, condition numbers and smallest singular values.

use nalgebra::{DMatrix, Matrix3, Matrix6, SMatrix};

use super::jacobian::Jacobians;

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
    /// Singular values of JFIJM, largest first (zeros when undefined).
    pub sigma_jfijm: [f64; 6],
    /// det of the mode matrix: zero at an IKS of the mode.
    pub det_mode: f64,
    /// The mode matrix is singular by [`is_singular`] (an IKS of the mode).
    pub mode_singular: bool,
    /// Singular values of the mode matrix, largest first.
    pub sigma_mode: [f64; 3],
}

/// Singular values of an `R × C` matrix, in no particular order, through
/// one dynamic-size SVD for every size: a fixed-size SVD is compiled once
/// per size (four here, ~20 kB of the wasm module). None of the callers is
/// on a sweep's per-cell path.
pub(crate) fn singular_values<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice()).singular_values().as_slice().to_vec()
}

/// Relative rank: singular values above `tol · σ_max`.
fn rank(sv: &[f64], tol: f64) -> usize {
    let max = sv.iter().copied().fold(0.0, f64::max);
    sv.iter().filter(|&&s| s > tol * max && s > 0.0).count()
}

fn sorted<const N: usize>(mut v: [f64; N]) -> [f64; N] {
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

impl SingularityReport {
    /// The report for `j` and mode matrix `mode` (`None`: direct singular).
    pub fn new(j: &Jacobians, mode: Option<&Matrix3<f64>>, tolerance: f64) -> SingularityReport {
        let sv_jms = singular_values(&j.jms);
        let sv_jc = singular_values(&j.jc);
        let jf = j.jfijm.unwrap_or_else(Matrix6::zeros);
        let sv_jf = singular_values(&jf);
        let sigma_jfijm = sorted(std::array::from_fn(|k| sv_jf[k]));
        let m = mode.copied().unwrap_or_else(Matrix3::zeros);
        let svm = singular_values(&m);
        SingularityReport {
            tolerance,
            det_jac: j.jac.determinant(),
            rank_jms: rank(&sv_jms, tolerance),
            rank_jc: rank(&sv_jc, tolerance),
            det_jfijm: jf.determinant(),
            sigma_jfijm,
            det_mode: m.determinant(),
            mode_singular: is_singular(&m, tolerance),
            sigma_mode: sorted([svm[0], svm[1], svm[2]]),
        }
    }

    /// Condition number σ_max/σ_min of JFIJM (`None`: singular).
    pub fn cond_jfijm(&self) -> Option<f64> {
        cond(&self.sigma_jfijm, self.tolerance)
    }

    /// Condition number of the mode matrix (`None` at an IKS of the mode).
    pub fn cond_mode(&self) -> Option<f64> {
        let (max, min) = (self.sigma_mode[0], self.sigma_mode[2]);
        (!self.mode_singular && min > 0.0).then(|| max / min)
    }

    /// True at an inverse-kinematic singularity (z_B · m = 0 on a leg).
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

    /// Close to an IKS of the mode: singular, condition number above 10⁶,
    /// or σ_min/σ_max within 10³ × the tolerance.
    pub fn near_singular(&self) -> bool {
        self.mode_iks()
            || self.cond_mode().is_none_or(|k| k > 1e6)
            || self.sigma_mode[2] <= 1e3 * self.tolerance * self.sigma_mode[0]
    }
}

/// True when the 3×3 mode matrix `m` is singular to the relative tolerance
/// `tol`: the Hadamard ratio |det m| / Π‖row_k‖ ∈ [0, 1] is at most `tol`
/// (scale-free per row, so rows in m/m and rad/m compare fairly). The one
/// IKS criterion of psp3: analyses and sweeps both use it.
pub fn is_singular(m: &Matrix3<f64>, tol: f64) -> bool {
    let rows = m.row(0).norm() * m.row(1).norm() * m.row(2).norm();
    let det = m.determinant().abs();
    det.is_nan() || det <= tol * rows
}

fn cond(sv: &[f64], tol: f64) -> Option<f64> {
    let (max, min) = (sv[0], sv[sv.len() - 1]);
    (max > 0.0 && min > tol * max).then(|| max / min)
}
