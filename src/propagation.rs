//! Propagating gyro data to a measurement time with a rate held constant between samples.

use crate::real::Real;
use crate::sample::GyroSample;
use crate::time::Time;

/// How the attitude between gyro samples is estimated (the paper's eq. 4, and two higher-order
/// schemes beyond the paper).
///
/// Every scheme is a Lagrange polynomial of the integrated gyro angle through a *stencil* of
/// consecutive gyro samples, evaluated at the measurement time: the two linear schemes of the
/// paper (two samples), cubic interpolation (four samples, two on each side of the measurement)
/// and quadratic extrapolation (the last three samples). [`Propagation::stencil_len`] and
/// [`Propagation::position_offset`] describe the stencil; `docs/theory.md` (section 15) derives
/// the pseudonoise of each.
///
/// The enum is `#[non_exhaustive]`: further schemes may be added; match with a wildcard arm.
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::incommensurate_std};
/// // The paper's Figure 5 at rate cadence 0.57: extrapolation peaks at about 1.82 amplitudes,
/// // while interpolation is still rising towards its value 1 at cadence 1.
/// let interpolated = incommensurate_std(0.57_f64, Propagation::Interpolate)?;
/// let extrapolated = incommensurate_std(0.57_f64, Propagation::Extrapolate)?;
/// assert!(interpolated < 1.0);
/// assert!((extrapolated - 1.82).abs() < 0.01);
/// // At a high rate cadence the cubic scheme leaves far less than the linear one.
/// let linear = incommensurate_std(0.05_f64, Propagation::Interpolate)?;
/// let cubic = incommensurate_std(0.05_f64, Propagation::CubicInterpolate)?;
/// assert!(cubic < linear / 10.0);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Propagation {
    /// Linear interpolation between the gyro samples at or before and after the measurement:
    /// post-processing, the paper's batch-least-squares case. `u = (t − t₀)/(t₁ − t₀) ∈ [0, 1]`.
    Interpolate,
    /// Linear extrapolation from the two most recent gyro samples (a sample whose tag equals the
    /// measurement time counts as available): real time, the paper's EKF case. `u ∈ [1, 2]`.
    Extrapolate,
    /// Cubic Lagrange interpolation of the integrated angle through four gyro samples, the two
    /// at or before the measurement and the two after it (post-processing). Counted from the
    /// oldest of the four, the measurement sits at `u ∈ [1, 2]`.
    CubicInterpolate,
    /// Quadratic Lagrange extrapolation of the integrated angle through the three most recent
    /// gyro samples (real time: a rate and a constant rate derivative). Counted from the oldest
    /// of the three, the measurement sits at `u ∈ [2, 3]`.
    QuadraticExtrapolate,
}

impl Propagation {
    /// Every scheme, in declaration order.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Propagation, analytic::incommensurate_std};
    /// // At every integer cadence each scheme's rates vanish: std 1 for all four.
    /// for mode in Propagation::ALL {
    ///     assert!((incommensurate_std(3.0_f64, mode)? - 1.0).abs() < 1e-12);
    /// }
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    pub const ALL: [Propagation; 4] = [
        Propagation::Interpolate,
        Propagation::Extrapolate,
        Propagation::CubicInterpolate,
        Propagation::QuadraticExtrapolate,
    ];

    /// Lower-case name (`"interpolate"`, `"extrapolate"`, `"cubic-interpolate"`,
    /// `"quadratic-extrapolate"`), as the examples spell it; [`str::parse`] reads it back.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert_eq!(Propagation::Interpolate.name(), "interpolate");
    /// assert_eq!(Propagation::Extrapolate.name(), "extrapolate");
    /// for mode in Propagation::ALL {
    ///     assert_eq!(mode.name().parse::<Propagation>(), Ok(mode));
    /// }
    /// assert!("cubic".parse::<Propagation>().is_err());
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Propagation::Interpolate => "interpolate",
            Propagation::Extrapolate => "extrapolate",
            Propagation::CubicInterpolate => "cubic-interpolate",
            Propagation::QuadraticExtrapolate => "quadratic-extrapolate",
        }
    }

    /// Number of gyro samples the scheme's polynomial passes through (2, 2, 4, 3).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert_eq!(Propagation::CubicInterpolate.stencil_len(), 4);
    /// assert_eq!(Propagation::QuadraticExtrapolate.stencil_len(), 3);
    /// ```
    pub fn stencil_len(self) -> usize {
        match self {
            Propagation::Interpolate | Propagation::Extrapolate => 2,
            Propagation::CubicInterpolate => 4,
            Propagation::QuadraticExtrapolate => 3,
        }
    }

    /// Where the measurement sits in the stencil: the position `u` (in gyro intervals from the
    /// oldest stencil sample) lies in `[offset, offset + 1]` (0, 1, 1, 2).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert_eq!(Propagation::Interpolate.position_offset(), 0);
    /// assert_eq!(Propagation::QuadraticExtrapolate.position_offset(), 2);
    /// ```
    pub fn position_offset(self) -> usize {
        match self {
            Propagation::Interpolate => 0,
            Propagation::Extrapolate | Propagation::CubicInterpolate => 1,
            Propagation::QuadraticExtrapolate => 2,
        }
    }

    /// `true` for the schemes that use gyro samples after the measurement (post-processing).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert!(Propagation::CubicInterpolate.interpolates());
    /// assert!(!Propagation::QuadraticExtrapolate.interpolates());
    /// ```
    pub fn interpolates(self) -> bool {
        matches!(self, Propagation::Interpolate | Propagation::CubicInterpolate)
    }

    /// `true` for the paper's two straight-line schemes.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert!(Propagation::Extrapolate.is_linear());
    /// assert!(!Propagation::CubicInterpolate.is_linear());
    /// ```
    pub fn is_linear(self) -> bool {
        matches!(self, Propagation::Interpolate | Propagation::Extrapolate)
    }
}

impl core::fmt::Display for Propagation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not one of [`Propagation::name`]'s.
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, UnknownPropagation};
/// assert_eq!("spline".parse::<Propagation>(), Err(UnknownPropagation));
/// assert!(UnknownPropagation.to_string().contains("cubic-interpolate"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownPropagation;

impl core::fmt::Display for UnknownPropagation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(
            "unknown propagation scheme (expected interpolate, extrapolate, cubic-interpolate or \
             quadratic-extrapolate)",
        )
    }
}

impl core::error::Error for UnknownPropagation {}

impl core::str::FromStr for Propagation {
    type Err = UnknownPropagation;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Propagation::ALL.into_iter().find(|m| m.name() == s).ok_or(UnknownPropagation)
    }
}

/// The Lagrange weights `w_j(u) = Π_{l≠j} (u − l)/(j − l)`, `j = 0 … n−1`, of the polynomial
/// through the nodes `0, 1, …, n−1` (n ≤ 4) at position `u`; entries past `n` are zero.
#[inline]
pub(crate) fn lagrange_weights<T: Real>(n: usize, u: T) -> [T; 4] {
    let mut w = [T::zero(); 4];
    for (j, wj) in w.iter_mut().enumerate().take(n) {
        let mut num = T::one();
        let mut den = T::one();
        for l in 0..n {
            if l != j {
                num *= u - T::of(l as f64);
                den *= T::of(j as f64 - l as f64);
            }
        }
        *wj = num / den;
    }
    w
}

/// The angle at time `t` on the Lagrange polynomial through the gyro samples `stencil` (oldest
/// first, 2 to 4 of them, distinct tags): the higher-order schemes' counterpart of
/// [`propagate`]. The polynomial is built on the actual tags (which need not be equally spaced)
/// and written relative to the sample nearest `t`, so that it is exact at every sample time.
///
/// Returns the nearest sample's angle when two tags coincide (no polynomial can be formed;
/// schedules never produce equal tags), and 0 for an empty stencil.
///
/// # Example
/// ```
/// use pseudonoise::{propagate_stencil, GyroSample, Time};
/// // Samples of θ(t) = t² at t = 0, 1, 2: the quadratic through them reproduces it exactly.
/// let s: Vec<_> =
///     (0..3).map(|k| GyroSample { index: k, time: Time::new(k as f64), angle: (k * k) as f64 }).collect();
/// assert!((propagate_stencil(&s, Time::new(2.5)) - 6.25).abs() < 1e-14);
/// ```
pub fn propagate_stencil<T: Real>(stencil: &[GyroSample<T>], t: Time<T>) -> T {
    let time = |s: &GyroSample<T>| s.time;
    let Some(near) = nearest_in_stencil(stencil, time, t) else {
        return T::zero();
    };
    let mut value = T::zero();
    for (j, sj) in stencil.iter().enumerate() {
        let Some(weight) = lagrange_weight(stencil, time, j, t) else {
            return near.angle;
        };
        value += weight * (sj.angle - near.angle);
    }
    near.angle + value
}

/// The stencil sample nearest `t` (the first of equally near ones); `None` for an empty stencil.
/// The polynomial through a stencil is formed on offsets from it.
pub(crate) fn nearest_in_stencil<S, T: Real>(
    stencil: &[S],
    time: impl Fn(&S) -> Time<T>,
    t: Time<T>,
) -> Option<&S> {
    let first = stencil.first()?;
    Some(
        stencil
            .iter()
            .min_by(|a, b| {
                let (da, db) = (t.since(time(a)).abs(), t.since(time(b)).abs());
                da.partial_cmp(&db).unwrap_or(core::cmp::Ordering::Equal)
            })
            .unwrap_or(first),
    )
}

/// The Lagrange weight of stencil sample `j` at `t`, `Π_{l≠j} (t − t_l)/(t_j − t_l)`; `None` when
/// two time tags are equal (no polynomial through them).
pub(crate) fn lagrange_weight<S, T: Real>(
    stencil: &[S],
    time: impl Fn(&S) -> Time<T>,
    j: usize,
    t: Time<T>,
) -> Option<T> {
    let tj = time(stencil.get(j)?);
    let mut weight = T::one();
    for (l, sl) in stencil.iter().enumerate() {
        if l != j {
            let den = tj.since(time(sl));
            if !(den != T::zero()) {
                return None;
            }
            weight *= t.since(time(sl)) / den;
        }
    }
    Some(weight)
}

/// The angle at time `t` on the straight line through two gyro samples (the paper's eq. 4):
/// `θ₁ + (θ₁ − θ₀)/(t₁ − t₀) · (t − t₁)`.
///
/// Evaluated from whichever sample is nearer `t`, so the result is exact at both sample times,
/// and as `θ + (θ₁ − θ₀)·(Δt/(t₁ − t₀))` so that no intermediate slope overflows for closely
/// spaced tags. With equal tags no rate can be formed: the result is then the nearer sample's
/// angle (rate taken as zero); schedules never produce equal tags.
///
/// # Example
/// ```
/// use pseudonoise::{propagate, GyroSample, Time};
/// let s0 = GyroSample { index: 0, time: Time::new(0.0_f64), angle: 1.0 };
/// let s1 = GyroSample { index: 1, time: Time::new(1.0), angle: 3.0 };
/// assert_eq!(propagate(&s0, &s1, Time::new(0.5)), 2.0);  // interpolation
/// assert_eq!(propagate(&s0, &s1, Time::new(1.5)), 4.0);  // extrapolation
/// ```
#[inline]
pub fn propagate<T: Real>(s0: &GyroSample<T>, s1: &GyroSample<T>, t: Time<T>) -> T {
    let dt = s1.time.since(s0.time);
    let a = t.since(s0.time);
    let b = t.since(s1.time);
    let rise = s1.angle - s0.angle;
    if !(dt != T::zero()) {
        return if a.abs() <= b.abs() { s0.angle } else { s1.angle };
    }
    if a.abs() <= b.abs() { s0.angle + rise * (a / dt) } else { s1.angle + rise * (b / dt) }
}
