//! The float type the algorithm runs in: `f64` or `f32`.
//!
//! With the `std` feature the functions are `std`'s; without it they are
//! `libm`'s, so the crate builds for `#![no_std]` targets.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point number: the arithmetic and the few functions the
/// stepping algorithm uses.
pub trait Real:
    Copy
    + Default
    + Debug
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    const ZERO: Self;
    const ONE: Self;
    const INFINITY: Self;
    const EPSILON: Self;
    /// The relative width of a located event's bracket, in units of the
    /// step: as narrow as the type resolves.
    const EVENT_TOL: Self;

    /// A constant of the algorithm, rounded to this type.
    fn of(x: f64) -> Self;
    /// The value as an `f64` (exact for both types).
    fn to_f64(self) -> f64;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn powf(self, e: Self) -> Self;
    fn ceil(self) -> Self;
    fn abs(self) -> Self;
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
    fn is_finite(self) -> bool;
    fn is_sign_negative(self) -> bool;
    fn min(self, other: Self) -> Self;
    fn max(self, other: Self) -> Self;
    fn clamp(self, lo: Self, hi: Self) -> Self;

    /// `+1` or `-1` by the sign bit, as `f64::signum` (zero keeps its sign).
    fn signum(self) -> Self {
        if self.is_sign_negative() {
            -Self::ONE
        } else {
            Self::ONE
        }
    }

    /// `-1`, `0` or `1` (unlike [`Real::signum`], zero maps to zero).
    fn sign(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ZERO
        }
    }

    /// A saturation sign `-1`, `0` or `1` as a number.
    fn of_sign(s: i8) -> Self {
        match s {
            1 => Self::ONE,
            -1 => -Self::ONE,
            _ => Self::ZERO,
        }
    }
}

macro_rules! real {
    ($t:ty, $tol:expr, $sqrt:ident, $exp:ident, $pow:ident, $ceil:ident, $fabs:ident, $sin:ident, $cos:ident) => {
        impl Real for $t {
            const ZERO: $t = 0.0;
            const ONE: $t = 1.0;
            const INFINITY: $t = <$t>::INFINITY;
            const EPSILON: $t = <$t>::EPSILON;
            const EVENT_TOL: $t = $tol;

            #[inline(always)]
            fn of(x: f64) -> $t {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                f64::from(self)
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                #[cfg(feature = "std")]
                return <$t>::sqrt(self);
                #[cfg(not(feature = "std"))]
                return libm::$sqrt(self);
            }
            #[inline(always)]
            fn exp(self) -> $t {
                #[cfg(feature = "std")]
                return <$t>::exp(self);
                #[cfg(not(feature = "std"))]
                return libm::$exp(self);
            }
            #[inline(always)]
            fn powf(self, e: $t) -> $t {
                #[cfg(feature = "std")]
                return <$t>::powf(self, e);
                #[cfg(not(feature = "std"))]
                return libm::$pow(self, e);
            }
            #[inline(always)]
            fn ceil(self) -> $t {
                #[cfg(feature = "std")]
                return <$t>::ceil(self);
                #[cfg(not(feature = "std"))]
                return libm::$ceil(self);
            }
            #[inline(always)]
            fn abs(self) -> $t {
                #[cfg(feature = "std")]
                return <$t>::abs(self);
                #[cfg(not(feature = "std"))]
                return libm::$fabs(self);
            }
            #[inline(always)]
            fn sin_cos(self) -> ($t, $t) {
                #[cfg(feature = "std")]
                return <$t>::sin_cos(self);
                #[cfg(not(feature = "std"))]
                return (libm::$sin(self), libm::$cos(self));
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn is_sign_negative(self) -> bool {
                <$t>::is_sign_negative(self)
            }
            #[inline(always)]
            fn min(self, other: $t) -> $t {
                <$t>::min(self, other)
            }
            #[inline(always)]
            fn max(self, other: $t) -> $t {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn clamp(self, lo: $t, hi: $t) -> $t {
                <$t>::clamp(self, lo, hi)
            }
        }
    };
}

real!(f64, 1e-13, sqrt, exp, pow, ceil, fabs, sin, cos);
real!(f32, 1e-6, sqrtf, expf, powf, ceilf, fabsf, sinf, cosf);
