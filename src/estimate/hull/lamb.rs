//! Lamb's added-mass coefficients (k-factors) of a prolate spheroid in an unbounded ideal fluid.
//!
//! For a spheroid of semi-axes a (along its axis, x) and b = c, eccentricity
//! e = √(1 − b²/a²), Lamb (*Hydrodynamics*, 6th ed., 1932, §§ 114 and 373) gives
//!
//! ```text
//! α₀ = (2 (1 − e²) / e³) (½ ln((1 + e)/(1 − e)) − e)
//! β₀ = 1/e² − ((1 − e²) / (2 e³)) ln((1 + e)/(1 − e))
//! k₁ = α₀ / (2 − α₀)                                   axial:       m_11 = k₁ ρV
//! k₂ = β₀ / (2 − β₀)                                   transverse:  m_22 = m_33 = k₂ ρV
//! k′ = e⁴ (β₀ − α₀) / ((2 − e²) (2e² − (2 − e²)(β₀ − α₀)))  rotation: m_55 = m_66 = k′ I
//! ```
//!
//! with V = (4/3)π a b² and I = ρV (a² + b²)/5 the displaced fluid's moment of inertia about
//! a transverse axis through the centre. Rotation about the axis entrains no fluid (m_44 = 0).
//! A sphere (e → 0) has k₁ = k₂ = ½, k′ = 0; a needle (e → 1) k₁ → 0, k₂ → 1, k′ → 1.
//!
//! The closed forms lose digits as e → 0 (α₀ is a difference of terms of order 1/e³):
//! [`KFactors::of`] takes slender bodies only, L/d ≥ 1.01 (e ≥ 0.14), where fewer than four
//! of sixteen digits are lost.

/// Lamb's k-factors of a prolate spheroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KFactors {
    /// Axial (surge) added mass over the displaced mass.
    pub k1: f64,
    /// Transverse (sway, heave) added mass over the displaced mass.
    pub k2: f64,
    /// Rotational (pitch, yaw) added inertia over the displaced fluid's transverse inertia.
    pub k_rot: f64,
}

impl KFactors {
    /// The factors of a spheroid of length `length_m` and greatest diameter `diameter_m`
    /// (a = L/2, b = d/2), both > 0 with L/d ≥ 1.01; `None` otherwise.
    pub fn of(length_m: f64, diameter_m: f64) -> Option<Self> {
        if !(length_m.is_finite() && diameter_m > 0.0 && length_m >= 1.01 * diameter_m) {
            return None;
        }
        let ratio = diameter_m / length_m;
        let e2 = 1.0 - ratio * ratio;
        let e = e2.sqrt();
        let log = ((1.0 + e) / (1.0 - e)).ln();
        let alpha0 = 2.0 * (1.0 - e2) / (e2 * e) * (0.5 * log - e);
        let beta0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e2 * e) * log;
        let d = beta0 - alpha0;
        Some(Self {
            k1: alpha0 / (2.0 - alpha0),
            k2: beta0 / (2.0 - beta0),
            k_rot: e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peers_remus_spheroid_has_its_factors() {
        // Fossen's REMUS 100 (data/README.md, vehicles/remus100: a = 0.8 m, b = 0.095 m):
        // k₁ = 0.027036, k₂ = 0.948702, k′ = 0.850647 as the peer's code gives them (six
        // digits).
        let k = KFactors::of(1.6, 0.19).unwrap();
        assert!((k.k1 - 0.027036).abs() < 5e-7, "{k:?}");
        assert!((k.k2 - 0.948702).abs() < 5e-7, "{k:?}");
        assert!((k.k_rot - 0.850647).abs() < 5e-7, "{k:?}");
    }

    #[test]
    fn lambs_table_and_the_limits() {
        // Lamb's table (Lamb 1918, ARC R&M 623; Hydrodynamics §373), three digits at
        // a/b = 1.50, 2.99, 4.99, 9.97: the closed forms within 2e-3 (the table was computed
        // by hand; at a/b = 1.50 its k₁ is 0.0013 above them, the largest gap).
        for (ab, k1, k2, kr) in [
            (1.50, 0.305, 0.621, 0.094),
            (2.99, 0.122, 0.803, 0.465),
            (4.99, 0.059, 0.895, 0.701),
            (9.97, 0.021, 0.960, 0.883),
        ] {
            let k = KFactors::of(ab, 1.0).unwrap();
            assert!((k.k1 - k1).abs() < 2e-3, "a/b {ab}: {k:?}");
            assert!((k.k2 - k2).abs() < 2e-3, "a/b {ab}: {k:?}");
            assert!((k.k_rot - kr).abs() < 2e-3, "a/b {ab}: {k:?}");
        }
        // Towards a sphere, ½, ½ and 0 (at L/d = 1.01 within a few per cent of the limits);
        // towards a needle, 0, 1 and 1.
        let near_sphere = KFactors::of(1.01, 1.0).unwrap();
        assert!((near_sphere.k1 - 0.5).abs() < 0.01 && (near_sphere.k2 - 0.5).abs() < 0.01);
        assert!(near_sphere.k_rot < 0.01, "{near_sphere:?}");
        let needle = KFactors::of(1000.0, 1.0).unwrap();
        assert!(
            needle.k1 < 1e-4 && needle.k2 > 0.999 && needle.k_rot > 0.99,
            "{needle:?}"
        );
        assert!(KFactors::of(1.0, 1.0).is_none());
        assert!(KFactors::of(f64::NAN, 1.0).is_none());
        assert!(KFactors::of(f64::INFINITY, 1.0).is_none());
    }
}
