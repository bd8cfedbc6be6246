//! 03: plug in a custom controller through the library API.
//!
//! A depth autopilot for the corrected Acutus written as a [`Driver`]: a PI loop on depth
//! commands a pitch angle, a P loop on pitch commands both flaps, at constant 12 V. It holds
//! 8 m from a start at 2 m.
//!
//! `cargo run --release --example 03_custom_controller`

use acutus::config::load_vehicle;
use acutus::math::EulerZyx;
use acutus::nalgebra::Vector3;
use acutus::scenario::{Driver, Flow, NoObserver, RunSettings, simulate};
use acutus::vehicle::{Inputs, State, StateVector};
use std::path::Path;

/// Depth-hold: pitch setpoint θ_ref = -(kp e + ki ∫e) (nose down to go deeper), flaps
/// δ = k_θ (θ - θ_ref) (a positive flap pitches the nose down). Discrete, updated after every
/// step; the integral lives in the driver.
pub struct DepthHold {
    target_m: f64,
    integral: f64,
    flap_rad: f64,
}

impl Driver for DepthHold {
    fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
        let mut u = Inputs::default();
        u.thrusters_v[0] = 12.0;
        u.surfaces_rad[1] = self.flap_rad; // flap_left
        u.surfaces_rad[2] = self.flap_rad; // flap_right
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
}

/// Runs 120 s and returns the final depth, m.
pub fn run() -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    let v = load_vehicle(&path).expect("shipped vehicle");
    let x0 = State::at_rest(Vector3::new(0.0, 0.0, 2.0), EulerZyx::default()).to_vector();
    let mut hold = DepthHold {
        target_m: 8.0,
        integral: 0.0,
        flap_rad: 0.0,
    };
    // RK4 at 0.01 s, inputs held over each step (the defaults), for 120 s.
    let settings = RunSettings::default()
        .with_duration_s(120.0)
        .expect("a valid duration");
    let out = simulate(&v, &settings, &x0, &mut hold, &mut NoObserver).expect("the run completes");
    out.state[2]
}

fn main() {
    println!("depth after 120 s holding 8 m: {:.3} m", run());
}
