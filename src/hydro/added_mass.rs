//! Added mass M_A and the added-mass Coriolis-centripetal matrix C_A(ν).

use crate::rigid_body::Coriolis;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Hydrodynamic added mass: a symmetric positive-semidefinite 6×6 matrix in Fossen's sign
/// convention, `M_A = -[X_u̇ X_v̇ …]` (positive diagonal for a real body).
///
/// Units: kg (translation block), kg·m (coupling blocks), kg·m² (rotation block); about the
/// body origin o_b, in {b}. Zero entries (for example K_ṗ = 0 for a body of revolution) are
/// legitimate; only M_RB + M_A must be positive definite.
#[derive(Debug, Clone, PartialEq)]
pub struct AddedMass {
    m_a: Matrix6<f64>,
    coriolis: Coriolis,
    // The 3×3 blocks A₁₁, A₁₂, A₂₁, A₂₂ of M_A, copied out once for `coriolis_wrench`.
    blocks: [Matrix3<f64>; 4],
    // The diagonal of M_A when that is all there is (the shipped vehicles).
    diagonal: Option<Vector6<f64>>,
}

impl AddedMass {
    /// Wraps a checked M_A (symmetric positive semidefinite; the config layer checks it).
    /// `coriolis` says whether C_A(ν)ν enters the equations of motion.
    pub fn new(m_a: Matrix6<f64>, coriolis: Coriolis) -> Self {
        let block = |r, c| m_a.fixed_view::<3, 3>(r, c).into_owned();
        let d = m_a.diagonal();
        Self {
            m_a,
            coriolis,
            blocks: [block(0, 0), block(0, 3), block(3, 0), block(3, 3)],
            diagonal: (m_a == Matrix6::from_diagonal(&d)).then_some(d),
        }
    }

    /// No added mass (a body in air).
    pub fn zero() -> Self {
        Self::new(Matrix6::zeros(), Coriolis::Omitted)
    }

    /// The matrix M_A.
    pub fn m_a(&self) -> &Matrix6<f64> {
        &self.m_a
    }

    /// The diagonal of M_A when it has nothing off the diagonal.
    pub fn diagonal(&self) -> Option<Vector6<f64>> {
        self.diagonal
    }

    /// Whether C_A(ν)ν enters the equations of motion.
    pub fn coriolis(&self) -> Coriolis {
        self.coriolis
    }

    /// (A₁₁v + A₁₂ω, A₂₁v + A₂₂ω) = the two halves of M_A ν. For a diagonal M_A, the
    /// products of the diagonal alone: the full products add only zeros to them.
    #[inline]
    fn blocks(&self, nu: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
        if let Some(d) = &self.diagonal {
            return (
                Vector3::new(d[0] * nu[0], d[1] * nu[1], d[2] * nu[2]),
                Vector3::new(d[3] * nu[3], d[4] * nu[4], d[5] * nu[5]),
            );
        }
        let [a11, a12, a21, a22] = &self.blocks;
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        (a11 * v + a12 * w, a21 * v + a22 * w)
    }

    /// Added-mass Coriolis-centripetal matrix, skew-symmetric for every ν:
    ///
    /// ```text
    /// C_A(ν) = [ 0₃ₓ₃          -S(A₁₁v + A₁₂ω) ]
    ///          [ -S(A₁₁v + A₁₂ω)  -S(A₂₁v + A₂₂ω) ]     Fossen (2021), eq. (6.43)
    /// ```
    /// where A_ij are the 3×3 blocks of M_A and ν = [v, ω] in {b} (m/s, rad/s).
    pub fn c_a(&self, nu: &Vector6<f64>) -> Matrix6<f64> {
        let (a, b) = self.blocks(nu);
        let sa = a.cross_matrix();
        let mut c = Matrix6::zeros();
        c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sa));
        c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sa));
        c.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(-b.cross_matrix()));
        c
    }

    /// The product C_A(ν)ν without building the matrix:
    ///
    /// ```text
    /// C_A(ν)ν = [ -a×ω ; -a×v - b×ω ],   a = A₁₁v + A₁₂ω,  b = A₂₁v + A₂₂ω
    /// ```
    /// Units: N and N·m. Zero when the term is switched off. The Munk moment of a slender
    /// body (destabilising in yaw and pitch) comes from the -a×v part.
    #[inline]
    pub fn coriolis_wrench(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        if self.coriolis == Coriolis::Omitted {
            return Vector6::zeros();
        }
        let (a, b) = self.blocks(nu);
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let f = -a.cross(&w);
        let t = -a.cross(&v) - b.cross(&w);
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn full_m_a() -> Matrix6<f64> {
        // A symmetric PSD matrix with every coupling present: B Bᵀ for a fixed B.
        let b = Matrix6::from_fn(|i, j| {
            ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.4 + if i == j { 1.0 } else { 0.0 }
        });
        b * b.transpose()
    }

    proptest! {
        #[test]
        fn diagonal_m_a_gives_the_block_products(
            d in prop::array::uniform6(0.0f64..20.0),
            nu in prop::array::uniform6(-3.0f64..3.0),
        ) {
            // The diagonal shortcut against eq. (6.43) written with the full 6×6 product.
            let m_a = Matrix6::from_diagonal(&Vector6::from(d));
            let am = AddedMass::new(m_a, Coriolis::Included);
            prop_assert!(am.diagonal.is_some());
            let nu = Vector6::from(nu);
            let p = m_a * nu;
            let (a, b) = (p.fixed_rows::<3>(0).into_owned(), p.fixed_rows::<3>(3).into_owned());
            let (v, w) = (nu.fixed_rows::<3>(0).into_owned(), nu.fixed_rows::<3>(3).into_owned());
            let f = -a.cross(&w);
            let t = -a.cross(&v) - b.cross(&w);
            let expected = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
            prop_assert_eq!(am.coriolis_wrench(&nu), expected);
            prop_assert!(AddedMass::new(full_m_a(), Coriolis::Included).diagonal.is_none());
        }

        #[test]
        fn c_a_is_skew_symmetric_and_does_no_work(nu in prop::array::uniform6(-3.0f64..3.0)) {
            let nu = Vector6::from(nu);
            let am = AddedMass::new(full_m_a(), Coriolis::Included);
            let c = am.c_a(&nu);
            assert_relative_eq!(c, -c.transpose(), epsilon = 1e-12);
            prop_assert!(nu.dot(&(c * nu)).abs() < 1e-10);
            assert_relative_eq!(am.coriolis_wrench(&nu), c * nu, epsilon = 1e-11);
        }
    }

    #[test]
    fn munk_moment_of_a_slender_body() {
        // Slender body: m22 = -Y_v̇ > m11 = -X_u̇. Moving forward with a small sway velocity to
        // starboard, C_A gives the Munk yaw moment N = -(m22 - m11) u v (Fossen 2021, §6.3):
        // negative, nose further to port, away from the velocity: the body turns broadside.
        let m_a = Matrix6::from_diagonal(&Vector6::new(0.5, 8.0, 8.0, 0.0, 0.25, 0.25));
        let am = AddedMass::new(m_a, Coriolis::Included);
        let (u, v) = (2.0, 0.1);
        let cnu = am.coriolis_wrench(&Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0));
        // C_A ν enters with a minus sign: the applied moment is -cnu[5].
        assert_relative_eq!(-cnu[5], -(8.0 - 0.5) * u * v, epsilon = 1e-12);
    }
}
