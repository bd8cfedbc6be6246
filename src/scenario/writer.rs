//! The standard output of a run, as `acutus run` writes it and `acutus plot` reads it: each
//! case's time series `DIR/<case>.csv` ([`CaseWriter`], an [`Observer`]) and the run's
//! `DIR/summary.json` ([`RunSummary`]), with the rows and metrics they hold ([`state_row`],
//! [`actuator_columns`], [`case_metrics`]).
//!
//! [`Scenario::run`](super::Scenario::run) writes through these types, and so can a program
//! with a [`Driver`](super::Driver) of its own, run by [`simulate`](super::simulate): its
//! directory then plots like a shipped scenario's. The files go through
//! [`crate::output`]: the column names of `output::schema`, the [`CsvRecorder`] and
//! [`write_json`], each file under a temporary name until complete.

use super::metrics::TrackMetrics;
use super::runner::{Observer, RunError, RunOutcome, Sample};
use super::settings::Integrator;
use super::settings::RunSettings;
use crate::config::{InputTiming, ScenarioKind, is_safe_name};
use crate::output::{CsvRecorder, OutputError, STATE_COLUMNS, schema, write_json};
use crate::vehicle::{State, StateVector, Vehicle};
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};

/// Writes one case's time series to `DIR/<case>.csv` as the runner does: per recorded sample
/// (`Sample::record`), the 14 [`STATE_COLUMNS`] ([`state_row`]), the vehicle's
/// [`actuator_columns`] and the driver's extra columns. The file is written under a temporary
/// name and appears whole or not at all: [`CaseWriter::finish`] names it after the run's
/// outcome, and a writer dropped unfinished leaves nothing behind.
///
/// A run of a custom driver that `acutus plot` can draw (kind `schedule`: its path and depth
/// figures):
///
/// ```
/// use acutus::config::ScenarioKind;
/// use acutus::nalgebra::Vector3;
/// use acutus::scenario::{
///     CaseWriter, Driver, RunSettings, RunSummary, TrackMetrics, case_metrics, simulate,
/// };
/// use acutus::vehicle::{Inputs, State, StateVector};
///
/// /// No command at all: the buoyant cylinder rises.
/// struct Idle;
///
/// impl Driver for Idle {
///     fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
///         Inputs::default()
///     }
/// }
///
/// fn main() -> Result<(), acutus::Error> {
///     let dir = tempfile::tempdir().unwrap();
///     let vehicle = acutus::fixtures::buoyant_cylinder();
///     let settings = RunSettings::default().with_duration_s(1.0)?;
///     let x0 = State::at_rest(Vector3::new(0.0, 0.0, 5.0), Default::default()).to_vector();
///
///     let mut driver = Idle;
///     let mut csv = CaseWriter::create(dir.path(), &vehicle, "rise", &driver.extra_columns())?;
///     let mut track = TrackMetrics::default();
///     let run = simulate(&vehicle, &settings, &x0, &mut driver, &mut (&mut csv, &mut track));
///     let outcome = csv.finish(run)?;
///
///     let kind = ScenarioKind::Schedule;
///     let mut summary = RunSummary::new("rise", kind, vehicle.name(), &settings);
///     let metrics = case_metrics(Default::default(), &track, &outcome);
///     summary.push_case("rise", serde_json::json!({}), metrics);
///     summary.write(dir.path())?;
///     assert!(dir.path().join("rise.csv").is_file());
///
///     // What `acutus plot DIR` draws.
///     let figures = acutus::output::plot::plot_dir(dir.path())?;
///     assert!(dir.path().join("plots/rise-depth.svg").is_file());
///     assert_eq!(figures.len(), 2); // rise-path, rise-depth
///     Ok(())
/// }
/// ```
pub struct CaseWriter<'v> {
    csv: CsvRecorder,
    row: Vec<f64>,
    vehicle: &'v Vehicle,
    diverged: PathBuf,
}

impl std::fmt::Debug for CaseWriter<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CaseWriter")
            .field("csv", &self.csv)
            .field("vehicle", &self.vehicle.name())
            .finish()
    }
}

impl<'v> CaseWriter<'v> {
    /// Opens `dir/<case>.csv` (under a temporary name) for `vehicle` and writes its header:
    /// the state columns, the vehicle's actuator columns, then `extra_columns` (the driver's
    /// [`Driver::extra_columns`](super::Driver::extra_columns), whose values each sample
    /// carries in `Sample::extras`).
    ///
    /// `dir` is created if missing. `case` must be a plain file stem (ASCII letters, digits,
    /// `_`, `-` and `.`, not starting with `.`: [`is_safe_name`]), so the file stays in `dir`;
    /// another name is [`OutputError::UnsafeName`] and nothing is created.
    pub fn create<S: AsRef<str>>(
        dir: &Path,
        vehicle: &'v Vehicle,
        case: &str,
        extra_columns: &[S],
    ) -> Result<Self, OutputError> {
        check_name(dir, case)?;
        create_dir(dir)?;
        let mut cols = actuator_columns(vehicle);
        cols.extend(extra_columns.iter().map(|c| c.as_ref().to_owned()));
        let csv = CsvRecorder::create(&dir.join(csv_name(case)), &cols)?;
        Ok(Self {
            row: Vec::with_capacity(csv.width()),
            csv,
            vehicle,
            diverged: dir.join(format!("{case}.diverged.csv")),
        })
    }

    /// Data rows written so far.
    pub fn rows(&self) -> u64 {
        self.csv.rows()
    }

    /// Ends the file after the run `run` returned and hands the run's result back: a run that
    /// completed commits `<case>.csv`; one whose physics failed ([`RunError::Sim`]) keeps its
    /// rows as `<case>.diverged.csv`; one whose observer failed removes the temporary file. An
    /// error committing the file is returned in place of the run's.
    pub fn finish(self, run: Result<RunOutcome, RunError>) -> Result<RunOutcome, RunError> {
        match run {
            Ok(outcome) => {
                self.csv.finish()?;
                Ok(outcome)
            }
            Err(RunError::Sim(e)) => {
                self.csv.finish_as(&self.diverged)?;
                Err(e.into())
            }
            Err(e) => Err(e),
        }
    }
}

impl Observer for CaseWriter<'_> {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        if !s.record {
            return Ok(());
        }
        self.row.clear();
        self.row.extend_from_slice(&state_row(s.t_s, s.x, s.zeta));
        for k in 0..self.vehicle.surfaces().len() {
            self.row.push(
                self.vehicle
                    .surface_deflection(k, s.x, s.inputs)
                    .to_degrees()
                    + 0.0,
            );
        }
        let rho = self.vehicle.environment().water_density_kg_m3;
        let v_b = State::from_vector(s.x).v_b_m_s;
        for (k, th) in self.vehicle.thrusters().iter().enumerate() {
            let c = self.vehicle.thruster_voltage(k, s.x, s.inputs);
            // A propeller's command is its shaft speed, written in rpm.
            let shown = match th.propeller() {
                Some(_) => c * 30.0 / std::f64::consts::PI,
                None => c,
            };
            self.row.push(shown + 0.0);
            self.row.push(th.thrust_torque(c, &v_b, rho).0 + 0.0);
        }
        for k in 0..self.vehicle.rotors().len() {
            self.row.push(
                self.vehicle.rotor_speed(k, s.x, s.inputs) * 30.0 / std::f64::consts::PI + 0.0,
            );
        }
        self.row.extend_from_slice(s.extras);
        self.csv.write_row(&self.row)
    }
}

/// The file name of a case's CSV, relative to the run's directory.
fn csv_name(case: &str) -> String {
    format!("{case}.csv")
}

/// Creates `dir` and its parents if missing.
fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, "create directory", e))
}

/// `name` as a file stem inside `dir`, or [`OutputError::UnsafeName`].
fn check_name(dir: &Path, name: &str) -> Result<(), OutputError> {
    if is_safe_name(name) {
        Ok(())
    } else {
        Err(OutputError::UnsafeName {
            dir: dir.to_path_buf(),
            name: name.to_owned(),
        })
    }
}

/// `DIR/summary.json` of a run: the scenario's name and kind, the vehicle, the settings and,
/// per case, its name, parameters, metrics and CSV, with the keys and in the order the runner
/// writes them (docs/output.md, "summary.json"):
///
/// ```text
/// scenario, kind, vehicle, integrator, dt_s, duration_s, input_timing,
/// cases[{name, parameters, metrics, csv}]
/// ```
///
/// `acutus plot` draws the figures of `kind` from it: a custom driver's time histories plot
/// as [`ScenarioKind::Schedule`] (path and depth), whose figures need only the CSV. See
/// [`CaseWriter`] for a whole run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    scenario: String,
    kind: ScenarioKind,
    vehicle: String,
    settings: RunSettings,
    cases: Vec<Value>,
}

impl RunSummary {
    /// A summary without cases. `scenario` names the run (the figures that gather every case
    /// of a `turning_circle` are named after it), `vehicle` the vehicle file used or, for a
    /// vehicle built in code, any label; `settings` are those the cases ran with.
    pub fn new(
        scenario: impl Into<String>,
        kind: ScenarioKind,
        vehicle: impl Into<String>,
        settings: &RunSettings,
    ) -> Self {
        Self {
            scenario: scenario.into(),
            kind,
            vehicle: vehicle.into(),
            settings: *settings,
            cases: Vec::new(),
        }
    }

    /// Adds a case written by a [`CaseWriter`] as `<name>.csv`, with the `parameters` that
    /// distinguish it (`{}` when none) and its `metrics` (see [`case_metrics`]).
    pub fn push_case(&mut self, name: &str, parameters: Value, metrics: Value) {
        self.cases.push(json!({
            "name": name,
            "parameters": parameters,
            "metrics": metrics,
            "csv": csv_name(name),
        }));
    }

    /// The summary as JSON.
    pub fn to_json(&self) -> Value {
        let s = &self.settings;
        let mut summary = json!({
            "scenario": self.scenario,
            "kind": self.kind.as_str(),
            "vehicle": self.vehicle,
            "integrator": s.integrator().to_string(),
            "dt_s": s.dt_s(),
            "duration_s": s.duration_s(),
            "input_timing": match s.input_timing() {
                InputTiming::Held => "held",
                InputTiming::Stage => "stage",
            },
            "cases": self.cases,
        });
        if let Integrator::Dopri5(tol) = s.integrator() {
            summary["rtol"] = json!(tol.rtol);
            summary["atol"] = json!(tol.atol);
        }
        summary
    }

    /// Writes `dir/summary.json` (pretty-printed, under a temporary name until complete;
    /// `dir` is created if missing) and returns what it wrote. The scenario's and every case's
    /// name must be file stems, as for [`CaseWriter::create`] ([`OutputError::UnsafeName`],
    /// nothing written), since `acutus plot` names its figures after them.
    pub fn write(&self, dir: &Path) -> Result<Value, OutputError> {
        check_name(dir, &self.scenario)?;
        for c in &self.cases {
            check_name(dir, c["name"].as_str().unwrap_or_default())?;
        }
        create_dir(dir)?;
        let summary = self.to_json();
        write_json(&dir.join("summary.json"), &summary)?;
        Ok(summary)
    }
}

/// A case's `metrics` as the runner writes them: the driver's own `metrics`, then each of the
/// `track` metrics they do not already hold, then `final_state` (the outcome's time and state,
/// keyed by the CSV column names, [`final_state_json`]), `steps` and, for Dormand-Prince,
/// `solver` (accepted and rejected steps, derivative calls); a negative zero anywhere is written
/// as 0.
pub fn case_metrics(
    metrics: Map<String, Value>,
    track: &TrackMetrics,
    outcome: &RunOutcome,
) -> Value {
    let mut map = metrics;
    if let Value::Object(t) = track.to_json() {
        for (k, v) in t {
            map.entry(k).or_insert(v);
        }
    }
    map.insert(
        "final_state".into(),
        final_state_json(outcome.t_s, &outcome.state),
    );
    map.insert("steps".into(), json!(outcome.steps));
    if let Some(a) = outcome.adaptive {
        map.insert(
            "solver".into(),
            json!({
                "accepted_steps": a.accepted,
                "rejected_steps": a.rejected,
                "derivative_evaluations": a.evaluations,
            }),
        );
    }
    let mut metrics = Value::Object(map);
    positive_zeros(&mut metrics);
    metrics
}

/// CSV columns after the 14 state columns: each surface's applied deflection (`<name>_deg`:
/// the command after limiting, or the servo's state within the limits), each thruster's
/// applied voltage (`<name>_v`; a propeller's shaft speed, `<name>_rpm`) and thrust on the body
/// (`<name>_thrust_n`) and each rotor's speed (`<name>_rpm`).
pub fn actuator_columns(vehicle: &Vehicle) -> Vec<String> {
    let mut cols: Vec<String> = vehicle
        .surfaces()
        .iter()
        .map(|s| schema::SURFACE_DEFLECTION.column(s.name()))
        .collect();
    for t in vehicle.thrusters() {
        let command = match t.propeller() {
            Some(_) => schema::PROPELLER_SPEED,
            None => schema::THRUSTER_VOLTAGE,
        };
        cols.push(command.column(t.name()));
        cols.push(schema::THRUSTER_THRUST.column(t.name()));
    }
    for r in vehicle.rotors() {
        cols.push(schema::ROTOR_SPEED.column(r.name()));
    }
    cols
}

/// The 14 state columns of a sample: t, NED position, ZYX Euler angles, ν, ζ.
pub fn state_row(t_s: f64, x: &StateVector, zeta: f64) -> [f64; 14] {
    let s = State::from_vector(x);
    let e = s.euler();
    let nu = s.nu();
    // `+ 0.0` turns a negative zero (asin(-0.0), for example) into 0.0 for the reader.
    [
        t_s, s.p_n_m.x, s.p_n_m.y, s.p_n_m.z, e.roll, e.pitch, e.yaw, nu[0], nu[1], nu[2], nu[3],
        nu[4], nu[5], zeta,
    ]
    .map(|v| v + 0.0)
}

/// Rewrites every -0.0 in a JSON tree as 0.0 (a sign on zero means nothing to a reader).
fn positive_zeros(v: &mut Value) {
    match v {
        Value::Number(n)
            if n.as_f64() == Some(0.0) && n.as_f64().is_some_and(f64::is_sign_negative) =>
        {
            *v = json!(0.0);
        }
        Value::Array(a) => a.iter_mut().for_each(positive_zeros),
        Value::Object(o) => o.values_mut().for_each(positive_zeros),
        _ => {}
    }
}

/// The state as a JSON object keyed by the CSV column names.
pub fn final_state_json(t_s: f64, x: &StateVector) -> Value {
    let row = state_row(t_s, x, f64::NAN);
    let mut m = serde_json::Map::new();
    for (name, v) in STATE_COLUMNS.iter().zip(row.iter()).take(13) {
        m.insert((*name).to_string(), json!(v));
    }
    Value::Object(m)
}
