//! Scenarios: validated runtime descriptions of what to run, the runner (event loop), the
//! manoeuvres and their metrics.
//!
//! Owns [`Scenario`] (a validated scenario file: settings, vehicle, initial state, cases; built
//! only by validating, in `build`, one function per kind), [`RunSettings`], the drivers of each
//! kind and the runner that steps them, and the standard output of a run ([`CaseWriter`],
//! [`RunSummary`]: the case CSVs and `summary.json`, for the shipped kinds and for a custom
//! [`Driver`] alike). Reads the parsed files of `crate::config`, steps the `crate::vehicle`
//! and writes through `crate::output`; default paths are the caller's (the CLI passes them in
//! [`Overrides`]).

mod adaptive;
mod build;
mod events;
mod flight;
pub mod imo;
mod manoeuvre;
mod metrics;
mod rating;
mod response;
mod runner;
mod schedule;
mod settings;
mod signal;
mod transition;
mod writer;

pub use crate::math::fit_circle;
pub use events::{EVENT_CAPACITY, EventLog};
pub use flight::{FLIGHT_BUFFER_CAPACITY, Flight, LOOPS};
pub use manoeuvre::{SurfaceMask, TurningCircle, Zigzag};
pub use metrics::{TURN_WINDOW_CAPACITY, TrackMetrics, TurnSample, TurnTrack};
pub use rating::{DepthRating, RatingLog};
pub use response::{LoopResponse, loop_metrics};
pub use runner::{
    Driver, EVENT_TOLERANCE_S, Flow, NoObserver, Observer, RunError, RunOutcome, Sample, SimError,
    StopReason, simulate,
};
pub use schedule::{ActuatorSchedule, PiecewiseLinear, Schedule};
pub use settings::{Integrator, RunSettings, SettingsError};
pub use signal::{Breakpoints, Signal};
pub use transition::{ArmMotion, Arms, Phase, PhaseKind, Transition, Until};
pub use writer::{
    CaseWriter, RunSummary, actuator_columns, case_metrics, final_state_json, state_row,
};

use crate::config::{ConfigError, Overrides, ScenarioKind, Source, VehicleFile};
use crate::integrator::Method;
use crate::output::{DirKind, Outcome, OutputError, replace_dir};
use crate::vehicle::{State, Vehicle};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// One case of a scenario: its name, parameters (for the summary) and driver. Built by the
/// scenario's validation.
#[derive(Debug, Clone)]
pub struct Case {
    name: String,
    parameters: Value,
    plan: Plan,
}

impl Case {
    /// Case name (CSV file stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Parameters that distinguish the case, for `summary.json`.
    pub fn parameters(&self) -> &Value {
        &self.parameters
    }

    /// What drives it.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }
}

/// What a case does, by kind.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Plan {
    /// Open-loop schedule (kinds `schedule` and `pitch`).
    Schedule(Schedule),
    /// Zigzag.
    Zigzag(Zigzag),
    /// Turning circle.
    TurningCircle(TurningCircle),
    /// Flight with the vehicle's autopilot (kinds `hover` and `flight`).
    Flight(Box<Flight>),
    /// Phases underwater, at the surface and in flight.
    Transition(Box<Transition>),
}

impl Plan {
    /// The open-loop commands under the plan's own logic, where it has them (not a flight's
    /// autopilot or a transition's phases).
    pub(crate) fn base_mut(&mut self) -> Option<&mut schedule::ActuatorSchedule> {
        match self {
            Plan::Schedule(s) => Some(s.actuators_mut()),
            Plan::Zigzag(z) => Some(z.base_mut()),
            Plan::TurningCircle(t) => Some(t.base_mut()),
            Plan::Flight(_) | Plan::Transition(_) => None,
        }
    }
}

/// A validated scenario, ready to run: built only by validating a file
/// ([`Scenario::load`], [`Scenario::from_source`], [`Scenario::from_source_with_vehicle`]), and
/// changed afterwards only in ways no check depends on.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    kind: ScenarioKind,
    vehicle_path: PathBuf,
    vehicle: VehicleFile,
    settings: RunSettings,
    initial: State,
    cases: Vec<Case>,
    stop_at_max_depth: bool,
}

/// What one case produced.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// The case's name.
    pub name: String,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// Metrics for `summary.json`.
    pub metrics: Value,
}

impl Scenario {
    /// Reads a scenario file and its vehicle, applies the overrides and validates everything.
    /// A file without a `vehicle` key flies `overrides.default_vehicle` (an error without one).
    pub fn load(path: &Path, overrides: &Overrides) -> Result<Self, ConfigError> {
        build::load(path, overrides)
    }

    /// [`Scenario::load`] on a scenario already in memory (tests, fuzzing): the same parsing,
    /// checks and messages. The source's path names the file in messages, and the scenario's
    /// `vehicle` is resolved relative to it; the vehicle and its tables are read from disk.
    ///
    /// ```
    /// use acutus::config::{Overrides, Source};
    /// use acutus::scenario::Scenario;
    /// use std::path::Path;
    ///
    /// // Placed beside the shipped scenarios, so that `vehicle` resolves against the data.
    /// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenarios/in-memory.toml");
    /// let text = r#"
    /// kind = "schedule"
    /// vehicle = "../vehicles/cylinder/vehicle.toml"
    /// dt_s = 0.01
    /// duration_s = 1.0
    /// "#;
    /// let scenario = Scenario::from_source(
    ///     &Source::from_text(&path, text.to_string()),
    ///     &Overrides::default(),
    /// )?;
    /// assert_eq!(scenario.name(), "in-memory");
    /// assert_eq!(scenario.total_steps(), 100);
    ///
    /// let bad = text.replace("dt_s = 0.01", "dt_s = -1");
    /// let e = Scenario::from_source(&Source::from_text(&path, bad), &Overrides::default())
    ///     .unwrap_err();
    /// assert!(e.to_string().ends_with("in-memory.toml:4: dt_s must be > 0, got -1"), "{e}");
    /// # Ok::<(), acutus::config::ConfigError>(())
    /// ```
    pub fn from_source(src: &Source, overrides: &Overrides) -> Result<Self, ConfigError> {
        build::from_source(src, overrides, None)
    }

    /// [`Scenario::from_source`] on a vehicle already built (a variant assembled in code): the
    /// scenario is validated against `vehicle` instead of the vehicle file, which is neither
    /// read nor checked; [`Scenario::vehicle_path`] still names the file the scenario (or
    /// `overrides`) gives, which `vehicle` stands for.
    pub fn from_source_with_vehicle(
        src: &Source,
        overrides: &Overrides,
        vehicle: impl Into<VehicleFile>,
    ) -> Result<Self, ConfigError> {
        build::from_source(src, overrides, Some(vehicle.into()))
    }

    /// Name (output directory, and the stem of single-case CSVs).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Kind.
    pub fn kind(&self) -> ScenarioKind {
        self.kind
    }

    /// The vehicle file used.
    pub fn vehicle_path(&self) -> &Path {
        &self.vehicle_path
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        self.vehicle.vehicle()
    }

    /// The vehicle file the scenario was validated with: the vehicle with its flight controller
    /// and transition settings.
    pub fn vehicle_file(&self) -> &VehicleFile {
        &self.vehicle
    }

    /// Step, method, duration, start time, input timing, decimation.
    pub fn settings(&self) -> &RunSettings {
        &self.settings
    }

    /// State at the start time.
    pub fn initial(&self) -> &State {
        &self.initial
    }

    /// The cases (one, or one per sweep value), in input order.
    pub fn cases(&self) -> &[Case] {
        &self.cases
    }

    /// Keeps the cases for which `keep` is true, in order (the others are not run). Any subset
    /// of the validated cases is valid.
    pub fn retain_cases(&mut self, keep: impl FnMut(&Case) -> bool) {
        self.cases.retain(keep);
    }

    /// The scenario integrated with `method` instead (no check depends on the method).
    pub fn with_method(mut self, method: Method) -> Self {
        self.settings = self.settings.with_method(method);
        self
    }

    /// The scenario integrated with `integrator` instead (no check depends on it): a fixed-step
    /// method at `dt_s`, or Dormand-Prince sampled every `dt_s`.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.settings = self.settings.with_integrator(integrator);
        self
    }

    /// The scenario recording every `decimation`-th step instead (≥ 1; no other check depends
    /// on it).
    pub fn with_decimation(mut self, decimation: u64) -> Result<Self, SettingsError> {
        self.settings = self.settings.with_decimation(decimation)?;
        Ok(self)
    }

    /// Runs every case without writing files, in parallel, results in input order.
    pub fn simulate_all(&self) -> Vec<Result<CaseResult, RunError>> {
        self.cases
            .par_iter()
            .map(|c| self.run_case(c, None))
            .collect()
    }

    /// Runs every case (in parallel; results in input order), writing `DIR/<case>.csv` and
    /// `DIR/summary.json`. On divergence the partial series is kept as
    /// `DIR/<case>.diverged.csv`, no summary is written, and the first error in case order is
    /// returned.
    ///
    /// The run replaces `DIR` as a whole (docs/output.md, "Replacing a run directory"): it is
    /// written into `.DIR.staging-PID` beside `DIR` under the lock `.DIR.lock`, and swapped in
    /// when it completed or diverged; an I/O error or a killed process leaves `DIR` as it was.
    /// Another run holding the lock is [`OutputError::Busy`]; a `DIR` holding files a run does
    /// not write is [`OutputError::Unreplaceable`], and nothing is deleted.
    pub fn run(&self, out_dir: &Path) -> Result<Value, RunError> {
        self.run_with_progress(out_dir, &|_| {})
    }

    /// Total number of steps over all cases (for progress reporting).
    pub fn total_steps(&self) -> u64 {
        self.settings.steps() * self.cases.len() as u64
    }

    /// [`Scenario::run`], calling `progress(n)` as each further `n` steps complete (from the
    /// worker threads, every [`PROGRESS_STEPS`] steps of a case and at its end).
    pub fn run_with_progress(
        &self,
        out_dir: &Path,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Value, RunError> {
        replace_dir(
            out_dir,
            DirKind::Run,
            |staging| self.run_in(staging, progress),
            run_outcome,
        )
    }

    /// [`Scenario::run_with_progress`] straight into `dir` (created if missing), with no
    /// staging, lock or swap: for a caller that stages the directory itself ([`replace_dir`],
    /// to add the figures before the swap, or a directory inside a larger staged one). Files
    /// of `dir` that the run does not write are left alone.
    pub fn run_in(&self, dir: &Path, progress: &(dyn Fn(u64) + Sync)) -> Result<Value, RunError> {
        let out_dir = dir;
        std::fs::create_dir_all(out_dir)
            .map_err(|e| OutputError::io(out_dir, "create directory", e))?;
        let results: Vec<Result<CaseResult, RunError>> = self
            .cases
            .par_iter()
            .map(|c| self.run_case_with_progress(c, Some(out_dir), progress))
            .collect();
        let mut summary = RunSummary::new(
            &self.name,
            self.kind,
            self.vehicle_path.display().to_string(),
            &self.settings,
        );
        for (case, r) in self.cases.iter().zip(results) {
            let r = r?;
            summary.push_case(&r.name, case.parameters.clone(), r.metrics);
        }
        Ok(summary.write(out_dir)?)
    }

    /// Runs one case; writes its CSV into `out_dir` when given.
    pub fn run_case(&self, case: &Case, out_dir: Option<&Path>) -> Result<CaseResult, RunError> {
        self.run_case_with_progress(case, out_dir, &|_| {})
    }

    fn run_case_with_progress(
        &self,
        case: &Case,
        out_dir: Option<&Path>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<CaseResult, RunError> {
        let mut track = (
            TrackMetrics::default(),
            Progress {
                report: progress,
                pending: 0,
            },
        );
        let (outcome, metrics) = match &case.plan {
            Plan::Schedule(s) => {
                let mut d = s.clone();
                let o = self.drive(&case.name, out_dir, &mut d, &mut track)?;
                (o, json!({}))
            }
            Plan::Zigzag(z) => {
                let mut d = z.clone();
                let o = self.drive(&case.name, out_dir, &mut d, &mut track)?;
                (o, d.to_json())
            }
            Plan::TurningCircle(tc) => {
                let mut d = tc.clone();
                let o = self.drive(&case.name, out_dir, &mut d, &mut track)?;
                (o, d.to_json())
            }
            Plan::Flight(f) => {
                let mut d = (**f).clone();
                let o = self.drive(&case.name, out_dir, &mut d, &mut track)?;
                (o, d.to_json())
            }
            Plan::Transition(tr) => {
                let mut d = (**tr).clone();
                let o = self.drive(&case.name, out_dir, &mut d, &mut track)?;
                (o, d.to_json())
            }
        };
        progress(track.1.pending);
        let Value::Object(mut metrics) = metrics else {
            unreachable!("every driver's metrics are a JSON object")
        };
        let (outcome, rating) = outcome;
        if let Some(log) = rating {
            metrics.insert("depth_rating".into(), log.to_json());
        }
        let metrics = case_metrics(metrics, &track.0, &outcome);
        Ok(CaseResult {
            name: case.name.clone(),
            outcome,
            metrics,
        })
    }

    /// Runs `driver`, watching the vehicle's depth rating when it has one ([`DepthRating`]).
    fn drive<D: Driver>(
        &self,
        name: &str,
        out_dir: Option<&Path>,
        driver: &mut D,
        track: &mut (TrackMetrics, Progress<'_>),
    ) -> Result<(RunOutcome, Option<RatingLog>), RunError> {
        match self.vehicle.max_depth_m() {
            Some(z_max) => {
                let mut rated = DepthRating::new(driver, z_max, self.stop_at_max_depth);
                let o = self.drive_plain(name, out_dir, &mut rated, track)?;
                Ok((o, Some(rated.log())))
            }
            None => Ok((self.drive_plain(name, out_dir, driver, track)?, None)),
        }
    }

    fn drive_plain<D: Driver>(
        &self,
        name: &str,
        out_dir: Option<&Path>,
        driver: &mut D,
        track: &mut (TrackMetrics, Progress<'_>),
    ) -> Result<RunOutcome, RunError> {
        let x0 = self.initial.to_vector();
        let Some(dir) = out_dir else {
            return simulate(self.vehicle(), &self.settings, &x0, driver, track);
        };
        let mut csv = CaseWriter::create(dir, self.vehicle(), name, &driver.extra_columns())?;
        let run = simulate(
            self.vehicle(),
            &self.settings,
            &x0,
            driver,
            &mut (&mut csv, track),
        );
        csv.finish(run)
    }
}

/// What becomes of a run's staged directory after the run returned `result`
/// ([`Outcome`]): a completed run replaces the previous one; a run in which a case diverged
/// (its `<case>.diverged.csv` beside the other cases' CSVs, with no `summary.json`) is kept as
/// `DIR/failed/` beside the previous result, or as `DIR` when there was none; after an I/O
/// error it is removed.
pub fn run_outcome<T>(result: &Result<T, RunError>) -> Outcome {
    match result {
        Ok(_) => Outcome::Replace,
        Err(RunError::Sim(_)) => Outcome::KeepFailed,
        Err(_) => Outcome::Discard,
    }
}

/// Steps between progress reports.
pub const PROGRESS_STEPS: u64 = 10_000;

/// Counts observed steps and reports them in batches.
struct Progress<'a> {
    report: &'a (dyn Fn(u64) + Sync),
    pending: u64,
}

impl Observer for Progress<'_> {
    fn observe(&mut self, _s: &Sample<'_>) -> Result<(), OutputError> {
        self.pending += 1;
        if self.pending >= PROGRESS_STEPS {
            (self.report)(self.pending);
            self.pending = 0;
        }
        Ok(())
    }
}
