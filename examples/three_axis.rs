//! The paper's 3-axis simulation (section "Simulations"): star-tracker residuals against the
//! gyro-propagated attitude, as one JSON object on stdout.
//!
//! `cargo run --release --example three_axis -- ARGS`; the arguments, their units and defaults
//! are [`USAGE`], which `--help` prints.
//!
//! Configuration: θ(t) = A sin(ωt) about body x on the identity base attitude; an exact 3-axis
//! gyro sampling at every t = t₀ + k·C·P (all integers k, P = 1/F the vibration period, t₀ the
//! first time t ≥ 0 at which the vibration phase ωt equals the rate phase) with its reference
//! epoch at t₀;
//! two trackers from `paper_trackers` (boresights along body y and z, five stars each within 3°
//! of the boresight, 8° field-of-view half-angle) exposing at t = 0, Δ, 2Δ, … below H hours; no
//! estimator: predictions use the gyro-propagated attitude from the exact attitude at t₀. With
//! `--star-noise-arcsec` the trackers add white noise per focal-plane axis drawn from `--seed`
//! (the paper's configuration, and the default, has exact sensors, so the seed then has no effect).
//!
//! `--estimator` chooses the attitude the residuals are taken against (Figures 9 and 10):
//! - `none` (default): the gyro-propagated attitude from the exact attitude at t₀, as above;
//! - `bls`: the batch least-squares solution (attitude at t = 0 and a constant gyro bias) over the
//!   whole span; the statistics are those of its post-fit residuals;
//! - `ekf`: the multiplicative EKF (library default tuning, `docs/estimation.md`, unless the
//!   `--ekf-*` flags below change it); the statistics are those of its pre-update residuals from
//!   t = 200 s on (the paper's convergence window), so `count` excludes the first 100 exposures.
//!
//! Both estimators propagate with the rates of `--mode` (the paper's Figures 9 and 10 use
//! `--mode interpolate`) and start from the true attitude at t = 0 turned by 100 arcsec about
//! the body axis (1, −2, 2)/3, with a zero bias estimate. Their measurement noise is
//! `--star-noise-arcsec` when it is positive, otherwise the library default of 1 arcsec. The
//! shared code is `examples/common/estimate3.rs`. They hold all data in memory, so runs are
//! limited to 500 000 exposures and 5·10⁶ gyro samples.
//!
//! The EKF's tuning (`docs/estimation.md`, "Pseudonoise-aware tuning"); each flag needs
//! `--estimator ekf` (given without it, the run is refused), and a flag not given keeps its
//! default:
//! - `--ekf-sigma-arcsec S|auto`: measurement σ per focal-plane angle, arcsec (> 0). Default:
//!   `--star-noise-arcsec` when it is positive, otherwise 1. `auto`: per tracker axis
//!   √(σ_sensor² + σ_pseudonoise²), σ_sensor that default and σ_pseudonoise the predicted
//!   pseudonoise std of that axis (`three_axis::predict_star_tracker` for this vibration, gyro,
//!   tracker and `--mode` over the whole span, then `estimation::axis_noise`);
//! - `--ekf-arw V`: angle random walk, rad/√s (≥ 0; default 3e-7);
//! - `--ekf-rrw U`: rate random walk, rad/s^{3/2} (≥ 0; default 3e-10);
//! - `--ekf-initial-sigma-arcsec S`: initial attitude σ per axis, arcsec (> 0; default 1e-3 rad
//!   = 206.26…″);
//! - `--ekf-initial-bias-sigma B`: initial bias σ per axis, rad/s (> 0; default 1e-6);
//! - `--ekf-window-s W`: seconds after the first exposure left out of the statistics (≥ 0;
//!   default 200).
//!
//! With any of them the JSON gains one key, `ekf_tuning`: `{"arw": V, "initial_bias_sigma": B,
//! "initial_sigma_arcsec": S, "rrw": U, "sigma_arcsec": [[σx, σy], …], "window_s": W}`, the
//! values used (σ per tracker and focal-plane axis, arcsec). Without them the output is what it
//! was before these flags existed, bit for bit. Measured at C = 0.37, `--mode interpolate`, 3 h:
//! `r` = 0.32975 (default), 0.31789 (`--ekf-sigma-arcsec auto`: σ 4.75″ on the perturbed axes),
//! 0.31285 (the σ = 15″, ARW √10·10⁻⁷, RRW √10·10⁻¹⁰, initial 30″ and 10⁻⁷ rad/s)
//! against 0.30962 for the 1-D closed form; which tuning to choose is measured in
//! `docs/estimation.md`, "Pseudonoise-aware tuning".
//!
//! Measured with the defaults and `--mode interpolate` (release build, 0.03–0.06 s per run):
//! `r` = 0.30960, 0.79166, 0.88056 at C = 0.37, 1.53, 3.3 for both `none` and `bls` (the BLS
//! absorbs nothing of incommensurate pseudonoise), and 0.32975, 0.84254, 0.94008 for `ekf` (its
//! pre-update residuals also carry its prediction error); `q` = 7.17e-4 for all three; `count` is
//! 27 000 per tracker (26 500 for `ekf`). See `docs/reproduction.md`, "Figures 9 and 10".
//!
//! `--export DIR` also writes the run's data into DIR (created if missing), each file atomically:
//! `gyro.csv`, `stars.csv` and `config.csv` (the telemetry and the configuration), `truth.csv`
//! (the true attitude at every exposure), `truth.aem` and `propagated.aem` (CCSDS AEMs of the
//! true and the gyro-propagated attitude at every exposure, epochs counted from `--epoch`, default
//! 2000-01-01T12:00:00, for t = 0, in the time system of `--time-system`, default UTC with its leap
//! seconds; CCSDS 504.0-B-1 (`CCSDS_AEM_VERS = 1.0`) unless `--aem-version 2` asks for 504.0-B-2;
//! `OBJECT_ID` from `--object-id`, default the placeholder designator `0000-000A`)
//! and `summary.json` (the analytic prediction per tracker axis, the resonance classification,
//! the realised zero-weight statistics and the printed object). Formats: `docs/formats.md`;
//! code: `examples/common/export3.rs`. The JSON is printed as without `--export`.
//!
//! Output (without `--ekf-*` flags): `{"trackers": [{"std_arcsec": [sx, sy], "mean_arcsec": [mx, my], "count": n}, …],
//! "perturbed_std_over_amplitude": r, "offaxis_ratio": q}` — per tracker the statistics of the
//! two focal-plane residual angles (arcsec; std about the mean with n − 1) and the number of star
//! residuals; `r` the mean over trackers of the perturbed axis's std divided by A; `q` the largest
//! ratio over trackers of the other axis's std to the perturbed one's. Bad input: exit status 2,
//! one line on stderr, nothing on stdout.
//!
//! Measured with the defaults (3 h, 27 000 residuals per tracker, release build, 0.01–0.08 s per
//! run), `r` against the 1-D closed form for incommensurate cadences (docs/theory.md):
//!
//! | C | interpolate r | closed form | extrapolate r | closed form |
//! |---|---|---|---|---|
//! | 0.1 | 0.02527 | 0.02526 | 0.13797 | 0.13812 |
//! | 0.37 | 0.30960 | 0.30962 | 1.33288 | 1.33195 |
//! | 0.57 | 0.62083 | 0.62090 | 1.81877 | 1.81907 |
//! | 1.53 | 0.79166 | 0.79166 | 1.66440 | 1.66473 |
//! | 3.3 | 0.88056 | 0.88076 | 1.40342 | 1.40451 |
//!
//! At exact resonances the 1-D resonance results hold: C = 1, 2.5 and 10 give r = 0.70704
//! (1/√2) in both modes at rate phase 0, and C = 2.5 at `--rate-phase 90` gives 0.89488 against
//! √(½ + 1/3 − 8/Δ²) = 0.89494. `q` is 7.17e-4 throughout: the cross term of the off-boresight
//! stars (docs/conventions.md, "Perturbed axis"), independent of cadence and mode.

#[path = "common/args.rs"]
mod args;
#[path = "common/estimate3.rs"]
mod estimate3;
#[path = "common/export3.rs"]
mod export3;
#[path = "common/plot.rs"]
mod plot;

use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::estimation::summarize;
use pseudonoise::io::{AemVersion, Epoch, FormatError, TimeSystem};
use pseudonoise::three_axis::{
    AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, StarTracker, paper_trackers, star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
use serde::Serialize;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: three_axis --rate-cadence C --mode interpolate|extrapolate [--hours H]
                  [--star-interval SECONDS] [--amplitude-arcsec A] [--frequency-hz F]
                  [--rate-phase DEG] [--seed N] [--star-noise-arcsec S]
                  [--estimator none|bls|ekf] [--export DIR] [--epoch YYYY-MM-DDThh:mm:ss]
                  [--time-system UTC|TAI|TT|GPS|TDB] [--aem-version 1|2]
                  [--object-id YYYY-NNNP]
                  [--ekf-sigma-arcsec S|auto] [--ekf-arw V] [--ekf-rrw U]
                  [--ekf-initial-sigma-arcsec S] [--ekf-initial-bias-sigma B] [--ekf-window-s W]

The paper's 3-axis simulation: a vibration A sin(wt) about body x, an exact 3-axis gyro and two
star trackers (boresights along body y and z); prints the statistics of the star-tracker
residuals as one line: {\"offaxis_ratio\":q,\"perturbed_std_over_amplitude\":r,
\"trackers\":[{\"count\":n,\"mean_arcsec\":[mx,my],\"std_arcsec\":[sx,sy]},..]}.

Options:
  --rate-cadence C      gyro sample interval, vibration periods (> 0; required)
  --mode interpolate|extrapolate
                        how the attitude between gyro samples is formed (required)
  --hours H             length of the run, hours (> 0; default 3)
  --star-interval SECONDS
                        star-tracker exposure interval, s (> 0; default 2)
  --amplitude-arcsec A  vibration amplitude, arcsec (at least 1e-6, below 324000; default 15)
  --frequency-hz F      vibration frequency, Hz (> 0; default pi/3 = 1.0471975...)
  --rate-phase DEG      vibration phase at the first gyro sample, degrees (default 0)
  --seed N              seed of the star-tracker noise, an integer >= 0 (default 0)
  --star-noise-arcsec S
                        white star-tracker noise per focal-plane axis, 1 sigma, arcsec
                        (>= 0; default 0: exact trackers)
  --estimator none|bls|ekf
                        the attitude the residuals are taken against: the gyro-propagated one
                        (none), batch least squares (bls) or the multiplicative EKF after its
                        200 s convergence window (ekf) (default none)
  --export DIR          also write the run's data into DIR, created if missing
                        (docs/formats.md)
  --epoch YYYY-MM-DDThh:mm:ss[.f]
                        epoch of t = 0 in the exported AEMs, in --time-system; also
                        YYYY-DDDThh:mm:ss[.f], and 23:59:60 at a UTC leap second
                        (needs --export; default 2000-01-01T12:00:00)
  --time-system UTC|TAI|TT|GPS|TDB
                        TIME_SYSTEM of the exported AEMs and of --epoch (needs --export;
                        default UTC, leap seconds counted)
  --aem-version 1|2     CCSDS_AEM_VERS of the exported AEMs: 1 = 504.0-B-1, 2 = 504.0-B-2
                        (needs --export; default 1)
  --object-id YYYY-NNNP
                        OBJECT_ID of the exported AEMs, an international designator: launch
                        year, launch number, piece of 1 to 3 letters (needs --export;
                        default the placeholder 0000-000A)
  --ekf-sigma-arcsec S|auto
                        EKF measurement sigma per focal-plane angle, arcsec (> 0), or auto: per
                        tracker axis sqrt(sensor^2 + predicted pseudonoise^2) (default: the
                        --star-noise-arcsec when > 0, else 1)
  --ekf-arw V           EKF angle random walk, rad/sqrt(s) (>= 0; default 3e-7)
  --ekf-rrw U           EKF rate random walk, rad/s^1.5 (>= 0; default 3e-10)
  --ekf-initial-sigma-arcsec S
                        EKF initial attitude sigma per axis, arcsec (> 0; default 1e-3 rad =
                        206.265)
  --ekf-initial-bias-sigma B
                        EKF initial bias sigma per axis, rad/s (> 0; default 1e-6)
  --ekf-window-s W      EKF seconds left out of the statistics (>= 0; default 200)
  -h, --help            print this help on stdout and exit

The --ekf-* flags need --estimator ekf; with any of them the JSON also has the key
\"ekf_tuning\" (the values used).

Bad arguments: one line on stderr, exit status 2, nothing on stdout.
";

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// Field-of-view half-angle and star spread of the paper layout used here.
const HALF_FOV: f64 = 8.0 * DEG;
const SPREAD: f64 = 3.0 * DEG;
/// Refuse runs that would take hours even in release mode.
const MAX_EXPOSURES: u64 = 200_000_000;
/// The estimators hold every observation (10 per exposure) and gyro sample in memory: refuse
/// runs that would need gigabytes (about 0.5 GB at these limits).
const MAX_ESTIMATED_EXPOSURES: u64 = 500_000;
const MAX_ESTIMATED_GYRO_SAMPLES: f64 = 5e6;

/// The command line, validated.
struct Config {
    rate_cadence: f64,
    mode: Propagation,
    hours: f64,
    star_interval: f64,
    amplitude_arcsec: f64,
    frequency_hz: f64,
    rate_phase_deg: f64,
    seed: u64,
    star_noise_arcsec: f64,
    /// `None` for the gyro-propagated attitude, else the estimator.
    estimator: Option<estimate3::Kind>,
    /// `--export DIR` and the AEM settings.
    export: Option<(std::path::PathBuf, export3::Aem)>,
    /// The `--ekf-*` flags (all `None`/default when none is given).
    tuning: estimate3::EkfTuning,
}

/// `--object-id`: an international designator `YYYY-NNNP` (COSPAR form: launch year, launch
/// number of the year, one to three letters for the piece).
fn object_id(text: &str) -> Result<String, String> {
    let ok = match text.split_once('-') {
        Some((year, rest)) if rest.len() >= 4 && rest.len() <= 6 => {
            let (number, piece) = rest.split_at(3);
            year.len() == 4
                && year.bytes().all(|b| b.is_ascii_digit())
                && number.bytes().all(|b| b.is_ascii_digit())
                && piece.bytes().all(|b| b.is_ascii_uppercase())
        }
        _ => false,
    };
    if ok {
        Ok(text.to_string())
    } else {
        Err(format!(
            "argument `--object-id`: `{}` is not an international designator YYYY-NNNP (e.g. 1996-062A)",
            args::shown(text)
        ))
    }
}

/// `--name` as a finite float ≥ 0, if given.
fn non_negative(a: &args::Args, name: &str) -> Result<Option<f64>, String> {
    match a.f64(name)? {
        Some(x) if x < 0.0 => Err(format!("argument `--{name}` must not be negative, got {x}")),
        other => Ok(other),
    }
}

/// The `--ekf-*` flags, validated; refused unless the estimator is the EKF.
fn ekf_tuning(a: &args::Args, estimator: Option<estimate3::Kind>) -> Result<estimate3::EkfTuning, String> {
    let sigma = match a.raw("ekf-sigma-arcsec") {
        None => estimate3::Sigma::Default,
        Some("auto") => estimate3::Sigma::Auto,
        Some(s) => match a.positive_f64("ekf-sigma-arcsec") {
            Ok(Some(x)) => estimate3::Sigma::Fixed(x),
            _ => {
                return Err(format!(
                    "argument `--ekf-sigma-arcsec` must be a positive number of arcsec or `auto`, got `{}`",
                    args::shown(s)
                ));
            }
        },
    };
    let tuning = estimate3::EkfTuning {
        sigma,
        arw: non_negative(a, "ekf-arw")?,
        rrw: non_negative(a, "ekf-rrw")?,
        initial_sigma_arcsec: a.positive_f64("ekf-initial-sigma-arcsec")?,
        initial_bias_sigma: a.positive_f64("ekf-initial-bias-sigma")?,
        window_s: non_negative(a, "ekf-window-s")?,
    };
    if estimator != Some(estimate3::Kind::Ekf) {
        let given = EKF_FLAGS.iter().find(|f| a.raw(f).is_some());
        if let Some(flag) = given {
            return Err(format!("argument `--{flag}` needs `--estimator ekf`"));
        }
    }
    Ok(tuning)
}

/// The flags of the EKF tuning.
const EKF_FLAGS: [&str; 6] = [
    "ekf-sigma-arcsec",
    "ekf-arw",
    "ekf-rrw",
    "ekf-initial-sigma-arcsec",
    "ekf-initial-bias-sigma",
    "ekf-window-s",
];

impl Config {
    fn parse() -> Result<Self, String> {
        let a = args::Args::from_env(USAGE)?;
        let mode = match a.choice("mode", &["interpolate", "extrapolate"])? {
            Some("interpolate") => Propagation::Interpolate,
            Some(_) => Propagation::Extrapolate,
            None => return Err("missing required argument `--mode`".into()),
        };
        let amplitude_arcsec = a.positive_f64("amplitude-arcsec")?.unwrap_or(15.0);
        // Unit vectors resolve directions to ~1e-16 rad ≈ 2e-11″: far smaller amplitudes would
        // report rounding, not pseudonoise.
        if amplitude_arcsec < 1e-6 {
            return Err(format!(
                "argument `--amplitude-arcsec` must be at least 1e-6, got {amplitude_arcsec:?}"
            ));
        }
        // Consecutive gyro samples may differ by up to 2A; the rotation between them must stay
        // below π for the rate to be defined (docs/conventions.md).
        if amplitude_arcsec >= 90.0 * 3600.0 {
            return Err(format!(
                "argument `--amplitude-arcsec` must be below 324000 (90°), got {amplitude_arcsec}"
            ));
        }
        let star_noise_arcsec = a.f64("star-noise-arcsec")?.unwrap_or(0.0);
        if star_noise_arcsec < 0.0 {
            return Err(format!(
                "argument `--star-noise-arcsec` must not be negative, got {star_noise_arcsec}"
            ));
        }
        let estimator = match a.choice("estimator", &["none", "bls", "ekf"])? {
            None | Some("none") => None,
            Some("bls") => Some(estimate3::Kind::Bls),
            Some(_) => Some(estimate3::Kind::Ekf),
        };
        let system =
            a.choice("time-system", &["UTC", "TAI", "TT", "GPS", "TDB"])?.and_then(TimeSystem::from_keyword);
        let epoch = a.raw("epoch").unwrap_or("2000-01-01T12:00:00");
        let epoch = Epoch::parse_in(epoch, system.unwrap_or(TimeSystem::Utc)).map_err(|e| match e {
            FormatError::NotALeapSecond { .. } => format!(
                "argument `--epoch`: `{}` is not a leap second of {}",
                args::shown(epoch),
                system.unwrap_or(TimeSystem::Utc)
            ),
            _ => format!(
                "argument `--epoch`: `{}` is not a YYYY-MM-DDThh:mm:ss[.f] or YYYY-DDDThh:mm:ss[.f] epoch",
                args::shown(epoch)
            ),
        })?;
        let version = match a.choice("aem-version", &["1", "2"])? {
            Some("2") => AemVersion::V2,
            _ => AemVersion::V1,
        };
        let object_id = a.raw("object-id").map(object_id).transpose()?;
        let export = match a.raw("export") {
            Some("") => return Err("argument `--export` needs a directory".into()),
            Some(dir) => Some((
                std::path::PathBuf::from(dir),
                export3::Aem {
                    epoch,
                    time_system: system,
                    version,
                    object_id: object_id.unwrap_or_else(|| "0000-000A".into()),
                },
            )),
            None => {
                for flag in ["epoch", "time-system", "aem-version", "object-id"] {
                    if a.raw(flag).is_some() {
                        return Err(format!("argument `--{flag}` needs `--export`"));
                    }
                }
                None
            }
        };
        let tuning = ekf_tuning(&a, estimator)?;
        Ok(Self {
            tuning,
            export,
            estimator,
            rate_cadence: a.required_positive_f64("rate-cadence")?,
            mode,
            hours: a.positive_f64("hours")?.unwrap_or(3.0),
            star_interval: a.positive_f64("star-interval")?.unwrap_or(2.0),
            amplitude_arcsec,
            frequency_hz: a.positive_f64("frequency-hz")?.unwrap_or(std::f64::consts::PI / 3.0),
            rate_phase_deg: a.f64("rate-phase")?.unwrap_or(0.0),
            seed: a.u64("seed")?.unwrap_or(0),
            star_noise_arcsec,
        })
    }

    /// The number of exposures t = jΔ strictly below the span's end.
    fn exposures(&self) -> Result<u64, String> {
        let end = self.hours * 3600.0;
        let estimate = (end / self.star_interval).ceil();
        if estimate.is_nan() || estimate > MAX_EXPOSURES as f64 {
            return Err(format!("{estimate} exposures requested, at most {MAX_EXPOSURES} supported"));
        }
        let below = |j: u64| Time::on_grid(0.0, self.star_interval, j as i64).value() < end;
        let mut n = estimate as u64;
        while n > 0 && !below(n - 1) {
            n -= 1;
        }
        while below(n) {
            n += 1;
        }
        Ok(n.max(1))
    }
}

/// The JSON object printed on stdout (keys in alphabetical order, as the output has always had
/// them).
#[derive(Serialize)]
struct Printed {
    /// Only with an `--ekf-*` flag.
    #[serde(skip_serializing_if = "Option::is_none")]
    ekf_tuning: Option<PrintedTuning>,
    offaxis_ratio: f64,
    perturbed_std_over_amplitude: f64,
    trackers: Vec<PrintedTracker>,
}

/// The EKF tuning used, [`Printed::ekf_tuning`] (keys in alphabetical order).
#[derive(Serialize)]
struct PrintedTuning {
    arw: f64,
    initial_bias_sigma: f64,
    initial_sigma_arcsec: f64,
    rrw: f64,
    /// Per tracker, `[σx, σy]`, arcsec.
    sigma_arcsec: Vec<[f64; 2]>,
    window_s: f64,
}

/// One entry of [`Printed::trackers`].
#[derive(Serialize)]
struct PrintedTracker {
    count: u64,
    mean_arcsec: [f64; 2],
    std_arcsec: [f64; 2],
}

/// Statistics of one tracker: `(std, mean)` per focal-plane axis (arcsec) and the count.
struct TrackerStats {
    std: [f64; 2],
    mean: [f64; 2],
    count: u64,
    perturbed: usize,
}

/// Residual statistics of one tracker against an attitude estimate. Any [`AttitudeEstimate`]
/// plugs in here: the gyro-propagated one today, an estimator's solution later.
fn tracker_statistics<M, C, E>(
    motion: &M,
    tracker: &StarTracker<f64, C>,
    estimate: E,
    exposures: u64,
    axis: &Unit<Vector3<f64>>,
) -> Result<TrackerStats, String>
where
    M: AttitudeMotion<f64>,
    C: AsRef<[Unit<Vector3<f64>>]>,
    E: AttitudeEstimate<f64>,
{
    let summary = star_residuals(motion, tracker, estimate, Span::first(exposures))
        .map_err(|e| e.to_string())?
        .summary();
    let mut std = [0.0; 2];
    let mut mean = [0.0; 2];
    for i in 0..2 {
        let s = summary.focal_plane[i]
            .statistics()
            .ok_or_else(|| format!("tracker {} observed no star", tracker.id()))?;
        std[i] = s.std;
        mean[i] = s.mean;
    }
    let gain = tracker.focal_plane_motion(axis);
    let perturbed = if gain.x.abs() > gain.y.abs() { 0 } else { 1 };
    Ok(TrackerStats { std, mean, count: summary.count(), perturbed })
}

fn run(cfg: &Config) -> Result<Printed, String> {
    let err = |e: pseudonoise::three_axis::ThreeAxisError| e.to_string();
    let vibration =
        Sinusoid::new(cfg.amplitude_arcsec * ARCSEC, cfg.frequency_hz, 0.0).map_err(|e| e.to_string())?;
    let base = UnitQuaternion::identity();
    let axis = Vector3::x_axis();
    let motion = pseudonoise::three_axis::SingleAxisOscillation::new(base, axis.into_inner(), vibration)
        .map_err(err)?;
    let exposures = cfg.exposures()?;
    // The vibration phase ωt equals the rate phase (mod 360°) at t₀ = (phase/360°)·P, the first
    // such instant at or after t = 0.
    let t0 = cfg.rate_phase_deg.rem_euclid(360.0) / 360.0 * vibration.period();
    let gyro_interval = cfg.rate_cadence * vibration.period();
    // Gyro sample indices must stay exact in f64 over the span.
    let gyro_samples = (cfg.hours * 3600.0 + t0) / gyro_interval;
    if gyro_samples.is_nan() || gyro_samples >= 2f64.powi(52) {
        return Err(format!(
            "--rate-cadence {:?} is too small for a {:?} h span",
            cfg.rate_cadence, cfg.hours
        ));
    }
    let gyro_schedule = Schedule::new(t0, gyro_interval).map_err(|e| format!("gyro schedule: {e}"))?;
    let gyro = Gyro3::ideal(gyro_schedule).with_reference(t0).map_err(err)?;
    let stars = Schedule::new(0.0, cfg.star_interval).map_err(|e| format!("star schedule: {e}"))?;
    let mut trackers = Vec::new();
    for tracker in paper_trackers(&base, &axis.into_inner(), stars, HALF_FOV, SPREAD).map_err(err)? {
        trackers.push(tracker.with_noise_arcsec(cfg.star_noise_arcsec, cfg.seed).map_err(err)?);
    }
    let mut tuning_used = None;
    let stats = match cfg.estimator {
        // The paper's "perfect filter with zero sensor weight": no estimator.
        None => trackers
            .iter()
            .map(|t| {
                let estimate = GyroPropagated::exact(&motion, gyro, cfg.mode);
                tracker_statistics(&motion, t, estimate, exposures, &axis)
            })
            .collect::<Result<Vec<_>, _>>()?,
        Some(kind) => {
            if exposures > MAX_ESTIMATED_EXPOSURES || gyro_samples > MAX_ESTIMATED_GYRO_SAMPLES {
                return Err(format!(
                    "--estimator {} holds all data in memory: at most {MAX_ESTIMATED_EXPOSURES} exposures \
                     and {MAX_ESTIMATED_GYRO_SAMPLES:e} gyro samples, got {exposures} and {gyro_samples:.0}",
                    kind.name()
                ));
            }
            let noise = estimate3::measurement_noise(cfg.star_noise_arcsec)?;
            let ekf = match kind {
                estimate3::Kind::Bls => None,
                estimate3::Kind::Ekf => {
                    let filter = cfg.tuning.filter(noise)?;
                    let span = cfg.hours * 3600.0;
                    let noises = cfg.tuning.axis_noise(noise, &motion, &gyro, &trackers, cfg.mode, span)?;
                    if cfg.tuning != estimate3::EkfTuning::default() {
                        tuning_used = Some(printed_tuning(&filter, &noises));
                    }
                    Some((filter, noises))
                }
            };
            estimated_statistics(kind, cfg, &motion, &gyro, &trackers, exposures, &axis, ekf.as_ref())?
        }
    };
    let mut out = Vec::new();
    let mut ratio_sum = 0.0;
    let mut offaxis: f64 = 0.0;
    for s in &stats {
        let (p, o) = (s.perturbed, 1 - s.perturbed);
        ratio_sum += s.std[p] / cfg.amplitude_arcsec;
        let q = if s.std[p] > 0.0 { s.std[o] / s.std[p] } else { 0.0 };
        offaxis = offaxis.max(q);
        out.push(PrintedTracker { count: s.count, mean_arcsec: s.mean, std_arcsec: s.std });
    }
    let r = ratio_sum / out.len() as f64;
    let value = Printed {
        ekf_tuning: tuning_used,
        offaxis_ratio: offaxis,
        perturbed_std_over_amplitude: r,
        trackers: out,
    };
    if let Some((dir, aem)) = &cfg.export {
        export(cfg, dir, aem, &motion, &gyro, &trackers, exposures, &value)?;
    }
    Ok(value)
}

/// `--export DIR`: see the module docs and `examples/common/export3.rs`.
#[allow(clippy::too_many_arguments)]
fn export<C: AsRef<[Unit<Vector3<f64>>]>>(
    cfg: &Config,
    dir: &std::path::Path,
    aem: &export3::Aem,
    motion: &pseudonoise::three_axis::SingleAxisOscillation<f64, Sinusoid<f64>>,
    gyro: &Gyro3<f64>,
    trackers: &[StarTracker<f64, C>],
    exposures: u64,
    printed: &Printed,
) -> Result<(), String> {
    if exposures > MAX_ESTIMATED_EXPOSURES {
        return Err(format!(
            "--export holds all data in memory: at most {MAX_ESTIMATED_EXPOSURES} exposures, got {exposures}"
        ));
    }
    let gyro_samples = cfg.hours * 3600.0 / gyro.schedule().interval();
    if gyro_samples > MAX_ESTIMATED_GYRO_SAMPLES {
        return Err(format!(
            "--export holds all data in memory: at most {MAX_ESTIMATED_GYRO_SAMPLES:e} gyro samples, got {gyro_samples:.0}"
        ));
    }
    let run =
        export3::Run { motion, gyro, trackers, exposures, mode: cfg.mode, seed: cfg.seed, aem, printed };
    export3::export(dir, &run)
}

/// The EKF's filter and its measurement noise per tracker axis `[x, y]`.
type EkfSetup =
    (pseudonoise::estimation::Mekf<f64>, Vec<[pseudonoise::estimation::MeasurementNoise<f64>; 2]>);

/// The EKF tuning as printed: the filter's settings and the σ per tracker axis.
fn printed_tuning(
    filter: &pseudonoise::estimation::Mekf<f64>,
    noises: &[[pseudonoise::estimation::MeasurementNoise<f64>; 2]],
) -> PrintedTuning {
    let q = filter.process_noise();
    let (a, b) = filter.initial_sigmas();
    PrintedTuning {
        arw: q.angle_random_walk(),
        initial_bias_sigma: b,
        initial_sigma_arcsec: a * pseudonoise::three_axis::ARCSEC_PER_RAD,
        rrw: q.rate_random_walk(),
        sigma_arcsec: noises.iter().map(|n| n.map(|n| n.sigma_arcsec())).collect(),
        window_s: filter.convergence_window(),
    }
}

/// Residual statistics per tracker against an estimator's attitude (see the module docs); `ekf`
/// is the EKF's filter and measurement noise per tracker axis (`None` for the BLS).
#[allow(clippy::too_many_arguments)]
fn estimated_statistics<M, C>(
    kind: estimate3::Kind,
    cfg: &Config,
    motion: &M,
    gyro: &Gyro3<f64>,
    trackers: &[StarTracker<f64, C>],
    exposures: u64,
    axis: &Unit<Vector3<f64>>,
    ekf: Option<&EkfSetup>,
) -> Result<Vec<TrackerStats>, String>
where
    M: AttitudeMotion<f64>,
    C: AsRef<[Unit<Vector3<f64>>]>,
{
    let data = estimate3::collect(motion, gyro, trackers, exposures)?;
    let residuals = match ekf {
        Some((filter, noises)) => estimate3::ekf_residuals(&data, cfg.mode, filter, noises)?.residuals,
        None => {
            let noise = estimate3::measurement_noise(cfg.star_noise_arcsec)?;
            estimate3::residuals(kind, &data, cfg.mode, noise)?
        }
    };
    let window = ekf.map_or(200.0, |(f, _)| f.convergence_window());
    let summaries = summarize(&residuals, trackers.len(), None);
    let mut out = Vec::new();
    for (tracker, s) in trackers.iter().zip(&summaries) {
        let (Some(x), Some(y)) = (s.focal_plane[0].statistics(), s.focal_plane[1].statistics()) else {
            return Err(match kind {
                estimate3::Kind::Ekf => format!(
                    "--estimator ekf: tracker {} has no residual after the {window} s convergence window \
                     (--hours {:?} is too short)",
                    tracker.id(),
                    cfg.hours
                ),
                estimate3::Kind::Bls => format!("tracker {} observed no star", tracker.id()),
            });
        };
        let gain = tracker.focal_plane_motion(axis);
        let perturbed = if gain.x.abs() > gain.y.abs() { 0 } else { 1 };
        out.push(TrackerStats { std: [x.std, y.std], mean: [x.mean, y.mean], count: x.count, perturbed });
    }
    Ok(out)
}

fn main() {
    let cfg = Config::parse().unwrap_or_else(|e| args::fail(e));
    let value = run(&cfg).unwrap_or_else(|e| args::fail(e));
    match serde_json::to_string(&value) {
        Ok(json) => println!("{json}"),
        Err(e) => args::fail(format!("cannot format the result: {e}")),
    }
}
