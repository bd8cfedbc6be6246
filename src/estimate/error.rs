//! Errors of the estimation layer: a CFD table that cannot be read or parsed, and a fit that
//! the table's rows cannot determine. Every variant names the table; the config layer wraps
//! these when a vehicle file names the table (`damping.cfd_table`).

use super::fit::{FitModel, Sign};
use super::table::Axis;
use std::fmt;
use std::path::{Path, PathBuf};

/// A CFD table that cannot be read, parsed or fitted.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EstimateError {
    /// The file could not be read.
    #[error("{}: cannot read", path.display())]
    Io {
        /// The table file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The table is malformed: a wrong header, a row of the wrong length, an unknown axis, a
    /// number that is not finite, no rows.
    #[error("{}{}: {message}", path.display(), Line(*line))]
    Table {
        /// The table file (or the name given to rows in memory).
        path: PathBuf,
        /// 1-based line in the file (comment and blank lines counted), when known.
        line: Option<usize>,
        /// What is wrong, naming the column and the value where relevant.
        message: String,
    },
    /// The rows of one axis and sign cannot determine the coefficients.
    #[error(
        "{}: axis {axis}, sign {} ({axis} {} 0): {}",
        path.display(),
        sign.symbol(),
        sign.relation(),
        Problem(*axis, *sign, problem)
    )]
    Fit {
        /// The table file.
        path: PathBuf,
        /// The motion axis j.
        axis: Axis,
        /// The sign of ν_j.
        sign: Sign,
        /// What is wrong.
        problem: FitProblem,
    },
}

impl EstimateError {
    /// The table the error is about.
    pub fn path(&self) -> &Path {
        match self {
            EstimateError::Io { path, .. }
            | EstimateError::Table { path, .. }
            | EstimateError::Fit { path, .. } => path,
        }
    }
}

/// Why the rows of one axis and sign cannot be fitted.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FitProblem {
    /// Fewer than 2 rows with nonzero velocity of this sign.
    TooFewRows {
        /// Rows with nonzero velocity of this sign.
        moving: usize,
        /// The model being fitted.
        model: FitModel,
    },
    /// Every run is at the same |ν_j|: ν_j and ν_j|ν_j| are proportional, so L and Q cannot
    /// be separated.
    EqualSpeeds {
        /// That |ν_j|, m/s or rad/s.
        speed: f64,
    },
    /// The run speeds are so nearly equal that L and Q cannot be separated.
    NearlyEqualSpeeds {
        /// Smallest over largest singular value of the normalised regressors.
        ratio: f64,
    },
    /// The velocities or forces are too large or too small for double precision (their
    /// squares overflow or underflow).
    OutOfRange,
    /// The least-squares solve failed.
    Solve(String),
}

/// A [`FitProblem`] written out for its axis and sign.
struct Problem<'a>(Axis, Sign, &'a FitProblem);

impl fmt::Display for Problem<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Problem(axis, sign, problem) = *self;
        let not_separable = |f: &mut fmt::Formatter<'_>| {
            write!(
                f,
                ", so the regressors {axis} and {axis}|{axis}| are proportional and L and Q \
                 cannot be separated; add runs at other speeds, or fit one coefficient with \
                 --linear-only or --quadratic-only"
            )
        };
        match problem {
            FitProblem::TooFewRows { moving, model } => write!(
                f,
                "{moving} row(s) with nonzero velocity, at least 2 are needed to fit {} for this \
                 sign (add CFD runs at {} {axis})",
                model.unknowns(),
                sign.word()
            ),
            FitProblem::EqualSpeeds { speed } => {
                write!(f, "every run has |{axis}| = {speed} {}", axis.unit())?;
                not_separable(f)
            }
            FitProblem::NearlyEqualSpeeds { ratio } => {
                write!(
                    f,
                    "the run speeds |{axis}| are nearly equal (singular value ratio {ratio:.1e})"
                )?;
                not_separable(f)
            }
            FitProblem::OutOfRange => f.write_str(
                "the velocities or forces are too large or too small to fit in double \
                 precision (their squares overflow or underflow); rescale the data",
            ),
            FitProblem::Solve(e) => f.write_str(e),
        }
    }
}

/// `:line` after a path, when the line is known (the config layer's messages use it too).
pub(crate) struct Line(pub(crate) Option<usize>);

impl fmt::Display for Line {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(l) => write!(f, ":{l}"),
            None => Ok(()),
        }
    }
}
