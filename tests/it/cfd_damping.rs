//! Damping fitted to a CFD table through the vehicle file: the `[damping]` section that
//! `acutus estimate damping` writes parses back exactly, and a vehicle naming a CFD table
//! (`damping.cfd_table`) gets the fitted coefficients, or the table's own error.

use acutus::config::ConfigError;
use acutus::estimate::{Axis, CFD_HEADER, DampingFit, EstimateError, FitOptions, Sign, fit_file};
use acutus::hydro::Damping;
use approx::assert_relative_eq;
use std::io::Write;

/// Speeds at which the synthetic CFD runs are made, per sign (m/s or rad/s).
const SPEEDS: [f64; 6] = [0.1, 0.25, 0.5, 1.0, 1.5, 2.5];

// Exact data: the only error is rounding in the synthesized forces and the SVD, ~1e-15
// relative to the largest coefficient in a column; 1e-10 leaves a wide margin.
const EXACT: f64 = 1e-10;

fn csv_header() -> String {
    format!("# synthesized in a test\n{}\n", CFD_HEADER.join(","))
}

/// One CFD row per axis and speed (both signs, plus a run at rest per axis), the force on the
/// body being −D(ν)ν.
fn synthesize(d: &Damping, axes: &[Axis]) -> String {
    acutus::fixtures::synthetic_cfd_table(d, axes, &SPEEDS, || 0.0)
}

fn fit_text(text: &str, options: &FitOptions) -> DampingFit {
    let mut f = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f.flush().unwrap();
    fit_file(f.path(), options).unwrap()
}

use acutus::fixtures::coupled_damping as coupled;

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingSection {
    damping: acutus::config::DampingConfig,
}

#[test]
fn toml_round_trips_exactly_through_the_vehicle_config() {
    let (lp, qp) = coupled();
    // Awkward values: many digits, tiny, huge, negative.
    let mut ln = lp * (1.0 / 3.0);
    ln[(1, 4)] = 1e-17;
    ln[(4, 1)] = -123456.789e10;
    let qn = qp * std::f64::consts::PI;
    let d = Damping::asymmetric(lp, qp, ln, qn);
    let fit = fit_text(&synthesize(&d, &Axis::ALL), &FitOptions::default());
    let text = fit.to_toml();
    assert!(
        text.starts_with("# Fitted by `acutus estimate damping` from "),
        "{text}"
    );
    assert!(
        !text
            .split([' ', ',', '[', ']', '\n'])
            .any(|tok| tok == "-0.0"),
        "{text}"
    );
    let parsed: DampingSection = toml::from_str(&text).unwrap();
    let c = parsed.damping;
    assert_eq!(c.linear_si.0, *fit.linear(Sign::Positive));
    assert_eq!(c.quadratic_si.0, *fit.quadratic(Sign::Positive));
    assert_eq!(c.linear_negative_si.unwrap().0, *fit.linear(Sign::Negative));
    assert_eq!(
        c.quadratic_negative_si.unwrap().0,
        *fit.quadratic(Sign::Negative)
    );
    assert_eq!(c.cfd_table, None);
}

const VEHICLE: &str = "\
[rigid_body]
mass_kg = 10.0
inertia_kg_m2 = [0.1, 1.0, 1.0]
[restoring]
buoyancy_n = 98.1
";

#[test]
fn a_vehicle_fits_its_cfd_table_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let (l, q) = coupled();
    let d = Damping::asymmetric(l, q, l * 2.0, q * 0.5);
    std::fs::create_dir(dir.path().join("cfd")).unwrap();
    std::fs::write(dir.path().join("cfd/hull.csv"), synthesize(&d, &Axis::ALL)).unwrap();
    let vehicle = dir.path().join("vehicle.toml");
    std::fs::write(
        &vehicle,
        format!("{VEHICLE}[damping]\ncfd_table = \"cfd/hull.csv\"\n"),
    )
    .unwrap();
    let v = acutus::config::load_vehicle(&vehicle).unwrap();
    let got = v.hull().damping();
    assert_relative_eq!(*got.positive().0, l, epsilon = EXACT);
    assert_relative_eq!(*got.negative().0, l * 2.0, epsilon = EXACT);
    assert_relative_eq!(*got.negative().1, q * 0.5, epsilon = EXACT);

    // Explicit zero matrices beside the table are harmless; nonzero ones are an error.
    std::fs::write(
        &vehicle,
        format!(
            "{VEHICLE}[damping]\ncfd_table = \"cfd/hull.csv\"\nlinear_si = [0, 0, 0, 0, 0, 0]\n"
        ),
    )
    .unwrap();
    assert!(acutus::config::load_vehicle(&vehicle).is_ok());
    std::fs::write(
        &vehicle,
        format!(
            "{VEHICLE}[damping]\ncfd_table = \"cfd/hull.csv\"\nquadratic_negative_si = [0, 1, 0, 0, 0, 0]\n"
        ),
    )
    .unwrap();
    let e = acutus::config::load_vehicle(&vehicle)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(":7: damping.cfd_table must be given without"),
        "{e}"
    );
    assert!(e.contains("damping.quadratic_negative_si"), "{e}");

    // A broken table is reported with its own path and line.
    std::fs::write(
        dir.path().join("cfd/hull.csv"),
        format!("{}u,fast,0,0,0,0,0,0\n", csv_header()),
    )
    .unwrap();
    std::fs::write(
        &vehicle,
        format!("{VEHICLE}[damping]\ncfd_table = \"cfd/hull.csv\"\n"),
    )
    .unwrap();
    let e = acutus::config::load_vehicle(&vehicle).unwrap_err();
    assert!(
        matches!(
            &e,
            ConfigError::Estimate(EstimateError::Table { line: Some(3), .. })
        ),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(
        e.ends_with("hull.csv:3: column velocity: expected a finite number, got fast"),
        "{e}"
    );
}
