//! Sampling schedules and the sensor traits, with the 1-D gyro and displacement sensor.
//!
//! The traits are generic over the *attitude representation* they report (a 1-D angle, or a
//! rotation in `three_axis`) and read any truth of that representation ([`Motion`]: a
//! [`Vibration`](crate::Vibration), or an attitude motion), so one implementation serves the 1-D
//! and the 3-axis model (`docs/design.md`). A sensor is immutable and its `k`-th output is a pure function of `k`
//! (noise included, see the crate docs on reproducibility), so samples can be drawn in any order
//! and from any thread.

use crate::attitude::{Attitude, Motion};
use crate::error::{self, Error};
use crate::noise;
use crate::propagation::Propagation;
use crate::real::Real;
pub use crate::sample::{GyroSample, Measurement};
use crate::time::Time;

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

    /// The indices `(k₀, k₁)`, `k₁ = k₀ + 1`, of the two samples of this (gyro) schedule that `mode` uses
    /// at time `t`. For the higher-order schemes, which use more samples (see
    /// [`stencil`](Self::stencil)), the pair of the linear scheme of the same kind:
    /// `CubicInterpolate` gives `Interpolate`'s pair (the samples around `t`),
    /// `QuadraticExtrapolate` gives `Extrapolate`'s (the two most recent).
    ///
    /// Interpolation takes the last sample at or before `t` and the next one (at a sample's own
    /// tag the result does not depend on the other sample; at the end of a bounded schedule the
    /// previous one is taken instead). Extrapolation takes the last sample at or before `t` and
    /// the one before it.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Propagation, Schedule, Time};
    /// let gyro = Schedule::new(0.0_f64, 1.0)?; // gyro samples at t = k seconds
    /// let t = Time::new(2.5);
    /// assert_eq!(gyro.sample_indices(Propagation::Interpolate, t), (2, 3));
    /// assert_eq!(gyro.sample_indices(Propagation::Extrapolate, t), (1, 2));
    /// // At a sample's own tag that sample counts as available...
    /// assert_eq!(gyro.sample_indices(Propagation::Extrapolate, Time::new(2.0)), (1, 2));
    /// // ...and at the end of a bounded schedule interpolation takes the previous sample.
    /// let bounded = gyro.with_count(3)?;
    /// assert_eq!(bounded.sample_indices(Propagation::Interpolate, Time::new(2.0)), (1, 2));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn sample_indices(&self, mode: Propagation, t: Time<T>) -> (i64, i64) {
        let gyro = self;
        let k = gyro.last_tag_at_or_before(t);
        match mode {
            Propagation::Interpolate => {
                // Saturating: indices near ±2⁶³ only arise from absurd intervals, and must not
                // overflow there.
                if gyro.tag(k) == t && !gyro.contains(k.saturating_add(1)) {
                    (k.saturating_sub(1), k)
                } else {
                    (k, k.saturating_add(1))
                }
            }
            Propagation::Extrapolate | Propagation::QuadraticExtrapolate => (k.saturating_sub(1), k),
            Propagation::CubicInterpolate => self.sample_indices(Propagation::Interpolate, t),
        }
    }

    /// The gyro samples `mode` propagates from at time `t`: `(first, n)`, the samples
    /// `first, first+1, …, first+n−1` (`n =` [`Propagation::stencil_len`]), whose polynomial is
    /// evaluated at the position `u = (t − tag(first))/interval ∈ [offset, offset + 1]`
    /// (`offset =` [`Propagation::position_offset`]).
    ///
    /// For the linear schemes this is [`sample_indices`](Self::sample_indices)' pair. Cubic
    /// interpolation takes the two samples at or before `t` and the two after; at a sample's own
    /// tag near either end of a bounded schedule the stencil is moved (the polynomial passes
    /// through that sample, so the value is its angle wherever it sits in the stencil).
    /// Quadratic extrapolation takes the last three samples at or before `t`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Propagation, Schedule, Time};
    /// let gyro = Schedule::new(0.0_f64, 1.0)?; // gyro samples at t = k seconds
    /// let t = Time::new(2.5);
    /// assert_eq!(gyro.stencil(Propagation::Interpolate, t), (2, 2));
    /// assert_eq!(gyro.stencil(Propagation::CubicInterpolate, t), (1, 4));
    /// assert_eq!(gyro.stencil(Propagation::QuadraticExtrapolate, t), (0, 3));
    /// // At the last tag of a bounded schedule the cubic stencil ends there.
    /// let bounded = gyro.with_count(6)?;
    /// assert_eq!(bounded.stencil(Propagation::CubicInterpolate, Time::new(5.0)), (2, 4));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn stencil(&self, mode: Propagation, t: Time<T>) -> (i64, usize) {
        match mode {
            Propagation::Interpolate | Propagation::Extrapolate => (self.sample_indices(mode, t).0, 2),
            Propagation::QuadraticExtrapolate => (self.last_tag_at_or_before(t).saturating_sub(2), 3),
            Propagation::CubicInterpolate => {
                let k = self.last_tag_at_or_before(t);
                let mut first = k.saturating_sub(1);
                if self.tag(k) == t {
                    // Move the stencil inside a bounded schedule while it still holds sample k.
                    while !self.contains(first.saturating_add(3)) && first > k.saturating_sub(3) {
                        first -= 1;
                    }
                    while !self.contains(first) && first < k {
                        first += 1;
                    }
                }
                (first, 4)
            }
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

/// What a sensor declares about its own errors, for the analytic prediction.
///
/// `analytic::predict` reads this through [`Sampled::declared`] and accounts for each effect in
/// closed form where one exists (`docs/theory.md`, "Declared sensor errors"). A sensor that
/// returns `None` declares nothing: the prediction then simulates that sensor instead of
/// presenting an ideal-sensor answer as its own.
///
/// All effects are relative to the truth the sensor observes; sample `k` tagged `t_k` reports
/// `quantize(truth(t_k − delay) + bias + rate_bias·t_k + noise·n_k)`, with `n_k` standard normal.
///
/// # Example
/// ```
/// use pseudonoise::{Declared, DisplacementSensor, Sampled, Schedule};
/// let s = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1)?).with_bias(1e-6)?;
/// let d = s.declared().ok_or("the crate's sensors declare their errors")?;
/// assert_eq!((d.bias, d.noise, d.delay), (1e-6, 0.0, 0.0));
/// assert!(!d.is_exact());
/// assert!(Declared::<f64>::exact().is_exact());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Declared<T> {
    /// Time-tag latency in seconds: the sample tagged `t` reports the truth at `t − delay`.
    pub delay: T,
    /// Constant offset added to every output, radians.
    pub bias: T,
    /// Drift rate added to every output, rad/s (a gyro's rate bias; `0` for attitude sensors).
    pub rate_bias: T,
    /// Standard deviation of the white noise added to every output, radians.
    pub noise: T,
    /// Quantum the outputs are rounded to, radians, if any.
    pub quantum: Option<T>,
}

impl<T: Real> Declared<T> {
    /// No error at all: the paper's perfect sensor.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Declared;
    /// let d = Declared::<f64>::exact();
    /// assert!(d.is_exact() && d.quantum.is_none());
    /// ```
    pub fn exact() -> Self {
        let zero = T::zero();
        Self { delay: zero, bias: zero, rate_bias: zero, noise: zero, quantum: None }
    }

    /// A declaration with every effect given (seconds, rad, rad/s, rad, rad).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite value, [`Error::Negative`] for a negative delay or
    /// noise, [`Error::NonPositive`] for a quantum ≤ 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Declared, Error};
    /// let d = Declared::new(0.01_f64, 0.0, 0.0, 2e-6, None)?;
    /// assert_eq!(d.delay, 0.01);
    /// assert_eq!(Declared::new(-1.0_f64, 0.0, 0.0, 0.0, None), Err(Error::Negative { parameter: "delay", value: -1.0 }));
    /// # Ok::<(), Error>(())
    /// ```
    #[inline]
    pub fn new(delay: T, bias: T, rate_bias: T, noise: T, quantum: Option<T>) -> Result<Self, Error> {
        Ok(Self {
            delay: error::non_negative("delay", delay)?,
            bias: error::finite("bias", bias)?,
            rate_bias: error::finite("rate_bias", rate_bias)?,
            noise: error::non_negative("noise", noise)?,
            quantum: match quantum {
                Some(q) => Some(error::positive("quantum", q)?),
                None => None,
            },
        })
    }

    /// `true` when every effect is absent.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Declared;
    /// assert!(Declared::new(0.0_f64, 0.0, 0.0, 0.0, None)?.is_exact());
    /// assert!(!Declared::new(0.0_f64, 0.0, 0.0, 0.0, Some(1e-6))?.is_exact());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn is_exact(&self) -> bool {
        self.delay == T::zero()
            && self.bias == T::zero()
            && self.rate_bias == T::zero()
            && self.noise == T::zero()
            && self.quantum.is_none()
    }
}

mod sealed {
    /// Names the crate-private fast-path switches of the sensor traits: a type outside the crate
    /// cannot name it, so it cannot override them (and so cannot switch a fast path on wrongly).
    #[doc(hidden)]
    #[derive(Clone, Copy, Debug)]
    pub struct Token;
}
pub(crate) use sealed::Token;

/// What every sensor has, whatever it measures: a sampling schedule and what it declares about its
/// errors. The supertrait of [`RateSensor`] and [`AttitudeSensor`] (and of the 3-axis star
/// sensors); it has no truth or attitude parameter, so `sensor.schedule()` never needs a type
/// annotation.
///
/// # Example
/// ```
/// use pseudonoise::{Gyro, Sampled, Schedule};
/// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?);
/// assert_eq!(g.schedule().interval(), 0.1);
/// assert!(g.declared().is_some_and(|d| d.is_exact()));
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait Sampled<T: Real> {
    /// When samples are taken and how they are tagged.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{DisplacementSensor, Sampled, Schedule};
    /// let s = DisplacementSensor::exact(Schedule::new(0.5_f64, 0.2)?);
    /// assert_eq!(s.schedule().time(5).value(), 1.5); // no annotation of the truth type needed
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn schedule(&self) -> &Schedule<T>;

    /// The sensor's errors, as far as it declares them; `None` (the default) declares nothing.
    ///
    /// The analytic prediction trusts this: a sensor whose samples do not follow its
    /// declaration gets a prediction of the declared sensor. Residual streams never read it.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, Sampled, Schedule};
    /// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?).with_delay(0.01)?.with_angle_noise(1e-6, 7)?;
    /// let d = g.declared().ok_or("the crate's gyro declares its errors")?;
    /// assert_eq!((d.delay, d.noise, d.rate_bias), (0.01, 1e-6, 0.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        None
    }

    /// Crate-private fast-path switch: `true` only for the crate's own sensors when their samples
    /// are exactly the truth at the true instants, tagged by the schedule. Cannot be overridden
    /// outside the crate (its argument type cannot be named there).
    #[doc(hidden)]
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        false
    }
}

/// A rate sensor (an integrating gyro): sample `k` reports the accumulated attitude, of
/// representation `A`, at the schedule's instant `t_k` with its tag.
///
/// `A` is a 1-D angle (`T`, the default) or, in `three_axis`, a rotation. Implement it once,
/// generically over `A: Attitude<T>`, and the same gyro drives the 1-D residuals, the analytic
/// prediction (through [`Sampled`]) and the 3-axis model.
///
/// # Example
/// ```
/// use pseudonoise::attitude::{Attitude, Motion};
/// use pseudonoise::*;
///
/// /// A gyro whose samples are `delay` seconds late: the sample tagged t carries the truth at t − delay.
/// struct LateGyro {
///     schedule: Schedule<f64>,
///     delay: f64,
/// }
/// impl Sampled<f64> for LateGyro {
///     fn schedule(&self) -> &Schedule<f64> {
///         &self.schedule
///     }
/// }
/// impl<A: Attitude<f64>> RateSensor<f64, A> for LateGyro {
///     fn sample<M: Motion<f64, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<f64, A> {
///         let tag = self.schedule.tag(k);
///         GyroSample { index: k, time: tag, angle: truth.attitude_at(tag.offset(-self.delay)) }
///     }
/// }
/// let v = Sinusoid::unit(0.0_f64)?; // θ(t) = sin 2πt, time in vibration periods
/// let gyro = LateGyro { schedule: Schedule::new(0.0, 0.25)?, delay: 0.25 };
/// // Tagged at a quarter period, it reports θ(0) = 0 instead of θ(0.25) = 1.
/// assert!(gyro.sample(&v, 1).angle.abs() < 1e-15);
/// // Measured at every gyro tag, the residual is θ(t) − θ(t − 0.25): the delay alone.
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.25)?);
/// for r in residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(8))? {
///     let t = r.time.value();
///     assert!((r.pseudonoise - (v.displacement(t) - v.displacement(t - 0.25))).abs() < 1e-12);
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait RateSensor<T: Real, A: Attitude<T> = T>: Sampled<T> {
    /// Sample `k` of the truth `truth` (a pure function of `k`: same `k`, same sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?; // θ(t) = sin 2πt
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.125)?);
    /// let s = g.sample(&v, 2);
    /// assert_eq!((s.index, s.time.value()), (2, 0.25));
    /// assert!((s.angle - 1.0).abs() < 1e-15); // θ at a quarter period
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn sample<M: Motion<T, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<T, A>;
}

/// An attitude sensor: measurement `j` reports the attitude, of representation `A`, at one time
/// tag.
///
/// `A` is a 1-D angle (`T`, the default) or, in `three_axis`, a rotation: a tracker that reports
/// an attitude. Written once generically over `A: Attitude<T>`, the same sensor yields 1-D
/// residuals and, through `three_axis::CatalogTracker`, 3-axis star observations.
///
/// # Example
/// ```
/// use pseudonoise::attitude::{Attitude, Motion};
/// use pseudonoise::*;
///
/// /// A tracker with a constant bias of `bias` rad about its first axis.
/// struct BiasedTracker {
///     schedule: Schedule<f64>,
///     bias: f64,
/// }
/// impl Sampled<f64> for BiasedTracker {
///     fn schedule(&self) -> &Schedule<f64> {
///         &self.schedule
///     }
/// }
/// impl<A: Attitude<f64>> AttitudeSensor<f64, A> for BiasedTracker {
///     fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
///         let tag = self.schedule.tag(j);
///         Measurement { index: j, time: tag, value: truth.attitude_at(tag).perturbed([self.bias, 0.0, 0.0]) }
///     }
/// }
/// let v = Sinusoid::unit(0.0_f64)?;
/// let tracker = BiasedTracker { schedule: Schedule::new(0.0, 0.25)?, bias: 1e-3 };
/// // With a gyro sample at every tag the propagation is exact: the residual is the bias.
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.25)?);
/// for r in residuals(&v, &gyro, &tracker, Propagation::Interpolate, Span::first(8))? {
///     assert!((r.pseudonoise - 1e-3).abs() < 1e-12);
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub trait AttitudeSensor<T: Real, A: Attitude<T> = T>: Sampled<T> {
    /// Measurement `j` of the truth `truth` (a pure function of `j`).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.25)?);
    /// let m = sensor.measure(&v, 1);
    /// assert!((m.value - 1.0).abs() < 1e-15); // θ at a quarter period
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn measure<M: Motion<T, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<T, A>;
}

impl<T: Real, S: Sampled<T> + ?Sized> Sampled<T> for &S {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        (**self).schedule()
    }
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        (**self).declared()
    }
    #[inline]
    fn samples_truth_exactly(&self, token: Token) -> bool {
        (**self).samples_truth_exactly(token)
    }
}

impl<T: Real, A: Attitude<T>, G: RateSensor<T, A> + ?Sized> RateSensor<T, A> for &G {
    #[inline]
    fn sample<M: Motion<T, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<T, A> {
        (**self).sample(truth, k)
    }
}

impl<T: Real, A: Attitude<T>, S: AttitudeSensor<T, A> + ?Sized> AttitudeSensor<T, A> for &S {
    #[inline]
    fn measure<M: Motion<T, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<T, A> {
        (**self).measure(truth, j)
    }
}

/// A schedule on its own is the paper's perfect sensor: as a [`RateSensor`] it samples the truth
/// exactly at its instants, as an [`AttitudeSensor`] it measures the truth exactly at its tags.
impl<T: Real> Sampled<T> for Schedule<T> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        self
    }
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        Some(Declared::exact())
    }
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        true
    }
}

impl<T: Real, A: Attitude<T>> RateSensor<T, A> for Schedule<T> {
    #[inline]
    fn sample<M: Motion<T, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<T, A> {
        GyroSample { index: k, time: self.tag(k), angle: truth.attitude_at(self.time(k)) }
    }
}

impl<T: Real, A: Attitude<T>> AttitudeSensor<T, A> for Schedule<T> {
    #[inline]
    fn measure<M: Motion<T, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<T, A> {
        Measurement { index: j, time: self.tag(j), value: truth.attitude_at(self.time(j)) }
    }
}

/// `x` rounded to the nearest multiple of `quantum` (the sensors' quantization); a quantum
/// below `x`'s own resolution (`x / quantum` overflows) leaves it unchanged. When the nearest
/// multiple lies beyond the float range (a quantum comparable to the range, `|x|` near it), the
/// nearest representable one, one quantum closer to zero, is taken instead of ±∞.
#[inline]
pub(crate) fn quantize<T: Real>(x: T, quantum: T) -> T {
    let n = (x / quantum).round();
    if !n.finite() {
        return x;
    }
    let m = n * quantum;
    if m.finite() {
        return m;
    }
    // |m| > MAX ≥ |x| means |n| ≥ 1 and |x| ≥ (|n| − ½)·quantum > (|n| − 1)·quantum, which is
    // finite when `n − 1` is exact; beyond 2⁵³ quanta (`n − 1` rounds back to `n`) the quantum is
    // below x's resolution there, and x is left unchanged as for an overflowing `x / quantum`.
    let below = (n - n.signum()) * quantum;
    if below.finite() { below } else { x }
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
    delay: T,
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
        Self {
            schedule,
            delay: T::zero(),
            bias: T::zero(),
            angle_noise: T::zero(),
            angle_quantum: None,
            seed: 0,
        }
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

    /// The sampling schedule (also available through [`Sampled::schedule`]).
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
        self.bias == T::zero()
            && self.angle_noise == T::zero()
            && self.angle_quantum.is_none()
            && self.delay == T::zero()
    }

    /// Time-tag latency in seconds: sample `k`, tagged at `t_k`, reports the angle at
    /// `t_k − delay`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Gyro, RateSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?; // θ(t) = sin 2πt
    /// let g = Gyro::ideal(Schedule::new(0.0, 0.25)?).with_delay(0.25)?;
    /// assert_eq!(g.delay(), 0.25);
    /// // Sample 2 is tagged at half a period but carries θ(0.25) = 1.
    /// assert!((g.sample(&v, 2).angle - 1.0).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn delay(&self) -> T {
        self.delay
    }

    /// Adds a time-tag latency of `delay` seconds (see [`delay`](Self::delay)).
    ///
    /// # Errors
    /// [`Error::Negative`] / [`Error::NonFinite`] naming `delay`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Gyro, Schedule};
    /// let g = Gyro::ideal(Schedule::new(0.0_f64, 0.1)?);
    /// assert!(!g.with_delay(0.01)?.is_ideal());
    /// assert_eq!(g.with_delay(-0.01), Err(Error::Negative { parameter: "delay", value: -0.01 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn with_delay(mut self, delay: T) -> Result<Self, Error> {
        self.delay = error::non_negative("delay", delay)?;
        Ok(self)
    }

    /// The accumulated angle plus this gyro's bias, noise and quantization, for the true angle
    /// `angle` of sample `k`.
    #[inline]
    fn corrupt(&self, angle: T, k: i64) -> T {
        let mut a = angle;
        if self.bias != T::zero() {
            a += self.bias * self.schedule.time(k).value();
        }
        if self.angle_noise != T::zero() {
            a += self.angle_noise * noise::standard_normal::<T>(self.seed, GYRO_STREAM, k);
        }
        match self.angle_quantum {
            Some(q) => quantize(a, q),
            None => a,
        }
    }
}

impl<T: Real> Sampled<T> for Gyro<T> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        Some(Declared {
            delay: self.delay,
            bias: T::zero(),
            rate_bias: self.bias,
            noise: self.angle_noise,
            quantum: self.angle_quantum,
        })
    }
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        self.is_ideal()
    }
}

impl<T: Real> RateSensor<T, T> for Gyro<T> {
    #[inline]
    fn sample<M: Motion<T, T> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<T> {
        let instant = self.schedule.time(k);
        if self.is_ideal() {
            return GyroSample { index: k, time: self.schedule.tag(k), angle: truth.attitude_at(instant) };
        }
        let theta = truth.attitude_at(instant.offset(-self.delay));
        GyroSample { index: k, time: self.schedule.tag(k), angle: self.corrupt(theta, k) }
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
    delay: T,
    bias: T,
    quantum: Option<T>,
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
        Self { schedule, noise: T::zero(), seed: 0, delay: T::zero(), bias: T::zero(), quantum: None }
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

    /// The sampling schedule (also available through [`Sampled::schedule`]).
    #[inline]
    pub fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// Measurement noise (1σ) in rad.
    pub fn noise(&self) -> T {
        self.noise
    }

    /// Adds a constant bias of `bias` rad to every measurement.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming `bias`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.25)?).with_bias(0.5)?;
    /// assert!((s.measure(&v, 1).value - 1.5).abs() < 1e-15); // θ = 1 at a quarter period, plus the bias
    /// assert_eq!(s.bias(), 0.5);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_bias(mut self, bias: T) -> Result<Self, Error> {
        self.bias = error::finite("bias", bias)?;
        Ok(self)
    }

    /// Adds a time-tag latency of `delay` seconds: measurement `j`, tagged at `t_j`, reports the
    /// displacement at `t_j − delay`.
    ///
    /// # Errors
    /// [`Error::Negative`] / [`Error::NonFinite`] naming `delay`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.25)?).with_delay(0.25)?;
    /// assert!((s.measure(&v, 2).value - 1.0).abs() < 1e-15); // tagged at 0.5, exposed at 0.25
    /// assert_eq!(s.delay(), 0.25);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_delay(mut self, delay: T) -> Result<Self, Error> {
        self.delay = error::non_negative("delay", delay)?;
        Ok(self)
    }

    /// Rounds every measurement to a multiple of `quantum` rad (after bias and noise).
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] naming `quantum`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.25)?).with_quantum(0.3)?;
    /// assert!((s.measure(&v, 1).value - 0.9).abs() < 1e-15);
    /// assert_eq!(s.quantum(), Some(0.3));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_quantum(mut self, quantum: T) -> Result<Self, Error> {
        self.quantum = Some(error::positive("quantum", quantum)?);
        Ok(self)
    }

    /// Constant measurement bias in rad (see [`with_bias`](Self::with_bias)).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let still = Sinusoid::new(0.0_f64, 1.0, 0.0)?; // no motion: a measurement is the bias
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?).with_bias(-4e-6)?;
    /// assert_eq!(s.measure(&still, 3).value, s.bias());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn bias(&self) -> T {
        self.bias
    }
    /// Time-tag latency in seconds (see [`with_delay`](Self::with_delay)).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid, Vibration};
    /// let v = Sinusoid::unit(0.1_f64)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?).with_delay(0.03)?;
    /// let m = s.measure(&v, 7);
    /// assert_eq!(m.value, v.displacement(m.time.value() - s.delay()));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn delay(&self) -> T {
        self.delay
    }
    /// Measurement quantum in rad, if any (see [`with_quantum`](Self::with_quantum)).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{AttitudeSensor, DisplacementSensor, Schedule, Sinusoid};
    /// let v = Sinusoid::unit(0.1_f64)?;
    /// let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?).with_quantum(0.25)?;
    /// let q = s.quantum().ok_or("quantized")?;
    /// let x = s.measure(&v, 4).value / q;
    /// assert_eq!(x, x.round()); // every measurement is a whole number of quanta
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn quantum(&self) -> Option<T> {
        self.quantum
    }
    /// `true` when the sensor adds no error (its schedule's tags may still be quantized).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{DisplacementSensor, Schedule};
    /// let s = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1)?);
    /// assert!(s.is_exact() && !s.with_bias(1e-9)?.is_exact());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn is_exact(&self) -> bool {
        self.noise == T::zero() && self.bias == T::zero() && self.delay == T::zero() && self.quantum.is_none()
    }
}

impl<T: Real> Sampled<T> for DisplacementSensor<T> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    #[inline]
    fn declared(&self) -> Option<Declared<T>> {
        Some(Declared {
            delay: self.delay,
            bias: self.bias,
            rate_bias: T::zero(),
            noise: self.noise,
            quantum: self.quantum,
        })
    }
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        self.is_exact()
    }
}

impl<T: Real> AttitudeSensor<T, T> for DisplacementSensor<T> {
    #[inline]
    fn measure<M: Motion<T, T> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<T> {
        let instant = self.schedule.time(j);
        let mut value =
            truth.attitude_at(if self.delay == T::zero() { instant } else { instant.offset(-self.delay) });
        value += self.bias;
        if self.noise != T::zero() {
            value += self.noise * noise::standard_normal::<T>(self.seed, SENSOR_STREAM, j);
        }
        if let Some(q) = self.quantum {
            value = quantize(value, q);
        }
        Measurement { index: j, time: self.schedule.tag(j), value }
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
