//! Determinism: the same scenario run again, and run on one or two worker threads, writes the
//! same files byte for byte (every CSV and `summary.json`). Cases run in parallel with rayon and
//! are collected by index, so the thread count must not change a single digit.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `acutus run SCENARIO -o DIR -q` with `RAYON_NUM_THREADS` set to `threads`, or unset.
fn run(scenario: &str, dir: &Path, threads: Option<&str>) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_acutus"));
    cmd.current_dir(root())
        .args(["run", scenario, "-q", "-o"])
        .arg(dir);
    match threads {
        Some(n) => cmd.env("RAYON_NUM_THREADS", n),
        None => cmd.env_remove("RAYON_NUM_THREADS"),
    };
    let out = cmd.output().expect("the acutus binary runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{scenario} with RAYON_NUM_THREADS={threads:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Every file in `dir`, by name, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// Runs `scenario` four times (twice with the default thread pool, then on 1 and on 2 threads)
/// into separate directories and compares every output file with the first run's.
fn assert_deterministic(scenario: &str, expected_csvs: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let runs = [None, None, Some("1"), Some("2")];
    let mut outputs = Vec::with_capacity(runs.len());
    for (k, threads) in runs.iter().enumerate() {
        let dir = tmp.path().join(format!("run{k}"));
        run(scenario, &dir, *threads);
        outputs.push((threads, files(&dir)));
    }
    let (_, first) = &outputs[0];
    let csvs = first.keys().filter(|n| n.ends_with(".csv")).count();
    assert_eq!(csvs, expected_csvs, "{scenario}: {:?}", first.keys());
    assert!(first.contains_key("summary.json"), "{:?}", first.keys());
    for (threads, other) in &outputs[1..] {
        assert_eq!(
            first.keys().collect::<Vec<_>>(),
            other.keys().collect::<Vec<_>>(),
            "{scenario}: different files with RAYON_NUM_THREADS={threads:?}"
        );
        for (name, bytes) in first {
            // Byte for byte: the same computation in the same order gives the same doubles,
            // printed the same way; any difference is a real nondeterminism.
            assert!(
                other[name] == *bytes,
                "{scenario}: {name} differs with RAYON_NUM_THREADS={threads:?}"
            );
        }
    }
}

#[test]
fn turning_circle_sweep_is_identical_across_runs_and_thread_counts() {
    // Seven rudder angles, one case each, spread over the worker threads.
    assert_deterministic("data/scenarios/turning-circle.toml", 7);
}

#[test]
fn icinco2019_zigzag_is_identical_across_runs_and_thread_counts() {
    assert_deterministic("data/scenarios/icinco2019/zigzag.toml", 1);
}

#[test]
fn water_to_air_transition_is_identical_across_runs_and_thread_counts() {
    assert_deterministic("data/scenarios/water-to-air.toml", 1);
}
