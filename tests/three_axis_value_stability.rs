//! Fixed-seed value stability of the 3-axis sensors' noise: the same seed must give the same
//! data in every release. The reference values were recorded from this implementation when it was
//! written (Dec 2026); a failure here means a value-breaking change, to be flagged in the
//! changelog. Tolerance 1e-12 relative: the draws go through `ln`, `cos`, `sin_cos` and `atan2`,
//! whose last-ulp results may differ between math libraries.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use pseudonoise::three_axis::*;
use pseudonoise::{Schedule, Sinusoid, Time};

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-12 * want.abs()
}

/// A tracker aligned with the body, one star on its boresight, 10″ of noise per angle (seed 7).
fn boresight_tracker() -> StarTracker<f64, [nalgebra::Unit<Vector3<f64>>; 1]> {
    let base = UnitQuaternion::identity();
    StarTracker::new(Schedule::new(0.0, 1.0).unwrap(), Matrix3::identity(), 0.1, [Vector3::z_axis()], &base)
        .unwrap()
        .with_noise_arcsec(10.0, 7)
        .unwrap()
}

#[test]
fn tracker_noise_is_stable() {
    let base = UnitQuaternion::identity();
    let t = boresight_tracker();
    let reference = [
        (0, -5.512291264042045, 1.32315321597018),
        (3, -5.577552392543797, 5.976996474848026),
        (1_000_000, 3.466434147402695, -0.38262057941746486),
    ];
    for (j, x, y) in reference {
        let e = Exposure { index: j, time: Time::new(j as f64), attitude: base };
        let o = t.observations(&e).next().unwrap();
        let a = focal_plane_angles(&o.measured.into_inner()) * (648_000.0 / std::f64::consts::PI);
        assert!(close(a.x, x) && close(a.y, y), "j={j}: {a}");
    }
}

#[test]
fn gyro_noise_is_stable() {
    let base = UnitQuaternion::identity();
    let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(0.0, 1.0, 0.0).unwrap()).unwrap();
    let g = Gyro3::ideal(Schedule::new(0.0, 1.0).unwrap())
        .with_reference(0.0)
        .unwrap()
        .with_angle_noise(1e-5, 7)
        .unwrap();
    let reference = [
        (0, [4.686394040782046e-6, 3.509334827240216e-6, -3.21974128781158e-6]),
        (3, [1.658856967899971e-5, -7.5093306356119285e-6, 1.0290809198075671e-5]),
        (1_000_000, [-2.082380271316113e-5, 2.7581719634391054e-6, 1.1586385363767158e-5]),
    ];
    for (k, want) in reference {
        // The reported body rotation vector is the noise itself (the true motion is zero).
        let v = -g.relative_sample(&m, k).rotation.scaled_axis();
        for i in 0..3 {
            assert!(close(v[i], want[i]), "k={k} axis {i}: {}", v[i]);
        }
    }
}

/// `Φ(x)`, the standard normal CDF, from `erfc` by the Chebyshev fit of Numerical Recipes
/// (`erfcc`, fractional error < 1.2e-7 everywhere) — written here, independently of the crate.
fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 { 1.0 - 0.5 * erfc } else { 0.5 * erfc }
}

/// Checks that `draws` look like independent standard normal variates. Each statistic is
/// compared with its sampling distribution under that hypothesis (CLT, N draws): mean (sd
/// 1/√N), variance about the mean with n − 1 (sd √(2/N)), skewness (sd √(6/N)), excess kurtosis
/// (sd √(24/N)) and lag-1 autocorrelation (sd 1/√N), each allowed five standard deviations
/// (false alarm 6e-7 each); and the Kolmogorov–Smirnov distance to Φ, allowed √N·D ≤ 2.7
/// (P(K > 2.7) ≈ 2e^{−2·2.7²} ≈ 9e-7; Φ's 1.2e-7 error is negligible against D ≈ 2.7/√N).
fn check_standard_normal(label: &str, draws: &[f64]) {
    let n = draws.len() as f64;
    let mean = draws.iter().sum::<f64>() / n;
    let central = |k: i32| draws.iter().map(|x| (x - mean).powi(k)).sum::<f64>() / n;
    let (m2, m3, m4) = (central(2), central(3), central(4));
    let var = m2 * n / (n - 1.0);
    let skew = m3 / m2.powf(1.5);
    let kurt = m4 / (m2 * m2) - 3.0;
    let lag1 = draws.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / ((n - 1.0) * m2);
    assert!(mean.abs() <= 5.0 / n.sqrt(), "{label}: mean {mean}");
    assert!((var - 1.0).abs() <= 5.0 * (2.0 / n).sqrt(), "{label}: variance {var}");
    assert!(skew.abs() <= 5.0 * (6.0 / n).sqrt(), "{label}: skewness {skew}");
    assert!(kurt.abs() <= 5.0 * (24.0 / n).sqrt(), "{label}: excess kurtosis {kurt}");
    assert!(lag1.abs() <= 5.0 / n.sqrt(), "{label}: lag-1 correlation {lag1}");
    let mut sorted = draws.to_vec();
    sorted.sort_by(f64::total_cmp);
    let d = sorted
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = normal_cdf(x);
            (f - i as f64 / n).max((i + 1) as f64 / n - f)
        })
        .fold(0.0, f64::max);
    assert!(n.sqrt() * d <= 2.7, "{label}: Kolmogorov–Smirnov √N·D = {}", n.sqrt() * d);
}

/// The seeded normal noise the values above are drawn from is standard normal and white,
/// reached through three public sensors on a motionless truth: a 1-D displacement sensor, the
/// focal-plane angles of a star tracker and the rotation vector of a 3-axis gyro. Draws of two
/// seeds are uncorrelated too (sample correlation, sd 1/√N, five allowed).
#[test]
fn seeded_noise_is_standard_normal() {
    use pseudonoise::{AttitudeSensor, DisplacementSensor};
    let still = Sinusoid::new(0.0, 1.0, 0.0).unwrap();
    let sigma = 3e-6;
    let n = 100_000_i64;
    let sensor = |seed| {
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1).unwrap()).with_noise(sigma, seed).unwrap();
        (0..n).map(|j| s.measure(&still, j).value / sigma).collect::<Vec<f64>>()
    };
    let (a, b) = (sensor(7), sensor(8));
    check_standard_normal("displacement sensor, seed 7", &a);
    check_standard_normal("displacement sensor, seed 8", &b);
    let cross = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() / n as f64;
    assert!(cross.abs() <= 5.0 / (n as f64).sqrt(), "seeds 7 and 8 correlate: {cross}");

    // The tracker of `tracker_noise_is_stable`: a star on the boresight, 10″ of noise per angle.
    let base = UnitQuaternion::identity();
    let t = boresight_tracker();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..20_000 {
        let e = Exposure { index: j, time: Time::new(j as f64), attitude: base };
        let o = t.observations(&e).next().unwrap();
        let angles = focal_plane_angles(&o.measured.into_inner()) * (648_000.0 / std::f64::consts::PI);
        x.push(angles.x / 10.0);
        y.push(angles.y / 10.0);
    }
    check_standard_normal("tracker x angle", &x);
    check_standard_normal("tracker y angle", &y);

    // The gyro of `gyro_noise_is_stable`: the reported rotation vector is the noise itself.
    let m = SingleAxisOscillation::new(base, Vector3::x(), still).unwrap();
    let g = Gyro3::ideal(Schedule::new(0.0, 1.0).unwrap())
        .with_reference(0.0)
        .unwrap()
        .with_angle_noise(1e-5, 7)
        .unwrap();
    let mut axes = [Vec::new(), Vec::new(), Vec::new()];
    for k in 0..20_000 {
        let v = -g.relative_sample(&m, k).rotation.scaled_axis() / 1e-5;
        for (axis, draws) in axes.iter_mut().enumerate() {
            draws.push(v[axis]);
        }
    }
    for (axis, draws) in axes.iter().enumerate() {
        check_standard_normal(&format!("gyro axis {axis}"), draws);
    }
}
