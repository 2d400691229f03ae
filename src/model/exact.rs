//! Exact (nonlinear) pose errors of actuator errors at a solved
//! configuration (MODEL.md §13): the worst case over an actuator error box
//! from its vertices and a local search, and a seeded Monte-Carlo.
//!
//! The exact error of δq at `c` is pose(q + δq) − pose(c), with pose(q + δq)
//! the forward kinematics on the same branch: the loop equations solved with
//! the actuators known, Newton warm-started from `c` ([`solve`]). Angles
//! are plain differences of the Euler angles, the quantities whose rates the
//! α, β, γ rows of [`pose_jacobian`] are. A solve that does not converge,
//! or ends outside |α|, |β|, |γ| < 90°, is a failed solve: the box leaves
//! the branch there. Failed solves are counted and reported, never dropped
//! silently.
//!
//! With part errors too (MODEL.md §12) the error of a source vector (δq,
//! δg) is pose on the machine built with δg added, actuators at q + δq,
//! minus pose(c): the 9×9 solve on that machine ([`exact_error`],
//! [`monte_carlo_sources`]).

use nalgebra::Vector3;

use super::closed_form::configuration;
use super::closure::{complement, Configuration};
use super::error::Error;
use super::fast::forward_near;
use super::geometry::Geometry;
use super::jacobian::{pose_jacobian, Jacobians, Matrix6x3};
use super::mode::Mode;
use super::parts::{Deviations, SourceVector, PARAMETER_COUNT};
use super::route::{route, Route};
use super::sensitivity::vertex;
use super::solver::solve;
use super::tolerance::{zonotope_extent, PoseSpec};

/// The forward kinematics near one configuration: pose errors of actuator
/// errors.
#[derive(Debug, Clone, Copy)]
struct Perturbed<'a> {
    g: &'a Geometry,
    c: Configuration,
    unknowns: [usize; 9],
    /// (z, α, β) of `c` when the closed forms hold ([`forward_near`]).
    closed: Option<Vector3<f64>>,
}

impl<'a> Perturbed<'a> {
    /// The exact errors at `c`, on the closed-form route where it holds
    /// (`fast = true` and the symmetric layout, [`route`]); else, and
    /// wherever that Newton gives up, by the 9×9 solve.
    fn new(g: &'a Geometry, c: &Configuration, fast: bool) -> Perturbed<'a> {
        let closed = (fast && route(g, Mode::ZAB) == Route::ClosedForm)
            .then(|| Vector3::new(c.pose.position.z, c.pose.alpha, c.pose.beta));
        Perturbed { g, c: *c, unknowns: complement([0, 1, 2]), closed }
    }

    /// pose(q + δq) − pose(c), `None` when the solve fails (module docs).
    fn error(&self, dq: &Vector3<f64>) -> Option<[f64; 6]> {
        self.error_with(dq, None)
    }

    /// pose(q + δq) on the machine built with `dg` more − pose(c) (`dg`
    /// `None` or zero: [`Perturbed::error`]).
    fn error_with(&self, dq: &Vector3<f64>, dg: Option<&Deviations>) -> Option<[f64; 6]> {
        let mut start = self.c;
        start.q += dq;
        let built = match dg.filter(|d| d.iter().any(|&x| x != 0.0)) {
            Some(d) => Some(self.g.built(&(self.g.deviations() + d)).ok()?),
            None => None,
        };
        let p = match built {
            Some(b) => solve(&b, &start, &self.unknowns).ok()?.config.pose,
            None => match self.closed.and_then(|near| forward_near(self.g, &start.q, &near)) {
                Some(x) => configuration(self.g, x.x, x.y, x.z).pose,
                None => solve(self.g, &start, &self.unknowns).ok()?.config.pose,
            },
        };
        let half = std::f64::consts::FRAC_PI_2;
        if !(p.alpha.abs() < half && p.beta.abs() < half && p.gamma.abs() < half) {
            return None;
        }
        let (now, at) = (p.to_array(), self.c.pose.to_array());
        Some(std::array::from_fn(|k| now[k] - at[k]))
    }
}

/// The 6×3 ∂pose/∂q at `c` (Euler-rate rows for the angles), the linear
/// map the exact errors are compared with.
///
/// # Errors
/// [`Error::Singular`] where JDJM or the Euler-rate matrix has no inverse.
pub fn linear_map(g: &Geometry, c: &Configuration) -> Result<Matrix6x3, Error> {
    let j = Jacobians::new(g, c);
    j.jdjm.as_ref().and_then(|jd| pose_jacobian(jd, c)).ok_or(Error::Singular {
        what: "∂pose/∂q (JDJM or the Euler-rate matrix)",
        det: 0.0,
        tolerance: 0.0,
    })
}

/// The exact worst pose error over an actuator error box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactWorst {
    /// Per pose component (x, y, z, α, β, γ), the largest exact |error|
    /// found, m or rad.
    pub worst: [f64; 6],
    /// The actuator error δq (m) that attains `worst[k]`.
    pub worst_at: [Vector3<f64>; 6],
    /// The first-order bound Σ_j |J_kj| e_j per component.
    pub linear: [f64; 6],
    /// worst / linear; `None` where the linear bound is 0 or below 10⁻⁹ of
    /// the exact error (a row that vanishes up to rounding).
    pub ratio: [Option<f64>; 6],
    /// Solves done.
    pub solves: usize,
    /// Solves that failed (module docs); their points are not candidates.
    pub failed_solves: usize,
}

/// Local search: steps shrink to this fraction of the box half-width.
const SEARCH_RESOLUTION: f64 = 1e-6;
/// Most solves of one local search (one component, one sign).
const SEARCH_SOLVES: usize = 600;

/// The exact worst error per pose component over the box |δq_j| ≤ e_j
/// (`tol`, m) at `c`: the 8 vertices, then per component two projected
/// compass searches (the worst case is not always a vertex), one for the
/// largest error started from that component's most positive point so far,
/// one for the most negative from its most negative: the worst |error|
/// may lie on either side, away from the best vertex. A compass search
/// tries ± a step along each actuator, clamped to the box, moves to any
/// point that increases the component's error on its side, and halves the
/// steps when none does, down to 10⁻⁶ of the box: a bounded method that
/// needs no gradient. Every solved point counts for every component.
///
/// # Errors
/// [`Error::Singular`] where the linear map is undefined ([`linear_map`]).
pub fn exact_worst(g: &Geometry, c: &Configuration, tol: &Vector3<f64>) -> Result<ExactWorst, Error> {
    let p = linear_map(g, c)?;
    let fk = Perturbed::new(g, c, true);
    let mut out = ExactWorst {
        worst: [0.0; 6],
        worst_at: [Vector3::zeros(); 6],
        linear: zonotope_extent(&p, tol),
        ratio: [None; 6],
        solves: 0,
        failed_solves: 0,
    };
    // Per component, the largest and the smallest signed error so far and
    // where: the worst |error| may be of either sign, so each is searched.
    let mut ends = [[(0.0, Vector3::zeros()); 2]; 6];
    let eval =
        |dq: &Vector3<f64>, out: &mut ExactWorst, ends: &mut [[(f64, Vector3<f64>); 2]; 6]| -> Option<[f64; 6]> {
            out.solves += 1;
            let e = fk.error(dq);
            match e {
                Some(e) => {
                    for k in 0..6 {
                        if e[k].abs() > out.worst[k] {
                            out.worst[k] = e[k].abs();
                            out.worst_at[k] = *dq;
                        }
                        for (end, sign) in ends[k].iter_mut().zip([1.0, -1.0]) {
                            if sign * e[k] > end.0 {
                                *end = (sign * e[k], *dq);
                            }
                        }
                    }
                }
                None => out.failed_solves += 1,
            }
            e
        };
    for v in 0..8 {
        eval(&vertex(v, tol), &mut out, &mut ends);
    }
    for k in 0..6 {
        for (side, sign) in [1.0, -1.0].into_iter().enumerate() {
            let (mut fx, mut x) = ends[k][side];
            if fx == 0.0 {
                continue;
            }
            let mut step = tol / 2.0;
            let mut used = 0;
            while step.x > SEARCH_RESOLUTION * tol.x && used < SEARCH_SOLVES {
                let mut moved = false;
                for j in 0..3 {
                    for dir in [1.0, -1.0] {
                        let mut y = x;
                        y[j] = (y[j] + dir * step[j]).clamp(-tol[j], tol[j]);
                        if y[j] == x[j] || used >= SEARCH_SOLVES {
                            continue;
                        }
                        used += 1;
                        if let Some(e) = eval(&y, &mut out, &mut ends) {
                            if sign * e[k] > fx {
                                (x, fx) = (y, sign * e[k]);
                                moved = true;
                            }
                        }
                    }
                }
                if !moved {
                    step /= 2.0;
                }
            }
        }
    }
    for k in 0..6 {
        let (w, l) = (out.worst[k], out.linear[k]);
        out.ratio[k] = first_order_ratio(w, l);
    }
    Ok(out)
}

/// exact / linear for an exact worst |error| `exact` and its first-order
/// bound `linear`; `None` where the bound is 0 or below 10⁻⁹ of the exact
/// error (a row that vanishes up to rounding: the ratio would measure the
/// rounding).
pub fn first_order_ratio(exact: f64, linear: f64) -> Option<f64> {
    (linear > 0.0 && linear >= 1e-9 * exact).then(|| exact / linear)
}

/// The exact pose error (x, y, z, α, β, γ; m, rad) at `c` of the source
/// errors `e` (3 actuators, then the 39 part parameters; module docs).
/// `None` when the solve fails (the errors leave the branch).
pub fn exact_error(g: &Geometry, c: &Configuration, e: &SourceVector) -> Option<[f64; 6]> {
    let (dq, dg) = split(e);
    Perturbed::new(g, c, true).error_with(&dq, Some(&dg))
}

/// Actuator and part errors of a source vector.
fn split(e: &SourceVector) -> (Vector3<f64>, Deviations) {
    (e.fixed_rows::<3>(0).into_owned(), e.fixed_rows::<PARAMETER_COUNT>(3).into_owned())
}

/// How Monte-Carlo actuator errors are drawn in the box |δq_j| ≤ e_j.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distribution {
    /// Independent, uniform in [−e_j, e_j].
    Uniform,
    /// Independent normals, mean 0, σ_j = e_j / 3 ([`NORMAL_SIGMAS_PER_TOLERANCE`]),
    /// not truncated: about 0.27 % of the draws per actuator fall outside
    /// the box.
    Normal,
}

/// The box half-width e_j in σ of [`Distribution::Normal`]: σ_j = e_j / 3.
pub const NORMAL_SIGMAS_PER_TOLERANCE: f64 = 3.0;

impl Distribution {
    /// Both, in the order the api lists them.
    pub const ALL: [Distribution; 2] = [Distribution::Uniform, Distribution::Normal];

    /// The JSON name: `uniform`, `normal`.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform",
            Distribution::Normal => "normal",
        }
    }

    /// σ per actuator for the box `tol` (`None` for the uniform one).
    pub fn sigma(self, tol: &Vector3<f64>) -> Option<Vector3<f64>> {
        (self == Distribution::Normal).then(|| tol / NORMAL_SIGMAS_PER_TOLERANCE)
    }
}

/// What a Monte-Carlo run draws and how it bins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarloOptions {
    /// Number of samples (≥ 1).
    pub samples: usize,
    /// Seed of the generator: the same seed gives the same samples on every
    /// platform.
    pub seed: u64,
    /// How δq is drawn.
    pub distribution: Distribution,
    /// Histogram bins (≥ 1).
    pub bins: usize,
}

/// Counts of the signed error in equal bins over [min, max].
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Lower end, −max |error| (0 when nothing moved).
    pub min: f64,
    /// Upper end, max |error|.
    pub max: f64,
    /// Counts per bin, from `min` up; the last bin includes `max`.
    pub counts: Vec<u64>,
}

/// Statistics of one pose component's exact error over the solved samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentStats {
    /// Mean signed error (NaN when no sample solved).
    pub mean: f64,
    /// Sample standard deviation (n − 1), 0 for one sample.
    pub std: f64,
    /// Quantiles of |error| at 95, 99, 99.9 %: the ⌈p n⌉-th smallest.
    pub quantiles: [f64; 3],
    /// Fraction of the solved samples with |error| > the spec's half-width
    /// (`None` where the component is not constrained or no spec is given).
    pub outside: Option<f64>,
    /// The signed error's histogram.
    pub histogram: Histogram,
}

/// A Monte-Carlo run at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// Samples drawn.
    pub samples: usize,
    /// Samples whose solve failed (module docs): not in the statistics.
    pub failed_solves: usize,
    /// σ per actuator of a normal draw (`None` for uniform).
    pub sigma: Option<Vector3<f64>>,
    /// Per pose component (x, y, z, α, β, γ).
    pub components: [ComponentStats; 6],
}

/// The quantiles [`ComponentStats::quantiles`] reports, in thousandths.
pub const QUANTILES_PER_MILLE: [usize; 3] = [950, 990, 999];

/// `samples` actuator errors drawn by `distribution` in the box `tol` (m)
/// from `seed`, each solved exactly at `c`; per pose component the
/// statistics of [`ComponentStats`], `outside` against `spec`.
pub fn monte_carlo(
    g: &Geometry,
    c: &Configuration,
    tol: &Vector3<f64>,
    spec: Option<&PoseSpec>,
    opts: &MonteCarloOptions,
) -> MonteCarlo {
    let mut sources = SourceVector::zeros();
    sources.fixed_rows_mut::<3>(0).copy_from(tol);
    monte_carlo_sources(g, c, &sources, spec, opts)
}

/// [`monte_carlo`] over every error source: `tol` holds the half-widths of
/// the 3 actuators and the 39 part parameters (m, rad); each sample draws
/// the actuators, then each part parameter whose half-width is not 0, by
/// `opts.distribution` (σ = half-width / 3 for the normal one), and solves
/// the built machine exactly ([`exact_error`]). Without part errors it
/// draws the same samples as [`monte_carlo`] does.
pub fn monte_carlo_sources(
    g: &Geometry,
    c: &Configuration,
    tol: &SourceVector,
    spec: Option<&PoseSpec>,
    opts: &MonteCarloOptions,
) -> MonteCarlo {
    let fk = Perturbed::new(g, c, true);
    let mut draw = Draw::new(opts.seed, opts.distribution);
    let mut errors: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(opts.samples));
    let mut failed = 0;
    for _ in 0..opts.samples {
        let (dq, dg) = split(&draw.next(tol));
        match fk.error_with(&dq, Some(&dg)) {
            Some(e) => {
                for k in 0..6 {
                    errors[k].push(e[k]);
                }
            }
            None => failed += 1,
        }
    }
    let limit = |k: usize| spec.and_then(|s| s.get(super::pose::PoseVar::ALL[k]));
    let components = std::array::from_fn(|k| stats(&mut errors[k], limit(k), opts.bins.max(1)));
    let sigma = opts.distribution.sigma(&tol.fixed_rows::<3>(0).into_owned());
    MonteCarlo { samples: opts.samples, failed_solves: failed, sigma, components }
}

/// The statistics of one component's signed errors (reordered in place).
fn stats(e: &mut [f64], limit: Option<f64>, bins: usize) -> ComponentStats {
    let n = e.len();
    let mean = e.iter().sum::<f64>() / n as f64;
    let var = if n > 1 { e.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64 } else { 0.0 };
    let big = e.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let mut counts = vec![0u64; bins];
    for x in e.iter() {
        let k = if big == 0.0 { bins / 2 } else { ((x + big) / (2.0 * big) * bins as f64) as usize };
        counts[k.min(bins - 1)] += 1;
    }
    let outside = limit.map(|t| e.iter().filter(|x| x.abs() > t).count() as f64 / n as f64);
    for x in e.iter_mut() {
        *x = x.abs();
    }
    e.sort_unstable_by(f64::total_cmp);
    let quantiles = QUANTILES_PER_MILLE.map(|p| if n == 0 { f64::NAN } else { e[(n * p).div_ceil(1000) - 1] });
    ComponentStats {
        mean,
        std: var.sqrt(),
        quantiles,
        outside: outside.filter(|_| n > 0),
        histogram: Histogram { min: -big, max: big, counts },
    }
}

/// The draws of a Monte-Carlo run: SplitMix64 (Steele, Lea & Flood 2014),
/// uniforms from its top 53 bits, normals by Marsaglia's polar method with
/// [`ln`] below. Only +, −, ×, ÷, √ and bit operations: IEEE-754 rounds
/// them the same everywhere, so a seed gives the same δq natively and in
/// wasm (the solves' sin and cos come from the platform's libm and may
/// differ in the last bit).
#[derive(Debug, Clone)]
struct Draw {
    state: u64,
    distribution: Distribution,
    spare: Option<f64>,
}

impl Draw {
    fn new(seed: u64, distribution: Distribution) -> Draw {
        Draw { state: seed, distribution, spare: None }
    }

    /// The next SplitMix64 output.
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1).
    fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }

    /// A standard normal (Marsaglia's polar method; the second of each pair
    /// is kept for the next call).
    fn normal(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        loop {
            let (u, v) = (self.symmetric(), self.symmetric());
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * ln(s) / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }

    /// One error per source in the box `tol`: every actuator, then the
    /// part parameters whose half-width is not 0 (the others stay 0).
    fn next(&mut self, tol: &SourceVector) -> SourceVector {
        SourceVector::from_fn(|p, _| match self.distribution {
            _ if p >= 3 && tol[p] == 0.0 => 0.0,
            Distribution::Uniform => tol[p] * self.symmetric(),
            Distribution::Normal => tol[p] / NORMAL_SIGMAS_PER_TOLERANCE * self.normal(),
        })
    }
}

/// ln x for a positive normal x, from the bits of x and +, −, ×, ÷ only
/// (`f64::ln` calls the platform's libm): x = 2^e m with m in [√½, √2],
/// ln m = 2 atanh s = 2 Σ s^(2k+1)/(2k+1) with s = (m − 1)/(m + 1),
/// |s| ≤ 0.172, summed by Horner to s^25 (the next term is below 10⁻²⁰).
/// Within a few ulp of the correctly rounded value.
fn ln(x: f64) -> f64 {
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m /= 2.0;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut p = 1.0 / 25.0;
    for k in (0..12).rev() {
        p = 1.0 / (2 * k + 1) as f64 + s2 * p;
    }
    2.0 * s * p + e as f64 * std::f64::consts::LN_2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_an_independent_implementation() {
        // Reference: SplitMix64 written out in Python (integers mod 2⁶⁴),
        // seed 1: the first three outputs; seed 0: 0xe220a8397b1dcdaf, the
        // first output of the published splitmix64.c.
        let mut d = Draw::new(1, Distribution::Uniform);
        let got = [d.next_u64(), d.next_u64(), d.next_u64()];
        assert_eq!(got, [10451216379200822465, 13757245211066428519, 17911839290282890590]);
        assert_eq!(Draw::new(0, Distribution::Uniform).next_u64(), 0xe220_a839_7b1d_cdaf);
    }

    /// The closed-form route (the 3×3 Newton of `forward_near`) and the
    /// 9×9 solve give the same exact errors.
    #[test]
    fn both_routes_agree() {
        use crate::model::{solve_branch, Mode};
        for (h, mode, x) in [
            (0.0, Mode::XYZ, [0.0005, 0.0, 0.2]),
            (0.08, Mode::XYZ, [0.0214, 0.037, 0.2]),
            (0.05, Mode::ZAB, [0.2, 0.3, -0.4]),
        ] {
            let g = Geometry::fum(h);
            let c = solve_branch(&g, mode, x, None).unwrap().solved.config;
            let (fast, generic) = (Perturbed::new(&g, &c, true), Perturbed::new(&g, &c, false));
            assert!(fast.closed.is_some() && generic.closed.is_none());
            let mut d = Draw::new(7, Distribution::Uniform);
            let mut tol = SourceVector::zeros();
            tol.fixed_rows_mut::<3>(0).fill(5e-3);
            for _ in 0..200 {
                let dq = d.next(&tol).fixed_rows::<3>(0).into_owned();
                let (a, b) = (fast.error(&dq).unwrap(), generic.error(&dq).unwrap());
                for k in 0..6 {
                    assert!(
                        (a[k] - b[k]).abs() < 1e-12,
                        "h = {h}, {x:?}, δq = {dq}: component {k}: {} vs {}",
                        a[k],
                        b[k]
                    );
                }
            }
        }
    }

    #[test]
    fn statistics_by_hand() {
        // 1..=10 and their negatives: mean 0; |e| sorted 1,1,2,2,…,10,10;
        // the 95 % quantile is the ⌈19⌉-th = 10, the 99 % one the ⌈19.8⌉ =
        // 20th = 10. Sample variance Σ 2k² / 19 = 770 / 19. Half-width 4.5:
        // 12 of 20 outside. Histogram of 4 bins over [−10, 10].
        let mut e: Vec<f64> = (1..=10).flat_map(|k| [k as f64, -(k as f64)]).collect();
        let s = stats(&mut e, Some(4.5), 4);
        assert_eq!(s.mean, 0.0);
        assert!((s.std - (770.0f64 / 19.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.quantiles, [10.0, 10.0, 10.0]);
        assert_eq!(s.outside, Some(0.6));
        assert_eq!((s.histogram.min, s.histogram.max), (-10.0, 10.0));
        // Bins [−10, −5), [−5, 0), [0, 5), [5, 10]: −10…−6 | −5…−1 | 1…4 | 5…10.
        assert_eq!(s.histogram.counts, [5, 5, 4, 6]);
        let mut none: Vec<f64> = Vec::new();
        let s = stats(&mut none, Some(1.0), 3);
        assert!(s.mean.is_nan() && s.quantiles[0].is_nan() && s.outside.is_none());
        assert_eq!(s.histogram.counts, [0, 0, 0]);
    }

    #[test]
    fn ln_is_within_a_few_ulp_of_std() {
        let mut x: f64 = 1e-300;
        while x < 1e300 {
            for y in [x, x * 1.37, x * 0.71, x * 1.999, 1.0 + x.min(0.5)] {
                let (a, b) = (ln(y), y.ln());
                assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300), "ln {y}: {a} vs {b}");
            }
            x *= 3.3;
        }
        assert_eq!(ln(1.0), 0.0);
    }
}
