//! The Jacobian matrices of the paper's Section 6 (MODEL.md §4).
//!
//! Twist t = (vx, vy, vz, ωx, ωy, ωz): velocity of the tool tip P and angular
//! velocity of the moving star, both in {B}. With r_i = S_i − P,
//! b̂_i = R u_i, m = R z_B and e_i = unit(z_B × b̂_i), each leg obeys
//! q̇_i z_B = v_P + ω × r_i + ḃ_i b̂_i (Eq. 8).
//!
//! A built machine (MODEL.md §12) has actuator directions d_i for z_B and
//! may have branches tilted out of the MS plane: then e_i = unit(d_i × b̂_i)
//! and each leg's JMS row and Jac entry use n_i = R unit(z_T − (z_T·u_i) u_i),
//! the MS normal made perpendicular to its branch (n_i = m by design, bit
//! for bit), so that q̇_i (d_i·n_i) = n_i·v_P + (r_i × n_i)·ω still holds.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3};

use super::closure::Configuration;
use super::geometry::Geometry;
use super::mode::Mode;
use super::pose::{euler_rate_matrix, PoseVar};

/// 3×6 matrix (leg rows × twist columns).
pub type Matrix3x6 = SMatrix<f64, 3, 6>;
/// 6×3 matrix (twist rows × actuator columns).
pub type Matrix6x3 = SMatrix<f64, 6, 3>;
/// 9×9 matrix.
pub type Matrix9 = SMatrix<f64, 9, 9>;
/// 9×3 matrix.
pub type Matrix9x3 = SMatrix<f64, 9, 3>;

/// Vectors of one configuration that every Jacobian is built from.
#[derive(Debug, Clone, Copy)]
pub struct LegVectors {
    /// MS normal m = R z_B.
    pub m: Vector3<f64>,
    /// Per leg, the normal n_i ⟂ b̂_i of the JMS row (module docs; = m by
    /// design).
    pub n: [Vector3<f64>; 3],
    /// Actuator directions d_i (z_B by design).
    pub d: [Vector3<f64>; 3],
    /// Branch directions b̂_i = R u_i.
    pub bhat: [Vector3<f64>; 3],
    /// r_i = S_i − P.
    pub r: [Vector3<f64>; 3],
    /// e_i = unit(d_i × b̂_i).
    pub e: [Vector3<f64>; 3],
}

impl LegVectors {
    /// The vectors at `c`.
    pub fn new(g: &Geometry, c: &Configuration) -> LegVectors {
        let rot = c.pose.rotation();
        let m = rot * Vector3::z();
        let n = [0, 1, 2].map(|i| {
            let u = g.branch_dir(i);
            let nu = Vector3::z() - u * u.z;
            rot * (nu / nu.norm())
        });
        let d = [0, 1, 2].map(|i| g.actuator_dir(i));
        let bhat = [0, 1, 2].map(|i| rot * g.branch_dir(i));
        let r = [0, 1, 2].map(|i| c.spherical(g, i) - c.pose.position);
        let e = [0, 1, 2].map(|i| {
            let n = d[i].cross(&bhat[i]);
            n / n.norm()
        });
        LegVectors { m, n, d, bhat, r, e }
    }
}

/// All the Jacobians at one configuration. Entries that need an inverse are
/// `None` where that inverse does not exist.
#[derive(Debug, Clone, Copy)]
pub struct Jacobians {
    /// 3×3 diag(d_i · n_i) (= z_B · m by design): Jac q̇ = JMS t (Eq. 9).
    pub jac: Matrix3<f64>,
    /// 3×6 rows [n_iᵀ, (r_i × n_i)ᵀ] (n_i = m by design): twist → Jac q̇
    /// (Eq. 10).
    pub jms: Matrix3x6,
    /// 3×6 inverse Jacobian Jac⁻¹ JMS: twist → q̇ (Eq. 11).
    pub jijm: Option<Matrix3x6>,
    /// 3×6 constraint rows [e_iᵀ, (r_i × e_i)ᵀ]: Jc t = 0 (Eqs. 12–15).
    pub jc: Matrix3x6,
    /// 6×6 [JIJM; Jc]: twist → [q̇; 0] (Eq. 16).
    pub jfijm: Option<Matrix6<f64>>,
    /// 6×3 direct Jacobian, first three columns of JFIJM⁻¹: q̇ → twist
    /// (Eqs. 17–18).
    pub jdjm: Option<Matrix6x3>,
    /// 9×3 Jac,overall: block i, column i = d_i (z_B by design; Eq. 25).
    pub jac_overall: Matrix9x3,
    /// 9×9 JOIJM: block i = `[I₃, −[r_i]×, b̂_i in column 6+i]`:
    /// [t; ḃ] → Jac,overall q̇ (Eq. 26).
    pub joijm: Matrix9,
    /// 9×3 JODJM = JOIJM⁻¹ Jac,overall: q̇ → [t; ḃ] (Eqs. 27–30).
    pub jodjm: Option<Matrix9x3>,
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Jac, JMS and Jc from the leg vectors.
pub fn jac_jms_jc(lv: &LegVectors) -> (Matrix3<f64>, Matrix3x6, Matrix3x6) {
    let mut jms = Matrix3x6::zeros();
    let mut jc = Matrix3x6::zeros();
    for i in 0..3 {
        let n = &lv.n[i];
        let rn = lv.r[i].cross(n);
        let re = lv.r[i].cross(&lv.e[i]);
        for k in 0..3 {
            jms[(i, k)] = n[k];
            jms[(i, 3 + k)] = rn[k];
            jc[(i, k)] = lv.e[i][k];
            jc[(i, 3 + k)] = re[k];
        }
    }
    let jac = Matrix3::from_fn(|i, k| if i == k { lv.d[i].dot(&lv.n[i]) } else { 0.0 });
    (jac, jms, jc)
}

/// JIJM = Jac⁻¹ JMS (`None` when an entry of Jac is 0).
fn jijm(jac: &Matrix3<f64>, jms: &Matrix3x6) -> Option<Matrix3x6> {
    (0..3).all(|i| jac[(i, i)] != 0.0).then(|| Matrix3x6::from_fn(|i, k| jms[(i, k)] / jac[(i, i)]))
}

/// JFIJM = [Jac⁻¹ JMS; Jc] (`None` when an entry of Jac is 0).
pub fn jfijm(lv: &LegVectors) -> Option<Matrix6<f64>> {
    let (jac, jms, jc) = jac_jms_jc(lv);
    let mut f = Matrix6::zeros();
    f.fixed_view_mut::<3, 6>(0, 0).copy_from(&jijm(&jac, &jms)?);
    f.fixed_view_mut::<3, 6>(3, 0).copy_from(&jc);
    Some(f)
}

/// JDJM: the first three columns of JFIJM⁻¹, found by solving
/// JFIJM X = [I₃; 0] (no full inverse).
pub fn jdjm(lv: &LegVectors) -> Option<Matrix6x3> {
    let f = jfijm(lv)?;
    let mut rhs = Matrix6x3::zeros();
    rhs.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
    let x = f.lu().solve(&rhs)?;
    x.iter().all(|v| v.is_finite()).then_some(x)
}

impl Jacobians {
    /// Every Jacobian at `c`.
    pub fn new(g: &Geometry, c: &Configuration) -> Jacobians {
        let lv = LegVectors::new(g, c);
        let (jac, jms, jc) = jac_jms_jc(&lv);
        let jijm = jijm(&jac, &jms);
        let jfijm = jfijm(&lv);
        let jdjm = jdjm(&lv);
        let mut jac_overall = Matrix9x3::zeros();
        let mut joijm = Matrix9::zeros();
        for i in 0..3 {
            jac_overall.fixed_view_mut::<3, 1>(3 * i, i).copy_from(&lv.d[i]);
            joijm.fixed_view_mut::<3, 3>(3 * i, 0).fill_with_identity();
            joijm.fixed_view_mut::<3, 3>(3 * i, 3).copy_from(&(-skew(&lv.r[i])));
            joijm.fixed_view_mut::<3, 1>(3 * i, 6 + i).copy_from(&lv.bhat[i]);
        }
        let jodjm = joijm.lu().solve(&jac_overall).filter(|x| x.iter().all(|v| v.is_finite()));
        Jacobians { jac, jms, jijm, jc, jfijm, jdjm, jac_overall, joijm, jodjm }
    }
}

/// ∂pose/∂q, 6×3: actuator rates q̇ → pose rates (ẋ, ẏ, ż, α̇, β̇, γ̇),
/// i.e. [v rows of JDJM; E⁻¹ · ω rows of JDJM]. `None` where E is singular
/// (cos β = 0). Every per-pose sensitivity formula reads this matrix (or
/// JDJM itself for the twist kind); a fast path may build it another way
/// ([`Kernel::pose_jacobian`](super::fast::Kernel::pose_jacobian)).
pub fn pose_jacobian(jdjm: &Matrix6x3, c: &Configuration) -> Option<Matrix6x3> {
    let e_inv = euler_rate_matrix(c.pose.beta, c.pose.gamma).try_inverse()?;
    let ang = e_inv * jdjm.fixed_rows::<3>(3);
    Some(Matrix6x3::from_fn(|r, k| if r < 3 { jdjm[(r, k)] } else { ang[(r - 3, k)] }))
}

/// The 3×3 mode matrix: the rows of the 6×3 map `full` (∂pose/∂q, or JDJM
/// for the twist kind) for the mode's inputs, in the mode's order. The one
/// home of "mode matrix = the inputs' rows".
pub fn mode_rows(full: &Matrix6x3, mode: Mode) -> Matrix3<f64> {
    let vars = mode.vars();
    Matrix3::from_fn(|r, k| full[(vars[r].index(), k)])
}

/// The mode matrix `m` of `mode` in homogeneous units: its angle-input
/// rows (rad/m) multiplied by the characteristic length `a` (the base
/// radius), so every row is m/m — what psp3's condition numbers are taken
/// of ([`Conditioning`](super::numeric::Conditioning)).
pub fn homogeneous_mode_matrix(m: &Matrix3<f64>, mode: Mode, a: f64) -> Matrix3<f64> {
    let mut h = *m;
    for (k, v) in mode.vars().iter().enumerate() {
        if v.is_angle() {
            h.row_mut(k).scale_mut(a);
        }
    }
    h
}

/// The 3×3 mode matrix from JDJM.
///
/// `pose_rates = true`: ∂(inputs)/∂q, the inputs' rows of
/// [`pose_jacobian`] (the default, reproduces Tables 5 and 8). `false`: the
/// inputs' twist rows of JDJM (x→vx … α→ωx, β→ωy, γ→ωz; the paper's Eq. 21
/// for Zαβ). A mode without angle inputs has the same rows either way (and
/// needs no E⁻¹).
pub fn mode_matrix(jdjm: &Matrix6x3, c: &Configuration, mode: Mode, pose_rates: bool) -> Option<Matrix3<f64>> {
    if !pose_rates || mode.vars().iter().all(|v| !v.is_angle()) {
        return Some(mode_rows(jdjm, mode));
    }
    pose_jacobian(jdjm, c).map(|p| mode_rows(&p, mode))
}

/// Names of the mode matrix rows: `ż α̇ β̇` (pose rates) or `vz ωx ωy`.
pub fn mode_row_names(mode: Mode, pose_rates: bool) -> [&'static str; 3] {
    mode.vars().map(|v: PoseVar| {
        if pose_rates {
            ["ẋ", "ẏ", "ż", "α̇", "β̇", "γ̇"][v.index()]
        } else {
            ["vx", "vy", "vz", "ωx", "ωy", "ωz"][v.index()]
        }
    })
}

/// Actuator forces along z_B balancing the wrench W = (F, M about P) in
/// {B}: f = JDJMᵀ W (virtual work; Eq. 47 with the transpose restored).
pub fn actuator_forces(jdjm: &Matrix6x3, wrench: &nalgebra::Vector6<f64>) -> Vector3<f64> {
    jdjm.transpose() * wrench
}
