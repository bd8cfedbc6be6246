//! The CFD table: one row per CFD run, a single body-frame velocity component imposed, the
//! hydrodynamic wrench measured on the body. The format is specified in the [module
//! docs](super) and in `docs/cfd-table.md`.

use super::EstimateError;
use nalgebra::Vector6;
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The only header a CFD table may have, columns in this order.
pub const CFD_HEADER: [&str; 8] = [
    "axis", "velocity", "x_n", "y_n", "z_n", "k_n_m", "m_n_m", "n_n_m",
];

/// SNAME letters of the force and moment components X, Y, Z (N) and K, M, N (N·m), in the order
/// of ν and τ.
pub const FORCE_LETTERS: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];

/// A body-frame velocity component of ν = [u, v, w, p, q, r] (FRD): surge, sway, heave speed in
/// m/s, roll, pitch, yaw rate in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    /// Surge speed u, m/s.
    U,
    /// Sway speed v, m/s.
    V,
    /// Heave speed w, m/s.
    W,
    /// Roll rate p, rad/s.
    P,
    /// Pitch rate q, rad/s.
    Q,
    /// Yaw rate r, rad/s.
    R,
}

impl Axis {
    /// Every axis in the order of ν.
    pub const ALL: [Axis; 6] = [Axis::U, Axis::V, Axis::W, Axis::P, Axis::Q, Axis::R];

    /// Index j of this component in ν (0 for u … 5 for r).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis of index j in ν, if j < 6.
    pub fn from_index(j: usize) -> Option<Axis> {
        Axis::ALL.get(j).copied()
    }

    /// The SNAME symbol as written in the table's `axis` column: `u`, `v`, `w`, `p`, `q`, `r`.
    pub fn symbol(self) -> &'static str {
        ["u", "v", "w", "p", "q", "r"][self.index()]
    }

    /// The symbol's unit: `m/s` for u, v, w and `rad/s` for p, q, r.
    pub fn unit(self) -> &'static str {
        if self.index() < 3 { "m/s" } else { "rad/s" }
    }

    /// Parses the `axis` column (exactly one of `u v w p q r`, lower case).
    pub fn from_symbol(s: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.symbol() == s)
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// One CFD run: the velocity component `axis` held at `velocity` (every other component of ν
/// zero) and the hydrodynamic wrench measured on the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfdRow {
    /// The imposed velocity component j.
    pub axis: Axis,
    /// ν_j, m/s for u, v, w and rad/s for p, q, r.
    pub velocity: f64,
    /// Force and moment on the body in {b} (FRD), `[X, Y, Z]` in N then `[K, M, N]` in N·m.
    /// A damped body moving forward feels a negative X.
    pub wrench: Vector6<f64>,
}

/// A validated CFD table: at least one row, every number finite.
#[derive(Debug, Clone, PartialEq)]
pub struct CfdTable {
    path: PathBuf,
    rows: Vec<CfdRow>,
}

impl CfdTable {
    /// Reads and validates a CFD table file.
    ///
    /// Errors are [`EstimateError::Io`] when the file cannot be read and [`EstimateError::Table`]
    /// with the 1-based line (the header is line 1 when nothing precedes it; comment lines are
    /// counted) for anything malformed.
    pub fn load(path: &Path) -> Result<Self, EstimateError> {
        let io = |source| EstimateError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let meta = file.metadata().map_err(io)?;
        if meta.is_file() && meta.len() > MAX_TABLE_BYTES {
            return Err(too_large(path, Some(meta.len())));
        }
        Self::from_reader(path, std::io::BufReader::new(file))
    }

    /// Parses a CFD table from any reader; `path` is used in messages (and recorded as the
    /// table's source).
    pub fn from_reader(path: &Path, reader: impl Read) -> Result<Self, EstimateError> {
        let err = |line: Option<u64>, message: String| EstimateError::Table {
            path: path.to_path_buf(),
            line: line.map(|l| l as usize),
            message,
        };
        let mut bytes = Vec::new();
        reader
            .take(MAX_TABLE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|source| EstimateError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        if bytes.len() as u64 > MAX_TABLE_BYTES {
            return Err(too_large(path, None));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = valid.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
            err(Some(line), "not valid UTF-8 text".to_string())
        })?;
        // csv's own comment and blank-line skipping loses the physical line numbers, so those
        // lines are dropped here and each kept line remembers where it came from.
        let (text, physical) = content_lines(&text);
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .trim(csv::Trim::All)
            // Rows of the wrong length are reported below with the expected columns named.
            .flexible(true)
            .from_reader(text.as_bytes());
        let line_of = |p: Option<&csv::Position>| {
            p.and_then(|p| physical.get((p.line() as usize).checked_sub(1)?).copied())
        };
        let expected = CFD_HEADER.join(",");
        let mut record = csv::StringRecord::new();
        let mut header_seen = false;
        let mut header_line = None;
        let mut rows = Vec::new();
        loop {
            match rdr.read_record(&mut record) {
                Ok(true) => {}
                Ok(false) => break,
                // Reading valid UTF-8 from memory with flexible rows leaves little to fail.
                Err(e) => return Err(err(line_of(e.position()), e.to_string())),
            }
            let line = line_of(record.position());
            if !header_seen {
                header_seen = true;
                header_line = line;
                if record.iter().ne(CFD_HEADER) {
                    let got: Vec<&str> = record.iter().collect();
                    return Err(err(
                        line,
                        format!(
                            "header: expected exactly `{expected}`, got `{}`",
                            got.join(",")
                        ),
                    ));
                }
                continue;
            }
            if record.len() != CFD_HEADER.len() {
                return Err(err(
                    line,
                    format!(
                        "expected {} columns ({expected}), got {}",
                        CFD_HEADER.len(),
                        record.len()
                    ),
                ));
            }
            let axis_text = &record[0];
            let axis = Axis::from_symbol(axis_text).ok_or_else(|| {
                err(
                    line,
                    format!(
                        "column axis: expected one of u, v, w, p, q, r, got {}",
                        shown(axis_text)
                    ),
                )
            })?;
            let mut values = [0.0; 7];
            for (k, v) in values.iter_mut().enumerate() {
                let text = &record[k + 1];
                *v = text
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        err(
                            line,
                            format!(
                                "column {}: expected a finite number, got {}",
                                CFD_HEADER[k + 1],
                                shown(text)
                            ),
                        )
                    })?;
            }
            rows.push(CfdRow {
                axis,
                velocity: values[0],
                wrench: Vector6::from_column_slice(&values[1..]),
            });
        }
        if !header_seen {
            return Err(err(
                None,
                format!("empty table: expected the header `{expected}` and one row per CFD run"),
            ));
        }
        if rows.is_empty() {
            return Err(err(
                header_line,
                "no data rows after the header (one row per CFD run is expected)".to_string(),
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            rows,
        })
    }

    /// Builds a table from rows already in memory (for example synthesized from a model);
    /// `path` names the source in messages and in the fitted TOML's header. Every number must
    /// be finite and there must be at least one row.
    pub fn from_rows(path: &Path, rows: Vec<CfdRow>) -> Result<Self, EstimateError> {
        let err = |message: String| EstimateError::Table {
            path: path.to_path_buf(),
            line: None,
            message,
        };
        if rows.is_empty() {
            return Err(err("no rows (one row per CFD run is expected)".into()));
        }
        for (k, row) in rows.iter().enumerate() {
            if !row.velocity.is_finite() {
                return Err(err(format!(
                    "row {k}: column velocity: expected a finite number, got {}",
                    row.velocity
                )));
            }
            if let Some(c) = row.wrench.iter().position(|x| !x.is_finite()) {
                return Err(err(format!(
                    "row {k}: column {}: expected a finite number, got {}",
                    CFD_HEADER[c + 2],
                    row.wrench[c]
                )));
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            rows,
        })
    }

    /// The file (or name) the table came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The rows in file order.
    pub fn rows(&self) -> &[CfdRow] {
        &self.rows
    }
}

/// The largest CSV table read, bytes (16 MiB, some 500 000 rows): a CFD table here, and every
/// table a vehicle file names (`config::load_table`). A larger file is rejected before it is
/// read whole.
pub const MAX_TABLE_BYTES: u64 = 16 << 20;

/// The error for a table beyond [`MAX_TABLE_BYTES`]; `size` is the file's when known.
fn too_large(path: &Path, size: Option<u64>) -> EstimateError {
    EstimateError::Table {
        path: path.to_path_buf(),
        line: None,
        message: format!(
            "must be at most {MAX_TABLE_BYTES} bytes (16 MiB), the limit of a CSV table, got {}",
            size.map_or_else(
                || format!("more than {MAX_TABLE_BYTES} bytes"),
                |s| format!("{s} bytes")
            )
        ),
    }
}

/// The lines that hold data (not blank, not comments: first non-blank character `#`), joined,
/// and the 1-based physical line number of each. A UTF-8 byte-order mark is dropped.
pub(crate) fn content_lines(text: &str) -> (String, Vec<u64>) {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = String::with_capacity(text.len());
    let mut physical = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        out.push_str(line);
        out.push('\n');
        physical.push(k as u64 + 1);
    }
    (out, physical)
}

/// A field as shown in a message: the text itself (cut to [`ECHO_CHARS`](crate::math::ECHO_CHARS)
/// characters), or a description when it is empty.
fn shown(text: &str) -> String {
    if text.is_empty() {
        "an empty field".to_string()
    } else {
        crate::math::cut(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_beyond_the_limit_is_rejected_unread() {
        let endless = std::io::repeat(b'0').take(MAX_TABLE_BYTES + 10);
        let e = CfdTable::from_reader(Path::new("cfd.csv"), endless)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "cfd.csv: must be at most 16777216 bytes (16 MiB), the limit of a CSV table, got \
             more than 16777216 bytes"
        );
    }

    const HEADER: &str = "axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m\n";

    fn parse(text: &str) -> Result<CfdTable, EstimateError> {
        CfdTable::from_reader(Path::new("cfd.csv"), text.as_bytes())
    }

    fn message(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn reads_rows_comments_and_whitespace() {
        let t = parse(&format!(
            "# provenance: test\n{HEADER}# a comment\nu, 1.5, -3, 0, 0.25, 0, 0, 0\nr,-0.5,0,0,0,0,0,2e-1\n"
        ))
        .unwrap();
        assert_eq!(t.rows().len(), 2);
        assert_eq!(t.rows()[0].axis, Axis::U);
        assert_eq!(t.rows()[0].velocity, 1.5);
        assert_eq!(
            t.rows()[0].wrench,
            Vector6::new(-3.0, 0.0, 0.25, 0.0, 0.0, 0.0)
        );
        assert_eq!(t.rows()[1].axis, Axis::R);
        assert_eq!(t.rows()[1].wrench[5], 0.2);
        assert_eq!(t.path(), Path::new("cfd.csv"));
    }

    #[test]
    fn comment_lines_crlf_and_bom_keep_physical_line_numbers() {
        let text = format!(
            "\u{feff}# one\r\n  # indented comment, with \"quote\r\n{}\r\n\r\nu,1,0,0,0,0,0,0\r\nu,oops,0,0,0,0,0,0\r\n",
            CFD_HEADER.join(",")
        );
        assert_eq!(
            message(&text),
            "cfd.csv:6: column velocity: expected a finite number, got oops"
        );
        let mut bytes = format!("{HEADER}u,1,0,0,0,0,0,0\n").into_bytes();
        bytes.extend_from_slice(b"u,\xff,0,0,0,0,0,0\n");
        let e = CfdTable::from_reader(Path::new("cfd.csv"), bytes.as_slice())
            .unwrap_err()
            .to_string();
        assert_eq!(e, "cfd.csv:3: not valid UTF-8 text");
    }

    #[test]
    fn bad_header_names_the_expected_one() {
        let e =
            message("axis,velocity_m_s_or_rad_s,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m\nu,1,0,0,0,0,0,0\n");
        assert_eq!(
            e,
            "cfd.csv:1: header: expected exactly `axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m`, \
             got `axis,velocity_m_s_or_rad_s,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m`"
        );
        // Comment lines are counted: the header is on line 3 here.
        let e = message("# a\n# b\naxis,velocity\n");
        assert!(e.starts_with("cfd.csv:3: header: expected exactly"), "{e}");
    }

    #[test]
    fn bad_axis_and_non_finite_numbers_name_line_column_and_value() {
        let e = message(&format!("{HEADER}u,1,0,0,0,0,0,0\n# c\nx,1,0,0,0,0,0,0\n"));
        assert_eq!(
            e,
            "cfd.csv:4: column axis: expected one of u, v, w, p, q, r, got x"
        );
        let e = message(&format!("{HEADER}u,abc,0,0,0,0,0,0\n"));
        assert_eq!(
            e,
            "cfd.csv:2: column velocity: expected a finite number, got abc"
        );
        for bad in ["inf", "NaN", "-infinity", "1e999"] {
            let e = message(&format!("{HEADER}u,1,0,0,0,0,{bad},0\n"));
            assert_eq!(
                e,
                format!("cfd.csv:2: column m_n_m: expected a finite number, got {bad}")
            );
        }
        let e = message(&format!("{HEADER}u,1,0,,0,0,0,0\n"));
        assert_eq!(
            e,
            "cfd.csv:2: column y_n: expected a finite number, got an empty field"
        );
    }

    #[test]
    fn wrong_column_count_empty_and_header_only_tables() {
        let e = message(&format!("{HEADER}u,1,0,0\n"));
        assert_eq!(
            e,
            "cfd.csv:2: expected 8 columns (axis,velocity,x_n,y_n,z_n,k_n_m,m_n_m,n_n_m), got 4"
        );
        let e = message("# only a comment\n");
        assert!(
            e.starts_with("cfd.csv: empty table: expected the header"),
            "{e}"
        );
        let e = message(HEADER);
        assert_eq!(
            e,
            "cfd.csv:1: no data rows after the header (one row per CFD run is expected)"
        );
        let e = CfdTable::load(Path::new("/nonexistent/cfd.csv"))
            .unwrap_err()
            .to_string();
        // The OS error is the source, printed once by main, not repeated in the message.
        assert_eq!(e, "/nonexistent/cfd.csv: cannot read");
        // So is a reader's.
        struct Failing;
        impl Read for Failing {
            fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
                Err(std::io::Error::other("device gone"))
            }
        }
        let e = CfdTable::from_reader(Path::new("cfd.csv"), Failing).unwrap_err();
        assert_eq!(e.to_string(), "cfd.csv: cannot read");
        let source = std::error::Error::source(&e).map(|s| s.to_string());
        assert_eq!(source.as_deref(), Some("device gone"));
    }

    #[test]
    fn rows_in_memory_are_validated() {
        let row = CfdRow {
            axis: Axis::V,
            velocity: 1.0,
            wrench: Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0),
        };
        let e = CfdTable::from_rows(Path::new("mem"), vec![row])
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "mem: row 0: column y_n: expected a finite number, got NaN"
        );
        assert!(CfdTable::from_rows(Path::new("mem"), vec![]).is_err());
    }
}
