//! The command-line interface: argument parsing (clap derive) and one function per subcommand.
//! `main.rs` only calls [`main_with_args`] and exits with its code.

mod animate;
mod check;
mod estimate;
mod linearize;
mod list;
mod plot;
mod progress;
mod trim;

pub use animate::AnimateArgs;
pub use estimate::{EstimateArgs, EstimateCommand, EstimateDampingArgs, EstimateHullArgs};
pub use linearize::{LinearizeArgs, MethodArg};
pub use plot::PlotArgs;
pub use trim::{TrimArgs, TrimPoint};

use crate::Error;
use crate::config::Overrides;
use crate::output::{DirKind, replace_dir};
use crate::scenario::{RunError, Scenario, run_outcome};
use clap::{Parser, Subcommand};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// acutus: simulate hybrid aerial-underwater robots (Fossen 6-DOF hull dynamics).
#[derive(Debug, Parser)]
#[command(name = "acutus", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario and write one CSV per case plus summary.json.
    ///
    /// The time series go to `DIR/<case>.csv` (first columns t_s, x_m, ..., zeta; see
    /// docs/output.md), the metrics to DIR/summary.json; files appear only when complete.
    /// With --plot, the figures of `acutus plot DIR` follow.
    #[command(
        after_help = "Examples:\n  acutus run data/scenarios/zigzag.toml\n  acutus run data/scenarios/water-to-air.toml --plot\n  acutus run data/scenarios/turning-circle.toml -o out/tc --quiet\n  acutus run data/scenarios/icinco2019/zigzag.toml --vehicle data/vehicles/acutus/vehicle.toml\n  acutus run data/scenarios/hover.toml --dt=0.001\n\nExit codes: 0 success, 1 simulation failed (diverged), 2 bad input or I/O."
    )]
    Run(RunArgs),
    /// Validate a vehicle or scenario file and print derived quantities (total M, W - B,
    /// centres, static trim, a dissipation check, surfaces and thrusters).
    #[command(
        after_help = "Examples:\n  acutus check data/vehicles/acutus/vehicle.toml\n  acutus check data/scenarios/water-to-air.toml"
    )]
    Check(CheckArgs),
    /// Estimate model parameters from data: `estimate damping CFD.csv` fits damping
    /// coefficients to a CFD table and writes a `[damping]` section; `estimate hull
    /// GEOMETRY.toml` estimates a hull's derivatives from its shape and fins and writes a
    /// `[hydrodynamic_derivatives]` section.
    ///
    /// The CFD table format is in docs/cfd-table.md, the geometry file in docs/estimate.md.
    #[command(
        after_help = "Examples:\n  acutus estimate damping data/vehicles/acutus/cfd/damping.csv -o damping.toml\n  acutus estimate hull data/geometry/remus100.toml -o hull.toml"
    )]
    Estimate(EstimateArgs),
    /// Draw the figures of a finished run: DIR/plots/CASE-FIGURE.png and .svg, from
    /// DIR/summary.json and the case CSVs.
    ///
    /// The figures depend on the scenario kind (zigzag: heading and rudder, track; turning
    /// circle: steady diameter, tracks; transition: inputs, altitude, path, states; ...); see
    /// docs/output.md. --from and --to draw a time window of the run only.
    #[command(
        after_help = "Examples:\n  acutus run data/scenarios/zigzag.toml && acutus plot out/zigzag\n  acutus plot out/zigzag --from 10 --to 20\n  acutus plot out/tc --quiet\n\nExit codes: 0 success, 2 missing or invalid summary.json or CSV, or I/O."
    )]
    Plot(PlotArgs),
    /// Animate one case of a finished run as a GIF: the vehicle's outline at its pose, the
    /// track so far and the water surface, with the time and the medium on each frame.
    ///
    /// At least 10 frames per simulated second; --speed X shows X simulated seconds per
    /// second (X <= 5). See docs/animation.md.
    #[command(
        after_help = "Examples:\n  acutus run data/scenarios/water-to-air.toml -o out/w2a && acutus animate out/w2a\n  acutus animate out/tc --case turning-circle-rudder-35deg --speed 5\n\nExit codes: 0 success, 2 missing or invalid run directory, unknown case, bad --speed, or I/O."
    )]
    Animate(AnimateArgs),
    /// Reproduce every figure of the paper (Fig. 6-10) on both vehicle configurations, with the
    /// figures, the CSVs and a Markdown report beside the paper's numbers (report.md).
    #[command(
        after_help = "Examples:\n  acutus reproduce -o out/reproduce\n  acutus reproduce --quiet"
    )]
    Reproduce(ReproduceArgs),
    /// Find a vehicle's steady cruise under water (or its hover in air): the velocities, roll,
    /// pitch and one deflection per surface kind (and the thrust, with --speed) where the
    /// derivative vanishes, by Levenberg-Marquardt. Prints the residual, the state and the
    /// controls, and the `[initial]` block of a scenario that starts from it
    /// (`[initial.trim]`, solved again when the scenario loads).
    #[command(
        after_help = "Examples:\n  acutus trim data/vehicles/acutus/vehicle.toml --thruster-v 12\n  acutus trim data/vehicles/acutus/vehicle.toml --speed 1.2 --depth-rate 0.1\n  acutus trim data/vehicles/remus100/vehicle.toml --speed 1.5 --turn-rate 5 --json\n  acutus trim data/vehicles/acutus/vehicle.toml --hover --altitude 2\n\nExit codes: 0 success, 1 no trim found (residual or a control at its limit), 2 bad input."
    )]
    Trim(TrimArgs),
    /// Linearise a vehicle about a trim (the same options as `acutus trim`): A and B by central
    /// differences with a step study, the modes (eigenvalues named by their dominant motion:
    /// surge, sway-yaw, heave-pitch, roll, actuator, neutral) with damping ratio and period or
    /// time constant, and the largest stable step of a method along them.
    #[command(
        after_help = "Examples:\n  acutus linearize data/vehicles/acutus/vehicle.toml --thruster-v 12\n  acutus linearize data/vehicles/acutus/vehicle.toml --speed 1.5 --turn-rate 10 --method bs3\n  acutus linearize data/vehicles/remus100/vehicle.toml --speed 1.5 --json\n  acutus linearize data/vehicles/acutus/vehicle.toml --hover --matrices\n\nExit codes: 0 success, 1 no trim found, 2 bad input."
    )]
    Linearize(LinearizeArgs),
    /// List the shipped vehicles and scenarios (from ./data, else the crate's data directory).
    #[command(after_help = "Example:\n  acutus list")]
    List(ListArgs),
}

/// The vehicle a scenario without a `vehicle` key uses: the corrected Acutus of the crate's
/// data directory. Resolved here and passed to the library as [`Overrides::default_vehicle`].
pub fn default_vehicle_path() -> PathBuf {
    list::crate_data_dir().join("vehicles/acutus/vehicle.toml")
}

/// The overrides of a scenario command: the given ones, and the default vehicle.
fn scenario_overrides(vehicle: Option<PathBuf>, dt_s: Option<f64>) -> Overrides {
    Overrides {
        vehicle,
        dt_s,
        default_vehicle: Some(default_vehicle_path()),
    }
}

/// Arguments of `acutus reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (default: out/reproduce), replaced as a whole when everything
    /// succeeded.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The data directory with the vehicles and scenarios (default: ./data if present, else
    /// the crate's).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Arguments of `acutus list`.
#[derive(Debug, clap::Args)]
pub struct ListArgs {
    /// The data directory to list (default: ./data if present, else the crate's).
    pub dir: Option<PathBuf>,
}

/// Arguments of `acutus run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory (default: `out/<scenario name>`), replaced as a whole when the run ends
    /// (docs/output.md); one holding files a run does not write is refused.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Use this vehicle file instead of the one the scenario names.
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Override the scenario's fixed step, s.
    #[arg(long, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
    /// After the run, draw its figures into DIR/plots (as `acutus plot DIR`).
    #[arg(long)]
    pub plot: bool,
    /// With --plot: draw from this time on, s (as `acutus plot --from`).
    #[arg(
        long,
        value_name = "SECONDS",
        requires = "plot",
        allow_negative_numbers = true
    )]
    pub from: Option<f64>,
    /// With --plot: draw up to this time, s (as `acutus plot --to`).
    #[arg(
        long,
        value_name = "SECONDS",
        requires = "plot",
        allow_negative_numbers = true
    )]
    pub to: Option<f64>,
}

/// Arguments of `acutus check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// A vehicle or scenario file (TOML); scenarios are recognised by their `kind` key.
    pub file: PathBuf,
}

/// Parses `args`, runs the command, prints any error chain to stderr and returns the exit
/// code: 0 success, 1 simulation failed, 2 bad input or I/O.
pub fn main_with_args<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    let mut out = std::io::stdout().lock();
    match run(cli, &mut out) {
        Ok(()) => 0,
        Err(CliError::BrokenPipe) => 0,
        Err(CliError::Acutus(e)) => report_error(&e, None),
        Err(CliError::Noted { error, note }) => report_error(&error, Some(&note)),
    }
}

/// Prints `error: E`, its causes and the note to stderr; returns E's exit code.
fn report_error(e: &Error, note: Option<&str>) -> u8 {
    let mut msg = format!("error: {e}");
    let mut src = std::error::Error::source(e);
    while let Some(s) = src {
        msg.push_str(&format!("\n  caused by: {s}"));
        src = s.source();
    }
    if let Some(note) = note {
        msg.push_str(&format!("\n  note: {note}"));
    }
    // A closed or full stderr must not turn the exit code into a panic's 101.
    let _ = writeln!(std::io::stderr(), "{msg}");
    e.exit_code()
}

/// Errors at the CLI level: the library's, or stdout closed by the reader (not an error).
#[derive(Debug)]
pub enum CliError {
    /// A library error.
    Acutus(Error),
    /// A library error, and a note on what was kept.
    Noted {
        /// The error.
        error: Box<Error>,
        /// Printed after it, as `note: ...`.
        note: String,
    },
    /// stdout was closed (for example piped into `head`).
    BrokenPipe,
}

impl From<Error> for CliError {
    fn from(e: Error) -> Self {
        CliError::Acutus(e)
    }
}

impl From<crate::config::ConfigError> for CliError {
    fn from(e: crate::config::ConfigError) -> Self {
        CliError::Acutus(e.into())
    }
}

impl From<crate::scenario::RunError> for CliError {
    fn from(e: crate::scenario::RunError) -> Self {
        CliError::Acutus(e.into())
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            CliError::BrokenPipe
        } else {
            CliError::Acutus(crate::output::OutputError::io("<stdout>", "write", e).into())
        }
    }
}

/// Runs a parsed command, writing human-readable output to `out`.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => run_scenario(a, out),
        Command::Check(a) => check::check(&a.file, &scenario_overrides(None, None), out),
        Command::Estimate(a) => estimate::estimate(a, out),
        Command::Plot(a) => plot::plot(a, out),
        Command::Animate(a) => animate::animate(a, out),
        Command::List(a) => list::list(a.dir, out),
        Command::Trim(a) => trim::trim(a, out),
        Command::Linearize(a) => linearize::linearize(a, out),
        Command::Reproduce(a) => {
            let data = a.data.unwrap_or_else(list::default_data_dir);
            let dir = a.output.unwrap_or_else(|| PathBuf::from("out/reproduce"));
            let report = crate::reproduce::reproduce(&data, &dir)?;
            if !a.quiet {
                writeln!(out, "wrote {}", report.display())?;
            }
            Ok(())
        }
    }
}

fn run_scenario(a: RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let window = crate::output::plot::TimeWindow {
        from_s: a.from,
        to_s: a.to,
    };
    // A window that cannot be right fails before the run, not after it.
    window.check().map_err(|e| CliError::Acutus(e.into()))?;
    let overrides = scenario_overrides(a.vehicle, a.dt);
    let scenario = Scenario::load(&a.scenario, &overrides)?;
    // A fixed step beyond what the method takes stably on the vehicle's stiffest mode is
    // allowed (the run may still pass), but never silent.
    if let crate::scenario::Integrator::Fixed(m) = scenario.settings().integrator()
        && let Some((line, true)) =
            check::stable_step(scenario.vehicle(), m, Some(scenario.settings().dt_s()))
    {
        eprintln!(
            "warning: {line}: the run may diverge; use a smaller --dt or integrator = \"dopri5\""
        );
    }
    let dir = a
        .output
        .unwrap_or_else(|| PathBuf::from("out").join(scenario.name()));
    let bar = progress::Bar::new(
        scenario.total_steps(),
        !a.quiet && std::io::stderr().is_terminal(),
    );
    // The run, and its figures with --plot, are drawn into a staging directory and replace DIR
    // as a whole (docs/output.md); a figure that fails leaves the run without plots/.
    let run = replace_dir(
        &dir,
        DirKind::Run,
        |staging| {
            let summary = scenario.run_in(staging, &|n| bar.advance(n))?;
            Ok((summary, a.plot.then(|| plot::draw(staging, &window))))
        },
        run_outcome,
    );
    bar.finish();
    let (summary, figures) = match run {
        Ok(r) => r,
        Err(e @ RunError::Sim(_)) => {
            let failed = dir.join(crate::output::FAILED_DIR);
            let note = if failed.is_dir() {
                format!(
                    "the previous result in {} is kept; this run's files are in {}",
                    dir.display(),
                    failed.display()
                )
            } else {
                format!("this run's files are in {}", dir.display())
            };
            return Err(CliError::Noted {
                error: Box::new(e.into()),
                note,
            });
        }
        Err(e) => return Err(e.into()),
    };
    if !a.quiet {
        let cases = summary["cases"].as_array().map_or(0, |c| c.len());
        writeln!(
            out,
            "{}: {} case(s), {}, vehicle {}",
            scenario.name(),
            cases,
            check::describe_integration(scenario.settings()),
            scenario.vehicle().name()
        )?;
        writeln!(out, "wrote {}", dir.display())?;
    }
    // Passing the depth rating is not a failure of the run, but it is never silent.
    for case in summary["cases"].as_array().into_iter().flatten() {
        let rating = &case["metrics"]["depth_rating"];
        if let Some(t) = rating["exceeded_at_s"].as_f64() {
            eprintln!(
                "warning: case {} passed the vehicle's depth rating of {} m at t = {t:.3} s{}",
                case["name"].as_str().unwrap_or("?"),
                rating["max_depth_m"],
                if rating["stopped"] == true {
                    " and stopped there (stop_at_max_depth)"
                } else {
                    ""
                }
            );
        }
    }
    if let Some(figures) = figures {
        let figures = figures?;
        if !a.quiet {
            plot::report(&dir, &figures, out)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}
