//! The streaming MEKF through the C interface against the batch filter `Mekf::run` on the
//! paper's 3-axis data: fed one gyro sample and one exposure at a time through `pn_mekf_*`, it
//! must give the batch run's pre- and post-update residuals and final state bit for bit (the
//! batch run is a loop over the same step code, so any difference is a conversion error of the
//! interface: quaternion component order, tracker indices, row-major covariance, units). And a
//! step through the interface allocates nothing once the handle is warm.
//!
//! The interface takes times as plain doubles; the simulated data's times carry a trailing part
//! (`Time` is a double-double), so the batch run here is given the same times rounded to
//! doubles.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use pseudonoise::estimation::{Mekf, Problem, SimulatedData};
use pseudonoise::nalgebra::{Matrix6, UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, AttitudeMotion, Gyro3, GyroSample3, SingleAxisOscillation, StarObservation,
    paper_trackers,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};
use pseudonoise_ffi::*;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
fn note() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}
// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

/// The paper's configuration (15″ at π/3 Hz about body x, two trackers every 2 s, an exact gyro
/// at cadence 0.37), `exposures` exposures, times rounded to doubles.
struct Data {
    gyro: Vec<GyroSample3<f64>>,
    observations: Vec<StarObservation<f64>>,
    alignments: Vec<UnitQuaternion<f64>>,
    epoch: f64,
    start: UnitQuaternion<f64>,
}

fn data(exposures: u64) -> Data {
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
    let sim = SimulatedData::from_gyro3(&motion, &gyro, &trackers, Span::first(exposures)).expect("data");
    let round = |t: Time<f64>| Time::new(t.value());
    let skew = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    Data {
        gyro: sim.gyro().iter().map(|g| GyroSample3 { time: round(g.time), ..*g }).collect(),
        observations: sim
            .observations()
            .iter()
            .map(|o| StarObservation { time: round(o.time), ..*o })
            .collect(),
        alignments: sim.alignments().to_vec(),
        epoch: sim.gyro_epoch().value(),
        // 100″ off the truth about (1, −2, 2)/3, as the `three_axis` example starts.
        start: UnitQuaternion::from_scaled_axis(skew * (100.0 / ARCSEC_PER_RAD))
            * motion.attitude(Time::new(0.0)),
    }
}

fn c_quaternion(q: &UnitQuaternion<f64>) -> PnQuaternion {
    PnQuaternion { w: q.w, x: q.i, y: q.j, z: q.k }
}

fn c_observation(o: &StarObservation<f64>) -> PnStarObservation {
    PnStarObservation {
        time_s: o.time.value(),
        tracker: o.tracker as u32,
        star: o.star as u32,
        measured: o.measured.into_inner().into(),
        reference: o.reference.into_inner().into(),
    }
}

/// A filter handle for `d`, the library's default tuning and 1″ per axis.
fn create(d: &Data, mode: i32) -> *mut PnMekf {
    let mut tuning = std::mem::MaybeUninit::uninit();
    // SAFETY: a valid pointer.
    assert_eq!(unsafe { pn_mekf_default_tuning(tuning.as_mut_ptr()) }, PN_OK);
    // SAFETY: PN_OK means it was written.
    let tuning = unsafe { tuning.assume_init() };
    let frames: Vec<_> = d
        .alignments
        .iter()
        .map(|a| PnTrackerFrame { alignment: c_quaternion(a), sigma_arcsec: [1.0, 1.0] })
        .collect();
    let start = PnMekfStart {
        attitude: c_quaternion(&d.start),
        bias: [0.0; 3],
        use_covariance: 0,
        covariance: [0.0; 36],
    };
    let mut filter = std::ptr::null_mut();
    // SAFETY: valid pointers; `frames` holds `frames.len()` elements.
    let status =
        unsafe { pn_mekf_create(&tuning, mode, d.epoch, &start, frames.as_ptr(), frames.len(), &mut filter) };
    assert_eq!(status, PN_OK);
    filter
}

/// Feeds `d` exposure by exposure; calls `each` after every update with the residuals and state.
fn stream(
    d: &Data,
    mode: i32,
    filter: *mut PnMekf,
    mut each: impl FnMut(&[PnStarResidual], &[PnStarResidual], &PnMekfState),
) {
    let interpolate = mode == PN_MODE_INTERPOLATE;
    let mut next = 0;
    let (mut pre, mut post) = (
        [PnStarResidual { residual_arcsec: [0.0; 2], predicted: [0.0; 3] }; 16],
        [PnStarResidual { residual_arcsec: [0.0; 2], predicted: [0.0; 3] }; 16],
    );
    let mut obs = [c_observation(&d.observations[0]); 16];
    let mut i = 0;
    while i < d.observations.len() {
        let t = d.observations[i].time;
        let mut n = 0;
        while i < d.observations.len() && d.observations[i].time == t {
            obs[n] = c_observation(&d.observations[i]);
            n += 1;
            i += 1;
        }
        // Interpolation needs a sample at or after t; extrapolation every sample up to t.
        while next < d.gyro.len()
            && (if interpolate {
                next == 0 || d.gyro[next - 1].time.value() < t.value()
            } else {
                d.gyro[next].time.value() <= t.value()
            })
        {
            let g = &d.gyro[next];
            let s =
                PnGyroSample { index: g.index, time_s: g.time.value(), rotation: c_quaternion(&g.rotation) };
            // SAFETY: a live handle and a valid sample.
            assert_eq!(unsafe { pn_mekf_propagate(filter, &s) }, PN_OK);
            next += 1;
        }
        let mut state = std::mem::MaybeUninit::uninit();
        // SAFETY: `obs` holds `n` observations, `pre` and `post` 16 ≥ n elements.
        let status = unsafe {
            pn_mekf_update(
                filter,
                obs.as_ptr(),
                n,
                pre.as_mut_ptr(),
                post.as_mut_ptr(),
                pre.len(),
                state.as_mut_ptr(),
            )
        };
        assert_eq!(status, PN_OK, "update at {}", t.value());
        // SAFETY: PN_OK means the state was written.
        each(&pre[..n], &post[..n], &unsafe { state.assume_init() });
    }
}

fn matrix(p: &[f64; 36]) -> Matrix6<f64> {
    Matrix6::from_row_slice(p)
}

#[test]
fn streaming_through_c_matches_the_batch_run_bit_for_bit() {
    let d = data(150);
    for (mode, m) in
        [(PN_MODE_INTERPOLATE, Propagation::Interpolate), (PN_MODE_EXTRAPOLATE, Propagation::Extrapolate)]
    {
        let problem = Problem::new(&d.gyro, &d.observations, &d.alignments, m)
            .and_then(|p| p.with_gyro_epoch(Time::new(d.epoch)))
            .expect("problem");
        let batch = Mekf::default().run(&problem, d.start, Vector3::zeros()).expect("batch run");
        let filter = create(&d, mode);
        let (mut pre, mut post, mut states) = (Vec::new(), Vec::new(), Vec::new());
        stream(&d, mode, filter, |a, b, s| {
            pre.extend_from_slice(a);
            post.extend_from_slice(b);
            states.push(*s);
        });
        // SAFETY: a live handle, not used afterwards.
        unsafe { pn_mekf_destroy(filter) };
        assert_eq!(pre.len(), batch.pre_update.len());
        assert_eq!(states.len(), batch.states.len());
        for (c, r) in pre.iter().zip(&batch.pre_update).chain(post.iter().zip(&batch.post_update)) {
            assert_eq!(
                c.residual_arcsec,
                [r.residual_arcsec.x, r.residual_arcsec.y],
                "at {}",
                r.observation.time.value()
            );
            assert_eq!(c.predicted, <[f64; 3]>::from(r.predicted.into_inner()));
        }
        for (c, r) in states.iter().zip(&batch.states) {
            assert_eq!((c.has_time, c.time_s), (1, r.time.value()));
            assert_eq!(c_quaternion(&r.attitude), c.attitude);
            assert_eq!(c.bias, <[f64; 3]>::from(r.bias));
            assert_eq!(matrix(&c.covariance), r.covariance);
        }
        // The filter converged from its 100″ start: the last innovations are pseudonoise-sized
        // (15″ amplitude, r ≈ 0.3 on the perturbed axis), not start-error-sized.
        let last = pre.last().expect("residuals").residual_arcsec;
        assert!(last[0].abs() < 15.0 && last[1].abs() < 15.0, "{last:?}");
        assert!(pre[0].residual_arcsec[0].abs().max(pre[0].residual_arcsec[1].abs()) > 30.0);
    }
}

#[test]
fn a_warm_step_allocates_nothing() {
    let d = data(60);
    let filter = create(&d, PN_MODE_INTERPOLATE);
    let mut updates = 0;
    let mut counted = 0;
    // Count allocations from the 10th update on (the handle's buffers are warm by then).
    stream(&d, PN_MODE_INTERPOLATE, filter, |_, _, _| {
        updates += 1;
        if updates == 10 {
            ALLOCATIONS.store(0, Ordering::Relaxed);
            COUNTING.with(|c| c.set(true));
        }
    });
    COUNTING.with(|c| c.set(false));
    counted += ALLOCATIONS.load(Ordering::Relaxed);
    // SAFETY: a live handle, not used afterwards.
    unsafe { pn_mekf_destroy(filter) };
    assert_eq!(updates, 60);
    assert_eq!(counted, 0, "allocations in 50 warm propagate/update steps");
}
