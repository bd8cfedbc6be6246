//! Validation of scenario files into [`Scenario`]s: common settings, the initial state, and
//! each kind's cases.

use super::flight::Flight;
use super::manoeuvre::{SurfaceMask, TurningCircle, Zigzag};
use super::schedule::{ActuatorSchedule, PiecewiseLinear, Schedule};
use super::signal::{Breakpoints, Signal};
use super::{Case, Plan, RunSettings, Scenario};
use crate::actuators::MAX_SURFACES;
use crate::config::{
    ConfigError, Interpolation, Overrides, ScenarioConfig, ScenarioKind, SignalConfig, Source,
    VehicleConfig,
};
use crate::math::EulerZyx;
use crate::vehicle::{State, Vehicle};
use nalgebra::{Vector3, Vector6};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub(super) fn load(path: &Path, overrides: &Overrides) -> Result<Scenario, ConfigError> {
    from_source(&Source::load(path)?, overrides)
}

/// Parses a scenario's text, applies the overrides and validates it with its vehicle.
pub(super) fn from_source(src: &Source, overrides: &Overrides) -> Result<Scenario, ConfigError> {
    let mut cfg: ScenarioConfig = src.parse()?;
    if let Some(dt) = overrides.dt_s {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ConfigError::Invalid {
                path: PathBuf::from("command line"),
                line: None,
                key: "--dt".into(),
                constraint: "a finite number of seconds > 0".into(),
                value: dt.to_string(),
            });
        }
        cfg.dt_s = dt;
    }
    from_config(&cfg, src, overrides)
}

/// Validates a parsed scenario file (`src` gives the path and line numbers).
pub(super) fn from_config(
    cfg: &ScenarioConfig,
    src: &Source,
    overrides: &Overrides,
) -> Result<Scenario, ConfigError> {
    cfg.check_common(src)?;
    let vehicle_path = overrides
        .vehicle
        .clone()
        .unwrap_or_else(|| match &cfg.vehicle {
            Some(v) => src.resolve(v),
            None => crate::cli::default_vehicle_path(),
        });
    if overrides.vehicle.is_none() && !vehicle_path.is_file() {
        return Err(src.invalid(
            "vehicle",
            "the path of an existing vehicle file (relative to the scenario file)",
            format!(
                "{:?} (looked for {})",
                cfg.vehicle.as_deref().unwrap_or("the default vehicle"),
                vehicle_path.display()
            ),
        ));
    }
    let (vcfg, vsrc) = VehicleConfig::load(&vehicle_path)?;
    let vehicle = vcfg.build(&vsrc)?;

    let ini = &cfg.initial;
    let euler = match (ini.euler_deg, ini.euler_rad) {
        (Some(d), _) => EulerZyx::from_degrees(d[0], d[1], d[2]),
        (None, Some(r)) => EulerZyx {
            roll: r[0],
            pitch: r[1],
            yaw: r[2],
        },
        (None, None) => EulerZyx::default(),
    };
    let mut initial = State::at_rest(Vector3::from(ini.position_m), euler);
    initial.v_b_m_s = Vector3::from(ini.velocity_m_s);
    initial.omega_b_rad_s = Vector3::from(ini.angular_velocity_rad_s);

    let settings = RunSettings {
        method: cfg.integrator,
        dt_s: cfg.dt_s,
        duration_s: cfg.duration_s,
        input_timing: cfg.input_timing,
        decimation: cfg.output.decimation,
        t0_s: cfg.start_time_s,
    };
    let name = cfg.name.clone().unwrap_or_else(|| {
        src.path()
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario")
            .to_string()
    });
    check_sections(cfg, src)?;
    if !crate::config::is_safe_name(&name) {
        return Err(src.invalid(
            "name",
            "a file-name-safe name (letters, digits, '_', '-', '.'; not starting with '.')",
            format!("{name:?}"),
        ));
    }
    check_name_length(src, "name", &name, &format!("{} bytes", name.len()))?;
    let ctx = Ctx {
        src,
        vehicle: &vehicle,
    };
    let cases = match cfg.kind {
        ScenarioKind::Schedule => {
            let sc = cfg.schedule.clone().unwrap_or_default();
            let mut ts = Vec::with_capacity(sc.wrench.len());
            let mut ws = Vec::with_capacity(sc.wrench.len());
            for (i, p) in sc.wrench.iter().enumerate() {
                let key = format!("schedule.wrench[{i}].t_s");
                if p.t_s < 0.0 {
                    return Err(src.invalid(&key, ">= 0", p.t_s));
                }
                if let Some(&prev) = ts.last()
                    && p.t_s <= prev
                {
                    return Err(src.invalid(
                        &key,
                        format!("> the previous point's t_s ({prev} s)"),
                        p.t_s,
                    ));
                }
                ts.push(p.t_s);
                let (f, m) = (p.force_n, p.moment_n_m);
                ws.push(Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2]));
            }
            let wrench = (!ts.is_empty()).then(|| PiecewiseLinear::new(ts, ws));
            let mut act = ActuatorSchedule::default();
            ctx.surface_signals(&mut act, "schedule.surface_deg", &sc.surface_deg)?;
            ctx.thruster_signals(&mut act, "schedule", &sc.thruster_v, &sc.thruster_fraction)?;
            vec![Case {
                name: name.clone(),
                parameters: json!({}),
                plan: Plan::Schedule(Schedule::new(sc.wrench_frame, wrench).with_actuators(act)),
            }]
        }
        ScenarioKind::Pitch => {
            let p = cfg.pitch.as_ref().expect("checked by check_sections");
            let mut act = ActuatorSchedule::default();
            ctx.constant_thrust(&mut act, "pitch", p.thruster_v, p.thruster_fraction)?;
            let mask = ctx.surfaces("pitch.surface", p.surface.as_deref().unwrap_or("flap"))?;
            let sig = ctx
                .signal("pitch.flap_deg", &p.flap_deg)?
                .scaled(1f64.to_radians());
            for (k, on) in mask.iter().enumerate() {
                if *on {
                    act.set_surface(k, sig.clone());
                }
            }
            vec![Case {
                name: name.clone(),
                parameters: json!({}),
                plan: Plan::Schedule(Schedule::new(Default::default(), None).with_actuators(act)),
            }]
        }
        ScenarioKind::Zigzag => {
            let z = cfg.zigzag.as_ref().expect("checked by check_sections");
            crate::config::positive(src, "zigzag.rudder_deg", z.rudder_deg)?;
            crate::config::positive(src, "zigzag.heading_switch_deg", z.heading_switch_deg)?;
            let mut act = ActuatorSchedule::default();
            ctx.constant_thrust(&mut act, "zigzag", z.thruster_v, z.thruster_fraction)?;
            let mask = ctx.surfaces("zigzag.surface", z.surface.as_deref().unwrap_or("rudder"))?;
            // Default window: after the first 20 s (the start-up transient), or the whole run
            // when it is shorter.
            let skip = if cfg.duration_s > 20.0 { 20.0 } else { 0.0 };
            let (start, end) = (cfg.start_time_s, cfg.start_time_s + cfg.duration_s);
            let window = z.metrics_window_s.unwrap_or([start + skip, end]);
            if !(window[0] >= start && window[0] < window[1]) {
                return Err(src.invalid(
                    "zigzag.metrics_window_s",
                    "[t0, t1] with start_time_s <= t0 < t1",
                    format!("{window:?}"),
                ));
            }
            vec![Case {
                name: name.clone(),
                parameters: json!({
                    "rudder_deg": z.rudder_deg,
                    "heading_switch_deg": z.heading_switch_deg,
                    "thruster_v": ctx.first_thruster_v(&act),
                }),
                plan: Plan::Zigzag(Zigzag::new(
                    act,
                    mask,
                    z.rudder_deg.to_radians(),
                    z.heading_switch_deg.to_radians(),
                    z.reversal,
                    (window[0], window[1]),
                    euler.yaw,
                )),
            }]
        }
        ScenarioKind::Hover | ScenarioKind::Flight => {
            let Some(autopilot) = vehicle.autopilot() else {
                return Err(src.invalid(
                    "vehicle",
                    "a vehicle with an [aerial.autopilot] for a flight scenario",
                    format!("{} has none", vehicle_path.display()),
                ));
            };
            let alt0 = -ini.position_m[2];
            let deg = 1f64.to_radians();
            let setpoints = if cfg.kind == ScenarioKind::Hover {
                let h = cfg.hover.clone().unwrap_or_default();
                [
                    Signal::Constant(h.altitude_m.unwrap_or(alt0)),
                    Signal::Constant(0.0),
                    Signal::Constant(0.0),
                    Signal::Constant(euler.yaw),
                ]
            } else {
                let f = cfg.flight.clone().unwrap_or_default();
                let sig = |c: &Option<SignalConfig>, key: &str, default: f64, k: f64| match c {
                    Some(c) => ctx.signal(&format!("flight.{key}"), c).map(|s| s.scaled(k)),
                    None => Ok(Signal::Constant(default)),
                };
                [
                    sig(&f.altitude_m, "altitude_m", alt0, 1.0)?,
                    sig(&f.roll_deg, "roll_deg", 0.0, deg)?,
                    sig(&f.pitch_deg, "pitch_deg", 0.0, deg)?,
                    sig(&f.yaw_deg, "yaw_deg", euler.yaw, deg)?,
                ]
            };
            if let Some(rate) = autopilot.rate_hz()
                && rate * cfg.dt_s > 1.0 + 1e-9
            {
                return Err(src.invalid(
                    "dt_s",
                    format!("<= the autopilot's period 1/{rate} Hz = {} s", 1.0 / rate),
                    cfg.dt_s,
                ));
            }
            vec![Case {
                name: name.clone(),
                parameters: json!({}),
                plan: Plan::Flight(Box::new(Flight::new(
                    autopilot.clone(),
                    vehicle.rotors().to_vec(),
                    setpoints,
                ))),
            }]
        }
        ScenarioKind::Transition => {
            let transition = transition_phases(cfg, src, &ctx, &vehicle, euler.yaw)?;
            vec![Case {
                name: name.clone(),
                parameters: json!({ "phases": cfg.phase.len() }),
                plan: Plan::Transition(Box::new(transition)),
            }]
        }
        ScenarioKind::TurningCircle => {
            let tc = cfg
                .turning_circle
                .as_ref()
                .expect("checked by check_sections");
            if tc.rudder_deg.is_empty() {
                return Err(src.invalid(
                    "turning_circle.rudder_deg",
                    "a non-empty list of rudder angles",
                    "[]",
                ));
            }
            let mut act = ActuatorSchedule::default();
            ctx.constant_thrust(
                &mut act,
                "turning_circle",
                tc.thruster_v,
                tc.thruster_fraction,
            )?;
            let mask = ctx.surfaces(
                "turning_circle.surface",
                tc.surface.as_deref().unwrap_or("rudder"),
            )?;
            let x0 = initial.to_vector();
            let mut cases = Vec::with_capacity(tc.rudder_deg.len());
            for (i, &d) in tc.rudder_deg.iter().enumerate() {
                if tc.rudder_deg[..i].contains(&d) {
                    return Err(src.invalid(
                        &format!("turning_circle.rudder_deg[{i}]"),
                        "distinct from the other angles (each is a case)",
                        d,
                    ));
                }
                let case_name = format!("{name}-rudder-{}deg", fmt_angle(d));
                let key = format!("turning_circle.rudder_deg[{i}]");
                let value = format!("{d:?} (case name of {} bytes)", case_name.len());
                check_name_length(src, &key, &case_name, &value)?;
                cases.push(Case {
                    name: case_name,
                    parameters: json!({
                        "rudder_deg": d,
                        "thruster_v": ctx.first_thruster_v(&act),
                    }),
                    plan: Plan::TurningCircle(TurningCircle::new(
                        act.clone(),
                        mask,
                        d.to_radians(),
                        &x0,
                    )),
                });
            }
            cases
        }
    };

    Ok(Scenario {
        name,
        kind: cfg.kind,
        vehicle_path,
        vehicle,
        settings,
        initial,
        cases,
    })
}

/// The phases of a transition scenario.
fn transition_phases(
    cfg: &ScenarioConfig,
    src: &Source,
    ctx: &Ctx<'_>,
    vehicle: &Vehicle,
    yaw0: f64,
) -> Result<super::Transition, ConfigError> {
    use super::{ArmMotion, Phase, PhaseKind, Until};
    use crate::config::{ArmsConfig, PhaseKindConfig, UntilConfig};
    let n = cfg.phase.len();
    let mut phases = Vec::with_capacity(n);
    let mut prev: Option<PhaseKindConfig> = None;
    // The arms' state as the phases leave them (None before the first phase decides it).
    let mut arms_out: Option<bool> = None;
    let mut last_end = cfg.start_time_s;
    if let Some(rate) = vehicle.autopilot().and_then(|a| a.rate_hz())
        && cfg.phase.iter().any(|p| p.kind == PhaseKindConfig::Flight)
        && rate * cfg.dt_s > 1.0 + 1e-9
    {
        return Err(src.invalid(
            "dt_s",
            format!("<= the autopilot's period 1/{rate} Hz = {} s", 1.0 / rate),
            cfg.dt_s,
        ));
    }
    for (i, p) in cfg.phase.iter().enumerate() {
        let key = |k: &str| format!("phase[{i}].{k}");
        let kind_name = match p.kind {
            PhaseKindConfig::Underwater => "underwater",
            PhaseKindConfig::Surface => "surface",
            PhaseKindConfig::Flight => "flight",
        };
        // Keys of other kinds are mistakes: name the first one found.
        let foreign: &[(&str, bool)] = match p.kind {
            PhaseKindConfig::Underwater => &[
                ("arms", p.arms.is_some()),
                ("behaviour", p.behaviour.is_some()),
                ("altitude_m", p.altitude_m.is_some()),
                ("pitch_deg", p.pitch_deg.is_some()),
            ],
            PhaseKindConfig::Surface => &[
                ("thruster_v", !p.thruster_v.is_empty()),
                ("surface_deg", !p.surface_deg.is_empty()),
                ("altitude_m", p.altitude_m.is_some()),
                ("pitch_deg", p.pitch_deg.is_some()),
            ],
            PhaseKindConfig::Flight => &[
                ("thruster_v", !p.thruster_v.is_empty()),
                ("surface_deg", !p.surface_deg.is_empty()),
                ("arms", p.arms.is_some()),
                ("behaviour", p.behaviour.is_some()),
            ],
        };
        if let Some((k, _)) = foreign.iter().find(|(_, there)| *there) {
            return Err(src.invalid(&key(k), format!("absent in a {kind_name} phase"), "given"));
        }
        let until_cfg = p.until.unwrap_or(match p.kind {
            PhaseKindConfig::Underwater => UntilConfig::Surface,
            PhaseKindConfig::Surface => UntilConfig::Arms,
            PhaseKindConfig::Flight => UntilConfig::End,
        });
        let until = match until_cfg {
            UntilConfig::Surface => Until::Surface,
            UntilConfig::Water => Until::Water,
            UntilConfig::Arms => {
                if p.kind != PhaseKindConfig::Surface {
                    return Err(src.invalid(
                        &key("until"),
                        "`arms` only in a surface phase",
                        "arms",
                    ));
                }
                Until::Arms
            }
            UntilConfig::End => {
                if i + 1 != n {
                    return Err(src.invalid(&key("until"), "`end` only in the last phase", "end"));
                }
                Until::End
            }
            UntilConfig::Time => match p.until_time_s {
                Some(t) if t > last_end => {
                    last_end = t;
                    Until::Time(t)
                }
                Some(t) => {
                    return Err(src.invalid(
                        &key("until_time_s"),
                        format!("> start_time_s and every earlier phase's end ({last_end} s)"),
                        t,
                    ));
                }
                None => {
                    return Err(src.invalid(
                        &key("until_time_s"),
                        "given with until = \"time\"",
                        "missing",
                    ));
                }
            },
        };
        let name = p.name.clone().unwrap_or_else(|| format!("{kind_name}-{i}"));
        let kind = match p.kind {
            PhaseKindConfig::Underwater => {
                if arms_out == Some(true) {
                    return Err(src.invalid(
                        &key("kind"),
                        "with the arms retracted: first, or after a surface phase that retracts them",
                        "underwater",
                    ));
                }
                arms_out = Some(false);
                let mut act = ActuatorSchedule::default();
                ctx.surface_signals(&mut act, &key("surface_deg"), &p.surface_deg)?;
                ctx.thruster_signals(
                    &mut act,
                    &format!("phase[{i}]"),
                    &p.thruster_v,
                    &p.thruster_fraction,
                )?;
                PhaseKind::Underwater(Box::new(act))
            }
            PhaseKindConfig::Surface => {
                let arms = match p.arms {
                    Some(ArmsConfig::Extend) => ArmMotion::Extend,
                    Some(ArmsConfig::Retract) => ArmMotion::Retract,
                    None if prev == Some(PhaseKindConfig::Flight) => ArmMotion::Retract,
                    None => ArmMotion::Extend,
                };
                let extend = arms == ArmMotion::Extend;
                if arms_out == Some(extend) {
                    return Err(src.invalid(
                        &key("arms"),
                        format!(
                            "a motion the arms can make (they are already {})",
                            if extend { "extended" } else { "retracted" }
                        ),
                        if extend { "extend" } else { "retract" },
                    ));
                }
                arms_out = Some(extend);
                PhaseKind::Surface {
                    arms,
                    behaviour: p.behaviour.unwrap_or(vehicle.transition().surface),
                    level_on_exit: p.level_on_exit,
                    surface_on_exit: p.surface_on_exit,
                }
            }
            PhaseKindConfig::Flight => {
                let Some(autopilot) = vehicle.autopilot() else {
                    return Err(src.invalid(
                        &key("kind"),
                        "a flight phase with a vehicle that has an [aerial.autopilot]",
                        "flight",
                    ));
                };
                if arms_out == Some(false) || prev == Some(PhaseKindConfig::Underwater) {
                    return Err(src.invalid(
                        &key("kind"),
                        "with the arms extended: first, or after a surface phase that extends them",
                        "flight",
                    ));
                }
                arms_out = Some(true);
                let deg = 1f64.to_radians();
                let sig = |c: &Option<SignalConfig>, k: &str, default: f64, scale: f64| match c {
                    Some(c) => ctx.signal(&key(k), c).map(|s| s.scaled(scale)),
                    None => Ok(Signal::Constant(default)),
                };
                let setpoints = [
                    sig(&p.altitude_m, "altitude_m", 0.0, 1.0)?,
                    sig(&p.roll_deg, "roll_deg", 0.0, deg)?,
                    sig(&p.pitch_deg, "pitch_deg", 0.0, deg)?,
                    sig(&p.yaw_deg, "yaw_deg", yaw0, deg)?,
                ];
                PhaseKind::Flight(Box::new(Flight::new(
                    autopilot.clone(),
                    vehicle.rotors().to_vec(),
                    setpoints,
                )))
            }
        };
        phases.push(Phase { name, kind, until });
        prev = Some(p.kind);
    }
    let t = vehicle.transition();
    let rule = cfg.medium_rule.unwrap_or(t.medium);
    if rule == crate::config::MediumRule::Blend && vehicle.immersion().is_none() {
        return Err(src.invalid(
            "medium_rule",
            "\"switch\" for a vehicle without [transition] hull_length_m and hull_radius_m",
            "blend",
        ));
    }
    Ok(super::Transition::new(
        phases,
        t.extend_s,
        t.retract_s,
        t.min_dwell_s,
        rule,
    ))
}

/// The longest case name: its files (`.<case>.csv.partial-<pid>`, 24 bytes more at most, and
/// `<case>.diverged.csv`) must fit the 255-byte file-name limit of common file systems.
const MAX_CASE_NAME_BYTES: usize = 200;

/// Rejects a case name too long to name its output files, before anything is written (else the
/// sweep's other cases would be written and the run would fail with an I/O error).
fn check_name_length(
    src: &Source,
    key: &str,
    case_name: &str,
    value: &str,
) -> Result<(), ConfigError> {
    if case_name.len() > MAX_CASE_NAME_BYTES {
        return Err(src.invalid(
            key,
            format!(
                "short enough that the case name fits a file name (at most \
                 {MAX_CASE_NAME_BYTES} bytes)"
            ),
            value,
        ));
    }
    Ok(())
}

/// `35` → "35", `-7.5` → "m7.5" (file-name friendly).
fn fmt_angle(d: f64) -> String {
    let s = format!("{}", d.abs());
    if d < 0.0 { format!("m{s}") } else { s }
}

/// Exactly the kind's own section is present.
fn check_sections(cfg: &ScenarioConfig, src: &Source) -> Result<(), ConfigError> {
    let present = [
        ("schedule", cfg.schedule.is_some(), ScenarioKind::Schedule),
        ("zigzag", cfg.zigzag.is_some(), ScenarioKind::Zigzag),
        (
            "turning_circle",
            cfg.turning_circle.is_some(),
            ScenarioKind::TurningCircle,
        ),
        ("pitch", cfg.pitch.is_some(), ScenarioKind::Pitch),
        ("hover", cfg.hover.is_some(), ScenarioKind::Hover),
        ("flight", cfg.flight.is_some(), ScenarioKind::Flight),
        ("phase", !cfg.phase.is_empty(), ScenarioKind::Transition),
    ];
    for (key, there, kind) in present {
        if there && kind != cfg.kind {
            return Err(src.invalid(
                key,
                format!(
                    "absent for kind = \"{}\" (it belongs to kind = \"{}\")",
                    cfg.kind.as_str(),
                    kind.as_str()
                ),
                "a [".to_string() + key + "] section",
            ));
        }
        let optional = matches!(
            kind,
            ScenarioKind::Schedule | ScenarioKind::Hover | ScenarioKind::Flight
        );
        if !there && kind == cfg.kind && !optional {
            return Err(src.invalid(
                key,
                format!("present for kind = \"{}\"", kind.as_str()),
                "missing",
            ));
        }
    }
    Ok(())
}

struct Ctx<'a> {
    src: &'a Source,
    vehicle: &'a Vehicle,
}

impl Ctx<'_> {
    fn signal(&self, key: &str, s: &SignalConfig) -> Result<Signal, ConfigError> {
        match (&s.value, &s.points) {
            (Some(v), None) => Ok(Signal::Constant(*v)),
            (None, Some(points)) => {
                if let Some((i, p)) = points.iter().enumerate().find(|(_, p)| p[0] < 0.0) {
                    return Err(self.src.invalid(
                        &format!("{key}.points[{i}]"),
                        "a time >= 0 s",
                        p[0],
                    ));
                }
                let b = Breakpoints::new(points).ok_or_else(|| {
                    self.src.invalid(
                        &format!("{key}.points"),
                        "a non-empty list of [t_s, value] with strictly increasing t_s",
                        format!("{points:?}"),
                    )
                })?;
                Ok(match s.interpolation {
                    Interpolation::Linear => Signal::Linear(b),
                    Interpolation::Step => Signal::Step(b),
                })
            }
            (Some(_), Some(_)) => Err(self.src.invalid(
                &format!("{key}.value"),
                "given alone (points is also given; keep one)",
                "both",
            )),
            (None, None) => Err(self
                .src
                .invalid(key, "given `value` or `points`", "neither")),
        }
    }

    /// Surfaces matching a name, or every surface of a kind.
    fn surfaces(&self, key: &str, target: &str) -> Result<SurfaceMask, ConfigError> {
        let mut mask = [false; MAX_SURFACES];
        let surfaces = self.vehicle.surfaces();
        for (k, s) in surfaces.iter().enumerate() {
            mask[k] = s.name() == target
                || (s.kind().as_str() == target && !surfaces.iter().any(|o| o.name() == target));
        }
        if !mask.iter().any(|m| *m) {
            let names: Vec<&str> = surfaces.iter().map(|s| s.name()).collect();
            return Err(self.src.invalid(
                key,
                format!(
                    "a control surface of the vehicle: one of [{}] or a kind (rudder, flap)",
                    names.join(", ")
                ),
                format!("{target:?}"),
            ));
        }
        Ok(mask)
    }

    fn surface_signals(
        &self,
        act: &mut ActuatorSchedule,
        key: &str,
        map: &BTreeMap<String, SignalConfig>,
    ) -> Result<(), ConfigError> {
        for (target, sc) in map {
            let k = format!("{key}.{target}");
            let mask = self.surfaces(&k, target)?;
            let sig = self.signal(&k, sc)?.scaled(1f64.to_radians());
            for (i, on) in mask.iter().enumerate() {
                if *on {
                    act.set_surface(i, sig.clone());
                }
            }
        }
        Ok(())
    }

    fn thrusters(&self, key: &str, target: &str) -> Result<Vec<usize>, ConfigError> {
        let ths = self.vehicle.thrusters();
        let idx: Vec<usize> = (0..ths.len())
            .filter(|&k| target == "all" || ths[k].name() == target)
            .collect();
        if idx.is_empty() {
            let names: Vec<&str> = ths.iter().map(|t| t.name()).collect();
            return Err(self.src.invalid(
                key,
                format!(
                    "a thruster of the vehicle: one of [{}] or `all`",
                    names.join(", ")
                ),
                format!("{target:?}"),
            ));
        }
        Ok(idx)
    }

    fn thruster_signals(
        &self,
        act: &mut ActuatorSchedule,
        section: &str,
        volts: &BTreeMap<String, SignalConfig>,
        fractions: &BTreeMap<String, SignalConfig>,
    ) -> Result<(), ConfigError> {
        for (target, sc) in volts {
            let k = format!("{section}.thruster_v.{target}");
            if fractions.contains_key(target) {
                return Err(self.src.invalid(
                    &k,
                    format!("given alone ({section}.thruster_fraction.{target} is also given)"),
                    "both",
                ));
            }
            let sig = self.signal(&k, sc)?;
            for i in self.thrusters(&k, target)? {
                act.set_thruster(i, sig.clone());
            }
        }
        for (target, sc) in fractions {
            let k = format!("{section}.thruster_fraction.{target}");
            let values = sc
                .value
                .into_iter()
                .chain(sc.points.iter().flatten().map(|p| p[1]));
            if let Some(f) = values.into_iter().find(|f| !(-1.0..=1.0).contains(f)) {
                return Err(self.src.invalid(&k, "fractions in [-1, 1]", f));
            }
            let sig = self.signal(&k, sc)?;
            for i in self.thrusters(&k, target)? {
                act.set_thruster(i, sig.scaled(self.vehicle.thrusters()[i].max_command_v()));
            }
        }
        Ok(())
    }

    /// A constant command on every thruster, from volts or a fraction of V_max.
    fn constant_thrust(
        &self,
        act: &mut ActuatorSchedule,
        section: &str,
        volts: Option<f64>,
        fraction: Option<f64>,
    ) -> Result<(), ConfigError> {
        let ths = self.vehicle.thrusters();
        if ths.is_empty() {
            return Err(self.src.invalid(
                section,
                "used with a vehicle that has a [[thruster]]",
                format!("vehicle {:?} has none", self.vehicle.name()),
            ));
        }
        for (k, th) in ths.iter().enumerate() {
            let v = match (volts, fraction) {
                (Some(v), None) => v,
                (None, Some(f)) => {
                    if !(-1.0..=1.0).contains(&f) {
                        return Err(self.src.invalid(
                            &format!("{section}.thruster_fraction"),
                            "in [-1, 1]",
                            f,
                        ));
                    }
                    f * th.max_command_v()
                }
                (Some(_), Some(_)) => {
                    return Err(self.src.invalid(
                        &format!("{section}.thruster_fraction"),
                        format!("given alone ({section}.thruster_v is also given; keep one)"),
                        "both",
                    ));
                }
                (None, None) => {
                    return Err(self.src.invalid(
                        section,
                        "given thruster_v or thruster_fraction",
                        "neither",
                    ));
                }
            };
            act.set_thruster(k, Signal::Constant(v));
        }
        Ok(())
    }

    fn first_thruster_v(&self, act: &ActuatorSchedule) -> f64 {
        let mut u = crate::vehicle::Inputs::default();
        act.apply(0.0, &mut u);
        u.thrusters_v[0]
    }
}
