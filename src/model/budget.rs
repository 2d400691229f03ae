//! The geometric error budget (MODEL.md §12): the error Jacobian G of the
//! 39 part parameters, each error source's first-order contribution to the
//! pose error, worst case and statistical, and the tolerance synthesis
//! that scales the free sources' tolerances to fit a pose spec.
//!
//! With F(q, pose, b; g) = 0 the loop equations ([`residual`]) and M =
//! ∂F/∂(pose, b) the 9×9 block at fixed q, the implicit function theorem
//! gives ∂(pose, b)/∂g = −M⁻¹ ∂F/∂g; G is its pose rows (x, y, z in m,
//! α, β, γ as the Euler angles, per m or rad of the parameter). Only
//! W = the pose rows of M⁻¹ (6×9) is formed, from a 6×6 system
//! ([`error_jacobian`]); leg i's parameters enter its 3 equations only, so
//! G's columns for leg i are −W_i ∂F_i/∂g_i.
//!
//! [`residual`]: super::closure::residual

use nalgebra::{Matrix2x3, Matrix6, SMatrix, Vector3, Vector6};

use super::closure::{arm, leg_parameter_block, Configuration};
use super::error::Error;
use super::geometry::Geometry;
use super::jacobian::Matrix6x3;
use super::parts::{source_group, SourceVector, GROUPS, PARAMETER_COUNT, PER_LEG, SOURCE_COUNT, TOOL};
use super::pose::{euler_rate_matrix, PoseVar};
use super::tolerance::{fit_scale, Inscribed, PoseSpec, Stack, STATISTICAL_COVERAGE, UNIFORM_SIGMA_PER_TOLERANCE};

/// 6×39: pose errors per unit part parameter.
pub type Matrix6x39 = SMatrix<f64, 6, PARAMETER_COUNT>;
/// 6×42: pose errors per unit error source (the 3 actuators, then the 39
/// parameters), [J | G].
pub type Matrix6x42 = SMatrix<f64, 6, SOURCE_COUNT>;

/// The error Jacobian G at `c` on `g` (module docs).
///
/// W comes from the 6×6 system left when each leg's equations are
/// projected on the plane ⟂ b̂_i = R u_i, which removes δb_i: with P_i (2×3)
/// an orthonormal basis of that plane, s_i = S_i − P = R (c_i + b_i u_i −
/// p_T) and E the Euler-rate matrix (∂(R v)/∂θ_j = E_j × R v),
/// K = [P_i, P_i (E_j × s_i)_j] (rows of legs 1–3) and W = K⁻¹ ·
/// blockdiag(P_1, P_2, P_3) (the pose rows of M⁻¹, as M's b columns are
/// the b̂_i).
///
/// # Errors
/// [`Error::Singular`] where K has no inverse (a direct singularity).
pub fn error_jacobian(g: &Geometry, c: &Configuration) -> Result<Matrix6x39, Error> {
    Ok(source_jacobian_at(g, c, &Matrix6x3::zeros())?.fixed_columns::<PARAMETER_COUNT>(3).into_owned())
}

/// [J | G] at `c` from the 6×3 ∂pose/∂q `j`, G written in place
/// ([`error_jacobian`]; what a sweep cell calls).
///
/// # Errors
/// As [`error_jacobian`].
pub fn source_jacobian_at(g: &Geometry, c: &Configuration, j: &Matrix6x3) -> Result<Matrix6x42, Error> {
    let r = c.pose.rotation();
    let e = euler_rate_matrix(c.pose.beta, c.pose.gamma);
    let mut k = Matrix6::zeros();
    let mut planes = [Matrix2x3::zeros(); 3];
    for (i, plane) in planes.iter_mut().enumerate() {
        let bhat = r * g.branch_dir(i);
        let a1 = bhat.cross(&Vector3::z()).normalize();
        let a2 = bhat.cross(&a1);
        let s = r * arm(g, c, i);
        *plane = Matrix2x3::from_rows(&[a1.transpose(), a2.transpose()]);
        let turn = Matrix2x3::from_rows(&[s.cross(&a1).transpose(), s.cross(&a2).transpose()]) * e;
        k.fixed_view_mut::<2, 3>(2 * i, 0).copy_from(plane);
        k.fixed_view_mut::<2, 3>(2 * i, 3).copy_from(&turn);
    }
    let singular = || Error::Singular { what: "the loop system at fixed actuators", det: 0.0, tolerance: 0.0 };
    let k_inv = k.try_inverse().filter(|x| x.iter().all(|v| v.is_finite())).ok_or_else(singular)?;
    let mut out = Matrix6x42::zeros();
    out.fixed_columns_mut::<3>(0).copy_from(j);
    let mut sum = Matrix6x3::zeros();
    for (i, plane) in planes.iter().enumerate() {
        let wi = k_inv.fixed_columns::<2>(2 * i) * plane;
        let block = leg_parameter_block(g, c, &r, i);
        out.fixed_columns_mut::<PER_LEG>(3 + PER_LEG * i).gemm(-1.0, &wi, &block, 0.0);
        sum += wi;
    }
    // ∂F_i/∂p_T = −R for every leg: G_tool = −Σ_i W_i (−R).
    out.fixed_columns_mut::<3>(3 + TOOL).gemm(1.0, &sum, &r, 0.0);
    Ok(out)
}

/// [J | G] from the 6×3 ∂pose/∂q `j` and the error Jacobian `gm`.
pub fn source_jacobian(j: &Matrix6x3, gm: &Matrix6x39) -> Matrix6x42 {
    let mut out = Matrix6x42::zeros();
    out.fixed_columns_mut::<3>(0).copy_from(j);
    out.fixed_columns_mut::<PARAMETER_COUNT>(3).copy_from(gm);
    out
}

/// Which sources a synthesis scales: the free ones' tolerances are
/// multiplied by the scale s (they act as weights), the others stay fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    /// The pose spec to fit.
    pub spec: PoseSpec,
    /// Per source, true when free.
    pub free: [bool; SOURCE_COUNT],
}

/// A budget: the tolerance (half-width, m or rad) of every error source,
/// and optionally a synthesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Per source (3 actuators, then the 39 parameters), ≥ 0.
    pub tolerances: SourceVector,
    /// The synthesis to run, if any.
    pub synthesis: Option<Synthesis>,
}

/// A budget at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseBudget {
    /// Per pose component (rows) and source (columns): |∂pose_k/∂source| ·
    /// tolerance, the source's worst-case contribution.
    pub contributions: Matrix6x42,
    /// Per component, the worst-case error Σ contributions.
    pub worst: [f64; 6],
    /// Per component, σ of the error for independent sources uniform in
    /// their boxes ([`Stack::Statistical`]).
    pub sigma: [f64; 6],
    /// Per component and group ([`GROUPS`]), the sum of its sources'
    /// contributions.
    pub groups: [[f64; 6]; GROUPS.len()],
    /// Per component, the group with the largest contribution (`None`
    /// where nothing contributes); ties go to the first group.
    pub dominant: [Option<usize>; 6],
    /// The synthesis, worst case and statistical, when asked for. The
    /// statistical one is never below the worst case's (its bound is
    /// capped at the worst case, [`PoseBudget::statistical`]).
    pub synthesis: Option<[Inscribed; 2]>,
}

/// What a sweep keeps of a [`PoseBudget`] per cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BudgetCell {
    /// Per component, the worst-case error.
    pub worst: [f64; 6],
    /// Per component, the statistical bound [`STATISTICAL_COVERAGE`] σ.
    pub statistical: [f64; 6],
    /// Per component, the dominant group (an index into [`GROUPS`]).
    pub dominant: [Option<usize>; 6],
    /// The synthesis's scale and binding component, worst case and
    /// statistical, when asked for.
    pub synthesis: Option<[(f64, Option<PoseVar>); 2]>,
}

impl PoseBudget {
    /// Per component, the statistical bound ([`statistical_bound`]).
    pub fn statistical(&self) -> [f64; 6] {
        std::array::from_fn(|k| statistical_bound(self.sigma[k], self.worst[k]))
    }
}

/// The statistical bound of a component with σ `sigma` and worst case
/// `worst`: [`STATISTICAL_COVERAGE`] σ, capped at the worst case (which no
/// error exceeds; 3σ does when a few sources dominate: one uniform source
/// has 3σ = √3 · its bound).
pub fn statistical_bound(sigma: f64, worst: f64) -> f64 {
    (STATISTICAL_COVERAGE * sigma).min(worst)
}

/// The group of each source, as an index into [`GROUPS`].
const SOURCE_GROUPS: [usize; SOURCE_COUNT] = {
    let mut out = [0; SOURCE_COUNT];
    let mut p = 0;
    while p < SOURCE_COUNT {
        out[p] = source_group(p);
        p += 1;
    }
    out
};

/// The sums every budget figure is made of, from one pass over the
/// sources ([`Budget::sums`]).
struct Sums {
    /// Per component, Σ contributions.
    worst: [f64; 6],
    /// Per component, Σ contributions².
    squares: [f64; 6],
    /// Per group and component, Σ contributions.
    groups: [[f64; 6]; GROUPS.len()],
    /// Per component, Σ over the fixed and over the free sources of the
    /// contributions, then of their squares: [fixed, free, fixed², free²].
    split: [[f64; 6]; 4],
}

impl Budget {
    /// One pass over the sources with a tolerance: the contributions
    /// |∂pose_k/∂source p| · tolerance_p of source p, k = x … γ, are handed
    /// to `each(p, c)` and summed.
    fn sums(&self, sj: &Matrix6x42, mut each: impl FnMut(usize, &Vector6<f64>)) -> Sums {
        let z = Vector6::zeros();
        let (mut worst, mut squares, mut groups, mut split) = (z, z, [z; GROUPS.len()], [z; 4]);
        let free = self.synthesis.map(|x| x.free);
        for p in 0..SOURCE_COUNT {
            let t = self.tolerances[p];
            if t == 0.0 {
                continue;
            }
            let side = usize::from(free.is_some_and(|f| f[p]));
            let c = sj.column(p).abs() * t;
            let c2 = c.component_mul(&c);
            each(p, &c);
            worst += c;
            squares += c2;
            groups[SOURCE_GROUPS[p]] += c;
            split[side] += c;
            split[2 + side] += c2;
        }
        Sums {
            worst: worst.into(),
            squares: squares.into(),
            groups: groups.map(Into::into),
            split: split.map(Into::into),
        }
    }

    /// σ, the dominant groups and the synthesis from the sums.
    fn finish(&self, s: &Sums) -> ([f64; 6], [Option<usize>; 6], Option<[Inscribed; 2]>) {
        let sigma = s.squares.map(|q| q.sqrt() * UNIFORM_SIGMA_PER_TOLERANCE);
        let dominant = std::array::from_fn(|k| {
            let (mut best, mut at) = (0.0, None);
            for (g, v) in s.groups.iter().enumerate() {
                if v[k] > best {
                    (best, at) = (v[k], Some(g));
                }
            }
            at
        });
        let synthesis = self.synthesis.map(|x| {
            let [fixed, free, fixed2, free2] = &s.split;
            let worst = fit_scale(fixed, free, &x.spec, Stack::WorstCase);
            let statistical = fit_scale(fixed2, free2, &x.spec, Stack::Statistical);
            [worst, if statistical.scale < worst.scale { worst } else { statistical }]
        });
        (sigma, dominant, synthesis)
    }

    /// The budget at a pose with sensitivities `sj` = [J | G]
    /// ([`source_jacobian`]).
    pub fn at(&self, sj: &Matrix6x42) -> PoseBudget {
        let mut contributions = Matrix6x42::zeros();
        let s = self.sums(sj, |p, c| contributions.set_column(p, c));
        let (sigma, dominant, synthesis) = self.finish(&s);
        PoseBudget { contributions, worst: s.worst, sigma, groups: s.groups, dominant, synthesis }
    }

    /// What a sweep keeps of [`Budget::at`], without the per-source
    /// contributions.
    pub fn cell(&self, sj: &Matrix6x42) -> BudgetCell {
        let s = self.sums(sj, |_, _| {});
        let (sigma, dominant, synthesis) = self.finish(&s);
        BudgetCell {
            worst: s.worst,
            statistical: std::array::from_fn(|k| statistical_bound(sigma[k], s.worst[k])),
            dominant,
            synthesis: synthesis.map(|x| x.map(|i| (i.scale, i.binding))),
        }
    }

    /// The tolerances after a synthesis at scale `s`: the free ones × s.
    pub fn scaled(&self, s: f64) -> SourceVector {
        let free = self.synthesis.map(|x| x.free).unwrap_or([false; SOURCE_COUNT]);
        SourceVector::from_fn(|p, _| if free[p] { self.tolerances[p] * s } else { self.tolerances[p] })
    }

    /// The actuator tolerances (sources 0–2).
    pub fn actuators(&self) -> Vector3<f64> {
        self.tolerances.fixed_rows::<3>(0).into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PoseVar;

    #[test]
    fn budget_and_synthesis_by_hand() {
        // Two sources move x: actuator 1 by 2 per unit, parameter 0 (leg 1's
        // radial base point) by −1 per unit; tolerances 1 and 3:
        // contributions 2 and 3, worst 5, σ = √(4 + 9)/√3; the base point
        // dominates. Spec x ±10 with the base point free: worst case
        // 2 + 3 s ≤ 10 → s = 8/3; statistical 3σ ≤ 10 with σ² =
        // (4 + 9 s²)/3 → 4 + 9 s² ≤ 100/3 → s = √(88/27) = 1.81, below
        // 8/3: two sources, 3σ exceeds the worst case, and the capped
        // statistical bound is the worst case (s = 8/3 too).
        let mut sj = Matrix6x42::zeros();
        sj[(0, 0)] = 2.0;
        sj[(0, 3)] = -1.0;
        let mut tolerances = SourceVector::zeros();
        tolerances[0] = 1.0;
        tolerances[3] = 3.0;
        let mut free = [false; SOURCE_COUNT];
        free[3] = true;
        let spec = PoseSpec::new([Some(10.0), None, None, None, None, None]).unwrap();
        let b = Budget { tolerances, synthesis: Some(Synthesis { spec, free }) }.at(&sj);
        assert_eq!(b.worst[0], 5.0);
        assert!((b.sigma[0] - (13.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!((b.groups[0][0], b.groups[1][0]), (2.0, 3.0));
        assert_eq!(b.dominant, [Some(1), None, None, None, None, None]);
        let [w, s] = b.synthesis.unwrap();
        assert!((w.scale - 8.0 / 3.0).abs() < 1e-15 && w.binding == Some(PoseVar::X));
        assert_eq!(s, w);
        assert!((w.extent(PoseVar::X, w.scale) - 10.0).abs() < 1e-14);
        let two =
            fit_scale(&[4.0, 0.0, 0.0, 0.0, 0.0, 0.0], &[9.0, 0.0, 0.0, 0.0, 0.0, 0.0], &spec, Stack::Statistical);
        assert!((two.scale - (88.0f64 / 27.0).sqrt()).abs() < 1e-15, "{}", two.scale);
        assert!((two.extent(PoseVar::X, two.scale) - 10.0).abs() < 1e-14);
        // Nine equal sources (coefficient 1, tolerance 1, all free): worst
        // case 9 s ≤ 10 → s = 10/9; 3σ = 3 √(9 s²/3) = 3√3 s ≤ 10 → s =
        // 10/(3√3), above 10/9; the bound 3√3 stays below the worst case 9.
        let (mut sj9, mut tol9, mut free9) = (Matrix6x42::zeros(), SourceVector::zeros(), [false; SOURCE_COUNT]);
        for p in 0..9 {
            (sj9[(0, 3 + p)], tol9[3 + p], free9[3 + p]) = (1.0, 1.0, true);
        }
        let b = Budget { tolerances: tol9, synthesis: Some(Synthesis { spec, free: free9 }) }.at(&sj9);
        assert!((b.statistical()[0] - 27.0f64.sqrt()).abs() < 1e-14 && b.worst[0] == 9.0);
        let [w, s] = b.synthesis.unwrap();
        assert!((w.scale - 10.0 / 9.0).abs() < 1e-15);
        assert!((s.scale - 10.0 / 27.0f64.sqrt()).abs() < 1e-15, "{}", s.scale);
        // The fixed source alone over the spec: no scale fits.
        let spec = PoseSpec::new([Some(1.5), None, None, None, None, None]).unwrap();
        let b = Budget { tolerances, synthesis: Some(Synthesis { spec, free }) }.at(&sj);
        assert_eq!(b.synthesis.unwrap()[0].scale, 0.0);
    }
}
