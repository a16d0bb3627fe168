//! Validated deserialisation for the `serde` feature.
//!
//! A type whose constructor checks its parameters is deserialised in two steps: serde fills one
//! of the raw structs below (same field names as the type's serialised form), then `TryFrom`
//! re-runs the public constructor and builder methods on those fields. A deserialised value is
//! therefore always one the constructor could have produced, and invalid input is refused with
//! the constructor's own error (its `Display` text becomes the serde error message).
//!
//! Fields the type derives from others (e.g. [`Sinusoid`]'s reduced phase, the projected
//! predictions of [`crate::io::TrackerSummary`]) are serialised but ignored on input and
//! recomputed. Round trips are bit-exact except for [`SingleAxisOscillation`], whose constructor
//! renormalises its axis and base (a few ulps).
//!
//! The `io` summary and configuration types (with `std`) have no constructor to re-run; their
//! raw structs check what their readers and producers guarantee instead (finite numbers, unit
//! directions and rotations, the shape of [`crate::io::AxisStatistics`]).

use crate::error::Error;
use crate::real::Real;
use crate::sensor::{DisplacementSensor, Gyro, Schedule};
use crate::three_axis::{Gyro3, GyroSample3, SingleAxisOscillation, StarObservation, ThreeAxisError};
use crate::time::Time;
use crate::vibration::{Sinusoid, Vibration};
use core::fmt;
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use serde::Deserialize;

/// Raw fields of [`Time`].
#[derive(Deserialize)]
pub(crate) struct TimeRepr<T> {
    hi: T,
    lo: T,
}

/// A [`Time`] whose two parts are not a normalised compensated sum.
#[derive(Debug)]
pub(crate) struct UnnormalizedTime {
    hi: f64,
    lo: f64,
}

impl fmt::Display for UnnormalizedTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "time parts hi = {} s, lo = {} s are not a normalised compensated sum (need lo = 0, or finite parts \
             with hi + lo == hi)",
            crate::real::Compact(self.hi),
            crate::real::Compact(self.lo)
        )
    }
}

impl<T: Real> TryFrom<TimeRepr<T>> for Time<T> {
    type Error = UnnormalizedTime;
    fn try_from(r: TimeRepr<T>) -> Result<Self, Self::Error> {
        if r.lo == T::zero() {
            return Ok(Time::new(r.hi));
        }
        // A normalised pair has finite parts and a low part below half an ulp of the high part.
        // Rebuild it through the public API (`offset` is a compensated sum) and insist that the
        // parts come back unchanged.
        if r.hi.finite() && r.lo.finite() && r.hi + r.lo == r.hi {
            let rebuilt = Time::new(r.hi).offset(r.lo);
            if rebuilt.hi() == r.hi && rebuilt.lo() == r.lo {
                return Ok(rebuilt);
            }
        }
        Err(UnnormalizedTime { hi: r.hi.as_f64(), lo: r.lo.as_f64() })
    }
}

/// Raw fields of [`Sinusoid`] (the reduced phase is recomputed).
#[derive(Deserialize)]
pub(crate) struct SinusoidRepr<T> {
    amplitude: T,
    frequency: T,
    phase: T,
}

impl<T: Real> TryFrom<SinusoidRepr<T>> for Sinusoid<T> {
    type Error = Error;
    fn try_from(r: SinusoidRepr<T>) -> Result<Self, Error> {
        Sinusoid::new(r.amplitude, r.frequency, r.phase)
    }
}

/// Raw fields of [`crate::MultiTone`].
#[cfg(feature = "alloc")]
#[derive(Deserialize)]
pub(crate) struct MultiToneRepr<T: Real> {
    tones: alloc::vec::Vec<Sinusoid<T>>,
}

#[cfg(feature = "alloc")]
impl<T: Real> TryFrom<MultiToneRepr<T>> for crate::vibration::MultiTone<T> {
    type Error = Error;
    fn try_from(r: MultiToneRepr<T>) -> Result<Self, Error> {
        crate::vibration::MultiTone::new(r.tones)
    }
}

/// Raw fields of [`Schedule`].
#[derive(Deserialize)]
pub(crate) struct ScheduleRepr<T> {
    start: T,
    interval: T,
    count: Option<u64>,
    tag_resolution: Option<T>,
}

impl<T: Real> TryFrom<ScheduleRepr<T>> for Schedule<T> {
    type Error = Error;
    fn try_from(r: ScheduleRepr<T>) -> Result<Self, Error> {
        let mut s = Schedule::new(r.start, r.interval)?;
        if let Some(n) = r.count {
            s = s.with_count(n)?;
        }
        if let Some(q) = r.tag_resolution {
            s = s.with_tag_resolution(q)?;
        }
        Ok(s)
    }
}

/// Raw fields of [`Gyro`].
#[derive(Deserialize)]
pub(crate) struct GyroRepr<T: Real> {
    schedule: Schedule<T>,
    /// Absent in files written before 0.2.0: no delay.
    #[serde(default = "zero")]
    delay: T,
    bias: T,
    angle_noise: T,
    angle_quantum: Option<T>,
    seed: u64,
}

impl<T: Real> TryFrom<GyroRepr<T>> for Gyro<T> {
    type Error = Error;
    fn try_from(r: GyroRepr<T>) -> Result<Self, Error> {
        let mut g = Gyro::ideal(r.schedule)
            .with_delay(r.delay)?
            .with_bias(r.bias)?
            .with_angle_noise(r.angle_noise, r.seed)?;
        if let Some(q) = r.angle_quantum {
            g = g.with_angle_quantum(q)?;
        }
        Ok(g)
    }
}

/// Raw fields of [`DisplacementSensor`].
#[derive(Deserialize)]
pub(crate) struct DisplacementSensorRepr<T: Real> {
    schedule: Schedule<T>,
    noise: T,
    seed: u64,
    /// The fields below are absent in files written before 0.2.0: no error.
    #[serde(default = "zero")]
    delay: T,
    #[serde(default = "zero")]
    bias: T,
    #[serde(default = "none")]
    quantum: Option<T>,
}

/// The defaults of the error fields added in 0.2.0.
fn zero<T: Real>() -> T {
    T::zero()
}
fn none<T>() -> Option<T> {
    None
}

impl<T: Real> TryFrom<DisplacementSensorRepr<T>> for DisplacementSensor<T> {
    type Error = Error;
    fn try_from(r: DisplacementSensorRepr<T>) -> Result<Self, Error> {
        let s = DisplacementSensor::exact(r.schedule)
            .with_noise(r.noise, r.seed)?
            .with_delay(r.delay)?
            .with_bias(r.bias)?;
        match r.quantum {
            Some(q) => s.with_quantum(q),
            None => Ok(s),
        }
    }
}

/// Checks a deserialised unit vector by the 3-axis constructors' rule, keeping its bits so
/// that a round trip is exact.
fn unit_vector<T: Real>(parameter: &'static str, v: Vector3<T>) -> Result<Unit<Vector3<T>>, ThreeAxisError> {
    crate::three_axis::check_unit_vector(parameter, &v)?;
    Ok(Unit::new_unchecked(v))
}

/// As [`unit_vector`], for a unit quaternion.
fn unit_quaternion<T: Real>(
    parameter: &'static str,
    q: Quaternion<T>,
) -> Result<UnitQuaternion<T>, ThreeAxisError> {
    crate::three_axis::check_unit_quaternion(parameter, &q)?;
    Ok(UnitQuaternion::new_unchecked(q))
}

/// Raw fields of [`GyroSample3`] (the rotation is checked to be a unit quaternion).
#[derive(Deserialize)]
pub(crate) struct GyroSample3Repr<T: Real> {
    index: i64,
    time: Time<T>,
    rotation: Quaternion<T>,
}

impl<T: Real> TryFrom<GyroSample3Repr<T>> for GyroSample3<T> {
    type Error = ThreeAxisError;
    fn try_from(r: GyroSample3Repr<T>) -> Result<Self, ThreeAxisError> {
        Ok(GyroSample3 { index: r.index, time: r.time, rotation: unit_quaternion("rotation", r.rotation)? })
    }
}

/// Raw fields of [`StarObservation`] (both directions are checked to be unit vectors).
#[derive(Deserialize)]
pub(crate) struct StarObservationRepr<T: Real> {
    time: Time<T>,
    tracker: usize,
    star: usize,
    measured: Vector3<T>,
    reference: Vector3<T>,
}

impl<T: Real> TryFrom<StarObservationRepr<T>> for StarObservation<T> {
    type Error = ThreeAxisError;
    fn try_from(r: StarObservationRepr<T>) -> Result<Self, ThreeAxisError> {
        Ok(StarObservation {
            time: r.time,
            tracker: r.tracker,
            star: r.star,
            measured: unit_vector("measured", r.measured)?,
            reference: unit_vector("reference", r.reference)?,
        })
    }
}

/// Raw fields of [`Gyro3`].
#[derive(Deserialize)]
pub(crate) struct Gyro3Repr<T: Real> {
    schedule: Schedule<T>,
    reference: Time<T>,
    bias: Vector3<T>,
    angle_noise: T,
    angle_quantum: Option<T>,
    seed: u64,
}

impl<T: Real> TryFrom<Gyro3Repr<T>> for Gyro3<T> {
    type Error = ThreeAxisError;
    fn try_from(r: Gyro3Repr<T>) -> Result<Self, ThreeAxisError> {
        let mut g = Gyro3::ideal(r.schedule)
            .with_reference(r.reference.value())?
            .with_bias(r.bias)?
            .with_angle_noise(r.angle_noise, r.seed)?;
        if let Some(q) = r.angle_quantum {
            g = g.with_angle_quantum(q)?;
        }
        Ok(g)
    }
}

/// Raw fields of [`SingleAxisOscillation`] (base and axis are re-checked and renormalised by the
/// constructor; normalising an already normalised value again can move a component by an ulp or
/// two, so this is the one type whose round trip is not always bit-exact — `tests/serde.rs`
/// measures it).
#[derive(Deserialize)]
pub(crate) struct SingleAxisOscillationRepr<T: Real, V> {
    base: Quaternion<T>,
    axis: Vector3<T>,
    vibration: V,
}

impl<T: Real, V: Vibration<T>> TryFrom<SingleAxisOscillationRepr<T, V>> for SingleAxisOscillation<T, V> {
    type Error = ThreeAxisError;
    fn try_from(r: SingleAxisOscillationRepr<T, V>) -> Result<Self, ThreeAxisError> {
        // The constructor checks the norm of the quaternion it is given; `new_unchecked` only
        // wraps the raw value for that check.
        SingleAxisOscillation::new(UnitQuaternion::new_unchecked(r.base), r.axis, r.vibration)
    }
}

/// Written by hand rather than derived: the derive's `bound` for two type parameters does not fit
/// on one attribute line.
impl<'de, T, V> Deserialize<'de> for SingleAxisOscillation<T, V>
where
    T: Real + Deserialize<'de>,
    V: Vibration<T> + Deserialize<'de>,
{
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let raw = SingleAxisOscillationRepr::deserialize(deserializer)?;
        Self::try_from(raw).map_err(serde::de::Error::custom)
    }
}

mod estimation {
    use crate::error::Error;
    #[cfg(feature = "alloc")]
    use crate::estimation::Bls;
    use crate::estimation::{MeasurementNoise, Mekf, ProcessNoise};
    use crate::real::Real;
    #[cfg(feature = "alloc")]
    use crate::time::Time;
    use serde::Deserialize;

    /// Raw fields of [`MeasurementNoise`].
    #[derive(Deserialize)]
    pub(crate) struct MeasurementNoiseRepr<T> {
        sensor_arcsec: T,
        pseudonoise_rad: T,
    }

    impl<T: Real> TryFrom<MeasurementNoiseRepr<T>> for MeasurementNoise<T> {
        type Error = Error;
        fn try_from(r: MeasurementNoiseRepr<T>) -> Result<Self, Error> {
            MeasurementNoise::new(r.sensor_arcsec)?.with_pseudonoise(r.pseudonoise_rad)
        }
    }

    /// Raw fields of [`ProcessNoise`].
    #[derive(Deserialize)]
    pub(crate) struct ProcessNoiseRepr<T> {
        arw: T,
        rrw: T,
    }

    impl<T: Real> TryFrom<ProcessNoiseRepr<T>> for ProcessNoise<T> {
        type Error = Error;
        fn try_from(r: ProcessNoiseRepr<T>) -> Result<Self, Error> {
            ProcessNoise::new(r.arw, r.rrw)
        }
    }

    /// Raw fields of [`Bls`].
    #[cfg(feature = "alloc")]
    #[derive(Deserialize)]
    pub(crate) struct BlsRepr<T: Real> {
        noise: MeasurementNoise<T>,
        bias: bool,
        epoch: Option<Time<T>>,
        max_iterations: usize,
        tolerance: T,
        max_condition: T,
    }

    #[cfg(feature = "alloc")]
    impl<T: Real> TryFrom<BlsRepr<T>> for Bls<T> {
        type Error = Error;
        fn try_from(r: BlsRepr<T>) -> Result<Self, Error> {
            let mut b = Bls::new(r.noise).with_bias(r.bias).with_max_iterations(r.max_iterations);
            if let Some(epoch) = r.epoch {
                b = b.with_epoch(epoch);
            }
            b.with_tolerance(r.tolerance)?.with_max_condition(r.max_condition)
        }
    }

    /// Raw fields of [`Mekf`].
    #[derive(Deserialize)]
    pub(crate) struct MekfRepr<T: Real> {
        noise: MeasurementNoise<T>,
        process: ProcessNoise<T>,
        attitude_sigma: T,
        bias_sigma: T,
        window: T,
        iterations: usize,
    }

    impl<T: Real> TryFrom<MekfRepr<T>> for Mekf<T> {
        type Error = Error;
        fn try_from(r: MekfRepr<T>) -> Result<Self, Error> {
            Mekf::new(r.noise, r.process)
                .with_initial_sigmas(r.attitude_sigma, r.bias_sigma)?
                .with_convergence_window(r.window)
                .map(|m| m.with_update_iterations(r.iterations))
        }
    }
}

#[cfg(feature = "alloc")]
pub(crate) use estimation::BlsRepr;
pub(crate) use estimation::{MeasurementNoiseRepr, MekfRepr, ProcessNoiseRepr};

/// The `io` summary and configuration types (`std` only).
#[cfg(feature = "std")]
mod io {
    use super::{unit_quaternion, unit_vector};
    use crate::analytic::Prediction;
    use crate::error::Error;
    use crate::io::{AxisStatistics, RunConfig, TrackerConfig, TrackerSummary};
    use crate::propagation::Propagation;
    use crate::three_axis::ThreeAxisError;
    use nalgebra::{Quaternion, Vector3};
    use serde::Deserialize;

    /// Why a deserialised `io` value was refused.
    #[derive(Debug, thiserror::Error)]
    pub(crate) enum IoValueError {
        /// A number out of its range (non-finite, negative).
        #[error(transparent)]
        Value(#[from] Error),
        /// A direction or rotation that is not of unit norm.
        #[error(transparent)]
        Geometry(#[from] ThreeAxisError),
        /// Axis statistics whose present values do not fit their count.
        #[error(
            "axis statistics of {count} residuals: `{field}` must be {must_be}, as in a summary of that many"
        )]
        Shape {
            /// The number of residuals given.
            count: u64,
            /// The field whose presence is wrong.
            field: &'static str,
            /// `present` or `absent (null)`.
            must_be: &'static str,
        },
        /// A derived field that contradicts the fields it derives from.
        #[error("`{field}` contradicts the other fields")]
        Inconsistent {
            /// The field.
            field: &'static str,
        },
    }

    fn finite(parameter: &'static str, value: f64) -> Result<f64, Error> {
        if value.is_finite() { Ok(value) } else { Err(Error::NonFinite { parameter, value }) }
    }

    fn non_negative(parameter: &'static str, value: f64) -> Result<f64, Error> {
        if finite(parameter, value)? < 0.0 { Err(Error::Negative { parameter, value }) } else { Ok(value) }
    }

    /// Raw fields of [`AxisStatistics`].
    #[derive(Deserialize)]
    pub(crate) struct AxisStatisticsRepr {
        count: u64,
        mean_arcsec: Option<f64>,
        std_arcsec: Option<f64>,
        rms_arcsec: Option<f64>,
    }

    impl TryFrom<AxisStatisticsRepr> for AxisStatistics {
        type Error = IoValueError;
        fn try_from(r: AxisStatisticsRepr) -> Result<Self, IoValueError> {
            let count = r.count;
            let shape = |field: &'static str, value: Option<f64>, minimum: u64| {
                let present = count >= minimum;
                if value.is_some() == present {
                    Ok(())
                } else {
                    let must_be = if present { "present" } else { "absent (null)" };
                    Err(IoValueError::Shape { count, field, must_be })
                }
            };
            shape("mean_arcsec", r.mean_arcsec, 1)?;
            shape("std_arcsec", r.std_arcsec, 2)?;
            shape("rms_arcsec", r.rms_arcsec, 1)?;
            Ok(Self {
                count,
                mean_arcsec: r.mean_arcsec.map(|m| finite("mean_arcsec", m)).transpose()?,
                std_arcsec: r.std_arcsec.map(|s| non_negative("std_arcsec", s)).transpose()?,
                rms_arcsec: r.rms_arcsec.map(|s| non_negative("rms_arcsec", s)).transpose()?,
            })
        }
    }

    /// Fields of [`TrackerSummary`]. The predictions depend on the tracker's catalog, which the
    /// summary does not carry, so they are checked (finite, a non-negative std, the perturbed
    /// axis the one of the larger boresight gain) rather than recomputed.
    #[derive(Deserialize)]
    pub(crate) struct TrackerSummaryRepr {
        tracker: usize,
        gain: [f64; 2],
        perturbed_axis: usize,
        predicted_std_arcsec: [f64; 2],
        /// Absent in the form of 0.2.0: then the noise is 0 and the pseudonoise part the std.
        #[serde(default)]
        predicted_pseudonoise_std_arcsec: Option<[f64; 2]>,
        #[serde(default)]
        noise_arcsec: Option<f64>,
        predicted_mean_arcsec: [f64; 2],
        prediction: Prediction<f64>,
        realised: [AxisStatistics; 2],
    }

    impl TryFrom<TrackerSummaryRepr> for TrackerSummary {
        type Error = IoValueError;
        fn try_from(r: TrackerSummaryRepr) -> Result<Self, IoValueError> {
            for g in r.gain {
                finite("gain", g)?;
            }
            for m in r.predicted_mean_arcsec {
                finite("predicted_mean_arcsec", m)?;
            }
            for s in r.predicted_std_arcsec {
                non_negative("predicted_std_arcsec", s)?;
            }
            let pseudonoise = r.predicted_pseudonoise_std_arcsec.unwrap_or(r.predicted_std_arcsec);
            for s in pseudonoise {
                non_negative("predicted_pseudonoise_std_arcsec", s)?;
            }
            let noise = non_negative("noise_arcsec", r.noise_arcsec.unwrap_or(0.0))?;
            let larger = if r.gain[0].abs() > r.gain[1].abs() { 0 } else { 1 };
            if r.perturbed_axis != larger {
                return Err(IoValueError::Inconsistent { field: "perturbed_axis" });
            }
            Ok(TrackerSummary {
                tracker: r.tracker,
                gain: r.gain,
                perturbed_axis: r.perturbed_axis,
                predicted_std_arcsec: r.predicted_std_arcsec,
                predicted_pseudonoise_std_arcsec: pseudonoise,
                noise_arcsec: noise,
                predicted_mean_arcsec: r.predicted_mean_arcsec,
                prediction: r.prediction,
                realised: r.realised,
            })
        }
    }

    /// Raw fields of [`TrackerConfig`].
    #[derive(Deserialize)]
    pub(crate) struct TrackerConfigRepr {
        alignment: Quaternion<f64>,
        half_fov_rad: f64,
        noise_arcsec: f64,
    }

    impl TryFrom<TrackerConfigRepr> for TrackerConfig {
        type Error = IoValueError;
        fn try_from(r: TrackerConfigRepr) -> Result<Self, IoValueError> {
            Ok(TrackerConfig {
                alignment: unit_quaternion("alignment", r.alignment)?,
                half_fov_rad: finite("half_fov_rad", r.half_fov_rad)?,
                noise_arcsec: finite("noise_arcsec", r.noise_arcsec)?,
            })
        }
    }

    /// Raw fields of [`RunConfig`].
    #[derive(Deserialize)]
    pub(crate) struct RunConfigRepr {
        amplitude_rad: f64,
        frequency_hz: f64,
        phase_rad: f64,
        axis: Vector3<f64>,
        base_attitude: Quaternion<f64>,
        mode: Propagation,
        gyro_start_s: f64,
        gyro_interval_s: f64,
        gyro_reference_s: f64,
        gyro_bias_rad_s: Vector3<f64>,
        gyro_angle_noise_rad: f64,
        gyro_angle_quantum_rad: f64,
        star_start_s: f64,
        star_interval_s: f64,
        span_s: f64,
        seed: u64,
        trackers: Vec<TrackerConfig>,
    }

    impl TryFrom<RunConfigRepr> for RunConfig {
        type Error = IoValueError;
        fn try_from(r: RunConfigRepr) -> Result<Self, IoValueError> {
            for &x in r.gyro_bias_rad_s.iter() {
                finite("gyro_bias_rad_s", x)?;
            }
            Ok(RunConfig {
                amplitude_rad: finite("amplitude_rad", r.amplitude_rad)?,
                frequency_hz: finite("frequency_hz", r.frequency_hz)?,
                phase_rad: finite("phase_rad", r.phase_rad)?,
                axis: unit_vector("axis", r.axis)?.into_inner(),
                base_attitude: unit_quaternion("base_attitude", r.base_attitude)?,
                mode: r.mode,
                gyro_start_s: finite("gyro_start_s", r.gyro_start_s)?,
                gyro_interval_s: finite("gyro_interval_s", r.gyro_interval_s)?,
                gyro_reference_s: finite("gyro_reference_s", r.gyro_reference_s)?,
                gyro_bias_rad_s: r.gyro_bias_rad_s,
                gyro_angle_noise_rad: finite("gyro_angle_noise_rad", r.gyro_angle_noise_rad)?,
                gyro_angle_quantum_rad: finite("gyro_angle_quantum_rad", r.gyro_angle_quantum_rad)?,
                star_start_s: finite("star_start_s", r.star_start_s)?,
                star_interval_s: finite("star_interval_s", r.star_interval_s)?,
                span_s: finite("span_s", r.span_s)?,
                seed: r.seed,
                trackers: r.trackers,
            })
        }
    }
}

#[cfg(feature = "std")]
pub(crate) use io::{AxisStatisticsRepr, RunConfigRepr, TrackerConfigRepr, TrackerSummaryRepr};
