//! One call from data to residual statistics, for either estimator.

use super::bls::Bls;
use super::error::EstimationError;
use super::problem::Problem;
use super::tuning::Mekf;
use crate::real::Real;
use crate::three_axis::ResidualSummary;
use alloc::vec::Vec;
use nalgebra::{UnitQuaternion, Vector3};

/// An estimator and its settings, for [`residual_statistics`].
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
/// let noise = MeasurementNoise::new(1.0)?;
/// let start = UnitQuaternion::from_euler_angles(2e-4, -1e-4, 0.0);
/// for estimator in [Estimator::Bls(Bls::new(noise)), Estimator::Mekf(Mekf::new(noise, ProcessNoise::default()).with_convergence_window(4.0)?)] {
///     let stats = residual_statistics(&estimator, &problem, start, Vector3::zeros())?;
///     // BLS: all 15 post-fit residuals; MEKF: the 9 pre-update ones at 4 s and later.
///     let expected = if estimator.name() == "bls" { 15 } else { 9 };
///     assert_eq!(stats[0].focal_plane[0].count(), expected);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub enum Estimator<T> {
    /// Batch least squares: statistics of the post-fit residuals.
    Bls(Bls<T>),
    /// Multiplicative EKF: statistics of the pre-update residuals, omitting its convergence
    /// window.
    Mekf(Mekf<T>),
}

impl<T: Real> Estimator<T> {
    /// Lower-case name (`"bls"` / `"ekf"`), as the examples spell it.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::{Bls, Estimator, Mekf};
    /// assert_eq!(Estimator::Bls(Bls::<f64>::default()).name(), "bls");
    /// assert_eq!(Estimator::Mekf(Mekf::<f64>::default()).name(), "ekf");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            Estimator::Bls(_) => "bls",
            Estimator::Mekf(_) => "ekf",
        }
    }
}

/// Runs an estimator on a problem and returns its residual statistics per tracker and axis
/// (arcsec; index = tracker): post-fit residuals for the BLS, pre-update residuals after the
/// convergence window for the MEKF.
///
/// `initial_attitude` (GCI → body) is at the BLS epoch (by default the first observation time)
/// or at the first observation time for the MEKF; `initial_bias` is in rad/s.
///
/// # Errors
/// Those of [`Bls::solve`] or [`Mekf::run`].
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::{residual_statistics, Bls, Estimator, MeasurementNoise, Problem};
/// use pseudonoise::three_axis::{GyroSample3, StarObservation};
/// use pseudonoise::{Propagation, Time};
/// // A spacecraft at rest at the identity attitude, one tracker along body z, three stars.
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
/// let alignments = [UnitQuaternion::identity()];
/// let problem = Problem::new(&gyro, &obs, &alignments, Propagation::Interpolate)?;
/// let bls = Estimator::Bls(Bls::new(MeasurementNoise::new(1.0)?).with_bias(true));
/// let start = UnitQuaternion::from_euler_angles(1e-3, -2e-3, 5e-4);
/// let stats = residual_statistics(&bls, &problem, start, Vector3::zeros())?;
/// assert_eq!(stats[0].focal_plane[0].count(), 15);
/// assert!(stats[0].focal_plane[0].rms().unwrap() < 1e-9); // arcsec: noise-free data fit exactly
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn residual_statistics<T: Real>(
    estimator: &Estimator<T>,
    problem: &Problem<'_, T>,
    initial_attitude: UnitQuaternion<T>,
    initial_bias: Vector3<T>,
) -> Result<Vec<ResidualSummary<T>>, EstimationError> {
    match estimator {
        Estimator::Bls(bls) => Ok(bls.solve(problem, initial_attitude, initial_bias)?.statistics),
        Estimator::Mekf(mekf) => Ok(mekf.run(problem, initial_attitude, initial_bias)?.pre_update_statistics),
    }
}
