//! Velocities and accelerations (MODEL.md §4–5), by two routes:
//!
//! - coordinate rates: differentiate the 9 loop equations, J ċ = 0 and
//!   J c̈ + bias(ċ) = 0, and solve for the 9 coordinates not given. This serves
//!   every mode, direct (q given) and inverse (inputs given);
//! - the paper's twist form: t = JDJM q̇, ṫ = JDJM q̈ − N_DJM ω − m_DJM
//!   (Eq. 39), from JOIJM.

use nalgebra::{SMatrix, SVector, Vector3, Vector6};

use super::closure::{acceleration_bias, block, complement, jacobian, Configuration, Coords};
use super::jacobian::{Jacobians, LegVectors};
use super::numeric::{is_singular, DEFAULT_TOLERANCE};
use super::pose::{euler_rate_matrix, euler_rate_matrix_dot};

/// Solves the 9×9 rate system, or `None` when `j` is singular by the rule
/// of [`is_singular`] at its default tolerance (the solution
/// would be noise amplified by 1/σ_min). Whether rates are *given* at a
/// pose is the caller's rule, [`Conditioning::rates_given`](crate::model::Conditioning::rates_given).
fn solve_regular(j: SMatrix<f64, 9, 9>, rhs: &SVector<f64, 9>) -> Option<SVector<f64, 9>> {
    if is_singular(&j, DEFAULT_TOLERANCE) {
        return None;
    }
    j.lu().solve(rhs)
}

/// All 12 coordinate rates given the rates of the coordinates `known`
/// (3 distinct indices). `None` where that 9×9 system is singular (for mode
/// inputs: an IKS of the mode; for q: a direct singularity), judged by the
/// rule of [`is_singular`].
pub fn coordinate_rates(
    g: &super::geometry::Geometry,
    c: &Configuration,
    known: [usize; 3],
    known_rates: [f64; 3],
) -> Option<Coords> {
    let full = jacobian(g, c);
    let unknown = complement(known);
    let ju = block(&full, &unknown);
    let mut rhs = SVector::<f64, 9>::zeros();
    for (k, &idx) in known.iter().enumerate() {
        rhs -= full.column(idx) * known_rates[k];
    }
    let x = solve_regular(ju, &rhs)?;
    let mut out = Coords::zeros();
    for (k, &idx) in known.iter().enumerate() {
        out[idx] = known_rates[k];
    }
    for (k, &idx) in unknown.iter().enumerate() {
        out[idx] = x[k];
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// All 12 coordinate accelerations, given the coordinate rates `rates` (all
/// 12, consistent with the loop) and the accelerations of `known`.
pub fn coordinate_accelerations(
    g: &super::geometry::Geometry,
    c: &Configuration,
    rates: &Coords,
    known: [usize; 3],
    known_acc: [f64; 3],
) -> Option<Coords> {
    let full = jacobian(g, c);
    let unknown = complement(known);
    let ju = block(&full, &unknown);
    let mut rhs = -acceleration_bias(g, c, rates);
    for (k, &idx) in known.iter().enumerate() {
        rhs -= full.column(idx) * known_acc[k];
    }
    let x = solve_regular(ju, &rhs)?;
    let mut out = Coords::zeros();
    for (k, &idx) in known.iter().enumerate() {
        out[idx] = known_acc[k];
    }
    for (k, &idx) in unknown.iter().enumerate() {
        out[idx] = x[k];
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Twist (v_P, ω) from the pose rates in a 12-vector of coordinate rates.
pub fn twist_from_rates(c: &Configuration, rates: &Coords) -> Vector6<f64> {
    let e = euler_rate_matrix(c.pose.beta, c.pose.gamma);
    let w = e * Vector3::new(rates[6], rates[7], rates[8]);
    Vector6::new(rates[3], rates[4], rates[5], w.x, w.y, w.z)
}

/// Twist rate (a_P, ω̇) from coordinate rates and accelerations:
/// ω̇ = E θ̈ + Ė θ̇.
pub fn twist_dot_from_accelerations(c: &Configuration, rates: &Coords, acc: &Coords) -> Vector6<f64> {
    let e = euler_rate_matrix(c.pose.beta, c.pose.gamma);
    let ed = euler_rate_matrix_dot(c.pose.beta, c.pose.gamma, rates[7], rates[8]);
    let w = e * Vector3::new(acc[6], acc[7], acc[8]) + ed * Vector3::new(rates[6], rates[7], rates[8]);
    Vector6::new(acc[3], acc[4], acc[5], w.x, w.y, w.z)
}

/// Direct velocity by the overall route: [t; ḃ] = JODJM q̇.
pub fn direct_velocity(j: &Jacobians, q_dot: &Vector3<f64>) -> Option<(Vector6<f64>, Vector3<f64>)> {
    let x = j.jodjm? * q_dot;
    Some((x.fixed_rows::<6>(0).into_owned(), x.fixed_rows::<3>(6).into_owned()))
}

/// Direct acceleration by the overall route (Eq. 39):
/// Jac,overall q̈ = JOIJM [ṫ; b̈] + N_OIJM ω + m_OIJM, with block i
/// N_OIJM = −2 ḃ_i [b̂_i]× and m_OIJM = ω × (ω × r_i).
pub fn direct_acceleration(
    j: &Jacobians,
    lv: &LegVectors,
    q_dot: &Vector3<f64>,
    q_ddot: &Vector3<f64>,
) -> Option<(Vector6<f64>, Vector3<f64>)> {
    let (t, b_dot) = direct_velocity(j, q_dot)?;
    let w = Vector3::new(t[3], t[4], t[5]);
    let mut bias = SVector::<f64, 9>::zeros();
    for i in 0..3 {
        let n = w.cross(&lv.bhat[i]) * (2.0 * b_dot[i]);
        let m = w.cross(&w.cross(&lv.r[i]));
        bias.fixed_rows_mut::<3>(3 * i).copy_from(&(n + m));
    }
    let x = j.joijm.lu().solve(&(j.jac_overall * q_ddot - bias))?;
    Some((x.fixed_rows::<6>(0).into_owned(), x.fixed_rows::<3>(6).into_owned()))
}
