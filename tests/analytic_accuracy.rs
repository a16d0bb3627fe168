//! Accuracy of the incommensurate closed form over `c ∈ [1e-150, 1e12]` against an independent
//! high-precision evaluation, continuity at the series/closed-form switch, underflow.

// The reference values are quoted with the 20 digits mpmath printed, more than f64 holds.
#![allow(clippy::excessive_precision)]

use pseudonoise::Propagation::{Extrapolate, Interpolate};
use pseudonoise::analytic::{
    SERIES_SWITCH, high_cadence_asymptote, incommensurate_std, incommensurate_variance, low_cadence_limit,
};

/// `(c, std_interpolate, std_extrapolate)`, 20 significant digits.
///
/// Provenance: mpmath 1.3 at 1500 decimal digits, evaluating the closed forms
/// `var = 5/6 + cos Δ/6 − 2(1 − cos Δ)/Δ²` and
/// `var = 11/6 − 5 cos Δ/6 − 2(1 − cos Δ)(sin Δ/Δ + cos Δ/Δ²)` at the exact binary value of each
/// `f64` cadence (1500 digits leave > 800 correct digits after the cancellation at c = 1e-150, and
/// reduce the argument of `cos` exactly at c = 1e12). The closed forms themselves were checked
/// in the same script against direct adaptive quadrature of `½∫|g(u)|² du` at 40 digits for
/// c ∈ {0.05, 0.3, 0.57, 1.3, 2.5, 7.25}, agreeing to 1e-30. The script:
///
/// ```python
/// import mpmath as mp
/// def var(c, mode):
///     mp.mp.dps = 1500
///     c = mp.mpf(c); D = 2*mp.pi*c; C, S = mp.cos(D), mp.sin(D)
///     if mode == 'i': return mp.mpf(5)/6 + C/6 - 2*(1-C)/D**2
///     return mp.mpf(11)/6 - 5*C/6 - 2*(1-C)*(S/D + C/D**2)
/// def direct(c, mode):  # ½∫|g(u)|² du by adaptive quadrature, 40 digits
///     mp.mp.dps = 40
///     c = mp.mpf(c); D = 2*mp.pi*c; lo, hi = (0, 1) if mode == 'i' else (1, 2)
///     f = lambda u: abs(mp.exp(1j*u*D) - (1-u) - u*mp.exp(1j*D))**2
///     return mp.quad(f, mp.linspace(lo, hi, int(4*c) + 3)) / 2
/// for c in [0.05, 0.3, 0.57, 1.3, 2.5, 7.25]:
///     for m in 'ie': assert abs(var(c, m) - direct(c, m)) / var(c, m) < mp.mpf(10)**-30
/// print(mp.nstr(mp.sqrt(var(c, 'i')), 20), mp.nstr(mp.sqrt(var(c, 'e')), 20))
/// ```
const REFERENCE: [(f64, f64, f64); 26] = [
    (1e-150, 2.5483208986049675515e-300, 1.418845028430771606e-299),
    (1e-100, 2.5483208986049676213e-200, 1.4188450284307716449e-199),
    (3.7e-60, 3.4886513101902010053e-119, 1.9423988439217265665e-118),
    (1e-20, 2.5483208986049672399e-40, 1.4188450284307714325e-39),
    (1e-08, 2.5483208986049674065e-16, 1.4188450284307712671e-15),
    (0.001, 2.5483187028905646402e-6, 0.000014188412246335475665),
    (0.01, 0.00025481013347028960884, 0.0014184646917100180724),
    (0.1, 0.025264397626150822018, 0.13812387013075277084),
    (0.2, 0.098468094557461042712, 0.50938900820567343313),
    (0.24999, 0.15086557055216767224, 0.74834455457280654114),
    (0.25, 0.15087698364770937381, 0.74839413987428485688),
    (0.25001, 0.15088839709698497749, 0.74844372563407709956),
    (0.3, 0.21211028172924179546, 0.99880499983058691962),
    (0.5, 0.51125525141294693687, 1.7526983200870644277),
    (0.57, 0.62089885427446773016, 1.8190698901094111821),
    (0.75, 0.86213111472941785226, 1.5025799529182202208),
    (1.0, 1.0, 1.0),
    (1.5, 0.78843834856778391218, 1.64672350558344767),
    (2.0, 1.0, 1.0),
    (3.3, 0.88076155479088415676, 1.4045086497208129451),
    (10.0, 1.0, 1.0),
    (12.5, 0.81609938799839551462, 1.6331916979466855067),
    (123.456, 0.82035898636916800923, 1.6228519767634463685),
    (1000000.3, 0.88421179639895394694, 1.4459761752065149351),
    (2500000000.125, 0.97528686217496606554, 1.1153823032118512482),
    (1000000000000.0, 1.0, 1.0),
];

/// The issue's accuracy requirement.
const REQUIRED: f64 = 1e-10;

#[test]
fn relative_error_below_1e_10_from_1e_150_to_1e12() {
    let mut worst: f64 = 0.0;
    for &(c, si, se) in &REFERENCE {
        for (mode, reference) in [(Interpolate, si), (Extrapolate, se)] {
            let s = incommensurate_std(c, mode).unwrap();
            let rel = (s - reference).abs() / reference;
            worst = worst.max(rel);
            assert!(rel <= REQUIRED, "c = {c:e} {mode:?}: {s:e} vs {reference:e} (rel {rel:e})");
        }
    }
    // The measured worst case (recorded in docs/theory.md) is far below the requirement; fail
    // loudly if a change degrades it by more than an order of magnitude.
    assert!(worst < 1e-13, "worst relative error {worst:e}");
    println!("worst relative error {worst:e}");
}

#[test]
fn underflow_gives_zero_not_nan() {
    for c in [1e-160_f64, 1e-200, 1e-300, 5e-324] {
        for mode in [Interpolate, Extrapolate] {
            let s = incommensurate_std(c, mode).unwrap();
            assert!(s.is_finite() && s >= 0.0, "c = {c:e}: {s}");
            let v = incommensurate_variance(c, mode).unwrap();
            assert_eq!(v, 0.0, "the variance underflows long before the std");
        }
    }
    // The std is representable (normal) until c ≈ 1e-154: still accurate just above.
    let c = 1e-153;
    let d = 2.0 * std::f64::consts::PI * c;
    let expected = d * (1.0_f64 / 240.0).sqrt() * d; // the series' next term is ~1e-306 relative
    assert!((incommensurate_std(c, Interpolate).unwrap() / expected - 1.0).abs() < 1e-13);
    // Huge cadences: finite, and 1 at integers (every f64 above 2^53 is an integer) to the
    // rounding of 11/6 − 5/6 (one ulp).
    for c in [1e15, 1e300, f64::MAX] {
        for mode in [Interpolate, Extrapolate] {
            assert!((incommensurate_std(c, mode).unwrap() - 1.0).abs() <= 2.0 * f64::EPSILON);
        }
    }
}

#[test]
fn series_and_closed_form_join_continuously() {
    // Either side of the switch the two evaluations must agree to rounding: the difference over
    // a step of 2 ulps is the derivative (≈ 1.2 for interpolation, ≈ 5 for extrapolation, from
    // the reference table's 0.24999/0.25001 rows) times 1e-16, so 1e-13 relative is a tight bound.
    let below = SERIES_SWITCH * (1.0 - f64::EPSILON);
    let above = SERIES_SWITCH * (1.0 + f64::EPSILON);
    for mode in [Interpolate, Extrapolate] {
        let a = incommensurate_std(below, mode).unwrap();
        let b = incommensurate_std(above, mode).unwrap();
        assert!((a - b).abs() / a < 1e-13, "{mode:?}: {a} vs {b}");
    }
}

/// `½∫|g(u)|² du` over `[lo, lo + 1]` by composite Simpson with `panels` (even) panels and
/// Neumaier-compensated sums, written independently of the crate. `g(u) = e^{iuΔ} − (1 − u) −
/// u e^{iΔ}` (the pseudonoise of a measurement at position `u`, phase-averaged: `E p² = ½|g|²`,
/// tests/common/reference.rs) is evaluated as `(e^{iuΔ} − 1) − u(e^{iΔ} − 1)` with
/// `e^{ix} − 1 = −2 sin²(x/2) + i sin x`, so its real part carries no cancellation as Δ → 0:
/// the relative error of `|g|²` stays ~100ε even at Δ ~ 1e-3.
fn quadrature_variance(c: f64, lo: f64, panels: u32) -> f64 {
    let d = 2.0 * std::f64::consts::PI * c;
    let em1 = |x: f64| (-2.0 * (x / 2.0).sin().powi(2), x.sin());
    let (dr, di) = em1(d);
    let g2 = |u: f64| {
        let (er, ei) = em1(u * d);
        (er - u * dr).powi(2) + (ei - u * di).powi(2)
    };
    let h = 1.0 / f64::from(panels);
    let (mut sum, mut comp) = (0.0_f64, 0.0_f64);
    for i in 0..=panels {
        let w = if i == 0 || i == panels {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let x = w * g2(lo + f64::from(i) * h);
        let t = sum + x;
        comp += if sum.abs() >= x.abs() { (sum - t) + x } else { (x - t) + sum };
        sum = t;
    }
    0.5 * (sum + comp) * h / 3.0
}

/// The asymptotes against independent references: the leading terms derived by hand and the
/// Simpson quadrature above, with the limits' truncation errors bounded independently.
#[test]
fn asymptotes() {
    use std::f64::consts::TAU;
    for (mode, lo, leading) in [(Interpolate, 0.0, 1.0_f64 / 240.0), (Extrapolate, 1.0, 31.0 / 240.0)] {
        // High cadence: |g(u)|² = Δ⁴ [u(1 − u)/2]² + O(Δ⁶) for interpolation (Taylor of e^{ix} − 1
        // to second order: the real part is u(1 − u)Δ²/2, the imaginary part O(Δ³)), and
        // ½∫₀¹ u²(1 − u)²/4 du = 1/240; over [1, 2] the same real part gives
        // ½∫₁² u²(u − 1)²/4 du = 31/240. So std → √leading·Δ², with a relative correction
        // O(Δ²): check the value, and that the correction shrinks 100-fold from c = 1e-3 to
        // 1e-4 (quadratic convergence). Simpson with 2000 panels integrates the degree-4 leading
        // term exactly; the reference's rounding is ~1e-14 relative.
        let mut deviation = [0.0; 2];
        for (i, c) in [1e-3_f64, 1e-4].into_iter().enumerate() {
            let d = TAU * c;
            let a = high_cadence_asymptote(c, mode).unwrap();
            assert!((a / (leading.sqrt() * d * d) - 1.0).abs() < 1e-14, "{mode:?} {c}: {a}");
            let reference = quadrature_variance(c, lo, 2000).sqrt();
            deviation[i] = (a / reference - 1.0).abs();
            // The O(Δ²) correction: Δ² = 4e-5 at c = 1e-3; its coefficient is below 1 (the
            // series of docs/theory.md has −0.044 and −0.136), so 4e-5 bounds it.
            assert!(deviation[i] < d * d, "{mode:?} c = {c}: relative deviation {}", deviation[i]);
        }
        let ratio = deviation[0] / deviation[1];
        assert!((ratio - 100.0).abs() < 1.0, "{mode:?}: deviation ratio {ratio} (quadratic: 100)");
        // Low cadence (the paper's "Low Rate Cadence" section, eq. 7): var p → ½ + var θ_exp,
        // var θ_exp = 1/3 + cos Δ/6 (interpolation) and 4/3 − 5 cos Δ/6 (extrapolation), the
        // phase averages of the line through two uncorrelated samples (derived in
        // tests/model_1d.rs `low_cadence_limit`). The neglected covariance of θ_m and θ_exp is
        // 2(1 − cos Δ)/Δ² ≤ 4/Δ² (interpolation) and ≤ 3/Δ + 4/Δ² (extrapolation), which bounds
        // |var − limit²|; the std differs by that over (std + limit) ≥ 1.
        for &c in &[100.3_f64, 2000.77] {
            let d = TAU * c;
            let (limit_var, truncation) = match mode {
                Interpolate => (0.5 + 1.0 / 3.0 + d.cos() / 6.0, 4.0 / (d * d)),
                Extrapolate => (0.5 + 4.0 / 3.0 - 5.0 * d.cos() / 6.0, 3.0 / d + 4.0 / (d * d)),
                // `Propagation` is `#[non_exhaustive]`; this test uses the two linear schemes only.
                other => unreachable!("not a scheme of this test: {other:?}"),
            };
            let b = low_cadence_limit(c, mode).unwrap();
            // Both sides round a cosine of a ~1e4 rad argument (ε·Δ ≈ 3e-12): 1e-10.
            assert!((b - limit_var.sqrt()).abs() < 1e-10, "{mode:?} {c}: {b} vs {}", limit_var.sqrt());
            // Simpson with 400 nodes per vibration period: error ≤ h⁴/180·max|(|g|²)⁗| with
            // |(|g|²)⁗| ≤ 8Δ⁴ (the cos(uΔ)-type terms, amplitudes ≤ 2·2), h = 1/(400c):
            // 8(2π)⁴/(180·400⁴) ≈ 2.7e-9, plus ~1e-11 for the arguments' rounding.
            let reference = quadrature_variance(c, lo, (400.0 * c) as u32 & !1).sqrt();
            assert!(
                (b - reference).abs() <= truncation + 1e-8,
                "{mode:?} c = {c}: limit {b} vs quadrature {reference} (truncation {truncation})"
            );
            // The limit is the large-c behaviour of the closed form as well.
            let a = incommensurate_std(c, mode).unwrap();
            assert!((a - reference).abs() < 1e-8, "{mode:?} c = {c}: closed form {a} vs {reference}");
        }
    }
    // The large-c extremes quoted by the paper: 0.816 at half-integers (interpolation, "roughly
    // 0.8"): √(½ + 1/3 − 1/6) = √(2/3).
    assert!((low_cadence_limit(1e6 + 0.5, Interpolate).unwrap() - (2.0_f64 / 3.0).sqrt()).abs() < 1e-9);
}
