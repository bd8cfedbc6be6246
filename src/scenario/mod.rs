//! Scenarios: validated runtime descriptions of what to run, the runner (event loop), the
//! manoeuvres and their metrics.

mod runner;
mod schedule;

pub use runner::{
    Driver, Flow, Observer, RunError, RunOutcome, RunSettings, Sample, SimError, StopReason,
    simulate,
};
pub use schedule::{PiecewiseLinear, Schedule};

use crate::Error;
use crate::config::{ConfigError, Overrides, ScenarioConfig, ScenarioKind, Source, VehicleConfig};
use crate::math::EulerZyx;
use crate::output::{CsvRecorder, OutputError, write_json};
use crate::vehicle::{State, StateVector, Vehicle};
use nalgebra::{Vector3, Vector6};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// What a scenario does, by kind.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Plan {
    /// Open-loop schedule.
    Schedule(Schedule),
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name (output directory, case name).
    pub name: String,
    /// Kind.
    pub kind: ScenarioKind,
    /// The vehicle file used.
    pub vehicle_path: PathBuf,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Step, method, duration, input timing, decimation.
    pub settings: RunSettings,
    /// State at t = 0.
    pub initial: State,
    /// The kind-specific plan.
    pub plan: Plan,
}

impl Scenario {
    /// Reads a scenario file and its vehicle, applies the overrides and validates everything.
    pub fn load(path: &Path, overrides: &Overrides) -> Result<Self, ConfigError> {
        let src = Source::load(path)?;
        let mut cfg: ScenarioConfig = src.parse()?;
        if let Some(dt) = overrides.dt_s {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(ConfigError::Invalid {
                    path: PathBuf::from("--dt"),
                    line: None,
                    key: "dt".into(),
                    constraint: "a finite number > 0 (seconds)".into(),
                    value: dt.to_string(),
                });
            }
            cfg.dt_s = dt;
        }
        Self::from_config(&cfg, &src, overrides)
    }

    /// Validates a parsed scenario file (`src` gives the path and line numbers).
    pub fn from_config(
        cfg: &ScenarioConfig,
        src: &Source,
        overrides: &Overrides,
    ) -> Result<Self, ConfigError> {
        cfg.check_common(src)?;
        let vehicle_path = overrides
            .vehicle
            .clone()
            .unwrap_or_else(|| src.resolve(&cfg.vehicle));
        if overrides.vehicle.is_none() && !vehicle_path.is_file() {
            return Err(src.invalid(
                "vehicle",
                "the path of an existing vehicle file (relative to the scenario file)",
                format!("{:?} (looked for {})", cfg.vehicle, vehicle_path.display()),
            ));
        }
        let (vcfg, vsrc) = VehicleConfig::load(&vehicle_path)?;
        let vehicle = vcfg.build(&vsrc)?;

        let ini = &cfg.initial;
        let euler = match (ini.euler_deg, ini.euler_rad) {
            (Some(d), _) => EulerZyx::from_degrees(d[0], d[1], d[2]),
            (None, Some(r)) => EulerZyx {
                roll: r[0],
                pitch: r[1],
                yaw: r[2],
            },
            (None, None) => EulerZyx::default(),
        };
        let mut initial = State::at_rest(Vector3::from(ini.position_m), euler);
        initial.v_b_m_s = Vector3::from(ini.velocity_m_s);
        initial.omega_b_rad_s = Vector3::from(ini.angular_velocity_rad_s);

        let settings = RunSettings {
            method: cfg.integrator,
            dt_s: cfg.dt_s,
            duration_s: cfg.duration_s,
            input_timing: cfg.input_timing,
            decimation: cfg.output.decimation,
        };

        let plan = match cfg.kind {
            ScenarioKind::Schedule => {
                let Some(sc) = &cfg.schedule else {
                    return Err(src.invalid(
                        "schedule",
                        "present for kind = \"schedule\"",
                        "missing",
                    ));
                };
                let mut ts = Vec::with_capacity(sc.wrench.len());
                let mut ws = Vec::with_capacity(sc.wrench.len());
                for (i, p) in sc.wrench.iter().enumerate() {
                    let key = format!("schedule.wrench[{i}].t_s");
                    if p.t_s < 0.0 {
                        return Err(src.invalid(&key, ">= 0", p.t_s));
                    }
                    if let Some(&prev) = ts.last() {
                        if p.t_s <= prev {
                            return Err(src.invalid(
                                &key,
                                format!("> the previous point's t_s ({prev} s)"),
                                p.t_s,
                            ));
                        }
                    }
                    ts.push(p.t_s);
                    let (f, m) = (p.force_n, p.moment_n_m);
                    ws.push(Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2]));
                }
                let wrench = (!ts.is_empty()).then(|| PiecewiseLinear::new(ts, ws));
                Plan::Schedule(Schedule::new(sc.wrench_frame, wrench))
            }
        };

        let name = cfg.name.clone().unwrap_or_else(|| {
            src.path()
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("scenario")
                .to_string()
        });
        Ok(Self {
            name,
            kind: cfg.kind,
            vehicle_path,
            vehicle,
            settings,
            initial,
            plan,
        })
    }

    /// Runs every case, writing `DIR/<case>.csv` and `DIR/summary.json` (each under a temporary
    /// name until complete). On divergence the partial series is kept as
    /// `DIR/<case>.diverged.csv`, no summary is written, and the error is returned.
    pub fn run(&self, out_dir: &Path) -> Result<Value, Error> {
        std::fs::create_dir_all(out_dir)
            .map_err(|e| OutputError::io(out_dir, "create directory", e))?;
        let case = self.name.clone();
        let csv_name = format!("{case}.csv");
        let metrics = match &self.plan {
            Plan::Schedule(s) => {
                let mut driver = s.clone();
                let mut metrics = TrackMetrics::default();
                let outcome = self.run_case(out_dir, &csv_name, &mut driver, &mut metrics)?;
                metrics.to_json(&outcome)
            }
        };
        let summary = json!({
            "scenario": self.name,
            "kind": self.kind.as_str(),
            "vehicle": self.vehicle_path.display().to_string(),
            "integrator": self.settings.method.to_string(),
            "dt_s": self.settings.dt_s,
            "duration_s": self.settings.duration_s,
            "cases": [{
                "name": case,
                "parameters": {},
                "metrics": metrics,
                "csv": csv_name,
            }],
        });
        write_json(&out_dir.join("summary.json"), &summary)?;
        Ok(summary)
    }

    fn run_case<D: Driver, O: Observer>(
        &self,
        out_dir: &Path,
        csv_name: &str,
        driver: &mut D,
        extra: &mut O,
    ) -> Result<RunOutcome, Error> {
        let cols = driver.extra_columns();
        let dest = out_dir.join(csv_name);
        let mut rec = Recorder {
            csv: CsvRecorder::create(&dest, &cols)?,
            row: Vec::with_capacity(14 + cols.len()),
        };
        let x0 = self.initial.to_vector();
        let result = simulate(
            &self.vehicle,
            &self.settings,
            &x0,
            driver,
            &mut (&mut rec, extra),
        );
        match result {
            Ok(outcome) => {
                rec.csv.finish()?;
                Ok(outcome)
            }
            Err(RunError::Sim(e)) => {
                let stem = csv_name.trim_end_matches(".csv");
                rec.csv
                    .finish_as(&out_dir.join(format!("{stem}.diverged.csv")))?;
                Err(e.into())
            }
            Err(RunError::Output(e)) => Err(e.into()),
        }
    }
}

/// Turns samples into CSV rows: the 14 state columns, then the driver's extras.
struct Recorder {
    csv: CsvRecorder,
    row: Vec<f64>,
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

impl Observer for Recorder {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        self.row.clear();
        self.row.extend_from_slice(&state_row(s.t_s, s.x, s.zeta));
        self.row.extend_from_slice(s.extras);
        self.csv.write_row(&self.row)
    }
}

/// Running extrema of the track (constant memory).
#[derive(Debug, Clone)]
struct TrackMetrics {
    min_depth: (f64, f64),
    max_depth: (f64, f64),
    max_speed: f64,
    samples: u64,
}

impl Default for TrackMetrics {
    fn default() -> Self {
        Self {
            min_depth: (f64::INFINITY, 0.0),
            max_depth: (f64::NEG_INFINITY, 0.0),
            max_speed: 0.0,
            samples: 0,
        }
    }
}

impl Observer for TrackMetrics {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        let z = s.x[2];
        if z < self.min_depth.0 {
            self.min_depth = (z, s.t_s);
        }
        if z > self.max_depth.0 {
            self.max_depth = (z, s.t_s);
        }
        let speed = s.x.fixed_rows::<3>(crate::vehicle::IDX_VEL).norm();
        self.max_speed = self.max_speed.max(speed);
        self.samples += 1;
        Ok(())
    }
}

impl TrackMetrics {
    fn to_json(&self, outcome: &RunOutcome) -> Value {
        json!({
            "final_state": final_state_json(outcome.t_s, &outcome.state),
            "min_depth_m": self.min_depth.0,
            "min_depth_time_s": self.min_depth.1,
            "max_depth_m": self.max_depth.0,
            "max_depth_time_s": self.max_depth.1,
            "max_speed_m_s": self.max_speed,
            "steps": outcome.steps,
            "samples_recorded": self.samples,
        })
    }
}

/// The state as a JSON object keyed by the CSV column names.
pub fn final_state_json(t_s: f64, x: &StateVector) -> Value {
    let row = state_row(t_s, x, f64::NAN);
    let mut m = serde_json::Map::new();
    for (name, v) in crate::output::STATE_COLUMNS.iter().zip(row.iter()).take(13) {
        m.insert((*name).to_string(), json!(v));
    }
    Value::Object(m)
}
