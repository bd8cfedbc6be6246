//! Dormand-Prince against RK4 on whole runs, time and accuracy side by side: the shipped
//! turning-circle sweep (`fixtures::turning_circle_sweep`: the corrected Acutus, seven rudder
//! angles, 300 s, sampled every 0.01 s) with RK4 at its 0.01 s step, and with `dopri5` at
//! rtol 1e-6 and 1e-8 (atol 1e-9 and 1e-10).
//!
//! Before timing, each integrator's error is printed: the largest distance of a case's final
//! position from that of RK4 at 0.5 ms (whose own error is (1/20)⁴ of RK4's at 0.01 s), and its
//! derivative calls. Criterion then times the seven cases without files (`simulate_all`).
//!
//! `cargo bench --bench adaptive -- --warm-up-time 1 --measurement-time 5`

use acutus::config::Overrides;
use acutus::fixtures;
use acutus::integrator::{Method, Tolerances};
use acutus::scenario::{CaseResult, Integrator, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn cases(sc: &Scenario) -> Vec<CaseResult> {
    sc.simulate_all()
        .into_iter()
        .map(|r| r.expect("the shipped scenario runs"))
        .collect()
}

fn integrators() -> [(&'static str, Integrator); 3] {
    let dopri5 = |rtol, atol| Integrator::Dopri5(Tolerances::new(rtol, atol).expect("valid"));
    [
        ("rk4_dt0.01", Integrator::Fixed(Method::Rk4)),
        ("dopri5_rtol1e-6", dopri5(1e-6, 1e-9)),
        ("dopri5_rtol1e-8", dopri5(1e-8, 1e-10)),
    ]
}

fn accuracy() {
    let path = fixtures::crate_dir().join("data/scenarios/turning-circle.toml");
    let fine = Overrides {
        dt_s: Some(0.0005),
        ..Overrides::default()
    };
    let reference = cases(&Scenario::load(&path, &fine).expect("valid"));
    for (name, integrator) in integrators() {
        let run = cases(&fixtures::turning_circle_sweep().with_integrator(integrator));
        let err = run
            .iter()
            .zip(&reference)
            .map(|(a, b)| {
                (a.outcome.state.fixed_rows::<3>(0) - b.outcome.state.fixed_rows::<3>(0)).norm()
            })
            .fold(0.0, f64::max);
        let calls: u64 = run
            .iter()
            .map(|c| match c.outcome.adaptive {
                Some(a) => a.evaluations,
                None => 4 * c.outcome.steps,
            })
            .sum();
        let rejected: u64 = run
            .iter()
            .filter_map(|c| c.outcome.adaptive.map(|a| a.rejected))
            .sum();
        println!(
            "{name}: final position error {err:.2e} m (worst of 7 cases), {calls} derivative \
             calls, {rejected} rejected steps"
        );
    }
}

fn sweep(c: &mut Criterion) {
    accuracy();
    let mut g = c.benchmark_group("adaptive");
    g.sample_size(10);
    for (name, integrator) in integrators() {
        let sc = fixtures::turning_circle_sweep().with_integrator(integrator);
        g.bench_function(format!("turning_circle_7x300s/{name}"), |b| {
            b.iter(|| cases(black_box(&sc)).len())
        });
    }
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
