//! True attitude motion: the [`AttitudeMotion`] trait, the paper's single-axis oscillation and
//! vibrations about several axes ([`MultiAxisOscillation`]).

use super::error::{self, ThreeAxisError};
use crate::attitude::{Attitude, Motion};
use crate::real::Real;
use crate::sensor::Token;
use crate::time::Time;
use crate::vibration::{Sinusoid, Vibration};
use core::marker::PhantomData;
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// `(sin x, cos x)`: Taylor series through `x⁷` and `x⁸` when `|x| ≤ 2⁻⁷` (the first omitted
/// terms, `x⁹/9!` and `x¹⁰/10!`, are below `2⁻⁸⁰` relative: far under half an ulp in `f64`), the
/// library's `sin_cos` otherwise. Vibration angles are arcseconds to milliradians, where the
/// series is several times cheaper than a libm call and agrees with it to rounding.
#[inline]
pub(crate) fn small_sin_cos<T: Real>(x: T) -> (T, T) {
    if x.abs() <= T::of(1.0 / 128.0) {
        let x2 = x * x;
        let s =
            x * (T::one() - x2 * (T::of(1.0 / 6.0) - x2 * (T::of(1.0 / 120.0) - x2 * T::of(1.0 / 5040.0))));
        let c = T::one()
            - x2 * (T::of(0.5)
                - x2 * (T::of(1.0 / 24.0) - x2 * (T::of(1.0 / 720.0) - x2 * T::of(1.0 / 40320.0))));
        (s, c)
    } else {
        x.sin_cos()
    }
}

/// The true attitude of the spacecraft as a function of time: the truth the 3-axis gyro and the
/// star trackers observe.
///
/// [`attitude`](AttitudeMotion::attitude) returns `M(t)`, the passive rotation that maps a vector's
/// GCI coordinates to its body coordinates (`v_body = M(t) * v_gci`), as an nalgebra unit
/// quaternion (see `docs/conventions.md`, "3-axis frames and rotations").
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::AttitudeMotion;
/// use pseudonoise::Time;
///
/// /// A spacecraft spinning about body z at `rate` rad/s.
/// struct Spin { rate: f64 }
/// impl AttitudeMotion<f64> for Spin {
///     fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
///         // A body turning by +α about z sees GCI vectors turn by −α.
///         UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -self.rate * t.value())
///     }
/// }
/// let m = Spin { rate: 0.1 }.attitude(Time::new(10.0));
/// let x_body = m * Vector3::x(); // GCI x seen from the body after turning 1 rad
/// assert!((x_body.y + 1.0_f64.sin()).abs() < 1e-15);
/// ```
pub trait AttitudeMotion<T: Real> {
    /// `M(t)`: GCI → body, passive, at time `t` (seconds).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AttitudeMotion, SingleAxisOscillation};
    /// use pseudonoise::{Sinusoid, Time};
    /// let a = 0.1_f64; // rad
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(a, 1.0, 0.0)?)?;
    /// // At a quarter period θ = A; by eq. 9 the GCI y axis has body coordinates (0, cos θ, −sin θ).
    /// let y_body = m.attitude(Time::new(0.25)) * Vector3::y();
    /// assert!((y_body - Vector3::new(0.0, a.cos(), -a.sin())).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    fn attitude(&self, t: Time<T>) -> UnitQuaternion<T>;

    /// `Some` when [`attitude`](AttitudeMotion::attitude) is exactly a single-tone oscillation
    /// about a fixed body axis on a constant base attitude, computed as
    /// [`SingleAxisOscillation::attitude`] computes it: the base, the axis and the tone.
    ///
    /// Residual streams use this to evaluate the truth incrementally on uniform schedules (a
    /// rotation recurrence of the tone's phase, see `docs/performance.md`) instead of calling
    /// [`attitude`](AttitudeMotion::attitude) for every sample. Crate-private: a type outside
    /// the crate cannot override it (its argument type cannot be named there), so a user's
    /// motion always takes the general path.
    #[doc(hidden)]
    #[allow(private_interfaces)]
    #[inline]
    fn single_tone_oscillation(&self, _: Token) -> Option<SingleToneOscillation<T>> {
        None
    }
}

/// A rotation is an attitude representation: perturbing `M` (GCI → body) by the small body
/// rotation `δ` gives `exp(−[δ]ₓ) · M` (the body turns by `+δ`, so GCI vectors seen from it turn
/// by `−δ`; the same convention as the 1-D `θ + δ₀`, see `docs/conventions.md`).
impl<T: Real> Attitude<T> for UnitQuaternion<T> {
    const DEGREES_OF_FREEDOM: usize = 3;
    #[inline]
    fn perturbed(self, delta: [T; 3]) -> Self {
        UnitQuaternion::from_scaled_axis(-Vector3::from(delta)) * self
    }
}

/// Every [`AttitudeMotion`] is the truth of the 3-axis sensors.
impl<T: Real, M: AttitudeMotion<T> + ?Sized> Motion<T, UnitQuaternion<T>> for M {
    #[inline]
    fn attitude_at(&self, t: Time<T>) -> UnitQuaternion<T> {
        self.attitude(t)
    }
}

/// What the single-tone fast path of the residual streams recognises: the truth is
/// `M(t) = M_osc(θ(t)) · base` with `θ(t)` = `tone` about `axis` (see [`SingleAxisOscillation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SingleToneOscillation<T: Real> {
    /// The base attitude `M_base` (GCI → body, passive).
    pub base: UnitQuaternion<T>,
    /// The oscillation axis, body coordinates.
    pub axis: Unit<Vector3<T>>,
    /// The oscillation θ(t), radians.
    pub tone: Sinusoid<T>,
}

impl<T: Real> SingleToneOscillation<T> {
    /// `M(t)` for the angle `theta = θ(t)` (rad): the same operations as
    /// [`SingleAxisOscillation::attitude`].
    #[inline]
    pub(crate) fn attitude_at_angle(&self, theta: T) -> UnitQuaternion<T> {
        oscillated(&self.axis, &self.base, theta)
    }
}

/// `from_axis_angle(axis, −θ) · base`, with the half-angle (sin, cos) by series for the small
/// angles of a vibration (see `small_sin_cos`).
#[inline]
fn oscillated<T: Real>(axis: &Unit<Vector3<T>>, base: &UnitQuaternion<T>, theta: T) -> UnitQuaternion<T> {
    let (s, c) = small_sin_cos(-theta * T::of(0.5));
    UnitQuaternion::new_unchecked(Quaternion::from_parts(c, axis.as_ref() * s)) * *base
}

impl<T: Real, M: AttitudeMotion<T> + ?Sized> AttitudeMotion<T> for &M {
    #[inline]
    fn attitude(&self, t: Time<T>) -> UnitQuaternion<T> {
        (**self).attitude(t)
    }
    #[allow(private_interfaces)]
    #[inline]
    fn single_tone_oscillation(&self, token: Token) -> Option<SingleToneOscillation<T>> {
        (**self).single_tone_oscillation(token)
    }
}

/// A constant base attitude with a single-axis oscillation θ(t) about a body axis (the paper's
/// "Simulations" model, eqs. 8–9).
///
/// `M(t) = M_osc(θ(t)) · M_base`, where `M_base` maps GCI to the (unperturbed) body frame and
/// `M_osc(θ)` is the passive rotation by θ about the body axis `a`: the body turns by +θ
/// (right-handed about `a`), so vectors' body coordinates turn by −θ. As a quaternion,
/// `M_osc(θ) = UnitQuaternion::from_axis_angle(a, −θ)`; for `a = x` its matrix is exactly eq. 9.
/// The oscillation θ(t) is any [`Vibration`], in radians.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeMotion, SingleAxisOscillation};
/// use pseudonoise::{Sinusoid, Time};
/// let theta = Sinusoid::new(1e-4_f64, 0.5, 0.0)?; // 0.1 mrad at 0.5 Hz
/// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), theta)?;
/// // At a quarter period θ = A: eq. 9's (2,3) entry is sin θ.
/// let r = m.attitude(Time::new(0.5)).to_rotation_matrix();
/// assert!((r[(1, 2)] - 1e-4_f64.sin()).abs() < 1e-18);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SingleAxisOscillation<T: Real, V> {
    base: UnitQuaternion<T>,
    axis: Unit<Vector3<T>>,
    vibration: V,
}

impl<T: Real, V: Vibration<T>> SingleAxisOscillation<T, V> {
    /// The oscillation `vibration` (rad) about the body axis `axis` (a unit vector in body
    /// coordinates) superposed on the base attitude `base` (GCI → body, passive).
    ///
    /// # Errors
    /// [`ThreeAxisError::ZeroVector`] / [`ThreeAxisError::NonUnitVector`] naming `axis` when it is
    /// not a finite unit vector (tolerance `√ε`; it is then renormalised);
    /// [`ThreeAxisError::NonUnitQuaternion`] naming `base` for a non-finite or non-unit base.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{SingleAxisOscillation, ThreeAxisError};
    /// use pseudonoise::Sinusoid;
    /// let theta = Sinusoid::new(5e-5, 0.2, 0.0)?;
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::new(0.0, 0.6, 0.8), theta)?;
    /// assert_eq!(m.axis().into_inner(), Vector3::new(0.0, 0.6, 0.8));
    /// match SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::new(1.0, 1.0, 0.0), theta) {
    ///     Err(ThreeAxisError::NonUnitVector { parameter, norm }) => {
    ///         assert_eq!(parameter, "axis");
    ///         assert!((norm - 2.0_f64.sqrt()).abs() < 1e-15);
    ///     }
    ///     other => panic!("expected NonUnitVector, got {other:?}"),
    /// }
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn new(base: UnitQuaternion<T>, axis: Vector3<T>, vibration: V) -> Result<Self, ThreeAxisError> {
        let base = error::unit_quaternion("base", base)?;
        let axis = error::unit_vector("axis", axis)?;
        Ok(Self { base, axis, vibration })
    }

    /// The base attitude `M_base` (GCI → body, passive).
    #[inline]
    pub fn base(&self) -> &UnitQuaternion<T> {
        &self.base
    }
    /// The oscillation axis in body coordinates.
    #[inline]
    pub fn axis(&self) -> &Unit<Vector3<T>> {
        &self.axis
    }
    /// The oscillation θ(t).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::SingleAxisOscillation;
    /// use pseudonoise::Sinusoid;
    /// let theta = Sinusoid::new(1e-4, 0.25, 0.0)?;
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), theta)?;
    /// assert_eq!(m.vibration(), &theta);
    /// assert_eq!(m.vibration().period(), 4.0);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn vibration(&self) -> &V {
        &self.vibration
    }
    /// θ(t) in radians: the body's rotation about [`axis`](Self::axis) away from the base attitude.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AttitudeMotion, SingleAxisOscillation};
    /// use pseudonoise::{Sinusoid, Time};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(2e-4, 1.0, 0.0)?)?;
    /// let t = Time::new(0.1);
    /// let theta = m.angle(t);
    /// assert!((theta - 2e-4 * (0.2 * core::f64::consts::PI).sin()).abs() < 1e-19); // eq. 8
    /// // The attitude is the base turned by θ about the axis.
    /// assert!((m.attitude(t).angle() - theta).abs() < 1e-19);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn angle(&self, t: Time<T>) -> T {
        self.vibration.displacement_at(t)
    }
}

impl<T: Real, V: Vibration<T>> AttitudeMotion<T> for SingleAxisOscillation<T, V> {
    #[inline]
    fn attitude(&self, t: Time<T>) -> UnitQuaternion<T> {
        oscillated(&self.axis, &self.base, self.angle(t))
    }
    #[allow(private_interfaces)]
    #[inline]
    fn single_tone_oscillation(&self, _: Token) -> Option<SingleToneOscillation<T>> {
        match self.vibration.tones() {
            Some([tone]) => Some(SingleToneOscillation { base: self.base, axis: self.axis, tone: *tone }),
            _ => None,
        }
    }
}

/// One component of a [`MultiAxisOscillation`]: a vibration `θᵢ(t)` (rad, any [`Vibration`]: a
/// [`Sinusoid`], a `MultiTone`, a user's type) about a fixed body axis `aᵢ`.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use pseudonoise::three_axis::{AxisVibration, ThreeAxisError};
/// use pseudonoise::Sinusoid;
/// let c = AxisVibration::new(Vector3::new(0.0, 0.6, 0.8), Sinusoid::new(1e-5, 3.0, 0.0)?)?;
/// assert_eq!(c.axis().into_inner(), Vector3::new(0.0, 0.6, 0.8));
/// assert!(matches!(
///     AxisVibration::new(Vector3::zeros(), Sinusoid::new(1e-5, 3.0, 0.0)?),
///     Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
/// ));
/// # Ok::<(), ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AxisVibration<T: Real, V> {
    axis: Unit<Vector3<T>>,
    vibration: V,
}

impl<T: Real, V: Vibration<T>> AxisVibration<T, V> {
    /// The vibration `vibration` (rad) about the body axis `axis` (a unit vector, body
    /// coordinates).
    ///
    /// # Errors
    /// [`ThreeAxisError::ZeroVector`] / [`ThreeAxisError::NonUnitVector`] naming `axis` when it is
    /// not a finite unit vector (tolerance `√ε`; it is then renormalised).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use pseudonoise::three_axis::{AxisVibration, ThreeAxisError};
    /// use pseudonoise::Sinusoid;
    /// let v = Sinusoid::new(1e-5_f64, 3.0, 0.0)?;
    /// // An axis typed to eight digits is accepted and renormalised ...
    /// let c = AxisVibration::new(Vector3::new(0.57735027, 0.57735027, 0.57735027), v)?;
    /// assert!((c.axis().norm() - 1.0).abs() < 1e-15);
    /// // ... a direction that is not a unit vector is refused, not silently normalised.
    /// assert!(matches!(
    ///     AxisVibration::new(Vector3::new(1.0, 1.0, 1.0), v),
    ///     Err(ThreeAxisError::NonUnitVector { parameter: "axis", .. })
    /// ));
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn new(axis: Vector3<T>, vibration: V) -> Result<Self, ThreeAxisError> {
        let axis = error::unit_vector("axis", axis)?;
        Ok(Self { axis, vibration })
    }
    /// The body axis `aᵢ`.
    #[inline]
    pub fn axis(&self) -> &Unit<Vector3<T>> {
        &self.axis
    }
    /// The vibration `θᵢ(t)` about it, radians.
    #[inline]
    pub fn vibration(&self) -> &V {
        &self.vibration
    }
}

/// A constant base attitude with vibrations about several body axes: spacecraft jitter made of
/// several tones (reaction wheels, cryocoolers, solar-array modes), each about its own axis.
///
/// **Composition.** With the components `(aᵢ, θᵢ)` the body's rotation vector away from the
/// base attitude is `φ(t) = Σᵢ θᵢ(t) aᵢ` (body axes, rad), and
///
/// `M(t) = exp(−[φ(t)]ₓ) · M_base = UnitQuaternion::from_scaled_axis(−φ(t)) · M_base`,
///
/// the passive form of the body turning by `φ` (`docs/conventions.md`, "3-axis frames and
/// rotations"). With one component this is [`SingleAxisOscillation`] (to rounding); components
/// about the same axis add their angles. The rotations of different components are *summed in
/// the rotation vector*, not composed one after the other: the result does not depend on their
/// order.
///
/// **What the gyro measures.** The body rate of this motion is `ω = J(φ) φ̇` with `J` the
/// Jacobian of the exponential map, `ω = φ̇ − ½ φ × φ̇ + O(|φ|² |φ̇|)`: not `Σ θ̇ᵢ aᵢ` when the
/// axes differ, by a term of second order in the amplitudes (relative size `≈ A/2`, A in rad:
/// 4e-5 at 15″). An ideal [`Gyro3`](super::Gyro3) reports the exact attitudes `M(t_k)`, so it
/// integrates the exact `ω` including that term, and the residuals are those of this `M(t)`;
/// the first-order prediction ([`predict_multi_axis_tracker`](super::predict_multi_axis_tracker))
/// neglects it along with the other `O(A²)` terms (docs/theory.md, "Vibration on several axes").
///
/// **Storage.** `C` is any `AsRef<[AxisVibration<T, V>]>`: a fixed-size array
/// (`[AxisVibration<T, V>; N]`, no allocation, `no_std` without `alloc`) or a `Vec` (built at run
/// time) — one type for both, as [`StarTracker`](super::StarTracker)'s catalog. All components
/// share the vibration type `V`; mix kinds through `MultiTone` (several tones about one axis)
/// or an enum of your own.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeMotion, AxisVibration, MultiAxisOscillation};
/// use pseudonoise::{Sinusoid, Time};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// // 10″ at 1 Hz about body x, 5″ at 2.5 Hz about body y.
/// let x = AxisVibration::new(Vector3::x(), Sinusoid::new(10.0 * arcsec, 1.0, 0.0)?)?;
/// let y = AxisVibration::new(Vector3::y(), Sinusoid::new(5.0 * arcsec, 2.5, 0.0)?)?;
/// let m = MultiAxisOscillation::new(UnitQuaternion::identity(), [x, y])?;
/// let t = Time::new(0.1);
/// let phi = m.rotation_vector(t);
/// assert!((phi.x - 10.0 * arcsec * (0.2 * core::f64::consts::PI).sin()).abs() < 1e-18);
/// assert!((phi.y - 5.0 * arcsec * (0.5 * core::f64::consts::PI).sin()).abs() < 1e-18);
/// // M(t) is the base turned by φ: the rotation from the base is the passive −φ.
/// assert!((m.attitude(t).scaled_axis() + phi).norm() < 1e-18);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MultiAxisOscillation<T: Real, V, C> {
    base: UnitQuaternion<T>,
    components: C,
    #[cfg_attr(feature = "serde", serde(skip))]
    vibration: PhantomData<fn() -> V>,
}

impl<T: Real, V: Vibration<T>, C: AsRef<[AxisVibration<T, V>]>> MultiAxisOscillation<T, V, C> {
    /// The components `components` (each a vibration about its body axis) superposed on the
    /// base attitude `base` (GCI → body, passive). No components is a constant attitude.
    ///
    /// # Errors
    /// [`ThreeAxisError::NonUnitQuaternion`] naming `base` for a non-finite or non-unit base
    /// (the axes were checked by [`AxisVibration::new`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AxisVibration, MultiAxisOscillation, ThreeAxisError};
    /// use pseudonoise::Sinusoid;
    /// let c = vec![AxisVibration::new(Vector3::z(), Sinusoid::new(1e-5, 0.7, 0.3)?)?];
    /// let bad = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
    /// assert!(matches!(
    ///     MultiAxisOscillation::new(bad, c.clone()),
    ///     Err(ThreeAxisError::NonUnitQuaternion { parameter: "base", .. })
    /// ));
    /// let m = MultiAxisOscillation::new(UnitQuaternion::identity(), c)?;
    /// assert_eq!(m.components().len(), 1);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn new(base: UnitQuaternion<T>, components: C) -> Result<Self, ThreeAxisError> {
        let base = error::unit_quaternion("base", base)?;
        Ok(Self { base, components, vibration: PhantomData })
    }

    /// The base attitude `M_base` (GCI → body, passive).
    #[inline]
    pub fn base(&self) -> &UnitQuaternion<T> {
        &self.base
    }

    /// The components, in the order given.
    #[inline]
    pub fn components(&self) -> &[AxisVibration<T, V>] {
        self.components.as_ref()
    }

    /// `φ(t) = Σᵢ θᵢ(t) aᵢ`: the body's rotation vector away from the base attitude (rad, body
    /// axes).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AxisVibration, MultiAxisOscillation};
    /// use pseudonoise::{Sinusoid, Time, Vibration};
    /// // Two components about the same axis add their angles; a third, about x, is orthogonal.
    /// let (a, b) = (Sinusoid::new(2e-5_f64, 1.0, 0.0)?, Sinusoid::new(1e-5, 3.0, 0.5)?);
    /// let c = Sinusoid::new(4e-5_f64, 0.2, 1.0)?;
    /// let m = MultiAxisOscillation::new(UnitQuaternion::identity(), [
    ///     AxisVibration::new(Vector3::z(), a)?,
    ///     AxisVibration::new(Vector3::z(), b)?,
    ///     AxisVibration::new(Vector3::x(), c)?,
    /// ])?;
    /// let t = Time::new(0.3);
    /// let phi = m.rotation_vector(t);
    /// assert!((phi.z - (a.displacement_at(t) + b.displacement_at(t))).abs() < 1e-20);
    /// assert!((phi.x - c.displacement_at(t)).abs() < 1e-20 && phi.y == 0.0);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn rotation_vector(&self, t: Time<T>) -> Vector3<T> {
        self.components()
            .iter()
            .fold(Vector3::zeros(), |acc, c| acc + c.axis.as_ref() * c.vibration.displacement_at(t))
    }
}

impl<T: Real, V: Vibration<T>, C: AsRef<[AxisVibration<T, V>]>> AttitudeMotion<T>
    for MultiAxisOscillation<T, V, C>
{
    #[inline]
    fn attitude(&self, t: Time<T>) -> UnitQuaternion<T> {
        // exp(−φ) as a quaternion: (cos(|φ|/2), −sin(|φ|/2) φ/|φ|), with the half-angle's
        // (sin, cos) by series for the small angles of a vibration (as `oscillated`).
        let half = self.rotation_vector(t) * T::of(0.5);
        let n = half.norm();
        if n == T::zero() {
            return self.base;
        }
        let (s, c) = small_sin_cos(n);
        UnitQuaternion::new_unchecked(Quaternion::from_parts(c, half * (-s / n))) * self.base
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sinusoid;
    use nalgebra::Matrix3;

    #[test]
    fn small_sin_cos_agrees_with_libm() {
        // Both branches and the switch at 2⁻⁷: within 2 ulps of sin_cos, either sign.
        for k in -3000..=3000 {
            let x = f64::from(k) * (1.5 / 128.0) / 3000.0;
            let (s, c) = small_sin_cos(x);
            let (ls, lc) = x.sin_cos();
            assert!((s - ls).abs() <= 2.0 * f64::EPSILON * ls.abs(), "sin {x}: {s} vs {ls}");
            assert!((c - lc).abs() <= 2.0 * f64::EPSILON, "cos {x}: {c} vs {lc}");
        }
        assert_eq!(small_sin_cos(0.0_f64), (0.0, 1.0));
    }

    #[test]
    fn x_axis_is_eq9_literally() {
        // Eq. 9 typed in from the paper, against the quaternion's matrix, identity base.
        let v = Sinusoid::new(0.3_f64, 0.17, 0.4).unwrap();
        let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).unwrap();
        for t in [0.0, 0.7, 2.9, 13.1] {
            let th = v.displacement(t);
            #[rustfmt::skip]
            let eq9 = Matrix3::new(
                1.0, 0.0, 0.0,
                0.0, th.cos(), th.sin(),
                0.0, -th.sin(), th.cos(),
            );
            let got = m.attitude(Time::new(t)).to_rotation_matrix().into_inner();
            assert!((got - eq9).abs().max() < 1e-15, "t={t}");
        }
    }

    #[test]
    fn composition_order_with_a_base() {
        // M(t) = M_osc · M_base: a GCI vector first goes to the base body frame, then turns.
        let base = UnitQuaternion::from_euler_angles(0.4_f64, -1.2, 2.5);
        let v = Sinusoid::new(0.2_f64, 1.0, 0.0).unwrap();
        let m = SingleAxisOscillation::new(base, Vector3::x(), v).unwrap();
        let t = Time::new(0.25); // θ = 0.2
        let r = Vector3::new(0.3, -0.5, 0.81).normalize();
        let vb = base * r;
        #[rustfmt::skip]
        let eq9 = Matrix3::new(
            1.0, 0.0, 0.0,
            0.0, 0.2_f64.cos(), 0.2_f64.sin(),
            0.0, -0.2_f64.sin(), 0.2_f64.cos(),
        );
        assert!((m.attitude(t) * r - eq9 * vb).norm() < 1e-15);
    }

    #[test]
    fn bad_axis_and_base() {
        let v = Sinusoid::unit(0.0_f64).unwrap();
        let id = UnitQuaternion::identity();
        assert!(matches!(
            SingleAxisOscillation::new(id, Vector3::zeros(), v),
            Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
        ));
        assert!(matches!(
            SingleAxisOscillation::new(id, Vector3::new(1.0, 1.0, 0.0), v),
            Err(ThreeAxisError::NonUnitVector { parameter: "axis", .. })
        ));
        let bad = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0));
        assert!(matches!(
            SingleAxisOscillation::new(bad, Vector3::x(), v),
            Err(ThreeAxisError::NonUnitQuaternion { parameter: "base", .. })
        ));
    }
}
