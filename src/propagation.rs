//! Propagating gyro data to a measurement time with a rate held constant between samples.

use crate::real::Real;
use crate::sensor::{GyroSample, Schedule};
use crate::time::Time;

/// How the attitude between gyro samples is estimated (the paper's eq. 4).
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
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Propagation {
    /// Linear interpolation between the gyro samples at or before and after the measurement:
    /// post-processing, the paper's batch-least-squares case. `u = (t − t₀)/(t₁ − t₀) ∈ [0, 1]`.
    Interpolate,
    /// Linear extrapolation from the two most recent gyro samples (a sample whose tag equals the
    /// measurement time counts as available): real time, the paper's EKF case. `u ∈ [1, 2]`.
    Extrapolate,
}

impl Propagation {
    /// The indices `(k₀, k₁)`, `k₁ = k₀ + 1`, of the two gyro samples this mode uses at time `t`.
    ///
    /// Interpolation takes the last sample at or before `t` and the next one (at a sample's own
    /// tag the result does not depend on the other sample; at the end of a bounded schedule the
    /// previous one is taken instead). Extrapolation takes the last sample at or before `t` and
    /// the one before it.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Propagation, Schedule, Time};
    /// let gyro = Schedule::new(0.0_f64, 1.0)?; // gyro samples at t = k seconds
    /// let t = Time::new(2.5);
    /// assert_eq!(Propagation::Interpolate.sample_indices(&gyro, t), (2, 3));
    /// assert_eq!(Propagation::Extrapolate.sample_indices(&gyro, t), (1, 2));
    /// // At a sample's own tag that sample counts as available...
    /// assert_eq!(Propagation::Extrapolate.sample_indices(&gyro, Time::new(2.0)), (1, 2));
    /// // ...and at the end of a bounded schedule interpolation takes the previous sample.
    /// let bounded = gyro.with_count(3)?;
    /// assert_eq!(Propagation::Interpolate.sample_indices(&bounded, Time::new(2.0)), (1, 2));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn sample_indices<T: Real>(self, gyro: &Schedule<T>, t: Time<T>) -> (i64, i64) {
        let k = gyro.last_tag_at_or_before(t);
        match self {
            Propagation::Interpolate => {
                // Saturating: indices near ±2⁶³ only arise from absurd intervals, and must not
                // overflow there.
                if gyro.tag(k) == t && !gyro.contains(k.saturating_add(1)) {
                    (k.saturating_sub(1), k)
                } else {
                    (k, k.saturating_add(1))
                }
            }
            Propagation::Extrapolate => (k.saturating_sub(1), k),
        }
    }

    /// Lower-case name (`"interpolate"` / `"extrapolate"`), as the examples spell it.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Propagation;
    /// assert_eq!(Propagation::Interpolate.name(), "interpolate");
    /// assert_eq!(Propagation::Extrapolate.name(), "extrapolate");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Propagation::Interpolate => "interpolate",
            Propagation::Extrapolate => "extrapolate",
        }
    }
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
