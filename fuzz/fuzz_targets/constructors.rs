//! Fuzzes every public constructor of `vibration`, `sensor`, `three_axis` and
//! `analytic::predict` with parameters decoded from arbitrary bytes, in `f64` and `f32`.
//!
//! Properties: nothing panics; whatever an `Ok` carries is free of NaN — the accessors of a
//! constructed value, the first few evaluated residuals, and a prediction's `std` and `mean`.
//!
//! Decoding: each parameter takes one byte; below 96 it picks a value from [`SPECIAL`] (zero,
//! signed zeros, non-finite values, subnormals, the extremes, values near resonances), otherwise
//! the next 8 bytes are an `f64`'s bit pattern. Missing bytes read as zero.

#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::{Matrix3, Quaternion, Unit, UnitQuaternion, Vector3};
use pseudonoise::analytic::{Window, predict, predict_window};
use pseudonoise::three_axis::{
    AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation, StarTracker, paper_trackers, star_residuals,
};
use pseudonoise::{
    DisplacementSensor, Gyro, MultiTone, Propagation, Real, Schedule, Sinusoid, Span, Time, Vibration, cadence,
    residuals,
};

const SPECIAL: [f64; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    5e-324,
    f64::MAX,
    f64::MIN,
    f64::EPSILON,
    0.5,
    0.57,
    2.0,
    1e-300,
    1e300,
    1e15,
    1e-9,
    3.0e9,
    0.25,
    1.5,
    -1e-300,
    1e-3,
];

struct Input<'a>(&'a [u8]);

impl Input<'_> {
    fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    fn f64(&mut self) -> f64 {
        let tag = self.byte();
        if usize::from(tag) < 4 * SPECIAL.len() {
            return SPECIAL[usize::from(tag) % SPECIAL.len()];
        }
        let mut bytes = [0u8; 8];
        for b in &mut bytes {
            *b = self.byte();
        }
        f64::from_le_bytes(bytes)
    }
    fn mode(&mut self) -> Propagation {
        if self.byte() & 1 == 0 { Propagation::Interpolate } else { Propagation::Extrapolate }
    }
}

/// Asserts `x` is not NaN (non-finite results are allowed only where the inputs overflow; NaN
/// never).
fn not_nan<T: Real>(what: &str, x: T) {
    assert!(!x.as_f64().is_nan(), "{what} is NaN");
}

fn run<T: Real>(input: &mut Input<'_>) {
    let p = |input: &mut Input<'_>| T::of(input.f64());
    let which = input.byte() % 8;
    let (a, f, ph) = (p(input), p(input), p(input));
    let sinusoid = Sinusoid::new(a, f, ph);
    let _ = Sinusoid::with_angular_frequency(a, f, ph);
    let _ = Sinusoid::unit(ph);
    let (start, interval, extra) = (p(input), p(input), p(input));
    let count = u64::from(input.byte());
    let schedule = Schedule::new(start, interval);
    let _ = Schedule::on_clock(start, interval, extra).map(|s| {
        not_nan("on_clock start", s.start());
        not_nan("on_clock interval", s.interval());
        assert!(s.interval() > T::zero());
    });
    let _ = cadence(interval, extra).map(|c| not_nan("cadence", c));
    let Ok(v) = sinusoid else { return };
    for x in [v.amplitude(), v.frequency(), v.angular_frequency(), v.period(), v.phase()] {
        not_nan("sinusoid accessor", x);
    }
    let _ = v.with_amplitude(extra);
    // A time is an input like any other: the phase at a finite time is never NaN.
    let t = Time::new(if extra.finite() { extra } else { T::zero() });
    not_nan("phase_at", v.phase_at(t));
    not_nan("phase_cycles_at", v.phase_cycles_at(t));
    let Ok(gs) = schedule else { return };
    let gs = if which & 1 == 1 { gs.with_count(count).unwrap_or(gs) } else { gs };
    let gs = if which & 2 == 2 { gs.with_tag_resolution(extra).unwrap_or(gs) } else { gs };
    not_nan("tag", gs.tag(i64::from(input.byte())).value());
    let (s_start, s_interval) = (p(input), p(input));
    let sensor = Schedule::new(s_start, s_interval).ok();
    let mode = input.mode();
    let noise = p(input);
    let seed = u64::from(input.byte());
    let gyro = Gyro::ideal(gs);
    let _ = gyro.with_bias(noise);
    let _ = gyro.with_angle_noise(noise, seed);
    let _ = gyro.with_angle_quantum(noise);

    match which >> 1 {
        0 => {
            // analytic::predict on the tone and on a two-tone sum.
            let window = if input.byte() & 1 == 0 { Window::Unbounded } else { Window::Duration(p(input)) };
            if let Ok(pr) = predict(&v, &gs, sensor.as_ref(), mode, window) {
                if pr.std.as_f64().is_nan() || pr.mean.as_f64().is_nan() {
                    eprintln!("predict({v:?}, {gs:?}, {sensor:?}, {mode:?}, {window:?}) = {pr:?}");
                }
                not_nan("predict std", pr.std);
                not_nan("predict mean", pr.mean);
            }
            let (lo, hi) = (p(input), p(input));
            if let Ok(pr) = predict_window(&v, &gs, sensor.as_ref(), mode, lo, hi) {
                not_nan("predict_window std", pr.std);
                not_nan("predict_window mean", pr.mean);
            }
            if let Ok(m) = MultiTone::new(vec![v, v.with_amplitude(noise).unwrap_or(v)])
                && let Ok(pr) = predict(&m, &gs, sensor.as_ref(), mode, Window::Unbounded)
            {
                if pr.std.as_f64().is_nan() || pr.mean.as_f64().is_nan() {
                    eprintln!("predict({m:?}, {gs:?}, {sensor:?}, {mode:?}, Unbounded) = {pr:?}");
                }
                not_nan("multi-tone predict std", pr.std);
                not_nan("multi-tone predict mean", pr.mean);
            }
        }
        1 => {
            // The 1-D model: a few residuals.
            let Some(ss) = sensor else { return };
            let sensor = DisplacementSensor::exact(ss);
            let sensor = sensor.with_noise(noise, seed).unwrap_or(sensor);
            not_nan("displacement", v.displacement_at(t));
            if let Ok(r) = residuals(&v, &gyro, &sensor, mode, Span::first(4)) {
                for x in r {
                    not_nan("residual", x.pseudonoise);
                }
            }
        }
        _ => {
            // The 3-axis constructors and a few star residuals.
            let axis = Vector3::new(p(input), p(input), p(input));
            let q = Quaternion::new(p(input), p(input), p(input), p(input));
            let base = UnitQuaternion::new_unchecked(q);
            let motion = SingleAxisOscillation::new(base, axis, v);
            let g3 = Gyro3::ideal(gs).with_reference(extra);
            if let Ok(g) = g3 {
                let _ = g.with_bias(axis);
                let _ = g.with_angle_noise(noise, seed);
                let _ = g.with_angle_quantum(noise);
            }
            let (half_fov, spread) = (p(input), p(input));
            let trackers = paper_trackers(&base, &axis, gs, half_fov, spread);
            let alignment = Matrix3::new(
                p(input),
                p(input),
                p(input),
                p(input),
                p(input),
                p(input),
                p(input),
                p(input),
                p(input),
            );
            let star = Unit::new_unchecked(axis);
            let _ = StarTracker::new(gs, alignment, half_fov, [star], &base);
            let _ = StarTracker::new(gs, Matrix3::identity(), half_fov, [star], &UnitQuaternion::identity());
            let (Ok(motion), Ok(g3), Ok([t0, _])) = (motion, g3, trackers) else { return };
            not_nan("angle", motion.angle(t));
            let att = motion.attitude(t);
            for c in att.coords.iter() {
                not_nan("attitude", *c);
            }
            let t0 = t0.with_noise_arcsec(noise, seed).unwrap_or(t0);
            let est = GyroPropagated::exact(&motion, g3, mode);
            if let Ok(r) = star_residuals(&motion, &t0, est, Span::first(2)) {
                let s = r.summary();
                for axis in &s.focal_plane {
                    if let Some(st) = axis.statistics() {
                        not_nan("star residual mean", st.mean);
                        not_nan("star residual std", st.std);
                    }
                }
            }
            let _ = GyroPropagated::new(&motion, g3, mode, base);
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Input(data);
    if input.byte() & 1 == 0 { run::<f64>(&mut input) } else { run::<f32>(&mut input) }
});
