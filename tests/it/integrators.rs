//! The explicit Runge-Kutta methods: observed order of convergence on problems with a known
//! solution (alone and through the full vehicle), exact derivative-call counts, and the two
//! input timings.

use acutus::config::{InputTiming, WrenchFrame};
use acutus::fixtures;
use acutus::integrator::{ButcherTableau, Method};
use acutus::output::OutputError;
use acutus::scenario::{
    Driver, Observer, PiecewiseLinear, RunSettings, Sample, Schedule, simulate,
};
use acutus::stepping::Stepper;
use acutus::vehicle::{IDX_VEL, Inputs, State, StateVector};
use nalgebra::{SVector, Vector1, Vector2, Vector3, Vector6};
use std::cell::Cell;

/// Integrates `f` from `y0` at t = 0 to `t_end` in `n` equal steps.
fn integrate<const N: usize>(
    tableau: &ButcherTableau,
    t_end: f64,
    n: usize,
    y0: SVector<f64, N>,
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
) -> SVector<f64, N> {
    let h = t_end / n as f64;
    let mut y = y0;
    for k in 0..n {
        y = tableau.step(k as f64 * h, h, &y, &f);
    }
    y
}

/// e(h)/e(h/2) divided by the 2^p it should approach.
fn normalised_ratio(err_h: f64, err_h2: f64, order: u32) -> f64 {
    err_h / err_h2 / 2f64.powi(order as i32)
}

// The global error is C h^p (1 + O(h)); the step counts below keep the O(h) correction under a
// few percent for every method while keeping RK4's error (~h⁴) well above rounding (1e-13).
// The band [0.85, 1.15] then separates order p from p ± 1 (ratio/2^p would be 0.5 or 2).
const BAND: std::ops::RangeInclusive<f64> = 0.85..=1.15;

#[test]
fn observed_order_on_the_linear_oscillator() {
    // x'' = -x, x(0) = 1, x'(0) = 0: x = cos t, x' = -sin t. Over 2 s (a third of a period).
    let f = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -y[0]);
    let t_end: f64 = 2.0;
    let exact = Vector2::new(t_end.cos(), -t_end.sin());
    for m in Method::ALL {
        let tab = m.tableau();
        let n = 200;
        let e1 = (integrate(&tab, t_end, n, Vector2::new(1.0, 0.0), f) - exact).norm();
        let e2 = (integrate(&tab, t_end, 2 * n, Vector2::new(1.0, 0.0), f) - exact).norm();
        let r = normalised_ratio(e1, e2, tab.order);
        assert!(BAND.contains(&r), "{m}: e(h)/e(h/2)/2^{} = {r}", tab.order);
    }
}

#[test]
fn observed_order_on_exponential_growth() {
    // ẏ = λ y with λ = 0.7 (growing, so no error cancellation), y = e^{λt}, over 3 s; the
    // stage times are passed but the problem is autonomous, so a t-dependent variant follows.
    let lambda = 0.7;
    let f = move |_t: f64, y: &Vector1<f64>| lambda * y;
    let exact = (lambda * 3.0f64).exp();
    for m in Method::ALL {
        let tab = m.tableau();
        let e1 = (integrate(&tab, 3.0, 150, Vector1::new(1.0), f)[0] - exact).abs();
        let e2 = (integrate(&tab, 3.0, 300, Vector1::new(1.0), f)[0] - exact).abs();
        let r = normalised_ratio(e1, e2, tab.order);
        assert!(BAND.contains(&r), "{m}: ratio/2^p = {r}");
    }
}

#[test]
fn observed_order_with_explicit_time_dependence() {
    // ẏ = cos t, y(0) = 0: y = sin t. Only the stage times c_i carry the information, so a wrong
    // c vector (or passing t instead of t + c_i h) breaks the order.
    let f = |t: f64, _y: &Vector1<f64>| Vector1::new(t.cos());
    let exact = 2.5f64.sin();
    for m in Method::ALL {
        let tab = m.tableau();
        let e1 = (integrate(&tab, 2.5, 100, Vector1::new(0.0), f)[0] - exact).abs();
        let e2 = (integrate(&tab, 2.5, 200, Vector1::new(0.0), f)[0] - exact).abs();
        let r = normalised_ratio(e1, e2, tab.order);
        assert!(BAND.contains(&r), "{m}: ratio/2^p = {r}");
    }
}

#[test]
fn observed_order_on_the_full_vehicle_surge_decay() {
    // Through Stepper::step_staged (M⁻¹, damping, kinematics, quaternion renormalisation): surge decay
    // with τ = (m + X_u̇)/X_u = 0.5 s against u₀ e^{-t/τ} at t = 2 s.
    let (m, x_udot, x_u) = (4.0, 1.0, 10.0);
    let vehicle = fixtures::surge_decay_body(m, x_udot, x_u);
    let tau = (m + x_udot) / x_u;
    let (u0, t_end) = (1.0, 2.0);
    let exact = u0 * (-t_end / tau).exp();
    let x0 = State {
        v_b_m_s: Vector3::new(u0, 0.0, 0.0),
        ..State::default()
    }
    .to_vector();
    let run = |tab: &ButcherTableau, n: usize| {
        let h = t_end / n as f64;
        let mut x = x0;
        let mut stepper = Stepper::new(&vehicle);
        for k in 0..n {
            x = stepper.step_staged(tab, k as f64 * h, h, &x, |_, _| Inputs::default());
        }
        (x[IDX_VEL] - exact).abs()
    };
    // h/τ = 0.02 and 0.01 for Euler to Bs3 (the O(h/τ) correction is then ~1-2%); RK4 at
    // h/τ = 0.1 and 0.05 so that its error (~2e-8 relative) stays far above rounding.
    for (m, n) in Method::ALL.into_iter().zip([200, 200, 200, 40]) {
        let tab = m.tableau();
        let r = normalised_ratio(run(&tab, n), run(&tab, 2 * n), tab.order);
        assert!(BAND.contains(&r), "{m}: ratio/2^p = {r}");
    }
}

#[test]
fn derivative_calls_per_step_through_the_vehicle() {
    let vehicle = fixtures::buoyant_cylinder();
    let x = fixtures::cylinder_in_motion();
    let (t, h) = (2.0, 0.01);
    for (m, stages) in Method::ALL.into_iter().zip([1usize, 2, 3, 4]) {
        let tab = m.tableau();
        assert_eq!(tab.stages, stages, "{m}");
        // Stepper::step_staged calls the inputs closure exactly once per derivative evaluation.
        let mut times = Vec::new();
        Stepper::new(&vehicle).step_staged(&tab, t, h, &x, |ts, _| {
            times.push(ts);
            Inputs::default()
        });
        assert_eq!(times.len(), stages, "{m}");
        // at t + c_i h, in order
        let expect: Vec<f64> = tab.c[..stages].iter().map(|c| t + c * h).collect();
        assert_eq!(times, expect, "{m}");
        // And directly through the tableau.
        let mut n = 0;
        tab.step(t, h, &x, |_, xs| {
            n += 1;
            vehicle.derivative(xs, &Inputs::default())
        });
        assert_eq!(n, stages, "{m}");
    }
}

/// A schedule that counts how often the runner asks it for inputs.
struct Counting<D> {
    inner: D,
    calls: Cell<u64>,
}

impl<D: Driver> Driver for Counting<D> {
    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        self.calls.set(self.calls.get() + 1);
        self.inner.inputs(t, x)
    }
}

struct Last(Option<(f64, StateVector)>, u64);

impl Observer for Last {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        self.0 = Some((s.t_s, *s.x));
        self.1 += 1;
        Ok(())
    }
}

fn settings(method: Method, timing: InputTiming, dt_s: f64, duration_s: f64) -> RunSettings {
    RunSettings::new(dt_s, duration_s)
        .expect("valid settings")
        .with_method(method)
        .with_input_timing(timing)
}

fn ramp_schedule(slope_n_s: f64) -> Schedule {
    // Surge force F(t) = k t, linear up to 100 s (beyond the runs here).
    let f = PiecewiseLinear::new(
        vec![0.0, 100.0],
        vec![
            Vector6::zeros(),
            Vector6::new(100.0 * slope_n_s, 0.0, 0.0, 0.0, 0.0, 0.0),
        ],
    );
    Schedule::new(WrenchFrame::Body, Some(f))
}

#[test]
fn runner_input_calls_per_step() {
    // Held: once per step, plus once per recorded sample (inputs are part of the sample).
    // Stage: once per stage, plus once per sample.
    let vehicle = fixtures::buoyant_cylinder();
    let x0 = fixtures::cylinder_in_motion();
    let n_steps = 50;
    for m in Method::ALL {
        let stages = m.tableau().stages as u64;
        for (timing, per_step) in [(InputTiming::Held, 1), (InputTiming::Stage, stages)] {
            let mut d = Counting {
                inner: ramp_schedule(1.0),
                calls: Cell::new(0),
            };
            let mut obs = Last(None, 0);
            let s = settings(m, timing, 0.01, 0.5);
            simulate(&vehicle, &s, &x0, &mut d, &mut obs).unwrap();
            assert_eq!(obs.1, n_steps + 1, "{m} {timing:?}");
            assert_eq!(
                d.calls.get(),
                n_steps * per_step + n_steps + 1,
                "{m} {timing:?}"
            );
        }
    }
}

#[test]
fn input_timing_matters_only_for_time_varying_inputs() {
    let vehicle = fixtures::surge_decay_body(10.0, 1.0, 11.0);
    let x0 = State::default().to_vector();
    let run = |d: &mut Schedule, timing: InputTiming| {
        let mut obs = Last(None, 0);
        simulate(
            &vehicle,
            &settings(Method::Rk4, timing, 0.01, 5.0),
            &x0,
            d,
            &mut obs,
        )
        .unwrap()
        .state
    };
    // Constant inputs: evaluating them once or at every stage gives the same numbers, bit for
    // bit (the same value enters the same arithmetic).
    let constant = || {
        let f = PiecewiseLinear::new(vec![0.0], vec![Vector6::new(3.0, 0.0, 0.5, 0.0, 0.1, 0.0)]);
        Schedule::new(WrenchFrame::Body, Some(f))
    };
    assert_eq!(
        run(&mut constant(), InputTiming::Held),
        run(&mut constant(), InputTiming::Stage)
    );

    // A ramp F = k t: (m + X_u̇) u̇ = -X_u u + k t has u(t) = (k/X_u)(t - τ + τ e^{-t/τ}).
    let (m_eff, x_u, k) = (11.0, 11.0, 2.0);
    let tau = m_eff / x_u;
    let t: f64 = 5.0;
    let exact = k / x_u * (t - tau + tau * (-t / tau).exp());
    let held = run(&mut ramp_schedule(k), InputTiming::Held)[IDX_VEL];
    let stage = run(&mut ramp_schedule(k), InputTiming::Stage)[IDX_VEL];
    assert_ne!(held, stage);
    // Stage timing sees the ramp at c_i h and keeps RK4's order: error ~ (h/τ)⁴ relative to
    // the lag term, 1e-10 m/s is far above that and far below the held error.
    assert!(
        (stage - exact).abs() < 1e-10,
        "stage error {}",
        stage - exact
    );
    // Held timing is a zero-order hold: the force lags by h/2 on average, so u lags by
    // u̇ h/2 = (k/X_u)(1 - e^{-t/τ}) h/2 at sample times (ripple of relative size h/τ = 1%).
    let h = 0.01;
    let lag = k / x_u * (1.0 - (-t / tau).exp()) * h / 2.0;
    let held_err = exact - held;
    assert!(
        (held_err / lag - 1.0).abs() < 0.05, // 5 x the 1% ripple
        "held error {held_err:e}, expected ZOH lag {lag:e}"
    );
}
