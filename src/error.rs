//! The crate's error type, joining one enum per concern.

use crate::config::ConfigError;
use crate::output::OutputError;
use crate::scenario::{SettingsError, SimError};

/// Any failure of the library, with the process exit code it maps to.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vehicle, scenario or table file is unreadable or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The simulation could not complete (for example the state went non-finite).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Results could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Run settings built in code are out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

impl Error {
    /// Process exit code: 1 for a failed simulation, 2 for bad input or I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Sim(_) => 1,
            Error::Config(_) | Error::Output(_) | Error::Settings(_) => 2,
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
