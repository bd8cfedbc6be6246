//! Partial immersion at the air-water surface: the submerged fraction σ of the hull and the
//! centroid of its submerged part, from an equivalent cylinder cut into slices.

use nalgebra::{Matrix3, Vector3};

/// Number of slices along the cylinder's axis.
pub const SLICES: usize = 24;

/// An equivalent cylinder of length L and radius r along body x, centred at `centre_m` (the
/// centre of buoyancy), cut into [`SLICES`] equal slices. For a body whose origin is at depth
/// z (NED) with attitude R_nb, slice i with centre c_i has its centre at depth
/// `d_i = z + (R_nb c_i)_z` and a vertical half-extent `e_i = r √(1 - n_z²) + (Δ/2)|n_z|`
/// (n = R_nb x̂: the cylinder's axis in NED, Δ = L/N the slice length). Its submerged fraction
/// is that of a disc cut at `c = clamp(d_i / e_i, -1, 1)`:
///
/// ```text
/// a(c) = (π/2 + asin c + c √(1 - c²)) / π          σ = (1/N) Σ a(c_i)
/// ȳ(c) = (2/3) (1 - c²)^{3/2} / (π a(c))           centroid of the wetted part below the centre
/// r_c  = Σ a_i (c_i + ȳ_i e_i d̂) / Σ a_i            d̂ = R_nbᵀ e_z (down, in {b})
/// ```
/// σ and r_c are continuous in depth and attitude (each a(c) is), exact for a level cylinder,
/// and a thin-slice approximation when it is tilted. Fully submerged: σ = 1 and r_c = the centre.
#[derive(Debug, Clone, PartialEq)]
pub struct Immersion {
    centre_m: Vector3<f64>,
    length_m: f64,
    radius_m: f64,
}

/// The wetted part of the hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wetted {
    /// Submerged volume fraction σ ∈ [0, 1].
    pub fraction: f64,
    /// Centroid of the submerged part in {b}, m (the centre when nothing is submerged).
    pub centroid_m: Vector3<f64>,
}

impl Immersion {
    /// A cylinder of `length_m` × `radius_m` (both > 0) along body x centred at `centre_m`.
    pub fn new(centre_m: Vector3<f64>, length_m: f64, radius_m: f64) -> Self {
        Self {
            centre_m,
            length_m,
            radius_m,
        }
    }

    /// Length and radius of the cylinder, m.
    pub fn size_m(&self) -> (f64, f64) {
        (self.length_m, self.radius_m)
    }

    /// The wetted part for the body origin at depth `z_m` with attitude `r_nb`.
    #[inline]
    pub fn wetted(&self, z_m: f64, r_nb: &Matrix3<f64>) -> Wetted {
        let down_b = Vector3::new(r_nb[(2, 0)], r_nb[(2, 1)], r_nb[(2, 2)]);
        let nz = r_nb[(2, 0)]; // z component of the body x axis in NED
        let dx = self.length_m / SLICES as f64;
        let e = (self.radius_m * (1.0 - nz * nz).max(0.0).sqrt() + 0.5 * dx * nz.abs()).max(1e-12);
        let mut sum_a = 0.0;
        let mut moment = Vector3::zeros();
        for i in 0..SLICES {
            let x = -0.5 * self.length_m + (i as f64 + 0.5) * dx;
            let c_b = self.centre_m + Vector3::new(x, 0.0, 0.0);
            let depth = z_m + down_b.dot(&c_b);
            let c = (depth / e).clamp(-1.0, 1.0);
            let s = (1.0 - c * c).max(0.0).sqrt();
            let a = (std::f64::consts::FRAC_PI_2 + c.asin() + c * s) / std::f64::consts::PI;
            if a > 0.0 {
                let ybar = 2.0 / 3.0 * s * s * s / (std::f64::consts::PI * a);
                sum_a += a;
                moment += a * (c_b + ybar * e * down_b);
            }
        }
        if sum_a <= 0.0 {
            return Wetted {
                fraction: 0.0,
                centroid_m: self.centre_m,
            };
        }
        Wetted {
            fraction: sum_a / SLICES as f64,
            centroid_m: moment / sum_a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Attitude, EulerZyx};
    use approx::assert_relative_eq;

    fn hull() -> Immersion {
        Immersion::new(Vector3::new(-0.005, 0.0, -0.03), 0.62, 0.064)
    }

    #[test]
    fn deep_dry_and_half() {
        let level = Matrix3::identity();
        let h = hull();
        let deep = h.wetted(5.0, &level);
        assert_eq!(deep.fraction, 1.0);
        assert_relative_eq!(deep.centroid_m, h.centre_m, epsilon = 1e-15);
        assert_eq!(h.wetted(-5.0, &level).fraction, 0.0);
        // Level with the axis at the waterline: half submerged, centroid 4r/(3π) below the axis.
        let half = h.wetted(0.03, &level);
        assert_relative_eq!(half.fraction, 0.5, epsilon = 1e-12);
        assert_relative_eq!(
            half.centroid_m.z,
            -0.03 + 4.0 * 0.064 / (3.0 * std::f64::consts::PI),
            epsilon = 1e-12
        );
    }

    #[test]
    fn a_vertical_cylinder_cut_between_slices_wets_whole_slices() {
        // Nose up (θ = 90°): each slice is a disc whose vertical extent is its thickness Δ, so
        // with the waterline between slices 6 and 7 (from the tail) the six lower slices are
        // wholly wet and the rest dry: σ = 6/24, and the centroid is the middle of the wetted
        // length, on the axis (a tilted slice's extent r √(1 − n_z²) + (Δ/2)|n_z| is Δ/2 here).
        let h = hull();
        assert_eq!(h.size_m(), (0.62, 0.064));
        let r = Attitude::from_euler_zyx(EulerZyx::from_degrees(0.0, 90.0, 0.0)).r_nb();
        let dx = 0.62 / SLICES as f64;
        let x_cut = -0.31 + 6.0 * dx;
        let w = h.wetted(h.centre_m.x + x_cut, &r);
        assert_relative_eq!(w.fraction, 0.25, epsilon = 1e-12);
        let expect = h.centre_m + Vector3::new(-0.31 + 3.0 * dx, 0.0, 0.0);
        assert_relative_eq!(w.centroid_m, expect, epsilon = 1e-9);
    }

    #[test]
    fn fraction_is_continuous_and_monotonic_in_depth_at_any_attitude() {
        let h = hull();
        for pitch in [0.0, 20.0, 60.0, 89.0, 90.0] {
            let r = Attitude::from_euler_zyx(EulerZyx::from_degrees(3.0, pitch, 10.0)).r_nb();
            let mut prev = h.wetted(-1.0, &r).fraction;
            for k in 1..=4000 {
                let z = -1.0 + k as f64 * 0.0005;
                let s = h.wetted(z, &r).fraction;
                // No jump: 0.5 mm of depth changes σ by far less than a slice (1/24).
                assert!(
                    s >= prev - 1e-15 && s - prev < 0.01,
                    "pitch {pitch}: σ {prev} -> {s} at z = {z}"
                );
                prev = s;
            }
            assert_eq!(prev, 1.0);
        }
    }
}
