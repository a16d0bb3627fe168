//! The 3-axis model: attitude on the rotation group, a 3-axis integrating gyro, star trackers
//! and their residuals against an attitude estimate (the paper's "Simulations" section).
//!
//! Builds on the 1-D core (the same [`Vibration`](crate::Vibration) drives the oscillation, the
//! same [`Schedule`](crate::Schedule)s, [`Propagation`](crate::Propagation) modes,
//! [`Span`](crate::Span)s and [`Summary`](crate::Summary) statistics apply) and knows nothing of
//! estimators: they plug in through [`AttitudeEstimate`]. Frames and rotation conventions:
//! `docs/conventions.md`, "3-axis frames and rotations".
//!
//! The pieces:
//! - truth: [`AttitudeMotion`], with [`SingleAxisOscillation`] (eq. 9 on a base attitude) and
//!   [`MultiAxisOscillation`] (several vibrations, each about its own body axis);
//! - sensors: [`Gyro3`] (a [`RateSensor`](crate::RateSensor) reporting [`GyroSample3`]s) and
//!   [`StarTracker`] (an [`AttitudeSensor`](crate::AttitudeSensor) whose [`Exposure`]s yield
//!   [`StarObservation`]s), with [`paper_trackers`] for the paper's layout;
//! - residuals: [`star_residuals`] streams [`StarResidual`]s against an [`AttitudeEstimate`]
//!   such as [`GyroPropagated`]; [`ResidualSummary`] gathers their statistics;
//! - prediction: [`predict_tracker`] / [`predict_star_tracker`] give what those statistics
//!   should be per focal-plane axis, from the analytic 1-D prediction and each star's
//!   [`focal_plane_gain`]; [`predict_multi_axis_tracker`] / [`predict_multi_axis_star_tracker`]
//!   for a [`MultiAxisOscillation`], with the cross-axis terms.
//!
//! # Example
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use pseudonoise::three_axis::*;
//! use pseudonoise::{Propagation, Schedule, Sinusoid, Span};
//! let arcsec = core::f64::consts::PI / 648_000.0;
//! let deg = core::f64::consts::PI / 180.0;
//! let base = UnitQuaternion::identity();
//! // 15 arcsec at π/3 Hz about body x; gyro at cadence 0.37; stars every 2 s.
//! let vib = Sinusoid::new(15.0 * arcsec, core::f64::consts::PI / 3.0, 0.0)?;
//! let motion = SingleAxisOscillation::new(base, Vector3::x(), vib)?;
//! let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period())?).with_reference(0.0)?;
//! let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 4.0 * deg, 3.0 * deg)?;
//! for tracker in &trackers {
//!     let estimate = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
//!     let stats = star_residuals(&motion, tracker, estimate, Span::first(2000))?.summary();
//!     let motion_axis = if tracker.id() == 0 { 1 } else { 0 };
//!     let std = stats.focal_plane[motion_axis].std().unwrap();
//!     assert!(std > 1.0 && std < 15.0, "{std}");
//! }
//! # Ok::<(), ThreeAxisError>(())
//! ```

mod data;
mod error;
mod gyro;
mod motion;
mod predict;
mod propagation;
mod residual;
mod tracker;

pub use data::{GyroSample3, StarObservation};
pub use error::ThreeAxisError;
#[cfg(feature = "serde")]
pub(crate) use error::{check_unit_quaternion, check_unit_vector};
pub use gyro::Gyro3;
pub use motion::{AttitudeMotion, AxisVibration, MultiAxisOscillation, SingleAxisOscillation};
pub use predict::{
    MULTI_AXIS_MAX_FREQUENCIES, MultiAxisPrediction, TrackerGeometry, TrackerPrediction,
    TrackerPredictionError, focal_plane_gain, predict_multi_axis_star_tracker, predict_multi_axis_tracker,
    predict_star_tracker, predict_tracker,
};
pub use propagation::{propagate_rotation, propagate_rotation_stencil};
pub(crate) use residual::small_atan2;
pub use residual::{
    AttitudeEstimate, GyroPropagated, ResidualSummary, StarResidual, StarResiduals, star_residuals,
};
pub use tracker::{
    ARCSEC_PER_RAD, CatalogTracker, Exposure, Observations, StarSensor, StarTracker, focal_plane_angles,
    paper_trackers,
};
