//! A loop of RK4 steps of the corrected Acutus, for profilers: the same vehicle, state and
//! inputs as the `step/acutus_*` benches (`benches/step.rs`), without the bench harness, so
//! that an instruction count covers the steps and little else.
//!
//! ```text
//! cargo build --release --example step_loop
//! target/release/examples/step_loop water 300000          # ns per step, wall clock
//! valgrind --tool=callgrind target/release/examples/step_loop water 20000
//! ```
//!
//! Arguments: `water` or `air`, the number of steps, and `fresh` to prepare the inputs at every
//! step (a new `Stepper` each step) instead of keeping one `Stepper` (the runner's path), or
//! `stage` to take them at every stage (`Stepper::step_staged` with a closure, as the
//! `*_stage_inputs` benches).
//! Subtract a run of 0 steps (loading the vehicle) from an instruction count.

use acutus::integrator::Method;
use acutus::stepping::Stepper;
use acutus::vehicle::{Inputs, Medium};
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let medium = args.first().map_or("water", String::as_str);
    let steps: u64 = match args.get(1) {
        Some(n) => n.parse()?,
        None => 300_000,
    };
    let mode = args.get(2).map_or("stepper", String::as_str);
    if !["stepper", "fresh", "stage"].contains(&mode) {
        return Err(format!("the mode must be fresh or stage, got {mode}").into());
    }
    let path = acutus::fixtures::crate_dir().join("data/vehicles/acutus/vehicle.toml");
    let vehicle = acutus::config::load_vehicle(&path)?;
    let rk4 = Method::Rk4.tableau();
    let mut x = acutus::fixtures::cylinder_in_motion();
    x[7] = 2.0;
    let mut u = Inputs::default();
    let h = match medium {
        "water" => {
            u.surfaces_rad[..3].copy_from_slice(&[0.2, -0.05, -0.05]);
            u.thrusters_v[0] = 12.0;
            0.01
        }
        "air" => {
            u.medium = Medium::Air;
            u.rotors_on = true;
            u.rotors_rad_s[..4].copy_from_slice(&[540.0, 560.0, 550.0, 545.0]);
            0.004
        }
        other => return Err(format!("the medium must be water or air, got {other}").into()),
    };
    let mut stepper = Stepper::new(&vehicle);
    // Every step starts from the same state, as in the benches: the cost of one step from it.
    let mut sum = 0.0;
    let start = std::time::Instant::now();
    for _ in 0..steps {
        let next = match mode {
            "fresh" => Stepper::new(&vehicle).step(&rk4, 1.0, h, black_box(&x), black_box(&u)),
            "stage" => {
                Stepper::new(&vehicle).step_staged(&rk4, 1.0, h, black_box(&x), |_, _| black_box(u))
            }
            _ => stepper.step(&rk4, 1.0, h, black_box(&x), black_box(&u)),
        };
        // The whole state goes through black_box, as criterion's output does: no part of the
        // step may be left out for being unused.
        sum += black_box(&next)[0];
    }
    let elapsed = start.elapsed();
    println!(
        "{medium}, {}: {:.1} ns per step over {steps} steps (checksum {sum})",
        match mode {
            "fresh" => "fresh inputs",
            "stage" => "inputs at every stage",
            _ => "stepper",
        },
        elapsed.as_nanos() as f64 / steps.max(1) as f64
    );
    x[0] = sum;
    black_box(x);
    Ok(())
}
