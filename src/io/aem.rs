//! CCSDS Attitude Ephemeris Message (AEM, KVN form, CCSDS 504.0-B-1) of a quaternion attitude
//! history: writer and a reader for the quaternion segments it writes.

use super::error::{FormatError, Position};
use super::text;
use crate::time::Time;
use core::fmt;
use nalgebra::{Quaternion, UnitQuaternion};
use std::io::{BufRead, Write};

/// Digits of the fraction of a second in written epochs: 9 (nanoseconds). An epoch written and
/// read back is within 0.5 ns of the time tag.
///
/// # Example
/// ```
/// use pseudonoise::io::{EPOCH_FRACTION_DIGITS, Epoch};
/// let e = Epoch::new(2026, 12, 14, 17, 0, 12.345678901234)?;
/// let text = e.to_string();
/// let (_, fraction) = text.split_once('.').ok_or("no fraction")?;
/// assert_eq!(fraction.len(), EPOCH_FRACTION_DIGITS);
/// assert_eq!(fraction, "345678901"); // rounded to the nearest nanosecond
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub const EPOCH_FRACTION_DIGITS: usize = 9;

const SECONDS_PER_DAY: i64 = 86_400;

/// An instant on a calendar with 86 400-second days (no leap seconds): whole seconds since
/// 1970-01-01T00:00:00 and a fraction in `[0, 1)`.
///
/// AEM epochs are written from an `Epoch` for `t = 0` plus the crate's time tags in seconds.
/// The arithmetic counts every day as 86 400 s, which is exact for the uniform time systems
/// (TAI, TT, GPS, TDB) and for UTC over a span without a leap second.
///
/// # Example
/// ```
/// use pseudonoise::io::Epoch;
/// let e = Epoch::new(2026, 12, 14, 17, 0, 0.0)?;
/// assert_eq!(e.to_string(), "2026-12-14T17:00:00.000000000");
/// let later = e.offset(pseudonoise::Time::new(90_000.25));
/// assert_eq!(later.to_string(), "2026-12-15T18:00:00.250000000");
/// assert_eq!(later.seconds_since(&e), 90_000.25);
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Epoch {
    seconds: i64,
    fraction: f64,
}

/// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The proleptic Gregorian date of a day count from 1970-01-01 (inverse of `days_from_civil`).
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (if m <= 2 { yoe + era * 400 + 1 } else { yoe + era * 400 }, m, d)
}

fn days_in_month(y: i64, m: i64) -> i64 {
    days_from_civil(if m == 12 { y + 1 } else { y }, if m == 12 { 1 } else { m + 1 }, 1)
        - days_from_civil(y, m, 1)
}

impl Epoch {
    /// The instant `year-month-day T hour:minute:second` (`second` in `[0, 60)`, may have a
    /// fraction), years 1 to 9999.
    ///
    /// # Errors
    /// [`FormatError::EpochOutOfRange`] naming the first field out of range (no file position:
    /// nothing was read).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{Epoch, FormatError};
    /// assert_eq!(Epoch::new(2024, 2, 29, 0, 0, 0.0)?.to_string(), "2024-02-29T00:00:00.000000000");
    /// // 2026 is not a leap year: February has days 1 to 28.
    /// assert_eq!(
    ///     Epoch::new(2026, 2, 29, 0, 0, 0.0),
    ///     Err(FormatError::EpochOutOfRange { field: "day", value: 29.0, min: 1.0, max: 29.0 })
    /// );
    /// assert!(Epoch::new(2026, 1, 1, 0, 0, 60.0).is_err()); // no leap seconds
    /// # Ok::<(), FormatError>(())
    /// ```
    pub fn new(
        year: i32,
        month: u32,
        day: u32,
        hour: u32,
        minute: u32,
        second: f64,
    ) -> Result<Self, FormatError> {
        let range = |field, value: f64, min: f64, max: f64| {
            // Written so that a NaN second is refused too.
            if value >= min && value < max {
                Ok(())
            } else {
                Err(FormatError::EpochOutOfRange { field, value, min, max })
            }
        };
        let (y, m, d) = (year as i64, month as i64, day as i64);
        range("year", f64::from(year), 1.0, 10_000.0)?;
        range("month", f64::from(month), 1.0, 13.0)?;
        range("day", f64::from(day), 1.0, (days_in_month(y, m) + 1) as f64)?;
        range("hour", f64::from(hour), 0.0, 24.0)?;
        range("minute", f64::from(minute), 0.0, 60.0)?;
        range("second", second, 0.0, 60.0)?;
        let whole = second.floor();
        let seconds = days_from_civil(y, m, d) * SECONDS_PER_DAY
            + hour as i64 * 3600
            + minute as i64 * 60
            + whole as i64;
        Ok(Self { seconds, fraction: second - whole })
    }

    /// Parses `YYYY-MM-DDThh:mm:ss[.fff…]` (the CCSDS calendar form; a trailing `Z` is accepted)
    /// found in field `field` at `at` of a file (the readers' entry; users call `str::parse`).
    ///
    /// # Errors
    /// [`FormatError::BadEpoch`] naming `field`, at `at`.
    pub(crate) fn parse(text: &str, field: &'static str, at: Position) -> Result<Self, FormatError> {
        let bad = || FormatError::BadEpoch { at, field, text: text.to_string() };
        let s = text.strip_suffix('Z').unwrap_or(text);
        let (date, time) = s.split_once('T').ok_or_else(bad)?;
        let d: Vec<&str> = date.split('-').collect();
        let t: Vec<&str> = time.split(':').collect();
        if d.len() != 3 || t.len() != 3 || d[0].len() != 4 || d[1].len() != 2 || d[2].len() != 2 {
            return Err(bad());
        }
        if t[0].len() != 2
            || t[1].len() != 2
            || t[2].len() < 2
            || !t[2].as_bytes()[..2].iter().all(u8::is_ascii_digit)
        {
            return Err(bad());
        }
        let int = |x: &str| -> Result<u32, FormatError> {
            if x.bytes().all(|b| b.is_ascii_digit()) { x.parse().map_err(|_| bad()) } else { Err(bad()) }
        };
        let second: f64 = if t[2].bytes().all(|b| b.is_ascii_digit() || b == b'.') {
            t[2].parse().map_err(|_| bad())?
        } else {
            return Err(bad());
        };
        Self::new(int(d[0])? as i32, int(d[1])?, int(d[2])?, int(t[0])?, int(t[1])?, second)
            .map_err(|_| bad())
    }

    /// This instant plus the time tag `t` (seconds, may be negative), carried out on the
    /// compensated time so that the fraction of a second is not lost to the size of `t`.
    /// Saturates (never panics) for offsets beyond ±2⁶³ s; [`write_aem`] refuses epochs outside
    /// years 1–9999.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// use pseudonoise::io::Epoch;
    /// let midnight = Epoch::new(2027, 1, 1, 0, 0, 0.0)?;
    /// assert_eq!(midnight.offset(Time::new(-0.25)).to_string(), "2026-12-31T23:59:59.750000000");
    /// // A microsecond survives an offset of 10⁹ s = 11 574 days + 6 400 s: the tag is compensated.
    /// let t = Time::new(1e9).offset(1e-6);
    /// assert_eq!(midnight.offset(t).to_string(), "2058-09-09T01:46:40.000001000");
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn offset(&self, t: Time<f64>) -> Self {
        let whole = t.hi().floor();
        let mut fraction = self.fraction + ((t.hi() - whole) + t.lo());
        let mut seconds = self.seconds.saturating_add(whole as i64);
        let carry = fraction.floor();
        fraction -= carry;
        seconds = seconds.saturating_add(carry as i64);
        if !(0.0..1.0).contains(&fraction) {
            // Rounding of a fraction just below 1 (or a non-finite `t`): the next whole second.
            fraction = 0.0;
            seconds = seconds.saturating_add(1);
        }
        Self { seconds, fraction }
    }

    /// `true` for instants in the years 1 to 9999 (the four-digit years of the CCSDS form).
    fn in_range(&self) -> bool {
        let lo = days_from_civil(1, 1, 1) * SECONDS_PER_DAY;
        let hi = days_from_civil(10_000, 1, 1) * SECONDS_PER_DAY;
        (lo..hi).contains(&self.seconds)
    }

    /// `self − earlier` in seconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::Epoch;
    /// let a = Epoch::new(2024, 2, 28, 12, 0, 0.0)?;
    /// let b = Epoch::new(2024, 3, 1, 12, 0, 0.5)?;
    /// assert_eq!(b.seconds_since(&a), 2.0 * 86_400.0 + 0.5); // 2024 has a 29 February
    /// assert_eq!(a.seconds_since(&b), -(2.0 * 86_400.0 + 0.5));
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn seconds_since(&self, earlier: &Epoch) -> f64 {
        self.seconds.saturating_sub(earlier.seconds) as f64 + (self.fraction - earlier.fraction)
    }

    /// The time tag (seconds since `zero`) of this instant, as a compensated [`Time`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// use pseudonoise::io::Epoch;
    /// let zero = Epoch::new(2026, 12, 14, 0, 0, 0.0)?;
    /// let t = Time::new(12_345.0).offset(0.125);
    /// // The inverse of `offset`.
    /// assert_eq!(zero.offset(t).time_since(&zero), t);
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn time_since(&self, zero: &Epoch) -> Time<f64> {
        Time::new(self.seconds.saturating_sub(zero.seconds) as f64).offset(self.fraction - zero.fraction)
    }
}

/// Parses `YYYY-MM-DDThh:mm:ss[.fff…]` (the CCSDS calendar form, UTC; a trailing `Z` is
/// accepted).
///
/// # Errors
/// [`FormatError::NotAnEpoch`] for any other text or an out-of-range field.
///
/// # Example
/// ```
/// use pseudonoise::io::{Epoch, FormatError};
/// let e: Epoch = "2026-12-14T17:00:00.5Z".parse()?;
/// assert_eq!(e, Epoch::new(2026, 12, 14, 17, 0, 0.5)?);
/// // The day-of-year form is refused.
/// let doy = "2026-348T17:00:00".parse::<Epoch>();
/// assert_eq!(doy, Err(FormatError::NotAnEpoch { text: "2026-348T17:00:00".into() }));
/// # Ok::<(), FormatError>(())
/// ```
impl core::str::FromStr for Epoch {
    type Err = FormatError;
    fn from_str(text: &str) -> Result<Self, FormatError> {
        Self::parse(text, "epoch", Position::Record(0))
            .map_err(|_| FormatError::NotAnEpoch { text: text.to_string() })
    }
}

impl fmt::Display for Epoch {
    /// `YYYY-MM-DDThh:mm:ss.fffffffff` with [`EPOCH_FRACTION_DIGITS`] digits, rounded to the
    /// nearest nanosecond.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let scale = 10i64.pow(EPOCH_FRACTION_DIGITS as u32);
        let mut frac = (self.fraction * scale as f64).round() as i64;
        let mut secs = self.seconds;
        if frac >= scale {
            frac -= scale;
            secs = secs.saturating_add(1);
        }
        let days = secs.div_euclid(SECONDS_PER_DAY);
        let sod = secs.rem_euclid(SECONDS_PER_DAY);
        let (y, m, d) = civil_from_days(days);
        write!(
            f,
            "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}.{frac:0width$}",
            sod / 3600,
            sod / 60 % 60,
            sod % 60,
            width = EPOCH_FRACTION_DIGITS
        )
    }
}

/// The CCSDS time systems this writer offers (the `TIME_SYSTEM` keyword).
///
/// # Example
/// ```
/// use nalgebra::UnitQuaternion;
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, Epoch, TimeSystem, write_aem};
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let mut header = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
/// header.time_system = TimeSystem::Tai;
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(0.0), UnitQuaternion::identity())])?;
/// assert!(String::from_utf8_lossy(&file).lines().any(|l| l == "TIME_SYSTEM = TAI"));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum TimeSystem {
    /// Coordinated Universal Time (the default).
    Utc,
    /// International Atomic Time.
    Tai,
    /// Terrestrial Time.
    Tt,
    /// GPS time.
    Gps,
    /// Barycentric Dynamical Time.
    Tdb,
}

impl TimeSystem {
    /// The keyword value.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::TimeSystem;
    /// assert_eq!(TimeSystem::Utc.as_str(), "UTC");
    /// assert_eq!(TimeSystem::Tdb.as_str(), "TDB");
    /// ```
    pub fn as_str(&self) -> &'static str {
        match self {
            TimeSystem::Utc => "UTC",
            TimeSystem::Tai => "TAI",
            TimeSystem::Tt => "TT",
            TimeSystem::Gps => "GPS",
            TimeSystem::Tdb => "TDB",
        }
    }
    fn parse(s: &str) -> Option<Self> {
        [TimeSystem::Utc, TimeSystem::Tai, TimeSystem::Tt, TimeSystem::Gps, TimeSystem::Tdb]
            .into_iter()
            .find(|t| t.as_str() == s)
    }
}

/// Where the scalar part goes on an AEM data line (`QUATERNION_TYPE`).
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
/// `REF_FRAME_B` the body frame (default `SC_BODY_1`), `ATTITUDE_DIR = A2B`. See
/// [`write_aem`] for the quaternion convention.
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
    /// `TIME_SYSTEM`.
    pub time_system: TimeSystem,
    /// `QUATERNION_TYPE`.
    pub quaternion_type: QuaternionType,
    /// The instant of the crate's `t = 0`: epochs are this plus the time tags.
    pub epoch: Epoch,
    /// `COMMENT` lines written after `CCSDS_AEM_VERS` (one per entry, no line breaks).
    pub comments: Vec<String>,
}

impl AemHeader {
    /// A header with the given object, creation date and `t = 0` epoch, and the defaults:
    /// originator `PSEUDONOISE`, centre `EARTH`, frames `EME2000` → `SC_BODY_1`, `UTC`, scalar
    /// last, no comment.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{AemHeader, Epoch, QuaternionType, TimeSystem};
    /// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
    /// let h = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
    /// assert_eq!((h.object_name.as_str(), h.object_id.as_str()), ("SIMSAT", "2026-000A"));
    /// assert_eq!((h.ref_frame_a.as_str(), h.ref_frame_b.as_str()), ("EME2000", "SC_BODY_1"));
    /// assert_eq!((h.time_system, h.quaternion_type), (TimeSystem::Utc, QuaternionType::Last));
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
            time_system: TimeSystem::Utc,
            quaternion_type: QuaternionType::Last,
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

/// Writes an AEM (KVN, `CCSDS_AEM_VERS = 1.0`) with one quaternion segment: the attitude `M(t)`
/// (GCI → body, passive) at each time tag `t` (seconds from [`AemHeader::epoch`]).
///
/// The data lines hold the epoch (`epoch + t`, see [`Epoch`]) and the quaternion
/// [`ccsds_components`] in the order of [`AemHeader::quaternion_type`], each number in the
/// shortest exponent form that parses back to the same `f64`; `START_TIME` and `STOP_TIME` are
/// the first and last epochs. A `COMMENT` in the metadata states the convention.
///
/// # Errors
/// [`FormatError::Empty`] without records; [`FormatError::OutOfOrder`] (field `EPOCH`, at the
/// record) for a time tag before the previous one; [`FormatError::NonFinite`] /
/// [`FormatError::NonUnitQuaternion`] for a bad record; [`FormatError::BadEpoch`] for an epoch
/// outside the years 1–9999; [`FormatError::BadText`] for a header
/// text value that is empty or not printable ASCII; [`FormatError::Io`].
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
        let epoch = header.epoch.offset(t);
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
    writeln!(out, "CCSDS_AEM_VERS = 1.0")?;
    for c in &header.comments {
        writeln!(out, "COMMENT {c}")?;
    }
    writeln!(out, "CREATION_DATE = {}", header.creation_date)?;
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
    writeln!(out, "ATTITUDE_DIR = A2B")?;
    writeln!(out, "TIME_SYSTEM = {}", header.time_system.as_str())?;
    writeln!(out, "START_TIME = {first}")?;
    writeln!(out, "STOP_TIME = {last}")?;
    writeln!(out, "ATTITUDE_TYPE = QUATERNION")?;
    let qt = match header.quaternion_type {
        QuaternionType::First => "FIRST",
        QuaternionType::Last => "LAST",
    };
    writeln!(out, "QUATERNION_TYPE = {qt}")?;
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
/// use pseudonoise::io::{AemHeader, AemSegment, Epoch, read_aem, write_aem};
/// let t0 = Epoch::new(2026, 1, 1, 0, 0, 0.0)?;
/// let m = |t: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -1e-4 * t);
/// let mut file = Vec::new();
/// write_aem(&mut file, &AemHeader::new("SIMSAT", "2026-000A", t0, t0), (0..3).map(|k| (Time::new(k as f64), m(k as f64))))?;
/// let segments: Vec<AemSegment> = read_aem(file.as_slice())?;
/// assert_eq!(segments.len(), 1);
/// assert_eq!(segments[0].records.len(), 3);
/// assert_eq!(segments[0].records[2], (t0.offset(Time::new(2.0)), m(2.0))); // bit for bit
/// assert_eq!(segments[0].get("START_TIME"), Some("2026-01-01T00:00:00.000000000"));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct AemSegment {
    /// Every metadata keyword and its value, in file order (comments excluded).
    pub metadata: Vec<(String, String)>,
    /// `(epoch, M)` per data line: `M` the attitude GCI → body in the crate's convention
    /// (converted from `A2B` or `B2A`, and from either `QUATERNION_TYPE`).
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

/// Metadata keywords of a quaternion segment that [`read_aem`] requires (504.0-B-1, table 4-3:
/// the mandatory ones and `QUATERNION_TYPE`, mandatory for quaternion data; `CENTER_NAME` is
/// optional there, and always written by [`write_aem`]).
const REQUIRED: [&str; 10] = [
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
];

/// Splits `KEY = VALUE`.
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once('=')?;
    Some((k.trim(), v.trim()))
}

/// Reads an AEM in KVN form with quaternion segments (as [`write_aem`] writes; version 1.0 or
/// 2.0 header line, comments and blank lines anywhere, one or more segments).
///
/// Checks: the version line first; `CREATION_DATE` and `ORIGINATOR` in the header; in each
/// segment the required metadata keywords (`OBJECT_NAME`, `OBJECT_ID`, `REF_FRAME_A`, `REF_FRAME_B`, `ATTITUDE_DIR` (`A2B` or `B2A`), `TIME_SYSTEM`,
/// `START_TIME`, `STOP_TIME`, `ATTITUDE_TYPE = QUATERNION`, `QUATERNION_TYPE`), each once;
/// data lines of an epoch and four numbers forming a unit quaternion, with epochs in
/// non-decreasing order inside `[START_TIME, STOP_TIME]`. Epochs must be in the calendar form
/// `YYYY-MM-DDThh:mm:ss[.f...]`; the day-of-year form `YYYY-DDDThh:mm:ss` is refused
/// ([`FormatError::BadEpoch`]).
///
/// # Errors
/// The first problem with its [`Position::Line`]: [`FormatError::Syntax`],
/// [`FormatError::MissingKeyword`], [`FormatError::Duplicate`] (a keyword repeated),
/// [`FormatError::Unsupported`], [`FormatError::BadEpoch`], [`FormatError::FieldCount`],
/// [`FormatError::BadNumber`], [`FormatError::NonFinite`], [`FormatError::NonUnitQuaternion`],
/// [`FormatError::OutOfOrder`]; [`FormatError::Empty`] for no segment or a segment without
/// data; [`FormatError::Io`].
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
    let mut header: Vec<(String, Position)> = Vec::new();
    let mut segments = Vec::new();
    let mut meta: Vec<(String, String, Position)> = Vec::new();
    let mut records: Vec<(Epoch, UnitQuaternion<f64>)> = Vec::new();
    let mut settings: Option<(bool, QuaternionType, Epoch, Epoch)> = None;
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
            continue;
        }
        match state {
            State::Version => match key_value(l) {
                Some(("CCSDS_AEM_VERS", "1.0" | "2.0")) => state = State::Header,
                Some(("CCSDS_AEM_VERS", v)) => {
                    return Err(FormatError::Unsupported {
                        at,
                        keyword: "CCSDS_AEM_VERS".into(),
                        value: v.into(),
                    });
                }
                _ => return Err(FormatError::Syntax { at, expected: "CCSDS_AEM_VERS = 1.0", found: raw }),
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
                state = State::Meta;
            }
            State::Header => match key_value(l) {
                Some((k @ ("CREATION_DATE" | "ORIGINATOR" | "MESSAGE_ID"), v)) => {
                    if let Some((_, previous)) = header.iter().find(|(h, _)| h == k) {
                        return Err(FormatError::Duplicate { at, previous: *previous });
                    }
                    if k == "CREATION_DATE" {
                        Epoch::parse(v, "CREATION_DATE", at)?;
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
                let get = |k: &str| meta.iter().find(|(m, _, _)| m == k).map(|(_, v, p)| (v.as_str(), *p));
                for k in REQUIRED {
                    if get(k).is_none() {
                        return Err(FormatError::MissingKeyword { at, keyword: k.into() });
                    }
                }
                let value = |k: &'static str| get(k).expect("required keywords were checked above");
                let unsupported = |k: &str, (v, p): (&str, Position)| FormatError::Unsupported {
                    at: p,
                    keyword: k.into(),
                    value: v.into(),
                };
                let a2b = match value("ATTITUDE_DIR") {
                    ("A2B", _) => true,
                    ("B2A", _) => false,
                    v => return Err(unsupported("ATTITUDE_DIR", v)),
                };
                if value("ATTITUDE_TYPE").0 != "QUATERNION" {
                    return Err(unsupported("ATTITUDE_TYPE", value("ATTITUDE_TYPE")));
                }
                let qt = match value("QUATERNION_TYPE") {
                    ("FIRST", _) => QuaternionType::First,
                    ("LAST", _) => QuaternionType::Last,
                    v => return Err(unsupported("QUATERNION_TYPE", v)),
                };
                if TimeSystem::parse(value("TIME_SYSTEM").0).is_none() {
                    return Err(unsupported("TIME_SYSTEM", value("TIME_SYSTEM")));
                }
                let (s, sp) = value("START_TIME");
                let start = Epoch::parse(s, "START_TIME", sp)?;
                let (s, sp) = value("STOP_TIME");
                let stop = Epoch::parse(s, "STOP_TIME", sp)?;
                settings = Some((a2b, qt, start, stop));
                state = State::AfterMeta;
            }
            State::Meta => match key_value(l) {
                Some((k, v))
                    if !k.is_empty()
                        && k.bytes().all(|b| b.is_ascii_uppercase() || b == b'_' || b.is_ascii_digit()) =>
                {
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
                    metadata: meta.iter().map(|(k, v, _)| (k.clone(), v.clone())).collect(),
                    records: core::mem::take(&mut records),
                });
                state = State::Between;
            }
            State::Data => {
                let (a2b, qt, start, stop) = settings.expect("DATA_START only follows a checked META_STOP");
                let f: Vec<&str> = l.split_whitespace().collect();
                if f.len() != 5 {
                    return Err(FormatError::FieldCount { at, expected: 5, found: f.len() });
                }
                let epoch = Epoch::parse(f[0], "EPOCH", at)?;
                let names = match qt {
                    QuaternionType::Last => ["Q1", "Q2", "Q3", "QC"],
                    QuaternionType::First => ["QC", "Q1", "Q2", "Q3"],
                };
                let mut v = [0.0; 4];
                for i in 0..4 {
                    v[i] = text::real(f[1 + i], names[i], at)?;
                }
                let q = match qt {
                    QuaternionType::Last => v,
                    QuaternionType::First => [v[1], v[2], v[3], v[0]],
                };
                // A2B: the components are those of `ccsds_components(M)`; B2A: of its inverse.
                let m = from_ccsds(q);
                let m = if a2b { m } else { m.conjugate() };
                let m = text::unit_quaternion(m, names[0], at)?;
                if let Some((p, _)) = records.last()
                    && epoch.seconds_since(p) < 0.0
                {
                    return Err(FormatError::OutOfOrder {
                        at,
                        field: "EPOCH",
                        value: epoch.seconds_since(&start),
                        previous: p.seconds_since(&start),
                    });
                }
                if epoch.seconds_since(&start) < 0.0 || stop.seconds_since(&epoch) < 0.0 {
                    return Err(FormatError::Syntax {
                        at,
                        expected: "an epoch within START_TIME..STOP_TIME",
                        found: raw,
                    });
                }
                records.push((epoch, m));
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
