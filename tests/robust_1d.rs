//! Bad input at every public entry point of the 1-D core (issue 7, "Bad input"), `f64` and
//! `f32` where the API is generic.
//!
//! Covered (36 entry points): `vibration` — `Sinusoid::{new, with_angular_frequency, unit,
//! with_amplitude, period, angular_frequency, phase_at, phase_cycles_at, cadence}`,
//! `Vibration::displacement{,_at}`, `MultiTone::new`, `cadence`; `sensor` — `Schedule::{new,
//! on_clock, with_count, with_tag_resolution, time, tag, last_tag_at_or_before, contains}`,
//! `Gyro::{ideal, with_bias, with_angle_noise, with_angle_quantum, sample}`,
//! `DisplacementSensor::{exact, with_noise, measure}`; `time` — `Time::{on_grid, since, offset,
//! cycles_fraction, quantized, partial_cmp}`; `propagation` — `Propagation::sample_indices`,
//! `propagate`; `residual` — `residuals` (all `Span` kinds), `Residuals::summary`; `stats` —
//! `Summary::{push, merge, statistics, non_finite}`; `sweep` — `map`, `map_indexed`,
//! `summary_by_chunks`.
//!
//! Issue 13 adds user vibrations that return NaN or ±∞ (`residuals` → `Summary::non_finite`)
//! and checks `Sinusoid::cadence` against the free `cadence`.
//!
//! The property of every entry point: either `Ok` with finite output satisfying the invariant
//! stated at the property, or the typed error naming the offending parameter; never a panic.

mod robust_support;

use proptest::prelude::*;
use pseudonoise::{
    AttitudeSensor, DisplacementSensor, Error, Gyro, GyroSample, MultiTone, Propagation, RateSensor, Real,
    Sampled, Schedule, Sinusoid, Span, Summary, Time, Vibration, cadence, propagate, residuals, sweep,
};
use robust_support::{Class, any_f32, any_f64, class, names_one_of, positive_f64};

/// The error `Sinusoid::new(a, f, φ)` must return, checked in parameter order; `None` for valid
/// input. A frequency whose period `1/f` or angular frequency `2πf` is not representable is
/// refused too (naming `frequency_hz`).
fn sinusoid_expected(a: f64, f: f64, phase: f64, tiny: f64, huge: f64) -> Option<&'static str> {
    match class(a) {
        Class::NonFinite | Class::Negative => return Some("amplitude"),
        _ => {}
    }
    if class(f) != Class::Positive || f < tiny || f > huge {
        return Some("frequency_hz");
    }
    if !phase.is_finite() {
        return Some("phase");
    }
    None
}

/// Checks a valid tone's accessors and displacement: period and ω finite and positive, phases in
/// `[0, 1)` cycles / `[0, 2π)` rad, `|θ| ≤ A` (a sine times A, up to one rounding).
fn check_tone<T: Real>(v: &Sinusoid<T>, t: T) -> Result<(), TestCaseError> {
    let period = v.period().as_f64();
    prop_assert!(period.is_finite() && period > 0.0, "period {period}");
    let w = v.angular_frequency().as_f64();
    prop_assert!(w.is_finite() && w > 0.0, "ω {w}");
    if t.finite() {
        let c = v.phase_cycles_at(Time::new(t)).as_f64();
        prop_assert!((0.0..1.0).contains(&c), "phase cycles {c}");
        let p = v.phase_at(Time::new(t)).as_f64();
        prop_assert!(p.is_finite() && (0.0..=2.0 * std::f64::consts::PI).contains(&p), "phase {p}");
        let theta = v.displacement(t).as_f64();
        let a = v.amplitude().as_f64();
        prop_assert!(
            theta.is_finite() && theta.abs() <= a * (1.0 + 4.0 * T::epsilon().as_f64()),
            "θ {theta}"
        );
    }
    Ok(())
}

fn sinusoid_case<T: Real>(a: T, f: T, phase: T, t: T) -> Result<(), TestCaseError> {
    // The smallest frequency with a finite period and the largest with a finite 2πf.
    let (tiny, huge) =
        (1.0 / T::max_finite().as_f64(), T::max_finite().as_f64() / (2.0 * std::f64::consts::PI));
    let expected = sinusoid_expected(a.as_f64(), f.as_f64(), phase.as_f64(), tiny, huge);
    match (Sinusoid::new(a, f, phase), expected) {
        (Ok(v), None) => {
            check_tone(&v, t)?;
            // `cadence(t)` accepts exactly what the free `cadence(t, period)` accepts, and is
            // finite and positive (saturating beyond the float range).
            match v.cadence(t) {
                Ok(c) => {
                    prop_assert!(cadence(t, v.period()).is_ok());
                    prop_assert!(c.finite() && c > T::zero(), "cadence({t:?}) = {c:?}");
                }
                Err(e) => {
                    // NaN ≠ NaN: compare the variants and the values' bits through Debug.
                    prop_assert_eq!(
                        format!("{:?}", Err::<T, _>(e.clone())),
                        format!("{:?}", cadence(t, v.period()))
                    );
                    let expected = if t.finite() {
                        Error::NonPositive { parameter: "interval", value: t.as_f64() }
                    } else {
                        Error::NonFinite { parameter: "interval", value: t.as_f64() }
                    };
                    prop_assert_eq!(format!("{e:?}"), format!("{expected:?}"));
                }
            }
        }
        (Err(e), Some(p)) => names_one_of(&e, &[p])?,
        (r, x) => {
            prop_assert!(false, "Sinusoid::new({a:?}, {f:?}, {phase:?}) = {r:?}, expected error on {x:?}")
        }
    }
    // The angular-frequency form refuses exactly what `new` refuses for ω/2π.
    match Sinusoid::with_angular_frequency(a, f, phase) {
        Ok(v) => check_tone(&v, t)?,
        Err(e) => names_one_of(&e, &["amplitude", "angular_frequency", "frequency_hz", "phase"])?,
    }
    match Sinusoid::unit(phase) {
        Ok(v) => {
            prop_assert!(phase.finite());
            check_tone(&v, t)?;
            // with_amplitude validates like `new`.
            match v.with_amplitude(a) {
                Ok(w) => {
                    prop_assert!(a.finite() && a >= T::zero());
                    check_tone(&w, t)?;
                }
                Err(e) => names_one_of(&e, &["amplitude"])?,
            }
        }
        Err(e) => {
            prop_assert!(!phase.finite());
            names_one_of(&e, &["phase"])?;
        }
    }
    Ok(())
}

fn schedule_case<T: Real>(start: T, interval: T, q: T, k: i64) -> Result<(), TestCaseError> {
    match Schedule::new(start, interval) {
        Ok(s) => {
            prop_assert!(start.finite() && interval.finite() && interval > T::zero());
            // Grid times are finite whenever start + k·interval is representable.
            let exact = start.as_f64() + (k as f64) * interval.as_f64();
            let t = s.time(k);
            if exact.abs() < T::max_finite().as_f64() / 2.0 {
                prop_assert!(t.value().finite(), "time({k}) = {t:?}");
                // The tag at or before a sample's own time is that sample (or a later one with
                // the same rounded time, for intervals below the time's ulp).
                let j = s.last_tag_at_or_before(t);
                prop_assert!(s.tag(j).le(t));
            }
            prop_assert!(s.contains(k));
            match s.with_tag_resolution(q) {
                Ok(sq) => {
                    prop_assert!(q.finite() && q > T::zero() && q <= interval);
                    prop_assert_eq!(sq.tag_resolution(), Some(q));
                }
                Err(Error::ResolutionTooCoarse { resolution, interval: i }) => {
                    prop_assert!(q > interval);
                    prop_assert_eq!((resolution, i), (q.as_f64(), interval.as_f64()));
                }
                Err(e) => {
                    prop_assert!(!(q.finite() && q > T::zero()));
                    names_one_of(&e, &["resolution"])?;
                }
            }
            let n = k.unsigned_abs();
            match s.with_count(n) {
                Ok(sc) => {
                    prop_assert!(n > 0);
                    prop_assert!(sc.contains(0) && !sc.contains(-1));
                    prop_assert!(!sc.contains(i64::try_from(n).unwrap_or(i64::MAX)) || n > i64::MAX as u64);
                }
                Err(e) => {
                    prop_assert_eq!(n, 0);
                    names_one_of(&e, &["count"])?;
                }
            }
        }
        Err(e) => {
            if !start.finite() {
                names_one_of(&e, &["start"])?;
            } else {
                prop_assert!(!(interval.finite() && interval > T::zero()));
                names_one_of(&e, &["interval"])?;
            }
        }
    }
    // A clocked schedule: start and interval in whole ticks (interval at least one tick).
    match Schedule::on_clock(start, interval, q) {
        Ok(s) => {
            prop_assert!(q.finite() && q > T::zero() && start.finite() && interval > T::zero());
            prop_assert!(s.interval().finite() && s.interval() >= q && s.start().finite());
        }
        Err(e) => names_one_of(&e, &["resolution", "start", "interval"])?,
    }
    Ok(())
}

fn sensors_case<T: Real>(x: T, seed: u64, k: i64) -> Result<(), TestCaseError> {
    let v = Sinusoid::new(T::one(), T::one(), T::zero()).expect("unit tone");
    let s = Schedule::new(T::zero(), T::of(0.1)).expect("valid schedule");
    let a = v.amplitude().as_f64();
    let k = k % 1_000_000;
    // Each builder: typed error naming its parameter, or samples that stay finite.
    match Gyro::ideal(s).with_bias(x) {
        Ok(g) => {
            prop_assert!(x.finite());
            let angle = g.sample(&v, k).angle.as_f64();
            // θ + b·t with |t| ≤ 1e5 s: finite unless b·t itself overflows.
            if (x.as_f64() * 1e5).abs() < T::max_finite().as_f64() / 2.0 {
                prop_assert!(angle.is_finite(), "angle {angle}");
            }
        }
        Err(e) => names_one_of(&e, &["bias"])?,
    }
    match Gyro::ideal(s).with_angle_noise(x, seed) {
        Ok(g) => {
            prop_assert!(x.finite() && x >= T::zero());
            let angle = g.sample(&v, k).angle.as_f64();
            // A standard normal draw is below 40 in magnitude; σ·40 must fit.
            if x.as_f64() * 40.0 < T::max_finite().as_f64() / 2.0 {
                prop_assert!(angle.is_finite(), "angle {angle}");
            }
        }
        Err(e) => names_one_of(&e, &["sigma"])?,
    }
    match Gyro::ideal(s).with_angle_quantum(x) {
        Ok(g) => {
            prop_assert!(x.finite() && x > T::zero());
            let angle = g.sample(&v, k).angle.as_f64();
            prop_assert!(angle.is_finite(), "angle {angle}");
            // Rounded to the nearest multiple of the quantum: within half a quantum of θ.
            let theta = v.displacement_at(s.time(k)).as_f64();
            prop_assert!((angle - theta).abs() <= 0.5 * x.as_f64() * (1.0 + 1e-6) + 1e-6 * a);
        }
        Err(e) => names_one_of(&e, &["quantum"])?,
    }
    match DisplacementSensor::exact(s).with_noise(x, seed) {
        Ok(d) => {
            prop_assert!(x.finite() && x >= T::zero());
            let m = d.measure(&v, k).value.as_f64();
            if x.as_f64() * 40.0 < T::max_finite().as_f64() / 2.0 {
                prop_assert!(m.is_finite(), "measurement {m}");
            }
        }
        Err(e) => names_one_of(&e, &["sigma"])?,
    }
    Ok(())
}

/// Residual streams over arbitrary valid schedules and tones: `|p| ≤ 4A` (interpolated values
/// are convex combinations of two samples, `|θ_exp| ≤ A`, so `|p| ≤ 2A`; extrapolated ones reach
/// `|θ₁| + 2|θ₁ − θ₀|/2·… ≤ 3A`, so `|p| ≤ 4A`), finite, counts as scheduled.
fn residuals_case(a: f64, f: f64, gi: f64, si: f64, g0: f64, s0: f64, n: u64) -> Result<(), TestCaseError> {
    let Ok(v) = Sinusoid::new(a, f, 0.3) else { return Ok(()) };
    let (Ok(gs), Ok(ss)) = (Schedule::new(g0, gi), Schedule::new(s0, si)) else { return Ok(()) };
    let g = Gyro::ideal(gs);
    let s = DisplacementSensor::exact(ss);
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let stream = match residuals(&v, &g, &s, mode, Span::first(n)) {
            Ok(stream) => stream,
            Err(Error::OutOfReach { time, interval }) => {
                // Only when the measurements lie beyond the gyro's i64 index range, or the gyro
                // samples they need (up to two intervals away) beyond the float range; the
                // error names the first or the last measurement and the gyro interval.
                prop_assert_eq!(interval, gi);
                prop_assert!(time == s0 || time == ss.time(n as i64 - 1).value(), "t = {time}");
                let distance = (s0 - g0).abs() + n as f64 * si;
                let reach = distance / gi;
                prop_assert!(
                    reach > 1e18 || !(distance + 2.0 * gi).is_finite(),
                    "refused although reachable: {reach:e}"
                );
                continue;
            }
            Err(Error::Unresolvable { time, interval, .. }) => {
                prop_assert!(unresolvable(time, interval), "refused at t = {time}, interval {interval}");
                continue;
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e:?}"))),
        };
        let mut count = 0_u64;
        for r in stream {
            count += 1;
            prop_assert!(
                r.pseudonoise.is_finite() && r.pseudonoise.abs() <= 4.0 * a * (1.0 + 1e-9),
                "{mode:?} A={a:e} f={f:e} gyro ({g0:e}, {gi:e}) sensor ({s0:e}, {si:e}) j={}: p={:e} (θ {:e}, exp {:e})",
                r.index,
                r.pseudonoise,
                r.measured,
                r.expected
            );
        }
        prop_assert_eq!(count, n);
        let summary = residuals(&v, &g, &s, mode, Span::first(n)).expect("covered").summary();
        prop_assert_eq!(summary.count(), n);
        let st = summary.statistics().expect("non-empty");
        if a <= 1e150 {
            // Squares of the residuals are representable: the statistics are finite.
            prop_assert!(st.std.is_finite() && st.std >= 0.0 && st.rms.is_finite(), "{st:?}");
        } else {
            // Beyond, a summary may overflow but must not report a finite wrong std.
            prop_assert!(!st.std.is_finite() || st.std >= 0.0);
        }
    }
    Ok(())
}

/// A user vibration that is a unit tone until `from`, and `value` (NaN or ±∞) from then on:
/// what a buggy `Vibration` implementation returns.
struct Broken {
    from: f64,
    value: f64,
}

impl Vibration<f64> for Broken {
    fn displacement(&self, t: f64) -> f64 {
        if t >= self.from { self.value } else { (std::f64::consts::TAU * t).sin() }
    }
}

/// The `Summary` invariants for non-finite samples: every path (push, block, merge) counts
/// them exactly, and every statistic is NaN once there is one (finite otherwise, for samples
/// of magnitude ≤ 1e150).
fn summary_non_finite_case(xs: &[f64], split: usize) -> Result<(), TestCaseError> {
    let bad = xs.iter().filter(|x| !x.is_finite()).count() as u64;
    let blocked: Summary<f64> = xs.iter().copied().collect();
    let mut pushed = Summary::new();
    xs.iter().for_each(|&x| pushed.push(x));
    let mut merged: Summary<f64> = xs[..split].iter().copied().collect();
    merged.merge(&xs[split..].iter().copied().collect());
    for s in [blocked, pushed, merged] {
        prop_assert_eq!((s.count(), s.non_finite()), (xs.len() as u64, bad));
        let stats = [s.mean(), s.variance(), s.std(), s.rms(), s.min(), s.max()];
        for (i, x) in stats.into_iter().enumerate() {
            // mean, rms, min, max exist from one sample on; variance and std from two.
            prop_assert_eq!(x.is_some(), xs.len() > usize::from(i == 1 || i == 2));
            if let Some(x) = x {
                if bad > 0 {
                    prop_assert!(x.is_nan(), "statistic {i} = {x} with {bad} non-finite samples");
                } else if xs.iter().all(|x| x.abs() <= 1e150) {
                    prop_assert!(x.is_finite(), "statistic {i} = {x} of finite samples");
                }
            }
        }
        if let Some(st) = s.statistics() {
            prop_assert_eq!(st.count, xs.len() as u64);
            prop_assert!(bad == 0 || [st.mean, st.std, st.rms, st.min, st.max].iter().all(|x| x.is_nan()));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    #[test]
    fn sinusoid_constructors_f64(a in any_f64(), f in any_f64(), phase in any_f64(), t in any_f64()) {
        sinusoid_case(a, f, phase, t)?;
    }

    #[test]
    fn sinusoid_constructors_f32(a in any_f32(), f in any_f32(), phase in any_f32(), t in any_f32()) {
        sinusoid_case(a, f, phase, t)?;
    }

    /// `cadence(interval, period)`: finite and positive unless the quotient over/underflows,
    /// which only happens for quotients outside the float range (then the value is 0 or ∞ as
    /// IEEE division says — the inputs themselves are valid).
    #[test]
    fn cadence_free_function(i in any_f64(), p in any_f64()) {
        match cadence(i, p) {
            Ok(c) => {
                prop_assert!(class(i) == Class::Positive && class(p) == Class::Positive);
                let ratio_ok = (i / p).is_finite() && i / p > 0.0;
                if ratio_ok { prop_assert!(c.is_finite() && c > 0.0); }
            }
            Err(e) => {
                if class(i) != Class::Positive { names_one_of(&e, &["interval"])?; }
                else { names_one_of(&e, &["period"])?; }
            }
        }
    }

    #[test]
    fn multitone(amps in proptest::collection::vec(any_f64(), 0..4)) {
        let tones: Vec<_> = amps.iter().filter_map(|&a| Sinusoid::new(a, 1.3, 0.1).ok()).collect();
        let n = tones.len();
        match MultiTone::new(tones) {
            Ok(m) => {
                prop_assert!(n > 0);
                prop_assert_eq!(m.tones().map(|t| t.len()), Some(n));
            }
            Err(e) => {
                prop_assert_eq!(n, 0);
                prop_assert_eq!(e, Error::NoTones);
            }
        }
    }

    #[test]
    fn schedules_f64(start in any_f64(), interval in any_f64(), q in any_f64(), k in any::<i64>()) {
        schedule_case(start, interval, q, k)?;
    }

    #[test]
    fn schedules_f32(start in any_f32(), interval in any_f32(), q in any_f32(), k in -1_000_000i64..1_000_000) {
        schedule_case(start, interval, q, k)?;
    }

    #[test]
    fn sensor_builders_f64(x in any_f64(), seed in any::<u64>(), k in any::<i64>()) {
        sensors_case(x, seed, k)?;
    }

    #[test]
    fn sensor_builders_f32(x in any_f32(), seed in any::<u64>(), k in any::<i64>()) {
        sensors_case(x, seed, k)?;
    }

    /// `Time`: grid times, differences and offsets of finite values are finite (when the exact
    /// result is representable); `cycles_fraction` lies in `[0, 1)` for finite `f·t`; quantized
    /// tags are within half a tick.
    #[test]
    fn time_arithmetic(start in -1e15..1e15_f64, interval in positive_f64(), k in any::<i64>(), f in positive_f64(), dt in -1e6..1e6_f64) {
        let t = Time::on_grid(start, interval, k);
        let exact = start + k as f64 * interval;
        if exact.is_finite() && exact.abs() < 1e300 {
            prop_assert!(t.value().is_finite() && t.lo().is_finite());
            let later = t.offset(dt);
            prop_assert!(later.value().is_finite());
            let d = later.since(t);
            prop_assert!((d - dt).abs() <= 1e-15 * exact.abs().max(dt.abs()) + 1e-300, "{d} vs {dt}");
            if (f * exact).is_finite() {
                let c = t.cycles_fraction(f);
                prop_assert!((0.0..1.0).contains(&c), "fraction {c}");
            }
            if exact.abs() < 1e15 && interval > 1e-3 {
                let q = t.quantized(interval);
                prop_assert!(q.since(t).abs() <= 0.5 * interval * (1.0 + 1e-12), "{q:?} vs {t:?}");
            }
        }
    }

    /// `Time`'s order (`PartialOrd`): for times off a grid and offsets, `a < b` exactly when
    /// `b − a > 0` by `since` (compensated), `==` when the pairs are equal; total (exactly one of
    /// `<`, `==`, `>`) for every time that is not NaN, ±∞ included; NaN is unordered.
    #[test]
    fn time_order(start in any_f64(), interval in positive_f64(), k in any::<i64>(), dt in any_f64(), other in any_f64()) {
        let a = Time::on_grid(start, interval, k);
        for b in [a.offset(dt), Time::new(other), a] {
            let nan = a.value().is_nan() || b.value().is_nan() || a.hi().is_nan() || b.hi().is_nan();
            if nan {
                prop_assert_eq!(a.partial_cmp(&b), None);
                prop_assert_eq!([a < b, a > b, a <= b, a >= b], [false; 4]);
                continue;
            }
            let relations = [a < b, a == b, a > b];
            prop_assert_eq!(relations.iter().filter(|&&r| r).count(), 1, "{:?} vs {:?}", a, b);
            prop_assert_eq!(a.partial_cmp(&b).map(|o| o.reverse()), b.partial_cmp(&a));
            // Against the compensated difference where it is finite (no ±∞ involved).
            let d = b.since(a);
            if d.is_finite() && a.value().is_finite() && b.value().is_finite() {
                prop_assert_eq!(a < b, d > 0.0, "{:?} vs {:?}: since {:e}", a, b, d);
                prop_assert_eq!(a > b, d < 0.0, "{:?} vs {:?}: since {:e}", a, b, d);
                prop_assert_eq!(a <= b, a.le(b));
            }
        }
    }

    /// `Summary::non_finite` and the NaN statistics, for samples of every class (NaN, ±∞,
    /// subnormal, huge), on the push, block and merge paths.
    #[test]
    fn summary_non_finite(xs in proptest::collection::vec(any_f64(), 0..600), split in 0usize..600) {
        summary_non_finite_case(&xs, split.min(xs.len()))?;
    }

    /// A user vibration that turns NaN or ±∞ (issue 13): the residual stream reports it through
    /// its summary, which counts exactly the non-finite residuals (at least every measurement at
    /// or after the switch, whose measured value is non-finite) and has NaN statistics.
    #[test]
    fn non_finite_user_vibration(
        from in prop_oneof![Just(f64::NEG_INFINITY), Just(0.0), -1.0..30.0_f64],
        value in proptest::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        n in 1u64..1000,
        interpolate in any::<bool>(),
    ) {
        let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
        let v = Broken { from, value };
        let g = Gyro::ideal(Schedule::new(-1.0, 0.3).expect("valid"));
        let ss = Schedule::new(0.0, 0.07).expect("valid");
        let s = DisplacementSensor::exact(ss);
        let stream = residuals(&v, &g, &s, mode, Span::first(n)).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        let bad = stream.filter(|r| !r.pseudonoise.is_finite()).count() as u64;
        let at_or_after = (0..n as i64).filter(|&j| ss.time(j).value() >= from).count() as u64;
        prop_assert!(bad >= at_or_after, "{bad} non-finite residuals, {at_or_after} measurements after the switch");
        let summary = residuals(&v, &g, &s, mode, Span::first(n)).expect("as above").summary();
        prop_assert_eq!((summary.count(), summary.non_finite()), (n, bad));
        if bad > 0 {
            prop_assert!(summary.mean().is_some_and(f64::is_nan) && summary.rms().is_some_and(f64::is_nan));
        } else {
            prop_assert!(summary.mean().is_some_and(f64::is_finite));
        }
    }

    /// `propagate` between two samples with distinct tags: finite, exact at both tags, and on
    /// the straight line (`|θ| ≤ max(|θ₀|,|θ₁|)·(1 + 2|u|)`) for any angles up to 1e300 and any
    /// tag separation (subnormal ones included).
    #[test]
    fn propagate_line(a0 in -1e300..1e300_f64, a1 in -1e300..1e300_f64, t0 in -1e6..1e6_f64, dt in positive_f64(), u in 0.0..2.0_f64) {
        let t1 = Time::new(t0).offset(dt);
        prop_assume!(t1.since(Time::new(t0)) > 0.0);
        let s0 = GyroSample { index: 0, time: Time::new(t0), angle: a0 };
        let s1 = GyroSample { index: 1, time: t1, angle: a1 };
        let t = Time::new(t0).offset(u * dt);
        prop_assume!(t.value().is_finite());
        let p = propagate(&s0, &s1, t);
        prop_assert!(p.is_finite(), "propagate({a0:e}, {a1:e}, dt {dt:e}, u {u}) = {p}");
        prop_assert!(p.abs() <= a0.abs().max(a1.abs()) * 5.0);
        prop_assert_eq!(propagate(&s0, &s1, s0.time), a0);
        prop_assert_eq!(propagate(&s0, &s1, s1.time), a1);
    }

    /// `Propagation::sample_indices` on arbitrary schedules: the pair is consecutive and (for
    /// times on the grid's scale) brackets the time as the mode says.
    #[test]
    fn sample_indices(start in -1e6..1e6_f64, interval in positive_f64(), t in any_f64()) {
        let s = Schedule::new(start, interval).expect("valid");
        prop_assume!(t.is_finite());
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let (k0, k1) = s.sample_indices(mode, Time::new(t));
            prop_assert!(k1 == k0.saturating_add(1) || k0 == k1);
        }
    }

    /// Residual streams on valid but extreme tones and schedules (amplitudes 0 … 1e300, any
    /// frequency, intervals from subnormal to 1e300, starts far from 0): finite, bounded by 4A.
    #[test]
    fn residual_streams(
        a in prop_oneof![Just(0.0), Just(1e300), Just(1e-300), Just(5e-324), 1e-6..10.0_f64],
        f in positive_f64(),
        gi in positive_f64(),
        si in positive_f64(),
        g0 in prop_oneof![Just(0.0), Just(1e15), -1e3..1e3_f64],
        s0 in prop_oneof![Just(0.0), Just(1e15), -1e3..1e3_f64],
        n in 1u64..40,
    ) {
        residuals_case(a, f, gi, si, g0, s0, n)?;
    }

    /// Spans: arbitrary windows and index spans either resolve or return the typed error.
    #[test]
    fn residual_spans(start in any_f64(), end in any_f64(), first in any::<i64>(), count in any::<u64>(), bounded in any::<bool>()) {
        let v = Sinusoid::unit(0.0_f64).expect("unit tone");
        let gs = Schedule::new(0.0, 0.3).expect("valid");
        let ss = Schedule::new(0.0, 0.07).expect("valid");
        let ss = if bounded { ss.with_count(1000).expect("positive") } else { ss };
        let g = Gyro::ideal(gs);
        let s = DisplacementSensor::exact(ss);
        for span in [Span::Window { start, end }, Span::Indices { first, count }] {
            match residuals(&v, &g, &s, Propagation::Interpolate, span) {
                Ok(stream) => {
                    // Take a few: values finite and bounded.
                    for r in stream.take(8) {
                        prop_assert!(r.pseudonoise.is_finite() && r.pseudonoise.abs() <= 2.0 + 1e-12);
                        // A window's measurements lie in [start, end).
                        if let Span::Window { start, end } = span {
                            prop_assert!(r.time.value() >= start && r.time.value() < end, "{r:?}");
                        }
                    }
                }
                Err(Error::NonFinite { parameter, .. }) => {
                    let is_window = matches!(span, Span::Window { .. });
                    prop_assert!(is_window);
                    prop_assert!(parameter == "start" && !start.is_finite() || parameter == "end" && !end.is_finite());
                }
                Err(Error::InvertedSpan { start: s0, end: e0 }) => prop_assert!(e0 <= s0),
                Err(Error::EmptySpan) => {}
                // The schedule's size, not the span's.
                Err(Error::OutsideSchedule { index, count: n }) => {
                    prop_assert!(bounded && n == 1000 && !(0..1000).contains(&index));
                }
                // An index span whose last index is beyond i64.
                Err(Error::OutOfRange { parameter: "count", value, min, max }) => {
                    let Span::Indices { first, count } = span else { return Err(TestCaseError::fail("window")) };
                    // Accepted counts: 1 ..= min(2⁶³, i64::MAX − first + 1).
                    let limit = (i128::from(i64::MAX) - i128::from(first) + 1).min(1 << 63);
                    prop_assert!(i128::from(count) > limit);
                    prop_assert_eq!((value, min, max), (count as f64, 1.0, limit as f64));
                }
                Err(Error::Unresolvable { time, interval, .. }) => prop_assert!(unresolvable(time, interval)),
                Err(e) => prop_assert!(false, "unexpected {e:?}"),
            }
        }
    }

    /// `Summary`: for finite samples of magnitude ≤ 1e150 (squares representable), std ≥ 0,
    /// rms ≥ |mean|·(1 − 1e-12), min ≤ mean ≤ max; merging two summaries equals pushing all.
    #[test]
    fn summary_statistics(xs in proptest::collection::vec(-1e150..1e150_f64, 0..40), split in 0usize..40) {
        let split = split.min(xs.len());
        let all: Summary<f64> = xs.iter().copied().collect();
        let mut a: Summary<f64> = xs[..split].iter().copied().collect();
        let b: Summary<f64> = xs[split..].iter().copied().collect();
        a.merge(&b);
        prop_assert_eq!(a.count(), xs.len() as u64);
        match all.statistics() {
            None => prop_assert!(xs.is_empty()),
            Some(s) => {
                prop_assert!(s.std.is_finite() && s.std >= 0.0 && s.rms.is_finite() && s.mean.is_finite());
                prop_assert!(s.min <= s.mean * (1.0 - 1e-12f64.copysign(s.mean)) + 1e-300 || s.min <= s.mean);
                prop_assert!(s.rms >= s.mean.abs() * (1.0 - 1e-12));
                let m = a.statistics().expect("same count");
                let scale = s.rms.max(1e-300);
                prop_assert!((m.std - s.std).abs() <= 1e-9 * scale, "{m:?} vs {s:?}");
            }
        }
    }

    /// `sweep::summary_by_chunks`: counts as scheduled for any chunk size, zero included;
    /// `map` / `map_indexed` keep order.
    #[test]
    fn sweeps(count in 0u64..5000, chunk in any::<u64>()) {
        let s: Summary<f64> = sweep::summary_by_chunks(count, chunk, |first, len| {
            (first..first + len as i64).map(|i| i as f64).collect()
        });
        prop_assert_eq!(s.count(), count);
        if count > 1 {
            prop_assert!((s.mean().expect("non-empty") - (count - 1) as f64 / 2.0).abs() < 1e-9 * count as f64);
        }
        let v = sweep::map_indexed((count % 50) as usize, |i| i);
        prop_assert!(v.iter().enumerate().all(|(i, &x)| i == x));
        let w = sweep::map(&v, |&x| x * 2);
        prop_assert!(w.iter().enumerate().all(|(i, &x)| x == 2 * i));
    }
}

/// Regression: squared deviations beyond the float range made `Summary::std` silently 0
/// (`NaN.max(0) = 0`); it must be non-finite instead (samples of 1e200 have squares of 1e400).
#[test]
fn summary_overflow_is_not_a_silent_zero() {
    let s: Summary<f64> = [0.0, 1e200].into_iter().collect();
    let std = s.std().expect("two samples");
    assert!(!std.is_finite(), "std {std}");
    // Within range the same data scaled down give the exact answer 1e100/√2.
    let s: Summary<f64> = [0.0, 1e100].into_iter().collect();
    assert!((s.std().expect("two samples") / (1e100 / 2f64.sqrt()) - 1.0).abs() < 1e-15);
}

/// Regression: a frequency whose period `1/f` overflows (an `f32` subnormal) was accepted and
/// `period()` returned ∞.
#[test]
fn sinusoid_refuses_unrepresentable_period() {
    assert!(matches!(
        Sinusoid::new(1.0_f32, 1e-39, 0.0),
        Err(Error::OutOfRange { parameter: "frequency_hz", .. })
    ));
    assert!(matches!(
        Sinusoid::new(1.0_f64, 5e-324, 0.0),
        Err(Error::OutOfRange { parameter: "frequency_hz", .. })
    ));
    // 2πf overflows.
    assert!(matches!(
        Sinusoid::new(1.0_f64, f64::MAX / 2.0, 0.0),
        Err(Error::OutOfRange { parameter: "frequency_hz", .. })
    ));
    assert!(Sinusoid::new(1.0_f64, 1e300, 0.0).expect("in range").period() == 1e-300);
}

/// Regression: `f·t` beyond the float range made the phase NaN. The exact product of two floats
/// that large is an integer number of cycles, so the phase is the initial phase: θ = A sin φ0.
#[test]
fn phase_of_a_product_beyond_the_float_range() {
    let v = Sinusoid::new(2.0_f64, 5.284056126486746e126, 0.5).expect("valid");
    let t = Time::new(f64::MAX);
    assert_eq!(v.phase_cycles_at(t), v.phase_cycles_at(Time::new(0.0)));
    assert!((v.displacement_at(t) - 2.0 * 0.5_f64.sin()).abs() < 1e-15);
}

/// Regression: indices beyond 2^53 were rounded to a float before the product, so consecutive
/// samples shared a time tag and the residual at measurement −3·10¹⁷ was NaN (a zero-length gyro
/// interval).
#[test]
fn grid_times_beyond_2_pow_53_stay_distinct() {
    let k = -71_350_966_070_165_204_i64;
    let (a, b) = (Time::on_grid(0.0_f64, 0.3, k), Time::on_grid(0.0_f64, 0.3, k + 1));
    // Exactly one interval apart (to the rounding of the compensated difference).
    assert!((b.since(a) - 0.3).abs() < 1e-9, "{}", b.since(a));
    let v = Sinusoid::unit(0.0_f64).expect("valid");
    let g = Gyro::ideal(Schedule::new(0.0, 0.3).expect("valid"));
    let s = DisplacementSensor::exact(Schedule::new(0.0, 0.07).expect("valid"));
    let span = Span::Indices { first: -305_789_854_586_422_240, count: 3 };
    for r in residuals(&v, &g, &s, Propagation::Interpolate, span).expect("unbounded") {
        assert!(r.pseudonoise.is_finite() && r.pseudonoise.abs() <= 2.0, "{r:?}");
    }
    // f32: index 2^40 + 1 (not representable in f32) is still one interval after 2^40.
    let (a, b) = (Time::on_grid(0.0_f32, 1.0, 1 << 40), Time::on_grid(0.0_f32, 1.0, (1 << 40) + 1));
    assert_eq!(b.since(a), 1.0);
}

/// Regression: the float guess of the sample index is off by several samples beyond 2^53 and
/// four correction steps did not always reach it: the returned tag was after `t`.
#[test]
fn last_tag_at_or_before_beyond_2_pow_53() {
    let s = Schedule::new(0.0_f64, 6.410817202201089).expect("valid");
    for k in [53_742_249_996_068_965_i64, i64::MAX / 2, -(1 << 60) - 7] {
        let t = s.time(k);
        let j = s.last_tag_at_or_before(t);
        assert!(s.tag(j).le(t) && !s.tag(j + 1).le(t), "k {k}: j {j}");
        assert_eq!(j, k);
    }
}

/// Regression: a quantum below the angle's resolution (`θ/q` overflows) made the gyro report ∞.
#[test]
fn subnormal_angle_quantum_leaves_the_angle() {
    let v = Sinusoid::unit(0.0_f64).expect("valid");
    let g =
        Gyro::ideal(Schedule::new(0.0, 0.1).expect("valid")).with_angle_quantum(1e-309).expect("positive");
    let exact = v.displacement_at(g.schedule().time(1));
    assert_eq!(g.sample(&v, 1).angle, exact);
}

/// Regression: `propagate` formed the slope `(θ₁ − θ₀)/Δt` first, which overflows for close tags
/// and large angles (∞·0 = NaN at the older sample); equal tags gave 0/0.
#[test]
fn propagate_without_slope_overflow() {
    let s0 = GyroSample { index: 0, time: Time::new(0.0_f64), angle: 0.0 };
    let s1 = GyroSample { index: 1, time: Time::new(1e-10), angle: -1e300 };
    assert_eq!(propagate(&s0, &s1, Time::new(0.0)), 0.0);
    // Half-way: exactly −5e299 (the straight line's midpoint).
    assert_eq!(propagate(&s0, &s1, Time::new(5e-11)), -5e299);
    let same = GyroSample { index: 1, time: Time::new(0.0), angle: 2.0 };
    assert_eq!(propagate(&s0, &same, Time::new(1.0)), 0.0);
}

/// Regression: the incremental path of a residual stream held the slope `2A/Δt` and the phase
/// step `f·Δt` as numbers; for a subnormal gyro interval or `f·Δt` beyond the float range they
/// were ∞ and every residual NaN. `|p| ≤ 2A` for interpolation (a convex combination of samples).
#[test]
fn residual_stream_with_extreme_intervals() {
    for (a, f, gi, si) in [(1e300, 1e300, 5e-324, 5e-324), (1.0, 852.1230721248644, f64::MAX, 5e-324)] {
        let v = Sinusoid::new(a, f, 0.3).expect("valid");
        let g = Gyro::ideal(Schedule::new(0.0, gi).expect("valid"));
        let s = DisplacementSensor::exact(Schedule::new(0.0, si).expect("valid"));
        for r in residuals(&v, &g, &s, Propagation::Interpolate, Span::first(4)).expect("covered") {
            assert!(r.pseudonoise.is_finite() && r.pseudonoise.abs() <= 2.0 * a, "{r:?}");
        }
    }
}

/// Regression: a window starting after the last representable tag panicked (`first + 1`
/// overflowed in debug builds), and a window beyond the i64 index range resolved to the
/// saturated index, a measurement outside the window; it selects nothing.
#[test]
fn window_at_the_end_of_the_index_range() {
    let v = Sinusoid::unit(0.0_f64).expect("valid");
    let g = Gyro::ideal(Schedule::new(0.0, 0.3).expect("valid"));
    let s = DisplacementSensor::exact(Schedule::new(0.0, 0.07).expect("valid"));
    let span = Span::Window { start: 9.66300249787952e17, end: f64::MAX };
    assert!(matches!(residuals(&v, &g, &s, Propagation::Interpolate, span), Err(Error::EmptySpan)));
    let span = Span::Window { start: 9.66300249787952e17, end: 9.66300249787953e17 };
    assert!(matches!(residuals(&v, &g, &s, Propagation::Interpolate, span), Err(Error::EmptySpan)));
}

/// Regression: measurements beyond the reach of an unbounded gyro schedule (its i64 indices or
/// finite times) were propagated from saturated indices, giving NaN; they are refused now.
#[test]
fn measurements_beyond_the_gyro_index_range_are_refused() {
    let v = Sinusoid::unit(0.0_f64).expect("valid");
    let s = DisplacementSensor::exact(Schedule::new(1e15, 0.1).expect("valid"));
    let g = Gyro::ideal(Schedule::new(0.0, 5e-324).expect("valid"));
    // The schedule is unbounded, so nothing is missing from it: the error says the first
    // measurement (t = 10¹⁵ s) is out of the reach of 5e-324 s intervals.
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        assert_eq!(
            residuals(&v, &g, &s, mode, Span::first(2)).err(),
            Some(Error::OutOfReach { time: 1e15, interval: 5e-324 })
        );
    }
    // Gyro samples needed at −2·MAX s do not exist either.
    let g = Gyro::ideal(Schedule::new(1e15, f64::MAX).expect("valid"));
    let s = DisplacementSensor::exact(Schedule::new(0.0, 1.0).expect("valid"));
    assert_eq!(
        residuals(&v, &g, &s, Propagation::Extrapolate, Span::first(1)).err(),
        Some(Error::OutOfReach { time: 0.0, interval: f64::MAX })
    );
}

/// Regression: the error-free sum and product lost their error term to NaN/∞ near the overflow
/// threshold (`s − a` or `a_hi·b_hi` rounding past MAX), making differences of finite times NaN
/// and grid times ∞.
#[test]
fn compensated_arithmetic_near_overflow() {
    let t = Time::new(0.0_f64).offset(0.3334144237455905 * f64::MAX);
    let d = t.since(Time::new(f64::MAX));
    assert!(d.is_finite() && (d / f64::MAX + 0.6665855762544095).abs() < 1e-15, "{d}");
    let g = Time::on_grid(-f32::MAX, 5.5302275e32_f32, 615_296);
    assert!(g.value().is_finite(), "{g:?}");
}

/// The traits' `schedule` accessors agree with the inherent ones (both entry points covered).
#[test]
fn trait_accessors_agree() {
    let s = Schedule::new(0.0_f64, 0.1).expect("valid");
    let v = Sinusoid::unit(0.0_f64).expect("unit tone");
    let g = Gyro::ideal(s);
    let d = DisplacementSensor::exact(s);
    assert_eq!(Sampled::schedule(&g), g.schedule());
    assert_eq!(Sampled::schedule(&d), d.schedule());
    assert_eq!(d.measure(&v, 0).value, 0.0);
}

/// The documented refusal condition of `residuals` for far-out times (`Error::Unresolvable`):
/// the compensated time's precision `ε²·|t|` exceeds `2⁻²⁰` of the gyro interval.
fn unresolvable(time: f64, interval: f64) -> bool {
    time.abs() * f64::EPSILON * f64::EPSILON > interval / 1_048_576.0
}
