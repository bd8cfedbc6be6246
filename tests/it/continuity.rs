//! Physical continuity of the corrected transitions (issue item "physical transitions"): no
//! state is reset. Every step-to-step change of velocity and attitude is bounded by what the
//! step's forces and rates can produce; a reset (the published model's `hold`, which zeroes the
//! velocities at the surface) is not.

use super::cli::root;
use acutus::config::Overrides;
use acutus::output::OutputError;
use acutus::scenario::{Observer, Plan, Sample, Scenario, simulate};
use acutus::vehicle::{IDX_QUAT, IDX_RATE, IDX_VEL, Inputs, StateVector, Vehicle};

/// Every sample's time, state and inputs.
#[derive(Default)]
struct Keep(Vec<(f64, StateVector, Inputs)>);

impl Observer for Keep {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        self.0.push((s.t_s, *s.x, *s.inputs));
        Ok(())
    }
}

/// The largest ratio, over the run's steps, of each change to what the step can produce:
/// |Δν|∞ / (h · max(|ν̇_k|∞, |ν̇_{k+1}|∞)) and the attitude's rotation angle over
/// h · max(|ω_k|, |ω_{k+1}|), with ν̇ from the vehicle's derivative at each end (the inputs of
/// each sample). An explicit step's change is h times a weighted mean of its stages'
/// derivatives, so a ratio well above 1 (here: above 1.5, room for the derivative to vary
/// inside a step) is a change no force made. Changes below 1e-9 are rounding and not counted.
fn worst_ratio(path: &str) -> (f64, f64, f64) {
    let sc = Scenario::load(&root().join(path), &Overrides::default()).unwrap();
    let v: &Vehicle = sc.vehicle();
    let Plan::Transition(t) = sc.cases()[0].plan() else {
        panic!("{path}: a transition");
    };
    let mut keep = Keep::default();
    let x0 = sc.initial().to_vector();
    simulate(v, sc.settings(), &x0, &mut (**t).clone(), &mut keep).unwrap();
    let (mut nu_ratio, mut att_ratio, mut t_worst) = (0.0f64, 0.0f64, 0.0);
    for w in keep.0.windows(2) {
        let ((t0, x0, u0), (t1, x1, u1)) = (&w[0], &w[1]);
        let h = t1 - t0;
        if h <= 0.0 {
            continue;
        }
        let f0 = v.derivative(x0, u0);
        let f1 = v.derivative(x1, u1);
        let nu_dot = |f: &StateVector| f.fixed_rows::<6>(IDX_VEL).amax();
        let d_nu = (x1.fixed_rows::<6>(IDX_VEL) - x0.fixed_rows::<6>(IDX_VEL)).amax();
        if d_nu > 1e-9 {
            let r = d_nu / (h * nu_dot(&f0).max(nu_dot(&f1)));
            if r > nu_ratio {
                (nu_ratio, t_worst) = (r, *t0);
            }
        }
        let q0 = x0.fixed_rows::<4>(IDX_QUAT);
        let q1 = x1.fixed_rows::<4>(IDX_QUAT);
        let angle = 2.0 * q0.dot(&q1).abs().min(1.0).acos();
        if angle > 1e-9 {
            let omega = x0
                .fixed_rows::<3>(IDX_RATE)
                .norm()
                .max(x1.fixed_rows::<3>(IDX_RATE).norm());
            att_ratio = att_ratio.max(angle / (h * omega));
        }
    }
    (nu_ratio, att_ratio, t_worst)
}

#[test]
fn the_corrected_blend_transitions_change_no_state_beyond_what_the_forces_make() {
    // Measured: at most 1.00007 for ν and 1.04 for the attitude (water to air at 42.7 s, air
    // to water at 15.4 s).
    for path in [
        "data/scenarios/water-to-air-blend.toml",
        "data/scenarios/air-to-water-blend.toml",
    ] {
        let (nu, att, t) = worst_ratio(path);
        assert!(
            nu < 1.5,
            "{path}: Δν {nu} times what the forces make, at {t} s"
        );
        assert!(
            att < 1.5,
            "{path}: rotation {att} times what the rates make"
        );
    }
}

#[test]
fn the_hold_at_the_surface_is_a_reset_the_bound_sees() {
    // The corrected transitions with the published model's hold: the velocities are zeroed
    // when the hold begins, a change no force of that step makes (measured: 72 744 times at
    // 18.9 s out of the water, 1 967 times at 7.6 s into it). The bound is not too loose to
    // see a reset; the hold is yet to be retired for the corrected vehicle.
    for path in [
        "data/scenarios/water-to-air.toml",
        "data/scenarios/air-to-water.toml",
    ] {
        let (nu, _, t) = worst_ratio(path);
        assert!(
            nu > 100.0,
            "{path}: Δν only {nu} times what the forces make (at {t} s)"
        );
    }
}
