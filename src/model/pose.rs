//! Pose variables, the pose, and the rotation R = Rz(γ) Ry(β) Rx(α) with its
//! derivatives with respect to the Euler angles.

use nalgebra::{Matrix3, Vector3};

/// One of the six pose variables: tool-tip position (x, y, z) in {B} and
/// the Euler angles (α, β, γ) of R = Rz(γ) Ry(β) Rx(α).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PoseVar {
    /// x of the tool tip P, m.
    X,
    /// y of P, m.
    Y,
    /// z of P, m.
    Z,
    /// Roll about x, rad.
    Alpha,
    /// Pitch about y, rad.
    Beta,
    /// Yaw about z, rad (parasitic on this robot).
    Gamma,
}

impl PoseVar {
    /// All six, in pose-vector order.
    pub const ALL: [PoseVar; 6] = [PoseVar::X, PoseVar::Y, PoseVar::Z, PoseVar::Alpha, PoseVar::Beta, PoseVar::Gamma];

    /// Index in the pose vector (x, y, z, α, β, γ) and in the twist
    /// (vx, vy, vz, ωx, ωy, ωz).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The JSON/CLI name: `x y z alpha beta gamma`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z", "alpha", "beta", "gamma"][self.index()]
    }

    /// The paper's symbol: `X Y Z α β γ`.
    pub fn symbol(self) -> &'static str {
        ["X", "Y", "Z", "α", "β", "γ"][self.index()]
    }

    /// Parses a JSON/CLI name.
    pub fn from_name(name: &str) -> Option<PoseVar> {
        PoseVar::ALL.into_iter().find(|v| v.name() == name)
    }

    /// True for α, β, γ.
    pub fn is_angle(self) -> bool {
        self.index() >= 3
    }
}

/// Pose of the moving star: tool tip P in {B} (m) and Euler angles (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Tool tip P in {B}.
    pub position: Vector3<f64>,
    /// Roll α.
    pub alpha: f64,
    /// Pitch β.
    pub beta: f64,
    /// Yaw γ.
    pub gamma: f64,
}

impl Pose {
    /// The pose vector (x, y, z, α, β, γ).
    pub fn to_array(&self) -> [f64; 6] {
        let p = self.position;
        [p.x, p.y, p.z, self.alpha, self.beta, self.gamma]
    }

    /// From a pose vector (x, y, z, α, β, γ).
    pub fn from_array(v: [f64; 6]) -> Pose {
        Pose { position: Vector3::new(v[0], v[1], v[2]), alpha: v[3], beta: v[4], gamma: v[5] }
    }

    /// One pose variable.
    pub fn get(&self, var: PoseVar) -> f64 {
        self.to_array()[var.index()]
    }

    /// The rotation R = Rz(γ) Ry(β) Rx(α) (Eq. 5).
    pub fn rotation(&self) -> Matrix3<f64> {
        rotation(self.alpha, self.beta, self.gamma)
    }
}

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}
fn ry(b: f64) -> Matrix3<f64> {
    let (s, c) = b.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}
fn rz(g: f64) -> Matrix3<f64> {
    let (s, c) = g.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}
/// n-th derivative of an elementary rotation: R^(n)(θ) = R(θ + nπ/2) with the
/// fixed axis' 1 replaced by 0 (for n ≥ 1).
fn drot(f: fn(f64) -> Matrix3<f64>, axis: usize, theta: f64, n: u32) -> Matrix3<f64> {
    if n == 0 {
        return f(theta);
    }
    let mut m = f(theta + f64::from(n) * std::f64::consts::FRAC_PI_2);
    m[(axis, axis)] = 0.0;
    m
}

/// R = Rz(γ) Ry(β) Rx(α).
pub fn rotation(alpha: f64, beta: f64, gamma: f64) -> Matrix3<f64> {
    let (sg, cg) = gamma.sin_cos();
    rotation_from(&Trig::new(alpha, beta), sg, cg)
}

/// Sines and cosines of a tilt (α, β), computed once and shared by every
/// closed form of a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    /// sin α.
    pub sa: f64,
    /// cos α.
    pub ca: f64,
    /// sin β.
    pub sb: f64,
    /// cos β.
    pub cb: f64,
}

impl Trig {
    /// The sines and cosines of (α, β).
    pub fn new(alpha: f64, beta: f64) -> Trig {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        Trig { sa, ca, sb, cb }
    }
}

/// R = Rz(γ) Ry(β) Rx(α) from the tilt's sines and cosines and sin γ,
/// cos γ: the one place R is written out.
pub fn rotation_from(t: &Trig, sg: f64, cg: f64) -> Matrix3<f64> {
    let Trig { sa, ca, sb, cb } = *t;
    Matrix3::new(
        cg * cb,
        cg * sb * sa - sg * ca,
        cg * sb * ca + sg * sa,
        sg * cb,
        sg * sb * sa + cg * ca,
        sg * sb * ca - cg * sa,
        -sb,
        cb * sa,
        cb * ca,
    )
}

/// R and its partial derivatives with respect to (α, β, γ).
#[derive(Debug, Clone, Copy)]
pub struct RotationJet {
    /// R itself.
    pub r: Matrix3<f64>,
    /// ∂R/∂α, ∂R/∂β, ∂R/∂γ.
    pub d: [Matrix3<f64>; 3],
}

impl RotationJet {
    /// R and its first derivatives at (α, β, γ).
    pub fn new(alpha: f64, beta: f64, gamma: f64) -> RotationJet {
        let (x, y, z) = (rx(alpha), ry(beta), rz(gamma));
        let dx = drot(rx, 0, alpha, 1);
        let dy = drot(ry, 1, beta, 1);
        let dz = drot(rz, 2, gamma, 1);
        RotationJet { r: z * y * x, d: [z * y * dx, z * dy * x, dz * y * x] }
    }
}

/// Second derivatives ∂²R/∂θ_j∂θ_k, (θ1, θ2, θ3) = (α, β, γ).
pub(crate) fn rotation_second(alpha: f64, beta: f64, gamma: f64) -> [[Matrix3<f64>; 3]; 3] {
    let order = |n: [u32; 3]| drot(rz, 2, gamma, n[2]) * drot(ry, 1, beta, n[1]) * drot(rx, 0, alpha, n[0]);
    let mut out = [[Matrix3::zeros(); 3]; 3];
    for (j, row) in out.iter_mut().enumerate() {
        for (k, m) in row.iter_mut().enumerate() {
            let mut n = [0u32; 3];
            n[j] += 1;
            n[k] += 1;
            *m = order(n);
        }
    }
    out
}

/// E with ω = E (α̇, β̇, γ̇) for R = Rz Ry Rx: columns Rz Ry x̂, Rz ŷ, ẑ.
/// det E = cos β.
pub fn euler_rate_matrix(beta: f64, gamma: f64) -> Matrix3<f64> {
    let (sb, cb) = beta.sin_cos();
    let (sg, cg) = gamma.sin_cos();
    euler_rate_from(sb, cb, sg, cg)
}

/// [`euler_rate_matrix`] from sin β, cos β, sin γ, cos γ: the one place E
/// is written out.
pub(crate) fn euler_rate_from(sb: f64, cb: f64, sg: f64, cg: f64) -> Matrix3<f64> {
    Matrix3::new(cg * cb, -sg, 0.0, sg * cb, cg, 0.0, -sb, 0.0, 1.0)
}

/// dE/dt for Euler rates (β̇, γ̇).
pub fn euler_rate_matrix_dot(beta: f64, gamma: f64, beta_dot: f64, gamma_dot: f64) -> Matrix3<f64> {
    let (sb, cb) = beta.sin_cos();
    let (sg, cg) = gamma.sin_cos();
    Matrix3::new(
        -sg * cb * gamma_dot - cg * sb * beta_dot,
        -cg * gamma_dot,
        0.0,
        cg * cb * gamma_dot - sg * sb * beta_dot,
        -sg * gamma_dot,
        0.0,
        -cb * beta_dot,
        0.0,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd(f: impl Fn(f64) -> Matrix3<f64>, t: f64) -> Matrix3<f64> {
        let h = 1e-6;
        (f(t + h) - f(t - h)) / (2.0 * h)
    }

    #[test]
    fn rotation_is_the_product_of_the_elementary_rotations() {
        for (a, b, g) in [(0.3, -0.4, 0.2), (-1.2, 0.7, 2.9), (0.0, 0.0, 0.0)] {
            assert!((rotation(a, b, g) - rz(g) * ry(b) * rx(a)).amax() < 1e-15);
        }
    }

    #[test]
    fn jet_matches_finite_differences() {
        let (a, b, g) = (0.3, -0.4, 0.2);
        let jet = RotationJet::new(a, b, g);
        assert!((jet.d[0] - fd(|t| rotation(t, b, g), a)).norm() < 1e-9);
        assert!((jet.d[1] - fd(|t| rotation(a, t, g), b)).norm() < 1e-9);
        assert!((jet.d[2] - fd(|t| rotation(a, b, t), g)).norm() < 1e-9);
        let dd = rotation_second(a, b, g);
        let fd2 = fd(|t| RotationJet::new(a, t, g).d[0], b);
        assert!((dd[0][1] - fd2).norm() < 1e-8);
        assert!((dd[1][0] - fd2).norm() < 1e-8);
        let fd3 = fd(|t| RotationJet::new(a, b, t).d[2], g);
        assert!((dd[2][2] - fd3).norm() < 1e-8);
    }

    #[test]
    fn euler_rate_matrix_maps_rates_to_angular_velocity() {
        // ω^ = Ṙ Rᵀ for a motion along (α̇, β̇, γ̇).
        let (a, b, g) = (0.3, -0.4, 0.2);
        let rates = Vector3::new(0.7, -0.2, 0.5);
        let jet = RotationJet::new(a, b, g);
        let rdot = jet.d[0] * rates[0] + jet.d[1] * rates[1] + jet.d[2] * rates[2];
        let w = rdot * jet.r.transpose();
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        assert!((euler_rate_matrix(b, g) * rates - omega).norm() < 1e-12);
        let h = 1e-6;
        let num = (euler_rate_matrix(b + h * rates[1], g + h * rates[2])
            - euler_rate_matrix(b - h * rates[1], g - h * rates[2]))
            / (2.0 * h);
        assert!((euler_rate_matrix_dot(b, g, rates[1], rates[2]) - num).norm() < 1e-8);
    }
}
