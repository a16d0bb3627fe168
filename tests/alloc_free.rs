//! Streaming memory: a counting global allocator shows that the per-sample loops allocate
//! nothing (the 1-D residual stream on both of its paths, the 3-axis star-residual stream) and
//! that the estimators' allocations do not grow with the length of the data.
//!
//! The allocator counts only on a thread that has switched counting on, so tests running in
//! parallel on other threads do not disturb each other.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::estimation::{
    Bls, MeasurementNoise, Mekf, Problem, ProcessNoise, StreamingMekf, TrackerFrame,
};
use pseudonoise::three_axis::{Gyro3, GyroPropagated, SingleAxisOscillation, paper_trackers, star_residuals};
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Summary, residuals};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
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

/// Allocations made by `f` on this thread (the test harness's own threads are not counted).
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    // Counting is per thread, but the counter is shared: serialise the counted sections.
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let r = f();
    COUNTING.with(|c| c.set(false));
    (ALLOCATIONS.load(Ordering::Relaxed) - before, r)
}

#[test]
fn counter_sees_allocations() {
    // The instrument works: a Vec of 1000 elements is at least one allocation.
    let (n, v) = allocations(|| vec![0u8; 1000]);
    assert!(n >= 1);
    assert_eq!(v.len(), 1000);
}

/// 10⁶ residuals of each path of the 1-D stream (the incremental single-tone path, and the
/// direct path taken for a noisy sensor and for `f32`) into streaming statistics: no allocation.
#[test]
fn one_d_stream_allocates_nothing() {
    let v = Sinusoid::unit(0.3_f64).unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.37).unwrap());
    let exact = DisplacementSensor::exact(Schedule::new(0.01, 0.0731).unwrap());
    let noisy = exact.with_noise(1e-3, 7).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for sensor in [&exact, &noisy] {
            let stream = residuals(&v, &gyro, sensor, mode, Span::first(1_000_000)).unwrap();
            let (n, s) = allocations(|| stream.summary());
            assert_eq!(n, 0, "{mode:?}");
            assert_eq!(s.count(), 1_000_000);
        }
        let v32 = Sinusoid::unit(0.3_f32).unwrap();
        let g32 = Gyro::ideal(Schedule::new(0.0, 0.37_f32).unwrap());
        let s32 = DisplacementSensor::exact(Schedule::new(0.01, 0.0731_f32).unwrap());
        let stream = residuals(&v32, &g32, &s32, mode, Span::first(100_000)).unwrap();
        let (n, _) = allocations(|| stream.summary());
        assert_eq!(n, 0, "f32 {mode:?}");
    }
}

/// Constant memory in the span: 10⁹ samples through the streaming statistics allocate nothing
/// (a 10⁷ prefix is checked by default; the full 10⁹ takes minutes without `--release`:
/// `cargo test --release --test alloc_free -- --ignored`).
#[test]
fn summary_of_ten_million_allocates_nothing() {
    summary_of(10_000_000);
}

/// See [`summary_of_ten_million_allocates_nothing`].
#[test]
#[ignore = "10⁹ samples: run with --release -- --ignored"]
fn summary_of_a_billion_allocates_nothing() {
    summary_of(1_000_000_000);
}

fn summary_of(count: u64) {
    let v = Sinusoid::unit(0.1_f64).unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.57).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0311).unwrap());
    let stream = residuals(&v, &gyro, &sensor, Propagation::Extrapolate, Span::first(count)).unwrap();
    let (n, s): (usize, Summary<f64>) = allocations(|| stream.summary());
    assert_eq!(n, 0);
    assert_eq!(s.count(), count);
    // Cadence 0.57 extrapolation: std 1.819 A (docs/theory.md's closed form, as the paper's 1.82).
    assert!((s.std().unwrap() - 1.819).abs() < 0.01, "{:?}", s.std());
}

/// The 3-axis star-residual stream (paper configuration, 1000 exposures × 5 stars): no
/// allocation while iterating.
#[test]
fn three_axis_stream_allocates_nothing() {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let deg = std::f64::consts::PI / 180.0;
    let base = UnitQuaternion::identity();
    let v = Sinusoid::new(15.0 * arcsec, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), v).unwrap();
    let [tracker, _] =
        paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * deg, 3.0 * deg).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.57 * v.period()).unwrap()).with_reference(0.0).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let est = GyroPropagated::exact(&motion, gyro, mode);
        let stream = star_residuals(&motion, &tracker, est, Span::first(1000)).unwrap();
        let (n, count) =
            allocations(|| stream.map(|r| r.residual_arcsec.y).filter(|y| y.is_finite()).count());
        assert_eq!(n, 0, "{mode:?}");
        assert_eq!(count, 5000);
    }
}

#[path = "common/star_data.rs"]
mod star_data;

/// The estimation benchmark's data set, `epochs` exposures long.
fn data(epochs: usize) -> star_data::Data {
    star_data::constant_rate(epochs)
}

/// The estimators allocate their outputs (sized up front) and a few per-pass buffers sized by the
/// number of trackers, never per observation: the count is the same for 100 and 400 epochs.
#[test]
fn estimator_allocations_do_not_grow_with_the_data() {
    let noise = MeasurementNoise::new(1.0).unwrap();
    let count = |epochs: usize| {
        let d = data(epochs);
        let p = Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).unwrap();
        let bls = Bls::new(noise).with_bias(true);
        let (nb, sol) = allocations(|| bls.solve(&p, d.attitude, Vector3::zeros()).unwrap());
        let ekf = Mekf::new(noise, ProcessNoise::default());
        let (nm, out) = allocations(|| ekf.run(&p, d.attitude, Vector3::zeros()).unwrap());
        assert_eq!(out.states.len(), epochs);
        (nb, sol.iterations, nm)
    };
    let (b1, i1, m1) = count(100);
    let (b4, i4, m4) = count(400);
    assert_eq!(m1, m4, "MEKF allocations: {m1} for 100 epochs, {m4} for 400");
    // Same number of Gauss–Newton passes on both (noise-free data), so the same allocations.
    assert_eq!(i1, i4);
    assert_eq!(b1, b4, "BLS allocations: {b1} for 100 epochs, {b4} for 400");
    assert!(b1 < 100 && m1 < 100, "{b1} {m1}");
}

/// The streaming MEKF's steps (gyro sample in, exposure update, residuals out through the
/// callback, prediction) over 400 exposures of the estimation data set allocate nothing: the
/// filter is a fixed-size value, the observations are borrowed.
#[test]
fn streaming_mekf_steps_allocate_nothing() {
    let d = data(400);
    let noise = MeasurementNoise::new(1.0).unwrap();
    let tuning = Mekf::new(noise, ProcessNoise::default());
    let frames: Vec<_> = d.alignments.iter().map(|a| TrackerFrame::new(*a, noise).unwrap()).collect();
    let mut obs = d.observations.clone();
    obs.sort_by(|a, b| a.time.since(b.time).total_cmp(&0.0));
    let epoch = d.gyro[0].time;
    let mut filter =
        StreamingMekf::new(&tuning, Propagation::Interpolate, epoch, d.attitude, Vector3::zeros()).unwrap();
    let (n, (updates, sum)) = allocations(|| {
        let mut sum = 0.0;
        let (mut fed, mut updates, mut i) = (0, 0, 0);
        while i < obs.len() {
            let t = obs[i].time;
            let mut j = i;
            while j < obs.len() && obs[j].time.since(t) == 0.0 {
                j += 1;
            }
            // Feed the gyro up to the first sample at or after the exposure.
            while fed < d.gyro.len() && (fed == 0 || d.gyro[fed - 1].time.since(t) < 0.0) {
                filter.propagate(d.gyro[fed]).unwrap();
                fed += 1;
            }
            filter.update(&obs[i..j], &frames, |_, r| sum += r.residual_arcsec.norm()).unwrap();
            sum += filter.predict(t).unwrap().covariance[(0, 0)];
            updates += 1;
            i = j;
        }
        (updates, sum)
    });
    assert_eq!(n, 0);
    assert_eq!(updates, 400);
    assert!(sum.is_finite());
}
