//! Data in and out (needs `std`): gyro samples, star observations and run configurations as CSV,
//! attitude histories as CCSDS Attitude Ephemeris Messages, and the summary of what a data set
//! should show.
//!
//! Every format is specified in `docs/formats.md` (columns, units, conventions). In short:
//! - [`write_gyro_csv`] / [`read_gyro_csv`]: [`GyroSample3`](crate::three_axis::GyroSample3)s,
//!   quaternion plus the rotation vector since the previous sample;
//! - [`write_stars_csv`] / [`read_stars_csv`]:
//!   [`StarObservation`](crate::three_axis::StarObservation)s, unit vector plus focal-plane
//!   angles;
//! - [`write_attitude_csv`] / [`read_attitude_csv`]: an attitude history `M(t)` (GCI → body),
//!   e.g. the truth at every observation;
//! - [`write_config_csv`] / [`read_config_csv`]: a [`RunConfig`];
//! - [`write_aem`] / [`read_aem`]: an attitude history `M(t)` (GCI → body) as a CCSDS AEM (KVN,
//!   version 1.0 of 504.0-B-1 or 2.0 of 504.0-B-2, [`AemVersion`]), epochs from an [`Epoch`]
//!   for `t = 0` in UTC (leap seconds counted), TAI, TT, GPS or TDB ([`TimeSystem`]);
//! - [`gyro_from_samples`] / [`observations_from`]: the readers' checks for data already in
//!   memory;
//! - [`tracker_summary`]: predicted and realised statistics per tracker axis.
//!
//! Numbers are written in the shortest form that parses back to the same `f64`, so a write and
//! a read return the data bit for bit, and an estimator run on the data read back reproduces the
//! in-memory result exactly. Readers stop at the first malformed line with a [`FormatError`]
//! naming the [`Position`] and the field; no row is skipped and nothing panics.
//!
//! # Example
//! ```
//! use nalgebra::UnitQuaternion;
//! use pseudonoise::io::{read_gyro_csv, write_gyro_csv};
//! use pseudonoise::three_axis::GyroSample3;
//! use pseudonoise::Time;
//! let samples: Vec<_> = (0..4)
//!     .map(|k| GyroSample3 {
//!         index: k,
//!         time: Time::on_grid(0.0, 0.1, k),
//!         rotation: UnitQuaternion::from_euler_angles(1e-5 * k as f64, 0.0, 3e-6),
//!     })
//!     .collect();
//! let mut file = Vec::new();
//! write_gyro_csv(&mut file, &samples)?;
//! assert_eq!(read_gyro_csv(file.as_slice())?, samples);
//! # Ok::<(), pseudonoise::io::FormatError>(())
//! ```
//!
//! A team's own telemetry into the batch estimator (the gyro reference epoch `t_ref` of the bias
//! model is the first sample's time unless set with `Problem::with_gyro_epoch`, e.g. from
//! [`RunConfig::gyro_reference_s`]):
//! ```no_run
//! use nalgebra::{UnitQuaternion, Vector3};
//! use pseudonoise::estimation::{Bls, BlsSolution, MeasurementNoise, Problem};
//! use pseudonoise::io::{read_gyro_csv, read_stars_csv};
//! use pseudonoise::Propagation;
//! use std::{fs::File, io::BufReader};
//!
//! /// `alignments[j]`: body → tracker j; `start`: a first guess of the attitude (GCI → body).
//! fn fit(
//!     alignments: &[UnitQuaternion<f64>],
//!     start: UnitQuaternion<f64>,
//! ) -> Result<BlsSolution<f64>, Box<dyn std::error::Error>> {
//!     let gyro = read_gyro_csv(BufReader::new(File::open("gyro.csv")?))?;
//!     let stars = read_stars_csv(BufReader::new(File::open("stars.csv")?), alignments.len())?;
//!     let problem = Problem::new(&gyro, &stars, alignments, Propagation::Interpolate)?;
//!     let bls = Bls::new(MeasurementNoise::new(1.0)?).with_bias(true);
//!     Ok(bls.solve(&problem, start, Vector3::zeros())?)
//! }
//! ```

mod aem;
mod config;
mod error;
mod summary;
mod telemetry;
mod text;
mod time;

pub use aem::{AemHeader, AemSegment, AemVersion, QuaternionType, ccsds_components, read_aem, write_aem};
pub use config::{CONFIG_HEADER, RunConfig, TrackerConfig, read_config_csv, write_config_csv};
pub use error::{FormatError, Position};
pub use summary::{AxisStatistics, TrackerSummary, tracker_summary};
pub use telemetry::{
    ANGLE_TOLERANCE, ATTITUDE_HEADER, AttitudeRecord, GYRO_HEADER, STAR_HEADER, gyro_from_samples,
    observations_from, read_attitude_csv, read_gyro_csv, read_stars_csv, rotation_increment,
    write_attitude_csv, write_gyro_csv, write_stars_csv,
};
pub use time::{EPOCH_FRACTION_DIGITS, Epoch, TimeSystem, tai_minus_utc};
