//! Vehicle files: any text, read as `data/vehicles/acutus/vehicle.toml` (so that its relative
//! table paths resolve against the shipped tables), is parsed and validated; a vehicle that
//! validates is evaluated at rest in each medium it can be in (one derivative and one RK4 step
//! with its surfaces, thrusters and rotors commanded). Errors are fine; a panic is a finding.

#![no_main]

use acutus::actuators::{MAX_ROTORS, MAX_SURFACES, MAX_THRUSTERS};
use acutus::stepping::Stepper;
use acutus::config::{Source, VehicleConfig};
use acutus::fixtures::at_rest_at_depth;
use acutus::integrator::Method;
use acutus::vehicle::{Inputs, Medium, Vehicle};
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

/// The corrected Acutus's file in the main crate, whose directory holds `tables/` and `cfd/`.
static PATH: LazyLock<PathBuf> = LazyLock::new(|| {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/vehicles/acutus/vehicle.toml")
});

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let src = Source::from_text(&PATH, text.to_string());
    let Ok(cfg) = src.parse::<VehicleConfig>() else {
        return;
    };
    if let Ok(vehicle) = cfg.build(&src) {
        evaluate(&vehicle);
    }
});

/// One derivative and one step at rest: underwater (5 m deep) with the surfaces deflected and
/// the thrusters at full command, in air (5 m up) with the rotors on at mid-range speed, and
/// partly immersed at the surface when the vehicle has a hull shape.
fn evaluate(vehicle: &Vehicle) {
    let mut rotors_rad_s = [0.0; MAX_ROTORS];
    for (w, r) in rotors_rad_s.iter_mut().zip(vehicle.rotors()) {
        let (lo, hi) = r.speed_limits_rad_s();
        *w = 0.5 * (lo + hi);
    }
    let mut thrusters_v = [0.0; MAX_THRUSTERS];
    for (v, t) in thrusters_v.iter_mut().zip(vehicle.thrusters()) {
        *v = t.max_command_v();
    }
    let water = Inputs {
        surfaces_rad: [0.3; MAX_SURFACES],
        thrusters_v,
        ..Inputs::default()
    };
    let air = Inputs {
        medium: Medium::Air,
        rotors_on: true,
        rotors_rad_s,
        ..Inputs::default()
    };
    let mut cases = vec![
        (at_rest_at_depth(5.0), water),
        (at_rest_at_depth(-5.0), air),
    ];
    if vehicle.immersion().is_some() {
        let blend = Inputs {
            medium: Medium::Blend,
            rotors_on: true,
            ..water
        };
        cases.push((at_rest_at_depth(0.0), blend));
    }
    let rk4 = Method::Rk4.tableau();
    for (x, inputs) in cases {
        let dx = vehicle.derivative(&x, &inputs);
        std::hint::black_box(dx);
        let next = Stepper::new(&vehicle).step_staged(&rk4, 0.0, 0.01, &x, |_, _| inputs);
        std::hint::black_box(next);
    }
}
