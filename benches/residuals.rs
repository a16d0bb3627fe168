//! Throughput of 1-D residual generation, against a bare loop of one `f64::sin` per element.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use pseudonoise::{residuals, DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span};
use std::hint::black_box;

const N: u64 = 100_000;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("residuals_1d");
    group.throughput(Throughput::Elements(N));
    group.bench_function("baseline_sin", |b| {
        b.iter(|| {
            let mut acc = 0.0_f64;
            for j in 0..N {
                acc += (black_box(0.731_f64) * j as f64).sin();
            }
            acc
        })
    });
    let v = Sinusoid::unit(0.3_f64).expect("valid tone");
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.37).expect("valid schedule"));
    let sensor = DisplacementSensor::exact(Schedule::new(0.01, 0.0731).expect("valid schedule"));
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        group.bench_with_input(BenchmarkId::new("stream", mode.name()), &mode, |b, &mode| {
            b.iter(|| {
                residuals(&v, &gyro, &sensor, mode, Span::first(N))
                    .expect("valid span")
                    .map(|r| r.pseudonoise)
                    .sum::<f64>()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
