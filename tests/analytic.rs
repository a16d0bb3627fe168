//! The analytic layer against the time-domain engine, and its laws.
//!
//! Statistical tolerances: the engine's measurements form a deterministic Weyl sequence in
//! (vibration phase, position between gyro samples). For cadences without a small-denominator
//! relation it equidistributes at least as fast as independent sampling, so the iid standard
//! error of a sample std, `σ·√((κ−1)/(4N))` with kurtosis `κ ≤ 3` for these bounded values, is a
//! conservative scale: `σ/√(2N)` (0.0035σ at N = 40 000). Each tolerance below states its margin.

mod common;

use common::reference as r;
use proptest::prelude::*;
use pseudonoise::analytic::{
    AnalyticError, MaxInterval, Method, PhaseLaw, PsdOptions, Ratio, Verdict, Window, classify,
    classify_schedule, ekf_measurement_noise, incommensurate_std, longest_interval, predict, predict_count,
    predict_window, psd_std, pseudonoise, sensor_noise, transfer,
};
use pseudonoise::*;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// Engine statistics of the unit-vibration model of the `simulate` example: gyro samples at
/// phases `rate_phase + 2πck`, measurements at `sensor_phase + 2πsj`, `j < n`.
fn engine(c: f64, rate_phase: f64, s: f64, sensor_phase: f64, mode: Propagation, n: u64) -> Statistics<f64> {
    let v = Sinusoid::unit(0.0).unwrap();
    let g = Gyro::ideal(Schedule::new(rate_phase / TAU, c).unwrap());
    let m = DisplacementSensor::exact(Schedule::new(sensor_phase / TAU, s).unwrap());
    residuals(&v, &g, &m, mode, Span::first(n)).unwrap().summary().statistics().unwrap()
}

/// A sensor cadence with no small-denominator relation to the test cadences.
fn sensor_cadence() -> f64 {
    0.0731 * 2f64.sqrt()
}

fn mode_of(extrapolate: bool) -> Propagation {
    if extrapolate { Propagation::Extrapolate } else { Propagation::Interpolate }
}

/// The case that showed `closed_form_matches_engine` had to leave joint near-resonances out (a
/// local run drew it): at c = 0.5765… the engine's mean over 40 000 measurements is −3.0 % of the
/// std, and the finite-span closed form says the same, so the assumption there skips it for a
/// reason the theory gives, not to hide a disagreement.
#[test]
fn a_joint_near_resonance_explains_the_finite_span_mean() {
    let (c, phase) = (0.5765013446182463, 0.052535789252821305);
    let mode = Propagation::Extrapolate;
    let sim = engine(c, phase, sensor_cadence(), 0.0, mode, 40_000);
    let gyro = Gyro::ideal(Schedule::new(phase / TAU, c).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, sensor_cadence()).unwrap());
    let finite = predict_count(&Sinusoid::unit(0.0).unwrap(), &gyro, &sensor, mode, 40_000).unwrap();
    let inc = incommensurate_std(c, mode).unwrap();
    assert!(sim.mean / inc < -0.029, "engine mean {}", sim.mean);
    // The closed form's stated accuracy for extrapolation is ~1e-4 relative (tests/joint_resonance.rs).
    assert!((finite.mean - sim.mean).abs() < 1e-3 * inc, "{} vs {}", finite.mean, sim.mean);
    assert!((finite.std - sim.std).abs() < 1e-3 * inc, "{} vs {}", finite.std, sim.std);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Closed form against the engine away from the q ∈ {1, 2} resonances. N = 40 000: 3%
    /// relative is 8.5 iid standard errors; the cadence stays ≥ 0.05 from every n/2, so the
    /// 4 000-period record covers ≥ 40 beats of the nearest resonance and its leftover partial
    /// beat biases the variance by ≤ 0.5/40.
    ///
    /// Joint near-resonances of vibration, gyro and sensor (docs/theory.md §14) also leave a
    /// finite-span deviation from the incommensurate values: e.g. c = 0.5765 with this sensor
    /// cadence gives a mean of −3.0 % of the std over 40 000 measurements (−0.3 % over 400 000).
    /// Cases whose finite-span closed form (`predict_count`, an independent Fourier-series
    /// computation) deviates from the incommensurate values by more than 1 % are left out.
    #[test]
    fn closed_form_matches_engine(c in 0.05f64..5.0, phase in 0.0f64..TAU, ext in any::<bool>()) {
        prop_assume!(((2.0 * c) - (2.0 * c).round()).abs() > 0.1);
        let mode = mode_of(ext);
        let inc = incommensurate_std(c, mode).unwrap();
        let gyro = Gyro::ideal(Schedule::new(phase / TAU, c).unwrap());
        let sensor = DisplacementSensor::exact(Schedule::new(0.0, sensor_cadence()).unwrap());
        let finite = predict_count(&Sinusoid::unit(0.0).unwrap(), &gyro, &sensor, mode, 40_000).unwrap();
        prop_assume!((finite.std - inc).abs() <= 0.01 * inc && finite.mean.abs() <= 0.01 * inc);
        let sim = engine(c, phase, sensor_cadence(), 0.0, mode, 40_000);
        let s = incommensurate_std(c, mode).unwrap();
        prop_assert!((sim.std - s).abs() <= 0.03 * s, "c={} {:?}: engine {} closed {}", c, mode, sim.std, s);
        prop_assert!(sim.mean.abs() <= 0.03 * s + 1e-12);
    }

    /// Integer rate cadence: std 1/√2 and mean −sin φ_g whatever the phase (N = 40 000; 0.02
    /// is 8 standard errors of the std 0.707).
    #[test]
    fn integers_give_one_over_root_two(k in 1u32..6, phase in 0.0f64..TAU, ext in any::<bool>()) {
        let mode = mode_of(ext);
        let c = k as f64;
        let sim = engine(c, phase, sensor_cadence(), 0.0, mode, 40_000);
        prop_assert!((sim.std - FRAC_1_SQRT_2).abs() < 0.02, "{}", sim.std);
        prop_assert!((sim.mean + phase.sin()).abs() < 0.02);
        let p = predict(&Sinusoid::unit(0.0).unwrap(), &Schedule::new(phase / TAU, c).unwrap(), None, mode, Window::Unbounded).unwrap();
        prop_assert!((p.std - FRAC_1_SQRT_2).abs() < 1e-15);
        prop_assert!((p.mean + phase.sin()).abs() < 1e-12);
        prop_assert_eq!(p.method, Method::RateResonance);
    }

    /// Half-integer rate cadence (Figure 8): the phase law against the engine, both modes.
    /// Tolerance 2% + 0.003 absolute: ≥ 5 standard errors at N = 40 000 for std ≥ 0.15.
    #[test]
    fn half_integer_law_matches_engine(n in 0u32..3, phase in 0.0f64..PI, ext in any::<bool>()) {
        let mode = mode_of(ext);
        let p = 2 * n as u64 + 1;
        let c = p as f64 / 2.0;
        let law = PhaseLaw::rate(p, 2, mode).unwrap().at(phase).unwrap();
        let sim = engine(c, phase, sensor_cadence(), 0.0, mode, 40_000);
        prop_assert!((sim.std - law.std).abs() < 0.02 * law.std + 3e-3, "c={} φ={} {:?}: {} vs {}", c, phase, mode, sim.std, law.std);
        prop_assert!(sim.mean.abs() < 0.01);
    }

    /// Sensor resonance (integer or half-integer sensor cadence, rate incommensurate): the
    /// phase law against the engine. The only randomness left is the position u, a 1-D Weyl
    /// sequence of step s/c (2s/c per parity for half-integers). The rate cadences are chosen so
    /// that these steps have partial quotients ≤ 31 in their first eight continued-fraction
    /// terms (no near-lock of sensor and gyro below denominators ~10⁵; √2·3.3, for one, has a
    /// 932 and fails), so the discrepancy is O(log N/N) ≈ 1e-3 at N = 20 000; tolerance 1% of
    /// the law's scale.
    #[test]
    fn sensor_law_matches_engine(phase in 0.0f64..TAU, which in 0usize..3, sk in 0usize..4, ext in any::<bool>()) {
        let mode = mode_of(ext);
        let c = [0.0173 * 3f64.sqrt(), 0.37 * 3f64.sqrt(), 2.9 * 7f64.sqrt()][which];
        let s = [1.0, 2.0, 0.5, 1.5][sk];
        let law = PhaseLaw::sensor(c, sk >= 2, mode).unwrap().at(phase).unwrap();
        let sim = engine(c, 0.3, s, phase, mode, 20_000);
        let scale = law.std.abs().max(law.mean.abs()).max(1e-300);
        prop_assert!((sim.std - law.std).abs() < 0.01 * scale, "c={} s={} φ={}: std {} vs {}", c, s, phase, sim.std, law.std);
        prop_assert!((sim.mean - law.mean).abs() < 0.01 * scale, "mean {} vs {}", sim.mean, law.mean);
    }

    /// The g route reproduces every residual of the engine (eqs. 2–4) to rounding.
    #[test]
    fn g_route_matches_each_residual(c in 0.01f64..20.0, phase in 0.0f64..TAU, ext in any::<bool>()) {
        let mode = mode_of(ext);
        let v = Sinusoid::unit(0.0).unwrap();
        let schedule = Schedule::new(phase / TAU, c).unwrap();
        let g = Gyro::ideal(schedule);
        let m = DisplacementSensor::exact(Schedule::new(0.0123, 0.0977).unwrap());
        for r in residuals(&v, &g, &m, mode, Span::first(200)).unwrap() {
            let (k0, _) = schedule.sample_indices(mode, r.time);
            let t0 = schedule.time(k0);
            let u = r.time.since(t0) / c;
            let p = pseudonoise(v.phase_at(t0), u, c).unwrap();
            prop_assert!((p - r.pseudonoise).abs() < 1e-11, "{} vs {}", p, r.pseudonoise);
        }
    }

    /// Sensor noise and EKF measurement noise are inverse to each other. `ekf_measurement_noise`
    /// returns `r = √(σ² + p²)` to a relative error of ≤ 4ε (two divisions, the sum of squares,
    /// the root, the rescaling). Going back, `sensor_noise` forms `1 − p/r`, whose true value is
    /// `σ²/(r(r + p))`: the ≤ 5ε relative error of `p/r` (r's 4ε and the division's ε) is an
    /// absolute error of 5ε there, i.e. a relative error of ≤ 10ε·r²/σ², halved by the root:
    /// `5ε·r²/σ` absolute in σ. This is the condition number `∂σ/∂r = r/σ` of the inverse, large
    /// when `σ ≪ p`. With ≤ 4ε·σ for the remaining roundings and a factor 2 of margin, allowed:
    /// `16ε·(r²/σ + σ)`. The other direction, `ekf(sensor_noise(o, p), p) = o`, is
    /// well-conditioned (`∂r/∂σ = σ/r ≤ 1` turns the 5ε·o²/σ error of σ into 5ε·o, plus 4ε·o
    /// of its own): allowed `16ε·o`.
    #[test]
    fn evaluation_helpers_round_trip(sigma in 0.0f64..1e3, pn in 0.0f64..1e3, extra in 0.0f64..1e3) {
        let eps = f64::EPSILON;
        let r = ekf_measurement_noise(sigma, pn).unwrap();
        let back = sensor_noise(r, pn).unwrap();
        let allowed = if sigma == 0.0 { 0.0 } else { 16.0 * eps * (r * r / sigma + sigma) };
        prop_assert!((back - sigma).abs() <= allowed, "{} vs {} (allowed {})", back, sigma, allowed);
        let observed = pn + extra;
        let sensor = sensor_noise(observed, pn).unwrap();
        let again = ekf_measurement_noise(sensor, pn).unwrap();
        prop_assert!((again - observed).abs() <= 16.0 * eps * observed, "{} vs {}", again, observed);
    }
}

/// Resonances with q ≥ 3 leave mean and std at the incommensurate values (the phase averages of
/// e^{iφ0} and e^{2iφ0} over q ≥ 3 equally spaced phases vanish). 2% relative: ≥ 5 standard
/// errors at N = 40 000; the contrast case q = 2 differs by a factor 3.
#[test]
fn q_at_least_three_is_indistinguishable_from_the_average() {
    for &(p, q) in &[(1u32, 3u32), (2, 3), (4, 3), (1, 4), (3, 4), (5, 4), (2, 5), (7, 5), (5, 6)] {
        let c = p as f64 / q as f64;
        for &phase in &[0.0, 0.7, 2.1] {
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let sim = engine(c, phase, sensor_cadence(), 0.0, mode, 40_000);
                let s = incommensurate_std(c, mode).unwrap();
                assert!((sim.std - s).abs() < 0.02 * s, "{p}/{q} φ={phase} {mode:?}: {} vs {s}", sim.std);
                assert!(sim.mean.abs() < 0.02 * s);
            }
        }
    }
    let sim = engine(0.5, PI / 2.0, sensor_cadence(), 0.0, Propagation::Interpolate, 40_000);
    assert!(sim.std < 0.5 * incommensurate_std(0.5, Propagation::Interpolate).unwrap());
}

/// Both cadences rational: exact enumeration over the joint period, checked against eqs. 2–4
/// evaluated by hand on the 4 measurements of one period (c = 3/2, s = 3/4: 3 vibration periods).
#[test]
fn enumeration_is_exact() {
    let (tg, ts, c, s) = (0.1_f64, 0.03_f64, 1.5_f64, 0.75_f64);
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let mut ps = vec![];
        for j in 0..4 {
            let t = ts + s * j as f64;
            let k = ((t - tg) / c).floor();
            let k0 = if mode == Propagation::Interpolate { k } else { k - 1.0 };
            let (t0, t1) = (tg + c * k0, tg + c * (k0 + 1.0));
            let (y0, y1) = ((TAU * t0).sin(), (TAU * t1).sin());
            let expected = y1 + (y1 - y0) / (t1 - t0) * (t - t1);
            ps.push((TAU * t).sin() - expected);
        }
        let mean = ps.iter().sum::<f64>() / 4.0;
        let std = (ps.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / 4.0).sqrt();
        let v = Sinusoid::unit(0.0).unwrap();
        let p = predict(
            &v,
            &Schedule::new(tg, c).unwrap(),
            Some(&Schedule::new(ts, s).unwrap()),
            mode,
            Window::Unbounded,
        )
        .unwrap();
        assert_eq!(p.method, Method::Enumeration { count: 4 });
        assert!(
            (p.mean - mean).abs() < 1e-12 && (p.std - std).abs() < 1e-12,
            "{mode:?}: {p:?} vs {mean} {std}"
        );
        // Rate 3/2 is an exact q = 2 resonance, the sensor's 3/4 is not one that matters.
        assert_eq!(p.rate_resonance.unwrap().verdict(), Verdict::Exact);
        assert_eq!(p.sensor_resonance.unwrap().verdict(), Verdict::None);
    }
}

/// Gyro and sensor locked to each other (cadence ratio P/Q) while incommensurate with the
/// vibration: u takes Q values. Only φ₀ is left to equidistribute (a 1-D Weyl sequence, error
/// O(log N/N) ≈ 1e-3 at N = 20 000); tolerance 1%. The incommensurate formula would be far off.
#[test]
fn gyro_sensor_lock_is_averaged_exactly() {
    let c = 0.3 * 2f64.sqrt();
    let v = Sinusoid::unit(0.0).unwrap();
    for (ratio, q) in [(1.0, 1u64), (2.0 / 3.0, 3), (0.25, 4)] {
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let gyro = Schedule::new(0.01, c).unwrap();
            let sensor = Schedule::new(0.05, c * ratio).unwrap();
            let p = predict(&v, &gyro, Some(&sensor), mode, Window::Unbounded).unwrap();
            assert_eq!(p.method, Method::GyroSensorLock { positions: q });
            let sim = residuals(
                &v,
                &Gyro::ideal(gyro),
                &DisplacementSensor::exact(sensor),
                mode,
                Span::first(20_000),
            )
            .unwrap()
            .summary()
            .statistics()
            .unwrap();
            assert!((sim.std - p.std).abs() < 0.01 * p.std, "{ratio} {mode:?}: {} vs {}", sim.std, p.std);
            assert!(sim.mean.abs() < 0.01 * p.std);
        }
    }
}

/// A near resonance seen in successive time windows follows the resonant law at the drifting
/// phase (`predict_window`), and the engine agrees window by window. Windows of 25 gyro
/// intervals hold ~1 200 measurements; 0.03 absolute covers the Weyl-sampling error of so few
/// (iid scale 0.7/√2400 = 0.014, and less for the quasi-random sequence).
#[test]
fn near_resonance_windows_follow_the_drifting_phase() {
    let c = 0.5_f64 + 2e-3;
    let v = Sinusoid::unit(0.0).unwrap();
    let gyro = Schedule::new(0.0, c).unwrap();
    let s = sensor_cadence() / 10.0;
    let sensor = Schedule::new(0.0, s).unwrap();
    let mode = Propagation::Interpolate;
    let r = classify(c, c, Window::Duration(25.0 * c)).unwrap();
    assert_eq!(r.nearest(), Ratio { p: 1, q: 2 });
    assert_eq!(r.verdict(), Verdict::Near);
    let beat = r.beat_period().unwrap();
    assert!((beat - 125.5).abs() < 1e-9); // interval/(q|δ|) = 0.502/0.004
    let (mut lo, mut hi) = (f64::MAX, 0.0_f64);
    let g = Gyro::ideal(gyro);
    let m = DisplacementSensor::exact(sensor);
    for w in 0..10 {
        let (start, end) = (w as f64 * 12.55, (w + 1) as f64 * 12.55);
        let p = predict_window(&v, &gyro, Some(&sensor), mode, start, end).unwrap();
        let sim =
            residuals(&v, &g, &m, mode, Span::Times { start, end }).unwrap().summary().statistics().unwrap();
        assert!((p.std - sim.std).abs() < 0.03, "window {w}: {} vs {}", p.std, sim.std);
        lo = lo.min(p.std);
        hi = hi.max(p.std);
    }
    // Figure 8's range 0.15 … 0.71 is swept as the phase drifts through π.
    assert!(hi - lo > 0.4, "{lo} {hi}");
    // Over the unbounded record the drift averages out: the incommensurate value, here the
    // closed form of tests/common/reference.rs (docs/theory.md), evaluated independently of the
    // crate; both sides round a handful of cosines and quotients of size ≤ 2 (1e-14 is ~50 ulps).
    let p = predict(&v, &gyro, Some(&sensor), mode, Window::Unbounded).unwrap();
    let reference = r::variance_interpolate(c).sqrt();
    assert!((p.std - reference).abs() < 1e-14, "{} vs {reference}", p.std);
}

/// The classifier on exact, near, none, and clock-quantized cadences; and the paper's open
/// observation: on a 1 ms clock a half-period gyro is detuned to a beat of ~8 minutes, which a
/// 3-hour batch span averages out while a short filter memory does not.
#[test]
fn classifier_cases_and_the_papers_observation() {
    for (c, p, q) in [(0.5, 1, 2), (1.0, 1, 1), (1.5, 3, 2), (7.0, 7, 1)] {
        let r = classify(c, 1.0, Window::Unbounded).unwrap();
        assert_eq!((r.nearest(), r.verdict()), (Ratio { p, q }, Verdict::Exact));
        assert_eq!(r.beat_period(), None);
    }
    // Cadence computed from a period: exact to within rounding.
    let period = 6.0 / PI;
    let r = classify((0.5 * period) / period, 0.5 * period, Window::Unbounded).unwrap();
    assert_eq!(r.verdict(), Verdict::Exact);
    assert_eq!(classify(0.31, 1.0, Window::Unbounded).unwrap().verdict(), Verdict::None);
    assert_eq!(classify(1.0 + 5e-3, 1.0, Window::Unbounded).unwrap().verdict(), Verdict::Near);
    assert_eq!(classify(1.0 + 2e-2, 1.0, Window::Unbounded).unwrap().verdict(), Verdict::None);
    // A near resonance over a short span is exact: drift 10 × 2π·1e-4 rad ≪ 1% of a cycle.
    assert_eq!(classify(1.0 + 1e-4, 1.0, Window::Duration(10.0)).unwrap().verdict(), Verdict::Exact);
    assert!(matches!(
        classify(0.0, 1.0, Window::Unbounded),
        Err(AnalyticError::Model(Error::NonPositive { .. }))
    ));

    let v = Sinusoid::new(1.0_f64, PI / 3.0, 0.0).unwrap();
    let nominal = 0.5 / v.frequency();
    let exact = Schedule::new(0.0, nominal).unwrap();
    let clock = Schedule::on_clock(0.0, nominal, 1e-3).unwrap();
    assert_eq!(classify_schedule(&v, &exact, Window::Unbounded).unwrap().verdict(), Verdict::Exact);
    // Tag rounding alone leaves the sampling instants, hence the cadence, unchanged.
    let tagged = exact.with_tag_resolution(1e-3).unwrap();
    assert_eq!(classify_schedule(&v, &tagged, Window::Unbounded).unwrap().verdict(), Verdict::Exact);
    let r = classify_schedule(&v, &clock, Window::Duration(3.0 * 3600.0)).unwrap();
    assert_eq!(r.verdict(), Verdict::Near);
    // 0.477 s vs 0.4774648 s: δ = −4.87e-4, beat = 0.477/(2·4.87e-4) ≈ 490 s.
    let beat = r.beat_period().unwrap();
    assert!((beat - 490.0).abs() < 5.0, "{beat}");
    let sensor = Schedule::new(0.0, 0.2 * 2f64.sqrt()).unwrap();
    let mode = Propagation::Interpolate;
    // The incommensurate value from the independent closed form (tests/common/reference.rs).
    let average = r::variance_interpolate(clock.interval() * v.frequency()).sqrt();
    // Batch estimator: 3 hours = 22 beats, within 3% of the incommensurate value.
    let bls = predict(&v, &clock, Some(&sensor), mode, Window::Duration(3.0 * 3600.0)).unwrap();
    assert!((bls.std - average).abs() < 0.03 * average, "{} vs {average}", bls.std);
    // Filter memory of 60 s: windows of it sweep the resonant range.
    let stds: Vec<f64> = (0..8)
        .map(|k| {
            let start = k as f64 * 60.0;
            predict_window(&v, &clock, Some(&sensor), mode, start, start + 60.0).unwrap().std
        })
        .collect();
    let spread = stds.iter().cloned().fold(0.0, f64::max) - stds.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 0.3, "{stds:?}");
}

/// The longest interval for a budget round-trips through the closed form, over ten decades,
/// and the first rise it relies on is monotone (sampled at 10⁴ points).
#[test]
fn longest_interval_round_trips() {
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let peak = if mode == Propagation::Interpolate { 1.0 } else { 0.573 };
        let mut last = 0.0;
        for i in 1..=10_000 {
            let s = incommensurate_std(peak * i as f64 / 10_000.0, mode).unwrap();
            assert!(s >= last, "{mode:?} not monotone at {i}");
            last = s;
        }
        let v = Sinusoid::new(2e-5_f64, 3.0, 0.4).unwrap();
        for &fraction in &[1e-10, 1e-6, 1e-3, 0.1, 0.5, 0.9, 0.999] {
            let budget = fraction * 2e-5 * if mode == Propagation::Interpolate { 1.0 } else { 1.819 };
            let MaxInterval::Limited(dt) = longest_interval(&v, budget, mode).unwrap() else {
                panic!("limited expected for {fraction}");
            };
            let s = 2e-5 * incommensurate_std(dt * 3.0, mode).unwrap();
            assert!((s - budget).abs() <= 1e-12 * budget, "{mode:?} {fraction}: {s} vs {budget}");
        }
        assert_eq!(longest_interval(&v, 4e-5, mode).unwrap(), MaxInterval::Unlimited);
    }
    assert!(matches!(
        sensor_noise(1.0_f64, 2.0),
        Err(AnalyticError::ObservedBelowPseudonoise { observed, predicted }) if observed == 1.0 && predicted == 2.0
    ));
}

/// PSD: a narrow line of power P integrates to the single tone of amplitude √(2P); a white PSD
/// matches an independent composite-Simpson integral of the transfer function.
#[test]
fn psd_integrals() {
    let dt = 0.1;
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for &f0 in &[0.7, 3.3, 5.7, 12.1] {
            let (power, w) = (2.5e-11, 1e-6 * f0);
            let line = |f: f64| if (f - f0).abs() <= w { power / (2.0 * w) } else { 0.0 };
            let s = psd_std(line, f0 - w, f0 + w, dt, mode, PsdOptions::default()).unwrap();
            let tone = Sinusoid::new((2.0 * power).sqrt(), f0, 0.0).unwrap();
            let p = predict(&tone, &Schedule::new(0.0, dt).unwrap(), None, mode, Window::Unbounded).unwrap();
            // The line's width changes the result by O((w·dt)²) relative: 1e-12 here.
            assert!((s - p.std).abs() < 1e-9 * p.std, "{mode:?} f0={f0}: {s} vs {}", p.std);
        }
        let level = 1e-12;
        let s = psd_std(|_f: f64| level, 0.0, 23.0, dt, mode, PsdOptions::default()).unwrap();
        // Composite Simpson with 2·10⁵ panels on [0, 23] Hz (error ~ h⁴·max|f⁗| ≈ 1e-16 relative).
        let n = 200_000;
        let h = 23.0 / n as f64;
        let integrand = |f: f64| if f == 0.0 { 0.0 } else { level * transfer(f, dt, mode).unwrap().powi(2) };
        let mut sum = integrand(0.0) + integrand(23.0);
        for i in 1..n {
            sum += integrand(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let reference = (sum * h / 3.0).sqrt();
        assert!((s - reference).abs() < 1e-9 * reference, "{mode:?}: {s} vs {reference}");
    }
    assert!(matches!(
        psd_std(|_f: f64| -1.0, 0.0, 1.0, dt, Propagation::Interpolate, PsdOptions::default()),
        Err(AnalyticError::InvalidDensity { .. })
    ));
    assert!(matches!(
        psd_std(|_f: f64| 1.0, 2.0, 1.0, dt, Propagation::Interpolate, PsdOptions::default()),
        Err(AnalyticError::EmptyBand { .. })
    ));
    // An evaluation budget too small for the band is reported, not silently truncated.
    let tight = PsdOptions { max_evaluations: 100, ..PsdOptions::default() };
    assert!(matches!(
        psd_std(|_f: f64| 1.0, 0.0, 100.0, dt, Propagation::Interpolate, tight),
        Err(AnalyticError::NotConverged { .. })
    ));
}

/// Two incommensurate tones: variances add (engine over 40 000 measurements, 3% = 8 s.e.).
#[test]
fn multi_tone_variances_add() {
    let v = MultiTone::new(vec![
        Sinusoid::new(1.0, 1.0, 0.2).unwrap(),
        Sinusoid::new(0.4, 2f64.sqrt(), 1.0).unwrap(),
    ])
    .unwrap();
    let gyro = Schedule::new(0.0, 0.23).unwrap();
    let sensor = Schedule::new(0.0, sensor_cadence()).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let p = predict(&v, &gyro, None, mode, Window::Unbounded).unwrap();
        assert_eq!(p.method, Method::MultiTone { tones: 2 });
        let sim =
            residuals(&v, &Gyro::ideal(gyro), &DisplacementSensor::exact(sensor), mode, Span::first(40_000))
                .unwrap()
                .summary()
                .statistics()
                .unwrap();
        assert!((sim.std - p.std).abs() < 0.03 * p.std, "{mode:?}: {} vs {}", sim.std, p.std);
    }
}

/// A vibration without tones falls back to the engine over the span.
#[test]
fn toneless_vibration_is_simulated() {
    struct Chirp;
    impl Vibration<f64> for Chirp {
        fn displacement(&self, t: f64) -> f64 {
            (t * (1.0 + 0.01 * t)).sin()
        }
    }
    let gyro = Schedule::new(0.0, 0.3).unwrap();
    let sensor = Schedule::new(0.0, 0.07).unwrap();
    let mode = Propagation::Interpolate;
    let p = predict(&Chirp, &gyro, Some(&sensor), mode, Window::Duration(50.0)).unwrap();
    // Independent reference: eqs. 2–4 by hand on the 715 measurements t_j = 0.07 j ≤ 50 (50/0.07
    // = 714.3, so no measurement sits on the window's end), interpolating between the gyro
    // samples 0.3 k ≤ t_j < 0.3 (k + 1); mean and std (n − 1) summed directly. Where t_j falls on
    // a gyro sample both neighbouring intervals give p = 0, so the choice of k there is
    // immaterial. Rounding: the sample times differ from the crate's exactly rounded grid by
    // ~1e-16 s, the displacements are O(1) and the sums are over 715 terms: 1e-12 is ample.
    let theta = |t: f64| (t * (1.0 + 0.01 * t)).sin();
    let ps: Vec<f64> = (0..715)
        .map(|j| {
            let t = 0.07 * f64::from(j);
            let k = (t / 0.3).floor();
            let (t0, t1) = (0.3 * k, 0.3 * (k + 1.0));
            let expected = theta(t0) + (theta(t1) - theta(t0)) * (t - t0) / (t1 - t0);
            theta(t) - expected
        })
        .collect();
    let n = ps.len() as f64;
    let mean = ps.iter().sum::<f64>() / n;
    let std = (ps.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert_eq!(p.method, Method::Simulation { count: 715 });
    assert!((p.mean - mean).abs() < 1e-12 && (p.std - std).abs() < 1e-12, "{p:?} vs {mean} {std}");
    assert!(std > 1e-3, "the chirp is not trivially reproduced: std {std}");
    assert_eq!(
        predict(&Chirp, &gyro, None, mode, Window::Duration(50.0)),
        Err(AnalyticError::NeedsSimulation)
    );
}

/// The crate is generic: f32 gives the same curve to f32 precision.
#[test]
fn f32_agrees_with_f64() {
    for &c in &[1e-20_f32, 1e-3, 0.2, 0.57, 3.3, 1e6] {
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let a = incommensurate_std(c, mode).unwrap() as f64;
            let b = incommensurate_std(c as f64, mode).unwrap();
            assert!((a - b).abs() <= 1e-5 * b, "{c} {mode:?}: {a} vs {b}");
        }
    }
}

/// Figure 4's surface against an independent 2 000-point midpoint rule of the line's square
/// (error ≤ h²/24·max|f''| ≈ 1e-8 for this quadratic-in-u integrand, in fact exact to rounding
/// plus h²/12·(b−a)²), and its phase average, `1/3 + cos Δφ/6` (docs/theory.md §8).
#[test]
fn figure_4_surface() {
    use pseudonoise::analytic::interpolated_rms;
    for i in 0..12 {
        for j in 0..12 {
            let phi0 = i as f64 * TAU / 12.0;
            let dphi = TAU + j as f64 * TAU / 12.0;
            let (a, b) = (phi0.sin(), (phi0 + dphi).sin());
            let n = 2000;
            let mut sum = 0.0;
            for k in 0..n {
                let u = (k as f64 + 0.5) / n as f64;
                sum += ((1.0 - u) * a + u * b).powi(2);
            }
            let reference = (sum / n as f64).sqrt();
            let r = interpolated_rms(phi0, dphi).unwrap();
            assert!((r - reference).abs() < 1e-7, "{phi0} {dphi}: {r} vs {reference}");
        }
    }
    for &dphi in &[0.3, 2.0, 4.5] {
        let n = 720;
        let mean_sq =
            (0..n).map(|k| interpolated_rms(k as f64 * TAU / n as f64, dphi).unwrap().powi(2)).sum::<f64>()
                / n as f64;
        // Trapezoid rule on a trigonometric polynomial of degree 2 is exact for n > 2.
        assert!((mean_sq - (1.0 / 3.0 + f64::cos(dphi) / 6.0)).abs() < 1e-14);
    }
}

/// Only p ≥ 1, q ∈ {1, 2}, lowest terms have a rate law; a finite span at an exact resonance
/// gives the same statistics as the unbounded record.
#[test]
fn phase_law_arguments_and_exact_spans() {
    for (p, q) in [(0u64, 1u64), (2, 2), (1, 3), (1, 0)] {
        assert_eq!(
            PhaseLaw::<f64>::rate(p, q, Propagation::Interpolate),
            Err(AnalyticError::NotAResonance { p, q })
        );
    }
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let gyro = Schedule::new(0.1, 1.5).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let a = predict(&v, &gyro, None, mode, Window::Unbounded).unwrap();
        let b = predict(&v, &gyro, None, mode, Window::Duration(1e4)).unwrap();
        assert_eq!(a.method, Method::RateResonance);
        assert!((a.std - b.std).abs() < 1e-15 && (a.mean - b.mean).abs() < 1e-15);
        // φ_g = 2π·0.1 at c = 3/2 (Δ = 3π): the gyro phases alternate between φ_g and φ_g + π,
        // and an incommensurate sensor spreads u uniformly over the interval (interpolation
        // [0, 1], extrapolation [1, 2]). Reference: the two parities averaged and u integrated
        // by an n-node midpoint rule of eq. 4 (tests/common/reference.rs). With |p| ≤ 4,
        // |p'| ≤ Δ + 2 and |p''| ≤ Δ² (the linear part has no curvature), |(p²)''| ≤
        // 2(|p'|² + |p||p''|) < 1000, so the rule's error is ≤ 1000/(24 n²) < 5e-9 at n = 10⁵.
        let (phi_g, delta, n) = (TAU * 0.1, 3.0 * PI, 100_000_u32);
        let offset = if mode == Propagation::Interpolate { 0.0 } else { 1.0 };
        let (mut m1, mut m2) = (0.0, 0.0);
        for phi0 in [phi_g, phi_g + PI] {
            for u in r::nodes(n, offset) {
                let p = r::eq4_pseudonoise(phi0, delta, u);
                m1 += p;
                m2 += p * p;
            }
        }
        let (m1, m2) = (m1 / (2.0 * f64::from(n)), m2 / (2.0 * f64::from(n)));
        assert!((a.mean - m1).abs() < 1e-8, "{mode:?}: mean {} vs {m1}", a.mean);
        assert!(
            (a.std * a.std - (m2 - m1 * m1)).abs() < 1e-8,
            "{mode:?}: std {} vs {}",
            a.std,
            (m2 - m1 * m1).sqrt()
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// `PhaseLaw::averaged` (sinc-weighted midpoint formulas) equals the explicit average of the
    /// pointwise moments over the drift (20 000-point midpoint rule of trigonometric integrands
    /// with second derivatives ≤ 4·(|e₁| + |e₂|) ≤ 12: error ≤ h²/24·12 < 5e-7 for widths up to
    /// 20 rad).
    #[test]
    fn averaged_law_is_the_mean_of_pointwise_moments(from in -10.0f64..10.0, width in 0.0f64..20.0, which in 0usize..4, ext in any::<bool>()) {
        let mode = mode_of(ext);
        let law = match which {
            0 => PhaseLaw::rate(1, 1, mode).unwrap(),
            1 => PhaseLaw::rate(3, 2, mode).unwrap(),
            2 => PhaseLaw::sensor(0.37, false, mode).unwrap(),
            _ => PhaseLaw::sensor(4.1, false, mode).unwrap(),
        };
        let n = 20_000;
        let (mut m1, mut m2) = (0.0, 0.0);
        for k in 0..n {
            let phi = from + width * (k as f64 + 0.5) / n as f64;
            let m = law.at(phi).unwrap();
            m1 += m.mean;
            m2 += m.std * m.std + m.mean * m.mean;
        }
        let (m1, m2) = (m1 / n as f64, m2 / n as f64);
        let avg = law.averaged(from, from + width).unwrap();
        prop_assert!((avg.mean - m1).abs() < 1e-6, "{} vs {}", avg.mean, m1);
        let var = (m2 - m1 * m1).max(0.0);
        prop_assert!((avg.std * avg.std - var).abs() < 1e-6, "{} vs {}", avg.std * avg.std, var);
    }
}

/// The documented 1% limits of the high-cadence asymptote (docs/theory.md §2, mpmath roots
/// 0.10795 and 0.061205).
#[test]
fn high_cadence_asymptote_limits() {
    use pseudonoise::analytic::high_cadence_asymptote;
    for (mode, root) in [(Propagation::Interpolate, 0.107_948_5), (Propagation::Extrapolate, 0.061_205_06)] {
        let ratio = |c: f64| incommensurate_std(c, mode).unwrap() / high_cadence_asymptote(c, mode).unwrap();
        assert!(ratio(root * 0.999) > 0.99 && ratio(root * 1.001) < 0.99, "{mode:?}");
    }
}
