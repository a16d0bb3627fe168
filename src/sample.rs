//! What sensors report: [`GyroSample`]s and [`Measurement`]s, with their time tags.

use crate::time::Time;

/// One 1-D gyro sample: the accumulated angle (rad) reported with its time tag.
///
/// # Example
/// ```
/// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid, Vibration};
/// let v = Sinusoid::new(2e-5_f64, 1.5, 0.3)?;
/// let g = Gyro::ideal(Schedule::new(0.1, 0.2)?);
/// let s = g.sample(&v, 4);
/// assert_eq!(s.index, 4);
/// assert_eq!(s.time, g.schedule().tag(4));
/// assert_eq!(s.angle, v.displacement_at(s.time)); // ideal gyro, exact tags
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>, A: serde::Deserialize<'de>"))
)]
pub struct GyroSample<T, A = T> {
    /// Sample index `k` in the gyro schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// Accumulated attitude: in 1-D the angle in radians, equal to θ(t_k) for an ideal gyro; in
    /// `three_axis` the attitude `M(t_k)` (GCI → body) the integrated rates reach.
    pub angle: A,
}

/// One 1-D displacement measurement (rad) with its time tag.
///
/// # Example
/// ```
/// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid, Vibration};
/// let v = Sinusoid::new(2e-5_f64, 1.5, 0.3)?;
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?);
/// let m = sensor.measure(&v, -3); // unbounded schedules have negative indices too
/// assert_eq!(m.index, -3);
/// assert!((m.time.value() + 0.3).abs() < 1e-16);
/// assert_eq!(m.value, v.displacement_at(m.time));
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>, A: serde::Deserialize<'de>"))
)]
pub struct Measurement<T, A = T> {
    /// Measurement index `j` in the sensor schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// Measured attitude: in 1-D the displacement in radians, equal to θ(t_j) for an exact
    /// sensor; in `three_axis` a measured attitude `M` (GCI → body).
    pub value: A,
}
