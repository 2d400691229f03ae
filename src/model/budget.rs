//! The geometric error budget (MODEL.md §12): the error Jacobian G of the
//! 39 part parameters, each error source's first-order contribution to the
//! pose error, worst case and statistical, and the tolerance synthesis
//! that scales the free sources' tolerances to fit a pose spec.
//!
//! With F(q, pose, b; g) = 0 the loop equations ([`residual`]) and M =
//! ∂F/∂(pose, b) the 9×9 block at fixed q, the implicit function theorem
//! gives ∂(pose, b)/∂g = −M⁻¹ ∂F/∂g; G is its pose rows (x, y, z in m,
//! α, β, γ as the Euler angles, per m or rad of the parameter). Only
//! W = the pose rows of M⁻¹ (6×9) is solved for; leg i's parameters enter
//! its 3 equations only, so G's columns for leg i are −W_i ∂F_i/∂g_i.
//!
//! [`residual`]: super::closure::residual

use nalgebra::{SMatrix, Vector3};

use super::closure::{block, complement, jacobian, leg_parameter_jacobian, Configuration};
use super::error::Error;
use super::geometry::Geometry;
use super::jacobian::Matrix6x3;
use super::parts::{source_group, SourceVector, GROUPS, PARAMETER_COUNT, PER_LEG, SOURCE_COUNT, TOOL};
use super::pose::PoseVar;
use super::tolerance::{fit_scale, Inscribed, PoseSpec, Stack, STATISTICAL_COVERAGE, UNIFORM_SIGMA_PER_TOLERANCE};

/// 6×39: pose errors per unit part parameter.
pub type Matrix6x39 = SMatrix<f64, 6, PARAMETER_COUNT>;
/// 6×42: pose errors per unit error source (the 3 actuators, then the 39
/// parameters), [J | G].
pub type Matrix6x42 = SMatrix<f64, 6, SOURCE_COUNT>;

/// The error Jacobian G at `c` on `g` (module docs).
///
/// # Errors
/// [`Error::Singular`] where M has no inverse (a direct singularity).
pub fn error_jacobian(g: &Geometry, c: &Configuration) -> Result<Matrix6x39, Error> {
    let m = block(&jacobian(g, c), &complement([0, 1, 2]));
    // Mᵀ X = [I₆; 0] gives X = Wᵀ, the pose rows of M⁻¹ transposed.
    let mut e = SMatrix::<f64, 9, 6>::zeros();
    e.fill_with_identity();
    let w = m
        .transpose()
        .lu()
        .solve(&e)
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .ok_or(Error::Singular { what: "the loop system at fixed actuators (9×9)", det: 0.0, tolerance: 0.0 })?
        .transpose();
    let mut out = Matrix6x39::zeros();
    let mut sum = Matrix6x3::zeros();
    for i in 0..3 {
        let wi = w.fixed_columns::<3>(3 * i);
        out.fixed_columns_mut::<PER_LEG>(PER_LEG * i).copy_from(&(-(wi * leg_parameter_jacobian(g, c, i))));
        sum += wi;
    }
    // ∂F_i/∂p_T = −R for every leg: G_tool = −Σ_i W_i (−R).
    out.fixed_columns_mut::<3>(TOOL).copy_from(&(sum * c.pose.rotation()));
    Ok(out)
}

/// [J | G]: the sensitivities of the pose to every error source, from the
/// 6×3 ∂pose/∂q `j` and the error Jacobian `gm`.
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
    /// Per component, the statistical bound: [`STATISTICAL_COVERAGE`] σ,
    /// capped at the worst case (which no error exceeds; 3σ does when a
    /// few sources dominate: one uniform source has 3σ = √3 · its bound).
    pub fn statistical(&self) -> [f64; 6] {
        std::array::from_fn(|k| (STATISTICAL_COVERAGE * self.sigma[k]).min(self.worst[k]))
    }

    /// The per-cell summary.
    pub fn cell(&self) -> BudgetCell {
        BudgetCell {
            worst: self.worst,
            statistical: self.statistical(),
            dominant: self.dominant,
            synthesis: self.synthesis.map(|s| s.map(|i| (i.scale, i.binding))),
        }
    }
}

impl Budget {
    /// The budget at a pose with sensitivities `sj` = [J | G]
    /// ([`source_jacobian`]).
    pub fn at(&self, sj: &Matrix6x42) -> PoseBudget {
        let contributions = Matrix6x42::from_fn(|k, p| sj[(k, p)].abs() * self.tolerances[p]);
        let mut groups = [[0.0; 6]; GROUPS.len()];
        for p in 0..SOURCE_COUNT {
            let g = &mut groups[source_group(p)];
            for k in 0..6 {
                g[k] += contributions[(k, p)];
            }
        }
        let worst = std::array::from_fn(|k| contributions.row(k).sum());
        let sigma = std::array::from_fn(|k| contributions.row(k).norm() * UNIFORM_SIGMA_PER_TOLERANCE);
        let dominant = std::array::from_fn(|k| {
            let (mut best, mut at) = (0.0, None);
            for (g, v) in groups.iter().enumerate() {
                if v[k] > best {
                    (best, at) = (v[k], Some(g));
                }
            }
            at
        });
        let synthesis = self.synthesis.map(|s| {
            let (mut fixed, mut free, mut fixed2, mut free2) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
            for p in 0..SOURCE_COUNT {
                let (lin, sq) = if s.free[p] { (&mut free, &mut free2) } else { (&mut fixed, &mut fixed2) };
                for k in 0..6 {
                    let c = contributions[(k, p)];
                    lin[k] += c;
                    sq[k] += c * c;
                }
            }
            let worst = fit_scale(&fixed, &free, &s.spec, Stack::WorstCase);
            let statistical = fit_scale(&fixed2, &free2, &s.spec, Stack::Statistical);
            [worst, if statistical.scale < worst.scale { worst } else { statistical }]
        });
        PoseBudget { contributions, worst, sigma, groups, dominant, synthesis }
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
