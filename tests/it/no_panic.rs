//! No panic on input (proptest): random but plausible vehicle and scenario files are loaded and,
//! when they load, simulated; random bytes and truncated shipped files are parsed. Errors are
//! expected and fine; only a panic fails. Each call runs under `catch_unwind`, so a failure
//! reports the input that caused it.

use acutus::config::{Overrides, ScenarioConfig, Source, VehicleConfig};
use acutus::scenario::Scenario;
use proptest::prelude::*;
use proptest::sample::Index;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

const CYLINDER: &str = include_str!("../../data/vehicles/cylinder/vehicle.toml");

/// Whether `f` returns without panicking.
fn no_panic(f: impl FnOnce()) -> bool {
    catch_unwind(AssertUnwindSafe(f)).is_ok()
}

/// Byte ranges of the number literals of a TOML text: after a `=` and outside strings and
/// comments, starting with a digit or a sign followed by a digit.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let b = line.as_bytes();
        let eq = line.find('=');
        let Some(eq) = eq.filter(|&eq| line.find('#').is_none_or(|h| h > eq)) else {
            offset += line.len();
            continue;
        };
        let mut i = eq + 1;
        let mut in_string = false;
        while i < b.len() {
            let c = b[i];
            if in_string {
                in_string = c != b'"';
                i += 1;
            } else if c == b'"' {
                in_string = true;
                i += 1;
            } else if c == b'#' {
                break;
            } else if c.is_ascii_digit()
                || (matches!(c, b'-' | b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit))
            {
                let start = i;
                i += 1;
                while i < b.len() && matches!(b[i], b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-')
                {
                    i += 1;
                }
                spans.push((offset + start, offset + i));
            } else {
                i += 1;
            }
        }
        offset += line.len();
    }
    spans
}

/// A change to one number of a file.
#[derive(Debug, Clone)]
enum Perturbation {
    /// Replace it.
    Value(f64),
    /// Multiply it.
    Scale(f64),
}

/// Values that break physics or arithmetic: zero, signs, extremes, and ordinary numbers.
fn nasty_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(-1e-300),
        -1e3..1e3f64,
    ]
}

fn perturbation() -> impl Strategy<Value = Perturbation> {
    prop_oneof![
        nasty_value().prop_map(Perturbation::Value),
        prop_oneof![Just(-1.0), Just(1e-6), Just(1e6), -10.0..10.0f64]
            .prop_map(Perturbation::Scale),
    ]
}

/// `text` with some of its numbers changed. `{:?}` writes every double so that TOML reads it
/// back (`1e300`, `-0.0`; `inf` for an overflowing scale, which the loader must reject).
fn perturbed(text: &str, changes: &[(Index, Perturbation)]) -> String {
    let spans = number_spans(text);
    if spans.is_empty() {
        return text.to_string();
    }
    let mut new: Vec<Option<String>> = vec![None; spans.len()];
    for (idx, p) in changes {
        let k = idx.index(spans.len());
        let (a, b) = spans[k];
        let old: f64 = text[a..b].parse().unwrap_or(1.0);
        new[k] = Some(match p {
            Perturbation::Value(v) => format!("{v:?}"),
            Perturbation::Scale(s) => format!("{:?}", old * s),
        });
    }
    let mut out = String::with_capacity(text.len() + 64);
    let mut last = 0;
    for ((a, b), n) in spans.iter().zip(new) {
        if let Some(n) = n {
            out.push_str(&text[last..*a]);
            out.push_str(&n);
            last = *b;
        }
    }
    out.push_str(&text[last..]);
    out
}

/// One point of a scheduled wrench.
#[derive(Debug, Clone)]
struct WrenchPoint {
    t_s: f64,
    force_n: [f64; 3],
    moment_n_m: [f64; 3],
}

fn wrench_point() -> impl Strategy<Value = WrenchPoint> {
    (
        0.0..1.0f64,
        prop::array::uniform3(nasty_value()),
        prop::array::uniform3(nasty_value()),
    )
        .prop_map(|(t_s, force_n, moment_n_m)| WrenchPoint {
            t_s,
            force_n,
            moment_n_m,
        })
}

/// A short `schedule` scenario on `vehicle.toml` beside it.
fn scenario_text(
    duration_s: f64,
    dt_s: f64,
    integrator: &str,
    timing: &str,
    frame: &str,
    initial: [f64; 3],
    wrench: &[WrenchPoint],
) -> String {
    let mut s = format!(
        "kind = \"schedule\"\nvehicle = \"vehicle.toml\"\nduration_s = {duration_s:?}\n\
         dt_s = {dt_s:?}\nintegrator = \"{integrator}\"\ninput_timing = \"{timing}\"\n\n\
         [initial]\nposition_m = [0.0, 0.0, 5.0]\nvelocity_m_s = {initial:?}\n\n\
         [schedule]\nwrench_frame = \"{frame}\"\nwrench = [\n"
    );
    for p in wrench {
        s.push_str(&format!(
            "  {{ t_s = {:?}, force_n = {:?}, moment_n_m = {:?} }},\n",
            p.t_s, p.force_n, p.moment_n_m
        ));
    }
    s.push_str("]\n");
    s
}

/// Every shipped TOML file under `data/`, with its text.
static SHIPPED: LazyLock<Vec<(PathBuf, String)>> = LazyLock::new(|| {
    let mut out = Vec::new();
    let mut stack = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("data")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                let text = std::fs::read_to_string(&p).unwrap();
                out.push((p, text));
            }
        }
    }
    out.sort();
    out
});

/// Parses `text` as a vehicle and as a scenario; builds the vehicle when it parses (tables are
/// resolved against `path`).
fn parse_both(path: &Path, text: &str) {
    let src = Source::from_text(path, text.to_string());
    if let Ok(v) = src.parse::<VehicleConfig>() {
        let _ = v.build(&src);
    }
    let _ = ScenarioConfig::parse(&src);
}

proptest! {
    // 64 cases of at most 1000 steps of a tableless hull: well under a second in release.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn perturbed_cylinder_and_random_schedule_never_panic(
        changes in prop::collection::vec((any::<Index>(), perturbation()), 0..6),
        duration_s in 0.05..1.0f64,
        dt_s in 0.001..0.1f64,
        integrator in prop::sample::select(vec!["euler", "heun", "bs3", "rk4"]),
        timing in prop::sample::select(vec!["held", "stage"]),
        frame in prop::sample::select(vec!["body", "ned"]),
        initial in prop::array::uniform3(nasty_value()),
        mut wrench in prop::collection::vec(wrench_point(), 0..4),
        sort in any::<bool>(),
    ) {
        if sort {
            wrench.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        }
        let tmp = tempfile::tempdir().unwrap();
        let vehicle = perturbed(CYLINDER, &changes);
        let scenario =
            scenario_text(duration_s, dt_s, integrator, timing, frame, initial, &wrench);
        let path = write_pair(tmp.path(), &vehicle, &scenario);
        let ok = no_panic(|| {
            if let Ok(sc) = Scenario::load(&path, &Overrides::default()) {
                let _ = sc.simulate_all();
            }
        });
        prop_assert!(ok, "panicked on\n--- vehicle.toml\n{vehicle}\n--- scenario.toml\n{scenario}");
    }

    #[test]
    fn random_bytes_never_panic_the_parsers(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let ok = no_panic(|| parse_both(Path::new("random.toml"), &text));
        prop_assert!(ok, "panicked on {text:?}");
    }

    #[test]
    fn toml_like_text_never_panics_the_parsers(
        text in "([a-z_]{1,12} ?= ?(-?[0-9.e]{1,8}|nan|inf|\"[a-z./]{0,8}\"|\\[[0-9, .-]{0,16}\\]|true)\n|\\[\\[?[a-z_.]{1,16}\\]\\]?\n){0,12}",
    ) {
        let ok = no_panic(|| parse_both(Path::new("random.toml"), &text));
        prop_assert!(ok, "panicked on {text:?}");
    }

    #[test]
    fn truncated_and_edited_shipped_files_never_panic(
        file in any::<Index>(),
        cut in any::<Index>(),
        drop_line in any::<Option<Index>>(),
    ) {
        let (path, full) = &SHIPPED[file.index(SHIPPED.len())];
        let mut end = cut.index(full.len() + 1);
        while !full.is_char_boundary(end) {
            end -= 1;
        }
        let mut text = full[..end].to_string();
        if let Some(d) = drop_line {
            let lines: Vec<&str> = text.lines().collect();
            let k = d.index(lines.len().max(1));
            text = lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n");
        }
        let ok = no_panic(|| parse_both(path, &text));
        prop_assert!(ok, "panicked on {} edited to\n{text}", path.display());
    }
}

/// Short scenarios that reach the actuators, the autopilot and the transition logic of the
/// Acutus vehicles (`vehicle.toml` beside them).
const ACUTUS_SCENARIOS: [&str; 3] = [
    "kind = \"hover\"\nvehicle = \"vehicle.toml\"\nduration_s = 0.2\ndt_s = 0.004\n\
     [initial]\nposition_m = [0.0, 0.0, -2.0]\neuler_deg = [5.0, 0.0, 0.0]\n",
    "kind = \"zigzag\"\nvehicle = \"vehicle.toml\"\nduration_s = 0.3\ndt_s = 0.01\n\
     [zigzag]\nrudder_deg = 15.0\nheading_switch_deg = 1.0\nthruster_fraction = 0.75\n\
     reversal = \"interpolated\"\n",
    "kind = \"transition\"\nvehicle = \"vehicle.toml\"\nduration_s = 0.6\ndt_s = 0.004\n\
     [initial]\nposition_m = [0.0, 0.0, 0.01]\nvelocity_m_s = [0.0, 0.0, -1.0]\n\
     [[phase]]\nkind = \"underwater\"\nthruster_v.main = { value = 12.0 }\n\
     [[phase]]\nkind = \"surface\"\nuntil = \"time\"\nuntil_time_s = 0.3\n\
     [[phase]]\nkind = \"flight\"\naltitude_m = { value = 1.0 }\n",
];

/// The vehicle file in `data/vehicles/<dir>`, its tables named by absolute path so that a copy
/// in a temporary directory finds them.
fn vehicle_with_absolute_tables(dir: &str) -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/vehicles")
        .join(dir);
    let d = dir.display().to_string();
    std::fs::read_to_string(dir.join("vehicle.toml"))
        .unwrap()
        .replace("\"tables/", &format!("\"{d}/tables/"))
        .replace("\"cfd/", &format!("\"{d}/cfd/"))
}

/// Writes `vehicle.toml` and `scenario.toml` into `dir`; returns the scenario's path.
fn write_pair(dir: &Path, vehicle: &str, scenario: &str) -> PathBuf {
    std::fs::write(dir.join("vehicle.toml"), vehicle).unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    path
}

proptest! {
    // Beyond the cylinder: surfaces, thrusters, rotors, both autopilots and a transition. Each
    // case fits the CFD table or reads the CSV tables and runs 30-150 steps.
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn perturbed_acutus_vehicles_never_panic(
        published in any::<bool>(),
        changes in prop::collection::vec((any::<Index>(), perturbation()), 1..6),
        scenario in 0..ACUTUS_SCENARIOS.len(),
    ) {
        let dir = if published { "acutus-icinco2019" } else { "acutus" };
        let vehicle = perturbed(&vehicle_with_absolute_tables(dir), &changes);
        let tmp = tempfile::tempdir().unwrap();
        let path = write_pair(tmp.path(), &vehicle, ACUTUS_SCENARIOS[scenario]);
        let ok = no_panic(|| {
            if let Ok(sc) = Scenario::load(&path, &Overrides::default()) {
                let _ = sc.simulate_all();
            }
        });
        prop_assert!(ok, "panicked on scenario {scenario} with\n{vehicle}");
    }
}

#[test]
fn the_acutus_scenarios_run_unperturbed() {
    // Otherwise the property above would only ever exercise the loader's errors.
    for dir in ["acutus", "acutus-icinco2019"] {
        let vehicle = vehicle_with_absolute_tables(dir);
        for (k, text) in ACUTUS_SCENARIOS.iter().enumerate() {
            let tmp = tempfile::tempdir().unwrap();
            let path = write_pair(tmp.path(), &vehicle, text);
            let sc = Scenario::load(&path, &Overrides::default())
                .unwrap_or_else(|e| panic!("{dir} scenario {k}: {e}"));
            for r in sc.simulate_all() {
                r.unwrap_or_else(|e| panic!("{dir} scenario {k}: {e}"));
            }
        }
    }
}

#[test]
fn number_spans_find_every_number_and_nothing_else() {
    let text = "name = \"a 1 b\" # 2\nx_m3 = [1.0, -2e3, +4]\n# y = 5\nz = 10 # 6\n";
    let found: Vec<&str> = number_spans(text)
        .iter()
        .map(|&(a, b)| &text[a..b])
        .collect();
    assert_eq!(found, ["1.0", "-2e3", "+4", "10"]);
    // The cylinder has 30-odd numbers to perturb.
    assert!(number_spans(CYLINDER).len() > 25);
}
