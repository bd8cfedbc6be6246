//! Validation of `kind = "transition"`: each `[[phase]]` checked in order against the arms'
//! state the phases before it leave (underwater with the arms in, flight with them out, a
//! surface phase moving them), its end condition on the scenario's clock, and the medium rule
//! against the vehicle's hull. A phase's keys are its kind's own by then (the parse rejects a
//! key of another kind).

use super::super::flight::Flight;
use super::super::schedule::ActuatorSchedule;
use super::super::signal::Signal;
use super::super::{ArmMotion, Case, Phase, PhaseKind, Plan, Transition, Until};
use super::{Ctx, check_autopilot_period};
use crate::config::{
    ArmsConfig, ConfigError, FlightPhaseConfig, MediumRule, PhaseConfig, PhaseKindConfig,
    ScenarioKind, SignalConfig, SurfacePhaseConfig, TransitionScenarioConfig,
    UnderwaterPhaseConfig, UntilConfig,
};
use serde_json::json;

/// `kind = "transition"`: one case, its phases in order.
pub(super) fn transition(
    ctx: &Ctx<'_>,
    t: &TransitionScenarioConfig,
) -> Result<Vec<Case>, ConfigError> {
    let src = ctx.src;
    let n = t.phase.len();
    if n == 0 {
        return Err(crate::config::missing_section(
            src,
            "phase",
            ScenarioKind::Transition,
        ));
    }
    if t.phase.iter().any(|p| p.kind() == PhaseKindConfig::Flight)
        && let Some(autopilot) = ctx.file.autopilot()
    {
        check_autopilot_period(ctx, autopilot)?;
    }
    let mut walk = Walk {
        ctx,
        n,
        prev: None,
        arms_out: None,
        last_end: ctx.settings.start_time_s(),
    };
    let mut phases = Vec::with_capacity(n);
    for (i, p) in t.phase.iter().enumerate() {
        phases.push(walk.phase(i, p)?);
    }
    let vt = ctx.file.transition();
    let rule = t.medium_rule.unwrap_or(vt.medium);
    if rule == MediumRule::Blend && ctx.vehicle.immersion().is_none() {
        return Err(src.invalid(
            "medium_rule",
            "\"switch\" for a vehicle without [transition] hull_length_m and hull_radius_m",
            "blend",
        ));
    }
    let transition = Transition::new(phases, vt.extend_s, vt.retract_s, vt.min_dwell_s, rule);
    Ok(ctx.single_case(
        json!({ "phases": n }),
        Plan::Transition(Box::new(transition)),
    ))
}

/// The walk through the phases: what the phases so far leave behind.
struct Walk<'c, 'a> {
    ctx: &'c Ctx<'a>,
    /// Number of phases.
    n: usize,
    /// The previous phase's kind.
    prev: Option<PhaseKindConfig>,
    /// Whether the arms are out as the phases so far leave them (None before a phase decides).
    arms_out: Option<bool>,
    /// The latest end time so far, s (the start time before any).
    last_end: f64,
}

impl Walk<'_, '_> {
    /// Phase `i`: its end, its name and what it does.
    fn phase(&mut self, i: usize, p: &PhaseConfig) -> Result<Phase, ConfigError> {
        let until = self.until(i, p)?;
        let name = p
            .name()
            .map_or_else(|| format!("{}-{i}", p.kind().as_str()), str::to_string);
        let kind = match p {
            PhaseConfig::Underwater(u) => self.underwater(i, u)?,
            PhaseConfig::Surface(s) => self.surface(i, s)?,
            PhaseConfig::Flight(f) => self.flight(i, f)?,
        };
        self.prev = Some(p.kind());
        Ok(Phase { name, kind, until })
    }

    /// When phase `i` ends (defaults: underwater at the surface, at the surface with the arms,
    /// in flight with the run); a time must be later than every earlier end.
    fn until(&mut self, i: usize, p: &PhaseConfig) -> Result<Until, ConfigError> {
        let src = self.ctx.src;
        let kind = p.kind();
        let until = p.until().unwrap_or(match kind {
            PhaseKindConfig::Underwater => UntilConfig::Surface,
            PhaseKindConfig::Surface => UntilConfig::Arms,
            PhaseKindConfig::Flight => UntilConfig::End,
        });
        Ok(match until {
            UntilConfig::Surface => Until::Surface,
            UntilConfig::Water => Until::Water,
            UntilConfig::Arms => {
                if kind != PhaseKindConfig::Surface {
                    return Err(src.invalid(
                        &key(i, "until"),
                        "`arms` only in a surface phase",
                        "arms",
                    ));
                }
                Until::Arms
            }
            UntilConfig::End => {
                if i + 1 != self.n {
                    return Err(src.invalid(
                        &key(i, "until"),
                        "`end` only in the last phase",
                        "end",
                    ));
                }
                Until::End
            }
            UntilConfig::Time => match p.until_time_s() {
                Some(t) if t > self.last_end => {
                    self.last_end = t;
                    Until::Time(t)
                }
                Some(t) => {
                    return Err(src.invalid(
                        &key(i, "until_time_s"),
                        format!(
                            "> start_time_s and every earlier phase's end ({} s)",
                            self.last_end
                        ),
                        t,
                    ));
                }
                None => {
                    return Err(src.invalid(
                        &key(i, "until_time_s"),
                        "given with until = \"time\"",
                        "missing",
                    ));
                }
            },
        })
    }

    /// An underwater phase: arms retracted, surface and thruster signals.
    fn underwater(
        &mut self,
        i: usize,
        p: &UnderwaterPhaseConfig,
    ) -> Result<PhaseKind, ConfigError> {
        let ctx = self.ctx;
        if self.arms_out == Some(true) {
            return Err(ctx.src.invalid(
                &key(i, "kind"),
                "with the arms retracted: first, or after a surface phase that retracts them",
                "underwater",
            ));
        }
        self.arms_out = Some(false);
        let mut act = ActuatorSchedule::default();
        ctx.surface_signals(&mut act, &key(i, "surface_deg"), &p.surface_deg)?;
        ctx.thruster_signals(
            &mut act,
            &format!("phase[{i}]"),
            &p.thruster_v,
            &p.thruster_fraction,
        )?;
        Ok(PhaseKind::Underwater(Box::new(act)))
    }

    /// A surface phase: an arm motion the arms can make (default: retract after a flight phase,
    /// else extend).
    fn surface(&mut self, i: usize, p: &SurfacePhaseConfig) -> Result<PhaseKind, ConfigError> {
        let arms = match p.arms {
            Some(ArmsConfig::Extend) => ArmMotion::Extend,
            Some(ArmsConfig::Retract) => ArmMotion::Retract,
            None if self.prev == Some(PhaseKindConfig::Flight) => ArmMotion::Retract,
            None => ArmMotion::Extend,
        };
        let extend = arms == ArmMotion::Extend;
        if self.arms_out == Some(extend) {
            return Err(self.ctx.src.invalid(
                &key(i, "arms"),
                format!(
                    "a motion the arms can make (they are already {})",
                    if extend { "extended" } else { "retracted" }
                ),
                if extend { "extend" } else { "retract" },
            ));
        }
        self.arms_out = Some(extend);
        Ok(PhaseKind::Surface {
            arms,
            behaviour: p.behaviour.unwrap_or(self.ctx.file.transition().surface),
            level_on_exit: p.level_on_exit,
            surface_on_exit: p.surface_on_exit,
        })
    }

    /// A flight phase: the vehicle's autopilot with the arms out, tracking setpoint signals
    /// (defaults: altitude 0, level, the initial heading).
    fn flight(&mut self, i: usize, p: &FlightPhaseConfig) -> Result<PhaseKind, ConfigError> {
        let ctx = self.ctx;
        let Some(autopilot) = ctx.file.autopilot() else {
            return Err(ctx.src.invalid(
                &key(i, "kind"),
                "a flight phase with a vehicle that has an [aerial.autopilot]",
                "flight",
            ));
        };
        if self.arms_out == Some(false) || self.prev == Some(PhaseKindConfig::Underwater) {
            return Err(ctx.src.invalid(
                &key(i, "kind"),
                "with the arms extended: first, or after a surface phase that extends them",
                "flight",
            ));
        }
        self.arms_out = Some(true);
        let deg = 1f64.to_radians();
        let sig = |c: &Option<SignalConfig>, k: &str, default: f64, scale: f64| match c {
            Some(c) => ctx.signal(&key(i, k), c).map(|s| s.scaled(scale)),
            None => Ok(Signal::Constant(default)),
        };
        let setpoints = [
            sig(&p.altitude_m, "altitude_m", 0.0, 1.0)?,
            sig(&p.roll_deg, "roll_deg", 0.0, deg)?,
            sig(&p.pitch_deg, "pitch_deg", 0.0, deg)?,
            sig(&p.yaw_deg, "yaw_deg", ctx.euler.yaw, deg)?,
        ];
        Ok(PhaseKind::Flight(Box::new(Flight::new(
            autopilot.clone(),
            ctx.vehicle.rotors().to_vec(),
            setpoints,
        ))))
    }
}

/// The key `phase[i].k`.
fn key(i: usize, k: &str) -> String {
    format!("phase[{i}].{k}")
}

#[cfg(test)]
mod tests {
    use super::super::super::Plan;
    use crate::config::{Overrides, PhaseConfig, ScenarioConfig, Source};
    use crate::scenario::Scenario;
    use std::path::{Path, PathBuf};

    /// Every shipped `kind = "transition"` file.
    fn shipped_transitions() -> Vec<PathBuf> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenarios");
        let mut out = Vec::new();
        for dir in [root.clone(), root.join("icinco2019")] {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_some_and(|e| e == "toml")
                    && std::fs::read_to_string(&path)
                        .unwrap()
                        .contains("kind = \"transition\"")
                {
                    out.push(path);
                }
            }
        }
        out.sort();
        out
    }

    /// The keys of a parsed phase that hold a value (every key a shipped file gives does).
    fn given_keys(p: &PhaseConfig) -> Vec<&'static str> {
        let mut keys = vec!["kind"];
        let mut add = |k: &'static str, there: bool| {
            if there {
                keys.push(k);
            }
        };
        add("name", p.name().is_some());
        add("until", p.until().is_some());
        add("until_time_s", p.until_time_s().is_some());
        match p {
            PhaseConfig::Underwater(u) => {
                add("surface_deg", !u.surface_deg.is_empty());
                add("thruster_v", !u.thruster_v.is_empty());
                add("thruster_fraction", !u.thruster_fraction.is_empty());
            }
            PhaseConfig::Surface(s) => {
                add("arms", s.arms.is_some());
                add("behaviour", s.behaviour.is_some());
                add("level_on_exit", s.level_on_exit);
                add("surface_on_exit", s.surface_on_exit);
            }
            PhaseConfig::Flight(f) => {
                add("altitude_m", f.altitude_m.is_some());
                add("roll_deg", f.roll_deg.is_some());
                add("pitch_deg", f.pitch_deg.is_some());
                add("yaw_deg", f.yaw_deg.is_some());
            }
        }
        keys.sort_unstable();
        keys
    }

    #[test]
    fn every_shipped_transition_parses_key_for_key_and_validates() {
        let files = shipped_transitions();
        assert!(files.len() >= 5, "{files:?}");
        for path in &files {
            let what = path.display();
            let src = Source::load(path).unwrap();
            let ScenarioConfig::Transition(t) = ScenarioConfig::parse(&src).unwrap() else {
                panic!("{what}: not a transition");
            };
            let raw: toml::Table = toml::from_str(src.text()).unwrap();
            let raw = raw["phase"].as_array().unwrap();
            assert_eq!(t.phase.len(), raw.len(), "{what}");
            for (i, (p, r)) in t.phase.iter().zip(raw).enumerate() {
                let r = r.as_table().unwrap();
                assert_eq!(Some(p.kind().as_str()), r["kind"].as_str(), "{what} [{i}]");
                assert_eq!(
                    p.name(),
                    r.get("name").and_then(|n| n.as_str()),
                    "{what} [{i}]"
                );
                assert_eq!(
                    p.until_time_s(),
                    r.get("until_time_s").and_then(|v| v.as_float()),
                    "{what} [{i}]"
                );
                let mut keys: Vec<&str> = r.keys().map(String::as_str).collect();
                keys.sort_unstable();
                assert_eq!(given_keys(p), keys, "{what} [{i}]");
            }
            let scenario = Scenario::load(path, &Overrides::default()).unwrap();
            let [case] = scenario.cases() else {
                panic!("{what}: one case");
            };
            assert!(matches!(case.plan(), Plan::Transition(_)), "{what}");
            assert_eq!(case.parameters()["phases"], raw.len(), "{what}");
        }
    }
}
