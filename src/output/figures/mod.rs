//! The figures of each scenario kind, as specifications independent of the backend
//! ([`spec`]): which series (from the CSV columns named in `output::schema` and the summary's
//! metrics), their labels and units, the panels and the file names. Built from a run read back
//! by `output::run`; drawn by `output::render`.
//!
//! Angles are in degrees (the heading unwrapped), heights with up drawn up: depth axes plot −z
//! and label their ticks with z. Long series are thinned ([`samples`]).

mod flight;
mod samples;
mod spec;
mod transition;
mod underwater;

pub use samples::MAX_POINTS_PER_SERIES;
pub(crate) use spec::{Body, Colour, Figure, Panel, Series, Shading, Track3d, YAxis, colour};

use super::OutputError;
use super::run::{CaseColumns, CaseData, RunData, RunDataError};
use super::schema;
use samples::{negated, path, time_series};

/// Axis titles, with their units.
pub(crate) const TIME: &str = "time t (s)";
pub(crate) const NORTH: &str = "north x (m)";
pub(crate) const EAST: &str = "east y (m)";
pub(crate) const DEPTH: &str = "depth z (m, down)";
pub(crate) const ALTITUDE: &str = "altitude −z (m, up)";
/// The size of a one-panel figure, px.
const WIDE: (u32, u32) = (1200, 700);

/// The figures of `run`, in a fixed order (case by case, then figure by figure).
///
/// Fails with [`OutputError::Run`] when the run's kind has no figures or a case CSV lacks a
/// column its kind's figures need.
pub(crate) fn figures(run: &RunData) -> Result<Vec<Figure>, OutputError> {
    let mut out = Vec::new();
    match run.kind.as_str() {
        "turning_circle" => underwater::turning_circle(run, &mut out),
        "zigzag" => run
            .cases
            .iter()
            .for_each(|c| underwater::zigzag(c, &mut out)),
        "pitch" => run
            .cases
            .iter()
            .for_each(|c| underwater::pitch(c, &mut out)),
        "schedule" => run
            .cases
            .iter()
            .for_each(|c| underwater::schedule(c, &mut out)),
        "hover" | "flight" => {
            for c in &run.cases {
                flight::flight(c, &mut out)?;
            }
        }
        "transition" => run
            .cases
            .iter()
            .for_each(|c| transition::transition(c, &mut out)),
        other => {
            return Err(OutputError::Run {
                path: run.summary.clone(),
                action: "plot",
                source: RunDataError::UnknownKind {
                    kind: other.to_owned(),
                },
            });
        }
    }
    Ok(out)
}

/// A figure of stacked panels, 1200 px wide: 700 px tall for one panel, 340 px per panel
/// (and 60 for the title) for more.
fn panel_figure(stem: String, title: String, panels: Vec<Panel>) -> Figure {
    let height = if panels.len() == 1 {
        WIDE.1
    } else {
        60 + 340 * panels.len() as u32
    };
    Figure {
        stem,
        title,
        notes: Vec::new(),
        size: (WIDE.0, height),
        body: Body::Panels(panels),
    }
}

/// Tracks seen from above, north up: north x vs east y, both axes to the same scale, in a
/// near-square figure.
fn track_figure(stem: String, title: String, series: Vec<Series>) -> Figure {
    Figure {
        stem,
        title,
        notes: Vec::new(),
        size: (1000, 940),
        body: Body::Panels(vec![Panel::new(EAST, NORTH, series).equal()]),
    }
}

/// A panel over time of one measured series: `values` (one per time of `t`), labelled
/// `label`, on the y axis `y_desc`.
fn measured_panel(t: &[f64], y_desc: &str, label: &str, colour: Colour, values: &[f64]) -> Panel {
    Panel::new(
        TIME,
        y_desc,
        vec![Series::measured(
            label,
            colour,
            samples::time_series(t, |i| values[i]),
        )],
    )
    .over(t)
}

/// The path seen from the side, −z vs north x with both axes to the same scale, under the
/// vertical axis title `y_desc`.
fn xz_path_panel(case: &CaseData, y_desc: &str, colour_index: usize) -> Panel {
    let c = &case.columns;
    let height = negated(c.col(schema::Z_M));
    let series = Series::line(
        "path",
        colour(colour_index),
        path(c.col(schema::X_M), &height),
    );
    Panel::new(NORTH, y_desc, vec![series]).equal()
}

/// `<case>-path`: depth z (m, down) vs north x.
fn depth_path_figure(case: &CaseData) -> Figure {
    let panel = xz_path_panel(case, DEPTH, 0);
    panel_figure(
        format!("{}-path", case.name),
        format!("{}: path in the x-z plane", case.name),
        vec![panel.depth()],
    )
}

/// One line per actuator column against time, labelled `<name> <symbol>` (underscores as
/// spaces), coloured from the palette's `first` colour on.
fn actuator_lines(
    t: &[f64],
    columns: Vec<(String, &[f64])>,
    symbol: &str,
    first: usize,
) -> Vec<Series> {
    columns
        .into_iter()
        .enumerate()
        .map(|(k, (name, c))| {
            Series::measured(
                format!("{} {symbol}", pretty(&name)),
                colour(first + k),
                time_series(t, |i| c[i]),
            )
        })
        .collect()
}

/// The moving control surfaces' deflections δ (deg) against time, from the palette's second
/// colour on (the first is the angle they steer).
fn surface_lines(columns: &CaseColumns) -> Vec<Series> {
    actuator_lines(columns.t(), columns.active_surfaces(), "δ", 1)
}

fn pretty(name: &str) -> String {
    name.replace('_', " ")
}

/// The water surface z = 0 over `[x0, x1]`, drawn thin.
fn water_surface((x0, x1): (f64, f64)) -> Series {
    Series {
        width: 1,
        ..Series::line(
            "water surface z = 0",
            spec::SURFACE,
            vec![(x0, 0.0), (x1, 0.0)],
        )
    }
}

#[cfg(test)]
pub(crate) mod tests;
