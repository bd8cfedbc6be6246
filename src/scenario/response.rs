//! Step-response metrics of one control loop, from samples (t, reference r, response y) kept as
//! they arrive: constant memory whatever the run's length.

use serde_json::{Value, json};

/// Two consecutive references differing by more than this (in the loop's unit) mark a change:
/// a step, or one interval of a ramp.
const CHANGE_THRESHOLD: f64 = 1e-12;

/// The band of `settling_time_s` when the reference never changes, in the loop's unit.
const FLAT_BAND: f64 = 1e-3;

/// The step-response metrics of one loop, accumulated sample by sample in constant memory.
///
/// What the metrics are (in the loop's unit, times in s; `docs/scenario.md` has the table):
/// - the step is the last stretch of consecutive samples over which the reference changes (by
///   more than 1e-12 between samples; a ramp counts as one step), from r₀, the reference at the
///   last sample before it (time t_a), to r₁, the final reference;
/// - `rise_time_s`: from the first sample from t_a on at which (y − r₀)/(r₁ − r₀) ≥ 0.1 to the
///   first at which it is ≥ 0.9;
/// - `overshoot_pct`: the largest (y − r₁)/(r₁ − r₀) from t_a on, at least 0, times 100;
/// - `settling_time_s`: from t_a to the first sample after which |y − r₁| ≤ 2 % of |r₁ − r₀|
///   (`null` if outside at the end); without a step, from the first sample to the last with
///   |r − y| > 1e-3;
/// - `steady_state_error`: the mean of r − y over the last 10 % of the samples (at least one);
/// - `max_abs_error_late`: the largest |r − y| over the second half of the samples.
///
/// Why it needs the number of samples and r₁ before the first sample: the two windows are
/// fractions of the whole series, and every step metric is measured against r₁. With both
/// known, each figure is a running value (a sum, an extremum, a first or last crossing), reset
/// when a new change of the reference starts, so a run of any length takes the same few bytes.
/// A flight knows both from its time grid and its setpoint signals.
#[derive(Debug, Clone)]
pub struct LoopResponse {
    /// Samples the series will have.
    planned: u64,
    /// The reference at the last sample.
    final_reference: f64,
    /// Samples pushed so far.
    seen: u64,
    /// Time of the first sample, s.
    first_t: f64,
    /// The previous sample.
    prev: (f64, f64, f64),
    /// Whether the reference changed between the two samples before the current one.
    prev_changing: bool,
    /// Σ (r − y) over the last 10 % of the samples pushed so far.
    tail_sum: f64,
    /// Number of samples in the tail window.
    tail_len: u64,
    /// max |r − y| over the second half of the samples pushed so far.
    late_max: f64,
    /// Time since the first sample of the last sample with |r − y| > 1e-3, s.
    flat_settle: f64,
    /// The last change of the reference found so far.
    step: Option<StepTrack>,
}

/// The metrics of one change of the reference, from its start t_a to the current sample.
#[derive(Debug, Clone, Copy)]
struct StepTrack {
    t_a: f64,
    r0: f64,
    r1: f64,
    /// r₁ − r₀.
    d: f64,
    /// 2 % of |r₁ − r₀|.
    band: f64,
    t10: Option<f64>,
    t90: Option<f64>,
    /// max (y − r₁)/d, at least 0.
    overshoot: f64,
    /// Time from t_a to the sample after the last one outside the band (NaN while the current
    /// sample is outside), or `None` if no sample was.
    settle: Option<f64>,
    /// Whether the current sample is outside the band.
    outside: bool,
}

impl StepTrack {
    fn new(t_a: f64, r0: f64, r1: f64) -> Self {
        let d = r1 - r0;
        Self {
            t_a,
            r0,
            r1,
            d,
            band: 0.02 * d.abs(),
            t10: None,
            t90: None,
            overshoot: 0.0,
            settle: None,
            outside: false,
        }
    }

    fn push(&mut self, (t, _, y): (f64, f64, f64)) {
        if self.outside {
            self.settle = Some(t - self.t_a);
        }
        let frac = (y - self.r0) / self.d;
        if self.t10.is_none() && frac >= 0.1 {
            self.t10 = Some(t);
        }
        if self.t90.is_none() && frac >= 0.9 {
            self.t90 = Some(t);
        }
        self.overshoot = f64::max(self.overshoot, (y - self.r1) / self.d);
        self.outside = (y - self.r1).abs() > self.band;
        if self.outside {
            self.settle = Some(f64::NAN);
        }
    }
}

impl LoopResponse {
    /// A tracker for a series of `planned` samples whose last reference is `final_reference`.
    pub fn new(planned: u64, final_reference: f64) -> Self {
        Self {
            planned,
            final_reference,
            seen: 0,
            first_t: 0.0,
            prev: (0.0, 0.0, 0.0),
            prev_changing: false,
            tail_sum: 0.0,
            tail_len: 0,
            late_max: 0.0,
            flat_settle: 0.0,
            step: None,
        }
    }

    /// Samples pushed so far.
    pub fn len(&self) -> u64 {
        self.seen
    }

    /// Whether no sample was pushed.
    pub fn is_empty(&self) -> bool {
        self.seen == 0
    }

    /// Adds the next sample (t in s, reference, response in the loop's unit).
    ///
    /// Samples past the planned number are taken, but the windows stay those of the plan.
    pub fn push(&mut self, p: (f64, f64, f64)) {
        let i = self.seen;
        let n = self.planned;
        let e = p.1 - p.2;
        if i >= n.saturating_sub((n / 10).max(1)) {
            self.tail_sum += e;
            self.tail_len += 1;
        }
        if i >= n / 2 {
            self.late_max = f64::max(self.late_max, e.abs());
        }
        if i == 0 {
            self.first_t = p.0;
        } else {
            let changing = (p.1 - self.prev.1).abs() > CHANGE_THRESHOLD;
            if changing && !self.prev_changing {
                let mut step = StepTrack::new(self.prev.0, self.prev.1, self.final_reference);
                step.push(self.prev);
                self.step = Some(step);
            }
            self.prev_changing = changing;
        }
        if let Some(step) = &mut self.step {
            step.push(p);
        }
        if e.abs() > FLAT_BAND {
            self.flat_settle = p.0 - self.first_t;
        }
        self.prev = p;
        self.seen += 1;
    }

    /// The metrics as JSON, `unit` naming the loop's unit (`null` before the first sample).
    pub fn to_json(&self, unit: &str) -> Value {
        if self.seen == 0 {
            return json!(null);
        }
        let mut m = json!({
            "unit": unit,
            "final_reference": self.prev.1,
            "steady_state_error": self.tail_sum / self.tail_len.max(1) as f64,
            "max_abs_error_late": self.late_max,
        });
        let map = m.as_object_mut().expect("an object");
        match &self.step {
            None => {
                map.insert("step".into(), json!(null));
                map.insert("settling_time_s".into(), json!(self.flat_settle));
            }
            Some(s) => {
                map.insert(
                    "step".into(),
                    json!({ "from": s.r0, "to": s.r1, "start_s": s.t_a }),
                );
                map.insert(
                    "rise_time_s".into(),
                    json!(s.t10.zip(s.t90).map(|(a, b)| b - a)),
                );
                map.insert("overshoot_pct".into(), json!(s.overshoot * 100.0));
                map.insert("settling_time_s".into(), json!(s.settle.unwrap_or(0.0)));
            }
        }
        m
    }
}

/// Step-response metrics of one loop from a whole series of samples (t, reference, response)
/// in the loop's unit, as defined at [`LoopResponse`]; `null` for an empty series.
pub fn loop_metrics(s: &[(f64, f64, f64)], unit: &str) -> Value {
    let Some(last) = s.last() else {
        return json!(null);
    };
    let mut r = LoopResponse::new(s.len() as u64, last.1);
    for &p in s {
        r.push(p);
    }
    r.to_json(unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The metrics computed over the whole series at once, by searching it backwards for the
    /// step: an independent statement of the definitions that the running values must match
    /// bit for bit.
    fn whole_series(s: &[(f64, f64, f64)], unit: &str) -> Value {
        let Some(last) = s.last() else {
            return json!(null);
        };
        let n = s.len();
        let tail = &s[n - (n / 10).max(1)..];
        let sse = tail.iter().map(|p| p.1 - p.2).fold(0.0, |a, b| a + b) / tail.len() as f64;
        let late = s[n / 2..]
            .iter()
            .map(|p| (p.1 - p.2).abs())
            .fold(0.0, f64::max);
        let changing = |i: usize| (s[i + 1].1 - s[i].1).abs() > 1e-12;
        let end = (0..n.saturating_sub(1)).rev().find(|&i| changing(i));
        let mut m = json!({
            "unit": unit,
            "final_reference": last.1,
            "steady_state_error": sse,
            "max_abs_error_late": late,
        });
        let map = m.as_object_mut().unwrap();
        let Some(end) = end else {
            let settle = s
                .iter()
                .rposition(|p| (p.1 - p.2).abs() > 1e-3)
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
        let (t_a, r0, r1) = (s[start].0, s[start].1, last.1);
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

    /// A second-order response y to a reference with a step at `t_step` and a ramp after it,
    /// sampled every `dt`, with a disturbance making it cross its bands several times.
    fn series(n: usize, dt: f64, t_step: f64, r0: f64, r1: f64, ramp: f64) -> Vec<(f64, f64, f64)> {
        let (wn, zeta) = (3.0, 0.4);
        let wd = wn * f64::sqrt(1.0 - zeta * zeta);
        (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                let r = if t < t_step {
                    r0
                } else {
                    r1 + (r0 - r1) * (1.0 - ((t - t_step) / ramp).min(1.0))
                };
                let tau = (t - t_step).max(0.0);
                let y = r0
                    + (r1 - r0)
                        * (1.0
                            - (-zeta * wn * tau).exp()
                                * ((wd * tau).cos() + zeta * wn / wd * (wd * tau).sin()))
                        * f64::from(t >= t_step)
                    + 1e-3 * (7.0 * t).sin();
                (t, r, y)
            })
            .collect()
    }

    #[test]
    fn an_underdamped_step_has_the_textbook_overshoot_and_a_late_settling() {
        // ζ = 0.4: overshoot exp(−πζ/√(1−ζ²)) = 25.4 %; 2 % settling about 4/(ζ ωn) = 3.3 s.
        // The reference leaves r₀ after the sample at 2 s (a 1 ns ramp starting there).
        let s: Vec<_> = series(4001, 0.002, 2.0, 1.0, 3.0, 1e-9)
            .into_iter()
            .map(|(t, r, y)| (t, r, y - 1e-3 * (7.0 * t).sin()))
            .collect();
        let m = loop_metrics(&s, "m");
        let os = m["overshoot_pct"].as_f64().unwrap();
        assert!((os - 25.38).abs() < 0.1, "{os}");
        assert_eq!(m["step"]["from"], 1.0);
        assert_eq!(m["step"]["to"], 3.0);
        assert_eq!(m["step"]["start_s"], 2.0);
        let ts = m["settling_time_s"].as_f64().unwrap();
        assert!((2.5..4.0).contains(&ts), "{ts}");
        assert_eq!(m, whole_series(&s, "m"));
    }

    #[test]
    fn a_constant_reference_has_no_step_and_the_flat_band_settling() {
        let s: Vec<_> = (0..1000)
            .map(|k| {
                let t = k as f64 * 0.01;
                (t, 2.0, 2.0 + 0.1 * (-t).exp())
            })
            .collect();
        let m = loop_metrics(&s, "m");
        assert_eq!(m["step"], json!(null));
        // 0.1 e^(−t) > 1e-3 until t = ln 100 = 4.605 s.
        let ts = m["settling_time_s"].as_f64().unwrap();
        assert!((ts - 4.60).abs() < 0.011, "{ts}");
        assert_eq!(m, whole_series(&s, "m"));
        assert_eq!(loop_metrics(&[], "m"), json!(null));
    }

    #[test]
    fn a_series_still_outside_its_band_at_the_end_has_a_null_settling_time() {
        let s = [(0.0, 0.0, 0.0), (0.1, 1.0, 0.2), (0.2, 1.0, 0.5)];
        let m = loop_metrics(&s, "m");
        assert_eq!(m["settling_time_s"], json!(null));
        assert_eq!(m, whole_series(&s, "m"));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The running values equal the whole-series definitions bit for bit, for steps, ramps,
        /// repeated changes, constant references and series of one or two samples.
        #[test]
        fn running_values_equal_the_whole_series(
            n in 1usize..600,
            t_step in 0.0f64..1.5,
            r0 in -5.0f64..5.0,
            dr in prop_oneof![Just(0.0), -3.0f64..3.0],
            ramp in prop_oneof![Just(1e-9), 0.01f64..0.5],
            second in prop::option::of((0.2f64..1.2, -2.0f64..2.0)),
        ) {
            let mut s = series(n, 0.002 * 1.5, t_step, r0, r0 + dr, ramp);
            if let Some((t2, jump)) = second {
                // An earlier change that a later one must replace, or a later one that wins.
                for p in &mut s {
                    if p.0 >= t2 {
                        p.1 += jump;
                    }
                }
            }
            prop_assert_eq!(loop_metrics(&s, "deg"), whole_series(&s, "deg"));
        }
    }
}
