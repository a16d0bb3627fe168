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
use pseudonoise::analytic::{Method, Resonance, Verdict};
use pseudonoise::io::{
    AemHeader, AemVersion, AxisStatistics, Epoch, FormatError, RunConfig, TimeSystem, TrackerConfig,
    tracker_summary, write_aem, write_attitude_csv, write_config_csv, write_gyro_csv, write_stars_csv,
};
use pseudonoise::three_axis::{
    AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation, StarTracker,
    star_residuals,
};
use pseudonoise::{Propagation, Sinusoid, Span, Time};
use serde::Serialize;
use std::path::Path;

/// The AEM settings of the command line.
pub struct Aem {
    /// The instant of t = 0 for the AEM epochs, in the AEMs' time system.
    pub epoch: Epoch,
    /// `--time-system` when given (the epoch's own system; `None` is UTC and leaves
    /// `summary.json` as it was).
    pub time_system: Option<TimeSystem>,
    /// `CCSDS_AEM_VERS`.
    pub version: AemVersion,
    /// `OBJECT_ID`.
    pub object_id: String,
}

/// Everything the export needs from the run.
pub struct Run<'a, C, P> {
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
    /// The AEM settings.
    pub aem: &'a Aem,
    /// The JSON object the example prints.
    pub printed: &'a P,
}

// `summary.json` (docs/formats.md). The fields of every object are declared in alphabetical
// order: the order in which the file has always listed its keys (a sorted JSON map), so that
// the file stays byte for byte what it was.

/// The whole file.
#[derive(Serialize)]
struct SummaryFile<'a, P> {
    configuration: Configuration,
    format: &'static str,
    run: &'a P,
    trackers: Vec<TrackerEntry>,
}

/// `configuration`: the run's parameters and the size of its data.
#[derive(Serialize)]
struct Configuration {
    amplitude_arcsec: f64,
    epoch: String,
    frequency_hz: f64,
    gyro_samples: usize,
    mode: &'static str,
    rate_cadence: f64,
    rate_phase_rad: f64,
    seed: u64,
    sensor_cadence: f64,
    sensor_phase_rad: f64,
    span_s: f64,
    star_observations: usize,
    /// The time system of `epoch`, only with `--time-system`.
    #[serde(skip_serializing_if = "Option::is_none")]
    time_system: Option<&'static str>,
}

/// One entry of `trackers`, from [`pseudonoise::io::TrackerSummary`].
#[derive(Serialize)]
struct TrackerEntry {
    gain: [f64; 2],
    id: usize,
    perturbed_axis: usize,
    predicted: Predicted,
    realised: [Axis; 2],
}

/// `predicted`: the analytic prediction projected on the focal-plane axes: `std_arcsec` combines
/// the pseudonoise part `pseudonoise_std_arcsec` and the tracker noise `noise_arcsec` in
/// quadrature.
#[derive(Serialize)]
struct Predicted {
    mean_arcsec: [f64; 2],
    method: String,
    noise_arcsec: f64,
    pseudonoise_std_arcsec: [f64; 2],
    rate_resonance: Option<ResonanceEntry>,
    sensor_resonance: Option<ResonanceEntry>,
    std_arcsec: [f64; 2],
    std_over_amplitude: f64,
}

/// A resonance classification (`null` when there is none).
#[derive(Serialize)]
struct ResonanceEntry {
    beat_period_s: Option<f64>,
    detuning: f64,
    p: u64,
    q: u64,
    verdict: &'static str,
}

impl From<Resonance<f64>> for ResonanceEntry {
    fn from(r: Resonance<f64>) -> Self {
        Self {
            beat_period_s: r.beat_period(),
            detuning: r.detuning(),
            p: r.nearest().p,
            q: r.nearest().q,
            verdict: match r.verdict() {
                Verdict::None => "none",
                Verdict::Near => "near",
                Verdict::Exact => "exact",
            },
        }
    }
}

/// One realised focal-plane axis, from [`AxisStatistics`] (same keys as its serde form).
#[derive(Serialize)]
struct Axis {
    count: u64,
    mean_arcsec: Option<f64>,
    rms_arcsec: Option<f64>,
    std_arcsec: Option<f64>,
}

impl From<&AxisStatistics> for Axis {
    fn from(s: &AxisStatistics) -> Self {
        Self {
            count: s.count,
            mean_arcsec: s.mean_arcsec,
            rms_arcsec: s.rms_arcsec,
            std_arcsec: s.std_arcsec,
        }
    }
}

/// The name of a prediction method as `summary.json` spells it: the variant's name, followed by
/// its field in braces for the variants that carry one (`GyroSensorLock { positions: 2 }`).
fn method_name(m: Method) -> String {
    match m {
        Method::Incommensurate => "Incommensurate".into(),
        Method::RateResonance => "RateResonance".into(),
        Method::SensorResonance => "SensorResonance".into(),
        Method::GyroSensorLock { positions } => format!("GyroSensorLock {{ positions: {positions} }}"),
        Method::Enumeration { count } => format!("Enumeration {{ count: {count} }}"),
        Method::Simulation { count } => format!("Simulation {{ count: {count} }}"),
        Method::MultiTone { tones } => format!("MultiTone {{ tones: {tones} }}"),
        // `Method` may gain variants: name them the same way (their `Debug` form has that shape).
        other => format!("{other:?}"),
    }
}

fn mode_name(mode: Propagation) -> &'static str {
    match mode {
        Propagation::Interpolate => "interpolate",
        Propagation::Extrapolate => "extrapolate",
    }
}

fn io(file: &str) -> impl Fn(FormatError) -> String + '_ {
    move |e| format!("{file}: {e}")
}

/// The creation date: now, from the system clock, in UTC.
fn now() -> Result<Epoch, String> {
    // Unix time counts 86 400 s per day, leap seconds left out, as the TAI labels do: its label
    // counted on the TAI calendar, read as UTC, is the UTC time of day.
    let unix = Epoch::new_in(TimeSystem::Tai, 1970, 1, 1, 0, 0, 0.0).map_err(|e| e.to_string())?;
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_err(|e| format!("system clock before 1970: {e}"))?
        .as_secs_f64();
    let label = unix.offset(Time::new(secs.floor())).to_string();
    Epoch::parse_in(&label, TimeSystem::Utc).map_err(|e| e.to_string())
}

/// Writes the seven files into `dir` (created if missing).
pub fn export<C: AsRef<[Unit<Vector3<f64>>]>, P: Serialize>(
    dir: &Path,
    run: &Run<'_, C, P>,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let data = super::estimate3::collect(run.motion, run.gyro, run.trackers, run.exposures)?;
    let vib = run.motion.vibration();
    let axis = *run.motion.axis();
    let first = run.trackers.first().ok_or("no tracker")?;
    let last = i64::try_from(run.exposures).map_err(|_| "too many exposures")? - 1;
    let span = first.schedule().tag(last).since(first.schedule().tag(0)) + first.schedule().interval();

    let mut gyro_csv = Vec::new();
    write_gyro_csv(&mut gyro_csv, data.simulated.gyro()).map_err(io("gyro.csv"))?;
    let mut stars_csv = Vec::new();
    write_stars_csv(&mut stars_csv, data.simulated.observations(), run.trackers.len())
        .map_err(io("stars.csv"))?;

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
    let mut header = AemHeader::new("PSEUDONOISE SIMULATION", &run.aem.object_id, now()?, run.aem.epoch);
    header.version = run.aem.version;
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
        trackers.push(TrackerEntry {
            gain: s.gain,
            id: s.tracker,
            perturbed_axis: s.perturbed_axis,
            predicted: Predicted {
                mean_arcsec: s.predicted_mean_arcsec,
                method: method_name(s.prediction.method),
                noise_arcsec: s.noise_arcsec,
                pseudonoise_std_arcsec: s.predicted_pseudonoise_std_arcsec,
                rate_resonance: s.prediction.rate_resonance.map(ResonanceEntry::from),
                sensor_resonance: s.prediction.sensor_resonance.map(ResonanceEntry::from),
                std_arcsec: s.predicted_std_arcsec,
                std_over_amplitude: s.prediction.std / vib.amplitude(),
            },
            realised: [Axis::from(&s.realised[0]), Axis::from(&s.realised[1])],
        });
    }
    let summary = SummaryFile {
        configuration: Configuration {
            amplitude_arcsec: vib.amplitude() * 648_000.0 / std::f64::consts::PI,
            epoch: run.aem.epoch.to_string(),
            frequency_hz: vib.frequency(),
            gyro_samples: data.simulated.gyro().len(),
            mode: mode_name(run.mode),
            rate_cadence: config.rate_cadence(),
            rate_phase_rad: config.rate_phase_rad(),
            seed: run.seed,
            sensor_cadence: config.sensor_cadence(),
            sensor_phase_rad: config.sensor_phase_rad(),
            span_s: span,
            star_observations: data.simulated.observations().len(),
            time_system: run.aem.time_system.map(|t| t.as_str()),
        },
        format: "pseudonoise summary 1",
        run: run.printed,
        trackers,
    };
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
