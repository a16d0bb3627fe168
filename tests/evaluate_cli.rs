//! The `evaluate` example (issue 16): run on the files `three_axis --export` writes, it recovers
//! the configured tracker noise within its stated uncertainty, predicts the pseudonoise the
//! export's `summary.json` predicts, estimates the vibration from the gyro rates, and refuses
//! broken copies of the files with one line naming the file, the line and the field.
//!
//! The binaries are located (and built if missing) by `tests/common/example_bin.rs`.

use pseudonoise::io::read_config_csv;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;

/// π/3 Hz, the `three_axis` default frequency.
const F: f64 = std::f64::consts::PI / 3.0;

fn evaluate_bin() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("evaluate"))
}

fn three_axis_bin() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| example_bin::locate("three_axis"))
}

/// A fresh directory under the target directory.
fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe.parent().expect("deps dir").join(format!("evaluate_cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `three_axis --export` into a scratch directory.
fn export(name: &str, args: &[&str]) -> PathBuf {
    let dir = scratch(name);
    let out =
        Command::new(three_axis_bin()).args(args).arg("--export").arg(&dir).output().expect("run three_axis");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    dir
}

/// 30 minutes at c = 0.37 (incommensurate), 2″ tracker noise.
fn noisy() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        export(
            "noisy",
            &[
                "--rate-cadence",
                "0.37",
                "--mode",
                "interpolate",
                "--hours",
                "0.5",
                "--star-noise-arcsec",
                "2",
                "--seed",
                "11",
            ],
        )
    })
}

fn path(dir: &Path, file: &str) -> String {
    dir.join(file).to_str().expect("UTF-8 path").to_string()
}

fn run(args: &[&str]) -> Output {
    Command::new(evaluate_bin()).args(args).output().expect("run evaluate")
}

/// The JSON of a successful run.
fn ok(args: &[&str]) -> Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    serde_json::from_str(&text).expect("JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn files(dir: &Path) -> Vec<String> {
    vec![
        "--gyro".into(),
        path(dir, "gyro.csv"),
        "--stars".into(),
        path(dir, "stars.csv"),
        "--config".into(),
        path(dir, "config.csv"),
    ]
}

/// The given vibration of the export: 15″ at π/3 Hz about body x.
const GIVEN: [&str; 8] = [
    "--amplitude-arcsec",
    "15",
    "--frequency-hz",
    "1.0471975511965976",
    "--axis",
    "1,0,0",
    "--phase-deg",
    "0",
];

/// Every axis's separated noise is within 4 of its stated 1σ uncertainties of the configured 2″
/// (docs/evaluate.md derives the uncertainty; 4σ keeps a false failure near 3e-4 per run of
/// four axes, and the draw of seed 11 is itself 3.3σ off on tracker 1's y axis: its 4 500 noise
/// values have a std of 2.0691″, as the run against truth.aem shows).
fn assert_recovers_two_arcsec(v: &Value) {
    for t in v["trackers"].as_array().expect("trackers") {
        for a in t["axes"].as_array().expect("axes") {
            let (noise, u) = (num(&a["noise_arcsec"]), num(&a["noise_uncertainty_arcsec"]));
            assert!((noise - 2.0).abs() <= 4.0 * u, "{noise} ± {u}: {a}");
            // The uncertainty is a real constraint: at most 10% of the noise here.
            assert!(u > 0.0 && u < 0.2, "{u}");
        }
    }
}

#[test]
fn separated_noise_recovers_the_configured_noise() {
    let dir = noisy();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary"))
            .expect("JSON");
    let mut args = files(dir);
    args.extend(GIVEN.iter().map(|s| s.to_string()));
    // Against the truth the residuals are the drawn noise alone: its realised std per axis.
    let mut truth: Vec<&str> = args.iter().map(String::as_str).collect();
    let truth_aem = path(dir, "truth.aem");
    truth.extend(["--estimator", "none", "--reference", &truth_aem]);
    let drawn = ok(&truth);
    let reference = [
        "--estimator",
        "none",
        "--reference",
        &path(dir, "propagated.aem"),
        "--epoch",
        "2000-01-01T12:00:00",
    ];
    for extra in [&["--estimator", "bls", "--mode", "interpolate", "--sigma-arcsec", "2"][..], &reference[..]]
    {
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend(extra);
        let v = ok(&a);
        assert_recovers_two_arcsec(&v);
        for (t, s) in v["trackers"]
            .as_array()
            .expect("trackers")
            .iter()
            .zip(summary["trackers"].as_array().expect("trackers"))
        {
            let largest = num(&s["predicted"]["pseudonoise_std_arcsec"][0])
                .max(num(&s["predicted"]["pseudonoise_std_arcsec"][1]));
            for i in 0..2 {
                // The prediction from the files (mean intervals, catalog and geometry read back)
                // is the one the export made from the simulator's own objects. Only the base
                // attitude differs: without a reference it is fitted to the first exposure's
                // noisy stars, off by about 2″/√10 ≈ 3e-6 rad, which moves the off-axis cross
                // terms (7e-4 of the perturbed axis) by a few 1e-8″; 1e-6 of the perturbed
                // axis's value is 5e-6″.
                let from_files = num(&t["axes"][i]["predicted_pseudonoise_std_arcsec"]);
                let exported = num(&s["predicted"]["pseudonoise_std_arcsec"][i]);
                assert!((from_files - exported).abs() <= 1e-6 * largest, "{from_files} vs {exported}");
                // Where the pseudonoise is small (the off axis, 0.0033″) the separated noise is
                // the drawn noise's std itself: the pseudonoise adds 0.0033²/4 ≈ 3e-6″ and the
                // BLS's six parameters shrink the std of 4 500 residuals by about 6/9 000 of
                // it, 1.3e-3″.
                let perturbed = num(&t["axes"][i]["predicted_pseudonoise_std_arcsec"]) > 1.0;
                if !perturbed {
                    let d = num(&drawn["trackers"][num(&t["id"]) as usize]["axes"][i]["std_arcsec"]);
                    let n = num(&t["axes"][i]["noise_arcsec"]);
                    assert!((n - d).abs() < 2e-3, "{n} vs drawn {d}");
                }
                if extra[1] == "none" {
                    // Against propagated.aem the residuals are the export's zero-weight ones.
                    let realised = num(&s["realised"][i]["std_arcsec"]);
                    assert!((num(&t["axes"][i]["std_arcsec"]) - realised).abs() < 1e-9, "{t}");
                }
            }
        }
    }
}

#[test]
fn alignments_on_the_command_line_replace_the_config() {
    let dir = noisy();
    let config = read_config_csv(std::io::BufReader::new(
        std::fs::File::open(dir.join("config.csv")).expect("config"),
    ))
    .expect("config.csv");
    let quaternions: Vec<String> = config
        .trackers
        .iter()
        .map(|t| {
            let q = t.alignment.quaternion();
            format!("{:?},{:?},{:?},{:?}", q.w, q.i, q.j, q.k)
        })
        .collect();
    let joined = quaternions.join(";");
    let (g, s) = (path(dir, "gyro.csv"), path(dir, "stars.csv"));
    let mut args = vec!["--gyro", &g, "--stars", &s, "--alignments", &joined, "--sigma-arcsec", "2"];
    args.extend(GIVEN);
    assert_recovers_two_arcsec(&ok(&args));
    // Both, or neither, is refused.
    let c = path(dir, "config.csv");
    let both = ["--gyro", &g, "--stars", &s, "--alignments", &joined, "--config", &c];
    example_bin::assert_refused(&run(&both), &both, "not both");
    let neither = ["--gyro", &g, "--stars", &s];
    example_bin::assert_refused(&run(&neither), &neither, "--config");
}

#[test]
fn auto_vibration_recovers_the_tone_below_nyquist() {
    let dir = noisy();
    let mut args = files(dir);
    args.extend(["--vibration", "auto", "--band-hz", "0.01,1.4"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = ok(&a);
    let vib = &v["vibration"];
    assert_eq!(vib["source"], "auto");
    assert_eq!(vib["aliasing"], "none", "{vib}");
    // The gyro is exact: the rate increments are an exact sampled sinusoid, so the fit is exact
    // up to the refinement's resolution (the bracket shrinks to 1e-13 of a grid step).
    assert!((num(&vib["frequency_hz"]) / F - 1.0).abs() < 1e-9, "{vib}");
    assert!((num(&vib["amplitude_arcsec"]) / 15.0 - 1.0).abs() < 1e-9, "{vib}");
    assert!((num(&vib["axis"][0]) - 1.0).abs() < 1e-12, "{vib}");
    // With the estimated tone the separation still recovers 2″.
    assert_recovers_two_arcsec(&v);
}

#[test]
fn auto_vibration_above_the_gyro_nyquist_is_an_alias_and_says_so_in_a_wide_band() {
    // c = 1.53: the gyro samples every 1.53 periods, f = 1.53 f_s, far above f_s / 2. Uniform
    // samples of f and of its alias |f − 2 f_s| = 0.47 f_s are identical.
    let dir = export("alias", &["--rate-cadence", "1.53", "--mode", "interpolate", "--hours", "0.2"]);
    let fs = F / 1.53;
    let mut args = files(&dir);
    args.extend(["--vibration", "auto"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let v = ok(&a);
    let vib = &v["vibration"];
    // Up to the Nyquist frequency (the default band) only the alias is there.
    assert!((num(&vib["frequency_hz"]) - 0.47 * fs).abs() < 1e-9, "{vib}");
    assert_eq!(vib["aliasing"], "none");
    // The amplitude correction 2 sin(π f Δ)/Δ has the same magnitude at every alias.
    assert!((num(&vib["amplitude_arcsec"]) / 15.0 - 1.0).abs() < 1e-9, "{vib}");
    // Searched up to 1.6 f_s, the true frequency shows as a rival of comparable power.
    let band = format!("0,{}", 1.6 * fs);
    let mut wide = a.clone();
    wide.extend(["--band-hz", &band]);
    let w = ok(&wide);
    let vib = &w["vibration"];
    assert_eq!(vib["aliasing"], "ambiguous", "{vib}");
    let mut candidates: Vec<f64> = vib["alternatives_hz"].as_array().expect("list").iter().map(num).collect();
    candidates.push(num(&vib["frequency_hz"]));
    assert!(candidates.iter().any(|f| (f / F - 1.0).abs() < 1e-6), "{candidates:?}");
    assert!(candidates.iter().any(|f| (f / (0.47 * fs) - 1.0).abs() < 1e-6), "{candidates:?}");
}

/// A copy of the export with `file` replaced by `edit(text)`.
fn broken(name: &str, file: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let src = noisy();
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).expect("mkdir");
    for f in ["gyro.csv", "stars.csv", "config.csv"] {
        let text = std::fs::read_to_string(src.join(f)).expect("read");
        let text = if f == file { edit(&text) } else { text };
        std::fs::write(dir.join(f), text).expect("write");
    }
    dir
}

/// `text` with line `n` (1-based) replaced by `edit(line)`.
fn edit_line(text: &str, n: usize, edit: impl Fn(&str) -> String) -> String {
    text.lines().enumerate().map(|(i, l)| if i + 1 == n { edit(l) } else { l.to_string() } + "\n").collect()
}

/// `line` with field `i` replaced by `value`.
fn set_field(line: &str, i: usize, value: &str) -> String {
    let mut f: Vec<&str> = line.split(',').collect();
    f[i] = value;
    f.join(",")
}

/// An edit of a file's text.
type Edit = Box<dyn Fn(&str) -> String>;

#[test]
fn broken_files_are_refused_with_file_line_and_field() {
    let cases: Vec<(&str, &str, Edit, Vec<&str>)> = vec![
        (
            "truncated",
            "gyro.csv",
            // Cut in the middle of the last row, as an interrupted copy leaves it.
            Box::new(|t: &str| {
                let cut = t.trim_end().rfind(',').expect("a comma") - 3;
                t[..cut].to_string()
            }),
            vec!["gyro.csv", "expected 10 fields"],
        ),
        (
            "nan",
            "stars.csv",
            Box::new(|t: &str| edit_line(t, 10, |l| set_field(l, 4, "NaN"))),
            vec!["stars.csv", "line 10", "`u_x`"],
        ),
        (
            // Rows 5 and 6 swapped: row 5's rotation vector no longer matches its quaternions.
            "swapped",
            "gyro.csv",
            Box::new(|t: &str| {
                let mut lines: Vec<&str> = t.lines().collect();
                lines.swap(4, 5); // lines 5 and 6
                lines.join("\n") + "\n"
            }),
            vec!["gyro.csv", "line 5", "`dphi_x_rad`"],
        ),
        (
            // An exposure time earlier than the previous row's.
            "order",
            "stars.csv",
            Box::new(|t: &str| edit_line(t, 30, |l| set_field(l, 0, "-1"))),
            vec!["stars.csv", "line 30", "`time_s`", "comes before"],
        ),
        (
            "gyro_order",
            "gyro.csv",
            // Index 6 rows on: a smaller index than the previous row's.
            Box::new(|t: &str| edit_line(t, 9, |l| set_field(l, 0, "-100"))),
            vec!["gyro.csv", "line 9", "`index`"],
        ),
        (
            "tracker",
            "stars.csv",
            Box::new(|t: &str| edit_line(t, 7, |l| set_field(l, 2, "5"))),
            vec!["stars.csv", "line 7", "`tracker`", "unknown"],
        ),
        (
            "columns",
            "stars.csv",
            Box::new(|t: &str| edit_line(t, 8, |l| l[..l.rfind(',').expect("comma")].to_string())),
            vec!["stars.csv", "line 8", "expected 12 fields, found 11"],
        ),
        (
            "config",
            "config.csv",
            Box::new(|t: &str| {
                let n = t.lines().position(|l| l.starts_with("seed_low,")).expect("seed_low") + 1;
                edit_line(t, n, |l| set_field(l, 1, "4294967296"))
            }),
            vec!["config.csv", "`value`", "4294967296"],
        ),
    ];
    for (name, file, edit, mentions) in cases {
        let dir = broken(name, file, edit);
        let args = files(&dir);
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend(GIVEN);
        let out = run(&a);
        assert_eq!(out.status.code(), Some(2), "{name}");
        for m in mentions {
            example_bin::assert_refused(&out, &a, m);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn bad_arguments_are_refused() {
    let dir = noisy();
    let args = files(dir);
    let base: Vec<&str> = args.iter().map(String::as_str).collect();
    for (extra, mentions) in [
        (&["--estimator", "none"][..], "needs `--reference`"),
        (&["--vibration", "auto", "--amplitude-arcsec", "3"][..], "give no"),
        (&["--amplitude-arcsec", "3"][..], "both `--amplitude-arcsec` and `--frequency-hz`"),
        (&["--band-hz", "0,1"][..], "needs `--vibration auto`"),
        (&["--vibration", "auto", "--band-hz", "1,0.5"][..], "LOW < HIGH"),
        (&["--amplitude-arcsec", "3", "--frequency-hz", "1", "--axis", "0,0,0"][..], "zero vector"),
        (&["--epoch", "2000-01-01T00:00:00"][..], "needs `--reference`"),
    ] {
        let mut a = base.clone();
        a.extend(extra);
        example_bin::assert_refused(&run(&a), &a, mentions);
    }
    let missing = ["--gyro", "/nonexistent/gyro.csv", "--stars", "x", "--alignments", "1,0,0,0"];
    example_bin::assert_refused(&run(&missing), &missing, "/nonexistent/gyro.csv");
}
