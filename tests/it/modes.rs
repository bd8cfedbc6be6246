//! Linearisation and modes (`acutus::analysis::{linearize, modes}`): a body with known
//! decoupled modes, the step study of the central differences, and the largest stable step
//! that a run at a larger one confirms.

use super::cli::{acutus, root};
use acutus::analysis::{self, Cruise, Thrust, Trim};
use acutus::config::{Source, VehicleConfig, load_vehicle};
use acutus::integrator::Method;
use acutus::vehicle::{Inputs, Vehicle};
use nalgebra::{Complex, Vector3};

/// A neutrally buoyant cylinder (W = B = 98.1 N) with its CB 1 cm above the CG, diagonal
/// added mass and linear damping only: at rest and level its modes decouple.
const NEUTRAL_CYLINDER: &str = "\
name = \"neutral-cylinder\"
[rigid_body]
mass_kg = 10.0
inertia_kg_m2 = [0.018, 0.8423333333333333, 0.8423333333333333]
[restoring]
buoyancy_n = 98.1
cb_m = [0.0, 0.0, -0.01]
[added_mass]
matrix_kg = [1.0, 11.0, 11.0, 0.002, 0.9, 0.9]
[damping]
linear_si = [2.0, 10.0, 12.0, 0.1, 2.0, 3.0]
";

fn neutral_cylinder() -> Vehicle {
    let src = Source::from_text(
        &root().join("neutral-cylinder.toml"),
        NEUTRAL_CYLINDER.into(),
    );
    src.parse::<VehicleConfig>().unwrap().build(&src).unwrap()
}

/// The trim at rest: nothing to solve but the attitude (level).
fn at_rest(v: &Vehicle) -> Trim {
    let target = Cruise::straight_level(Vector3::new(0.0, 0.0, 5.0), Thrust::Given);
    analysis::cruise(v, &target, &Inputs::default()).unwrap()
}

#[test]
fn a_neutral_cylinders_modes_are_its_analytic_decoupled_ones() {
    // m_i λ + d_i = 0 for surge, sway, heave and yaw, m_i the rigid-body plus added mass and d_i
    // the linear damping; (I + K_ṗ) λ² + K_p λ + W·BG = 0 for roll and (I + M_q̇) λ² + M_q λ +
    // W·BG = 0 for pitch, BG = 0.01 m; four neutral modes (x, y, z, ψ). Central differences are
    // exact on a linear map up to rounding: 1e-8 /s.
    let v = neutral_cylinder();
    let lin = analysis::linearize(&v, &at_rest(&v));
    let modes = analysis::modes(&lin, &Method::Rk4.tableau());
    let wbg = 98.1 * 0.01;
    let second = |i: f64, d: f64| {
        let disc = Complex::new(d * d - 4.0 * i * wbg, 0.0).sqrt();
        (Complex::new(-d, 0.0) + disc) / (2.0 * i)
    };
    let expected: [(Complex<f64>, &str); 6] = [
        (Complex::new(-2.0 / 11.0, 0.0), "surge"),
        (Complex::new(-10.0 / 21.0, 0.0), "sway-yaw"),
        (Complex::new(-12.0 / 21.0, 0.0), "heave-pitch"),
        (
            Complex::new(-3.0 / (0.8423333333333333 + 0.9), 0.0),
            "sway-yaw",
        ),
        (second(0.018 + 0.002, 0.1), "roll"),
        (second(0.8423333333333333 + 0.9, 2.0), "heave-pitch"),
    ];
    for (lambda, motion) in expected {
        let lambda = if lambda.im < 0.0 {
            lambda.conj()
        } else {
            lambda
        };
        let found = modes
            .iter()
            .find(|m| (m.eigenvalue - lambda).norm() < 1e-8 && m.motion == motion);
        assert!(found.is_some(), "{lambda} ({motion}) not in {modes:#?}");
    }
    let neutral: Vec<_> = modes.iter().filter(|m| m.motion == "neutral").collect();
    assert_eq!(neutral.len(), 4, "{modes:#?}");
    assert!(
        neutral
            .iter()
            .all(|m| m.largest_stable_step_s.is_none() && m.damping_ratio.is_none())
    );
    // Roll is a pair (K_p² < 4 I W BG): ζ = K_p / (2 √(I W BG)), period 2π/ω_d.
    let roll = modes.iter().find(|m| m.motion == "roll").unwrap();
    let zeta = 0.1 / (2.0 * (0.02 * wbg).sqrt());
    assert!(
        (roll.damping_ratio.unwrap() - zeta).abs() < 1e-8,
        "{roll:?}"
    );
    let omega_d = (4.0 * 0.02 * wbg - 0.01f64).sqrt() / (2.0 * 0.02);
    let period = roll.period_s.unwrap();
    assert!(
        (period - std::f64::consts::TAU / omega_d).abs() < 1e-6,
        "{roll:?}"
    );
    assert!(roll.oscillatory && roll.time_constant_s.is_none());
    // Surge is first order: τ = (m + X_u̇) / X_u = 11 / 2 s.
    let surge = modes.iter().find(|m| m.motion == "surge").unwrap();
    assert!(
        (surge.time_constant_s.unwrap() - 5.5).abs() < 1e-8,
        "{surge:?}"
    );
    assert!(surge.period_s.is_none() && (surge.damping_ratio.unwrap() - 1.0).abs() < 1e-12);
    // The fastest mode sets RK4's step: a real λ = −d/m gives 2.785/|λ|.
    let (h, m) = analysis::step_limit(&modes).unwrap();
    let fastest = modes
        .iter()
        .filter(|m| m.motion != "neutral")
        .map(|m| m.eigenvalue.norm())
        .fold(0.0, f64::max);
    assert_eq!(m.eigenvalue.norm(), fastest);
    assert!(h > 0.0 && h < 2.8 / fastest, "{h}");
}

#[test]
fn the_step_study_shows_second_order_differences_down_to_rounding() {
    // The corrected Acutus about its 12 V trim: A from steps 1e-3 .. 1e-7 (relative); the
    // change between successive steps falls by about 100 per decade (O(h²)) until rounding
    // (ε/h) takes over: the shipped step, 1e-6, sits where the two meet, below 1e-7 of A's
    // largest entry.
    let v = load_vehicle(&root().join("data/vehicles/acutus/vehicle.toml")).unwrap();
    let mut u = Inputs::default();
    u.thrusters_v[0] = 12.0;
    let target = Cruise::straight_level(Vector3::new(0.0, 0.0, 5.0), Thrust::Given);
    let t = analysis::cruise(&v, &target, &u).unwrap();
    let study = analysis::linear::step_study(&v, &t, &[1e-3, 1e-4, 1e-5, 1e-6, 1e-7]);
    let scale = analysis::linearize(&v, &t).a.amax();
    assert!(study[0] / study[1] > 30.0, "{study:?}");
    assert!(study[2] < 1e-7 * scale, "{study:?} (A up to {scale})");
}

#[test]
fn every_shipped_fixed_step_scenario_runs_within_its_methods_largest_stable_step() {
    // Issue done-when: the shipped scenarios run at or below the largest stable step of their
    // method on their vehicle's stiffest state (the cruise at full thrust, or at rest, and the
    // hover). The corrected Acutus's is RK4's 0.079 s (its roll mode, -35 /s at 16 V).
    let dir = root().join("data/scenarios");
    let mut files = Vec::new();
    for d in [dir.clone(), dir.join("icinco2019"), dir.join("remus100")] {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    let mut checked = 0;
    for f in files {
        let sc = acutus::scenario::Scenario::load(&f, &Default::default()).unwrap();
        let acutus::scenario::Integrator::Fixed(m) = sc.settings().integrator() else {
            continue;
        };
        let limit = analysis::vehicle_step_limit(sc.vehicle(), &m.tableau()).unwrap();
        assert!(
            sc.settings().dt_s() <= limit.step_s,
            "{}: dt {} > {} ({:?})",
            f.display(),
            sc.settings().dt_s(),
            limit.step_s,
            limit.mode
        );
        checked += 1;
    }
    assert!(checked >= 18, "{checked}");
}

#[test]
fn a_run_past_the_largest_stable_step_warns_and_one_within_it_does_not() {
    // The corrected zigzag at --dt 0.05 runs (0.05 < 0.079 s) without a warning; at --dt 0.1
    // the warning names the step and the mode, and RK4 diverges as it says it may.
    let dir = tempfile::tempdir().unwrap();
    let run = |dt: &str| {
        acutus([
            "run".as_ref(),
            "data/scenarios/zigzag.toml".as_ref(),
            "--dt".as_ref(),
            dt.as_ref(),
            "-q".as_ref(),
            "-o".as_ref(),
            dir.path().join(dt).as_os_str(),
        ])
    };
    let ok = run("0.05");
    assert_eq!(ok.status.code(), Some(0));
    assert!(!String::from_utf8_lossy(&ok.stderr).contains("largest stable"));
    let bad = run("0.1");
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains(
            "warning: largest stable rk4 step 0.0793 s (the roll mode, cruise at full thrust"
        ) && err.contains("dt = 0.1 s exceeds it"),
        "{err}"
    );
    assert_eq!(bad.status.code(), Some(1), "{err}");
}

#[test]
fn acutus_linearize_prints_the_modes_the_step_and_the_study_and_json() {
    let out = acutus([
        "linearize",
        "data/vehicles/acutus/vehicle.toml",
        "--thruster-v",
        "12",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for line in [
        "-32.5526  roll",
        "-0.4630 ± 0.6917i  heave-pitch    0.5563     9.0839",
        "largest stable rk4 step: 0.0856 s (the roll mode, λ = -32.5526 /s)",
        "step study: max |A(h) - A(h/10)|",
    ] {
        assert!(text.contains(line), "{line}: {text}");
    }
    let out = acutus([
        "linearize",
        "data/vehicles/acutus/vehicle.toml",
        "--speed",
        "1.5",
        "--method",
        "euler",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let n = v["states"].as_array().unwrap().len();
    assert_eq!(v["a"].as_array().unwrap().len(), n);
    assert_eq!(
        v["b"][0].as_array().unwrap().len(),
        v["inputs"].as_array().unwrap().len()
    );
    assert_eq!(v["method"], "euler");
    // Euler's real interval is 2/|λ| against RK4's 2.785/|λ|.
    let h = v["largest_stable_step_s"].as_f64().unwrap();
    let l = -v["limiting_mode"]["eigenvalue"][0].as_f64().unwrap();
    assert!((h * l - 2.0).abs() < 1e-6, "{h} {l}");
}

#[test]
fn the_kinematic_rows_of_a_are_the_euler_rates_and_r_nb_derivatives() {
    // About the corrected Acutus's 20 deg/s turn (roll 9.9 deg, pitch -1.0 deg, q and r not
    // zero), the rows of φ̇, θ̇, ψ̇ and ż against their analytic partial derivatives (Fossen
    // 2011, eq. 2.41; ż = −u sθ + v cθ sφ + w cθ cφ): central differences of smooth functions,
    // 1e-8.
    let v = load_vehicle(&root().join("data/vehicles/acutus/vehicle.toml")).unwrap();
    let target = Cruise {
        position_m: Vector3::new(0.0, 0.0, 5.0),
        heading_rad: 0.0,
        depth_rate_m_s: 0.0,
        turn_rate_rad_s: 20f64.to_radians(),
        thrust: Thrust::Speed(1.5),
    };
    let t = analysis::cruise(&v, &target, &Inputs::default()).unwrap();
    let a = analysis::linearize(&v, &t).a;
    let x = &t.state;
    let e = acutus::vehicle::State::from_vector(x).euler();
    let (sf, cf) = e.roll.sin_cos();
    let (st, ct) = e.pitch.sin_cos();
    let tt = st / ct;
    let (u, vv, w, q, r) = (x[7], x[8], x[9], x[11], x[12]);
    // (row, column, value): rows 6..8 are φ̇, θ̇, ψ̇; row 11 is ż; columns u v w p q r φ θ.
    let expected = [
        (6, 3, 1.0),
        (6, 4, sf * tt),
        (6, 5, cf * tt),
        (6, 6, (q * cf - r * sf) * tt),
        (6, 7, (q * sf + r * cf) / (ct * ct)),
        (7, 4, cf),
        (7, 5, -sf),
        (7, 6, -q * sf - r * cf),
        (8, 4, sf / ct),
        (8, 5, cf / ct),
        (8, 6, (q * cf - r * sf) / ct),
        (8, 7, (q * sf + r * cf) * st / (ct * ct)),
        (11, 0, -st),
        (11, 1, ct * sf),
        (11, 2, ct * cf),
        (11, 6, vv * ct * cf - w * ct * sf),
        (11, 7, -u * ct - vv * st * sf - w * st * cf),
    ];
    for (i, j, want) in expected {
        assert!(
            (a[(i, j)] - want).abs() < 1e-8,
            "A[{i}][{j}] = {} not {want}",
            a[(i, j)]
        );
    }
    assert!(
        q.abs() > 1e-2 && r.abs() > 0.3 && e.pitch.abs() > 1e-2,
        "{q} {r} {}",
        e.pitch
    );
}

#[test]
fn rotor_lags_faster_than_the_roll_mode_set_the_vehicles_step() {
    // The corrected Acutus with rotor lags of 10 ms instead of 60 ms: the lag's −100 /s sets
    // RK4's step at 2.785 / 100 s (the shipped lags, −16.7 /s, leave it to the cruise's roll).
    // The lags are states in the cruise too, so the hover adds only the airframe's slow modes.
    let path = root().join("data/vehicles/acutus/vehicle.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.matches("time_constant_s = 0.06").count(),
        4,
        "the rotors' lags"
    );
    let fast = text.replace("time_constant_s = 0.06", "time_constant_s = 0.01");
    let src = Source::from_text(&path, fast);
    let v = src.parse::<VehicleConfig>().unwrap().build(&src).unwrap();
    let limit = analysis::vehicle_step_limit(&v, &Method::Rk4.tableau()).unwrap();
    assert!((limit.step_s - 0.02785293563).abs() < 1e-9, "{limit:?}");
    assert_eq!(limit.mode.motion, "actuator");
    let shipped = load_vehicle(&path).unwrap();
    let limit = analysis::vehicle_step_limit(&shipped, &Method::Rk4.tableau()).unwrap();
    assert_eq!(
        (limit.at, limit.mode.motion),
        ("cruise at full thrust", "roll")
    );
}
