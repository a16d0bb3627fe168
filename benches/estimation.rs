//! Throughput of the estimators on a paper-like data set (2 trackers × 5 stars every 2 s, gyro
//! every 0.37 s, 600 s), each against a baseline: the bare measurement function (two matrix-vector
//! products and two `atan2` per star) over the same observations.
//!
//! - `mekf/run`: star-vector updates per second (one update = the two focal-plane angles of one
//!   star, with propagation, Joseph-form updates and pre/post residuals included).
//! - `mekf/stream`: the same updates through the streaming step API (`StreamingMekf::propagate`
//!   per gyro sample, `update` per exposure time, residuals summed in the callback), the loop a
//!   flight application writes.
//! - `bls/solve`: observations processed per Gauss–Newton pass per second. `solve` from the truth
//!   converges in one iteration and then makes one more pass (normal matrix for the covariance and
//!   residuals), so the throughput counts `observations × (iterations + 1)`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Vector3};
use pseudonoise::Propagation;
use pseudonoise::estimation::{
    Bls, MeasurementNoise, Mekf, Problem, ProcessNoise, StreamingMekf, TrackerFrame,
};
use pseudonoise::three_axis::StarObservation;
use std::hint::black_box;

#[path = "../tests/common/star_data.rs"]
mod star_data;

/// 600 s of the constant-rate data set (301 exposures).
fn data() -> star_data::Data {
    star_data::constant_rate(301)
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
    // The exposures in time order, as (start, end) ranges of one time tag each.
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
    let frames: Vec<_> = d.alignments.iter().map(|a| TrackerFrame::new(*a, noise).expect("unit")).collect();
    let epoch = d.gyro[0].time;
    group.bench_function("stream", |b| {
        b.iter(|| {
            let mut f =
                StreamingMekf::new(&ekf, Propagation::Interpolate, epoch, d.attitude, Vector3::zeros())
                    .expect("valid start");
            let (mut fed, mut acc) = (0, 0.0);
            for &(i, j) in &groups {
                let t = obs[i].time;
                while fed < d.gyro.len() && (fed == 0 || d.gyro[fed - 1].time.since(t) < 0.0) {
                    f.propagate(d.gyro[fed]).expect("increasing");
                    fed += 1;
                }
                f.update(black_box(&obs[i..j]), &frames, |_, r| acc += r.residual_arcsec.x).expect("updates");
            }
            acc
        })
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
