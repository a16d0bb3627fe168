//! CCSDS Attitude Ephemeris Messages (AEM, KVN form) of a quaternion attitude history:
//! version 1.0 (CCSDS 504.0-B-1) and 2.0 (CCSDS 504.0-B-2), written and read.

use super::error::{FormatError, Position};
use super::text;
use super::time::{Epoch, TimeSystem};
use crate::time::Time;
use nalgebra::{Quaternion, UnitQuaternion};
use std::io::{BufRead, Write};

/// The AEM version (`CCSDS_AEM_VERS`): which standard's keyword rules a file follows.
///
/// - **1.0**, CCSDS 504.0-B-1: `ATTITUDE_DIR` (`A2B` or `B2A`) says which way the
///   quaternion rotates; `QUATERNION_TYPE` (`FIRST` or `LAST`) where its scalar `QC` goes.
/// - **2.0**, CCSDS 504.0-B-2: both keywords are gone. The quaternion always rotates
///   `REF_FRAME_A` into `REF_FRAME_B` (the direction is given by the order of the frames) and a
///   data line is always `epoch Q1 Q2 Q3 QC`, scalar last; the header may carry `MESSAGE_ID`,
///   and the metadata `ANGVEL_FRAME` instead of 1.0's `RATE_FRAME`.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, AemVersion, Epoch, read_aem, write_aem};
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let mut header = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
/// header.version = AemVersion::V2;
/// let m = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.1);
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(0.0), m)])?;
/// let text = String::from_utf8_lossy(&file);
/// assert!(text.starts_with("CCSDS_AEM_VERS = 2.0\n"));
/// assert!(!text.contains("ATTITUDE_DIR") && !text.contains("QUATERNION_TYPE"));
/// let segment = &read_aem(file.as_slice())?[0];
/// assert_eq!((segment.version, segment.records[0].1), (AemVersion::V2, m));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum AemVersion {
    /// `CCSDS_AEM_VERS = 1.0` (CCSDS 504.0-B-1), the default.
    #[default]
    V1,
    /// `CCSDS_AEM_VERS = 2.0` (CCSDS 504.0-B-2).
    V2,
}

impl AemVersion {
    /// The keyword value, `1.0` or `2.0`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::AemVersion;
    /// assert_eq!((AemVersion::V1.as_str(), AemVersion::V2.as_str()), ("1.0", "2.0"));
    /// ```
    pub fn as_str(&self) -> &'static str {
        match self {
            AemVersion::V1 => "1.0",
            AemVersion::V2 => "2.0",
        }
    }

    /// The metadata keywords this version defines for a segment (504.0-B-1 table 4-3,
    /// 504.0-B-2 table 4-3).
    fn metadata_keywords(&self) -> &'static [&'static str] {
        match self {
            AemVersion::V1 => &[
                "OBJECT_NAME",
                "OBJECT_ID",
                "CENTER_NAME",
                "REF_FRAME_A",
                "REF_FRAME_B",
                "ATTITUDE_DIR",
                "TIME_SYSTEM",
                "START_TIME",
                "USEABLE_START_TIME",
                "USEABLE_STOP_TIME",
                "STOP_TIME",
                "ATTITUDE_TYPE",
                "QUATERNION_TYPE",
                "EULER_ROT_SEQ",
                "RATE_FRAME",
                "INTERPOLATION_METHOD",
                "INTERPOLATION_DEGREE",
            ],
            AemVersion::V2 => &[
                "OBJECT_NAME",
                "OBJECT_ID",
                "CENTER_NAME",
                "REF_FRAME_A",
                "REF_FRAME_B",
                "TIME_SYSTEM",
                "START_TIME",
                "USEABLE_START_TIME",
                "USEABLE_STOP_TIME",
                "STOP_TIME",
                "ATTITUDE_TYPE",
                "EULER_ROT_SEQ",
                "ANGVEL_FRAME",
                "INTERPOLATION_METHOD",
                "INTERPOLATION_DEGREE",
            ],
        }
    }

    /// The metadata keywords a quaternion segment must have.
    fn required(&self) -> &'static [&'static str] {
        match self {
            // Table 4-3 of B-1: the mandatory keywords, and `QUATERNION_TYPE`, mandatory for
            // quaternion data (`CENTER_NAME` is optional, and always written by `write_aem`).
            AemVersion::V1 => &[
                "OBJECT_NAME",
                "OBJECT_ID",
                "REF_FRAME_A",
                "REF_FRAME_B",
                "ATTITUDE_DIR",
                "TIME_SYSTEM",
                "START_TIME",
                "STOP_TIME",
                "ATTITUDE_TYPE",
                "QUATERNION_TYPE",
            ],
            AemVersion::V2 => &[
                "OBJECT_NAME",
                "OBJECT_ID",
                "REF_FRAME_A",
                "REF_FRAME_B",
                "TIME_SYSTEM",
                "START_TIME",
                "STOP_TIME",
                "ATTITUDE_TYPE",
            ],
        }
    }
}

/// Where the scalar part goes on an AEM 1.0 data line (`QUATERNION_TYPE`; AEM 2.0 always puts
/// it last).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, Epoch, QuaternionType, ccsds_components, read_aem, write_aem};
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let mut header = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
/// header.quaternion_type = QuaternionType::First;
/// let m = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.1);
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(0.0), m)])?;
/// // Scalar first on the data line: `epoch QC Q1 Q2 Q3`.
/// let [_, _, _, qc] = ccsds_components(&m);
/// let text = String::from_utf8_lossy(&file);
/// assert!(text.contains(&format!("2026-01-01T00:00:00.000000000 {qc:e} ")));
/// assert_eq!(read_aem(file.as_slice())?[0].records[0].1, m); // either order reads back
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QuaternionType {
    /// `epoch QC Q1 Q2 Q3`.
    First,
    /// `epoch Q1 Q2 Q3 QC`.
    Last,
}

/// The header and metadata of one AEM with one quaternion segment.
///
/// Frames: `REF_FRAME_A` is the inertial frame the crate calls GCI (by default `EME2000`),
/// `REF_FRAME_B` the body frame (default `SC_BODY_1`); the quaternion rotates A into B
/// (`ATTITUDE_DIR = A2B` in version 1.0, the only direction of 2.0). See [`write_aem`] for the
/// quaternion convention.
///
/// # Example
/// ```
/// use nalgebra::UnitQuaternion;
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, Epoch, read_aem, write_aem};
/// let created = Epoch::new(2026, 12, 14, 17, 0, 0.0)?;
/// let t0 = Epoch::new(2026, 6, 1, 0, 0, 0.0)?;
/// let mut header = AemHeader::new("SIMSAT", "2026-000A", created, t0);
/// header.ref_frame_a = "ICRF".into();
/// header.comments.push("15 arcsec vibration at 1/6 Hz".into());
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(30.0), UnitQuaternion::identity())])?;
/// let segment = &read_aem(file.as_slice())?[0];
/// assert_eq!(segment.get("REF_FRAME_A"), Some("ICRF"));
/// // Epochs are the header's t = 0 plus the time tags.
/// assert_eq!(segment.records[0].0, t0.offset(Time::new(30.0)));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct AemHeader {
    /// `ORIGINATOR`.
    pub originator: String,
    /// `CREATION_DATE`.
    pub creation_date: Epoch,
    /// `OBJECT_NAME`.
    pub object_name: String,
    /// `OBJECT_ID` (for a real spacecraft the international designator, e.g. `1996-062A`).
    pub object_id: String,
    /// `CENTER_NAME`.
    pub center_name: String,
    /// `REF_FRAME_A`: the inertial frame (the crate's GCI).
    pub ref_frame_a: String,
    /// `REF_FRAME_B`: the body frame.
    pub ref_frame_b: String,
    /// `TIME_SYSTEM`: the epochs are written in this system ([`AemHeader::new`] takes the
    /// system of `epoch`; set another to have the same instants labelled in it).
    pub time_system: TimeSystem,
    /// `QUATERNION_TYPE` (version 1.0 only: 2.0 requires [`QuaternionType::Last`]).
    pub quaternion_type: QuaternionType,
    /// `CCSDS_AEM_VERS`.
    pub version: AemVersion,
    /// The instant of the crate's `t = 0`: epochs are this plus the time tags (seconds of its
    /// time system, leap seconds included for UTC).
    pub epoch: Epoch,
    /// `COMMENT` lines written after `CCSDS_AEM_VERS` (one per entry, no line breaks).
    pub comments: Vec<String>,
}

impl AemHeader {
    /// A header with the given object, creation date and `t = 0` epoch, and the defaults:
    /// originator `PSEUDONOISE`, centre `EARTH`, frames `EME2000` → `SC_BODY_1`, the time
    /// system of `epoch`, scalar last, version 1.0, no comment.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{AemHeader, AemVersion, Epoch, QuaternionType, TimeSystem};
    /// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
    /// let h = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
    /// assert_eq!((h.object_name.as_str(), h.object_id.as_str()), ("SIMSAT", "2026-000A"));
    /// assert_eq!((h.ref_frame_a.as_str(), h.ref_frame_b.as_str()), ("EME2000", "SC_BODY_1"));
    /// assert_eq!((h.time_system, h.quaternion_type), (TimeSystem::Utc, QuaternionType::Last));
    /// assert_eq!(h.version, AemVersion::V1);
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn new(object_name: &str, object_id: &str, creation_date: Epoch, epoch: Epoch) -> Self {
        Self {
            originator: "PSEUDONOISE".into(),
            creation_date,
            object_name: object_name.into(),
            object_id: object_id.into(),
            center_name: "EARTH".into(),
            ref_frame_a: "EME2000".into(),
            ref_frame_b: "SC_BODY_1".into(),
            time_system: epoch.system(),
            quaternion_type: QuaternionType::Last,
            version: AemVersion::V1,
            epoch,
            comments: Vec::new(),
        }
    }

    fn check(&self) -> Result<(), FormatError> {
        let ok = |s: &str| !s.trim().is_empty() && s.bytes().all(|b| (0x20..0x7f).contains(&b));
        for (field, v) in [
            ("ORIGINATOR", &self.originator),
            ("OBJECT_NAME", &self.object_name),
            ("OBJECT_ID", &self.object_id),
            ("CENTER_NAME", &self.center_name),
            ("REF_FRAME_A", &self.ref_frame_a),
            ("REF_FRAME_B", &self.ref_frame_b),
        ] {
            if !ok(v) {
                return Err(FormatError::BadText { field, value: v.clone() });
            }
        }
        for c in &self.comments {
            if !c.bytes().all(|b| (0x20..0x7f).contains(&b)) {
                return Err(FormatError::BadText { field: "COMMENT", value: c.clone() });
            }
        }
        if self.version == AemVersion::V2 && self.quaternion_type == QuaternionType::First {
            return Err(FormatError::NotInVersion {
                at: None,
                keyword: "QUATERNION_TYPE".into(),
                version: AemVersion::V2.as_str(),
            });
        }
        Ok(())
    }
}

/// A real number in KVN floating-point form: the shortest digits that parse back to the same
/// `f64`, always with a decimal point in the mantissa and an exponent (`-3.6e-5`, `1.0e0`).
fn kvn_real(x: f64) -> String {
    let s = format!("{x:e}");
    match s.split_once('e') {
        Some((m, e)) if !m.contains('.') => format!("{m}.0e{e}"),
        _ => s,
    }
}

/// The CCSDS quaternion components `(q1, q2, q3, qc)` of an attitude `M` (GCI → body, the
/// crate's nalgebra convention).
///
/// CCSDS (504.0-B-1, quaternion annex) writes the rotation of frame A into frame B by an angle
/// `φ` about a unit axis `e` as `q = (e sin(φ/2), cos(φ/2))`, whose direction-cosine matrix
/// `(qc² − |q|²) I + 2 q qᵀ − 2 qc [q×]` maps A coordinates to B coordinates. nalgebra's
/// quaternion of the same matrix is the active rotation by `−φ` about `e`, the conjugate. So
/// `(q1, q2, q3) = −(i, j, k)` and `qc = w` of the crate's quaternion — negations only, exact.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::io::ccsds_components;
/// // The body turned by +0.1 rad about x: M = from_axis_angle(x, −0.1) (docs/conventions.md).
/// let m = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -0.1);
/// // CCSDS: the frame rotation GCI → body by φ = +0.1 rad about x is (e sin(φ/2), cos(φ/2)).
/// let [q1, q2, q3, qc] = ccsds_components(&m);
/// assert!((q1 - 0.05_f64.sin()).abs() < 1e-16 && q2 == 0.0 && q3 == 0.0);
/// assert!((qc - 0.05_f64.cos()).abs() < 1e-16);
/// ```
pub fn ccsds_components(attitude: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = attitude.quaternion();
    [-q.i, -q.j, -q.k, q.w]
}

/// The attitude (GCI → body, nalgebra) of CCSDS `A2B` components `(q1, q2, q3, qc)`, without
/// normalisation: the inverse of [`ccsds_components`].
fn from_ccsds(q: [f64; 4]) -> Quaternion<f64> {
    Quaternion::new(q[3], -q[0], -q[1], -q[2])
}

/// Writes an AEM (KVN, `CCSDS_AEM_VERS` of [`AemHeader::version`]) with one quaternion segment:
/// the attitude `M(t)` (GCI → body, passive) at each time tag `t` (seconds from
/// [`AemHeader::epoch`]).
///
/// The data lines hold the epoch (`epoch + t`, see [`Epoch::offset`], labelled in
/// [`AemHeader::time_system`]) and the quaternion [`ccsds_components`], scalar last unless
/// version 1.0 with [`QuaternionType::First`], each number in the shortest exponent form that
/// parses back to the same `f64`; `START_TIME` and `STOP_TIME` are the first and last epochs,
/// `CREATION_DATE` is written in UTC. A `COMMENT` in the metadata states the convention.
/// Version 1.0 writes `ATTITUDE_DIR = A2B` and `QUATERNION_TYPE`; 2.0 has neither keyword.
///
/// # Errors
/// [`FormatError::Empty`] without records; [`FormatError::OutOfOrder`] (field `EPOCH`, at the
/// record) for a time tag before the previous one; [`FormatError::NonFinite`] /
/// [`FormatError::NonUnitQuaternion`] for a bad record; [`FormatError::BadEpoch`] for an epoch
/// outside the years 1–9999; [`FormatError::BadText`] for a header
/// text value that is empty or not printable ASCII; [`FormatError::NotInVersion`] for
/// [`QuaternionType::First`] in version 2.0; [`FormatError::Io`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::io::{read_aem, write_aem, AemHeader, Epoch};
/// use pseudonoise::Time;
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let header = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
/// // The body turned by +0.1 rad about x: M = from_axis_angle(x, −0.1).
/// let m = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -0.1);
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(0.0), m), (Time::new(2.0), m)])?;
/// let text = String::from_utf8(file.clone()).unwrap();
/// assert!(text.contains("ATTITUDE_DIR = A2B"));
/// // CCSDS: q = (e sin(φ/2), cos(φ/2)) for the frame rotation by φ = +0.1 rad about x.
/// assert!(text.contains(&format!("2026-01-01T00:00:02.000000000 {:e}", (0.05f64).sin())));
/// let back = read_aem(file.as_slice())?;
/// assert_eq!(back[0].records[1].1, m);
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
pub fn write_aem<W, I>(mut out: W, header: &AemHeader, records: I) -> Result<(), FormatError>
where
    W: Write,
    I: IntoIterator<Item = (Time<f64>, UnitQuaternion<f64>)>,
{
    header.check()?;
    let mut rows = Vec::new();
    let mut previous: Option<Time<f64>> = None;
    for (i, (t, q)) in records.into_iter().enumerate() {
        let at = Position::Record(i);
        text::check_finite(t.hi(), "EPOCH", at)?;
        text::check_finite(t.lo(), "EPOCH", at)?;
        let q = text::unit_quaternion(q.into_inner(), "Q1", at)?;
        if let Some(p) = previous
            && t.since(p) < 0.0
        {
            return Err(FormatError::OutOfOrder {
                at,
                field: "EPOCH",
                value: t.value(),
                previous: p.value(),
            });
        }
        previous = Some(t);
        let epoch = header.epoch.offset(t).to_system(header.time_system);
        if !epoch.in_range() {
            return Err(FormatError::BadEpoch {
                at,
                field: "EPOCH",
                text: format!("epoch + {} s", crate::real::Compact(t.value())),
            });
        }
        rows.push((epoch, ccsds_components(&q)));
    }
    let (first, last) = match (rows.first(), rows.last()) {
        (Some(f), Some(l)) => (f.0, l.0),
        _ => return Err(FormatError::Empty),
    };
    let v1 = header.version == AemVersion::V1;
    writeln!(out, "CCSDS_AEM_VERS = {}", header.version.as_str())?;
    for c in &header.comments {
        writeln!(out, "COMMENT {c}")?;
    }
    writeln!(out, "CREATION_DATE = {}", header.creation_date.to_system(TimeSystem::Utc))?;
    writeln!(out, "ORIGINATOR = {}", header.originator)?;
    writeln!(out)?;
    writeln!(out, "META_START")?;
    writeln!(out, "COMMENT Quaternion of the rotation from REF_FRAME_A (inertial) to REF_FRAME_B (body):")?;
    writeln!(
        out,
        "COMMENT q = (e sin(phi/2), cos(phi/2)); its direction-cosine matrix maps A to B coordinates."
    )?;
    writeln!(out, "OBJECT_NAME = {}", header.object_name)?;
    writeln!(out, "OBJECT_ID = {}", header.object_id)?;
    writeln!(out, "CENTER_NAME = {}", header.center_name)?;
    writeln!(out, "REF_FRAME_A = {}", header.ref_frame_a)?;
    writeln!(out, "REF_FRAME_B = {}", header.ref_frame_b)?;
    if v1 {
        writeln!(out, "ATTITUDE_DIR = A2B")?;
    }
    writeln!(out, "TIME_SYSTEM = {}", header.time_system.as_str())?;
    writeln!(out, "START_TIME = {first}")?;
    writeln!(out, "STOP_TIME = {last}")?;
    writeln!(out, "ATTITUDE_TYPE = QUATERNION")?;
    if v1 {
        let qt = match header.quaternion_type {
            QuaternionType::First => "FIRST",
            QuaternionType::Last => "LAST",
        };
        writeln!(out, "QUATERNION_TYPE = {qt}")?;
    }
    writeln!(out, "META_STOP")?;
    writeln!(out)?;
    writeln!(out, "DATA_START")?;
    for (e, q) in &rows {
        let [q1, q2, q3, qc] = q.map(kvn_real);
        match header.quaternion_type {
            QuaternionType::Last => writeln!(out, "{e} {q1} {q2} {q3} {qc}")?,
            QuaternionType::First => writeln!(out, "{e} {qc} {q1} {q2} {q3}")?,
        }
    }
    writeln!(out, "DATA_STOP")?;
    out.flush()?;
    Ok(())
}

/// One quaternion segment read back from an AEM.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, AemSegment, AemVersion, Epoch, read_aem, write_aem};
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let m = |t: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -1e-4 * t);
/// let mut file = Vec::new();
/// write_aem(&mut file, &AemHeader::new("SIMSAT", "2026-000A", t0, t0), (0..3).map(|k| (Time::new(k as f64), m(k as f64))))?;
/// let segments: Vec<AemSegment> = read_aem(file.as_slice())?;
/// assert_eq!(segments.len(), 1);
/// assert_eq!(segments[0].version, AemVersion::V1);
/// assert_eq!(segments[0].records.len(), 3);
/// assert_eq!(segments[0].records[2], (t0.offset(Time::new(2.0)), m(2.0))); // bit for bit
/// assert_eq!(segments[0].get("START_TIME"), Some("2026-01-01T00:00:00.000000000"));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct AemSegment {
    /// The file's `CCSDS_AEM_VERS`.
    pub version: AemVersion,
    /// Every metadata keyword and its value, in file order (comments excluded).
    pub metadata: Vec<(String, String)>,
    /// The text of the segment's `COMMENT` lines (metadata and data sections), in file order.
    pub comments: Vec<String>,
    /// `(epoch, M)` per data line: the epoch in the segment's `TIME_SYSTEM`, `M` the attitude
    /// GCI → body in the crate's convention (converted from the file's direction and quaternion
    /// order, see [`read_aem`]).
    pub records: Vec<(Epoch, UnitQuaternion<f64>)>,
}

impl AemSegment {
    /// The value of a metadata keyword.
    ///
    /// # Example
    /// ```
    /// use nalgebra::UnitQuaternion;
    /// use pseudonoise::Time;
    /// use pseudonoise::io::{AemHeader, Epoch, read_aem, write_aem};
    /// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
    /// let mut file = Vec::new();
    /// write_aem(&mut file, &AemHeader::new("SIMSAT", "2026-000A", t0, t0), [(Time::new(0.0), UnitQuaternion::identity())])?;
    /// let segment = &read_aem(file.as_slice())?[0];
    /// assert_eq!(segment.get("OBJECT_ID"), Some("2026-000A"));
    /// assert_eq!(segment.get("ATTITUDE_DIR"), Some("A2B"));
    /// assert_eq!(segment.get("NO_SUCH_KEYWORD"), None);
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn get(&self, keyword: &str) -> Option<&str> {
        self.metadata.iter().find(|(k, _)| k == keyword).map(|(_, v)| v.as_str())
    }
}

/// Splits `KEY = VALUE`.
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once('=')?;
    Some((k.trim(), v.trim()))
}

/// `true` for the spacecraft-body frames of the SANA registry that 504.0-B-1 annex A and
/// 504.0-B-2 annex B list for `REF_FRAME_A`/`REF_FRAME_B` (`SC_BODY_1`, `STARTRACKER_2`, …):
/// a base name, an underscore and a label.
fn is_body_frame(name: &str) -> bool {
    const BASES: [&str; 15] = [
        "ACC",
        "ACTUATOR",
        "AST",
        "CSS",
        "DSS",
        "ES",
        "GYRO",
        "IMU",
        "MTM",
        "RW",
        "SA",
        "SC_BODY",
        "SENSOR",
        "STARTRACKER",
        "TAM",
    ];
    BASES.iter().any(|b| {
        name.strip_prefix(b)
            .and_then(|rest| rest.strip_prefix('_'))
            .is_some_and(|label| !label.is_empty() && label.bytes().all(|c| c.is_ascii_alphanumeric()))
    })
}

/// What a checked `META_STOP` fixes for the data lines of a segment.
struct Settings {
    /// The data line's components are those of `ccsds_components(M)` (else of `M⁻¹`).
    external_to_body: bool,
    order: QuaternionType,
    system: TimeSystem,
    start: Epoch,
    stop: Epoch,
}

/// Reads an AEM in KVN form with quaternion segments, version 1.0 (CCSDS 504.0-B-1) or 2.0
/// (504.0-B-2) as `CCSDS_AEM_VERS` says; comments and blank lines anywhere, one or more
/// segments.
///
/// Checks: the version line first; `CREATION_DATE` and `ORIGINATOR` in the header (and
/// `MESSAGE_ID` only in 2.0); in each segment only the version's metadata keywords, each once,
/// with the required ones present — 1.0: `OBJECT_NAME`, `OBJECT_ID`, `REF_FRAME_A`,
/// `REF_FRAME_B`, `ATTITUDE_DIR` (`A2B` or `B2A`), `TIME_SYSTEM`, `START_TIME`, `STOP_TIME`,
/// `ATTITUDE_TYPE = QUATERNION`, `QUATERNION_TYPE` (`FIRST` or `LAST`); 2.0: the same without
/// `ATTITUDE_DIR` and `QUATERNION_TYPE`, which it refuses. `TIME_SYSTEM` is one of
/// [`TimeSystem`]; the epochs are read in it, in the calendar or the day-of-year form, with
/// `23:59:60` only at a UTC leap second. Data lines hold an epoch and four numbers forming a
/// unit quaternion, with epochs in non-decreasing order inside `[START_TIME, STOP_TIME]`.
///
/// Direction: the quaternion rotates `REF_FRAME_A` into `REF_FRAME_B` in 2.0 and with
/// `ATTITUDE_DIR = A2B`, B into A with `B2A`. The body frame is B, unless A is a
/// spacecraft-body frame name (`SC_BODY_1`, `STARTRACKER_1`, …) and B is not; the records are
/// converted to the attitude inertial → body either way.
///
/// Quaternions need unit norm within 10⁻⁴ (files printed to five decimal places, as the
/// standard's own examples are, pass) and are renormalised; the crate's own files are unit to
/// rounding and read back bit for bit.
///
/// # Errors
/// The first problem with its [`Position::Line`]: [`FormatError::Syntax`],
/// [`FormatError::MissingKeyword`], [`FormatError::Duplicate`] (a keyword repeated),
/// [`FormatError::NotInVersion`] (a keyword of the other version or of none),
/// [`FormatError::Unsupported`], [`FormatError::BadEpoch`], [`FormatError::NotALeapSecond`],
/// [`FormatError::FieldCount`], [`FormatError::BadNumber`], [`FormatError::NonFinite`],
/// [`FormatError::NonUnitQuaternion`], [`FormatError::OutOfOrder`]; [`FormatError::Empty`] for
/// no segment or a segment without data; [`FormatError::Io`].
///
/// # Example
/// ```
/// use nalgebra::UnitQuaternion;
/// use pseudonoise::io::{Epoch, FormatError, Position, read_aem};
/// // A hand-written file: scalar last, B2A (body → inertial), one data line.
/// let file = "CCSDS_AEM_VERS = 1.0
/// CREATION_DATE = 2026-12-14T00:00:00
/// ORIGINATOR = TEAM
/// META_START
/// OBJECT_NAME = SAT
/// OBJECT_ID = 2026-001A
/// REF_FRAME_A = EME2000
/// REF_FRAME_B = SC_BODY_1
/// ATTITUDE_DIR = B2A
/// TIME_SYSTEM = UTC
/// START_TIME = 2026-12-14T00:00:00
/// STOP_TIME = 2026-12-14T00:00:10
/// ATTITUDE_TYPE = QUATERNION
/// QUATERNION_TYPE = LAST
/// META_STOP
/// DATA_START
/// 2026-12-14T00:00:05 0.0 0.0 0.0 1.0
/// DATA_STOP
/// ";
/// let segments = read_aem(file.as_bytes())?;
/// let (epoch, m) = segments[0].records[0];
/// assert_eq!(epoch, Epoch::new(2026, 12, 14, 0, 0, 5.0)?);
/// assert_eq!(m, UnitQuaternion::identity());
/// // A quaternion that is not unit is refused at its line.
/// let bad = file.replace("0.0 0.0 0.0 1.0", "0.0 0.0 0.0 2.0");
/// assert!(matches!(read_aem(bad.as_bytes()), Err(FormatError::NonUnitQuaternion { at: Position::Line(17), .. })));
/// // AEM 2.0 has no ATTITUDE_DIR.
/// let v2 = file.replace("CCSDS_AEM_VERS = 1.0", "CCSDS_AEM_VERS = 2.0");
/// let err = read_aem(v2.as_bytes()).err().map(|e| e.to_string());
/// assert_eq!(err.as_deref(), Some("line 9: keyword `ATTITUDE_DIR` is not part of AEM 2.0"));
/// # Ok::<(), FormatError>(())
/// ```
pub fn read_aem<R: BufRead>(input: R) -> Result<Vec<AemSegment>, FormatError> {
    #[derive(PartialEq)]
    enum State {
        Version,
        Header,
        Between,
        Meta,
        AfterMeta,
        Data,
    }
    let mut state = State::Version;
    let mut version = AemVersion::V1;
    let mut header: Vec<(String, Position)> = Vec::new();
    let mut segments = Vec::new();
    let mut meta: Vec<(String, String, Position)> = Vec::new();
    let mut comments: Vec<String> = Vec::new();
    let mut records: Vec<(Epoch, UnitQuaternion<f64>)> = Vec::new();
    let mut settings: Option<Settings> = None;
    let mut last_line = 0;
    for line in text::lines(input) {
        let (n, raw) = line?;
        last_line = n;
        let at = Position::Line(n);
        let l = raw.trim();
        if l.is_empty() || l == "COMMENT" || l.starts_with("COMMENT ") {
            if state == State::Version && !l.is_empty() {
                return Err(FormatError::Syntax { at, expected: "CCSDS_AEM_VERS first", found: raw });
            }
            if matches!(state, State::Meta | State::AfterMeta | State::Data) && !l.is_empty() {
                comments.push(l["COMMENT".len()..].trim_start().to_string());
            }
            continue;
        }
        match state {
            State::Version => match key_value(l) {
                Some(("CCSDS_AEM_VERS", "1.0")) => state = State::Header,
                Some(("CCSDS_AEM_VERS", "2.0")) => {
                    version = AemVersion::V2;
                    state = State::Header;
                }
                Some(("CCSDS_AEM_VERS", v)) => {
                    return Err(FormatError::Unsupported {
                        at,
                        keyword: "CCSDS_AEM_VERS".into(),
                        value: v.into(),
                    });
                }
                _ => {
                    return Err(FormatError::Syntax {
                        at,
                        expected: "CCSDS_AEM_VERS = 1.0 or 2.0",
                        found: raw,
                    });
                }
            },
            State::Header | State::Between if l == "META_START" => {
                if state == State::Header {
                    for k in ["CREATION_DATE", "ORIGINATOR"] {
                        if !header.iter().any(|(h, _)| h == k) {
                            return Err(FormatError::MissingKeyword { at, keyword: k.into() });
                        }
                    }
                }
                meta.clear();
                comments.clear();
                state = State::Meta;
            }
            State::Header => match key_value(l) {
                Some(("MESSAGE_ID", _)) if version == AemVersion::V1 => {
                    return Err(FormatError::NotInVersion {
                        at: Some(at),
                        keyword: "MESSAGE_ID".into(),
                        version: version.as_str(),
                    });
                }
                Some((k @ ("CREATION_DATE" | "ORIGINATOR" | "MESSAGE_ID"), v)) => {
                    if let Some((_, previous)) = header.iter().find(|(h, _)| h == k) {
                        return Err(FormatError::Duplicate { at, previous: *previous });
                    }
                    if k == "CREATION_DATE" {
                        Epoch::parse(v, TimeSystem::Utc, "CREATION_DATE", Some(at))?;
                    }
                    header.push((k.to_string(), at));
                }
                _ => {
                    return Err(FormatError::Syntax {
                        at,
                        expected: "a header keyword or META_START",
                        found: raw,
                    });
                }
            },
            State::Between => {
                return Err(FormatError::Syntax {
                    at,
                    expected: "META_START or the end of the file",
                    found: raw,
                });
            }
            State::Meta if l == "META_STOP" => {
                settings = Some(check_metadata(&meta, version, at)?);
                state = State::AfterMeta;
            }
            State::Meta => match key_value(l) {
                Some((k, v))
                    if !k.is_empty()
                        && k.bytes().all(|b| b.is_ascii_uppercase() || b == b'_' || b.is_ascii_digit()) =>
                {
                    if !version.metadata_keywords().contains(&k) {
                        return Err(FormatError::NotInVersion {
                            at: Some(at),
                            keyword: k.into(),
                            version: version.as_str(),
                        });
                    }
                    if let Some((_, _, previous)) = meta.iter().find(|(m, _, _)| m == k) {
                        return Err(FormatError::Duplicate { at, previous: *previous });
                    }
                    meta.push((k.to_string(), v.to_string(), at));
                }
                _ => {
                    return Err(FormatError::Syntax {
                        at,
                        expected: "KEYWORD = value or META_STOP",
                        found: raw,
                    });
                }
            },
            State::AfterMeta if l == "DATA_START" => {
                records.clear();
                state = State::Data;
            }
            State::AfterMeta => return Err(FormatError::Syntax { at, expected: "DATA_START", found: raw }),
            State::Data if l == "DATA_STOP" => {
                if records.is_empty() {
                    return Err(FormatError::Empty);
                }
                segments.push(AemSegment {
                    version,
                    metadata: meta.iter().map(|(k, v, _)| (k.clone(), v.clone())).collect(),
                    comments: core::mem::take(&mut comments),
                    records: core::mem::take(&mut records),
                });
                state = State::Between;
            }
            State::Data => {
                let Some(s) = settings.as_ref() else {
                    return Err(FormatError::Syntax {
                        at,
                        expected: "META_STOP before the data",
                        found: raw,
                    });
                };
                records.push(data_line(l, s, records.last(), at)?);
            }
        }
    }
    let end = Position::Line(last_line + 1);
    match state {
        State::Between => Ok(segments),
        State::Version | State::Header => Err(FormatError::Empty),
        State::Meta => Err(FormatError::MissingKeyword { at: end, keyword: "META_STOP".into() }),
        State::AfterMeta => Err(FormatError::MissingKeyword { at: end, keyword: "DATA_START".into() }),
        State::Data => Err(FormatError::MissingKeyword { at: end, keyword: "DATA_STOP".into() }),
    }
}

/// The checks at `META_STOP` (at `at`) of a segment's metadata, and what they fix for its data.
fn check_metadata(
    meta: &[(String, String, Position)],
    version: AemVersion,
    at: Position,
) -> Result<Settings, FormatError> {
    let get = |k: &str| meta.iter().find(|(m, _, _)| m == k).map(|(_, v, p)| (v.as_str(), *p));
    let value = |k: &str| get(k).ok_or_else(|| FormatError::MissingKeyword { at, keyword: k.into() });
    for k in version.required() {
        value(k)?;
    }
    let unsupported = |k: &str, (v, p): (&str, Position)| FormatError::Unsupported {
        at: p,
        keyword: k.into(),
        value: v.into(),
    };
    // Version 1.0 says the direction; 2.0 always rotates A into B.
    let a2b = match version {
        AemVersion::V1 => match value("ATTITUDE_DIR")? {
            ("A2B", _) => true,
            ("B2A", _) => false,
            v => return Err(unsupported("ATTITUDE_DIR", v)),
        },
        AemVersion::V2 => true,
    };
    let body_is_a = is_body_frame(value("REF_FRAME_A")?.0) && !is_body_frame(value("REF_FRAME_B")?.0);
    if value("ATTITUDE_TYPE")?.0 != "QUATERNION" {
        return Err(unsupported("ATTITUDE_TYPE", value("ATTITUDE_TYPE")?));
    }
    let order = match version {
        AemVersion::V1 => match value("QUATERNION_TYPE")? {
            ("FIRST", _) => QuaternionType::First,
            ("LAST", _) => QuaternionType::Last,
            v => return Err(unsupported("QUATERNION_TYPE", v)),
        },
        AemVersion::V2 => QuaternionType::Last,
    };
    let (ts, tp) = value("TIME_SYSTEM")?;
    let system = TimeSystem::from_keyword(ts).ok_or_else(|| unsupported("TIME_SYSTEM", (ts, tp)))?;
    let epoch = |k: &'static str| -> Result<Epoch, FormatError> {
        let (text, p) = value(k)?;
        Epoch::parse(text, system, k, Some(p))
    };
    let start = epoch("START_TIME")?;
    let stop = epoch("STOP_TIME")?;
    for k in ["USEABLE_START_TIME", "USEABLE_STOP_TIME"] {
        if get(k).is_some() {
            epoch(k)?;
        }
    }
    Ok(Settings { external_to_body: a2b != body_is_a, order, system, start, stop })
}

/// One data line `l` (at `at`) of a segment with settings `s`, after the record `previous`.
fn data_line(
    l: &str,
    s: &Settings,
    previous: Option<&(Epoch, UnitQuaternion<f64>)>,
    at: Position,
) -> Result<(Epoch, UnitQuaternion<f64>), FormatError> {
    let f: Vec<&str> = l.split_whitespace().collect();
    if f.len() != 5 {
        return Err(FormatError::FieldCount { at, expected: 5, found: f.len() });
    }
    let epoch = Epoch::parse(f[0], s.system, "EPOCH", Some(at))?;
    let names = match s.order {
        QuaternionType::Last => ["Q1", "Q2", "Q3", "QC"],
        QuaternionType::First => ["QC", "Q1", "Q2", "Q3"],
    };
    let mut v = [0.0; 4];
    for i in 0..4 {
        v[i] = text::real(f[1 + i], names[i], at)?;
    }
    let q = match s.order {
        QuaternionType::Last => v,
        QuaternionType::First => [v[1], v[2], v[3], v[0]],
    };
    // External → body: the components are those of `ccsds_components(M)`; otherwise of M⁻¹.
    let m = from_ccsds(q);
    let m = if s.external_to_body { m } else { m.conjugate() };
    let m = text::unit_quaternion_within(m, names[0], at, text::AEM_UNIT_TOLERANCE)?;
    if let Some((p, _)) = previous
        && epoch.seconds_since(p) < 0.0
    {
        return Err(FormatError::OutOfOrder {
            at,
            field: "EPOCH",
            value: epoch.seconds_since(&s.start),
            previous: p.seconds_since(&s.start),
        });
    }
    if epoch.seconds_since(&s.start) < 0.0 || s.stop.seconds_since(&epoch) < 0.0 {
        return Err(FormatError::Syntax {
            at,
            expected: "an epoch within START_TIME..STOP_TIME",
            found: l.to_string(),
        });
    }
    Ok((epoch, m))
}
