//! `acutus plot DIR`: the figures of a finished run, drawn from its summary.json and CSVs.

use super::CliError;
use crate::output::DirLock;
use crate::output::plot::{TimeWindow, WrittenFigure, plot_dir_window};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `acutus plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// Output directory of `acutus run` (holding summary.json and the case CSVs).
    pub dir: PathBuf,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
    /// Draw from this time on, s (within the run, less than --to).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Draw up to this time, s (within the run).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub to: Option<f64>,
}

pub(super) fn plot(a: PlotArgs, out: &mut dyn Write) -> Result<(), CliError> {
    // Under the run directory's lock, so that no run swaps it while its figures are drawn (a
    // missing DIR is left to plot_dir's message, and is not created).
    let _lock = if a.dir.is_dir() {
        Some(DirLock::acquire(&a.dir).map_err(|e| CliError::Acutus(e.into()))?)
    } else {
        None
    };
    let window = TimeWindow {
        from_s: a.from,
        to_s: a.to,
    };
    let figures = draw(&a.dir, &window)?;
    if !a.quiet {
        report(&a.dir, &figures, out)?;
    }
    Ok(())
}

/// Draws the figures of the run in `dir` into `dir/plots`, over `window`.
pub(super) fn draw(dir: &Path, window: &TimeWindow) -> Result<Vec<WrittenFigure>, CliError> {
    plot_dir_window(dir, window).map_err(|e| CliError::Acutus(e.into()))
}

/// The one line printed after plotting.
pub(super) fn report(
    dir: &Path,
    figures: &[WrittenFigure],
    out: &mut dyn Write,
) -> std::io::Result<()> {
    writeln!(
        out,
        "wrote {} figure(s) as PNG and SVG to {}",
        figures.len(),
        dir.join("plots").display()
    )
}
