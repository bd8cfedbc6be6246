//! The crate's error type, joining one enum per concern.

use crate::config::ConfigError;
use crate::estimate::EstimateError;
use crate::output::OutputError;
use crate::scenario::SimError;

/// Any failure of the library, with the process exit code it maps to.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vehicle, scenario or table file is unreadable or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A CFD table cannot be read or fitted (`acutus estimate`).
    #[error(transparent)]
    Estimate(#[from] EstimateError),
    /// The simulation could not complete (for example the state went non-finite).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Results could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl Error {
    /// Process exit code: 1 for a failed simulation, 2 for bad input or I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Sim(_) => 1,
            Error::Config(_) | Error::Estimate(_) | Error::Output(_) => 2,
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
