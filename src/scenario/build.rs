//! Validation of scenario files into [`Scenario`]s: the settings, the vehicle, the initial
//! state and the name that every kind shares, then one function per kind that turns its
//! section into cases. Reads `crate::config` (the parsed file and its [`Source`] for messages)
//! and loads the vehicle file; the vehicle of a file that names none comes from the caller's
//! [`Overrides::default_vehicle`].

mod inputs;
mod transition;
pub(super) mod trim;

use super::flight::Flight;
use super::manoeuvre::{SurfaceMask, TurningCircle, Zigzag};
use super::schedule::{ActuatorSchedule, PiecewiseLinear, Schedule};
use super::settings::Integrator;
use super::signal::Signal;
use super::{Case, Plan, RunSettings, Scenario};
use crate::config::{
    CommonConfig, ConfigError, FlightConfig, HoverConfig, InitialConfig, Overrides, PitchConfig,
    ScenarioConfig, ScheduleConfig, SignalConfig, Source, TurningCircleConfig, VehicleConfig,
    VehicleFile, ZigzagConfig,
};
use crate::control::Autopilot;
use crate::integrator::Tolerances;
use crate::math::EulerZyx;
use crate::vehicle::{State, Vehicle};
use nalgebra::{Vector3, Vector6};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

pub(super) fn load(path: &Path, overrides: &Overrides) -> Result<Scenario, ConfigError> {
    from_source(&Source::load(path)?, overrides, None)
}

/// Parses a scenario's text, applies the overrides and validates it with its vehicle: the one
/// given, else the vehicle file it names (or the override's, or the default).
pub(super) fn from_source(
    src: &Source,
    overrides: &Overrides,
    vehicle: Option<VehicleFile>,
) -> Result<Scenario, ConfigError> {
    let cfg = ScenarioConfig::parse(src)?;
    if let Some(dt) = overrides.dt_s
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(dt_invalid(src, true, "a finite number of seconds > 0", dt));
    }
    from_config(&cfg, src, overrides, vehicle)
}

/// Validates a parsed scenario file (`src` gives the path and line numbers).
fn from_config(
    cfg: &ScenarioConfig,
    src: &Source,
    overrides: &Overrides,
    given: Option<VehicleFile>,
) -> Result<Scenario, ConfigError> {
    let common = cfg.common();
    let settings = run_settings(common, overrides, src)?;
    let euler = initial_attitude(&common.initial, src)?;
    let (vehicle_path, file) = vehicle(common, overrides, given, src)?;
    let ini = &common.initial;
    let mut initial = State::at_rest(Vector3::from(ini.position_m), euler);
    initial.v_b_m_s = Vector3::from(ini.velocity_m_s);
    initial.omega_b_rad_s = Vector3::from(ini.angular_velocity_rad_s);
    let name = scenario_name(common, src)?;
    if common.stop_at_max_depth && file.max_depth_m().is_none() {
        return Err(src.invalid(
            "stop_at_max_depth",
            format!(
                "false for a vehicle without max_depth_m ({})",
                vehicle_path.display()
            ),
            true,
        ));
    }
    let ctx = Ctx {
        src,
        vehicle: file.vehicle(),
        file: &file,
        vehicle_path: &vehicle_path,
        settings: &settings,
        dt_from_cli: overrides.dt_s.is_some(),
        name: &name,
        euler,
        initial: &initial,
    };
    let mut cases = match cfg {
        ScenarioConfig::Schedule(c) => schedule(&ctx, &c.schedule)?,
        ScenarioConfig::Zigzag(c) => zigzag(&ctx, &c.zigzag)?,
        ScenarioConfig::TurningCircle(c) => turning_circle(&ctx, &c.turning_circle)?,
        ScenarioConfig::Pitch(c) => pitch(&ctx, &c.pitch)?,
        ScenarioConfig::Hover(c) => hover(&ctx, &c.hover)?,
        ScenarioConfig::Flight(c) => flight(&ctx, &c.flight)?,
        ScenarioConfig::Transition(c) => transition::transition(&ctx, c)?,
    };
    if let Some(t) = &common.initial.trim {
        let req = trim::TrimRequest {
            src,
            common,
            kind: cfg.kind(),
            vehicle: file.vehicle(),
            t0_s: settings.start_time_s(),
            trim: t,
        };
        trim::apply(&req, &mut initial, &mut cases)?;
    }
    Ok(Scenario {
        name,
        kind: cfg.kind(),
        vehicle_path,
        vehicle: file,
        settings,
        initial,
        cases,
        stop_at_max_depth: common.stop_at_max_depth,
    })
}

/// The run settings from the file's keys, with the `--dt` override.
fn run_settings(
    c: &CommonConfig,
    overrides: &Overrides,
    src: &Source,
) -> Result<RunSettings, ConfigError> {
    let dt_s = overrides.dt_s.unwrap_or(c.dt_s);
    let settings = RunSettings::new(dt_s, c.duration_s)
        .and_then(|s| s.with_start_time_s(c.start_time_s))
        .and_then(|s| s.with_decimation(c.output.decimation))
        .map_err(|e| {
            if e.key == "dt_s" {
                dt_invalid(src, overrides.dt_s.is_some(), e.constraint, e.value)
            } else {
                src.invalid(e.key, e.constraint, e.value)
            }
        })?;
    Ok(settings
        .with_integrator(integrator(c, src)?)
        .with_input_timing(c.input_timing))
}

/// Dormand-Prince's tolerances when the file leaves them out: a relative error of 1e-6 is
/// below what a vehicle's published coefficients resolve; the absolute one keeps the scale of
/// a state slot passing through zero (a velocity, a quaternion component) at 1e-9 of its unit.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// See [`DEFAULT_RTOL`].
pub const DEFAULT_ATOL: f64 = 1e-9;

/// The `integrator` with its tolerances; `rtol` and `atol` belong to `dopri5` alone.
fn integrator(c: &CommonConfig, src: &Source) -> Result<Integrator, ConfigError> {
    match c.integrator.fixed() {
        Some(method) => {
            for (key, v) in [("rtol", c.rtol), ("atol", c.atol)] {
                if let Some(v) = v {
                    return Err(src.invalid(
                        key,
                        format!("given only with integrator = \"dopri5\" (not \"{method}\")"),
                        v,
                    ));
                }
            }
            Ok(Integrator::Fixed(method))
        }
        None => {
            let (rtol, atol) = (
                c.rtol.unwrap_or(DEFAULT_RTOL),
                c.atol.unwrap_or(DEFAULT_ATOL),
            );
            Tolerances::new(rtol, atol)
                .map(Integrator::Dopri5)
                .map_err(|e| src.invalid(e.name, e.constraint, e.value))
        }
    }
}

/// A step out of its range, blamed on where it came from: `--dt` on the command line when the
/// caller overrode the file's step (`from_cli`), else the file's `dt_s` with its line.
fn dt_invalid(
    src: &Source,
    from_cli: bool,
    constraint: impl std::fmt::Display,
    value: impl std::fmt::Display,
) -> ConfigError {
    if from_cli {
        ConfigError::Invalid {
            path: PathBuf::from("command line"),
            line: None,
            key: "--dt".into(),
            constraint: constraint.to_string(),
            value: value.to_string(),
        }
    } else {
        src.invalid("dt_s", constraint, value)
    }
}

/// The initial attitude, from degrees or radians (not both).
fn initial_attitude(ini: &InitialConfig, src: &Source) -> Result<EulerZyx, ConfigError> {
    Ok(match (ini.euler_deg, ini.euler_rad) {
        (Some(_), Some(r)) => {
            return Err(src.invalid(
                "initial.euler_rad",
                "given alone (initial.euler_deg is also given; keep one)",
                format!("{r:?}"),
            ));
        }
        (Some(d), None) => EulerZyx::from_degrees(d[0], d[1], d[2]),
        (None, Some(r)) => EulerZyx {
            roll: r[0],
            pitch: r[1],
            yaw: r[2],
        },
        (None, None) => EulerZyx::default(),
    })
}

/// The vehicle file (`--vehicle`, else the file's `vehicle` relative to it, else the caller's
/// default) and the vehicle: the one given, else that file's, loaded and validated.
fn vehicle(
    c: &CommonConfig,
    overrides: &Overrides,
    given: Option<VehicleFile>,
    src: &Source,
) -> Result<(PathBuf, VehicleFile), ConfigError> {
    let path = match (&overrides.vehicle, &c.vehicle, &overrides.default_vehicle) {
        (Some(p), _, _) => p.clone(),
        (None, Some(v), _) => src.resolve(v),
        (None, None, Some(d)) => d.clone(),
        (None, None, None) => {
            return Err(src.invalid(
                "vehicle",
                "the path of a vehicle file, relative to the scenario file (no default vehicle \
                 was supplied)",
                "none",
            ));
        }
    };
    if let Some(v) = given {
        return Ok((path, v));
    }
    if overrides.vehicle.is_none() && !path.is_file() {
        return Err(src.invalid(
            "vehicle",
            "the path of an existing vehicle file (relative to the scenario file)",
            format!(
                "{:?} (looked for {})",
                c.vehicle.as_deref().unwrap_or("the default vehicle"),
                path.display()
            ),
        ));
    }
    let (vcfg, vsrc) = VehicleConfig::load(&path)?;
    Ok((path, vcfg.build_file(&vsrc)?))
}

/// The scenario's name (default: the file stem), safe as a file name and short enough.
fn scenario_name(c: &CommonConfig, src: &Source) -> Result<String, ConfigError> {
    let name = c.name.clone().unwrap_or_else(|| {
        src.path()
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario")
            .to_string()
    });
    if !crate::config::is_safe_name(&name) {
        return Err(src.invalid(
            "name",
            "a file-name-safe name (letters, digits, '_', '-', '.'; not starting with '.')",
            format!("{name:?}"),
        ));
    }
    check_name_length(src, "name", &name, &format!("{} bytes", name.len()))?;
    Ok(name)
}

/// What each kind's validation reads besides its own section.
struct Ctx<'a> {
    /// The scenario file, for messages.
    src: &'a Source,
    vehicle: &'a Vehicle,
    /// The vehicle file: the vehicle with its flight controller and transition settings.
    file: &'a VehicleFile,
    vehicle_path: &'a Path,
    settings: &'a RunSettings,
    /// Whether the step came from the command line (`--dt`), for messages.
    dt_from_cli: bool,
    /// The scenario's name.
    name: &'a str,
    /// The initial attitude as given.
    euler: EulerZyx,
    initial: &'a State,
}

impl Ctx<'_> {
    /// The scenario's one case, named after it.
    fn single_case(&self, parameters: Value, plan: Plan) -> Vec<Case> {
        vec![Case {
            name: self.name.to_string(),
            parameters,
            plan,
        }]
    }
}

/// `kind = "schedule"`: an external wrench and actuator signals.
fn schedule(ctx: &Ctx<'_>, sc: &ScheduleConfig) -> Result<Vec<Case>, ConfigError> {
    let src = ctx.src;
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
    let schedule = Schedule::new(sc.wrench_frame, wrench).with_actuators(act);
    Ok(ctx.single_case(json!({}), Plan::Schedule(schedule)))
}

/// `kind = "pitch"`: a flap signal at constant thrust.
fn pitch(ctx: &Ctx<'_>, p: &PitchConfig) -> Result<Vec<Case>, ConfigError> {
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
    let schedule = Schedule::new(Default::default(), None).with_actuators(act);
    Ok(ctx.single_case(json!({}), Plan::Schedule(schedule)))
}

/// `kind = "zigzag"`: rudder ±δ reversed at ±ψ_s, at constant thrust.
fn zigzag(ctx: &Ctx<'_>, z: &ZigzagConfig) -> Result<Vec<Case>, ConfigError> {
    let src = ctx.src;
    crate::config::positive(src, "zigzag.rudder_deg", z.rudder_deg)?;
    crate::config::positive(src, "zigzag.heading_switch_deg", z.heading_switch_deg)?;
    let mut act = ActuatorSchedule::default();
    ctx.constant_thrust(&mut act, "zigzag", z.thruster_v, z.thruster_fraction)?;
    let mask = ctx.surfaces("zigzag.surface", z.surface.as_deref().unwrap_or("rudder"))?;
    // Default window: after the first 20 s (the start-up transient), or the whole run when it is
    // shorter.
    let (t0, duration) = (ctx.settings.start_time_s(), ctx.settings.duration_s());
    let skip = if duration > 20.0 { 20.0 } else { 0.0 };
    let (start, end) = (t0, t0 + duration);
    let window = z.metrics_window_s.unwrap_or([start + skip, end]);
    if !(window[0] >= start && window[0] < window[1]) {
        return Err(src.invalid(
            "zigzag.metrics_window_s",
            "[t0, t1] with start_time_s <= t0 < t1",
            format!("{window:?}"),
        ));
    }
    let mut parameters = json!({
        "rudder_deg": z.rudder_deg,
        "heading_switch_deg": z.heading_switch_deg,
    });
    let (thrust_key, thrust) = ctx.first_thruster_parameter(&act);
    parameters[thrust_key] = json!(thrust);
    let zigzag = Zigzag::new(
        act,
        mask,
        z.rudder_deg.to_radians(),
        z.heading_switch_deg.to_radians(),
        z.reversal,
        (window[0], window[1]),
        ctx.euler.yaw,
    )
    .with_length_m(ctx.file.length_m());
    Ok(ctx.single_case(parameters, Plan::Zigzag(zigzag)))
}

/// `kind = "turning_circle"`: one case per rudder angle, at constant thrust.
fn turning_circle(ctx: &Ctx<'_>, tc: &TurningCircleConfig) -> Result<Vec<Case>, ConfigError> {
    let src = ctx.src;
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
    let x0 = ctx.initial.to_vector();
    let mut cases = Vec::with_capacity(tc.rudder_deg.len());
    for (i, &d) in tc.rudder_deg.iter().enumerate() {
        if tc.rudder_deg[..i].contains(&d) {
            return Err(src.invalid(
                &format!("turning_circle.rudder_deg[{i}]"),
                "distinct from the other angles (each is a case)",
                d,
            ));
        }
        let case_name = format!("{}-rudder-{}deg", ctx.name, fmt_angle(d));
        let key = format!("turning_circle.rudder_deg[{i}]");
        let value = format!("{d:?} (case name of {} bytes)", case_name.len());
        check_name_length(src, &key, &case_name, &value)?;
        let mut parameters = json!({ "rudder_deg": d });
        let (thrust_key, thrust) = ctx.first_thruster_parameter(&act);
        parameters[thrust_key] = json!(thrust);
        cases.push(Case {
            name: case_name,
            parameters,
            plan: Plan::TurningCircle(
                TurningCircle::new(act.clone(), mask, d.to_radians(), &x0)
                    .with_criteria(ctx.file.length_m(), rudder_limit_deg(ctx, &mask, d)),
            ),
        });
    }
    Ok(cases)
}

/// The smallest deflection limit, deg, of the surfaces in `mask` in the direction of the
/// rudder angle `d` (deg): the largest angle the turn can have on all of them.
fn rudder_limit_deg(ctx: &Ctx<'_>, mask: &SurfaceMask, d: f64) -> f64 {
    ctx.vehicle
        .surfaces()
        .iter()
        .zip(mask)
        .filter(|(_, on)| **on)
        .map(|(s, _)| {
            let (lo, hi) = s.limits_rad();
            if d < 0.0 { -lo } else { hi }.to_degrees()
        })
        .fold(f64::INFINITY, f64::min)
}

/// `kind = "hover"`: the autopilot holds an altitude (default: the initial one), level, at the
/// initial heading.
fn hover(ctx: &Ctx<'_>, h: &HoverConfig) -> Result<Vec<Case>, ConfigError> {
    let autopilot = ctx.scenario_autopilot()?;
    let setpoints = [
        Signal::Constant(h.altitude_m.unwrap_or(-ctx.initial.p_n_m.z)),
        Signal::Constant(0.0),
        Signal::Constant(0.0),
        Signal::Constant(ctx.euler.yaw),
    ];
    flight_case(ctx, autopilot, setpoints)
}

/// `kind = "flight"`: the autopilot tracks setpoint signals (defaults: the initial altitude,
/// level, the initial heading).
fn flight(ctx: &Ctx<'_>, f: &FlightConfig) -> Result<Vec<Case>, ConfigError> {
    let autopilot = ctx.scenario_autopilot()?;
    let deg = 1f64.to_radians();
    let sig = |c: &Option<SignalConfig>, key: &str, default: f64, k: f64| match c {
        Some(c) => ctx.signal(&format!("flight.{key}"), c).map(|s| s.scaled(k)),
        None => Ok(Signal::Constant(default)),
    };
    let setpoints = [
        sig(&f.altitude_m, "altitude_m", -ctx.initial.p_n_m.z, 1.0)?,
        sig(&f.roll_deg, "roll_deg", 0.0, deg)?,
        sig(&f.pitch_deg, "pitch_deg", 0.0, deg)?,
        sig(&f.yaw_deg, "yaw_deg", ctx.euler.yaw, deg)?,
    ];
    flight_case(ctx, autopilot, setpoints)
}

/// The one case of `hover` and `flight`, once the step is checked against the autopilot's
/// period.
fn flight_case(
    ctx: &Ctx<'_>,
    autopilot: &Autopilot,
    setpoints: [Signal; 4],
) -> Result<Vec<Case>, ConfigError> {
    check_autopilot_period(ctx, autopilot)?;
    let flight = Flight::new(autopilot.clone(), ctx.vehicle.rotors().to_vec(), setpoints);
    Ok(ctx.single_case(json!({}), Plan::Flight(Box::new(flight))))
}

/// A discrete autopilot ticks at most once per step: dt ≤ 1/rate.
fn check_autopilot_period(ctx: &Ctx<'_>, autopilot: &Autopilot) -> Result<(), ConfigError> {
    let dt = ctx.settings.dt_s();
    if let Some(rate) = autopilot.rate_hz()
        && rate * dt > 1.0 + 1e-9
    {
        return Err(dt_invalid(
            ctx.src,
            ctx.dt_from_cli,
            format!("<= the autopilot's period 1/{rate} Hz = {} s", 1.0 / rate),
            dt,
        ));
    }
    Ok(())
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
