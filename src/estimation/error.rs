//! Errors of the attitude estimators.

use crate::error::Error;
use crate::propagation::Propagation;
use crate::real::compact;

/// What can go wrong when setting up or solving an estimation problem.
///
/// Bad tuning values and gyro coverage problems reuse the crate's [`Error`] (through
/// [`EstimationError::Model`]); the other variants describe data an estimator cannot use or a
/// problem it cannot solve. Every variant carries the values needed to locate the fault.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{EstimationError, Problem};
/// use pseudonoise::three_axis::{GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// let gyro: Vec<_> = (0..3)
///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
///     .collect();
/// let star = Vector3::z_axis();
/// // The observation names tracker 1, but only one alignment (tracker 0) is given.
/// let obs = [StarObservation { time: Time::new(0.5), tracker: 1, star: 0, measured: star, reference: star }];
/// match Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate) {
///     Err(EstimationError::UnknownTracker { index, tracker, trackers }) => assert_eq!((index, tracker, trackers), (0, 1, 1)),
///     other => panic!("expected UnknownTracker, got {other:?}"),
/// }
/// // A star behind the tracker (z < 0) has no focal-plane angles.
/// let behind = Unit::new_normalize(Vector3::new(0.0, 0.1, -1.0));
/// let obs = [StarObservation { time: Time::new(0.5), tracker: 0, star: 0, measured: behind, reference: star }];
/// let err = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate).err();
/// assert!(matches!(err, Some(EstimationError::BehindTracker { index: 0, z }) if z < 0.0));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum EstimationError {
    /// A parameter was out of range, or the gyro data do not cover an observation.
    #[error(transparent)]
    Model(#[from] Error),
    /// A quaternion that must be a unit quaternion is not, beyond the tolerance `√ε` (as
    /// [`ThreeAxisError::NonUnitQuaternion`](crate::three_axis::ThreeAxisError::NonUnitQuaternion)).
    #[error("`{parameter}` must be a unit quaternion, got norm {}", compact(.norm))]
    NonUnitQuaternion {
        /// The parameter's name.
        parameter: &'static str,
        /// The quaternion's norm as given.
        norm: f64,
    },
    /// Fewer than two gyro samples: no rate can be formed.
    #[error("need at least 2 gyro samples, got {count}")]
    TooFewGyroSamples {
        /// Number of gyro samples given.
        count: usize,
    },
    /// Gyro time tags must increase strictly.
    #[error("gyro sample {index} is not later than the one before it")]
    UnsortedGyro {
        /// Position (in the slice given) of the first sample out of order.
        index: usize,
    },
    /// A gyro sample or star observation holds a NaN or infinite value.
    #[error("{what} {index} contains a non-finite value")]
    NonFiniteData {
        /// `"gyro sample"` or `"star observation"`.
        what: &'static str,
        /// Position in the slice given.
        index: usize,
    },
    /// An observation names a tracker for which no alignment was given.
    #[error("observation {index} names tracker {tracker}, but only {trackers} alignments were given")]
    UnknownTracker {
        /// Position of the observation in the slice given.
        index: usize,
        /// The tracker it names.
        tracker: usize,
        /// Number of alignments given.
        trackers: usize,
    },
    /// A measured star direction is not in front of its tracker (tracker-frame `z ≤ 0`), so its
    /// focal-plane angles are not defined.
    #[error("observation {index} is not in front of its tracker (z = {})", compact(.z))]
    BehindTracker {
        /// Position of the observation in the slice given.
        index: usize,
        /// Its tracker-frame `z` component.
        z: f64,
    },
    /// A streamed input (gyro sample) holds a NaN or infinite value.
    #[error("the {what} contains a non-finite value")]
    NonFiniteInput {
        /// What was refused, e.g. `"gyro sample"`.
        what: &'static str,
    },
    /// A streamed input is not later than the one before it.
    #[error("{what} at {} s is not later than the previous one at {} s", compact(.time), compact(.previous))]
    NotLater {
        /// `"gyro sample"`, `"update"` or `"prediction"`.
        what: &'static str,
        /// Its time tag, s.
        time: f64,
        /// The previous time tag, s.
        previous: f64,
    },
    /// The gyro samples a streaming filter holds (it keeps the latest two) no longer bracket a
    /// time as the mode needs: later samples were fed before the observations of that time.
    #[error(
        "cannot {} to {} s from the gyro samples held at {} s and {} s: update before feeding later gyro samples",
        .mode.name(), compact(.time), compact(&.held[0]), compact(&.held[1])
    )]
    GyroPassed {
        /// The propagation mode.
        mode: Propagation,
        /// The time asked for, s.
        time: f64,
        /// Time tags of the two held samples, s.
        held: [f64; 2],
    },
    /// The observations of one update do not share one time tag.
    #[error("observation {index} is at {} s, the first of the update at {} s", compact(.time), compact(.expected))]
    MixedTimes {
        /// Position of the observation in the order given.
        index: usize,
        /// Its time tag, s.
        time: f64,
        /// The first observation's time tag, s.
        expected: f64,
    },
    /// An update was given no observation.
    #[error("an update needs at least one star observation")]
    NoObservations,
    /// A covariance matrix given to a filter is unusable.
    #[error("the covariance is unusable: {reason}")]
    InvalidCovariance {
        /// Why.
        reason: &'static str,
    },
    /// An update produced a non-finite state (the data or the tuning are far out of range); the
    /// filter keeps the state before it.
    #[error("the filter update at {} s produced a non-finite state", compact(.time))]
    Diverged {
        /// Time of the update, s.
        time: f64,
    },
    /// A per-tracker list does not have one entry per tracker.
    #[error("{given} {what} entries given for {trackers} trackers")]
    TrackerCount {
        /// What the list holds, e.g. `"noise"`.
        what: &'static str,
        /// Entries given.
        given: usize,
        /// Trackers in the problem.
        trackers: usize,
    },
    /// Fewer scalar measurements (two per star observation) than estimated parameters.
    #[error("{measurements} scalar measurements cannot determine {parameters} parameters")]
    TooFewObservations {
        /// Number of scalar measurements.
        measurements: usize,
        /// Number of parameters estimated.
        parameters: usize,
    },
    /// Estimating a gyro bias needs observations at two or more distinct times.
    #[error("estimating a gyro bias needs observations at 2 or more times, got {epochs}")]
    TooFewEpochs {
        /// Number of distinct observation times.
        epochs: usize,
    },
    /// All reference directions are parallel: the rotation about that direction is unobservable.
    #[error("all star reference directions are collinear")]
    CollinearStars,
    /// The (scaled) normal matrix is singular or too badly conditioned to invert.
    #[error("normal matrix condition number {} exceeds the limit {}", compact(.condition), compact(.limit))]
    IllConditioned {
        /// Condition number of the Jacobi-scaled normal matrix (infinite when singular).
        condition: f64,
        /// The configured limit.
        limit: f64,
    },
    /// Gauss–Newton did not meet the convergence criterion within the iteration limit.
    #[error("no convergence in {iterations} iterations (last step {} rad)", compact(.step))]
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Size of the last step, in radians (see the BLS docs for its definition).
        step: f64,
    },
}
