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
}

impl<T: RealField + Copy + FromPrimitive + ToPrimitive + Attitude<T>> Real for T {}
