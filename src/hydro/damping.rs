//! Hydrodynamic damping D(ν)ν with linear and quadratic, possibly cross-coupled and
//! sign-asymmetric, coefficients ([`Damping`]), and linear damping that fades with speed
//! ([`SpeedDecayedDamping`]).

use nalgebra::{Matrix6, Vector6};

/// Damping in the form `D_ij(ν) = L_ij + Q_ij |ν_j|`, with separate coefficient sets for
/// ν_j ≥ 0 and ν_j < 0:
///
/// ```text
/// (D(ν)ν)_i = Σ_j (L^±_ij + Q^±_ij |ν_j|) ν_j,   ± = sign of ν_j
/// ```
/// so column j of L and Q is taken from the positive or the negative set by the sign of ν_j.
/// This covers Fossen's diagonal linear + quadratic damping (2021, eqs. 6.62-6.66), cross-coupled
/// terms and asymmetric CFD fits. D(ν)ν enters the equations of motion on the left,
/// `M ν̇ + … + D(ν)ν = τ`, so a positive diagonal dissipates energy.
///
/// Units: L in N·s/m, N·s, N·m·s/m or N·m·s (by block), Q in the same over m/s or rad/s;
/// ν in {b}.
#[derive(Debug, Clone, PartialEq)]
pub struct Damping {
    linear_pos: Matrix6<f64>,
    quadratic_pos: Matrix6<f64>,
    linear_neg: Matrix6<f64>,
    quadratic_neg: Matrix6<f64>,
    // For `wrench`: the diagonal, and the off-diagonal entries where any of the four matrices
    // is nonzero, below and above the diagonal, column by column. Fitted and diagonal matrices
    // are mostly zeros (4 off-diagonal entries of 30 for the corrected Acutus, none for a
    // diagonal drag).
    diagonal: Diagonal,
    lower: Sparse,
    upper: Sparse,
    // Nothing off the diagonal, and the same diagonal for both signs (the aerial drag): the
    // wrench skips choosing coefficients by sign.
    symmetric_diagonal: bool,
}

/// One coefficient position (i, j) with its values (L⁺_ij, Q⁺_ij) and (L⁻_ij, Q⁻_ij).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Entry {
    i: usize,
    j: usize,
    pos: (f64, f64),
    neg: (f64, f64),
}

impl Entry {
    fn at(i: usize, j: usize, m: [&Matrix6<f64>; 4]) -> Self {
        Self {
            i,
            j,
            pos: (m[0][(i, j)], m[1][(i, j)]),
            neg: (m[2][(i, j)], m[3][(i, j)]),
        }
    }

    /// (L_ij + Q_ij |ν_j|) ν_j with the set chosen by the sign of ν_j (the negative set for
    /// ν_j ≤ 0 and NaN, as in [`Diagonal::add_to`]).
    #[inline(always)]
    fn term(&self, nu_j: f64) -> f64 {
        let pos = nu_j > 0.0;
        let l = if pos { self.pos.0 } else { self.neg.0 };
        let q = if pos { self.pos.1 } else { self.neg.1 };
        (l + q * nu_j.abs()) * nu_j
    }
}

/// ν split by sign, ν = p + n with p_i = ν_i for ν_i > 0 (else +0) and n_i = ν_i - p_i: for
/// ν_i > 0, n_i = +0; otherwise p_i = +0 and n_i = ν_i (NaN stays in n). Each of p and n is
/// one packed operation per pair of components, where choosing coefficients by sign took a
/// comparison and two selections per component.
#[inline(always)]
fn split(nu: &Vector6<f64>) -> ([f64; 6], [f64; 6]) {
    let p: [f64; 6] = std::array::from_fn(|i| if nu[i] > 0.0 { nu[i] } else { 0.0 });
    let n = std::array::from_fn(|i| nu[i] - p[i]);
    (p, n)
}

/// The diagonal coefficients as four arrays (L⁺, Q⁺, L⁻, Q⁻), so that the six terms are
/// worked out side by side (packed, without branches).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Diagonal {
    linear_pos: [f64; 6],
    quadratic_pos: [f64; 6],
    linear_neg: [f64; 6],
    quadratic_neg: [f64; 6],
}

impl Diagonal {
    fn new(m: [&Matrix6<f64>; 4]) -> Self {
        let d = |k: usize| std::array::from_fn(|i| m[k][(i, i)]);
        Self {
            linear_pos: d(0),
            quadratic_pos: d(1),
            linear_neg: d(2),
            quadratic_neg: d(3),
        }
    }

    /// Whether the two signs' coefficients have the same bits.
    fn is_symmetric(&self) -> bool {
        let same = |a: &[f64; 6], b: &[f64; 6]| a.map(f64::to_bits) == b.map(f64::to_bits);
        same(&self.linear_pos, &self.linear_neg) && same(&self.quadratic_pos, &self.quadratic_neg)
    }

    /// out_i += (L_ii + Q_ii |ν_i|) ν_i for each i, the set chosen by the sign of ν_i as in
    /// [`Entry::term`]. A zero ν_i adds ±0, which changes no `out_i`: sums that start from
    /// +0 are never -0 (x + (-x) rounds to +0), and x + ±0 = x for every other x.
    #[inline(always)]
    fn add_symmetric_to(&self, out: &mut Vector6<f64>, nu: &Vector6<f64>) {
        for i in 0..6 {
            let n = nu[i];
            out[i] += (self.linear_pos[i] + self.quadratic_pos[i] * n.abs()) * n;
        }
    }

    /// out_i += (L_ii + Q_ii |ν_i|) ν_i for each i, the set chosen by the sign of ν_i, as
    ///
    /// ```text
    /// (L⁺ + Q⁺ p) p + (L⁻ - Q⁻ n) n,   ν = p + n   (see `split`)
    /// ```
    /// For ν_i > 0 the second product is (L⁻ - Q⁻·0)·0 = ±0 and the first is the term; for
    /// ν_i ≤ 0 the first is ±0 and the second is (L⁻ + Q⁻|ν_i|) ν_i, since -Q⁻ν_i = Q⁻|ν_i|
    /// exactly. Adding ±0 to a nonzero value leaves it unchanged, so each term is the selected
    /// one's value (finite coefficients; a zero term may change the sign of its zero), with no
    /// selection: the six terms compile to packed pairs.
    #[inline(always)]
    fn add_to(&self, out: &mut Vector6<f64>, (p, n): ([f64; 6], [f64; 6])) {
        for i in 0..6 {
            out[i] += (self.linear_pos[i] + self.quadratic_pos[i] * p[i]) * p[i]
                + (self.linear_neg[i] - self.quadratic_neg[i] * n[i]) * n[i];
        }
    }
}

/// The nonzero entries of one triangle, column by column (rows ascending within a column).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sparse {
    entries: [Entry; 15],
    len: usize,
}

impl Sparse {
    fn new(m: [&Matrix6<f64>; 4], upper: bool) -> Self {
        let mut s = Self {
            entries: [Entry::default(); 15],
            len: 0,
        };
        for j in 0..6 {
            for i in 0..6 {
                let e = Entry::at(i, j, m);
                let in_triangle = if upper { i < j } else { i > j };
                if in_triangle && (e.pos != (0.0, 0.0) || e.neg != (0.0, 0.0)) {
                    s.entries[s.len] = e;
                    s.len += 1;
                }
            }
        }
        s
    }

    /// out_i += term_ij(ν_j) over the entries, in their order (a zero ν_j adds ±0, which
    /// changes no sum: see [`Diagonal::add_to`]).
    #[inline]
    fn add_to(&self, out: &mut Vector6<f64>, nu: &Vector6<f64>) {
        for e in &self.entries[..self.len] {
            out[e.i] += e.term(nu[e.j]);
        }
    }
}

impl Damping {
    /// Symmetric-in-sign damping: the same L and Q for both signs of ν_j.
    pub fn new(linear: Matrix6<f64>, quadratic: Matrix6<f64>) -> Self {
        Self::asymmetric(linear, quadratic, linear, quadratic)
    }

    /// Damping with separate coefficients for ν_j ≥ 0 (`*_pos`) and ν_j < 0 (`*_neg`).
    pub fn asymmetric(
        linear_pos: Matrix6<f64>,
        quadratic_pos: Matrix6<f64>,
        linear_neg: Matrix6<f64>,
        quadratic_neg: Matrix6<f64>,
    ) -> Self {
        let m = [&linear_pos, &quadratic_pos, &linear_neg, &quadratic_neg];
        let (diagonal, lower, upper) = (
            Diagonal::new(m),
            Sparse::new(m, false),
            Sparse::new(m, true),
        );
        Self {
            linear_pos,
            quadratic_pos,
            linear_neg,
            quadratic_neg,
            symmetric_diagonal: diagonal.is_symmetric() && lower.len == 0 && upper.len == 0,
            diagonal,
            lower,
            upper,
        }
    }

    /// No damping.
    pub fn zero() -> Self {
        Self::new(Matrix6::zeros(), Matrix6::zeros())
    }

    /// Coefficients for ν_j ≥ 0: (L, Q).
    pub fn positive(&self) -> (&Matrix6<f64>, &Matrix6<f64>) {
        (&self.linear_pos, &self.quadratic_pos)
    }

    /// Coefficients for ν_j < 0: (L, Q).
    pub fn negative(&self) -> (&Matrix6<f64>, &Matrix6<f64>) {
        (&self.linear_neg, &self.quadratic_neg)
    }

    /// The damping matrix D(ν) itself (columns chosen by the sign of ν_j).
    pub fn d(&self, nu: &Vector6<f64>) -> Matrix6<f64> {
        let mut d = Matrix6::zeros();
        for j in 0..6 {
            let (l, q) = self.columns(nu[j]);
            let col = l.column(j) + q.column(j) * nu[j].abs();
            d.set_column(j, &col);
        }
        d
    }

    #[inline]
    fn columns(&self, nu_j: f64) -> (&Matrix6<f64>, &Matrix6<f64>) {
        if nu_j >= 0.0 {
            (&self.linear_pos, &self.quadratic_pos)
        } else {
            (&self.linear_neg, &self.quadratic_neg)
        }
    }

    /// The damping wrench D(ν)ν, N and N·m (enters with a minus sign on the force side).
    ///
    /// Each row is summed in increasing j, as the full sum over all 36 entries is (the terms
    /// below the diagonal, then the diagonal, then those above), but over the nonzero
    /// coefficients only: a zero coefficient adds (0 + 0·|ν_j|) ν_j = ±0, which changes no
    /// sum, so the result is the full sum's (for finite ν). A diagonal damping with the same
    /// coefficients for both signs (the aerial hull's drag) skips choosing them by the sign of
    /// ν_i: the same terms, without the six selections per call.
    #[inline]
    pub fn wrench(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        if self.symmetric_diagonal {
            // Its own sum, apart from the one below that the sparse terms index: kept in
            // registers, where a sum in memory written in pieces of one width and read back
            // in another makes the reads wait.
            let mut out = Vector6::zeros();
            self.diagonal.add_symmetric_to(&mut out, nu);
            return out;
        }
        let mut out = Vector6::zeros();
        self.lower.add_to(&mut out, nu);
        self.diagonal.add_to(&mut out, split(nu));
        self.upper.add_to(&mut out, nu);
        out
    }
}

/// Linear damping scaled down with speed:
///
/// ```text
/// D_s(ν)ν = exp(−k U) L_s ν,   U = |v_b| = sqrt(u² + v² + w²)
/// ```
/// with L_s a 6×6 matrix (units as the linear damping L of [`Damping`]) and k ≥ 0 in s/m. It
/// adds to D(ν)ν on the left of the equations of motion; U is the speed relative to the water
/// (acutus has no current). Fossen's REMUS 100 model multiplies its linear surge and sway
/// damping by exp(−3 U_r) so that they act near rest and vanish at speed, where the
/// quadratic and cross-flow terms take over (Fossen, Python Vehicle Simulator,
/// `remus100.py`; MSS `remus100.m`): L_s = diag(D₁₁, D₂₂, 0, 0, 0, 0), k = 3 s/m. Since
/// exp(−kU) > 0, νᵀD_s ν = exp(−kU) νᵀL_s ν dissipates wherever νᵀL_s ν ≥ 0 (for every ν
/// when the symmetric part of L_s is positive semidefinite).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedDecayedDamping {
    linear: Matrix6<f64>,
    // The diagonal of L_s when that is all there is.
    diagonal: Option<Vector6<f64>>,
    decay_s_m: f64,
}

impl SpeedDecayedDamping {
    /// L_s (SI) and k (s/m, ≥ 0: the config layer checks it).
    pub fn new(linear: Matrix6<f64>, decay_s_m: f64) -> Self {
        let d = linear.diagonal();
        Self {
            diagonal: (linear == Matrix6::from_diagonal(&d)).then_some(d),
            linear,
            decay_s_m,
        }
    }

    /// L_s, SI.
    pub fn linear(&self) -> &Matrix6<f64> {
        &self.linear
    }

    /// k, s/m.
    pub fn decay_s_m(&self) -> f64 {
        self.decay_s_m
    }

    /// exp(−k U) L_s ν, N and N·m in {b} (enters with a minus sign on the force side, as
    /// [`Damping::wrench`]).
    #[inline]
    pub fn wrench(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        let u = (nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2]).sqrt();
        let scale = (-self.decay_s_m * u).exp();
        match &self.diagonal {
            Some(d) => d.component_mul(nu) * scale,
            None => (self.linear * nu) * scale,
        }
    }
}

/// The smallest power νᵀD(ν)ν over a grid of `n` points per axis (n ≥ 2) spanning
/// ±`max_linear_m_s` in u, v, w and ±`max_angular_rad_s` in p, q, r, and the ν where it occurs.
/// A negative value means the damping adds energy somewhere on the grid. n⁶ evaluations.
pub fn worst_dissipation(
    damping: &Damping,
    max_linear_m_s: f64,
    max_angular_rad_s: f64,
    n: usize,
) -> (f64, Vector6<f64>) {
    let n = n.max(2);
    let axis = |k: usize, max: f64| -max + 2.0 * max * k as f64 / (n - 1) as f64;
    let mut worst = (f64::INFINITY, Vector6::zeros());
    let mut idx = [0usize; 6];
    loop {
        let nu = Vector6::from_fn(|i, _| {
            let max = if i < 3 {
                max_linear_m_s
            } else {
                max_angular_rad_s
            };
            axis(idx[i], max)
        });
        let p = nu.dot(&damping.wrench(&nu));
        if p < worst.0 {
            worst = (p, nu);
        }
        let mut i = 0;
        loop {
            idx[i] += 1;
            if idx[i] < n {
                break;
            }
            idx[i] = 0;
            i += 1;
            if i == 6 {
                return worst;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// D(ν)ν summed over all 36 entries, column by column: the reference for the sparse sum.
    fn dense_wrench(d: &Damping, nu: &Vector6<f64>) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for j in 0..6 {
            let nj = nu[j];
            if nj == 0.0 {
                continue;
            }
            let (l, q) = d.columns(nj);
            for i in 0..6 {
                out[i] += (l[(i, j)] + q[(i, j)] * nj.abs()) * nj;
            }
        }
        out
    }

    /// A matrix with entries in ±50 where `mask` is set and exact zeros elsewhere.
    fn sparse() -> impl Strategy<Value = Matrix6<f64>> {
        (
            prop::collection::vec(-50.0f64..50.0, 36),
            prop::collection::vec(prop::bool::weighted(0.3), 36),
        )
            .prop_map(|(v, mask)| {
                Matrix6::from_fn(|i, j| {
                    if mask[6 * i + j] || i == j {
                        v[6 * i + j]
                    } else {
                        0.0
                    }
                })
            })
    }

    #[test]
    fn diagonal_fossen_damping() {
        let d = Damping::new(
            Matrix6::from_diagonal(&Vector6::repeat(2.0)),
            Matrix6::from_diagonal(&Vector6::repeat(3.0)),
        );
        let nu = Vector6::new(1.0, -2.0, 0.5, 0.0, 0.1, -0.1);
        let f = d.wrench(&nu);
        for i in 0..6 {
            assert_relative_eq!(
                f[i],
                2.0 * nu[i] + 3.0 * nu[i] * nu[i].abs(),
                epsilon = 1e-15
            );
        }
        assert_relative_eq!(d.d(&nu) * nu, f, epsilon = 1e-14);
    }

    #[test]
    fn sign_selects_coefficients() {
        let mut lp = Matrix6::zeros();
        let mut ln = Matrix6::zeros();
        lp[(0, 0)] = 1.0;
        ln[(0, 0)] = 5.0;
        lp[(2, 0)] = 0.5; // heave force from positive surge only
        let d = Damping::asymmetric(lp, Matrix6::zeros(), ln, Matrix6::zeros());
        let fwd = d.wrench(&Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        let back = d.wrench(&Vector6::new(-1.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert_eq!((fwd[0], fwd[2]), (1.0, 0.5));
        assert_eq!((back[0], back[2]), (-5.0, 0.0));
    }

    #[test]
    fn a_nan_component_gives_nan_in_its_rows() {
        // The split ν = p + n keeps NaN in n, so a NaN velocity is not damped as if it were 0.
        let mut l = Matrix6::from_diagonal(&Vector6::repeat(2.0));
        l[(4, 2)] = 0.5;
        let d = Damping::asymmetric(l, l, l * 2.0, l * 3.0);
        let f = d.wrench(&Vector6::new(1.0, -1.0, f64::NAN, 0.0, 0.0, 0.0));
        assert!(f[2].is_nan() && f[4].is_nan(), "{f:?}");
        // (L⁺ + Q⁺) = 4 for ν_0 = 1; (L⁻ + Q⁻)(-1) = -(4 + 6) for ν_1 = -1.
        assert_eq!((f[0], f[1], f[3], f[5]), (4.0, -10.0, 0.0, 0.0));
    }

    #[test]
    fn speed_decayed_damping_is_the_formula() {
        // exp(−k U) L_s ν with U = |(u, v, w)|, for a diagonal L_s (Fossen's surge and sway
        // terms) and a full one; at rest the full linear term, at speed almost none.
        let k = 3.0;
        let diag = Matrix6::from_diagonal(&Vector6::new(2.5, 14.0, 0.0, 0.0, 0.0, 0.0));
        let mut full = diag;
        full[(5, 1)] = 0.7;
        full[(1, 5)] = -0.3;
        for l in [diag, full] {
            let d = SpeedDecayedDamping::new(l, k);
            assert_eq!(d.diagonal.is_some(), l == diag);
            let nu = Vector6::new(1.2, -0.3, 0.4, 0.1, 0.2, -0.5);
            let u = (1.2f64 * 1.2 + 0.3 * 0.3 + 0.4 * 0.4).sqrt();
            assert_relative_eq!(
                d.wrench(&nu),
                (-k * u).exp() * (l * nu),
                max_relative = 1e-14
            );
            // At 1.3 m/s the factor is exp(-3.9) = 0.0202.
            assert_relative_eq!(
                d.wrench(&nu)[1] / (l * nu)[1],
                0.020_241_911,
                max_relative = 1e-7
            );
            // Without translation the factor is 1: only ω, and no decay.
            let spin = Vector6::new(0.0, 0.0, 0.0, 0.1, 0.2, -0.5);
            assert_eq!(d.wrench(&spin), l * spin);
        }
        // k = 0: plain linear damping.
        let nu = Vector6::new(3.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(SpeedDecayedDamping::new(diag, 0.0).wrench(&nu), diag * nu);
    }

    proptest! {
        #[test]
        fn speed_decayed_damping_dissipates_when_l_s_does(
            l in prop::array::uniform6(0.0f64..50.0),
            k in 0.0f64..5.0,
            nu in prop::array::uniform6(-3.0f64..3.0),
        ) {
            // A positive diagonal L_s: νᵀ exp(−kU) L_s ν ≥ 0, never more than νᵀ L_s ν.
            let ls = Matrix6::from_diagonal(&Vector6::from(l));
            let d = SpeedDecayedDamping::new(ls, k);
            let nu = Vector6::from(nu);
            let p = nu.dot(&d.wrench(&nu));
            prop_assert!(p >= 0.0 && p <= nu.dot(&(ls * nu)) * (1.0 + 1e-12));
        }
    }

    #[test]
    fn grid_search_finds_energy_adding_cross_terms() {
        let mut l = Matrix6::from_diagonal(&Vector6::repeat(1.0));
        assert!(worst_dissipation(&Damping::new(l, Matrix6::zeros()), 3.0, 3.0, 5).0 >= 0.0);
        l[(4, 2)] = -31.05; // the published model's heave-pitch term
        let (p, nu) = worst_dissipation(&Damping::new(l, Matrix6::zeros()), 3.0, 3.0, 5);
        assert!(p < 0.0 && nu[2] * nu[4] > 0.0, "{p} {nu:?}");
    }

    #[test]
    fn grid_search_returns_the_known_worst_point() {
        // L = I + an energy-adding heave-pitch term: νᵀLν = Σν_i² − c w q, least at the
        // corners w = q = ±max of the (w, q) plane with the other components at 0, where it
        // is max_l² + max_a² − c max_l max_a. With n = 5 the axes are {−m, −m/2, 0, m/2, m},
        // and the scan meets w = q = −max first.
        let c = 31.05;
        let mut l = Matrix6::identity();
        l[(4, 2)] = -c;
        let (p, nu) = worst_dissipation(&Damping::new(l, Matrix6::zeros()), 2.0, 0.5, 5);
        assert_relative_eq!(p, 4.0 + 0.25 - c * 2.0 * 0.5, epsilon = 1e-12);
        assert_eq!(nu, Vector6::new(0.0, 0.0, -2.0, 0.0, -0.5, 0.0));
        // A positive definite damping on an even grid, which leaves out ν = 0: the least
        // power is at the points nearest it, ±max/(n − 1) on every axis, met first at −.
        let d = Damping::new(Matrix6::identity(), Matrix6::zeros());
        let (p, nu) = worst_dissipation(&d, 3.0, 0.3, 4);
        assert_relative_eq!(p, 3.0 * 1.0 + 3.0 * 0.01, epsilon = 1e-12);
        let inner = Vector6::new(-1.0, -1.0, -1.0, -0.1, -0.1, -0.1);
        assert_relative_eq!(nu, inner, epsilon = 1e-15);
        // n below 2 is taken as 2: the corners only.
        let (p, _) = worst_dissipation(&d, 1.0, 1.0, 0);
        assert_eq!(p, 6.0);
    }

    proptest! {
        #[test]
        fn sparse_sum_equals_the_full_sum_to_the_bit(
            lp in sparse(), qp in sparse(), ln in sparse(), qn in sparse(),
            nu in prop::array::uniform6(prop_oneof![Just(0.0), -3.0f64..3.0]),
        ) {
            // Cross terms above and below the diagonal, different patterns for the two signs,
            // zero velocity components: the same sums in the same order, so equal, not close.
            let d = Damping::asymmetric(lp, qp, ln, qn);
            let nu = Vector6::from(nu);
            prop_assert_eq!(d.wrench(&nu), dense_wrench(&d, &nu));
            prop_assert_eq!(d.wrench(&nu), d.d(&nu) * nu);
        }

        #[test]
        fn symmetric_diagonal_damping_skips_the_sign_to_the_bit(
            l in prop::array::uniform6(prop_oneof![Just(0.0), Just(-0.0), 0.0f64..50.0]),
            q in prop::array::uniform6(prop_oneof![Just(0.0), 0.0f64..50.0]),
            nu in prop::array::uniform6(prop_oneof![Just(0.0), Just(-0.0), -3.0f64..3.0]),
        ) {
            // The aerial hull's kind of drag: the fast path that does not pick coefficients by
            // sign must give the full sum's bits, signed zeros included.
            let d = Damping::new(
                Matrix6::from_diagonal(&Vector6::from(l)),
                Matrix6::from_diagonal(&Vector6::from(q)),
            );
            prop_assert!(d.symmetric_diagonal);
            let nu = Vector6::from(nu);
            prop_assert_eq!(d.wrench(&nu).map(f64::to_bits), dense_wrench(&d, &nu).map(f64::to_bits));
        }

        #[test]
        fn a_diagonal_damping_with_sign_dependent_coefficients_picks_them_by_sign(
            lp in prop::array::uniform6(0.0f64..50.0),
            ln in prop::array::uniform6(0.0f64..50.0),
            qp in prop::array::uniform6(0.0f64..50.0),
            nu in prop::array::uniform6(-3.0f64..3.0),
        ) {
            // No cross terms, but other coefficients for negative velocities (a hull's
            // fore-aft asymmetry): the sign-blind fast path would apply the positive ones.
            let diag = |a: [f64; 6]| Matrix6::from_diagonal(&Vector6::from(a));
            let d = Damping::asymmetric(diag(lp), diag(qp), diag(ln), diag(qp));
            prop_assert_eq!(d.symmetric_diagonal, lp == ln);
            let nu = Vector6::from(nu);
            prop_assert_eq!(d.wrench(&nu), dense_wrench(&d, &nu));
        }

        #[test]
        fn positive_diagonal_damping_dissipates(
            l in prop::array::uniform6(0.0f64..50.0),
            q in prop::array::uniform6(0.0f64..50.0),
            qn in prop::array::uniform6(0.0f64..50.0),
            nu in prop::array::uniform6(-3.0f64..3.0),
        ) {
            let d = Damping::asymmetric(
                Matrix6::from_diagonal(&Vector6::from(l)),
                Matrix6::from_diagonal(&Vector6::from(q)),
                Matrix6::from_diagonal(&Vector6::from(l)),
                Matrix6::from_diagonal(&Vector6::from(qn)),
            );
            let nu = Vector6::from(nu);
            prop_assert!(nu.dot(&d.wrench(&nu)) >= 0.0);
        }
    }
}
