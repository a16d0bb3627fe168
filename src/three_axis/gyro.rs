//! The 3-axis integrating gyro.

use super::data::GyroSample3;
use super::error::ThreeAxisError;
use super::motion::AttitudeMotion;
use crate::attitude::Motion;
use crate::error;
use crate::noise;
use crate::real::Real;
use crate::sample::GyroSample;
use crate::sensor::{Declared, RateSensor, Sampled, Schedule, Token, quantize};
use crate::time::Time;
use nalgebra::{UnitQuaternion, Vector3};

/// Noise stream of the 3-axis gyro (distinct from the 1-D sensors' streams); axis `i` uses
/// `GYRO3_STREAM + i`.
const GYRO3_STREAM: u64 = 0x6779_7233_0000_0000; // "gyr3"

/// A 3-axis integrating gyro: sample `k` reports the rotation accumulated from the reference
/// epoch `t_ref` to the sampling instant `t_k` of its [`Schedule`] (tag quantization included).
///
/// Exact by default: the rotation is `R_k = M(t_k) · M(t_ref)ᵀ` (body(t_ref) → body(t_k), see
/// [`GyroSample3`]), so the attitude at a sample is `R_k · M(t_ref)`. Optional errors, applied in
/// this order, body axes, radians:
/// 1. constant rate bias `b` (rad/s): `R ← exp(−b·(t_k − t_ref)) · R` — exactly the model
///    documented on [`GyroSample3`];
/// 2. white angle noise `σ` per axis: `R ← exp(−σ·n_k) · R`, `n_k` three independent standard
///    normals drawn from the seed (the gyro reports a body rotation too large by `σ·n_k`);
/// 3. angle quantization `q`: the accumulated body rotation vector `φ = −log R` is rounded
///    component-wise to multiples of `q` and `R ← exp(−φ)`.
///
/// (`exp(v)` is `UnitQuaternion::from_scaled_axis(v)`; a body turning by the rotation vector `φ`
/// has the passive increment `exp(−φ)`.)
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation};
/// use pseudonoise::{RateSensor, Schedule, Sinusoid, Time};
/// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::unit(0.0)?)?;
/// let g = Gyro3::ideal(Schedule::new(0.0, 0.25)?).with_reference(0.0)?;
/// let s = g.relative_sample(&m, 1); // a quarter period: the body has turned by +1 rad about x
/// assert!((s.rotation.scaled_axis() + Vector3::x()).norm() < 1e-15);
/// assert!(s.rotation.angle_to(&m.attitude(s.time)) < 1e-15);
/// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::Gyro3Repr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Gyro3<T: Real> {
    schedule: Schedule<T>,
    reference: Time<T>,
    bias: Vector3<T>,
    angle_noise: T,
    angle_quantum: Option<T>,
    seed: u64,
}

impl<T: Real> Gyro3<T> {
    /// An exact gyro on `schedule` whose rotations accumulate from the time of its sample 0,
    /// `schedule.start()` (change it with [`with_reference`](Self::with_reference)). Infallible,
    /// as [`Gyro::ideal`](crate::Gyro::ideal).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::three_axis::Gyro3;
    /// use pseudonoise::Schedule;
    /// let g = Gyro3::ideal(Schedule::new(1.5_f64, 0.1)?);
    /// assert!(g.is_ideal());
    /// assert_eq!(g.reference().value(), 1.5); // its first sample's time
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn ideal(schedule: Schedule<T>) -> Self {
        Self {
            reference: Time::new(schedule.start()),
            schedule,
            bias: Vector3::zeros(),
            angle_noise: T::zero(),
            angle_quantum: None,
            seed: 0,
        }
    }

    /// Moves the epoch the rotations accumulate from to `reference` (seconds).
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] naming `reference`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::three_axis::{Gyro3, ThreeAxisError};
    /// use pseudonoise::{Error, Schedule};
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.1)?).with_reference(5.0)?;
    /// assert_eq!(g.reference().value(), 5.0);
    /// let bad = Gyro3::ideal(Schedule::new(0.0, 0.1)?).with_reference(f64::NAN);
    /// assert!(matches!(bad, Err(ThreeAxisError::Model(Error::NonFinite { parameter: "reference", .. }))));
    /// # Ok::<(), ThreeAxisError>(())
    /// ```
    pub fn with_reference(mut self, reference: T) -> Result<Self, ThreeAxisError> {
        self.reference = Time::new(error::finite("reference", reference)?);
        Ok(self)
    }

    /// Adds a constant rate bias `bias` (rad/s, body axes).
    ///
    /// # Errors
    /// [`crate::Error::NonFinite`] naming `bias` when a component is not finite.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation};
    /// use pseudonoise::{RateSensor, Schedule, Sinusoid};
    /// // A spacecraft at rest (zero amplitude).
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(0.0, 1.0, 0.0)?)?;
    /// let b = Vector3::new(0.0, 0.0, 1e-5); // rad/s
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.5)?).with_reference(0.0)?.with_bias(b)?;
    /// let s = g.relative_sample(&m, 20); // t_k − t_ref = 10 s
    /// // The gyro reports a body rotation b·10 s about z that did not happen: R = exp(−b·10).
    /// assert!((s.rotation.scaled_axis() + b * 10.0).norm() < 1e-18);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn with_bias(mut self, bias: Vector3<T>) -> Result<Self, ThreeAxisError> {
        for &b in bias.iter() {
            error::finite("bias", b)?;
        }
        self.bias = bias;
        Ok(self)
    }

    /// Adds white angle noise of standard deviation `sigma` rad per body axis per sample, drawn
    /// from `seed`.
    ///
    /// # Errors
    /// [`crate::Error::Negative`] / [`crate::Error::NonFinite`] naming `sigma`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation};
    /// use pseudonoise::{RateSensor, Schedule, Sinusoid};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(0.0, 1.0, 0.0)?)?;
    /// let sigma = 1e-6; // rad per axis
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.5)?).with_reference(0.0)?.with_angle_noise(sigma, 42)?;
    /// assert_eq!(g.relative_sample(&m, 3), g.relative_sample(&m, 3)); // a pure function of (seed, k)
    /// // At rest the reported rotation is the noise alone: E[angle²] = 3σ² (three axes).
    /// let n = 2000;
    /// let mean_sq = (0..n).map(|k| g.relative_sample(&m, k).rotation.angle()).map(|a: f64| a * a).sum::<f64>() / n as f64;
    /// // The estimate's relative std is √(2/3)/√n ≈ 1.8 %: 10 % is over 5σ.
    /// assert!((mean_sq / (3.0 * sigma * sigma) - 1.0).abs() < 0.1, "{mean_sq}");
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn with_angle_noise(mut self, sigma: T, seed: u64) -> Result<Self, ThreeAxisError> {
        self.angle_noise = error::non_negative("sigma", sigma)?;
        self.seed = seed;
        Ok(self)
    }

    /// Rounds the accumulated rotation vector to multiples of `quantum` rad per body axis.
    ///
    /// # Errors
    /// [`crate::Error::NonPositive`] / [`crate::Error::NonFinite`] naming `quantum`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation};
    /// use pseudonoise::{RateSensor, Schedule, Sinusoid};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(1e-3, 0.3, 0.0)?)?;
    /// let q = 1e-5; // rad
    /// let exact = Gyro3::ideal(Schedule::new(0.0, 0.1)?).with_reference(0.0)?;
    /// let g = exact.with_angle_quantum(q)?;
    /// let phi = -g.relative_sample(&m, 4).rotation.scaled_axis(); // accumulated body rotation vector
    /// let steps = phi / q;
    /// assert!(steps.iter().all(|s: &f64| (s - s.round()).abs() < 1e-6));
    /// // Rounding each axis moves the rotation by at most (√3/2)·q.
    /// assert!(g.relative_sample(&m, 4).rotation.angle_to(&exact.relative_sample(&m, 4).rotation) <= 0.87 * q);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn with_angle_quantum(mut self, quantum: T) -> Result<Self, ThreeAxisError> {
        self.angle_quantum = Some(error::positive("quantum", quantum)?);
        Ok(self)
    }

    /// The sampling schedule (also available through [`Sampled::schedule`]).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::three_axis::Gyro3;
    /// use pseudonoise::Schedule;
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.125)?).with_reference(0.0)?;
    /// assert_eq!(g.schedule().interval(), 0.125);
    /// assert_eq!(g.schedule().time(8).value(), 1.0);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// The reference epoch `t_ref` the rotations accumulate from.
    #[inline]
    pub fn reference(&self) -> Time<T> {
        self.reference
    }
    /// The true attitude at the reference epoch, `M(t_ref)`: the exact initial attitude a
    /// gyro-propagated estimate starts from.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation};
    /// use pseudonoise::{Schedule, Sinusoid};
    /// let base = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    /// // θ(2 s) = 1e-4·sin(2π·0.5·2) = 0: at the reference epoch the body is at its base attitude.
    /// let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(1e-4, 0.5, 0.0)?)?;
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.1)?).with_reference(2.0)?;
    /// assert!(g.reference_attitude(&m).angle_to(&base) < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn reference_attitude<M: AttitudeMotion<T> + ?Sized>(&self, motion: &M) -> UnitQuaternion<T> {
        motion.attitude(self.reference)
    }
    /// Sample `k` as gyro telemetry reports it, the input of the estimators: the accumulated
    /// rotation `R_k` = body(t_ref) → body(t_k), i.e. `M(t_k) · M(t_ref)⁻¹` for an ideal gyro,
    /// with this gyro's bias, noise and quantum applied to it.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation};
    /// use pseudonoise::{Schedule, Sinusoid};
    /// let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), Sinusoid::new(0.1, 0.25, 0.0)?)?;
    /// let g = Gyro3::ideal(Schedule::new(0.0, 1.0)?).with_reference(0.0)?;
    /// // One second is a quarter period: the body has turned by +0.1 rad about x since t = 0.
    /// let s = g.relative_sample(&m, 1);
    /// assert!((s.rotation.scaled_axis() + Vector3::x() * 0.1).norm() < 1e-15);
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    #[inline]
    pub fn relative_sample<M: AttitudeMotion<T> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample3<T> {
        self.sample_with_reference(truth, k, &self.reference_attitude(truth))
    }

    /// [`relative_sample`](Self::relative_sample) with `M(t_ref)` precomputed (one truth
    /// evaluation per sample instead of two); `reference_attitude` must be
    /// `self.reference_attitude(truth)`.
    #[inline]
    pub(crate) fn sample_with_reference<M: AttitudeMotion<T> + ?Sized>(
        &self,
        truth: &M,
        k: i64,
        reference_attitude: &UnitQuaternion<T>,
    ) -> GyroSample3<T> {
        let exact = truth.attitude(self.schedule.time(k)) * reference_attitude.inverse();
        let rotation = if self.is_ideal() { exact } else { self.corrupt(exact, k) };
        GyroSample3 { index: k, time: self.schedule.tag(k), rotation }
    }

    /// Rate bias in rad/s, body axes.
    pub fn bias(&self) -> Vector3<T> {
        self.bias
    }
    /// White angle noise (1σ per axis) in rad.
    pub fn angle_noise(&self) -> T {
        self.angle_noise
    }
    /// Angle quantum in rad, if any.
    pub fn angle_quantum(&self) -> Option<T> {
        self.angle_quantum
    }
    /// `true` when the gyro adds no error of its own (tags may still be quantized).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use pseudonoise::three_axis::Gyro3;
    /// use pseudonoise::Schedule;
    /// let g = Gyro3::ideal(Schedule::new(0.0, 0.1)?.with_tag_resolution(0.01)?).with_reference(0.0)?;
    /// assert!(g.is_ideal()); // quantized tags are a clock property, not a gyro error
    /// assert!(!g.with_bias(Vector3::new(0.0, 0.0, 1e-6))?.is_ideal());
    /// assert!(!g.with_angle_noise(1e-6, 1)?.is_ideal());
    /// # Ok::<(), pseudonoise::three_axis::ThreeAxisError>(())
    /// ```
    pub fn is_ideal(&self) -> bool {
        self.bias == Vector3::zeros() && self.angle_noise == T::zero() && self.angle_quantum.is_none()
    }

    /// Applies the bias, noise and quantization to the exact accumulated rotation of sample `k`.
    fn corrupt(&self, exact: UnitQuaternion<T>, k: i64) -> UnitQuaternion<T> {
        let mut r = exact;
        if self.bias != Vector3::zeros() {
            let dt = self.schedule.time(k).since(self.reference);
            r = UnitQuaternion::from_scaled_axis(-self.bias * dt) * r;
        }
        if self.angle_noise != T::zero() {
            let n =
                Vector3::from_fn(|i, _| noise::standard_normal::<T>(self.seed, GYRO3_STREAM + i as u64, k));
            r = UnitQuaternion::from_scaled_axis(-n * self.angle_noise) * r;
        }
        if let Some(q) = self.angle_quantum {
            // A quantum below a component's own resolution (x/q overflows) leaves it unchanged.
            let phi = (-r.scaled_axis()).map(|x| quantize(x, q));
            r = UnitQuaternion::from_scaled_axis(-phi);
        }
        r
    }
}

impl<T: Real> Sampled<T> for Gyro3<T> {
    #[inline]
    fn schedule(&self) -> &Schedule<T> {
        &self.schedule
    }
    /// Declared per body axis: the angle noise and quantum, and no delay or bias; a gyro with a
    /// rate bias declares nothing (its drift is a vector, not one per-axis value).
    fn declared(&self) -> Option<Declared<T>> {
        (self.bias == Vector3::zeros()).then(|| Declared {
            delay: T::zero(),
            bias: T::zero(),
            rate_bias: T::zero(),
            noise: self.angle_noise,
            quantum: self.angle_quantum,
        })
    }
    #[inline]
    fn samples_truth_exactly(&self, _: Token) -> bool {
        self.is_ideal()
    }
}

/// As a [`RateSensor`] the gyro reports the attitude its rotations reach from the true attitude
/// at the reference epoch: `R_k · M(t_ref)`, with `R_k` the [`relative_sample`](Gyro3::relative_sample)
/// rotation (exactly `M(t_k)` for an ideal gyro).
impl<T: Real> RateSensor<T, UnitQuaternion<T>> for Gyro3<T> {
    #[inline]
    fn sample<M: Motion<T, UnitQuaternion<T>> + ?Sized>(
        &self,
        truth: &M,
        k: i64,
    ) -> GyroSample<T, UnitQuaternion<T>> {
        let time = self.schedule.tag(k);
        let at = truth.attitude_at(self.schedule.time(k));
        if self.is_ideal() {
            return GyroSample { index: k, time, angle: at };
        }
        if self.angle_quantum.is_none() {
            // Bias and noise multiply on the left, so they apply to `M(t_k)` as to `R_k`: one
            // truth evaluation per sample. Only a quantum needs the relative rotation itself.
            return GyroSample { index: k, time, angle: self.corrupt(at, k) };
        }
        let reference = truth.attitude_at(self.reference);
        let relative = self.corrupt(at * reference.inverse(), k);
        GyroSample { index: k, time, angle: relative * reference }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sinusoid;
    use crate::three_axis::SingleAxisOscillation;

    fn motion() -> SingleAxisOscillation<f64, Sinusoid<f64>> {
        let base = UnitQuaternion::from_euler_angles(0.1, 0.7, -0.4);
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        SingleAxisOscillation::new(base, axis, Sinusoid::new(0.01, 0.3, 0.2).unwrap()).unwrap()
    }

    #[test]
    fn ideal_reports_exact_rotation_since_reference() {
        let m = motion();
        let g = Gyro3::ideal(Schedule::new(0.1, 0.7).unwrap()).with_reference(2.0).unwrap();
        let m_ref = g.reference_attitude(&m);
        for k in [-3, 0, 5, 40] {
            let s = g.relative_sample(&m, k);
            assert!((s.rotation * m_ref).angle_to(&m.attitude(s.time)) < 1e-15);
        }
    }

    #[test]
    fn sample_with_reference_is_sample() {
        // The cached-reference path must reproduce the trait's sample exactly (same operations on
        // the same values), ideal or with every error source.
        let m = motion();
        let ideal = Gyro3::ideal(Schedule::new(0.1, 0.7).unwrap()).with_reference(2.0).unwrap();
        let noisy = ideal
            .with_bias(Vector3::new(1e-5, -2e-5, 3e-6))
            .unwrap()
            .with_angle_noise(1e-6, 5)
            .unwrap()
            .with_angle_quantum(1e-7)
            .unwrap();
        for g in [ideal, noisy] {
            let m_ref = g.reference_attitude(&m);
            for k in [-3, 0, 1, 5, 40, 1000] {
                assert_eq!(g.sample_with_reference(&m, k, &m_ref), g.relative_sample(&m, k));
            }
        }
    }

    #[test]
    fn bias_follows_the_data_model() {
        let m = motion();
        let b = Vector3::new(1e-5, -2e-5, 3e-6);
        let ideal = Gyro3::ideal(Schedule::new(0.0, 0.5).unwrap()).with_reference(1.0).unwrap();
        let g = ideal.with_bias(b).unwrap();
        let k = 9; // t_k = 4.5 s, t_k − t_ref = 3.5 s
        let s = g.relative_sample(&m, k);
        // The estimator-side inverse documented in data.rs recovers the exact rotation.
        let undone = UnitQuaternion::from_scaled_axis(b * 3.5) * s.rotation;
        assert!(undone.angle_to(&ideal.relative_sample(&m, k).rotation) < 1e-15);
        assert!(matches!(
            ideal.with_bias(Vector3::new(0.0, f64::NAN, 0.0)),
            Err(ThreeAxisError::Model(crate::Error::NonFinite { parameter: "bias", .. }))
        ));
    }

    #[test]
    fn noise_and_quantum() {
        let m = motion();
        let ideal = Gyro3::ideal(Schedule::new(0.0, 0.5).unwrap()).with_reference(0.0).unwrap();
        let g = ideal.with_angle_noise(1e-6, 11).unwrap();
        assert_eq!(g.relative_sample(&m, 3), g.relative_sample(&m, 3));
        let e = g.relative_sample(&m, 3).rotation.angle_to(&ideal.relative_sample(&m, 3).rotation);
        assert!(e > 0.0 && e < 1e-5, "{e}");
        let q = 1e-4;
        let g = ideal.with_angle_quantum(q).unwrap();
        let phi = -g.relative_sample(&m, 3).rotation.scaled_axis();
        for x in phi.iter() {
            assert!(((x / q) - (x / q).round()).abs() < 1e-6, "{x}");
        }
        assert!(matches!(
            ideal.with_angle_noise(-1.0, 0),
            Err(ThreeAxisError::Model(crate::Error::Negative { parameter: "sigma", .. }))
        ));
        assert!(matches!(
            ideal.with_angle_quantum(0.0),
            Err(ThreeAxisError::Model(crate::Error::NonPositive { parameter: "quantum", .. }))
        ));
    }
}
