//! The analytic prediction (`pseudonoise::analytic::predict`, `predict_unsampled`) and the
//! resonance classifier (`classify`).

use pseudonoise::analytic::{self, Method, Prediction, Resonance, Verdict, Window};
use pseudonoise::{Declared, Schedule, Sinusoid};

use crate::error::{Failure, finite, guard, non_null, read, write};
use crate::residual::mode;

/// Verdict: far from every resonance that matters.
pub const PN_VERDICT_NONE: i32 = 0;
/// Verdict: near a resonance (the phase drifts slowly over the window).
pub const PN_VERDICT_NEAR: i32 = 1;
/// Verdict: at a resonance (the phase is effectively fixed over the window).
pub const PN_VERDICT_EXACT: i32 = 2;

/// Method: the incommensurate closed form.
pub const PN_METHOD_INCOMMENSURATE: i32 = 0;
/// Method: the rate resonance's phase law.
pub const PN_METHOD_RATE_RESONANCE: i32 = 1;
/// Method: the sensor resonance's phase law.
pub const PN_METHOD_SENSOR_RESONANCE: i32 = 2;
/// Method: sensor and gyro locked to each other (`method_count` = positions).
pub const PN_METHOD_GYRO_SENSOR_LOCK: i32 = 3;
/// Method: exact enumeration (`method_count` = measurements evaluated).
pub const PN_METHOD_ENUMERATION: i32 = 4;
/// Method: time-domain simulation (`method_count` = measurements evaluated).
pub const PN_METHOD_SIMULATION: i32 = 5;
/// Method: a sum over tones (`method_count` = tones).
pub const PN_METHOD_MULTI_TONE: i32 = 6;
/// Method: one this version of the interface does not name.
pub const PN_METHOD_OTHER: i32 = 99;

/// A vibration tone θ(t) = amplitude · sin(2π·frequency_hz·t + phase_rad) (eq. 8).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnTone {
    /// Amplitude, rad (≥ 0).
    pub amplitude: f64,
    /// Frequency, Hz (> 0).
    pub frequency_hz: f64,
    /// Phase at t = 0, rad.
    pub phase_rad: f64,
}

/// A uniform schedule: samples at `start_s + k·interval_s`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnSchedule {
    /// Time of sample 0, s.
    pub start_s: f64,
    /// Sample interval, s (> 0).
    pub interval_s: f64,
}

/// What a sensor declares about its errors (`pseudonoise::Declared`, no quantum).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnDeclared {
    /// Time-tag delay, s (≥ 0).
    pub delay_s: f64,
    /// Constant bias, rad.
    pub bias: f64,
    /// Bias drift, rad/s.
    pub rate_bias: f64,
    /// White-noise standard deviation, rad (≥ 0).
    pub noise: f64,
}

/// One cadence's resonance classification.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnResonance {
    /// 1 when classified; 0 when there is nothing to classify (no sensor schedule), and then
    /// every other field is 0.
    pub present: i32,
    /// `PN_VERDICT_NONE`, `PN_VERDICT_NEAR` or `PN_VERDICT_EXACT`.
    pub verdict: i32,
    /// Numerator of the nearest resonance p/q that matters (q ∈ {1, 2}).
    pub p: u64,
    /// Denominator of the nearest resonance.
    pub q: u64,
    /// Detuning c − p/q.
    pub detuning: f64,
    /// Drift of a sample's vibration phase per sample, rad: 2π(c − p/q).
    pub drift_per_sample: f64,
    /// Beat period, s; +infinity exactly at the resonance.
    pub beat_period_s: f64,
}

/// An analytic prediction: mean and std (rad) and both classifications.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnPrediction {
    /// Mean pseudonoise, rad.
    pub mean: f64,
    /// Standard deviation about the mean, rad.
    pub std: f64,
    /// How the numbers were obtained (`PN_METHOD_*`).
    pub method: i32,
    /// The method's count (positions, measurements or tones; 0 when it has none).
    pub method_count: u64,
    /// The rate (gyro) cadence's classification.
    pub rate_resonance: PnResonance,
    /// The sensor cadence's classification (`present` = 0 without a sensor schedule).
    pub sensor_resonance: PnResonance,
}

fn verdict(v: Verdict) -> i32 {
    match v {
        Verdict::None => PN_VERDICT_NONE,
        Verdict::Near => PN_VERDICT_NEAR,
        Verdict::Exact => PN_VERDICT_EXACT,
    }
}

pub(crate) fn resonance(r: Option<Resonance<f64>>) -> PnResonance {
    match r {
        None => PnResonance {
            present: 0,
            verdict: PN_VERDICT_NONE,
            p: 0,
            q: 0,
            detuning: 0.0,
            drift_per_sample: 0.0,
            beat_period_s: 0.0,
        },
        Some(r) => PnResonance {
            present: 1,
            verdict: verdict(r.verdict()),
            p: r.nearest().p,
            q: r.nearest().q,
            detuning: r.detuning(),
            drift_per_sample: r.drift_per_sample(),
            beat_period_s: r.beat_period().unwrap_or(f64::INFINITY),
        },
    }
}

fn prediction(p: Prediction<f64>) -> PnPrediction {
    let (method, method_count) = match p.method {
        Method::Incommensurate => (PN_METHOD_INCOMMENSURATE, 0),
        Method::RateResonance => (PN_METHOD_RATE_RESONANCE, 0),
        Method::SensorResonance => (PN_METHOD_SENSOR_RESONANCE, 0),
        Method::GyroSensorLock { positions } => (PN_METHOD_GYRO_SENSOR_LOCK, positions),
        Method::Enumeration { count } => (PN_METHOD_ENUMERATION, count),
        Method::Simulation { count } => (PN_METHOD_SIMULATION, count),
        Method::MultiTone { tones } => (PN_METHOD_MULTI_TONE, tones as u64),
        _ => (PN_METHOD_OTHER, 0),
    };
    PnPrediction {
        mean: p.mean,
        std: p.std,
        method,
        method_count,
        rate_resonance: resonance(p.rate_resonance),
        sensor_resonance: resonance(p.sensor_resonance),
    }
}

pub(crate) fn tone(name: &str, t: PnTone) -> Result<Sinusoid<f64>, Failure> {
    let amplitude = finite(&format!("{name}.amplitude"), t.amplitude)?;
    let frequency = finite(&format!("{name}.frequency_hz"), t.frequency_hz)?;
    let phase = finite(&format!("{name}.phase_rad"), t.phase_rad)?;
    Sinusoid::new(amplitude, frequency, phase)
        .map_err(|e| Failure::invalid(format!("argument `{name}`: {e}")))
}

pub(crate) fn schedule(name: &str, s: PnSchedule) -> Result<Schedule<f64>, Failure> {
    let start = finite(&format!("{name}.start_s"), s.start_s)?;
    let interval = finite(&format!("{name}.interval_s"), s.interval_s)?;
    Schedule::new(start, interval).map_err(|e| Failure::invalid(format!("argument `{name}`: {e}")))
}

/// `window_s` = 0 is the unbounded record, a positive value a span of that many seconds.
fn window(window_s: f64) -> Result<Window<f64>, Failure> {
    let w = finite("window_s", window_s)?;
    if w == 0.0 {
        Ok(Window::Unbounded)
    } else if w > 0.0 {
        Ok(Window::Duration(w))
    } else {
        Err(Failure::invalid(format!("argument `window_s` must be 0 (unbounded) or positive, got {w}")))
    }
}

/// The analytic prediction for a tone sampled by an ideal gyro on `gyro` and an exact sensor on
/// `sensor` (or, when `sensor` is null, a sensor incommensurate with the vibration), propagated
/// by `mode` (`PN_MODE_*`), over `window_s` seconds of data (0: an unbounded record). On success
/// writes `*out`; on failure writes nothing.
///
/// # Safety
/// `tone`, `gyro` and `out` are null or valid, aligned pointers; `sensor` too (null allowed).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_predict(
    tone: *const PnTone,
    gyro: *const PnSchedule,
    sensor: *const PnSchedule,
    mode: i32,
    window_s: f64,
    out: *mut PnPrediction,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: null or valid per the function's contract.
        let v = self::tone("tone", unsafe { read("tone", tone) }?)?;
        // SAFETY: as above.
        let g = schedule("gyro", unsafe { read("gyro", gyro) }?)?;
        let s = if sensor.is_null() {
            None
        } else {
            // SAFETY: non-null, hence valid per the contract.
            Some(schedule("sensor", unsafe { read("sensor", sensor) }?)?)
        };
        let m = self::mode(mode)?;
        let w = window(window_s)?;
        let p = analytic::predict(&v, &g, s.as_ref(), m, w).map_err(Failure::invalid)?;
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, prediction(p)) }
    })
}

/// The analytic prediction for a tone sampled by an ideal gyro on `gyro` and a sensor whose
/// measurement times are incommensurate with the vibration, with the errors `*sensor` declares
/// (`pseudonoise::analytic::predict_unsampled`).
///
/// # Safety
/// `tone`, `gyro`, `sensor` and `out` are null or valid, aligned pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_predict_unsampled(
    tone: *const PnTone,
    gyro: *const PnSchedule,
    sensor: *const PnDeclared,
    mode: i32,
    window_s: f64,
    out: *mut PnPrediction,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: null or valid per the function's contract.
        let v = self::tone("tone", unsafe { read("tone", tone) }?)?;
        // SAFETY: as above.
        let g = schedule("gyro", unsafe { read("gyro", gyro) }?)?;
        // SAFETY: as above.
        let d = unsafe { read("sensor", sensor) }?;
        let declared = Declared::new(
            finite("sensor.delay_s", d.delay_s)?,
            finite("sensor.bias", d.bias)?,
            finite("sensor.rate_bias", d.rate_bias)?,
            finite("sensor.noise", d.noise)?,
            None,
        )
        .map_err(|e| Failure::invalid(format!("argument `sensor`: {e}")))?;
        let m = self::mode(mode)?;
        let w = window(window_s)?;
        let p = analytic::predict_unsampled(&v, &g, declared, m, w).map_err(Failure::invalid)?;
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, prediction(p)) }
    })
}

/// Classifies a cadence (sample interval / vibration period) for samples every `interval_s`
/// seconds over `window_s` seconds of data (0: unbounded): `pseudonoise::analytic::classify`.
///
/// # Safety
/// `out` is null or a valid, aligned pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_classify(
    cadence: f64,
    interval_s: f64,
    window_s: f64,
    out: *mut PnResonance,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        let c = finite("cadence", cadence)?;
        let i = finite("interval_s", interval_s)?;
        let w = window(window_s)?;
        let r = analytic::classify(c, i, w).map_err(Failure::invalid)?;
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, resonance(Some(r))) }
    })
}
