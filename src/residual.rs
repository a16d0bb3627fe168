//! The streaming pseudonoise generator of the 1-D model.

use crate::error::Error;
use crate::propagation::{Propagation, lagrange_weights, propagate, propagate_stencil};
use crate::real::Real;
use crate::sensor::{AttitudeSensor, GyroSample, RateSensor, Schedule, Token};
use crate::stats::{Block, Summary};
use crate::time::{Time, two_sum};
use crate::vibration::{Sinusoid, Vibration};
use core::marker::PhantomData;

/// The measurements a residual stream covers.
///
/// # Example
/// ```
/// use pseudonoise::*;
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.1)?);
/// // Measurements 5 … 9, or those tagged in [0.5 s, 1.0 s): the same five.
/// let by_index = Span::Indices { first: 5, count: 5 };
/// let by_time = Span::Times { start: 0.5, end: 1.0 };
/// let indices = |span| -> Result<Vec<i64>, Error> {
///     Ok(residuals(&v, &gyro, &sensor, Propagation::Interpolate, span)?.map(|r| r.index).collect())
/// };
/// let (a, b) = (indices(by_index)?, indices(by_time)?);
/// assert_eq!(a, [5, 6, 7, 8, 9]);
/// assert_eq!(a, b);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub enum Span<T> {
    /// Measurements `first, first+1, …, first+count−1` of the sensor schedule.
    Indices {
        /// Index of the first measurement.
        first: i64,
        /// Number of measurements (> 0).
        count: u64,
    },
    /// Measurements whose time tags lie in `[start, end)` (seconds).
    Times {
        /// Inclusive start in seconds.
        start: T,
        /// Exclusive end in seconds.
        end: T,
    },
}

impl<T: Real> Span<T> {
    /// The first `count` measurements, `j = 0 … count−1`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Span;
    /// assert_eq!(Span::<f64>::first(100), Span::Indices { first: 0, count: 100 });
    /// ```
    pub fn first(count: u64) -> Self {
        Span::Indices { first: 0, count }
    }

    /// Resolves the span to an index range `[first, last]` of `schedule`.
    pub(crate) fn resolve(self, schedule: &Schedule<T>) -> Result<(i64, i64), Error> {
        let (first, last) = match self {
            Span::Indices { first, count } => {
                if count == 0 {
                    return Err(Error::EmptySpan);
                }
                // A last index beyond i64 (or more than 2⁶³ indices) is not a schedule's size
                // problem: the span is too long.
                let last =
                    i64::try_from(count - 1).ok().and_then(|c| first.checked_add(c)).ok_or_else(|| {
                        let max = (i128::from(i64::MAX) - i128::from(first) + 1).min(1 << 63);
                        Error::OutOfRange {
                            parameter: "count",
                            value: count as f64,
                            min: 1.0,
                            max: max as f64,
                        }
                    })?;
                (first, last)
            }
            Span::Times { start, end } => {
                let start = crate::error::finite("start", start)?;
                let end = crate::error::finite("end", end)?;
                if end <= start {
                    return Err(Error::InvertedSpan { start: start.as_f64(), end: end.as_f64() });
                }
                let (ts, te) = (Time::new(start), Time::new(end));
                let mut first = schedule.last_tag_at_or_before(ts);
                if schedule.tag(first) != ts {
                    first = first.saturating_add(1);
                }
                let mut last = schedule.last_tag_at_or_before(te);
                if schedule.tag(last) == te {
                    last = last.saturating_sub(1);
                }
                if let Some(n) = schedule.count() {
                    first = first.max(0);
                    last = last.min(n as i64 - 1);
                }
                // Saturated indices (a window beyond the schedule's i64 range) select nothing.
                if last < first || !ts.le(schedule.tag(first)) || te.le(schedule.tag(last)) {
                    return Err(Error::EmptySpan);
                }
                (first, last)
            }
        };
        if let Some(n) = schedule.count() {
            for index in [first, last] {
                if !schedule.contains(index) {
                    return Err(Error::OutsideSchedule { index, count: n });
                }
            }
        }
        Ok((first, last))
    }
}

/// One pseudonoise residual `p = θ_measured − θ_expected` (the paper's eq. 2), radians.
///
/// # Example
/// ```
/// use pseudonoise::*;
/// // Gyro every half period from phase 0 (the paper's Figure 7 at phase 0): every gyro sample
/// // sees θ = 0, the computed rate vanishes and the pseudonoise is the displacement itself.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.5)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.01, 0.0731)?);
/// for r in residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(100))? {
///     assert!(r.expected.abs() < 1e-12);
///     assert_eq!(r.pseudonoise, r.measured - r.expected);
///     assert!((r.measured - v.displacement_at(r.time)).abs() < 1e-12);
/// }
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Residual<T> {
    /// Index of the measurement in the sensor schedule.
    pub index: i64,
    /// Time tag of the measurement (seconds).
    pub time: Time<T>,
    /// The measured displacement θ_m.
    pub measured: T,
    /// The displacement expected from the propagated gyro data, θ_m,expected (eq. 4).
    pub expected: T,
    /// `measured − expected`.
    pub pseudonoise: T,
}

/// An iterator over the pseudonoise residuals of a span: O(1) memory, no allocation.
///
/// Each gyro sample is evaluated once while the measurements advance through it (a cache of the
/// two samples in use), so the cost per residual is one sensor evaluation plus the gyro samples
/// the measurement step crosses.
///
/// **Incremental path.** When the vibration is a single tone ([`Vibration::tones`] returns one
/// [`Sinusoid`]), the gyro and the sensor are crate sensors known to sample the truth exactly (an
/// ideal [`Gyro`](crate::Gyro), an exact [`DisplacementSensor`](crate::DisplacementSensor), a
/// bare [`Schedule`]: a user's sensor always takes the direct path, `docs/design.md`), both
/// schedules have exact tags and `T` has at least `f64` precision, the sinusoid is evaluated by
/// rotation recurrences re-anchored to the exact phase every 512 measurements and next to every
/// gyro tag, a few flops per residual instead of a `sin` (`docs/performance.md`), for every
/// [`Propagation`] scheme (the higher-order ones evaluate their Lagrange weights per
/// measurement, and take the direct path for amplitudes beyond `f64::MAX / 16`). Values differ
/// from the direct formulas by rounding only (≤ 1.5e-13 of the amplitude in the crate's tests
/// for the linear schemes, ≤ 6.5e-14 for the higher-order ones),
/// and may differ at that level between spans that start at different measurements. Consume the
/// stream with `fold`-based adapters (`sum`, `for_each`, `fold`, [`Residuals::summary`],
/// [`Summary::of`]) for full speed; `next` (and so `for` loops and `collect` into a `Vec`) is
/// slower, its state going through memory.
///
/// Built by [`residuals`]; `V`, `G` and `S` may be references (the traits have blanket
/// implementations for `&T`).
///
/// # Example
/// ```
/// use pseudonoise::*;
/// use std::f64::consts::PI;
/// // Check the stream against eqs. 2–4 written out by hand: unit vibration, gyro samples at
/// // t_k = 0.3k, interpolation between the samples around each measurement.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
/// let stream = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(2000))?;
/// stream.for_each(|r| {
///     let t = r.time.value();
///     let t0 = (t / 0.3).floor() * 0.3;
///     let (th0, th1) = ((2.0 * PI * t0).sin(), (2.0 * PI * (t0 + 0.3)).sin());
///     let p = (2.0 * PI * t).sin() - (th0 + (th1 - th0) * (t - t0) / 0.3);
///     // Rounding of the hand formula (phases up to 2π · 146) and of the incremental stream.
///     assert!((r.pseudonoise - p).abs() < 1e-11, "{} vs {p} at t = {t}", r.pseudonoise);
/// });
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Residuals<T, V, G, S> {
    vibration: V,
    gyro: G,
    sensor: S,
    mode: Propagation,
    next: i64,
    last: i64,
    done: bool,
    cache: Option<(GyroSample<T>, GyroSample<T>)>,
    /// The stencil samples of the higher-order schemes in use (oldest first).
    wide: [Option<GyroSample<T>>; 4],
    fast: Option<Fast<T>>,
    _t: PhantomData<T>,
}

/// Steps between exact re-anchorings of the incremental state. Each rotation step adds a few
/// ulps of error to (sin, cos); 512 steps keep it below 2e-13 of the amplitude in `f64`
/// (measured by the `incremental_matches_direct_over_long_span` test).
const REANCHOR: u32 = 512;

/// [`REANCHOR`] for the higher-order schemes. Their polynomials, extrapolating to `u ∈ [2, 3)`,
/// carry the drift of the gyro recurrence (a few ulps of phase per gyro tag crossed) about
/// three times more steeply than the linear schemes' line: over 512 steps quadratic
/// extrapolation strayed up to 2.9e-15 of a 0.05-rad tone from `propagate_stencil` on the exact
/// samples (`tests/schemes.rs`, `three_axis_reduces_to_1d`, which allows 1e-15).
const REANCHOR_STENCIL: u32 = 128;

/// `(sin, cos)` of `2π·x` for `x` in cycles, reduced to `[−½, ½]` first (as the crate's
/// direct evaluation does).
#[inline]
fn sin_cos_cycles<T: Real>(x: T) -> (T, T) {
    let r = x - x.round();
    (r * T::two_pi()).sin_cos()
}

/// `(sin, cos)` of a sinusoid's phase on a uniform grid, two grid points at a time: holds
/// `x_n = (sin φ_n, cos φ_n)` and `x_{n+1}` and steps by the rotation `x_{n+2} = R(2δ) x_n`, two
/// interleaved recurrences so that consecutive steps do not wait on each other.
#[derive(Clone, Copy, Debug)]
struct Rotor<T> {
    s0: T,
    c0: T,
    s1: T,
    c1: T,
    s2: T,
    c2: T,
}

impl<T: Real> Rotor<T> {
    /// The exact phase at grid point `n` of `schedule`; `x_{n+1}` by one rotation by `step`;
    /// `step2` = (sin, cos) of twice the grid step's phase advance.
    #[inline]
    fn anchored(tone: &Sinusoid<T>, schedule: &Schedule<T>, n: i64, step: (T, T), step2: (T, T)) -> Self {
        let (s0, c0) = sin_cos_cycles(tone.phase_cycles_at(schedule.time(n)));
        let s1 = s0 * step.1 + c0 * step.0;
        let c1 = c0 * step.1 - s0 * step.0;
        Self { s0, c0, s1, c1, s2: step2.0, c2: step2.1 }
    }

    /// Moves from `(x_n, x_{n+1})` to `(x_{n+1}, x_{n+2})`.
    #[inline]
    fn advance(&mut self) {
        let s = self.s0 * self.c2 + self.c0 * self.s2;
        let c = self.c0 * self.c2 - self.s0 * self.s2;
        self.s0 = self.s1;
        self.c0 = self.c1;
        self.s1 = s;
        self.c1 = c;
    }
}

/// `(sin, cos)` of a sinusoid's phase at one gyro sample, stepped from sample to sample by one
/// rotation (only when the measurements cross a gyro tag, so no interleaving is needed).
#[derive(Clone, Copy, Debug)]
struct Phasor<T> {
    s: T,
    c: T,
}

impl<T: Real> Phasor<T> {
    /// Rotates by the phase advance whose (sin, cos) is `step`.
    #[inline(always)]
    fn rotate(&mut self, step: (T, T)) {
        let s = self.s * step.1 + self.c * step.0;
        self.c = self.c * step.1 - self.s * step.0;
        self.s = s;
    }
}

/// `(sin, cos)` of the phase advance of `tone` over one `interval` and over two, reduced exactly
/// (error-free product of frequency and interval, so large cadences lose no digits).
#[inline]
fn steps<T: Real>(tone: &Sinusoid<T>, interval: T) -> ((T, T), (T, T)) {
    let (p, e) = crate::time::two_prod(tone.frequency(), interval);
    // A product beyond the float range is a whole number of cycles (see `Time::cycles_fraction`).
    let cycles = if p.finite() { (p - p.round()) + e } else { T::zero() };
    (sin_cos_cycles(cycles), sin_cos_cycles(cycles + cycles))
}

/// Incremental evaluation of a single-tone stream on uniform schedules with exact tags (see
/// [`Residuals`]): rotation recurrences for the sensor's and the gyro's (sin, cos), and the
/// measurement's offset from the older gyro sample kept by additions. Every [`REANCHOR`] steps,
/// and whenever a measurement comes within a guard band of a gyro tag (where the choice of gyro
/// samples must be decided exactly), the state is rebuilt from the exact formulas.
///
/// The two linear schemes hold eq. 4's line (angle and slope in `g`); the higher-order schemes hold the
/// angles of their stencil of `len` samples `k0 … k0 + len − 1` (`g`), shifted by one sample per
/// gyro tag crossed, and evaluate the Lagrange polynomial at each step. The recurrences run at
/// unit amplitude and every angle is scaled once by the tone's amplitude, as the direct formulas
/// do, so the residuals stay linear in the amplitude to a few ulps.
#[derive(Clone, Copy, Debug)]
struct Fast<T> {
    tone: Sinusoid<T>,
    sensor: Rotor<T>,
    /// The newest gyro sample in use, `k0 + len − 1`.
    gyro: Phasor<T>,
    /// (sin, cos) of one and of two steps' phase advance of the sensor; of one step of the gyro.
    sensor_steps: ((T, T), (T, T)),
    gyro_step: (T, T),
    /// Sensor interval (s).
    ds: T,
    /// Gyro interval (s) and its inverse.
    dt: T,
    inv_dt: T,
    /// `t_j − tag(k0)` for the current measurement, `k0` the oldest gyro sample in use (s).
    a: T,
    /// The stencil `k0 …` stays the one chosen while `a < limit`, `limit = (offset + 1)·dt`
    /// with `offset` the scheme's [`Propagation::position_offset`] (`dt` when interpolating,
    /// `2·dt` when extrapolating or interpolating cubically, `3·dt` for quadratic
    /// extrapolation). Within `guard` of `limit` (1e-9 of a gyro interval, far above the
    /// rounding of `a`) the exact path decides: `a` must stay below `below`, and a step that
    /// crosses one tag must land in `[above, next)`, where the next stencil is safe.
    below: T,
    above: T,
    next: T,
    /// The higher-order schemes: the rounding errors of the additions and subtractions that
    /// keep `a`, summed (`two_sum`), so that the offset at which their polynomial is evaluated
    /// does not drift over a run (a repeated addition of the same `ds` rounds the same way;
    /// uncompensated, quadratic extrapolation drifted by 1e-14 of 0.05 rad in 500 steps).
    a_lo: T,
    /// The linear schemes: `[θ(k0), slope of eq. 4's line from it (rad/s), unused, unused]`;
    /// the higher-order schemes: the angles of the stencil samples `k0 …` (oldest first). One
    /// array for both keeps the state at 256 bytes, which the runs copy a few times per block
    /// (a larger state took libc's slower `memcpy` path: +0.6 instructions per residual in
    /// `1d/summary/*`).
    g: [T; 4],
    /// Steps left before the next exact re-anchoring; 0 forces one.
    left: u32,
    /// Number of stencil samples: 2 for the linear schemes, 4 (cubic), 3 (quadratic).
    len: u8,
    /// The older gyro sample in use (its index), so that a re-anchoring away from gyro tags
    /// needs no search.
    k0: i64,
    /// Whether `k0` is known (the state was anchored once by the exact path).
    anchored: bool,
}

impl<T: Real> Fast<T> {
    /// The incremental state when the stream qualifies, `None` otherwise.
    fn new<V, G, S>(vibration: &V, gyro: &G, sensor: &S, mode: Propagation) -> Option<Self>
    where
        V: Vibration<T>,
        G: RateSensor<T>,
        S: AttitudeSensor<T>,
    {
        // Double precision or better: in f32 the recurrence's rounding would show.
        if T::epsilon().as_f64() > 2.3e-16 {
            return None;
        }
        let tone = match vibration.tones() {
            Some([tone]) => *tone,
            _ => return None,
        };
        let (gs, ss) = (gyro.schedule(), sensor.schedule());
        if !(gyro.samples_truth_exactly(Token) && sensor.samples_truth_exactly(Token))
            || gs.tag_resolution().is_some()
            || ss.tag_resolution().is_some()
        {
            return None;
        }
        let dt = gs.interval();
        // The slope `(θ₁ − θ₀)/dt` is held as a number, `(θ₁ − θ₀)·(1/dt)`: neither it nor
        // `1/dt` may overflow (tiny intervals, huge amplitudes; at zero amplitude `0·∞` would
        // be NaN); the exact path evaluates the line without them.
        if !(T::one() / dt).finite() || !(tone.amplitude() * T::of(2.0) / dt).finite() {
            return None;
        }
        // The higher-order polynomials weigh angle differences of up to 2A by weights of up to
        // 3 in magnitude (quadratic extrapolation at u = 3): 16A finite keeps every term finite;
        // beyond it the exact path evaluates them.
        if !mode.is_linear() && !(tone.amplitude() * T::of(16.0)).finite() {
            return None;
        }
        let zero = T::zero();
        let limit = match mode {
            Propagation::Interpolate => dt,
            Propagation::Extrapolate | Propagation::CubicInterpolate => dt + dt,
            Propagation::QuadraticExtrapolate => dt * T::of(3.0),
        };
        let guard = dt * T::of(1e-9);
        Some(Self {
            tone,
            sensor: Rotor { s0: zero, c0: zero, s1: zero, c1: zero, s2: zero, c2: zero },
            gyro: Phasor { s: zero, c: zero },
            sensor_steps: steps(&tone, ss.interval()),
            gyro_step: steps(&tone, dt).0,
            ds: ss.interval(),
            dt,
            inv_dt: T::one() / dt,
            a: zero,
            below: limit - guard,
            above: limit + guard,
            next: limit + dt - guard,
            len: mode.stencil_len() as u8,
            g: [zero; 4],
            a_lo: zero,
            left: 0,
            k0: 0,
            anchored: false,
        })
    }

    /// Re-derives eq. 4's line through the gyro angles at `k0` (unit-amplitude sine `s0`) and at
    /// `k0 + 1` (`self.gyro`).
    #[inline(always)]
    fn load_gyro(&mut self, s0: T) {
        self.g[0] = self.tone.amplitude() * s0;
        let g1 = self.tone.amplitude() * self.gyro.s;
        self.g[1] = (g1 - self.g[0]) * self.inv_dt;
    }

    /// Rebuilds the state at measurement `j` (time `t`) whose exact gyro pair (or stencil)
    /// starts at `k0`; returns the unit-amplitude sine of the sensor phase at `j`.
    #[inline]
    fn anchor(&mut self, ss: &Schedule<T>, gs: &Schedule<T>, j: i64, t: Time<T>, k0: i64) -> T {
        let ((s1, c1), step2) = self.sensor_steps;
        // The state after measurement j: x_{j+1}, x_{j+2}.
        self.sensor = Rotor::anchored(&self.tone, ss, j, (s1, c1), step2);
        let sj = self.sensor.s0;
        self.sensor.advance();
        self.k0 = k0;
        self.anchored = true;
        let (s0, c0) = sin_cos_cycles(self.tone.phase_cycles_at(gs.time(k0)));
        self.gyro = Phasor { s: s0, c: c0 };
        self.gyro.rotate(self.gyro_step);
        self.a = t.since(gs.tag(k0));
        self.a_lo = T::zero();
        self.left = if self.len == 2 { REANCHOR } else { REANCHOR_STENCIL };
        if self.len == 2 {
            self.load_gyro(s0);
        } else {
            // The stencil's angles, each scaled once as the gyro's own samples are; the phasor
            // rotated on to the newest sample.
            self.g = [self.tone.amplitude() * s0, self.tone.amplitude() * self.gyro.s, T::zero(), T::zero()];
            for i in 2..usize::from(self.len) {
                self.gyro.rotate(self.gyro_step);
                self.g[i] = self.tone.amplitude() * self.gyro.s;
            }
            // A stencil moved inside a bounded schedule (a measurement on a tag at its end) is
            // not the one the steps track: the next measurement is re-anchored (and, away from
            // the tags, falls to the exact path, which decides its stencil).
            // (`below − dt` is the start of the window, less the guard.)
            if !(self.a >= self.below - self.dt && self.a < self.above) {
                self.left = 0;
            }
        }
        sj
    }

    /// The expected displacement at the current state: eq. 4's line from the older sample, or
    /// the higher-order scheme's polynomial ([`Fast::polynomial`]).
    #[inline]
    fn expected(&self) -> T {
        match self.len {
            2 => self.g[0] + self.g[1] * self.a,
            4 => self.polynomial::<4>(),
            _ => self.polynomial::<3>(),
        }
    }

    /// The Lagrange polynomial through the `N` stencil angles `g` at the measurement, as
    /// [`propagate_stencil`] writes it: relative to the stencil sample nearest the measurement
    /// (the first of two equally near), `θ_near + Σ_{j≠near} w_j·(θ_j − θ_near)` summed in `j`
    /// order (the near sample's own term, `w·0`, is left out). On a uniform grid the weights
    /// `Π_{l≠j} (t − t_l)/(t_j − t_l)` are those of the integer nodes at `u = (a + a_lo)·(1/dt)`,
    /// `Π_{l≠j} (u − l) / Π_{l≠j} (j − l)` ([`lagrange_weights`], the analytic side's formula):
    /// the same polynomial, the weights rounded differently (a few ulps, like `a` itself).
    /// `N = 3` extrapolates (`u ∈ [2, 3)`, the nearest sample is the newest), `N = 4`
    /// interpolates (`u ∈ [1, 2)`, nearest sample 1 or 2).
    #[inline(always)]
    fn polynomial<const N: usize>(&self) -> T {
        let u = (self.a + self.a_lo) * self.inv_dt;
        let w = lagrange_weights(N, u);
        let g = self.g;
        if N == 3 {
            let near = g[2];
            let mut value = T::zero();
            value += w[0] * (g[0] - near);
            value += w[1] * (g[1] - near);
            near + value
        } else if (u - T::one()).abs() <= (u - T::of(2.0)).abs() {
            let near = g[1];
            let mut value = T::zero();
            value += w[0] * (g[0] - near);
            value += w[2] * (g[2] - near);
            value += w[3] * (g[3] - near);
            near + value
        } else {
            let near = g[2];
            let mut value = T::zero();
            value += w[0] * (g[0] - near);
            value += w[1] * (g[1] - near);
            value += w[3] * (g[3] - near);
            near + value
        }
    }

    /// Measurement `j` (time `t`) when the re-anchoring budget is spent: the state rebuilt from
    /// the exact phases at `j` and at the gyro pair the incremental steps have tracked, and the
    /// value computed from it, without the direct path's gyro search and sample evaluations.
    /// `None` (state untouched) when `j` lies within the guard band of a gyro tag, where the
    /// direct path must decide the pair.
    #[inline(never)]
    fn reanchor(&mut self, ss: &Schedule<T>, gs: &Schedule<T>, j: i64) -> Option<(T, T)> {
        if !self.anchored {
            return None;
        }
        let t = ss.tag(j);
        let mut k0 = self.k0;
        let mut a = t.since(gs.tag(k0));
        if a >= self.below {
            // Measurement j crosses one more tag than measurement j − 1's pair.
            k0 = k0.checked_add(1)?;
            a = t.since(gs.tag(k0));
        }
        // Both tags of the choice at least `guard` away, as after an incremental crossing.
        if !(a > self.above - self.dt && a < self.below) {
            return None;
        }
        let sj = self.anchor(ss, gs, j, t, k0);
        Some((self.tone.amplitude() * sj, self.expected()))
    }

    /// Measured and expected displacement of the next measurement, or `None` when it must be
    /// computed (and the state re-anchored) by the exact path. Idempotent when it returns `None`.
    #[inline]
    fn step(&mut self) -> Option<(T, T)> {
        if self.left == 0 {
            return None;
        }
        let r = if self.len == 2 { self.step_unbudgeted() } else { self.step_higher_order() };
        if r.is_some() {
            self.left -= 1;
        }
        r
    }

    /// [`Fast::step`] without the re-anchoring budget (the caller keeps count).
    #[inline(always)]
    fn step_unbudgeted(&mut self) -> Option<(T, T)> {
        let a = self.a + self.ds;
        if a >= self.below {
            // One gyro tag crossed, far enough from both tags: advance the gyro pair.
            if a > self.above && a < self.next {
                let s0 = self.gyro.s;
                self.gyro.rotate(self.gyro_step);
                self.k0 += 1;
                self.a = a - self.dt;
                self.load_gyro(s0);
            } else {
                return None;
            }
        } else {
            self.a = a;
        }
        let measured = self.tone.amplitude() * self.sensor.s0;
        self.sensor.advance();
        // Eq. 4's straight line through the pair, from the older sample: `propagate` evaluates
        // the same line from the nearer sample, which differs by rounding only.
        Some((measured, self.g[0] + self.g[1] * self.a))
    }

    /// [`Fast::step_unbudgeted`] for a higher-order scheme of `N` stencil samples: the same
    /// guard-band rules, and on a gyro tag crossed the stencil shifts by one sample, the newest
    /// one rotated on from the previous newest.
    #[inline(always)]
    fn step_stencil<const N: usize>(&mut self) -> Option<(T, T)> {
        let (a, e) = two_sum(self.a, self.ds);
        if a >= self.below {
            if a > self.above && a < self.next {
                self.gyro.rotate(self.gyro_step);
                self.k0 += 1;
                let (shifted, e2) = two_sum(a, -self.dt);
                self.a = shifted;
                self.a_lo += e + e2;
                for i in 1..N {
                    self.g[i - 1] = self.g[i];
                }
                self.g[N - 1] = self.tone.amplitude() * self.gyro.s;
            } else {
                return None;
            }
        } else {
            self.a = a;
            self.a_lo += e;
        }
        let measured = self.tone.amplitude() * self.sensor.s0;
        self.sensor.advance();
        Some((measured, self.polynomial::<N>()))
    }

    /// [`Fast::step_stencil`] for either higher-order scheme; out of line, so that `next` of
    /// the linear schemes stays as small as it was.
    #[inline(never)]
    fn step_higher_order(&mut self) -> Option<(T, T)> {
        if self.len == 4 { self.step_stencil::<4>() } else { self.step_stencil::<3>() }
    }

    /// [`Fast::run`] for the higher-order schemes: the steps of [`Fast::step_stencil`] (the
    /// same operations as `next`'s, so the same bits) on a local copy of the state.
    #[inline(never)]
    fn run_stencil<B, F>(&mut self, run: u64, acc: B, f: F) -> (B, u64)
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        if self.len == 4 {
            self.kernel_stencil::<4, B, F>(run, acc, f)
        } else {
            self.kernel_stencil::<3, B, F>(run, acc, f)
        }
    }

    /// [`Fast::run_copy`] for the higher-order schemes.
    #[inline(never)]
    fn run_copy_stencil<B: Copy, F>(&mut self, run: u64, acc: &mut B, f: F) -> u64
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        let (out, taken) = if self.len == 4 {
            self.kernel_stencil::<4, B, F>(run, *acc, f)
        } else {
            self.kernel_stencil::<3, B, F>(run, *acc, f)
        };
        *acc = out;
        taken
    }

    /// The loop of [`Fast::run_stencil`] and [`Fast::run_copy_stencil`].
    #[inline(always)]
    fn kernel_stencil<const N: usize, B, F>(&mut self, run: u64, mut acc: B, mut f: F) -> (B, u64)
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        let mut state = *self;
        let mut taken = 0_u64;
        while taken < run {
            let Some((measured, expected)) = state.step_stencil::<N>() else { break };
            acc = f(acc, taken, measured, expected);
            taken += 1;
        }
        *self = state;
        (acc, taken)
    }

    /// Up to `run` incremental steps, feeding `f(acc, i, measured, expected)` for the `i`-th
    /// (from 0); returns the accumulator and the number of steps taken (fewer than `run` when
    /// a measurement needs the exact path). Computes exactly what `run` calls of
    /// [`Fast::step_unbudgeted`] compute (the same operations in the same order, so the same
    /// bits), with the whole state in locals and the loop unrolled by pairs of measurements: the
    /// rotor's two interleaved recurrences are then two lanes of one rotation, `[s₀, s₁]` and
    /// `[c₀, c₁]`, which LLVM evaluates as packed operations without shuffles.
    ///
    /// Out of line: the caller's own state (a consumer's accumulators, a bench harness) cannot
    /// push this loop's state out of registers, and the loop is entered once per run of up to
    /// [`REANCHOR`] steps.
    #[inline(never)]
    fn run<B, F>(&mut self, run: u64, acc: B, f: F) -> (B, u64)
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        self.kernel(run, acc, f)
    }

    /// [`Fast::run`] for an accumulator that is `Copy` and too large to return in registers
    /// (the block sums of [`Residuals::summary`]): the loop works on a local copy, written back
    /// once. (Returned by value, such an accumulator goes through the caller's return slot in
    /// memory, and LLVM then stores it on every step: 59.6 instead of 43 instructions per
    /// residual in `1d/summary/*`.)
    #[inline(never)]
    fn run_copy<B: Copy, F>(&mut self, run: u64, acc: &mut B, f: F) -> u64
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        let (out, taken) = self.kernel(run, *acc, f);
        *acc = out;
        taken
    }

    /// The loop of [`Fast::run`] and [`Fast::run_copy`].
    #[inline(always)]
    fn kernel<B, F>(&mut self, run: u64, mut acc: B, mut f: F) -> (B, u64)
    where
        F: FnMut(B, u64, T, T) -> B,
    {
        let (s2, c2) = (self.sensor.s2, self.sensor.c2);
        let (ds, below, above, next, dt, inv_dt) =
            (self.ds, self.below, self.above, self.next, self.dt, self.inv_dt);
        let (gs_step, gc_step) = self.gyro_step;
        let mut s = [self.sensor.s0, self.sensor.s1];
        let mut c = [self.sensor.c0, self.sensor.c1];
        let (mut gs, mut gc) = (self.gyro.s, self.gyro.c);
        let mut k0 = self.k0;
        let amp = self.tone.amplitude();
        let (mut a, mut g0, mut slope) = (self.a, self.g[0], self.g[1]);
        let mut taken = 0_u64;
        // One step on lane `$l`; leaves the loop with the number of lanes of the current pair
        // already consumed when the exact path must decide (the state as it was before it).
        macro_rules! step {
            ($l:expr) => {{
                let next_a = a + ds;
                if next_a >= below {
                    if next_a > above && next_a < next {
                        // As `Phasor::rotate` and `Fast::load_gyro`.
                        let s_old = gs;
                        let s_new = gs * gc_step + gc * gs_step;
                        gc = gc * gc_step - gs * gs_step;
                        gs = s_new;
                        k0 += 1;
                        a = next_a - dt;
                        g0 = amp * s_old;
                        let g1 = amp * gs;
                        slope = (g1 - g0) * inv_dt;
                    } else {
                        break $l;
                    }
                } else {
                    a = next_a;
                }
                let measured = amp * s[$l];
                let expected = g0 + slope * a;
                acc = f(acc, taken + $l, measured, expected);
            }};
        }
        // Lanes of the current pair consumed when the loop ends (0 or 1).
        let consumed: usize = loop {
            if run - taken < 2 {
                if run > taken {
                    step!(0);
                    break 1;
                }
                break 0;
            }
            step!(0);
            step!(1);
            // Both lanes used: advance each by the double step, as `Rotor::advance` does.
            let ns = [s[0] * c2 + c[0] * s2, s[1] * c2 + c[1] * s2];
            c = [c[0] * c2 - s[0] * s2, c[1] * c2 - s[1] * s2];
            s = ns;
            taken += 2;
        };
        if consumed == 1 {
            // Lane 0 was used: it moves on to the measurement after lane 1's.
            let s0 = s[0] * c2 + c[0] * s2;
            let c0 = c[0] * c2 - s[0] * s2;
            (self.sensor.s0, self.sensor.c0, self.sensor.s1, self.sensor.c1) = (s[1], c[1], s0, c0);
            taken += 1;
        } else {
            (self.sensor.s0, self.sensor.c0, self.sensor.s1, self.sensor.c1) = (s[0], c[0], s[1], c[1]);
        }
        self.gyro = Phasor { s: gs, c: gc };
        self.k0 = k0;
        (self.a, self.g[0], self.g[1]) = (a, g0, slope);
        (acc, taken)
    }
}

/// The pseudonoise residuals of `sensor`'s measurements over `span`, with the attitude propagated
/// from `gyro` by `mode`.
///
/// # Errors
/// [`Error::EmptySpan`], [`Error::InvertedSpan`] or [`Error::OutsideSchedule`] for a span that
/// selects no measurement or one the sensor's schedule lacks; [`Error::Unresolvable`] when a
/// measurement or a gyro sample it needs has a time `t` so far from 0 that the compensated
/// time tags cannot place it within the gyro interval to one part in 2²⁰ (`ε²·|t|` above
/// `2⁻²⁰` times the interval: `|t|` beyond about `7·10⁷` s for a 1 s interval in `f32`, beyond
/// `2·10²⁵` s in `f64`); [`Error::InsufficientGyroData`] when
/// a bounded gyro schedule lacks the samples a measurement needs (for extrapolation: two samples
/// at or before the first measurement; for interpolation: one at or before the first and one at or
/// after the last; for cubic interpolation two on each side, for quadratic extrapolation three at
/// or before, see [`Schedule::stencil`]); [`Error::OutOfReach`] when an unbounded gyro schedule cannot place samples
/// around a measurement (their index would exceed `i64` or their time the float range);
/// [`Error::OutOfRange`] naming `count` for a [`Span::Indices`] whose last index exceeds `i64`
/// (or that holds more than `2⁶³` indices).
///
/// # Example
/// ```
/// use pseudonoise::*;
/// // Unit vibration (time in periods), gyro every 0.3 periods, sensor every 0.0731 periods.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
/// let stream = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(10_000))?;
/// let stats = stream.summary().statistics().unwrap();
/// assert_eq!(stats.count, 10_000);
/// // The closed form for interpolation at cadence 0.3 gives 0.2121 (docs/theory.md).
/// assert!((stats.std - 0.2121).abs() < 0.002);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub fn residuals<T, V, G, S>(
    vibration: V,
    gyro: G,
    sensor: S,
    mode: Propagation,
    span: Span<T>,
) -> Result<Residuals<T, V, G, S>, Error>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T>,
    S: AttitudeSensor<T>,
{
    let (first, last) = span.resolve(sensor.schedule())?;
    let gs = gyro.schedule();
    if !mode.is_linear() {
        check_stencils(gs, sensor.schedule(), mode, first, last)?;
    }
    for j in [first, last].into_iter().filter(|_| mode.is_linear()) {
        let t = sensor.schedule().tag(j);
        let (k0, k1) = gs.sample_indices(mode, t);
        if !(gs.contains(k0) && gs.contains(k1)) {
            return Err(Error::InsufficientGyroData { mode, time: t.value().as_f64() });
        }
        // Even an unbounded schedule has only i64 indices and finite times: a measurement beyond
        // its reach (the chosen samples are not finite, or do not bracket or precede the time)
        // cannot be propagated.
        let finite = gs.tag(k0).value().finite() && gs.tag(k1).value().finite();
        let reached = finite
            && match mode {
                Propagation::Interpolate => gs.tag(k0).le(t) && t.le(gs.tag(k1)),
                Propagation::Extrapolate => gs.tag(k1).le(t) && !gs.tag(k1.saturating_add(1)).le(t),
                // Checked by `check_stencils` (this loop runs for the linear schemes only).
                Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => true,
            };
        if !reached && gs.count().is_none() {
            return Err(Error::OutOfReach { time: t.value().as_f64(), interval: gs.interval().as_f64() });
        }
    }
    // The compensated time tags must resolve the gyro interval: a `Time` carries about
    // `ε²·|t|` of absolute precision (its low part is a float of at most half an ulp of the high
    // part), and the position of a measurement within its gyro interval must be known to one
    // part in 2²⁰ of the interval; otherwise two gyro samples could share a time and the
    // propagation divide 0 by 0 (found in `f32` far from t = 0).
    let eps = T::epsilon();
    let part = T::of(1.0 / 1_048_576.0);
    for j in [first, last].into_iter().filter(|_| mode.is_linear()) {
        let t = sensor.schedule().tag(j);
        let (k0, k1) = gs.sample_indices(mode, t);
        for (index, time) in [(j, t), (k0, gs.tag(k0)), (k1, gs.tag(k1))] {
            // Written so that a NaN time is refused too.
            let resolved = time.value().abs() * eps * eps <= gs.interval() * part;
            if !resolved {
                return Err(Error::Unresolvable {
                    index,
                    time: time.value().as_f64(),
                    interval: gs.interval().as_f64(),
                });
            }
        }
    }
    Ok(Residuals {
        mode,
        next: first,
        last,
        done: false,
        cache: None,
        wide: [None; 4],
        fast: Fast::new(&vibration, &gyro, &sensor, mode),
        vibration,
        gyro,
        sensor,
        _t: PhantomData,
    })
}

/// The coverage checks of [`residuals`] for the higher-order schemes: every stencil sample of
/// the first and last measurement must exist (bounded schedule), be reachable and finite
/// (unbounded schedule), and the tags must resolve the gyro interval.
fn check_stencils<T: Real>(
    gs: &Schedule<T>,
    ss: &Schedule<T>,
    mode: Propagation,
    first: i64,
    last: i64,
) -> Result<(), Error> {
    let eps = T::epsilon();
    let part = T::of(1.0 / 1_048_576.0);
    for j in [first, last] {
        let t = ss.tag(j);
        let (k0, kn) = check_stencil_at(gs, mode, t)?;
        for (index, time) in [(j, t), (k0, gs.tag(k0)), (kn, gs.tag(kn))] {
            // Written so that a NaN time is refused too.
            let resolved = time.value().abs() * eps * eps <= gs.interval() * part;
            if !resolved {
                return Err(Error::Unresolvable {
                    index,
                    time: time.value().as_f64(),
                    interval: gs.interval().as_f64(),
                });
            }
        }
    }
    Ok(())
}

/// The stencil of `mode` at `t` (first and last index) if the gyro schedule holds it: every
/// sample exists ([`Error::InsufficientGyroData`] otherwise) and, for an unbounded schedule, the
/// samples are finite and around (interpolating) or before (extrapolating) `t`
/// ([`Error::OutOfReach`] otherwise).
pub(crate) fn check_stencil_at<T: Real>(
    gs: &Schedule<T>,
    mode: Propagation,
    t: Time<T>,
) -> Result<(i64, i64), Error> {
    let (k0, n) = gs.stencil(mode, t);
    let kn = k0.saturating_add(n as i64 - 1);
    if !(gs.contains(k0) && gs.contains(kn)) {
        return Err(Error::InsufficientGyroData { mode, time: t.value().as_f64() });
    }
    let finite = gs.tag(k0).value().finite() && gs.tag(kn).value().finite();
    // Saturated indices would repeat a sample.
    let distinct = kn - k0 == n as i64 - 1;
    let reached = finite
        && distinct
        && if mode.interpolates() {
            gs.tag(k0).le(t) && t.le(gs.tag(kn))
        } else {
            gs.tag(kn).le(t) && !gs.tag(kn.saturating_add(1)).le(t)
        };
    if !reached && gs.count().is_none() {
        return Err(Error::OutOfReach { time: t.value().as_f64(), interval: gs.interval().as_f64() });
    }
    Ok((k0, kn))
}

impl<T, V, G, S> Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T>,
    S: AttitudeSensor<T>,
{
    /// The propagation mode in use.
    pub fn mode(&self) -> Propagation {
        self.mode
    }

    /// Consumes the stream into a [`Summary`] of the pseudonoise values: exactly
    /// `Summary::of(stream.map(|r| r.pseudonoise))` (the same blocks, the same operations, the
    /// same bits), but on the incremental path the block sums are accumulated inside the
    /// incremental runs themselves, several times faster than through `fold`
    /// (`docs/performance.md`). For one long run on several cores see
    /// [`Residuals::summary_by_chunks`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{analytic::incommensurate_std, *};
    /// // Gyro at cadence 0.57 (the extrapolation peak of Figure 5), sensor incommensurate with it.
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let gyro = Gyro::ideal(Schedule::new(0.0, 0.57)?);
    /// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
    /// let s = residuals(&v, &gyro, &sensor, Propagation::Extrapolate, Span::first(100_000))?.summary();
    /// assert_eq!(s.count(), 100_000);
    /// let predicted = incommensurate_std(0.57, Propagation::Extrapolate)?;
    /// // 7310 vibration periods: the finite record is within 0.1% of the long-run value.
    /// assert!((s.std().unwrap_or(0.0) / predicted - 1.0).abs() < 1e-3);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn summary(mut self) -> Summary<T> {
        if self.fast.is_none() {
            return Summary::of(self.map(|r| r.pseudonoise));
        }
        // The block path of `Summary::of` fused into the incremental runs: the same blocks (every
        // `len` values from the first) and the same operations on them, so the same bits as
        // `Summary::of` over the values, but each block's sums are the run's accumulator, in
        // registers, and a run never crosses a block's end (no per-value block test).
        let len = crate::stats::block_len::<T>();
        let mut summary = Summary::new();
        let mut block = Block::empty();
        while !self.done {
            if block.n == len {
                summary = summary.with_block(block);
                block = Block::empty();
            }
            if block.n > 0
                && let Some(mut fast) = self.fast.take()
            {
                let first = self.next;
                let remaining = self.last.abs_diff(first).saturating_add(1);
                let run = remaining.min(u64::from(fast.left)).min(u64::from(len - block.n));
                let (fast_before, block_before) = (fast, block);
                let uncounted = |mut b: Block<T>, _, measured, expected| {
                    b.push_uncounted(measured - expected);
                    b
                };
                let mut taken = if fast.len == 2 {
                    fast.run_copy(run, &mut block, uncounted)
                } else {
                    fast.run_copy_stencil(run, &mut block, uncounted)
                };
                if !block.sum_is_finite() {
                    // A non-finite value, or an overflow, in this run (or before it): the same
                    // steps again from the same state, counting the non-finite values.
                    (fast, block) = (fast_before, block_before);
                    let counted = |mut b: Block<T>, _, measured, expected| {
                        b.push(measured - expected);
                        b
                    };
                    taken = if fast.len == 2 {
                        fast.run_copy(run, &mut block, counted)
                    } else {
                        fast.run_copy_stencil(run, &mut block, counted)
                    };
                }
                // `taken ≤ run ≤ left`.
                fast.left -= u32::try_from(taken).expect("a run is at most `left` steps");
                self.fast = Some(fast);
                if taken == remaining {
                    self.done = true;
                    break;
                }
                self.next = first.wrapping_add(taken as i64);
                if block.n == len {
                    continue;
                }
            }
            // A block's first value, or one the exact path must compute.
            if let Some(r) = self.next() {
                if block.n == 0 {
                    block = Block::start(r.pseudonoise);
                } else {
                    block.push(r.pseudonoise);
                }
            }
        }
        summary.with_block(block)
    }

    /// Consumes the stream into a [`Summary`] computed chunk by chunk: the measurements left in
    /// the stream are cut into consecutive chunks of `chunk` measurements (the last one
    /// shorter; `chunk = 0` means one chunk), each chunk is summarised as its own stream by
    /// [`Residuals::summary`], and the chunk summaries are merged in chunk order with
    /// [`Summary::merge`]. With the `rayon` feature the chunks run on rayon's current thread
    /// pool (both cores of a two-core machine for one long run); without it, one after the other
    /// on the calling thread.
    ///
    /// The chunk boundaries depend on `chunk` only, never on the scheduler, so the result is the
    /// same, bit for bit, for any number of threads (and without `rayon`): it is exactly
    /// [`sweep::summary_by_chunks`](crate::sweep::summary_by_chunks) over streams built by
    /// [`residuals`] for each chunk's [`Span::Indices`]. It differs from [`Residuals::summary`]
    /// of the whole stream at the rounding level: each chunk starts its incremental evaluation
    /// afresh from the exact phase (see [`Residuals`]), and the merge of chunk statistics rounds
    /// differently from the block sums. Chunks of 10⁴–10⁶ measurements keep the per-chunk set-up
    /// (one exact evaluation, a few thousand instructions) negligible. Allocates one vector of
    /// the chunk summaries (needs the `alloc` feature).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::*;
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let gyro = Gyro::ideal(Schedule::new(0.0, 0.57)?);
    /// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
    /// let stream = || residuals(&v, &gyro, &sensor, Propagation::Extrapolate, Span::first(300_000));
    /// let chunked = stream()?.summary_by_chunks(65_536);
    /// let whole = stream()?.summary();
    /// assert_eq!((chunked.count(), chunked.non_finite()), (300_000, 0));
    /// // The same statistics to rounding (std ≈ 1.8 here).
    /// assert!((chunked.std().unwrap_or(0.0) - whole.std().unwrap_or(1.0)).abs() < 1e-12);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[cfg(feature = "alloc")]
    pub fn summary_by_chunks(self, chunk: u64) -> Summary<T>
    where
        T: Send,
        V: Sync,
        G: Sync,
        S: Sync,
    {
        if self.done {
            return Summary::new();
        }
        let (first, last) = (self.next, self.last);
        let Some(count) = last.abs_diff(first).checked_add(1) else {
            // All 2⁶⁴ indices: not a count of `u64`; one sequential pass.
            return self.summary();
        };
        let chunk = if chunk == 0 { count } else { chunk.min(count) };
        let Ok(chunks) = usize::try_from(count.div_ceil(chunk)) else {
            // More chunks than addressable memory: one sequential pass.
            return self.summary();
        };
        let (vibration, gyro, sensor, mode) = (&self.vibration, &self.gyro, &self.sensor, self.mode);
        let parts = crate::sweep::map_indexed(chunks, |i| {
            let offset = i as u64 * chunk;
            let len = chunk.min(count - offset);
            // Both ends lie within the validated span, so no check can fail and the coverage
            // of the whole span covers the chunk (the schedules are monotone).
            let start = first.wrapping_add(offset as i64);
            Residuals {
                mode,
                next: start,
                last: start.wrapping_add((len - 1) as i64),
                done: false,
                cache: None,
                wide: [None; 4],
                fast: Fast::new(vibration, gyro, sensor, mode),
                vibration,
                gyro,
                sensor,
                _t: PhantomData,
            }
            .summary()
        });
        let mut total = Summary::new();
        for part in &parts {
            total.merge(part);
        }
        total
    }

    /// Residual `j` by the direct formulas (one truth evaluation per sensor and gyro sample);
    /// re-anchors the incremental state when there is one. Kept out of line so that the
    /// incremental step inlines into the caller's loop.
    #[inline(never)]
    fn exact(&mut self, j: i64) -> Residual<T> {
        let m = self.sensor.measure(&self.vibration, j);
        if !self.mode.is_linear() {
            let (first, n) = self.gyro.schedule().stencil(self.mode, m.time);
            let stencil = self.stencil(first, n);
            let expected = propagate_stencil(&stencil[..n], m.time);
            if let Some(fast) = self.fast.as_mut() {
                fast.anchor(self.sensor.schedule(), self.gyro.schedule(), j, m.time, first);
            }
            return Residual {
                index: j,
                time: m.time,
                measured: m.value,
                expected,
                pseudonoise: m.value - expected,
            };
        }
        let (k0, _) = self.gyro.schedule().sample_indices(self.mode, m.time);
        let (s0, s1) = self.samples(k0);
        let expected = propagate(&s0, &s1, m.time);
        if let Some(fast) = self.fast.as_mut() {
            fast.anchor(self.sensor.schedule(), self.gyro.schedule(), j, m.time, k0);
        }
        Residual { index: j, time: m.time, measured: m.value, expected, pseudonoise: m.value - expected }
    }

    /// The `n ≤ 4` gyro samples from `first` on, reusing those of the previous stencil.
    fn stencil(&mut self, first: i64, n: usize) -> [GyroSample<T>; 4] {
        let previous = self.wide;
        let mut out = [GyroSample { index: first, time: Time::new(T::zero()), angle: T::zero() }; 4];
        for (i, slot) in out.iter_mut().enumerate().take(n) {
            let k = first.saturating_add(i as i64);
            *slot = match previous.iter().flatten().find(|s| s.index == k) {
                Some(s) => *s,
                None => self.gyro.sample(&self.vibration, k),
            };
            self.wide[i] = Some(*slot);
        }
        out
    }

    #[inline]
    fn samples(&mut self, k0: i64) -> (GyroSample<T>, GyroSample<T>) {
        let pair = match self.cache {
            Some((a, b)) if a.index == k0 => (a, b),
            Some((_, b)) if b.index == k0 => (b, self.gyro.sample(&self.vibration, k0.saturating_add(1))),
            _ => (
                self.gyro.sample(&self.vibration, k0),
                self.gyro.sample(&self.vibration, k0.saturating_add(1)),
            ),
        };
        self.cache = Some(pair);
        pair
    }
}

impl<T, V, G, S> Iterator for Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T>,
    S: AttitudeSensor<T>,
{
    type Item = Residual<T>;

    #[inline]
    fn next(&mut self) -> Option<Residual<T>> {
        if self.done {
            return None;
        }
        let j = self.next;
        if j == self.last {
            self.done = true;
        } else {
            self.next += 1;
        }
        if let Some(fast) = self.fast.as_mut()
            && let Some((measured, expected)) = match fast.step() {
                None if fast.left == 0 => fast.reanchor(self.sensor.schedule(), self.gyro.schedule(), j),
                value => value,
            }
        {
            // Exact tags: the tag is the grid time.
            let ss = self.sensor.schedule();
            let time = Time::on_grid(ss.start(), ss.interval(), j);
            return Some(Residual { index: j, time, measured, expected, pseudonoise: measured - expected });
        }
        Some(self.exact(j))
    }

    /// The incremental state is moved into locals for runs of incremental steps, so that it lives
    /// in registers rather than in the iterator (the out-of-line exact step would otherwise force
    /// it through memory on every step).
    #[inline]
    fn fold<B, F>(mut self, init: B, mut f: F) -> B
    where
        F: FnMut(B, Residual<T>) -> B,
    {
        let mut acc = init;
        while !self.done {
            if let Some(mut fast) = self.fast.take() {
                let first = self.next;
                // The run ends at the span's end or when the re-anchoring budget is spent.
                let remaining = self.last.abs_diff(first).saturating_add(1);
                let run = remaining.min(u64::from(fast.left));
                let ss = *self.sensor.schedule();
                // Indices that convert to `T` exactly (checked once per run) take the
                // grid-time formula without `Time::on_grid`'s remainder: that branch, inlined
                // into this loop, halved its speed (measured in `benches/residuals.rs`).
                let exact =
                    (first.unsigned_abs().max(self.last.unsigned_abs()) as f64) < 2.0 / T::epsilon().as_f64();
                // Plain grid sums finite at both ends of the span are finite in between (the
                // sum is monotone in the index): no overflow branch per residual either, so a
                // consumer that ignores the time does not pay for it.
                let plain = |j: i64| (ss.start() + ss.interval() * T::of(j as f64)).finite();
                let in_range = exact && plain(first) && plain(self.last);
                let taken;
                // One loop per grid formula, so that the choice is not made per residual.
                macro_rules! run_with {
                    ($grid:path) => {{
                        let step = |acc, i: u64, measured, expected| {
                            // ≤ last, so no overflow.
                            let j = first.wrapping_add(i as i64);
                            let time = $grid(ss.start(), ss.interval(), j);
                            f(
                                acc,
                                Residual {
                                    index: j,
                                    time,
                                    measured,
                                    expected,
                                    pseudonoise: measured - expected,
                                },
                            )
                        };
                        if fast.len == 2 {
                            fast.run(run, acc, step)
                        } else {
                            fast.run_stencil(run, acc, step)
                        }
                    }};
                }
                (acc, taken) = if in_range {
                    run_with!(Time::on_grid_in_range)
                } else if exact {
                    run_with!(Time::on_grid_exact_index)
                } else {
                    run_with!(Time::on_grid)
                };
                // `taken ≤ run ≤ left`.
                fast.left -= u32::try_from(taken).expect("a run is at most `left` steps");
                self.fast = Some(fast);
                if taken == remaining {
                    self.done = true;
                    break;
                }
                self.next = first.wrapping_add(taken as i64);
            }
            if let Some(r) = self.next() {
                acc = f(acc, r);
            }
        }
        acc
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        if self.done {
            return (0, Some(0));
        }
        let n = (self.last - self.next) as u64 + 1;
        match usize::try_from(n) {
            Ok(n) => (n, Some(n)),
            Err(_) => (usize::MAX, None),
        }
    }
}

impl<T, V, G, S> core::iter::FusedIterator for Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T>,
    S: AttitudeSensor<T>,
{
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DisplacementSensor, Gyro, Sinusoid};

    fn unit() -> Sinusoid<f64> {
        Sinusoid::unit(0.3).unwrap()
    }

    #[test]
    fn eq4_by_hand() {
        // Gyro at phases 0, π/2 (cadence 0.25); a measurement at phase π/4.
        let v = Sinusoid::unit(0.0_f64).unwrap();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.125, 1.0).unwrap());
        let r = residuals(&v, &g, &s, Propagation::Interpolate, Span::first(1)).unwrap().next().unwrap();
        // θ_m = sin(π/4); expected = midpoint of sin 0 and sin π/2 = 0.5.
        assert!((r.pseudonoise - (core::f64::consts::FRAC_1_SQRT_2 - 0.5)).abs() < 1e-15);
        let r = residuals(&v, &g, &s, Propagation::Extrapolate, Span::first(1)).unwrap().next().unwrap();
        // Extrapolate from phases −π/2 and 0: slope 1/0.25 → expected = 0 + 4·0.125 = 0.5... sin(0)-sin(-π/2)=1.
        assert!((r.expected - 0.5).abs() < 1e-15);
    }

    #[test]
    fn span_errors() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1).unwrap());
        assert_eq!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::first(0)).err(),
            Some(Error::EmptySpan)
        );
        assert!(matches!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Times { start: 1.0, end: 1.0 }),
            Err(Error::InvertedSpan { .. })
        ));
        assert!(matches!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Times { start: 1.01, end: 1.02 }),
            Err(Error::EmptySpan)
        ));
        // A bounded gyro starting at t = 0 cannot extrapolate to t = 0.
        let gb = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap().with_count(100).unwrap());
        assert!(matches!(
            residuals(&v, &gb, &s, Propagation::Extrapolate, Span::first(10)),
            Err(Error::InsufficientGyroData { mode: Propagation::Extrapolate, .. })
        ));
        assert!(residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(10)).is_ok());
        // ... nor interpolate past its last sample (t = 24.75 s).
        assert!(matches!(
            residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(249)),
            Err(Error::InsufficientGyroData { .. })
        ));
        assert!(residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(248)).is_ok());
        let sb = DisplacementSensor::exact(Schedule::new(0.0, 0.1).unwrap().with_count(5).unwrap());
        assert!(matches!(
            residuals(&v, &g, &sb, Propagation::Interpolate, Span::first(6)),
            Err(Error::OutsideSchedule { index: 5, count: 5 })
        ));
    }

    #[test]
    fn window_selects_half_open_range() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.5).unwrap());
        let idx: Vec<i64> =
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Times { start: 1.0, end: 3.0 })
                .unwrap()
                .map(|r| r.index)
                .collect();
        assert_eq!(idx, vec![2, 3, 4, 5]);
    }

    /// The same sensor without the exactness promise: forces the direct (exact) path.
    struct Direct<'a>(&'a DisplacementSensor<f64>);

    impl crate::Sampled<f64> for Direct<'_> {
        fn schedule(&self) -> &Schedule<f64> {
            self.0.schedule()
        }
    }
    impl AttitudeSensor<f64> for Direct<'_> {
        fn measure<M: crate::attitude::Motion<f64, f64> + ?Sized>(
            &self,
            truth: &M,
            j: i64,
        ) -> crate::Measurement<f64> {
            self.0.measure(truth, j)
        }
    }

    /// (gyro interval, sensor interval) of the long-span accuracy tests: incommensurate, sensor
    /// faster and slower, on gyro tags, the resonances; the last keeps one gyro pair for ~3400
    /// measurements, more than a re-anchoring run.
    const LONG_SPAN_CASES: [(f64, f64); 7] = [
        (0.37, 0.0731),
        (0.2, 0.05),
        (0.4, 0.1),
        (1.0 / 1.3, 0.0311),
        (0.5 / 1.3, 0.0173),
        (0.05, 0.37),
        (3.7, 0.0011),
    ];

    /// The incremental path (rotation recurrences, re-anchored every 512 steps) against the
    /// direct path (one exact phase reduction and `sin` per value) over 2·10⁵ measurements per
    /// case, starting 10⁷ periods into the vibration. Cases: incommensurate cadences, sensor
    /// faster and slower than the gyro, measurements landing exactly on gyro tags (gyro interval
    /// a multiple of the sensor's, where extrapolation's choice of samples jumps and must be
    /// decided exactly), and the integer / half-integer resonances.
    ///
    /// Tolerance 1e-12 of the amplitude (the issue's bound): a rotation step adds ≲ 2 ulps to
    /// (sin, cos), so 512 steps stay ≈ 1e-13; the expected value differs from the direct one by
    /// the rounding of the time offset (≲ 1e-15 of a gyro interval times the slope).
    #[test]
    fn incremental_matches_direct_over_long_span() {
        let v = Sinusoid::new(2.5_f64, 1.3, 0.7).unwrap();
        let t0 = 1e7 / 1.3;
        let mut worst = 0.0_f64;
        for (gi, si) in LONG_SPAN_CASES {
            let g = Gyro::ideal(Schedule::new(t0 + 0.01, gi).unwrap());
            let exact = DisplacementSensor::exact(Schedule::new(t0 + 0.01 + 2.0 * gi, si).unwrap());
            for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
                let fast = residuals(&v, &g, &exact, mode, Span::first(200_000)).unwrap();
                assert!(fast.fast.is_some());
                let direct = residuals(&v, &g, Direct(&exact), mode, Span::first(200_000)).unwrap();
                assert!(direct.fast.is_none());
                for (f, d) in fast.zip(direct) {
                    assert_eq!((f.index, f.time), (d.index, d.time));
                    let err = (f.measured - d.measured).abs().max((f.expected - d.expected).abs());
                    worst = worst.max(err);
                    assert!(err < 1e-12 * 2.5, "{gi} {si} {mode:?} j={}: {err:e}", f.index);
                    // And against the textbook formula, whose own argument at t ≈ 7.7·10⁶ s is
                    // rounded to ~1e-8 rad (ulp of 6·10⁷ rad plus the rounding of t): ×2.5 ≈ 3e-8.
                    let direct_sin = 2.5 * (2.0 * core::f64::consts::PI * 1.3 * f.time.value() + 0.7).sin();
                    assert!((f.measured - direct_sin).abs() < 1e-7);
                }
            }
        }
        assert!(worst > 0.0, "the incremental path was not exercised");
        // Measured: 3.6e-13 (absolute, A = 2.5) with 512-step runs.
        assert!(worst < 2e-13 * 2.5, "worst {worst:e}");
    }

    /// [`incremental_matches_direct_over_long_span`] for the higher-order schemes: the stencil's
    /// angles by the gyro recurrence, shifted per gyro tag crossed, and the Lagrange weights of
    /// the tracked offset, against the direct path (exact phase reduction and `sin` per sample,
    /// the stencil chosen by `Schedule::stencil`, weights on the tags by `propagate_stencil`).
    /// Same cases, same span, same start 10⁷ periods in, same 1e-12 bound of the amplitude: the
    /// angles carry the same few-ulp recurrence error as the linear schemes', the weights are
    /// O(1) (|w| ≤ 3), and the offset's rounding moves the polynomial by its slope (≤ a few
    /// A·2π per gyro interval) times ≲ 1e-15 of an interval.
    #[test]
    fn incremental_matches_direct_over_long_span_higher_order() {
        let v = Sinusoid::new(2.5_f64, 1.3, 0.7).unwrap();
        let t0 = 1e7 / 1.3;
        let mut worst = 0.0_f64;
        for (gi, si) in LONG_SPAN_CASES {
            let g = Gyro::ideal(Schedule::new(t0 + 0.01, gi).unwrap());
            let exact = DisplacementSensor::exact(Schedule::new(t0 + 0.01 + 3.0 * gi, si).unwrap());
            for mode in [Propagation::CubicInterpolate, Propagation::QuadraticExtrapolate] {
                let fast = residuals(&v, &g, &exact, mode, Span::first(200_000)).unwrap();
                assert!(fast.fast.is_some());
                let direct = residuals(&v, &g, Direct(&exact), mode, Span::first(200_000)).unwrap();
                assert!(direct.fast.is_none());
                let mut case_worst = 0.0_f64;
                for (f, d) in fast.zip(direct) {
                    assert_eq!((f.index, f.time), (d.index, d.time));
                    let err = (f.measured - d.measured).abs().max((f.expected - d.expected).abs());
                    worst = worst.max(err);
                    case_worst = case_worst.max(err);
                    assert!(err < 1e-12 * 2.5, "{gi} {si} {mode:?} j={}: {err:e}", f.index);
                }
                // The steps taken incrementally (an exact or re-anchored step leaves `left` at
                // `REANCHOR_STENCIL`): all but the re-anchorings and the measurements on gyro tags
                // (every 4th in the case 0.4 / 0.1) while the sensor is the faster; none when
                // each measurement crosses several gyro tags (0.05 / 0.37).
                let mut it = residuals(&v, &g, &exact, mode, Span::first(200_000)).unwrap();
                let mut incremental = 0;
                while it.next().is_some() {
                    if it.fast.is_some_and(|f| f.left > 0 && f.left < REANCHOR_STENCIL) {
                        incremental += 1;
                    }
                }
                assert!(si > gi || incremental >= 150_000, "{gi} {si} {mode:?}: {incremental}");
                assert!(case_worst > 0.0 || incremental == 0);
            }
        }
        assert!(worst > 0.0, "the incremental path was not exercised");
        // Measured: 1.55e-13 (absolute, A = 2.5: 6.2e-14 of the amplitude) with the offset
        // compensated and 128-step runs; 1.16e-12 before either (512-step runs, `a` by plain
        // additions: quadratic extrapolation at 0.37 / 0.0731, whose polynomial at u ∈ [2, 3)
        // is about 3× steeper than the linear schemes' line).
        assert!(worst < 1e-13 * 2.5, "worst {worst:e}");
    }

    /// `fold` (behind `sum`, `for_each`, `summary`) runs the incremental steps on local copies of
    /// the state; it must yield exactly what repeated `next` calls yield.
    #[test]
    fn fold_equals_next() {
        let v = Sinusoid::new(1.5_f64, 0.9, 0.2).unwrap();
        for (gi, si) in [(0.37, 0.0731), (0.2, 0.05), (0.05, 0.37)] {
            let g = Gyro::ideal(Schedule::new(0.01, gi).unwrap());
            let s = DisplacementSensor::exact(Schedule::new(0.8, si).unwrap());
            for mode in Propagation::ALL {
                for n in [1, 2, 255, 256, 257, 10_000] {
                    let mut by_next = Vec::new();
                    // A `for` loop calls `next` (not `fold`).
                    for r in residuals(&v, &g, &s, mode, Span::first(n)).unwrap() {
                        by_next.push(r);
                    }
                    let mut by_fold = Vec::new();
                    residuals(&v, &g, &s, mode, Span::first(n)).unwrap().for_each(|r| by_fold.push(r));
                    assert_eq!(by_next, by_fold, "{gi} {si} {mode:?} {n}");
                    // A partly consumed stream folds the rest.
                    let mut it = residuals(&v, &g, &s, mode, Span::first(n)).unwrap();
                    let head: Vec<_> = it.by_ref().take(n as usize / 3).collect();
                    let tail: Vec<_> = it.collect();
                    assert_eq!([head, tail].concat(), by_next);
                }
            }
        }
    }

    /// `Residuals::summary` fuses the block statistics into the incremental runs; it must give
    /// exactly what `Summary::of` gives over the same values taken one by one with `next` (a
    /// different route: the values through memory, the generic block loop with its own block
    /// test). Cases: measurements landing on gyro tags (the exact path inside a block), spans
    /// around the block length and the re-anchoring run, a partly consumed stream, both modes.
    #[test]
    fn summary_equals_summary_of_the_values() {
        let v = Sinusoid::new(1.5_f64, 0.9, 0.2).unwrap();
        for (gi, si) in [(0.37, 0.0731), (0.2, 0.05), (3.7, 0.0011)] {
            let g = Gyro::ideal(Schedule::new(0.01, gi).unwrap());
            let s = DisplacementSensor::exact(Schedule::new(0.8, si).unwrap());
            for mode in Propagation::ALL {
                for (n, skip) in
                    [(1, 0), (2, 0), (255, 0), (256, 0), (257, 0), (513, 0), (20_000, 0), (20_000, 77)]
                {
                    let stream = || residuals(&v, &g, &s, mode, Span::first(n)).unwrap();
                    let mut values = Vec::new();
                    for r in stream().skip(skip) {
                        values.push(r.pseudonoise);
                    }
                    let reference = Summary::of(values.iter().copied());
                    let mut it = stream();
                    for _ in 0..skip {
                        it.next();
                    }
                    assert!(it.fast.is_some());
                    assert_eq!(it.summary(), reference, "{gi} {si} {mode:?} {n} {skip}");
                }
            }
        }
        // Amplitude 8·10³⁰⁷, gyro every 1.37 s (the fast path's own limit, 2A/Δt finite, holds):
        // extrapolating to `a` up to 2Δt past the older sample, eq. 4's line reaches up to
        // θ₀ + 2(θ₁ − θ₀), beyond the float range for gyro pairs far apart in angle, so some
        // residuals are ±∞ or NaN. The fused path counts them without a per-value test (a run
        // whose running sum turns non-finite is summed again, counting); the count must be the
        // one of the values themselves, and neither 0 nor all.
        let huge = Sinusoid::new(8e307_f64, 0.9, 0.2).unwrap();
        let g = Gyro::ideal(Schedule::new(0.01, 1.37).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(3.0, 0.0731).unwrap());
        let mode = Propagation::Extrapolate;
        let stream = || residuals(&huge, &g, &s, mode, Span::first(5000)).unwrap();
        let mut values = Vec::new();
        for r in stream() {
            values.push(r.pseudonoise);
        }
        let bad = values.iter().filter(|x| !x.is_finite()).count() as u64;
        assert!(bad > 0 && bad < 5000, "{bad}");
        assert!(stream().fast.is_some());
        let (fused, reference) = (stream().summary(), Summary::of(values.iter().copied()));
        assert_eq!((fused.count(), fused.non_finite()), (reference.count(), bad));
    }

    #[test]
    fn span_ending_at_the_last_index() {
        // The incremental run must not step past i64::MAX.
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 1e-300).unwrap());
        let span = Span::Indices { first: i64::MAX - 599, count: 600 };
        let stream = residuals(&v, &g, &s, Propagation::Interpolate, span).unwrap();
        assert_eq!(stream.fold(0, |n, _| n + 1), 600);
    }

    #[test]
    fn cache_gives_same_result_as_fresh_samples() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.01, 0.37).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.05).unwrap());
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            for r in residuals(&v, &g, &s, mode, Span::first(500)).unwrap() {
                let (k0, k1) = g.schedule().sample_indices(mode, r.time);
                let e = propagate(&g.sample(&v, k0), &g.sample(&v, k1), r.time);
                // The incremental path differs from the direct formula by rounding only.
                assert!((e - r.expected).abs() < 1e-13, "{e} vs {}", r.expected);
            }
        }
    }
}
