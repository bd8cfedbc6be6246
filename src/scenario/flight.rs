//! Flight scenarios (`hover`, `flight`): the vehicle's autopilot tracking setpoint schedules in
//! air, with step-response metrics per loop.

use super::runner::{Driver, Flow};
use super::signal::Signal;
use crate::actuators::Rotor;
use crate::control::{Autopilot, AutopilotMemory, Setpoints, measure};
use crate::vehicle::{IDX_ROTOR, Inputs, Medium, StateVector};
use serde_json::{Value, json};

/// The loops whose responses are analysed, in setpoint order.
pub const LOOPS: [&str; 4] = ["altitude", "roll", "pitch", "yaw"];

/// Flies the vehicle's autopilot in air with setpoints from signals: altitude (m, positive up:
/// -z), roll, pitch, yaw (rad).
#[derive(Debug, Clone)]
pub struct Flight {
    autopilot: Autopilot,
    rotors: Vec<Rotor>,
    setpoints: [Signal; 4],
    memory: Option<AutopilotMemory>,
    samples: Vec<[f64; 9]>,
}

impl Flight {
    /// A flight with the given autopilot, the vehicle's rotors and setpoint signals.
    pub fn new(autopilot: Autopilot, rotors: Vec<Rotor>, setpoints: [Signal; 4]) -> Self {
        Self {
            autopilot,
            rotors,
            setpoints,
            memory: None,
            samples: Vec::new(),
        }
    }

    /// The setpoints at time `t`.
    pub fn setpoints_at(&self, t: f64) -> Setpoints {
        self.setpoints_with(|s| s.at(t))
    }

    /// The setpoints' left limits at `t` (see [`Signal::before`]).
    pub fn setpoints_before(&self, t: f64) -> Setpoints {
        self.setpoints_with(|s| s.before(t))
    }

    fn setpoints_with(&self, value: impl Fn(&Signal) -> f64) -> Setpoints {
        Setpoints {
            altitude_m: value(&self.setpoints[0]),
            roll_rad: value(&self.setpoints[1]),
            pitch_rad: value(&self.setpoints[2]),
            yaw_rad: value(&self.setpoints[3]),
        }
    }

    fn inputs_for(&self, sp: &Setpoints, x: &StateVector) -> Inputs {
        let mut u = Inputs {
            medium: Medium::Air,
            rotors_on: true,
            ..Inputs::default()
        };
        if let Some(mem) = &self.memory {
            self.autopilot.inputs(sp, &self.rotors, x, mem, &mut u);
        }
        u
    }

    fn record(&mut self, t: f64, x: &StateVector) {
        let m = measure(x);
        let sp = self.setpoints_at(t);
        self.samples.push([
            t,
            sp.altitude_m,
            m.altitude_m,
            sp.roll_rad,
            m.euler.roll,
            sp.pitch_rad,
            m.euler.pitch,
            sp.yaw_rad,
            m.euler.yaw,
        ]);
    }

    /// Metrics per loop ([`loop_metrics`]) and the altitude tracking RMSE over the run.
    pub fn to_json(&self) -> Value {
        let mut out = serde_json::Map::new();
        for (k, name) in LOOPS.iter().enumerate() {
            let scale = if k == 0 {
                1.0
            } else {
                180.0 / std::f64::consts::PI
            };
            let series: Vec<(f64, f64, f64)> = self
                .samples
                .iter()
                .map(|s| (s[0], s[1 + 2 * k] * scale, s[2 + 2 * k] * scale))
                .collect();
            let unit = if k == 0 { "m" } else { "deg" };
            out.insert((*name).to_string(), loop_metrics(&series, unit));
        }
        let n = self.samples.len().max(1) as f64;
        let rmse = (self
            .samples
            .iter()
            .map(|s| (s[1] - s[2]).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        out.insert("altitude_rmse_m".into(), json!(rmse));
        Value::Object(out)
    }
}

/// Step-response metrics of one loop from samples (t, reference, response), in the loop's unit:
/// the last interval over which the reference changes, from r0 to r1 starting at t_a, is the
/// step (a ramp counts as one). `rise_time_s`: from 10 % to 90 % of r1 - r0; `overshoot_pct`:
/// the largest excursion beyond r1 in the direction of the step, per cent of |r1 - r0|;
/// `settling_time_s`: from t_a until the response stays within 2 % of |r1 - r0| of r1 (or within
/// 1e-3 of the unit when there is no step); `steady_state_error`: r1 minus the mean response over
/// the last 10 % of the run; `max_abs_error_late`: the largest |r - y| over the last half.
pub fn loop_metrics(s: &[(f64, f64, f64)], unit: &str) -> Value {
    let Some(last) = s.last() else {
        return json!(null);
    };
    let n = s.len();
    let tail = &s[n - (n / 10).max(1)..];
    let sse = tail.iter().map(|p| p.1 - p.2).sum::<f64>() / tail.len() as f64;
    let late = s[n / 2..]
        .iter()
        .map(|p| (p.1 - p.2).abs())
        .fold(0.0, f64::max);
    // The last interval in which the reference moves.
    let changing = |i: usize| (s[i + 1].1 - s[i].1).abs() > 1e-12;
    let end = (0..n.saturating_sub(1)).rev().find(|&i| changing(i));
    let mut m = json!({
        "unit": unit,
        "final_reference": last.1,
        "steady_state_error": sse,
        "max_abs_error_late": late,
    });
    let map = m.as_object_mut().expect("object");
    let Some(end) = end else {
        let band = 1e-3;
        let settle = s
            .iter()
            .rposition(|p| (p.1 - p.2).abs() > band)
            .map_or(0.0, |i| s[i].0 - s[0].0);
        map.insert("step".into(), json!(null));
        map.insert("settling_time_s".into(), json!(settle));
        return m;
    };
    let start = (0..=end)
        .rev()
        .take_while(|&i| changing(i))
        .last()
        .unwrap_or(end);
    let (t_a, r0) = (s[start].0, s[start].1);
    let r1 = s[end + 1].1;
    let d = r1 - r0;
    let after = &s[start..];
    let frac = |p: &(f64, f64, f64)| (p.2 - r0) / d;
    let t10 = after.iter().find(|p| frac(p) >= 0.1).map(|p| p.0);
    let t90 = after.iter().find(|p| frac(p) >= 0.9).map(|p| p.0);
    let overshoot = after.iter().map(|p| (p.2 - r1) / d).fold(0.0, f64::max) * 100.0;
    let band = 0.02 * d.abs();
    let settle = after
        .iter()
        .rposition(|p| (p.2 - r1).abs() > band)
        .map(|i| after.get(i + 1).map_or(f64::NAN, |p| p.0 - t_a));
    map.insert(
        "step".into(),
        json!({ "from": r0, "to": r1, "start_s": t_a }),
    );
    map.insert(
        "rise_time_s".into(),
        json!(t10.zip(t90).map(|(a, b)| b - a)),
    );
    map.insert("overshoot_pct".into(), json!(overshoot));
    map.insert("settling_time_s".into(), json!(settle.unwrap_or(0.0)));
    m
}

impl Driver for Flight {
    /// Sets the controller's states and starts the rotors at their first commanded speeds
    /// (a flight starts in the air, rotors turning), then records the first sample.
    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        let sp = self.setpoints_at(t0);
        self.memory = Some(self.autopilot.initialize(t0, &sp, &self.rotors, x));
        let u = self.inputs(t0, x);
        for (k, r) in self.rotors.iter().enumerate() {
            if r.time_constant_s() > 0.0 {
                x[IDX_ROTOR + k] = r.clamp(u.rotors_rad_s[k]);
            }
        }
        self.record(t0, x);
    }

    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        self.inputs_for(&self.setpoints_at(t), x)
    }

    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        self.inputs_for(&self.setpoints_before(t), x)
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.setpoints
            .iter()
            .filter_map(|s| s.next_breakpoint(t))
            .reduce(f64::min)
    }

    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        let sp = self.setpoints_at(t);
        if let Some(mem) = &mut self.memory {
            self.autopilot.tick(t, &sp, &self.rotors, x, mem);
        }
        self.record(t, x);
        Flow::Continue
    }

    fn extra_columns(&self) -> Vec<String> {
        [
            "altitude_ref_m",
            "roll_ref_deg",
            "pitch_ref_deg",
            "yaw_ref_deg",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn extras(&self, t: f64, _x: &StateVector, _inputs: &Inputs, out: &mut [f64]) {
        let sp = self.setpoints_at(t);
        out.copy_from_slice(&[
            sp.altitude_m,
            sp.roll_rad.to_degrees(),
            sp.pitch_rad.to_degrees(),
            sp.yaw_rad.to_degrees(),
        ]);
    }
}
