//! Gyro propagation on the rotation group.

use super::data::GyroSample3;
use crate::propagation::{lagrange_weight, nearest_in_stencil};
use crate::real::Real;
use crate::time::Time;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The rotation vector of `q` (`q.scaled_axis()`: angle in `[0, π]` times the axis, taking the
/// sign of `w` into account), by the series `2v/w · (1 − r²/3 + r⁴/5)`, `r = |v|/|w|`, of
/// `2 atan(r)/r` when `r ≤ 2⁻¹⁰` (the first omitted term, `r⁶/7 ≤ 2⁻⁶⁰/7` relative, is far
/// below half an ulp in `f64` and `f32`), nalgebra's `atan2` path otherwise. Rotations in the
/// residual stream are arcseconds, where this costs one division instead of a `sqrt`, an
/// `atan2` and a division (`docs/performance.md`).
#[inline]
pub(crate) fn small_scaled_axis<T: Real>(q: &UnitQuaternion<T>) -> Vector3<T> {
    let (w, v) = if q.w >= T::zero() { (q.w, q.vector().into_owned()) } else { (-q.w, -q.vector()) };
    let s2 = v.norm_squared();
    if w > T::zero() && s2 <= w * w * T::of(1.0 / 1_048_576.0) {
        let inv_w = T::one() / w;
        let r2 = s2 * inv_w * inv_w;
        v * (T::of(2.0) * inv_w * (T::one() - r2 * (T::of(1.0 / 3.0) - r2 * T::of(0.2))))
    } else {
        q.scaled_axis()
    }
}

/// `UnitQuaternion::from_scaled_axis(phi)`, by the Taylor series of `cos x` and `sin x / x`
/// (`x = |φ|/2`, through `x⁸` and `x⁶`) when `|x| ≤ 2⁻⁷` (first omitted terms below `2⁻⁸⁰`
/// relative), nalgebra's normalise-and-`sin_cos` path otherwise: no `sqrt`, division or libm
/// call for the small rotations of the residual stream.
#[inline]
pub(crate) fn small_from_scaled_axis<T: Real>(phi: Vector3<T>) -> UnitQuaternion<T> {
    let x2 = phi.norm_squared() * T::of(0.25);
    if x2 <= T::of(1.0 / 16_384.0) {
        let c = T::one()
            - x2 * (T::of(0.5)
                - x2 * (T::of(1.0 / 24.0) - x2 * (T::of(1.0 / 720.0) - x2 * T::of(1.0 / 40320.0))));
        let half_sinc = T::of(0.5)
            * (T::one() - x2 * (T::of(1.0 / 6.0) - x2 * (T::of(1.0 / 120.0) - x2 * T::of(1.0 / 5040.0))));
        UnitQuaternion::new_unchecked(Quaternion::from_parts(c, phi * half_sinc))
    } else {
        UnitQuaternion::from_scaled_axis(phi)
    }
}

/// The accumulated rotation at time `t` with the body rate held constant between two gyro
/// samples: `R(t) = exp(u · log(R₁ R₀ᵀ)) · R₀`, `u = (t − t₀)/(t₁ − t₀)`.
///
/// `u ∈ [0, 1]` interpolates, `u ∈ [1, 2]` extrapolates; for rotations about one fixed axis this
/// is exactly the 1-D model's linear propagation of the angle (eq. 4). The increment `R₁R₀ᵀ` is
/// taken as the shortest rotation, so the rotation between consecutive samples must stay below
/// π. Evaluated from the nearer sample, so it is exact at both sample times. With equal tags (no
/// rate can be formed) the nearer sample's rotation is returned.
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
    let log = small_scaled_axis(&increment);
    if !(dt != T::zero()) {
        // Equal tags: no rate can be formed; the nearer sample's rotation (rate zero).
        return if a.abs() <= b.abs() { s0.rotation } else { s1.rotation };
    }
    if a.abs() <= b.abs() {
        small_from_scaled_axis(log * (a / dt)) * s0.rotation
    } else {
        small_from_scaled_axis(log * (b / dt)) * s1.rotation
    }
}

/// The rotation at time `t` from the higher-order schemes' stencil of gyro samples (oldest
/// first, 2 to 4): the Lagrange polynomial through the rotation vectors
/// `φ_j = log(R_j R_k⁻¹)` relative to the stencil sample `k` nearest `t`, then
/// `R(t) = exp(Σ_j w_j(t) φ_j) · R_k`, with the weights `w_j` built on the actual tags.
///
/// For rotations about one fixed axis, `φ_j = (θ_j − θ_k)·a`, and this is exactly the 1-D
/// model's Lagrange propagation of the angle ([`propagate_stencil`](crate::propagate_stencil)).
/// The rotation between the reference and every other stencil sample must stay below π (the
/// logarithm takes the shortest rotation). Exact at every sample time. With two equal tags (no
/// polynomial can be formed) the nearest sample's rotation is returned; an empty stencil gives
/// the identity.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{propagate_rotation_stencil, GyroSample3};
/// use pseudonoise::Time;
/// // θ(t) = 0.1 t² about z, sampled at t = 0, 1, 2: the quadratic reproduces it at t = 2.5.
/// let axis = Vector3::z_axis();
/// let s: Vec<_> = (0..3)
///     .map(|k| {
///         let t = k as f64;
///         GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::from_axis_angle(&axis, 0.1 * t * t) }
///     })
///     .collect();
/// let r = propagate_rotation_stencil(&s, Time::new(2.5));
/// assert!((r.angle() - 0.625).abs() < 1e-14);
/// ```
pub fn propagate_rotation_stencil<T: Real>(stencil: &[GyroSample3<T>], t: Time<T>) -> UnitQuaternion<T> {
    let time = |s: &GyroSample3<T>| s.time;
    let Some(near) = nearest_in_stencil(stencil, time, t) else {
        return UnitQuaternion::identity();
    };
    let inverse = near.rotation.inverse();
    let mut phi = Vector3::zeros();
    for (j, sj) in stencil.iter().enumerate() {
        let Some(weight) = lagrange_weight(stencil, time, j, t) else {
            return near.rotation;
        };
        if sj.index != near.index {
            phi += small_scaled_axis(&(sj.rotation * inverse)) * weight;
        }
    }
    small_from_scaled_axis(phi) * near.rotation
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_rotation_series_agree_with_nalgebra() {
        // Both branches and both switch points, any direction and sign of w: the series must agree
        // with nalgebra's exact (atan2 / sin_cos) paths to a few ulps of the angle (the series'
        // truncation error is below 2⁻⁶⁰ relative, so what remains is rounding).
        let dirs =
            [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.3, -0.8, 0.52), Vector3::new(-0.1, 0.2, -0.97)];
        for d in dirs {
            let d = d.normalize();
            for k in 0..=400 {
                // Angles 0 … 0.024 rad: past the exp switch (|φ| = 2⁻⁶) and the log switch
                // (|φ| ≈ 2⁻⁹).
                let angle = k as f64 * 6e-5;
                let phi = d * angle;
                let tol = 4.0 * f64::EPSILON * angle.max(f64::MIN_POSITIVE);
                let (a, b) = (small_from_scaled_axis(phi), UnitQuaternion::from_scaled_axis(phi));
                assert!((a.coords - b.coords).amax() <= 4.0 * f64::EPSILON, "exp {angle}");
                assert!((a.norm() - 1.0).abs() <= 4.0 * f64::EPSILON);
                assert!((small_scaled_axis(&b) - b.scaled_axis()).amax() <= tol, "log {angle}");
                // The same rotation with w < 0.
                let neg = UnitQuaternion::new_unchecked(-b.into_inner());
                assert!((small_scaled_axis(&neg) - neg.scaled_axis()).amax() <= tol, "log− {angle}");
                assert!((small_scaled_axis(&neg) - phi).amax() <= tol + 4.0 * f64::EPSILON * angle);
            }
        }
        assert_eq!(small_scaled_axis(&UnitQuaternion::<f64>::identity()), Vector3::zeros());
        assert_eq!(small_from_scaled_axis(Vector3::<f64>::zeros()), UnitQuaternion::identity());
    }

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

    /// The stencil propagation about one fixed axis against the 1-D Lagrange propagation of the
    /// angle (`propagate_stencil`), for three- and four-sample stencils on unequal tags; and a
    /// constant-acceleration rotation about a fixed axis is reproduced exactly by the quadratic.
    #[test]
    fn stencil_single_axis_matches_1d() {
        use crate::sample::GyroSample;
        let axis = Vector3::new(0.3, -0.5, 0.81).normalize();
        let axis = nalgebra::Unit::new_unchecked(axis);
        let base = UnitQuaternion::from_euler_angles(0.2, 0.4, -0.9);
        let tags = [0.0, 0.9, 2.1, 3.0];
        let theta = |t: f64| 0.02 * (1.3 * t + 0.4).sin() + 0.003 * t * t;
        for n in [3usize, 4] {
            let s3: Vec<_> = (0..n)
                .map(|k| {
                    sample(k as i64, tags[k], UnitQuaternion::from_axis_angle(&axis, theta(tags[k])) * base)
                })
                .collect();
            let s1: Vec<_> = (0..n)
                .map(|k| GyroSample { index: k as i64, time: Time::new(tags[k]), angle: theta(tags[k]) })
                .collect();
            for t in [0.0, 0.4, 1.5, 2.1, 2.7, 3.4] {
                let r = propagate_rotation_stencil(&s3, Time::new(t));
                let expected =
                    UnitQuaternion::from_axis_angle(&axis, crate::propagate_stencil(&s1, Time::new(t)))
                        * base;
                assert!(r.angle_to(&expected) < 1e-15, "n={n} t={t}: {:e}", r.angle_to(&expected));
            }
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
