//! Throughput of the estimators on a paper-like data set (2 trackers × 5 stars every 2 s, gyro
//! every 0.37 s, 600 s), each against a baseline: the bare measurement function (two matrix-vector
//! products and two `atan2` per star) over the same observations.
//!
//! - `mekf/run`: star-vector updates per second (one update = the two focal-plane angles of one
//!   star, with propagation, Joseph-form updates and pre/post residuals included).
//! - `bls/solve`: observations processed per Gauss–Newton pass per second. `solve` from the truth
//!   converges in one iteration and then makes one more pass (normal matrix for the covariance and
//!   residuals), so the throughput counts `observations × (iterations + 1)`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::three_axis::{GyroSample3, StarObservation};
use pseudonoise::{Propagation, Time};
use std::hint::black_box;

struct Data {
    attitude: UnitQuaternion<f64>,
    alignments: Vec<UnitQuaternion<f64>>,
    gyro: Vec<GyroSample3<f64>>,
    observations: Vec<StarObservation<f64>>,
}

fn data() -> Data {
    let rate = Vector3::new(2e-5, -1e-5, 3e-5);
    let attitude = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3);
    let at = |t: f64| UnitQuaternion::from_scaled_axis(-rate * t) * attitude;
    let alignments = vec![
        UnitQuaternion::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    ];
    let gyro = (0..1630)
        .map(|k| {
            let t = -1.0 + 0.37 * k as f64;
            GyroSample3 { index: k, time: Time::new(t), rotation: at(t) * at(-1.0).inverse() }
        })
        .collect();
    let offsets = [(0.0, 0.0), (0.03, 0.02), (-0.04, 0.01), (0.02, -0.05), (-0.01, -0.03)];
    let mut observations = Vec::new();
    for k in 0..301 {
        let t = 2.0 * k as f64;
        for (j, a) in alignments.iter().enumerate() {
            for (n, &(x, y)) in offsets.iter().enumerate() {
                let d = Unit::new_normalize(Vector3::new(x, y, 1.0));
                let reference = Unit::new_normalize((a * attitude).inverse() * d.into_inner());
                let measured = Unit::new_normalize(a * (at(t) * reference.into_inner()));
                observations.push(StarObservation {
                    time: Time::new(t),
                    tracker: j,
                    star: n,
                    measured,
                    reference,
                });
            }
        }
    }
    Data { attitude, alignments, gyro, observations }
}

/// The irreducible per-star work: predict the tracker-frame vector and its two angles.
fn baseline(obs: &[StarObservation<f64>], c: &Matrix3<f64>, s: &[Matrix3<f64>]) -> f64 {
    let mut acc = 0.0;
    for o in obs {
        let v = s[o.tracker] * (c * o.reference.into_inner());
        acc += v.x.atan2(v.z) + v.y.atan2(v.z);
    }
    acc
}

fn bench(c: &mut Criterion) {
    let d = data();
    let n = d.observations.len() as u64;
    let p =
        Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).expect("valid data");
    let cm = d.attitude.to_rotation_matrix().into_inner();
    let sm: Vec<Matrix3<f64>> = d.alignments.iter().map(|a| a.to_rotation_matrix().into_inner()).collect();
    let noise = MeasurementNoise::new(1.0).expect("positive noise");

    let mut group = c.benchmark_group("mekf");
    group.throughput(Throughput::Elements(n));
    group.bench_function("baseline_measure", |b| b.iter(|| baseline(black_box(&d.observations), &cm, &sm)));
    let ekf = Mekf::new(noise, ProcessNoise::default());
    group.bench_function("run", |b| {
        b.iter(|| ekf.run(black_box(&p), d.attitude, Vector3::zeros()).expect("runs").states.len())
    });
    group.finish();

    let bls = Bls::new(noise).with_bias(true);
    let passes = bls.solve(&p, d.attitude, Vector3::zeros()).expect("converges").iterations as u64 + 1;
    let mut group = c.benchmark_group("bls");
    group.throughput(Throughput::Elements(n * passes));
    group.bench_function("baseline_measure", |b| {
        b.iter(|| (0..passes).map(|_| baseline(black_box(&d.observations), &cm, &sm)).sum::<f64>())
    });
    group.bench_function("solve", |b| {
        b.iter(|| bls.solve(black_box(&p), d.attitude, Vector3::zeros()).expect("converges").iterations)
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
