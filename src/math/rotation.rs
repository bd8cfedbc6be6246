//! Attitude representations and the kinematic transformations between body and world frames.

use nalgebra::{
    Matrix3, Matrix4x3, Matrix6, Quaternion, Rotation3, SMatrix, UnitQuaternion, Vector3, Vector4,
};
use std::f64::consts::{PI, TAU};

/// ZYX Euler angles in radians: roll φ about x, pitch θ about y, yaw ψ about z, applied
/// as `R_nb = R_z(ψ) R_y(θ) R_x(φ)` (Fossen 2021, eq. 2.18).
///
/// Fields are named so that a call site cannot swap them by position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EulerZyx {
    /// Roll φ, rad.
    pub roll: f64,
    /// Pitch θ, rad; the representation is singular at θ = ±π/2.
    pub pitch: f64,
    /// Yaw (heading) ψ, rad.
    pub yaw: f64,
}

impl EulerZyx {
    /// Angles from degrees (a convenience for input files and tests).
    pub fn from_degrees(roll_deg: f64, pitch_deg: f64, yaw_deg: f64) -> Self {
        Self {
            roll: roll_deg.to_radians(),
            pitch: pitch_deg.to_radians(),
            yaw: yaw_deg.to_radians(),
        }
    }
}

/// Attitude of the body frame {b} (FRD) relative to the world frame {n} (NED), stored as the
/// unit quaternion q_nb. The quaternion has no singularity, so a vertical exit from the water
/// (θ = 90°) is representable; Euler angles are derived from it for output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude(UnitQuaternion<f64>);

impl Default for Attitude {
    fn default() -> Self {
        Self::identity()
    }
}

impl Attitude {
    /// Body axes aligned with NED.
    pub fn identity() -> Self {
        Self(UnitQuaternion::identity())
    }

    /// Attitude from ZYX Euler angles: `q_nb = q_z(ψ) ⊗ q_y(θ) ⊗ q_x(φ)`.
    ///
    /// ```
    /// use acutus::math::{Attitude, EulerZyx};
    /// use approx::assert_relative_eq;
    /// let e = EulerZyx { roll: 0.1, pitch: -0.2, yaw: 2.5 };
    /// let back = Attitude::from_euler_zyx(e).euler_zyx();
    /// assert_relative_eq!(back.roll, 0.1, epsilon = 1e-12);
    /// assert_relative_eq!(back.pitch, -0.2, epsilon = 1e-12);
    /// assert_relative_eq!(back.yaw, 2.5, epsilon = 1e-12);
    /// ```
    pub fn from_euler_zyx(e: EulerZyx) -> Self {
        let (sr, cr) = (0.5 * e.roll).sin_cos();
        let (sp, cp) = (0.5 * e.pitch).sin_cos();
        let (sy, cy) = (0.5 * e.yaw).sin_cos();
        let q = Quaternion::new(
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        );
        Self(UnitQuaternion::new_normalize(q))
    }

    /// Attitude from a quaternion `[w, x, y, z]`, normalised. Returns `None` for a zero or
    /// non-finite quaternion.
    pub fn from_wxyz(q: [f64; 4]) -> Option<Self> {
        let q = Quaternion::new(q[0], q[1], q[2], q[3]);
        let n = q.norm();
        (n.is_finite() && n > 0.0).then(|| Self(UnitQuaternion::new_unchecked(q / n)))
    }

    /// Wraps an existing unit quaternion q_nb.
    pub fn from_unit_quaternion(q: UnitQuaternion<f64>) -> Self {
        Self(q)
    }

    /// The unit quaternion q_nb.
    pub fn quaternion(&self) -> &UnitQuaternion<f64> {
        &self.0
    }

    /// Quaternion components `[w, x, y, z]`.
    pub fn wxyz(&self) -> [f64; 4] {
        let q = self.0.quaternion();
        [q.w, q.i, q.j, q.k]
    }

    /// Rotation matrix R_nb (body to NED), orthonormal with determinant 1.
    ///
    /// ```text
    /// R_nb = I + 2 η S(ε) + 2 S(ε)²,   q = [η, εᵀ]ᵀ      (Fossen 2021, eq. 2.72)
    /// ```
    #[inline]
    pub fn r_nb(&self) -> Matrix3<f64> {
        rotation_from_wxyz(self.wxyz())
    }

    /// ZYX Euler angles of this attitude. At θ = ±90° (gimbal lock) roll and yaw are not
    /// separable; the split returned there is one valid choice with the same rotation.
    ///
    /// ```text
    /// φ = atan2(R32, R33),  θ = -asin(R31),  ψ = atan2(R21, R11)   (Fossen 2021, eq. 2.77)
    /// ```
    pub fn euler_zyx(&self) -> EulerZyx {
        euler_from_rotation(&self.r_nb())
    }
}

/// R_nb from quaternion components `[w, x, y, z]` (need not be exactly unit: the formula is
/// the standard one for a unit quaternion, so callers normalise first).
#[inline]
pub(crate) fn rotation_from_wxyz(q: [f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = q;
    // 2(ab ± cd) as (2a)b ± (2c)d: doubling is exact and commutes with rounding (short of
    // overflow and the subnormal range), so the entries are the textbook form's, bit for bit,
    // for three doublings instead of nine. It runs at every stage of every step.
    let (x2, y2, z2) = (2.0 * x, 2.0 * y, 2.0 * z);
    Matrix3::new(
        1.0 - (y2 * y + z2 * z),
        x2 * y - z2 * w,
        x2 * z + y2 * w,
        x2 * y + z2 * w,
        1.0 - (x2 * x + z2 * z),
        y2 * z - x2 * w,
        x2 * z - y2 * w,
        y2 * z + x2 * w,
        1.0 - (x2 * x + y2 * y),
    )
}

/// ZYX Euler angles from a rotation matrix R_nb.
pub(crate) fn euler_from_rotation(r: &Matrix3<f64>) -> EulerZyx {
    let s = (-r[(2, 0)]).clamp(-1.0, 1.0);
    EulerZyx {
        roll: r[(2, 1)].atan2(r[(2, 2)]),
        pitch: s.asin(),
        yaw: r[(1, 0)].atan2(r[(0, 0)]),
    }
}

/// Euler-angle rate transformation T(Θ), with `Θ̇ = T(Θ) ω_b`.
///
/// ```text
///        [ 1   sφ tθ    cφ tθ  ]
/// T(Θ) = [ 0   cφ      -sφ     ]        singular at θ = ±π/2
///        [ 0   sφ/cθ    cφ/cθ  ]
/// ```
/// Fossen (2021), eq. (2.41). Returns non-finite entries at the singularity.
pub fn t_euler(e: EulerZyx) -> Matrix3<f64> {
    let (sphi, cphi) = e.roll.sin_cos();
    let (sth, cth) = e.pitch.sin_cos();
    let tth = sth / cth;
    Matrix3::new(
        1.0,
        sphi * tth,
        cphi * tth,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / cth,
        cphi / cth,
    )
}

/// Kinematic Jacobian in Euler-angle form, `η̇ = J_Θ(η) ν` with η = [p_n, Θ] and ν = [v_b, ω_b]:
///
/// ```text
/// J_Θ(η) = [ R_nb(Θ)   0    ]
///          [ 0         T(Θ) ]          Fossen (2021), eq. (2.53)
/// ```
/// Singular at θ = ±π/2 (see [`t_euler`]).
pub fn j_euler(e: EulerZyx) -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    let r = Rotation3::from_euler_angles(e.roll, e.pitch, e.yaw).into_inner();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&t_euler(e));
    j
}

/// Quaternion rate matrix T_q(q), with `q̇ = T_q(q) ω_b` for q = [w, x, y, z]:
///
/// ```text
///                [ -ε1  -ε2  -ε3 ]
/// T_q(q) = 1/2 · [  η   -ε3   ε2 ]       Fossen (2021), eq. (2.82)
///                [  ε3   η   -ε1 ]
///                [ -ε2   ε1   η  ]
/// ```
#[inline]
pub fn quaternion_rate(q: [f64; 4]) -> Matrix4x3<f64> {
    let [w, x, y, z] = q;
    0.5 * Matrix4x3::new(-x, -y, -z, w, -z, y, z, w, -x, -y, x, w)
}

/// The quaternion derivative `q̇ = T_q(q) ω_b` (rad/s in, 1/s out) without building T_q: each
/// entry of T_q and the sum over the columns are evaluated as in
/// `quaternion_rate(q) * omega_b`, so the result is the same to the bit.
#[inline]
pub(crate) fn quaternion_derivative(q: [f64; 4], omega_b: &Vector3<f64>) -> Vector4<f64> {
    let [w, x, y, z] = q;
    let (p, r, s) = (omega_b.x, omega_b.y, omega_b.z);
    let t = |e: f64| 0.5 * e;
    Vector4::new(
        t(-x) * p + t(-y) * r + t(-z) * s,
        t(w) * p + t(-z) * r + t(y) * s,
        t(z) * p + t(w) * r + t(-x) * s,
        t(-y) * p + t(x) * r + t(w) * s,
    )
}

/// Kinematic Jacobian in quaternion form, a 7×6 matrix with `[ṗ_n; q̇] = J_q(η) ν`:
///
/// ```text
/// J_q(η) = [ R_nb(q)   0      ]
///          [ 0         T_q(q) ]        Fossen (2021), eq. (2.83); no singularity
/// ```
pub fn j_quaternion(att: &Attitude) -> SMatrix<f64, 7, 6> {
    let mut j = SMatrix::<f64, 7, 6>::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&att.r_nb());
    j.fixed_view_mut::<4, 3>(3, 3)
        .copy_from(&quaternion_rate(att.wxyz()));
    j
}

/// Smallest signed angle: maps any angle (rad) to the equivalent one in [-π, π).
///
/// ```
/// use acutus::math::ssa;
/// use approx::assert_relative_eq;
/// assert_relative_eq!(ssa(3.0 * std::f64::consts::PI / 2.0), -std::f64::consts::FRAC_PI_2);
/// ```
#[inline]
pub fn ssa(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(TAU) - PI;
    // rem_euclid may round to exactly TAU for tiny negative inputs; keep the half-open range.
    if a >= PI { a - TAU } else { a }
}

/// Convenience: the body-frame unit vector along NED down, `R_nbᵀ e_z`.
#[inline]
pub(crate) fn down_in_body(r_nb: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(r_nb[(2, 0)], r_nb[(2, 1)], r_nb[(2, 2)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn angles() -> impl Strategy<Value = EulerZyx> {
        (-3.1f64..3.1, -1.5f64..1.5, -3.1f64..3.1).prop_map(|(roll, pitch, yaw)| EulerZyx {
            roll,
            pitch,
            yaw,
        })
    }

    proptest! {
        #[test]
        fn rotation_is_orthonormal_with_unit_determinant(e in angles()) {
            let r = Attitude::from_euler_zyx(e).r_nb();
            // Products of unit-norm entries: rounding is a few ulp.
            assert_relative_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-13);
            assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-13);
        }

        #[test]
        fn euler_quaternion_euler_round_trips(e in angles()) {
            // Pitch is kept within 1.5 rad of ±π/2 by the strategy; asin loses precision
            // near the singularity, so 1e-9 rad is the tolerance there.
            let back = Attitude::from_euler_zyx(e).euler_zyx();
            assert_relative_eq!(back.roll, e.roll, epsilon = 1e-9);
            assert_relative_eq!(back.pitch, e.pitch, epsilon = 1e-9);
            assert_relative_eq!(back.yaw, e.yaw, epsilon = 1e-9);
        }

        #[test]
        fn agrees_with_nalgebra_rotations(e in angles()) {
            let ours = Attitude::from_euler_zyx(e);
            let theirs = UnitQuaternion::from_euler_angles(e.roll, e.pitch, e.yaw);
            assert_relative_eq!(ours.r_nb(), theirs.to_rotation_matrix().into_inner(), epsilon = 1e-13);
            let v = Vector3::new(0.3, -1.2, 2.0);
            assert_relative_eq!(ours.r_nb() * v, theirs * v, epsilon = 1e-13);
        }

        #[test]
        fn quaternion_jacobian_matches_euler_rates(e in angles(), w in prop::array::uniform3(-2.0f64..2.0)) {
            // q̇ from T_q must describe the same motion as Θ̇ from T(Θ): compare a small
            // finite step of each (first-order, so the tolerance is O(h²)).
            let omega = Vector3::from(w);
            let h = 1e-6;
            let att = Attitude::from_euler_zyx(e);
            let qdot = quaternion_rate(att.wxyz()) * omega;
            let q = att.wxyz();
            let q1 = Attitude::from_wxyz([q[0] + h * qdot[0], q[1] + h * qdot[1], q[2] + h * qdot[2], q[3] + h * qdot[3]]).unwrap();
            let edot = t_euler(e) * omega;
            let e1 = EulerZyx { roll: e.roll + h * edot[0], pitch: e.pitch + h * edot[1], yaw: e.yaw + h * edot[2] };
            assert_relative_eq!(q1.r_nb(), Attitude::from_euler_zyx(e1).r_nb(), epsilon = 1e-9);
        }

        #[test]
        fn rotation_entries_are_the_textbook_forms_to_the_bit(q in prop::array::uniform4(-1.0f64..1.0)) {
            // 1 - 2(y² + z²), 2(xy - zw), ... as Fossen (2021, eq. 2.72) writes them: the
            // doubled components change no bit.
            let [w, x, y, z] = q;
            let want = Matrix3::new(
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - z * w),
                2.0 * (x * z + y * w),
                2.0 * (x * y + z * w),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - x * w),
                2.0 * (x * z - y * w),
                2.0 * (y * z + x * w),
                1.0 - 2.0 * (x * x + y * y),
            );
            prop_assert_eq!(rotation_from_wxyz(q).map(f64::to_bits), want.map(f64::to_bits));
        }

        #[test]
        fn quaternion_derivative_is_t_q_times_omega(e in angles(), w in prop::array::uniform3(-5.0f64..5.0)) {
            // The same arithmetic in the same order: equal to the bit, not just to rounding.
            let q = Attitude::from_euler_zyx(e).wxyz();
            let omega = Vector3::from(w);
            prop_assert_eq!(quaternion_derivative(q, &omega), quaternion_rate(q) * omega);
        }

        #[test]
        fn ssa_is_in_half_open_range_and_equivalent(a in -100.0f64..100.0) {
            let s = ssa(a);
            prop_assert!((-PI..PI).contains(&s));
            assert_relative_eq!(s.sin(), a.sin(), epsilon = 1e-12);
            assert_relative_eq!(s.cos(), a.cos(), epsilon = 1e-12);
        }
    }

    #[test]
    fn euler_jacobian_blocks() {
        let e = EulerZyx::from_degrees(10.0, 20.0, 30.0);
        let j = j_euler(e);
        assert_relative_eq!(
            j.fixed_view::<3, 3>(0, 0).into_owned(),
            Attitude::from_euler_zyx(e).r_nb(),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            j.fixed_view::<3, 3>(3, 3).into_owned(),
            t_euler(e),
            epsilon = 1e-15
        );
        let jq = j_quaternion(&Attitude::from_euler_zyx(e));
        assert_relative_eq!(
            jq.fixed_view::<3, 3>(0, 0).into_owned(),
            Attitude::from_euler_zyx(e).r_nb(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn vertical_attitude_is_representable() {
        let att = Attitude::from_euler_zyx(EulerZyx::from_degrees(0.0, 90.0, 0.0));
        let e = att.euler_zyx();
        assert_relative_eq!(e.pitch, PI / 2.0, epsilon = 1e-7);
        // Nose up: body x points to NED up (-z).
        assert_relative_eq!(att.r_nb() * Vector3::x(), -Vector3::z(), epsilon = 1e-12);
    }

    #[test]
    fn down_in_body_is_gravity_direction() {
        let att = Attitude::from_euler_zyx(EulerZyx::from_degrees(0.0, 30.0, 0.0));
        let d = down_in_body(&att.r_nb());
        assert_relative_eq!(d, att.r_nb().transpose() * Vector3::z(), epsilon = 1e-15);
        // Nose up 30°: gravity has a component toward the tail (-x).
        assert!(d.x < 0.0);
    }

    #[test]
    fn ssa_edges() {
        assert_relative_eq!(ssa(PI), -PI);
        assert_relative_eq!(ssa(-PI), -PI);
        assert_eq!(ssa(0.0), 0.0);
        assert!(ssa(-1e-300) < PI);
    }
}
