//! Throughput of 1-D residual generation, against a bare loop of one `f64::sin` per element.
//!
//! `stream/*` sums the pseudonoise (the incremental single-tone path); `summary/*` streams it
//! into [`Summary`](pseudonoise::Summary) statistics, the usual consumer; `direct/*` is the same
//! stream forced onto the direct path (a sensor type that does not promise exact measurements),
//! the cost for general vibrations and sensors. `summary_of/*` times the statistics alone on a
//! precomputed slice: `push` (Welford, one call per value) against `block` ([`Summary::of`]'s
//! block path, which `Residuals::summary` uses).
//!
//! `parallel/*` is one long run of `N_LONG` residuals into `Summary`: `one_pass` by
//! `Residuals::summary` on one core, `chunks` by `Residuals::summary_by_chunks` (chunks of
//! `CHUNK`), which runs on rayon's global pool (both cores) when the bench is built with
//! `--features rayon` and sequentially otherwise: `cargo bench --features rayon --bench residuals
//! -- parallel`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pseudonoise::attitude::Motion;
use pseudonoise::{
    AttitudeSensor, DisplacementSensor, Gyro, Measurement, Propagation, Sampled, Schedule, Sinusoid, Span,
    Summary, residuals,
};
use std::hint::black_box;

const N: u64 = 100_000;
/// Residuals of the long run of `parallel/*`, and its chunk length.
const N_LONG: u64 = 4_000_000;
const CHUNK: u64 = 1 << 16;

/// The exact sensor without its exactness promise: forces the direct path.
struct Direct(DisplacementSensor<f64>);

impl Sampled<f64> for Direct {
    fn schedule(&self) -> &Schedule<f64> {
        self.0.schedule()
    }
}

impl AttitudeSensor<f64> for Direct {
    fn measure<M: Motion<f64, f64> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64> {
        self.0.measure(truth, j)
    }
}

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
        group.bench_with_input(BenchmarkId::new("summary", mode.name()), &mode, |b, &mode| {
            b.iter(|| residuals(&v, &gyro, &sensor, mode, Span::first(N)).expect("valid span").summary())
        });
        let direct = Direct(sensor);
        group.bench_with_input(BenchmarkId::new("direct", mode.name()), &mode, |b, &mode| {
            b.iter(|| {
                residuals(&v, &gyro, &direct, mode, Span::first(N))
                    .expect("valid span")
                    .map(|r| r.pseudonoise)
                    .sum::<f64>()
            })
        });
    }
    // The higher-order schemes (Figure 5's per-scheme curves), named with underscores.
    for (name, mode) in [
        ("cubic_interpolate", Propagation::CubicInterpolate),
        ("quadratic_extrapolate", Propagation::QuadraticExtrapolate),
    ] {
        group.bench_with_input(BenchmarkId::new("stream", name), &mode, |b, &mode| {
            b.iter(|| {
                residuals(&v, &gyro, &sensor, mode, Span::first(N))
                    .expect("valid span")
                    .map(|r| r.pseudonoise)
                    .sum::<f64>()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("residuals_1d/parallel");
    group.throughput(Throughput::Elements(N_LONG));
    group.sample_size(20);
    let mode = Propagation::Extrapolate;
    group.bench_function("one_pass", |b| {
        b.iter(|| residuals(&v, &gyro, &sensor, mode, Span::first(N_LONG)).expect("valid span").summary())
    });
    let chunks = if cfg!(feature = "rayon") { "chunks" } else { "chunks_sequential" };
    group.bench_function(chunks, |b| {
        b.iter(|| {
            residuals(&v, &gyro, &sensor, mode, Span::first(N_LONG))
                .expect("valid span")
                .summary_by_chunks(CHUNK)
        })
    });
    group.finish();

    let values: Vec<f64> = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(N))
        .expect("valid span")
        .map(|r| r.pseudonoise)
        .collect();
    let mut group = c.benchmark_group("summary_of");
    group.throughput(Throughput::Elements(N));
    group.bench_function("push", |b| {
        b.iter(|| {
            let mut s = Summary::new();
            for &x in black_box(&values) {
                s.push(x);
            }
            s
        })
    });
    group.bench_function("block", |b| b.iter(|| Summary::of(black_box(&values).iter().copied())));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
