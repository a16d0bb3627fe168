//! Fuzzes the examples' argument parser (`examples/common/args.rs`) over argv-like input.
//!
//! The input bytes are split at NUL bytes into arguments (each read as lossy UTF-8, as a shell
//! cannot pass a NUL inside an argument). Properties checked for every input:
//! - parsing and every accessor return `Ok` or `Err`, never panic;
//! - every error message is one line (the examples print it as their only stderr line);
//! - a float accessor's `Ok(Some(x))` is finite, and positive for the `positive_*` accessors;
//! - `choice` returns only one of the offered choices.

#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../examples/common/args.rs"]
#[allow(dead_code, clippy::all)]
mod args;

/// The union of the examples' argument names (`simulate`, `predict`, `three_axis`, `reproduce`,
/// `bring_your_own`).
const KNOWN: &[&str] = &[
    "rate-cadence",
    "sensor-cadence",
    "rate-phase",
    "sensor-phase",
    "mode",
    "count",
    "hours",
    "star-interval",
    "amplitude-arcsec",
    "frequency-hz",
    "seed",
    "star-noise-arcsec",
    "estimator",
    "export",
    "epoch",
    "out",
    "cycles",
    "points",
    "gyro-delay",
    "sensor-bias",
    "sensor-noise",
    "exposures",
];

fn one_line(message: &str) {
    assert!(!message.contains(['\n', '\r']), "error message spans lines: {message:?}");
}

fuzz_target!(|data: &[u8]| {
    let argv: Vec<String> = data.split(|&b| b == 0).map(|a| String::from_utf8_lossy(a).into_owned()).collect();
    // Also exercise the non-UTF-8 path of `parse_os` with the raw bytes.
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        let raw: Vec<std::ffi::OsString> =
            data.split(|&b| b == 0).map(|a| std::ffi::OsString::from_vec(a.to_vec())).collect();
        if let Err(e) = args::Args::parse_os(raw, KNOWN.to_vec()) {
            one_line(&e);
        }
    }
    let parsed = match args::Args::parse(argv, KNOWN.to_vec()) {
        Ok(a) => a,
        Err(e) => return one_line(&e),
    };
    for name in KNOWN {
        match parsed.f64(name) {
            Ok(Some(x)) => assert!(x.is_finite(), "--{name}: {x}"),
            Ok(None) => {}
            Err(e) => one_line(&e),
        }
        match parsed.positive_f64(name) {
            Ok(Some(x)) => assert!(x.is_finite() && x > 0.0, "--{name}: {x}"),
            Ok(None) => {}
            Err(e) => one_line(&e),
        }
        if let Err(e) = parsed.required_f64(name) {
            one_line(&e);
        }
        if let Err(e) = parsed.required_positive_f64(name) {
            one_line(&e);
        }
        if let Err(e) = parsed.u64(name) {
            one_line(&e);
        }
        let choices = ["interpolate", "extrapolate", "none", "bls", "ekf"];
        match parsed.choice(name, &choices) {
            Ok(Some(c)) => assert!(choices.contains(&c)),
            Ok(None) => {}
            Err(e) => one_line(&e),
        }
    }
});
