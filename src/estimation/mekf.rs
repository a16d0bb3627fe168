//! The multiplicative extended Kalman filter (Lefferts, Markley & Shuster 1982): a 6-state error
//! filter (attitude error angle, gyro bias error) around a quaternion attitude estimate.

use super::error::EstimationError;
use super::problem::{MeasurementNoise, Problem, summarize};
use crate::error::{self, Error};
use crate::real::Real;
use crate::three_axis::{ResidualSummary, StarResidual};
use crate::time::Time;
use alloc::vec::Vec;
use nalgebra::{Matrix6, UnitQuaternion, Vector3, Vector6};

/// Gyro noise the filter's process model assumes.
///
/// - `angle_random_walk` `σ_v`, rad/√s: white rate noise, so the angle error grows as `σ_v √t`;
/// - `rate_random_walk` `σ_u`, rad/s^{3/2}: white noise driving the bias, so the bias wanders as
///   `σ_u √t`.
///
/// Over a step `Δt` the discrete process noise is (Farrenkopf's model)
/// `Q_θθ = (σ_v² Δt + σ_u² Δt³/3) I`, `Q_θb = (σ_u² Δt²/2) I`, `Q_bb = σ_u² Δt I`.
///
/// # Example
/// ```
/// use pseudonoise::estimation::ProcessNoise;
/// let q = ProcessNoise::new(1e-7_f64, 1e-10)?;
/// assert_eq!(q.angle_random_walk(), 1e-7);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::ProcessNoiseRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct ProcessNoise<T> {
    arw: T,
    rrw: T,
}

impl<T: Real> ProcessNoise<T> {
    /// Angle random walk (rad/√s) and rate random walk (rad/s^{3/2}); zero is allowed for either.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] unless both are finite and ≥ 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Error;
    /// use pseudonoise::estimation::ProcessNoise;
    /// let q = ProcessNoise::new(3e-7_f64, 0.0)?; // no bias drift
    /// assert_eq!((q.angle_random_walk(), q.rate_random_walk()), (3e-7, 0.0));
    /// let bad = ProcessNoise::new(-1e-7_f64, 0.0);
    /// assert!(matches!(bad, Err(Error::Negative { parameter: "angle_random_walk", .. })));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(angle_random_walk: T, rate_random_walk: T) -> Result<Self, Error> {
        Ok(Self {
            arw: error::non_negative("angle_random_walk", angle_random_walk)?,
            rrw: error::non_negative("rate_random_walk", rate_random_walk)?,
        })
    }

    /// Angle random walk, rad/√s.
    pub fn angle_random_walk(&self) -> T {
        self.arw
    }

    /// Rate random walk, rad/s^{3/2}.
    pub fn rate_random_walk(&self) -> T {
        self.rrw
    }

    /// The discrete process noise over `dt` seconds (see the type's docs).
    fn discrete(&self, dt: T) -> Matrix6<T> {
        let v2 = self.arw * self.arw;
        let u2 = self.rrw * self.rrw;
        let dt2 = dt * dt;
        let tt = v2 * dt + u2 * dt2 * dt / T::of(3.0);
        let tb = u2 * dt2 / T::of(2.0);
        let bb = u2 * dt;
        let mut q = Matrix6::zeros();
        for i in 0..3 {
            q[(i, i)] = tt;
            q[(i, i + 3)] = tb;
            q[(i + 3, i)] = tb;
            q[(i + 3, i + 3)] = bb;
        }
        q
    }
}

impl<T: Real> Default for ProcessNoise<T> {
    /// A navigation-grade gyro: ARW 3·10⁻⁷ rad/√s (≈ 0.001°/√h), rate random walk
    /// 3·10⁻¹⁰ rad/s^{3/2}.
    fn default() -> Self {
        Self { arw: T::of(3e-7), rrw: T::of(3e-10) }
    }
}

/// The multiplicative EKF's settings (validated at construction).
///
/// State: the attitude estimate `Â` (GCI → body, quaternion) and bias estimate `b̂` (rad/s), with
/// a 6-state error `x = (δθ, δb)`, `A = exp(δθ) Â`, `b = b̂ + δb`, and its covariance `P`.
/// Observations are processed in time order, all those sharing a time tag together:
/// 1. propagate `Â`, `P` with the bias-corrected gyro rotation (interpolated rates: the
///    observation is processed once the gyro sample after it is available);
/// 2. two sequential scalar updates per star (its focal-plane angles), Joseph form;
/// 3. reset: `Â ← exp(δθ̂) Â`, `b̂ ← b̂ + δb̂`, `x ← 0`.
///
/// With `update_iterations > 1` the update at each time is iterated (an iterated EKF: the
/// measurements are re-linearised about the updated estimate), which removes the linearisation
/// error of the first updates from a poor initial attitude.
///
/// # Example
/// ```
/// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise};
/// let ekf = Mekf::<f64>::new(MeasurementNoise::new(1.0)?, ProcessNoise::default())
///     .with_initial_sigmas(1e-3, 1e-6)?
///     .with_convergence_window(200.0)?;
/// assert_eq!(ekf.convergence_window(), 200.0);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::MekfRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Mekf<T> {
    noise: MeasurementNoise<T>,
    process: ProcessNoise<T>,
    attitude_sigma: T,
    bias_sigma: T,
    window: T,
    iterations: usize,
}

/// The filter state after the update at one time.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::*;
/// use pseudonoise::three_axis::{GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
/// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
/// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
/// let gyro: Vec<_> = (0..=10)
///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
///     .collect();
/// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
/// let mut obs = Vec::new();
/// for k in 0..5 {
///     for (n, s) in stars.iter().enumerate() {
///         let d = Unit::new_normalize(*s);
///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
///     }
/// }
/// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
/// let out = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
/// let states: &[MekfState<f64>] = &out.states;
/// assert_eq!(states.len(), problem.epoch_count()); // one state per observation time
/// assert!(states.windows(2).all(|w| w[0].time.value() < w[1].time.value()));
/// assert_eq!(states[0].time, problem.first_time());
/// // The Joseph-form updates keep the covariance exactly symmetric.
/// assert!(states.iter().all(|s| s.covariance == s.covariance.transpose()));
/// # Ok::<(), EstimationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MekfState<T: Real> {
    /// Time tag of the observations just processed.
    pub time: Time<T>,
    /// Attitude estimate, GCI → body.
    pub attitude: UnitQuaternion<T>,
    /// Bias estimate, rad/s.
    pub bias: Vector3<T>,
    /// Covariance of `(δθ, δb)`: rad², rad²/s, rad²/s².
    pub covariance: Matrix6<T>,
}

/// What a filter run returns.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::*;
/// use pseudonoise::three_axis::ARCSEC_PER_RAD;
/// use pseudonoise::three_axis::{GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
/// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
/// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
/// let gyro: Vec<_> = (0..=10)
///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
///     .collect();
/// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
/// let mut obs = Vec::new();
/// for k in 0..5 {
///     for (n, s) in stars.iter().enumerate() {
///         let d = Unit::new_normalize(*s);
///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
///     }
/// }
/// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
/// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).with_convergence_window(4.0)?;
/// let out: MekfOutput<f64> = ekf.run(&problem, UnitQuaternion::from_euler_angles(0.0, 2e-4, 0.0), Vector3::zeros())?;
/// assert_eq!((out.pre_update.len(), out.post_update.len()), (15, 15));
/// // Statistics skip the first 4 s: observations at 4, 6 and 8 s remain.
/// assert_eq!(out.pre_update_statistics[0].focal_plane[0].count(), 9);
/// // The first pre-update residual is the initial 2e-4 rad (≈ 41″) error about body y: the
/// // estimate predicts the boresight star at atan2(x, z) = +2e-4 rad, it is measured at 0.
/// assert!((out.pre_update[0].residual_arcsec.x + 2e-4 * ARCSEC_PER_RAD).abs() < 1e-6);
/// # Ok::<(), EstimationError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MekfOutput<T: Real> {
    /// The state before the first update: the initial attitude and bias at the first
    /// observation time, with the initial covariance.
    pub initial: MekfState<T>,
    /// The post-update state at every observation time, in time order.
    pub states: Vec<MekfState<T>>,
    /// Pre-update residuals (propagated estimate), one per observation, in time order.
    pub pre_update: Vec<StarResidual<T>>,
    /// Post-update residuals (after the reset), one per observation, in time order.
    pub post_update: Vec<StarResidual<T>>,
    /// Statistics of the pre-update residuals per tracker and axis, omitting the convergence
    /// window.
    pub pre_update_statistics: Vec<ResidualSummary<T>>,
    /// Statistics of the post-update residuals per tracker and axis, omitting the convergence
    /// window.
    pub post_update_statistics: Vec<ResidualSummary<T>>,
}

impl<T: Real> MekfOutput<T> {
    /// The final state.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::*;
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
    /// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
    /// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let out = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// assert_eq!(out.last().time, Time::new(8.0));
    /// assert_eq!(out.last(), &out.states[out.states.len() - 1]);
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn last(&self) -> &MekfState<T> {
        // A run always updates at least once; a hand-built output with no states (the fields
        // are public) falls back on the state the filter started from, so this never panics.
        self.states.last().unwrap_or(&self.initial)
    }
}

impl<T: Real> Default for Mekf<T> {
    fn default() -> Self {
        Self::new(MeasurementNoise::default(), ProcessNoise::default())
    }
}

impl<T: Real> Mekf<T> {
    /// A filter with initial sigmas 10⁻³ rad (attitude, per axis) and 10⁻⁶ rad/s (bias), a 200 s
    /// convergence window (the paper's), and one update pass per time (the standard EKF).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise};
    /// let ekf = Mekf::new(MeasurementNoise::new(2.0_f64)?, ProcessNoise::default());
    /// assert_eq!(ekf.convergence_window(), 200.0); // the paper's
    /// assert!((ekf.noise().sigma_arcsec() - 2.0).abs() < 1e-12);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn new(noise: MeasurementNoise<T>, process: ProcessNoise<T>) -> Self {
        Self {
            noise,
            process,
            attitude_sigma: T::of(1e-3),
            bias_sigma: T::of(1e-6),
            window: T::of(200.0),
            iterations: 1,
        }
    }

    /// Initial 1σ of the attitude (rad, per axis) and of the bias (rad/s, per axis).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] unless both are finite and > 0.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::*;
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
    /// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
    /// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).with_initial_sigmas(1e-2, 1e-5)?;
    /// let out = ekf.run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// // After the first update the attitude variance has dropped below the prior 1e-4 rad²; the
    /// // bias variance is still the prior 1e-10 (rad/s)²: one time says nothing about a rate.
    /// let p = out.states[0].covariance;
    /// assert!(p[(0, 0)] < 1e-4);
    /// assert!((p[(3, 3)] - 1e-10).abs() < 1e-20);
    /// assert!(ekf.with_initial_sigmas(0.0, 1e-5).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_initial_sigmas(mut self, attitude_rad: T, bias_rad_per_s: T) -> Result<Self, Error> {
        self.attitude_sigma = error::positive("attitude_sigma", attitude_rad)?;
        self.bias_sigma = error::positive("bias_sigma", bias_rad_per_s)?;
        Ok(self)
    }

    /// Seconds after the first observation whose residuals the statistics omit.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] unless finite and ≥ 0.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::*;
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
    /// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
    /// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
    /// let count = |window: f64| -> Result<u64, Box<dyn std::error::Error>> {
    ///     let out = ekf.with_convergence_window(window)?.run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    ///     Ok(out.pre_update_statistics[0].focal_plane[0].count())
    /// };
    /// // Observations at 0, 2, 4, 6, 8 s, three stars each; those at or after first + window count.
    /// assert_eq!(count(0.0)?, 15);
    /// assert_eq!(count(5.0)?, 6);
    /// assert_eq!(count(200.0)?, 0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_convergence_window(mut self, seconds: T) -> Result<Self, Error> {
        self.window = error::non_negative("convergence_window", seconds)?;
        Ok(self)
    }

    /// Update passes per observation time (at least 1; 1 is the standard EKF).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::*;
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // A spacecraft at rest at the identity attitude: gyro samples every 1 s for 10 s; one tracker
    /// // aligned with the body (boresight body z) sees three stars, 0, 0.05 and 0.04 rad off its
    /// // boresight, every 2 s from 0 to 8 s, exactly where the catalogue puts them.
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// // Start 5 mrad off: one EKF pass leaves a linearisation error, iterating removes it.
    /// let start = UnitQuaternion::from_euler_angles(5e-3, -5e-3, 0.0);
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
    /// let error = |passes: usize| -> Result<f64, EstimationError> {
    ///     Ok(ekf.with_update_iterations(passes).run(&problem, start, Vector3::zeros())?.states[0].attitude.angle())
    /// };
    /// assert!(error(3)? < error(1)?);
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn with_update_iterations(mut self, n: usize) -> Self {
        self.iterations = n.max(1);
        self
    }

    /// The convergence window, seconds.
    pub fn convergence_window(&self) -> T {
        self.window
    }

    /// The measurement noise.
    pub fn noise(&self) -> MeasurementNoise<T> {
        self.noise
    }

    /// The process noise.
    pub fn process_noise(&self) -> ProcessNoise<T> {
        self.process
    }

    /// Runs the filter over the problem from an initial attitude (GCI → body) at the first
    /// observation time and an initial bias (rad/s).
    ///
    /// # Errors
    /// [`EstimationError::IllConditioned`] when the initial attitude variance exceeds `1/ε` times
    /// the measurement variance (the covariance update would cancel to rounding);
    /// [`Error::NonFinite`] (in [`EstimationError::Model`]) for a non-finite initial attitude or bias,
    /// [`EstimationError::NonUnitQuaternion`] naming `initial_attitude` when its norm is not 1 to
    /// `√ε`, [`Error::OutOfRange`] naming `initial_bias` when `|b|` times the data span exceeds
    /// `1/ε` rad.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise, Problem};
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // At rest at the identity attitude with a gyro bias b about x: the gyro reports exp(−b·t).
    /// let b = Vector3::new(1e-6, 0.0, 0.0); // rad/s
    /// let gyro: Vec<_> = (0..=100)
    ///     .map(|k| {
    ///         let t = k as f64;
    ///         GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::from_scaled_axis(-b * t) }
    ///     })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..50 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).with_convergence_window(50.0)?;
    /// let out = ekf.run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// // The filter learns the bias; the final estimate is within a few of its own 1σ.
    /// let last = out.last();
    /// let sigma_bx = last.covariance[(3, 3)].sqrt();
    /// assert!((last.bias.x - b.x).abs() < 5.0 * sigma_bx && sigma_bx < 0.5 * b.x);
    /// assert!(last.attitude.angle() < 1e-6); // 0.2″, a fifth of the assumed 1″ noise
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn run(
        &self,
        problem: &Problem<'_, T>,
        initial_attitude: UnitQuaternion<T>,
        initial_bias: Vector3<T>,
    ) -> Result<MekfOutput<T>, EstimationError> {
        if let Some(&x) = initial_bias.iter().find(|x| !x.finite()) {
            return Err(Error::NonFinite { parameter: "initial_bias", value: x.as_f64() }.into());
        }
        let initial_attitude = super::problem::initial_attitude(initial_attitude)?;
        problem.check_bias(&initial_bias)?;
        let r = self.noise.sigma_rad() * self.noise.sigma_rad();
        // The first update shrinks the attitude variance by r/(σ₀² + r): the covariance update
        // `P − s sᵀ/(hᵀPh + r)` keeps about log₁₀(1/(ε·ratio)) digits, none beyond 1/ε, where it
        // cancels to rounding and loses positive semi-definiteness.
        let ratio = self.attitude_sigma * self.attitude_sigma / r;
        let limit = T::one() / T::epsilon();
        if !ratio.finite() || ratio > limit {
            return Err(EstimationError::IllConditioned { condition: ratio.as_f64(), limit: limit.as_f64() });
        }
        let mut attitude = initial_attitude;
        let mut bias = initial_bias;
        let mut p = Matrix6::zeros();
        for i in 0..3 {
            p[(i, i)] = self.attitude_sigma * self.attitude_sigma;
            p[(i + 3, i + 3)] = self.bias_sigma * self.bias_sigma;
        }
        let n = problem.observation_count();
        let mut out = MekfOutput {
            initial: MekfState { time: problem.first_time(), attitude, bias, covariance: p },
            states: Vec::with_capacity(problem.epoch_count()),
            pre_update: Vec::with_capacity(n),
            post_update: Vec::with_capacity(n),
            pre_update_statistics: Vec::new(),
            post_update_statistics: Vec::new(),
        };
        for (index, e) in problem.epochs.iter().enumerate() {
            if index > 0 {
                let prev = &problem.epochs[index - 1];
                let r0 = problem.rotation(prev, &bias);
                let r1 = problem.rotation(e, &bias);
                let g0 = problem.bias_sensitivity(prev, &bias);
                let g1 = problem.bias_sensitivity(e, &bias);
                let step = r1 * r0.inverse();
                attitude = step * attitude;
                let phi = step.to_rotation_matrix().into_inner();
                let mut f = Matrix6::identity();
                f.fixed_view_mut::<3, 3>(0, 0).copy_from(&phi);
                f.fixed_view_mut::<3, 3>(0, 3).copy_from(&(g1 - phi * g0));
                let dt = e.time.since(prev.time);
                p = f * p * f.transpose() + self.process.discrete(dt);
                p = (p + p.transpose()) * T::of(0.5);
            }
            let prior = p;
            let mut x = Vector6::zeros();
            for pass in 0..self.iterations {
                let lin = UnitQuaternion::from_scaled_axis(Vector3::new(x[0], x[1], x[2])) * attitude;
                let c = lin.to_rotation_matrix().into_inner();
                let d = Vector3::new(x[0], x[1], x[2]);
                p = prior;
                x = Vector6::zeros();
                for &i in &problem.order[e.start..e.end] {
                    let (res, h, v) = problem.measure(i, &c);
                    if pass == 0 {
                        out.pre_update.push(problem.record(i, res, &v));
                    }
                    for a in 0..2 {
                        scalar_update(&mut p, &mut x, &h[a], res[a] + h[a].dot(&d), r);
                    }
                }
            }
            attitude = UnitQuaternion::from_scaled_axis(Vector3::new(x[0], x[1], x[2])) * attitude;
            bias += Vector3::new(x[3], x[4], x[5]);
            let c = attitude.to_rotation_matrix().into_inner();
            for &i in &problem.order[e.start..e.end] {
                let (res, _, v) = problem.measure(i, &c);
                out.post_update.push(problem.record(i, res, &v));
            }
            out.states.push(MekfState { time: e.time, attitude, bias, covariance: p });
        }
        let from = Some(problem.first_time().offset(self.window));
        out.pre_update_statistics = summarize(&out.pre_update, problem.trackers(), from);
        out.post_update_statistics = summarize(&out.post_update, problem.trackers(), from);
        Ok(out)
    }
}

/// One scalar measurement update of the error state, `z ≈ [hᵀ 0] x + v`, `var(v) = r`.
///
/// With `s = P [h; 0]`, `K = s / (hᵀ s_θ + r)`, the Joseph form
/// `P ← (I − K Hᵀ) P (I − K Hᵀ)ᵀ + K r Kᵀ` expands to `P − K sᵀ − s Kᵀ + (hᵀ s_θ + r) K Kᵀ`:
/// O(36) operations and no matrix inverse; the upper triangle is computed and mirrored, so `P`
/// stays exactly symmetric.
#[inline]
fn scalar_update<T: Real>(p: &mut Matrix6<T>, x: &mut Vector6<T>, h: &Vector3<T>, z: T, r: T) {
    let s: Vector6<T> = p.fixed_columns::<3>(0) * h;
    let hph = h.x * s[0] + h.y * s[1] + h.z * s[2];
    let denom = hph + r;
    if !(denom > T::zero() && denom.finite()) {
        // No information (infinite noise), or none to gain (zero prior and zero noise): K = 0.
        return;
    }
    let k = s / denom;
    let innovation = z - (h.x * x[0] + h.y * x[1] + h.z * x[2]);
    x.axpy(innovation, &k, T::one());
    for i in 0..6 {
        for j in i..6 {
            let v = p[(i, j)] + (denom * k[i] * k[j] - (k[i] * s[j] + s[i] * k[j]));
            p[(i, j)] = v;
            p[(j, i)] = v;
        }
    }
}
