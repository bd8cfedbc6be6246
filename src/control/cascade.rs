//! The cascaded PI-PID flight controller of commercial multirotor autopilots: altitude PI →
//! climb-rate PID → collective thrust, and per axis attitude PI → body-rate PID → torque.

use super::pid::{Pid, PidGains, PidState, PidTiming};
use crate::math::{EulerZyx, ssa};
use nalgebra::Vector3;

/// Smallest cos φ·cos θ used in the tilt compensation of the hover feed-forward: beyond 60°
/// of combined tilt the feed-forward stops growing (at most twice the hover thrust) instead of
/// diverging at 90°.
pub const MIN_TILT_COSINE: f64 = 0.5;

/// Gains of the eight loops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeGains {
    /// PI: altitude error (m) → climb-rate setpoint (m/s).
    pub altitude: PidGains,
    /// PID: climb-rate error (m/s) → collective thrust correction (N).
    pub climb_rate: PidGains,
    /// PI: roll, pitch, yaw angle error (rad) → body-rate setpoint p, q, r (rad/s).
    pub attitude: [PidGains; 3],
    /// PID: body-rate error (rad/s) → roll, pitch, yaw torque L, M, N (N·m).
    pub rate: [PidGains; 3],
}

/// What the pilot or guidance asks for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Setpoints {
    /// Altitude h = −z (positive up), m.
    pub altitude_m: f64,
    /// Roll φ, rad.
    pub roll_rad: f64,
    /// Pitch θ, rad.
    pub pitch_rad: f64,
    /// Yaw ψ, rad (the error is wrapped with [`ssa`], so any multiple of 2π is the same).
    pub yaw_rad: f64,
}

/// What the controller measures (here: the true state; a sensor model would sit before it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Altitude h = −z, m.
    pub altitude_m: f64,
    /// Climb rate ḣ = −ż (NED z rate), m/s.
    pub climb_rate_m_s: f64,
    /// ZYX Euler angles of R_nb.
    pub euler: EulerZyx,
    /// Body rates ω_b = (p, q, r), rad/s, {b} FRD.
    pub omega_b_rad_s: Vector3<f64>,
}

/// The cascaded controller. In [`PidTiming::Discrete`] it keeps its own loop states and the
/// held command; in [`PidTiming::Continuous`] the solver owns the states (see
/// [`Cascade::continuous_output`] and [`Cascade::continuous_derivatives`]).
///
/// ```text
/// e_h   = h_ref − h                 ḣ_ref = PI_h(e_h)
/// e_ḣ   = ḣ_ref − ḣ                 ΔF    = PID_ḣ(e_ḣ)
/// F     = F_hover / max(cos φ·cos θ, 0.5) + ΔF                       (N, up)
/// e_φ   = φ_ref − φ,  e_θ = θ_ref − θ,  e_ψ = ssa(ψ_ref − ψ)
/// p_ref = PI_φ(e_φ),  q_ref = PI_θ(e_θ),  r_ref = PI_ψ(e_ψ)
/// L = PID_p(p_ref − p),  M = PID_q(q_ref − q),  N = PID_r(r_ref − r)  (N·m, {b})
/// ```
/// The angle loops command body rates directly from Euler-angle errors, the small-angle
/// simplification of commercial autopilots' angle mode (Euler rates equal body rates near
/// level flight: [`crate::math::t_euler`] ≈ I for φ, θ ≈ 0, Fossen 2021 eq. 2.41);
/// Bouabdallah et al. (2004) use the same decoupled structure. The output [F, L, M, N] goes
/// to a mixer ([`super::Allocation`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    pids: [Pid; 8],
    hover_thrust_n: f64,
    timing: PidTiming,
    states: [PidState; 8],
    command: [f64; 4],
    next_tick: u64,
}

/// A tick is due when t·rate is within this many periods of the next integer, so that times
/// accumulated as k·dt with rounding still hit every tick.
const TICK_TOLERANCE: f64 = 1e-6;

impl Cascade {
    /// Index of the altitude PI in the state array.
    pub const IDX_ALTITUDE: usize = 0;
    /// Index of the climb-rate PID.
    pub const IDX_CLIMB_RATE: usize = 1;
    /// Index of the roll-angle PI (pitch and yaw follow).
    pub const IDX_ROLL: usize = 2;
    /// Index of the pitch-angle PI.
    pub const IDX_PITCH: usize = 3;
    /// Index of the yaw-angle PI.
    pub const IDX_YAW: usize = 4;
    /// Index of the roll-rate (p) PID (q and r follow).
    pub const IDX_P: usize = 5;
    /// Index of the pitch-rate (q) PID.
    pub const IDX_Q: usize = 6;
    /// Index of the yaw-rate (r) PID.
    pub const IDX_R: usize = 7;
    /// Loop names in state order, as used in messages.
    pub const LOOP_NAMES: [&'static str; 8] = [
        "altitude",
        "climb_rate",
        "roll",
        "pitch",
        "yaw",
        "roll_rate",
        "pitch_rate",
        "yaw_rate",
    ];

    /// Validates every loop (messages prefixed with the loop name), the hover thrust (finite,
    /// ≥ 0 N) and the timing (finite rate > 0 Hz).
    pub fn new(
        gains: CascadeGains,
        hover_thrust_n: f64,
        timing: PidTiming,
    ) -> Result<Self, String> {
        let all = [
            gains.altitude,
            gains.climb_rate,
            gains.attitude[0],
            gains.attitude[1],
            gains.attitude[2],
            gains.rate[0],
            gains.rate[1],
            gains.rate[2],
        ];
        let mut pids = [Pid::new(PidGains::default()).expect("zero gains are valid"); 8];
        for (k, (g, pid)) in all.iter().zip(pids.iter_mut()).enumerate() {
            *pid = Pid::new(*g).map_err(|e| format!("{} loop: {e}", Self::LOOP_NAMES[k]))?;
        }
        if !(hover_thrust_n.is_finite() && hover_thrust_n >= 0.0) {
            return Err(format!(
                "hover_thrust_n must be finite and >= 0 N, got {hover_thrust_n}"
            ));
        }
        timing.validate()?;
        let states = pids.map(|p| p.initial_state());
        Ok(Self {
            pids,
            hover_thrust_n,
            timing,
            states,
            command: [0.0; 4],
            next_tick: 0,
        })
    }

    /// The timing.
    pub fn timing(&self) -> PidTiming {
        self.timing
    }

    /// Hover thrust feed-forward F_hover, N.
    pub fn hover_thrust_n(&self) -> f64 {
        self.hover_thrust_n
    }

    /// The loop `idx` (see the `IDX_*` constants).
    pub fn pid(&self, idx: usize) -> &Pid {
        &self.pids[idx]
    }

    /// The loop states at t = 0 (integrals at their initial values, filters at 0), in the
    /// order of the `IDX_*` constants: the initial condition for continuous timing.
    pub fn initial_states(&self) -> [PidState; 8] {
        self.pids.map(|p| p.initial_state())
    }

    /// The states the controller holds (updated by [`Cascade::update`] in discrete timing).
    pub fn states(&self) -> &[PidState; 8] {
        &self.states
    }

    /// Replaces the held states (continuous timing: the runner copies the solver's states in
    /// after each step, so [`Cascade::update`] evaluates at them).
    pub fn set_states(&mut self, states: &[PidState; 8]) {
        self.states = *states;
    }

    /// The command held since the last tick, [F, L, M, N].
    pub fn command(&self) -> [f64; 4] {
        self.command
    }

    /// Back to t = 0: initial states, zero held command, next tick at t = 0.
    pub fn reset(&mut self) {
        self.states = self.initial_states();
        self.command = [0.0; 4];
        self.next_tick = 0;
    }

    /// Tilt-compensated hover feed-forward, N:
    ///
    /// ```text
    /// F_ff = F_hover / max(cos φ·cos θ, MIN_TILT_COSINE)
    /// ```
    /// so that the vertical component of the thrust stays F_hover while the vehicle tilts.
    pub fn feedforward_n(&self, euler: &EulerZyx) -> f64 {
        let c = (euler.roll.cos() * euler.pitch.cos()).max(MIN_TILT_COSINE);
        self.hover_thrust_n / c
    }

    /// Roll, pitch and wrapped yaw errors, rad.
    fn angle_errors(sp: &Setpoints, m: &Measurement) -> [f64; 3] {
        [
            sp.roll_rad - m.euler.roll,
            sp.pitch_rad - m.euler.pitch,
            ssa(sp.yaw_rad - m.euler.yaw),
        ]
    }

    /// The controller at time `t_s` (s): returns [F (N, up), L, M, N (N·m, {b})].
    ///
    /// Discrete timing: a tick is due at t = k / rate (k = 0, 1, …); when one is due the eight
    /// loops run once with [`Pid::update_discrete`] at the nominal period 1 / rate, and the
    /// result is held (zero-order hold) until the next tick. Call at least once per period
    /// (the runner's step must not exceed it); missed ticks are not replayed.
    /// Continuous timing: evaluates [`Cascade::continuous_output`] at the held states (see
    /// [`Cascade::set_states`]). No allocation.
    pub fn update(&mut self, t_s: f64, sp: &Setpoints, m: &Measurement) -> [f64; 4] {
        match self.timing {
            PidTiming::Continuous => {
                self.command = self.continuous_output(sp, m, &self.states);
            }
            PidTiming::Discrete { rate_hz } => {
                let ticks = t_s * rate_hz + TICK_TOLERANCE;
                if ticks >= self.next_tick as f64 {
                    self.command = self.tick(sp, m, 1.0 / rate_hz);
                    self.next_tick = ticks.floor() as u64 + 1;
                }
            }
        }
        self.command
    }

    /// One discrete tick of all loops, outer to inner.
    fn tick(&mut self, sp: &Setpoints, m: &Measurement, dt_s: f64) -> [f64; 4] {
        let (p, s) = (&self.pids, &mut self.states);
        let climb_ref = p[0].update_discrete(sp.altitude_m - m.altitude_m, &mut s[0], dt_s);
        let df = p[1].update_discrete(climb_ref - m.climb_rate_m_s, &mut s[1], dt_s);
        let angle = Self::angle_errors(sp, m);
        let mut tau = [0.0; 3];
        for a in 0..3 {
            let rate_ref = p[2 + a].update_discrete(angle[a], &mut s[2 + a], dt_s);
            tau[a] = p[5 + a].update_discrete(rate_ref - m.omega_b_rad_s[a], &mut s[5 + a], dt_s);
        }
        [self.feedforward_n(&m.euler) + df, tau[0], tau[1], tau[2]]
    }

    /// Loop errors (in state order) and the command of the continuous form.
    fn continuous_eval(
        &self,
        sp: &Setpoints,
        m: &Measurement,
        states: &[PidState; 8],
    ) -> ([f64; 8], [f64; 4]) {
        let p = &self.pids;
        let mut e = [0.0; 8];
        e[0] = sp.altitude_m - m.altitude_m;
        let climb_ref = p[0].output(e[0], &states[0]);
        e[1] = climb_ref - m.climb_rate_m_s;
        let df = p[1].output(e[1], &states[1]);
        let angle = Self::angle_errors(sp, m);
        let mut tau = [0.0; 3];
        for a in 0..3 {
            e[2 + a] = angle[a];
            let rate_ref = p[2 + a].output(angle[a], &states[2 + a]);
            e[5 + a] = rate_ref - m.omega_b_rad_s[a];
            tau[a] = p[5 + a].output(e[5 + a], &states[5 + a]);
        }
        (
            e,
            [self.feedforward_n(&m.euler) + df, tau[0], tau[1], tau[2]],
        )
    }

    /// Continuous-time command [F, L, M, N] at loop states `states` (order of the `IDX_*`
    /// constants), the equations in the type docs with [`Pid::output`] for each loop.
    pub fn continuous_output(
        &self,
        sp: &Setpoints,
        m: &Measurement,
        states: &[PidState; 8],
    ) -> [f64; 4] {
        self.continuous_eval(sp, m, states).1
    }

    /// Time derivatives of the eight loop states ([`Pid::state_derivative`] of each loop at
    /// its error, the errors as in [`Cascade::continuous_output`]), written to `out`.
    pub fn continuous_derivatives(
        &self,
        sp: &Setpoints,
        m: &Measurement,
        states: &[PidState; 8],
        out: &mut [PidState; 8],
    ) {
        let (e, _) = self.continuous_eval(sp, m, states);
        for k in 0..8 {
            out[k] = self.pids[k].state_derivative(e[k], &states[k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MASS_KG: f64 = 1.5;
    const G_M_S2: f64 = 9.81;
    const INERTIA_KG_M2: [f64; 3] = [0.03, 0.03, 0.05];

    /// Test plant: a point mass in NED z with thrust F along −z_b (vertical component
    /// F·cos φ·cos θ) and gravity, plus three decoupled rigid rotations I·ω̇ = τ with Euler
    /// rates equal to body rates. State [z, ż, φ, θ, ψ, p, q, r].
    type Plant = [f64; 8];

    fn plant_rhs(x: &Plant, u: [f64; 4]) -> Plant {
        let zdd = G_M_S2 - u[0] * x[2].cos() * x[3].cos() / MASS_KG;
        [
            x[1],
            zdd,
            x[5],
            x[6],
            x[7],
            u[1] / INERTIA_KG_M2[0],
            u[2] / INERTIA_KG_M2[1],
            u[3] / INERTIA_KG_M2[2],
        ]
    }

    fn measure(x: &Plant) -> Measurement {
        Measurement {
            altitude_m: -x[0],
            climb_rate_m_s: -x[1],
            euler: EulerZyx {
                roll: x[2],
                pitch: x[3],
                yaw: x[4],
            },
            omega_b_rad_s: Vector3::new(x[5], x[6], x[7]),
        }
    }

    fn gains() -> CascadeGains {
        let att = PidGains::pi(6.0, 0.05).with_output_limits(-3.0, 3.0);
        let rate = |i: f64| {
            // Inner bandwidth Kp/I = 20 rad/s, well above the 6 rad/s angle loop.
            PidGains::pid(20.0 * i, 0.5 * i, 0.2 * i, 100.0).with_output_limits(-1.0, 1.0)
        };
        CascadeGains {
            altitude: PidGains::pi(1.0, 0.01).with_output_limits(-2.0, 2.0),
            climb_rate: PidGains::pid(4.0 * MASS_KG, 1.0, 0.05, 50.0)
                .with_output_limits(-10.0, 10.0),
            attitude: [att; 3],
            rate: [
                rate(INERTIA_KG_M2[0]),
                rate(INERTIA_KG_M2[1]),
                rate(INERTIA_KG_M2[2]),
            ],
        }
    }

    fn rk4<const N: usize>(x: &[f64; N], h: f64, f: impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
        let add = |a: &[f64; N], b: &[f64; N], c: f64| std::array::from_fn(|i| a[i] + c * b[i]);
        let k1 = f(x);
        let k2 = f(&add(x, &k1, h / 2.0));
        let k3 = f(&add(x, &k2, h / 2.0));
        let k4 = f(&add(x, &k3, h));
        std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Discrete controller (ZOH) on the plant, RK4 at step h; returns the state at every step.
    fn run_discrete(c: &mut Cascade, sp: &Setpoints, x0: Plant, h: f64, t_end: f64) -> Vec<Plant> {
        let mut x = x0;
        let mut out = vec![x];
        for k in 0..(t_end / h).round() as usize {
            let u = c.update(k as f64 * h, sp, &measure(&x));
            x = rk4(&x, h, |x| plant_rhs(x, u));
            out.push(x);
        }
        out
    }

    /// Continuous controller: plant and the 16 loop states integrated together by RK4.
    fn run_continuous(c: &Cascade, sp: &Setpoints, x0: Plant, h: f64, t_end: f64) -> Vec<Plant> {
        let mut x = [0.0; 24];
        x[..8].copy_from_slice(&x0);
        for (k, s) in c.initial_states().iter().enumerate() {
            x[8 + 2 * k] = s.integral;
            x[9 + 2 * k] = s.filter;
        }
        let f = |x: &[f64; 24]| -> [f64; 24] {
            let plant: Plant = std::array::from_fn(|i| x[i]);
            let states: [PidState; 8] = std::array::from_fn(|k| PidState {
                integral: x[8 + 2 * k],
                filter: x[9 + 2 * k],
            });
            let m = measure(&plant);
            let u = c.continuous_output(sp, &m, &states);
            let mut d = [PidState::default(); 8];
            c.continuous_derivatives(sp, &m, &states, &mut d);
            let pd = plant_rhs(&plant, u);
            std::array::from_fn(|i| match i {
                0..8 => pd[i],
                _ if i % 2 == 0 => d[(i - 8) / 2].integral,
                _ => d[(i - 8) / 2].filter,
            })
        };
        let mut out = vec![x0];
        for _ in 0..(t_end / h).round() as usize {
            x = rk4(&x, h, f);
            out.push(std::array::from_fn(|i| x[i]));
        }
        out
    }

    fn hover_at(h_m: f64) -> Plant {
        [-h_m, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    fn cascade(timing: PidTiming) -> Cascade {
        Cascade::new(gains(), MASS_KG * G_M_S2, timing).unwrap()
    }

    #[test]
    fn hover_holds_altitude() {
        let mut c = cascade(PidTiming::default());
        let sp = Setpoints {
            altitude_m: 10.0,
            ..Setpoints::default()
        };
        let xs = run_discrete(&mut c, &sp, hover_at(10.0), 1e-3, 10.0);
        let last = xs.last().unwrap();
        // An exact equilibrium: F = m g and every error zero, so only rounding moves it.
        assert!((-last[0] - 10.0).abs() < 1e-9, "altitude {}", -last[0]);
        assert_eq!(c.command()[1..], [0.0; 3]);
    }

    #[test]
    fn wrong_hover_feedforward_is_integrated_out() {
        // Feed-forward 10 % low: the climb-rate integral must supply 0.1·m·g.
        let mut c = Cascade::new(gains(), 0.9 * MASS_KG * G_M_S2, PidTiming::default()).unwrap();
        let sp = Setpoints {
            altitude_m: 10.0,
            ..Setpoints::default()
        };
        let xs = run_discrete(&mut c, &sp, hover_at(10.0), 1e-3, 60.0);
        let last = xs.last().unwrap();
        // Slowest pole ≈ Ki_h/Kp_h = 0.05 rad/s: after 60 s the sag of ~0.3 m has decayed
        // below 2 cm.
        assert!((-last[0] - 10.0).abs() < 0.02, "altitude {}", -last[0]);
        assert_relative_eq!(
            c.states()[Cascade::IDX_CLIMB_RATE].integral,
            0.1 * MASS_KG * G_M_S2,
            max_relative = 0.02 // the residual altitude error still feeds the climb integral
        );
    }

    #[test]
    fn altitude_step_settles() {
        let mut c = cascade(PidTiming::default());
        let sp = Setpoints {
            altitude_m: 11.0,
            ..Setpoints::default()
        };
        let xs = run_discrete(&mut c, &sp, hover_at(10.0), 1e-3, 15.0);
        let h: Vec<f64> = xs.iter().map(|x| -x[0]).collect();
        let peak = h.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        // Well-damped: overshoot under 10 % of the step.
        assert!(peak < 11.1, "peak {peak}");
        // 2 % settling band of a 1 m step from 4 s on (outer loop at 1 rad/s). The altitude
        // integral on this integrating plant leaves a slow tail of < 1 cm (pole near
        // −Ki/Kp = −0.01 rad/s), inside the band.
        for (k, hk) in h.iter().enumerate().skip(4000) {
            assert!((hk - 11.0).abs() < 0.02, "h({}) = {hk}", k as f64 * 1e-3);
        }
        assert!(xs.last().unwrap()[1].abs() < 1e-2); // and at rest
    }

    #[test]
    fn pitch_step_settles() {
        let mut c = cascade(PidTiming::default());
        let target = 10f64.to_radians();
        let sp = Setpoints {
            altitude_m: 10.0,
            pitch_rad: target,
            ..Setpoints::default()
        };
        let xs = run_discrete(&mut c, &sp, hover_at(10.0), 1e-3, 5.0);
        let peak = xs.iter().map(|x| x[3]).fold(f64::NEG_INFINITY, f64::max);
        assert!(peak < 1.1 * target, "peak {}°", peak.to_degrees()); // < 10 % overshoot
        // Within 0.1° (1 % of the step) from 2 s on (angle loop at 6 rad/s, inner at 20).
        for x in &xs[2000..] {
            assert!(
                (x[3] - target).abs() < 0.1f64.to_radians(),
                "θ = {}°",
                x[3].to_degrees()
            );
        }
        // The other axes stay put, and the tilt-compensated feed-forward keeps the altitude:
        // the sag while the 10° tilt builds up is a few millimetres.
        let last = xs.last().unwrap();
        assert_eq!((last[2], last[4]), (0.0, 0.0));
        for x in &xs {
            assert!((-x[0] - 10.0).abs() < 0.01, "h = {}", -x[0]);
        }
    }

    #[test]
    fn yaw_error_takes_the_short_way() {
        let c = cascade(PidTiming::Continuous);
        let sp = Setpoints {
            yaw_rad: 3.0,
            ..Setpoints::default()
        };
        let m = Measurement {
            euler: EulerZyx {
                yaw: -3.0,
                ..EulerZyx::default()
            },
            ..Measurement::default()
        };
        // ψ_ref − ψ = 6 rad ≡ 6 − 2π ≈ −0.28 rad: the yaw torque must be negative.
        let u = c.continuous_output(&sp, &m, &c.initial_states());
        assert!(u[3] < 0.0, "yaw torque {}", u[3]);
    }

    #[test]
    fn discrete_ticks_at_rate_and_holds_between() {
        let mut c = cascade(PidTiming::Discrete { rate_hz: 250.0 });
        let sp = Setpoints {
            altitude_m: 1.0,
            pitch_rad: 0.1,
            ..Setpoints::default()
        };
        let mut m = Measurement::default();
        let mut last = c.update(0.0, &sp, &m);
        for k in 1..=40 {
            // The measurement changes every call; the command may change only at k/250 s.
            m.euler.pitch = 0.001 * k as f64;
            let t = k as f64 * 1e-3;
            let u = c.update(t, &sp, &m);
            if k % 4 == 0 {
                assert_ne!(u, last, "tick due at t = {t}");
            } else {
                assert_eq!(u, last, "held at t = {t}");
            }
            last = u;
        }
    }

    #[test]
    fn continuous_and_discrete_cascades_agree() {
        let sp = Setpoints {
            altitude_m: 11.0,
            roll_rad: -0.1,
            pitch_rad: 0.15,
            yaw_rad: 0.5,
        };
        let h = 2.5e-4;
        let xc = run_continuous(&cascade(PidTiming::Continuous), &sp, hover_at(10.0), h, 4.0);
        let err = |rate_hz: f64| {
            let mut c = cascade(PidTiming::Discrete { rate_hz });
            let xd = run_discrete(&mut c, &sp, hover_at(10.0), h, 4.0);
            xd.iter()
                .zip(&xc)
                .map(|(d, c)| {
                    (d[0] - c[0])
                        .abs()
                        .max((d[3] - c[3]).abs())
                        .max((d[4] - c[4]).abs())
                })
                .fold(0.0, f64::max)
        };
        let (e250, e1000) = (err(250.0), err(1000.0));
        // Sampling is a first-order effect: 4x the rate cuts the gap about 4x (at least 2.5x).
        assert!(e1000 < e250 / 2.5, "{e250} vs {e1000}");
        // At 250 Hz the two differ by under 1 % of the steps (1 m, 0.15 rad, 0.5 rad).
        assert!(e250 < 3e-3, "{e250}");
    }

    #[test]
    fn continuous_form_wires_each_loop_to_its_error() {
        let c = cascade(PidTiming::Continuous);
        let sp = Setpoints {
            altitude_m: 12.0,
            roll_rad: 0.08,
            pitch_rad: -0.1,
            yaw_rad: 0.75,
        };
        let m = Measurement {
            altitude_m: 11.5,
            climb_rate_m_s: 0.3,
            euler: EulerZyx {
                roll: 0.05,
                pitch: 0.02,
                yaw: 0.7,
            },
            omega_b_rad_s: Vector3::new(0.1, -0.2, 0.3),
        };
        // Distinct states in every slot, so that a swapped slot changes the result.
        let states: [PidState; 8] = std::array::from_fn(|k| PidState {
            integral: 0.01 * (k as f64 + 1.0),
            filter: -1e-4 * (k as f64 + 1.0),
        });
        let p = |k: usize| c.pid(k);
        let e_h = 0.5;
        let e_climb = p(Cascade::IDX_ALTITUDE).output(e_h, &states[0]) - 0.3;
        let e_angle = [0.03, -0.12, 0.05];
        let mut errors = [
            e_h, e_climb, e_angle[0], e_angle[1], e_angle[2], 0.0, 0.0, 0.0,
        ];
        for a in 0..3 {
            let rate_ref = p(Cascade::IDX_ROLL + a).output(e_angle[a], &states[2 + a]);
            errors[Cascade::IDX_P + a] = rate_ref - m.omega_b_rad_s[a];
        }
        let mut d = [PidState::default(); 8];
        c.continuous_derivatives(&sp, &m, &states, &mut d);
        let u = c.continuous_output(&sp, &m, &states);
        for k in 0..8 {
            let expected = p(k).state_derivative(errors[k], &states[k]);
            // No loop saturated here, so every slot integrates and a wrong slot would show.
            assert!(
                expected.integral != 0.0,
                "loop {k} is saturated: pick other values"
            );
            // Same operations up to the rounding of the angle differences (1e-16 rad).
            assert_relative_eq!(d[k].integral, expected.integral, epsilon = 1e-12);
            assert_relative_eq!(d[k].filter, expected.filter, epsilon = 1e-12);
        }
        let ff = MASS_KG * G_M_S2 / (0.05f64.cos() * 0.02f64.cos());
        let df = p(Cascade::IDX_CLIMB_RATE).output(e_climb, &states[1]);
        assert_relative_eq!(u[0], ff + df, epsilon = 1e-12);
        for a in 0..3 {
            let tau = p(Cascade::IDX_P + a).output(errors[5 + a], &states[5 + a]);
            assert_relative_eq!(u[1 + a], tau, epsilon = 1e-12);
        }
    }

    #[test]
    fn new_rejects_bad_loops_with_their_name() {
        let mut g = gains();
        g.rate[1].kp = f64::NAN;
        let err = Cascade::new(g, 1.0, PidTiming::default()).unwrap_err();
        assert!(
            err.starts_with("pitch_rate loop: kp must be finite"),
            "{err}"
        );
        let err = Cascade::new(gains(), -1.0, PidTiming::default()).unwrap_err();
        assert!(err.contains("hover_thrust_n"), "{err}");
        let bad_rate = PidTiming::Discrete { rate_hz: f64::NAN };
        assert!(
            Cascade::new(gains(), 1.0, bad_rate)
                .unwrap_err()
                .contains("rate_hz")
        );
    }
}
