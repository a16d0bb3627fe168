//! Independent reference values for the 1-D model, computed without the crate.
//!
//! Provenance: the closed forms are the project's derivation for the 1-D model
//! (`docs/theory.md`); the cadence-0.5 extrapolation form is derived below. With
//! `Δ = 2πc`, `φ0` the phase of the older gyro sample used and `u = (φ_m − φ0)/Δ`, the pseudonoise
//! of eqs. 2–4 is `p = Im(e^{iφ0} g(u))`, `g(u) = e^{iuΔ} − (1 − u) − u e^{iΔ}`; averaging over a
//! uniformly distributed `φ0` gives `E[p] = 0`, `E[p²] = ½|g(u)|²`. The tests check these
//! formulas against each other (closed form vs. quadrature of `½|g|²`) and against a direct
//! evaluation of eq. 4, so no single formula is trusted unchecked.

#![allow(dead_code)] // each test target uses part of it

use std::f64::consts::{PI, TAU};

/// `g(u)` as `(re, im)`, for `Δ = 2πc` (see the module docs).
pub fn g(u: f64, delta: f64) -> (f64, f64) {
    let re = (u * delta).cos() - (1.0 - u) - u * delta.cos();
    let im = (u * delta).sin() - u * delta.sin();
    (re, im)
}

/// `|g(u)|²`, expanded:
/// `1 + (1−u)² + u² − 2(1−u)cos(uΔ) − 2u cos((1−u)Δ) + 2u(1−u)cos Δ` (docs/theory.md).
pub fn g_squared(u: f64, delta: f64) -> f64 {
    1.0 + (1.0 - u).powi(2) + u * u
        - 2.0 * (1.0 - u) * (u * delta).cos()
        - 2.0 * u * ((1.0 - u) * delta).cos()
        + 2.0 * u * (1.0 - u) * delta.cos()
}

/// The pseudonoise of one measurement straight from eqs. 1–4 of the paper, in phase:
/// gyro samples at phases `phi0` and `phi0 + delta`, measurement at `phi0 + u·delta`.
pub fn eq4_pseudonoise(phi0: f64, delta: f64, u: f64) -> f64 {
    let (phi1, phim) = (phi0 + delta, phi0 + u * delta);
    let expected = phi1.sin() + (phi1.sin() - phi0.sin()) / (phi1 - phi0) * (phim - phi1);
    phim.sin() - expected
}

/// The `u` nodes of the midpoint design: `n` measurements per gyro interval at
/// `u_i = offset + (i + ½)/n` (offset 0 for interpolation, 1 for extrapolation).
pub fn nodes(n: u32, offset: f64) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| offset + (i as f64 + 0.5) / n as f64)
}

/// `½·(1/n)·Σ|g(u_i)|²` over the midpoint nodes: the exact variance of the midpoint design
/// averaged over the gyro phase.
pub fn midpoint_variance(c: f64, n: u32, offset: f64) -> f64 {
    let delta = TAU * c;
    0.5 * nodes(n, offset).map(|u| g_squared(u, delta)).sum::<f64>() / n as f64
}

/// Closed-form variance of interpolated pseudonoise at an incommensurate rate cadence `c`:
/// `½[5/3 + (1/3)cos Δ − 4(1 − cos Δ)/Δ²]` (= `½∫₀¹|g|² du`). Loses digits to cancellation
/// below `c ≈ 0.01`; use [`small_cadence_interpolate`] there.
pub fn variance_interpolate(c: f64) -> f64 {
    let d = TAU * c;
    0.5 * (5.0 / 3.0 + d.cos() / 3.0 - 4.0 * (1.0 - d.cos()) / (d * d))
}

/// Closed-form variance of extrapolated pseudonoise at an incommensurate rate cadence `c`:
/// `½[11/3 − (5/3)cos Δ + (2 sin 2Δ − 4 sin Δ)/Δ + (2 − 4cos Δ + 2cos 2Δ)/Δ²]`
/// (= `½∫₁²|g|² du`).
pub fn variance_extrapolate(c: f64) -> f64 {
    let d = TAU * c;
    0.5 * (11.0 / 3.0 - 5.0 / 3.0 * d.cos()
        + (2.0 * (2.0 * d).sin() - 4.0 * d.sin()) / d
        + (2.0 - 4.0 * d.cos() + 2.0 * (2.0 * d).cos()) / (d * d))
}

/// Leading term of the interpolated variance as `c → 0`: `Δ⁴/240`.
pub fn small_cadence_interpolate(c: f64) -> f64 {
    (TAU * c).powi(4) / 240.0
}

/// Leading term of the extrapolated variance as `c → 0`: `31Δ⁴/240`.
pub fn small_cadence_extrapolate(c: f64) -> f64 {
    31.0 * (TAU * c).powi(4) / 240.0
}

/// Cadence 0.5, interpolation, first gyro sample at phase `phi_g`: `E[p²] = ½ + sin²φ_g(1/3 − 8/π²)`
/// (docs/theory.md; `p = ±[sin(φ_g + uπ) + (2u − 1) sin φ_g]`, integrated over `u ∈ [0, 1]`).
pub fn half_cadence_interpolate_ms(phi_g: f64) -> f64 {
    let s = phi_g.sin();
    0.5 + s * s * (1.0 / 3.0 - 8.0 / (PI * PI))
}

/// Cadence 0.5, extrapolation: the same `p` integrated over `u ∈ [1, 2]` (derived here):
/// `E[sin²] = ½`, `E[(2u − 1)²] = 13/3`, `2 E[(2u−1) sin(φ_g + uπ)] = 8 sin φ_g/π² − 8 cos φ_g/π`,
/// so `E[p²] = ½ + sin²φ_g(13/3 + 8/π²) − (8/π) sin φ_g cos φ_g`.
pub fn half_cadence_extrapolate_ms(phi_g: f64) -> f64 {
    let (s, c) = phi_g.sin_cos();
    0.5 + s * s * (13.0 / 3.0 + 8.0 / (PI * PI)) - 8.0 / PI * s * c
}

/// `h(u)` of cadence 0.5: `sin(φ_g + uπ) + (2u − 1) sin φ_g` (p = ±h).
pub fn half_cadence_h(phi_g: f64, u: f64) -> f64 {
    (phi_g + u * PI).sin() + (2.0 * u - 1.0) * phi_g.sin()
}

/// `sin(2π·x)` for a cycle count `x`, reduced exactly to `[−½, ½)` first (`x` dyadic, so the
/// subtraction is exact).
pub fn sin_cycles(x: f64) -> f64 {
    (TAU * (x - x.round())).sin()
}
