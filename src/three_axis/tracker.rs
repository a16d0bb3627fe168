//! Star trackers: alignment, field of view, catalog, exposures and star observations.

use super::data::StarObservation;
use super::error::{self, ThreeAxisError};
use crate::attitude::Motion;
use crate::noise;
use crate::real::Real;
use crate::sensor::{AttitudeSensor, Declared, Sampled, Schedule, Token};
use crate::time::Time;
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector2, Vector3};

/// Noise stream of the star trackers; star `s`, focal-plane axis `i` of tracker `id` uses
/// `TRACKER_STREAM ^ (id << 32) + 2s + i`.
const TRACKER_STREAM: u64 = 0x7374_6172_0000_0000; // "star"

/// Arcseconds per radian, `180 · 3600 / π` (the `f64` nearest to it): the one conversion the
/// 3-axis residuals, the predictions and the estimators use.
///
/// # Example
/// ```
/// use pseudonoise::three_axis::ARCSEC_PER_RAD;
/// // 180 · 3600 / π arcseconds in one radian, correctly rounded.
/// assert_eq!(ARCSEC_PER_RAD, 648_000.0 / core::f64::consts::PI);
/// ```
pub const ARCSEC_PER_RAD: f64 = 206_264.806_247_096_36;

/// [`ARCSEC_PER_RAD`] in `T`.
#[inline]
pub(crate) fn arcsec_per_rad<T: Real>() -> T {
    T::of(ARCSEC_PER_RAD)
}

/// The two focal-plane angles of a tracker-frame direction `v` (boresight +z), radians:
/// `(atan2(x, z), atan2(y, z))`. The first is the angle of the projection on the x–z plane,
/// measured from +z towards +x; the second that of the projection on the y–z plane, from +z
/// towards +y (`docs/conventions.md`). Both are zero on the boresight.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use pseudonoise::three_axis::focal_plane_angles;
/// let a = focal_plane_angles(&Vector3::new(1.0_f64, 0.0, 1.0));
/// assert!((a.x - core::f64::consts::FRAC_PI_4).abs() < 1e-15 && a.y == 0.0);
/// ```
#[inline]
pub fn focal_plane_angles<T: Real>(v: &Vector3<T>) -> Vector2<T> {
    Vector2::new(v.x.atan2(v.z), v.y.atan2(v.z))
}

/// The unit direction whose [`focal_plane_angles`] are `(a, b)`, for `|a|, |b| < π/2`.
#[inline]
fn from_focal_plane_angles<T: Real>(a: T, b: T) -> Unit<Vector3<T>> {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    Unit::new_normalize(Vector3::new(sa * cb, ca * sb, ca * cb))
}

/// One star-tracker exposure: its index and time tag and the true attitude at its instant.
///
/// The star observations are computed from it on demand ([`StarTracker::observations`]), so a
/// tracker's [`AttitudeSensor::measure`] never allocates whatever the size of its catalog.
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeMotion, Exposure, SingleAxisOscillation, StarSensor, StarTracker};
/// use pseudonoise::{Schedule, Sinusoid};
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.3, 0.0)?)?;
/// let tracker = StarTracker::new(Schedule::new(0.5, 2.0)?, Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)?;
/// let e: Exposure<f64> = tracker.expose(&m, 3);
/// assert_eq!((e.index, e.time.value()), (3, 6.5));
/// assert_eq!(e.attitude, m.attitude(e.time)); // exact tags: the instant is the tag
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Exposure<T: Real> {
    /// Exposure index `j` in the tracker schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// The attitude (GCI → body, passive) the stars are seen at: for a [`StarTracker`] the true
    /// attitude `M(t_j)` at the exposure instant, for a [`CatalogTracker`] the attitude its
    /// sensor measures.
    pub attitude: UnitQuaternion<T>,
}

/// A star tracker: a [`Schedule`] of exposures, an alignment to the body, a circular field of
/// view about the boresight (+z of the tracker frame) and a catalog of reference stars.
///
/// The catalog `C` is any slice-like container of GCI unit vectors (`[Unit<Vector3<T>>; N]`
/// without allocation, `Vec<_>` with `alloc`). At each exposure the tracker observes every
/// catalog star inside its field of view at the true attitude of that instant, measuring the
/// tracker-frame direction `A · M(t) · r` (`A` the alignment); with noise, each focal-plane angle
/// ([`focal_plane_angles`]) gets independent white noise of the configured standard deviation.
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{StarTracker, Exposure};
/// use pseudonoise::{Schedule, Time};
/// let base = UnitQuaternion::identity();
/// // Boresight along body +z; two stars within 2° of it.
/// let stars = [Vector3::z_axis(), nalgebra::Unit::new_normalize(Vector3::new(0.03, 0.0, 1.0))];
/// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, Matrix3::identity(), 0.1, stars, &base)?;
/// let e = Exposure { index: 0, time: Time::new(0.0), attitude: base };
/// assert_eq!(tracker.observations(&e).count(), 2);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StarTracker<T: Real, C> {
    schedule: Schedule<T>,
    alignment: UnitQuaternion<T>,
    half_fov: T,
    cos_half_fov: T,
    catalog: C,
    noise: T,
    seed: u64,
    id: usize,
}

impl<T: Real, C: AsRef<[Unit<Vector3<T>>]>> StarTracker<T, C> {
    /// A noise-free tracker with id 0.
    ///
    /// - `schedule`: exposure times;
    /// - `alignment`: the rotation matrix mapping body coordinates to tracker coordinates (its
    ///   third row is the boresight in body coordinates);
    /// - `half_fov`: the field-of-view half-angle about the boresight, radians, in `(0, π/2)`;
    /// - `catalog`: reference directions in GCI, each inside the field of view at `base`, the
    ///   base attitude (GCI → body) the catalog was chosen for.
    ///
    /// Unit vectors and the alignment are checked to `√ε` and renormalised.
    ///
    /// # Errors
    /// [`ThreeAxisError::NonOrthonormal`] naming `alignment`; [`ThreeAxisError::FieldOfView`];
    /// [`ThreeAxisError::NoStars`] for an empty catalog; [`ThreeAxisError::ZeroVector`] /
    /// [`ThreeAxisError::NonUnitVector`] naming `catalog` for a bad star direction;
    /// [`ThreeAxisError::StarOutsideFieldOfView`]; [`ThreeAxisError::NonUnitQuaternion`] naming
    /// `base`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{StarTracker, ThreeAxisError};
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// // Rows are the tracker axes in body coordinates: x_t = body x, y_t = −body z, z_t = body y.
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// assert!((tracker.boresight().into_inner() - Vector3::y()).norm() < 1e-15);
    /// // A half-angle of 90° or more is refused.
    /// let wide = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 2.0, [Vector3::y_axis()], &base);
    /// assert!(matches!(wide, Err(ThreeAxisError::FieldOfView { half_angle: 2.0 })));
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn new(
        schedule: Schedule<T>,
        alignment: Matrix3<T>,
        half_fov: T,
        catalog: C,
        base: &UnitQuaternion<T>,
    ) -> Result<Self, ThreeAxisError> {
        let alignment = error::rotation_matrix("alignment", alignment)?;
        if !(half_fov > T::zero() && half_fov < T::frac_pi_2()) {
            return Err(ThreeAxisError::FieldOfView { half_angle: half_fov.as_f64() });
        }
        let base = error::unit_quaternion("base", *base)?;
        let stars = catalog.as_ref();
        if stars.is_empty() {
            return Err(ThreeAxisError::NoStars);
        }
        let to_tracker = alignment * base;
        for (star, r) in stars.iter().enumerate() {
            let r = error::unit_vector("catalog", r.into_inner())?;
            let v = to_tracker * r;
            let angle = v.xy().norm().atan2(v.z);
            if angle > half_fov {
                return Err(ThreeAxisError::StarOutsideFieldOfView {
                    star,
                    angle: angle.as_f64(),
                    half_angle: half_fov.as_f64(),
                });
            }
        }
        Ok(Self {
            schedule,
            alignment,
            half_fov,
            cos_half_fov: half_fov.cos(),
            catalog,
            noise: T::zero(),
            seed: 0,
            id: 0,
        })
    }

    /// Adds white noise of standard deviation `sigma_arcsec` (arcseconds) to each focal-plane
    /// angle of each observation, drawn from `seed`.
    ///
    /// # Errors
    /// [`crate::Error::Negative`] / [`crate::Error::NonFinite`] naming `sigma_arcsec`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Exposure, StarTracker, focal_plane_angles};
    /// use pseudonoise::{Schedule, Summary, Time};
    /// let base = UnitQuaternion::identity();
    /// let tracker = StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)?
    ///     .with_noise_arcsec(2.0, 9)?;
    /// let rad_to_arcsec = 648_000.0 / core::f64::consts::PI;
    /// let mut x = Summary::new();
    /// for j in 0..4000 {
    ///     let e = Exposure { index: j, time: Time::new(j as f64), attitude: base };
    ///     for obs in tracker.observations(&e) {
    ///         x.push(focal_plane_angles(&obs.measured).x * rad_to_arcsec);
    ///     }
    /// }
    /// // The sample std of 4000 normals is within 1/√(2n) ≈ 1.1 % of σ (1σ): 6 % is over 5σ.
    /// assert!((x.std().unwrap_or(0.0) / 2.0 - 1.0).abs() < 0.06);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn with_noise_arcsec(mut self, sigma_arcsec: T, seed: u64) -> Result<Self, ThreeAxisError> {
        let s = crate::error::non_negative("sigma_arcsec", sigma_arcsec)?;
        self.noise = s / arcsec_per_rad::<T>();
        self.seed = seed;
        Ok(self)
    }

    /// Sets the tracker's id: the `tracker` field of its [`StarObservation`]s (the index of this
    /// tracker in the caller's list) and part of its noise stream.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Exposure, StarTracker};
    /// use pseudonoise::{Schedule, Time};
    /// let base = UnitQuaternion::identity();
    /// let tracker = StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)?.with_id(2);
    /// let e = Exposure { index: 0, time: Time::new(0.0), attitude: base };
    /// assert!(tracker.observations(&e).all(|obs| obs.tracker == 2));
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn with_id(mut self, id: usize) -> Self {
        self.id = id;
        self
    }

    /// The exposure schedule (also available through [`Sampled::schedule`]).
    #[inline]
    pub fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// The alignment, body → tracker (passive).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::StarTracker;
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// // Boresight along body +y (third row), tracker x along body x.
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// // Body → tracker: body y becomes the boresight +z.
    /// assert!((tracker.alignment() * Vector3::y() - Vector3::z()).norm() < 1e-15);
    /// assert!((tracker.alignment().to_rotation_matrix().into_inner() - alignment).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn alignment(&self) -> &UnitQuaternion<T> {
        &self.alignment
    }
    /// The boresight in body coordinates.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::StarTracker;
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// // The third row of the alignment.
    /// assert!((tracker.boresight().into_inner() - Vector3::y()).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn boresight(&self) -> Unit<Vector3<T>> {
        Unit::new_unchecked(self.alignment.inverse() * Vector3::z())
    }
    /// The field-of-view half-angle in radians.
    #[inline]
    pub fn half_fov(&self) -> T {
        self.half_fov
    }
    /// The catalog of reference directions (GCI).
    #[inline]
    pub fn catalog(&self) -> &[Unit<Vector3<T>>] {
        self.catalog.as_ref()
    }
    /// Noise (1σ per focal-plane angle) in radians.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::StarTracker;
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)?;
    /// assert_eq!(tracker.noise(), 0.0);
    /// // Configured in arcseconds, reported in radians (1″ = π/648000 rad).
    /// let noisy = tracker.with_noise_arcsec(3.0, 1)?;
    /// assert!((noisy.noise() - 3.0 * core::f64::consts::PI / 648_000.0).abs() < 1e-20);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn noise(&self) -> T {
        self.noise
    }
    /// The tracker id (see [`with_id`](Self::with_id)).
    pub fn id(&self) -> usize {
        self.id
    }

    /// The focal-plane motion, to first order, of a star on the boresight when the body turns by
    /// a small angle δ about the body axis `axis`: `δ · (−a_y, a_x)` radians, with `a` the axis in
    /// tracker coordinates. Zero when the boresight is parallel to the axis.
    ///
    /// Its larger component names the tracker's *perturbed axis* for an oscillation about `axis`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};
    /// use pseudonoise::three_axis::{StarTracker, focal_plane_angles};
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// // Boresight along body +y, tracker x along body x.
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// // An oscillation about body x moves stars along the tracker's y angle.
    /// let motion = tracker.focal_plane_motion(&Vector3::x_axis());
    /// assert!((motion - Vector2::new(0.0, 1.0)).norm() < 1e-15);
    /// // Check: turn the body by δ about x (passive rotation by −δ) and look at the boresight star.
    /// let delta = 1e-6;
    /// let turned = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -delta) * base;
    /// let angles = focal_plane_angles(&tracker.tracker_direction(&turned, &Vector3::y_axis()));
    /// // Second-order terms vanish for this star; the rotated unit vector carries ~1e-16 rounding.
    /// assert!((angles - motion * delta).norm() < 1e-15);
    /// // An oscillation about the boresight does not move the boresight star.
    /// assert!(tracker.focal_plane_motion(&Vector3::y_axis()).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn focal_plane_motion(&self, axis: &Unit<Vector3<T>>) -> Vector2<T> {
        let a = self.alignment * axis.into_inner();
        Vector2::new(-a.y, a.x)
    }

    /// A tracker-frame direction (e.g. [`StarObservation::measured`]) in body coordinates,
    /// `Aᵀ · v`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::StarTracker;
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// // The boresight (+z of the tracker) is body +y; tracker +y is body −z.
    /// assert!((tracker.to_body(&Vector3::z_axis()).into_inner() - Vector3::y()).norm() < 1e-15);
    /// assert!((tracker.to_body(&Vector3::y_axis()).into_inner() + Vector3::z()).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn to_body(&self, v: &Unit<Vector3<T>>) -> Unit<Vector3<T>> {
        Unit::new_unchecked(self.alignment.inverse_transform_vector(&v.into_inner()))
    }

    /// The direction of `reference` (GCI) in the tracker frame at attitude `attitude`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::StarTracker;
    /// use pseudonoise::Schedule;
    /// let base = UnitQuaternion::identity();
    /// let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    /// let tracker = StarTracker::new(Schedule::new(0.0, 2.0)?, alignment, 0.1, [Vector3::y_axis()], &base)?;
    /// // At the base attitude the GCI y star is on the boresight; GCI z maps to tracker −y.
    /// assert!((tracker.tracker_direction(&base, &Vector3::y_axis()) - Vector3::z()).norm() < 1e-15);
    /// assert!((tracker.tracker_direction(&base, &Vector3::z_axis()) + Vector3::y()).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn tracker_direction(
        &self,
        attitude: &UnitQuaternion<T>,
        reference: &Unit<Vector3<T>>,
    ) -> Vector3<T> {
        (self.alignment * attitude) * reference.into_inner()
    }

    /// The star observations of one exposure: every catalog star inside the field of view at the
    /// exposure's true attitude, in catalog order, with noise if configured. No allocation.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Exposure, StarTracker};
    /// use pseudonoise::{Schedule, Time};
    /// let base = UnitQuaternion::identity();
    /// let off = Unit::new_normalize(Vector3::new(0.05, 0.0, 1.0)); // 0.05 rad off the boresight
    /// let tracker = StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 0.1, [Vector3::z_axis(), off], &base)?;
    /// let at = |attitude| Exposure { index: 0, time: Time::new(0.0), attitude };
    /// assert_eq!(tracker.observations(&at(base)).count(), 2);
    /// // An attitude turning star coordinates by 0.08 rad about y (the body turns by −0.08 rad):
    /// // the second star moves to 0.13 rad off the boresight, out of the field of view.
    /// let turned = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.08);
    /// let seen: Vec<usize> = tracker.observations(&at(turned)).map(|o| o.star).collect();
    /// assert_eq!(seen, [0]);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn observations<'a>(&'a self, exposure: &Exposure<T>) -> Observations<'a, T> {
        Observations {
            stars: self.catalog.as_ref(),
            next: 0,
            to_tracker: self.alignment * exposure.attitude,
            time: exposure.time,
            index: exposure.index,
            cos_half_fov: self.cos_half_fov,
            noise: self.noise,
            seed: self.seed,
            id: self.id,
        }
    }
}

/// A 3-axis star sensor: what the star residual generator ([`star_residuals`]) and the
/// estimators consume. At exposure `j` it sees the truth at one attitude
/// ([`expose`](StarSensor::expose)) and reports the tracker-frame directions of the stars it
/// observes there ([`stars`](StarSensor::stars)), as a real tracker's star list.
///
/// [`StarTracker`] is the crate's implementation; [`CatalogTracker`] turns any
/// [`AttitudeSensor`] of rotations (for example a user's tracker with a bias, written once for 1-D
/// and 3-axis use) into one; a user's tracker with its own detector model (distortion, a
/// different noise) implements this trait directly, usually around a [`StarTracker`].
///
/// [`star_residuals`]: super::star_residuals
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// use pseudonoise::attitude::Motion;
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Sampled, Schedule, Sinusoid};
///
/// /// A tracker whose focal plane is rotated by a small roll `roll` rad about its boresight
/// /// that the alignment does not know of (a simple distortion).
/// struct Rolled<'a> {
///     inner: &'a StarTracker<f64, [nalgebra::Unit<Vector3<f64>>; 5]>,
///     roll: f64,
/// }
/// impl Sampled<f64> for Rolled<'_> {
///     fn schedule(&self) -> &Schedule<f64> {
///         self.inner.schedule()
///     }
/// }
/// impl StarSensor<f64> for Rolled<'_> {
///     type Stars<'b> = core::iter::Map<Observations<'b, f64>, Box<dyn Fn(StarObservation<f64>) -> StarObservation<f64> + 'b>> where Self: 'b;
///     fn id(&self) -> usize { self.inner.id() }
///     fn alignment(&self) -> &UnitQuaternion<f64> { self.inner.alignment() }
///     fn expose<M: Motion<f64, UnitQuaternion<f64>> + ?Sized>(&self, truth: &M, j: i64) -> Exposure<f64> {
///         self.inner.expose(truth, j)
///     }
///     fn stars<'b>(&'b self, exposure: &Exposure<f64>) -> Self::Stars<'b> {
///         let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.roll);
///         self.inner.stars(exposure).map(Box::new(move |o| StarObservation { measured: roll * o.measured, ..o }))
///     }
/// }
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(0.0, 0.1, 0.0)?)?; // at rest
/// let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.3)?).with_reference(0.0)?;
/// let rolled = Rolled { inner: &t0, roll: 1e-4 };
/// let est = GyroPropagated::exact(&m, gyro, pseudonoise::Propagation::Interpolate);
/// let s = star_residuals(&m, &rolled, est, pseudonoise::Span::first(10))?.summary();
/// // No motion, so the residuals are the roll alone: zero on the boresight star, up to
/// // 1e-4 · 0.05 rad ≈ 1″ for the outermost one.
/// let worst = s.focal_plane[0].max().unwrap_or(0.0).abs().max(s.focal_plane[1].max().unwrap_or(0.0).abs());
/// assert!(worst > 0.5 && worst < 1.1, "{worst}");
/// # Ok::<(), ThreeAxisError>(())
/// ```
pub trait StarSensor<T: Real>: Sampled<T> {
    /// The observations of one exposure.
    type Stars<'a>: Iterator<Item = StarObservation<T>>
    where
        Self: 'a;
    /// The tracker's id, carried by its observations.
    fn id(&self) -> usize;
    /// The alignment `A`: body → tracker frame (passive, `v_tracker = A · v_body`).
    fn alignment(&self) -> &UnitQuaternion<T>;
    /// Exposure `j` of the truth: its time tag and the attitude the stars are seen at.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AttitudeMotion, SingleAxisOscillation, StarSensor, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.5, 0.0)?)?;
    /// let [_, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.07, 0.05)?;
    /// let e = t1.expose(&m, 2);
    /// assert_eq!((t1.id(), e.index, e.time.value()), (1, 2, 4.0));
    /// assert_eq!(e.attitude, m.attitude(e.time)); // a StarTracker sees the truth
    /// // Tracker 1 looks along body z (its alignment maps body z to tracker z); 5 stars seen.
    /// assert!((t1.alignment() * Vector3::z() - Vector3::z()).norm() < 1e-15);
    /// assert_eq!(t1.stars(&e).count(), 5);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    fn expose<M: Motion<T, UnitQuaternion<T>> + ?Sized>(&self, truth: &M, j: i64) -> Exposure<T>;
    /// The star observations of `exposure`, in catalog order (see [`expose`](StarSensor::expose)).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AttitudeMotion, SingleAxisOscillation, StarSensor, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.5, 0.0)?)?;
    /// let [_, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.07, 0.05)?;
    /// let e = t1.expose(&m, 2);
    /// assert_eq!((t1.id(), e.index, e.time.value()), (1, 2, 4.0));
    /// assert_eq!(e.attitude, m.attitude(e.time)); // a StarTracker sees the truth
    /// // Tracker 1 looks along body z (its alignment maps body z to tracker z); 5 stars seen.
    /// assert!((t1.alignment() * Vector3::z() - Vector3::z()).norm() < 1e-15);
    /// assert_eq!(t1.stars(&e).count(), 5);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    fn stars<'a>(&'a self, exposure: &Exposure<T>) -> Self::Stars<'a>;
}

impl<T: Real, S: StarSensor<T> + ?Sized> StarSensor<T> for &S {
    type Stars<'a>
        = S::Stars<'a>
    where
        Self: 'a;
    #[inline]
    fn id(&self) -> usize {
        (**self).id()
    }
    #[inline]
    fn alignment(&self) -> &UnitQuaternion<T> {
        (**self).alignment()
    }
    #[inline]
    fn expose<M: Motion<T, UnitQuaternion<T>> + ?Sized>(&self, truth: &M, j: i64) -> Exposure<T> {
        (**self).expose(truth, j)
    }
    #[inline]
    fn stars<'a>(&'a self, exposure: &Exposure<T>) -> Self::Stars<'a> {
        (**self).stars(exposure)
    }
}

impl<T: Real, C: AsRef<[Unit<Vector3<T>>]>> Sampled<T> for StarTracker<T, C> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// The per-focal-plane-angle white noise (rad); no delay, bias or quantum.
    fn declared(&self) -> Option<Declared<T>> {
        Some(Declared { noise: self.noise, ..Declared::exact() })
    }
    /// Exposures are the truth at the exposure instants (the noise is in the star directions).
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        true
    }
}

impl<T: Real, C: AsRef<[Unit<Vector3<T>>]>> StarSensor<T> for StarTracker<T, C> {
    type Stars<'a>
        = Observations<'a, T>
    where
        Self: 'a;
    #[inline]
    fn id(&self) -> usize {
        self.id
    }
    #[inline]
    fn alignment(&self) -> &UnitQuaternion<T> {
        &self.alignment
    }
    /// The true attitude at the exposure instant, tagged by the schedule.
    #[inline]
    fn expose<M: Motion<T, UnitQuaternion<T>> + ?Sized>(&self, truth: &M, j: i64) -> Exposure<T> {
        Exposure { index: j, time: self.schedule.tag(j), attitude: truth.attitude_at(self.schedule.time(j)) }
    }
    #[inline]
    fn stars<'a>(&'a self, exposure: &Exposure<T>) -> Observations<'a, T> {
        self.observations(exposure)
    }
}

/// A [`StarSensor`] made of an [`AttitudeSensor`] of rotations and a [`StarTracker`]'s optics:
/// exposure `j` is the attitude the sensor measures (with whatever bias, delay or noise it
/// models), its stars those of `optics` (catalog, field of view, alignment, id and star noise) at
/// that attitude; the sensor's schedule replaces the optics' own.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::attitude::{Attitude, Motion};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{AttitudeSensor, Measurement, Propagation, Sampled, Schedule, Sinusoid, Span};
///
/// /// An attitude sensor with a constant bias about body x, written once for every layer.
/// struct Biased { schedule: Schedule<f64>, bias: f64 }
/// impl Sampled<f64> for Biased {
///     fn schedule(&self) -> &Schedule<f64> { &self.schedule }
/// }
/// impl<A: Attitude<f64>> AttitudeSensor<f64, A> for Biased {
///     fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
///         let time = self.schedule.tag(j);
///         Measurement { index: j, time, value: truth.attitude_at(time).perturbed([self.bias, 0.0, 0.0]) }
///     }
/// }
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(0.0, 0.1, 0.0)?)?; // at rest
/// let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
/// let biased = CatalogTracker::new(Biased { schedule: Schedule::new(0.0, 1.0)?, bias: 2.0 * arcsec }, t0);
/// let est = GyroPropagated::exact(&m, Gyro3::ideal(Schedule::new(0.0, 0.3)?).with_reference(0.0)?, Propagation::Interpolate);
/// let s = star_residuals(&m, &biased, est, Span::first(20))?.summary();
/// // Tracker 0 sees body-x rotations on its y angle: the 2″ bias, star by star (to ρ²/2 ≈ 1e-3).
/// let mean = s.focal_plane[1].mean().unwrap_or(0.0);
/// assert!((mean - 2.0).abs() < 5e-3, "{mean}");
/// # Ok::<(), ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct CatalogTracker<S, T: Real, C> {
    sensor: S,
    optics: StarTracker<T, C>,
}

impl<S, T: Real, C> CatalogTracker<S, T, C> {
    /// The star sensor that measures its exposures' attitudes with `sensor` and sees stars
    /// through `optics` (borrow the catalog, `C = &[_]`, to share it with other trackers).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{CatalogTracker, StarSensor, paper_trackers};
    /// use pseudonoise::{Sampled, Schedule};
    /// let base = UnitQuaternion::identity();
    /// let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.07, 0.05)?;
    /// // A perfect attitude sensor on a faster schedule, seeing stars through tracker 0's optics.
    /// let c = CatalogTracker::new(Schedule::new(0.0, 0.5)?, t0);
    /// assert_eq!(c.schedule().interval(), 0.5); // the sensor's schedule, not the optics'
    /// assert_eq!((c.id(), c.optics().catalog().len()), (0, 5));
    /// assert_eq!(c.sensor().interval(), 0.5);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn new(sensor: S, optics: StarTracker<T, C>) -> Self {
        Self { sensor, optics }
    }
    /// The attitude sensor (see [`new`](Self::new)).
    pub fn sensor(&self) -> &S {
        &self.sensor
    }
    /// The optics (see [`new`](Self::new)).
    pub fn optics(&self) -> &StarTracker<T, C> {
        &self.optics
    }
}

impl<T: Real, S: Sampled<T>, C> Sampled<T> for CatalogTracker<S, T, C> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        self.sensor.schedule()
    }
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        self.sensor.declared()
    }
}

impl<T, S, C> StarSensor<T> for CatalogTracker<S, T, C>
where
    T: Real,
    S: AttitudeSensor<T, UnitQuaternion<T>>,
    C: AsRef<[Unit<Vector3<T>>]>,
{
    type Stars<'a>
        = Observations<'a, T>
    where
        Self: 'a;
    #[inline]
    fn id(&self) -> usize {
        self.optics.id()
    }
    #[inline]
    fn alignment(&self) -> &UnitQuaternion<T> {
        self.optics.alignment()
    }
    #[inline]
    fn expose<M: Motion<T, UnitQuaternion<T>> + ?Sized>(&self, truth: &M, j: i64) -> Exposure<T> {
        let m = self.sensor.measure(truth, j);
        Exposure { index: m.index, time: m.time, attitude: m.value }
    }
    #[inline]
    fn stars<'a>(&'a self, exposure: &Exposure<T>) -> Observations<'a, T> {
        self.optics.observations(exposure)
    }
}

/// The star observations of one exposure (see [`StarTracker::observations`]).
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{Exposure, Observations, StarTracker};
/// use pseudonoise::{Schedule, Time};
/// let base = UnitQuaternion::identity();
/// let stars = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(0.0, 0.03, 1.0))];
/// let tracker = StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 0.1, stars, &base)?;
/// let e = Exposure { index: 0, time: Time::new(0.0), attitude: base };
/// let mut obs: Observations<'_, f64> = tracker.observations(&e);
/// assert_eq!(obs.next().map(|o| o.star), Some(0)); // catalog order
/// assert_eq!(obs.next().map(|o| o.star), Some(1));
/// assert!(obs.next().is_none());
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Observations<'a, T: Real> {
    stars: &'a [Unit<Vector3<T>>],
    next: usize,
    to_tracker: UnitQuaternion<T>,
    time: Time<T>,
    index: i64,
    cos_half_fov: T,
    noise: T,
    seed: u64,
    id: usize,
}

impl<T: Real> Iterator for Observations<'_, T> {
    type Item = StarObservation<T>;

    #[inline]
    fn next(&mut self) -> Option<StarObservation<T>> {
        while let Some(reference) = self.stars.get(self.next) {
            let star = self.next;
            self.next += 1;
            let v = self.to_tracker * reference.into_inner();
            let norm = v.norm();
            if v.z < self.cos_half_fov * norm {
                continue;
            }
            let measured = if self.noise == T::zero() {
                // What `Unit::new_normalize` computes, reusing the norm.
                Unit::new_unchecked(v / norm)
            } else {
                self.noisy(&v, star)
            };
            return Some(StarObservation {
                time: self.time,
                tracker: self.id,
                star,
                measured,
                reference: *reference,
            });
        }
        None
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (0, Some(self.stars.len() - self.next))
    }
}

impl<T: Real> Observations<'_, T> {
    /// The noisy measured direction of catalog star `star`, seen along `v` (any positive scale):
    /// its focal-plane angles plus this tracker's seeded white noise. Out of line, so that the
    /// noise-free loop of [`Iterator::next`] stays small enough to be inlined into the residual
    /// streams.
    #[inline(never)]
    fn noisy(&self, v: &Vector3<T>, star: usize) -> Unit<Vector3<T>> {
        let stream = (TRACKER_STREAM ^ ((self.id as u64) << 32)).wrapping_add(2 * star as u64);
        let a = focal_plane_angles(v);
        let na = noise::standard_normal::<T>(self.seed, stream, self.index);
        let nb = noise::standard_normal::<T>(self.seed, stream + 1, self.index);
        from_focal_plane_angles(a.x + self.noise * na, a.y + self.noise * nb)
    }
}

/// Star directions of the paper's layout, tracker frame: `(off-boresight angle, azimuth)` as
/// fractions of the spread and of a turn. One star on the boresight, four around it.
const PAPER_PATTERN: [(f64, f64); 5] = [(0.0, 0.0), (1.0, 0.08), (0.6, 0.36), (0.85, 0.61), (0.4, 0.86)];

/// The paper's sensor layout ("Simulations"): two trackers with boresights perpendicular to the
/// oscillation axis and to each other, five stars each within `spread` radians of the boresight.
///
/// `axis` is the oscillation axis in body coordinates. Tracker 0 (id 0) looks along
/// `b₀ = normalise(e − (e·a)a)`, `e` the body basis vector least aligned with `a` (for `a = x`,
/// `b₀ = y`), with its tracker x axis along `a`; tracker 1 (id 1) looks along `b₁ = a × b₀` (for
/// `a = x`, `b₁ = z`) with its tracker y axis along `a`. So the oscillation moves stars along the
/// tracker y axis of tracker 0 and the tracker x axis of tracker 1. The stars sit at fixed
/// fractions of `spread` and azimuths (one on the boresight); their GCI directions are those
/// tracker-frame directions at the base attitude `base`.
///
/// # Errors
/// [`ThreeAxisError::FieldOfView`]; [`ThreeAxisError::SpreadTooWide`] unless
/// `0 < spread < half_fov`; errors of [`StarTracker::new`] for a bad `axis` or `base`.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::paper_trackers;
/// use pseudonoise::Schedule;
/// let deg = core::f64::consts::PI / 180.0;
/// let [t0, t1] = paper_trackers(&UnitQuaternion::identity(), &Vector3::x(), Schedule::new(0.0, 2.0)?, 4.0 * deg, 3.0 * deg)?;
/// assert!((t0.boresight().into_inner() - Vector3::y()).norm() < 1e-15);
/// assert!((t1.boresight().into_inner() - Vector3::z()).norm() < 1e-15);
/// assert_eq!(t1.catalog().len(), 5);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[allow(clippy::type_complexity)]
pub fn paper_trackers<T: Real>(
    base: &UnitQuaternion<T>,
    axis: &Vector3<T>,
    schedule: Schedule<T>,
    half_fov: T,
    spread: T,
) -> Result<[StarTracker<T, [Unit<Vector3<T>>; 5]>; 2], ThreeAxisError> {
    let a = error::unit_vector("axis", *axis)?.into_inner();
    let base = error::unit_quaternion("base", *base)?;
    if !(half_fov > T::zero() && half_fov < T::frac_pi_2()) {
        return Err(ThreeAxisError::FieldOfView { half_angle: half_fov.as_f64() });
    }
    if !(spread > T::zero() && spread < half_fov) {
        return Err(ThreeAxisError::SpreadTooWide { spread: spread.as_f64(), half_angle: half_fov.as_f64() });
    }
    let mut least = 0;
    for i in 1..3 {
        if a[i].abs() < a[least].abs() {
            least = i;
        }
    }
    let e = Vector3::ith(least, T::one());
    let b0 = (e - a * e.dot(&a)).normalize();
    let b1 = a.cross(&b0);
    // Rows of the alignment = tracker axes in body coordinates (x, y, z).
    let align0 = Matrix3::from_rows(&[a.transpose(), b0.cross(&a).transpose(), b0.transpose()]);
    let align1 = Matrix3::from_rows(&[a.cross(&b1).transpose(), a.transpose(), b1.transpose()]);
    let mut out = [None, None];
    for (id, align) in [align0, align1].into_iter().enumerate() {
        let to_gci = (error::rotation_matrix("alignment", align)? * base).inverse();
        let stars = PAPER_PATTERN.map(|(rho, psi)| {
            let rho = spread * T::of(rho);
            let psi = T::two_pi() * T::of(psi);
            let (sr, cr) = rho.sin_cos();
            let (sp, cp) = psi.sin_cos();
            Unit::new_normalize(to_gci * Vector3::new(sr * cp, sr * sp, cr))
        });
        out[id] = Some(StarTracker::new(schedule, align, half_fov, stars, &base)?.with_id(id));
    }
    let [t0, t1] = out;
    Ok([t0.expect("both trackers were built above"), t1.expect("both trackers were built above")])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sinusoid;
    use crate::three_axis::SingleAxisOscillation;

    const DEG: f64 = core::f64::consts::PI / 180.0;

    fn layout(
        base: UnitQuaternion<f64>,
        axis: Vector3<f64>,
    ) -> [StarTracker<f64, [Unit<Vector3<f64>>; 5]>; 2] {
        paper_trackers(&base, &axis, Schedule::new(0.0, 2.0).unwrap(), 4.0 * DEG, 3.0 * DEG).unwrap()
    }

    #[test]
    fn paper_layout_geometry() {
        let base = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        for axis in [Vector3::x(), Vector3::new(0.2, -0.9, 0.4).normalize()] {
            let [t0, t1] = layout(base, axis);
            let (b0, b1) = (t0.boresight(), t1.boresight());
            assert!(b0.dot(&axis).abs() < 1e-15 && b1.dot(&axis).abs() < 1e-15 && b0.dot(&b1).abs() < 1e-15);
            let a = Unit::new_normalize(axis);
            // Tracker 0 moves along its y axis, tracker 1 along its x axis, with unit gain.
            assert!((t0.focal_plane_motion(&a) - Vector2::new(0.0, 1.0)).norm() < 1e-15);
            assert!((t1.focal_plane_motion(&a) - Vector2::new(-1.0, 0.0)).norm() < 1e-15);
            for t in [&t0, &t1] {
                let e = Exposure { index: 0, time: Time::new(0.0), attitude: base };
                let obs: Vec<_> = t.observations(&e).collect();
                assert_eq!(obs.len(), 5);
                assert!((obs[0].measured.into_inner() - Vector3::z()).norm() < 1e-15);
                // In body coordinates the boresight star is along the boresight.
                assert!(
                    (t.to_body(&obs[0].measured).into_inner() - t.boresight().into_inner()).norm() < 1e-15
                );
                // ... and every observation is M(t)·r (exact sensors).
                for o in &obs {
                    assert!(
                        (t.to_body(&o.measured).into_inner() - base * o.reference.into_inner()).norm()
                            < 1e-15
                    );
                }
                for o in &obs[1..] {
                    let off = o.measured.xy().norm().atan2(o.measured.z);
                    assert!(off > 1.1 * DEG && off < 3.0 * DEG + 1e-12, "{}", off / DEG);
                }
            }
        }
    }

    #[test]
    fn catalog_errors() {
        let base = UnitQuaternion::identity();
        let s = Schedule::new(0.0, 1.0).unwrap();
        let id = Matrix3::identity();
        let empty: [Unit<Vector3<f64>>; 0] = [];
        assert_eq!(StarTracker::new(s, id, 0.1, empty, &base).err(), Some(ThreeAxisError::NoStars));
        let outside = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(1.0, 0.0, 1.0))];
        assert!(matches!(
            StarTracker::new(s, id, 0.1, outside, &base),
            Err(ThreeAxisError::StarOutsideFieldOfView { star: 1, .. })
        ));
        let zero = [Unit::new_unchecked(Vector3::zeros())];
        assert!(matches!(
            StarTracker::new(s, id, 0.1, zero, &base),
            Err(ThreeAxisError::ZeroVector { parameter: "catalog", .. })
        ));
        let long = [Unit::new_unchecked(Vector3::new(0.0, 0.0, 1.5))];
        assert!(matches!(
            StarTracker::new(s, id, 0.1, long, &base),
            Err(ThreeAxisError::NonUnitVector { parameter: "catalog", .. })
        ));
        let skew = Matrix3::new(1.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(matches!(
            StarTracker::new(s, skew, 0.1, [Vector3::z_axis()], &base),
            Err(ThreeAxisError::NonOrthonormal { parameter: "alignment", .. })
        ));
        for fov in [0.0, -0.1, 2.0, f64::NAN] {
            assert!(matches!(
                StarTracker::new(s, id, fov, [Vector3::z_axis()], &base),
                Err(ThreeAxisError::FieldOfView { .. })
            ));
        }
        assert!(matches!(
            paper_trackers(&base, &Vector3::x(), s, 0.05, 0.05),
            Err(ThreeAxisError::SpreadTooWide { .. })
        ));
        assert!(matches!(
            paper_trackers(&base, &Vector3::zeros(), s, 0.05, 0.01),
            Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
        ));
    }

    #[test]
    fn stars_leaving_the_field_are_not_observed() {
        // Oscillation of 5° about body x; tracker looking along body z with a 6° half-angle; one
        // star on the boresight, one 2.5° off it along y: the motion along y pushes it out.
        let base = UnitQuaternion::identity();
        let v = Sinusoid::new(5.0 * DEG, 0.25, 0.0).unwrap();
        let m = SingleAxisOscillation::new(base, Vector3::x(), v).unwrap();
        let stars = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(0.0, (2.5 * DEG).tan(), 1.0))];
        let t =
            StarTracker::new(Schedule::new(0.0, 1.0).unwrap(), Matrix3::identity(), 6.0 * DEG, stars, &base)
                .unwrap();
        let seen = |j: i64| {
            let e = t.expose(&m, j);
            t.observations(&e).map(|o| o.star).collect::<Vec<_>>()
        };
        assert_eq!(seen(0), vec![0, 1]); // θ = 0
        // t = 1 s: θ = +5°, body turned about +x, a star at +y goes to +y + 5° → 7.5° off.
        assert_eq!(seen(1), vec![0]); // the boresight star is 5° off, still inside
        assert_eq!(seen(3), vec![0, 1]); // θ = −5°: the star is 2.5° off on the other side
    }

    #[test]
    fn noise_is_per_axis_and_reproducible() {
        let base = UnitQuaternion::identity();
        let stars = [Vector3::z_axis(); 1];
        let t = StarTracker::new(Schedule::new(0.0, 1.0).unwrap(), Matrix3::identity(), 0.1, stars, &base)
            .unwrap()
            .with_noise_arcsec(10.0, 5)
            .unwrap();
        let n = 20_000;
        let (mut sa, mut sb, mut sab) = (0.0, 0.0, 0.0);
        for j in 0..n {
            let e = Exposure { index: j, time: Time::new(j as f64), attitude: base };
            let o = t.observations(&e).next().unwrap();
            let a = focal_plane_angles(&o.measured.into_inner()) * arcsec_per_rad::<f64>();
            sa += a.x * a.x;
            sb += a.y * a.y;
            sab += a.x * a.y;
        }
        let nf = n as f64;
        // Var estimate of a normal sample: relative se sqrt(2/n) = 1%; allow 5 se.
        assert!(((sa / nf).sqrt() / 10.0 - 1.0).abs() < 0.05);
        assert!(((sb / nf).sqrt() / 10.0 - 1.0).abs() < 0.05);
        // Correlation se 1/sqrt(n) = 0.7%; allow 5 se.
        assert!((sab / nf / 100.0).abs() < 0.035);
        assert!(matches!(
            t.with_noise_arcsec(-1.0, 0),
            Err(ThreeAxisError::Model(crate::Error::Negative { parameter: "sigma_arcsec", .. }))
        ));
    }
}
