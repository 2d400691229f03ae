//! Rank and singularity: the one rule psp3 uses to call a matrix
//! rank-deficient ([`rank`]), for every matrix it judges (the 9×9 loop
//! systems, JMS, Jc, JFIJM, the mode matrices, the rate systems). Scaling
//! makes it independent of units and of the robot's size: rows in m/m
//! beside rows in rad/m, or a robot 10⁻³ or 10³ times the FUM robot, get the
//! same ranks.

use nalgebra::{Const, DMatrix, DimMin, Matrix3, SMatrix};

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

/// How much looser than the singularity tolerance τ "near a singularity"
/// is: a matrix whose condition number exceeds 1/(`NEAR_FACTOR` τ) (10⁶
/// with the default τ) is [`Conditioning::NearSingular`].
pub const NEAR_FACTOR: f64 = 1e3;

/// Above this scaled condition number a regular matrix is
/// [`Conditioning::IllConditioned`]: its gains differ by more than ten
/// times between directions.
pub const ILL_CONDITIONED: f64 = 10.0;

/// How far a matrix is from singular, graded by its condition number κ =
/// σ_max/σ_min **in homogeneous units**: the caller makes every row (or
/// column) the same unit first — psp3 multiplies the rows of angle inputs
/// (rad/m) by the characteristic length, the base radius a, which makes
/// them m/m like the rows of length inputs (the characteristic-length
/// homogenisation of Angeles) — so κ does not depend on the units shown,
/// nor on the robot's size, yet keeps the spread of gains between rows of
/// one unit (which scaling every row to unit length, as the rank rule
/// does, would hide: near the XYZ centre at h = 0 the ẋ and ẏ rows shrink
/// together). With the relative tolerance τ:
///
/// | grade             | κ                          | what it means |
/// |-------------------|----------------------------|---------------|
/// | `wellConditioned` | ≤ [`ILL_CONDITIONED`] (10) | errors and rates within ten times of each other in every direction |
/// | `illConditioned`  | > 10                       | the gains differ by more than κ between directions; the actuator rates for an input rate grow as 1/σ_min |
/// | `nearSingular`    | > 1/(`NEAR_FACTOR` τ) (10⁶) | next to a singularity: first-order figures hold only in a tiny neighbourhood; rates are not given |
/// | `singular`        | ≥ 1/τ (10⁹), or singular by the rank rule | at a singularity (numerically) |
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Conditioning {
    /// κ ≤ [`ILL_CONDITIONED`].
    WellConditioned,
    /// [`ILL_CONDITIONED`] < κ ≤ 1/([`NEAR_FACTOR`] τ).
    IllConditioned,
    /// 1/([`NEAR_FACTOR`] τ) < κ < 1/τ.
    NearSingular,
    /// κ ≥ 1/τ or rank-deficient by [`is_singular`].
    Singular,
}

impl Conditioning {
    /// Every grade, best first.
    pub const ALL: [Conditioning; 4] = [
        Conditioning::WellConditioned,
        Conditioning::IllConditioned,
        Conditioning::NearSingular,
        Conditioning::Singular,
    ];

    /// The grade of condition number `kappa` (of a matrix in homogeneous
    /// units, see [`condition`]) at relative tolerance `tol`; `rank_singular`:
    /// the matrix is singular by the rank rule.
    pub fn of(kappa: f64, rank_singular: bool, tol: f64) -> Conditioning {
        if rank_singular || kappa.is_nan() || kappa * tol >= 1.0 {
            Conditioning::Singular
        } else if kappa * NEAR_FACTOR * tol > 1.0 {
            Conditioning::NearSingular
        } else if kappa > ILL_CONDITIONED {
            Conditioning::IllConditioned
        } else {
            Conditioning::WellConditioned
        }
    }

    /// The grade's name in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Conditioning::WellConditioned => "wellConditioned",
            Conditioning::IllConditioned => "illConditioned",
            Conditioning::NearSingular => "nearSingular",
            Conditioning::Singular => "singular",
        }
    }

    /// What the grade means, in one sentence (with the default τ).
    pub fn meaning(self) -> &'static str {
        match self {
            Conditioning::WellConditioned => {
                "condition number at most 10: errors and rates are within ten times of each other in every direction"
            }
            Conditioning::IllConditioned => {
                "condition number above 10: errors and rates are amplified unevenly, by more than that between directions; the actuator rates needed for an input rate grow as 1/σ_min"
            }
            Conditioning::NearSingular => {
                "condition number above 10⁶: next to a singularity; first-order errors hold only in a tiny neighbourhood, and rates are not given"
            }
            Conditioning::Singular => {
                "at a singularity (condition number at least 10⁹, or rank-deficient by the rank rule); rates are not given"
            }
        }
    }

    /// The condition number above which this grade begins (`None` for the
    /// best grade), at relative tolerance `tol`.
    pub fn above(self, tol: f64) -> Option<f64> {
        match self {
            Conditioning::WellConditioned => None,
            Conditioning::IllConditioned => Some(ILL_CONDITIONED),
            Conditioning::NearSingular => Some(1.0 / (NEAR_FACTOR * tol)),
            Conditioning::Singular => Some(1.0 / tol),
        }
    }

    /// Whether rates are given at this grade: below [`Conditioning::NearSingular`].
    /// The one rule for an analysis and a trajectory alike: closer to a
    /// singularity the rates are those of a pose numerically at it (a hair
    /// off the singular set they grow without bound).
    pub fn rates_given(self) -> bool {
        self < Conditioning::NearSingular
    }
}

/// The condition number σ_max/σ_min of `m` as it is (+∞ for a singular or
/// non-finite matrix); the caller puts `m` in homogeneous units first (see
/// [`Conditioning`]). Not on a sweep's per-cell path.
pub fn condition<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    if !m.iter().all(|x| x.is_finite()) {
        return f64::INFINITY;
    }
    let sv = singular_values(m);
    let max = sv.iter().copied().fold(0.0, f64::max);
    let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

/// [`condition`] of a 3×3 matrix in closed form, for a sweep's cells.
/// With A = MᵀM: its largest eigenvalue λ₁ by the trigonometric solution
/// of the characteristic cubic (Smith 1961), polished by a Newton step;
/// its eigenvector v₁ from the cross products of the rows of A − λ₁I; λ₂
/// as the larger eigenvalue of A on the plane ⟂ v₁ (the 2×2 formula,
/// whose radicand is a sum of squares, so a double λ₂ = λ₃ costs no
/// accuracy; its entries from M on that plane, not from A, whose rounding
/// ε λ₁ would swamp a small λ₂); and λ₃ = (det M)²/(λ₁λ₂), which keeps its
/// relative accuracy near a singularity of rank 2. κ = √(λ₁/λ₃). Agrees
/// with [`condition`] to 1e-12 + 10 ε κ σ₁/σ₂ relative (`tests`): ε κ
/// when only σ₃ is small (σ_min itself is known to ~ε κ in any method),
/// but up to ε κ² when σ₂ is as small as σ₃, where det M, a sum of
/// products of entries of size σ₁, is uncertain by ε σ₁³ against its
/// σ₁σ₂σ₃ (at κ = 10⁷ with σ₂ = 10⁻⁵ σ₁ that bounds the error by 2·10⁻³;
/// 5·10⁻⁷ was seen; the statuses' grades and the conditioning index do
/// not feel it). Where λ₁ is (nearly) double, v₁ is undetermined — as at the
/// flat pose of Zαβ, σ = (√(2/3), √(2/3), √(1/3)) in homogeneous units —
/// and the SVD answers. +∞ where det M = 0 or an entry is not finite.
pub fn condition3(m: &Matrix3<f64>) -> f64 {
    let det = m.determinant();
    if det == 0.0 || !det.is_finite() || !m.iter().all(|x| x.is_finite()) {
        return f64::INFINITY;
    }
    let a = m.transpose() * m;
    let q = a.trace() / 3.0;
    let off = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let p = (((a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * off) / 6.0).sqrt();
    if p <= f64::EPSILON * q {
        return 1.0;
    }
    let b = (a - Matrix3::identity() * q) / p;
    let phi = (b.determinant() / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let mut l1 = q + 2.0 * p * phi.cos();
    // Newton on det(λI − A), whose derivative is the sum of the principal
    // 2×2 minors of λI − A; a polish only (at a double root it is noise).
    let c = Matrix3::identity() * l1 - a;
    let slope = c.m11 * c.m22 - c.m12 * c.m21 + c.m11 * c.m33 - c.m13 * c.m31 + c.m22 * c.m33 - c.m23 * c.m32;
    let step = c.determinant() / slope;
    if step.abs() <= 1e-6 * p {
        l1 -= step;
    }
    let r = a - Matrix3::identity() * l1;
    let (r0, r1, r2) = (r.row(0).transpose(), r.row(1).transpose(), r.row(2).transpose());
    let v1 = [r0.cross(&r1), r0.cross(&r2), r1.cross(&r2)]
        .into_iter()
        .max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared()))
        .unwrap_or_default();
    let kappa = match v1.try_normalize(1e-6 * p * p) {
        Some(v1) => {
            let e1 = v1.cross(&nalgebra::Vector3::ith(v1.iamin(), 1.0)).normalize();
            let e2 = v1.cross(&e1);
            // On the plane ⟂ v₁ from M itself, not A = MᵀM: A's rounding
            // (ε λ₁) would swamp a λ₂ far below λ₁.
            let (b1, b2) = (m * e1, m * e2);
            let (x, y, z) = (b1.norm_squared(), b1.dot(&b2), b2.norm_squared());
            let l2 = 0.5 * (x + z) + (0.25 * (x - z).powi(2) + y * y).sqrt();
            (l1 * l1 * l2 / (det * det)).sqrt()
        }
        None => f64::NAN,
    };
    if kappa.is_finite() && kappa >= 1.0 {
        kappa
    } else {
        condition(m)
    }
}

/// The inverse of the small square matrix `m` by Gauss-Jordan elimination
/// with partial pivoting, in place on rows held as arrays (which the
/// compiler vectorises); `None` when a pivot is zero or an entry of the
/// inverse is not finite. nalgebra's `try_inverse` takes its general LU
/// route above 4×4 at about twice the instructions; a sweep cell with an
/// error budget inverts a 6×6 ([`error_jacobian`](crate::model::error_jacobian)).
pub(crate) fn inverse<const N: usize>(m: &SMatrix<f64, N, N>) -> Option<SMatrix<f64, N, N>> {
    // After step k, column k holds the inverse's (of the row-swapped m).
    let mut a: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    let mut swaps = [0; N];
    for k in 0..N {
        let p = (k + 1..N).fold(k, |p, i| if a[i][k].abs() > a[p][k].abs() { i } else { p });
        if a[p][k] == 0.0 {
            return None;
        }
        a.swap(k, p);
        swaps[k] = p;
        let d = 1.0 / a[k][k];
        a[k][k] = 1.0;
        let pivot = a[k].map(|v| v * d);
        a[k] = pivot;
        for i in (0..N).filter(|&i| i != k) {
            let f = a[i][k];
            a[i][k] = 0.0;
            for (x, p) in a[i].iter_mut().zip(pivot) {
                *x -= f * p;
            }
        }
    }
    // (S m)⁻¹ = m⁻¹ S⁻¹ for the row swaps S: undo them on the columns.
    for (k, &p) in swaps.iter().enumerate().rev() {
        for row in &mut a {
            row.swap(k, p);
        }
    }
    a.iter().flatten().all(|v| v.is_finite()).then(|| SMatrix::from_fn(|i, j| a[i][j]))
}

/// True when the square matrix `m` is singular at relative tolerance `tol`
/// by the rule of [`rank`] (its rank is below its size), or holds a
/// non-finite entry.
///
/// Fast on regular matrices: with unit columns σ_max ≤ √N, and
/// |det| = Π σ_i ≤ σ_min σ_max^(N−1), so σ_min/σ_max ≥ |det| / N^(N/2);
/// a determinant above τ N^(N/2) proves the rank full without an SVD. The
/// scaled determinant is bounded below from the row norms alone first
/// (one division), then computed (one division per row), and only near the
/// threshold is the matrix scaled entry by entry.
pub fn is_singular<const N: usize>(m: &SMatrix<f64, N, N>, tol: f64) -> bool
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let bound = tol * (N as f64).sqrt().powi(N as i32);
    // Cheapest first: the row-scaled matrix has columns of norm ≤ √N, so
    // |det of the equilibrated matrix| ≥ |det m| / (Π ‖row_i‖ · N^(N/2)).
    // A non-finite entry makes a row's norm +∞ or NaN and this bound 0 or
    // NaN, so it passes only when every entry is finite.
    let det = m.determinant();
    let rows: f64 = (0..N).map(|r| m.row(r).norm_squared()).product();
    let hadamard = det * det / (rows * (N as f64).powi(N as i32));
    if hadamard.is_finite() && hadamard > bound * bound {
        return false;
    }
    if !m.iter().all(|x| x.is_finite()) {
        return true;
    }
    if equilibrated_det_squared(m).is_some_and(|d2| d2 > bound * bound) {
        return false;
    }
    let s = equilibrated(m);
    if s.determinant().abs() > bound {
        return false;
    }
    count_above(&singular_values(&s), tol) < N
}

/// det² of [`equilibrated`]`(m)` without forming it (a sweep's per-cell
/// path): with row norms r_i and the row-scaled matrix's column norms c_j,
/// c_j² = Σ_i m_ij² / r_i² and det = det m / (Π r_i Π c_j); no root, one
/// reciprocal per row and one division. `None` when a sum of squares is
/// not a normal number (a zero, tiny or huge row or column), where only
/// the guarded scaling of [`unit()`] is exact enough.
fn equilibrated_det_squared<const N: usize>(m: &SMatrix<f64, N, N>) -> Option<f64>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mut inv_r2 = [0.0; N];
    for (r, inv) in inv_r2.iter_mut().enumerate() {
        let n2 = m.row(r).norm_squared();
        if !n2.is_normal() {
            return None;
        }
        *inv = 1.0 / n2;
    }
    let mut scale = inv_r2.iter().product::<f64>();
    let mut cols = 1.0;
    for c in 0..N {
        let c2: f64 = (0..N).map(|r| m[(r, c)] * m[(r, c)] * inv_r2[r]).sum();
        if !c2.is_normal() {
            return None;
        }
        cols *= c2;
    }
    scale /= cols;
    let det = m.determinant();
    let d2 = det * det * scale;
    d2.is_finite().then_some(d2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_form_condition_number_is_the_svd_one() {
        // Matrices with chosen singular values σ = (1, s2, s3) between two
        // rotations, so κ = 1/s3 is known (double ones included); and
        // pseudo-random ones against the SVD. σ_min is known to ~ε κ
        // relative in any method (the rounding of M's entries).
        let rot = |a: f64, b: f64, c: f64| *nalgebra::Rotation3::from_euler_angles(a, b, c).matrix();
        // σ₂ as small as σ₃ (a near rank-1 M) costs det M its accuracy:
        // the bound grows by σ₁/σ₂.
        let cases = [
            (0.5, 0.25),
            (1.0, 1.0),
            (0.3, 1e-4),
            (0.9, 1e-8),
            (1e-3, 1e-3),
            (1.0, 0.5),
            (1.0, 1e-6),
            (1.0, 2e-3),
            (1e-3, 1e-4),
            (1e-4, 1e-6),
            (1e-5, 1e-7),
        ];
        for (s2, s3) in cases {
            let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, s2, s3));
            for (a, b) in [((0.3, -1.1, 2.0), (-0.7, 0.4, 1.3)), ((1.3, 0.1, -2.0), (0.2, 1.4, -0.3))] {
                let m = rot(a.0, a.1, a.2) * d * rot(b.0, b.1, b.2);
                let (k, tol) = (condition3(&m), 1e-12 + 10.0 * f64::EPSILON / s3 / s2);
                assert!((k * s3 - 1.0).abs() < tol, "σ = (1, {s2}, {s3}): κ = {k}");
                assert!((k / condition(&m) - 1.0).abs() < tol, "σ = (1, {s2}, {s3}): against the SVD");
            }
        }
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let m = Matrix3::from_fn(|_, _| next());
            let (fast, svd) = (condition3(&m), condition(&m));
            let mut s: Vec<f64> = m.singular_values().iter().copied().collect();
            s.sort_by(|a, b| b.total_cmp(a));
            let tol = 1e-12 + 10.0 * f64::EPSILON * svd * s[0] / s[1];
            assert!((fast / svd - 1.0).abs() < tol, "{m}: {fast} vs {svd}");
        }
        assert_eq!(condition3(&Matrix3::zeros()), f64::INFINITY);
        assert_eq!(condition3(&Matrix3::from_element(f64::NAN)), f64::INFINITY);
    }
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
    fn the_plain_scaling_agrees_with_the_guarded_one() {
        let m = Matrix3::new(1.0, 0.3, -0.2, 3e-4, 1e-3, 0.1, 7.0, 0.3, -2.0);
        let (plain, guarded) = (equilibrated_det_squared(&m).unwrap(), equilibrated(&m).determinant().powi(2));
        assert!((plain - guarded).abs() < 1e-14 * guarded, "{plain} vs {guarded}");
        // Entries whose squares underflow: only the guarded scaling.
        assert!(equilibrated_det_squared(&(m * 1e-170)).is_none());
        assert!(!is_singular(&(m * 1e-170), DEFAULT_TOLERANCE));
    }

    #[test]
    fn the_inverse_agrees_with_nalgebra() {
        // A 6×6 that needs row swaps (a zero first pivot), and a singular one.
        let m = SMatrix::<f64, 6, 6>::from_fn(|i, j| {
            if (i, j) == (0, 0) {
                0.0
            } else {
                ((i * 7 + j * 3) % 11) as f64 - 4.0 + if i == j { 9.0 } else { 0.0 }
            }
        });
        let (mine, theirs) = (inverse(&m).unwrap(), m.try_inverse().unwrap());
        assert!((mine - theirs).amax() < 1e-14 * theirs.amax(), "{mine} vs {theirs}");
        assert!((mine * m - SMatrix::<f64, 6, 6>::identity()).amax() < 1e-14);
        let mut s = m;
        s.set_row(3, &(m.row(1) * 2.0 - m.row(4)));
        assert!(inverse(&s).is_none_or(|x| x.amax() > 1e12));
        assert!(inverse(&SMatrix::<f64, 6, 6>::zeros()).is_none());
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
