//! Trim (`acutus::analysis`, `[initial.trim]`, `acutus trim`): steady states that are roots of
//! the derivative, runs released from them that stay there, the corrected scenarios that start
//! from them, and the messages for trims that cannot be.

use super::cli::{acutus, root};
use acutus::analysis::{self, Cruise, Hover, Thrust, Trim};
use acutus::config::{Overrides, Source, load_vehicle};
use acutus::fixtures;
use acutus::scenario::{Driver, RunSettings, Scenario, simulate};
use acutus::vehicle::{IDX_AUX, IDX_POS, IDX_VEL, Inputs, State, StateVector, Vehicle};
use nalgebra::Vector3;

fn vehicle(name: &str) -> Vehicle {
    load_vehicle(&root().join(format!("data/vehicles/{name}/vehicle.toml"))).unwrap()
}

fn cruise(depth_rate_m_s: f64, turn_rate_deg_s: f64, thrust: Thrust) -> Cruise {
    Cruise {
        position_m: Vector3::new(0.0, 0.0, 5.0),
        heading_rad: 0.3,
        depth_rate_m_s,
        turn_rate_rad_s: turn_rate_deg_s.to_radians(),
        thrust,
    }
}

fn volts(v: f64) -> Inputs {
    let mut u = Inputs::default();
    u.thrusters_v[0] = v;
    u
}

/// Holds the trim's inputs.
struct Hold(Inputs);

impl Driver for Hold {
    fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
        self.0
    }
}

/// Runs `vehicle` from `x0` for `duration_s` under `inputs`, RK4 at 0.01 s; every sample's
/// state.
fn release(
    vehicle: &Vehicle,
    x0: &StateVector,
    inputs: Inputs,
    duration_s: f64,
) -> Vec<StateVector> {
    struct Keep(Vec<StateVector>);
    impl acutus::scenario::Observer for Keep {
        fn observe(
            &mut self,
            s: &acutus::scenario::Sample<'_>,
        ) -> Result<(), acutus::output::OutputError> {
            self.0.push(*s.x);
            Ok(())
        }
    }
    let settings = RunSettings::new(0.01, duration_s).unwrap();
    let mut keep = Keep(Vec::new());
    simulate(vehicle, &settings, x0, &mut Hold(inputs), &mut keep).unwrap();
    keep.0
}

/// The Euler angles' rates (φ̇, θ̇, ψ̇) of a state (Fossen 2021, sect. 2.2.1).
fn euler_rates(x: &StateVector) -> [f64; 3] {
    let e = State::from_vector(x).euler();
    let (p, q, r) = (x[IDX_VEL + 3], x[IDX_VEL + 4], x[IDX_VEL + 5]);
    let (s, c) = e.roll.sin_cos();
    [
        p + (q * s + r * c) * e.pitch.tan(),
        q * c - r * s,
        (q * s + r * c) / e.pitch.cos(),
    ]
}

/// The trim's state is steady: ν̇ = 0 and every actuator state settled (rounding: 1e-12),
/// with the asked-for depth and turn rates and speed.
fn assert_steady(v: &Vehicle, t: &Trim, target: &Cruise, what: &str) {
    let dx = v.derivative(&t.state, &t.inputs);
    let worst = dx.as_slice()[IDX_VEL..]
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(
        worst < 1e-12,
        "{what}: ν̇ and actuator rates up to {worst:e}"
    );
    let [dphi, dtheta, dpsi] = euler_rates(&t.state);
    assert!(
        dphi.abs() < 1e-12 && dtheta.abs() < 1e-12,
        "{what}: {dphi:e} {dtheta:e}"
    );
    assert!(
        (dpsi - target.turn_rate_rad_s).abs() < 1e-12,
        "{what}: ψ̇ = {dpsi}"
    );
    assert!(
        (dx[IDX_POS + 2] - target.depth_rate_m_s).abs() < 1e-12,
        "{what}: ż = {}",
        dx[2]
    );
    if let Thrust::Speed(s) = target.thrust {
        let speed = t.state.fixed_rows::<3>(IDX_VEL).norm();
        assert!((speed - s).abs() < 1e-12, "{what}: |v| = {speed}");
    }
    assert!(
        t.residual <= analysis::TRIM_TOLERANCE,
        "{what}: {}",
        t.residual
    );
}

#[test]
fn a_trim_is_a_root_of_the_derivative_on_every_shipped_vehicle() {
    // Level, climbing and diving, straight and turning, under a given thrust or at a given
    // speed: the corrected and the published Acutus, and the peer's REMUS 100 (its thruster's
    // command is in rpm; at 1.5 m/s a turn of 2 deg/s takes 5.7 deg of its 15 deg rudder).
    let cases: [(&str, f64, Cruise); 6] = [
        ("acutus", 12.0, cruise(0.0, 0.0, Thrust::Given)),
        ("acutus", 0.0, cruise(0.1, 0.0, Thrust::Speed(1.2))),
        ("acutus", 0.0, cruise(-0.05, 20.0, Thrust::Speed(1.5))),
        ("acutus-icinco2019", 12.0, cruise(0.0, 0.0, Thrust::Given)),
        ("remus100", 0.0, cruise(0.0, 0.0, Thrust::Speed(1.5))),
        ("remus100", 0.0, cruise(0.2, 2.0, Thrust::Speed(1.5))),
    ];
    for (name, v_cmd, target) in cases {
        let v = vehicle(name);
        let what = format!("{name} {target:?}");
        let t =
            analysis::cruise(&v, &target, &volts(v_cmd)).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_steady(&v, &t, &target, &what);
        assert!((State::from_vector(&t.state).euler().yaw - 0.3).abs() < 1e-12);
    }
}

#[test]
fn the_trim_of_a_pushed_body_with_linear_surge_damping_is_f_over_x_u() {
    // (m + X_u̇) u̇ = −X_u u + F: the steady surge is F / X_u, exactly, and nothing else moves.
    let v = fixtures::surge_decay_body(10.0, 1.0, 11.0);
    let mut base = Inputs::default();
    base.wrench_b[0] = 4.4;
    let target = cruise(0.0, 0.0, Thrust::Given);
    let t = analysis::cruise(&v, &target, &base).unwrap();
    assert!(
        (t.state[IDX_VEL] - 0.4).abs() < 1e-14,
        "u = {}",
        t.state[IDX_VEL]
    );
    let rest = t.state.as_slice()[IDX_VEL + 1..IDX_AUX]
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(rest < 1e-14, "{rest:e}");
}

#[test]
fn released_from_a_turning_trim_the_vehicle_holds_it_on_a_circle() {
    // The corrected Acutus trimmed to a 20 deg/s turn at 1.5 m/s, its inputs held: after 30 s
    // the body-frame state is the trim's (RK4 keeps a root of f a fixed point; the rounding
    // grows to 1e-9 at most through the stable modes), and the track is a circle of radius
    // U_h / ψ̇, U_h the horizontal speed: within 1e-6 m of it at every sample (RK4's phase
    // error at ψ̇ h = 3.5e-3 rad per step is far below).
    let v = vehicle("acutus");
    let target = cruise(0.0, 20.0, Thrust::Speed(1.5));
    let t = analysis::cruise(&v, &target, &Inputs::default()).unwrap();
    let states = release(&v, &t.state, t.inputs, 30.0);
    let end = states.last().unwrap();
    let drift = (end.fixed_rows::<6>(IDX_VEL) - t.state.fixed_rows::<6>(IDX_VEL)).amax();
    assert!(drift < 1e-9, "ν drifted {drift:e}");
    let e0 = State::from_vector(&t.state).euler();
    let e1 = State::from_vector(end).euler();
    assert!((e1.roll - e0.roll).abs() < 1e-9 && (e1.pitch - e0.pitch).abs() < 1e-9);
    assert!((end[2] - 5.0).abs() < 1e-9, "z = {}", end[2]);
    // The velocity in NED, horizontal part: the circle's radius and centre.
    let v_n = State::from_vector(&t.state).attitude.r_nb() * t.state.fixed_rows::<3>(IDX_VEL);
    let u_h = v_n.xy().norm();
    let radius = u_h / target.turn_rate_rad_s;
    // Turning right (ψ̇ > 0 in NED), the centre lies to the right of the velocity.
    let centre = Vector3::new(-v_n.y, v_n.x, 0.0) / u_h * radius;
    let worst = states
        .iter()
        .map(|x| ((x.fixed_rows::<3>(IDX_POS) - centre).xy().norm() - radius).abs())
        .fold(0.0f64, f64::max);
    assert!(
        worst < 1e-6,
        "off the circle by {worst:e} m (radius {radius} m)"
    );
}

#[test]
fn released_from_a_diving_trim_the_vehicle_descends_at_the_rate_asked() {
    let v = vehicle("acutus");
    let target = cruise(0.1, 0.0, Thrust::Speed(1.2));
    let t = analysis::cruise(&v, &target, &Inputs::default()).unwrap();
    let states = release(&v, &t.state, t.inputs, 20.0);
    let z = states.last().unwrap()[IDX_POS + 2];
    assert!((z - 7.0).abs() < 1e-9, "z = {z}");
}

#[test]
fn a_hover_trim_hangs_still_in_air() {
    // Four equal rotor speeds carry the aerial weight (77 N) at rest, level: held for 10 s,
    // the vehicle does not move (1e-9 m).
    let v = vehicle("acutus");
    let target = Hover {
        position_m: Vector3::new(0.0, 0.0, -2.0),
        heading_rad: 0.0,
    };
    let t = analysis::hover(&v, &target).unwrap();
    let dx = v.derivative(&t.state, &t.inputs);
    let worst = dx.as_slice()[IDX_VEL..]
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    assert!(worst < 1e-12, "{worst:e}");
    // 548.44 rad/s is 5237.2 rpm, the unit of the rotors' CSV columns.
    let (rpm, unit) = t.controls[0].display_value();
    assert_eq!(unit, "rpm");
    assert!((rpm - 5237.17).abs() < 0.01, "{rpm}");
    let speeds: Vec<f64> = t.controls.iter().map(|c| c.value).collect();
    assert_eq!(speeds.len(), 4);
    assert!(
        speeds.iter().all(|w| (w - speeds[0]).abs() < 1e-9),
        "{speeds:?}"
    );
    let end = *release(&v, &t.state, t.inputs, 10.0).last().unwrap();
    let moved = (end.fixed_rows::<3>(IDX_POS) - target.position_m).norm();
    assert!(moved < 1e-9, "moved {moved:e} m");
}

#[test]
fn the_corrected_straight_run_from_trim_holds_its_depth_even_after_a_heave_gust() {
    // Issue done-when: released from trim at 12 V, depth within 0.5 m over 100 s. From the
    // exact trim it does not move at all (1e-9 m); with a heave gust of 0.05 m/s at release
    // it settles 0.36 m off (the heave-pitch mode is stable and the gust's displacement stays).
    let sc = Scenario::load(
        &root().join("data/scenarios/straight.toml"),
        &Overrides::default(),
    )
    .unwrap();
    let result = sc.simulate_all().remove(0).unwrap();
    let m = &result.metrics;
    let span = m["max_depth_m"].as_f64().unwrap() - m["min_depth_m"].as_f64().unwrap();
    assert!(span < 1e-9, "depth span {span:e} m");
    let trim = &sc.cases()[0].parameters()["trim"];
    assert!(trim["residual"].as_f64().unwrap() < 1e-12, "{trim}");
    assert!(
        (trim["speed_m_s"].as_f64().unwrap() - 1.4858).abs() < 1e-4,
        "{trim}"
    );
    let v = sc.vehicle();
    let t = analysis::cruise(v, &cruise(0.0, 0.0, Thrust::Given), &volts(12.0)).unwrap();
    for gust in [0.05, -0.05] {
        let mut x0 = t.state;
        x0[IDX_VEL + 2] += gust;
        let worst = release(v, &x0, t.inputs, 100.0)
            .iter()
            .map(|x| (x[IDX_POS + 2] - 5.0).abs())
            .fold(0.0f64, f64::max);
        assert!(worst < 0.5, "gust {gust}: {worst} m off");
    }
}

#[test]
fn the_corrected_zigzag_from_trim_stays_within_3_m_of_its_start_depth() {
    // Issue done-when. The rudder reverses every 1.6 s; the flaps hold their trim (-0.53 deg):
    // the run ends 1.3 m deeper, having dipped to 6.33 m at most.
    let sc = Scenario::load(
        &root().join("data/scenarios/zigzag.toml"),
        &Overrides::default(),
    )
    .unwrap();
    let m = sc.simulate_all().remove(0).unwrap().metrics;
    let (lo, hi) = (
        m["min_depth_m"].as_f64().unwrap(),
        m["max_depth_m"].as_f64().unwrap(),
    );
    assert!(lo > 2.0 && hi < 8.0, "depth {lo}..{hi} m");
    assert_eq!(m["depth_rating"]["exceeded"], false);
}

/// A schedule scenario on the corrected Acutus at 12 V with `initial` as its `[initial]` block.
fn trimmed_scenario(initial: &str, kind_section: &str) -> Result<Scenario, String> {
    let text = format!(
        "name = \"t\"\nvehicle = \"data/vehicles/acutus/vehicle.toml\"\nduration_s = 1.0\n\
         {kind_section}\n{initial}\n"
    );
    let src = Source::from_text(&root().join("trimmed.toml"), text);
    Scenario::from_source(&src, &Overrides::default()).map_err(|e| e.to_string())
}

const SCHEDULE: &str =
    "dt_s = 0.01\nkind = \"schedule\"\n[schedule]\nthruster_v = { main = { value = 12.0 } }";

#[test]
fn the_block_acutus_trim_prints_starts_a_scenario_at_that_trim() {
    let out = acutus([
        "trim",
        "data/vehicles/acutus/vehicle.toml",
        "--thruster-v",
        "12",
        "--depth",
        "4",
        "--heading",
        "30",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for line in [
        "residual",
        "roll 9.335 deg, pitch -0.181 deg",
        "flap         -0.5298 deg",
    ] {
        assert!(text.contains(line), "{line}: {text}");
    }
    let block = &text[text.find("# Start from this trim").unwrap()..];
    let sc = trimmed_scenario(block, SCHEDULE).unwrap();
    let x0 = sc.initial().to_vector();
    let t = analysis::cruise(
        sc.vehicle(),
        &Cruise {
            position_m: Vector3::new(0.0, 0.0, 4.0),
            heading_rad: 30f64.to_radians(),
            ..cruise(0.0, 0.0, Thrust::Given)
        },
        &volts(12.0),
    )
    .unwrap();
    assert!((x0 - t.state).fixed_rows::<IDX_AUX>(0).amax() < 1e-15);
    // The trimmed surfaces are the scenario's commands: its first step stays at the trim.
    let m = sc.simulate_all().remove(0).unwrap().metrics;
    let span = m["max_depth_m"].as_f64().unwrap() - m["min_depth_m"].as_f64().unwrap();
    assert!(span < 1e-12, "{span:e}");
}

#[test]
fn a_scenario_trim_that_cannot_be_is_an_error_naming_the_key() {
    let trim = "[initial]\nposition_m = [0.0, 0.0, 5.0]\n";
    for (initial, section, key, says) in [
        (
            "velocity_m_s = [1.0, 0.0, 0.0]\n[initial.trim]\n",
            SCHEDULE,
            "initial.velocity_m_s",
            "left out with [initial.trim], which solves for it",
        ),
        (
            "euler_deg = [5.0, 0.0, 0.0]\n[initial.trim]\n",
            SCHEDULE,
            "initial.euler_deg",
            "[0, 0, yaw] with [initial.trim]",
        ),
        (
            "[initial.trim]\ndepth_rate_m_s = 3.0\n",
            SCHEDULE,
            "initial.trim",
            "a cruise the vehicle can hold under the scenario's thrust: no trim found",
        ),
        (
            "[initial.trim]\nturn_rate_deg_s = 1.0\n",
            "dt_s = 0.004\nkind = \"hover\"",
            "initial.trim",
            "for a kind on open-loop inputs",
        ),
        (
            "[initial.trim]\nspeed_m_s = 1.0\n",
            SCHEDULE,
            "speed_m_s",
            "unknown field",
        ),
    ] {
        let e = trimmed_scenario(&format!("{trim}{initial}"), section).unwrap_err();
        assert!(e.contains(key) && e.contains(says), "{key}: {e}");
        assert!(e.contains("trimmed.toml"), "{e}");
    }
    let above = "[initial]\nposition_m = [0.0, 0.0, -1.0]\n[initial.trim]\n";
    let e = trimmed_scenario(above, SCHEDULE).unwrap_err();
    assert!(
        e.contains("initial.position_m") && e.contains("under water"),
        "{e}"
    );
}

#[test]
fn acutus_trim_exits_2_on_bad_options_and_1_when_there_is_no_trim() {
    let v = "data/vehicles/acutus/vehicle.toml";
    for (args, code, says) in [
        (
            vec!["--speed", "-1"],
            2,
            "--speed = -1: must be a finite number of m/s > 0",
        ),
        (vec!["--speed", "NaN"], 2, "--speed = NaN"),
        (
            vec![],
            2,
            "give --speed, --thruster-v or --thruster-fraction",
        ),
        (
            vec!["--thruster-v", "12", "--depth", "0"],
            2,
            "--depth = 0: must be > 0 m",
        ),
        (
            vec!["--speed", "1", "--thruster-v", "12"],
            2,
            "cannot be used with",
        ),
        (vec!["--speed", "9"], 1, "no trim found"),
        (
            vec!["--thruster-v", "12", "--depth-rate", "3"],
            1,
            "no trim found",
        ),
    ] {
        let mut all = vec!["trim", v];
        all.extend(args.iter());
        let out = acutus(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    // REMUS 100's 15 deg rudder cannot hold 8 deg/s at 1.5 m/s: the rudder ends on its stop.
    let out = acutus([
        "trim",
        "data/vehicles/remus100/vehicle.toml",
        "--speed",
        "1.5",
        "--turn-rate",
        "8",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("at the end of their range: rudder"), "{err}");
    let out = acutus(["trim", "data/vehicles/remus100/vehicle.toml", "--hover"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a hover trim needs rotors"));
}

#[test]
fn acutus_trim_json_and_o_write_the_trim_and_the_block() {
    let dir = tempfile::tempdir().unwrap();
    let block = dir.path().join("initial.toml");
    let out = acutus([
        "trim".as_ref(),
        "data/vehicles/acutus/vehicle.toml".as_ref(),
        "--speed".as_ref(),
        "1.2".as_ref(),
        "--json".as_ref(),
        "-o".as_ref(),
        block.as_os_str(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        (v["speed_m_s"].as_f64().unwrap() - 1.2).abs() < 1e-12,
        "{v}"
    );
    let volts = v["controls"]["thrusters_v"].as_f64().unwrap();
    assert!(volts > 0.0 && volts < 16.0, "{v}");
    assert_eq!(v["vehicle"], "acutus");
    let text = std::fs::read_to_string(&block).unwrap();
    assert!(
        text.contains("[initial.trim]") && text.contains(&format!("thruster_v = {volts}")),
        "{text}"
    );
}

#[test]
fn check_prints_the_trim_a_scenario_starts_from() {
    let out = acutus(["check", "data/scenarios/zigzag.toml"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("starts from trim: 1.4858 m/s, roll 9.335 deg, pitch -0.181 deg, rudder_deg -0.1225, flap_deg -0.5298"),
        "{text}"
    );
}
