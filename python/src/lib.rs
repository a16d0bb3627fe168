//! The native half of the Python package `pseudonoise` (`pseudonoise._native`).
//!
//! Arrays cross the boundary as `bytes` of native-endian `f64` (the Python half, in
//! `pseudonoise/__init__.py`, turns numpy arrays into such bytes and the results back into numpy
//! arrays), so the extension needs nothing but PyO3 and builds as one abi3 wheel. Every function
//! here checks its input and returns a `PseudonoiseError` (a `ValueError`) carrying the Rust
//! message; a panic inside the library is caught and reported the same way, so none reaches
//! Python.

use std::panic::{AssertUnwindSafe, catch_unwind};

mod arrays;
mod estimation;
mod files;
mod test_hook;
mod three_axis;

use pseudonoise::analytic::{
    self, MaxInterval, Method, Prediction, Resonance, Verdict, Window, predict_sensors, predict_unsampled,
};
use pseudonoise::{Declared, DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyByteArray;

create_exception!(
    pseudonoise,
    PseudonoiseError,
    PyValueError,
    "Bad input to a pseudonoise function (the message is the Rust library's); a ValueError."
);

/// A failure: the message of the exception raised.
type Failure = String;

fn raise(message: Failure) -> PyErr {
    PseudonoiseError::new_err(message)
}

/// Runs `f`, turning a panic into a failure (none may unwind into Python).
fn guarded<R>(f: impl FnOnce() -> Result<R, Failure>) -> Result<R, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown cause".to_owned());
            Err(format!("internal error in pseudonoise (please report it): {what}"))
        }
    }
}

/// The propagation mode named `mode` (`interpolate`, `extrapolate`, `cubic-interpolate`,
/// `quadratic-extrapolate`; underscores are accepted for the hyphens).
fn mode(name: &str) -> Result<Propagation, Failure> {
    let spelled = name.replace('_', "-");
    spelled.parse::<Propagation>().map_err(|_| {
        let names = Propagation::ALL.map(Propagation::name).join("`, `");
        format!("argument `mode` must be one of `{names}`, got `{name}`")
    })
}

/// Native-endian `f64`s from bytes (their length a multiple of 8).
fn floats(name: &str, bytes: &[u8]) -> Result<Vec<f64>, Failure> {
    if !bytes.len().is_multiple_of(8) {
        return Err(format!("argument `{name}`: {} bytes are not a whole number of float64", bytes.len()));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|b| {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            f64::from_ne_bytes(a)
        })
        .collect())
}

/// A Python `bytearray` holding `values` as native-endian float64 (numpy wraps it without a copy,
/// writable).
fn float_array<'py>(py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyByteArray>> {
    PyByteArray::new_with(py, values.len() * 8, |buf| {
        for (b, v) in buf.chunks_exact_mut(8).zip(values) {
            b.copy_from_slice(&v.to_ne_bytes());
        }
        Ok(())
    })
}

fn verdict_code(v: Verdict) -> u8 {
    match v {
        Verdict::None => 0,
        Verdict::Exact => 1,
        Verdict::Near => 2,
    }
}

/// Method codes, as `pseudonoise.METHODS` spells them.
fn method_code(m: Method) -> u8 {
    match m {
        Method::Enumeration { .. } => 1,
        Method::Simulation { .. } => 2,
        _ => 0,
    }
}

/// The scalar settings of one `predict` call.
#[derive(Clone, Copy)]
struct Setup {
    mode: Propagation,
    rate_phase_deg: f64,
    sensor: Option<(f64, f64)>,
}

/// One prediction, as the `predict` example computes it (`examples/predict.rs`, without
/// `--count` and without sensor errors); `index` is the element's, for the message (`None` for a
/// scalar input).
fn predict_one(c: f64, index: Option<usize>, s: Setup) -> Result<Prediction<f64>, Failure> {
    let schedule = Schedule::new(s.rate_phase_deg / 360.0, c).map_err(|e| match index {
        Some(i) => format!("argument `rate_cadence[{i}]`: {e}"),
        None => format!("argument `rate_cadence`: {e}"),
    })?;
    let gyro = Gyro::ideal(schedule).with_delay(0.0).map_err(|e| format!("gyro delay: {e}"))?;
    match s.sensor {
        Some((sc, sp)) => {
            let v = Sinusoid::new(1.0, 1.0, 0.0).map_err(|e| format!("vibration: {e}"))?;
            let schedule =
                Schedule::new(sp / 360.0, sc).map_err(|e| format!("argument `sensor_cadence`: {e}"))?;
            let sensor = DisplacementSensor::exact(schedule)
                .with_bias(0.0)
                .map_err(|e| format!("sensor bias: {e}"))?
                .with_noise(0.0, 0)
                .map_err(|e| format!("sensor noise: {e}"))?;
            predict_sensors(&v, &gyro, &sensor, s.mode, Window::Unbounded).map_err(|e| e.to_string())
        }
        None => {
            let v = Sinusoid::unit(0.0).map_err(|e| format!("vibration: {e}"))?;
            let declared = Declared::new(0.0, 0.0, 0.0, 0.0, None).map_err(|e| format!("sensor: {e}"))?;
            predict_unsampled(&v, &gyro, declared, s.mode, Window::Unbounded).map_err(|e| e.to_string())
        }
    }
}

/// The columns of a vectorised `predict`.
#[derive(Default)]
struct Columns {
    std: Vec<f64>,
    mean: Vec<f64>,
    rate_kind: Vec<u8>,
    rate_p: Vec<f64>,
    rate_q: Vec<f64>,
    rate_beat: Vec<f64>,
    sensor_kind: Vec<u8>,
    method: Vec<u8>,
}

impl Columns {
    fn with_capacity(n: usize) -> Self {
        Self {
            std: Vec::with_capacity(n),
            mean: Vec::with_capacity(n),
            rate_kind: Vec::with_capacity(n),
            rate_p: Vec::with_capacity(n),
            rate_q: Vec::with_capacity(n),
            rate_beat: Vec::with_capacity(n),
            sensor_kind: Vec::with_capacity(n),
            method: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, p: &Prediction<f64>) {
        self.std.push(p.std);
        self.mean.push(p.mean);
        self.method.push(method_code(p.method));
        let rate = p.rate_resonance.filter(|r| r.verdict() != Verdict::None);
        self.rate_kind.push(rate.map_or(0, |r| verdict_code(r.verdict())));
        let (pp, qq, beat) = match rate {
            // p and q as float64 (p reaches u64::MAX for cadences ≥ 2⁶⁴); the beat period is
            // infinite exactly at the resonance (the phase never drifts).
            Some(r) => (r.nearest().p as f64, r.nearest().q as f64, r.beat_period().unwrap_or(f64::INFINITY)),
            None => (f64::NAN, f64::NAN, f64::NAN),
        };
        self.rate_p.push(pp);
        self.rate_q.push(qq);
        self.rate_beat.push(beat);
        let sensor = p.sensor_resonance.map_or(0, |r: Resonance<f64>| verdict_code(r.verdict()));
        self.sensor_kind.push(sensor);
    }

    fn append(&mut self, mut other: Columns) {
        self.std.append(&mut other.std);
        self.mean.append(&mut other.mean);
        self.rate_kind.append(&mut other.rate_kind);
        self.rate_p.append(&mut other.rate_p);
        self.rate_q.append(&mut other.rate_q);
        self.rate_beat.append(&mut other.rate_beat);
        self.sensor_kind.append(&mut other.sensor_kind);
        self.method.append(&mut other.method);
    }
}

/// Predictions for a chunk of cadences starting at element `offset`; a failure names the element
/// unless the input was a scalar.
fn predict_chunk(cadences: &[f64], offset: usize, scalar: bool, s: Setup) -> Result<Columns, Failure> {
    guarded(|| {
        let mut out = Columns::with_capacity(cadences.len());
        for (i, &c) in cadences.iter().enumerate() {
            let p = predict_one(c, (!scalar).then_some(offset + i), s)?;
            out.push(&p);
        }
        Ok(out)
    })
}

/// Below this many cadences one thread does the work (thread start-up would cost more).
const PARALLEL_MIN: usize = 4096;

/// `predict_chunk` over all cadences, split across the machine's cores for long inputs (the
/// results do not depend on the split: each element is computed alone).
fn predict_all(cadences: &[f64], scalar: bool, s: Setup) -> Result<Columns, Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = cores.min(cadences.len() / PARALLEL_MIN).max(1);
    if threads == 1 {
        return predict_chunk(cadences, 0, scalar, s);
    }
    let size = cadences.len().div_ceil(threads);
    let parts: Vec<Result<Columns, Failure>> = std::thread::scope(|scope| {
        let handles: Vec<_> = cadences
            .chunks(size)
            .enumerate()
            .map(|(k, chunk)| scope.spawn(move || predict_chunk(chunk, k * size, scalar, s)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("internal error in pseudonoise: a worker thread failed".into()))
            })
            .collect()
    });
    let mut out = Columns::with_capacity(cadences.len());
    for part in parts {
        out.append(part?);
    }
    Ok(out)
}

/// The native `predict`: cadences as bytes of float64; returns the columns as bytearrays
/// (`std`, `mean`, `rate_kind`, `rate_p`, `rate_q`, `rate_beat_period`, `sensor_kind`, `method`;
/// the kinds and the method as uint8 codes, the rest float64).
#[pyfunction]
#[pyo3(signature = (cadences, scalar, mode_name, rate_phase_deg, sensor_cadence, sensor_phase_deg))]
fn predict_raw<'py>(
    py: Python<'py>,
    cadences: &[u8],
    scalar: bool,
    mode_name: &str,
    rate_phase_deg: f64,
    sensor_cadence: Option<f64>,
    sensor_phase_deg: f64,
) -> PyResult<Vec<Bound<'py, PyByteArray>>> {
    let m = mode(mode_name).map_err(raise)?;
    for (name, v) in [("rate_phase_deg", rate_phase_deg), ("sensor_phase_deg", sensor_phase_deg)] {
        if !v.is_finite() {
            return Err(raise(format!("argument `{name}` must be finite, got {v}")));
        }
    }
    let cadences = floats("rate_cadence", cadences).map_err(raise)?;
    let s = Setup { mode: m, rate_phase_deg, sensor: sensor_cadence.map(|c| (c, sensor_phase_deg)) };
    // The loop runs without the GIL: other Python threads go on meanwhile.
    let cols = py.detach(|| predict_all(&cadences, scalar, s)).map_err(raise)?;
    Ok(vec![
        float_array(py, &cols.std)?,
        float_array(py, &cols.mean)?,
        PyByteArray::new(py, &cols.rate_kind),
        float_array(py, &cols.rate_p)?,
        float_array(py, &cols.rate_q)?,
        float_array(py, &cols.rate_beat)?,
        PyByteArray::new(py, &cols.sensor_kind),
        PyByteArray::new(py, &cols.method),
    ])
}

/// `analytic::classify(cadence, interval, window)`: `(kind code, p, q, detuning, beat period)`,
/// the beat period in the unit of `interval` (`inf` at the exact resonance).
#[pyfunction]
#[pyo3(signature = (cadence, interval, duration))]
fn classify_raw(cadence: f64, interval: f64, duration: Option<f64>) -> PyResult<(u8, u64, u64, f64, f64)> {
    guarded(|| {
        let window = duration.map_or(Window::Unbounded, Window::Duration);
        let r = analytic::classify(cadence, interval, window).map_err(|e| e.to_string())?;
        let beat = r.beat_period().unwrap_or(f64::INFINITY);
        Ok((verdict_code(r.verdict()), r.nearest().p, r.nearest().q, r.detuning(), beat))
    })
    .map_err(raise)
}

/// `analytic::sensor_noise(observed, predicted)`.
#[pyfunction]
fn sensor_noise(observed: f64, predicted: f64) -> PyResult<f64> {
    guarded(|| analytic::sensor_noise(observed, predicted).map_err(|e| e.to_string())).map_err(raise)
}

/// `analytic::ekf_measurement_noise(sensor_sigma, pseudonoise_std)`.
#[pyfunction]
fn ekf_measurement_noise(sensor_sigma: f64, pseudonoise_std: f64) -> PyResult<f64> {
    guarded(|| analytic::ekf_measurement_noise(sensor_sigma, pseudonoise_std).map_err(|e| e.to_string()))
        .map_err(raise)
}

/// `analytic::longest_interval` for a tone of `amplitude` and `frequency_hz`: the longest gyro
/// interval in seconds (`inf` when any interval meets the budget).
#[pyfunction]
fn longest_interval(amplitude: f64, frequency_hz: f64, budget: f64, mode_name: &str) -> PyResult<f64> {
    guarded(|| {
        let m = mode(mode_name)?;
        let tone = Sinusoid::new(amplitude, frequency_hz, 0.0).map_err(|e| format!("tone: {e}"))?;
        match analytic::longest_interval(&tone, budget, m).map_err(|e| e.to_string())? {
            MaxInterval::Unlimited => Ok(f64::INFINITY),
            MaxInterval::Limited(s) => Ok(s),
        }
    })
    .map_err(raise)
}

/// Above this many measurements `simulate` refuses to return the residual arrays (3 × 8 bytes
/// each: 2.4 GB at the limit); the statistics alone stream in constant memory.
const ARRAY_MAX: u64 = 100_000_000;

/// The 1-D simulation (`pseudonoise::residuals` over the first `count` measurements; time in
/// vibration periods, unit amplitude): the statistics `(count, mean, std, rms, min, max)` and,
/// with `arrays`, the times, residuals and measured angles as float64 bytearrays.
#[pyfunction]
#[pyo3(signature = (rate_cadence, sensor_cadence, count, mode_name, rate_phase_deg, sensor_phase_deg, arrays))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn simulate_raw<'py>(
    py: Python<'py>,
    rate_cadence: f64,
    sensor_cadence: f64,
    count: u64,
    mode_name: &str,
    rate_phase_deg: f64,
    sensor_phase_deg: f64,
    arrays: bool,
) -> PyResult<((u64, f64, f64, f64, f64, f64), Option<[Bound<'py, PyByteArray>; 3]>)> {
    let m = mode(mode_name).map_err(raise)?;
    if arrays && count > ARRAY_MAX {
        return Err(raise(format!(
            "argument `count`: at most {ARRAY_MAX} measurements with `residuals=True`, got {count} \
             (the statistics alone take any count)"
        )));
    }
    let run = || {
        guarded(|| {
            let v = Sinusoid::unit(0.0).map_err(|e| format!("vibration: {e}"))?;
            let g = Schedule::new(rate_phase_deg / 360.0, rate_cadence)
                .map_err(|e| format!("argument `rate_cadence` or `rate_phase_deg`: {e}"))?;
            let s = Schedule::new(sensor_phase_deg / 360.0, sensor_cadence)
                .map_err(|e| format!("argument `sensor_cadence` or `sensor_phase_deg`: {e}"))?;
            let gyro = Gyro::ideal(g);
            let sensor = DisplacementSensor::exact(s);
            let stream = pseudonoise::residuals(&v, &gyro, &sensor, m, pseudonoise::Span::first(count))
                .map_err(|e| format!("argument `count`: {e}"))?;
            if !arrays {
                return Ok((stream.summary(), None));
            }
            let n = usize::try_from(count).map_err(|e| format!("argument `count`: {e}"))?;
            let (mut t, mut p, mut meas) =
                (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
            for r in stream {
                t.push(r.time.value());
                p.push(r.pseudonoise);
                meas.push(r.measured);
            }
            let summary: pseudonoise::Summary<f64> = p.iter().copied().collect();
            Ok((summary, Some((t, p, meas))))
        })
    };
    let (summary, cols) = py.detach(run).map_err(raise)?;
    let nan = f64::NAN;
    let stats = (
        summary.count(),
        summary.mean().unwrap_or(nan),
        summary.std().unwrap_or(nan),
        summary.rms().unwrap_or(nan),
        summary.min().unwrap_or(nan),
        summary.max().unwrap_or(nan),
    );
    let cols = match cols {
        None => None,
        Some((t, p, meas)) => Some([float_array(py, &t)?, float_array(py, &p)?, float_array(py, &meas)?]),
    };
    Ok((stats, cols))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("PseudonoiseError", m.py().get_type::<PseudonoiseError>())?;
    m.add_function(wrap_pyfunction!(predict_raw, m)?)?;
    m.add_function(wrap_pyfunction!(classify_raw, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_raw, m)?)?;
    m.add_function(wrap_pyfunction!(sensor_noise, m)?)?;
    m.add_function(wrap_pyfunction!(ekf_measurement_noise, m)?)?;
    m.add_function(wrap_pyfunction!(longest_interval, m)?)?;
    m.add_function(wrap_pyfunction!(three_axis::three_axis_raw, m)?)?;
    m.add_function(wrap_pyfunction!(estimation::bls_raw, m)?)?;
    m.add_function(wrap_pyfunction!(estimation::mekf_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::read_gyro_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::write_gyro_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::read_stars_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::write_stars_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::read_attitude_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::write_attitude_csv_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::read_aem_raw, m)?)?;
    m.add_function(wrap_pyfunction!(files::write_aem_raw, m)?)?;
    m.add_function(wrap_pyfunction!(test_hook::panic_for_test, m)?)?;
    Ok(())
}
