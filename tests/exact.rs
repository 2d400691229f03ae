//! Exact pose errors (MODEL.md §13) against independent references: a
//! brute-force grid over the actuator box solved by `forward` (another
//! entry point than the exact check's warm-started solves), the linear
//! bound as the box shrinks, and Monte-Carlo statistics against the exact
//! distribution of the first-order error J·δq (no solver involved).

// Components k index several parallel arrays (grid, worst, linear) at once.
#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use psp3::model::{
    exact_worst, forward, linear_map, monte_carlo, solve_branch, Configuration, Distribution, Geometry, Matrix6x3,
    Mode, MonteCarloOptions, PoseSpec,
};

/// The exact error of δq at `c` through `forward`, started at c's pose.
fn brute(g: &Geometry, c: &Configuration, dq: &Vector3<f64>) -> [f64; 6] {
    let q = c.q + dq;
    let s = forward(g, [q.x, q.y, q.z], Some(c.pose)).unwrap();
    let (a, b) = (s.solved.config.pose.to_array(), c.pose.to_array());
    std::array::from_fn(|k| a[k] - b[k])
}

/// Max |error| per component over an n³ grid of the box, and over its 8
/// vertices alone.
fn grid_max(g: &Geometry, c: &Configuration, tol: &Vector3<f64>, n: usize) -> ([f64; 6], [f64; 6]) {
    let mut all = [0.0f64; 6];
    let mut corners = [0.0f64; 6];
    let t = |i: usize| -1.0 + 2.0 * i as f64 / (n - 1) as f64;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let dq = Vector3::new(t(i) * tol.x, t(j) * tol.y, t(k) * tol.z);
                let e = brute(g, c, &dq);
                let corner = [i, j, k].iter().all(|&m| m == 0 || m == n - 1);
                for m in 0..6 {
                    all[m] = all[m].max(e[m].abs());
                    if corner {
                        corners[m] = corners[m].max(e[m].abs());
                    }
                }
            }
        }
    }
    (all, corners)
}

fn solved(h: f64, mode: Mode, inputs: [f64; 3]) -> (Geometry, Configuration) {
    let g = Geometry::fum(h);
    let c = solve_branch(&g, mode, inputs, None).unwrap().solved.config;
    (g, c)
}

#[test]
fn the_exact_worst_case_matches_a_brute_force_grid() {
    let tol = Vector3::repeat(5e-3);
    for (h, mode, inputs, interior) in [
        // XYZ, h = 0, 0.5 mm from the centre (the mode's IKS): x's worst
        // case lies inside the box, about 5 % above every vertex.
        (0.0, Mode::XYZ, [0.0005, 0.0, 0.2], Some(0)),
        (0.08, Mode::XYZ, [0.01, 0.02, 0.2], None),
        (0.0, Mode::ZAB, [0.2, 0.0, 0.0], None),
        // XYZ, h = 0, on the line y = 0: x's worst case, at δq₁ = 0, has
        // the sign opposite to its best vertex's (a reviewer's case: a
        // search on the best vertex's side alone fell 0.8 % short).
        (0.0, Mode::XYZ, [0.03, 0.0, 0.2], None),
    ] {
        let (g, c) = solved(h, mode, inputs);
        let (grid, corners) = grid_max(&g, &c, &tol, 21);
        if let Some(k) = interior {
            assert!(grid[k] > 1.01 * corners[k], "{inputs:?}: the grid does not beat the vertices");
        }
        let w = exact_worst(&g, &c, &tol).unwrap();
        assert_eq!(w.failed_solves, 0);
        for k in 0..6 {
            // At least the grid's maximum, and not much more (the grid's
            // spacing is a tenth of the box).
            assert!(
                w.worst[k] >= grid[k] * (1.0 - 1e-9),
                "{inputs:?} component {k}: {} < grid {}",
                w.worst[k],
                grid[k]
            );
            assert!(
                w.worst[k] <= grid[k] * 1.01 + 1e-15,
                "{inputs:?} component {k}: {} ≫ grid {}",
                w.worst[k],
                grid[k]
            );
            // Attained where it says, by the independent solve.
            let at = w.worst_at[k];
            assert!(at.iter().zip(&tol).all(|(x, t)| x.abs() <= *t), "outside the box: {at}");
            let e = brute(&g, &c, &at)[k].abs();
            assert!(
                (e - w.worst[k]).abs() <= 1e-9 * w.worst[k] + 1e-15,
                "{inputs:?} component {k}: {e} vs {}",
                w.worst[k]
            );
        }
    }
}

#[test]
fn the_exact_to_linear_ratio_tends_to_one_as_the_box_shrinks() {
    for (h, mode, inputs) in [(0.08, Mode::XYZ, [0.0214, 0.037, 0.2]), (0.05, Mode::ZAB, [0.2, 0.3, -0.4])] {
        let (g, c) = solved(h, mode, inputs);
        let mut last = [f64::INFINITY; 6];
        for tol in [1e-3, 1e-4, 1e-5, 1e-6] {
            let w = exact_worst(&g, &c, &Vector3::repeat(tol)).unwrap();
            for k in 0..6 {
                let r = w.ratio[k].unwrap_or_else(|| panic!("{inputs:?}: no ratio for component {k}"));
                // A first-order bound is off by O(box): shrinking the box
                // tenfold shrinks |ratio − 1| about tenfold (a rounding
                // floor far below).
                let dev = (r - 1.0).abs();
                assert!(dev <= last[k] / 5.0 + 1e-7, "{inputs:?}, box {tol}, component {k}: |ratio − 1| = {dev}");
                last[k] = dev;
            }
        }
        assert!(last.iter().all(|&d| d < 1e-4), "{inputs:?}: at 1 µm {last:?}");
    }
}

/// P(S ≤ s) for S = Σ U_j, U_j uniform on [−a_j, a_j] (a_j ≥ 0):
/// inclusion–exclusion over the corners of the box of the U_j + a_j,
/// P(Σ V_j ≤ t) = Σ_{A ⊆ J} (−1)^|A| (t − Σ_{j∈A} w_j)₊ⁿ / (n! Π w_j).
/// Widths below 1e-9 of the largest are left out (the formula cancels
/// catastrophically for them; they move the CDF by less than 1e-9).
fn sum_of_uniforms_cdf(a: &[f64], s: f64) -> f64 {
    let big = a.iter().copied().fold(0.0, f64::max);
    let w: Vec<f64> = a.iter().filter(|&&x| x > 1e-9 * big).map(|x| 2.0 * x).collect();
    let n = w.len();
    let t = s + w.iter().sum::<f64>() / 2.0;
    let fact: f64 = (1..=n).map(|k| k as f64).product();
    let mut p = 0.0;
    for set in 0..(1usize << n) {
        let shift: f64 = (0..n).filter(|j| set >> j & 1 == 1).map(|j| w[j]).sum();
        let sign = if set.count_ones() % 2 == 0 { 1.0 } else { -1.0 };
        p += sign * (t - shift).max(0.0).powi(n as i32);
    }
    p / (fact * w.iter().product::<f64>())
}

/// erf by its Taylor series (|x| ≤ 6, enough terms for 1e-12).
fn erf(x: f64) -> f64 {
    let (mut term, mut sum) = (x, x);
    for n in 1..200 {
        term *= -x * x / n as f64;
        sum += term / (2 * n + 1) as f64;
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

const N: usize = 100_000;

/// The nearly linear case: a 0.1 µm box, where the exact error is J·δq to
/// about 1e-6 relative, far below the sampling error of N = 10⁵.
fn linear_case() -> (Geometry, Configuration, Matrix6x3, Vector3<f64>) {
    let (g, c) = solved(0.05, Mode::ZAB, [0.2, 0.1, -0.2]);
    let j = linear_map(&g, &c).unwrap();
    (g, c, j, Vector3::new(1e-7, 2e-7, 0.5e-7))
}

#[test]
fn uniform_monte_carlo_matches_the_sum_of_uniforms() {
    let (g, c, j, tol) = linear_case();
    // Spec: each component's reference 95 % quantile of |J_k δq|.
    let mut q95 = [0.0; 6];
    let cdf_abs = |k: usize, x: f64| {
        let a: Vec<f64> = (0..3).map(|m| j[(k, m)].abs() * tol[m]).collect();
        2.0 * sum_of_uniforms_cdf(&a, x) - 1.0
    };
    for k in 0..6 {
        let (mut lo, mut hi) = (0.0, (j.row(k).abs() * tol)[0]);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if cdf_abs(k, mid) < 0.95 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        q95[k] = hi;
    }
    let spec = PoseSpec::new(q95.map(Some)).unwrap();
    let opts = MonteCarloOptions { samples: N, seed: 42, distribution: Distribution::Uniform, bins: 41 };
    let mc = monte_carlo(&g, &c, &tol, Some(&spec), &opts);
    assert_eq!((mc.samples, mc.failed_solves, mc.sigma), (N, 0, None));
    for (k, s) in mc.components.iter().enumerate() {
        let var: f64 = (0..3).map(|m| (j[(k, m)] * tol[m]).powi(2) / 3.0).sum();
        let sigma = var.sqrt();
        assert!(s.mean.abs() < 5.0 * sigma / (N as f64).sqrt(), "component {k}: mean {} (σ {sigma})", s.mean);
        // The sample σ of a sum of uniforms (kurtosis below 3) has a
        // relative sd below √(2 / 4N) = 0.22 %: 5 of them.
        assert!((s.std / sigma - 1.0).abs() < 0.011, "component {k}: std {} vs {sigma}", s.std);
        // Each quantile where the reference CDF puts it, within 5 sd of an
        // empirical quantile in probability, √(p(1 − p)/N).
        for (p, q) in [0.95, 0.99, 0.999].into_iter().zip(s.quantiles) {
            let sd = (p * (1.0 - p) / N as f64).sqrt();
            let at = cdf_abs(k, q);
            assert!((at - p).abs() < 5.0 * sd + 1e-6, "component {k}: the {p} quantile {q} has CDF {at}");
        }
        let out = s.outside.unwrap();
        assert!((out - 0.05).abs() < 5.0 * (0.05 * 0.95 / N as f64).sqrt(), "component {k}: outside {out}");
        assert_eq!(s.histogram.counts.iter().sum::<u64>(), N as u64);
        assert_eq!(s.histogram.min, -s.histogram.max);
        assert!(s.quantiles[2] <= s.histogram.max);
    }
}

#[test]
fn normal_monte_carlo_matches_the_normal_image() {
    let (g, c, j, tol) = linear_case();
    let n = N / 4;
    let opts = MonteCarloOptions { samples: n, seed: 3, distribution: Distribution::Normal, bins: 11 };
    let mc = monte_carlo(&g, &c, &tol, None, &opts);
    let sig = tol / 3.0;
    assert_eq!(mc.sigma, Some(sig), "σ = e/3, stated");
    for (k, s) in mc.components.iter().enumerate() {
        let sigma: f64 = (0..3).map(|m| (j[(k, m)] * sig[m]).powi(2)).sum::<f64>().sqrt();
        assert!(s.mean.abs() < 5.0 * sigma / (n as f64).sqrt(), "component {k}: mean {}", s.mean);
        // Normal: the sample σ has relative sd 1/√(2n).
        assert!((s.std / sigma - 1.0).abs() < 5.0 / (2.0 * n as f64).sqrt(), "component {k}: {} vs {sigma}", s.std);
        for (p, q) in [0.95, 0.99].into_iter().zip(s.quantiles) {
            let at = erf(q / (sigma * std::f64::consts::SQRT_2));
            assert!((at - p).abs() < 5.0 * (p * (1.0 - p) / n as f64).sqrt(), "component {k}: {p}: {q} has CDF {at}");
        }
        assert!(s.outside.is_none());
    }
}

#[test]
fn a_seed_gives_the_same_numbers_and_another_seed_others() {
    let (g, c) = solved(0.0, Mode::XYZ, [0.01, -0.02, 0.2]);
    let tol = Vector3::repeat(1e-3);
    let run = |seed, distribution| {
        monte_carlo(&g, &c, &tol, None, &MonteCarloOptions { samples: 2000, seed, distribution, bins: 21 })
    };
    for d in [Distribution::Uniform, Distribution::Normal] {
        assert_eq!(run(9, d), run(9, d));
        assert_ne!(run(9, d).components[0].mean, run(10, d).components[0].mean);
    }
}
