//! The `predict --count N` contract (issue 17): the statistics `simulate` prints for the same
//! flags, computed in closed form (`"method": "closed_form"`), within 0.3%; and the
//! `joint_resonance` key in every `predict` output.
//!
//! Reference: the `simulate` example itself (the time-domain engine over the N measurements).
//! Tolerance: the contract's 0.3% on the std and the RMS, and 0.3% of the std on the mean (the
//! closed form is measured to agree to 10⁻⁴ or better, `tests/joint_resonance.rs`; with sensor
//! noise one realisation scatters about the expected variance by `σ²·√(2/N)`, kept below 10⁻⁴
//! of the variance here by a small σ).

use serde_json::Value;
use std::process::Command;

#[path = "common/example_bin.rs"]
mod example_bin;

fn json(name: &str, args: &[&str]) -> Value {
    static BINS: std::sync::OnceLock<(std::path::PathBuf, std::path::PathBuf)> = std::sync::OnceLock::new();
    let (p, s) = BINS.get_or_init(|| (example_bin::locate("predict"), example_bin::locate("simulate")));
    let bin = if name == "predict" { p } else { s };
    let out = Command::new(bin).args(args).output().expect("run the example");
    assert!(out.status.success(), "{name} {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

/// `joint_resonance` has a kind and a beat (vibration periods) that is `null` exactly for `none`.
fn check_joint(v: &Value) -> &str {
    let j = &v["joint_resonance"];
    let kind = j["kind"].as_str().unwrap_or_else(|| panic!("joint_resonance.kind in {v}"));
    assert!(["none", "near", "exact"].contains(&kind), "{v}");
    assert_eq!(j["beat_cycles"].is_null(), kind == "none", "{v}");
    if kind != "none" {
        assert!(f(j, "beat_cycles") > 0.0);
    }
    kind
}

#[test]
fn predict_count_matches_simulate() {
    let fig9 = ["--rate-cadence", "0.12589254117941673", "--sensor-cadence", "2.0943951023931953"];
    let flag_sets: Vec<(Vec<&str>, &str)> = vec![
        // Figure 9's set 1, extrapolating over 3 hours: 4.6% below the long-run value.
        ([&fig9[..], &["--mode", "extrapolate", "--count", "5400"]].concat(), "near"),
        ([&fig9[..], &["--mode", "interpolate", "--count", "5400"]].concat(), "none"),
        (
            vec![
                "--rate-cadence",
                "0.3",
                "--sensor-cadence",
                "0.1",
                "--mode",
                "extrapolate",
                "--count",
                "1000",
            ],
            "exact",
        ),
        (
            vec![
                "--rate-cadence",
                "0.37",
                "--sensor-cadence",
                "0.211",
                "--rate-phase",
                "30",
                "--sensor-phase",
                "10",
                "--mode",
                "interpolate",
                "--count",
                "300",
                "--gyro-delay",
                "0.01",
                "--sensor-bias",
                "0.1",
            ],
            "",
        ),
        (
            vec![
                "--rate-cadence",
                "0.5001",
                "--sensor-cadence",
                "0.173",
                "--mode",
                "extrapolate",
                "--count",
                "3000",
                "--sensor-noise",
                "0.002",
                "--seed",
                "3",
            ],
            "near",
        ),
        (
            vec![
                "--rate-cadence",
                "1.5",
                "--sensor-cadence",
                "1.0003",
                "--rate-phase",
                "45",
                "--mode",
                "interpolate",
                "--count",
                "2000",
            ],
            "",
        ),
        (
            vec![
                "--rate-cadence",
                "0.4242640687119285",
                "--sensor-cadence",
                "0.17320508075688773",
                "--sensor-phase",
                "77",
                "--mode",
                "extrapolate",
                "--count",
                "2500",
            ],
            "",
        ),
        (
            vec![
                "--rate-cadence",
                "0.001",
                "--sensor-cadence",
                "0.0173",
                "--mode",
                "interpolate",
                "--count",
                "500",
            ],
            "",
        ),
        (
            vec![
                "--rate-cadence",
                "2.7",
                "--sensor-cadence",
                "1.001",
                "--mode",
                "extrapolate",
                "--count",
                "1",
                "--sensor-bias",
                "-0.3",
            ],
            "",
        ),
    ];
    for (args, want_kind) in flag_sets {
        let sim = json("simulate", &args);
        let pre = json("predict", &args);
        assert_eq!(pre["method"], "closed_form", "{args:?}");
        assert_eq!(pre["count"], sim["count"], "{args:?}");
        let kind = check_joint(&pre);
        if !want_kind.is_empty() {
            assert_eq!(kind, want_kind, "{args:?}: {pre}");
        }
        let (std, rms) = (f(&sim, "std"), f(&sim, "rms"));
        if std > 0.0 {
            assert!((f(&pre, "std") / std - 1.0).abs() < 3e-3, "{args:?}: {pre} vs {sim}");
        } else {
            assert_eq!(f(&pre, "std"), 0.0, "{args:?}");
        }
        assert!((f(&pre, "rms") / rms - 1.0).abs() < 3e-3, "{args:?}: {pre} vs {sim}");
        assert!(
            (f(&pre, "mean") - f(&sim, "mean")).abs() <= 3e-3 * std.max(1e-12) + 1e-12 * rms,
            "{args:?}: {pre} vs {sim}"
        );
    }
}

#[test]
fn every_predict_output_has_the_joint_key() {
    for args in [
        vec!["--rate-cadence", "0.57", "--mode", "extrapolate"],
        vec!["--rate-cadence", "0.5", "--rate-phase", "90", "--mode", "interpolate"],
        vec!["--rate-cadence", "0.5", "--sensor-cadence", "0.0731", "--mode", "interpolate"],
        vec!["--rate-cadence", "0.3", "--sensor-cadence", "0.1", "--mode", "interpolate"],
        vec!["--rate-cadence", "1e-5", "--sensor-cadence", "0.7", "--mode", "interpolate"],
        vec!["--rate-cadence", "0.3", "--sensor-cadence", "0.1", "--mode", "interpolate", "--count", "7"],
    ] {
        let v = json("predict", &args);
        check_joint(&v);
        assert_eq!(v.get("count").is_some(), args.contains(&"--count"), "{args:?}: {v}");
    }
    // Without a sensor there is no joint relation; c = 1/2 against an incommensurate sensor is
    // the relation 2f = f_g, exact over the unbounded span.
    let v = json("predict", &["--rate-cadence", "0.57", "--mode", "extrapolate"]);
    assert_eq!(check_joint(&v), "none");
    let v = json(
        "predict",
        &["--rate-cadence", "0.5", "--sensor-cadence", "0.17320508075688773", "--mode", "interpolate"],
    );
    assert_eq!(check_joint(&v), "exact");
    assert_eq!(v["joint_resonance"]["relation"], serde_json::json!([2, -1, 0]));
}
