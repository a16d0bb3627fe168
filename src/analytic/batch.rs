//! Predictions for a sweep of gyro intervals against one tone: what [`predict`] gives for each
//! interval, with the set-up the intervals share done once and each element taking the short
//! route its resonance verdict allows.
//!
//! A cadence sweep (the paper's Figure 5, a trade study over gyro rates, a Python array of
//! cadences) calls [`predict`] with the same vibration, gyro start, sensor and mode many times.
//! Each call re-checks them, re-derives the vibration phase of the gyro samples, re-builds the
//! integer-resonance law and dispatches on the mode; [`Batch`] does those once in
//! [`Batch::new`]. Per element there remain the interval's check, the classifier and either the
//! incommensurate closed form or, at an exact resonance, its phase law — the very functions
//! [`predict`] runs, in the same order, so every number is bit for bit [`predict`]'s.

use super::closed_form::shifted_variance;
use super::error::AnalyticError;
use super::law::{Moments, PhaseLaw};
use super::predict::{Method, Prediction, predict};
use super::resonance::{Resonance, Verdict, Window, classify_unchecked};
use crate::error;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::sensor::Schedule;
use crate::vibration::Sinusoid;

/// A failure of a batch: the element it happened at, or output slices of the wrong length.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Batch, BatchError};
/// use pseudonoise::{Error, Propagation, Sinusoid};
/// let batch = Batch::new(&Sinusoid::unit(0.0_f64)?, 0.0, None, Propagation::Interpolate)?;
/// let err = batch.predict_each(&[0.3, 0.7, -1.0, 0.2], |_, _| ()).unwrap_err();
/// let BatchError::Element { index, source } = &err else { panic!("{err}") };
/// assert_eq!(*index, 2);
/// assert_eq!(*source, Error::NonPositive { parameter: "interval", value: -1.0 }.into());
/// assert_eq!(err.to_string(), "element 2: `interval` must be positive, got -1");
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum BatchError {
    /// The prediction of element `index` failed (a non-positive or non-finite interval, or an
    /// error [`predict`] reports for it). The elements before it were written, those after it
    /// were not.
    #[error("element {index}: {source}")]
    Element {
        /// Index of the failing element in the input slice.
        index: usize,
        /// What [`predict`] (or the interval's check) reported.
        source: AnalyticError,
    },
    /// An output slice whose length differs from the input's (nothing was written).
    #[error("output `{column}` holds {len} elements, the input {expected}")]
    Length {
        /// The output's name, as the method's parameter.
        column: &'static str,
        /// Its length.
        len: usize,
        /// The number of intervals.
        expected: usize,
    },
}

/// The shared part of many predictions: one tone, a gyro schedule starting at `gyro_start` whose
/// interval varies, an optional sensor schedule, a propagation mode, the long-run (unbounded)
/// window.
///
/// Element `i` of a batch over `intervals` is exactly (bit for bit, errors included)
/// ```text
/// predict(&tone, &Schedule::new(gyro_start, intervals[i])?, sensor, mode, Window::Unbounded)
/// ```
/// With [`Sinusoid::unit`] (time in vibration periods) the intervals are the rate cadences and
/// `gyro_start` is the phase of the gyro samples in cycles.
///
/// Without a sensor schedule the elements skip everything they share: the checks of the tone
/// and the start, the vibration phase of gyro sample 0 (the phase of every exact rate
/// resonance: sample 0 sits at `gyro_start` whatever the interval), the integer-resonance law and
/// its moments at that phase (they do not depend on `p`), and the mode dispatch. Each element
/// costs its interval's check, the classifier and the closed form (about half a [`predict`]
/// call; `benches/analytic.rs`, `docs/performance.md`). With a sensor schedule each element is a
/// plain [`predict`] call (the enumeration over the joint period dominates there).
///
/// `Batch` holds no references and is `Sync` for `T = f32, f64`: threads may run it on disjoint
/// parts of one sweep, and the results do not depend on the split.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Batch, Verdict, Window, predict};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // A 20 µrad, 2 Hz tone; gyro intervals from 1 ms to 1 s, the first sample at t = 0.01 s.
/// let tone = Sinusoid::new(20e-6_f64, 2.0, 0.0)?;
/// let intervals: Vec<f64> = (1..=1000).map(|k| 1e-3 * k as f64).collect();
/// let batch = Batch::new(&tone, 0.01, None, Propagation::Extrapolate)?;
/// let n = intervals.len();
/// let (mut std, mut mean, mut verdict) = (vec![0.0; n], vec![0.0; n], vec![Verdict::None; n]);
/// batch.predict_into(&intervals, &mut std, &mut mean, &mut verdict)?;
/// // Every element is `predict`'s number for that interval.
/// let gyro = Schedule::new(0.01, intervals[123])?;
/// let one = predict(&tone, &gyro, None, Propagation::Extrapolate, Window::Unbounded)?;
/// assert_eq!((std[123], mean[123]), (one.std, one.mean));
/// // 0.25 s is half a vibration period: an exact resonance (cadence 1/2).
/// assert_eq!(verdict[249], Verdict::Exact);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Batch<T> {
    tone: Sinusoid<T>,
    gyro_start: T,
    sensor: Option<Schedule<T>>,
    mode: Propagation,
    /// Vibration phase of gyro sample 0 (radians).
    rate_phase: T,
    /// Mean and std at every exact integer resonance (`q = 1`), in radians: the law
    /// `PhaseLaw::rate(p, 1, mode)` does not depend on `p` or the mode.
    integer: Moments<T>,
}

impl<T: Real> Batch<T> {
    /// The shared part of a batch: `tone`, the gyro's first sample at `gyro_start` seconds, an
    /// optional exact sensor on `sensor` (as [`predict`]'s), propagation by `mode`.
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] (wrapped) naming `start` for a non-finite `gyro_start`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::Batch;
    /// use pseudonoise::{Propagation, Sinusoid};
    /// let tone = Sinusoid::unit(0.0_f64)?;
    /// assert!(Batch::new(&tone, f64::NAN, None, Propagation::Interpolate).is_err());
    /// let batch = Batch::new(&tone, 0.25, None, Propagation::Interpolate)?;
    /// // Cadence 1 with samples at phase π/2: mean −sin(π/2) = −1, std 1/√2.
    /// let p = batch.predict(1.0)?;
    /// assert!((p.mean + 1.0).abs() < 1e-15 && (p.std - 0.5_f64.sqrt()).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn new(
        tone: &Sinusoid<T>,
        gyro_start: T,
        sensor: Option<&Schedule<T>>,
        mode: Propagation,
    ) -> Result<Self, AnalyticError> {
        // The check `Schedule::new` makes of the start (the interval is each element's).
        let gyro = Schedule::new(gyro_start, T::one())?;
        // `predict` takes the phase at `gyro.time(0)`, which is the start for every interval
        // (`start + 0·interval` with an exact zero error term).
        let rate_phase = tone.phase_at(gyro.time(0));
        let law = PhaseLaw::rate(1, 1, mode)?;
        // `predict` averages over the drift across the window, zero for an unbounded one.
        let m = law.averaged(rate_phase, rate_phase + T::zero())?;
        let a = tone.amplitude();
        Ok(Self {
            tone: *tone,
            gyro_start,
            sensor: sensor.copied(),
            mode,
            rate_phase,
            integer: Moments { mean: a * m.mean, std: a * m.std },
        })
    }

    /// The prediction for one gyro interval (seconds): [`predict`]'s.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] (wrapped) naming `interval`;
    /// those of [`predict`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Batch, Method, Window, predict};
    /// use pseudonoise::{Propagation, Schedule, Sinusoid};
    /// let tone = Sinusoid::new(1e-5_f64, 3.0, 0.2)?;
    /// let batch = Batch::new(&tone, 0.05, None, Propagation::Extrapolate)?;
    /// let p = batch.predict(0.1)?; // cadence 0.3
    /// let gyro = Schedule::new(0.05, 0.1)?;
    /// assert_eq!(p, predict(&tone, &gyro, None, Propagation::Extrapolate, Window::Unbounded)?);
    /// assert_eq!(p.method, Method::Incommensurate);
    /// assert!(batch.predict(0.0).is_err());
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn predict(&self, interval: T) -> Result<Prediction<T>, AnalyticError> {
        match self.sensor {
            Some(_) => self.general(interval),
            None => self.unsampled(interval, self.mode),
        }
    }

    /// Calls `f(i, prediction)` for every element `i` of `intervals` (gyro intervals in seconds),
    /// in order; stops at the first failing element.
    ///
    /// # Errors
    /// [`BatchError::Element`] naming the first element that fails (the calls before it were
    /// made).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Batch, Verdict};
    /// use pseudonoise::{Propagation, Sinusoid};
    /// // Cadences (unit tone: intervals in vibration periods) around the 3/2 resonance.
    /// let batch = Batch::new(&Sinusoid::unit(0.0_f64)?, 0.0, None, Propagation::Interpolate)?;
    /// let mut near = Vec::new();
    /// batch.predict_each(&[1.4, 1.499, 1.5, 1.5001, 1.6], |i, p| {
    ///     let r = p.rate_resonance.expect("a tone is classified");
    ///     if r.verdict() == Verdict::Near {
    ///         near.push((i, r.beat_period()));
    ///     }
    /// })?;
    /// // Beat periods c/(q·|c − p/q|): 1.499/0.002 and 1.5001/0.0002 vibration periods.
    /// assert_eq!(near.len(), 2);
    /// assert_eq!((near[0].0, near[1].0), (1, 3));
    /// assert!((near[0].1.unwrap() - 749.5).abs() < 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn predict_each<F>(&self, intervals: &[T], f: F) -> Result<(), BatchError>
    where
        F: FnMut(usize, Prediction<T>),
    {
        if self.sensor.is_some() {
            return self.run(intervals, f, |h| self.general(h));
        }
        // One loop per mode, each with its mode a constant.
        match self.mode {
            Propagation::Interpolate => {
                self.run(intervals, f, |h| self.unsampled(h, Propagation::Interpolate))
            }
            Propagation::Extrapolate => {
                self.run(intervals, f, |h| self.unsampled(h, Propagation::Extrapolate))
            }
            Propagation::CubicInterpolate => {
                self.run(intervals, f, |h| self.unsampled(h, Propagation::CubicInterpolate))
            }
            Propagation::QuadraticExtrapolate => {
                self.run(intervals, f, |h| self.unsampled(h, Propagation::QuadraticExtrapolate))
            }
        }
    }

    /// Writes the std, the mean and the rate-resonance verdict of every element of `intervals`
    /// into the slices of the same length (no allocation).
    ///
    /// # Errors
    /// [`BatchError::Length`] when a slice's length differs from `intervals`' (nothing is
    /// written); [`BatchError::Element`] as [`Batch::predict_each`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{Batch, BatchError, Verdict};
    /// use pseudonoise::{Propagation, Sinusoid};
    /// let batch = Batch::new(&Sinusoid::unit(0.0_f64)?, 0.0, None, Propagation::Interpolate)?;
    /// let cadences = [0.37, 1.0, 2.5];
    /// let (mut std, mut mean, mut verdict) = ([0.0; 3], [0.0; 3], [Verdict::None; 3]);
    /// batch.predict_into(&cadences, &mut std, &mut mean, &mut verdict)?;
    /// assert_eq!(verdict, [Verdict::None, Verdict::Exact, Verdict::Exact]);
    /// // Cadence 1 with the samples at phase 0: mean −sin 0 = 0, std 1/√2.
    /// assert!((std[1] - 0.5_f64.sqrt()).abs() < 1e-15 && mean[1] == 0.0);
    /// let short = batch.predict_into(&cadences, &mut std[..2], &mut mean, &mut verdict);
    /// assert_eq!(short, Err(BatchError::Length { column: "std", len: 2, expected: 3 }));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn predict_into(
        &self,
        intervals: &[T],
        std: &mut [T],
        mean: &mut [T],
        verdict: &mut [Verdict],
    ) -> Result<(), BatchError> {
        let expected = intervals.len();
        for (column, len) in [("std", std.len()), ("mean", mean.len()), ("verdict", verdict.len())] {
            if len != expected {
                return Err(BatchError::Length { column, len, expected });
            }
        }
        self.predict_each(intervals, |i, p| {
            std[i] = p.std;
            mean[i] = p.mean;
            verdict[i] = p.rate_resonance.map_or(Verdict::None, |r| r.verdict());
        })
    }

    #[inline(always)]
    fn run<F, P>(&self, intervals: &[T], mut f: F, one: P) -> Result<(), BatchError>
    where
        F: FnMut(usize, Prediction<T>),
        P: Fn(T) -> Result<Prediction<T>, AnalyticError>,
    {
        for (index, &h) in intervals.iter().enumerate() {
            match one(h) {
                Ok(p) => f(index, p),
                Err(source) => return Err(BatchError::Element { index, source }),
            }
        }
        Ok(())
    }

    /// [`predict`] itself (the path with a sensor schedule).
    fn general(&self, interval: T) -> Result<Prediction<T>, AnalyticError> {
        let gyro = Schedule::new(self.gyro_start, interval)?;
        predict(&self.tone, &gyro, self.sensor.as_ref(), self.mode, Window::Unbounded)
    }

    /// [`predict`] without a sensor schedule, reduced to what depends on the interval. The steps
    /// and their order are those of `predict_tone` and `predict_range` (`predict.rs`) for one
    /// tone, an ideal gyro, no sensor and an unbounded window.
    #[inline(always)]
    fn unsampled(&self, interval: T, mode: Propagation) -> Result<Prediction<T>, AnalyticError> {
        let h = error::positive("interval", interval)?;
        let a = self.tone.amplitude();
        let c = self.tone.cadence_unchecked(h);
        let rate: Resonance<T> = classify_unchecked(c, h, None);
        let (mean, std, method) = if rate.verdict() == Verdict::Exact {
            let r = rate.nearest();
            let m = if r.q == 1 {
                self.integer
            } else {
                let law = PhaseLaw::rate(r.p, r.q, mode)?;
                let m = law.averaged(self.rate_phase, self.rate_phase + T::zero())?;
                Moments { mean: a * m.mean, std: a * m.std }
            };
            (m.mean, m.std, Method::RateResonance)
        } else {
            // No delay: the lag α is exactly 0.
            (T::zero(), a * shifted_variance(c, mode, T::zero()).sqrt(), Method::Incommensurate)
        };
        // The ideal gyro's declared errors (all zero), added as `predict_range` adds them: the
        // bias difference `0 − 0` to the mean (which turns a −0 into +0) and the noise through
        // `hypot(std, 0) = |std|` (C99 Annex F, F.9.4.3).
        Ok(Prediction {
            mean: mean + (T::zero() - T::zero()),
            std: std.abs(),
            rate_resonance: Some(rate),
            sensor_resonance: None,
            method,
        })
    }
}
