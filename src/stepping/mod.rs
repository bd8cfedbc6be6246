//! Stepping a vehicle in time: the [`Stepper`], which advances [`Vehicle::derivative`] with an
//! explicit Runge-Kutta tableau ([`crate::integrator`]) and keeps, from step to step, what its
//! inputs alone determine. Its caches (`live.rs`: the state slots a step can change) belong to
//! the solver; the physics they feed is the vehicle's.

mod live;

use crate::integrator::{ButcherTableau, ChainScratch};
use crate::vehicle::{
    IDX_AUX, Inputs, Prepared, STATE_DIM, StateVector, SurfaceScratch, Vehicle,
    normalize_quaternion,
};
use live::Live;

/// Steps one vehicle in time with an explicit Runge-Kutta tableau, keeping from step to step
/// what its inputs alone determine while they stay the same:
/// - the prepared inputs: the clamped commands, each surface's pose with its sin δ and cos δ,
///   the wrench of each thruster without a lag, the part of τ the state does not change;
/// - the state slots the step can change (`live.rs`): an actuator lag settled at its command is
///   carried over, so that underwater with the rotors stopped only the rigid body is stepped;
/// - the integrator's stage slot and stage state, and the surfaces' section flows, so that a
///   step neither zeroes nor copies them;
/// - the control surfaces that take the in-plane evaluation, in two-lane pairs (the first alone
///   when their number is odd; each lane the one-at-a-time operations in their order).
///
/// The runner keeps one per run: scenario inputs change at breakpoints, not at every step, so
/// most steps prepare nothing.
///
/// Results are those of the tableau's step of [`Vehicle::derivative`] followed by the
/// quaternion's renormalisation, bit for bit (where a state is NaN, which NaN may differ: the
/// compiler may order an operation's operands differently in the two, and the operands pick
/// the NaN passed on). Inputs are compared bit for bit with the previous step's, and a surface
/// pose is reused only for a deflection with the same bits. A stepper borrows its vehicle, so
/// it cannot be used with another.
///
/// ```
/// use acutus::integrator::Method;
/// use acutus::stepping::Stepper;
/// use acutus::vehicle::{Inputs, normalize_quaternion};
///
/// let vehicle = acutus::fixtures::buoyant_cylinder();
/// let rk4 = Method::Rk4.tableau();
/// let mut stepper = Stepper::new(&vehicle);
/// let (u, mut x) = (Inputs::default(), acutus::fixtures::cylinder_in_motion());
/// let mut first = rk4.step(0.0, 0.01, &x, |_, xs| vehicle.derivative(xs, &u));
/// normalize_quaternion(&mut first);
/// for k in 0..100 {
///     x = stepper.step(&rk4, k as f64 * 0.01, 0.01, &x, &u);
///     if k == 0 {
///         assert_eq!(x, first);
///     }
/// }
/// // Inputs that change from stage to stage come from a closure of (t, x).
/// let staged = stepper.step_staged(&rk4, 1.0, 0.01, &x, |_, _| u);
/// assert_eq!(staged, stepper.step(&rk4, 1.0, 0.01, &x, &u));
/// ```
#[derive(Debug, Clone)]
pub struct Stepper<'v> {
    vehicle: &'v Vehicle,
    prepared: Prepared,
    // The inputs `prepared` and `live` were made from (None: nothing prepared, or the last
    // step took its inputs stage by stage).
    prepared_from: Option<Inputs>,
    live: Live,
    // The integrator's stage slot and stage state, and the surfaces' section flows, kept
    // from step to step.
    scratch: (ChainScratch<STATE_DIM>, SurfaceScratch),
}

impl<'v> Stepper<'v> {
    /// A stepper for `vehicle`, with nothing prepared yet.
    pub fn new(vehicle: &'v Vehicle) -> Self {
        Self {
            vehicle,
            prepared: Prepared::empty(),
            prepared_from: None,
            live: Live::all(),
            scratch: (ChainScratch::zeros(), SurfaceScratch::default()),
        }
    }

    /// The vehicle it steps.
    pub fn vehicle(&self) -> &'v Vehicle {
        self.vehicle
    }

    /// One step of size `h` from `(t, x)` with `inputs` held over the step (the scenarios'
    /// default), the quaternion renormalised afterwards. The inputs are prepared only if they
    /// differ from the previous step's, and only the state slots whose derivative can be
    /// nonzero are updated: the rigid body, the actuator lags present and not settled at their
    /// commands, the controller slots with a nonzero `control_dot` (the others are carried
    /// over unchanged, where the full update adds zeros).
    #[inline(always)]
    pub fn step(
        &mut self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        inputs: &Inputs,
    ) -> StateVector {
        let v = self.vehicle;
        self.prepare(inputs);
        let live = self.live.at(x);
        let (p, (scratch, flows)) = (&self.prepared, &mut self.scratch);
        let mut next = *x;
        let f = |_, xs: &StateVector, dx: &mut StateVector| {
            v.derivative_prepared(xs, p, live, dx, flows)
        };
        if live == IDX_AUX {
            // The rigid body alone (underwater with the rotors stopped, the usual case): a
            // constant prefix, so that the stage sums compile to straight-line code.
            tableau.step_prefix_into_with(t, h, x, IDX_AUX, f, &mut next, scratch);
        } else {
            tableau.step_prefix_into_with(t, h, x, live, f, &mut next, scratch);
        }
        normalize_quaternion(&mut next);
        next
    }

    /// One step of size `h` from `(t, x)` with `inputs(t_stage, x_stage)` giving the inputs at
    /// each stage, the quaternion renormalised afterwards. Each surface's pose (sin δ, cos δ,
    /// chord, centre of pressure) is kept while its deflection stays the same, from stage to
    /// stage and from step to step.
    #[inline]
    pub fn step_staged<F>(
        &mut self,
        tableau: &ButcherTableau,
        t: f64,
        h: f64,
        x: &StateVector,
        mut inputs: F,
    ) -> StateVector
    where
        F: FnMut(f64, &StateVector) -> Inputs,
    {
        let v = self.vehicle;
        self.prepared_from = None;
        let (p, flows) = (&mut self.prepared, &mut self.scratch.1);
        let mut next = tableau.step_into(t, h, x, |ts, xs, dx| {
            p.update(v, &inputs(ts, xs));
            v.derivative_prepared(xs, p, STATE_DIM, dx, flows);
        });
        normalize_quaternion(&mut next);
        next
    }

    /// The derivative ẋ = f(x, u) of [`Vehicle::derivative`] at `x` with `inputs`, for a solver
    /// that is not a tableau's step ([`crate::integrator::Dopri5`]): the inputs are prepared only
    /// if they differ from the previous call's or step's, as [`Stepper::step`] does, and the
    /// result is [`Vehicle::derivative`]'s, bit for bit.
    #[inline]
    pub fn derivative(&mut self, x: &StateVector, inputs: &Inputs) -> StateVector {
        self.prepare(inputs);
        let mut dx = StateVector::zeros();
        let (p, flows) = (&self.prepared, &mut self.scratch.1);
        self.vehicle
            .derivative_prepared(x, p, STATE_DIM, &mut dx, flows);
        dx
    }

    /// Prepares `inputs` unless the last prepared inputs have the same bits, and finds the
    /// state slots a step with them can change.
    #[inline(always)]
    fn prepare(&mut self, inputs: &Inputs) {
        if !self
            .prepared_from
            .as_ref()
            .is_some_and(|from| same_bits(from, inputs))
        {
            self.prepared.update(self.vehicle, inputs);
            self.live = Live::new(self.vehicle, &self.prepared);
            self.prepared_from = Some(*inputs);
        }
    }

    /// How many control surfaces the last prepared inputs evaluate two at a time in packed
    /// lanes (0 when none do: fewer than two surfaces, one off the in-plane evaluation, or
    /// nothing prepared in water yet).
    pub fn paired_surfaces(&self) -> usize {
        self.prepared.paired_surfaces()
    }
}

/// Whether two inputs are the same bit for bit (so that what was prepared from one is what the
/// other would give: `==` takes 0.0 for −0.0 and never NaN for NaN).
#[inline(always)]
pub(crate) fn same_bits(a: &Inputs, b: &Inputs) -> bool {
    // The differing bits of every pair ORed together, without an early exit: a loop the
    // compiler turns into a few packed XORs and ORs.
    #[inline(always)]
    fn eq(a: &[f64], b: &[f64]) -> bool {
        a.iter()
            .zip(b)
            .fold(0, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
    }
    // Destructured, so that a new field cannot be left out of the comparison.
    let Inputs {
        wrench_b,
        wrench_n,
        surfaces_rad,
        thrusters_v,
        rotors_rad_s,
        medium,
        control_dot,
        frozen,
        rotors_on,
    } = a;
    *medium == b.medium
        && *frozen == b.frozen
        && *rotors_on == b.rotors_on
        && eq(surfaces_rad, &b.surfaces_rad)
        && eq(thrusters_v, &b.thrusters_v)
        && eq(rotors_rad_s, &b.rotors_rad_s)
        && eq(wrench_b.as_slice(), b.wrench_b.as_slice())
        && eq(wrench_n.as_slice(), b.wrench_n.as_slice())
        && eq(control_dot, &b.control_dot)
}

#[cfg(test)]
mod tests;
