//! The crate's one scalar bound.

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
pub trait Real: RealField + Copy + FromPrimitive + ToPrimitive {
    /// Converts an `f64` constant to `Self`, rounding to the nearest representable value.
    #[inline]
    fn of(x: f64) -> Self {
        nalgebra::convert(x)
    }

    /// Converts `self` to `f64` (exact for `f32` and `f64`).
    #[inline]
    fn as_f64(self) -> f64 {
        // `ToPrimitive::to_f64` is total for the float types; NaN only for exotic implementors.
        self.to_f64().unwrap_or(f64::NAN)
    }

    /// Machine epsilon: the gap between 1 and the next representable value.
    #[inline]
    fn epsilon() -> Self {
        <Self as approx::AbsDiffEq>::default_epsilon()
    }

    /// `true` when `self` is neither infinite nor NaN.
    #[inline]
    fn finite(self) -> bool {
        nalgebra::ComplexField::is_finite(&self)
    }

    /// Dekker's splitting constant `2^ceil(p/2) + 1` for a `p`-bit significand, used by the
    /// error-free product in [`crate::time`].
    #[inline]
    fn split_factor() -> Self {
        // epsilon = 2^(1-p): read p off the binary exponent (exact, no libm needed).
        let exponent = ((Self::epsilon().as_f64().to_bits() >> 52) & 0x7ff) as i64 - 1023;
        let bits = 1 - exponent;
        let half = (bits + 1) / 2;
        Self::of(f64::from_bits(((half + 1023) as u64) << 52) + 1.0)
    }
}

impl<T: RealField + Copy + FromPrimitive + ToPrimitive> Real for T {}
