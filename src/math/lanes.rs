//! Arithmetic written once for one double or for two side by side.
//!
//! The control surfaces' in-plane evaluation is the same chain of operations for every
//! surface. Written against [`Lanes`], one source serves a single surface (`f64`) and a pair
//! ([`F64x2`]); the pair's operations are lane-wise copies of the scalar ones, which the
//! compiler packs into two-wide instructions (SSE2 on x86-64, NEON on AArch64). Every lane
//! goes through the same IEEE 754 operations in the same order as the scalar, so the results
//! are the same bit for bit: the packing changes the speed only.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// What the lane-wise code needs of its number type: the four operations, negation, a few
/// exact functions, comparisons and a select. Implemented by `f64` and [`F64x2`].
pub(crate) trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: one flag per lane.
    type Mask: Copy + Default + PartialEq + std::fmt::Debug;

    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// |x|, lane by lane.
    fn abs(self) -> Self;
    /// √x, lane by lane (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// `self <= other`, lane by lane (false where either is NaN).
    fn le(self, other: Self) -> Self::Mask;
    /// `self > other`, lane by lane (false where either is NaN).
    fn gt(self, other: Self) -> Self::Mask;
    /// `self == other`, lane by lane (false where either is NaN).
    fn eq(self, other: Self) -> Self::Mask;
    /// `a` where `m` holds, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

impl Lanes for f64 {
    type Mask = bool;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

/// Two doubles, worked on lane by lane in packed instructions (`wide::f64x2`: SSE2 on
/// x86-64, NEON on AArch64, plain arrays elsewhere). Its operations are the IEEE 754 ones of
/// each lane (negation and |x| flip and clear the sign bit, as `f64`'s do; the select is
/// bitwise), which the tests below hold bit for bit against `f64`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct F64x2(wide::f64x2);

impl F64x2 {
    /// The pair `[lane 0, lane 1]`.
    #[inline(always)]
    pub(crate) fn new(lanes: [f64; 2]) -> Self {
        Self(wide::f64x2::new(lanes))
    }

    /// The two lanes.
    #[inline(always)]
    pub(crate) fn to_array(self) -> [f64; 2] {
        self.0.to_array()
    }
}

macro_rules! lane_wise {
    ($trait:ident, $method:ident) => {
        impl $trait for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, rhs: Self) -> Self {
                Self(self.0.$method(rhs.0))
            }
        }
    };
}

lane_wise!(Add, add);
lane_wise!(Sub, sub);
lane_wise!(Mul, mul);
lane_wise!(Div, div);

impl Neg for F64x2 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(-self.0)
    }
}

impl Lanes for F64x2 {
    /// All ones in a lane that holds, all zeros elsewhere.
    type Mask = F64x2;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self(wide::f64x2::splat(x))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Self(self.0.abs())
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.sqrt())
    }
    #[inline(always)]
    fn le(self, other: Self) -> Self {
        Self(self.0.simd_le(other.0))
    }
    #[inline(always)]
    fn gt(self, other: Self) -> Self {
        Self(self.0.simd_gt(other.0))
    }
    #[inline(always)]
    fn eq(self, other: Self) -> Self {
        Self(self.0.simd_eq(other.0))
    }
    #[inline(always)]
    fn select(m: Self, a: Self, b: Self) -> Self {
        Self(m.0.bitselect(a.0, b.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every operation of the pair is the scalar one in each lane, bit for bit, NaN included.
    fn same(a: F64x2, s: [f64; 2]) -> bool {
        let a = a.to_array();
        a[0].to_bits() == s[0].to_bits() && a[1].to_bits() == s[1].to_bits()
    }

    /// A mask's lanes as flags: all ones or all zeros, nothing else.
    fn flags(m: F64x2) -> [bool; 2] {
        m.to_array().map(|x| match x.to_bits() {
            0 => false,
            u64::MAX => true,
            other => panic!("a mask lane is all ones or all zeros, got {other:#x}"),
        })
    }

    fn special() -> impl Strategy<Value = f64> {
        prop_oneof![
            any::<f64>(),
            Just(0.0),
            Just(-0.0),
            Just(f64::NAN),
            Just(-f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::MIN_POSITIVE / 4.0),
            -1e3..1e3f64,
        ]
    }

    proptest! {
        #[test]
        fn a_pair_is_two_scalars(a0 in special(), a1 in special(), b0 in special(), b1 in special()) {
            let (a, b) = (F64x2::new([a0, a1]), F64x2::new([b0, b1]));
            let lanes = |f: fn(f64, f64) -> f64| [f(a0, b0), f(a1, b1)];
            prop_assert!(same(a + b, lanes(|x, y| x + y)));
            prop_assert!(same(a - b, lanes(|x, y| x - y)));
            prop_assert!(same(a * b, lanes(|x, y| x * y)));
            prop_assert!(same(a / b, lanes(|x, y| x / y)));
            prop_assert!(same(-a, [-a0, -a1]));
            prop_assert!(same(a.abs(), [a0.abs(), a1.abs()]));
            prop_assert!(same(Lanes::sqrt(a), [a0.sqrt(), a1.sqrt()]));
            prop_assert!(same(F64x2::splat(a0), [a0, a0]));
            prop_assert_eq!(flags(a.le(b)), [a0 <= b0, a1 <= b1]);
            prop_assert_eq!(flags(a.gt(b)), [a0 > b0, a1 > b1]);
            prop_assert_eq!(flags(Lanes::eq(a, b)), [a0 == b0, a1 == b1]);
            let m = a.gt(b);
            let f = flags(m);
            let picked = [if f[0] { a0 } else { b0 }, if f[1] { a1 } else { b1 }];
            prop_assert!(same(F64x2::select(m, a, b), picked));
        }
    }
}
