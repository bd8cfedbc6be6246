//! Figures of a finished run: PNG and SVG charts drawn from an output directory's
//! `summary.json` and case CSVs (`acutus plot DIR`, `acutus run --plot`).
//!
//! [`plot_dir`] reads `DIR/summary.json` (its `scenario`, `kind` and `cases[]` with `name`,
//! `csv`, `parameters` and `metrics`), reads every case CSV by its header, and writes
//! `DIR/plots/<case>-<figure>.png` and `.svg`; the figures of a `turning_circle` that gather all
//! cases are named after the scenario instead (`<scenario>-tracks`). Each file is written under
//! a temporary name and renamed into place, as the other outputs are (see
//! [`PendingFile`]).
//!
//! Every chart has a title naming the case, axis labels with units, a legend and a grid.
//! Angles are drawn in degrees (the heading unwrapped), heights with up drawn up: depth axes
//! plot −z and label their ticks with z, so they read "depth z (m, down)". Long series are
//! thinned to at most [`MAX_POINTS_PER_SERIES`] points, keeping each bucket's extremes so
//! peaks survive.
//!
//! Text is rasterised from DejaVu Sans, embedded in the binary (crate `dejavu`) and registered
//! once with plotters' `ab_glyph` support: no system font library is needed. SVG files name
//! the font family `sans-serif` and leave the glyphs to the viewer.

use super::{OutputError, PendingFile};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use rayon::prelude::*;
use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The most points drawn for one series; longer series are thinned (min and max per bucket
/// for time series, every k-th point for paths) so plotting stays fast and files stay small.
pub const MAX_POINTS_PER_SERIES: usize = 5000;

/// The font family name the embedded font is registered under (and SVG files ask for).
const FONT: &str = "sans-serif";

/// One figure written: the same chart as PNG and SVG.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WrittenFigure {
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

/// Draws the figures of the run whose output is in `dir` into `dir/plots` (created if
/// missing) and returns the files written, in a fixed order (case by case, then figure by
/// figure).
///
/// Fails with [`OutputError::Io`] naming the file when `dir/summary.json` or a case CSV cannot
/// be read or lacks a key or column the figures need, or when a figure cannot be written.
pub fn plot_dir(dir: &Path) -> Result<Vec<WrittenFigure>, OutputError> {
    register_font();
    let run = Run::load(dir)?;
    let figures = figures(&run)?;
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| OutputError::io(&plots, "create directory", e))?;
    figures
        .par_iter()
        .map(|f| write_figure(&plots, f))
        .collect()
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let regular =
            plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let bold = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
        assert!(
            regular.is_ok() && bold.is_ok(),
            "the DejaVu Sans files embedded by the dejavu crate are valid TrueType fonts"
        );
    });
}

fn invalid(path: &Path, action: &str, message: String) -> OutputError {
    OutputError::io(
        path,
        action,
        std::io::Error::new(std::io::ErrorKind::InvalidData, message),
    )
}

// ---------------------------------------------------------------------------------------------
// Input: summary.json and the case CSVs

/// The run as read back from its output directory.
struct Run {
    /// `DIR/summary.json`.
    summary: PathBuf,
    scenario: String,
    kind: String,
    cases: Vec<Case>,
}

struct Case {
    name: String,
    parameters: Value,
    metrics: Value,
    table: Table,
}

impl Run {
    fn load(dir: &Path) -> Result<Self, OutputError> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            OutputError::io(
                &path,
                "read (is it the output directory of `acutus run`?)",
                e,
            )
        })?;
        const ACTION: &str = "read as a run summary";
        let summary: Value = serde_json::from_str(&text)
            .map_err(|e| OutputError::io(&path, ACTION, std::io::Error::from(e)))?;
        let key_str = |v: &Value, key: &str, at: &str| -> Result<String, OutputError> {
            v.get(key)
                .and_then(Value::as_str)
                .map(str::to_owned)
                .ok_or_else(|| invalid(&path, ACTION, format!("{at}{key}: expected a string")))
        };
        let scenario = key_str(&summary, "scenario", "")?;
        let kind = key_str(&summary, "kind", "")?;
        let cases = summary
            .get("cases")
            .and_then(Value::as_array)
            .ok_or_else(|| invalid(&path, ACTION, "cases: expected an array".into()))?;
        if cases.is_empty() {
            return Err(invalid(&path, ACTION, "cases: the array is empty".into()));
        }
        let mut heads = Vec::with_capacity(cases.len());
        for (i, c) in cases.iter().enumerate() {
            let at = format!("cases[{i}].");
            let name = key_str(c, "name", &at)?;
            let csv = key_str(c, "csv", &at)?;
            heads.push((name, dir.join(csv), c));
        }
        let tables: Vec<Table> = heads
            .par_iter()
            .map(|(_, csv, _)| Table::read(csv))
            .collect::<Result<_, _>>()?;
        let cases = heads
            .into_iter()
            .zip(tables)
            .map(|((name, _, c), table)| Case {
                name,
                parameters: c.get("parameters").cloned().unwrap_or(Value::Null),
                metrics: c.get("metrics").cloned().unwrap_or(Value::Null),
                table,
            })
            .collect();
        Ok(Run {
            summary: path.clone(),
            scenario,
            kind,
            cases,
        })
    }
}

/// A case CSV, column by column.
struct Table {
    path: PathBuf,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &Path) -> Result<Self, OutputError> {
        const ACTION: &str = "read as a time series";
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_path(path)
            .map_err(|e| csv_error(path, e))?;
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| csv_error(path, e))?
            .iter()
            .map(str::to_owned)
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        let mut record = csv::StringRecord::new();
        let mut line = 1;
        while reader
            .read_record(&mut record)
            .map_err(|e| csv_error(path, e))?
        {
            line += 1;
            for (j, (field, column)) in record.iter().zip(columns.iter_mut()).enumerate() {
                let v = field.parse::<f64>().map_err(|_| {
                    invalid(
                        path,
                        ACTION,
                        format!("line {line}, column {}: not a number: {field:?}", names[j]),
                    )
                })?;
                column.push(v);
            }
        }
        let table = Table {
            path: path.to_path_buf(),
            names,
            columns,
        };
        for required in ["t_s", "x_m", "y_m", "z_m", "theta_rad", "psi_rad", "zeta"] {
            table.column(required)?;
        }
        if table.columns[0].is_empty() {
            return Err(invalid(path, ACTION, "no rows".into()));
        }
        Ok(table)
    }

    fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }

    fn column(&self, name: &str) -> Result<&[f64], OutputError> {
        self.get(name).ok_or_else(|| {
            invalid(
                &self.path,
                "read as a time series",
                format!("no column {name}"),
            )
        })
    }

    fn t(&self) -> &[f64] {
        self.get("t_s").expect("checked when the table was read")
    }

    fn col(&self, name: &str) -> &[f64] {
        self.get(name).expect("checked when the table was read")
    }

    /// The actuator columns (after `zeta`) ending in `suffix`, with the suffix removed; the
    /// kind's setpoint columns (`*_ref_deg`) are not actuators.
    fn actuators(&self, suffix: &str) -> Vec<(String, &[f64])> {
        let start = self
            .names
            .iter()
            .position(|n| n == "zeta")
            .map_or(0, |j| j + 1);
        self.names[start..]
            .iter()
            .zip(&self.columns[start..])
            .filter(|(n, _)| n.ends_with(suffix) && !n.ends_with("_ref_deg"))
            .map(|(n, c)| (n[..n.len() - suffix.len()].to_owned(), c.as_slice()))
            .collect()
    }

    /// The control surfaces that move in this run (all of them when none does), so a
    /// zigzag shows its rudder and a pitch manoeuvre its flaps. Surfaces with identical
    /// columns (two flaps moved together) are one entry named `flap_left = flap_right`, as
    /// one line would hide the other.
    fn active_surfaces(&self) -> Vec<(String, &[f64])> {
        let all = self.actuators("_deg");
        let moving: Vec<_> = all
            .iter()
            .filter(|(_, c)| c.iter().any(|v| v.abs() > 1e-9))
            .cloned()
            .collect();
        let chosen = if moving.is_empty() { all } else { moving };
        let mut out: Vec<(String, &[f64])> = Vec::new();
        for (name, column) in chosen {
            match out.iter_mut().find(|(_, c)| *c == column) {
                Some((n, _)) => *n = format!("{n} = {name}"),
                None => out.push((name, column)),
            }
        }
        out
    }
}

fn csv_error(path: &Path, e: csv::Error) -> OutputError {
    let io = match e.into_kind() {
        csv::ErrorKind::Io(io) => io,
        other => std::io::Error::new(std::io::ErrorKind::InvalidData, format!("{other:?}")),
    };
    OutputError::io(path, "read as a time series", io)
}

// ---------------------------------------------------------------------------------------------
// Figure descriptions, independent of the backend

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREEN_: RGBColor = RGBColor(44, 160, 44);
const RED_: RGBColor = RGBColor(214, 39, 40);
const PURPLE: RGBColor = RGBColor(148, 103, 189);
const BROWN: RGBColor = RGBColor(140, 86, 75);
const PINK: RGBColor = RGBColor(227, 119, 194);
const OLIVE: RGBColor = RGBColor(188, 189, 34);
const TEAL: RGBColor = RGBColor(23, 190, 207);
/// Colours of the measured series, in order (matplotlib's "tab10" without its grey).
const PALETTE: [RGBColor; 9] = [
    BLUE_, ORANGE, GREEN_, RED_, PURPLE, BROWN, PINK, OLIVE, TEAL,
];
/// Setpoints and references.
const REFERENCE: RGBColor = RGBColor(40, 40, 40);
/// The water surface z = 0.
const SURFACE: RGBColor = RGBColor(120, 170, 220);
/// Shading of the time in air.
const AIR_SHADE: RGBColor = RGBColor(205, 225, 245);

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

struct Figure {
    /// File name without extension: `<case>-<figure>`.
    stem: String,
    title: String,
    size: (u32, u32),
    body: Body,
}

enum Body {
    Panels(Vec<Panel>),
    Track3d(Vec<Series>),
}

/// How tick values of a vertical axis are labelled.
#[derive(Clone, Copy, PartialEq)]
enum YAxis {
    Plain,
    /// The series hold −z (so up is drawn up); ticks show z.
    Depth,
}

struct Panel {
    x_desc: String,
    y_desc: String,
    y_axis: YAxis,
    series: Vec<Series>,
    /// Scale both axes alike (tracks: circles stay round).
    equal_aspect: bool,
    /// Fixed x range (a shared time axis), else from the data.
    x_range: Option<(f64, f64)>,
    /// Fixed y range, else from the data.
    y_range: Option<(f64, f64)>,
    /// A series against a second vertical axis on the right.
    secondary: Option<Secondary>,
    /// Shaded x intervals and their legend label.
    shading: Option<(String, Vec<(f64, f64)>)>,
}

struct Secondary {
    y_desc: String,
    range: (f64, f64),
    series: Series,
}

/// One line. 2-D points are `(x, y)`; the 3-D track uses `points3`.
struct Series {
    label: String,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
    points3: Vec<(f64, f64, f64)>,
    markers: bool,
    /// Line width, px: 2 for measured series, 1 for references drawn over them.
    width: u32,
}

impl Series {
    fn line(label: impl Into<String>, colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            colour,
            points,
            points3: Vec::new(),
            markers: false,
            width: 2,
        }
    }

    /// A reference or setpoint: thin and dark, drawn over the measured series so both stay
    /// visible where they coincide.
    fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            width: 1,
            ..Series::line(label, REFERENCE, points)
        }
    }
}

impl Panel {
    fn new(x_desc: &str, y_desc: &str, series: Vec<Series>) -> Self {
        Panel {
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            y_axis: YAxis::Plain,
            series,
            equal_aspect: false,
            x_range: None,
            y_range: None,
            secondary: None,
            shading: None,
        }
    }

    fn depth(mut self) -> Self {
        self.y_axis = YAxis::Depth;
        self
    }

    fn over(mut self, t: &[f64]) -> Self {
        self.x_range = Some((t[0], t[t.len() - 1]));
        self
    }
}

const TIME: &str = "time t (s)";
const NORTH: &str = "north x (m)";
const EAST: &str = "east y (m)";
const DEPTH: &str = "depth z (m, down)";
const ALTITUDE: &str = "altitude −z (m, up)";
const WIDE: (u32, u32) = (1200, 700);

fn panel_figure(stem: String, title: String, panels: Vec<Panel>) -> Figure {
    let height = if panels.len() == 1 {
        WIDE.1
    } else {
        60 + 340 * panels.len() as u32
    };
    Figure {
        stem,
        title,
        size: (WIDE.0, height),
        body: Body::Panels(panels),
    }
}

/// A time series, thinned to [`MAX_POINTS_PER_SERIES`] points by keeping the minimum and the
/// maximum of each bucket (in time order), so spikes and reversals stay visible.
fn time_series(t: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let n = t.len();
    if n <= MAX_POINTS_PER_SERIES {
        return (0..n).map(|i| (t[i], y(i))).collect();
    }
    let buckets = MAX_POINTS_PER_SERIES / 2 - 1;
    let mut out = Vec::with_capacity(MAX_POINTS_PER_SERIES);
    out.push((t[0], y(0)));
    for b in 0..buckets {
        let lo = 1 + b * (n - 2) / buckets;
        let hi = 1 + (b + 1) * (n - 2) / buckets;
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y(i) < y(imin) {
                imin = i;
            }
            if y(i) > y(imax) {
                imax = i;
            }
        }
        let (a, b) = (imin.min(imax), imin.max(imax));
        out.push((t[a], y(a)));
        if b != a {
            out.push((t[b], y(b)));
        }
    }
    out.push((t[n - 1], y(n - 1)));
    out
}

/// Every k-th index of `0..n` and the last, at most [`MAX_POINTS_PER_SERIES`] of them (for
/// paths, where min-max thinning has no meaning).
fn path_indices(n: usize) -> impl Iterator<Item = usize> {
    let step = n.div_ceil(MAX_POINTS_PER_SERIES - 1).max(1);
    (0..n)
        .step_by(step)
        .chain((!(n - 1).is_multiple_of(step)).then_some(n - 1))
}

fn path(xs: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
    path_indices(xs.len()).map(|i| (xs[i], ys[i])).collect()
}

fn negated(v: &[f64]) -> Vec<f64> {
    v.iter().map(|z| -z).collect()
}

fn degrees(v: &[f64]) -> Vec<f64> {
    v.iter().map(|a| a.to_degrees()).collect()
}

/// ψ in degrees without the ±180° jumps of the wrapped CSV column.
fn unwrapped_degrees(psi: &[f64]) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let mut offset = 0.0;
    let mut previous = psi.first().copied().unwrap_or(0.0);
    psi.iter()
        .map(|&p| {
            let d = p - previous;
            if d > std::f64::consts::PI {
                offset -= tau;
            } else if d < -std::f64::consts::PI {
                offset += tau;
            }
            previous = p;
            (p + offset).to_degrees()
        })
        .collect()
}

/// The intervals where ζ ≥ 0.5: the vehicle's dynamics are those of air.
fn air_intervals(t: &[f64], zeta: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, (&ti, &z)) in t.iter().zip(zeta).enumerate() {
        match (start, z >= 0.5) {
            (None, true) => start = Some(ti),
            (Some(s), false) => {
                out.push((s, ti));
                start = None;
            }
            _ => {}
        }
        if i + 1 == t.len()
            && let Some(s) = start
        {
            out.push((s, ti));
        }
    }
    out
}

fn pretty(name: &str) -> String {
    name.replace('_', " ")
}

/// The water surface z = 0 over `[x0, x1]`, drawn thin.
fn water_surface((x0, x1): (f64, f64)) -> Series {
    Series {
        width: 1,
        ..Series::line("water surface z = 0", SURFACE, vec![(x0, 0.0), (x1, 0.0)])
    }
}

fn span_of(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

// ---------------------------------------------------------------------------------------------
// The figures of each kind

fn figures(run: &Run) -> Result<Vec<Figure>, OutputError> {
    let mut out = Vec::new();
    match run.kind.as_str() {
        "turning_circle" => turning_circle(run, &mut out),
        "zigzag" => run.cases.iter().for_each(|c| zigzag(c, &mut out)),
        "pitch" => run.cases.iter().for_each(|c| pitch(c, &mut out)),
        "schedule" => run.cases.iter().for_each(|c| schedule(c, &mut out)),
        "hover" | "flight" => {
            for c in &run.cases {
                flight(c, &mut out)?;
            }
        }
        "transition" => run.cases.iter().for_each(|c| transition(c, &mut out)),
        other => {
            return Err(invalid(
                &run.summary,
                "plot",
                format!("kind {other:?} has no figures"),
            ));
        }
    }
    Ok(out)
}

fn zigzag(case: &Case, out: &mut Vec<Figure>) {
    let tb = &case.table;
    let t = tb.t();
    let heading = unwrapped_degrees(tb.col("psi_rad"));
    let mut series = vec![Series::line(
        "heading ψ",
        colour(0),
        time_series(t, |i| heading[i]),
    )];
    for (k, (name, c)) in tb.active_surfaces().into_iter().enumerate() {
        series.push(Series::line(
            format!("{} δ", pretty(&name)),
            colour(k + 1),
            time_series(t, |i| c[i]),
        ));
    }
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
            path(tb.col("y_m"), tb.col("x_m")),
        )],
        false,
    ));
}

fn track_figure(stem: String, title: String, series: Vec<Series>, equal: bool) -> Figure {
    let mut p = Panel::new(EAST, NORTH, series);
    p.equal_aspect = equal;
    Figure {
        stem,
        title,
        size: if equal { (1000, 940) } else { WIDE },
        body: Body::Panels(vec![p]),
    }
}

fn xz_path_panel(case: &Case, y_desc: &str, colour_index: usize) -> (Panel, Vec<f64>) {
    let tb = &case.table;
    let height = negated(tb.col("z_m"));
    let series = Series::line("path", colour(colour_index), path(tb.col("x_m"), &height));
    (Panel::new(NORTH, y_desc, vec![series]), height)
}

fn depth_path_figure(case: &Case) -> Figure {
    let (panel, _) = xz_path_panel(case, DEPTH, 0);
    panel_figure(
        format!("{}-path", case.name),
        format!("{}: path in the x-z plane", case.name),
        vec![panel.depth()],
    )
}

fn turning_circle(run: &Run, out: &mut Vec<Figure>) {
    let label = |c: &Case| match c.parameters.get("rudder_deg").and_then(Value::as_f64) {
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
            Series::line(
                label(c),
                colour(k),
                path(c.table.col("y_m"), c.table.col("x_m")),
            )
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
            let height = negated(c.table.col("z_m"));
            Series::line(label(c), colour(k), path(c.table.col("x_m"), &height))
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
            let (x, y, z) = (c.table.col("x_m"), c.table.col("y_m"), c.table.col("z_m"));
            let mut s = Series::line(label(c), colour(k), Vec::new());
            s.points3 = path_indices(x.len()).map(|i| (y[i], -z[i], x[i])).collect();
            s
        })
        .collect();
    out.push(Figure {
        stem: format!("{}-3d", run.scenario),
        title: format!("{}: tracks in 3-D", run.scenario),
        size: (1100, 900),
        body: Body::Track3d(tracks3),
    });
}

fn pitch(case: &Case, out: &mut Vec<Figure>) {
    let tb = &case.table;
    let t = tb.t();
    let theta = degrees(tb.col("theta_rad"));
    let mut series = vec![Series::line(
        "pitch θ",
        colour(0),
        time_series(t, |i| theta[i]),
    )];
    for (k, (name, c)) in tb.active_surfaces().into_iter().enumerate() {
        series.push(Series::line(
            format!("{} δ", pretty(&name)),
            colour(k + 1),
            time_series(t, |i| c[i]),
        ));
    }
    out.push(panel_figure(
        format!("{}-pitch", case.name),
        format!("{}: pitch and flaps", case.name),
        vec![Panel::new(TIME, "pitch θ, deflection δ (deg)", series).over(t)],
    ));
    out.push(depth_path_figure(case));
}

fn schedule(case: &Case, out: &mut Vec<Figure>) {
    let tb = &case.table;
    let t = tb.t();
    let z = tb.col("z_m");
    out.push(depth_path_figure(case));
    out.push(panel_figure(
        format!("{}-depth", case.name),
        format!("{}: depth", case.name),
        vec![
            Panel::new(
                TIME,
                DEPTH,
                vec![Series::line(
                    "depth z",
                    colour(0),
                    time_series(t, |i| -z[i]),
                )],
            )
            .depth()
            .over(t),
        ],
    ));
}

fn flight(case: &Case, out: &mut Vec<Figure>) -> Result<(), OutputError> {
    let tb = &case.table;
    let t = tb.t();
    let z = tb.col("z_m");
    let reference = tb.column("altitude_ref_m")?;
    out.push(panel_figure(
        format!("{}-altitude", case.name),
        format!("{}: altitude", case.name),
        vec![
            Panel::new(
                TIME,
                ALTITUDE,
                vec![
                    Series::line("altitude −z", colour(0), time_series(t, |i| -z[i])),
                    Series::reference("altitude reference", time_series(t, |i| reference[i])),
                ],
            )
            .over(t),
        ],
    ));
    let mut panels = Vec::new();
    let angles = [
        ("roll φ", "phi_rad", "roll_ref_deg", "roll φ (deg)"),
        ("pitch θ", "theta_rad", "pitch_ref_deg", "pitch θ (deg)"),
        ("yaw ψ", "psi_rad", "yaw_ref_deg", "yaw ψ (deg)"),
    ];
    for (label, column, ref_column, desc) in angles {
        let actual = if column == "psi_rad" {
            unwrapped_degrees(tb.column(column)?)
        } else {
            degrees(tb.column(column)?)
        };
        let reference = tb.column(ref_column)?;
        panels.push(
            Panel::new(
                TIME,
                desc,
                vec![
                    Series::line(label, colour(0), time_series(t, |i| actual[i])),
                    Series::reference(
                        format!("{} reference", label.split(' ').next().unwrap_or(label)),
                        time_series(t, |i| reference[i]),
                    ),
                ],
            )
            .over(t),
        );
    }
    out.push(panel_figure(
        format!("{}-attitude", case.name),
        format!("{}: attitude", case.name),
        panels,
    ));
    let rotors = tb
        .actuators("_rpm")
        .into_iter()
        .enumerate()
        .map(|(k, (name, c))| {
            Series::line(
                format!("{} ω", pretty(&name)),
                colour(k),
                time_series(t, |i| c[i]),
            )
        })
        .collect();
    out.push(panel_figure(
        format!("{}-rotors", case.name),
        format!("{}: rotor speeds", case.name),
        vec![Panel::new(TIME, "rotor speed ω (rpm)", rotors).over(t)],
    ));
    Ok(())
}

/// The altitude reference of each flight phase of a transition over the phase's time span:
/// the CSV's `altitude_ref_m` there (row by row, so a ramp or a step inside the phase shows),
/// or, in a CSV written before the column existed or where the column has a gap inside the
/// phase, the phase's final reference from the metrics as one level.
fn altitude_references(case: &Case, t_end: f64) -> Vec<Series> {
    let tb = &case.table;
    let t = tb.t();
    let column = tb.get("altitude_ref_m");
    final_altitude_references(case, t_end)
        .into_iter()
        .map(|(name, r, (a, b))| {
            // The rows of the phase with a reference: the column is NaN outside flight
            // phases, so the rows at a boundary shared with another phase drop out.
            let rows = column.and_then(|c| {
                let inside: Vec<usize> = (0..t.len())
                    .filter(|&i| t[i] >= a && t[i] <= b && c[i].is_finite())
                    .collect();
                let (&i0, &i1) = (inside.first()?, inside.last()?);
                (inside.len() == i1 - i0 + 1).then_some((c, i0, i1 + 1))
            });
            match rows {
                Some((c, i0, i1)) => Series::reference(
                    format!("altitude reference ({name})"),
                    time_series(&t[i0..i1], |i| c[i0 + i]),
                ),
                None => Series::reference(
                    format!("final altitude reference ({name})"),
                    vec![(a, r), (b, r)],
                ),
            }
        })
        .collect()
}

/// The final altitude reference of each flight phase of a transition, over the phase's time
/// span, from the metrics and the `start`/`end` events: one level per phase.
fn final_altitude_references(case: &Case, t_end: f64) -> Vec<(String, f64, (f64, f64))> {
    let events = case.metrics.get("events").and_then(Value::as_array);
    let time_of = |what: &str| {
        events.and_then(|ev| {
            ev.iter().find_map(|e| {
                (e.get("event")?.as_str()? == what).then(|| e.get("t_s")?.as_f64())?
            })
        })
    };
    let Some(phases) = case.metrics.get("flight").and_then(Value::as_array) else {
        return Vec::new();
    };
    phases
        .iter()
        .filter_map(|p| {
            let name = p.get("phase")?.as_str()?;
            let r = p
                .get("metrics")?
                .get("altitude")?
                .get("final_reference")?
                .as_f64()?;
            let start = time_of(&format!("start {name}"))?;
            let end = time_of(&format!("end {name}")).unwrap_or(t_end);
            Some((name.to_owned(), r, (start, end)))
        })
        .collect()
}

fn transition(case: &Case, out: &mut Vec<Figure>) {
    let tb = &case.table;
    let t = tb.t();
    let t_span = (t[0], t[t.len() - 1]);
    let zeta = tb.col("zeta");
    let air = air_intervals(t, zeta);
    let shaded = |mut p: Panel| {
        if !air.is_empty() {
            p.shading = Some(("in air (ζ ≥ 0.5)".into(), air.clone()));
        }
        p
    };

    let mut inputs = Vec::new();
    let thrusters: Vec<Series> = tb
        .actuators("_v")
        .into_iter()
        .enumerate()
        .map(|(k, (name, c))| {
            Series::line(
                format!("{} V", pretty(&name)),
                colour(k),
                time_series(t, |i| c[i]),
            )
        })
        .collect();
    if !thrusters.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "thruster voltage V (V)", thrusters).over(t),
        ));
    }
    let surfaces: Vec<Series> = tb
        .active_surfaces()
        .into_iter()
        .enumerate()
        .map(|(k, (name, c))| {
            Series::line(
                format!("{} δ", pretty(&name)),
                colour(k + 1),
                time_series(t, |i| c[i]),
            )
        })
        .collect();
    if !surfaces.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "deflection δ (deg)", surfaces).over(t),
        ));
    }
    let rotors: Vec<Series> = tb
        .actuators("_rpm")
        .into_iter()
        .enumerate()
        .map(|(k, (name, c))| {
            Series::line(
                format!("{} ω", pretty(&name)),
                colour(k + 4),
                time_series(t, |i| c[i]),
            )
        })
        .collect();
    if !rotors.is_empty() {
        inputs.push(shaded(
            Panel::new(TIME, "rotor speed ω (rpm)", rotors).over(t),
        ));
    }
    if !inputs.is_empty() {
        out.push(panel_figure(
            format!("{}-inputs", case.name),
            format!("{}: inputs", case.name),
            inputs,
        ));
    }

    let z = tb.col("z_m");
    let mut series = vec![Series::line(
        "altitude −z",
        colour(0),
        time_series(t, |i| -z[i]),
    )];
    series.extend(altitude_references(case, t_span.1));
    series.push(water_surface(t_span));
    let mut altitude = Panel::new(TIME, ALTITUDE, series).over(t);
    altitude.secondary = Some(Secondary {
        y_desc: "medium ζ (1 air, 0 water)".into(),
        range: (-0.05, 1.05),
        series: Series::line("medium ζ", colour(2), time_series(t, |i| zeta[i])),
    });
    out.push(panel_figure(
        format!("{}-altitude", case.name),
        format!("{}: altitude and medium", case.name),
        vec![altitude],
    ));

    let (mut xz, _) = xz_path_panel(case, ALTITUDE, 0);
    let x_span = span_of(tb.col("x_m"));
    xz.series.push(water_surface(x_span));
    out.push(panel_figure(
        format!("{}-path", case.name),
        format!("{}: path in the x-z plane", case.name),
        vec![xz],
    ));

    let x = tb.col("x_m");
    let theta = degrees(tb.col("theta_rad"));
    out.push(panel_figure(
        format!("{}-states", case.name),
        format!("{}: position and pitch", case.name),
        vec![
            shaded(
                Panel::new(
                    TIME,
                    NORTH,
                    vec![Series::line("north x", colour(0), time_series(t, |i| x[i]))],
                )
                .over(t),
            ),
            shaded(
                Panel::new(
                    TIME,
                    DEPTH,
                    vec![Series::line(
                        "depth z",
                        colour(1),
                        time_series(t, |i| -z[i]),
                    )],
                )
                .depth()
                .over(t),
            ),
            shaded(
                Panel::new(
                    TIME,
                    "pitch θ (deg)",
                    vec![Series::line(
                        "pitch θ",
                        colour(3),
                        time_series(t, |i| theta[i]),
                    )],
                )
                .over(t),
            ),
        ],
    ));
}

// ---------------------------------------------------------------------------------------------
// Drawing

/// A PNG under a temporary name ending in `.png` (the encoder picks the format from the
/// extension), removed on drop unless committed.
struct PendingPng {
    temp: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl PendingPng {
    fn new(dest: &Path) -> Self {
        let name = dest.file_name().and_then(|n| n.to_str()).unwrap_or("plot");
        let temp = dest.with_file_name(format!(".{name}.partial-{}.png", std::process::id()));
        PendingPng {
            temp,
            dest: dest.to_path_buf(),
            done: false,
        }
    }

    fn commit(mut self) -> Result<(), OutputError> {
        std::fs::rename(&self.temp, &self.dest).map_err(|e| {
            OutputError::io(&self.temp, format!("rename to {}", self.dest.display()), e)
        })?;
        self.done = true;
        Ok(())
    }
}

impl Drop for PendingPng {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

fn draw_error<E: std::error::Error + Send + Sync>(
    path: &Path,
    e: DrawingAreaErrorKind<E>,
) -> OutputError {
    OutputError::io(path, "draw", std::io::Error::other(e.to_string()))
}

fn write_figure(plots: &Path, fig: &Figure) -> Result<WrittenFigure, OutputError> {
    let svg = plots.join(format!("{}.svg", fig.stem));
    let png = plots.join(format!("{}.png", fig.stem));

    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, fig.size).into_drawing_area();
        draw_figure(&root, fig, Lines::Polylines).map_err(|e| draw_error(&svg, e))?;
        root.present().map_err(|e| draw_error(&svg, e))?;
    }
    let (pending, mut file) = PendingFile::create(&svg)?;
    file.write_all(text.as_bytes())
        .and_then(|_| file.flush())
        .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
    drop(file);
    pending.commit()?;

    let pending = PendingPng::new(&png);
    {
        let root = BitMapBackend::new(&pending.temp, fig.size).into_drawing_area();
        draw_figure(&root, fig, Lines::Segments).map_err(|e| draw_error(&png, e))?;
        root.present().map_err(|e| draw_error(&png, e))?;
    }
    pending.commit()?;
    Ok(WrittenFigure { png, svg })
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

const MARGIN: u32 = 12;
const MARGIN_RIGHT: u32 = 30;
const X_LABEL_AREA: u32 = 62;
const Y_LABEL_AREA: u32 = 96;
const TICK_FONT: u32 = 17;
const DESC_FONT: u32 = 20;
const LEGEND_FONT: u32 = 17;

/// How a line series reaches the backend.
#[derive(Clone, Copy, PartialEq)]
enum Lines {
    /// One polyline per series (SVG: `<polyline>` with a stroke width).
    Polylines,
    /// One two-point path per segment (bitmaps). plotters fills a thick polyline as one
    /// polygon with mitred joins whose inner corners are not limited, so a sharp turn between
    /// short segments (a rotor spinning up in one step) throws a spike across the chart;
    /// separate segments have no joins.
    Segments,
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    lines: Lines,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    // FontDesc::style keeps the regular glyphs (plotters 0.3.7); a new FontDesc loads bold.
    let title =
        TextStyle::from(FontDesc::new(FontFamily::SansSerif, 26.0, FontStyle::Bold)).color(&BLACK);
    let body = root.margin(8, 0, 0, 0).titled(&fig.title, title)?;
    match &fig.body {
        Body::Panels(panels) => {
            let areas = body.split_evenly((panels.len(), 1));
            for (area, panel) in areas.iter().zip(panels) {
                draw_panel(area, panel, lines)?;
            }
        }
        Body::Track3d(series) => draw_track3d(&body, series, lines)?,
    }
    Ok(())
}

/// A tick label for a value on an axis spanning `span`: as many decimals as the tick spacing
/// needs, trailing zeros dropped.
fn tick(v: f64, span: f64) -> String {
    let step = span / 8.0;
    let decimals = if step > 0.0 && step.is_finite() {
        (1.0 - step.log10().floor()).clamp(0.0, 8.0) as usize
    } else {
        3
    };
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    }
    if s == "-0" { "0".to_owned() } else { s }
}

/// `[lo, hi]` widened by `pad` of its span on each side; a flat range is opened around its
/// value.
fn padded((lo, hi): (f64, f64), pad: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    // Spans below 1e-6 of the plotted unit (m, deg, V, rpm) or of the values are rounding
    // noise (a roll of 1e-12 deg in a pitch step): drawn flat, not magnified to fill the panel.
    if span <= 1e-6 * lo.abs().max(hi.abs()).max(1.0) {
        let d = (0.1 * lo.abs()).max(1.0);
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

fn data_span<'a>(points: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    points
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// The axis ranges of a panel and where its legend goes.
struct Ranges {
    x: (f64, f64),
    y: (f64, f64),
    secondary: (f64, f64),
    legend: SeriesLabelPosition,
}

impl Panel {
    /// The axis ranges for a plotting area of `w` × `h` pixels, with room for the legend in a
    /// corner free of data: the emptiest corner when one is empty, else space made above the
    /// data (below it on a depth axis).
    fn ranges(&self, w: f64, h: f64) -> Ranges {
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let mut xr = self
            .x_range
            .unwrap_or_else(|| padded(data_span(all().map(|p| &p.0)), 0.04));
        let mut yr = self
            .y_range
            .unwrap_or_else(|| padded(data_span(all().map(|p| &p.1)), 0.06));
        if self.equal_aspect {
            let (sx, sy) = (xr.1 - xr.0, yr.1 - yr.0);
            if sx / w > sy / h {
                let grow = sx / w * h - sy;
                yr = (yr.0 - grow / 2.0, yr.1 + grow / 2.0);
            } else {
                let grow = sy / h * w - sx;
                xr = (xr.0 - grow / 2.0, xr.1 + grow / 2.0);
            }
        }
        let (legend_w, legend_h) = self.legend_size();
        let (fw, fh) = ((legend_w / w).min(0.9), (legend_h / h).min(0.9));
        let corners = [
            (
                SeriesLabelPosition::UpperRight,
                1.0 - fw,
                1.0,
                1.0 - fh,
                1.0,
            ),
            (SeriesLabelPosition::UpperLeft, 0.0, fw, 1.0 - fh, 1.0),
            (SeriesLabelPosition::LowerRight, 1.0 - fw, 1.0, 0.0, fh),
            (SeriesLabelPosition::LowerLeft, 0.0, fw, 0.0, fh),
        ];
        let mut sr = self.secondary.as_ref().map_or((0.0, 1.0), |sec| sec.range);
        let normalised = self.normalised_samples(xr, yr, sr);
        let count = |&(_, x0, x1, y0, y1): &(SeriesLabelPosition, f64, f64, f64, f64)| {
            normalised
                .iter()
                .filter(|(x, y)| *x >= x0 && *x <= x1 && *y >= y0 && *y <= y1)
                .count()
        };
        let counts: Vec<usize> = corners.iter().map(count).collect();
        let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
        if counts[best] == 0 || self.equal_aspect || self.y_range.is_some() {
            return Ranges {
                x: xr,
                y: yr,
                secondary: sr,
                legend: corners[best].0.clone(),
            };
        }
        // Both vertical axes grow alike, so the secondary series also leaves the room free.
        let grow = 1.0 / (1.0 - fh.min(0.5));
        let legend = if self.y_axis == YAxis::Depth {
            // Below the data: a depth axis should not reach into the air.
            yr.0 = yr.1 - (yr.1 - yr.0) * grow;
            sr.0 = sr.1 - (sr.1 - sr.0) * grow;
            SeriesLabelPosition::LowerRight
        } else {
            yr.1 = yr.0 + (yr.1 - yr.0) * grow;
            sr.1 = sr.0 + (sr.1 - sr.0) * grow;
            SeriesLabelPosition::UpperRight
        };
        Ranges {
            x: xr,
            y: yr,
            secondary: sr,
            legend,
        }
    }

    fn legend_size(&self) -> (f64, f64) {
        let mut labels: Vec<&str> = self.series.iter().map(|s| s.label.as_str()).collect();
        if let Some(sec) = &self.secondary {
            labels.push(&sec.series.label);
        }
        if let Some((label, _)) = &self.shading {
            labels.push(label);
        }
        let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
        let w = 60.0 + 0.6 * LEGEND_FONT as f64 * chars as f64;
        let h = 20.0 + labels.len() as f64 * (LEGEND_FONT as f64 + 8.0);
        (w, h)
    }

    /// The lines of the panel sampled every 1 % of the panel size, in the unit square of
    /// the ranges, to find a corner where the legend hides no data.
    fn normalised_samples(
        &self,
        xr: (f64, f64),
        yr: (f64, f64),
        sr: (f64, f64),
    ) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut add = |points: &[(f64, f64)], yr: (f64, f64)| {
            let unit =
                |&(x, y): &(f64, f64)| ((x - xr.0) / (xr.1 - xr.0), (y - yr.0) / (yr.1 - yr.0));
            let mut previous: Option<(f64, f64)> = None;
            for p in points.iter().map(unit) {
                if let Some(a) = previous {
                    let steps = ((p.0 - a.0).hypot(p.1 - a.1) / 0.01)
                        .ceil()
                        .clamp(1.0, 200.0);
                    for k in 1..steps as usize {
                        let f = k as f64 / steps;
                        out.push((a.0 + f * (p.0 - a.0), a.1 + f * (p.1 - a.1)));
                    }
                }
                out.push(p);
                previous = Some(p);
            }
        };
        for s in &self.series {
            add(&s.points, yr);
        }
        if let Some(sec) = &self.secondary {
            add(&sec.series.points, sr);
        }
        out
    }
}

fn line_style(s: &Series) -> ShapeStyle {
    ShapeStyle {
        color: s.colour.to_rgba(),
        filled: false,
        stroke_width: s.width,
    }
}

fn legend_line(s: &Series) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> + use<> {
    let style = line_style(s);
    move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    lines: Lines,
) -> DrawResult<DB> {
    let right = if p.secondary.is_some() {
        Y_LABEL_AREA
    } else {
        0
    };
    let (w, h) = area.dim_in_pixel();
    let plot_w = w
        .saturating_sub(MARGIN + MARGIN_RIGHT + Y_LABEL_AREA + right)
        .max(50) as f64;
    let plot_h = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(50) as f64;
    let r = p.ranges(plot_w, plot_h);
    let y_labels = ((plot_h / 45.0) as usize).clamp(3, 10);
    let chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .right_y_label_area_size(right)
        .build_cartesian_2d(r.x.0..r.x.1, r.y.0..r.y.1)?;
    match &p.secondary {
        None => {
            let mut chart = chart;
            draw_primary(&mut chart, p, &r, y_labels, lines)?;
            draw_legend(&mut chart, r.legend)
        }
        Some(sec) => {
            // The secondary coordinates take the right label area only if set before the
            // mesh is drawn; after, the primary axis would label both sides.
            let sr = r.secondary;
            let mut chart = chart.set_secondary_coord(r.x.0..r.x.1, sr.0..sr.1);
            draw_primary(&mut chart, p, &r, y_labels, lines)?;
            let sspan = sr.1 - sr.0;
            let s_fmt = |v: &f64| tick(*v, sspan);
            chart
                .configure_secondary_axes()
                .y_desc(sec.y_desc.as_str())
                .axis_desc_style((FONT, DESC_FONT))
                .label_style((FONT, TICK_FONT))
                .y_label_formatter(&s_fmt)
                .y_labels(y_labels)
                .axis_style(RGBColor(60, 60, 60))
                .draw()?;
            let s = &sec.series;
            let style = line_style(s);
            let anno = match lines {
                Lines::Polylines => {
                    chart.draw_secondary_series(LineSeries::new(s.points.iter().copied(), style))?
                }
                Lines::Segments => chart.draw_secondary_series(
                    s.points
                        .windows(2)
                        .map(|w| PathElement::new(vec![w[0], w[1]], style)),
                )?,
            };
            anno.label(s.label.as_str()).legend(legend_line(s));
            draw_legend(&mut chart, r.legend)
        }
    }
}

type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The grid, axes, shading and series of the primary coordinates.
fn draw_primary<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart2d<'a, DB>,
    p: &Panel,
    r: &Ranges,
    y_labels: usize,
    lines: Lines,
) -> DrawResult<DB> {
    let (xspan, yspan) = (r.x.1 - r.x.0, r.y.1 - r.y.0);
    let x_fmt = |v: &f64| tick(*v, xspan);
    let y_fmt = |v: &f64| match p.y_axis {
        YAxis::Plain => tick(*v, yspan),
        YAxis::Depth => tick(-*v, yspan),
    };
    chart
        .configure_mesh()
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .axis_desc_style((FONT, DESC_FONT))
        .label_style((FONT, TICK_FONT))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(10)
        .y_labels(y_labels)
        .max_light_lines(4)
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(240, 240, 240))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    if let Some((label, intervals)) = &p.shading {
        let style = AIR_SHADE.mix(0.7).filled();
        let (y0, y1) = r.y;
        chart
            .draw_series(
                intervals
                    .iter()
                    .map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], style)),
            )?
            .label(label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 24, y + 7)], style));
    }
    for s in &p.series {
        let style = line_style(s);
        let anno = match lines {
            Lines::Polylines => {
                chart.draw_series(LineSeries::new(s.points.iter().copied(), style))?
            }
            Lines::Segments => chart.draw_series(
                s.points
                    .windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], style)),
            )?,
        };
        anno.label(s.label.as_str()).legend(legend_line(s));
        if s.markers {
            chart.draw_series(
                s.points
                    .iter()
                    .map(|&pt| Circle::new(pt, 5, s.colour.filled())),
            )?;
        }
    }
    Ok(())
}

/// Tracks in a 3-D box: plotters' x ← east y, its vertical ← −z (drawn up, ticks showing
/// z), its depth axis ← north x.
fn draw_track3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    lines: Lines,
) -> DrawResult<DB> {
    let all = || series.iter().flat_map(|s| s.points3.iter());
    let er = padded(data_span(all().map(|p| &p.0)), 0.04);
    let hr = padded(data_span(all().map(|p| &p.1)), 0.1);
    let nr = padded(data_span(all().map(|p| &p.2)), 0.04);
    let mut chart = ChartBuilder::on(area)
        .margin(30)
        .margin_top(10)
        .build_cartesian_3d(er.0..er.1, hr.0..hr.1, nr.0..nr.1)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.6;
        pb.pitch = 0.35;
        pb.scale = 0.8;
        pb.into_matrix()
    });
    let (espan, hspan, nspan) = (er.1 - er.0, hr.1 - hr.0, nr.1 - nr.0);
    let e_fmt = |v: &f64| tick(*v, espan);
    let h_fmt = |v: &f64| tick(-*v, hspan);
    let n_fmt = |v: &f64| tick(*v, nspan);
    chart
        .configure_axes()
        .label_style((FONT, 15))
        .x_formatter(&e_fmt)
        .y_formatter(&h_fmt)
        .z_formatter(&n_fmt)
        .x_labels(6)
        .y_labels(5)
        .z_labels(6)
        .light_grid_style(RGBColor(238, 238, 238))
        .bold_grid_style(RGBColor(200, 200, 200))
        .max_light_lines(2)
        .draw()?;
    // Seen from this projection, east runs along the front-left bottom edge (z = max), north
    // along the front-right one (x = max) and the vertical axis stands at x = min, z = max.
    let desc = TextStyle::from((FONT, DESC_FONT).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let axis_titles = [
        (
            EAST,
            (
                (er.0 + er.1) / 2.0,
                hr.0 - 0.12 * hspan,
                nr.1 + 0.25 * nspan,
            ),
        ),
        (
            NORTH,
            (
                er.1 + 0.25 * espan,
                hr.0 - 0.12 * hspan,
                (nr.0 + nr.1) / 2.0,
            ),
        ),
        (DEPTH, (er.0, hr.1 + 0.1 * hspan, nr.1)),
    ];
    chart.draw_series(
        axis_titles
            .iter()
            .map(|&(text, pos)| Text::new(text, pos, desc.clone())),
    )?;
    for s in series {
        let style = line_style(s);
        let anno = match lines {
            Lines::Polylines => {
                chart.draw_series(LineSeries::new(s.points3.iter().copied(), style))?
            }
            Lines::Segments => chart.draw_series(
                s.points3
                    .windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], style)),
            )?,
        };
        anno.label(s.label.as_str()).legend(legend_line(s));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    at: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(at)
        .margin(12)
        .label_font((FONT, LEGEND_FONT))
        .background_style(WHITE.mix(0.88))
        .border_style(RGBColor(150, 150, 150))
        .draw()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_series_keeps_extremes_and_respects_the_cap() {
        let n = 30_001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        // A single spike must survive the thinning.
        let y = |i: usize| {
            if i == 12_345 {
                10.0
            } else {
                (i as f64 * 0.001).sin()
            }
        };
        let pts = time_series(&t, y);
        assert!(pts.len() <= MAX_POINTS_PER_SERIES);
        assert!(pts.iter().any(|p| p.1 == 10.0));
        assert_eq!(pts[0], (0.0, 0.0));
        assert_eq!(pts.last().unwrap().0, t[n - 1]);
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn paths_are_thinned_and_keep_the_last_point() {
        for n in [1, 2, 4999, 5000, 5001, 30_001] {
            let idx: Vec<usize> = path_indices(n).collect();
            assert!(idx.len() <= MAX_POINTS_PER_SERIES, "{n}: {}", idx.len());
            assert_eq!(idx[0], 0);
            assert_eq!(*idx.last().unwrap(), n - 1);
            assert!(idx.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn heading_is_unwrapped() {
        let psi = [3.0, 3.1, -3.1, -3.0, 3.1];
        let d = unwrapped_degrees(&psi);
        assert!(d.windows(2).all(|w| (w[1] - w[0]).abs() < 30.0), "{d:?}");
        assert!((d[2] - (std::f64::consts::TAU - 3.1).to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn air_intervals_follow_zeta() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let zeta = [0.0, 1.0, 1.0, 0.0, 0.0, 1.0];
        assert_eq!(air_intervals(&t, &zeta), vec![(1.0, 3.0), (5.0, 5.0)]);
    }

    #[test]
    fn ticks_have_the_decimals_the_spacing_needs() {
        assert_eq!(tick(25.0, 200.0), "25");
        assert_eq!(tick(0.25, 2.0), "0.25");
        assert_eq!(tick(0.30000000000000004, 2.0), "0.3");
        assert_eq!(tick(-0.0, 10.0), "0");
        assert_eq!(tick(-1e-12, 10.0), "0");
    }
}
