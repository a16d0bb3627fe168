//! Numerical accuracy across the range (issue 7): the closed forms at tiny (1e-300 … 3e-3) and
//! huge (1e6 … 1e15) cadences, the pseudonoise of one measurement at both extremes, residuals and
//! phases after 10⁹ … 10¹² vibration cycles, and `f32` against `f64` for the closed forms, the
//! 1-D residuals and the 3-axis residuals.
//!
//! Every reference value comes from `tests/data/numerical_range.py` (mpmath 1.3, re-run it with
//! `python3 tests/data/numerical_range.py`), evaluated at the exact binary value of each `f64`
//! input; what each tolerance is made of is stated next to it. `tests/analytic_accuracy.rs`
//! already checks the incommensurate std at 26 cadences from 1e-150 to 1e12 against mpmath; the
//! cadences here are the ones it does not cover: the variance, std below 1e-150 (subnormal and
//! underflowing results) and non-integer cadences from 1e13 to 2⁵², where the reduction of
//! `Δ = 2πc` modulo 2π is all that stands between the result and noise.

// The reference values are quoted with the 20 digits mpmath printed, more than f64 holds.
#![allow(clippy::excessive_precision)]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use pseudonoise::Propagation::{self, Extrapolate, Interpolate};
use pseudonoise::analytic::{incommensurate_std, incommensurate_variance, pseudonoise};
use pseudonoise::three_axis::{Gyro3, GyroPropagated, SingleAxisOscillation, paper_trackers, star_residuals};
use pseudonoise::{DisplacementSensor, Gyro, Real, Schedule, Sinusoid, Span, Time, Vibration, residuals};

const EPS: f64 = f64::EPSILON;
const EPS32: f64 = f32::EPSILON as f64;
/// The smallest positive subnormal: the absolute resolution of a result that underflows.
const TINY: f64 = 5e-324;

/// `(c, std_interpolate, std_extrapolate, var_interpolate, var_extrapolate)`: the closed forms
/// `var = 5/6 + cos Δ/6 − 2(1 − cos Δ)/Δ²` and `11/6 − 5 cos Δ/6 − 2(1 − cos Δ)(sin Δ/Δ + cos Δ/Δ²)`
/// (docs/theory.md) at 2600 digits, enough for the cancellation down to `Δ⁴ ≈ 1e-1197`.
const TINY_CADENCES: [(f64, f64, f64, f64, f64); 11] = [
    (
        1e-300,
        2.5483208986049676471e-600,
        1.4188450284307716592e-599,
        6.4939394022668298e-1200,
        2.013121214702717238e-1198,
    ),
    (
        1e-200,
        2.5483208986049674282e-400,
        1.4188450284307715373e-399,
        6.4939394022668286841e-800,
        2.0131212147027168921e-798,
    ),
    (
        1e-160,
        2.5483208986049674615e-320,
        1.4188450284307715559e-319,
        6.4939394022668288539e-640,
        2.0131212147027169447e-638,
    ),
    (
        1e-155,
        2.5483208986049675924e-310,
        1.4188450284307716287e-309,
        6.4939394022668295208e-620,
        2.0131212147027171515e-618,
    ),
    (
        1e-154,
        2.5483208986049673814e-308,
        1.4188450284307715112e-307,
        6.4939394022668284454e-616,
        2.0131212147027168181e-614,
    ),
    (
        1e-77,
        2.5483208986049671472e-154,
        1.4188450284307713809e-153,
        6.493939402266827252e-308,
        2.0131212147027164481e-306,
    ),
    (
        1e-50,
        2.5483208986049675582e-100,
        1.4188450284307716097e-99,
        6.4939394022668293469e-200,
        2.0131212147027170975e-198,
    ),
    (
        1e-12,
        2.5483208986049674169e-24,
        1.4188450284307715311e-23,
        6.4939394022668286266e-48,
        2.0131212147027168743e-46,
    ),
    (
        1e-06,
        2.5483208986027715736e-12,
        1.4188450284269676581e-11,
        6.4939394022556372e-24,
        2.0131212146919226619e-22,
    ),
    (
        0.001,
        2.5483187028905646402e-6,
        1.4188412246335475665e-5,
        6.4939282115018498606e-12,
        2.0131104207196249858e-10,
    ),
    (
        0.003,
        2.2934710235071485676e-5,
        1.276929715111660783e-4,
        5.2600093356669276178e-10,
        1.6305494973351471686e-8,
    ),
];

/// Below `SERIES_SWITCH` the library evaluates `std = (Δ·√S(Δ²))·Δ` with the Horner sum `S` of
/// an alternating series whose first term dominates: roundings of `Δ = c·2π` (2π itself and the
/// product, ε/2 each), of `S` (≤ 2ε: the later terms are ≤ 0.044·Δ² ≤ 0.11 of the first), of
/// `√` (ε/2) and the two products (ε/2 each) — under 4ε relative in all; 8ε allows for the
/// coefficients' own rounding. The variance `Δ²·Δ²·S` has the same budget. A result that
/// underflows is exact to half a subnormal ulp more, so one [`TINY`] is added.
#[test]
fn tiny_cadences_follow_the_series() {
    let mut worst: f64 = 0.0;
    for &(c, si, se, vi, ve) in &TINY_CADENCES {
        for (mode, s_ref, v_ref) in [(Interpolate, si, vi), (Extrapolate, se, ve)] {
            let s = incommensurate_std(c, mode).unwrap();
            let v = incommensurate_variance(c, mode).unwrap();
            for (what, x, r) in [("std", s, s_ref), ("variance", v, v_ref)] {
                assert!((x - r).abs() <= 8.0 * EPS * r + TINY, "c = {c:e} {mode:?} {what}: {x:e} vs {r:e}");
                if r > f64::MIN_POSITIVE {
                    worst = worst.max((x - r).abs() / r);
                }
            }
            // The limits Δ⁴/240 and 31Δ⁴/240 (docs/theory.md), which the series starts with:
            // the next term is −0.0437·Δ² (interpolation) or −0.1358·Δ² (extrapolation) of the
            // first (the tables' s₁/s₀), so the ratio must sit within 0.14·Δ² (plus rounding).
            if v_ref > f64::MIN_POSITIVE * 1e3 {
                let d = 2.0 * std::f64::consts::PI * c;
                let k = if mode == Interpolate { 1.0 / 240.0 } else { 31.0 / 240.0 };
                let ratio = v / (k * d * d * d * d);
                assert!((ratio - 1.0).abs() <= 0.14 * d * d + 16.0 * EPS, "c = {c:e} {mode:?}: {ratio}");
                assert!(ratio <= 1.0 + 16.0 * EPS, "the series' second term is negative");
            }
        }
    }
    println!("tiny cadences: worst relative error {worst:e} (normal results)");
}

/// `(c, std_interpolate, std_extrapolate)` at the exact binary value of `c`, mpmath at 200
/// digits (the product `2πc` keeps > 180 digits after its reduction modulo 2π).
const HUGE_CADENCES: [(f64, f64, f64); 7] = [
    (1e6 + 0.77, 9.2424142171478019275e-1, 1.3148723315031243598),
    (98765432.1, 9.8395604715420068925e-1, 1.0766394410301019289),
    (1e13 + 0.3, 8.8377205390691745982e-1, 1.4473198622508098475),
    (3.7e13 + 0.71, 8.9041374466187871828e-1, 1.4268205271112634278),
    (1e14 + 0.25, 9.1287092917527685576e-1, 1.3540064007726588846),
    // 2⁵² − ½, the largest half-integer: interpolation gives √(2/3 − 4/Δ²).
    (4503599627370495.5, 8.1649658092772603273e-1, 1.6329931618554520655),
    (1e15 + 0.875, 9.7528686217496606554e-1, 1.1153823032236721818),
];

/// Above the switch the library reduces `c` modulo 1 exactly (`c − round c`), multiplies by 2π
/// (ε relative, so θ is off by ≤ π·ε absolute and cos θ by as much) and sums O(1) terms: the
/// interpolation variance is ≥ 2/3 of its terms' magnitude sum 1 (condition ≤ 1.5), the
/// extrapolation variance ≥ 1 of at most 8/3 (condition ≤ 2.7); about six roundings of ε/2 each
/// plus π·ε from θ, times the condition, halved by the square root: ≤ 8ε. 16ε leaves a factor 2.
/// Without the reduction, `cos(2π·1e15)` would carry an absolute error of ulp(6e15) = 1 rad.
#[test]
fn huge_cadences_reduce_the_phase_exactly() {
    let mut worst: f64 = 0.0;
    for &(c, si, se) in &HUGE_CADENCES {
        for (mode, r) in [(Interpolate, si), (Extrapolate, se)] {
            let s = incommensurate_std(c, mode).unwrap();
            let rel = (s - r).abs() / r;
            worst = worst.max(rel);
            assert!(rel <= 16.0 * EPS, "c = {c} {mode:?}: {s} vs {r} (rel {rel:e})");
        }
    }
    println!("huge cadences: worst relative error {worst:e}");
}

/// `(phase_older, u, c, p)`: `p = Im(e^{iφ₀} g(u))`, `g(u) = e^{iuΔ} − (1−u) − u e^{iΔ}`
/// (docs/theory.md, "The g route") at 2600 digits and the exact inputs.
const PSEUDONOISE: [(f64, f64, f64, f64); 7] = [
    (1.0, 0.5, 1e-100, 4.1524928675245062593e-200),
    (2.5, 0.3, 1e-12, 2.4808069890896313338e-24),
    (0.7, 1.6, 1e-9, -1.2207693623667007795e-17),
    (-3.0, 0.25, 1e-300, -5.2229949473603676208e-601),
    (1.0, 0.5, 1e15 + 0.875, -1.0978677791253355598),
    (0.3, 0.375, 3.7e13 + 0.71, 1.1091155760715844768),
    (2.0, 1.75, 4503599627370495.5, 2.621953693596308084),
];

/// Small cadences: `p` is `Δ²` times O(1) terms computed without cancellation (a few ulps of `p`,
/// `analytic::pseudonoise`'s docs): 32ε relative, plus one subnormal for the underflow at 1e-300.
/// Large cadences: the angles `u·c` and `(1−u)·c` are reduced modulo 1 exactly (an error-free
/// product, so a `u` with many bits costs nothing), then each of the O(1) terms (|p| ≤ 4) is
/// within a few ε: 32ε absolute.
#[test]
fn pseudonoise_at_extreme_cadences() {
    for &(phi0, u, c, r) in &PSEUDONOISE {
        let p = pseudonoise(phi0, u, c).unwrap();
        let tolerance = if c < 1.0 { 32.0 * EPS * r.abs() + TINY } else { 32.0 * EPS };
        assert!((p - r).abs() <= tolerance, "φ₀ = {phi0}, u = {u}, c = {c:e}: {p:e} vs {r:e}");
    }
}

/// The 1-D scenario far from t = 0 (all values as the script's): θ = sin(2π·7.3·t + 0.4), gyro
/// tags `0.013 + 0.0371·k`, sensor tags `0.0029 + 0.0113·j` (s): cadence 0.271, sensor cadence
/// 0.0825.
const F: f64 = 7.3;
const PHI: f64 = 0.4;
const GYRO: (f64, f64) = (0.013, 0.0371);
const SENSOR: (f64, f64) = (0.0029, 0.0113);

/// `(j, p_interpolate, p_extrapolate)` for measurements `j₀ + {0, 1, 257, 511, 1023}` after 10⁹,
/// 10¹⁰, 10¹¹ and 10¹² vibration cycles: exact rational tag times, phase reduced at 60 digits.
/// The measurements lie at least 0.6% of a gyro interval from any gyro tag (the script prints
/// their positions), so the choice of gyro samples is not in doubt.
const FAR_RESIDUALS: [(i64, f64, f64); 20] = [
    (12122681536, 1.7141970748587495807e-2, 2.4941050873643921441e-2),
    (12122681537, 1.8015809886566464499e-1, 2.6807591450080216738e-1),
    (12122681793, 2.8524477682766833931e-1, -1.4464203850818322129e-1),
    (12122682047, 1.9317020430003421306e-1, 5.6970686365893497878e-1),
    (12122682559, 2.5304299520678968063e-1, -1.09778278790797446),
    (121226815371, 7.5404802270370446936e-2, 5.8408806961019158722e-2),
    (121226815372, 2.503407561051236335e-1, 1.7999436351699111174e-1),
    (121226815628, 3.1808411559410621007e-1, -3.2461602259311805693e-1),
    (121226815882, 2.1038216334988028104e-1, 3.0484328010707316854e-1),
    (121226816394, 1.8276915392013686714e-1, -1.3624198253309746865),
    (1212268153715, -1.9541168150212270157e-2, 2.0764247161844344762),
    (1212268153716, 2.1562273148494382768e-1, 4.0670686219538050218e-2),
    (1212268153972, 2.2751823406156343595e-1, -2.1804286137459540905e-1),
    (1212268154226, 2.9213648138517476179e-1, 5.1183367000002287992e-2),
    (1212268154738, 1.6918541290001117529e-1, -1.0119405457080643988),
    (12122681537155, 3.5718231018844833214e-2, 6.1934458031044806256e-1),
    (12122681537156, 7.8638926881684826877e-2, 1.0993814022473400935),
    (12122681537412, 2.5522118445902994396e-1, 1.0675679820764735137e-1),
    (12122681537666, 6.1134514506628092441e-2, -2.2816972936870001834e-2),
    (12122681538178, 7.2396197195939932898e-3, -1.5180748772846818199),
];

/// The residual stream over 1024 measurements from each `j₀` exercises both of the library's
/// paths: the exact evaluation (compensated tag times, phases `frac(f·t)` reduced with an
/// error-free product: ≈ 2ε of a cycle, so each sin is within 2π·2ε + ε/2 ≈ 1.4e-15; the line
/// through the pair weighs the two gyro values by |1−u| + |u| ≤ 3 for u ≤ 2, with u itself
/// relative-ε accurate: ≈ 6e-15 in all) and the incremental one, whose rotation recurrences
/// add ≈ 2ε per step for up to 512 steps between exact re-anchorings (≤ 2.3e-13 on each of the
/// three sines, weighted by up to 1 + 3: ≈ 1e-12). So 2e-12, against the ≈ 2π·10¹²·ε ≈ 1e-3 a
/// plain `f64` time `t` would lose at 10¹² cycles (and 1e-6 at 10⁹).
#[test]
fn residuals_after_1e9_to_1e12_cycles() {
    let v = Sinusoid::new(1.0, F, PHI).unwrap();
    let gyro = Gyro::ideal(Schedule::new(GYRO.0, GYRO.1).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(SENSOR.0, SENSOR.1).unwrap());
    let mut worst: f64 = 0.0;
    for block in FAR_RESIDUALS.chunks(5) {
        let j0 = block[0].0;
        for (mode, pick) in [(Interpolate, 1), (Extrapolate, 2)] {
            let stream: Vec<_> =
                residuals(&v, &gyro, &sensor, mode, Span::Indices { first: j0, count: 1024 })
                    .unwrap()
                    .collect();
            for &(j, pi, pe) in block {
                let r = if pick == 1 { pi } else { pe };
                let got = &stream[(j - j0) as usize];
                assert_eq!(got.index, j);
                let err = (got.pseudonoise - r).abs();
                worst = worst.max(err);
                assert!(err <= 2e-12, "j = {j} {mode:?}: {} vs {r} ({err:e})", got.pseudonoise);
            }
        }
    }
    println!("residuals after 1e9..1e12 cycles: worst absolute error {worst:e}");
}

/// `(j, phase, sin phase)`: the vibration phase `2π·frac(f·t) + φ` reduced to `[0, 2π)` at the
/// sensor tag `t = 0.0029 + 0.0113·j`, ≈ 10⁹, 10¹⁰, 10¹¹, 10¹² cycles (mpmath, 60 digits).
const FAR_PHASES: [(i64, f64, f64); 4] = [
    (12123000000, 5.3301448032970606666e-1, 5.0813195529595685771e-1),
    (121230000000, 5.3300950672013396695e-1, 5.0812767162303803441e-1),
    (1212300000000, 5.3295977062441296984e-1, 5.0808483420254761198e-1),
    (12123000000000, 5.3246240966720299872e-1, 5.0765639088899010472e-1),
];

/// `Time::on_grid` keeps `t` as an unevaluated sum (its error ≈ ε²·t, 1e-19 cycles here) and
/// `phase_cycles_at` reduces `f·t` through an error-free product: the fraction is within ≈ 2ε of a
/// cycle, the phase within 2π·2ε, and adding φ and multiplying by 2π cost ε more each: 8ε·2π ≈
/// 1.1e-14 rad bounds it; the sine adds ε/2.
#[test]
fn phases_after_1e9_to_1e12_cycles() {
    let v = Sinusoid::new(1.0, F, PHI).unwrap();
    let tolerance = 8.0 * EPS * std::f64::consts::TAU;
    for &(j, phase, sin) in &FAR_PHASES {
        let t = Time::on_grid(SENSOR.0, SENSOR.1, j);
        let p = v.phase_at(t);
        assert!((p - phase).abs() <= tolerance, "j = {j}: phase {p} vs {phase}");
        let d = v.displacement_at(t);
        assert!((d - sin).abs() <= tolerance + EPS, "j = {j}: displacement {d} vs {sin}");
        // The schedule's own time of sample j is the same compensated grid time.
        let s = Schedule::new(SENSOR.0, SENSOR.1).unwrap();
        assert_eq!(v.phase_at(s.time(j)), p);
    }
}

/// `x` rounded to `f32`: inputs shared by the `f32` and `f64` runs are `f32` values, so both runs
/// see the same numbers.
fn q(x: f64) -> f64 {
    x as f32 as f64
}

/// The closed forms in `f32` against `f64`, at `f32` cadences from 1e-18 (below, the `f32` std
/// becomes subnormal) to 2²³: the `f64` analysis of the two tests above with ε₃₂ for ε — 8ε₃₂
/// for the series, 16ε₃₂ for the closed form — plus the `f64` result's own error (≤ 16ε),
/// negligible. `f32` reduces `c` modulo 1 exactly just as `f64` does.
#[test]
fn closed_forms_f32_against_f64() {
    let mut worst: f64 = 0.0;
    for c in [
        1e-18, 1e-9, 1e-4, 0.01, 0.1, 0.2, 0.25, 0.3, 0.57, 1.3, 7.25, 123.456, 98765.43, 1234567.9,
        8388607.5,
    ] {
        let c32 = c as f32;
        for mode in [Interpolate, Extrapolate] {
            let s64 = incommensurate_std(f64::from(c32), mode).unwrap();
            let s32 = f64::from(incommensurate_std(c32, mode).unwrap());
            let tolerance = if c <= 0.25 { 8.0 } else { 16.0 } * EPS32;
            let rel = (s32 - s64).abs() / s64;
            worst = worst.max(rel);
            assert!(rel <= tolerance, "c = {c:e} {mode:?}: f32 {s32:e} vs f64 {s64:e} (rel {rel:e})");
        }
    }
    println!("closed forms: f32 against f64, worst relative difference {worst:e}");
}

/// The 1-D residuals of one scenario in both types: unit vibration, gyro cadence 0.37, sensor
/// cadence 0.0618034, 20 000 measurements (1236 periods).
fn residuals_1d<T: Real>(mode: Propagation) -> Vec<f64> {
    let v = Sinusoid::unit(T::of(q(0.3))).unwrap();
    let gyro = Gyro::ideal(Schedule::new(T::of(q(0.01)), T::of(q(0.37))).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(T::of(q(0.002)), T::of(q(0.0618034))).unwrap());
    residuals(&v, &gyro, &sensor, mode, Span::first(20_000))
        .unwrap()
        .map(|r| r.pseudonoise.as_f64())
        .collect()
}

fn std_of(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (mean, (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// `f32` takes the exact evaluation path for every measurement (the incremental one is `f64`
/// only), so its error does not grow with the step count; per residual: the phase of each of
/// the three samples is within ≈ 4ε₃₂ of a cycle (compensated times up to 1236 periods, the
/// error-free reduction, the addition of φ₀), i.e. 2π·4ε₃₂ ≈ 25ε₃₂ rad, and each sine within
/// 26ε₃₂; the line weighs the gyro values by |1−u| + |u| ≤ 3 (u ≤ 2), and u (≤ 2, relative
/// 3ε₃₂) multiplies |θ₁ − θ₀| ≤ 2: 26·(1 + 3) + 12 + 4 (final roundings) ≈ 120ε₃₂ ≈ 1.4e-5. The
/// `f64` side is ~1e-15. The std moves by at most the RMS of the per-residual differences
/// (`|std(x + d) − std(x)| ≤ std(d)`, the triangle inequality for the centred norm) and the mean
/// by at most their mean absolute value; the `f32` summaries add ≈ 4ε₃₂ relative (compensated).
#[test]
fn residuals_1d_f32_against_f64() {
    for mode in [Interpolate, Extrapolate] {
        let (a, b) = (residuals_1d::<f32>(mode), residuals_1d::<f64>(mode));
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
        let max = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let bound = 120.0 * EPS32;
        assert!(max <= bound, "{mode:?}: largest difference {max:e} > {bound:e}");
        let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
        let (m32, s32) = std_of(&a);
        let (m64, s64) = std_of(&b);
        assert!((s32 - s64).abs() <= rms * 1.0001 + 4.0 * EPS32 * s64, "{mode:?} std {s32} vs {s64}");
        assert!((m32 - m64).abs() <= max + 4.0 * EPS32, "{mode:?} mean {m32} vs {m64}");
        println!("1-D {mode:?}: f32 − f64 largest {max:e}, RMS {rms:e}; std {s32} vs {s64}");
    }
}

/// The paper's 3-axis scenario (15″ at π/3 Hz about body x, cadence 0.37, two trackers of five
/// stars, an exposure every 2 s for 200 s) in one type: every star residual (arcsec).
fn residuals_3d<T: Real>(mode: Propagation) -> Vec<Vector2<f64>> {
    let arcsec = q(std::f64::consts::PI / 648_000.0);
    let deg = q(std::f64::consts::PI / 180.0);
    let v = Sinusoid::new(T::of(q(15.0 * arcsec)), T::of(q(std::f64::consts::PI / 3.0)), T::zero()).unwrap();
    let base = UnitQuaternion::identity();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), v).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(T::zero(), T::of(q(0.37 * 6.0 / std::f64::consts::PI))).unwrap())
        .with_reference(T::zero())
        .unwrap();
    let stars = Schedule::new(T::zero(), T::of(2.0)).unwrap();
    let trackers =
        paper_trackers(&base, &Vector3::x(), stars, T::of(q(8.0 * deg)), T::of(q(3.0 * deg))).unwrap();
    let mut out = Vec::new();
    for t in &trackers {
        let est = GyroPropagated::exact(&motion, gyro, mode);
        for r in star_residuals(&motion, t, est, Span::first(100)).unwrap() {
            out.push(Vector2::new(r.residual_arcsec.x.as_f64(), r.residual_arcsec.y.as_f64()));
        }
    }
    out
}

/// The 3-axis residual is the difference of two focal-plane angles of unit vectors (|angle| ≤
/// 0.14 rad), each computed in `f32` with absolute errors of ε₃₂ per rounding on components of
/// magnitude ≤ 1, and no error accumulating from sample to sample (each gyro sample's rotation is
/// taken from the truth at the reference epoch; the exposure's propagation spans one or two gyro
/// intervals). Counting roundings on each side: the attitude quaternion (half-angle sin/cos and
/// the product with the base, ≈ 2ε₃₂ per component), for the prediction also the two gyro
/// rotations, the rotation between them and its scaling to the exposure time (≈ 4ε₃₂) and the
/// product with the initial attitude (≈ 2ε₃₂), the rotation of the star (≈ 3ε₃₂) and the
/// focal-plane angle (≈ ε₃₂): at most ≈ 12ε₃₂ rad for the prediction and 6ε₃₂ for the
/// measurement, 20ε₃₂ ≈ 2.4e-6 rad ≈ 0.49″ with rounding. The statistics then follow as in the
/// 1-D test (std within the RMS difference).
#[test]
fn residuals_3d_f32_against_f64() {
    let bound = 20.0 * EPS32 * 648_000.0 / std::f64::consts::PI;
    for mode in [Interpolate, Extrapolate] {
        let (a, b) = (residuals_3d::<f32>(mode), residuals_3d::<f64>(mode));
        assert_eq!(a.len(), b.len());
        assert_eq!(a.len(), 1000, "two trackers, five stars, 100 exposures");
        let max = a.iter().zip(&b).fold(0.0_f64, |m, (x, y)| m.max((x - y).amax()));
        assert!(max <= bound, "{mode:?}: largest difference {max:e}″ > {bound:e}″");
        for axis in 0..2 {
            let (xa, xb): (Vec<f64>, Vec<f64>) = a.iter().zip(&b).map(|(x, y)| (x[axis], y[axis])).unzip();
            let rms = (xa.iter().zip(&xb).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / 1000.0).sqrt();
            let ((_, s32), (_, s64)) = (std_of(&xa), std_of(&xb));
            assert!(
                (s32 - s64).abs() <= rms * 1.001 + 4.0 * EPS32 * s64,
                "{mode:?} axis {axis}: {s32} vs {s64}"
            );
        }
        let scale = b.iter().fold(0.0_f64, |m, y| m.max(y.amax()));
        println!("3-D {mode:?}: f32 − f64 largest {max:e}″ (bound {bound:e}″), largest residual {scale:e}″");
    }
}

/// Regression (found by the `constructors` fuzz target): a vibration frequency and a time whose
/// product overflows gave a NaN phase (`∞ − floor ∞`). The exact product of two finite floats
/// that large is an integer (a multiple of 2^918), so the elapsed cycles contribute no fraction
/// and the phase is the initial phase.
#[test]
fn overflowing_cycle_counts_give_the_initial_phase() {
    let v = Sinusoid::new(1.0, 1e300, 0.25).unwrap();
    for t in [1e300, -1e300, f64::MAX] {
        let p = v.phase_at(Time::new(t));
        assert!((p - 0.25).abs() <= 4.0 * EPS, "t = {t:e}: {p}");
        assert!((v.displacement_at(Time::new(t)) - 0.25_f64.sin()).abs() <= 4.0 * EPS);
    }
    let v = Sinusoid::new(1.0_f32, 1e30, 0.25).unwrap();
    assert!((v.phase_at(Time::new(1e30)) - 0.25).abs() <= 4.0 * f32::EPSILON);
}

/// Regression (found by the `constructors` fuzz target): a grid time beyond the float range,
/// e.g. sample 26 of a schedule starting at `f64::MAX` every `f64::MAX` seconds, was NaN (the
/// compensation terms `∞ − ∞`); it is +∞, and −∞ below the range.
#[test]
fn grid_times_beyond_the_range_are_infinite() {
    let s = Schedule::new(f64::MAX, f64::MAX).unwrap();
    assert_eq!(s.time(26).value(), f64::INFINITY);
    assert_eq!(s.tag(26).value(), f64::INFINITY);
    assert_eq!(Time::on_grid(-f64::MAX, f64::MAX, -3).value(), f64::NEG_INFINITY);
    assert_eq!(Time::on_grid(1e308_f64, 1e308, 1).value(), f64::INFINITY);
    // In range, nothing changes: the compensated sum still carries its correction.
    let t = Time::on_grid(0.25_f64, 0.1, 1_000_000_000);
    assert!(t.lo() != 0.0 && t.value().is_finite());
}

/// Regression (found by the `constructors` fuzz target): in `f32`, a gyro schedule starting at
/// t = 1e15 s with samples every 0.57 s cannot be resolved (ulp(1e15) ≈ 7e7 s in `f32`, and
/// the compensated time only gets to ≈ ε₃₂²·1e15 ≈ 14 s): two samples shared a time and the
/// residual was 0/0 = NaN. Such spans are refused; the same numbers in `f64` (ε·1e15 ≈ 0.2 s,
/// below the interval, for the first two measurements) still work, and so do `f32` spans within range.
#[test]
fn unresolvable_spans_are_refused() {
    let v = Sinusoid::new(1.0_f32, 1.5, 2.0).unwrap();
    let gyro = Gyro::ideal(Schedule::new(1e15_f32, 0.57).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(1.5_f32, 1e15).unwrap());
    let r = residuals(&v, &gyro, &sensor, Interpolate, Span::first(4));
    assert!(matches!(r, Err(pseudonoise::Error::Unresolvable { .. })), "{:?}", r.err());
    // A gyro index of 2²⁴ or more is not exact in f32, but `Time::on_grid` adds what the
    // conversion drops, so sample 2²⁴ + 1 still has its own time (a schedule starting far in the
    // past, so the times stay small): the f32 residuals agree with f64 ones. Tolerance: the
    // residuals are O(1e-3) (c ≈ 1.5e-3); f32 phases near t = 0 carry a few ε₃₂ of error, so
    // 1e-5 absolute is generous yet far below a wrong sample choice (O(1e-3)).
    let start = -16_777_216.0_f32 * 1e-3;
    let gyro = Gyro::ideal(Schedule::new(start, 1e-3).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(0.0_f32, 0.1).unwrap());
    let far = Span::Indices { first: 0, count: 2 };
    let r32: Vec<f32> =
        residuals(&v, &gyro, &sensor, Interpolate, far).unwrap().map(|r| r.pseudonoise).collect();
    let v64 = Sinusoid::new(1.0_f64, 1.5, 2.0).unwrap();
    let gyro64 = Gyro::ideal(Schedule::new(f64::from(start), 1e-3_f32 as f64).unwrap());
    let sensor64 = DisplacementSensor::exact(Schedule::new(0.0_f64, 0.1_f32 as f64).unwrap());
    let r64: Vec<f64> =
        residuals(&v64, &gyro64, &sensor64, Interpolate, Span::Indices { first: 0, count: 2 })
            .unwrap()
            .map(|r| r.pseudonoise)
            .collect();
    for (a, b) in r32.iter().zip(&r64) {
        assert!((f64::from(*a) - b).abs() < 1e-5, "f32 {a} vs f64 {b}");
    }
    let gyro = Gyro::ideal(Schedule::new(0.0_f32, 1e-3).unwrap());
    assert!(
        residuals(&v, &gyro, &sensor, Interpolate, Span::first(1000))
            .unwrap()
            .all(|r| r.pseudonoise.is_finite())
    );
    let v = Sinusoid::new(1.0_f64, 1.5, 2.0).unwrap();
    let gyro = Gyro::ideal(Schedule::new(1e15, 0.57).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(1.5, 1e15).unwrap());
    assert!(
        residuals(&v, &gyro, &sensor, Interpolate, Span::first(2))
            .unwrap()
            .all(|r| r.pseudonoise.is_finite())
    );
}

/// Regression (found by the `constructors` fuzz target): a frequency times a gyro interval that
/// overflows (1e300 Hz, 1e300 s) made the incremental path's phase step NaN; the exact product is
/// a whole number of cycles, so every gyro sample has the same phase and the stream is finite.
#[test]
fn overflowing_phase_steps_are_whole_cycles() {
    let v = Sinusoid::new(1e300_f64, 1e300, 1e300).unwrap();
    let gyro = Gyro::ideal(Schedule::new(1e300, 1e300).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, 8.289_045_6e-317).unwrap());
    for mode in [Interpolate, Extrapolate] {
        let r: Vec<_> = residuals(&v, &gyro, &sensor, mode, Span::first(4)).unwrap().collect();
        assert!(r.iter().all(|r| r.pseudonoise.is_finite()), "{mode:?}: {r:?}");
    }
}

/// Regression (found by the `constructors` fuzz target): tag resolutions far below the float
/// resolution of the tags (1e-9 s at t = 1e15 s, 1e-300 s at 1e-3 s, 1e15 s ticks on a 1e300 s
/// schedule) overflowed the tick count, collapsing distinct tags into one and making the
/// residuals NaN (0/0). The tags are now the times themselves there, and the residuals finite.
#[test]
fn sub_resolution_clock_ticks_leave_the_tags_alone() {
    let cases = [
        // (gyro start, interval, tag resolution, sensor start, interval)
        (0.0, 1e15, 1e-9, 1e15, 1.5),
        (1e-300, 1e-3, 1e-300, 1e-300, 1e-3),
        (1e15, 1e300, 1e15, 0.25, 1e15),
        (1e-3, f64::MAX, 1e-3, f64::MIN, 1e-3),
    ];
    let v = Sinusoid::new(1.0_f64, 0.37, 0.1).unwrap();
    for (gs, gi, res, ss, si) in cases {
        let schedule = Schedule::new(gs, gi).unwrap().with_tag_resolution(res).unwrap();
        let gyro = Gyro::ideal(schedule);
        let sensor = DisplacementSensor::exact(Schedule::new(ss, si).unwrap());
        for mode in [Interpolate, Extrapolate] {
            if let Ok(stream) = residuals(&v, &gyro, &sensor, mode, Span::first(4)) {
                for r in stream {
                    assert!(!r.pseudonoise.is_nan(), "{gs} {gi} {res} {ss} {si} {mode:?}: {r:?}");
                }
            }
        }
        assert_eq!(schedule.tag(3), schedule.time(3), "sub-resolution ticks leave tags unchanged");
    }
    // A resolution the tags can resolve still rounds them.
    let s = Schedule::new(0.0_f64, 0.37).unwrap().with_tag_resolution(0.1).unwrap();
    assert!((s.tag(1).value() - 0.4).abs() < 1e-15);
}
