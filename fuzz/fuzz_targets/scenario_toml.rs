//! Scenario files: any text, read as `data/scenarios/fuzz.toml` (so that `vehicle` resolves
//! against the shipped vehicles, `../vehicles/...`), is parsed and validated with its vehicle;
//! a scenario that validates and is short (at most `MAX_STEPS` steps over all its cases) is run
//! without writing files. Errors, including a diverged run, are fine; a panic is a finding.

#![no_main]

use acutus::config::{Overrides, Source};
use acutus::scenario::Scenario;
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

/// Runs longer than this are validated but not simulated, to keep executions fast.
const MAX_STEPS: u64 = 5_000;

/// A scenario file beside the shipped ones (it need not exist: only its directory is used).
static PATH: LazyLock<PathBuf> =
    LazyLock::new(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scenarios/fuzz.toml"));

/// The CLI's overrides: none, and the corrected Acutus for a scenario that names no vehicle.
static OVERRIDES: LazyLock<Overrides> = LazyLock::new(|| Overrides {
    default_vehicle: Some(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/vehicles/acutus/vehicle.toml"),
    ),
    ..Overrides::default()
});

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let src = Source::from_text(&PATH, text.to_string());
    let Ok(scenario) = Scenario::from_source(&src, &OVERRIDES) else {
        return;
    };
    if scenario.total_steps() <= MAX_STEPS {
        for result in scenario.simulate_all() {
            let _ = std::hint::black_box(result);
        }
    }
});
