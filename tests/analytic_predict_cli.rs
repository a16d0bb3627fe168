//! The `predict` example's fixed contract: flags, JSON shape, bad input.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

#[path = "common/example_bin.rs"]
mod example_bin;

/// The example binary, built up to date once per test run.
fn binary() -> &'static PathBuf {
    static BIN: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("predict"))
}

fn run(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .output()
        .expect("run the predict example (cargo builds it with the tests)")
}

fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim_end().lines().count(), 1, "one JSON object on one line");
    serde_json::from_str(&text).unwrap()
}

fn check_resonance(v: &Value, kind: &str, pq: Option<(u64, u64)>) {
    assert_eq!(v["kind"], kind, "{v}");
    match pq {
        Some((p, q)) => {
            assert_eq!(v["p"], p);
            assert_eq!(v["q"], q);
        }
        None => {
            assert!(v["p"].is_null() && v["q"].is_null(), "{v}");
        }
    }
}

#[test]
fn json_shape_and_values() {
    // The extrapolation peak (reference: tests/analytic_accuracy.rs, mpmath).
    let v = json(&["--rate-cadence", "0.57", "--mode", "extrapolate"]);
    // Five keys, plus `joint_resonance` (issue 17; no sensor cadence: none).
    assert_eq!(v.as_object().unwrap().len(), 6);
    assert_eq!(v["joint_resonance"]["kind"], "none");
    assert!(v["joint_resonance"]["beat_cycles"].is_null());
    assert_eq!(v["method"], "closed_form");
    assert!((v["std"].as_f64().unwrap() - 1.819_069_890_109_411_2).abs() < 1e-12);
    assert_eq!(v["mean"].as_f64().unwrap(), 0.0);
    check_resonance(&v["rate_resonance"], "none", None);
    check_resonance(&v["sensor_resonance"], "none", None);

    // Integer cadence: 1/√2 and mean −sin(30°) = −½, whatever the mode.
    let v = json(&["--rate-cadence", "2", "--rate-phase", "30", "--mode", "interpolate"]);
    assert!((v["std"].as_f64().unwrap() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
    assert!((v["mean"].as_f64().unwrap() + 0.5).abs() < 1e-12);
    check_resonance(&v["rate_resonance"], "exact", Some((2, 1)));

    // Figure 8 at 90°: √(5/6 − 8/π²) (docs/theory.md, q = 2).
    let v = json(&["--rate-cadence=0.5", "--rate-phase=90", "--mode=interpolate"]);
    let expected = (5.0 / 6.0 - 8.0 / std::f64::consts::PI.powi(2)).sqrt();
    assert!((v["std"].as_f64().unwrap() - expected).abs() < 1e-12);
    check_resonance(&v["rate_resonance"], "exact", Some((1, 2)));

    // Near: reported, numbers are the long-run incommensurate ones.
    let v = json(&["--rate-cadence", "1.503", "--mode", "interpolate"]);
    check_resonance(&v["rate_resonance"], "near", Some((3, 2)));

    // Sensor at an integer cadence and phase 90°, gyro at c = 0.5 phase 0: every measurement at
    // the crest, both gyro samples on zeros: p = 1 exactly, std 0.
    let v = json(&[
        "--rate-cadence",
        "0.5",
        "--sensor-cadence",
        "1",
        "--sensor-phase",
        "90",
        "--mode",
        "interpolate",
    ]);
    assert!((v["mean"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(v["std"].as_f64().unwrap() < 1e-12);
    check_resonance(&v["sensor_resonance"], "exact", Some((1, 1)));

    // Sensor resonance with an irrational-looking rate cadence: mean = sin φ_s (1 − sinc²(Δ/2))
    // (docs/theory.md), here with φ_s = 90°.
    let c = 0.3 * 2f64.sqrt();
    let v = json(&[
        "--rate-cadence",
        &c.to_string(),
        "--sensor-cadence",
        "3",
        "--sensor-phase",
        "90",
        "--mode",
        "interpolate",
    ]);
    let x = std::f64::consts::PI * c;
    let mean = 1.0 - (x.sin() / x).powi(2);
    assert!((v["mean"].as_f64().unwrap() - mean).abs() < 1e-12, "{v}");
    check_resonance(&v["sensor_resonance"], "exact", Some((3, 1)));
}

#[test]
fn bad_input_fails_cleanly() {
    for args in [
        vec![],
        vec!["--mode", "interpolate"],
        vec!["--rate-cadence", "0.5"],
        vec!["--rate-cadence", "0", "--mode", "interpolate"],
        vec!["--rate-cadence", "-1", "--mode", "interpolate"],
        vec!["--rate-cadence", "nan", "--mode", "interpolate"],
        vec!["--rate-cadence", "inf", "--mode", "interpolate"],
        vec!["--rate-cadence", "abc", "--mode", "interpolate"],
        vec!["--rate-cadence", "0.5", "--mode", "sideways"],
        vec!["--rate-cadence", "0.5", "--mode", "interpolate", "--sensor-cadence", "0"],
        vec!["--rate-cadence", "0.5", "--mode", "interpolate", "--rate-phase", "x"],
        vec!["--rate-cadence", "0.5", "--mode", "interpolate", "--bogus", "1"],
        vec!["--rate-cadence", "0.5", "--rate-cadence", "0.6", "--mode", "interpolate"],
        vec!["--rate-cadence", "0.5", "--mode"],
        vec!["stray"],
        // --count needs the sensor whose measurements it counts, and at least one of them.
        vec!["--rate-cadence", "0.3", "--mode", "interpolate", "--count", "10"],
        vec!["--rate-cadence", "0.3", "--sensor-cadence", "0.7", "--mode", "interpolate", "--count", "0"],
        vec!["--rate-cadence", "0.3", "--sensor-cadence", "0.7", "--mode", "interpolate", "--count", "-3"],
        // Below the finite-span closed form's precision (std 2.5e-8 at c = √2·10⁻⁴, and an
        // irrational s/c, so no lock): refused, not guessed.
        vec![
            "--rate-cadence",
            "1.4142135623730951e-4",
            "--sensor-cadence",
            "0.7",
            "--mode",
            "interpolate",
            "--count",
            "10",
        ],
    ] {
        let out = run(&args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
