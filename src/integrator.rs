//! Explicit Runge-Kutta integrators defined by their Butcher tableau, held as data.
//!
//! ```text
//! k_i = f(t + c_i h, x + h Σ_{j<i} a_ij k_j),   x_{n+1} = x_n + h Σ_i b_i k_i
//! ```
//! The methods shipped are explicit Euler (order 1), Heun (2), Bogacki-Shampine 3 (3; the
//! third-order solution of Bogacki & Shampine 1989, which is Simulink's fixed-step "ode3") and
//! the classic Runge-Kutta 4 (4, the default). Each step makes exactly `stages` calls of the
//! derivative and allocates nothing: stages live on the stack.
//!
//! [`Dopri5`] is the adaptive method: the Dormand-Prince 5(4) pair with PI step-size control
//! and dense output, stepping an error-controlled step at a time.

use nalgebra::SVector;
use serde::Deserialize;
use std::fmt;

mod dopri5;
pub use dopri5::{AdaptiveError, AdaptiveStats, Dense, Dopri5, ToleranceError, Tolerances};

/// Largest number of stages a tableau may have.
pub const MAX_STAGES: usize = 4;

/// The coefficients of an explicit Runge-Kutta method (strictly lower-triangular `a`).
#[derive(Debug, Clone, PartialEq)]
pub struct ButcherTableau {
    /// Human-readable name.
    pub name: &'static str,
    /// Number of stages s ≤ [`MAX_STAGES`].
    pub stages: usize,
    /// Order of accuracy p of the solution (global error O(h^p)).
    pub order: u32,
    /// Stage coefficients a_ij, used for j < i only.
    pub a: [[f64; MAX_STAGES]; MAX_STAGES],
    /// Solution weights b_i.
    pub b: [f64; MAX_STAGES],
    /// Stage times c_i (as fractions of h).
    pub c: [f64; MAX_STAGES],
}

/// The explicit methods available to scenarios (`integrator = "rk4"` etc.).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Forward Euler, order 1, one stage.
    Euler,
    /// Heun's method (explicit trapezoid), order 2, two stages.
    Heun,
    /// Bogacki-Shampine, order 3, three stages; equals Simulink's fixed-step `ode3`.
    Bs3,
    /// Classic Runge-Kutta, order 4, four stages.
    #[default]
    Rk4,
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::Euler => "euler",
            Method::Heun => "heun",
            Method::Bs3 => "bs3",
            Method::Rk4 => "rk4",
        })
    }
}

impl Method {
    /// All methods, lowest order first.
    pub const ALL: [Method; 4] = [Method::Euler, Method::Heun, Method::Bs3, Method::Rk4];

    /// The Butcher tableau of this method.
    pub fn tableau(self) -> ButcherTableau {
        let z = [0.0; MAX_STAGES];
        match self {
            Method::Euler => ButcherTableau {
                name: "explicit Euler",
                stages: 1,
                order: 1,
                a: [z; MAX_STAGES],
                b: [1.0, 0.0, 0.0, 0.0],
                c: z,
            },
            Method::Heun => ButcherTableau {
                name: "Heun",
                stages: 2,
                order: 2,
                a: [z, [1.0, 0.0, 0.0, 0.0], z, z],
                b: [0.5, 0.5, 0.0, 0.0],
                c: [0.0, 1.0, 0.0, 0.0],
            },
            Method::Bs3 => ButcherTableau {
                name: "Bogacki-Shampine 3",
                stages: 3,
                order: 3,
                a: [z, [0.5, 0.0, 0.0, 0.0], [0.0, 0.75, 0.0, 0.0], z],
                b: [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
                c: [0.0, 0.5, 0.75, 0.0],
            },
            Method::Rk4 => ButcherTableau {
                name: "classic Runge-Kutta 4",
                stages: 4,
                order: 4,
                a: [
                    z,
                    [0.5, 0.0, 0.0, 0.0],
                    [0.0, 0.5, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                ],
                b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
                c: [0.0, 0.5, 0.5, 1.0],
            },
        }
    }
}

impl ButcherTableau {
    /// One step of size `h` from `(t, x)`; `f(t, x)` is the derivative. Calls `f` exactly
    /// `self.stages` times, at times `t + c_i h`.
    #[inline]
    pub fn step<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        mut f: F,
    ) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        self.step_into(t, h, x, |t, x, k| *k = f(t, x))
    }

    /// [`ButcherTableau::step`] with the derivative written in place: `f(t, x, k)` stores
    /// ẋ(t, x) in `k` (the derivative need not be returned and copied: 41 doubles for the
    /// vehicle's state). `k` holds zeros at the step's first call and may hold an earlier
    /// stage's derivative at later ones, so `f` must write every component it does not know to
    /// be zero at every call. Same arithmetic, same calls.
    #[inline]
    pub(crate) fn step_into<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        f: F,
    ) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    {
        self.step_prefix(t, h, x, N, f)
    }

    /// [`ButcherTableau::step_into`] on the first `n` components of the state only, the others
    /// carried over from `x` unchanged: for states whose derivative is known to be zero beyond
    /// `n` (a vehicle's unused actuator and controller slots). The first `n` components are
    /// those of the full step, bit for bit; the full step would add h Σ b_i · 0 to the others,
    /// which changes nothing but the sign of a negative zero. `f` sees the stage state with its
    /// tail equal to `x`'s.
    ///
    /// Each stage state and the result are summed element by element in one pass,
    /// `x + (h a_i0) k_0 + (h a_i1) k_1 + …` left to right: the sums successive nalgebra
    /// `axpy(h a, k, 1)` calls make, over contiguous slices (which the compiler vectorises).
    #[inline]
    pub(crate) fn step_prefix<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        n: usize,
        f: F,
    ) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    {
        // A fresh stage state starts as `x`, so `f` sees `x`'s tail, as documented.
        let mut scratch = ChainScratch {
            k: SVector::zeros(),
            xi: *x,
        };
        let mut out = *x;
        self.step_prefix_into_with(t, h, x, n, f, &mut out, &mut scratch);
        out
    }

    /// [`ButcherTableau::step_prefix`] written into `out`, which must hold `x` on entry (its
    /// tail is carried over as it is: the caller's own vector, so that the result is not copied
    /// on its way out), with the chain path's stage slot and stage state kept by the caller
    /// from step to step, so that a step neither zeroes the one nor copies `x` into the other
    /// (two 328-byte passes for the vehicle's state). The first stage reads
    /// `x` itself; later stages write the first `n` components of `scratch.xi` and leave the
    /// rest as earlier steps left it. So the first `n` components of `f`'s output must depend
    /// on the first `n` of its state alone (true of a vehicle's live slots, and tested there);
    /// then the result is that of `step_prefix`, bit for bit, whatever the scratch held.
    #[inline(always)]
    #[expect(
        clippy::too_many_arguments,
        reason = "the step's own arguments, with the caller's output and working vectors"
    )]
    pub(crate) fn step_prefix_into_with<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        n: usize,
        f: F,
        out: &mut SVector<f64, N>,
        scratch: &mut ChainScratch<N>,
    ) where
        F: FnMut(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    {
        let n = n.min(N);
        if self.is_chain() {
            self.step_chain(t, h, x, n, f, out, scratch);
        } else {
            *out = self.step_general(t, h, x, n, f);
        }
    }

    /// [`ButcherTableau::step_prefix`] for any tableau: one stage slot per stage. Kept out of
    /// line: no shipped method takes it.
    #[inline(never)]
    fn step_general<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        n: usize,
        mut f: F,
    ) -> SVector<f64, N>
    where
        F: FnMut(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    {
        let x0 = &x.as_slice()[..n];
        let mut k = [SVector::<f64, N>::zeros(); MAX_STAGES];
        let mut xi = *x;
        for i in 0..self.stages {
            let (done, rest) = k.split_at_mut(i);
            if i > 0 {
                let mut terms = [(0.0, &[][..]); MAX_STAGES];
                let mut len = 0;
                for (j, kj) in done.iter().enumerate() {
                    let a = self.a[i][j];
                    if a != 0.0 {
                        terms[len] = (h * a, &kj.as_slice()[..n]);
                        len += 1;
                    }
                }
                combine(&mut xi.as_mut_slice()[..n], x0, &terms[..len]);
            }
            f(t + self.c[i] * h, &xi, &mut rest[0]);
        }
        let mut out = *x;
        let mut terms = [(0.0, &[][..]); MAX_STAGES];
        for (i, ki) in k.iter().enumerate().take(self.stages) {
            terms[i] = (h * self.b[i], &ki.as_slice()[..n]);
        }
        combine(&mut out.as_mut_slice()[..n], x0, &terms[..self.stages]);
        out
    }

    /// Whether each stage uses the one before it only (a_ij = 0 for j < i - 1), with at least
    /// one stage: true of every shipped method.
    #[inline]
    fn is_chain(&self) -> bool {
        self.stages > 0
            && (0..self.stages).all(|i| (0..i.saturating_sub(1)).all(|j| self.a[i][j] == 0.0))
    }

    /// [`ButcherTableau::step_prefix`] for a chain tableau ([`ButcherTableau::is_chain`]), with
    /// one stage slot instead of one per stage: stage i + 1 needs k_i alone, and the solution
    /// is summed as the stages come, `((x + c_0 k_0) + c_1 k_1) + …` with c_i = h b_i, the
    /// order of the one-pass sum. Bit for bit the general path's result.
    #[inline(always)]
    #[expect(
        clippy::too_many_arguments,
        reason = "the step's own arguments, with the caller's output and working vectors"
    )]
    fn step_chain<const N: usize, F>(
        &self,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        n: usize,
        mut f: F,
        out: &mut SVector<f64, N>,
        scratch: &mut ChainScratch<N>,
    ) where
        F: FnMut(f64, &SVector<f64, N>, &mut SVector<f64, N>),
    {
        let x0 = &x.as_slice()[..n];
        let ChainScratch { k, xi } = scratch;
        f(t, x, k);
        for i in 1..self.stages {
            // One pass over k_{i-1}: into the solution sum, and into stage i's state. A zero
            // coefficient is left out of the stage, as in the general path (0 · k is not 0
            // for an infinite k, and -0 + 0 is +0).
            let (c, a) = (h * self.b[i - 1], self.a[i][i - 1]);
            let (acc, y, kp) = (
                &mut out.as_mut_slice()[..n],
                &mut xi.as_mut_slice()[..n],
                &k.as_slice()[..n],
            );
            if a != 0.0 {
                let ha = h * a;
                for m in 0..n {
                    acc[m] += c * kp[m];
                    y[m] = x0[m] + ha * kp[m];
                }
            } else {
                y.copy_from_slice(x0);
                for m in 0..n {
                    acc[m] += c * kp[m];
                }
            }
            f(t + self.c[i] * h, xi, k);
        }
        let c = h * self.b[self.stages - 1];
        let (acc, k) = (&mut out.as_mut_slice()[..n], &k.as_slice()[..n]);
        for m in 0..n {
            acc[m] += c * k[m];
        }
    }

    /// Checks the consistency conditions Σ b_i = 1 and c_i = Σ_j a_ij (row-sum condition).
    pub fn is_consistent(&self) -> bool {
        let sb: f64 = self.b[..self.stages].iter().sum();
        let rows = (0..self.stages)
            .all(|i| (self.a[i][..i].iter().sum::<f64>() - self.c[i]).abs() < 1e-15);
        (sb - 1.0).abs() < 1e-15 && rows
    }
}

/// The chain path's working vectors, kept from step to step by
/// [`ButcherTableau::step_prefix_into_with`]'s caller.
#[derive(Debug, Clone)]
pub(crate) struct ChainScratch<const N: usize> {
    /// The stage slot: k_{i-1}, then k_i.
    pub(crate) k: SVector<f64, N>,
    /// The stage state x + h a_{i,i-1} k_{i-1} (its first n components; the rest is stale).
    pub(crate) xi: SVector<f64, N>,
}

impl<const N: usize> ChainScratch<N> {
    /// Zeros in both.
    pub(crate) fn zeros() -> Self {
        Self {
            k: SVector::zeros(),
            xi: SVector::zeros(),
        }
    }
}

/// y = x + c₀ k₀ + c₁ k₁ + …, summed left to right for each element (the order of successive
/// `axpy` calls), one pass over the elements for up to [`MAX_STAGES`] terms.
#[inline(always)]
fn combine(y: &mut [f64], x: &[f64], terms: &[(f64, &[f64])]) {
    let n = y.len();
    let (x, y) = (&x[..n], &mut y[..n]);
    match *terms {
        [] => y.copy_from_slice(x),
        [(c0, k0)] => {
            let k0 = &k0[..n];
            for m in 0..n {
                y[m] = x[m] + c0 * k0[m];
            }
        }
        [(c0, k0), (c1, k1)] => {
            let (k0, k1) = (&k0[..n], &k1[..n]);
            for m in 0..n {
                y[m] = x[m] + c0 * k0[m] + c1 * k1[m];
            }
        }
        [(c0, k0), (c1, k1), (c2, k2)] => {
            let (k0, k1, k2) = (&k0[..n], &k1[..n], &k2[..n]);
            for m in 0..n {
                y[m] = x[m] + c0 * k0[m] + c1 * k1[m] + c2 * k2[m];
            }
        }
        [(c0, k0), (c1, k1), (c2, k2), (c3, k3), ..] => {
            let (k0, k1, k2, k3) = (&k0[..n], &k1[..n], &k2[..n], &k3[..n]);
            for m in 0..n {
                y[m] = x[m] + c0 * k0[m] + c1 * k1[m] + c2 * k2[m] + c3 * k3[m];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};
    use proptest::prelude::*;

    #[test]
    fn tableaux_are_consistent() {
        for m in Method::ALL {
            assert!(m.tableau().is_consistent(), "{m}");
        }
    }

    #[test]
    fn derivative_calls_per_step_equal_stages() {
        for (m, calls) in Method::ALL.into_iter().zip([1, 2, 3, 4]) {
            let mut n = 0;
            let x = Vector2::new(1.0, 0.0);
            m.tableau().step(0.0, 0.1, &x, |_, x| {
                n += 1;
                Vector2::new(x[1], -x[0])
            });
            assert_eq!(n, calls, "{m}");
        }
    }

    /// A nonlinear, coupled test system (a damped pendulum with a driven third state), in the
    /// in-place form; it writes every component, as `step_into` requires.
    fn pendulum(t: f64, x: &Vector3<f64>, k: &mut Vector3<f64>) {
        k[0] = x[1];
        k[1] = -x[0].sin() - 0.3 * x[1] * x[1].abs();
        k[2] = (t * x[0]).cos() - x[2];
    }

    #[test]
    fn every_shipped_method_is_a_chain() {
        for m in Method::ALL {
            assert!(m.tableau().is_chain(), "{m}");
        }
        // Kutta's third-order method uses k_0 in its last stage: not a chain.
        let mut kutta3 = Method::Bs3.tableau();
        kutta3.a[2][..2].copy_from_slice(&[-1.0, 2.0]);
        assert!(!kutta3.is_chain());
    }

    #[test]
    fn a_tableau_without_stages_leaves_the_state_as_it_is() {
        // The fields are public, so a caller can build s = 0: x + h Σ over no stages is x,
        // with no call of f (the chain path, which reads the last stage, must not take it).
        let empty = ButcherTableau {
            name: "none",
            stages: 0,
            ..Method::Euler.tableau()
        };
        assert!(!empty.is_chain());
        let x = Vector2::new(1.0, -2.0);
        let mut calls = 0;
        let next = empty.step(0.0, 0.1, &x, |_, x| {
            calls += 1;
            *x
        });
        assert_eq!((next, calls), (x, 0));
    }

    proptest! {
        #[test]
        fn the_chain_step_is_the_general_step_to_the_bit(
            x in prop::array::uniform3(-3.0f64..3.0),
            t in -10.0f64..10.0,
            h in 1e-4f64..0.5,
            n in 0usize..4,
            a in prop::array::uniform3(-2.0f64..2.0),
            zero_a in any::<bool>(),
        ) {
            // The one-slot path must give what one slot per stage gives, for each shipped
            // method, for random chain coefficients (a zero subdiagonal entry too) and for a
            // prefix of the state.
            let x = Vector3::from(x);
            let mut random = Method::Rk4.tableau();
            for (i, ai) in a.iter().enumerate() {
                random.a[i + 1][i] = if zero_a && i == 1 { 0.0 } else { *ai };
            }
            for tab in Method::ALL.map(Method::tableau).into_iter().chain([random]) {
                let chain = tab.step_prefix(t, h, &x, n.min(3), pendulum);
                let general = tab.step_general(t, h, &x, n.min(3), pendulum);
                prop_assert_eq!(chain.map(f64::to_bits), general.map(f64::to_bits), "{}", tab.name);
            }
        }

        #[test]
        fn a_kept_scratch_changes_nothing_for_a_system_closed_on_the_prefix(
            x in prop::array::uniform3(-3.0f64..3.0),
            junk in prop::array::uniform6(-1e3f64..1e3),
            t in -10.0f64..10.0,
            h in 1e-4f64..0.5,
            n in 0usize..4,
        ) {
            // With each component's derivative depending on the components before it only,
            // a stage slot and a stage state left over from other steps (here random values,
            // and NaN in the stage state's tail) must not change the step's prefix: the
            // contract of step_prefix_into_with, as a Stepper keeps its scratch.
            let closed = |t: f64, x: &Vector3<f64>, k: &mut Vector3<f64>| {
                k[0] = -x[0].sin();
                k[1] = x[0] * x[1] - 0.5 * x[1];
                k[2] = (t * x[2]).cos() + x[1] * x[2];
            };
            let x = Vector3::from(x);
            let n = n.min(3);
            for tab in Method::ALL.map(Method::tableau) {
                let fresh = tab.step_prefix(t, h, &x, n, closed);
                let mut scratch = ChainScratch {
                    k: Vector3::new(junk[0], junk[1], junk[2]),
                    xi: Vector3::from_fn(|i, _| if i < n { junk[3 + i] } else { f64::NAN }),
                };
                for _ in 0..2 {
                    let mut kept = x;
                    tab.step_prefix_into_with(t, h, &x, n, closed, &mut kept, &mut scratch);
                    prop_assert_eq!(kept.map(f64::to_bits), fresh.map(f64::to_bits), "{}", tab.name);
                }
            }
        }
    }

    #[test]
    fn a_tableau_that_is_not_a_chain_keeps_its_order() {
        // Kutta's third-order method (a_20 = -1, a_21 = 2) goes through the general path:
        // halving h must divide its error on the pendulum by about 2³.
        let kutta3 = ButcherTableau {
            name: "Kutta 3",
            stages: 3,
            order: 3,
            a: [
                [0.0; MAX_STAGES],
                [0.5, 0.0, 0.0, 0.0],
                [-1.0, 2.0, 0.0, 0.0],
                [0.0; MAX_STAGES],
            ],
            b: [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
            c: [0.0, 0.5, 1.0, 0.0],
        };
        assert!(kutta3.is_consistent());
        let run = |tab: &ButcherTableau, steps: usize| {
            let h = 2.0 / steps as f64;
            let mut x = Vector3::new(1.0, 0.0, 0.5);
            for i in 0..steps {
                x = tab.step_into(i as f64 * h, h, &x, pendulum);
            }
            x
        };
        let fine = run(&Method::Rk4.tableau(), 4096);
        let e1 = (run(&kutta3, 64) - fine).norm();
        let e2 = (run(&kutta3, 128) - fine).norm();
        let ratio = e1 / e2;
        assert!(
            (6.5..9.5).contains(&ratio),
            "error ratio {ratio} (e1 {e1}, e2 {e2})"
        );
    }

    #[test]
    fn stage_times_follow_c() {
        let mut times = Vec::new();
        Method::Bs3
            .tableau()
            .step(1.0, 0.01, &Vector2::new(0.0, 0.0), |t, x| {
                times.push(t);
                *x
            });
        // Simulink ode3 evaluates at t, t + h/2, t + 3h/4.
        assert_eq!(times, vec![1.0, 1.005, 1.0075]);
    }
}
