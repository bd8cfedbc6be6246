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
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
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
