//! Nonlinear least squares for the trim (`trim.rs`) and the Jacobians of the linearisation
//! (`linear.rs`): central differences, and Levenberg-Marquardt with Marquardt's scaling.
//!
//! The functions here see vectors of unknowns and residuals, nothing of a vehicle. They
//! allocate (`DVector`, `DMatrix`): they run once per trim, not in the stepping loop.

use nalgebra::{DMatrix, DVector};

/// The relative step of the central differences: h_j = [`REL_STEP`] · max(1, |y_j|). The
/// truncation error is h²/6 · f''' and the rounding error ε |f| / h; 1e-6 balances them at
/// about 1e-12 for derivatives of order one (ε^{1/3} = 6e-6 is the textbook optimum: Nocedal &
/// Wright, *Numerical Optimization*, 2nd ed., 2006, sect. 8.1).
pub const REL_STEP: f64 = 1e-6;

/// The Jacobian ∂f/∂y at `y` by central differences, column j with the step
/// h_j = [`REL_STEP`] · max(1, |y_j|): error O(h²).
pub fn jacobian<F>(f: &mut F, y: &DVector<f64>) -> DMatrix<f64>
where
    F: FnMut(&DVector<f64>) -> DVector<f64>,
{
    jacobian_with_steps(f, y, &y.map(|v| REL_STEP * v.abs().max(1.0)))
}

/// [`jacobian`] with the step of each column given (a step study).
pub fn jacobian_with_steps<F>(f: &mut F, y: &DVector<f64>, h: &DVector<f64>) -> DMatrix<f64>
where
    F: FnMut(&DVector<f64>) -> DVector<f64>,
{
    let mut columns = Vec::with_capacity(y.len());
    for j in 0..y.len() {
        let (mut plus, mut minus) = (y.clone(), y.clone());
        plus[j] += h[j];
        minus[j] -= h[j];
        // The step actually taken, after rounding y ± h.
        let step = plus[j] - minus[j];
        columns.push((f(&plus) - f(&minus)) / step);
    }
    DMatrix::from_columns(&columns)
}

/// A least-squares solution: the unknowns, the residual there, and the iterations taken.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The unknowns found.
    pub y: DVector<f64>,
    /// f(y).
    pub residual: DVector<f64>,
    /// Jacobian evaluations (Gauss-Newton iterations).
    pub iterations: usize,
}

/// When [`levenberg_marquardt`] stops.
#[derive(Debug, Clone, Copy)]
pub struct StopRule {
    /// Stop once max |f_i| is at most this.
    pub residual: f64,
    /// At most this many iterations.
    pub max_iterations: usize,
}

/// Minimises ½ |f(y)|² from `y0` by Levenberg-Marquardt: each iteration solves
/// (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀf (Marquardt's scaling, so that the step does not depend on
/// the units of the unknowns), accepts y + δ when it lowers |f|, and then divides λ by 3; a
/// step that does not lower it is tried again with λ doubled (Madsen, Nielsen & Tingleff,
/// *Methods for Non-Linear Least Squares Problems*, 2nd ed., 2004, sect. 3.2). Near a regular
/// root λ → 0 and the steps are Newton's, converging quadratically. Stops at the rule's
/// residual, at its iteration count, or where no step lowers |f| (a least-squares minimum
/// that is no root, or rounding): the caller reads the residual.
pub fn levenberg_marquardt<F>(mut f: F, y0: DVector<f64>, rule: StopRule) -> Solution
where
    F: FnMut(&DVector<f64>) -> DVector<f64>,
{
    let mut y = y0;
    let mut r = f(&y);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < rule.max_iterations && r.amax() > rule.residual {
        let jac = jacobian(&mut f, &y);
        iterations += 1;
        let jt = jac.transpose();
        let a = &jt * &jac;
        let g = &jt * &r;
        let cost = r.norm_squared();
        let mut improved = false;
        // λ from 1e-3 of its start up to 1e16 of it: 2^64 in doublings.
        for _ in 0..64 {
            let mut damped = a.clone();
            for i in 0..damped.nrows() {
                damped[(i, i)] += lambda * a[(i, i)].max(1e-12);
            }
            let Some(delta) = damped.lu().solve(&(-&g)) else {
                lambda *= 2.0;
                continue;
            };
            let y_new = &y + &delta;
            let r_new = f(&y_new);
            if r_new.iter().all(|v| v.is_finite()) && r_new.norm_squared() < cost {
                (y, r) = (y_new, r_new);
                lambda = (lambda / 3.0).max(1e-15);
                improved = true;
                break;
            }
            lambda *= 2.0;
        }
        if !improved {
            break;
        }
    }
    Solution {
        y,
        residual: r,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn central_differences_are_second_order() {
        // f(y) = (sin y0 · y1², e^{y0}): the error of a column falls by 4 when h halves.
        let mut f =
            |y: &DVector<f64>| DVector::from_vec(vec![y[0].sin() * y[1] * y[1], y[0].exp()]);
        let y = DVector::from_vec(vec![0.7, 1.3]);
        let exact = 0.7f64.cos() * 1.69;
        let mut err = |h: f64| {
            let j = jacobian_with_steps(&mut f, &y, &DVector::from_element(2, h));
            (j[(0, 0)] - exact).abs()
        };
        let (coarse, fine) = (err(1e-2), err(5e-3));
        let ratio = coarse / fine;
        assert!((ratio - 4.0).abs() < 0.01, "{ratio}");
        let j = jacobian(&mut f, &y);
        assert_relative_eq!(j[(1, 0)], 0.7f64.exp(), max_relative = 1e-10);
        assert_relative_eq!(j[(0, 1)], 0.7f64.sin() * 2.6, max_relative = 1e-10);
    }

    #[test]
    fn levenberg_marquardt_finds_the_root_of_rosenbrocks_system() {
        // f = (10 (y1 − y0²), 1 − y0): the root (1, 1) lies along a curved valley, where a
        // plain Newton step from (−1.2, 1) overshoots; Levenberg-Marquardt reaches it.
        let f = |y: &DVector<f64>| DVector::from_vec(vec![10.0 * (y[1] - y[0] * y[0]), 1.0 - y[0]]);
        let rule = StopRule {
            residual: 1e-13,
            max_iterations: 100,
        };
        let s = levenberg_marquardt(f, DVector::from_vec(vec![-1.2, 1.0]), rule);
        assert!(s.residual.amax() <= 1e-13, "{:?}", s.residual);
        assert_relative_eq!(s.y[0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(s.y[1], 1.0, epsilon = 1e-12);
        assert!(s.iterations < 30, "{}", s.iterations);
    }

    #[test]
    fn levenberg_marquardt_stops_at_a_minimum_that_is_no_root() {
        // f = (y − 1, y + 1): the least-squares minimum y = 0 leaves |f| = 1.
        let f = |y: &DVector<f64>| DVector::from_vec(vec![y[0] - 1.0, y[0] + 1.0]);
        let rule = StopRule {
            residual: 1e-13,
            max_iterations: 100,
        };
        let s = levenberg_marquardt(f, DVector::from_vec(vec![3.0]), rule);
        assert!(s.y[0].abs() < 1e-9, "{}", s.y[0]);
        assert_relative_eq!(s.residual.amax(), 1.0, epsilon = 1e-9);
    }
}
