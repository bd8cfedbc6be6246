//! Dormand-Prince through the runner (`integrator = "dopri5"`): samples read from the dense
//! output against exact solutions, held inputs restarting the solver where they change, input
//! breakpoints, events located on the dense output, the peer's REMUS 100 and RK4 at a small
//! step, the summary's solver counts, and the scenario file's keys and messages.

use super::validation::run_with;
use acutus::config::{InputTiming, Overrides, WrenchFrame};
use acutus::fixtures;
use acutus::integrator::{Method, Tolerances};
use acutus::output::OutputError;
use acutus::scenario::{
    Driver, Integrator, Observer, PiecewiseLinear, RunError, RunSettings, Sample, Scenario,
    Schedule, SimError, simulate,
};
use acutus::vehicle::{IDX_VEL, Inputs, State, StateVector};
use nalgebra::Vector6;

/// Every sample's time and surge velocity u.
#[derive(Default)]
struct Surge(Vec<(f64, f64)>);

impl Observer for Surge {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        self.0.push((s.t_s, s.x[IDX_VEL]));
        Ok(())
    }
}

fn dopri5(rtol: f64, atol: f64) -> Integrator {
    Integrator::Dopri5(Tolerances::new(rtol, atol).expect("valid tolerances"))
}

/// A surge force F(t) = k (t − t_b) after t_b, 0 before (a kink at t_b), up to 100 s.
fn ramp_from(t_b: f64, k: f64) -> Schedule {
    let f = PiecewiseLinear::new(
        vec![0.0, t_b, 100.0],
        vec![
            Vector6::zeros(),
            Vector6::zeros(),
            Vector6::new(k * (100.0 - t_b), 0.0, 0.0, 0.0, 0.0, 0.0),
        ],
    );
    Schedule::new(WrenchFrame::Body, Some(f))
}

// The surge-decay body: (m + X_u̇) u̇ = −X_u u + F with m + X_u̇ = X_u = 11, so τ = 1 s.
const X_U: f64 = 11.0;
const TAU: f64 = 1.0;

/// u(t) under F = k (t − t_b)⁺ from rest: (k/X_u)(s − τ + τ e^{−s/τ}), s = t − t_b.
fn ramp_response(t: f64, t_b: f64, k: f64) -> f64 {
    let s = (t - t_b).max(0.0);
    k / X_U * (s - TAU + TAU * (-s / TAU).exp())
}

/// A 5 s run of the surge-decay body from rest under `driver`, sampled every 0.01 s.
fn run_surge<D: Driver>(
    driver: &mut D,
    timing: InputTiming,
    integrator: Integrator,
) -> (Surge, acutus::scenario::RunOutcome) {
    run_surge_from(0.0, driver, timing, integrator)
}

/// [`run_surge`] with the clock starting at `t0_s`.
fn run_surge_from<D: Driver>(
    t0_s: f64,
    driver: &mut D,
    timing: InputTiming,
    integrator: Integrator,
) -> (Surge, acutus::scenario::RunOutcome) {
    let vehicle = fixtures::surge_decay_body(10.0, 1.0, X_U);
    let settings = RunSettings::new(0.01, 5.0)
        .unwrap()
        .with_start_time_s(t0_s)
        .unwrap()
        .with_integrator(integrator)
        .with_input_timing(timing);
    let mut obs = Surge::default();
    let x0 = State::default().to_vector();
    let out = simulate(&vehicle, &settings, &x0, driver, &mut obs).unwrap();
    (obs, out)
}

#[test]
fn dopri5_samples_from_its_dense_output_follow_the_exact_ramp_response() {
    // Inputs at stage times: the force is a smooth function of t, so the solver steps across
    // the 0.01 s grid and each of the 501 samples is read from its dense output (order 4).
    let k = 2.0;
    let (obs, out) = run_surge(
        &mut ramp_from(0.0, k),
        InputTiming::Stage,
        dopri5(1e-10, 1e-12),
    );
    assert_eq!(obs.0.len(), 501);
    let worst = obs
        .0
        .iter()
        .map(|&(t, u)| (u - ramp_response(t, 0.0, k)).abs())
        .fold(0.0, f64::max);
    // u reaches 0.73 m/s: the local error is held to 1e-10 relative and decays with τ, so the
    // global error stays near 1e-10 × 0.73 m/s (7.6e-12 m/s when written); the dense output's
    // error is of the same size. 1e-10 m/s leaves a factor of 13.
    assert!(worst < 1e-10, "worst sample error {worst:e} m/s");
    let stats = out.adaptive.expect("dopri5 reports its counts");
    // The solution varies on τ = 1 s: at this tolerance a step covers several intervals (111
    // steps in all when written).
    assert!(stats.accepted < 250, "{stats:?}");
    assert_eq!(out.steps, 500);
}

#[test]
fn dopri5_with_held_inputs_solves_the_zero_order_hold_exactly() {
    // Held inputs change at every grid point (F_k = k t_k): the solver starts again at each,
    // and the result is the exact solution of the piecewise-constant input,
    // u_{k+1} = F_k/X_u + (u_k − F_k/X_u) e^{−h/τ}.
    let (k, h) = (2.0, 0.01);
    let (obs, out) = run_surge(
        &mut ramp_from(0.0, k),
        InputTiming::Held,
        dopri5(1e-11, 1e-13),
    );
    let mut u = 0.0;
    let mut worst: f64 = 0.0;
    for (j, &(t, u_run)) in obs.0.iter().enumerate() {
        assert!((t - j as f64 * h).abs() < 1e-12, "sample {j} at t = {t}");
        worst = worst.max((u_run - u).abs());
        let f = k * t;
        u = f / X_U + (u - f / X_U) * (-h / TAU).exp();
    }
    // At rtol 1e-11 over intervals of one step each: 5.4e-15 m/s when written, rounding.
    assert!(worst < 1e-12, "worst sample error {worst:e} m/s");
    // The held solution is not the continuous one: it lags by half a step, (k/X_u) h/2.
    let lag = ramp_response(5.0, 0.0, k) - out.state[IDX_VEL];
    assert!((lag - k / X_U * h / 2.0).abs() < 1e-4, "lag {lag}");
    // One restart (one derivative call) at each of the 499 inner grid points, and no step
    // across one: at least 500 accepted steps.
    let stats = out.adaptive.unwrap();
    assert!(stats.accepted >= 500, "{stats:?}");
}

#[test]
fn dopri5_ends_a_step_at_an_input_breakpoint_between_grid_points() {
    // The force's kink at 1.005 s lies between grid points. A step ending there keeps the
    // method's order on both sides: the samples match the exact response to 1e-9 m/s.
    let (t_b, k) = (1.005, 2.0);
    for timing in [InputTiming::Stage, InputTiming::Held] {
        let (obs, out) = run_surge(&mut ramp_from(t_b, k), timing, dopri5(1e-10, 1e-12));
        if timing == InputTiming::Stage {
            let worst = obs
                .0
                .iter()
                .map(|&(t, u)| (u - ramp_response(t, t_b, k)).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "worst sample error {worst:e} m/s");
        }
        // Before the kink nothing moves, at every sample.
        assert!(obs.0.iter().filter(|s| s.0 <= 1.0).all(|s| s.1 == 0.0));
        // Held: the inputs are read at the kink too (as the fixed-step runner splits its step
        // there), and they are still 0 there: the response starts at the next grid point.
        if timing == InputTiming::Held {
            let first = obs.0.iter().find(|s| s.1 != 0.0).unwrap().0;
            assert!((first - 1.02).abs() < 1e-12, "first motion at {first}");
        }
        assert_eq!(out.steps, 500);
    }
}

/// A surge force that jumps from 0 to `F` N at `t_b`, a breakpoint: `inputs` is the right
/// limit (F from t_b on), `inputs_before` the left one (0 up to t_b).
struct Jump {
    t_b: f64,
    force_n: f64,
}

impl Jump {
    fn force(&self, on: bool) -> Inputs {
        let mut u = Inputs::default();
        u.wrench_b[0] = if on { self.force_n } else { 0.0 };
        u
    }
}

impl Driver for Jump {
    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        self.force(t >= self.t_b)
    }
    fn inputs_before(&self, t: f64, _x: &StateVector) -> Inputs {
        self.force(t > self.t_b)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (t < self.t_b).then_some(self.t_b)
    }
}

#[test]
fn dopri5_starts_again_with_the_right_limit_after_a_jump() {
    // F jumps to 2 N at 1.005 s, between grid points: u = (F/X_u)(1 − e^{−(t − t_b)/τ}) after
    // it. The step ends at the jump, and the next starts from the inputs just after it (k₁ of
    // the right limit): every sample to 1e-10 m/s (the tolerance 1e-10 on u ≤ 0.18 m/s, and
    // the dense output's error of the same size).
    let (t_b, f) = (1.005, 2.0);
    for timing in [InputTiming::Stage, InputTiming::Held] {
        let mut jump = Jump { t_b, force_n: f };
        let (obs, out) = run_surge(&mut jump, timing, dopri5(1e-10, 1e-12));
        let exact = |t: f64| {
            let s = (t - t_b).max(0.0);
            f / X_U * (1.0 - (-s / TAU).exp())
        };
        let worst = obs
            .0
            .iter()
            .map(|&(t, u)| (u - exact(t)).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-10,
            "{timing:?}: worst sample error {worst:e} m/s"
        );
        assert_eq!(out.steps, 500);
    }
}

#[test]
fn dopri5_matches_rk4_at_a_small_step_on_the_peers_turning_circle() {
    // Fossen's REMUS 100 turning at 15° rudder: 300 s of a coupled 6-DOF model with its
    // propeller. RK4 at 1 ms is 1e-8 of the 0.01 s step's error away from the exact solution
    // ((1/10)⁴ on an error of order 1e-7 m at 0.01 s). Dormand-Prince at rtol 1e-10 lands
    // 5.3e-10 m from it after 300 s when written: 1e-8 m, the bound, is of the order of rtol
    // times the 750 m travelled, and the diameters agree to 1e-9 m.
    let rel = "scenarios/remus100/turning-circle.toml";
    let keep_first = |mut sc: Scenario| {
        sc.retain_cases(|c| c.name().ends_with("-rudder-15deg"));
        sc
    };
    let fine_dt = Overrides {
        dt_s: Some(0.001),
        ..Overrides::default()
    };
    let fine = run_with(rel, &fine_dt, |sc| keep_first(sc).with_method(Method::Rk4));
    let adaptive = run_with(rel, &Overrides::default(), |sc| {
        keep_first(sc).with_integrator(dopri5(1e-10, 1e-12))
    });
    let (a, b) = (&adaptive[0], &fine[0]);
    let dp = (a.outcome.state.fixed_rows::<3>(0) - b.outcome.state.fixed_rows::<3>(0)).norm();
    assert!(dp < 1e-8, "positions {dp:e} m apart after 300 s");
    let d =
        |c: &acutus::scenario::CaseResult| c.metrics["steady_turning_diameter_m"].as_f64().unwrap();
    assert!((d(a) - d(b)).abs() < 1e-9, "{} vs {}", d(a), d(b));
    let stats = a.outcome.adaptive.unwrap();
    assert_eq!(a.outcome.steps, 30_000);
    assert!(stats.rejected < stats.accepted / 10, "{stats:?}");
}

#[test]
fn dopri5_locates_zigzag_reversals_on_its_dense_output() {
    // The REMUS 100 zigzag's rudder reverses at located heading crossings. With the crossings
    // located on the dense output, their times agree with RK4 at 1 ms (whose crossings are
    // bisected on its own steps) to 1e-7 s over 24 reversals in 120 s: 7e-9 s at most when
    // written, growing with time as the two solutions part by their tolerance.
    let rel = "scenarios/remus100/zigzag.toml";
    let fine_dt = Overrides {
        dt_s: Some(0.001),
        ..Overrides::default()
    };
    let fine = run_with(rel, &fine_dt, |sc| sc);
    let adaptive = run_with(rel, &Overrides::default(), |sc| {
        sc.with_integrator(dopri5(1e-10, 1e-12))
    });
    let times = |c: &acutus::scenario::CaseResult| -> Vec<f64> {
        c.metrics["execute_times_s"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (times(&adaptive[0]), times(&fine[0]));
    assert!(a.len() >= 4, "{a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (ta, tb) in a.iter().zip(&b) {
        assert!((ta - tb).abs() < 1e-7, "{ta} vs {tb}");
        // Located, not rounded to the 0.01 s grid.
        assert!(((ta * 100.0).round() - ta * 100.0).abs() > 1e-6, "{ta}");
    }
}

/// A surge force that turns NaN from 0.5 s: the derivative is not finite from there.
struct Poisoned;

impl Driver for Poisoned {
    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        let mut u = Inputs::default();
        u.wrench_b[0] = if t >= 0.5 { f64::NAN } else { 1.0 };
        u
    }
}

#[test]
fn a_dopri5_run_that_cannot_go_on_fails_with_the_time_the_tolerances_and_the_state() {
    let vehicle = fixtures::surge_decay_body(10.0, 1.0, X_U);
    for timing in [InputTiming::Held, InputTiming::Stage] {
        let settings = RunSettings::new(0.01, 2.0)
            .unwrap()
            .with_integrator(dopri5(1e-6, 1e-9))
            .with_input_timing(timing);
        let mut obs = Surge::default();
        let x0 = State::default().to_vector();
        let e = simulate(&vehicle, &settings, &x0, &mut Poisoned, &mut obs).unwrap_err();
        let RunError::Sim(SimError::Adaptive { t_s, .. }) = &e else {
            panic!("{e}");
        };
        // Held: the NaN is read at the grid point 0.5 s, where the solver starts again.
        // Stage: steps are rejected until the step size underflows just before 0.5 s.
        assert!((t_s - 0.5).abs() < 1e-6, "{timing:?}: {e}");
        let msg = e.to_string();
        assert!(
            msg.starts_with("simulation failed: dopri5 (rtol = 1e-6, atol = 1e-9) stopped: the "),
            "{msg}"
        );
        assert!(msg.contains("last accepted state: x="), "{msg}");
        // Every sample before the failure was observed, all finite.
        assert!(obs.0.iter().all(|s| s.1.is_finite() && s.0 <= 0.5));
        assert!(obs.0.len() >= 50, "{}", obs.0.len());
    }
}

#[test]
fn a_dopri5_scenario_writes_the_grid_and_its_solver_counts() {
    // The shipped buoyant ascent with `integrator = "dopri5"`: the CSV keeps the 0.01 s grid
    // (every 10th sample, 601 rows), and the summary names the integrator, its tolerances and,
    // per case, the accepted and rejected steps and the derivative calls.
    let tmp = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("data/scenarios/buoyant-ascent.toml"))
        .unwrap()
        .replace("integrator = \"rk4\"", "")
        .replace(
            "vehicle = \"../vehicles/cylinder/vehicle.toml\"",
            &format!(
                "vehicle = '{}'\nintegrator = \"dopri5\"\nrtol = 1e-8\natol = 1e-10",
                root.join("data/vehicles/cylinder/vehicle.toml").display()
            ),
        );
    assert!(text.contains("dopri5"), "{text}");
    let file = tmp.path().join("ascent.toml");
    std::fs::write(&file, text).unwrap();
    let out_dir = tmp.path().join("out");
    let out = super::cli::acutus([
        "run".as_ref(),
        file.as_os_str(),
        "-o".as_ref(),
        out_dir.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("60 s sampled every 0.01 s with dopri5 (rtol = 1e-8, atol = 1e-10)"),
        "{stdout}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["integrator"], "dopri5");
    assert_eq!(
        (summary["rtol"].as_f64(), summary["atol"].as_f64()),
        (Some(1e-8), Some(1e-10))
    );
    let m = &summary["cases"][0]["metrics"];
    assert_eq!(m["steps"], 6000);
    let solver = &m["solver"];
    let accepted = solver["accepted_steps"].as_u64().unwrap();
    let rejected = solver["rejected_steps"].as_u64().unwrap();
    // 2 calls to start, 6 per step tried, 1 per restart: none here (the inputs never change).
    assert_eq!(
        solver["derivative_evaluations"].as_u64().unwrap(),
        2 + 6 * (accepted + rejected)
    );
    // A first-order approach to a terminal speed on a time scale of seconds: steps far longer
    // than the 0.01 s grid.
    assert!(accepted < 600, "{solver}");
    let mut rdr = csv::Reader::from_path(out_dir.join("buoyant-ascent.csv")).unwrap();
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 601);
    for (j, r) in rows.iter().enumerate() {
        assert!((r[0] - j as f64 * 0.1).abs() < 1e-9, "row {j} at {}", r[0]);
    }
    // The terminal speed of the RK4 run (docs: 0.1312 m/s to four digits).
    assert!((rows[600][9] + 0.1312).abs() < 1e-4, "w = {}", rows[600][9]);
}

#[test]
fn every_shipped_scenario_runs_with_dopri5_on_the_same_grid_as_with_its_own_method() {
    // Every kind, the transitions with their located crossings and state changes, the
    // autopilots: each case runs to the same end and the same number of grid intervals, and
    // ends within 0.1 m of the file's own fixed-step run: the largest gap is the water-to-air
    // blend's, where RK4 at 0.01 s is itself 0.1 (m or m/s, its largest state component) from
    // RK4 at 0.5 ms, and Dormand-Prince 0.017.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenarios");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("icinco2019"), root.join("remus100")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 18, "{files:?}");
    for f in files {
        let sc = Scenario::load(&f, &Overrides::default()).unwrap();
        let fixed = sc.simulate_all();
        let adaptive = sc.with_integrator(dopri5(1e-8, 1e-10)).simulate_all();
        for (a, b) in fixed.iter().zip(&adaptive) {
            let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
            assert_eq!(
                (a.outcome.t_s, a.outcome.steps),
                (b.outcome.t_s, b.outcome.steps),
                "{}",
                a.name
            );
            let dp =
                (a.outcome.state.fixed_rows::<3>(0) - b.outcome.state.fixed_rows::<3>(0)).norm();
            assert!(dp < 0.1, "{}: {dp} m apart", a.name);
            assert!(b.outcome.adaptive.is_some() && a.outcome.adaptive.is_none());
        }
    }
}

#[test]
fn a_breakpoint_within_1e_10_s_of_a_grid_point_costs_and_gives_what_one_on_it_does() {
    // A breakpoint within 1e-10 s of a grid point, before or after it, is taken as the grid
    // point (the common case of a schedule time that the grid's t0 + k h misses by a rounding,
    // down to one ulp). The step ends at the grid point, its staged inputs switch there and
    // not inside it, and the solver starts again with k₁ of the right limit: the run costs
    // what the jump on the grid point costs, to the step, and its samples are the same to the
    // force's jump over 3e-11 s (2 N × 3e-11 s / 11 kg = 5e-12 m/s). Before, staged inputs
    // that switched 3e-11 s before the step's end, inside it, cost 77 more accepted steps and
    // 32 more rejected ones; a breakpoint 3e-11 s after the grid point, held, was skipped and
    // the jump came one grid interval late (samples 1.8e-3 m/s off), and staged it cost 20
    // more rejected steps. A piecewise constant force is the same computation held or
    // staged. The three rejected steps are the first step after the restart at the jump,
    // which starts from the step size before it.
    let run = |t_b: f64, timing: InputTiming| {
        let mut jump = Jump { t_b, force_n: 2.0 };
        let (obs, out) = run_surge(&mut jump, timing, dopri5(1e-10, 1e-12));
        (obs.0, out.adaptive.unwrap())
    };
    let one_ulp = [
        f64::from_bits(1.0f64.to_bits() - 1),
        f64::from_bits(1.0f64.to_bits() + 1),
    ];
    let near = [1.0 - 3e-11, 1.0 + 3e-11, one_ulp[0], one_ulp[1]];
    for t_b in [1.005, 1.0].into_iter().chain(near) {
        assert_eq!(
            run(t_b, InputTiming::Stage).1,
            run(t_b, InputTiming::Held).1,
            "{t_b}"
        );
    }
    for timing in [InputTiming::Stage, InputTiming::Held] {
        let (on, on_stats) = run(1.0, timing);
        assert!(on_stats.rejected <= 3, "{on_stats:?}");
        for t_b in near {
            let (samples, stats) = run(t_b, timing);
            assert_eq!(stats, on_stats, "{t_b} {timing:?}");
            let worst = samples
                .iter()
                .zip(&on)
                .map(|(a, b)| (a.1 - b.1).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-11, "{t_b} {timing:?}: {worst:e} m/s");
        }
    }
}

#[test]
fn a_dopri5_run_whose_clock_starts_at_100_s_is_the_run_from_0_s_shifted() {
    // The grid, the breakpoints' snap to it and the next grid point after a restart are
    // counted from the start time t0, not from 0: the same runs with the clock at 100 s give
    // the same samples, to the rounding of the times (1.4e-14 s at 100 s, times a force slope
    // of 0.2 N/s over 11 kg: far below 1e-12 m/s), and the same counts. A jump 3e-11 s after a
    // grid point (snapped to it), a kink between grid points, and a ramp held at every grid
    // point (each step ending at the next grid point).
    let integrator = dopri5(1e-10, 1e-12);
    let compare = |a: (Surge, acutus::scenario::RunOutcome),
                   b: (Surge, acutus::scenario::RunOutcome),
                   what: &str| {
        assert_eq!(a.0.0.len(), b.0.0.len(), "{what}");
        for (j, (sa, sb)) in a.0.0.iter().zip(&b.0.0).enumerate() {
            assert!(
                (sb.0 - sa.0 - 100.0).abs() < 1e-12,
                "{what}: sample {j} at {}",
                sb.0
            );
            assert!(
                (sa.1 - sb.1).abs() < 1e-12,
                "{what}: sample {j}: {} {}",
                sa.1,
                sb.1
            );
        }
        assert_eq!(a.1.adaptive, b.1.adaptive, "{what}");
        assert_eq!(a.1.steps, b.1.steps, "{what}");
    };
    for timing in [InputTiming::Stage, InputTiming::Held] {
        let jump = |t0: f64| {
            let mut d = Jump {
                t_b: t0 + 1.0 + 3e-11,
                force_n: 2.0,
            };
            run_surge_from(t0, &mut d, timing, integrator)
        };
        compare(jump(0.0), jump(100.0), &format!("jump {timing:?}"));
        let kink = |t0: f64| {
            let f = PiecewiseLinear::new(
                vec![t0, t0 + 1.005, t0 + 100.0],
                vec![
                    Vector6::zeros(),
                    Vector6::zeros(),
                    Vector6::new(2.0 * 98.995, 0.0, 0.0, 0.0, 0.0, 0.0),
                ],
            );
            let mut d = Schedule::new(WrenchFrame::Body, Some(f));
            run_surge_from(t0, &mut d, timing, integrator)
        };
        compare(kink(0.0), kink(100.0), &format!("kink {timing:?}"));
        let ramp_and_jump = |t0: f64| {
            let mut d = RampAndJump {
                t0,
                jump: Jump {
                    t_b: t0 + 1.0 - 3e-11,
                    force_n: 2.0,
                },
            };
            run_surge_from(t0, &mut d, timing, integrator)
        };
        let (a, b) = (ramp_and_jump(0.0), ramp_and_jump(100.0));
        // Held, the ramp changes at every grid point and each step ends at the next one; the
        // jump just before a grid point, taken as it, costs no step of its own.
        if timing == InputTiming::Held {
            let stats = a.1.adaptive.unwrap();
            assert_eq!(
                stats.evaluations,
                2 + 6 * (stats.accepted + stats.rejected) + 499
            );
        }
        compare(a, b, &format!("ramp and jump {timing:?}"));
    }
}

/// A ramp 0.2 (t − t0) N plus a [`Jump`].
struct RampAndJump {
    t0: f64,
    jump: Jump,
}

impl Driver for RampAndJump {
    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        let mut u = self.jump.inputs(t, x);
        u.wrench_b[0] += 0.2 * (t - self.t0);
        u
    }
    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        let mut u = self.jump.inputs_before(t, x);
        u.wrench_b[0] += 0.2 * (t - self.t0);
        u
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.jump.next_breakpoint(t)
    }
}

#[test]
fn a_breakpoint_after_the_runs_end_changes_nothing_bit_for_bit() {
    // The run's last step ends at its end, whatever breakpoint lies beyond it: a ramp read at
    // stage times (steps across many grid points) with a jump at 5.5 s, in a 5 s run, gives
    // every sample and count of the ramp alone.
    let run = |t_b: f64| {
        let mut d = RampAndJump {
            t0: 0.0,
            jump: Jump { t_b, force_n: 2.0 },
        };
        run_surge(&mut d, InputTiming::Stage, dopri5(1e-10, 1e-12))
    };
    let (a, ra) = run(f64::INFINITY);
    let (b, rb) = run(5.5);
    assert_eq!(ra.adaptive, rb.adaptive);
    assert!(ra.adaptive.unwrap().accepted < 200, "{:?}", ra.adaptive);
    assert!(
        a.0.iter()
            .zip(&b.0)
            .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits())
    );
}

/// Inputs that jump at every grid point (a discrete controller's, here F_k = 0.2 k·h), read at
/// stage times, plus a [`Jump`].
struct SteppedAndJump {
    jump: Jump,
}

impl SteppedAndJump {
    fn stepped(&self, t: f64, before: bool) -> f64 {
        let k = (t / 0.01).round();
        // The left limit at a grid point is the previous interval's value.
        let k = if before && (t / 0.01 - k).abs() < 1e-9 {
            k - 1.0
        } else {
            (t / 0.01 + 1e-9).floor()
        };
        0.2 * k * 0.01
    }
}

impl Driver for SteppedAndJump {
    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        let mut u = self.jump.inputs(t, x);
        u.wrench_b[0] += self.stepped(t, false);
        u
    }
    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        let mut u = self.jump.inputs_before(t, x);
        u.wrench_b[0] += self.stepped(t, true);
        u
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.jump.next_breakpoint(t)
    }
}

#[test]
fn a_jump_just_before_a_grid_point_under_stepped_staged_inputs_costs_no_extra_rejections() {
    // Staged inputs that change at every grid point make each step end at the next one; a
    // schedule's jump 3e-11 s before a grid point is taken as that point, and its staged
    // inputs switch at the step's end, not inside it: the run costs what the jump on the grid
    // point costs, to the step.
    let stats = |t_b: f64| {
        let mut d = SteppedAndJump {
            jump: Jump { t_b, force_n: 2.0 },
        };
        run_surge(&mut d, InputTiming::Stage, dopri5(1e-10, 1e-12))
            .1
            .adaptive
            .unwrap()
    };
    assert_eq!(stats(1.0 - 3e-11), stats(1.0));
}

/// Stops at the first grid point at or after `t_stop`.
struct StopAt {
    t_stop: f64,
}

impl Driver for StopAt {
    fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
        let mut u = Inputs::default();
        u.wrench_b[0] = 1.0;
        u
    }
    fn after_step(&mut self, t: f64, _x: &StateVector) -> acutus::scenario::Flow {
        if t >= self.t_stop - 1e-12 {
            acutus::scenario::Flow::Stop
        } else {
            acutus::scenario::Flow::Continue
        }
    }
}

#[test]
fn a_dopri5_run_stopped_by_its_driver_says_so_and_one_run_to_its_end_says_that() {
    use acutus::scenario::StopReason;
    let (obs, out) = run_surge(
        &mut StopAt { t_stop: 1.0 },
        InputTiming::Held,
        dopri5(1e-8, 1e-10),
    );
    assert_eq!((out.reason, out.steps), (StopReason::Requested, 100));
    assert!(
        (out.t_s - 1.0).abs() < 1e-12 && obs.0.len() == 101,
        "{}",
        out.t_s
    );
    let (_, out) = run_surge(
        &mut StopAt { t_stop: 9.0 },
        InputTiming::Held,
        dopri5(1e-8, 1e-10),
    );
    assert_eq!((out.reason, out.steps), (StopReason::EndTime, 500));
}
