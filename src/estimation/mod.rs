//! Attitude estimators for star-tracker and gyro data: batch least squares ([`Bls`]) and a
//! multiplicative extended Kalman filter ([`Mekf`], Lefferts–Markley–Shuster).
//!
//! Both consume data, not the simulator: 3-axis gyro samples ([`GyroSample3`]) and star
//! observations ([`StarObservation`]), the trackers' alignments and a
//! [`Propagation`](crate::Propagation) mode, bundled and validated in a [`Problem`]. They report
//! per-observation residuals in the 3-axis definition (measured minus predicted `atan2(x, z)`,
//! `atan2(y, z)` of the tracker-frame direction, arcsec) and their statistics per tracker and
//! axis; [`residual_statistics`] goes from a [`Problem`] to those statistics in one call.
//! Models, equations and tuning: `docs/estimation.md`.
//!
//! Error-angle convention (both estimators): a small rotation vector `δ` (rad, body frame)
//! perturbs an attitude `A` (GCI → body, passive) as `exp(δ) · A`, with
//! `exp(δ) = UnitQuaternion::from_scaled_axis(δ)`.
//!
//! [`GyroSample3`]: crate::three_axis::GyroSample3
//! [`StarObservation`]: crate::three_axis::StarObservation

#[cfg(feature = "alloc")]
mod bls;
mod error;
#[cfg(feature = "alloc")]
mod estimate;
mod math;
#[cfg(feature = "alloc")]
mod mekf;
#[cfg(feature = "alloc")]
mod problem;
#[cfg(feature = "alloc")]
mod run;
#[cfg(feature = "alloc")]
mod simulated;
mod stream;
mod tuning;

#[cfg(feature = "alloc")]
pub use bls::{Bls, BlsSolution};
pub use error::EstimationError;
#[cfg(feature = "alloc")]
pub use estimate::{BlsEstimate, MekfEstimate};
#[cfg(feature = "alloc")]
pub use mekf::MekfOutput;
#[cfg(feature = "alloc")]
pub use problem::{Problem, summarize};
#[cfg(feature = "alloc")]
pub use run::{Estimator, residual_statistics};
#[cfg(feature = "alloc")]
pub use simulated::SimulatedData;
pub use stream::{MekfState, StreamingMekf, TrackerFrame, Update};
pub use tuning::{MeasurementNoise, Mekf, ProcessNoise, axis_noise};
