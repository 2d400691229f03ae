//! The loop-closure equations (Eq. 2) and their derivatives.
//!
//! The 12 coordinates are ordered `(q1, q2, q3, x, y, z, α, β, γ, b1, b2, b3)`
//! ([`Coord`]); the 9 equations are, for leg i = 1..3,
//! `F_i = P + R (c_i + b_i u_i − p_T) − A_i − q_i d_i − o_i = 0` (rows
//! 3i..3i+3): Eq. 2 with the parts of a built machine (MODEL.md §12; by
//! design c_i = o_i = 0, d_i = z_B, p_T = h_T, and F is the paper's).

use nalgebra::{SMatrix, SVector, Vector3};

use super::geometry::Geometry;
use super::parts::{
    ACTUATOR_DIRECTION, BASE_POINT, BRANCH_DIRECTION, BRANCH_OFFSET, JOINT_OFFSET, PARAMETER_COUNT, PER_LEG, TOOL,
};
use super::pose::{rotation_second, Pose, PoseVar, RotationJet};

/// The 12 coordinates of a configuration.
pub type Coords = SVector<f64, 12>;
/// ∂F/∂(coordinates), 9×12.
pub type ClosureJacobian = SMatrix<f64, 9, 12>;

/// Index of a coordinate in [`Coords`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coord {
    /// Actuator q_i (0-based leg).
    Q(usize),
    /// Pose variable.
    Pose(PoseVar),
    /// Passive prismatic b_i (0-based leg).
    B(usize),
}

impl Coord {
    /// Position in the 12-vector.
    pub fn index(self) -> usize {
        match self {
            Coord::Q(i) => i,
            Coord::Pose(v) => 3 + v.index(),
            Coord::B(i) => 9 + i,
        }
    }
}

/// A configuration: pose, actuators and passive lengths (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Pose of the tool tip and MS orientation.
    pub pose: Pose,
    /// Actuator coordinates q_i, m.
    pub q: Vector3<f64>,
    /// Passive prismatic lengths b_i, m.
    pub b: Vector3<f64>,
}

impl Configuration {
    /// The 12-vector (q, pose, b).
    pub fn coords(&self) -> Coords {
        let mut c = Coords::zeros();
        c.fixed_rows_mut::<3>(0).copy_from(&self.q);
        let p = self.pose.to_array();
        for (k, v) in p.iter().enumerate() {
            c[3 + k] = *v;
        }
        c.fixed_rows_mut::<3>(9).copy_from(&self.b);
        c
    }

    /// From a 12-vector (q, pose, b).
    pub fn from_coords(c: &Coords) -> Configuration {
        Configuration {
            q: c.fixed_rows::<3>(0).into_owned(),
            pose: Pose::from_array([c[3], c[4], c[5], c[6], c[7], c[8]]),
            b: c.fixed_rows::<3>(9).into_owned(),
        }
    }

    /// MS centre T = P − R p_T.
    pub fn centre(&self, g: &Geometry) -> Vector3<f64> {
        self.pose.position - self.pose.rotation() * g.tool()
    }

    /// Spherical-joint centre S_i = A_i + q_i d_i + o_i.
    pub fn spherical(&self, g: &Geometry, i: usize) -> Vector3<f64> {
        g.base_point(i) + g.actuator_dir(i) * self.q[i] + g.joint_offset(i)
    }
}

/// Leg i's arm in {T} at passive length `b`: c_i + b u_i − p_T (S_i − P =
/// R · arm).
pub(crate) fn arm(g: &Geometry, i: usize, b: f64) -> Vector3<f64> {
    g.branch_offset(i) + g.branch_dir(i) * b - g.tool()
}

/// The 9 loop equations at `c`.
pub fn residual(g: &Geometry, c: &Configuration) -> SVector<f64, 9> {
    let r = c.pose.rotation();
    let mut f = SVector::<f64, 9>::zeros();
    for i in 0..3 {
        let fi =
            c.pose.position + r * arm(g, i, c.b[i]) - g.base_point(i) - g.actuator_dir(i) * c.q[i] - g.joint_offset(i);
        f.fixed_rows_mut::<3>(3 * i).copy_from(&fi);
    }
    f
}

/// Largest |loop equation| at `c`, m.
pub fn residual_norm(g: &Geometry, c: &Configuration) -> f64 {
    residual(g, c).amax()
}

/// ∂F/∂(q, pose, b) at `c`, 9×12.
pub fn jacobian(g: &Geometry, c: &Configuration) -> ClosureJacobian {
    let p = &c.pose;
    let jet = RotationJet::new(p.alpha, p.beta, p.gamma);
    let mut j = ClosureJacobian::zeros();
    for i in 0..3 {
        let row = 3 * i;
        let arm = arm(g, i, c.b[i]);
        j.fixed_view_mut::<3, 1>(row, Coord::Q(i).index()).copy_from(&(Vector3::zeros() - g.actuator_dir(i)));
        for k in 0..3 {
            j[(row + k, 3 + k)] = 1.0;
        }
        for (a, d) in jet.d.iter().enumerate() {
            j.fixed_view_mut::<3, 1>(row, 6 + a).copy_from(&(d * arm));
        }
        j.fixed_view_mut::<3, 1>(row, Coord::B(i).index()).copy_from(&(jet.r * g.branch_dir(i)));
    }
    j
}

/// The 9×9 block of a [`ClosureJacobian`] for the coordinates `unknowns`
/// (the system every solve and rate computation of the loop works with).
pub fn block(full: &ClosureJacobian, unknowns: &[usize; 9]) -> SMatrix<f64, 9, 9> {
    SMatrix::<f64, 9, 9>::from_fn(|r, k| full[(r, unknowns[k])])
}

/// The velocity-product part of d²F/dt² along coordinate rates `rates`:
/// `F̈ = J c̈ + bias`, with `bias_i = Σ_jk R_jk θ̇_j θ̇_k (b_i u_i − h_T) + 2 ḃ_i Ṙ u_i`.
pub fn acceleration_bias(g: &Geometry, c: &Configuration, rates: &Coords) -> SVector<f64, 9> {
    let p = &c.pose;
    let jet = RotationJet::new(p.alpha, p.beta, p.gamma);
    let dd = rotation_second(p.alpha, p.beta, p.gamma);
    let th = [rates[6], rates[7], rates[8]];
    let mut rdd = nalgebra::Matrix3::zeros();
    let mut rd = nalgebra::Matrix3::zeros();
    for j in 0..3 {
        rd += jet.d[j] * th[j];
        for k in 0..3 {
            rdd += dd[j][k] * (th[j] * th[k]);
        }
    }
    let mut out = SVector::<f64, 9>::zeros();
    for i in 0..3 {
        let u = g.branch_dir(i);
        let bi = rdd * arm(g, i, c.b[i]) + rd * u * (2.0 * rates[9 + i]);
        out.fixed_rows_mut::<3>(3 * i).copy_from(&bi);
    }
    out
}

/// ∂F/∂(the 39 part parameters) at `c`, 9×39 (MODEL.md §12;
/// [`Deviations`](crate::model::Deviations) orders and frames them): leg i's 12 parameters
/// move only its 3 equations ([`leg_parameter_jacobian`]), the tool offset
/// moves every leg's by −R.
pub fn parameter_jacobian(g: &Geometry, c: &Configuration) -> SMatrix<f64, 9, PARAMETER_COUNT> {
    let mut out = SMatrix::<f64, 9, PARAMETER_COUNT>::zeros();
    let minus_r = -c.pose.rotation();
    for i in 0..3 {
        out.fixed_view_mut::<3, PER_LEG>(3 * i, PER_LEG * i).copy_from(&leg_parameter_jacobian(g, c, i));
        out.fixed_view_mut::<3, 3>(3 * i, TOOL).copy_from(&minus_r);
    }
    out
}

/// ∂F_i/∂(leg i's 12 parameters), 3×12: −[r̂ t̂ z_B] for the base point
/// and the joint offset, −q_i ∂d_i for the actuator direction, b_i R ∂u_i
/// for the branch direction, R [ŵ z_T] for the branch offset.
pub fn leg_parameter_jacobian(g: &Geometry, c: &Configuration, i: usize) -> SMatrix<f64, 3, PER_LEG> {
    leg_parameter_block(g, &c.pose.rotation(), i, c.q[i], c.b[i])
}

/// [`leg_parameter_jacobian`] from R = `r`, computed once by the caller,
/// and leg i's actuator `q` and passive length `b`.
pub(crate) fn leg_parameter_block(
    g: &Geometry,
    r: &nalgebra::Matrix3<f64>,
    i: usize,
    q: f64,
    b: f64,
) -> SMatrix<f64, 3, PER_LEG> {
    let frame = g.leg_frame(i);
    let [dr, dt] = g.actuator_dir_derivatives(i);
    let [ua, ut] = g.branch_dir_derivatives(i);
    let [w, n] = g.branch_offset_frame(i);
    let mut m = SMatrix::<f64, 3, PER_LEG>::zeros();
    for (k, v) in frame.iter().enumerate() {
        m.set_column(BASE_POINT + k, &-v);
        m.set_column(JOINT_OFFSET + k, &-v);
    }
    m.set_column(ACTUATOR_DIRECTION, &(dr * -q));
    m.set_column(ACTUATOR_DIRECTION + 1, &(dt * -q));
    m.set_column(BRANCH_DIRECTION, &(r * ua * b));
    m.set_column(BRANCH_DIRECTION + 1, &(r * ut * b));
    m.set_column(BRANCH_OFFSET, &(r * w));
    m.set_column(BRANCH_OFFSET + 1, &(r * n));
    m
}

/// The 9 indices other than `known` (3 distinct indices), ascending.
pub fn complement(known: [usize; 3]) -> [usize; 9] {
    let mut out = [0usize; 9];
    let mut n = 0;
    for k in 0..12 {
        if !known.contains(&k) && n < 9 {
            out[n] = k;
            n += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Geometry, Configuration) {
        let g = Geometry::fum(0.08);
        let c = Configuration {
            pose: Pose::from_array([0.01, -0.02, 0.2, 0.2, -0.15, 0.05]),
            q: Vector3::new(0.19, 0.21, 0.2),
            b: Vector3::new(0.17, 0.18, 0.19),
        };
        (g, c)
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let (g, c) = sample();
        let j = jacobian(&g, &c);
        let x0 = c.coords();
        for k in 0..12 {
            let h = 1e-6;
            let mut xp = x0;
            let mut xm = x0;
            xp[k] += h;
            xm[k] -= h;
            let d = (residual(&g, &Configuration::from_coords(&xp)) - residual(&g, &Configuration::from_coords(&xm)))
                / (2.0 * h);
            assert!((j.column(k) - d).amax() < 1e-8, "column {k}");
        }
    }

    #[test]
    fn bias_is_second_derivative_along_a_line() {
        // Along c(t) = c0 + t ċ (c̈ = 0): F̈ = bias.
        let (g, c) = sample();
        let x0 = c.coords();
        let rates = Coords::from_fn(|k, _| 0.1 + 0.07 * k as f64 * if k % 2 == 0 { 1.0 } else { -1.0 });
        let f = |t: f64| residual(&g, &Configuration::from_coords(&(x0 + rates * t)));
        let h = 1e-4;
        let num = (f(h) - 2.0 * f(0.0) + f(-h)) / (h * h);
        assert!((acceleration_bias(&g, &c, &rates) - num).amax() < 1e-6);
    }
}
