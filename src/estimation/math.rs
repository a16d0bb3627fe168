//! Shared numerics of both estimators and the streaming filter (no allocation).

use super::error::EstimationError;
use crate::error::Error;
use crate::real::Real;
use crate::three_axis::{GyroSample3, propagate_rotation};
use crate::time::Time;
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// Checks a caller's initial attitude: finite and of unit norm to `√ε` (then renormalised), as
/// the 3-axis constructors check theirs; a zero or far-from-unit quaternion would make every
/// estimate NaN.
#[cfg(feature = "alloc")]
pub(crate) fn initial_attitude<T: Real>(q: UnitQuaternion<T>) -> Result<UnitQuaternion<T>, EstimationError> {
    unit_quaternion("initial_attitude", q)
}

/// [`initial_attitude`]'s check for any named quaternion parameter.
pub(crate) fn unit_quaternion<T: Real>(
    parameter: &'static str,
    q: UnitQuaternion<T>,
) -> Result<UnitQuaternion<T>, EstimationError> {
    if let Some(&x) = q.coords.iter().find(|x| !x.finite()) {
        return Err(Error::NonFinite { parameter, value: x.as_f64() }.into());
    }
    let norm = q.quaternion().norm();
    let tol = T::epsilon().sqrt();
    if (norm - T::one()).abs() > tol {
        return Err(EstimationError::NonUnitQuaternion { parameter, norm: norm.as_f64() });
    }
    Ok(UnitQuaternion::new_normalize(q.into_inner()))
}

/// Bias-corrected gyro sample: `exp(b̂ (t_k − t_ref)) · R_k` (the gyro data model's inverse).
#[inline]
pub(crate) fn corrected<T: Real>(
    g: &GyroSample3<T>,
    gyro_epoch: Time<T>,
    bias: &Vector3<T>,
) -> GyroSample3<T> {
    let tau = g.time.since(gyro_epoch);
    GyroSample3 { rotation: UnitQuaternion::from_scaled_axis(bias * tau) * g.rotation, ..*g }
}

/// The propagated, bias-corrected gyro rotation `R̃(t)` between two raw samples.
#[inline]
pub(crate) fn corrected_rotation<T: Real>(
    s0: &GyroSample3<T>,
    s1: &GyroSample3<T>,
    t: Time<T>,
    gyro_epoch: Time<T>,
    bias: &Vector3<T>,
) -> UnitQuaternion<T> {
    propagate_rotation(&corrected(s0, gyro_epoch, bias), &corrected(s1, gyro_epoch, bias), t)
}

/// The first-order sensitivity `G` of `R̃(t)` to a bias error for the samples at `t0`, `t1`
/// and the fraction `u` (see `Problem::bias_sensitivity`).
#[inline]
pub(crate) fn bias_sensitivity<T: Real>(
    t0: Time<T>,
    t1: Time<T>,
    u: T,
    gyro_epoch: Time<T>,
    bias: &Vector3<T>,
) -> Matrix3<T> {
    let t0 = t0.since(gyro_epoch);
    let t1 = t1.since(gyro_epoch);
    left_jacobian(&(bias * t0)) * (t0 * (T::one() - u)) + left_jacobian(&(bias * t1)) * (t1 * u)
}

/// Focal-plane residuals (rad) of a measured direction `m` against a predicted tracker-frame
/// direction `v`, and their Jacobian rows in the tracker frame: `v → v + w × v` changes the
/// predicted angles by `h·w`, so the residuals change by `−h·w`.
#[inline]
pub(crate) fn focal_plane<T: Real>(m: &Vector3<T>, v: &Vector3<T>) -> ([T; 2], [Vector3<T>; 2]) {
    let (x, y, z) = (v.x, v.y, v.z);
    let rx = angle_difference(m.x, m.z, x, z);
    let ry = angle_difference(m.y, m.z, y, z);
    let nx = x * x + z * z;
    let ny = y * y + z * z;
    // One division for both reciprocals.
    let inv = T::one() / (nx * ny);
    let (ix, iy) = (ny * inv, nx * inv);
    let hx = Vector3::new(-x * y * ix, T::one(), -y * z * ix);
    let hy = Vector3::new(-T::one(), x * y * iy, x * z * iy);
    ([rx, ry], [hx, hy])
}

/// `atan2(a_m, z_m) − atan2(a_p, z_p)` reduced to `(−π, π]`, computed as the angle of the
/// "difference" direction, with the 3-axis residuals' small-angle `atan2` (one rule for both).
#[inline]
pub(crate) fn angle_difference<T: Real>(am: T, zm: T, ap: T, zp: T) -> T {
    crate::three_axis::small_atan2(am * zp - zm * ap, zm * zp + am * ap)
}

/// The cross-product matrix `[v×]`.
#[inline]
pub(crate) fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    Matrix3::new(T::zero(), -v.z, v.y, v.z, T::zero(), -v.x, -v.y, v.x, T::zero())
}

/// Left Jacobian of SO(3) for the active convention `exp(θ) = from_scaled_axis(θ)`:
/// `exp(θ + δ) ≈ exp(J(θ) δ) exp(θ)`, `J = I + (1 − cos φ)/φ² [θ×] + (φ − sin φ)/φ³ [θ×]²`.
pub(crate) fn left_jacobian<T: Real>(theta: &Vector3<T>) -> Matrix3<T> {
    let phi2 = theta.norm_squared();
    let k = skew(theta);
    let (a, b) = if phi2 < T::of(1e-8) {
        // Taylor series; the next terms are O(φ⁴) ≈ 1e-16 relative.
        (T::of(0.5) - phi2 / T::of(24.0), T::of(1.0 / 6.0) - phi2 / T::of(120.0))
    } else {
        let phi = phi2.sqrt();
        ((T::one() - phi.cos()) / phi2, (phi - phi.sin()) / (phi2 * phi))
    };
    Matrix3::identity() + k * a + k * k * b
}

/// One scalar measurement update of the error state, `z ≈ [hᵀ 0] x + v`, `var(v) = r`.
///
/// With `s = P [h; 0]`, `K = s / (hᵀ s_θ + r)`, the Joseph form
/// `P ← (I − K Hᵀ) P (I − K Hᵀ)ᵀ + K r Kᵀ` expands to `P − K sᵀ − s Kᵀ + (hᵀ s_θ + r) K Kᵀ`:
/// O(36) operations and no matrix inverse; the upper triangle is computed and mirrored, so `P`
/// stays exactly symmetric.
#[inline]
pub(crate) fn scalar_update<T: Real>(p: &mut Matrix6<T>, x: &mut Vector6<T>, h: &Vector3<T>, z: T, r: T) {
    let s: Vector6<T> = p.fixed_columns::<3>(0) * h;
    let hph = h.x * s[0] + h.y * s[1] + h.z * s[2];
    let denom = hph + r;
    if !(denom > T::zero() && denom.finite()) {
        // No information (infinite noise), or none to gain (zero prior and zero noise): K = 0.
        return;
    }
    let k = s / denom;
    let innovation = z - (h.x * x[0] + h.y * x[1] + h.z * x[2]);
    x.axpy(innovation, &k, T::one());
    for i in 0..6 {
        for j in i..6 {
            let v = p[(i, j)] + (denom * k[i] * k[j] - (k[i] * s[j] + s[i] * k[j]));
            p[(i, j)] = v;
            p[(j, i)] = v;
        }
    }
}
