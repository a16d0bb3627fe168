//! Sampling schedules and the sensor traits, with the 1-D gyro and displacement sensor.
//!
//! The traits are generic over the *truth* they observe, so the same abstractions serve the 1-D
//! model (truth: a [`Vibration`]) and the 3-axis model (truth: an attitude motion, in
//! `three_axis`). A sensor is immutable and its `k`-th output is a pure function of `k`
//! (noise included, see the crate docs on reproducibility), so samples can be drawn in any order
//! and from any thread.

use crate::error::{self, Error};
use crate::noise;
use crate::real::Real;
use crate::time::Time;
use crate::vibration::Vibration;

/// Uniform sample times `t_k = start + k · interval`, with optional quantized time tags.
///
/// By default the schedule is unbounded in both directions (every integer `k`), which is what the
/// paper's long-span model needs; [`with_count`](Schedule::with_count) limits it to
/// `k = 0 … n−1`.
///
/// Two distinct clock effects are modelled:
/// - [`with_tag_resolution`](Schedule::with_tag_resolution): samples are taken at the exact
///   instants `t_k` but *reported* with tags rounded to the clock resolution (a tag error of at
///   most half a tick, no drift);
/// - [`on_clock`](Schedule::on_clock): the sampler itself runs on the clock, so the start and the
///   interval are whole numbers of ticks. This changes the effective cadence, and is what turns a
///   nominally exact resonance into a near one.
///
/// # Example
/// ```
/// use pseudonoise::Schedule;
/// let s = Schedule::new(0.0_f64, 0.3)?.with_tag_resolution(0.25)?;
/// assert!((s.time(3).value() - 0.9).abs() < 1e-15);
/// assert_eq!(s.tag(3).value(), 1.0); // 0.9 s reported on the quarter-second clock
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::ScheduleRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Schedule<T> {
    start: T,
    interval: T,
    count: Option<u64>,
    tag_resolution: Option<T>,
}

impl<T: Real> Schedule<T> {
    /// Samples at `start + k·interval` (seconds) for every integer `k`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `start` or `interval`, [`Error::NonPositive`] for an
    /// interval ≤ 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Schedule};
    /// let s = Schedule::new(0.5_f64, 0.25)?; // unbounded: every integer k
    /// assert_eq!(s.time(4).value(), 1.5);
    /// assert_eq!(s.time(-2).value(), 0.0);
    /// let zero = Schedule::new(0.0_f64, 0.0);
    /// assert_eq!(zero, Err(Error::NonPositive { parameter: "interval", value: 0.0 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(start: T, interval: T) -> Result<Self, Error> {
        let start = error::finite("start", start)?;
        let interval = error::positive("interval", interval)?;
        Ok(Self { start, interval, count: None, tag_resolution: None })
    }

    /// A schedule driven by a clock of resolution `resolution` seconds: `start` and `interval` are
    /// rounded to whole ticks (the interval to at least one tick).
    ///
    /// # Errors
    /// As [`Schedule::new`], and [`Error::NonPositive`] / [`Error::NonFinite`] naming
    /// `resolution`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// // 0.47746 s is 477.46 ticks of a 1 ms clock: the sampler runs every 477 ticks, from tick 0.
    /// let s = Schedule::on_clock(0.0004_f64, 0.47746, 1e-3)?;
    /// assert!((s.interval() - 0.477).abs() < 1e-15); // 477 · 0.001, rounded once
    /// assert_eq!(s.start(), 0.0);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn on_clock(start: T, interval: T, resolution: T) -> Result<Self, Error> {
        let q = error::positive("resolution", resolution)?;
        let s = Self::new(start, interval)?;
        let ticks = (s.interval / q).round().max(T::one());
        let start = (s.start / q).round() * q;
        Self::new(start, ticks * q)
    }

    /// Restricts the schedule to the `count` samples `k = 0 … count−1`.
    ///
    /// # Errors
    /// [`Error::NonPositive`] naming `count` when it is zero.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Schedule};
    /// let s = Schedule::new(0.0_f64, 0.5)?.with_count(4)?; // k = 0, 1, 2, 3
    /// assert_eq!(s.count(), Some(4));
    /// assert!(s.contains(3) && !s.contains(4) && !s.contains(-1));
    /// assert_eq!(s.with_count(0), Err(Error::NonPositive { parameter: "count", value: 0.0 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn with_count(mut self, count: u64) -> Result<Self, Error> {
        if count == 0 {
            return Err(Error::NonPositive { parameter: "count", value: 0.0 });
        }
        self.count = Some(count);
        Ok(self)
    }

    /// Reports time tags rounded to the nearest multiple of `resolution` seconds.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] naming `resolution`;
    /// [`Error::ResolutionTooCoarse`] when it exceeds the interval (two samples could then share a
    /// tag).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Schedule};
    /// let s = Schedule::new(0.0_f64, 0.3)?.with_tag_resolution(0.25)?;
    /// assert_eq!(s.tag(2).value(), 0.5); // taken at 0.6 s, reported on the quarter-second clock
    /// assert!((s.time(2).value() - 0.6).abs() < 1e-15); // the instant itself is unchanged
    /// let too_coarse = Schedule::new(0.0_f64, 0.3)?.with_tag_resolution(0.5);
    /// assert_eq!(too_coarse, Err(Error::ResolutionTooCoarse { resolution: 0.5, interval: 0.3 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn with_tag_resolution(mut self, resolution: T) -> Result<Self, Error> {
        let q = error::positive("resolution", resolution)?;
        if q > self.interval {
            return Err(Error::ResolutionTooCoarse {
                resolution: q.as_f64(),
                interval: self.interval.as_f64(),
            });
        }
        self.tag_resolution = Some(q);
        Ok(self)
    }

    /// Time of sample 0, in seconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// let s = Schedule::new(2.0_f64, 0.5)?;
    /// assert_eq!(s.start(), 2.0);
    /// assert_eq!(s.time(0).value(), s.start());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn start(&self) -> T {
        self.start
    }
    /// Sample interval in seconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// let s = Schedule::new(2.0_f64, 0.5)?;
    /// assert_eq!(s.interval(), 0.5);
    /// assert_eq!(s.time(3).since(s.time(2)), s.interval());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn interval(&self) -> T {
        self.interval
    }
    /// Number of samples, `None` when unbounded.
    #[inline]
    pub fn count(&self) -> Option<u64> {
        self.count
    }
    /// Time-tag resolution in seconds, `None` when tags are exact.
    #[inline]
    pub fn tag_resolution(&self) -> Option<T> {
        self.tag_resolution
    }

    /// `true` when sample `k` exists.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// let unbounded = Schedule::new(0.0_f64, 0.1)?;
    /// assert!(unbounded.contains(-5) && unbounded.contains(i64::MAX));
    /// let bounded = unbounded.with_count(100)?;
    /// assert!(bounded.contains(0) && bounded.contains(99));
    /// assert!(!bounded.contains(-1) && !bounded.contains(100));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn contains(&self, k: i64) -> bool {
        match self.count {
            None => true,
            Some(n) => k >= 0 && (k as u64) < n,
        }
    }

    /// The instant sample `k` is actually taken: `start + k·interval`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// let s = Schedule::new(0.25_f64, 0.5)?.with_tag_resolution(0.2)?;
    /// assert_eq!(s.time(3).value(), 1.75); // 0.25 + 3 · 0.5: tags do not move the instant
    /// assert!((s.tag(3).value() - 1.8).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn time(&self, k: i64) -> Time<T> {
        Time::on_grid(self.start, self.interval, k)
    }

    /// The time tag sample `k` reports: its instant, rounded to the tag resolution if any.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Schedule;
    /// // Tags on a 0.25 s clock are never more than half a tick from the true instants.
    /// let s = Schedule::new(0.0_f64, 0.3)?.with_tag_resolution(0.25)?;
    /// for k in -100..100 {
    ///     assert!(s.tag(k).since(s.time(k)).abs() <= 0.125 + 1e-15);
    /// }
    /// assert_eq!(Schedule::new(0.0_f64, 0.3)?.tag(7), Schedule::new(0.0_f64, 0.3)?.time(7));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn tag(&self, k: i64) -> Time<T> {
        let t = self.time(k);
        match self.tag_resolution {
            None => t,
            Some(q) => t.quantized(q),
        }
    }

    /// The largest `k` whose tag is at or before `t` (bounds of the schedule ignored).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Schedule, Time};
    /// let s = Schedule::new(0.0_f64, 0.5)?;
    /// assert_eq!(s.last_tag_at_or_before(Time::new(1.2)), 2);
    /// assert_eq!(s.last_tag_at_or_before(Time::new(1.0)), 2); // a tag equal to t counts
    /// assert_eq!(s.last_tag_at_or_before(Time::new(-0.1)), -1);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn last_tag_at_or_before(&self, t: Time<T>) -> i64 {
        let guess = (t.since(Time::new(self.start)) / self.interval).floor();
        let mut k = clamp_index(guess);
        // Tags differ from the grid by at most half an interval, so a few steps always suffice;
        // the bound only guards against pathological float input.
        for _ in 0..4 {
            if !self.tag(k).le(t) {
                k = k.saturating_sub(1);
            } else if self.tag(k.saturating_add(1)).le(t) {
                k = k.saturating_add(1);
            } else {
                return k;
            }
        }
        if self.tag(k).le(t) && !self.tag(k.saturating_add(1)).le(t) {
            return k;
        }
        self.search_last_tag(k, t)
    }

    /// [`last_tag_at_or_before`](Self::last_tag_at_or_before) when the float guess is more than a
    /// few samples off (indices beyond `2^53`, where `t / interval` is rounded to several samples):
    /// a galloping search from `k` for a bracket, then bisection; tags are non-decreasing in the
    /// index, so this finds the answer in O(log) tag evaluations.
    fn search_last_tag(&self, k: i64, t: Time<T>) -> i64 {
        let at_or_before = |k: i64| self.tag(k).le(t);
        let (mut lo, mut hi) = (i128::from(k), i128::from(k));
        let mut step: i128 = 1;
        let (min, max) = (i128::from(i64::MIN), i128::from(i64::MAX));
        if at_or_before(k) {
            loop {
                hi = (lo + step).min(max);
                if hi == lo {
                    return i64::MAX;
                }
                if !at_or_before(hi as i64) {
                    break;
                }
                lo = hi;
                step *= 2;
            }
        } else {
            loop {
                lo = (hi - step).max(min);
                if lo == hi {
                    return i64::MIN;
                }
                if at_or_before(lo as i64) {
                    break;
                }
                hi = lo;
                step *= 2;
            }
        }
        // Invariant: tag(lo) ≤ t < tag(hi).
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if at_or_before(mid as i64) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo as i64
    }
}

/// Converts a float index estimate to `i64`, saturating.
#[inline]
fn clamp_index<T: Real>(x: T) -> i64 {
    let x = x.as_f64();
    if x.is_nan() {
        0
    } else if x >= i64::MAX as f64 {
        i64::MAX - 2
    } else if x <= i64::MIN as f64 {
        i64::MIN + 2
    } else {
        x as i64
    }
}

/// A rate sensor: a gyro whose `k`-th sample integrates the motion of `Truth`.
///
/// `Truth` is a [`Vibration`] for the 1-D model and an attitude motion for the 3-axis model.
///
/// # Example
/// ```
/// use pseudonoise::*;
///
/// /// A gyro whose accumulated angle starts from a wrong initial attitude.
/// struct OffsetGyro {
///     inner: Gyro<f64>,
///     offset: f64,
/// }
/// impl<V: Vibration<f64>> RateSensor<f64, V> for OffsetGyro {
///     type Sample = GyroSample<f64>;
///     fn schedule(&self) -> &Schedule<f64> {
///         self.inner.schedule()
///     }
///     fn sample(&self, truth: &V, k: i64) -> GyroSample<f64> {
///         let s = self.inner.sample(truth, k);
///         GyroSample { angle: s.angle + self.offset, ..s }
///     }
/// }
/// let v = Sinusoid::unit(0.3_f64)?;
/// let ideal = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let offset = OffsetGyro { inner: ideal, offset: 1e-3 };
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
/// let a = residuals(&v, &ideal, &sensor, Propagation::Interpolate, Span::first(1000))?;
/// let b = residuals(&v, &offset, &sensor, Propagation::Interpolate, Span::first(1000))?;
/// // The offset shifts every expected displacement by itself, so p drops by exactly 1e-3 (to
/// // rounding: the ideal stream is evaluated incrementally, see `Residuals`).
/// for (a, b) in a.zip(b) {
///     assert!((a.pseudonoise - b.pseudonoise - 1e-3).abs() < 1e-12);
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait RateSensor<T: Real, Truth: ?Sized> {
    /// What one sample reports.
    type Sample;
    /// When samples are taken and how they are tagged.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?);
    /// // Through the trait the truth type must be named (it is a parameter of the trait).
    /// let s = RateSensor::<f64, Sinusoid<f64>>::schedule(&g);
    /// assert_eq!(s.interval(), 0.1);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn schedule(&self) -> &Schedule<T>;
    /// Sample `k` (a pure function of `k`: same `k`, same sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?; // θ(t) = sin 2πt
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.125)?);
    /// let s = g.sample(&v, 2);
    /// assert_eq!((s.index, s.time.value()), (2, 0.25));
    /// assert!((s.angle - 1.0).abs() < 1e-15); // θ at a quarter period
    /// assert_eq!(g.sample(&v, 2), s); // a pure function of k
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn sample(&self, truth: &Truth, k: i64) -> Self::Sample;

    /// `true` when sample `k` is exactly the truth at the true time `schedule().time(k)`,
    /// tagged `schedule().tag(k)`, with no bias, noise or quantisation added.
    ///
    /// Residual streams use this to evaluate a sinusoidal truth incrementally on a uniform
    /// schedule (see `docs/performance.md`) instead of calling [`RateSensor::sample`] for every
    /// sample. The default, `false`, is always correct; return `true` only when the promise holds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// type Truth = Sinusoid<f64>;
    /// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?);
    /// assert!(RateSensor::<f64, Truth>::samples_truth_exactly(&g));
    /// assert!(!RateSensor::<f64, Truth>::samples_truth_exactly(&g.with_bias(1e-6)?));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    fn samples_truth_exactly(&self) -> bool {
        false
    }
}

/// An attitude sensor: its `j`-th measurement observes `Truth` at one time tag.
///
/// # Example
/// ```
/// use pseudonoise::*;
///
/// /// A tracker whose exposure is centred `latency` seconds before its time tag.
/// struct LateTracker {
///     schedule: Schedule<f64>,
///     latency: f64,
/// }
/// impl<V: Vibration<f64>> AttitudeSensor<f64, V> for LateTracker {
///     type Measurement = Measurement<f64>;
///     fn schedule(&self) -> &Schedule<f64> {
///         &self.schedule
///     }
///     fn measure(&self, truth: &V, j: i64) -> Measurement<f64> {
///         let tag = self.schedule.tag(j);
///         Measurement { index: j, time: tag, value: truth.displacement_at(tag.offset(-self.latency)) }
///     }
/// }
/// let v = Sinusoid::unit(0.0_f64)?; // time in vibration periods
/// let tracker = LateTracker { schedule: Schedule::new(0.0, 0.25)?, latency: 0.25 };
/// // Tagged at a quarter period but exposed at t = 0: it sees θ = 0 instead of 1.
/// assert!(tracker.measure(&v, 1).value.abs() < 1e-15);
/// // With a gyro sample at every tag the propagation is exact, so the residuals are the
/// // latency error θ(t − τ) − θ(t) alone.
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.25)?);
/// for r in residuals(&v, &gyro, &tracker, Propagation::Interpolate, Span::first(8))? {
///     let t = r.time.value();
///     assert!((r.pseudonoise - (v.displacement(t - 0.25) - v.displacement(t))).abs() < 1e-12);
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait AttitudeSensor<T: Real, Truth: ?Sized> {
    /// What one measurement reports.
    type Measurement;
    /// When measurements are taken and how they are tagged.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let s = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.2)?);
    /// // Through the trait the truth type must be named (it is a parameter of the trait).
    /// assert_eq!(AttitudeSensor::<f64, Sinusoid<f64>>::schedule(&s).interval(), 0.2);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn schedule(&self) -> &Schedule<T>;
    /// Measurement `j` (a pure function of `j`).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid, Vibration};
    /// let v = Sinusoid::new(1e-5_f64, 2.0, 0.0)?; // 10 µrad at 2 Hz
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.05)?);
    /// let m = s.measure(&v, 3);
    /// assert_eq!(m.index, 3);
    /// assert!((m.time.value() - 0.15).abs() < 1e-16);
    /// assert_eq!(m.value, v.displacement_at(m.time)); // exact sensor: the truth at the tag
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn measure(&self, truth: &Truth, j: i64) -> Self::Measurement;

    /// `true` when measurement `j` is exactly the truth at the true time `schedule().time(j)`,
    /// tagged `schedule().tag(j)`, with no noise added.
    ///
    /// Residual streams use this to evaluate a sinusoidal truth incrementally on a uniform
    /// schedule (see `docs/performance.md`) instead of calling [`AttitudeSensor::measure`] for
    /// every measurement. The default, `false`, is always correct; return `true` only when the
    /// promise holds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// type Truth = Sinusoid<f64>;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1)?);
    /// assert!(AttitudeSensor::<f64, Truth>::measures_truth_exactly(&s));
    /// assert!(!AttitudeSensor::<f64, Truth>::measures_truth_exactly(&s.with_noise(1e-6, 7)?));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    fn measures_truth_exactly(&self) -> bool {
        false
    }
}

impl<T: Real, Truth: ?Sized, G: RateSensor<T, Truth> + ?Sized> RateSensor<T, Truth> for &G {
    type Sample = G::Sample;
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        (**self).schedule()
    }
    #[inline]
    fn sample(&self, truth: &Truth, k: i64) -> Self::Sample {
        (**self).sample(truth, k)
    }
    #[inline]
    fn samples_truth_exactly(&self) -> bool {
        (**self).samples_truth_exactly()
    }
}

impl<T: Real, Truth: ?Sized, S: AttitudeSensor<T, Truth> + ?Sized> AttitudeSensor<T, Truth> for &S {
    type Measurement = S::Measurement;
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        (**self).schedule()
    }
    #[inline]
    fn measure(&self, truth: &Truth, j: i64) -> Self::Measurement {
        (**self).measure(truth, j)
    }
    #[inline]
    fn measures_truth_exactly(&self) -> bool {
        (**self).measures_truth_exactly()
    }
}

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
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct GyroSample<T> {
    /// Sample index `k` in the gyro schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// Accumulated angle in radians; equal to θ(t_k) for an ideal gyro.
    pub angle: T,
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
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Measurement<T> {
    /// Measurement index `j` in the sensor schedule.
    pub index: i64,
    /// Reported time tag (seconds).
    pub time: Time<T>,
    /// Measured displacement in radians; equal to θ(t_j) for an exact sensor.
    pub value: T,
}

/// Noise stream identifiers, so a gyro and a sensor sharing a seed draw independent noise.
const GYRO_STREAM: u64 = 0x6779_726f; // "gyro"
const SENSOR_STREAM: u64 = 0x7365_6e73; // "sens"

/// The 1-D integrating gyro: sample `k` reports the accumulated angle at instant `t_k`.
///
/// Ideal by default (the paper's assumption: the angle equals the true displacement θ(t_k));
/// optional errors, applied in this order:
/// `angle = quantize(θ(t_k) + bias·t_k + σ·n_k)` with `n_k` standard normal from the seed.
///
/// # Example
/// ```
/// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
/// let v = Sinusoid::unit(0.0_f64)?;
/// let g = Gyro::ideal(Schedule::new(0.0, 0.25)?);
/// let s = g.sample(&v, 1);
/// assert!((s.angle - 1.0).abs() < 1e-15); // θ at a quarter period
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::GyroRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Gyro<T> {
    schedule: Schedule<T>,
    bias: T,
    angle_noise: T,
    angle_quantum: Option<T>,
    seed: u64,
}

impl<T: Real> Gyro<T> {
    /// An exact gyro on `schedule`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, Schedule};
    /// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?);
    /// assert!(g.is_ideal());
    /// assert_eq!((g.bias(), g.angle_noise(), g.angle_quantum()), (0.0, 0.0, None));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn ideal(schedule: Schedule<T>) -> Self {
        Self { schedule, bias: T::zero(), angle_noise: T::zero(), angle_quantum: None, seed: 0 }
    }

    /// Adds a constant rate bias in rad/s (the angle drifts by `bias · t_k`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming `bias`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Gyro, RateSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.25)?).with_bias(1e-3)?;
    /// // Sample 4 is at t = 1 s, where θ = sin 2π = 0: the angle is the drift 1e-3 rad/s · 1 s.
    /// assert!((g.sample(&v, 4).angle - 1e-3).abs() < 1e-18);
    /// assert!(matches!(g.with_bias(f64::NAN), Err(Error::NonFinite { parameter: "bias", .. })));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn with_bias(mut self, bias: T) -> Result<Self, Error> {
        self.bias = error::finite("bias", bias)?;
        Ok(self)
    }

    /// Adds white angle noise of standard deviation `sigma` rad per sample, drawn from `seed`.
    ///
    /// # Errors
    /// [`Error::Negative`] / [`Error::NonFinite`] naming `sigma`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid, Summary};
    /// let still = Sinusoid::new(0.0_f64, 1.0, 0.0)?; // no motion: the angles are pure noise
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.1)?).with_angle_noise(1e-6, 42)?;
    /// let s: Summary<f64> = (0..10_000).map(|k| g.sample(&still, k).angle).collect();
    /// // The sample std of 10⁴ normal draws is within 5% of σ (its own std is σ/√(2n) ≈ 0.7%).
    /// assert!((s.std().unwrap_or(0.0) / 1e-6 - 1.0).abs() < 0.05);
    /// // Same seed, same noise.
    /// let again = Gyro::ideal(Schedule::new(0.0, 0.1)?).with_angle_noise(1e-6, 42)?;
    /// assert_eq!(again.sample(&still, 123), g.sample(&still, 123));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_angle_noise(mut self, sigma: T, seed: u64) -> Result<Self, Error> {
        self.angle_noise = error::non_negative("sigma", sigma)?;
        self.seed = seed;
        Ok(self)
    }

    /// Rounds reported angles to multiples of `quantum` rad.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] naming `quantum`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.25)?).with_angle_quantum(0.3)?;
    /// // θ = 1 rad at sample 1 is reported as the nearest multiple of 0.3 rad.
    /// assert!((g.sample(&v, 1).angle - 0.9).abs() < 1e-15);
    /// assert_eq!(g.angle_quantum(), Some(0.3));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_angle_quantum(mut self, quantum: T) -> Result<Self, Error> {
        self.angle_quantum = Some(error::positive("quantum", quantum)?);
        Ok(self)
    }

    /// The sampling schedule (also available through [`RateSensor::schedule`], which needs the
    /// truth type spelled out).
    #[inline]
    pub fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// Rate bias in rad/s.
    pub fn bias(&self) -> T {
        self.bias
    }
    /// White angle noise (1σ) in rad.
    pub fn angle_noise(&self) -> T {
        self.angle_noise
    }
    /// Angle quantum in rad, if any.
    pub fn angle_quantum(&self) -> Option<T> {
        self.angle_quantum
    }
    /// `true` when the gyro adds no error of its own (tags may still be quantized).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, Schedule};
    /// let s = Schedule::new(0.0_f64, 0.1)?;
    /// assert!(Gyro::ideal(s).is_ideal());
    /// assert!(Gyro::ideal(s.with_tag_resolution(1e-3)?).is_ideal()); // tags are the schedule's business
    /// assert!(!Gyro::ideal(s).with_bias(1e-9)?.is_ideal());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn is_ideal(&self) -> bool {
        self.bias == T::zero() && self.angle_noise == T::zero() && self.angle_quantum.is_none()
    }

    /// The error-free accumulated angle plus this gyro's errors, for a true angle `angle` at
    /// sample `k`. Shared with the 3-axis gyro, which applies it per axis.
    #[inline]
    pub(crate) fn corrupt(&self, angle: T, k: i64, stream: u64) -> T {
        let mut a = angle;
        if self.bias != T::zero() {
            a += self.bias * self.schedule.time(k).value();
        }
        if self.angle_noise != T::zero() {
            a += self.angle_noise * noise::standard_normal::<T>(self.seed, GYRO_STREAM ^ stream, k);
        }
        if let Some(q) = self.angle_quantum {
            // A quantum below the angle's own resolution (a/q overflows) leaves it unchanged.
            let n = (a / q).round();
            if n.finite() {
                a = n * q;
            }
        }
        a
    }
}

impl<T: Real, V: Vibration<T> + ?Sized> RateSensor<T, V> for Gyro<T> {
    type Sample = GyroSample<T>;
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    #[inline]
    fn sample(&self, truth: &V, k: i64) -> GyroSample<T> {
        let theta = truth.displacement_at(self.schedule.time(k));
        let angle = if self.is_ideal() { theta } else { self.corrupt(theta, k, 0) };
        GyroSample { index: k, time: self.schedule.tag(k), angle }
    }
    #[inline]
    fn samples_truth_exactly(&self) -> bool {
        self.is_ideal()
    }
}

/// The 1-D attitude sensor: measurement `j` reports θ(t_j), plus optional white noise.
///
/// # Example
/// ```
/// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
/// let v = Sinusoid::unit(0.0_f64)?;
/// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?);
/// assert_eq!(s.measure(&v, 0).value, 0.0);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::DisplacementSensorRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct DisplacementSensor<T> {
    schedule: Schedule<T>,
    noise: T,
    seed: u64,
}

impl<T: Real> DisplacementSensor<T> {
    /// An exact sensor on `schedule` (the paper's assumption).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid, Vibration};
    /// let v = Sinusoid::new(1e-5_f64, 2.0, 0.0)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.01, 0.1)?);
    /// assert_eq!(s.noise(), 0.0);
    /// for j in 0..10 {
    ///     let m = s.measure(&v, j);
    ///     assert_eq!(m.value, v.displacement_at(m.time));
    /// }
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn exact(schedule: Schedule<T>) -> Self {
        Self { schedule, noise: T::zero(), seed: 0 }
    }

    /// Adds white measurement noise of standard deviation `sigma` rad, drawn from `seed`.
    ///
    /// # Errors
    /// [`Error::Negative`] / [`Error::NonFinite`] naming `sigma`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid, Summary};
    /// let still = Sinusoid::new(0.0_f64, 1.0, 0.0)?; // no motion: the measurements are pure noise
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?).with_noise(2e-5, 9)?;
    /// let stats: Summary<f64> = (0..10_000).map(|j| s.measure(&still, j).value).collect();
    /// // The sample std of 10⁴ normal draws is within 5% of σ (its own std is σ/√(2n) ≈ 0.7%).
    /// assert!((stats.std().unwrap_or(0.0) / 2e-5 - 1.0).abs() < 0.05);
    /// assert!(s.with_noise(-1.0, 9).is_err());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_noise(mut self, sigma: T, seed: u64) -> Result<Self, Error> {
        self.noise = error::non_negative("sigma", sigma)?;
        self.seed = seed;
        Ok(self)
    }

    /// The sampling schedule (also available through [`AttitudeSensor::schedule`]).
    #[inline]
    pub fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// Measurement noise (1σ) in rad.
    pub fn noise(&self) -> T {
        self.noise
    }
}

impl<T: Real, V: Vibration<T> + ?Sized> AttitudeSensor<T, V> for DisplacementSensor<T> {
    type Measurement = Measurement<T>;
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    #[inline]
    fn measure(&self, truth: &V, j: i64) -> Measurement<T> {
        let mut value = truth.displacement_at(self.schedule.time(j));
        if self.noise != T::zero() {
            value += self.noise * noise::standard_normal::<T>(self.seed, SENSOR_STREAM, j);
        }
        Measurement { index: j, time: self.schedule.tag(j), value }
    }
    #[inline]
    fn measures_truth_exactly(&self) -> bool {
        self.noise == T::zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sinusoid;

    #[test]
    fn schedule_errors() {
        assert!(matches!(Schedule::new(0.0_f64, 0.0), Err(Error::NonPositive { parameter: "interval", .. })));
        assert!(matches!(Schedule::new(f64::NAN, 1.0), Err(Error::NonFinite { parameter: "start", .. })));
        assert!(matches!(
            Schedule::new(0.0_f64, 1.0).unwrap().with_tag_resolution(2.0),
            Err(Error::ResolutionTooCoarse { .. })
        ));
        assert!(matches!(
            Schedule::new(0.0_f64, 1.0).unwrap().with_count(0),
            Err(Error::NonPositive { parameter: "count", .. })
        ));
        assert!(matches!(
            Schedule::on_clock(0.0_f64, 1.0, -1.0),
            Err(Error::NonPositive { parameter: "resolution", .. })
        ));
    }

    #[test]
    fn on_clock_snaps_interval() {
        let s = Schedule::on_clock(0.0004_f64, 0.47746, 0.001).unwrap();
        assert!((s.interval() - 0.477).abs() < 1e-15);
        assert_eq!(s.start(), 0.0);
    }

    #[test]
    fn last_tag_at_or_before_with_quantized_tags() {
        let s = Schedule::new(0.03_f64, 0.25).unwrap().with_tag_resolution(0.1).unwrap();
        for i in -200..200 {
            let t = Time::new(i as f64 * 0.0173);
            let k = s.last_tag_at_or_before(t);
            assert!(s.tag(k).le(t));
            assert!(!s.tag(k + 1).le(t));
        }
    }

    #[test]
    fn gyro_errors_apply() {
        let v = Sinusoid::unit(0.0_f64).unwrap();
        let sched = Schedule::new(0.0, 0.25).unwrap();
        let g = Gyro::ideal(sched).with_bias(0.1).unwrap();
        // Sample 4 at t = 1 s: θ = 0, bias contributes 0.1 rad.
        assert!((g.sample(&v, 4).angle - 0.1).abs() < 1e-15);
        let g = Gyro::ideal(sched).with_angle_quantum(0.3).unwrap();
        assert!((g.sample(&v, 1).angle - 0.9).abs() < 1e-15);
        let g = Gyro::ideal(sched).with_angle_noise(0.01, 3).unwrap();
        assert_eq!(g.sample(&v, 7), g.sample(&v, 7));
        assert_ne!(g.sample(&v, 7).angle, Gyro::ideal(sched).sample(&v, 7).angle);
    }
}
