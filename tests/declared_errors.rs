//! The analytic prediction with declared sensor errors (issue 12; `docs/theory.md`, section 13
//! "Declared sensor errors"): time-tag delays, biases, drifts and white noise in closed form,
//! quantized and undeclared sensors simulated.
//!
//! References, all independent of the code under test:
//! - a composite Simpson quadrature of `½∫|g_α(u)|² du`, `g_α = e^{i(uΔ+α)} − (1−u) − u e^{iΔ}`,
//!   written out here from the definition (section 13);
//! - the time-domain engine `residuals` run with the *real* sensors (`Gyro::with_delay`,
//!   `with_angle_noise`, `with_bias`; `DisplacementSensor::with_delay`, `with_bias`,
//!   `with_noise`, `with_quantum`), or with sensor types written in this file, over long runs;
//! - the `simulate` example run with the same flags as the `predict` example.
//!
//! Long-run tolerances. Deterministic parts: the measurement phases are a Kronecker sequence,
//! whose averages converge like `log N / N`; with `N ≥ 2·10⁵` a tolerance of `2·10⁻³` of the
//! amplitude is far above that (the runs without noise agree to ~1e-5). Noise parts: five
//! standard errors. The sample mean of the noise has standard error `σ_n √(k/N)`, where
//! `k = 1 + 2 h_g/h_s` bounds the inflation by the gyro noise sample that consecutive
//! measurements share; the sample variance has standard error
//! `√(2k/N)·σ_n² + 2√(k/N)·σ_n σ_d` (noise variance plus the noise–pseudonoise cross term), turned
//! into a std error by dividing by `2·std`.

use pseudonoise::analytic::{
    AnalyticError, Method, Window, delayed_incommensurate_std, incommensurate_std, predict, predict_sensors,
    predict_unsampled,
};
use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::{
    AttitudeSensor, Declared, DisplacementSensor, Gyro, GyroSample, Measurement, MultiTone, Propagation,
    RateSensor, Sampled, Schedule, Sinusoid, Span, Vibration, residuals,
};
use serde_json::Value;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;
#[path = "common/user_sensors.rs"]
mod user_sensors;
use user_sensors::LateGyro;

const MODES: [Propagation; 2] = [Propagation::Interpolate, Propagation::Extrapolate];

/// `½∫|g_α(u)|² du` over the positions of `mode` by composite Simpson (4000 panels; the
/// integrand is smooth with derivatives of order `(2πc)⁴`, so the error is below 1e-13 for the
/// cadences used), as a std.
fn quadrature_std(c: f64, lag: f64, mode: Propagation) -> f64 {
    let (a, b) = match mode {
        Propagation::Interpolate => (0.0, 1.0),
        Propagation::Extrapolate => (1.0, 2.0),
    };
    let (d, alpha) = (TAU * c, TAU * lag);
    let f = |u: f64| {
        let re = (u * d + alpha).cos() - (1.0 - u) - u * d.cos();
        let im = (u * d + alpha).sin() - u * d.sin();
        0.5 * (re * re + im * im)
    };
    let n = 4000;
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    (sum * h / 3.0).sqrt()
}

#[test]
fn delayed_closed_form_matches_quadrature() {
    for mode in MODES {
        for c in [0.05, 0.3, 0.57, 1.3, 2.7] {
            for lag in [0.0, 0.01, 0.13, -0.2, 0.5, 3.25] {
                let closed = delayed_incommensurate_std(c, lag, mode).unwrap();
                let quad = quadrature_std(c, lag, mode);
                // Both are accurate to ~1e-13 (closed form: rounding; Simpson: see above).
                assert!((closed - quad).abs() < 1e-10, "{mode:?} c={c} lag={lag}: {closed} vs {quad}");
            }
        }
    }
    // Interpolation depends on cos α only: a lead and a lag of the same size agree.
    let i = Propagation::Interpolate;
    let (lead, lag) = (
        delayed_incommensurate_std(0.3_f64, -0.1, i).unwrap(),
        delayed_incommensurate_std(0.3_f64, 0.1, i).unwrap(),
    );
    assert!((lead - lag).abs() < 1e-14);
    // Extrapolation does not: the quadrature tells the two apart, and so must the closed form.
    let e = Propagation::Extrapolate;
    let (qlead, qlag) = (quadrature_std(0.3, -0.1, e), quadrature_std(0.3, 0.1, e));
    assert!((qlead - qlag).abs() > 0.1);
    assert!((delayed_incommensurate_std(0.3, -0.1, e).unwrap() - qlead).abs() < 1e-10);
}

/// Mean and std (n − 1) of the engine's pseudonoise for the first `n` measurements.
fn engine<G: RateSensor<f64>, S: AttitudeSensor<f64>>(
    v: &Sinusoid<f64>,
    gyro: &G,
    sensor: &S,
    mode: Propagation,
    n: u64,
) -> (f64, f64) {
    let s = residuals(v, gyro, sensor, mode, Span::first(n)).unwrap().summary();
    (s.mean().unwrap(), s.std().unwrap())
}

/// Five standard errors of the long-run mean and std (module docs), for noise std `sn`,
/// deterministic std `sd`, total std `st`, `n` measurements and sharing factor `k`.
fn noise_tolerances(sn: f64, sd: f64, st: f64, n: f64, k: f64) -> (f64, f64) {
    let mean = 5.0 * sn * (k / n).sqrt() + 2e-3;
    let var = 5.0 * ((2.0 * k / n).sqrt() * sn * sn + 2.0 * (k / n).sqrt() * sn * sd);
    (mean, var / (2.0 * st) + 2e-3)
}

#[test]
fn incommensurate_delay_bias_and_noise_match_the_engine() {
    // Amplitude 2 at 1.7 Hz; rate cadence 0.3√2, sensor cadence 0.1√3 (incommensurate with the
    // vibration and with each other).
    let v = Sinusoid::new(2.0, 1.7, 0.3).unwrap();
    let (hg, hs) = (0.3 * 2f64.sqrt() / 1.7, 0.1 * 3f64.sqrt() / 1.7);
    let (dg, ds, b, sg, ss) = (0.031, 0.007, 0.5, 0.2, 0.3);
    let n = 400_000;
    for mode in MODES {
        let gyro = Gyro::ideal(Schedule::new(0.013, hg).unwrap())
            .with_delay(dg)
            .unwrap()
            .with_angle_noise(sg, 5)
            .unwrap();
        let sensor = DisplacementSensor::exact(Schedule::new(0.0071, hs).unwrap())
            .with_delay(ds)
            .unwrap()
            .with_bias(b)
            .unwrap()
            .with_noise(ss, 9)
            .unwrap();
        let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded).unwrap();
        assert_eq!(p.method, Method::Incommensurate);
        let (mean, std) = engine(&v, &gyro, &sensor, mode, n);
        let w = if mode == Propagation::Interpolate { 2.0 / 3.0 } else { 8.0 / 3.0 };
        let sn = (ss * ss + sg * sg * w).sqrt();
        let sd = 2.0 * delayed_incommensurate_std(1.7 * hg, 1.7 * (dg - ds), mode).unwrap();
        let (tm, ts) = noise_tolerances(sn, sd, p.std, n as f64, 1.0 + 2.0 * hg / hs);
        assert!((p.mean - mean).abs() < tm, "{mode:?}: mean {} vs engine {mean} (tol {tm})", p.mean);
        assert!((p.std - std).abs() < ts, "{mode:?}: std {} vs engine {std} (tol {ts})", p.std);
        // The effects are far larger than the tolerance: ignoring them would fail.
        let ideal = 2.0 * incommensurate_std(1.7 * hg, mode).unwrap();
        assert!((ideal - std).abs() > 10.0 * ts && mean.abs() > 10.0 * tm, "{mode:?}: {ideal} {std}");
    }
}

/// The engine over `n` measurements and the prediction over an unbounded window agree to
/// `tol` (deterministic cases: no noise).
fn check_deterministic<G: RateSensor<f64>, S: AttitudeSensor<f64>>(
    v: &Sinusoid<f64>,
    gyro: &G,
    sensor: &S,
    mode: Propagation,
    method: Method,
) {
    let p = predict_sensors(v, gyro, sensor, mode, Window::Unbounded).unwrap();
    assert_eq!(p.method, method, "{mode:?}");
    let (mean, std) = engine(v, gyro, sensor, mode, 200_000);
    assert!((p.mean - mean).abs() < 2e-3, "{mode:?} {method:?}: mean {} vs engine {mean}", p.mean);
    assert!((p.std - std).abs() < 2e-3, "{mode:?} {method:?}: std {} vs engine {std}", p.std);
}

#[test]
fn resonances_and_locks_include_the_delays() {
    // Unit vibration: time in periods. Delays that move the phase by 0.08 and 0.02 cycles.
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let irrational = 0.1 * 3f64.sqrt(); // a sensor cadence incommensurate with everything
    for mode in MODES {
        // Rate resonances c = 1/2 (gyro phase 40°), c = 1 (phase 30°), c = 7/2 (phase 10°).
        for (c, start) in [(0.5, 40.0 / 360.0), (1.0, 30.0 / 360.0), (3.5, 10.0 / 360.0)] {
            let gyro = Gyro::ideal(Schedule::new(start, c).unwrap()).with_delay(0.08).unwrap();
            let sensor =
                DisplacementSensor::exact(Schedule::new(0.01, irrational).unwrap()).with_delay(0.02).unwrap();
            check_deterministic(&v, &gyro, &sensor, mode, Method::RateResonance);
        }
        // Sensor resonances (integer and half-integer) with an incommensurate gyro.
        // Rate cadences below and above 2 (the law's quadrature and closed-form branches).
        for rc in [0.3 * 2f64.sqrt(), 2.3 * 2f64.sqrt()] {
            for sc in [1.0, 0.5, 2.0] {
                let gyro = Gyro::ideal(Schedule::new(0.0, rc).unwrap()).with_delay(0.08).unwrap();
                let sensor =
                    DisplacementSensor::exact(Schedule::new(0.11, sc).unwrap()).with_delay(0.02).unwrap();
                check_deterministic(&v, &gyro, &sensor, mode, Method::SensorResonance);
            }
        }
        // Gyro–sensor lock: sensor interval 2/3 of the gyro's, both incommensurate with the
        // vibration: three positions u.
        let hg = 0.3 * 2f64.sqrt();
        let gyro = Gyro::ideal(Schedule::new(0.0, hg).unwrap()).with_delay(0.08).unwrap();
        let sensor =
            DisplacementSensor::exact(Schedule::new(0.05, hg * 2.0 / 3.0).unwrap()).with_delay(0.02).unwrap();
        check_deterministic(&v, &gyro, &sensor, mode, Method::GyroSensorLock { positions: 3 });
    }
}

#[test]
fn enumeration_includes_the_delays() {
    // Both cadences rational (0.3 and 0.0731): the prediction enumerates one joint period,
    // lcm(1, 3/10, 731/10⁴) = 2193 vibration periods, 2193/0.0731 = 30000 measurements. The reference is a long run with the gyro written above.
    let v = Sinusoid::unit(0.0_f64).unwrap();
    for mode in MODES {
        let gyro = LateGyro { schedule: Schedule::new(0.0, 0.3).unwrap(), delay: 0.045 };
        let sensor = Schedule::new(0.0, 0.0731).unwrap();
        let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded).unwrap();
        assert_eq!(p.method, Method::Enumeration { count: 30_000 });
        // 2·10⁵ measurements are 6 joint periods and a fraction: the averages agree to the
        // fraction's weight, below 1e-3.
        let (mean, std) = engine(&v, &gyro, &sensor, mode, 200_000);
        assert!(
            (p.mean - mean).abs() < 2e-3 && (p.std - std).abs() < 2e-3,
            "{mode:?}: {p:?} vs {mean} {std}"
        );
        // The delay matters: the ideal enumeration is far off.
        let ideal =
            predict(&v, &Schedule::new(0.0, 0.3).unwrap(), Some(&sensor), mode, Window::Unbounded).unwrap();
        assert!((ideal.std - std).abs() > 0.05, "{mode:?}");
    }
}

#[test]
fn gyro_noise_weight_follows_the_positions() {
    // Gyro angle noise only (σ_g = 1 on a unit vibration): the variance grows by σ_g² times
    // E[(1−u)² + u²]: 2/3 and 8/3 for uniform positions, (1−u)² + u² at a fixed position.
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let sg = 1.0;
    let hg = 0.3 * 2f64.sqrt();
    let n = 300_000;
    for mode in MODES {
        let noisy = Gyro::ideal(Schedule::new(0.0, hg).unwrap()).with_angle_noise(sg, 21).unwrap();
        // Uniform positions: an incommensurate sensor.
        let sensor = Schedule::new(0.003, 0.1 * 3f64.sqrt()).unwrap();
        let p = predict_sensors(&v, &noisy, &sensor, mode, Window::Unbounded).unwrap();
        let (mean, std) = engine(&v, &noisy, &sensor, mode, n);
        let w: f64 = if mode == Propagation::Interpolate { 2.0 / 3.0 } else { 8.0 / 3.0 };
        let sd = incommensurate_std(hg, mode).unwrap();
        let (tm, ts) =
            noise_tolerances(sg * w.sqrt(), sd, p.std, n as f64, 1.0 + 2.0 * hg / sensor.interval());
        assert!((p.mean - mean).abs() < tm && (p.std - std).abs() < ts, "{mode:?}: {p:?} vs {mean} {std}");
        // One measurement in the middle of every gyro interval: u = ½ (interpolation, weight ½)
        // or 3/2 (extrapolation, weight ¼ + 9/4 = 5/2) exactly, not the uniform averages.
        let mid = Schedule::new(hg / 2.0, hg).unwrap();
        let p = predict_sensors(&v, &noisy, &mid, mode, Window::Unbounded).unwrap();
        let fixed: f64 = if mode == Propagation::Interpolate { 0.5 } else { 2.5 };
        let ideal =
            predict(&v, &Schedule::new(0.0, hg).unwrap(), Some(&mid), mode, Window::Unbounded).unwrap();
        let (_, std) = engine(&v, &noisy, &mid, mode, n);
        let (_, ts) = noise_tolerances(sg * fixed.sqrt(), ideal.std, p.std, n as f64, 1.0);
        assert!((p.std - std).abs() < ts, "{mode:?}: fixed position {} vs engine {std}", p.std);
        let uniform = (ideal.std.powi(2) + sg * sg * w).sqrt();
        // (Twice the tolerance: extrapolation's 5/2 and 8/3 are close, variances 1/6 apart.)
        assert!(
            (uniform - std).abs() > 2.0 * ts,
            "{mode:?}: the position matters ({uniform} vs {std}, tol {ts})"
        );
    }
}

#[test]
fn a_drift_needs_a_finite_window() {
    // A gyro rate bias of 10⁻³ per period: p gains −r·t. Over a window of 2000 periods starting
    // at 0 the mean is −r·1000 = −1 and the drift's std r·2000/√12 = 0.577 adds to the variance.
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let r = 1e-3;
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.3 * 2f64.sqrt()).unwrap()).with_bias(r).unwrap();
    let sensor = Schedule::new(0.0, 0.1 * 3f64.sqrt()).unwrap();
    for mode in MODES {
        assert_eq!(
            predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded),
            Err(AnalyticError::UnboundedDrift { rate: -r })
        );
        let err = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded).unwrap_err().to_string();
        assert_eq!(
            err,
            "a net rate bias of -0.001 rad/s makes the pseudonoise drift without bound: predict over a finite window"
        );
        let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Duration(2000.0)).unwrap();
        let s =
            residuals(&v, &gyro, &sensor, mode, Span::Times { start: 0.0, end: 2000.0 }).unwrap().summary();
        // The oscillation–drift cross term over 2000 periods is O(1/2000) of the amplitude.
        assert!((p.mean - s.mean().unwrap()).abs() < 2e-3, "{mode:?}: {p:?} vs {:?}", s.mean());
        assert!((p.std - s.std().unwrap()).abs() < 2e-3, "{mode:?}: {p:?} vs {:?}", s.std());
        assert!((p.mean + 1.0).abs() < 1e-3, "{mode:?}");
    }
}

#[test]
fn quantization_is_simulated_with_the_real_sensor() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let mode = Propagation::Interpolate;
    let gyro = Schedule::new(0.0, 0.3 * 2f64.sqrt()).unwrap();
    let q = 0.05;
    let sensor =
        DisplacementSensor::exact(Schedule::new(0.0, 0.1 * 3f64.sqrt()).unwrap()).with_quantum(q).unwrap();
    let refused = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded);
    assert!(matches!(refused, Err(AnalyticError::NeedsSensorSimulation { .. })), "{refused:?}");
    let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Duration(20_000.0)).unwrap();
    // Reference: the quantized pseudonoise written out here, measurement by measurement, over
    // the window's tags t_j = j·h_s < 20000: p = q·round(sin 2πt/q) − the line through the gyro
    // samples at ⌊t/h_g⌋·h_g and one interval later (rounding-level agreement).
    let (hg, hs) = (gyro.interval(), sensor.schedule().interval());
    let mut values = Vec::new();
    let mut j = 0u32;
    while f64::from(j) * hs < 20_000.0 {
        let t = f64::from(j) * hs;
        let t0 = (t / hg).floor() * hg;
        let u = (t - t0) / hg;
        let line = (1.0 - u) * (TAU * t0).sin() + u * (TAU * (t0 + hg)).sin();
        values.push(q * ((TAU * t).sin() / q).round() - line);
        j += 1;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let std = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert_eq!(p.method, Method::Simulation { count: values.len() as u64 });
    assert!((p.mean - mean).abs() < 1e-9 && (p.std - std).abs() < 1e-9, "{p:?} vs {mean} {std}");
    // Why no closed form: the textbook "uniform rounding error, variance q²/12" misses the
    // correlation of the rounding error with the signal, here by several times q²/12.
    let s = incommensurate_std(hg, mode).unwrap();
    assert!(p.std * p.std - s * s > 2.0 * q * q / 12.0, "{} vs {s}", p.std);
    // The classification still describes the cadences.
    assert!(p.rate_resonance.is_some() && p.sensor_resonance.is_some());
    // Without a schedule there is nothing to simulate with.
    let d = Declared::new(0.0, 0.0, 0.0, 0.0, Some(q)).unwrap();
    let refused = predict_unsampled(&v, &gyro, d, mode, Window::Duration(10.0));
    assert!(matches!(refused, Err(AnalyticError::NeedsSensorSimulation { .. })), "{refused:?}");
}

/// A tracker that declares nothing: a constant bias the prediction cannot know about.
struct SecretBias {
    schedule: Schedule<f64>,
}

impl Sampled<f64> for SecretBias {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
}

impl<A: Attitude<f64>> AttitudeSensor<f64, A> for SecretBias {
    fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
        let tag = self.schedule.tag(j);
        Measurement { index: j, time: tag, value: truth.attitude_at(tag).perturbed([0.25, 0.0, 0.0]) }
    }
}

#[test]
fn an_undeclared_sensor_is_simulated_not_idealised() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let mode = Propagation::Extrapolate;
    let gyro = Schedule::new(0.0, 0.3 * 2f64.sqrt()).unwrap();
    let sensor = SecretBias { schedule: Schedule::new(0.0, 0.1 * 3f64.sqrt()).unwrap() };
    let refused = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded);
    assert!(matches!(refused, Err(AnalyticError::NeedsSensorSimulation { .. })), "{refused:?}");
    let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Duration(5000.0)).unwrap();
    assert!(matches!(p.method, Method::Simulation { .. }));
    // The ideal answer would have mean 0; the simulation sees the bias (perturbed adds +δ in 1-D).
    assert!((p.mean - 0.25).abs() < 2e-3, "{p:?}");
    let s = incommensurate_std(gyro.interval(), mode).unwrap();
    assert!((p.std - s).abs() < 2e-3, "{p:?} vs {s}");
}

#[test]
fn unsampled_sensor_errors() {
    // No sensor schedule: uniformly distributed phases, with the sensor's declared bias, noise
    // and delay (σ_s² adds; the delay lags the gyro's instants by −D_s).
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.37).unwrap()).with_delay(0.05).unwrap();
    for mode in MODES {
        let d = Declared::new(0.02, -0.1, 0.0, 0.2, None).unwrap();
        let p = predict_unsampled(&v, &gyro, d, mode, Window::Unbounded).unwrap();
        let q = quadrature_std(0.37, 0.05 - 0.02, mode);
        assert!((p.mean + 0.1).abs() < 1e-15, "{mode:?}");
        assert!((p.std - (q * q + 0.04).sqrt()).abs() < 1e-10, "{mode:?}");
        // `predict` with no sensor schedule is the exact unsampled sensor.
        let bare = predict(&v, &gyro, None, mode, Window::Unbounded).unwrap();
        assert!((bare.std - quadrature_std(0.37, 0.05, mode)).abs() < 1e-10, "{mode:?}");
    }
}

// ---- the examples' fixed contract: predict against simulate with the same flags ----

fn bin(name: &'static str) -> &'static PathBuf {
    static PREDICT: OnceLock<PathBuf> = OnceLock::new();
    static SIMULATE: OnceLock<PathBuf> = OnceLock::new();
    let cell = if name == "predict" { &PREDICT } else { &SIMULATE };
    cell.get_or_init(|| example_bin::locate(name))
}

fn json(name: &'static str, args: &[&str]) -> Value {
    let out = Command::new(bin(name)).args(args).output().expect("run the example");
    assert!(out.status.success(), "{name} {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn predict_cli_matches_simulate_cli_with_sensor_errors() {
    let errors = ["--gyro-delay", "0.03", "--sensor-bias", "0.2", "--sensor-noise", "0.1"];
    // (rate cadence, sensor cadence, extra phase flags, method)
    let cases: [(&str, &str, &[&str], &str); 6] = [
        ("0.3131131713", "0.0731317", &[], "closed_form"),
        ("0.5", "0.0731317", &["--rate-phase", "30"], "closed_form"),
        ("0.3131131713", "1", &["--sensor-phase", "40"], "closed_form"),
        ("0.3131131713", "0.5", &["--sensor-phase", "40"], "closed_form"),
        ("0.3", "0.0731", &[], "enumeration"),
        ("0.1", "0.0731317", &[], "closed_form"),
    ];
    let n = 200_000;
    for (rc, sc, phases, method) in cases {
        for mode in ["interpolate", "extrapolate"] {
            let mut args = vec!["--rate-cadence", rc, "--sensor-cadence", sc, "--mode", mode];
            args.extend_from_slice(phases);
            args.extend_from_slice(&errors);
            let p = json("predict", &args);
            assert_eq!(p["method"], method, "{args:?}");
            let count = n.to_string();
            let mut sim_args = args.clone();
            sim_args.extend_from_slice(&["--count", &count, "--seed", "3"]);
            let s = json("simulate", &sim_args);
            let (pm, ps) = (p["mean"].as_f64().unwrap(), p["std"].as_f64().unwrap());
            let (sm, ss) = (s["mean"].as_f64().unwrap(), s["std"].as_f64().unwrap());
            let rate: f64 = rc.parse().unwrap();
            let sensor: f64 = sc.parse().unwrap();
            // Sensor noise only (σ = 0.1): no sharing between measurements (k = 1).
            let sd = (ps * ps - 0.01).max(0.0).sqrt();
            let (tm, ts) = noise_tolerances(0.1, sd, ps, n as f64, 1.0);
            assert!((pm - sm).abs() < tm, "{args:?}: mean {pm} vs simulate {sm} (tol {tm})");
            assert!(
                (ps - ss).abs() < ts,
                "{args:?}: std {ps} vs simulate {ss} (tol {ts}); c={rate} s={sensor}"
            );
        }
    }
    // Without the flags nothing changes: the header-comment model (ideal sensors) and its keys
    // (five, and `joint_resonance` since issue 17).
    let p = json("predict", &["--rate-cadence", "0.57", "--mode", "extrapolate"]);
    assert_eq!(p.as_object().map(|o| o.len()), Some(6));
    assert!(p["mean"].as_f64() == Some(0.0) && p["method"] == "closed_form");
    // Without a sensor schedule the bias and noise still count (uniform measurement phases).
    let p = json(
        "predict",
        &["--rate-cadence", "0.57", "--mode", "extrapolate", "--sensor-bias", "0.5", "--sensor-noise", "2"],
    );
    assert_eq!(p["mean"].as_f64(), Some(0.5));
    let ideal = quadrature_std(0.57, 0.0, Propagation::Extrapolate);
    assert!((p["std"].as_f64().unwrap() - (ideal * ideal + 4.0).sqrt()).abs() < 1e-10, "{p}");
}

#[test]
fn bad_sensor_error_flags_are_refused() {
    for (name, extra) in [("predict", &[][..]), ("simulate", &["--count", "10"][..])] {
        for (flag, value) in [("--gyro-delay", "-0.1"), ("--sensor-noise", "-1"), ("--sensor-bias", "nan")] {
            let mut args = vec![
                "--rate-cadence",
                "0.3",
                "--sensor-cadence",
                "0.1",
                "--mode",
                "interpolate",
                flag,
                value,
            ];
            args.extend_from_slice(extra);
            let out = Command::new(bin(name)).args(&args).output().expect("run the example");
            assert_eq!(out.status.code(), Some(2), "{name} {args:?}");
            example_bin::assert_refused(&out, &args, flag);
        }
    }
}

#[test]
fn several_tones_with_delays_and_noise_match_the_engine() {
    // Two incommensurate tones; each gets its own phase lag ω_i·(D_g − D_s), the noise is added
    // once (not per tone).
    let v = MultiTone::new(vec![
        Sinusoid::new(1.0, 1.0, 0.2).unwrap(),
        Sinusoid::new(0.4, 2f64.sqrt(), 1.1).unwrap(),
    ])
    .unwrap();
    let (hg, hs) = (0.3 * 3f64.sqrt() / 2.0, 0.0731 * 5f64.sqrt());
    let (dg, ds, ss) = (0.06, 0.01, 0.1);
    let n = 300_000;
    for mode in MODES {
        let gyro = Gyro::ideal(Schedule::new(0.0, hg).unwrap()).with_delay(dg).unwrap();
        let sensor = DisplacementSensor::exact(Schedule::new(0.02, hs).unwrap())
            .with_delay(ds)
            .unwrap()
            .with_noise(ss, 4)
            .unwrap();
        let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Unbounded).unwrap();
        assert_eq!(p.method, Method::MultiTone { tones: 2 });
        let s = residuals(&v, &gyro, &sensor, mode, Span::first(n)).unwrap().summary();
        let (mean, std) = (s.mean().unwrap(), s.std().unwrap());
        // Reference std from the quadrature, tone by tone (variances add).
        let lag = dg - ds;
        let var: f64 = [(1.0, 1.0), (0.4, 2f64.sqrt())]
            .iter()
            .map(|&(a, f)| (a * quadrature_std(f * hg, f * lag, mode)).powi(2))
            .sum();
        assert!((p.std - (var + ss * ss).sqrt()).abs() < 1e-9, "{mode:?}: {} vs quadrature", p.std);
        let (tm, ts) = noise_tolerances(ss, var.sqrt(), p.std, n as f64, 1.0);
        assert!((p.mean - mean).abs() < tm && (p.std - std).abs() < ts, "{mode:?}: {p:?} vs {mean} {std}");
    }
}

#[test]
fn a_near_resonance_over_a_window_includes_the_delay() {
    // Gyro at c = 0.50001 (near 1/2: the phase of the samples drifts by 2π·10⁻⁵ per sample), a
    // fast incommensurate sensor, a window of 400 periods (drift 0.05 rad, averaged): the window
    // sees the resonant law at the delayed phase, not the long-run incommensurate value.
    let v = Sinusoid::unit(0.0_f64).unwrap();
    for mode in MODES {
        for start in [0.0, 0.1, 0.2] {
            let gyro = Gyro::ideal(Schedule::new(start, 0.50001).unwrap()).with_delay(0.07).unwrap();
            let sensor = Schedule::new(0.0, 0.01 * 3f64.sqrt()).unwrap();
            let p = predict_sensors(&v, &gyro, &sensor, mode, Window::Duration(400.0)).unwrap();
            assert_eq!(p.method, Method::RateResonance);
            let s = residuals(&v, &gyro, &sensor, mode, Span::Times { start: 0.0, end: 400.0 })
                .unwrap()
                .summary();
            // 23000 measurements at equidistributed positions: deterministic convergence, and the
            // law's n − 1-free form differs from the sample std by ~1/n.
            assert!((p.mean - s.mean().unwrap()).abs() < 2e-3, "{mode:?} {start}: {p:?} vs {:?}", s.mean());
            assert!((p.std - s.std().unwrap()).abs() < 2e-3, "{mode:?} {start}: {p:?} vs {:?}", s.std());
        }
    }
}

#[test]
fn classification_takes_any_vibration_and_sensor() {
    use pseudonoise::analytic::{Verdict, classify_schedule};
    // A weak tone at an exact half-integer cadence outranks a strong incommensurate one.
    let v =
        MultiTone::new(vec![Sinusoid::new(1.0, 0.37, 0.0).unwrap(), Sinusoid::new(0.01, 1.0, 0.0).unwrap()])
            .unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.5).unwrap()).with_delay(0.01).unwrap();
    let r = classify_schedule(&v, &gyro, Window::Unbounded).unwrap();
    assert_eq!((r.verdict(), r.nearest().p, r.nearest().q), (Verdict::Exact, 1, 2));
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, 1.0).unwrap());
    assert_eq!(classify_schedule(&v, &sensor, Window::Unbounded).unwrap().verdict(), Verdict::Exact);
    // No tones: nothing to classify.
    struct Chirp;
    impl Vibration<f64> for Chirp {
        fn displacement(&self, t: f64) -> f64 {
            (t * t).sin()
        }
    }
    assert_eq!(classify_schedule(&Chirp, &gyro, Window::Unbounded), Err(AnalyticError::NeedsSimulation));
}

/// A gyro declaring an invalid (negative) noise through the public fields of `Declared`.
struct BadDeclaration {
    schedule: Schedule<f64>,
}

impl Sampled<f64> for BadDeclaration {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
    fn declared(&self) -> Option<Declared<f64>> {
        let mut d = Declared::exact();
        d.noise = -1.0;
        Some(d)
    }
}

impl<A: Attitude<f64>> RateSensor<f64, A> for BadDeclaration {
    fn sample<M: Motion<f64, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<f64, A> {
        GyroSample { index: k, time: self.schedule.tag(k), angle: truth.attitude_at(self.schedule.time(k)) }
    }
}

#[test]
fn an_invalid_declaration_is_a_typed_error() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let gyro = BadDeclaration { schedule: Schedule::new(0.0, 0.3).unwrap() };
    let r = predict(&v, &gyro, None, Propagation::Interpolate, Window::Unbounded);
    assert_eq!(
        r,
        Err(AnalyticError::Model(pseudonoise::Error::Negative { parameter: "noise", value: -1.0 }))
    );
}
