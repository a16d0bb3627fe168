//! Errors of the readers and writers: every one says where (file line or in-memory record) and,
//! for a bad value, which field.

use crate::real::compact;
use core::fmt;

/// Where a problem was found: a line of a file (1-based, the header is line 1 of a CSV) or a
/// record of an in-memory slice or iterator (0-based).
///
/// # Example
/// ```
/// use pseudonoise::io::{FormatError, GYRO_HEADER, Position, read_gyro_csv};
/// let file = format!("{GYRO_HEADER}\n0,0.0,0.0,1.0,0.0,0.0,0.0,,,\n0,0.5,0.0,1.0,0.0,0.0,0.0,,,\n");
/// // The second data row repeats index 0: line 3 of the file (the header is line 1).
/// match read_gyro_csv(file.as_bytes()) {
///     Err(FormatError::Duplicate { at, previous }) => {
///         assert_eq!((at, previous), (Position::Line(3), Position::Line(2)));
///         assert_eq!(at.to_string(), "line 3");
///     }
///     other => panic!("expected Duplicate, got {other:?}"),
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Position {
    /// Line number in a file, counting from 1.
    Line(usize),
    /// Position in an in-memory sequence, counting from 0.
    Record(usize),
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Position::Line(n) => write!(f, "line {n}"),
            Position::Record(n) => write!(f, "record {n}"),
        }
    }
}

/// What can go wrong reading or writing telemetry, configuration and AEM files.
///
/// Every data error carries the [`Position`] of the offending line or record and, for a bad
/// value, the name of the field (the CSV column or the KVN keyword). Readers stop at the first
/// problem: no row is ever skipped.
///
/// # Example
/// ```
/// use pseudonoise::io::{FormatError, GYRO_HEADER, Position, read_gyro_csv};
/// let file = "index,time,q_w\n0,0.0,1.0\n";
/// let err = read_gyro_csv(file.as_bytes()).err();
/// assert_eq!(err, Some(FormatError::Header { at: Position::Line(1), expected: GYRO_HEADER, found: "index,time,q_w".into() }));
/// // Every message says where.
/// assert!(err.map(|e| e.to_string()).unwrap_or_default().starts_with("line 1"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FormatError {
    /// The underlying reader or writer failed.
    #[error("I/O error ({kind:?}): {message}")]
    Io {
        /// The I/O error's kind.
        kind: std::io::ErrorKind,
        /// Its message.
        message: String,
    },
    /// The file has no header line, or a different one from the format's.
    #[error("{at}: expected the header `{expected}`, found `{found}`")]
    Header {
        /// Where.
        at: Position,
        /// The header the format requires.
        expected: &'static str,
        /// The line found.
        found: String,
    },
    /// A row with the wrong number of comma-separated fields.
    #[error("{at}: expected {expected} fields, found {found}")]
    FieldCount {
        /// Where.
        at: Position,
        /// Fields the format has.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A required field is empty.
    #[error("{at}, field `{field}`: missing value")]
    Missing {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
    },
    /// A field that does not parse as a number of the required kind.
    #[error("{at}, field `{field}`: `{text}` is not a valid number")]
    BadNumber {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
        /// The text found.
        text: String,
    },
    /// A NaN or infinite value.
    #[error("{at}, field `{field}`: must be finite, got {}", compact(.value))]
    NonFinite {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A direction that is not a unit vector to within `√ε` (1.5·10⁻⁸).
    #[error("{at}, field `{field}`: must be a unit vector, norm {}", compact(.norm))]
    NonUnitVector {
        /// Where.
        at: Position,
        /// The first field of the vector.
        field: &'static str,
        /// Its Euclidean norm.
        norm: f64,
    },
    /// A quaternion that is not of unit norm to within `√ε` (1.5·10⁻⁸; 10⁻⁴ in an AEM data line,
    /// see [`read_aem`](super::read_aem)).
    #[error("{at}, field `{field}`: must be a unit quaternion, norm {}", compact(.norm))]
    NonUnitQuaternion {
        /// Where.
        at: Position,
        /// The first field of the quaternion.
        field: &'static str,
        /// Its norm.
        norm: f64,
    },
    /// A measured star direction not in front of its tracker (`z ≤ 0`): its focal-plane angles
    /// are undefined.
    #[error("{at}, field `{field}`: direction is not in front of the tracker (z = {})", compact(.z))]
    BehindTracker {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
        /// Its tracker-frame z component.
        z: f64,
    },
    /// A redundant field (rotation vector, focal-plane angle, derived configuration value)
    /// disagrees with the value computed from the primary fields.
    #[error("{at}, field `{field}`: {} disagrees with {} computed from the other fields", compact(.given), compact(.computed))]
    Inconsistent {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
        /// The value in the file.
        given: f64,
        /// The value computed from the primary fields.
        computed: f64,
    },
    /// A time tag (or sample index) earlier than the previous row's.
    #[error("{at}, field `{field}`: {} comes before {} on the previous row", compact(.value), compact(.previous))]
    OutOfOrder {
        /// Where.
        at: Position,
        /// The field.
        field: &'static str,
        /// This row's value.
        value: f64,
        /// The previous row's value.
        previous: f64,
    },
    /// A row that repeats an earlier one's key (gyro: sample index or time tag; stars: time,
    /// tracker and star; configuration: parameter name).
    #[error("{at}: duplicates {previous}")]
    Duplicate {
        /// Where.
        at: Position,
        /// The earlier row with the same key.
        previous: Position,
    },
    /// A star observation naming a tracker that is not configured.
    #[error("{at}, field `tracker`: tracker {tracker} is unknown ({trackers} trackers configured)")]
    UnknownTracker {
        /// Where.
        at: Position,
        /// The tracker id found.
        tracker: usize,
        /// Number of trackers configured (valid ids are `0..trackers`).
        trackers: usize,
    },
    /// A file with a header and no data.
    #[error("no data rows")]
    Empty,
    /// A KVN line, keyword or section marker other than the one the standard requires here.
    #[error("{at}: expected {expected}, found `{found}`")]
    Syntax {
        /// Where.
        at: Position,
        /// What the format requires at this point.
        expected: &'static str,
        /// The line found.
        found: String,
    },
    /// A required keyword (or configuration parameter) never appeared.
    #[error("{at}: missing keyword `{keyword}`")]
    MissingKeyword {
        /// Where the section it belongs to ends.
        at: Position,
        /// The keyword.
        keyword: String,
    },
    /// A keyword value this crate does not handle (or one the standard does not define).
    #[error("{at}, keyword `{keyword}`: unsupported value `{value}`")]
    Unsupported {
        /// Where.
        at: Position,
        /// The keyword.
        keyword: String,
        /// Its value.
        value: String,
    },
    /// A text that is not a `YYYY-MM-DDThh:mm:ss[.f…]` epoch in the supported range.
    #[error("{at}, field `{field}`: `{text}` is not a valid epoch")]
    BadEpoch {
        /// Where.
        at: Position,
        /// The field or keyword.
        field: &'static str,
        /// The text found.
        text: String,
    },
    /// A text given to `str::parse::<Epoch>` that is not a `YYYY-MM-DDThh:mm:ss[.f…]` or
    /// `YYYY-DDDThh:mm:ss[.f…]` epoch in the supported range (not read from a file: there is no
    /// position).
    #[error("`{text}` is not a YYYY-MM-DDThh:mm:ss[.f] or YYYY-DDDThh:mm:ss[.f] epoch")]
    NotAnEpoch {
        /// The text given.
        text: String,
    },
    /// An epoch with a second of 60 (`23:59:60`) at an instant that is not a leap second: UTC has
    /// one only at the end of the days IERS Bulletin C announced, TAI, TT, GPS and TDB never.
    #[error("{}`{text}` is not a leap second of {system}", located(.at, .field))]
    NotALeapSecond {
        /// Where, for an epoch read from a file.
        at: Option<Position>,
        /// The field or keyword.
        field: &'static str,
        /// The text found.
        text: String,
        /// The time system the epoch was read in.
        system: super::TimeSystem,
    },
    /// A keyword that the AEM version of the file (`CCSDS_AEM_VERS`) does not have, or a header
    /// setting that the version cannot express (e.g. `QUATERNION_TYPE = FIRST` for 2.0).
    #[error("{}keyword `{keyword}` is not part of AEM {version}", located(.at, ""))]
    NotInVersion {
        /// Where, for a keyword read from a file.
        at: Option<Position>,
        /// The keyword.
        keyword: String,
        /// The AEM version, `1.0` or `2.0`.
        version: &'static str,
    },
    /// A calendar field of [`Epoch::new`](super::Epoch::new) outside its range (not a parse
    /// error: there is no file position). Every range is half-open, `[min, max)`; `day`'s upper
    /// limit is one past the month's last day, `second`'s is 60, or 61 at a UTC leap second.
    #[error("epoch `{field}` = {} is outside [{}, {})", compact(.value), compact(.min), compact(.max))]
    EpochOutOfRange {
        /// The field: `year`, `month`, `day`, `hour`, `minute` or `second`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Exclusive upper limit.
        max: f64,
    },
    /// A header text value (object name, originator, frame) that is empty or contains a line
    /// break or a character outside printable ASCII.
    #[error("`{field}` must be non-empty printable ASCII, got `{value}`")]
    BadText {
        /// The field.
        field: &'static str,
        /// The value given.
        value: String,
    },
}

/// `"line 7, field `EPOCH`: "`, `"line 7: "` or nothing: the start of a message about a value
/// that may or may not come from a file.
fn located(at: &Option<Position>, field: &str) -> String {
    match (at, field) {
        (None, _) => String::new(),
        (Some(at), "") => format!("{at}: "),
        (Some(at), field) => format!("{at}, field `{field}`: "),
    }
}

impl From<std::io::Error> for FormatError {
    fn from(e: std::io::Error) -> Self {
        FormatError::Io { kind: e.kind(), message: e.to_string() }
    }
}
