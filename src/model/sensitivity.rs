//! Kinematic sensitivity (MODEL.md §8): how an actuator error box maps to
//! pose errors through the 3×3 mode matrix J (direct), and how a pose error
//! box maps back to actuator errors through J⁻¹ (inverse); plus the 2-norm
//! (ball) variants, with length and angle inputs kept apart.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::mode::Mode;

/// Direct sensitivity at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectSensitivity {
    /// Max |error| per input: Σ_j |J_kj| δq_j.
    pub max_error: Vector3<f64>,
    /// Max over the 8 vertices of the norm of the planar pair's errors
    /// ([`Mode::planar_norm_pair`]: XYZ (δx, δy), Zαβ (δα, δβ)); `None`
    /// where the pair mixes a length and an angle.
    pub planar_norm: Option<f64>,
    /// |det J| Π 2 δq_j.
    pub volume: f64,
    /// The 8 vertices J (±δq_1, ±δq_2, ±δq_3).
    pub vertices: [Vector3<f64>; 8],
    /// σ_max of J's length rows (`None` if the mode has no length input).
    pub ball_position: Option<f64>,
    /// σ_max of J's angle rows (`None` if the mode has no angle input).
    pub ball_rotation: Option<f64>,
}

/// Inverse sensitivity at one pose (`None` at an IKS: unbounded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseSensitivity {
    /// Max |δq_i| = Σ_k |J⁻¹_ik| δX_k.
    pub max_actuator_error: Vector3<f64>,
    /// Π 2 δX_k / |det J|.
    pub volume: f64,
    /// The 8 vertices J⁻¹ (±δX).
    pub vertices: [Vector3<f64>; 8],
    /// σ_max of J⁻¹'s length columns.
    pub ball_position: Option<f64>,
    /// σ_max of J⁻¹'s angle columns.
    pub ball_rotation: Option<f64>,
}

/// Vertex `k` (0..8) of the box |x_j| ≤ tol_j: bit j of k is the sign of x_j.
pub fn vertex(k: usize, tol: &Vector3<f64>) -> Vector3<f64> {
    signs(k).component_mul(tol)
}

/// The signs of vertex `k`: bit j of k set → +1 for component j.
fn signs(k: usize) -> Vector3<f64> {
    Vector3::new(
        if k & 1 == 0 { -1.0 } else { 1.0 },
        if k & 2 == 0 { -1.0 } else { 1.0 },
        if k & 4 == 0 { -1.0 } else { 1.0 },
    )
}

/// Max |error| per row of `m` for the box |x_j| ≤ tol_j: Σ_j |m_kj| tol_j,
/// the first-order worst case of a linear map over a box (the one home of
/// it: the direct and inverse maxima of a 3×3 map, the guaranteed box's
/// extents of the 6×3 ∂pose/∂q, a budget's 6×42 [J | G]).
pub fn box_max<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, tol: &SVector<f64, C>) -> SVector<f64, R> {
    m.abs() * tol
}

/// Largest norm of the planar pair `pair` (two row indices of `m`) of the
/// errors m·δ over the box |δ_j| ≤ tol_j (MODEL.md §8). The box is
/// symmetric (vertex 7 − k = −vertex k), so four vertices suffice; squares
/// are compared and one root taken; only the pair's two rows are applied.
#[inline]
pub fn planar_norm(m: &Matrix3<f64>, tol: &Vector3<f64>, pair: [usize; 2]) -> f64 {
    let [a, b] = pair.map(|r| m.row(r).transpose());
    (0..4)
        .map(|k| {
            let x = vertex(k, tol);
            let (ea, eb) = (a.dot(&x), b.dot(&x));
            ea * ea + eb * eb
        })
        .fold(0.0, f64::max)
        .sqrt()
}

/// Volume of the image of the box |x_j| ≤ tol_j under a linear map with
/// determinant `det`: |det| Π 2 tol_j. The direct error volume is
/// `box_volume(det J, δq)`, the inverse one `box_volume(1 / det J, δX)`.
pub fn box_volume(det: f64, tol: &Vector3<f64>) -> f64 {
    det.abs() * 8.0 * tol.product()
}

/// The 8 images of the box vertices.
pub fn box_vertices(m: &Matrix3<f64>, tol: &Vector3<f64>) -> [Vector3<f64>; 8] {
    std::array::from_fn(|k| m * vertex(k, tol))
}

/// Largest singular value of the rows (`rows = true`) or columns of `m`
/// selected by `keep`; `None` if none is selected.
fn sigma_max(m: &Matrix3<f64>, keep: [bool; 3], rows: bool) -> Option<f64> {
    if !keep.iter().any(|&k| k) {
        return None;
    }
    let sel = Matrix3::from_fn(|r, c| if keep[if rows { r } else { c }] { m[(r, c)] } else { 0.0 });
    let gram = sel.transpose() * sel;
    Some(gram.symmetric_eigenvalues().max().max(0.0).sqrt())
}

fn length_angle(mode: Mode) -> ([bool; 3], [bool; 3]) {
    let v = mode.vars();
    (v.map(|x| !x.is_angle()), v.map(|x| x.is_angle()))
}

/// Direct sensitivity for mode matrix `j` (q̇ → input rates) and actuator
/// error bounds `dq` (m).
pub fn direct_sensitivity(j: &Matrix3<f64>, dq: &Vector3<f64>, mode: Mode) -> DirectSensitivity {
    let (len, ang) = length_angle(mode);
    DirectSensitivity {
        max_error: box_max(j, dq),
        planar_norm: mode.planar_norm_pair().map(|p| planar_norm(j, dq, p)),
        volume: box_volume(j.determinant(), dq),
        vertices: box_vertices(j, dq),
        ball_position: sigma_max(j, len, true),
        ball_rotation: sigma_max(j, ang, true),
    }
}

/// Inverse sensitivity for the inverse mode matrix `j_inv` (input rates →
/// q̇) and pose error bounds `dx` (per input).
pub fn inverse_sensitivity(j_inv: &Matrix3<f64>, dx: &Vector3<f64>, mode: Mode) -> InverseSensitivity {
    let (len, ang) = length_angle(mode);
    InverseSensitivity {
        max_actuator_error: box_max(j_inv, dx),
        volume: box_volume(j_inv.determinant(), dx),
        vertices: box_vertices(j_inv, dx),
        ball_position: sigma_max(j_inv, len, false),
        ball_rotation: sigma_max(j_inv, ang, false),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PoseVar;

    #[test]
    fn box_bounds_by_hand() {
        // J = [[1, -2, 0], [0, 1, 1], [3, 0, -1]], δq = (1, 2, 3):
        // row maxima 1+4+0 = 5, 0+2+3 = 5, 3+0+3 = 6; det = 1(−1) + 2(0 − 3) = −7.
        let j = Matrix3::new(1.0, -2.0, 0.0, 0.0, 1.0, 1.0, 3.0, 0.0, -1.0);
        let s = direct_sensitivity(&j, &Vector3::new(1.0, 2.0, 3.0), Mode::XYZ);
        assert_eq!(s.max_error, Vector3::new(5.0, 5.0, 6.0));
        assert!((s.volume - 7.0 * 48.0).abs() < 1e-12);
        // Planar norm: e1 = s1 − 4 s2, e2 = 2 s2 + 3 s3 over signs s; the
        // vertex (+1, −1, −1) gives (5, −5), the largest: √50.
        assert!((s.planar_norm.unwrap() - 50f64.sqrt()).abs() < 1e-12);
        // XZα's pair is x and α: no norm adds a length and an angle.
        let xza = Mode::new([PoseVar::X, PoseVar::Z, PoseVar::Alpha]).unwrap();
        assert_eq!(xza.planar_pair(), [0, 2]);
        assert_eq!(direct_sensitivity(&j, &Vector3::new(1.0, 2.0, 3.0), xza).planar_norm, None);
        let zag = Mode::new([PoseVar::Z, PoseVar::Alpha, PoseVar::Gamma]).unwrap();
        assert!(direct_sensitivity(&j, &Vector3::new(1.0, 2.0, 3.0), zag).planar_norm.is_some());
        // The planar norm by all 8 vertices, by hand: the same.
        let by_hand = s.vertices.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        assert!((planar_norm(&j, &Vector3::new(1.0, 2.0, 3.0), [0, 1]) - by_hand).abs() < 1e-12);
        // A diagonal J has σ_max = its largest |entry|.
        let d = direct_sensitivity(
            &Matrix3::from_diagonal(&Vector3::new(2.0, -5.0, 1.0)),
            &Vector3::repeat(1.0),
            Mode::XYZ,
        );
        assert!((d.ball_position.unwrap() - 5.0).abs() < 1e-12);
        assert!(d.ball_rotation.is_none());
    }
}
