//! Linearisation about a trim: ẏ ≈ A δy + B δu by central differences of the vehicle's
//! derivative (`solve.rs`), in a reduced state with Euler angles in place of the quaternion.
//!
//! The state y (the names of [`Linearization::states`]):
//!
//! ```text
//! y = [u, v, w, p, q, r, φ, θ, ψ, x_n, y_n, z_n, lags...]
//! ẏ = [ν̇ (the derivative), Euler rates (Fossen 2021, sect. 2.2.1), R_nb v_b, lag rates]
//! ```
//!
//! with every actuator lag the vehicle has (thruster voltages, rotor speeds, servo angles) as
//! a state of its own. The inputs δu are one deflection per surface kind, the thrusters'
//! common command, and (with the rotors on) each rotor's speed command. Euler angles are
//! singular at θ = ±90°: a trim there cannot be linearised this way.

use super::solve::{jacobian, jacobian_with_steps};
use super::trim::Trim;
use crate::actuators::SurfaceKind;
use crate::math::EulerZyx;
use crate::vehicle::{IDX_POS, IDX_ROTOR, IDX_VEL, Inputs, State, StateVector, Vehicle};
use nalgebra::{DMatrix, DVector, Vector3};

/// Number of rigid-body states of y: ν, the Euler angles and the position.
pub const RIGID_STATES: usize = 12;

/// Names of the rigid-body states, with units.
pub const RIGID_STATE_NAMES: [&str; RIGID_STATES] = [
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "x_m",
    "y_m",
    "z_m",
];

/// A state slot of an actuator lag, with its name.
#[derive(Debug, Clone)]
struct Lag {
    slot: usize,
    name: String,
}

/// What an input of B moves.
#[derive(Debug, Clone)]
enum InputSlot {
    Surfaces(Vec<usize>),
    Thrusters,
    Rotor(usize),
}

/// A vehicle linearised about a trim.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// Names of the states of y, with units (`u_m_s`, `phi_rad`, `main_v`, ...).
    pub states: Vec<String>,
    /// Names of the inputs, with units (`flap_rad`, `thrusters_v`, `front_left_rad_s`).
    pub inputs: Vec<String>,
    /// ∂ẏ/∂y at the trim.
    pub a: DMatrix<f64>,
    /// ∂ẏ/∂u at the trim.
    pub b: DMatrix<f64>,
}

/// The reduced model of one vehicle about one trim: maps y and u to the full state and inputs.
struct Reduced<'a> {
    vehicle: &'a Vehicle,
    trim: &'a Trim,
    lags: Vec<Lag>,
    inputs: Vec<(String, InputSlot)>,
}

impl<'a> Reduced<'a> {
    fn new(vehicle: &'a Vehicle, trim: &'a Trim) -> Self {
        let mut lags = Vec::new();
        for (k, th) in vehicle.thrusters().iter().enumerate() {
            if th.time_constant_s() > 0.0 {
                lags.push(Lag {
                    slot: Vehicle::thruster_state_index(k),
                    name: format!("{}_v", th.name()),
                });
            }
        }
        for (k, r) in vehicle.rotors().iter().enumerate() {
            if r.time_constant_s() > 0.0 {
                lags.push(Lag {
                    slot: IDX_ROTOR + k,
                    name: format!("{}_rad_s", r.name()),
                });
            }
        }
        for (k, s) in vehicle.surfaces().iter().enumerate() {
            if s.servo().is_some() {
                lags.push(Lag {
                    slot: Vehicle::surface_state_index(k),
                    name: format!("{}_rad", s.name()),
                });
            }
        }
        let mut inputs: Vec<(String, InputSlot)> = Vec::new();
        for (k, s) in vehicle.surfaces().iter().enumerate() {
            if s.kind() == SurfaceKind::Fixed {
                continue;
            }
            let name = format!("{}_rad", s.kind().as_str());
            match inputs.iter_mut().find(|(n, _)| *n == name) {
                Some((_, InputSlot::Surfaces(ks))) => ks.push(k),
                _ => inputs.push((name, InputSlot::Surfaces(vec![k]))),
            }
        }
        if !vehicle.thrusters().is_empty() {
            inputs.push(("thrusters_v".into(), InputSlot::Thrusters));
        }
        if trim.inputs.rotors_on {
            for (k, r) in vehicle.rotors().iter().enumerate() {
                inputs.push((format!("{}_rad_s", r.name()), InputSlot::Rotor(k)));
            }
        }
        Self {
            vehicle,
            trim,
            lags,
            inputs,
        }
    }

    fn y0(&self) -> DVector<f64> {
        let x = &self.trim.state;
        let e = State::from_vector(x).euler();
        let mut y = DVector::zeros(RIGID_STATES + self.lags.len());
        for i in 0..6 {
            y[i] = x[IDX_VEL + i];
        }
        (y[6], y[7], y[8]) = (e.roll, e.pitch, e.yaw);
        for i in 0..3 {
            y[9 + i] = x[IDX_POS + i];
        }
        for (j, lag) in self.lags.iter().enumerate() {
            y[RIGID_STATES + j] = x[lag.slot];
        }
        y
    }

    fn u0(&self) -> DVector<f64> {
        let u = &self.trim.inputs;
        DVector::from_iterator(
            self.inputs.len(),
            self.inputs.iter().map(|(_, slot)| match slot {
                InputSlot::Surfaces(ks) => u.surfaces_rad[ks[0]],
                InputSlot::Thrusters => u.thrusters_v[0],
                InputSlot::Rotor(k) => u.rotors_rad_s[*k],
            }),
        )
    }

    fn inputs_of(&self, uv: &DVector<f64>) -> Inputs {
        let mut u = self.trim.inputs;
        for ((_, slot), &value) in self.inputs.iter().zip(uv.iter()) {
            match slot {
                InputSlot::Surfaces(ks) => ks.iter().for_each(|&k| u.surfaces_rad[k] = value),
                InputSlot::Thrusters => u.thrusters_v[..self.vehicle.thrusters().len()].fill(value),
                InputSlot::Rotor(k) => u.rotors_rad_s[*k] = value,
            }
        }
        u
    }

    /// ẏ at (y, inputs).
    fn rate(&self, y: &DVector<f64>, u: &Inputs) -> DVector<f64> {
        let euler = EulerZyx {
            roll: y[6],
            pitch: y[7],
            yaw: y[8],
        };
        let mut s = State::at_rest(Vector3::new(y[9], y[10], y[11]), euler);
        s.v_b_m_s = Vector3::new(y[0], y[1], y[2]);
        s.omega_b_rad_s = Vector3::new(y[3], y[4], y[5]);
        let mut x: StateVector = s.to_vector();
        for (j, lag) in self.lags.iter().enumerate() {
            x[lag.slot] = y[RIGID_STATES + j];
        }
        let dx = self.vehicle.derivative(&x, u);
        let mut r = DVector::zeros(y.len());
        for i in 0..6 {
            r[i] = dx[IDX_VEL + i];
        }
        let (p, q, rr) = (y[3], y[4], y[5]);
        let (sphi, cphi) = y[6].sin_cos();
        r[6] = p + (q * sphi + rr * cphi) * y[7].tan();
        r[7] = q * cphi - rr * sphi;
        r[8] = (q * sphi + rr * cphi) / y[7].cos();
        for i in 0..3 {
            r[9 + i] = dx[IDX_POS + i];
        }
        for (j, lag) in self.lags.iter().enumerate() {
            r[RIGID_STATES + j] = dx[lag.slot];
        }
        r
    }
}

/// Linearises `vehicle` about `trim` by central differences (step 1e-6 relative,
/// [`super::solve::REL_STEP`]: errors near 1e-10 of each entry's scale).
pub fn linearize(vehicle: &Vehicle, trim: &Trim) -> Linearization {
    let red = Reduced::new(vehicle, trim);
    let (y0, u0) = (red.y0(), red.u0());
    let u_trim = red.inputs_of(&u0);
    let a = jacobian(&mut |y: &DVector<f64>| red.rate(y, &u_trim), &y0);
    let b = if u0.is_empty() {
        DMatrix::zeros(y0.len(), 0)
    } else {
        jacobian(
            &mut |uv: &DVector<f64>| red.rate(&y0, &red.inputs_of(uv)),
            &u0,
        )
    };
    let mut states: Vec<String> = RIGID_STATE_NAMES.iter().map(|s| s.to_string()).collect();
    states.extend(red.lags.iter().map(|l| l.name.clone()));
    Linearization {
        states,
        inputs: red.inputs.iter().map(|(n, _)| n.clone()).collect(),
        a,
        b,
    }
}

/// A step study of A's central differences: for each pair of successive relative steps in
/// `steps`, max |A(h_k) − A(h_{k+1})| (of order h_k² while truncation dominates, ε/h_{k+1}
/// once rounding does). `acutus linearize` prints it.
pub fn step_study(vehicle: &Vehicle, trim: &Trim, steps: &[f64]) -> Vec<f64> {
    let red = Reduced::new(vehicle, trim);
    let (y0, u0) = (red.y0(), red.u0());
    let u_trim = red.inputs_of(&u0);
    let a_at = |rel: f64| {
        let h = y0.map(|v| rel * v.abs().max(1.0));
        jacobian_with_steps(&mut |y: &DVector<f64>| red.rate(y, &u_trim), &y0, &h)
    };
    let mats: Vec<DMatrix<f64>> = steps.iter().map(|&s| a_at(s)).collect();
    mats.windows(2).map(|w| (&w[0] - &w[1]).amax()).collect()
}
