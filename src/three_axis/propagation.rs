//! Gyro propagation on the rotation group.

use super::data::GyroSample3;
use crate::real::Real;
use crate::time::Time;
use nalgebra::UnitQuaternion;

/// The accumulated rotation at time `t` with the body rate held constant between two gyro
/// samples: `R(t) = exp(u · log(R₁ R₀ᵀ)) · R₀`, `u = (t − t₀)/(t₁ − t₀)`.
///
/// `u ∈ [0, 1]` interpolates, `u ∈ [1, 2]` extrapolates; for rotations about one fixed axis this
/// is exactly the 1-D model's linear propagation of the angle (eq. 4). The increment `R₁R₀ᵀ` is
/// taken as the shortest rotation, so the rotation between consecutive samples must stay below
/// π. Evaluated from the nearer sample, so it is exact at both sample times.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{propagate_rotation, GyroSample3};
/// use pseudonoise::Time;
/// let axis = Vector3::z_axis();
/// let s0 = GyroSample3 { index: 0, time: Time::new(0.0_f64), rotation: UnitQuaternion::identity() };
/// let s1 = GyroSample3 { index: 1, time: Time::new(1.0), rotation: UnitQuaternion::from_axis_angle(&axis, 0.2) };
/// let r = propagate_rotation(&s0, &s1, Time::new(1.5));
/// assert!((r.angle() - 0.3).abs() < 1e-15);
/// ```
#[inline]
pub fn propagate_rotation<T: Real>(
    s0: &GyroSample3<T>,
    s1: &GyroSample3<T>,
    t: Time<T>,
) -> UnitQuaternion<T> {
    let dt = s1.time.since(s0.time);
    let a = t.since(s0.time);
    let b = t.since(s1.time);
    let increment = s1.rotation * s0.rotation.inverse();
    let log = increment.scaled_axis();
    if a.abs() <= b.abs() {
        UnitQuaternion::from_scaled_axis(log * (a / dt)) * s0.rotation
    } else {
        UnitQuaternion::from_scaled_axis(log * (b / dt)) * s1.rotation
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn sample(index: i64, t: f64, q: UnitQuaternion<f64>) -> GyroSample3<f64> {
        GyroSample3 { index, time: Time::new(t), rotation: q }
    }

    #[test]
    fn exact_at_samples_and_constant_rate() {
        let w = Vector3::new(0.01, -0.02, 0.03);
        let r0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
        let at = |t: f64| UnitQuaternion::from_scaled_axis(w * t) * r0;
        let s0 = sample(0, 0.0, at(0.0));
        let s1 = sample(1, 2.0, at(2.0));
        assert!(propagate_rotation(&s0, &s1, Time::new(0.0)).angle_to(&s0.rotation) < 1e-15);
        assert!(propagate_rotation(&s0, &s1, Time::new(2.0)).angle_to(&s1.rotation) < 1e-15);
        for t in [0.3, 1.0, 1.7, 2.5, 3.9] {
            assert!(propagate_rotation(&s0, &s1, Time::new(t)).angle_to(&at(t)) < 1e-14, "t={t}");
        }
    }

    #[test]
    fn single_axis_matches_linear_angle() {
        let x = Vector3::x_axis();
        let s0 = sample(0, 0.0, UnitQuaternion::from_axis_angle(&x, 0.1));
        let s1 = sample(1, 1.0, UnitQuaternion::from_axis_angle(&x, 0.4));
        let r = propagate_rotation(&s0, &s1, Time::new(0.25));
        assert!(r.angle_to(&UnitQuaternion::from_axis_angle(&x, 0.175)) < 1e-15);
    }
}
