//! `[initial.trim]`: a scenario that starts from the steady cruise the trim solver finds
//! ([`crate::analysis::cruise`]) at its initial position and heading, under its own thrust and
//! external wrench at t0. The trim solves for the velocities, the roll and pitch, and one
//! deflection per surface kind; every surface that no signal of the scenario drives keeps its
//! trimmed deflection for the whole run, and a manoeuvre's own surfaces (a zigzag's rudder)
//! start from it.

use super::super::runner::Driver;
use super::super::{Case, Plan};
use crate::analysis::{self, Cruise, Thrust, Trim};
use crate::config::{CommonConfig, ConfigError, ScenarioKind, Source, TrimConfig};
use crate::vehicle::{Inputs, State, StateVector, Vehicle};
use serde_json::{Value, json};

/// The inputs a plan with open-loop commands gives at `t` (None for the autopilot's and the
/// transitions' plans).
fn plan_inputs(plan: &Plan, t: f64, x: &StateVector) -> Option<Inputs> {
    match plan {
        Plan::Schedule(s) => Some(s.inputs(t, x)),
        Plan::Zigzag(z) => Some(z.inputs(t, x)),
        Plan::TurningCircle(tc) => Some(tc.inputs(t, x)),
        Plan::Flight(_) | Plan::Transition(_) => None,
    }
}

/// What the scenario's trim needs besides its cases.
pub(super) struct TrimRequest<'a> {
    pub src: &'a Source,
    pub common: &'a CommonConfig,
    pub kind: ScenarioKind,
    pub vehicle: &'a Vehicle,
    pub t0_s: f64,
    pub trim: &'a TrimConfig,
}

/// Solves the trim, starts `initial` from it, and gives every case its trimmed surfaces and a
/// `trim` entry in its parameters.
pub(super) fn apply(
    req: &TrimRequest<'_>,
    initial: &mut State,
    cases: &mut [Case],
) -> Result<(), ConfigError> {
    let (src, ini) = (req.src, &req.common.initial);
    let left_out = "left out with [initial.trim], which solves for it";
    if ini.velocity_m_s != [0.0; 3] {
        return Err(src.invalid(
            "initial.velocity_m_s",
            left_out,
            format!("{:?}", ini.velocity_m_s),
        ));
    }
    if ini.angular_velocity_rad_s != [0.0; 3] {
        return Err(src.invalid(
            "initial.angular_velocity_rad_s",
            left_out,
            format!("{:?}", ini.angular_velocity_rad_s),
        ));
    }
    let euler = initial.euler();
    if euler.roll != 0.0 || euler.pitch != 0.0 {
        let key = if ini.euler_rad.is_some() {
            "initial.euler_rad"
        } else {
            "initial.euler_deg"
        };
        return Err(src.invalid(
            key,
            "[0, 0, yaw] with [initial.trim], which solves for roll and pitch",
            format!("roll {} rad, pitch {} rad", euler.roll, euler.pitch),
        ));
    }
    if initial.p_n_m.z <= 0.0 {
        return Err(src.invalid(
            "initial.position_m",
            "under water (z > 0 m) for [initial.trim]",
            initial.p_n_m.z,
        ));
    }
    for (key, v) in [
        ("initial.trim.depth_rate_m_s", req.trim.depth_rate_m_s),
        ("initial.trim.turn_rate_deg_s", req.trim.turn_rate_deg_s),
    ] {
        if !v.is_finite() {
            return Err(src.invalid(key, "a finite number", v));
        }
    }
    let x = initial.to_vector();
    let Some(base) = cases
        .first()
        .and_then(|c| plan_inputs(&c.plan, req.t0_s, &x))
    else {
        return Err(src.invalid(
            "initial.trim",
            "for a kind on open-loop inputs (schedule, pitch, zigzag, turning_circle)",
            req.kind.as_str(),
        ));
    };
    let target = Cruise {
        position_m: initial.p_n_m,
        heading_rad: euler.yaw,
        depth_rate_m_s: req.trim.depth_rate_m_s,
        turn_rate_rad_s: req.trim.turn_rate_deg_s.to_radians(),
        thrust: Thrust::Given,
    };
    let trim = analysis::cruise(req.vehicle, &target, &base).map_err(|e| {
        src.invalid(
            "initial.trim",
            format!("a cruise the vehicle can hold under the scenario's thrust: {e}"),
            format!(
                "depth rate {} m/s, turn rate {} deg/s",
                req.trim.depth_rate_m_s, req.trim.turn_rate_deg_s
            ),
        )
    })?;
    *initial = State::from_vector(&trim.state);
    let n = req.vehicle.surfaces().len();
    let summary = to_json(&trim, req.trim);
    for case in cases {
        if let Some(act) = case.plan.base_mut() {
            act.fill_surfaces(&trim.inputs.surfaces_rad[..n]);
        }
        case.parameters["trim"] = summary.clone();
    }
    Ok(())
}

/// The trim as a case parameter: what was asked, and what was found ([`Trim::to_json`]).
fn to_json(trim: &Trim, asked: &TrimConfig) -> Value {
    let mut v = trim.to_json();
    v["depth_rate_m_s"] = json!(asked.depth_rate_m_s);
    v["turn_rate_deg_s"] = json!(asked.turn_rate_deg_s);
    v
}
