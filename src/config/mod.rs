//! Input files: serde structs that mirror the TOML exactly (`deny_unknown_fields`, unit-suffixed
//! keys), and validation into the runtime types. After validation the physics never checks again.

mod actuators;
mod error;
mod matrix;
mod scenario;
mod source;
mod vehicle;

pub use actuators::{ControlSurfaceConfig, ThrusterConfig};
pub use error::ConfigError;
pub use matrix::SquareMatrix;
pub use scenario::{
    InitialConfig, InputTiming, Interpolation, OutputConfig, Overrides, PitchConfig, Reversal,
    ScenarioConfig, ScenarioKind, ScheduleConfig, SignalConfig, TurningCircleConfig, WrenchFrame,
    WrenchPointConfig, ZigzagConfig,
};
pub use source::Source;
pub(crate) use vehicle::positive;
pub use vehicle::{
    AddedMassConfig, DampingConfig, EnvironmentConfig, RestoringConfig, RigidBodyConfig,
    VehicleConfig, load_vehicle,
};
