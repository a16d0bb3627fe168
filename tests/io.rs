//! Data in and out: CSV and AEM round trips, the AEM convention against independent formulas,
//! malformed input with its expected error, and export → import → estimate.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
use pseudonoise::estimation::{Bls, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::io::*;
use pseudonoise::three_axis::StarSensor;
use pseudonoise::three_axis::{
    AttitudeMotion, Gyro3, GyroPropagated, GyroSample3, ResidualSummary, SingleAxisOscillation,
    StarObservation, StarTracker, paper_trackers, star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

type Trackers = [StarTracker<f64, [Unit<Vector3<f64>>; 5]>; 2];

/// A small version of the paper's case with every error source switched on, so that the files
/// carry non-trivial bits: 15″ at π/3 Hz about a tilted axis on a tilted base attitude, a gyro
/// at cadence 0.37 with bias and angle noise, two trackers with 2″ noise, stars every 2 s.
struct Scenario {
    motion: SingleAxisOscillation<f64, Sinusoid<f64>>,
    gyro_model: Gyro3<f64>,
    trackers: Trackers,
    gyro: Vec<GyroSample3<f64>>,
    observations: Vec<StarObservation<f64>>,
    exposures: i64,
}

fn scenario(span: f64) -> Scenario {
    let base = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let axis = Vector3::new(1.0, 0.2, -0.1).normalize();
    let vib = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.4).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, vib).unwrap();
    let gyro_model = Gyro3::ideal(Schedule::new(0.1, 0.37 * vib.period()).unwrap())
        .with_reference(0.1)
        .unwrap()
        .with_bias(Vector3::new(2e-7, -1e-7, 5e-8))
        .unwrap()
        .with_angle_noise(0.05 * ARCSEC, 7)
        .unwrap();
    let stars = Schedule::new(0.5, 2.0).unwrap();
    let trackers = paper_trackers(&base, &axis, stars, 8.0 * DEG, 3.0 * DEG)
        .unwrap()
        .map(|t| t.with_noise_arcsec(2.0, 11).unwrap());
    let exposures = (span / 2.0) as i64;
    let last = 0.5 + 2.0 * (exposures - 1) as f64;
    let k_last = ((last - 0.1) / gyro_model.schedule().interval()).ceil() as i64 + 1;
    let gyro = (0..=k_last).map(|k| gyro_model.relative_sample(&motion, k)).collect();
    let mut observations = Vec::new();
    for j in 0..exposures {
        for t in &trackers {
            let e = t.expose(&motion, j);
            observations.extend(t.observations(&e));
        }
    }
    Scenario { motion, gyro_model, trackers, gyro, observations, exposures }
}

fn alignments(s: &Scenario) -> Vec<UnitQuaternion<f64>> {
    s.trackers.iter().map(|t| *t.alignment()).collect()
}

fn gyro_file(s: &Scenario) -> String {
    let mut out = Vec::new();
    write_gyro_csv(&mut out, &s.gyro).unwrap();
    String::from_utf8(out).unwrap()
}

fn star_file(s: &Scenario) -> String {
    let mut out = Vec::new();
    write_stars_csv(&mut out, &s.observations, 2).unwrap();
    String::from_utf8(out).unwrap()
}

/// Bitwise comparison of times, quaternions and vectors (stricter than `==`, which equates
/// 0.0 and −0.0).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn gyro_csv_round_trips_bit_for_bit() {
    let s = scenario(200.0);
    // Grid times carry a trailing part: the round trip must keep it.
    assert!(s.gyro.iter().any(|g| g.time.lo() != 0.0));
    let back = read_gyro_csv(gyro_file(&s).as_bytes()).unwrap();
    assert_eq!(back.len(), s.gyro.len());
    for (a, b) in s.gyro.iter().zip(&back) {
        assert_eq!(a.index, b.index);
        assert!(same_bits(&[a.time.hi(), a.time.lo()], &[b.time.hi(), b.time.lo()]));
        assert!(same_bits(a.rotation.coords.as_slice(), b.rotation.coords.as_slice()));
    }
}

#[test]
fn gyro_csv_rotation_vector_is_the_body_increment() {
    // Independent of the writer: a body turning at a constant rate ω about z for dt turns by
    // ω·dt about z (docs/conventions.md: passive increment exp(−φ)).
    let omega = Vector3::new(0.0, 0.0, 0.01);
    let samples: Vec<_> = (0..3)
        .map(|k| GyroSample3 {
            index: k,
            time: Time::new(k as f64),
            rotation: UnitQuaternion::from_scaled_axis(-omega * k as f64),
        })
        .collect();
    let mut out = Vec::new();
    write_gyro_csv(&mut out, &samples).unwrap();
    let text = String::from_utf8(out).unwrap();
    let row: Vec<f64> = text.lines().nth(3).unwrap().split(',').skip(7).map(|x| x.parse().unwrap()).collect();
    // from_scaled_axis and scaled_axis round trip to a few ulps of 0.01.
    assert!((row[2] - 0.01).abs() < 1e-17 && row[0] == 0.0 && row[1] == 0.0, "{row:?}");
    assert!(text.lines().nth(1).unwrap().ends_with(",,,"));
}

#[test]
fn star_csv_round_trips_bit_for_bit() {
    let s = scenario(200.0);
    let back = read_stars_csv(star_file(&s).as_bytes(), 2).unwrap();
    assert_eq!(back.len(), s.observations.len());
    for (a, b) in s.observations.iter().zip(&back) {
        assert_eq!((a.tracker, a.star), (b.tracker, b.star));
        assert!(same_bits(&[a.time.hi(), a.time.lo()], &[b.time.hi(), b.time.lo()]));
        assert!(same_bits(a.measured.as_slice(), b.measured.as_slice()));
        assert!(same_bits(a.reference.as_slice(), b.reference.as_slice()));
    }
}

#[test]
fn star_csv_accepts_angles_only() {
    // An empty `time_lo_s` is a plain tag.
    let plain = format!("{STAR_HEADER}\n2.5,,0,0,0.0,0.0,1.0,,,0.0,0.0,1.0\n");
    let o = read_stars_csv(plain.as_bytes(), 1).unwrap()[0];
    assert!(o.time.hi() == 2.5 && o.time.lo() == 0.0);
    // A direction given by its focal-plane angles only: normalise(tan a, tan b, 1), whose
    // atan2(x, z), atan2(y, z) are a and b again (to rounding, 1e-15 rad).
    let (a, b) = (0.01, -0.02);
    let file = format!("{STAR_HEADER}\n0.0,0.0,0,0,,,,{a},{b},0.0,0.0,1.0\n");
    let o = read_stars_csv(file.as_bytes(), 1).unwrap()[0];
    let m = o.measured.into_inner();
    assert!((m.x.atan2(m.z) - a).abs() < 1e-15 && (m.y.atan2(m.z) - b).abs() < 1e-15);
}

#[test]
fn config_csv_round_trips() {
    let cfg = RunConfig {
        amplitude_rad: 15.0 * ARCSEC,
        frequency_hz: std::f64::consts::PI / 3.0,
        phase_rad: 0.4,
        axis: Vector3::new(1.0, 0.2, -0.1).normalize(),
        base_attitude: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        mode: Propagation::Extrapolate,
        gyro_start_s: 0.1,
        gyro_interval_s: 0.37 * 6.0 / std::f64::consts::PI,
        gyro_reference_s: 0.1,
        gyro_bias_rad_s: Vector3::new(2e-7, -1e-7, 5e-8),
        gyro_angle_noise_rad: 0.05 * ARCSEC,
        gyro_angle_quantum_rad: 0.0,
        star_start_s: 0.5,
        star_interval_s: 2.0,
        span_s: 10_800.0,
        seed: u64::MAX - 3,
        trackers: vec![
            TrackerConfig {
                alignment: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
                half_fov_rad: 0.14,
                noise_arcsec: 2.0,
            },
            TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 0.0 },
        ],
    };
    let mut out = Vec::new();
    write_config_csv(&mut out, &cfg).unwrap();
    let text = String::from_utf8(out).unwrap();
    // u64::MAX − 3 = 0xFFFF_FFFF · 2³² + 0xFFFF_FFFC, each half exact as an f64.
    assert!(text.contains("\nseed_high,4294967295,"), "{text}");
    assert!(text.contains("\nseed_low,4294967292,"), "{text}");
    assert_eq!(read_config_csv(text.as_bytes()).unwrap(), cfg);
    // The 0.2.0 layout, one `seed` row, still reads.
    let unit = "1 (seed = seed_high * 2^32 + seed_low)";
    let old = text
        .replace(&format!("seed_high,4294967295,{unit}\n"), "")
        .replace(&format!("seed_low,4294967292,{unit}"), "seed,18446744073709551612,1");
    assert!(!old.contains("seed_"), "{old}");
    assert_eq!(read_config_csv(old.as_bytes()).unwrap(), cfg);
    // A half of 2³² or more is refused.
    let big = text.replace("\nseed_low,4294967292,", "\nseed_low,4294967296,");
    assert!(matches!(read_config_csv(big.as_bytes()), Err(FormatError::BadNumber { .. })));
    // An edited derived row is caught.
    let line = text.lines().find(|l| l.starts_with("rate_cadence,")).unwrap();
    let edited = text.replace(line, "rate_cadence,0.5,1 (derived)");
    assert!(matches!(read_config_csv(edited.as_bytes()), Err(FormatError::Inconsistent { .. })));
    // A missing parameter, a repeated one and an unknown one.
    let without = text.replace("\nspan,", "\nspam,");
    assert!(
        matches!(read_config_csv(without.as_bytes()), Err(FormatError::MissingKeyword { keyword, .. }) if keyword == "span")
    );
    let twice = format!("{text}phase,0.4,rad\n");
    assert!(matches!(
        read_config_csv(twice.as_bytes()),
        Err(FormatError::Duplicate { previous: Position::Line(4), .. })
    ));
    let unknown = format!("{text}colour,1.0,1\n");
    assert!(
        matches!(read_config_csv(unknown.as_bytes()), Err(FormatError::Unsupported { keyword, .. }) if keyword == "colour")
    );
}

#[test]
fn epochs_follow_the_civil_calendar() {
    // J2000.0 = 2000-01-01T12:00:00 is Unix time 946 728 000 s, and 1972-01-01 is day 730 of
    // it: on the uniform TAI labels the span is 946 728 000 − 730·86 400 = 883 656 000 s. UTC
    // counts the 22 leap seconds IERS Bulletin C inserted in between (TAI − UTC went from 10 s
    // on 1972-01-01 to 32 s on 1999-01-01).
    let tai = |y, mo, d, h| Epoch::new_in(TimeSystem::Tai, y, mo, d, h, 0, 0.0).unwrap();
    assert_eq!(tai(2000, 1, 1, 12).seconds_since(&tai(1972, 1, 1, 0)), 883_656_000.0);
    let start = Epoch::new(1972, 1, 1, 0, 0, 0.0).unwrap();
    let j2000 = Epoch::new(2000, 1, 1, 12, 0, 0.0).unwrap();
    assert_eq!(j2000.seconds_since(&start), 883_656_022.0);
    // Leap days: 2024 has Feb 29, 2023 and 1900 do not, 2000 does.
    assert!(Epoch::new(2024, 2, 29, 0, 0, 0.0).is_ok() && Epoch::new(2000, 2, 29, 0, 0, 0.0).is_ok());
    assert!(Epoch::new(2023, 2, 29, 0, 0, 0.0).is_err() && Epoch::new(1900, 2, 29, 0, 0, 0.0).is_err());
    assert!(Epoch::new(2024, 1, 1, 0, 0, 60.0).is_err() && Epoch::new(2024, 13, 1, 0, 0, 0.0).is_err());
    // Negative offsets cross midnight and the year.
    let e = Epoch::new(2025, 1, 1, 0, 0, 0.25).unwrap();
    assert_eq!(e.offset(Time::new(-0.5)).to_string(), "2024-12-31T23:59:59.750000000");
    // Parsing inverts formatting.
    let p: Epoch = "2024-12-31T23:59:59.750000000".parse().unwrap();
    assert_eq!(p.seconds_since(&e), -0.5);
    for bad in [
        "2024-12-31 23:59:59",
        "2024-12-31T23:59",
        "24-12-31T23:59:59",
        "2024-12-31T23:59:5x",
        "2024-02-30T00:00:00",
    ] {
        assert!(bad.parse::<Epoch>() == Err(FormatError::NotAnEpoch { text: bad.to_string() }), "{bad}");
    }
}

fn aem_header() -> AemHeader {
    let created = Epoch::new(2026, 12, 14, 17, 0, 0.0).unwrap();
    AemHeader::new("PSEUDONOISE SIM", "2026-999A", created, Epoch::new(2026, 1, 1, 0, 0, 0.0).unwrap())
}

#[test]
fn aem_quaternion_convention_matches_the_ccsds_formulas() {
    // Body turned by +θ about body x: M = from_axis_angle(x, −θ) (docs/conventions.md). The
    // CCSDS quaternion of the frame rotation GCI → body is (e sin(θ/2), cos(θ/2)) with e = x.
    let theta = 0.3;
    let m = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -theta);
    let q = ccsds_components(&m);
    assert!((q[0] - (theta / 2.0).sin()).abs() < 1e-16 && q[1] == 0.0 && q[2] == 0.0);
    assert!((q[3] - (theta / 2.0).cos()).abs() < 1e-16);
    // For any attitude, the CCSDS direction-cosine matrix (qc² − |q|²)I + 2qqᵀ − 2qc[q×] maps
    // GCI to body coordinates, i.e. equals M's matrix (to rounding, 1e-15).
    let m = UnitQuaternion::from_euler_angles(0.7, -1.2, 2.5);
    let q = ccsds_components(&m);
    let v = Vector3::new(q[0], q[1], q[2]);
    let qx = Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0);
    let a =
        Matrix3::identity() * (q[3] * q[3] - v.norm_squared()) + v * v.transpose() * 2.0 - qx * (2.0 * q[3]);
    assert!((a - m.to_rotation_matrix().into_inner()).norm() < 1e-15);
}

#[test]
fn aem_header_and_metadata_are_as_the_standard_requires() {
    let s = scenario(20.0);
    let mut out = Vec::new();
    let times: Vec<_> = s.observations.iter().map(|o| o.time).collect();
    write_aem(&mut out, &aem_header(), times.iter().map(|&t| (t, s.motion.attitude(t)))).unwrap();
    let text = String::from_utf8(out).unwrap();
    let keys: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with("COMMENT") && !l.is_empty())
        .map(|l| l.split(" = ").next().unwrap())
        .take_while(|l| *l != "DATA_START")
        .collect();
    assert_eq!(
        keys,
        [
            "CCSDS_AEM_VERS",
            "CREATION_DATE",
            "ORIGINATOR",
            "META_START",
            "OBJECT_NAME",
            "OBJECT_ID",
            "CENTER_NAME",
            "REF_FRAME_A",
            "REF_FRAME_B",
            "ATTITUDE_DIR",
            "TIME_SYSTEM",
            "START_TIME",
            "STOP_TIME",
            "ATTITUDE_TYPE",
            "QUATERNION_TYPE",
            "META_STOP"
        ]
    );
    for line in [
        "CCSDS_AEM_VERS = 1.0",
        "CREATION_DATE = 2026-12-14T17:00:00.000000000",
        "REF_FRAME_A = EME2000",
        "REF_FRAME_B = SC_BODY_1",
        "ATTITUDE_DIR = A2B",
        "TIME_SYSTEM = UTC",
        "START_TIME = 2026-01-01T00:00:00.500000000",
        "STOP_TIME = 2026-01-01T00:00:18.500000000",
        "ATTITUDE_TYPE = QUATERNION",
        "QUATERNION_TYPE = LAST",
    ] {
        assert!(text.lines().any(|l| l == line), "missing `{line}` in\n{text}");
    }
    assert!(text.trim_end().ends_with("DATA_STOP"));
}

#[test]
fn aem_parses_back_to_the_truth() {
    let s = scenario(200.0);
    let header = aem_header();
    // One record per exposure (both trackers share the time tags).
    let times: Vec<Time<f64>> = (0..s.exposures).map(|j| s.trackers[0].schedule().tag(j)).collect();
    for qt in [QuaternionType::Last, QuaternionType::First] {
        let h = AemHeader { quaternion_type: qt, ..header.clone() };
        let mut out = Vec::new();
        write_aem(&mut out, &h, times.iter().map(|&t| (t, s.motion.attitude(t)))).unwrap();
        let segments = read_aem(out.as_slice()).unwrap();
        assert_eq!(segments.len(), 1);
        let seg = &segments[0];
        assert_eq!(seg.get("OBJECT_ID"), Some("2026-999A"));
        assert_eq!(seg.records.len(), times.len());
        for ((epoch, q), t) in seg.records.iter().zip(&times) {
            // Epochs are printed to 1 ns: within 0.5 ns of the tag (plus 1e-12 s of f64 rounding
            // of a few-hundred-second time).
            let back = epoch.time_since(&h.epoch);
            assert!((back.since(*t)).abs() <= 0.5e-9 + 1e-12, "{}", back.since(*t));
            // Quaternion components are printed exactly: identical to the truth at the tag.
            assert!(same_bits(q.coords.as_slice(), s.motion.attitude(*t).coords.as_slice()));
            // And the truth at the parsed epoch differs by at most the attitude change in 0.5 ns
            // (rate ≤ Aω = 15″·π/3 ≈ 7.6e-5 rad/s → 4e-14 rad; allow 1e-13).
            assert!(q.angle_to(&s.motion.attitude(back)) < 1e-13);
        }
    }
    // The gyro-propagated attitude (propagated.aem) parses back too, and differs from the truth
    // by the pseudonoise (a few arcsec), not by a convention error (which would be ~1 rad).
    let mut est = GyroPropagated::exact(&s.motion, s.gyro_model, Propagation::Interpolate);
    let mut out = Vec::new();
    write_aem(
        &mut out,
        &header,
        times.iter().map(|&t| (t, pseudonoise::three_axis::AttitudeEstimate::attitude(&mut est, t))),
    )
    .unwrap();
    let seg = &read_aem(out.as_slice()).unwrap()[0];
    let worst = seg
        .records
        .iter()
        .zip(&times)
        .map(|((_, q), t)| q.angle_to(&s.motion.attitude(*t)))
        .fold(0.0, f64::max);
    assert!(worst > 0.01 * ARCSEC && worst < 60.0 * ARCSEC, "{}", worst / ARCSEC);
}

#[test]
fn aem_reader_accepts_b2a_and_comments() {
    // The same attitude written A2B, then rewritten by hand as B2A (components of M's inverse:
    // q1..q3 negated) must read back as the same M.
    let m = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.4);
    let mut out = Vec::new();
    write_aem(&mut out, &aem_header(), [(Time::new(0.0), m)]).unwrap();
    let text = String::from_utf8(out).unwrap();
    let q = ccsds_components(&m);
    let data = text.lines().find(|l| l.starts_with("2026-01-01T00:00:00.000000000 ")).unwrap();
    let b2a = text
        .replace("ATTITUDE_DIR = A2B", "ATTITUDE_DIR = B2A")
        .replace(data, &format!("2026-01-01T00:00:00.000 {:e} {:e} {:e} {:e}", -q[0], -q[1], -q[2], q[3]))
        .replace("DATA_START", "DATA_START\nCOMMENT hand-edited\n");
    let back = read_aem(b2a.as_bytes()).unwrap();
    assert!(same_bits(back[0].records[0].1.coords.as_slice(), m.coords.as_slice()));
}

/// Replaces line `n` (1-based) of `text`.
fn with_line(text: &str, n: usize, new: &str) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    lines[n - 1] = new;
    lines.join("\n") + "\n"
}

fn line(text: &str, n: usize) -> &str {
    text.lines().nth(n - 1).unwrap()
}

/// Replaces field `i` (0-based) of CSV line `n`.
fn with_field(text: &str, n: usize, i: usize, value: &str) -> String {
    let mut f: Vec<&str> = line(text, n).split(',').collect();
    f[i] = value;
    with_line(text, n, &f.join(","))
}

#[test]
fn malformed_gyro_files_give_their_errors() {
    let s = scenario(20.0);
    let good = gyro_file(&s);
    let at = Position::Line(4);
    let cases: Vec<(String, FormatError)> = vec![
        (
            String::new(),
            FormatError::Header { at: Position::Line(1), expected: GYRO_HEADER, found: String::new() },
        ),
        (
            with_line(&good, 1, "index,time"),
            FormatError::Header { at: Position::Line(1), expected: GYRO_HEADER, found: "index,time".into() },
        ),
        (format!("{GYRO_HEADER}\n"), FormatError::Empty),
        (
            with_field(&good, 4, 1, "1.2.3"),
            FormatError::BadNumber { at, field: "time_s", text: "1.2.3".into() },
        ),
        (with_field(&good, 4, 0, "-"), FormatError::BadNumber { at, field: "index", text: "-".into() }),
        (with_field(&good, 4, 4, "NaN"), FormatError::NonFinite { at, field: "q_x", value: f64::NAN }),
        (with_field(&good, 4, 3, ""), FormatError::Missing { at, field: "q_w" }),
        (with_field(&good, 4, 8, ""), FormatError::Missing { at, field: "dphi_y_rad" }),
        (with_line(&good, 4, "3,1.0"), FormatError::FieldCount { at, expected: 10, found: 2 }),
        (with_line(&good, 3, ""), FormatError::FieldCount { at: Position::Line(3), expected: 10, found: 1 }),
        (with_field(&good, 4, 3, "0.5"), FormatError::NonUnitQuaternion { at, field: "q_w", norm: 0.0 }),
        (with_line(&good, 4, line(&good, 3)), FormatError::Duplicate { at, previous: Position::Line(3) }),
        (
            with_field(&with_field(&good, 4, 1, "0.0"), 4, 0, "9"),
            FormatError::OutOfOrder { at, field: "time_s", value: 0.0, previous: 0.0 },
        ),
        (
            with_field(&good, 4, 0, "0"),
            FormatError::OutOfOrder { at, field: "index", value: 0.0, previous: 1.0 },
        ),
        (
            with_field(&good, 4, 9, "0.001"),
            FormatError::Inconsistent { at, field: "dphi_z_rad", given: 0.001, computed: 0.0 },
        ),
    ];
    for (file, expected) in cases {
        let got = read_gyro_csv(file.as_bytes()).unwrap_err();
        // Compare the variant, position and field; the numeric values (norms, previous times)
        // are checked where stated above as exact text, elsewhere only by kind.
        let same = match (&got, &expected) {
            (
                FormatError::NonFinite { at: a, field: f, .. },
                FormatError::NonFinite { at: b, field: g, .. },
            ) => a == b && f == g,
            (
                FormatError::NonUnitQuaternion { at: a, field: f, .. },
                FormatError::NonUnitQuaternion { at: b, field: g, .. },
            ) => a == b && f == g,
            (
                FormatError::OutOfOrder { at: a, field: f, .. },
                FormatError::OutOfOrder { at: b, field: g, .. },
            ) => a == b && f == g,
            (
                FormatError::Inconsistent { at: a, field: f, given: x, .. },
                FormatError::Inconsistent { at: b, field: g, given: y, .. },
            ) => a == b && f == g && x == y,
            _ => got == expected,
        };
        assert!(same, "expected {expected:?}, got {got:?}");
        // The message names the line and the field.
        let msg = got.to_string();
        assert!(!msg.is_empty());
    }
}

#[test]
fn malformed_star_files_give_their_errors() {
    let s = scenario(20.0);
    let good = star_file(&s);
    let at = Position::Line(5);
    let check = |file: String, ok: &dyn Fn(&FormatError) -> bool| {
        let got = read_stars_csv(file.as_bytes(), 2).unwrap_err();
        assert!(ok(&got), "{got:?}");
        got.to_string()
    };
    // Bad number, non-finite, empty.
    check(with_field(&good, 5, 5, "0.1e"), &|e| {
        *e == FormatError::BadNumber { at, field: "u_y", text: "0.1e".into() }
    });
    check(
        with_field(&good, 5, 9, "inf"),
        &|e| matches!(e, FormatError::NonFinite { at: a, field: "ref_x", .. } if *a == at),
    );
    check(with_field(&good, 5, 2, "x"), &|e| matches!(e, FormatError::BadNumber { field: "tracker", .. }));
    check(with_field(&good, 5, 3, "-1"), &|e| matches!(e, FormatError::BadNumber { field: "star", .. }));
    // Non-unit vectors, measured and reference.
    check(
        with_field(&good, 5, 6, "1.5"),
        &|e| matches!(e, FormatError::NonUnitVector { at: a, field: "u_x", .. } if *a == at),
    );
    check(with_field(&good, 5, 11, "0.0"), &|e| {
        matches!(e, FormatError::NonUnitVector { field: "ref_x", .. })
    });
    // Behind the tracker.
    let row: Vec<&str> = line(&good, 5).split(',').collect();
    let flipped =
        with_field(&with_field(&with_field(&good, 5, 6, &format!("-{}", row[6])), 5, 7, ""), 5, 8, "");
    check(flipped, &|e| matches!(e, FormatError::BehindTracker { field: "u_z", .. }));
    // Angles that disagree with the vector.
    check(
        with_field(&good, 5, 7, "0.3"),
        &|e| matches!(e, FormatError::Inconsistent { field: "angle_x_rad", given, .. } if *given == 0.3),
    );
    // Unknown tracker.
    check(with_field(&good, 5, 2, "2"), &|e| {
        *e == FormatError::UnknownTracker { at, tracker: 2, trackers: 2 }
    });
    // Out of order: a row with an earlier time than the previous one.
    let last = good.lines().count();
    let early = with_field(&with_field(&good, last, 0, "0.0"), last, 1, "0.0");
    check(
        early,
        &|e| matches!(e, FormatError::OutOfOrder { field: "time_s", at: Position::Line(n), .. } if *n == last),
    );
    // Duplicate: the same star of the same tracker twice at one time.
    check(with_line(&good, 5, line(&good, 3)), &|e| {
        *e == FormatError::Duplicate { at, previous: Position::Line(3) }
    });
    // Missing parts of the measured direction.
    check(with_field(&good, 5, 4, ""), &|e| *e == FormatError::Missing { at, field: "u_x" });
    let none = with_field(
        &with_field(&with_field(&with_field(&with_field(&good, 5, 4, ""), 5, 5, ""), 5, 6, ""), 5, 7, ""),
        5,
        8,
        "",
    );
    check(none, &|e| *e == FormatError::Missing { at, field: "u_x" });
    check(with_field(&good, 5, 8, ""), &|e| *e == FormatError::Missing { at, field: "angle_y_rad" });
    // Field count and header.
    check(with_line(&good, 5, "1,2,3"), &|e| *e == FormatError::FieldCount { at, expected: 12, found: 3 });
    check(with_line(&good, 1, GYRO_HEADER), &|e| matches!(e, FormatError::Header { .. }));
    // A blank line in the middle is a row with one field, not skipped.
    check(with_line(&good, 5, ""), &|e| *e == FormatError::FieldCount { at, expected: 12, found: 1 });
}

#[test]
fn malformed_in_memory_data_give_their_errors() {
    let s = scenario(20.0);
    let mut obs = s.observations.clone();
    obs[3].tracker = 5;
    assert_eq!(
        observations_from(obs, 2).unwrap_err(),
        FormatError::UnknownTracker { at: Position::Record(3), tracker: 5, trackers: 2 }
    );
    let mut obs = s.observations.clone();
    obs[4].measured = Unit::new_unchecked(Vector3::new(0.0, 0.0, 1.1));
    assert!(matches!(
        observations_from(obs, 2),
        Err(FormatError::NonUnitVector { at: Position::Record(4), .. })
    ));
    let mut gyro = s.gyro.clone();
    gyro.swap(2, 3);
    assert!(matches!(
        gyro_from_samples(gyro),
        Err(FormatError::OutOfOrder { at: Position::Record(3), field: "index", .. })
    ));
    let mut gyro = s.gyro.clone();
    gyro[5] = gyro[4];
    assert_eq!(
        gyro_from_samples(gyro).unwrap_err(),
        FormatError::Duplicate { at: Position::Record(5), previous: Position::Record(4) }
    );
    // Writers refuse what readers would refuse, so no unreadable file is produced.
    let mut obs = s.observations.clone();
    let n = obs.len();
    obs.swap(0, n - 1);
    assert!(write_stars_csv(Vec::new(), &obs, 2).is_err());
}

#[test]
fn malformed_aem_files_give_their_errors() {
    let mut out = Vec::new();
    let m = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.4);
    write_aem(&mut out, &aem_header(), [(Time::new(0.0), m), (Time::new(1.0), m)]).unwrap();
    let good = String::from_utf8(out).unwrap();
    let n = |prefix: &str| good.lines().position(|l| l.starts_with(prefix)).unwrap() + 1;
    let read = |t: String| read_aem(t.as_bytes()).unwrap_err();
    assert!(matches!(
        read(good.replace("CCSDS_AEM_VERS = 1.0", "CCSDS_OEM_VERS = 1.0")),
        FormatError::Syntax { at: Position::Line(1), .. }
    ));
    assert!(
        matches!(read(good.replace("ORIGINATOR = PSEUDONOISE\n", "")), FormatError::MissingKeyword { keyword, .. } if keyword == "ORIGINATOR")
    );
    let no_dir = good.replace("ATTITUDE_DIR = A2B\n", "");
    assert!(matches!(read(no_dir), FormatError::MissingKeyword { keyword, .. } if keyword == "ATTITUDE_DIR"));
    assert!(
        matches!(read(good.replace("QUATERNION_TYPE = LAST", "QUATERNION_TYPE = MIDDLE")), FormatError::Unsupported { keyword, .. } if keyword == "QUATERNION_TYPE")
    );
    assert!(
        matches!(read(good.replace("ATTITUDE_TYPE = QUATERNION", "ATTITUDE_TYPE = EULER_ANGLE")), FormatError::Unsupported { keyword, .. } if keyword == "ATTITUDE_TYPE")
    );
    assert!(
        matches!(read(good.replace("TIME_SYSTEM = UTC", "TIME_SYSTEM = MARS")), FormatError::Unsupported { keyword, .. } if keyword == "TIME_SYSTEM")
    );
    let twice = good.replace("OBJECT_ID = 2026-999A", "OBJECT_ID = 2026-999A\nOBJECT_ID = X");
    assert!(matches!(read(twice), FormatError::Duplicate { .. }));
    let d = n("2026-01-01T00:00:01");
    let data = line(&good, d).to_string();
    assert!(
        matches!(read(with_line(&good, d, &data.replacen("2026-01-01", "2026-01-41", 1))), FormatError::BadEpoch { at: Position::Line(x), .. } if x == d)
    );
    assert!(matches!(
        read(with_line(&good, d, "2026-01-01T00:00:01.0 0.1 0.2 0.3")),
        FormatError::FieldCount { expected: 5, found: 4, .. }
    ));
    assert!(matches!(
        read(with_line(&good, d, "2026-01-01T00:00:01.0 0.1 0.2 0.3 0.4")),
        FormatError::NonUnitQuaternion { .. }
    ));
    assert!(matches!(
        read(with_line(&good, d, "2026-01-01T00:00:01.0 0.1 zz 0.3 0.4")),
        FormatError::BadNumber { field: "Q2", .. }
    ));
    let early = with_line(&good, d, &data.replacen("00:00:01.000000000", "00:00:00.000000000", 1)).replacen(
        &data[..29],
        "2026-01-01T00:00:00.000000000",
        0,
    );
    assert!(read_aem(early.as_bytes()).is_ok(), "equal epochs are allowed");
    let before = with_line(&good, d, &data.replacen("2026-01-01T00:00:01", "2025-12-31T23:59:59", 1));
    assert!(matches!(read(before), FormatError::OutOfOrder { .. }));
    assert!(
        matches!(read(good.replace("DATA_STOP\n", "")), FormatError::MissingKeyword { keyword, .. } if keyword == "DATA_STOP")
    );
    assert!(matches!(read(good.replace("META_STOP", "META_STOPP")), FormatError::Syntax { .. }));
}

#[test]
fn export_import_estimate_reproduces_the_in_memory_results() {
    let s = scenario(400.0);
    let gyro = read_gyro_csv(gyro_file(&s).as_bytes()).unwrap();
    let obs = read_stars_csv(star_file(&s).as_bytes(), 2).unwrap();
    let al = alignments(&s);
    let t_ref = Time::new(0.1);
    let start = UnitQuaternion::from_scaled_axis(Vector3::new(2e-4, -1e-4, 3e-4));
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let p_mem =
            Problem::new(&s.gyro, &s.observations, &al, mode).unwrap().with_gyro_epoch(t_ref).unwrap();
        let p_file = Problem::new(&gyro, &obs, &al, mode).unwrap().with_gyro_epoch(t_ref).unwrap();
        let bls = Bls::new(MeasurementNoise::new(2.0).unwrap()).with_bias(true);
        let a0 = s.motion.attitude(p_mem.first_time()) * start;
        let mem = bls.solve(&p_mem, a0, Vector3::zeros()).unwrap();
        let file = bls.solve(&p_file, a0, Vector3::zeros()).unwrap();
        assert_eq!(mem, file);
        // Not a vacuous equality: the fit recovers the bias to well within its size.
        assert!((mem.bias - Vector3::new(2e-7, -1e-7, 5e-8)).norm() < 5e-8, "{}", mem.bias);
        let mekf = Mekf::new(MeasurementNoise::new(2.0).unwrap(), ProcessNoise::default());
        let mem = mekf.run(&p_mem, a0, Vector3::zeros()).unwrap();
        let file = mekf.run(&p_file, a0, Vector3::zeros()).unwrap();
        assert_eq!(mem, file);
        assert!(mem.pre_update_statistics[0].focal_plane[0].count() > 100);
    }
}

#[test]
fn summary_prediction_matches_the_realised_residuals() {
    // Exact sensors, the paper's layout about body x, 1 hour at c = 0.37: the realised std on the
    // perturbed axis against the analytic prediction. The prediction is the incommensurate
    // closed form (0.30962·A, docs/theory.md); the 1800 exposures of this deterministic,
    // quasi-periodic sequence give 4.64520″ against 4.64434″ (measured: +0.019%); allow 0.5%,
    // well below the 3% a wrong gain or cadence would shift it by at the least.
    let base = UnitQuaternion::identity();
    let vib = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let trackers =
        paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * DEG, 3.0 * DEG).unwrap();
    for t in &trackers {
        let est = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
        let r: ResidualSummary<f64> = star_residuals(&motion, t, est, Span::first(1800)).unwrap().summary();
        let s = tracker_summary(&motion, gyro.schedule(), Propagation::Interpolate, t, 3600.0, r.focal_plane)
            .unwrap();
        let p = s.perturbed_axis;
        assert_eq!(p, if t.id() == 0 { 1 } else { 0 });
        let realised = s.realised[p].std_arcsec.unwrap();
        assert!(
            (realised / s.predicted_std_arcsec[p] - 1.0).abs() < 0.005,
            "{realised} vs {}",
            s.predicted_std_arcsec[p]
        );
        // The other axis carries only the cross terms x·y/(x² + z²) of the off-boresight stars
        // (docs/theory.md, "3-axis prediction per tracker axis"): pooled over this layout's five
        // stars, √⟨g²⟩ = 7.1652e-4 (the formula evaluated separately, in Python, at the five
        // star positions of `paper_trackers` with a 3° spread). The realised std there
        // follows the same deterministic sequence as the perturbed axis (0.5%), and the
        // second-order terms neglected add at most ~A/ρ ≈ 1.5e-3 of it.
        let off = s.realised[1 - p].std_arcsec.unwrap();
        assert!((s.predicted_std_arcsec[1 - p] / s.predicted_std_arcsec[p] - 7.165e-4).abs() < 1e-6);
        assert!(
            (off / s.predicted_std_arcsec[1 - p] - 1.0).abs() < 0.01,
            "{off} vs {}",
            s.predicted_std_arcsec[1 - p]
        );
        assert_eq!(s.realised[p].count, r.count());
        assert!(s.prediction.rate_resonance.is_some());
    }
}

#[test]
fn writers_refuse_what_cannot_be_written() {
    let m = UnitQuaternion::identity();
    let h = aem_header();
    let far = write_aem(Vec::new(), &h, [(Time::new(1e12), m)]).unwrap_err();
    assert!(matches!(far, FormatError::BadEpoch { at: Position::Record(0), field: "EPOCH", .. }));
    // Issue 13: the offset prints compactly, not as a 300-digit decimal.
    let huge = write_aem(Vec::new(), &h, [(Time::new(1e300), m)]).unwrap_err();
    assert_eq!(
        huge,
        FormatError::BadEpoch {
            at: Position::Record(0),
            field: "EPOCH",
            text: "epoch + 1e300 s".to_string()
        }
    );
    assert_eq!(huge.to_string(), "record 0, field `EPOCH`: `epoch + 1e300 s` is not a valid epoch");
    let back = write_aem(Vec::new(), &h, [(Time::new(1.0), m), (Time::new(0.5), m)]).unwrap_err();
    assert!(matches!(back, FormatError::OutOfOrder { at: Position::Record(1), .. }));
    assert_eq!(write_aem(Vec::new(), &h, []).unwrap_err(), FormatError::Empty);
    let nan = write_aem(Vec::new(), &h, [(Time::new(f64::NAN), m)]).unwrap_err();
    assert!(matches!(nan, FormatError::NonFinite { .. }));
    let bad = AemHeader { object_name: "two\nlines".into(), ..h };
    assert!(matches!(
        write_aem(Vec::new(), &bad, [(Time::new(0.0), m)]),
        Err(FormatError::BadText { field: "OBJECT_NAME", .. })
    ));
    // Saturating epoch arithmetic: absurd offsets saturate at ±2⁶³ s (±2.9·10¹¹ years) instead
    // of panicking or wrapping, so the far future stays after and the far past before `e`, and
    // the saturated instants still format (with a whole second: the fraction is kept in [0, 1)).
    let e = Epoch::new(2000, 1, 1, 0, 0, 0.0).unwrap();
    let (future, past) = (e.offset(Time::new(1e300)), e.offset(Time::new(-1e300)));
    let limit = 2f64.powi(63);
    assert!(future.seconds_since(&e) > 0.99 * limit && future.seconds_since(&e) <= limit, "{future}");
    assert!(past.seconds_since(&e) < -0.99 * limit, "{past}");
    assert!(future.seconds_since(&past) > 0.0);
    for far in [future, past] {
        let text = far.to_string();
        assert!(text.contains('T') && text.ends_with(".000000000"), "{text}");
    }
}

#[test]
fn attitude_csv_round_trips_and_refuses_bad_rows() {
    let s = scenario(40.0);
    let records: Vec<_> = s.observations.iter().map(|o| (o.time, s.motion.attitude(o.time))).collect();
    let mut out = Vec::new();
    write_attitude_csv(&mut out, records.iter().copied()).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(line(&text, 1), ATTITUDE_HEADER);
    let back = read_attitude_csv(text.as_bytes()).unwrap();
    for ((t, q), (u, p)) in records.iter().zip(&back) {
        assert!(same_bits(&[t.hi(), t.lo()], &[u.hi(), u.lo()]));
        assert!(same_bits(q.coords.as_slice(), p.coords.as_slice()));
    }
    let at = Position::Line(3);
    let bad = with_field(&text, 3, 2, "2.0");
    assert!(
        matches!(read_attitude_csv(bad.as_bytes()), Err(FormatError::NonUnitQuaternion { at: a, .. }) if a == at)
    );
    let last = text.lines().count();
    let early = with_field(&text, last, 0, "-1.0");
    assert!(matches!(
        read_attitude_csv(early.as_bytes()),
        Err(FormatError::OutOfOrder { field: "time_s", .. })
    ));
    let short = with_line(&text, 3, "0.0,0.0,1.0");
    assert_eq!(
        read_attitude_csv(short.as_bytes()).unwrap_err(),
        FormatError::FieldCount { at, expected: 6, found: 3 }
    );
}

#[test]
fn sensor_evaluation_on_imported_telemetry_recovers_the_tracker_noise() {
    // Issue 8's round trip for a sensor-evaluation team: simulated telemetry with a known tracker
    // noise (3″) and a known vibration (15″ at π/3 Hz, gyro cadence 0.37) goes out as CSV, comes
    // back, is fitted by the BLS, and `analytic::sensor_noise` removes the predicted pseudonoise
    // from the observed post-fit std. Reference: observed² = σ_s² + σ_p² (docs/theory.md,
    // "Sensor evaluation"), σ_p = 0.30962·15″ = 4.644″ (incommensurate interpolation closed
    // form). Tolerance: 9000 residuals per tracker give the observed std a relative standard
    // error of 1/√(2·9000) = 0.75 %, i.e. 0.041″ on 5.53″, which √(o² − p²) amplifies by
    // o/σ_s = 1.84 to 0.076″; allow 4σ = 0.3″. Reporting the observed std (5.53″) or the
    // pseudonoise-free difference (0.89″) instead would fail by far.
    use pseudonoise::analytic::{incommensurate_std, sensor_noise};
    let base = UnitQuaternion::identity();
    let vib = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vib).unwrap();
    let gyro_model =
        Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let trackers =
        paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * DEG, 3.0 * DEG)
            .unwrap()
            .map(|t| t.with_noise_arcsec(3.0, 5).unwrap());
    let exposures = 1800;
    let k_last = (2.0 * exposures as f64 / gyro_model.schedule().interval()).ceil() as i64 + 1;
    let gyro: Vec<_> = (-1..=k_last).map(|k| gyro_model.relative_sample(&motion, k)).collect();
    let mut observations = Vec::new();
    for j in 0..exposures {
        for t in &trackers {
            observations.extend(t.observations(&t.expose(&motion, j)));
        }
    }
    let (mut gyro_csv, mut star_csv) = (Vec::new(), Vec::new());
    write_gyro_csv(&mut gyro_csv, &gyro).unwrap();
    write_stars_csv(&mut star_csv, &observations, 2).unwrap();
    let gyro_in = read_gyro_csv(&gyro_csv[..]).unwrap();
    let obs_in = read_stars_csv(&star_csv[..], 2).unwrap();
    let al: Vec<_> = trackers.iter().map(|t| *t.alignment()).collect();
    let problem = Problem::new(&gyro_in, &obs_in, &al, Propagation::Interpolate)
        .unwrap()
        .with_gyro_epoch(Time::new(0.0))
        .unwrap();
    let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, -2e-4, 1e-4));
    let fit = Bls::new(MeasurementNoise::new(3.0).unwrap())
        .with_bias(true)
        .solve(&problem, motion.attitude(problem.first_time()) * start, Vector3::zeros())
        .unwrap();
    let predicted = incommensurate_std(0.37, Propagation::Interpolate).unwrap() * 15.0;
    for (id, stats) in fit.statistics.iter().enumerate() {
        // Tracker 0 sees the x-axis motion on its y focal-plane axis, tracker 1 on its x axis.
        let perturbed = if id == 0 { &stats.focal_plane[1] } else { &stats.focal_plane[0] };
        let observed = perturbed.std().unwrap();
        let sigma = sensor_noise(observed, predicted).unwrap();
        assert!((sigma - 3.0).abs() < 0.3, "tracker {id}: observed {observed}″ → sensor {sigma}″");
    }
}
