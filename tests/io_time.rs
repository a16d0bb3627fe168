//! `io::Epoch` and `io::TimeSystem` (issue 16): UTC with its leap seconds, TAI, TT, GPS, TDB, the
//! calendar and day-of-year forms.
//!
//! Reference values come from the standards, not from the code under test:
//! - leap seconds and TAI − UTC: IERS Bulletin C (Bulletin C 49, January 2015: leap second at
//!   the end of 2015-06-30, TAI − UTC = 36 s from 2015-07-01; Bulletin C 52, July 2016: at the
//!   end of 2016-12-31, 37 s from 2017-01-01), and the IERS table of all of them since 1972
//!   (`Leap_Second.dat`: 10 s on 1972-01-01, 11 s on 1972-07-01, 12 s on 1973-01-01);
//! - TT = TAI + 32.184 s exactly (IAU 1991 Resolution A4);
//! - GPS = TAI − 19 s exactly, GPS time equal to UTC at its origin 1980-01-06T00:00:00
//!   (IS-GPS-200 §3.3.4), and GPS − UTC = 18 s since 2017 (the same 37 − 19);
//! - TDB − TT: the two-term approximation of the Explanatory Supplement to the Astronomical
//!   Almanac (1992) eq. 2.222-1, `0.001658 sin g + 0.000014 sin 2g` s with
//!   `g = 357.53° + 0.98560028° d` (d days from J2000.0), an independent parameterisation of the
//!   main annual term.
//!
//! Every offset computed in these tests is an exact integer plus a fraction representable in
//! `f64` (or a sum of two such), so equalities are exact unless a tolerance is stated.

use pseudonoise::Time;
use pseudonoise::io::{Epoch, FormatError, TimeSystem, tai_minus_utc};

fn utc(y: i32, mo: u32, d: u32, h: u32, mi: u32, s: f64) -> Epoch {
    Epoch::new(y, mo, d, h, mi, s).expect("valid UTC epoch")
}

fn in_system(system: TimeSystem, y: i32, mo: u32, d: u32, h: u32, mi: u32, s: f64) -> Epoch {
    Epoch::new_in(system, y, mo, d, h, mi, s).expect("valid epoch")
}

#[test]
fn end_of_2016_has_a_leap_second() {
    // Bulletin C 52: 2016-12-31T23:59:59, 23:59:60, 2017-01-01T00:00:00 are consecutive seconds.
    let before = utc(2016, 12, 31, 23, 59, 59.0);
    let leap = utc(2016, 12, 31, 23, 59, 60.0);
    let after = utc(2017, 1, 1, 0, 0, 0.0);
    assert_eq!(leap.seconds_since(&before), 1.0);
    assert_eq!(after.seconds_since(&leap), 1.0);
    assert_eq!(before.offset(Time::new(1.0)), leap);
    assert_eq!(before.offset(Time::new(1.5)).to_string(), "2016-12-31T23:59:60.500000000");
    assert_eq!(before.offset(Time::new(2.0)), after);
    // The run: from 23:00:00, t = 3600 s is the leap second and t = 3601 s midnight.
    let start = utc(2016, 12, 31, 23, 0, 0.0);
    assert_eq!(start.offset(Time::new(3600.0)).to_string(), "2016-12-31T23:59:60.000000000");
    assert_eq!(start.offset(Time::new(3601.0)).to_string(), "2017-01-01T00:00:00.000000000");
    assert_eq!(start.offset(Time::new(7200.0)).to_string(), "2017-01-01T00:59:59.000000000");
    // TAI − UTC: 36 s before, 37 s after.
    assert_eq!((tai_minus_utc(2016, 12, 31), tai_minus_utc(2017, 1, 1)), (Some(36), Some(37)));
    assert_eq!(before.to_system(TimeSystem::Tai).to_string(), "2017-01-01T00:00:35.000000000");
    assert_eq!(leap.to_system(TimeSystem::Tai).to_string(), "2017-01-01T00:00:36.000000000");
    assert_eq!(after.to_system(TimeSystem::Tai).to_string(), "2017-01-01T00:00:37.000000000");
    // Both CCSDS forms: day 366 of the leap year 2016.
    assert_eq!("2016-366T23:59:60".parse::<Epoch>(), Ok(leap));
    assert_eq!("2016-12-31T23:59:60.25Z".parse::<Epoch>(), Ok(utc(2016, 12, 31, 23, 59, 60.25)));
}

#[test]
fn end_of_june_2015_has_a_leap_second() {
    // Bulletin C 49: the UTC day 2015-06-30 lasts 86 401 s; TAI − UTC 35 s → 36 s.
    let day = utc(2015, 6, 30, 0, 0, 0.0);
    assert_eq!(utc(2015, 7, 1, 0, 0, 0.0).seconds_since(&day), 86_401.0);
    assert_eq!("2015-181T23:59:60.999".parse::<Epoch>(), Ok(utc(2015, 6, 30, 23, 59, 60.999)));
    assert_eq!((tai_minus_utc(2015, 6, 30), tai_minus_utc(2015, 7, 1)), (Some(35), Some(36)));
    // The day before and after have no leap second.
    assert_eq!(utc(2015, 7, 2, 0, 0, 0.0).seconds_since(&utc(2015, 7, 1, 0, 0, 0.0)), 86_400.0);
    assert_eq!(utc(2015, 6, 30, 0, 0, 0.0).seconds_since(&utc(2015, 6, 29, 0, 0, 0.0)), 86_400.0);
}

#[test]
fn year_1972_has_two_leap_seconds() {
    // Leap_Second.dat: 10 s on 1972-01-01, 11 s on 1972-07-01, 12 s on 1973-01-01. 1972 is a
    // leap year: 366 days and 2 s.
    let y1972 = utc(1972, 1, 1, 0, 0, 0.0);
    assert_eq!(utc(1973, 1, 1, 0, 0, 0.0).seconds_since(&y1972), 366.0 * 86_400.0 + 2.0);
    assert!(Epoch::new(1972, 6, 30, 23, 59, 60.0).is_ok() && Epoch::new(1972, 12, 31, 23, 59, 60.0).is_ok());
    assert_eq!(tai_minus_utc(1972, 1, 1), Some(10));
    assert_eq!(tai_minus_utc(1972, 7, 1), Some(11));
    assert_eq!(tai_minus_utc(1973, 1, 1), Some(12));
    assert_eq!(y1972.to_system(TimeSystem::Tai).to_string(), "1972-01-01T00:00:10.000000000");
}

#[test]
fn twenty_seven_leap_seconds_since_1972() {
    // From 10 s (1972-01-01) to 37 s (2017-01-01): 27 leap seconds in total. The UTC span is the
    // TAI span shortened by 10 s at the start and lengthened by 37 s at the end.
    let a = utc(1972, 1, 1, 0, 0, 0.0);
    let b = utc(2026, 12, 16, 0, 0, 0.0);
    let tai = |y, mo, d| in_system(TimeSystem::Tai, y, mo, d, 0, 0, 0.0);
    let labels = tai(2026, 12, 16).seconds_since(&tai(1972, 1, 1));
    assert_eq!(b.seconds_since(&a), labels + 27.0);
    // Counting 86 400 s per day from 1972 falls 27 s short of the same UTC label.
    assert_eq!(a.offset(Time::new(labels)).to_string(), "2026-12-15T23:59:33.000000000");
}

#[test]
fn tai_minus_utc_is_37_s_after_2017() {
    for (y, mo, d) in [(2017, 1, 1), (2020, 2, 29), (2026, 12, 16)] {
        assert_eq!(tai_minus_utc(y, mo, d), Some(37));
        let e = utc(y, mo, d, 12, 0, 0.0);
        let tai = e.to_system(TimeSystem::Tai);
        assert_eq!(tai.seconds_since(&e), 0.0, "the same instant");
        assert_eq!(tai.to_string(), format!("{y:04}-{mo:02}-{d:02}T12:00:37.000000000"));
    }
}

#[test]
fn tt_and_gps_are_fixed_offsets_of_tai() {
    let tai = in_system(TimeSystem::Tai, 2020, 6, 1, 0, 0, 0.0);
    // TT = TAI + 32.184 s.
    let tt = tai.to_system(TimeSystem::Tt);
    assert_eq!(tt.to_string(), "2020-06-01T00:00:32.184000000");
    assert_eq!(tt.seconds_since(&tai), 0.0);
    // GPS = TAI − 19 s.
    assert_eq!(tai.to_system(TimeSystem::Gps).to_string(), "2020-05-31T23:59:41.000000000");
    // GPS time was UTC at its origin, and is 18 s ahead of UTC since 2017.
    let origin = utc(1980, 1, 6, 0, 0, 0.0);
    assert_eq!(origin.to_system(TimeSystem::Gps), in_system(TimeSystem::Gps, 1980, 1, 6, 0, 0, 0.0));
    assert_eq!(
        utc(2017, 1, 1, 0, 0, 0.0).to_system(TimeSystem::Gps).to_string(),
        "2017-01-01T00:00:18.000000000"
    );
    // J2000.0 is 2000-01-01T12:00:00 TT = 11:59:27.816 TAI = 11:58:55.816 UTC (TAI − UTC = 32 s).
    let j2000 = in_system(TimeSystem::Tt, 2000, 1, 1, 12, 0, 0.0);
    assert_eq!(j2000.to_system(TimeSystem::Utc).to_string(), "2000-01-01T11:58:55.816000000");
    // Round trips through every system return the label (to the nanosecond of the display).
    for s in TimeSystem::ALL {
        for t in TimeSystem::ALL {
            let back = j2000.to_system(s).to_system(t).to_system(TimeSystem::Tt);
            assert_eq!(back.to_string(), j2000.to_string(), "{s} → {t}");
        }
    }
}

#[test]
fn tdb_follows_the_annual_term() {
    // TDB − TT against the Explanatory Supplement's two-term formula. The code's series (USNO
    // Circular 179 eq. 2.6) adds planetary terms of 22, 5, 5 and 2 µs and a secular one below
    // 1 µs per century over this span: 50 µs covers their sum (34 µs) with margin, while an
    // error in the main 1.657 ms term (sign, phase of a month, a factor) would exceed it.
    let mut largest: f64 = 0.0;
    for k in 0..200 {
        let d = -7_300.0 + 73.0 * f64::from(k); // 1980 to 2020, every 73 days
        let tt = in_system(TimeSystem::Tt, 2000, 1, 1, 12, 0, 0.0).offset(Time::new(d * 86_400.0));
        let tdb = tt.to_system(TimeSystem::Tdb);
        // The TDB label minus the TT label: both uniform, so compare on the same calendar.
        let as_tt_label: Epoch = Epoch::parse_in(&tdb.to_string(), TimeSystem::Tt).expect("label");
        let dt = as_tt_label.seconds_since(&tt);
        let g = (357.53 + 0.985_600_28 * d).to_radians();
        let reference = 0.001_658 * g.sin() + 0.000_014 * (2.0 * g).sin();
        assert!((dt - reference).abs() < 50e-6, "day {d}: {dt} vs {reference}");
        largest = largest.max(dt.abs());
        // TDB → TT inverts TT → TDB to well below the written nanosecond.
        assert!(tdb.seconds_since(&tt).abs() < 1e-9, "day {d}");
        assert_eq!(tdb.to_system(TimeSystem::Tt).to_string(), tt.to_string());
    }
    assert!(largest > 1.6e-3 && largest < 1.8e-3, "{largest}");
}

#[test]
fn second_60_only_at_a_utc_leap_second() {
    let not_leap = |text: &str, system: TimeSystem| match Epoch::parse_in(text, system) {
        Err(e @ FormatError::NotALeapSecond { .. }) => {
            let m = e.to_string();
            assert!(!m.contains('\n') && m.contains(text) && m.contains(system.as_str()), "{m}");
        }
        other => panic!("{text} in {system}: {other:?}"),
    };
    not_leap("2017-12-31T23:59:60", TimeSystem::Utc); // no leap second at the end of 2017
    not_leap("2015-12-31T23:59:60", TimeSystem::Utc); // 2015's was in June
    not_leap("2016-12-31T12:00:60", TimeSystem::Utc); // not at 23:59
    not_leap("2016-12-30T23:59:60", TimeSystem::Utc); // one day early
    for s in [TimeSystem::Tai, TimeSystem::Tt, TimeSystem::Gps, TimeSystem::Tdb] {
        not_leap("2016-12-31T23:59:60", s); // uniform time scales have none
    }
    // Past the leap second itself: not an epoch at all.
    for bad in [
        "2016-12-31T23:59:61",
        "2016-12-31T23:59:60x",
        "2015-366T00:00:00",
        "2016-000T00:00:00",
        "2016-367T00:00:00",
        "2016-1T00:00:00",
    ] {
        assert_eq!(bad.parse::<Epoch>(), Err(FormatError::NotAnEpoch { text: bad.into() }), "{bad}");
    }
    // `Epoch::new` names the second's range, one past 60 only at a leap second.
    assert_eq!(
        Epoch::new(2017, 12, 31, 23, 59, 60.0),
        Err(FormatError::EpochOutOfRange { field: "second", value: 60.0, min: 0.0, max: 60.0 })
    );
    assert_eq!(
        Epoch::new(2016, 12, 31, 23, 59, 61.0),
        Err(FormatError::EpochOutOfRange { field: "second", value: 61.0, min: 0.0, max: 61.0 })
    );
}

#[test]
fn day_of_year_form_matches_the_calendar() {
    for (doy, cal) in [
        ("2026-001T00:00:00", "2026-01-01T00:00:00"),
        ("2026-059T06:00:00.5", "2026-02-28T06:00:00.5"),
        ("2026-060T06:00:00", "2026-03-01T06:00:00"),
        ("2024-060T06:00:00", "2024-02-29T06:00:00"),
        ("2024-366T23:59:59", "2024-12-31T23:59:59"),
    ] {
        assert_eq!(doy.parse::<Epoch>(), cal.parse::<Epoch>(), "{doy}");
        assert!(doy.parse::<Epoch>().is_ok(), "{doy}");
    }
}

#[test]
fn epochs_of_different_systems_are_not_ordered() {
    let a = utc(2020, 1, 1, 0, 0, 0.0);
    let b = a.to_system(TimeSystem::Tai);
    assert_eq!(a.partial_cmp(&b), None);
    assert_ne!(a, b); // equality is of the label and the system
    assert!(a < a.offset(Time::new(1e-9)));
    assert_eq!(b.seconds_since(&a), 0.0);
    assert_eq!(b.time_since(&a), Time::new(0.0));
    assert_eq!(TimeSystem::from_keyword("TDB"), Some(TimeSystem::Tdb));
    assert_eq!(TimeSystem::from_keyword("TCB"), None);
    assert_eq!(TimeSystem::from_keyword("utc"), None); // the keyword values are upper case
}
