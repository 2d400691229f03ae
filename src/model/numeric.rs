//! Rank and singularity: the one rule psp3 uses to call a matrix
//! rank-deficient ([`rank`]), for every matrix it judges (the 9×9 loop
//! systems, JMS, Jc, JFIJM, the mode matrices, the rate systems). Scaling
//! makes it independent of units and of the robot's size: rows in m/m
//! beside rows in rad/m, or a robot 10⁻³ or 10³ times the FUM robot, get the
//! same ranks.

use nalgebra::{Const, DMatrix, DimMin, SMatrix};

/// The relative tolerance τ used where a caller gives none.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Singular values of an `R × C` matrix, in no particular order, through
/// one dynamic-size SVD for every size: a fixed-size SVD is compiled once
/// per size (four here, ~20 kB of the wasm module). Not on a sweep's
/// per-cell path.
pub(crate) fn singular_values<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice()).singular_values().as_slice().to_vec()
}

/// `m` with its rows, then its columns, scaled to unit length.
fn equilibrated<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> SMatrix<f64, R, C> {
    let mut s = *m;
    for r in 0..R {
        let row = unit(s.row(r).transpose());
        s.set_row(r, &row.transpose());
    }
    for c in 0..C {
        let col = unit(s.column(c).into_owned());
        s.set_column(c, &col);
    }
    s
}

/// `v / ‖v‖` (zero stays zero), by way of its largest entry so that the
/// squares of tiny or huge entries do not under- or overflow.
fn unit<const N: usize>(v: nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N> {
    let big = v.amax();
    if big == 0.0 {
        return v;
    }
    let w = v / big;
    w / w.norm()
}

/// Rank of the already scaled matrix from its singular values.
fn count_above(sv: &[f64], tol: f64) -> usize {
    let max = sv.iter().copied().fold(0.0, f64::max);
    sv.iter().filter(|&&s| s > tol * max && s > 0.0).count()
}

/// The numerical rank of `m` at relative tolerance `tol`; 0 when an entry
/// is not finite.
///
/// **The rule** (psp3's one rank rule): scale every row of the matrix to
/// unit length, then every column (zero rows and columns stay zero); the
/// rank is the number of singular values of the scaled matrix above
/// τ σ_max. The decision is then independent of units and of the robot's
/// size. Singular values that psp3 reports are those of the unscaled
/// matrix.
pub fn rank<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, tol: f64) -> usize {
    if !m.iter().all(|x| x.is_finite()) {
        return 0;
    }
    count_above(&singular_values(&equilibrated(m)), tol)
}

/// True when the square matrix `m` is singular at relative tolerance `tol`
/// by the rule of [`rank`] (its rank is below its size), or holds a
/// non-finite entry.
///
/// Fast on regular matrices: with unit columns σ_max ≤ √N, and
/// |det| = Π σ_i ≤ σ_min σ_max^(N−1), so σ_min/σ_max ≥ |det| / N^(N/2);
/// a determinant above τ N^(N/2) proves the rank full without an SVD.
pub fn is_singular<const N: usize>(m: &SMatrix<f64, N, N>, tol: f64) -> bool
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    if !m.iter().all(|x| x.is_finite()) {
        return true;
    }
    let s = equilibrated(m);
    if s.determinant().abs() > tol * (N as f64).powf(N as f64 / 2.0) {
        return false;
    }
    count_above(&singular_values(&s), tol) < N
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, SMatrix};

    #[test]
    fn rank_by_hand() {
        // Rows 1 and 3 are parallel: rank 2, whatever their scale.
        let m = Matrix3::new(1.0, 2.0, 3.0, 0.0, 1.0, 0.0, 2e-12, 4e-12, 6e-12);
        assert_eq!(rank(&m, DEFAULT_TOLERANCE), 2);
        assert!(is_singular(&m, DEFAULT_TOLERANCE));
        // A diagonal matrix of wildly different scales is regular.
        let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(1e-200, 1.0, 1e200));
        assert_eq!(rank(&d, DEFAULT_TOLERANCE), 3);
        assert!(!is_singular(&d, DEFAULT_TOLERANCE));
        // A zero row.
        let z = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(rank(&z, DEFAULT_TOLERANCE), 2);
        assert!(is_singular(&z, DEFAULT_TOLERANCE));
        assert!(is_singular(&Matrix3::repeat(f64::NAN), DEFAULT_TOLERANCE));
    }

    #[test]
    fn the_rule_is_invariant_under_row_and_column_scaling() {
        // [[1, 1], [1, 1 + e]]: σ_min/σ_max ≈ e/4 once equilibrated.
        for (e, singular) in [(1e-7, false), (1e-11, true)] {
            let m = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0 + e);
            for (r, c) in [(1.0, 1.0), (1e-150, 1.0), (1.0, 1e150), (3e80, 2e-90)] {
                let scaled = SMatrix::<f64, 2, 2>::from_fn(|i, j| m[(i, j)] * [1.0, r][i] * [1.0, c][j]);
                assert_eq!(is_singular(&scaled, DEFAULT_TOLERANCE), singular, "e = {e}, scales {r}, {c}");
            }
            assert_eq!(is_singular(&m, DEFAULT_TOLERANCE), singular);
        }
    }

    #[test]
    fn the_determinant_shortcut_agrees_with_the_svd() {
        // Near the threshold both paths must give the same answer.
        for k in 0..200 {
            let e = 10f64.powf(-12.0 + 0.03 * k as f64);
            let m = Matrix3::new(1.0, 0.3, -0.2, 0.3, 1.0, 0.1, 1.0 + e, 0.3, -0.2);
            let s = equilibrated(&m);
            let by_svd = count_above(&singular_values(&s), DEFAULT_TOLERANCE) < 3;
            assert_eq!(is_singular(&m, DEFAULT_TOLERANCE), by_svd, "e = {e}");
        }
    }
}
