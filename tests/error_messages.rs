//! The messages of every error that carries a float (issue 13): floats print compactly, as the
//! shortest decimal that reads back as the same value, positionally for `1e-4 ≤ |x| < 1e15` and
//! in scientific notation otherwise (`1e-300`, never a 300-digit expansion).
//!
//! Each expected string is written out by hand from the variant's documented message and the
//! rule above (`f64::MAX` is 1.7976931348623157e308, its shortest round-trip form; 2⁶⁴ is
//! 18446744073709551616, shortest 1.8446744073709552e19), so a change of wording or of the
//! number format fails here.

use pseudonoise::analytic::AnalyticError;
use pseudonoise::estimation::EstimationError;
use pseudonoise::io::{FormatError, Position};
use pseudonoise::three_axis::ThreeAxisError;
use pseudonoise::{Error, Propagation};

fn check<E: std::fmt::Display>(cases: &[(E, &str)]) {
    for (e, text) in cases {
        assert_eq!(e.to_string(), *text);
    }
}

#[test]
fn model_errors() {
    check(&[
        (Error::NonFinite { parameter: "phase", value: f64::NAN }, "`phase` must be finite, got NaN"),
        (
            Error::NonPositive { parameter: "interval", value: -1e-300 },
            "`interval` must be positive, got -1e-300",
        ),
        (
            Error::Negative { parameter: "amplitude", value: -0.25 },
            "`amplitude` must not be negative, got -0.25",
        ),
        (
            Error::ResolutionTooCoarse { resolution: 2.0, interval: 1e-5 },
            "time-tag resolution 2 s exceeds the sample interval 1e-5 s",
        ),
        (Error::InvertedSpan { start: 1e20, end: 0.5 }, "span end 0.5 s is not after its start 1e20 s"),
        (
            Error::InsufficientGyroData { mode: Propagation::Extrapolate, time: 1e-300 },
            "Extrapolate needs gyro samples around t = 1e-300 s that the gyro schedule does not have",
        ),
        (
            Error::OutOfRange {
                parameter: "frequency_hz",
                value: 5e-324,
                min: 5.562684646268003e-309,
                max: f64::MAX,
            },
            "`frequency_hz` = 5e-324 is outside the representable range [5.562684646268003e-309, 1.7976931348623157e308]",
        ),
        (
            Error::Unresolvable { index: 7, time: 1e30, interval: 0.1 },
            "sample 7 at t = 1e30 s is too far out for this float type to resolve the gyro interval of 0.1 s",
        ),
        (
            Error::OutOfReach { time: 1.0, interval: 1e-300 },
            "t = 1 s is out of reach of the gyro schedule with interval 1e-300 s: the samples around it would \
             need an index beyond the i64 range or a time beyond the float range",
        ),
    ]);
}

#[test]
fn analytic_errors() {
    check(&[
        (
            AnalyticError::ObservedBelowPseudonoise { observed: 1.5e-6, predicted: 0.000125 },
            "observed residual std 1.5e-6 is below the predicted pseudonoise std 0.000125",
        ),
        (AnalyticError::EmptyBand { low: 100.0, high: -1e300 }, "frequency band [100, -1e300] Hz is empty"),
        (
            AnalyticError::InvalidDensity { frequency: 123456789012345.6, value: f64::NEG_INFINITY },
            "the PSD is negative or non-finite at 123456789012345.6 Hz: -inf",
        ),
        (
            AnalyticError::NotConverged { estimate: 3.0e-12, error_bound: 1e-13, tolerance: 0.0 },
            "PSD integral did not converge: estimate 3e-12, error bound 1e-13 > tolerance 0",
        ),
        (
            AnalyticError::NonFiniteVibration { time: 4.83, value: f64::NAN },
            "the vibration is not finite: the pseudonoise of the measurement at t = 4.83 s is NaN",
        ),
        (
            AnalyticError::ResonanceBeyondRange { cadence: 2e300, limit: 2f64.powi(64) },
            "cadence 2e300 is the integer resonance p/1 with p beyond the u64 range: cadences must be below \
             1.8446744073709552e19",
        ),
        // Model errors are wrapped unchanged, message included.
        (
            AnalyticError::Model(Error::NonPositive { parameter: "span", value: 0.0 }),
            "`span` must be positive, got 0",
        ),
    ]);
}

#[test]
fn three_axis_errors() {
    check(&[
        (
            ThreeAxisError::ZeroVector { parameter: "axis", norm: 0.0 },
            "`axis` must be a non-zero finite vector, got norm 0",
        ),
        (
            ThreeAxisError::NonUnitVector { parameter: "boresight", norm: 1.0000001 },
            "`boresight` must be a unit vector, got norm 1.0000001",
        ),
        (
            ThreeAxisError::NonUnitQuaternion { parameter: "rotation", norm: 1e-300 },
            "`rotation` must be a unit quaternion, got norm 1e-300",
        ),
        (
            ThreeAxisError::NonOrthonormal { parameter: "alignment", deviation: 2.5e-7, determinant: -1.0 },
            "`alignment` must be a rotation matrix: |MᵀM − I| = 2.5e-7, det = -1",
        ),
        (
            ThreeAxisError::FieldOfView { half_angle: 1e16 },
            "field-of-view half-angle must lie in (0, π/2) rad, got 1e16",
        ),
        (
            ThreeAxisError::StarOutsideFieldOfView { star: 3, angle: 0.1, half_angle: 0.07 },
            "star 3 lies 0.1 rad from the boresight, outside the half-angle 0.07 rad",
        ),
        (
            ThreeAxisError::SpreadTooWide { spread: 0.0, half_angle: 0.0001 },
            "star spread 0 rad must be positive and below the half-angle 0.0001 rad",
        ),
    ]);
}

#[test]
fn estimation_errors() {
    check(&[
        (
            EstimationError::NonUnitQuaternion { parameter: "initial_attitude", norm: 0.0 },
            "`initial_attitude` must be a unit quaternion, got norm 0",
        ),
        (
            EstimationError::BehindTracker { index: 2, z: -1e-310 },
            "observation 2 is not in front of its tracker (z = -1e-310)",
        ),
        (
            EstimationError::IllConditioned { condition: f64::INFINITY, limit: 1e16 },
            "normal matrix condition number inf exceeds the limit 1e16",
        ),
        (
            EstimationError::IllConditioned { condition: 2.5e12, limit: 1e12 },
            "normal matrix condition number 2500000000000 exceeds the limit 1000000000000",
        ),
        // Positional below 1e15 (the old `{:e}` printed 1e0 for 1).
        (
            EstimationError::NotConverged { iterations: 20, step: 1.0 },
            "no convergence in 20 iterations (last step 1 rad)",
        ),
    ]);
}

#[test]
fn io_errors() {
    let at = Position::Line(4);
    check(&[
        (
            FormatError::NonFinite { at, field: "time", value: f64::INFINITY },
            "line 4, field `time`: must be finite, got inf",
        ),
        (
            FormatError::NonUnitVector { at, field: "x", norm: 0.999 },
            "line 4, field `x`: must be a unit vector, norm 0.999",
        ),
        (
            FormatError::NonUnitQuaternion { at, field: "q_w", norm: 1e200 },
            "line 4, field `q_w`: must be a unit quaternion, norm 1e200",
        ),
        (
            FormatError::BehindTracker { at, field: "x", z: -0.5 },
            "line 4, field `x`: direction is not in front of the tracker (z = -0.5)",
        ),
        (
            FormatError::Inconsistent { at, field: "rv_x", given: 1e-17, computed: 0.0 },
            "line 4, field `rv_x`: 1e-17 disagrees with 0 computed from the other fields",
        ),
        (
            FormatError::OutOfOrder { at, field: "time", value: 86399.5, previous: 1e15 },
            "line 4, field `time`: 86399.5 comes before 1e15 on the previous row",
        ),
        (
            FormatError::EpochOutOfRange { field: "second", value: 60.0, min: 0.0, max: 60.0 },
            "epoch `second` = 60 is outside [0, 60)",
        ),
    ]);
}

/// Issue 13: `Epoch::new` reported a parse error at `Position::Record(0)`; it names the calendar
/// field now, with no position.
#[test]
fn epoch_new_names_the_field() {
    use pseudonoise::io::Epoch;
    let range = |field, value, min, max| Err(FormatError::EpochOutOfRange { field, value, min, max });
    assert_eq!(Epoch::new(0, 1, 1, 0, 0, 0.0), range("year", 0.0, 1.0, 10_000.0));
    assert_eq!(Epoch::new(2026, 13, 1, 0, 0, 0.0), range("month", 13.0, 1.0, 13.0));
    // 2026 is no leap year (February has 28 days), 2024 is.
    assert_eq!(Epoch::new(2026, 2, 29, 0, 0, 0.0), range("day", 29.0, 1.0, 29.0));
    assert!(Epoch::new(2024, 2, 29, 0, 0, 0.0).is_ok());
    assert_eq!(Epoch::new(2026, 4, 31, 0, 0, 0.0), range("day", 31.0, 1.0, 31.0));
    assert_eq!(Epoch::new(2026, 1, 1, 24, 0, 0.0), range("hour", 24.0, 0.0, 24.0));
    assert_eq!(Epoch::new(2026, 1, 1, 0, 60, 0.0), range("minute", 60.0, 0.0, 60.0));
    assert_eq!(Epoch::new(2026, 1, 1, 0, 0, -1e-300), range("second", -1e-300, 0.0, 60.0));
    let Err(FormatError::EpochOutOfRange { field: "second", value, .. }) =
        Epoch::new(2026, 1, 1, 0, 0, f64::NAN)
    else {
        panic!("a NaN second is refused")
    };
    assert!(value.is_nan());
}

/// Issue 13: `OutsideSchedule`'s count is the schedule's size (it was the span's when the span's
/// last index overflowed; that case is an `OutOfRange` on `count` now).
#[test]
fn outside_schedule_counts_the_schedule() {
    use pseudonoise::{DisplacementSensor, Gyro, Schedule, Sinusoid, Span, residuals};
    let v = Sinusoid::unit(0.0_f64).expect("valid");
    let g = Gyro::ideal(Schedule::new(0.0, 0.3).expect("valid"));
    let bounded =
        DisplacementSensor::exact(Schedule::new(0.0, 0.07).expect("valid").with_count(10).expect("valid"));
    let mode = Propagation::Interpolate;
    let span = Span::Indices { first: 5, count: 20 };
    assert_eq!(
        residuals(&v, &g, &bounded, mode, span).err(),
        Some(Error::OutsideSchedule { index: 24, count: 10 })
    );
    // A last index of 1 + 2⁶⁴ − 2 does not exist in any schedule: the span's count is at fault,
    // at most i64::MAX − first + 1 = 2⁶³ − 1 (as f64: 2⁶³).
    let span = Span::Indices { first: 1, count: u64::MAX };
    let unbounded = DisplacementSensor::exact(Schedule::new(0.0, 0.07).expect("valid"));
    for s in [&bounded, &unbounded] {
        assert_eq!(
            residuals(&v, &g, s, mode, span).err(),
            Some(Error::OutOfRange {
                parameter: "count",
                value: u64::MAX as f64,
                min: 1.0,
                max: 2f64.powi(63)
            })
        );
    }
}
