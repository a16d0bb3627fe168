//! The higher-order propagation schemes (cubic interpolation, quadratic extrapolation; issue 17
//! part 2, `docs/theory.md` section 15): closed forms against an independent quadrature written
//! here, against the sympy closed forms typed from the docs, and against the time-domain engine;
//! the high- and low-cadence limits as property tests; the exact resonances against enumeration;
//! the budget per scheme; coverage errors; the estimation problem's refusal; the 3-axis reduction
//! to the 1-D result.

use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::analytic::{
    LawKind, MaxInterval, Method, PhaseLaw, Window, high_cadence_asymptote, incommensurate_std,
    incommensurate_variance, longest_interval, low_cadence_limit, predict, scheme_pseudonoise,
};
use pseudonoise::three_axis::{
    AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, SingleAxisOscillation,
};
use pseudonoise::{
    DisplacementSensor, Error, Gyro, Propagation, Schedule, Sinusoid, Span, Time, Vibration,
    propagate_stencil, residuals,
};
use std::f64::consts::{PI, TAU};

const NEW: [Propagation; 2] = [Propagation::CubicInterpolate, Propagation::QuadraticExtrapolate];

/// Lagrange weight `w_j(u)` of the nodes `0 … n−1`, written out here.
fn weight(n: usize, j: usize, u: f64) -> f64 {
    (0..n).filter(|&l| l != j).map(|l| (u - l as f64) / (j as f64 - l as f64)).product()
}

/// `p = sin(φ₀ + uΔ) − Σ_j w_j(u) sin(φ₀ + jΔ)` straight from the definition (eq. 2 with the
/// polynomial through the stencil), unit amplitude.
fn p_direct(mode: Propagation, phi0: f64, u: f64, c: f64) -> f64 {
    let n = mode.stencil_len();
    let d = TAU * c;
    let line: f64 = (0..n).map(|j| weight(n, j, u) * (phi0 + j as f64 * d).sin()).sum();
    (phi0 + u * d).sin() - line
}

/// The incommensurate variance as a plain sum: 16 equally spaced phases (exact for `p²`, a trig
/// polynomial of degree 2 in φ₀) times a 20 000-point midpoint rule in `u` over the scheme's
/// interval. Midpoint error ≈ `max|f''|/(24 M²)` with `f'' ≲ Δ² |f|`: below 3e-7 relative for
/// `c ≤ 7.5`.
fn quadrature_variance(mode: Propagation, c: f64) -> f64 {
    let a = mode.position_offset() as f64;
    let (m, k) = (20_000, 16);
    let mut sum = 0.0;
    for i in 0..m {
        let u = a + (i as f64 + 0.5) / m as f64;
        for q in 0..k {
            let phi = TAU * q as f64 / k as f64;
            let p = p_direct(mode, phi, u, c);
            sum += p * p;
        }
    }
    sum / (m * k) as f64
}

/// The closed forms derived with sympy in `docs/theory.md` section 15, typed from there.
fn docs_variance(mode: Propagation, c: f64) -> f64 {
    let d = TAU * c;
    let (s, co) = (d.sin(), d.cos());
    match mode {
        Propagation::CubicInterpolate => {
            839.0 / 945.0 + 257.0 * co / 1680.0 - 3.0 * (2.0 * d).cos() / 70.0
                + 31.0 * (3.0 * d).cos() / 15120.0
                - 2.0 * (d * d + 6.0) * (1.0 - co).powi(2) / (3.0 * d.powi(4))
        }
        Propagation::QuadraticExtrapolate => {
            let omc = 1.0 - co;
            39.0 / 10.0 - 58.0 * co / 15.0
                + 29.0 * (2.0 * d).cos() / 30.0
                + 2.0 * s * omc * (2.0 * co - 1.0) / d
                - 3.0 * omc * omc * (2.0 * co + 1.0) / (d * d)
                - 2.0 * s * omc * (2.0 * co - 1.0) / d.powi(3)
        }
        other => unreachable!("not a new scheme: {other:?}"),
    }
}

#[test]
fn closed_form_matches_independent_quadrature_and_the_docs_formula() {
    for mode in NEW {
        for c in [0.01, 0.05, 0.13, 0.3, 0.5328, 0.77, 1.25, 2.6, 7.45] {
            let s = incommensurate_std(c, mode).unwrap();
            let q = quadrature_variance(mode, c).sqrt();
            assert!((s / q - 1.0).abs() < 1e-6, "{mode:?} c={c}: {s} vs quadrature {q}");
            // The docs' form cancels at small c (terms O(1), result O(Δ^N)): compare it where it
            // keeps ten digits.
            if c >= 0.25 {
                let d = docs_variance(mode, c).sqrt();
                assert!((s / d - 1.0).abs() < 1e-10, "{mode:?} c={c}: {s} vs docs {d}");
            }
            let v = incommensurate_variance(c, mode).unwrap();
            assert!((v.sqrt() / s - 1.0).abs() < 1e-13);
        }
    }
}

/// Values quoted in `docs/theory.md` and `docs/beyond.md` (mpmath at 40 digits from the docs'
/// closed forms): the quadratic scheme's peak, the cubic one's integer value 1.
#[test]
fn quoted_values() {
    let q = Propagation::QuadraticExtrapolate;
    let peak = incommensurate_std(0.532_812_429_200_107_6_f64, q).unwrap();
    assert!((peak - 3.197_825_472_550_117).abs() < 1e-12, "{peak}");
    assert!(
        (incommensurate_std(0.05_f64, Propagation::CubicInterpolate).unwrap() - 1.150_879_093_519_4e-4).abs()
            < 1e-15
    );
    assert!((incommensurate_std(0.25_f64, q).unwrap() - 0.979_930_679_089_755).abs() < 1e-12);
    for c in [1.0_f64, 2.0, 17.0] {
        for mode in NEW {
            assert!((incommensurate_std(c, mode).unwrap() - 1.0).abs() < 1e-12, "{mode:?} {c}");
        }
    }
}

/// The time-domain engine over 2·10⁵ measurements (sensor every 0.0731√2 periods, incommensurate
/// with everything) against the closed form. The finite record's std differs from the long-run
/// value by the equidistribution error, ~1e-4 here (the linear schemes' doc examples show 1e-3
/// over half this record); tolerance 1e-3.
#[test]
fn closed_form_matches_simulation() {
    let v = Sinusoid::unit(0.3_f64).unwrap();
    let sensor = DisplacementSensor::exact(Schedule::new(0.017, 0.0731 * 2f64.sqrt()).unwrap());
    for mode in NEW {
        for c in [0.05, 0.3, 0.57, 1.3, 2.7] {
            let gyro = Gyro::ideal(Schedule::new(0.0, c).unwrap());
            let s = residuals(&v, &gyro, &sensor, mode, Span::Indices { first: 100, count: 200_000 })
                .unwrap()
                .summary()
                .statistics()
                .unwrap();
            let closed = incommensurate_std(c, mode).unwrap();
            assert!((s.std / closed - 1.0).abs() < 1e-3, "{mode:?} c={c}: sim {} vs {closed}", s.std);
            assert!(s.mean.abs() < 2e-3 * closed.max(1e-3), "{mode:?} c={c}: mean {}", s.mean);
        }
    }
}

/// Every residual of the engine against `scheme_pseudonoise` at the oldest stencil sample's phase
/// and the measurement's position (two routes: samples of the truth through `propagate_stencil`,
/// and the `h` form of the analytic layer), and against `p_direct`.
#[test]
fn engine_matches_scheme_pseudonoise_per_residual() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let sensor = DisplacementSensor::exact(Schedule::new(0.01, 0.0731).unwrap());
    for mode in NEW {
        for c in [0.07, 0.37, 2.3] {
            let gs = Schedule::new(0.0, c).unwrap();
            let gyro = Gyro::ideal(gs);
            for r in residuals(&v, &gyro, &sensor, mode, Span::first(3000)).unwrap() {
                let (first, _) = gs.stencil(mode, r.time);
                let phi0 = TAU * gs.time(first).value();
                let u = r.time.since(gs.time(first)) / c;
                let p = scheme_pseudonoise(mode, phi0, u, c).unwrap();
                // φ₀ = 2π·t up to t ≈ 220 s carries ~2e-13 rad of rounding, which |g| ≤ 6
                // (quadratic extrapolation) turns into ~1e-12 of p.
                assert!(
                    (p - r.pseudonoise).abs() < 1e-11,
                    "{mode:?} c={c} t={}: {p} vs {}",
                    r.time.value(),
                    r.pseudonoise
                );
                assert!((p_direct(mode, phi0, u, c) - p).abs() < 1e-11);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// High cadence: `std/(√k Δ^N) = 1 + rΔ² + O(Δ⁴)` with `r = −1424/16995` (cubic) and
    /// `−1899/16960` (quadratic) from the docs' series; the asymptote over-estimates, by at most
    /// 1.05·|r|Δ² for `c ≤ 0.05` (the next term is below 5% of it there).
    #[test]
    fn high_cadence_limit(c in 1e-7_f64..0.05, pick in 0usize..2) {
        let mode = NEW[pick];
        let r: f64 = if pick == 0 { -1424.0 / 16995.0 } else { -1899.0 / 16960.0 };
        let ratio = incommensurate_std(c, mode).unwrap() / high_cadence_asymptote(c, mode).unwrap();
        let d2 = (TAU * c).powi(2);
        prop_assert!(ratio <= 1.0 + 1e-12, "{mode:?} c={c}: {ratio}");
        prop_assert!(1.0 - ratio <= 1.05 * r.abs() * d2 + 1e-12, "{mode:?} c={c}: {ratio}");
    }

    /// Low cadence: at `c = n + f` the variance approaches `½(1 + Σ cos((j−l)Δ)∫w_j w_l)`, the
    /// difference being the cross term of the docs' closed form, bounded by
    /// `8(Δ² + 6)/(3Δ⁴)` (cubic: `2(1 − C)²/3 ≤ 8/3`) and `5.83/Δ + 12/Δ² + 5.83/Δ³`
    /// (quadratic: `|2S(1 − C)(2C − 1)| ≤ 3 + 2√2`, `3(1 − C)²(2C + 1) ≤ 12`).
    #[test]
    fn low_cadence_limit_property(n in 20u32..1_000_000, f in 0.0_f64..1.0, pick in 0usize..2) {
        let mode = NEW[pick];
        let c = n as f64 + f;
        let d = TAU * c;
        let var = incommensurate_variance(c, mode).unwrap();
        let low = low_cadence_limit(c, mode).unwrap().powi(2);
        let bound = if pick == 0 { 8.0 * (d * d + 6.0) / (3.0 * d.powi(4)) } else { 5.83 / d + 12.0 / (d * d) + 5.83 / d.powi(3) };
        prop_assert!((var - low).abs() <= bound + 1e-12, "{mode:?} c={c}: {var} vs {low}");
        // The limit itself: ½(1 + …) with the polynomial's phase-averaged square, at most its
        // value at integers (where it is 1).
        prop_assert!(low <= 1.0 + 1e-12 || pick == 1);
    }
}

/// The low-cadence limit at integers and half-integers from the docs (section 15):
/// cubic `839/945 + 257C/1680 − 3C₂/70 + 31C₃/15120`, quadratic `39/10 − 58C/15 + 29C₂/30`.
#[test]
fn low_cadence_limit_values() {
    let cub = |c: f64| {
        let d = TAU * c;
        (839.0 / 945.0 + 257.0 * d.cos() / 1680.0 - 3.0 * (2.0 * d).cos() / 70.0
            + 31.0 * (3.0 * d).cos() / 15120.0)
            .sqrt()
    };
    let quad = |c: f64| {
        let d = TAU * c;
        (3.9 - 58.0 * d.cos() / 15.0 + 29.0 * (2.0 * d).cos() / 30.0).sqrt()
    };
    for c in [3.0, 3.5, 10.25, 1e6 + 0.125] {
        let a = low_cadence_limit(c, Propagation::CubicInterpolate).unwrap();
        let b = low_cadence_limit(c, Propagation::QuadraticExtrapolate).unwrap();
        assert!((a - cub(c)).abs() < 1e-9 && (b - quad(c)).abs() < 1e-9, "{c}: {a} {b}");
    }
}

/// The exact rate resonances. `q = 1`: the computed rates vanish for every Lagrange scheme
/// (`Σw_j = 1`), so the law is the linear one: mean `−sin φ`, std `1/√2`. `q = 2`: the finite
/// sum over the two alternating phases gives `E[p²] = ½(1 + ∫G²) − Re J − ½ Re(e^{2iφ}(∫G² −
/// 2J))`; checked against the engine's enumeration (`predict` with both cadences rational:
/// `Method::Enumeration` over one joint period of 10⁴ measurements, whose `u` grid of 10⁴
/// points leaves ~1e-4 from the uniform average; tolerance 1e-3).
#[test]
fn exact_rate_resonances_against_enumeration() {
    let sensor = Schedule::new(0.0013, 0.0731).unwrap();
    for mode in NEW {
        for (p, q) in [(1u64, 1u64), (2, 1), (1, 2), (3, 2), (5, 2)] {
            let law = PhaseLaw::<f64>::rate(p, q, mode).unwrap();
            assert_eq!(law.kind(), if q == 1 { LawKind::RateInteger } else { LawKind::RateHalfInteger });
            let c = p as f64 / q as f64;
            for phase in [0.0, 0.7, 1.9] {
                // Gyro sample 0 at vibration phase `phase` (unit frequency).
                let g = Gyro::ideal(Schedule::new(phase / TAU, c).unwrap());
                let v = Sinusoid::unit(0.0_f64).unwrap();
                let pr = predict(&v, &g, Some(&sensor), mode, Window::Unbounded).unwrap();
                assert!(matches!(pr.method, Method::Enumeration { .. }), "{:?}", pr.method);
                let m = law.at(phase).unwrap();
                assert!(
                    (pr.mean - m.mean).abs() < 1e-3 && (pr.std - m.std).abs() < 1e-3,
                    "{mode:?} {p}/{q} φ={phase}: enumeration {} {} vs law {} {}",
                    pr.mean,
                    pr.std,
                    m.mean,
                    m.std
                );
                if q == 1 {
                    assert!((m.mean + phase.sin()).abs() < 1e-14 && (m.std - 0.5f64.sqrt()).abs() < 1e-14);
                }
            }
        }
    }
}

/// The half-integer law against the independent quadrature of `p²` at the two alternating
/// phases (written here: 20 000-point midpoint rule in `u`).
#[test]
fn half_integer_law_against_quadrature() {
    for mode in NEW {
        for p in [1u64, 3] {
            let c = p as f64 / 2.0;
            let law = PhaseLaw::<f64>::rate(p, 2, mode).unwrap();
            for phase in [0.0, 0.4, 1.3, 2.8] {
                let a = mode.position_offset() as f64;
                let m = 20_000;
                let (mut s1, mut s2) = (0.0, 0.0);
                for i in 0..m {
                    let u = a + (i as f64 + 0.5) / m as f64;
                    for shift in [0.0, PI] {
                        let x = p_direct(mode, phase + shift, u, c);
                        s1 += x;
                        s2 += x * x;
                    }
                }
                let n = (2 * m) as f64;
                let (mean, var) = (s1 / n, s2 / n - (s1 / n).powi(2));
                let l = law.at(phase).unwrap();
                assert!(
                    (l.mean - mean).abs() < 1e-9 && (l.std - var.sqrt()).abs() < 1e-6,
                    "{mode:?} {p} {phase}: {l:?} vs {mean} {}",
                    var.sqrt()
                );
                // And the docs' sympy forms: E[p²] = ½(1 + ∫G²) − Re J − ½ Re(e^{2iφ}(∫G² − 2J)).
                let d = p as f64 * PI;
                let (g2, jr, ji) = match mode {
                    Propagation::CubicInterpolate => {
                        (359.0 / 945.0, 8.0 / (3.0 * d * d) + 16.0 / d.powi(4), 0.0)
                    }
                    _ => (247.0 / 15.0, -12.0 / (d * d), 8.0 / d - 8.0 / d.powi(3)),
                };
                let (kr, ki) = (g2 - 2.0 * jr, -2.0 * ji);
                let m2 = 0.5 * (1.0 + g2) - jr - 0.5 * ((2.0 * phase).cos() * kr - (2.0 * phase).sin() * ki);
                assert!(
                    (l.std - m2.sqrt()).abs() < 1e-12,
                    "{mode:?} {p} {phase}: {} vs docs {}",
                    l.std,
                    m2.sqrt()
                );
            }
        }
    }
}

/// Sensor resonance (sensor cadence 1: every measurement at one phase) against enumeration: gyro
/// cadence 0.3719 (3719/10⁴: a joint period of 3719 measurements, u on a grid of 3719 points).
#[test]
fn sensor_resonance_against_enumeration() {
    for mode in NEW {
        let law = PhaseLaw::<f64>::sensor(0.3719, false, mode).unwrap();
        for phase in [0.3_f64, 1.4, -2.0] {
            let sensor = Schedule::new(phase / TAU, 1.0).unwrap();
            let g = Gyro::ideal(Schedule::new(0.0, 0.3719).unwrap());
            let v = Sinusoid::unit(0.0_f64).unwrap();
            let pr = predict(&v, &g, Some(&sensor), mode, Window::Unbounded).unwrap();
            assert!(matches!(pr.method, Method::Enumeration { .. }));
            let m = law.at(phase).unwrap();
            assert!(
                (pr.mean - m.mean).abs() < 1e-3 && (pr.std - m.std).abs() < 1e-3,
                "{mode:?} φ={phase}: {pr:?} vs {m:?}"
            );
        }
    }
}

/// `predict` at incommensurate cadences reports the closed form; with a declared gyro noise the
/// variance gains `σ_g² ∫Σw_j²` (733/945 cubic, 34/5 quadratic), checked against the engine
/// with a noisy gyro over 2·10⁵ measurements (noise's own sampling error ~0.2%; tolerance 1%).
#[test]
fn predict_per_scheme_and_gyro_noise() {
    let v = Sinusoid::new(1.0_f64, 1.0, 0.2).unwrap();
    let sensor = Schedule::new(0.0, 0.0731 * 2f64.sqrt()).unwrap();
    for (mode, weight) in
        [(Propagation::CubicInterpolate, 733.0 / 945.0), (Propagation::QuadraticExtrapolate, 34.0 / 5.0)]
    {
        let g = Gyro::ideal(Schedule::new(0.0, 0.37).unwrap());
        let pr = predict(&v, &g, Some(&sensor), mode, Window::Unbounded).unwrap();
        assert_eq!(pr.method, Method::Incommensurate);
        assert_eq!(pr.std, incommensurate_std(0.37, mode).unwrap());
        let sigma = 0.05;
        let noisy = Gyro::ideal(Schedule::new(0.0, 0.37).unwrap()).with_angle_noise(sigma, 7).unwrap();
        let pr = predict(&v, &noisy, Some(&sensor), mode, Window::Unbounded).unwrap();
        let expected = (incommensurate_std(0.37_f64, mode).unwrap().powi(2) + sigma * sigma * weight).sqrt();
        assert!((pr.std / expected - 1.0).abs() < 1e-12, "{mode:?}: {} vs {expected}", pr.std);
        let s = residuals(&v, &noisy, DisplacementSensor::exact(sensor), mode, Span::first(200_000))
            .unwrap()
            .summary();
        let sim = s.std().unwrap();
        assert!((sim / expected - 1.0).abs() < 1e-2, "{mode:?}: simulated {sim} vs {expected}");
    }
}

/// The longest gyro interval per scheme: round trip through the closed form, `Unlimited` above
/// each scheme's peak (1 cubic; 3.19783 quadratic), and the ordering the schemes' accuracy
/// implies at a tight budget (cubic ≫ linear interpolation; quadratic > linear extrapolation).
#[test]
fn longest_interval_per_scheme() {
    let tone = Sinusoid::new(10e-6_f64, 2.0, 0.0).unwrap();
    let limited = |budget: f64, mode| match longest_interval(&tone, budget, mode).unwrap() {
        MaxInterval::Limited(dt) => dt,
        MaxInterval::Unlimited => f64::INFINITY,
    };
    for budget in [1e-12, 1e-9, 1e-7, 3e-6, 9e-6] {
        for mode in NEW {
            let dt = limited(budget, mode);
            let s = 10e-6 * incommensurate_std(2.0 * dt, mode).unwrap();
            assert!((s / budget - 1.0).abs() < 1e-9, "{mode:?} {budget}: {s}");
        }
    }
    assert_eq!(
        longest_interval(&tone, 10e-6 * 1.0001, Propagation::CubicInterpolate).unwrap(),
        MaxInterval::Unlimited
    );
    assert_eq!(
        longest_interval(&tone, 10e-6 * 3.1979, Propagation::QuadraticExtrapolate).unwrap(),
        MaxInterval::Unlimited
    );
    assert!(matches!(
        longest_interval(&tone, 10e-6 * 3.1977, Propagation::QuadraticExtrapolate).unwrap(),
        MaxInterval::Limited(_)
    ));
    // At a budget of 1e-3 amplitudes the asymptotes √k Δ^N give the ratio
    // (1e-3/√(103/725760))^{1/4} / (1e-3/√(1/240))^{1/2} ≈ 4.3.
    let b = 1e-8;
    assert!(limited(b, Propagation::CubicInterpolate) > 4.0 * limited(b, Propagation::Interpolate));
    assert!(limited(b, Propagation::QuadraticExtrapolate) > limited(b, Propagation::Extrapolate));
}

/// A bounded gyro: cubic interpolation needs two samples on each side, quadratic extrapolation
/// three at or before; the errors are typed, and at a sample's own tag near the ends the cubic
/// stencil moves inside the schedule.
#[test]
fn coverage_errors_are_typed() {
    let v = Sinusoid::unit(0.3_f64).unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap().with_count(41).unwrap()); // t ∈ [0, 10]
    let at = |t0: f64| DisplacementSensor::exact(Schedule::new(t0, 0.1).unwrap());
    let cubic = Propagation::CubicInterpolate;
    let quad = Propagation::QuadraticExtrapolate;
    // (0, 0.25): no sample before the first.
    assert!(
        matches!(residuals(&v, &gyro, at(0.1), cubic, Span::first(5)), Err(Error::InsufficientGyroData { mode, .. }) if mode == cubic)
    );
    assert!(residuals(&v, &gyro, at(0.25), cubic, Span::first(5)).is_ok());
    // At t = 0 itself the stencil 0..3 holds the sample.
    assert!(residuals(&v, &gyro, at(0.0), cubic, Span::first(1)).is_ok());
    // The end: up to t = 9.75 interpolates, and t = 10 (the last tag) is exact.
    assert!(residuals(&v, &gyro, at(9.7), cubic, Span::first(1)).is_ok());
    assert!(matches!(
        residuals(&v, &gyro, at(9.8), cubic, Span::first(1)),
        Err(Error::InsufficientGyroData { .. })
    ));
    let last = residuals(&v, &gyro, at(10.0), cubic, Span::first(1)).unwrap().next().unwrap();
    assert!(last.pseudonoise.abs() < 1e-15);
    // Quadratic extrapolation: three samples at or before.
    assert!(matches!(
        residuals(&v, &gyro, at(0.45), quad, Span::first(1)),
        Err(Error::InsufficientGyroData { .. })
    ));
    assert!(residuals(&v, &gyro, at(0.5), quad, Span::first(1)).is_ok());
    // Unbounded schedule beyond i64 indices: out of reach, not a panic.
    let tiny = Gyro::ideal(Schedule::new(0.0, 1e-300).unwrap());
    for mode in NEW {
        assert!(matches!(
            residuals(&v, &tiny, at(1.0), mode, Span::first(1)),
            Err(Error::OutOfReach { .. } | Error::Unresolvable { .. })
        ));
    }
}

/// The estimation problem refuses the new schemes with a typed error.
#[test]
fn estimation_refuses_the_new_schemes() {
    use pseudonoise::estimation::{EstimationError, Problem};
    use pseudonoise::three_axis::{GyroSample3, StarObservation};
    let gyro: Vec<_> = (0..4)
        .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
        .collect();
    let star = Vector3::z_axis();
    let obs =
        [StarObservation { time: Time::new(1.5), tracker: 0, star: 0, measured: star, reference: star }];
    for mode in NEW {
        let r = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], mode);
        assert!(
            matches!(r, Err(EstimationError::Model(Error::UnsupportedPropagation { mode: m, .. })) if m == mode),
            "{mode:?}"
        );
    }
    assert!(Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate).is_ok());
}

/// The 3-axis propagation on a single-axis oscillation reduces to the 1-D model: the attitude
/// error angle `|θ − θ̂|` equals the 1-D pseudonoise, and the propagated rotation is the rotation
/// by the 1-D expected angle. Tolerance: rounding of the quaternion logarithms/exponentials of
/// rotations of ~0.05 rad (1e-16 each), times a few.
#[test]
fn three_axis_reduces_to_1d() {
    let base = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.2);
    let axis = Vector3::new(0.2, -0.4, 0.89).normalize();
    let tone = Sinusoid::new(0.05_f64, 0.8, 0.4).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, tone).unwrap();
    let sched = Schedule::new(0.013, 0.31).unwrap();
    let sensor = DisplacementSensor::exact(Schedule::new(1.0, 0.0417).unwrap());
    for mode in NEW {
        let mut est =
            GyroPropagated::exact(&motion, Gyro3::ideal(sched).with_reference(0.013).unwrap(), mode);
        let mut n = 0;
        for r in residuals(&tone, &Gyro::ideal(sched), &sensor, mode, Span::first(2000)).unwrap() {
            let q = est.attitude(r.time);
            let err = q.angle_to(&motion.attitude(r.time));
            assert!(
                (err - r.pseudonoise.abs()).abs() < 1e-14,
                "{mode:?} t={}: {err} vs {}",
                r.time.value(),
                r.pseudonoise
            );
            // And the 1-D expected angle is the polynomial through the gyro's samples of θ.
            let (first, k) = sched.stencil(mode, r.time);
            let samples: Vec<_> = (0..k as i64)
                .map(|i| {
                    let t = sched.time(first + i);
                    pseudonoise::GyroSample { index: first + i, time: t, angle: tone.displacement_at(t) }
                })
                .collect();
            assert!((propagate_stencil(&samples, r.time) - r.expected).abs() < 1e-15);
            n += 1;
        }
        assert_eq!(n, 2000);
    }
}

/// Extreme cadences and `f32`: finite, non-negative answers and typed errors, never a panic; the
/// `f32` evaluation agrees with `f64` to 1e-5 relative (its rounding after the antiderivatives'
/// cancellation of up to three digits).
#[test]
fn extreme_inputs_and_f32() {
    for mode in NEW {
        for c in [1e-300, 1e-100, 1e-30, 1e-3, 1e10, 1e300, f64::MAX / 8.0] {
            let s = incommensurate_std(c, mode).unwrap();
            assert!(s.is_finite() && s >= 0.0, "{mode:?} {c}: {s}");
            let l = low_cadence_limit(c, mode).unwrap();
            assert!(l.is_finite() && l > 0.0);
            let law = PhaseLaw::<f64>::sensor(c, false, mode).unwrap().at(0.3).unwrap();
            assert!(law.mean.is_finite() && law.std.is_finite() && law.std >= 0.0, "{mode:?} {c}: {law:?}");
            assert!(
                scheme_pseudonoise(mode, 0.3, mode.position_offset() as f64 + 0.4, c).unwrap().is_finite()
            );
        }
        assert!(high_cadence_asymptote(1e200, mode).is_err());
        assert!(incommensurate_std(0.0, mode).is_err() && incommensurate_std(f64::NAN, mode).is_err());
        assert!(scheme_pseudonoise(mode, 0.0, 5.0, 0.3).is_err());
        for c in [0.01_f32, 0.2, 0.3, 0.57, 1.3, 7.45] {
            let a = incommensurate_std(c, mode).unwrap() as f64;
            let b = incommensurate_std(c as f64, mode).unwrap();
            assert!((a / b - 1.0).abs() < 1e-5, "{mode:?} {c}: {a} vs {b}");
        }
    }
}

/// A declared gyro delay with the new schemes: `predict` (the delayed form of section 13 with
/// the scheme's `∫h`) against the engine with a delayed gyro over 2·10⁵ measurements
/// (tolerance 1e-3, as `closed_form_matches_simulation`).
#[test]
fn gyro_delay_against_simulation() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let sensor = Schedule::new(0.0, 0.0731 * 2f64.sqrt()).unwrap();
    for mode in NEW {
        for c in [0.13, 0.37] {
            let g = Gyro::ideal(Schedule::new(0.0, c).unwrap()).with_delay(0.021).unwrap();
            let pr = predict(&v, &g, Some(&sensor), mode, Window::Unbounded).unwrap();
            assert_eq!(pr.method, Method::Incommensurate);
            let s = residuals(
                &v,
                &g,
                DisplacementSensor::exact(sensor),
                mode,
                Span::Indices { first: 100, count: 200_000 },
            )
            .unwrap()
            .summary();
            let sim = s.std().unwrap();
            assert!((sim / pr.std - 1.0).abs() < 1e-3, "{mode:?} c={c}: sim {sim} vs {}", pr.std);
            // The delay matters here: the undelayed value differs by far more than the tolerance.
            assert!((incommensurate_std(c, mode).unwrap() / pr.std - 1.0).abs() > 1e-2);
        }
    }
}
