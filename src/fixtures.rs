//! Reference problems shared by the tests and the benches: small vehicles whose motion has a
//! closed form, so a wrong term shows up as a wrong number.

use crate::hydro::RestoringParams;
use crate::hydro::{AddedMass, Damping, Restoring};
use crate::math::EulerZyx;
use crate::rigid_body::Coriolis;
use crate::rigid_body::RigidBody;
use crate::rigid_body::RigidBodyParams;
use crate::vehicle::{Environment, Hull, State, StateVector, Vehicle};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Mass of the fixture cylinder, kg.
pub const CYLINDER_MASS_KG: f64 = 10.0;
/// Net upward force of the fixture cylinder, B - W, N.
pub const CYLINDER_NET_BUOYANCY_N: f64 = 2.0;

/// A solid cylinder 1 m long, radius 0.06 m, 10 kg, slightly positively buoyant
/// (B - W = 2 N), CG and CB at the origin, diagonal added mass from strip theory
/// (Y_v̇ = Z_ẇ = ρπr²L) and diagonal linear + quadratic damping. The same values as
/// `data/vehicles/cylinder/vehicle.toml`.
pub fn buoyant_cylinder() -> Vehicle {
    let env = Environment::default();
    let m = CYLINDER_MASS_KG;
    let (r, l) = (0.06f64, 1.0f64);
    let ixx = 0.5 * m * r * r;
    let iyy = m * (3.0 * r * r + l * l) / 12.0;
    let rb = RigidBody::new(RigidBodyParams {
        mass_kg: m,
        r_g_m: Vector3::zeros(),
        inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(ixx, iyy, iyy)),
        coriolis: Coriolis::Included,
    });
    let a = env.water_density_kg_m3 * std::f64::consts::PI * r * r * l;
    let m_a = Matrix6::from_diagonal(&Vector6::new(
        0.1 * a,
        a,
        a,
        0.0,
        a * l * l / 12.0,
        a * l * l / 12.0,
    ));
    let damping = Damping::new(
        Matrix6::from_diagonal(&Vector6::new(2.0, 10.0, 10.0, 0.5, 2.0, 2.0)),
        Matrix6::from_diagonal(&Vector6::new(3.0, 40.0, 40.0, 0.1, 4.0, 4.0)),
    );
    let w = m * env.gravity_m_s2;
    let restoring = Restoring::new(RestoringParams {
        weight_n: w,
        buoyancy_n: w + CYLINDER_NET_BUOYANCY_N,
        r_g_m: Vector3::zeros(),
        r_b_m: Vector3::new(0.0, 0.0, -0.01),
    });
    let hull = Hull::new(
        rb,
        AddedMass::new(m_a, Coriolis::Included),
        damping,
        restoring,
    )
    .expect("fixture M is SPD");
    Vehicle::new("buoyant cylinder", env, hull)
}

/// A free rigid body with asymmetric inertia (Ixx ≠ Iyy ≠ Izz), no added mass, no damping,
/// W = B acting at the same point: the torque-free Euler top.
pub fn torque_free_body() -> Vehicle {
    let rb = RigidBody::new(RigidBodyParams {
        mass_kg: 3.0,
        r_g_m: Vector3::zeros(),
        inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(0.2, 0.5, 0.9)),
        coriolis: Coriolis::Included,
    });
    let w = 3.0 * 9.81;
    let restoring = Restoring::new(RestoringParams {
        weight_n: w,
        buoyancy_n: w,
        r_g_m: Vector3::zeros(),
        r_b_m: Vector3::zeros(),
    });
    let hull =
        Hull::new(rb, AddedMass::zero(), Damping::zero(), restoring).expect("fixture M is SPD");
    Vehicle::new("torque-free body", Environment::default(), hull)
}

/// A neutrally buoyant body (W = B at the same point) with linear surge damping only:
/// `(m + X_u̇) u̇ = -X_u u`, so `u(t) = u₀ exp(-X_u t / (m + X_u̇))`.
pub fn surge_decay_body(mass_kg: f64, x_udot_kg: f64, x_u_n_s_m: f64) -> Vehicle {
    let rb = RigidBody::new(RigidBodyParams {
        mass_kg,
        r_g_m: Vector3::zeros(),
        inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0)),
        coriolis: Coriolis::Included,
    });
    let mut m_a = Matrix6::zeros();
    m_a[(0, 0)] = x_udot_kg;
    let mut l = Matrix6::zeros();
    l[(0, 0)] = x_u_n_s_m;
    let w = mass_kg * 9.81;
    let restoring = Restoring::new(RestoringParams {
        weight_n: w,
        buoyancy_n: w,
        r_g_m: Vector3::zeros(),
        r_b_m: Vector3::zeros(),
    });
    let hull = Hull::new(
        rb,
        AddedMass::new(m_a, Coriolis::Included),
        Damping::new(l, Matrix6::zeros()),
        restoring,
    )
    .expect("fixture M is SPD");
    Vehicle::new("surge decay", Environment::default(), hull)
}

/// At rest, level, heading north, at depth `z_m` (NED).
pub fn at_rest_at_depth(z_m: f64) -> StateVector {
    State::at_rest(Vector3::new(0.0, 0.0, z_m), EulerZyx::default()).to_vector()
}

/// The buoyant cylinder's state in motion: 5 m deep, rolled 10°, pitched -20°, heading 30°,
/// moving `[u, v, w] = [0.8, -0.1, 0.2]` m/s and turning `[p, q, r] = [0.3, -0.2, 0.4]` rad/s.
/// Every ν component is nonzero, so every term of the derivative (C_RB, C_A, both signs of the
/// damping, the restoring moment of the tilted CB) does work; benches and the allocation test
/// use it so that no branch is skipped.
pub fn cylinder_in_motion() -> StateVector {
    let mut s = State::at_rest(
        Vector3::new(0.0, 0.0, 5.0),
        EulerZyx::from_degrees(10.0, -20.0, 30.0),
    );
    s.v_b_m_s = Vector3::new(0.8, -0.1, 0.2);
    s.omega_b_rad_s = Vector3::new(0.3, -0.2, 0.4);
    s.to_vector()
}

/// The crate's root directory, where `data/` is (fixed when the crate is built).
pub fn crate_dir() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped turning-circle sweep, `data/scenarios/turning-circle.toml`: the corrected Acutus
/// at 12 V, rudder 5° to 35° in 5° steps (seven cases), 300 s each at dt = 0.01 s with RK4 (30 000
/// steps per case), one CSV row every 10 steps.
pub fn turning_circle_sweep() -> crate::scenario::Scenario {
    let path = crate_dir().join("data/scenarios/turning-circle.toml");
    crate::scenario::Scenario::load(&path, &crate::config::Overrides::default())
        .expect("the shipped turning-circle scenario is valid")
}

/// The text of a `schedule` scenario named `name`: the buoyant cylinder
/// (`data/vehicles/cylinder`, named by its absolute path, so the text may be written anywhere)
/// under a constant body wrench (2 N surge, 0.5 N sway, 0.1 N·m yaw), from rest at 5 m depth,
/// `steps` RK4 steps of 0.01 s, one CSV row every `decimation` steps (≥ 1). The vehicle settles
/// into a steady helix within a minute, so every step does the same work: the cheapest whole run
/// through the program, for tests and benches of long runs.
pub fn cylinder_long_run_toml(name: &str, steps: u64, decimation: u64) -> String {
    let vehicle = crate_dir().join("data/vehicles/cylinder/vehicle.toml");
    format!(
        "name = \"{name}\"\n\
         kind = \"schedule\"\n\
         vehicle = '{}'\n\
         dt_s = 0.01\n\
         duration_s = {:?}\n\
         integrator = \"rk4\"\n\n\
         [initial]\n\
         position_m = [0.0, 0.0, 5.0]\n\n\
         [output]\n\
         decimation = {decimation}\n\n\
         [schedule]\n\
         wrench = [{{ t_s = 0.0, force_n = [2.0, 0.5, 0.0], moment_n_m = [0.0, 0.0, 0.1] }}]\n",
        vehicle.display(),
        steps as f64 * 0.01,
    )
}

/// Number of columns of a corrected-Acutus CSV row: the 14 state columns, three surfaces, the
/// thruster's voltage and thrust, four rotors.
pub const ACUTUS_CSV_WIDTH: usize = 23;

/// `rows` rows of `width` numbers shaped like a time series of a manoeuvre (flattened, row after
/// row): a time column on the 0.01 s grid, then columns of full-precision values of a few
/// magnitudes (positions of tens of metres, angles and rates below one, speeds, voltages),
/// exact round numbers (a held 12 V, a 35° rudder) and exact zeros (rotors off underwater), as
/// the writer meets them.
pub fn csv_rows(rows: usize, width: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows * width);
    for i in 0..rows {
        let t = i as f64 * 0.01;
        out.push(t);
        for j in 1..width {
            let phase = 0.37 * j as f64 + 0.013 * t;
            let v = match j % 6 {
                0 => 35.0,
                1 => 87.3 * phase.sin() + 0.5 * t,
                2 => 0.2 * phase.cos(),
                3 => 1e-3 * (3.0 * phase).sin(),
                4 if j > 18 => 0.0,
                4 => 12.0,
                _ => 2.0 + 0.01 * phase.cos(),
            };
            out.push(v);
        }
    }
    out
}

/// Doubles that are hard to print: signed zeros, the smallest and largest normal and subnormal
/// values, powers of ten at the switch between plain and exponent notation, values that need
/// all 17 significant digits, integers beyond 2⁵³, infinities. (NaN is left out: a NaN state
/// stops the run before it is written.)
pub const AWKWARD_FLOATS: [f64; 34] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.1,
    0.30000000000000004,
    1.0 / 3.0,
    -2.0 / 3.0,
    12.0,
    35.0,
    33.54,
    1e-300,
    -1e-300,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    // The largest subnormal.
    f64::from_bits(0x000f_ffff_ffff_ffff),
    1e-7,
    1e-6,
    1e-5,
    123456.789,
    1e15,
    1e16,
    1e21,
    1e22,
    -1e23,
    9007199254740993.0,
    f64::MAX,
    f64::MIN,
    f64::EPSILON,
    std::f64::consts::PI,
    -std::f64::consts::E,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// A damping with cross-coupling, as (L, Q) of D_ij(ν) = L_ij + Q_ij |ν_j| (SI units): the
/// diagonal plus heave force from surge, yaw moment from sway, pitch moment from heave and
/// roll moment from yaw rate. The CFD fits are tested on it.
pub fn coupled_damping() -> (Matrix6<f64>, Matrix6<f64>) {
    let mut l = Matrix6::from_diagonal(&Vector6::new(2.0, 10.0, 12.0, 0.5, 2.0, 2.5));
    let mut q = Matrix6::from_diagonal(&Vector6::new(3.0, 40.0, 45.0, 0.1, 4.0, 4.5));
    l[(2, 0)] = 0.75;
    q[(2, 0)] = -1.25;
    l[(5, 1)] = -3.5;
    q[(5, 1)] = 6.0;
    l[(4, 2)] = 1.5;
    q[(3, 5)] = 0.2;
    (l, q)
}

/// A CFD table in the format `acutus estimate damping` reads, synthesized from `d`: for each
/// axis, a run at rest and one at each of `speeds_per_sign` with both signs, the force on the
/// body being −D(ν)ν plus a fresh `noise()` on every force value (`|| 0.0` for exact data).
pub fn synthetic_cfd_table(
    d: &Damping,
    axes: &[crate::estimate::Axis],
    speeds_per_sign: &[f64],
    mut noise: impl FnMut() -> f64,
) -> String {
    let mut s = format!(
        "# synthesized in a test\n{}\n",
        crate::estimate::CFD_HEADER.join(",")
    );
    for &axis in axes {
        let mut speeds = vec![0.0];
        speeds.extend(speeds_per_sign);
        speeds.extend(speeds_per_sign.iter().map(|v| -v));
        for v in speeds {
            let mut nu = Vector6::zeros();
            nu[axis.index()] = v;
            let f = -d.wrench(&nu);
            let cols: Vec<String> = f.iter().map(|x| format!("{:?}", x + noise())).collect();
            s.push_str(&format!("{axis},{v:?},{}\n", cols.join(",")));
        }
    }
    s
}
