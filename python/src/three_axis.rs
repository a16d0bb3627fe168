//! The paper's 3-axis two-tracker run ("Simulations", Figures 9 and 10) with each estimator, as
//! the `three_axis` example runs it (`examples/three_axis.rs`, `examples/common/estimate3.rs`):
//! the same configuration, the same statistics, through the public API.
//!
//! θ(t) = A sin(ωt) about body x on the identity base attitude; an exact 3-axis gyro every C·P
//! seconds from t₀ (P = 1/F, t₀ the first t ≥ 0 where ωt equals the rate phase), reference epoch
//! t₀; the two `paper_trackers` (boresights body y and z, five stars within 3° each, 8° half field
//! of view) exposing at t = 0, Δ, 2Δ, … below H hours, with optional white noise. Estimators:
//! none (the gyro-propagated attitude from the truth at t₀), bls (post-fit residuals of batch
//! least squares for attitude and bias) or ekf (the MEKF's pre-update residuals from t = 200 s
//! on), both started 100″ off the truth about (1, −2, 2)/3 with a zero bias, library default
//! tuning, measurement noise the star noise when positive, else 1″.

use pseudonoise::analytic::{Verdict, Window};
use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, ProcessNoise, SimulatedData, summarize};
use pseudonoise::nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, AttitudeMotion, Gyro3, GyroPropagated, ResidualSummary, SingleAxisOscillation,
    StarResidual, StarTracker, paper_trackers, predict_star_tracker, star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{int_array, put_residuals, row_array, seconds, wxyz};
use crate::{Failure, float_array, guarded, mode, raise};

const DEG: f64 = std::f64::consts::PI / 180.0;
const HALF_FOV: f64 = 8.0 * DEG;
const SPREAD: f64 = 3.0 * DEG;
const START_ERROR_ARCSEC: f64 = 100.0;
/// The `three_axis` example's limits: the run's length, and the estimators' data in memory.
const MAX_EXPOSURES: u64 = 200_000_000;
const MAX_ESTIMATED_EXPOSURES: u64 = 500_000;
const MAX_ESTIMATED_GYRO_SAMPLES: f64 = 5e6;
/// With `residuals=True` or `data=True` all residuals are held in memory (10 per exposure, 40
/// bytes each): at most this many exposures (0.4 GB).
const MAX_ARRAY_EXPOSURES: u64 = 1_000_000;

/// The run's settings (the `three_axis` example's flags of the same names).
pub(crate) struct Config {
    pub rate_cadence: f64,
    pub mode: Propagation,
    pub estimator: Estimator,
    pub hours: f64,
    pub star_interval_s: f64,
    pub amplitude_arcsec: f64,
    pub frequency_hz: f64,
    pub rate_phase_deg: f64,
    pub star_noise_arcsec: f64,
    pub seed: u64,
    pub residuals: bool,
    pub data: bool,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Estimator {
    None,
    Bls,
    Ekf,
}

type Tracker = StarTracker<f64, [Unit<Vector3<f64>>; 5]>;
type Motion = SingleAxisOscillation<f64, Sinusoid<f64>>;
/// The true attitude at each exposure.
type Truth = Vec<(Time<f64>, UnitQuaternion<f64>)>;

/// Number of exposures t = jΔ strictly below `end` (as the example counts them).
fn exposures(end: f64, interval: f64) -> Result<u64, Failure> {
    let estimate = (end / interval).ceil();
    if estimate.is_nan() || estimate > MAX_EXPOSURES as f64 {
        return Err(format!("{estimate} exposures requested, at most {MAX_EXPOSURES} supported"));
    }
    let below = |j: u64| Time::on_grid(0.0, interval, j as i64).value() < end;
    let mut n = estimate as u64;
    while n > 0 && !below(n - 1) {
        n -= 1;
    }
    while below(n) {
        n += 1;
    }
    Ok(n.max(1))
}

fn perturbed_axis(tracker: &Tracker) -> usize {
    let gain = tracker.focal_plane_motion(&Vector3::x_axis());
    if gain.x.abs() > gain.y.abs() { 0 } else { 1 }
}

/// What a run produces, before it is turned into Python objects.
pub(crate) struct Outcome {
    pub summaries: Vec<ResidualSummary<f64>>,
    pub perturbed: Vec<usize>,
    /// Per tracker: predicted std and mean per focal-plane axis (arcsec).
    pub predicted: Vec<([f64; 2], [f64; 2])>,
    /// The 1-D prediction of the rotation angle about body x: std, mean (arcsec), rate verdict.
    pub rotation: (f64, f64, Verdict),
    pub residuals: Option<Vec<StarResidual<f64>>>,
    pub data: Option<(SimulatedData<f64>, Truth)>,
}

fn check(cfg: &Config) -> Result<(), Failure> {
    for (name, v) in [
        ("rate_cadence", cfg.rate_cadence),
        ("hours", cfg.hours),
        ("star_interval_s", cfg.star_interval_s),
        ("amplitude_arcsec", cfg.amplitude_arcsec),
        ("frequency_hz", cfg.frequency_hz),
        ("rate_phase_deg", cfg.rate_phase_deg),
        ("star_noise_arcsec", cfg.star_noise_arcsec),
    ] {
        if !v.is_finite() {
            return Err(format!("argument `{name}` must be finite, got {v}"));
        }
    }
    for (name, v) in [
        ("rate_cadence", cfg.rate_cadence),
        ("hours", cfg.hours),
        ("star_interval_s", cfg.star_interval_s),
        ("frequency_hz", cfg.frequency_hz),
    ] {
        if v <= 0.0 {
            return Err(format!("argument `{name}` must be positive, got {v}"));
        }
    }
    // Unit vectors resolve directions to ~1e-16 rad ≈ 2e-11″, and consecutive gyro samples may
    // differ by up to 2A, which must stay below π (the example's limits).
    if !(1e-6..324_000.0).contains(&cfg.amplitude_arcsec) {
        return Err(format!(
            "argument `amplitude_arcsec` must be at least 1e-6 and below 324000 (90°), got {}",
            cfg.amplitude_arcsec
        ));
    }
    if cfg.star_noise_arcsec < 0.0 {
        return Err(format!(
            "argument `star_noise_arcsec` must not be negative, got {}",
            cfg.star_noise_arcsec
        ));
    }
    Ok(())
}

pub(crate) fn run(cfg: &Config) -> Result<Outcome, Failure> {
    check(cfg)?;
    let e = |e: pseudonoise::three_axis::ThreeAxisError| e.to_string();
    let vibration = Sinusoid::new(cfg.amplitude_arcsec / ARCSEC_PER_RAD, cfg.frequency_hz, 0.0)
        .map_err(|e| e.to_string())?;
    let base = UnitQuaternion::identity();
    let axis = Vector3::x_axis();
    let motion = SingleAxisOscillation::new(base, axis.into_inner(), vibration).map_err(e)?;
    let end = cfg.hours * 3600.0;
    let n = exposures(end, cfg.star_interval_s)?;
    let t0 = cfg.rate_phase_deg.rem_euclid(360.0) / 360.0 * vibration.period();
    let gyro_interval = cfg.rate_cadence * vibration.period();
    let gyro_samples = (end + t0) / gyro_interval;
    if gyro_samples.is_nan() || gyro_samples >= 2f64.powi(52) {
        return Err(format!(
            "argument `rate_cadence`: {:?} is too small for a {:?} h span",
            cfg.rate_cadence, cfg.hours
        ));
    }
    let in_memory = cfg.estimator != Estimator::None || cfg.data;
    if in_memory && (n > MAX_ESTIMATED_EXPOSURES || gyro_samples > MAX_ESTIMATED_GYRO_SAMPLES) {
        return Err(format!(
            "the estimators (and `data=True`) hold all data in memory: at most {MAX_ESTIMATED_EXPOSURES} \
             exposures and {MAX_ESTIMATED_GYRO_SAMPLES:e} gyro samples, got {n} and {gyro_samples:.0}"
        ));
    }
    if cfg.residuals && n > MAX_ARRAY_EXPOSURES {
        return Err(format!(
            "argument `residuals`: at most {MAX_ARRAY_EXPOSURES} exposures with `residuals=True`, got {n} \
             (the statistics alone take up to {MAX_EXPOSURES})"
        ));
    }
    let gyro = Gyro3::ideal(Schedule::new(t0, gyro_interval).map_err(|e| format!("gyro schedule: {e}"))?)
        .with_reference(t0)
        .map_err(e)?;
    let stars = Schedule::new(0.0, cfg.star_interval_s).map_err(|e| format!("star schedule: {e}"))?;
    let mut trackers = Vec::with_capacity(2);
    for t in paper_trackers(&base, &axis.into_inner(), stars, HALF_FOV, SPREAD).map_err(e)? {
        trackers.push(t.with_noise_arcsec(cfg.star_noise_arcsec, cfg.seed).map_err(e)?);
    }
    let mut predicted = Vec::with_capacity(2);
    let mut rotation = (f64::NAN, f64::NAN, Verdict::None);
    for t in &trackers {
        let p = predict_star_tracker(&motion, gyro.schedule(), cfg.mode, Window::Duration(end), t)
            .map_err(|e| format!("prediction for tracker {}: {e}", t.id()))?;
        predicted.push(([p.std_arcsec.x, p.std_arcsec.y], [p.mean_arcsec.x, p.mean_arcsec.y]));
        let verdict = p.pseudonoise.rate_resonance.map_or(Verdict::None, |r| r.verdict());
        rotation = (p.pseudonoise.std * ARCSEC_PER_RAD, p.pseudonoise.mean * ARCSEC_PER_RAD, verdict);
    }
    let perturbed = trackers.iter().map(perturbed_axis).collect();
    let data = if in_memory {
        let d = SimulatedData::from_gyro3(&motion, &gyro, &trackers, Span::first(n))
            .map_err(|e| format!("estimation data: {e}"))?;
        let truth: Truth = (0..n)
            .map(|j| {
                let t = Time::on_grid(0.0, cfg.star_interval_s, j as i64);
                (t, motion.attitude(t))
            })
            .collect();
        Some((d, truth))
    } else {
        None
    };
    let (summaries, residuals) = match cfg.estimator {
        Estimator::None => {
            let mut summaries = Vec::with_capacity(2);
            let mut all = cfg.residuals.then(Vec::new);
            for t in &trackers {
                let estimate = GyroPropagated::exact(&motion, gyro, cfg.mode);
                let stream = star_residuals(&motion, t, estimate, Span::first(n)).map_err(e)?;
                match &mut all {
                    None => summaries.push(stream.summary()),
                    Some(all) => {
                        let mine: Vec<StarResidual<f64>> = stream.collect();
                        summaries.push(summarize(&mine, trackers.len(), None).swap_remove(t.id()));
                        all.extend(mine);
                    }
                }
            }
            (summaries, all)
        }
        kind => {
            let (simulated, truth) = data.as_ref().ok_or("internal error: no data")?;
            let r = estimated(kind, cfg, &motion, simulated, truth)?;
            let s = summarize(&r, trackers.len(), None);
            (s, cfg.residuals.then_some(r))
        }
    };
    for (t, s) in trackers.iter().zip(&summaries) {
        if s.focal_plane[0].statistics().is_none() {
            return Err(match cfg.estimator {
                Estimator::Ekf => format!(
                    "tracker {} has no residual after the EKF's 200 s convergence window (`hours` {:?} is \
                     too short)",
                    t.id(),
                    cfg.hours
                ),
                _ => format!("tracker {} observed no star", t.id()),
            });
        }
    }
    Ok(Outcome {
        summaries,
        perturbed,
        predicted,
        rotation,
        residuals,
        data: if cfg.data { data } else { None },
    })
}

/// The estimator's residuals: BLS post-fit, or MEKF pre-update from its convergence window on.
fn estimated(
    kind: Estimator,
    cfg: &Config,
    motion: &Motion,
    data: &SimulatedData<f64>,
    truth: &[(Time<f64>, UnitQuaternion<f64>)],
) -> Result<Vec<StarResidual<f64>>, Failure> {
    let problem = data.problem(cfg.mode).map_err(|e| format!("estimation problem: {e}"))?;
    // The exposures start at t = 0 on both trackers: the truth at the first observation.
    let first = truth.first().map_or_else(|| motion.attitude(problem.first_time()), |t| t.1);
    let skew = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let start = UnitQuaternion::from_scaled_axis(skew * (START_ERROR_ARCSEC / ARCSEC_PER_RAD)) * first;
    let noise = if cfg.star_noise_arcsec > 0.0 {
        MeasurementNoise::new(cfg.star_noise_arcsec).map_err(|e| e.to_string())?
    } else {
        MeasurementNoise::default()
    };
    match kind {
        Estimator::Bls => Ok(Bls::new(noise)
            .with_bias(true)
            .solve(&problem, start, Vector3::zeros())
            .map_err(|e| format!("bls: {e}"))?
            .residuals),
        _ => {
            let f = Mekf::new(noise, ProcessNoise::default());
            let out = f.run(&problem, start, Vector3::zeros()).map_err(|e| format!("ekf: {e}"))?;
            let from = problem.first_time().offset(f.convergence_window());
            Ok(out.pre_update.into_iter().filter(|r| from.le(r.observation.time)).collect())
        }
    }
}

fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::None => "none",
        Verdict::Exact => "exact",
        Verdict::Near => "near",
    }
}

/// The native `three_axis`: a dict of per-tracker statistics (nested lists), the prediction,
/// and on request the residual and data arrays as bytearrays (see `pseudonoise/__init__.py`).
#[pyfunction]
#[pyo3(signature = (rate_cadence, mode_name, estimator, hours, star_interval_s, amplitude_arcsec,
    frequency_hz, rate_phase_deg, star_noise_arcsec, seed, residuals, data))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn three_axis_raw<'py>(
    py: Python<'py>,
    rate_cadence: f64,
    mode_name: &str,
    estimator: &str,
    hours: f64,
    star_interval_s: f64,
    amplitude_arcsec: f64,
    frequency_hz: f64,
    rate_phase_deg: f64,
    star_noise_arcsec: f64,
    seed: u64,
    residuals: bool,
    data: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let m = mode(mode_name).map_err(raise)?;
    if !m.is_linear() {
        return Err(raise(format!(
            "argument `mode` must be `interpolate` or `extrapolate` for the 3-axis run, got `{mode_name}`"
        )));
    }
    let estimator = match estimator {
        "none" => Estimator::None,
        "bls" => Estimator::Bls,
        "ekf" => Estimator::Ekf,
        other => {
            return Err(raise(format!("argument `estimator` must be `none`, `bls` or `ekf`, got `{other}`")));
        }
    };
    let cfg = Config {
        rate_cadence,
        mode: m,
        estimator,
        hours,
        star_interval_s,
        amplitude_arcsec,
        frequency_hz,
        rate_phase_deg,
        star_noise_arcsec,
        seed,
        residuals,
        data,
    };
    let out = py.detach(|| guarded(|| run(&cfg))).map_err(raise)?;
    let d = PyDict::new(py);
    let stat = |f: &dyn Fn(&pseudonoise::Statistics<f64>) -> f64| -> Vec<[f64; 2]> {
        out.summaries
            .iter()
            .map(|s| {
                let a = |i: usize| s.focal_plane[i].statistics().map_or(f64::NAN, |x| f(&x));
                [a(0), a(1)]
            })
            .collect()
    };
    d.set_item("std_arcsec", stat(&|s| s.std))?;
    d.set_item("mean_arcsec", stat(&|s| s.mean))?;
    d.set_item("rms_arcsec", stat(&|s| s.rms))?;
    d.set_item("count", out.summaries.iter().map(|s| s.focal_plane[0].count()).collect::<Vec<u64>>())?;
    d.set_item("perturbed_axis", out.perturbed.clone())?;
    d.set_item("predicted_std_arcsec", out.predicted.iter().map(|p| p.0).collect::<Vec<_>>())?;
    d.set_item("predicted_mean_arcsec", out.predicted.iter().map(|p| p.1).collect::<Vec<_>>())?;
    d.set_item("rotation_std_arcsec", out.rotation.0)?;
    d.set_item("rotation_mean_arcsec", out.rotation.1)?;
    d.set_item("rate_kind", verdict_name(out.rotation.2))?;
    let std = stat(&|s| s.std);
    let mut ratio_sum = 0.0;
    let mut offaxis: f64 = 0.0;
    for (s, &p) in std.iter().zip(&out.perturbed) {
        ratio_sum += s[p] / amplitude_arcsec;
        offaxis = offaxis.max(if s[p] > 0.0 { s[1 - p] / s[p] } else { 0.0 });
    }
    d.set_item("perturbed_std_over_amplitude", ratio_sum / std.len() as f64)?;
    d.set_item("offaxis_ratio", offaxis)?;
    if let Some(r) = &out.residuals {
        put_residuals(py, &d, "", r)?;
    }
    if let Some((sim, truth)) = &out.data {
        let g = PyDict::new(py);
        g.set_item("gyro_index", int_array(py, sim.gyro().iter().map(|s| s.index))?)?;
        g.set_item("gyro_time", float_array(py, &seconds(sim.gyro().iter().map(|s| s.time)))?)?;
        let rot: Vec<[f64; 4]> = sim.gyro().iter().map(|s| wxyz(&s.rotation)).collect();
        g.set_item("gyro_rotation", row_array(py, &rot)?)?;
        g.set_item("gyro_epoch", sim.gyro_epoch().value())?;
        let obs = sim.observations();
        g.set_item("star_time", float_array(py, &seconds(obs.iter().map(|o| o.time)))?)?;
        g.set_item("tracker", int_array(py, obs.iter().map(|o| o.tracker as i64))?)?;
        g.set_item("star", int_array(py, obs.iter().map(|o| o.star as i64))?)?;
        let v = |u: &Unit<Vector3<f64>>| [u.x, u.y, u.z];
        g.set_item("measured", row_array(py, &obs.iter().map(|o| v(&o.measured)).collect::<Vec<_>>())?)?;
        g.set_item("reference", row_array(py, &obs.iter().map(|o| v(&o.reference)).collect::<Vec<_>>())?)?;
        g.set_item("alignments", row_array(py, &sim.alignments().iter().map(wxyz).collect::<Vec<_>>())?)?;
        g.set_item("truth_time", float_array(py, &seconds(truth.iter().map(|t| t.0)))?)?;
        g.set_item("truth_attitude", row_array(py, &truth.iter().map(|t| wxyz(&t.1)).collect::<Vec<_>>())?)?;
        d.set_item("data", g)?;
    }
    Ok(d)
}
