//! The numbered examples, run as tests: each example's `run()` is included here and its result
//! checked, so an example that stops working fails the suite.

#[allow(dead_code)]
#[path = "../../examples/01_build_vehicle_in_code.rs"]
mod ex01;
#[allow(dead_code)]
#[path = "../../examples/02_sweep_parameter.rs"]
mod ex02;
#[allow(dead_code)]
#[path = "../../examples/03_custom_controller.rs"]
mod ex03;
#[allow(dead_code)]
#[path = "../../examples/04_estimate_damping.rs"]
mod ex04;

#[test]
fn example_01_builds_a_vehicle_and_turns() {
    let d = ex01::run();
    // A 20° rudder on a 1.2 m vehicle at ~2 m/s: a tight but finite circle.
    assert!(d > 1.0 && d < 100.0, "{d}");
}

#[test]
fn example_02_sweeps_the_centre_of_buoyancy() {
    let rows = ex02::run();
    assert_eq!(rows.len(), 6);
    // Moving the CB aft pitches the nose down at rest: the static trim decreases with x_b
    // moving aft, and is -9° at the shipped -4.75 mm.
    let shipped = rows.iter().find(|r| (r.0 + 0.00475).abs() < 1e-12).unwrap();
    assert!((shipped.1 + 9.0).abs() < 0.01, "{shipped:?}");
    for w in rows.windows(2) {
        assert!(w[1].1 > w[0].1, "{rows:?}");
    }
}

#[test]
fn example_03_holds_depth_with_a_custom_controller() {
    let z = ex03::run();
    assert!((z - 8.0).abs() < 0.5, "final depth {z}");
    // Written out, the same run: its CSV and summary, and nothing else, in the directory given.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    assert_eq!(ex03::run_into(&dir).unwrap(), z);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["depth-hold.csv", "summary.json"]);
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
    let csv = std::fs::read_to_string(dir.join("depth-hold.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",depth_ref_m"));
    assert_eq!(csv.lines().count(), 1 + 12_001);
}

#[test]
fn example_04_recovers_the_published_direct_coefficients() {
    let (report, x_u) = ex04::run();
    assert!((x_u - 9.46).abs() < 1e-6, "{x_u}");
    assert!(report.contains("X_u"));
}
