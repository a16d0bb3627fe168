//! The 3-axis model: attitude on the rotation group, a 3-axis integrating gyro, star trackers.
//!
//! Builds on the 1-D core (the same [`Vibration`](crate::Vibration) drives the oscillation, the
//! same [`Schedule`](crate::Schedule)s and [`Propagation`](crate::Propagation) modes apply) and
//! knows nothing of estimators. Frames and rotation conventions: `docs/conventions.md`.

pub mod data;
pub mod propagation;

pub use data::{GyroSample3, StarObservation};
pub use propagation::propagate_rotation;
