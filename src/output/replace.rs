//! Replacing a whole output directory at once. A run is written into a staging directory beside
//! its target, `.NAME.staging-PID`, and swapped in only when it has ended; a lock file beside
//! the target, `.NAME.lock`, keeps a second run out meanwhile. So `DIR` always holds one run
//! entire: the previous one, or the new one, never a mix, whatever kills the process. A run
//! that failed in a way its files document (a divergence) does not replace a previous one: it
//! goes to `DIR/failed/` beside it ([`Outcome::KeepFailed`]).
//!
//! The swap is one `renameat2(RENAME_EXCHANGE)` on Linux (the target and the staging directory
//! trade names in one atomic step, then the old run is removed under the staging name). Where
//! the exchange is not available (another system, or a file system without it), the old run is
//! renamed to `.NAME.old-PID`, the staging directory to `NAME`, and the old run removed; a
//! crash between the two renames leaves `NAME` missing (or empty) and the old run under
//! `.NAME.old-PID`, which the next run into `NAME` renames back before it starts.

use super::OutputError;
use std::fs::File;
use std::path::{Path, PathBuf};

/// What a directory may hold to be replaced: only what a run of that kind writes, so that no
/// file a user put there is deleted with the old run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum DirKind {
    /// The directory of `acutus run`: `summary.json`, `*.csv` (also `*.diverged.csv`), a
    /// `plots/` of `*.png` and `*.svg`, `animation*.gif` (of `acutus animate`), a `failed/` run
    /// ([`Outcome::KeepFailed`]), and the temporary files of a killed run
    /// (`.*.partial-*`, `.plots.staging-*`, `.plots.old-*`).
    Run,
    /// The `failed/` subdirectory of a run directory ([`Outcome::KeepFailed`]): what a run
    /// writes, without a `failed/` of its own.
    Failed,
    /// The directory of `acutus reproduce`: `report.md`, and `icinco2019/` and `corrected/`
    /// whose every entry is a [`DirKind::Run`] directory.
    Reproduce,
    /// A run's `plots/`: `*.png`, `*.svg` and temporary files.
    Plots,
}

/// A lock on an output directory, held until dropped: `std::fs::File::try_lock` on the file
/// `.NAME.lock` beside the directory `NAME`. The lock file is created if missing and never
/// removed (removing it would let a second run lock a new file while a first still holds the
/// old one); it stays empty.
#[derive(Debug)]
pub struct DirLock {
    target: PathBuf,
    shown: PathBuf,
    _file: File,
}

impl DirLock {
    /// Locks the directory `dir` (created, with its parents, if missing; a symbolic link is
    /// followed to the directory it names). Another holder of the lock is
    /// [`OutputError::Busy`]; a `dir` that is a file is [`OutputError::Unreplaceable`].
    pub fn acquire(dir: &Path) -> Result<Self, OutputError> {
        let target = resolve(dir)?;
        let (parent, name) = split(&target, dir)?;
        let lock = parent.join(format!(".{name}.lock"));
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock)
            .map_err(|e| OutputError::io(&lock, "create the lock file", e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutputError::Busy {
                    dir: dir.to_path_buf(),
                    lock,
                });
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(OutputError::io(&lock, "lock", e));
            }
        }
        Ok(Self {
            target,
            shown: dir.to_path_buf(),
            _file: file,
        })
    }

    /// The directory locked, its links resolved.
    pub fn dir(&self) -> &Path {
        &self.target
    }

    /// Starts replacing the locked directory with a new one of `kind` (see [`Staging`]).
    pub fn stage(&self, kind: DirKind) -> Result<Staging, OutputError> {
        Staging::begin(&self.target, &self.shown, kind)
    }
}

/// A directory being written in place of another: `.NAME.staging-PID` beside the target `NAME`.
/// [`Staging::commit`] swaps it in; dropping it uncommitted removes it, leaving the target as it
/// was. Its creator must keep others out of the target meanwhile ([`DirLock`]).
#[derive(Debug)]
pub struct Staging {
    staging: PathBuf,
    target: PathBuf,
    done: bool,
}

impl Staging {
    /// Cleans what dead runs left beside `target` (`.NAME.staging-*`, and `.NAME.old-*`, which
    /// is renamed back to `NAME` when a swap stopped half-way), checks that `target` holds only
    /// what a run of `kind` writes ([`OutputError::Unreplaceable`] otherwise, naming `shown`)
    /// and creates the empty staging directory. `target` need not exist.
    pub(crate) fn begin(target: &Path, shown: &Path, kind: DirKind) -> Result<Self, OutputError> {
        let (parent, name) = split(target, shown)?;
        clean_leftovers(parent, name, target)?;
        if let Some(entry) = foreign_entry(target, kind)? {
            let entry = crate::math::cut(&entry);
            return Err(OutputError::Unreplaceable {
                dir: shown.to_path_buf(),
                reason: format!(
                    "it holds {entry:?}, which is not a file {} writes (choose a new or empty directory, or move the file away)",
                    kind.writer()
                ),
            });
        }
        let staging = parent.join(format!(".{name}.staging-{}", std::process::id()));
        std::fs::create_dir(&staging)
            .map_err(|e| OutputError::io(&staging, "create directory", e))?;
        Ok(Self {
            staging,
            target: target.to_path_buf(),
            done: false,
        })
    }

    /// The staging directory, to write the new run into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Swaps the staging directory in as the target and removes the old one.
    pub fn commit(mut self) -> Result<(), OutputError> {
        if !self.target.exists() {
            std::fs::rename(&self.staging, &self.target).map_err(|e| {
                OutputError::io(
                    &self.staging,
                    format!("rename to {}", self.target.display()),
                    e,
                )
            })?;
        } else if exchange(&self.staging, &self.target).is_ok() {
            // The staging name now holds the old directory.
            let _ = std::fs::remove_dir_all(&self.staging);
        } else {
            swap_by_renames(&self.staging, &self.target)?;
        }
        self.done = true;
        Ok(())
    }
}

impl Staging {
    /// Keeps a failed run without losing the previous one: a missing or empty target is
    /// replaced ([`Staging::commit`]); otherwise the staging directory becomes
    /// `TARGET/failed/` (a `failed/` already there, an earlier failure, is removed first) and
    /// the previous run's files stay as they were. Returns where the failed run now is.
    pub fn keep_failed(self) -> Result<PathBuf, OutputError> {
        let empty = match std::fs::read_dir(&self.target) {
            Ok(mut entries) => entries.next().is_none(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => true,
            Err(e) => return Err(OutputError::io(&self.target, "list", e)),
        };
        let target = self.target.clone();
        if empty {
            self.commit()?;
            return Ok(target);
        }
        let mut this = self;
        let failed = target.join(FAILED_DIR);
        if failed.exists() {
            remove_tree(&failed)?;
        }
        std::fs::rename(&this.staging, &failed).map_err(|e| {
            OutputError::io(&this.staging, format!("rename to {}", failed.display()), e)
        })?;
        this.done = true;
        Ok(failed)
    }
}

/// Where no atomic exchange is available: renames `target` to `.NAME.old-PID`, `staging` to
/// `target`, and removes the old directory. A crash between the two renames is recovered by
/// the next [`Staging::begin`] on `target`.
fn swap_by_renames(staging: &Path, target: &Path) -> Result<(), OutputError> {
    let (parent, name) = split(target, target)?;
    let old = parent.join(format!(".{name}.old-{}", std::process::id()));
    std::fs::rename(target, &old)
        .map_err(|e| OutputError::io(target, format!("rename to {}", old.display()), e))?;
    if let Err(e) = std::fs::rename(staging, target) {
        let _ = std::fs::rename(&old, target);
        return Err(OutputError::io(
            staging,
            format!("rename to {}", target.display()),
            e,
        ));
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// What becomes of a staged directory once its writer has ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// It replaces the target (a completed run).
    Replace,
    /// It is a failed run whose files say why (a divergence's `<case>.diverged.csv`): it
    /// replaces an empty or missing target, and otherwise goes to `TARGET/failed/` (replacing a
    /// `failed/` there), so that the previous result stays whole beside it
    /// ([`Staging::keep_failed`]).
    KeepFailed,
    /// It is removed, and the target stays as it was.
    Discard,
}

/// Replaces the directory `dir` with what `write` puts into a staging directory, under the
/// lock of `dir` ([`DirLock`], [`Staging`]): `write` gets the staging path, and `outcome` says
/// from its result what becomes of the staging directory ([`Outcome`]).
pub fn replace_dir<T, E: From<OutputError>>(
    dir: &Path,
    kind: DirKind,
    write: impl FnOnce(&Path) -> Result<T, E>,
    outcome: impl FnOnce(&Result<T, E>) -> Outcome,
) -> Result<T, E> {
    let lock = DirLock::acquire(dir)?;
    let staging = lock.stage(kind)?;
    let result = write(staging.path());
    match outcome(&result) {
        Outcome::Replace => staging.commit()?,
        Outcome::KeepFailed => {
            staging.keep_failed()?;
        }
        Outcome::Discard => {}
    }
    result
}

/// The subdirectory of a run directory that holds a later run which failed
/// ([`Outcome::KeepFailed`]).
pub const FAILED_DIR: &str = "failed";

impl DirKind {
    /// The command whose files the kind holds, for messages.
    fn writer(self) -> &'static str {
        match self {
            DirKind::Run | DirKind::Failed | DirKind::Plots => "`acutus run`",
            DirKind::Reproduce => "`acutus reproduce`",
        }
    }
}

/// `dir` with its links followed, as an absolute path; created if missing.
fn resolve(dir: &Path) -> Result<PathBuf, OutputError> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(OutputError::Unreplaceable {
                dir: dir.to_path_buf(),
                reason: "it is a file, not a directory".into(),
            });
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(dir).is_ok() {
                return Err(OutputError::Unreplaceable {
                    dir: dir.to_path_buf(),
                    reason: "it is a symbolic link to nothing".into(),
                });
            }
            std::fs::create_dir_all(dir)
                .map_err(|e| OutputError::io(dir, "create directory", e))?;
        }
        Err(e) => return Err(OutputError::io(dir, "inspect", e)),
    }
    std::fs::canonicalize(dir).map_err(|e| OutputError::io(dir, "resolve", e))
}

/// The parent directory and the name of `target` (absolute), or an error naming `shown`.
fn split<'p>(target: &'p Path, shown: &Path) -> Result<(&'p Path, &'p str), OutputError> {
    match (target.parent(), target.file_name().and_then(|n| n.to_str())) {
        (Some(parent), Some(name)) => Ok((parent, name)),
        _ => Err(OutputError::Unreplaceable {
            dir: shown.to_path_buf(),
            reason: "it has no parent directory to stage a run in, or a name that is not UTF-8"
                .into(),
        }),
    }
}

/// Removes the staging directories of dead runs beside `target` and recovers an old run that
/// a half-done swap left as `.NAME.old-PID`.
fn clean_leftovers(parent: &Path, name: &str, target: &Path) -> Result<(), OutputError> {
    let staging = format!(".{name}.staging-");
    let old = format!(".{name}.old-");
    let entries = match std::fs::read_dir(parent) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::io(parent, "list", e)),
    };
    for entry in entries {
        let entry = entry.map_err(|e| OutputError::io(parent, "list", e))?;
        let file_name = entry.file_name();
        let Some(n) = file_name.to_str() else {
            continue;
        };
        let path = entry.path();
        if n.starts_with(&staging) {
            remove_tree(&path)?;
        } else if n.starts_with(&old) {
            let target_empty = std::fs::read_dir(target).map_or(true, |mut d| d.next().is_none());
            if target_empty {
                let _ = std::fs::remove_dir(target);
                std::fs::rename(&path, target).map_err(|e| {
                    OutputError::io(&path, format!("rename to {}", target.display()), e)
                })?;
            } else {
                remove_tree(&path)?;
            }
        }
    }
    Ok(())
}

/// Removes a directory tree (or file) left by a dead run; already gone is fine.
fn remove_tree(path: &Path) -> Result<(), OutputError> {
    let r = if path.is_dir() {
        std::fs::remove_dir_all(path)
    } else {
        std::fs::remove_file(path)
    };
    match r {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(OutputError::io(path, "remove (left by a run that died)", e))
        }
        _ => Ok(()),
    }
}

/// The first entry of `dir` (missing: none) that a run of `kind` does not write, if any, by
/// its path relative to `dir`.
fn foreign_entry(dir: &Path, kind: DirKind) -> Result<Option<String>, OutputError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(OutputError::io(dir, "list", e)),
    };
    let mut names = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| OutputError::io(dir, "list", e))?;
        let kind_of = entry
            .file_type()
            .map_err(|e| OutputError::io(entry.path(), "inspect", e))?;
        names.push((entry.file_name(), kind_of));
    }
    names.sort_by(|a, b| a.0.cmp(&b.0));
    for (file_name, ft) in names {
        let Some(n) = file_name.to_str() else {
            return Ok(Some(file_name.to_string_lossy().into_owned()));
        };
        let temporary = n.starts_with('.')
            && (n.contains(".partial-")
                || n.starts_with(".plots.staging-")
                || n.starts_with(".plots.old-"));
        let ok = temporary
            || match kind {
                DirKind::Run => {
                    (ft.is_file()
                        && (n == "summary.json"
                            || n.ends_with(".csv")
                            || (n.starts_with("animation") && n.ends_with(".gif"))))
                        || (ft.is_dir() && n == FAILED_DIR && {
                            let inner = foreign_entry(&dir.join(n), DirKind::Failed)?;
                            if let Some(inner) = inner {
                                return Ok(Some(format!("{n}/{inner}")));
                            }
                            true
                        })
                        || (ft.is_dir() && n == "plots" && {
                            let inner = foreign_entry(&dir.join(n), DirKind::Plots)?;
                            if let Some(inner) = inner {
                                return Ok(Some(format!("{n}/{inner}")));
                            }
                            true
                        })
                }
                DirKind::Failed => {
                    ft.is_file() && (n == "summary.json" || n.ends_with(".csv"))
                        || (ft.is_dir() && n == "plots" && {
                            let inner = foreign_entry(&dir.join(n), DirKind::Plots)?;
                            if let Some(inner) = inner {
                                return Ok(Some(format!("{n}/{inner}")));
                            }
                            true
                        })
                }
                DirKind::Plots => ft.is_file() && (n.ends_with(".png") || n.ends_with(".svg")),
                DirKind::Reproduce => {
                    (ft.is_file() && n == "report.md")
                        || (ft.is_dir() && (n == "icinco2019" || n == "corrected") && {
                            for run in std::fs::read_dir(dir.join(n))
                                .map_err(|e| OutputError::io(dir.join(n), "list", e))?
                            {
                                let run =
                                    run.map_err(|e| OutputError::io(dir.join(n), "list", e))?;
                                let rn = run.file_name().to_string_lossy().into_owned();
                                if !run.path().is_dir() {
                                    return Ok(Some(format!("{n}/{rn}")));
                                }
                                if let Some(inner) = foreign_entry(&run.path(), DirKind::Run)? {
                                    return Ok(Some(format!("{n}/{rn}/{inner}")));
                                }
                            }
                            true
                        })
                }
            };
        if !ok {
            return Ok(Some(n.to_owned()));
        }
    }
    Ok(None)
}

/// Swaps the names of two directories in one atomic step (`renameat2(RENAME_EXCHANGE)`).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes())
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))
    };
    let (a, b) = (c(a)?, c(b)?);
    // SAFETY: both paths are valid NUL-terminated strings that outlive the call.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// No atomic exchange on this system: the caller falls back to two renames.
#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(path: &Path, text: &str) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    #[test]
    fn a_failed_run_goes_beside_a_previous_one_and_replaces_a_missing_or_empty_target() {
        let tmp = tempfile::tempdir().unwrap();
        for (name, previous) in [
            ("missing", None),
            ("empty", Some(false)),
            ("run", Some(true)),
        ] {
            let target = tmp.path().join(name);
            if let Some(full) = previous {
                std::fs::create_dir(&target).unwrap();
                if full {
                    write(&target.join("summary.json"), "previous");
                    write(&target.join("failed/a.diverged.csv"), "an earlier failure");
                }
            }
            let staging = Staging::begin(&target, &target, DirKind::Run).unwrap();
            write(&staging.path().join("a.diverged.csv"), "failed");
            let kept = staging.keep_failed().unwrap();
            if previous == Some(true) {
                assert_eq!(kept, target.join(FAILED_DIR));
                assert_eq!(
                    std::fs::read_to_string(target.join("summary.json")).unwrap(),
                    "previous"
                );
            } else {
                assert_eq!(kept, target);
            }
            assert_eq!(
                std::fs::read_to_string(kept.join("a.diverged.csv")).unwrap(),
                "failed"
            );
            assert_eq!(std::fs::read_dir(&kept).unwrap().count(), 1, "{name}");
        }
        // Nothing beside the three targets: no staging directory is left.
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 3);
    }

    #[test]
    fn the_two_rename_swap_replaces_the_target_and_leaves_nothing_beside_it() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("run");
        write(&target.join("summary.json"), "old");
        let staging = tmp.path().join(".run.staging-1");
        write(&staging.join("summary.json"), "new");
        swap_by_renames(&staging, &target).unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("summary.json")).unwrap(),
            "new"
        );
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_swap_cut_between_its_renames_is_recovered_and_dead_staging_removed() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("run");
        // A crash after `run` → `.run.old-7` and before `.run.staging-7` → `run`.
        write(&tmp.path().join(".run.old-7/a.csv"), "previous");
        write(&tmp.path().join(".run.staging-7/a.csv"), "unfinished");
        let lock = DirLock::acquire(&target).unwrap();
        assert!(target.is_dir(), "created empty by the lock");
        let staging = lock.stage(DirKind::Run).unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("a.csv")).unwrap(),
            "previous"
        );
        let mut left: Vec<String> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mine = format!(".run.staging-{}", std::process::id());
        assert_eq!(left, [".run.lock", mine.as_str(), "run"]);
        drop(staging);
        assert!(
            !tmp.path().join(mine).exists(),
            "an uncommitted staging is removed"
        );

        // With the target whole, an `.old` is a dead run's and goes.
        write(&tmp.path().join(".run.old-8/b.csv"), "older");
        let staging = lock.stage(DirKind::Run).unwrap();
        write(&staging.path().join("c.csv"), "new");
        staging.commit().unwrap();
        assert!(!tmp.path().join(".run.old-8").exists());
        assert_eq!(
            std::fs::read_to_string(target.join("c.csv")).unwrap(),
            "new"
        );
        assert!(!target.join("a.csv").exists());
    }
}
