//! The hot paths of the crate as a plain program, for counting instructions with callgrind
//! (`benches/instructions.sh`): `instructions PATH REPEATS` sets up the path's data, then runs
//! its work `REPEATS` times and prints the result (so nothing is optimised away).
//!
//! The script runs each path at two repeat counts under `valgrind --tool=callgrind` and divides
//! the difference of the two totals by the difference of the work done: set-up, start-up and the
//! program's own printing cancel, so the figure is the cost of one unit of the hot path (one
//! residual, one star, one observation per Gauss–Newton pass, one star-vector update, one
//! prediction). The configurations are those of the criterion benches of the same name.
//!
//! Without arguments (as `cargo bench` runs it) it lists the paths and exits.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::analytic::{Batch, Window, predict};
use pseudonoise::estimation::{
    Bls, MeasurementNoise, Mekf, Problem, ProcessNoise, StreamingMekf, TrackerFrame,
};
use pseudonoise::three_axis::{
    AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation, paper_trackers, star_residuals,
};
use pseudonoise::{
    DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Summary, Time, residuals,
};
use std::hint::black_box;

// The file allows its own dead code (each target uses part of it).
#[path = "../tests/common/star_data.rs"]
mod star_data;

/// 1-D residuals per repeat (`benches/residuals.rs` uses the same configuration).
const N_1D: u64 = 100_000;
/// Residuals of the long run per repeat and its chunk length (`residuals_1d/parallel/*` of
/// `benches/residuals.rs`). This program is built without the `rayon` feature, so `chunks`
/// runs its chunks one after the other: its count is the work the two cores share.
const N_LONG: u64 = 4_000_000;
const CHUNK: u64 = 1 << 16;
/// 3-axis exposures per repeat (one tracker of five stars every 2 s; `benches/three_axis.rs`).
const EXPOSURES: u64 = 5400;
/// Predictions per repeat.
const PREDICTIONS: u64 = 10_000;

/// The hot paths, with the unit their count is divided by.
const PATHS: [(&str, &str); 17] = [
    ("1d/stream/interpolate", "residual"),
    ("1d/stream/extrapolate", "residual"),
    ("1d/stream/cubic_interpolate", "residual"),
    ("1d/stream/quadratic_extrapolate", "residual"),
    ("1d/summary/interpolate", "residual"),
    ("1d/summary/extrapolate", "residual"),
    ("summary_of/block", "value"),
    ("1d/long/one_pass", "residual"),
    ("1d/long/chunks", "residual"),
    ("3axis/stream/interpolate", "star"),
    ("3axis/stream/extrapolate", "star"),
    ("3axis/general/interpolate", "star"),
    ("bls/solve", "observation per pass"),
    ("mekf/stream", "star-vector update"),
    ("mekf/run", "star-vector update"),
    ("analytic/predict", "prediction"),
    ("analytic/batch", "prediction"),
];

/// The truth without its single-tone capability (the general 3-axis path).
struct General<'a>(&'a SingleAxisOscillation<f64, Sinusoid<f64>>);

impl AttitudeMotion<f64> for General<'_> {
    fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
        self.0.attitude(t)
    }
}

/// The 1-D configuration of `benches/residuals.rs`: a unit tone of 0.3 Hz, an ideal gyro every
/// 0.37 s, an exact sensor every 0.0731 s.
fn one_d_config() -> (Sinusoid<f64>, Gyro<f64>, DisplacementSensor<f64>) {
    let v = Sinusoid::unit(0.3_f64).expect("valid tone");
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.37).expect("valid schedule"));
    let sensor = DisplacementSensor::exact(Schedule::new(0.01, 0.0731).expect("valid schedule"));
    (v, gyro, sensor)
}

fn one_d(mode: Propagation, summary: bool, repeats: u64) -> (u64, f64) {
    let (v, gyro, sensor) = one_d_config();
    let mut acc = 0.0;
    for _ in 0..repeats {
        let r = residuals(black_box(&v), &gyro, &sensor, mode, Span::first(N_1D)).expect("valid span");
        acc += if summary { r.summary().std().unwrap_or(0.0) } else { r.map(|r| r.pseudonoise).sum::<f64>() };
    }
    (N_1D * repeats, acc)
}

fn long_run(chunks: bool, repeats: u64) -> (u64, f64) {
    let (v, gyro, sensor) = one_d_config();
    let mut acc = 0.0;
    for _ in 0..repeats {
        let r = residuals(black_box(&v), &gyro, &sensor, Propagation::Extrapolate, Span::first(N_LONG))
            .expect("valid span");
        let s = if chunks { r.summary_by_chunks(CHUNK) } else { r.summary() };
        acc += s.std().unwrap_or(0.0);
    }
    (N_LONG * repeats, acc)
}

fn summary_of(repeats: u64) -> (u64, f64) {
    let (v, gyro, sensor) = one_d_config();
    let values: Vec<f64> = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(N_1D))
        .expect("valid span")
        .map(|r| r.pseudonoise)
        .collect();
    let mut acc = 0.0;
    for _ in 0..repeats {
        acc += Summary::of(black_box(&values).iter().copied()).std().unwrap_or(0.0);
    }
    (N_1D * repeats, acc)
}

fn three_axis(mode: Propagation, general: bool, repeats: u64) -> (u64, f64) {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let deg = std::f64::consts::PI / 180.0;
    let base = UnitQuaternion::identity();
    let v = Sinusoid::new(15.0 * arcsec, std::f64::consts::PI / 3.0, 0.0).expect("valid tone");
    let motion = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid motion");
    let stars = Schedule::new(0.0, 2.0).expect("valid schedule");
    let [tracker, _] =
        paper_trackers(&base, &Vector3::x(), stars, 8.0 * deg, 3.0 * deg).expect("valid layout");
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.57 * v.period()).expect("valid schedule"))
        .with_reference(0.0)
        .expect("valid gyro");
    let stars_per_exposure = tracker.catalog().len() as u64;
    let mut acc = 0.0;
    for _ in 0..repeats {
        acc += if general {
            let g = General(&motion);
            let est = GyroPropagated::exact(&g, gyro, mode);
            star_residuals(&g, &tracker, est, Span::first(EXPOSURES))
                .expect("valid span")
                .map(|r| r.residual_arcsec.y)
                .sum::<f64>()
        } else {
            let est = GyroPropagated::exact(&motion, gyro, mode);
            star_residuals(black_box(&motion), &tracker, est, Span::first(EXPOSURES))
                .expect("valid span")
                .map(|r| r.residual_arcsec.y)
                .sum::<f64>()
        };
    }
    (EXPOSURES * stars_per_exposure * repeats, acc)
}

fn estimation(path: &str, repeats: u64) -> (u64, f64) {
    let d = star_data::constant_rate(301);
    let n = d.observations.len() as u64;
    let p =
        Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).expect("valid data");
    let noise = MeasurementNoise::new(1.0).expect("positive noise");
    let ekf = Mekf::new(noise, ProcessNoise::default());
    let mut acc = 0.0;
    let mut units = 0;
    match path {
        "bls/solve" => {
            let bls = Bls::new(noise).with_bias(true);
            for _ in 0..repeats {
                let s = bls.solve(black_box(&p), d.attitude, Vector3::zeros()).expect("converges");
                units += n * (s.iterations as u64 + 1);
                acc += s.attitude.angle();
            }
        }
        "mekf/run" => {
            for _ in 0..repeats {
                let out = ekf.run(black_box(&p), d.attitude, Vector3::zeros()).expect("runs");
                units += n;
                acc += out.states.len() as f64;
            }
        }
        _ => {
            let mut obs = d.observations.clone();
            obs.sort_by(|a, b| a.time.since(b.time).total_cmp(&0.0));
            let mut groups = Vec::new();
            let mut i = 0;
            while i < obs.len() {
                let mut j = i + 1;
                while j < obs.len() && obs[j].time.since(obs[i].time) == 0.0 {
                    j += 1;
                }
                groups.push((i, j));
                i = j;
            }
            let frames: Vec<_> =
                d.alignments.iter().map(|a| TrackerFrame::new(*a, noise).expect("unit")).collect();
            let epoch = d.gyro[0].time;
            for _ in 0..repeats {
                let mut f =
                    StreamingMekf::new(&ekf, Propagation::Interpolate, epoch, d.attitude, Vector3::zeros())
                        .expect("valid start");
                let mut fed = 0;
                for &(i, j) in &groups {
                    let t = obs[i].time;
                    while fed < d.gyro.len() && (fed == 0 || d.gyro[fed - 1].time.since(t) < 0.0) {
                        f.propagate(d.gyro[fed]).expect("increasing");
                        fed += 1;
                    }
                    f.update(black_box(&obs[i..j]), &frames, |_, r| acc += r.residual_arcsec.x)
                        .expect("updates");
                }
                units += n;
            }
        }
    }
    (units, acc)
}

fn analytic(repeats: u64) -> (u64, f64) {
    let v = Sinusoid::unit(0.3_f64).expect("valid tone");
    let mut acc = 0.0;
    for _ in 0..repeats {
        for k in 0..PREDICTIONS {
            // Intervals spread over [0.05, 5.05) periods, most of them incommensurate.
            let interval = (0.05 + 5.0 * (k as f64 + 0.5) / PREDICTIONS as f64) * v.period();
            let gyro = Schedule::new(0.0, black_box(interval)).expect("valid schedule");
            acc += predict(&v, &gyro, None, Propagation::Interpolate, Window::Unbounded)
                .expect("valid input")
                .std;
        }
    }
    (PREDICTIONS * repeats, acc)
}

/// The intervals of `analytic` through one `analytic::Batch` (the same predictions, bit for bit).
fn analytic_batch(repeats: u64) -> (u64, f64) {
    let v = Sinusoid::unit(0.3_f64).expect("valid tone");
    let intervals: Vec<f64> =
        (0..PREDICTIONS).map(|k| (0.05 + 5.0 * (k as f64 + 0.5) / PREDICTIONS as f64) * v.period()).collect();
    let batch = Batch::new(&v, 0.0, None, Propagation::Interpolate).expect("valid set-up");
    let mut acc = 0.0;
    for _ in 0..repeats {
        batch.predict_each(black_box(&intervals), |_, p| acc += p.std).expect("valid input");
    }
    (PREDICTIONS * repeats, acc)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let [path, repeats] = args.as_slice() else {
        // `cargo bench` runs every bench binary with `--bench`: list the paths and stop.
        for (name, unit) in PATHS {
            println!("{name}\t{unit}");
        }
        return;
    };
    let Ok(repeats) = repeats.parse::<u64>() else {
        eprintln!("REPEATS must be a whole number, got {repeats:?}");
        std::process::exit(2);
    };
    let (units, acc) = match path.as_str() {
        "1d/stream/interpolate" => one_d(Propagation::Interpolate, false, repeats),
        "1d/stream/extrapolate" => one_d(Propagation::Extrapolate, false, repeats),
        "1d/stream/cubic_interpolate" => one_d(Propagation::CubicInterpolate, false, repeats),
        "1d/stream/quadratic_extrapolate" => one_d(Propagation::QuadraticExtrapolate, false, repeats),
        "1d/summary/interpolate" => one_d(Propagation::Interpolate, true, repeats),
        "1d/summary/extrapolate" => one_d(Propagation::Extrapolate, true, repeats),
        "summary_of/block" => summary_of(repeats),
        "1d/long/one_pass" => long_run(false, repeats),
        "1d/long/chunks" => long_run(true, repeats),
        "3axis/stream/interpolate" => three_axis(Propagation::Interpolate, false, repeats),
        "3axis/stream/extrapolate" => three_axis(Propagation::Extrapolate, false, repeats),
        "3axis/general/interpolate" => three_axis(Propagation::Interpolate, true, repeats),
        "bls/solve" | "mekf/run" | "mekf/stream" => estimation(path, repeats),
        "analytic/predict" => analytic(repeats),
        "analytic/batch" => analytic_batch(repeats),
        other => {
            eprintln!("unknown path {other:?}; run without arguments for the list");
            std::process::exit(2);
        }
    };
    println!("{path}\tunits {units}\tresult {acc:e}");
}
