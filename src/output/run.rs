//! The run reader: a finished run read back from its output directory, `DIR/summary.json` (its
//! `scenario`, `kind`, `vehicle` and `cases[]` with `name`, `csv`, `parameters` and `metrics`) and every
//! case CSV, column by column, by the header names of [`super::schema`]. The figures
//! (`output::figures`) are drawn from what it returns.
//!
//! An unreadable file is an [`OutputError::Io`]; a file that reads but does not hold what
//! `acutus run` writes (not JSON or CSV, a missing key or column, a field that is not a
//! number, no rows) is an [`OutputError::Run`] whose [`RunDataError`] says what is wrong. The
//! names it reads (`scenario`, `cases[].name`, `cases[].csv`) must be plain file names, by the
//! rule `acutus run` writes with ([`is_safe_name`](crate::config::is_safe_name)), so that no
//! figure is written and no CSV read outside the run directory.

use super::OutputError;
use super::schema::{self, ActuatorColumn};
use rayon::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// What makes a file of a run's output directory unusable for the figures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunDataError {
    /// `summary.json` is not JSON.
    #[error(transparent)]
    Json(serde_json::Error),
    /// A key of `summary.json` is missing or of the wrong type.
    #[error("{key}: expected {expected}")]
    Key {
        /// The key's path (`cases[2].csv`).
        key: String,
        /// What it must be ("a string", "an array").
        expected: &'static str,
    },
    /// `summary.json` lists no case.
    #[error("cases: the array is empty")]
    NoCases,
    /// A case CSV is not CSV (a row of the wrong length, text that is not UTF-8).
    #[error(transparent)]
    Csv(csv::Error),
    /// A field of a case CSV is not a number.
    #[error("line {line}, column {column}: not a number: {text:?}")]
    NotANumber {
        /// The line, 1 for the header.
        line: u64,
        /// The column's name.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A case CSV lacks a column a figure needs.
    #[error("no column {column}")]
    MissingColumn {
        /// The column's name.
        column: String,
    },
    /// A case CSV has a header but no row.
    #[error("no rows")]
    NoRows,
    /// A name or file of `summary.json` that would leave the run directory: the scenario's
    /// or a case's `name`, or a case's `csv`, that is not a plain file name
    /// ([`is_safe_name`](crate::config::is_safe_name), the rule `acutus run` writes by).
    #[error(
        "{key} must be a file name inside the run directory (letters, digits, '_', '-' and '.', not starting with '.'), got {value:?}"
    )]
    UnsafeName {
        /// The key's path (`cases[2].name`).
        key: String,
        /// The value read, cut to 80 characters.
        value: String,
    },
    /// `summary.json` names a kind that has no figures.
    #[error("kind {kind:?} has no figures")]
    UnknownKind {
        /// The `kind` read.
        kind: String,
    },
}

/// What was being done with `summary.json` when its data failed.
const READ_SUMMARY: &str = "read as a run summary";
/// What was being done with a case CSV when its data failed.
const READ_SERIES: &str = "read as a time series";

fn data_error(path: &Path, action: &'static str, source: RunDataError) -> OutputError {
    OutputError::Run {
        path: path.to_path_buf(),
        action,
        source,
    }
}

/// A run as read back from its output directory.
pub(crate) struct RunData {
    /// `DIR/summary.json`.
    pub summary: PathBuf,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario kind (`zigzag`, `transition`, …).
    pub kind: String,
    /// The cases, in the summary's order (at least one).
    pub cases: Vec<CaseData>,
}

/// One case of a run: its summary entry and its time series.
pub(crate) struct CaseData {
    /// `cases[].name`.
    pub name: String,
    /// `cases[].parameters` (null when absent).
    pub parameters: Value,
    /// `cases[].metrics` (null when absent).
    pub metrics: Value,
    /// The case CSV.
    pub columns: CaseColumns,
}

/// `DIR/summary.json` of a run, without its case CSVs: what `acutus animate` needs to pick one
/// case before reading only that case's CSV.
pub(crate) struct RunIndex {
    /// `DIR/summary.json`.
    pub summary: PathBuf,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario kind (`zigzag`, `transition`, …).
    pub kind: String,
    /// The vehicle file the run used (`vehicle`), as written (absent in hand-made runs).
    pub vehicle: Option<String>,
    /// The cases, in the summary's order (at least one).
    pub cases: Vec<CaseEntry>,
}

/// One case as `summary.json` lists it.
pub(crate) struct CaseEntry {
    /// `cases[].name`.
    pub name: String,
    /// `DIR/` joined with `cases[].csv`.
    pub csv: PathBuf,
    /// `cases[].parameters` (null when absent).
    pub parameters: Value,
    /// `cases[].metrics` (null when absent).
    pub metrics: Value,
}

impl RunIndex {
    /// Reads `dir/summary.json`.
    pub fn load(dir: &Path) -> Result<Self, OutputError> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| {
            OutputError::io(
                &path,
                "read (is it the output directory of `acutus run`?)",
                e,
            )
        })?;
        let bad = |source| data_error(&path, READ_SUMMARY, source);
        let summary: Value = serde_json::from_str(&text).map_err(|e| bad(RunDataError::Json(e)))?;
        let key_str = |v: &Value, key: &str, at: &str| -> Result<String, OutputError> {
            v.get(key)
                .and_then(Value::as_str)
                .map(str::to_owned)
                .ok_or_else(|| {
                    bad(RunDataError::Key {
                        key: format!("{at}{key}"),
                        expected: "a string",
                    })
                })
        };
        // Figures are named after the scenario and the cases, and the CSVs are read from DIR:
        // none of them may lead out of it.
        let file_name = |v: &Value, key: &str, at: &str| -> Result<String, OutputError> {
            let name = key_str(v, key, at)?;
            if crate::config::is_safe_name(&name) {
                Ok(name)
            } else {
                Err(bad(RunDataError::UnsafeName {
                    key: format!("{at}{key}"),
                    value: crate::math::cut(&name),
                }))
            }
        };
        let scenario = file_name(&summary, "scenario", "")?;
        let kind = key_str(&summary, "kind", "")?;
        let cases = summary
            .get("cases")
            .and_then(Value::as_array)
            .ok_or_else(|| {
                bad(RunDataError::Key {
                    key: "cases".into(),
                    expected: "an array",
                })
            })?;
        if cases.is_empty() {
            return Err(bad(RunDataError::NoCases));
        }
        let mut entries = Vec::with_capacity(cases.len());
        for (i, c) in cases.iter().enumerate() {
            let at = format!("cases[{i}].");
            entries.push(CaseEntry {
                name: file_name(c, "name", &at)?,
                csv: dir.join(file_name(c, "csv", &at)?),
                parameters: c.get("parameters").cloned().unwrap_or(Value::Null),
                metrics: c.get("metrics").cloned().unwrap_or(Value::Null),
            });
        }
        Ok(RunIndex {
            vehicle: summary
                .get("vehicle")
                .and_then(Value::as_str)
                .map(str::to_owned),
            summary: path,
            scenario,
            kind,
            cases: entries,
        })
    }
}

impl RunData {
    /// Reads `dir/summary.json` and every case CSV it names (in parallel).
    pub fn load(dir: &Path) -> Result<Self, OutputError> {
        let index = RunIndex::load(dir)?;
        let columns: Vec<CaseColumns> = index
            .cases
            .par_iter()
            .map(|c| CaseColumns::read(&c.csv))
            .collect::<Result<_, _>>()?;
        let cases = index
            .cases
            .into_iter()
            .zip(columns)
            .map(|(c, columns)| CaseData {
                name: c.name,
                parameters: c.parameters,
                metrics: c.metrics,
                columns,
            })
            .collect();
        Ok(RunData {
            summary: index.summary,
            scenario: index.scenario,
            kind: index.kind,
            cases,
        })
    }
}

/// A case CSV, column by column, with its header names.
pub(crate) struct CaseColumns {
    path: PathBuf,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

/// The columns every figure may need, checked when a CSV is read: [`CaseColumns::col`] serves
/// them without a `Result`.
const REQUIRED: [&str; 7] = [
    schema::T_S,
    schema::X_M,
    schema::Y_M,
    schema::Z_M,
    schema::THETA_RAD,
    schema::PSI_RAD,
    schema::ZETA,
];

impl CaseColumns {
    /// Reads the CSV at `path`: a header, then at least one row of numbers, with every
    /// [`REQUIRED`] column.
    pub fn read(path: &Path) -> Result<Self, OutputError> {
        let bad = |source| data_error(path, READ_SERIES, source);
        // A read failure is an I/O error (the file itself opened by std, so a missing file
        // keeps its error); anything else the csv crate reports is about the data.
        let csv_error = |e: csv::Error| {
            if e.is_io_error() {
                OutputError::io(path, READ_SERIES, e.into())
            } else {
                bad(RunDataError::Csv(e))
            }
        };
        let file = std::fs::File::open(path).map_err(|e| OutputError::io(path, READ_SERIES, e))?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(file);
        let names: Vec<String> = reader
            .headers()
            .map_err(csv_error)?
            .iter()
            .map(str::to_owned)
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        let mut record = csv::StringRecord::new();
        let mut line = 1;
        while reader.read_record(&mut record).map_err(csv_error)? {
            line += 1;
            for (j, (field, column)) in record.iter().zip(columns.iter_mut()).enumerate() {
                let v = field.parse::<f64>().map_err(|_| {
                    bad(RunDataError::NotANumber {
                        line,
                        column: names[j].clone(),
                        text: field.to_owned(),
                    })
                })?;
                column.push(v);
            }
        }
        let read = CaseColumns {
            path: path.to_path_buf(),
            names,
            columns,
        };
        for required in REQUIRED {
            read.column(required)?;
        }
        if read.columns[0].is_empty() {
            return Err(bad(RunDataError::NoRows));
        }
        Ok(read)
    }

    /// The column named `name`, if the CSV has it.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }

    /// The column named `name`, or an error naming the file and the column.
    pub fn column(&self, name: &str) -> Result<&[f64], OutputError> {
        self.get(name).ok_or_else(|| {
            data_error(
                &self.path,
                READ_SERIES,
                RunDataError::MissingColumn {
                    column: name.to_owned(),
                },
            )
        })
    }

    /// Keeps the rows whose time is in `from..=to` (`acutus plot --from --to`).
    pub fn retain_window(&mut self, (from, to): (f64, f64)) {
        let keep: Vec<bool> = self.t().iter().map(|&t| t >= from && t <= to).collect();
        for column in &mut self.columns {
            let mut k = keep.iter();
            column.retain(|_| k.next().copied().unwrap_or(false));
        }
    }

    /// The time column [`schema::T_S`].
    pub fn t(&self) -> &[f64] {
        self.col(schema::T_S)
    }

    /// One of the [`REQUIRED`] columns (checked when the CSV was read).
    pub fn col(&self, name: &str) -> &[f64] {
        debug_assert!(REQUIRED.contains(&name), "{name} is not a required column");
        self.get(name).expect("checked when the CSV was read")
    }

    /// The actuator columns (after [`schema::ZETA`]) of the pattern `kind`, each with its
    /// actuator's name.
    pub fn actuators(&self, kind: ActuatorColumn) -> Vec<(String, &[f64])> {
        let start = self
            .names
            .iter()
            .position(|n| n == schema::ZETA)
            .map_or(0, |j| j + 1);
        self.names[start..]
            .iter()
            .zip(&self.columns[start..])
            .filter_map(|(n, c)| Some((kind.actuator(n)?.to_owned(), c.as_slice())))
            .collect()
    }

    /// The control surfaces that move in this run (all of them when none does), so a
    /// zigzag shows its rudder and a pitch manoeuvre its flaps. Surfaces with identical
    /// columns (two flaps moved together) are one entry named `flap_left = flap_right`, as
    /// one line would hide the other.
    pub fn active_surfaces(&self) -> Vec<(String, &[f64])> {
        let all = self.actuators(schema::SURFACE_DEFLECTION);
        let moving: Vec<_> = all
            .iter()
            .filter(|(_, c)| c.iter().any(|v| v.abs() > 1e-9))
            .cloned()
            .collect();
        let chosen = if moving.is_empty() { all } else { moving };
        let mut out: Vec<(String, &[f64])> = Vec::new();
        for (name, column) in chosen {
            match out.iter_mut().find(|(_, c)| *c == column) {
                Some((n, _)) => *n = format!("{n} = {name}"),
                None => out.push((name, column)),
            }
        }
        out
    }
}
