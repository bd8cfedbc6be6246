//! A file that only appears under its final name when the writer says it is complete.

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
