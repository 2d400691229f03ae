//! The `psp3` command line: a JSON request (file argument or stdin) in, the
//! JSON response on stdout. A bad request prints `{"error": {"field", "message"}}`
//! and exits with status 1; bad command-line usage exits with status 2.

use std::io::{Read, Write};
use std::process::ExitCode;

use psp3::api::{AnalysisResult, BudgetResult, Response};

const USAGE: &str = "usage: psp3 [--pretty | --table] [REQUEST.json | -]\n\
  Reads a JSON request (see README.md, \"API\") from the file or stdin and\n\
  prints the JSON response. --pretty indents it; --table prints a human\n\
  summary of an analysis (mm, degrees) or a budget (µm, arc-seconds)\n\
  instead.";

enum Format {
    Compact,
    Pretty,
    Table,
}

fn main() -> ExitCode {
    let mut format = Format::Compact;
    let mut path = None;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--pretty" => format = Format::Pretty,
            "--table" => format = Format::Table,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            s if s.starts_with("--") => {
                eprintln!("psp3: unknown option {s}\n{USAGE}");
                return ExitCode::from(2);
            }
            s => {
                if path.replace(s.to_string()).is_some() {
                    eprintln!("psp3: give at most one request file\n{USAGE}");
                    return ExitCode::from(2);
                }
            }
        }
    }
    let text = match read(path.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            emit(&psp3::ApiError::new("request", e).to_json());
            return ExitCode::FAILURE;
        }
    };
    match psp3::run_json(&text) {
        Ok(json) => {
            let out = match format {
                Format::Compact => json,
                Format::Pretty => match serde_json::from_str::<serde_json::Value>(&json) {
                    Ok(v) => serde_json::to_string_pretty(&v).unwrap_or(json),
                    Err(_) => json,
                },
                Format::Table => match serde_json::from_str::<Response>(&json) {
                    Ok(Response::Analysis(a)) => table(&a),
                    Ok(Response::Budget(b)) => budget_table(&b),
                    _ => json,
                },
            };
            emit(&out);
            ExitCode::SUCCESS
        }
        Err(e) => {
            emit(&e.to_json());
            ExitCode::FAILURE
        }
    }
}

/// Writes `text` and a newline to stdout; a closed pipe (`psp3 … | head`)
/// is not an error worth a panic.
fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ =
        out.write_all(text.as_bytes()).and_then(|()| if text.ends_with('\n') { Ok(()) } else { out.write_all(b"\n") });
}

fn read(path: Option<&str>) -> Result<String, String> {
    match path {
        None | Some("-") => {
            let mut s = String::new();
            std::io::stdin().read_to_string(&mut s).map_err(|e| format!("cannot read stdin: {e}"))?;
            Ok(s)
        }
        Some(p) => std::fs::read_to_string(p).map_err(|e| format!("cannot read {p}: {e}")),
    }
}

/// A human summary of an analysis: lengths in mm, angles in degrees, the
/// inverse errors in µm (the units module's defaults for coordinates and
/// for small errors), the error volume in SI with its unit.
fn table(a: &AnalysisResult) -> String {
    use psp3::api::units::Quantity;
    use std::fmt::Write;
    let mut s = String::new();
    let (mm, deg, um) =
        (Quantity::Length.default_unit(), Quantity::Angle.default_unit(), Quantity::Length.small_unit());
    let c = &a.solutions[a.chosen];
    let p = &c.pose;
    let _ = writeln!(s, "mode {:?}  branch {}  ({} solution(s) found)", a.mode, c.branch, a.solutions.len());
    let (l, d) = (|x: f64| x * mm.factor, |x: f64| x * deg.factor);
    let (lu, du) = (mm.name, deg.name);
    let _ = writeln!(
        s,
        "pose   x {:9.4} {lu}  y {:9.4} {lu}  z {:9.4} {lu}  α {:8.4}{du}  β {:8.4}{du}  γ {:8.4}{du}",
        l(p.x),
        l(p.y),
        l(p.z),
        d(p.alpha),
        d(p.beta),
        d(p.gamma)
    );
    let _ = writeln!(s, "q      {:9.4} {:9.4} {:9.4} {lu}", l(c.q[0]), l(c.q[1]), l(c.q[2]));
    let _ = writeln!(s, "b      {:9.4} {:9.4} {:9.4} {lu}", l(c.b[0]), l(c.b[1]), l(c.b[2]));
    let _ = writeln!(s, "loop residual {:.2e} m; in workspace: {}", c.residual, c.in_workspace);
    for v in &c.violations {
        let _ = writeln!(s, "  violates {} on leg {}: {:.6}", v.limit, v.leg, v.value);
    }
    let g = &a.singularity;
    let _ = writeln!(
        s,
        "det Jac {:.4}  det JFIJM {:.4}  det mode {:.4}  rank JMS {}  rank Jc {}{}",
        g.det_jac,
        g.det_jfijm,
        g.det_mode,
        g.rank_jms,
        g.rank_jc,
        if g.near_singular { "  NEAR SINGULAR" } else { "" }
    );
    let vars = a.mode.clone().map(|n| psp3::model::PoseVar::from_name(&n));
    let unit = |k: usize| if vars[k].is_some_and(|v| v.is_angle()) { deg } else { mm };
    if let Some(e) = &a.sensitivity.direct {
        let _ = write!(s, "direct (δq = {:?} {lu}): max error", e.actuator_tolerance.map(l));
        for k in 0..3 {
            let u = unit(k);
            let _ = write!(s, "  {} {:.4} {}", a.mode[k], e.max_error[k] * u.factor, u.name);
        }
        // The volume's unit: the product of the mode's inputs' SI units.
        let mode = match vars {
            [Some(x), Some(y), Some(z)] => psp3::model::Mode::new([x, y, z]).ok(),
            _ => None,
        };
        let unit = mode.map(psp3::api::units::input_product_unit).unwrap_or_default();
        let _ = writeln!(s, "; volume {:.4e} {unit}", e.volume);
    }
    let inv = &a.sensitivity.inverse;
    match &inv.max_actuator_error {
        Some(m) => {
            let f = um.factor;
            let _ =
                writeln!(s, "inverse: max actuator error {:.4} {:.4} {:.4} {}", m[0] * f, m[1] * f, m[2] * f, um.name);
        }
        None => {
            let _ = writeln!(s, "inverse: unbounded (inverse-kinematics singularity of the mode)");
        }
    }
    s
}

/// A human summary of a budget: per pose component the worst-case and
/// statistical error and the five largest groups, in µm and arc-seconds,
/// then the synthesis.
fn budget_table(b: &BudgetResult) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    use psp3::api::units::Quantity;
    let _ = writeln!(s, "mode {:?}  branch {}  inputs {:?}", b.mode, b.branch, b.inputs);
    for c in &b.components {
        let small = if c.unit == Quantity::Angle.si() { Quantity::Angle } else { Quantity::Length }.small_unit();
        let (f, u) = (small.factor, small.name);
        let spec = c.spec.map(|t| format!("  spec ±{:.3} {u}", t * f)).unwrap_or_default();
        let _ =
            writeln!(s, "{:<6} worst {:9.3} {u}  statistical {:9.3} {u}{spec}", c.name, c.worst * f, c.statistical * f);
        for r in c.ranking.iter().take(5) {
            let _ = writeln!(s, "         {:<40} {:9.3} {u}  {:5.1} %", r.label, r.contribution * f, r.share * 100.0);
        }
    }
    if let Some(syn) = &b.synthesis {
        for (what, x) in [("worst case", &syn.worst_case), ("statistical", &syn.statistical)] {
            let scale = x.scale.map_or("unbounded".to_owned(), |v| format!("{v:.4}"));
            let _ =
                writeln!(s, "synthesis ({what}): scale {scale} of the free {:?}, binding {:?}", syn.free, x.binding);
        }
    }
    s
}
