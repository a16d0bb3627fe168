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

mod bls;
mod error;
mod estimate;
mod mekf;
mod problem;
mod run;
mod simulated;

pub use bls::{Bls, BlsSolution};
pub use error::EstimationError;
pub use estimate::{BlsEstimate, MekfEstimate, Update};
pub use mekf::{Mekf, MekfOutput, MekfState, ProcessNoise};
pub use problem::{MeasurementNoise, Problem, summarize};
pub use run::{Estimator, residual_statistics};
pub use simulated::SimulatedData;
