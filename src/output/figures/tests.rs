//! Tests of the figure specifications, on runs written to a temporary directory: the axes
//! of tracks, the legends, the notes of what a figure leaves out, the shadings.

use super::*;
use crate::output::run::RunData;
use std::path::Path;

/// One case: name, parameters and metrics (JSON), and the rows of the 14 state columns
/// (t, x, y, z, φ, θ, ψ, u, v, w, p, q, r, ζ) followed by `extra` columns.
pub(crate) struct Case<'a> {
    pub name: &'a str,
    pub parameters: &'a str,
    pub metrics: &'a str,
    pub extra: &'a [&'a str],
    pub rows: Vec<Vec<f64>>,
}

/// Writes a run of `kind` with `cases` into `dir`: summary.json and one CSV per case.
pub(crate) fn write_run(dir: &Path, kind: &str, cases: &[Case<'_>]) {
    let mut entries = Vec::new();
    for c in cases {
        entries.push(format!(
            r#"{{"name": "{}", "csv": "{}.csv", "parameters": {}, "metrics": {}}}"#,
            c.name, c.name, c.parameters, c.metrics
        ));
        let mut header: Vec<&str> = schema::STATE_COLUMNS.to_vec();
        header.extend(c.extra);
        let mut text = header.join(",") + "\n";
        for r in &c.rows {
            let row: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            text.push_str(&(row.join(",") + "\n"));
        }
        std::fs::write(dir.join(format!("{}.csv", c.name)), text).unwrap();
    }
    let summary = format!(
        r#"{{"scenario": "s", "kind": "{kind}", "cases": [{}]}}"#,
        entries.join(", ")
    );
    std::fs::write(dir.join("summary.json"), summary).unwrap();
}

/// A state row: t, x, y, z, φ, θ, ψ, ζ (velocities 0), then `extra`.
pub(crate) fn row(t: f64, pos: [f64; 3], att: [f64; 3], zeta: f64, extra: &[f64]) -> Vec<f64> {
    let mut r = vec![t, pos[0], pos[1], pos[2], att[0], att[1], att[2]];
    r.extend([0.0; 6]);
    r.push(zeta);
    r.extend(extra);
    r
}

fn figures_of(kind: &str, cases: &[Case<'_>]) -> Vec<Figure> {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), kind, cases);
    figures(&RunData::load(dir.path()).unwrap()).unwrap()
}

fn find<'a>(figs: &'a [Figure], stem: &str) -> &'a Figure {
    figs.iter().find(|f| f.stem == stem).unwrap_or_else(|| {
        panic!(
            "no {stem} in {:?}",
            figs.iter().map(|f| &f.stem).collect::<Vec<_>>()
        )
    })
}

/// A circle of radius 10 m turned `turns` times at 1 deg per row, sinking 0.1 m per row.
fn circle(name: &'static str, rudder: f64, turns: usize, metrics: &'static str) -> Case<'static> {
    let rows = (0..=360 * turns)
        .map(|k| {
            let a = (k as f64).to_radians();
            let psi =
                (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            row(
                k as f64,
                [10.0 * a.sin(), 10.0 * (1.0 - a.cos()), 0.1 * k as f64],
                [0.0, 0.0, psi],
                0.0,
                &[rudder],
            )
        })
        .collect();
    Case {
        name,
        parameters: if rudder == 5.0 {
            r#"{"rudder_deg": 5.0}"#
        } else {
            r#"{"rudder_deg": 35.0}"#
        },
        metrics,
        extra: &["rudder_deg"],
        rows,
    }
}

#[test]
fn a_case_left_out_of_the_diameter_figure_is_named_in_a_note() {
    let figs = figures_of(
        "turning_circle",
        &[
            circle("tc-5deg", 5.0, 1, "{}"),
            circle(
                "tc-35deg",
                35.0,
                3,
                r#"{"steady_turning_diameter_m": 20.0}"#,
            ),
        ],
    );
    let d = find(&figs, "s-diameter");
    assert_eq!(d.panels()[0].series[0].points, vec![(35.0, 20.0)]);
    assert_eq!(d.notes.len(), 1, "{:?}", d.notes);
    assert!(d.notes[0].contains("δ = 5 deg") && d.notes[0].contains("no full steady turn"));
    // Every case is there: no note.
    let figs = figures_of(
        "turning_circle",
        &[circle(
            "tc-35deg",
            35.0,
            1,
            r#"{"steady_turning_diameter_m": 20.0}"#,
        )],
    );
    assert!(find(&figs, "s-diameter").notes.is_empty());
}

#[test]
fn the_3d_turning_circle_shows_two_turns_and_says_so() {
    let figs = figures_of(
        "turning_circle",
        &[circle(
            "tc-35deg",
            35.0,
            5,
            r#"{"steady_turning_diameter_m": 20.0}"#,
        )],
    );
    let f = find(&figs, "s-3d");
    let Body::Track3d(track) = &f.body else {
        panic!("not 3-D")
    };
    // 720 rows of 1 deg and the first: depth 0.1 m per row.
    let deepest = track.series[0]
        .points3
        .iter()
        .map(|p| -p.1)
        .fold(0.0, f64::max);
    assert!((72.0..=72.2).contains(&deepest), "{deepest}");
    assert!(
        f.notes.iter().any(|n| n.contains("first 2 turns")),
        "{:?}",
        f.notes
    );
    // The descent is drawn against time, not as a solid x-z block.
    let depth = find(&figs, "s-depth");
    assert_eq!(depth.panels()[0].x_desc, TIME);
    // Tracks from above: north up, equal scales.
    let tracks = &find(&figs, "s-tracks").panels()[0];
    assert!(tracks.equal_aspect);
    assert_eq!(
        (tracks.x_desc.as_str(), tracks.y_desc.as_str()),
        (EAST, NORTH)
    );
}

fn zigzag_case() -> Case<'static> {
    let rows = (0..200)
        .map(|k| {
            let t = k as f64 * 0.5;
            let psi = 0.3 * (t / 5.0).sin();
            row(
                t,
                [t, psi * 3.0, 5.0 + 0.01 * t],
                [0.0, -0.1, psi],
                0.0,
                &[if psi > 0.0 { -15.0 } else { 15.0 }, 0.0],
            )
        })
        .collect();
    Case {
        name: "zz",
        parameters: "{}",
        metrics: "{}",
        extra: &["rudder_deg", "flap_deg"],
        rows,
    }
}

#[test]
fn the_zigzag_has_a_track_from_above_to_scale_and_a_3d_track() {
    let figs = figures_of("zigzag", &[zigzag_case()]);
    let track = &find(&figs, "zz-track").panels()[0];
    assert!(track.equal_aspect);
    assert_eq!(
        (track.x_desc.as_str(), track.y_desc.as_str()),
        (EAST, NORTH)
    );
    let f = find(&figs, "zz-3d");
    let Body::Track3d(t3) = &f.body else {
        panic!("not 3-D")
    };
    assert_eq!(t3.series.len(), 1);
    assert!(
        t3.series[0].points3.iter().any(|p| (p.1 + 5.5).abs() < 0.1),
        "depth drawn"
    );
    // Heading and the moving rudder only; a single-series legend is not drawn.
    let heading = &find(&figs, "zz-heading").panels()[0];
    assert_eq!(heading.legend_entries(), vec!["heading ψ", "rudder δ"]);
    assert!(track.legend_entries().is_empty());
}

/// A transition: 10 s under water, a 2 s hold at the surface (nothing moves), 8 s in air,
/// with a sideways drift and a turn.
fn transition_case(roll_deg: f64) -> Case<'static> {
    let rows = (0..=200)
        .map(|k| {
            let t = k as f64 * 0.1;
            let s = t.min(10.0);
            let (z, zeta) = if t <= 10.0 {
                (5.0 - 0.5 * t, 0.0)
            } else if t <= 12.0 {
                (0.0, 0.0)
            } else {
                (-(t - 12.0), 1.0)
            };
            let roll = roll_deg.to_radians() * s / 10.0;
            row(
                t,
                [2.0 * s, 0.3 * s * s, z],
                [roll, 0.1, 0.07 * s],
                zeta,
                &[12.0, 0.0],
            )
        })
        .collect();
    Case {
        name: "w2a",
        parameters: r#"{"phases": 3}"#,
        metrics: r#"{"arm_motions": [{"motion": "extend", "start_s": 10.0, "end_s": 12.0}],
                    "events": [], "flight": []}"#,
        extra: &["main_v", "rudder_deg"],
        rows,
    }
}

#[test]
fn transition_figures_list_each_shading_once_and_show_drift_heading_and_roll() {
    let figs = figures_of("transition", &[transition_case(12.6)]);
    for stem in ["w2a-states", "w2a-altitude", "w2a-inputs"] {
        let f = find(&figs, stem);
        let listed = |label: &str| {
            f.panels()
                .iter()
                .filter(|p| p.legend_entries().iter().any(|e| e.starts_with(label)))
                .count()
        };
        assert_eq!(listed("in air"), 1, "{stem}");
        assert_eq!(
            listed("hold at the surface, arms extend (10.0-12.0 s)"),
            1,
            "{stem}"
        );
        // Every panel is shaded alike.
        assert!(f.panels().iter().all(|p| p.shading.len() == 2), "{stem}");
    }
    let states = find(&figs, "w2a-states");
    let labels: Vec<&str> = states
        .panels()
        .iter()
        .flat_map(|p| p.series.iter().map(|s| s.label.as_str()))
        .collect();
    for l in ["east y", "roll φ", "heading ψ", "pitch θ", "north x"] {
        assert!(labels.contains(&l), "{l} in {labels:?}");
    }
    let roll = states.panels()[2]
        .series
        .iter()
        .find(|s| s.label == "roll φ")
        .unwrap();
    let max = roll.points.iter().map(|p| p.1).fold(0.0, f64::max);
    assert!((max - 12.6).abs() < 1e-9, "{max}");
    // ζ on its own panel, apart from the altitude.
    let altitude = find(&figs, "w2a-altitude").panels();
    assert_eq!(altitude.len(), 2);
    assert!(altitude[1].y_desc.starts_with("medium ζ"));
    assert!(altitude[0].series.iter().all(|s| !s.label.contains('ζ')));
    // The side view is to scale.
    assert!(find(&figs, "w2a-path").panels()[0].equal_aspect);
}

#[test]
fn a_series_zero_throughout_says_so_in_its_legend() {
    let figs = figures_of("transition", &[transition_case(0.0)]);
    let states = find(&figs, "w2a-states");
    let roll = states.panels()[2]
        .series
        .iter()
        .find(|s| s.label.starts_with("roll φ"))
        .unwrap();
    assert_eq!(roll.label, format!("roll φ{}", spec::ZERO));
    // The rudder never moves: its one line is listed anyway, as zero.
    let inputs = find(&figs, "w2a-inputs");
    let rudder = inputs
        .panels()
        .iter()
        .find(|p| p.y_desc.starts_with("deflection"))
        .unwrap();
    assert!(
        rudder
            .legend_entries()
            .iter()
            .any(|e| e == &format!("rudder δ{}", spec::ZERO))
    );
}
