//! Locating (and, if needed, building) an example binary from an integration test.
//!
//! `cargo test` builds the examples next to the test executables (`target/<profile>/examples/`);
//! when only one test target was built (`cargo test --test NAME`), the example is built first
//! with the same cargo, profile and target directory.

use std::path::PathBuf;
use std::process::Command;

/// Path of the example binary `name`, building it if it is missing.
pub fn locate(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe.parent().and_then(|d| d.parent()).expect("target/<profile>/deps/<test>");
    let bin = profile_dir.join("examples").join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    if !bin.exists() {
        let mut cmd = Command::new(env!("CARGO"));
        cmd.args(["build", "--example", name, "--manifest-path"])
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
