//! Closed-loop manoeuvre logic: the zigzag (rudder reversed on heading) and the turning
//! circle (constant rudder, track recorded for the circle fit), with their metrics and IMO
//! criteria tables.

use super::events::EventLog;
use super::imo::{self, Manoeuvre, Measured};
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
    /// Time of the first sample (the first rudder execute), s.
    t0: f64,
    /// Horizontal position (north, east) of the last step end, m.
    last_xy: (f64, f64),
    /// Distance travelled over ground since the first sample, m.
    path_m: f64,
    /// |Δψ| at the last step end, rad.
    last_abs_dpsi: f64,
    /// Time (s) and distance (m) from the first sample to |Δψ| = 10°, once passed.
    initial_turning: Option<(f64, f64)>,
    /// Σ |v_b| over the samples and their number, for the mean speed.
    speed_sum: (f64, u64),
    /// The vehicle's overall length L for the IMO criteria, m.
    length_m: Option<f64>,
}

/// The heading change of the IMO initial turning ability, rad (MSC.137(76) §5.3.2).
const INITIAL_TURNING_RAD: f64 = std::f64::consts::PI / 18.0;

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
            t0: 0.0,
            last_xy: (0.0, 0.0),
            path_m: 0.0,
            last_abs_dpsi: 0.0,
            initial_turning: None,
            speed_sum: (0.0, 0),
            length_m: None,
        }
    }

    /// The commands of the actuators the zigzag does not drive.
    pub(super) fn base_mut(&mut self) -> &mut ActuatorSchedule {
        &mut self.base
    }

    /// Sets the vehicle's overall length L, m, which the IMO criteria scale with (`None`: no
    /// criteria table).
    pub fn with_length_m(mut self, length_m: Option<f64>) -> Self {
        self.length_m = length_m;
        self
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
    /// per-step samples with t in `metrics_window_s`); in the IMO sense (MSC.137(76) §4.2,
    /// ITTC 7.5-04-02-01): `first_overshoot_deg`, `second_overshoot_deg` (the overshoots after
    /// the 1st and 2nd reversal, the second and third rudder executes), `initial_turning_time_s`,
    /// `initial_turning_distance_m` (time and distance travelled over ground from the first
    /// sample, the first execute, to |Δψ| = 10°, linear interpolation between steps), `period_s`
    /// (from the 1st to the 3rd reversal: one full cycle, between crossings of +ψ_s in the same
    /// direction, clear of the start from rest), and the [`imo::criteria`] keys with V the mean
    /// speed |v_b| over the run.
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
        let mut out = json!({
            "execute_times_s": self.reversals_s.kept(),
            "reversal_count": self.reversals_s.count(),
            "overshoots_deg": kept.iter().map(|(o, _)| o.to_degrees()).collect::<Vec<_>>(),
            "overshoot_times_s": kept.iter().map(|(_, t)| *t).collect::<Vec<_>>(),
            "mean_pitch_deg": if n > 0 { Some((sp / n as f64).to_degrees()) } else { None },
            "mean_surge_m_s": if n > 0 { Some(su / n as f64) } else { None },
            "metrics_window_s": [self.window_s.0, self.window_s.1],
            "reversal": match self.mode { Reversal::Step => "step", Reversal::Interpolated => "interpolated" },
        });
        let first = kept.first().map(|(o, _)| o.to_degrees());
        let second = kept.get(1).map(|(o, _)| o.to_degrees());
        let executes = self.reversals_s.kept();
        let speed = if self.speed_sum.1 > 0 {
            self.speed_sum.0 / self.speed_sum.1 as f64
        } else {
            0.0
        };
        let map = out.as_object_mut().expect("json object");
        map.insert("first_overshoot_deg".into(), json!(first));
        map.insert("second_overshoot_deg".into(), json!(second));
        map.insert(
            "initial_turning_time_s".into(),
            json!(self.initial_turning.map(|(t, _)| t)),
        );
        map.insert(
            "initial_turning_distance_m".into(),
            json!(self.initial_turning.map(|(_, d)| d)),
        );
        map.insert(
            "period_s".into(),
            json!(executes.get(2).map(|t| t - executes[0])),
        );
        map.extend(imo::criteria(
            self.length_m,
            Manoeuvre::Zigzag {
                rudder_deg: self.delta_rad.to_degrees(),
                switch_deg: self.psi_s_rad.to_degrees(),
            },
            &Measured {
                initial_turning_distance_m: self.initial_turning.map(|(_, d)| d),
                first_overshoot_deg: first,
                second_overshoot_deg: second,
                speed_m_s: speed,
                ..Measured::default()
            },
        ));
        out
    }

    /// Adds the sample `x` at `t` to the distance travelled, the mean speed and the initial
    /// turning.
    fn track(&mut self, t: f64, x: &StateVector) {
        let s = State::from_vector(x);
        let (n, e) = (s.p_n_m.x, s.p_n_m.y);
        let (dn, de) = (n - self.last_xy.0, e - self.last_xy.1);
        let path = self.path_m + (dn * dn + de * de).sqrt();
        let d = self.delta_psi(x).abs();
        if self.initial_turning.is_none() && d >= INITIAL_TURNING_RAD {
            let f = (INITIAL_TURNING_RAD - self.last_abs_dpsi) / (d - self.last_abs_dpsi);
            self.initial_turning = Some((
                self.last_t + (t - self.last_t) * f - self.t0,
                self.path_m + (path - self.path_m) * f,
            ));
        }
        self.last_xy = (n, e);
        self.path_m = path;
        self.last_abs_dpsi = d;
        self.speed_sum.0 += s.v_b_m_s.norm();
        self.speed_sum.1 += 1;
    }
}

impl Driver for Zigzag {
    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        let p = State::from_vector(x).p_n_m;
        self.t0 = t0;
        self.last_t = t0;
        self.last_xy = (p.x, p.y);
        self.path_m = 0.0;
        self.last_abs_dpsi = self.delta_psi(x).abs();
        self.initial_turning = None;
        self.speed_sum = (0.0, 0);
        self.track(t0, x);
    }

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
        self.track(t, x);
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
    /// The vehicle's overall length L, m, and the rudder's limit in the direction of δ, deg,
    /// for the IMO criteria.
    criteria: (Option<f64>, f64),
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
            criteria: (None, imo::TURNING_RUDDER_DEG),
        }
    }

    /// The commands of the actuators the turn does not drive.
    pub(super) fn base_mut(&mut self) -> &mut ActuatorSchedule {
        &mut self.base
    }

    /// Sets what the IMO criteria need: the vehicle's overall length L, m (`None`: no criteria
    /// table), and the driven rudders' deflection limit in the direction of δ, deg (> 0), which
    /// decides whether the turn is the full-rudder one.
    pub fn with_criteria(mut self, length_m: Option<f64>, limit_deg: f64) -> Self {
        self.criteria = (length_m, limit_deg);
        self
    }

    /// The recorded track.
    pub fn track(&self) -> &TurnTrack {
        &self.track
    }

    /// The track's metrics ([`TurnTrack::to_json`]) with the [`imo::criteria`] keys, V the
    /// mean speed |v_b| over the run.
    pub fn to_json(&self) -> Value {
        let mut out = self.track.to_json();
        let get = |key: &str| out.get(key).and_then(Value::as_f64);
        let measured = Measured {
            advance_m: get("advance_m"),
            tactical_diameter_m: get("tactical_diameter_m"),
            initial_turning_distance_m: get("initial_turning_distance_m"),
            speed_m_s: self.track.mean_speed_m_s(),
            ..Measured::default()
        };
        let manoeuvre = Manoeuvre::TurningCircle {
            rudder_deg: self.delta_rad.to_degrees(),
            limit_deg: self.criteria.1,
        };
        let table = imo::criteria(self.criteria.0, manoeuvre, &measured);
        if let Some(map) = out.as_object_mut() {
            map.extend(table);
        }
        out
    }
}

impl Driver for TurningCircle {
    /// Starts the track at the run's first sample, at its time t₀ (`start_time_s`).
    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        self.track = TurnTrack::default();
        self.track.push(t0, x);
    }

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Attitude, EulerZyx};
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

    /// The state at heading ψ (rad), t s into a straight run north at `speed` m/s.
    fn state(t: f64, psi: f64, speed: f64) -> StateVector {
        State {
            p_n_m: Vector3::new(speed * t, 0.0, 5.0),
            attitude: Attitude::from_euler_zyx(EulerZyx {
                roll: 0.0,
                pitch: 0.0,
                yaw: psi,
            }),
            v_b_m_s: Vector3::new(speed, 0.0, 0.0),
            omega_b_rad_s: Vector3::zeros(),
        }
        .to_vector()
    }

    /// A 10°/10° zigzag (step reversals) fed a heading trace with known answers:
    /// ψ = 25° sin ωt in the first half period T/2 = 10 s, 30° sin ωt after, along a straight
    /// track at 1.5 m/s. The heading first reaches 10° at t₁₀ = asin(0.4)/ω (the initial
    /// turning, 1.5·t₁₀ m travelled); the 1st reversal follows, at +10° rising; its overshoot
    /// is 25° − 10° (peak at 5 s), the 2nd reversal's (at −10° falling) 30° − 10° (peak at
    /// 15 s); the 3rd reversal is at +10° rising again, a period after the 1st:
    /// T + (asin(1/3) − asin(0.4))/ω, each reversal at the first 0.01 s step past its crossing.
    #[test]
    fn zigzag_metrics_of_a_heading_trace_with_known_overshoots_and_crossings() {
        let (period, dt, speed) = (20.0, 0.01, 1.5);
        let omega = std::f64::consts::TAU / period;
        let psi = |t: f64| {
            let a: f64 = if t < period / 2.0 { 25.0 } else { 30.0 };
            a.to_radians() * (omega * t).sin()
        };
        let ten = 10f64.to_radians();
        let mut zz = Zigzag::new(
            ActuatorSchedule::default(),
            [true; MAX_SURFACES],
            ten,
            ten,
            Reversal::Step,
            (0.0, 30.0),
            0.0,
        )
        .with_length_m(Some(0.6));
        let mut x0 = state(0.0, 0.0, speed);
        zz.initialize(0.0, &mut x0);
        for k in 1..=3000 {
            let t = k as f64 * dt;
            zz.after_step(t, &state(t, psi(t), speed));
        }
        let m = zz.to_json();
        let get = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k}: {m}"));
        let t10 = 0.4f64.asin() / omega;
        assert_relative_eq!(get("initial_turning_time_s"), t10, epsilon = 1e-5);
        assert_relative_eq!(
            get("initial_turning_distance_m"),
            speed * t10,
            epsilon = 1e-5
        );
        assert_relative_eq!(get("first_overshoot_deg"), 15.0, epsilon = 1e-9);
        assert_relative_eq!(get("second_overshoot_deg"), 20.0, epsilon = 1e-9);
        assert_eq!(m["overshoots_deg"].as_array().unwrap().len(), 3);
        let expected = period + ((1.0f64 / 3.0).asin() - 0.4f64.asin()) / omega;
        assert!((get("period_s") - expected).abs() <= dt, "{m}");
        let executes = m["execute_times_s"].as_array().unwrap();
        assert_relative_eq!(
            get("period_s"),
            executes[2].as_f64().unwrap() - executes[0].as_f64().unwrap()
        );
        // IMO: L/V = 0.6/1.5 s, so 10° and 25°; 2.5 L = 1.5 m < 1.5·t₁₀ = 1.97 m.
        assert_relative_eq!(get("imo_speed_m_s"), speed, epsilon = 1e-12);
        let table: Vec<(&str, f64, bool)> = m["imo"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                (
                    r["metric"].as_str().unwrap(),
                    r["limit"].as_f64().unwrap(),
                    r["pass"].as_bool().unwrap(),
                )
            })
            .collect();
        assert_eq!(
            table,
            vec![
                ("initial_turning_distance_m", 1.5, false),
                ("first_overshoot_deg", 10.0, false),
                ("second_overshoot_deg", 25.0, true),
            ]
        );
    }

    /// Before the 3rd reversal there is no period, and no second overshoot before the 2nd.
    #[test]
    fn a_short_zigzag_reports_no_period_and_no_second_overshoot() {
        let ten = 10f64.to_radians();
        let mut zz = Zigzag::new(
            ActuatorSchedule::default(),
            [true; MAX_SURFACES],
            ten,
            ten,
            Reversal::Step,
            (0.0, 30.0),
            0.0,
        );
        let mut x0 = state(0.0, 0.0, 1.0);
        zz.initialize(0.0, &mut x0);
        // Up to 20° and back to 0: one reversal, one overshoot.
        for k in 1..=1000 {
            let t = k as f64 * 0.01;
            let psi = 20f64.to_radians() * (std::f64::consts::PI * t / 10.0).sin();
            zz.after_step(t, &state(t, psi, 1.0));
        }
        let m = zz.to_json();
        assert_eq!(m["reversal_count"], 1);
        assert_relative_eq!(
            m["first_overshoot_deg"].as_f64().unwrap(),
            10.0,
            epsilon = 1e-9
        );
        assert!(m["second_overshoot_deg"].is_null(), "{m}");
        assert!(m["period_s"].is_null(), "{m}");
        // No length: no table.
        assert!(m["imo"].is_null(), "{m}");
    }
}
