#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("pseudonoise needs float math: enable the `std` (default) or the `libm` feature");

pub mod analytic;
mod approx_impls;
pub mod attitude;
mod error;
pub mod estimation;
#[cfg(feature = "std")]
pub mod io;
mod noise;
pub mod periodogram;
mod propagation;
mod real;
mod residual;
mod sample;
mod sensor;
#[cfg(feature = "serde")]
mod serde_impls;
mod stats;
#[cfg(feature = "alloc")]
pub mod sweep;
pub mod three_axis;
mod time;
mod vibration;

pub use error::Error;
/// The linear-algebra crate of the 3-axis types (`UnitQuaternion`, `Vector3`, …), re-exported so
/// that users name the same version as the crate: `use pseudonoise::nalgebra::UnitQuaternion;`.
pub use nalgebra;
pub use propagation::{Propagation, propagate};
pub use real::Real;
pub use residual::{Residual, Residuals, Span, residuals};
pub use sensor::{
    AttitudeSensor, Declared, DisplacementSensor, Gyro, GyroSample, Measurement, RateSensor, Sampled,
    Schedule,
};
pub use stats::{Statistics, Summary};
pub use time::Time;
#[cfg(feature = "alloc")]
pub use vibration::MultiTone;
pub use vibration::{Sinusoid, Vibration, cadence};
