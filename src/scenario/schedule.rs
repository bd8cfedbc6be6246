//! The `schedule` scenario kind: open-loop inputs as functions of time.

use super::runner::Driver;
use super::signal::Signal;
use crate::actuators::{MAX_SURFACES, MAX_THRUSTERS};
use crate::config::WrenchFrame;
use crate::vehicle::{Inputs, StateVector};
use nalgebra::Vector6;

/// A piecewise-linear function of time through breakpoints `(t_i, y_i)`, held constant before
/// the first and after the last breakpoint. Evaluation is a binary search: O(log n), no
/// allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseLinear<T> {
    t_s: Vec<f64>,
    y: Vec<T>,
}

impl<T> PiecewiseLinear<T>
where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    /// Breakpoints with strictly increasing times (checked by the caller); at least one.
    pub fn new(t_s: Vec<f64>, y: Vec<T>) -> Self {
        assert_eq!(t_s.len(), y.len(), "one value per breakpoint");
        assert!(!t_s.is_empty(), "at least one breakpoint");
        Self { t_s, y }
    }

    /// The first breakpoint strictly after `t` (a kink of the piecewise-linear function).
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.t_s
            .get(self.t_s.partition_point(|&ti| ti <= t))
            .copied()
    }

    /// The value at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> T {
        let n = self.t_s.len();
        if t <= self.t_s[0] {
            return self.y[0];
        }
        if t >= self.t_s[n - 1] {
            return self.y[n - 1];
        }
        // First index with t_s[i] > t; 1 <= i <= n-1 here.
        let i = self.t_s.partition_point(|&ti| ti <= t);
        let (t0, t1) = (self.t_s[i - 1], self.t_s[i]);
        let s = (t - t0) / (t1 - t0);
        self.y[i - 1] + (self.y[i] - self.y[i - 1]) * s
    }
}

/// Time-scheduled commands for the vehicle's actuators: one optional [`Signal`] per control
/// surface (rad) and per thruster (V), in the vehicle's order.
#[derive(Debug, Clone, Default)]
pub struct ActuatorSchedule {
    surfaces_rad: [Option<Signal>; MAX_SURFACES],
    thrusters_v: [Option<Signal>; MAX_THRUSTERS],
}

impl ActuatorSchedule {
    /// Sets the signal of surface `k` (rad).
    pub fn set_surface(&mut self, k: usize, s: Signal) {
        self.surfaces_rad[k] = Some(s);
    }

    /// Sets the signal of thruster `k` (V).
    pub fn set_thruster(&mut self, k: usize, s: Signal) {
        self.thrusters_v[k] = Some(s);
    }

    /// Gives every surface among the first `commands.len()` that has no signal the constant
    /// command `commands[k]` (rad): the trimmed deflections under a manoeuvre's own signals.
    pub fn fill_surfaces(&mut self, commands: &[f64]) {
        for (slot, &c) in self.surfaces_rad.iter_mut().zip(commands) {
            if slot.is_none() {
                *slot = Some(Signal::Constant(c));
            }
        }
    }

    /// Writes the commands at time `t` into `inputs` (unscheduled actuators stay at zero).
    #[inline]
    pub fn apply(&self, t: f64, inputs: &mut Inputs) {
        self.apply_with(inputs, |s| s.at(t));
    }

    /// [`ActuatorSchedule::apply`] with the signals' left limits at `t` ([`Signal::before`]).
    #[inline]
    pub fn apply_before(&self, t: f64, inputs: &mut Inputs) {
        self.apply_with(inputs, |s| s.before(t));
    }

    #[inline]
    fn apply_with(&self, inputs: &mut Inputs, value: impl Fn(&Signal) -> f64) {
        for (u, s) in inputs.surfaces_rad.iter_mut().zip(&self.surfaces_rad) {
            if let Some(s) = s {
                *u = value(s);
            }
        }
        for (u, s) in inputs.thrusters_v.iter_mut().zip(&self.thrusters_v) {
            if let Some(s) = s {
                *u = value(s);
            }
        }
    }

    /// The first breakpoint of any signal strictly after `t`.
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.surfaces_rad
            .iter()
            .chain(&self.thrusters_v)
            .flatten()
            .filter_map(|s| s.next_breakpoint(t))
            .reduce(f64::min)
    }
}

/// Inputs of a `schedule` scenario: an external wrench and actuator commands on time
/// schedules.
#[derive(Debug, Clone)]
pub struct Schedule {
    frame: WrenchFrame,
    wrench: Option<PiecewiseLinear<Vector6<f64>>>,
    actuators: ActuatorSchedule,
}

impl Schedule {
    /// A schedule with an optional piecewise-linear wrench in the given frame.
    pub fn new(frame: WrenchFrame, wrench: Option<PiecewiseLinear<Vector6<f64>>>) -> Self {
        Self {
            frame,
            wrench,
            actuators: ActuatorSchedule::default(),
        }
    }

    /// Adds actuator commands.
    pub fn with_actuators(mut self, actuators: ActuatorSchedule) -> Self {
        self.actuators = actuators;
        self
    }

    /// The actuator commands.
    pub(super) fn actuators_mut(&mut self) -> &mut ActuatorSchedule {
        &mut self.actuators
    }

    /// The wrench at `t` in the schedule's frame.
    pub fn wrench_at(&self, t: f64) -> Vector6<f64> {
        self.wrench
            .as_ref()
            .map_or_else(Vector6::zeros, |w| w.at(t))
    }
}

impl Schedule {
    fn wrench_inputs(&self, t: f64) -> Inputs {
        let w = self.wrench_at(t);
        match self.frame {
            WrenchFrame::Body => Inputs {
                wrench_b: w,
                ..Inputs::default()
            },
            WrenchFrame::Ned => Inputs {
                wrench_n: w,
                ..Inputs::default()
            },
        }
    }
}

impl Driver for Schedule {
    fn inputs_before(&self, t: f64, _x: &StateVector) -> Inputs {
        let mut u = self.wrench_inputs(t);
        self.actuators.apply_before(t, &mut u);
        u
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let w = self.wrench.as_ref().and_then(|w| w.next_breakpoint(t));
        match (w, self.actuators.next_breakpoint(t)) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn inputs(&self, t: f64, _x: &StateVector) -> Inputs {
        let w = self.wrench_at(t);
        let mut u = match self.frame {
            WrenchFrame::Body => Inputs {
                wrench_b: w,
                ..Inputs::default()
            },
            WrenchFrame::Ned => Inputs {
                wrench_n: w,
                ..Inputs::default()
            },
        };
        self.actuators.apply(t, &mut u);
        u
    }

    fn extra_columns(&self) -> Vec<String> {
        if self.wrench.is_none() {
            return Vec::new();
        }
        let names = match self.frame {
            WrenchFrame::Body => crate::output::schema::WRENCH_BODY_COLUMNS,
            WrenchFrame::Ned => crate::output::schema::WRENCH_NED_COLUMNS,
        };
        names.iter().map(|s| s.to_string()).collect()
    }

    fn extras(&self, t: f64, _x: &StateVector, _inputs: &Inputs, out: &mut [f64]) {
        if self.wrench.is_some() {
            out.copy_from_slice(self.wrench_at(t).as_slice());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_linear_interpolates_and_holds() {
        let f = PiecewiseLinear::new(vec![1.0, 3.0, 4.0], vec![0.0, 10.0, 10.0]);
        assert_eq!(f.at(0.0), 0.0);
        assert_eq!(f.at(1.0), 0.0);
        assert_eq!(f.at(2.0), 5.0);
        assert_eq!(f.at(3.5), 10.0);
        assert_eq!(f.at(9.0), 10.0);
        let c = PiecewiseLinear::new(vec![0.0], vec![7.0]);
        assert_eq!(c.at(-1.0), 7.0);
        assert_eq!(c.at(1.0), 7.0);
    }
}
