//! Epochs of the CCSDS time systems: UTC with its leap seconds, TAI, TT, GPS and TDB.
//!
//! An [`Epoch`] is a calendar instant in one [`TimeSystem`]. Internally it is a count of that
//! system's seconds since its own label `1970-01-01T00:00:00` (whole seconds and a fraction in
//! `[0, 1)`), so that offsets by the crate's time tags are exact integer-plus-fraction
//! arithmetic. For UTC the count includes every leap second inserted since 1972, which makes it
//! uniform (it is TAI − 10 s): an offset across the end of 2016-12-31 passes through
//! `23:59:60`.
//!
//! The leap seconds are those of IERS Bulletin C (the table `LEAP_SECONDS`); the fixed offsets
//! are those of the definitions (TT = TAI + 32.184 s, IAU 1991 Resolution A4; GPS = TAI − 19 s,
//! IS-GPS-200 §3.3.4); TDB − TT is the series of Fairhead & Bretagnon (1990) as truncated in
//! USNO Circular 179 (Kaplan 2005), eq. 2.6, good to about 10 µs over 1600–2200.

use super::error::{FormatError, Position};
use crate::time::Time;
use core::fmt;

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

/// TAI − UTC (seconds) from the first day of `(year, month)` on, IERS Bulletin C (the
/// announcements 1–52, collected in the IERS file `Leap_Second.dat`). Each step is a positive leap
/// second `23:59:60` at the end of the previous day. Bulletin C 52 (July 2016) announced the last
/// one, at the end of 2016-12-31; none has been inserted since.
const LEAP_SECONDS: [(i64, i64, i64); 28] = [
    (1972, 1, 10),
    (1972, 7, 11),
    (1973, 1, 12),
    (1974, 1, 13),
    (1975, 1, 14),
    (1976, 1, 15),
    (1977, 1, 16),
    (1978, 1, 17),
    (1979, 1, 18),
    (1980, 1, 19),
    (1981, 7, 20),
    (1982, 7, 21),
    (1983, 7, 22),
    (1985, 7, 23),
    (1988, 1, 24),
    (1990, 1, 25),
    (1991, 1, 26),
    (1992, 7, 27),
    (1993, 7, 28),
    (1994, 7, 29),
    (1996, 1, 30),
    (1997, 7, 31),
    (1999, 1, 32),
    (2006, 1, 33),
    (2009, 1, 34),
    (2012, 7, 35),
    (2015, 7, 36),
    (2017, 1, 37),
];

/// TT − TAI, seconds (IAU 1991 Resolution A4, recommendation IV).
const TT_MINUS_TAI: f64 = 32.184;
/// TAI − GPS, seconds (IS-GPS-200: GPS time was UTC at 1980-01-06, when TAI − UTC was 19 s).
const TAI_MINUS_GPS: i64 = 19;

/// The CCSDS time systems of the `TIME_SYSTEM` keyword that [`Epoch`] handles.
///
/// # Example
/// ```
/// use nalgebra::UnitQuaternion;
/// use pseudonoise::Time;
/// use pseudonoise::io::{AemHeader, Epoch, TimeSystem, write_aem};
/// let t0 = Epoch::new_in(TimeSystem::Tai, 2026, 1, 1, 0, 0, 0.0)?;
/// let header = AemHeader::new("SIMSAT", "2026-000A", t0, t0);
/// assert_eq!(header.time_system, TimeSystem::Tai); // the time system of `t0`
/// let mut file = Vec::new();
/// write_aem(&mut file, &header, [(Time::new(0.0), UnitQuaternion::identity())])?;
/// assert!(String::from_utf8_lossy(&file).lines().any(|l| l == "TIME_SYSTEM = TAI"));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum TimeSystem {
    /// Coordinated Universal Time, with the leap seconds of IERS Bulletin C (the default).
    /// Before 1972 (no leap seconds yet, a different rate) it is taken as TAI − 10 s.
    Utc,
    /// International Atomic Time.
    Tai,
    /// Terrestrial Time, TAI + 32.184 s.
    Tt,
    /// GPS time, TAI − 19 s.
    Gps,
    /// Barycentric Dynamical Time: TT plus the periodic terms of USNO Circular 179 eq. 2.6
    /// (at most 1.7 ms), good to about 10 µs.
    Tdb,
}

impl TimeSystem {
    /// Every time system, in the order of the enum.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::TimeSystem;
    /// let names: Vec<&str> = TimeSystem::ALL.iter().map(TimeSystem::as_str).collect();
    /// assert_eq!(names, ["UTC", "TAI", "TT", "GPS", "TDB"]);
    /// ```
    pub const ALL: [TimeSystem; 5] =
        [TimeSystem::Utc, TimeSystem::Tai, TimeSystem::Tt, TimeSystem::Gps, TimeSystem::Tdb];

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
}

impl TimeSystem {
    /// The time system of a `TIME_SYSTEM` value (`UTC`, `TAI`, `TT`, `GPS`, `TDB`, upper case):
    /// the inverse of [`as_str`](Self::as_str); `None` for any other text.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::TimeSystem;
    /// assert_eq!(TimeSystem::from_keyword("GPS"), Some(TimeSystem::Gps));
    /// assert_eq!(TimeSystem::from_keyword("TCB"), None);
    /// ```
    pub fn from_keyword(s: &str) -> Option<Self> {
        TimeSystem::ALL.into_iter().find(|t| t.as_str() == s)
    }
}

impl fmt::Display for TimeSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's `days_from_civil`).
pub(crate) const fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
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

fn days_in_year(y: i64) -> i64 {
    days_from_civil(y + 1, 1, 1) - days_from_civil(y, 1, 1)
}

/// Leap seconds inserted before the start of `day` (days since 1970-01-01): TAI − UTC − 10 s.
fn leaps_before(day: i64) -> i64 {
    LEAP_SECONDS
        .iter()
        .rev()
        .find(|&&(y, m, _)| days_from_civil(y, m, 1) <= day)
        .map_or(0, |&(_, _, dat)| dat - 10)
}

/// `true` when the UTC day `day` (days since 1970-01-01) ends with a leap second `23:59:60`.
fn ends_with_leap_second(day: i64) -> bool {
    leaps_before(day + 1) > leaps_before(day)
}

/// TAI − UTC in seconds at the start of a UTC calendar day (10 s before 1972, IERS Bulletin C
/// after): the offset the leap-second table gives, for tests and users.
///
/// # Example
/// ```
/// use pseudonoise::io::tai_minus_utc;
/// assert_eq!(tai_minus_utc(2016, 12, 31), Some(36));
/// assert_eq!(tai_minus_utc(2017, 1, 1), Some(37));
/// assert_eq!(tai_minus_utc(2017, 2, 30), None); // not a date
/// ```
pub fn tai_minus_utc(year: i32, month: u32, day: u32) -> Option<i64> {
    let (y, m, d) = (i64::from(year), i64::from(month), i64::from(day));
    if !(1..=12).contains(&m) || d < 1 || d > days_in_month(y, m) {
        return None;
    }
    Some(10 + leaps_before(days_from_civil(y, m, d)))
}

/// TDB − TT in seconds at the TT instant `tt_seconds` (seconds since 1970-01-01T00:00:00 TT):
/// USNO Circular 179 (Kaplan 2005) eq. 2.6, `T` in Julian centuries of TT from J2000.0.
fn tdb_minus_tt(tt_seconds: f64) -> f64 {
    // J2000.0 = 2000-01-01T12:00:00 TT = 10 957.5 days after 1970-01-01T00:00:00 TT.
    let t = (tt_seconds - 946_728_000.0) / (36_525.0 * 86_400.0);
    0.001_657 * (628.307_6 * t + 6.240_1).sin()
        + 0.000_022 * (575.338_5 * t + 4.297_0).sin()
        + 0.000_014 * (1_256.615_2 * t + 6.196_9).sin()
        + 0.000_005 * (606.977_7 * t + 4.021_2).sin()
        + 0.000_005 * (52.969_1 * t + 0.444_4).sin()
        + 0.000_002 * (21.329_9 * t + 5.543_1).sin()
        + 0.000_010 * t * (628.307_6 * t + 4.249_0).sin()
}

/// An instant, written as a calendar date and time of day in one [`TimeSystem`].
///
/// AEM epochs are written from an `Epoch` for `t = 0` plus the crate's time tags in seconds of
/// the epoch's own time system (SI seconds for UTC, whose leap seconds are counted:
/// `2016-12-31T23:59:59 UTC` plus 2 s is `2017-01-01T00:00:00`, one second after
/// `2016-12-31T23:59:60`). The seconds of TAI, TT, GPS and TDB labels are uniform, 86 400 per
/// day.
///
/// Equality is that of the time system and the label. Two epochs of one time system are
/// ordered; epochs of different systems are not ordered (`partial_cmp` is `None`): convert one
/// with [`to_system`](Self::to_system) first. [`seconds_since`](Self::seconds_since) and
/// [`time_since`](Self::time_since) convert as needed.
///
/// # Example
/// ```
/// use pseudonoise::io::{Epoch, TimeSystem};
/// let e = Epoch::new(2026, 12, 14, 17, 0, 0.0)?; // UTC
/// assert_eq!(e.to_string(), "2026-12-14T17:00:00.000000000");
/// let later = e.offset(pseudonoise::Time::new(90_000.25));
/// assert_eq!(later.to_string(), "2026-12-15T18:00:00.250000000");
/// assert_eq!(later.seconds_since(&e), 90_000.25);
/// // The same instant in TAI: 37 s later on the label since 2017 (IERS Bulletin C).
/// assert_eq!(e.to_system(TimeSystem::Tai).to_string(), "2026-12-14T17:00:37.000000000");
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Epoch {
    system: TimeSystem,
    /// Whole seconds of `system` since its label 1970-01-01T00:00:00, leap seconds included
    /// for UTC.
    seconds: i64,
    /// In `[0, 1)`.
    fraction: f64,
}

impl PartialOrd for Epoch {
    fn partial_cmp(&self, other: &Self) -> Option<core::cmp::Ordering> {
        if self.system != other.system {
            return None;
        }
        match self.seconds.cmp(&other.seconds) {
            core::cmp::Ordering::Equal => self.fraction.partial_cmp(&other.fraction),
            o => Some(o),
        }
    }
}

impl Epoch {
    /// The UTC instant `year-month-day T hour:minute:second` (`second` in `[0, 60)`, or in
    /// `[60, 61)` at `23:59` of a day that ends with a leap second), years 1 to 9999. The same
    /// as [`new_in`](Self::new_in) with [`TimeSystem::Utc`].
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
    /// // A leap second ended 2016-12-31 (IERS Bulletin C 52); none ended 2025-12-31.
    /// assert_eq!(Epoch::new(2016, 12, 31, 23, 59, 60.5)?.to_string(), "2016-12-31T23:59:60.500000000");
    /// assert!(Epoch::new(2025, 12, 31, 23, 59, 60.0).is_err());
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
        Self::new_in(TimeSystem::Utc, year, month, day, hour, minute, second)
    }

    /// The instant `year-month-day T hour:minute:second` of `system`, as [`new`](Self::new).
    /// A second in `[60, 61)` exists only in UTC, at `23:59` of a day that ends with a leap
    /// second.
    ///
    /// # Errors
    /// [`FormatError::EpochOutOfRange`] naming the first field out of range; the range of
    /// `second` is `[0, 61)` at a leap second and `[0, 60)` otherwise.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{Epoch, FormatError, TimeSystem};
    /// let tt = Epoch::new_in(TimeSystem::Tt, 2000, 1, 1, 12, 0, 0.0)?; // J2000.0
    /// assert_eq!(tt.system(), TimeSystem::Tt);
    /// assert_eq!(tt.to_system(TimeSystem::Tai).to_string(), "2000-01-01T11:59:27.816000000");
    /// // TAI has no leap seconds.
    /// assert_eq!(
    ///     Epoch::new_in(TimeSystem::Tai, 2016, 12, 31, 23, 59, 60.0),
    ///     Err(FormatError::EpochOutOfRange { field: "second", value: 60.0, min: 0.0, max: 60.0 })
    /// );
    /// # Ok::<(), FormatError>(())
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn new_in(
        system: TimeSystem,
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
        let (y, m, d) = (i64::from(year), i64::from(month), i64::from(day));
        range("year", f64::from(year), 1.0, 10_000.0)?;
        range("month", f64::from(month), 1.0, 13.0)?;
        range("day", f64::from(day), 1.0, (days_in_month(y, m) + 1) as f64)?;
        range("hour", f64::from(hour), 0.0, 24.0)?;
        range("minute", f64::from(minute), 0.0, 60.0)?;
        let days = days_from_civil(y, m, d);
        let leap = system == TimeSystem::Utc && hour == 23 && minute == 59 && ends_with_leap_second(days);
        range("second", second, 0.0, if leap { 61.0 } else { 60.0 })?;
        Ok(Self::from_label(system, days, i64::from(hour) * 3600 + i64::from(minute) * 60, second))
    }

    /// The epoch of a label: `days` since 1970-01-01, `sod` whole seconds of the day before the
    /// minute's `second` (checked by the caller, may be up to 61 at a leap second).
    fn from_label(system: TimeSystem, days: i64, sod: i64, second: f64) -> Self {
        let whole = second.floor();
        let label = days * SECONDS_PER_DAY + sod + whole as i64;
        let seconds = if system == TimeSystem::Utc { label + leaps_before(days) } else { label };
        Self { system, seconds, fraction: second - whole }
    }

    /// The time system of the label.
    pub fn system(&self) -> TimeSystem {
        self.system
    }

    /// Parses an epoch of `system` in either CCSDS form: calendar `YYYY-MM-DDThh:mm:ss[.f…]` or
    /// day of year `YYYY-DDDThh:mm:ss[.f…]` (a trailing `Z` is accepted). A second of 60 is
    /// accepted only at a UTC leap second.
    ///
    /// # Errors
    /// [`FormatError::NotALeapSecond`] (no position, field `epoch`) for `23:59:60` where there is
    /// no leap second; [`FormatError::NotAnEpoch`] for any other text or an out-of-range field.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{Epoch, FormatError, TimeSystem};
    /// let gps = Epoch::parse_in("2017-001T00:00:00", TimeSystem::Gps)?;
    /// assert_eq!(gps, Epoch::new_in(TimeSystem::Gps, 2017, 1, 1, 0, 0, 0.0)?);
    /// assert!(matches!(
    ///     Epoch::parse_in("2017-12-31T23:59:60", TimeSystem::Utc),
    ///     Err(FormatError::NotALeapSecond { .. })
    /// ));
    /// # Ok::<(), FormatError>(())
    /// ```
    pub fn parse_in(text: &str, system: TimeSystem) -> Result<Self, FormatError> {
        Self::parse(text, system, "epoch", None)
    }

    /// Parses an epoch found in field `field` at `at` of a file (the readers' entry).
    ///
    /// # Errors
    /// [`FormatError::NotALeapSecond`] or, with a position, [`FormatError::BadEpoch`] naming
    /// `field` at `at`; without one [`FormatError::NotAnEpoch`].
    pub(crate) fn parse(
        text: &str,
        system: TimeSystem,
        field: &'static str,
        at: Option<Position>,
    ) -> Result<Self, FormatError> {
        let bad = || match at {
            Some(at) => FormatError::BadEpoch { at, field, text: text.to_string() },
            None => FormatError::NotAnEpoch { text: text.to_string() },
        };
        let digits = |x: &str, n: usize| x.len() == n && x.bytes().all(|b| b.is_ascii_digit());
        let int = |x: &str| -> Result<u32, FormatError> { x.parse().map_err(|_| bad()) };
        let s = text.strip_suffix('Z').unwrap_or(text);
        let (date, time) = s.split_once('T').ok_or_else(bad)?;
        let t: Vec<&str> = time.split(':').collect();
        if t.len() != 3 || !digits(t[0], 2) || !digits(t[1], 2) {
            return Err(bad());
        }
        let (whole, frac) = t[2].split_once('.').unwrap_or((t[2], ""));
        if !digits(whole, 2) || !frac.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        let second: f64 = t[2].parse().map_err(|_| bad())?;
        let d: Vec<&str> = date.split('-').collect();
        let (year, month, day) = match d.as_slice() {
            [y, m, dd] if digits(y, 4) && digits(m, 2) && digits(dd, 2) => (int(y)?, int(m)?, int(dd)?),
            [y, doy] if digits(y, 4) && digits(doy, 3) => {
                let (year, doy) = (i64::from(int(y)?), i64::from(int(doy)?));
                if doy < 1 || doy > days_in_year(year) {
                    return Err(bad());
                }
                let (_, m, dd) = civil_from_days(days_from_civil(year, 1, 1) + doy - 1);
                (year as u32, m as u32, dd as u32)
            }
            _ => return Err(bad()),
        };
        let (hour, minute) = (int(t[0])?, int(t[1])?);
        match Self::new_in(system, year as i32, month, day, hour, minute, second) {
            Ok(e) => Ok(e),
            Err(FormatError::EpochOutOfRange { field: "second", .. }) if (60.0..61.0).contains(&second) => {
                Err(FormatError::NotALeapSecond { at, field, text: text.to_string(), system })
            }
            Err(_) => Err(bad()),
        }
    }

    /// The whole TAI seconds since 1970-01-01T00:00:00 TAI and the fraction, of this instant.
    fn tai(&self) -> (i64, f64) {
        match self.system {
            TimeSystem::Utc => (self.seconds.saturating_add(10), self.fraction),
            TimeSystem::Tai => (self.seconds, self.fraction),
            TimeSystem::Gps => (self.seconds.saturating_add(TAI_MINUS_GPS), self.fraction),
            TimeSystem::Tt => normalise(self.seconds, self.fraction - TT_MINUS_TAI),
            TimeSystem::Tdb => {
                // TT from TDB: TDB − TT varies by at most 2e-9 s per second, so each fixed-point
                // step shrinks the error by that factor; three are far below a nanosecond.
                let tdb = self.seconds as f64 + self.fraction;
                let mut tt = tdb;
                for _ in 0..3 {
                    tt = tdb - tdb_minus_tt(tt);
                }
                normalise(self.seconds, self.fraction - TT_MINUS_TAI - tdb_minus_tt(tt))
            }
        }
    }

    /// This instant as an epoch of `system` (the same instant, another label).
    ///
    /// Exact (to the `f64` fraction) between UTC, TAI, TT and GPS; to and from TDB within the
    /// 10 µs of USNO Circular 179 eq. 2.6 and a round trip within 1 ns.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{Epoch, TimeSystem};
    /// let utc = Epoch::new(2017, 1, 1, 0, 0, 0.0)?;
    /// assert_eq!(utc.to_system(TimeSystem::Gps).to_string(), "2017-01-01T00:00:18.000000000");
    /// assert_eq!(utc.to_system(TimeSystem::Tt).to_string(), "2017-01-01T00:01:09.184000000");
    /// // The leap second itself: 2016-12-31T23:59:60 UTC is 2017-01-01T00:00:36 TAI.
    /// let leap = Epoch::new(2016, 12, 31, 23, 59, 60.0)?;
    /// assert_eq!(leap.to_system(TimeSystem::Tai).to_string(), "2017-01-01T00:00:36.000000000");
    /// assert_eq!(leap.to_system(TimeSystem::Tai).to_system(TimeSystem::Utc), leap);
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn to_system(&self, system: TimeSystem) -> Epoch {
        if system == self.system {
            return *self;
        }
        let (s, f) = self.tai();
        let (seconds, fraction) = match system {
            TimeSystem::Utc => (s.saturating_sub(10), f),
            TimeSystem::Tai => (s, f),
            TimeSystem::Gps => (s.saturating_sub(TAI_MINUS_GPS), f),
            TimeSystem::Tt => normalise(s, f + TT_MINUS_TAI),
            TimeSystem::Tdb => {
                let (tt_s, tt_f) = normalise(s, f + TT_MINUS_TAI);
                normalise(tt_s, tt_f + tdb_minus_tt(tt_s as f64 + tt_f))
            }
        };
        Epoch { system, seconds, fraction }
    }

    /// This instant plus the time tag `t` (seconds of the epoch's time system, may be negative),
    /// carried out on the compensated time so that the fraction of a second is not lost to the
    /// size of `t`. Saturates (never panics) for offsets beyond ±2⁶³ s; [`write_aem`] refuses
    /// epochs outside years 1–9999.
    ///
    /// [`write_aem`]: super::write_aem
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
    /// // UTC counts the leap second at the end of 2016.
    /// let before = Epoch::new(2016, 12, 31, 23, 0, 0.0)?;
    /// assert_eq!(before.offset(Time::new(3600.0)).to_string(), "2016-12-31T23:59:60.000000000");
    /// assert_eq!(before.offset(Time::new(3601.0)).to_string(), "2017-01-01T00:00:00.000000000");
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn offset(&self, t: Time<f64>) -> Self {
        let whole = t.hi().floor();
        let fraction = self.fraction + ((t.hi() - whole) + t.lo());
        let (seconds, fraction) = normalise(self.seconds.saturating_add(whole as i64), fraction);
        Self { system: self.system, seconds, fraction }
    }

    /// The calendar label: days since 1970-01-01 and seconds of the day (86 400 during a UTC
    /// leap second), of whole seconds `seconds`.
    fn label(&self, seconds: i64) -> (i64, i64) {
        if self.system != TimeSystem::Utc {
            return (seconds.div_euclid(SECONDS_PER_DAY), seconds.rem_euclid(SECONDS_PER_DAY));
        }
        for &(y, m, dat) in LEAP_SECONDS.iter().rev() {
            let day = days_from_civil(y, m, 1);
            let start = day * SECONDS_PER_DAY + (dat - 10);
            if seconds >= start {
                let label = seconds - (dat - 10);
                return (label.div_euclid(SECONDS_PER_DAY), label.rem_euclid(SECONDS_PER_DAY));
            }
            if seconds == start - 1 && ends_with_leap_second(day - 1) {
                return (day - 1, SECONDS_PER_DAY);
            }
        }
        (seconds.div_euclid(SECONDS_PER_DAY), seconds.rem_euclid(SECONDS_PER_DAY))
    }

    /// `true` for instants in the years 1 to 9999 (the four-digit years of the CCSDS form).
    pub(crate) fn in_range(&self) -> bool {
        let (day, _) = self.label(self.seconds);
        (days_from_civil(1, 1, 1)..days_from_civil(10_000, 1, 1)).contains(&day)
    }

    /// `self − earlier` in seconds (SI seconds between two UTC epochs, leap seconds counted;
    /// converted through TAI when the time systems differ).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::io::{Epoch, TimeSystem};
    /// let a = Epoch::new(2024, 2, 28, 12, 0, 0.0)?;
    /// let b = Epoch::new(2024, 3, 1, 12, 0, 0.5)?;
    /// assert_eq!(b.seconds_since(&a), 2.0 * 86_400.0 + 0.5); // 2024 has a 29 February
    /// assert_eq!(a.seconds_since(&b), -(2.0 * 86_400.0 + 0.5));
    /// // A UTC day with a leap second lasts 86 401 s.
    /// let d0 = Epoch::new(2015, 6, 30, 0, 0, 0.0)?;
    /// assert_eq!(Epoch::new(2015, 7, 1, 0, 0, 0.0)?.seconds_since(&d0), 86_401.0);
    /// // The same instant in two systems is 0 s apart.
    /// assert_eq!(a.to_system(TimeSystem::Gps).seconds_since(&a), 0.0);
    /// # Ok::<(), pseudonoise::io::FormatError>(())
    /// ```
    pub fn seconds_since(&self, earlier: &Epoch) -> f64 {
        let ((s, f), (e, g)) = self.common(earlier);
        s.saturating_sub(e) as f64 + (f - g)
    }

    /// Both counts in one system: their own when they share it, TAI otherwise.
    fn common(&self, other: &Epoch) -> ((i64, f64), (i64, f64)) {
        if self.system == other.system {
            ((self.seconds, self.fraction), (other.seconds, other.fraction))
        } else {
            (self.tai(), other.tai())
        }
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
        let ((s, f), (e, g)) = self.common(zero);
        Time::new(s.saturating_sub(e) as f64).offset(f - g)
    }
}

/// `(seconds, fraction)` with the fraction brought into `[0, 1)`.
fn normalise(seconds: i64, fraction: f64) -> (i64, f64) {
    let carry = fraction.floor();
    let mut fraction = fraction - carry;
    let mut seconds = seconds.saturating_add(carry as i64);
    if !(0.0..1.0).contains(&fraction) {
        // Rounding of a fraction just below 1 (or a non-finite input): the next whole second.
        fraction = 0.0;
        seconds = seconds.saturating_add(1);
    }
    (seconds, fraction)
}

/// Parses a UTC epoch in either CCSDS form, calendar `YYYY-MM-DDThh:mm:ss[.fff…]` or day of
/// year `YYYY-DDDThh:mm:ss[.fff…]` (a trailing `Z` is accepted). `23:59:60` is accepted at the
/// leap seconds of IERS Bulletin C only. Other time systems: [`Epoch::parse_in`].
///
/// # Errors
/// [`FormatError::NotALeapSecond`] for a `23:59:60` that is not a leap second;
/// [`FormatError::NotAnEpoch`] for any other text or an out-of-range field.
///
/// # Example
/// ```
/// use pseudonoise::io::{Epoch, FormatError};
/// let e: Epoch = "2026-12-14T17:00:00.5Z".parse()?;
/// assert_eq!(e, Epoch::new(2026, 12, 14, 17, 0, 0.5)?);
/// // Day 348 of 2026 is 14 December.
/// assert_eq!("2026-348T17:00:00.5".parse::<Epoch>()?, e);
/// // The leap second at the end of 2016 (day 366 of a leap year) is an epoch, one a year later is not.
/// assert_eq!("2016-366T23:59:60".parse::<Epoch>()?, Epoch::new(2016, 12, 31, 23, 59, 60.0)?);
/// assert!(matches!("2017-365T23:59:60".parse::<Epoch>(), Err(FormatError::NotALeapSecond { .. })));
/// # Ok::<(), FormatError>(())
/// ```
impl core::str::FromStr for Epoch {
    type Err = FormatError;
    fn from_str(text: &str) -> Result<Self, FormatError> {
        Self::parse(text, TimeSystem::Utc, "epoch", None)
    }
}

impl fmt::Display for Epoch {
    /// `YYYY-MM-DDThh:mm:ss.fffffffff` with [`EPOCH_FRACTION_DIGITS`] digits, rounded to the
    /// nearest nanosecond; `ss` is 60 during a UTC leap second. The time system is not written
    /// (it is the AEM's `TIME_SYSTEM`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let scale = 10i64.pow(EPOCH_FRACTION_DIGITS as u32);
        let mut frac = (self.fraction * scale as f64).round() as i64;
        let mut secs = self.seconds;
        if frac >= scale {
            frac -= scale;
            secs = secs.saturating_add(1);
        }
        let (days, sod) = self.label(secs);
        let (y, m, d) = civil_from_days(days);
        let (hour, minute, second) =
            if sod == SECONDS_PER_DAY { (23, 59, 60) } else { (sod / 3600, sod / 60 % 60, sod % 60) };
        write!(
            f,
            "{y:04}-{m:02}-{d:02}T{hour:02}:{minute:02}:{second:02}.{frac:0width$}",
            width = EPOCH_FRACTION_DIGITS
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leap_second_table_steps_by_one_second_at_month_starts() {
        for w in LEAP_SECONDS.windows(2) {
            let ((y0, m0, a0), (y1, m1, a1)) = (w[0], w[1]);
            assert_eq!(a1 - a0, 1);
            assert!((y1, m1) > (y0, m0) && (m1 == 1 || m1 == 7));
        }
    }
}
