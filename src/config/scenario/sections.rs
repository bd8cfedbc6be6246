//! The sections of a scenario file, each a serde mirror of its table (`deny_unknown_fields`,
//! unit-suffixed keys): the initial state, the output options, signals, and each kind's own
//! section (`[schedule]`, `[zigzag]`, `[turning_circle]`, `[pitch]`, `[hover]`, `[flight]`,
//! `[[phase]]`). Checked with the scenario by the scenario module.

use serde::Deserialize;
use std::collections::BTreeMap;

/// The kind of a transition phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKindConfig {
    /// Water dynamics with thruster and surface schedules.
    Underwater,
    /// At the surface while the arms move.
    Surface,
    /// Air dynamics with the autopilot.
    Flight,
}

/// When a phase ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UntilConfig {
    /// The upward crossing of z = 0, located inside the step.
    Surface,
    /// The downward crossing of z = 0, located inside the step.
    Water,
    /// `until_time_s`.
    Time,
    /// The end of the arm motion.
    Arms,
    /// The end of the run (last phase only).
    End,
}

/// Extend or retract.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmsConfig {
    /// Unfold the arms.
    Extend,
    /// Fold the arms.
    Retract,
}

/// One `[[phase]]` of a transition scenario. Keys belong to one kind each; see
/// `docs/scenario.md`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseConfig {
    /// Name in the event log (default: the kind and the index).
    pub name: Option<String>,
    /// `underwater`, `surface` or `flight`.
    pub kind: PhaseKindConfig,
    /// When the phase ends (defaults: underwater `surface`, surface `arms`, flight `end`).
    pub until: Option<UntilConfig>,
    /// The end time for `until = "time"`, s.
    pub until_time_s: Option<f64>,
    /// Underwater: surface deflections, degrees, by surface name or kind.
    #[serde(default)]
    pub surface_deg: BTreeMap<String, SignalConfig>,
    /// Underwater: thruster commands, V, by thruster name or `all`.
    #[serde(default)]
    pub thruster_v: BTreeMap<String, SignalConfig>,
    /// Underwater: thruster commands as fractions of `max_command_v`.
    #[serde(default)]
    pub thruster_fraction: BTreeMap<String, SignalConfig>,
    /// Surface: `extend` or `retract` (default: extend after an underwater phase, else retract).
    pub arms: Option<ArmsConfig>,
    /// Surface: `hold` or `float` (default: the vehicle's `[transition] surface`).
    pub behaviour: Option<crate::config::SurfaceBehaviour>,
    /// Surface, on leaving: roll and pitch set to 0 (default false).
    #[serde(default)]
    pub level_on_exit: bool,
    /// Surface, on leaving: z set to 0 (default false).
    #[serde(default)]
    pub surface_on_exit: bool,
    /// Flight: altitude setpoint, m, positive up.
    pub altitude_m: Option<SignalConfig>,
    /// Flight: roll setpoint, degrees.
    pub roll_deg: Option<SignalConfig>,
    /// Flight: pitch setpoint, degrees.
    pub pitch_deg: Option<SignalConfig>,
    /// Flight: yaw setpoint, degrees.
    pub yaw_deg: Option<SignalConfig>,
}

/// `[hover]`: hold an altitude (default: the initial one) level, at the initial heading.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoverConfig {
    /// Altitude setpoint, m, positive up (altitude = -z).
    pub altitude_m: Option<f64>,
}

/// `[flight]`: setpoint schedules for the vehicle's autopilot. Absent setpoints hold the initial
/// altitude, zero roll and pitch, and the initial heading.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightConfig {
    /// Altitude setpoint, m, positive up (altitude = -z).
    pub altitude_m: Option<SignalConfig>,
    /// Roll setpoint, degrees.
    pub roll_deg: Option<SignalConfig>,
    /// Pitch setpoint, degrees.
    pub pitch_deg: Option<SignalConfig>,
    /// Yaw setpoint, degrees.
    pub yaw_deg: Option<SignalConfig>,
}

/// `[initial]`: the state at t = 0.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConfig {
    /// Position of the body origin in NED, m (z is depth).
    #[serde(default)]
    pub position_m: [f64; 3],
    /// ZYX Euler angles [roll, pitch, yaw] in degrees (or give `euler_rad`).
    pub euler_deg: Option<[f64; 3]>,
    /// ZYX Euler angles [roll, pitch, yaw] in radians (or give `euler_deg`).
    pub euler_rad: Option<[f64; 3]>,
    /// Body linear velocity [u, v, w], m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// Body angular velocity [p, q, r], rad/s.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
}

/// `[output]`: what the recorder writes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Write one row every `decimation` steps (default 1: every step). The first and the
    /// last sample are always written.
    #[serde(default = "one")]
    pub decimation: u64,
}

fn one() -> u64 {
    1
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self { decimation: 1 }
    }
}

/// Frame in which a scheduled wrench is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WrenchFrame {
    /// Body frame {b} (FRD), about the body origin: moves with the vehicle.
    #[default]
    Body,
    /// World frame {n} (NED): fixed in space, force at the body origin, moment about it.
    Ned,
}

/// `[schedule]`: open-loop inputs.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleConfig {
    /// Frame of the wrench points (default `body`).
    #[serde(default)]
    pub wrench_frame: WrenchFrame,
    /// Breakpoints of a piecewise-linear external wrench, held constant before the first and
    /// after the last; one point gives a constant wrench; none, no wrench.
    #[serde(default)]
    pub wrench: Vec<WrenchPointConfig>,
    /// Control-surface deflections, degrees, keyed by surface name or kind (`rudder`, `flap`:
    /// every surface of that kind).
    #[serde(default)]
    pub surface_deg: BTreeMap<String, SignalConfig>,
    /// Thruster commands, V, keyed by thruster name (or `all`).
    #[serde(default)]
    pub thruster_v: BTreeMap<String, SignalConfig>,
    /// Thruster commands as a fraction of each thruster's `max_command_v`, keyed by name (or
    /// `all`).
    #[serde(default)]
    pub thruster_fraction: BTreeMap<String, SignalConfig>,
}

/// Interpolation between signal breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Linear ramps between breakpoints.
    #[default]
    Linear,
    /// Each value holds from its time until the next breakpoint.
    Step,
}

/// A scalar input signal: `value = c` (constant) or `points = [[t_s, value], ...]` with an
/// `interpolation` (default `linear`; held before the first and after the last point).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalConfig {
    /// A constant value.
    pub value: Option<f64>,
    /// Breakpoints `[t_s, value]`, times >= 0 and strictly increasing.
    pub points: Option<Vec<[f64; 2]>>,
    /// `linear` (default) or `step`.
    #[serde(default)]
    pub interpolation: Interpolation,
}

/// How a zigzag reversal is timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reversal {
    /// At the end of the step in which the heading passed the switch value (as a fixed-step
    /// simulation without zero-crossing detection does).
    #[default]
    Step,
    /// At the crossing located inside the step (bisection to 1e-10 s), independent of dt.
    Interpolated,
}

/// `[zigzag]`: rudder ±δ, reversed when the heading passes ±ψ_s.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZigzagConfig {
    /// Rudder amplitude δ, degrees, > 0. The rudder starts at +δ.
    pub rudder_deg: f64,
    /// Heading change ψ_s at which the rudder reverses, degrees, > 0.
    pub heading_switch_deg: f64,
    /// Constant thruster command, V (or give `thruster_fraction`).
    pub thruster_v: Option<f64>,
    /// Constant thruster command as a fraction of `max_command_v` (the paper's 75 % is 0.75).
    pub thruster_fraction: Option<f64>,
    /// `step` (default) or `interpolated`.
    #[serde(default)]
    pub reversal: Reversal,
    /// Window [t0, t1] for the mean pitch and surge, s (default: from 20 s after the start to
    /// the end, or the whole run when it is 20 s or shorter).
    pub metrics_window_s: Option<[f64; 2]>,
    /// Surfaces driven: a name or kind (default `rudder`).
    pub surface: Option<String>,
}

/// `[turning_circle]`: constant rudder, one case per angle.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurningCircleConfig {
    /// Rudder angles, degrees; each is a case.
    pub rudder_deg: Vec<f64>,
    /// Constant thruster command, V (or give `thruster_fraction`).
    pub thruster_v: Option<f64>,
    /// Constant thruster command as a fraction of `max_command_v`.
    pub thruster_fraction: Option<f64>,
    /// Surfaces driven: a name or kind (default `rudder`).
    pub surface: Option<String>,
}

/// `[pitch]`: flap schedule at constant thrust (paper Fig. 7).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PitchConfig {
    /// Flap deflection, degrees.
    pub flap_deg: SignalConfig,
    /// Constant thruster command, V (or give `thruster_fraction`).
    pub thruster_v: Option<f64>,
    /// Constant thruster command as a fraction of `max_command_v`.
    pub thruster_fraction: Option<f64>,
    /// Surfaces driven: a name or kind (default `flap`).
    pub surface: Option<String>,
}

/// One breakpoint of the external wrench.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrenchPointConfig {
    /// Time, s, >= 0, strictly increasing along the list.
    pub t_s: f64,
    /// Force [X, Y, Z], N.
    #[serde(default)]
    pub force_n: [f64; 3],
    /// Moment [K, M, N], N·m.
    #[serde(default)]
    pub moment_n_m: [f64; 3],
}
