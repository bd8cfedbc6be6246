//! Cost of the hot loop on the shared fixtures: one derivative, one step of RK4 and BS3, and
//! runs of 10⁵ RK4 steps.
//!
//! `cargo bench --bench step -- --warm-up-time 1 --measurement-time 3`

use acutus::fixtures;
use acutus::integrator::Method;
use acutus::nalgebra::Vector6;
use acutus::stepping::Stepper;
use acutus::vehicle::Inputs;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn derivative(c: &mut Criterion) {
    // Moving and tilted, so that every hull term does work (see the fixture).
    let vehicle = fixtures::buoyant_cylinder();
    let x = fixtures::cylinder_in_motion();
    let u = Inputs::default();
    c.bench_function("derivative/buoyant_cylinder", |b| {
        b.iter(|| vehicle.derivative(black_box(&x), black_box(&u)))
    });
}

fn single_steps(c: &mut Criterion) {
    let vehicle = fixtures::buoyant_cylinder();
    let x = fixtures::cylinder_in_motion();
    for (name, m) in [("step/rk4", Method::Rk4), ("step/bs3", Method::Bs3)] {
        let tab = m.tableau();
        let mut stepper = Stepper::new(&vehicle);
        c.bench_function(name, |b| {
            b.iter(|| {
                stepper.step_staged(
                    &tab,
                    black_box(1.0),
                    black_box(0.01),
                    black_box(&x),
                    |_, _| Inputs::default(),
                )
            })
        });
    }
}

fn many_steps(c: &mut Criterion) {
    let vehicle = fixtures::buoyant_cylinder();
    let x0 = fixtures::cylinder_in_motion();
    let tab = Method::Rk4.tableau();
    let mut g = c.benchmark_group("run");
    // Each iteration is 10⁵ steps (~50-100 ms): ten samples are enough for a median.
    g.sample_size(10);
    // A constant wrench on every axis: the cylinder settles into a steady spiral with every
    // velocity component nonzero, the cost of a typical manoeuvre.
    let forced = Inputs {
        wrench_b: Vector6::new(2.0, 0.5, -0.3, 0.01, 0.05, 0.1),
        ..Inputs::default()
    };
    // Unforced, the rates decay exponentially over the 1000 s and end in the subnormal range
    // (below 2.2e-308), where floating-point arithmetic is several times slower: this variant
    // shows that penalty for long quiescent runs.
    for (name, u) in [
        ("rk4_1e5_steps_forced", forced),
        ("rk4_1e5_steps_free_decay", Inputs::default()),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let h = 0.01;
                let mut x = black_box(x0);
                let mut stepper = Stepper::new(&vehicle);
                for k in 0..100_000 {
                    x = stepper.step_staged(&tab, k as f64 * h, h, &x, |_, _| black_box(u));
                }
                x
            })
        });
    }
    g.finish();
}

/// The corrected Acutus (`data/vehicles/acutus`): one RK4 step underwater (hull, three control
/// surfaces, thruster) at 2 m/s with the rudder and flaps deflected, and one in the air (four
/// rotors with motor lag and gyroscopic torque; the controller tick is not included): with
/// the inputs prepared afresh (a new `Stepper` for each step), through a `Stepper` kept across steps
/// (the runner's path), and through the per-stage closure.
fn acutus_steps(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
    let vehicle = acutus::config::load_vehicle(&path).expect("shipped vehicle");
    let tab = Method::Rk4.tableau();
    let mut x = fixtures::cylinder_in_motion();
    x[7] = 2.0;
    let mut water = Inputs::default();
    water.surfaces_rad[..3].copy_from_slice(&[0.2, -0.05, -0.05]);
    water.thrusters_v[0] = 12.0;
    // Inputs held over the step (the scenarios' default, `Stepper::step`), and the same
    // inputs through the per-stage closure of `Stepper::step_staged` (input_timing = "stage").
    c.bench_function("step/acutus_underwater_rk4", |b| {
        b.iter(|| Stepper::new(&vehicle).step(&tab, 1.0, 0.01, black_box(&x), black_box(&water)))
    });
    // As the runner steps: one `Stepper` for the run, the inputs unchanged since the previous
    // step (scenario inputs change at breakpoints), so nothing is prepared again.
    let mut stepper = Stepper::new(&vehicle);
    c.bench_function("step/acutus_underwater_rk4_stepper", |b| {
        b.iter(|| stepper.step(&tab, 1.0, 0.01, black_box(&x), black_box(&water)))
    });
    c.bench_function("step/acutus_underwater_rk4_stage_inputs", |b| {
        b.iter(|| {
            Stepper::new(&vehicle)
                .step_staged(&tab, 1.0, 0.01, black_box(&x), |_, _| black_box(water))
        })
    });
    let mut air = Inputs {
        medium: acutus::vehicle::Medium::Air,
        rotors_on: true,
        ..Inputs::default()
    };
    air.rotors_rad_s[..4].copy_from_slice(&[540.0, 560.0, 550.0, 545.0]);
    c.bench_function("step/acutus_air_rk4", |b| {
        b.iter(|| Stepper::new(&vehicle).step(&tab, 1.0, 0.004, black_box(&x), black_box(&air)))
    });
    c.bench_function("step/acutus_air_rk4_stepper", |b| {
        b.iter(|| stepper.step(&tab, 1.0, 0.004, black_box(&x), black_box(&air)))
    });
    c.bench_function("step/acutus_air_rk4_stage_inputs", |b| {
        b.iter(|| {
            Stepper::new(&vehicle)
                .step_staged(&tab, 1.0, 0.004, black_box(&x), |_, _| black_box(air))
        })
    });
}

criterion_group!(benches, derivative, single_steps, many_steps, acutus_steps);
criterion_main!(benches);
