//! Cost of a streaming-MEKF step through the C interface against the Rust step API, in the same
//! run, on the paper's data (15″ at π/3 Hz, two trackers × five stars every 2 s, an exact gyro
//! at cadence 0.37, 600 s: 301 exposures, 3010 star vectors, 1 705 gyro samples).
//!
//! Each iteration creates a filter, feeds every gyro sample and every exposure in time order
//! (interpolation: an exposure once the first gyro sample at or after it is in) and drops the
//! filter; the throughput counts star vectors (one = the two focal-plane angles of one star),
//! so 10⁹ / throughput is the cost per star-vector update, propagation and pre/post residuals
//! included.
//!
//! - `rust_step`: `StreamingMekf::propagate` / `update` (residuals into a callback that copies
//!   them into an array, as the C wrapper does);
//! - `c_interface`: `pn_mekf_create` / `pn_mekf_propagate` / `pn_mekf_update` / `pn_mekf_destroy`
//!   with the data already in the C structs (the caller's side of the conversion is not timed,
//!   the interface's is).
//!
//! `cargo bench -p pseudonoise-ffi --bench mekf_step -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pseudonoise::estimation::{Mekf, SimulatedData, StreamingMekf, TrackerFrame, Update};
use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, Gyro3, GyroSample3, SingleAxisOscillation, StarObservation, paper_trackers,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
use pseudonoise_ffi::*;
use std::hint::black_box;

struct Data {
    gyro: Vec<GyroSample3<f64>>,
    /// Exposures: the observations of one time each.
    exposures: Vec<Vec<StarObservation<f64>>>,
    alignments: Vec<UnitQuaternion<f64>>,
    epoch: f64,
}

fn data() -> Data {
    let v = Sinusoid::new(15.0 / ARCSEC_PER_RAD, std::f64::consts::PI / 3.0, 0.0).expect("tone");
    let base = UnitQuaternion::identity();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), v).expect("motion");
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * v.period()).expect("schedule"));
    let deg = std::f64::consts::PI / 180.0;
    let trackers = paper_trackers(
        &base,
        &Vector3::x(),
        Schedule::new(0.0, 2.0).expect("schedule"),
        8.0 * deg,
        3.0 * deg,
    )
    .expect("trackers");
    let sim = SimulatedData::from_gyro3(&motion, &gyro, &trackers, Span::first(301)).expect("data");
    let round = |t: Time<f64>| Time::new(t.value());
    let mut exposures: Vec<Vec<StarObservation<f64>>> = Vec::new();
    for o in sim.observations() {
        let o = StarObservation { time: round(o.time), ..*o };
        match exposures.last_mut() {
            Some(e) if e[0].time == o.time => e.push(o),
            _ => exposures.push(vec![o]),
        }
    }
    Data {
        gyro: sim.gyro().iter().map(|g| GyroSample3 { time: round(g.time), ..*g }).collect(),
        exposures,
        alignments: sim.alignments().to_vec(),
        epoch: sim.gyro_epoch().value(),
    }
}

fn q(q: &UnitQuaternion<f64>) -> PnQuaternion {
    PnQuaternion { w: q.w, x: q.i, y: q.j, z: q.k }
}

/// Indices into `gyro` to feed before each exposure (interpolation).
fn schedule(d: &Data) -> Vec<usize> {
    let mut next = 0;
    d.exposures
        .iter()
        .map(|e| {
            while next == 0 || d.gyro[next - 1].time.value() < e[0].time.value() {
                next += 1;
            }
            next
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let d = data();
    let feed = schedule(&d);
    let stars: usize = d.exposures.iter().map(Vec::len).sum();
    let tuning = Mekf::<f64>::default();
    let frames: Vec<_> =
        d.alignments.iter().map(|a| TrackerFrame::new(*a, tuning.noise()).expect("frame")).collect();
    // The truth at t = 0 is the identity: start there (the cost does not depend on the start).
    let initial = UnitQuaternion::identity();

    // The C side's data, converted once outside the timing.
    let c_gyro: Vec<_> = d
        .gyro
        .iter()
        .map(|g| PnGyroSample { index: g.index, time_s: g.time.value(), rotation: q(&g.rotation) })
        .collect();
    let c_exposures: Vec<Vec<_>> = d
        .exposures
        .iter()
        .map(|e| {
            e.iter()
                .map(|o| PnStarObservation {
                    time_s: o.time.value(),
                    tracker: o.tracker as u32,
                    star: o.star as u32,
                    measured: o.measured.into_inner().into(),
                    reference: o.reference.into_inner().into(),
                })
                .collect()
        })
        .collect();
    let c_frames: Vec<_> =
        d.alignments.iter().map(|a| PnTrackerFrame { alignment: q(a), sigma_arcsec: [1.0, 1.0] }).collect();
    let mut c_tuning = std::mem::MaybeUninit::uninit();
    // SAFETY: a valid pointer.
    assert_eq!(unsafe { pn_mekf_default_tuning(c_tuning.as_mut_ptr()) }, PN_OK);
    // SAFETY: PN_OK means it was written.
    let c_tuning = unsafe { c_tuning.assume_init() };
    let c_start =
        PnMekfStart { attitude: q(&initial), bias: [0.0; 3], use_covariance: 0, covariance: [0.0; 36] };

    let mut group = c.benchmark_group("mekf_step");
    group.throughput(Throughput::Elements(stars as u64));
    group.bench_function("rust_step", |b| {
        b.iter(|| {
            let mut f = StreamingMekf::new(
                &tuning,
                Propagation::Interpolate,
                Time::new(d.epoch),
                initial,
                Vector3::zeros(),
            )
            .expect("filter");
            let mut out = [[0.0; 2]; 32];
            let mut fed = 0;
            for (e, &upto) in d.exposures.iter().zip(&feed) {
                while fed < upto {
                    f.propagate(d.gyro[fed]).expect("propagates");
                    fed += 1;
                }
                let mut n = [0usize; 2];
                f.update(e, &frames, |phase, r| {
                    let i = if phase == Update::Before { 0 } else { 1 };
                    out[16 * i + n[i]] = [r.residual_arcsec.x, r.residual_arcsec.y];
                    n[i] += 1;
                })
                .expect("updates");
            }
            black_box(out)
        })
    });
    group.bench_function("c_interface", |b| {
        b.iter(|| {
            let mut filter = std::ptr::null_mut();
            let (mut pre, mut post) = (
                [PnStarResidual { residual_arcsec: [0.0; 2], predicted: [0.0; 3] }; 16],
                [PnStarResidual { residual_arcsec: [0.0; 2], predicted: [0.0; 3] }; 16],
            );
            // SAFETY: valid pointers; `c_frames` holds `c_frames.len()` frames.
            unsafe {
                assert_eq!(
                    pn_mekf_create(
                        &c_tuning,
                        PN_MODE_INTERPOLATE,
                        d.epoch,
                        &c_start,
                        c_frames.as_ptr(),
                        c_frames.len(),
                        &mut filter
                    ),
                    PN_OK
                );
                let mut fed = 0;
                for (e, &upto) in c_exposures.iter().zip(&feed) {
                    while fed < upto {
                        assert_eq!(pn_mekf_propagate(filter, &c_gyro[fed]), PN_OK);
                        fed += 1;
                    }
                    let status = pn_mekf_update(
                        filter,
                        e.as_ptr(),
                        e.len(),
                        pre.as_mut_ptr(),
                        post.as_mut_ptr(),
                        16,
                        std::ptr::null_mut(),
                    );
                    assert_eq!(status, PN_OK);
                }
                pn_mekf_destroy(filter);
            }
            black_box((pre, post))
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
