//! `three_axis --export DIR`: the simulated telemetry, the truth, the gyro-propagated attitude and
//! what the data should show, written with `pseudonoise::io` (formats: `docs/formats.md`).
//!
//! Files, each written atomically (temporary file + rename, `plot::write_atomically`):
//! `gyro.csv`, `stars.csv`, `config.csv`, `truth.csv` and `truth.aem` (true attitude at every
//! exposure),
//! `propagated.aem` (gyro-propagated attitude from the exact attitude at the gyro's reference
//! epoch, at the same instants) and `summary.json`.

use super::plot::write_atomically;
use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::analytic::Resonance;
use pseudonoise::io::{
    AemHeader, AxisStatistics, Epoch, FormatError, RunConfig, TrackerConfig, tracker_summary, write_aem,
    write_attitude_csv, write_config_csv, write_gyro_csv, write_stars_csv,
};
use pseudonoise::three_axis::{
    AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation, StarTracker,
    star_residuals,
};
use pseudonoise::{Propagation, Sinusoid, Span, Time};
use serde_json::{Value, json};
use std::path::Path;

/// Everything the export needs from the run.
pub struct Run<'a, C> {
    /// The truth.
    pub motion: &'a SingleAxisOscillation<f64, Sinusoid<f64>>,
    /// The gyro.
    pub gyro: &'a Gyro3<f64>,
    /// The trackers (id = position).
    pub trackers: &'a [StarTracker<f64, C>],
    /// Exposures `0 … exposures − 1` of every tracker.
    pub exposures: u64,
    /// Propagation mode.
    pub mode: Propagation,
    /// Noise seed.
    pub seed: u64,
    /// The instant of t = 0 for the AEM epochs.
    pub epoch: Epoch,
    /// The JSON object the example prints.
    pub printed: &'a Value,
}

fn io(file: &str) -> impl Fn(FormatError) -> String + '_ {
    move |e| format!("{file}: {e}")
}

fn resonance(r: Option<Resonance<f64>>) -> Value {
    match r {
        None => Value::Null,
        Some(r) => json!({
            "p": r.nearest().p,
            "q": r.nearest().q,
            "detuning": r.detuning(),
            "verdict": format!("{:?}", r.verdict()).to_lowercase(),
            "beat_period_s": r.beat_period(),
        }),
    }
}

fn axis_json(s: &AxisStatistics) -> Value {
    json!({"count": s.count, "mean_arcsec": s.mean_arcsec, "std_arcsec": s.std_arcsec, "rms_arcsec": s.rms_arcsec})
}

/// The creation date: now, from the system clock.
fn now() -> Result<Epoch, String> {
    let unix = Epoch::new(1970, 1, 1, 0, 0, 0.0).map_err(|e| e.to_string())?;
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_err(|e| format!("system clock before 1970: {e}"))?
        .as_secs_f64();
    Ok(unix.offset(Time::new(secs.floor())))
}

/// Writes the seven files into `dir` (created if missing).
pub fn export<C: AsRef<[Unit<Vector3<f64>>]>>(dir: &Path, run: &Run<'_, C>) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let data = super::estimate3::collect(run.motion, run.gyro, run.trackers, run.exposures)?;
    let vib = run.motion.vibration();
    let axis = *run.motion.axis();
    let first = run.trackers.first().ok_or("no tracker")?;
    let last = i64::try_from(run.exposures).map_err(|_| "too many exposures")? - 1;
    let span = first.schedule().tag(last).since(first.schedule().tag(0)) + first.schedule().interval();

    let mut gyro_csv = Vec::new();
    write_gyro_csv(&mut gyro_csv, &data.gyro).map_err(io("gyro.csv"))?;
    let mut stars_csv = Vec::new();
    write_stars_csv(&mut stars_csv, &data.observations, run.trackers.len()).map_err(io("stars.csv"))?;

    let config = RunConfig {
        amplitude_rad: vib.amplitude(),
        frequency_hz: vib.frequency(),
        phase_rad: vib.phase(),
        axis: axis.into_inner(),
        base_attitude: *run.motion.base(),
        mode: run.mode,
        gyro_start_s: run.gyro.schedule().start(),
        gyro_interval_s: run.gyro.schedule().interval(),
        gyro_reference_s: run.gyro.reference().value(),
        gyro_bias_rad_s: run.gyro.bias(),
        gyro_angle_noise_rad: run.gyro.angle_noise(),
        gyro_angle_quantum_rad: run.gyro.angle_quantum().unwrap_or(0.0),
        star_start_s: first.schedule().start(),
        star_interval_s: first.schedule().interval(),
        span_s: span,
        seed: run.seed,
        trackers: run
            .trackers
            .iter()
            .map(|t| TrackerConfig {
                alignment: *t.alignment(),
                half_fov_rad: t.half_fov(),
                noise_arcsec: t.noise() * 648_000.0 / std::f64::consts::PI,
            })
            .collect(),
    };
    let mut config_csv = Vec::new();
    write_config_csv(&mut config_csv, &config).map_err(io("config.csv"))?;

    // One AEM record per exposure instant (the trackers share their schedule here).
    let times: Vec<Time<f64>> = (0..=last).map(|j| first.schedule().tag(j)).collect();
    let mut header = AemHeader::new("PSEUDONOISE SIMULATION", "SIMULATED", now()?, run.epoch);
    header.comments.push(
        "Simulated attitude (pseudonoise crate), t = 0 at the epoch of the first exposure grid.".into(),
    );
    let mut truth = header.clone();
    truth.comments.push("True attitude at every star-tracker exposure.".into());
    let mut truth_csv = Vec::new();
    write_attitude_csv(&mut truth_csv, times.iter().map(|&t| (t, run.motion.attitude(t))))
        .map_err(io("truth.csv"))?;
    let mut truth_aem = Vec::new();
    write_aem(&mut truth_aem, &truth, times.iter().map(|&t| (t, run.motion.attitude(t))))
        .map_err(io("truth.aem"))?;
    let mut propagated = header;
    propagated.comments.push(format!(
        "Gyro-propagated attitude ({}) from the exact attitude at the gyro reference epoch.",
        match run.mode {
            Propagation::Interpolate => "interpolated rates",
            Propagation::Extrapolate => "extrapolated rates",
        }
    ));
    let mut estimate = GyroPropagated::exact(run.motion, *run.gyro, run.mode);
    let attitudes: Vec<(Time<f64>, UnitQuaternion<f64>)> =
        times.iter().map(|&t| (t, estimate.attitude(t))).collect();
    let mut propagated_aem = Vec::new();
    write_aem(&mut propagated_aem, &propagated, attitudes).map_err(io("propagated.aem"))?;

    let mut trackers = Vec::new();
    for t in run.trackers {
        let est = GyroPropagated::exact(run.motion, *run.gyro, run.mode);
        let realised = star_residuals(run.motion, t, est, Span::first(run.exposures))
            .map_err(|e| e.to_string())?
            .summary();
        let s = tracker_summary(run.motion, run.gyro.schedule(), run.mode, t, span, realised.focal_plane)
            .map_err(|e| format!("summary: {e}"))?;
        trackers.push(json!({
            "id": s.tracker,
            "perturbed_axis": s.perturbed_axis,
            "gain": s.gain,
            "predicted": {
                "std_arcsec": s.predicted_std_arcsec,
                "mean_arcsec": s.predicted_mean_arcsec,
                "std_over_amplitude": s.prediction.std / vib.amplitude(),
                "method": format!("{:?}", s.prediction.method),
                "rate_resonance": resonance(s.prediction.rate_resonance),
                "sensor_resonance": resonance(s.prediction.sensor_resonance),
            },
            "realised": [axis_json(&s.realised[0]), axis_json(&s.realised[1])],
        }));
    }
    let summary = json!({
        "format": "pseudonoise summary 1",
        "configuration": {
            "amplitude_arcsec": vib.amplitude() * 648_000.0 / std::f64::consts::PI,
            "frequency_hz": vib.frequency(),
            "rate_cadence": config.rate_cadence(),
            "sensor_cadence": config.sensor_cadence(),
            "rate_phase_rad": config.rate_phase_rad(),
            "sensor_phase_rad": config.sensor_phase_rad(),
            "mode": match run.mode { Propagation::Interpolate => "interpolate", Propagation::Extrapolate => "extrapolate" },
            "span_s": span,
            "seed": run.seed,
            "epoch": run.epoch.to_string(),
            "gyro_samples": data.gyro.len(),
            "star_observations": data.observations.len(),
        },
        "trackers": trackers,
        "run": run.printed,
    });
    let summary_json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())? + "\n";

    for (name, bytes) in [
        ("gyro.csv", &gyro_csv),
        ("stars.csv", &stars_csv),
        ("config.csv", &config_csv),
        ("truth.csv", &truth_csv),
        ("truth.aem", &truth_aem),
        ("propagated.aem", &propagated_aem),
        ("summary.json", &summary_json.into_bytes()),
    ] {
        write_atomically(&dir.join(name), bytes)?;
    }
    Ok(())
}
