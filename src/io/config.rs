//! The configuration of a simulated run (vibration, cadences, phases, noise, seed, trackers) as a
//! `parameter,value,unit` CSV.

use super::error::{FormatError, Position};
use super::text::{self, num};
use crate::propagation::Propagation;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::io::{BufRead, Write};

/// Header of the configuration CSV.
///
/// # Example
/// ```
/// # use nalgebra::{UnitQuaternion, Vector3};
/// # use pseudonoise::io::{RunConfig, TrackerConfig};
/// # use pseudonoise::Propagation;
/// # let config = RunConfig {
/// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
/// #     frequency_hz: 0.25,
/// #     phase_rad: 0.3,
/// #     axis: Vector3::x(),
/// #     base_attitude: UnitQuaternion::identity(),
/// #     mode: Propagation::Interpolate,
/// #     gyro_start_s: 1.0,
/// #     gyro_interval_s: 1.5,
/// #     gyro_reference_s: 0.0,
/// #     gyro_bias_rad_s: Vector3::zeros(),
/// #     gyro_angle_noise_rad: 0.0,
/// #     gyro_angle_quantum_rad: 0.0,
/// #     star_start_s: 0.0,
/// #     star_interval_s: 2.0,
/// #     span_s: 600.0,
/// #     seed: 7,
/// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
/// # };
/// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
/// // φ0 = 0.3 rad.
/// # use pseudonoise::io::{CONFIG_HEADER, write_config_csv};
/// let mut file = Vec::new();
/// write_config_csv(&mut file, &config)?;
/// assert_eq!(String::from_utf8_lossy(&file).lines().next(), Some(CONFIG_HEADER));
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
pub const CONFIG_HEADER: &str = "parameter,value,unit";

/// One star tracker of a [`RunConfig`].
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::io::TrackerConfig;
/// // A tracker looking along body +y (its +z), 5° half field of view, 2″ noise.
/// let alignment = UnitQuaternion::rotation_between(&Vector3::y(), &Vector3::z()).ok_or("antiparallel")?;
/// let t = TrackerConfig { alignment, half_fov_rad: 5f64.to_radians(), noise_arcsec: 2.0 };
/// assert!((t.alignment * Vector3::y() - Vector3::z()).norm() < 1e-15); // v_tracker = alignment · v_body
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// With the `serde` feature it serialises with these field names (the alignment as nalgebra's
/// `[x, y, z, w]`); deserialisation requires finite numbers and an alignment of norm within
/// `√ε` of 1 (kept bit for bit, as the other serde types do).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::TrackerConfigRepr"))]
pub struct TrackerConfig {
    /// Alignment, body → tracker (passive, nalgebra: `v_tracker = alignment * v_body`).
    pub alignment: UnitQuaternion<f64>,
    /// Field-of-view half-angle, rad.
    pub half_fov_rad: f64,
    /// White noise per focal-plane angle, 1σ, arcsec.
    pub noise_arcsec: f64,
}

/// What produced a simulated data set: enough to rebuild the estimation problem (tracker
/// alignments, propagation mode, gyro reference epoch) and to predict its pseudonoise.
///
/// Cadences and phases are derived ([`rate_cadence`](Self::rate_cadence),
/// [`rate_phase_rad`](Self::rate_phase_rad), …) and written as extra rows, which
/// [`read_config_csv`] checks against the primary ones.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::Propagation;
/// use pseudonoise::io::{RunConfig, TrackerConfig, read_config_csv, write_config_csv};
/// let config = RunConfig {
///     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0, // 15″
///     frequency_hz: 1.0 / 6.0,
///     phase_rad: 0.0,
///     axis: Vector3::x(),
///     base_attitude: UnitQuaternion::identity(),
///     mode: Propagation::Interpolate,
///     gyro_start_s: 0.0,
///     gyro_interval_s: 2.22,
///     gyro_reference_s: 0.0,
///     gyro_bias_rad_s: Vector3::zeros(),
///     gyro_angle_noise_rad: 0.0,
///     gyro_angle_quantum_rad: 0.0,
///     star_start_s: 0.0,
///     star_interval_s: 2.0,
///     span_s: 10_800.0,
///     seed: 1,
///     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.07, noise_arcsec: 0.0 }],
/// };
/// assert!((config.rate_cadence() - 0.37).abs() < 1e-15); // 2.22 s / 6 s
/// let mut file = Vec::new();
/// write_config_csv(&mut file, &config)?;
/// assert_eq!(read_config_csv(file.as_slice())?, config); // bit for bit
/// # Ok::<(), pseudonoise::io::FormatError>(())
/// ```
///
/// With the `serde` feature it serialises with these field names (the derived cadences and
/// phases are not written); deserialisation requires what [`read_config_csv`] requires: finite
/// numbers, a unit `axis` and unit quaternions (norms within `√ε` of 1, kept bit for bit), and
/// valid [`TrackerConfig`]s.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::RunConfigRepr"))]
pub struct RunConfig {
    /// Vibration amplitude A, rad (eq. 8).
    pub amplitude_rad: f64,
    /// Vibration frequency, Hz.
    pub frequency_hz: f64,
    /// Vibration phase φ0 at t = 0, rad (eq. 8).
    pub phase_rad: f64,
    /// Oscillation axis, body frame, unit vector.
    pub axis: Vector3<f64>,
    /// Base attitude, GCI → body (passive, nalgebra).
    pub base_attitude: UnitQuaternion<f64>,
    /// How the attitude between gyro samples is formed.
    pub mode: Propagation,
    /// Time of gyro sample 0, s.
    pub gyro_start_s: f64,
    /// Gyro sample interval, s.
    pub gyro_interval_s: f64,
    /// Gyro reference epoch `t_ref` (rotations accumulate from it), s.
    pub gyro_reference_s: f64,
    /// Gyro rate bias, rad/s, body axes.
    pub gyro_bias_rad_s: Vector3<f64>,
    /// Gyro white angle noise per axis, 1σ, rad.
    pub gyro_angle_noise_rad: f64,
    /// Gyro angle quantum, rad (0: none).
    pub gyro_angle_quantum_rad: f64,
    /// Time of star exposure 0, s.
    pub star_start_s: f64,
    /// Star exposure interval, s.
    pub star_interval_s: f64,
    /// Length of the data span, s.
    pub span_s: f64,
    /// Seed of every noise stream.
    pub seed: u64,
    /// The trackers, by id.
    pub trackers: Vec<TrackerConfig>,
}

impl RunConfig {
    /// Rate cadence `c = gyro interval / vibration period` (`docs/conventions.md`).
    ///
    /// # Example
    /// ```
    /// # use nalgebra::{UnitQuaternion, Vector3};
    /// # use pseudonoise::io::{RunConfig, TrackerConfig};
    /// # use pseudonoise::Propagation;
    /// # let config = RunConfig {
    /// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
    /// #     frequency_hz: 0.25,
    /// #     phase_rad: 0.3,
    /// #     axis: Vector3::x(),
    /// #     base_attitude: UnitQuaternion::identity(),
    /// #     mode: Propagation::Interpolate,
    /// #     gyro_start_s: 1.0,
    /// #     gyro_interval_s: 1.5,
    /// #     gyro_reference_s: 0.0,
    /// #     gyro_bias_rad_s: Vector3::zeros(),
    /// #     gyro_angle_noise_rad: 0.0,
    /// #     gyro_angle_quantum_rad: 0.0,
    /// #     star_start_s: 0.0,
    /// #     star_interval_s: 2.0,
    /// #     span_s: 600.0,
    /// #     seed: 7,
    /// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
    /// # };
    /// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
    /// // φ0 = 0.3 rad.
    /// assert_eq!(config.rate_cadence(), 0.375); // 1.5 s × 0.25 Hz
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn rate_cadence(&self) -> f64 {
        self.gyro_interval_s * self.frequency_hz
    }
    /// Sensor cadence, star interval / vibration period.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::{UnitQuaternion, Vector3};
    /// # use pseudonoise::io::{RunConfig, TrackerConfig};
    /// # use pseudonoise::Propagation;
    /// # let config = RunConfig {
    /// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
    /// #     frequency_hz: 0.25,
    /// #     phase_rad: 0.3,
    /// #     axis: Vector3::x(),
    /// #     base_attitude: UnitQuaternion::identity(),
    /// #     mode: Propagation::Interpolate,
    /// #     gyro_start_s: 1.0,
    /// #     gyro_interval_s: 1.5,
    /// #     gyro_reference_s: 0.0,
    /// #     gyro_bias_rad_s: Vector3::zeros(),
    /// #     gyro_angle_noise_rad: 0.0,
    /// #     gyro_angle_quantum_rad: 0.0,
    /// #     star_start_s: 0.0,
    /// #     star_interval_s: 2.0,
    /// #     span_s: 600.0,
    /// #     seed: 7,
    /// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
    /// # };
    /// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
    /// // φ0 = 0.3 rad.
    /// assert_eq!(config.sensor_cadence(), 0.5); // 2 s × 0.25 Hz: two exposures per period
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn sensor_cadence(&self) -> f64 {
        self.star_interval_s * self.frequency_hz
    }
    /// Vibration phase `ωt + φ0` at gyro sample 0, reduced to `[0, 2π)`, rad.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::{UnitQuaternion, Vector3};
    /// # use pseudonoise::io::{RunConfig, TrackerConfig};
    /// # use pseudonoise::Propagation;
    /// # let config = RunConfig {
    /// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
    /// #     frequency_hz: 0.25,
    /// #     phase_rad: 0.3,
    /// #     axis: Vector3::x(),
    /// #     base_attitude: UnitQuaternion::identity(),
    /// #     mode: Propagation::Interpolate,
    /// #     gyro_start_s: 1.0,
    /// #     gyro_interval_s: 1.5,
    /// #     gyro_reference_s: 0.0,
    /// #     gyro_bias_rad_s: Vector3::zeros(),
    /// #     gyro_angle_noise_rad: 0.0,
    /// #     gyro_angle_quantum_rad: 0.0,
    /// #     star_start_s: 0.0,
    /// #     star_interval_s: 2.0,
    /// #     span_s: 600.0,
    /// #     seed: 7,
    /// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
    /// # };
    /// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
    /// // φ0 = 0.3 rad.
    /// // Gyro sample 0 is a quarter period in: ωt + φ0 = π/2 + 0.3.
    /// assert!((config.rate_phase_rad() - (core::f64::consts::FRAC_PI_2 + 0.3)).abs() < 1e-15);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn rate_phase_rad(&self) -> f64 {
        phase(self.frequency_hz, self.gyro_start_s, self.phase_rad)
    }
    /// Vibration phase at star exposure 0, reduced to `[0, 2π)`, rad.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::{UnitQuaternion, Vector3};
    /// # use pseudonoise::io::{RunConfig, TrackerConfig};
    /// # use pseudonoise::Propagation;
    /// # let config = RunConfig {
    /// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
    /// #     frequency_hz: 0.25,
    /// #     phase_rad: 0.3,
    /// #     axis: Vector3::x(),
    /// #     base_attitude: UnitQuaternion::identity(),
    /// #     mode: Propagation::Interpolate,
    /// #     gyro_start_s: 1.0,
    /// #     gyro_interval_s: 1.5,
    /// #     gyro_reference_s: 0.0,
    /// #     gyro_bias_rad_s: Vector3::zeros(),
    /// #     gyro_angle_noise_rad: 0.0,
    /// #     gyro_angle_quantum_rad: 0.0,
    /// #     star_start_s: 0.0,
    /// #     star_interval_s: 2.0,
    /// #     span_s: 600.0,
    /// #     seed: 7,
    /// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
    /// # };
    /// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
    /// // φ0 = 0.3 rad.
    /// assert_eq!(config.sensor_phase_rad(), 0.3); // exposure 0 at t = 0: φ0
    /// // Reduced to [0, 2π): an exposure start of 7 periods and a half gives φ0 + π.
    /// let later = RunConfig { star_start_s: 30.0, ..config };
    /// assert!((later.sensor_phase_rad() - (0.3 + core::f64::consts::PI)).abs() < 1e-14);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn sensor_phase_rad(&self) -> f64 {
        phase(self.frequency_hz, self.star_start_s, self.phase_rad)
    }

    /// The `(parameter, value, unit)` rows, in file order.
    fn rows(&self) -> Vec<(String, f64, &'static str)> {
        let q = self.base_attitude.quaternion();
        let mode = match self.mode {
            Propagation::Interpolate => 0.0,
            Propagation::Extrapolate => 1.0,
        };
        let mut rows: Vec<(String, f64, &'static str)> = vec![
            ("amplitude".into(), self.amplitude_rad, "rad"),
            ("frequency".into(), self.frequency_hz, "Hz"),
            ("phase".into(), self.phase_rad, "rad"),
            ("axis_x".into(), self.axis.x, "1"),
            ("axis_y".into(), self.axis.y, "1"),
            ("axis_z".into(), self.axis.z, "1"),
            ("base_q_w".into(), q.w, "1"),
            ("base_q_x".into(), q.i, "1"),
            ("base_q_y".into(), q.j, "1"),
            ("base_q_z".into(), q.k, "1"),
            ("mode_extrapolate".into(), mode, "0 interpolate / 1 extrapolate"),
            ("gyro_start".into(), self.gyro_start_s, "s"),
            ("gyro_interval".into(), self.gyro_interval_s, "s"),
            ("gyro_reference".into(), self.gyro_reference_s, "s"),
            ("gyro_bias_x".into(), self.gyro_bias_rad_s.x, "rad/s"),
            ("gyro_bias_y".into(), self.gyro_bias_rad_s.y, "rad/s"),
            ("gyro_bias_z".into(), self.gyro_bias_rad_s.z, "rad/s"),
            ("gyro_angle_noise".into(), self.gyro_angle_noise_rad, "rad"),
            ("gyro_angle_quantum".into(), self.gyro_angle_quantum_rad, "rad"),
            ("star_start".into(), self.star_start_s, "s"),
            ("star_interval".into(), self.star_interval_s, "s"),
            ("span".into(), self.span_s, "s"),
            // The seed in two 32-bit halves: every integer of the file stays below 2³², exact for a
            // reader that holds numbers as f64 (a 64-bit seed in one cell would not be).
            ("seed_high".into(), (self.seed >> 32) as f64, "1 (seed = seed_high * 2^32 + seed_low)"),
            ("seed_low".into(), (self.seed & 0xffff_ffff) as f64, "1 (seed = seed_high * 2^32 + seed_low)"),
            ("trackers".into(), self.trackers.len() as f64, "1"),
        ];
        for (j, t) in self.trackers.iter().enumerate() {
            let a = t.alignment.quaternion();
            for (name, v, unit) in [
                ("alignment_q_w", a.w, "1"),
                ("alignment_q_x", a.i, "1"),
                ("alignment_q_y", a.j, "1"),
                ("alignment_q_z", a.k, "1"),
                ("half_fov", t.half_fov_rad, "rad"),
                ("noise", t.noise_arcsec, "arcsec"),
            ] {
                rows.push((format!("tracker_{j}_{name}"), v, unit));
            }
        }
        rows.push(("rate_cadence".into(), self.rate_cadence(), "1 (derived)"));
        rows.push(("sensor_cadence".into(), self.sensor_cadence(), "1 (derived)"));
        rows.push(("rate_phase".into(), self.rate_phase_rad(), "rad (derived)"));
        rows.push(("sensor_phase".into(), self.sensor_phase_rad(), "rad (derived)"));
        rows
    }
}

fn phase(f: f64, t: f64, phi0: f64) -> f64 {
    let cycles = f * t;
    let p = (cycles - cycles.floor()) * core::f64::consts::TAU + phi0;
    p.rem_euclid(core::f64::consts::TAU)
}

/// Writes a [`RunConfig`] as CSV: header [`CONFIG_HEADER`], one `parameter,value,unit` row per
/// value (`docs/formats.md`, "config.csv"), numbers round-tripping exactly.
///
/// # Errors
/// [`FormatError::NonFinite`] (at the row's [`Position::Record`]) for a non-finite value;
/// [`FormatError::Io`].
///
/// # Example
/// ```
/// # use nalgebra::{UnitQuaternion, Vector3};
/// # use pseudonoise::io::{RunConfig, TrackerConfig};
/// # use pseudonoise::Propagation;
/// # let config = RunConfig {
/// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
/// #     frequency_hz: 0.25,
/// #     phase_rad: 0.3,
/// #     axis: Vector3::x(),
/// #     base_attitude: UnitQuaternion::identity(),
/// #     mode: Propagation::Interpolate,
/// #     gyro_start_s: 1.0,
/// #     gyro_interval_s: 1.5,
/// #     gyro_reference_s: 0.0,
/// #     gyro_bias_rad_s: Vector3::zeros(),
/// #     gyro_angle_noise_rad: 0.0,
/// #     gyro_angle_quantum_rad: 0.0,
/// #     star_start_s: 0.0,
/// #     star_interval_s: 2.0,
/// #     span_s: 600.0,
/// #     seed: 7,
/// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
/// # };
/// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
/// // φ0 = 0.3 rad.
/// # use pseudonoise::io::write_config_csv;
/// let mut file = Vec::new();
/// write_config_csv(&mut file, &config)?;
/// let text = String::from_utf8(file)?;
/// assert!(text.lines().any(|l| l == "gyro_interval,1.5,s"));
/// assert!(text.lines().any(|l| l == "rate_cadence,0.375,1 (derived)"));
/// // A non-finite value is refused before anything is written.
/// let bad = RunConfig { span_s: f64::NAN, ..config };
/// assert!(write_config_csv(&mut Vec::new(), &bad).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_config_csv<W: Write>(mut out: W, config: &RunConfig) -> Result<(), FormatError> {
    let rows = config.rows();
    for (i, (_, v, _)) in rows.iter().enumerate() {
        text::check_finite(*v, "value", Position::Record(i))?;
    }
    writeln!(out, "{CONFIG_HEADER}")?;
    for (name, v, unit) in rows {
        let value = match name.as_str() {
            "seed_high" => (config.seed >> 32).to_string(),
            "seed_low" => (config.seed & 0xffff_ffff).to_string(),
            "trackers" => config.trackers.len().to_string(),
            _ => num(v),
        };
        writeln!(out, "{name},{value},{unit}")?;
    }
    out.flush()?;
    Ok(())
}

/// Reads a configuration written by [`write_config_csv`].
///
/// The seed is read from `seed_high` and `seed_low` (each below 2³²), or from the single `seed`
/// row of the layout 0.2.0 wrote, which is still accepted.
///
/// Every parameter must appear exactly once, none may be unknown, and the derived rows must
/// agree with the values computed from the others to 10⁻¹² relative (they are printed from the
/// same computation, so they agree exactly unless edited).
///
/// # Errors
/// [`FormatError::Header`], [`FormatError::FieldCount`], [`FormatError::BadNumber`],
/// [`FormatError::NonFinite`], [`FormatError::Duplicate`], [`FormatError::Unsupported`] (an
/// unknown parameter or mode), [`FormatError::MissingKeyword`], [`FormatError::NonUnitVector`],
/// [`FormatError::NonUnitQuaternion`], [`FormatError::Inconsistent`]; [`FormatError::Io`].
///
/// # Example
/// ```
/// # use nalgebra::{UnitQuaternion, Vector3};
/// # use pseudonoise::io::{RunConfig, TrackerConfig};
/// # use pseudonoise::Propagation;
/// # let config = RunConfig {
/// #     amplitude_rad: 15.0 * core::f64::consts::PI / 648_000.0,
/// #     frequency_hz: 0.25,
/// #     phase_rad: 0.3,
/// #     axis: Vector3::x(),
/// #     base_attitude: UnitQuaternion::identity(),
/// #     mode: Propagation::Interpolate,
/// #     gyro_start_s: 1.0,
/// #     gyro_interval_s: 1.5,
/// #     gyro_reference_s: 0.0,
/// #     gyro_bias_rad_s: Vector3::zeros(),
/// #     gyro_angle_noise_rad: 0.0,
/// #     gyro_angle_quantum_rad: 0.0,
/// #     star_start_s: 0.0,
/// #     star_interval_s: 2.0,
/// #     span_s: 600.0,
/// #     seed: 7,
/// #     trackers: vec![TrackerConfig { alignment: UnitQuaternion::identity(), half_fov_rad: 0.1, noise_arcsec: 1.0 }],
/// # };
/// // `config`: a 0.25 Hz vibration (period 4 s), gyro every 1.5 s from 1 s, stars every 2 s from 0 s,
/// // φ0 = 0.3 rad.
/// # use pseudonoise::io::{FormatError, read_config_csv, write_config_csv};
/// let mut file = Vec::new();
/// write_config_csv(&mut file, &config)?;
/// let text = String::from_utf8(file)?;
/// assert_eq!(read_config_csv(text.as_bytes())?, config);
/// // An edited derived row no longer matches the primary values.
/// let edited = text.replace("rate_cadence,0.375,", "rate_cadence,0.4,");
/// assert!(matches!(read_config_csv(edited.as_bytes()), Err(FormatError::Inconsistent { .. })));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_config_csv<R: BufRead>(input: R) -> Result<RunConfig, FormatError> {
    let mut lines = text::lines(input);
    match lines.next() {
        Some(Ok((_, h))) if h.trim() == CONFIG_HEADER => {}
        Some(Err(e)) => return Err(e),
        other => {
            let found = other.and_then(Result::ok).map(|(_, l)| l).unwrap_or_default();
            return Err(FormatError::Header { at: Position::Line(1), expected: CONFIG_HEADER, found });
        }
    }
    let mut rows: Vec<(String, String, Position)> = Vec::new();
    let mut last = 1;
    for line in lines {
        let (n, line) = line?;
        last = n;
        let at = Position::Line(n);
        let f = text::fields(&line, 3, at)?;
        if let Some((_, _, previous)) = rows.iter().find(|(k, _, _)| k == f[0]) {
            return Err(FormatError::Duplicate { at, previous: *previous });
        }
        rows.push((f[0].to_string(), f[1].to_string(), at));
    }
    let mut t = Table { used: vec![false; rows.len()], rows, end: Position::Line(last + 1) };
    let (m, at) = t.real("mode_extrapolate")?;
    let mode = if m == 0.0 {
        Propagation::Interpolate
    } else if m == 1.0 {
        Propagation::Extrapolate
    } else {
        return Err(FormatError::Unsupported { at, keyword: "mode_extrapolate".into(), value: num(m) });
    };
    let (ax, axis_at) = t.real("axis_x")?;
    let axis = text::unit_vector(Vector3::new(ax, t.value("axis_y")?, t.value("axis_z")?), "value", axis_at)?;
    let (w, base_at) = t.real("base_q_w")?;
    let base = Quaternion::new(w, t.value("base_q_x")?, t.value("base_q_y")?, t.value("base_q_z")?);
    let mut cfg = RunConfig {
        amplitude_rad: t.value("amplitude")?,
        frequency_hz: t.value("frequency")?,
        phase_rad: t.value("phase")?,
        axis: axis.into_inner(),
        base_attitude: text::unit_quaternion(base, "value", base_at)?,
        mode,
        gyro_start_s: t.value("gyro_start")?,
        gyro_interval_s: t.value("gyro_interval")?,
        gyro_reference_s: t.value("gyro_reference")?,
        gyro_bias_rad_s: Vector3::new(
            t.value("gyro_bias_x")?,
            t.value("gyro_bias_y")?,
            t.value("gyro_bias_z")?,
        ),
        gyro_angle_noise_rad: t.value("gyro_angle_noise")?,
        gyro_angle_quantum_rad: t.value("gyro_angle_quantum")?,
        star_start_s: t.value("star_start")?,
        star_interval_s: t.value("star_interval")?,
        span_s: t.value("span")?,
        seed: t.seed()?,
        trackers: Vec::new(),
    };
    let (n, n_text, n_at) = {
        let (text_value, at) = t.text("trackers")?;
        (text::unsigned(&text_value, "value", at)?, text_value, at)
    };
    let n =
        usize::try_from(n).map_err(|_| FormatError::BadNumber { at: n_at, field: "value", text: n_text })?;
    for j in 0..n {
        let name = |s: &str| format!("tracker_{j}_{s}");
        let (w, qat) = t.real(&name("alignment_q_w"))?;
        let q = Quaternion::new(
            w,
            t.value(&name("alignment_q_x"))?,
            t.value(&name("alignment_q_y"))?,
            t.value(&name("alignment_q_z"))?,
        );
        cfg.trackers.push(TrackerConfig {
            alignment: text::unit_quaternion(q, "value", qat)?,
            half_fov_rad: t.value(&name("half_fov"))?,
            noise_arcsec: t.value(&name("noise"))?,
        });
    }
    for (name, computed) in [
        ("rate_cadence", cfg.rate_cadence()),
        ("sensor_cadence", cfg.sensor_cadence()),
        ("rate_phase", cfg.rate_phase_rad()),
        ("sensor_phase", cfg.sensor_phase_rad()),
    ] {
        let (given, at) = t.real(name)?;
        if (given - computed).abs() > 1e-12 * computed.abs().max(1.0) {
            return Err(FormatError::Inconsistent { at, field: "value", given, computed });
        }
    }
    if let Some(i) = t.used.iter().position(|u| !u) {
        let (k, v, at) = &t.rows[i];
        return Err(FormatError::Unsupported { at: *at, keyword: k.clone(), value: v.clone() });
    }
    Ok(cfg)
}

/// The parsed rows of a configuration file and which of them were used.
struct Table {
    rows: Vec<(String, String, Position)>,
    used: Vec<bool>,
    end: Position,
}

impl Table {
    fn text(&mut self, name: &str) -> Result<(String, Position), FormatError> {
        let i = self
            .rows
            .iter()
            .position(|(k, _, _)| k == name)
            .ok_or_else(|| FormatError::MissingKeyword { at: self.end, keyword: name.to_string() })?;
        self.used[i] = true;
        Ok((self.rows[i].1.clone(), self.rows[i].2))
    }
    fn real(&mut self, name: &str) -> Result<(f64, Position), FormatError> {
        let (v, at) = self.text(name)?;
        Ok((text::real(&v, "value", at)?, at))
    }
    fn value(&mut self, name: &str) -> Result<f64, FormatError> {
        self.real(name).map(|(v, _)| v)
    }
    fn unsigned(&mut self, name: &str) -> Result<u64, FormatError> {
        let (v, at) = self.text(name)?;
        text::unsigned(&v, "value", at)
    }
    /// The seed: `seed_high · 2³² + seed_low` (each below 2³²), or the single `seed` row of the
    /// files written by 0.2.0 (then `seed_high` and `seed_low` must be absent: they are unknown
    /// parameters there).
    fn seed(&mut self) -> Result<u64, FormatError> {
        if self.rows.iter().any(|(k, _, _)| k == "seed") {
            return self.unsigned("seed");
        }
        let mut half = |name: &str| -> Result<u64, FormatError> {
            let (v, at) = self.text(name)?;
            let x = text::unsigned(&v, "value", at)?;
            if x > u64::from(u32::MAX) {
                return Err(FormatError::BadNumber { at, field: "value", text: v });
            }
            Ok(x)
        };
        Ok((half("seed_high")? << 32) | half("seed_low")?)
    }
}
