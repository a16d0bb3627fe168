//! The estimators' outputs as [`AttitudeEstimate`]s: star residuals against a BLS or MEKF
//! solution come from the same generator as those against the gyro-propagated attitude,
//! [`three_axis::star_residuals`](crate::three_axis::star_residuals).

use super::bls::BlsSolution;
use super::error::EstimationError;
use super::mekf::MekfOutput;
use super::problem::Problem;
use super::stream::{MekfState, Update};
use crate::real::Real;
use crate::three_axis::{AttitudeEstimate, ThreeAxisError};
use crate::time::Time;
use nalgebra::{UnitQuaternion, Vector3};

/// The coverage check shared by both views: the problem's gyro data must reach both ends.
fn covers<T: Real>(problem: &Problem<'_, T>, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
    for t in [first, last] {
        match problem.epoch_at(t) {
            Ok(_) => {}
            Err(EstimationError::Model(e)) => return Err(ThreeAxisError::Model(e)),
            // `epoch_at` only fails with a model error; keep any other one typed all the same.
            Err(_) => {
                return Err(ThreeAxisError::Model(crate::Error::InsufficientGyroData {
                    mode: problem.mode(),
                    time: t.value().as_f64(),
                }));
            }
        }
    }
    Ok(())
}

/// The BLS attitude over the problem's gyro data ([`BlsSolution::estimate`]).
///
/// At time `t`, `M̂(t) = R̃(t) · R̃(t_e)⁻¹ · M̂(t_e)`: the epoch attitude `M̂(t_e)` carried to
/// `t` by the bias-corrected gyro rotations `R̃` (corrected with the estimated bias), propagated
/// by the problem's mode. This is the attitude the BLS predicts each observation from, with the
/// same operations in the same order, so the residuals that
/// [`star_residuals`](crate::three_axis::star_residuals) takes against it equal
/// [`BlsSolution::residuals`] up to the rounding of the two residual formulas (tested in
/// `tests/estimation.rs`).
///
/// Outside the gyro coverage of the mode (where [`check_coverage`](AttitudeEstimate::check_coverage)
/// refuses a span) the attitude is extrapolated from the nearest two gyro samples.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Bls, MeasurementNoise, SimulatedData};
/// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers, star_residuals};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
/// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.3)?).with_reference(0.0)?;
/// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(30))?;
/// let problem = data.problem(Propagation::Interpolate)?;
/// let sol = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, m.attitude(problem.first_time()), Vector3::zeros())?;
/// // The generator's residuals of tracker 0 against the BLS estimate are the BLS's own (the
/// // first exposure's five stars come first in both), to rounding (~1e-10″).
/// let via: Vec<_> = star_residuals(&m, &trackers[0], sol.estimate(&problem)?, Span::first(1))?.collect();
/// for (a, b) in via.iter().zip(&sol.residuals) {
///     assert_eq!((a.observation.tracker, a.observation.star), (b.observation.tracker, b.observation.star));
///     assert!((a.residual_arcsec - b.residual_arcsec).amax() < 1e-8);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct BlsEstimate<'p, 'a, T: Real> {
    problem: &'p Problem<'a, T>,
    /// `R̃(t_e)⁻¹`.
    epoch_inverse: UnitQuaternion<T>,
    attitude: UnitQuaternion<T>,
    bias: Vector3<T>,
}

impl<T: Real> BlsSolution<T> {
    /// This solution as an [`AttitudeEstimate`] over `problem`'s gyro data (the problem it was
    /// solved from): see [`BlsEstimate`].
    ///
    /// # Errors
    /// [`crate::Error::InsufficientGyroData`] (in [`EstimationError::Model`]) when the
    /// problem's gyro data do not cover the solution's epoch (a different problem).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
    /// use pseudonoise::three_axis::{AttitudeEstimate, GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // At rest at `truth`, gyro samples every second, one body-aligned tracker, three stars.
    /// let truth = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, d) in [Vector3::z(), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)].iter().enumerate() {
    ///         let measured = Unit::new_normalize(*d);
    ///         let reference = Unit::new_normalize(truth.inverse() * measured.into_inner());
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured, reference });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-3, 0.0, -1e-3)) * truth;
    /// let solution = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, start, Vector3::zeros())?;
    /// let mut estimate = solution.estimate(&problem)?;
    /// // Noise-free data at rest: the estimate is the truth at any covered time, to rounding.
    /// assert!(estimate.attitude(Time::new(7.5)).angle_to(&truth) < 1e-12);
    /// assert!(estimate.check_coverage(Time::new(0.0), Time::new(10.0)).is_ok());
    /// assert!(estimate.check_coverage(Time::new(0.0), Time::new(10.5)).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn estimate<'p, 'a>(
        &self,
        problem: &'p Problem<'a, T>,
    ) -> Result<BlsEstimate<'p, 'a, T>, EstimationError> {
        let epoch = problem.epoch_at(self.epoch)?;
        Ok(BlsEstimate {
            problem,
            epoch_inverse: problem.rotation(&epoch, &self.bias).inverse(),
            attitude: self.attitude,
            bias: self.bias,
        })
    }
}

impl<T: Real> AttitudeEstimate<T> for BlsEstimate<'_, '_, T> {
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T> {
        let e = self.problem.epoch_or_nearest(t);
        // As `Bls::normal_equations`: `(R̃(t) · R̃(t_e)⁻¹) · M̂(t_e)`.
        (self.problem.rotation(&e, &self.bias) * self.epoch_inverse) * self.attitude
    }

    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        covers(self.problem, first, last)
    }
}

/// The MEKF attitude over the problem's gyro data ([`MekfOutput::estimate`]).
///
/// Between observation times the filter's attitude is the last posterior carried by the
/// bias-corrected gyro rotations, exactly as the filter propagates it: from the state `i` at
/// `t_i` (attitude `M̂_i`, bias `b̂_i`), `M̂(t) = (R̃(t) · R̃(t_i)⁻¹) · M̂_i` with `R̃` corrected by
/// `b̂_i`. At an observation time `t_i` itself, [`Update::Before`] gives the propagated attitude
/// (the filter's prediction, from state `i − 1`, or the initial state at the first time) and
/// [`Update::After`] gives `M̂_i`. Before the first observation time both give the initial
/// attitude carried back by the gyro. Same operations in the same order as the filter, so the
/// residuals that [`star_residuals`](crate::three_axis::star_residuals) takes against it equal
/// the filter's own, up to the rounding of the two residual formulas (tested in
/// `tests/estimation.rs`), for one update pass ([`Mekf::with_update_iterations`] above 1 moves
/// the pre-update linearisation point, not the prediction).
///
/// Outside the gyro coverage of the mode (where [`check_coverage`](AttitudeEstimate::check_coverage)
/// refuses a span) the attitude is extrapolated from the nearest two gyro samples.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{Mekf, SimulatedData, Update};
/// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers, star_residuals};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
/// let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(5e-5, 0.1, 0.0)?)?;
/// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.07, 0.05)?;
/// let gyro = Gyro3::ideal(Schedule::new(0.0, 0.3)?).with_reference(0.0)?;
/// let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(30))?;
/// let problem = data.problem(Propagation::Interpolate)?;
/// let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, 0.0, 0.0)) * m.attitude(problem.first_time());
/// let out = Mekf::default().run(&problem, start, Vector3::zeros())?;
/// // Against the prior at each exposure, the generator reproduces the filter's innovations
/// // (tracker 0 of the first exposure: the first five pre-update residuals).
/// let estimate = out.estimate(&problem, Update::Before)?;
/// let via: Vec<_> = star_residuals(&m, &trackers[0], estimate, Span::first(1))?.collect();
/// for (a, b) in via.iter().zip(&out.pre_update) {
///     assert!((a.residual_arcsec - b.residual_arcsec).amax() < 1e-8);
/// }
/// // The 1e-4 rad ≈ 20.6″ start error about body x (across tracker 0's boresight, body y)
/// // shows in the first innovations.
/// assert!(via[0].residual_arcsec.amax() > 15.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// [`Mekf::with_update_iterations`]: super::Mekf::with_update_iterations
#[derive(Clone, Debug)]
pub struct MekfEstimate<'o, 'p, 'a, T: Real> {
    problem: &'p Problem<'a, T>,
    initial: &'o MekfState<T>,
    states: &'o [MekfState<T>],
    update: Update,
    /// The state last propagated from (its index, `None` = initial) and `R̃(t_i)⁻¹` at its
    /// bias.
    cache: Option<(Option<usize>, UnitQuaternion<T>)>,
}

impl<T: Real> MekfOutput<T> {
    /// This output as an [`AttitudeEstimate`] over `problem`'s gyro data (the problem the filter
    /// ran on), with the attitude before or after the update at the observation times: see
    /// [`MekfEstimate`].
    ///
    /// # Errors
    /// [`crate::Error::InsufficientGyroData`] (in [`EstimationError::Model`]) when the
    /// problem's gyro data do not cover a state's time (a different problem).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise, Problem, Update};
    /// use pseudonoise::three_axis::{AttitudeEstimate, GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, d) in [Vector3::z(), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)].iter().enumerate() {
    ///         let d = Unit::new_normalize(*d);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let start = UnitQuaternion::from_scaled_axis(Vector3::new(2e-4, -1e-4, 0.0));
    /// let out = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).run(&problem, start, Vector3::zeros())?;
    /// // At the first observation time, the prior is the starting attitude, the posterior the
    /// // filter's first state.
    /// let t0 = Time::new(0.0);
    /// assert_eq!(out.estimate(&problem, Update::Before)?.attitude(t0), start);
    /// assert_eq!(out.estimate(&problem, Update::After)?.attitude(t0), out.states[0].attitude);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn estimate<'o, 'p, 'a>(
        &'o self,
        problem: &'p Problem<'a, T>,
        update: Update,
    ) -> Result<MekfEstimate<'o, 'p, 'a, T>, EstimationError> {
        for s in core::iter::once(&self.initial).chain(&self.states) {
            problem.epoch_at(s.time)?;
        }
        Ok(MekfEstimate { problem, initial: &self.initial, states: &self.states, update, cache: None })
    }
}

impl<T: Real> MekfEstimate<'_, '_, '_, T> {
    fn state(&self, i: Option<usize>) -> &MekfState<T> {
        match i {
            Some(i) => &self.states[i],
            None => self.initial,
        }
    }
}

impl<T: Real> AttitudeEstimate<T> for MekfEstimate<'_, '_, '_, T> {
    fn attitude(&mut self, t: Time<T>) -> UnitQuaternion<T> {
        // States at or before t (Update::After), or strictly before t (Update::Before).
        let n = match self.update {
            Update::After => self.states.partition_point(|s| s.time.le(t)),
            Update::Before => self.states.partition_point(|s| !t.le(s.time)),
        };
        let from = n.checked_sub(1);
        if self.update == Update::After
            && let Some(i) = from
            && self.states[i].time.since(t) == T::zero()
        {
            return self.states[i].attitude;
        }
        let state = *self.state(from);
        if from.is_none() && state.time.since(t) == T::zero() {
            // The filter's prior at its first observation time is the initial attitude itself.
            return state.attitude;
        }
        let inverse = match self.cache {
            Some((i, inv)) if i == from => inv,
            _ => {
                let e = self.problem.epoch_or_nearest(state.time);
                let inv = self.problem.rotation(&e, &state.bias).inverse();
                self.cache = Some((from, inv));
                inv
            }
        };
        // As `Mekf::run`: `step = R̃(t) · R̃(t_i)⁻¹`, then `step · M̂_i`.
        let e = self.problem.epoch_or_nearest(t);
        (self.problem.rotation(&e, &state.bias) * inverse) * state.attitude
    }

    fn check_coverage(&self, first: Time<T>, last: Time<T>) -> Result<(), ThreeAxisError> {
        covers(self.problem, first, last)
    }
}
