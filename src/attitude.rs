//! The truth side of the sensor traits: what an attitude is ([`Attitude`]) and what a truth model
//! returns ([`Motion`]).
//!
//! One sensor implementation serves every layer because the sensor traits are generic over the
//! *attitude representation* `A`, not over the truth type: a 1-D angle (`f64` or `f32`, the
//! rotation about the vibration axis) or, in `three_axis`, a rotation (an nalgebra
//! `UnitQuaternion`). A truth model is a [`Motion<T, A>`]: every [`Vibration`] is a
//! `Motion<T, T>` (its displacement), every `three_axis::AttitudeMotion` a
//! `Motion<T, UnitQuaternion<T>>`. The two blanket implementations differ in `A`, so they can never
//! overlap, and a user's gyro written once as `impl<A: Attitude<f64>> RateSensor<f64, A> for MyGyro`
//! drives the 1-D model and the 3-axis model alike (see `docs/design.md`).

use crate::real::Real;
use crate::time::Time;
use crate::vibration::Vibration;

/// An attitude representation: a 1-D angle (`f32`, `f64`) or, in `three_axis`, a rotation.
///
/// The one operation a sensor needs to model its own errors generically is
/// [`perturbed`](Attitude::perturbed): the attitude after the body turns by a small rotation.
///
/// # Example
/// ```
/// use pseudonoise::attitude::Attitude;
/// // In 1-D only the rotation about the vibration axis (component 0) exists.
/// assert_eq!(<f64 as Attitude<f64>>::DEGREES_OF_FREEDOM, 1);
/// assert_eq!(0.25_f64.perturbed([0.5, 7.0, 7.0]), 0.75);
/// ```
pub trait Attitude<T>: Copy + PartialEq + core::fmt::Debug {
    /// Rotational degrees of freedom: 1 for an angle, 3 for a rotation.
    const DEGREES_OF_FREEDOM: usize;

    /// The attitude after the body turns by the small rotation vector `delta` (radians, body
    /// axes; a 1-D angle uses `delta[0]`, the rotation about its axis, and ignores the rest).
    ///
    /// In 1-D this is `θ + δ₀`; for a rotation `M` (GCI → body, passive) it is
    /// `exp(−[δ]ₓ) · M`, the same sign convention, so that a single-axis oscillation about body
    /// x perturbed by `[δ, 0, 0]` is the oscillation at angle `θ + δ` (see `docs/conventions.md`).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::attitude::Attitude;
    /// use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
    /// // The body turns by +0.1 rad about x: GCI vectors seen from it turn by −0.1 rad.
    /// let m = UnitQuaternion::<f64>::identity().perturbed([0.1, 0.0, 0.0]);
    /// assert!((m.scaled_axis() - Vector3::new(-0.1, 0.0, 0.0)).norm() < 1e-16);
    /// assert_eq!(1.0_f64.perturbed([0.1, 0.0, 0.0]), 1.1);
    /// ```
    #[must_use]
    fn perturbed(self, delta: [T; 3]) -> Self;
}

impl Attitude<f64> for f64 {
    const DEGREES_OF_FREEDOM: usize = 1;
    #[inline]
    fn perturbed(self, delta: [f64; 3]) -> Self {
        self + delta[0]
    }
}

impl Attitude<f32> for f32 {
    const DEGREES_OF_FREEDOM: usize = 1;
    #[inline]
    fn perturbed(self, delta: [f32; 3]) -> Self {
        self + delta[0]
    }
}

/// A truth model: the true attitude, of representation `A`, as a function of time.
///
/// Implemented for every [`Vibration`] (`A = T`, the displacement θ(t)) and, in `three_axis`,
/// for every `AttitudeMotion` (`A = UnitQuaternion<T>`). Implement those traits rather than this
/// one; sensors take `M: Motion<T, A> + ?Sized` so that they work with any truth of their
/// attitude representation.
///
/// # Example
/// ```
/// use pseudonoise::attitude::Motion;
/// use pseudonoise::{Sinusoid, Time};
/// let v = Sinusoid::unit(0.0_f64)?; // θ(t) = sin 2πt
/// let theta: f64 = v.attitude_at(Time::new(0.25));
/// assert!((theta - 1.0).abs() < 1e-15);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait Motion<T: Real, A> {
    /// The true attitude at time `t` (seconds).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::attitude::Motion;
    /// use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::SingleAxisOscillation;
    /// use pseudonoise::{Sinusoid, Time};
    /// let v = Sinusoid::new(0.2_f64, 1.0, 0.0)?;
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v)?;
    /// // The same instant through both truths: θ = 0.2 rad, and a rotation by 0.2 rad about x.
    /// let t = Time::new(0.25);
    /// let (theta, q): (f64, UnitQuaternion<f64>) = (v.attitude_at(t), m.attitude_at(t));
    /// assert!((theta - 0.2).abs() < 1e-15 && (q.angle() - 0.2).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    fn attitude_at(&self, t: Time<T>) -> A;
}

impl<T: Real, V: Vibration<T> + ?Sized> Motion<T, T> for V {
    #[inline]
    fn attitude_at(&self, t: Time<T>) -> T {
        self.displacement_at(t)
    }
}
