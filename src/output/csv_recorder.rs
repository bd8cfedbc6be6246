//! Streaming CSV time series: one row per output sample, written as the run goes, so memory
//! does not grow with run length.

use super::{OutputError, PendingFile};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// The first 14 columns of every time series, in order (SI units, radians):
/// time; NED position; ZYX Euler angles; body velocities; body rates; ζ (1 in air, 0 in water).
pub const STATE_COLUMNS: [&str; 14] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "zeta",
];

/// Writes rows of numbers under a header to a [`PendingFile`]. Floats are written in the
/// shortest form that reads back to the same f64.
pub struct CsvRecorder {
    writer: csv::Writer<BufWriter<File>>,
    pending: PendingFile,
    width: usize,
    rows: u64,
}

impl std::fmt::Debug for CsvRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvRecorder")
            .field("dest", &self.pending.dest())
            .field("rows", &self.rows)
            .finish()
    }
}

impl CsvRecorder {
    /// Opens `dest` (under a temporary name) and writes the header: [`STATE_COLUMNS`] followed
    /// by `extra` columns.
    pub fn create<S: AsRef<str>>(dest: &Path, extra: &[S]) -> Result<Self, OutputError> {
        let (pending, file) = PendingFile::create(dest)?;
        let mut writer =
            csv::WriterBuilder::new().from_writer(BufWriter::with_capacity(1 << 16, file));
        let header = STATE_COLUMNS
            .iter()
            .copied()
            .chain(extra.iter().map(|s| s.as_ref()));
        writer
            .write_record(header)
            .map_err(|e| OutputError::io(pending.temp_path(), "write", e.into()))?;
        Ok(Self {
            writer,
            pending,
            width: STATE_COLUMNS.len() + extra.len(),
            rows: 0,
        })
    }

    /// Number of columns per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Data rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Writes one row; `row.len()` must equal [`CsvRecorder::width`].
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), OutputError> {
        debug_assert_eq!(row.len(), self.width);
        self.writer
            .serialize(row)
            .map_err(|e| OutputError::io(self.pending.temp_path(), "write", e.into()))?;
        self.rows += 1;
        Ok(())
    }

    fn flush(&mut self) -> Result<(), OutputError> {
        self.writer
            .flush()
            .map_err(|e| OutputError::io(self.pending.temp_path(), "write", e))
    }

    /// Flushes and renames the file to its destination.
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.flush()?;
        self.pending.commit()
    }

    /// Flushes and renames the file to `dest` instead (a failed run's partial series).
    pub fn finish_as(mut self, dest: &Path) -> Result<(), OutputError> {
        self.flush()?;
        self.pending.commit_as(dest)
    }
}
