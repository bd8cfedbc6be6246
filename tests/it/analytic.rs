//! Analytic reference problems: the shared fixtures run through the full vehicle derivative and
//! integrator, compared with their closed-form solutions. A wrong sign, a missing term or a
//! wrong mass-matrix entry shows up as a wrong number here.

use acutus::config::{WrenchFrame, load_vehicle};
use acutus::fixtures;
use acutus::hydro::Restoring;
use acutus::hydro::RestoringParams;
use acutus::integrator::Method;
use acutus::output::OutputError;
use acutus::rigid_body::Coriolis;
use acutus::rigid_body::RigidBody;
use acutus::rigid_body::RigidBodyParams;
use acutus::scenario::{
    Observer, PiecewiseLinear, RunSettings, Sample, Schedule, StopReason, simulate,
};
use acutus::stepping::Stepper;
use acutus::vehicle::{
    Hull, IDX_POS, IDX_QUAT, IDX_RATE, IDX_VEL, Inputs, State, StateVector, Vehicle,
};
use approx::assert_relative_eq;
use nalgebra::{Vector3, Vector6};

/// Runs `n` steps of `method` at step `h` from `x0` with no external inputs.
fn run_free(vehicle: &Vehicle, method: Method, h: f64, n: usize, x0: &StateVector) -> StateVector {
    let tableau = method.tableau();
    let mut x = *x0;
    let mut stepper = Stepper::new(vehicle);
    for k in 0..n {
        x = stepper.step_staged(&tableau, k as f64 * h, h, &x, |_, _| Inputs::default());
    }
    x
}

fn surge_state(u0_m_s: f64) -> StateVector {
    State {
        v_b_m_s: Vector3::new(u0_m_s, 0.0, 0.0),
        ..State::default()
    }
    .to_vector()
}

/// RK4's stability polynomial R(z) = 1 + z + z²/2 + z³/6 + z⁴/24: one RK4 step of ẏ = λy
/// multiplies y by R(λh) exactly.
fn rk4_amplification(z: f64) -> f64 {
    1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0
}

#[test]
fn surge_decay_matches_closed_form() {
    // m = 4 kg, X_u̇ = 1 kg, X_u = 10 N·s/m: time constant τ = (m + X_u̇)/X_u = 0.5 s, so 10 s is
    // 20 τ and the run covers the whole decay. (A longer τ would put the RK4 error below
    // rounding and the test could not tell RK4 from a worse method.)
    let (m, x_udot, x_u) = (4.0, 1.0, 10.0);
    let vehicle = fixtures::surge_decay_body(m, x_udot, x_u);
    let tau = (m + x_udot) / x_u;
    let (h, n, u0) = (0.01, 1000, 1.5);
    let x = run_free(&vehicle, Method::Rk4, h, n, &surge_state(u0));
    let t = n as f64 * h;
    let exact = u0 * (-t / tau).exp();
    let rel_err = (x[IDX_VEL] - exact).abs() / exact;

    // Truncation bound: with z = -h/τ = -0.02, R(z)/e^z = 1 + |z|⁵/120 + O(z⁶), so after N steps
    // the relative error is N |z|⁵/120 = 2.7e-8. 1.1x that covers the O(z⁶) remainder (|z|/6
    // relative = 0.3%) and rounding (N·ε ≈ 2e-13).
    let z = -h / tau;
    let bound = 1.1 * n as f64 * z.abs().powi(5) / 120.0;
    assert!(
        rel_err <= bound,
        "relative error {rel_err:e} exceeds the RK4 bound {bound:e}"
    );
    // And the error is RK4's, not smaller by luck: the discrete solution of a linear ODE is
    // exactly u₀ R(z)^N. 1e-11 relative is 1000 steps of a few ulp each, with margin.
    assert_relative_eq!(
        x[IDX_VEL],
        u0 * rk4_amplification(z).powi(n as i32),
        max_relative = 1e-11
    );
    // Position x(t) = u₀ τ (1 - e^{-t/τ}): integrated through ṗ = R_nb v. Its error is bounded
    // by the velocity error integrated over time (≤ τ · u₀ · 2.7e-8 ≈ 2e-8 m); 1e-7 m relative
    // to 0.75 m covers that.
    assert_relative_eq!(
        x[IDX_POS],
        u0 * tau * (1.0 - (-t / tau).exp()),
        max_relative = 1e-7
    );
    // Nothing else moves: sway, heave and rotation have no forcing (exactly zero).
    assert_eq!(x.fixed_rows::<5>(IDX_VEL + 1).abs().max(), 0.0);
    assert_eq!(x[1], 0.0);
    assert_eq!(x[2], 0.0);
}

/// The terminal ascent speed s > 0 of the level cylinder: at steady state the heave equation
/// reads `D(ν)ν|_z + g_z = 0`, with `g_z = B - W` (level) and w = -s < 0 (rising), i.e.
/// `L s + Q s² = B - W` with the coefficients for ν_z < 0.
fn terminal_ascent_speed(vehicle: &Vehicle) -> f64 {
    let hull = vehicle.hull();
    let (l, q) = hull.damping().negative();
    let (l, q) = (l[(2, 2)], q[(2, 2)]);
    let net = hull.restoring().buoyancy_n() - hull.restoring().weight_n();
    assert!(
        net > 0.0 && q > 0.0,
        "fixture must be buoyant, quadratically damped"
    );
    (-l + (l * l + 4.0 * q * net).sqrt()) / (2.0 * q)
}

#[test]
fn buoyant_cylinder_reaches_terminal_heave_velocity() {
    let vehicle = fixtures::buoyant_cylinder();
    let s = terminal_ascent_speed(&vehicle);
    // The scenario file's comment quotes 0.1312 m/s for these coefficients: check the solver.
    assert_relative_eq!(s, 0.1312, max_relative = 1e-3); // 4 quoted digits
    let x = run_free(
        &vehicle,
        Method::Rk4,
        0.01,
        6000,
        &fixtures::at_rest_at_depth(20.0),
    );
    // Near terminal velocity the heave dynamics linearise to τ = M_ww/(L + 2Q s) ≈ 21.3/20.5
    // ≈ 1 s, so after 60 s the transient is e^-58 of the start; at the fixed point every RK4
    // stage is zero, so only rounding remains: 1e-10 relative leaves orders of magnitude.
    assert_relative_eq!(x[IDX_VEL + 2], -s, max_relative = 1e-10);
    // The CB sits on the vertical through the CG: nothing rotates or drifts sideways.
    assert_eq!(x[0], 0.0);
    assert_eq!(x[1], 0.0);
    assert_eq!(x.fixed_rows::<3>(IDX_RATE).abs().max(), 0.0);
    // It rose: 60 s at no more than s m/s, minus the ~1 s of acceleration.
    let risen = 20.0 - x[2];
    assert!(
        risen > 55.0 * s && risen < 60.0 * s,
        "rose {risen} m at terminal {s} m/s"
    );
}

#[test]
fn torque_free_body_conserves_energy_and_angular_momentum() {
    let vehicle = fixtures::torque_free_body();
    let inertia = vehicle.hull().rigid_body().inertia_o_kg_m2();
    // Mostly about the intermediate axis (Iyy = 0.5 between 0.2 and 0.9), with small
    // components on the other two: the unstable rotation that flips over and over
    // (Dzhanibekov effect), which exercises the full Euler-equation coupling.
    let x0 = State {
        omega_b_rad_s: Vector3::new(0.02, 1.0, 0.03),
        ..State::default()
    }
    .to_vector();
    let energy = |x: &StateVector| {
        let w: Vector3<f64> = x.fixed_rows::<3>(IDX_RATE).into_owned();
        0.5 * w.dot(&(inertia * w))
    };
    let momentum_n = |x: &StateVector| {
        let w: Vector3<f64> = x.fixed_rows::<3>(IDX_RATE).into_owned();
        State::from_vector(x).attitude.r_nb() * (inertia * w)
    };
    let (e0, l0) = (energy(&x0), momentum_n(&x0));

    let rk4 = Method::Rk4.tableau();
    let (h, n) = (1e-3, 100_000);
    let mut x = x0;
    let (mut max_de, mut max_dl_body, mut max_dl_world) = (0.0f64, 0.0f64, 0.0f64);
    let mut min_q = f64::INFINITY;
    let mut stepper = Stepper::new(&vehicle);
    for k in 0..n {
        x = stepper.step_staged(&rk4, k as f64 * h, h, &x, |_, _| Inputs::default());
        let w: Vector3<f64> = x.fixed_rows::<3>(IDX_RATE).into_owned();
        max_de = max_de.max((energy(&x) - e0).abs() / e0);
        max_dl_body = max_dl_body.max(((inertia * w).norm() - l0.norm()).abs() / l0.norm());
        max_dl_world = max_dl_world.max((momentum_n(&x) - l0).norm() / l0.norm());
        min_q = min_q.min(w.y);
    }
    // The rotation really tumbles: the intermediate-axis rate reverses (it would stay near
    // +1 rad/s if the gyroscopic term ω × Iω were missing or had the wrong sign).
    assert!(min_q < -0.9, "no flip: min q = {min_q}");
    // RK4 with h·|ω| = 1e-3 has a local error ~(h|ω|)⁵ = 1e-15 relative, so 1e5 steps drift by
    // at most ~1e-10 plus rounding ~1e5·ε = 2e-11: 1e-9 relative holds with margin, while a
    // first-order error (Euler, or a wrong term) would drift by ≥ 1e-3.
    assert!(max_de < 1e-9, "energy drift {max_de:e}");
    assert!(max_dl_body < 1e-9, "|I ω| drift {max_dl_body:e}");
    // The world-frame vector also involves the integrated attitude: the same bound holds
    // because the quaternion is integrated to the same order.
    assert!(max_dl_world < 1e-9, "R_nb I ω drift {max_dl_world:e}");
    // No translation is induced: v stays zero (ω × v with v = 0).
    assert_eq!(x.fixed_rows::<3>(IDX_VEL).abs().max(), 0.0);
}

#[test]
fn neutrally_buoyant_body_at_rest_stays_at_rest() {
    // The cylinder's hull, but with W = B acting at the same off-centre point, tilted: every
    // restoring force and moment cancels exactly, in any attitude.
    let cyl = fixtures::buoyant_cylinder();
    let hull = cyl.hull();
    let r = Vector3::new(0.05, -0.02, 0.1);
    let rb = hull.rigid_body();
    let w = rb.mass_kg() * 9.81;
    let hull = Hull::new(
        RigidBody::new(RigidBodyParams {
            mass_kg: rb.mass_kg(),
            r_g_m: r,
            inertia_cg_kg_m2: rb.inertia_cg_kg_m2(),
            coriolis: Coriolis::Included,
        }),
        hull.added_mass().clone(),
        hull.damping().clone(),
        Restoring::new(RestoringParams {
            weight_n: w,
            buoyancy_n: w,
            r_g_m: r,
            r_b_m: r,
        }),
    )
    .unwrap();
    let vehicle = Vehicle::new("neutral", *cyl.environment(), hull);
    let x0 = State::at_rest(
        Vector3::new(1.0, -2.0, 3.0),
        acutus::math::EulerZyx::from_degrees(25.0, -40.0, 120.0),
    )
    .to_vector();
    assert_eq!(
        vehicle.derivative(&x0, &Inputs::default()),
        StateVector::zeros()
    );
    let x = run_free(&vehicle, Method::Rk4, 0.01, 1000, &x0);
    // Position and velocities: exactly unchanged (every stage derivative is exactly zero).
    assert_eq!(x.fixed_rows::<3>(IDX_POS), x0.fixed_rows::<3>(IDX_POS));
    assert_eq!(x.fixed_rows::<6>(IDX_VEL), Vector6::zeros());
    // The quaternion is renormalised after each step: dividing by a norm that is 1 to within
    // an ulp can move each component by an ulp, hence 1e-15.
    let dq = (x.fixed_rows::<4>(IDX_QUAT) - x0.fixed_rows::<4>(IDX_QUAT)).abs();
    assert!(dq.max() <= 1e-15, "quaternion moved by {}", dq.max());
}

/// The cylinder with C_A switched off and C_RB on or off.
fn cylinder_with_coriolis(c_rb: bool) -> Vehicle {
    let cyl = fixtures::buoyant_cylinder();
    let hull = cyl.hull();
    let rb = hull.rigid_body();
    let hull = Hull::new(
        RigidBody::new(RigidBodyParams {
            mass_kg: rb.mass_kg(),
            r_g_m: rb.r_g_m(),
            inertia_cg_kg_m2: rb.inertia_cg_kg_m2(),
            coriolis: if c_rb {
                Coriolis::Included
            } else {
                Coriolis::Omitted
            },
        }),
        acutus::hydro::AddedMass::new(*hull.added_mass().m_a(), Coriolis::Omitted),
        hull.damping().clone(),
        hull.restoring().clone(),
    )
    .unwrap();
    Vehicle::new("cylinder", *cyl.environment(), hull)
}

#[test]
fn coriolis_switch_turns_the_centripetal_sway_term_on_and_off() {
    // Level, surging at u = 1.2 m/s and yawing at r = 0.5 rad/s, no sway: in the body frame the
    // only sway force is the rigid-body centripetal term -m r u (C_RB ν has m ω × v with
    // ω × v = [0, r u, 0]); damping acts on u and r only, and the level CB gives no sway force.
    let (u, r) = (1.2, 0.5);
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 5.0), Default::default());
    s.v_b_m_s = Vector3::new(u, 0.0, 0.0);
    s.omega_b_rad_s = Vector3::new(0.0, 0.0, r);
    let x = s.to_vector();

    let on = cylinder_with_coriolis(true);
    let m = on.hull().rigid_body().mass_kg();
    // M is diagonal for this fixture (CG at the origin, diagonal M_A), so v̇ = F_y / M_vv.
    let m_vv = on.hull().mass_matrix()[(1, 1)];
    assert_eq!(on.hull().mass_matrix()[(1, 5)], 0.0);
    let v_dot = on.derivative(&x, &Inputs::default())[IDX_VEL + 1];
    // One multiply-divide chain through M⁻¹ (computed by Cholesky): 1e-12 relative.
    assert_relative_eq!(v_dot, -m * r * u / m_vv, max_relative = 1e-12);
    // Sanity of the sign: without added mass v̇ = -r u, the body turning under a velocity
    // that stays fixed in {n}; with Y_v̇ > 0 the entrained water makes it smaller.
    assert!(v_dot < 0.0 && v_dot > -r * u);

    let off = cylinder_with_coriolis(false);
    let v_dot_off = off.derivative(&x, &Inputs::default())[IDX_VEL + 1];
    assert_eq!(v_dot_off, 0.0);

    // With C_A on as well, the added-mass term adds -X_u̇ u r to the sway force (the -a × ω
    // part of C_A ν with a = [X_u̇ u, 0, 0]): v̇ = -(m + X_u̇) r u / M_vv.
    let both = fixtures::buoyant_cylinder();
    let x_udot = both.hull().added_mass().m_a()[(0, 0)];
    let v_dot_both = both.derivative(&x, &Inputs::default())[IDX_VEL + 1];
    assert_relative_eq!(
        v_dot_both,
        -(m + x_udot) * r * u / m_vv,
        max_relative = 1e-12 // as above
    );
}

/// Checks every sample against a closed form and keeps the worst absolute error.
struct CompareSurge<F: Fn(f64) -> f64> {
    exact: F,
    max_abs_err: f64,
    samples: usize,
}

impl<F: Fn(f64) -> f64> Observer for CompareSurge<F> {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        let err = (s.x[IDX_VEL] - (self.exact)(s.t_s)).abs();
        self.max_abs_err = self.max_abs_err.max(err);
        self.samples += 1;
        Ok(())
    }
}

#[test]
fn constant_body_force_schedule_reaches_f_over_x_u() {
    // m + X_u̇ = 11 kg, X_u = 11 N·s/m: τ = 1 s. F = 5.5 N: u∞ = F/X_u = 0.5 m/s.
    let (m, x_udot, x_u, f) = (10.0, 1.0, 11.0, 5.5);
    let vehicle = fixtures::surge_decay_body(m, x_udot, x_u);
    let tau = (m + x_udot) / x_u;
    let force = PiecewiseLinear::new(vec![0.0], vec![Vector6::new(f, 0.0, 0.0, 0.0, 0.0, 0.0)]);
    let mut driver = Schedule::new(WrenchFrame::Body, Some(force));
    let settings = RunSettings::default()
        .with_duration_s(40.0)
        .and_then(|s| s.with_decimation(10))
        .expect("valid settings");
    let mut obs = CompareSurge {
        exact: |t: f64| f / x_u * (1.0 - (-t / tau).exp()),
        max_abs_err: 0.0,
        samples: 0,
    };
    let out = simulate(
        &vehicle,
        &settings,
        &surge_state(0.0),
        &mut driver,
        &mut obs,
    )
    .unwrap();
    assert_eq!(out.reason, StopReason::EndTime);
    assert_eq!(out.steps, 4000);
    assert_eq!(out.t_s, 40.0);
    // At least t = 0 and every 10th of 4000 steps (the runner may also show the observer
    // the unrecorded steps; every sample it sees is compared).
    assert!(obs.samples >= 401, "{} samples", obs.samples);
    // 40 τ: the transient is e^-40 ≈ 4e-18 of u∞, below rounding; at the fixed point RK4 is
    // exact, so 1e-12 relative is rounding only.
    assert_relative_eq!(out.state[IDX_VEL], f / x_u, max_relative = 1e-12);
    // Along the way the step response follows the closed form to RK4 accuracy:
    // (h/τ)⁵/120 per step, ≈ 1e-12 of u∞ over the run; 1e-10 m/s leaves margin.
    assert!(obs.max_abs_err < 1e-10, "max error {:e}", obs.max_abs_err);
}

#[test]
fn fixture_cylinder_matches_data_file() {
    // data/vehicles/cylinder/vehicle.toml claims to hold the same numbers as the fixture.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/vehicles/cylinder/vehicle.toml"
    );
    let file = load_vehicle(std::path::Path::new(path)).unwrap();
    let fix = fixtures::buoyant_cylinder();
    assert_eq!(file.environment(), fix.environment());
    let (a, b) = (file.hull(), fix.hull());
    // The file writes derived values (a = ρπr²L, inertias) as 16-17 digit decimals: they read
    // back to within an ulp or two of the fixture's computed values.
    assert_relative_eq!(*a.mass_matrix(), *b.mass_matrix(), max_relative = 1e-14);
    assert_eq!(a.damping(), b.damping());
    let (ra, rb) = (a.restoring(), b.restoring());
    assert_relative_eq!(ra.weight_n(), rb.weight_n(), max_relative = 1e-15);
    assert_relative_eq!(ra.buoyancy_n(), rb.buoyancy_n(), max_relative = 1e-15);
    assert_eq!(ra.r_g_m(), rb.r_g_m());
    assert_eq!(ra.r_b_m(), rb.r_b_m());
    assert_eq!(a.rigid_body().coriolis(), b.rigid_body().coriolis());
    assert_eq!(a.added_mass().coriolis(), b.added_mass().coriolis());
    assert_relative_eq!(
        a.rigid_body().inertia_cg_kg_m2(),
        b.rigid_body().inertia_cg_kg_m2(),
        max_relative = 1e-15
    );
}
