//! The standard output through the library: a custom `Driver` run by `simulate` into
//! `scenario::CaseWriter` and `scenario::RunSummary` gives a directory that `acutus plot` draws,
//! and a shipped scenario written that way is byte for byte what `Scenario::run` writes.

use acutus::config::{Overrides, ScenarioKind, load_vehicle};
use acutus::math::EulerZyx;
use acutus::nalgebra::Vector3;
use acutus::output::STATE_COLUMNS;
use acutus::scenario::{
    CaseWriter, Driver, Plan, RunSettings, RunSummary, Scenario, TrackMetrics, actuator_columns,
    case_metrics, simulate,
};
use acutus::vehicle::{Inputs, State, StateVector, Vehicle};
use serde_json::{Map, Value, json};
use std::ffi::OsStr;
use std::path::Path;

use super::cli::acutus;
use super::plots::{Expect, check_figures};

/// A rudder step at 5 s under constant thrust, with the rudder command as an extra column.
struct RudderStep {
    base: Inputs,
    rudder: usize,
}

impl RudderStep {
    fn new(vehicle: &Vehicle) -> Self {
        let mut base = Inputs::default();
        base.set_thruster_v(vehicle, "main", 12.0).unwrap();
        Self {
            base,
            rudder: vehicle.surface_index("rudder").unwrap(),
        }
    }

    fn rudder_rad(t: f64) -> f64 {
        if t < 5.0 { 0.0 } else { 0.2 }
    }
}

impl Driver for RudderStep {
    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        let mut u = self.base;
        u.surfaces_rad[self.rudder] = Self::rudder_rad(t);
        u
    }

    fn extra_columns(&self) -> Vec<String> {
        vec!["rudder_cmd_deg".into()]
    }

    fn extras(&self, t: f64, _x: &StateVector, _inputs: &Inputs, out: &mut [f64]) {
        out[0] = Self::rudder_rad(t).to_degrees();
    }
}

#[test]
fn a_custom_driver_written_by_the_standard_writer_is_plotted_by_acutus_plot() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let vehicle = load_vehicle(&root.join("data/vehicles/acutus/vehicle.toml")).unwrap();
    let settings = RunSettings::default()
        .with_duration_s(10.0)
        .unwrap()
        .with_decimation(10)
        .unwrap();
    let x0 = State::at_rest(Vector3::new(0.0, 0.0, 3.0), EulerZyx::default()).to_vector();
    // A directory that does not exist yet: the writer creates it.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("custom");

    let mut driver = RudderStep::new(&vehicle);
    let mut csv =
        CaseWriter::create(&dir, &vehicle, "rudder-step", &driver.extra_columns()).unwrap();
    let mut track = TrackMetrics::default();
    let run = simulate(
        &vehicle,
        &settings,
        &x0,
        &mut driver,
        &mut (&mut csv, &mut track),
    );
    let outcome = csv.finish(run).unwrap();
    assert_eq!(outcome.steps, 1000);

    let mut summary = RunSummary::new("custom", ScenarioKind::Schedule, vehicle.name(), &settings);
    let mut own = Map::new();
    own.insert("rudder_step_time_s".into(), json!(5.0));
    summary.push_case(
        "rudder-step",
        json!({ "rudder_deg": 0.2f64.to_degrees() }),
        case_metrics(own, &track, &outcome),
    );
    let written = summary.write(&dir).unwrap();

    // The CSV: the standard header, then one row every 10th step and at t0.
    let text = std::fs::read_to_string(dir.join("rudder-step.csv")).unwrap();
    let mut lines = text.lines();
    let mut header: Vec<String> = STATE_COLUMNS.iter().map(|s| s.to_string()).collect();
    header.extend(actuator_columns(&vehicle));
    header.push("rudder_cmd_deg".into());
    assert_eq!(lines.next().unwrap(), header.join(","));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 101);
    assert!(rows[100].starts_with("10.0,"), "{}", rows[100]);
    let last_cmd = format!(",{}", 0.2f64.to_degrees());
    assert!(rows[100].ends_with(&last_cmd), "{}", rows[100]);

    // The summary: the runner's keys, in its order.
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert_eq!(text, serde_json::to_string_pretty(&written).unwrap() + "\n");
    // (serde_json's default parser may round a float's last digit: read the keys only.)
    let on_disk: Value = serde_json::from_str(&text).unwrap();
    let keys: Vec<&str> = on_disk
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "scenario",
            "kind",
            "vehicle",
            "integrator",
            "dt_s",
            "duration_s",
            "input_timing",
            "cases"
        ]
    );
    assert_eq!(on_disk["kind"], "schedule");
    assert_eq!(on_disk["vehicle"], vehicle.name());
    assert_eq!(on_disk["integrator"], "rk4");
    assert_eq!(on_disk["input_timing"], "held");
    let case = &on_disk["cases"][0];
    let keys: Vec<&str> = case
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys, ["name", "parameters", "metrics", "csv"]);
    assert_eq!(case["csv"], "rudder-step.csv");
    let metrics = &case["metrics"];
    assert_eq!(metrics["rudder_step_time_s"], 5.0);
    assert_eq!(metrics["steps"], 1000);
    assert_eq!(metrics["final_state"]["t_s"], 10.0);
    assert!(metrics["min_depth_m"].is_number(), "{metrics}");

    let o = acutus([OsStr::new("plot"), dir.as_os_str()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    check_figures(
        &dir.join("plots"),
        "rudder-step",
        &[
            Expect {
                figure: "path",
                texts: &[
                    "rudder-step: path in the x-z plane",
                    "north x (m)",
                    "depth z (m, down)",
                ],
                // one line each: no legend, so no line counted by its legend sample
                series: 0,
            },
            Expect {
                figure: "depth",
                texts: &["rudder-step: depth", "time t (s)", "depth z (m, down)"],
                series: 0,
            },
        ],
    );
    // Nothing but the run's files and its figures.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["plots", "rudder-step.csv", "summary.json"]);
}

#[test]
fn a_shipped_schedule_written_through_the_public_types_is_what_the_runner_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(
        &root.join("data/scenarios/buoyant-ascent.toml"),
        &Overrides::default(),
    )
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    // A directory inside the temporary one, which also receives the run's lock file.
    let by_runner = tmp.path().join("run");
    scenario.run(&by_runner).unwrap();

    let by_hand = tempfile::tempdir().unwrap();
    let settings = scenario.settings();
    let mut summary = RunSummary::new(
        scenario.name(),
        scenario.kind(),
        scenario.vehicle_path().display().to_string(),
        settings,
    );
    for case in scenario.cases() {
        let Plan::Schedule(schedule) = case.plan() else {
            panic!("a schedule scenario has schedule cases");
        };
        let mut driver = schedule.clone();
        let v = scenario.vehicle();
        let mut csv =
            CaseWriter::create(by_hand.path(), v, case.name(), &driver.extra_columns()).unwrap();
        let mut track = TrackMetrics::default();
        let x0 = scenario.initial().to_vector();
        let run = simulate(v, settings, &x0, &mut driver, &mut (&mut csv, &mut track));
        let outcome = csv.finish(run).unwrap();
        let metrics = case_metrics(Map::new(), &track, &outcome);
        summary.push_case(case.name(), case.parameters().clone(), metrics);
    }
    summary.write(by_hand.path()).unwrap();

    for file in ["buoyant-ascent.csv", "summary.json"] {
        let a = std::fs::read(by_runner.join(file)).unwrap();
        let b = std::fs::read(by_hand.path().join(file)).unwrap();
        assert!(a == b, "{file} differs");
    }
}

#[test]
fn names_that_would_leave_the_directory_are_refused_and_nothing_is_written() {
    let vehicle = acutus::fixtures::buoyant_cylinder();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    for bad in ["../escape", "a/b", ".hidden", ""] {
        let e = CaseWriter::create(&dir, &vehicle, bad, &[] as &[&str]).unwrap_err();
        assert!(
            matches!(&e, acutus::output::OutputError::UnsafeName { name, .. } if name == bad),
            "{e:?}"
        );
        assert!(e.to_string().contains(&format!("{bad:?}")), "{e}");
        let mut summary = RunSummary::new(
            "ok",
            ScenarioKind::Schedule,
            "cylinder",
            &RunSettings::default(),
        );
        summary.push_case(bad, json!({}), json!({}));
        assert!(summary.write(&dir).is_err());
        let summary = RunSummary::new(
            bad,
            ScenarioKind::Schedule,
            "cylinder",
            &RunSettings::default(),
        );
        assert!(summary.write(&dir).is_err());
    }
    assert!(!dir.exists());
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}
