//! Throughput of 3-axis star-residual generation in the paper's configuration (15″ at π/3 Hz
//! about body x, gyro cadence 0.57, one tracker of five stars exposing every 2 s for 3 h), against
//! a baseline in the same run: evaluating the true attitude and rotating the five catalog stars
//! into the tracker frame, the floor of any residual generator.
//!
//! `stream/*` takes the single-tone fast path (the paper's case); `general/interpolate` runs the
//! same configuration through the general path (the truth wrapped so that it does not report
//! `AttitudeMotion::single_tone_oscillation`), as any other truth or a noisy gyro would.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation, paper_trackers, star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
use std::hint::black_box;

/// The truth without its single-tone capability: streams over it take the general path.
struct General<'a>(&'a SingleAxisOscillation<f64, Sinusoid<f64>>);

impl AttitudeMotion<f64> for General<'_> {
    fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
        self.0.attitude(t)
    }
}

/// Exposures in 3 h at 2 s.
const EXPOSURES: u64 = 5400;
const STARS: u64 = 5;

fn bench(c: &mut Criterion) {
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

    let mut group = c.benchmark_group("star_residuals_3axis");
    group.throughput(Throughput::Elements(EXPOSURES * STARS));
    group.bench_function("baseline_rotate_stars", |b| {
        b.iter(|| {
            let mut acc = 0.0_f64;
            for j in 0..EXPOSURES {
                let m = motion.attitude(Time::on_grid(0.0, 2.0, j as i64));
                let q = tracker.alignment() * m;
                for r in tracker.catalog() {
                    acc += (q * r.into_inner()).x;
                }
            }
            black_box(acc)
        })
    });
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        group.bench_with_input(BenchmarkId::new("stream", mode.name()), &mode, |b, &mode| {
            b.iter(|| {
                let est = GyroPropagated::exact(&motion, gyro, mode);
                star_residuals(&motion, &tracker, est, Span::first(EXPOSURES))
                    .expect("valid span")
                    .map(|r| r.residual_arcsec.y)
                    .sum::<f64>()
            })
        });
    }
    group.bench_function("general/interpolate", |b| {
        let general = General(&motion);
        b.iter(|| {
            let est = GyroPropagated::exact(&general, gyro, Propagation::Interpolate);
            star_residuals(&general, &tracker, est, Span::first(EXPOSURES))
                .expect("valid span")
                .map(|r| r.residual_arcsec.y)
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
