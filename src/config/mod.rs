//! Input files: serde structs that mirror the TOML exactly (`deny_unknown_fields`, unit-suffixed
//! keys), and validation into the runtime types. After validation the physics never checks again.

mod actuators;
mod analytic_surface;
mod autopilot;
mod derivatives;
mod error;
mod exact;
mod geometry;
mod hull_terms;
mod matrix;
mod scenario;
mod source;
mod table_file;
mod thruster;
mod vehicle;

pub use actuators::{ControlSurfaceConfig, RotorConfig};
pub use autopilot::{AutopilotConfig, CascadeConfig, CommandMixerConfig, DirectConfig, PidConfig};
pub use derivatives::AddedMassDerivative;
pub use error::ConfigError;
pub use geometry::{derivatives_toml, load_geometry, parse_geometry};
pub use hull_terms::{CrossFlowDragConfig, CrossFlowPlane, DragCoefficientConfig, MAX_STRIPS};
pub use matrix::SquareMatrix;
pub(crate) use scenario::missing_section;
pub use scenario::{
    ArmsConfig, CommonConfig, FlightConfig, FlightPhaseConfig, FlightScenarioConfig, HoverConfig,
    HoverScenarioConfig, InitialConfig, InputTiming, IntegratorName, Interpolation, OutputConfig,
    Overrides, PhaseConfig, PhaseKindConfig, PitchConfig, PitchScenarioConfig, Reversal,
    ScenarioConfig, ScenarioKind, ScheduleConfig, ScheduleScenarioConfig, SignalConfig,
    SurfacePhaseConfig, TransitionScenarioConfig, TrimConfig, TurningCircleConfig,
    TurningCircleScenarioConfig, UnderwaterPhaseConfig, UntilConfig, WrenchFrame,
    WrenchPointConfig, ZigzagConfig, ZigzagScenarioConfig,
};
pub use source::{MAX_ARRAY_ITEMS, MAX_TABLE_BYTES, MAX_TOML_BYTES, Source};
pub use table_file::{XColumn, load_table, read_table};
pub use thruster::{ThrusterConfig, ThrusterKind};
pub(crate) use vehicle::positive;
pub use vehicle::{
    AddedMassConfig, AerialConfig, DampingConfig, EnvironmentConfig, MediumRule, RestoringConfig,
    RigidBodyConfig, SurfaceBehaviour, TransitionConfig, VehicleConfig, VehicleFile, load_vehicle,
    load_vehicle_file,
};

/// Whether `name` can be used as a file name and a CSV column stem: non-empty, ASCII letters,
/// digits, `_`, `-` and `.`, not starting with `.` (so it cannot climb out of the output
/// directory or hide a file).
pub fn is_safe_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}
