//! The driver loop: advances the integrator, runs the discrete logic between steps, checks for
//! divergence and hands samples to observers. The fixed-step loop is here; the Dormand-Prince
//! loop, on the same grid of samples, is `adaptive.rs`.

use super::adaptive;
use super::settings::{Integrator, RunSettings};
use crate::config::InputTiming;
use crate::integrator::{AdaptiveError, AdaptiveStats, ButcherTableau, Method, Tolerances};
use crate::math::Number;
use crate::output::OutputError;
use crate::stepping::Stepper;
use crate::vehicle::{Inputs, State, StateVector, Vehicle};

/// What the discrete logic asks for after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Keep going.
    Continue,
    /// Stop now (the manoeuvre is complete).
    Stop,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StopReason {
    /// Reached `duration_s`.
    EndTime,
    /// The driver asked to stop.
    Requested,
}

/// The inputs and discrete logic of a manoeuvre.
pub trait Driver {
    /// Called once, before [`Driver::initialize`], with the settings of the run: if it goes to
    /// its end, the run samples t₀ and every step end, at `settings.time(k)` for
    /// k = 0..=`settings.steps()`. A driver whose metrics depend on the whole series (the
    /// flight's windows over its last samples) uses it to keep running values instead of the
    /// series.
    fn plan(&mut self, _settings: &RunSettings) {}

    /// Sets the driver's continuous states (controller memory, actuator states) in the initial
    /// state vector, before the first sample.
    fn initialize(&mut self, _t0: f64, _x: &mut StateVector) {}

    /// The inputs at time `t` for state `x`. Called once per step at its start when inputs are
    /// held, or at each stage time otherwise. Must not allocate (it runs in the hot loop).
    fn inputs(&self, t: f64, x: &StateVector) -> Inputs;

    /// The inputs' left limit at `t` (just before `t`): used for the stages after the first of
    /// a step, so that a switch scheduled exactly at the step's end takes effect in the next
    /// step. The default is [`Driver::inputs`] (inputs without steps).
    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        self.inputs(t, x)
    }

    /// The first input discontinuity (a step, or a kink of a ramp) strictly after `t`: the
    /// runner ends a step there, so no step straddles it and the method keeps its order.
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }

    /// Discrete update after each completed step (manoeuvre phases, metrics).
    fn after_step(&mut self, _t: f64, _x: &StateVector) -> Flow {
        Flow::Continue
    }

    /// An event function g(t, x) whose sign change from negative to non-negative inside a step
    /// is located by the runner (bisection on the step size, to [`EVENT_TOLERANCE_S`]); then
    /// [`Driver::on_event`] runs at the located time and the step is completed from there.
    /// `None` (the default) means no event is watched.
    fn event(&self, _t: f64, _x: &StateVector) -> Option<f64> {
        None
    }

    /// Called at a located event with the state just after the crossing; may change the state
    /// (a reset) and the driver's own mode.
    fn on_event(&mut self, _t: f64, _x: &mut StateVector) -> Flow {
        Flow::Continue
    }

    /// Names of the extra CSV columns this driver records after the state and actuator columns.
    fn extra_columns(&self) -> Vec<String> {
        Vec::new()
    }

    /// Values of the extra columns at a sample (`out.len()` equals the number of columns).
    fn extras(&self, _t: f64, _x: &StateVector, _inputs: &Inputs, _out: &mut [f64]) {}
}

impl<D: Driver + ?Sized> Driver for Box<D> {
    fn plan(&mut self, settings: &RunSettings) {
        (**self).plan(settings)
    }
    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        (**self).initialize(t0, x)
    }
    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        (**self).inputs(t, x)
    }
    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        (**self).inputs_before(t, x)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (**self).next_breakpoint(t)
    }
    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        (**self).after_step(t, x)
    }
    fn event(&self, t: f64, x: &StateVector) -> Option<f64> {
        (**self).event(t, x)
    }
    fn on_event(&mut self, t: f64, x: &mut StateVector) -> Flow {
        (**self).on_event(t, x)
    }
    fn extra_columns(&self) -> Vec<String> {
        (**self).extra_columns()
    }
    fn extras(&self, t: f64, x: &StateVector, inputs: &Inputs, out: &mut [f64]) {
        (**self).extras(t, x, inputs, out)
    }
}

/// Width of the time bracket to which events are located, s.
pub const EVENT_TOLERANCE_S: f64 = 1e-10;

/// One sample, passed to observers after every step (and at t = 0).
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time, s.
    pub t_s: f64,
    /// Integrated state.
    pub x: &'a StateVector,
    /// Inputs at the sample time.
    pub inputs: &'a Inputs,
    /// Medium indicator ζ: 1 in air, 0 in water.
    pub zeta: f64,
    /// Whether this sample is to be written (output decimation; the first and last always).
    pub record: bool,
    /// Values of the driver's extra columns (filled only when `record`).
    pub extras: &'a [f64],
}

/// Receives samples as the run goes (CSV writer, metrics, progress). Observers combine as a
/// pair, `&mut (&mut a, &mut b)`, each seeing every sample in turn. The standard CSV is
/// [`CaseWriter`](super::CaseWriter)'s, the track metrics
/// [`TrackMetrics`](super::TrackMetrics)'.
pub trait Observer {
    /// Called for every sample.
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError>;
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        self.0.observe(s)?;
        self.1.observe(s)
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn observe(&mut self, s: &Sample<'_>) -> Result<(), OutputError> {
        (**self).observe(s)
    }
}

/// An observer that ignores every sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _s: &Sample<'_>) -> Result<(), OutputError> {
        Ok(())
    }
}

/// A simulation that could not complete.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The state became non-finite. The message gives the times to the step's decimals, the
    /// state in exponent form and what to try: a smaller fixed step (half this one) and, for
    /// a method of lower order, `integrator = "rk4"`, whose stability region is the largest
    /// of the methods available.
    #[error(
        "simulation diverged: the state became non-finite in the step from t = {} s to t = {} s \
         ({method}, dt = {} s); last finite state: {}; {}",
        StepTime { t_s: *last_t_s, dt_s: *dt_s },
        StepTime { t_s: *t_s, dt_s: *dt_s },
        Number(*dt_s),
        describe(last_state),
        hint(*dt_s, *method)
    )]
    Diverged {
        /// End time of the failed step, s.
        t_s: f64,
        /// Time of the last finite state, s.
        last_t_s: f64,
        /// The last finite state.
        last_state: Box<StateVector>,
        /// The run's fixed step, s.
        dt_s: f64,
        /// The run's integration method.
        method: Method,
    },
    /// Dormand-Prince could not go on: its step size fell below the clock's resolution (the
    /// solution diverges or is singular there), or the derivative was not finite where it
    /// started again after an event.
    #[error(
        "simulation failed: dopri5 (rtol = {}, atol = {}) stopped: {reason}; last accepted \
         state: {}",
        Number(tolerances.rtol),
        Number(tolerances.atol),
        describe(last_state)
    )]
    Adaptive {
        /// Time reached, s.
        t_s: f64,
        /// What the solver reported.
        reason: AdaptiveError,
        /// The last accepted state.
        last_state: Box<StateVector>,
        /// The run's tolerances.
        tolerances: Tolerances,
    },
}

/// What to try after a divergence: the fixed step halved (`--dt` on the command line, `dt_s`
/// in the file), and RK4 when the method is of lower order (along the negative real axis its
/// stability region reaches h·λ = −2.79, Euler's and Heun's −2, BS3's −2.51).
fn hint(dt_s: f64, method: Method) -> String {
    let half = Number(dt_s / 2.0);
    match method {
        Method::Rk4 => format!("try a smaller step (--dt {half}, or dt_s = {half} in the file)"),
        _ => format!(
            "try a smaller step (--dt {half}, or dt_s = {half} in the file) or integrator = \"rk4\""
        ),
    }
}

/// A time on a run's grid, written with the decimals its step needs (`0.30 s` at dt = 0.01 s,
/// not `0.30000000000000004 s`); a time off the grid (a step split at an event) in full.
struct StepTime {
    t_s: f64,
    dt_s: f64,
}

impl std::fmt::Display for StepTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (t, dt) = (self.t_s, self.dt_s);
        let decimals = (0..=12usize).find(|&d| {
            let scale = 10f64.powi(d as i32);
            ((dt * scale).round() / scale - dt).abs() <= 1e-9 * dt
        });
        match decimals {
            Some(d) => {
                let scale = 10f64.powi(d as i32);
                if ((t * scale).round() / scale - t).abs() <= 1e-9 * dt {
                    return write!(f, "{t:.d$}");
                }
                write!(f, "{}", Number(t))
            }
            None => write!(f, "{}", Number(t)),
        }
    }
}

pub(super) fn describe(x: &StateVector) -> String {
    let s = State::from_vector(x);
    let e = s.euler();
    format!(
        "x={:.6e} y={:.6e} z={:.6e} m, phi={:.4} theta={:.4} psi={:.4} rad, u={:.6e} v={:.6e} \
         w={:.6e} m/s, p={:.6e} q={:.6e} r={:.6e} rad/s",
        s.p_n_m.x,
        s.p_n_m.y,
        s.p_n_m.z,
        e.roll,
        e.pitch,
        e.yaw,
        s.v_b_m_s.x,
        s.v_b_m_s.y,
        s.v_b_m_s.z,
        s.omega_b_rad_s.x,
        s.omega_b_rad_s.y,
        s.omega_b_rad_s.z
    )
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Why it stopped.
    pub reason: StopReason,
    /// Final time, s.
    pub t_s: f64,
    /// Final state.
    pub state: StateVector,
    /// Sample intervals completed: steps of the fixed step, or intervals of `dt_s` covered by
    /// Dormand-Prince's steps.
    pub steps: u64,
    /// Dormand-Prince's accepted and rejected steps and derivative calls (`None` for a
    /// fixed-step method).
    pub adaptive: Option<AdaptiveStats>,
}

/// A run that failed, with what it had reached (observers have seen every finite sample).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The physics failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// An observer failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

fn advance<D: Driver>(
    stepper: &mut Stepper<'_>,
    tableau: &ButcherTableau,
    timing: InputTiming,
    t: f64,
    h: f64,
    x: &StateVector,
    driver: &D,
) -> StateVector {
    match timing {
        InputTiming::Held => {
            let u = driver.inputs(t, x);
            stepper.step(tableau, t, h, x, &u)
        }
        InputTiming::Stage => stepper.step_staged(tableau, t, h, x, |ts, xs| {
            if ts > t {
                driver.inputs_before(ts, xs)
            } else {
                driver.inputs(ts, xs)
            }
        }),
    }
}

/// Hands a sample to the observer: the inputs at the sample and, when it is recorded, the
/// driver's extra columns (kept here, so that a sample allocates nothing).
pub(super) struct Samples<'v> {
    vehicle: &'v Vehicle,
    extras: Vec<f64>,
}

impl<'v> Samples<'v> {
    pub(super) fn new<D: Driver>(vehicle: &'v Vehicle, driver: &D) -> Self {
        Self {
            vehicle,
            extras: vec![0.0; driver.extra_columns().len()],
        }
    }

    /// The sample of `x` at `t`, written when `record`.
    pub(super) fn observe<D: Driver, O: Observer>(
        &mut self,
        t: f64,
        x: &StateVector,
        record: bool,
        driver: &D,
        observer: &mut O,
    ) -> Result<(), OutputError> {
        let u = driver.inputs(t, x);
        if record {
            driver.extras(t, x, &u, &mut self.extras);
        }
        observer.observe(&Sample {
            t_s: t,
            x,
            inputs: &u,
            zeta: self.vehicle.zeta(x, &u),
            record,
            extras: &self.extras,
        })
    }
}

/// Runs from `x0` at the start time to the end time or until the driver stops, passing every
/// sample to `observer`: at the start and at every t_k = t0 + k·h (not accumulated), h being
/// `dt_s`; the last sample at the end (or where the driver stopped). At each sample, in this
/// order: event location inside the interval before it (if the driver watches one), divergence
/// check, [`Driver::after_step`], observation.
///
/// With a fixed-step method, each interval is one step. An event inside step k splits it at
/// the located time t_e: the state is advanced to t_e, [`Driver::on_event`] runs, and the step
/// is completed from t_e to t_{k+1}; an input breakpoint inside a step
/// ([`Driver::next_breakpoint`]) splits it the same way. The time grid and the output rows stay
/// on multiples of h.
///
/// With [`Integrator::Dopri5`], Dormand-Prince's steps run across the intervals, each sample
/// read from the dense output of the step that covers it (see `adaptive.rs` for where the
/// solver starts again).
pub fn simulate<D: Driver, O: Observer>(
    vehicle: &Vehicle,
    settings: &RunSettings,
    x0: &StateVector,
    driver: &mut D,
    observer: &mut O,
) -> Result<RunOutcome, RunError> {
    match settings.integrator() {
        Integrator::Fixed(method) => {
            simulate_fixed(vehicle, settings, method, x0, driver, observer)
        }
        Integrator::Dopri5(tolerances) => adaptive::simulate(
            vehicle,
            &adaptive::AdaptiveRun {
                settings,
                tolerances,
            },
            x0,
            driver,
            observer,
        ),
    }
}

/// [`simulate`] with a fixed-step method.
fn simulate_fixed<D: Driver, O: Observer>(
    vehicle: &Vehicle,
    settings: &RunSettings,
    method: Method,
    x0: &StateVector,
    driver: &mut D,
    observer: &mut O,
) -> Result<RunOutcome, RunError> {
    let tableau = method.tableau();
    let timing = settings.input_timing();
    let n = settings.steps();
    let mut stepper = Stepper::new(vehicle);
    let mut samples = Samples::new(vehicle, driver);
    let mut x = *x0;
    driver.plan(settings);
    driver.initialize(settings.time(0), &mut x);
    let diverged = |t_s: f64, last_t_s: f64, x: &StateVector| SimError::Diverged {
        t_s,
        last_t_s,
        last_state: Box::new(*x),
        dt_s: settings.dt_s(),
        method,
    };
    samples.observe(settings.time(0), &x, true, driver, observer)?;
    for k in 0..n {
        let t_end = settings.time(k + 1);
        let mut t = settings.time(k);
        let mut flow = Flow::Continue;
        // The step, split at each located event (a few splits at most in practice).
        loop {
            // End this (sub)step at the next input breakpoint inside it, if any.
            let target = match driver.next_breakpoint(t) {
                Some(tb) if tb < t_end - EVENT_TOLERANCE_S => tb,
                _ => t_end,
            };
            let h = target - t;
            let next = advance(&mut stepper, &tableau, timing, t, h, &x, driver);
            if !next.iter().all(|v| v.is_finite()) {
                return Err(diverged(target, t, &x).into());
            }
            let crossed = match (driver.event(t, &x), driver.event(target, &next)) {
                (Some(g0), Some(g1)) => g0 < 0.0 && g1 >= 0.0,
                _ => false,
            };
            if !crossed {
                x = next;
                t = target;
                if target < t_end {
                    continue;
                }
                break;
            }
            // Bisect on the step size: g(t + lo) < 0 <= g(t + hi).
            let (mut lo, mut hi) = (0.0, h);
            let mut x_hi = next;
            while hi - lo > EVENT_TOLERANCE_S {
                let mid = 0.5 * (lo + hi);
                let xm = advance(&mut stepper, &tableau, timing, t, mid, &x, driver);
                if driver.event(t + mid, &xm).is_some_and(|g| g >= 0.0) {
                    hi = mid;
                    x_hi = xm;
                } else {
                    lo = mid;
                }
            }
            if !x_hi.iter().all(|v| v.is_finite()) {
                return Err(diverged(t + hi, t, &x).into());
            }
            x = x_hi;
            t += hi;
            flow = driver.on_event(t, &mut x);
            if flow == Flow::Stop {
                break;
            }
            if t_end - t <= EVENT_TOLERANCE_S {
                t = t_end;
                break;
            }
        }
        if flow != Flow::Stop {
            flow = driver.after_step(t_end, &x);
        }
        // t is the time of x: t_end, or an event time when the driver stopped there.
        let t_now = t;
        let last = k + 1 == n || flow == Flow::Stop;
        samples.observe(
            t_now,
            &x,
            last || (k + 1) % settings.decimation() == 0,
            driver,
            observer,
        )?;
        if flow == Flow::Stop {
            return Ok(RunOutcome {
                reason: StopReason::Requested,
                t_s: t_now,
                state: x,
                steps: k + 1,
                adaptive: None,
            });
        }
    }
    Ok(RunOutcome {
        reason: StopReason::EndTime,
        t_s: settings.time(n),
        state: x,
        steps: n,
        adaptive: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diverged(t_s: f64, last_t_s: f64, dt_s: f64, method: Method) -> String {
        let mut x = StateVector::zeros();
        x[0] = 1e300;
        x[7] = -5e-324;
        SimError::Diverged {
            t_s,
            last_t_s,
            last_state: Box::new(x),
            dt_s,
            method,
        }
        .to_string()
    }

    #[test]
    fn divergence_gives_times_to_the_step_state_in_exponent_form_and_a_hint() {
        let e = diverged(0.1 + 0.2, 0.29, 0.01, Method::Rk4);
        assert!(
            e.contains("from t = 0.29 s to t = 0.30 s (rk4, dt = 0.01 s)"),
            "{e}"
        );
        assert!(
            e.contains("x=1.000000e300 y=0.000000e0 z=0.000000e0 m"),
            "{e}"
        );
        assert!(e.contains("u=-4.940656e-324"), "{e}");
        assert!(e.len() < 450, "{} characters: {e}", e.len());
        assert!(
            e.ends_with("try a smaller step (--dt 0.005, or dt_s = 0.005 in the file)"),
            "{e}"
        );
        let e = diverged(2.5, 2.0, 0.5, Method::Euler);
        assert!(e.contains("from t = 2.0 s to t = 2.5 s (euler"), "{e}");
        assert!(e.ends_with("(--dt 0.25, or dt_s = 0.25 in the file) or integrator = \"rk4\""));
        // A step ended at an event, off the grid, is written in full.
        let e = diverged(0.123456789, 0.12, 0.01, Method::Rk4);
        assert!(e.contains("to t = 0.123456789 s"), "{e}");
    }
}
