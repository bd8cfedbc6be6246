//! Structural properties of the hull terms that hold for every input (proptest): the
//! Coriolis-centripetal matrices do no work, positive damping dissipates, the mass matrix is
//! symmetric positive definite, and integration keeps the attitude a rotation.

use acutus::fixtures;
use acutus::hydro::RestoringParams;
use acutus::hydro::{AddedMass, Damping, Restoring};
use acutus::integrator::Method;
use acutus::math::{Attitude, EulerZyx};
use acutus::rigid_body::RigidBody;
use acutus::rigid_body::{Coriolis, RigidBodyParams};
use acutus::stepping::Stepper;
use acutus::vehicle::{Hull, IDX_QUAT, Inputs, State};
use approx::assert_relative_eq;
use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

fn vec6(range: f64) -> impl Strategy<Value = Vector6<f64>> {
    prop::array::uniform6(-range..range).prop_map(Vector6::from)
}

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-range..range).prop_map(Vector3::from)
}

/// A random symmetric positive-definite 3×3 inertia about the CG: B Bᵀ + 0.01 I, kg·m².
fn inertia() -> impl Strategy<Value = Matrix3<f64>> {
    prop::array::uniform9(-1.0f64..1.0).prop_map(|b| {
        let b = Matrix3::from_row_slice(&b);
        b * b.transpose() + 0.01 * Matrix3::identity()
    })
}

/// A random symmetric positive-semidefinite added-mass matrix B Bᵀ (full coupling), SI.
fn added_mass() -> impl Strategy<Value = Matrix6<f64>> {
    prop::collection::vec(-2.0f64..2.0, 36).prop_map(|b| {
        let b = Matrix6::from_row_slice(&b);
        b * b.transpose()
    })
}

fn rigid_body() -> impl Strategy<Value = RigidBody> {
    (0.1f64..100.0, vec3(0.5), inertia()).prop_map(|(m, r_g, i)| {
        RigidBody::new(RigidBodyParams {
            mass_kg: m,
            r_g_m: r_g,
            inertia_cg_kg_m2: i,
            coriolis: Coriolis::Included,
        })
    })
}

fn diagonal(range: f64) -> impl Strategy<Value = Matrix6<f64>> {
    prop::array::uniform6(0.0..range).prop_map(|d| Matrix6::from_diagonal(&Vector6::from(d)))
}

/// Rounding scale of νᵀ C ν: a 6×6 product and a dot product of terms up to |ν|² ‖C‖, each of
/// ~12 multiply-adds rounding at 2.2e-16, so the cancellation leaves ~1e-14 of this scale.
fn work_scale(nu: &Vector6<f64>, c: &Matrix6<f64>) -> f64 {
    nu.norm_squared() * c.norm()
}

proptest! {
    #[test]
    fn c_rb_does_no_work(rb in rigid_body(), nu in vec6(3.0)) {
        let c = rb.c_rb(&nu);
        let scale = work_scale(&nu, &c).max(f64::MIN_POSITIVE);
        // 1e-12 of the scale: 100x the rounding estimate; a non-skew term would give O(1).
        prop_assert!(nu.dot(&(c * nu)).abs() <= 1e-12 * scale);
        // The cross-product form used in the hot loop is the same vector (rounding of
        // products of size m|ω||v| and |I||ω|², same 1e-12 relative to the scale / |ν|).
        let cnu = rb.coriolis_wrench(&nu);
        prop_assert!((cnu - c * nu).norm() <= 1e-12 * scale / nu.norm().max(1e-300));
        prop_assert!(nu.dot(&cnu).abs() <= 1e-12 * scale);
        // Skew-symmetric entry by entry (exact negation in the matrix blocks except the
        // rounding of S(ω)S(r_g) products).
        prop_assert!((c + c.transpose()).amax() <= 1e-12 * c.amax().max(1e-300));
    }

    #[test]
    fn c_a_does_no_work(m_a in added_mass(), nu in vec6(3.0)) {
        let am = AddedMass::new(m_a, Coriolis::Included);
        let c = am.c_a(&nu);
        let scale = work_scale(&nu, &c).max(f64::MIN_POSITIVE);
        prop_assert!(nu.dot(&(c * nu)).abs() <= 1e-12 * scale); // as for C_RB
        let cnu = am.coriolis_wrench(&nu);
        prop_assert!((cnu - c * nu).norm() <= 1e-12 * scale / nu.norm().max(1e-300));
        prop_assert!(nu.dot(&cnu).abs() <= 1e-12 * scale);
        prop_assert!((c + c.transpose()).amax() == 0.0); // blocks are ±S(·): exact negation
    }

    #[test]
    fn nonnegative_damping_dissipates(
        lp in diagonal(50.0),
        qp in diagonal(50.0),
        ln in diagonal(50.0),
        qn in diagonal(50.0),
        nu in vec6(3.0),
    ) {
        let d = Damping::asymmetric(lp, qp, ln, qn);
        let dnu = d.wrench(&nu);
        // Each term (L + Q|ν_j|) ν_j² is ≥ 0 exactly: no cancellation, so ≥ 0 with no slack.
        prop_assert!(nu.dot(&dnu) >= 0.0);
        // The matrix form D(ν) gives the same vector (products of size (L + Q|ν|)|ν| ≤ 600,
        // 1e-12 relative).
        prop_assert!((d.d(&nu) * nu - dnu).norm() <= 1e-12 * (1.0 + dnu.norm()));
        // Strictly positive when every coefficient for the signs at hand is positive:
        // checks that the column picked for ν_j < 0 is the negative set, not zero.
        let strict = Damping::asymmetric(
            lp + Matrix6::identity(), qp, ln + Matrix6::identity(), qn,
        );
        if nu.norm() > 0.0 {
            prop_assert!(nu.dot(&strict.wrench(&nu)) >= nu.norm_squared() * (1.0 - 1e-12));
        }
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(rb in rigid_body(), m_a in added_mass()) {
        let m = rb.m_rb() + m_a;
        // M_RB's off-diagonal blocks are ∓m S(r_g) (exact negation) and I_b = I_g - m S² is
        // symmetric to rounding of products of size m|r_g|² ≤ 25: 1e-12 of ‖M‖ is ample.
        prop_assert!((m - m.transpose()).amax() <= 1e-12 * m.amax());
        let rb_copy = rb.clone();
        let hull = Hull::new(
            rb,
            AddedMass::new(m_a, Coriolis::Included),
            Damping::zero(),
            Restoring::new(RestoringParams { weight_n: 1.0, buoyancy_n: 1.0, r_g_m: Vector3::zeros(), r_b_m: Vector3::zeros() }),
        );
        let hull = hull.expect("M_RB SPD plus M_A PSD is SPD");
        prop_assert_eq!(*hull.mass_matrix(), hull.mass_matrix().transpose());
        prop_assert!((hull.mass_matrix() - m).amax() <= 1e-12 * m.amax()); // symmetrisation only
        prop_assert!(m.cholesky().is_some());
        // M⁻¹ M = I to the conditioning of M: entries of size up to 100 kg against inertias
        // down to ~1e-2 kg·m², κ ≲ 1e6, so 1e-8 absolute.
        let eye = hull.mass_matrix_inverse() * hull.mass_matrix();
        prop_assert!((eye - Matrix6::identity()).amax() <= 1e-8, "M⁻¹M - I = {}", eye);
        // The rigid-body block alone is SPD (mass > 0, inertia SPD).
        prop_assert!(rb_copy.m_rb().cholesky().is_some());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn attitude_stays_a_rotation_after_1000_rk4_steps(
        omega in vec3(3.0),
        roll in -3.1f64..3.1, pitch in -1.5f64..1.5, yaw in -3.1f64..3.1,
    ) {
        // A torque-free asymmetric body tumbling at up to 3 rad/s for 10 s.
        let vehicle = fixtures::torque_free_body();
        let mut s = State::at_rest(Vector3::zeros(), EulerZyx { roll, pitch, yaw });
        s.omega_b_rad_s = omega;
        let mut x = s.to_vector();
        let rk4 = Method::Rk4.tableau();
        let h = 0.01;
        let mut stepper = Stepper::new(&vehicle);
        for k in 0..1000 {
            x = stepper.step_staged(&rk4, k as f64 * h, h, &x, |_, _| Inputs::default());
        }
        // The raw integrated quaternion, not re-normalised here: without Stepper::step's
        // renormalisation RK4 would let |q| drift by ~N (h|ω|)⁵/120 ≈ 2e-8 at these rates,
        // which the 1e-14 tolerances below would catch.
        let q = Quaternion::new(x[IDX_QUAT], x[IDX_QUAT + 1], x[IDX_QUAT + 2], x[IDX_QUAT + 3]);
        prop_assert!((q.norm() - 1.0).abs() <= 4.0 * f64::EPSILON); // one division's rounding
        let r = UnitQuaternion::new_unchecked(q).to_rotation_matrix().into_inner();
        // Entries are quadratic in unit-norm components: a few ulp each.
        assert_relative_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-14);
        assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
        // The crate's own R_nb agrees with nalgebra's.
        let ours = Attitude::from_wxyz([q.w, q.i, q.j, q.k]).unwrap().r_nb();
        assert_relative_eq!(ours, r, epsilon = 1e-14);
    }
}
