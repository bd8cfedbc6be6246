//! Trim: the steady states of a vehicle and the inputs that hold them, found as roots of its
//! derivative ([`Vehicle::derivative`]) by Levenberg-Marquardt (`solve.rs`).
//!
//! **Cruise** (underwater, [`Cruise`]). Unknowns: the body velocity ν = (u, v, w, p, q, r),
//! roll φ and pitch θ, one deflection per kind of control surface (every rudder at one angle,
//! every flap at one angle), and, when a speed is asked for, one command shared by the
//! thrusters. Equations (Fossen 2021, sect. 2.2.1 for the Euler-angle rates):
//!
//! ```text
//! ν̇ = 0                                   (6: the forces balance)
//! φ̇ = p + (q sin φ + r cos φ) tan θ = 0
//! θ̇ = q cos φ − r sin φ = 0
//! ψ̇ = (q sin φ + r cos φ) / cos θ = ψ̇*     (the turn rate asked for)
//! ż = (R_nb v_b)_z = ż*                    (the depth rate asked for, NED: + down)
//! |v_b| = U*                               (with a speed asked for)
//! ```
//!
//! Ten equations (eleven with a speed) for eight unknowns plus the controls: square for a
//! vehicle with a rudder and flaps (and thrusters, with a speed). With fewer controls the
//! solution is the least-squares one and its residual says how far from steady it is.
//!
//! **Hover** (in air with the rotors on, [`Hover`]): ν = 0; unknowns φ, θ and every rotor's
//! speed; equations ν̇ = 0 (six, square for four rotors).
//!
//! Actuator lags and servos sit at their commands in the trimmed state (their derivatives
//! vanish), and the controller slots at zero.

use super::AnalysisError;
use super::solve::{StopRule, levenberg_marquardt};
use crate::actuators::SurfaceKind;
use crate::math::EulerZyx;
use crate::vehicle::{IDX_ROTOR, IDX_VEL, Inputs, Medium, State, StateVector, Vehicle};
use nalgebra::{DVector, Vector3};

/// The largest residual a trim is accepted with: max |f_i| over the equations, in their units
/// (m/s², rad/s², rad/s, m/s). Newton's iterations end near 1e-15 on the shipped vehicles;
/// 1e-9 leaves a margin for rougher tables, and is far below what a run would notice (a pitch
/// rate of 1e-9 rad/s is 6e-6° in 100 s).
pub const TRIM_TOLERANCE: f64 = 1e-9;

/// How the thrust of a cruise is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thrust {
    /// The thrusters' commands in the base inputs, and the speed that follows.
    Given,
    /// A speed through the water |v_b|, m/s, and one command for every thruster, solved for.
    Speed(f64),
}

/// A steady underwater cruise: straight and level by default, or climbing, diving, turning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cruise {
    /// Position of the body origin, NED, m (z is the depth; it must be under water).
    pub position_m: Vector3<f64>,
    /// Heading ψ at the trimmed state, rad.
    pub heading_rad: f64,
    /// ż, m/s, positive down (0: level).
    pub depth_rate_m_s: f64,
    /// ψ̇, rad/s (0: straight).
    pub turn_rate_rad_s: f64,
    /// The thrust, given or solved for.
    pub thrust: Thrust,
}

impl Cruise {
    /// A straight and level cruise at `position_m`, heading north.
    pub fn straight_level(position_m: Vector3<f64>, thrust: Thrust) -> Self {
        Self {
            position_m,
            heading_rad: 0.0,
            depth_rate_m_s: 0.0,
            turn_rate_rad_s: 0.0,
            thrust,
        }
    }
}

/// A hover in air with the rotors on, at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    /// Position of the body origin, NED, m (z = −altitude).
    pub position_m: Vector3<f64>,
    /// Heading ψ, rad.
    pub heading_rad: f64,
}

/// A control the trim solves for.
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// What it is: a surface kind (`rudder`, `flap`), `thrusters`, or a rotor's name.
    pub name: String,
    /// Its value in SI: rad for surfaces, V for voltage-driven thrusters, rad/s for
    /// propellers' shaft speeds and rotors.
    pub value: f64,
    /// Its range, in the same unit.
    pub range: (f64, f64),
    /// The unit files and CSV columns give it in: `deg`, `V` or `rpm`.
    pub unit: &'static str,
}

impl Control {
    /// The value in [`Control::unit`].
    pub fn display_value(&self) -> (f64, &'static str) {
        let v = match self.unit {
            "deg" => self.value.to_degrees(),
            "rpm" => self.value * 60.0 / std::f64::consts::TAU,
            _ => self.value,
        };
        (v, self.unit)
    }

    /// The key of the value in JSON: `flap_deg`, `thrusters_v`, `front_left_rpm`.
    pub fn key(&self) -> String {
        format!("{}_{}", self.name, self.unit.to_lowercase())
    }

    /// Whether the value sits on its range's end (within 1e-9 of the range).
    pub fn at_limit(&self) -> bool {
        let tol = 1e-9 * (self.range.1 - self.range.0).abs().max(1.0);
        self.value <= self.range.0 + tol || self.value >= self.range.1 - tol
    }
}

/// A trimmed state.
#[derive(Debug, Clone)]
pub struct Trim {
    /// The state, with the actuator lags at their commands.
    pub state: StateVector,
    /// The inputs that hold it.
    pub inputs: Inputs,
    /// The controls solved for, with their values.
    pub controls: Vec<Control>,
    /// max |f_i| of the trim equations at the solution.
    pub residual: f64,
    /// Iterations of the solver.
    pub iterations: usize,
}

impl Trim {
    /// Roll, pitch and yaw of the trimmed state.
    pub fn euler(&self) -> EulerZyx {
        State::from_vector(&self.state).euler()
    }

    /// The trim as JSON: attitude (deg), velocities, each control under [`Control::key`] in
    /// its unit, the residual and the iterations.
    pub fn to_json(&self) -> serde_json::Value {
        let e = self.euler();
        let v = &self.state.as_slice()[IDX_VEL..IDX_VEL + 6];
        let mut controls = serde_json::Map::new();
        for c in &self.controls {
            controls.insert(c.key(), serde_json::json!(c.display_value().0));
        }
        serde_json::json!({
            "position_m": &self.state.as_slice()[..3],
            "roll_deg": e.roll.to_degrees(),
            "pitch_deg": e.pitch.to_degrees(),
            "yaw_deg": e.yaw.to_degrees(),
            "velocity_m_s": [v[0], v[1], v[2]],
            "speed_m_s": Vector3::new(v[0], v[1], v[2]).norm(),
            "angular_velocity_rad_s": [v[3], v[4], v[5]],
            "controls": controls,
            "residual": self.residual,
            "iterations": self.iterations,
        })
    }
}

/// The unknowns beyond the state: one per surface kind, then the thrusters' command.
struct Layout {
    /// Each surface kind's surfaces, with the kind.
    kinds: Vec<(SurfaceKind, Vec<usize>)>,
    thrust: bool,
}

impl Layout {
    fn of(vehicle: &Vehicle, thrust: Thrust) -> Self {
        let mut kinds: Vec<(SurfaceKind, Vec<usize>)> = Vec::new();
        for (k, s) in vehicle.surfaces().iter().enumerate() {
            if s.kind() == SurfaceKind::Fixed {
                continue;
            }
            match kinds.iter_mut().find(|(kind, _)| *kind == s.kind()) {
                Some((_, ks)) => ks.push(k),
                None => kinds.push((s.kind(), vec![k])),
            }
        }
        Self {
            kinds,
            thrust: matches!(thrust, Thrust::Speed(_)) && !vehicle.thrusters().is_empty(),
        }
    }

    fn controls(&self) -> usize {
        self.kinds.len() + usize::from(self.thrust)
    }
}

/// The state of `vehicle` at `position_m`, attitude (φ, θ, ψ), velocity ν, with the actuator
/// lags at the commands of `inputs`.
fn state_at(
    vehicle: &Vehicle,
    position_m: Vector3<f64>,
    euler: EulerZyx,
    nu: &[f64],
    inputs: &Inputs,
) -> StateVector {
    let mut s = State::at_rest(position_m, euler);
    s.v_b_m_s = Vector3::new(nu[0], nu[1], nu[2]);
    s.omega_b_rad_s = Vector3::new(nu[3], nu[4], nu[5]);
    let mut x = s.to_vector();
    settle_actuators(vehicle, &mut x, inputs);
    x
}

/// Sets each actuator lag's state to its command (limited), where its derivative vanishes.
pub(crate) fn settle_actuators(vehicle: &Vehicle, x: &mut StateVector, inputs: &Inputs) {
    for (k, th) in vehicle.thrusters().iter().enumerate() {
        if th.time_constant_s() > 0.0 {
            x[Vehicle::thruster_state_index(k)] = th.clamp(inputs.thrusters_v[k]);
        }
    }
    for (k, r) in vehicle.rotors().iter().enumerate() {
        if r.time_constant_s() > 0.0 {
            x[IDX_ROTOR + k] = r.clamp(inputs.rotors_rad_s[k]);
        }
    }
    for (k, s) in vehicle.surfaces().iter().enumerate() {
        if s.servo().is_some() {
            x[Vehicle::surface_state_index(k)] = s.clamp(inputs.surfaces_rad[k]);
        }
    }
}

/// The Euler angles' rates (φ̇, θ̇, ψ̇) for body rates (p, q, r) at roll φ and pitch θ.
fn euler_rates(phi: f64, theta: f64, pqr: [f64; 3]) -> [f64; 3] {
    let [p, q, r] = pqr;
    let (s, c) = phi.sin_cos();
    [
        p + (q * s + r * c) * theta.tan(),
        q * c - r * s,
        (q * s + r * c) / theta.cos(),
    ]
}

fn stop_rule() -> StopRule {
    StopRule {
        residual: 1e-14,
        max_iterations: 200,
    }
}

/// Trims `vehicle` for a cruise, with `base` giving the commands the trim does not solve for
/// (the thrusters' unless a speed is asked for, an external wrench).
pub fn cruise(vehicle: &Vehicle, target: &Cruise, base: &Inputs) -> Result<Trim, AnalysisError> {
    if target.position_m.z <= 0.0 {
        return Err(AnalysisError::NotSubmerged {
            depth_m: target.position_m.z,
        });
    }
    let layout = Layout::of(vehicle, target.thrust);
    let inputs_of = |y: &DVector<f64>| {
        let mut u = *base;
        u.medium = Medium::Water;
        u.rotors_on = false;
        for (i, (_, ks)) in layout.kinds.iter().enumerate() {
            for &k in ks {
                u.surfaces_rad[k] = y[8 + i];
            }
        }
        if layout.thrust {
            let v = y[8 + layout.kinds.len()];
            u.thrusters_v[..vehicle.thrusters().len()].fill(v);
        }
        u
    };
    let state_of = |y: &DVector<f64>, u: &Inputs| {
        let euler = EulerZyx {
            roll: y[6],
            pitch: y[7],
            yaw: target.heading_rad,
        };
        state_at(vehicle, target.position_m, euler, &y.as_slice()[..6], u)
    };
    let residual = |y: &DVector<f64>| {
        let u = inputs_of(y);
        let x = state_of(y, &u);
        let dx = vehicle.derivative(&x, &u);
        let mut r = Vec::with_capacity(11);
        r.extend_from_slice(&dx.as_slice()[IDX_VEL..IDX_VEL + 6]);
        let [dphi, dtheta, dpsi] = euler_rates(y[6], y[7], [y[3], y[4], y[5]]);
        r.extend([dphi, dtheta, dpsi - target.turn_rate_rad_s]);
        r.push(dx[2] - target.depth_rate_m_s);
        if let Thrust::Speed(speed) = target.thrust {
            r.push(Vector3::new(y[0], y[1], y[2]).norm() - speed);
        }
        DVector::from_vec(r)
    };
    let mut y0 = DVector::zeros(8 + layout.controls());
    y0[0] = match target.thrust {
        Thrust::Speed(s) => s,
        Thrust::Given => 1.0,
    };
    if layout.thrust {
        let th = &vehicle.thrusters()[0];
        y0[8 + layout.kinds.len()] = 0.5 * th.max_command_v();
    }
    let solution = levenberg_marquardt(residual, y0, stop_rule());
    let y = &solution.y;
    let inputs = inputs_of(y);
    let state = state_of(y, &inputs);
    let mut controls: Vec<Control> = layout
        .kinds
        .iter()
        .enumerate()
        .map(|(i, (kind, ks))| Control {
            name: kind.as_str().to_string(),
            value: y[8 + i],
            range: vehicle.surfaces()[ks[0]].limits_rad(),
            unit: "deg",
        })
        .collect();
    if layout.thrust {
        let th = &vehicle.thrusters()[0];
        controls.push(Control {
            name: "thrusters".to_string(),
            value: y[8 + layout.kinds.len()],
            range: (-th.max_command_v(), th.max_command_v()),
            unit: if th.propeller().is_some() { "rpm" } else { "V" },
        });
    }
    finish(state, inputs, controls, &solution)
}

/// Trims `vehicle` for a hover at rest in air with the rotors on.
pub fn hover(vehicle: &Vehicle, target: &Hover) -> Result<Trim, AnalysisError> {
    let rotors = vehicle.rotors();
    if rotors.is_empty() {
        return Err(AnalysisError::NoRotors);
    }
    let inputs_of = |y: &DVector<f64>| {
        let mut u = Inputs {
            medium: Medium::Air,
            rotors_on: true,
            ..Inputs::default()
        };
        for k in 0..rotors.len() {
            u.rotors_rad_s[k] = y[2 + k];
        }
        u
    };
    let state_of = |y: &DVector<f64>, u: &Inputs| {
        let euler = EulerZyx {
            roll: y[0],
            pitch: y[1],
            yaw: target.heading_rad,
        };
        state_at(vehicle, target.position_m, euler, &[0.0; 6], u)
    };
    let residual = |y: &DVector<f64>| {
        let u = inputs_of(y);
        let x = state_of(y, &u);
        let dx = vehicle.derivative(&x, &u);
        DVector::from_column_slice(&dx.as_slice()[IDX_VEL..IDX_VEL + 6])
    };
    let mut y0 = DVector::zeros(2 + rotors.len());
    for (k, r) in rotors.iter().enumerate() {
        y0[2 + k] = 0.5 * r.clamp(f64::INFINITY);
    }
    let solution = levenberg_marquardt(residual, y0, stop_rule());
    let y = &solution.y;
    let inputs = inputs_of(y);
    let state = state_of(y, &inputs);
    let controls = rotors
        .iter()
        .enumerate()
        .map(|(k, r)| Control {
            name: r.name().to_string(),
            value: y[2 + k],
            range: (r.clamp(f64::NEG_INFINITY), r.clamp(f64::INFINITY)),
            unit: "rpm",
        })
        .collect();
    finish(state, inputs, controls, &solution)
}

/// The trim, or why there is none.
fn finish(
    state: StateVector,
    inputs: Inputs,
    controls: Vec<Control>,
    solution: &super::solve::Solution,
) -> Result<Trim, AnalysisError> {
    let residual = solution.residual.amax();
    let at_limit: Vec<String> = controls
        .iter()
        .filter(|c| c.at_limit())
        .map(|c| c.name.clone())
        .collect();
    if residual.is_nan() || residual > TRIM_TOLERANCE || !at_limit.is_empty() {
        return Err(AnalysisError::NoTrim {
            residual,
            at_limit,
            iterations: solution.iterations,
        });
    }
    Ok(Trim {
        state,
        inputs,
        controls,
        residual,
        iterations: solution.iterations,
    })
}
