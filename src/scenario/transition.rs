//! The `transition` kind: phases underwater, at the surface while the arms move, and in flight,
//! each ending on an event (surface or water crossing located inside the step, arms done) or at
//! a time (paper §4, Fig. 9 and 10; the published model's saved run).

use super::flight::Flight;
use super::runner::{Driver, Flow};
use super::schedule::ActuatorSchedule;
use crate::config::SurfaceBehaviour;
use crate::math::{Attitude, EulerZyx};
use crate::vehicle::{IDX_QUAT, IDX_VEL, Inputs, Medium, State, StateVector};
use serde_json::{Value, json};

/// Arm motion at the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmMotion {
    /// Retracted → extended (water to air).
    Extend,
    /// Extended → retracted (air to water).
    Retract,
}

/// The arms' state machine: retracted → extending → extended → retracting → retracted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Arms {
    /// Folded into the body: rotors off.
    Retracted,
    /// Unfolding since the given time, s.
    Extending(f64),
    /// Out: rotors may act.
    Extended,
    /// Folding since the given time, s.
    Retracting(f64),
}

impl Arms {
    /// The CSV code: 0 retracted, 1 extending, 2 extended, 3 retracting.
    pub fn code(self) -> f64 {
        match self {
            Arms::Retracted => 0.0,
            Arms::Extending(_) => 1.0,
            Arms::Extended => 2.0,
            Arms::Retracting(_) => 3.0,
        }
    }
}

/// When a phase ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// At the located upward crossing of z = 0 (leaving the water).
    Surface,
    /// At the located downward crossing of z = 0 (entering the water).
    Water,
    /// At this time, s.
    Time(f64),
    /// When the arm motion is complete.
    Arms,
    /// At the end of the run.
    End,
}

/// What a phase does.
#[derive(Debug, Clone)]
pub enum PhaseKind {
    /// Water dynamics; thruster and surfaces on their schedules; rotors off.
    Underwater(Box<ActuatorSchedule>),
    /// At the surface while the arms move: held (the published behaviour) or floating (the
    /// medium by the switch rule ζ = 1 when z < 0, kept at least the dwell time after a change).
    Surface {
        /// Extend or retract.
        arms: ArmMotion,
        /// Hold or float.
        behaviour: SurfaceBehaviour,
        /// On leaving the phase, set roll and pitch to 0 (the published model's reset).
        level_on_exit: bool,
        /// On leaving the phase, set z to 0 (the published model's reset).
        surface_on_exit: bool,
    },
    /// Air dynamics with the vehicle's autopilot tracking setpoints.
    Flight(Box<Flight>),
}

/// One phase.
#[derive(Debug, Clone)]
pub struct Phase {
    /// Name, for the event log.
    pub name: String,
    /// What it does.
    pub kind: PhaseKind,
    /// When it ends.
    pub until: Until,
}

/// Runs the phases in order.
#[derive(Debug, Clone)]
pub struct Transition {
    phases: Vec<Phase>,
    current: usize,
    arms: Arms,
    extend_s: f64,
    retract_s: f64,
    dwell_s: f64,
    medium: Medium,
    blend: bool,
    last_switch_s: f64,
    events: Vec<(f64, String)>,
    arm_times: Vec<(f64, f64, &'static str)>,
}

impl Transition {
    /// Phases with the vehicle's arm times (s) and switch dwell (s); the arms start retracted
    /// when the first phase is underwater or extends them, else extended.
    ///
    /// With the `blend` rule every phase but a hold uses [`Medium::Blend`] (partial immersion);
    /// with `switch` the phase decides the medium, floating uses the switch rule.
    pub fn new(
        phases: Vec<Phase>,
        extend_s: f64,
        retract_s: f64,
        dwell_s: f64,
        rule: crate::config::MediumRule,
    ) -> Self {
        let blend = rule == crate::config::MediumRule::Blend;
        let arms = match phases.first().map(|p| &p.kind) {
            Some(PhaseKind::Underwater(_))
            | Some(PhaseKind::Surface {
                arms: ArmMotion::Extend,
                ..
            }) => Arms::Retracted,
            _ => Arms::Extended,
        };
        let medium = match phases.first().map(|p| &p.kind) {
            _ if blend => Medium::Blend,
            Some(PhaseKind::Flight(_)) => Medium::Air,
            _ => Medium::Water,
        };
        Self {
            phases,
            current: 0,
            arms,
            extend_s,
            retract_s,
            dwell_s,
            medium,
            blend,
            last_switch_s: f64::NEG_INFINITY,
            events: Vec::new(),
            arm_times: Vec::new(),
        }
    }

    fn phase(&self) -> &Phase {
        &self.phases[self.current]
    }

    fn arms_done_at(&self) -> Option<f64> {
        match self.arms {
            Arms::Extending(t0) => Some(t0 + self.extend_s),
            Arms::Retracting(t0) => Some(t0 + self.retract_s),
            _ => None,
        }
    }

    fn start_phase(&mut self, t: f64, x: &mut StateVector) {
        self.events
            .push((t, format!("start {}", self.phase().name)));
        match &mut self.phases[self.current].kind {
            PhaseKind::Underwater(_) => self.set_medium(t, Medium::Water),
            PhaseKind::Surface {
                arms, behaviour, ..
            } => {
                self.arms = match arms {
                    ArmMotion::Extend => Arms::Extending(t),
                    ArmMotion::Retract => Arms::Retracting(t),
                };
                if *behaviour == SurfaceBehaviour::Hold {
                    x.fixed_rows_mut::<6>(IDX_VEL).fill(0.0);
                }
            }
            PhaseKind::Flight(f) => {
                f.initialize(t, x);
                self.set_medium(t, Medium::Air);
            }
        }
    }

    fn end_phase(&mut self, t: f64, x: &mut StateVector) {
        if let PhaseKind::Surface {
            level_on_exit,
            surface_on_exit,
            ..
        } = self.phase().kind
        {
            let mut s = State::from_vector(x);
            if level_on_exit {
                let e = s.euler();
                s.attitude = Attitude::from_euler_zyx(EulerZyx {
                    roll: 0.0,
                    pitch: 0.0,
                    yaw: e.yaw,
                });
            }
            if surface_on_exit {
                s.p_n_m.z = 0.0;
            }
            // Position and attitude only: the auxiliary states (lags, controllers) are kept.
            let v = s.to_vector();
            x.fixed_rows_mut::<{ IDX_QUAT + 4 }>(0)
                .copy_from(&v.fixed_rows::<{ IDX_QUAT + 4 }>(0));
        }
        if let Some(done) = self.arms_done_at()
            && t + 1e-9 >= done
        {
            self.finish_arms(done);
        }
        self.events.push((t, format!("end {}", self.phase().name)));
    }

    fn finish_arms(&mut self, t: f64) {
        let (start, what, next) = match self.arms {
            Arms::Extending(t0) => (t0, "extend", Arms::Extended),
            Arms::Retracting(t0) => (t0, "retract", Arms::Retracted),
            other => (t, "", other),
        };
        if !what.is_empty() {
            self.arm_times.push((start, t, what));
            self.events.push((t, format!("arms {what}ed")));
        }
        self.arms = next;
    }

    fn set_medium(&mut self, t: f64, m: Medium) {
        let m = if self.blend { Medium::Blend } else { m };
        if m != self.medium {
            self.medium = m;
            self.last_switch_s = t;
            self.events.push((
                t,
                format!("medium {}", if m == Medium::Air { "air" } else { "water" }),
            ));
        }
    }

    /// Metrics: the event log, phase and arm-motion times, and per flight phase the loop
    /// metrics with the altitude RMSE.
    pub fn to_json(&self) -> Value {
        let flights: Vec<Value> = self
            .phases
            .iter()
            .filter_map(|p| match &p.kind {
                PhaseKind::Flight(f) => Some(json!({ "phase": p.name, "metrics": f.to_json() })),
                _ => None,
            })
            .collect();
        let rmse = flights
            .iter()
            .filter_map(|f| f["metrics"]["altitude_rmse_m"].as_f64())
            .fold(None, |a: Option<f64>, b| Some(a.map_or(b, |a| a.max(b))));
        json!({
            "events": self.events.iter().map(|(t, e)| json!({ "t_s": t, "event": e })).collect::<Vec<_>>(),
            "arm_motions": self.arm_times.iter().map(|(a, b, w)| json!({ "motion": w, "start_s": a, "end_s": b })).collect::<Vec<_>>(),
            "altitude_rmse_m": rmse,
            "flight": flights,
        })
    }
}

impl Driver for Transition {
    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        self.start_phase(t0, x);
    }

    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        match &self.phase().kind {
            PhaseKind::Underwater(act) => {
                let mut u = Inputs {
                    medium: self.medium,
                    ..Inputs::default()
                };
                act.apply(t, &mut u);
                u
            }
            PhaseKind::Surface { behaviour, .. } => Inputs {
                medium: self.medium,
                frozen: *behaviour == SurfaceBehaviour::Hold,
                ..Inputs::default()
            },
            PhaseKind::Flight(f) => {
                let mut u = f.inputs(t, x);
                u.rotors_on = self.arms == Arms::Extended;
                u.medium = self.medium;
                u
            }
        }
    }

    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        match &self.phase().kind {
            PhaseKind::Underwater(act) => {
                let mut u = Inputs {
                    medium: self.medium,
                    ..Inputs::default()
                };
                act.apply_before(t, &mut u);
                u
            }
            PhaseKind::Flight(f) => {
                let mut u = f.inputs_before(t, x);
                u.rotors_on = self.arms == Arms::Extended;
                u.medium = self.medium;
                u
            }
            PhaseKind::Surface { .. } => self.inputs(t, x),
        }
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        match &self.phase().kind {
            PhaseKind::Underwater(act) => act.next_breakpoint(t),
            PhaseKind::Flight(f) => f.next_breakpoint(t),
            PhaseKind::Surface { .. } => None,
        }
    }

    fn event(&self, t: f64, x: &StateVector) -> Option<f64> {
        match self.phase().until {
            Until::Surface => Some(-x[2]),
            Until::Water => Some(x[2]),
            Until::Time(te) => Some(t - te),
            Until::Arms => self.arms_done_at().map(|d| t - d),
            Until::End => None,
        }
    }

    fn on_event(&mut self, t: f64, x: &mut StateVector) -> Flow {
        self.end_phase(t, x);
        if self.current + 1 == self.phases.len() {
            return Flow::Stop;
        }
        self.current += 1;
        self.start_phase(t, x);
        Flow::Continue
    }

    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        if let PhaseKind::Flight(f) = &mut self.phases[self.current].kind {
            f.after_step(t, x);
        }
        if let Some(done) = self.arms_done_at()
            && t + 1e-9 >= done
            && self.phase().until != Until::Arms
        {
            self.finish_arms(done);
        }
        // Floating at the surface: the switch rule, at step boundaries, with the dwell (blend
        // needs no switching).
        if let PhaseKind::Surface {
            behaviour: SurfaceBehaviour::Float,
            ..
        } = self.phase().kind
            && !self.blend
        {
            let rule = if x[2] < 0.0 {
                Medium::Air
            } else {
                Medium::Water
            };
            if rule != self.medium && t - self.last_switch_s >= self.dwell_s {
                self.set_medium(t, rule);
            }
        }
        Flow::Continue
    }

    /// `phase`, `arms`, then a flight's setpoint columns (`altitude_ref_m`, `roll_ref_deg`,
    /// `pitch_ref_deg`, `yaw_ref_deg`), NaN outside the flight phases.
    fn extra_columns(&self) -> Vec<String> {
        use crate::output::schema::{ARMS, PHASE};
        let mut columns = vec![PHASE.to_string(), ARMS.to_string()];
        columns.extend(crate::scenario::flight::SETPOINT_COLUMNS.map(String::from));
        columns
    }

    fn extras(&self, t: f64, x: &StateVector, inputs: &Inputs, out: &mut [f64]) {
        out[0] = self.current as f64;
        out[1] = self.arms.code();
        match &self.phase().kind {
            PhaseKind::Flight(f) => f.extras(t, x, inputs, &mut out[2..]),
            _ => out[2..].fill(f64::NAN),
        }
    }
}
