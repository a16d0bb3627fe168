//! Cost of one analytic prediction: a cadence's std with its resonance classification, against a
//! single `f64::sin` in the same run; a sweep of 1000 predictions per call and through one
//! `analytic::Batch`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pseudonoise::analytic::{Batch, Verdict, Window, classify, incommensurate_std, predict};
use pseudonoise::{Propagation, Schedule, Sinusoid};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("analytic");
    group.bench_function("baseline_sin", |b| b.iter(|| black_box(0.731_f64).sin()));
    for (name, cadence) in [("series", 0.1_f64), ("closed", 0.57), ("resonant", 1.5)] {
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let id = format!("{name}/{}", mode.name());
            group.bench_with_input(BenchmarkId::new("std_and_classify", &id), &cadence, |b, &cadence| {
                b.iter(|| {
                    let c = black_box(cadence);
                    let r = classify(c, 1.0, Window::Unbounded).expect("valid cadence");
                    let s = incommensurate_std(c, mode).expect("valid cadence");
                    (r.verdict(), s)
                })
            });
        }
    }
    let v = Sinusoid::unit(0.3_f64).expect("valid tone");
    for (name, interval) in [("incommensurate", 0.37_f64), ("half_integer", 0.5)] {
        let gyro = Schedule::new(0.0, interval).expect("valid schedule");
        group.bench_function(BenchmarkId::new("predict", name), |b| {
            b.iter(|| {
                predict(black_box(&v), black_box(&gyro), None, Propagation::Interpolate, Window::Unbounded)
                    .expect("valid input")
                    .std
            })
        });
    }
    // A sweep of 1000 gyro intervals (cadences 0.05 … 5.05, most incommensurate, some near or
    // at resonances): one `predict` call per interval against one `Batch` over all of them, in
    // the same run (the ratio is what to read on a loaded machine).
    let intervals: Vec<f64> =
        (0..1000).map(|k| (0.05 + 5.0 * (k as f64 + 0.5) / 1000.0) * v.period()).collect();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        group.bench_function(BenchmarkId::new("batch/per_call", mode.name()), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &h in black_box(&intervals) {
                    let gyro = Schedule::new(0.0, h).expect("valid schedule");
                    acc += predict(&v, &gyro, None, mode, Window::Unbounded).expect("valid input").std;
                }
                acc
            })
        });
        let batch = Batch::new(&v, 0.0, None, mode).expect("valid set-up");
        let n = intervals.len();
        let (mut std, mut mean, mut verdict) = (vec![0.0; n], vec![0.0; n], vec![Verdict::None; n]);
        group.bench_function(BenchmarkId::new("batch/batch", mode.name()), |b| {
            b.iter(|| {
                batch
                    .predict_into(black_box(&intervals), &mut std, &mut mean, &mut verdict)
                    .expect("valid input");
                std[n / 2]
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
