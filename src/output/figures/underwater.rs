//! The figures of the underwater manoeuvres: `zigzag` (heading and rudder, track from above,
//! track in 3-D as the paper's Fig. 6b), `turning_circle` (diameters, tracks from above, the
//! descent against time and the first two turns in 3-D, all cases in one figure each), `pitch`
//! (pitch and flaps, path from the side, the sideways drift, heading and roll) and `schedule`
//! (path, depth).

use super::samples::{degrees, path, path_indices, time_series, unwrapped_degrees};
use super::{
    Body, DEPTH, EAST, Figure, NORTH, Panel, Series, TIME, Track3d, colour, depth_path_figure,
    measured_panel, panel_figure, surface_lines, track_figure,
};
use crate::output::run::{CaseData, RunData};
use crate::output::schema;
use serde_json::Value;

/// The turns a 3-D figure of a turning circle shows of each case: more fill the cylinder.
const TURNS_IN_3D: f64 = 2.0;

/// `<case>-heading` (heading ψ and the moving surfaces δ vs time), `<case>-track` and
/// `<case>-3d`.
pub(super) fn zigzag(case: &CaseData, out: &mut Vec<Figure>) {
    let c = &case.columns;
    let t = c.t();
    let heading = unwrapped_degrees(c.col(schema::PSI_RAD));
    let mut series = vec![Series::line(
        "heading ψ",
        colour(0),
        time_series(t, |i| heading[i]),
    )];
    series.extend(surface_lines(c));
    out.push(panel_figure(
        format!("{}-heading", case.name),
        format!("{}: heading and rudder", case.name),
        vec![Panel::new(TIME, "heading ψ, deflection δ (deg)", series).over(t)],
    ));
    out.push(track_figure(
        format!("{}-track", case.name),
        format!("{}: track seen from above", case.name),
        vec![Series::line(
            "track",
            colour(0),
            path(c.col(schema::Y_M), c.col(schema::X_M)),
        )],
    ));
    out.push(track3d_figure(
        format!("{}-3d", case.name),
        format!("{}: track in 3-D with depth", case.name),
        vec![track3d(case, "track", 0, c.t().len())],
    ));
}

/// One case's track in 3-D, rows `0..rows`.
fn track3d(case: &CaseData, label: impl Into<String>, colour_index: usize, rows: usize) -> Series {
    let c = &case.columns;
    let (x, y, z) = (c.col(schema::X_M), c.col(schema::Y_M), c.col(schema::Z_M));
    let mut s = Series::line(label, colour(colour_index), Vec::new());
    s.points3 = path_indices(rows).map(|i| (y[i], -z[i], x[i])).collect();
    s
}

fn track3d_figure(stem: String, title: String, series: Vec<Series>) -> Figure {
    Figure {
        stem,
        title,
        notes: Vec::new(),
        size: (1100, 900),
        body: Body::Track3d(Track3d {
            series,
            axes: [EAST, NORTH, DEPTH],
        }),
    }
}

/// The rows of `case` up to the end of its first `turns` turns (heading changed by
/// 360° × `turns`), or all of them.
fn rows_of_turns(case: &CaseData, turns: f64) -> usize {
    let psi = unwrapped_degrees(case.columns.col(schema::PSI_RAD));
    let start = psi.first().copied().unwrap_or(0.0);
    psi.iter()
        .position(|p| (p - start).abs() >= 360.0 * turns)
        .map_or(psi.len(), |i| i + 1)
}

/// `<scenario>-diameter` (steady turning diameter vs rudder angle, for the cases that have
/// one, naming those left out; omitted when none has), `<scenario>-tracks` (from above, equal
/// scales), `<scenario>-depth` (the descent: depth against time) and `<scenario>-3d` (the
/// first [`TURNS_IN_3D`] turns of each case).
pub(super) fn turning_circle(run: &RunData, out: &mut Vec<Figure>) {
    let label = |c: &CaseData| match c.parameters.get("rudder_deg").and_then(Value::as_f64) {
        Some(d) => format!("δ = {d} deg"),
        None => c.name.clone(),
    };
    let diameter = |c: &CaseData| {
        let d = c.metrics.get("steady_turning_diameter_m")?.as_f64()?;
        let r = c.parameters.get("rudder_deg")?.as_f64()?;
        Some((r, d))
    };
    let diameters: Vec<(f64, f64)> = run.cases.iter().filter_map(diameter).collect();
    if !diameters.is_empty() {
        let top = diameters.iter().map(|p| p.1).fold(0.0, f64::max);
        let mut s = Series::line("steady turning diameter", colour(0), diameters);
        s.markers = true;
        let mut p = Panel::new(
            "rudder angle δ (deg)",
            "steady turning diameter (m)",
            vec![s],
        );
        p.y_range = Some((0.0, 1.15 * top));
        let mut fig = panel_figure(
            format!("{}-diameter", run.scenario),
            format!("{}: steady turning diameter", run.scenario),
            vec![p],
        );
        let left_out: Vec<String> = run
            .cases
            .iter()
            .filter(|c| diameter(c).is_none())
            .map(label)
            .collect();
        if !left_out.is_empty() {
            fig.notes.push(format!(
                "left out: {} (no full steady turn in the run, so no diameter)",
                left_out.join(", ")
            ));
        }
        out.push(fig);
    }
    let tracks = run
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let xy = path(c.columns.col(schema::Y_M), c.columns.col(schema::X_M));
            Series::line(label(c), colour(k), xy)
        })
        .collect();
    out.push(track_figure(
        format!("{}-tracks", run.scenario),
        format!("{}: tracks seen from above", run.scenario),
        tracks,
    ));
    let depth = run
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let (t, z) = (c.columns.t(), c.columns.col(schema::Z_M));
            Series::line(label(c), colour(k), time_series(t, |i| -z[i]))
        })
        .collect();
    out.push(panel_figure(
        format!("{}-depth", run.scenario),
        format!("{}: descent, depth against time", run.scenario),
        vec![
            Panel::new(TIME, DEPTH, depth)
                .depth()
                .over(run.cases[0].columns.t()),
        ],
    ));
    let mut cut = false;
    let tracks3 = run
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let rows = rows_of_turns(c, TURNS_IN_3D);
            cut |= rows < c.columns.t().len();
            track3d(c, label(c), k, rows)
        })
        .collect();
    let mut fig = track3d_figure(
        format!("{}-3d", run.scenario),
        format!("{}: tracks in 3-D", run.scenario),
        tracks3,
    );
    if cut {
        fig.notes.push(format!(
            "the first {TURNS_IN_3D} turns of each case (heading changed by {} deg); \
             the later turns would fill the cylinder",
            360.0 * TURNS_IN_3D
        ));
    }
    out.push(fig);
}

/// `<case>-pitch` (pitch θ and the moving surfaces δ vs time), `<case>-path` and
/// `<case>-drift` (east y, heading ψ and roll φ vs time: what the pitch manoeuvre does
/// sideways).
pub(super) fn pitch(case: &CaseData, out: &mut Vec<Figure>) {
    let c = &case.columns;
    let t = c.t();
    let theta = degrees(c.col(schema::THETA_RAD));
    let mut series = vec![Series::line(
        "pitch θ",
        colour(0),
        time_series(t, |i| theta[i]),
    )];
    series.extend(surface_lines(c));
    out.push(panel_figure(
        format!("{}-pitch", case.name),
        format!("{}: pitch and flaps", case.name),
        vec![Panel::new(TIME, "pitch θ, deflection δ (deg)", series).over(t)],
    ));
    out.push(depth_path_figure(case));
    let y = c.col(schema::Y_M);
    let heading = unwrapped_degrees(c.col(schema::PSI_RAD));
    let mut panels = vec![
        measured_panel(t, EAST, "east y", colour(0), y),
        measured_panel(t, "heading ψ (deg)", "heading ψ", colour(1), &heading),
    ];
    if let Some(phi) = c.get(schema::PHI_RAD) {
        panels.push(measured_panel(
            t,
            "roll φ (deg)",
            "roll φ",
            colour(3),
            &degrees(phi),
        ));
    }
    out.push(panel_figure(
        format!("{}-drift", case.name),
        format!("{}: sideways drift, heading and roll", case.name),
        panels,
    ));
}

/// `<case>-path` and `<case>-depth` (depth z vs time).
pub(super) fn schedule(case: &CaseData, out: &mut Vec<Figure>) {
    let c = &case.columns;
    let t = c.t();
    let z = c.col(schema::Z_M);
    out.push(depth_path_figure(case));
    let depth = Series::line("depth z", colour(0), time_series(t, |i| -z[i]));
    out.push(panel_figure(
        format!("{}-depth", case.name),
        format!("{}: depth", case.name),
        vec![Panel::new(TIME, DEPTH, vec![depth]).depth().over(t)],
    ));
}
