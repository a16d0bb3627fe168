//! Batch least squares: the attitude at an epoch (and optionally a constant gyro bias) from all
//! star observations over a span, by Gauss–Newton on the rotation group.

use super::error::EstimationError;
use super::problem::{Corrections, Epoch, Problem, focal_plane, summarize};
use super::tuning::MeasurementNoise;
use crate::error::{self, Error};
use crate::real::Real;
use crate::three_axis::{ResidualSummary, StarResidual};
use crate::time::Time;
use alloc::vec::Vec;
use nalgebra::{Cholesky, Matrix3, Matrix6, SMatrix, SymmetricEigen, UnitQuaternion, Vector3, Vector6};

/// Batch least-squares estimator settings (validated at construction).
///
/// Parameters: the attitude at the epoch (an error angle `φ`, rad, with the multiplicative update
/// `A_e ← exp(φ) A_e`) and, when enabled, a constant gyro bias `b` (rad/s). Each star observation
/// contributes two scalar measurements, its focal-plane angles, weighted by `1/σ²` with the
/// [`MeasurementNoise`] σ.
///
/// Iteration stops when the step satisfies `max(|Δφ|, |Δb|·T) ≤ tolerance`, with `T` the largest
/// `|t − t_e|` of the observations (so both parts are measured in radians of attitude); it fails
/// with [`EstimationError::NotConverged`] after `max_iterations` steps.
///
/// # Example
/// ```
/// use pseudonoise::estimation::{Bls, MeasurementNoise};
/// let bls = Bls::<f64>::new(MeasurementNoise::new(2.0)?).with_bias(true).with_max_iterations(10);
/// assert!(bls.estimates_bias());
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::BlsRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Bls<T> {
    noise: MeasurementNoise<T>,
    bias: bool,
    epoch: Option<Time<T>>,
    max_iterations: usize,
    tolerance: T,
    max_condition: T,
}

/// A converged batch least-squares solution.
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
/// let noise = MeasurementNoise::new(2.0)?; // arcsec per focal-plane angle
/// let start = UnitQuaternion::from_euler_angles(1e-3, -2e-3, 5e-4);
/// let sol: BlsSolution<f64> = Bls::new(noise).solve(&problem, start, Vector3::zeros())?;
/// assert!(sol.attitude.angle() < 1e-10); // noise-free data: the truth (identity), to rounding
/// assert_eq!((sol.epoch, sol.parameters, sol.residuals.len()), (Time::new(0.0), 3, 15));
/// // Stars within 0.05 rad of the boresight pin the axes across it far better than roll about
/// // it (body z): per epoch the information is 3 on x and y but 0.05² + 0.04² on z, a ratio
/// // of 27 in σ before the correlations.
/// let sigma = |i: usize| sol.covariance[(i, i)].sqrt();
/// assert!(sigma(2) > 10.0 * sigma(0) && sigma(2) > 10.0 * sigma(1));
/// # Ok::<(), EstimationError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BlsSolution<T: Real> {
    /// The epoch `t_e` of the attitude.
    pub epoch: Time<T>,
    /// Attitude at the epoch: GCI → body, passive (`v_body = attitude * v_gci`).
    pub attitude: UnitQuaternion<T>,
    /// Gyro bias estimate, rad/s, body axes (the initial value when the bias is not estimated).
    pub bias: Vector3<T>,
    /// Covariance of `(φ, b)` (rad², rad²/s, rad²/s²) for the stated measurement noise: the inverse
    /// of the normal matrix `Σ Hᵀ H / σ²` at the solution. `φ` is the body-frame error angle at
    /// the epoch (`A_true = exp(φ) A`). The bias rows and columns are zero when it is not
    /// estimated.
    pub covariance: Matrix6<T>,
    /// Gauss–Newton iterations performed.
    pub iterations: usize,
    /// Condition number of the Jacobi-scaled normal matrix at the last iteration.
    pub condition: T,
    /// Number of parameters estimated (3 or 6).
    pub parameters: usize,
    /// Post-fit residuals, one per observation, in time order.
    pub residuals: Vec<StarResidual<T>>,
    /// Post-fit residual statistics per tracker and axis (arcsec).
    pub statistics: Vec<ResidualSummary<T>>,
}

impl<T: Real> BlsSolution<T> {
    /// Number of scalar measurements (two per observation).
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
    /// let sol = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// assert_eq!(sol.measurements(), 2 * problem.observation_count()); // two angles per star
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn measurements(&self) -> usize {
        2 * self.residuals.len()
    }
}

impl<T: Real> Default for Bls<T> {
    fn default() -> Self {
        Self::new(MeasurementNoise::default())
    }
}

impl<T: Real> Bls<T> {
    /// Attitude only, epoch at the first observation, at most 20 iterations, tolerance
    /// `ε^{3/4}` rad (1.8·10⁻¹² rad in `f64`, 6·10⁻⁶ rad in `f32`), condition limit 10¹⁰.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::{Bls, MeasurementNoise};
    /// let bls = Bls::new(MeasurementNoise::new(1.5_f64)?);
    /// assert!(!bls.estimates_bias());
    /// assert_eq!(bls.noise().sensor_arcsec(), 1.5);
    /// assert_eq!(Bls::<f64>::default(), Bls::new(MeasurementNoise::default()));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn new(noise: MeasurementNoise<T>) -> Self {
        Self {
            noise,
            bias: false,
            epoch: None,
            max_iterations: 20,
            tolerance: T::epsilon().powf(T::of(0.75)),
            max_condition: T::of(1e10),
        }
    }

    /// Also estimate a constant gyro bias.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // At rest at the identity attitude, but the gyro has a bias b: it reports exp(−b·t) (t_ref = 0).
    /// let b = Vector3::new(2e-6, -1e-6, 5e-7); // rad/s
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| {
    ///         let t = k as f64;
    ///         GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::from_scaled_axis(-b * t) }
    ///     })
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
    /// let sol = Bls::new(MeasurementNoise::new(1.0)?).with_bias(true).solve(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// assert_eq!(sol.parameters, 6);
    /// // Noise-free data: the bias is recovered to rounding (1e-12 rad/s ≈ 1e-11 rad over 8 s).
    /// assert!((sol.bias - b).norm() < 1e-12, "{}", sol.bias);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_bias(mut self, estimate: bool) -> Self {
        self.bias = estimate;
        self
    }

    /// The epoch of the estimated attitude (default: the first observation's time tag). It must
    /// be inside the gyro coverage the propagation mode needs.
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
    /// let bls = Bls::new(MeasurementNoise::new(1.0)?).with_epoch(Time::new(5.0));
    /// let sol = bls.solve(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// assert_eq!(sol.epoch, Time::new(5.0));
    /// // The gyro ends at 10 s: an epoch after it is refused.
    /// let late = Bls::new(MeasurementNoise::new(1.0)?).with_epoch(Time::new(12.0));
    /// let refused = late.solve(&problem, UnitQuaternion::identity(), Vector3::zeros());
    /// assert!(matches!(refused, Err(EstimationError::Model(pseudonoise::Error::InsufficientGyroData { .. }))));
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn with_epoch(mut self, epoch: Time<T>) -> Self {
        self.epoch = Some(epoch);
        self
    }

    /// The iteration limit (at least 1).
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
    /// let start = UnitQuaternion::from_euler_angles(1e-3, 0.0, 0.0); // 1 mrad off
    /// // One Gauss–Newton step cannot meet the default 1.8e-12 rad tolerance from 1 mrad away.
    /// let once = Bls::new(MeasurementNoise::new(1.0)?).with_max_iterations(1);
    /// match once.solve(&problem, start, Vector3::zeros()) {
    ///     Err(EstimationError::NotConverged { iterations, step }) => assert!(iterations == 1 && step > 1e-6),
    ///     other => panic!("expected NotConverged, got {other:?}"),
    /// }
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n.max(1);
        self
    }

    /// The convergence tolerance, radians.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] unless finite and > 0.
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
    /// let start = UnitQuaternion::from_euler_angles(1e-3, 0.0, 0.0); // 1 mrad off
    /// // The first step is about 1 mrad: a 0.01 rad tolerance accepts it at once.
    /// let loose = Bls::new(MeasurementNoise::new(1.0)?).with_tolerance(1e-2)?;
    /// assert_eq!(loose.solve(&problem, start, Vector3::zeros())?.iterations, 1);
    /// assert!(Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, start, Vector3::zeros())?.iterations > 1);
    /// assert!(Bls::new(MeasurementNoise::new(1.0)?).with_tolerance(0.0).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_tolerance(mut self, tolerance: T) -> Result<Self, Error> {
        self.tolerance = error::positive("tolerance", tolerance)?;
        Ok(self)
    }

    /// The largest acceptable condition number of the Jacobi-scaled normal matrix.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] unless finite and > 0.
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
    /// let sol = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// // Jacobi scaling leaves the correlations: each epoch's normal matrix has diagonal
    /// // (3, 3, 0.05² + 0.04²) and couples roll (z) to x by 0.05 and to y by 0.04 (the stars'
    /// // offsets), so ρ_xz² + ρ_yz² = 1/3 and the condition is (1 + 1/√3)/(1 − 1/√3) = 2 + √3.
    /// assert!((sol.condition - (2.0 + 3.0_f64.sqrt())).abs() < 1e-9);
    /// let strict = Bls::new(MeasurementNoise::new(1.0)?).with_max_condition(3.0)?;
    /// match strict.solve(&problem, UnitQuaternion::identity(), Vector3::zeros()) {
    ///     Err(EstimationError::IllConditioned { condition, limit }) => assert!(limit == 3.0 && condition > limit),
    ///     other => panic!("expected IllConditioned, got {other:?}"),
    /// }
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_max_condition(mut self, limit: T) -> Result<Self, Error> {
        self.max_condition = error::positive("max_condition", limit)?;
        Ok(self)
    }

    /// `true` when the gyro bias is estimated.
    pub fn estimates_bias(&self) -> bool {
        self.bias
    }

    /// The measurement noise.
    pub fn noise(&self) -> MeasurementNoise<T> {
        self.noise
    }

    /// Solves the problem from an initial attitude at the epoch (GCI → body) and initial bias
    /// (rad/s; held fixed when the bias is not estimated).
    ///
    /// # Errors
    /// - [`EstimationError::TooFewObservations`] with fewer scalar measurements than parameters;
    /// - [`EstimationError::TooFewEpochs`] when estimating a bias from a single time;
    /// - [`EstimationError::CollinearStars`] when all reference directions are parallel;
    /// - [`EstimationError::IllConditioned`] when the normal matrix is singular or its scaled
    ///   condition number exceeds the limit;
    /// - [`EstimationError::NotConverged`] after the iteration limit;
    /// - [`Error::InsufficientGyroData`] (in [`EstimationError::Model`]) for an epoch outside the
    ///   gyro coverage, [`Error::NonFinite`] for a non-finite initial attitude or bias,
    ///   [`Error::OutOfRange`] naming `initial_bias` when `|b|` times the data span exceeds
    ///   `1/ε` rad;
    /// - [`EstimationError::NonUnitQuaternion`] naming `initial_attitude` when its norm is not 1
    ///   to `√ε`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // The body turns at 1 mrad/s about z; the gyro measures it exactly (t_ref = 0), one tracker
    /// // along body z sees three stars every 2 s. The truth at t is M(t) = exp(−ω t) · M₀.
    /// let w = Vector3::new(0.0, 0.0, 1e-3);
    /// let m0 = UnitQuaternion::from_euler_angles(0.3, -0.1, 0.7);
    /// let truth = |t: f64| UnitQuaternion::from_scaled_axis(-w * t) * m0;
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: truth(k as f64) * m0.inverse() })
    ///     .collect();
    /// // Three catalog stars (GCI) near the boresight at t = 0; tracker frame = body frame.
    /// let at_start = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let catalog = at_start.map(|v| m0.inverse() * Unit::new_normalize(v));
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     let t = 2.0 * k as f64;
    ///     for (n, reference) in catalog.iter().enumerate() {
    ///         let measured = truth(t) * *reference;
    ///         obs.push(StarObservation { time: Time::new(t), tracker: 0, star: n, measured, reference: *reference });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// let start = UnitQuaternion::from_scaled_axis(Vector3::new(2e-3, -1e-3, 3e-3)) * m0; // a few mrad off
    /// let sol = Bls::new(MeasurementNoise::new(1.0)?).solve(&problem, start, Vector3::zeros())?;
    /// assert!(sol.attitude.angle_to(&m0) < 1e-10); // noise-free: M₀ to rounding
    /// assert!(sol.statistics[0].focal_plane[0].rms().unwrap_or(1.0) < 1e-6); // arcsec
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn solve(
        &self,
        problem: &Problem<'_, T>,
        initial_attitude: UnitQuaternion<T>,
        initial_bias: Vector3<T>,
    ) -> Result<BlsSolution<T>, EstimationError> {
        let parameters = if self.bias { 6 } else { 3 };
        let measurements = 2 * problem.observation_count();
        if measurements < parameters {
            return Err(EstimationError::TooFewObservations { measurements, parameters });
        }
        if self.bias && problem.epoch_count() < 2 {
            return Err(EstimationError::TooFewEpochs { epochs: problem.epoch_count() });
        }
        if problem.references_collinear() {
            return Err(EstimationError::CollinearStars);
        }
        if let Some(&x) = initial_bias.iter().find(|x| !x.finite()) {
            return Err(Error::NonFinite { parameter: "initial_bias", value: x.as_f64() }.into());
        }
        let initial_attitude = super::problem::initial_attitude(initial_attitude)?;
        problem.check_bias(&initial_bias)?;
        let epoch_time = self.epoch.unwrap_or_else(|| problem.first_time());
        let epoch = problem.epoch_at(epoch_time)?;
        let span = problem
            .epochs
            .iter()
            .map(|e| e.time.since(epoch_time).abs())
            .fold(T::zero(), |a, b| a.max(b))
            .max(T::epsilon());

        let mut attitude = initial_attitude;
        let mut bias = initial_bias;
        let mut iterations = 0;
        loop {
            iterations += 1;
            let normal = self.normal_equations(problem, &epoch, &attitude, &bias, None);
            let (step, condition) = self.step(&normal, parameters)?;
            let dphi = Vector3::new(step[0], step[1], step[2]);
            let db = Vector3::new(step[3], step[4], step[5]);
            attitude = UnitQuaternion::from_scaled_axis(dphi) * attitude;
            bias += db;
            let size = dphi.norm().max(db.norm() * span);
            if !size.finite() {
                return Err(EstimationError::NotConverged { iterations, step: size.as_f64() });
            }
            if size <= self.tolerance {
                return self.finish(problem, &epoch, attitude, bias, iterations, parameters, condition);
            }
            if iterations >= self.max_iterations {
                return Err(EstimationError::NotConverged { iterations, step: size.as_f64() });
            }
        }
    }

    /// Accumulates `N = Σ JᵀJ` and `y = Σ Jᵀr` (unweighted; σ is common to all measurements),
    /// and pushes each observation's residual to `sink` when given.
    ///
    /// Per epoch the information is gathered in body error-angle coordinates `δ(t)` (3×3), then
    /// mapped once to the parameters with `δ(t) = Φ(t) φ + (G(t) − Φ(t) G(t_e)) δb`.
    ///
    /// The arithmetic is that of 0.3.0 operation for operation: `tests/three_axis_ekf_tuning.rs`
    /// pins the BLS's output byte for byte (a normal matrix accumulated as mirrored upper blocks
    /// moved the last digits of the residual means).
    fn normal_equations(
        &self,
        problem: &Problem<'_, T>,
        epoch: &Epoch<T>,
        attitude: &UnitQuaternion<T>,
        bias: &Vector3<T>,
        mut sink: Option<&mut Vec<StarResidual<T>>>,
    ) -> (Matrix6<T>, Vector6<T>) {
        let re_inv = problem.rotation(epoch, bias).inverse();
        let ge = if self.bias { problem.bias_sensitivity(epoch, bias) } else { Matrix3::zeros() };
        let mut n = Matrix6::zeros();
        let mut y = Vector6::zeros();
        // Per tracker: S_j·C, and the information gathered in tracker coordinates (upper triangle
        // n00 n01 n02 n11 n12 n22, then y0 y1 y2), mapped to body coordinates once per time.
        let trackers = problem.trackers();
        let mut sc = alloc::vec![Matrix3::zeros(); trackers];
        let mut acc = alloc::vec![[T::zero(); 9]; trackers];
        let mut corrections = Corrections::new(problem, *bias, self.bias);
        for e in &problem.epochs {
            let (rotation, gt) = if self.bias {
                corrections.rotation_and_sensitivity(e)
            } else {
                (corrections.rotation(e), Matrix3::zeros())
            };
            let phi_q = rotation * re_inv;
            let phi = phi_q.to_rotation_matrix().into_inner();
            let c = (phi_q * attitude).to_rotation_matrix().into_inner();
            for (scj, s) in sc.iter_mut().zip(&problem.alignments) {
                *scj = s * c;
            }
            for &i in &problem.order[e.start..e.end] {
                let o = &problem.observations[i];
                let v = sc[o.tracker] * o.reference.into_inner();
                let (r, h) = focal_plane(&o.measured, &v);
                if let Some(out) = sink.as_deref_mut() {
                    out.push(problem.record(i, r, &v));
                }
                let a = &mut acc[o.tracker];
                for (h, r) in h.iter().zip(r) {
                    a[0] += h.x * h.x;
                    a[1] += h.x * h.y;
                    a[2] += h.x * h.z;
                    a[3] += h.y * h.y;
                    a[4] += h.y * h.z;
                    a[5] += h.z * h.z;
                    a[6] += h.x * r;
                    a[7] += h.y * r;
                    a[8] += h.z * r;
                }
            }
            let mut nd = Matrix3::zeros();
            let mut yd = Vector3::zeros();
            for (a, s) in acc.iter_mut().zip(&problem.alignments) {
                if a[0] + a[3] + a[5] > T::zero() {
                    let nt = Matrix3::new(a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5]);
                    nd += s.transpose() * nt * s;
                    yd += s.tr_mul(&Vector3::new(a[6], a[7], a[8]));
                    *a = [T::zero(); 9];
                }
            }
            let mut m = SMatrix::<T, 3, 6>::zeros();
            m.fixed_view_mut::<3, 3>(0, 0).copy_from(&phi);
            if self.bias {
                m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(gt - phi * ge));
            }
            let nm = nd * m;
            n += m.transpose() * nm;
            y += m.transpose() * yd;
        }
        (n, y)
    }

    /// The Gauss–Newton step for the active parameters and the scaled condition number.
    fn step(&self, normal: &(Matrix6<T>, Vector6<T>), p: usize) -> Result<(Vector6<T>, T), EstimationError> {
        let (n, y) = normal;
        let limit = self.max_condition;
        // A singular matrix reports an infinite condition number.
        let ill = |condition: Option<T>| EstimationError::IllConditioned {
            condition: condition.map_or(f64::INFINITY, |c| c.as_f64()),
            limit: limit.as_f64(),
        };
        let scale: Vec<T> = (0..p).map(|i| n[(i, i)].sqrt()).collect();
        if !scale.iter().all(|s| s.finite() && *s > T::zero()) {
            return Err(ill(None));
        }
        let mut ns = nalgebra::DMatrix::<T>::zeros(p, p);
        for i in 0..p {
            for j in 0..p {
                ns[(i, j)] = n[(i, j)] / (scale[i] * scale[j]);
            }
        }
        let eig = SymmetricEigen::new(ns.clone());
        let max = eig.eigenvalues.iter().fold(T::zero(), |a, &b| a.max(b));
        let min = eig.eigenvalues.iter().fold(max, |a, &b| a.min(b));
        let condition = (min > T::zero()).then(|| max / min).filter(|c| c.finite());
        let condition = match condition {
            Some(c) if c <= limit => c,
            other => return Err(ill(other)),
        };
        let chol = Cholesky::new(ns).ok_or_else(|| ill(None))?;
        let ys = nalgebra::DVector::<T>::from_fn(p, |i, _| y[i] / scale[i]);
        let xs = chol.solve(&ys);
        let mut step = Vector6::zeros();
        for i in 0..p {
            step[i] = xs[i] / scale[i];
        }
        Ok((step, condition))
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        problem: &Problem<'_, T>,
        epoch: &Epoch<T>,
        attitude: UnitQuaternion<T>,
        bias: Vector3<T>,
        iterations: usize,
        parameters: usize,
        condition: T,
    ) -> Result<BlsSolution<T>, EstimationError> {
        let mut residuals = Vec::with_capacity(problem.observation_count());
        let (n, _) = self.normal_equations(problem, epoch, &attitude, &bias, Some(&mut residuals));
        let sigma2 = self.noise.sigma_rad() * self.noise.sigma_rad();
        let mut covariance = Matrix6::zeros();
        let sub = nalgebra::DMatrix::<T>::from_fn(parameters, parameters, |i, j| n[(i, j)]);
        let inv = Cholesky::new(sub)
            .ok_or(EstimationError::IllConditioned {
                condition: f64::INFINITY,
                limit: self.max_condition.as_f64(),
            })?
            .inverse();
        for i in 0..parameters {
            for j in 0..parameters {
                covariance[(i, j)] = inv[(i, j)] * sigma2;
            }
        }
        let statistics = summarize(&residuals, problem.trackers(), None);
        Ok(BlsSolution {
            epoch: epoch.time,
            attitude,
            bias,
            covariance,
            iterations,
            condition,
            parameters,
            residuals,
            statistics,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Propagation;
    use crate::three_axis::{GyroSample3, StarObservation};
    use nalgebra::Unit;

    /// The estimators are generic: a BLS in `f32` on noise-free data of a spacecraft at rest
    /// converges to the truth within single-precision rounding (ε ≈ 1.2e-7; a few ε allowed for the
    /// accumulated normal equations).
    #[test]
    fn bls_in_f32() {
        let gyro: Vec<GyroSample3<f32>> = (0..=10)
            .map(|k| GyroSample3 {
                index: k,
                time: Time::new(k as f32),
                rotation: UnitQuaternion::identity(),
            })
            .collect();
        let truth = UnitQuaternion::from_euler_angles(0.3_f32, -0.2, 0.9);
        let dirs =
            [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0_f32)];
        let mut obs = Vec::new();
        for k in 0..5 {
            for (n, d) in dirs.iter().enumerate() {
                let measured = Unit::new_normalize(*d);
                let reference = Unit::new_normalize(truth.inverse() * measured.into_inner());
                obs.push(StarObservation {
                    time: Time::new(2.0 * k as f32),
                    tracker: 0,
                    star: n,
                    measured,
                    reference,
                });
            }
        }
        let al = [UnitQuaternion::identity()];
        let p = Problem::new(&gyro, &obs, &al, Propagation::Interpolate).unwrap();
        let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-3, -2e-3, 1e-3)) * truth;
        let noise = MeasurementNoise::new(1.0_f32).unwrap();
        let sol = Bls::new(noise).solve(&p, start, Vector3::zeros()).unwrap();
        assert!(sol.attitude.angle_to(&truth) < 1e-5, "{}", sol.attitude.angle_to(&truth));
    }
}
