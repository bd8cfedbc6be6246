//! Rigid-body mass properties, the rigid-body mass matrix M_RB and the Coriolis-centripetal
//! matrix C_RB(ν), both about the body origin o_b (Fossen 2021, ch. 3).
//!
//! The body origin need not be the centre of gravity: the inertia is given about the CG and
//! transported to o_b with the parallel-axis theorem.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Mass, centre of gravity and inertia of the vehicle, with the derived M_RB.
///
/// Frames and units: `r_g` is the CG in the body frame {b} (FRD) relative to o_b, m;
/// inertias in kg·m²; the mass in kg.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    mass_kg: f64,
    r_g_m: Vector3<f64>,
    inertia_cg_kg_m2: Matrix3<f64>,
    inertia_o_kg_m2: Matrix3<f64>,
    m_rb: Matrix6<f64>,
    coriolis: Coriolis,
    // The diagonal of the inertia about o_b when the CG is at o_b and the inertia is diagonal
    // there (the reference vehicle's case): `coriolis_wrench` then drops the terms that are
    // products with zeros.
    principal_at_origin: Option<Vector3<f64>>,
}

/// Whether a Coriolis-centripetal term (C_RB(ν)ν, C_A(ν)ν) enters the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coriolis {
    /// The term is part of the model (Fossen 2021, eq. 3.57 and 6.43).
    #[default]
    Included,
    /// The term is left out (the configuration the published Acutus model runs; see
    /// `data/README.md`).
    Omitted,
}

/// The mass properties a [`RigidBody`] is built from: mass, centre of gravity and inertia
/// about it, and whether C_RB(ν)ν enters the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyParams {
    /// Mass m, kg (> 0).
    pub mass_kg: f64,
    /// Centre of gravity r_g in {b}, relative to o_b, m.
    pub r_g_m: Vector3<f64>,
    /// Inertia about the CG, kg·m² (symmetric positive definite).
    pub inertia_cg_kg_m2: Matrix3<f64>,
    /// Whether C_RB(ν)ν is part of the model.
    pub coriolis: Coriolis,
}

impl RigidBody {
    /// Builds the rigid body from checked values. The caller guarantees `mass_kg > 0` and an
    /// inertia about the CG that is symmetric positive definite (the config layer checks both).
    pub fn new(params: RigidBodyParams) -> Self {
        let RigidBodyParams {
            mass_kg,
            r_g_m,
            inertia_cg_kg_m2,
            coriolis,
        } = params;
        let s = r_g_m.cross_matrix();
        // Parallel-axis theorem: I_b = I_g - m S²(r_g)   (Fossen 2021, eq. 3.37)
        let inertia_o = inertia_cg_kg_m2 - mass_kg * s * s;
        let mut m_rb = Matrix6::zeros();
        m_rb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(mass_kg * Matrix3::identity()));
        m_rb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mass_kg * s));
        m_rb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(mass_kg * s));
        m_rb.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia_o);
        Self {
            mass_kg,
            r_g_m,
            inertia_cg_kg_m2,
            inertia_o_kg_m2: inertia_o,
            m_rb,
            coriolis,
            principal_at_origin: (r_g_m == Vector3::zeros()
                && inertia_o == Matrix3::from_diagonal(&inertia_o.diagonal()))
            .then(|| inertia_o.diagonal()),
        }
    }

    /// Mass m, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Centre of gravity r_g in {b}, m.
    pub fn r_g_m(&self) -> Vector3<f64> {
        self.r_g_m
    }

    /// Inertia about the CG, kg·m².
    pub fn inertia_cg_kg_m2(&self) -> Matrix3<f64> {
        self.inertia_cg_kg_m2
    }

    /// Inertia about the body origin, `I_b = I_g - m S²(r_g)`, kg·m².
    pub fn inertia_o_kg_m2(&self) -> Matrix3<f64> {
        self.inertia_o_kg_m2
    }

    /// The diagonal of the inertia about o_b when the CG is at o_b on principal axes (so that
    /// M_RB is diagonal), kg·m².
    pub fn principal_inertia(&self) -> Option<Vector3<f64>> {
        self.principal_at_origin
    }

    /// Whether C_RB(ν)ν enters the equations of motion.
    pub fn coriolis(&self) -> Coriolis {
        self.coriolis
    }

    /// Rigid-body mass matrix about o_b:
    ///
    /// ```text
    /// M_RB = [ m I₃       -m S(r_g) ]
    ///        [ m S(r_g)    I_b      ]        Fossen (2021), eq. (3.44)
    /// ```
    /// Units: kg, kg·m and kg·m² in the respective blocks.
    pub fn m_rb(&self) -> &Matrix6<f64> {
        &self.m_rb
    }

    /// Rigid-body Coriolis-centripetal matrix, skew-symmetric for every ν:
    ///
    /// ```text
    /// C_RB(ν) = [ m S(ω)          -m S(ω) S(r_g) ]
    ///           [ m S(r_g) S(ω)   -S(I_b ω)      ]     Fossen (2021), eq. (3.63), ν = [v, ω]
    /// ```
    /// ν in {b}: m/s and rad/s.
    pub fn c_rb(&self, nu: &Vector6<f64>) -> Matrix6<f64> {
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let sw = w.cross_matrix();
        let sr = self.r_g_m.cross_matrix();
        let mut c = Matrix6::zeros();
        c.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(self.mass_kg * sw));
        c.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-self.mass_kg * sw * sr));
        c.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(self.mass_kg * sr * sw));
        c.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(-(self.inertia_o_kg_m2 * w).cross_matrix()));
        c
    }

    /// The product C_RB(ν)ν, computed with cross products instead of building the matrix
    /// (same value as `c_rb(nu) * nu`, used in the hot loop):
    ///
    /// ```text
    /// C_RB(ν)ν = [ m ω×v - m ω×(r_g×ω)       ]
    ///            [ m r_g×(ω×v) + ω×(I_b ω)   ]
    /// ```
    /// Units: N and N·m. Returns zero when the term is switched off.
    #[inline]
    pub fn coriolis_wrench(&self, nu: &Vector6<f64>) -> Vector6<f64> {
        if self.coriolis == Coriolis::Omitted {
            return Vector6::zeros();
        }
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let m = self.mass_kg;
        let wxv = w.cross(&v);
        if let Some(d) = &self.principal_at_origin {
            // r_g = 0 and I_b = diag(d): the r_g terms and the off-diagonal products are
            // zeros, which change the general form's sums at most in the sign of a zero.
            let f = m * wxv;
            let t = w.cross(&d.component_mul(&w));
            return Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        }
        let f = m * (wxv - w.cross(&self.r_g_m.cross(&w)));
        let t = m * self.r_g_m.cross(&wxv) + w.cross(&(self.inertia_o_kg_m2 * w));
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn body() -> RigidBody {
        let i = Matrix3::new(0.5, 0.01, -0.02, 0.01, 1.2, 0.03, -0.02, 0.03, 1.5);
        RigidBody::new(RigidBodyParams {
            mass_kg: 12.0,
            r_g_m: Vector3::new(0.05, -0.01, 0.08),
            inertia_cg_kg_m2: i,
            coriolis: Coriolis::Included,
        })
    }

    #[test]
    fn m_rb_is_symmetric_positive_definite() {
        let m = *body().m_rb();
        assert_relative_eq!(m, m.transpose(), epsilon = 1e-15);
        assert!(m.cholesky().is_some());
    }

    #[test]
    fn parallel_axis_adds_m_r_squared() {
        // A point offset 0.1 m along x: Iyy and Izz grow by m·0.01, Ixx does not.
        let rb = RigidBody::new(RigidBodyParams {
            mass_kg: 2.0,
            r_g_m: Vector3::new(0.1, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::identity(),
            coriolis: Coriolis::Included,
        });
        let io = rb.inertia_o_kg_m2();
        assert_relative_eq!(io[(0, 0)], 1.0, epsilon = 1e-15);
        assert_relative_eq!(io[(1, 1)], 1.02, epsilon = 1e-15);
        assert_relative_eq!(io[(2, 2)], 1.02, epsilon = 1e-15);
    }

    proptest! {
        #[test]
        fn c_rb_is_skew_symmetric_and_does_no_work(nu in prop::array::uniform6(-3.0f64..3.0)) {
            let nu = Vector6::from(nu);
            let rb = body();
            let c = rb.c_rb(&nu);
            assert_relative_eq!(c, -c.transpose(), epsilon = 1e-12);
            // νᵀ C ν = 0: terms of size m|ν|² ~ 100 cancel to rounding.
            prop_assert!((nu.dot(&(c * nu))).abs() < 1e-11);
            assert_relative_eq!(rb.coriolis_wrench(&nu), c * nu, epsilon = 1e-11);
        }

        #[test]
        fn principal_axes_at_the_origin_give_the_general_sums(
            m in 0.1f64..20.0,
            d in prop::array::uniform3(0.001f64..5.0),
            nu in prop::array::uniform6(prop_oneof![Just(0.0), -3.0f64..3.0]),
        ) {
            // The shortened form for r_g = 0 and a diagonal inertia against the general one,
            // written out here: equal values (a zero's sign may differ).
            let i = Matrix3::from_diagonal(&Vector3::from(d));
            let rb = RigidBody::new(RigidBodyParams { mass_kg: m, r_g_m: Vector3::zeros(), inertia_cg_kg_m2: i, coriolis: Coriolis::Included });
            prop_assert!(rb.principal_at_origin.is_some());
            let (v, w) = (Vector3::new(nu[0], nu[1], nu[2]), Vector3::new(nu[3], nu[4], nu[5]));
            let r_g = Vector3::zeros();
            let wxv = w.cross(&v);
            let f = m * (wxv - w.cross(&r_g.cross(&w)));
            let t = m * r_g.cross(&wxv) + w.cross(&(i * w));
            let general = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
            prop_assert_eq!(rb.coriolis_wrench(&Vector6::from(nu)), general);
        }
    }

    #[test]
    fn an_offset_cg_or_products_of_inertia_take_the_general_form() {
        let i = Matrix3::from_diagonal(&Vector3::new(0.5, 1.2, 1.5));
        assert!(
            RigidBody::new(RigidBodyParams {
                mass_kg: 12.0,
                r_g_m: Vector3::zeros(),
                inertia_cg_kg_m2: i,
                coriolis: Coriolis::Included
            })
            .principal_at_origin
            .is_some()
        );
        let offset = RigidBody::new(RigidBodyParams {
            mass_kg: 12.0,
            r_g_m: Vector3::new(0.0, 0.0, 0.01),
            inertia_cg_kg_m2: i,
            coriolis: Coriolis::Included,
        });
        assert!(offset.principal_at_origin.is_none());
        assert!(body().principal_at_origin.is_none());
    }
}
