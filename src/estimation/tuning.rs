//! The estimators' settings: the measurement noise a filter assumes, the gyro process noise,
//! and the MEKF's tuning. Plain values, no allocation (they are shared by the batch run and the
//! streaming filter).

use crate::error::{self, Error};
use crate::real::Real;
use crate::three_axis::ARCSEC_PER_RAD;
use crate::three_axis::TrackerPrediction;
use nalgebra::Matrix6;

/// The star-tracker measurement noise an estimator assumes: a sensor part and, optionally, a
/// pseudonoise part, added in quadrature: `σ_total² = σ_sensor² + σ_pseudonoise²`.
///
/// The same σ applies to each of the two focal-plane angles of every observation, independently.
/// Feeding the analytic pseudonoise std here is the paper's conclusion on EKF tuning: when
/// pseudonoise dominates the apparent sensor noise, the filter should be told so.
///
/// # Example
/// ```
/// use pseudonoise::estimation::MeasurementNoise;
/// let noise = MeasurementNoise::new(3.0_f64)?.with_pseudonoise(4.0 / 206_264.806_247_096_36)?;
/// assert!((noise.sigma_arcsec() - 5.0).abs() < 1e-12);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::MeasurementNoiseRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct MeasurementNoise<T> {
    sensor_arcsec: T,
    pseudonoise_rad: T,
}

impl<T: Real> MeasurementNoise<T> {
    /// Sensor noise of `sensor_arcsec` arcseconds (1σ, per focal-plane angle), no pseudonoise.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::NonPositive`] unless `sensor_arcsec` is finite and > 0;
    /// [`Error::OutOfRange`] when it is so small (below `ARCSEC_PER_RAD / MAX`) that its value
    /// in radians underflows to 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Error;
    /// use pseudonoise::estimation::MeasurementNoise;
    /// let noise = MeasurementNoise::new(2.0_f64)?;
    /// assert_eq!((noise.sensor_arcsec(), noise.pseudonoise_rad()), (2.0, 0.0));
    /// assert!(matches!(MeasurementNoise::new(0.0_f64), Err(Error::NonPositive { parameter: "sensor_arcsec", .. })));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(sensor_arcsec: T) -> Result<Self, Error> {
        let sensor_arcsec = error::positive("sensor_arcsec", sensor_arcsec)?;
        // The σ in radians must not underflow to 0 (it divides the weights).
        let min = T::of(ARCSEC_PER_RAD) / T::max_finite();
        if sensor_arcsec < min {
            return Err(Error::OutOfRange {
                parameter: "sensor_arcsec",
                value: sensor_arcsec.as_f64(),
                min: min.as_f64(),
                max: f64::INFINITY,
            });
        }
        Ok(Self { sensor_arcsec, pseudonoise_rad: T::zero() })
    }

    /// Adds a pseudonoise std in radians (e.g. the analytic layer's prediction times the
    /// vibration amplitude).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::Negative`] unless `pseudonoise_rad` is finite and ≥ 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::MeasurementNoise;
    /// use pseudonoise::three_axis::ARCSEC_PER_RAD;
    /// // A 15″ vibration at a gyro cadence where the pseudonoise std is 0.2 A: 3″ of pseudonoise.
    /// let amplitude = 15.0 / ARCSEC_PER_RAD;
    /// let noise = MeasurementNoise::new(4.0_f64)?.with_pseudonoise(0.2 * amplitude)?;
    /// assert!((noise.sigma_arcsec() - 5.0).abs() < 1e-12); // √(4² + 3²)
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_pseudonoise(mut self, pseudonoise_rad: T) -> Result<Self, Error> {
        self.pseudonoise_rad = error::non_negative("pseudonoise_rad", pseudonoise_rad)?;
        Ok(self)
    }

    /// The sensor part, arcseconds.
    pub fn sensor_arcsec(&self) -> T {
        self.sensor_arcsec
    }

    /// The pseudonoise part, radians.
    pub fn pseudonoise_rad(&self) -> T {
        self.pseudonoise_rad
    }

    /// Total 1σ per focal-plane angle, radians.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::MeasurementNoise;
    /// use pseudonoise::three_axis::ARCSEC_PER_RAD;
    /// let noise = MeasurementNoise::new(3.0_f64)?.with_pseudonoise(4.0 / ARCSEC_PER_RAD)?;
    /// assert!((noise.sigma_rad() - 5.0 / ARCSEC_PER_RAD).abs() < 1e-18); // √(3² + 4²) arcsec
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn sigma_rad(&self) -> T {
        let s = self.sensor_arcsec / T::of(ARCSEC_PER_RAD);
        let p = self.pseudonoise_rad;
        // √(s² + p²) scaled by the larger part, so that tiny (or huge) σ do not square to 0 (∞).
        let m = s.max(p);
        if m == T::zero() {
            return m;
        }
        let (a, b) = (s / m, p / m);
        m * (a * a + b * b).sqrt()
    }

    /// Total 1σ per focal-plane angle, arcseconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::MeasurementNoise;
    /// let noise = MeasurementNoise::new(2.0_f64)?;
    /// assert!((noise.sigma_arcsec() - 2.0).abs() < 1e-12); // no pseudonoise: the sensor σ
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn sigma_arcsec(&self) -> T {
        self.sigma_rad() * T::of(ARCSEC_PER_RAD)
    }
}

impl<T: Real> Default for MeasurementNoise<T> {
    /// 1 arcsec of sensor noise, no pseudonoise: arcsec-level trackers, as in the paper's case.
    fn default() -> Self {
        Self { sensor_arcsec: T::one(), pseudonoise_rad: T::zero() }
    }
}

/// Gyro noise the filter's process model assumes.
///
/// - `angle_random_walk` `σ_v`, rad/√s: white rate noise, so the angle error grows as `σ_v √t`;
/// - `rate_random_walk` `σ_u`, rad/s^{3/2}: white noise driving the bias, so the bias wanders as
///   `σ_u √t`.
///
/// Over a step `Δt` the discrete process noise is (Farrenkopf's model)
/// `Q_θθ = (σ_v² Δt + σ_u² Δt³/3) I`, `Q_θb = (σ_u² Δt²/2) I`, `Q_bb = σ_u² Δt I`.
///
/// # Example
/// ```
/// use pseudonoise::estimation::ProcessNoise;
/// let q = ProcessNoise::new(1e-7_f64, 1e-10)?;
/// assert_eq!(q.angle_random_walk(), 1e-7);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::ProcessNoiseRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct ProcessNoise<T> {
    arw: T,
    rrw: T,
}

impl<T: Real> ProcessNoise<T> {
    /// Angle random walk (rad/√s) and rate random walk (rad/s^{3/2}); zero is allowed for either.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] unless both are finite and ≥ 0.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Error;
    /// use pseudonoise::estimation::ProcessNoise;
    /// let q = ProcessNoise::new(3e-7_f64, 0.0)?; // no bias drift
    /// assert_eq!((q.angle_random_walk(), q.rate_random_walk()), (3e-7, 0.0));
    /// let bad = ProcessNoise::new(-1e-7_f64, 0.0);
    /// assert!(matches!(bad, Err(Error::Negative { parameter: "angle_random_walk", .. })));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(angle_random_walk: T, rate_random_walk: T) -> Result<Self, Error> {
        Ok(Self {
            arw: error::non_negative("angle_random_walk", angle_random_walk)?,
            rrw: error::non_negative("rate_random_walk", rate_random_walk)?,
        })
    }

    /// Angle random walk, rad/√s.
    pub fn angle_random_walk(&self) -> T {
        self.arw
    }

    /// Rate random walk, rad/s^{3/2}.
    pub fn rate_random_walk(&self) -> T {
        self.rrw
    }

    /// The discrete process noise over `dt` seconds (see the type's docs).
    pub(crate) fn discrete(&self, dt: T) -> Matrix6<T> {
        let v2 = self.arw * self.arw;
        let u2 = self.rrw * self.rrw;
        let dt2 = dt * dt;
        let tt = v2 * dt + u2 * dt2 * dt / T::of(3.0);
        let tb = u2 * dt2 / T::of(2.0);
        let bb = u2 * dt;
        let mut q = Matrix6::zeros();
        for i in 0..3 {
            q[(i, i)] = tt;
            q[(i, i + 3)] = tb;
            q[(i + 3, i)] = tb;
            q[(i + 3, i + 3)] = bb;
        }
        q
    }
}

impl<T: Real> Default for ProcessNoise<T> {
    /// A navigation-grade gyro: ARW 3·10⁻⁷ rad/√s (≈ 0.001°/√h), rate random walk
    /// 3·10⁻¹⁰ rad/s^{3/2}.
    fn default() -> Self {
        Self { arw: T::of(3e-7), rrw: T::of(3e-10) }
    }
}

/// The multiplicative EKF's settings (validated at construction).
///
/// State: the attitude estimate `Â` (GCI → body, quaternion) and bias estimate `b̂` (rad/s), with
/// a 6-state error `x = (δθ, δb)`, `A = exp(δθ) Â`, `b = b̂ + δb`, and its covariance `P`.
/// Observations are processed in time order, all those sharing a time tag together:
/// 1. propagate `Â`, `P` with the bias-corrected gyro rotation (interpolated rates: the
///    observation is processed once the gyro sample after it is available);
/// 2. two sequential scalar updates per star (its focal-plane angles), Joseph form;
/// 3. reset: `Â ← exp(δθ̂) Â`, `b̂ ← b̂ + δb̂`, `x ← 0`.
///
/// With `update_iterations > 1` the update at each time is iterated (an iterated EKF: the
/// measurements are re-linearised about the updated estimate), which removes the linearisation
/// error of the first updates from a poor initial attitude.
///
/// # Example
/// ```
/// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise};
/// let ekf = Mekf::<f64>::new(MeasurementNoise::new(1.0)?, ProcessNoise::default())
///     .with_initial_sigmas(1e-3, 1e-6)?
///     .with_convergence_window(200.0)?;
/// assert_eq!(ekf.convergence_window(), 200.0);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::MekfRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Mekf<T> {
    pub(super) noise: MeasurementNoise<T>,
    pub(super) process: ProcessNoise<T>,
    pub(super) attitude_sigma: T,
    pub(super) bias_sigma: T,
    pub(super) window: T,
    pub(super) iterations: usize,
}

impl<T: Real> Default for Mekf<T> {
    fn default() -> Self {
        Self::new(MeasurementNoise::default(), ProcessNoise::default())
    }
}

impl<T: Real> Mekf<T> {
    /// A filter with initial sigmas 10⁻³ rad (attitude, per axis) and 10⁻⁶ rad/s (bias), a 200 s
    /// convergence window (the paper's), and one update pass per time (the standard EKF).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise};
    /// let ekf = Mekf::new(MeasurementNoise::new(2.0_f64)?, ProcessNoise::default());
    /// assert_eq!(ekf.convergence_window(), 200.0); // the paper's
    /// assert!((ekf.noise().sigma_arcsec() - 2.0).abs() < 1e-12);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn new(noise: MeasurementNoise<T>, process: ProcessNoise<T>) -> Self {
        Self {
            noise,
            process,
            attitude_sigma: T::of(1e-3),
            bias_sigma: T::of(1e-6),
            window: T::of(200.0),
            iterations: 1,
        }
    }

    /// Initial 1σ of the attitude (rad, per axis) and of the bias (rad/s, per axis).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::NonPositive`] unless both are finite and > 0.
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
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default()).with_initial_sigmas(1e-2, 1e-5)?;
    /// let out = ekf.run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// // After the first update the attitude variance has dropped below the prior 1e-4 rad²; the
    /// // bias variance is still the prior 1e-10 (rad/s)²: one time says nothing about a rate.
    /// let p = out.states[0].covariance;
    /// assert!(p[(0, 0)] < 1e-4);
    /// assert!((p[(3, 3)] - 1e-10).abs() < 1e-20);
    /// assert!(ekf.with_initial_sigmas(0.0, 1e-5).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_initial_sigmas(mut self, attitude_rad: T, bias_rad_per_s: T) -> Result<Self, Error> {
        self.attitude_sigma = error::positive("attitude_sigma", attitude_rad)?;
        self.bias_sigma = error::positive("bias_sigma", bias_rad_per_s)?;
        Ok(self)
    }

    /// Seconds after the first observation whose residuals the statistics omit.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::Negative`] unless finite and ≥ 0.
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
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
    /// let count = |window: f64| -> Result<u64, Box<dyn std::error::Error>> {
    ///     let out = ekf.with_convergence_window(window)?.run(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    ///     Ok(out.pre_update_statistics[0].focal_plane[0].count())
    /// };
    /// // Observations at 0, 2, 4, 6, 8 s, three stars each; those at or after first + window count.
    /// assert_eq!(count(0.0)?, 15);
    /// assert_eq!(count(5.0)?, 6);
    /// assert_eq!(count(200.0)?, 0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_convergence_window(mut self, seconds: T) -> Result<Self, Error> {
        self.window = error::non_negative("convergence_window", seconds)?;
        Ok(self)
    }

    /// Update passes per observation time (at least 1; 1 is the standard EKF).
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
    /// // Start 5 mrad off: one EKF pass leaves a linearisation error, iterating removes it.
    /// let start = UnitQuaternion::from_euler_angles(5e-3, -5e-3, 0.0);
    /// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
    /// let error = |passes: usize| -> Result<f64, EstimationError> {
    ///     Ok(ekf.with_update_iterations(passes).run(&problem, start, Vector3::zeros())?.states[0].attitude.angle())
    /// };
    /// assert!(error(3)? < error(1)?);
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn with_update_iterations(mut self, n: usize) -> Self {
        self.iterations = n.max(1);
        self
    }

    /// The convergence window, seconds.
    pub fn convergence_window(&self) -> T {
        self.window
    }

    /// The measurement noise.
    pub fn noise(&self) -> MeasurementNoise<T> {
        self.noise
    }

    /// The process noise.
    pub fn process_noise(&self) -> ProcessNoise<T> {
        self.process
    }

    /// Update passes per observation time.
    pub fn update_iterations(&self) -> usize {
        self.iterations
    }

    /// The initial 1σ of the attitude (rad, per axis) and of the bias (rad/s, per axis).
    pub fn initial_sigmas(&self) -> (T, T) {
        (self.attitude_sigma, self.bias_sigma)
    }

    /// The initial covariance of `(δθ, δb)` these settings start a filter from: diagonal, the
    /// squares of [`initial_sigmas`](Self::initial_sigmas).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::estimation::Mekf;
    /// let p = Mekf::<f64>::default().with_initial_sigmas(1e-4, 1e-7)?.initial_covariance();
    /// assert_eq!((p[(0, 0)], p[(5, 5)], p[(0, 3)]), (1e-4 * 1e-4, 1e-7 * 1e-7, 0.0));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn initial_covariance(&self) -> Matrix6<T> {
        let mut p = Matrix6::zeros();
        for i in 0..3 {
            p[(i, i)] = self.attitude_sigma * self.attitude_sigma;
            p[(i + 3, i + 3)] = self.bias_sigma * self.bias_sigma;
        }
        p
    }
}

/// Pseudonoise-aware measurement noise for one tracker, per focal-plane axis `[x, y]`:
/// `σ² = σ_sensor² + σ_pseudonoise²` with `σ_sensor` from `sensor` (its sensor part; a
/// pseudonoise part it carries is replaced) and `σ_pseudonoise` the predicted residual std that
/// pseudonoise alone causes on that axis ([`TrackerPrediction::pseudonoise_std_arcsec`]) — the
/// paper's conclusion that a filter on a vibrating spacecraft needs a different tuning, made one
/// call (`docs/estimation.md`, "Pseudonoise-aware tuning").
///
/// # Errors
/// [`Error::NonFinite`] naming `pseudonoise_rad` when the prediction is not finite.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::analytic::Window;
/// use pseudonoise::estimation::{MeasurementNoise, axis_noise};
/// use pseudonoise::three_axis::{SingleAxisOscillation, paper_trackers, predict_star_tracker};
/// use pseudonoise::{Propagation, Schedule, Sinusoid};
/// // The paper's vibration (15″ about body x) and trackers, a gyro at cadence 0.37.
/// let a = 15.0 / pseudonoise::three_axis::ARCSEC_PER_RAD;
/// let base = UnitQuaternion::identity();
/// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(a, 0.1, 0.0)?)?;
/// let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0)?, 0.14, 0.05)?;
/// let p = predict_star_tracker(&m, &Schedule::new(0.0, 3.7)?, Propagation::Interpolate, Window::Unbounded, &trackers[0])?;
/// let [x, y] = axis_noise(MeasurementNoise::new(1.0)?, &p)?;
/// // This tracker sees the roll about body x on its y angle (0.31 A ≈ 4.6″ of pseudonoise,
/// // the 1-D curve at c = 0.37), hardly on x: σ_y ≈ √(1 + 4.6²)″, σ_x ≈ 1″.
/// let pn = p.pseudonoise_std_arcsec();
/// assert!((y.sigma_arcsec() - (1.0 + pn.y * pn.y).sqrt()).abs() < 1e-9 && pn.y > 4.0);
/// assert!((x.sigma_arcsec() - 1.0).abs() < 1e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn axis_noise<T: Real>(
    sensor: MeasurementNoise<T>,
    prediction: &TrackerPrediction<T>,
) -> Result<[MeasurementNoise<T>; 2], Error> {
    let pn = prediction.pseudonoise_std_arcsec() / T::of(ARCSEC_PER_RAD);
    let base = MeasurementNoise::new(sensor.sensor_arcsec())?;
    Ok([base.with_pseudonoise(pn.x)?, base.with_pseudonoise(pn.y)?])
}
