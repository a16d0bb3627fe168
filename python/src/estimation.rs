//! Batch least squares and the multiplicative EKF on the user's own arrays (the sensor-evaluation
//! case): gyro samples, star observations and tracker alignments in, the estimate, the residuals
//! and their statistics out.
//!
//! The data are checked as the telemetry readers check a file (`io::gyro_from_samples`,
//! `io::observations_from`: finite, unit quaternions and vectors, sorted, no duplicate) and then
//! by `estimation::Problem::new` (gyro coverage of every observation for the mode).

use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::io::{gyro_from_samples, observations_from};
use pseudonoise::nalgebra::{Matrix6, Quaternion, Unit, UnitQuaternion, Vector3};
use pseudonoise::three_axis::{ARCSEC_PER_RAD, GyroSample3, ResidualSummary, StarObservation};
use pseudonoise::{Propagation, Time};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::arrays::{ids, ints, put_residuals, row_array, rows, unit_quaternion, vector3, wxyz};
use crate::{Failure, float_array, floats, guarded, mode, raise};

/// The data of one estimation, owned and validated.
struct Data {
    gyro: Vec<GyroSample3<f64>>,
    observations: Vec<StarObservation<f64>>,
    alignments: Vec<UnitQuaternion<f64>>,
    mode: Propagation,
    gyro_epoch: Option<f64>,
}

impl Data {
    fn problem(&self) -> Result<Problem<'_, f64>, Failure> {
        let p = Problem::new(&self.gyro, &self.observations, &self.alignments, self.mode)
            .map_err(|e| format!("estimation problem: {e}"))?;
        match self.gyro_epoch {
            None => Ok(p),
            Some(t) => p.with_gyro_epoch(Time::new(t)).map_err(|e| format!("argument `gyro_epoch`: {e}")),
        }
    }
}

/// The raw arrays of [`Data`] as they cross the boundary.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct Raw<'py> {
    gyro_index: Option<Bound<'py, PyBytes>>,
    gyro_time: Bound<'py, PyBytes>,
    gyro_time_lo: Option<Bound<'py, PyBytes>>,
    gyro_rotation: Option<Bound<'py, PyBytes>>,
    gyro_increment: Option<Bound<'py, PyBytes>>,
    gyro_epoch: Option<f64>,
    star_time: Bound<'py, PyBytes>,
    star_time_lo: Option<Bound<'py, PyBytes>>,
    tracker: Bound<'py, PyBytes>,
    star: Bound<'py, PyBytes>,
    measured: Bound<'py, PyBytes>,
    reference: Bound<'py, PyBytes>,
    alignments: Bound<'py, PyBytes>,
}

fn same_length(name: &str, n: usize, expected: usize, of: &str) -> Result<(), Failure> {
    if n != expected {
        return Err(format!("argument `{name}` has {n} rows, `{of}` has {expected}"));
    }
    Ok(())
}

/// Time tags from their float64 seconds and optional trailing parts (`Time::new(hi).offset(lo)`,
/// exact for the parts the CSV writers write).
fn times(name: &str, hi: &[u8], lo: Option<&[u8]>) -> Result<Vec<Time<f64>>, Failure> {
    let hi = floats(name, hi)?;
    match lo {
        None => Ok(hi.into_iter().map(Time::new).collect()),
        Some(lo) => {
            let lo_name = format!("{name}_lo");
            let lo = floats(&lo_name, lo)?;
            same_length(&lo_name, lo.len(), hi.len(), name)?;
            Ok(hi.into_iter().zip(lo).map(|(h, l)| Time::new(h).offset(l)).collect())
        }
    }
}

/// Gyro samples from arrays (`gyro_*` arguments), checked by `io::gyro_from_samples`.
pub(crate) fn gyro_samples(
    index: Option<&[u8]>,
    time: &[u8],
    time_lo: Option<&[u8]>,
    rotation: Option<&[u8]>,
    increment: Option<&[u8]>,
) -> Result<Vec<GyroSample3<f64>>, Failure> {
    let time = times("gyro_time", time, time_lo)?;
    let n = time.len();
    let index = match index {
        Some(b) => {
            let i = ints("gyro_index", b)?;
            same_length("gyro_index", i.len(), n, "gyro_time")?;
            i
        }
        None => (0..n as i64).collect(),
    };
    let rotations: Vec<UnitQuaternion<f64>> = match (rotation, increment) {
        (Some(r), None) => {
            let r = rows::<4>("gyro_rotation", r)?;
            same_length("gyro_rotation", r.len(), n, "gyro_time")?;
            // Unchecked here: `gyro_from_samples` checks the norm of each (to √ε) below.
            r.iter().map(|q| Unit::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]))).collect()
        }
        (None, Some(d)) => {
            let d = rows::<3>("gyro_increment", d)?;
            same_length("gyro_increment", d.len(), n, "gyro_time")?;
            // R_0 = I, R_k = exp(−φ_k) · R_{k−1} (`io::rotation_increment`: a body turning
            // by φ has the passive increment exp(−φ)); the first row is not used.
            let mut r = UnitQuaternion::identity();
            let mut out = Vec::with_capacity(n);
            for (k, phi) in d.iter().enumerate() {
                if k > 0 {
                    let v = vector3(&format!("argument `gyro_increment[{k}]`"), *phi)?;
                    r = UnitQuaternion::from_scaled_axis(-v) * r;
                }
                out.push(r);
            }
            out
        }
        _ => return Err("give exactly one of the arguments `gyro_rotation` and `gyro_increment`".into()),
    };
    let samples = index.iter().zip(time).zip(rotations).map(|((&index, time), rotation)| GyroSample3 {
        index,
        time,
        rotation,
    });
    gyro_from_samples(samples).map_err(|e| format!("gyro samples: {e}"))
}

/// The star-observation arrays (`star_time`, `star_time_lo`, `tracker`, `star`, `measured`,
/// `reference`).
pub(crate) struct StarArrays<'a> {
    pub time: &'a [u8],
    pub time_lo: Option<&'a [u8]>,
    pub tracker: &'a [u8],
    pub star: &'a [u8],
    pub measured: &'a [u8],
    pub reference: &'a [u8],
}

/// Star observations from arrays, checked by `io::observations_from` for `trackers` trackers.
pub(crate) fn star_observations(
    a: &StarArrays<'_>,
    trackers: usize,
) -> Result<Vec<StarObservation<f64>>, Failure> {
    let star_time = times("star_time", a.time, a.time_lo)?;
    let m_obs = star_time.len();
    let tracker = ids("tracker", a.tracker)?;
    let star = ids("star", a.star)?;
    let measured = rows::<3>("measured", a.measured)?;
    let reference = rows::<3>("reference", a.reference)?;
    same_length("tracker", tracker.len(), m_obs, "star_time")?;
    same_length("star", star.len(), m_obs, "star_time")?;
    same_length("measured", measured.len(), m_obs, "star_time")?;
    same_length("reference", reference.len(), m_obs, "star_time")?;
    let v = |x: &[f64; 3]| Unit::new_unchecked(Vector3::new(x[0], x[1], x[2]));
    let obs = (0..m_obs).map(|i| StarObservation {
        time: star_time[i],
        tracker: tracker[i],
        star: star[i],
        // Unchecked here: `observations_from` checks the norms (to √ε) and renormalises.
        measured: v(&measured[i]),
        reference: v(&reference[i]),
    });
    observations_from(obs, trackers).map_err(|e| format!("star observations: {e}"))
}

impl Raw<'_> {
    fn data(&self, m: Propagation) -> Result<Data, Failure> {
        let b = |x: &Option<Bound<'_, PyBytes>>| x.as_ref().map(|x| x.as_bytes().to_vec());
        let (index, lo, rot, inc) =
            (b(&self.gyro_index), b(&self.gyro_time_lo), b(&self.gyro_rotation), b(&self.gyro_increment));
        let gyro = gyro_samples(
            index.as_deref(),
            self.gyro_time.as_bytes(),
            lo.as_deref(),
            rot.as_deref(),
            inc.as_deref(),
        )?;
        let alignments = rows::<4>("alignments", self.alignments.as_bytes())?
            .into_iter()
            .enumerate()
            .map(|(j, q)| unit_quaternion(&format!("argument `alignments[{j}]`"), q))
            .collect::<Result<Vec<_>, _>>()?;
        let star_lo = b(&self.star_time_lo);
        let arrays = StarArrays {
            time: self.star_time.as_bytes(),
            time_lo: star_lo.as_deref(),
            tracker: self.tracker.as_bytes(),
            star: self.star.as_bytes(),
            measured: self.measured.as_bytes(),
            reference: self.reference.as_bytes(),
        };
        let observations = star_observations(&arrays, alignments.len())?;
        if let Some(t) = self.gyro_epoch
            && !t.is_finite()
        {
            return Err(format!("argument `gyro_epoch` must be finite, got {t}"));
        }
        Ok(Data { gyro, observations, alignments, mode: m, gyro_epoch: self.gyro_epoch })
    }
}

/// The initial attitude and bias of either estimator.
fn start(attitude: [f64; 4], bias: [f64; 3]) -> Result<(UnitQuaternion<f64>, Vector3<f64>), Failure> {
    Ok((unit_quaternion("argument `initial_attitude`", attitude)?, vector3("argument `initial_bias`", bias)?))
}

fn linear_mode(name: &str) -> Result<Propagation, Failure> {
    let m = mode(name)?;
    if !m.is_linear() {
        return Err(format!(
            "argument `mode` must be `interpolate` or `extrapolate` for the estimators, got `{name}`"
        ));
    }
    Ok(m)
}

/// Per-tracker statistics into `out` under `prefix`: `std_arcsec`, `mean_arcsec`, `rms_arcsec`
/// (K×2 nested lists, NaN for a tracker without residual) and `count` (K).
fn put_statistics(out: &Bound<'_, PyDict>, prefix: &str, s: &[ResidualSummary<f64>]) -> PyResult<()> {
    let col = |f: &dyn Fn(&pseudonoise::Statistics<f64>) -> f64| -> Vec<[f64; 2]> {
        s.iter()
            .map(|r| {
                let a = |i: usize| r.focal_plane[i].statistics().map_or(f64::NAN, |x| f(&x));
                [a(0), a(1)]
            })
            .collect()
    };
    out.set_item(format!("{prefix}std_arcsec"), col(&|x| x.std))?;
    out.set_item(format!("{prefix}mean_arcsec"), col(&|x| x.mean))?;
    out.set_item(format!("{prefix}rms_arcsec"), col(&|x| x.rms))?;
    out.set_item(format!("{prefix}count"), s.iter().map(|r| r.focal_plane[0].count()).collect::<Vec<u64>>())?;
    Ok(())
}

fn matrix(m: &Matrix6<f64>) -> Vec<f64> {
    // Row-major, as numpy reshapes it.
    (0..6).flat_map(|i| (0..6).map(move |j| m[(i, j)])).collect()
}

/// The native `bls`: see `pseudonoise/__init__.pyi`.
#[pyfunction]
#[pyo3(signature = (raw, mode_name, initial_attitude, initial_bias, noise_arcsec, estimate_bias, epoch, max_iterations))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bls_raw<'py>(
    py: Python<'py>,
    raw: Raw<'py>,
    mode_name: &str,
    initial_attitude: [f64; 4],
    initial_bias: [f64; 3],
    noise_arcsec: f64,
    estimate_bias: bool,
    epoch: Option<f64>,
    max_iterations: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    // The arrays are read with the GIL held (they are Python bytes), the estimation runs without.
    let data = guarded(|| raw.data(linear_mode(mode_name)?)).map_err(raise)?;
    let sol = py
        .detach(|| {
            guarded(|| {
                let problem = data.problem()?;
                let (q0, b0) = start(initial_attitude, initial_bias)?;
                let noise = MeasurementNoise::new(noise_arcsec)
                    .map_err(|e| format!("argument `noise_arcsec`: {e}"))?;
                let mut bls = Bls::new(noise).with_bias(estimate_bias);
                if let Some(t) = epoch {
                    if !t.is_finite() {
                        return Err(format!("argument `epoch` must be finite, got {t}"));
                    }
                    bls = bls.with_epoch(Time::new(t));
                }
                if let Some(n) = max_iterations {
                    if n == 0 {
                        return Err("argument `max_iterations` must be at least 1".into());
                    }
                    bls = bls.with_max_iterations(n);
                }
                bls.solve(&problem, q0, b0).map_err(|e| format!("bls: {e}"))
            })
        })
        .map_err(raise)?;
    let d = PyDict::new(py);
    d.set_item("epoch", sol.epoch.value())?;
    d.set_item("attitude", wxyz(&sol.attitude).to_vec())?;
    d.set_item("bias", [sol.bias.x, sol.bias.y, sol.bias.z].to_vec())?;
    d.set_item("covariance", float_array(py, &matrix(&sol.covariance))?)?;
    d.set_item("iterations", sol.iterations)?;
    d.set_item("condition", sol.condition)?;
    d.set_item("parameters", sol.parameters)?;
    put_residuals(py, &d, "", &sol.residuals)?;
    put_statistics(&d, "", &sol.statistics)?;
    Ok(d)
}

/// The native `mekf`: see `pseudonoise/__init__.pyi`.
#[pyfunction]
#[pyo3(signature = (raw, mode_name, initial_attitude, initial_bias, noise_arcsec, arw, rrw,
    initial_sigma_arcsec, initial_bias_sigma, window_s, update_iterations))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn mekf_raw<'py>(
    py: Python<'py>,
    raw: Raw<'py>,
    mode_name: &str,
    initial_attitude: [f64; 4],
    initial_bias: [f64; 3],
    noise_arcsec: Vec<f64>,
    arw: Option<f64>,
    rrw: Option<f64>,
    initial_sigma_arcsec: Option<f64>,
    initial_bias_sigma: Option<f64>,
    window_s: Option<f64>,
    update_iterations: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let data = guarded(|| raw.data(linear_mode(mode_name)?)).map_err(raise)?;
    let (out, window) = py
        .detach(|| {
            guarded(|| {
                let problem = data.problem()?;
                let (q0, b0) = start(initial_attitude, initial_bias)?;
                // One σ for every tracker axis, or a K×2 table.
                let sigmas = noise_arcsec;
                let k = data.alignments.len();
                let sigmas: Vec<f64> = match sigmas.len() {
                    1 => vec![sigmas[0]; 2 * k],
                    n if n == 2 * k => sigmas,
                    n => {
                        return Err(format!(
                            "argument `noise_arcsec` must be one number or {k}×2 (tracker, axis), got {n} numbers"
                        ));
                    }
                };
                let noise = sigmas
                    .iter()
                    .map(|&s| MeasurementNoise::new(s).map_err(|e| format!("argument `noise_arcsec`: {e}")))
                    .collect::<Result<Vec<_>, _>>()?;
                let axes: Vec<[MeasurementNoise<f64>; 2]> = noise.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
                let d = ProcessNoise::<f64>::default();
                let q = ProcessNoise::new(arw.unwrap_or(d.angle_random_walk()), rrw.unwrap_or(d.rate_random_walk()))
                    .map_err(|e| format!("argument `arw` or `rrw`: {e}"))?;
                let mut f = Mekf::new(axes[0][0], q);
                if initial_sigma_arcsec.is_some() || initial_bias_sigma.is_some() {
                    let (a, b) = f.initial_sigmas();
                    let a = initial_sigma_arcsec.map_or(a, |s| s / ARCSEC_PER_RAD);
                    f = f
                        .with_initial_sigmas(a, initial_bias_sigma.unwrap_or(b))
                        .map_err(|e| format!("argument `initial_sigma_arcsec` or `initial_bias_sigma`: {e}"))?;
                }
                if let Some(w) = window_s {
                    f = f.with_convergence_window(w).map_err(|e| format!("argument `window_s`: {e}"))?;
                }
                if let Some(n) = update_iterations {
                    if n == 0 {
                        return Err("argument `update_iterations` must be at least 1".into());
                    }
                    f = f.with_update_iterations(n);
                }
                let out = f.run_with_axis_noise(&problem, &axes, q0, b0).map_err(|e| format!("ekf: {e}"))?;
                let from = problem.first_time().offset(f.convergence_window());
                Ok((out, from))
            })
        })
        .map_err(raise)?;
    let d = PyDict::new(py);
    let s = &out.states;
    d.set_item("time", float_array(py, &s.iter().map(|x| x.time.value()).collect::<Vec<_>>())?)?;
    d.set_item("attitude", row_array(py, &s.iter().map(|x| wxyz(&x.attitude)).collect::<Vec<_>>())?)?;
    d.set_item(
        "bias",
        row_array(py, &s.iter().map(|x| [x.bias.x, x.bias.y, x.bias.z]).collect::<Vec<_>>())?,
    )?;
    d.set_item(
        "covariance",
        float_array(py, &s.iter().flat_map(|x| matrix(&x.covariance)).collect::<Vec<_>>())?,
    )?;
    d.set_item("window_start", window.value())?;
    put_residuals(py, &d, "pre_", &out.pre_update)?;
    put_residuals(py, &d, "post_", &out.post_update)?;
    put_statistics(&d, "pre_", &out.pre_update_statistics)?;
    put_statistics(&d, "post_", &out.post_update_statistics)?;
    Ok(d)
}
