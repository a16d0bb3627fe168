//! AEM 1.0 (CCSDS 504.0-B-1) and 2.0 (504.0-B-2), issue 16: hand-written files in
//! `tests/data/aem/` (their comments say which example of the standard they follow), round trips
//! of the crate's own output in both versions, and refusals naming line and keyword.
//!
//! The expected attitudes are computed here from the angles the files were written from (frame
//! rotations GCI → body by 10°, 20°, 30° about (0,0,1), (1,2,2)/3, (1,−1,0)/√2, written to 17
//! digits by an independent script): CCSDS's frame rotation by φ about e is the crate's
//! `M = from_axis_angle(e, −φ)` (docs/conventions.md). The 17-digit decimals are within an ulp or
//! two of the exact components, so 1e-15 bounds the difference of the rotations.

use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::Time;
use pseudonoise::io::{
    AemHeader, AemVersion, Epoch, FormatError, Position, QuaternionType, TimeSystem, read_aem, write_aem,
};

fn data(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/aem").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The three attitudes of the hand-written files, in the crate's convention.
fn expected() -> [UnitQuaternion<f64>; 3] {
    let m = |axis: Vector3<f64>, deg: f64| {
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), -deg.to_radians())
    };
    [m(Vector3::z(), 10.0), m(Vector3::new(1.0, 2.0, 2.0), 20.0), m(Vector3::new(1.0, -1.0, 0.0), 30.0)]
}

fn close(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> bool {
    a.angle_to(b) < 1e-15 * 4.0
}

#[test]
fn version_1_example_two_segments_both_directions_and_orders() {
    let segments = read_aem(data("b1_two_segments.aem").as_bytes()).expect("valid B-1 file");
    assert_eq!(segments.len(), 2);
    let want = expected();
    for s in &segments {
        assert_eq!(s.version, AemVersion::V1);
        assert_eq!(s.records.len(), 3);
        for (k, (_, m)) in s.records.iter().enumerate() {
            assert!(close(m, &want[k]), "segment {:?} record {k}: {m:?}", s.get("ATTITUDE_DIR"));
        }
    }
    // A2B + LAST in the first, B2A + FIRST in the second: the same attitudes.
    assert_eq!(segments[0].get("QUATERNION_TYPE"), Some("LAST"));
    assert_eq!(segments[1].get("ATTITUDE_DIR"), Some("B2A"));
    assert_eq!(segments[0].get("INTERPOLATION_DEGREE"), Some("7"));
    // Comments of the metadata and of the data section, in order.
    assert_eq!(segments[0].comments, ["First segment: A2B, scalar last.", "Epoch, Q1, Q2, Q3, QC"]);
    // Epochs: the fraction 0.2555 s and the day-of-year form (day 335 of 1996 is 30 November).
    let (e0, _) = segments[0].records[0];
    assert_eq!(e0, Epoch::new(1996, 11, 28, 21, 29, 7.2555).unwrap());
    let (e1, _) = segments[1].records[1];
    assert_eq!(e1, Epoch::new(1996, 11, 30, 12, 0, 0.0).unwrap());
    assert_eq!(segments[0].records[1].0.seconds_since(&e0), 38.0 * 60.0 + 56.3);
}

#[test]
fn version_2_example_frames_give_the_direction() {
    let segments = read_aem(data("b2_two_segments.aem").as_bytes()).expect("valid B-2 file");
    assert_eq!(segments.len(), 2);
    let want = expected();
    for s in &segments {
        assert_eq!(s.version, AemVersion::V2);
        assert_eq!((s.get("ATTITUDE_DIR"), s.get("QUATERNION_TYPE")), (None, None));
        for (k, (_, m)) in s.records.iter().enumerate() {
            assert!(close(m, &want[k]), "REF_FRAME_A {:?} record {k}: {m:?}", s.get("REF_FRAME_A"));
        }
    }
    // The second segment's epochs are TAI labels.
    let (e, _) = segments[1].records[0];
    assert_eq!(e.system(), TimeSystem::Tai);
    assert_eq!(e, Epoch::new_in(TimeSystem::Tai, 1996, 11, 30, 1, 28, 2.5555).unwrap());
    assert_eq!(segments[0].comments.last().map(String::as_str), Some("End of the first segment."));
}

#[test]
fn utc_leap_second_epochs_are_read_in_order() {
    let segments = read_aem(data("b1_leap_second.aem").as_bytes()).expect("valid file");
    let r = &segments[0].records;
    assert_eq!(r.len(), 6);
    // Bulletin C 52: 23:59:59, 23:59:60, 00:00:00 are consecutive seconds: steps of 0.5 s.
    for w in r.windows(2) {
        assert_eq!(w[1].0.seconds_since(&w[0].0), 0.5, "{} → {}", w[0].0, w[1].0);
    }
    assert_eq!(r[2].0.to_string(), "2016-12-31T23:59:60.000000000");
}

fn header(version: AemVersion, order: QuaternionType, system: TimeSystem) -> AemHeader {
    let t0 = Epoch::new(2016, 12, 31, 23, 59, 58.5).unwrap();
    let mut h = AemHeader::new("SIMSAT", "2016-000A", t0, t0);
    h.version = version;
    h.quaternion_type = order;
    h.time_system = system;
    h
}

/// Attitudes that exercise every component's sign and the full double precision.
fn records() -> Vec<(Time<f64>, UnitQuaternion<f64>)> {
    (0..8)
        .map(|k| {
            let t = Time::new(0.5 * f64::from(k)).offset(1e-10);
            let x = f64::from(k);
            (t, UnitQuaternion::from_euler_angles(0.3 * x - 1.0, -0.21 * x + 0.4, 1e-5 * x.powi(3) - 2.0))
        })
        .collect()
}

#[test]
fn crate_output_round_trips_in_both_versions() {
    for (version, order) in [
        (AemVersion::V1, QuaternionType::Last),
        (AemVersion::V1, QuaternionType::First),
        (AemVersion::V2, QuaternionType::Last),
    ] {
        for system in TimeSystem::ALL {
            let h = header(version, order, system);
            let mut file = Vec::new();
            write_aem(&mut file, &h, records()).expect("write");
            let text = String::from_utf8(file.clone()).unwrap();
            assert!(text.starts_with(&format!("CCSDS_AEM_VERS = {}\n", version.as_str())));
            assert_eq!(text.contains("ATTITUDE_DIR = A2B"), version == AemVersion::V1);
            assert_eq!(text.contains("QUATERNION_TYPE"), version == AemVersion::V1);
            assert!(text.contains(&format!("TIME_SYSTEM = {system}\n")));
            let segments = read_aem(file.as_slice()).unwrap_or_else(|e| panic!("{version:?} {system}: {e}"));
            assert_eq!(segments.len(), 1);
            assert_eq!(segments[0].version, version);
            for ((t, m), (e, back)) in records().iter().zip(&segments[0].records) {
                assert_eq!(back, m, "bit for bit");
                assert_eq!(e.system(), system);
                // The label is the instant in the file's system: within the written
                // nanosecond of the time tag (TDB: plus the 1 ns of its conversion).
                let dt = e.seconds_since(&h.epoch) - t.value();
                assert!(dt.abs() < 1.5e-9, "{version:?} {system}: {dt}");
            }
        }
    }
}

#[test]
fn writer_labels_epochs_in_the_header_time_system() {
    // t = 0 at 2016-12-31T23:59:58.5 UTC; t = 1.5 s is the leap second in UTC, and 37 s later on
    // the TAI labels (TAI − UTC = 37 s from 2017-01-01, 36 s before: the leap second is 36 s
    // behind the TAI label 2017-01-01T00:00:36).
    let write = |system| {
        let mut file = Vec::new();
        write_aem(&mut file, &header(AemVersion::V1, QuaternionType::Last, system), records()).unwrap();
        String::from_utf8(file).unwrap()
    };
    assert!(write(TimeSystem::Utc).contains("\n2016-12-31T23:59:60.000000000 "));
    assert!(write(TimeSystem::Utc).contains("\n2017-01-01T00:00:00.000000000 "));
    assert!(write(TimeSystem::Tai).contains("\n2017-01-01T00:00:36.000000000 "));
    assert!(!write(TimeSystem::Tai).contains(":60."));
    assert!(write(TimeSystem::Gps).contains("\n2017-01-01T00:00:17.000000000 "));
}

#[test]
fn version_2_cannot_write_scalar_first() {
    let h = header(AemVersion::V2, QuaternionType::First, TimeSystem::Utc);
    let err = write_aem(Vec::new(), &h, records()).err();
    assert_eq!(
        err,
        Some(FormatError::NotInVersion { at: None, keyword: "QUATERNION_TYPE".into(), version: "2.0" })
    );
    assert_eq!(
        err.map(|e| e.to_string()).as_deref(),
        Some("keyword `QUATERNION_TYPE` is not part of AEM 2.0")
    );
}

/// `read_aem` of `text` fails with a one-line message that starts with `line N` and names
/// `keyword`.
fn refused(text: &str, line: usize, keyword: &str) -> FormatError {
    let err = read_aem(text.as_bytes()).expect_err("refused");
    let m = err.to_string();
    assert!(!m.contains('\n'), "{m}");
    assert!(m.starts_with(&format!("line {line}")), "{m}");
    assert!(m.contains(keyword), "{m}");
    err
}

fn line_of(text: &str, needle: &str) -> usize {
    1 + text.lines().position(|l| l.starts_with(needle)).expect("needle")
}

#[test]
fn each_version_refuses_the_other_versions_keywords() {
    let v2 = data("b2_two_segments.aem");
    let at = line_of(&v2, "REF_FRAME_B = SC_BODY_1") + 1;
    for k in ["ATTITUDE_DIR = A2B", "QUATERNION_TYPE = LAST", "RATE_FRAME = REF_FRAME_A"] {
        let bad = v2.replacen("REF_FRAME_B = SC_BODY_1\n", &format!("REF_FRAME_B = SC_BODY_1\n{k}\n"), 1);
        let keyword = k.split(' ').next().unwrap();
        let e = refused(&bad, at, keyword);
        assert!(
            matches!(e, FormatError::NotInVersion { at: Some(Position::Line(n)), version: "2.0", .. } if n == at)
        );
    }
    let v1 = data("b1_two_segments.aem");
    let at = line_of(&v1, "ATTITUDE_DIR = A2B");
    let bad = v1.replacen("ATTITUDE_DIR = A2B\n", "ATTITUDE_DIR = A2B\nANGVEL_FRAME = SC_BODY_1\n", 1);
    refused(&bad, at + 1, "ANGVEL_FRAME");
    let bad = v1.replacen("ORIGINATOR = NASA/JPL\n", "ORIGINATOR = NASA/JPL\nMESSAGE_ID = 1\n", 1);
    refused(&bad, line_of(&v1, "ORIGINATOR") + 1, "MESSAGE_ID");
    // 1.0 requires QUATERNION_TYPE for quaternions: reported at META_STOP.
    let bad = v1.replacen("QUATERNION_TYPE = LAST\n", "", 1);
    let e = refused(&bad, line_of(&bad, "META_STOP"), "QUATERNION_TYPE");
    assert!(matches!(e, FormatError::MissingKeyword { .. }));
    // An unknown keyword is in neither version.
    let bad = v1.replacen("OBJECT_NAME", "OBJECT_COLOUR = RED\nOBJECT_NAME", 1);
    refused(&bad, line_of(&v1, "OBJECT_NAME"), "OBJECT_COLOUR");
}

#[test]
fn bad_values_are_refused_at_their_line() {
    let v1 = data("b1_two_segments.aem");
    let at = line_of(&v1, "ATTITUDE_DIR");
    let e = refused(&v1.replacen("ATTITUDE_DIR = A2B", "ATTITUDE_DIR = X2Y", 1), at, "ATTITUDE_DIR");
    assert!(matches!(e, FormatError::Unsupported { .. }));
    let at = line_of(&v1, "TIME_SYSTEM");
    refused(&v1.replacen("TIME_SYSTEM = UTC", "TIME_SYSTEM = TCB", 1), at, "TIME_SYSTEM");
    let at = line_of(&v1, "QUATERNION_TYPE");
    refused(&v1.replacen("QUATERNION_TYPE = LAST", "QUATERNION_TYPE = MIDDLE", 1), at, "QUATERNION_TYPE");
    refused(&v1.replacen("CCSDS_AEM_VERS = 1.0", "CCSDS_AEM_VERS = 3.0", 1), 1, "CCSDS_AEM_VERS");
    // A 23:59:60 where IERS Bulletin C has no leap second (end of 2015: the 2015 one was in June).
    let leap = data("b1_leap_second.aem");
    let bad = leap
        .replace("2016-12-31T23:59:59", "2015-12-31T23:59:59")
        .replace("2016-12-31T23:59:60", "2015-12-31T23:59:60");
    let e = refused(&bad, line_of(&bad, "2015-12-31T23:59:60"), "EPOCH");
    assert!(matches!(e, FormatError::NotALeapSecond { system: TimeSystem::Utc, .. }), "{e:?}");
    // In a keyword too.
    let bad = leap.replacen("START_TIME = 2016-12-31T23:59:59", "START_TIME = 2016-12-30T23:59:60", 1);
    let e = refused(&bad, line_of(&bad, "START_TIME"), "START_TIME");
    assert!(matches!(e, FormatError::NotALeapSecond { .. }), "{e:?}");
    let bad = leap.replacen("2016-12-31T23:59:60 ", "2016-12-30T23:59:60 ", 1);
    let at = line_of(&bad, "2016-12-30T23:59:60");
    let e = refused(&bad, at, "EPOCH");
    assert!(matches!(e, FormatError::NotALeapSecond { system: TimeSystem::Utc, .. }), "{e:?}");
    // TAI has no leap seconds at all.
    let bad = leap.replacen("TIME_SYSTEM = UTC", "TIME_SYSTEM = TAI", 1);
    let e = refused(&bad, line_of(&bad, "2016-12-31T23:59:60"), "EPOCH");
    assert!(matches!(e, FormatError::NotALeapSecond { system: TimeSystem::Tai, .. }), "{e:?}");
}

#[test]
fn version_1_body_frame_first_is_read_as_body_to_inertial() {
    // The second segment of the B-1 file holds the inverse rotations (body → EME2000) under
    // `REF_FRAME_A = EME2000, REF_FRAME_B = SC_BODY_1, ATTITUDE_DIR = B2A`. Naming the frames the
    // other way round with `A2B` says the same thing, and must read the same attitudes.
    let v1 = data("b1_two_segments.aem");
    let swapped = v1.replacen(
        "REF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = B2A",
        "REF_FRAME_A = SC_BODY_1\nREF_FRAME_B = EME2000\nATTITUDE_DIR = A2B",
        1,
    );
    assert_ne!(swapped, v1);
    let segments = read_aem(swapped.as_bytes()).expect("valid file");
    let want = expected();
    for (k, (_, m)) in segments[1].records.iter().enumerate() {
        assert!(close(m, &want[k]), "record {k}: {m:?}");
    }
    // With B2A the body-first segment's components are GCI → body: the conjugates.
    let b2a = swapped.replacen(
        "REF_FRAME_B = EME2000\nATTITUDE_DIR = A2B",
        "REF_FRAME_B = EME2000\nATTITUDE_DIR = B2A",
        1,
    );
    let segments = read_aem(b2a.as_bytes()).expect("valid file");
    for (k, (_, m)) in segments[1].records.iter().enumerate() {
        assert!(close(m, &want[k].inverse()), "record {k}: {m:?}");
    }
}

/// The data lines of `text` with every quaternion component rounded to `decimals` places.
fn rounded_data_lines(text: &str, decimals: usize) -> String {
    let mut in_data = false;
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim();
        if t == "DATA_STOP" {
            in_data = false;
        }
        if in_data && !t.is_empty() && !t.starts_with("COMMENT") {
            let f: Vec<&str> = t.split_whitespace().collect();
            out.push_str(f[0]);
            for x in &f[1..] {
                let v: f64 = x.parse().expect("a number");
                out.push_str(&format!(" {v:.decimals$}"));
            }
        } else {
            out.push_str(line);
        }
        out.push('\n');
        if t == "DATA_START" {
            in_data = true;
        }
    }
    out
}

#[test]
fn quaternions_printed_to_five_decimals_are_read_and_renormalised() {
    // Files of other tools are often printed to five decimal places, as the standard's own
    // examples are: rounding a component moves it by ≤ 5e-6, so the norm of the four by ≤ 2e-5
    // (inside the reader's 1e-4), and the renormalised rotation is within 2·|δq| ≤ 2·2·5e-6 =
    // 2e-5 rad of the 17-digit attitude.
    let text = rounded_data_lines(&data("b2_two_segments.aem"), 5);
    assert!(text.contains(" 0.99619\n"), "the components were rounded:\n{text}");
    let segments = read_aem(text.as_bytes()).expect("five-decimal quaternions are accepted");
    let want = expected();
    for s in &segments {
        for (i, (_, m)) in s.records.iter().enumerate() {
            assert!((m.quaternion().norm() - 1.0).abs() < 4.0 * f64::EPSILON, "renormalised");
            let err = m.angle_to(&want[i]);
            assert!(err < 2e-5, "record {i}: {err} rad from the exact attitude");
        }
    }
    // A component wrong by 10⁻³ (a typo, not rounding) is still refused at its line.
    let first = "0.00000 0.00000 0.08716 0.99619";
    assert!(text.contains(first));
    let bad = text.replacen(first, "0.00000 0.00000 0.08716 0.99719", 1);
    match read_aem(bad.as_bytes()) {
        Err(FormatError::NonUnitQuaternion { at, norm, .. }) => {
            assert_eq!(
                at,
                Position::Line(1 + bad.lines().position(|l| l.ends_with("0.99719")).expect("line"))
            );
            assert!((norm - 1.0).abs() > 1e-4);
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}
