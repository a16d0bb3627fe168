//! `--help` for every example (issue 13): the usage text on stdout, exit status 0, and the flags
//! it lists are exactly the flags the example accepts.
//!
//! Each example keeps its command line in one `USAGE` text; `examples/common/args.rs` accepts
//! exactly the flags of its `Options:` section and refuses (by a panic, which these runs would
//! show) to read a flag that section does not list. The tests here check that from outside, by
//! running the binaries (built as in `tests/common/example_bin.rs`):
//! - `--help` and `-h` print the same text, starting `Usage: NAME`, and nothing else;
//! - the `Options:` section lists exactly the example's flags as they stood before `--help`
//!   existed (the fixed contract, spelled out below), and so does the `Usage:` synopsis;
//! - every listed flag is accepted: given twice it is refused as repeated, not as unknown;
//! - a run that reads every flag does not panic (no flag is read without being listed).

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "common/example_bin.rs"]
mod example_bin;

/// The examples and their flags (the contract, as the examples accepted them before issue 13,
/// plus the sensor-error flags of issue 12: `--gyro-delay`, `--sensor-bias`, `--sensor-noise`,
/// and `simulate`'s `--seed`; issue 17: `predict`'s `--count` and `--seed`, `simulate`'s flags;
/// issue 16: `three_axis`'s `--time-system`, `--aem-version`, `--object-id`; issue 14: its `--ekf-*`).
const EXAMPLES: &[(&str, &[&str])] = &[
    (
        "simulate",
        &[
            "rate-cadence",
            "sensor-cadence",
            "rate-phase",
            "sensor-phase",
            "mode",
            "count",
            "gyro-delay",
            "sensor-bias",
            "sensor-noise",
            "seed",
        ],
    ),
    (
        "predict",
        &[
            "rate-cadence",
            "sensor-cadence",
            "rate-phase",
            "sensor-phase",
            "mode",
            "count",
            "gyro-delay",
            "sensor-bias",
            "sensor-noise",
            "seed",
        ],
    ),
    (
        "three_axis",
        &[
            "rate-cadence",
            "mode",
            "hours",
            "star-interval",
            "amplitude-arcsec",
            "frequency-hz",
            "rate-phase",
            "seed",
            "star-noise-arcsec",
            "estimator",
            "export",
            "epoch",
            "time-system",
            "aem-version",
            "object-id",
            "ekf-sigma-arcsec",
            "ekf-arw",
            "ekf-rrw",
            "ekf-initial-sigma-arcsec",
            "ekf-initial-bias-sigma",
            "ekf-window-s",
        ],
    ),
    ("reproduce", &["out", "cycles", "points"]),
    ("bring_your_own", &["mode", "exposures"]),
    // Issue 16; its runs that read every flag are in tests/evaluate_cli.rs (they need files).
    (
        "evaluate",
        &[
            "gyro",
            "stars",
            "config",
            "alignments",
            "estimator",
            "reference",
            "epoch",
            "mode",
            "sigma-arcsec",
            "amplitude-arcsec",
            "frequency-hz",
            "axis",
            "phase-deg",
            "vibration",
            "band-hz",
        ],
    ),
];

/// The example binaries, each built (up to date) once per test binary.
fn bin(name: &str) -> &'static PathBuf {
    static BINS: OnceLock<BTreeMap<&'static str, PathBuf>> = OnceLock::new();
    let bins = BINS.get_or_init(|| EXAMPLES.iter().map(|(n, _)| (*n, example_bin::locate(n))).collect());
    &bins[name]
}

fn run(name: &str, args: &[&str]) -> Output {
    Command::new(bin(name)).args(args).output().expect("run the example")
}

/// The usage text `args` prints, checking the help contract: status 0, nothing on stderr.
fn help(name: &str, args: &[&str]) -> String {
    let out = run(name, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{name} {args:?}: {stderr}");
    assert!(out.stderr.is_empty(), "{name} {args:?}: stderr {stderr}");
    let text = String::from_utf8(out.stdout).expect("UTF-8 usage");
    assert!(text.starts_with(&format!("Usage: {name} ")), "{name} {args:?}: {text}");
    assert!(text.ends_with('\n'), "{name}: the usage ends its last line");
    text
}

/// The names `--name` in `text` (without the dashes).
fn dashed_names(text: &str) -> BTreeSet<String> {
    text.split(|c: char| c.is_whitespace() || c == '[' || c == ']' || c == ',')
        .filter_map(|w| w.strip_prefix("--"))
        .map(|w| w.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '-').collect::<String>())
        .filter(|w| !w.is_empty())
        .collect()
}

/// The flags of the `Options:` section: its lines that start with two spaces and a dash, each
/// naming its flag with the first `--name`; `help` dropped.
fn listed_options(usage: &str) -> BTreeSet<String> {
    let section = usage.split("\nOptions:\n").nth(1).expect("an Options: section");
    let section = section.split("\n\n").next().unwrap_or_default();
    let mut flags = BTreeSet::new();
    for line in section.lines().filter(|l| l.starts_with("  -")) {
        let first = dashed_names(line).into_iter().next().unwrap_or_else(|| panic!("no flag on {line:?}"));
        if line.trim_start().starts_with("-h, --help") {
            assert_eq!(first, "help");
            continue;
        }
        assert!(line.trim_start().starts_with(&format!("--{first} ")), "{line:?}");
        assert!(flags.insert(first.clone()), "--{first} listed twice");
    }
    flags
}

/// The flags of the `Usage:` synopsis (its first paragraph).
fn synopsis(usage: &str) -> BTreeSet<String> {
    dashed_names(usage.split("\n\n").next().unwrap_or_default())
}

fn contract(flags: &[&str]) -> BTreeSet<String> {
    flags.iter().map(|f| f.to_string()).collect()
}

#[test]
fn help_prints_the_usage_and_exits_zero() {
    for (name, flags) in EXAMPLES {
        let long = help(name, &["--help"]);
        assert_eq!(help(name, &["-h"]), long, "{name}: -h and --help differ");
        // Wherever an argument name is expected, after other arguments (even bad ones) too.
        assert_eq!(help(name, &["--bogus", "1", "--help"]), long, "{name}");
        let first = format!("--{}", flags[0]);
        assert_eq!(help(name, &[&first, "1", "-h"]), long, "{name}");
        assert!(long.contains("-h, --help"), "{name}: the usage lists --help");
    }
}

#[test]
fn a_value_spelled_like_help_is_a_value() {
    // `--mode --help`: "--help" is the value of --mode, refused as a mode, not taken as help.
    let args = ["--rate-cadence", "0.5", "--sensor-cadence", "0.1", "--count", "3", "--mode", "--help"];
    example_bin::assert_refused(&run("simulate", &args), &args, "argument `--mode` must be one of");
}

#[test]
fn the_usage_lists_exactly_the_accepted_flags() {
    for (name, flags) in EXAMPLES {
        let usage = help(name, &["--help"]);
        let expected = contract(flags);
        assert_eq!(listed_options(&usage), expected, "{name}: Options: section");
        assert_eq!(synopsis(&usage), expected, "{name}: Usage: synopsis");
        // Each listed flag is known to the parser: repeated, it is refused as repeated (an
        // unknown name would be refused as unknown first).
        for flag in flags.iter() {
            let f = format!("--{flag}");
            let args = [f.as_str(), "1", f.as_str(), "1"];
            let out = run(name, &args);
            example_bin::assert_refused(&out, &args, "given more than once");
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(stderr.contains(&format!("`{f}`")), "{name}: {stderr}");
        }
        // And a name it does not list is unknown.
        let out = run(name, &["--count-of-stars", "1"]);
        example_bin::assert_refused(&out, &["--count-of-stars", "1"], "unknown argument `--count-of-stars`");
    }
}

/// Runs that read every flag: a flag read but not listed would panic here.
#[test]
fn every_flag_read_is_listed() {
    let ok = |name: &str, args: &[&str]| {
        let out = run(name, args);
        assert!(out.status.success(), "{name} {args:?}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(!out.stdout.is_empty());
    };
    ok(
        "simulate",
        &["--rate-cadence", "0.37", "--sensor-cadence", "1.1", "--mode", "interpolate", "--count", "5"],
    );
    ok("predict", &["--rate-cadence", "0.37", "--mode", "extrapolate"]);
    ok("three_axis", &["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", "0.01"]);
    ok("bring_your_own", &["--mode", "extrapolate", "--exposures", "20"]);
    // `reproduce` reads its three flags before checking them: a refused `--points` has read all.
    let args = ["--points", "3"];
    example_bin::assert_refused(&run("reproduce", &args), &args, "--points");
}
