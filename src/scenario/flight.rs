//! Flight scenarios (`hover`, `flight`): the vehicle's autopilot tracking setpoint schedules in
//! air, with step-response metrics per loop.

use super::response::{LoopResponse, loop_metrics};
use super::runner::{Driver, Flow};
use super::settings::RunSettings;
use super::signal::Signal;
use crate::actuators::Rotor;
use crate::control::{Autopilot, AutopilotMemory, Setpoints, measure};
use crate::vehicle::{IDX_ROTOR, Inputs, Medium, StateVector};
use serde_json::{Value, json};

/// The loops whose responses are analysed, in setpoint order.
pub const LOOPS: [&str; 4] = ["altitude", "roll", "pitch", "yaw"];

/// The CSV columns of the setpoints, in setpoint order: altitude in m (positive up), the
/// angles in degrees.
pub(crate) const SETPOINT_COLUMNS: [&str; 4] = crate::output::schema::SETPOINT_COLUMNS;

/// The most samples a flight keeps for its metrics when the number it will take is not known
/// in advance (a `transition`'s flight phase, which ends at an event): 65 536 samples of 72
/// bytes, 4.7 MB. A longer phase is thinned to every 2nd, 4th, … sample.
pub const FLIGHT_BUFFER_CAPACITY: usize = 1 << 16;

/// One sample for the metrics: t, then (reference, response) per loop in SI (m, rad).
type FlightSample = [f64; 9];

/// What a flight keeps for its metrics.
#[derive(Debug, Clone)]
enum Record {
    /// The run's time grid is known (a `hover` or `flight` run): running values, a few hundred
    /// bytes whatever the length.
    Running {
        /// Per loop, in the loop's unit (m, deg).
        loops: Box<[LoopResponse; 4]>,
        /// Σ (h_ref − h)², m².
        square_error_sum: f64,
    },
    /// The number of samples is not known in advance: at most [`FLIGHT_BUFFER_CAPACITY`].
    Buffered(Thinned<FlightSample>),
}

/// A series kept in bounded memory: every `stride`-th value pushed, and the last one. The
/// stride starts at 1 and doubles each time `capacity` values are kept, dropping every other
/// one, so what is kept is always the values at multiples of the stride.
#[derive(Debug, Clone)]
struct Thinned<T> {
    kept: Vec<T>,
    capacity: usize,
    stride: u64,
    seen: u64,
    last: Option<T>,
}

impl<T: Copy> Thinned<T> {
    fn new(capacity: usize) -> Self {
        Self {
            kept: Vec::new(),
            capacity: capacity.max(2),
            stride: 1,
            seen: 0,
            last: None,
        }
    }

    fn push(&mut self, v: T) {
        if self.seen.is_multiple_of(self.stride) {
            if self.kept.len() == self.capacity {
                let mut k = 0;
                self.kept.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
                self.stride *= 2;
            }
            if self.seen.is_multiple_of(self.stride) {
                self.kept.push(v);
            }
        }
        self.seen += 1;
        self.last = Some(v);
    }

    /// The kept values in order, ending with the last value pushed.
    fn values(&self) -> impl Iterator<Item = &T> {
        let last_dropped = self.seen > 0 && !(self.seen - 1).is_multiple_of(self.stride);
        self.kept
            .iter()
            .chain(self.last.iter().filter(move |_| last_dropped))
    }
}

/// The factor from SI to the loop's reported unit: m for altitude, degrees for the angles.
fn loop_scale(k: usize) -> f64 {
    if k == 0 {
        1.0
    } else {
        180.0 / std::f64::consts::PI
    }
}

/// The loop's reported unit.
fn loop_unit(k: usize) -> &'static str {
    if k == 0 { "m" } else { "deg" }
}

/// Flies the vehicle's autopilot in air with setpoints from signals: altitude (m, positive up:
/// -z), roll, pitch, yaw (rad).
#[derive(Debug, Clone)]
pub struct Flight {
    autopilot: Autopilot,
    rotors: Vec<Rotor>,
    setpoints: [Signal; 4],
    memory: Option<AutopilotMemory>,
    record: Record,
}

impl Flight {
    /// A flight with the given autopilot, the vehicle's rotors and setpoint signals.
    pub fn new(autopilot: Autopilot, rotors: Vec<Rotor>, setpoints: [Signal; 4]) -> Self {
        Self {
            autopilot,
            rotors,
            setpoints,
            memory: None,
            record: Record::Buffered(Thinned::new(FLIGHT_BUFFER_CAPACITY)),
        }
    }

    fn plan_running(&mut self, settings: &RunSettings) {
        let steps = settings.steps();
        let end = self.setpoints_at(settings.time(steps));
        let finals = [end.altitude_m, end.roll_rad, end.pitch_rad, end.yaw_rad];
        self.record = Record::Running {
            loops: Box::new(std::array::from_fn(|k| {
                LoopResponse::new(steps + 1, finals[k] * loop_scale(k))
            })),
            square_error_sum: 0.0,
        };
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
        let sample = [
            t,
            sp.altitude_m,
            m.altitude_m,
            sp.roll_rad,
            m.euler.roll,
            sp.pitch_rad,
            m.euler.pitch,
            sp.yaw_rad,
            m.euler.yaw,
        ];
        match &mut self.record {
            Record::Running {
                loops,
                square_error_sum,
            } => {
                for (k, r) in loops.iter_mut().enumerate() {
                    let scale = loop_scale(k);
                    r.push((t, sample[1 + 2 * k] * scale, sample[2 + 2 * k] * scale));
                }
                *square_error_sum += (sample[1] - sample[2]).powi(2);
            }
            Record::Buffered(series) => series.push(sample),
        }
    }

    /// Metrics per loop ([`LoopResponse`]), the altitude tracking RMSE over the run and how
    /// the samples were kept: `metrics_sample_stride` is 1 when every sample counted, k when a
    /// buffered flight phase longer than [`FLIGHT_BUFFER_CAPACITY`] samples was thinned to every
    /// k-th sample (and the last).
    pub fn to_json(&self) -> Value {
        let mut out = serde_json::Map::new();
        let (loops, rmse, stride) = match &self.record {
            Record::Running {
                loops,
                square_error_sum,
            } => {
                let n = loops[0].len().max(1) as f64;
                let json: Vec<Value> = (0..4).map(|k| loops[k].to_json(loop_unit(k))).collect();
                (json, (square_error_sum / n).sqrt(), 1)
            }
            Record::Buffered(series) => {
                let kept: Vec<&FlightSample> = series.values().collect();
                let json = (0..4)
                    .map(|k| {
                        let scale = loop_scale(k);
                        let series: Vec<(f64, f64, f64)> = kept
                            .iter()
                            .map(|s| (s[0], s[1 + 2 * k] * scale, s[2 + 2 * k] * scale))
                            .collect();
                        loop_metrics(&series, loop_unit(k))
                    })
                    .collect();
                let n = kept.len().max(1) as f64;
                let sum = kept
                    .iter()
                    .map(|s| (s[1] - s[2]).powi(2))
                    .fold(0.0, |a, b| a + b);
                (json, (sum / n).sqrt(), series.stride)
            }
        };
        for (name, m) in LOOPS.iter().zip(loops) {
            out.insert((*name).to_string(), m);
        }
        out.insert("altitude_rmse_m".into(), json!(rmse));
        out.insert("metrics_sample_stride".into(), json!(stride));
        Value::Object(out)
    }
}

impl Driver for Flight {
    /// Plans the metrics for a run on `settings`' time grid: samples at t₀ and at every step
    /// end, `settings.steps() + 1` in all, the last at `settings.time(steps)`. The metrics are
    /// then running values in constant memory (see [`LoopResponse`]); without a plan (a
    /// flight phase, whose end is an event) the samples are buffered, at most
    /// [`FLIGHT_BUFFER_CAPACITY`] of them.
    fn plan(&mut self, settings: &RunSettings) {
        self.plan_running(settings);
    }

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
        SETPOINT_COLUMNS.map(String::from).to_vec()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thinned_series_keeps_the_multiples_of_its_stride_and_the_last_value() {
        for n in [0u64, 1, 7, 8, 9, 16, 17, 100, 1000] {
            let mut t = Thinned::new(8);
            for v in 0..n {
                t.push(v);
            }
            let kept: Vec<u64> = t.values().copied().collect();
            assert!(kept.len() <= 9, "{n}: {kept:?}");
            // The stride is the smallest power of two that keeps ceil(n / stride) ≤ 8.
            let stride = (1..).map(|j| 1u64 << j >> 1).find(|s| n.div_ceil(*s) <= 8);
            assert_eq!(t.stride, stride.unwrap(), "{n}");
            let mut expected: Vec<u64> = (0..n).step_by(t.stride as usize).collect();
            if n > 0 && (n - 1) % t.stride != 0 {
                expected.push(n - 1);
            }
            assert_eq!(kept, expected, "{n}");
        }
    }
}
