//! Locating (and, if needed, building) an example binary from an integration test.
//!
//! `cargo test` builds the examples next to the test executables (`target/<profile>/examples/`),
//! but `cargo test --test NAME` does not, and a binary left from an earlier build may be stale.
//! So the example is always (re)built with the same cargo, profile and target directory — a
//! no-op when it is up to date. Call [`locate`] once per test binary (cache it in a `OnceLock`).

#![allow(dead_code)] // each test target uses part of it

use std::path::PathBuf;
use std::process::Command;

/// Path of the example binary `name`, built up to date.
pub fn locate(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe.parent().and_then(|d| d.parent()).expect("target/<profile>/deps/<test>");
    let bin = profile_dir.join("examples").join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    {
        let mut cmd = Command::new(env!("CARGO"));
        cmd.args(["build", "--quiet", "--example", name, "--manifest-path"])
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
        if profile_dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        if let Some(target_dir) = profile_dir.parent() {
            cmd.arg("--target-dir").arg(target_dir);
        }
        let status = cmd.status().expect("run cargo to build the example");
        assert!(status.success(), "building the {name} example failed");
    }
    assert!(bin.exists(), "no {name} binary at {}", bin.display());
    bin
}

/// Checks a refused invocation: non-zero exit, exactly one line on stderr mentioning `mentions`,
/// nothing on stdout, no panic.
pub fn assert_refused(out: &std::process::Output, args: &[&str], mentions: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
    assert!(
        stderr.ends_with('\n') && stderr.matches('\n').count() == 1,
        "{args:?}: not one line: {stderr:?}"
    );
    assert!(stderr.contains(mentions), "{args:?}: {stderr:?} does not name {mentions}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
}
