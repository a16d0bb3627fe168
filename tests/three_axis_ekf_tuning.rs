//! The `three_axis --ekf-*` tuning flags (issue 14, part 2): each flag changes the filter as its
//! usage text documents (checked against the library called directly), bad values are refused,
//! and without the flags the output is what it was before they existed, bit for bit.
//!
//! The binary is built as in `tests/common/example_bin.rs`.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::analytic::Window;
use pseudonoise::estimation::{MeasurementNoise, Mekf, MekfOutput, Problem, ProcessNoise, axis_noise};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, AttitudeMotion, Gyro3, ResidualSummary, SingleAxisOscillation, StarSensor,
    paper_trackers, predict_star_tracker,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Time};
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

/// The stdout of a successful run (one line, nothing on stderr).
fn stdout(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{args:?}: stderr {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("UTF-8 output");
    assert_eq!(text.lines().count(), 1, "{text}");
    text.trim_end().to_string()
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&stdout(args)).expect("valid JSON")
}

/// Outputs of the `three_axis` binary built from `main` at commit 8b40f2d (the parent of this
/// branch, before the `--ekf-*` flags existed), captured by running it with these arguments
/// before any change; the output must stay the same byte for byte.
const BASELINE: [(&str, &str); 6] = [
    (
        "--rate-cadence 0.37 --mode interpolate --hours 0.5 --estimator ekf",
        r#"{"offaxis_ratio":0.0007167573457326806,"perturbed_std_over_amplitude":0.32996730395818613,"trackers":[{"count":4000,"mean_arcsec":[-0.00001917202772250697,-0.008288900567953618],"std_arcsec":[0.0035445141515059414,4.949509559773089]},{"count":4000,"mean_arcsec":[0.008288894125841155,0.000014320729265852037],"std_arcsec":[4.949509558972495,0.003547597334167656]}]}"#,
    ),
    (
        "--rate-cadence 1.53 --mode extrapolate --hours 0.5 --estimator ekf --star-noise-arcsec 2 --seed 3",
        r#"{"offaxis_ratio":0.07652399850661584,"perturbed_std_over_amplitude":1.7563623007635452,"trackers":[{"count":4000,"mean_arcsec":[-0.001173608362473024,-0.1099476257572107],"std_arcsec":[2.0168128419508964,26.355298746922298]},{"count":4000,"mean_arcsec":[0.11503260585210891,-0.004132261340022399],"std_arcsec":[26.335570275984058,2.0138913293616327]}]}"#,
    ),
    (
        "--rate-cadence 0.37 --mode interpolate --hours 0.5",
        r#"{"offaxis_ratio":0.0007171570815106496,"perturbed_std_over_amplitude":0.3096877476668317,"trackers":[{"count":4500,"mean_arcsec":[3.024431847364842e-7,0.000536156370595883],"std_arcsec":[0.003328475130881348,4.645316215004106]},{"count":4500,"mean_arcsec":[-0.0005361563663103222,-8.028443226252462e-10],"std_arcsec":[4.645316215000846,0.003331421419444104]}]}"#,
    ),
    (
        "--rate-cadence 3.3 --mode interpolate --hours 0.5 --estimator bls",
        r#"{"offaxis_ratio":0.0007171600004055454,"perturbed_std_over_amplitude":0.8804582810563105,"trackers":[{"count":4500,"mean_arcsec":[3.374271296201582e-8,5.027062567030468e-10],"std_arcsec":[0.009463199525454099,13.206874215845204]},{"count":4500,"mean_arcsec":[-7.215712729807618e-10,3.5776477984081024e-8],"std_arcsec":[13.206874215844111,0.00947144191799075]}]}"#,
    ),
    (
        "--rate-cadence 0.37 --mode interpolate --estimator ekf",
        r#"{"offaxis_ratio":0.00071677121886282,"perturbed_std_over_amplitude":0.3297544267384668,"trackers":[{"count":26500,"mean_arcsec":[-0.000016351958780049918,0.000975379415732308],"std_arcsec":[0.003542290095456727,4.94631640148887]},{"count":26500,"mean_arcsec":[-0.0009754152802614818,-0.000011584784653558898],"std_arcsec":[4.946316400665133,0.0035453772353859036]}]}"#,
    ),
    (
        "--rate-cadence 1.003 --mode interpolate --estimator ekf --rate-phase 30",
        r#"{"offaxis_ratio":0.0007206329482284851,"perturbed_std_over_amplitude":0.7432282290156829,"trackers":[{"count":26500,"mean_arcsec":[-0.00001088817342174472,-0.01784807505297376],"std_arcsec":[0.008024693523011219,11.148423434290645]},{"count":26500,"mean_arcsec":[0.017848074560166946,0.000010912407230694807],"std_arcsec":[11.148423436179838,0.008033921248913816]}]}"#,
    ),
];

#[test]
fn without_the_flags_the_output_is_unchanged_bit_for_bit() {
    for (args, want) in BASELINE {
        let args: Vec<&str> = args.split(' ').collect();
        assert_eq!(stdout(&args), want, "{args:?}");
    }
}

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// `--hours 0.5`: 900 exposures every 2 s.
const EXPOSURES: i64 = 900;
const HOURS: &str = "0.5";

/// The example's configuration (its module docs: 15″ sin(ωt) about body x, f = π/3 Hz, ideal gyro
/// every c·P from t = 0 with its reference there, `paper_trackers` with an 8° field and 3°
/// spread exposing every 2 s, start 100″ about (1, −2, 2)/3 off the truth at t = 0, zero bias)
/// rebuilt from the library.
struct Library {
    motion: SingleAxisOscillation<f64, Sinusoid<f64>>,
    gyro: Schedule<f64>,
    trackers: [pseudonoise::three_axis::StarTracker<f64, [nalgebra::Unit<Vector3<f64>>; 5]>; 2],
    samples: Vec<pseudonoise::three_axis::GyroSample3<f64>>,
    observations: Vec<pseudonoise::three_axis::StarObservation<f64>>,
}

impl Library {
    fn new(cadence: f64) -> Self {
        let vibration = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
        let base = UnitQuaternion::identity();
        let motion = SingleAxisOscillation::new(base, Vector3::x(), vibration).unwrap();
        let schedule = Schedule::new(0.0, cadence * vibration.period()).unwrap();
        let gyro = Gyro3::ideal(schedule).with_reference(0.0).unwrap();
        let trackers =
            paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * DEG, 3.0 * DEG)
                .unwrap();
        let end = 2.0 * (EXPOSURES - 1) as f64;
        let last = (end / schedule.interval()).ceil() as i64 + 1;
        let samples = (-1..=last).map(|k| gyro.relative_sample(&motion, k)).collect();
        let mut observations = Vec::new();
        for j in 0..EXPOSURES {
            for t in &trackers {
                observations.extend(t.observations(&t.expose(&motion, j)));
            }
        }
        Self { motion, gyro: schedule, trackers, samples, observations }
    }

    fn run(&self, filter: &Mekf<f64>, noise: &[[MeasurementNoise<f64>; 2]]) -> MekfOutput<f64> {
        let alignments: Vec<_> = self.trackers.iter().map(|t| *t.alignment()).collect();
        let problem = Problem::new(&self.samples, &self.observations, &alignments, Propagation::Interpolate)
            .unwrap()
            .with_gyro_epoch(Time::new(0.0))
            .unwrap();
        let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
        let start =
            UnitQuaternion::from_scaled_axis(axis * 100.0 * ARCSEC) * self.motion.attitude(Time::new(0.0));
        filter.run_with_axis_noise(&problem, noise, start, Vector3::zeros()).unwrap()
    }
}

fn pair(v: &Value) -> [f64; 2] {
    let a = v.as_array().expect("a two-element array");
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap()]
}

/// The JSON's per-tracker statistics equal the library's pre-update statistics to rounding
/// (the same data in the same order give the same arithmetic; relative 1e-9 allowed, as in
/// `tests/three_axis_cli.rs`).
fn assert_matches(out: &Value, lib: &[ResidualSummary<f64>]) {
    for (j, (t, s)) in out["trackers"].as_array().unwrap().iter().zip(lib).enumerate() {
        let std = pair(&t["std_arcsec"]);
        assert_eq!(t["count"].as_u64().unwrap(), s.focal_plane[0].count(), "tracker {j} count");
        for (i, (got, axis)) in std.iter().zip(&s.focal_plane).enumerate() {
            let want = axis.std().unwrap();
            assert!((got - want).abs() <= 1e-9 * want, "tracker {j} axis {i}: {got} vs {want}");
        }
    }
}

/// `auto`: the σ per tracker axis is √(σ_sensor² + σ_pseudonoise²) from the library's 3-axis
/// prediction (`predict_star_tracker` over the 0.5 h span, then `axis_noise` with the default 1″
/// sensor), the filter is `run_with_axis_noise` with those σ, and the JSON reports them under
/// `ekf_tuning`. Independently of the library's prediction code, the perturbed axis's σ is
/// √(1 + (0.30962 · 15)²) = 4.751″: the 1-D closed form at c = 0.37 (docs/theory.md) times the
/// amplitude, rms gain 1 on that axis (to 1e-3 for the off-boresight stars); 1 % allowed for the
/// finite span.
#[test]
fn auto_sigma_is_the_prediction_per_tracker_axis() {
    let args = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", HOURS, "--estimator", "ekf"];
    let out = json(&[&args[..], &["--ekf-sigma-arcsec", "auto"]].concat());
    let lib = Library::new(0.37);
    let noise: Vec<[MeasurementNoise<f64>; 2]> = lib
        .trackers
        .iter()
        .map(|t| {
            let p = predict_star_tracker(
                &lib.motion,
                &lib.gyro,
                Propagation::Interpolate,
                Window::Duration(1800.0),
                t,
            )
            .unwrap();
            axis_noise(MeasurementNoise::default(), &p).unwrap()
        })
        .collect();
    let printed = out["ekf_tuning"]["sigma_arcsec"].as_array().expect("ekf_tuning.sigma_arcsec");
    for (j, (p, n)) in printed.iter().zip(&noise).enumerate() {
        let p = pair(p);
        for i in 0..2 {
            assert!((p[i] - n[i].sigma_arcsec()).abs() <= 1e-12 * p[i], "tracker {j}: {p:?}");
        }
        // Tracker 0 sees the roll on its y angle, tracker 1 on its x angle.
        let (on, off) = if j == 0 { (p[1], p[0]) } else { (p[0], p[1]) };
        let closed = (1.0 + (0.30962_f64 * 15.0).powi(2)).sqrt();
        assert!((on / closed - 1.0).abs() < 0.01, "tracker {j}: σ {on} vs {closed}");
        assert!((off - 1.0).abs() < 1e-3, "tracker {j}: off-axis σ {off}");
    }
    assert_matches(&out, &lib.run(&Mekf::default(), &noise).pre_update_statistics);
    // And it is not the default run.
    let default = json(&args);
    assert_ne!(out["perturbed_std_over_amplitude"], default["perturbed_std_over_amplitude"]);
    assert!(default.get("ekf_tuning").is_none());
}

/// Every other flag, set to the issue's tuning with a 100 s window: the JSON equals the library's
/// `Mekf::new(σ = 15″, ProcessNoise(√10·10⁻⁷, √10·10⁻¹⁰)).with_initial_sigmas(30″ in rad, 10⁻⁷)
/// .with_convergence_window(100)`, echoes the values, and counts the residuals from t = 100 s
/// (exposures 50 … 899: 850 × 5 per tracker).
#[test]
fn each_flag_sets_its_part_of_the_tuning() {
    let (arw, rrw) = (10f64.sqrt() * 1e-7, 10f64.sqrt() * 1e-10);
    let (arw_s, rrw_s) = (arw.to_string(), rrw.to_string());
    let args = [
        "--rate-cadence",
        "0.37",
        "--mode",
        "interpolate",
        "--hours",
        HOURS,
        "--estimator",
        "ekf",
        "--ekf-sigma-arcsec",
        "15",
        "--ekf-arw",
        &arw_s,
        "--ekf-rrw",
        &rrw_s,
        "--ekf-initial-sigma-arcsec",
        "30",
        "--ekf-initial-bias-sigma",
        "1e-7",
        "--ekf-window-s",
        "100",
    ];
    let out = json(&args);
    let filter = Mekf::new(MeasurementNoise::new(15.0).unwrap(), ProcessNoise::new(arw, rrw).unwrap())
        .with_initial_sigmas(30.0 / ARCSEC_PER_RAD, 1e-7)
        .unwrap()
        .with_convergence_window(100.0)
        .unwrap();
    let lib = Library::new(0.37);
    let fifteen = MeasurementNoise::new(15.0).unwrap();
    assert_matches(&out, &lib.run(&filter, &[[fifteen; 2]; 2]).pre_update_statistics);
    for t in out["trackers"].as_array().unwrap() {
        assert_eq!(t["count"], 5 * 850);
    }
    let t = &out["ekf_tuning"];
    assert_eq!((t["arw"].as_f64(), t["rrw"].as_f64()), (Some(arw), Some(rrw)));
    assert!((t["initial_sigma_arcsec"].as_f64().unwrap() - 30.0).abs() < 1e-12);
    assert_eq!((t["initial_bias_sigma"].as_f64(), t["window_s"].as_f64()), (Some(1e-7), Some(100.0)));
    assert_eq!(t["sigma_arcsec"], serde_json::json!([[15.0, 15.0], [15.0, 15.0]]));
}

/// `--ekf-window-s` alone moves only the start of the statistics: 0 s keeps all 900 exposures,
/// the default 200 s drops the first 100, and 1798 s keeps the last exposure only.
#[test]
fn the_window_sets_the_count() {
    let args = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", HOURS, "--estimator", "ekf"];
    for (w, exposures) in [("0", 900), ("200", 800), ("1798", 1)] {
        let out = json(&[&args[..], &["--ekf-window-s", w]].concat());
        for t in out["trackers"].as_array().unwrap() {
            assert_eq!(t["count"], 5 * exposures, "--ekf-window-s {w}");
        }
    }
}

/// A larger measurement σ makes the filter correct less. At the library level: the RMS of the
/// post-update correction of the star residuals (pre − post, perturbed axes) falls with σ. On the
/// command line: the pre-update residual std falls towards the gyro-only value (the 1-D closed
/// form 0.30962 A at c = 0.37; `--estimator none` gives 0.30969 here), because a filter that
/// corrects less follows less of the pseudonoise into its attitude.
#[test]
fn a_larger_sigma_corrects_less() {
    let lib = Library::new(0.37);
    let correction = |sigma: f64| -> f64 {
        let n = MeasurementNoise::new(sigma).unwrap();
        let out = lib.run(&Mekf::new(n, ProcessNoise::default()), &[[n; 2]; 2]);
        let d: Vec<f64> = out
            .pre_update
            .iter()
            .zip(&out.post_update)
            .filter(|(a, _)| a.observation.time.value() >= 200.0)
            .map(|(a, b)| {
                let axis = if a.observation.tracker == 0 { 1 } else { 0 };
                a.residual_arcsec[axis] - b.residual_arcsec[axis]
            })
            .collect();
        (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt()
    };
    let c = [1.0, 5.0, 15.0].map(correction);
    assert!(c[0] > 2.0 * c[1] && c[1] > 2.0 * c[2], "correction RMS {c:?} arcsec");

    let args = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", HOURS, "--estimator", "ekf"];
    let r = |sigma: &str| {
        json(&[&args[..], &["--ekf-sigma-arcsec", sigma]].concat())["perturbed_std_over_amplitude"]
            .as_f64()
            .unwrap()
    };
    let r = ["1", "5", "15"].map(r);
    let closed = 0.30962;
    assert!(r[0] > r[1] && r[1] > r[2] && r[2] > closed, "{r:?}");
    assert!(r[0] / closed - 1.0 > 0.05 && r[2] / closed - 1.0 < 0.02, "{r:?}");
    // σ = 1″ given explicitly is the default, bit for bit, except for the echoed tuning.
    let default = json(&args);
    assert_eq!(r[0], default["perturbed_std_over_amplitude"].as_f64().unwrap());
}

#[test]
fn bad_values_are_refused() {
    let b = ["--rate-cadence", "0.37", "--mode", "interpolate", "--hours", HOURS, "--estimator", "ekf"];
    let cases: &[(&[&str], &str)] = &[
        (&["--ekf-sigma-arcsec", "Auto"], "--ekf-sigma-arcsec"),
        (&["--ekf-sigma-arcsec", "auto "], "--ekf-sigma-arcsec"),
        (&["--ekf-sigma-arcsec", "0"], "--ekf-sigma-arcsec"),
        (&["--ekf-sigma-arcsec", "-1"], "--ekf-sigma-arcsec"),
        (&["--ekf-sigma-arcsec", "nan"], "--ekf-sigma-arcsec"),
        (&["--ekf-sigma-arcsec", ""], "--ekf-sigma-arcsec"),
        (&["--ekf-arw", "-1e-7"], "--ekf-arw"),
        (&["--ekf-arw", "NaN"], "--ekf-arw"),
        (&["--ekf-rrw", "inf"], "--ekf-rrw"),
        (&["--ekf-rrw", "-0.1"], "--ekf-rrw"),
        (&["--ekf-initial-sigma-arcsec", "0"], "--ekf-initial-sigma-arcsec"),
        (&["--ekf-initial-sigma-arcsec", "-30"], "--ekf-initial-sigma-arcsec"),
        (&["--ekf-initial-bias-sigma", "0"], "--ekf-initial-bias-sigma"),
        (&["--ekf-initial-bias-sigma", "x"], "--ekf-initial-bias-sigma"),
        (&["--ekf-window-s", "-1"], "--ekf-window-s"),
        (&["--ekf-window-s", "nan"], "--ekf-window-s"),
        // Beyond the span: no residual left.
        (&["--ekf-window-s", "1800"], "1800 s convergence window"),
        // A filter that cannot be run: the initial variance swamps the measurement variance.
        (&["--ekf-initial-sigma-arcsec", "1e300"], "ekf"),
    ];
    for (extra, mentions) in cases {
        let args = [&b[..], extra].concat();
        example_bin::assert_refused(&run(&args), &args, mentions);
    }
    // Meaningful only with the EKF: refused with another estimator or none.
    for estimator in [&[][..], &["--estimator", "none"], &["--estimator", "bls"]] {
        for flag in [
            "--ekf-sigma-arcsec",
            "--ekf-arw",
            "--ekf-rrw",
            "--ekf-initial-sigma-arcsec",
            "--ekf-initial-bias-sigma",
            "--ekf-window-s",
        ] {
            let args = [&b[..6], estimator, &[flag, "1"]].concat();
            example_bin::assert_refused(
                &run(&args),
                &args,
                &format!("argument `{flag}` needs `--estimator ekf`"),
            );
        }
    }
}
