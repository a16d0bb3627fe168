//! The paper's 3-axis two-tracker run ("Simulations"), summarised as the `three_axis` example
//! prints it: the same configuration and statistics, through the public API.
//!
//! θ(t) = A sin(ωt) about body x on the identity base attitude; an exact 3-axis gyro every
//! C·P seconds from t₀ (P = 1/F, t₀ the first t ≥ 0 where ωt equals the rate phase), reference
//! epoch t₀; the two `paper_trackers` (boresights body y and z, five stars within 3° each, 8°
//! half field of view) exposing at t = 0, Δ, 2Δ, … below H hours. Estimators as the example's
//! `--estimator`: none (the gyro-propagated attitude from the truth at t₀), bls (post-fit
//! residuals of batch least squares for attitude and bias) or ekf (the MEKF's pre-update
//! residuals from t = 200 s on), both started 100″ off the truth about (1, −2, 2)/3 with a zero
//! bias and the library's default tuning and 1″ measurement noise.

use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, ProcessNoise, SimulatedData, summarize};
use pseudonoise::nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, Gyro3, GyroPropagated, SingleAxisOscillation, StarResidual, StarTracker, paper_trackers,
    star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};

use crate::error::{Failure, finite, guard, non_null, read, write};
use crate::residual::mode;

/// Estimator: none, the gyro-propagated attitude from the truth at the first gyro sample.
pub const PN_ESTIMATOR_NONE: i32 = 0;
/// Estimator: batch least squares (attitude and gyro bias), post-fit residuals.
pub const PN_ESTIMATOR_BLS: i32 = 1;
/// Estimator: the multiplicative EKF, pre-update residuals after its 200 s convergence window.
pub const PN_ESTIMATOR_EKF: i32 = 2;

/// Configuration of [`pn_three_axis_run`] (the `three_axis` example's flags of the same names).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnThreeAxisConfig {
    /// Vibration amplitude, arcsec (≥ 1e-6, < 324000).
    pub amplitude_arcsec: f64,
    /// Vibration frequency, Hz (> 0).
    pub frequency_hz: f64,
    /// Gyro interval in vibration periods (> 0).
    pub rate_cadence: f64,
    /// Vibration phase at the first gyro sample, degrees.
    pub rate_phase_deg: f64,
    /// Tracker exposure interval, s (> 0).
    pub star_interval_s: f64,
    /// Length of the run, hours (> 0).
    pub hours: f64,
    /// `PN_MODE_INTERPOLATE` or `PN_MODE_EXTRAPOLATE`.
    pub mode: i32,
    /// `PN_ESTIMATOR_NONE`, `PN_ESTIMATOR_BLS` or `PN_ESTIMATOR_EKF`.
    pub estimator: i32,
}

/// One tracker's residual statistics (arcsec; std about the mean with n − 1).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnTrackerSummary {
    /// Std of the focal-plane angles x and y.
    pub std_arcsec: [f64; 2],
    /// Mean of the focal-plane angles x and y.
    pub mean_arcsec: [f64; 2],
    /// Number of star residuals.
    pub count: u64,
}

/// The run's summary, as the `three_axis` example prints it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnThreeAxisSummary {
    /// Trackers 0 (boresight body y) and 1 (boresight body z).
    pub trackers: [PnTrackerSummary; 2],
    /// r: mean over trackers of the perturbed axis's std divided by the amplitude.
    pub perturbed_std_over_amplitude: f64,
    /// q: largest ratio over trackers of the other axis's std to the perturbed one's.
    pub offaxis_ratio: f64,
}

const DEG: f64 = std::f64::consts::PI / 180.0;
const HALF_FOV: f64 = 8.0 * DEG;
const SPREAD: f64 = 3.0 * DEG;
const START_ERROR_ARCSEC: f64 = 100.0;
/// Limits of the `three_axis` example: the run's length, and the estimators' data in memory.
const MAX_EXPOSURES: u64 = 200_000_000;
const MAX_ESTIMATED_EXPOSURES: u64 = 500_000;
const MAX_ESTIMATED_GYRO_SAMPLES: f64 = 5e6;

/// Number of exposures t = jΔ strictly below `end`.
fn exposures(end: f64, interval: f64) -> Result<u64, Failure> {
    let estimate = (end / interval).ceil();
    if estimate.is_nan() || estimate > MAX_EXPOSURES as f64 {
        return Err(Failure::invalid(format!(
            "{estimate} exposures requested, at most {MAX_EXPOSURES} supported"
        )));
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

struct Stats {
    summary: PnTrackerSummary,
    perturbed: usize,
}

fn perturbed_axis(tracker: &StarTracker<f64, [Unit<Vector3<f64>>; 5]>) -> usize {
    let gain = tracker.focal_plane_motion(&Vector3::x_axis());
    if gain.x.abs() > gain.y.abs() { 0 } else { 1 }
}

pub(crate) fn run(cfg: &PnThreeAxisConfig) -> Result<PnThreeAxisSummary, Failure> {
    let amplitude = finite("config.amplitude_arcsec", cfg.amplitude_arcsec)?;
    let frequency = finite("config.frequency_hz", cfg.frequency_hz)?;
    let cadence = finite("config.rate_cadence", cfg.rate_cadence)?;
    let phase = finite("config.rate_phase_deg", cfg.rate_phase_deg)?;
    let interval = finite("config.star_interval_s", cfg.star_interval_s)?;
    let hours = finite("config.hours", cfg.hours)?;
    let m = mode(cfg.mode)?;
    if !(1e-6..324_000.0).contains(&amplitude) {
        return Err(Failure::invalid(format!(
            "argument `config.amplitude_arcsec` must be at least 1e-6 and below 324000 (90°), got {amplitude}"
        )));
    }
    for (name, x) in [("rate_cadence", cadence), ("star_interval_s", interval), ("hours", hours)] {
        if x <= 0.0 {
            return Err(Failure::invalid(format!("argument `config.{name}` must be positive, got {x}")));
        }
    }
    if ![PN_ESTIMATOR_NONE, PN_ESTIMATOR_BLS, PN_ESTIMATOR_EKF].contains(&cfg.estimator) {
        return Err(Failure::invalid(format!(
            "argument `config.estimator` must be PN_ESTIMATOR_NONE (0), _BLS (1) or _EKF (2), got {}",
            cfg.estimator
        )));
    }
    let e = |e: pseudonoise::three_axis::ThreeAxisError| Failure::invalid(e);
    let vibration = Sinusoid::new(amplitude / ARCSEC_PER_RAD, frequency, 0.0).map_err(Failure::invalid)?;
    let base = UnitQuaternion::identity();
    let axis = Vector3::x_axis();
    let motion = SingleAxisOscillation::new(base, axis.into_inner(), vibration).map_err(e)?;
    let end = hours * 3600.0;
    let n = exposures(end, interval)?;
    let t0 = phase.rem_euclid(360.0) / 360.0 * vibration.period();
    let gyro_interval = cadence * vibration.period();
    let gyro_samples = (end + t0) / gyro_interval;
    if gyro_samples.is_nan() || gyro_samples >= 2f64.powi(52) {
        return Err(Failure::invalid(format!(
            "rate cadence {cadence:?} is too small for a {hours:?} h span"
        )));
    }
    let gyro = Gyro3::ideal(Schedule::new(t0, gyro_interval).map_err(Failure::invalid)?)
        .with_reference(t0)
        .map_err(e)?;
    let stars = Schedule::new(0.0, interval).map_err(Failure::invalid)?;
    let trackers = paper_trackers(&base, &axis.into_inner(), stars, HALF_FOV, SPREAD).map_err(e)?;
    let stats: Vec<Stats> = if cfg.estimator == PN_ESTIMATOR_NONE {
        let mut out = Vec::with_capacity(2);
        for t in &trackers {
            let estimate = GyroPropagated::exact(&motion, gyro, m);
            let s = star_residuals(&motion, t, estimate, Span::first(n)).map_err(e)?.summary();
            let (Some(x), Some(y)) = (s.focal_plane[0].statistics(), s.focal_plane[1].statistics()) else {
                return Err(Failure::failed(format!("tracker {} observed no star", t.id())));
            };
            out.push(Stats {
                summary: PnTrackerSummary {
                    std_arcsec: [x.std, y.std],
                    mean_arcsec: [x.mean, y.mean],
                    count: s.count(),
                },
                perturbed: perturbed_axis(t),
            });
        }
        out
    } else {
        if n > MAX_ESTIMATED_EXPOSURES || gyro_samples > MAX_ESTIMATED_GYRO_SAMPLES {
            return Err(Failure::invalid(format!(
                "the estimators hold all data in memory: at most {MAX_ESTIMATED_EXPOSURES} exposures and \
                 {MAX_ESTIMATED_GYRO_SAMPLES:e} gyro samples, got {n} and {gyro_samples:.0}"
            )));
        }
        estimated(cfg.estimator, &motion, &gyro, &trackers, n, m)?
    };
    let mut ratio_sum = 0.0;
    let mut offaxis: f64 = 0.0;
    for s in &stats {
        let (p, o) = (s.perturbed, 1 - s.perturbed);
        ratio_sum += s.summary.std_arcsec[p] / amplitude;
        let q = if s.summary.std_arcsec[p] > 0.0 {
            s.summary.std_arcsec[o] / s.summary.std_arcsec[p]
        } else {
            0.0
        };
        offaxis = offaxis.max(q);
    }
    Ok(PnThreeAxisSummary {
        trackers: [stats[0].summary, stats[1].summary],
        perturbed_std_over_amplitude: ratio_sum / stats.len() as f64,
        offaxis_ratio: offaxis,
    })
}

fn estimated(
    estimator: i32,
    motion: &SingleAxisOscillation<f64, Sinusoid<f64>>,
    gyro: &Gyro3<f64>,
    trackers: &[StarTracker<f64, [Unit<Vector3<f64>>; 5]>; 2],
    n: u64,
    m: Propagation,
) -> Result<Vec<Stats>, Failure> {
    let data = SimulatedData::from_gyro3(motion, gyro, trackers, Span::first(n)).map_err(Failure::invalid)?;
    let problem = data.problem(m).map_err(Failure::invalid)?;
    let t_first = trackers[0].schedule().tag(0);
    let t_first =
        if trackers[1].schedule().tag(0).le(t_first) { trackers[1].schedule().tag(0) } else { t_first };
    let skew = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let start = UnitQuaternion::from_scaled_axis(skew * (START_ERROR_ARCSEC / ARCSEC_PER_RAD))
        * pseudonoise::three_axis::AttitudeMotion::attitude(motion, t_first);
    let noise = MeasurementNoise::default();
    let residuals: Vec<StarResidual<f64>> = if estimator == PN_ESTIMATOR_BLS {
        Bls::new(noise)
            .with_bias(true)
            .solve(&problem, start, Vector3::zeros())
            .map_err(|e| Failure::failed(format!("bls: {e}")))?
            .residuals
    } else {
        let f = Mekf::new(noise, ProcessNoise::default());
        let out =
            f.run(&problem, start, Vector3::zeros()).map_err(|e| Failure::failed(format!("ekf: {e}")))?;
        let from = problem.first_time().offset(f.convergence_window());
        out.pre_update.into_iter().filter(|r| from.le(r.observation.time)).collect()
    };
    let summaries = summarize(&residuals, trackers.len(), None);
    let mut out = Vec::with_capacity(2);
    for (t, s) in trackers.iter().zip(&summaries) {
        let (Some(x), Some(y)) = (s.focal_plane[0].statistics(), s.focal_plane[1].statistics()) else {
            return Err(Failure::failed(format!(
                "tracker {} has no residual (for the EKF: none after its 200 s convergence window)",
                t.id()
            )));
        };
        out.push(Stats {
            summary: PnTrackerSummary {
                std_arcsec: [x.std, y.std],
                mean_arcsec: [x.mean, y.mean],
                count: x.count,
            },
            perturbed: perturbed_axis(t),
        });
    }
    Ok(out)
}

/// Runs the paper's 3-axis two-tracker simulation for `*config` and writes its summary to
/// `*out` (the `three_axis` example's JSON numbers). Runs with an estimator hold their data in
/// memory and are limited to 500 000 exposures and 5·10⁶ gyro samples (`PN_ERR_INVALID`).
///
/// # Safety
/// `config` and `out` are null or valid, aligned pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_three_axis_run(
    config: *const PnThreeAxisConfig,
    out: *mut PnThreeAxisSummary,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: null or valid per the function's contract.
        let cfg = unsafe { read("config", config) }?;
        let summary = run(&cfg)?;
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, summary) }
    })
}
