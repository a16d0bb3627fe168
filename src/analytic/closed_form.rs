//! Closed forms of the single-tone pseudonoise statistics (derivations in `docs/theory.md`).
//!
//! Everything here is in units of the vibration amplitude and takes the *rate cadence*
//! `c = gyro interval / vibration period` (see `docs/conventions.md`); `Δ = 2πc` is the vibration
//! phase advance between two gyro samples.
//!
//! Every function returns [`AnalyticError`], as the rest of `analytic` does; the parameter errors
//! their docs name ([`Error::NonFinite`], [`Error::OutOfRange`], ...) come wrapped, unchanged, in
//! [`AnalyticError::Model`].

use super::error::AnalyticError;
use crate::error::{self, Error};
use crate::propagation::Propagation;
use crate::real::Real;

/// Cadence at and below which the variance is evaluated from its power series (`Δ ≤ π/2`).
///
/// Below it the closed form cancels (the variance is `O(Δ⁴)` while its terms are `O(1)`); above
/// it the closed form loses at most about two digits (measured: see `tests/analytic_accuracy.rs`).
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::{SERIES_SWITCH, incommensurate_variance}};
/// use std::f64::consts::PI;
/// // At the switch (Δ = π/2) the series and the closed form meet on
/// // var = 5/6 + cos Δ/6 − 2(1 − cos Δ)/Δ² = 5/6 − 8/π² (interpolation).
/// let mode = Propagation::Interpolate;
/// let at = incommensurate_variance(SERIES_SWITCH, mode)?; // from the series
/// let above = incommensurate_variance(SERIES_SWITCH * (1.0 + 1e-12), mode)?; // closed form
/// let exact = 5.0 / 6.0 - 8.0 / (PI * PI);
/// assert!((at / exact - 1.0).abs() < 1e-13); // the subtraction above loses about 1.5 digits
/// assert!((above / at - 1.0).abs() < 1e-10);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const SERIES_SWITCH: f64 = 0.25;

/// `var/Δ⁴ = Σ_k s_k (Δ²)^k` for interpolation: `s_k = (−1)^k (k+1)(2k+9) / (3 (2k+6)!)`
/// (`docs/theory.md`, "Small cadence"), rounded from the exact rationals.
const SERIES_INTERPOLATE: [f64; 18] = [
    0.004166666666666667,
    -0.00018187830687830687,
    3.5824514991181657e-06,
    -4.17535139757362e-08,
    3.250044586023422e-10,
    -1.8162013863072064e-12,
    7.653411414607251e-15,
    -2.5209948089647945e-17,
    6.67259354433793e-20,
    -1.4505638139865065e-22,
    2.636637359895701e-25,
    -4.067062653966599e-28,
    5.391082309206745e-31,
    -6.207304899596081e-34,
    6.266241440714149e-37,
    -5.591498153876203e-40,
    4.442127846376922e-43,
    -3.1620929929512356e-46,
];

/// `var/Δ⁴ = Σ_k s_k (Δ²)^k` for extrapolation, `s_k = (−1)^k a_{k+2} / 2` with
/// `a_m = −(5/3)/(2m)! − 4(1−4^m)/(2m+1)! + 4(1−2·4^m)/(2m+2)!` (`docs/theory.md`).
const SERIES_EXTRAPOLATE: [f64; 18] = [
    0.12916666666666668,
    -0.01754298941798942,
    0.0011031194885361552,
    -4.248002511891401e-05,
    1.125582206104693e-06,
    -2.1914955054009286e-08,
    3.275133718177062e-10,
    -3.878836591698919e-12,
    3.731546783152855e-14,
    -2.9744434748233333e-16,
    1.9968331937494777e-18,
    -1.1445699075326104e-20,
    5.667190455041084e-23,
    -2.448383066845476e-25,
    9.310547704631097e-28,
    -3.1404625278447733e-30,
    9.460015988815794e-33,
    -2.5604031883318475e-35,
];

#[inline]
fn horner<T: Real>(coefficients: &[f64], x: T) -> T {
    coefficients.iter().rev().fold(T::zero(), |acc, &c| acc * x + T::of(c))
}

/// `x.round()` (halves away from zero), bit for bit, without the library call the baseline
/// x86-64 target makes for it: below `2⁵²` in magnitude the truncation through `i64` and the
/// fraction `x − trunc x` are exact, and decide; larger magnitudes are integers already, and
/// they, the infinities and NaN take `round` itself.
#[inline]
pub(crate) fn round_half_away<T: Real>(x: T) -> T {
    let y = x.as_f64();
    if y.is_nan() || y.abs() >= 4_503_599_627_370_496.0 {
        return x.round();
    }
    let t = y as i64 as f64;
    let f = y - t;
    let r = if f >= 0.5 {
        t + 1.0
    } else if f <= -0.5 {
        t - 1.0
    } else {
        t
    };
    // A zero keeps the sign of `x` (round(−0.3) = −0), as `round` does; `T::of` is exact (the
    // integer is `x` itself beyond `T`'s integer range).
    T::of(r.copysign(y))
}

/// `(θ, Δ)` with `Δ = 2πc` and `θ = 2π(c − round c) ∈ [−π, π]`, the same angle modulo 2π,
/// reduced exactly (the subtraction of an integer from a float is exact) before multiplying.
#[inline]
pub(crate) fn reduced_angle<T: Real>(c: T) -> (T, T) {
    let r = c - round_half_away(c);
    (r * T::two_pi(), c * T::two_pi())
}

/// The angles `2π·u·c` and `2π·(1−u)·c` reduced modulo 2π to about `[−π, π]`, exact up to the
/// final rounding however large `c` is: the product `u·c` is split error-free into `p + e`, the
/// integers are removed from `c` and `p` exactly, and `(1−u)·c` is formed as `c − p − e` (a
/// rounded `u·c` or `1 − u` would cost up to `ulp(c)` of a cycle).
#[inline]
pub(crate) fn reduced_angles<T: Real>(u: T, c: T) -> (T, T) {
    let (p, e) = crate::time::two_prod(u, c);
    let rp = p - p.round();
    let a = rp + e;
    let b = ((c - c.round()) - rp) - e;
    (a * T::two_pi(), b * T::two_pi())
}

/// `sin θ`, `cos θ` and `1 − cos θ = 2 sin²(θ/2)` (the last without cancellation).
#[inline]
pub(crate) fn trig<T: Real>(theta: T) -> (T, T, T) {
    let h = (theta * T::of(0.5)).sin();
    let omc = T::of(2.0) * h * h;
    (theta.sin(), T::one() - omc, omc)
}

/// The incommensurate variance from the closed form (accurate for `c ≥ SERIES_SWITCH`).
#[inline]
fn variance_closed<T: Real>(c: T, mode: Propagation) -> T {
    let (theta, delta) = reduced_angle(c);
    let (sin, cos, omc) = trig(theta);
    let inv = T::one() / delta;
    let v = match mode {
        Propagation::Interpolate => T::of(5.0 / 6.0) + cos / T::of(6.0) - T::of(2.0) * omc * inv * inv,
        Propagation::Extrapolate => {
            T::of(11.0 / 6.0) - T::of(5.0 / 6.0) * cos - T::of(2.0) * omc * (sin * inv + cos * inv * inv)
        }
        // Reached through `std_unchecked`, which routes these to `scheme`.
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            super::scheme::integrals(mode, c).var
        }
    };
    v.max(T::zero())
}

/// `var/Δ⁴` from the series (accurate for `c ≤ SERIES_SWITCH`).
#[inline]
fn reduced_series<T: Real>(delta: T, mode: Propagation) -> T {
    let table: &[f64] = match mode {
        Propagation::Interpolate => &SERIES_INTERPOLATE,
        // The higher-order schemes never come here (`std_unchecked`, `incommensurate_variance`).
        Propagation::Extrapolate | Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            &SERIES_EXTRAPOLATE
        }
    };
    horner(table, delta * delta)
}

/// The incommensurate std without validation (`c` finite and > 0).
#[inline]
pub(crate) fn std_unchecked<T: Real>(c: T, mode: Propagation) -> T {
    if !mode.is_linear() {
        return super::scheme::std(mode, c);
    }
    if c <= T::of(SERIES_SWITCH) {
        let delta = c * T::two_pi();
        // std = Δ²·√(var/Δ⁴), multiplied in this order so that it underflows only when the
        // true value does (Δ⁴ itself underflows from c ≈ 1e-78 on).
        (delta * reduced_series(delta, mode).sqrt()) * delta
    } else {
        variance_closed(c, mode).sqrt()
    }
}

/// Standard deviation of the pseudonoise, in units of the amplitude, for a rate cadence `c` and a
/// sensor both incommensurate with the vibration (mean 0).
///
/// Interpolation: `var = 5/6 + cos Δ/6 − 2(1 − cos Δ)/Δ²`; extrapolation:
/// `var = 11/6 − 5 cos Δ/6 − 2(1 − cos Δ)(sin Δ/Δ + cos Δ/Δ²)`, `Δ = 2πc`
/// (`docs/theory.md`, "Incommensurate cadences"). Evaluated from the power series for
/// `c ≤` [`SERIES_SWITCH`] and from the closed form, with `c` reduced modulo 1 before the
/// multiplication by 2π, above it: relative error below 1e-10 from `c = 1e-150` to `1e12`
/// (measured: at most 2.5e-15 in `f64` at 26 cadences, `tests/analytic_accuracy.rs`), and 0
/// (never NaN) where the value underflows.
///
/// This is also the std at a resonance `c = p/q` with `q ≥ 3` (only `q ∈ {1, 2}` change the
/// statistics) and the long-run std at a near resonance.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::NonPositive`] naming `cadence` (wrapped in
/// [`AnalyticError::Model`], as every model error of this module).
///
/// # Example
/// ```
/// use pseudonoise::{analytic, Propagation};
/// // The paper's extrapolation peak: std ≈ 1.82 at c = 0.57 (its Figure 5).
/// let s = analytic::incommensurate_std(0.57_f64, Propagation::Extrapolate)?;
/// assert!((s - 1.819).abs() < 1e-3);
/// // High cadence: std ≈ Δ²/√240 for interpolation.
/// let c = 1e-3;
/// let d = 2.0 * std::f64::consts::PI * c;
/// let s = analytic::incommensurate_std(c, Propagation::Interpolate)?;
/// assert!((s / (d * d / 240f64.sqrt()) - 1.0).abs() < 1e-4);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn incommensurate_std<T: Real>(cadence: T, mode: Propagation) -> Result<T, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    Ok(std_unchecked(c, mode))
}

/// The variance of [`incommensurate_std`] (it underflows to 0 from about `c = 1e-78`, long before
/// the std does).
///
/// # Errors
/// As [`incommensurate_std`].
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::{incommensurate_std, incommensurate_variance}};
/// use std::f64::consts::PI;
/// let mode = Propagation::Interpolate;
/// // Large half-integer cadence: var = 5/6 − 1/6 − 4/Δ² with Δ = 2π · 100.5.
/// let d = 2.0 * PI * 100.5;
/// assert!((incommensurate_variance(100.5_f64, mode)? - (2.0 / 3.0 - 4.0 / (d * d))).abs() < 1e-14);
/// // High cadence: var → Δ⁴/240; the series' next term is a relative −(11/252)Δ² ≈ −2e-6 here.
/// let d = 2.0 * PI * 1e-3;
/// assert!((incommensurate_variance(1e-3_f64, mode)? / (d.powi(4) / 240.0) - 1.0).abs() < 1e-5);
/// // It is the square of the std.
/// let s = incommensurate_std(0.37_f64, mode)?;
/// assert!((incommensurate_variance(0.37_f64, mode)? - s * s).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn incommensurate_variance<T: Real>(cadence: T, mode: Propagation) -> Result<T, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    if !mode.is_linear() {
        let i = super::scheme::integrals(mode, c);
        return Ok(i.unscale(i.var, 2 * i.power));
    }
    if c <= T::of(SERIES_SWITCH) {
        let delta = c * T::two_pi();
        let d2 = delta * delta;
        Ok(d2 * d2 * reduced_series(delta, mode))
    } else {
        Ok(variance_closed(c, mode))
    }
}

/// The high-cadence asymptote of [`incommensurate_std`]: `Δ²/√240` (interpolation) or
/// `Δ²·√(31/240)` (extrapolation), `Δ = 2πc`, i.e. proportional to the gyro interval squared.
///
/// It is the leading term of the series; it over-estimates the std by less than 1% for
/// `c < 0.108` (interpolation) and `c < 0.061` (extrapolation) (roots of `σ/asymptote = 0.99`,
/// mpmath at 50 digits).
///
/// # Errors
/// As [`incommensurate_std`], and [`Error::OutOfRange`] naming `cadence` when `Δ²` overflows
/// (`c` above about `8·10¹⁵³` (interpolation) or `4·10¹⁵³` (extrapolation) in `f64`).
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::{high_cadence_asymptote, incommensurate_std}};
/// // A 1 Hz vibration and a 100 Hz gyro (c = 0.01): the asymptote Δ²/√240 over-estimates the std
/// // by less than 1% (below c = 0.108 for interpolation).
/// let mode = Propagation::Interpolate;
/// let ratio = high_cadence_asymptote(0.01_f64, mode)? / incommensurate_std(0.01_f64, mode)?;
/// assert!(ratio > 1.0 && ratio < 1.01);
/// // Halving the gyro interval divides the pseudonoise by about four.
/// let quarter = high_cadence_asymptote(0.005_f64, mode)? / high_cadence_asymptote(0.01_f64, mode)?;
/// assert!((quarter - 0.25).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn high_cadence_asymptote<T: Real>(cadence: T, mode: Propagation) -> Result<T, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    let delta = c * T::two_pi();
    let k = T::of(super::scheme::asymptote_coefficient(mode));
    // √k·Δ^N, N the stencil length.
    let n = mode.stencil_len() as i32;
    let mut s = delta * k.sqrt();
    for _ in 1..n {
        s *= delta;
    }
    if !s.finite() {
        // Δ^N√k beyond the float range: c above (MAX/√k)^{1/N}/2π.
        let max = if n == 2 {
            T::max_finite().sqrt() / k.sqrt().sqrt() / T::two_pi()
        } else {
            (T::max_finite() / k.sqrt()).powf(T::one() / T::of(n as f64)) / T::two_pi()
        };
        return Err(Error::OutOfRange {
            parameter: "cadence",
            value: c.as_f64(),
            min: 0.0,
            max: max.as_f64(),
        }
        .into());
    }
    Ok(s)
}

/// The low-cadence limit of [`incommensurate_std`] (`c → ∞` at fixed `c mod 1`), the paper's
/// eq. 7 reasoning made exact: measured and expected displacements are uncorrelated, the measured
/// one contributes variance ½ (eq. 7) and the straight line through the gyro samples contributes
/// the phase average of Figure 4's squared RMS, `1/3 + cos Δ/6` (interpolation) or
/// `4/3 − 5 cos Δ/6` (extrapolation). So `var → 5/6 + cos Δ/6` or `11/6 − 5 cos Δ/6`: between
/// 2/3 and 1 (interpolation, std 0.816 … 1), 1 and 8/3 (extrapolation).
///
/// # Errors
/// As [`incommensurate_std`].
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::{incommensurate_std, low_cadence_limit}};
/// // Gyro every 1000.5 periods: cos Δ = −1, so var → 5/6 − 1/6 = 2/3 (interpolation) and
/// // 11/6 + 5/6 = 8/3 (extrapolation).
/// let i = low_cadence_limit(1000.5_f64, Propagation::Interpolate)?;
/// let e = low_cadence_limit(1000.5_f64, Propagation::Extrapolate)?;
/// assert!((i - (2.0_f64 / 3.0).sqrt()).abs() < 1e-15);
/// assert!((e - (8.0_f64 / 3.0).sqrt()).abs() < 1e-15);
/// // The full closed form differs by its 1/Δ² term, 4/Δ² ≈ 1e-7 in variance here.
/// assert!((incommensurate_std(1000.5_f64, Propagation::Interpolate)? - i).abs() < 1e-6);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn low_cadence_limit<T: Real>(cadence: T, mode: Propagation) -> Result<T, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    let (theta, _) = reduced_angle(c);
    let (_, cos, _) = trig(theta);
    let v = match mode {
        Propagation::Interpolate => T::of(5.0 / 6.0) + cos / T::of(6.0),
        Propagation::Extrapolate => T::of(11.0 / 6.0) - T::of(5.0 / 6.0) * cos,
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            super::scheme::low_cadence_variance(mode, c).max(T::zero())
        }
    };
    Ok(v.sqrt())
}

/// `(sin x − x)/x²` without cancellation (series for `|x| < 1`).
#[inline]
pub(crate) fn sin_minus_x_over_x2<T: Real>(x: T) -> T {
    if x.abs() < T::one() {
        // −x/6 + x³/120 − x⁵/5040 + x⁷/362880 − x⁹/39916800 + x¹¹/6227020800 − ...
        let x2 = x * x;
        let coefficients = [
            -1.0 / 6.0,
            1.0 / 120.0,
            -1.0 / 5040.0,
            1.0 / 362_880.0,
            -1.0 / 39_916_800.0,
            1.0 / 6_227_020_800.0,
            -1.0 / 1_307_674_368_000.0,
            1.0 / 355_687_428_096_000.0,
        ];
        x * horner(&coefficients, x2)
    } else {
        (x.sin() - x) / (x * x)
    }
}

/// `sin x / x`, 1 at 0.
#[inline]
pub(crate) fn sinc<T: Real>(x: T) -> T {
    if x.abs() < T::of(1e-4) { T::one() - x * x / T::of(6.0) } else { x.sin() / x }
}

/// `h(u)/Δ²` where `p = Im(e^{iφ_m} h(u))` is the pseudonoise at measurement phase `φ_m`:
/// `h(u) = 1 − (1−u) e^{−iuΔ} − u e^{i(1−u)Δ}` (`docs/theory.md`, "The sensor's view"), evaluated
/// without cancellation for moderate `Δ` (used for `c ≤ 2`). Returns `(Re, Im)`.
#[inline]
pub(crate) fn h_scaled<T: Real>(u: T, delta: T) -> (T, T) {
    let half = T::of(0.5);
    let v = T::one() - u;
    let a = u * delta;
    let b = v * delta;
    // Re h = 2(1−u) sin²(uΔ/2) + 2u sin²((1−u)Δ/2)
    let sa = sinc(a * half);
    let sb = sinc(b * half);
    let re = half * (v * u * u * sa * sa + u * v * v * sb * sb);
    // Im h = (1−u)(sin uΔ − uΔ) − u(sin((1−u)Δ) − (1−u)Δ) (the linear terms cancel exactly).
    let im = v * u * u * sin_minus_x_over_x2(a) - u * v * v * sin_minus_x_over_x2(b);
    (re, im)
}

/// The pseudonoise of one measurement (units of the amplitude), from the phase `phase_older`
/// (rad) of the older of the two gyro samples used, the fractional position
/// `u = (φ_m − φ_0)/Δ` of the measurement (`[0, 1]` interpolation, `[1, 2]` extrapolation) and
/// the rate cadence: `p = Im(e^{iφ_0} g(u))`, `g(u) = e^{iuΔ} − (1−u) − u e^{iΔ}`
/// (`docs/theory.md`, "The g route"; equivalent to the paper's eqs. 2–4).
///
/// Computed without cancellation at small cadence (relative accuracy of a few ulps of `p`
/// down to `c = 1e-150`); at large cadence `u·c` is formed error-free and reduced modulo 1
/// exactly, so the result stays within a few ulps of the amplitude up to `c = 2⁵²`
/// (`tests/numerical_range.rs`).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite `phase_older` or `u`, [`Error::OutOfRange`] for `u`
/// outside `[0, 2]` or a cadence above half the float maximum (`u·c` must be representable), and
/// as [`incommensurate_std`] for the cadence.
///
/// # Example
/// ```
/// use pseudonoise::analytic::pseudonoise;
/// // Gyro samples at phases 0 and π/2 (c = 1/4), measurement half-way: sin(π/4) − 1/2.
/// let p = pseudonoise(0.0_f64, 0.5, 0.25)?;
/// assert!((p - (std::f64::consts::FRAC_1_SQRT_2 - 0.5)).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn pseudonoise<T: Real>(phase_older: T, u: T, cadence: T) -> Result<T, AnalyticError> {
    let phi0 = error::finite("phase_older", phase_older)?;
    let u = error::finite("u", u)?;
    if !(u >= T::zero() && u <= T::of(2.0)) {
        return Err(Error::OutOfRange { parameter: "u", value: u.as_f64(), min: 0.0, max: 2.0 }.into());
    }
    let c = error::positive("cadence", cadence)?;
    let max = T::max_finite() * T::of(0.5);
    if c > max {
        // u·c must stay representable for u ≤ 2.
        return Err(Error::OutOfRange {
            parameter: "cadence",
            value: c.as_f64(),
            min: 0.0,
            max: max.as_f64(),
        }
        .into());
    }
    let phi_m = phi0 + reduced_angles(u, c).0;
    let (re, im) = h_full(u, c);
    Ok(phi_m.sin() * re + phi_m.cos() * im)
}

/// The pseudonoise of one measurement for any propagation scheme, unit amplitude:
/// `p = Im(e^{iφ₀} g(u))`, `g(u) = e^{iuΔ} − Σ_j w_j(u) e^{ijΔ}` (`docs/theory.md` section 15),
/// with `φ₀` the vibration phase of the *oldest* gyro sample of the scheme's stencil, `u` the
/// measurement's position in gyro intervals from it and `w_j` the Lagrange weights of the stencil
/// nodes `0 … N−1`. For the linear schemes this is [`pseudonoise`].
///
/// # Errors
/// [`Error::NonFinite`] naming `phase_oldest` or `u`; [`Error::OutOfRange`] naming `u` outside
/// `[a, a + 1]` (`a =` [`Propagation::position_offset`]; `[0, 2]` for the linear schemes, as
/// [`pseudonoise`] takes them), or `cadence` beyond half the float range; [`Error::NonPositive`]
/// naming `cadence` (all wrapped in [`AnalyticError::Model`]).
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::scheme_pseudonoise};
/// use std::f64::consts::TAU;
/// // Cubic interpolation at cadence 0.2, oldest stencil sample at phase 0.4, measurement at u = 1.3:
/// // the cubic through sin(0.4 + jΔ), j = 0 … 3, against the truth.
/// let (phi, u, c) = (0.4_f64, 1.3, 0.2);
/// let d = TAU * c;
/// let w = |j: usize| (0..4).filter(|&l| l != j).map(|l| (u - l as f64) / (j as f64 - l as f64)).product::<f64>();
/// let expected: f64 = (0..4).map(|j| w(j) * (phi + j as f64 * d).sin()).sum();
/// let p = scheme_pseudonoise(Propagation::CubicInterpolate, phi, u, c)?;
/// assert!((p - ((phi + u * d).sin() - expected)).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn scheme_pseudonoise<T: Real>(
    mode: Propagation,
    phase_oldest: T,
    u: T,
    cadence: T,
) -> Result<T, AnalyticError> {
    if mode.is_linear() {
        return pseudonoise(phase_oldest, u, cadence);
    }
    let phi0 = error::finite("phase_oldest", phase_oldest)?;
    let u = error::finite("u", u)?;
    let a = mode.position_offset() as f64;
    if !(u >= T::of(a) && u <= T::of(a + 1.0)) {
        return Err(Error::OutOfRange { parameter: "u", value: u.as_f64(), min: a, max: a + 1.0 }.into());
    }
    let c = error::positive("cadence", cadence)?;
    let max = T::max_finite() * T::of(0.25);
    if c > max {
        // j·c and u·c must stay representable for j, u ≤ 3.
        return Err(Error::OutOfRange {
            parameter: "cadence",
            value: c.as_f64(),
            min: 0.0,
            max: max.as_f64(),
        }
        .into());
    }
    let phi_m = phi0 + reduced_angles(u, c).0;
    let h = super::scheme::h_value(mode, u, c);
    Ok(phi_m.sin() * h.re + phi_m.cos() * h.im)
}

/// `h(u)` (not scaled), `(Re, Im)`: through [`h_scaled`] for `c ≤ 2`, from reduced angles above.
#[inline]
pub(crate) fn h_full<T: Real>(u: T, c: T) -> (T, T) {
    if c <= T::of(2.0) {
        let delta = c * T::two_pi();
        let (re, im) = h_scaled(u, delta);
        (re * delta * delta, im * delta * delta)
    } else {
        let (ta, tb) = reduced_angles(u, c);
        let v = T::one() - u;
        let (sa, _, oa) = trig(ta);
        let (sb, _, ob) = trig(tb);
        (v * oa + u * ob, v * sa - u * sb)
    }
}

/// Figure 4's quantity: the RMS about zero (eq. 7's convention) of the displacement interpolated
/// linearly between the gyro samples at phases `phi0` and `phi0 + delta_phi` (rad), over a
/// measurement phase uniform between them: `√((a² + ab + b²)/3)`, `a = sin φ0`,
/// `b = sin(φ0 + Δφ)` (`docs/theory.md`, "Figure 4").
///
/// # Errors
/// [`Error::NonFinite`] naming `phi0` or `delta_phi`.
///
/// # Example
/// ```
/// use pseudonoise::analytic::interpolated_rms;
/// // A whole cycle between samples at phase π/2: the line is the constant 1.
/// let r = interpolated_rms(std::f64::consts::FRAC_PI_2, 2.0 * std::f64::consts::PI)?;
/// assert!((r - 1.0).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn interpolated_rms<T: Real>(phi0: T, delta_phi: T) -> Result<T, AnalyticError> {
    let phi0 = error::finite("phi0", phi0)?;
    let delta_phi = error::finite("delta_phi", delta_phi)?;
    let a = phi0.sin();
    let b = (phi0 + delta_phi).sin();
    Ok(((a * a + a * b + b * b) / T::of(3.0)).max(T::zero()).sqrt())
}

/// `(1 − Re m, Im m)` with `m = ∫ h(u) du` over the positions of `mode` (`u ∈ [0, 1]` for
/// interpolation, `[1, 2]` for extrapolation): the mean of the rotated response `h` that the
/// phase shift of a delay couples to (`docs/theory.md`, "Declared sensor errors").
///
/// Interpolation: `1 − Re m = 2(1 − cos Δ)/Δ²`, `Im m = 0`; extrapolation:
/// `1 − Re m = 2(1 − cos Δ)(sin Δ/Δ + cos Δ/Δ²)`, `Im m = 2(1 − cos Δ)(sin Δ/Δ − cos Δ)/Δ`,
/// `Δ = 2πc` (trigonometric functions of the reduced angle, powers of the full one).
///
/// Evaluated through `h = sin(θ/2)` and `h/Δ` (so `1 − cos θ = 2h²`): neither `1/Δ²` (which
/// overflows below c ≈ 1e-155 in `f64`) nor `2h²` (which underflows) is formed, so the result is
/// finite for every positive cadence.
pub(crate) fn h_mean_complement<T: Real>(c: T, mode: Propagation) -> (T, T) {
    let (theta, delta) = reduced_angle(c);
    let (sin, cos, _) = trig(theta);
    let h = (theta * T::of(0.5)).sin();
    let hi = h / delta;
    let four = T::of(4.0);
    match mode {
        Propagation::Interpolate => (four * hi * hi, T::zero()),
        Propagation::Extrapolate => (four * hi * (h * sin + hi * cos), four * hi * (hi * sin - h * cos)),
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            let i = super::scheme::integrals(mode, c);
            let (re, im) = (i.unscale(i.h1.re, i.power), i.unscale(i.h1.im, i.power));
            (T::one() - re, im)
        }
    }
}

/// The incommensurate variance when the measured term lags the interpolated one by the phase
/// `alpha` (radians, `ω·(D_g − D_s)`): `var₀ + (1 − cos α)(1 − Re m) + sin α · Im m`
/// ([`h_mean_complement`]); exactly [`std_unchecked`]`²` for `alpha = 0`.
pub(crate) fn shifted_variance<T: Real>(c: T, mode: Propagation, alpha: T) -> T {
    let v0 = {
        let s = std_unchecked(c, mode);
        s * s
    };
    if alpha == T::zero() {
        return v0;
    }
    let (one_minus_re, im) = h_mean_complement(c, mode);
    let (sin, _, omc) = trig(alpha);
    (v0 + omc * one_minus_re + sin * im).max(T::zero())
}

/// Long-run pseudonoise std (units of the amplitude) at an incommensurate rate cadence when the
/// measurements lag the gyro samples by `lag` vibration periods: the sensor reports the
/// vibration `lag` periods later than the instant the gyro samples are interpolated to
/// (`lag = (D_g − D_s)·f` for a gyro time-tag delay `D_g` and a sensor delay `D_s`).
///
/// `var = ½∫|e^{iω(uh+Δ)} − (1−u) − u e^{iωh}|² du`, in closed form
/// `var₀ + (1 − cos α)(1 − Re m) + sin α · Im m` with `α = 2π·lag` (`docs/theory.md`,
/// "Declared sensor errors"). For interpolation it depends on `cos α` only; `lag = 0` gives
/// [`incommensurate_std`].
///
/// # Errors
/// [`Error::NonPositive`] / [`Error::NonFinite`] naming `cadence`, [`Error::NonFinite`] naming
/// `lag`.
///
/// # Example
/// ```
/// use pseudonoise::Propagation;
/// use pseudonoise::analytic::{delayed_incommensurate_std, incommensurate_std};
/// let mode = Propagation::Interpolate;
/// assert_eq!(delayed_incommensurate_std(0.37_f64, 0.0, mode)?, incommensurate_std(0.37, mode)?);
/// // At a vanishing cadence the interpolation is perfect and only the delay is seen:
/// // p = sin(φ + α) − sin φ, variance 1 − cos α: a quarter period late gives std 1.
/// let s = delayed_incommensurate_std(1e-6_f64, 0.25, mode)?;
/// assert!((s - 1.0).abs() < 1e-5);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn delayed_incommensurate_std<T: Real>(
    cadence: T,
    lag: T,
    mode: Propagation,
) -> Result<T, AnalyticError> {
    let c = error::positive("cadence", cadence)?;
    let lag = error::finite("lag", lag)?;
    Ok(shifted_variance(c, mode, reduced_angle(lag).0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Propagation::{Extrapolate, Interpolate};

    #[test]
    fn round_half_away_is_round() {
        // Against the library's `round` at the halves, their neighbours, zeros of both signs, the
        // 2⁵² boundary and beyond, the non-finite values, and a spread of magnitudes.
        let mut xs = vec![0.0_f64, -0.0, 0.5, -0.5, 1.5, -2.5, 0.49999999999999994, -0.49999999999999994];
        xs.extend([4_503_599_627_370_495.5, 4_503_599_627_370_496.0, 9.1e15, -9.1e15, 1e300, -5e-324]);
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN_POSITIVE]);
        for k in -2000..2000 {
            let x = k as f64 * 0.25;
            xs.extend([x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits().wrapping_sub(1))]);
        }
        for e in -60..70 {
            xs.extend([1.37_f64 * 2f64.powi(e), -0.73 * 2f64.powi(e)]);
        }
        for x in xs {
            assert_eq!(round_half_away(x).to_bits(), x.round().to_bits(), "{x:e}");
            let y = x as f32;
            assert_eq!(round_half_away(y).to_bits(), y.round().to_bits(), "{y:e}");
        }
        assert!(round_half_away(f64::NAN).is_nan());
    }

    #[test]
    fn series_tables_match_their_formulas() {
        // The tables were rounded from exact rationals; recompute the formulas in f64 here.
        let fact = |n: u32| (1..=n).fold(1.0_f64, |a, k| a * k as f64);
        for k in 0..18u32 {
            let m = k + 2;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let b = ((m - 1) * (2 * m + 5)) as f64 / (3.0 * fact(2 * m + 2));
            assert!((SERIES_INTERPOLATE[k as usize] - sign * b).abs() <= 1e-14 * b, "int {k}");
            let p4 = 4.0_f64.powi(m as i32);
            let a = -(5.0 / 3.0) / fact(2 * m) - 4.0 * (1.0 - p4) / fact(2 * m + 1)
                + 4.0 * (1.0 - 2.0 * p4) / fact(2 * m + 2);
            let e = sign * a / 2.0;
            assert!((SERIES_EXTRAPOLATE[k as usize] - e).abs() <= 1e-12 * e.abs(), "ext {k}");
        }
    }

    #[test]
    fn integers_give_one() {
        // At integer c, cos Δ = 1 and 1 − cos Δ = 0: var = 5/6 + 1/6 = 1, 11/6 − 5/6 = 1.
        for c in [1.0_f64, 2.0, 7.0, 1e9] {
            assert!((std_unchecked(c, Interpolate) - 1.0).abs() < 1e-15);
            assert!((std_unchecked(c, Extrapolate) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn pseudonoise_matches_eq4() {
        // Direct eqs. 2–4 at moderate cadences, where they do not cancel.
        for &(phi0, u, c) in &[(0.3_f64, 0.2, 0.37), (1.1, 1.6, 0.81), (-2.0, 0.9, 3.3), (0.5, 1.2, 5.25)] {
            let d = 2.0 * core::f64::consts::PI * c;
            let direct = (phi0 + u * d).sin() - ((1.0 - u) * phi0.sin() + u * (phi0 + d).sin());
            let p = pseudonoise(phi0, u, c).unwrap();
            assert!((p - direct).abs() < 1e-13, "{phi0} {u} {c}: {p} vs {direct}");
        }
    }
}
