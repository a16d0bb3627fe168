//! The `three_axis --export DIR` contract (issue 8): the five files (and `config.csv`) exist,
//! parse with `pseudonoise::io`, equal the library's own simulation bit for bit, the AEMs match the
//! truth, and the printed JSON is unchanged.
//!
//! The example binary is located (and built if missing) by `tests/common/example_bin.rs`.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
use pseudonoise::io::{Epoch, read_aem, read_attitude_csv, read_config_csv, read_gyro_csv, read_stars_csv};
use pseudonoise::three_axis::StarSensor;
use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers};
use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;

fn bin() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("three_axis"))
}

fn run(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().expect("run three_axis")
}

/// A fresh directory under the target directory for one test.
fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe.parent().expect("deps dir").join(format!("io_export-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn export_writes_the_contract_files_matching_the_library() {
    let dir = scratch("contract");
    let d = dir.to_str().unwrap();
    let args = [
        "--rate-cadence",
        "0.37",
        "--mode",
        "interpolate",
        "--hours",
        "0.1",
        "--star-noise-arcsec",
        "1",
        "--seed",
        "9",
    ];
    let plain = run(&args);
    assert!(plain.status.success());
    let mut with_export = args.to_vec();
    with_export.extend(["--export", d, "--epoch", "2026-03-01T06:30:00"]);
    let out = run(&with_export);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The printed JSON is the same as without --export.
    assert_eq!(out.stdout, plain.stdout);
    for f in
        ["gyro.csv", "stars.csv", "truth.aem", "propagated.aem", "summary.json", "config.csv", "truth.csv"]
    {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    // No temporary file is left behind.
    let names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(names.len(), 7, "{names:?}");

    // The same configuration built with the library (the example's documented set-up).
    let vib = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let trackers = paper_trackers(
        &UnitQuaternion::identity(),
        &Vector3::x(),
        Schedule::new(0.0, 2.0).unwrap(),
        8.0 * DEG,
        3.0 * DEG,
    )
    .unwrap()
    .map(|t| t.with_noise_arcsec(1.0, 9).unwrap());
    let exposures = 180; // 0.1 h / 2 s
    let file = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let g = read_gyro_csv(file("gyro.csv").as_slice()).unwrap();
    for s in &g {
        assert_eq!(*s, gyro.relative_sample(&motion, s.index));
    }
    let obs = read_stars_csv(file("stars.csv").as_slice(), 2).unwrap();
    let mut expected = Vec::new();
    for j in 0..exposures {
        for t in &trackers {
            expected.extend(t.observations(&t.expose(&motion, j)));
        }
    }
    assert_eq!(obs, expected);
    // The gyro covers the observations in both modes.
    assert!(g[1].time.value() < 0.0 && g[g.len() - 2].time.value() > 358.0);

    let cfg = read_config_csv(file("config.csv").as_slice()).unwrap();
    assert_eq!(
        (cfg.rate_cadence(), cfg.seed, cfg.trackers.len()),
        (0.37 * vib.period() * vib.frequency(), 9, 2)
    );
    assert_eq!(cfg.trackers[1].alignment, *trackers[1].alignment());

    // AEMs: one record per exposure; truth equal to the model at the tag; epochs from --epoch.
    let zero: Epoch = "2026-03-01T06:30:00".parse().unwrap();
    let truth = read_aem(file("truth.aem").as_slice()).unwrap();
    assert_eq!(truth[0].records.len(), exposures as usize);
    assert_eq!(truth[0].get("START_TIME"), Some("2026-03-01T06:30:00.000000000"));
    for (j, (e, q)) in truth[0].records.iter().enumerate() {
        let t = Time::new(2.0 * j as f64);
        assert_eq!(e.seconds_since(&zero), t.value());
        assert_eq!(*q, motion.attitude(t));
    }
    let truth_csv = read_attitude_csv(file("truth.csv").as_slice()).unwrap();
    assert_eq!(truth_csv.len(), truth[0].records.len());
    for ((t, q), (_, a)) in truth_csv.iter().zip(&truth[0].records) {
        assert_eq!((q, a), (&motion.attitude(*t), a));
        assert_eq!(q, a);
    }
    // The propagated attitude is off the truth by pseudonoise only: at most a few times the
    // 15″ amplitude, and not zero.
    let prop = read_aem(file("propagated.aem").as_slice()).unwrap();
    let worst =
        prop[0].records.iter().zip(&truth[0].records).map(|(a, b)| a.1.angle_to(&b.1)).fold(0.0, f64::max);
    assert!(worst > 0.1 * ARCSEC && worst < 45.0 * ARCSEC, "{}", worst / ARCSEC);

    // The summary: predicted std per axis, resonance classification, realised statistics.
    let summary: Value = serde_json::from_slice(&file("summary.json")).unwrap();
    let printed: Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert_eq!(summary["run"], printed);
    for (id, t) in summary["trackers"].as_array().unwrap().iter().enumerate() {
        assert_eq!(t["id"], id);
        let p = t["perturbed_axis"].as_u64().unwrap() as usize;
        let predicted = t["predicted"]["std_arcsec"][p].as_f64().unwrap();
        // The 1-D pseudonoise: 0.30962·15″ for incommensurate interpolation at c = 0.37
        // (docs/theory.md); every star has gain ±1 on the perturbed axis, and the 1″ tracker
        // noise adds in quadrature (docs/theory.md, "3-axis prediction per tracker axis"). The
        // 1e-4 allowed on the ratio is 1.5e-3″ on the std.
        let one_d = t["predicted"]["std_over_amplitude"].as_f64().unwrap();
        assert!((one_d - 0.30962).abs() < 1e-4, "{one_d}");
        let expected = ((0.30962_f64 * 15.0).powi(2) + 1.0).sqrt();
        assert!((predicted - expected).abs() < 2e-3, "{predicted} vs {expected}");
        assert_eq!(t["predicted"]["rate_resonance"]["verdict"], "none");
        assert_eq!(t["predicted"]["rate_resonance"]["q"], 2);
        let realised = t["realised"][p]["std_arcsec"].as_f64().unwrap();
        // 180 exposures with 1″ white noise on top: within 10% of the prediction.
        assert!((realised / predicted - 1.0).abs() < 0.1, "{realised} vs {predicted}");
    }

    // Import → estimate equals the in-memory estimate exactly.
    let alignments: Vec<_> = trackers.iter().map(|t| *t.alignment()).collect();
    let mem_gyro: Vec<_> = g.iter().map(|s| gyro.relative_sample(&motion, s.index)).collect();
    let bls = Bls::new(MeasurementNoise::new(1.0).unwrap()).with_bias(true);
    let start =
        motion.attitude(Time::new(0.0)) * UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, 0.0, -1e-4));
    let solve = |gy: &[_], ob: &[_]| {
        let p = Problem::new(gy, ob, &alignments, Propagation::Interpolate)
            .unwrap()
            .with_gyro_epoch(Time::new(0.0))
            .unwrap();
        bls.solve(&p, start, Vector3::zeros()).unwrap()
    };
    assert_eq!(solve(&g, &obs), solve(&mem_gyro, &expected));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn export_failures_are_one_line_on_stderr() {
    let dir = scratch("blocked");
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    // A regular file where the directory should be.
    std::fs::write(&dir, b"not a directory").unwrap();
    let d = dir.to_str().unwrap();
    for args in [
        vec!["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.01", "--export", d],
        vec![
            "--rate-cadence",
            "0.37",
            "--mode",
            "interpolate",
            "--hours",
            "0.01",
            "--export",
            "x",
            "--epoch",
            "2026-13-01T00:00:00",
        ],
        vec!["--rate-cadence", "0.37", "--mode", "interpolate", "--epoch", "2026-01-01T00:00:00"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        assert_eq!(String::from_utf8_lossy(&out.stderr).trim_end().lines().count(), 1, "{args:?}");
    }
    assert!(!Path::new("x").exists());
    let _ = std::fs::remove_file(&dir);
}
