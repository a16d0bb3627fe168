//! Arrays across the boundary beyond `lib.rs`'s float64 vectors: rows of float64 (N×K arrays,
//! C order), int64 vectors, and their conversion to and from the crate's types.

use pseudonoise::Time;
use pseudonoise::nalgebra::{Quaternion, UnitQuaternion, Vector3};
use pseudonoise::three_axis::StarResidual;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};

use crate::{Failure, float_array, floats, words};

/// Rows of `K` float64 from the bytes of a C-ordered N×K array.
pub(crate) fn rows<const K: usize>(name: &str, bytes: &[u8]) -> Result<Vec<[f64; K]>, Failure> {
    let flat = floats(name, bytes)?;
    if !flat.len().is_multiple_of(K) {
        return Err(format!("argument `{name}`: {} numbers are not rows of {K}", flat.len()));
    }
    Ok(flat
        .chunks_exact(K)
        .map(|c| {
            let mut r = [0.0; K];
            r.copy_from_slice(c);
            r
        })
        .collect())
}

/// Native-endian int64s from bytes.
pub(crate) fn ints(name: &str, bytes: &[u8]) -> Result<Vec<i64>, Failure> {
    words(name, "int64", bytes, i64::from_ne_bytes)
}

/// Non-negative ids (tracker, star) from int64s.
pub(crate) fn ids(name: &str, bytes: &[u8]) -> Result<Vec<usize>, Failure> {
    ints(name, bytes)?
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            usize::try_from(v).map_err(|_| format!("argument `{name}[{i}]` must not be negative, got {v}"))
        })
        .collect()
}

/// A bytearray of native-endian int64s.
pub(crate) fn int_array<'py>(
    py: Python<'py>,
    values: impl ExactSizeIterator<Item = i64>,
) -> PyResult<Bound<'py, PyByteArray>> {
    let n = values.len();
    PyByteArray::new_with(py, n * 8, |buf| {
        for (b, v) in buf.chunks_exact_mut(8).zip(values) {
            b.copy_from_slice(&v.to_ne_bytes());
        }
        Ok(())
    })
}

/// A bytearray of the rows, flattened (an N×K float64 array in C order).
pub(crate) fn row_array<'py, const K: usize>(
    py: Python<'py>,
    rows: &[[f64; K]],
) -> PyResult<Bound<'py, PyByteArray>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    float_array(py, &flat)
}

/// The components `[w, x, y, z]` of a quaternion (scalar first, nalgebra's convention).
pub(crate) fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = q.quaternion();
    [q.w, q.i, q.j, q.k]
}

/// A unit quaternion from `[w, x, y, z]`, checked: finite and of unit norm within 1e-6 (then
/// normalised); `what` names it in the message.
pub(crate) fn unit_quaternion(what: &str, q: [f64; 4]) -> Result<UnitQuaternion<f64>, Failure> {
    if !q.iter().all(|x| x.is_finite()) {
        return Err(format!("{what}: quaternion {q:?} is not finite"));
    }
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if (n - 1.0).abs() > 1e-6 {
        return Err(format!("{what}: quaternion {q:?} has norm {n}, not 1"));
    }
    Ok(UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])))
}

/// A finite 3-vector, `what` naming it in the message.
pub(crate) fn vector3(what: &str, v: [f64; 3]) -> Result<Vector3<f64>, Failure> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(format!("{what}: {v:?} is not finite"));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// Time tags as plain float64 seconds (the nearest `f64` of a compensated tag).
pub(crate) fn seconds(times: impl Iterator<Item = Time<f64>>) -> Vec<f64> {
    times.map(Time::value).collect()
}

/// Residual arrays into `out`: `time` (s), `tracker`, `star` (int64), `residual_arcsec` (N×2,
/// measured − predicted focal-plane angles) under `prefix`.
pub(crate) fn put_residuals<'py>(
    py: Python<'py>,
    out: &Bound<'py, PyDict>,
    prefix: &str,
    residuals: &[StarResidual<f64>],
) -> PyResult<()> {
    let time = seconds(residuals.iter().map(|r| r.observation.time));
    out.set_item(format!("{prefix}time"), float_array(py, &time)?)?;
    out.set_item(
        format!("{prefix}tracker"),
        int_array(py, residuals.iter().map(|r| r.observation.tracker as i64))?,
    )?;
    out.set_item(
        format!("{prefix}star"),
        int_array(py, residuals.iter().map(|r| r.observation.star as i64))?,
    )?;
    let res: Vec<[f64; 2]> = residuals.iter().map(|r| [r.residual_arcsec.x, r.residual_arcsec.y]).collect();
    out.set_item(format!("{prefix}residual_arcsec"), row_array(py, &res)?)?;
    Ok(())
}
