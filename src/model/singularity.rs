//! The singularity report (MODEL.md §7): determinants, ranks with the
//! tolerance used, condition numbers and smallest singular values. Every
//! rank and singularity flag follows the one rule of
//! [`numeric`](super::numeric); the singular values and condition numbers
//! reported are those of the unscaled matrices.

use nalgebra::{Matrix3, Matrix6};

use super::geometry::Geometry;
use super::jacobian::{homogeneous_mode_matrix, Jacobians};
use super::mode::Mode;
use super::numeric::{condition, is_singular, rank, singular_values, Conditioning};

/// A kind of singularity (MODEL §7), as the report names the ones a
/// configuration is at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularSet {
    /// det Jac = 0: a leg's rod axis in the plane of its MS branch.
    InverseKinematic,
    /// rank JMS < 3: the pose is not determined by the actuators.
    Direct,
    /// rank Jc < 3: the constraints lose rank.
    Constraint,
    /// det of the mode matrix = 0: the mode's inputs do not determine q.
    ModeIks,
}

impl SingularSet {
    /// Every kind, in the report's order.
    pub const ALL: [SingularSet; 4] =
        [SingularSet::InverseKinematic, SingularSet::Direct, SingularSet::Constraint, SingularSet::ModeIks];

    /// The name in JSON.
    pub fn name(self) -> &'static str {
        match self {
            SingularSet::InverseKinematic => "inverseKinematic",
            SingularSet::Direct => "direct",
            SingularSet::Constraint => "constraint",
            SingularSet::ModeIks => "modeIks",
        }
    }

    /// What it is, in words.
    pub fn meaning(self) -> &'static str {
        match self {
            SingularSet::InverseKinematic => "inverse-kinematic singularity (det Jac = 0)",
            SingularSet::Direct => "direct singularity (rank JMS < 3): the actuators do not determine the pose",
            SingularSet::Constraint => "constraint singularity (rank Jc < 3)",
            SingularSet::ModeIks => "inverse-kinematic singularity of the mode (det of the mode matrix = 0)",
        }
    }
}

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
    /// JFIJM's grade ([`Conditioning`]) at the tolerance (singular when
    /// undefined).
    pub jfijm_conditioning: Conditioning,
    /// JFIJM's condition number in homogeneous units (its ω columns, in m,
    /// divided by a), +∞ when singular or undefined.
    pub jfijm_kappa: f64,
    /// Singular values of JFIJM, largest first (zeros when undefined).
    pub sigma_jfijm: [f64; 6],
    /// det of the mode matrix: zero at an IKS of the mode.
    pub det_mode: f64,
    /// The mode matrix is singular (an IKS of the mode): by the rank rule
    /// or with a condition number (homogeneous units) at least 1/τ — the
    /// grade [`Conditioning::Singular`]. (A sweep's cell status applies
    /// the rank rule alone, on its fast path; the two differ only in a
    /// set thinner than 1/τ of the workspace around the singular set.)
    pub mode_singular: bool,
    /// The mode matrix's grade ([`Conditioning`]) at the tolerance.
    pub mode_conditioning: Conditioning,
    /// The mode matrix's condition number in homogeneous units (the rows
    /// of angle inputs, in rad/m, multiplied by a), +∞ when singular: the
    /// number [`Conditioning`] grades.
    pub mode_kappa: f64,
    /// Singular values of the mode matrix, largest first.
    pub sigma_mode: [f64; 3],
}

fn sorted<const N: usize>(mut v: [f64; N]) -> [f64; N] {
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

impl SingularityReport {
    /// The report for `j` and the mode matrix `m` of `mode` (`None`:
    /// direct singular) on geometry `g` (whose base radius a is the
    /// characteristic length of the condition numbers).
    pub fn new(g: &Geometry, j: &Jacobians, m: Option<&Matrix3<f64>>, mode: Mode, tolerance: f64) -> SingularityReport {
        let jf = j.jfijm.unwrap_or_else(Matrix6::zeros);
        let sv_jf = singular_values(&jf);
        let m = m.copied().unwrap_or_else(Matrix3::zeros);
        let svm = singular_values(&m);
        let a = g.a();
        let m_h = homogeneous_mode_matrix(&m, mode, a);
        let mut jf_h = jf;
        for c in 3..6 {
            jf_h.column_mut(c).unscale_mut(a);
        }
        let (mode_kappa, jfijm_kappa) = (condition(&m_h), condition(&jf_h));
        let mode_conditioning = Conditioning::of(mode_kappa, is_singular(&m, tolerance), tolerance);
        let jfijm_singular = is_singular(&jf, tolerance);
        SingularityReport {
            tolerance,
            det_jac: j.jac.determinant(),
            rank_jms: rank(&j.jms, tolerance),
            rank_jc: rank(&j.jc, tolerance),
            det_jfijm: jf.determinant(),
            jfijm_singular,
            jfijm_conditioning: Conditioning::of(jfijm_kappa, jfijm_singular, tolerance),
            jfijm_kappa,
            sigma_jfijm: sorted(std::array::from_fn(|k| sv_jf[k])),
            det_mode: m.determinant(),
            mode_singular: mode_conditioning == Conditioning::Singular,
            mode_conditioning,
            mode_kappa,
            sigma_mode: sorted([svm[0], svm[1], svm[2]]),
        }
    }

    /// JFIJM's condition number in homogeneous units, [`Self::jfijm_kappa`]
    /// (`None`: singular, i.e. graded [`Conditioning::Singular`]).
    pub fn cond_jfijm(&self) -> Option<f64> {
        (self.jfijm_conditioning < Conditioning::Singular).then_some(self.jfijm_kappa)
    }

    /// The mode matrix's condition number in homogeneous units,
    /// [`Self::mode_kappa`] (`None` when graded [`Conditioning::Singular`]).
    pub fn cond_mode(&self) -> Option<f64> {
        (self.mode_conditioning < Conditioning::Singular).then_some(self.mode_kappa)
    }

    /// The kinds of singularity this configuration is at, in
    /// [`SingularSet::ALL`]'s order.
    pub fn sets(&self) -> Vec<SingularSet> {
        let at = [self.inverse_kinematic(), self.direct(), self.constraint(), self.mode_iks()];
        SingularSet::ALL.into_iter().zip(at).filter(|(_, at)| *at).map(|(s, _)| s).collect()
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

    /// Close to an IKS of the mode: the mode matrix's grade is
    /// [`Conditioning::NearSingular`] or worse (with the default τ = 1e-9:
    /// its condition number in homogeneous units above 10⁶).
    pub fn near_singular(&self) -> bool {
        self.mode_conditioning >= Conditioning::NearSingular
    }
}
