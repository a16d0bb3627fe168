//! Property tests of the 3-axis rotation laws for arbitrary base attitudes, axes and rates.

use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::three_axis::*;
use pseudonoise::{Propagation, Schedule, Sinusoid, Time};

/// A constant body rate ω (rad/s, body axes): M(t) = exp(−ω t) · M0.
struct ConstantRate {
    rate: Vector3<f64>,
    m0: UnitQuaternion<f64>,
}

impl AttitudeMotion<f64> for ConstantRate {
    fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(-self.rate * t.value()) * self.m0
    }
}

fn attitude() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-3.1..3.1f64, -1.5..1.5f64, -3.1..3.1f64)
        .prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y))
}

fn direction() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A constant-rate rotation is propagated exactly by both modes, and propagated attitudes
    /// have unit norm (rounding only: a few 1e-16 rad per operation, over rotations < π per step).
    #[test]
    fn constant_rate_exact(m0 in attitude(), axis in direction(), rate in 1e-4..0.5f64,
                           start in -5.0..5.0f64, interval in 0.05..2.0f64, t in 0.0..50.0f64) {
        let m = ConstantRate { rate: axis * rate, m0 };
        let g = Gyro3::ideal(Schedule::new(start, interval).unwrap()).with_reference(start).unwrap();
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let q = GyroPropagated::exact(&m, g, mode).attitude(Time::new(t));
            prop_assert!(q.angle_to(&m.attitude(Time::new(t))) < 1e-12);
            prop_assert!((q.quaternion().norm() - 1.0).abs() < 1e-14);
        }
    }

    /// For a single-axis oscillation on any base attitude about any axis, the attitude error is
    /// along the axis and equals the 1-D pseudonoise computed from eq. 4 by hand.
    #[test]
    fn oscillation_error_is_the_1d_pseudonoise(base in attitude(), axis in direction(),
                                               cadence in 0.05..3.0f64, t in 0.0..30.0f64,
                                               phase in 0.0..std::f64::consts::TAU) {
        let v = Sinusoid::new(1e-4, 0.7, phase).unwrap();
        let m = SingleAxisOscillation::new(base, axis, v).unwrap();
        let interval = cadence * v.period();
        let sched = Schedule::new(0.0, interval).unwrap();
        let g = Gyro3::ideal(sched).with_reference(0.0).unwrap();
        let th = |s: f64| 1e-4 * (2.0 * std::f64::consts::PI * 0.7 * s + phase).sin();
        let k = (t / interval).floor();
        for (mode, k0) in [(Propagation::Interpolate, k), (Propagation::Extrapolate, k - 1.0)] {
            let (t0, t1) = (k0 * interval, (k0 + 1.0) * interval);
            let expected = th(t1) + (th(t1) - th(t0)) / (t1 - t0) * (t - t1); // eq. 4
            let p = th(t) - expected; // eq. 2
            let q = GyroPropagated::exact(&m, g, mode).attitude(Time::new(t));
            // e = −log(M M̂ᵀ) (docs/conventions.md). Rounding: M and M̂ are each a product of
            // unit quaternions (base, oscillation; for M̂ also the gyro samples' and the
            // propagation's increments), ≤ 4ε per component per product, about four products
            // deep; the relative rotation M M̂ᵀ adds one more, and the angle is twice its vector
            // part: ≲ 2·(4·4 + 4)ε = 40ε ≈ 9e-15 rad, whatever the base attitude. (The previous
            // 1e-15 assumed ~1e-16 and failed for ≈ 8% of fresh seeds at 1e-15…1.1e-15.) The
            // grid-time rounding of t0, t1 here (~1e-15 s times a rate ≤ 1e-4·2π·0.7/s) adds
            // < 1e-18. Allowed: 1e-14.
            let e = -(m.attitude(Time::new(t)) * q.inverse()).scaled_axis();
            prop_assert!((e - axis * p).norm() < 1e-14, "{e} vs {}", axis * p);
        }
    }
}
