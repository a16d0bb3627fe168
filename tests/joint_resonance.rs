//! Joint resonances of vibration, gyro and sensor, and the finite-span closed form (issue 17;
//! docs/theory.md, "Joint resonances and finite spans").
//!
//! `analytic::predict_count` is checked against the time-domain engine (`residuals` over
//! `Span::first(N)`, the same computation `simulate` prints), which shares none of its code: the
//! engine evaluates every measurement from the gyro samples, the closed form never evaluates a
//! measurement (Fourier series in the gyro position summed over the span by Dirichlet kernels,
//! or position-by-position geometric series at a gyro–sensor lock).
//!
//! Tolerances, from the derivation: interpolation's kernel `h` is continuous across gyro
//! samples and its Fourier coefficients fall fast, so the truncated series agrees to rounding
//! (measured ≤ 1e-11; asserted 1e-8). Extrapolation's kernel jumps at every gyro sample; its
//! coefficients fall as `1/K` and the truncation at `K = FOURIER_TERMS` misplaces the
//! measurements within about `1/K` of a sample (Gibbs), measured ≤ 1.1e-4 relative on the std;
//! asserted 5e-4. The lock sums are exact (asserted 1e-10).

use pseudonoise::analytic::{
    AnalyticError, CountMethod, Relation, Verdict, incommensurate_std, joint_resonance, predict_count,
};
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, residuals};
use std::f64::consts::PI;

const I: Propagation = Propagation::Interpolate;
const E: Propagation = Propagation::Extrapolate;

/// Figure 9's set 1 in vibration periods: a 2 s tracker against the paper's π/3 Hz vibration
/// (s = 2 s / (3/π s) = 2π/3) and the set-1 rate cadence 10^-0.9.
fn figure9() -> (f64, f64) {
    (10f64.powf(-0.9), 2.0 * PI / 3.0)
}

/// (closed form, engine) for a unit tone, schedules starting at `g0`, `s0` (periods).
fn both(
    c: f64,
    s: f64,
    g0: f64,
    s0: f64,
    mode: Propagation,
    n: u64,
) -> (pseudonoise::analytic::CountPrediction<f64>, pseudonoise::Summary<f64>) {
    let v = Sinusoid::unit(0.0).unwrap();
    let gyro = Gyro::ideal(Schedule::new(g0, c).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(s0, s).unwrap());
    let p = predict_count(&v, &gyro, &sensor, mode, n).unwrap();
    let sim = residuals(&v, &gyro, &sensor, mode, Span::first(n)).unwrap().summary();
    (p, sim)
}

/// The closed form alone (for spans too long to simulate in a test).
fn both_closed(
    c: f64,
    s: f64,
    mode: Propagation,
    n: u64,
) -> (pseudonoise::analytic::CountPrediction<f64>, ()) {
    let v = Sinusoid::unit(0.0).unwrap();
    let gyro = Schedule::new(0.0, c).unwrap();
    let sensor = Schedule::new(0.0, s).unwrap();
    (predict_count(&v, &gyro, &sensor, mode, n).unwrap(), ())
}

fn tolerance(mode: Propagation, method: CountMethod) -> f64 {
    match (mode, method) {
        (_, CountMethod::Lock { .. }) => 1e-10,
        (Propagation::Interpolate, _) => 1e-8,
        _ => 5e-4,
    }
}

#[test]
fn finite_span_matches_the_engine_near_and_away_from_joint_resonances() {
    let (c9, s9) = figure9();
    // (c, s, gyro start, sensor start, N, what it is)
    let cases: &[(f64, f64, f64, f64, u64, &str)] = &[
        (c9, s9, 0.0, 0.0, 5400, "Figure 9 set 1: 11 tracker intervals ≈ 183 gyro intervals"),
        (c9, s9, 0.0, 0.0, 800, "the same, a sixth of the beat"),
        (0.3 * 2f64.sqrt(), 0.1 * 3f64.sqrt(), 0.1, 0.37, 3000, "away from every relation"),
        (0.5, 0.1 * 3f64.sqrt(), 0.1, 0.0, 3000, "2f = f_g exactly (rate resonance)"),
        (0.5 + 1e-4, 0.1 * 3f64.sqrt(), 0.1, 0.0, 3000, "2f ≈ f_g, beat 5000 gyro samples"),
        (0.3 * 2f64.sqrt(), 1.0 + 2e-4, 0.05, 0.3, 2000, "f ≈ f_s (sensor resonance)"),
        (0.3 * 2f64.sqrt(), 0.3 * 2f64.sqrt() * (3.0 + 1e-4), 0.0, 0.21, 1500, "3 f_s ≈ f_g"),
        (0.37 * 2f64.sqrt(), 0.61, 0.02, 0.0, 2500, "2f + f_g ≈ m f_s?"),
        (2.7, 1.0 + 1e-3, 0.05, 0.2, 2000, "rational ratio 2700: position sums"),
        (1.3, 0.7, 0.05, 0.0, 500, "13 positions"),
    ];
    for &(c, s, g0, s0, n, what) in cases {
        for mode in [I, E] {
            let (p, sim) = both(c, s, g0, s0, mode, n);
            let (std, mean) = (sim.std().unwrap(), sim.mean().unwrap());
            let tol = tolerance(mode, p.method);
            assert_eq!(p.count, sim.count());
            assert!((p.std / std - 1.0).abs() < tol, "{what} {mode:?}: {} vs {std} ({:?})", p.std, p.method);
            assert!((p.mean - mean).abs() < tol * std, "{what} {mode:?}: mean {} vs {mean}", p.mean);
            let rms = sim.rms().unwrap();
            assert!((p.rms / rms - 1.0).abs() < tol, "{what} {mode:?}: rms {} vs {rms}", p.rms);
        }
    }
}

#[test]
fn figure9_set1_reads_below_the_incommensurate_std_and_fades_with_span() {
    let (c, s) = figure9();
    let inc = incommensurate_std(c, E).unwrap();
    // 3 hours of a 2 s tracker.
    let (p, sim) = both(c, s, 0.0, 0.0, E, 5400);
    let below = 1.0 - sim.std().unwrap() / inc;
    // The independent simulation: 4.6% below.
    assert!((below - 0.046).abs() < 0.001, "engine: {below}");
    assert!((1.0 - p.std / inc - below).abs() < 2e-4, "closed form {} vs engine", p.std);

    // The classifier names the relation 11·f_g ≈ 183·f_s and its beat: 1/|11/c − 183/s|
    // vibration periods, computed here from the cadences directly.
    let j = p.joint;
    assert_eq!(j.relation(), Some(Relation { vibration: 0, gyro: 11, sensor: 183 }));
    assert_eq!(j.verdict(), Verdict::Near);
    let beat = 1.0 / (11.0 / c - 183.0 / s).abs();
    assert!((j.beat_cycles().unwrap() / beat - 1.0).abs() < 1e-6, "{:?} vs {beat}", j.beat_cycles());
    // Its single term predicts the deficit (docs/theory.md: −4.53% against −4.56%)...
    assert!((j.shift() + below).abs() < 0.002, "leading term {} vs {below}", j.shift());
    // ...within its envelope over the span.
    assert!(j.effect() >= below && j.effect() <= j.amplitude());

    // The difference fades as the span grows past the beat (about 11 400 measurements): 4.6% at
    // 3 h, then 0.4%, 0.3%, 0.1% (closed form; at these spans the engine agrees to 10⁻⁴, see
    // above). What remains after the beat is the sum of many smaller terms.
    let mut last = below;
    for n in [21_600u64, 86_400, 200_000] {
        let (p, _) = both_closed(c, s, E, n);
        let dev = (1.0 - p.std / inc).abs();
        assert!(dev < last, "N = {n}: {dev} after {last}");
        assert!(p.joint.effect() < 0.06 * p.joint.amplitude(), "N = {n}: kernel of several beats");
        last = dev;
    }
    assert!(last < 0.002);

    // Interpolating, the same clocks hardly matter: the term is a 1/K² coefficient.
    let (p, _) = both(c, s, 0.0, 0.0, I, 5400);
    assert!((p.std / incommensurate_std(c, I).unwrap() - 1.0).abs() < 1e-3);
}

#[test]
fn classifier_verdicts_and_relations() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let classify = |c: f64, s: f64, mode, n: Option<u64>| {
        let gyro = Schedule::new(0.1, c).unwrap();
        let sensor = Schedule::new(0.0, s).unwrap();
        joint_resonance(&v, &gyro, &sensor, mode, n).unwrap()
    };
    // Away from every relation (the same pair as above): none, for any span.
    for n in [None, Some(100), Some(100_000)] {
        let j = classify(0.3 * 2f64.sqrt(), 0.1 * 3f64.sqrt(), I, n);
        assert_eq!(j.verdict(), Verdict::None, "{n:?}");
        assert_eq!((j.relation(), j.beat_cycles()), (None, None));
    }
    // The rate resonance c = 1/2 is the relation 2f − f_g = 0, exact; the beat is only bounded
    // by the rounding of the cadences.
    let j = classify(0.5, 0.1 * 3f64.sqrt(), I, None);
    assert_eq!(
        (j.verdict(), j.relation()),
        (Verdict::Exact, Some(Relation { vibration: 2, gyro: -1, sensor: 0 }))
    );
    assert!(j.beat_cycles().unwrap() > 1e13);
    // Detuned by 10⁻⁴: near, beat 1/|2 − 1/c| vibration periods; over 10 measurements (drift
    // below 1% of a beat) exact.
    let c = 0.5 + 1e-4;
    let j = classify(c, 0.1 * 3f64.sqrt(), I, Some(3000));
    assert_eq!(j.verdict(), Verdict::Near);
    assert!((j.beat_cycles().unwrap() - 1.0 / (2.0 - 1.0 / c).abs()).abs() < 1e-6 * j.beat_cycles().unwrap());
    assert_eq!(classify(c, 0.1 * 3f64.sqrt(), I, Some(10)).verdict(), Verdict::Exact);
    // A sensor resonance s ≈ 1: f ≈ f_s, a mean term (j = 1).
    let j = classify(0.3 * 2f64.sqrt(), 1.0 + 2e-4, I, None);
    assert_eq!(j.relation().map(|r| (r.vibration, r.gyro, r.sensor)), Some((1, 0, 1)));
    // Over an unbounded record a near relation has no effect; over a span shorter than the beat
    // it has nearly all of its amplitude.
    assert_eq!(j.effect(), 0.0);
    let short = classify(0.3 * 2f64.sqrt(), 1.0 + 2e-4, I, Some(200));
    assert!(short.effect() > 0.9 * short.amplitude());
}

#[test]
fn the_leading_term_tracks_the_engine_along_a_beat() {
    // c = 0.5 + 10⁻⁴, windows of growing length: the engine's deviation from the incommensurate
    // std is followed by the single relation's shift to a few per cent of the incommensurate std
    // (the term is the whole finite-span effect up to second order in its size).
    let c = 0.5 + 1e-4;
    let inc = incommensurate_std(c, I).unwrap();
    for n in [500u64, 1500, 3000, 6000] {
        let (p, sim) = both(c, 0.1 * 3f64.sqrt(), 0.1, 0.0, I, n);
        let dev = sim.std().unwrap() / inc - 1.0;
        let shift = p.joint.shift();
        assert!(shift.abs() <= p.joint.effect() + 1e-12);
        assert!((dev - shift).abs() < 0.05 + 0.5 * shift.abs(), "N = {n}: engine {dev}, term {shift}");
        assert!(dev.signum() == shift.signum() || dev.abs() < 0.01, "N = {n}: engine {dev}, term {shift}");
    }
}

#[test]
fn declared_errors_and_refusals() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let (c, s) = (0.37 * 2f64.sqrt(), 0.61);
    // Delays and a bias: against the engine with the same sensors.
    let gyro = Gyro::ideal(Schedule::new(0.02, c).unwrap()).with_delay(0.013).unwrap();
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, s).unwrap()).with_bias(0.2).unwrap();
    for mode in [I, E] {
        let p = predict_count(&v, &gyro, &sensor, mode, 1234).unwrap();
        let sim = residuals(&v, &gyro, &sensor, mode, Span::first(1234)).unwrap().summary();
        let tol = tolerance(mode, p.method);
        assert!((p.std / sim.std().unwrap() - 1.0).abs() < tol, "{mode:?}");
        assert!((p.mean - sim.mean().unwrap()).abs() < tol * sim.std().unwrap(), "{mode:?}");
    }
    // One measurement: std 0 (as the engine's summary), mean the pseudonoise itself.
    let p = predict_count(&v, &gyro, &sensor, I, 1).unwrap();
    let sim = residuals(&v, &gyro, &sensor, I, Span::first(1)).unwrap().summary();
    assert_eq!(p.std, 0.0);
    // (A single point of the series: its pointwise convergence, measured 3e-10.)
    assert!((p.mean - sim.mean().unwrap()).abs() < 1e-8);
    // Refusals: no measurements, a quantum, a rate bias.
    assert!(matches!(predict_count(&v, &gyro, &sensor, I, 0), Err(AnalyticError::Model(_))));
    let quantized = DisplacementSensor::exact(Schedule::new(0.0, s).unwrap()).with_quantum(1e-3).unwrap();
    assert!(matches!(
        predict_count(&v, &gyro, &quantized, I, 10),
        Err(AnalyticError::NeedsSensorSimulation { .. })
    ));
    let drifting = Gyro::ideal(Schedule::new(0.0, c).unwrap()).with_bias(1e-3).unwrap();
    assert!(matches!(
        predict_count(&v, &drifting, &sensor, I, 10),
        Err(AnalyticError::NeedsSensorSimulation { .. })
    ));
}

#[test]
fn small_cadences_down_to_the_precision_limit() {
    // Fourier mode at an incommensurate std just above FINITE_SPAN_MIN_STD (c = 3·10⁻³·√2:
    // interpolation 2.3e-5, extrapolation 1.3e-4): rounding of the order-1 terms stays below
    // 10⁻⁴ of the variance (docs: 10⁻¹⁶·√(2K)/var).
    for mode in [I, E] {
        let (p, sim) = both(3e-3 * 2f64.sqrt(), 0.0173 * 3f64.sqrt(), 0.0, 0.001, mode, 2000);
        assert!(matches!(p.method, CountMethod::Fourier { .. }));
        assert!((p.std / sim.std().unwrap() - 1.0).abs() < 1e-4 + tolerance(mode, p.method), "{mode:?}");
    }
    // Below it: refused, unless the measurements sit at few positions (exact sums).
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let gyro = Schedule::new(0.0, 1e-3 * 2f64.sqrt()).unwrap();
    let sensor = Schedule::new(0.0, 0.0173).unwrap();
    assert!(matches!(
        predict_count(&v, &gyro, &sensor, I, 10),
        Err(AnalyticError::BelowFiniteSpanPrecision { .. })
    ));
    let (p, sim) = both(1e-3, 0.0173, 0.0, 0.0, I, 2000); // s/c = 173/10
    assert_eq!(p.method, CountMethod::Lock { positions: 10 });
    assert!((p.std / sim.std().unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn extreme_inputs_give_finite_answers_or_typed_errors() {
    let v = Sinusoid::unit(0.0_f64).unwrap();
    let cases: &[(f64, f64, f64, f64, u64)] = &[
        (0.37, 0.61, 0.0, 0.0, u64::MAX),
        (1e11 + 0.3, 0.61, 0.0, 0.0, 100),
        (0.37, 1e13, 0.0, 0.0, 100),
        (0.37, 1e-9, 0.0, 0.0, 1000),
        (0.37, 0.61, 1e12, -1e12, 1000),
        (3.3, 3.3, 0.0, 0.0, 10),
    ];
    for &(c, s, g0, s0, n) in cases {
        for mode in [I, E] {
            let gyro = Schedule::new(g0, c).unwrap();
            let sensor = Schedule::new(s0, s).unwrap();
            match predict_count(&v, &gyro, &sensor, mode, n) {
                Ok(p) => {
                    assert!(
                        p.mean.is_finite() && p.std.is_finite() && p.rms.is_finite(),
                        "{c} {s} {n}: {p:?}"
                    );
                    assert!(p.std <= 4.0 && p.rms <= 4.0, "{c} {s} {n}: |p| ≤ 1 + 3 for these modes");
                }
                Err(e) => assert!(
                    matches!(e, AnalyticError::Model(_) | AnalyticError::BelowFiniteSpanPrecision { .. }),
                    "{e:?}"
                ),
            }
            if let Ok(j) = joint_resonance(&v, &gyro, &sensor, mode, Some(n)) {
                assert!(j.amplitude().is_finite() && j.effect().is_finite());
            }
        }
    }
}
