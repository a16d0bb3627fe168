//! The multiplicative extended Kalman filter (Lefferts, Markley & Shuster 1982): a 6-state error
//! filter (attitude error angle, gyro bias error) around a quaternion attitude estimate.

use super::error::EstimationError;
use super::problem::{Problem, summarize};
use super::stream::{MekfState, StreamingMekf, TrackerFrame};
use super::tuning::{MeasurementNoise, Mekf};
use crate::error::Error;
use crate::real::Real;
use crate::three_axis::{ResidualSummary, StarResidual};
use alloc::vec::Vec;
use nalgebra::{UnitQuaternion, Vector3};

#[cfg(doc)]
use super::tuning::axis_noise;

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

impl<T: Real> Mekf<T> {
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
        let noise = alloc::vec![[self.noise; 2]; problem.trackers()];
        self.run_with_axis_noise(problem, &noise, initial_attitude, initial_bias)
    }

    /// [`Mekf::run`] with a measurement noise per tracker and focal-plane axis instead of the
    /// tuning's one noise: `noise[j] = [σ_x, σ_y]` for tracker `j` (e.g. from [`axis_noise`],
    /// the pseudonoise-aware tuning of `docs/estimation.md`).
    ///
    /// The run is a loop over [`StreamingMekf`]: each gyro sample is fed once, and the
    /// observations of each time tag are processed as soon as the gyro samples the mode needs
    /// are in.
    ///
    /// # Errors
    /// [`EstimationError::TrackerCount`] unless `noise` has one entry per tracker; otherwise as
    /// [`Mekf::run`] (the ill-conditioning check uses the smallest variance given), and
    /// [`EstimationError::Diverged`] if an update produces a non-finite state.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{MeasurementNoise, Mekf, SimulatedData};
    /// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers};
    /// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
    /// let base = UnitQuaternion::identity();
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
    /// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.14, 0.05)?;
    /// let data = SimulatedData::from_gyro3(&m, &Gyro3::ideal(Schedule::new(0.0, 3.7)?), &trackers, Span::first(400))?;
    /// let problem = data.problem(Propagation::Interpolate)?;
    /// let ekf = Mekf::<f64>::default().with_convergence_window(100.0)?;
    /// let one = MeasurementNoise::new(1.0)?;
    /// // The same noise everywhere is `run`, bit for bit.
    /// let same = ekf.run_with_axis_noise(&problem, &[[one; 2]; 2], m.attitude(problem.first_time()), Vector3::zeros())?;
    /// assert_eq!(same, ekf.run(&problem, m.attitude(problem.first_time()), Vector3::zeros())?);
    /// assert!(ekf.run_with_axis_noise(&problem, &[[one; 2]], base, Vector3::zeros()).is_err()); // 1 entry, 2 trackers
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn run_with_axis_noise(
        &self,
        problem: &Problem<'_, T>,
        noise: &[[MeasurementNoise<T>; 2]],
        initial_attitude: UnitQuaternion<T>,
        initial_bias: Vector3<T>,
    ) -> Result<MekfOutput<T>, EstimationError> {
        if noise.len() != problem.trackers() {
            return Err(EstimationError::TrackerCount {
                what: "noise",
                given: noise.len(),
                trackers: problem.trackers(),
            });
        }
        if let Some(&x) = initial_bias.iter().find(|x| !x.finite()) {
            return Err(Error::NonFinite { parameter: "initial_bias", value: x.as_f64() }.into());
        }
        let initial_attitude = super::problem::initial_attitude(initial_attitude)?;
        problem.check_bias(&initial_bias)?;
        let frames: Vec<TrackerFrame<T>> =
            problem.alignments.iter().zip(noise).map(|(a, n)| TrackerFrame::from_matrix(*a, *n)).collect();
        // The first update shrinks the attitude variance by r/(σ₀² + r): the covariance update
        // `P − s sᵀ/(hᵀPh + r)` keeps about log₁₀(1/(ε·ratio)) digits, none beyond 1/ε, where it
        // cancels to rounding and loses positive semi-definiteness.
        let r =
            noise.iter().flatten().map(|n| n.sigma_rad() * n.sigma_rad()).fold(T::of(f64::INFINITY), T::min);
        let ratio = self.attitude_sigma * self.attitude_sigma / r;
        let limit = T::one() / T::epsilon();
        if !ratio.finite() || ratio > limit {
            return Err(EstimationError::IllConditioned { condition: ratio.as_f64(), limit: limit.as_f64() });
        }
        let mut filter =
            StreamingMekf::new(self, problem.mode, problem.gyro_epoch, initial_attitude, initial_bias)?;
        let n = problem.observation_count();
        let mut out = MekfOutput {
            initial: MekfState {
                time: problem.first_time(),
                attitude: filter.attitude_estimate(),
                bias: filter.bias_estimate(),
                covariance: filter.covariance(),
            },
            states: Vec::with_capacity(problem.epoch_count()),
            pre_update: Vec::with_capacity(n),
            post_update: Vec::with_capacity(n),
            pre_update_statistics: Vec::new(),
            post_update_statistics: Vec::new(),
        };
        let mut fed = 0;
        for e in &problem.epochs {
            // The gyro samples up to the later one of the epoch's pair: for interpolation the
            // sample after the observation (or at it), for extrapolation the latest at or before.
            while fed <= e.k1 {
                filter.propagate(problem.gyro[fed])?;
                fed += 1;
            }
            let observations = problem.order[e.start..e.end].iter().map(|&i| &problem.observations[i]);
            // The problem has validated the observations: the step without their checks.
            let state = filter.update_validated(
                e.time,
                observations,
                &frames,
                &mut out.pre_update,
                &mut out.post_update,
            )?;
            out.states.push(state);
        }
        let from = Some(problem.first_time().offset(self.window));
        out.pre_update_statistics = summarize(&out.pre_update, problem.trackers(), from);
        out.post_update_statistics = summarize(&out.post_update, problem.trackers(), from);
        Ok(out)
    }
}
