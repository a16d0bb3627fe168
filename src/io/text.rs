//! Shared lexical helpers: lines, fields, numbers, unit vectors and quaternions.

use super::error::{FormatError, Position};
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use std::io::BufRead;

/// `√ε` for `f64` (1.49·10⁻⁸): the tolerance on the norm of unit vectors and quaternions, as in
/// the 3-axis model's constructors.
pub(crate) const UNIT_TOLERANCE: f64 = 1.490_116_119_384_765_6e-8;

/// The tolerance on the norm of an AEM data line's quaternion: AEMs are commonly printed to five
/// or six decimal places (the examples of CCSDS 504.0-B-1/-B-2 are), and rounding each of four
/// components to half a unit of the fifth decimal moves the norm by up to 4 × 5·10⁻⁶ = 2·10⁻⁵;
/// 10⁻⁴ admits that with a margin of five and still refuses a quaternion with a wrong component
/// (a typo changes the norm by far more). Such a quaternion is renormalised; the attitude it
/// names is then only as accurate as the file's digits (≈ 10⁻⁵ rad, 2″, for five decimals).
pub(crate) const AEM_UNIT_TOLERANCE: f64 = 1e-4;

/// Norm deviations up to this (a few ulps of 1) are rounding of an already normalised value:
/// such vectors are kept bit for bit instead of being renormalised, so round trips are exact.
const ROUNDING: f64 = 4.0 * f64::EPSILON;

/// The lines of a reader with their 1-based numbers, CR of CRLF removed.
pub(crate) fn lines<R: BufRead>(reader: R) -> impl Iterator<Item = Result<(usize, String), FormatError>> {
    reader.lines().enumerate().map(|(i, l)| {
        let mut l = l?;
        if l.ends_with('\r') {
            l.pop();
        }
        Ok((i + 1, l))
    })
}

/// Splits a CSV row into exactly `n` trimmed fields.
pub(crate) fn fields(line: &str, n: usize, at: Position) -> Result<Vec<&str>, FormatError> {
    let f: Vec<&str> = line.split(',').map(str::trim).collect();
    if f.len() != n {
        return Err(FormatError::FieldCount { at, expected: n, found: f.len() });
    }
    Ok(f)
}

/// A finite `f64`; an empty field is [`FormatError::Missing`].
pub(crate) fn real(text: &str, field: &'static str, at: Position) -> Result<f64, FormatError> {
    optional_real(text, field, at)?.ok_or(FormatError::Missing { at, field })
}

/// A finite `f64`, or `None` for an empty field.
pub(crate) fn optional_real(
    text: &str,
    field: &'static str,
    at: Position,
) -> Result<Option<f64>, FormatError> {
    if text.is_empty() {
        return Ok(None);
    }
    let value: f64 =
        text.parse().map_err(|_| FormatError::BadNumber { at, field, text: text.to_string() })?;
    if !value.is_finite() {
        return Err(FormatError::NonFinite { at, field, value });
    }
    Ok(Some(value))
}

/// A non-negative integer.
pub(crate) fn unsigned(text: &str, field: &'static str, at: Position) -> Result<u64, FormatError> {
    if text.is_empty() {
        return Err(FormatError::Missing { at, field });
    }
    text.parse().map_err(|_| FormatError::BadNumber { at, field, text: text.to_string() })
}

/// A signed integer.
pub(crate) fn signed(text: &str, field: &'static str, at: Position) -> Result<i64, FormatError> {
    if text.is_empty() {
        return Err(FormatError::Missing { at, field });
    }
    text.parse().map_err(|_| FormatError::BadNumber { at, field, text: text.to_string() })
}

/// Checks a finite value, naming the field.
pub(crate) fn check_finite(value: f64, field: &'static str, at: Position) -> Result<f64, FormatError> {
    if value.is_finite() { Ok(value) } else { Err(FormatError::NonFinite { at, field, value }) }
}

/// A unit vector: norm within [`UNIT_TOLERANCE`] of 1; kept bit for bit when already unit to
/// rounding, renormalised otherwise.
pub(crate) fn unit_vector(
    v: Vector3<f64>,
    field: &'static str,
    at: Position,
) -> Result<Unit<Vector3<f64>>, FormatError> {
    for &x in v.iter() {
        check_finite(x, field, at)?;
    }
    let norm = v.norm();
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(FormatError::NonUnitVector { at, field, norm });
    }
    Ok(if (norm - 1.0).abs() <= ROUNDING { Unit::new_unchecked(v) } else { Unit::new_normalize(v) })
}

/// A unit quaternion, as [`unit_vector`].
pub(crate) fn unit_quaternion(
    q: Quaternion<f64>,
    field: &'static str,
    at: Position,
) -> Result<UnitQuaternion<f64>, FormatError> {
    unit_quaternion_within(q, field, at, UNIT_TOLERANCE)
}

/// A quaternion of norm within `tolerance` of 1: kept bit for bit when unit to rounding,
/// renormalised otherwise.
pub(crate) fn unit_quaternion_within(
    q: Quaternion<f64>,
    field: &'static str,
    at: Position,
    tolerance: f64,
) -> Result<UnitQuaternion<f64>, FormatError> {
    for &x in q.coords.iter() {
        check_finite(x, field, at)?;
    }
    let norm = q.norm();
    if (norm - 1.0).abs() > tolerance {
        return Err(FormatError::NonUnitQuaternion { at, field, norm });
    }
    Ok(if (norm - 1.0).abs() <= ROUNDING {
        UnitQuaternion::new_unchecked(q)
    } else {
        UnitQuaternion::new_normalize(q)
    })
}

/// The shortest text that parses back to exactly `x` (Rust's `{:?}` for `f64`: digits as
/// needed, an exponent for very large or small magnitudes).
#[inline]
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}
