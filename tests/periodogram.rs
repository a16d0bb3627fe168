//! `pseudonoise::periodogram` (issue 16, item 5) on simulated data with known tones: frequency
//! and amplitude against the Cramér–Rao bounds of a sinusoid in white noise, and the aliasing
//! verdicts on uniform and uneven sampling.
//!
//! Reference bounds (docs/evaluate.md, "The tone estimate"): for `n` samples over `T` seconds of
//! `A sin(2πft + φ)` plus white noise of std `σ`, an efficient estimator has
//! `σ_f = √6 σ / (π A T √n)` and `σ_A = σ √(2/n)`. The tests allow 5 of these (a false failure
//! below 1e-6 per check for a Gaussian error), over several noise draws.

use pseudonoise::periodogram::{Aliasing, PeriodogramError, dominant_tone, fit};
use std::f64::consts::TAU;

/// SplitMix64: a small, fixed, independent generator (not the crate's).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    fn uniform(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

/// `n` times at `k + jitter·U(−½, ½)` seconds.
fn jittered(n: usize, jitter: f64, rng: &mut Rng) -> Vec<f64> {
    (0..n).map(|k| k as f64 + jitter * (rng.uniform() - 0.5)).collect()
}

fn tone(t: &[f64], a: f64, f: f64, phase: f64) -> Vec<f64> {
    t.iter().map(|t| a * (TAU * f * t + phase).sin()).collect()
}

#[test]
fn a_noisy_tone_on_uneven_samples_is_found_within_the_cramer_rao_bounds() {
    let (n, a, f, phase, sigma) = (2000, 1.0, 0.0831, 0.7, 0.2);
    for seed in 0..5 {
        let mut rng = Rng(seed);
        let t = jittered(n, 0.8, &mut rng);
        let y: Vec<f64> = tone(&t, a, f, phase).iter().map(|v| v + 3.0 + sigma * rng.normal()).collect();
        let d = dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0).expect("a tone");
        let span = t[n - 1] - t[0];
        let sigma_f = 6f64.sqrt() * sigma / (std::f64::consts::PI * a * span * (n as f64).sqrt());
        let sigma_a = sigma * (2.0 / n as f64).sqrt();
        let c = d.best.channels[0];
        assert!(
            (d.best.frequency - f).abs() < 5.0 * sigma_f,
            "seed {seed}: {} vs {f} (σ_f {sigma_f:e})",
            d.best.frequency
        );
        assert!((c.amplitude - a).abs() < 5.0 * sigma_a, "seed {seed}: {} (σ_A {sigma_a})", c.amplitude);
        // The offset: the mean of n noisy samples, σ/√n.
        assert!((c.offset - 3.0).abs() < 5.0 * sigma / (n as f64).sqrt(), "{}", c.offset);
        // The phase at t = 0: a frequency error δf moves it by about 2π δf · T/2 on top of its
        // own spread σ/(A√(n/2)) — a loose 0.05 rad covers both.
        assert!((c.phase - phase).abs() < 0.05, "{}", c.phase);
        assert_eq!(d.aliasing, Aliasing::None, "seed {seed}: {:?}", d.rivals);
    }
}

#[test]
fn uniform_samples_cannot_tell_a_tone_from_its_aliases() {
    // One sample per second: 0.21 Hz, 0.79 Hz (1 − 0.21) and 1.21 Hz fit the samples identically.
    let t: Vec<f64> = (0..500).map(f64::from).collect();
    let y = tone(&t, 2.0, 0.21, 0.3);
    let inside = dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0).expect("tone");
    assert!((inside.best.frequency - 0.21).abs() < 1e-9);
    assert_eq!(inside.aliasing, Aliasing::None);
    let wide = dominant_tone(&t, [y.as_slice()], 0.0, 1.5, 5.0).expect("tone");
    assert_eq!(wide.aliasing, Aliasing::Ambiguous);
    let mut all: Vec<f64> = wide.rivals.iter().map(|r| r.frequency).collect();
    all.push(wide.best.frequency);
    for alias in [0.21, 0.79, 1.21] {
        assert!(all.iter().any(|f| (f - alias).abs() < 1e-6), "{alias} not among {all:?}");
    }
    // Every alias explains all the variance, and with the amplitude of the tone.
    for r in &wide.rivals {
        assert!(r.power > 0.999_999 && (r.channels[0].amplitude - 2.0).abs() < 1e-6, "{r:?}");
    }
    assert!((wide.sampling_rate - 1.0).abs() < 1e-15 && (wide.nyquist() - 0.5).abs() < 1e-15);
}

#[test]
fn uneven_samples_place_a_tone_above_the_nyquist_frequency() {
    // 0.71 Hz with a mean rate of 1 Hz: uniform samples would show it at 0.29 Hz. Jitter
    // uniform on ±0.4 s turns the alias's sample phases by 2π·δ, whose mean e^{2πiδ} is
    // sin(0.8π)/(0.8π) = 0.23: the alias keeps about 0.23² ≈ 0.05 of the tone's power.
    let mut rng = Rng(42);
    let t = jittered(1500, 0.8, &mut rng);
    let y: Vec<f64> = tone(&t, 1.0, 0.71, -1.0).iter().map(|v| v + 0.05 * rng.normal()).collect();
    let d = dominant_tone(&t, [y.as_slice()], 0.0, 1.2, 5.0).expect("tone");
    assert!((d.best.frequency - 0.71).abs() < 1e-5, "{}", d.best.frequency);
    assert_eq!(d.aliasing, Aliasing::AboveNyquist, "{:?}", d.rivals);
    let alias = fit(&t, [y.as_slice()], 0.29).expect("fit");
    assert!(alias.power < 0.5 * d.best.power, "{alias:?}");
}

#[test]
fn two_tones_of_comparable_power_are_ambiguous_and_a_weak_second_is_not() {
    let mut rng = Rng(7);
    let t = jittered(1200, 0.5, &mut rng);
    let strong = tone(&t, 1.0, 0.1, 0.0);
    for (second, verdict) in [(0.9, Aliasing::Ambiguous), (0.5, Aliasing::None)] {
        let y: Vec<f64> = strong.iter().zip(tone(&t, second, 0.3, 1.0)).map(|(a, b)| a + b).collect();
        let d = dominant_tone(&t, [y.as_slice()], 0.0, 0.5, 5.0).expect("tone");
        assert!((d.best.frequency - 0.1).abs() < 1e-4, "{}", d.best.frequency);
        // Powers ≈ 1 : second² of the variance: 0.81 ≥ COMPARABLE = 0.5, 0.25 below it.
        assert_eq!(d.aliasing, verdict, "{second}: {:?}", d.rivals);
        if verdict == Aliasing::Ambiguous {
            assert!((d.rivals[0].frequency - 0.3).abs() < 1e-4);
        }
    }
}

#[test]
fn channels_of_one_tone_pool_into_one_peak_with_the_axis_in_their_amplitudes() {
    // A rotation rate about the axis (0.6, −0.8, 0): two channels of one tone, a third of noise.
    let mut rng = Rng(3);
    let t = jittered(800, 0.6, &mut rng);
    let base = tone(&t, 5.0, 0.17, 0.2);
    let x: Vec<f64> = base.iter().map(|v| 0.6 * v).collect();
    let y: Vec<f64> = base.iter().map(|v| -0.8 * v).collect();
    let z: Vec<f64> = t.iter().map(|_| 1e-3 * rng.normal()).collect();
    let d = dominant_tone(&t, [x.as_slice(), y.as_slice(), z.as_slice()], 0.0, 0.5, 5.0).expect("tone");
    let [cx, cy, cz] = d.best.channels;
    assert!((d.best.frequency - 0.17).abs() < 1e-9);
    assert!((cx.amplitude - 3.0).abs() < 1e-6 && (cy.amplitude - 4.0).abs() < 1e-6, "{cx:?} {cy:?}");
    assert!(cz.amplitude < 1e-3);
    // Opposite signs, opposite phases.
    assert!(((cx.phase - cy.phase).abs() - std::f64::consts::PI).abs() < 1e-9);
    // Pooled: the noise channel's variance is 1e-6 of 12.5.
    assert!(d.best.power > 1.0 - 1e-6);
}

#[test]
fn single_precision_finds_the_tone_too() {
    let t: Vec<f32> = (0..400).map(|k| k as f32 * 0.5 + 0.1 * ((k * 7919 % 13) as f32 / 13.0)).collect();
    let y: Vec<f32> = t.iter().map(|t| (core::f32::consts::TAU * 0.123 * t).sin()).collect();
    let d = dominant_tone(&t, [y.as_slice()], 0.0, 1.0, 5.0).expect("tone");
    // f32 time tags carry 1e-5 s of rounding at 200 s: phase errors ~1e-5 rad, a peak shift far
    // below 1e-5 Hz.
    assert!((d.best.frequency - 0.123).abs() < 1e-5, "{}", d.best.frequency);
    assert!((d.best.channels[0].amplitude - 1.0).abs() < 1e-3);
}

#[test]
fn bad_input_is_refused_with_a_typed_error() {
    let t = [0.0, 1.0, 2.0, 3.0, 4.0];
    let y = [0.0, 1.0, 0.0, -1.0, 0.0];
    assert_eq!(fit(&t[..3], [&y[..3]], 0.2), Err(PeriodogramError::TooFewSamples { count: 3 }));
    assert_eq!(
        fit(&t, [&y[..4]], 0.2),
        Err(PeriodogramError::LengthMismatch { channel: 0, values: 4, times: 5 })
    );
    let nan = [0.0, 1.0, f64::NAN, -1.0, 0.0];
    assert_eq!(fit(&t, [&nan[..]], 0.2), Err(PeriodogramError::NonFinite { index: 2 }));
    let back = [0.0, 1.0, 3.0, 2.0, 4.0];
    assert_eq!(fit(&back, [&y[..]], 0.2), Err(PeriodogramError::NotIncreasing { index: 3 }));
    assert_eq!(fit(&t, [&[1.0; 5][..]], 0.2), Err(PeriodogramError::Constant));
    assert!(matches!(fit(&t, [&y[..]], -0.1), Err(PeriodogramError::BadFrequency { .. })));
    // At 1 Hz every integer-second sample sits at one phase: no sinusoid is determined.
    assert!(matches!(fit(&t, [&y[..]], 1.0), Err(PeriodogramError::BadFrequency { .. })));
    assert!(matches!(fit(&t, [&y[..]], 0.0), Err(PeriodogramError::BadFrequency { .. })));
    for (low, high, over) in [(-1.0, 1.0, 5.0), (0.5, 0.5, 5.0), (0.0, f64::INFINITY, 5.0), (0.0, 1.0, 0.5)] {
        assert!(
            matches!(
                dominant_tone(&t, [&y[..]], low, high, over),
                Err(PeriodogramError::BadFrequency { .. })
            ),
            "{low} {high} {over}"
        );
    }
    // 1e10 grid points over 4 samples: refused before any work.
    let long = [0.0, 1.0, 2.0, 1e6];
    let v = [0.0, 1.0, 0.0, 2.0];
    assert!(matches!(
        dominant_tone(&long, [&v[..]], 0.0, 1e4, 1.0),
        Err(PeriodogramError::TooMuchWork { samples: 4, .. })
    ));
}
