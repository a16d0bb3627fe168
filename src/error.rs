//! Errors of the 1-D model: bad parameters, impossible spans, missing gyro data.

use crate::propagation::Propagation;
use crate::real::compact;

/// What can go wrong when building a model or asking it for residuals.
///
/// Every variant names the parameter at fault and carries its value (as `f64`, whatever the
/// float type of the model). Constructors validate once; after construction, computing cannot
/// fail.
///
/// # Example
/// ```
/// use pseudonoise::{Error, Schedule};
/// // A sample interval must be positive: the error names the parameter and carries its value.
/// match Schedule::new(0.0_f64, -0.1) {
///     Err(Error::NonPositive { parameter, value }) => {
///         assert_eq!(parameter, "interval");
///         assert_eq!(value, -0.1);
///     }
///     other => panic!("expected NonPositive, got {other:?}"),
/// }
/// // A tag resolution coarser than the interval would let two samples share a tag.
/// let coarse = Schedule::new(0.0_f64, 1.0)?.with_tag_resolution(2.0);
/// assert_eq!(coarse, Err(Error::ResolutionTooCoarse { resolution: 2.0, interval: 1.0 }));
/// # Ok::<(), Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum Error {
    /// A parameter was NaN or infinite.
    #[error("`{parameter}` must be finite, got {}", compact(.value))]
    NonFinite {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be strictly positive was zero or negative.
    #[error("`{parameter}` must be positive, got {}", compact(.value))]
    NonPositive {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must not be negative was negative.
    #[error("`{parameter}` must not be negative, got {}", compact(.value))]
    Negative {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A sample or time-tag resolution coarser than the sample interval: consecutive samples could
    /// share a time tag, and no rate could be computed from them.
    #[error("time-tag resolution {} s exceeds the sample interval {} s", compact(.resolution), compact(.interval))]
    ResolutionTooCoarse {
        /// The clock resolution in seconds.
        resolution: f64,
        /// The sample interval in seconds.
        interval: f64,
    },
    /// A residual span with no measurement in it.
    #[error("the span contains no measurement")]
    EmptySpan,
    /// A time window whose end is not after its start.
    #[error("span end {} s is not after its start {} s", compact(.end), compact(.start))]
    InvertedSpan {
        /// Start of the window in seconds.
        start: f64,
        /// End of the window in seconds.
        end: f64,
    },
    /// The span asks for a measurement index the sensor's schedule does not have.
    #[error("measurement index {index} is outside the sensor schedule (0..{count})")]
    OutsideSchedule {
        /// The index asked for.
        index: i64,
        /// The number of samples in the schedule.
        count: u64,
    },
    /// A bounded gyro schedule does not cover a measurement with the samples its propagation
    /// needs (an unbounded one that cannot reach it is [`Error::OutOfReach`]).
    #[error("{mode:?} needs gyro samples around t = {} s that the gyro schedule does not have", compact(.time))]
    InsufficientGyroData {
        /// The propagation mode that needed them.
        mode: Propagation,
        /// Time tag of the first measurement that could not be propagated, in seconds.
        time: f64,
    },
    /// A finite parameter whose value lies outside the range the model can represent (e.g. a
    /// frequency whose period `1/f` overflows): the bounds are the representable limits.
    #[error(
        "`{parameter}` = {} is outside the representable range [{}, {}]",
        compact(.value),
        compact(.min),
        compact(.max)
    )]
    OutOfRange {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// A multi-tone vibration with no tone.
    #[error("a multi-tone vibration needs at least one tone")]
    NoTones,
    /// A sample the span needs lies too far from t = 0 for the float type to resolve the gyro
    /// interval: compensated times are exact to about `ε²·|t|`, and this is refused once that
    /// exceeds `2⁻²⁰` times the interval (far enough out, two gyro samples would share a time).
    #[error(
        "sample {index} at t = {} s is too far out for this float type to resolve the gyro interval of {} s",
        compact(.time),
        compact(.interval)
    )]
    Unresolvable {
        /// Index of the offending sample (gyro or sensor).
        index: i64,
        /// Its time tag in seconds.
        time: f64,
        /// The gyro interval in seconds.
        interval: f64,
    },
    /// A measurement beyond the reach of an unbounded gyro schedule: the gyro samples around it
    /// would need an index beyond the `i64` range or a time beyond the float range (e.g. a
    /// `1e-300` s interval holds only `2⁶³` samples, about `9e-282` s, before its indices run
    /// out).
    #[error(
        "t = {} s is out of reach of the gyro schedule with interval {} s: the samples around it would need an index beyond the i64 range or a time beyond the float range",
        compact(.time),
        compact(.interval)
    )]
    OutOfReach {
        /// Time tag of the first measurement that cannot be reached, in seconds.
        time: f64,
        /// The gyro interval in seconds.
        interval: f64,
    },
    /// A part of the crate that does not support this propagation scheme (yet) was asked to use it.
    #[error("propagation `{}` is not supported by {context}", .mode.name())]
    UnsupportedPropagation {
        /// The scheme.
        mode: crate::Propagation,
        /// What refused it.
        context: &'static str,
    },
}

/// Checks that `value` is finite, naming `parameter` otherwise.
pub(crate) fn finite<T: crate::Real>(parameter: &'static str, value: T) -> Result<T, Error> {
    if value.finite() { Ok(value) } else { Err(Error::NonFinite { parameter, value: value.as_f64() }) }
}

/// Checks that `value` is finite and strictly positive (NaN fails).
pub(crate) fn positive<T: crate::Real>(parameter: &'static str, value: T) -> Result<T, Error> {
    let value = finite(parameter, value)?;
    if value > T::zero() { Ok(value) } else { Err(Error::NonPositive { parameter, value: value.as_f64() }) }
}

/// Checks that `value` is finite and not negative (NaN fails).
pub(crate) fn non_negative<T: crate::Real>(parameter: &'static str, value: T) -> Result<T, Error> {
    let value = finite(parameter, value)?;
    if value >= T::zero() { Ok(value) } else { Err(Error::Negative { parameter, value: value.as_f64() }) }
}
