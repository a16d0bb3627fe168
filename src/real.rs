//! The crate's one scalar bound.

use crate::attitude::Attitude;
use nalgebra::RealField;
use num_traits::{FromPrimitive, ToPrimitive};

/// The floating-point type the whole crate is generic over (`f32` or `f64`).
///
/// `Real` is an alias for nalgebra's [`RealField`] (which supplies the elementary functions,
/// `no_std`-compatible through the `libm` feature) plus `Copy` and lossy conversion to and from
/// `f64`. It has a blanket implementation, so any type meeting the bounds is a `Real`.
///
/// Generic code in this crate calls the [`RealField`]/[`nalgebra::ComplexField`] methods
/// (`sin`, `sqrt`, `floor`, ...); do not bring `num_traits::Float` into scope alongside it, or
/// method calls become ambiguous.
///
/// # Example
/// ```
/// use pseudonoise::Real;
///
/// /// Root mean square about zero, written once for `f32` and `f64`.
/// fn rms<T: Real>(x: &[T]) -> T {
///     let sum = x.iter().fold(T::zero(), |acc, &v| acc + v * v);
///     (sum / T::of(x.len() as f64)).sqrt()
/// }
/// // (9 + 16) / 2 = 12.5 exactly in both types, and `sqrt` is correctly rounded.
/// assert_eq!(rms(&[3.0_f64, 4.0]), 12.5_f64.sqrt());
/// assert_eq!(rms(&[3.0_f32, 4.0]), 12.5_f32.sqrt());
/// ```
pub trait Real: RealField + Copy + FromPrimitive + ToPrimitive + Attitude<Self> {
    /// Converts an `f64` constant to `Self`, rounding to the nearest representable value.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// assert_eq!(f64::of(0.1), 0.1_f64);
    /// // Rounded to the nearest `f32`, as the literal `0.1_f32` is.
    /// assert_eq!(f32::of(0.1), 0.1_f32);
    /// ```
    #[inline]
    fn of(x: f64) -> Self {
        nalgebra::convert(x)
    }

    /// Converts `self` to `f64` (exact for `f32` and `f64`).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// // Widening is exact: the `f32` nearest 0.1 keeps its value, which is not the `f64` 0.1.
    /// assert_eq!(0.1_f32.as_f64(), f64::from(0.1_f32));
    /// assert_ne!(0.1_f32.as_f64(), 0.1);
    /// assert_eq!(0.1_f64.as_f64(), 0.1);
    /// ```
    #[inline]
    fn as_f64(self) -> f64 {
        // `ToPrimitive::to_f64` is total for the float types; NaN only for exotic implementors.
        self.to_f64().unwrap_or(f64::NAN)
    }

    /// Machine epsilon: the gap between 1 and the next representable value.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// assert_eq!(<f64 as Real>::epsilon(), f64::EPSILON);
    /// assert_eq!(<f32 as Real>::epsilon(), f32::EPSILON);
    /// assert!(1.0 + <f64 as Real>::epsilon() > 1.0);
    /// ```
    #[inline]
    fn epsilon() -> Self {
        <Self as approx::AbsDiffEq>::default_epsilon()
    }

    /// `true` when `self` is neither infinite nor NaN.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// assert!(1e300_f64.finite());
    /// assert!(!f64::NAN.finite());
    /// assert!(!f32::NEG_INFINITY.finite());
    /// ```
    #[inline]
    fn finite(self) -> bool {
        nalgebra::ComplexField::is_finite(&self)
    }

    /// Dekker's splitting constant `2^ceil(p/2) + 1` for a `p`-bit significand, used by the
    /// error-free product in [`crate::time`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// // 53-bit significand: 2^27 + 1; 24-bit significand: 2^12 + 1.
    /// assert_eq!(f64::split_factor(), 2f64.powi(27) + 1.0);
    /// assert_eq!(f32::split_factor(), 2f32.powi(12) + 1.0);
    /// // Dekker's split of a = 0.1 into a high part of 26 bits and an exact remainder.
    /// let a = 0.1_f64;
    /// let c = f64::split_factor() * a;
    /// let hi = c - (c - a);
    /// let lo = a - hi;
    /// assert_eq!(hi + lo, a);
    /// assert_eq!(hi.to_bits() & ((1 << 27) - 1), 0); // the low 27 significand bits of hi are zero
    /// ```
    #[inline]
    fn split_factor() -> Self {
        // epsilon = 2^(1-p): read p off the binary exponent (exact, no libm needed).
        let exponent = ((Self::epsilon().as_f64().to_bits() >> 52) & 0x7ff) as i64 - 1023;
        let bits = 1 - exponent;
        let half = (bits + 1) / 2;
        Self::of(f64::from_bits(((half + 1023) as u64) << 52) + 1.0)
    }

    /// The largest finite value of the type: `f64::MAX` and `f32::MAX` exactly.
    ///
    /// A [`RealField`] need not have a maximum (`RealField::max_value` may be `None`, e.g. for
    /// an arbitrary-precision type); such a type gets `f64::MAX` converted to it, a large finite
    /// value that the crate's range checks (periods, cadences, weights) then use as their limit.
    /// This never panics.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Real;
    /// assert_eq!(f64::max_finite(), f64::MAX);
    /// assert_eq!(f32::max_finite(), f32::MAX);
    /// assert!((f64::max_finite() * 2.0).is_infinite()); // nothing finite lies above it
    /// ```
    #[inline]
    fn max_finite() -> Self {
        Self::max_value().unwrap_or_else(|| Self::of(f64::MAX))
    }
}

impl<T: RealField + Copy + FromPrimitive + ToPrimitive + Attitude<T>> Real for T {}

/// Prints an `f64` compactly for error messages: the shortest decimal that reads back as the
/// same value, positional for `1e-4 ≤ |x| < 1e15` (and 0, ±∞, NaN), in scientific notation
/// otherwise (`1e-300`, `1.7976931348623157e308`), never a 300-digit expansion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Compact(pub(crate) f64);

impl core::fmt::Display for Compact {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        let a = x.abs();
        // Both forms are Rust's shortest round-trip representations.
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// [`Compact`] of a field borrowed by a `thiserror` message.
#[inline]
pub(crate) fn compact(x: &f64) -> Compact {
    Compact(*x)
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use alloc::string::ToString;

    /// Each expected string is the value's shortest round-trip decimal written out by hand, in
    /// the form the rule picks (positional in [1e-4, 1e15), scientific outside).
    #[test]
    fn compact_printing() {
        let cases: [(f64, &str); 14] = [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (-0.1, "-0.1"),
            (1e-4, "0.0001"),
            (9.99e-5, "9.99e-5"),
            (123456.789, "123456.789"),
            (999_999_999_999_999.0, "999999999999999"),
            (1e15, "1e15"),
            (1e-300, "1e-300"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ];
        for (x, text) in cases {
            assert_eq!(Compact(x).to_string(), text, "{x:?}");
        }
    }
}
