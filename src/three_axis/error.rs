//! Errors of the 3-axis model: bad geometry (vectors, alignments, catalogs) on top of the 1-D
//! model's parameter errors.

use crate::error::Error;
use crate::real::Real;
use crate::real::compact;
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};

/// What can go wrong when building a 3-axis model or asking it for residuals.
///
/// Geometry variants name the parameter (and, for catalogs, the star) at fault and carry the
/// offending value as `f64`. Everything the 1-D model can refuse (non-finite or non-positive
/// parameters, empty spans, missing gyro data) arrives wrapped in [`ThreeAxisError::Model`].
///
/// # Example
/// ```
/// use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{StarTracker, ThreeAxisError};
/// use pseudonoise::{Error, Schedule};
/// let deg = core::f64::consts::PI / 180.0;
/// let base = UnitQuaternion::identity();
/// // A star 10° off the boresight of a tracker whose field of view has a 5° half-angle.
/// let star = Unit::new_normalize(Vector3::new((10.0 * deg).tan(), 0.0, 1.0));
/// match StarTracker::new(Schedule::new(0.0, 1.0)?, Matrix3::identity(), 5.0 * deg, [star], &base) {
///     Err(ThreeAxisError::StarOutsideFieldOfView { star, angle, half_angle }) => {
///         assert_eq!((star, half_angle), (0, 5.0 * deg));
///         assert!((angle - 10.0 * deg).abs() < 1e-12);
///     }
///     other => panic!("expected StarOutsideFieldOfView, got {other:?}"),
/// }
/// // The 1-D model's refusals arrive wrapped in `Model`.
/// let bad = Schedule::new(0.0, -1.0).map_err(ThreeAxisError::from);
/// assert!(matches!(bad, Err(ThreeAxisError::Model(Error::NonPositive { parameter: "interval", .. }))));
/// # Ok::<(), ThreeAxisError>(())
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub enum ThreeAxisError {
    /// An error of the 1-D model's parameters, spans or schedules.
    #[error(transparent)]
    Model(#[from] Error),
    /// A vector that must be a unit vector has zero (or non-finite) length.
    #[error("`{parameter}` must be a non-zero finite vector, got norm {}", compact(.norm))]
    ZeroVector {
        /// The parameter's name.
        parameter: &'static str,
        /// The vector's Euclidean norm as given.
        norm: f64,
    },
    /// A vector that must be a unit vector is not, beyond the tolerance `√ε`.
    #[error("`{parameter}` must be a unit vector, got norm {}", compact(.norm))]
    NonUnitVector {
        /// The parameter's name.
        parameter: &'static str,
        /// The vector's Euclidean norm as given.
        norm: f64,
    },
    /// A quaternion that must be a unit quaternion is not, beyond the tolerance `√ε`.
    #[error("`{parameter}` must be a unit quaternion, got norm {}", compact(.norm))]
    NonUnitQuaternion {
        /// The parameter's name.
        parameter: &'static str,
        /// The quaternion's norm as given.
        norm: f64,
    },
    /// A matrix that must be a proper rotation is not orthonormal with determinant +1.
    #[error("`{parameter}` must be a rotation matrix: |MᵀM − I| = {}, det = {}", compact(.deviation), compact(.determinant))]
    NonOrthonormal {
        /// The parameter's name.
        parameter: &'static str,
        /// Largest absolute entry of `MᵀM − I`.
        deviation: f64,
        /// Determinant of the matrix.
        determinant: f64,
    },
    /// A field-of-view half-angle outside `(0, π/2)` radians.
    #[error("field-of-view half-angle must lie in (0, π/2) rad, got {}", compact(.half_angle))]
    FieldOfView {
        /// The half-angle given, radians.
        half_angle: f64,
    },
    /// A star tracker with an empty catalog.
    #[error("a star tracker needs at least one star")]
    NoStars,
    /// A catalog star that is not inside its tracker's field of view at the base attitude.
    #[error("star {star} lies {} rad from the boresight, outside the half-angle {} rad", compact(.angle), compact(.half_angle))]
    StarOutsideFieldOfView {
        /// Index of the star in the catalog.
        star: usize,
        /// Its angle from the boresight at the base attitude, radians.
        angle: f64,
        /// The tracker's field-of-view half-angle, radians.
        half_angle: f64,
    },
    /// A star-pattern spread that does not fit inside the field of view.
    #[error("star spread {} rad must be positive and below the half-angle {} rad", compact(.spread), compact(.half_angle))]
    SpreadTooWide {
        /// The spread given, radians.
        spread: f64,
        /// The field-of-view half-angle, radians.
        half_angle: f64,
    },
}

/// `√ε` of `T`: the tolerance for "unit" and "orthonormal" (1.5e-8 for `f64`, 3.5e-4 for `f32`),
/// loose enough for values typed with eight significant digits, tight enough that renormalising
/// changes a direction by less than a milliarcsecond in `f64`.
#[inline]
pub(crate) fn unit_tolerance<T: Real>() -> T {
    T::epsilon().sqrt()
}

/// Checks that `v` is a finite unit vector (within `√ε`) and returns it renormalised.
pub(crate) fn unit_vector<T: Real>(
    parameter: &'static str,
    v: Vector3<T>,
) -> Result<Unit<Vector3<T>>, ThreeAxisError> {
    let norm = v.norm();
    if !(norm.finite() && norm > T::zero()) {
        return Err(ThreeAxisError::ZeroVector { parameter, norm: norm.as_f64() });
    }
    if (norm - T::one()).abs() > unit_tolerance::<T>() {
        return Err(ThreeAxisError::NonUnitVector { parameter, norm: norm.as_f64() });
    }
    Ok(Unit::new_normalize(v))
}

/// Checks that `q` is a finite unit quaternion (within `√ε`) and returns it renormalised.
pub(crate) fn unit_quaternion<T: Real>(
    parameter: &'static str,
    q: UnitQuaternion<T>,
) -> Result<UnitQuaternion<T>, ThreeAxisError> {
    let norm = q.quaternion().norm();
    if !(norm.finite() && (norm - T::one()).abs() <= unit_tolerance::<T>()) {
        return Err(ThreeAxisError::NonUnitQuaternion { parameter, norm: norm.as_f64() });
    }
    Ok(UnitQuaternion::new_normalize(q.into_inner()))
}

/// Checks that `m` is a proper rotation matrix (orthonormal within `√ε`, determinant +1) and
/// returns it as a unit quaternion.
pub(crate) fn rotation_matrix<T: Real>(
    parameter: &'static str,
    m: Matrix3<T>,
) -> Result<UnitQuaternion<T>, ThreeAxisError> {
    let d = m.transpose() * m - Matrix3::identity();
    let deviation = d.iter().fold(T::zero(), |acc, x| if x.abs() > acc { x.abs() } else { acc });
    let determinant = m.determinant();
    let finite = m.iter().all(|x| x.finite());
    if !(finite && deviation <= unit_tolerance::<T>() && determinant > T::zero()) {
        return Err(ThreeAxisError::NonOrthonormal {
            parameter,
            deviation: if finite { deviation.as_f64() } else { f64::NAN },
            determinant: determinant.as_f64(),
        });
    }
    let r = nalgebra::Rotation3::from_matrix_unchecked(m);
    Ok(UnitQuaternion::from_rotation_matrix(&r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors() {
        assert!(matches!(
            unit_vector("v", Vector3::<f64>::zeros()),
            Err(ThreeAxisError::ZeroVector { parameter: "v", .. })
        ));
        assert!(matches!(
            unit_vector("v", Vector3::new(f64::NAN, 0.0, 1.0)),
            Err(ThreeAxisError::ZeroVector { .. })
        ));
        assert_eq!(
            unit_vector("v", Vector3::new(0.0_f64, 2.0, 0.0)),
            Err(ThreeAxisError::NonUnitVector { parameter: "v", norm: 2.0 })
        );
        assert!(unit_vector("v", Vector3::new(0.6_f64, 0.8, 0.0)).is_ok());
    }

    #[test]
    fn matrices() {
        assert!(rotation_matrix("m", Matrix3::<f64>::identity()).is_ok());
        // A reflection is orthonormal but not a rotation.
        let reflect = Matrix3::from_diagonal(&Vector3::new(1.0_f64, 1.0, -1.0));
        assert!(matches!(rotation_matrix("m", reflect), Err(ThreeAxisError::NonOrthonormal { .. })));
        let sheared = Matrix3::new(1.0_f64, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(matches!(rotation_matrix("m", sheared), Err(ThreeAxisError::NonOrthonormal { .. })));
        let mut nan = Matrix3::<f64>::identity();
        nan[(0, 1)] = f64::NAN;
        assert!(matches!(rotation_matrix("m", nan), Err(ThreeAxisError::NonOrthonormal { .. })));
    }
}
