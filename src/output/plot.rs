//! Figures of a finished run: PNG and SVG charts drawn from an output directory's
//! `summary.json` and case CSVs (`acutus plot DIR`, `acutus run --plot`).
//!
//! [`plot_dir`] reads the run back (`output::run`), builds the figures of its kind
//! (`output::figures`) and draws each as `DIR/plots/<case>-<figure>.png` and `.svg`
//! (`output::render`); the figures of a `turning_circle` that gather all cases are named after
//! the scenario instead (`<scenario>-tracks`). Each file is written under a temporary name and
//! renamed into place, as the other outputs are (see [`PendingFile`](super::PendingFile)), and
//! the set replaces `DIR/plots` as a whole ([`Staging`](super::Staging)).
//!
//! Every chart has a title naming the case, axis labels with units, a legend and a grid.
//! Angles are drawn in degrees (the heading unwrapped), heights with up drawn up: depth axes
//! plot −z and label their ticks with z, so they read "depth z (m, down)". Long series are
//! thinned to at most [`MAX_POINTS_PER_SERIES`] points, keeping each bucket's extremes so
//! peaks survive.

use super::OutputError;
use super::figures::figures;
use super::render::write_figure;
use super::replace::{DirKind, Staging};
use super::run::RunData;
use rayon::prelude::*;
use std::path::Path;

pub use super::figures::MAX_POINTS_PER_SERIES;
pub use super::render::WrittenFigure;

/// Draws the figures of the run whose output is in `dir` into `dir/plots` and returns the files
/// written, in a fixed order (case by case, then figure by figure). The figures are drawn into
/// `dir/.plots.staging-PID` and replace `dir/plots` as a whole once all are drawn (see
/// [`DirLock`](super::DirLock)); a `plots` holding other files than `*.png` and `*.svg` is
/// [`OutputError::Unreplaceable`]. The caller keeps other writers out of `dir` (the CLI holds
/// its [`DirLock`](super::DirLock)).
///
/// Fails with [`OutputError::Io`] naming the file when `dir/summary.json` or a case CSV cannot
/// be read or a figure cannot be written, with [`OutputError::Run`] when they read but lack a
/// key or column the figures need (or are not JSON or CSV), and with [`OutputError::Draw`]
/// when the plotting backend fails. Nothing is written unless the whole run reads.
pub fn plot_dir(dir: &Path) -> Result<Vec<WrittenFigure>, OutputError> {
    let run = RunData::load(dir)?;
    let figures = figures(&run)?;
    let plots = dir.join("plots");
    // The figures are drawn into DIR/.plots.staging-PID and swapped in as a set: DIR/plots
    // holds the old figures or the new ones, never a mix or a part.
    let staging = Staging::begin(&plots, &plots, DirKind::Plots)?;
    let mut written: Vec<WrittenFigure> = figures
        .par_iter()
        .map(|f| write_figure(staging.path(), f))
        .collect::<Result<_, _>>()?;
    staging.commit()?;
    let moved = |p: &Path| plots.join(p.file_name().expect("a figure file"));
    for w in &mut written {
        w.png = moved(&w.png);
        w.svg = moved(&w.svg);
    }
    Ok(written)
}
