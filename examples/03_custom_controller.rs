//! 03: plug in a custom controller through the library API, and write its run as `acutus run`
//! does.
//!
//! A depth autopilot for the corrected Acutus written as a [`Driver`]: a PI loop on depth
//! commands a pitch angle, a P loop on pitch commands both flaps, at constant 12 V. It holds
//! 8 m from a start at 2 m. The actuators are found by name when the driver is built.
//!
//! The run is written into a directory as `depth-hold.csv` (the standard columns and the
//! driver's `depth_ref_m`) and `summary.json`, of kind `schedule`, so that `acutus plot DIR`
//! draws its path and depth. Nothing is written outside that directory.
//!
//! `cargo run --release --example 03_custom_controller [DIR]` (default: `acutus-depth-hold`
//! in the system's temporary directory)

use acutus::config::{ScenarioKind, load_vehicle};
use acutus::math::EulerZyx;
use acutus::nalgebra::Vector3;
use acutus::scenario::{
    CaseWriter, Driver, Flow, NoObserver, RunSettings, RunSummary, TrackMetrics, case_metrics,
    simulate,
};
use acutus::vehicle::{ActuatorKind, Inputs, State, StateVector, UnknownActuator, Vehicle};
use std::path::{Path, PathBuf};

/// Depth-hold: pitch setpoint θ_ref = -(kp e + ki ∫e) (nose down to go deeper), flaps
/// δ = k_θ (θ - θ_ref) (a positive flap pitches the nose down). Discrete, updated after every
/// step; the integral lives in the driver.
pub struct DepthHold {
    target_m: f64,
    integral: f64,
    flap_rad: f64,
    /// The inputs that do not change: 12 V on the main thruster.
    base: Inputs,
    /// The slots of `flap_left` and `flap_right` in `Inputs::surfaces_rad`.
    flaps: [usize; 2],
}

impl DepthHold {
    /// The controller for `vehicle`, which must have a thruster `main` and surfaces
    /// `flap_left` and `flap_right`. Names are looked up here, once: `inputs` runs at every
    /// step and writes the slots.
    pub fn new(vehicle: &Vehicle, target_m: f64) -> Result<Self, UnknownActuator> {
        let mut base = Inputs::default();
        base.set_thruster_v(vehicle, "main", 12.0)?;
        let flap = |name| vehicle.actuator_index(ActuatorKind::Surface, name);
        Ok(Self {
            target_m,
            integral: 0.0,
            flap_rad: 0.0,
            base,
            flaps: [flap("flap_left")?, flap("flap_right")?],
        })
    }
}

impl Driver for DepthHold {
    fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
        let mut u = self.base;
        for k in self.flaps {
            u.surfaces_rad[k] = self.flap_rad;
        }
        u
    }

    fn after_step(&mut self, _t: f64, x: &StateVector) -> Flow {
        let s = State::from_vector(x);
        let e = self.target_m - s.p_n_m.z; // positive: too shallow
        self.integral = (self.integral + e * 0.01).clamp(-20.0, 20.0);
        let theta_ref = (-(0.05 * e + 0.005 * self.integral)).clamp(-0.3, 0.3);
        self.flap_rad = (0.3 * (s.euler().pitch - theta_ref)).clamp(-0.2, 0.2);
        Flow::Continue
    }

    fn extra_columns(&self) -> Vec<String> {
        vec!["depth_ref_m".into()]
    }

    fn extras(&self, _t: f64, _x: &StateVector, _inputs: &Inputs, out: &mut [f64]) {
        out[0] = self.target_m;
    }
}

/// The shipped corrected Acutus.
fn vehicle() -> Result<Vehicle, acutus::Error> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    Ok(load_vehicle(&path)?)
}

/// The initial state (at rest, level, 2 m deep) and the settings: RK4 at 0.01 s, inputs held
/// over each step (the defaults), for 120 s.
fn setup() -> Result<(StateVector, RunSettings), acutus::Error> {
    let x0 = State::at_rest(Vector3::new(0.0, 0.0, 2.0), EulerZyx::default()).to_vector();
    Ok((x0, RunSettings::default().with_duration_s(120.0)?))
}

/// Runs 120 s and returns the final depth, m.
pub fn run() -> f64 {
    let v = vehicle().expect("shipped vehicle");
    let (x0, settings) = setup().expect("valid settings");
    let mut hold = DepthHold::new(&v, 8.0).expect("Acutus has main and both flaps");
    let out = simulate(&v, &settings, &x0, &mut hold, &mut NoObserver).expect("the run completes");
    out.state[2]
}

/// [`run`], writing `dir/depth-hold.csv` and `dir/summary.json` (`dir` is created if missing);
/// returns the final depth, m.
pub fn run_into(dir: &Path) -> Result<f64, acutus::Error> {
    const CASE: &str = "depth-hold";
    let v = vehicle()?;
    let (x0, settings) = setup()?;
    let mut hold = DepthHold::new(&v, 8.0)?;
    // The CSV writer and the track metrics (extrema, path length) observe every sample.
    let mut csv = CaseWriter::create(dir, &v, CASE, &hold.extra_columns())?;
    let mut track = TrackMetrics::default();
    let run = simulate(&v, &settings, &x0, &mut hold, &mut (&mut csv, &mut track));
    let outcome = csv.finish(run)?;
    // Kind `schedule`: time histories, drawn as path and depth by `acutus plot`.
    let mut summary = RunSummary::new(CASE, ScenarioKind::Schedule, v.name(), &settings);
    let mut own = serde_json::Map::new();
    own.insert("target_depth_m".into(), hold.target_m.into());
    summary.push_case(
        CASE,
        serde_json::json!({}),
        case_metrics(own, &track, &outcome),
    );
    summary.write(dir)?;
    Ok(outcome.state[2])
}

fn main() -> Result<(), acutus::Error> {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("acutus-depth-hold"));
    let z = run_into(&dir)?;
    println!("depth after 120 s holding 8 m: {z:.3} m");
    println!(
        "wrote {}; draw it with `acutus plot {}`",
        dir.display(),
        dir.display()
    );
    Ok(())
}
