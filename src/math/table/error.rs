//! What can be wrong with a table's values ([`TableError`]), and the two checks on neighbouring
//! values that keep interpolation finite ([`NeighbourFault`]). No I/O: a table read from a file
//! gets its line numbers from the reader (`config::load_table`), which applies the same checks.

use crate::math::text::Number;
use std::fmt;
use std::path::PathBuf;

/// A table whose values break a constraint of [`Table`](super::Table): the table's name (its
/// file, for a table read from one) and what is wrong, with the column, the row and the values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {problem}", table.display())]
#[non_exhaustive]
pub struct TableError {
    /// The name the table was built with ([`Table::source`](super::Table::source)).
    pub table: PathBuf,
    /// What is wrong.
    pub problem: TableProblem,
}

/// What is wrong with a table's values. Rows count data rows from 1 (a file's header and
/// comment lines are not rows); values are in SI units, as the table stores them.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TableProblem {
    /// Fewer than 2 rows: no segment to interpolate on.
    TooFewRows {
        /// The rows given.
        rows: usize,
    },
    /// More rows than a segment index can address ([`Table::locate`](super::Table::locate)
    /// converts it to `u32`).
    TooManyRows {
        /// The rows given.
        rows: usize,
        /// The most rows a table may have.
        max: usize,
    },
    /// The x column is not strictly increasing.
    NotIncreasing {
        /// The x column's name.
        column: String,
        /// The row whose x is not above the previous one.
        row: usize,
        /// Its x.
        value: f64,
        /// The previous row's x.
        previous: f64,
    },
    /// A value column's length differs from the x column's.
    LengthMismatch {
        /// The column.
        column: String,
        /// Its number of values.
        len: usize,
        /// The number of x values.
        expected: usize,
    },
    /// A value is NaN or infinite.
    NonFinite {
        /// The column holding it.
        column: String,
        /// Its row.
        row: usize,
        /// The value.
        value: f64,
    },
    /// Two neighbouring values of a column cannot be interpolated between.
    Neighbours {
        /// The column.
        column: String,
        /// The row of the second value.
        row: usize,
        /// Why.
        fault: NeighbourFault,
        /// The second value.
        value: f64,
        /// The value in the row before.
        previous: f64,
    },
}

impl fmt::Display for TableProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableProblem::TooFewRows { rows } => {
                write!(f, "needs at least 2 data rows, got {rows}")
            }
            TableProblem::TooManyRows { rows, max } => {
                write!(f, "may have at most {max} data rows, got {rows}")
            }
            TableProblem::NotIncreasing {
                column,
                row,
                value,
                previous,
            } => write!(
                f,
                "column {column} must be strictly increasing: row {row} has {} after {}",
                Number(*value),
                Number(*previous)
            ),
            TableProblem::LengthMismatch {
                column,
                len,
                expected,
            } => write!(f, "column {column} has {len} values, expected {expected}"),
            TableProblem::NonFinite { column, row, value } => write!(
                f,
                "column {column}: every value must be finite: row {row} has {}",
                Number(*value)
            ),
            TableProblem::Neighbours {
                column,
                row,
                fault,
                value,
                previous,
            } => write!(
                f,
                "column {column}: {fault}: row {row} has {} after {}",
                Number(*value),
                Number(*previous)
            ),
        }
    }
}

/// Why two neighbouring values `a` then `b` (finite) of a column cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum NeighbourFault {
    /// b − a overflows.
    DifferenceNotFinite,
    /// 1 / (b − a) overflows (breakpoints: a subnormal width).
    ReciprocalNotFinite,
    /// a + (b − a) overflows (values: the subtraction rounded up).
    InterpolationNotFinite,
}

impl NeighbourFault {
    /// What keeps neighbouring breakpoints `a` then `b` (SI, finite, a < b) from being used, if
    /// anything: [`Table::locate`](super::Table::locate) computes s = (x − a)·(1 / (b − a)), so
    /// the width and its reciprocal must be finite. The reciprocal is then positive, and s is
    /// never NaN for a non-NaN x (±∞ beyond the ends, which clamping turns into 0 or 1).
    pub fn of_breakpoints(a: f64, b: f64) -> Option<Self> {
        let w = b - a;
        if !w.is_finite() {
            Some(Self::DifferenceNotFinite)
        } else if !(1.0 / w).is_finite() {
            Some(Self::ReciprocalNotFinite)
        } else {
            None
        }
    }

    /// What keeps neighbouring values `a` then `b` (finite) of a column from being
    /// interpolated, if anything: [`Table::value`](super::Table::value) computes
    /// a + (b − a)·s. With b − a finite and a + (b − a) finite (the subtraction may round up,
    /// so the sum can overflow where b does not), every s in [0, 1] gives a finite value, as
    /// rounding is monotonic: |(b − a)·s| ≤ |b − a|, and the rounded sum lies between a and the
    /// rounded a + (b − a). Linear extrapolation takes s beyond [0, 1], where the line itself
    /// may leave the range of `f64`: no check on the table can bound that.
    pub fn of_values(a: f64, b: f64) -> Option<Self> {
        let d = b - a;
        if !d.is_finite() {
            Some(Self::DifferenceNotFinite)
        } else if !(a + d).is_finite() {
            Some(Self::InterpolationNotFinite)
        } else {
            None
        }
    }
}

impl fmt::Display for NeighbourFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NeighbourFault::DifferenceNotFinite => {
                "the difference of neighbouring values must be finite"
            }
            NeighbourFault::ReciprocalNotFinite => {
                "the difference of neighbouring values, in SI units, must have a finite reciprocal"
            }
            NeighbourFault::InterpolationNotFinite => {
                "interpolating between neighbouring values must stay finite"
            }
        })
    }
}
