//! Sensor evaluation from files: a team's own gyro and star-tracker telemetry through an
//! estimator, the residual statistics per tracker axis, the pseudonoise a vibration should put
//! there, and the tracker's own noise separated from it, as one JSON object on stdout.
//!
//! `cargo run --release --example evaluate -- ARGS`; the arguments are [`USAGE`], which `--help`
//! prints, and the method is `docs/evaluate.md`.
//!
//! Inputs: `gyro.csv` and `stars.csv` (`docs/formats.md`), the tracker alignments from a
//! `config.csv` (`--config`, which also gives the tracker noise, the propagation mode and the gyro
//! reference epoch) or from `--alignments`, and optionally a CCSDS AEM of a reference attitude
//! (`--reference`, epochs counted from `--epoch`). The estimator (`--estimator`):
//! - `bls` (default): batch least squares, attitude and constant gyro bias; its post-fit residuals;
//! - `ekf`: the multiplicative EKF (library defaults); its pre-update residuals from 200 s after
//!   the first observation on;
//! - `none`: the residuals against the reference attitude itself (needs `--reference`), e.g. the
//!   `propagated.aem` of a `three_axis --export`.
//!
//! The estimators start from the reference attitude at the first observation time when there is
//! one, otherwise from the attitude that best aligns the first exposure's stars (all trackers;
//! the SVD solution of Wahba's problem), with a zero bias.
//!
//! The vibration θ(t) = A sin(2πft + φ0) about a body axis is given by `--amplitude-arcsec`,
//! `--frequency-hz`, `--axis` (and `--phase-deg`), or estimated from the gyro rates with
//! `--vibration auto` (`pseudonoise::periodogram::dominant_tone`), or absent (no pseudonoise is
//! predicted). Its pseudonoise is predicted per tracker axis by
//! `three_axis::predict_tracker` with the gyro's and each tracker's mean sampling interval.
//!
//! Output (keys sorted): `{"estimator", "mode", "gyro": {samples, interval_s},
//! "vibration": {…} | null, "trackers": [{"id", "interval_s", "observations", "axes": [{count, mean_arcsec,
//! std_arcsec, rms_arcsec, predicted_pseudonoise_std_arcsec, predicted_mean_arcsec, noise_arcsec,
//! noise_uncertainty_arcsec}, …]}, …]}`. Bad input: one line on stderr naming the file, the line
//! and the field, exit status 2, nothing on stdout.

#[path = "common/args.rs"]
mod args;

use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};
use pseudonoise::analytic::{Window, sensor_noise};
use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::io::{
    Epoch, FormatError, RunConfig, read_aem, read_config_csv, read_gyro_csv, read_stars_csv,
    rotation_increment,
};
use pseudonoise::periodogram::{Aliasing, dominant_tone};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, GyroSample3, StarObservation, TrackerGeometry, focal_plane_angles, predict_tracker,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Summary, Time};
use serde::Serialize;
use std::path::Path;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: evaluate --gyro FILE --stars FILE [--config FILE] [--alignments Q[;Q..]]
                [--estimator bls|ekf|none] [--reference FILE] [--epoch YYYY-MM-DDThh:mm:ss]
                [--mode interpolate|extrapolate] [--sigma-arcsec S]
                [--amplitude-arcsec A --frequency-hz F --axis X,Y,Z [--phase-deg P]]
                [--vibration auto [--band-hz LOW,HIGH]]

Evaluates star trackers from telemetry files: runs an estimator on gyro.csv and stars.csv
(docs/formats.md), reports per tracker axis the residual statistics, the pseudonoise predicted
for a vibration, and the tracker noise separated from it, as one JSON object on stdout.
The trackers come from --config or --alignments (exactly one of them).

Options:
  --gyro FILE           gyro samples (gyro.csv format; required)
  --stars FILE          star observations (stars.csv format; required)
  --config FILE         a config.csv: tracker alignments and noise, mode, gyro reference epoch
  --alignments Q[;Q..]  tracker alignments (body -> tracker) instead of --config, one quaternion
                        w,x,y,z per tracker, separated by ';' (tracker id = position)
  --estimator bls|ekf|none
                        batch least squares (post-fit residuals), the multiplicative EKF
                        (pre-update residuals after 200 s), or none: residuals against
                        --reference (default bls)
  --reference FILE      a CCSDS AEM of a reference attitude (GCI -> body): the estimators'
                        start, and the attitude itself for --estimator none
  --epoch YYYY-MM-DDThh:mm:ss[.f]
                        UTC epoch of t = 0 of the files' time tags, for --reference
                        (default 2000-01-01T12:00:00, as three_axis --export writes)
  --mode interpolate|extrapolate
                        how the attitude between gyro samples is formed (default: the config's,
                        else interpolate)
  --sigma-arcsec S      measurement noise the estimators assume, arcsec (> 0; default: the
                        largest configured tracker noise when positive, else 1)
  --amplitude-arcsec A  vibration amplitude, arcsec (> 0)
  --frequency-hz F      vibration frequency, Hz (> 0)
  --axis X,Y,Z          vibration axis, body frame (normalised; default 1,0,0)
  --phase-deg P         vibration phase at t = 0, degrees (default 0)
  --vibration auto      estimate the vibration from the gyro rates instead
  --band-hz LOW,HIGH    frequency band searched by --vibration auto, Hz (default: up to the
                        Nyquist frequency of the mean gyro rate)
  -h, --help            print this help on stdout and exit

Bad arguments or files: one line on stderr, exit status 2, nothing on stdout.
";

/// Oversampling of the periodogram grid (points per resolution width 1/T).
const OVERSAMPLING: f64 = 5.0;

/// The vibration to predict for.
enum VibrationChoice {
    None,
    Given { amplitude_arcsec: f64, frequency_hz: f64, axis: Unit<Vector3<f64>>, phase_rad: f64 },
    Auto { band: Option<(f64, f64)> },
}

/// The command line, validated.
struct Options {
    gyro: String,
    stars: String,
    config: Option<RunConfig>,
    alignments: Vec<UnitQuaternion<f64>>,
    estimator: &'static str,
    reference: Option<(String, Epoch)>,
    mode: Propagation,
    sigma_arcsec: f64,
    vibration: VibrationChoice,
}

fn numbers(name: &str, text: &str, count: usize) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| {
            format!("argument `--{name}`: `{}` is not {count} comma-separated numbers", args::shown(text))
        })?;
    if v.len() != count {
        return Err(format!(
            "argument `--{name}`: `{}` is not {count} comma-separated numbers",
            args::shown(text)
        ));
    }
    Ok(v)
}

fn open(path: &str) -> Result<std::io::BufReader<std::fs::File>, String> {
    std::fs::File::open(Path::new(path)).map(std::io::BufReader::new).map_err(|e| format!("{path}: {e}"))
}

fn in_file(path: &str) -> impl Fn(FormatError) -> String + '_ {
    move |e| format!("{path}: {e}")
}

impl Options {
    fn parse() -> Result<Self, String> {
        let a = args::Args::from_env(USAGE)?;
        let gyro = a.raw("gyro").ok_or("missing required argument `--gyro`")?.to_string();
        let stars = a.raw("stars").ok_or("missing required argument `--stars`")?.to_string();
        let config = match a.raw("config") {
            Some(path) => Some(read_config_csv(open(path)?).map_err(in_file(path))?),
            None => None,
        };
        let alignments = match (a.raw("alignments"), &config) {
            (Some(_), Some(_)) => return Err("give `--config` or `--alignments`, not both".into()),
            (None, Some(c)) => c.trackers.iter().map(|t| t.alignment).collect(),
            (None, None) => return Err("missing required argument `--config` (or `--alignments`)".into()),
            (Some(text), None) => text
                .split(';')
                .map(|q| {
                    let v = numbers("alignments", q, 4)?;
                    let q = nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]);
                    if (q.norm() - 1.0).abs() > 1e-6 {
                        return Err(format!(
                            "argument `--alignments`: `{}` is not a unit quaternion",
                            args::shown(text)
                        ));
                    }
                    Ok(UnitQuaternion::from_quaternion(q))
                })
                .collect::<Result<_, String>>()?,
        };
        let estimator = a.choice("estimator", &["bls", "ekf", "none"])?.unwrap_or("bls");
        let epoch_text = a.raw("epoch").unwrap_or("2000-01-01T12:00:00");
        let epoch = epoch_text.parse::<Epoch>().map_err(|_| {
            format!(
                "argument `--epoch`: `{}` is not a YYYY-MM-DDThh:mm:ss[.f] epoch",
                args::shown(epoch_text)
            )
        })?;
        let reference = match a.raw("reference") {
            Some(path) => Some((path.to_string(), epoch)),
            None if a.raw("epoch").is_some() => return Err("argument `--epoch` needs `--reference`".into()),
            None if estimator == "none" => return Err("`--estimator none` needs `--reference`".into()),
            None => None,
        };
        let mode = match a.choice("mode", &["interpolate", "extrapolate"])? {
            Some("interpolate") => Propagation::Interpolate,
            Some(_) => Propagation::Extrapolate,
            None => config.as_ref().map_or(Propagation::Interpolate, |c| c.mode),
        };
        let configured =
            config.as_ref().map_or(0.0, |c| c.trackers.iter().fold(0.0, |m: f64, t| m.max(t.noise_arcsec)));
        let sigma_arcsec =
            a.positive_f64("sigma-arcsec")?.unwrap_or(if configured > 0.0 { configured } else { 1.0 });
        let given = [a.raw("amplitude-arcsec"), a.raw("frequency-hz"), a.raw("axis"), a.raw("phase-deg")];
        let vibration = match a.choice("vibration", &["auto"])? {
            Some(_) => {
                if given.iter().any(Option::is_some) {
                    return Err("`--vibration auto` estimates the vibration: give no `--amplitude-arcsec`, `--frequency-hz`, `--axis` or `--phase-deg`".into());
                }
                let band = match a.raw("band-hz") {
                    None => None,
                    Some(text) => {
                        let v = numbers("band-hz", text, 2)?;
                        if !(v[0] >= 0.0 && v[1] > v[0]) {
                            return Err(format!(
                                "argument `--band-hz`: need 0 <= LOW < HIGH, got `{}`",
                                args::shown(text)
                            ));
                        }
                        Some((v[0], v[1]))
                    }
                };
                VibrationChoice::Auto { band }
            }
            None => {
                if a.raw("band-hz").is_some() {
                    return Err("argument `--band-hz` needs `--vibration auto`".into());
                }
                match (a.positive_f64("amplitude-arcsec")?, a.positive_f64("frequency-hz")?) {
                    (None, None) if given.iter().all(Option::is_none) => VibrationChoice::None,
                    (Some(amplitude_arcsec), Some(frequency_hz)) => {
                        let v = match a.raw("axis") {
                            Some(text) => numbers("axis", text, 3)?,
                            None => vec![1.0, 0.0, 0.0],
                        };
                        let axis = Unit::try_new(Vector3::new(v[0], v[1], v[2]), 1e-12)
                            .ok_or("argument `--axis` must not be the zero vector")?;
                        let phase_rad = a.f64("phase-deg")?.unwrap_or(0.0).to_radians();
                        VibrationChoice::Given { amplitude_arcsec, frequency_hz, axis, phase_rad }
                    }
                    _ => {
                        return Err("a vibration needs both `--amplitude-arcsec` and `--frequency-hz`".into());
                    }
                }
            }
        };
        Ok(Self { gyro, stars, config, alignments, estimator, reference, mode, sigma_arcsec, vibration })
    }
}

/// The JSON object printed on stdout (keys in alphabetical order).
#[derive(Serialize)]
struct Output {
    estimator: &'static str,
    gyro: GyroEntry,
    mode: &'static str,
    trackers: Vec<TrackerEntry>,
    vibration: Option<VibrationEntry>,
}

#[derive(Serialize)]
struct GyroEntry {
    interval_s: f64,
    samples: usize,
}

#[derive(Serialize)]
struct TrackerEntry {
    axes: [AxisEntry; 2],
    id: usize,
    interval_s: f64,
    observations: usize,
}

#[derive(Serialize)]
struct AxisEntry {
    count: u64,
    mean_arcsec: Option<f64>,
    noise_arcsec: Option<f64>,
    noise_uncertainty_arcsec: Option<f64>,
    predicted_mean_arcsec: f64,
    predicted_pseudonoise_std_arcsec: f64,
    rms_arcsec: Option<f64>,
    std_arcsec: Option<f64>,
}

#[derive(Serialize)]
struct VibrationEntry {
    /// Aliasing verdict of `--vibration auto` (`null` for a given vibration).
    aliasing: Option<&'static str>,
    /// Other frequencies that explain the gyro rates comparably (auto only).
    alternatives_hz: Vec<f64>,
    amplitude_arcsec: f64,
    axis: [f64; 3],
    frequency_hz: f64,
    /// Nyquist frequency of the mean gyro rate, Hz.
    nyquist_hz: f64,
    phase_rad: f64,
    /// Fraction of the gyro rates' variance the tone explains (auto only).
    power: Option<f64>,
    source: &'static str,
}

/// The tracker noise separated from the residual std `s` of `n` residuals and the predicted
/// pseudonoise std `p` (docs/evaluate.md): `√(s² − p²)` and its 1σ uncertainty from the
/// sampling spread of `s²`, `u(s²) = s²·√(2/(n − 1))`: `u(s²) / (2σ)` while `σ² ≥ u(s²)/4`,
/// else `√u(s²)` (the noise that would hide within that spread). `None` below two residuals.
fn separate(s: Option<f64>, n: u64, p: f64) -> Result<(Option<f64>, Option<f64>), String> {
    let Some(s) = s.filter(|_| n >= 2) else { return Ok((None, None)) };
    let u_var = s * s * (2.0 / (n - 1) as f64).sqrt();
    let sigma = if s >= p { sensor_noise(s, p).map_err(|e| e.to_string())? } else { 0.0 };
    let u = if sigma * sigma >= u_var / 4.0 { u_var / (2.0 * sigma) } else { u_var.sqrt() };
    Ok((Some(sigma), Some(u)))
}

/// The attitude (GCI → body) that best aligns the observations `obs` (Wahba's problem, SVD
/// solution): `b = Aᵀ · measured` in body axes against the catalog vectors.
fn wahba(obs: &[&StarObservation<f64>], alignments: &[UnitQuaternion<f64>]) -> Option<UnitQuaternion<f64>> {
    let mut b = Matrix3::zeros();
    for o in obs {
        let body = alignments[o.tracker].inverse() * o.measured.into_inner();
        b += body * o.reference.into_inner().transpose();
    }
    let svd = b.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    // Two non-parallel directions give rank 2 at least.
    let mut singular = svd.singular_values;
    singular.as_mut_slice().sort_by(|x, y| y.total_cmp(x));
    if singular[1].is_nan() || singular[1] <= 1e-9 * singular[0] {
        return None;
    }
    let d = (u.determinant() * v_t.determinant()).signum();
    let m = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * v_t;
    Some(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)))
}

/// A reference attitude history: times on the files' axis and attitudes, interpolated by slerp.
struct Reference {
    path: String,
    records: Vec<(f64, UnitQuaternion<f64>)>,
}

impl Reference {
    fn read(path: &str, zero: &Epoch) -> Result<Self, String> {
        let segments = read_aem(open(path)?).map_err(in_file(path))?;
        let mut records: Vec<(f64, UnitQuaternion<f64>)> = Vec::new();
        for s in segments {
            for (e, q) in s.records {
                let t = e.time_since(zero).value();
                if let Some((last, _)) = records.last()
                    && t <= *last
                {
                    return Err(format!(
                        "{path}: epochs must increase across segments ({t} s after {last} s)"
                    ));
                }
                records.push((t, q));
            }
        }
        if records.is_empty() {
            return Err(format!("{path}: no attitude record"));
        }
        Ok(Self { path: path.to_string(), records })
    }

    fn at(&self, t: f64) -> Result<UnitQuaternion<f64>, String> {
        let i = self.records.partition_point(|(r, _)| *r <= t);
        let (first, last) = (self.records[0].0, self.records[self.records.len() - 1].0);
        // A record 1 ns away counts as at the instant (epochs carry 9 decimals).
        if (t - first).abs() <= 1e-9 && i == 0 {
            return Ok(self.records[0].1);
        }
        if i == 0 || (i == self.records.len() && t - last > 1e-9) {
            return Err(format!(
                "{}: t = {t} s is outside the attitude history [{first}, {last}] s",
                self.path
            ));
        }
        let (t0, q0) = self.records[i - 1];
        let Some(&(t1, q1)) = self.records.get(i) else { return Ok(q0) };
        Ok(q0.slerp(&q1, (t - t0) / (t1 - t0)))
    }
}

/// The statistics of residuals `measured − predicted` focal-plane angles against a reference
/// attitude, per tracker.
fn reference_statistics(
    obs: &[StarObservation<f64>],
    alignments: &[UnitQuaternion<f64>],
    reference: &Reference,
) -> Result<Vec<[Summary<f64>; 2]>, String> {
    let mut out = vec![[Summary::new(); 2]; alignments.len()];
    for o in obs {
        let m = reference.at(o.time.value())?;
        let predicted = alignments[o.tracker] * (m * o.reference.into_inner());
        let d =
            (focal_plane_angles(&o.measured.into_inner()) - focal_plane_angles(&predicted)) * ARCSEC_PER_RAD;
        out[o.tracker][0].push(d.x);
        out[o.tracker][1].push(d.y);
    }
    Ok(out)
}

/// Mean interval of the sample times `t` and the first time (a uniform schedule's start).
fn mean_interval(t: &[f64]) -> Option<f64> {
    (t.len() >= 2).then(|| (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64)
}

/// A vibration and its axis (body frame).
type Tone = (Sinusoid<f64>, Unit<Vector3<f64>>);

/// `--vibration auto`: the dominant tone of the gyro rates, converted to the angle's amplitude.
fn estimate_vibration(
    gyro: &[GyroSample3<f64>],
    band: Option<(f64, f64)>,
) -> Result<(Tone, VibrationEntry), String> {
    let mut times = Vec::with_capacity(gyro.len());
    let mut rates: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for w in gyro.windows(2) {
        let dt = w[1].time.since(w[0].time);
        let phi = rotation_increment(&w[0].rotation, &w[1].rotation) / dt;
        times.push(w[0].time.value() + 0.5 * dt);
        for i in 0..3 {
            rates[i].push(phi[i]);
        }
    }
    let sample_times: Vec<f64> = gyro.iter().map(|g| g.time.value()).collect();
    let delta = mean_interval(&sample_times).ok_or("--vibration auto needs at least two gyro samples")?;
    let nyquist = 0.5 / delta;
    let (low, high) = band.unwrap_or((0.0, nyquist));
    let d = dominant_tone(&times, [&rates[0][..], &rates[1][..], &rates[2][..]], low, high, OVERSAMPLING)
        .map_err(|e| format!("--vibration auto: {e}"))?;
    let f = d.best.frequency;
    // The axis: per body axis the rate amplitude, signed by its phase against the largest one.
    let c = &d.best.channels;
    let r = (0..3).fold(0, |b, i| if c[i].amplitude > c[b].amplitude { i } else { b });
    let signed = |i: usize| c[i].amplitude * if (c[i].phase - c[r].phase).cos() >= 0.0 { 1.0 } else { -1.0 };
    let rate = Vector3::new(signed(0), signed(1), signed(2));
    let axis = Unit::try_new(rate, 0.0).ok_or("--vibration auto: the gyro rates show no tone")?;
    // φ_k/Δ = 2A sin(πfΔ)/Δ · cos(2πf t_mid + φ0) (docs/evaluate.md): the rate amplitude and
    // phase of the increments give the angle's.
    let gain = 2.0 * (std::f64::consts::PI * f * delta).sin().abs() / delta;
    let amplitude = rate.norm() / gain;
    let phase = (c[r].phase - std::f64::consts::FRAC_PI_2).rem_euclid(std::f64::consts::TAU);
    let vibration = Sinusoid::new(amplitude, f, phase).map_err(|e| format!("--vibration auto: {e}"))?;
    let entry = VibrationEntry {
        aliasing: Some(match d.aliasing {
            Aliasing::None => "none",
            Aliasing::AboveNyquist => "above_nyquist",
            Aliasing::Ambiguous => "ambiguous",
        }),
        alternatives_hz: d.rivals.iter().map(|r| r.frequency).collect(),
        amplitude_arcsec: amplitude * ARCSEC_PER_RAD,
        axis: [axis.x, axis.y, axis.z],
        frequency_hz: f,
        nyquist_hz: nyquist,
        phase_rad: phase,
        power: Some(d.best.power),
        source: "auto",
    };
    Ok(((vibration, axis), entry))
}

fn run(o: &Options) -> Result<Output, String> {
    let gyro = read_gyro_csv(open(&o.gyro)?).map_err(in_file(&o.gyro))?;
    let obs = read_stars_csv(open(&o.stars)?, o.alignments.len()).map_err(in_file(&o.stars))?;
    let first = obs.first().ok_or_else(|| format!("{}: no observation", o.stars))?;
    let reference = match &o.reference {
        Some((path, zero)) => Some(Reference::read(path, zero)?),
        None => None,
    };
    let start = match &reference {
        Some(r) => r.at(first.time.value())?,
        None => {
            let at_first: Vec<&StarObservation<f64>> =
                obs.iter().take_while(|x| x.time == first.time).collect();
            wahba(&at_first, &o.alignments).ok_or_else(|| {
                format!(
                    "{}: the first exposure (t = {} s) does not fix an attitude (fewer than two distinct stars): give --reference",
                    o.stars,
                    first.time.value()
                )
            })?
        }
    };
    let statistics: Vec<[Summary<f64>; 2]> = match o.estimator {
        "none" => reference_statistics(&obs, &o.alignments, reference.as_ref().ok_or("no reference")?)?,
        kind => {
            let mut problem = Problem::new(&gyro, &obs, &o.alignments, o.mode)
                .map_err(|e| format!("estimation problem: {e}"))?;
            if let Some(c) = &o.config {
                problem = problem
                    .with_gyro_epoch(Time::new(c.gyro_reference_s))
                    .map_err(|e| format!("gyro reference epoch of the config: {e}"))?;
            }
            let noise = MeasurementNoise::new(o.sigma_arcsec).map_err(|e| e.to_string())?;
            let summaries = if kind == "bls" {
                Bls::new(noise)
                    .with_bias(true)
                    .solve(&problem, start, Vector3::zeros())
                    .map_err(|e| format!("bls: {e}"))?
                    .statistics
            } else {
                Mekf::new(noise, ProcessNoise::default())
                    .run(&problem, start, Vector3::zeros())
                    .map_err(|e| format!("ekf: {e}"))?
                    .pre_update_statistics
            };
            summaries.iter().map(|s| s.focal_plane).collect()
        }
    };
    let gyro_times: Vec<f64> = gyro.iter().map(|g| g.time.value()).collect();
    let gyro_interval =
        mean_interval(&gyro_times).ok_or_else(|| format!("{}: fewer than two samples", o.gyro))?;
    let gyro_schedule =
        Schedule::new(gyro[0].time.value(), gyro_interval).map_err(|e| format!("gyro schedule: {e}"))?;
    let (vibration, entry) = match &o.vibration {
        VibrationChoice::None => (None, None),
        VibrationChoice::Given { amplitude_arcsec, frequency_hz, axis, phase_rad } => {
            let v = Sinusoid::new(amplitude_arcsec / ARCSEC_PER_RAD, *frequency_hz, *phase_rad)
                .map_err(|e| format!("vibration: {e}"))?;
            let entry = VibrationEntry {
                aliasing: None,
                alternatives_hz: Vec::new(),
                amplitude_arcsec: *amplitude_arcsec,
                axis: [axis.x, axis.y, axis.z],
                frequency_hz: *frequency_hz,
                nyquist_hz: 0.5 / gyro_interval,
                phase_rad: *phase_rad,
                power: None,
                source: "command line",
            };
            (Some((v, *axis)), Some(entry))
        }
        VibrationChoice::Auto { band } => {
            let (tone, entry) = estimate_vibration(&gyro, *band)?;
            (Some(tone), Some(entry))
        }
    };
    let mut trackers = Vec::new();
    for (id, alignment) in o.alignments.iter().enumerate() {
        let mine: Vec<&StarObservation<f64>> = obs.iter().filter(|x| x.tracker == id).collect();
        let mut times: Vec<f64> = mine.iter().map(|x| x.time.value()).collect();
        times.dedup();
        let mut catalog: Vec<(usize, Unit<Vector3<f64>>)> = Vec::new();
        for x in &mine {
            if !catalog.iter().any(|(s, _)| *s == x.star) {
                catalog.push((x.star, x.reference));
            }
        }
        let stars: Vec<Unit<Vector3<f64>>> = catalog.into_iter().map(|(_, r)| r).collect();
        let interval = mean_interval(&times).unwrap_or(0.0);
        let predicted = match (&vibration, interval > 0.0) {
            (Some((v, axis)), true) => {
                let schedule =
                    Schedule::new(times[0], interval).map_err(|e| format!("tracker {id} schedule: {e}"))?;
                let geometry = TrackerGeometry::new(alignment, &start, &stars, 0.0)
                    .map_err(|e| format!("tracker {id} geometry: {e}"))?;
                let span = times[times.len() - 1] - times[0] + interval;
                let p = predict_tracker(
                    v,
                    axis,
                    &gyro_schedule,
                    Some(&schedule),
                    o.mode,
                    Window::Duration(span),
                    &geometry,
                )
                .map_err(|e| format!("tracker {id} prediction: {e}"))?;
                [(p.std_arcsec.x, p.mean_arcsec.x), (p.std_arcsec.y, p.mean_arcsec.y)]
            }
            _ => [(0.0, 0.0); 2],
        };
        let axis = |i: usize| -> Result<AxisEntry, String> {
            let s = &statistics[id][i];
            let (noise, u) = separate(s.std(), s.count(), predicted[i].0)?;
            Ok(AxisEntry {
                count: s.count(),
                mean_arcsec: s.mean(),
                noise_arcsec: noise,
                noise_uncertainty_arcsec: u,
                predicted_mean_arcsec: predicted[i].1,
                predicted_pseudonoise_std_arcsec: predicted[i].0,
                rms_arcsec: s.rms(),
                std_arcsec: s.std(),
            })
        };
        trackers.push(TrackerEntry {
            axes: [axis(0)?, axis(1)?],
            id,
            interval_s: interval,
            observations: mine.len(),
        });
    }
    Ok(Output {
        estimator: o.estimator,
        gyro: GyroEntry { interval_s: gyro_interval, samples: gyro.len() },
        mode: match o.mode {
            Propagation::Interpolate => "interpolate",
            Propagation::Extrapolate => "extrapolate",
        },
        trackers,
        vibration: entry,
    })
}

fn main() {
    let options = Options::parse().unwrap_or_else(|e| args::fail(e));
    let value = run(&options).unwrap_or_else(|e| args::fail(e));
    match serde_json::to_string(&value) {
        Ok(json) => println!("{json}"),
        Err(e) => args::fail(format!("cannot format the result: {e}")),
    }
}
