//! Aerial flight: analytic checks of the rotor and body model, and the corrected Acutus's
//! tuned autopilot against the targets.

use acutus::config::{Overrides, load_vehicle};
use acutus::scenario::{CaseResult, Scenario};
use acutus::stepping::Stepper;
use acutus::vehicle::{IDX_ROTOR, Inputs, Medium, State, Vehicle};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(rel)
}

fn corrected() -> Vehicle {
    load_vehicle(&data("vehicles/acutus/vehicle.toml")).unwrap()
}

fn run(rel: &str) -> CaseResult {
    let sc = Scenario::load(&data(rel), &Overrides::default()).unwrap();
    sc.simulate_all().remove(0).unwrap()
}

fn air() -> Inputs {
    Inputs {
        medium: Medium::Air,
        rotors_on: true,
        ..Inputs::default()
    }
}

#[test]
fn hover_rotor_speed_is_sqrt_of_weight_over_four_k_t() {
    // Four rotors with k_T = 6.4e-5 N s² carrying W = 77 N: ω = √(W / (4 k_T)) = 548.4 rad/s.
    let v = corrected();
    let w = v.aerial().hull().restoring().weight_n();
    let omega = (w / (4.0 * 6.4e-5)).sqrt();
    let mut u = air();
    u.rotors_rad_s[..4].fill(omega);
    let x = State::at_rest(Vector3::new(0.0, 0.0, -5.0), Default::default()).to_vector();
    let mut x = x;
    for k in 0..4 {
        x[IDX_ROTOR + k] = omega; // rotors already at speed (their lag state)
    }
    let dx = v.derivative(&x, &u);
    // Level, at rest, rotors at the hover speed: no acceleration at all (the rotors sit 0.20 m
    // above the CG on the thrust line through it, and their drag torques cancel in pairs).
    let acc = dx.fixed_rows::<6>(7);
    assert!(acc.amax() < 1e-12, "{acc}");
    // The shipped hover scenario holds exactly this speed once settled.
    let r = run("scenarios/hover.toml");
    let rpm = omega * 30.0 / std::f64::consts::PI;
    let final_speed = v.rotor_speed(0, &r.outcome.state, &air());
    assert!(
        (final_speed * 30.0 / std::f64::consts::PI - rpm).abs() < 1.0,
        "{final_speed} rad/s"
    );
}

#[test]
fn free_fall_with_rotors_off_follows_the_quadratic_drag_closed_form() {
    // Rotors stopped, level: m ẇ = W - c w|w| with c = Z_w|w| drag = 0.2667 N s²/m², so
    // w(t) = v_t tanh(g' t / v_t), v_t = √(W/c), g' = W/m.
    let v = corrected();
    let hull = v.aerial().hull();
    let (m, w) = (hull.rigid_body().mass_kg(), hull.restoring().weight_n());
    let c = hull.damping().positive().1[(2, 2)];
    let vt = (w / c).sqrt();
    let g = w / m;
    let rk4 = acutus::integrator::Method::Rk4.tableau();
    let mut x = State::at_rest(Vector3::new(0.0, 0.0, -100.0), Default::default()).to_vector();
    let h = 0.001;
    let mut stepper = Stepper::new(&v);
    for k in 0..3000 {
        x = stepper.step_staged(&rk4, k as f64 * h, h, &x, |_, _| air());
    }
    let want = vt * (g * 3.0 / vt).tanh();
    // RK4 at 1 ms on a smooth scalar ODE: error ~1e-12 m/s; 1e-9 leaves margin.
    assert!((x[9] - want).abs() < 1e-9, "w = {} vs {want}", x[9]);
    let z_want = -100.0 + vt * vt / g * (g * 3.0 / vt).cosh().ln();
    assert!((x[2] - z_want).abs() < 1e-8, "z = {} vs {z_want}", x[2]);
}

#[test]
fn rotor_drag_yaw_torque_has_the_sign_of_minus_the_spin() {
    // Only the two rotors spinning right-handed about -z (spin +1: front left, back right)
    // turning: their drag torque on the body is -spin·Q·(-z) = +Q z: positive yaw (nose right).
    let v = corrected();
    let mut u = air();
    let spins: Vec<f64> = v.rotors().iter().map(|r| r.spin()).collect();
    assert_eq!(spins, [1.0, -1.0, -1.0, 1.0]);
    let mut x = State::at_rest(Vector3::new(0.0, 0.0, -5.0), Default::default()).to_vector();
    for (k, s) in spins.iter().enumerate() {
        let w = if *s > 0.0 { 500.0 } else { 0.0 };
        u.rotors_rad_s[k] = w;
        x[IDX_ROTOR + k] = w;
    }
    let loads = v.loads(&x, &u);
    let q = 1.3e-6 * 500.0 * 500.0;
    assert!(
        (loads.rotors[5] - 2.0 * q).abs() < 1e-12,
        "{}",
        loads.rotors
    );
}

#[test]
fn gyroscopic_torque_follows_minus_omega_cross_h() {
    // Net rotor angular momentum h = J_r Σ spin_i ω_i (-z). With the +1 rotors faster by Δ,
    // Ω = 2Δ and h = -2 J_r Δ z; rolling at p: τ = -ω × h = 2 J_r Δ p (x × z) = -2 J_r Δ p y:
    // a nose-down pitch torque for p > 0 (precession of the net rotor momentum). Check it
    // against the vehicle's loads.
    let v = corrected();
    let (base, delta, p) = (500.0, 40.0, 0.3);
    let mut u = air();
    let mut x = State::at_rest(Vector3::new(0.0, 0.0, -5.0), Default::default()).to_vector();
    for (k, r) in v.rotors().iter().enumerate() {
        let w = if r.spin() > 0.0 { base + delta } else { base };
        u.rotors_rad_s[k] = w;
        x[IDX_ROTOR + k] = w;
    }
    let without = v.loads(&x, &u).rotors;
    x[10] = p; // roll rate
    let with = v.loads(&x, &u).rotors;
    let gyro = with - without;
    let j_r = 4e-4;
    assert!((gyro[4] + 2.0 * j_r * delta * p).abs() < 1e-12, "{gyro}");
    assert!(gyro[3].abs() < 1e-15 && gyro[5].abs() < 1e-15);
}

fn metric(r: &CaseResult, lp: &str, key: &str) -> f64 {
    r.metrics[lp][key]
        .as_f64()
        .unwrap_or_else(|| panic!("{lp}.{key}: {}", r.metrics[lp]))
}

#[test]
fn corrected_hover_holds_altitude_within_a_centimetre_without_saturating() {
    let r = run("scenarios/hover.toml");
    // From 0.2 m low, rolled 5° and yawing: within 1 cm over the second half of the run.
    assert!(
        metric(&r, "altitude", "max_abs_error_late") < 0.01,
        "{}",
        r.metrics["altitude"]
    );
    assert!(metric(&r, "altitude", "steady_state_error").abs() < 1e-3);
    // No rotor at its limits in hover: 5237 rpm against 0..8000.
    let v = corrected();
    for k in 0..4 {
        let w = v.rotor_speed(k, &r.outcome.state, &air());
        let (lo, hi) = v.rotors()[k].speed_limits_rad_s();
        assert!(w > lo + 0.1 * hi && w < 0.9 * hi, "rotor {k}: {w} rad/s");
    }
}

#[test]
fn corrected_altitude_step_settles_in_3_s_with_under_10_percent_overshoot() {
    let r = run("scenarios/altitude-step.toml");
    let settle = metric(&r, "altitude", "settling_time_s");
    let overshoot = metric(&r, "altitude", "overshoot_pct");
    assert!(settle < 3.0, "settling {settle} s");
    assert!(overshoot < 10.0, "overshoot {overshoot} %");
}

#[test]
fn corrected_pitch_step_settles_within_a_second() {
    let r = run("scenarios/pitch-step.toml");
    let settle = metric(&r, "pitch", "settling_time_s");
    assert!(settle < 1.0, "settling {settle} s: {}", r.metrics["pitch"]);
    assert!(metric(&r, "pitch", "overshoot_pct") < 10.0);
}
