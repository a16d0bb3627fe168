//! The pseudonoise transfer function and its integral against a power spectral density
//! (`docs/theory.md`, "Several tones and random vibration").

use super::closed_form::std_unchecked;
use super::error::AnalyticError;
use crate::error;
use crate::propagation::Propagation;
use crate::real::Real;

/// The pseudonoise transfer function `H(f) = √2 · σ(f·Δt)`: the pseudonoise standard deviation
/// per unit standard deviation of a displacement tone at `frequency_hz`, for a gyro interval
/// `interval` seconds and `mode`, with incommensurate cadences (`σ` is
/// [`super::incommensurate_std`]; a tone of amplitude `A` has displacement std `A/√2`).
///
/// `H(f)² df` is what multiplies a one-sided displacement PSD: `var_p = ∫ S(f) H(f)² df`.
/// `H → 0` as `f → 0` (as `f²`), and oscillates between `2/√3 ≈ 1.15` and `√2`
/// (interpolation) at high frequency.
///
/// # Errors
/// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] naming `frequency_hz` or
/// `interval` (wrapped in [`AnalyticError::Model`]).
///
/// # Example
/// ```
/// use pseudonoise::{analytic::transfer, Propagation};
/// // A tone at the gyro rate (cadence 1): pseudonoise std = displacement std × √2.
/// let h = transfer(10.0_f64, 0.1, Propagation::Interpolate)?;
/// assert!((h - 2f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn transfer<T: Real>(frequency_hz: T, interval: T, mode: Propagation) -> Result<T, AnalyticError> {
    let f = error::positive("frequency_hz", frequency_hz)?;
    let dt = error::positive("interval", interval)?;
    Ok(T::of(2.0).sqrt() * std_unchecked(cadence_of(f, dt), mode))
}

/// `f · Δt`, saturated at the float maximum when it overflows (a whole number, as is the exact
/// product of floats that large; see [`crate::Sinusoid::cadence`]).
#[inline]
fn cadence_of<T: Real>(f: T, dt: T) -> T {
    let c = f * dt;
    if c.finite() { c } else { T::max_finite() }
}

/// Error control of [`psd_std`].
///
/// # Example
/// ```
/// use pseudonoise::analytic::{PsdOptions, psd_std};
/// use pseudonoise::Propagation;
/// use std::f64::consts::PI;
/// let d = PsdOptions::<f64>::default();
/// assert_eq!((d.relative_tolerance, d.absolute_tolerance, d.max_evaluations), (1e-10, 0.0, 1_000_000));
/// // White displacement noise S₀ on [0, N/Δt] with N = 100 whole cadences. Integrating the
/// // interpolation variance 5/6 + cos 2πc/6 − 2(1 − cos 2πc)/(2πc)² over c ∈ [0, N] gives
/// // 5N/6 − Si(2πN)/π, and Si(X) = π/2 − 1/X + 2/X³ to 3e-13 at X = 2πN (cos X = 1).
/// let (s0, dt, n) = (1e-12, 0.1, 100.0);
/// let x = 2.0 * PI * n;
/// let si = PI / 2.0 - 1.0 / x + 2.0 / x.powi(3);
/// let exact = (2.0 * s0 / dt * (5.0 * n / 6.0 - si / PI)).sqrt();
/// let tight = PsdOptions { relative_tolerance: 1e-12, ..PsdOptions::default() };
/// let s = psd_std(|_f: f64| s0, 0.0, n / dt, dt, Propagation::Interpolate, tight)?;
/// assert!((s / exact - 1.0).abs() < 1e-10);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct PsdOptions<T> {
    /// Relative tolerance on the variance (default 1e-10).
    pub relative_tolerance: T,
    /// Absolute tolerance on the variance in rad² (default 0).
    pub absolute_tolerance: T,
    /// Largest number of PSD evaluations (default 10⁶).
    pub max_evaluations: u64,
}

impl<T: Real> Default for PsdOptions<T> {
    fn default() -> Self {
        Self { relative_tolerance: T::of(1e-10), absolute_tolerance: T::zero(), max_evaluations: 1_000_000 }
    }
}

/// Gauss–Kronrod 7–15 abscissae on `[−1, 1]` (non-negative half) and weights (QUADPACK's
/// `qk15`, Piessens et al. 1983).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// 7-point Gauss weights at `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

struct Integrator<'a, T, F> {
    psd: &'a F,
    interval: T,
    mode: Propagation,
    evaluations: u64,
    max_evaluations: u64,
}

impl<T: Real, F: Fn(T) -> T> Integrator<'_, T, F> {
    fn integrand(&mut self, f: T) -> Result<T, AnalyticError> {
        self.evaluations += 1;
        let s = (self.psd)(f);
        if !(s.finite() && s >= T::zero()) {
            return Err(AnalyticError::InvalidDensity { frequency: f.as_f64(), value: s.as_f64() });
        }
        if s == T::zero() || f <= T::zero() {
            return Ok(T::zero());
        }
        let h = std_unchecked(cadence_of(f, self.interval), self.mode);
        Ok(s * T::of(2.0) * h * h)
    }

    /// `(Kronrod estimate, |Kronrod − Gauss|)` on `[a, b]`.
    fn gk15(&mut self, a: T, b: T) -> Result<(T, T), AnalyticError> {
        let half = (b - a) * T::of(0.5);
        let mid = a + half;
        let fc = self.integrand(mid)?;
        let mut k = fc * T::of(WGK[7]);
        let mut g = fc * T::of(WG[3]);
        for j in 0..7 {
            let dx = half * T::of(XGK[j]);
            let s = self.integrand(mid - dx)? + self.integrand(mid + dx)?;
            k += s * T::of(WGK[j]);
            if j % 2 == 1 {
                g += s * T::of(WG[j / 2]);
            }
        }
        Ok((k * half, ((k - g) * half).abs()))
    }

    /// Adaptive bisection until the local error is below `tol` (absolute).
    fn adapt(&mut self, a: T, b: T, whole: (T, T), tol: T, depth: u32) -> Result<(T, T), AnalyticError> {
        let (value, err) = whole;
        if err <= tol || depth >= 48 || self.evaluations >= self.max_evaluations {
            return Ok((value, err));
        }
        let m = (a + b) * T::of(0.5);
        if !(m > a && m < b) {
            return Ok((value, err));
        }
        let left = self.gk15(a, m)?;
        let right = self.gk15(m, b)?;
        let half_tol = tol * T::of(0.5);
        let (lv, le) = self.adapt(a, m, left, half_tol, depth + 1)?;
        let (rv, re) = self.adapt(m, b, right, half_tol, depth + 1)?;
        Ok((lv + rv, le + re))
    }
}

/// The pseudonoise std (rad) of a random vibration with one-sided displacement power spectral
/// density `psd(f)` (rad²/Hz, `f` in Hz) on the band `[low, high]` Hz, for a gyro interval
/// `interval` seconds and `mode`: `√(∫ S(f) H(f)² df)` with [`transfer`]'s `H`.
///
/// Pseudonoise is linear in the displacement and distinct frequencies are incommensurate, so the
/// spectral contributions add (`docs/theory.md`). Quadrature: the band is split where the cadence
/// `f·Δt` crosses a multiple of ½ (the transfer function's oscillation), and each piece is
/// integrated by adaptive Gauss–Kronrod 7–15 bisection, until the summed error estimates
/// (`|K₁₅ − G₇|`, a conservative bound for smooth integrands) are below
/// `max(absolute, relative · |estimate|)`. Give the PSD's own breakpoints (narrow lines, band
/// edges) as separate bands and add the variances if it has any.
///
/// # Errors
/// [`AnalyticError::EmptyBand`] unless `0 ≤ low < high` (finite);
/// [`AnalyticError::InvalidDensity`] when the PSD returns a negative or non-finite value;
/// [`AnalyticError::NotConverged`] when the tolerance is not met within `max_evaluations`;
/// [`AnalyticError::Model`] for a bad `interval` or tolerance.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{psd_std, transfer, PsdOptions};
/// use pseudonoise::Propagation;
/// // White displacement noise of 1e-12 rad²/Hz from 0 to 5 Hz, gyro at 10 Hz.
/// let s = psd_std(|_f: f64| 1e-12, 0.0, 5.0, 0.1, Propagation::Interpolate, PsdOptions::default())?;
/// assert!(s > 0.0 && s < (5e-12_f64).sqrt());
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn psd_std<T: Real, F: Fn(T) -> T>(
    psd: F,
    low: T,
    high: T,
    interval: T,
    mode: Propagation,
    options: PsdOptions<T>,
) -> Result<T, AnalyticError> {
    let dt = error::positive("interval", interval)?;
    let rel = error::non_negative("relative_tolerance", options.relative_tolerance)?;
    let abs = error::non_negative("absolute_tolerance", options.absolute_tolerance)?;
    if !(low.finite() && high.finite() && low >= T::zero() && high > low) {
        return Err(AnalyticError::EmptyBand { low: low.as_f64(), high: high.as_f64() });
    }
    let mut it = Integrator {
        psd: &psd,
        interval: dt,
        mode,
        evaluations: 0,
        max_evaluations: options.max_evaluations,
    };
    // Breakpoints at cadence k/2.
    let step = T::of(0.5) / dt;
    let mut panels: u64 = 0;
    let mut total = T::zero();
    let mut total_err = T::zero();
    let mut a = low;
    // First pass: coarse GK15 on each panel to size the tolerance.
    let first_k = (low / step).floor() + T::one();
    let mut k = first_k;
    let mut complete;
    loop {
        // Beyond 2^53 breakpoints `k` no longer advance: the rest of the band is one panel.
        let b = if k + T::one() > k { (k * step).min(high) } else { high };
        if b > a {
            let (v, e) = it.gk15(a, b)?;
            total += v;
            total_err += e;
            panels += 1;
        }
        complete = b >= high;
        if complete || it.evaluations >= it.max_evaluations {
            break;
        }
        a = b;
        k += T::one();
    }
    let tol = abs.max(rel * total.abs());
    if total_err > tol {
        // Refine every panel with its share of the tolerance.
        let share = tol / T::of(panels.max(1) as f64);
        let (mut refined, mut refined_err) = (T::zero(), T::zero());
        let mut a = low;
        let mut k = first_k;
        loop {
            // Beyond 2^53 breakpoints `k` no longer advance: the rest of the band is one panel.
            let b = if k + T::one() > k { (k * step).min(high) } else { high };
            if b > a {
                let whole = it.gk15(a, b)?;
                let (v, e) = it.adapt(a, b, whole, share, 0)?;
                refined += v;
                refined_err += e;
            }
            complete = b >= high;
            if complete || it.evaluations >= it.max_evaluations {
                break;
            }
            a = b;
            k += T::one();
        }
        total = refined;
        total_err = refined_err;
    }
    let tol = abs.max(rel * total.abs());
    if !complete || total_err > tol {
        return Err(AnalyticError::NotConverged {
            estimate: total.as_f64(),
            error_bound: total_err.as_f64(),
            tolerance: tol.as_f64(),
        });
    }
    Ok(total.max(T::zero()).sqrt())
}
