//! Properties of the 1-D pseudonoise model (issue 2, "Tests"), checked on the time-domain
//! stream against independent references (`common::reference`) with proven tolerances
//! (`common::tolerance`). Both `f32` and `f64` are exercised.

mod common;

use common::{reference as r, tolerance as tol};
use proptest::prelude::*;
use pseudonoise::*;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// Statistics of the pseudonoise, the measured and the expected displacements of one run.
struct Run {
    p: Statistics<f64>,
    measured: Statistics<f64>,
    expected: Statistics<f64>,
}

fn finish<T: Real>(s: Summary<T>) -> Statistics<f64> {
    let s = s.statistics().expect("runs are non-empty");
    Statistics {
        count: s.count,
        mean: s.mean.as_f64(),
        std: s.std.as_f64(),
        rms: s.rms.as_f64(),
        min: s.min.as_f64(),
        max: s.max.as_f64(),
    }
}

/// Unit vibration (time in periods), gyro at `rate_start + k·c`, sensor at
/// `sensor_start + j·sensor`, `count` measurements from `j = 0`.
fn simulate<T: Real>(
    c: f64,
    rate_start: f64,
    sensor: f64,
    sensor_start: f64,
    count: u64,
    mode: Propagation,
) -> Run {
    let v = Sinusoid::<T>::unit(T::zero()).unwrap();
    let g = Gyro::ideal(Schedule::new(T::of(rate_start), T::of(c)).unwrap());
    let s = DisplacementSensor::exact(Schedule::new(T::of(sensor_start), T::of(sensor)).unwrap());
    let (mut p, mut m, mut e) = (Summary::new(), Summary::new(), Summary::new());
    for res in residuals(&v, &g, &s, mode, Span::first(count)).unwrap() {
        p.push(res.pseudonoise);
        m.push(res.measured);
        e.push(res.expected);
    }
    Run { p: finish(p), measured: finish(m), expected: finish(e) }
}

/// The midpoint design (see `common::tolerance`): sensor cadence `c/n`, first measurement
/// `c/(2n)` after gyro sample 0, `intervals` gyro intervals. `c` must be a dyadic rational so that
/// `c/n` is exact.
fn midpoint_design<T: Real>(c: f64, rate_start: f64, n: u32, intervals: u64, mode: Propagation) -> Run {
    let step = c / f64::from(n);
    simulate::<T>(c, rate_start, step, rate_start + step / 2.0, intervals * u64::from(n), mode)
}

fn offset(mode: Propagation) -> f64 {
    match mode {
        Propagation::Interpolate => 0.0,
        Propagation::Extrapolate => 1.0,
        // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
        other => unreachable!("not a scheme of this test: {other:?}"),
    }
}

/// Checks a midpoint-design run against the closed form `closed` (a variance).
fn check_variance<T: Real>(c: f64, n: u32, intervals: u64, mode: Propagation, run: &Run, closed: f64) {
    let count = run.p.count as f64;
    let bessel = count / (count - 1.0);
    let v_mid = r::midpoint_variance(c, n, offset(mode));
    // Closed form vs. the midpoint rule it is sampled with.
    let quad = tol::midpoint(c, n);
    assert!((v_mid - closed).abs() <= quad, "c={c}: V_mid {v_mid} vs closed form {closed}");
    let bound = bessel * (v_mid * tol::design(c, intervals) + quad)
        + tol::variance_shift(closed, tol::rounding::<T>());
    let sim = run.p.std * run.p.std;
    assert!(
        (sim - bessel * closed).abs() <= bound,
        "{mode:?} c={c}: simulated variance {sim} vs closed form {closed} (bound {bound})"
    );
}

/// Dyadic rate cadences `m/1024` in `[lo, hi]` whose `2c` stays at least 0.1 from an integer
/// (so the gyro phases average out: |sin 2πc| ≥ sin 0.1π).
fn dyadic_cadence(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    ((lo * 1024.0) as u32..=(hi * 1024.0) as u32).prop_map(|m| f64::from(m) / 1024.0).prop_filter(
        "away from half-integer resonances",
        |c| {
            let f = (2.0 * c).fract();
            (0.1..=0.9).contains(&f)
        },
    )
}

fn mode() -> impl Strategy<Value = Propagation> {
    prop_oneof![Just(Propagation::Interpolate), Just(Propagation::Extrapolate)]
}

fn closed_form(mode: Propagation, c: f64) -> f64 {
    match mode {
        Propagation::Interpolate => r::variance_interpolate(c),
        Propagation::Extrapolate => r::variance_extrapolate(c),
        // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
        other => unreachable!("not a scheme of this test: {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// The references themselves.

#[test]
fn g_matches_eq4_and_its_expansion() {
    // Eq. 4 evaluated directly vs. p = Im(e^{iφ0} g(u)) and the expansion of |g|²: identities,
    // so only rounding separates them (values ≤ 4, a few ulps each: 1e-13).
    for &c in &[0.03, 0.31, 0.57, 1.37, 4.9] {
        let d = TAU * c;
        for &phi0 in &[0.0_f64, 0.7, 2.9, -1.3] {
            for i in 0..=40 {
                let u = i as f64 / 20.0; // 0 … 2: both modes
                let (re, im) = r::g(u, d);
                let via_g = phi0.sin() * re + phi0.cos() * im;
                assert!((r::eq4_pseudonoise(phi0, d, u) - via_g).abs() < 1e-13);
                assert!((re * re + im * im - r::g_squared(u, d)).abs() < 1e-13);
            }
        }
    }
}

#[test]
fn closed_forms_match_quadrature_and_limits() {
    // ½∫|g|² by a 20 000-node midpoint rule (error ≤ tol::midpoint(c, 20000) < 2e-8 for c ≤ 5).
    for &c in &[0.05, 0.2, 0.57, 1.0, 1.3, 2.5, 4.9] {
        let n = 20_000;
        for (mode, closed) in [
            (Propagation::Interpolate, r::variance_interpolate(c)),
            (Propagation::Extrapolate, r::variance_extrapolate(c)),
        ] {
            let q = r::midpoint_variance(c, n, offset(mode));
            assert!((q - closed).abs() <= tol::midpoint(c, n), "{mode:?} c={c}: {q} vs {closed}");
        }
    }
    // The paper's landmarks (docs/theory.md): 1 at integer c, 1.819 peak of extrapolation at 0.57
    // (paper: "roughly 1.82"), √(2/3) = 0.816 and √(8/3) = 1.633 at large half-integers.
    assert!((r::variance_interpolate(3.0) - 1.0).abs() < 1e-15);
    assert!((r::variance_extrapolate(0.57).sqrt() - 1.819).abs() < 5e-4);
    assert!((r::variance_interpolate(1000.5).sqrt() - (2.0_f64 / 3.0).sqrt()).abs() < 1e-6);
    assert!((r::variance_extrapolate(1000.5).sqrt() - (8.0_f64 / 3.0).sqrt()).abs() < 1e-3);
    // Small-cadence limits Δ⁴/240 and 31Δ⁴/240: relative corrections are O(Δ²); at c = 0.01
    // (Δ² = 0.004) they are below 0.1 % (the closed form still has ~10 good digits there).
    let c = 0.01;
    assert!((r::variance_interpolate(c) / r::small_cadence_interpolate(c) - 1.0).abs() < 1e-3);
    assert!((r::variance_extrapolate(c) / r::small_cadence_extrapolate(c) - 1.0).abs() < 1e-3);
}

#[test]
fn half_cadence_forms_match_quadrature() {
    // The cadence-0.5 mean squares vs. a 20 000-node midpoint rule of h²; |(h²)''| ≤ 132 on
    // u ∈ [0, 2] (|h| ≤ 4, |h'| ≤ π + 2, |h''| ≤ π²), error ≤ 132/(24·n²) < 1.4e-8.
    for &phi in &[0.0, 0.4, 1.1, 2.5, 4.0] {
        for (off, closed) in
            [(0.0, r::half_cadence_interpolate_ms(phi)), (1.0, r::half_cadence_extrapolate_ms(phi))]
        {
            let n = 20_000;
            let q = r::nodes(n, off).map(|u| r::half_cadence_h(phi, u).powi(2)).sum::<f64>() / f64::from(n);
            assert!((q - closed).abs() < 1.4e-8, "phase {phi}, offset {off}: {q} vs {closed}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The model against the references.

fn agrees_with_closed_form<T: Real>(c: f64, rate_deg: f64, mode: Propagation) {
    let (n, intervals) = (64, 2000);
    let run = midpoint_design::<T>(c, rate_deg / 360.0, n, intervals, mode);
    check_variance::<T>(c, n, intervals, mode, &run, closed_form(mode, c));
    // The mean vanishes: |mean| ≤ D₁·√(2 V_mid) + δ.
    let v = r::midpoint_variance(c, n, offset(mode));
    let bound = tol::dirichlet(intervals, c) * (2.0 * v).sqrt() + tol::rounding::<T>();
    assert!(run.p.mean.abs() <= bound, "mean {} > {bound}", run.p.mean);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Away from resonances the simulated std matches the closed forms (Figure 5's curve).
    #[test]
    fn stream_matches_closed_form_f64(c in dyadic_cadence(0.05, 3.0), rate_deg in 0.0_f64..360.0, m in mode()) {
        agrees_with_closed_form::<f64>(c, rate_deg, m);
    }

    #[test]
    fn stream_matches_closed_form_f32(c in dyadic_cadence(0.05, 3.0), rate_deg in 0.0_f64..360.0, m in mode()) {
        agrees_with_closed_form::<f32>(c, rate_deg, m);
    }

    /// Pseudonoise → 0 quadratically in the gyro interval: std/Δ² → 1/√240 (interpolation) and
    /// √31/√240 (extrapolation), with an O(Δ²) correction that the closed forms put below
    /// 0.2 Δ² (relative) for c ≤ 0.04.
    #[test]
    fn vanishes_quadratically(m in 10u32..=40, rate_deg in 0.0_f64..360.0, mode in mode()) {
        let c = f64::from(m) / 1024.0; // 0.0098 … 0.039
        let (n, intervals) = (32, 16_000);
        let run = midpoint_design::<f64>(c, rate_deg / 360.0, n, intervals, mode);
        check_variance::<f64>(c, n, intervals, mode, &run, closed_form(mode, c));
        let d = TAU * c;
        let leading = match mode {
            Propagation::Interpolate => (1.0_f64 / 240.0).sqrt(),
            Propagation::Extrapolate => (31.0_f64 / 240.0).sqrt(),
            // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
            other => unreachable!("not a scheme of this test: {other:?}"),
        };
        let ratio = run.p.std / (d * d) / leading;
        // Allowed: the O(Δ²) correction, the midpoint rule's relative error for the polynomial
        // leading term (2.5/n²) and the design's gyro-phase bound.
        let allowed = 0.2 * d * d + 2.5 / f64::from(n * n) + tol::design(c, intervals);
        prop_assert!((ratio - 1.0).abs() <= allowed, "c={} ratio {} allowed {}", c, ratio, allowed);
    }

    /// Low rate cadence (the paper's "Low Rate Cadence" section): many vibration periods between
    /// gyro samples, so θ_m and θ_expected are uncorrelated and var p is the sum of
    /// var θ_m = ½ (eq. 7) and the variance of θ_expected, derived here independently of the
    /// crate. θ_expected lies on the line through (φ0, sin φ0) and (φ0 + Δ, sin(φ0 + Δ)),
    /// Δ = 2πc; averaging over a uniform φ0 (E sin² = ½, E sin φ0 sin(φ0 + Δ) = ½ cos Δ) and a
    /// uniform position w on the line:
    /// - interpolation, θ_exp = (1 − w) sin φ0 + w sin φ1, w ∈ [0, 1]:
    ///   ½[E(1 − w)² + E w²] + E[w(1 − w)] cos Δ = 1/3 + cos Δ/6 (Figure 4's phase average);
    /// - extrapolation, θ_exp = (1 + w) sin φ1 − w sin φ0, w ∈ [0, 1]:
    ///   ½[E(1 + w)² + E w²] − E[w(1 + w)] cos Δ = 4/3 − (5/6) cos Δ.
    ///
    /// Truncation of the limit: the neglected covariance −2 cov(θ_m, θ_exp) is
    /// 2(1 − cos Δ)/Δ² ≤ 4/Δ² (interpolation) and ≤ 3/Δ + 4/Δ² (extrapolation), from
    /// integrating E[sin φ_m θ_exp] over w. The generator keeps 2c at least 0.1 from an integer
    /// (at 2c ∈ ℤ the gyro phases take one or two values and do not average: resonance) and
    /// c ≥ 30 (Δ ≥ 188). Sampling: N = 200 000 measurements at a sensor cadence S = c·κ,
    /// κ = (√5 − 1)/9 (≈ 7.3 measurements per gyro interval, positions u a golden-ratio Weyl
    /// sequence), S kept with |sin 2πS|, |sin πS| ≥ 0.1 so the measurement phases average. The
    /// statistical tolerance is five iid standard errors of a sample variance (CLT):
    /// sd(s²) ≤ √(E p⁴/N) ≤ max|p|·√(E p²/N), with max|p| ≤ 2 (interpolation) or 4
    /// (extrapolation) and E p² ≤ 1 or 3.
    #[test]
    fn low_cadence_limit(m in (30 * 1024)..=(200 * 1024), rate_deg in 0.0_f64..360.0, mode in mode()) {
        let c = f64::from(m) / 1024.0;
        let f2 = (2.0 * c).fract();
        prop_assume!((0.1..=0.9).contains(&f2), "2c near an integer: resonance");
        let sensor = c * (5.0_f64.sqrt() - 1.0) / 9.0;
        prop_assume!((TAU * sensor).sin().abs() >= 0.1 && (PI * sensor).sin().abs() >= 0.1);
        let count = 200_000_u64;
        let run = simulate::<f64>(c, rate_deg / 360.0, sensor, 0.0123, count, mode);
        let n = count as f64;
        let d = TAU * c;
        // Eq. 7: var θ_m → ½; the deviation is bounded by the phase sums of the N measurements
        // (a geometric sum, tol::dirichlet) and the n − 1 normalisation.
        let dm = 0.5 * tol::dirichlet(count, 2.0 * sensor) + tol::dirichlet(count, sensor).powi(2) + 1.0 / n;
        let vm = run.measured.std.powi(2);
        prop_assert!((vm - 0.5).abs() <= dm + 1e-12, "var θ_m = {} (eq. 7: ½)", vm);
        let (var_exp, truncation, p_max, ms_max) = match mode {
            Propagation::Interpolate => (1.0 / 3.0 + d.cos() / 6.0, 4.0 / (d * d), 2.0, 1.0),
            Propagation::Extrapolate => (4.0 / 3.0 - 5.0 / 6.0 * d.cos(), 3.0 / d + 4.0 / (d * d), 4.0, 3.0),
            // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
            other => unreachable!("not a scheme of this test: {other:?}"),
        };
        let se = p_max * (ms_max / n).sqrt();
        let ve = run.expected.std.powi(2);
        prop_assert!((ve - var_exp).abs() <= 5.0 * se, "var θ_exp {} vs {} (c = {})", ve, var_exp, c);
        let vp = run.p.std.powi(2);
        let limit = 0.5 + var_exp;
        prop_assert!(
            (vp - limit).abs() <= truncation + 5.0 * se,
            "{:?} c = {}: var p {} vs low-cadence limit {} (truncation {}, se {})", mode, c, vp, limit, truncation, se
        );
    }

    /// High rate cadence (the paper's eqs. 5–6): p → 0 quadratically in the gyro interval h.
    /// Linear interpolation of θ = A sin(ωt + φ) errs by θ''(ξ)/2·(t − t0)(t − t1), so
    /// |p| ≤ A ω² h²/8 (the product peaks at h²/4 mid-interval); extrapolation to t ∈ [t1, t1 + h]
    /// errs by at most A ω² h²/2 · 2h² / h² = A ω² h². Both are attained to first order: at the
    /// interval's midpoint (u = ½, resp. 1.5 for extrapolation from the previous interval) the
    /// weight is h²/8 (resp. 3h²/8) and θ''(ξ) differs from θ''(t) by at most A ω²·|ω(ξ − t)|
    /// ≤ Aω²·Δ/2 (resp. 1.5Δ), Δ = ωh; over 1000 intervals of phase step Δ ≥ 0.01 the
    /// midpoints pass within Δ/2 of a peak of |sin|, so max|p| ≥ weight·Aω²(1 − Δ²/8 − 1.5Δ).
    /// Rounding: 64ε·A per residual (tol::rounding).
    #[test]
    fn high_cadence_limit(
        a in 1e-6_f64..10.0,
        f in 0.01_f64..100.0,
        delta in 0.01_f64..0.3,
        phase in 0.0..TAU,
        start in -5.0_f64..5.0,
        s_frac in 0.01_f64..3.0,
        s_off in 0.0_f64..1.0,
        mode in mode(),
    ) {
        let v = Sinusoid::new(a, f, phase).unwrap();
        let w = TAU * f;
        let h = delta / w;
        let g = Gyro::ideal(Schedule::new(start, h).unwrap());
        let (bound, weight) = match mode {
            Propagation::Interpolate => (a * w * w * h * h / 8.0, 1.0 / 8.0),
            Propagation::Extrapolate => (a * w * w * h * h, 3.0 / 8.0),
            // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
            other => unreachable!("not a scheme of this test: {other:?}"),
        };
        let rounding = tol::rounding::<f64>() * a;
        // Any sensor schedule: the bound holds measurement by measurement.
        let s = DisplacementSensor::exact(Schedule::new(start + s_off * h, s_frac * h).unwrap());
        for r in residuals(&v, &g, &s, mode, Span::first(2000)).unwrap() {
            prop_assert!(r.pseudonoise.abs() <= bound + rounding, "{:?}: |p| = {} > {}", mode, r.pseudonoise.abs(), bound);
        }
        // Mid-interval sensor: the bound's leading term is attained.
        let mid = DisplacementSensor::exact(Schedule::new(start + h / 2.0, h).unwrap());
        let worst = residuals(&v, &g, &mid, mode, Span::first(1000))
            .unwrap()
            .map(|r| r.pseudonoise.abs())
            .fold(0.0, f64::max);
        let slack = match mode {
            Propagation::Interpolate => delta / 2.0,
            Propagation::Extrapolate => 1.5 * delta,
            // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
            other => unreachable!("not a scheme of this test: {other:?}"),
        };
        let floor = weight * a * delta * delta * (1.0 - delta * delta / 8.0 - slack) - rounding;
        prop_assert!(worst >= floor, "{:?} Δ = {}: max|p| = {} < {}", mode, delta, worst, floor);
    }

    /// Integer rate cadence: every gyro sample sees the same displacement, so the rates are zero,
    /// θ_expected = sin φ_g for every measurement, and std p = std θ_m = 1/√2 whatever the phases;
    /// the mean is −sin φ_g (docs/theory.md).
    #[test]
    fn integer_cadence_is_one_over_root_two(
        k in 1u32..=10,
        rate_deg in 0.0_f64..360.0,
        sensor_deg in 0.0_f64..360.0,
        sensor in 0.05..0.2,
        mode in mode(),
    ) {
        integer_cadence::<f64>(k, rate_deg, sensor_deg, sensor, mode);
        integer_cadence::<f32>(k, rate_deg, sensor_deg, sensor, mode);
    }

    /// Cadence 0.5: the std depends on the phase of the gyro samples and is 1/√2 at phase 0
    /// (Figure 8's end points). Midpoint design with an even number of intervals: the signs ±
    /// cancel the mean exactly, and the mean square is the n-node midpoint rule of h².
    #[test]
    fn half_cadence_depends_on_phase(rate_deg in 0.0_f64..360.0, mode in mode()) {
        let (n, intervals) = (256, 64);
        let run = midpoint_design::<f64>(0.5, rate_deg / 360.0, n, intervals, mode);
        let phi = rate_deg.to_radians();
        let closed = match mode {
            Propagation::Interpolate => r::half_cadence_interpolate_ms(phi),
            Propagation::Extrapolate => r::half_cadence_extrapolate_ms(phi),
            // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
            other => unreachable!("not a scheme of this test: {other:?}"),
        };
        let count = run.p.count as f64;
        // Midpoint rule for h²: ≤ 132/(24 n²) (see half_cadence_forms_match_quadrature).
        let bound = count / (count - 1.0) * 132.0 / (24.0 * f64::from(n * n)) + 1e-12;
        prop_assert!(run.p.mean.abs() < 1e-12);
        prop_assert!((run.p.std.powi(2) - closed * count / (count - 1.0)).abs() <= bound);
    }
}

fn integer_cadence<T: Real>(k: u32, rate_deg: f64, sensor_deg: f64, sensor: f64, mode: Propagation) {
    let c = f64::from(k);
    let count = 4096;
    let run = simulate::<T>(c, rate_deg / 360.0, sensor, sensor_deg / 360.0, count, mode);
    let phi_g = rate_deg.to_radians();
    let eps = T::epsilon().as_f64();
    // The rates are zero: the expected displacement is constant, to the rounding of the gyro
    // phase reduction (a few ulps; 4 allowed, plus the f32 rounding of the phase itself).
    assert!(run.expected.max - run.expected.min <= 4.0 * eps, "{:?}", run.expected);
    assert!((run.expected.mean - phi_g.sin()).abs() <= 8.0 * eps, "{}", run.expected.mean);
    let bessel = count as f64 / (count as f64 - 1.0);
    let d1 = tol::dirichlet(count, sensor);
    let delta = tol::rounding::<T>();
    let bound =
        bessel * (0.5 * tol::dirichlet(count, 2.0 * sensor) + d1 * d1) + tol::variance_shift(0.5, delta);
    assert!((run.p.std.powi(2) - 0.5 * bessel).abs() <= bound, "std {}", run.p.std);
    // The mean also inherits the single-precision rounding of φ_g's sine (≤ 8 ε).
    assert!((run.p.mean + phi_g.sin()).abs() <= d1 + delta + 8.0 * eps, "mean {}", run.p.mean);
}

#[test]
fn half_cadence_phase_zero_and_quarter() {
    // Phase 0: every gyro sample reads sin(kπ) = 0, the rates vanish and std = 1/√2 (paper).
    // Phase 90°: interpolation E[p²] = ½ + 1/3 − 8/π² = 0.0228, far from ½.
    for (mode, t) in [(Propagation::Interpolate, 0.5), (Propagation::Extrapolate, 0.5)] {
        let run = midpoint_design::<f64>(t, 0.0, 256, 64, mode);
        assert!((run.p.std - FRAC_1_SQRT_2).abs() < 1e-4, "{mode:?}: {}", run.p.std);
        assert!(run.expected.max.abs() < 1e-15 && run.expected.min.abs() < 1e-15);
    }
    let quarter = midpoint_design::<f64>(0.5, 0.25, 256, 64, Propagation::Interpolate);
    assert!((quarter.p.std - r::half_cadence_interpolate_ms(PI / 2.0).sqrt()).abs() < 1e-3);
    assert!(quarter.p.std < 0.2);
}

fn linear_in_amplitude<T: Real>(a: f64, c: f64, sensor: f64, phase: f64, mode: Propagation) {
    let unit = Sinusoid::<T>::new(T::one(), T::one(), T::of(phase)).unwrap();
    let scaled = Sinusoid::<T>::new(T::of(a), T::one(), T::of(phase)).unwrap();
    let g = Gyro::ideal(Schedule::new(T::of(0.013), T::of(c)).unwrap());
    let s = DisplacementSensor::exact(Schedule::new(T::zero(), T::of(sensor)).unwrap());
    let one = residuals(&unit, &g, &s, mode, Span::first(500)).unwrap();
    let big = residuals(&scaled, &g, &s, mode, Span::first(500)).unwrap();
    for (x, y) in one.zip(big) {
        let diff = (y.pseudonoise.as_f64() - a * x.pseudonoise.as_f64()).abs();
        assert!(diff <= tol::amplitude::<T>(a), "A = {a}: {diff}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Pseudonoise is linear in the vibration amplitude (paper: "Pseudonoise magnitudes are
    /// linear with vibration amplitude"), residual by residual.
    #[test]
    fn linear_in_amplitude_f64(a in 1e-6..1e3, c in 0.05..5.0, s in 0.01..0.5, ph in 0.0..TAU, m in mode()) {
        linear_in_amplitude::<f64>(a, c, s, ph, m);
    }

    #[test]
    fn linear_in_amplitude_f32(a in 1e-3..1e3, c in 0.05..5.0, s in 0.01..0.5, ph in 0.0..TAU, m in mode()) {
        linear_in_amplitude::<f32>(a, c, s, ph, m);
    }

    /// Measurements at gyro sample times are reproduced exactly by interpolation (and by
    /// extrapolation, which counts a sample at the measurement time as available): p = 0.
    #[test]
    fn exact_at_gyro_sample_times(m in 1u32..4096, every in 1u32..5, start in -3.0..3.0, ph in 0.0..TAU) {
        let c = f64::from(m) / 1024.0; // dyadic, so every·c is exact
        exact_at_samples::<f64>(c, every, start, ph);
        exact_at_samples::<f32>(c, every, start, ph);
    }
}

fn exact_at_samples<T: Real>(c: f64, every: u32, start: f64, phase: f64) {
    let v = Sinusoid::<T>::unit(T::of(phase)).unwrap();
    let g = Gyro::ideal(Schedule::new(T::of(start), T::of(c)).unwrap());
    let s = DisplacementSensor::exact(Schedule::new(T::of(start), T::of(c * f64::from(every))).unwrap());
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for res in residuals(&v, &g, &s, mode, Span::Indices { first: -50, count: 200 }).unwrap() {
            assert_eq!(res.pseudonoise, T::zero(), "{mode:?} at index {}", res.index);
        }
    }
    // Half-way between samples interpolation is not exact, so the property above is not vacuous.
    // Mid-interval, p = sin(φ_mid)(1 − cos πc) (eq. 4 at u = ½), and the mid phases step by 2πc:
    // unless 2c is an integer they are not all multiples of π, and 1 − cos πc > 0. At 2c ∈ ℤ
    // the midpoints alias onto at most two phases, which may be zeros of sin (e.g. c = 2,
    // phase 0), so the check is skipped there.
    if (2.0 * c).fract() == 0.0 {
        return;
    }
    let mid = DisplacementSensor::exact(Schedule::new(T::of(start + c / 2.0), T::of(c)).unwrap());
    let worst = residuals(&v, &g, &mid, Propagation::Interpolate, Span::first(64))
        .unwrap()
        .map(|r| r.pseudonoise.abs().as_f64())
        .fold(0.0, f64::max);
    assert!(worst > 0.0);
}

// ---------------------------------------------------------------------------------------------
// Long spans.

/// One residual at measurement index ≈ 10⁹ against an independent evaluation with exactly
/// reduced dyadic phases. In units of 1/1024 period: gyro interval 728 (c = 0.7109375), gyro
/// start 5, sensor interval 63 (S = 0.0615234375), sensor start 0; t ≈ 6·10⁷ periods.
#[test]
fn residual_at_a_billionth_measurement() {
    let (c_u, r_u, s_u) = (728_i128, 5_i128, 63_i128);
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let g = Gyro::ideal(Schedule::new(r_u as f64 / 1024.0, c_u as f64 / 1024.0).unwrap());
    let s = DisplacementSensor::exact(Schedule::new(0.0, s_u as f64 / 1024.0).unwrap());
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let first = 1_000_000_007_i64;
        for res in residuals(&v, &g, &s, mode, Span::Indices { first, count: 5 }).unwrap() {
            let t = s_u * i128::from(res.index); // measurement time, exact integer units
            let k_at = (t - r_u).div_euclid(c_u); // last gyro sample at or before t
            let k0 = match mode {
                Propagation::Interpolate => k_at,
                Propagation::Extrapolate => k_at - 1,
                // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
                other => unreachable!("not a scheme of this test: {other:?}"),
            };
            let t0 = r_u + k0 * c_u;
            let cyc = |x: i128| x.rem_euclid(1024) as f64 / 1024.0; // exact phase in cycles
            let (th0, th1, thm) =
                (r::sin_cycles(cyc(t0)), r::sin_cycles(cyc(t0 + c_u)), r::sin_cycles(cyc(t)));
            let u = (t - t0) as f64 / c_u as f64;
            let reference = thm - (th0 + (th1 - th0) * u);
            let naive = {
                let tt = t as f64 / 1024.0;
                let (a, b) = (t0 as f64 / 1024.0, (t0 + c_u) as f64 / 1024.0);
                (TAU * tt).sin() - ((TAU * a).sin() + ((TAU * b).sin() - (TAU * a).sin()) * u)
            };
            let err = (res.pseudonoise - reference).abs();
            assert!(
                err <= tol::LONG_SPAN,
                "{mode:?} j={}: stream {} vs exact {reference} (err {err:e}; naive float error {:e})",
                res.index,
                res.pseudonoise,
                (naive - reference).abs()
            );
        }
    }
}

/// 10⁹ residuals streamed through `Summary`: the compensated statistics must not drift.
/// Midpoint design at c = 19/64 with n = 64 (exact sensor cadence), 15 625 000 gyro intervals, so
/// the design bound is ~1e-7 relative; allowed 1e-6.
///
/// Slow (137 s with `--release` on the shared 2-core development machine); run with
/// `cargo test --release --test model_1d -- --ignored --nocapture streaming_a_billion_residuals`.
#[test]
#[ignore = "10⁹ residuals; see the doc comment for the command"]
fn streaming_a_billion_residuals() {
    let c = 19.0 / 64.0;
    let (n, intervals) = (64, 15_625_000);
    let start = std::time::Instant::now();
    let run = midpoint_design::<f64>(c, 0.1, n, intervals, Propagation::Interpolate);
    println!("1e9 residuals in {:.1} s: std {}", start.elapsed().as_secs_f64(), run.p.std);
    assert_eq!(run.p.count, 1_000_000_000);
    let v_mid = r::midpoint_variance(c, n, 0.0);
    let rel = (run.p.std.powi(2) / v_mid - 1.0).abs();
    assert!(rel <= tol::design(c, intervals) + 1e-6, "relative deviation {rel:e}");
}

// ---------------------------------------------------------------------------------------------
// Every error the public 1-D API can return, with the parameter and value it names.

#[test]
fn every_error_variant() {
    let nan = f64::NAN;
    assert_eq!(
        Sinusoid::new(-1.0_f64, 1.0, 0.0).unwrap_err(),
        Error::Negative { parameter: "amplitude", value: -1.0 }
    );
    assert_eq!(
        Sinusoid::new(1.0_f64, -2.0, 0.0).unwrap_err(),
        Error::NonPositive { parameter: "frequency_hz", value: -2.0 }
    );
    assert!(matches!(Sinusoid::new(nan, 1.0, 0.0), Err(Error::NonFinite { parameter: "amplitude", .. })));
    assert!(matches!(Sinusoid::unit(f64::INFINITY), Err(Error::NonFinite { parameter: "phase", .. })));
    assert_eq!(
        Sinusoid::with_angular_frequency(1.0_f64, 0.0, 0.0).unwrap_err(),
        Error::NonPositive { parameter: "angular_frequency", value: 0.0 }
    );
    assert!(matches!(
        Sinusoid::unit(0.0_f64).unwrap().with_amplitude(-3.0),
        Err(Error::Negative { parameter: "amplitude", value: -3.0 })
    ));
    assert_eq!(MultiTone::<f64>::new(vec![]).unwrap_err(), Error::NoTones);
    assert_eq!(cadence(1.0_f64, 0.0).unwrap_err(), Error::NonPositive { parameter: "period", value: 0.0 });
    assert!(matches!(cadence(nan, 1.0), Err(Error::NonFinite { parameter: "interval", .. })));

    assert_eq!(
        Schedule::new(0.0_f64, -0.5).unwrap_err(),
        Error::NonPositive { parameter: "interval", value: -0.5 }
    );
    assert!(matches!(
        Schedule::new(f64::NEG_INFINITY, 1.0),
        Err(Error::NonFinite { parameter: "start", .. })
    ));
    assert!(matches!(
        Schedule::on_clock(0.0_f64, 1.0, nan),
        Err(Error::NonFinite { parameter: "resolution", .. })
    ));
    let sched = Schedule::new(0.0_f64, 0.25).unwrap();
    assert_eq!(sched.with_count(0).unwrap_err(), Error::NonPositive { parameter: "count", value: 0.0 });
    assert_eq!(
        sched.with_tag_resolution(0.5).unwrap_err(),
        Error::ResolutionTooCoarse { resolution: 0.5, interval: 0.25 }
    );
    assert_eq!(
        sched.with_tag_resolution(0.0).unwrap_err(),
        Error::NonPositive { parameter: "resolution", value: 0.0 }
    );

    let gyro = Gyro::ideal(sched);
    assert!(matches!(gyro.with_bias(nan), Err(Error::NonFinite { parameter: "bias", .. })));
    assert_eq!(
        gyro.with_angle_noise(-1e-6, 1).unwrap_err(),
        Error::Negative { parameter: "sigma", value: -1e-6 }
    );
    assert_eq!(
        gyro.with_angle_quantum(0.0).unwrap_err(),
        Error::NonPositive { parameter: "quantum", value: 0.0 }
    );
    let sensor = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1).unwrap());
    assert!(matches!(sensor.with_noise(f64::INFINITY, 1), Err(Error::NonFinite { parameter: "sigma", .. })));

    let v = Sinusoid::unit(0.0_f64).unwrap();
    let interp = Propagation::Interpolate;
    assert_eq!(residuals(&v, &gyro, &sensor, interp, Span::first(0)).err(), Some(Error::EmptySpan));
    assert_eq!(
        residuals(&v, &gyro, &sensor, interp, Span::Times { start: 2.0, end: 1.0 }).err(),
        Some(Error::InvertedSpan { start: 2.0, end: 1.0 })
    );
    assert!(matches!(
        residuals(&v, &gyro, &sensor, interp, Span::Times { start: nan, end: 1.0 }),
        Err(Error::NonFinite { parameter: "start", .. })
    ));
    let bounded = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1).unwrap().with_count(10).unwrap());
    assert_eq!(
        residuals(&v, &gyro, &bounded, interp, Span::Indices { first: 8, count: 3 }).err(),
        Some(Error::OutsideSchedule { index: 10, count: 10 })
    );
    assert_eq!(
        residuals(&v, &gyro, &bounded, interp, Span::Indices { first: -1, count: 3 }).err(),
        Some(Error::OutsideSchedule { index: -1, count: 10 })
    );
    // Extrapolation at t = 0 needs the gyro sample before t = 0, which a bounded gyro lacks.
    let short = Gyro::ideal(Schedule::new(0.0_f64, 0.25).unwrap().with_count(8).unwrap());
    assert_eq!(
        residuals(&v, &short, &sensor, Propagation::Extrapolate, Span::first(5)).err(),
        Some(Error::InsufficientGyroData { mode: Propagation::Extrapolate, time: 0.0 })
    );
    // Interpolation past the last sample (t = 1.75) has no sample after the measurement.
    assert!(matches!(
        residuals(&v, &short, &sensor, interp, Span::first(20)),
        Err(Error::InsufficientGyroData { mode: Propagation::Interpolate, .. })
    ));

    // Messages name the parameter and its value.
    let msg = Error::NonPositive { parameter: "interval", value: -0.5 }.to_string();
    assert!(msg.contains("interval") && msg.contains("-0.5"), "{msg}");
    let msg = Error::ResolutionTooCoarse { resolution: 0.5, interval: 0.25 }.to_string();
    assert!(msg.contains("0.5") && msg.contains("0.25"), "{msg}");
}
