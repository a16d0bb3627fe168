//! Bad input at every public entry point of `analytic` (issue 7, "Bad input"), `f64` and `f32`.
//!
//! Covered (24 entry points): `incommensurate_std`, `incommensurate_variance`,
//! `high_cadence_asymptote`, `low_cadence_limit`, `pseudonoise`, `interpolated_rms`,
//! `sensor_noise`, `ekf_measurement_noise`, `longest_interval`, `transfer`, `psd_std`,
//! `classify`, `classify_schedule`, `Resonance::{drift_per_sample, drift_over, beat_period}`,
//! `PhaseLaw::{rate, sensor, at, averaged}`, `predict`, `predict_window`.
//!
//! Issue 13 adds input classes to those entry points: `PhaseLaw::{at, averaged}` at NaN and
//! infinite phases (the typed error naming the argument), `classify{,_schedule}` at cadences of
//! 2⁶⁴ and more, and `predict{,_window}` of user vibrations whose tone list is empty or whose
//! displacement turns NaN or infinite.
//!
//! Invariants (units of the amplitude where dimensionless): the incommensurate std lies in
//! `[0, 1.8192]` (its global maximum, extrapolation at c ≈ 0.573; interpolation ≤ 1), the
//! variance in `[0, 3.31]`, the low-cadence limit in `[√(2/3), 1]` (interpolation) or
//! `[1, √(8/3)]` (extrapolation), a pseudonoise value with `u ∈ [0, 2]` within `[−4, 4]`
//! (`|θ| ≤ 1`, `|θ_exp| ≤ 3`), Figure 4's RMS in `[0, 1]`, phase-law moments finite with
//! `std ≥ 0` and `|mean| ≤ 1`, predictions finite with `std ≥ 0` and `|mean|, std ≤ 4A`.

mod robust_support;

use proptest::prelude::*;
use pseudonoise::analytic::{
    self, AnalyticError, MaxInterval, PhaseLaw, PsdOptions, Window, classify, classify_schedule,
    ekf_measurement_noise, high_cadence_asymptote, incommensurate_std, incommensurate_variance,
    interpolated_rms, longest_interval, low_cadence_limit, predict, predict_window, psd_std, sensor_noise,
    transfer,
};
use pseudonoise::{Error, MultiTone, Propagation, Real, Schedule, Sinusoid, Vibration};
use robust_support::{Class, any_f32, any_f64, class, names_one_of, positive_f64};

const MODES: [Propagation; 2] = [Propagation::Interpolate, Propagation::Extrapolate];

/// Largest incommensurate std (extrapolation peak 1.81918, `longest_interval`'s docs) with the
/// rounding of the closed form (a few ulps of terms of size ≤ 3).
const STD_MAX: f64 = 1.8192 + 1e-5;

fn model(e: &AnalyticError) -> Option<&Error> {
    match e {
        AnalyticError::Model(e) => Some(e),
        _ => None,
    }
}

fn closed_forms_case<T: Real>(c: T) -> Result<(), TestCaseError> {
    let valid = class(c.as_f64()) == Class::Positive;
    let tol = 64.0 * T::epsilon().as_f64();
    for mode in MODES {
        match incommensurate_std(c, mode) {
            Ok(s) => {
                prop_assert!(valid);
                let s = s.as_f64();
                prop_assert!(s.is_finite() && (0.0..=STD_MAX + tol).contains(&s), "std({c:?}) = {s}");
                if mode == Propagation::Interpolate {
                    prop_assert!(s <= 1.0 + tol);
                }
            }
            Err(e) => {
                prop_assert!(!valid);
                names_one_of(&e, &["cadence"])?;
            }
        }
        match incommensurate_variance(c, mode) {
            Ok(v) => {
                prop_assert!(valid);
                let v = v.as_f64();
                prop_assert!(v.is_finite() && (0.0..=STD_MAX * STD_MAX + tol).contains(&v), "var {v}");
            }
            Err(e) => names_one_of(&e, &["cadence"])?,
        }
        match high_cadence_asymptote(c, mode) {
            // Δ²·√k: finite and non-negative; refused (naming the cadence) when Δ² overflows.
            Ok(s) => {
                prop_assert!(valid);
                prop_assert!(s.finite() && s >= T::zero(), "asymptote({c:?}) = {s:?}");
            }
            Err(e) => names_one_of(&e, &["cadence"])?,
        }
        match low_cadence_limit(c, mode) {
            Ok(s) => {
                prop_assert!(valid);
                let s = s.as_f64();
                let (lo, hi) = match mode {
                    Propagation::Interpolate => ((2.0f64 / 3.0).sqrt(), 1.0),
                    Propagation::Extrapolate => (1.0, (8.0f64 / 3.0).sqrt()),
                    // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
                    other => unreachable!("not a scheme of this test: {other:?}"),
                };
                prop_assert!(s >= lo - tol && s <= hi + tol, "limit {s}");
            }
            Err(e) => names_one_of(&e, &["cadence"])?,
        }
        match transfer(c, T::one(), mode) {
            // H = √2·σ: in [0, √2·1.8192].
            Ok(h) => {
                prop_assert!(valid);
                let h = h.as_f64();
                prop_assert!(h.is_finite() && h >= 0.0 && h <= 2f64.sqrt() * (STD_MAX + tol), "H {h}");
            }
            Err(e) => names_one_of(&e, &["frequency_hz"])?,
        }
    }
    Ok(())
}

fn pseudonoise_case<T: Real>(phi: T, u: T, c: T) -> Result<(), TestCaseError> {
    let u_ok = u.finite() && u >= T::zero() && u <= T::of(2.0);
    match analytic::pseudonoise(phi, u, c) {
        Ok(p) => {
            prop_assert!(phi.finite() && u_ok && class(c.as_f64()) == Class::Positive);
            prop_assert!(p.finite() && p.abs() <= T::of(4.0), "p({phi:?}, {u:?}, {c:?}) = {p:?}");
        }
        Err(e) => {
            if !phi.finite() {
                names_one_of(&e, &["phase_older"])?;
            } else if !u_ok {
                names_one_of(&e, &["u"])?;
            } else {
                names_one_of(&e, &["cadence"])?;
            }
        }
    }
    match interpolated_rms(phi, u) {
        Ok(r) => {
            prop_assert!(phi.finite() && u.finite());
            prop_assert!(r.finite() && r >= T::zero() && r <= T::one() + T::of(4.0) * T::epsilon());
        }
        Err(e) => names_one_of(&e, &["phi0", "delta_phi"])?,
    }
    Ok(())
}

fn evaluation_case<T: Real>(a: T, b: T) -> Result<(), TestCaseError> {
    let ok = |x: T| x.finite() && x >= T::zero();
    match sensor_noise(a, b) {
        Ok(s) => {
            prop_assert!(ok(a) && ok(b) && a >= b);
            // √(o² − p²) ∈ [0, o].
            prop_assert!(s.finite() && s >= T::zero() && s <= a, "sensor_noise({a:?}, {b:?}) = {s:?}");
        }
        Err(AnalyticError::ObservedBelowPseudonoise { observed, predicted }) => {
            prop_assert!(observed < predicted);
        }
        Err(e) => {
            let e = model(&e).ok_or_else(|| TestCaseError::fail(format!("{e:?}")))?;
            names_one_of(e, &["observed", "predicted"])?;
        }
    }
    match ekf_measurement_noise(a, b) {
        Ok(s) => {
            prop_assert!(ok(a) && ok(b));
            // √(s² + p²) ∈ [max, √2·max]: finite unless √2·max itself overflows.
            let m = a.max(b);
            if m.as_f64() < T::max_finite().as_f64() / 2.0 {
                prop_assert!(s.finite() && s >= m);
            }
        }
        Err(e) => {
            let e = model(&e).ok_or_else(|| TestCaseError::fail(format!("{e:?}")))?;
            names_one_of(e, &["sensor_sigma", "pseudonoise_std"])?;
        }
    }
    Ok(())
}

fn resonance_case<T: Real>(c: T, interval: T, span: T, duration: T) -> Result<(), TestCaseError> {
    for window in [Window::Unbounded, Window::Duration(span)] {
        match classify(c, interval, window) {
            Ok(r) => {
                prop_assert!(
                    class(c.as_f64()) == Class::Positive && class(interval.as_f64()) == Class::Positive
                );
                let d = r.detuning().as_f64();
                // The nearest multiple of ½ (at least ½) is within ½ of any positive cadence.
                prop_assert!(d.is_finite() && d.abs() <= 0.5, "detuning({c:?}) = {d}");
                prop_assert!(r.nearest().p >= 1 && (r.nearest().q == 1 || r.nearest().q == 2));
                prop_assert!(r.drift_per_sample().finite());
                if duration.finite()
                    && (duration / interval).finite()
                    && duration.abs() <= interval * T::of(1e6)
                {
                    prop_assert!(r.drift_over(duration).finite());
                }
                if let Some(b) = r.beat_period() {
                    prop_assert!(b > T::zero());
                }
            }
            // A whole-number cadence of 2⁶⁴ or more: its p/1 has no u64 numerator. Checked first
            // (before the interval and span).
            Err(AnalyticError::ResonanceBeyondRange { cadence, limit }) => {
                prop_assert_eq!((cadence, limit), (c.as_f64(), 2f64.powi(64)));
                prop_assert!(class(cadence) == Class::Positive && cadence >= limit);
            }
            Err(e) => {
                let e = model(&e).ok_or_else(|| TestCaseError::fail(format!("{e:?}")))?;
                names_one_of(e, &["cadence", "interval", "span"])?;
                // A cadence of 2⁶⁴ or more is refused as such even with a bad interval or span.
                prop_assert!(!(c.finite() && c.as_f64() >= 2f64.powi(64)));
            }
        }
    }
    Ok(())
}

fn law_case<T: Real>(c: T, phase: T, to: T, p: u64) -> Result<(), TestCaseError> {
    // Every law at any phase and over any drift: finite moments with std ≥ 0, or (for a NaN or
    // infinite phase, a NaN end of the drift) the typed error naming that argument with its
    // value. Infinite drift ends are valid: the phase is averaged away.
    let same = |a: f64, b: T| a == b.as_f64() || (a.is_nan() && b.as_f64().is_nan());
    let check_laws = |law: PhaseLaw<T>| -> Result<(), TestCaseError> {
        match law.at(phase) {
            Ok(m) => {
                prop_assert!(phase.finite());
                prop_assert!(m.mean.finite() && m.std.finite() && m.std >= T::zero(), "{m:?}");
            }
            Err(AnalyticError::Model(Error::NonFinite { parameter: "phase", value })) => {
                prop_assert!(!phase.finite() && same(value, phase));
            }
            Err(e) => prop_assert!(false, "at({phase:?}): {e:?}"),
        }
        match law.averaged(phase, to) {
            Ok(m) => {
                prop_assert!(!phase.as_f64().is_nan() && !to.as_f64().is_nan());
                prop_assert!(m.mean.finite() && m.std.finite() && m.std >= T::zero(), "{m:?}");
            }
            Err(AnalyticError::Model(Error::NonFinite { parameter, value })) => {
                let expected = if phase.as_f64().is_nan() { ("from", phase) } else { ("to", to) };
                prop_assert!(parameter == expected.0 && same(value, expected.1) && value.is_nan());
            }
            Err(e) => prop_assert!(false, "averaged({phase:?}, {to:?}): {e:?}"),
        }
        Ok(())
    };
    for mode in MODES {
        for q in [1, 2, 3] {
            match PhaseLaw::<T>::rate(p, q, mode) {
                Ok(law) => {
                    prop_assert!(p >= 1 && (q == 1 || q == 2 && p % 2 == 1));
                    check_laws(law)?;
                }
                Err(AnalyticError::NotAResonance { p: pp, q: qq }) => prop_assert_eq!((pp, qq), (p, q)),
                Err(e) => prop_assert!(false, "{e:?}"),
            }
        }
        for half in [false, true] {
            match PhaseLaw::sensor(c, half, mode) {
                Ok(law) => {
                    prop_assert!(class(c.as_f64()) == Class::Positive);
                    check_laws(law)?;
                }
                Err(e) => names_one_of(&e, &["rate_cadence"])?,
            }
        }
    }
    Ok(())
}

/// A vibration whose tone list is empty: the trait allows `Some(&[])` (issue 13: `predict`
/// panicked on it).
struct EmptyTones;

impl Vibration<f64> for EmptyTones {
    fn displacement(&self, _t: f64) -> f64 {
        0.0
    }
    fn tones(&self) -> Option<&[Sinusoid<f64>]> {
        Some(&[])
    }
}

/// A tone-less user vibration that is a unit tone until `from`, then `value` (NaN or ±∞).
struct Broken {
    from: f64,
    value: f64,
}

impl Vibration<f64> for Broken {
    fn displacement(&self, t: f64) -> f64 {
        if t >= self.from { self.value } else { (std::f64::consts::TAU * t).sin() }
    }
}

proptest! {
    #![proptest_config(robust_support::config())]

    #[test]
    fn closed_forms_f64(c in any_f64()) { closed_forms_case(c)?; }

    #[test]
    fn closed_forms_f32(c in any_f32()) { closed_forms_case(c)?; }

    #[test]
    fn pseudonoise_f64(phi in any_f64(), u in prop_oneof![any_f64(), 0.0..2.0_f64], c in any_f64()) {
        pseudonoise_case(phi, u, c)?;
    }

    #[test]
    fn pseudonoise_f32(phi in any_f32(), u in prop_oneof![any_f32(), 0.0..2.0_f32], c in any_f32()) {
        pseudonoise_case(phi, u, c)?;
    }

    #[test]
    fn evaluation_f64(a in any_f64(), b in any_f64()) { evaluation_case(a, b)?; }

    #[test]
    fn evaluation_f32(a in any_f32(), b in any_f32()) { evaluation_case(a, b)?; }

    /// `longest_interval`: `Limited(dt)` with `dt` finite, ≥ 0, and meeting the budget
    /// (`A·σ(f·dt) ≤ budget` to the rounding of σ); `Unlimited` only when the budget is at least
    /// `A·max σ`.
    #[test]
    fn longest_interval_any(a in prop_oneof![any_f64(), 1e-9..10.0_f64], f in any_f64(), budget in any_f64()) {
        let Ok(tone) = Sinusoid::new(a, f, 0.0) else { return Ok(()) };
        for mode in MODES {
            match longest_interval(&tone, budget, mode) {
                Ok(MaxInterval::Limited(dt)) => {
                    prop_assert!(dt.is_finite() && dt >= 0.0, "dt {dt}");
                    // dt = 0 (cadence 0) always meets the budget; the cadence refuses it.
                    if let Ok(c) = tone.cadence(dt) {
                        let s = a * incommensurate_std(c, mode).expect("positive cadence");
                        // The budget is met relative to the amplitude: budget/A, which may be
                        // subnormal (budget 1e-198 with A 1e124, or a subnormal budget), where
                        // the float grid is absolute with spacing 2⁻¹⁰⁷⁴ and a rounding moves
                        // the ratio by up to that, i.e. σ by A·2⁻¹⁰⁷⁴ per rounding. Allowed:
                        // 1e-9 relative plus four such steps.
                        let floor = 4.0 * a * f64::from_bits(1);
                        prop_assert!(s <= budget * (1.0 + 1e-9) + floor, "σ {s} > budget {budget}");
                    }
                }
                Ok(MaxInterval::Unlimited) => {
                    prop_assert!(a == 0.0 || budget / a >= 0.99);
                }
                Err(e) => {
                    let e = model(&e).ok_or_else(|| TestCaseError::fail(format!("{e:?}")))?;
                    names_one_of(e, &["budget"])?;
                }
            }
        }
    }

    /// `transfer(f, Δt)` for any pair, products beyond the float range included.
    #[test]
    fn transfer_any(f in any_f64(), dt in any_f64()) {
        for mode in MODES {
            match transfer(f, dt, mode) {
                Ok(h) => {
                    prop_assert!(class(f) == Class::Positive && class(dt) == Class::Positive);
                    prop_assert!(h.is_finite() && h >= 0.0 && h <= 2f64.sqrt() * STD_MAX, "H({f:e}, {dt:e}) = {h}");
                }
                Err(e) => names_one_of(&e, &["frequency_hz", "interval"])?,
            }
        }
    }

    /// `psd_std` over arbitrary bands, intervals and tolerances (white PSD): returns a finite
    /// std ≤ √(S·(high−low)·2·1.8192²) or a typed error, and always terminates (evaluations
    /// capped at 20 000 here).
    #[test]
    fn psd_std_any(low in any_f64(), high in any_f64(), dt in any_f64(), rel in prop_oneof![Just(1e-6), any_f64()]) {
        let options = PsdOptions { relative_tolerance: rel, absolute_tolerance: 0.0, max_evaluations: 20_000 };
        match psd_std(|_f: f64| 1e-12, low, high, dt, Propagation::Interpolate, options) {
            Ok(s) => {
                let bound = (1e-12 * (high - low) * 2.0).sqrt() * STD_MAX;
                prop_assert!(s.is_finite() && s >= 0.0 && s <= bound * (1.0 + 1e-6), "{s} > {bound}");
            }
            Err(AnalyticError::EmptyBand { low: l, high: h }) => {
                prop_assert!(!(l.is_finite() && h.is_finite() && l >= 0.0 && h > l));
            }
            Err(AnalyticError::NotConverged { .. }) => {}
            Err(AnalyticError::Model(e)) => names_one_of(&e, &["interval", "relative_tolerance", "absolute_tolerance"])?,
            Err(e) => prop_assert!(false, "{e:?}"),
        }
    }

    #[test]
    fn resonance_f64(c in any_f64(), interval in any_f64(), span in any_f64(), duration in any_f64()) {
        resonance_case(c, interval, span, duration)?;
    }

    #[test]
    fn resonance_f32(c in any_f32(), interval in any_f32(), span in any_f32(), duration in any_f32()) {
        resonance_case(c, interval, span, duration)?;
    }

    #[test]
    fn phase_laws_f64(c in any_f64(), phase in any_f64(), to in any_f64(), p in prop_oneof![0u64..8, any::<u64>()]) {
        law_case(c, phase, to, p)?;
    }

    #[test]
    fn phase_laws_f32(c in any_f32(), phase in any_f32(), to in any_f32(), p in prop_oneof![0u64..8, any::<u64>()]) {
        law_case(c, phase, to, p)?;
    }

    /// `classify_schedule`, `predict` and `predict_window` on valid tones and schedules of any
    /// magnitude, with arbitrary spans and windows: finite statistics bounded by 4A, or a typed
    /// error naming the span or window.
    #[test]
    fn predictions(
        a in prop_oneof![Just(0.0), Just(1e300), 1e-9..10.0_f64],
        f in positive_f64(),
        gi in positive_f64(),
        si in positive_f64(),
        start in prop_oneof![Just(0.0), any_f64()],
        span in any_f64(),
        with_sensor in any::<bool>(),
        two_tones in any::<bool>(),
    ) {
        let Ok(tone) = Sinusoid::new(a, f, 0.2) else { return Ok(()) };
        let Ok(gyro) = Schedule::new(0.0, gi) else { return Ok(()) };
        let Ok(sensor) = Schedule::new(0.0, si) else { return Ok(()) };
        let sensor = with_sensor.then_some(&sensor);
        // The tone's cadence on the schedule is valid (saturating at MAX), so only a cadence of
        // 2⁶⁴ or more is refused, as such.
        match classify_schedule(&tone, &gyro, Window::Unbounded) {
            Ok(r) => prop_assert!(tone.cadence(gi).expect("valid interval") < 2f64.powi(64), "{r:?}"),
            Err(AnalyticError::ResonanceBeyondRange { cadence, .. }) => {
                prop_assert_eq!(cadence, tone.cadence(gi).expect("valid interval"));
                prop_assert!(cadence >= 2f64.powi(64));
            }
            Err(e) => prop_assert!(false, "{e:?}"),
        }
        let check = |r: Result<analytic::Prediction<f64>, AnalyticError>, what: &str| -> Result<(), TestCaseError> {
            match r {
                Ok(p) => {
                    prop_assert!(p.mean.is_finite() && p.std.is_finite() && p.std >= 0.0, "{what}: {p:?}");
                    if a <= 1e300 {
                        prop_assert!(p.mean.abs() <= 4.0 * a * (1.0 + 1e-9) && p.std <= 4.0 * a * (1.0 + 1e-9), "{what}: {p:?}");
                    }
                }
                Err(AnalyticError::Model(e)) => {
                    let typed = matches!(e, Error::InvertedSpan { .. } | Error::EmptySpan | Error::InsufficientGyroData { .. })
                        || names_one_of(&e, &["span", "start", "end"]).is_ok();
                    prop_assert!(typed, "{what}: {e:?}");
                }
                Err(e) => prop_assert!(false, "{what}: {e:?}"),
            }
            Ok(())
        };
        for mode in MODES {
            if two_tones {
                let Ok(other) = Sinusoid::new(a / 2.0, f * 0.37, 1.0) else { return Ok(()) };
                let v = MultiTone::new(vec![tone, other]).expect("two tones");
                check(predict(&v, &gyro, sensor, mode, Window::Duration(span)), "multi span")?;
            }
            check(predict(&tone, &gyro, sensor, mode, Window::Unbounded), "unbounded")?;
            check(predict(&tone, &gyro, sensor, mode, Window::Duration(span)), "span")?;
            check(predict_window(&tone, &gyro, sensor, mode, start, start + span), "window")?;
        }
    }
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// `predict` and `predict_window` of a vibration with an empty tone list, for any schedules,
    /// sensor, window and mode: the typed `NoTones` error (a window is validated first), never a
    /// panic.
    #[test]
    fn predict_empty_tone_list(
        gi in positive_f64(),
        si in positive_f64(),
        start in any_f64(),
        span in any_f64(),
        with_sensor in any::<bool>(),
        interpolate in any::<bool>(),
    ) {
        let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
        let gyro = Schedule::new(0.0, gi).expect("positive interval");
        let sensor = Schedule::new(0.0, si).expect("positive interval");
        let sensor = with_sensor.then_some(&sensor);
        let no_tones = AnalyticError::Model(Error::NoTones);
        prop_assert_eq!(predict(&EmptyTones, &gyro, sensor, mode, Window::Unbounded), Err(no_tones.clone()));
        match predict(&EmptyTones, &gyro, sensor, mode, Window::Duration(span)) {
            Err(AnalyticError::Model(Error::NoTones)) => prop_assert!(class(span) == Class::Positive),
            Err(e) => names_one_of(&e, &["span"])?,
            Ok(p) => prop_assert!(false, "{p:?}"),
        }
        match predict_window(&EmptyTones, &gyro, sensor, mode, start, start + span) {
            Err(AnalyticError::Model(Error::NoTones)) => prop_assert!(start.is_finite() && start + span > start),
            Err(AnalyticError::Model(Error::InvertedSpan { .. })) => prop_assert!(start + span <= start),
            Err(e) => names_one_of(&e, &["start", "end"])?,
            Ok(p) => prop_assert!(false, "{p:?}"),
        }
    }

    /// `predict` of a tone-less user vibration that turns NaN or ±∞ within the simulated span:
    /// `NonFiniteVibration` naming the first measurement whose pseudonoise is not finite (it is
    /// simulated, so at most two gyro intervals before the switch: the gyro samples the
    /// propagation uses lie within `[t − 2Δt, t + Δt]`), with that non-finite value; a finite
    /// prediction when the switch lies beyond the span's reach.
    #[test]
    fn predict_non_finite_user_vibration(
        from in prop_oneof![Just(f64::NEG_INFINITY), Just(10.2), Just(9.94), -1.0..12.0_f64],
        value in proptest::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        interpolate in any::<bool>(),
    ) {
        let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
        let gyro = Schedule::new(0.0, 0.3).expect("valid");
        let sensor = Schedule::new(0.0, 0.07).expect("valid");
        let v = Broken { from, value };
        // The last value the span's 143 measurements (0 … 9.94 s) need: the gyro sample at
        // 10.2 s bracketing 9.94 s (interpolation), or the measurement at 9.94 s itself
        // (extrapolation from 9.6 and 9.9 s). Tolerance: the rounding of the grid times.
        let last_needed = if interpolate { 10.2 } else { 9.94 };
        match predict(&v, &gyro, Some(&sensor), mode, Window::Duration(10.0)) {
            Err(AnalyticError::NonFiniteVibration { time, value: p }) => {
                prop_assert!(!p.is_finite() && from <= last_needed + 1e-9);
                prop_assert!((0.0..10.0).contains(&time) && time >= from - 2.0 * 0.3 - 1e-12, "t = {time}, from {from}");
            }
            Ok(p) => {
                prop_assert!(from > last_needed - 1e-9, "{p:?} from {from}");
                prop_assert!(p.std.is_finite() && p.mean.is_finite());
            }
            Err(e) => prop_assert!(false, "{e:?}"),
        }
        // Without a span (or a sensor) it cannot be simulated at all.
        prop_assert_eq!(predict(&v, &gyro, None, mode, Window::Duration(10.0)), Err(AnalyticError::NeedsSimulation));
    }
}

/// Issue 13: the vibration fails from t = 5 s; `predict` names the first measurement whose
/// interpolated pseudonoise is not finite.
#[test]
fn predict_names_the_first_non_finite_measurement() {
    let gyro = Schedule::new(0.0, 0.3).expect("valid");
    let sensor = Schedule::new(0.0, 0.07).expect("valid");
    let v = Broken { from: 5.0, value: f64::NAN };
    let Err(AnalyticError::NonFiniteVibration { time, value }) =
        predict(&v, &gyro, Some(&sensor), Propagation::Interpolate, Window::Duration(10.0))
    else {
        panic!("expected NonFiniteVibration")
    };
    // Gyro samples at 4.8 and 5.1 s bracket every measurement in [4.8, 5.1): the first of them
    // is j = 69 (69 · 0.07 = 4.83 s; j = 68 is at 4.76 s, bracketed by 4.5 and 4.8).
    assert_eq!(time, sensor.time(69).value());
    assert!(value.is_nan());
}

/// Issue 13: `PhaseLaw::at(NaN)` gave a NaN mean with std 0; it is the typed error now.
#[test]
fn phase_law_refuses_a_non_finite_phase() {
    let law = PhaseLaw::<f64>::rate(1, 2, Propagation::Interpolate).expect("Figure 8's law");
    let Err(AnalyticError::Model(Error::NonFinite { parameter: "phase", value })) = law.at(f64::NAN) else {
        panic!("expected NonFinite")
    };
    assert!(value.is_nan());
    assert_eq!(
        law.at(f64::INFINITY),
        Err(AnalyticError::Model(Error::NonFinite { parameter: "phase", value: f64::INFINITY }))
    );
    let Err(AnalyticError::Model(Error::NonFinite { parameter: "to", .. })) = law.averaged(0.0, f64::NAN)
    else {
        panic!("expected NonFinite naming `to`")
    };
    // An infinite end is an unbounded drift: the phase-averaged moments (mean 0, and for q = 2
    // the incommensurate std at c = 1/2, √(2/3 − 4/π²): docs/theory.md).
    let m = law.averaged(0.0, f64::INFINITY).expect("unbounded drift");
    let pi2 = std::f64::consts::PI.powi(2);
    assert!(m.mean == 0.0 && (m.std - (2.0 / 3.0 - 4.0 / pi2).sqrt()).abs() < 1e-15, "{m:?}");
}

/// Issue 13: `Sinusoid::cadence(-0.256)` returned −0.512 while `cadence` refused it.
#[test]
fn tone_cadence_refuses_what_cadence_refuses() {
    let tone = Sinusoid::new(1.0_f64, 2.0, 0.0).expect("valid");
    let refused = Err(Error::NonPositive { parameter: "interval", value: -0.256 });
    assert_eq!(tone.cadence(-0.256), refused);
    assert_eq!(pseudonoise::cadence(-0.256, tone.period()), refused);
    assert_eq!(tone.cadence(0.0), Err(Error::NonPositive { parameter: "interval", value: 0.0 }));
    assert_eq!(tone.cadence(0.256), Ok(0.512));
}

/// Issue 13: analytic functions that returned the model `Error` return `AnalyticError`, with
/// the model error wrapped unchanged.
#[test]
fn analytic_functions_return_analytic_errors() {
    let mode = Propagation::Interpolate;
    let cadence = |value| AnalyticError::Model(Error::NonPositive { parameter: "cadence", value });
    assert_eq!(incommensurate_std(-1.0_f64, mode), Err(cadence(-1.0)));
    assert_eq!(incommensurate_variance(0.0_f64, mode), Err(cadence(0.0)));
    assert_eq!(high_cadence_asymptote(-2.0_f64, mode), Err(cadence(-2.0)));
    assert_eq!(low_cadence_limit(-3.0_f64, mode), Err(cadence(-3.0)));
    assert_eq!(analytic::pseudonoise(0.0_f64, 0.5, -4.0), Err(cadence(-4.0)));
    assert_eq!(
        interpolated_rms(f64::INFINITY, 0.0),
        Err(AnalyticError::Model(Error::NonFinite { parameter: "phi0", value: f64::INFINITY }))
    );
    assert_eq!(
        transfer(1.0_f64, -0.5, mode),
        Err(AnalyticError::Model(Error::NonPositive { parameter: "interval", value: -0.5 }))
    );
    assert_eq!(
        PhaseLaw::sensor(-0.5_f64, false, mode),
        Err(AnalyticError::Model(Error::NonPositive { parameter: "rate_cadence", value: -0.5 }))
    );
}

/// Regression: `psd_std` looped forever when the band started beyond 2^53 half-cadence
/// breakpoints (`k + 1 == k` in floats, so the panel never advanced). Now the rest of the band is
/// one panel; the integral of a white PSD over [1e20, 2e20] Hz at Δt = 1 s (cadences ≫ 1, all
/// whole numbers in f64, H² = 2·σ² with σ ≤ 1) is finite and at most √(2·S·1e20).
#[test]
fn psd_band_beyond_breakpoint_resolution_terminates() {
    let options = PsdOptions { relative_tolerance: 1e-6, absolute_tolerance: 0.0, max_evaluations: 10_000 };
    match psd_std(|_f: f64| 1e-12, 1e20, 2e20, 1.0, Propagation::Interpolate, options) {
        Ok(s) => assert!(s.is_finite() && s <= (2.0 * 1e-12 * 1e20_f64).sqrt() * (1.0 + 1e-9), "{s}"),
        Err(AnalyticError::NotConverged { .. }) => {}
        Err(e) => panic!("{e:?}"),
    }
}

/// Regression: `high_cadence_asymptote` returned ∞ once Δ² overflowed; it refuses such cadences.
#[test]
fn asymptote_refuses_overflowing_cadence() {
    let e = high_cadence_asymptote(2.188182967451992e235_f64, Propagation::Interpolate).unwrap_err();
    assert!(
        matches!(e, AnalyticError::Model(Error::OutOfRange { parameter: "cadence", max, .. }) if max > 1e153 && max < 1e154)
    );
    assert!(high_cadence_asymptote(1e150_f64, Propagation::Extrapolate).expect("representable").is_finite());
}

/// Regression: `sensor_noise` squared through `(o − p)(o + p)`, ∞ for o > 1.3e154; now
/// `o·√((1 − r)(1 + r))`, exact for p = 0.
#[test]
fn sensor_noise_of_huge_values() {
    assert_eq!(sensor_noise(3.1007954902943486e283_f64, 0.0).expect("valid"), 3.1007954902943486e283);
    assert_eq!(sensor_noise(3.2361196e19_f32, 0.0).expect("valid"), 3.2361196e19);
    // 5-4-3 triangle scaled by 1e300: √(25 − 9)·1e300 = 4e300 to rounding.
    let s = sensor_noise(5e300_f64, 3e300).expect("valid");
    assert!((s / 4e300 - 1.0).abs() < 1e-15);
}

/// Regression: the sensor law's closed form at cadence ≈ MAX formed Δ·cos with Δ = ∞ (mean NaN);
/// `at` and `averaged` doubled the phase (`φ + φ` = ∞ for |φ| > MAX/2) and averaged an infinite
/// drift as NaN. At an integer cadence the rate samples sit at one phase and the law is exact.
#[test]
fn phase_laws_at_extreme_arguments() {
    for c in [f64::MAX, 1e300] {
        let law = PhaseLaw::sensor(c, false, Propagation::Extrapolate).expect("valid");
        let m = law.at(0.0).expect("finite phase");
        assert!(m.mean.is_finite() && m.std.is_finite(), "{m:?}");
    }
    let law = PhaseLaw::<f64>::rate(1, 1, Propagation::Interpolate).expect("integer resonance");
    // q = 1: std 1/√2 at every phase (docs), mean −sin φ.
    let m = law.at(f64::MAX).expect("finite phase");
    assert!(
        (m.std - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15 && (m.mean + f64::MAX.sin()).abs() < 1e-15
    );
    let m = law.averaged(-f64::MAX, f64::MAX).expect("finite ends");
    // An infinite drift averages the phase away: mean 0, E[p²] = 1 (docs: 1 − ½cos 2φ averaged).
    assert!(m.mean == 0.0 && (m.std - 1.0).abs() < 1e-15, "{m:?}");
}

/// Regression: `classify` at cadences above MAX/2 computed `c + c = ∞` and a detuning of −∞.
#[test]
fn classify_huge_cadence() {
    // `classify` refuses cadences from 2⁶⁴ on (issue 13: it reported p/q = u64::MAX/1).
    for c in [f64::MAX, 1e308, 2e300, 2f64.powi(64)] {
        assert_eq!(
            classify(c, 1.0, Window::Unbounded),
            Err(AnalyticError::ResonanceBeyondRange { cadence: c, limit: 2f64.powi(64) })
        );
    }
    // The largest f64 below 2⁶⁴ is a whole number, its own nearest resonance.
    let below = 2f64.powi(64) - 2048.0;
    let r = classify(below, 1.0, Window::Unbounded).expect("valid");
    assert_eq!(r.nearest(), analytic::Ratio { p: 18_446_744_073_709_549_568, q: 1 });
    assert_eq!((r.detuning(), r.verdict()), (0.0, analytic::Verdict::Exact));
    // `predict` still classifies cadences near MAX (where `c + c` overflows) without a detuning
    // of −∞, reporting the saturated numerator its docs state.
    let tone = Sinusoid::new(1.0, 1.0, 0.0).expect("valid");
    let gyro = Schedule::new(0.0, f64::MAX).expect("valid");
    let p = predict(&tone, &gyro, None, Propagation::Interpolate, Window::Unbounded).expect("valid");
    let rate = p.rate_resonance.expect("a tone");
    assert_eq!((rate.detuning(), rate.verdict()), (0.0, analytic::Verdict::Exact));
    assert_eq!(rate.nearest(), analytic::Ratio { p: u64::MAX, q: 1 });
}

/// Regression: a tone's cadence `f·Δt` overflowed to ∞ (then `classify_schedule` and `predict`
/// refused a valid schedule, naming a cadence the user never gave) or underflowed to 0; it
/// saturates now, and `transfer` does the same (∞ gave NaN). A cadence that large is a whole
/// number, so H = √2·σ(integer) = √2 exactly.
#[test]
fn cadence_products_beyond_the_float_range() {
    let tone = Sinusoid::new(1.0_f64, 1e94, 0.0).expect("valid");
    assert_eq!(tone.cadence(8.759744140310738e214), Ok(f64::MAX));
    let tiny = Sinusoid::new(1.0_f64, 1e-24, 0.0).expect("valid");
    assert!(tiny.cadence(5e-324).expect("positive interval") > 0.0);
    let gyro = Schedule::new(0.0, 8.759744140310738e214).expect("valid");
    let p = predict(&tone, &gyro, None, Propagation::Interpolate, Window::Unbounded).expect("valid");
    assert!(p.std.is_finite());
    assert_eq!(transfer(1e200_f64, 1e200, Propagation::Interpolate).expect("valid"), 2f64.sqrt());
}

/// Regression: the variance sum of a multi-tone prediction overflowed (std ∞) for amplitudes
/// beyond 1e154 although the std itself is representable; two tones of 1e300 and 5e299 must give
/// at most their summed bound (4A each).
#[test]
fn multitone_prediction_of_huge_amplitudes() {
    let v = MultiTone::new(vec![
        Sinusoid::new(1e300_f64, 0.001, 0.2).expect("valid"),
        Sinusoid::new(5e299, 0.00037, 1.0).expect("valid"),
    ])
    .expect("two tones");
    let gyro = Schedule::new(0.0, 1.0).expect("valid");
    let p = predict(&v, &gyro, None, Propagation::Interpolate, Window::Duration(5.1)).expect("valid");
    assert!(p.std.is_finite() && p.std <= 4.0 * 1.5e300, "{p:?}");
}

/// Regression: `pseudonoise` accepted any finite `u` and cadence, and `u·c` overflowed to NaN;
/// `u` must lie in `[0, 2]` and the cadence at most MAX/2.
#[test]
fn pseudonoise_refuses_u_outside_0_2() {
    assert!(matches!(
        analytic::pseudonoise(0.0_f64, 3.5, 0.3),
        Err(AnalyticError::Model(Error::OutOfRange { parameter: "u", .. }))
    ));
    assert!(matches!(
        analytic::pseudonoise(0.0_f64, 1.03, f64::MAX),
        Err(AnalyticError::Model(Error::OutOfRange { parameter: "cadence", .. }))
    ));
    assert!(analytic::pseudonoise(0.0_f64, 2.0, 1e300).expect("valid").is_finite());
}

/// Regression (proptest `longest_interval_any`): with a huge frequency the interval `cadence / f`
/// is subnormal and rounds up, past the budget (σ 1.293955e-154 against a budget of
/// 1.293954e-154); the returned interval itself must meet the budget.
#[test]
fn longest_interval_meets_the_budget_when_subnormal() {
    let (a, f, budget) = (6.379050527484201, 3.58513119105176e239, 1.2939541565243742e-154);
    let tone = Sinusoid::new(a, f, 0.0).expect("valid");
    for mode in MODES {
        let Ok(MaxInterval::Limited(dt)) = longest_interval(&tone, budget, mode) else {
            panic!("a limited interval expected")
        };
        let c = tone.cadence(dt).expect("positive interval");
        let s = a * incommensurate_std(c, mode).expect("positive cadence");
        assert!(dt > 0.0 && s <= budget, "dt {dt:e}: σ {s:e} > budget {budget:e}");
    }
}

/// Regression (proptest `predictions`, also a `constructors` fuzz finding): an exactly
/// enumerated prediction with amplitude 1e300 had a NaN std (the squares overflowed); it is now
/// enumerated at unit amplitude and scaled, so it is the unit prediction times 1e300.
#[test]
fn enumerated_prediction_of_a_huge_amplitude_is_finite() {
    let gyro = Schedule::new(0.0_f64, 1.0).expect("valid");
    let sensor = Schedule::new(0.0_f64, 0.001).expect("valid");
    let huge = Sinusoid::new(1e300, 1.0, 0.0).expect("valid");
    let unit = Sinusoid::new(1.0, 1.0, 0.0).expect("valid");
    let p = predict(&huge, &gyro, Some(&sensor), Propagation::Interpolate, Window::Unbounded).expect("valid");
    let q = predict(&unit, &gyro, Some(&sensor), Propagation::Interpolate, Window::Unbounded).expect("valid");
    assert!(p.std.is_finite() && p.mean.is_finite(), "{p:?}");
    // Scaling by a power of ten rounds once per value: a few ulps.
    assert!((p.std / 1e300 - q.std).abs() <= 4.0 * f64::EPSILON * q.std, "{} vs {}", p.std / 1e300, q.std);
    assert!((p.mean / 1e300 - q.mean).abs() <= 4.0 * f64::EPSILON * q.mean.abs().max(1e-300));
}

/// Regression (proptest `resonance_classification`): `drift_over` multiplied the drift by the
/// duration before dividing by the interval, so a duration near the float range overflowed
/// although the number of samples it spans is small.
#[test]
fn drift_over_a_huge_duration_is_finite() {
    let r = classify(0.010000000000000002_f64, f64::MAX, Window::Unbounded).expect("valid");
    assert!(r.drift_over(f64::MAX).is_finite());
    // One interval: the drift per sample itself.
    assert_eq!(r.drift_over(f64::MAX), r.drift_per_sample());
}

/// Regression (proptest `predictions`): when the enumerated sample times overflow (a 1.8e308 s
/// sensor interval), `predict` used to return the residual engine's `Unresolvable`; it falls
/// back to the analytic forms instead.
#[test]
fn predict_falls_back_when_enumeration_is_unresolvable() {
    let tone = Sinusoid::new(1.0_f64, 1e-300, 0.2).expect("valid");
    let gyro = Schedule::new(0.0, 1e300).expect("valid");
    let sensor = Schedule::new(0.0, f64::MAX).expect("valid");
    for mode in MODES {
        let p = predict(&tone, &gyro, Some(&sensor), mode, Window::Unbounded).expect("a prediction");
        assert!(p.mean.is_finite() && p.std.is_finite() && p.std >= 0.0, "{p:?}");
    }
}

/// Regression (`constructors` fuzz target, findings `crash-2f0e…`, `crash-5ba8…`, `crash-625d…`):
/// a sensor locked to the gyro (equal intervals) whose start lies so many gyro intervals away
/// that their ratio overflows gave a NaN std through the gyro–sensor lock; the position within
/// the interval is then unknown and the incommensurate form (the average over positions) is used.
#[test]
fn gyro_sensor_lock_with_unresolvable_start_offset_is_finite() {
    let tone = Sinusoid::new(1e15_f64, 1.5, 3e9).expect("valid");
    let gyro = Schedule::new(2.0, 1e-300).expect("valid").with_count(69).expect("valid");
    let sensor = Schedule::new(1e300, 1e-300).expect("valid");
    let p = predict(&tone, &gyro, Some(&sensor), Propagation::Interpolate, Window::Unbounded).expect("valid");
    assert!(p.std.is_finite() && p.mean.is_finite(), "{p:?}");
    let zero = Sinusoid::new(0.0_f64, 2.0, 0.0).expect("valid");
    let gyro = Schedule::new(2.0, 5e-324).expect("valid");
    let sensor = Schedule::new(1.5, 5e-324).expect("valid");
    let p = predict(&zero, &gyro, Some(&sensor), Propagation::Extrapolate, Window::Unbounded).expect("valid");
    assert_eq!((p.mean, p.std), (0.0, 0.0), "{p:?}");
}
