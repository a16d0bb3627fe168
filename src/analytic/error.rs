//! Errors of the analytic layer.

use crate::error::Error;
use crate::real::compact;

/// What can go wrong in an analytic prediction or an evaluation helper.
///
/// Model errors (a bad cadence, interval, phase or schedule) are wrapped unchanged in
/// [`AnalyticError::Model`]; the other variants are specific to the analytic layer. Every variant
/// carries the offending values as `f64`, whatever the float type.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{AnalyticError, PhaseLaw, classify, sensor_noise, Window};
/// use pseudonoise::{Error, Propagation};
/// // An observed residual std smaller than the pseudonoise alone cannot be explained.
/// assert_eq!(
///     sensor_noise(2.0_f64, 3.0),
///     Err(AnalyticError::ObservedBelowPseudonoise { observed: 2.0, predicted: 3.0 })
/// );
/// // c = 2/2 is not in lowest terms (it is the integer resonance 1/1).
/// assert_eq!(
///     PhaseLaw::<f64>::rate(2, 2, Propagation::Interpolate),
///     Err(AnalyticError::NotAResonance { p: 2, q: 2 })
/// );
/// // Model errors are wrapped unchanged.
/// match classify(-0.5_f64, 0.1, Window::Unbounded) {
///     Err(AnalyticError::Model(Error::NonPositive { parameter, .. })) => assert_eq!(parameter, "cadence"),
///     other => panic!("expected a model error, got {other:?}"),
/// }
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum AnalyticError {
    /// A parameter was invalid (non-finite, non-positive, ...), as in the 1-D model.
    #[error(transparent)]
    Model(#[from] Error),
    /// The observed residual standard deviation is smaller than the predicted pseudonoise alone,
    /// so no non-negative sensor noise explains it (the prediction or the observation is wrong).
    #[error(
        "observed residual std {} is below the predicted pseudonoise std {}",
        compact(.observed),
        compact(.predicted)
    )]
    ObservedBelowPseudonoise {
        /// The observed residual standard deviation.
        observed: f64,
        /// The predicted pseudonoise standard deviation.
        predicted: f64,
    },
    /// A rate resonance `p/q` that is not one of those with a phase law (`p ≥ 1`, `q ∈ {1, 2}`,
    /// lowest terms).
    #[error("{p}/{q} is not a resonance with a phase law (need p ≥ 1, q ∈ {{1, 2}}, lowest terms)")]
    NotAResonance {
        /// Numerator.
        p: u64,
        /// Denominator.
        q: u64,
    },
    /// The finite-span closed form ([`predict_count`](super::predict_count),
    /// [`joint_resonance`](super::joint_resonance)) sums terms of order 1 that cancel to the
    /// variance; below this incommensurate std (per unit amplitude, at small rate cadence) their
    /// rounding would matter.
    #[error(
        "the pseudonoise std {} per unit amplitude is below {}, where the finite-span closed form loses its precision",
        compact(.std),
        compact(.min)
    )]
    BelowFiniteSpanPrecision {
        /// The incommensurate std per unit amplitude.
        std: f64,
        /// The smallest accepted.
        min: f64,
    },
    /// The vibration has no tones (no closed form), and the time-domain fallback needs a sensor
    /// schedule and a finite data span to simulate.
    #[error("the vibration has no closed form: give a sensor schedule and a finite span to simulate it")]
    NeedsSimulation,
    /// The prediction has to simulate the sensors (`reason`: a quantum, a sensor declaring
    /// nothing), which needs a sensor with a schedule and a finite window.
    #[error(
        "{reason}: the prediction simulates the sensors, which needs a sensor schedule and a finite window"
    )]
    NeedsSensorSimulation {
        /// Why no closed form applies.
        reason: &'static str,
    },
    /// A net rate bias makes the pseudonoise drift without bound: only a finite window has
    /// statistics.
    #[error(
        "a net rate bias of {} rad/s makes the pseudonoise drift without bound: predict over a finite window",
        compact(.rate)
    )]
    UnboundedDrift {
        /// Sensor minus gyro rate bias, rad/s.
        rate: f64,
    },
    /// A frequency band whose upper edge is not above its lower edge.
    #[error("frequency band [{}, {}] Hz is empty", compact(.low), compact(.high))]
    EmptyBand {
        /// Lower edge in hertz.
        low: f64,
        /// Upper edge in hertz.
        high: f64,
    },
    /// The power spectral density returned a negative or non-finite value.
    #[error("the PSD is negative or non-finite at {} Hz: {}", compact(.frequency), compact(.value))]
    InvalidDensity {
        /// Frequency in hertz at which the PSD was evaluated.
        frequency: f64,
        /// The value it returned.
        value: f64,
    },
    /// The adaptive quadrature of a PSD did not reach the requested tolerance within its
    /// evaluation budget.
    #[error(
        "PSD integral did not converge: estimate {}, error bound {} > tolerance {}",
        compact(.estimate),
        compact(.error_bound),
        compact(.tolerance)
    )]
    NotConverged {
        /// The variance estimate reached.
        estimate: f64,
        /// Its estimated absolute error.
        error_bound: f64,
        /// The absolute tolerance asked for.
        tolerance: f64,
    },
    /// A vibration without tones whose displacement is NaN or infinite at some sample: the
    /// simulated pseudonoise of the measurement at `time` is `value`, and no statistic of it
    /// means anything.
    #[error(
        "the vibration is not finite: the pseudonoise of the measurement at t = {} s is {}",
        compact(.time),
        compact(.value)
    )]
    NonFiniteVibration {
        /// Time tag of the first measurement with a non-finite pseudonoise, in seconds.
        time: f64,
        /// Its pseudonoise (NaN or ±∞).
        value: f64,
    },
    /// A cadence of `2⁶⁴` or more: it is a whole number (so exactly at an integer resonance
    /// `p/1`), but `p` does not fit the `u64` numerator of a [`Ratio`](super::Ratio).
    #[error(
        "cadence {} is the integer resonance p/1 with p beyond the u64 range: cadences must be below {}",
        compact(.cadence),
        compact(.limit)
    )]
    ResonanceBeyondRange {
        /// The cadence given.
        cadence: f64,
        /// The exclusive upper limit, `2⁶⁴`.
        limit: f64,
    },
}
