//! The streaming MEKF: the same filter as [`Mekf::run`](super::Mekf::run), one step at a time,
//! for a real-time loop. Fixed-size state, no allocation, `no_std` without `alloc`.

use super::error::EstimationError;
use super::math::{
    angle_difference, bias_sensitivity, corrected_rotation, focal_plane, scalar_update, unit_quaternion,
};
use super::tuning::{MeasurementNoise, Mekf};
use crate::error::{self, Error};
use crate::propagation::Propagation;
use crate::real::Real;
use crate::three_axis::{
    ARCSEC_PER_RAD, AttitudeEstimate, GyroSample3, StarObservation, StarResidual, ThreeAxisError,
};
use crate::time::Time;
use nalgebra::{Matrix3, Matrix6, Rotation3, Unit, UnitQuaternion, Vector2, Vector3, Vector6};

/// Which of the MEKF's two attitudes at an observation time: before or after its update (the
/// residuals a [`StreamingMekf::update`] reports, the attitude a `MekfEstimate` returns).
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Mekf, Problem, Update};
/// use pseudonoise::three_axis::{AttitudeEstimate, GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// let gyro: Vec<_> = (0..=4)
///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
///     .collect();
/// let obs: Vec<_> = [Vector3::z(), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)]
///     .iter()
///     .enumerate()
///     .map(|(n, d)| {
///         let d = Unit::new_normalize(*d);
///         StarObservation { time: Time::new(1.0), tracker: 0, star: n, measured: d, reference: d }
///     })
///     .collect();
/// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
/// let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, 0.0, 0.0));
/// let out = Mekf::default().run(&problem, start, Vector3::zeros())?;
/// let t = Time::new(1.0);
/// let before = out.estimate(&problem, Update::Before)?.attitude(t);
/// let after = out.estimate(&problem, Update::After)?.attitude(t);
/// // The update pulls the 1e-4 rad start error towards the stars (true attitude: identity).
/// assert_eq!(before, start);
/// assert!(after.angle() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Update {
    /// The attitude before the update at each observation time: the previous posterior carried
    /// forward by the gyro. Residuals against it are the filter's innovations
    /// (`MekfOutput::pre_update`).
    Before,
    /// The attitude after the update at each observation time ([`MekfState::attitude`]).
    /// Residuals against it are `MekfOutput::post_update`.
    After,
}

/// The filter state after the update at one time.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::*;
/// use pseudonoise::three_axis::{GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
/// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
/// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
/// let gyro: Vec<_> = (0..=10)
///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
///     .collect();
/// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
/// let mut obs = Vec::new();
/// for k in 0..5 {
///     for (n, s) in stars.iter().enumerate() {
///         let d = Unit::new_normalize(*s);
///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
///     }
/// }
/// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
/// let out = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
/// let states: &[MekfState<f64>] = &out.states;
/// assert_eq!(states.len(), problem.epoch_count()); // one state per observation time
/// assert!(states.windows(2).all(|w| w[0].time.value() < w[1].time.value()));
/// assert_eq!(states[0].time, problem.first_time());
/// // The Joseph-form updates keep the covariance exactly symmetric.
/// assert!(states.iter().all(|s| s.covariance == s.covariance.transpose()));
/// # Ok::<(), EstimationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MekfState<T: Real> {
    /// Time tag of the observations just processed (or, from [`StreamingMekf::predict`], the
    /// time predicted to).
    pub time: Time<T>,
    /// Attitude estimate, GCI → body.
    pub attitude: UnitQuaternion<T>,
    /// Bias estimate, rad/s.
    pub bias: Vector3<T>,
    /// Covariance of `(δθ, δb)`: rad², rad²/s, rad²/s².
    pub covariance: Matrix6<T>,
}

/// One star tracker as the filter sees it: its alignment (body → tracker, `v_tracker = S · v_body`)
/// and the measurement noise it assumes on each focal-plane angle (`[x, y]`: `atan2(x, z)`,
/// `atan2(y, z)`).
///
/// Per-axis noise is how a filter is told about pseudonoise, which is large on one focal-plane
/// axis and small on the other (`docs/estimation.md`, "Pseudonoise-aware tuning");
/// [`TrackerFrame::new`] gives both axes the same noise.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{MeasurementNoise, TrackerFrame};
/// let s = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
/// let frame = TrackerFrame::with_axis_noise(s, [MeasurementNoise::new(2.0)?, MeasurementNoise::new(5.0)?])?;
/// assert!((frame.noise()[1].sigma_arcsec() - 5.0).abs() < 1e-12);
/// // The boresight (tracker z) is body y for this alignment.
/// assert!((frame.alignment().inverse() * Vector3::z() - Vector3::y()).norm() < 1e-15);
/// let refused = TrackerFrame::new(UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0)), MeasurementNoise::new(1.0)?);
/// assert!(refused.is_err()); // not a unit quaternion
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerFrame<T: Real> {
    alignment: Matrix3<T>,
    noise: [MeasurementNoise<T>; 2],
    variance: [T; 2],
}

impl<T: Real> TrackerFrame<T> {
    /// A tracker with alignment `alignment` (body → tracker) and the same noise on both axes.
    ///
    /// # Errors
    /// [`EstimationError::NonUnitQuaternion`] / [`Error::NonFinite`] (in
    /// [`EstimationError::Model`]) naming `alignment` unless it is a finite unit quaternion (to
    /// `√ε`).
    ///
    /// # Example
    /// ```
    /// use nalgebra::UnitQuaternion;
    /// use pseudonoise::estimation::{MeasurementNoise, TrackerFrame};
    /// let frame = TrackerFrame::new(UnitQuaternion::from_euler_angles(0.1_f64, 0.0, 0.0), MeasurementNoise::new(2.0)?)?;
    /// assert_eq!(frame.noise()[0], frame.noise()[1]); // the same noise on both axes
    /// assert!((frame.alignment().angle() - 0.1).abs() < 1e-12); // acos of the trace: ~1e-14
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(alignment: UnitQuaternion<T>, noise: MeasurementNoise<T>) -> Result<Self, EstimationError> {
        Self::with_axis_noise(alignment, [noise; 2])
    }

    /// A tracker with a noise per focal-plane axis `[x, y]`.
    ///
    /// # Errors
    /// As [`TrackerFrame::new`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::UnitQuaternion;
    /// use pseudonoise::estimation::{MeasurementNoise, TrackerFrame};
    /// let n = [MeasurementNoise::new(1.0)?, MeasurementNoise::new(1.0)?.with_pseudonoise(2e-5)?];
    /// let frame = TrackerFrame::with_axis_noise(UnitQuaternion::identity(), n)?;
    /// assert!(frame.noise()[1].sigma_arcsec() > 4.2 && frame.noise()[0].sigma_arcsec() == 1.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_axis_noise(
        alignment: UnitQuaternion<T>,
        noise: [MeasurementNoise<T>; 2],
    ) -> Result<Self, EstimationError> {
        let alignment = unit_quaternion("alignment", alignment)?;
        Ok(Self::from_matrix(alignment.to_rotation_matrix().into_inner(), noise))
    }

    /// From a body → tracker matrix already validated (the batch run's alignments).
    pub(crate) fn from_matrix(alignment: Matrix3<T>, noise: [MeasurementNoise<T>; 2]) -> Self {
        let variance = noise.map(|n| n.sigma_rad() * n.sigma_rad());
        Self { alignment, noise, variance }
    }

    /// The alignment, body → tracker.
    pub fn alignment(&self) -> Rotation3<T> {
        Rotation3::from_matrix_unchecked(self.alignment)
    }

    /// The assumed noise per focal-plane axis `[x, y]`.
    pub fn noise(&self) -> [MeasurementNoise<T>; 2] {
        self.noise
    }

    /// Residuals (rad) and body-frame Jacobian rows of one observation given the attitude
    /// matrix `C` (GCI → body) at its time, and the predicted tracker-frame direction.
    #[inline(always)]
    pub(crate) fn measure(
        &self,
        o: &StarObservation<T>,
        c: &Matrix3<T>,
    ) -> ([T; 2], [Vector3<T>; 2], Vector3<T>) {
        let s = &self.alignment;
        let v = s * (c * o.reference.into_inner());
        let (r, h) = focal_plane(&o.measured, &v);
        (r, [s.tr_mul(&h[0]), s.tr_mul(&h[1])], v)
    }

    /// [`Self::measure`]'s residuals and predicted direction without the Jacobian rows (the
    /// same operations, so the same values bit for bit).
    #[inline(always)]
    pub(crate) fn residuals(&self, o: &StarObservation<T>, c: &Matrix3<T>) -> ([T; 2], Vector3<T>) {
        let v = self.alignment * (c * o.reference.into_inner());
        let m = &o.measured;
        ([angle_difference(m.x, m.z, v.x, v.z), angle_difference(m.y, m.z, v.y, v.z)], v)
    }
}

/// The time and gyro bracket of the last update: where the next propagation starts.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Anchor<T: Real> {
    time: Time<T>,
    s0: GyroSample3<T>,
    s1: GyroSample3<T>,
    u: T,
}

/// The multiplicative EKF one step at a time, for a real-time loop or flight code: feed gyro
/// samples with [`propagate`](Self::propagate), the star observations of each exposure with
/// [`update`](Self::update), read the state at any time.
///
/// The model, the equations and the numbers are those of [`Mekf::run`] (which is a loop over
/// this type, bit for bit):
/// - the filter holds the two latest gyro samples (integrating-gyro rotations
///   [`GyroSample3`], bias model from the gyro reference epoch `t_ref`);
/// - an update at time `t` carries the last posterior to `t` in one step (attitude through the
///   bias-corrected gyro rotations, covariance through the Farrenkopf process noise over the
///   whole interval), then updates with each star's two focal-plane angles, then resets;
/// - with [`Propagation::Interpolate`] an observation at `t` can be processed once a gyro sample
///   at or after `t` has been fed and the one before `t` is still held (a sample at `t` itself
///   is enough); with
///   [`Propagation::Extrapolate`], from the two latest samples at or before `t`, up to one gyro
///   interval past the latest (`u ≤ 2`).
///
/// The initial attitude and bias are the estimate at the time of the first update (as in
/// [`Mekf::run`]); [`reset`](Self::reset) starts over the same way. Every step validates its
/// input and, on error, leaves the filter as it was. No step allocates.
///
/// As an [`AttitudeEstimate`] the filter gives its current estimate carried by the gyro to any
/// time the held samples reach, so a filter running live yields its pre-update star residuals
/// through [`star_residuals`](crate::three_axis::star_residuals).
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Mekf, MeasurementNoise, ProcessNoise, StreamingMekf, TrackerFrame, Update};
/// use pseudonoise::three_axis::{ARCSEC_PER_RAD, GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// // At rest at `truth`; a body-aligned tracker sees three stars every 2 s; gyro samples every 1 s.
/// let truth = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
/// let tuning = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
/// let frames = [TrackerFrame::new(UnitQuaternion::identity(), tuning.noise())?];
/// let start = UnitQuaternion::from_scaled_axis(Vector3::new(2e-4, 0.0, 0.0)) * truth; // 41″ off
/// let mut filter = StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), start, Vector3::zeros())?;
/// let mut innovations = Vec::new();
/// for k in 0..=10_i64 {
///     let t = k as f64;
///     filter.propagate(GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::identity() })?;
///     // Interpolation: the exposure at t − 1 (even t − 1) is processed once the sample at t is in.
///     if k % 2 == 1 {
///         let obs: Vec<_> = [Vector3::z(), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)]
///             .iter()
///             .enumerate()
///             .map(|(n, d)| {
///                 let measured = Unit::new_normalize(*d);
///                 let reference = Unit::new_normalize(truth.inverse() * measured.into_inner());
///                 StarObservation { time: Time::new(t - 1.0), tracker: 0, star: n, measured, reference }
///             })
///             .collect();
///         filter.update(&obs, &frames, |phase, r| {
///             if phase == Update::Before {
///                 innovations.push(r.residual_arcsec.norm());
///             }
///         })?;
///     }
/// }
/// assert_eq!(innovations.len(), 15); // 5 exposures × 3 stars
/// assert!(innovations[0] > 40.0 && innovations[14] < 0.1);
/// let state = filter.state().expect("updated");
/// assert_eq!(state.time, Time::new(8.0));
/// assert!(state.attitude.angle_to(&truth) * ARCSEC_PER_RAD < 0.05);
/// // Between the samples held (9 s and 10 s) the estimate can be read at any time.
/// assert!(filter.predict(Time::new(9.5))?.attitude.angle_to(&truth) * ARCSEC_PER_RAD < 0.05);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamingMekf<T: Real> {
    tuning: Mekf<T>,
    mode: Propagation,
    gyro_epoch: Time<T>,
    /// The two latest gyro samples, older first.
    held: [Option<GyroSample3<T>>; 2],
    anchor: Option<Anchor<T>>,
    attitude: UnitQuaternion<T>,
    bias: Vector3<T>,
    covariance: Matrix6<T>,
    updates: u64,
}

/// Pre-update residuals [`StreamingMekf::update`] keeps from its first pass without allocating
/// (beyond, they are measured again after the update).
const KEPT: usize = 32;

/// Checks the observations of one update (finite, of a known tracker, in front of it, one time
/// tag) as [`Problem::new`](super::Problem::new) does; returns their time and the smallest
/// measurement variance of their trackers.
fn validated<'o, T: Real + 'o, I: Iterator<Item = &'o StarObservation<T>>>(
    observations: I,
    trackers: &[TrackerFrame<T>],
) -> Result<(Time<T>, T), EstimationError> {
    let mut time = None;
    let mut smallest_variance = T::of(f64::INFINITY);
    for (i, o) in observations.enumerate() {
        let finite = |v: &Vector3<T>| v.iter().all(|x| x.finite());
        if !(o.time.value().finite() && finite(&o.measured) && finite(&o.reference)) {
            return Err(EstimationError::NonFiniteData { what: "star observation", index: i });
        }
        let Some(frame) = trackers.get(o.tracker) else {
            return Err(EstimationError::UnknownTracker {
                index: i,
                tracker: o.tracker,
                trackers: trackers.len(),
            });
        };
        if o.measured.z <= T::zero() {
            return Err(EstimationError::BehindTracker { index: i, z: o.measured.z.as_f64() });
        }
        let t = *time.get_or_insert(o.time);
        if o.time.since(t) != T::zero() {
            return Err(EstimationError::MixedTimes {
                index: i,
                time: o.time.value().as_f64(),
                expected: t.value().as_f64(),
            });
        }
        smallest_variance = smallest_variance.min(frame.variance[0]).min(frame.variance[1]);
    }
    match time {
        Some(t) => Ok((t, smallest_variance)),
        None => Err(EstimationError::NoObservations),
    }
}

/// Checks a covariance of `(δθ, δb)`: finite, symmetric to a few ulps of its largest entry, and
/// positive definite (a Cholesky factor exists). Returns it exactly symmetrised.
fn checked_covariance<T: Real>(p: Matrix6<T>) -> Result<Matrix6<T>, EstimationError> {
    if !p.iter().all(|x| x.finite()) {
        return Err(EstimationError::InvalidCovariance { reason: "it has a non-finite entry" });
    }
    let scale = p.amax();
    if (p - p.transpose()).amax() > T::of(8.0) * T::epsilon() * scale {
        return Err(EstimationError::InvalidCovariance { reason: "it is not symmetric" });
    }
    let p = (p + p.transpose()) * T::of(0.5);
    if nalgebra::Cholesky::new(p).is_none() {
        return Err(EstimationError::InvalidCovariance { reason: "it is not positive definite" });
    }
    Ok(p)
}

impl<T: Real> StreamingMekf<T> {
    /// A filter with `tuning`'s process noise, initial covariance
    /// ([`Mekf::initial_covariance`]) and update passes, propagating by `mode`, for a gyro whose
    /// accumulated rotations start at `gyro_epoch` (the bias model's `t_ref`), from an attitude
    /// estimate (GCI → body) and a bias estimate (rad/s) that hold at the first update's time.
    ///
    /// The measurement noise comes with each [`TrackerFrame`] (for `tuning`'s own, build the
    /// frames with [`TrackerFrame::new`]`(alignment, tuning.noise())`).
    ///
    /// # Errors
    /// [`Error::UnsupportedPropagation`] (in [`EstimationError::Model`]) for a mode other than
    /// the two straight-line ones; [`Error::NonFinite`] naming `initial_bias` or `gyro_epoch`;
    /// for the attitude as [`Mekf::run`].
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Mekf, StreamingMekf};
    /// use pseudonoise::{Error, Propagation, Time};
    /// let tuning = Mekf::<f64>::default();
    /// let q = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    /// let f = StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), q, Vector3::zeros())?;
    /// assert_eq!((f.attitude_estimate(), f.covariance(), f.state()), (q, tuning.initial_covariance(), None));
    /// let bad = StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), q, Vector3::new(f64::NAN, 0.0, 0.0));
    /// assert!(matches!(bad, Err(pseudonoise::estimation::EstimationError::Model(Error::NonFinite { parameter: "initial_bias", .. }))));
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn new(
        tuning: &Mekf<T>,
        mode: Propagation,
        gyro_epoch: Time<T>,
        initial_attitude: UnitQuaternion<T>,
        initial_bias: Vector3<T>,
    ) -> Result<Self, EstimationError> {
        if !mode.is_linear() {
            return Err(Error::UnsupportedPropagation { mode, context: "the streaming MEKF" }.into());
        }
        let (attitude, bias) = Self::checked_start(initial_attitude, initial_bias)?;
        error::finite("gyro_epoch", gyro_epoch.value())?;
        Ok(Self {
            tuning: *tuning,
            mode,
            gyro_epoch,
            held: [None, None],
            anchor: None,
            attitude,
            bias,
            covariance: tuning.initial_covariance(),
            updates: 0,
        })
    }

    fn checked_start(
        attitude: UnitQuaternion<T>,
        bias: Vector3<T>,
    ) -> Result<(UnitQuaternion<T>, Vector3<T>), EstimationError> {
        if let Some(&x) = bias.iter().find(|x| !x.finite()) {
            return Err(Error::NonFinite { parameter: "initial_bias", value: x.as_f64() }.into());
        }
        Ok((unit_quaternion("initial_attitude", attitude)?, bias))
    }

    /// Starts from covariance `p` instead of the tuning's.
    ///
    /// # Errors
    /// [`EstimationError::InvalidCovariance`] unless `p` is finite, symmetric (to a few ulps) and
    /// positive definite.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Matrix6, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{EstimationError, Mekf, StreamingMekf};
    /// use pseudonoise::{Propagation, Time};
    /// let f = StreamingMekf::new(&Mekf::<f64>::default(), Propagation::Extrapolate, Time::new(0.0), UnitQuaternion::identity(), Vector3::zeros())?;
    /// let p = Matrix6::from_diagonal_element(1e-8);
    /// assert_eq!(f.with_covariance(p)?.covariance(), p);
    /// let mut q = p;
    /// q[(0, 1)] = 1e-8; // not symmetric
    /// assert!(matches!(f.with_covariance(q), Err(EstimationError::InvalidCovariance { .. })));
    /// assert!(f.with_covariance(Matrix6::zeros()).is_err()); // not positive definite
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn with_covariance(mut self, p: Matrix6<T>) -> Result<Self, EstimationError> {
        self.covariance = checked_covariance(p)?;
        Ok(self)
    }

    /// Starts over from an attitude, a bias and a covariance that hold at the next update's time
    /// (as [`StreamingMekf::new`]); the gyro samples held are kept.
    ///
    /// # Errors
    /// As [`StreamingMekf::new`] and [`StreamingMekf::with_covariance`]; on error the filter is
    /// unchanged.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Mekf, StreamingMekf};
    /// use pseudonoise::{Propagation, Time};
    /// let tuning = Mekf::<f64>::default();
    /// let mut f = StreamingMekf::new(&tuning, Propagation::Extrapolate, Time::new(0.0), UnitQuaternion::identity(), Vector3::zeros())?;
    /// let q = UnitQuaternion::from_euler_angles(0.0, 0.1, 0.0);
    /// f.reset(q, Vector3::new(1e-7, 0.0, 0.0), tuning.initial_covariance())?;
    /// assert_eq!((f.attitude_estimate(), f.bias_estimate().x, f.state()), (q, 1e-7, None));
    /// assert!(f.reset(q, Vector3::new(f64::NAN, 0.0, 0.0), tuning.initial_covariance()).is_err());
    /// assert_eq!(f.attitude_estimate(), q); // unchanged by the refused reset
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn reset(
        &mut self,
        attitude: UnitQuaternion<T>,
        bias: Vector3<T>,
        covariance: Matrix6<T>,
    ) -> Result<(), EstimationError> {
        let (attitude, bias) = Self::checked_start(attitude, bias)?;
        let covariance = checked_covariance(covariance)?;
        self.attitude = attitude;
        self.bias = bias;
        self.covariance = covariance;
        self.anchor = None;
        Ok(())
    }

    /// Feeds the next gyro sample (time tags strictly increasing).
    ///
    /// # Errors
    /// [`EstimationError::NonFiniteInput`] for a non-finite time or rotation;
    /// [`EstimationError::NotLater`] unless later than the previous sample. On error the
    /// filter is unchanged.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{EstimationError, Mekf, StreamingMekf};
    /// use pseudonoise::three_axis::GyroSample3;
    /// use pseudonoise::{Propagation, Time};
    /// let mut f = StreamingMekf::new(&Mekf::<f64>::default(), Propagation::Extrapolate, Time::new(0.0), UnitQuaternion::identity(), Vector3::zeros())?;
    /// let s = |k: i64, t: f64| GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::identity() };
    /// f.propagate(s(0, 0.0))?;
    /// f.propagate(s(1, 0.5))?;
    /// assert!(matches!(f.propagate(s(2, 0.5)), Err(EstimationError::NotLater { what: "gyro sample", .. })));
    /// assert!(matches!(f.propagate(s(2, f64::NAN)), Err(EstimationError::NonFiniteInput { .. })));
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn propagate(&mut self, sample: GyroSample3<T>) -> Result<(), EstimationError> {
        if !(sample.time.value().finite() && sample.rotation.coords.iter().all(|x| x.finite())) {
            return Err(EstimationError::NonFiniteInput { what: "gyro sample" });
        }
        if let Some(newest) = &self.held[1]
            && sample.time.since(newest.time) <= T::zero()
        {
            return Err(EstimationError::NotLater {
                what: "gyro sample",
                time: sample.time.value().as_f64(),
                previous: newest.time.value().as_f64(),
            });
        }
        self.held = [self.held[1], Some(sample)];
        Ok(())
    }

    /// The two held samples and the fraction `u` the mode uses at time `t`.
    fn bracket(&self, t: Time<T>) -> Result<(GyroSample3<T>, GyroSample3<T>, T), EstimationError> {
        let missing =
            EstimationError::Model(Error::InsufficientGyroData { mode: self.mode, time: t.value().as_f64() });
        let (a, b) = match self.held {
            [Some(a), Some(b)] => (a, b),
            // Interpolation at the time tag of the only sample held: that sample's rotation
            // (what the pair starting at it gives at u = 0, bit for bit).
            [None, Some(b)] if self.mode == Propagation::Interpolate && t.since(b.time) == T::zero() => {
                return Ok((b, b, T::zero()));
            }
            _ => return Err(missing),
        };
        let passed = EstimationError::GyroPassed {
            mode: self.mode,
            time: t.value().as_f64(),
            held: [a.time.value().as_f64(), b.time.value().as_f64()],
        };
        let u = t.since(a.time) / b.time.since(a.time);
        // `new` admits the two straight-line schemes only.
        if self.mode.interpolates() {
            if t.since(a.time) < T::zero() {
                return Err(passed);
            }
            if t.since(b.time) > T::zero() {
                return Err(missing);
            }
        } else {
            if t.since(b.time) < T::zero() {
                return Err(passed);
            }
            if u > T::of(2.0) {
                return Err(missing);
            }
        }
        Ok((a, b, u))
    }

    /// The last posterior carried to `t` through the bracket `(s0, s1, u)`: attitude and
    /// covariance (the batch filter's propagation step, operation for operation).
    fn carried(
        &self,
        an: &Anchor<T>,
        t: Time<T>,
        (s0, s1, u): (GyroSample3<T>, GyroSample3<T>, T),
    ) -> (UnitQuaternion<T>, Matrix6<T>) {
        let (epoch, bias) = (self.gyro_epoch, &self.bias);
        let r0 = corrected_rotation(&an.s0, &an.s1, an.time, epoch, bias);
        let r1 = corrected_rotation(&s0, &s1, t, epoch, bias);
        let g0 = bias_sensitivity(an.s0.time, an.s1.time, an.u, epoch, bias);
        let g1 = bias_sensitivity(s0.time, s1.time, u, epoch, bias);
        let step = r1 * r0.inverse();
        let attitude = step * self.attitude;
        let phi = step.to_rotation_matrix().into_inner();
        let mut f = Matrix6::identity();
        f.fixed_view_mut::<3, 3>(0, 0).copy_from(&phi);
        f.fixed_view_mut::<3, 3>(0, 3).copy_from(&(g1 - phi * g0));
        let dt = t.since(an.time);
        let p = f * self.covariance * f.transpose() + self.tuning.process.discrete(dt);
        (attitude, (p + p.transpose()) * T::of(0.5))
    }

    /// Processes the star observations of one exposure time (one or several trackers; all with
    /// the same time tag, later than the last update's): propagation to their time, the update,
    /// the reset. `trackers[j]` is tracker `j`'s frame (alignment and assumed noise).
    ///
    /// `residual` receives the residual of every observation before the update (the
    /// innovations, [`Update::Before`], in the given order), then after it ([`Update::After`]),
    /// once the update has succeeded. Returns the new state.
    ///
    /// # Errors
    /// On error nothing is reported and the filter is unchanged:
    /// - [`EstimationError::NoObservations`] for none;
    /// - [`EstimationError::NonFiniteData`], [`EstimationError::UnknownTracker`],
    ///   [`EstimationError::BehindTracker`] (positions in the given order) as
    ///   [`Problem::new`](super::Problem::new); [`EstimationError::MixedTimes`] when the time
    ///   tags differ;
    /// - [`EstimationError::NotLater`] unless later than the last update;
    /// - [`Error::InsufficientGyroData`] (in [`EstimationError::Model`]) when the gyro samples
    ///   fed so far do not reach the time yet, [`EstimationError::GyroPassed`] when later
    ///   samples have already displaced the ones the mode needs;
    /// - [`EstimationError::IllConditioned`] when the prior attitude variance exceeds `1/ε`
    ///   times a measurement variance;
    /// - [`EstimationError::Diverged`] when the updated state is not finite.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{EstimationError, Mekf, StreamingMekf, TrackerFrame, Update};
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Error, Propagation, Time};
    /// let tuning = Mekf::<f64>::default();
    /// let frames = [TrackerFrame::new(UnitQuaternion::identity(), tuning.noise())?];
    /// let mut f = StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), UnitQuaternion::identity(), Vector3::zeros())?;
    /// let d = Unit::new_normalize(Vector3::new(0.01, 0.02, 1.0));
    /// let obs = [StarObservation { time: Time::new(0.5), tracker: 0, star: 0, measured: d, reference: d }];
    /// f.propagate(GyroSample3 { index: 0, time: Time::new(0.0), rotation: UnitQuaternion::identity() })?;
    /// // Interpolation to 0.5 s needs the sample after it: the update waits.
    /// let early = f.update(&obs, &frames, |_, _| {});
    /// assert!(matches!(early, Err(EstimationError::Model(Error::InsufficientGyroData { .. }))));
    /// f.propagate(GyroSample3 { index: 1, time: Time::new(1.0), rotation: UnitQuaternion::identity() })?;
    /// let mut seen = Vec::new();
    /// let state = f.update(&obs, &frames, |phase, r| seen.push((phase, r.residual_arcsec)))?;
    /// assert_eq!(state.time, Time::new(0.5));
    /// // At the true attitude: zero residuals before and after.
    /// assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), [Update::Before, Update::After]);
    /// assert!(seen.iter().all(|(_, r)| r.norm() < 1e-9));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn update<'o, I, F>(
        &mut self,
        observations: I,
        trackers: &[TrackerFrame<T>],
        mut residual: F,
    ) -> Result<MekfState<T>, EstimationError>
    where
        T: 'o,
        I: IntoIterator<Item = &'o StarObservation<T>>,
        I::IntoIter: Clone,
        F: FnMut(Update, &StarResidual<T>),
    {
        let observations = observations.into_iter();
        let (t, smallest_variance) = validated(observations.clone(), trackers)?;
        // The pre-update residuals are those of the first pass's measurements: kept here for the
        // first `KEPT` observations (no allocation), measured again after the update beyond.
        let mut kept = [([T::zero(); 2], Vector3::zeros()); KEPT];
        let mut count = 0;
        let (state, before) =
            self.step(t, smallest_variance, observations.clone(), trackers, |n, _, res, v| {
                if let Some(slot) = kept.get_mut(n) {
                    *slot = (res, *v);
                    count = n + 1;
                }
            })?;
        for (n, o) in observations.clone().enumerate() {
            let (res, v) = match kept.get(n) {
                Some(k) if n < count => *k,
                _ => trackers[o.tracker].residuals(o, &before),
            };
            residual(Update::Before, &record(o, res, &v));
        }
        let after = state.attitude.to_rotation_matrix().into_inner();
        for o in observations {
            let (res, v) = trackers[o.tracker].residuals(o, &after);
            residual(Update::After, &record(o, res, &v));
        }
        Ok(state)
    }

    /// [`StreamingMekf::update`] for observations a [`Problem`](super::Problem) has validated
    /// (finite, in front of their tracker, of a tracker in `trackers`, all at time `t`): the
    /// same step, bit for bit, without checking the observations again; the residuals are
    /// appended to `pre` and `post`. On error the filter and both vectors are unchanged.
    #[cfg(feature = "alloc")]
    pub(crate) fn update_validated<'o, I>(
        &mut self,
        t: Time<T>,
        observations: I,
        trackers: &[TrackerFrame<T>],
        pre: &mut alloc::vec::Vec<StarResidual<T>>,
        post: &mut alloc::vec::Vec<StarResidual<T>>,
    ) -> Result<MekfState<T>, EstimationError>
    where
        T: 'o,
        I: Iterator<Item = &'o StarObservation<T>> + Clone,
    {
        let smallest_variance = observations.clone().fold(T::of(f64::INFINITY), |a, o| {
            let v = &trackers[o.tracker].variance;
            a.min(v[0]).min(v[1])
        });
        let start = pre.len();
        // The first pass measures every observation at the prior attitude: its residuals are the
        // pre-update ones, recorded as they come (and dropped again if the update fails).
        let result = self.step(t, smallest_variance, observations.clone(), trackers, |_, o, res, v| {
            pre.push(record(o, res, v));
        });
        let (state, before) = match result {
            Ok(done) => done,
            Err(e) => {
                pre.truncate(start);
                return Err(e);
            }
        };
        if pre.len() == start {
            // No first pass (an update with zero passes): measure at the prior attitude.
            for o in observations.clone() {
                let (res, v) = trackers[o.tracker].residuals(o, &before);
                pre.push(record(o, res, &v));
            }
        }
        let after = state.attitude.to_rotation_matrix().into_inner();
        for o in observations {
            let (res, v) = trackers[o.tracker].residuals(o, &after);
            post.push(record(o, res, &v));
        }
        Ok(state)
    }

    /// The update at `t` for observations already validated: propagation, the update passes,
    /// the reset. `first(n, o, residuals, v)` receives each observation's first-pass measurement
    /// at the prior attitude (its pre-update residuals and predicted direction). Returns the new
    /// state and the prior attitude matrix; on error the filter is unchanged.
    fn step<'o, I, K>(
        &mut self,
        t: Time<T>,
        smallest_variance: T,
        observations: I,
        trackers: &[TrackerFrame<T>],
        mut first: K,
    ) -> Result<(MekfState<T>, Matrix3<T>), EstimationError>
    where
        T: 'o,
        I: Iterator<Item = &'o StarObservation<T>> + Clone,
        K: FnMut(usize, &StarObservation<T>, [T; 2], &Vector3<T>),
    {
        if let Some(an) = &self.anchor
            && t.since(an.time) <= T::zero()
        {
            return Err(EstimationError::NotLater {
                what: "update",
                time: t.value().as_f64(),
                previous: an.time.value().as_f64(),
            });
        }
        let bracket = self.bracket(t)?;
        let (attitude, prior) = match &self.anchor {
            Some(an) => self.carried(an, t, bracket),
            None => (self.attitude, self.covariance),
        };
        // The update shrinks the attitude variance by r/(σ² + r): the covariance update keeps
        // about log₁₀(1/(ε·ratio)) digits, none beyond 1/ε (see `Mekf::run`).
        let largest = prior[(0, 0)].max(prior[(1, 1)]).max(prior[(2, 2)]);
        let ratio = largest / smallest_variance;
        let limit = T::one() / T::epsilon();
        if !ratio.finite() || ratio > limit {
            return Err(EstimationError::IllConditioned { condition: ratio.as_f64(), limit: limit.as_f64() });
        }
        let mut p = prior;
        let mut x = Vector6::zeros();
        let mut before = attitude.to_rotation_matrix().into_inner();
        for pass in 0..self.tuning.iterations {
            let lin = UnitQuaternion::from_scaled_axis(Vector3::new(x[0], x[1], x[2])) * attitude;
            let c = lin.to_rotation_matrix().into_inner();
            if pass == 0 {
                before = c;
            }
            let d = Vector3::new(x[0], x[1], x[2]);
            p = prior;
            x = Vector6::zeros();
            for (n, o) in observations.clone().enumerate() {
                let frame = &trackers[o.tracker];
                let (res, h, v) = frame.measure(o, &c);
                if pass == 0 {
                    first(n, o, res, &v);
                }
                for a in 0..2 {
                    scalar_update(&mut p, &mut x, &h[a], res[a] + h[a].dot(&d), frame.variance[a]);
                }
            }
        }
        let attitude_post = UnitQuaternion::from_scaled_axis(Vector3::new(x[0], x[1], x[2])) * attitude;
        let bias_post = self.bias + Vector3::new(x[3], x[4], x[5]);
        // Every value checked (no early exit), so the loop is plain arithmetic.
        let all_finite = |v: &[T]| v.iter().fold(true, |a, x| a & x.finite());
        let finite = all_finite(attitude_post.coords.as_slice())
            & all_finite(bias_post.as_slice())
            & all_finite(p.as_slice());
        if !finite {
            return Err(EstimationError::Diverged { time: t.value().as_f64() });
        }
        let (s0, s1, u) = bracket;
        self.attitude = attitude_post;
        self.bias = bias_post;
        self.covariance = p;
        self.anchor = Some(Anchor { time: t, s0, s1, u });
        self.updates += 1;
        Ok((MekfState { time: t, attitude: attitude_post, bias: bias_post, covariance: p }, before))
    }

    /// The estimate at `t` (not before the last update), with its covariance, as the next
    /// update at `t` would start from: the last posterior carried by the gyro to `t`; before the
    /// first update, the initial estimate (which holds at the first update's time). The filter
    /// is not changed.
    ///
    /// # Errors
    /// [`Error::NonFinite`] (in [`EstimationError::Model`]) for a non-finite `t`;
    /// [`EstimationError::NotLater`] for `t` before the last update;
    /// [`Error::InsufficientGyroData`] (in [`EstimationError::Model`]) or
    /// [`EstimationError::GyroPassed`] when the held gyro samples do not reach `t` in the mode.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Mekf, StreamingMekf};
    /// use pseudonoise::three_axis::GyroSample3;
    /// use pseudonoise::{Propagation, Time};
    /// // A constant rate of 1e-3 rad/s about body z: the gyro's accumulated rotation is exp(−ω t).
    /// let w = Vector3::new(0.0, 0.0, 1e-3);
    /// let s = |k: i64| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::from_scaled_axis(-w * k as f64) };
    /// let tuning = Mekf::<f64>::default();
    /// let mut f = StreamingMekf::new(&tuning, Propagation::Extrapolate, Time::new(0.0), UnitQuaternion::identity(), Vector3::zeros())?;
    /// f.propagate(s(0))?;
    /// f.propagate(s(1))?;
    /// // Before any update the initial estimate is the state at any reachable time…
    /// assert_eq!(f.predict(Time::new(1.5))?.attitude, UnitQuaternion::identity());
    /// // …and the covariance has not grown.
    /// assert_eq!(f.predict(Time::new(1.5))?.covariance, tuning.initial_covariance());
    /// // Beyond one interval past the latest sample, extrapolation stops.
    /// assert!(f.predict(Time::new(2.5)).is_err());
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn predict(&self, t: Time<T>) -> Result<MekfState<T>, EstimationError> {
        error::finite("time", t.value())?;
        if let Some(an) = &self.anchor
            && t.since(an.time) < T::zero()
        {
            return Err(EstimationError::NotLater {
                what: "prediction",
                time: t.value().as_f64(),
                previous: an.time.value().as_f64(),
            });
        }
        let bracket = self.bracket(t)?;
        let (attitude, covariance) = match &self.anchor {
            Some(an) => self.carried(an, t, bracket),
            None => (self.attitude, self.covariance),
        };
        Ok(MekfState { time: t, attitude, bias: self.bias, covariance })
    }

    /// The state after the last update (`None` before the first).
    pub fn state(&self) -> Option<MekfState<T>> {
        let an = self.anchor.as_ref()?;
        Some(MekfState {
            time: an.time,
            attitude: self.attitude,
            bias: self.bias,
            covariance: self.covariance,
        })
    }

    /// The attitude estimate (GCI → body) at the last update, or the initial one before it.
    pub fn attitude_estimate(&self) -> UnitQuaternion<T> {
        self.attitude
    }

    /// The bias estimate (rad/s) at the last update, or the initial one before it.
    pub fn bias_estimate(&self) -> Vector3<T> {
        self.bias
    }

    /// The covariance of `(δθ, δb)` at the last update, or the initial one before it.
    pub fn covariance(&self) -> Matrix6<T> {
        self.covariance
    }

    /// Time of the last update (`None` before the first, and after a reset).
    pub fn last_update(&self) -> Option<Time<T>> {
        self.anchor.map(|a| a.time)
    }

    /// Updates since the filter was created.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The propagation mode.
    pub fn mode(&self) -> Propagation {
        self.mode
    }

    /// The tuning the filter was created with.
    pub fn tuning(&self) -> &Mekf<T> {
        &self.tuning
    }

    /// The gyro reference epoch `t_ref`.
    pub fn gyro_epoch(&self) -> Time<T> {
        self.gyro_epoch
    }
}

/// The residual record of an observation from residuals in radians and the predicted
/// tracker-frame direction `v` (not necessarily of unit norm).
#[inline]
pub(crate) fn record<T: Real>(o: &StarObservation<T>, r: [T; 2], v: &Vector3<T>) -> StarResidual<T> {
    let k = T::of(ARCSEC_PER_RAD);
    StarResidual {
        observation: *o,
        exposure: None,
        predicted: Unit::new_normalize(*v),
        residual_arcsec: Vector2::new(r[0] * k, r[1] * k),
        attitude_error_arcsec: None,
    }
}

/// The filter's current estimate at any time its held gyro samples reach
/// ([`StreamingMekf::predict`]'s attitude): the attitude a live filter predicts each exposure
/// from, so that [`star_residuals`](crate::three_axis::star_residuals) against it gives the
/// innovations the next [`update`](StreamingMekf::update) will see.
///
/// Where [`check_coverage`](AttitudeEstimate::check_coverage) refuses a time, the attitude is the
/// estimate at the last update, uncarried.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Mekf, MeasurementNoise, ProcessNoise, StreamingMekf, TrackerFrame, Update};
/// use pseudonoise::three_axis::*;
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
/// // The paper's two trackers on a vibrating spacecraft, an ideal gyro every 0.37 s.
/// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
/// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.14, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37)?);
/// let tuning = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
/// let frames = [
///     TrackerFrame::new(*trackers[0].alignment(), tuning.noise())?,
///     TrackerFrame::new(*trackers[1].alignment(), tuning.noise())?,
/// ];
/// let mut filter = StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), m.attitude(Time::new(0.0)), Vector3::zeros())?;
/// let mut k = 0_i64;
/// for exposure in 0..20_i64 {
///     let t = trackers[0].schedule().tag(exposure);
///     // Feed the gyro up to the first sample at or after the exposure.
///     while k == 0 || gyro.schedule().tag(k - 1).value() < t.value() {
///         filter.propagate(gyro.relative_sample(&m, k))?;
///         k += 1;
///     }
///     // The generator's residuals against the live filter are its coming innovations.
///     let mut via = Vec::new();
///     for tracker in &trackers {
///         via.extend(star_residuals(&m, tracker, &mut filter, Span::Indices { first: exposure, count: 1 })?);
///     }
///     let observations: Vec<_> = via.iter().map(|r| r.observation).collect();
///     let mut own = Vec::new();
///     filter.update(&observations, &frames, |phase, r| if phase == Update::Before { own.push(r.residual_arcsec) })?;
///     assert_eq!(own.len(), via.len());
///     for (a, b) in via.iter().zip(&own) {
///         assert!((a.residual_arcsec - b).amax() < 1e-9); // arcsec: the two formulas' rounding
///     }
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl<T: Real> AttitudeEstimate<T> for StreamingMekf<T> {
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T> {
        self.predict(t).map_or(self.attitude, |s| s.attitude)
    }

    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        for t in [first, last] {
            if self.predict(t).is_err() {
                return Err(ThreeAxisError::Model(Error::InsufficientGyroData {
                    mode: self.mode,
                    time: t.value().as_f64(),
                }));
            }
        }
        Ok(())
    }
}
