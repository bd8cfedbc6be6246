//! The corpus of broken inputs in `tests/data/bad/`, through the built binary: every file is
//! rejected with exit code 2 and a message that names the file at fault and the key or line
//! with the constraint, without a panic, and without writing any output.
//!
//! Corpus layout: `v-*.toml` are vehicle files, checked with `acutus check FILE`; `s-*.toml`
//! are scenario files, run with `acutus run FILE -o DIR`; `g-*.toml` are hull geometry files,
//! run with `acutus estimate hull FILE -o DIR/hull.toml`. Each starts with
//!
//! ```text
//! # expect: <a substring the error message must contain>
//! # file: <the name of the file at fault>      (optional; default: this file)
//! ```
//!
//! `# file:` is for errors that belong to another file: a scenario on a broken vehicle names the
//! vehicle, a vehicle with a broken table names the table. Tables live in `tables/`, valid
//! helper vehicles in `vehicles/`; only the top-level `.toml` files are cases.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn corpus_dir() -> PathBuf {
    root().join("tests/data/bad")
}

/// One broken input and what its error must say.
#[derive(Debug)]
struct Case {
    path: PathBuf,
    name: String,
    expect: String,
    file: String,
}

/// Every top-level `.toml` file of the corpus, sorted by name, with its header parsed. Panics
/// (a test failure) on a file without a usable header or with an unknown prefix, so that no case
/// is skipped silently.
fn corpus() -> Vec<Case> {
    let mut cases: Vec<Case> = std::fs::read_dir(corpus_dir())
        .expect("tests/data/bad exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            assert!(
                name.starts_with("v-") || name.starts_with("s-") || name.starts_with("g-"),
                "{name}: corpus files must start with v- (vehicle), s- (scenario) or g- (hull \
                 geometry)"
            );
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = text.lines();
            let expect = lines
                .next()
                .and_then(|l| l.strip_prefix("# expect: "))
                .unwrap_or_else(|| panic!("{name}: the first line must be `# expect: ...`"))
                .trim_end()
                .to_string();
            assert!(!expect.is_empty(), "{name}: empty expectation");
            let file = lines
                .next()
                .and_then(|l| l.strip_prefix("# file: "))
                .map_or_else(|| name.clone(), |f| f.trim_end().to_string());
            Case {
                path,
                name,
                expect,
                file,
            }
        })
        .collect();
    cases.sort_by(|a, b| a.name.cmp(&b.name));
    cases
}

/// Runs one case and returns what is wrong with the result (empty when it behaved).
fn failures(case: &Case) -> Vec<String> {
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tmp.path().join("out");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_acutus"));
    cmd.current_dir(root()).env_remove("RUST_BACKTRACE");
    if case.name.starts_with("v-") {
        cmd.arg("check").arg(&case.path);
    } else if case.name.starts_with("g-") {
        cmd.args(["estimate", "hull"])
            .arg(&case.path)
            .arg("-o")
            .arg(out_dir.join("hull.toml"));
    } else {
        cmd.arg("run").arg(&case.path).arg("-o").arg(&out_dir);
    }
    let out = cmd.output().expect("the acutus binary runs");
    let err = String::from_utf8_lossy(&out.stderr);
    let mut problems = Vec::new();
    if out.status.code() != Some(2) {
        problems.push(format!("exit status {:?}, expected 2", out.status.code()));
    }
    for (what, needle) in [
        ("the file at fault", case.file.as_str()),
        ("the expected text", case.expect.as_str()),
    ] {
        if !err.contains(needle) {
            problems.push(format!("stderr lacks {what} {needle:?}"));
        }
    }
    for bad in ["panicked", "RUST_BACKTRACE"] {
        if err.contains(bad) {
            problems.push(format!("stderr contains {bad:?}"));
        }
    }
    if out_dir.exists() {
        for e in std::fs::read_dir(&out_dir).unwrap() {
            let f = e.unwrap().file_name().to_string_lossy().into_owned();
            if f.ends_with(".csv")
                || f.ends_with(".toml")
                || f == "summary.json"
                || f.contains(".partial")
            {
                problems.push(format!("output directory holds {f}"));
            }
        }
    }
    if !problems.is_empty() {
        problems.push(format!("stderr was:\n{err}"));
    }
    problems
}

#[test]
fn corpus_has_at_least_40_cases_of_both_kinds() {
    let cases = corpus();
    let count = |prefix: &str| cases.iter().filter(|c| c.name.starts_with(prefix)).count();
    let (vehicles, scenarios, geometries) = (count("v-"), count("s-"), count("g-"));
    assert!(cases.len() >= 40, "only {} cases", cases.len());
    assert!(
        vehicles >= 10 && scenarios >= 10 && geometries >= 5,
        "{vehicles} v-, {scenarios} s-, {geometries} g-"
    );
}

#[test]
fn every_broken_input_is_exit_2_naming_the_file_and_the_constraint() {
    let cases = corpus();
    // Each case is a process start and a file load: a few ms. Four workers keep the whole
    // corpus near a second on two cores.
    let workers = 4;
    let report: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let cases = &cases;
                s.spawn(move || {
                    cases
                        .iter()
                        .skip(w)
                        .step_by(workers)
                        .filter_map(|c| {
                            let p = failures(c);
                            (!p.is_empty()).then(|| format!("{}:\n  {}", c.name, p.join("\n  ")))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        report.is_empty(),
        "{} of {} broken inputs misbehaved:\n\n{}",
        report.len(),
        cases.len(),
        report.join("\n\n")
    );
}
