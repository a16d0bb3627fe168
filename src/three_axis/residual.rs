//! Star-tracker residuals against an attitude estimate, streaming, with per-axis statistics.

use super::data::{GyroSample3, StarObservation};
use super::error::{self, ThreeAxisError};
use super::motion::{AttitudeMotion, SingleToneOscillation};
use super::propagation::{propagate_rotation, propagate_rotation_stencil, small_scaled_axis};
use super::tracker::{Exposure, StarSensor, arcsec_per_rad};
use crate::error::Error;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::residual::Span;
use crate::sensor::{RateSensor, Schedule, Token};
use crate::stats::Summary;
use crate::time::Time;
use crate::vibration::Sinusoid;
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector2, Vector3};

/// A source of estimated attitudes `M̂(t)` (GCI → body, passive) to predict star observations
/// from: the gyro-propagated attitude here, an estimator's solution later.
///
/// The residual stream calls [`attitude`](AttitudeEstimate::attitude) with non-decreasing times
/// (the exposure tags of one tracker, in order), so implementations may keep a cursor or cache;
/// `&mut self` allows it.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Schedule, Sinusoid, Span, Time};
/// /// A perfect estimator: the truth itself.
/// struct Oracle<M>(M);
/// impl<M: AttitudeMotion<f64>> AttitudeEstimate<f64> for Oracle<M> {
///     fn attitude(&mut self, t: Time<f64>) -> UnitQuaternion<f64> {
///         self.0.attitude(t)
///     }
/// }
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.3, 0.0)?)?;
/// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
/// let s = star_residuals(&m, &tracker, Oracle(&m), Span::first(200))?.summary();
/// // No pseudonoise: the residuals are rounding, far below a micro-arcsecond.
/// assert!(s.focal_plane.iter().all(|a| a.rms().unwrap_or(1.0) < 1e-6));
/// # Ok::<(), ThreeAxisError>(())
/// ```
pub trait AttitudeEstimate<T: Real> {
    /// The estimated attitude at time `t` (seconds).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
    /// let a = 1e-4; // rad, θ(t) = A sin(2π t)
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(a, 1.0, 0.0)?)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let mut est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    /// // Halfway between the samples at θ = 0 and θ = A, eq. 4 expects A/2; the truth is A sin(π/4),
    /// // so the estimate is off by the 1-D pseudonoise p = A(√2/2 − 1/2) (eq. 2).
    /// let t = Time::new(0.125);
    /// let p = a * (0.5_f64.sqrt() - 0.5);
    /// assert!((est.attitude(t).angle_to(&m.attitude(t)) - p).abs() < 1e-15);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T>;

    /// Checks that the estimate can be evaluated at every time in `[first, last]`. The default
    /// accepts every span.
    ///
    /// # Errors
    /// Implementation-defined; [`GyroPropagated`] returns [`Error::InsufficientGyroData`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Error, Propagation, Schedule, Sinusoid, Time};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0)?)?;
    /// // Ten gyro samples: t = 0, 0.25, …, 2.25 s.
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?.with_count(10)?).with_reference(0.0)?;
    /// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    /// assert!(est.check_coverage(Time::new(0.0), Time::new(2.0)).is_ok());
    /// // Interpolating at 3 s needs samples after the last one.
    /// let late = est.check_coverage(Time::new(0.0), Time::new(3.0));
    /// assert!(matches!(late, Err(ThreeAxisError::Model(Error::InsufficientGyroData { .. }))));
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        let _ = (first, last);
        Ok(())
    }

    /// Crate-private fast-path switch: `Some((truth, schedule, mode))` only for
    /// [`GyroPropagated::exact`] on a crate gyro that samples the single-tone `truth` exactly.
    /// Cannot be overridden outside the crate (its argument type cannot be named there).
    #[doc(hidden)]
    #[allow(private_interfaces)]
    #[inline]
    fn exact_single_tone_gyro(
        &self,
        _: Token,
    ) -> Option<(SingleToneOscillation<T>, Schedule<T>, Propagation)> {
        None
    }
}

impl<T: Real, E: AttitudeEstimate<T> + ?Sized> AttitudeEstimate<T> for &mut E {
    #[inline]
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T> {
        (**self).attitude(t)
    }
    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        (**self).check_coverage(first, last)
    }
    #[allow(private_interfaces)]
    #[inline]
    fn exact_single_tone_gyro(
        &self,
        token: Token,
    ) -> Option<(SingleToneOscillation<T>, Schedule<T>, Propagation)> {
        (**self).exact_single_tone_gyro(token)
    }
}

/// The paper's reference estimate ("a perfect filter with zero sensor weight"): the attitude
/// propagated with a gyro's samples alone.
///
/// `M̂(t) = R(t) · E`, where `R(t)` is [`propagate_rotation`] on the two gyro samples (the
/// attitudes [`RateSensor::sample`] reports: the truth at the gyro instants for an ideal gyro)
/// that [`Schedule::sample_indices`] selects for `t` (interpolation between the bracketing
/// samples or extrapolation from the last two) and `E` a constant starting-attitude error
/// (identity for [`exact`](GyroPropagated::exact)). The two samples in use are cached, so each
/// gyro sample is evaluated once while the times advance. Any [`RateSensor`] of rotations works,
/// a user's gyro included.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
/// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0)?)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
/// let mut est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
/// // Exact at a gyro sample, off by the pseudonoise in between.
/// assert!(est.attitude(Time::new(0.25)).angle_to(&m.attitude(Time::new(0.25))) < 1e-18);
/// assert!(est.attitude(Time::new(0.3)).angle_to(&m.attitude(Time::new(0.3))) > 1e-6);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Debug)]
pub struct GyroPropagated<T: Real, M, G> {
    motion: M,
    gyro: G,
    mode: Propagation,
    initial_error: UnitQuaternion<T>,
    cache: Option<(GyroSample3<T>, GyroSample3<T>)>,
    /// What the single-tone fast path of [`star_residuals`] needs: set by [`Self::exact`] for a
    /// crate gyro that samples the truth exactly, on a single-tone truth.
    single_tone: Option<(SingleToneOscillation<T>, Schedule<T>)>,
}

impl<T, M, G> GyroPropagated<T, M, G>
where
    T: Real,
    M: AttitudeMotion<T>,
    G: RateSensor<T, UnitQuaternion<T>>,
{
    /// The estimate propagated from `gyro`'s samples of the truth `motion` by `mode`, with a
    /// constant error `initial_error` in the starting attitude: `M̂(t) = R(t) · initial_error`,
    /// `R(t)` the propagated gyro attitude (identity `initial_error`: [`exact`](Self::exact)).
    ///
    /// # Errors
    /// [`ThreeAxisError::NonUnitQuaternion`] naming `initial_error`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0)?)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// // Start 10 µrad off about z: the error is carried along unchanged.
    /// let off = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1e-5);
    /// let mut est = GyroPropagated::new(&m, gyro, Propagation::Interpolate, off)?;
    /// let t = Time::new(0.5); // a gyro sample: no pseudonoise
    /// assert!((est.attitude(t).angle_to(&m.attitude(t)) - 1e-5_f64).abs() < 1e-15);
    /// let bad = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
    /// let refused = GyroPropagated::new(&m, gyro, Propagation::Interpolate, bad);
    /// assert!(matches!(refused, Err(ThreeAxisError::NonUnitQuaternion { parameter: "initial_error", .. })));
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn new(
        motion: M,
        gyro: G,
        mode: Propagation,
        initial_error: UnitQuaternion<T>,
    ) -> Result<Self, ThreeAxisError> {
        let initial_error = error::unit_quaternion("initial_error", initial_error)?;
        Ok(Self { motion, gyro, mode, initial_error, cache: None, single_tone: None })
    }

    /// The paper's case: the attitude propagated from `gyro`'s samples alone, which start from
    /// the exact truth ("a perfect filter with zero sensor weight"). Any [`RateSensor`] of
    /// rotations works, a user's gyro included.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
    /// let a = 1e-4; // rad, θ(t) = A sin(2π t)
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(a, 1.0, 0.0)?)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let mut est = GyroPropagated::exact(&m, gyro, Propagation::Extrapolate);
    /// // At 0.375 s the last two samples are θ(0) = 0 and θ(0.25) = A: eq. 4 extrapolates to 1.5 A,
    /// // the truth is A sin(3π/4), so the error is |p| = A(1.5 − √2/2).
    /// let t = Time::new(0.375);
    /// let p = a * (1.5 - 0.5_f64.sqrt());
    /// assert!((est.attitude(t).angle_to(&m.attitude(t)) - p).abs() < 1e-15);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn exact(motion: M, gyro: G, mode: Propagation) -> Self {
        let single_tone = if gyro.samples_truth_exactly(Token) {
            motion.single_tone_oscillation(Token).map(|o| (o, *gyro.schedule()))
        } else {
            None
        };
        Self { motion, gyro, mode, initial_error: UnitQuaternion::identity(), cache: None, single_tone }
    }

    /// The propagation mode.
    pub fn mode(&self) -> Propagation {
        self.mode
    }

    /// The constant starting-attitude error (identity for [`exact`](Self::exact)).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(1e-4_f64, 1.0, 0.0)?)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let off = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 2e-6);
    /// let est = GyroPropagated::new(&m, gyro, Propagation::Interpolate, off)?;
    /// assert!((est.initial_error().angle() - 2e-6).abs() < 1e-20);
    /// assert_eq!(GyroPropagated::exact(&m, gyro, Propagation::Interpolate).initial_error().angle(), 0.0);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn initial_error(&self) -> &UnitQuaternion<T> {
        &self.initial_error
    }

    #[inline]
    fn samples(&mut self, k0: i64) -> (GyroSample3<T>, GyroSample3<T>) {
        let sample = |k: i64| {
            let s = self.gyro.sample(&self.motion, k);
            GyroSample3 { index: s.index, time: s.time, rotation: s.angle }
        };
        let pair = match self.cache {
            Some((a, b)) if a.index == k0 => (a, b),
            Some((_, b)) if b.index == k0 => (b, sample(k0.saturating_add(1))),
            _ => (sample(k0), sample(k0.saturating_add(1))),
        };
        self.cache = Some(pair);
        pair
    }
}

impl<T, M, G> AttitudeEstimate<T> for GyroPropagated<T, M, G>
where
    T: Real,
    M: AttitudeMotion<T>,
    G: RateSensor<T, UnitQuaternion<T>>,
{
    #[inline]
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T> {
        if !self.mode.is_linear() {
            let (first, n) = self.gyro.schedule().stencil(self.mode, t);
            let mut stencil =
                [GyroSample3 { index: first, time: t, rotation: UnitQuaternion::identity() }; 4];
            for (i, slot) in stencil.iter_mut().enumerate().take(n) {
                let s = self.gyro.sample(&self.motion, first.saturating_add(i as i64));
                *slot = GyroSample3 { index: s.index, time: s.time, rotation: s.angle };
            }
            return propagate_rotation_stencil(&stencil[..n], t) * self.initial_error;
        }
        let (k0, _) = self.gyro.schedule().sample_indices(self.mode, t);
        let (s0, s1) = self.samples(k0);
        propagate_rotation(&s0, &s1, t) * self.initial_error
    }

    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        let gs = self.gyro.schedule();
        if !self.mode.is_linear() {
            for t in [first, last] {
                crate::residual::check_stencil_at(gs, self.mode, t)?;
            }
            return Ok(());
        }
        for t in [first, last] {
            let (k0, k1) = gs.sample_indices(self.mode, t);
            // As for the 1-D residuals: an unbounded schedule still has only i64 indices and
            // finite times, so the chosen samples must exist, be finite and reach `t`.
            let finite = gs.tag(k0).value().finite() && gs.tag(k1).value().finite();
            let reached = finite
                && match self.mode {
                    Propagation::Interpolate => gs.tag(k0).le(t) && t.le(gs.tag(k1)),
                    Propagation::Extrapolate => gs.tag(k1).le(t) && !gs.tag(k1.saturating_add(1)).le(t),
                    // Returned above.
                    Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => true,
                };
            if !(gs.contains(k0) && gs.contains(k1)) {
                return Err(Error::InsufficientGyroData { mode: self.mode, time: t.value().as_f64() }.into());
            }
            if gs.count().is_none() && !reached {
                let (time, interval) = (t.value().as_f64(), gs.interval().as_f64());
                return Err(Error::OutOfReach { time, interval }.into());
            }
        }
        Ok(())
    }

    #[allow(private_interfaces)]
    #[inline]
    fn exact_single_tone_gyro(
        &self,
        _: Token,
    ) -> Option<(SingleToneOscillation<T>, Schedule<T>, Propagation)> {
        self.single_tone.map(|(o, s)| (o, s, self.mode))
    }
}

/// One star residual: an observation, its prediction from an estimated attitude, and their
/// difference as two focal-plane angles. The one residual type of the crate: [`star_residuals`]
/// streams it against any [`AttitudeEstimate`], and the estimators of
/// [`estimation`](crate::estimation) report it for the data they fit.
///
/// The simulation knows more than the data: [`exposure`](Self::exposure) and
/// [`attitude_error_arcsec`](Self::attitude_error_arcsec) are `Some` for the residuals of
/// [`star_residuals`] and `None` for an estimator's (its data carry no exposure index and no
/// truth).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let a = 10.0; // arcsec; θ(t) = A sin(2π t)
/// let base = UnitQuaternion::identity();
/// let vib = Sinusoid::new(a * core::f64::consts::PI / 648_000.0, 1.0, 0.0)?;
/// let m = SingleAxisOscillation::new(base, Vector3::x(), vib)?;
/// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.125, 1.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
/// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
/// // Star 0 sits on the boresight; exposure 0 is at 0.125 s, halfway between gyro samples at
/// // θ = 0 and θ = A: the 1-D pseudonoise is p = A(√2/2 − 1/2) (eqs. 2–4).
/// let r = star_residuals(&m, &tracker, est, Span::first(1))?.next().ok_or("no residual")?;
/// let p = a * (0.5_f64.sqrt() - 0.5);
/// assert_eq!((r.exposure, r.observation.star), (Some(0), 0));
/// // Rounding of unit vectors (~1e-16 rad ≈ 2e-11″) sets the tolerance.
/// assert!((r.attitude_error_arcsec.ok_or("no truth")?.x - p).abs() < 1e-9); // e_x: the 1-D pseudonoise
/// assert!((r.residual_arcsec.y - p).abs() < 1e-9); // tracker 0 is perturbed on its y angle
/// assert!(r.residual_arcsec.x.abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StarResidual<T: Real> {
    /// The observation (tracker-frame measured direction, GCI reference, time tag, ids).
    pub observation: StarObservation<T>,
    /// Exposure index `j` in the tracker schedule (`None` for an estimator's residual).
    pub exposure: Option<i64>,
    /// The predicted tracker-frame direction `A · M̂(t) · r` (unit norm).
    pub predicted: Unit<Vector3<T>>,
    /// Observed minus predicted [`focal_plane_angles`](super::focal_plane_angles), arcseconds:
    /// `(atan2(x, z)_obs − atan2(x, z)_pred, atan2(y, z)_obs − atan2(y, z)_pred)` (wrapped to
    /// `(−π, π]` rad should a prediction fall behind the tracker, `z ≤ 0`).
    pub residual_arcsec: Vector2<T>,
    /// The attitude error of the exposure in body axes, arcseconds: the body rotation vector `e`
    /// that turns the estimated attitude into the true one, `M(t) = exp(−e) · M̂(t)`, i.e.
    /// `e = −log(M(t) · M̂(t)ᵀ)`. For an oscillation about body x, `e_x` is the 1-D pseudonoise.
    /// `None` for an estimator's residual (the truth is not in the data).
    pub attitude_error_arcsec: Option<Vector3<T>>,
}

/// `focal_plane_angles(m) − focal_plane_angles(p)`, each component computed as one `atan2` of
/// the two directions' projections (the argument of `(z_m + i x_m)·conj(z_p + i x_p)`), which
/// avoids cancelling two large angles and halves the `atan2` calls. Equal to the plain difference
/// whenever both directions are in front of the tracker (`z > 0`), wrapped to `(−π, π]` otherwise.
#[inline]
fn focal_plane_difference<T: Real>(m: &Vector3<T>, p: &Vector3<T>) -> Vector2<T> {
    Vector2::new(
        small_atan2(m.x * p.z - m.z * p.x, m.z * p.z + m.x * p.x),
        small_atan2(m.y * p.z - m.z * p.y, m.z * p.z + m.y * p.y),
    )
}

/// `atan2(y, x)`, by its Taylor series `r − r³/3 + r⁵/5` (`r = y/x`) when `x > 0` and
/// `|r| ≤ 2⁻¹⁰`, the usual case of a residual (arcseconds are ~5e-6 rad), `atan2` otherwise.
/// The first omitted term is `r⁷/7 ≤ 2⁻⁶⁰·r/7`, far below half an ulp of the result in `f64`
/// and `f32`, so the two branches agree to rounding; the series costs one division instead of
/// a libm call (about half of the stream's time before this change, `docs/performance.md`).
#[inline]
pub(crate) fn small_atan2<T: Real>(y: T, x: T) -> T {
    if x > T::zero() && y.abs() <= x * T::of(1.0 / 1024.0) {
        let r = y / x;
        let r2 = r * r;
        r + r * r2 * (r2 * T::of(0.2) - T::of(1.0 / 3.0))
    } else {
        y.atan2(x)
    }
}

/// Steps of a [`GridTone`] recurrence between exact re-anchorings. Each rotation adds a few ulps
/// to (sin, cos); 512 steps keep the drift near 1e-13 of the amplitude in `f64`, as in the 1-D
/// stream (test `single_tone_stream_matches_the_general_path`).
const REANCHOR: u32 = 512;

/// Index jumps up to this many grid steps are taken by repeated rotation; longer jumps re-anchor.
const MAX_JUMP: i64 = 32;

/// `(sin, cos)` of `2π·x` for `x` in cycles, reduced to `[−½, ½]` first (as the crate's direct
/// evaluation, `Sinusoid::displacement_at`, does).
#[inline]
fn sin_cos_cycles<T: Real>(x: T) -> (T, T) {
    let r = x - x.round();
    (r * T::two_pi()).sin_cos()
}

/// `(sin, cos)` of a tone's phase at the grid instants `schedule.time(n)` of a uniform schedule:
/// the exact phase (double-double time, exact reduction) at an anchor, then a rotation by the
/// exactly reduced phase step per grid step (4 multiplications instead of a phase reduction and
/// a `sin`), re-anchored every [`REANCHOR`] steps and on any backward or long jump.
#[derive(Clone, Copy, Debug)]
struct GridTone<T> {
    tone: Sinusoid<T>,
    schedule: Schedule<T>,
    /// `(sin δ, cos δ)`, δ the phase advance of one grid step.
    step: (T, T),
    n: i64,
    s: T,
    c: T,
    /// Steps left before the next exact anchor; 0 forces one.
    left: u32,
}

impl<T: Real> GridTone<T> {
    fn new(tone: Sinusoid<T>, schedule: Schedule<T>) -> Self {
        // Error-free product of frequency and interval, so a long interval loses no digits.
        let (p, e) = crate::time::two_prod(tone.frequency(), schedule.interval());
        // An overflowing product of finite floats is a whole number of cycles (see
        // `Time::cycles_fraction`): no fraction, where `inf − round(inf)` would be NaN.
        let step = sin_cos_cycles(if p.finite() { (p - p.round()) + e } else { T::zero() });
        Self { tone, schedule, step, n: 0, s: T::zero(), c: T::one(), left: 0 }
    }

    /// `(sin, cos)` of the phase at grid point `n`; moves the state there.
    #[inline]
    fn at(&mut self, n: i64) -> (T, T) {
        let d = n.wrapping_sub(self.n);
        if self.left > 0 && (0..=MAX_JUMP).contains(&d) && d as u32 <= self.left {
            let (sd, cd) = self.step;
            for _ in 0..d {
                let s = self.s * cd + self.c * sd;
                self.c = self.c * cd - self.s * sd;
                self.s = s;
            }
            self.left -= d as u32;
        } else {
            (self.s, self.c) = sin_cos_cycles(self.tone.phase_cycles_at(self.schedule.time(n)));
            self.left = REANCHOR;
        }
        self.n = n;
        (self.s, self.c)
    }

    /// `sin` of the phase at grid point `n + 1` (the state stays at `n`).
    #[inline]
    fn next_sin(&self) -> T {
        self.s * self.step.1 + self.c * self.step.0
    }
}

/// The fast path of [`StarResiduals`]: the truth is a single-tone oscillation about a fixed body
/// axis ([`AttitudeMotion::single_tone_oscillation`]) and the estimate the exact propagation of
/// an ideal gyro sampling that same truth ([`AttitudeEstimate::exact_single_tone_gyro`]), in
/// `f64` or wider. Every rotation is then about the one axis, so the whole exposure is computed
/// from angles: θ at the exposure and at the two gyro samples from [`GridTone`] recurrences,
/// the propagated angle θ̂ by eq. 4 (from the nearer sample, as [`propagate_rotation`]), the
/// attitudes `M_osc(θ)·M_base`, `M_osc(θ̂)·M_base` as [`SingleAxisOscillation`] forms them, and
/// the attitude error `(θ − θ̂)·axis`: no quaternion logarithm or exponential, one true-attitude
/// formula per exposure instead of three phase reductions and `sin` calls. Equal to the general
/// path to rounding.
///
/// [`SingleAxisOscillation`]: super::SingleAxisOscillation
#[derive(Clone, Copy, Debug)]
struct SingleTone<T: Real> {
    truth: SingleToneOscillation<T>,
    gyro_schedule: Schedule<T>,
    mode: Propagation,
    exposures: GridTone<T>,
    gyro: GridTone<T>,
}

impl<T: Real> SingleTone<T> {
    fn new<M, E>(motion: &M, estimate: &E, schedule: &Schedule<T>) -> Option<Self>
    where
        M: AttitudeMotion<T>,
        E: AttitudeEstimate<T>,
    {
        // Double precision or better: in f32 the recurrence's rounding would show.
        if T::epsilon().as_f64() > 2.3e-16 {
            return None;
        }
        let truth = motion.single_tone_oscillation(Token)?;
        let (sampled, gyro_schedule, mode) = estimate.exact_single_tone_gyro(Token)?;
        // The angle-only path implements eq. 4's two-sample line; the higher-order schemes take
        // the general path.
        if sampled != truth || !mode.is_linear() {
            return None;
        }
        Some(Self {
            truth,
            gyro_schedule,
            mode,
            exposures: GridTone::new(truth.tone, *schedule),
            gyro: GridTone::new(truth.tone, gyro_schedule),
        })
    }

    /// The gyro pair `(k₀, k₀ + 1)` that [`Schedule::sample_indices`] selects at `time`, with
    /// the two samples' tags: the same indices, with each tag computed once (the general
    /// route evaluates the tags of `k₀` and `k₀ + 1` in the search, again for the
    /// interpolation's end-of-schedule test and again for eq. 4; each is an error-free
    /// double-double product). When the float guess `⌊(t − start)/interval⌋` brackets `time` (it
    /// does but for indices beyond 2⁵³ or pathological input, where the search would move it),
    /// the search's first step accepts it as is; otherwise the general search decides.
    #[inline]
    fn gyro_pair(&self, time: Time<T>) -> (i64, Time<T>, Time<T>) {
        let gs = &self.gyro_schedule;
        let x = (time.since(Time::new(gs.start())) / gs.interval()).as_f64();
        // Far inside the i64 range, so that `k ± 1` cannot overflow; there `⌊x⌋` is the
        // truncation, less one when that is above `x` (exact: a truncated float converts to and
        // from i64 exactly), the index `last_tag_at_or_before` starts from, without a libm
        // `floor` call.
        if x.abs() < 4.0e18 {
            let t = x as i64;
            let k = if (t as f64) > x { t - 1 } else { t };
            let (tk, tk1) = (gs.tag(k), gs.tag(k + 1));
            if tk.le(time) && !tk1.le(time) {
                match self.mode {
                    // At a sample's own tag at the end of a bounded schedule interpolation
                    // takes the previous pair: left to the general route below.
                    Propagation::Interpolate if tk != time || gs.contains(k + 1) => return (k, tk, tk1),
                    Propagation::Extrapolate => return (k - 1, gs.tag(k - 1), tk),
                    _ => {}
                }
            }
        }
        let (k0, k1) = gs.sample_indices(self.mode, time);
        (k0, gs.tag(k0), gs.tag(k1))
    }

    /// Exposure `j` of a tracker on `schedule` (the schedule this state was built for), the
    /// estimated attitude at its tag and the attitude error in arcseconds.
    #[inline]
    fn exposure(&mut self, schedule: &Schedule<T>, j: i64) -> (Exposure<T>, UnitQuaternion<T>, Vector3<T>) {
        let amplitude = self.truth.tone.amplitude();
        let time = schedule.tag(j);
        let theta = amplitude * self.exposures.at(j).0;
        let (k0, t0, t1) = self.gyro_pair(time);
        let th0 = amplitude * self.gyro.at(k0).0;
        let th1 = amplitude * self.gyro.next_sin();
        let (dt, a, b) = (t1.since(t0), time.since(t0), time.since(t1));
        let d = th1 - th0;
        let theta_hat = if a.abs() <= b.abs() { th0 + d * (a / dt) } else { th1 + d * (b / dt) };
        let exposure = Exposure { index: j, time, attitude: self.truth.attitude_at_angle(theta) };
        let error = self.truth.axis.as_ref() * ((theta - theta_hat) * arcsec_per_rad::<T>());
        (exposure, self.truth.attitude_at_angle(theta_hat), error)
    }
}

/// An iterator over the star residuals of one tracker's exposures in a span: every observed star
/// of exposure `j`, in catalog order, then exposure `j + 1`. O(1) memory, no allocation.
///
/// Built by [`star_residuals`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
/// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
/// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
/// let exposures: Vec<i64> = star_residuals(&m, &tracker, est, Span::first(10))?.filter_map(|r| r.exposure).collect();
/// // Five stars per exposure, exposure by exposure.
/// assert_eq!(exposures.len(), 50);
/// assert!(exposures.iter().enumerate().all(|(i, &j)| j == (i / 5) as i64));
/// # Ok::<(), ThreeAxisError>(())
/// ```
#[derive(Clone, Debug)]
pub struct StarResiduals<'a, T: Real, M, S: StarSensor<T> + ?Sized, E> {
    motion: M,
    tracker: &'a S,
    estimate: E,
    next: i64,
    last: i64,
    done: bool,
    current: Option<Current<T, S::Stars<'a>>>,
    /// The incremental truth and estimate, when the stream qualifies (see [`SingleTone`]).
    single_tone: Option<SingleTone<T>>,
    /// The tracker's exposures are the truth at the exposure instants (a crate tracker).
    exact_tracker: bool,
}

/// The exposure being iterated over.
#[derive(Clone, Debug)]
struct Current<T: Real, O> {
    observations: O,
    exposure: i64,
    /// `A · M̂(t)`: GCI → tracker at the estimated attitude, as a rotation matrix (one
    /// matrix–vector product per star instead of a quaternion rotation).
    to_tracker: Matrix3<T>,
    attitude_error_arcsec: Vector3<T>,
}

/// The residuals of `tracker`'s star observations of the truth `motion` over the exposures of
/// `span`, predicted from `estimate`.
///
/// # Errors
/// [`Error::EmptySpan`], [`Error::InvertedSpan`] or [`Error::OutsideSchedule`] (wrapped in
/// [`ThreeAxisError::Model`]) for a span that selects no exposure or one the tracker's schedule
/// lacks; whatever [`AttitudeEstimate::check_coverage`] refuses (for [`GyroPropagated`] on a
/// bounded gyro schedule, [`Error::InsufficientGyroData`]; on an unbounded one that cannot reach
/// an exposure, [`Error::OutOfReach`]).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(15.0 * arcsec, 1.0 / 6.0, 0.0)?)?;
/// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 1.37)?).with_reference(0.0)?;
/// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
/// let s = star_residuals(&m, &tracker, est, Span::first(1000))?.summary();
/// assert_eq!(s.focal_plane[1].count(), 5000);
/// // Cadence 1.37 s / 6 s ≈ 0.23: the closed form (docs/theory.md) gives std ≈ 0.126 A ≈ 1.9″ on
/// // tracker y (axis 1), the direction of motion; the other axis gets ≲ ρ²/2 of it.
/// let (on, off) = (s.focal_plane[1].std().unwrap(), s.focal_plane[0].std().unwrap());
/// assert!(on > 1.7 && on < 2.1, "{on}");
/// assert!(off < 2e-3 * on);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
pub fn star_residuals<'a, T, M, S, E>(
    motion: M,
    tracker: &'a S,
    estimate: E,
    span: Span<T>,
) -> Result<StarResiduals<'a, T, M, S, E>, ThreeAxisError>
where
    T: Real,
    M: AttitudeMotion<T>,
    S: StarSensor<T> + ?Sized,
    E: AttitudeEstimate<T>,
{
    let schedule = tracker.schedule();
    let (first, last) = span.resolve(schedule)?;
    estimate.check_coverage(schedule.tag(first), schedule.tag(last))?;
    let single_tone = if tracker.samples_truth_exactly(Token) {
        SingleTone::new(&motion, &estimate, schedule)
    } else {
        None
    };
    Ok(StarResiduals {
        motion,
        tracker,
        estimate,
        next: first,
        last,
        done: false,
        current: None,
        single_tone,
        exact_tracker: tracker.samples_truth_exactly(Token),
    })
}

impl<'a, T, M, S, E> StarResiduals<'a, T, M, S, E>
where
    T: Real,
    M: AttitudeMotion<T>,
    S: StarSensor<T> + ?Sized,
    E: AttitudeEstimate<T>,
{
    /// Consumes the stream into per-axis statistics.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
    /// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
    /// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    /// let s = star_residuals(&m, &tracker, est, Span::first(500))?.summary();
    /// assert_eq!(s.count(), 2500);
    /// // Tracker 0's y angle carries the body-x attitude error (the 1-D pseudonoise) star by star,
    /// // up to terms of order A² and ρ²/2 ≈ 1.3e-3 of it (ρ ≤ 0.05 rad off the boresight).
    /// let (fp, ex) = (s.focal_plane[1].std().unwrap_or(0.0), s.attitude_error[0].std().unwrap_or(1.0));
    /// assert!(ex > 0.0 && (fp / ex - 1.0).abs() < 2e-3);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn summary(self) -> ResidualSummary<T> {
        self.collect()
    }

    /// Starts the next exposure, `false` when the span is exhausted.
    #[inline]
    fn advance(&mut self) -> bool {
        self.current = self.next_exposure();
        self.current.is_some()
    }

    /// The state of the next exposure, `None` when the span is exhausted.
    #[inline(always)]
    fn next_exposure(&mut self) -> Option<Current<T, S::Stars<'a>>> {
        if self.done {
            return None;
        }
        let j = self.next;
        if j == self.last {
            self.done = true;
        } else {
            self.next += 1;
        }
        let (exposure, estimated, error) = match self.single_tone.as_mut() {
            Some(fast) => fast.exposure(self.tracker.schedule(), j),
            None => {
                let exposure = self.tracker.expose(&self.motion, j);
                let estimated = self.estimate.attitude(exposure.time);
                // The attitude error is the truth's, whatever attitude the tracker sees.
                let truth = if self.exact_tracker {
                    exposure.attitude
                } else {
                    self.motion.attitude(self.tracker.schedule().time(j))
                };
                let error = -small_scaled_axis(&(truth * estimated.inverse())) * arcsec_per_rad::<T>();
                (exposure, estimated, error)
            }
        };
        Some(Current {
            observations: self.tracker.stars(&exposure),
            exposure: j,
            to_tracker: (self.tracker.alignment() * estimated).to_rotation_matrix().into_inner(),
            attitude_error_arcsec: error,
        })
    }
}

impl<'a, T, M, S, E> Iterator for StarResiduals<'a, T, M, S, E>
where
    T: Real,
    M: AttitudeMotion<T>,
    S: StarSensor<T> + ?Sized,
    E: AttitudeEstimate<T>,
{
    type Item = StarResidual<T>;

    fn next(&mut self) -> Option<StarResidual<T>> {
        loop {
            if let Some(cur) = self.current.as_mut()
                && let Some(observation) = cur.observations.next()
            {
                return Some(cur.residual(observation));
            }
            if !self.advance() {
                self.current = None;
                return None;
            }
        }
    }

    /// The same residuals in the same order as repeated [`next`](Iterator::next), with the loop
    /// over each exposure's stars inside this function, so that `f` is inlined into it and the
    /// fields it does not read need not be stored (`sum`, `for_each` and
    /// [`StarResiduals::summary`] go through here).
    fn fold<B, F>(mut self, init: B, mut f: F) -> B
    where
        F: FnMut(B, StarResidual<T>) -> B,
    {
        let mut acc = init;
        // The rest of the exposure under way (after calls of `next`), then each further
        // exposure's state as a fresh local, never stored into `self` (no copies of it).
        if let Some(mut cur) = self.current.take() {
            while let Some(observation) = cur.observations.next() {
                acc = f(acc, cur.residual(observation));
            }
        }
        while let Some(mut cur) = self.next_exposure() {
            while let Some(observation) = cur.observations.next() {
                acc = f(acc, cur.residual(observation));
            }
        }
        acc
    }
}

impl<T: Real, O> Current<T, O> {
    /// The residual of one observation of this exposure.
    #[inline(always)]
    fn residual(&self, observation: StarObservation<T>) -> StarResidual<T> {
        let v = self.to_tracker * observation.reference.into_inner();
        // A rotated unit vector: renormalise away the rounding, one division.
        let predicted = Unit::new_unchecked(v * (T::one() / v.norm()));
        let residual = focal_plane_difference(&observation.measured, &predicted);
        StarResidual {
            observation,
            exposure: Some(self.exposure),
            predicted,
            residual_arcsec: residual * arcsec_per_rad::<T>(),
            attitude_error_arcsec: Some(self.attitude_error_arcsec),
        }
    }
}

impl<'a, T, M, S, E> core::iter::FusedIterator for StarResiduals<'a, T, M, S, E>
where
    T: Real,
    M: AttitudeMotion<T>,
    S: StarSensor<T> + ?Sized,
    E: AttitudeEstimate<T>,
{
}

/// Streaming statistics of star residuals: per focal-plane axis and per body axis (count, mean,
/// std with `n − 1`, RMS about zero, through [`Summary`]), arcseconds. The one per-tracker
/// summary of the crate: the estimators' statistics (`estimation::summarize`,
/// `BlsSolution::statistics`, …) are a `Vec` of it, index = tracker.
///
/// Each star residual counts once on each axis, so the attitude error is weighted by the number
/// of stars observed in its exposure; residuals without an attitude error (an estimator's) leave
/// [`attitude_error`](Self::attitude_error) empty. Push the residuals of one tracker to get that
/// tracker's statistics; [`merge`](Self::merge) combines trackers.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
/// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
/// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
/// // Collect any subset of residuals: here only the boresight star's.
/// let s: ResidualSummary<f64> =
///     star_residuals(&m, &tracker, est, Span::first(100))?.filter(|r| r.observation.star == 0).collect();
/// assert_eq!(s.count(), 100);
/// // An oscillation about body x gives no attitude error about y or z (to rounding).
/// assert!(s.attitude_error[1].rms().unwrap_or(1.0) < 1e-9 && s.attitude_error[2].rms().unwrap_or(1.0) < 1e-9);
/// # Ok::<(), ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResidualSummary<T: Real> {
    /// Focal-plane residuals, `[x angle, y angle]` (see [`StarResidual::residual_arcsec`]).
    pub focal_plane: [Summary<T>; 2],
    /// Attitude error, body `[x, y, z]` (see [`StarResidual::attitude_error_arcsec`]).
    pub attitude_error: [Summary<T>; 3],
}

impl<T: Real> Default for ResidualSummary<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> ResidualSummary<T> {
    /// An empty summary.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::three_axis::ResidualSummary;
    /// let s = ResidualSummary::<f64>::new();
    /// assert_eq!(s.count(), 0);
    /// assert_eq!(s.focal_plane[0].std(), None);
    /// assert_eq!(s, ResidualSummary::default());
    /// ```
    pub fn new() -> Self {
        Self { focal_plane: [Summary::new(); 2], attitude_error: [Summary::new(); 3] }
    }

    /// Adds one residual.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
    /// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
    /// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    /// let mut s = ResidualSummary::new();
    /// let mut largest: f64 = 0.0;
    /// for r in star_residuals(&m, &tracker, est, Span::first(100))? {
    ///     largest = largest.max(r.residual_arcsec.y.abs());
    ///     s.push(&r);
    /// }
    /// assert_eq!(s.count(), 500);
    /// assert_eq!(s.focal_plane[1].max().unwrap_or(0.0).max(-s.focal_plane[1].min().unwrap_or(0.0)), largest);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn push(&mut self, r: &StarResidual<T>) {
        for (s, x) in self.focal_plane.iter_mut().zip(r.residual_arcsec.iter()) {
            s.push(*x);
        }
        if let Some(e) = &r.attitude_error_arcsec {
            for (s, x) in self.attitude_error.iter_mut().zip(e.iter()) {
                s.push(*x);
            }
        }
    }

    /// Combines another summary into this one.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
    /// let mut all = ResidualSummary::new();
    /// for tracker in &trackers {
    ///     let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    ///     all.merge(&star_residuals(&m, tracker, est, Span::first(100))?.summary());
    /// }
    /// assert_eq!(all.count(), 1000);
    /// // Both trackers see the same attitude error at the same exposure times.
    /// assert_eq!(all.attitude_error[0].count(), 1000);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn merge(&mut self, other: &Self) {
        for (a, b) in self.focal_plane.iter_mut().zip(other.focal_plane.iter()) {
            a.merge(b);
        }
        for (a, b) in self.attitude_error.iter_mut().zip(other.attitude_error.iter()) {
            a.merge(b);
        }
    }

    /// Number of residuals.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::*;
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5_f64, 0.3, 0.0)?)?;
    /// let [tracker, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.7)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
    /// let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    /// // 20 exposures of 5 stars, all inside the field of view.
    /// assert_eq!(star_residuals(&m, &tracker, est, Span::first(20))?.summary().count(), 100);
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn count(&self) -> u64 {
        self.focal_plane[0].count()
    }
}

impl<T: Real> Extend<StarResidual<T>> for ResidualSummary<T> {
    fn extend<I: IntoIterator<Item = StarResidual<T>>>(&mut self, iter: I) {
        // `for_each` (not `for`): a `StarResiduals` stream then runs its own `fold` loop.
        iter.into_iter().for_each(|r| self.push(&r));
    }
}

impl<T: Real> FromIterator<StarResidual<T>> for ResidualSummary<T> {
    fn from_iter<I: IntoIterator<Item = StarResidual<T>>>(iter: I) -> Self {
        let mut s = Self::new();
        s.extend(iter);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    use crate::{Schedule, Sinusoid};

    #[test]
    fn coverage_errors_of_a_bounded_gyro() {
        let base = UnitQuaternion::identity();
        let m =
            SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.3, 0.0).unwrap()).unwrap();
        let [t0, _] =
            paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0).unwrap(), 0.07, 0.05).unwrap();
        let g = Gyro3::ideal(Schedule::new(0.0, 0.5).unwrap().with_count(21).unwrap())
            .with_reference(0.0)
            .unwrap();
        let est = |mode| GyroPropagated::exact(&m, g, mode);
        assert!(matches!(
            star_residuals(&m, &t0, est(Propagation::Extrapolate), Span::first(5)),
            Err(ThreeAxisError::Model(Error::InsufficientGyroData { mode: Propagation::Extrapolate, .. }))
        ));
        // The gyro ends at t = 10 s: exposures 0..=10 interpolate, an 11th does not.
        assert!(star_residuals(&m, &t0, est(Propagation::Interpolate), Span::first(11)).is_ok());
        assert!(matches!(
            star_residuals(&m, &t0, est(Propagation::Interpolate), Span::first(12)),
            Err(ThreeAxisError::Model(Error::InsufficientGyroData { .. }))
        ));
        assert!(matches!(
            star_residuals(&m, &t0, est(Propagation::Interpolate), Span::first(0)),
            Err(ThreeAxisError::Model(Error::EmptySpan))
        ));
    }

    #[test]
    fn small_atan2_agrees_with_atan2() {
        // Both branches and the switch point: within 2 ulps of libm's atan2 (f64), any sign.
        for &x in &[1.0_f64, 0.3, 7.0] {
            for k in 0..=2000 {
                let y = x * (k as f64 - 1000.0) * (1.2 / 1024.0) / 1000.0;
                let (a, b) = (small_atan2(y, x), y.atan2(x));
                assert!((a - b).abs() <= 2.0 * f64::EPSILON * b.abs(), "y={y} x={x}: {a} vs {b}");
            }
        }
        assert_eq!(small_atan2(1.0_f64, -1.0), 1.0_f64.atan2(-1.0));
        assert_eq!(small_atan2(0.0_f64, -1.0), core::f64::consts::PI);
    }

    #[test]
    fn focal_plane_difference_is_the_angle_difference() {
        use crate::three_axis::focal_plane_angles;
        let dirs = [
            Vector3::new(0.01, -0.02, 1.0),
            Vector3::new(-0.3, 0.2, 0.9),
            Vector3::new(0.5, 0.5, 0.2),
            Vector3::new(-1e-9, 3e-9, 1.0),
        ];
        for m in &dirs {
            for p in &dirs {
                let plain = focal_plane_angles(m) - focal_plane_angles(p);
                assert!((focal_plane_difference(m, p) - plain).amax() < 1e-15, "{m} {p}");
            }
        }
    }

    #[test]
    fn absolute_samples_match_the_telemetry_route() {
        // `exact` propagates the gyro's absolute attitudes (`RateSensor::sample`); the telemetry
        // route propagates the relative rotations (`Gyro3::relative_sample`) and applies M(t_ref)
        // afterwards. The two agree to rounding (a few ulps of the quaternion products), for an
        // ideal and a corrupted gyro, in both modes; `new` with an identity error is `exact`.
        let base = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.3);
        let m =
            SingleAxisOscillation::new(base, Vector3::y(), Sinusoid::new(1e-4, 0.3, 0.4).unwrap()).unwrap();
        let ideal = Gyro3::ideal(Schedule::new(0.01, 0.77).unwrap()).with_reference(1.3).unwrap();
        let noisy =
            ideal.with_bias(Vector3::new(2e-6, 0.0, -1e-6)).unwrap().with_angle_noise(1e-6, 3).unwrap();
        for g in [ideal, noisy] {
            let m_ref = g.reference_attitude(&m);
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let mut fast = GyroPropagated::exact(&m, g, mode);
                let mut given = GyroPropagated::new(&m, g, mode, UnitQuaternion::identity()).unwrap();
                for j in 0..300 {
                    let t = Time::new(j as f64 * 0.13);
                    let (k0, k1) = g.schedule().sample_indices(mode, t);
                    let (s0, s1) = (g.relative_sample(&m, k0), g.relative_sample(&m, k1));
                    let telemetry = propagate_rotation(&s0, &s1, t) * m_ref;
                    let a = fast.attitude(t);
                    assert!(a.angle_to(&telemetry) < 1e-15, "{mode:?} t = {t:?}");
                    assert_eq!(a, given.attitude(t));
                }
            }
        }
    }

    #[test]
    fn one_truth_evaluation_per_exposure_and_per_gyro_sample() {
        // Count the true-attitude evaluations of a stream: one per exposure plus one per distinct
        // gyro sample the exposures select (counted independently from `sample_indices`); an
        // ideal gyro's absolute sample is the truth itself, so no reference attitude is needed.
        struct Counting<'a>(&'a SingleAxisOscillation<f64, Sinusoid<f64>>, &'a core::cell::Cell<u64>);
        impl AttitudeMotion<f64> for Counting<'_> {
            fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
                self.1.set(self.1.get() + 1);
                self.0.attitude(t)
            }
        }
        let base = UnitQuaternion::identity();
        let osc =
            SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 1.0 / 0.955, 0.0).unwrap())
                .unwrap();
        let tracker_schedule = Schedule::new(0.0, 2.0).unwrap();
        let [t0, _] = paper_trackers(&base, &Vector3::x(), tracker_schedule, 0.07, 0.05).unwrap();
        let g = Gyro3::ideal(Schedule::new(0.0, 0.544).unwrap()).with_reference(0.0).unwrap();
        let n = 200;
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let calls = core::cell::Cell::new(0);
            let m = Counting(&osc, &calls);
            let est = GyroPropagated::exact(&m, g, mode);
            let count = star_residuals(&m, &t0, est, Span::first(n)).unwrap().count();
            assert_eq!(count, 5 * n as usize);
            let mut indices: alloc::vec::Vec<i64> = (0..n as i64)
                .flat_map(|j| {
                    let (k0, k1) = g.schedule().sample_indices(mode, tracker_schedule.tag(j));
                    [k0, k1]
                })
                .collect();
            indices.sort_unstable();
            indices.dedup();
            assert_eq!(calls.get(), n + indices.len() as u64, "{mode:?}");
        }
    }

    #[test]
    fn cache_matches_fresh_evaluation() {
        let base = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.3);
        let m =
            SingleAxisOscillation::new(base, Vector3::y(), Sinusoid::new(1e-4, 0.3, 0.0).unwrap()).unwrap();
        let g = Gyro3::ideal(Schedule::new(0.01, 0.77).unwrap()).with_reference(0.0).unwrap();
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let mut streamed = GyroPropagated::exact(&m, g, mode);
            for j in 0..300 {
                let t = Time::new(j as f64 * 0.13);
                let mut fresh = GyroPropagated::exact(&m, g, mode);
                assert_eq!(streamed.attitude(t), fresh.attitude(t));
            }
        }
    }

    /// The motion without its single-tone capability, so that streams over it take the general
    /// path (quaternion propagation, one `attitude` call per exposure and per gyro sample).
    struct General<'a>(&'a SingleAxisOscillation<f64, Sinusoid<f64>>);
    impl AttitudeMotion<f64> for General<'_> {
        fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
            self.0.attitude(t)
        }
    }

    /// Largest difference, radians, between the single-tone fast path and the general path over
    /// `n` exposures of both paper trackers: focal-plane residuals and attitude error, every
    /// component; the two streams must also agree on which residuals exist (ids, times).
    fn fast_vs_general(
        m: &SingleAxisOscillation<f64, Sinusoid<f64>>,
        stars: Schedule<f64>,
        g: Gyro3<f64>,
        mode: Propagation,
        n: u64,
    ) -> f64 {
        let axis = m.axis().into_inner();
        let trackers = paper_trackers(m.base(), &axis, stars, 0.14, 0.05).unwrap();
        let general = General(m);
        let mut worst = 0.0_f64;
        for t in &trackers {
            let fast = star_residuals(m, t, GyroPropagated::exact(m, g, mode), Span::first(n)).unwrap();
            assert!(fast.single_tone.is_some(), "the fast path must be taken");
            let slow = star_residuals(&general, t, GyroPropagated::exact(&general, g, mode), Span::first(n))
                .unwrap();
            assert!(slow.single_tone.is_none());
            let mut count = 0;
            for (a, b) in fast.zip(slow) {
                assert_eq!(
                    (a.exposure, a.observation.star, a.observation.time),
                    (b.exposure, b.observation.star, b.observation.time)
                );
                let d = (a.residual_arcsec - b.residual_arcsec)
                    .amax()
                    .max((a.attitude_error_arcsec.unwrap() - b.attitude_error_arcsec.unwrap()).amax());
                worst = worst.max(d / arcsec_per_rad::<f64>());
                count += 1;
            }
            assert_eq!(count, 5 * n);
        }
        worst
    }

    /// A truth, a tracker schedule and a gyro.
    type Case = (SingleAxisOscillation<f64, Sinusoid<f64>>, Schedule<f64>, Gyro3<f64>);

    /// The fast path's configurations: the paper's (15″ about x, identity base) and a large
    /// oscillation (1e-2 rad, past the 2⁻⁷ switch of the half-angle series) about a skew axis on a
    /// rotated base; gyro cadences with several gyro samples per exposure (0.57, 0.1), more than
    /// `MAX_JUMP` (0.03: every exposure re-anchors), fewer than one (2.7: exposures share gyro
    /// pairs), on a 1 ms clock, and gyro tags quantized; both modes, 10⁷ periods into the
    /// vibration (phase reduction of times ~10⁷ s).
    fn fast_path_cases() -> alloc::vec::Vec<Case> {
        let arcsec = core::f64::consts::PI / 648_000.0;
        let paper = SingleAxisOscillation::new(
            UnitQuaternion::identity(),
            Vector3::x(),
            Sinusoid::new(15.0 * arcsec, core::f64::consts::PI / 3.0, 0.0).unwrap(),
        )
        .unwrap();
        let large = SingleAxisOscillation::new(
            UnitQuaternion::from_euler_angles(0.3, -0.7, 1.9),
            Vector3::new(0.2, -0.5, 0.84).normalize(),
            Sinusoid::new(1e-2, 0.37, 0.8).unwrap(),
        )
        .unwrap();
        let mut out = alloc::vec::Vec::new();
        for m in [paper, large] {
            let p = m.vibration().period();
            let start = 1e7 * p;
            let stars = Schedule::new(start + 0.3, 2.0).unwrap();
            for c in [0.57, 0.1, 0.03, 2.7] {
                out.push((
                    m,
                    stars,
                    Gyro3::ideal(Schedule::new(start, c * p).unwrap()).with_reference(start).unwrap(),
                ));
            }
            let clock = Schedule::on_clock(start, 0.57 * p, 1e-3).unwrap();
            out.push((m, stars, Gyro3::ideal(clock).with_reference(start).unwrap()));
            let quantized = Schedule::new(start, 0.57 * p).unwrap().with_tag_resolution(1e-4).unwrap();
            out.push((m, stars, Gyro3::ideal(quantized).with_reference(start).unwrap()));
        }
        out
    }

    #[test]
    fn single_tone_stream_matches_the_general_path() {
        // Reference: the general path (exact phase reduction and `sin` per truth evaluation,
        // quaternion log/exp propagation). The two compute the same quantities by different
        // operations, so they differ by rounding (of 1e-16 relative on attitudes of order 1, so
        // ~1e-16 rad on the residuals) plus the recurrence's drift over at most 512 steps (about
        // 1e-13 of the amplitude, `residual.rs`'s 1-D measurement); 1e-12 rad bounds both with
        // margin, and a wrong angle, sign or gyro pair would show at the amplitude's scale
        // (≥ 1e-6 rad here).
        for (m, stars, g) in fast_path_cases() {
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let d = fast_vs_general(&m, stars, g, mode, 1500);
                assert!(d <= 1e-12, "{mode:?} {:?}: {d:e}", g.schedule());
            }
        }
    }

    /// The same comparison over 10⁶ exposures (5·10⁶ star residuals per tracker) of the paper's
    /// configuration: `cargo test --release --lib -- --ignored single_tone_long`.
    #[test]
    #[ignore = "10⁶ exposures through both paths; run in release"]
    fn single_tone_long_span_matches_the_general_path() {
        for (m, stars, g) in fast_path_cases().into_iter().take(1) {
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let d = fast_vs_general(&m, stars, g, mode, 1_000_000);
                std::println!("{mode:?}: largest difference {d:e} rad");
                assert!(d <= 1e-12, "{mode:?}: {d:e}");
            }
        }
    }

    #[test]
    fn gyro_pair_is_sample_indices() {
        // The fast path's pair search against `Schedule::sample_indices` and `Schedule::tag`
        // (the general route): same indices and tags at times between tags, on tags (the
        // interpolation's end-of-schedule case included), far from the origin, on quantized
        // and clock-driven schedules and for tags whose float guess is off by one.
        let v = Sinusoid::new(1e-4, 0.37, 0.2).unwrap();
        let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).unwrap();
        let schedules = [
            Schedule::new(0.0, 0.25).unwrap(),
            Schedule::new(0.01, 0.3).unwrap().with_count(40).unwrap(),
            Schedule::new(-3.0, 0.77).unwrap().with_tag_resolution(0.1).unwrap(),
            Schedule::on_clock(1e7, 0.477, 1e-3).unwrap(),
            Schedule::new(1e7, 0.1).unwrap().with_tag_resolution(1e-4).unwrap(),
        ];
        for gs in schedules {
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let fast = SingleTone::new(
                    &m,
                    &GyroPropagated::exact(&m, Gyro3::ideal(gs).with_reference(0.0).unwrap(), mode),
                    &gs,
                )
                .unwrap();
                let mut times: alloc::vec::Vec<Time<f64>> =
                    (2..40).map(|k| gs.tag(k)).chain((2..40).map(|k| gs.time(k))).collect();
                times.extend((0..400).map(|i| Time::on_grid(gs.start(), gs.interval() / 10.3, 20 + i)));
                for t in times {
                    let (k0, k1) = gs.sample_indices(mode, t);
                    assert_eq!(fast.gyro_pair(t), (k0, gs.tag(k0), gs.tag(k1)), "{gs:?} {mode:?} {t:?}");
                }
            }
        }
    }

    #[test]
    fn fast_path_only_when_promised() {
        let m = SingleAxisOscillation::new(
            UnitQuaternion::identity(),
            Vector3::x(),
            Sinusoid::new(1e-4, 0.3, 0.0).unwrap(),
        )
        .unwrap();
        let other = SingleAxisOscillation::new(
            UnitQuaternion::identity(),
            Vector3::x(),
            Sinusoid::new(1e-4, 0.31, 0.0).unwrap(),
        )
        .unwrap();
        let [t0, _] = paper_trackers(
            &UnitQuaternion::identity(),
            &Vector3::x(),
            Schedule::new(0.0, 1.0).unwrap(),
            0.07,
            0.05,
        )
        .unwrap();
        let g = Gyro3::ideal(Schedule::new(0.0, 0.5).unwrap()).with_reference(0.0).unwrap();
        let mode = Propagation::Interpolate;
        let fast = |m: &SingleAxisOscillation<f64, Sinusoid<f64>>, e| {
            star_residuals(m, &t0, e, Span::first(3)).unwrap().single_tone.is_some()
        };
        assert!(fast(&m, GyroPropagated::exact(&m, g, mode)));
        // A gyro of another truth, a noisy gyro, an estimate from a given initial attitude.
        assert!(!fast(&m, GyroPropagated::exact(&other, g, mode)));
        assert!(!fast(
            &m,
            GyroPropagated::exact(&m, g.with_bias(Vector3::new(1e-6, 0.0, 0.0)).unwrap(), mode)
        ));
        let given = GyroPropagated::new(&m, g, mode, UnitQuaternion::identity()).unwrap();
        assert!(given.exact_single_tone_gyro(Token).is_none());
        let r = star_residuals(&m, &t0, given, Span::first(3)).unwrap();
        assert!(r.single_tone.is_none());
    }

    #[test]
    fn fold_is_next() {
        // `fold` must yield exactly what `next` yields, on the fast and the general path, and
        // `summary` (through `fold`) the same statistics as pushing the `next` values.
        for (m, stars, g) in fast_path_cases().into_iter().take(2) {
            let general = General(&m);
            let [t, _] = paper_trackers(m.base(), &m.axis().into_inner(), stars, 0.14, 0.05).unwrap();
            let mode = Propagation::Extrapolate;
            let fast =
                || star_residuals(&m, &t, GyroPropagated::exact(&m, g, mode), Span::first(50)).unwrap();
            let slow = || {
                star_residuals(&general, &t, GyroPropagated::exact(&general, g, mode), Span::first(50))
                    .unwrap()
            };
            let by_next: alloc::vec::Vec<_> = fast().by_ref().collect();
            let by_fold = fast().fold(alloc::vec::Vec::new(), |mut v, r| {
                v.push(r);
                v
            });
            assert_eq!(by_next, by_fold);
            // `fold` after some `next` calls: the rest of the exposure under way, then the others.
            let mut started = fast();
            let mut resumed: alloc::vec::Vec<_> = started.by_ref().take(7).collect();
            resumed = started.fold(resumed, |mut v, r| {
                v.push(r);
                v
            });
            assert_eq!(by_next, resumed);
            let mut pushed = ResidualSummary::new();
            // A `for` loop calls `next`.
            for r in fast() {
                pushed.push(&r);
            }
            assert_eq!(fast().summary(), pushed);
            let by_next: alloc::vec::Vec<_> = slow().by_ref().collect();
            let by_fold = slow().fold(alloc::vec::Vec::new(), |mut v, r| {
                v.push(r);
                v
            });
            assert_eq!(by_next, by_fold);
        }
    }
}
