//! Dormand-Prince 5(4): an adaptive explicit Runge-Kutta pair with PI step-size control and a
//! continuous extension of order 4 (dense output).
//!
//! ```text
//! k_1 = f(t, x),  k_i = f(t + c_i h, x + h Σ_{j<i} a_ij k_j)   i = 2..7
//! x_{n+1} = x + h Σ b_i k_i           order 5 (b_i = a_7i: k_7 = f(t + h, x_{n+1}), FSAL)
//! x̂_{n+1} = x + h Σ b̂_i k_i           order 4, embedded
//! err = max_i |x_{n+1,i} - x̂_{n+1,i}| / (atol + rtol max(|x_i|, |x_{n+1,i}|))
//! ```
//!
//! A step is accepted when err ≤ 1; the next step is h (safety · err^-α · err_prev^β),
//! α = 1/5 − 0.75 β, β = 0.04, the factor held within [1/5, 10] (a PI controller: Gustafsson
//! 1991; Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! 1993, sect. II.4), and not above 1 right after a rejection. A rejected step is retried with
//! h max(1/5, safety · err^-1/5).
//!
//! The error is measured in the max norm over the components, as MATLAB's `ode45` does, not in
//! the root mean square of Hairer's DOPRI5 code: a vehicle's state vector is padded with unused
//! actuator and controller slots, and a mean over them would dilute the error of the rest.
//!
//! Coefficients: Dormand & Prince, "A family of embedded Runge-Kutta formulae", J. Comput.
//! Appl. Math. 6 (1980) 19-26, table 2 (the method's name in Hairer et al., table II.5.2).
//! Dense output: Hairer et al., sect. II.6, the quartic of Shampine (1986) for this pair,
//!
//! ```text
//! u(t + θh) = r_1 + θ (r_2 + (1 − θ)(r_3 + θ (r_4 + (1 − θ) r_5)))
//! r_1 = x,  r_2 = x_{n+1} − x,  r_3 = h k_1 − r_2,  r_4 = r_2 − h k_7 − r_3,  r_5 = h Σ d_i k_i
//! ```
//!
//! which matches x and k_1 at θ = 0 and x_{n+1} and k_7 at θ = 1.

use nalgebra::SVector;

/// Stage times c_i.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage coefficients a_ij (j < i), row i for stage i + 1; row 7 is the fifth-order weights.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Fifth-order weights b_i: the last stage's row of [`A`], with b_7 = 0 (first same as last:
/// the last stage is evaluated at the fifth-order solution).
const B: [f64; 7] = [A[6][0], A[6][1], A[6][2], A[6][3], A[6][4], A[6][5], 0.0];

/// Fourth-order (embedded) weights b̂_i.
const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Dense-output weights d_i of r_5 (Hairer et al., sect. II.6).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The controller's safety factor, bounds on the step-size ratio and PI exponent β
/// (Hairer et al., sect. II.4, with the values of their code).
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;

/// Relative and absolute error tolerances of [`Dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance, dimensionless (0, 0.1].
    pub rtol: f64,
    /// Absolute tolerance, in the state's units, > 0.
    pub atol: f64,
}

impl Tolerances {
    /// Checked tolerances: `rtol` in [1e-14, 0.1] (below it rounding dominates the error
    /// estimate; above it the error estimate means nothing), `atol` finite and > 0.
    pub fn new(rtol: f64, atol: f64) -> Result<Self, ToleranceError> {
        if !(1e-14..=0.1).contains(&rtol) {
            return Err(ToleranceError {
                name: "rtol",
                constraint: "in [1e-14, 0.1]",
                value: rtol,
            });
        }
        if atol.is_nan() || atol <= 0.0 || atol.is_infinite() {
            return Err(ToleranceError {
                name: "atol",
                constraint: "finite and > 0",
                value: atol,
            });
        }
        Ok(Self { rtol, atol })
    }
}

/// A tolerance or step bound outside its range ([`Tolerances::new`], [`Dopri5::new`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} must be {constraint}, got {value}")]
pub struct ToleranceError {
    /// `rtol`, `atol` or `h_max`.
    pub name: &'static str,
    /// The range it must be in.
    pub constraint: &'static str,
    /// The value given.
    pub value: f64,
}

/// Why an adaptive integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AdaptiveError {
    /// A tolerance or step bound outside its range.
    #[error(transparent)]
    Tolerance(#[from] ToleranceError),
    /// The step the error estimate asks for fell below the resolution of the time: the
    /// solution is singular, or it diverged (a non-finite derivative rejects every step).
    #[error("the step size fell to {h_s:e} s at t = {t_s} s: the solution diverged or is singular")]
    StepSizeUnderflow {
        /// Time reached, s.
        t_s: f64,
        /// The step size that was refused, s.
        h_s: f64,
    },
    /// The derivative is not finite at the initial state, or where [`Dopri5::restart`] starts.
    #[error("the derivative is not finite where the solver starts, at t = {t_s} s")]
    NonFiniteStart {
        /// Initial time, s.
        t_s: f64,
    },
}

/// Counts of an adaptive integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AdaptiveStats {
    /// Steps accepted.
    pub accepted: u64,
    /// Steps rejected and retried with a smaller step.
    pub rejected: u64,
    /// Calls of the derivative: 2 to start (k_1 and the initial-step estimate), then 6 per
    /// step tried (k_7 of an accepted step is the next step's k_1), and 1 per restart.
    pub evaluations: u64,
}

/// The continuous extension of one accepted step, from t₀ to t₀ + h: order 4, and equal to the
/// step's end points and their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Dense<const N: usize> {
    t0: f64,
    h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Dense<N> {
    /// Start of the step, s.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the step, s.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolated state at `t` (meant for t in [t₀, t₁]; outside it extrapolates).
    pub fn at(&self, t: f64) -> SVector<f64, N> {
        let theta = (t - self.t0) / self.h;
        let eta = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * eta) * theta) * eta) * theta
    }
}

/// The solver's state between steps: time, state, its derivative (first stage of the next
/// step), the step size to try next and the controller's memory.
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    tol: Tolerances,
    t: f64,
    x: SVector<f64, N>,
    k1: SVector<f64, N>,
    h: f64,
    h_max: f64,
    err_prev: f64,
    stats: AdaptiveStats,
}

impl<const N: usize> Dopri5<N> {
    /// A solver at (t₀, x₀) for ẋ = f(t, x), with its first step chosen by the estimate of
    /// Hairer et al. (sect. II.4, "Starting step size"): the step over which an explicit Euler
    /// step would change x by 1 % of its tolerance-scaled size, limited by a fifth-order
    /// estimate from a second derivative call, and by `h_max` (s, > 0; infinite for no bound).
    pub fn new<F>(
        t0: f64,
        x0: SVector<f64, N>,
        tol: Tolerances,
        h_max: f64,
        mut f: F,
    ) -> Result<Self, AdaptiveError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        if h_max.is_nan() || h_max <= 0.0 {
            return Err(ToleranceError {
                name: "h_max",
                constraint: "> 0",
                value: h_max,
            }
            .into());
        }
        let k1 = f(t0, &x0);
        if !k1.iter().all(|k| k.is_finite()) {
            return Err(AdaptiveError::NonFiniteStart { t_s: t0 });
        }
        let scale = x0.map(|xi| tol.atol + tol.rtol * xi.abs());
        let norm = |v: &SVector<f64, N>| v.component_div(&scale).amax();
        let (d0, d1) = (norm(&x0), norm(&k1));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(h_max);
        let k2 = f(t0 + h0, &(x0 + k1 * h0));
        let d2 = norm(&(k2 - k1)) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        let h = (100.0 * h0).min(h1).min(h_max);
        Ok(Self {
            tol,
            t: t0,
            x: x0,
            k1,
            h: if h.is_finite() { h } else { h0 },
            h_max,
            err_prev: 1e-4,
            stats: AdaptiveStats {
                evaluations: 2,
                ..AdaptiveStats::default()
            },
        })
    }

    /// Starts again from (t, x), where the derivative has a discontinuity (inputs that switch,
    /// a state reset at an event): k₁ is evaluated anew (one call of `f`), and the step size
    /// to try next, the controller's memory and the counts are kept.
    pub fn restart<F>(&mut self, t: f64, x: SVector<f64, N>, mut f: F) -> Result<(), AdaptiveError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let k1 = f(t, &x);
        self.stats.evaluations += 1;
        if !k1.iter().all(|k| k.is_finite()) {
            return Err(AdaptiveError::NonFiniteStart { t_s: t });
        }
        (self.t, self.x, self.k1) = (t, x, k1);
        Ok(())
    }

    /// Applies a projection `p` to the state reached (a quaternion's renormalisation), keeping
    /// k₁: meant for a change of the order of the tolerance, which the next step's error
    /// estimate absorbs (Hairer, Lubich & Wanner, *Geometric Numerical Integration*, 2nd ed.,
    /// 2006, sect. IV.4).
    pub fn project<P: FnOnce(&mut SVector<f64, N>)>(&mut self, p: P) {
        p(&mut self.x);
    }

    /// Time reached, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// State reached.
    pub fn x(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// The step size the next step will try first, s.
    pub fn next_step_s(&self) -> f64 {
        self.h
    }

    /// Accepted and rejected steps and derivative calls so far.
    pub fn stats(&self) -> AdaptiveStats {
        self.stats
    }

    /// One accepted step, ending at `t_end` at the latest (exactly at it when the step reaches
    /// it), retrying smaller steps until the error estimate is within the tolerances. Returns
    /// the step's dense output. `t_end` must lie after [`Dopri5::t`]: at it, there is no step
    /// to take and the answer is [`AdaptiveError::StepSizeUnderflow`].
    pub fn step<F>(&mut self, t_end: f64, mut f: F) -> Result<Dense<N>, AdaptiveError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let mut rejected = false;
        loop {
            let mut h = self.h.min(self.h_max);
            let last = self.t + h >= t_end - 1e-12 * t_end.abs().max(1.0);
            if last {
                h = t_end - self.t;
            }
            if h.is_nan() || h <= 16.0 * f64::EPSILON * self.t.abs().max(1.0) {
                return Err(AdaptiveError::StepSizeUnderflow {
                    t_s: self.t,
                    h_s: h,
                });
            }
            let trial = self.trial(h, &mut f);
            self.stats.evaluations += 6;
            let err = trial.err;
            if err <= 1.0 {
                let factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * err.powf(-ALPHA) * self.err_prev.powf(BETA))
                        .clamp(MIN_FACTOR, MAX_FACTOR)
                };
                let factor = if rejected { factor.min(1.0) } else { factor };
                self.err_prev = err.max(1e-4);
                let r2 = trial.x1 - self.x;
                let r3 = self.k1 * h - r2;
                let r4 = r2 - trial.k7 * h - r3;
                let dense = Dense {
                    t0: self.t,
                    h,
                    r: [self.x, r2, r3, r4, trial.r5],
                };
                self.t = if last { t_end } else { self.t + h };
                self.x = trial.x1;
                self.k1 = trial.k7;
                // The step cut to land on t_end says nothing about the step the error allows.
                self.h = if last { self.h.max(h) } else { h * factor };
                self.stats.accepted += 1;
                return Ok(dense);
            }
            // A non-finite error (a diverging derivative) shrinks the step the most.
            let factor = if err.is_finite() {
                (SAFETY * err.powf(-0.2)).max(MIN_FACTOR)
            } else {
                MIN_FACTOR
            };
            self.h = h * factor;
            self.stats.rejected += 1;
            rejected = true;
        }
    }

    /// Steps until `t_end`, calling `on_step` with each accepted step's dense output.
    pub fn integrate<F, G>(
        &mut self,
        t_end: f64,
        mut f: F,
        mut on_step: G,
    ) -> Result<(), AdaptiveError>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
        G: FnMut(&Dense<N>),
    {
        while self.t < t_end {
            let dense = self.step(t_end, &mut f)?;
            on_step(&dense);
        }
        Ok(())
    }

    /// The six new stages of a step of size `h` from the solver's (t, x, k₁): the fifth-order
    /// solution, its derivative, the error estimate's norm and r_5 of the dense output.
    fn trial<F>(&self, h: f64, f: &mut F) -> Trial<N>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        let mut k = [self.k1; 7];
        let mut x1 = self.x;
        for i in 1..7 {
            let mut xi = self.x;
            for (j, kj) in k.iter().enumerate().take(i) {
                if A[i][j] != 0.0 {
                    xi += kj * (h * A[i][j]);
                }
            }
            k[i] = f(self.t + C[i] * h, &xi);
            if i == 6 {
                // The last stage is evaluated at the fifth-order solution (b_i = a_7i).
                x1 = xi;
            }
        }
        let mut e = SVector::<f64, N>::zeros();
        let mut r5 = SVector::<f64, N>::zeros();
        for (i, ki) in k.iter().enumerate() {
            e += ki * (h * (B[i] - B_HAT[i]));
            if D[i] != 0.0 {
                r5 += ki * (h * D[i]);
            }
        }
        let tol = self.tol;
        // NaN counts as the largest error: f64::max would drop it.
        let err = (0..N)
            .map(|m| e[m].abs() / (tol.atol + tol.rtol * self.x[m].abs().max(x1[m].abs())))
            .fold(
                0.0,
                |a: f64, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
            );
        Trial {
            x1,
            k7: k[6],
            e,
            err,
            r5,
        }
    }
}

/// One tried step ([`Dopri5::trial`]).
struct Trial<const N: usize> {
    /// The fifth-order solution.
    x1: SVector<f64, N>,
    /// f(t + h, x1).
    k7: SVector<f64, N>,
    /// The fifth- less the fourth-order solution (the tests read the fourth-order one).
    #[cfg_attr(not(test), allow(dead_code))]
    e: SVector<f64, N>,
    /// The norm of `e` in the tolerances.
    err: f64,
    /// r_5 of the dense output.
    r5: SVector<f64, N>,
}

#[cfg(test)]
mod tests;
