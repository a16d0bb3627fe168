//! Propagating gyro data to a measurement time with a rate held constant between samples.

use crate::real::Real;
use crate::sample::GyroSample;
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
