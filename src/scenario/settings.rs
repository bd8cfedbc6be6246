//! The settings of one run: integrator (a fixed-step method, or Dormand-Prince with its
//! tolerances), step, duration, start time, input timing and decimation, checked together when built ([`RunSettings`]), and the time grid they define.
//! Read by the runner; built by the scenario validation from a file's keys, or by a library
//! caller in code.

use crate::config::InputTiming;
use crate::integrator::{Method, Tolerances};
use std::fmt;

/// How a run is integrated.
///
/// - [`Integrator::Fixed`]: an explicit Runge-Kutta method at the fixed step `dt_s`.
/// - [`Integrator::Dopri5`]: Dormand-Prince 5(4) with its step chosen by the error estimate
///   ([`crate::integrator::Dopri5`]); `dt_s` is then the sample and control interval only: the
///   interval at which held inputs are read, the discrete logic runs and rows are written, each
///   read from the solver's dense output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// A fixed-step method.
    Fixed(Method),
    /// Dormand-Prince 5(4) with these tolerances.
    Dopri5(Tolerances),
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Fixed(Method::default())
    }
}

impl fmt::Display for Integrator {
    /// The scenario file's name: `rk4`, `dopri5`, ...
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Integrator::Fixed(m) => m.fmt(f),
            Integrator::Dopri5(_) => f.write_str("dopri5"),
        }
    }
}

/// Settings of one run, valid by construction: the step and the duration are finite and > 0,
/// the step is at most the duration, the run is at most 1e12 steps, the start time is finite and
/// the clock resolves the step to 0.1 % over the run ((|t₀| + T)·2⁻⁵² ≤ 0.001·h), and the
/// decimation is ≥ 1.
///
/// [`RunSettings::default`] has the scenario file's defaults: [`Method::Rk4`], dt = 0.01 s,
/// inputs held over each step ([`InputTiming::Held`]), every step recorded, the clock starting
/// at t₀ = 0; and a duration of 1 s (a file has no default duration).
///
/// ```
/// use acutus::integrator::Method;
/// use acutus::scenario::RunSettings;
///
/// let s = RunSettings::default().with_duration_s(2.5)?.with_method(Method::Bs3);
/// assert_eq!((s.dt_s(), s.steps()), (0.01, 250));
/// let e = RunSettings::new(0.01, -1.0).unwrap_err();
/// assert_eq!(e.to_string(), "duration_s must be > 0, got -1");
/// # Ok::<(), acutus::scenario::SettingsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    integrator: Integrator,
    dt_s: f64,
    duration_s: f64,
    input_timing: InputTiming,
    decimation: u64,
    t0_s: f64,
}

/// A run setting out of its range: the setting by its scenario-file key, the constraint and
/// the value given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} must be {constraint}, got {}", crate::math::cut(value))]
#[non_exhaustive]
pub struct SettingsError {
    /// The setting, named by its scenario-file key: `duration_s`, `dt_s`, `start_time_s` or
    /// `output.decimation`.
    pub key: &'static str,
    /// What the value must be, with units.
    pub constraint: String,
    /// The value given.
    pub value: String,
}

impl SettingsError {
    fn new(key: &'static str, constraint: impl ToString, value: impl ToString) -> Self {
        Self {
            key,
            constraint: constraint.to_string(),
            value: value.to_string(),
        }
    }
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            dt_s: 0.01,
            duration_s: 1.0,
            input_timing: InputTiming::default(),
            decimation: 1,
            t0_s: 0.0,
        }
    }
}

impl RunSettings {
    /// A run of `duration_s` at the fixed step `dt_s` (both s), from t₀ = 0, with the other
    /// defaults. A step longer than the duration is rejected, so swapped arguments fail unless
    /// they are equal.
    pub fn new(dt_s: f64, duration_s: f64) -> Result<Self, SettingsError> {
        Self {
            dt_s,
            duration_s,
            ..Self::default()
        }
        .checked()
    }

    /// The same settings with the fixed step `dt_s`, s.
    pub fn with_dt_s(self, dt_s: f64) -> Result<Self, SettingsError> {
        Self { dt_s, ..self }.checked()
    }

    /// The same settings with the duration `duration_s`, s.
    pub fn with_duration_s(self, duration_s: f64) -> Result<Self, SettingsError> {
        Self { duration_s, ..self }.checked()
    }

    /// The same settings with the clock starting at `t0_s`, s: the run covers
    /// [t₀, t₀ + duration].
    pub fn with_start_time_s(self, t0_s: f64) -> Result<Self, SettingsError> {
        Self { t0_s, ..self }.checked()
    }

    /// The same settings with another fixed-step method (any method is valid).
    pub fn with_method(self, method: Method) -> Self {
        self.with_integrator(Integrator::Fixed(method))
    }

    /// The same settings with another integrator (any is valid: [`Tolerances`] are checked
    /// when made).
    pub fn with_integrator(self, integrator: Integrator) -> Self {
        Self { integrator, ..self }
    }

    /// The same settings with another input timing (either is valid).
    pub fn with_input_timing(self, input_timing: InputTiming) -> Self {
        Self {
            input_timing,
            ..self
        }
    }

    /// The same settings recording every `decimation`-th step (≥ 1); the first and the last
    /// samples are always recorded.
    pub fn with_decimation(self, decimation: u64) -> Result<Self, SettingsError> {
        if decimation == 0 {
            return Err(SettingsError::new("output.decimation", ">= 1", 0));
        }
        Ok(Self { decimation, ..self })
    }

    /// Checks the step, the duration and the start time together, in the order the scenario
    /// file's messages take them.
    fn checked(self) -> Result<Self, SettingsError> {
        let (dt, duration, t0) = (self.dt_s, self.duration_s, self.t0_s);
        // Finite first, so that the comparisons below see no NaN.
        for (key, v) in [("duration_s", duration), ("dt_s", dt), ("start_time_s", t0)] {
            if !v.is_finite() {
                return Err(SettingsError::new(key, "a finite number", v));
            }
        }
        if duration <= 0.0 {
            return Err(SettingsError::new("duration_s", "> 0", duration));
        }
        if dt <= 0.0 {
            return Err(SettingsError::new("dt_s", "> 0", dt));
        }
        if dt > duration {
            return Err(SettingsError::new(
                "dt_s",
                format!("<= duration_s ({duration} s)"),
                dt,
            ));
        }
        let steps = (duration / dt).ceil();
        // 2^53 steps would lose the integer step count in f64 time; 1e12 is beyond any run.
        if steps > 1e12 {
            return Err(SettingsError::new(
                "dt_s",
                "such that duration_s / dt_s <= 1e12 steps",
                dt,
            ));
        }
        // Step times t_k = t0 + k·h are doubles: far from zero their spacing grows until steps
        // are uneven, or t_{k+1} = t_k and the clock stops. Within 0.1 % of h is kept (any
        // Unix timestamp at dt >= 1 ms passes).
        let resolution = (t0.abs() + duration) * f64::EPSILON;
        if resolution > 1e-3 * dt {
            return Err(SettingsError::new(
                "start_time_s",
                format!(
                    "such that the clock resolves dt_s to 0.1 %: (|start_time_s| + duration_s) \
                     x 2^-52 = {resolution:.3e} s <= 0.001 x dt_s = {:.3e} s",
                    1e-3 * dt
                ),
                crate::math::Number(t0),
            ));
        }
        Ok(self)
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The step h, s: the fixed step of a [`Integrator::Fixed`] method, the sample and control
    /// interval of [`Integrator::Dopri5`].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Duration T, s: the run ends at t₀ + T.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// Whether inputs are held over a step or evaluated at stage times.
    pub fn input_timing(&self) -> InputTiming {
        self.input_timing
    }

    /// Record every n-th step (the first and last samples always).
    pub fn decimation(&self) -> u64 {
        self.decimation
    }

    /// Time t₀ at which the run starts, s.
    pub fn start_time_s(&self) -> f64 {
        self.t0_s
    }

    /// Number of steps: the last step is shortened so the run ends exactly at `duration_s`.
    /// A remainder below 1e-9 of a step is treated as rounding in `duration_s / dt_s`.
    pub fn steps(&self) -> u64 {
        let n = self.duration_s / self.dt_s;
        let r = n.round();
        if (n - r).abs() < 1e-9 * n.max(1.0) {
            r as u64
        } else {
            n.ceil() as u64
        }
    }

    /// Time at the start of step k: t_k = t0 + k·h (not accumulated, so no drift), capped at
    /// the end.
    #[inline]
    pub fn time(&self, k: u64) -> f64 {
        self.t0_s + (k as f64 * self.dt_s).min(self.duration_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(duration_s: f64, dt_s: f64) -> RunSettings {
        RunSettings::new(dt_s, duration_s).unwrap()
    }

    #[test]
    fn step_count_and_times() {
        let s = settings(1.0, 0.1);
        assert_eq!(s.steps(), 10);
        assert_eq!(s.time(10), 1.0);
        let s = settings(1.05, 0.1);
        assert_eq!(s.steps(), 11);
        assert_eq!(s.time(11), 1.05);
        assert_eq!(settings(100.0, 0.01).steps(), 10_000);
        assert_eq!(settings(45.36, 0.01).steps(), 4536);
    }

    #[test]
    fn defaults_are_the_scenario_files() {
        let s = RunSettings::default();
        assert_eq!(s.integrator(), Integrator::Fixed(Method::Rk4));
        assert_eq!(s.dt_s(), 0.01);
        assert_eq!(s.duration_s(), 1.0);
        assert_eq!(s.input_timing(), InputTiming::Held);
        assert_eq!(s.decimation(), 1);
        assert_eq!(s.start_time_s(), 0.0);
        assert_eq!(s.steps(), 100);
    }

    #[test]
    fn out_of_range_settings_are_rejected_with_their_key() {
        let msg = |r: Result<RunSettings, SettingsError>| r.unwrap_err().to_string();
        assert_eq!(msg(RunSettings::new(0.0, 1.0)), "dt_s must be > 0, got 0");
        assert_eq!(
            msg(RunSettings::new(2.0, 1.0)),
            "dt_s must be <= duration_s (1 s), got 2"
        );
        assert_eq!(
            msg(RunSettings::new(f64::INFINITY, 1.0)),
            "dt_s must be a finite number, got inf"
        );
        assert_eq!(
            msg(RunSettings::new(1e-13, 1.0)),
            "dt_s must be such that duration_s / dt_s <= 1e12 steps, got 0.0000000000001"
        );
        // Huge and tiny values in exponent form, not 309 digits.
        assert_eq!(
            msg(RunSettings::new(1e308, 1.0)),
            "dt_s must be <= duration_s (1 s), got 1e308"
        );
        assert!(
            msg(RunSettings::default().with_start_time_s(1e15))
                .starts_with("start_time_s must be such that the clock resolves dt_s to 0.1 %")
        );
        assert_eq!(
            msg(RunSettings::default().with_decimation(0)),
            "output.decimation must be >= 1, got 0"
        );
        // A duration shorter than the current step: set the step first.
        assert!(RunSettings::default().with_duration_s(0.005).is_err());
        let s = RunSettings::default().with_dt_s(0.001).unwrap();
        assert_eq!(s.with_duration_s(0.005).unwrap().steps(), 5);
    }
}
