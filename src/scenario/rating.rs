//! The depth rating: a vehicle's `max_depth_m` watched as an event of every run, located like
//! the manoeuvres' own events, recorded for the summary, and optionally ending the run.
//!
//! [`DepthRating`] wraps a manoeuvre's [`Driver`] and adds the switch function
//! g_d = z − z_max (NED: z is the depth, positive down) to the driver's own. The runners watch
//! one function, so the two are combined: at each step end the functions still negative are
//! armed, and the runner watches g = max of the armed ones. Its sign change from negative to
//! non-negative is the first of theirs; at the located time the one (or both) that reached zero
//! get their event: the driver's [`Driver::on_event`], or the rating's record. The rating fires
//! once: the first time the vehicle passes its rated depth.

use super::runner::{Driver, Flow};
use super::settings::RunSettings;
use crate::vehicle::{IDX_POS, Inputs, StateVector};
use serde_json::{Value, json};

/// What the rating saw in one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatingLog {
    /// The rated depth z_max, m.
    pub max_depth_m: f64,
    /// When the vehicle first passed it, s (located to the runner's event tolerance).
    pub exceeded_at_s: Option<f64>,
    /// Whether the run ended there (`stop_at_max_depth`).
    pub stopped: bool,
}

impl RatingLog {
    /// The summary's `depth_rating` object.
    pub fn to_json(&self) -> Value {
        json!({
            "max_depth_m": self.max_depth_m,
            "exceeded": self.exceeded_at_s.is_some(),
            "exceeded_at_s": self.exceeded_at_s,
            "stopped": self.stopped,
        })
    }
}

/// A driver with the depth rating watched beside its own event.
pub struct DepthRating<'d, D> {
    inner: &'d mut D,
    stop: bool,
    log: RatingLog,
    // Which functions were negative at the last step end: the ones the runner watches.
    inner_armed: bool,
    rating_armed: bool,
}

impl<'d, D: Driver> DepthRating<'d, D> {
    /// Watches depth `max_depth_m` (m, > 0) beside `inner`'s events; with `stop` the run ends
    /// when the vehicle passes it.
    pub fn new(inner: &'d mut D, max_depth_m: f64, stop: bool) -> Self {
        Self {
            inner,
            stop,
            log: RatingLog {
                max_depth_m,
                exceeded_at_s: None,
                stopped: false,
            },
            inner_armed: false,
            rating_armed: false,
        }
    }

    /// What the run saw.
    pub fn log(&self) -> RatingLog {
        self.log
    }

    fn rating(&self, x: &StateVector) -> f64 {
        x[IDX_POS + 2] - self.log.max_depth_m
    }

    /// Arms the functions that are negative in state `x` at time `t`.
    fn arm(&mut self, t: f64, x: &StateVector) {
        self.inner_armed = self.inner.event(t, x).is_some_and(|g| g < 0.0);
        self.rating_armed = self.log.exceeded_at_s.is_none() && self.rating(x) < 0.0;
    }
}

impl<D: Driver> Driver for DepthRating<'_, D> {
    fn plan(&mut self, settings: &RunSettings) {
        self.inner.plan(settings)
    }

    fn initialize(&mut self, t0: f64, x: &mut StateVector) {
        self.inner.initialize(t0, x);
        if self.rating(x) >= 0.0 {
            // Released below its rating: exceeded from the start.
            self.log.exceeded_at_s = Some(t0);
        }
        self.arm(t0, x);
    }

    fn inputs(&self, t: f64, x: &StateVector) -> Inputs {
        self.inner.inputs(t, x)
    }

    fn inputs_before(&self, t: f64, x: &StateVector) -> Inputs {
        self.inner.inputs_before(t, x)
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.inner.next_breakpoint(t)
    }

    fn after_step(&mut self, t: f64, x: &StateVector) -> Flow {
        let flow = self.inner.after_step(t, x);
        self.arm(t, x);
        flow
    }

    fn event(&self, t: f64, x: &StateVector) -> Option<f64> {
        let inner = if self.inner_armed {
            self.inner.event(t, x)
        } else {
            None
        };
        let rating = self.rating_armed.then(|| self.rating(x));
        match (inner, rating) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        }
    }

    fn on_event(&mut self, t: f64, x: &mut StateVector) -> Flow {
        let mut flow = Flow::Continue;
        if self.rating_armed && self.rating(x) >= 0.0 {
            self.log.exceeded_at_s = Some(t);
            if self.stop {
                self.log.stopped = true;
                flow = Flow::Stop;
            }
        }
        if self.inner_armed
            && self.inner.event(t, x).is_some_and(|g| g >= 0.0)
            && self.inner.on_event(t, x) == Flow::Stop
        {
            flow = Flow::Stop;
        }
        self.arm(t, x);
        flow
    }

    fn extra_columns(&self) -> Vec<String> {
        self.inner.extra_columns()
    }

    fn extras(&self, t: f64, x: &StateVector, inputs: &Inputs, out: &mut [f64]) {
        self.inner.extras(t, x, inputs, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::State;
    use nalgebra::Vector3;

    /// A driver that records its plan and has one breakpoint, at 1.5 s.
    #[derive(Default)]
    struct Recorder {
        planned_dt_s: Option<f64>,
    }

    impl Driver for Recorder {
        fn plan(&mut self, settings: &RunSettings) {
            self.planned_dt_s = Some(settings.dt_s());
        }
        fn inputs(&self, _t: f64, _x: &StateVector) -> Inputs {
            Inputs::default()
        }
        fn next_breakpoint(&self, t: f64) -> Option<f64> {
            (t < 1.5).then_some(1.5)
        }
    }

    fn at_depth(z: f64) -> StateVector {
        State::at_rest(Vector3::new(0.0, 0.0, z), Default::default()).to_vector()
    }

    #[test]
    fn the_rating_fires_once_however_often_the_vehicle_passes_it() {
        // Down past 10 m at 1 s, back up to 5 m, down again: the record keeps 1 s, and once
        // fired the rating is watched no more (the runner sees no function to locate).
        let mut inner = Recorder::default();
        let mut r = DepthRating::new(&mut inner, 10.0, false);
        let mut x = at_depth(5.0);
        r.initialize(0.0, &mut x);
        assert_eq!(r.event(0.0, &x), Some(-5.0));
        let mut deep = at_depth(10.0);
        assert_eq!(r.on_event(1.0, &mut deep), Flow::Continue);
        assert_eq!(r.log().exceeded_at_s, Some(1.0));
        r.after_step(2.0, &at_depth(5.0));
        assert_eq!(r.event(2.0, &at_depth(5.0)), None);
        r.after_step(3.0, &at_depth(12.0));
        assert_eq!(r.event(3.0, &at_depth(12.0)), None);
        assert_eq!(r.log().exceeded_at_s, Some(1.0));
    }

    #[test]
    fn the_rating_passes_the_plan_and_the_breakpoints_through() {
        let mut inner = Recorder::default();
        {
            let mut r = DepthRating::new(&mut inner, 10.0, true);
            r.plan(&RunSettings::new(0.02, 1.0).unwrap());
            assert_eq!(r.next_breakpoint(0.0), Some(1.5));
            assert_eq!(r.next_breakpoint(2.0), None);
        }
        assert_eq!(inner.planned_dt_s, Some(0.02));
    }
}
