//! The Dormand-Prince driver loop: the runner's contract (`runner.rs`) with the step chosen by
//! the error estimate ([`Dopri5`]) instead of fixed.
//!
//! The samples, the discrete logic and the events keep the grid t_k = t₀ + k·h of `dt_s`:
//! - a step of the solver runs across as many grid points as its error allows; the state at
//!   each grid point inside it is read from the step's dense output (order 4), then
//!   [`Driver::after_step`] runs and the sample is observed, as after a fixed step;
//! - an event's sign change between two successive checks (grid points and step ends) is
//!   located by bisection on the dense output, to [`EVENT_TOLERANCE_S`];
//! - the solver starts again ([`Dopri5::restart`]: k₁ anew, the step size kept) wherever the
//!   derivative jumps: where the inputs read at a grid point or breakpoint differ from those
//!   just before it (held inputs, or a mode the discrete logic switched), and after an event. No
//!   step crosses an input breakpoint ([`Driver::next_breakpoint`]), so none straddles a jump.
//!   A breakpoint within [`EVENT_TOLERANCE_S`] of a grid point, before or after it, is taken as
//!   the grid point, and one within it after another breakpoint or an event as at that time
//!   ([`settle`]): no step is shorter than the tolerance, and no jump is skipped.
//!   After a grid point where the inputs changed, the next step ends at the next grid point at
//!   the latest: inputs that change at every sample (a controller's) would otherwise make each
//!   step run past the grid point only to be cut back there.
//!
//! After each accepted step the quaternion is renormalised (a projection: Hairer, Lubich &
//! Wanner, *Geometric Numerical Integration*, 2nd ed., 2006, sect. IV.4), as the fixed-step
//! runner does after each step, so that its norm does not drift by the tolerance per step.

use super::runner::{Driver, Flow, RunError, RunOutcome, Samples, SimError, StopReason};
use super::settings::RunSettings;
use super::{EVENT_TOLERANCE_S, Observer};
use crate::config::InputTiming;
use crate::integrator::{Dense, Dopri5, Tolerances};
use crate::stepping::{Stepper, same_bits};
use crate::vehicle::{Inputs, STATE_DIM, StateVector, Vehicle, normalize_quaternion};

/// A run's settings with the tolerances of its [`super::Integrator::Dopri5`].
pub(super) struct AdaptiveRun<'a> {
    /// The grid, the duration, the input timing and the decimation.
    pub settings: &'a RunSettings,
    /// The solver's tolerances.
    pub tolerances: Tolerances,
}

/// The derivative the solver sees: the vehicle's, with the inputs held since the last grid
/// point or breakpoint, or read at each stage. Staged inputs are read at `from` for the step's
/// first stage (its start, or a breakpoint within [`EVENT_TOLERANCE_S`] after it, which counts
/// as at the start), and as their left limit after it (so that a switch at the step's end
/// belongs to the next step, as in `runner.rs`), no later than `until`: a breakpoint just
/// before the grid point the step ends at (taken as that point) switches the inputs at the
/// step's end, not inside it.
struct Rhs<'s, 'v, D> {
    stepper: &'s mut Stepper<'v>,
    driver: &'s D,
    timing: InputTiming,
    held: &'s Inputs,
    from: f64,
    until: f64,
}

impl<D: Driver> Rhs<'_, '_, D> {
    fn eval(&mut self, t: f64, x: &StateVector) -> StateVector {
        match self.timing {
            InputTiming::Held => self.stepper.derivative(x, self.held),
            InputTiming::Stage => {
                let u = if t <= self.from {
                    self.driver.inputs(self.from, x)
                } else {
                    self.driver.inputs_before(t.min(self.until), x)
                };
                self.stepper.derivative(x, &u)
            }
        }
    }
}

/// Where the inputs "at `t`" are read: `t`, or the last of the breakpoints that follow it
/// within [`EVENT_TOLERANCE_S`] each, which count as at `t` (a schedule's time that the grid's
/// t₀ + k·h misses by a rounding, on either side).
fn settle<D: Driver>(driver: &D, t: f64) -> f64 {
    let mut s = t;
    while let Some(tb) = driver.next_breakpoint(s) {
        if tb <= s || tb > s + EVENT_TOLERANCE_S {
            break;
        }
        s = tb;
    }
    s
}

/// The inputs just before `t`: those the last step used.
fn left_inputs<D: Driver>(
    driver: &D,
    timing: InputTiming,
    held: &Inputs,
    t: f64,
    x: &StateVector,
) -> Inputs {
    match timing {
        InputTiming::Held => *held,
        InputTiming::Stage => driver.inputs_before(t, x),
    }
}

/// The end of the next step at the latest: the run's end, the first breakpoint after the
/// step's start `from` (settled: [`settle`]), and the next grid point when `to_grid`; whether
/// it is a breakpoint; and the time staged inputs are read until (∞, or a breakpoint just
/// before the grid point the step ends at). A breakpoint within [`EVENT_TOLERANCE_S`] of a grid
/// point, before or after it, is taken as the grid point: the step ends there, and the inputs
/// read there are those after the breakpoint. (The fixed-step runner takes one just after a
/// grid point as a sub-step of that length with the inputs before it: the two differ by the
/// inputs' jump over at most 1e-10 s.)
fn step_limit<D: Driver>(
    settings: &RunSettings,
    driver: &D,
    (t_start, from): (f64, f64),
    to_grid: bool,
) -> (f64, bool, f64) {
    let n = settings.steps();
    let t_final = settings.time(n);
    let (mut limit, mut breakpoint, mut until) = (t_final, false, f64::INFINITY);
    if let Some(tb) = driver.next_breakpoint(from)
        && tb > from
        && tb < t_final - EVENT_TOLERANCE_S
    {
        let j = ((tb - settings.time(0)) / settings.dt_s())
            .round()
            .clamp(0.0, n as f64) as u64;
        let g = settings.time(j);
        (limit, breakpoint, until) = if (g - tb).abs() > EVENT_TOLERANCE_S {
            (tb, true, f64::INFINITY)
        } else if tb < g {
            (g, true, tb)
        } else {
            (g, true, f64::INFINITY)
        };
    }
    if to_grid {
        // The grid point after t_start (t_start is on the grid after a restart there).
        let j = ((t_start - settings.time(0)) / settings.dt_s()).floor() as u64 + 1;
        let mut g = settings.time(j.min(n));
        if g <= t_start + EVENT_TOLERANCE_S {
            g = settings.time((j + 1).min(n));
        }
        if g < limit {
            (limit, breakpoint, until) = (g, false, f64::INFINITY);
        }
    }
    (limit, breakpoint, until)
}

/// Locates the event inside [ta, tb] on the dense output: g(ta) < 0 ≤ g(tb); returns the
/// first time of the bracket's upper end and the state there.
fn locate<D: Driver>(
    driver: &D,
    dense: &Dense<STATE_DIM>,
    (ta, tb): (f64, f64),
    xb: &StateVector,
) -> (f64, StateVector) {
    let (mut lo, mut hi) = (ta, tb);
    let mut x_hi = *xb;
    while hi - lo > EVENT_TOLERANCE_S {
        let mid = 0.5 * (lo + hi);
        let xm = dense.at(mid);
        if driver.event(mid, &xm).is_some_and(|g| g >= 0.0) {
            hi = mid;
            x_hi = xm;
        } else {
            lo = mid;
        }
    }
    (hi, x_hi)
}

/// [`super::simulate`] with Dormand-Prince.
pub(super) fn simulate<D: Driver, O: Observer>(
    vehicle: &Vehicle,
    run: &AdaptiveRun<'_>,
    x0: &StateVector,
    driver: &mut D,
    observer: &mut O,
) -> Result<RunOutcome, RunError> {
    let settings = run.settings;
    let timing = settings.input_timing();
    let n = settings.steps();
    let mut stepper = Stepper::new(vehicle);
    let mut samples = Samples::new(vehicle, driver);
    let t0 = settings.time(0);
    let mut x = *x0;
    driver.plan(settings);
    driver.initialize(t0, &mut x);
    samples.observe(t0, &x, true, driver, observer)?;
    let fail = |t_s: f64, reason, x: &StateVector| SimError::Adaptive {
        t_s,
        reason,
        last_state: Box::new(*x),
        tolerances: run.tolerances,
    };
    let from0 = settle(driver, t0);
    let mut held = driver.inputs(from0, &x);
    let mut solver = {
        let mut rhs = Rhs {
            stepper: &mut stepper,
            driver,
            timing,
            held: &held,
            from: from0,
            until: f64::INFINITY,
        };
        Dopri5::new(t0, x, run.tolerances, settings.duration_s(), |t, xs| {
            rhs.eval(t, xs)
        })
        .map_err(|e| fail(t0, e, &x))?
    };
    // Grid points passed (the next is t_{k+1}); whether the next step ends at it at the latest.
    let mut k: u64 = 0;
    let mut to_grid = false;
    loop {
        let (t_start, x_start) = (solver.t(), *solver.x());
        let from = settle(driver, t_start);
        let (limit, at_breakpoint, until) = step_limit(settings, driver, (t_start, from), to_grid);
        let dense = {
            let mut rhs = Rhs {
                stepper: &mut stepper,
                driver,
                timing,
                held: &held,
                from,
                until,
            };
            solver.step(limit, |t, xs| rhs.eval(t, xs))
        }
        .map_err(|e| fail(t_start, e, &x_start))?;
        solver.project(normalize_quaternion);
        let (t1, x1) = (solver.t(), *solver.x());
        // Walk the step's checks in order: each grid point inside it, then its end.
        let (mut tc, mut xc) = (t_start, x_start);
        // Where the solver starts again, and with which held inputs.
        let mut restart: Option<(f64, StateVector)> = None;
        while restart.is_none() {
            let g = settings.time(k + 1);
            let on_grid = g <= t1;
            let tp = if on_grid { g } else { t1 };
            let mut xp = if tp == t1 { x1 } else { dense.at(tp) };
            if tp <= tc && !on_grid {
                break;
            }
            let mut jumped = false;
            if let (Some(ga), Some(gb)) = (driver.event(tc, &xc), driver.event(tp, &xp))
                && ga < 0.0
                && gb >= 0.0
            {
                let (te, mut xe) = locate(driver, &dense, (tc, tp), &xp);
                if driver.on_event(te, &mut xe) == Flow::Stop {
                    samples.observe(te, &xe, true, driver, observer)?;
                    return Ok(outcome(StopReason::Requested, te, xe, k + 1, &solver));
                }
                if !(on_grid && tp - te <= EVENT_TOLERANCE_S) {
                    held = driver.inputs(settle(driver, te), &xe);
                    restart = Some((te, xe));
                    break;
                }
                // The event is at the grid point: the point's logic sees the state after it.
                xp = xe;
                jumped = true;
            }
            if !(on_grid || at_breakpoint && t1 == limit) {
                // A step's end between grid points: held inputs are read at grid points and
                // breakpoints only.
                break;
            }
            // What the step used at its end: staged inputs no later than `until`.
            let left = left_inputs(driver, timing, &held, tp.min(until), &xp);
            if on_grid {
                let flow = driver.after_step(tp, &xp);
                k += 1;
                let last = k == n || flow == Flow::Stop;
                let record = last || k.is_multiple_of(settings.decimation());
                samples.observe(tp, &xp, record, driver, observer)?;
                if last {
                    let reason = if flow == Flow::Stop {
                        StopReason::Requested
                    } else {
                        StopReason::EndTime
                    };
                    return Ok(outcome(reason, tp, xp, k, &solver));
                }
            }
            let right = driver.inputs(settle(driver, tp), &xp);
            let changed = !same_bits(&left, &right);
            if on_grid {
                to_grid = changed;
            }
            if changed || jumped {
                held = right;
                restart = Some((tp, xp));
            }
            (tc, xc) = (tp, xp);
            if !on_grid {
                break;
            }
        }
        if let Some((t, xr)) = restart {
            let mut rhs = Rhs {
                stepper: &mut stepper,
                driver,
                timing,
                held: &held,
                from: settle(driver, t),
                until: f64::INFINITY,
            };
            solver
                .restart(t, xr, |ts, xs| rhs.eval(ts, xs))
                .map_err(|e| fail(t, e, &xr))?;
        }
    }
}

fn outcome(
    reason: StopReason,
    t_s: f64,
    state: StateVector,
    steps: u64,
    solver: &Dopri5<STATE_DIM>,
) -> RunOutcome {
    RunOutcome {
        reason,
        t_s,
        state,
        steps,
        adaptive: Some(solver.stats()),
    }
}
