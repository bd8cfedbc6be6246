//! PID controller in parallel form with a first-order derivative filter, integrator limits,
//! clamping anti-windup, output limits and an initial integral value; evaluated either in
//! continuous time (its states integrated by the solver) or in discrete time with a
//! zero-order hold.

/// Gains and limits of one PID loop (parallel form).
///
/// ```text
/// u = sat_[u_lo, u_hi]( Kp·e + I + u_D )
/// İ = Ki·e                      (I kept in [I_lo, I_hi], clamping anti-windup)
/// u_D = N·(Kd·e − x_f),  ẋ_f = u_D       ⇔   U_D(s) = Kd·N·s / (s + N) · E(s)
/// ```
///
/// Units: `e` and `u` are whatever the loop uses (e.g. m → m/s); `kp` is u/e, `ki` is u/(e·s),
/// `kd` is u·s/e, `filter_n_rad_s` is the derivative filter's corner frequency N (rad/s).
/// Limits may be `±f64::INFINITY`. References: K. J. Åström, T. Hägglund, *Advanced PID
/// Control*, ISA 2006, sections 3.3 (derivative filter) and 3.5 (integrator windup);
/// MathWorks, Simulink "PID Controller" block (parallel form, "filter" derivative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain Kp, output units per error unit.
    pub kp: f64,
    /// Integral gain Ki, output units per (error unit · s).
    pub ki: f64,
    /// Derivative gain Kd, output units · s per error unit.
    pub kd: f64,
    /// Derivative filter coefficient N, rad/s (> 0 when `kd` ≠ 0; unused when `kd` = 0).
    pub filter_n_rad_s: f64,
    /// Limits (lo, hi) of the integral term's output I, output units.
    pub integral_limits: (f64, f64),
    /// Limits (lo, hi) of the controller output u, output units.
    pub output_limits: (f64, f64),
    /// Initial value of the integral term's output I(0), output units (a bumpless start, e.g.
    /// a trim value); must lie within `integral_limits`.
    pub initial_integral: f64,
}

impl Default for PidGains {
    /// All gains zero, no limits, zero initial integral (N = 100 rad/s, unused while kd = 0).
    fn default() -> Self {
        Self {
            kp: 0.0,
            ki: 0.0,
            kd: 0.0,
            filter_n_rad_s: 100.0,
            integral_limits: (f64::NEG_INFINITY, f64::INFINITY),
            output_limits: (f64::NEG_INFINITY, f64::INFINITY),
            initial_integral: 0.0,
        }
    }
}

impl PidGains {
    /// A proportional-integral loop without limits.
    pub fn pi(kp: f64, ki: f64) -> Self {
        Self {
            kp,
            ki,
            ..Self::default()
        }
    }

    /// A PID loop with derivative filter N (rad/s), without limits.
    pub fn pid(kp: f64, ki: f64, kd: f64, filter_n_rad_s: f64) -> Self {
        Self {
            kp,
            ki,
            kd,
            filter_n_rad_s,
            ..Self::default()
        }
    }

    /// The same gains with output limits (lo, hi).
    pub fn with_output_limits(self, lo: f64, hi: f64) -> Self {
        Self {
            output_limits: (lo, hi),
            ..self
        }
    }

    /// The same gains with integral limits (lo, hi).
    pub fn with_integral_limits(self, lo: f64, hi: f64) -> Self {
        Self {
            integral_limits: (lo, hi),
            ..self
        }
    }

    /// The same gains with initial integral output I(0).
    pub fn with_initial_integral(self, initial_integral: f64) -> Self {
        Self {
            initial_integral,
            ..self
        }
    }
}

/// The two states of a PID loop, both in output units.
///
/// - `integral`: the integral term's output I (so İ = Ki·e).
/// - `filter`: the derivative filter state x_f, with u_D = N·(Kd·e − x_f) and ẋ_f = u_D.
///
/// With x_f(0) = 0 the derivative term at t = 0 is u_D(0) = N·Kd·e(0): a step in the error
/// gives a derivative kick of N·Kd that decays as e^(−N t). This is what Simulink's PID block
/// with the "filter" derivative does from its default zero initial condition.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    /// Integral term output I, output units.
    pub integral: f64,
    /// Derivative filter state x_f, output units.
    pub filter: f64,
}

impl PidState {
    /// The state at t = 0: I = `initial_integral`, x_f = 0.
    pub fn initial(gains: &PidGains) -> Self {
        Self {
            integral: gains.initial_integral,
            filter: 0.0,
        }
    }
}

/// How a controller is evaluated in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PidTiming {
    /// Sampled at `rate_hz` (ticks at t = k / rate), output held constant between ticks
    /// (zero-order hold); see [`Pid::update_discrete`].
    Discrete {
        /// Sample rate, Hz (> 0).
        rate_hz: f64,
    },
    /// States integrated by the solver with the vehicle; see [`Pid::output`] and
    /// [`Pid::state_derivative`].
    Continuous,
}

impl Default for PidTiming {
    /// Discrete at 250 Hz, a common autopilot loop rate.
    fn default() -> Self {
        PidTiming::Discrete { rate_hz: 250.0 }
    }
}

impl PidTiming {
    /// Checks that a discrete rate is finite and positive.
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            PidTiming::Discrete { rate_hz } if !(rate_hz.is_finite() && rate_hz > 0.0) => {
                Err(format!("rate_hz must be finite and > 0 Hz, got {rate_hz}"))
            }
            _ => Ok(()),
        }
    }
}

/// A validated PID loop. Holds only its gains: the states live with the caller (a
/// [`PidState`]), so one type serves the discrete and the continuous evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    gains: PidGains,
}

/// Checks a (lo, hi) limit pair: not NaN, lo ≤ hi (±∞ allowed).
fn check_limits(name: &str, (lo, hi): (f64, f64)) -> Result<(), String> {
    if lo.is_nan() || hi.is_nan() {
        return Err(format!("{name} must not be NaN, got ({lo}, {hi})"));
    }
    if lo > hi {
        return Err(format!("{name} must satisfy lo <= hi, got ({lo}, {hi})"));
    }
    Ok(())
}

impl Pid {
    /// Validates the gains: Kp, Ki, Kd finite; N finite and > 0 when Kd ≠ 0; each limit pair
    /// not NaN with lo ≤ hi (±∞ allowed); the initial integral finite and within the integral
    /// limits. The message names the field and the value received.
    pub fn new(gains: PidGains) -> Result<Self, String> {
        for (name, v) in [("kp", gains.kp), ("ki", gains.ki), ("kd", gains.kd)] {
            if !v.is_finite() {
                return Err(format!("{name} must be finite, got {v}"));
            }
        }
        let n = gains.filter_n_rad_s;
        if gains.kd != 0.0 && !(n.is_finite() && n > 0.0) {
            return Err(format!(
                "filter_n_rad_s must be finite and > 0 rad/s when kd != 0, got {n}"
            ));
        }
        check_limits("integral_limits", gains.integral_limits)?;
        check_limits("output_limits", gains.output_limits)?;
        let i0 = gains.initial_integral;
        let (ilo, ihi) = gains.integral_limits;
        if !i0.is_finite() || i0 < ilo || i0 > ihi {
            return Err(format!(
                "initial_integral must be finite and within integral_limits ({ilo}, {ihi}), got {i0}"
            ));
        }
        Ok(Self { gains })
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    /// The state at t = 0 (see [`PidState::initial`]).
    pub fn initial_state(&self) -> PidState {
        PidState::initial(&self.gains)
    }

    /// Derivative term of the continuous form, u_D = N·(Kd·e − x_f) (0 when Kd = 0 and the
    /// filter state is 0).
    #[inline]
    fn derivative_term(&self, e: f64, s: &PidState) -> f64 {
        if self.gains.kd == 0.0 && s.filter == 0.0 {
            // N may be anything when kd = 0; never multiply by it.
            0.0
        } else {
            self.gains.filter_n_rad_s * (self.gains.kd * e - s.filter)
        }
    }

    /// Output before the output limits, continuous form:
    ///
    /// ```text
    /// v = Kp·e + I + N·(Kd·e − x_f)
    /// ```
    #[inline]
    pub fn unsaturated_output(&self, e: f64, s: &PidState) -> f64 {
        self.gains.kp * e + s.integral + self.derivative_term(e, s)
    }

    /// Continuous-time output for error `e` and state `s`, clamped to the output limits:
    ///
    /// ```text
    /// u = sat_[u_lo, u_hi]( Kp·e + I + N·(Kd·e − x_f) )
    /// ```
    #[inline]
    pub fn output(&self, e: f64, s: &PidState) -> f64 {
        let (lo, hi) = self.gains.output_limits;
        self.unsaturated_output(e, s).clamp(lo, hi)
    }

    /// Whether integrating Ki·e now would wind the integrator up: the integral is at a limit
    /// and Ki·e pushes past it, or the unclamped output v is beyond an output limit and Ki·e
    /// has the sign that deepens the saturation (clamping, or conditional integration,
    /// anti-windup; Åström & Hägglund 2006, section 3.5).
    #[inline]
    fn integration_blocked(&self, i_dot: f64, integral: f64, v: f64) -> bool {
        let (ilo, ihi) = self.gains.integral_limits;
        let (ulo, uhi) = self.gains.output_limits;
        (i_dot > 0.0 && (integral >= ihi || v > uhi))
            || (i_dot < 0.0 && (integral <= ilo || v < ulo))
    }

    /// Time derivative of the state (continuous form):
    ///
    /// ```text
    /// İ   = Ki·e, or 0 when (I ≥ I_hi or v > u_hi) and Ki·e > 0,
    ///               or 0 when (I ≤ I_lo or v < u_lo) and Ki·e < 0
    /// ẋ_f = u_D = N·(Kd·e − x_f)
    /// ```
    /// with v the unclamped output ([`Pid::unsaturated_output`]). Units: output units per
    /// second. A solver step may carry I past a limit by at most one step's Ki·e·h: the
    /// blocking above stops it from integrating further outward, and it integrates back inward
    /// as soon as Ki·e changes sign.
    #[inline]
    pub fn state_derivative(&self, e: f64, s: &PidState) -> PidState {
        let i_dot = self.gains.ki * e;
        let v = self.unsaturated_output(e, s);
        let integral = if self.integration_blocked(i_dot, s.integral, v) {
            0.0
        } else {
            i_dot
        };
        PidState {
            integral,
            filter: self.derivative_term(e, s),
        }
    }

    /// One tick of the discrete-time controller with period `dt_s` (s); returns the clamped
    /// output u_k, to be held constant until the next tick (zero-order hold).
    ///
    /// The derivative filter is discretised with **backward Euler**, x_k = x_{k−1} + T·u_D,k,
    /// which solved for u_D,k gives (Simulink's "Backward Euler" filter method):
    ///
    /// ```text
    /// u_D,k = N·(Kd·e_k − x_{k−1}) / (1 + N·T)      x_k = x_{k−1} + T·u_D,k
    /// v_k   = Kp·e_k + I_k + u_D,k                    u_k = sat_[u_lo, u_hi](v_k)
    /// I_k+1 = sat_[I_lo, I_hi](I_k + T·Ki·e_k)    (I_k+1 = I_k when blocked, see below)
    /// ```
    /// Backward Euler is stable for every N·T and tends to the backward difference
    /// Kd·(e_k − e_{k−1})/T as N → ∞, so a large N cannot destabilise the sampled loop (an
    /// exact ZOH discretisation would keep the feed-through N·Kd). A unit step in e gives
    /// u_D,k = Kd·N / (1 + N·T)^(k+1). The integral is integrated forward (forward Euler, so
    /// I_0 = `initial_integral` appears in u_0) and blocked by the same clamping rule as
    /// [`Pid::state_derivative`]. `s.filter` holds x_{k−1} on entry and x_k on return.
    #[inline]
    pub fn update_discrete(&self, e: f64, s: &mut PidState, dt_s: f64) -> f64 {
        let g = &self.gains;
        let u_d = if g.kd == 0.0 && s.filter == 0.0 {
            0.0
        } else {
            let n = g.filter_n_rad_s;
            n * (g.kd * e - s.filter) / (1.0 + n * dt_s)
        };
        s.filter += dt_s * u_d;
        let v = g.kp * e + s.integral + u_d;
        let i_dot = g.ki * e;
        if !self.integration_blocked(i_dot, s.integral, v) {
            let (ilo, ihi) = g.integral_limits;
            s.integral = (s.integral + dt_s * i_dot).clamp(ilo, ihi);
        }
        let (lo, hi) = g.output_limits;
        v.clamp(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Closed loop of a PID on the first-order plant τ·ẏ = −y + u, reference r.
    struct FirstOrder {
        tau_s: f64,
        r: f64,
    }

    impl FirstOrder {
        /// Continuous loop with RK4 at step h over [0, t_end]; returns y at every multiple of
        /// `sample_s`.
        fn continuous(&self, pid: &Pid, h: f64, t_end: f64, sample_s: f64) -> Vec<f64> {
            let f = |x: [f64; 3]| -> [f64; 3] {
                let s = PidState {
                    integral: x[1],
                    filter: x[2],
                };
                let e = self.r - x[0];
                let u = pid.output(e, &s);
                let d = pid.state_derivative(e, &s);
                [(-x[0] + u) / self.tau_s, d.integral, d.filter]
            };
            let mut x = [0.0, pid.gains().initial_integral, 0.0];
            let steps = (t_end / h).round() as usize;
            let every = (sample_s / h).round() as usize;
            let mut out = vec![x[0]];
            for k in 0..steps {
                let add = |a: [f64; 3], b: [f64; 3], c: f64| {
                    [a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]]
                };
                let k1 = f(x);
                let k2 = f(add(x, k1, h / 2.0));
                let k3 = f(add(x, k2, h / 2.0));
                let k4 = f(add(x, k3, h));
                for i in 0..3 {
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                if (k + 1) % every == 0 {
                    out.push(x[0]);
                }
            }
            out
        }

        /// Sampled loop: controller at period T, plant solved exactly under ZOH.
        fn discrete(&self, pid: &Pid, dt: f64, t_end: f64) -> Vec<f64> {
            let mut s = pid.initial_state();
            let mut y = 0.0;
            let mut out = vec![y];
            let a = (-dt / self.tau_s).exp();
            for _ in 0..(t_end / dt).round() as usize {
                let u = pid.update_discrete(self.r - y, &mut s, dt);
                y = u + (y - u) * a;
                out.push(y);
            }
            out
        }
    }

    #[test]
    fn continuous_and_discrete_converge_as_dt_shrinks() {
        let pid = Pid::new(PidGains::pid(2.0, 3.0, 0.1, 50.0)).unwrap();
        let plant = FirstOrder { tau_s: 0.5, r: 1.0 };
        let t_end = 3.0;
        // RK4 at 1e-4 s: error ~ (N h)^4 ≈ 6e-10, far below the sampling effects measured.
        let yc = plant.continuous(&pid, 1e-4, t_end, 0.005);
        let errs: Vec<f64> = [0.02, 0.01, 0.005]
            .iter()
            .map(|&dt| {
                let yd = plant.discrete(&pid, dt, t_end);
                let stride = (dt / 0.005_f64).round() as usize;
                yd.iter()
                    .enumerate()
                    .map(|(k, y)| (y - yc[k * stride]).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        // ZOH + forward-Euler integral + backward-Euler filter are first-order accurate: the
        // error halves with dt (ratio 2 ± 30 % at these step sizes, where N·T is not yet small).
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!((1.4..2.6).contains(&ratio), "errors {errs:?}");
        }
        // At T = 5 ms (N·T = 0.25) the loops differ by a few percent of the unit step.
        assert!(errs[2] < 0.05, "errors {errs:?}");
    }

    #[test]
    fn filter_step_response_is_kd_n_exp_minus_n_t() {
        let (kd, n) = (0.5, 20.0);
        let pid = Pid::new(PidGains::pid(0.0, 0.0, kd, n)).unwrap();
        let mut s = pid.initial_state();
        let h = 1e-4;
        for k in 0..=5000 {
            let t = k as f64 * h;
            // RK4 on ẋ_f = N(Kd − x_f): local error (N h)^5/120 ≈ 3e-16, global ≈ 1e-12 relative.
            assert_relative_eq!(
                pid.output(1.0, &s),
                kd * n * (-n * t).exp(),
                max_relative = 1e-9
            );
            let f = |x: f64| {
                pid.state_derivative(
                    1.0,
                    &PidState {
                        integral: 0.0,
                        filter: x,
                    },
                )
                .filter
            };
            let x = s.filter;
            let k1 = f(x);
            let k2 = f(x + h / 2.0 * k1);
            let k3 = f(x + h / 2.0 * k2);
            let k4 = f(x + h * k3);
            s.filter += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
    }

    #[test]
    fn discrete_filter_is_backward_euler() {
        let (kd, n, dt) = (0.5, 20.0, 0.004);
        let pid = Pid::new(PidGains::pid(0.0, 0.0, kd, n)).unwrap();
        let mut s = pid.initial_state();
        for k in 0..200 {
            let u = pid.update_discrete(1.0, &mut s, dt);
            // Closed form of the backward-Euler recursion. u = N(Kd − x)/(1 + NT) cancels as
            // x → Kd, so rounding is absolute, a few ε·Kd·N (Kd·N = 10): 1e-13 is 1000 ε·Kd·N.
            let expected = kd * n / (1.0 + n * dt).powi(k + 1);
            assert_relative_eq!(u, expected, epsilon = 1e-13);
        }
    }

    #[test]
    fn initial_integral_appears_at_t0() {
        let g = PidGains::pid(1.0, 2.0, 0.3, 10.0).with_initial_integral(4.5);
        let pid = Pid::new(g).unwrap();
        let s = PidState::initial(&g);
        assert_eq!(s.integral, 4.5);
        // Zero error: output is the integral alone, exactly.
        assert_eq!(pid.output(0.0, &s), 4.5);
        let mut sd = s;
        assert_eq!(pid.update_discrete(0.0, &mut sd, 0.004), 4.5);
        // Forward integration: the first tick's output holds I_0, the tick then adds T·Ki·e.
        let pi = Pid::new(PidGains::pi(1.0, 2.0).with_initial_integral(4.5)).unwrap();
        let mut s = pi.initial_state();
        assert_eq!(pi.update_discrete(1.0, &mut s, 0.004), 5.5);
        assert_relative_eq!(s.integral, 4.5 + 0.004 * 2.0, epsilon = 1e-15); // one rounding
    }

    #[test]
    fn output_limits_clamp() {
        let pid = Pid::new(PidGains::pi(2.0, 0.0).with_output_limits(-1.0, 3.0)).unwrap();
        let s = PidState::default();
        assert_eq!(pid.output(10.0, &s), 3.0);
        assert_eq!(pid.output(-10.0, &s), -1.0);
        assert_eq!(pid.output(0.5, &s), 1.0);
        assert_eq!(pid.unsaturated_output(10.0, &s), 20.0);
        let mut sd = s;
        assert_eq!(pid.update_discrete(10.0, &mut sd, 0.01), 3.0);
    }

    #[test]
    fn integral_limits_hold_and_release() {
        let pid = Pid::new(PidGains::pi(0.0, 1.0).with_integral_limits(-0.5, 0.25)).unwrap();
        let mut s = PidState::default();
        for _ in 0..100 {
            pid.update_discrete(1.0, &mut s, 0.01);
        }
        assert_eq!(s.integral, 0.25);
        // At the limit the continuous derivative stops pushing outward ...
        let at_hi = PidState {
            integral: 0.25,
            filter: 0.0,
        };
        assert_eq!(pid.state_derivative(1.0, &at_hi).integral, 0.0);
        // ... but integrates back inward at once.
        assert_eq!(pid.state_derivative(-1.0, &at_hi).integral, -1.0);
        pid.update_discrete(-1.0, &mut s, 0.01);
        assert_relative_eq!(s.integral, 0.24, epsilon = 1e-15); // one step of 0.01
        // Past the limit (a solver step's overshoot) it still does not push outward.
        let over = PidState {
            integral: 0.26,
            filter: 0.0,
        };
        assert_eq!(pid.state_derivative(1.0, &over).integral, 0.0);
    }

    /// First-order plant τ ẏ = −y + sat(u) with the actuator limited to [−1, 1]; a PI asked for
    /// r = 0.8 saturates at the start. Returns the peak y and, for every step that began with the
    /// unclamped output above the limit and a positive error (Ki·e > 0, deepening the
    /// saturation), the integral before and after the step.
    fn saturating_run(pid: &Pid, discrete: bool) -> (f64, Vec<(f64, f64)>) {
        let (tau, r, h) = (1.0, 0.8, 1e-3);
        let mut s = pid.initial_state();
        let mut y = 0.0;
        let mut peak = f64::NEG_INFINITY;
        let mut while_saturated = Vec::new();
        for _ in 0..20_000 {
            let e = r - y;
            let before = s.integral;
            let saturated = e > 0.0 && pid.unsaturated_output(e, &s) > 1.0;
            let u = if discrete {
                pid.update_discrete(e, &mut s, h)
            } else {
                let u = pid.output(e, &s);
                s.integral += h * pid.state_derivative(e, &s).integral; // explicit Euler
                u
            };
            if saturated {
                while_saturated.push((before, s.integral));
            }
            y += h * (-y + u.clamp(-1.0, 1.0)) / tau;
            peak = peak.max(y);
        }
        (peak, while_saturated)
    }

    #[test]
    fn clamping_anti_windup_stops_integration_and_cuts_overshoot() {
        let gains = PidGains::pi(2.0, 5.0);
        let with_aw = Pid::new(gains.with_output_limits(-1.0, 1.0)).unwrap();
        // The same loop without output limits: the actuator still saturates, the PID does not
        // know it.
        let without_aw = Pid::new(gains).unwrap();
        for discrete in [false, true] {
            let (peak_aw, held) = saturating_run(&with_aw, discrete);
            let (peak_plain, _) = saturating_run(&without_aw, discrete);
            // Kp·0.8 = 1.6 > 1 at t = 0, so the loop starts saturated and I stays at I(0) = 0.
            assert!(held.len() > 10);
            assert_eq!(held[0], (0.0, 0.0));
            // Clamping: no integration at all while saturated, exactly.
            for (before, after) in &held {
                assert_eq!(before, after, "discrete: {discrete}");
            }
            // Overshoot above r = 0.8: windup makes it much larger (measured 8x here: 0.17 vs
            // 0.021), so half is a wide margin.
            let (os_aw, os_plain) = (peak_aw - 0.8, peak_plain - 0.8);
            assert!(os_aw < 0.5 * os_plain, "{os_aw} vs {os_plain}");
        }
    }

    #[test]
    fn validation_names_field_and_value() {
        let ok = PidGains::pid(1.0, 1.0, 0.1, 50.0);
        let cases: [(PidGains, &str); 7] = [
            (
                PidGains { kp: f64::NAN, ..ok },
                "kp must be finite, got NaN",
            ),
            (
                PidGains {
                    ki: f64::INFINITY,
                    ..ok
                },
                "ki must be finite, got inf",
            ),
            (
                PidGains {
                    filter_n_rad_s: 0.0,
                    ..ok
                },
                "filter_n_rad_s",
            ),
            (
                ok.with_output_limits(2.0, 1.0),
                "output_limits must satisfy lo <= hi, got (2, 1)",
            ),
            (
                ok.with_integral_limits(0.0, f64::NAN),
                "integral_limits must not be NaN",
            ),
            (
                ok.with_integral_limits(-1.0, 1.0)
                    .with_initial_integral(2.0),
                "initial_integral",
            ),
            (
                PidGains {
                    kd: f64::NEG_INFINITY,
                    ..ok
                },
                "kd must be finite, got -inf",
            ),
        ];
        for (g, msg) in cases {
            let err = Pid::new(g).unwrap_err();
            assert!(err.contains(msg), "{err:?} should contain {msg:?}");
        }
        // N is irrelevant without a derivative term.
        assert!(
            Pid::new(PidGains {
                kd: 0.0,
                filter_n_rad_s: 0.0,
                ..ok
            })
            .is_ok()
        );
        assert!(Pid::new(ok.with_output_limits(f64::NEG_INFINITY, f64::INFINITY)).is_ok());
        assert!(
            PidTiming::Discrete { rate_hz: 0.0 }
                .validate()
                .unwrap_err()
                .contains("rate_hz")
        );
        assert_eq!(PidTiming::default(), PidTiming::Discrete { rate_hz: 250.0 });
    }
}
