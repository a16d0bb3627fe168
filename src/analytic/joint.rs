//! Joint resonances of vibration, gyro and sensor, and the closed form of the statistics over a
//! finite number of measurements (`docs/theory.md`, "Joint resonances and finite spans").
//!
//! The pseudonoise of measurement `n` is `p_n = Im(e^{iφ_n} h(u_n))` (section 5 of the theory):
//! it depends on the vibration phase `φ_n` the measurement carries and on its position
//! `u_n = o + x_n` between the gyro samples used (`o = 0` interpolating, `1` extrapolating,
//! `x_n = frac(x_0 + n·r)` with `r` the sensor/gyro interval ratio). Expanding `h`, `h²` and
//! `|h|²` in Fourier series of `x` turns every sum over `n = 0 … N−1` into a sum of geometric
//! series in `n`, each with a closed form (a Dirichlet kernel): the statistics of any finite span,
//! without evaluating a single measurement. The terms whose frequency per measurement,
//! `j·s + K·r` (`j` a harmonic of the vibration, `K` of the gyro grid, `s` the sensor cadence),
//! is close to an integer `m` are the joint resonances `j·f + K·f_g ≈ m·f_s`.

use super::closed_form::shifted_variance;
use super::complex::Cx;
use super::error::AnalyticError;
use super::predict::position;
use super::resonance::{EXACT_DRIFT, NEAR_DRIFT_PER_SAMPLE, Verdict, rational};
use crate::error;
use crate::propagation::Propagation;
use crate::real::Real;
use crate::sensor::{AttitudeSensor, RateSensor, Schedule};
use crate::time::two_prod;
use crate::vibration::Sinusoid;

/// Largest gyro harmonic `|K|` (about each of the centres `m·round(c)`) the finite-span sums
/// include: 2¹³. The Fourier coefficients of the extrapolating kernel, which jumps at the gyro
/// samples, decay as `1/K`; the truncation then misplaces the measurements within about `1/K` of
/// a gyro sample, a relative error of order `10⁻⁴` of the variance (measured against the engine
/// in `tests/joint_resonance.rs`).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{CountMethod, FOURIER_TERMS, predict_count};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // An irrational sensor/gyro ratio: the Fourier route, with this many harmonics.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.0, 0.3 * 2f64.sqrt())?, Schedule::new(0.0, 0.1 * 3f64.sqrt())?);
/// let p = predict_count(&v, &gyro, &sensor, Propagation::Interpolate, 100)?;
/// assert_eq!(p.method, CountMethod::Fourier { terms: FOURIER_TERMS });
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const FOURIER_TERMS: i64 = 1 << 13;

/// Smallest relative size of a joint term, as a fraction of the incommensurate variance, that the
/// classifier reports: 1% (a term of that size moves the std by up to 0.5% over a span shorter
/// than its beat).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{JOINT_MIN_AMPLITUDE, joint_resonance};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // A reported relation can move the std by at least half the threshold.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.1, 0.5)?, Schedule::new(0.0, 0.1 * 3f64.sqrt())?);
/// let j = joint_resonance(&v, &gyro, &sensor, Propagation::Interpolate, None)?;
/// assert!(j.amplitude() >= 0.5 * JOINT_MIN_AMPLITUDE);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const JOINT_MIN_AMPLITUDE: f64 = 0.01;

/// Largest number of gyro positions `Q` (sensor/gyro interval ratio `P/Q`) summed position by
/// position instead of by Fourier series.
const LOCK_MAX: u64 = 4096;

/// Gyro harmonics about each centre the classifier examines.
const CLASSIFY_TERMS: i64 = 256;

/// Smallest incommensurate pseudonoise std (per unit amplitude) for which [`predict_count`] sums
/// Fourier series: 2·10⁻⁵. The series' terms are of order 1 and cancel to the variance, of order
/// `(2πc)⁴` at small rate cadence `c`; summing `2·FOURIER_TERMS` of them leaves a rounding of
/// about `10⁻¹⁶·√(2·FOURIER_TERMS)` absolute, 3·10⁻⁵ of a variance of `(2·10⁻⁵)²` (measured:
/// 4.6·10⁻⁴ at std 5·10⁻⁶). With the delay's phase lag the std is larger and the limit is
/// rarely reached; a gyro–sensor lock ([`CountMethod::Lock`]) evaluates the kernel without
/// cancellation and has no such limit.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{AnalyticError, FINITE_SPAN_MIN_STD, predict_count};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // c = √2·10⁻⁴ interpolating: std ≈ (2πc)²/√240 ≈ 5e-8, below the limit (and s/c irrational).
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.0, 1e-4 * 2f64.sqrt())?, Schedule::new(0.0, 0.7)?);
/// match predict_count(&v, &gyro, &sensor, Propagation::Interpolate, 10) {
///     Err(AnalyticError::BelowFiniteSpanPrecision { std, min }) => {
///         assert!(std < min && min == FINITE_SPAN_MIN_STD)
///     }
///     other => panic!("expected a refusal, got {other:?}"),
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub const FINITE_SPAN_MIN_STD: f64 = 2e-5;

/// Smallest incommensurate std (per unit amplitude) for which [`joint_resonance`] classifies:
/// 10⁻⁷; the relative sizes of the terms are then still good to 10⁻².
///
/// # Example
/// ```
/// use pseudonoise::analytic::{JOINT_MIN_STD, incommensurate_std};
/// use pseudonoise::Propagation;
/// // Interpolating, reached near c = 2·10⁻⁴ (std ≈ (2πc)²/√240).
/// assert!(incommensurate_std(1e-4_f64, Propagation::Interpolate)? < JOINT_MIN_STD);
/// assert!(incommensurate_std(3e-4_f64, Propagation::Interpolate)? > JOINT_MIN_STD);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub const JOINT_MIN_STD: f64 = 1e-7;

/// A relation `j·f + K·f_g ≈ m·f_s` between the vibration frequency `f`, the gyro rate `f_g` and
/// the sensor rate `f_s`, i.e. `j·s + K·s/c ≈ m` with the cadences `c` (gyro) and `s` (sensor).
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Relation, Window, joint_resonance};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // Gyro every half vibration period: the gyro phase repeats (c = 1/2), which is the relation
/// // 2·f − 1·f_g = 0·f_s whatever the sensor.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.1, 0.5)?, Schedule::new(0.0, 0.1 * 3f64.sqrt())?);
/// let j = joint_resonance(&v, &gyro, &sensor, Propagation::Interpolate, None)?;
/// assert_eq!(j.relation(), Some(Relation { vibration: 2, gyro: -1, sensor: 0 }));
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Relation {
    /// Harmonic `j` of the vibration: 0 (the gyro–sensor lock), 1 (the mean) or 2 (the variance).
    pub vibration: u8,
    /// Harmonic `K` of the gyro grid.
    pub gyro: i64,
    /// The integer `m` the combination is close to (a harmonic of the sensor rate).
    pub sensor: i64,
}

/// The classification of the three clocks together: the joint term that changes the statistics
/// most over the span, its detuning, beat period and expected effect.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Verdict, joint_resonance};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // Figure 9's set 1 in vibration periods: a 2 s tracker against a π/3 Hz vibration
/// // (s = 2π/3) and a gyro at c = 10^-0.9, extrapolating; 3 hours are 5400 measurements.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Schedule::new(0.0, 10f64.powf(-0.9))?;
/// let sensor = Schedule::new(0.0, 2.0 * std::f64::consts::PI / 3.0)?;
/// let j = joint_resonance(&v, &gyro, &sensor, Propagation::Extrapolate, Some(5400))?;
/// assert_eq!(j.verdict(), Verdict::Near);
/// let r = j.relation().ok_or("a relation")?;
/// // 0·f + 11·f_g ≈ 183·f_s: 11 tracker intervals last almost exactly 183 gyro intervals.
/// assert_eq!((r.vibration, r.gyro, r.sensor), (0, 11, 183));
/// assert!(j.beat_cycles().ok_or("a beat")? > 5000.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct JointResonance<T> {
    relation: Option<Relation>,
    detuning: T,
    resolution: T,
    sensor_cadence: T,
    amplitude: T,
    effect: T,
    shift: T,
    verdict: Verdict,
}

impl<T: Real> JointResonance<T> {
    /// The relation found; `None` when no joint term of at least [`JOINT_MIN_AMPLITUDE`] has a
    /// beat of 100 measurements or more (verdict [`Verdict::None`]).
    pub fn relation(&self) -> Option<Relation> {
        self.relation
    }
    /// Detuning `j·s + K·r − m` in cycles per measurement, as computed (0 without a relation).
    pub fn detuning(&self) -> T {
        self.detuning
    }
    /// Beat period in measurements, `1/|detuning|`; `None` without a relation. For a relation
    /// exact to rounding (detuning within 8 ulps of `j·s + K·r`) it is the lower bound
    /// `1/(8 ulps)`: the cadences, known to rounding, fix the beat no better.
    pub fn beat_measurements(&self) -> Option<T> {
        self.relation.map(|_| T::one() / self.detuning.abs().max(self.resolution))
    }
    /// Beat period in vibration periods, `s/|detuning|`; `None` without a relation (bounded as
    /// [`Self::beat_measurements`]).
    pub fn beat_cycles(&self) -> Option<T> {
        self.beat_measurements().map(|b| b * self.sensor_cadence)
    }
    /// The most the term can change the std, relative (half its amplitude relative to the
    /// incommensurate variance): what a span much shorter than the beat sees at the worst phase.
    pub fn amplitude(&self) -> T {
        self.amplitude
    }
    /// The expected size of the effect on the std over the span classified, relative: the
    /// amplitude times the Dirichlet kernel `|sin(πNε)/(N sin(πε))|` of the span's `N`
    /// measurements (0 for an unbounded span unless the relation is exact).
    pub fn effect(&self) -> T {
        self.effect
    }
    /// The term's own signed change of the std over the span, relative (half its change of the
    /// mean square over the incommensurate variance, at the actual phases): the leading-order
    /// finite-span correction this relation causes. For an unbounded span 0 unless exact.
    pub fn shift(&self) -> T {
        self.shift
    }
    /// Exact (detuning within rounding, or drifting by at most [`EXACT_DRIFT`] of a beat over the
    /// span), near (a beat of at least `1/`[`NEAR_DRIFT_PER_SAMPLE`] measurements), or none.
    pub fn verdict(&self) -> Verdict {
        self.verdict
    }
}

/// How [`predict_count`] summed the measurements.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{CountMethod, predict_count};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // Sensor interval 2.5 gyro intervals: two positions, summed one by one.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.0, 0.37)?, Schedule::new(0.01, 0.925)?);
/// let p = predict_count(&v, &gyro, &sensor, Propagation::Extrapolate, 777)?;
/// assert_eq!(p.method, CountMethod::Lock { positions: 2 });
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum CountMethod {
    /// Fourier series in the gyro position, each summed over the span in closed form.
    Fourier {
        /// Gyro harmonics kept about each centre.
        terms: i64,
    },
    /// Sensor/gyro interval ratio a rational `P/Q`: the measurements sit at `Q` positions, each
    /// summed over the span in closed form.
    Lock {
        /// Number of positions `Q`.
        positions: u64,
    },
}

/// Statistics of the pseudonoise over the first `count` measurements of a sensor, in closed form
/// ([`predict_count`]).
///
/// # Example
/// ```
/// use pseudonoise::analytic::predict_count;
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // One measurement: its pseudonoise is the mean, the std (with N − 1) is 0, the RMS |p|.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let (gyro, sensor) = (Schedule::new(0.0, 0.37)?, Schedule::new(0.1, 0.61)?);
/// let p = predict_count(&v, &gyro, &sensor, Propagation::Interpolate, 1)?;
/// assert_eq!((p.count, p.std), (1, 0.0));
/// assert!((p.rms - p.mean.abs()).abs() < 1e-7);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
#[non_exhaustive]
pub struct CountPrediction<T> {
    /// Number of measurements.
    pub count: u64,
    /// Mean pseudonoise over them.
    pub mean: T,
    /// Standard deviation about the mean with `count − 1` (0 for one measurement).
    pub std: T,
    /// Root mean square about zero.
    pub rms: T,
    /// The joint resonance over the span.
    pub joint: JointResonance<T>,
    /// How the sums were formed.
    pub method: CountMethod,
}

/// `x·y` reduced modulo 1 (to `[−½, ½]`), from the error-free product.
fn frac_prod<T: Real>(x: T, y: T) -> T {
    let (p, e) = two_prod(x, y);
    (p - p.round()) + e
}

/// `∫₀¹ x^d e^{iλx} dx` for `d ≤ 2`, given `e = e^{iλ}` (exact for huge `λ`).
fn moment<T: Real>(d: u8, lambda: T, e: Cx<T>) -> Cx<T> {
    if lambda.abs() < T::one() {
        // Σ (iλ)^n / (n! (n + d + 1)): 26 terms leave less than 1/26! of the first.
        let mut term = Cx::real(T::one());
        let mut sum = Cx::zero();
        for n in 0..26u32 {
            sum = sum.add(term.scale(T::one() / T::of(f64::from(n) + f64::from(d) + 1.0)));
            term = term.mul(Cx::new(T::zero(), lambda)).scale(T::one() / T::of(f64::from(n) + 1.0));
        }
        return sum;
    }
    let i0 = e.sub(Cx::real(T::one())).div_i(lambda);
    if d == 0 {
        return i0;
    }
    let i1 = e.sub(i0).div_i(lambda);
    if d == 1 {
        return i1;
    }
    e.sub(i1.scale(T::of(2.0))).div_i(lambda)
}

/// `Σ_{n=0}^{N−1} e^{2πinz}` in closed form.
fn dirichlet<T: Real>(z: T, n: T) -> Cx<T> {
    let z = z - z.round();
    let s = (T::pi() * z).sin();
    if s == T::zero() {
        return Cx::real(n);
    }
    // sin(πNz) and the phase π(N−1)z with Nz reduced modulo 2 (error-free product).
    let mod2 = |k: T| {
        let (p, e) = two_prod(k, z);
        let two = T::of(2.0);
        (p - two * (p / two).round()) + e
    };
    let mag = (T::pi() * mod2(n)).sin() / s;
    Cx::cis(T::pi() * mod2(n - T::one())).scale(mag)
}

/// One term `coef · x^d · e^{i·m·Δ·x}` of a function of the position `x ∈ [0, 1)`.
#[derive(Clone, Copy)]
struct Term<T> {
    coef: Cx<T>,
    m: i64,
    d: u8,
}

/// The measurement-independent quantities of one tone, gyro, sensor and mode.
struct Setup<T> {
    /// Rate cadence `c`, sensor cadence `s`, interval ratio `r = s/c`.
    c: T,
    s: T,
    r: T,
    /// Phase lag of the delays, `ω(D_g − D_s)`.
    alpha: T,
    /// Position of measurement 0 between the gyro samples, `x₀ ∈ [0, 1]`.
    x0: T,
    /// Vibration phase carried by measurement 0.
    phi0: T,
    /// `o`: 0 interpolating, 1 extrapolating.
    offset: T,
    /// `round(c)`, and `e^{i·2π(c − round(c))}`.
    chat: i64,
    nu: T,
    /// `h = 1 − β(A + Bx)e^{−iΔx}`.
    h: [Term<T>; 3],
    abs2: [Term<T>; 5],
    sq: [Term<T>; 6],
    weight: [Term<T>; 3],
}

impl<T: Real> Setup<T> {
    fn new(c: T, s: T, r: T, x0: T, phi0: T, alpha: T, mode: Propagation) -> Self {
        // `setup` admits the two straight-line schemes only.
        let offset = if mode.interpolates() { T::zero() } else { T::one() };
        let chat = c.round();
        let nu = (c - chat) * T::two_pi();
        let e = Cx::cis(nu); // e^{iΔ}
        let one = Cx::real(T::one());
        // A = (1 − o)e^{−ioΔ} + o e^{i(1−o)Δ}, B = e^{i(1−o)Δ} − e^{−ioΔ}.
        let (a, b) = if mode.interpolates() { (one, e.sub(one)) } else { (one, one.sub(e.conj())) };
        let beta = Cx::cis(-alpha);
        let ba = beta.mul(a);
        let bb = beta.mul(b);
        let t = |coef: Cx<T>, m: i64, d: u8| Term { coef, m, d };
        let neg = |z: Cx<T>| z.scale(-T::one());
        let two = T::of(2.0);
        let h = [t(one, 0, 0), t(neg(ba), -1, 0), t(neg(bb), -1, 1)];
        // |h|² = 1 + |A + Bx|² − 2 Re(βw): the βw terms here, doubled and their real part taken.
        let abs2 = [
            t(Cx::real(T::one() + a.norm2()), 0, 0),
            t(Cx::real(two * a.mul(b.conj()).re), 0, 1),
            t(Cx::real(b.norm2()), 0, 2),
            t(neg(ba).scale(two), -1, 0),
            t(neg(bb).scale(two), -1, 1),
        ];
        let b2 = beta.mul(beta);
        let sq = [
            t(one, 0, 0),
            t(neg(ba).scale(two), -1, 0),
            t(neg(bb).scale(two), -1, 1),
            t(b2.mul(a.mul(a)), -2, 0),
            t(b2.mul(a.mul(b)).scale(two), -2, 1),
            t(b2.mul(b.mul(b)), -2, 2),
        ];
        // (1 − u)² + u² with u = o + x.
        let w0 = (T::one() - offset) * (T::one() - offset) + offset * offset;
        let weight = [
            t(Cx::real(w0), 0, 0),
            t(Cx::real(two * (two * offset - T::one())), 0, 1),
            t(Cx::real(two), 0, 2),
        ];
        let chat_i = chat.as_f64().clamp(-9.0e15, 9.0e15) as i64;
        Self { c, s, r, alpha, x0, phi0, offset, chat: chat_i, nu, h, abs2, sq, weight }
    }

    /// The Fourier coefficient of the terms at total gyro harmonic `k_total`.
    fn coefficient(&self, terms: &[Term<T>], k_total: i64) -> Cx<T> {
        let mut sum = Cx::zero();
        for t in terms {
            let k = k_total - t.m * self.chat;
            let mnu = T::of(t.m as f64) * self.nu;
            let lambda = mnu - T::two_pi() * T::of(k as f64);
            sum = sum.add(t.coef.mul(moment(t.d, lambda, Cx::cis(mnu))));
        }
        sum
    }

    /// The value of the terms at `x ∈ [0, 1]`.
    fn value(&self, terms: &[Term<T>], x: T) -> Cx<T> {
        let cx = frac_prod(self.c, x);
        let mut sum = Cx::zero();
        for t in terms {
            let p = match t.d {
                0 => T::one(),
                1 => x,
                _ => x * x,
            };
            sum = sum.add(t.coef.mul(Cx::turn(T::of(t.m as f64) * cx)).scale(p));
        }
        sum
    }

    /// `Σ_{n<N} e^{2πi·j·s·n} F(x_n)` by Fourier series (without the factor `e^{ijφ₀}`).
    fn fourier_sum(&self, terms: &[Term<T>], j: u8, n: T) -> Cx<T> {
        let js = frac_prod(T::of(f64::from(j)), self.s);
        let mut sum = Cx::zero();
        for t in terms {
            let mnu = T::of(t.m as f64) * self.nu;
            let e = Cx::cis(mnu);
            let centre = t.m * self.chat;
            for k in -FOURIER_TERMS..=FOURIER_TERMS {
                let kt = T::of((k + centre) as f64);
                let lambda = mnu - T::two_pi() * T::of(k as f64);
                let coef = t.coef.mul(moment(t.d, lambda, e));
                let phase = Cx::turn(frac_prod(kt, self.x0));
                let z = js + frac_prod(kt, self.r);
                sum = sum.add(coef.mul(phase).mul(dirichlet(z, n)));
            }
        }
        sum
    }
}

/// The rate cadence, sensor cadence and setup of one tone with the two schedules.
fn setup<T: Real>(
    tone: &Sinusoid<T>,
    gyro: &Schedule<T>,
    sensor: &Schedule<T>,
    mode: Propagation,
    delays: (T, T),
) -> Result<Setup<T>, AnalyticError> {
    if !mode.is_linear() {
        // The Fourier series of docs/theory.md §14 are those of the straight-line kernels.
        return Err(error::Error::UnsupportedPropagation {
            mode,
            context: "the joint-resonance closed form",
        }
        .into());
    }
    if gyro.tag_resolution().is_some() || sensor.tag_resolution().is_some() {
        // Rounded tags break the arithmetic progression of the positions.
        return Err(AnalyticError::NeedsSensorSimulation {
            reason: "rounded time tags (with_tag_resolution) have no finite-span closed form",
        });
    }
    let c = tone.cadence_unchecked(gyro.interval());
    let s = tone.cadence_unchecked(sensor.interval());
    let r = sensor.interval() / gyro.interval();
    // Beyond 10¹² the gyro harmonics `m·round(c)` and the products `K·r` leave the range where
    // their reduction modulo 1 is exact enough.
    for (parameter, value) in [("rate cadence", c), ("sensor/gyro interval ratio", r)] {
        let v = value.as_f64();
        if !(v.is_finite() && v <= 1e12) {
            return Err(error::Error::OutOfRange { parameter, value: v, min: 0.0, max: 1e12 }.into());
        }
    }
    let x0 = position(gyro, mode, sensor.tag(0)) - if mode.interpolates() { T::zero() } else { T::one() };
    let phi0 = tone.phase_at(sensor.tag(0).offset(-delays.1));
    let lag = (delays.0 - delays.1) * tone.frequency();
    let alpha = if lag == T::zero() || !lag.finite() { T::zero() } else { (lag - lag.round()) * T::two_pi() };
    Ok(Setup::new(c, s, r, x0, phi0, alpha, mode))
}

/// Classifies the joint near-commensurability of `tone`, the gyro and the sensor (their schedules,
/// and the phase lag of their declared delays) for `count` measurements (`None`: an unbounded
/// record).
///
/// Every term `j·f + K·f_g ≈ m·f_s` (`j ∈ {0, 1, 2}`, `|K − m'·round(c)| ≤ 256` about the
/// centres `m' ∈ {−2, −1, 0, 1}`) whose relative size is at least [`JOINT_MIN_AMPLITUDE`] and
/// whose beat lasts at least `1/`[`NEAR_DRIFT_PER_SAMPLE`] measurements is a candidate; the one
/// with the largest expected effect over the span is reported (`docs/theory.md`, "Joint
/// resonances and finite spans"). This includes the rate and sensor resonances of
/// [`classify`](super::classify) and the gyro–sensor lock as special relations.
///
/// # Errors
/// [`AnalyticError::BelowFiniteSpanPrecision`] for an incommensurate std below [`JOINT_MIN_STD`];
/// [`AnalyticError::Model`] for cadences or an interval ratio beyond 10¹²;
/// [`AnalyticError::NeedsSensorSimulation`] for schedules with rounded tags.
///
/// # Example
/// ```
/// use pseudonoise::analytic::{Verdict, joint_resonance};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// let v = Sinusoid::unit(0.0_f64)?;
/// // c = 0.3√2, s = 0.1√3: no low-order relation has a long beat.
/// let gyro = Schedule::new(0.0, 0.3 * 2f64.sqrt())?;
/// let sensor = Schedule::new(0.0, 0.1 * 3f64.sqrt())?;
/// let j = joint_resonance(&v, &gyro, &sensor, Propagation::Interpolate, Some(10_000))?;
/// assert_eq!(j.verdict(), Verdict::None);
/// assert_eq!(j.beat_cycles(), None);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn joint_resonance<T, G, S>(
    tone: &Sinusoid<T>,
    gyro: &G,
    sensor: &S,
    mode: Propagation,
    count: Option<u64>,
) -> Result<JointResonance<T>, AnalyticError>
where
    T: Real,
    G: RateSensor<T> + ?Sized,
    S: AttitudeSensor<T> + ?Sized,
{
    let delay = |d: Option<crate::sensor::Declared<T>>| d.map_or(T::zero(), |d| d.delay);
    let delays = (delay(gyro.declared()), delay(sensor.declared()));
    let setup = setup(tone, gyro.schedule(), sensor.schedule(), mode, delays)?;
    check_precision(&setup, mode, JOINT_MIN_STD)?;
    Ok(classify_setup(&setup, count))
}

/// Refuses a setup whose incommensurate std (accurate, `closed_form`) is below `min`.
fn check_precision<T: Real>(setup: &Setup<T>, mode: Propagation, min: f64) -> Result<(), AnalyticError> {
    let std = shifted_variance(setup.c, mode, setup.alpha).sqrt().as_f64();
    if std < min {
        return Err(AnalyticError::BelowFiniteSpanPrecision { std, min });
    }
    Ok(())
}

fn classify_setup<T: Real>(setup: &Setup<T>, count: Option<u64>) -> JointResonance<T> {
    let var = setup.coefficient(&setup.abs2, 0).re * T::of(0.5);
    let none = JointResonance {
        relation: None,
        detuning: T::zero(),
        resolution: T::zero(),
        sensor_cadence: setup.s,
        amplitude: T::zero(),
        effect: T::zero(),
        shift: T::zero(),
        verdict: Verdict::None,
    };
    if var.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater) {
        return none;
    }
    let n = count.map(|n| T::of(n as f64));
    let mut best: Option<(T, JointResonance<T>)> = None;
    let mut seen: [Option<i64>; 4] = [None; 4];
    for (slot, centre_m) in [0i64, -1, 1, -2].into_iter().enumerate() {
        let centre = centre_m * setup.chat;
        if seen[..slot].contains(&Some(centre)) {
            continue;
        }
        seen[slot] = Some(centre);
        for k in centre - CLASSIFY_TERMS..=centre + CLASSIFY_TERMS {
            for j in 0u8..=2 {
                // |h|² is real: K and −K are one term; K = 0 is the average itself.
                if j == 0 && k <= 0 {
                    continue;
                }
                let coef = match j {
                    0 => setup.coefficient(&setup.abs2, k),
                    1 => setup.coefficient(&setup.h, k),
                    _ => setup.coefficient(&setup.sq, k),
                };
                // Relative std change: half the relative change of the mean square.
                let half = T::of(0.5);
                let amp = match j {
                    0 => coef.abs(),
                    1 => coef.norm2(),
                    _ => coef.abs() * half,
                } * half
                    / var;
                if amp < T::of(JOINT_MIN_AMPLITUDE * 0.5) {
                    continue;
                }
                let kt = T::of(k as f64);
                let raw = T::of(f64::from(j)) * setup.s + kt * setup.r;
                let z = frac_prod(T::of(f64::from(j)), setup.s) + frac_prod(kt, setup.r);
                let eps = z - z.round();
                if eps.abs() > T::of(NEAR_DRIFT_PER_SAMPLE) {
                    continue;
                }
                let m = (raw - eps).round();
                let resolution = T::of(8.0) * T::epsilon() * raw.abs().max(T::one());
                let exact_rounding = eps.abs() <= resolution;
                // G_N(ε)/N: 1 exactly at the relation over an unbounded record, 0 off it.
                let (verdict, kernel) = match n {
                    None => {
                        if exact_rounding {
                            (Verdict::Exact, Cx::real(T::one()))
                        } else {
                            (Verdict::Near, Cx::zero())
                        }
                    }
                    Some(n) => {
                        let kernel = dirichlet(eps, n).scale(T::one() / n);
                        let v = if exact_rounding || n * eps.abs() <= T::of(EXACT_DRIFT) {
                            Verdict::Exact
                        } else {
                            Verdict::Near
                        };
                        (v, kernel)
                    }
                };
                let term = coef.mul(Cx::turn(frac_prod(kt, setup.x0))).mul(kernel);
                let e1 = Cx::cis(setup.phi0);
                let shift = match j {
                    0 => term.re,
                    1 => -e1.mul(term).im * e1.mul(term).im,
                    _ => -half * e1.mul(e1).mul(term).re,
                } * half
                    / var;
                let kernel = kernel.abs();
                let effect = amp * kernel;
                // Rank: the effect over the span; for an unbounded record (no effect unless exact)
                // the amplitude of the longest-lasting terms.
                let score = if n.is_none() && verdict == Verdict::Near { amp * T::of(1e-9) } else { effect };
                let candidate = JointResonance {
                    relation: Some(Relation { vibration: j, gyro: k, sensor: m.as_f64() as i64 }),
                    detuning: eps,
                    resolution,
                    sensor_cadence: setup.s,
                    amplitude: amp,
                    effect,
                    shift,
                    verdict,
                };
                let better = match &best {
                    None => true,
                    Some((b, r)) => (verdict, score) > (r.verdict, *b),
                };
                if better {
                    best = Some((score, candidate));
                }
            }
        }
    }
    best.map_or(none, |(_, r)| r)
}

/// The closed-form statistics of the pseudonoise over the first `count` measurements of `sensor`
/// (indices `0 … count − 1`, as [`Span::first`](crate::Span::first)), with `gyro`'s samples
/// propagated by `mode`, for one tone: what [`residuals`](crate::residuals) would give over those
/// measurements, without evaluating them (`docs/theory.md`, "Joint resonances and finite
/// spans").
///
/// The pseudonoise is summed as Fourier series in the measurements' position between gyro
/// samples, each term over the span by its geometric-series closed form; when the sensor/gyro
/// interval ratio is a rational `P/Q` with `Q ≤ 4096` the measurements sit at `Q` positions and
/// are summed position by position ([`CountMethod::Lock`]), which includes measurements that
/// coincide with gyro samples exactly. Declared errors: delays (a phase shift), constant biases
/// (the mean) and white noise (its expected variance, `σ_s² + σ_g²·mean((1−u)² + u²)`; the
/// sample std of one noise realisation scatters about it by about `σ²/√(2N)` in variance).
///
/// # Errors
/// [`AnalyticError::Model`] for `count = 0`; [`AnalyticError::BelowFiniteSpanPrecision`] when the
/// Fourier series are needed and the incommensurate std is below [`FINITE_SPAN_MIN_STD`];
/// [`AnalyticError::NeedsSensorSimulation`] for a sensor that
/// declares nothing, a quantum, a rate bias (its cross term with the pseudonoise over a finite
/// span is not summed here) or rounded tags.
///
/// # Example
/// ```
/// use pseudonoise::analytic::predict_count;
/// use pseudonoise::{Gyro, Propagation, Schedule, Sinusoid, Span, residuals};
/// // Figure 9's set 1 extrapolating over 3 hours (5400 measurements of a 2 s tracker).
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 10f64.powf(-0.9))?);
/// let sensor = Schedule::new(0.0, 2.0 * std::f64::consts::PI / 3.0)?;
/// let mode = Propagation::Extrapolate;
/// let p = predict_count(&v, &gyro, &sensor, mode, 5400)?;
/// let sim = residuals(&v, &gyro, &sensor, mode, Span::first(5400))?.summary();
/// assert!((p.std / sim.std().unwrap() - 1.0).abs() < 1e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn predict_count<T, G, S>(
    tone: &Sinusoid<T>,
    gyro: &G,
    sensor: &S,
    mode: Propagation,
    count: u64,
) -> Result<CountPrediction<T>, AnalyticError>
where
    T: Real,
    G: RateSensor<T> + ?Sized,
    S: AttitudeSensor<T> + ?Sized,
{
    if count == 0 {
        return Err(error::Error::NonPositive { parameter: "count", value: 0.0 }.into());
    }
    let (Some(gd), Some(sd)) = (gyro.declared(), sensor.declared()) else {
        return Err(AnalyticError::NeedsSensorSimulation {
            reason: "a sensor declares nothing about its errors",
        });
    };
    if gd.quantum.is_some() || sd.quantum.is_some() {
        return Err(AnalyticError::NeedsSensorSimulation { reason: "a sensor quantizes its output" });
    }
    if gd.rate_bias != sd.rate_bias {
        return Err(AnalyticError::NeedsSensorSimulation {
            reason: "a rate bias has no finite-span closed form here",
        });
    }
    let (gs, ss) = (gyro.schedule(), sensor.schedule());
    let setup = setup(tone, gs, ss, mode, (gd.delay, sd.delay))?;
    let n = T::of(count as f64);
    let joint = classify_setup(&setup, Some(count));

    // Σ p, Σ p², Σ w(u) over the span.
    let tol = 8.0 * T::epsilon().as_f64() * setup.r.as_f64();
    let lock = rational(setup.r.as_f64(), tol, LOCK_MAX);
    let (s1, s2, sw, method) = match lock {
        Some(q) => {
            let (s1, s2, sw) = lock_sums(&setup, tone, gs, ss, mode, sd.delay, q.q, count);
            (s1, s2, sw, CountMethod::Lock { positions: q.q })
        }
        None => {
            check_precision(&setup, mode, FINITE_SPAN_MIN_STD)?;
            let mut h = setup.fourier_sum(&setup.h, 1, n);
            let mut abs2 = setup.fourier_sum(&setup.abs2, 0, n);
            let mut sq = setup.fourier_sum(&setup.sq, 2, n);
            let mut w = setup.fourier_sum(&setup.weight, 0, n);
            // A measurement exactly on a gyro sample (x₀ = 0): the series gives the mean of the
            // values on both sides of the jump; the engine takes the sample as available.
            if setup.x0 == T::zero() {
                for (sum, terms) in [
                    (&mut h, &setup.h[..]),
                    (&mut abs2, &setup.abs2[..]),
                    (&mut sq, &setup.sq[..]),
                    (&mut w, &setup.weight[..]),
                ] {
                    let jump = setup.value(terms, T::zero()).sub(setup.value(terms, T::one()));
                    *sum = sum.add(jump.scale(T::of(0.5)));
                }
            }
            let e1 = Cx::cis(setup.phi0);
            let s1 = e1.mul(h).im;
            let s2 = (abs2.re - e1.mul(e1).mul(sq).re) * T::of(0.5);
            (s1, s2, w.re, CountMethod::Fourier { terms: FOURIER_TERMS })
        }
    };
    let a = tone.amplitude();
    let mean_p = s1 / n;
    let pop = (s2 / n - mean_p * mean_p).max(T::zero());
    let noise_var = sd.noise * sd.noise + gd.noise * gd.noise * sw / n;
    let sample = |pop: T| if count > 1 { pop * n / (n - T::one()) } else { T::zero() };
    let var = a * a * sample(pop) + if count > 1 { noise_var } else { T::zero() };
    let bias = sd.bias - gd.bias;
    let mean = a * mean_p + bias;
    let ms = a * a * s2 / n + T::of(2.0) * a * bias * mean_p + bias * bias + noise_var;
    Ok(CountPrediction {
        count,
        mean,
        std: var.max(T::zero()).sqrt(),
        rms: ms.max(T::zero()).sqrt(),
        joint,
        method,
    })
}

/// `(Σ p, Σ p², Σ w)` when the measurements sit at `Q` positions: each position's measurements
/// `q, q + Q, q + 2Q, …` advance the phase by `2π·s·Q`, a geometric series.
#[allow(clippy::too_many_arguments)]
fn lock_sums<T: Real>(
    setup: &Setup<T>,
    tone: &Sinusoid<T>,
    gyro: &Schedule<T>,
    sensor: &Schedule<T>,
    mode: Propagation,
    sensor_delay: T,
    q: u64,
    count: u64,
) -> (T, T, T) {
    let sq = frac_prod(T::of(q as f64), setup.s);
    let (mut s1, mut s2, mut sw) = (T::zero(), T::zero(), T::zero());
    for k in 0..q.min(count) {
        let tag = sensor.tag(k as i64);
        let x = position(gyro, mode, tag) - setup.offset;
        let nk = T::of(((count - k).div_ceil(q)) as f64);
        let h = setup.value(&setup.h, x);
        let w = setup.value(&setup.weight, x).re;
        let e = Cx::cis(tone.phase_at(tag.offset(-sensor_delay)));
        s1 += e.mul(h).mul(dirichlet(sq, nk)).im;
        s2 += (h.norm2() * nk - e.mul(e).mul(h.mul(h)).mul(dirichlet(sq * T::of(2.0), nk)).re) * T::of(0.5);
        sw += w * nk;
    }
    (s1, s2, sw)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_match_their_series_and_recursion_at_the_switch() {
        // The two evaluations of ∫x^d e^{iλx} agree where they meet (|λ| = 1).
        for d in 0..=2u8 {
            for lambda in [0.999_999_f64, -0.999_999] {
                let series = moment(d, lambda, Cx::cis(lambda));
                let l2 = 1.000_001 * lambda.signum();
                let rec = moment(d, l2, Cx::cis(l2));
                assert!(series.sub(rec).abs() < 1e-6, "d = {d}");
            }
        }
        // ∫₀¹ x e^{2πix} dx = 1/(2πi) exactly.
        let m = moment(1, std::f64::consts::TAU, Cx::real(1.0));
        assert!((m.re).abs() < 1e-16 && (m.im + 1.0 / std::f64::consts::TAU).abs() < 1e-16);
    }

    #[test]
    fn the_zeroth_coefficient_is_the_incommensurate_variance() {
        // ½∫|h_α|² from the terms against the closed form of docs/theory.md §2 and §13.
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            for (c, alpha) in [(0.3_f64, 0.0), (0.57, 0.4), (2.3, -1.0), (7.9, 0.2), (1e-2, 0.0)] {
                let s = Setup::new(c, 0.7, 0.7 / c, 0.0, 0.0, alpha, mode);
                let v = s.coefficient(&s.abs2, 0).re * 0.5;
                let want = shifted_variance(c, mode, alpha);
                assert!((v / want - 1.0).abs() < 1e-9, "{mode:?} c = {c}: {v} vs {want}");
            }
        }
    }

    #[test]
    fn dirichlet_matches_the_direct_sum() {
        for (z, n) in [(0.123_f64, 17u32), (-0.4, 5), (0.0, 9), (1e-9, 1000), (3.999, 40)] {
            let mut direct = Cx::zero();
            for k in 0..n {
                direct = direct.add(Cx::turn(z * f64::from(k)));
            }
            assert!(dirichlet(z, f64::from(n)).sub(direct).abs() < 1e-9, "z = {z}");
        }
    }
}
