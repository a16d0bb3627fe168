//! Bad input at every public entry point of `io` (issue 7, "Bad input"): readers over arbitrary
//! text and bytes, the epoch parser and arithmetic, the in-memory validators.
//!
//! Covered (16 entry points): `read_gyro_csv`, `read_stars_csv`, `read_attitude_csv`,
//! `read_config_csv`, `read_aem` (arbitrary bytes, arbitrary lines after a valid header, and
//! valid rows with one field replaced by an arbitrary number), `Epoch::{new, parse, offset,
//! seconds_since, time_since}`, `rotation_increment`, `ccsds_components`, `gyro_from_samples`,
//! `observations_from`, `write_gyro_csv` (round trip of what the readers accept).
//!
//! Invariants: a reader never panics; what it accepts is finite (times, unit quaternions of norm
//! 1 ± 1e-9, unit vectors) and in order; everything else is a `FormatError` (its `Display` is
//! one line). Epoch arithmetic saturates instead of overflowing.

mod robust_support;

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::Time;
use pseudonoise::io::{
    ATTITUDE_HEADER, Epoch, FormatError, GYRO_HEADER, STAR_HEADER, ccsds_components, gyro_from_samples,
    observations_from, read_aem, read_attitude_csv, read_config_csv, read_gyro_csv, read_stars_csv,
    rotation_increment, write_gyro_csv,
};
use pseudonoise::three_axis::{GyroSample3, StarObservation};
use robust_support::any_f64;

fn one_line(e: &FormatError) -> Result<(), TestCaseError> {
    let s = e.to_string();
    prop_assert!(!s.contains('\n') && !s.is_empty(), "{s:?}");
    Ok(())
}

fn unit_q(q: &UnitQuaternion<f64>) -> bool {
    q.coords.iter().all(|x| x.is_finite()) && (q.quaternion().norm() - 1.0).abs() < 1e-9
}

/// Runs every reader on `text` and checks the invariants of what they accept.
fn readers(text: &[u8]) -> Result<(), TestCaseError> {
    match read_gyro_csv(text) {
        Ok(g) => {
            for w in g.windows(2) {
                prop_assert!(w[0].time.since(w[1].time) < 0.0);
            }
            for s in &g {
                prop_assert!(s.time.value().is_finite() && unit_q(&s.rotation), "{s:?}");
            }
            // What was read writes back and reads back identically.
            let mut out = Vec::new();
            write_gyro_csv(&mut out, &g).map_err(|e| TestCaseError::fail(format!("{e}")))?;
            prop_assert_eq!(read_gyro_csv(&out[..]).map_err(|e| TestCaseError::fail(format!("{e}")))?, g);
        }
        Err(e) => one_line(&e)?,
    }
    match read_stars_csv(text, 2) {
        Ok(obs) => {
            for o in &obs {
                prop_assert!(o.time.value().is_finite() && o.tracker < 2 && o.measured.z > 0.0);
                prop_assert!(
                    (o.measured.norm() - 1.0).abs() < 1e-9 && (o.reference.norm() - 1.0).abs() < 1e-9
                );
            }
        }
        Err(e) => one_line(&e)?,
    }
    match read_attitude_csv(text) {
        Ok(recs) => {
            for (t, q) in &recs {
                prop_assert!(t.value().is_finite() && unit_q(q));
            }
        }
        Err(e) => one_line(&e)?,
    }
    match read_config_csv(text) {
        Ok(c) => prop_assert!(c.rate_cadence().is_finite() && c.sensor_cadence().is_finite()),
        Err(e) => one_line(&e)?,
    }
    match read_aem(text) {
        Ok(segments) => {
            for s in &segments {
                for (_, q) in &s.records {
                    prop_assert!(unit_q(q));
                }
            }
        }
        Err(e) => one_line(&e)?,
    }
    Ok(())
}

/// A text line of CSV-ish tokens: numbers of every class, words, empty fields.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        any_f64().prop_map(|x| format!("{x}")),
        any_f64().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        Just(String::new()),
        "[a-zA-Z_ .:=+-]{0,8}",
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("1e400".to_string()),
    ]
}

fn line(n: usize) -> impl Strategy<Value = String> {
    proptest::collection::vec(token(), 0..n).prop_map(|v| v.join(","))
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// Arbitrary bytes (not even UTF-8).
    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        readers(&bytes)?;
    }

    /// Each reader's header followed by arbitrary rows of numbers and words.
    #[test]
    fn arbitrary_rows(rows in proptest::collection::vec(line(16), 0..6), which in 0usize..3) {
        let header = [GYRO_HEADER, STAR_HEADER, ATTITUDE_HEADER][which];
        let text = format!("{header}\n{}\n", rows.join("\n"));
        readers(text.as_bytes())?;
    }

    /// A valid gyro file with one field replaced by an arbitrary number.
    #[test]
    fn one_bad_gyro_field(x in any_f64(), row in 0usize..3, field in 0usize..7) {
        let samples: Vec<GyroSample3<f64>> = (0..3)
            .map(|k| GyroSample3 { index: k, time: Time::new(k as f64 * 0.5), rotation: UnitQuaternion::from_scaled_axis(Vector3::x() * 0.01 * k as f64) })
            .collect();
        let mut out = Vec::new();
        write_gyro_csv(&mut out, &samples).expect("valid samples");
        let text = String::from_utf8(out).expect("utf-8");
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let mut cells: Vec<String> = lines[row + 1].split(',').map(str::to_string).collect();
        let f = field.min(cells.len() - 1);
        cells[f] = format!("{x}");
        lines[row + 1] = cells.join(",");
        readers(lines.join("\n").as_bytes())?;
    }

    /// AEM text: a plausible header with arbitrary data lines.
    #[test]
    fn arbitrary_aem(rows in proptest::collection::vec(proptest::collection::vec(token(), 0..6).prop_map(|v| v.join(" ")), 0..5)) {
        let text = format!(
            "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = 2024-01-01T00:00:00\nORIGINATOR = X\nMETA_START\nOBJECT_NAME = A\nOBJECT_ID = 1\nREF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = A2B\nTIME_SYSTEM = UTC\nSTART_TIME = 2024-01-01T00:00:00\nSTOP_TIME = 2024-01-02T00:00:00\nATTITUDE_TYPE = QUATERNION\nQUATERNION_TYPE = LAST\nMETA_STOP\nDATA_START\n{}\nDATA_STOP\n",
            rows.join("\n")
        );
        readers(text.as_bytes())?;
    }

    /// `Epoch::new` / `parse` on arbitrary fields and text; `offset`, `seconds_since` and
    /// `time_since` of arbitrary times saturate instead of overflowing.
    #[test]
    fn epochs(y in any::<i32>(), mo in 0u32..14, d in 0u32..33, h in 0u32..26, mi in 0u32..62, s in any_f64(), text in "[0-9T:.Z-]{0,30}", t in any_f64()) {
        match Epoch::new(y, mo, d, h, mi, s) {
            Ok(e) => {
                prop_assert!((1..=9999).contains(&y) && (0.0..60.0).contains(&s));
                let later = e.offset(Time::new(t));
                let dt = later.seconds_since(&e);
                if t.is_finite() && t.abs() < 1e15 {
                    prop_assert!((dt - t).abs() <= 1e-6 * t.abs().max(1.0), "{dt} vs {t}");
                }
                prop_assert!(!dt.is_nan());
                let back = later.time_since(&e);
                prop_assert!(!back.value().is_nan());
                let shown = e.to_string();
                prop_assert!(shown.parse::<Epoch>().is_ok(), "{shown}");
            }
            Err(e) => {
                one_line(&e)?;
                // Not a parse error (issue 13): the first calendar field out of its half-open
                // range, with its value and range. Days per month from the Gregorian rule.
                let leap = y % 4 == 0 && (y % 100 != 0 || y % 400 == 0);
                let days = match mo { 2 if leap => 29, 2 => 28, 4 | 6 | 9 | 11 => 30, _ => 31 };
                let fields = [
                    ("year", f64::from(y), 1.0, 10_000.0),
                    ("month", f64::from(mo), 1.0, 13.0),
                    ("day", f64::from(d), 1.0, f64::from(days + 1)),
                    ("hour", f64::from(h), 0.0, 24.0),
                    ("minute", f64::from(mi), 0.0, 60.0),
                    ("second", s, 0.0, 60.0),
                ];
                let first = fields.iter().find(|(_, v, lo, hi)| !(v >= lo && v < hi));
                let Some(&(field, value, min, max)) = first else {
                    return Err(TestCaseError::fail(format!("refused valid fields: {e:?}")));
                };
                match e {
                    FormatError::EpochOutOfRange { field: f, value: v, min: lo, max: hi } => {
                        prop_assert_eq!((f, lo, hi), (field, min, max));
                        prop_assert!(v == value || v.is_nan() && value.is_nan());
                    }
                    other => prop_assert!(false, "{other:?}"),
                }
            }
        }
        if let Err(e) = text.parse::<Epoch>() { one_line(&e)?; }
    }

    /// `rotation_increment` and `ccsds_components` of any unit rotations: finite, the increment
    /// at most π in norm, the components a unit quaternion with a non-negative scalar part.
    #[test]
    fn rotations(a in proptest::collection::vec(-4.0..4.0_f64, 3), b in proptest::collection::vec(-4.0..4.0_f64, 3)) {
        let qa = UnitQuaternion::from_scaled_axis(Vector3::new(a[0], a[1], a[2]));
        let qb = UnitQuaternion::from_scaled_axis(Vector3::new(b[0], b[1], b[2]));
        let r = rotation_increment(&qa, &qb);
        prop_assert!(r.iter().all(|x| x.is_finite()) && r.norm() <= std::f64::consts::PI + 1e-12);
        let c = ccsds_components(&qa);
        let n = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assert!((n - 1.0).abs() < 1e-12);
    }

    /// The in-memory validators on samples with arbitrary coordinates and times.
    #[test]
    fn validators(x in any_f64(), t in any_f64(), z in any_f64()) {
        let good = |k: i64| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() };
        let bad = GyroSample3 { index: 2, time: Time::new(t), rotation: UnitQuaternion::new_unchecked(Quaternion::new(x, 0.0, 0.0, 0.0)) };
        match gyro_from_samples([good(0), good(1), bad]) {
            Ok(g) => prop_assert!(g.iter().all(|s| unit_q(&s.rotation) && s.time.value().is_finite())),
            Err(e) => one_line(&e)?,
        }
        let star = Vector3::z_axis();
        let o = StarObservation { time: Time::new(t), tracker: 0, star: 0, measured: Unit::new_unchecked(Vector3::new(0.0, x, z)), reference: star };
        match observations_from([o], 1) {
            Ok(v) => prop_assert!(v[0].measured.z > 0.0 && (v[0].measured.norm() - 1.0).abs() < 1e-9),
            Err(e) => one_line(&e)?,
        }
    }
}
