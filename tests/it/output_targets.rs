//! Where the binary writes: `estimate damping -o FILE` through links and never over devices,
//! directories or FIFOs, and `-o -` to standard output.

use super::cli::{acutus, root};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited normally, not by a signal")
}

/// The shipped CFD table.
fn cfd_table() -> PathBuf {
    root().join("data/vehicles/acutus/cfd/damping.csv")
}

/// `acutus estimate damping <shipped table> --diagonal -o <dest>`.
fn estimate_to(dest: &OsStr) -> Output {
    let table = cfd_table();
    acutus([
        OsStr::new("estimate"),
        OsStr::new("damping"),
        table.as_os_str(),
        OsStr::new("--diagonal"),
        OsStr::new("-o"),
        dest,
    ])
}

/// The section the fit writes, from a plain run into a fresh file.
fn expected_section(dir: &Path) -> String {
    let plain = dir.join("plain.toml");
    let o = estimate_to(plain.as_os_str());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    std::fs::read_to_string(&plain).unwrap()
}

#[test]
fn estimate_output_through_a_symbolic_link_updates_the_target_and_keeps_the_link() {
    let tmp = tempfile::tempdir().unwrap();
    let section = expected_section(tmp.path());
    std::fs::create_dir(tmp.path().join("real")).unwrap();
    let target = tmp.path().join("real/damping.toml");
    std::fs::write(&target, "old\n").unwrap();
    // A relative link, resolved from the link's directory, and a link to that link.
    let link = tmp.path().join("link.toml");
    std::os::unix::fs::symlink("real/damping.toml", &link).unwrap();
    let link2 = tmp.path().join("link2.toml");
    std::os::unix::fs::symlink(&link, &link2).unwrap();

    for l in [&link, &link2] {
        std::fs::write(&target, "old\n").unwrap();
        let o = estimate_to(l.as_os_str());
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        assert!(
            std::fs::symlink_metadata(l)
                .unwrap()
                .file_type()
                .is_symlink(),
            "{} is still a link",
            l.display()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), section);
    }
    // No temporary file beside the link or the target.
    let mut names: Vec<String> = std::fs::read_dir(tmp.path().join("real"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["damping.toml"]);

    // A dangling link creates its target.
    std::fs::remove_file(&target).unwrap();
    let o = estimate_to(link.as_os_str());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(is_link(&link), "the link is kept");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), section);
}

#[test]
fn estimate_output_that_is_not_a_regular_file_is_refused_with_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo reads a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let dir = tmp.path().join("dir");
    std::fs::create_dir(&dir).unwrap();
    let link_to_null = tmp.path().join("null-link");
    std::os::unix::fs::symlink("/dev/null", &link_to_null).unwrap();
    // /dev/null itself only through a link here: a regression must not replace the node.
    let cases: [(&Path, &str); 3] = [
        (&link_to_null, "a character device"),
        (&fifo, "a FIFO"),
        (&dir, "a directory"),
    ];
    for (path, what) in cases {
        let o = estimate_to(path.as_os_str());
        assert_eq!(code(&o), 2, "{}: {}", path.display(), stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(&format!(
                "error: {}: cannot write the output there: it is {what}, not a regular file",
                path.display()
            )),
            "{err}"
        );
        assert!(o.stdout.is_empty(), "nothing printed before the refusal");
    }
    let file_type = |p: &Path| std::fs::symlink_metadata(p).unwrap().file_type();
    use std::os::unix::fs::FileTypeExt;
    assert!(file_type(Path::new("/dev/null")).is_char_device());
    assert!(file_type(&fifo).is_fifo());
    assert!(file_type(&link_to_null).is_symlink());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 3);
}

#[test]
fn estimate_output_dash_writes_the_section_to_stdout_and_the_report_to_stderr() {
    let tmp = tempfile::tempdir().unwrap();
    let section = expected_section(tmp.path());
    let o = estimate_to(OsStr::new("-"));
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(String::from_utf8(o.stdout.clone()).unwrap(), section);
    assert!(stderr(&o).contains("X_u"), "{}", stderr(&o));
    assert!(!root().join("-").exists(), "no file named '-'");
}

/// Every file under `dir` with its bytes, by path relative to `dir`.
fn snapshot(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Whether `path` is a symbolic link (not followed).
fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path)
        .unwrap()
        .file_type()
        .is_symlink()
}

/// Sorted names in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn turning_circle() -> PathBuf {
    root().join("data/scenarios/turning-circle.toml")
}

/// `acutus run SCENARIO -o DIR -q` with `extra` arguments.
fn run_into(scenario: &Path, dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        OsStr::new("run"),
        scenario.as_os_str(),
        OsStr::new("-o"),
        dir.as_os_str(),
        OsStr::new("-q"),
    ];
    args.extend(extra.iter().map(OsStr::new));
    acutus(args)
}

/// The case names of `dir/summary.json` and the `.csv` files of `dir`, which a whole run
/// makes equal.
fn summary_cases_and_csvs(dir: &Path) -> (Vec<String>, Vec<String>) {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let mut cases: Vec<String> = summary["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["csv"].as_str().unwrap().to_owned())
        .collect();
    cases.sort();
    let csvs = names(dir)
        .into_iter()
        .filter(|n| n.ends_with(".csv"))
        .collect();
    (cases, csvs)
}

#[test]
fn a_diverging_rerun_of_a_sweep_keeps_the_previous_result_whole_beside_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("tc");
    let o = run_into(&turning_circle(), &dir, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (cases, csvs) = summary_cases_and_csvs(&dir);
    assert_eq!(cases.len(), 7);
    assert_eq!(cases, csvs);
    let before = snapshot(&dir);

    // The same sweep with a step so large that its cases diverge: the previous result stays
    // byte for byte, and the diverged run (its series, no summary) is DIR/failed/ beside it,
    // not its series among the old summary and CSVs.
    let o = run_into(&turning_circle(), &dir, &["--dt", "2.5"]);
    let err = stderr(&o);
    assert_eq!(code(&o), 1, "{err}");
    assert!(err.contains("the previous result in"), "{err}");
    assert!(err.contains("failed"), "{err}");
    let failed = dir.join("failed");
    let mut diverged: Vec<String> = cases
        .iter()
        .map(|c| c.replace(".csv", ".diverged.csv"))
        .collect();
    diverged.sort();
    assert_eq!(
        names(&failed),
        diverged,
        "the diverged run alone, no summary"
    );
    std::fs::remove_dir_all(&failed).unwrap();
    assert_eq!(snapshot(&dir), before, "the previous result changed");
    // Beside the directory: only its lock, no staging of the finished run.
    assert_eq!(names(tmp.path()), [".tc.lock", "tc"].map(String::from));

    // A second failure replaces the first failed/; a success then replaces the lot.
    let o = run_into(&turning_circle(), &dir, &["--dt", "2.5"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let o = run_into(&turning_circle(), &dir, &["--dt", "2.5"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(names(&failed), diverged);
    let o = run_into(&turning_circle(), &dir, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (cases, csvs) = summary_cases_and_csvs(&dir);
    assert_eq!(cases, csvs);
    assert!(!failed.exists(), "failed/ went with the old result");

    // Into a new directory a diverged run is the directory itself.
    let fresh = tmp.path().join("fresh");
    let o = run_into(&turning_circle(), &fresh, &["--dt", "2.5"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(names(&fresh), diverged);
}

/// A temporary directory holding `tc/`, a completed run of the turning circles, and that run's
/// files.
fn previous_sweep() -> (
    tempfile::TempDir,
    PathBuf,
    std::collections::BTreeMap<String, Vec<u8>>,
) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("tc");
    let o = run_into(&turning_circle(), &dir, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let before = snapshot(&dir);
    (tmp, dir, before)
}

/// Spawns `acutus run` of the turning circles at a small step (seconds of work) into `dir`.
fn spawn_slow_sweep(dir: &Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_acutus"))
        .args([
            OsStr::new("run"),
            turning_circle().as_os_str(),
            OsStr::new("-o"),
        ])
        .arg(dir)
        .args(["-q", "--dt", "0.001"])
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn a_sweep_killed_mid_run_leaves_the_previous_result_byte_identical() {
    let (tmp, dir, before) = previous_sweep();

    for signal in [libc::SIGKILL, libc::SIGTERM, libc::SIGINT] {
        let mut child = spawn_slow_sweep(&dir);
        let staging = tmp.path().join(format!(".tc.staging-{}", child.id()));
        // Until the first case's CSV is complete in the staging directory.
        let t0 = std::time::Instant::now();
        loop {
            let done = std::fs::read_dir(&staging).ok().is_some_and(|d| {
                d.filter_map(Result::ok).any(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.ends_with(".csv") && !n.starts_with('.')
                })
            });
            if done {
                break;
            }
            assert!(
                child.try_wait().unwrap().is_none(),
                "the sweep ended before a CSV was seen"
            );
            assert!(
                t0.elapsed().as_secs() < 60,
                "no CSV in {}",
                staging.display()
            );
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        // SAFETY: kill(2) on the id of a child that has not been waited for.
        assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
        let status = child.wait().unwrap();
        assert!(!status.success(), "{signal}: {status:?}");
        assert_eq!(
            snapshot(&dir),
            before,
            "signal {signal}: the previous result changed"
        );
        assert!(staging.is_dir(), "the dead run's staging directory is left");
    }

    // The next run removes what the dead ones left and replaces the result.
    let o = run_into(&turning_circle(), &dir, &["--dt", "0.02"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(names(tmp.path()), [".tc.lock", "tc"].map(String::from));
    let (cases, csvs) = summary_cases_and_csvs(&dir);
    assert_eq!(cases, csvs);
    assert_ne!(snapshot(&dir), before);
}

#[test]
fn a_second_run_into_a_locked_directory_is_exit_2_and_changes_nothing() {
    let (tmp, dir, before) = previous_sweep();

    // The lock a run holds, taken here by the same library function.
    let lock = acutus::output::DirLock::acquire(&dir).unwrap();
    let o = run_into(&turning_circle(), &dir, &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let expected = format!("error: {}: another run is writing it", dir.display());
    assert!(stderr(&o).contains(&expected), "{}", stderr(&o));
    let o = acutus([OsStr::new("plot"), dir.as_os_str()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains(&expected), "{}", stderr(&o));
    assert_eq!(snapshot(&dir), before);
    assert_eq!(names(tmp.path()), [".tc.lock", "tc"].map(String::from));

    // And between two processes: a run started while a slow one writes.
    drop(lock);
    let mut slow = spawn_slow_sweep(&dir);
    let staging = tmp.path().join(format!(".tc.staging-{}", slow.id()));
    while !staging.exists() {
        assert!(slow.try_wait().unwrap().is_none());
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let o = run_into(&turning_circle(), &dir, &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains(&expected), "{}", stderr(&o));
    assert!(slow.wait().unwrap().success());
    let (cases, csvs) = summary_cases_and_csvs(&dir);
    assert_eq!(cases, csvs);
}

#[test]
fn a_directory_that_is_not_a_previous_run_is_refused_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let user = tmp.path().join("mine");
    std::fs::create_dir_all(user.join("plots")).unwrap();
    std::fs::write(user.join("old.csv"), "a,b\n").unwrap();
    std::fs::write(user.join("notes.txt"), "keep me\n").unwrap();
    let before = snapshot(&user);
    let o = run_into(&turning_circle(), &user, &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "error: {}: will not replace it with a new run: it holds \"notes.txt\", which is not a file `acutus run` writes",
            user.display()
        )),
        "{}",
        stderr(&o)
    );
    assert_eq!(snapshot(&user), before);

    // A user's file among a previous run's figures is refused as well, by its path.
    std::fs::remove_file(user.join("notes.txt")).unwrap();
    std::fs::write(user.join("plots/draft.pdf"), "x").unwrap();
    let o = run_into(&turning_circle(), &user, &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("\"plots/draft.pdf\""), "{}", stderr(&o));
    let o = acutus([OsStr::new("plot"), user.as_os_str()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(user.join("plots/draft.pdf").is_file());

    // A file where the directory should be.
    let file = tmp.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let o = run_into(&turning_circle(), &file, &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("it is a file, not a directory"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&file).unwrap(), b"x");

    // A link to a previous run: the run it names is replaced, the link stays.
    let run = tmp.path().join("run");
    let o = run_into(&turning_circle(), &run, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let link = tmp.path().join("link");
    std::os::unix::fs::symlink("run", &link).unwrap();
    let o = run_into(&turning_circle(), &link, &["--dt", "0.02"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(is_link(&link), "the link is kept");
    let (cases, csvs) = summary_cases_and_csvs(&run);
    assert_eq!((cases.len(), cases), (7, csvs));
}
