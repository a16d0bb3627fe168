//! The examples' refusals (issue 7), table-driven: for each of `simulate`, `predict`,
//! `three_axis` and `reproduce`, one list of malformed argument vectors, each of which must exit
//! non-zero with exactly one line on stderr naming the offending argument and nothing on stdout
//! ([`example_bin::assert_refused`]). Then the output files: a refused or failing run leaves no
//! file (complete or partial) behind, and the files of a successful run appear complete.
//!
//! The lists cover, per example: unknown flags (`--name value` and `--name=value`), positional
//! words, a flag missing its value, repeated flags, non-numeric values, NaN, ±∞, overflowing and
//! out-of-range numbers, empty strings, line breaks and non-UTF-8 bytes inside an argument,
//! conflicting flags, and output directories that cannot be created or written. The existing CLI
//! tests (`tests/cli.rs`, `tests/analytic_predict_cli.rs`, `tests/three_axis_cli.rs`) check the
//! successful outputs and a first set of refusals; this file adds the rest.

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "common/example_bin.rs"]
mod example_bin;

fn run(bin: &Path, args: &[OsString]) -> Output {
    Command::new(bin).args(args).output().expect("run the example")
}

/// `base` with `extra` appended, or with the value of flag `replace` swapped.
fn with(base: &[&str], extra: &[&str]) -> Vec<String> {
    base.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn replaced(base: &[&str], flag: &str, value: &str) -> Vec<String> {
    let mut v: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    let i = v.iter().position(|a| a == flag).expect("flag in the base command");
    v[i + 1] = value.to_string();
    v
}

fn without(base: &[&str], flag: &str) -> Vec<String> {
    let mut v: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    let i = v.iter().position(|a| a == flag).expect("flag in the base command");
    v.drain(i..i + 2);
    v
}

/// Refusals shared by every example: `base` is a valid command line, `numeric` one of its
/// numeric flags.
fn common_cases(base: &[&str], numeric: &str) -> Vec<(Vec<String>, String)> {
    let n = numeric.to_string();
    vec![
        (with(base, &["--bogus", "1"]), "--bogus".into()),
        (with(base, &["--bogus=1"]), "--bogus".into()),
        (with(base, &["--"]), "--".into()),
        (with(base, &["stray"]), "stray".into()),
        (with(base, &["-x"]), "-x".into()),
        (with(base, &[numeric]), n.clone()),
        (with(base, &[&format!("{numeric}=1"), numeric, "2"]), n.clone()),
        (replaced(base, numeric, "abc"), n.clone()),
        (replaced(base, numeric, ""), n.clone()),
        (replaced(base, numeric, " "), n.clone()),
        (replaced(base, numeric, "NaN"), n.clone()),
        (replaced(base, numeric, "-nan"), n.clone()),
        (replaced(base, numeric, "inf"), n.clone()),
        (replaced(base, numeric, "-inf"), n.clone()),
        (replaced(base, numeric, "infinity"), n.clone()),
        (replaced(base, numeric, "1e999"), n.clone()),
        (replaced(base, numeric, "0x10"), n.clone()),
        (replaced(base, numeric, "1,5"), n.clone()),
        // A line break inside the value must not split the message over two lines.
        (replaced(base, numeric, "1\nerror: forged"), n.clone()),
        (replaced(base, numeric, "\r"), n),
    ]
}

fn check(bin: &Path, cases: &[(Vec<String>, String)]) {
    for (args, mentions) in cases {
        let os: Vec<OsString> = args.iter().map(OsString::from).collect();
        let shown: Vec<&str> = args.iter().map(String::as_str).collect();
        example_bin::assert_refused(&run(bin, &os), &shown, mentions);
    }
}

/// An argument that is not valid UTF-8 (`std::env::args` would panic on it) is refused.
fn check_non_utf8(bin: &Path, base: &[&str]) {
    let mut os: Vec<OsString> = base.iter().map(OsString::from).collect();
    os.push(OsString::from_vec(b"--mode\xff".to_vec()));
    let out = run(bin, &os);
    example_bin::assert_refused(&out, base, "UTF-8");
    let mut os: Vec<OsString> = base.iter().map(OsString::from).collect();
    os.push(OsString::from("--rate-phase"));
    os.push(OsString::from_vec(b"1\xfe".to_vec()));
    example_bin::assert_refused(&run(bin, &os), base, "UTF-8");
}

/// A scratch directory under the target directory, emptied.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_refusals").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

/// Every file under `dir`, recursively (hidden temporaries included).
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() { out.extend(files(&p)) } else { out.push(p) }
    }
    out.sort();
    out
}

/// A file's lines without the AEM's `CREATION_DATE` (the clock time of the run).
fn content(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("a UTF-8 export file");
    text.lines().filter(|l| !l.starts_with("CREATION_DATE")).map(str::to_string).collect()
}

const SIMULATE: [&str; 8] =
    ["--rate-cadence", "0.5", "--sensor-cadence", "0.1", "--mode", "interpolate", "--count", "10"];

#[test]
fn simulate_refusals() {
    let bin = example_bin::locate("simulate");
    let b = &SIMULATE[..];
    let mut cases = common_cases(b, "--rate-cadence");
    cases.extend(common_cases(b, "--count"));
    for (args, m) in [
        (without(b, "--sensor-cadence"), "--sensor-cadence"),
        (replaced(b, "--mode", ""), "--mode"),
        (replaced(b, "--mode", "Interpolate"), "--mode"),
        (replaced(b, "--mode", "interpolate "), "--mode"),
        (with(b, &["--mode=extrapolate"]), "--mode"),
        (replaced(b, "--count", "-1"), "--count"),
        (replaced(b, "--count", "1e3"), "--count"),
        (replaced(b, "--count", "18446744073709551616"), "--count"),
        (replaced(b, "--rate-cadence", "-0"), "--rate-cadence"),
        (replaced(b, "--sensor-cadence", "nan"), "--sensor-cadence"),
        (replaced(b, "--sensor-cadence", "1e300"), "--rate-cadence"),
        (with(b, &["--rate-phase", "-inf"]), "--rate-phase"),
        (with(b, &["--rate-phase", ""]), "--rate-phase"),
        (with(b, &["--sensor-phase", "nan"]), "--sensor-phase"),
        (with(b, &["--sensor-phase", "-1e300"]), "--sensor-phase"),
        (with(b, &["--rate-phase", "1e300\n"]), "--rate-phase"),
    ] {
        cases.push((args, m.to_string()));
    }
    check(&bin, &cases);
    check_non_utf8(&bin, b);
}

const PREDICT: [&str; 4] = ["--rate-cadence", "0.5", "--mode", "interpolate"];

#[test]
fn predict_refusals() {
    let bin = example_bin::locate("predict");
    let b = &PREDICT[..];
    let mut cases = common_cases(b, "--rate-cadence");
    for (args, m) in [
        (without(b, "--rate-cadence"), "--rate-cadence"),
        (without(b, "--mode"), "--mode"),
        (replaced(b, "--mode", ""), "--mode"),
        (replaced(b, "--rate-cadence", "0"), "--rate-cadence"),
        (replaced(b, "--rate-cadence", "-1e-300"), "--rate-cadence"),
        (with(b, &["--sensor-cadence", "0"]), "--sensor-cadence"),
        (with(b, &["--sensor-cadence", "-2"]), "--sensor-cadence"),
        (with(b, &["--sensor-cadence", "inf"]), "--sensor-cadence"),
        (with(b, &["--sensor-cadence", ""]), "--sensor-cadence"),
        (with(b, &["--sensor-cadence", "1", "--sensor-cadence=2"]), "--sensor-cadence"),
        (with(b, &["--rate-phase", "nan"]), "--rate-phase"),
        (with(b, &["--rate-phase", "-inf"]), "--rate-phase"),
        (with(b, &["--sensor-phase", "inf"]), "--sensor-phase"),
        (with(b, &["--sensor-phase", "x"]), "--sensor-phase"),
        (with(b, &["--count", "10"]), "--count"),
    ] {
        cases.push((args, m.to_string()));
    }
    check(&bin, &cases);
    check_non_utf8(&bin, b);
}

const THREE_AXIS: [&str; 6] = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.01"];

#[test]
fn three_axis_refusals() {
    let bin = example_bin::locate("three_axis");
    let b = &THREE_AXIS[..];
    let mut cases = common_cases(b, "--hours");
    cases.extend(common_cases(b, "--rate-cadence"));
    // A regular file where a directory is needed: no export directory can be created under it
    // (this also holds for root, for whom permission bits do not refuse anything).
    let dir = scratch("three_axis_refusals");
    let file = dir.join("a-file");
    std::fs::write(&file, b"not a directory").unwrap();
    let under_file = file.join("export");
    let under_file = under_file.to_str().unwrap();
    for (args, m) in [
        (without(b, "--mode"), "--mode"),
        (without(b, "--rate-cadence"), "--rate-cadence"),
        (replaced(b, "--mode", "spline"), "--mode"),
        (replaced(b, "--rate-cadence", "0"), "--rate-cadence"),
        (replaced(b, "--rate-cadence", "1e-300"), "--rate-cadence"),
        (replaced(b, "--hours", "0"), "--hours"),
        (replaced(b, "--hours", "-1"), "--hours"),
        (replaced(b, "--hours", "1e12"), "exposures"),
        (with(b, &["--star-interval", "0"]), "--star-interval"),
        (with(b, &["--star-interval", "1e-300"]), "exposures"),
        (with(b, &["--amplitude-arcsec", "0"]), "--amplitude-arcsec"),
        (with(b, &["--amplitude-arcsec", "1e-7"]), "--amplitude-arcsec"),
        (with(b, &["--amplitude-arcsec", "324000"]), "--amplitude-arcsec"),
        (with(b, &["--amplitude-arcsec", "nan"]), "--amplitude-arcsec"),
        (with(b, &["--frequency-hz", "inf"]), "--frequency-hz"),
        (with(b, &["--frequency-hz", "-1"]), "--frequency-hz"),
        (with(b, &["--rate-phase", "inf"]), "--rate-phase"),
        (with(b, &["--rate-phase", "nan"]), "--rate-phase"),
        (with(b, &["--seed", "-1"]), "--seed"),
        (with(b, &["--seed", "1.5"]), "--seed"),
        (with(b, &["--seed", "18446744073709551616"]), "--seed"),
        (with(b, &["--seed", ""]), "--seed"),
        (with(b, &["--star-noise-arcsec", "-1"]), "--star-noise-arcsec"),
        (with(b, &["--star-noise-arcsec", "inf"]), "--star-noise-arcsec"),
        (with(b, &["--estimator", ""]), "--estimator"),
        (with(b, &["--estimator", "EKF"]), "--estimator"),
        // The EKF tuning (issue 14): a misspelt `auto`, a negative value, a flag without the EKF.
        (with(b, &["--estimator", "ekf", "--ekf-sigma-arcsec", "Auto"]), "--ekf-sigma-arcsec"),
        (with(b, &["--estimator", "ekf", "--ekf-rrw", "-1"]), "--ekf-rrw"),
        (with(b, &["--estimator", "bls", "--ekf-arw", "1e-7"]), "--ekf-arw"),
        (with(b, &["--export", ""]), "--export"),
        (with(b, &["--export"]), "--export"),
        // Conflicting: an AEM epoch without an export; an epoch that is not one.
        (with(b, &["--epoch", "2000-01-01T12:00:00"]), "--epoch"),
        (with(b, &["--export", under_file, "--epoch", ""]), "--epoch"),
        (with(b, &["--export", under_file, "--epoch", "2000-13-01T00:00:00"]), "--epoch"),
        (with(b, &["--export", under_file, "--epoch", "2000-01-01T12:00:00\n"]), "--epoch"),
        // Unwritable export directory.
        (with(b, &["--export", under_file]), "export"),
    ] {
        cases.push((args, m.to_string()));
    }
    check(&bin, &cases);
    check_non_utf8(&bin, b);
    assert_eq!(files(&dir), vec![file], "a refused run wrote something");
}

#[test]
fn reproduce_refusals() {
    let bin = example_bin::locate("reproduce");
    let dir = scratch("reproduce_refusals");
    let out = dir.join("figures");
    let out_s = out.to_str().unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, b"not a directory").unwrap();
    let under_file = file.join("figures");
    let base = ["--out", out_s, "--cycles", "1", "--points", "4"];
    let b = &base[..];
    let mut cases = common_cases(b, "--cycles");
    cases.extend(common_cases(b, "--points"));
    for (args, m) in [
        (replaced(b, "--cycles", "0"), "--cycles"),
        (replaced(b, "--cycles", "-5"), "--cycles"),
        (replaced(b, "--cycles", "1e300"), "--cycles"),
        (replaced(b, "--points", "0"), "--points"),
        (replaced(b, "--points", "3"), "--points"),
        (replaced(b, "--points", "-1"), "--points"),
        (replaced(b, "--points", "2.5"), "--points"),
        (replaced(b, "--points", "18446744073709551615"), "--points"),
        (replaced(b, "--out", ""), "--out"),
        (replaced(b, "--out", under_file.to_str().unwrap()), "--out"),
        (replaced(b, "--out", file.to_str().unwrap()), "--out"),
        (with(b, &["--out", out_s]), "--out"),
    ] {
        cases.push((args, m.to_string()));
    }
    check(&bin, &cases);
    check_non_utf8(&bin, b);
    assert_eq!(files(&dir), vec![file], "a refused run wrote something");
}

/// `three_axis --export`: a run whose export fails part-way (one of its target names is taken
/// by a directory, so the rename onto it fails) is refused, prints nothing on stdout and leaves
/// no temporary file; every file it did write is complete (the same bytes as a successful run's).
/// A successful export then writes every file complete, with no temporary left behind.
#[test]
fn three_axis_export_is_atomic() {
    let bin = example_bin::locate("three_axis");
    let good = scratch("export_good");
    let mut args: Vec<String> = with(&THREE_AXIS, &["--export", good.to_str().unwrap()]);
    let ok = run(&bin, &args.iter().map(OsString::from).collect::<Vec<_>>());
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let written = files(&good);
    let names: Vec<String> =
        written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    for name in
        ["config.csv", "gyro.csv", "propagated.aem", "stars.csv", "summary.json", "truth.aem", "truth.csv"]
    {
        assert!(names.iter().any(|n| n == name), "{name} missing from {names:?}");
    }
    assert!(names.iter().all(|n| !n.starts_with('.')), "temporary file left: {names:?}");

    for blocked in ["gyro.csv", "stars.csv", "summary.json"] {
        let bad = scratch("export_blocked");
        std::fs::create_dir(bad.join(blocked)).unwrap();
        let last = args.len() - 1;
        args[last] = bad.to_str().unwrap().to_string();
        let out = run(&bin, &args.iter().map(OsString::from).collect::<Vec<_>>());
        let shown: Vec<&str> = args.iter().map(String::as_str).collect();
        example_bin::assert_refused(&out, &shown, blocked);
        for f in files(&bad) {
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            assert!(!name.starts_with('.'), "{blocked}: temporary file {name} left");
            let (got, complete) = (content(&f), content(&good.join(&name)));
            assert_eq!(got, complete, "{blocked}: {name} differs from a complete export");
        }
    }
}

/// `reproduce`: nothing is printed or written before the arguments and the output directory are
/// known good, and a directory that exists but cannot take a file (its probe name is taken by a
/// directory that cannot be replaced) is refused before any figure runs.
#[test]
fn reproduce_refuses_before_writing() {
    let bin = example_bin::locate("reproduce");
    let dir = scratch("reproduce_probe");
    std::fs::create_dir_all(dir.join(".write-test").join("keep")).unwrap();
    let args = ["--out", dir.to_str().unwrap(), "--cycles", "1", "--points", "4"];
    let out = run(&bin, &args.iter().map(OsString::from).collect::<Vec<_>>());
    example_bin::assert_refused(&out, &args, "--out");
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
}
