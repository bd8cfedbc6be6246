//! Output: what a run writes and how it is read back for its figures.
//!
//! - [`schema`]: the CSV columns (names, units, order), used by the writer and the figures;
//! - `csv_recorder` ([`CsvRecorder`]): the streaming time series; `atomic` ([`PendingFile`]):
//!   files written under a temporary name and renamed into place on success; [`write_json`]:
//!   the summary;
//! - [`animate`]: an animated GIF of one case's pose over time, from a run directory;
//! - [`plot`]: the figures of a run directory, from `run` (the reader of `summary.json` and
//!   the case CSVs), `figures` (what each scenario kind draws) and `render` (plotters).
//!
//! Of the modules above it, it uses only `config`: the file-name rule (`is_safe_name`, for the
//! names a run directory holds) and the vehicle file (the animation reads it for its outline).
//! The scenario runner uses it to write, the CLI to plot and animate.

pub mod animate;
mod atomic;
mod csv_recorder;
mod figures;
pub mod plot;
mod render;
mod replace;
mod run;
pub mod schema;

pub use atomic::{PendingFile, write_file};
pub use csv_recorder::CsvRecorder;
pub use replace::{DirKind, DirLock, FAILED_DIR, Outcome, Staging, replace_dir};
pub use run::RunDataError;
pub use schema::STATE_COLUMNS;

use std::path::PathBuf;

/// A failure to write results.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// An I/O operation on an output path failed.
    #[error("{}: cannot {action}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// What was being done ("create", "write", "rename to ...").
        action: String,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A file of a run's output directory reads but does not hold what `acutus run` writes
    /// (`acutus plot`).
    #[error("{}: cannot {action}", path.display())]
    Run {
        /// `summary.json` or the case CSV.
        path: PathBuf,
        /// What was being done ("read as a time series", "plot").
        action: &'static str,
        /// What is wrong with the data.
        source: RunDataError,
    },
    /// The plotting backend failed to draw a figure.
    #[error("{}: cannot draw", path.display())]
    Draw {
        /// The figure's file.
        path: PathBuf,
        /// The backend's error.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A case or scenario name that is not a plain file stem, so its files would not stay
    /// inside the output directory (or would be hidden).
    #[error(
        "{}: cannot write files named after {name:?}: a name must be letters, digits, '_', '-' and '.', not starting with '.'",
        dir.display()
    )]
    UnsafeName {
        /// The output directory.
        dir: PathBuf,
        /// The name given.
        name: String,
    },
    /// A time window of the figures (`--from`, `--to`) that is not finite, not ordered, not
    /// within the run, or holds no sample.
    #[error("{flag} must be {constraint}, got {value}")]
    Window {
        /// The flag (`--from`, `--to`).
        flag: &'static str,
        /// What it must be.
        constraint: String,
        /// The value given, in s.
        value: f64,
    },
    /// An option of `acutus animate` is out of range.
    #[error("{option} = {value}: {constraint}")]
    BadOption {
        /// The option (`--speed`).
        option: &'static str,
        /// The value given (cut to about 80 characters).
        value: String,
        /// What it must be.
        constraint: String,
    },
    /// `--case` names no case of the run.
    #[error("{}: no case {case:?}; the run's cases are: {cases}", summary.display())]
    UnknownCase {
        /// The run's `summary.json`.
        summary: PathBuf,
        /// The name given (cut to about 80 characters).
        case: String,
        /// The run's case names, comma-separated.
        cases: String,
    },
    /// An output file's path names something that is not a regular file (a directory, a
    /// device, a FIFO): it is not replaced ([`write_file`]).
    #[error(
        "{}: cannot write the output there: it is {what}, not a regular file (`-o -` writes to standard output)",
        path.display()
    )]
    NotRegularFile {
        /// The path given.
        path: PathBuf,
        /// What it is ("a directory", "a character device", "a FIFO").
        what: &'static str,
    },
    /// Another run holds the lock of the output directory ([`DirLock`]).
    #[error(
        "{}: another run is writing it (it holds {}); wait for it to end or choose another directory",
        dir.display(),
        lock.display()
    )]
    Busy {
        /// The output directory.
        dir: PathBuf,
        /// Its lock file.
        lock: PathBuf,
    },
    /// An output directory that a run will not replace, lest a user's file be lost with it
    /// ([`replace_dir`]).
    #[error("{}: will not replace it with a new run: {reason}", dir.display())]
    Unreplaceable {
        /// The output directory.
        dir: PathBuf,
        /// Why: what it holds or is.
        reason: String,
    },
    /// A row handed to the [`CsvRecorder`] does not fit its header.
    #[error("{}: cannot write a row of {numbers} numbers under {columns} columns", path.display())]
    RowWidth {
        /// The file being written.
        path: PathBuf,
        /// The numbers in the row.
        numbers: usize,
        /// The columns of the header.
        columns: usize,
    },
}

impl OutputError {
    pub(crate) fn io(
        path: impl Into<PathBuf>,
        action: impl Into<String>,
        source: std::io::Error,
    ) -> Self {
        OutputError::Io {
            path: path.into(),
            action: action.into(),
            source,
        }
    }
}

/// Writes `value` as pretty JSON to `path` atomically.
pub fn write_json(path: &std::path::Path, value: &serde_json::Value) -> Result<(), OutputError> {
    use std::io::Write;
    let (pending, file) = PendingFile::create(path)?;
    let mut w = std::io::BufWriter::new(file);
    serde_json::to_writer_pretty(&mut w, value)
        .map_err(|e| OutputError::io(pending.temp_path(), "write", e.into()))?;
    w.write_all(b"\n")
        .and_then(|_| w.flush())
        .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
    drop(w);
    pending.commit()
}
