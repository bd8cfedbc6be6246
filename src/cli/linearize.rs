//! `acutus linearize`: A and B about a trim ([`crate::analysis::linearize`]), the modes with
//! their motion, damping and period or time constant, the largest stable step of a method,
//! and the step study of the central differences; as a table or as JSON.

use super::CliError;
use super::trim::{TrimPoint, describe, print_json, solve};
use crate::analysis::{self, Linearization, Mode};
use crate::integrator::Method;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `acutus linearize`.
#[derive(Debug, clap::Args)]
pub struct LinearizeArgs {
    /// The trim to linearise about.
    #[command(flatten)]
    pub point: TrimPoint,
    /// The method whose largest stable step is reported (default rk4).
    #[arg(long, value_enum, default_value_t = MethodArg::Rk4)]
    pub method: MethodArg,
    /// Print A and B as well as the modes.
    #[arg(long)]
    pub matrices: bool,
    /// Print everything as JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// An explicit method on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum MethodArg {
    /// Forward Euler.
    Euler,
    /// Heun.
    Heun,
    /// Bogacki-Shampine 3.
    Bs3,
    /// Classic Runge-Kutta 4.
    Rk4,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Euler => Method::Euler,
            MethodArg::Heun => Method::Heun,
            MethodArg::Bs3 => Method::Bs3,
            MethodArg::Rk4 => Method::Rk4,
        }
    }
}

/// The relative steps of the step study (`analysis::linear::step_study`).
const STUDY_STEPS: [f64; 5] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7];

pub(super) fn linearize(a: LinearizeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (vehicle, trim, heading) = solve(&a.point)?;
    let method: Method = a.method.into();
    let lin = analysis::linearize(&vehicle, &trim);
    let modes = analysis::modes(&lin, &method.tableau());
    let limit = analysis::step_limit(&modes);
    let study = analysis::linear::step_study(&vehicle, &trim, &STUDY_STEPS);
    if a.json {
        let v = json!({
            "vehicle": vehicle.name(),
            "trim": trim.to_json(),
            "states": lin.states,
            "inputs": lin.inputs,
            "a": rows(&lin.a),
            "b": rows(&lin.b),
            "modes": modes.iter().map(mode_json).collect::<Vec<Value>>(),
            "method": method.to_string(),
            "largest_stable_step_s": limit.map(|(h, _)| h),
            "limiting_mode": limit.map(|(_, m)| mode_json(m)),
            "step_study": {
                "relative_steps": STUDY_STEPS,
                "max_change": study,
            },
        });
        return print_json(&v, out);
    }
    describe(&vehicle, &trim, &heading, out)?;
    writeln!(out, "\nmodes (fastest first; pairs once):")?;
    writeln!(
        out,
        "  {:>24}  {:<12} {:>8} {:>10} {:>10} {:>10}",
        "eigenvalue, 1/s",
        "motion",
        "zeta",
        "period s",
        "tau s",
        format!("{method} h s")
    )?;
    for m in &modes {
        let lambda = eigenvalue(m);
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
        writeln!(
            out,
            "  {lambda:>24}  {:<12} {:>8} {:>10} {:>10} {:>10}",
            m.motion,
            opt(m.damping_ratio),
            opt(m.period_s),
            opt(m.time_constant_s),
            opt(m.largest_stable_step_s)
        )?;
    }
    match limit {
        Some((h, m)) => writeln!(
            out,
            "largest stable {method} step: {h:.4} s (the {} mode, λ = {} /s)",
            m.motion,
            eigenvalue(m)
        )?,
        None => writeln!(out, "largest stable {method} step: none (no mode decays)")?,
    }
    let study: Vec<String> = study.iter().map(|d| format!("{d:.1e}")).collect();
    writeln!(
        out,
        "step study: max |A(h) - A(h/10)| for h = 1e-3 .. 1e-6 (relative): {} (A's entries up to \
         {:.3})",
        study.join(", "),
        lin.a.amax()
    )?;
    if a.matrices {
        write_matrix(out, "A", &lin, &lin.a, &lin.states)?;
        write_matrix(out, "B", &lin, &lin.b, &lin.inputs)?;
    }
    Ok(())
}

/// λ as `σ` or `σ ± ωi`.
fn eigenvalue(m: &Mode) -> String {
    let l = m.eigenvalue;
    if m.oscillatory {
        format!("{:.4} ± {:.4}i", l.re, l.im)
    } else {
        format!("{:.4}", l.re)
    }
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

fn mode_json(m: &Mode) -> Value {
    json!({
        "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
        "motion": m.motion,
        "oscillatory": m.oscillatory,
        "damping_ratio": m.damping_ratio,
        "period_s": m.period_s,
        "time_constant_s": m.time_constant_s,
        "largest_stable_step_s": m.largest_stable_step_s,
    })
}

fn write_matrix(
    out: &mut dyn Write,
    name: &str,
    lin: &Linearization,
    m: &nalgebra::DMatrix<f64>,
    columns: &[String],
) -> Result<(), CliError> {
    writeln!(out, "\n{name} (rows: d/dt of {}):", lin.states.join(", "))?;
    writeln!(out, "  columns: {}", columns.join(", "))?;
    for (i, row) in rows(m).iter().enumerate() {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>11.4e}")).collect();
        writeln!(out, "  {:<18} {}", lin.states[i], cells.join(" "))?;
    }
    Ok(())
}
