//! The data that cross the boundary between the 3-axis simulator and the estimators (and a
//! user's own telemetry): gyro samples and star observations.

use crate::real::Real;
use crate::time::Time;
use nalgebra::{Unit, UnitQuaternion, Vector3};

/// One 3-axis integrating-gyro sample.
///
/// `rotation` is the accumulated rotation since the gyro's reference epoch `t_ref`: the map from
/// body-frame coordinates at `t_ref` to body-frame coordinates at this sample's instant. If
/// `M(t)` maps GCI vectors to body vectors, an ideal gyro reports `M(t_k) · M(t_ref)ᵀ`, so the
/// attitude at the sample is `rotation · M(t_ref)`. (See `docs/conventions.md`.)
///
/// Rotations are stored as nalgebra unit quaternions acting on vectors (`q * v`), so the
/// quaternion of a passive rotation by θ about `x` (the paper's eq. 9) is
/// `UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -θ)`. A body turning at body rate ω
/// (rad/s) for `dt` has the increment `from_scaled_axis(-ω·dt)`.
///
/// **Bias model.** A gyro with constant rate bias `b` (rad/s, body axes) reports
/// `from_scaled_axis(-b·(t_k − t_ref)) · R_true,k`; an estimator removes a bias estimate `b̂` with
/// the exact inverse `from_scaled_axis(b̂·(t_k − t_ref)) · rotation`.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, GyroSample3, SingleAxisOscillation};
/// use pseudonoise::{RateSensor, Schedule, Sinusoid};
/// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-3, 0.5, 0.0)?)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.125)?).with_reference(0.0)?;
/// let s: GyroSample3<f64> = gyro.relative_sample(&m, 8);
/// assert_eq!((s.index, s.time.value()), (8, 1.0));
/// // The attitude at the sample is the accumulated rotation applied after M(t_ref).
/// let m_ref = gyro.reference_attitude(&m);
/// assert!((s.rotation * m_ref).angle_to(&m.attitude(s.time)) < 1e-15);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::GyroSample3Repr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct GyroSample3<T: Real> {
    /// Sample index `k` in the gyro schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// Accumulated rotation, body(t_ref) → body(t_k).
    pub rotation: UnitQuaternion<T>,
}

/// One star observation: a unit vector measured by a star tracker, with its catalogue direction.
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{Exposure, StarObservation, StarTracker};
/// use pseudonoise::{Schedule, Time};
/// let base = UnitQuaternion::identity();
/// let star = Unit::new_normalize(Vector3::new(0.01, 0.02, 1.0));
/// let tracker = StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 0.1, [star], &base)?.with_id(3);
/// let exposure = Exposure { index: 4, time: Time::new(4.0), attitude: base };
/// let obs: Vec<StarObservation<f64>> = tracker.observations(&exposure).collect();
/// assert_eq!((obs[0].time, obs[0].tracker, obs[0].star), (Time::new(4.0), 3, 0));
/// // Noise-free, identity alignment and attitude: the tracker sees the catalog direction itself.
/// assert!((obs[0].measured.into_inner() - star.into_inner()).norm() < 1e-15);
/// assert_eq!(obs[0].reference, star);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::StarObservationRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct StarObservation<T: Real> {
    /// Time tag of the exposure (seconds).
    pub time: Time<T>,
    /// Which tracker observed it (index into the user's list of trackers).
    pub tracker: usize,
    /// Which star of that tracker's catalogue.
    pub star: usize,
    /// The measured direction in the tracker frame (boresight = +z).
    pub measured: Unit<Vector3<T>>,
    /// The star's reference direction in GCI.
    pub reference: Unit<Vector3<T>>,
}
