//! What acts on the vehicle from outside its state ([`Inputs`]) and which dynamics apply
//! ([`Medium`]).

use super::CONTROL_DIM;
use crate::actuators::{MAX_ROTORS, MAX_SURFACES, MAX_THRUSTERS};
use nalgebra::Vector6;

/// Everything applied to the vehicle from outside the state, held constant over a step or
/// evaluated at stage times (see `crate::scenario`). Fixed-size and `Copy`: building inputs in
/// the hot loop allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// External wrench in {b} about o_b: [X, Y, Z, K, M, N] in N and N·m.
    pub wrench_b: Vector6<f64>,
    /// External wrench in NED: force at o_b and moment about o_b, N and N·m (rotated into {b}
    /// inside the derivative).
    pub wrench_n: Vector6<f64>,
    /// Commanded deflection of each control surface, in the vehicle's order, rad (limited to
    /// each surface's range inside the derivative).
    pub surfaces_rad: [f64; MAX_SURFACES],
    /// Command of each thruster, in the vehicle's order, V (limited to ±V_max).
    pub thrusters_v: [f64; MAX_THRUSTERS],
    /// Speed command of each rotor, in the vehicle's order, rad/s (limited to its range).
    pub rotors_rad_s: [f64; MAX_ROTORS],
    /// The medium whose dynamics apply (paper eq. 12: ζ = 1 in air, 0 in water).
    pub medium: Medium,
    /// Time derivatives of the continuous-time controller states (state slots from
    /// [`IDX_CONTROL`](super::IDX_CONTROL)), computed by the controller from the same state: the solver integrates
    /// them with the body.
    pub control_dot: [f64; CONTROL_DIM],
    /// Frozen at the surface while the arms move (the published model's `surface = "hold"`):
    /// the rigid body does not move (ṗ = 0, q̇ = 0, ν̇ = 0); actuator lags and controller
    /// states go on.
    pub frozen: bool,
    /// Whether the rotors act: in air with the arms extended.
    pub rotors_on: bool,
}

/// Which dynamics apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Medium {
    /// Underwater: M = M_RB + M_A, hydrodynamic damping, buoyancy; thrusters and control
    /// surfaces act, rotors do not.
    #[default]
    Water,
    /// In air: M = M_RB, aerial drag, weight only; rotors act, thrusters and surfaces do not.
    Air,
    /// Partly immersed: the submerged fraction σ of the hull (from the vehicle's immersion
    /// model) scales buoyancy, added mass and damping; actuators act on their own side of the
    /// surface. Needs [`Vehicle::immersion`](super::Vehicle::immersion).
    Blend,
}

impl Medium {
    /// ζ of the paper's eq. (12) for the two pure media: 1 in air, 0 in water (for
    /// [`Medium::Blend`] see [`Vehicle::zeta`](super::Vehicle::zeta)).
    pub fn zeta(self) -> f64 {
        match self {
            Medium::Water | Medium::Blend => 0.0,
            Medium::Air => 1.0,
        }
    }
}
