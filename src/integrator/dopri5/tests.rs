//! Dormand-Prince 5(4) against its order conditions, problems with exact solutions (order of
//! the step, of the embedded solution and of the dense output; an eccentric Kepler orbit for
//! the step-size control) and the fixed-step RK4 on a 6-DOF vehicle.

use super::*;
use nalgebra::{Vector1, Vector2, Vector3, Vector4};

/// The coefficients as a 7-stage tableau: a (with row 7), c, and a weight vector.
fn sum(w: &[f64; 7], g: impl Fn(usize) -> f64) -> f64 {
    (0..7).map(|i| w[i] * g(i)).sum()
}

/// (Σ_j a_ij g(j)) for stage i.
fn a_times(i: usize, g: &dyn Fn(usize) -> f64) -> f64 {
    (0..i.min(6)).map(|j| A[i][j] * g(j)).sum()
}

/// The order conditions up to order `p` that a weight vector `w` must meet (Butcher's trees
/// up to order 5; Hairer et al., table II.2.2), as (value, required) pairs.
fn order_conditions(w: &[f64; 7], p: u32) -> Vec<(f64, f64, &'static str)> {
    let c = |i: usize| C[i];
    let ac = |i: usize| a_times(i, &c);
    let ac2 = |i: usize| a_times(i, &|j| C[j] * C[j]);
    let aac = |i: usize| a_times(i, &ac);
    let mut out = vec![(sum(w, |_| 1.0), 1.0, "b")];
    if p >= 2 {
        out.push((sum(w, c), 1.0 / 2.0, "bc"));
    }
    if p >= 3 {
        out.push((sum(w, |i| c(i).powi(2)), 1.0 / 3.0, "bc2"));
        out.push((sum(w, ac), 1.0 / 6.0, "bac"));
    }
    if p >= 4 {
        out.push((sum(w, |i| c(i).powi(3)), 1.0 / 4.0, "bc3"));
        out.push((sum(w, |i| c(i) * ac(i)), 1.0 / 8.0, "bcac"));
        out.push((sum(w, ac2), 1.0 / 12.0, "bac2"));
        out.push((sum(w, aac), 1.0 / 24.0, "baac"));
    }
    if p >= 5 {
        out.push((sum(w, |i| c(i).powi(4)), 1.0 / 5.0, "bc4"));
        out.push((sum(w, |i| c(i).powi(2) * ac(i)), 1.0 / 10.0, "bc2ac"));
        out.push((sum(w, |i| ac(i).powi(2)), 1.0 / 20.0, "b(ac)2"));
        out.push((sum(w, |i| c(i) * ac2(i)), 1.0 / 15.0, "bcac2"));
        out.push((
            sum(w, |i| a_times(i, &|j| C[j].powi(3))),
            1.0 / 20.0,
            "bac3",
        ));
        out.push((sum(w, |i| c(i) * aac(i)), 1.0 / 30.0, "bcaac"));
        out.push((
            sum(w, |i| a_times(i, &|j| C[j] * ac(j))),
            1.0 / 40.0,
            "bacac",
        ));
        out.push((sum(w, |i| a_times(i, &ac2)), 1.0 / 60.0, "baac2"));
        out.push((sum(w, |i| a_times(i, &aac)), 1.0 / 120.0, "baaac"));
    }
    out
}

#[test]
fn coefficients_meet_the_order_conditions() {
    // Rounding of sums of about ten terms of size up to 12: 1e-14.
    for (i, c) in C.iter().enumerate() {
        assert!((a_times(i, &|_| 1.0) - c).abs() < 1e-14, "row {i}");
    }
    for (value, want, tree) in order_conditions(&B, 5) {
        assert!((value - want).abs() < 1e-14, "b, {tree}: {value} vs {want}");
    }
    for (value, want, tree) in order_conditions(&B_HAT, 4) {
        assert!(
            (value - want).abs() < 1e-14,
            "b-hat, {tree}: {value} vs {want}"
        );
    }
    // The embedded solution is of order 4, not 5: one fifth-order condition fails.
    assert!(
        order_conditions(&B_HAT, 5)
            .iter()
            .any(|(v, w, _)| (v - w).abs() > 1e-6)
    );
    // The dense output's correction vanishes on linear solutions (all k_i equal).
    assert!(D.iter().sum::<f64>().abs() < 1e-14);
}

/// A nonautonomous test system with a closed-form solution: an oscillator, and
/// x₂' = −2 t x₂ (x₂ = e^(−t²)), the last checking the stage times.
fn oscillator(t: f64, x: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(x[1], -x[0], -2.0 * t * x[2])
}

fn oscillator_exact(t: f64) -> Vector3<f64> {
    Vector3::new(t.cos(), -t.sin(), (-t * t).exp())
}

/// A solver at (t, x) whose tolerances accept every step: it steps exactly the h it is given.
fn fixed<const N: usize>(
    t: f64,
    x: SVector<f64, N>,
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
) -> Dopri5<N> {
    Dopri5 {
        tol: Tolerances::new(0.1, 1e3).unwrap(),
        t,
        x,
        k1: f(t, &x),
        h: 0.0,
        h_max: f64::INFINITY,
        err_prev: 1e-4,
        stats: AdaptiveStats::default(),
    }
}

/// Global errors at t = 2 of the fifth- and fourth-order solutions, n fixed steps.
fn global_errors(n: usize) -> (f64, f64) {
    let h = 2.0 / n as f64;
    let (mut x5, mut x4) = (oscillator_exact(0.0), oscillator_exact(0.0));
    for k in 0..n {
        let t = k as f64 * h;
        let trial = fixed(t, x5, &mut oscillator).trial(h, &mut oscillator);
        x5 = trial.x1;
        let trial = fixed(t, x4, &mut oscillator).trial(h, &mut oscillator);
        x4 = trial.x1 - trial.e;
    }
    let exact = oscillator_exact(2.0);
    ((x5 - exact).amax(), (x4 - exact).amax())
}

#[test]
fn the_pair_converges_at_orders_five_and_four() {
    // Halving h divides the global error by 2^p. The observed order falls toward 5 as h does
    // (5.39, 5.21, 5.11 from 20 to 160 steps); between 80 and 160 steps the errors (7e-11 and
    // 2e-12, 4th order: 2e-9 and 1e-10) are far above rounding.
    let (e5a, e4a) = global_errors(80);
    let (e5b, e4b) = global_errors(160);
    let (p5, p4) = ((e5a / e5b).log2(), (e4a / e4b).log2());
    assert!((p5 - 5.0).abs() < 0.15, "order {p5}");
    assert!((p4 - 4.0).abs() < 0.15, "embedded order {p4}");
}

#[test]
fn the_dense_output_is_of_order_four_and_meets_the_end_points() {
    // The local error of u(t + h/2) from an exact start is O(h^5) for an interpolant of order
    // 4 (O(h^4) for the cubic Hermite interpolant that r_5 corrects): halving h divides it
    // by 32. Observed 4.79 from h = 0.1 to 0.05 and 4.94 from 0.05 to 0.025 (errors 1e-10
    // and 5e-12); the cubic would give 4.
    let local = |h: f64| {
        let t0 = 0.3;
        let mut s = fixed(t0, oscillator_exact(t0), &mut oscillator);
        s.h = h;
        let dense = s.step(t0 + h, oscillator).unwrap();
        assert_eq!(s.stats().rejected, 0);
        (dense.at(t0 + 0.5 * h) - oscillator_exact(t0 + 0.5 * h)).amax()
    };
    let p = (local(0.05) / local(0.025)).log2();
    assert!(
        (p - 5.0).abs() < 0.15,
        "local order of the dense output {p}"
    );

    // Ends: the step's states to rounding, the derivatives k_1 and k_7 to the error of a
    // central difference with step 1e-6 h (h² f''' / 6 and rounding / step: 1e-8).
    let (t0, h) = (0.3, 0.25);
    let x0 = oscillator_exact(t0);
    let mut s = fixed(t0, x0, &mut oscillator);
    s.h = h;
    let dense = s.step(t0 + h, oscillator).unwrap();
    assert_eq!(dense.at(t0), x0);
    // θ = ((t0 + h) − t0)/h is 1 within an ulp; the state moves by u' h dθ ≤ 1e-16 with it.
    assert!((dense.at(dense.t1()) - s.x()).amax() < 1e-15);
    let d = 1e-6 * h;
    let slope = |t: f64| (dense.at(t + d) - dense.at(t - d)) / (2.0 * d);
    assert!((slope(t0) - oscillator(t0, &x0)).amax() < 1e-8);
    assert!((slope(t0 + h) - oscillator(t0 + h, s.x())).amax() < 1e-8);
}

/// The Kepler problem (μ = 1) on an orbit of eccentricity e and semi-major axis 1, period 2π,
/// from perihelion; the exact position at time t from Kepler's equation M = E − e sin E.
fn kepler(_: f64, x: &Vector4<f64>) -> Vector4<f64> {
    let r3 = (x[0] * x[0] + x[1] * x[1]).powf(1.5);
    Vector4::new(x[2], x[3], -x[0] / r3, -x[1] / r3)
}

fn kepler_position(e: f64, t: f64) -> Vector2<f64> {
    let mut ea = t;
    for _ in 0..50 {
        ea -= (ea - e * ea.sin() - t) / (1.0 - e * ea.cos());
    }
    Vector2::new(ea.cos() - e, (1.0 - e * e).sqrt() * ea.sin())
}

const E: f64 = 0.8;

fn kepler_start() -> Vector4<f64> {
    Vector4::new(1.0 - E, 0.0, 0.0, ((1.0 + E) / (1.0 - E)).sqrt())
}

/// One orbit at tolerance `tol`: the largest position error over the accepted steps' ends and
/// 7 dense points inside each, the smallest and largest step, and the counts.
fn one_orbit(tol: f64) -> (f64, f64, f64, AdaptiveStats, f64) {
    let period = 2.0 * std::f64::consts::PI;
    let tols = Tolerances::new(tol, tol).unwrap();
    let mut s = Dopri5::new(0.0, kepler_start(), tols, 1.0, kepler).unwrap();
    let (mut err, mut h_min, mut h_max) = (0.0f64, f64::INFINITY, 0.0f64);
    s.integrate(period, kepler, |dense| {
        let h = dense.t1() - dense.t0();
        h_min = h_min.min(h);
        h_max = h_max.max(h);
        for j in 1..=8 {
            let t = dense.t0() + h * j as f64 / 8.0;
            let x = dense.at(t);
            err = err.max((Vector2::new(x[0], x[1]) - kepler_position(E, t)).amax());
        }
    })
    .unwrap();
    (err, h_min, h_max, s.stats(), s.t())
}

#[test]
fn the_step_size_follows_the_orbit_and_the_error_follows_the_tolerance() {
    let period = 2.0 * std::f64::consts::PI;
    let mut last: Option<(f64, AdaptiveStats)> = None;
    for tol in [1e-6, 1e-8, 1e-10] {
        let (err, h_min, h_max, stats, t) = one_orbit(tol);
        assert_eq!(t, period);
        // Derivative calls: 2 to start, 6 per step tried (FSAL).
        assert_eq!(stats.evaluations, 2 + 6 * (stats.accepted + stats.rejected));
        // At e = 0.8 the speed at perihelion is 9 times that at aphelion: the step follows.
        assert!(h_max / h_min > 20.0, "{h_min} .. {h_max}");
        // The global error over one orbit is the sum of the local errors the controller holds
        // near tol, amplified by the orbit's shear (an error in the orbit's energy becomes a
        // growing error in its phase): 194, 152 and 98 tol here. Bounded at 300 tol; the
        // proportionality below is the sharper check.
        assert!(err < 300.0 * tol, "tol {tol}: error {err}");
        if let Some((err_prev, stats_prev)) = last {
            // 100 times tighter: the error falls by more than 30, the steps grow by about
            // 100^(1/5) = 2.5 (between 2 and 3.2).
            assert!(err_prev / err > 30.0, "{err_prev} -> {err}");
            let growth = stats.accepted as f64 / stats_prev.accepted as f64;
            assert!((2.0..3.2).contains(&growth), "steps grew by {growth}");
        }
        last = Some((err, stats));
    }
}

#[test]
fn steps_keep_to_the_largest_step_and_land_on_the_end() {
    let tols = Tolerances::new(1e-3, 1e-3).unwrap();
    let mut s = Dopri5::new(0.0, oscillator_exact(0.0), tols, 0.07, oscillator).unwrap();
    let mut steps = Vec::new();
    s.integrate(1.0, oscillator, |d| steps.push((d.t0(), d.t1())))
        .unwrap();
    assert!(steps.iter().all(|(a, b)| b - a <= 0.07 + 1e-15));
    assert!(steps.windows(2).all(|w| w[0].1 == w[1].0));
    assert_eq!(s.t(), 1.0);
    assert_eq!(steps.last().unwrap().1, 1.0);
    // Integrating on from the end continues from it.
    s.integrate(1.5, oscillator, |_| {}).unwrap();
    assert_eq!(s.t(), 1.5);
    assert!((s.x() - oscillator_exact(1.5)).amax() < 1e-3);
}

#[test]
fn bad_tolerances_a_bad_start_and_a_blow_up_are_errors() {
    for (rtol, atol) in [
        (0.0, 1e-6),
        (f64::NAN, 1e-6),
        (0.5, 1e-6),
        (1e-6, 0.0),
        (1e-6, f64::INFINITY),
        (1e-6, -1.0),
    ] {
        let e = Tolerances::new(rtol, atol).unwrap_err();
        assert!(matches!(e, ToleranceError { .. }), "{e}");
    }
    assert_eq!(
        Tolerances::new(0.5, 1e-6).unwrap_err().to_string(),
        "rtol must be in [1e-14, 0.1], got 0.5"
    );
    let tols = Tolerances::new(1e-8, 1e-8).unwrap();
    assert_eq!(
        Dopri5::new(0.0, Vector2::zeros(), tols, 0.0, |_, x| *x)
            .unwrap_err()
            .to_string(),
        "h_max must be > 0, got 0"
    );
    let nan = |_: f64, x: &Vector2<f64>| Vector2::new(f64::NAN, x[0]);
    assert_eq!(
        Dopri5::new(0.0, Vector2::zeros(), tols, 1.0, nan).unwrap_err(),
        AdaptiveError::NonFiniteStart { t_s: 0.0 }
    );
    // x' = x², x(0) = 1: x = 1/(1 − t), singular at t = 1. The solver must stop near it with
    // an error, not run past it.
    let blow_up = |_: f64, x: &Vector2<f64>| Vector2::new(x[0] * x[0], 0.0);
    let mut s = Dopri5::new(0.0, Vector2::new(1.0, 0.0), tols, 1.0, blow_up).unwrap();
    match s.integrate(2.0, blow_up, |_| {}) {
        Err(AdaptiveError::StepSizeUnderflow { t_s, .. }) => {
            assert!((t_s - 1.0).abs() < 1e-3, "stopped at {t_s}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_six_dof_vehicle_matches_rk4_at_a_small_step() {
    // The buoyant cylinder (crate::fixtures) in motion, 5 s: Dormand-Prince at rtol = atol =
    // 1e-12 against RK4 at 1 ms, whose error (h⁴ terms of the body's fastest mode, ~10 s⁻¹) is
    // near 1e-12 too. Both within 1e-9 of each other, the quaternion unnormalised in both.
    use crate::vehicle::{Inputs, STATE_DIM};
    let v = crate::fixtures::buoyant_cylinder();
    let u = Inputs::default();
    let f = |_: f64, x: &SVector<f64, STATE_DIM>| v.derivative(x, &u);
    let x0 = crate::fixtures::cylinder_in_motion();
    let rk4 = super::super::Method::Rk4.tableau();
    let mut x = x0;
    for k in 0..5000 {
        x = rk4.step(k as f64 * 1e-3, 1e-3, &x, f);
    }
    let tols = Tolerances::new(1e-12, 1e-12).unwrap();
    let mut s = Dopri5::new(0.0, x0, tols, 1.0, f).unwrap();
    s.integrate(5.0, f, |_| {}).unwrap();
    assert!((s.x() - x).amax() < 1e-9, "{}", (s.x() - x).amax());
    // The same accuracy for fewer than half RK4's 20 000 derivative calls (7 730 here).
    assert!(s.stats().evaluations < 10_000, "{:?}", s.stats());
}

#[test]
fn a_restart_takes_the_new_state_keeps_the_step_size_and_costs_one_call() {
    // x' = −x from 1: after 0.5 s, restart at x = 2 (a reset). The solution from there is
    // 2 e^{−(t − 0.5)}, which the solver follows to its tolerance; the step size it had
    // learned carries over, and the counts grow by exactly one derivative call.
    let f = |_: f64, x: &Vector1<f64>| -x;
    let tols = Tolerances::new(1e-10, 1e-12).unwrap();
    let mut s = Dopri5::new(0.0, Vector1::new(1.0), tols, 1.0, f).unwrap();
    s.integrate(0.5, f, |_| {}).unwrap();
    assert!((s.x()[0] - (-0.5f64).exp()).abs() < 1e-9);
    let (h, before) = (s.next_step_s(), s.stats());
    s.restart(0.5, Vector1::new(2.0), f).unwrap();
    assert_eq!((s.t(), s.x()[0], s.next_step_s()), (0.5, 2.0, h));
    assert_eq!(
        s.stats(),
        AdaptiveStats {
            evaluations: before.evaluations + 1,
            ..before
        }
    );
    s.integrate(1.5, f, |_| {}).unwrap();
    assert!(
        (s.x()[0] - 2.0 * (-1.0f64).exp()).abs() < 1e-9,
        "{}",
        s.x()[0]
    );
    // A restart where the derivative is not finite is refused, at its time.
    let nan = |_: f64, _: &Vector1<f64>| Vector1::new(f64::NAN);
    assert_eq!(
        s.restart(1.5, Vector1::new(1.0), nan).unwrap_err(),
        AdaptiveError::NonFiniteStart { t_s: 1.5 }
    );
    // A projection changes the state reached and nothing else.
    let (t, h) = (s.t(), s.next_step_s());
    s.project(|x| x[0] = 3.0);
    assert_eq!((s.t(), s.x()[0], s.next_step_s()), (t, 3.0, h));
}
