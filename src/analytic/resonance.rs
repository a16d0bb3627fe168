//! Resonance classification: the nearest resonance that matters, detuning, beat period, verdict
//! (`docs/theory.md`, "Near resonance and the classifier").

use super::closed_form::round_half_away;
use super::error::AnalyticError;
use crate::error::{self, Error};
use crate::real::Real;
use crate::sensor::Sampled;
use crate::vibration::{Sinusoid, Vibration};

/// A cadence ratio `p/q` in lowest terms.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Ratio, Window, classify};
/// let nearest = |c: f64| classify(c, 1.0, Window::Unbounded).map(|r| r.nearest());
/// assert_eq!(nearest(2.0)?, Ratio { p: 2, q: 1 });
/// assert_eq!(nearest(1.5 + 1e-3)?, Ratio { p: 3, q: 2 });
/// assert_eq!(nearest(0.1)?, Ratio { p: 1, q: 2 }); // the smallest resonance that matters
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ratio {
    /// Numerator (≥ 1).
    pub p: u64,
    /// Denominator (≥ 1).
    pub q: u64,
}

/// The classifier's verdict on a cadence over a data window.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Verdict, Window, classify};
/// let verdict = |c: f64| classify(c, 1.0, Window::Unbounded).map(|r| r.verdict());
/// assert_eq!(verdict(2.0)?, Verdict::Exact);
/// assert_eq!(verdict(1.5 + 1e-3)?, Verdict::Near); // beat period 500 samples
/// assert_eq!(verdict(0.3)?, Verdict::None);
/// assert!(Verdict::Exact > Verdict::Near && Verdict::Near > Verdict::None);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Verdict {
    /// Far from every resonance that matters: the incommensurate closed form applies.
    None,
    /// Near a resonance: the statistics follow the resonant, phase-dependent ones at a slowly
    /// drifting phase, so they vary over time; over a window covering many beat periods they
    /// average to the incommensurate values.
    Near,
    /// At a resonance: the phase drifts negligibly over the window, so the phase-dependent
    /// statistics at the actual phase apply.
    Exact,
}

/// How much data a statistic averages: the whole (unbounded) record, or a finite span in
/// seconds — a batch estimator's data span, or a recursive filter's memory (its time constant).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Verdict, Window, classify};
/// // Gyro at 10 Hz, cadence 1 + 10⁻⁶: beat period 0.1 s / 10⁻⁶ = 10⁵ s (28 hours).
/// let c = 1.0 + 1e-6_f64;
/// assert_eq!(classify(c, 0.1, Window::Unbounded)?.verdict(), Verdict::Near);
/// assert_eq!(classify(c, 0.1, Window::Duration(100.0))?.verdict(), Verdict::Exact); // drift 0.1% of a cycle
/// assert_eq!(classify(c, 0.1, Window::Duration(10_000.0))?.verdict(), Verdict::Near); // 10%
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub enum Window<T> {
    /// The long-run statistics of an unbounded record.
    Unbounded,
    /// A record lasting this many seconds.
    Duration(T),
}

/// Drift of the effective phase over the window, as a fraction of its cycle, below which a
/// resonance counts as [`Verdict::Exact`]: 1% of a cycle (3.6° of a gyro sample's phase at
/// `q = 1`, 1.8° at `q = 2`). The phase-dependent moments, sinusoids in `qφ`, change by at most
/// `2π · 0.01 ≈ 6%` of their amplitude over such a window.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{EXACT_DRIFT, Verdict, Window, classify};
/// // A span drifting through less than EXACT_DRIFT of a beat period sees a fixed phase.
/// let (c, dt) = (1.0 + 1e-6_f64, 0.1);
/// let beat = classify(c, dt, Window::Unbounded)?.beat_period().ok_or("exactly at resonance")?;
/// let short = Window::Duration(0.9 * EXACT_DRIFT * beat);
/// let long = Window::Duration(1.1 * EXACT_DRIFT * beat);
/// assert_eq!(classify(c, dt, short)?.verdict(), Verdict::Exact);
/// assert_eq!(classify(c, dt, long)?.verdict(), Verdict::Near);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub const EXACT_DRIFT: f64 = 0.01;

/// Drift of the effective phase per sample, as a fraction of its cycle, up to which a resonance
/// counts as [`Verdict::Near`]: 1%, i.e. a beat period of at least 100 sample intervals, so that
/// runs of tens of samples see an almost fixed resonant phase.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{NEAR_DRIFT_PER_SAMPLE, Verdict, Window, classify};
/// // Near 1/2 (q = 2) the effective phase drifts by q·|δ| of its cycle per sample.
/// let near = 0.5 + 0.9 * NEAR_DRIFT_PER_SAMPLE / 2.0;
/// let far = 0.5 + 1.1 * NEAR_DRIFT_PER_SAMPLE / 2.0;
/// assert_eq!(classify(near, 1.0, Window::Unbounded)?.verdict(), Verdict::Near);
/// assert_eq!(classify(far, 1.0, Window::Unbounded)?.verdict(), Verdict::None);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const NEAR_DRIFT_PER_SAMPLE: f64 = 0.01;

/// The classification of one cadence (rate or sensor) against the vibration.
///
/// Only the resonances `p/q` with `q ∈ {1, 2}` change the first two moments of the pseudonoise
/// (`docs/theory.md`), so the nearest of those is reported, whatever the cadence.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{classify, Verdict, Window};
/// // Gyro every 0.47747 s against a π/3 Hz vibration (period 3/π s): c = 0.50002.
/// let period = 3.0 / std::f64::consts::PI;
/// let r = classify(0.5 + 2e-5, 0.5 * period, Window::Duration(10_800.0))?;
/// assert_eq!((r.nearest().p, r.nearest().q), (1, 2));
/// assert_eq!(r.verdict(), Verdict::Near); // a 3-hour span sees the phase drift
/// let r = classify(0.5 + 2e-5, 0.5 * period, Window::Duration(10.0))?;
/// assert_eq!(r.verdict(), Verdict::Exact); // ten seconds do not
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Resonance<T> {
    nearest: Ratio,
    detuning: T,
    interval: T,
    verdict: Verdict,
}

impl<T: Real> Resonance<T> {
    /// The nearest resonance `p/q` with `q ∈ {1, 2}` (in lowest terms, `p ≥ 1`).
    ///
    /// [`classify`] refuses cadences of `2⁶⁴` or more, whose `p` exceeds `u64`; a
    /// [`Prediction`](super::Prediction) for such a cadence (an exact integer resonance) reports
    /// `p = u64::MAX`, `q = 1`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Ratio, Window, classify};
    /// // n = round(2c): 2.4 → 5/2, 2.8 → 6/2 = 3/1.
    /// assert_eq!(classify(2.4_f64, 1.0, Window::Unbounded)?.nearest(), Ratio { p: 5, q: 2 });
    /// assert_eq!(classify(2.8_f64, 1.0, Window::Unbounded)?.nearest(), Ratio { p: 3, q: 1 });
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn nearest(&self) -> Ratio {
        self.nearest
    }
    /// The detuning `c − p/q` (dimensionless, in cadence units).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Window, classify};
    /// let r = classify(2.4_f64, 1.0, Window::Unbounded)?; // nearest 5/2
    /// assert!((r.detuning() + 0.1).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn detuning(&self) -> T {
        self.detuning
    }
    /// The verdict for the window classified.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Verdict, Window, classify};
    /// assert_eq!(classify(3.0_f64, 0.2, Window::Unbounded)?.verdict(), Verdict::Exact);
    /// assert_eq!(classify(3.3_f64, 0.2, Window::Unbounded)?.verdict(), Verdict::None);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn verdict(&self) -> Verdict {
        self.verdict
    }
    /// The sample interval this cadence belongs to, in seconds.
    pub fn interval(&self) -> T {
        self.interval
    }
    /// Drift of a sample's vibration phase per sample, in radians: `2π(c − p/q)` (the effective
    /// phase is the sample's phase modulo `2π/q`).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Window, classify};
    /// use std::f64::consts::PI;
    /// let r = classify(1.5 + 1e-3_f64, 1.0, Window::Unbounded)?; // δ = 10⁻³ from 3/2
    /// assert!((r.drift_per_sample() - 2.0 * PI * 1e-3).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn drift_per_sample(&self) -> T {
        T::two_pi() * self.detuning
    }
    /// Phase drift over `duration` seconds, in radians (0 exactly at resonance, whatever the
    /// duration).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Window, classify};
    /// let r = classify(1.5 + 1e-3_f64, 0.2, Window::Unbounded)?;
    /// // 20 s of 0.2 s samples: 100 samples' drift.
    /// assert!((r.drift_over(20.0) - 100.0 * r.drift_per_sample()).abs() < 1e-14);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn drift_over(&self, duration: T) -> T {
        if self.detuning == T::zero() {
            // Exactly at resonance nothing drifts, however many samples (0 · ∞ would be NaN).
            return T::zero();
        }
        // Samples first: the product `drift · duration` alone could overflow.
        self.drift_per_sample() * (duration / self.interval)
    }
    /// The beat period in seconds: the time over which the effective phase drifts through its
    /// full cycle `2π/q`, `interval / (q·|c − p/q|)`. `None` when the detuning is exactly zero.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Window, classify};
    /// // interval / (q·|δ|) = 1 s / (2 · 10⁻³) = 500 s.
    /// let r = classify(1.5 + 1e-3_f64, 1.0, Window::Unbounded)?;
    /// assert!((r.beat_period().unwrap_or(0.0) - 500.0).abs() < 1e-9);
    /// assert_eq!(classify(2.0_f64, 1.0, Window::Unbounded)?.beat_period(), None); // exactly at 2/1
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn beat_period(&self) -> Option<T> {
        let d = self.detuning.abs();
        (d > T::zero()).then(|| self.interval / (T::of(self.nearest.q as f64) * d))
    }
}

/// [`classify`] for a vibration sampled by `sensor` (any [`Sampled`](crate::Sampled) sensor: a gyro, an
/// attitude sensor or a bare [`Schedule`](crate::Schedule)): the cadence `f · interval` of each tone with the
/// interval the schedule actually runs at (whole clock ticks for [`Schedule::on_clock`](crate::Schedule::on_clock)). For
/// several tones the tone most affected is reported: the strongest verdict, then the largest
/// amplitude (as [`predict`](super::predict) does).
///
/// # Errors
/// As [`classify`]; [`AnalyticError::NeedsSimulation`] for a vibration without tones,
/// [`Error::NoTones`](crate::Error::NoTones) for an empty tone list.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{classify_schedule, Verdict, Window};
/// use pseudonoise::{Gyro, MultiTone, Schedule, Sinusoid};
/// // A π/3 Hz vibration; the gyro is meant to sample every half period (0.9549... s), but runs
/// // on a 1 ms clock: the interval becomes 0.955 s and the exact resonance a near one.
/// let v = Sinusoid::new(1.0_f64, std::f64::consts::PI / 3.0, 0.0)?;
/// let exact = Schedule::new(0.0, 0.5 / v.frequency())?;
/// let on_clock = Schedule::on_clock(0.0, 0.5 / v.frequency(), 1e-3)?;
/// assert_eq!(classify_schedule(&v, &exact, Window::Unbounded)?.verdict(), Verdict::Exact);
/// let r = classify_schedule(&v, &Gyro::ideal(on_clock), Window::Duration(3.0 * 3600.0))?;
/// assert_eq!(r.verdict(), Verdict::Near);
/// // 0.477 s instead of 0.47746 s: the phase drifts through π in about 490 s.
/// let beat = r.beat_period().unwrap();
/// assert!(beat > 480.0 && beat < 500.0);
/// // With a second, weaker tone far from any resonance the verdict is the first tone's.
/// let two = MultiTone::new(vec![v, Sinusoid::new(0.1, 0.37, 0.0)?])?;
/// assert_eq!(classify_schedule(&two, &exact, Window::Unbounded)?.verdict(), Verdict::Exact);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn classify_schedule<T, V, S>(
    vibration: &V,
    sensor: &S,
    window: Window<T>,
) -> Result<Resonance<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T> + ?Sized,
    S: Sampled<T> + ?Sized,
{
    let tones = vibration.tones().ok_or(AnalyticError::NeedsSimulation)?;
    let interval = sensor.schedule().interval();
    most_affected(tones, |tone| classify(tone.cadence_unchecked(interval), interval, window))?
        .ok_or_else(|| Error::NoTones.into())
}

/// The classification `classify_tone` gives the tone most affected (strongest verdict, then
/// largest amplitude); `None` for no tones.
fn most_affected<T: Real, E>(
    tones: &[Sinusoid<T>],
    mut classify_tone: impl FnMut(&Sinusoid<T>) -> Result<Resonance<T>, E>,
) -> Result<Option<Resonance<T>>, E> {
    let mut worst: Option<(Resonance<T>, T)> = None;
    for tone in tones {
        let r = classify_tone(tone)?;
        let better = match &worst {
            None => true,
            Some((w, a)) => {
                r.verdict() > w.verdict() || (r.verdict() == w.verdict() && tone.amplitude() > *a)
            }
        };
        if better {
            worst = Some((r, tone.amplitude()));
        }
    }
    Ok(worst.map(|(r, _)| r))
}

/// The classification of the tone most affected (strongest verdict, then largest amplitude) for
/// a sampler of interval `interval` over a span (`None`: unbounded); `None` for no tones.
pub(crate) fn worst_tone<T: Real>(
    tones: &[Sinusoid<T>],
    interval: T,
    span: Option<T>,
) -> Option<Resonance<T>> {
    let Ok(worst) = most_affected(tones, |tone| {
        Ok::<_, core::convert::Infallible>(classify_unchecked(
            tone.cadence_unchecked(interval),
            interval,
            span,
        ))
    });
    worst
}

/// `2⁶⁴`: cadences from here on have a nearest resonance `p/1` whose `p` exceeds `u64`.
const RATIO_LIMIT: f64 = 18_446_744_073_709_551_616.0;

/// `true` when `detuning` is within the rounding of a cadence `c` (8 ulps).
#[inline]
pub(crate) fn within_rounding<T: Real>(detuning: T, c: T) -> bool {
    detuning.abs() <= T::of(8.0) * T::epsilon() * c
}

/// Classifies the cadence `cadence` of a sampler with interval `interval` seconds over `window`.
///
/// The nearest resonance is `n/2` with `n = max(1, round(2c))`, reduced to lowest terms. With
/// `δ = c − p/q` and the beat period `T_b = interval/(q|δ|)`:
/// - [`Verdict::Exact`] when `δ` is within floating-point rounding of 0 (8 ulps of `c`), or the
///   window is a span `L` with `L ≤` [`EXACT_DRIFT`]`·T_b`;
/// - [`Verdict::Near`] otherwise when `q|δ| ≤` [`NEAR_DRIFT_PER_SAMPLE`] (a beat period of at
///   least 100 samples); for an unbounded window the long-run statistics are then the
///   incommensurate ones, and "near" says that finite windows see them vary slowly;
/// - [`Verdict::None`] otherwise.
///
/// Clock effects: classify the interval the sampler actually runs at. A schedule built with
/// [`Schedule::on_clock`](crate::Schedule::on_clock) has a whole number of ticks as interval,
/// which detunes a nominal resonance (see [`classify_schedule`](super::classify_schedule));
/// [`with_tag_resolution`](crate::Schedule::with_tag_resolution) rounds only the reported tags
/// and leaves the cadence, hence the classification, unchanged.
///
/// # Errors
/// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] (wrapped) naming `cadence`,
/// `interval` or `span`; [`AnalyticError::ResonanceBeyondRange`] for a cadence of `2⁶⁴` or more
/// (whose nearest resonance has no `u64` numerator).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Ratio, Verdict, Window, classify};
/// // A 10 Hz gyro and a 4.9995 Hz vibration: c = 0.49995, δ = −5·10⁻⁵ from 1/2,
/// // beat period 0.1 s / (2 · 5·10⁻⁵) = 1000 s.
/// let r = classify(4.9995 * 0.1_f64, 0.1, Window::Duration(3600.0))?;
/// assert_eq!((r.nearest(), r.verdict()), (Ratio { p: 1, q: 2 }, Verdict::Near));
/// assert!((r.beat_period().unwrap_or(0.0) / 1000.0 - 1.0).abs() < 1e-9);
/// // Five seconds see 0.5% of a beat: the phase is effectively fixed.
/// assert_eq!(classify(4.9995 * 0.1_f64, 0.1, Window::Duration(5.0))?.verdict(), Verdict::Exact);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn classify<T: Real>(cadence: T, interval: T, window: Window<T>) -> Result<Resonance<T>, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    if c.as_f64() >= RATIO_LIMIT {
        return Err(AnalyticError::ResonanceBeyondRange { cadence: c.as_f64(), limit: RATIO_LIMIT });
    }
    let interval = error::positive("interval", interval)?;
    let span = match window {
        Window::Unbounded => None,
        Window::Duration(l) => Some(error::positive("span", l)?),
    };
    Ok(classify_unchecked(c, interval, span))
}

/// [`classify`] on validated input.
#[inline]
pub(crate) fn classify_unchecked<T: Real>(c: T, interval: T, span: Option<T>) -> Resonance<T> {
    let twice = round_half_away(c + c).max(T::one());
    let n = twice.as_f64();
    // `n` is a whole number ≥ 1: even when its last bit below 2⁵³ is clear, always above (the
    // floats there are even integers); this is `n % 2.0 == 0.0` without `fmod`.
    let even = n >= 9_007_199_254_740_992.0 || (n as u64).is_multiple_of(2);
    // `c + c` overflows only for cadences far beyond 2^53, which are whole numbers.
    let (p, q) = if !twice.finite() {
        (c.as_f64(), 1.0)
    } else if even {
        (n / 2.0, 1.0)
    } else {
        (n, 2.0)
    };
    let detuning = c - T::of(p) / T::of(q);
    let qd = T::of(q) * detuning.abs();
    let negligible_drift = span.is_some_and(|l| l * qd <= T::of(EXACT_DRIFT) * interval);
    let verdict = if within_rounding(detuning, c) || negligible_drift {
        Verdict::Exact
    } else if qd <= T::of(NEAR_DRIFT_PER_SAMPLE) {
        Verdict::Near
    } else {
        Verdict::None
    };
    // p is a float holding an integer (cadences beyond 2^53 are all integers); from 2^64 on
    // (refused by `classify`, reached by `predict`) it saturates.
    let p = if p >= RATIO_LIMIT { u64::MAX } else { p as u64 };
    Resonance { nearest: Ratio { p, q: q as u64 }, detuning, interval, verdict }
}

/// The continued-fraction approximation `a/b` of `x > 0` with the smallest denominator such that
/// `|x − a/b| ≤ tolerance`, if that denominator is at most `max_denominator`.
pub(crate) fn rational(x: f64, tolerance: f64, max_denominator: u64) -> Option<Ratio> {
    if !(x > 0.0 && x.is_finite()) {
        return None;
    }
    let (mut h0, mut h1) = (0u128, 1u128);
    let (mut k0, mut k1) = (1u128, 0u128);
    let mut r = x;
    for _ in 0..64 {
        let a = nalgebra::ComplexField::floor(r);
        if a > 1e18 {
            return None;
        }
        let a = a as u128;
        let h2 = a.checked_mul(h1)?.checked_add(h0)?;
        let k2 = a.checked_mul(k1)?.checked_add(k0)?;
        if k2 > max_denominator as u128 || h2 > u64::MAX as u128 {
            return None;
        }
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        if (x - h1 as f64 / k1 as f64).abs() <= tolerance {
            return (h1 > 0).then_some(Ratio { p: h1 as u64, q: k1 as u64 });
        }
        let frac = r - a as f64;
        if frac <= 0.0 {
            return None;
        }
        r = 1.0 / frac;
    }
    None
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Number of measurements in one joint period of vibration, gyro and sensor when the rate
/// cadence is `a/b` and the sensor cadence `P/Q` (both in lowest terms): the joint period is
/// `lcm(a, P)` vibration periods, holding `lcm(a, P)·Q/P` measurements (`docs/theory.md`,
/// "Both cadences rational"). `None` on overflow.
pub(crate) fn joint_measurements(rate: Ratio, sensor: Ratio) -> Option<u64> {
    let l = (rate.p / gcd(rate.p, sensor.p)).checked_mul(sensor.p)?;
    (l / sensor.p).checked_mul(sensor.q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rational_finds_decimal_cadences() {
        assert_eq!(rational(0.57, 8.0 * f64::EPSILON * 0.57, 1 << 20), Some(Ratio { p: 57, q: 100 }));
        assert_eq!(rational(0.5, 1e-16, 10), Some(Ratio { p: 1, q: 2 }));
        assert_eq!(rational(3.0, 1e-15, 10), Some(Ratio { p: 3, q: 1 }));
        // 1/√2 has no small-denominator rational within rounding.
        assert_eq!(rational(core::f64::consts::FRAC_1_SQRT_2, 1e-15, 1 << 20), None);
    }

    #[test]
    fn joint_period_counts() {
        // c = 57/100, s = 1: 57 periods, 57 measurements.
        assert_eq!(joint_measurements(Ratio { p: 57, q: 100 }, Ratio { p: 1, q: 1 }), Some(57));
        // c = 1/2, s = 731/10000: lcm(1, 731) = 731 periods, 731·10000/731 measurements.
        assert_eq!(joint_measurements(Ratio { p: 1, q: 2 }, Ratio { p: 731, q: 10000 }), Some(10000));
        // c = 3/2, s = 3/4: 3 periods, 4 measurements.
        assert_eq!(joint_measurements(Ratio { p: 3, q: 2 }, Ratio { p: 3, q: 4 }), Some(4));
    }

    #[test]
    fn nearest_resonances() {
        let r = classify_unchecked(0.1_f64, 1.0, None);
        assert_eq!(r.nearest(), Ratio { p: 1, q: 2 });
        assert_eq!(r.verdict(), Verdict::None);
        let r = classify_unchecked(2.0_f64, 1.0, None);
        assert_eq!((r.nearest(), r.verdict()), (Ratio { p: 2, q: 1 }, Verdict::Exact));
        let r = classify_unchecked(1.5_f64 + 1e-3, 1.0, None);
        assert_eq!((r.nearest(), r.verdict()), (Ratio { p: 3, q: 2 }, Verdict::Near));
        assert!((r.beat_period().unwrap() - 500.0).abs() < 1e-6);
    }
}
