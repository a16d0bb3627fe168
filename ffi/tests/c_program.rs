//! Builds the C test program `tests/c/test_pseudonoise.c` with the machine's `gcc` against this
//! crate's static library and the header (`-Wall -Wextra -Werror -pedantic`: a prototype that
//! does not match a call fails the build), runs it, and compares every number it prints with
//! the same quantity computed through the Rust API: the C caller must see exactly what a Rust
//! caller sees (`%.17g` round-trips an `f64`, so the comparison is exact). The C program checks
//! the values against independent references itself (closed forms, documented values) and
//! exits non-zero on a failed check.
//!
//! `gcc` is required (set `PSEUDONOISE_SKIP_C_TEST=1` to skip this test on a machine without
//! it; CI never does). `.ci/run` additionally runs the program under valgrind, linked
//! statically and dynamically.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use pseudonoise::analytic::{self, Method, Resonance, Verdict, Window};
use pseudonoise::{Declared, Propagation, Schedule, Sinusoid, Span, residuals};

/// The directory holding `libpseudonoise_ffi.a`: `cargo test` builds the library's crate types
/// next to the test executable (`target/<profile>/deps`), `cargo build` one level up.
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    let deps = exe.parent().expect("deps directory").to_path_buf();
    for dir in [deps.clone(), deps.parent().expect("profile directory").to_path_buf()] {
        if dir.join("libpseudonoise_ffi.a").is_file() {
            return dir;
        }
    }
    panic!("libpseudonoise_ffi.a not found next to {}", exe.display());
}

fn run_c_program() -> String {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out_dir = std::env::temp_dir().join(format!("pseudonoise-ffi-c-test-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).expect("a temporary directory");
    let exe = out_dir.join("test_pseudonoise");
    let build = Command::new("gcc")
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
        .arg(manifest.join("include"))
        .arg(manifest.join("tests/c/test_pseudonoise.c"))
        .arg(library_dir().join("libpseudonoise_ffi.a"))
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .output()
        .expect("gcc runs (set PSEUDONOISE_SKIP_C_TEST=1 on a machine without gcc)");
    assert!(build.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&build.stderr));
    let run = Command::new(&exe).output().expect("the C program runs");
    let _ = std::fs::remove_dir_all(&out_dir);
    assert!(run.status.success(), "the C program's checks failed:\n{}", String::from_utf8_lossy(&run.stderr));
    String::from_utf8(run.stdout).expect("ASCII output")
}

/// `key v1 v2 …` lines → key → values.
fn parse(out: &str) -> BTreeMap<String, Vec<f64>> {
    out.lines()
        .map(|l| {
            let mut words = l.split_whitespace();
            let key = words.next().expect("a key").to_owned();
            (key, words.map(|w| w.parse().unwrap_or_else(|_| panic!("a number: `{w}` in `{l}`"))).collect())
        })
        .collect()
}

fn resonance(r: Option<Resonance<f64>>) -> Vec<f64> {
    match r {
        None => vec![0.0; 7],
        Some(r) => vec![
            1.0,
            match r.verdict() {
                Verdict::None => 0.0,
                Verdict::Near => 1.0,
                Verdict::Exact => 2.0,
            },
            r.nearest().p as f64,
            r.nearest().q as f64,
            r.detuning(),
            r.drift_per_sample(),
            r.beat_period().unwrap_or(f64::INFINITY),
        ],
    }
}

fn check_prediction(values: &BTreeMap<String, Vec<f64>>, key: &str, p: analytic::Prediction<f64>) {
    let (method, count) = match p.method {
        Method::Incommensurate => (0.0, 0.0),
        Method::RateResonance => (1.0, 0.0),
        Method::Enumeration { count } => (4.0, count as f64),
        other => panic!("unexpected method {other:?} for {key}"),
    };
    assert_eq!(values[key], vec![p.mean, p.std, method, count], "{key}");
    assert_eq!(values[&format!("{key}.rate")], resonance(p.rate_resonance), "{key}.rate");
    assert_eq!(values[&format!("{key}.sensor")], resonance(p.sensor_resonance), "{key}.sensor");
}

#[test]
fn c_program_sees_the_rust_values() {
    if std::env::var_os("PSEUDONOISE_SKIP_C_TEST").is_some() {
        eprintln!("PSEUDONOISE_SKIP_C_TEST is set: the C program was not built");
        return;
    }
    let values = parse(&run_c_program());
    let (i, e) = (Propagation::Interpolate, Propagation::Extrapolate);
    let unit = Sinusoid::new(1.0, 1.0, 0.0).unwrap();
    let g03 = Schedule::new(0.0, 0.3).unwrap();
    let predict =
        |g: &Schedule<f64>, s: Option<&Schedule<f64>>, m, w| analytic::predict(&unit, g, s, m, w).unwrap();
    check_prediction(
        &values,
        "predict.resonant",
        predict(&Schedule::new(1.0 / 12.0, 1.0).unwrap(), None, i, Window::Unbounded),
    );
    check_prediction(&values, "predict.interpolate", predict(&g03, None, i, Window::Unbounded));
    check_prediction(&values, "predict.extrapolate", predict(&g03, None, e, Window::Unbounded));
    let sensor = Schedule::new(0.05, 0.1).unwrap();
    check_prediction(&values, "predict.sensor", predict(&g03, Some(&sensor), i, Window::Duration(3600.0)));
    let declared = Declared::new(0.0, -0.2, 0.0, 0.1, None).unwrap();
    check_prediction(
        &values,
        "predict_unsampled",
        analytic::predict_unsampled(&unit, &g03, declared, i, Window::Unbounded).unwrap(),
    );

    let classify = |w| resonance(Some(analytic::classify(1.5 + 1e-3, 1.0, w).unwrap()));
    assert_eq!(values["classify.near"], classify(Window::Unbounded));
    assert_eq!(values["classify.window"], classify(Window::Duration(4.0)));
    assert_eq!(
        values["classify.none"],
        resonance(Some(analytic::classify(0.3, 1.0, Window::Unbounded).unwrap()))
    );

    let arcsec = std::f64::consts::PI / 648_000.0;
    let tone = Sinusoid::new(10.0 * arcsec, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let (gyro, tracker) = (Schedule::new(0.0, 0.512).unwrap(), Schedule::new(0.0, 0.1).unwrap());
    for (key, mode) in [("residuals.extrapolate", e), ("residuals.interpolate", i)] {
        let s = residuals(&tone, &gyro, &tracker, mode, Span::first(36_000))
            .unwrap()
            .summary()
            .statistics()
            .unwrap();
        assert_eq!(values[key], vec![s.count as f64, s.mean, s.std, s.rms, s.min, s.max], "{key}");
    }

    check_mekf(&values);

    // The 3-axis run: the C caller sees what a Rust caller of the same entry point sees.
    for (key, estimator) in [
        ("three_axis.none", pseudonoise_ffi::PN_ESTIMATOR_NONE),
        ("three_axis.bls", pseudonoise_ffi::PN_ESTIMATOR_BLS),
        ("three_axis.ekf", pseudonoise_ffi::PN_ESTIMATOR_EKF),
    ] {
        let cfg = pseudonoise_ffi::PnThreeAxisConfig {
            amplitude_arcsec: 15.0,
            frequency_hz: std::f64::consts::PI / 3.0,
            rate_cadence: 0.37,
            rate_phase_deg: 0.0,
            star_interval_s: 2.0,
            hours: 3.0,
            mode: pseudonoise_ffi::PN_MODE_INTERPOLATE,
            estimator,
        };
        let mut s = std::mem::MaybeUninit::uninit();
        // SAFETY: both pointers are valid for the call.
        let status = unsafe { pseudonoise_ffi::pn_three_axis_run(&cfg, s.as_mut_ptr()) };
        assert_eq!(status, pseudonoise_ffi::PN_OK);
        // SAFETY: PN_OK means `*out` was written.
        let s = unsafe { s.assume_init() };
        let mut expected = vec![s.perturbed_std_over_amplitude, s.offaxis_ratio];
        for t in &s.trackers {
            expected.extend([
                t.std_arcsec[0],
                t.std_arcsec[1],
                t.mean_arcsec[0],
                t.mean_arcsec[1],
                t.count as f64,
            ]);
        }
        assert_eq!(values[key], expected, "{key}");
    }
}

/// The example of `docs/c-api.md` compiles against the header and prints what the page says.
#[test]
fn docs_example_compiles_and_prints_its_line() {
    if std::env::var_os("PSEUDONOISE_SKIP_C_TEST").is_some() {
        eprintln!("PSEUDONOISE_SKIP_C_TEST is set: the C example was not built");
        return;
    }
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(manifest.join("../docs/c-api.md")).expect("docs/c-api.md");
    let (_, rest) = page.split_once("## Example").expect("an Example section");
    let (_, code) = rest.split_once("```c\n").expect("a C block");
    let (code, after) = code.split_once("```").expect("the block ends");
    let (_, printed) = after.split_once("prints `").expect("the page states the output");
    let (printed, _) = printed.split_once('`').expect("quoted output");
    let dir = std::env::temp_dir().join(format!("pseudonoise-ffi-doc-example-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    std::fs::write(dir.join("example.c"), code).expect("writable");
    let build = Command::new("gcc")
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(manifest.join("include"))
        .arg(dir.join("example.c"))
        .arg(library_dir().join("libpseudonoise_ffi.a"))
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(dir.join("example"))
        .output()
        .expect("gcc runs");
    assert!(build.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&build.stderr));
    let run = Command::new(dir.join("example")).output().expect("the example runs");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(run.status.success());
    assert_eq!(String::from_utf8_lossy(&run.stdout).trim_end(), printed);
}

/// The C program's MEKF scenario (`test_mekf`) through the Rust step API, with the same inputs
/// built by the same floating-point operations.
fn check_mekf(values: &BTreeMap<String, Vec<f64>>) {
    use pseudonoise::Time;
    use pseudonoise::estimation::{MeasurementNoise, Mekf, MekfState, StreamingMekf, TrackerFrame, Update};
    use pseudonoise::nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
    use pseudonoise::three_axis::{GyroSample3, StarObservation};

    let tuning = Mekf::<f64>::default();
    let frames =
        [TrackerFrame::with_axis_noise(UnitQuaternion::identity(), [MeasurementNoise::new(1.0).unwrap(); 2])
            .unwrap()];
    let start = UnitQuaternion::new_unchecked(Quaternion::new((1.0_f64 - 1e-8).sqrt(), 1e-4, 0.0, 0.0));
    let mut filter =
        StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), start, Vector3::zeros())
            .and_then(|f| f.with_covariance(tuning.initial_covariance()))
            .unwrap();
    // unit3() of the C program: x / sqrt(x*x + y*y + z*z), component by component.
    let unit3 = |x: f64, y: f64, z: f64| {
        let n = (x * x + y * y + z * z).sqrt();
        Unit::new_unchecked(Vector3::new(x / n, y / n, z / n))
    };
    let mut updates = 0;
    let mut last: Option<MekfState<f64>> = None;
    for k in 0..=10_i64 {
        filter
            .propagate(GyroSample3 {
                index: k,
                time: Time::new(k as f64),
                rotation: UnitQuaternion::identity(),
            })
            .unwrap();
        if k % 2 == 1 {
            let obs: Vec<_> = [(0.0, 0.0, 1.0), (0.05, 0.0, 1.0), (0.0, 0.04, 1.0)]
                .iter()
                .enumerate()
                .map(|(n, &(x, y, z))| {
                    let d = unit3(x, y, z);
                    StarObservation {
                        time: Time::new((k - 1) as f64),
                        tracker: 0,
                        star: n,
                        measured: d,
                        reference: d,
                    }
                })
                .collect();
            let (mut pre, mut post) = (Vec::new(), Vec::new());
            let state = filter
                .update(&obs, &frames, |phase, r| {
                    let v = [
                        r.residual_arcsec.x,
                        r.residual_arcsec.y,
                        r.predicted.x,
                        r.predicted.y,
                        r.predicted.z,
                    ];
                    if phase == Update::Before { pre.push(v) } else { post.push(v) }
                })
                .unwrap();
            updates += 1;
            for i in 0..3 {
                let expected: Vec<f64> = pre[i].iter().chain(&post[i]).copied().collect();
                assert_eq!(
                    values[&format!("mekf.residual.{updates}.{i}")],
                    expected,
                    "update {updates}, star {i}"
                );
            }
            last = Some(state);
        }
    }
    let flat = |s: &MekfState<f64>, updates: u64| {
        let mut v = vec![1.0, s.time.value(), s.attitude.w, s.attitude.i, s.attitude.j, s.attitude.k];
        v.extend(s.bias.iter());
        v.push(updates as f64);
        for r in 0..6 {
            for c in 0..6 {
                v.push(s.covariance[(r, c)]);
            }
        }
        v
    };
    assert_eq!(values["mekf.state"], flat(&last.unwrap(), 5));
    assert_eq!(values["mekf.predict"], flat(&filter.predict(Time::new(9.5)).unwrap(), 5));
}
