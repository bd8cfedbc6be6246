//! A file that only appears under its final name when the writer says it is complete, and
//! [`write_file`], which writes one such file at a user's path: through a symbolic link to its
//! target, never over a device, a directory or a FIFO.

use super::OutputError;
use std::fs::File;
use std::path::{Path, PathBuf};

/// A file being written under a temporary name `.NAME.partial-PID` beside its destination.
/// [`PendingFile::commit`] renames it into place (atomic on POSIX file systems); dropping it
/// uncommitted deletes the temporary file, so an interrupted or failed run never leaves a
/// truncated file under the final name and never replaces a previous run's result.
#[derive(Debug)]
pub struct PendingFile {
    temp: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl PendingFile {
    /// Creates the temporary file for `dest` and returns it with the open handle.
    pub fn create(dest: &Path) -> Result<(Self, File), OutputError> {
        let name = dest
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("output");
        let temp = dest.with_file_name(format!(".{name}.partial-{}", std::process::id()));
        let file = File::create(&temp).map_err(|e| OutputError::io(&temp, "create", e))?;
        Ok((
            Self {
                temp,
                dest: dest.to_path_buf(),
                done: false,
            },
            file,
        ))
    }

    /// The temporary path being written.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// The final path.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Renames the temporary file to its destination.
    pub fn commit(self) -> Result<(), OutputError> {
        let dest = self.dest.clone();
        self.commit_as(&dest)
    }

    /// Renames the temporary file to another final name (used to keep a failed run's CSV under
    /// a name that says it failed).
    pub fn commit_as(mut self, dest: &Path) -> Result<(), OutputError> {
        std::fs::rename(&self.temp, dest)
            .map_err(|e| OutputError::io(&self.temp, format!("rename to {}", dest.display()), e))?;
        self.done = true;
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// The most symbolic links [`write_file`] follows (Linux's own limit, `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// Writes `bytes` to the file `path` atomically ([`PendingFile`] beside it) and returns the
/// path written: `path` itself, or, when `path` is a symbolic link (a chain of them), the
/// file it points to, which is then replaced beside its target while the link stays. A path
/// that names something other than a regular file (a directory, a device such as
/// `/dev/stdout` or `/dev/null`, a FIFO, a socket) is refused with
/// [`OutputError::NotRegularFile`] and nothing is written: renaming over it would replace the
/// node with a file.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<PathBuf, OutputError> {
    use std::io::Write;
    let dest = regular_file_target(path)?;
    let (pending, mut file) = PendingFile::create(&dest)?;
    file.write_all(bytes)
        .and_then(|_| file.sync_all())
        .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
    drop(file);
    pending.commit()?;
    Ok(dest)
}

/// The regular file that writing to `path` means: `path` with its symbolic links followed
/// (relative targets from the link's directory). A missing file is fine (it will be created);
/// anything else that is not a regular file is [`OutputError::NotRegularFile`].
fn regular_file_target(path: &Path) -> Result<PathBuf, OutputError> {
    // What the path finally names, through every link (also the kernel's own links, such as
    // /dev/stdout → /proc/self/fd/1 → a pipe or a terminal, which read_link cannot follow).
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => {
            return Err(OutputError::NotRegularFile {
                path: path.to_path_buf(),
                what: file_kind(&m.file_type()),
            });
        }
        Ok(_) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(OutputError::io(path, "inspect", e)),
    }
    let mut at = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        let meta = match std::fs::symlink_metadata(&at) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(at),
            Err(e) => return Err(OutputError::io(&at, "inspect", e)),
        };
        let kind = meta.file_type();
        if kind.is_file() {
            return Ok(at);
        }
        if !kind.is_symlink() {
            return Err(OutputError::NotRegularFile {
                path: path.to_path_buf(),
                what: file_kind(&kind),
            });
        }
        let link = std::fs::read_link(&at).map_err(|e| OutputError::io(&at, "read link", e))?;
        at = match at.parent() {
            Some(parent) => parent.join(link),
            None => link,
        };
    }
    Err(OutputError::io(
        path,
        "follow its links",
        std::io::Error::other(format!("more than {MAX_LINKS} symbolic links")),
    ))
}

/// What a file system node that is neither a regular file nor a link is, for messages.
fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn nothing_appears_until_commit_and_drop_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("a.csv");
        std::fs::write(&dest, "previous\n").unwrap();
        {
            let (p, mut f) = PendingFile::create(&dest).unwrap();
            f.write_all(b"half").unwrap();
            assert!(p.temp_path().exists());
        }
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "previous\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let (p, mut f) = PendingFile::create(&dest).unwrap();
        f.write_all(b"new\n").unwrap();
        drop(f);
        p.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "new\n");
    }
}
