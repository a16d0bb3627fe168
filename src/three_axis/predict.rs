//! The analytic prediction per tracker axis: the 1-D pseudonoise statistics of the rotation
//! angle ([`analytic::predict`](crate::analytic::predict)) projected on the two focal-plane
//! angles of every catalog star, pooled over the catalog, with the tracker's own white noise.
//!
//! The derivation is in `docs/theory.md`, "3-axis prediction per tracker axis". In short: a body
//! rotation by a small angle δ about the body axis `a` moves a star seen at the tracker-frame
//! direction `s` by `δ · s × (A a)` (`A` the alignment, body → tracker), so its focal-plane angles
//! move by `δ · g(s)` with the gain [`focal_plane_gain`]. The residual of star `i` at exposure `k`
//! is then `gᵢ · p_k + nᵢₖ` to first order in the amplitude, `p` the 1-D pseudonoise and `n` the
//! tracker noise, and the statistics pooled over the catalog (what
//! [`ResidualSummary`](super::ResidualSummary) accumulates) are, per focal-plane axis,
//! `mean = ḡ · m_p` and `std² = ⟨g²⟩ σ_p² + Var(g) m_p² + σ_t²` (averages over the stars).
//! Nothing here allocates; it works in `no_std` and for `f32` and `f64`.
//!
//! # Example
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use pseudonoise::analytic::Window;
//! use pseudonoise::three_axis::*;
//! use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
//! let arcsec = core::f64::consts::PI / 648_000.0;
//! let base = UnitQuaternion::identity();
//! let vib = Sinusoid::new(15.0 * arcsec, core::f64::consts::PI / 3.0, 0.0)?;
//! let motion = SingleAxisOscillation::new(base, Vector3::x(), vib)?;
//! let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period())?).with_reference(0.0)?;
//! let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.1, 0.05)?;
//! let p = predict_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, Window::Unbounded, &t0)?;
//! // Tracker 0 moves on its y angle with gain 1 for every star: 0.3096 · 15″ (docs/theory.md).
//! assert!((p.std_arcsec.y / 15.0 - 0.3096).abs() < 2e-3);
//! let est = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
//! let s = star_residuals(&motion, &t0, est, Span::first(2000))?.summary();
//! assert!((s.focal_plane[1].std().unwrap_or(0.0) / p.std_arcsec.y - 1.0).abs() < 0.01);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::error::{self, ThreeAxisError};
use super::motion::{AxisVibration, MultiAxisOscillation, SingleAxisOscillation};
use super::tracker::{StarTracker, arcsec_per_rad};
use crate::analytic::{AnalyticError, Prediction, Resonance, Verdict, Window, predict};
use crate::propagation::Propagation;
use crate::real::{Real, compact};
use crate::sensor::Schedule;
use crate::vibration::{Sinusoid, Vibration};
use nalgebra::{Unit, UnitQuaternion, Vector2, Vector3};

/// What can go wrong in [`predict_tracker`]: bad geometry or a refused 1-D prediction.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::analytic::{AnalyticError, Window};
/// use pseudonoise::three_axis::{TrackerGeometry, TrackerPredictionError, ThreeAxisError, predict_tracker};
/// use pseudonoise::{Error, Propagation, Schedule, Sinusoid};
/// let q = UnitQuaternion::identity();
/// let stars = [Vector3::z_axis()];
/// let geometry = TrackerGeometry::new(&q, &q, &stars, 0.0)?;
/// let v = Sinusoid::new(1e-4, 1.0, 0.0)?;
/// let gyro = Schedule::new(0.0, 0.37)?;
/// let run = |axis, window| predict_tracker(&v, &axis, &gyro, None, Propagation::Interpolate, window, &geometry);
/// // A non-positive span is the analytic layer's refusal ...
/// let e = run(Vector3::x_axis(), Window::Duration(-1.0)).unwrap_err();
/// assert!(matches!(e, TrackerPredictionError::Analytic(AnalyticError::Model(Error::NonPositive { .. }))));
/// // ... a non-unit axis the 3-axis model's.
/// let e = run(Unit::new_unchecked(Vector3::new(2.0, 0.0, 0.0)), Window::Unbounded).unwrap_err();
/// assert!(matches!(e, TrackerPredictionError::Geometry(ThreeAxisError::NonUnitVector { parameter: "axis", .. })));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum TrackerPredictionError {
    /// The geometry (axis, alignment, base attitude, catalog, noise) was refused.
    #[error(transparent)]
    Geometry(#[from] ThreeAxisError),
    /// The 1-D prediction ([`predict`]) was refused.
    #[error(transparent)]
    Analytic(#[from] AnalyticError),
    /// A component of a multi-axis vibration has no tones ([`Vibration::tones`] is `None`): the
    /// multi-axis prediction is built from tones; simulate with `star_residuals` instead.
    #[error(
        "component {component}'s vibration has no tones: the multi-axis prediction needs tones (simulate it)"
    )]
    Toneless {
        /// Index of the component.
        component: usize,
    },
    /// More distinct tone frequencies than [`MULTI_AXIS_MAX_FREQUENCIES`].
    #[error("more than {max} distinct tone frequencies")]
    TooManyFrequencies {
        /// The limit.
        max: usize,
    },
    /// Two distinct tone frequencies whose sum or difference is resonant with the exposures and
    /// the gyro over the window: their cross-covariance does not average out and is not
    /// predicted (docs/theory.md, "Vibration on several axes"); simulate with `star_residuals`.
    #[error(
        "tones at {} Hz and {} Hz: their {} frequency is resonant with the exposures and gyro harmonic {harmonic} over the window, so their cross-covariance does not average out (simulate it)",
        compact(.first_hz), compact(.second_hz), if *.sum { "sum" } else { "difference" }
    )]
    CrossResonance {
        /// The first frequency, Hz.
        first_hz: f64,
        /// The second frequency, Hz.
        second_hz: f64,
        /// The gyro harmonic `k` of the resonance `(f₁ ± f₂)·h_s + k·h_s/h_g ∈ ℤ`.
        harmonic: i32,
        /// Whether the sum (`true`) or the difference of the frequencies is resonant.
        sum: bool,
    },
}

/// First-order gain of the two focal-plane angles (`[atan2(x, z), atan2(y, z)]`, rad per rad) of
/// a star at the tracker-frame direction `star` when the body turns by a small angle about the
/// tracker-frame unit vector `axis` (the oscillation axis mapped by the alignment, `A · a`).
///
/// With `s = star` (any length; the gain depends on its direction only) and `a = axis`:
/// `g = (−a_y + s_y (s_x a_x + s_z a_z)/(s_x² + s_z²), a_x − s_x (s_y a_y + s_z a_z)/(s_y² + s_z²))`,
/// the Jacobian of the focal-plane angles applied to the star's motion `s × a` per unit body
/// rotation (docs/theory.md, "3-axis prediction per tracker axis"). On the boresight it is
/// [`StarTracker::focal_plane_motion`], `(−a_y, a_x)`; off it the roll component `a_z` adds the
/// tangential motion `ρ a_z` and the cross terms add `O(ρ²)`.
///
/// # Errors
/// [`ThreeAxisError::ZeroVector`] / [`ThreeAxisError::NonUnitVector`] naming `axis`;
/// [`ThreeAxisError::ZeroVector`] naming `star` for a zero or non-finite star and
/// [`ThreeAxisError::StarOutsideFieldOfView`] (star 0, half-angle π/2) for a star not in front
/// of the tracker (`z ≤ 0`, or `z` below the float resolution of the star's largest component).
///
/// # Example
/// ```
/// use nalgebra::{Unit, Vector2, Vector3};
/// use pseudonoise::three_axis::focal_plane_gain;
/// // Roll about the boresight: a star ρ = 0.1 rad off it along +x moves on the y angle by
/// // −tan ρ per unit rotation (the body turns by +δ, the star's coordinates by −δ).
/// let rho = 0.1_f64;
/// let star = Vector3::new(rho.sin(), 0.0, rho.cos());
/// let g = focal_plane_gain(&star, &Vector3::z_axis())?;
/// assert!(g.x.abs() < 1e-17 && (g.y + rho.tan()).abs() < 1e-15);
/// // The boresight star does not move under roll; about tracker x it moves on its y angle.
/// assert_eq!(focal_plane_gain(&Vector3::<f64>::z(), &Vector3::z_axis())?, Vector2::zeros());
/// assert_eq!(focal_plane_gain(&Vector3::<f64>::z(), &Vector3::x_axis())?, Vector2::new(0.0, 1.0));
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
pub fn focal_plane_gain<T: Real>(
    star: &Vector3<T>,
    axis: &Unit<Vector3<T>>,
) -> Result<Vector2<T>, ThreeAxisError> {
    let a = error::unit_vector("axis", axis.into_inner())?;
    let largest = star.amax();
    if !(largest.finite() && largest > T::zero()) || star.iter().any(|x| !x.finite()) {
        return Err(ThreeAxisError::ZeroVector { parameter: "star", norm: star.norm().as_f64() });
    }
    // The gain is that of a direction: scale the largest component to 1 so that the squares in
    // `gain` neither underflow (a subnormal star) nor overflow (a huge one). A `z` that underflows
    // on the way is a star at 90° to float precision: not in front.
    let s = star / largest;
    in_front(0, &s)?;
    Ok(gain(&s, &a))
}

/// Refuses a tracker-frame direction not in front of the tracker (`z ≤ 0`), naming `star`.
fn in_front<T: Real>(star: usize, s: &Vector3<T>) -> Result<(), ThreeAxisError> {
    if s.z > T::zero() {
        Ok(())
    } else {
        Err(ThreeAxisError::StarOutsideFieldOfView {
            star,
            angle: s.xy().norm().atan2(s.z).as_f64(),
            half_angle: core::f64::consts::FRAC_PI_2,
        })
    }
}

/// [`focal_plane_gain`] without the checks: `s` finite with `s.z > 0`, `a` a unit vector.
#[inline]
fn gain<T: Real>(s: &Vector3<T>, a: &Vector3<T>) -> Vector2<T> {
    // `s.y (s.x a.x + s.z a.z) / (s.x² + s.z²)` with the squared norm divided out one factor at a
    // time (`r = |(s.x, s.z)| ≥ s.z > 0`): no square underflows for a star nearly 90° off the
    // boresight, and the numerator stays finite, so the gain is ±∞ only beyond the float range.
    let xz = s.x.hypot(s.z);
    let yz = s.y.hypot(s.z);
    Vector2::new(
        -a.y + s.y * ((s.x / xz) * a.x + (s.z / xz) * a.z) / xz,
        a.x - s.x * ((s.y / yz) * a.y + (s.z / yz) * a.z) / yz,
    )
}

/// What the prediction needs of a star tracker, independent of its concrete type: the alignment
/// (body → tracker), the catalog (GCI) with the base attitude that places it in the field of
/// view, and the white noise of each focal-plane angle. Borrows the catalog; no allocation.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::TrackerGeometry;
/// let q = UnitQuaternion::identity();
/// let stars = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(0.05, 0.0, 1.0))];
/// let g = TrackerGeometry::new(&q, &q, &stars, 2.0)?;
/// assert_eq!((g.catalog().len(), g.noise_arcsec()), (2, 2.0));
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerGeometry<'a, T: Real> {
    alignment: UnitQuaternion<T>,
    /// `A · M_base`: GCI → tracker at the base attitude.
    to_tracker: UnitQuaternion<T>,
    catalog: &'a [Unit<Vector3<T>>],
    /// Noise per focal-plane angle, radians.
    noise: T,
}

impl<'a, T: Real> TrackerGeometry<'a, T> {
    /// A tracker aligned by `alignment` (body → tracker, passive), seeing the GCI directions
    /// `catalog` from the base attitude `base` (GCI → body), with white noise of standard
    /// deviation `noise_arcsec` on each focal-plane angle (as
    /// [`StarTracker::with_noise_arcsec`]).
    ///
    /// # Errors
    /// [`ThreeAxisError::NonUnitQuaternion`] naming `alignment` or `base`;
    /// [`ThreeAxisError::NoStars`]; [`ThreeAxisError::ZeroVector`] /
    /// [`ThreeAxisError::NonUnitVector`] naming `catalog`;
    /// [`ThreeAxisError::StarOutsideFieldOfView`] (half-angle π/2) for a star behind the tracker
    /// at `base`; [`crate::Error::Negative`] / [`crate::Error::NonFinite`] naming `noise_arcsec`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{ThreeAxisError, TrackerGeometry};
    /// let q = UnitQuaternion::identity();
    /// // Body −z is behind a tracker looking along body +z.
    /// let behind = [-Vector3::z_axis()];
    /// assert!(matches!(TrackerGeometry::new(&q, &q, &behind, 0.0), Err(ThreeAxisError::StarOutsideFieldOfView { star: 0, .. })));
    /// assert!(matches!(TrackerGeometry::<f64>::new(&q, &q, &[], 0.0), Err(ThreeAxisError::NoStars)));
    /// assert!(TrackerGeometry::new(&q, &q, &[Vector3::z_axis()], -1.0).is_err());
    /// ```
    pub fn new(
        alignment: &UnitQuaternion<T>,
        base: &UnitQuaternion<T>,
        catalog: &'a [Unit<Vector3<T>>],
        noise_arcsec: T,
    ) -> Result<Self, ThreeAxisError> {
        let alignment = error::unit_quaternion("alignment", *alignment)?;
        let noise = crate::error::non_negative("noise_arcsec", noise_arcsec)? / arcsec_per_rad::<T>();
        Self::checked(alignment, base, catalog, noise)
    }

    /// The geometry of `tracker` for the base attitude `base` (GCI → body): its alignment,
    /// catalog and noise ([`StarTracker::noise`]).
    ///
    /// # Errors
    /// [`ThreeAxisError::NonUnitQuaternion`] naming `base`;
    /// [`ThreeAxisError::StarOutsideFieldOfView`] (half-angle π/2) for a star behind the tracker
    /// at `base` (a tracker checks its catalog against the base it was built for only).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{StarTracker, TrackerGeometry};
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0_f64)?, Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)?
    ///     .with_noise_arcsec(3.0, 1)?;
    /// let g = TrackerGeometry::of_tracker(&tracker, &base)?;
    /// assert!((g.noise_arcsec() - 3.0).abs() < 1e-14);
    /// assert_eq!(g.alignment(), tracker.alignment());
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn of_tracker<C: AsRef<[Unit<Vector3<T>>]>>(
        tracker: &'a StarTracker<T, C>,
        base: &UnitQuaternion<T>,
    ) -> Result<Self, ThreeAxisError> {
        Self::checked(*tracker.alignment(), base, tracker.catalog(), tracker.noise())
    }

    fn checked(
        alignment: UnitQuaternion<T>,
        base: &UnitQuaternion<T>,
        catalog: &'a [Unit<Vector3<T>>],
        noise: T,
    ) -> Result<Self, ThreeAxisError> {
        let base = error::unit_quaternion("base", *base)?;
        if catalog.is_empty() {
            return Err(ThreeAxisError::NoStars);
        }
        let to_tracker = alignment * base;
        for (star, r) in catalog.iter().enumerate() {
            let r = error::unit_vector("catalog", r.into_inner())?;
            in_front(star, &(to_tracker * r.into_inner()))?;
        }
        Ok(Self { alignment, to_tracker, catalog, noise })
    }

    /// The alignment, body → tracker (passive).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::TrackerGeometry;
    /// let a = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
    /// let stars = [Vector3::z_axis()];
    /// let g = TrackerGeometry::new(&a, &a.inverse(), &stars, 0.0)?;
    /// assert!(g.alignment().angle_to(&a) < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn alignment(&self) -> &UnitQuaternion<T> {
        &self.alignment
    }

    /// The catalog (GCI directions).
    #[inline]
    pub fn catalog(&self) -> &'a [Unit<Vector3<T>>] {
        self.catalog
    }

    /// The noise of each focal-plane angle, arcseconds (1σ).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::TrackerGeometry;
    /// let q = UnitQuaternion::identity();
    /// let stars = [Vector3::z_axis()];
    /// let g = TrackerGeometry::new(&q, &q, &stars, 1.5_f64)?;
    /// assert!((g.noise_arcsec() - 1.5).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn noise_arcsec(&self) -> T {
        self.noise * arcsec_per_rad::<T>()
    }

    /// Projects the 1-D pseudonoise statistics `pseudonoise` (radians, of the rotation angle
    /// about `axis`, body frame; e.g. from [`predict`]) on this tracker's focal-plane angles,
    /// pooled over the catalog, with the tracker noise added in quadrature (module docs,
    /// docs/theory.md). First order in the amplitude.
    ///
    /// # Errors
    /// [`ThreeAxisError::ZeroVector`] / [`ThreeAxisError::NonUnitVector`] naming `axis`;
    /// [`crate::Error::NonFinite`] naming `pseudonoise.mean`, [`crate::Error::Negative`] /
    /// [`crate::Error::NonFinite`] naming `pseudonoise.std` (wrapped in
    /// [`ThreeAxisError::Model`]).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::analytic::{Method, Prediction};
    /// use pseudonoise::three_axis::TrackerGeometry;
    /// let arcsec = core::f64::consts::PI / 648_000.0;
    /// let q = UnitQuaternion::identity();
    /// let stars = [Vector3::z_axis()];
    /// let g = TrackerGeometry::new(&q, &q, &stars, 4.0)?;
    /// let p = Prediction { mean: 1.0 * arcsec, std: 3.0 * arcsec, rate_resonance: None, sensor_resonance: None, method: Method::Incommensurate };
    /// // About tracker x the boresight star moves on its y angle: 3″ ⊕ 4″ = 5″ there, 4″ on x.
    /// let t = g.project(&Vector3::x_axis(), &p)?;
    /// assert!((t.std_arcsec.y - 5.0).abs() < 1e-12 && (t.std_arcsec.x - 4.0).abs() < 1e-12);
    /// assert!((t.mean_arcsec.y - 1.0).abs() < 1e-12 && t.mean_arcsec.x == 0.0);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn project(
        &self,
        axis: &Unit<Vector3<T>>,
        pseudonoise: &Prediction<T>,
    ) -> Result<TrackerPrediction<T>, ThreeAxisError> {
        let axis = error::unit_vector("axis", axis.into_inner())?;
        let mean_p = crate::error::finite("pseudonoise.mean", pseudonoise.mean)?;
        let std_p = crate::error::non_negative("pseudonoise.std", pseudonoise.std)?;
        let a = self.alignment * axis.into_inner();
        let gains = || self.catalog.iter().map(move |r| gain(&(self.to_tracker * r.into_inner()), &a));
        let n = T::of(self.catalog.len() as f64);
        // Two passes over the catalog (no storage): the mean gain, then the mean square and the
        // spread about the mean (not the difference of the two, which would cancel).
        let mean_gain = gains().fold(Vector2::zeros(), |acc, g| acc + g) / n;
        let (square, spread) = gains().fold((Vector2::zeros(), Vector2::zeros()), |(sq, sp), g| {
            let d = g - mean_gain;
            (sq + g.component_mul(&g), sp + d.component_mul(&d))
        });
        let (square, spread) = (square / n, spread / n);
        let k = arcsec_per_rad::<T>();
        let (sp, mp, st) = (std_p * k, mean_p * k, self.noise * k);
        // The three independent terms in quadrature through `hypot`: the squares of arcsec
        // values above √MAX would overflow although the std is representable.
        let std = |i: usize| (square[i].sqrt() * sp).hypot(spread[i].sqrt() * mp).hypot(st);
        Ok(TrackerPrediction {
            pseudonoise: *pseudonoise,
            boresight_gain: Vector2::new(-a.y, a.x),
            mean_gain,
            rms_gain: square.map(|x| x.sqrt()),
            mean_arcsec: mean_gain * mp,
            std_arcsec: Vector2::new(std(0), std(1)),
        })
    }
}

/// The predicted statistics of one tracker's star residuals per focal-plane axis
/// (`[atan2(x, z), atan2(y, z)]`), pooled over its catalog: what
/// [`ResidualSummary::focal_plane`](super::ResidualSummary) should show over a long record.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::analytic::{Method, Prediction};
/// use pseudonoise::three_axis::TrackerGeometry;
/// let q = UnitQuaternion::<f64>::identity();
/// // Two stars 0.1 rad either side of the boresight along x, roll about the boresight.
/// let stars = [Unit::new_normalize(Vector3::new(0.1, 0.0, 1.0)), Unit::new_normalize(Vector3::new(-0.1, 0.0, 1.0))];
/// let p = Prediction { mean: 0.0, std: 1e-5, rate_resonance: None, sensor_resonance: None, method: Method::Incommensurate };
/// let t = TrackerGeometry::new(&q, &q, &stars, 0.0)?.project(&Vector3::z_axis(), &p)?;
/// // They move in opposite directions on the y angle by 0.1 per unit roll: mean gain 0, rms 0.1.
/// assert!(t.boresight_gain.norm() == 0.0 && t.mean_gain.y.abs() < 1e-17);
/// assert!((t.rms_gain.y - 0.1).abs() < 1e-15 && t.rms_gain.x == 0.0);
/// assert!((t.std_arcsec.y - 0.1 * 1e-5 * 648_000.0 / core::f64::consts::PI).abs() < 1e-12);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TrackerPrediction<T: Real> {
    /// The 1-D prediction of the rotation angle's pseudonoise (radians) that was projected.
    pub pseudonoise: Prediction<T>,
    /// Gain of a star on the boresight, rad per rad
    /// ([`StarTracker::focal_plane_motion`]).
    pub boresight_gain: Vector2<T>,
    /// Mean gain over the catalog, `ḡ`, rad per rad.
    pub mean_gain: Vector2<T>,
    /// Root mean square gain over the catalog, `√⟨g²⟩`, rad per rad.
    pub rms_gain: Vector2<T>,
    /// Predicted mean residual, arcsec: `ḡ · m_p`.
    pub mean_arcsec: Vector2<T>,
    /// Predicted residual standard deviation, arcsec: `√(⟨g²⟩ σ_p² + Var(g) m_p² + σ_t²)`.
    pub std_arcsec: Vector2<T>,
}

impl<T: Real> TrackerPrediction<T> {
    /// The part of [`std_arcsec`](Self::std_arcsec) that pseudonoise causes, without the
    /// tracker's own noise: `√(⟨g²⟩ σ_p² + Var(g) m_p²)` per focal-plane axis, arcsec, with
    /// `Var(g) = ⟨g²⟩ − ḡ²` (clamped at 0 against rounding).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::analytic::{Method, Prediction};
    /// use pseudonoise::three_axis::{ARCSEC_PER_RAD, TrackerGeometry};
    /// // Two stars on the tracker's x axis, ±0.1 rad off the boresight, a roll pseudonoise of
    /// // std 1e-5 rad, a tracker noise of 2″ on each axis.
    /// let stars = [Unit::new_normalize(Vector3::new(0.1, 0.0, 1.0)), Unit::new_normalize(Vector3::new(-0.1, 0.0, 1.0))];
    /// let p = Prediction { mean: 0.0, std: 1e-5, rate_resonance: None, sensor_resonance: None, method: Method::Incommensurate };
    /// let q = UnitQuaternion::identity();
    /// let t = TrackerGeometry::new(&q, &q, &stars, 2.0)?.project(&Vector3::z_axis(), &p)?;
    /// let pn = t.pseudonoise_std_arcsec();
    /// // A roll by θ moves each star's y angle by ±0.1 θ (x/z = ±0.1): rms gain 0.1, mean 0.
    /// assert!((pn.y - 0.1 * 1e-5 * ARCSEC_PER_RAD).abs() < 1e-9);
    /// // With the noise, the total is the two in quadrature.
    /// assert!((t.std_arcsec.y - (pn.y * pn.y + 4.0).sqrt()).abs() < 1e-12);
    /// assert!(pn.x.abs() < 1e-12 && (t.std_arcsec.x - 2.0).abs() < 1e-12);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn pseudonoise_std_arcsec(&self) -> Vector2<T> {
        let k = arcsec_per_rad::<T>();
        let (sp, mp) = (self.pseudonoise.std * k, self.pseudonoise.mean * k);
        let axis = |i: usize| {
            let rms = self.rms_gain[i];
            let spread = (rms * rms - self.mean_gain[i] * self.mean_gain[i]).max(T::zero());
            (rms * sp).hypot(spread.sqrt() * mp)
        };
        Vector2::new(axis(0), axis(1))
    }
}

/// Predicts one tracker's residual statistics per focal-plane axis: [`predict`] for the
/// oscillation `vibration` (rad) sampled by an ideal gyro on `gyro`, the tracker exposing on
/// `exposures` (`None`: incommensurate with the vibration), propagated by `mode` over `window`,
/// projected by [`TrackerGeometry::project`] for the oscillation about the body axis `axis`.
///
/// # Errors
/// [`TrackerPredictionError::Analytic`] for what [`predict`] refuses;
/// [`TrackerPredictionError::Geometry`] for what [`TrackerGeometry::project`] refuses.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::analytic::Window;
/// use pseudonoise::three_axis::{TrackerGeometry, predict_tracker};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// // A tracker turned 60° from the oscillation axis (body x): boresight gain sin 60° on y.
/// let alignment = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -core::f64::consts::FRAC_PI_6);
/// let base = UnitQuaternion::identity();
/// let boresight = alignment.inverse() * Vector3::z_axis();
/// let stars = [boresight];
/// let geometry = TrackerGeometry::new(&alignment, &base, &stars, 0.0)?;
/// let v = Sinusoid::new(15.0 * arcsec, 1.0 / 6.0, 0.0)?;
/// let gyro = Schedule::new(0.0, 0.37 * 6.0)?;
/// let p = predict_tracker(&v, &Vector3::x_axis(), &gyro, None, Propagation::Interpolate, Window::Unbounded, &geometry)?;
/// assert!((p.boresight_gain.y - 0.75_f64.sqrt()).abs() < 1e-15);
/// assert!((p.std_arcsec.y - 0.75_f64.sqrt() * p.pseudonoise.std / arcsec).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predict_tracker<T: Real, V: Vibration<T>>(
    vibration: &V,
    axis: &Unit<Vector3<T>>,
    gyro: &Schedule<T>,
    exposures: Option<&Schedule<T>>,
    mode: Propagation,
    window: Window<T>,
    geometry: &TrackerGeometry<'_, T>,
) -> Result<TrackerPrediction<T>, TrackerPredictionError> {
    let pseudonoise = predict(vibration, gyro, exposures, mode, window)?;
    Ok(geometry.project(axis, &pseudonoise)?)
}

/// [`predict_tracker`] for a [`StarTracker`] observing the oscillation `motion` (its vibration,
/// axis and base attitude) on its own schedule, with its noise.
///
/// # Errors
/// As [`predict_tracker`] and [`TrackerGeometry::of_tracker`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::analytic::Window;
/// use pseudonoise::three_axis::{SingleAxisOscillation, paper_trackers, predict_star_tracker};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// let v = Sinusoid::new(15.0 * arcsec, 1.0 / 6.0, 0.0)?;
/// let m = SingleAxisOscillation::new(base, Vector3::x(), v)?;
/// let [_, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.1, 0.05)?;
/// let t1 = t1.with_noise_arcsec(2.0, 7)?;
/// let p = predict_star_tracker(&m, &Schedule::new(0.0, 2.22)?, Propagation::Interpolate, Window::Duration(3600.0), &t1)?;
/// // Tracker 1 moves on its x angle (gain −1); its y angle shows the noise and the small cross
/// // terms of the off-boresight stars (≤ ρ²/2 of the pseudonoise).
/// let sigma = p.pseudonoise.std / arcsec;
/// assert!((p.std_arcsec.x - (sigma * sigma + 4.0).sqrt()).abs() < 1e-9);
/// assert!(p.std_arcsec.y >= 2.0 && p.std_arcsec.y < 2.0 + 1e-3 * sigma);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predict_star_tracker<T, V, C>(
    motion: &SingleAxisOscillation<T, V>,
    gyro: &Schedule<T>,
    mode: Propagation,
    window: Window<T>,
    tracker: &StarTracker<T, C>,
) -> Result<TrackerPrediction<T>, TrackerPredictionError>
where
    T: Real,
    V: Vibration<T>,
    C: AsRef<[Unit<Vector3<T>>]>,
{
    let geometry = TrackerGeometry::of_tracker(tracker, motion.base())?;
    predict_tracker(
        motion.vibration(),
        motion.axis(),
        gyro,
        Some(tracker.schedule()),
        mode,
        window,
        &geometry,
    )
}

/// Most distinct tone frequencies [`predict_multi_axis_tracker`] accepts (tones of equal
/// frequency count once): its per-frequency workspace lives on the stack, so the prediction
/// needs no allocator.
///
/// # Example
/// ```
/// assert_eq!(pseudonoise::three_axis::MULTI_AXIS_MAX_FREQUENCIES, 32);
/// ```
pub const MULTI_AXIS_MAX_FREQUENCIES: usize = 32;

/// Highest harmonic `|k|` of the gyro clock checked for a resonant sum or difference frequency of
/// two distinct tones (docs/theory.md, "Vibration on several axes").
const CROSS_HARMONICS: i32 = 16;

/// The predicted statistics of one tracker's star residuals per focal-plane axis
/// (`[atan2(x, z), atan2(y, z)]`) for a vibration on several axes, pooled over the catalog: what
/// [`ResidualSummary::focal_plane`](super::ResidualSummary) should show for a
/// [`MultiAxisOscillation`] (see [`predict_multi_axis_tracker`]).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::analytic::Window;
/// use pseudonoise::three_axis::{AxisVibration, TrackerGeometry, predict_multi_axis_tracker};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// let q = UnitQuaternion::identity();
/// let stars = [Vector3::z_axis()];
/// // A tracker with 2″ of noise; 1e-4 rad about body x at 1 Hz, gyro at 0.3 s.
/// let g = TrackerGeometry::new(&q, &q, &stars, 2.0_f64)?;
/// let c = [AxisVibration::new(Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0)?)?];
/// let gyro = Schedule::new(0.0, 0.3)?;
/// let p = predict_multi_axis_tracker(&c, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)?;
/// // Rotation about tracker x moves the boresight star on its y angle only; the total std is
/// // the pseudonoise and the noise in quadrature.
/// let (pn, total) = (p.pseudonoise_std_arcsec, p.std_arcsec);
/// assert!(pn.x.abs() < 1e-12 && (total.x - 2.0).abs() < 1e-12);
/// assert!(pn.y > 1.0 && (total.y * total.y - (pn.y * pn.y + 4.0)).abs() < 1e-9);
/// assert_eq!((p.tones, p.frequencies), (1, 1));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MultiAxisPrediction<T: Real> {
    /// Predicted mean residual, arcsec: `⟨μ_s⟩`, the average over the stars of each star's mean.
    pub mean_arcsec: Vector2<T>,
    /// Predicted residual standard deviation, arcsec: `√(⟨v_s⟩ + Var(μ_s) + σ_t²)`, `v_s` each
    /// star's variance (docs/theory.md §16).
    pub std_arcsec: Vector2<T>,
    /// The part of [`std_arcsec`](Self::std_arcsec) that pseudonoise causes (without the
    /// tracker noise `σ_t`), arcsec.
    pub pseudonoise_std_arcsec: Vector2<T>,
    /// Number of tones over all components.
    pub tones: usize,
    /// Number of distinct tone frequencies (each predicted once, its tones combined per star).
    pub frequencies: usize,
    /// Classification of the rate cadence of the most affected frequency (as
    /// [`Prediction::rate_resonance`] for several tones); `None` without tones.
    pub rate_resonance: Option<Resonance<T>>,
    /// Classification of the sensor cadence of the same frequency; `None` without tones or
    /// without an exposure schedule.
    pub sensor_resonance: Option<Resonance<T>>,
}

/// What the 1-D prediction says about a tone of one frequency and any complex amplitude
/// `B = A e^{iφ}` (docs/theory.md, "Vibration on several axes"): the mean is `Im(B·m)` and the
/// variance `|B|² a − Re(B² ℓ)`.
#[derive(Clone, Copy)]
struct Form<T> {
    frequency: T,
    m: (T, T),
    a: T,
    l: (T, T),
}

impl<T: Real> Form<T> {
    fn zero() -> Self {
        Self { frequency: T::zero(), m: (T::zero(), T::zero()), a: T::zero(), l: (T::zero(), T::zero()) }
    }

    /// The form from the 1-D predictions of the unit tone at the phases 0, π/2 and π/4, and the
    /// phase-0 prediction (for its resonance classification).
    fn of(
        frequency: T,
        gyro: &Schedule<T>,
        exposures: Option<&Schedule<T>>,
        mode: Propagation,
        window: Window<T>,
    ) -> Result<(Self, Prediction<T>), TrackerPredictionError> {
        let at = |phase: T| -> Result<Prediction<T>, TrackerPredictionError> {
            let tone = Sinusoid::new(T::one(), frequency, phase).map_err(AnalyticError::from)?;
            Ok(predict(&tone, gyro, exposures, mode, window)?)
        };
        let pi = T::pi();
        let (p0, p90, p45) = (at(T::zero())?, at(pi * T::of(0.5))?, at(pi * T::of(0.25))?);
        let var = |p: &Prediction<T>| p.std * p.std;
        let a = (var(&p0) + var(&p90)) * T::of(0.5);
        let form = Self {
            frequency,
            // mean(φ) = Im(e^{iφ} m): Im m at φ = 0, Re m at φ = π/2.
            m: (p90.mean, p0.mean),
            a,
            // var(φ) = a − Re(e^{2iφ} ℓ): a − Re ℓ at 0, a + Re ℓ at π/2, a + Im ℓ at π/4.
            l: ((var(&p90) - var(&p0)) * T::of(0.5), var(&p45) - a),
        };
        Ok((form, p0))
    }

    /// Mean and variance of the tone of complex amplitude `(re, im)`.
    #[inline]
    fn moments(&self, (re, im): (T, T)) -> (T, T) {
        let mean = re * self.m.1 + im * self.m.0;
        let var =
            (re * re + im * im) * self.a - ((re * re - im * im) * self.l.0 - T::of(2.0) * re * im * self.l.1);
        (mean, var.max(T::zero()))
    }
}

/// A sum or difference frequency of the distinct tone frequencies `fa`, `fb` resonant with the
/// exposures and the gyro over `window`: `(fa ± fb)·h_s + k·h_s/h_g` within the window's
/// resolution of an integer for some `|k| ≤ CROSS_HARMONICS` (docs/theory.md). Returns `k` and
/// whether it is the sum.
fn cross_resonance<T: Real>(
    fa: T,
    fb: T,
    gyro: &Schedule<T>,
    exposures: &Schedule<T>,
    window: Window<T>,
) -> Option<(i32, bool)> {
    let hs = exposures.interval();
    let ratio = hs / gyro.interval();
    for (sum, omega) in [(true, fa + fb), (false, (fa - fb).abs())] {
        let base = omega * hs;
        for k in -CROSS_HARMONICS..=CROSS_HARMONICS {
            let step = T::of(f64::from(k)) * ratio;
            let x = base + step;
            let d = (x - x.round()).abs();
            let resonant = match window {
                // Exact to rounding: the terms' ulps, 64 of them.
                Window::Unbounded => {
                    d <= T::of(64.0) * T::epsilon() * base.abs().max(step.abs()).max(T::one())
                }
                // The phase moves by less than one cycle over the window's exposures.
                Window::Duration(span) => d * (span / hs) < T::one(),
            };
            if resonant {
                return Some((k, sum));
            }
        }
    }
    None
}

/// Predicts one tracker's residual statistics per focal-plane axis for vibrations about several
/// body axes (the components of a [`MultiAxisOscillation`]): ideal gyro on `gyro`, exposures on
/// `exposures` (`None`: incommensurate with every tone), propagation `mode`, over `window`,
/// first order in the amplitudes (docs/theory.md, "Vibration on several axes").
///
/// To first order the attitude error is `e(t) = Σᵢ pᵢ(t) aᵢ`, `pᵢ` the 1-D pseudonoise of tone
/// `i`, and a star's focal-plane residual is `Σᵢ gᵢ pᵢ`, `gᵢ` its gain ([`focal_plane_gain`]) for
/// the axis `aᵢ`. Tones of equal frequency share the transfer of the gyro and tracker clocks, so
/// per star and focal-plane axis they add as one tone of complex amplitude
/// `B = Σᵢ gᵢ Aᵢ e^{iφᵢ}` — which carries their cross-axis covariance
/// `Cov(pᵢ, pⱼ)`, e.g. `½ AᵢAⱼ H² cos(φᵢ − φⱼ)` away from resonances. Each distinct frequency
/// is predicted by [`predict`] for three phases of a unit tone (every resonance, lock,
/// enumeration and finite-window rule of the 1-D layer applies, at the tone's actual phase), and
/// its mean and variance at any `B` follow exactly. Distinct frequencies add their variances (their
/// cross-covariance averages out), which the function checks: it refuses a pair whose sum or
/// difference frequency is resonant with the exposures and the gyro over the window. The
/// statistics of the stars are then pooled as [`TrackerGeometry::project`] does, with the tracker
/// noise in quadrature.
///
/// Cost: three 1-D predictions per distinct frequency, then `O(stars × components × tones)`. No
/// allocation (up to [`MULTI_AXIS_MAX_FREQUENCIES`] distinct frequencies).
///
/// # Errors
/// [`TrackerPredictionError::Toneless`] for a component whose vibration has no tones;
/// [`TrackerPredictionError::TooManyFrequencies`];
/// [`TrackerPredictionError::CrossResonance`] for two frequencies whose cross-covariance does not
/// average out; [`TrackerPredictionError::Analytic`] for what [`predict`] refuses (e.g. a
/// non-positive span).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::analytic::{Window, incommensurate_std};
/// use pseudonoise::three_axis::{AxisVibration, TrackerGeometry, predict_multi_axis_tracker};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let q = UnitQuaternion::identity();
/// let stars = [Vector3::z_axis()]; // one star on the boresight of a tracker aligned with the body
/// let geometry = TrackerGeometry::new(&q, &q, &stars, 0.0)?;
/// let gyro = Schedule::new(0.0, 0.37)?;
/// let mode = Propagation::Interpolate;
/// // 10″ about x and 10″ about y at the same frequency: the boresight star moves by
/// // (−p_y, p_x), one axis each, whatever the phases.
/// let tone = |phase| Sinusoid::new(10.0 * arcsec, 1.0, phase);
/// let c = [AxisVibration::new(Vector3::x(), tone(0.0)?)?, AxisVibration::new(Vector3::y(), tone(1.0)?)?];
/// let p = predict_multi_axis_tracker(&c, &gyro, None, mode, Window::Unbounded, &geometry)?;
/// let sigma = 10.0 * incommensurate_std(0.37, mode)?;
/// assert!((p.std_arcsec.x - sigma).abs() < 1e-9 && (p.std_arcsec.y - sigma).abs() < 1e-9);
/// // About the diagonal (x + y)/√2 a tracker axis sees both: in phase they add coherently.
/// let d = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::FRAC_PI_4);
/// let boresight = [d.inverse() * Vector3::z_axis()];
/// let g = TrackerGeometry::new(&d, &q, &boresight, 0.0)?;
/// let c = [AxisVibration::new(Vector3::x(), tone(0.0)?)?, AxisVibration::new(Vector3::y(), tone(0.0)?)?];
/// let p = predict_multi_axis_tracker(&c, &gyro, None, mode, Window::Unbounded, &g)?;
/// // The tracker turned 45° about the boresight: angle x sees −(p_x + p_y)/√2, angle y
/// // (p_x − p_y)/√2, which cancels exactly.
/// assert!((p.std_arcsec.x - 2f64.sqrt() * sigma).abs() < 1e-9 && p.std_arcsec.y < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predict_multi_axis_tracker<T: Real, V: Vibration<T>>(
    components: &[AxisVibration<T, V>],
    gyro: &Schedule<T>,
    exposures: Option<&Schedule<T>>,
    mode: Propagation,
    window: Window<T>,
    geometry: &TrackerGeometry<'_, T>,
) -> Result<MultiAxisPrediction<T>, TrackerPredictionError> {
    // The distinct frequencies, each with its form, in order of first appearance.
    let mut forms = [Form::zero(); MULTI_AXIS_MAX_FREQUENCIES];
    let (mut count, mut tones) = (0, 0);
    let mut worst: Option<(Verdict, T, Prediction<T>)> = None;
    for (i, c) in components.iter().enumerate() {
        let Some(component_tones) = c.vibration().tones() else {
            return Err(TrackerPredictionError::Toneless { component: i });
        };
        for tone in component_tones {
            tones += 1;
            let f = tone.frequency();
            if forms[..count].iter().any(|g| g.frequency == f) {
                continue;
            }
            if count == MULTI_AXIS_MAX_FREQUENCIES {
                return Err(TrackerPredictionError::TooManyFrequencies { max: MULTI_AXIS_MAX_FREQUENCIES });
            }
            let (form, p) = Form::of(f, gyro, exposures, mode, window)?;
            forms[count] = form;
            count += 1;
            // The most affected frequency: the 1-D rule for several tones (resonance verdict,
            // then the largest amplitude at that frequency).
            let amplitude = components
                .iter()
                .filter_map(|c| c.vibration().tones())
                .flatten()
                .filter(|t| t.frequency() == f)
                .fold(T::zero(), |m, t| m.max(t.amplitude()));
            let rank = core::cmp::max(
                p.rate_resonance.map_or(Verdict::None, |r| r.verdict()),
                p.sensor_resonance.map_or(Verdict::None, |r| r.verdict()),
            );
            if worst.as_ref().is_none_or(|(v, a, _)| rank > *v || (rank == *v && amplitude > *a)) {
                worst = Some((rank, amplitude, p));
            }
        }
    }
    let forms = &forms[..count];
    if let Some(s) = exposures {
        for (i, a) in forms.iter().enumerate() {
            for b in &forms[i + 1..] {
                if let Some((harmonic, sum)) = cross_resonance(a.frequency, b.frequency, gyro, s, window) {
                    return Err(TrackerPredictionError::CrossResonance {
                        first_hz: a.frequency.as_f64(),
                        second_hz: b.frequency.as_f64(),
                        harmonic,
                        sum,
                    });
                }
            }
        }
    }

    // Per star: mean and variance per focal-plane axis, summed over the frequencies.
    let star = |r: &Unit<Vector3<T>>| -> (Vector2<T>, Vector2<T>) {
        let s = geometry.to_tracker * r.into_inner();
        let (mut mean, mut var) = (Vector2::zeros(), Vector2::zeros());
        for form in forms {
            let (mut re, mut im) = (Vector2::zeros(), Vector2::zeros());
            for c in components {
                let g = gain(&s, &(geometry.alignment * c.axis().into_inner()));
                for t in
                    c.vibration().tones().into_iter().flatten().filter(|t| t.frequency() == form.frequency)
                {
                    let (sin, cos) = t.phase().sin_cos();
                    re += g * (t.amplitude() * cos);
                    im += g * (t.amplitude() * sin);
                }
            }
            for axis in 0..2 {
                let (m, v) = form.moments((re[axis], im[axis]));
                mean[axis] += m;
                var[axis] += v;
            }
        }
        (mean, var)
    };
    // Two passes over the catalog (no storage): the pooled mean, then the spread about it.
    let n = T::of(geometry.catalog.len() as f64);
    let mean = geometry.catalog.iter().fold(Vector2::zeros(), |acc, r| acc + star(r).0) / n;
    let total = geometry.catalog.iter().fold(Vector2::zeros(), |acc, r| {
        let (m, v) = star(r);
        let d = m - mean;
        acc + v + d.component_mul(&d)
    }) / n;
    let k = arcsec_per_rad::<T>();
    let pseudonoise = total.map(|v| v.sqrt() * k);
    let noise = geometry.noise * k;
    let (rate_resonance, sensor_resonance) =
        worst.map_or((None, None), |(_, _, p)| (p.rate_resonance, p.sensor_resonance));
    Ok(MultiAxisPrediction {
        mean_arcsec: mean * k,
        std_arcsec: pseudonoise.map(|s| s.hypot(noise)),
        pseudonoise_std_arcsec: pseudonoise,
        tones,
        frequencies: count,
        rate_resonance,
        sensor_resonance,
    })
}

/// [`predict_multi_axis_tracker`] for a [`StarTracker`] observing `motion` (its components and
/// base attitude) on its own schedule, with its noise.
///
/// # Errors
/// As [`predict_multi_axis_tracker`] and [`TrackerGeometry::of_tracker`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::analytic::Window;
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// // 15″ at π/3 Hz about x and 8″ at 0.9 Hz about z; the paper's trackers (axis x).
/// let x = AxisVibration::new(Vector3::x(), Sinusoid::new(15.0 * arcsec, core::f64::consts::PI / 3.0, 0.0)?)?;
/// let z = AxisVibration::new(Vector3::z(), Sinusoid::new(8.0 * arcsec, 0.9, 0.4)?)?;
/// let motion = MultiAxisOscillation::new(base, [x, z])?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?).with_reference(0.0)?;
/// let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.1, 0.05)?;
/// let mode = Propagation::Interpolate;
/// let p = predict_multi_axis_star_tracker(&motion, gyro.schedule(), mode, Window::Duration(4000.0), &t0)?;
/// let s = star_residuals(&motion, &t0, GyroPropagated::exact(&motion, gyro, mode), Span::first(2000))?.summary();
/// for axis in 0..2 {
///     let std = s.focal_plane[axis].std().unwrap_or(0.0);
///     assert!((std / p.std_arcsec[axis] - 1.0).abs() < 0.03, "{axis}: {std} vs {}", p.std_arcsec[axis]);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predict_multi_axis_star_tracker<T, V, C, S>(
    motion: &MultiAxisOscillation<T, V, C>,
    gyro: &Schedule<T>,
    mode: Propagation,
    window: Window<T>,
    tracker: &StarTracker<T, S>,
) -> Result<MultiAxisPrediction<T>, TrackerPredictionError>
where
    T: Real,
    V: Vibration<T>,
    C: AsRef<[AxisVibration<T, V>]>,
    S: AsRef<[Unit<Vector3<T>>]>,
{
    let geometry = TrackerGeometry::of_tracker(tracker, motion.base())?;
    predict_multi_axis_tracker(motion.components(), gyro, Some(tracker.schedule()), mode, window, &geometry)
}
