//! The sections of a scenario file, each a serde mirror of its table (`deny_unknown_fields`,
//! unit-suffixed keys): the initial state, the output options, signals, and each kind's own
//! section (`[schedule]`, `[zigzag]`, `[turning_circle]`, `[pitch]`, `[hover]`, `[flight]`,
//! `[[phase]]`, each phase a tagged enum by its own `kind`). Checked with the scenario by the
//! scenario module.

use serde::Deserialize;
use std::collections::BTreeMap;

/// The kind of a transition phase: the `kind` key of a `[[phase]]`, which chooses the keys the
/// phase takes ([`PhaseKindConfig::keys`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseKindConfig {
    /// Water dynamics with thruster and surface schedules.
    Underwater,
    /// At the surface while the arms move.
    Surface,
    /// Air dynamics with the autopilot.
    Flight,
}

/// The keys every phase takes, whatever its kind.
const PHASE_KEYS: [&str; 4] = ["name", "kind", "until", "until_time_s"];

impl PhaseKindConfig {
    /// Every kind, in the order of the documentation.
    pub const ALL: [PhaseKindConfig; 3] = [
        PhaseKindConfig::Underwater,
        PhaseKindConfig::Surface,
        PhaseKindConfig::Flight,
    ];

    /// The name used in files (`kind = "underwater"`).
    pub fn as_str(self) -> &'static str {
        match self {
            PhaseKindConfig::Underwater => "underwater",
            PhaseKindConfig::Surface => "surface",
            PhaseKindConfig::Flight => "flight",
        }
    }

    /// The keys only a phase of this kind takes (no two kinds share one).
    pub fn own_keys(self) -> &'static [&'static str] {
        match self {
            PhaseKindConfig::Underwater => &["surface_deg", "thruster_v", "thruster_fraction"],
            PhaseKindConfig::Surface => &["arms", "behaviour", "level_on_exit", "surface_on_exit"],
            PhaseKindConfig::Flight => &["altitude_m", "roll_deg", "pitch_deg", "yaw_deg"],
        }
    }

    /// Every key a phase of this kind takes: those of every phase (`name`, `kind`, `until`,
    /// `until_time_s`), then its own.
    pub fn keys(self) -> impl Iterator<Item = &'static str> {
        PHASE_KEYS
            .into_iter()
            .chain(self.own_keys().iter().copied())
    }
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

/// One `[[phase]]` of a transition scenario, by its `kind`. Each kind reads its own keys only
/// (`deny_unknown_fields`), so a key of another kind is an error; see `docs/scenario.md`.
///
/// serde reads an internally tagged enum through a buffer that drops the TOML spans: the
/// scenario's parser reads a rejected phase again, straight from the spanned document, for its
/// line.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PhaseConfig {
    /// `kind = "underwater"`.
    Underwater(UnderwaterPhaseConfig),
    /// `kind = "surface"`.
    Surface(SurfacePhaseConfig),
    /// `kind = "flight"`.
    Flight(FlightPhaseConfig),
}

impl PhaseConfig {
    /// The phase's kind.
    pub fn kind(&self) -> PhaseKindConfig {
        match self {
            PhaseConfig::Underwater(_) => PhaseKindConfig::Underwater,
            PhaseConfig::Surface(_) => PhaseKindConfig::Surface,
            PhaseConfig::Flight(_) => PhaseKindConfig::Flight,
        }
    }

    /// Name in the event log (default: the kind and the index).
    pub fn name(&self) -> Option<&str> {
        match self {
            PhaseConfig::Underwater(p) => p.name.as_deref(),
            PhaseConfig::Surface(p) => p.name.as_deref(),
            PhaseConfig::Flight(p) => p.name.as_deref(),
        }
    }

    /// When the phase ends (defaults: underwater `surface`, surface `arms`, flight `end`).
    pub fn until(&self) -> Option<UntilConfig> {
        match self {
            PhaseConfig::Underwater(p) => p.until,
            PhaseConfig::Surface(p) => p.until,
            PhaseConfig::Flight(p) => p.until,
        }
    }

    /// The end time for `until = "time"`, s.
    pub fn until_time_s(&self) -> Option<f64> {
        match self {
            PhaseConfig::Underwater(p) => p.until_time_s,
            PhaseConfig::Surface(p) => p.until_time_s,
            PhaseConfig::Flight(p) => p.until_time_s,
        }
    }
}

/// `kind = "underwater"`: water dynamics with the arms retracted, surface and thruster schedules
/// (as `[schedule]`, without the wrench).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnderwaterPhaseConfig {
    /// Name in the event log (default `underwater-<index>`).
    pub name: Option<String>,
    /// When the phase ends (default `surface`).
    pub until: Option<UntilConfig>,
    /// The end time for `until = "time"`, s.
    pub until_time_s: Option<f64>,
    /// Surface deflections, degrees, by surface name or kind.
    #[serde(default)]
    pub surface_deg: BTreeMap<String, SignalConfig>,
    /// Thruster commands, V, by thruster name or `all`.
    #[serde(default)]
    pub thruster_v: BTreeMap<String, SignalConfig>,
    /// Thruster commands as fractions of `max_command_v`.
    #[serde(default)]
    pub thruster_fraction: BTreeMap<String, SignalConfig>,
}

/// `kind = "surface"`: at the surface while the arms move.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfacePhaseConfig {
    /// Name in the event log (default `surface-<index>`).
    pub name: Option<String>,
    /// When the phase ends (default `arms`).
    pub until: Option<UntilConfig>,
    /// The end time for `until = "time"`, s.
    pub until_time_s: Option<f64>,
    /// `extend` or `retract` (default: retract after a flight phase, else extend).
    pub arms: Option<ArmsConfig>,
    /// `hold` or `float` (default: the vehicle's `[transition] surface`).
    pub behaviour: Option<crate::config::SurfaceBehaviour>,
    /// On leaving: roll and pitch set to 0 (default false).
    #[serde(default)]
    pub level_on_exit: bool,
    /// On leaving: z set to 0 (default false).
    #[serde(default)]
    pub surface_on_exit: bool,
}

/// `kind = "flight"`: air dynamics with the arms extended, the vehicle's autopilot tracking
/// setpoint schedules (as `[flight]`, with other defaults).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightPhaseConfig {
    /// Name in the event log (default `flight-<index>`).
    pub name: Option<String>,
    /// When the phase ends (default `end`).
    pub until: Option<UntilConfig>,
    /// The end time for `until = "time"`, s.
    pub until_time_s: Option<f64>,
    /// Altitude setpoint, m, positive up (default 0: the surface).
    pub altitude_m: Option<SignalConfig>,
    /// Roll setpoint, degrees (default 0).
    pub roll_deg: Option<SignalConfig>,
    /// Pitch setpoint, degrees (default 0).
    pub pitch_deg: Option<SignalConfig>,
    /// Yaw setpoint, degrees (default: the initial yaw).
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
    #[serde(default, deserialize_with = "crate::config::exact::array")]
    pub position_m: [f64; 3],
    /// ZYX Euler angles [roll, pitch, yaw] in degrees (or give `euler_rad`).
    #[serde(default, deserialize_with = "crate::config::exact::option")]
    pub euler_deg: Option<[f64; 3]>,
    /// ZYX Euler angles [roll, pitch, yaw] in radians (or give `euler_deg`).
    #[serde(default, deserialize_with = "crate::config::exact::option")]
    pub euler_rad: Option<[f64; 3]>,
    /// Body linear velocity [u, v, w], m/s.
    #[serde(default, deserialize_with = "crate::config::exact::array")]
    pub velocity_m_s: [f64; 3],
    /// Body angular velocity [p, q, r], rad/s.
    #[serde(default, deserialize_with = "crate::config::exact::array")]
    pub angular_velocity_rad_s: [f64; 3],
    /// `[initial.trim]`: start from the steady cruise the trim solver finds at the initial
    /// position and heading, with the scenario's thrust at t0 (the velocities, roll, pitch and
    /// the surfaces no signal drives are solved for).
    pub trim: Option<TrimConfig>,
}

/// `[initial.trim]`: the steady cruise a scenario starts from (`acutus trim` prints one).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimConfig {
    /// Depth rate ż, m/s, positive down (default 0: level).
    #[serde(default)]
    pub depth_rate_m_s: f64,
    /// Turn rate ψ̇, degrees per second (default 0: straight).
    #[serde(default)]
    pub turn_rate_deg_s: f64,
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
    #[serde(default, deserialize_with = "crate::config::exact::option_rows")]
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
    #[serde(default, deserialize_with = "crate::config::exact::option")]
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
    #[serde(default, deserialize_with = "crate::config::exact::array")]
    pub force_n: [f64; 3],
    /// Moment [K, M, N], N·m.
    #[serde(default, deserialize_with = "crate::config::exact::array")]
    pub moment_n_m: [f64; 3],
}
