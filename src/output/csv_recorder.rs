//! Streaming CSV time series: one row per output sample, written as the run goes, so memory
//! does not grow with run length. The header's names come from [`super::schema`]; the values
//! of each row are the caller's (`scenario`'s recorder), in the same order.

use super::schema::STATE_COLUMNS;
use super::{OutputError, PendingFile};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes rows of numbers under a header to a [`PendingFile`]. Floats are written in the
/// shortest form that reads back to the same f64 (`ryu`: `0.0`, `-0.0`, `0.1`, `1e21`,
/// `5e-324`; `inf`, `-inf` and `NaN` for the non-finite values), comma-separated, each row ended
/// by `\n`.
///
/// The header goes through the `csv` crate, which quotes a column name where CSV needs it. The
/// rows take a shorter path: a number never contains a comma, a quote or a line break, so the
/// `csv` crate's per-field quoting checks can only ever decide "no quotes", and each row is
/// formatted into one reused byte buffer and handed to the buffered file in one piece. Each
/// column keeps the text of its previous value: a value bit-for-bit equal to it (a held
/// voltage, a fixed rudder, a rotor at rest) is copied instead of formatted again. The bytes
/// are those the `csv` crate writes for the same row (its serializer formats floats with the
/// same `ryu` function); a test compares the two on awkward values and on whole runs.
pub struct CsvRecorder {
    writer: BufWriter<File>,
    pending: PendingFile,
    width: usize,
    rows: u64,
    /// The row being formatted (reused: no allocation per row once it has grown to a row).
    line: Vec<u8>,
    floats: ryu::Buffer,
    /// Per column, the previous value and its text.
    previous: Vec<Formatted>,
}

/// A number and its text (`ryu` never needs more than 24 bytes).
#[derive(Clone, Copy)]
struct Formatted {
    bits: u64,
    len: u8,
    text: [u8; 24],
}

impl Formatted {
    /// No value yet (`len` 0: never matches, every number's text has at least one byte).
    const EMPTY: Self = Self {
        bits: 0,
        len: 0,
        text: [0; 24],
    };
}

impl std::fmt::Debug for CsvRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvRecorder")
            .field("dest", &self.pending.dest())
            .field("rows", &self.rows)
            .finish()
    }
}

/// Bytes of the output buffer between the recorder and the file.
const FILE_BUFFER_BYTES: usize = 1 << 16;

impl CsvRecorder {
    /// Opens `dest` (under a temporary name) and writes the header: [`STATE_COLUMNS`] followed
    /// by `extra` columns.
    pub fn create<S: AsRef<str>>(dest: &Path, extra: &[S]) -> Result<Self, OutputError> {
        let (pending, file) = PendingFile::create(dest)?;
        let mut writer = BufWriter::with_capacity(FILE_BUFFER_BYTES, file);
        let header = STATE_COLUMNS
            .iter()
            .copied()
            .chain(extra.iter().map(|s| s.as_ref()));
        let mut names = csv::Writer::from_writer(Vec::new());
        names
            .write_record(header)
            .map_err(|e| OutputError::io(pending.temp_path(), "write", e.into()))?;
        let names = names
            .into_inner()
            .map_err(|e| OutputError::io(pending.temp_path(), "write", e.into_error()))?;
        writer
            .write_all(&names)
            .map_err(|e| OutputError::io(pending.temp_path(), "write", e))?;
        let width = STATE_COLUMNS.len() + extra.len();
        Ok(Self {
            writer,
            pending,
            width,
            rows: 0,
            // Up to 24 bytes per number and its comma.
            line: Vec::with_capacity(24 * width + 1),
            floats: ryu::Buffer::new(),
            previous: vec![Formatted::EMPTY; width],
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

    /// Writes one row; `row.len()` must equal [`CsvRecorder::width`] (else an error, and
    /// nothing is written).
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), OutputError> {
        if row.len() != self.width {
            return Err(OutputError::RowWidth {
                path: self.pending.temp_path().to_path_buf(),
                numbers: row.len(),
                columns: self.width,
            });
        }
        self.line.clear();
        for (k, (v, prev)) in row.iter().zip(self.previous.iter_mut()).enumerate() {
            if k > 0 {
                self.line.push(b',');
            }
            let bits = v.to_bits();
            if prev.len == 0 || prev.bits != bits {
                let text = self.floats.format(*v).as_bytes();
                prev.bits = bits;
                prev.len = text.len() as u8;
                prev.text[..text.len()].copy_from_slice(text);
            }
            self.line
                .extend_from_slice(&prev.text[..usize::from(prev.len)]);
        }
        self.line.push(b'\n');
        self.writer
            .write_all(&self.line)
            .map_err(|e| OutputError::io(self.pending.temp_path(), "write", e))?;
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
