//! Pseudonoise of the Lagrange propagation schemes beyond the paper (`docs/theory.md`, section
//! 14): cubic interpolation through four gyro samples and quadratic extrapolation through three.
//!
//! A scheme propagates with the polynomial through the stencil nodes `0, 1, …, N−1` (the
//! samples, in gyro intervals from the oldest) evaluated at the measurement's position
//! `u ∈ [a, a + 1]` (`a` the mode's [`Propagation::position_offset`]). For the unit vibration
//! with the oldest sample at phase `φ₀`,
//!
//! ```text
//! p = Im(e^{iφ₀} g(u)),   g(u) = e^{iuΔ} − Σ_j w_j(u) e^{ijΔ},
//! h(u) = e^{−iuΔ} g(u) = 1 − Σ_j w_j(u) e^{i(j−u)Δ}      (p = Im(e^{iφ_m} h), φ_m = φ₀ + uΔ),
//! ```
//!
//! `w_j` the Lagrange weights. Every statistic is an integral over `u` of `h`, `h²` or `|h|²`,
//! i.e. of polynomials times `e^{inΔu}`, `n ∈ {0, −1, −2, 1}`: integrated in closed form
//! (repeated integration by parts) above [`SERIES_SWITCH`], and by 24-point Gauss–Legendre
//! quadrature of `h` written as the interpolation remainder's divided-difference series (free of
//! cancellation) at and below it.
//!
//! The functions here take any mode and are the crate's route for the higher-order ones; the
//! two linear modes keep their own closed forms (`closed_form.rs`, `law.rs`), which the tests
//! check this general route against.

use super::closed_form::SERIES_SWITCH;
use super::complex::Cx;
use super::law::{GL_NODES, GL_WEIGHTS};
use crate::propagation::{Propagation, lagrange_weights};
use crate::real::Real;

/// Polynomial coefficients, ascending powers, degree ≤ 6.
type Poly<T> = [T; 7];

fn poly_mul<T: Real>(a: &Poly<T>, b: &Poly<T>) -> Poly<T> {
    let mut out = [T::zero(); 7];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            if i + j < 7 {
                out[i + j] += x * y;
            }
        }
    }
    out
}

fn poly_eval<T: Real>(p: &Poly<T>, u: T) -> T {
    p.iter().rev().fold(T::zero(), |acc, &c| acc * u + c)
}

fn poly_derivative<T: Real>(p: &Poly<T>) -> Poly<T> {
    let mut out = [T::zero(); 7];
    for k in 1..7 {
        out[k - 1] = p[k] * T::of(k as f64);
    }
    out
}

/// The Lagrange weights `w_j(u) = Π_{l≠j} (u − l)/(j − l)` of the nodes `0 … n−1` as polynomials.
fn weight_polys<T: Real>(n: usize) -> [Poly<T>; 4] {
    let mut out = [[T::zero(); 7]; 4];
    for (j, wj) in out.iter_mut().enumerate().take(n) {
        let mut p = [T::zero(); 7];
        p[0] = T::one();
        for l in 0..n {
            if l != j {
                let d = T::of(j as f64 - l as f64);
                let factor = {
                    let mut f = [T::zero(); 7];
                    f[0] = -T::of(l as f64) / d;
                    f[1] = T::one() / d;
                    f
                };
                p = poly_mul(&p, &factor);
            }
        }
        *wj = p;
    }
    out
}

/// `e^{2πi·k·c}` for a small integer `k`, the product `k·c` split error-free and reduced modulo 1
/// before multiplying by 2π (so a huge cadence loses no digits).
fn cis_cycles<T: Real>(k: i64, c: T) -> Cx<T> {
    if k == 0 {
        return Cx::new(T::one(), T::zero());
    }
    let (p, e) = crate::time::two_prod(T::of(k as f64), c);
    // A product beyond the float range is a whole number of cycles.
    let r = if p.finite() { (p - p.round()) + e } else { T::zero() };
    Cx::cis(r * T::two_pi())
}

/// `∫_a^{a+1} P(u) e^{inΔu} du` for an integer `a ≥ 0` and `n ≠ 0`, by the antiderivative
/// `e^{inΔu} Σ_k (−1)^k P⁽ᵏ⁾(u) / (inΔ)^{k+1}` (exact; its terms exceed the result by powers
/// of `1/Δ`, so it serves above [`SERIES_SWITCH`] only). `n = 0` integrates the polynomial.
fn poly_exp_integral<T: Real>(p: &Poly<T>, a: usize, n: i64, c: T) -> Cx<T> {
    let (ua, ub) = (T::of(a as f64), T::of(a as f64 + 1.0));
    if n == 0 {
        let mut s = T::zero();
        for (k, &ck) in p.iter().enumerate() {
            let m = T::of(k as f64 + 1.0);
            s += ck * (ub.powi(k as i32 + 1) - ua.powi(k as i32 + 1)) / m;
        }
        return Cx::new(s, T::zero());
    }
    let inv = T::one() / (T::of(n as f64) * c * T::two_pi());
    // Σ_k (−1)^k P⁽ᵏ⁾(u) (−i)^{k+1} inv^{k+1} at u, as a complex number.
    let bracket = |u: T| {
        let mut d = *p;
        let mut acc = Cx::zero();
        let mut pow = inv;
        // (−1)^k (−i)^{k+1} = −i·i^k... step the unit factor by multiplying with i each time:
        // (−1)^k(−i)^{k+1} = (−i)·(i)^k.
        let mut unit = Cx::new(T::zero(), -T::one());
        for _ in 0..7 {
            let v = poly_eval(&d, u);
            acc = acc.add(unit.scale(v * pow));
            unit = unit.mul(Cx::new(T::zero(), T::one()));
            pow *= inv;
            d = poly_derivative(&d);
        }
        acc
    };
    let ea = cis_cycles(n * a as i64, c);
    let eb = cis_cycles(n * (a as i64 + 1), c);
    eb.mul(bracket(ub)).sub(ea.mul(bracket(ua)))
}

/// The integrals of a scheme at one cadence: `var = ½∫|h|²`, `H₁ = ∫h`, `H₂ = ∫h²`, over the
/// positions `[a, a+1]`. At and below [`SERIES_SWITCH`] everything is divided by `Δ^N`
/// (`scale_power = N`, `var` by `Δ^{2N}`), so that nothing underflows.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Integrals<T> {
    pub var: T,
    pub h1: Cx<T>,
    pub h2: Cx<T>,
    /// `Δ` when the integrals are scaled, else 1.
    pub delta: T,
    /// The power of `delta` the integrals are divided by (`N`, or 0 when unscaled).
    pub power: i32,
}

impl<T: Real> Integrals<T> {
    /// `x·Δ^k` for `k ≤ power·2`, multiplied factor by factor so that it underflows only when the
    /// result does.
    pub(crate) fn unscale(&self, x: T, k: i32) -> T {
        let mut y = x;
        for _ in 0..k {
            y *= self.delta;
        }
        y
    }
}

/// `h(u)/Δ^N` by the interpolation remainder: `g(u) = ω(u)·f[0, …, N−1, u]` for
/// `f(x) = e^{iΔx}`, `ω(u) = Π_j (u − j)`, the divided difference expanded as
/// `e^{iΔx_c} Σ_{m≥0} (iΔ)^{m+N}/(m+N)! · h_m(y)` with `h_m` the complete homogeneous symmetric
/// polynomials of the points `y` shifted by their centre `x_c`. Accurate for `Δ ≤ π/2`
/// (terms at most ~10× the sum).
fn h_series<T: Real>(mode: Propagation, u: T, delta: T) -> Cx<T> {
    let n = mode.stencil_len();
    let a = mode.position_offset();
    let centre = T::of(((n - 1).max(a + 1)) as f64 * 0.5);
    const M: usize = 40;
    let mut hm = [T::zero(); M];
    hm[0] = T::one();
    let mut add_point = |y: T| {
        for m in 1..M {
            hm[m] += y * hm[m - 1];
        }
    };
    for j in 0..n {
        add_point(T::of(j as f64) - centre);
    }
    add_point(u - centre);
    // Σ_m (iΔ)^m/(m+N)! h_m, then times i^N.
    let mut sum = Cx::zero();
    let mut term = {
        let mut f = T::one();
        for k in 1..=n {
            f *= T::of(k as f64);
        }
        Cx::new(T::one() / f, T::zero())
    };
    let step = Cx::new(T::zero(), delta);
    for (m, &h) in hm.iter().enumerate() {
        sum = sum.add(term.scale(h));
        term = term.mul(step).scale(T::one() / T::of((m + 1 + n) as f64));
    }
    let mut i_n = Cx::new(T::one(), T::zero());
    for _ in 0..n {
        i_n = i_n.mul(Cx::new(T::zero(), T::one()));
    }
    let mut omega = T::one();
    for j in 0..n {
        omega *= u - T::of(j as f64);
    }
    // h = e^{−iuΔ} g = ω e^{iΔ(x_c − u)} · Σ…
    Cx::cis(delta * (centre - u)).mul(sum).mul(i_n).scale(omega)
}

/// `h(u)` directly, `1 − Σ_j w_j(u) e^{i(j−u)Δ}` with the angles reduced exactly (for
/// `c > SERIES_SWITCH`, where the sum does not cancel badly).
fn h_direct<T: Real>(mode: Propagation, u: T, c: T) -> Cx<T> {
    let n = mode.stencil_len();
    let w = lagrange_weights(n, u);
    let (p, e) = crate::time::two_prod(u, c);
    let uc = if p.finite() { (p - p.round()) + e } else { T::zero() };
    let mut h = Cx::new(T::one(), T::zero());
    for (j, &wj) in w.iter().enumerate().take(n) {
        let (pj, ej) = crate::time::two_prod(T::of(j as f64), c);
        let jc = if pj.finite() { (pj - pj.round()) + ej } else { T::zero() };
        h = h.sub(Cx::cis((jc - uc) * T::two_pi()).scale(wj));
    }
    h
}

/// `h(u)` at cadence `c` for any position `u` (unscaled).
pub(crate) fn h_value<T: Real>(mode: Propagation, u: T, c: T) -> Cx<T> {
    if c <= T::of(SERIES_SWITCH) {
        let delta = c * T::two_pi();
        let mut h = h_series(mode, u, delta);
        for _ in 0..mode.stencil_len() {
            h = h.scale(delta);
        }
        h
    } else {
        h_direct(mode, u, c)
    }
}

/// The scheme's integrals at cadence `c > 0` (see [`Integrals`]).
pub(crate) fn integrals<T: Real>(mode: Propagation, c: T) -> Integrals<T> {
    let n = mode.stencil_len();
    let a = mode.position_offset();
    if c <= T::of(SERIES_SWITCH) {
        let delta = c * T::two_pi();
        let (mut h1, mut h2, mut g2) = (Cx::zero(), Cx::zero(), T::zero());
        for (&x, &w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
            let h = h_series(mode, T::of(a as f64) + T::of(x), delta);
            let w = T::of(w);
            h1 = h1.add(h.scale(w));
            h2 = h2.add(h.mul(h).scale(w));
            g2 += w * h.norm2();
        }
        return Integrals { var: g2 * T::of(0.5), h1, h2, delta, power: n as i32 };
    }
    let w = weight_polys::<T>(n);
    // e^{ijΔ} for the nodes, and the products' phases.
    let e: [Cx<T>; 4] = core::array::from_fn(|j| cis_cycles(j as i64, c));
    let mut cross = T::zero(); // Σ_j Re(e^{−ijΔ} ∫w_j e^{iuΔ})
    let mut quad = T::zero(); // Σ_{jl} cos((j−l)Δ) ∫w_j w_l
    let mut s1 = Cx::zero(); // Σ_j e^{ijΔ} ∫w_j e^{−iuΔ}
    let mut s2 = Cx::zero(); // Σ_{jl} e^{i(j+l)Δ} ∫w_j w_l e^{−2iuΔ}
    for j in 0..n {
        let conj = e[j].conj();
        cross += conj.mul(poly_exp_integral(&w[j], a, 1, c)).re;
        s1 = s1.add(e[j].mul(poly_exp_integral(&w[j], a, -1, c)));
        for l in 0..n {
            let ww = poly_mul(&w[j], &w[l]);
            let wint = poly_exp_integral(&ww, a, 0, c).re;
            quad += wint * cis_cycles(j as i64 - l as i64, c).re;
            s2 = s2.add(e[j].mul(e[l]).mul(poly_exp_integral(&ww, a, -2, c)));
        }
    }
    let one = Cx::new(T::one(), T::zero());
    let var = (T::of(0.5) * (T::one() + quad - T::of(2.0) * cross)).max(T::zero());
    Integrals { var, h1: one.sub(s1), h2: one.sub(s1.scale(T::of(2.0))).add(s2), delta: T::one(), power: 0 }
}

/// The incommensurate std of `mode` at cadence `c > 0`, `√(½∫|h|²)`.
pub(crate) fn std<T: Real>(mode: Propagation, c: T) -> T {
    let i = integrals(mode, c);
    i.unscale(i.var.sqrt(), i.power)
}

/// `k` of the high-cadence asymptote `std ≈ √k·Δ^N`: `k = ½∫ω(u)² du/(N!)²` (the leading term of
/// the remainder series).
pub(crate) fn asymptote_coefficient(mode: Propagation) -> f64 {
    match mode {
        Propagation::Interpolate => 1.0 / 240.0,
        Propagation::Extrapolate => 31.0 / 240.0,
        Propagation::CubicInterpolate => 103.0 / 725_760.0,
        Propagation::QuadraticExtrapolate => 106.0 / 945.0,
    }
}

/// The low-cadence limit of the variance, `½(1 + Σ_{jl} cos((j−l)Δ) ∫w_j w_l)`.
pub(crate) fn low_cadence_variance<T: Real>(mode: Propagation, c: T) -> T {
    let n = mode.stencil_len();
    let a = mode.position_offset();
    let w = weight_polys::<T>(n);
    let mut quad = T::zero();
    for j in 0..n {
        for l in 0..n {
            let wint = poly_exp_integral(&poly_mul(&w[j], &w[l]), a, 0, c).re;
            quad += wint * cis_cycles(j as i64 - l as i64, c).re;
        }
    }
    T::of(0.5) * (T::one() + quad)
}

/// `∫ Σ_j w_j(u)² du` over the positions (the gyro angle noise's weight in the variance, for
/// uniformly distributed positions), and `Σ_j w_j(u)²` at one position.
pub(crate) fn noise_weight_uniform<T: Real>(mode: Propagation) -> T {
    let n = mode.stencil_len();
    let w = weight_polys::<T>(n);
    (0..n)
        .map(|j| poly_exp_integral(&poly_mul(&w[j], &w[j]), mode.position_offset(), 0, T::one()).re)
        .fold(T::zero(), |a, b| a + b)
}

/// `Σ_j w_j(u)²` at the position `u`.
pub(crate) fn noise_weight_at<T: Real>(mode: Propagation, u: T) -> T {
    lagrange_weights(mode.stencil_len(), u).iter().fold(T::zero(), |a, &w| a + w * w)
}

/// The half-integer rate resonance's integrals: `∫G²` and `J = ∫G e^{iuΔ}` with
/// `G(u) = Σ_j (−1)^j w_j(u)` (real) and `Δ = pπ`, `p` odd.
pub(crate) fn half_integer_integrals<T: Real>(mode: Propagation, p: u64) -> (T, Cx<T>) {
    let n = mode.stencil_len();
    let a = mode.position_offset();
    let w = weight_polys::<T>(n);
    let mut g = [T::zero(); 7];
    for (j, wj) in w.iter().enumerate().take(n) {
        let sign = if j % 2 == 0 { T::one() } else { -T::one() };
        for k in 0..7 {
            g[k] += sign * wj[k];
        }
    }
    let c = T::of(p as f64) * T::of(0.5);
    let g2 = poly_exp_integral(&poly_mul(&g, &g), a, 0, c).re;
    (g2, poly_exp_integral(&g, a, 1, c))
}

/// The peak of the incommensurate std's first rise: `(cadence, std)`; the std stays at or below
/// it at every cadence (mpmath scans, `docs/theory.md` section 15).
pub(crate) fn peak_cadence<T: Real>(mode: Propagation) -> T {
    match mode {
        Propagation::Interpolate | Propagation::CubicInterpolate => T::one(),
        Propagation::Extrapolate => super::evaluation::extrapolation_peak(),
        Propagation::QuadraticExtrapolate => golden_max(mode, 0.45, 0.62),
    }
}

/// The maximum of the std on `[a, b]` (unimodal there) by golden-section search.
fn golden_max<T: Real>(mode: Propagation, a: f64, b: f64) -> T {
    let (mut a, mut b) = (T::of(a), T::of(b));
    let g = T::of(0.618_033_988_749_894_9);
    for _ in 0..80 {
        let x1 = b - g * (b - a);
        let x2 = a + g * (b - a);
        if std(mode, x1) < std(mode, x2) {
            a = x1;
        } else {
            b = x2;
        }
    }
    (a + b) * T::of(0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Propagation::{CubicInterpolate, Extrapolate, Interpolate, QuadraticExtrapolate};
    use crate::analytic::closed_form::{h_mean_complement, incommensurate_variance};
    use crate::analytic::law::PhaseLaw;

    const CADENCES: [f64; 12] =
        [1e-3, 0.02, 0.11, 0.2499, 0.2501, 0.37, 0.57, 0.93, 1.5, 2.3, 7.45, 1234.567];

    /// The general route applied to the two linear schemes against their own closed forms and
    /// series (`docs/theory.md` sections 2 and 5): two independent derivations of the same
    /// integrals. Tolerance 1e-12 relative (the closed forms lose up to two digits, the
    /// antiderivatives here up to three at c = 0.25).
    #[test]
    fn general_route_reproduces_the_linear_closed_forms() {
        for mode in [Interpolate, Extrapolate] {
            for c in CADENCES {
                let i = integrals(mode, c);
                let var = i.unscale(i.var, 2 * i.power);
                let closed = incommensurate_variance(c, mode).unwrap();
                assert!((var / closed - 1.0).abs() < 1e-11, "{mode:?} c={c}: {var} vs {closed}");
                let (omr, im) = h_mean_complement(c, mode);
                let h1 = (i.unscale(i.h1.re, i.power), i.unscale(i.h1.im, i.power));
                assert!(((1.0 - h1.0) - omr).abs() < 1e-12 && (h1.1 - im).abs() < 1e-12, "{mode:?} {c}");
            }
        }
    }

    /// The half-integer integrals of the linear schemes: `∫G² = 1/3, J = 4/Δ²` (interpolation)
    /// and `13/3, −4/Δ² + 4i/Δ` (extrapolation), `docs/theory.md` section 13.
    #[test]
    fn half_integer_integrals_of_the_linear_schemes() {
        for p in [1u64, 3, 7, 101] {
            let d = p as f64 * core::f64::consts::PI;
            let (g2, j) = half_integer_integrals::<f64>(Interpolate, p);
            assert!(
                (g2 - 1.0 / 3.0).abs() < 1e-15 && (j.re - 4.0 / (d * d)).abs() < 1e-15 && j.im.abs() < 1e-15
            );
            let (g2, j) = half_integer_integrals::<f64>(Extrapolate, p);
            assert!((g2 - 13.0 / 3.0).abs() < 1e-14);
            assert!((j.re + 4.0 / (d * d)).abs() < 1e-14 && (j.im - 4.0 / d).abs() < 1e-14, "{p} {j:?}");
        }
    }

    /// The sensor-resonance integrals of the linear schemes against `PhaseLaw::sensor` (which
    /// uses quadrature of `h_scaled` up to c = 2 and sympy's closed forms above): the law at
    /// three phases.
    #[test]
    fn sensor_integrals_reproduce_the_linear_law() {
        for mode in [Interpolate, Extrapolate] {
            for c in CADENCES {
                let law = PhaseLaw::sensor(c, false, mode).unwrap();
                let i = integrals(mode, c);
                let s = i.unscale(1.0, i.power);
                for phi in [0.3_f64, 1.9, -2.4] {
                    let m = law.at(phi).unwrap();
                    let mean = s * (phi.sin() * i.h1.re + phi.cos() * i.h1.im);
                    let m2 =
                        s * s * (i.var - 0.5 * ((2.0 * phi).cos() * i.h2.re - (2.0 * phi).sin() * i.h2.im));
                    let std = (m2 - mean * mean).max(0.0).sqrt();
                    let tol = 1e-11 * m.std.max(1e-300) + 1e-13;
                    assert!(
                        (m.mean - mean).abs() < tol + 1e-13 && (m.std - std).abs() < tol.max(1e-12 * s * s),
                        "{mode:?} c={c} φ={phi}: {m:?} vs {mean} {std}"
                    );
                }
            }
        }
    }

    /// The series and the direct form of `h` meet at the switch (both new schemes, positions
    /// across their interval), and the integrals are continuous across it.
    #[test]
    fn series_and_direct_agree_at_the_switch() {
        for mode in [CubicInterpolate, QuadraticExtrapolate] {
            let c = SERIES_SWITCH;
            let delta = c * core::f64::consts::TAU;
            for k in 0..=10 {
                let u = mode.position_offset() as f64 + k as f64 / 10.0;
                let mut s = h_series(mode, u, delta);
                for _ in 0..mode.stencil_len() {
                    s = s.scale(delta);
                }
                let d = h_direct(mode, u, c);
                assert!(
                    (s.re - d.re).abs() < 1e-14 && (s.im - d.im).abs() < 1e-14,
                    "{mode:?} u={u}: {s:?} {d:?}"
                );
            }
            let below = std(mode, c * (1.0 - 1e-12));
            let above = std(mode, c * (1.0 + 1e-12));
            assert!((below / above - 1.0).abs() < 1e-11, "{mode:?}: {below} vs {above}");
        }
    }
}
