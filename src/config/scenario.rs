//! Scenario files: what to run, on which vehicle, for how long, with which inputs.
//!
//! Owns the serde mirror of a scenario file: [`ScenarioConfig`], a tagged enum by `kind` whose
//! variants hold the keys every kind shares ([`CommonConfig`]) and the kind's own section, and
//! the [`Overrides`] a caller supplies beside the file. Parsing goes through [`Source`] (file
//! name and lines in messages); validating it into runnable types is the scenario module's.
//!
//! Each kind reads a flat table (`#[serde(deny_unknown_fields)]`: the common keys and its
//! section at the top level, as the file has them) and moves it into its `*ScenarioConfig`:
//! serde's `flatten` would share the common keys but cannot be combined with
//! `deny_unknown_fields`, so an unknown key would go unnoticed.

use super::{ConfigError, MediumRule, Source};
use crate::integrator::Method;
use serde::Deserialize;
use std::path::PathBuf;
use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

mod sections;

pub use sections::{
    ArmsConfig, FlightConfig, FlightPhaseConfig, HoverConfig, InitialConfig, Interpolation,
    OutputConfig, PhaseConfig, PhaseKindConfig, PitchConfig, Reversal, ScheduleConfig,
    SignalConfig, SurfacePhaseConfig, TrimConfig, TurningCircleConfig, UnderwaterPhaseConfig,
    UntilConfig, WrenchFrame, WrenchPointConfig, ZigzagConfig,
};

/// The kind of scenario (`kind = "schedule"`); each kind reads its own section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ScenarioKind {
    /// Open-loop inputs on a time schedule (`[schedule]`).
    Schedule,
    /// Zigzag manoeuvre (`[zigzag]`).
    Zigzag,
    /// Turning circles, one case per rudder angle (`[turning_circle]`).
    TurningCircle,
    /// Pitch manoeuvre: flap schedule at constant thrust (`[pitch]`).
    Pitch,
    /// Hover at a constant altitude and attitude with the vehicle's autopilot (`[hover]`).
    Hover,
    /// Aerial flight: the vehicle's autopilot tracking setpoint schedules (`[flight]`).
    Flight,
    /// Phases underwater, at the surface and in flight (`[[phase]]`).
    Transition,
}

impl ScenarioKind {
    /// Every kind, in the order of the documentation.
    pub const ALL: [ScenarioKind; 7] = [
        ScenarioKind::Schedule,
        ScenarioKind::Zigzag,
        ScenarioKind::TurningCircle,
        ScenarioKind::Pitch,
        ScenarioKind::Hover,
        ScenarioKind::Flight,
        ScenarioKind::Transition,
    ];

    /// The name used in files and in `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            ScenarioKind::Schedule => "schedule",
            ScenarioKind::Zigzag => "zigzag",
            ScenarioKind::TurningCircle => "turning_circle",
            ScenarioKind::Pitch => "pitch",
            ScenarioKind::Hover => "hover",
            ScenarioKind::Flight => "flight",
            ScenarioKind::Transition => "transition",
        }
    }
}

/// When inputs are evaluated during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputTiming {
    /// Evaluated once at the start of each step and held for all stages (zero-order hold).
    #[default]
    Held,
    /// Evaluated at every stage time `t + c_i h` (as Simulink does for its source blocks).
    Stage,
}

/// A whole scenario file, by its `kind`. Keys are documented in `docs/scenario.md`.
///
/// Read it with [`ScenarioConfig::parse`]: a plain `toml::from_str` gives the same value, but
/// its messages for keys inside the kind's table lack their lines, and a section of another
/// kind reads as an unknown field.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum ScenarioConfig {
    /// `kind = "schedule"`.
    Schedule(ScheduleScenarioConfig),
    /// `kind = "zigzag"`.
    Zigzag(ZigzagScenarioConfig),
    /// `kind = "turning_circle"`.
    TurningCircle(TurningCircleScenarioConfig),
    /// `kind = "pitch"`.
    Pitch(PitchScenarioConfig),
    /// `kind = "hover"`.
    Hover(HoverScenarioConfig),
    /// `kind = "flight"`.
    Flight(FlightScenarioConfig),
    /// `kind = "transition"`.
    Transition(TransitionScenarioConfig),
}

/// The keys every kind shares (the top level of `docs/scenario.md`).
#[derive(Debug, Clone)]
pub struct CommonConfig {
    /// Name used for the output directory and the case (default: the file stem).
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// Path to the vehicle file, relative to this file (default: the caller's
    /// [`Overrides::default_vehicle`]; the CLI's is the corrected Acutus).
    pub vehicle: Option<String>,
    /// Simulated time, s, > 0.
    pub duration_s: f64,
    /// Time at which the run starts, s (default 0): the clock runs from here for `duration_s`,
    /// and schedules are read in this clock.
    pub start_time_s: f64,
    /// Fixed step, s, in (0, duration_s] (default 0.01).
    pub dt_s: f64,
    /// Integrator (default `rk4`).
    pub integrator: IntegratorName,
    /// `rtol`: Dormand-Prince's relative tolerance (only with `integrator = "dopri5"`).
    pub rtol: Option<f64>,
    /// `atol`: Dormand-Prince's absolute tolerance (only with `integrator = "dopri5"`).
    pub atol: Option<f64>,
    /// Input evaluation within a step (default `held`).
    pub input_timing: InputTiming,
    /// End the run when the vehicle first passes its `max_depth_m` (default false: record it).
    pub stop_at_max_depth: bool,
    /// `[initial]` state (default: at rest at the origin, level, heading north).
    pub initial: InitialConfig,
    /// `[output]` options.
    pub output: OutputConfig,
}

/// `kind = "schedule"`: the common keys and `[schedule]` (default: no inputs).
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "ScheduleFile")]
pub struct ScheduleScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[schedule]`.
    pub schedule: ScheduleConfig,
}

/// `kind = "zigzag"`: the common keys and `[zigzag]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "ZigzagFile")]
pub struct ZigzagScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[zigzag]`.
    pub zigzag: ZigzagConfig,
}

/// `kind = "turning_circle"`: the common keys and `[turning_circle]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "TurningCircleFile")]
pub struct TurningCircleScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[turning_circle]`.
    pub turning_circle: TurningCircleConfig,
}

/// `kind = "pitch"`: the common keys and `[pitch]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "PitchFile")]
pub struct PitchScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[pitch]`.
    pub pitch: PitchConfig,
}

/// `kind = "hover"`: the common keys and `[hover]` (default: hold the initial altitude).
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "HoverFile")]
pub struct HoverScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[hover]`.
    pub hover: HoverConfig,
}

/// `kind = "flight"`: the common keys and `[flight]` (default: hold the initial altitude,
/// level, at the initial heading).
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "FlightFile")]
pub struct FlightScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[flight]`.
    pub flight: FlightConfig,
}

/// `kind = "transition"`: the common keys, the `[[phase]]` list and `medium_rule`.
#[derive(Debug, Clone, Deserialize)]
#[serde(from = "TransitionFile")]
pub struct TransitionScenarioConfig {
    /// The keys every kind shares.
    pub common: CommonConfig,
    /// `[[phase]]`, in order (at least one, checked with the scenario).
    pub phase: Vec<PhaseConfig>,
    /// `switch` or `blend`, overriding the vehicle's `[transition] medium`.
    pub medium_rule: Option<MediumRule>,
}

/// The `integrator` key: a fixed-step method by its name, or `dopri5`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorName {
    /// `euler`.
    Euler,
    /// `heun`.
    Heun,
    /// `bs3`.
    Bs3,
    /// `rk4` (the default).
    #[default]
    Rk4,
    /// `dopri5`: Dormand-Prince 5(4), adaptive, with `rtol` and `atol`.
    Dopri5,
}

impl IntegratorName {
    /// The fixed-step method of this name; `None` for `dopri5`.
    pub fn fixed(self) -> Option<Method> {
        match self {
            IntegratorName::Euler => Some(Method::Euler),
            IntegratorName::Heun => Some(Method::Heun),
            IntegratorName::Bs3 => Some(Method::Bs3),
            IntegratorName::Rk4 => Some(Method::Rk4),
            IntegratorName::Dopri5 => None,
        }
    }
}

fn default_dt() -> f64 {
    0.01
}

/// Declares the flat table one kind reads (the common keys and the kind's own, at the top level,
/// unknown keys rejected) and its move into the kind's `*ScenarioConfig`.
macro_rules! flat_file {
    ($flat:ident => $config:ident { $($(#[$attr:meta])* $key:ident: $ty:ty,)* }) => {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct $flat {
            name: Option<String>,
            description: Option<String>,
            vehicle: Option<String>,
            duration_s: f64,
            #[serde(default)]
            start_time_s: f64,
            #[serde(default = "default_dt")]
            dt_s: f64,
            #[serde(default)]
            integrator: IntegratorName,
            rtol: Option<f64>,
            atol: Option<f64>,
            #[serde(default)]
            input_timing: InputTiming,
            #[serde(default)]
            stop_at_max_depth: bool,
            #[serde(default)]
            initial: InitialConfig,
            #[serde(default)]
            output: OutputConfig,
            $($(#[$attr])* $key: $ty,)*
        }

        impl From<$flat> for $config {
            fn from(f: $flat) -> Self {
                Self {
                    common: CommonConfig {
                        name: f.name,
                        description: f.description,
                        vehicle: f.vehicle,
                        duration_s: f.duration_s,
                        start_time_s: f.start_time_s,
                        dt_s: f.dt_s,
                        integrator: f.integrator,
                        rtol: f.rtol,
                        atol: f.atol,
                        input_timing: f.input_timing,
                        stop_at_max_depth: f.stop_at_max_depth,
                        initial: f.initial,
                        output: f.output,
                    },
                    $($key: f.$key,)*
                }
            }
        }
    };
}

flat_file!(ScheduleFile => ScheduleScenarioConfig {
    #[serde(default)]
    schedule: ScheduleConfig,
});
flat_file!(ZigzagFile => ZigzagScenarioConfig { zigzag: ZigzagConfig, });
flat_file!(TurningCircleFile => TurningCircleScenarioConfig {
    turning_circle: TurningCircleConfig,
});
flat_file!(PitchFile => PitchScenarioConfig { pitch: PitchConfig, });
flat_file!(HoverFile => HoverScenarioConfig {
    #[serde(default)]
    hover: HoverConfig,
});
flat_file!(FlightFile => FlightScenarioConfig {
    #[serde(default)]
    flight: FlightConfig,
});
flat_file!(TransitionFile => TransitionScenarioConfig {
    phase: Vec<PhaseConfig>,
    medium_rule: Option<MediumRule>,
});

impl ScenarioConfig {
    /// Parses a scenario file. Unknown keys, wrong types and missing keys are the TOML parser's
    /// messages with their line and column; a section of another kind (or a missing one that the
    /// kind requires) names the section and both kinds; a key a `[[phase]]` of its kind does not
    /// take names the phase, its kind and the keys it takes, with the line; a non-finite number
    /// names its key.
    pub fn parse(src: &Source) -> Result<Self, ConfigError> {
        src.parse::<ScenarioConfig>()
            .map_err(|tagged| locate_error(src).unwrap_or(tagged))
    }

    /// The file's kind.
    pub fn kind(&self) -> ScenarioKind {
        match self {
            ScenarioConfig::Schedule(_) => ScenarioKind::Schedule,
            ScenarioConfig::Zigzag(_) => ScenarioKind::Zigzag,
            ScenarioConfig::TurningCircle(_) => ScenarioKind::TurningCircle,
            ScenarioConfig::Pitch(_) => ScenarioKind::Pitch,
            ScenarioConfig::Hover(_) => ScenarioKind::Hover,
            ScenarioConfig::Flight(_) => ScenarioKind::Flight,
            ScenarioConfig::Transition(_) => ScenarioKind::Transition,
        }
    }

    /// The keys every kind shares.
    pub fn common(&self) -> &CommonConfig {
        match self {
            ScenarioConfig::Schedule(c) => &c.common,
            ScenarioConfig::Zigzag(c) => &c.common,
            ScenarioConfig::TurningCircle(c) => &c.common,
            ScenarioConfig::Pitch(c) => &c.common,
            ScenarioConfig::Hover(c) => &c.common,
            ScenarioConfig::Flight(c) => &c.common,
            ScenarioConfig::Transition(c) => &c.common,
        }
    }
}

/// What a caller supplies beside a scenario file, applied before validation: the CLI's
/// `--vehicle` and `--dt`, and the vehicle of a scenario that names none.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// Use this vehicle file instead of the scenario's.
    pub vehicle: Option<PathBuf>,
    /// Use this step instead of the scenario's, s.
    pub dt_s: Option<f64>,
    /// The vehicle file of a scenario without a `vehicle` key (the CLI passes the corrected
    /// Acutus of the crate's data). Without it, such a scenario is an error.
    pub default_vehicle: Option<PathBuf>,
}

/// Top-level keys that belong to one kind, and whether that kind requires them.
const KIND_KEYS: [(&str, ScenarioKind, bool); 8] = [
    ("schedule", ScenarioKind::Schedule, false),
    ("zigzag", ScenarioKind::Zigzag, true),
    ("turning_circle", ScenarioKind::TurningCircle, true),
    ("pitch", ScenarioKind::Pitch, true),
    ("hover", ScenarioKind::Hover, false),
    ("flight", ScenarioKind::Flight, false),
    ("phase", ScenarioKind::Transition, true),
    ("medium_rule", ScenarioKind::Transition, false),
];

/// The located message for a file the tagged parse rejected, when the file is TOML with a known
/// `kind` (else the tagged message, which then already has its line, stands). serde reads an
/// internally tagged enum through a buffer that drops the TOML spans, so the kind's own table is
/// read again, straight from the spanned document without its `kind`, for the same error with
/// its line and column. A section of another kind, or a missing required one, is named first.
fn locate_error(src: &Source) -> Option<ConfigError> {
    let mut root = DeTable::parse(src.text()).ok()?;
    let kind = root.get_ref().get("kind")?.get_ref().as_str()?;
    let kind = ScenarioKind::ALL.into_iter().find(|k| k.as_str() == kind)?;
    if let Err(e) = check_kind_keys(src, root.get_ref(), kind) {
        return Some(e);
    }
    if kind == ScenarioKind::Transition
        && let Some(e) = locate_phase_error(src, root.get_ref())
    {
        return Some(e);
    }
    root.get_mut().remove("kind");
    let de = toml::de::Deserializer::from(root);
    let read = match kind {
        ScenarioKind::Schedule => ScheduleScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::Zigzag => ZigzagScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::TurningCircle => TurningCircleScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::Pitch => PitchScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::Hover => HoverScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::Flight => FlightScenarioConfig::deserialize(de).map(drop),
        ScenarioKind::Transition => TransitionScenarioConfig::deserialize(de).map(drop),
    };
    let mut e = read.err()?;
    e.set_input(Some(src.text()));
    Some(ConfigError::Parse {
        path: src.path().to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// The sections of other kinds are absent, and the kind's required section is present (an empty
/// `phase` list counts as absent).
fn check_kind_keys(
    src: &Source,
    root: &DeTable<'_>,
    kind: ScenarioKind,
) -> Result<(), ConfigError> {
    for (key, owner, required) in KIND_KEYS {
        let there = root.get(key).is_some_and(|v| match v.get_ref() {
            DeValue::Array(a) => !a.is_empty(),
            _ => true,
        });
        if there && owner != kind {
            let what = if key == "medium_rule" {
                "a medium_rule key".to_string()
            } else {
                format!("a [{key}] section")
            };
            return Err(src.invalid(
                key,
                format!(
                    "absent for kind = \"{}\" (it belongs to kind = \"{}\")",
                    kind.as_str(),
                    owner.as_str()
                ),
                what,
            ));
        }
        if !there && owner == kind && required {
            return Err(missing_section(src, key, kind));
        }
    }
    Ok(())
}

/// The located message for the first `[[phase]]` the tagged parse rejects. A phase is itself an
/// internally tagged enum, read through a buffer without spans: its `kind` is checked here, its
/// keys against those its kind takes (a key of another kind names that kind and lists the keys of
/// this one), and the phase is read again as its kind's struct from the spanned document, for
/// the TOML parser's message with its line and column.
fn locate_phase_error(src: &Source, root: &DeTable<'_>) -> Option<ConfigError> {
    let phases = root.get("phase")?.get_ref().as_array()?;
    for (i, phase) in phases.iter().enumerate() {
        let Some(table) = phase.get_ref().as_table() else {
            continue;
        };
        let kind_key = format!("phase[{i}].kind");
        let kind = match table.get("kind").map(|k| k.get_ref()) {
            None => {
                return Some(ConfigError::Invalid {
                    path: src.path().to_path_buf(),
                    line: src.line(&format!("phase[{i}]")),
                    key: kind_key,
                    constraint: PHASE_KINDS.to_string(),
                    value: "missing".to_string(),
                });
            }
            Some(v) => match PhaseKindConfig::ALL
                .into_iter()
                .find(|k| v.as_str() == Some(k.as_str()))
            {
                Some(k) => k,
                None => {
                    let got = v
                        .as_str()
                        .map_or_else(|| a(v.type_str()), |s| format!("\"{s}\""));
                    return Some(src.invalid(&kind_key, PHASE_KINDS, got));
                }
            },
        };
        let mut keys: Vec<_> = table.iter().map(|(k, _)| k).collect();
        keys.sort_by_key(|k| k.span().start);
        if let Some(k) = keys
            .iter()
            .find(|k| !kind.keys().any(|own| own == k.get_ref()))
        {
            return Some(phase_key_error(src, i, kind, k.get_ref()));
        }
        let mut table = table.clone();
        table.remove("kind");
        let de = ValueDeserializer::from(Spanned::new(phase.span(), DeValue::Table(table)));
        let read = match kind {
            PhaseKindConfig::Underwater => UnderwaterPhaseConfig::deserialize(de).map(drop),
            PhaseKindConfig::Surface => SurfacePhaseConfig::deserialize(de).map(drop),
            PhaseKindConfig::Flight => FlightPhaseConfig::deserialize(de).map(drop),
        };
        if let Err(mut e) = read {
            e.set_input(Some(src.text()));
            return Some(ConfigError::Parse {
                path: src.path().to_path_buf(),
                message: e.to_string().trim_end().to_string(),
            });
        }
    }
    None
}

/// The values of a phase's `kind`.
const PHASE_KINDS: &str = "\"underwater\", \"surface\" or \"flight\"";

/// The error for key `k` of phase `i`, which its kind does not take: names the kind the key
/// belongs to, if any, and lists the keys this kind takes.
fn phase_key_error(src: &Source, i: usize, kind: PhaseKindConfig, k: &str) -> ConfigError {
    let a = |kind: PhaseKindConfig| a(&format!("{} phase", kind.as_str()));
    let takes = kind.keys().collect::<Vec<_>>().join(", ");
    let (constraint, value) = match PhaseKindConfig::ALL
        .into_iter()
        .find(|other| other.own_keys().contains(&k))
    {
        Some(owner) => (
            format!(
                "absent in {} (it is a key of {}; {} takes {takes})",
                a(kind),
                a(owner),
                a(kind)
            ),
            "given",
        ),
        None => (
            format!("one of the keys {} takes ({takes})", a(kind)),
            "an unknown key",
        ),
    };
    src.invalid(&format!("phase[{i}].{k}"), constraint, value)
}

/// `word` after its indefinite article (`an integer`, `a surface phase`).
fn a(word: &str) -> String {
    let article = if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {word}")
}

/// The error for a kind's required section that is absent.
pub(crate) fn missing_section(src: &Source, key: &str, kind: ScenarioKind) -> ConfigError {
    src.invalid(
        key,
        format!("present for kind = \"{}\"", kind.as_str()),
        "missing",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn src(text: &str) -> Source {
        Source::from_text(Path::new("s.toml"), text.to_string())
    }

    fn error(text: &str) -> String {
        ScenarioConfig::parse(&src(text)).unwrap_err().to_string()
    }

    #[test]
    fn every_shipped_scenario_parses_as_its_kind() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenarios");
        let mut n = 0;
        for dir in [root.clone(), root.join("icinco2019")] {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_none_or(|e| e != "toml") {
                    continue;
                }
                let s = Source::load(&path).unwrap();
                let cfg = ScenarioConfig::parse(&s).unwrap();
                let table: toml::Table = toml::from_str(s.text()).unwrap();
                assert_eq!(
                    Some(cfg.kind().as_str()),
                    table["kind"].as_str(),
                    "{}",
                    path.display()
                );
                assert_eq!(
                    Some(cfg.common().duration_s),
                    table["duration_s"].as_float(),
                    "{}",
                    path.display()
                );
                n += 1;
            }
        }
        assert!(n >= 17, "{n} shipped scenarios");
    }

    #[test]
    fn a_bad_key_inside_the_kinds_table_is_located() {
        // The tagged parse alone would say only "invalid type: ...", without the line.
        let e = error(
            "kind = \"zigzag\"\nduration_s = 1.0\n[zigzag]\nrudder_deg = \"x\"\n\
             heading_switch_deg = 1.0\nthruster_v = 1.0\n",
        );
        assert!(e.contains("TOML parse error at line 4, column 14"), "{e}");
        assert!(
            e.contains("invalid type: string \"x\", expected f64"),
            "{e}"
        );
        let e = error("kind = \"hover\"\nduration_s = 1.0\n[hover]\naltitude = 2.0\n");
        assert!(e.contains("line 4, column 1"), "{e}");
        assert!(e.contains("unknown field `altitude`"), "{e}");
        let e = error("kind = \"flight\"\n[flight]\n");
        assert!(e.contains("missing field `duration_s`"), "{e}");
    }

    #[test]
    fn keys_of_another_kind_name_both_kinds() {
        let e = error(
            "kind = \"schedule\"\nduration_s = 1.0\n[zigzag]\nrudder_deg = 1.0\n\
             heading_switch_deg = 1.0\n",
        );
        assert_eq!(
            e,
            "s.toml:3: zigzag must be absent for kind = \"schedule\" (it belongs to kind = \
             \"zigzag\"), got a [zigzag] section"
        );
        let e = error("kind = \"hover\"\nduration_s = 1.0\nmedium_rule = \"switch\"\n");
        assert_eq!(
            e,
            "s.toml:3: medium_rule must be absent for kind = \"hover\" (it belongs to kind = \
             \"transition\"), got a medium_rule key"
        );
        let e = error("kind = \"turning_circle\"\nduration_s = 1.0\n");
        assert_eq!(
            e,
            "s.toml: turning_circle must be present for kind = \"turning_circle\", got missing"
        );
    }

    #[test]
    fn each_phase_kind_lists_the_keys_its_struct_reads() {
        // serde's message for an unknown field lists every field of the struct, in order.
        fn fields<T: serde::de::DeserializeOwned + std::fmt::Debug>() -> Vec<String> {
            let e = toml::from_str::<T>("zz = 1").unwrap_err().to_string();
            let list = e
                .split("expected one of ")
                .nth(1)
                .unwrap_or_else(|| panic!("{e}"));
            let mut out = vec!["kind".to_string()];
            out.extend(
                list.trim()
                    .split(", ")
                    .map(|f| f.trim_matches('`').to_string()),
            );
            out
        }
        let read = [
            fields::<UnderwaterPhaseConfig>(),
            fields::<SurfacePhaseConfig>(),
            fields::<FlightPhaseConfig>(),
        ];
        for (kind, read) in PhaseKindConfig::ALL.into_iter().zip(read) {
            let mut listed: Vec<&str> = kind.keys().collect();
            let mut read: Vec<&str> = read.iter().map(String::as_str).collect();
            listed.sort_unstable();
            read.sort_unstable();
            assert_eq!(listed, read, "{kind:?}");
        }
    }

    #[test]
    fn a_phase_error_names_the_phase_and_its_line() {
        let head = "kind = \"transition\"\nduration_s = 1.0\n[[phase]]\nkind = \"surface\"\n\
                    [[phase]]\nkind = \"underwater\"\n";
        let e = error(&format!("{head}roll_deg = {{ value = 1.0 }}\n"));
        assert_eq!(
            e,
            "s.toml:7: phase[1].roll_deg must be absent in an underwater phase (it is a key of a \
             flight phase; an underwater phase takes name, kind, until, until_time_s, \
             surface_deg, thruster_v, thruster_fraction), got given"
        );
        let e = error(&format!("{head}until_time_s = \"x\"\n"));
        assert!(e.contains("TOML parse error at line 7, column 16"), "{e}");
        assert!(
            e.contains("invalid type: string \"x\", expected f64"),
            "{e}"
        );
        let e = error(&format!("{head}[[phase]]\nkind = 2\n"));
        assert_eq!(
            e,
            "s.toml:8: phase[2].kind must be \"underwater\", \"surface\" or \"flight\", got an \
             integer"
        );
    }

    #[test]
    fn defaults_are_those_of_the_docs() {
        let cfg = ScenarioConfig::parse(&src("kind = \"schedule\"\nduration_s = 2.0\n")).unwrap();
        let c = cfg.common();
        assert_eq!((c.dt_s, c.start_time_s), (0.01, 0.0));
        assert_eq!(c.integrator, IntegratorName::Rk4);
        assert_eq!(c.input_timing, InputTiming::Held);
        assert_eq!(c.output.decimation, 1);
        let ScenarioConfig::Schedule(s) = &cfg else {
            panic!("a schedule: {cfg:?}")
        };
        assert!(s.schedule.wrench.is_empty() && s.schedule.thruster_v.is_empty());
        let cfg = ScenarioConfig::parse(&src("kind = \"hover\"\nduration_s = 2.0\n")).unwrap();
        assert!(matches!(&cfg, ScenarioConfig::Hover(h) if h.hover.altitude_m.is_none()));
    }
}
