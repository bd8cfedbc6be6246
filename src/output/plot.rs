//! Figures of a finished run: PNG and SVG charts drawn from an output directory's
//! `summary.json` and case CSVs (`acutus plot DIR`, `acutus run --plot`), over the whole run
//! or a [`TimeWindow`] of it (`--from`, `--to`).
//!
//! [`plot_dir`] reads the run back (`output::run`), builds the figures of its kind
//! (`output::figures`) and draws each as `DIR/plots/<case>-<figure>.png` and `.svg`
//! (`output::render`); the figures of a `turning_circle` that gather all cases are named after
//! the scenario instead (`<scenario>-tracks`). Each file is written under a temporary name and
//! renamed into place, as the other outputs are (see [`PendingFile`](super::PendingFile)), and
//! the set replaces `DIR/plots` as a whole ([`Staging`](super::Staging)).
//!
//! Every chart has a title naming the case, axis labels with units and a grid; a legend when
//! it has more than one entry. Angles are drawn in degrees (the heading unwrapped), heights
//! with up drawn up: depth axes plot −z and label their ticks with z, so they read "depth z
//! (m, down)". Tracks seen from above (north up) or from the side have equal axis scales. Long
//! series are thinned to at most [`MAX_POINTS_PER_SERIES`] points, keeping each bucket's
//! extremes so peaks survive.

use super::OutputError;
use super::figures::{Figure, figures};
use super::render::write_figure;
use super::replace::{DirKind, Staging};
use super::run::RunData;
use rayon::prelude::*;
use std::path::Path;

pub use super::figures::MAX_POINTS_PER_SERIES;
pub use super::render::WrittenFigure;

/// The time span the figures show, s: the rows with `from_s ≤ t ≤ to_s` (either end open when
/// `None`). Cases with no row inside are left out of the figures.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TimeWindow {
    /// `--from`: the first time shown, s.
    pub from_s: Option<f64>,
    /// `--to`: the last time shown, s.
    pub to_s: Option<f64>,
}

impl TimeWindow {
    /// Checks what can be checked without the run: each bound finite, `from_s < to_s`. Fails
    /// with [`OutputError::Window`] naming the flag and the value.
    pub fn check(&self) -> Result<(), OutputError> {
        let bad = |flag, constraint: &str, value| OutputError::Window {
            flag,
            constraint: constraint.to_owned(),
            value,
        };
        for (flag, v) in [("--from", self.from_s), ("--to", self.to_s)] {
            if let Some(v) = v.filter(|v| !v.is_finite()) {
                return Err(bad(flag, "a finite time in s", v));
            }
        }
        if let (Some(a), Some(b)) = (self.from_s, self.to_s)
            && a >= b
        {
            return Err(bad("--from", &format!("less than --to ({b} s)"), a));
        }
        Ok(())
    }

    /// The window as a closed interval inside the run's `t0..=t1`, after [`check`](Self::check)
    /// and a check that each given bound lies within the run.
    fn within(&self, (t0, t1): (f64, f64)) -> Result<(f64, f64), OutputError> {
        self.check()?;
        let inside = format!("within the run, {t0} to {t1} s");
        for (flag, v) in [("--from", self.from_s), ("--to", self.to_s)] {
            if let Some(v) = v.filter(|&v| v < t0 || v > t1) {
                return Err(OutputError::Window {
                    flag,
                    constraint: inside,
                    value: v,
                });
            }
        }
        Ok((self.from_s.unwrap_or(t0), self.to_s.unwrap_or(t1)))
    }

    fn is_whole(&self) -> bool {
        self.from_s.is_none() && self.to_s.is_none()
    }
}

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
    plot_dir_window(dir, &TimeWindow::default())
}

/// As [`plot_dir`], over the rows of `window` only; each figure's notes give the window.
/// Fails also with [`OutputError::Window`] when a bound is not finite, `from ≥ to`, a bound
/// lies outside the run's time span (all cases together), or no row lies inside; then
/// nothing is written.
pub fn plot_dir_window(dir: &Path, window: &TimeWindow) -> Result<Vec<WrittenFigure>, OutputError> {
    let figures = windowed_figures(dir, window)?;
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

/// The figures of the run in `dir` over `window`, each noting the window.
fn windowed_figures(dir: &Path, window: &TimeWindow) -> Result<Vec<Figure>, OutputError> {
    window.check()?;
    let mut run = RunData::load(dir)?;
    let span = run
        .cases
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            let t = c.columns.t();
            (a.min(t[0]), b.max(t[t.len() - 1]))
        });
    let (from, to) = window.within(span)?;
    if !window.is_whole() {
        for case in &mut run.cases {
            case.columns.retain_window((from, to));
        }
        run.cases.retain(|c| !c.columns.t().is_empty());
        if run.cases.is_empty() {
            return Err(OutputError::Window {
                flag: "--from",
                constraint: format!("a time with a sample between it and --to ({to} s)"),
                value: from,
            });
        }
    }
    let mut figures = figures(&run)?;
    if !window.is_whole() {
        for f in &mut figures {
            f.notes.push(format!(
                "t = {from} to {to} s of a run from {} to {} s",
                span.0, span.1
            ));
        }
    }
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::figures::tests::{Case, row, write_run};

    fn zigzag_dir() -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        let rows = (0..=1000)
            .map(|k| {
                let t = k as f64 * 0.1;
                let psi = 0.2 * (t / 3.0).sin();
                row(t, [t, psi, 5.0], [0.0, 0.0, psi], 0.0, &[psi * 50.0])
            })
            .collect();
        let case = Case {
            name: "zz",
            parameters: "{}",
            metrics: "{}",
            extra: &["rudder_deg"],
            rows,
        };
        write_run(dir.path(), "zigzag", &[case]);
        dir
    }

    fn window(from: Option<f64>, to: Option<f64>) -> TimeWindow {
        TimeWindow {
            from_s: from,
            to_s: to,
        }
    }

    #[test]
    fn a_window_keeps_only_its_samples_and_says_so() {
        let dir = zigzag_dir();
        let figs = windowed_figures(dir.path(), &window(Some(10.0), Some(20.0))).unwrap();
        let heading = figs.iter().find(|f| f.stem == "zz-heading").unwrap();
        let p = &heading.panels()[0];
        assert_eq!(p.x_range, Some((10.0, 20.0)));
        for s in &p.series {
            assert!(s.points.len() > 50, "{}", s.label);
            assert!(
                s.points.iter().all(|q| (10.0..=20.0).contains(&q.0)),
                "{}",
                s.label
            );
        }
        // The track holds the window's rows only: x = t here.
        let track = figs.iter().find(|f| f.stem == "zz-track").unwrap();
        let xs: Vec<f64> = track.panels()[0].series[0]
            .points
            .iter()
            .map(|q| q.1)
            .collect();
        assert!(xs.iter().all(|x| (10.0..=20.0).contains(x)), "{xs:?}");
        for f in &figs {
            assert!(
                f.notes
                    .iter()
                    .any(|n| n == "t = 10 to 20 s of a run from 0 to 100 s"),
                "{}: {:?}",
                f.stem,
                f.notes
            );
        }
        // One end open.
        let figs = windowed_figures(dir.path(), &window(Some(90.0), None)).unwrap();
        assert_eq!(figs[0].panels()[0].x_range, Some((90.0, 100.0)));
        let whole = windowed_figures(dir.path(), &TimeWindow::default()).unwrap();
        assert!(whole.iter().all(|f| f.notes.is_empty()));
    }

    #[test]
    fn a_bad_window_names_the_flag_and_the_value() {
        let dir = zigzag_dir();
        let cases = [
            (
                window(Some(20.0), Some(10.0)),
                "--from must be less than --to (10 s), got 20",
            ),
            (
                window(Some(5.0), Some(5.0)),
                "--from must be less than --to (5 s), got 5",
            ),
            (
                window(Some(f64::NAN), None),
                "--from must be a finite time in s, got NaN",
            ),
            (
                window(None, Some(f64::INFINITY)),
                "--to must be a finite time in s, got inf",
            ),
            (
                window(Some(-1.0), None),
                "--from must be within the run, 0 to 100 s, got -1",
            ),
            (
                window(None, Some(100.5)),
                "--to must be within the run, 0 to 100 s, got 100.5",
            ),
            (
                window(Some(10.01), Some(10.02)),
                "--from must be a time with a sample between it and --to (10.02 s), got 10.01",
            ),
        ];
        for (w, message) in cases {
            match windowed_figures(dir.path(), &w) {
                Err(e @ OutputError::Window { .. }) => assert_eq!(e.to_string(), message),
                Err(e) => panic!("{w:?}: {e}"),
                Ok(_) => panic!("{w:?}: accepted"),
            }
        }
    }
}
