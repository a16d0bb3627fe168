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

#[test]
fn tracker_noise_is_stable() {
    let base = UnitQuaternion::identity();
    let t = StarTracker::new(
        Schedule::new(0.0, 1.0).unwrap(),
        Matrix3::identity(),
        0.1,
        [Vector3::z_axis()],
        &base,
    )
    .unwrap()
    .with_noise_arcsec(10.0, 7)
    .unwrap();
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
    let g = Gyro3::ideal(Schedule::new(0.0, 1.0).unwrap(), 0.0).unwrap().with_angle_noise(1e-5, 7).unwrap();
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
