//! 04: estimate damping coefficients from a CFD table.
//!
//! Fits `F_i = -(L ν_j + Q ν_j|ν_j|)` per force, motion axis and sign to the corrected Acutus's
//! CFD-like runs, prints the fit report, and builds the damping term from the result.
//!
//! `cargo run --release --example 04_estimate_damping`

use acutus::estimate::{FitOptions, fit_file};
use std::path::Path;

/// Fits the table and returns (report, X_u linear coefficient).
pub fn run() -> (String, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/cfd/damping.csv");
    let fit = fit_file(&path, &FitOptions::default()).expect("shipped table");
    let damping = fit.damping();
    (fit.report(), damping.positive().0[(0, 0)])
}

fn main() {
    let (report, x_u) = run();
    println!("{report}");
    println!("X_u (linear, forward) = {x_u:.4} N s/m");
}
