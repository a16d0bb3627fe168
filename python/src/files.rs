//! Reading and writing the telemetry CSV files (gyro, stars, attitude: `io::telemetry`) and CCSDS
//! AEM files (`io::aem`, versions 1.0 and 2.0) to and from arrays.
//!
//! Time tags cross as two float64 arrays, `time` (the nearest f64 of the compensated tag) and
//! `time_lo` (its remainder), so a file read and written again is the same, bit for bit.

use std::fs::File;
use std::io::BufReader;

use pseudonoise::Time;
use pseudonoise::io::{
    AemHeader, AemVersion, AttitudeRecord, Epoch, QuaternionType, TimeSystem, read_aem, read_attitude_csv,
    read_gyro_csv, read_stars_csv, rotation_increment, write_aem, write_attitude_csv, write_gyro_csv,
    write_stars_csv,
};
use pseudonoise::nalgebra::{Quaternion, Unit, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use crate::arrays::{int_array, row_array, rows, wxyz};
use crate::estimation::{StarArrays, gyro_samples, star_observations};
use crate::{Failure, float_array, floats, guarded, raise};

fn open(path: &str) -> Result<BufReader<File>, Failure> {
    File::open(path).map(BufReader::new).map_err(|e| format!("`{path}`: cannot open: {e}"))
}

/// Writes `bytes` to `path` once they are complete (nothing is written on a failure).
fn save(path: &str, bytes: &[u8]) -> Result<(), Failure> {
    std::fs::write(path, bytes).map_err(|e| format!("`{path}`: cannot write: {e}"))
}

fn times<'py>(py: Python<'py>, out: &Bound<'py, PyDict>, key: &str, t: &[Time<f64>]) -> PyResult<()> {
    out.set_item(key, float_array(py, &t.iter().map(|t| t.hi()).collect::<Vec<_>>())?)?;
    out.set_item(format!("{key}_lo"), float_array(py, &t.iter().map(|t| t.lo()).collect::<Vec<_>>())?)?;
    Ok(())
}

fn opt(b: &Option<Bound<'_, PyBytes>>) -> Option<Vec<u8>> {
    b.as_ref().map(|b| b.as_bytes().to_vec())
}

/// `io::read_gyro_csv`: `gyro_index`, `gyro_time`, `gyro_time_lo`, `gyro_rotation` (G×4,
/// w x y z) and `gyro_increment` (G×3, rad; NaN on the first row).
#[pyfunction]
pub(crate) fn read_gyro_csv_raw<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    let g = py
        .detach(|| guarded(|| read_gyro_csv(open(path)?).map_err(|e| format!("`{path}`: {e}"))))
        .map_err(raise)?;
    let d = PyDict::new(py);
    d.set_item("gyro_index", int_array(py, g.iter().map(|s| s.index))?)?;
    times(py, &d, "gyro_time", &g.iter().map(|s| s.time).collect::<Vec<_>>())?;
    d.set_item("gyro_rotation", row_array(py, &g.iter().map(|s| wxyz(&s.rotation)).collect::<Vec<_>>())?)?;
    let mut inc = vec![[f64::NAN; 3]; g.len()];
    for (k, w) in g.windows(2).enumerate() {
        let v = rotation_increment(&w[0].rotation, &w[1].rotation);
        inc[k + 1] = [v.x, v.y, v.z];
    }
    d.set_item("gyro_increment", row_array(py, &inc)?)?;
    Ok(d)
}

/// `io::write_gyro_csv` of the samples the arrays describe (as for `bls`).
#[pyfunction]
#[pyo3(signature = (path, gyro_time, gyro_time_lo, gyro_index, gyro_rotation, gyro_increment))]
pub(crate) fn write_gyro_csv_raw(
    py: Python<'_>,
    path: &str,
    gyro_time: Bound<'_, PyBytes>,
    gyro_time_lo: Option<Bound<'_, PyBytes>>,
    gyro_index: Option<Bound<'_, PyBytes>>,
    gyro_rotation: Option<Bound<'_, PyBytes>>,
    gyro_increment: Option<Bound<'_, PyBytes>>,
) -> PyResult<()> {
    let (t, lo, i, r, inc) = (
        gyro_time.as_bytes().to_vec(),
        opt(&gyro_time_lo),
        opt(&gyro_index),
        opt(&gyro_rotation),
        opt(&gyro_increment),
    );
    py.detach(|| {
        guarded(|| {
            let g = gyro_samples(i.as_deref(), &t, lo.as_deref(), r.as_deref(), inc.as_deref())?;
            let mut buf = Vec::new();
            write_gyro_csv(&mut buf, &g).map_err(|e| format!("`{path}`: {e}"))?;
            save(path, &buf)
        })
    })
    .map_err(raise)
}

/// `io::read_stars_csv` for `trackers` trackers: `star_time`, `star_time_lo`, `tracker`, `star`,
/// `measured` (N×3), `reference` (N×3).
#[pyfunction]
pub(crate) fn read_stars_csv_raw<'py>(
    py: Python<'py>,
    path: &str,
    trackers: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let o = py
        .detach(|| guarded(|| read_stars_csv(open(path)?, trackers).map_err(|e| format!("`{path}`: {e}"))))
        .map_err(raise)?;
    let d = PyDict::new(py);
    times(py, &d, "star_time", &o.iter().map(|o| o.time).collect::<Vec<_>>())?;
    d.set_item("tracker", int_array(py, o.iter().map(|o| o.tracker as i64))?)?;
    d.set_item("star", int_array(py, o.iter().map(|o| o.star as i64))?)?;
    let v = |u: &Unit<Vector3<f64>>| [u.x, u.y, u.z];
    d.set_item("measured", row_array(py, &o.iter().map(|o| v(&o.measured)).collect::<Vec<_>>())?)?;
    d.set_item("reference", row_array(py, &o.iter().map(|o| v(&o.reference)).collect::<Vec<_>>())?)?;
    Ok(d)
}

/// `io::write_stars_csv` of the observations the arrays describe, for `trackers` trackers.
#[pyfunction]
#[pyo3(signature = (path, trackers, star_time, star_time_lo, tracker, star, measured, reference))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_stars_csv_raw(
    py: Python<'_>,
    path: &str,
    trackers: usize,
    star_time: Bound<'_, PyBytes>,
    star_time_lo: Option<Bound<'_, PyBytes>>,
    tracker: Bound<'_, PyBytes>,
    star: Bound<'_, PyBytes>,
    measured: Bound<'_, PyBytes>,
    reference: Bound<'_, PyBytes>,
) -> PyResult<()> {
    let lo = opt(&star_time_lo);
    let a = StarArrays {
        time: star_time.as_bytes(),
        time_lo: lo.as_deref(),
        tracker: tracker.as_bytes(),
        star: star.as_bytes(),
        measured: measured.as_bytes(),
        reference: reference.as_bytes(),
    };
    let o = guarded(|| star_observations(&a, trackers)).map_err(raise)?;
    py.detach(|| {
        guarded(|| {
            let mut buf = Vec::new();
            write_stars_csv(&mut buf, &o, trackers).map_err(|e| format!("`{path}`: {e}"))?;
            save(path, &buf)
        })
    })
    .map_err(raise)
}

/// `(time, attitude)` records from the arrays (`attitude` N×4, w x y z, unchecked here: the
/// writers check each norm).
fn records(time: &[u8], time_lo: Option<&[u8]>, attitude: &[u8]) -> Result<Vec<AttitudeRecord>, Failure> {
    let hi = floats("time", time)?;
    let lo = match time_lo {
        Some(b) => floats("time_lo", b)?,
        None => vec![0.0; hi.len()],
    };
    let q = rows::<4>("attitude", attitude)?;
    if lo.len() != hi.len() || q.len() != hi.len() {
        return Err(format!(
            "arguments `time`, `time_lo` and `attitude` must have the same number of rows, got {}, {} and {}",
            hi.len(),
            lo.len(),
            q.len()
        ));
    }
    Ok(hi
        .iter()
        .zip(&lo)
        .zip(&q)
        .map(|((&h, &l), q)| {
            (Time::new(h).offset(l), Unit::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3])))
        })
        .collect())
}

/// `io::read_attitude_csv`: `time`, `time_lo`, `attitude` (N×4, GCI → body, w x y z).
#[pyfunction]
pub(crate) fn read_attitude_csv_raw<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    let r = py
        .detach(|| guarded(|| read_attitude_csv(open(path)?).map_err(|e| format!("`{path}`: {e}"))))
        .map_err(raise)?;
    let d = PyDict::new(py);
    times(py, &d, "time", &r.iter().map(|r| r.0).collect::<Vec<_>>())?;
    d.set_item("attitude", row_array(py, &r.iter().map(|r| wxyz(&r.1)).collect::<Vec<_>>())?)?;
    Ok(d)
}

/// `io::write_attitude_csv`.
#[pyfunction]
#[pyo3(signature = (path, time, time_lo, attitude))]
pub(crate) fn write_attitude_csv_raw(
    py: Python<'_>,
    path: &str,
    time: Bound<'_, PyBytes>,
    time_lo: Option<Bound<'_, PyBytes>>,
    attitude: Bound<'_, PyBytes>,
) -> PyResult<()> {
    let lo = opt(&time_lo);
    let r = guarded(|| records(time.as_bytes(), lo.as_deref(), attitude.as_bytes())).map_err(raise)?;
    py.detach(|| {
        guarded(|| {
            let mut buf = Vec::new();
            write_attitude_csv(&mut buf, r).map_err(|e| format!("`{path}`: {e}"))?;
            save(path, &buf)
        })
    })
    .map_err(raise)
}

fn system(name: &str) -> Result<TimeSystem, Failure> {
    TimeSystem::from_keyword(name)
        .ok_or_else(|| format!("argument `time_system` must be one of UTC, TAI, TT, GPS, TDB, got `{name}`"))
}

/// `io::read_aem`: per segment `(version, metadata pairs, comments, epochs as text, time since
/// the zero epoch (hi, lo), attitudes N×4 w x y z, zero epoch as text)`; `zero` is parsed in the
/// segment's time system (default: its first record).
#[pyfunction]
#[pyo3(signature = (path, zero))]
pub(crate) fn read_aem_raw<'py>(
    py: Python<'py>,
    path: &str,
    zero: Option<&str>,
) -> PyResult<Bound<'py, PyList>> {
    let segments = py
        .detach(|| guarded(|| read_aem(open(path)?).map_err(|e| format!("`{path}`: {e}"))))
        .map_err(raise)?;
    let out = PyList::empty(py);
    for s in &segments {
        let d = PyDict::new(py);
        d.set_item("version", if s.version == AemVersion::V1 { 1 } else { 2 })?;
        let meta = PyDict::new(py);
        for (k, v) in &s.metadata {
            meta.set_item(k, v)?;
        }
        d.set_item("metadata", meta)?;
        d.set_item("comments", s.comments.clone())?;
        let first = s
            .records
            .first()
            .map(|r| r.0)
            .ok_or_else(|| raise(format!("`{path}`: a segment without data")))?;
        let zero = match zero {
            None => first,
            Some(text) => {
                Epoch::parse_in(text, first.system()).map_err(|e| raise(format!("argument `zero`: {e}")))?
            }
        };
        d.set_item("zero", zero.to_string())?;
        d.set_item("epoch", s.records.iter().map(|r| r.0.to_string()).collect::<Vec<_>>())?;
        let t: Vec<Time<f64>> = s.records.iter().map(|r| r.0.time_since(&zero)).collect();
        times(py, &d, "time", &t)?;
        d.set_item("attitude", row_array(py, &s.records.iter().map(|r| wxyz(&r.1)).collect::<Vec<_>>())?)?;
        out.append(d)?;
    }
    Ok(out)
}

/// The text settings of an AEM header.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct AemSettings {
    epoch: String,
    time_system: String,
    version: u64,
    object_name: String,
    object_id: String,
    creation_date: Option<String>,
    originator: String,
    center_name: String,
    ref_frame_a: String,
    ref_frame_b: String,
    quaternion_type: String,
    comments: Vec<String>,
}

fn header(s: &AemSettings) -> Result<AemHeader, Failure> {
    let sys = system(&s.time_system)?;
    let epoch = Epoch::parse_in(&s.epoch, sys).map_err(|e| format!("argument `epoch`: {e}"))?;
    let created = match &s.creation_date {
        // CREATION_DATE is written in UTC.
        Some(c) => {
            Epoch::parse_in(c, TimeSystem::Utc).map_err(|e| format!("argument `creation_date`: {e}"))?
        }
        None => epoch,
    };
    let mut h = AemHeader::new(&s.object_name, &s.object_id, created, epoch);
    h.version = match s.version {
        1 => AemVersion::V1,
        2 => AemVersion::V2,
        v => return Err(format!("argument `version` must be 1 or 2, got {v}")),
    };
    h.quaternion_type = match s.quaternion_type.as_str() {
        "last" => QuaternionType::Last,
        "first" => QuaternionType::First,
        q => return Err(format!("argument `quaternion_type` must be `last` or `first`, got `{q}`")),
    };
    h.originator = s.originator.clone();
    h.center_name = s.center_name.clone();
    h.ref_frame_a = s.ref_frame_a.clone();
    h.ref_frame_b = s.ref_frame_b.clone();
    h.comments = s.comments.clone();
    Ok(h)
}

/// `io::write_aem` of the records (`time` seconds since `settings.epoch`).
#[pyfunction]
#[pyo3(signature = (path, time, time_lo, attitude, settings))]
pub(crate) fn write_aem_raw(
    py: Python<'_>,
    path: &str,
    time: Bound<'_, PyBytes>,
    time_lo: Option<Bound<'_, PyBytes>>,
    attitude: Bound<'_, PyBytes>,
    settings: AemSettings,
) -> PyResult<()> {
    let lo = opt(&time_lo);
    let r = guarded(|| records(time.as_bytes(), lo.as_deref(), attitude.as_bytes())).map_err(raise)?;
    py.detach(|| {
        guarded(|| {
            let h = header(&settings)?;
            let mut buf = Vec::new();
            write_aem(&mut buf, &h, r).map_err(|e| format!("`{path}`: {e}"))?;
            save(path, &buf)
        })
    })
    .map_err(raise)
}
