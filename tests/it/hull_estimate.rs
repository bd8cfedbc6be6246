//! `acutus estimate hull`: the shipped REMUS 100 geometry through the binary, and its output
//! loaded as a vehicle file's section (the estimator's own checks against Lamb and Prestero
//! are the library's, `src/estimate/hull/tests.rs`).

use super::cli::acutus;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_remus_geometry_gives_a_section_that_a_vehicle_file_loads() {
    let tmp = tempfile::tempdir().unwrap();
    let hull = tmp.path().join("hull.toml");
    let out = acutus([
        "estimate".as_ref(),
        "hull".as_ref(),
        root().join("data/geometry/remus100.toml").as_os_str(),
        "-o".as_ref(),
        hull.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains(": 30 derivatives"), "{stdout}");
    assert!(stdout.contains("wrote "), "{stdout}");
    let section = std::fs::read_to_string(&hull).unwrap();
    // Prestero's added mass in sway, to the estimate's figure (the library test says why it
    // is 4.9 % below his), and a quoted key.
    assert!(section.contains("Y_vdot = -33.757"), "{section}");
    assert!(section.contains("\"N_r|r|\" = "), "{section}");
    // Appended to the shipped REMUS 100 (whose fins are named rudder and stern, as the
    // geometry's), every key parses, and the added masses pass the checks of M_A with the
    // vehicle's own: symmetric, positive semidefinite, M_RB + M_A positive definite.
    let dir = tmp.path().join("vehicle");
    std::fs::create_dir(&dir).unwrap();
    let shipped = root().join("data/vehicles/remus100");
    std::fs::copy(
        shipped.join("cross_flow_stations.csv"),
        dir.join("cross_flow_stations.csv"),
    )
    .unwrap();
    let text = std::fs::read_to_string(shipped.join("vehicle.toml")).unwrap();
    std::fs::write(dir.join("vehicle.toml"), format!("{text}\n{section}")).unwrap();
    let v = acutus::config::load_vehicle(&dir.join("vehicle.toml")).unwrap();
    let terms = v.derivatives().map_or(0, |d| d.terms().len());
    assert_eq!(terms, 22, "the 22 force terms");
}
