//! `three_axis --export` with `--time-system`, `--aem-version` and `--object-id` (issue 16).
//!
//! The leap-second case is the issue's: a run from 2016-12-31T23:00:00 UTC over 2 h crosses the
//! leap second that IERS Bulletin C 52 announced for the end of 2016-12-31, so t = 3600 s is
//! `2016-12-31T23:59:60` and t = 3601 s is `2017-01-01T00:00:00`. Exposures every second
//! (`--star-interval 1`) put a record at both.

use pseudonoise::io::{AemVersion, Epoch, TimeSystem, read_aem};
use serde_json::Value;
use std::path::PathBuf;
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

fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe.parent().expect("deps dir").join(format!("export_time-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const BASE: [&str; 6] = ["--rate-cadence", "0.37", "--mode", "interpolate", "--star-interval", "1"];

/// Runs with `extra` and `--export` into a fresh directory; returns it.
fn export(name: &str, extra: &[&str]) -> PathBuf {
    let dir = scratch(name);
    let mut args = BASE.to_vec();
    args.extend(["--export", dir.to_str().unwrap()]);
    args.extend(extra);
    let out = run(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    dir
}

fn text(dir: &std::path::Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap()
}

/// The data line of the record at exposure `j` (`DATA_START` is followed by one line per record).
fn data_epoch(aem: &str, j: usize) -> &str {
    let start = aem.lines().position(|l| l == "DATA_START").unwrap();
    aem.lines().nth(start + 1 + j).unwrap().split(' ').next().unwrap()
}

#[test]
fn utc_run_across_the_end_of_2016_labels_the_leap_second() {
    let dir = export("utc", &["--hours", "2", "--epoch", "2016-12-31T23:00:00"]);
    let aem = text(&dir, "truth.aem");
    assert_eq!(data_epoch(&aem, 3599), "2016-12-31T23:59:59.000000000");
    assert_eq!(data_epoch(&aem, 3600), "2016-12-31T23:59:60.000000000");
    assert_eq!(data_epoch(&aem, 3601), "2017-01-01T00:00:00.000000000");
    assert!(aem.contains("\nSTOP_TIME = 2017-01-01T00:59:58.000000000\n"), "7199 s after the start");
    // A leap-second-aware reader gets the time tags back.
    let zero: Epoch = "2016-12-31T23:00:00".parse().unwrap();
    for seg in [read_aem(aem.as_bytes()).unwrap(), read_aem(text(&dir, "propagated.aem").as_bytes()).unwrap()]
    {
        assert_eq!(seg[0].records.len(), 7200);
        for (j, (e, _)) in seg[0].records.iter().enumerate() {
            assert_eq!(e.seconds_since(&zero), j as f64);
        }
    }
    // Without --time-system, summary.json has no `time_system` key (its contract is unchanged).
    let summary: Value = serde_json::from_str(&text(&dir, "summary.json")).unwrap();
    assert!(summary["configuration"].get("time_system").is_none());
    assert_eq!(summary["configuration"]["epoch"], "2016-12-31T23:00:00.000000000");
}

#[test]
fn time_system_sets_the_keyword_and_the_labels() {
    let dir = export("tai", &["--hours", "2", "--epoch", "2016-366T23:00:00", "--time-system", "TAI"]);
    let aem = text(&dir, "truth.aem");
    assert!(aem.contains("\nTIME_SYSTEM = TAI\n"));
    // TAI labels are uniform: no 23:59:60, t = 3600 s is midnight.
    assert_eq!(data_epoch(&aem, 3600), "2017-01-01T00:00:00.000000000");
    assert!(!aem.contains(":60."));
    let seg = read_aem(aem.as_bytes()).unwrap();
    assert_eq!(seg[0].records[0].0.system(), TimeSystem::Tai);
    let summary: Value = serde_json::from_str(&text(&dir, "summary.json")).unwrap();
    assert_eq!(summary["configuration"]["time_system"], "TAI");
    // The CREATION_DATE stays UTC (504.0-B-1 and B-2 define it so): a valid UTC epoch.
    let created = aem.lines().find_map(|l| l.strip_prefix("CREATION_DATE = ")).unwrap();
    assert!(created.parse::<Epoch>().is_ok(), "{created}");
    for system in ["TT", "GPS", "TDB"] {
        let dir = export(system, &["--hours", "0.01", "--time-system", system]);
        assert!(text(&dir, "truth.aem").contains(&format!("\nTIME_SYSTEM = {system}\n")));
        assert!(text(&dir, "truth.aem").contains("\nSTART_TIME = 2000-01-01T12:00:00.000000000\n"));
    }
}

#[test]
fn leap_second_epoch_is_accepted_only_where_it_exists() {
    let dir = export("leap", &["--hours", "0.01", "--epoch", "2016-12-31T23:59:60"]);
    assert_eq!(data_epoch(&text(&dir, "truth.aem"), 1), "2017-01-01T00:00:00.000000000");
    for (epoch, system) in [("2017-12-31T23:59:60", "UTC"), ("2016-12-31T23:59:60", "TAI")] {
        let mut args = BASE.to_vec();
        let d = scratch("refused");
        args.extend([
            "--hours",
            "0.01",
            "--export",
            d.to_str().unwrap(),
            "--epoch",
            epoch,
            "--time-system",
            system,
        ]);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&format!("`{epoch}` is not a leap second of {system}")), "{err}");
        assert!(out.stdout.is_empty() && !d.exists());
    }
}

#[test]
fn aem_version_2_holds_the_same_records() {
    let v1 = export("v1", &["--hours", "0.05"]);
    let v2 = export("v2", &["--hours", "0.05", "--aem-version", "2"]);
    for f in ["truth.aem", "propagated.aem"] {
        let (a, b) = (text(&v1, f), text(&v2, f));
        assert!(a.starts_with("CCSDS_AEM_VERS = 1.0\n") && b.starts_with("CCSDS_AEM_VERS = 2.0\n"));
        assert!(!b.contains("ATTITUDE_DIR") && !b.contains("QUATERNION_TYPE"));
        let (ra, rb) = (read_aem(a.as_bytes()).unwrap(), read_aem(b.as_bytes()).unwrap());
        assert_eq!((ra[0].version, rb[0].version), (AemVersion::V1, AemVersion::V2));
        assert_eq!(ra[0].records, rb[0].records);
        // Apart from the version line and the two 1.0-only keywords, the files are the same
        // (CREATION_DATE aside: the runs may straddle a second).
        let keep = |s: &str| -> Vec<String> {
            s.lines()
                .filter(|l| !l.starts_with("CCSDS_AEM_VERS") && !l.starts_with("CREATION_DATE"))
                .filter(|l| !l.starts_with("ATTITUDE_DIR") && !l.starts_with("QUATERNION_TYPE"))
                .map(String::from)
                .collect()
        };
        assert_eq!(keep(&a), keep(&b));
    }
    // The other files do not depend on the version.
    for f in ["gyro.csv", "stars.csv", "config.csv", "truth.csv", "summary.json"] {
        assert_eq!(text(&v1, f), text(&v2, f), "{f}");
    }
}

#[test]
fn object_id_is_an_international_designator() {
    let default = export("id-default", &["--hours", "0.01"]);
    assert!(text(&default, "truth.aem").contains("\nOBJECT_ID = 0000-000A\n"));
    let given = export("id-given", &["--hours", "0.01", "--object-id", "1996-062A"]);
    assert!(text(&given, "propagated.aem").contains("\nOBJECT_ID = 1996-062A\n"));
    for bad in ["SIMULATED", "96-062A", "1996-62A", "1996-062", "1996-062ABCD", "1996-062a"] {
        let d = scratch("id-bad");
        let mut args = BASE.to_vec();
        args.extend(["--hours", "0.01", "--export", d.to_str().unwrap(), "--object-id", bad]);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("international designator"), "{bad}");
    }
    // The AEM flags need --export.
    for flag in [["--time-system", "TAI"], ["--aem-version", "2"], ["--object-id", "1996-062A"]] {
        let mut args = BASE.to_vec();
        args.extend(flag);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains(&format!("`{}` needs `--export`", flag[0])));
    }
}
