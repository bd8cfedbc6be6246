//! The figures of the underwater manoeuvres: `zigzag` (heading and rudder, track),
//! `turning_circle` (diameters, tracks from above, in the x-z plane and in 3-D, all cases in
//! one figure each), `pitch` (pitch and flaps, path) and `schedule` (path, depth).

use super::samples::{degrees, negated, path, path_indices, time_series, unwrapped_degrees};
use super::{
    Body, DEPTH, EAST, Figure, NORTH, Panel, Series, TIME, Track3d, colour, depth_path_figure,
    panel_figure, surface_lines, track_figure,
};
use crate::output::run::{CaseData, RunData};
use crate::output::schema;
use serde_json::Value;

/// `<case>-heading` (heading ψ and the moving surfaces δ vs time) and `<case>-track`.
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
        false,
    ));
}

/// `<scenario>-diameter` (steady turning diameter vs rudder angle, for the cases that have
/// one; omitted when none has), `<scenario>-tracks` (from above, equal scales),
/// `<scenario>-depth` (x-z plane) and `<scenario>-3d`.
pub(super) fn turning_circle(run: &RunData, out: &mut Vec<Figure>) {
    let label = |c: &CaseData| match c.parameters.get("rudder_deg").and_then(Value::as_f64) {
        Some(d) => format!("δ = {d} deg"),
        None => c.name.clone(),
    };
    let diameters: Vec<(f64, f64)> = run
        .cases
        .iter()
        .filter_map(|c| {
            let d = c.metrics.get("steady_turning_diameter_m")?.as_f64()?;
            let r = c.parameters.get("rudder_deg")?.as_f64()?;
            Some((r, d))
        })
        .collect();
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
        out.push(panel_figure(
            format!("{}-diameter", run.scenario),
            format!("{}: steady turning diameter", run.scenario),
            vec![p],
        ));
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
        true,
    ));
    let depth = run
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let height = negated(c.columns.col(schema::Z_M));
            let xz = path(c.columns.col(schema::X_M), &height);
            Series::line(label(c), colour(k), xz)
        })
        .collect();
    out.push(panel_figure(
        format!("{}-depth", run.scenario),
        format!("{}: tracks in the x-z plane", run.scenario),
        vec![Panel::new(NORTH, DEPTH, depth).depth()],
    ));
    let tracks3 = run
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let x = c.columns.col(schema::X_M);
            let y = c.columns.col(schema::Y_M);
            let z = c.columns.col(schema::Z_M);
            let mut s = Series::line(label(c), colour(k), Vec::new());
            s.points3 = path_indices(x.len()).map(|i| (y[i], -z[i], x[i])).collect();
            s
        })
        .collect();
    out.push(Figure {
        stem: format!("{}-3d", run.scenario),
        title: format!("{}: tracks in 3-D", run.scenario),
        size: (1100, 900),
        body: Body::Track3d(Track3d {
            series: tracks3,
            axes: [EAST, NORTH, DEPTH],
        }),
    });
}

/// `<case>-pitch` (pitch θ and the moving surfaces δ vs time) and `<case>-path`.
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
