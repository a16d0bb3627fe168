//! The dominant tone of unevenly sampled data: the generalised Lomb–Scargle periodogram (a
//! least-squares fit of an offset plus a sinusoid at every trial frequency) with a verdict on
//! aliasing.
//!
//! At a trial frequency `f` the model of each channel is `y(t) ≈ c + A sin(2πft + φ)`, fitted by
//! least squares with equal weights; the *power* is the fraction of the channel's variance
//! (about its mean) that the sinusoid explains, `1 − χ²_fit / χ²_mean ∈ [0, 1]`. The floating
//! offset `c` makes this the "generalised" periodogram (Zechmeister & Kürster 2009), which stays
//! correct when the samples do not cover whole cycles or the data have a non-zero mean (a gyro
//! bias, an orbital rate). Several channels sampled at the same instants (the three axes of a
//! gyro) are pooled: their explained variances are summed and divided by their summed
//! variances, so a tone seen on any combination of axes is one peak.
//!
//! [`fit`] evaluates one frequency (no allocation, `no_std`); [`dominant_tone`] (feature
//! `alloc`) scans a frequency band, refines the highest peak and says whether it is ambiguous
//! ([`Aliasing`]): on (nearly) uniform sampling a tone at `f` and one at `k·f_s ± f` (`f_s` the
//! mean sampling rate) fit the samples equally well, so the frequency is only known up to those
//! aliases; uneven sampling breaks the tie and can place a tone above the Nyquist frequency
//! `f_s / 2`. The derivation and the tolerances are in `docs/evaluate.md`.
//!
//! # Example
//! ```
//! use pseudonoise::periodogram::fit;
//! // 3 sin(2π·0.05 t + 0.4) + 1 sampled at uneven instants.
//! let times: Vec<f64> = (0..200).map(|k| k as f64 * 1.3 + 0.4 * (k as f64 * 0.7).sin()).collect();
//! let y: Vec<f64> = times.iter().map(|t| 3.0 * (core::f64::consts::TAU * 0.05 * t + 0.4).sin() + 1.0).collect();
//! let f = fit(&times, [y.as_slice()], 0.05)?;
//! // The model is exact at the true frequency: the fit recovers it to rounding.
//! assert!((f.channels[0].amplitude - 3.0).abs() < 1e-9 && (f.channels[0].phase - 0.4).abs() < 1e-9);
//! assert!((f.channels[0].offset - 1.0).abs() < 1e-9 && (f.power - 1.0).abs() < 1e-12);
//! # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
//! ```

use crate::real::{Real, compact};

/// What [`fit`] and [`dominant_tone`] refuse.
///
/// # Example
/// ```
/// use pseudonoise::periodogram::{PeriodogramError, fit};
/// let t = [0.0, 1.0, 1.0, 2.0];
/// let y = [0.0, 1.0, 0.0, 1.0];
/// assert_eq!(fit(&t, [y.as_slice()], 0.1), Err(PeriodogramError::NotIncreasing { index: 2 }));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PeriodogramError {
    /// Fewer than four samples: an offset and a sinusoid have three parameters.
    #[error("{count} samples: at least 4 are needed to fit an offset and a sinusoid")]
    TooFewSamples {
        /// Number of samples given.
        count: usize,
    },
    /// A channel does not have one value per time tag.
    #[error("channel {channel} has {values} values for {times} time tags")]
    LengthMismatch {
        /// Channel index.
        channel: usize,
        /// Number of values in it.
        values: usize,
        /// Number of time tags.
        times: usize,
    },
    /// A time tag or a value is NaN or infinite.
    #[error("sample {index} is not finite")]
    NonFinite {
        /// Sample index.
        index: usize,
    },
    /// Time tags must increase strictly.
    #[error("time tag {index} does not increase on the previous one")]
    NotIncreasing {
        /// Index of the offending time tag.
        index: usize,
    },
    /// Every channel is constant: there is no variance for a tone to explain.
    #[error("the data are constant: no tone to find")]
    Constant,
    /// A frequency or band edge that is negative, non-finite, or a band whose low edge is not
    /// below its high edge, or a frequency at which the samples do not determine a sinusoid (all
    /// of them at the same phase, e.g. a multiple of a uniform sampling rate).
    #[error("frequency {} Hz: {reason}", compact(.frequency_hz))]
    BadFrequency {
        /// The offending frequency, Hz.
        frequency_hz: f64,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The scan would cost more than [`MAX_WORK`] sample evaluations.
    #[error(
        "scanning {frequencies} frequencies over {samples} samples exceeds the budget of {} evaluations: narrow the band or lower the oversampling",
        compact(&(MAX_WORK as f64))
    )]
    TooMuchWork {
        /// Trial frequencies of the grid.
        frequencies: u64,
        /// Samples.
        samples: usize,
    },
}

/// The largest scan [`dominant_tone`] accepts, in (frequency, sample) evaluations: about a
/// minute of work in an optimised build.
///
/// # Example
/// ```
/// use pseudonoise::periodogram::{MAX_WORK, PeriodogramError, dominant_tone};
/// // 4 samples over 10⁶ s searched up to 10⁴ Hz: 10¹⁰ grid points, 4·10¹⁰ evaluations.
/// let (t, y) = ([0.0, 1.0, 2.0, 1e6], [0.0, 1.0, 0.0, 2.0]);
/// assert!(4e10 > MAX_WORK as f64);
/// assert!(matches!(dominant_tone(&t, [&y[..]], 0.0, 1e4, 1.0), Err(PeriodogramError::TooMuchWork { .. })));
/// ```
pub const MAX_WORK: u64 = 20_000_000_000;

/// Power ratio above which another peak or an alias counts as comparable to the highest one
/// ([`Aliasing::Ambiguous`]): at half the explained variance the two hypotheses differ by
/// far less than any realistic noise model could decide on its own.
///
/// # Example
/// ```
/// use pseudonoise::periodogram::{Aliasing, COMPARABLE, dominant_tone};
/// // Tones of amplitude 1 and 0.8 explain variances in the ratio 0.64 ≥ COMPARABLE.
/// let t: Vec<f64> = (0..600).map(|k| k as f64 + 0.3 * (k as f64 * 1.7).sin()).collect();
/// let tau = core::f64::consts::TAU;
/// let y: Vec<f64> = t.iter().map(|t| (tau * 0.1 * t).sin() + 0.8 * (tau * 0.27 * t).sin()).collect();
/// let d = dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0)?;
/// assert!(0.64 >= COMPARABLE && d.aliasing == Aliasing::Ambiguous);
/// assert!((d.rivals[0].frequency - 0.27).abs() < 1e-3);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
pub const COMPARABLE: f64 = 0.5;

/// The fit of one channel at one frequency: `y(t) ≈ offset + amplitude · sin(2πft + phase)`.
///
/// # Example
/// ```
/// use pseudonoise::periodogram::fit;
/// // 2 − 0.5 cos(2π·0.1 t) = 2 + 0.5 sin(2π·0.1 t − π/2), exactly the model.
/// let t: Vec<f64> = (0..40).map(|k| 0.7 * k as f64).collect();
/// let y: Vec<f64> = t.iter().map(|t| 2.0 - 0.5 * (core::f64::consts::TAU * 0.1 * t).cos()).collect();
/// let c = fit(&t, [y.as_slice()], 0.1)?.channels[0];
/// assert!((c.amplitude - 0.5).abs() < 1e-12 && (c.phase + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert!((c.offset - 2.0).abs() < 1e-12 && (c.power - 1.0).abs() < 1e-12);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelFit<T> {
    /// Amplitude (≥ 0), the channel's unit.
    pub amplitude: T,
    /// Phase at `t = 0`, rad, in `(−π, π]`.
    pub phase: T,
    /// Offset, the channel's unit.
    pub offset: T,
    /// Fraction of this channel's variance the sinusoid explains, in `[0, 1]`.
    pub power: T,
    /// The channel's variance about its mean (`1/n`), the channel's unit squared.
    pub variance: T,
}

/// The fit of `N` channels at one frequency ([`fit`]).
///
/// # Example
/// ```
/// use pseudonoise::periodogram::fit;
/// // A tone on one channel, pure offset on the other: the pooled power is the tone's share of
/// // the summed variance, all of it.
/// let t: Vec<f64> = (0..30).map(f64::from).collect();
/// let x: Vec<f64> = t.iter().map(|t| (core::f64::consts::TAU * 0.2 * t).sin()).collect();
/// let z = vec![1.0; 30];
/// let f = fit(&t, [x.as_slice(), z.as_slice()], 0.2)?;
/// assert!((f.power - 1.0).abs() < 1e-12 && f.channels[1].variance == 0.0);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit<T, const N: usize> {
    /// The trial frequency, Hz.
    pub frequency: T,
    /// Pooled power: explained variance summed over the channels over their summed variance.
    pub power: T,
    /// Per channel.
    pub channels: [ChannelFit<T>; N],
}

/// Checks the samples: at least 4, one value per time tag, finite, strictly increasing times,
/// not all constant.
fn check<T: Real, const N: usize>(times: &[T], channels: &[&[T]; N]) -> Result<(), PeriodogramError> {
    if times.len() < 4 {
        return Err(PeriodogramError::TooFewSamples { count: times.len() });
    }
    for (channel, c) in channels.iter().enumerate() {
        if c.len() != times.len() {
            return Err(PeriodogramError::LengthMismatch { channel, values: c.len(), times: times.len() });
        }
    }
    for (index, t) in times.iter().enumerate() {
        if !t.finite() || channels.iter().any(|c| !c[index].finite()) {
            return Err(PeriodogramError::NonFinite { index });
        }
        if index > 0 && *t <= times[index - 1] {
            return Err(PeriodogramError::NotIncreasing { index });
        }
    }
    if channels.iter().all(|c| c.iter().all(|v| *v == c[0])) {
        return Err(PeriodogramError::Constant);
    }
    Ok(())
}

/// The sums of the least-squares problem at one frequency, times relative to `t0`.
struct Sums<T, const N: usize> {
    c: T,
    s: T,
    cc: T,
    ss: T,
    cs: T,
    y: [T; N],
    yy: [T; N],
    yc: [T; N],
    ys: [T; N],
}

impl<T: Real, const N: usize> Sums<T, N> {
    fn new() -> Self {
        let z = T::zero();
        Self { c: z, s: z, cc: z, ss: z, cs: z, y: [z; N], yy: [z; N], yc: [z; N], ys: [z; N] }
    }
    #[inline]
    fn add(&mut self, cos: T, sin: T, values: [T; N]) {
        self.add_trig(cos, sin, &values);
        for (i, v) in values.into_iter().enumerate() {
            self.y[i] += v;
            self.yy[i] += v * v;
        }
    }
    /// The frequency-dependent sums only (the scan adds the moments `y`, `yy` once).
    #[inline]
    fn add_trig(&mut self, cos: T, sin: T, values: &[T; N]) {
        self.c += cos;
        self.s += sin;
        self.cc += cos * cos;
        self.ss += sin * sin;
        self.cs += cos * sin;
        for (i, v) in values.iter().enumerate() {
            self.yc[i] += *v * cos;
            self.ys[i] += *v * sin;
        }
    }

    /// The fit from the sums (`n` samples; values already centred on their means `mean`, so
    /// that the sums of squares do not cancel), phases at `t0` converted to `t = 0` by the
    /// phase `2πf·t0` (`shift`).
    fn solve(&self, n: usize, frequency: T, shift: T, mean: &[T; N]) -> Result<Fit<T, N>, PeriodogramError> {
        let w = T::one() / T::of(n as f64);
        let (c, s) = (self.c * w, self.s * w);
        let cc = self.cc * w - c * c;
        let ss = self.ss * w - s * s;
        let cs = self.cs * w - c * s;
        let d = cc * ss - cs * cs;
        // The design is singular when every sample sits at the same phase (cos and sin then
        // constant): its determinant is then rounding only.
        if d.partial_cmp(&(T::of(1e-12) * (cc + ss) * (cc + ss))) != Some(core::cmp::Ordering::Greater) {
            return Err(PeriodogramError::BadFrequency {
                frequency_hz: frequency.as_f64(),
                reason: "the samples do not determine a sinusoid there (all at one phase)",
            });
        }
        let zero = ChannelFit {
            amplitude: T::zero(),
            phase: T::zero(),
            offset: T::zero(),
            power: T::zero(),
            variance: T::zero(),
        };
        let mut channels = [zero; N];
        let (mut explained, mut total) = (T::zero(), T::zero());
        for i in 0..N {
            let y = self.y[i] * w;
            let yy = self.yy[i] * w - y * y;
            let yc = self.yc[i] * w - y * c;
            let ys = self.ys[i] * w - y * s;
            // y − ȳ ≈ a (cos − C) + b (sin − S): normal equations [[CC, CS], [CS, SS]] (a, b) = (YC, YS).
            let a = (yc * ss - ys * cs) / d;
            let b = (ys * cc - yc * cs) / d;
            let fitted = a * yc + b * ys;
            let power = if yy > T::zero() { (fitted / yy).max(T::zero()).min(T::one()) } else { T::zero() };
            explained += power * yy;
            total += yy;
            // a cos x + b sin x = A sin(x + φ) with A sin φ = a, A cos φ = b.
            let phase = a.atan2(b) - shift;
            let phase = phase - (phase / T::two_pi()).round() * T::two_pi();
            channels[i] = ChannelFit {
                amplitude: a.hypot(b),
                phase,
                offset: mean[i] + y - a * c - b * s,
                power,
                variance: yy.max(T::zero()),
            };
        }
        let power = if total > T::zero() { explained / total } else { T::zero() };
        Ok(Fit { frequency, power, channels })
    }
}

fn means<T: Real, const N: usize>(channels: &[&[T]; N]) -> [T; N] {
    let mut m = [T::zero(); N];
    for (i, c) in channels.iter().enumerate() {
        m[i] = c.iter().fold(T::zero(), |acc, v| acc + *v) / T::of(c.len() as f64);
    }
    m
}

/// `(cos, sin)` of `2π · x` for `x` in cycles, reduced to `[−½, ½]` first.
#[inline]
fn cos_sin_cycles<T: Real>(x: T) -> (T, T) {
    let r = x - x.round();
    let (s, c) = (r * T::two_pi()).sin_cos();
    (c, s)
}

/// Fits `offset + A sin(2πft + φ)` at `frequency` (Hz, ≥ 0) to each of the channels sampled
/// at `times` (seconds, strictly increasing; every channel one value per time tag).
///
/// # Errors
/// [`PeriodogramError::TooFewSamples`], [`PeriodogramError::LengthMismatch`],
/// [`PeriodogramError::NonFinite`], [`PeriodogramError::NotIncreasing`],
/// [`PeriodogramError::Constant`]; [`PeriodogramError::BadFrequency`] for a negative or
/// non-finite frequency or one at which all samples share a phase (`f = 0` included).
///
/// # Example
/// ```
/// use pseudonoise::periodogram::fit;
/// // Two channels of one tone, the second inverted and halved (an axis tilted from the first).
/// let t: Vec<f64> = (0..50).map(|k| 0.3 * k as f64).collect();
/// let x: Vec<f64> = t.iter().map(|t| (core::f64::consts::TAU * 0.2 * t).sin()).collect();
/// let y: Vec<f64> = x.iter().map(|v| -0.5 * v).collect();
/// let f = fit(&t, [x.as_slice(), y.as_slice()], 0.2)?;
/// assert!((f.channels[1].amplitude - 0.5).abs() < 1e-12);
/// // Opposite signs: phases π apart.
/// let d = (f.channels[1].phase - f.channels[0].phase).abs();
/// assert!((d - core::f64::consts::PI).abs() < 1e-9);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
pub fn fit<T: Real, const N: usize>(
    times: &[T],
    channels: [&[T]; N],
    frequency: T,
) -> Result<Fit<T, N>, PeriodogramError> {
    check(times, &channels)?;
    if !frequency.finite() || frequency < T::zero() {
        return Err(PeriodogramError::BadFrequency {
            frequency_hz: frequency.as_f64(),
            reason: "must be finite and non-negative",
        });
    }
    let mean = means(&channels);
    fit_checked(times, &channels, &mean, frequency)
}

fn fit_checked<T: Real, const N: usize>(
    times: &[T],
    channels: &[&[T]; N],
    mean: &[T; N],
    frequency: T,
) -> Result<Fit<T, N>, PeriodogramError> {
    let t0 = times[0];
    let mut sums = Sums::new();
    for (k, t) in times.iter().enumerate() {
        let (c, s) = cos_sin_cycles(frequency * (*t - t0));
        let mut v = [T::zero(); N];
        for i in 0..N {
            v[i] = channels[i][k] - mean[i];
        }
        sums.add(c, s, v);
    }
    let cycles = frequency * t0;
    let shift = (cycles - cycles.floor()) * T::two_pi();
    sums.solve(times.len(), frequency, shift, mean)
}

/// How far the frequency of a [`Detection`] can be trusted.
///
/// # Example
/// ```
/// use pseudonoise::periodogram::{Aliasing, dominant_tone};
/// // 0.3 Hz sampled at 1 Hz: alone below Nyquist, but 0.7 Hz fits equally in a wider band.
/// let t: Vec<f64> = (0..300).map(f64::from).collect();
/// let y: Vec<f64> = t.iter().map(|t| (core::f64::consts::TAU * 0.3 * t).sin()).collect();
/// assert_eq!(dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0)?.aliasing, Aliasing::None);
/// assert_eq!(dominant_tone(&t, [y.as_slice()], 0.0, 0.9, 5.0)?.aliasing, Aliasing::Ambiguous);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aliasing {
    /// The highest peak stands alone in the band and lies below the Nyquist frequency of the
    /// mean sampling rate.
    None,
    /// The highest peak stands alone but lies above the Nyquist frequency: the uneven sampling
    /// resolved it, which depends on how uneven the sampling is (check with a longer record).
    AboveNyquist,
    /// Another peak or an alias `k·f_s ± f` inside the band has at least [`COMPARABLE`] of the
    /// highest power ([`Detection::rivals`]): the data do not tell these frequencies apart.
    Ambiguous,
}

/// The dominant tone found by [`dominant_tone`].
///
/// # Example
/// ```
/// use pseudonoise::periodogram::dominant_tone;
/// // 200 samples every 0.5 s: f_s = 2 Hz, Nyquist 1 Hz, resolution 1/99.5 Hz.
/// let t: Vec<f64> = (0..200).map(|k| 0.5 * k as f64).collect();
/// let y: Vec<f64> = t.iter().map(|t| (core::f64::consts::TAU * 0.4 * t).sin()).collect();
/// let d = dominant_tone(&t, [y.as_slice()], 0.0, 1.0, 5.0)?;
/// assert!((d.sampling_rate - 2.0).abs() < 1e-12 && (d.nyquist() - 1.0).abs() < 1e-12);
/// assert!((d.resolution - 1.0 / 99.5).abs() < 1e-15 && (d.best.frequency - 0.4).abs() < 1e-9);
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, PartialEq)]
pub struct Detection<T, const N: usize> {
    /// The fit at the refined highest peak.
    pub best: Fit<T, N>,
    /// Mean sampling rate `f_s = (n − 1) / (t_last − t_first)`, Hz.
    pub sampling_rate: T,
    /// The frequency resolution `1 / (t_last − t_first)`, Hz.
    pub resolution: T,
    /// Peaks and aliases inside the band with power ≥ [`COMPARABLE`] of the best one, more than
    /// two resolution widths from it, highest first.
    pub rivals: alloc::vec::Vec<Fit<T, N>>,
    /// The verdict.
    pub aliasing: Aliasing,
}

#[cfg(feature = "alloc")]
impl<T: Real, const N: usize> Detection<T, N> {
    /// The Nyquist frequency of the mean sampling rate, `f_s / 2`, Hz.
    pub fn nyquist(&self) -> T {
        self.sampling_rate * T::of(0.5)
    }
}

/// Scans `[low, high]` Hz on a grid of `oversampling` points per resolution width
/// `1/(t_last − t_first)` for the frequency whose sinusoid explains most of the pooled
/// variance, refines it by golden-section search within one grid step either side, and
/// compares the other local maxima of the grid and the aliases `k·f_s ± f` (`f_s` the mean
/// sampling rate) inside the band with it ([`Aliasing`]).
///
/// The refinement locates the peak of the least-squares fit; with white noise of variance `σ²`
/// per sample on a tone of amplitude `A`, the frequency error is of order
/// `√6 σ / (π A T √n)` (`T` the record length), the amplitude error `σ √(2/n)`
/// (docs/evaluate.md).
///
/// # Errors
/// Those of [`fit`]; [`PeriodogramError::BadFrequency`] for a negative, non-finite or empty
/// band (`low ≥ high`) or an `oversampling` below 1; [`PeriodogramError::TooMuchWork`].
///
/// # Example
/// ```
/// use pseudonoise::periodogram::{Aliasing, dominant_tone};
/// // 0.9 sin(2π·0.137 t) + 0.2 sin(2π·0.31 t), one sample per second for 400 s.
/// let t: Vec<f64> = (0..400).map(f64::from).collect();
/// let tau = core::f64::consts::TAU;
/// let y: Vec<f64> = t.iter().map(|t| 0.9 * (tau * 0.137 * t).sin() + 0.2 * (tau * 0.31 * t).sin()).collect();
/// let d = dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0)?;
/// // The weaker tone leaks a little into the fit: a few 1e-5 of the resolution 1/400 Hz here.
/// assert!((d.best.frequency - 0.137).abs() < 1e-5 && (d.best.channels[0].amplitude - 0.9).abs() < 1e-2);
/// assert_eq!(d.aliasing, Aliasing::None);
/// // Searched beyond the Nyquist frequency (0.5 Hz), uniform samples cannot tell 0.137 Hz from 0.863 Hz.
/// let wide = dominant_tone(&t, [y.as_slice()], 0.0, 0.95, 5.0)?;
/// assert_eq!(wide.aliasing, Aliasing::Ambiguous);
/// assert!(wide.rivals.iter().chain([&wide.best]).any(|f| (f.frequency - 0.863).abs() < 1e-3));
/// # Ok::<(), pseudonoise::periodogram::PeriodogramError>(())
/// ```
#[cfg(feature = "alloc")]
pub fn dominant_tone<T: Real, const N: usize>(
    times: &[T],
    channels: [&[T]; N],
    low: T,
    high: T,
    oversampling: T,
) -> Result<Detection<T, N>, PeriodogramError> {
    use alloc::vec::Vec;
    check(times, &channels)?;
    let bad = |f: T, reason| PeriodogramError::BadFrequency { frequency_hz: f.as_f64(), reason };
    if !low.finite() || low < T::zero() {
        return Err(bad(low, "the band's low edge must be finite and non-negative"));
    }
    if !high.finite() || high <= low {
        return Err(bad(high, "the band's high edge must be finite and above its low edge"));
    }
    if !oversampling.finite() || oversampling < T::one() {
        return Err(bad(oversampling, "the oversampling must be finite and at least 1"));
    }
    let n = times.len();
    let span = times[n - 1] - times[0];
    let resolution = T::one() / span;
    let step = resolution / oversampling;
    // The grid starts one step above a zero low edge: f = 0 is the offset, not a tone.
    let first = if low > T::zero() { low } else { step };
    let count = ((high - first) / step).floor().as_f64() + 1.0;
    if count.is_nan() || count < 1.0 {
        return Err(bad(high, "the band is narrower than one grid step"));
    }
    let work = count * n as f64;
    if work > MAX_WORK as f64 {
        return Err(PeriodogramError::TooMuchWork { frequencies: count as u64, samples: n });
    }
    let count = count as usize;
    let mean = means(&channels);
    let t0 = times[0];
    let centred: Vec<[T; N]> = (0..n)
        .map(|k| {
            let mut v = [T::zero(); N];
            for i in 0..N {
                v[i] = channels[i][k] - mean[i];
            }
            v
        })
        .collect();
    // Per sample the phase at the current grid frequency and its advance per grid step, as
    // (cos, sin) pairs rotated by complex multiplication: 4 multiplications per sample and
    // step instead of a phase reduction and a sine. Re-anchored exactly every REANCHOR steps,
    // which keeps the accumulated rounding near 1e-13 in f64.
    const REANCHOR: usize = 256;
    let advance: Vec<(T, T)> = times.iter().map(|t| cos_sin_cycles(step * (*t - t0))).collect();
    // The channels' moments do not depend on the frequency: summed once.
    let mut moments = Sums::new();
    for v in &centred {
        moments.add(T::one(), T::zero(), *v);
    }
    let mut phase: Vec<(T, T)> = Vec::with_capacity(n);
    let mut power: Vec<T> = Vec::with_capacity(count);
    for j in 0..count {
        let f = first + step * T::of(j as f64);
        if j % REANCHOR == 0 {
            phase.clear();
            phase.extend(times.iter().map(|t| cos_sin_cycles(f * (*t - t0))));
        }
        let mut sums = Sums::new();
        sums.y = moments.y;
        sums.yy = moments.yy;
        for (k, (c, s)) in phase.iter_mut().enumerate() {
            sums.add_trig(*c, *s, &centred[k]);
            let (ac, as_) = advance[k];
            let (nc, ns) = (*c * ac - *s * as_, *s * ac + *c * as_);
            *c = nc;
            *s = ns;
        }
        // A singular design (all samples in phase) explains nothing.
        power.push(sums.solve(n, f, T::zero(), &[T::zero(); N]).map(|fit| fit.power).unwrap_or(T::zero()));
    }
    let at = |j: usize| first + step * T::of(j as f64);
    let best_j = (0..count).fold(0, |b, j| if power[j] > power[b] { j } else { b });
    let best = refine(times, &channels, &mean, at(best_j), step, low, high)?;
    let sampling_rate = T::of((n - 1) as f64) / span;
    // Rivals: the grid's other local maxima, and the aliases of the best frequency.
    let separated = |f: T| (f - best.frequency).abs() > T::of(2.0) * resolution;
    let threshold = best.power * T::of(COMPARABLE);
    let mut rivals: Vec<Fit<T, N>> = Vec::new();
    for j in 0..count {
        let left = j == 0 || power[j] >= power[j - 1];
        let right = j + 1 == count || power[j] > power[j + 1];
        if left && right && power[j] >= threshold && separated(at(j)) {
            let r = refine(times, &channels, &mean, at(j), step, low, high)?;
            if r.power >= threshold && separated(r.frequency) {
                rivals.push(r);
            }
        }
    }
    let mut k = 1.0;
    while T::of(k) * sampling_rate - best.frequency <= high {
        for f in [T::of(k) * sampling_rate - best.frequency, T::of(k) * sampling_rate + best.frequency] {
            let known = rivals.iter().any(|r| (r.frequency - f).abs() <= T::of(2.0) * resolution);
            if f >= low
                && f <= high
                && separated(f)
                && !known
                && let Ok(r) = fit_checked(times, &channels, &mean, f)
                && r.power >= threshold
            {
                rivals.push(r);
            }
        }
        k += 1.0;
    }
    rivals.sort_by(|a, b| b.power.partial_cmp(&a.power).unwrap_or(core::cmp::Ordering::Equal));
    let aliasing = if !rivals.is_empty() {
        Aliasing::Ambiguous
    } else if best.frequency > sampling_rate * T::of(0.5) {
        Aliasing::AboveNyquist
    } else {
        Aliasing::None
    };
    Ok(Detection { best, sampling_rate, resolution, rivals, aliasing })
}

/// Golden-section search for the maximum of the pooled power within one grid step of `f`,
/// kept inside the band.
#[cfg(feature = "alloc")]
fn refine<T: Real, const N: usize>(
    times: &[T],
    channels: &[&[T]; N],
    mean: &[T; N],
    f: T,
    step: T,
    low: T,
    high: T,
) -> Result<Fit<T, N>, PeriodogramError> {
    let power = |x: T| fit_checked(times, channels, mean, x).map(|r| r.power).unwrap_or(T::zero());
    let floor = if low > T::zero() { low } else { step * T::of(0.5) };
    let (mut a, mut b) = ((f - step).max(floor), (f + step).min(high));
    let g = T::of(0.618_033_988_749_894_9);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let (mut p1, mut p2) = (power(x1), power(x2));
    // 60 steps shrink the bracket by 0.618⁶⁰ ≈ 3e-13 of a grid step.
    for _ in 0..60 {
        if p1 >= p2 {
            b = x2;
            x2 = x1;
            p2 = p1;
            x1 = b - g * (b - a);
            p1 = power(x1);
        } else {
            a = x1;
            x1 = x2;
            p1 = p2;
            x2 = a + g * (b - a);
            p2 = power(x2);
        }
    }
    let x = (a + b) * T::of(0.5);
    let best = fit_checked(times, channels, mean, x)?;
    // Keep the grid point if the search could not improve on it (a peak at the band's edge).
    let grid = fit_checked(times, channels, mean, f)?;
    Ok(if grid.power > best.power { grid } else { best })
}
