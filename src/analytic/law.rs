//! Phase-dependent statistics at a resonance: the rate resonances `c = p/q`, `q ∈ {1, 2}`, and
//! the sensor resonances (`docs/theory.md`, "Resonances").

use super::closed_form::{h_scaled, reduced_angle, sinc};
use super::error::AnalyticError;
use super::scheme;
use crate::error::{self, Error};
use crate::propagation::Propagation;
use crate::real::Real;

/// A mean and a standard deviation, in units of the vibration amplitude unless said otherwise.
///
/// # Example
/// ```
/// use pseudonoise::{analytic::PhaseLaw, Propagation};
/// use std::f64::consts::{FRAC_1_SQRT_2, PI};
/// // Gyro interval equal to the period (c = 1), gyro samples at phase π/6: the computed rate
/// // vanishes, so the mean is −sin(π/6) = −0.5 and the std 1/√2.
/// let m = PhaseLaw::rate(1, 1, Propagation::Extrapolate)?.at(PI / 6.0)?;
/// assert!((m.mean + 0.5).abs() < 1e-15);
/// assert!((m.std - FRAC_1_SQRT_2).abs() < 1e-15);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Moments<T> {
    /// Mean pseudonoise.
    pub mean: T,
    /// Standard deviation about the mean (the long-run value: no `n − 1` correction).
    pub std: T,
}

/// Which resonance a [`PhaseLaw`] describes, and so what its phase argument means.
///
/// # Example
/// ```
/// use pseudonoise::{analytic::{LawKind, PhaseLaw}, Propagation};
/// let mode = Propagation::Interpolate;
/// assert_eq!(PhaseLaw::<f64>::rate(3, 1, mode)?.kind(), LawKind::RateInteger);
/// assert_eq!(PhaseLaw::<f64>::rate(3, 2, mode)?.kind(), LawKind::RateHalfInteger);
/// assert_eq!(PhaseLaw::sensor(0.3_f64, false, mode)?.kind(), LawKind::SensorInteger);
/// assert_eq!(PhaseLaw::sensor(0.3_f64, true, mode)?.kind(), LawKind::SensorHalfInteger);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LawKind {
    /// Rate cadence an integer (`q = 1`): the phase is that of any gyro sample (they coincide
    /// modulo 2π).
    RateInteger,
    /// Rate cadence an odd half-integer (`q = 2`): the phase is that of a gyro sample, modulo π
    /// (the paper's Figure 8 abscissa).
    RateHalfInteger,
    /// Sensor cadence an integer: every measurement at the same phase, the argument.
    SensorInteger,
    /// Sensor cadence an odd half-integer: measurements alternate between the argument and the
    /// argument + π.
    SensorHalfInteger,
}

/// Statistics that depend on one vibration phase `φ` through `sin φ, cos φ, cos 2φ, sin 2φ`:
/// `mean(φ) = k·(a sin φ + b cos φ)`, `E[p²](φ) = k²·(e₀ + e₁ cos 2φ + e₂ sin 2φ)`.
///
/// Every resonance that changes the first two moments has this form (`docs/theory.md`,
/// "Why only q ∈ {1, 2} matter"); the scale `k` (1, or `Δ²` for sensor resonances at small
/// cadence) keeps the moments representable where `p²` would underflow.
///
/// # Example
/// ```
/// use pseudonoise::{analytic::PhaseLaw, Propagation};
/// // Figure 8: c = 0.5, interpolation. Phase 0: rates vanish, std = 1/√2.
/// let law = PhaseLaw::rate(1, 2, Propagation::Interpolate)?;
/// assert!((law.at(0.0_f64)?.std - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
/// // Phase π/2: std = √(5/6 − 8/π²).
/// let s = (5.0 / 6.0 - 8.0 / std::f64::consts::PI.powi(2)).sqrt();
/// assert!((law.at(std::f64::consts::FRAC_PI_2)?.std - s).abs() < 1e-14);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PhaseLaw<T> {
    kind: LawKind,
    scale: T,
    mean_sin: T,
    mean_cos: T,
    m2: [T; 3],
}

/// 24-point Gauss–Legendre nodes on `[0, 1]` (computed with mpmath at 40 digits by Newton
/// iteration on P₂₄; exact for polynomials of degree ≤ 47).
pub(crate) const GL_NODES: [f64; 24] = [
    0.9975936099985107,
    0.9873642779856547,
    0.9691372760013663,
    0.9432077635022005,
    0.9100009929869515,
    0.8700620957892772,
    0.8240468259684878,
    0.7727107356944197,
    0.7168967538130225,
    0.6575213398480817,
    0.5955594337368082,
    0.5320284464313028,
    0.4679715535686972,
    0.40444056626319186,
    0.3424786601519183,
    0.2831032461869774,
    0.22728926430558022,
    0.17595317403151223,
    0.12993790421072282,
    0.08999900701304854,
    0.056792236497799485,
    0.030862723998633622,
    0.012635722014345251,
    0.00240639000148932,
];

/// The matching weights (sum 1).
pub(crate) const GL_WEIGHTS: [f64; 24] = [
    0.0061706148999936,
    0.014265694314466832,
    0.022138719408709904,
    0.02964929245771839,
    0.03667324070554015,
    0.04309508076597664,
    0.04880932605205694,
    0.05372213505798282,
    0.0577528340268628,
    0.060835236463901696,
    0.06291872817341415,
    0.06396909767337608,
    0.06396909767337608,
    0.06291872817341415,
    0.060835236463901696,
    0.0577528340268628,
    0.05372213505798282,
    0.04880932605205694,
    0.04309508076597664,
    0.03667324070554015,
    0.02964929245771839,
    0.022138719408709904,
    0.014265694314466832,
    0.0061706148999936,
];

/// Cadence up to which the sensor law is integrated by quadrature (24-point Gauss–Legendre over
/// `u`: the integrand's highest frequency is `2Δ ≤ 8π` over a unit interval, error < 1e-20),
/// and above which the closed forms are used (their terms are then within a factor ~10 of the
/// result).
const SENSOR_QUADRATURE_MAX: f64 = 2.0;

impl<T: Real> PhaseLaw<T> {
    /// The law of the rate resonance `c = p/q` (`q ∈ {1, 2}`, `p/q` in lowest terms) for a sensor
    /// incommensurate with the vibration; the phase argument is that of a gyro sample.
    ///
    /// `q = 1`: the computed rates vanish, `p = sin(φ + uΔ) − sin φ`: mean `−sin φ`, std `1/√2`
    /// for every phase and both modes. `q = 2` (Figure 8): mean 0 and
    /// `E[p²] = ½ + sin²φ (1/3 − 8/Δ²)` (interpolation) or
    /// `½ + sin²φ (13/3 + 8/Δ²) − 8 sin φ cos φ/Δ` (extrapolation), `Δ = pπ`.
    ///
    /// # Errors
    /// [`AnalyticError::NotAResonance`] unless `p ≥ 1`, `q ∈ {1, 2}` and `p/q` is in lowest terms
    /// (other rational cadences do not change the statistics: use
    /// [`super::incommensurate_std`]).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{AnalyticError, PhaseLaw};
    /// use pseudonoise::Propagation;
    /// use std::f64::consts::{FRAC_PI_4, PI};
    /// // c = 1/2, extrapolation, gyro samples at phase π/4 (sin²φ = sin φ cos φ = 1/2, Δ = π):
    /// // E[p²] = ½ + ½(13/3 + 8/π²) − 4/π, mean 0.
    /// let law = PhaseLaw::rate(1, 2, Propagation::Extrapolate)?;
    /// let m = law.at(FRAC_PI_4)?;
    /// let expected = (0.5 + 0.5 * (13.0 / 3.0 + 8.0 / (PI * PI)) - 4.0 / PI).sqrt();
    /// assert!(m.mean.abs() < 1e-15 && (m.std - expected).abs() < 1e-14);
    /// // 4/2 is the integer resonance 2/1, not a half-integer one.
    /// let not_lowest = PhaseLaw::<f64>::rate(4, 2, Propagation::Extrapolate);
    /// assert_eq!(not_lowest, Err(AnalyticError::NotAResonance { p: 4, q: 2 }));
    /// # Ok::<(), AnalyticError>(())
    /// ```
    pub fn rate(p: u64, q: u64, mode: Propagation) -> Result<Self, AnalyticError> {
        if p == 0 {
            return Err(AnalyticError::NotAResonance { p, q });
        }
        let half = T::of(0.5);
        match q {
            1 => Ok(Self {
                kind: LawKind::RateInteger,
                scale: T::one(),
                mean_sin: -T::one(),
                mean_cos: T::zero(),
                // E[p²] = ½ + sin²φ = 1 − ½ cos 2φ
                m2: [T::one(), -half, T::zero()],
            }),
            2 if p % 2 == 1 => {
                let delta = T::of(p as f64) * T::pi();
                let inv = T::one() / delta;
                let (k, e2) = match mode {
                    Propagation::Interpolate => (T::of(1.0 / 3.0) - T::of(8.0) * inv * inv, T::zero()),
                    Propagation::Extrapolate => {
                        (T::of(13.0 / 3.0) + T::of(8.0) * inv * inv, -T::of(4.0) * inv)
                    }
                    Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
                        // E[p²] = ½(1 + ∫G²) − Re J − ½ Re(e^{2iφ}(∫G² − 2J)) (docs/theory.md
                        // section 15): k = ∫G² − 2 Re J, e₂ = −Im J.
                        let (g2, j) = scheme::half_integer_integrals::<T>(mode, p);
                        (g2 - T::of(2.0) * j.re, -j.im)
                    }
                };
                // sin²φ = (1 − cos 2φ)/2, sin φ cos φ = sin 2φ / 2
                Ok(Self {
                    kind: LawKind::RateHalfInteger,
                    scale: T::one(),
                    mean_sin: T::zero(),
                    mean_cos: T::zero(),
                    m2: [half + half * k, -half * k, e2],
                })
            }
            _ => Err(AnalyticError::NotAResonance { p, q }),
        }
    }

    /// The law of a sensor resonance: sensor cadence an integer (`half_integer = false`: every
    /// measurement at the phase argument) or an odd half-integer (`true`: alternately at the
    /// argument and the argument + π), for a rate cadence `rate_cadence` incommensurate with the
    /// vibration.
    ///
    /// With `H₁ = E_u[h]`, `H₂ = E_u[h²]` and `G₂ = E_u[|h|²]` (`docs/theory.md`, "Sensor
    /// resonance"): `mean(φ) = Im(e^{iφ} H₁)` (0 for half-integers) and
    /// `E[p²](φ) = ½G₂ − ½ Re(e^{2iφ} H₂)`. For interpolation `H₁ = 1 − sinc²(Δ/2)` is real.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] naming `rate_cadence` (wrapped in
    /// [`AnalyticError::Model`]).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{analytic::PhaseLaw, Propagation};
    /// use std::f64::consts::{FRAC_PI_2, PI};
    /// // Sensor every whole period, all measurements at phase π/2 (the crest); gyro at c = 0.3.
    /// // For interpolation the mean is sin φ · (1 − sinc²(Δ/2)), Δ = 2π · 0.3.
    /// let law = PhaseLaw::sensor(0.3_f64, false, Propagation::Interpolate)?;
    /// let x = 0.3 * PI; // Δ/2
    /// let h1 = 1.0 - (x.sin() / x).powi(2);
    /// assert!((law.at(FRAC_PI_2)?.mean - h1).abs() < 1e-14);
    /// // Half-integer sensor cadence: the measurements alternate between φ and φ + π, mean 0.
    /// let alternating = PhaseLaw::sensor(0.3_f64, true, Propagation::Interpolate)?;
    /// assert!(alternating.at(FRAC_PI_2)?.mean.abs() < 1e-15);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn sensor(rate_cadence: T, half_integer: bool, mode: Propagation) -> Result<Self, AnalyticError> {
        let c = error::positive("rate_cadence", rate_cadence)?;
        let half = T::of(0.5);
        let (scale, mean_sin, mean_cos, m2) = if c <= T::of(SENSOR_QUADRATURE_MAX) {
            if !mode.is_linear() {
                let i = scheme::integrals(mode, c);
                let s = i.unscale(T::one(), i.power);
                let (mean_sin, mean_cos) = (i.h1.re, i.h1.im);
                let law = (s, mean_sin, mean_cos, [i.var, -half * i.h2.re, half * i.h2.im]);
                return Ok(Self::sensor_from(law, half_integer));
            }
            let delta = c * T::two_pi();
            let offset = match mode {
                Propagation::Interpolate => T::zero(),
                _ => T::one(),
            };
            let (mut r, mut i, mut rr, mut ii, mut ri) =
                (T::zero(), T::zero(), T::zero(), T::zero(), T::zero());
            for (&x, &w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
                let w = T::of(w);
                let (hr, hi) = h_scaled(offset + T::of(x), delta);
                r += w * hr;
                i += w * hi;
                rr += w * hr * hr;
                ii += w * hi * hi;
                ri += w * hr * hi;
            }
            // p̃ = sin φ·Re h̃ + cos φ·Im h̃ ⇒ p̃² = (R²+I²)/2 + cos 2φ (I²−R²)/2 + sin 2φ·R·I.
            (delta * delta, r, i, [half * (rr + ii), half * (ii - rr), ri])
        } else {
            let (h1r, h1i, h2r, h2i, g2) = closed_sensor_integrals(c, mode);
            (T::one(), h1r, h1i, [half * g2, -half * h2r, half * h2i])
        };
        Ok(Self::sensor_from((scale, mean_sin, mean_cos, m2), half_integer))
    }

    /// The sensor law from `(scale, Re H₁, Im H₁, [½G₂, −½ Re H₂, ½ Im H₂])`.
    fn sensor_from(law: (T, T, T, [T; 3]), half_integer: bool) -> Self {
        let (scale, mean_sin, mean_cos, m2) = law;
        let (kind, mean_sin, mean_cos) = if half_integer {
            (LawKind::SensorHalfInteger, T::zero(), T::zero())
        } else {
            (LawKind::SensorInteger, mean_sin, mean_cos)
        };
        Self { kind, scale, mean_sin, mean_cos, m2 }
    }

    /// [`PhaseLaw::rate`] when the measured term lags the interpolated one by the phase `alpha`
    /// (radians; a gyro delay `D_g` and a sensor delay `D_s` give `α = ω(D_g − D_s)`), `φ` being
    /// the phase of the vibration the older gyro sample carries (`docs/theory.md`, "Declared
    /// sensor errors"). The integer law does not depend on `α`; the half-integer one has
    /// `E[p²] = ½(1 + ∫G²) − Re(e^{iα}J) − ½ Re(e^{2iφ}(∫G² − 2e^{iα}J))` with `G = 1 − 2u`
    /// and `J = ∫G e^{iuδ} du`.
    pub(crate) fn rate_shifted(p: u64, q: u64, mode: Propagation, alpha: T) -> Result<Self, AnalyticError> {
        let law = Self::rate(p, q, mode)?;
        if alpha == T::zero() || q == 1 {
            return Ok(law);
        }
        let half = T::of(0.5);
        let two = T::of(2.0);
        let inv = T::one() / (T::of(p as f64) * T::pi());
        // ∫G² and J over the positions u of the mode (e^{iδ} = −1 at a half-integer cadence).
        let (g2, jr, ji) = match mode {
            Propagation::Interpolate => (T::of(1.0 / 3.0), T::of(4.0) * inv * inv, T::zero()),
            Propagation::Extrapolate => (T::of(13.0 / 3.0), -T::of(4.0) * inv * inv, T::of(4.0) * inv),
            Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
                let (g2, j) = scheme::half_integer_integrals::<T>(mode, p);
                (g2, j.re, j.im)
            }
        };
        let (sa, ca) = (alpha.sin(), alpha.cos());
        let (er, ei) = (ca * jr - sa * ji, ca * ji + sa * jr);
        let (zr, zi) = (g2 - two * er, -two * ei);
        Ok(Self { m2: [half * (T::one() + g2) - er, -half * zr, half * zi], ..law })
    }

    /// [`PhaseLaw::sensor`] when the measured term lags the interpolated one by the phase
    /// `alpha` (radians), `φ` being the phase of the vibration the measurement carries: the
    /// rotated response becomes `h_α = (1 − e^{−iα}) + e^{−iα} h` (`docs/theory.md`, "Declared
    /// sensor errors"), whose moments follow from those of `h`.
    pub(crate) fn sensor_shifted(
        rate_cadence: T,
        half_integer: bool,
        mode: Propagation,
        alpha: T,
    ) -> Result<Self, AnalyticError> {
        if alpha == T::zero() {
            return Self::sensor(rate_cadence, half_integer, mode);
        }
        // The integer law keeps the mean of h, which the shifted second moments need.
        let law = Self::sensor(rate_cadence, false, mode)?;
        let (s, half, two) = (law.scale, T::of(0.5), T::of(2.0));
        let s2 = s * s;
        let m1 = (law.mean_sin * s, law.mean_cos * s); // ∫h
        let m2 = (-two * law.m2[1] * s2, two * law.m2[2] * s2); // ∫h²
        let n = two * law.m2[0] * s2; // ∫|h|²
        let mul = |x: (T, T), y: (T, T)| (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0);
        let h = (alpha * half).sin();
        let omc = two * h * h;
        let (sa, ca) = (alpha.sin(), T::one() - omc);
        let a = (omc, sa); // 1 − e^{−iα}
        let b = (ca, -sa); // e^{−iα}
        let bm1 = mul(b, m1);
        let m1a = (a.0 + bm1.0, a.1 + bm1.1);
        let aa = mul(a, a);
        let abm1 = mul(a, bm1);
        let bbm2 = mul(mul(b, b), m2);
        let m2a = (aa.0 + two * abm1.0 + bbm2.0, aa.1 + two * abm1.1 + bbm2.1);
        // Re(conj(a)·b·m1)
        let cross = a.0 * bm1.0 + a.1 * bm1.1;
        let na = a.0 * a.0 + a.1 * a.1 + two * cross + n;
        let (kind, mean_sin, mean_cos) = if half_integer {
            (LawKind::SensorHalfInteger, T::zero(), T::zero())
        } else {
            (LawKind::SensorInteger, m1a.0, m1a.1)
        };
        Ok(Self { kind, scale: T::one(), mean_sin, mean_cos, m2: [half * na, -half * m2a.0, half * m2a.1] })
    }

    /// Which resonance this law describes.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{analytic::{LawKind, PhaseLaw}, Propagation};
    /// let law = PhaseLaw::<f64>::rate(1, 2, Propagation::Interpolate)?; // the paper's Figure 8
    /// assert_eq!(law.kind(), LawKind::RateHalfInteger);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn kind(&self) -> LawKind {
        self.kind
    }

    /// Mean and std at the phase `phase` (rad).
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming `phase` (wrapped in [`AnalyticError::Model`]) for a NaN or
    /// infinite phase, whose sine is undefined.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::PhaseLaw;
    /// use pseudonoise::*;
    /// use std::f64::consts::PI;
    /// // Figure 8 at gyro phase π/3 (gyro every half period from t = 1/6), against the engine.
    /// let law = PhaseLaw::rate(1, 2, Propagation::Interpolate)?;
    /// let predicted = law.at(PI / 3.0)?;
    /// // E[p²] = ½ + sin²φ (1/3 − 8/Δ²), Δ = π, mean 0.
    /// assert!((predicted.std - (0.5 + 0.75 * (1.0 / 3.0 - 8.0 / (PI * PI))).sqrt()).abs() < 1e-14);
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let gyro = Gyro::ideal(Schedule::new(1.0 / 6.0, 0.5)?);
    /// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
    /// let s = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(100_000))?.summary();
    /// // 10⁵ measurements (7310 periods): sample moments within 0.1% of the long-run ones.
    /// assert!((s.std().unwrap_or(0.0) / predicted.std - 1.0).abs() < 1e-3);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn at(&self, phase: T) -> Result<Moments<T>, AnalyticError> {
        let phase = error::finite("phase", phase)?;
        let (s, c) = (phase.sin(), phase.cos());
        // sin 2φ, cos 2φ from sin φ, cos φ: `phase + phase` overflows for |φ| > MAX/2.
        let (s2, c2) = (T::of(2.0) * s * c, (c - s) * (c + s));
        Ok(self.combine(s, c, s2, c2))
    }

    /// Mean and std over measurements whose phase argument drifts uniformly from `from` to `to`
    /// (rad): the moments are averaged over the drift, then combined (a near resonance seen over a
    /// data span). Equal to [`at`](Self::at) when `from == to`. A drift beyond the float range
    /// (an infinite end, or ends whose difference overflows) averages the phase away: the moments
    /// of a uniformly distributed phase.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming `from` or `to` (wrapped in [`AnalyticError::Model`]) for a NaN
    /// end.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::analytic::{PhaseLaw, incommensurate_std};
    /// use pseudonoise::Propagation;
    /// use std::f64::consts::PI;
    /// let law = PhaseLaw::rate(1, 2, Propagation::Interpolate)?;
    /// assert_eq!(law.averaged(0.3_f64, 0.3), law.at(0.3));
    /// // A drift through a whole cycle of the phase (π for q = 2) gives the incommensurate value
    /// // (the q = 2 law averaged over φ is 2/3 − 4/π², the closed form at c = 1/2).
    /// let whole = law.averaged(0.0, PI)?;
    /// assert!((whole.std - incommensurate_std(0.5, Propagation::Interpolate)?).abs() < 1e-12);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub fn averaged(&self, from: T, to: T) -> Result<Moments<T>, AnalyticError> {
        for (parameter, value) in [("from", from), ("to", to)] {
            if value.as_f64().is_nan() {
                return Err(Error::NonFinite { parameter, value: value.as_f64() }.into());
            }
        }
        let half = T::of(0.5);
        let mid = from * half + to * half;
        let width = to - from;
        if !width.finite() {
            // A drift beyond the float range (an infinite end, or finite ends whose difference
            // overflows) averages the phase terms away (sinc → 0).
            return Ok(self.combine(T::zero(), T::zero(), T::zero(), T::zero()));
        }
        let k1 = sinc(width * half);
        let k2 = sinc(width);
        let (s, c) = (mid.sin(), mid.cos());
        Ok(self.combine(s * k1, c * k1, T::of(2.0) * s * c * k2, (c - s) * (c + s) * k2))
    }

    #[inline]
    fn combine(&self, s: T, c: T, s2: T, c2: T) -> Moments<T> {
        let mean = self.mean_sin * s + self.mean_cos * c;
        let m2 = self.m2[0] + self.m2[1] * c2 + self.m2[2] * s2;
        let var = (m2 - mean * mean).max(T::zero());
        Moments { mean: self.scale * mean, std: self.scale * var.sqrt() }
    }
}

/// `(Re H₁, Im H₁, Re H₂, Im H₂, G₂)` in closed form (sympy, checked against quadrature in the
/// tests), for `c > SENSOR_QUADRATURE_MAX`; angles reduced modulo 2π before use.
fn closed_sensor_integrals<T: Real>(c: T, mode: Propagation) -> (T, T, T, T, T) {
    let (theta, d) = reduced_angle(c);
    let s1 = theta.sin();
    let c1 = theta.cos();
    let h = (theta * T::of(0.5)).sin();
    let omc = T::of(2.0) * h * h;
    let (s2, c2) = ((theta + theta).sin(), (theta + theta).cos());
    let three = theta * T::of(3.0);
    let (s3, c3) = (three.sin(), three.cos());
    let four = theta * T::of(4.0);
    let s4 = four.sin();
    let inv = T::one() / d;
    let (two, three_, four_, six, eight) = (T::of(2.0), T::of(3.0), T::of(4.0), T::of(6.0), T::of(8.0));
    match mode {
        // Only the linear modes come here (`PhaseLaw::sensor`); the general route for the others.
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            let i = scheme::integrals(mode, c);
            let u = |x: T, k: i32| i.unscale(x, k);
            let p = i.power;
            (u(i.h1.re, p), u(i.h1.im, p), u(i.h2.re, 2 * p), u(i.h2.im, 2 * p), u(T::of(2.0) * i.var, 2 * p))
        }
        Propagation::Interpolate => {
            let h1r = T::one() - two * omc * inv * inv;
            let h2r = T::one() - three_ * omc * inv * inv + s1 * omc * inv * inv * inv;
            let g2 = (T::of(5.0) + c1) / three_ - four_ * omc * inv * inv;
            (h1r, T::zero(), h2r, T::zero(), g2)
        }
        Propagation::Extrapolate => {
            let h1r = T::one() - two * omc * s1 * inv - two * c1 * omc * inv * inv;
            // (s1 − Δ c1)/Δ², written so that Δ = ∞ (cadence near the float maximum) gives 0.
            let h1i = two * omc * (s1 * inv - c1) * inv;
            let sin4 = s1 * s1 * s1 * s1;
            // (4Δ³ + 2Δ²(−8s1 + 8s2 − 4s3 + s4) + 2Δ(8 sin⁴ − 7c1 + 10c2 − 3c3) − 2s1 + 2s3 − s4)/(4Δ³)
            let h2r = T::one()
                + (two * (-eight * s1 + eight * s2 - four_ * s3 + s4)) * inv / four_
                + (two * (eight * sin4 - T::of(7.0) * c1 + T::of(10.0) * c2 - three_ * c3)) * inv * inv
                    / four_
                + (-two * s1 + two * s3 - s4) * inv * inv * inv / four_;
            // (4Δ²(2 sin⁴ − 2c1 + 3c2 − c3) + Δ(7s1 − 6s2 + 3s3 − s4) − 4 sin⁴ − c1 − 2c2 + c3 + 2)/(2Δ³)
            let h2i = (four_ * (two * sin4 - two * c1 + three_ * c2 - c3)) * inv / two
                + (T::of(7.0) * s1 - six * s2 + three_ * s3 - s4) * inv * inv / two
                + (-four_ * sin4 - c1 - two * c2 + c3 + two) * inv * inv * inv / two;
            let g2 = (T::of(11.0) - T::of(5.0) * c1) / three_
                - four_ * omc * s1 * inv
                - four_ * c1 * omc * inv * inv;
            (h1r, h1i, h2r, h2i, g2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Propagation::{Extrapolate, Interpolate};

    #[test]
    fn sensor_closed_forms_match_quadrature_at_the_switch() {
        // Both evaluations are valid around c = 2; they must agree to rounding there. Direct
        // composite quadrature (600 Gauss–Legendre panels) as a third, independent route.
        for mode in [Interpolate, Extrapolate] {
            for &c in &[2.0_f64, 2.3, 3.7] {
                let closed = closed_sensor_integrals(c, mode);
                let d = c * core::f64::consts::TAU;
                let off = if mode == Interpolate { 0.0 } else { 1.0 };
                let (mut r, mut i, mut rr, mut ii, mut ri) = (0.0, 0.0, 0.0, 0.0, 0.0);
                let panels = 600;
                for k in 0..panels {
                    for (&x, &w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
                        let u = off + (k as f64 + x) / panels as f64;
                        let w = w / panels as f64;
                        let (hr, hi) = h_scaled(u, d);
                        let (hr, hi) = (hr * d * d, hi * d * d);
                        r += w * hr;
                        i += w * hi;
                        rr += w * hr * hr;
                        ii += w * hi * hi;
                        ri += w * hr * hi;
                    }
                }
                let quad = (r, i, rr - ii, 2.0 * ri, rr + ii);
                let pairs = [
                    (closed.0, quad.0),
                    (closed.1, quad.1),
                    (closed.2, quad.2),
                    (closed.3, quad.3),
                    (closed.4, quad.4),
                ];
                for (n, (a, b)) in pairs.iter().enumerate() {
                    assert!((a - b).abs() < 1e-11, "{mode:?} c={c} term {n}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn sensor_law_is_continuous_at_the_quadrature_switch() {
        for mode in [Interpolate, Extrapolate] {
            let below = PhaseLaw::sensor(SENSOR_QUADRATURE_MAX * (1.0 - 1e-12), false, mode).unwrap();
            let above = PhaseLaw::sensor(SENSOR_QUADRATURE_MAX * (1.0 + 1e-12), false, mode).unwrap();
            for k in 0..12 {
                let phi = k as f64 * 0.5;
                let (a, b) = (below.at(phi).unwrap(), above.at(phi).unwrap());
                assert!((a.mean - b.mean).abs() < 1e-11 && (a.std - b.std).abs() < 1e-11, "{mode:?} {phi}");
            }
        }
    }

    #[test]
    fn averaged_over_a_full_cycle_has_no_phase_dependence() {
        let law = PhaseLaw::<f64>::rate(1, 1, Interpolate).unwrap();
        let m = law.averaged(0.3, 0.3 + core::f64::consts::TAU).unwrap();
        // Mean −sin φ averages to 0, E[p²] = ½ + sin²φ averages to 1: std 1.
        assert!(m.mean.abs() < 1e-15 && (m.std - 1.0).abs() < 1e-15);
    }
}
