//! An estimation data set sampled from the 3-axis simulator in one call.

use super::error::EstimationError;
use super::problem::Problem;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::residual::Span;
use crate::sensor::RateSensor;
use crate::three_axis::{AttitudeMotion, Gyro3, GyroSample3, StarObservation, StarSensor};
use crate::time::Time;
use alloc::vec::Vec;
use nalgebra::UnitQuaternion;

/// Gyro samples, star observations and tracker alignments sampled from a simulated truth, owned,
/// as a user with telemetry would hold them; [`problem`](Self::problem) hands them to the
/// estimators (imported data go through [`Problem::new`] directly).
///
/// - Star observations: every star each tracker reports at each exposure of `span` (resolved on
///   each tracker's schedule), exposure by exposure and, within one exposure index, tracker by
///   tracker. The observation's `tracker` field is the tracker's **position in the slice**, the
///   index of its alignment (the crate's `paper_trackers` give each tracker its position as id).
/// - Gyro samples: from two samples before the earliest exposure to two after the latest (only
///   those the gyro's schedule has), which covers both propagation modes.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Bls, MeasurementNoise, SimulatedData};
/// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
/// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
/// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(20))?;
/// // Two trackers, five stars each, 20 exposures (0 … 19 s); gyro samples every 0.25 s from two
/// // before the first exposure (−0.5 s) to two after the last (19.5 s).
/// assert_eq!((data.observations().len(), data.alignments().len()), (200, 2));
/// assert_eq!(data.gyro().len(), 81);
/// let problem = data.problem(Propagation::Interpolate)?;
/// let sol = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, m.attitude(problem.first_time()), Vector3::zeros())?;
/// assert_eq!(sol.residuals.len(), 200);
/// # use pseudonoise::three_axis::AttitudeMotion;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SimulatedData<T: Real> {
    gyro: Vec<GyroSample3<T>>,
    observations: Vec<StarObservation<T>>,
    alignments: Vec<UnitQuaternion<T>>,
    gyro_epoch: Time<T>,
}

impl<T: Real> SimulatedData<T> {
    /// Samples any gyro of rotations (a [`RateSensor`] reporting attitudes, a user's gyro
    /// included) and `trackers` over `span`. The gyro's absolute attitudes `A_k` are stored
    /// relative to the first sample kept, `R_k = A_k · A_first⁻¹`, so the gyro's reference epoch
    /// (where `R = I`) is that sample's time tag.
    ///
    /// # Errors
    /// [`EstimationError::TooFewObservations`] for no tracker; the span errors of
    /// [`star_residuals`](crate::three_axis::star_residuals) ([`crate::Error::EmptySpan`],
    /// [`crate::Error::InvertedSpan`], [`crate::Error::OutsideSchedule`], in
    /// [`EstimationError::Model`]) for a span a tracker's schedule cannot resolve.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(1.0, 1.0)?, 0.07, 0.05)?;
    /// // The gyro as a plain `RateSensor` (absolute attitudes): its rotations start at the first
    /// // sample kept, two before the first exposure at 1 s.
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::new(&m, &gyro, &trackers, Span::first(4))?;
    /// assert_eq!(data.gyro_epoch().value(), 0.5);
    /// assert!(data.gyro()[0].rotation.angle() < 1e-15); // identity, to rounding
    /// // Sample k rotates the attitude at the epoch into the attitude at its time.
    /// let (first, k) = (&data.gyro()[0], &data.gyro()[5]);
    /// let reached = k.rotation * m.attitude(first.time);
    /// assert!(reached.angle_to(&m.attitude(k.time)) < 1e-15);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new<M, G, S>(motion: &M, gyro: &G, trackers: &[S], span: Span<T>) -> Result<Self, EstimationError>
    where
        M: AttitudeMotion<T>,
        G: RateSensor<T, UnitQuaternion<T>>,
        S: StarSensor<T>,
    {
        let (observations, alignments, range) = observe(motion, trackers, span)?;
        let mut gyro_samples: Vec<GyroSample3<T>> = gyro_indices(gyro.schedule(), range)
            .map(|k| {
                let s = gyro.sample(motion, k);
                GyroSample3 { index: s.index, time: s.time, rotation: s.angle }
            })
            .collect();
        let (epoch, first_inverse) = match gyro_samples.first() {
            Some(g) => (g.time, g.rotation.inverse()),
            None => (range.0, UnitQuaternion::identity()),
        };
        for g in &mut gyro_samples {
            g.rotation *= first_inverse;
        }
        Ok(Self { gyro: gyro_samples, observations, alignments, gyro_epoch: epoch })
    }

    /// As [`new`](Self::new), with the crate's [`Gyro3`] in its telemetry form: the rotations
    /// accumulated since its reference epoch ([`Gyro3::relative_sample`]), and that epoch
    /// ([`Gyro3::reference`]) as the gyro epoch.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(-3.0)?; // reference epoch −3 s
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(4))?;
    /// assert_eq!(data.gyro_epoch().value(), -3.0);
    /// // First exposure at 0 s: the samples start two before it, at k = −2.
    /// assert_eq!((data.gyro()[0].index, data.gyro()[0].time.value()), (-2, -0.5));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_gyro3<M, S>(
        motion: &M,
        gyro: &Gyro3<T>,
        trackers: &[S],
        span: Span<T>,
    ) -> Result<Self, EstimationError>
    where
        M: AttitudeMotion<T>,
        S: StarSensor<T>,
    {
        let (observations, alignments, range) = observe(motion, trackers, span)?;
        // `M(t_ref)` once, not once per sample: bit for bit `relative_sample` (one truth
        // evaluation per sample instead of two).
        let reference = gyro.reference_attitude(motion);
        let samples = gyro_indices(gyro.schedule(), range)
            .map(|k| gyro.sample_with_reference(motion, k, &reference))
            .collect();
        Ok(Self { gyro: samples, observations, alignments, gyro_epoch: gyro.reference() })
    }

    /// The estimation problem over these data, propagated by `mode`, with the gyro epoch set.
    ///
    /// # Errors
    /// Those of [`Problem::new`] (for example [`crate::Error::InsufficientGyroData`] when the
    /// gyro's schedule ends before the last exposure).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(10))?;
    /// let problem = data.problem(Propagation::Extrapolate)?;
    /// assert_eq!((problem.observation_count(), problem.epoch_count(), problem.trackers()), (100, 10, 2));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn problem(&self, mode: Propagation) -> Result<Problem<'_, T>, EstimationError> {
        Problem::new(&self.gyro, &self.observations, &self.alignments, mode)?.with_gyro_epoch(self.gyro_epoch)
    }

    /// The gyro samples, in time order.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(3))?;
    /// // Exposures at 0, 1, 2 s; gyro every 0.25 s from −0.5 s to 2.5 s.
    /// let times: Vec<f64> = data.gyro().iter().map(|g| g.time.value()).collect();
    /// assert_eq!((times.len(), times[0], times[12]), (13, -0.5, 2.5));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn gyro(&self) -> &[GyroSample3<T>] {
        &self.gyro
    }

    /// The star observations, exposure by exposure.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(3))?;
    /// // Exposure 0 of tracker 0 (five stars), of tracker 1, then exposure 1, …
    /// let o = data.observations();
    /// assert_eq!((o.len(), o[0].tracker, o[5].tracker, o[10].time.value()), (30, 0, 1, 1.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn observations(&self) -> &[StarObservation<T>] {
        &self.observations
    }

    /// Body → tracker alignment of each tracker (index = position in the trackers given).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(3))?;
    /// // Tracker 1 looks along body z: its alignment maps body z to its boresight.
    /// assert!((data.alignments()[1] * Vector3::z() - Vector3::z()).norm() < 1e-15);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn alignments(&self) -> &[UnitQuaternion<T>] {
        &self.alignments
    }

    /// The gyro's reference epoch, where its accumulated rotations start.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::SimulatedData;
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
    /// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
    /// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(3))?;
    /// assert_eq!(data.gyro_epoch(), gyro.reference()); // the telemetry form's epoch
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn gyro_epoch(&self) -> Time<T> {
        self.gyro_epoch
    }
}

/// Observations, alignments and the time range `[earliest, latest]` exposure tag.
#[allow(clippy::type_complexity)]
fn observe<T, M, S>(
    motion: &M,
    trackers: &[S],
    span: Span<T>,
) -> Result<(Vec<StarObservation<T>>, Vec<UnitQuaternion<T>>, (Time<T>, Time<T>)), EstimationError>
where
    T: Real,
    M: AttitudeMotion<T>,
    S: StarSensor<T>,
{
    if trackers.is_empty() {
        return Err(EstimationError::TooFewObservations { measurements: 0, parameters: 3 });
    }
    let ranges = trackers.iter().map(|t| span.resolve(t.schedule())).collect::<Result<Vec<_>, _>>()?;
    let j_min = ranges.iter().map(|r| r.0).min().unwrap_or(0);
    let j_max = ranges.iter().map(|r| r.1).max().unwrap_or(0);
    let tags = trackers.iter().zip(&ranges).flat_map(|(t, r)| [t.schedule().tag(r.0), t.schedule().tag(r.1)]);
    let (mut earliest, mut latest) =
        (trackers[0].schedule().tag(ranges[0].0), trackers[0].schedule().tag(ranges[0].0));
    for t in tags {
        if t.le(earliest) {
            earliest = t;
        }
        if latest.le(t) {
            latest = t;
        }
    }
    let mut observations = Vec::new();
    for j in j_min..=j_max {
        for (position, (tracker, r)) in trackers.iter().zip(&ranges).enumerate() {
            if (r.0..=r.1).contains(&j) {
                let exposure = tracker.expose(motion, j);
                observations
                    .extend(tracker.stars(&exposure).map(|o| StarObservation { tracker: position, ..o }));
            }
        }
    }
    let alignments = trackers.iter().map(|t| *t.alignment()).collect();
    Ok((observations, alignments, (earliest, latest)))
}

/// The gyro sample indices from two before `range.0` to two after `range.1` that `schedule`
/// has.
fn gyro_indices<T: Real>(
    schedule: &crate::Schedule<T>,
    range: (Time<T>, Time<T>),
) -> impl Iterator<Item = i64> + '_ {
    let k0 = schedule.last_tag_at_or_before(range.0).saturating_sub(2);
    let k1 = schedule.last_tag_at_or_before(range.1).saturating_add(2);
    (k0..=k1).filter(|&k| schedule.contains(k))
}
