//! The user-facing prediction: "what noise will this vibration cause with this gyro rate, and is
//! my setup near a resonance?"

use super::closed_form::{h_full, reduced_angle, shifted_variance, trig};
use super::error::AnalyticError;
use super::law::{Moments, PhaseLaw};
use super::resonance::{
    Resonance, Verdict, Window, classify_unchecked, joint_measurements, rational, worst_tone,
};
use crate::error;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::residual::{Span, residuals};
use crate::sensor::{AttitudeSensor, Declared, DisplacementSensor, Gyro, RateSensor, Schedule};
use crate::stats::Summary;
use crate::time::{Time, wrap_unit};
use crate::vibration::{Sinusoid, Vibration};

/// Largest number of measurements the exact enumeration over a joint period simulates (2²⁰);
/// longer joint periods are treated as incommensurate.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{ENUMERATION_MAX, Method, Window, predict};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// assert_eq!(ENUMERATION_MAX, 1 << 20);
/// // Gyro at c = 1/2 and sensor at c = 731/10000: the joint period is lcm(1, 731) = 731 vibration
/// // periods, 731 · 10000/731 = 10⁴ measurements, few enough to enumerate.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Schedule::new(0.0, 0.5)?; // samples at phases 0 and π: the rates vanish
/// let sensor = Schedule::new(0.0, 0.0731)?;
/// let p = predict(&v, &gyro, Some(&sensor), Propagation::Interpolate, Window::Unbounded)?;
/// assert_eq!(p.method, Method::Enumeration { count: 10_000 });
/// // p = sin φ_m at 10⁴ equally spaced phases: population std exactly 1/√2 (to rounding).
/// assert!((p.std - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const ENUMERATION_MAX: u64 = 1 << 20;

/// Largest denominator tried when recognising a cadence as a rational for the enumeration.
const MAX_DENOMINATOR: u64 = 1 << 20;

/// How a [`Prediction`] was obtained.
///
/// Every variant but [`Method::Simulation`] is the ideal-sensor computation it names with the
/// declared sensor errors added in closed form: delays inside it (a phase shift), biases, drifts
/// and white noise on top ([`predict_sensors`]). `Simulation` is the time-domain engine run with
/// the sensors themselves, used where no closed form covers what they declare.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Method, Window, predict};
/// use pseudonoise::{MultiTone, Propagation, Schedule, Sinusoid};
/// let (v, mode, w) = (Sinusoid::unit(0.0_f64)?, Propagation::Interpolate, Window::Unbounded);
/// let gyro = Schedule::new(0.0, 0.3)?;
/// assert_eq!(predict(&v, &gyro, None, mode, w)?.method, Method::Incommensurate);
/// let half = Schedule::new(0.0, 0.5)?; // c = 1/2 exactly
/// assert_eq!(predict(&v, &half, None, mode, w)?.method, Method::RateResonance);
/// let two = MultiTone::new(vec![v, Sinusoid::new(0.2, 3.7, 0.0)?])?;
/// assert_eq!(predict(&two, &gyro, None, mode, w)?.method, Method::MultiTone { tones: 2 });
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Method {
    /// The incommensurate closed form ([`super::incommensurate_std`];
    /// [`super::delayed_incommensurate_std`] with time-tag delays).
    Incommensurate,
    /// The rate resonance's phase law ([`PhaseLaw::rate`]), at the phase of the gyro samples or
    /// averaged over its drift across a finite span.
    RateResonance,
    /// The sensor resonance's phase law ([`PhaseLaw::sensor`]).
    SensorResonance,
    /// Sensor and gyro locked to each other (sensor/rate cadence ratio a small rational `P/Q`)
    /// while incommensurate with the vibration: the position `u` of the measurements between gyro
    /// samples takes only `Q` values, averaged exactly.
    GyroSensorLock {
        /// Number of distinct positions `u`.
        positions: u64,
    },
    /// Exact enumeration by the time-domain engine over one joint period of vibration, gyro and
    /// sensor (both cadences rational), or over the span itself when finite.
    Enumeration {
        /// Number of measurements evaluated.
        count: u64,
    },
    /// Time-domain simulation with the sensors themselves over the span: the vibration has no
    /// tones, a sensor declares a quantum (no closed form), or a sensor declares nothing about
    /// its errors ([`Sampled::declared`](crate::Sampled::declared) is `None`).
    Simulation {
        /// Number of measurements evaluated.
        count: u64,
    },
    /// A sum of the predictions of several tones (variances add for incommensurate tones).
    MultiTone {
        /// Number of tones.
        tones: usize,
    },
}

/// Predicted pseudonoise statistics (radians, since they carry the vibration amplitude) and the
/// resonance classification of both cadences.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Method, Verdict, Window, predict};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// use std::f64::consts::FRAC_1_SQRT_2;
/// // Gyro interval equal to the vibration period, every sample at phase π/6 (t = 1/12 + k):
/// // the computed rate is zero, so the pseudonoise has mean −A sin(π/6) and std A/√2.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Schedule::new(1.0 / 12.0, 1.0)?;
/// let p = predict(&v, &gyro, None, Propagation::Interpolate, Window::Unbounded)?;
/// assert!((p.mean + 0.5).abs() < 1e-12);
/// assert!((p.std - FRAC_1_SQRT_2).abs() < 1e-12);
/// assert_eq!(p.method, Method::RateResonance);
/// assert_eq!(p.rate_resonance.map(|r| r.verdict()), Some(Verdict::Exact));
/// assert!(p.sensor_resonance.is_none()); // no sensor schedule given
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Prediction<T> {
    /// Mean pseudonoise (a systematic offset; 0 away from resonances).
    pub mean: T,
    /// Standard deviation about the mean.
    pub std: T,
    /// Classification of the rate cadence (the tone most affected for several tones); `None` when
    /// the vibration has no tones.
    pub rate_resonance: Option<Resonance<T>>,
    /// Classification of the sensor cadence; `None` without a sensor schedule or tones.
    pub sensor_resonance: Option<Resonance<T>>,
    /// How the numbers were obtained.
    pub method: Method,
}

/// Predicts the pseudonoise of a vibration sampled by the gyro `gyro` and an exact sensor on the
/// schedule `sensor`, propagated by `mode`, over `window`.
///
/// `gyro` is any [`RateSensor`]: a bare [`Schedule`] is the paper's ideal gyro, a [`Gyro`] with
/// a delay, angle noise or a rate bias has them accounted for ([`predict_sensors`] explains how).
/// `sensor = None` means measurements at uniformly distributed phases (a sensor incommensurate
/// with the vibration, of unknown schedule); `Some(schedule)` an exact sensor on that schedule.
/// For a sensor with errors of its own call [`predict_sensors`] (a sensor with a schedule) or
/// [`predict_unsampled`] (declared errors, uniformly distributed phases).
///
/// - Tones are recognised through [`Vibration::tones`]; each is predicted in closed form and
///   their means and variances added (exact for tones incommensurate with one another).
/// - With a sensor whose cadence and the rate cadence are both rationals with denominators up to
///   2²⁰ (recognised to within 8 ulps) and a joint period of at most [`ENUMERATION_MAX`]
///   measurements, the statistics are enumerated exactly with the time-domain engine (for
///   [`Window::Unbounded`]: over one joint period, population std; for a span: over the span's
///   measurements, std with `n − 1`).
/// - Otherwise: an [`Verdict::Exact`] rate resonance uses [`PhaseLaw::rate`] at the phase of the
///   gyro sample at or before the window start; else an exact sensor resonance uses
///   [`PhaseLaw::sensor`]; for a finite span a [`Verdict::Near`] resonance (rate first) uses its
///   law averaged over the phase drift across the span (so does an exact one over a finite span:
///   its drift, at most [`EXACT_DRIFT`](super::EXACT_DRIFT) of a cycle, is averaged too);
///   everything else the incommensurate closed form. The closed forms are long-run (asymptotic)
///   statistics: no `n − 1` correction.
///   A sensor whose cadence is a small rational multiple of the rate cadence (both
///   incommensurate with the vibration) is averaged over its few positions between gyro samples
///   ([`Method::GyroSensorLock`]); other rational relations are not detected.
/// - A vibration without tones is simulated over the span (needs a sensor and a finite span).
///
/// The schedules' bounds (`with_count`) are ignored by the closed forms and the enumeration: the
/// prediction is for unbounded data. Their start times set the phases.
///
/// # Errors
/// [`AnalyticError::NeedsSimulation`] for a vibration without tones and no sensor or an
/// unbounded window; [`AnalyticError::NonFiniteVibration`] when such a vibration's simulated
/// pseudonoise is NaN or infinite; [`AnalyticError::Model`] for a non-positive span, an empty
/// tone list ([`Error::NoTones`](crate::Error::NoTones)) or engine errors; the errors of
/// [`predict_sensors`] for a gyro with errors.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{predict, Verdict, Window};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // 20 µrad at 2 Hz, gyro at 10 Hz (c = 0.2): small-cadence regime.
/// let v = Sinusoid::new(20e-6_f64, 2.0, 0.0)?;
/// let gyro = Schedule::new(0.0, 0.1)?;
/// let p = predict(&v, &gyro, None, Propagation::Interpolate, Window::Unbounded)?;
/// assert!(p.mean.abs() < 1e-20 && (p.std / 20e-6 - 0.0985).abs() < 1e-3);
/// assert_eq!(p.rate_resonance.unwrap().verdict(), Verdict::None);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn predict<T, V, G>(
    vibration: &V,
    gyro: &G,
    sensor: Option<&Schedule<T>>,
    mode: Propagation,
    window: Window<T>,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
{
    match sensor {
        Some(s) => predict_sensors(vibration, gyro, s, mode, window),
        None => predict_unsampled(vibration, gyro, Declared::exact(), mode, window),
    }
}

/// Predicts the pseudonoise of a vibration measured by `sensor` and propagated from `gyro`'s
/// samples by `mode`, over `window` (starting at the sensor's start time), accounting for what
/// both sensors declare about their errors ([`Sampled::declared`](crate::Sampled::declared);
/// derivations in `docs/theory.md`, "Declared sensor errors").
///
/// - A time-tag delay `D_g` of the gyro and `D_s` of the sensor: the measurement carries the
///   vibration `τ = D_g − D_s` later than the instant the gyro samples are interpolated to, a
///   phase shift `ωτ` of the measured term, included in every closed form, in the resonance laws
///   (phases taken at the delayed instants) and in the enumeration (run with delayed sensors).
/// - Constant biases: the mean gains `b_s − b_g`.
/// - A rate bias (drift) `r = r_s − r_g`: the pseudonoise gains `r·t`, whose mean and population
///   variance over the window's measurement times are added (an unbounded window is refused with
///   [`AnalyticError::UnboundedDrift`]).
/// - White noise: the variance gains `σ_s² + σ_g²·E[(1−u)² + u²]` over the positions `u` of the
///   measurements between the gyro samples used (2/3 for uniformly distributed positions when
///   interpolating, 8/3 when extrapolating; the exact positions of a window of at most
///   [`ENUMERATION_MAX`] measurements or of a gyro–sensor lock).
/// - A quantum, or a sensor that declares nothing (`declared()` is `None`): no closed form; the
///   statistics are those of the time-domain engine run with `gyro` and `sensor` themselves over
///   the window ([`Method::Simulation`]; std with `n − 1`), which needs a finite window
///   ([`AnalyticError::NeedsSensorSimulation`] otherwise) and schedules that cover it.
///
/// A bare [`Schedule`] is an exact sensor, so `predict_sensors(&v, &gyro, &schedule, ..)` equals
/// `predict(&v, &gyro, Some(&schedule), ..)`.
///
/// # Errors
/// As [`predict`]; [`AnalyticError::UnboundedDrift`] for a rate bias over an unbounded window;
/// [`AnalyticError::NeedsSensorSimulation`] when a simulation is needed over an unbounded window;
/// engine errors of the simulation (e.g. a bounded schedule that does not cover the window).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Method, Window, delayed_incommensurate_std, predict_sensors};
/// use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid};
/// let v = Sinusoid::unit(0.0_f64)?; // time in vibration periods
/// let mode = Propagation::Interpolate;
/// // Gyro at c = 0.3√2 whose samples are 0.02 periods late; a sensor at c = 0.1√3 with a bias
/// // and white noise (both cadences incommensurate with the vibration and with each other).
/// let c = 0.3 * 2f64.sqrt();
/// let gyro = Gyro::ideal(Schedule::new(0.0, c)?).with_delay(0.02)?;
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.1 * 3f64.sqrt())?);
/// let sensor = sensor.with_bias(0.1)?.with_noise(0.05, 1)?;
/// let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded)?;
/// assert_eq!(p.method, Method::Incommensurate);
/// assert!((p.mean - 0.1).abs() < 1e-15); // the sensor bias
/// let ideal = delayed_incommensurate_std(c, 0.02, mode)?;
/// assert!((p.std - (ideal * ideal + 0.05_f64.powi(2)).sqrt()).abs() < 1e-12);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn predict_sensors<T, V, G, S>(
    vibration: &V,
    gyro: &G,
    sensor: &S,
    mode: Propagation,
    window: Window<T>,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
    S: AttitudeSensor<T> + ?Sized,
{
    let range = window_range(window, sensor.schedule().start())?;
    predict_range(vibration, gyro, Side::Sensor(sensor), mode, range)
}

/// Predicts the pseudonoise of a vibration measured at uniformly distributed phases (a sensor
/// incommensurate with the vibration, of unknown schedule) by a sensor with the declared errors
/// `sensor`, propagated from `gyro`'s samples by `mode`, over `window` (starting at the gyro's
/// start time). The effects are accounted for as in [`predict_sensors`], with uniformly
/// distributed positions `u` and, for a drift, measurement times uniform over the window.
///
/// # Errors
/// As [`predict_sensors`]; [`AnalyticError::NeedsSensorSimulation`] whenever a simulation would
/// be needed (a vibration without tones, a quantum, a gyro that declares nothing): there is no
/// sensor schedule to simulate with.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Window, incommensurate_std, predict_unsampled};
/// use pseudonoise::{Declared, Propagation, Schedule, Sinusoid};
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Schedule::new(0.0, 0.3)?;
/// let sensor = Declared::new(0.0, -0.2, 0.0, 0.1, None)?; // bias −0.2, white noise 0.1
/// let p = predict_unsampled(&v, &gyro, sensor, Propagation::Interpolate, Window::Unbounded)?;
/// let s: f64 = incommensurate_std(0.3, Propagation::Interpolate)?;
/// assert!((p.mean + 0.2).abs() < 1e-15);
/// assert!((p.std - (s * s + 0.01).sqrt()).abs() < 1e-12);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn predict_unsampled<T, V, G>(
    vibration: &V,
    gyro: &G,
    sensor: Declared<T>,
    mode: Propagation,
    window: Window<T>,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
{
    let range = window_range(window, gyro.schedule().start())?;
    predict_range(vibration, gyro, Side::<T, Schedule<T>>::Unsampled(sensor), mode, range)
}

/// The time range of `window` starting at `start`.
fn window_range<T: Real>(window: Window<T>, start: T) -> Result<Option<(T, T)>, AnalyticError> {
    Ok(match window {
        Window::Unbounded => None,
        Window::Duration(l) => {
            let l = error::positive("span", l)?;
            Some((start, start + l))
        }
    })
}

/// The measurement side of a prediction: a sensor, or declared errors at uniform phases.
enum Side<'a, T, S: ?Sized> {
    Sensor(&'a S),
    Unsampled(Declared<T>),
}

impl<T: Real, S: AttitudeSensor<T> + ?Sized> Side<'_, T, S> {
    fn schedule(&self) -> Option<&Schedule<T>> {
        match self {
            Side::Sensor(s) => Some(s.schedule()),
            Side::Unsampled(_) => None,
        }
    }
    fn declared(&self) -> Option<Declared<T>> {
        match self {
            Side::Sensor(s) => s.declared(),
            Side::Unsampled(d) => Some(*d),
        }
    }
}

/// The expected statistics of the measurements with time tags in `[start, end)` seconds: the
/// evolution of a near resonance in time windows (call it for successive windows).
///
/// As [`predict`] with a finite span (`gyro` any [`RateSensor`]), but the window may start anywhere: the resonant phase is
/// that of the gyro sample at or before `start` (or the sensor's first measurement at or after
/// it), and its drift across the window is averaged.
///
/// # Errors
/// As [`predict`], and [`crate::Error::InvertedSpan`] when `end ≤ start`.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Method, predict_window};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// use std::f64::consts::FRAC_1_SQRT_2;
/// // Gyro at c = 0.5001 (0.5001 s, unit vibration): near the half-integer resonance, the phase of
/// // the gyro samples modulo π drifts by 2π · 10⁻⁴ per sample, a beat period of 5000 samples.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Schedule::new(0.0, 0.5001)?;
/// let mode = Propagation::Interpolate;
/// // One-second windows (two samples; the drift across each, 1.3e-3 rad, is averaged and moves
/// // the std by less than 1e-6). At the start the samples sit at phase 0: rates vanish, std 1/√2.
/// let early = predict_window(&v, &gyro, None, mode, 0.0, 1.0)?;
/// assert!((early.std - FRAC_1_SQRT_2).abs() < 2e-6);
/// // Half a beat later (sample 2500, t = 1250.25 s) they sit at phase π/2: std √(5/6 − 8/π²).
/// let later = predict_window(&v, &gyro, None, mode, 1250.25, 1251.25)?;
/// let pi2 = std::f64::consts::PI.powi(2);
/// assert!((later.std - (5.0 / 6.0 - 8.0 / pi2).sqrt()).abs() < 2e-6);
/// assert_eq!(later.method, Method::RateResonance);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn predict_window<T, V, G>(
    vibration: &V,
    gyro: &G,
    sensor: Option<&Schedule<T>>,
    mode: Propagation,
    start: T,
    end: T,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
{
    let start = error::finite("start", start)?;
    let end = error::finite("end", end)?;
    if end <= start {
        return Err(crate::Error::InvertedSpan { start: start.as_f64(), end: end.as_f64() }.into());
    }
    let range = Some((start, end));
    match sensor {
        Some(s) => predict_range(vibration, gyro, Side::Sensor(s), mode, range),
        None => {
            predict_range(vibration, gyro, Side::<T, Schedule<T>>::Unsampled(Declared::exact()), mode, range)
        }
    }
}

fn predict_range<T, V, G, S>(
    vibration: &V,
    gyro: &G,
    side: Side<'_, T, S>,
    mode: Propagation,
    range: Option<(T, T)>,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
    S: AttitudeSensor<T> + ?Sized,
{
    // The fields of a `Declared` are public: check what a sensor declares as `Declared::new`
    // does (finite, delay and noise non-negative, quantum positive).
    let valid = |d: Option<Declared<T>>| -> Result<Option<Declared<T>>, AnalyticError> {
        Ok(match d {
            Some(d) => Some(Declared::new(d.delay, d.bias, d.rate_bias, d.noise, d.quantum)?),
            None => None,
        })
    };
    let (gd, sd) = (valid(gyro.declared())?, valid(side.declared())?);
    let reason = match (vibration.tones(), gd, sd) {
        (None, _, _) => Some("the vibration has no tones"),
        (_, None, _) => Some("the gyro declares nothing about its errors"),
        (_, _, None) => Some("the sensor declares nothing about its errors"),
        (_, Some(g), Some(s)) if g.quantum.is_some() || s.quantum.is_some() => {
            Some("quantization has no closed form")
        }
        _ => None,
    };
    let (Some(tones), Some(gd), Some(sd), None) = (vibration.tones(), gd, sd, reason) else {
        return simulate(vibration, gyro, &side, mode, range, reason.unwrap_or("no closed form"));
    };
    let gs = gyro.schedule();
    let ss = side.schedule();
    let drift = sd.rate_bias - gd.rate_bias;
    if drift != T::zero() && range.is_none() {
        return Err(AnalyticError::UnboundedDrift { rate: drift.as_f64() });
    }
    let delays = Delays { gyro: gd.delay, sensor: sd.delay };
    let mut p = predict_tones(tones, gs, ss, delays, mode, range)?;

    // Effects that do not depend on the vibration (docs/theory.md, "Declared sensor errors").
    p.mean += sd.bias - gd.bias;
    // Each independent contribution is added in quadrature through `hypot` (not by summing
    // squares, which overflow for a std beyond √MAX although the total is representable).
    p.std = p.std.hypot(sd.noise);
    if gd.noise != T::zero() {
        p.std = p.std.hypot(gd.noise * noise_weight(gs, ss, mode, range).sqrt());
    }
    if drift != T::zero()
        && let Some((start, end)) = range
    {
        let (mean_t, std_t) = time_moments(ss, start, end);
        p.mean += drift * mean_t;
        p.std = p.std.hypot(drift.abs() * std_t);
    }
    Ok(p)
}

/// Time-tag delays of the gyro and the sensor, seconds.
#[derive(Clone, Copy)]
struct Delays<T> {
    gyro: T,
    sensor: T,
}

impl<T: Real> Delays<T> {
    /// The phase lag `ω(D_g − D_s)` of the measured term for `tone`, reduced to `(−π, π]`.
    fn alpha(&self, tone: &Sinusoid<T>) -> T {
        let lag = self.gyro - self.sensor;
        let cycles = lag * tone.frequency();
        // A product beyond the float range is a whole number of cycles: the exact product of two
        // floats of p-bit significands that exceeds the range is a multiple of 2^(range − 2p) ≥ 2.
        if lag == T::zero() || !cycles.finite() { T::zero() } else { reduced_angle(cycles).0 }
    }
}

fn predict_tones<T: Real>(
    tones: &[Sinusoid<T>],
    gyro: &Schedule<T>,
    sensor: Option<&Schedule<T>>,
    delays: Delays<T>,
    mode: Propagation,
    range: Option<(T, T)>,
) -> Result<Prediction<T>, AnalyticError> {
    if let [tone] = tones {
        return predict_tone(tone, gyro, sensor, delays, mode, range);
    }
    let mut mean = T::zero();
    let mut std = T::zero();
    let mut worst: Option<(Verdict, T, Prediction<T>)> = None;
    for tone in tones {
        let p = predict_tone(tone, gyro, sensor, delays, mode, range)?;
        mean += p.mean;
        // √(Σ stdᵢ²) accumulated as a scaled hypotenuse, so that it overflows only when the
        // result does.
        std = std.hypot(p.std);
        let rank = core::cmp::max(
            p.rate_resonance.map_or(Verdict::None, |r| r.verdict()),
            p.sensor_resonance.map_or(Verdict::None, |r| r.verdict()),
        );
        let better = match &worst {
            None => true,
            Some((v, a, _)) => rank > *v || (rank == *v && tone.amplitude() > *a),
        };
        if better {
            worst = Some((rank, tone.amplitude(), p));
        }
    }
    // An empty tone list (the trait allows one) leaves no tone to predict.
    let Some((_, _, w)) = worst else {
        return Err(error::Error::NoTones.into());
    };
    Ok(Prediction {
        mean,
        std,
        rate_resonance: w.rate_resonance,
        sensor_resonance: w.sensor_resonance,
        method: Method::MultiTone { tones: tones.len() },
    })
}

/// An unbounded copy of `s` (same start, interval and tag resolution).
fn unbounded<T: Real>(s: &Schedule<T>) -> Result<Schedule<T>, AnalyticError> {
    let u = Schedule::new(s.start(), s.interval())?;
    Ok(match s.tag_resolution() {
        Some(q) => u.with_tag_resolution(q)?,
        None => u,
    })
}

/// Population mean and std of a summary (`n` in the denominator).
fn population<T: Real>(s: &Summary<T>) -> (T, T) {
    let n = T::of(s.count() as f64);
    let mean = s.mean().unwrap_or_else(T::zero);
    let var = s.variance().map_or(T::zero(), |v| v * (n - T::one()) / n);
    (mean, var.sqrt())
}

/// The first index of `s` whose tag is at or after `t`.
fn first_tag_at_or_after<T: Real>(s: &Schedule<T>, t: Time<T>) -> i64 {
    let j = s.last_tag_at_or_before(t);
    if s.tag(j) == t { j } else { j.saturating_add(1) }
}

/// Position `u` of a measurement tagged `t` between the two gyro samples `mode` uses, counted
/// from the older one (in `[0, 1]` interpolating, `[1, 2]` extrapolating).
pub(super) fn position<T: Real>(gyro: &Schedule<T>, mode: Propagation, t: Time<T>) -> T {
    let (k0, k1) = gyro.sample_indices(mode, t);
    let (t0, t1) = (gyro.tag(k0), gyro.tag(k1));
    let h = t1.since(t0);
    let u = t.since(t0) / h;
    if u.finite() { u } else { T::zero() }
}

/// `E[(1−u)² + u²]` over the positions of the measurements: the factor of the gyro angle noise
/// variance in the pseudonoise variance. Exact over the window's measurements when there are at
/// most [`ENUMERATION_MAX`] of them, over the `Q` positions of a gyro–sensor lock, otherwise for
/// uniformly distributed positions (2/3 interpolating, 8/3 extrapolating).
fn noise_weight<T: Real>(
    gyro: &Schedule<T>,
    sensor: Option<&Schedule<T>>,
    mode: Propagation,
    range: Option<(T, T)>,
) -> T {
    let w = |u: T| (T::one() - u) * (T::one() - u) + u * u;
    let uniform = T::of(match mode {
        Propagation::Interpolate => 2.0 / 3.0,
        Propagation::Extrapolate => 8.0 / 3.0,
    });
    let Some(ss) = sensor else { return uniform };
    if let Some((start, end)) = range {
        let (j0, j1) =
            (first_tag_at_or_after(ss, Time::new(start)), first_tag_at_or_after(ss, Time::new(end)));
        let n = j1.saturating_sub(j0);
        if n > 0 && (n as u64) <= ENUMERATION_MAX {
            let mut sum = T::zero();
            for j in j0..j1 {
                let u = position(gyro, mode, ss.tag(j));
                // Beyond the positions a mode uses (and their rounding), the gyro schedule cannot
                // place the measurement (its samples would need an index beyond i64): the
                // positions are unknown, as without a schedule.
                if !u.finite() || u.abs() > T::of(4.0) {
                    return uniform;
                }
                sum += w(u);
            }
            return sum / T::of(n as f64);
        }
    }
    match lock_positions(gyro, ss) {
        Some((u0, q)) => {
            let offset = match mode {
                Propagation::Interpolate => T::zero(),
                Propagation::Extrapolate => T::one(),
            };
            let mut sum = T::zero();
            for k in 0..q {
                sum += w(offset + wrap_unit(u0 + T::of(k as f64) / T::of(q as f64)));
            }
            sum / T::of(q as f64)
        }
        None => uniform,
    }
}

/// Mean and population standard deviation of the measurement times in `[start, end)`: of the
/// sensor's tags there (an arithmetic progression), or of a uniform distribution over the window
/// without a sensor schedule. The std, not the variance, so that neither `h²` nor `(end − start)²`
/// can overflow (or underflow) on the way.
fn time_moments<T: Real>(sensor: Option<&Schedule<T>>, start: T, end: T) -> (T, T) {
    let twelve = T::of(12.0);
    let continuous = ((start + end) * T::of(0.5), (end - start) / twelve.sqrt());
    let Some(ss) = sensor else { return continuous };
    let (j0, j1) = (first_tag_at_or_after(ss, Time::new(start)), first_tag_at_or_after(ss, Time::new(end)));
    // Beyond 2⁵³ measurements (an index past the i64 range saturates, which would put the mean
    // at the saturated index) the discrete moments are the continuous ones to rounding.
    if j1 <= j0 || j1.saturating_sub(j0) > 1 << 53 {
        return continuous;
    }
    let n = T::of(j1.saturating_sub(j0) as f64);
    let mean = (ss.time(j0).value() + ss.time(j1 - 1).value()) * T::of(0.5);
    let h = ss.interval();
    (mean, h * ((n * n - T::one()) / twelve).sqrt())
}

fn predict_tone<T: Real>(
    tone: &Sinusoid<T>,
    gyro: &Schedule<T>,
    sensor: Option<&Schedule<T>>,
    delays: Delays<T>,
    mode: Propagation,
    range: Option<(T, T)>,
) -> Result<Prediction<T>, AnalyticError> {
    let a = tone.amplitude();
    let alpha = delays.alpha(tone);
    let span = range.map(|(s, e)| e - s);
    let c = tone.cadence_unchecked(gyro.interval());
    let rate = classify_unchecked(c, gyro.interval(), span);
    let sensor_info = sensor.map(|s| {
        let sc = tone.cadence_unchecked(s.interval());
        (s, sc, classify_unchecked(sc, s.interval(), span))
    });
    let result = |mean: T, std: T, method| Prediction {
        mean,
        std,
        rate_resonance: Some(rate),
        sensor_resonance: sensor_info.map(|(_, _, r)| r),
        method,
    };

    // Both cadences rational: exact enumeration with the time-domain engine.
    if let Some((ss, sc, _)) = sensor_info {
        let tol = |x: T| 8.0 * T::epsilon().as_f64() * x.as_f64();
        let rc = rational(c.as_f64(), tol(c), MAX_DENOMINATOR);
        let rs = rational(sc.as_f64(), tol(sc), MAX_DENOMINATOR);
        if let (Some(rc), Some(rs)) = (rc, rs)
            && let Some(n) = joint_measurements(rc, rs).filter(|&n| n <= ENUMERATION_MAX)
        {
            let mut g = Gyro::ideal(unbounded(gyro)?);
            let mut sensor = DisplacementSensor::exact(unbounded(ss)?);
            if delays.gyro != T::zero() {
                g = g.with_delay(delays.gyro)?;
            }
            if delays.sensor != T::zero() {
                sensor = sensor.with_delay(delays.sensor)?;
            }
            let (span, pop) = match range {
                None => (Span::Indices { first: 0, count: n }, true),
                Some((start, end)) => (Span::Times { start, end }, false),
            };
            let fits = match span {
                Span::Times { start, end } => (end - start) / ss.interval() <= T::of(ENUMERATION_MAX as f64),
                Span::Indices { .. } => true,
            };
            // Unit amplitude, scaled after: the squares of a huge amplitude would overflow.
            let unit = tone.with_amplitude(T::one())?;
            let stream = if fits {
                match residuals(&unit, &g, &sensor, mode, span) {
                    // Sample times the float type cannot resolve or reach (beyond its range;
                    // the schedules are unbounded, so nothing else lacks gyro data): the
                    // enumeration is impossible, the analytic forms below still apply.
                    Err(
                        error::Error::Unresolvable { .. }
                        | error::Error::InsufficientGyroData { .. }
                        | error::Error::OutOfReach { .. },
                    ) => None,
                    other => Some(other?),
                }
            } else {
                None
            };
            if let Some(stream) = stream {
                let summary = stream.summary();
                let count = summary.count();
                let (mean, std) = if pop {
                    population(&summary)
                } else {
                    (summary.mean().unwrap_or_else(T::zero), summary.std().unwrap_or_else(T::zero))
                };
                return Ok(result(a * mean, a * std, Method::Enumeration { count }));
            }
        }
    }

    // The vibration phase a gyro sample / a measurement carries: at its delayed instant.
    let rate_phase = || {
        let k = match range {
            None => 0,
            Some((s, _)) => gyro.last_tag_at_or_before(Time::new(s)),
        };
        tone.phase_at(gyro.time(k).offset(-delays.gyro))
    };
    let sensor_phase = |ss: &Schedule<T>| {
        let j = match range {
            None => 0,
            Some((s, _)) => first_tag_at_or_after(ss, Time::new(s)),
        };
        tone.phase_at(ss.time(j).offset(-delays.sensor))
    };
    let drift = |r: &Resonance<T>| match range {
        None => T::zero(),
        Some((s, e)) => r.drift_over(e - s),
    };
    let scaled = |m: Moments<T>, method| Ok(result(a * m.mean, a * m.std, method));

    // Exact resonances first (rate, then sensor); over a finite span, near ones next.
    let verdicts: &[Verdict] =
        if range.is_some() { &[Verdict::Exact, Verdict::Near] } else { &[Verdict::Exact] };
    for &verdict in verdicts {
        if rate.verdict() == verdict {
            let law = PhaseLaw::rate_shifted(rate.nearest().p, rate.nearest().q, mode, alpha)?;
            let phi = rate_phase();
            return scaled(law.averaged(phi, phi + drift(&rate))?, Method::RateResonance);
        }
        if let Some((ss, _, sr)) = sensor_info
            && sr.verdict() == verdict
        {
            let law = PhaseLaw::sensor_shifted(c, sr.nearest().q == 2, mode, alpha)?;
            let phi = sensor_phase(ss);
            return scaled(law.averaged(phi, phi + drift(&sr))?, Method::SensorResonance);
        }
    }

    if let Some((ss, _, _)) = sensor_info
        && let Some(lock) = gyro_sensor_lock(gyro, ss, c, mode, alpha)
    {
        return Ok(result(T::zero(), a * lock.0, Method::GyroSensorLock { positions: lock.1 }));
    }
    Ok(result(T::zero(), a * shifted_variance(c, mode, alpha).sqrt(), Method::Incommensurate))
}

/// Largest denominator of the sensor/rate cadence ratio treated as a gyro–sensor lock.
const LOCK_MAX_POSITIONS: u64 = 4096;

/// `(u₀, Q)` when the sensor/gyro interval ratio is a rational `P/Q` with `Q ≤ 4096` and the
/// start times place the sensor between the gyro samples: the measurements then sit at the `Q`
/// positions `frac(u₀ + k/Q)`.
fn lock_positions<T: Real>(gyro: &Schedule<T>, sensor: &Schedule<T>) -> Option<(T, u64)> {
    let ratio = sensor.interval() / gyro.interval();
    let r = rational(ratio.as_f64(), 8.0 * T::epsilon().as_f64() * ratio.as_f64(), LOCK_MAX_POSITIONS)?;
    let u0 = sensor.time(0).since(gyro.time(0)) / gyro.interval();
    // Start times that many gyro intervals apart (or an overflowing ratio) leave no fraction of
    // an interval to place the sensor with: its position is unknown, and the incommensurate
    // form (the average over all positions) applies.
    // Written so that a NaN offset is caught too.
    let placeable = u0.abs() < T::one() / T::epsilon();
    placeable.then_some((u0, r.q))
}

/// The std when the sensor/rate cadence ratio is a rational `P/Q` with `Q ≤ 4096`: the gyro
/// phase `φ₀` is still uniform (the rate cadence is incommensurate with the vibration), so the
/// mean is 0 and `var = (1/Q) Σ_k ½|h(u_k) + e^{iα} − 1|²` over the `Q` positions
/// `u_k = frac(u₀ + k/Q)` (plus 1 for extrapolation), `u₀` from the schedules' start times and
/// `α` the phase lag of the delays (`docs/theory.md`, "Both cadences rational" and "Declared
/// sensor errors").
fn gyro_sensor_lock<T: Real>(
    gyro: &Schedule<T>,
    sensor: &Schedule<T>,
    c: T,
    mode: Propagation,
    alpha: T,
) -> Option<(T, u64)> {
    let (u0, q) = lock_positions(gyro, sensor)?;
    let offset = match mode {
        Propagation::Interpolate => T::zero(),
        Propagation::Extrapolate => T::one(),
    };
    // e^{iα} − 1
    let (sa, _, omc) = trig(alpha);
    let (ar, ai) = (-omc, sa);
    let mut sum = T::zero();
    for k in 0..q {
        let x = u0 + T::of(k as f64) / T::of(q as f64);
        let u = offset + wrap_unit(x);
        let (re, im) = h_full(u, c);
        let (re, im) = if alpha == T::zero() { (re, im) } else { (re + ar, im + ai) };
        sum += re * re + im * im;
    }
    Some(((sum * T::of(0.5) / T::of(q as f64)).sqrt(), q))
}

/// Time-domain fallback with the sensors themselves: a vibration without tones, a quantum, or a
/// sensor that declares nothing.
fn simulate<T, V, G, S>(
    vibration: &V,
    gyro: &G,
    side: &Side<'_, T, S>,
    mode: Propagation,
    range: Option<(T, T)>,
    reason: &'static str,
) -> Result<Prediction<T>, AnalyticError>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T> + ?Sized,
    S: AttitudeSensor<T> + ?Sized,
{
    let tones = vibration.tones();
    let (Side::Sensor(sensor), Some((start, end))) = (side, range) else {
        return Err(if tones.is_none() {
            AnalyticError::NeedsSimulation
        } else {
            AnalyticError::NeedsSensorSimulation { reason }
        });
    };
    let span = Span::Times { start, end };
    let summary = residuals(vibration, gyro, *sensor, mode, span)?.summary();
    if summary.non_finite() > 0 {
        // Name the first culprit (a second pass, only on this error path).
        let bad = residuals(vibration, gyro, *sensor, mode, span)?.find(|r| !r.pseudonoise.finite());
        let (time, value) =
            bad.map_or((f64::NAN, f64::NAN), |r| (r.time.value().as_f64(), r.pseudonoise.as_f64()));
        return Err(AnalyticError::NonFiniteVibration { time, value });
    }
    // The classification still describes the cadences (the tone most affected).
    let sp = Some(end - start);
    let classify = |s: &Schedule<T>| tones.and_then(|t| worst_tone(t, s.interval(), sp));
    Ok(Prediction {
        mean: summary.mean().unwrap_or_else(T::zero),
        std: summary.std().unwrap_or_else(T::zero),
        rate_resonance: classify(gyro.schedule()),
        sensor_resonance: classify(sensor.schedule()),
        method: Method::Simulation { count: summary.count() },
    })
}
