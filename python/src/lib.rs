//! The native half of the Python package `pseudonoise` (`pseudonoise._native`).
//!
//! Arrays come in as `bytes` of native-endian `f64` and go out as `bytearray`s, or, for
//! `predict`, come in as a float64 numpy array read in place and go out as one uint8 numpy array
//! its worker threads filled in place (the `numpy` crate); the Python half, in
//! `pseudonoise/__init__.py`, turns them into typed numpy arrays without copying. The extension builds as one abi3 wheel. Every function
//! here checks its input and returns a `PseudonoiseError` (a `ValueError`) carrying the Rust
//! message; a panic inside the library is caught and reported the same way, so none reaches
//! Python.

use std::panic::{AssertUnwindSafe, catch_unwind};

mod arrays;
mod estimation;
mod files;
mod test_hook;
mod three_axis;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pseudonoise::analytic::{
    self, Batch, BatchError, MaxInterval, Method, Prediction, Resonance, Verdict, Window,
};
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid};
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

/// Native-endian 8-byte values from bytes (their length a multiple of 8), `kind` naming the
/// numpy type in the message.
fn words<T>(name: &str, kind: &str, bytes: &[u8], from: fn([u8; 8]) -> T) -> Result<Vec<T>, Failure> {
    if !bytes.len().is_multiple_of(8) {
        return Err(format!("argument `{name}`: {} bytes are not a whole number of {kind}", bytes.len()));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|b| {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            from(a)
        })
        .collect())
}

/// Native-endian `f64`s from bytes (their length a multiple of 8).
fn floats(name: &str, bytes: &[u8]) -> Result<Vec<f64>, Failure> {
    words(name, "float64", bytes, f64::from_ne_bytes)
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

/// Elements converted from the input bytes and predicted at a time (a stack buffer).
const BLOCK: usize = 256;

/// Bytes per element of the rate verdict as numpy `U5`: five UCS-4 code points, native order.
const KIND_WIDTH: usize = 20;

/// `name` as numpy `U5` bytes: one UCS-4 code point per character, zero-padded.
const fn u5(name: &[u8]) -> [u8; KIND_WIDTH] {
    let mut out = [0u8; KIND_WIDTH];
    let mut k = 0;
    while k < name.len() {
        let b = (name[k] as u32).to_ne_bytes();
        let mut j = 0;
        while j < 4 {
            out[4 * k + j] = b[j];
            j += 1;
        }
        k += 1;
    }
    out
}

/// The rate verdicts as numpy `U5` text, in the order of the codes (`pseudonoise.KINDS`).
const KIND_TEXT: [[u8; KIND_WIDTH]; 3] = [u5(b"none"), u5(b"exact"), u5(b"near")];

/// The output columns of a range of elements, each a byte slice of the one result buffer: five
/// float64 columns (std, mean, rate_p, rate_q, rate_beat_period), the rate verdict as `U5`, and
/// with a sensor the sensor verdict and the method as uint8 codes (empty slices without one).
struct Out<'a> {
    floats: [&'a mut [u8]; 5],
    kind: &'a mut [u8],
    sensor_kind: &'a mut [u8],
    method: &'a mut [u8],
}

impl<'a> Out<'a> {
    /// The columns of the whole buffer of `n` elements.
    fn new(buf: &'a mut [u8], n: usize, sensor: bool) -> Self {
        let (floats, rest) = buf.split_at_mut(40 * n);
        let (kind, rest) = rest.split_at_mut(KIND_WIDTH * n);
        let (sensor_kind, method) = rest.split_at_mut(if sensor { n } else { 0 });
        let [a, b, c, d, e]: [&mut [u8]; 5] = {
            let (a, r) = floats.split_at_mut(8 * n);
            let (b, r) = r.split_at_mut(8 * n);
            let (c, r) = r.split_at_mut(8 * n);
            let (d, e) = r.split_at_mut(8 * n);
            [a, b, c, d, e]
        };
        Out { floats: [a, b, c, d, e], kind, sensor_kind, method }
    }

    /// The columns of the first `m` elements and of the rest.
    fn split(self, m: usize) -> (Out<'a>, Out<'a>) {
        let Out { floats, kind, sensor_kind, method } = self;
        let mut head: [&'a mut [u8]; 5] = Default::default();
        let mut tail: [&'a mut [u8]; 5] = Default::default();
        for (k, col) in floats.into_iter().enumerate() {
            let (h, t) = col.split_at_mut(8 * m);
            (head[k], tail[k]) = (h, t);
        }
        let (kh, kt) = kind.split_at_mut(KIND_WIDTH * m);
        let (sh, st) = sensor_kind.split_at_mut(m.min(sensor_kind.len()));
        let (mh, mt) = method.split_at_mut(m.min(method.len()));
        (
            Out { floats: head, kind: kh, sensor_kind: sh, method: mh },
            Out { floats: tail, kind: kt, sensor_kind: st, method: mt },
        )
    }

    /// Writes the first `m` elements of `block` as elements `first …` of the columns.
    fn write(&mut self, first: usize, m: usize, block: &Block) {
        for (col, values) in self.floats.iter_mut().zip(&block.floats) {
            for (dst, v) in col[8 * first..8 * (first + m)].chunks_exact_mut(8).zip(values) {
                dst.copy_from_slice(&v.to_ne_bytes());
            }
        }
        self.kind[KIND_WIDTH * first..KIND_WIDTH * (first + m)]
            .copy_from_slice(&block.kind[..KIND_WIDTH * m]);
        if !self.method.is_empty() {
            self.sensor_kind[first..first + m].copy_from_slice(&block.sensor_kind[..m]);
            self.method[first..first + m].copy_from_slice(&block.method[..m]);
        }
    }
}

/// The columns of `BLOCK` predictions, filled element by element and then written out column
/// by column.
struct Block {
    floats: [[f64; BLOCK]; 5],
    kind: [u8; KIND_WIDTH * BLOCK],
    sensor_kind: [u8; BLOCK],
    method: [u8; BLOCK],
}

impl Block {
    fn new() -> Self {
        Block {
            floats: [[0.0; BLOCK]; 5],
            kind: [0; KIND_WIDTH * BLOCK],
            sensor_kind: [0; BLOCK],
            method: [0; BLOCK],
        }
    }

    /// Stores element `i`'s prediction.
    #[inline(always)]
    fn put(&mut self, i: usize, p: &Prediction<f64>) {
        let rate = p.rate_resonance.filter(|r| r.verdict() != Verdict::None);
        let (pp, qq, beat) = match rate {
            // p and q as float64 (p reaches u64::MAX for cadences ≥ 2⁶⁴); the beat period is
            // infinite exactly at the resonance (the phase never drifts).
            Some(r) => (r.nearest().p as f64, r.nearest().q as f64, r.beat_period().unwrap_or(f64::INFINITY)),
            None => (f64::NAN, f64::NAN, f64::NAN),
        };
        for (col, v) in self.floats.iter_mut().zip([p.std, p.mean, pp, qq, beat]) {
            col[i] = v;
        }
        let verdict = rate.map_or(Verdict::None, |r| r.verdict());
        self.kind[KIND_WIDTH * i..KIND_WIDTH * (i + 1)]
            .copy_from_slice(&KIND_TEXT[usize::from(verdict_code(verdict))]);
        self.sensor_kind[i] = p.sensor_resonance.map_or(0, |r: Resonance<f64>| verdict_code(r.verdict()));
        self.method[i] = method_code(p.method);
    }
}

/// Predicts `cadences` (element `offset` of the input first) into `out`; a failure names the
/// element unless the input was a scalar.
fn predict_part(
    batch: &Batch<f64>,
    cadences: &[f64],
    offset: usize,
    scalar: bool,
    mut out: Out<'_>,
) -> Result<(), Failure> {
    guarded(|| {
        let mut block = Block::new();
        for (b, chunk) in cadences.chunks(BLOCK).enumerate() {
            let m = chunk.len();
            let first = b * BLOCK;
            let done = batch.predict_each(chunk, |i, p| block.put(i, &p));
            // The elements before a failing one are written (and dropped with the buffer).
            out.write(first, m, &block);
            done.map_err(|e| match e {
                BatchError::Element { source, .. } if scalar => format!("argument `rate_cadence`: {source}"),
                BatchError::Element { index, source } => {
                    format!("argument `rate_cadence[{}]`: {source}", offset + first + index)
                }
                other => format!("internal error in pseudonoise (please report it): {other}"),
            })?;
        }
        Ok(())
    })
}

/// Below this many cadences one thread does the work (thread start-up would cost more).
const PARALLEL_MIN: usize = 4096;

/// `predict_part` over all cadences, split across the machine's cores for long inputs (the
/// results do not depend on the split: each element is computed alone). The first failing
/// part's error is reported (parts in input order).
fn predict_all(batch: &Batch<f64>, cadences: &[f64], scalar: bool, out: Out<'_>) -> Result<(), Failure> {
    let n = cadences.len();
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let threads = cores.min(n / PARALLEL_MIN).max(1);
    if threads == 1 {
        return predict_part(batch, cadences, 0, scalar, out);
    }
    let size = n.div_ceil(threads);
    std::thread::scope(|scope| {
        let mut handles = Vec::with_capacity(threads);
        let mut rest = out;
        for (k, part) in cadences.chunks(size).enumerate() {
            let (head, tail) = rest.split(part.len());
            rest = tail;
            handles.push(scope.spawn(move || predict_part(batch, part, k * size, scalar, head)));
        }
        let results: Vec<Result<(), Failure>> = handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("internal error in pseudonoise: a worker thread failed".into()))
            })
            .collect();
        results.into_iter().collect()
    })
}

/// The native `predict`: cadences as a contiguous 1-D float64 numpy array (read in place);
/// returns one uint8 numpy array holding, for the
/// `n` elements in turn, the float64 columns `std`, `mean`, `rate_p`, `rate_q`,
/// `rate_beat_period`, then `rate_kind` as numpy `U5` text, then (only with `sensor_cadence`)
/// `sensor_kind` and `method` as uint8 codes (a uint8 numpy array). The predictions run without
/// the GIL, written in place.
#[pyfunction]
#[pyo3(signature = (cadences, scalar, mode_name, rate_phase_deg, sensor_cadence, sensor_phase_deg))]
fn predict_raw<'py>(
    py: Python<'py>,
    cadences: PyReadonlyArray1<'py, f64>,
    scalar: bool,
    mode_name: &str,
    rate_phase_deg: f64,
    sensor_cadence: Option<f64>,
    sensor_phase_deg: f64,
) -> PyResult<Bound<'py, PyArray1<u8>>> {
    let m = mode(mode_name).map_err(raise)?;
    for (name, v) in [("rate_phase_deg", rate_phase_deg), ("sensor_phase_deg", sensor_phase_deg)] {
        if !v.is_finite() {
            return Err(raise(format!("argument `{name}` must be finite, got {v}")));
        }
    }
    let cadences = cadences.as_slice().map_err(|e| raise(format!("argument `rate_cadence`: {e}")))?;
    let sensor = match sensor_cadence {
        Some(c) => Some(
            Schedule::new(sensor_phase_deg / 360.0, c)
                .map_err(|e| raise(format!("argument `sensor_cadence`: {e}")))?,
        ),
        None => None,
    };
    // Time in vibration periods: the gyro's first sample at phase `rate_phase_deg`.
    let tone = Sinusoid::unit(0.0).map_err(|e| raise(format!("vibration: {e}")))?;
    let batch = Batch::new(&tone, rate_phase_deg / 360.0, sensor.as_ref(), m)
        .map_err(|e| raise(format!("argument `rate_phase_deg`: {e}")))?;
    let n = cadences.len();
    let width = 40 + KIND_WIDTH + if sensor.is_some() { 2 } else { 0 };
    // numpy's own zeroed allocation (`calloc`, and huge pages for large arrays where the kernel
    // offers them), filled in place. Against a Rust vector handed over with `from_vec` (4 KiB
    // pages): a seventeenth of the page faults, 10 % less CPU time and 20–30 % less wall time per
    // call in steady state, but a first call that may wait for the kernel to compact memory
    // into huge pages (as every large numpy allocation may): docs/performance.md.
    let array = PyArray1::<u8>::zeros(py, width * n, false);
    {
        let mut guard = array.readwrite();
        let buf = guard.as_slice_mut().map_err(|e| raise(format!("internal error in pseudonoise: {e}")))?;
        let out = Out::new(buf, n, sensor.is_some());
        // The array is not yet visible to Python: the loop runs without the GIL (other Python
        // threads go on meanwhile) and writes into it.
        py.detach(|| predict_all(&batch, cadences, scalar, out)).map_err(raise)?;
    }
    Ok(array)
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
