//! Flight control for the aerial (quadrotor) mode: PID loops, the cascaded autopilot and the
//! mixers that turn its wrench command into rotor set-points.
//!
//! ```text
//! setpoints ─► Cascade ─► [F, L, M, N] ─► Allocation ─► rotor thrusts T_i ─► vehicle
//!  (h, φ, θ, ψ)   (PI → PID per axis)      (B⁺ with saturation priorities)   (T → rotor speed)
//! ```
//!
//! - [`Pid`]: parallel-form PID with a first-order derivative filter, integrator limits,
//!   clamping anti-windup, output limits and an initial integral; the same gains evaluate in
//!   continuous time ([`Pid::output`], [`Pid::state_derivative`]: the solver integrates the
//!   states with the vehicle) or in discrete time with a zero-order hold
//!   ([`Pid::update_discrete`]), chosen with [`PidTiming`] (default: discrete, 250 Hz).
//! - [`Cascade`]: altitude PI → climb-rate PID → collective thrust (with tilt-compensated
//!   hover feed-forward), and attitude PI → body-rate PID → torques, as on commercial
//!   autopilots.
//! - [`Allocation`]: the effectiveness matrix of the rotor geometry and its pseudo-inverse,
//!   with saturation handling that gives up yaw first, then collective thrust, and roll and
//!   pitch last. [`CommandMixer`]: the command-space mixer of the Acutus authors' model.
//!
//! Frames and signs: body FRD; F is the collective thrust along −z_b (positive up), L, M, N
//! the torques about x_b, y_b, z_b at the body origin (positive roll: starboard down; pitch:
//! nose up; yaw: nose right). Altitude h = −z (NED). SI units throughout.
//!
//! The per-tick functions (`update`, `update_discrete`, `state_derivative`, `allocate`,
//! `mix`, `continuous_*`) use fixed-size storage and do not allocate.
//!
//! References: K. J. Åström, T. Hägglund, *Advanced PID Control*, ISA 2006; S. Bouabdallah,
//! A. Noth, R. Siegwart, IROS 2004; M. Faessler, D. Falanga, D. Scaramuzza, IEEE RA-L 2(2),
//! 2017; R. Puppala et al., ICINCO 2019.

mod autopilot;
mod cascade;
mod mixer;
mod pid;

pub use autopilot::{Autopilot, AutopilotMemory, CascadeAutopilot, DirectAutopilot, measure};
pub use cascade::{Cascade, CascadeGains, MIN_TILT_COSINE, Measurement, Setpoints};
pub use mixer::{Allocation, CommandMixer, MAX_ROTORS, MIN_ROTORS, RotorGeometry, Saturation};
pub use pid::{Pid, PidGains, PidState, PidTiming};
