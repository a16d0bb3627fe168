//! The `simulate` example's command-line contract (issue 2): runs the built binary.
//!
//! `cargo test` builds the examples next to the test executables (`target/<profile>/examples/`);
//! when only this test target was built (`cargo test --test cli`), the binary is built first with
//! the same cargo.

use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Statistics, residuals};
use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;

/// Path of the `simulate` example binary, building it if needed.
fn simulate_bin() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("simulate"))
}

fn run(args: &[&str]) -> Output {
    Command::new(simulate_bin()).args(args).output().expect("run simulate")
}

/// The six statistics of a successful run, checking the JSON's keys and their order.
fn json(args: &[&str]) -> Statistics<f64> {
    let out = run(args);
    let stdout = String::from_utf8(out.stdout).expect("UTF-8 output");
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "stderr not empty: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(stdout.lines().count(), 1, "one line on stdout: {stdout}");
    let keys = ["count", "mean", "std", "rms", "min", "max"];
    let positions: Vec<usize> = keys
        .iter()
        .map(|k| stdout.find(&format!("\"{k}\":")).unwrap_or_else(|| panic!("no key {k}")))
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "keys out of order: {stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    let obj = v.as_object().expect("a JSON object");
    assert_eq!(obj.len(), keys.len(), "exactly the contract's keys: {stdout}");
    let f = |k: &str| obj[k].as_f64().unwrap_or_else(|| panic!("{k} is not a number"));
    Statistics {
        count: obj["count"].as_u64().expect("count is an integer"),
        mean: f("mean"),
        std: f("std"),
        rms: f("rms"),
        min: f("min"),
        max: f("max"),
    }
}

/// The same run through the library, time in vibration periods.
fn library(c: f64, s: f64, rate_deg: f64, sensor_deg: f64, mode: Propagation, count: u64) -> Statistics<f64> {
    let v = Sinusoid::unit(0.0).unwrap();
    let g = Gyro::ideal(Schedule::new(rate_deg / 360.0, c).unwrap());
    let m = DisplacementSensor::exact(Schedule::new(sensor_deg / 360.0, s).unwrap());
    residuals(&v, &g, &m, mode, Span::first(count)).unwrap().summary().statistics().unwrap()
}

/// The example measures time in exact decimal units while the library call above uses periods:
/// the phases differ by rounding, ~1e-16 per period elapsed (≤ 1e4 periods here), so 1e-10
/// bounds the difference of any statistic with a wide margin.
const AGREEMENT: f64 = 1e-10;

fn assert_close(a: &Statistics<f64>, b: &Statistics<f64>) {
    assert_eq!(a.count, b.count);
    for (x, y, name) in [
        (a.mean, b.mean, "mean"),
        (a.std, b.std, "std"),
        (a.rms, b.rms, "rms"),
        (a.min, b.min, "min"),
        (a.max, b.max, "max"),
    ] {
        assert!((x - y).abs() <= AGREEMENT, "{name}: {x} vs {y}");
    }
}

#[test]
fn matches_the_library() {
    // Cadences with no exact gyro/sensor coincidence, so both time scales decide every
    // measurement's gyro samples alike.
    for (c, s, rp, sp, mode, n) in [
        ("0.57", "0.0618034", "10", "33", Propagation::Extrapolate, 20_000_u64),
        ("0.57", "0.0618034", "10", "33", Propagation::Interpolate, 20_000),
        ("1.3", "0.0731", "45", "0", Propagation::Interpolate, 5_000),
        ("7.25", "0.11", "-30", "200", Propagation::Extrapolate, 3_000),
    ] {
        let out = json(&[
            "--rate-cadence",
            c,
            "--sensor-cadence",
            s,
            "--rate-phase",
            rp,
            "--sensor-phase",
            sp,
            "--mode",
            mode.name(),
            "--count",
            &n.to_string(),
        ]);
        let p = |x: &str| x.parse::<f64>().unwrap();
        assert_close(&out, &library(p(c), p(s), p(rp), p(sp), mode, n));
    }
}

#[test]
fn paper_values() {
    // Extrapolation peak (paper: ≈1.82 at 0.57; closed form 1.8191) over ~6000 periods.
    let out = json(&[
        "--rate-cadence",
        "0.57",
        "--sensor-cadence",
        "0.0618034",
        "--mode",
        "extrapolate",
        "--count",
        "100000",
    ]);
    assert!((out.std - 1.8191).abs() < 2e-3, "{}", out.std);
    // Integer cadence: std 1/√2 and mean −sin(30°) for a gyro phase of 30° (common.md).
    let out = json(&[
        "--rate-cadence",
        "2",
        "--sensor-cadence",
        "0.0618034",
        "--rate-phase",
        "30",
        "--mode",
        "interpolate",
        "--count",
        "50000",
    ]);
    assert!((out.std - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-3, "{}", out.std);
    assert!((out.mean + 0.5).abs() < 1e-3, "{}", out.mean);
}

#[test]
fn phases_default_to_zero_and_coincident_samples_count() {
    let base =
        ["--rate-cadence", "0.37", "--sensor-cadence", "0.05", "--mode", "extrapolate", "--count", "999"];
    let with_zeros: Vec<&str> =
        base.iter().copied().chain(["--rate-phase", "0", "--sensor-phase", "0"]).collect();
    let a = run(&base);
    let b = run(&with_zeros);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
    // Measurement 0 sits on gyro sample 0, which counts as available: p = 0 exactly.
    for mode in ["interpolate", "extrapolate"] {
        let one =
            json(&["--rate-cadence", "0.37", "--sensor-cadence", "0.05", "--mode", mode, "--count", "1"]);
        assert_eq!((one.count, one.mean, one.std, one.min, one.max), (1, 0.0, 0.0, 0.0, 0.0));
    }
    // Every measurement on a gyro sample (0.5 = 5·0.1 exactly, not in binary): all exact.
    let all = json(&[
        "--rate-cadence",
        "0.1",
        "--sensor-cadence",
        "0.5",
        "--mode",
        "extrapolate",
        "--count",
        "1000",
    ]);
    assert_eq!((all.min, all.max, all.rms), (0.0, 0.0, 0.0));
}

#[test]
fn coincidences_are_decided_exactly() {
    // Gyro every 0.3 period, sensor every 0.1: every third measurement is on a gyro sample
    // (where extrapolated pseudonoise jumps). Reference in exact tenths of a period.
    let out = json(&[
        "--rate-cadence",
        "0.3",
        "--sensor-cadence",
        "0.1",
        "--mode",
        "extrapolate",
        "--count",
        "3000",
    ]);
    let sin_tenths = |k: i64| (std::f64::consts::TAU * k.rem_euclid(10) as f64 / 10.0).sin();
    let mut s = pseudonoise::Summary::new();
    for j in 0..3000_i64 {
        let k_at = j.div_euclid(3); // last gyro sample (in units of 3 tenths) at or before t = j/10
        let (t0, t1) = (3 * (k_at - 1), 3 * k_at);
        let u = (j - t0) as f64 / 3.0;
        s.push(sin_tenths(j) - (sin_tenths(t0) + (sin_tenths(t1) - sin_tenths(t0)) * u));
    }
    let reference = s.statistics().unwrap();
    // Both sides evaluate the same exact phases; only rounding (≤ 1e-13 per value) differs.
    for (x, y) in [
        (out.mean, reference.mean),
        (out.std, reference.std),
        (out.min, reference.min),
        (out.max, reference.max),
    ] {
        assert!((x - y).abs() < 1e-12, "{x} vs {y}");
    }
}

/// A bad invocation, checked by [`example_bin::assert_refused`].
fn assert_refused(args: &[&str], mentions: &str) {
    example_bin::assert_refused(&run(args), args, mentions);
}

#[test]
fn bad_arguments_are_refused() {
    let ok = ["--rate-cadence", "0.5", "--sensor-cadence", "0.1", "--mode", "interpolate", "--count", "10"];
    let with = |replace: &str, value: &str| -> Vec<String> {
        let mut v: Vec<String> = ok.iter().map(|s| s.to_string()).collect();
        let i = v.iter().position(|a| a == replace).unwrap();
        v[i + 1] = value.to_string();
        v
    };
    let without = |drop: &str| -> Vec<String> {
        let mut v: Vec<String> = ok.iter().map(|s| s.to_string()).collect();
        let i = v.iter().position(|a| a == drop).unwrap();
        v.drain(i..i + 2);
        v
    };
    let refuse = |args: Vec<String>, mentions: &str| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&a, mentions);
    };
    // Missing.
    for name in ["--rate-cadence", "--sensor-cadence", "--mode", "--count"] {
        refuse(without(name), name);
    }
    refuse(ok[..7].iter().map(|s| s.to_string()).collect(), "--count"); // value missing
    // Unknown, repeated, positional.
    // (`--seed` is a flag since the sensor-noise flags of issue 12; an unknown one stands in.)
    refuse(ok.iter().copied().chain(["--bogus", "3"]).map(String::from).collect(), "--bogus");
    refuse(ok.iter().copied().chain(["--count", "11"]).map(String::from).collect(), "--count");
    refuse(
        ok.iter().copied().chain(["--rate-phase=1", "--rate-phase", "2"]).map(String::from).collect(),
        "--rate-phase",
    );
    refuse(ok.iter().copied().chain(["extra"]).map(String::from).collect(), "extra");
    // Unparsable.
    refuse(with("--rate-cadence", "abc"), "--rate-cadence");
    refuse(with("--count", "1.5"), "--count");
    refuse(with("--count", "-3"), "--count");
    refuse(ok.iter().copied().chain(["--sensor-phase", "ten"]).map(String::from).collect(), "--sensor-phase");
    // Non-finite.
    refuse(with("--sensor-cadence", "inf"), "--sensor-cadence");
    refuse(with("--rate-cadence", "NaN"), "--rate-cadence");
    refuse(ok.iter().copied().chain(["--rate-phase", "1e999"]).map(String::from).collect(), "--rate-phase");
    // Non-positive cadence, zero count.
    refuse(with("--rate-cadence", "0"), "--rate-cadence");
    refuse(with("--sensor-cadence", "-0.1"), "--sensor-cadence");
    refuse(with("--count", "0"), "--count");
    // Unknown mode.
    refuse(with("--mode", "spline"), "--mode");
    // Spans the library cannot index exactly (more than 2^52 gyro samples or periods).
    refuse(with("--rate-cadence", "1e-300"), "--rate-cadence");
    refuse(
        ok.iter().copied().chain(["--sensor-phase", "1e300"]).map(String::from).collect(),
        "--sensor-phase",
    );
}
