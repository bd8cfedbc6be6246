//! Closed-loop manoeuvre logic: the zigzag (rudder reversed on heading) and the turning
//! circle (constant rudder, track recorded for the circle fit).

use super::events::EventLog;
use super::metrics::TurnTrack;
use super::runner::{Driver, Flow};
use super::schedule::ActuatorSchedule;
use crate::actuators::MAX_SURFACES;
use crate::config::Reversal;
use crate::math::ssa;
use crate::vehicle::{Inputs, State, StateVector};
use serde_json::{Value, json};

/// Which control surfaces a manoeuvre drives.
pub type SurfaceMask = [bool; MAX_SURFACES];

fn heading(x: &StateVector) -> f64 {
    State::from_vector(x).euler().yaw
}

/// The zigzag manoeuvre (ITTC): the rudder starts at +δ; when the heading change Δψ = ψ - ψ₀
/// passes ±ψ_s in the direction the rudder drives it, the rudder reverses, and so on.
///
/// The direction of the first turn is taken from the sign of Δψ when |Δψ| first reaches ψ_s, so
/// the logic does not assume which way a positive rudder turns the vehicle. Reversals happen
/// either at the end of the step in which the crossing occurred ([`Reversal::Step`], the
/// behaviour of a fixed-step simulation) or at the crossing located inside the step
/// ([`Reversal::Interpolated`], independent of dt).
#[derive(Debug, Clone)]
pub struct Zigzag {
    base: ActuatorSchedule,
    rudders: SurfaceMask,
    delta_rad: f64,
    psi_s_rad: f64,
    mode: Reversal,
    window_s: (f64, f64),
    psi0: f64,
    rudder_sign: f64,
    /// Sign of Δψ at which the next reversal happens; 0 before the first.
    target: f64,
    reversals_s: EventLog<f64>,
    /// Direction and running maximum (value, time) of the overshoot being tracked.
    peak: Option<(f64, f64, f64)>,
    /// Overshoot beyond ψ_s (rad) and the time of its extremum (s), per finished reversal.
    overshoots: EventLog<(f64, f64)>,
    sums: (f64, f64, u64),
    last_t: f64,
    last_val: f64,
    /// Heading of the last accepted state, unwrapped, rad.
    psi_unwrapped: f64,
}

impl Zigzag {
    /// A zigzag of amplitude δ (rad) switching at ψ_s (rad) on the surfaces in `rudders`, with
    /// the other actuators (thruster) from `base`; heading changes are measured from ψ₀ (rad,
    /// the initial heading); means of pitch and surge over `window_s`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        base: ActuatorSchedule,
        rudders: SurfaceMask,
        delta_rad: f64,
        psi_s_rad: f64,
        mode: Reversal,
        window_s: (f64, f64),
        psi0_rad: f64,
    ) -> Self {
        Self {
            base,
            rudders,
            delta_rad,
            psi_s_rad,
            mode,
            window_s,
            psi0: psi0_rad,
            rudder_sign: 1.0,
            target: 0.0,
            reversals_s: EventLog::default(),
            peak: None,
            overshoots: EventLog::default(),
            sums: (0.0, 0.0, 0),
            last_t: 0.0,
            last_val: 0.0,
            psi_unwrapped: psi0_rad,
        }
    }

    /// Heading change from ψ₀, continuous through ±180°: the last accepted heading plus the
    /// smallest signed step to `x`'s heading (steps are far below 180°).
    fn delta_psi(&self, x: &StateVector) -> f64 {
        self.psi_unwrapped + ssa(heading(x) - self.psi_unwrapped) - self.psi0
    }

    /// Accepts `x` as the new reference for unwrapping the heading.
    fn accept(&mut self, x: &StateVector) {
        self.psi_unwrapped = self.delta_psi(x) + self.psi0;
    }

    /// g(x) = (target·Δψ or |Δψ|) - ψ_s: crosses zero upward at a reversal.
    fn switch_function(&self, x: &StateVector) -> f64 {
        let d = self.delta_psi(x);
        if self.target == 0.0 {
            d.abs() - self.psi_s_rad
        } else {
            self.target * d - self.psi_s_rad
        }
    }

    fn reverse(&mut self, t: f64, x: &StateVector) {
        let d = self.delta_psi(x);
        let reached = if self.target == 0.0 {
            d.signum()
        } else {
            self.target
        };
        self.finish_peak();
        self.peak = Some((reached, reached * d, t));
        self.target = -reached;
        self.rudder_sign = -self.rudder_sign;
        self.reversals_s.push(t);
    }

    fn finish_peak(&mut self) {
        if let Some((_, v, t)) = self.peak.take() {
            self.overshoots.push((v - self.psi_s_rad, t));
        }
    }

    /// Rudder reversal times, s: the first [`super::EVENT_CAPACITY`], with the count of all.
    pub fn reversals_s(&self) -> &EventLog<f64> {
        &self.reversals_s
    }

    /// Metrics: `execute_times_s` (reversals), `overshoots_deg` (heading extremum after each
    /// reversal beyond ψ_s; the last one only if the heading turned back before the end),
    /// `overshoot_times_s`, and `mean_pitch_deg`, `mean_surge_m_s` (arithmetic means of the
    /// per-step samples with t in `metrics_window_s`).
    pub fn to_json(&self) -> Value {
        let mut overshoots = self.overshoots.clone();
        if let Some((_, v, t)) = self.peak {
            // The extremum counts when it lies before the end and the heading has come back.
            if t < self.last_t && self.last_val < v {
                overshoots.push((v - self.psi_s_rad, t));
            }
        }
        let kept = overshoots.kept();
        let (sp, su, n) = self.sums;
        json!({
            "execute_times_s": self.reversals_s.kept(),
            "reversal_count": self.reversals_s.count(),
            "overshoots_deg": kept.iter().map(|(o, _)| o.to_degrees()).collect::<Vec<_>>(),
            "overshoot_times_s": kept.iter().map(|(_, t)| *t).collect::<Vec<_>>(),
            "mean_pitch_deg": if n > 0 { Some((sp / n as f64).to_degrees()) } else { None },
            "mean_surge_m_s": if n > 0 { Some(su / n as f64) } else { None },
            "metrics_window_s": [self.window_s.0, self.window_s.1],
            "reversal": match self.mode { Reversal::Step => "step", Reversal::Interpolated => "interpolated" },
        })
    }
}

impl Driver for Zigzag {
    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        let mut u = Inputs::default();
        self.base.apply(t, &mut u);
        for (k, on) in self.rudders.iter().enumerate() {
            if *on {
                u.surfaces_rad[k] = self.rudder_sign * self.delta_rad;
            }
        }
        u
    }

    fn event(&self, _t: f64, x: &StateVector) -> Option<f64> {
        match self.mode {
            Reversal::Interpolated => Some(self.switch_function(x)),
            Reversal::Step => None,
        }
    }

    fn on_event(&mut self, t: f64, x: &mut StateVector) -> Flow {
        self.accept(x);
        self.reverse(t, x);
        Flow::Continue
    }

    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        self.accept(x);
        if self.mode == Reversal::Step && self.switch_function(x) >= 0.0 {
            self.reverse(t, x);
        }
        let d = self.delta_psi(x);
        if let Some((dir, v, _)) = self.peak {
            let val = dir * d;
            if val > v {
                self.peak = Some((dir, val, t));
            }
            self.last_val = val;
        }
        if t >= self.window_s.0 - 1e-9 && t <= self.window_s.1 + 1e-9 {
            let s = State::from_vector(x);
            self.sums.0 += s.euler().pitch;
            self.sums.1 += s.v_b_m_s.x;
            self.sums.2 += 1;
        }
        self.last_t = t;
        Flow::Continue
    }
}

/// A turning circle: constant rudder on the surfaces in `rudders`, other actuators from
/// `base`; the track is recorded every step for [`TurnTrack::to_json`].
#[derive(Debug, Clone)]
pub struct TurningCircle {
    base: ActuatorSchedule,
    rudders: SurfaceMask,
    delta_rad: f64,
    track: TurnTrack,
}

impl TurningCircle {
    /// A turning circle at rudder δ (rad), starting the track at the initial state `x0`.
    pub fn new(
        base: ActuatorSchedule,
        rudders: SurfaceMask,
        delta_rad: f64,
        x0: &StateVector,
    ) -> Self {
        let mut track = TurnTrack::default();
        track.push(0.0, x0);
        Self {
            base,
            rudders,
            delta_rad,
            track,
        }
    }

    /// The recorded track.
    pub fn track(&self) -> &TurnTrack {
        &self.track
    }
}

impl Driver for TurningCircle {
    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        let mut u = Inputs::default();
        self.base.apply(t, &mut u);
        for (k, on) in self.rudders.iter().enumerate() {
            if *on {
                u.surfaces_rad[k] = self.delta_rad;
            }
        }
        u
    }

    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        self.track.push(t, x);
        Flow::Continue
    }
}
