//! 02: load a vehicle file and sweep a parameter.
//!
//! Moves the corrected Acutus's centre of buoyancy along x (the parameter the paper names as the
//! cause of the vehicle's pitch) and reports, for each value, the static trim and the mean pitch
//! and surge of a straight 12 V run, in parallel over the values.
//!
//! `cargo run --release --example 02_sweep_parameter`

use acutus::config::{Source, VehicleConfig};
use acutus::math::EulerZyx;
use acutus::nalgebra::Vector3;
use acutus::scenario::{
    ActuatorSchedule, Observer, RunSettings, Sample, Schedule, Signal, simulate,
};
use acutus::vehicle::State;
use rayon::prelude::*;
use std::path::Path;

/// One row: CB x offset (m), static trim pitch (deg), mean pitch (deg) and surge (m/s) over the
/// last 20 s of a 60 s run at 12 V.
pub fn run() -> Vec<(f64, f64, f64, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    let (cfg, src) = VehicleConfig::load(&path).expect("shipped vehicle");
    let text = src.text().to_string();
    let offsets = [-0.02, -0.01, -0.00475, 0.0, 0.01, 0.02];
    offsets
        .par_iter()
        .map(|&x_b| {
            let mut c = cfg.clone();
            c.restoring.cb_m[0] = x_b;
            let v = c
                .build(&Source::from_text(&path, text.clone()))
                .expect("valid variant");
            let trim = v
                .hull()
                .restoring()
                .static_trim()
                .map_or(0.0, |t| t.1.to_degrees());
            let mut act = ActuatorSchedule::default();
            let main = v
                .thruster_index("main")
                .expect("Acutus has a main thruster");
            act.set_thruster(main, Signal::Constant(12.0));
            let mut driver = Schedule::new(Default::default(), None).with_actuators(act);
            struct Mean(f64, f64, u64);
            impl Observer for Mean {
                fn observe(&mut self, s: &Sample<'_>) -> Result<(), acutus::output::OutputError> {
                    if s.t_s >= 40.0 {
                        let st = State::from_vector(s.x);
                        self.0 += st.euler().pitch.to_degrees();
                        self.1 += st.v_b_m_s.x;
                        self.2 += 1;
                    }
                    Ok(())
                }
            }
            let mut mean = Mean(0.0, 0.0, 0);
            let x0 = State::at_rest(Vector3::new(0.0, 0.0, 30.0), EulerZyx::default()).to_vector();
            // RK4 at 0.01 s, inputs held over each step (the defaults), for 60 s.
            let settings = RunSettings::default()
                .with_duration_s(60.0)
                .expect("a valid duration");
            simulate(&v, &settings, &x0, &mut driver, &mut mean).expect("the run completes");
            (x_b, trim, mean.0 / mean.2 as f64, mean.1 / mean.2 as f64)
        })
        .collect()
}

fn main() {
    println!("cb_x_m  static_trim_deg  mean_pitch_deg  mean_surge_m_s");
    for (x, trim, pitch, u) in run() {
        println!("{x:>7.4}  {trim:>15.2}  {pitch:>14.2}  {u:>14.3}");
    }
}
