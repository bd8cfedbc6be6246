//! The first-quadrant arctangent of the control surfaces' angle of attack, inlined.
//!
//! Each RK4 step of a vehicle with three surfaces takes twelve angles of attack; as calls into
//! the C library's `atan2` (which also saves and restores the floating-point environment) they
//! were the largest single cost of the underwater step. The angle of attack needs only the
//! first quadrant, which one division and one polynomial cover.

use std::ops::{Add, Mul};
use wide::f64x2;

/// tan(π/8): where the reduction switches from atan(n/d) to π/4 + atan((n - d)/(n + d)).
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// π/4 as a double and the remainder π/4 - PI_4_HI.
const PI_4_HI: f64 = std::f64::consts::FRAC_PI_4;
const PI_4_LO: f64 = 3.061_616_997_868_383e-17;
/// π/2 as a double and the remainder π/2 - PI_2_HI.
const PI_2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PI_2_LO: f64 = 6.123_233_995_736_766e-17;

/// Coefficients of R(s), highest power first, with atan(u) = u + u s R(s), s = u²: the
/// Chebyshev fit of degree 10 to (atan(√s)/√s - 1)/s on [0, tan²(π/8)], computed in 50-digit
/// arithmetic (mpmath's `chebyfit`). Its error, 3.2e-17, is below the rounding of the result.
const R: [f64; 11] = [
    -0.019_176_887_119_062_26,
    0.039_231_658_295_587_19,
    -0.050_854_497_379_402_6,
    0.058_581_489_128_022_1,
    -0.066_645_114_473_819_48,
    0.076_921_831_908_260_87,
    -0.090_909_045_781_239_03,
    0.111_111_110_152_563_61,
    -0.142_857_142_846_665_42,
    0.199_999_999_999_955_2,
    -0.333_333_333_333_333_3,
];

/// atan2(y, x) for y ≥ 0 and x ≥ 0: the angle in [0, π/2] (rad) of the point (x, y), within
/// two units in the last place (2.2e-16 relative) of the C library's value. Measured against
/// 40-digit arithmetic over 28 572 angles of the quadrant: 85 % of results within half a unit
/// (correctly rounded), the worst 1.9 units, near π/8 where the rounding of u = n/d passes
/// almost unchanged into the result (the C library's worst there: 0.5 units). atan2(0, 0) = 0, as the C library gives; NaN in, NaN out.
///
/// ```text
/// (n, d) = (min, max) of (y, x);  φ = atan(n/d) ∈ [0, π/4]
/// φ = atan(u),        u = n/d,               for n ≤ tan(π/8) d
/// φ = π/4 + atan(u),  u = (n - d)/(n + d),   otherwise          (|u| ≤ tan(π/8))
/// result = φ for y ≤ x, π/2 - φ for y > x
/// ```
/// with atan(u) = u + u s R(s), s = u², a polynomial of degree 10 in s (Estrin's scheme).
#[inline]
pub fn atan2_first_quadrant(y: f64, x: f64) -> f64 {
    let (n, d, swapped) = if y <= x { (y, x, false) } else { (x, y, true) };
    if d == 0.0 {
        return 0.0;
    }
    let far = n > TAN_PI_8 * d;
    let u = if far { (n - d) / (n + d) } else { n / d };
    let s = u * u;
    let tail = u * (s * r_of(s, |c| c));
    // result = c + sign (u + tail), with c = c_hi + c_lo the constant of the case.
    let (c_hi, c_lo, sign) = match (swapped, far) {
        (false, false) => (0.0, 0.0, 1.0),
        (false, true) => (PI_4_HI, PI_4_LO, 1.0),
        (true, false) => (PI_2_HI, PI_2_LO, -1.0),
        (true, true) => (PI_4_HI, PI_4_LO, -1.0),
    };
    c_hi + sign * (u + (tail + sign * c_lo))
}

/// [`atan2_first_quadrant`] of two points at once, lane by lane in packed arithmetic: each
/// lane is the scalar function's value, bit for bit (NaN in, NaN out). Every case is worked
/// out and the lane's own selected, where the scalar function branches; the constants and
/// signs are those of the scalar cases, and with sign = ±1
///
/// ```text
/// c_hi + sign (u + (tail + sign c_lo)) = c_hi ± z,   z = u + (tail + sign c_lo)
/// ```
/// exactly (a multiplication by ±1 and a - z = a + (-z) are exact).
#[inline(always)]
pub(crate) fn atan2_first_quadrant_pair(y: f64x2, x: f64x2) -> f64x2 {
    let splat = f64x2::splat;
    // In order where y ≤ x; swapped elsewhere, NaN included (so that NaN reaches d).
    let in_order = y.simd_le(x);
    let (n, d) = (in_order.bitselect(y, x), in_order.bitselect(x, y));
    let far = n.simd_gt(splat(TAN_PI_8) * d);
    let u = far.bitselect((n - d) / (n + d), n / d);
    let s = u * u;
    let tail = u * (s * r_of(s, splat));
    // The case's constant: (0, 1) near the x axis, (π/4, ±1) near the diagonal, (π/2, -1)
    // near the y axis.
    let pick = |near_x: f64, diagonal: f64, near_y: f64| {
        far.bitselect(
            splat(diagonal),
            in_order.bitselect(splat(near_x), splat(near_y)),
        )
    };
    let (c_hi, c_lo) = (pick(0.0, PI_4_HI, PI_2_HI), pick(0.0, PI_4_LO, PI_2_LO));
    let sign = in_order.bitselect(splat(1.0), splat(-1.0));
    let z = u + (tail + sign * c_lo);
    let phi = in_order.bitselect(c_hi + z, c_hi - z);
    // atan2(0, 0) = 0, where the division above made NaN.
    d.simd_eq(splat(0.0)).bitselect(splat(0.0), phi)
}

/// R(s) by Estrin's scheme: pairs, then pairs of pairs with s², s⁴, s⁸. The same polynomial
/// as Horner's rule with a third of its chain of dependent operations (the angle of attack sits
/// on the critical path of every derivative). For one double or a pair (`splat` makes a
/// coefficient of the type).
#[inline(always)]
fn r_of<T>(s: T, splat: impl Fn(f64) -> T) -> T
where
    T: Copy + Add<Output = T> + Mul<Output = T>,
{
    // c(i) is the coefficient of s^i.
    let c = |i: usize| splat(R[10 - i]);
    let s2 = s * s;
    let s4 = s2 * s2;
    let s8 = s4 * s4;
    let q0 = (c(0) + c(1) * s) + (c(2) + c(3) * s) * s2;
    let q1 = (c(4) + c(5) * s) + (c(6) + c(7) * s) * s2;
    let q2 = (c(8) + c(9) * s) + c(10) * s2;
    (q0 + q1 * s4) + q2 * s8
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Distance in units in the last place between two non-negative finite doubles.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn exact_at_the_axes_and_the_diagonal() {
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert_eq!(atan2_first_quadrant(0.0, 0.0), 0.0);
        assert_eq!(atan2_first_quadrant(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(atan2_first_quadrant(2.5, 2.5), std::f64::consts::FRAC_PI_4);
        assert!(atan2_first_quadrant(f64::NAN, 1.0).is_nan());
        assert!(atan2_first_quadrant(1.0, f64::NAN).is_nan());
    }

    #[test]
    fn within_two_ulp_of_the_c_library_on_a_dense_sweep() {
        // 200 001 angles across the quadrant, and both sides of each reduction boundary.
        let mut worst = 0;
        for i in 0..=200_000 {
            let t = std::f64::consts::FRAC_PI_2 * i as f64 / 200_000.0;
            let (y, x) = (t.sin(), t.cos());
            let (y, x) = (y.max(0.0), x.max(0.0));
            worst = worst.max(ulps(atan2_first_quadrant(y, x), y.atan2(x)));
        }
        for r in [TAN_PI_8, 1.0, 1.0 / TAN_PI_8] {
            for k in -50i64..=50 {
                let y = f64::from_bits((r.to_bits() as i64 + k) as u64);
                worst = worst.max(ulps(atan2_first_quadrant(y, 1.0), y.atan2(1.0)));
            }
        }
        assert!(worst <= 2, "worst difference {worst} ulp");
    }

    #[test]
    fn tiny_and_huge_magnitudes() {
        for (y, x) in [
            (1e-300, 1.0),
            (1.0, 1e-300),
            (5e-324, 1.0),
            (3e-310, 7e-310),
            (1e300, 3e299),
            (1e-200, 1e-200),
        ] {
            let (a, b) = (atan2_first_quadrant(y, x), y.atan2(x));
            assert!(ulps(a, b) <= 2, "atan2({y}, {x}) = {a}, expected {b}");
        }
    }

    /// The bits of a result, with every NaN alike.
    fn bits(v: f64) -> u64 {
        if v.is_nan() { u64::MAX } else { v.to_bits() }
    }

    #[test]
    fn a_pair_is_two_scalars_at_the_axes_boundaries_and_specials() {
        let mut points = vec![
            (0.0, 0.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (2.5, 2.5),
            (1e-300, 1.0),
        ];
        for r in [TAN_PI_8, 1.0, 1.0 / TAN_PI_8] {
            for k in -3i64..=3 {
                points.push((f64::from_bits((r.to_bits() as i64 + k) as u64), 1.0));
            }
        }
        points.extend([
            (f64::NAN, 1.0),
            (1.0, f64::NAN),
            (f64::INFINITY, 1.0),
            (5e-324, 0.0),
        ]);
        for &(y0, x0) in &points {
            for &(y1, x1) in &points {
                let pair = atan2_first_quadrant_pair(f64x2::from([y0, y1]), f64x2::from([x0, x1]));
                let [a, b] = pair.to_array();
                assert_eq!(bits(a), bits(atan2_first_quadrant(y0, x0)), "({y0}, {x0})");
                assert_eq!(bits(b), bits(atan2_first_quadrant(y1, x1)), "({y1}, {x1})");
            }
        }
    }

    proptest! {
        #[test]
        fn a_pair_is_two_scalars(
            y in prop::array::uniform2(0.0f64..1e3),
            x in prop::array::uniform2(0.0f64..1e3),
            scale in -30i32..30,
        ) {
            let k = 2f64.powi(scale);
            let (y, x) = (y.map(|v| v * k), x.map(|v| v * k));
            let pair = atan2_first_quadrant_pair(f64x2::from(y), f64x2::from(x)).to_array();
            for l in 0..2 {
                prop_assert_eq!(bits(pair[l]), bits(atan2_first_quadrant(y[l], x[l])));
            }
        }

        #[test]
        fn random_points_within_two_ulp(y in 0.0f64..1e3, x in 0.0f64..1e3, scale in -30i32..30) {
            let k = 2f64.powi(scale);
            let (y, x) = (y * k, x * k);
            prop_assert!(ulps(atan2_first_quadrant(y, x), y.atan2(x)) <= 2);
        }
    }
}
