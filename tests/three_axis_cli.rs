//! The `three_axis` example's `--estimator none|bls|ekf` contract (issue 5): runs the built binary
//! and checks its JSON against the library called directly.
//!
//! `cargo test` builds the examples next to the test executables (`target/<profile>/examples/`);
//! when only this test target was built (`cargo test --test three_axis_cli`), the binary is built
//! first with the same cargo.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::estimation::{
    Bls, Estimator, MeasurementNoise, Mekf, Problem, ProcessNoise, residual_statistics,
};
use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers};
use pseudonoise::three_axis::{ResidualSummary, StarSensor};
use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;

/// Path of the `three_axis` example binary, building it if needed.
fn bin() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("three_axis"))
}

fn run(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().expect("run three_axis")
}

/// The JSON object of a successful run, after checking the contract's shape.
fn json(args: &[&str]) -> Value {
    let out = run(args);
    let stdout = String::from_utf8(out.stdout).expect("UTF-8 output");
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "stderr not empty: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(stdout.lines().count(), 1, "one line on stdout: {stdout}");
    let v: Value = serde_json::from_str(&stdout).expect("valid JSON");
    let obj = v.as_object().expect("a JSON object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["offaxis_ratio", "perturbed_std_over_amplitude", "trackers"], "{stdout}");
    let trackers = obj["trackers"].as_array().expect("trackers is an array");
    assert_eq!(trackers.len(), 2);
    for t in trackers {
        let mut k: Vec<&str> = t.as_object().expect("tracker object").keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(k, ["count", "mean_arcsec", "std_arcsec"], "{stdout}");
    }
    v
}

fn pair(v: &Value) -> [f64; 2] {
    let a = v.as_array().expect("a two-element array");
    assert_eq!(a.len(), 2);
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap()]
}

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
const AMPLITUDE_ARCSEC: f64 = 15.0;
/// `--hours 0.5` of exposures every 2 s: 900 exposures, 4500 residuals per tracker.
const EXPOSURES: i64 = 900;

/// The example's configuration rebuilt from the library (the contract in issue 4 and the
/// example's docs: θ = 15″ sin(ωt) about body x, f = π/3 Hz, ideal gyro every `c·P` from t = 0,
/// `paper_trackers` with an 8° field and 3° spread, exposures every 2 s) and run through
/// `residual_statistics`, starting 100″ about (1, −2, 2)/3 from the truth at t = 0 with zero bias
/// (the start the example documents).
fn library(cadence: f64, estimator: &Estimator<f64>) -> Vec<ResidualSummary<f64>> {
    let vibration = Sinusoid::new(AMPLITUDE_ARCSEC * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let base = UnitQuaternion::identity();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vibration).unwrap();
    let gyro =
        Gyro3::ideal(Schedule::new(0.0, cadence * vibration.period()).unwrap()).with_reference(0.0).unwrap();
    let trackers =
        paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * DEG, 3.0 * DEG).unwrap();
    let end = 2.0 * (EXPOSURES - 1) as f64;
    let last = (end / gyro.schedule().interval()).ceil() as i64 + 1;
    let samples: Vec<_> = (-1..=last).map(|k| gyro.relative_sample(&motion, k)).collect();
    let mut observations = Vec::new();
    for j in 0..EXPOSURES {
        for t in &trackers {
            let exposure = t.expose(&motion, j);
            observations.extend(t.observations(&exposure));
        }
    }
    let alignments: Vec<_> = trackers.iter().map(|t| *t.alignment()).collect();
    // The gyro's reference epoch is t₀ = 0, as in the example.
    let problem = Problem::new(&samples, &observations, &alignments, Propagation::Interpolate)
        .unwrap()
        .with_gyro_epoch(Time::new(0.0))
        .unwrap();
    let truth = motion.attitude(Time::new(0.0));
    let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let start = UnitQuaternion::from_scaled_axis(axis * 100.0 * ARCSEC) * truth;
    residual_statistics(estimator, &problem, start, Vector3::zeros()).unwrap()
}

/// Compares the example's JSON with the library's statistics. On tracker 0 (boresight body y)
/// the motion is on focal-plane axis y, on tracker 1 (boresight body z) on axis x
/// (`StarTracker::focal_plane_motion`).
fn assert_matches(out: &Value, lib: &[ResidualSummary<f64>], tolerance: f64) {
    let trackers = out["trackers"].as_array().unwrap();
    let mut ratio = 0.0;
    let mut offaxis: f64 = 0.0;
    for (j, (t, s)) in trackers.iter().zip(lib).enumerate() {
        let std = pair(&t["std_arcsec"]);
        let mean = pair(&t["mean_arcsec"]);
        let want_std = [s.focal_plane[0].std().unwrap(), s.focal_plane[1].std().unwrap()];
        let want_mean = [s.focal_plane[0].mean().unwrap(), s.focal_plane[1].mean().unwrap()];
        assert_eq!(t["count"].as_u64().unwrap(), s.focal_plane[0].count(), "tracker {j} count");
        for i in 0..2 {
            assert!(
                (std[i] - want_std[i]).abs() <= tolerance * want_std[i],
                "tracker {j} std {std:?} vs {want_std:?}"
            );
            // Means are ~1e-8″ here: compare them on the scale of the std.
            assert!(
                (mean[i] - want_mean[i]).abs() <= tolerance * want_std[i],
                "tracker {j} mean {mean:?} vs {want_mean:?}"
            );
        }
        let p = if j == 0 { 1 } else { 0 };
        ratio += want_std[p] / AMPLITUDE_ARCSEC / 2.0;
        offaxis = offaxis.max(want_std[1 - p] / want_std[p]);
    }
    let r = out["perturbed_std_over_amplitude"].as_f64().unwrap();
    let q = out["offaxis_ratio"].as_f64().unwrap();
    assert!((r - ratio).abs() <= tolerance * ratio, "r = {r} vs {ratio}");
    assert!((q - offaxis).abs() <= 1e-6 * offaxis.max(1e-12) + tolerance, "q = {q} vs {offaxis}");
}

const ARGS: [&str; 6] = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.5"];

fn with(extra: &[&'static str]) -> Vec<&'static str> {
    ARGS.iter().copied().chain(extra.iter().copied()).collect()
}

/// `--estimator bls` at the non-resonant cadence 0.37: the JSON equals the library's BLS
/// (attitude + bias, interpolated rates, default noise) post-fit statistics. Both solutions meet
/// the Gauss–Newton tolerance of 1.8e-12 rad ≈ 4e-7″ from the same data, so the statistics of
/// residuals of ~5″ agree to far better than the relative 1e-6 allowed. The perturbed-axis std
/// also follows the 1-D closed form for interpolation (docs/theory.md): 0.30962 A at c = 0.37;
/// 900 exposures at quasi-random phases give it to well within 1 % (measured 0.30968).
#[test]
fn bls_matches_the_library() {
    let out = json(&with(&["--estimator", "bls"]));
    let bls = Estimator::Bls(Bls::new(MeasurementNoise::default()).with_bias(true));
    assert_matches(&out, &library(0.37, &bls), 1e-6);
    let r = out["perturbed_std_over_amplitude"].as_f64().unwrap();
    let delta = 2.0 * std::f64::consts::PI * 0.37;
    let closed = (0.5 * (5.0 / 3.0 + delta.cos() / 3.0 - 4.0 * (1.0 - delta.cos()) / (delta * delta))).sqrt();
    assert!((r / closed - 1.0).abs() < 0.01, "{r} vs {closed}");
    for t in out["trackers"].as_array().unwrap() {
        assert_eq!(t["count"].as_u64().unwrap(), 5 * EXPOSURES as u64);
    }
}

/// `--estimator ekf`: the JSON equals the library's MEKF (default tuning) pre-update statistics
/// from 200 s on: the same data in the same order give the same arithmetic, so agreement is to
/// rounding (relative 1e-9 allowed). The first 100 exposures (t < 200 s) are left out of `count`.
#[test]
fn ekf_matches_the_library() {
    let out = json(&with(&["--estimator", "ekf"]));
    let ekf = Estimator::Mekf(Mekf::new(MeasurementNoise::default(), ProcessNoise::default()));
    assert_matches(&out, &library(0.37, &ekf), 1e-9);
    for t in out["trackers"].as_array().unwrap() {
        assert_eq!(t["count"].as_u64().unwrap(), 5 * (EXPOSURES as u64 - 100));
    }
}

/// `--estimator none` is the default: the output is identical with and without it, and differs
/// from the estimators' (whose attitude is fitted, not propagated from the truth).
#[test]
fn none_is_the_default() {
    let plain = json(&ARGS);
    assert_eq!(plain, json(&with(&["--estimator", "none"])));
    assert_ne!(plain, json(&with(&["--estimator", "bls"])));
}

/// A bad invocation, checked by [`example_bin::assert_refused`].
fn assert_refused(args: &[&str], mentions: &str) {
    example_bin::assert_refused(&run(args), args, mentions);
}

#[test]
fn bad_estimators_are_refused() {
    for bad in ["kalman", "BLS", "", "ekf ", "bls,ekf", "0"] {
        assert_refused(&with(&["--estimator", bad]), "--estimator");
    }
    assert_refused(&with(&["--estimator"]), "--estimator"); // value missing
    assert_refused(&with(&["--estimator", "bls", "--estimator", "ekf"]), "--estimator");
    // Too short for the EKF's 200 s window (0.05 h = 180 s).
    assert_refused(
        &["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.05", "--estimator", "ekf"],
        "200 s",
    );
    // More data than the estimators hold in memory (a year of exposures every 2 s).
    assert_refused(
        &["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "8760", "--estimator", "bls"],
        "--estimator bls",
    );
}

/// The sorted key list of a JSON object.
fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().expect("a JSON object").keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

/// `summary.json` keeps the layout of `docs/formats.md` key for key, and its text is exactly
/// serde_json's pretty form of the parsed value: keys in alphabetical order in every object (the
/// order the file has always had; `serde_json::Value` keeps a sorted map), numbers in their
/// shortest round-trip form. The printed line is likewise serde_json's compact form.
#[test]
fn summary_json_layout_is_unchanged() {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe.parent().expect("deps dir").join(format!("three_axis_cli-summary-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let args = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.05"];
    let printed = json(&args);
    let mut with_export = args.to_vec();
    with_export.extend(["--export", dir.to_str().expect("UTF-8 path")]);
    let out = run(&with_export);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        String::from_utf8(out.stdout.clone()).unwrap(),
        serde_json::to_string(&printed).unwrap() + "\n"
    );

    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let v: Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(text, serde_json::to_string_pretty(&v).unwrap() + "\n", "not in sorted, pretty form");
    assert_eq!(keys(&v), ["configuration", "format", "run", "trackers"]);
    assert_eq!(v["format"], "pseudonoise summary 1");
    assert_eq!(v["run"], printed);
    assert_eq!(
        keys(&v["configuration"]),
        [
            "amplitude_arcsec",
            "epoch",
            "frequency_hz",
            "gyro_samples",
            "mode",
            "rate_cadence",
            "rate_phase_rad",
            "seed",
            "sensor_cadence",
            "sensor_phase_rad",
            "span_s",
            "star_observations",
        ]
    );
    assert_eq!(v["configuration"]["mode"], "interpolate");
    assert_eq!(v["configuration"]["epoch"], "2000-01-01T12:00:00.000000000");
    let trackers = v["trackers"].as_array().expect("trackers");
    assert_eq!(trackers.len(), 2);
    for t in trackers {
        assert_eq!(keys(t), ["gain", "id", "perturbed_axis", "predicted", "realised"]);
        let p = &t["predicted"];
        assert_eq!(
            keys(p),
            [
                "mean_arcsec",
                "method",
                "noise_arcsec",
                "pseudonoise_std_arcsec",
                "rate_resonance",
                "sensor_resonance",
                "std_arcsec",
                "std_over_amplitude"
            ]
        );
        // c = 0.37 with stars every 2 s of a π/3 Hz vibration: incommensurate, the closed form.
        assert_eq!(p["method"], "Incommensurate");
        for r in [&p["rate_resonance"], &p["sensor_resonance"]] {
            assert_eq!(keys(r), ["beat_period_s", "detuning", "p", "q", "verdict"]);
            assert_eq!(r["verdict"], "none");
        }
        let realised = t["realised"].as_array().expect("realised");
        assert_eq!(realised.len(), 2);
        for a in realised {
            assert_eq!(keys(a), ["count", "mean_arcsec", "rms_arcsec", "std_arcsec"]);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
