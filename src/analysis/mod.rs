//! Analysis of a vehicle about its steady states: the trim (`trim.rs`: the state and the
//! inputs where the derivative vanishes), the linearisation about it (`linear.rs`: A and B),
//! its modes and the largest stable step of a method (`modes.rs`), and the numerical methods
//! they rest on (`solve.rs`: central-difference Jacobians, Levenberg-Marquardt).
//!
//! This layer reads the vehicle's derivative and nothing of a scenario; the scenarios
//! (`initial.trim`) and the CLI (`acutus trim`) call it.

pub mod linear;
pub mod modes;
pub mod solve;
pub mod trim;

pub use linear::{Linearization, linearize};
pub use modes::{Mode, StepLimit, modes, step_limit, vehicle_step_limit};
pub use trim::{Control, Cruise, Hover, TRIM_TOLERANCE, Thrust, Trim, cruise, hover};

/// Why a trim was not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The solver stopped with a residual above [`TRIM_TOLERANCE`], or with a control on the
    /// end of its range (a steady state that needs more than the control gives).
    #[error(
        "no trim found: residual {residual:.3e} after {iterations} iterations (at most \
         {TRIM_TOLERANCE:e} needed){}",
        limits(at_limit)
    )]
    NoTrim {
        /// max |f_i| at the solver's end.
        residual: f64,
        /// The controls on the end of their range.
        at_limit: Vec<String>,
        /// Iterations taken.
        iterations: usize,
    },
    /// A cruise trim asked for above the water.
    #[error("a cruise trim needs the vehicle under water: depth {depth_m} m is not > 0")]
    NotSubmerged {
        /// The depth asked for, m.
        depth_m: f64,
    },
    /// A hover trim asked for a vehicle without rotors.
    #[error("a hover trim needs rotors: the vehicle has none")]
    NoRotors,
    /// An option of `acutus trim` is out of range.
    #[error("{option} = {value}: {constraint}")]
    BadOption {
        /// The option (`--speed`).
        option: &'static str,
        /// The value given (cut to about 80 characters).
        value: String,
        /// What it must be.
        constraint: String,
    },
}

impl AnalysisError {
    /// Whether the input was bad (exit code 2) rather than the computation failing (1).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            AnalysisError::BadOption { .. }
                | AnalysisError::NotSubmerged { .. }
                | AnalysisError::NoRotors
        )
    }
}

fn limits(at_limit: &[String]) -> String {
    if at_limit.is_empty() {
        String::new()
    } else {
        format!(
            "; at the end of their range: {} (the steady state needs more than they give)",
            at_limit.join(", ")
        )
    }
}
