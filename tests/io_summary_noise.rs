//! `summary.json` with a noisy tracker (issue 16, item 3): the prediction combines the
//! pseudonoise and the configured tracker noise per axis, reports both parts, and matches what
//! the noisy data show — the case, `three_axis --rate-cadence 1.53 --mode extrapolate
//! --star-noise-arcsec 2` (here over 1 h instead of 3 h).

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

#[path = "common/example_bin.rs"]
mod example_bin;

fn summary(name: &str, noise: &str) -> Value {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe.parent().expect("deps dir").join(format!("io_summary_noise-{name}-{}", std::process::id()));
    let bin: PathBuf = example_bin::locate("three_axis");
    let out = Command::new(bin)
        .args(["--rate-cadence", "1.53", "--mode", "extrapolate", "--hours", "1", "--seed", "4"])
        .args(["--star-noise-arcsec", noise, "--export"])
        .arg(&dir)
        .output()
        .expect("run three_axis");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary"))
        .expect("JSON");
    let _ = std::fs::remove_dir_all(&dir);
    v
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn the_prediction_combines_pseudonoise_and_tracker_noise() {
    let noisy = summary("noisy", "2");
    let exact = summary("exact", "0");
    for (t, e) in noisy["trackers"]
        .as_array()
        .expect("trackers")
        .iter()
        .zip(exact["trackers"].as_array().expect("trackers"))
    {
        let p = &t["predicted"];
        assert_eq!(num(&p["noise_arcsec"]), 2.0);
        assert_eq!(num(&e["predicted"]["noise_arcsec"]), 0.0);
        for i in 0..2 {
            let (combined, part) = (num(&p["std_arcsec"][i]), num(&p["pseudonoise_std_arcsec"][i]));
            // The pseudonoise part does not depend on the noise: the exact run's whole prediction.
            assert_eq!(part, num(&e["predicted"]["std_arcsec"][i]));
            assert!((combined - part.hypot(2.0)).abs() <= 1e-12 * combined, "{combined} vs {part} ⊕ 2");
            let realised = &t["realised"][i];
            let (s, n) = (num(&realised["std_arcsec"]), num(&realised["count"]));
            if i == t["perturbed_axis"].as_u64().expect("axis") as usize {
                // The perturbed axis: pseudonoise ≈ 25″ ⊕ 2″. The first-order model is good to
                // about 1e-4 there (docs/formats.md: realised/predicted 0.99994 without noise);
                // the noise's sample covariance with the pseudonoise moves the realised variance
                // by about 2·25·2/√n ≈ 0.75″² at n = 18 000 (0.015″ of std, 6e-4 relative): 2e-3
                // relative holds both, and a prediction without the noise (25″ against a
                // realised ≈ 25.08″, 3e-3 off) fails it.
                assert!(part > 20.0, "{part}");
                assert!((s / combined - 1.0).abs() < 2e-3, "realised {s} vs predicted {combined}");
            } else {
                // The other axis is the noise's (pseudonoise 0.018″): the realised std of n
                // draws spreads by 2/√(2(n − 1)); 4 of those.
                let spread = 2.0 / (2.0 * (n - 1.0)).sqrt();
                assert!(part < 0.05 && (s - combined).abs() < 4.0 * spread, "{s} vs {combined} ± {spread}");
            }
        }
    }
}
