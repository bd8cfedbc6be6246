//! `acutus animate DIR`: an animated GIF of one case of a finished run (see
//! [`crate::output::animate`]).

use super::CliError;
use crate::config::VehicleConfig;
use crate::output::animate::{AnimateOptions, OutlineSource, animate_dir};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `acutus animate`.
#[derive(Debug, clap::Args)]
pub struct AnimateArgs {
    /// Output directory of `acutus run` (holding summary.json and the case CSVs).
    pub dir: PathBuf,
    /// The case to draw (default: the run's first case).
    #[arg(long, value_name = "NAME")]
    pub case: Option<String>,
    /// Simulated seconds per second shown, in (0, 5]; 1 is real time.
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub speed: f64,
    /// The GIF to write (default: DIR/animation.gif, or DIR/animation-CASE.gif when the run
    /// has several cases or --case is given).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Draw this vehicle file (default: the one summary.json names, else a generic hull).
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

pub(super) fn animate(a: AnimateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let vehicle = match &a.vehicle {
        Some(path) => Some(VehicleConfig::load(path)?.0),
        None => None,
    };
    let opts = AnimateOptions {
        case: a.case,
        speed: a.speed,
        output: a.output,
        vehicle,
    };
    let done = animate_dir(&a.dir, &opts).map_err(|e| CliError::Acutus(e.into()))?;
    if !a.quiet {
        let outline = match &done.outline {
            OutlineSource::Given => format!("{}", a.vehicle.unwrap_or_default().display()),
            OutlineSource::File(p) => format!("{}", p.display()),
            OutlineSource::Generic => "a generic hull (no readable vehicle file)".to_owned(),
        };
        writeln!(
            out,
            "wrote {} ({}: {} frames, {:.1} per simulated s, {} cs each; vehicle from {})",
            done.path.display(),
            done.case,
            done.frames,
            done.timing.frames_per_sim_s,
            done.timing.delay_cs,
            outline
        )?;
    }
    Ok(())
}
