//! The modes of a linearisation (`linear.rs`): the eigenvalues of A, each named by the motion
//! that dominates its eigenvector, with its damping ratio, period or time constant, and the
//! largest step an explicit Runge-Kutta method takes on it stably.
//!
//! For an eigenvalue λ = σ + iω: natural frequency ω_n = |λ|, damping ratio ζ = −σ/|λ|, period
//! 2π/|ω| (oscillatory modes), time constant −1/σ (real ones). An explicit method with tableau
//! (A, b) multiplies the mode by its stability polynomial R(z) = 1 + Σ_{j=1..s} bᵀA^{j−1}𝟙 z^j
//! per step, z = hλ (Hairer & Wanner, *Solving ODEs II*, 2nd ed., 1996, sect. IV.2); the step
//! is stable while |R(hλ)| ≤ 1. RK4 on a real λ < 0: h ≤ 2.785/|λ|.

use super::linear::{Linearization, RIGID_STATES, linearize};
use super::trim::{Cruise, Hover, Thrust, Trim, cruise, hover};
use crate::integrator::ButcherTableau;
use crate::vehicle::{Inputs, State, Vehicle};
use nalgebra::{Complex, DMatrix, DVector, Vector3};

/// An eigenvalue of A and what it means.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// λ, 1/s (one of a complex pair: the one with ω > 0).
    pub eigenvalue: Complex<f64>,
    /// The motion that dominates its eigenvector: `surge`, `sway-yaw`, `heave-pitch`, `roll`,
    /// `actuator` (an actuator lag), or `neutral` (|λ| < [`NEUTRAL`]: a position, the
    /// heading).
    pub motion: &'static str,
    /// Whether it is one of a complex pair.
    pub oscillatory: bool,
    /// ζ = −σ/|λ| (None for λ = 0).
    pub damping_ratio: Option<f64>,
    /// 2π/ω, s, for an oscillatory mode.
    pub period_s: Option<f64>,
    /// −1/σ, s, for a real mode with σ ≠ 0 (negative when it grows).
    pub time_constant_s: Option<f64>,
    /// The largest step the method takes on it stably, s (None: no step is, σ ≥ 0).
    pub largest_stable_step_s: Option<f64>,
}

/// Below this |λ|, 1/s, a mode is neutral (a position, the heading): central differences
/// leave such eigenvalues near 1e-9.
pub const NEUTRAL: f64 = 1e-7;

/// The coefficients of the stability polynomial R(z) = Σ_j c_j z^j of an explicit tableau,
/// c_0 = 1, c_j = bᵀA^{j−1}𝟙.
pub fn stability_polynomial(t: &ButcherTableau) -> Vec<f64> {
    let s = t.stages;
    let mut coeffs = vec![1.0];
    // v = A^{j−1}𝟙, starting from 𝟙.
    let mut v = vec![1.0; s];
    for _ in 0..s {
        coeffs.push((0..s).map(|i| t.b[i] * v[i]).sum());
        v = (0..s)
            .map(|i| (0..i).map(|j| t.a[i][j] * v[j]).sum())
            .collect();
    }
    coeffs
}

/// |R(z)| for the polynomial's coefficients.
fn amplification(coeffs: &[f64], z: Complex<f64>) -> f64 {
    coeffs
        .iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, &c| acc * z + c)
        .norm()
}

/// The largest h with |R(hλ)| ≤ 1 on [0, h] along the ray, s; None when σ ≥ 0 (the mode does
/// not decay, and no step size makes the method's map contract it) or λ = 0.
pub fn largest_stable_step(coeffs: &[f64], lambda: Complex<f64>) -> Option<f64> {
    if lambda.re >= 0.0 || lambda.norm() < NEUTRAL {
        return None;
    }
    // Every explicit method's stability region lies in |z| < 2s (s its stages, hence
    // deg R); scan from 0 in 1e-3 steps of that radius and bisect the first crossing.
    let radius = 2.0 * (coeffs.len() - 1).max(1) as f64 / lambda.norm();
    let n = 4000;
    let unstable = |h: f64| amplification(coeffs, lambda * h) > 1.0 + 1e-12;
    let mut prev = 0.0;
    for k in 1..=n {
        let h = radius * k as f64 / n as f64;
        if unstable(h) {
            let (mut lo, mut hi) = (prev, h);
            while hi - lo > 1e-12 * hi {
                let mid = 0.5 * (lo + hi);
                if unstable(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(lo);
        }
        prev = h;
    }
    Some(radius)
}

/// The motion named by the largest share of an eigenvector's squared magnitude, by groups of
/// y's states (`linear.rs`): surge (u, x), sway-yaw (v, r, ψ, y), heave-pitch (w, q, θ, z),
/// roll (p, φ), actuator (the lags).
fn motion(v: &DVector<Complex<f64>>) -> &'static str {
    const GROUPS: [(&str, &[usize]); 4] = [
        ("surge", &[0, 9]),
        ("sway-yaw", &[1, 5, 8, 10]),
        ("heave-pitch", &[2, 4, 7, 11]),
        ("roll", &[3, 6]),
    ];
    let share = |idx: &[usize]| idx.iter().map(|&i| v[i].norm_sqr()).sum::<f64>();
    let lags: f64 = (RIGID_STATES..v.len()).map(|i| v[i].norm_sqr()).sum();
    let (mut best, mut best_share) = ("actuator", lags);
    for (name, idx) in GROUPS {
        let s = share(idx);
        if s > best_share {
            (best, best_share) = (name, s);
        }
    }
    best
}

/// An eigenvector of A for λ, by two steps of inverse iteration with the shift
/// λ (1 + 1e-10) + 1e-12 (so that A − shift·I is not singular to rounding).
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda * (1.0 + 1e-10) + Complex::new(1e-12, 1e-12);
    let m = a.map(|x| Complex::new(x, 0.0)) - DMatrix::<Complex<f64>>::identity(n, n) * shift;
    let lu = m.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.3));
    for _ in 0..3 {
        // A singular shifted matrix (λ exactly at the shift) keeps the last vector.
        let Some(w) = lu.solve(&v) else { break };
        let nrm = w.norm();
        if !(nrm.is_finite() && nrm > 0.0) {
            break;
        }
        v = w.unscale(nrm);
    }
    v
}

/// The modes of A, fastest (largest |λ|) first; complex pairs once. `tableau` gives the
/// method whose largest stable step each mode reports.
pub fn modes(lin: &Linearization, tableau: &ButcherTableau) -> Vec<Mode> {
    let coeffs = stability_polynomial(tableau);
    let eig = lin.a.complex_eigenvalues();
    let mut out: Vec<Mode> = Vec::new();
    for &lambda in eig.iter() {
        if lambda.im < 0.0 {
            continue;
        }
        let oscillatory = lambda.im > NEUTRAL;
        let mag = lambda.norm();
        let neutral = mag < NEUTRAL;
        out.push(Mode {
            eigenvalue: lambda,
            motion: if neutral {
                "neutral"
            } else {
                motion(&eigenvector(&lin.a, lambda))
            },
            oscillatory,
            damping_ratio: (!neutral).then(|| -lambda.re / mag),
            period_s: oscillatory.then(|| 2.0 * std::f64::consts::PI / lambda.im),
            time_constant_s: (!oscillatory && !neutral).then(|| -1.0 / lambda.re),
            largest_stable_step_s: largest_stable_step(&coeffs, lambda),
        });
    }
    out.sort_by(|a, b| b.eigenvalue.norm().total_cmp(&a.eigenvalue.norm()));
    out
}

/// The largest step stable on every decaying mode, and the mode that sets it.
pub fn step_limit(modes: &[Mode]) -> Option<(f64, &Mode)> {
    modes
        .iter()
        .filter_map(|m| m.largest_stable_step_s.map(|h| (h, m)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// A vehicle's largest stable step and where it was found.
#[derive(Debug, Clone)]
pub struct StepLimit {
    /// The step, s.
    pub step_s: f64,
    /// The mode that sets it.
    pub mode: Mode,
    /// The state it was found about: `cruise at full thrust`, `at rest under water`, `hover`.
    pub at: &'static str,
}

/// The largest step `tableau` takes stably on `vehicle`, over the states where it is stiffest:
/// the straight cruise at 5 m depth with every thruster at its full command (the fastest, where
/// the speed-dependent damping is largest; at rest under water when there is no such trim), and
/// the hover when the vehicle has rotors. None when no state has a decaying mode.
pub fn vehicle_step_limit(vehicle: &Vehicle, tableau: &ButcherTableau) -> Option<StepLimit> {
    let position_m = Vector3::new(0.0, 0.0, 5.0);
    let mut full = Inputs::default();
    for (k, th) in vehicle.thrusters().iter().enumerate() {
        full.thrusters_v[k] = th.max_command_v();
    }
    let target = Cruise::straight_level(position_m, Thrust::Given);
    let mut points: Vec<(&'static str, Trim)> = Vec::new();
    match cruise(vehicle, &target, &full) {
        Ok(t) => points.push(("cruise at full thrust", t)),
        Err(_) => points.push((
            "at rest under water",
            Trim {
                state: State::at_rest(position_m, Default::default()).to_vector(),
                inputs: Inputs::default(),
                controls: Vec::new(),
                residual: f64::NAN,
                iterations: 0,
            },
        )),
    }
    if !vehicle.rotors().is_empty()
        && let Ok(t) = hover(
            vehicle,
            &Hover {
                position_m: -position_m,
                heading_rad: 0.0,
            },
        )
    {
        points.push(("hover", t));
    }
    points
        .iter()
        .filter_map(|(at, t)| {
            let ms = modes(&linearize(vehicle, t), tableau);
            step_limit(&ms).map(|(h, m)| StepLimit {
                step_s: h,
                mode: m.clone(),
                at,
            })
        })
        .min_by(|a, b| a.step_s.total_cmp(&b.step_s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Method;

    #[test]
    fn the_stability_polynomials_are_the_truncated_exponentials_of_the_methods() {
        // An explicit s-stage method of order p = s (s ≤ 4) has R(z) = Σ_{j≤s} z^j / j!.
        for (m, n) in [(Method::Euler, 1), (Method::Heun, 2), (Method::Rk4, 4)] {
            let c = stability_polynomial(&m.tableau());
            let mut f = 1.0;
            for (j, cj) in c.iter().enumerate().take(n + 1) {
                if j > 0 {
                    f *= j as f64;
                }
                assert!((cj - 1.0 / f).abs() < 1e-15, "{m:?} c{j} = {cj}");
            }
            assert!(
                c[n + 1..].iter().all(|&cj| cj.abs() < 1e-15),
                "{m:?}: {c:?}"
            );
        }
    }

    #[test]
    fn the_largest_stable_steps_are_the_textbook_intervals() {
        // Real axis: Euler 2, Heun 2, RK4 2.785293563 (Hairer & Wanner II, Fig. IV.2.1);
        // RK4 on the imaginary axis: 2√2.
        let step = |m: Method, l: Complex<f64>| {
            largest_stable_step(&stability_polynomial(&m.tableau()), l).unwrap()
        };
        let real = Complex::new(-1.0, 0.0);
        assert!((step(Method::Euler, real) - 2.0).abs() < 1e-9);
        assert!((step(Method::Heun, real) - 2.0).abs() < 1e-9);
        assert!((step(Method::Rk4, real * 10.0) - 0.2785293563).abs() < 1e-9);
        let almost_imaginary = Complex::new(-1e-9, 1.0);
        assert!((step(Method::Rk4, almost_imaginary) - 8f64.sqrt()).abs() < 1e-6);
        assert_eq!(
            largest_stable_step(&[1.0, 1.0], Complex::new(0.1, 0.0)),
            None
        );
    }
}
