//! Restoring (hydrostatic) wrench g(η) from weight and buoyancy.

use nalgebra::{Matrix3, Vector3, Vector6};

/// Gravity and buoyancy: weight W acting at the centre of gravity r_g and buoyancy B at the
/// centre of buoyancy r_b (both in {b}, m, relative to o_b).
///
/// ```text
/// g(η) = - [ R_nbᵀ (f_g + f_b)                    ]     f_g = [0, 0, W]ᵀ,  f_b = [0, 0, -B]ᵀ (NED)
///          [ r_g × R_nbᵀ f_g + r_b × R_nbᵀ f_b     ]     Fossen (2021), eq. (4.6)
/// ```
/// g(η) enters on the left of the equations of motion; it depends on attitude only, through
/// the body-frame direction of NED down, `d = R_nbᵀ e_z`: `g = -[(W - B) d ; (W r_g - B r_b) × d]`.
/// Units: N and N·m.
#[derive(Debug, Clone, PartialEq)]
pub struct Restoring {
    weight_n: f64,
    buoyancy_n: f64,
    r_g_m: Vector3<f64>,
    r_b_m: Vector3<f64>,
    // -(W - B), N, and W r_g - B r_b, N·m: what g(η) multiplies d by, worked out once.
    neg_net_n: f64,
    arm_n_m: Vector3<f64>,
}

/// What a [`Restoring`] term is built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestoringParams {
    /// Weight W, N.
    pub weight_n: f64,
    /// Buoyancy B, N.
    pub buoyancy_n: f64,
    /// Centre of gravity r_g in {b}, relative to o_b, m.
    pub r_g_m: Vector3<f64>,
    /// Centre of buoyancy r_b in {b}, relative to o_b, m.
    pub r_b_m: Vector3<f64>,
}

impl Restoring {
    /// Builds the term from W (N), B (N), r_g and r_b (m, {b}).
    pub fn new(params: RestoringParams) -> Self {
        let RestoringParams {
            weight_n,
            buoyancy_n,
            r_g_m,
            r_b_m,
        } = params;
        Self {
            weight_n,
            buoyancy_n,
            r_g_m,
            r_b_m,
            neg_net_n: -(weight_n - buoyancy_n),
            arm_n_m: weight_n * r_g_m - buoyancy_n * r_b_m,
        }
    }

    /// The values it was built from.
    pub fn params(&self) -> RestoringParams {
        RestoringParams {
            weight_n: self.weight_n,
            buoyancy_n: self.buoyancy_n,
            r_g_m: self.r_g_m,
            r_b_m: self.r_b_m,
        }
    }

    /// Weight W, N.
    pub fn weight_n(&self) -> f64 {
        self.weight_n
    }

    /// Buoyancy B, N.
    pub fn buoyancy_n(&self) -> f64 {
        self.buoyancy_n
    }

    /// Centre of gravity in {b}, m.
    pub fn r_g_m(&self) -> Vector3<f64> {
        self.r_g_m
    }

    /// Centre of buoyancy in {b}, m.
    pub fn r_b_m(&self) -> Vector3<f64> {
        self.r_b_m
    }

    /// The same term with buoyancy removed (a body in air).
    pub fn without_buoyancy(&self) -> Self {
        Self::new(RestoringParams {
            buoyancy_n: 0.0,
            ..self.params()
        })
    }

    /// g(η) from the rotation matrix R_nb.
    #[inline]
    pub fn g(&self, r_nb: &Matrix3<f64>) -> Vector6<f64> {
        let d = crate::math::down_in_body(r_nb);
        let f = self.neg_net_n * d;
        let m = -self.arm_n_m.cross(&d);
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }

    /// Static trim at rest: the roll and pitch (rad) at which the restoring moment about o_b
    /// vanishes with the weight-buoyancy moment arm hanging below, i.e. the body-frame down
    /// direction parallel to `c = W r_g - B r_b`. Returns `None` when c = 0 (the vehicle is
    /// neutrally trimmed in every attitude).
    ///
    /// ```text
    /// d = c/|c| = [-sin θ, sin φ cos θ, cos φ cos θ]  →  θ = -asin(d_x),  φ = atan2(d_y, d_z)
    /// ```
    pub fn static_trim(&self) -> Option<(f64, f64)> {
        let c = self.weight_n * self.r_g_m - self.buoyancy_n * self.r_b_m;
        let n = c.norm();
        if n < 1e-12 {
            return None;
        }
        let d = c / n;
        Some((d.y.atan2(d.z), (-d.x).clamp(-1.0, 1.0).asin()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Attitude, EulerZyx};
    use approx::assert_relative_eq;

    #[test]
    fn level_body_feels_net_weight_only() {
        let r = Restoring::new(RestoringParams {
            weight_n: 77.0,
            buoyancy_n: 78.0,
            r_g_m: Vector3::zeros(),
            r_b_m: Vector3::new(0.0, 0.0, -0.02),
        });
        let g = r.g(&Matrix3::identity());
        // g is on the left of M ν̇ + … + g = τ: g_z = -(W - B) = +1 N, so the applied net force
        // -g_z = -1 N points up (z is down).
        assert_relative_eq!(
            g,
            Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            epsilon = 1e-14
        );
    }

    #[test]
    fn pendulum_restoring_moment_sign() {
        // CB above CG (bottom-heavy). Rolled to starboard by φ > 0, the righting moment on the
        // body is negative about x, so g_K = -τ_K is positive: g_K = B·BG·sin φ (Fossen eq. 4.15).
        let (w, b, bg) = (100.0, 100.0, 0.02);
        let r = Restoring::new(RestoringParams {
            weight_n: w,
            buoyancy_n: b,
            r_g_m: Vector3::zeros(),
            r_b_m: Vector3::new(0.0, 0.0, -bg),
        });
        let phi: f64 = 0.2;
        let att = Attitude::from_euler_zyx(EulerZyx {
            roll: phi,
            pitch: 0.0,
            yaw: 0.0,
        });
        let g = r.g(&att.r_nb());
        assert_relative_eq!(g[3], b * bg * phi.sin(), epsilon = 1e-12);
    }

    #[test]
    fn static_trim_of_offset_buoyancy() {
        // CB 0.02 m ahead of and 0.03 m above the CG, W ≈ B: the nose floats up.
        let r = Restoring::new(RestoringParams {
            weight_n: 1.0,
            buoyancy_n: 1.0,
            r_g_m: Vector3::zeros(),
            r_b_m: Vector3::new(0.02, 0.0, -0.03),
        });
        let (roll, pitch) = r.static_trim().unwrap();
        assert_relative_eq!(roll, 0.0, epsilon = 1e-15);
        assert_relative_eq!(pitch, (0.02f64).atan2(0.03), epsilon = 1e-12);
        // And the moment vanishes there.
        let att = Attitude::from_euler_zyx(EulerZyx {
            roll,
            pitch,
            yaw: 0.3,
        });
        let g = r.g(&att.r_nb());
        assert_relative_eq!(
            Vector3::new(g[3], g[4], g[5]),
            Vector3::zeros(),
            epsilon = 1e-14
        );
    }
}
