//! A user's own gyro and tracker, each implemented ONCE (generic over the attitude
//! representation), driven through the 1-D residuals and the 3-axis star residuals, through the
//! public API only. Expected values are hand derivations from the definitions (eq. 2 and eq. 4
//! of the paper, evaluated at the gyro tags where eq. 4 reproduces a sample exactly), computed
//! here with `f64::sin`, not with the crate's formulas.

use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    AttitudeMotion, CatalogTracker, GyroPropagated, SingleAxisOscillation, StarSensor, paper_trackers,
    star_residuals,
};
use pseudonoise::{
    AttitudeSensor, GyroSample, Measurement, Propagation, RateSensor, Sampled, Schedule, Sinusoid, Span,
    residuals,
};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;

/// A gyro with a time-tag latency: the sample tagged `t_k` carries the truth at `t_k − delay`.
struct LateGyro {
    schedule: Schedule<f64>,
    delay: f64,
}

impl Sampled<f64> for LateGyro {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
}

impl<A: Attitude<f64>> RateSensor<f64, A> for LateGyro {
    fn sample<M: Motion<f64, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<f64, A> {
        let tag = self.schedule.tag(k);
        GyroSample { index: k, time: tag, angle: truth.attitude_at(tag.offset(-self.delay)) }
    }
}

/// A tracker with a constant bias about the first body axis (rad).
struct BiasedTracker {
    schedule: Schedule<f64>,
    bias: f64,
}

impl Sampled<f64> for BiasedTracker {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
}

impl<A: Attitude<f64>> AttitudeSensor<f64, A> for BiasedTracker {
    fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
        let tag = self.schedule.tag(j);
        Measurement { index: j, time: tag, value: truth.attitude_at(tag).perturbed([self.bias, 0.0, 0.0]) }
    }
}

/// 1-D: measured at the gyro tags, eq. 4 returns the sample itself, so p = θ(t) − θ(t − D)
/// (the latency alone) for the late gyro, and p = b for the biased tracker.
#[test]
fn one_dimensional_residuals_are_the_declared_errors() {
    let (a, f, phi) = (2.0e-5, 0.37, 0.4);
    let v = Sinusoid::new(a, f, phi).expect("valid tone");
    let theta = |t: f64| a * (2.0 * std::f64::consts::PI * f * t + phi).sin();
    let h = 0.25;
    let gyro = LateGyro { schedule: Schedule::new(0.0, h).expect("valid"), delay: 0.03 };
    let exact = Schedule::new(0.0, h).expect("valid"); // a schedule is the exact sensor
    let mut n = 0;
    for r in residuals(&v, &gyro, &exact, Propagation::Interpolate, Span::first(400)).expect("covered") {
        let t = r.time.value();
        // Amplitude 2e-5 rad: rounding of θ is ~1e-21, the phase of t ≤ 100 s adds ~1e-19.
        assert!((r.pseudonoise - (theta(t) - theta(t - 0.03))).abs() < 1e-17, "t = {t}");
        n += 1;
    }
    assert_eq!(n, 400);
    let tracker = BiasedTracker { schedule: Schedule::new(0.0, h).expect("valid"), bias: 3.0e-6 };
    let ideal = Schedule::new(0.0, h).expect("valid");
    for r in residuals(&v, &ideal, &tracker, Propagation::Extrapolate, Span::first(400)).expect("covered") {
        assert!((r.pseudonoise - 3.0e-6).abs() < 1e-18);
    }
}

/// 3-axis, the same two types: the late gyro propagates the estimate (GyroPropagated::exact) and
/// the biased tracker, seen through tracker 0's optics, observes the stars. Exposures fall on
/// gyro tags, so the estimate is the truth at t − D about body x, and the boresight star's
/// y angle residual (tracker 0 sees body-x rotations on its y angle) is
/// [θ(t) − θ(t − D)] + b, up to second-order terms of order A (≈ 1e-4 relative here).
#[test]
fn three_axis_residuals_from_the_same_types() {
    let (a, f) = (20.0 * ARCSEC, 0.23);
    let v = Sinusoid::new(a, f, 0.0).expect("valid tone");
    let theta = |t: f64| a * (2.0 * std::f64::consts::PI * f * t).sin();
    let base = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let m = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid motion");
    let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.5).expect("valid"), 0.07, 0.05)
        .expect("valid layout");
    let gyro = LateGyro { schedule: Schedule::new(0.0, 0.25).expect("valid"), delay: 0.05 };
    let bias = 1.5 * ARCSEC;
    let tracker = CatalogTracker::new(BiasedTracker { schedule: *t0.schedule(), bias }, t0);
    assert_eq!(tracker.id(), 0);
    let estimate = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    let mut checked = 0;
    for r in star_residuals(&m, &tracker, estimate, Span::first(200)).expect("covered") {
        if r.observation.star != 0 {
            continue;
        }
        let t = r.observation.time.value();
        let expected = (theta(t) - theta(t - 0.05) + bias) / ARCSEC;
        // Second order: |θ|·|e| ≈ 1e-4 rad · 20″ ≈ 2e-3″ at worst.
        assert!(
            (r.residual_arcsec.y - expected).abs() < 3e-3,
            "t = {t}: {} vs {expected}",
            r.residual_arcsec.y
        );
        // The attitude error is the truth's, not the biased measurement's: no bias in it.
        let e_x = (theta(t) - theta(t - 0.05)) / ARCSEC;
        assert!((r.attitude_error_arcsec.x - e_x).abs() < 3e-3);
        checked += 1;
    }
    assert_eq!(checked, 200);
    // The truth really is the crate's motion at the exposure (the sensor saw it perturbed).
    let e = tracker.expose(&m, 3);
    let truth = m.attitude(t0.schedule().time(3));
    assert!((e.attitude.angle_to(&truth) - bias).abs() < 1e-15);
}
