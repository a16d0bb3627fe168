//! The `approx` traits on the public value types compare every field.
//!
//! For each type: a value is close to itself and to a copy perturbed by far less than the
//! tolerance, under all three tests (`AbsDiffEq`, `RelativeEq`, `UlpsEq`); and a copy with any
//! single field changed is not close under the test given. A comparison that skipped a field would
//! fail the second check for that field. Perturbations are 10⁻⁶ relative (or a different integer),
//! 10¹⁰ times the default `f64` tolerances (ε = 2.2·10⁻¹⁶, 4 ulps), so the outcome cannot hinge on
//! rounding.

#[path = "common/star_data.rs"]
mod star_data;

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{Matrix6, Unit, UnitQuaternion, Vector2, Vector3};
use pseudonoise::analytic::{self, Method, Moments, Window};
use pseudonoise::estimation::{Bls, MeasurementNoise, MekfState, Problem};
use pseudonoise::three_axis::{GyroSample3, ResidualSummary, StarObservation, StarResidual};
use pseudonoise::{
    GyroSample, Measurement, Propagation, Residual, Schedule, Sinusoid, Statistics, Summary, Time,
};
use std::fmt::Debug;

/// Which test a field difference must fail.
#[derive(Clone, Copy, Debug)]
enum Test {
    /// All three.
    All,
    /// The absolute and ulps tests (a difference below the relative tolerance of a large value).
    AbsUlps,
}

fn close_all<V: RelativeEq + UlpsEq<Epsilon = f64> + Debug>(a: &V, b: &V) -> bool {
    a.abs_diff_eq(b, V::default_epsilon())
        && a.relative_eq(b, V::default_epsilon(), V::default_max_relative())
        && a.ulps_eq(b, V::default_epsilon(), V::default_max_ulps())
}

/// `base` is close to itself and to `near`; each of `changed` differs from it under its test.
fn check<V: RelativeEq + UlpsEq<Epsilon = f64> + Debug>(
    base: &V,
    near: Option<&V>,
    changed: &[(&str, V, Test)],
) {
    assert!(close_all(base, base), "{base:?} not close to itself");
    if let Some(near) = near {
        assert!(close_all(base, near), "{base:?} not close to {near:?}");
    }
    for (field, other, test) in changed {
        let eps = V::default_epsilon();
        let abs = base.abs_diff_eq(other, eps);
        let rel = base.relative_eq(other, eps, V::default_max_relative());
        let ulps = base.ulps_eq(other, eps, V::default_max_ulps());
        let caught = match test {
            Test::All => !abs && !rel && !ulps,
            Test::AbsUlps => !abs && !ulps,
        };
        assert!(
            caught,
            "a change of `{field}` is not detected ({test:?}): abs {abs}, rel {rel}, ulps {ulps}"
        );
    }
}

/// `x` changed by 10⁻⁶ relative (10⁻⁶ absolute at zero).
fn bump(x: f64) -> f64 {
    if x == 0.0 { 1e-6 } else { x * (1.0 + 1e-6) }
}

/// The next float above `x`: within 4 ulps and the default relative tolerance, and for |x| < 1
/// within the default absolute tolerance ε too.
fn ulp(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

#[test]
fn time() {
    let t = Time::on_grid(0.25, 0.1, 1_000_000_000);
    assert!(t.lo() != 0.0);
    let hi_only = Time::new(t.hi());
    check(&t, Some(&t), &[("hi", Time::new(bump(t.hi())), Test::All), ("lo", hi_only, Test::AbsUlps)]);
    // The absolute test sees the low part: the two differ by exactly |lo|.
    assert!(t.abs_diff_eq(&hi_only, t.lo().abs() * 1.01) && !t.abs_diff_eq(&hi_only, t.lo().abs() * 0.99));
}

#[test]
fn sinusoid() {
    let s = Sinusoid::new(1.5, 2.0, 0.3).unwrap();
    let near = Sinusoid::new(1.5, 2.0, ulp(0.3)).unwrap();
    check(
        &s,
        Some(&near),
        &[
            ("amplitude", Sinusoid::new(bump(1.5), 2.0, 0.3).unwrap(), Test::All),
            ("frequency", Sinusoid::new(1.5, bump(2.0), 0.3).unwrap(), Test::All),
            ("phase", Sinusoid::new(1.5, 2.0, bump(0.3)).unwrap(), Test::All),
        ],
    );
}

#[test]
fn statistics_and_summary() {
    let st = Statistics { count: 5, mean: 0.1, std: 0.7, rms: 0.71, min: -1.0, max: 1.2 };
    check(
        &st,
        Some(&Statistics { mean: ulp(0.1), ..st }),
        &[
            ("count", Statistics { count: 6, ..st }, Test::All),
            ("mean", Statistics { mean: bump(0.1), ..st }, Test::All),
            ("std", Statistics { std: bump(0.7), ..st }, Test::All),
            ("rms", Statistics { rms: bump(0.71), ..st }, Test::All),
            ("min", Statistics { min: bump(-1.0), ..st }, Test::All),
            ("max", Statistics { max: bump(1.2), ..st }, Test::All),
        ],
    );
    let data = [0.5, -1.0, 2.0, 0.25];
    let s: Summary<f64> = data.into_iter().collect();
    let with = |i: usize, x: f64| -> Summary<f64> {
        let mut d = data;
        d[i] = x;
        d.into_iter().collect()
    };
    let mut more = s;
    more.push(s.mean().unwrap()); // same mean, min, max; different count, std and rms
    check(
        &s,
        Some(&data.into_iter().rev().collect()),
        &[
            ("count", more, Test::All),
            ("min", with(1, bump(-1.0)), Test::All),
            ("max", with(2, bump(2.0)), Test::All),
            ("mean", with(0, bump(0.5)), Test::All),
            ("empty", Summary::new(), Test::All),
        ],
    );
    // Mean and std are each compared: shifting all data moves the mean only, scaling about the
    // mean moves the std (and rms) only.
    let m = s.mean().unwrap();
    let shifted: Summary<f64> = data.iter().map(|x| x + 1e-6).collect();
    let scaled: Summary<f64> = data.iter().map(|x| m + (x - m) * (1.0 + 1e-6)).collect();
    assert!(!close_all(&s, &shifted) && !close_all(&s, &scaled));
    let axes = ResidualSummary { focal_plane: [s, s], attitude_error: [s; 3] };
    check(
        &axes,
        None,
        &[
            ("x", ResidualSummary { focal_plane: [shifted, s], ..axes }, Test::All),
            ("y", ResidualSummary { focal_plane: [s, scaled], ..axes }, Test::All),
            ("attitude z", ResidualSummary { attitude_error: [s, s, shifted], ..axes }, Test::All),
        ],
    );
}

#[test]
fn analytic_results() {
    let m = Moments { mean: 0.2, std: 0.8 };
    check(
        &m,
        None,
        &[
            ("mean", Moments { mean: bump(0.2), ..m }, Test::All),
            ("std", Moments { std: bump(0.8), ..m }, Test::All),
        ],
    );
    let r = analytic::classify(0.5 + 1e-7, 0.5, Window::Duration(100.0)).unwrap();
    let detuned = analytic::classify(0.5 + bump(1e-7), 0.5, Window::Duration(100.0)).unwrap();
    let other_interval = analytic::classify(0.5 + 1e-7, bump(0.5), Window::Duration(100.0)).unwrap();
    let other_ratio = analytic::classify(1.0 / 3.0 + 1e-7, 0.5, Window::Duration(100.0)).unwrap();
    let other_verdict = analytic::classify(0.5 + 1e-7, 0.5, Window::Duration(1e9)).unwrap();
    assert_ne!(r.verdict(), other_verdict.verdict(), "test setup: the verdicts must differ");
    assert_eq!(r.detuning(), other_verdict.detuning());
    check(
        &r,
        None,
        &[
            ("detuning", detuned, Test::All),
            ("interval", other_interval, Test::All),
            ("nearest", other_ratio, Test::All),
            ("verdict", other_verdict, Test::All),
        ],
    );
    let vib = Sinusoid::new(1.0, 1.0, 0.0).unwrap();
    let gyro = Schedule::new(0.0, 0.5).unwrap();
    let sensor = Schedule::new(0.01, 0.7).unwrap();
    let p = analytic::predict(&vib, &gyro, Some(&sensor), Propagation::Interpolate, Window::Duration(100.0))
        .unwrap();
    assert!(p.rate_resonance.is_some() && p.sensor_resonance.is_some());
    check(
        &p,
        None,
        &[
            ("mean", analytic::Prediction { mean: bump(p.mean), ..p }, Test::All),
            ("std", analytic::Prediction { std: bump(p.std), ..p }, Test::All),
            ("method", analytic::Prediction { method: Method::Simulation { count: 1 }, ..p }, Test::All),
            ("rate_resonance", analytic::Prediction { rate_resonance: Some(detuned), ..p }, Test::All),
            ("sensor_resonance", analytic::Prediction { sensor_resonance: None, ..p }, Test::All),
        ],
    );
}

#[test]
fn one_dimensional_samples() {
    let t = Time::new(1.25);
    let g = GyroSample { index: 3, time: t, angle: 0.4 };
    check(
        &g,
        Some(&GyroSample { angle: ulp(0.4), ..g }),
        &[
            ("index", GyroSample { index: 4, ..g }, Test::All),
            ("time", GyroSample { time: Time::new(bump(1.25)), ..g }, Test::All),
            ("angle", GyroSample { angle: bump(0.4), ..g }, Test::All),
        ],
    );
    let m = Measurement { index: -2, time: t, value: -0.3 };
    check(
        &m,
        None,
        &[
            ("index", Measurement { index: 0, ..m }, Test::All),
            ("time", Measurement { time: Time::new(bump(1.25)), ..m }, Test::All),
            ("value", Measurement { value: bump(-0.3), ..m }, Test::All),
        ],
    );
    let r = Residual { index: 7, time: t, measured: 0.5, expected: 0.2, pseudonoise: 0.3 };
    check(
        &r,
        None,
        &[
            ("index", Residual { index: 8, ..r }, Test::All),
            ("time", Residual { time: Time::new(bump(1.25)), ..r }, Test::All),
            ("measured", Residual { measured: bump(0.5), ..r }, Test::All),
            ("expected", Residual { expected: bump(0.2), ..r }, Test::All),
            ("pseudonoise", Residual { pseudonoise: bump(0.3), ..r }, Test::All),
        ],
    );
}

#[test]
fn three_axis_data() {
    let t = Time::new(2.0);
    let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let g = GyroSample3 { index: 1, time: t, rotation: q };
    let turned = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 1e-6)) * q;
    check(
        &g,
        Some(&GyroSample3 { rotation: UnitQuaternion::new_unchecked(-q.into_inner()), ..g }),
        &[
            ("index", GyroSample3 { index: 2, ..g }, Test::All),
            ("time", GyroSample3 { time: Time::new(bump(2.0)), ..g }, Test::All),
            ("rotation", GyroSample3 { rotation: turned, ..g }, Test::All),
        ],
    );
    let d = Unit::new_normalize(Vector3::new(0.01, 0.02, 1.0));
    let tilted = Unit::new_normalize(Vector3::new(0.01 + 1e-6, 0.02, 1.0));
    let o = StarObservation { time: t, tracker: 1, star: 2, measured: d, reference: d };
    check(
        &o,
        None,
        &[
            ("time", StarObservation { time: Time::new(bump(2.0)), ..o }, Test::All),
            ("tracker", StarObservation { tracker: 0, ..o }, Test::All),
            ("star", StarObservation { star: 3, ..o }, Test::All),
            ("measured", StarObservation { measured: tilted, ..o }, Test::All),
            ("reference", StarObservation { reference: tilted, ..o }, Test::All),
        ],
    );
}

#[test]
fn estimation_results() {
    let d = Unit::new_normalize(Vector3::new(0.01, -0.02, 1.0));
    let tilted_d = Unit::new_normalize(Vector3::new(0.01, -0.02 + 1e-6, 1.0));
    let o = StarObservation { time: Time::new(2.0), tracker: 1, star: 3, measured: d, reference: d };
    let r = StarResidual {
        observation: o,
        exposure: Some(4),
        predicted: d,
        residual_arcsec: Vector2::new(0.5, -0.2),
        attitude_error_arcsec: Some(Vector3::new(0.1, 0.2, -0.3)),
    };
    check(
        &r,
        None,
        &[
            ("observation", StarResidual { observation: StarObservation { star: 0, ..o }, ..r }, Test::All),
            ("exposure", StarResidual { exposure: Some(5), ..r }, Test::All),
            ("no exposure", StarResidual { exposure: None, ..r }, Test::All),
            ("predicted", StarResidual { predicted: tilted_d, ..r }, Test::All),
            ("x", StarResidual { residual_arcsec: Vector2::new(bump(0.5), -0.2), ..r }, Test::All),
            ("y", StarResidual { residual_arcsec: Vector2::new(0.5, bump(-0.2)), ..r }, Test::All),
            (
                "error",
                StarResidual { attitude_error_arcsec: Some(Vector3::new(0.1, 0.2, bump(-0.3))), ..r },
                Test::All,
            ),
            ("no error", StarResidual { attitude_error_arcsec: None, ..r }, Test::All),
        ],
    );

    let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let turned = UnitQuaternion::from_scaled_axis(Vector3::new(1e-6, 0.0, 0.0)) * q;
    let mut cov = Matrix6::identity() * 1e-10;
    let s = MekfState {
        time: Time::new(3.0),
        attitude: q,
        bias: Vector3::new(1e-6, 2e-6, 3e-6),
        covariance: cov,
    };
    cov[(2, 5)] = 1e-9;
    check(
        &s,
        None,
        &[
            ("time", MekfState { time: Time::new(bump(3.0)), ..s }, Test::All),
            ("attitude", MekfState { attitude: turned, ..s }, Test::All),
            ("bias", MekfState { bias: Vector3::new(1e-6, 2e-6, bump(3e-6)), ..s }, Test::AbsUlps),
            ("covariance", MekfState { covariance: cov, ..s }, Test::All),
        ],
    );

    let data = star_data::constant_rate(12);
    let problem =
        Problem::new(&data.gyro, &data.observations, &data.alignments, Propagation::Interpolate).unwrap();
    let noise = MeasurementNoise::new(1.0).unwrap();
    let sol = Bls::new(noise).with_bias(true).solve(&problem, data.attitude, Vector3::zeros()).unwrap();
    let mut residuals = sol.residuals.clone();
    residuals[3].residual_arcsec.x += 1e-6; // values near zero: an absolute change
    let mut shorter = sol.residuals.clone();
    shorter.pop();
    let mut statistics = sol.statistics.clone();
    statistics[0].focal_plane[0].push(0.0);
    let mut covariance = sol.covariance;
    covariance[(0, 0)] += 1e-9; // entries ~1e-11 rad²: an absolute change above ε
    let changed = [
        (
            "epoch",
            pseudonoise::estimation::BlsSolution { epoch: Time::new(bump(sol.epoch.value())), ..sol.clone() },
        ),
        ("attitude", pseudonoise::estimation::BlsSolution { attitude: turned * sol.attitude, ..sol.clone() }),
        (
            "bias",
            pseudonoise::estimation::BlsSolution { bias: sol.bias.map(|b| bump(b) + 1e-6), ..sol.clone() },
        ),
        ("covariance", pseudonoise::estimation::BlsSolution { covariance, ..sol.clone() }),
        (
            "iterations",
            pseudonoise::estimation::BlsSolution { iterations: sol.iterations + 1, ..sol.clone() },
        ),
        ("condition", pseudonoise::estimation::BlsSolution { condition: bump(sol.condition), ..sol.clone() }),
        ("parameters", pseudonoise::estimation::BlsSolution { parameters: 3, ..sol.clone() }),
        ("residuals", pseudonoise::estimation::BlsSolution { residuals, ..sol.clone() }),
        ("residuals (length)", pseudonoise::estimation::BlsSolution { residuals: shorter, ..sol.clone() }),
        ("statistics", pseudonoise::estimation::BlsSolution { statistics, ..sol.clone() }),
    ];
    let changed: Vec<_> = changed.into_iter().map(|(f, v)| (f, v, Test::All)).collect();
    check(&sol, Some(&sol.clone()), &changed);
}
