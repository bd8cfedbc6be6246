//! The crate's error type, joining one enum per layer: a table's values ([`TableError`], math),
//! hull terms that make no hull ([`HullError`], vehicle), an actuator name the vehicle does not
//! have ([`UnknownActuator`], vehicle), a CFD table and its fit ([`EstimateError`], estimate),
//! a trim ([`AnalysisError`], analysis), the input files ([`ConfigError`], config), a
//! simulation ([`SimError`] and [`RunError`], scenario) and the results ([`OutputError`],
//! output). Each converts into [`Error`] with `From`, so `?` works on any of them in a function
//! returning [`Result`].

use crate::analysis::AnalysisError;
use crate::config::ConfigError;
use crate::estimate::EstimateError;
use crate::math::TableError;
use crate::output::OutputError;
use crate::scenario::{RunError, SettingsError, SimError};
use crate::vehicle::{HullError, UnknownActuator};

/// Any failure of the library, with the process exit code it maps to.
///
/// Every layer's error converts into it, so a program can use `?` on config loading and on
/// [`scenario::simulate`](crate::scenario::simulate) alike:
///
/// ```
/// use acutus::config::{InputTiming, load_vehicle};
/// use acutus::integrator::Method;
/// use acutus::math::EulerZyx;
/// use acutus::scenario::{Driver, NoObserver, RunSettings, simulate};
/// use acutus::vehicle::{Inputs, State, StateVector};
/// use nalgebra::Vector3;
/// use std::path::Path;
///
/// /// Every actuator at rest.
/// struct Idle;
///
/// impl Driver for Idle {
///     fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
///         Inputs::default()
///     }
/// }
///
/// fn main() -> Result<(), acutus::Error> {
///     let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/vehicles/acutus/vehicle.toml");
///     let vehicle = load_vehicle(&path)?;
///     let settings = RunSettings::default().with_duration_s(0.1)?;
///     let x0 = State::at_rest(Vector3::new(0.0, 0.0, 2.0), EulerZyx::default()).to_vector();
///     let outcome = simulate(&vehicle, &settings, &x0, &mut Idle, &mut NoObserver)?;
///     assert_eq!(outcome.steps, 10);
///     Ok(())
/// }
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vehicle, scenario or table file is unreadable or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A table built in memory has invalid values.
    #[error(transparent)]
    Table(#[from] TableError),
    /// Hull terms built in memory do not make a hull.
    #[error(transparent)]
    Hull(#[from] HullError),
    /// A CFD table cannot be read or fitted (`acutus estimate`).
    #[error(transparent)]
    Estimate(#[from] EstimateError),
    /// The simulation could not complete (for example the state went non-finite).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Results could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Run settings built in code are out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// An actuator looked up by a name the vehicle does not have.
    #[error(transparent)]
    Actuator(#[from] UnknownActuator),
    /// A trim or linearisation could not be found (`acutus trim`): exit code 1, or 2 for an
    /// option out of range.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

impl From<RunError> for Error {
    /// A failed run keeps its kind: the physics' failure is [`Error::Sim`] (exit code 1), an
    /// observer's is [`Error::Output`] (exit code 2).
    fn from(e: RunError) -> Self {
        match e {
            RunError::Sim(e) => Error::Sim(e),
            RunError::Output(e) => Error::Output(e),
        }
    }
}

impl Error {
    /// Process exit code: 1 for a failed simulation, 2 for bad input or I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Sim(_) => 1,
            Error::Analysis(e) => {
                if e.is_bad_input() {
                    2
                } else {
                    1
                }
            }
            Error::Config(_)
            | Error::Table(_)
            | Error::Hull(_)
            | Error::Estimate(_)
            | Error::Output(_)
            | Error::Settings(_)
            | Error::Actuator(_) => 2,
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

// Every error can cross threads (the scenario runner fans cases out with rayon) and be boxed
// as `dyn std::error::Error + Send + Sync`.
const _: () = {
    const fn send_sync<T: Send + Sync + 'static>() {}
    send_sync::<Error>();
    send_sync::<ConfigError>();
    send_sync::<TableError>();
    send_sync::<HullError>();
    send_sync::<EstimateError>();
    send_sync::<AnalysisError>();
    send_sync::<SimError>();
    send_sync::<RunError>();
    send_sync::<OutputError>();
    send_sync::<UnknownActuator>();
};

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn run_errors_keep_their_exit_codes() {
        let io = || std::io::Error::other("disk full");
        let output: Error = RunError::Output(OutputError::io("out.csv", "write", io())).into();
        assert_eq!(output.exit_code(), 2);
        assert!(matches!(output, Error::Output(_)));
        // The message is the observer's, its cause the operating system's: once each.
        assert_eq!(output.to_string(), "out.csv: cannot write");
        assert_eq!(output.source().unwrap().to_string(), "disk full");
        assert!(output.source().unwrap().source().is_none());

        let diverged = SimError::Diverged {
            t_s: 1.0,
            last_t_s: 0.99,
            last_state: Box::new(crate::vehicle::StateVector::zeros()),
            dt_s: 0.01,
            method: crate::integrator::Method::Rk4,
        };
        let sim: Error = RunError::Sim(diverged).into();
        assert_eq!(sim.exit_code(), 1);
        assert!(matches!(
            sim,
            Error::Sim(SimError::Diverged { t_s: 1.0, .. })
        ));
    }

    #[test]
    fn bad_tables_are_bad_input() {
        let table = crate::math::Table::from_columns(
            std::path::Path::new("thrust"),
            "voltage_v",
            vec![0.0],
            vec![("thrust_n".into(), vec![0.0])],
            crate::math::Extrapolation::Clamp,
        )
        .unwrap_err();
        let e: Error = table.into();
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), "thrust: needs at least 2 data rows, got 1");
        let cfd =
            crate::estimate::CfdTable::from_rows(std::path::Path::new("cfd"), vec![]).unwrap_err();
        let e: Error = cfd.into();
        assert_eq!(e.exit_code(), 2);
        let hull: Error = HullError::MassMatrixNotPositiveDefinite.into();
        assert_eq!(hull.exit_code(), 2);
        let cylinder = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/vehicles/cylinder/vehicle.toml");
        let unknown: Error = crate::config::load_vehicle(&cylinder)
            .unwrap()
            .actuator_index(crate::vehicle::ActuatorKind::Rotor, "front_left")
            .unwrap_err()
            .into();
        assert_eq!(unknown.exit_code(), 2);
    }
}
