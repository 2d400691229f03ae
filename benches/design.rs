//! Design-chart throughput (issue 13): a 21 × 21 chart over a ∈ [0.15,
//! 0.25] m and h ∈ [0, 0.1] m of 101 × 101-cell sweeps at z = 0.2 m (about
//! 4.5 M cells), Zαβ and XYZ, on 1 and 2 threads, through the JSON api as
//! the CLI runs it. Run with `cargo bench --bench design`; results are
//! recorded in BENCHMARKS.md, never asserted. `cargo bench --bench design
//! -- XYZ` runs only the lines whose name contains `XYZ`.

use std::time::Instant;

/// The chart request: mode `mode`, the region ±`half` on both swept
/// inputs, on `threads` threads.
fn request(mode: &str, half: f64, threads: usize) -> String {
    format!(
        r#"{{"task": {{"design": {{"threads": {threads},
            "u": {{"parameter": "a", "min": 0.15, "max": 0.25, "count": 21}},
            "v": {{"parameter": "h", "min": 0.0, "max": 0.1, "count": 21}},
            "sweep": {{"mode": {mode}, "fixedValue": 0.2,
                       "u": {{"min": -{half}, "max": {half}, "count": 101}},
                       "v": {{"min": -{half}, "max": {half}, "count": 101}}}}}}}}}}"#
    )
}

fn main() {
    let only = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let cases = [
        ("Zαβ, α, β ∈ [−30°, 30°]", r#"["z", "alpha", "beta"]"#, 30f64.to_radians()),
        ("XYZ, x, y ∈ [−60, 60] mm", r#"["x", "y", "z"]"#, 0.06),
    ];
    println!("design chart 21 × 21 designs of 101 × 101 cells, best of 3 runs");
    for (name, mode, half) in cases {
        for threads in [1, 2] {
            let line = format!("{name}, {threads} thread(s)");
            if only.as_ref().is_some_and(|f| !line.contains(f.as_str())) {
                continue;
            }
            let req = request(mode, half, threads);
            let best = (0..3)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(psp3::run_json(&req).expect("the chart"));
                    t.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min);
            println!("{line}: {:.2} s ({:.2} M cells/s)", best, 21.0 * 21.0 * 101.0 * 101.0 / best / 1e6);
        }
    }
}
