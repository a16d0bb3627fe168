//! Sensor-evaluation helpers: the paper's conclusions made usable (`docs/theory.md`,
//! "Sensor evaluation").

use super::closed_form::std_unchecked;
use super::error::AnalyticError;
use crate::error;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::vibration::Sinusoid;

/// The true sensor noise (1σ) behind an observed residual standard deviation, given the
/// predicted pseudonoise std: `√(observed² − predicted²)` (independent errors add in variance,
/// `observed² = σ_sensor² + σ_pseudonoise²`). Same unit as the inputs.
///
/// # Errors
/// [`AnalyticError::ObservedBelowPseudonoise`] when `observed < predicted`;
/// [`AnalyticError::Model`] for a negative or non-finite input.
///
/// # Example
/// ```
/// use pseudonoise::analytic::sensor_noise;
/// assert_eq!(sensor_noise(5.0_f64, 3.0)?, 4.0);
/// assert!(sensor_noise(2.0_f64, 3.0).is_err());
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn sensor_noise<T: Real>(observed: T, predicted: T) -> Result<T, AnalyticError> {
    let o = error::non_negative("observed", observed)?;
    let p = error::non_negative("predicted", predicted)?;
    if o < p {
        return Err(AnalyticError::ObservedBelowPseudonoise { observed: o.as_f64(), predicted: p.as_f64() });
    }
    if o == T::zero() {
        return Ok(T::zero());
    }
    // (1 − r)(1 + r) does not cancel when o ≈ p, and scaling by o keeps o² from overflowing.
    let r = p / o;
    Ok(o * ((T::one() - r) * (T::one() + r)).sqrt())
}

/// The measurement-noise standard deviation an EKF should be tuned with: `√(σ_sensor² + σ_p²)`
/// (its `R` is the square), given the true sensor noise and the predicted pseudonoise std (same
/// unit). Inverse of [`sensor_noise`].
///
/// This treats pseudonoise as white, which it is not (it is correlated over a gyro interval and,
/// near a resonance, over the beat period); a systematic mean (`Prediction::mean`) is a bias, not
/// noise, and is not included.
///
/// # Errors
/// [`AnalyticError::Model`] for a negative or non-finite input.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{ekf_measurement_noise, sensor_noise};
/// let r = ekf_measurement_noise(4.0_f64, 3.0)?;
/// assert_eq!(r, 5.0);
/// assert_eq!(sensor_noise(r, 3.0)?, 4.0);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn ekf_measurement_noise<T: Real>(sensor_sigma: T, pseudonoise_std: T) -> Result<T, AnalyticError> {
    let s = error::non_negative("sensor_sigma", sensor_sigma)?;
    let p = error::non_negative("pseudonoise_std", pseudonoise_std)?;
    let m = s.max(p);
    if m == T::zero() {
        return Ok(T::zero());
    }
    let (a, b) = (s / m, p / m);
    Ok(m * (a * a + b * b).sqrt())
}

/// The answer of [`longest_interval`].
///
/// # Example
/// ```
/// use pseudonoise::analytic::{MaxInterval, longest_interval};
/// use pseudonoise::{Propagation, Sinusoid};
/// let v = Sinusoid::new(10e-6_f64, 2.0, 0.0)?; // 10 µrad at 2 Hz
/// // Interpolated pseudonoise never exceeds the amplitude (std 1·A at c = 1), so a 10 µrad budget
/// // allows any gyro interval...
/// assert_eq!(longest_interval(&v, 10e-6, Propagation::Interpolate)?, MaxInterval::Unlimited);
/// // ...while a 1 µrad budget needs a gyro interval well below the vibration period.
/// match longest_interval(&v, 1e-6, Propagation::Interpolate)? {
///     MaxInterval::Limited(dt) => assert!(dt > 0.0 && dt < v.period()),
///     MaxInterval::Unlimited => panic!("a 1 µrad budget is below the 10 µrad peak"),
/// }
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub enum MaxInterval<T> {
    /// Every gyro interval up to this many seconds keeps the pseudonoise within the budget.
    Limited(T),
    /// The budget is at least the largest pseudonoise any interval produces.
    Unlimited,
}

/// Cadence of the global maximum of the extrapolation std (its first peak, c ≈ 0.57305, std
/// 1.81918), found by golden-section search on `[0.45, 0.7]`.
pub(crate) fn extrapolation_peak<T: Real>() -> T {
    let (mut a, mut b) = (T::of(0.45), T::of(0.7));
    let g = T::of(0.618_033_988_749_894_9);
    for _ in 0..80 {
        let x1 = b - g * (b - a);
        let x2 = a + g * (b - a);
        if std_unchecked(x1, Propagation::Extrapolate) < std_unchecked(x2, Propagation::Extrapolate) {
            a = x1;
        } else {
            b = x2;
        }
    }
    (a + b) * T::of(0.5)
}

/// The longest gyro interval (seconds) that keeps the incommensurate pseudonoise std of `tone` at
/// or below `budget` (rad) for every shorter interval: the inverse design question.
///
/// The std rises monotonically from 0 at `c = 0` to its global maximum — 1 at `c = 1`
/// (interpolation), 1.81918 at `c ≈ 0.57305` (extrapolation; later maxima are at most 1.6705, mpmath scan of
/// `c ∈ [0.8, 20]`) — and stays below it beyond
/// (`docs/theory.md`), so the answer is the root of `A·σ(c) = budget` on that first rise, found by
/// bisection to full precision, or [`MaxInterval::Unlimited`] when `budget ≥ A·max σ`. Resonant
/// cadences inside the range can only be better (1/√2 at integers) or phase dependent; check the
/// chosen interval with [`super::classify`].
///
/// # Errors
/// [`AnalyticError::Model`] naming `budget` when it is not positive and finite.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{incommensurate_std, longest_interval, MaxInterval};
/// use pseudonoise::{Propagation, Sinusoid};
/// let v = Sinusoid::new(10e-6_f64, 2.0, 0.0)?; // 10 µrad at 2 Hz
/// let MaxInterval::Limited(dt) = longest_interval(&v, 1e-6, Propagation::Interpolate)? else {
///     unreachable!()
/// };
/// let s = 10e-6 * incommensurate_std(2.0 * dt, Propagation::Interpolate)?;
/// assert!((s - 1e-6).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn longest_interval<T: Real>(
    tone: &Sinusoid<T>,
    budget: T,
    mode: Propagation,
) -> Result<MaxInterval<T>, AnalyticError> {
    let budget = error::positive("budget", budget)?;
    let a = tone.amplitude();
    if a == T::zero() {
        return Ok(MaxInterval::Unlimited);
    }
    let b = budget / a;
    let peak = match mode {
        Propagation::Interpolate => T::one(),
        Propagation::Extrapolate => extrapolation_peak(),
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            super::scheme::peak_cadence(mode)
        }
    };
    if b >= std_unchecked(peak, mode) {
        return Ok(MaxInterval::Unlimited);
    }
    // Bracket: the asymptote k·Δ² over-estimates σ on the first rise, so its inverse is a lower
    // bound on the root; halve it once more for safety.
    let k = T::of(super::scheme::asymptote_coefficient(mode)).sqrt();
    // The inverse of √k·Δ^N (N = 2 for the paper's schemes).
    let root = match mode.stencil_len() {
        2 => (b / k).sqrt(),
        n => (b / k).powf(T::one() / T::of(n as f64)),
    };
    let mut lo = (root / T::two_pi() * T::of(0.5)).min(peak * T::of(0.5));
    while std_unchecked(lo, mode) > b && lo > T::zero() {
        lo *= T::of(0.5);
    }
    let mut hi = peak;
    for _ in 0..200 {
        // Geometric steps while the bracket spans decades, then arithmetic.
        let mid = if hi > lo * T::of(4.0) { (lo * hi).sqrt() } else { (lo + hi) * T::of(0.5) };
        if !(mid > lo && mid < hi) {
            break;
        }
        if std_unchecked(mid, mode) <= b {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // `lo / f` rounds, to the few digits of a subnormal when `f` is huge: step the interval down
    // until the interval itself, not just its cadence, meets the budget.
    let mut dt = lo / tone.frequency();
    let tiny = T::of(f64::from_bits(1)); // the smallest subnormal (0 when `T` is narrower)
    for _ in 0..64 {
        let c = tone.cadence_unchecked(dt);
        if !(c > T::zero() && std_unchecked(c, mode) > b) {
            break;
        }
        let step = (dt * T::epsilon()).max(tiny);
        dt = if step > T::zero() { dt - step } else { T::zero() };
    }
    Ok(MaxInterval::Limited(dt))
}
