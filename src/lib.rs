//! # acutus
//!
//! Simulation of hybrid aerial-underwater robots: vehicles that swim like an AUV and fly like
//! a quadrotor. The reference vehicle is *Acutus* (Puppala et al., ICINCO 2019).
//!
//! ## Frames
//! - World frame {n}: **NED**, x north, y east, z down. z > 0 is depth below the surface;
//!   z < 0 is altitude above it.
//! - Body frame {b}: **FRD**, x forward, y starboard, z down, origin o_b as stated in the vehicle
//!   file (it need not be the centre of gravity).
//! - Attitude: unit quaternion q_nb (no singularity); ZYX Euler angles (roll φ, pitch θ, yaw ψ)
//!   are derived for output, `R_nb = R_z(ψ) R_y(θ) R_x(φ)` maps {b} vectors to {n}.
//!
//! ## State
//! `x = [p_n (3), q_nb (4: w, x, y, z), v_b = (u, v, w), ω_b = (p, q, r)]`, see
//! [`vehicle::StateVector`]. The quaternion is renormalised after every step.
//!
//! ## Equations
//! Underwater, Fossen's 6-DOF model (paper eq. 1):
//!
//! ```text
//! η̇ = J(η) ν
//! M ν̇ + C(ν) ν + D(ν) ν + g(η) = τ,   M = M_RB + M_A,  C = C_RB + C_A
//! ```
//!
//! Each term is a type of its own: [`rigid_body::RigidBody`] (M_RB, C_RB),
//! [`hydro::AddedMass`] (M_A, C_A), [`hydro::Damping`] (D), [`hydro::Restoring`] (g), combined
//! in [`vehicle::Hull`]. The derivative [`vehicle::Vehicle::derivative`] is pure and does not
//! allocate; [`stepping::Stepper`] advances it with an explicit Runge-Kutta method given by its
//! Butcher tableau ([`integrator`]); [`scenario::simulate`] is the fixed-step runner.
//!
//! ## Layers
//! Modules depend one way, each on its own layer and those below:
//!
//! ```text
//! math → rigid_body, hydro, actuators → vehicle → integrator, stepping → control
//!      → estimate, analysis → config → output → scenario → error → reproduce, fixtures → cli
//! ```
//! The vehicle is the derivative and nothing of the solver; [`stepping`] keeps what a step can
//! reuse. `output` (CSV schema and writer, run reader, figures) names no scenario type, so the
//! runner writes through it. Each layer has its own error type, and all convert into
//! [`Error`]. `tests/it/layers.rs` fails on a use of a higher layer.
//!
//! ## Units
//! SI everywhere inside (m, s, kg, rad, N, N·m). Input-file keys, public fields and CSV
//! columns carry their unit (`mass_kg`, `dt_s`, `psi_rad`); degrees appear only at I/O and are
//! named (`euler_deg`).
//!
//! ## Sign conventions
//! Added mass and damping follow Fossen: M_A has a positive diagonal (M_A = -[X_u̇ …]) and
//! D(ν)ν with positive coefficients dissipates. g(η) and D(ν)ν sit on the left of the equation
//! of motion.
//!
//! ## References
//! - T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
//!   Wiley, 2021 (equation numbers in the docs refer to it).
//! - S. Bouabdallah, A. Noth, R. Siegwart, "PID vs LQ control techniques applied to an indoor
//!   micro quadrotor", IROS 2004.
//! - R. Puppala et al., "Design, Estimation of Model Parameters, and Dynamical Study of a
//!   Hybrid Aerial-underwater Robot: Acutus", ICINCO 2019, pp. 423-430,
//!   DOI 10.5220/0007926104230430.
//! - P. Bogacki, L. F. Shampine, "A 3(2) pair of Runge-Kutta formulas", Appl. Math. Lett. 2, 1989.
//!
//! ## nalgebra
//! Vectors and matrices in the public API (positions, wrenches, the state vector) are
//! [`nalgebra`] types, and the crate re-exports the `nalgebra` it is built with: write
//! `use acutus::nalgebra::Vector3;` and the types always match, with no `nalgebra` dependency
//! of your own to keep at the same version.
//!
//! ```
//! use acutus::math::EulerZyx;
//! use acutus::nalgebra::Vector3;
//! use acutus::vehicle::State;
//! let x0 = State::at_rest(Vector3::new(0.0, 0.0, 2.0), EulerZyx::default()).to_vector();
//! assert_eq!(x0[2], 2.0);
//! ```
//!
//! ## Example
//! ```
//! use acutus::fixtures;
//! use acutus::integrator::Method;
//! use acutus::stepping::Stepper;
//! use acutus::vehicle::Inputs;
//! // A positively buoyant cylinder released at rest at 10 m depth rises.
//! let vehicle = fixtures::buoyant_cylinder();
//! let mut x = fixtures::at_rest_at_depth(10.0);
//! let rk4 = Method::Rk4.tableau();
//! let mut stepper = Stepper::new(&vehicle);
//! for k in 0..100 {
//!     // Inputs held over each step; `step_staged` takes them from a closure of (t, x).
//!     x = stepper.step(&rk4, k as f64 * 0.01, 0.01, &x, &Inputs::default());
//! }
//! assert!(x[2] < 10.0); // z decreased: it moved up
//! ```

#![warn(missing_docs)]

pub mod actuators;
pub mod analysis;
pub mod cli;
pub mod config;
pub mod control;
mod error;
pub mod estimate;
pub mod fixtures;
pub mod hydro;
pub mod integrator;
pub mod math;
pub mod output;
pub mod reproduce;
pub mod rigid_body;
pub mod scenario;
pub mod stepping;
pub mod vehicle;

pub use error::{Error, Result};
/// The `nalgebra` of the public API's vectors and matrices (see [the crate docs](crate#nalgebra)).
pub use nalgebra;

/// The README's code, compiled and run as doc tests (run from the crate root, where its
/// paths resolve).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
