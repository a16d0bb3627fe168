//! `analytic::Batch` against the per-call `analytic::predict`, element by element and bit for bit,
//! over sweeps that cross every route of the prediction (series and closed form, exact integer and
//! half-integer resonances, near ones, the extremes of the float range), and against the
//! resonance laws of `docs/theory.md` §3.

use pseudonoise::analytic::{AnalyticError, Batch, BatchError, Method, Prediction, Verdict, Window, predict};
use pseudonoise::{Error, Propagation, Schedule, Sinusoid};

const MODES: [Propagation; 4] = Propagation::ALL;

/// Cadences that reach every branch: the small-cadence series (up to and across the switch at
/// 0.25), the closed form, exact resonances `p/1` and `p/2` (including ones only within 8 ulps),
/// near ones, cadences whose nearest `p` saturates `u64`, `c + c` overflowing, and the
/// subnormal end; then a pseudo-random sweep.
fn cadences() -> Vec<f64> {
    let mut c = vec![
        5e-324,
        1e-300,
        1e-6,
        0.003,
        0.1,
        0.25,
        0.250_000_000_000_000_06,
        0.37,
        0.5,
        0.5 + 1e-9,
        0.5 - 4e-3,
        0.573_05,
        1.0,
        1.0 + f64::EPSILON,
        1.0 - 1e-12,
        1.3,
        1.5,
        1.501,
        2.0,
        2.004,
        2.5,
        2.7,
        3.0,
        7.3,
        19.9,
        100.5,
        1000.6,
        1e6,
        9_007_199_254_740_993.0,
        1e20,
        1e300,
        f64::MAX,
    ];
    // A fixed linear congruential draw on [0.01, 10).
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..1500 {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        c.push(0.01 + 9.99 * (state >> 11) as f64 / (1u64 << 53) as f64);
    }
    // Every multiple of 1/4 up to 20: exact integer and half-integer resonances and q = 4 ones
    // (which do not matter: the closed form).
    c.extend((1..=80).map(|k| k as f64 * 0.25));
    c
}

fn same(a: &Prediction<f64>, b: &Prediction<f64>) -> bool {
    a.std.to_bits() == b.std.to_bits()
        && a.mean.to_bits() == b.mean.to_bits()
        && a.rate_resonance == b.rate_resonance
        && a.sensor_resonance == b.sensor_resonance
        && a.method == b.method
}

#[test]
fn batch_is_predict_bit_for_bit_without_a_sensor() {
    let tones = [
        Sinusoid::unit(0.0).unwrap(),
        Sinusoid::new(20e-6, 2.0, 0.3).unwrap(),
        Sinusoid::new(3.0, 0.37, -2.0).unwrap(),
    ];
    let cadences = cadences();
    let mut verdicts = [0usize; 3];
    for tone in &tones {
        // Intervals for the tone's frequency (the cadence `interval · f` of a few is rounded;
        // those beyond the float range are left out).
        let intervals: Vec<f64> =
            cadences.iter().map(|c| c / tone.frequency()).filter(|h| *h > 0.0 && h.is_finite()).collect();
        for mode in MODES {
            for start in [0.0, 0.1, 0.37, -0.2, 12.3] {
                let batch = Batch::new(tone, start, None, mode).unwrap();
                let mut seen = 0;
                batch
                    .predict_each(&intervals, |i, got| {
                        let gyro = Schedule::new(start, intervals[i]).unwrap();
                        let want = predict(tone, &gyro, None, mode, Window::Unbounded).unwrap();
                        assert!(
                            same(&got, &want),
                            "{mode:?} start {start} h {}: {got:?} vs {want:?}",
                            intervals[i]
                        );
                        verdicts[got.rate_resonance.unwrap().verdict() as usize] += 1;
                        assert_eq!(i, seen);
                        seen += 1;
                    })
                    .unwrap();
                assert_eq!(seen, intervals.len());
            }
        }
    }
    // The sweep does cross every verdict (None, Near, Exact in declaration order), many times.
    assert!(verdicts.iter().all(|&n| n > 100), "{verdicts:?}");
}

#[test]
fn single_predictions_and_slices_agree_with_the_callback() {
    let tone = Sinusoid::new(1e-5, 4.0, 1.0).unwrap();
    let intervals: Vec<f64> = cadences().iter().map(|c| c / 4.0).filter(|h| *h > 0.0).collect();
    for mode in MODES {
        let batch = Batch::new(&tone, 0.03, None, mode).unwrap();
        let n = intervals.len();
        let (mut std, mut mean, mut verdict) = (vec![-1.0; n], vec![-1.0; n], vec![Verdict::Near; n]);
        batch.predict_into(&intervals, &mut std, &mut mean, &mut verdict).unwrap();
        for (i, &h) in intervals.iter().enumerate() {
            let gyro = Schedule::new(0.03, h).unwrap();
            let want = predict(&tone, &gyro, None, mode, Window::Unbounded).unwrap();
            assert_eq!((std[i].to_bits(), mean[i].to_bits()), (want.std.to_bits(), want.mean.to_bits()));
            assert_eq!(verdict[i], want.rate_resonance.unwrap().verdict());
            assert!(same(&batch.predict(h).unwrap(), &want));
        }
    }
}

#[test]
fn resonances_follow_the_phase_laws() {
    // docs/theory.md §3 for a tone A sin(2πft + φ0) and gyro samples at t0 + k·h, phase
    // φ_g = 2πf·t0 + φ0: q = 1 gives mean −A sin φ_g, std A/√2 in every mode; q = 2 gives mean
    // 0 and E[p²]/A² = ½ + sin²φ_g (1/3 − 8/Δ²) interpolating, Δ = 2πc. Tolerance: a few
    // rounding errors of the phase 2πf·t0 + φ0 (≈ 1e-15 rad) and of the formulas, relative
    // to A.
    let (a, f, phi0, t0) = (2e-6, 5.0, 0.4, 0.013);
    let tone = Sinusoid::new(a, f, phi0).unwrap();
    let phase = 2.0 * std::f64::consts::PI * f * t0 + phi0;
    let ints: Vec<f64> = (1..=6).map(|k| k as f64 / f).collect();
    for mode in MODES {
        let batch = Batch::new(&tone, t0, None, mode).unwrap();
        batch
            .predict_each(&ints, |_, p| {
                assert_eq!(p.method, Method::RateResonance);
                assert!((p.mean + a * phase.sin()).abs() < 1e-14 * a, "{mode:?} {p:?}");
                assert!((p.std - a * 0.5f64.sqrt()).abs() < 1e-14 * a, "{mode:?} {p:?}");
            })
            .unwrap();
    }
    let halves: Vec<f64> = [0.5, 1.5, 2.5, 7.5].iter().map(|c| c / f).collect();
    let batch = Batch::new(&tone, t0, None, Propagation::Interpolate).unwrap();
    batch
        .predict_each(&halves, |i, p| {
            let d = 2.0 * std::f64::consts::PI * halves[i] * f;
            let var = 0.5 + phase.sin().powi(2) * (1.0 / 3.0 - 8.0 / (d * d));
            assert!(p.mean.abs() < 1e-14 * a, "{p:?}");
            assert!((p.std - a * var.sqrt()).abs() < 1e-14 * a, "{p:?}");
        })
        .unwrap();
}

#[test]
fn with_a_sensor_the_enumeration_is_used() {
    // Gyro at c = 1/2 starting at phase 0: both samples of each pair sit at zero crossings, the
    // propagated angle is 0 and p = sin φ_m over the sensor's phases. A sensor at c = 731/10000
    // visits 10⁴ equally spaced phases per joint period (731 vibration periods): population
    // std exactly 1/√2 and mean 0, up to the rounding of 10⁴ terms (≈ 1e-13 here).
    let tone = Sinusoid::unit(0.0).unwrap();
    let sensor = Schedule::new(0.0, 0.0731).unwrap();
    let batch = Batch::new(&tone, 0.0, Some(&sensor), Propagation::Interpolate).unwrap();
    let mut seen = 0;
    batch
        .predict_each(&[0.5, 1.5], |_, p| {
            assert_eq!(p.method, Method::Enumeration { count: if seen == 0 { 10_000 } else { 30_000 } });
            assert!((p.std - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12, "{p:?}");
            assert!(p.mean.abs() < 1e-12, "{p:?}");
            assert_eq!(p.sensor_resonance.unwrap().verdict(), Verdict::None);
            seen += 1;
        })
        .unwrap();
    assert_eq!(seen, 2);
}

#[test]
fn a_bad_interval_is_named_by_its_index() {
    let tone = Sinusoid::unit(0.0).unwrap();
    let sensor = Schedule::new(0.0, 0.3).unwrap();
    for sensor in [None, Some(&sensor)] {
        let batch = Batch::new(&tone, 0.0, sensor, Propagation::Extrapolate).unwrap();
        for (bad, err) in [
            (0.0, Error::NonPositive { parameter: "interval", value: 0.0 }),
            (-2.0, Error::NonPositive { parameter: "interval", value: -2.0 }),
            (f64::INFINITY, Error::NonFinite { parameter: "interval", value: f64::INFINITY }),
        ] {
            let mut calls = 0;
            let got = batch.predict_each(&[0.3, 0.4, 0.6, bad, 0.7], |_, _| calls += 1);
            assert_eq!(got, Err(BatchError::Element { index: 3, source: AnalyticError::Model(err) }));
            assert_eq!(calls, 3, "the elements before the bad one are delivered, none after");
        }
        let got = batch.predict_each(&[f64::NAN], |_, _| ());
        assert!(matches!(
            got,
            Err(BatchError::Element {
                index: 0,
                source: AnalyticError::Model(Error::NonFinite { parameter: "interval", .. })
            })
        ));
    }
    assert!(Batch::new(&tone, f64::INFINITY, None, Propagation::Interpolate).is_err());
}

#[test]
fn mismatched_slices_are_refused_untouched() {
    let batch = Batch::new(&Sinusoid::unit(0.0).unwrap(), 0.0, None, Propagation::Interpolate).unwrap();
    let (mut std, mut mean, mut verdict) = ([7.0; 3], [7.0; 2], [Verdict::Exact; 3]);
    let got = batch.predict_into(&[0.3, 0.4, 0.6], &mut std, &mut mean, &mut verdict);
    assert_eq!(got, Err(BatchError::Length { column: "mean", len: 2, expected: 3 }));
    assert_eq!((std, mean, verdict), ([7.0; 3], [7.0; 2], [Verdict::Exact; 3]));
    // An empty batch writes nothing and succeeds.
    batch.predict_into(&[], &mut [], &mut [], &mut []).unwrap();
}

#[test]
fn f32_batches_match_f32_predictions() {
    let tone = Sinusoid::new(1.0_f32, 1.0, 0.0).unwrap();
    let intervals: Vec<f32> =
        cadences().iter().map(|&c| c as f32).filter(|c| *c > 0.0 && c.is_finite()).collect();
    for mode in MODES {
        let batch = Batch::new(&tone, 0.2, None, mode).unwrap();
        batch
            .predict_each(&intervals, |i, got| {
                let gyro = Schedule::new(0.2_f32, intervals[i]).unwrap();
                let want = predict(&tone, &gyro, None, mode, Window::Unbounded).unwrap();
                assert_eq!(
                    (got.std.to_bits(), got.mean.to_bits()),
                    (want.std.to_bits(), want.mean.to_bits())
                );
                assert_eq!((got.rate_resonance, got.method), (want.rate_resonance, want.method));
            })
            .unwrap();
    }
}
