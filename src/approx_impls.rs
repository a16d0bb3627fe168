//! [`approx`] comparisons for the public value types.
//!
//! Each type implements [`AbsDiffEq`], [`RelativeEq`] and [`UlpsEq`] with `Epsilon = T`: two
//! values are close when every integer or enum field (indices, counts, tracker and star numbers,
//! methods, verdicts) is equal and every numeric field is close under the chosen test, with the
//! same tolerance for all of them. Vectors, matrices and quaternions use nalgebra's own
//! comparisons (a quaternion and its negative are the same rotation and compare equal). Fields a
//! type derives from others (a tone's reduced phase, a summary's running compensation terms) are
//! compared through the public quantities they determine. Defaults are those of `T`: epsilon
//! `T::default_epsilon()`, relative `T::default_max_relative()`, `max_ulps` 4.

use crate::analytic::{Moments, Prediction, Resonance};
use crate::real::Real;
use crate::residual::Residual;
use crate::sensor::{GyroSample, Measurement};
use crate::stats::{Statistics, Summary};
use crate::three_axis::{GyroSample3, ResidualSummary, StarObservation, StarResidual};
use crate::time::Time;
use crate::vibration::Sinusoid;
use approx::{AbsDiffEq, RelativeEq, UlpsEq};

/// Which `approx` test to apply, with its tolerances.
#[derive(Clone, Copy)]
enum Tol<T> {
    Abs(T),
    Rel(T, T),
    Ulps(T, u32),
}

/// Closeness under one [`Tol`]: the single definition each type's three `approx` impls share.
trait Close<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool;
}

/// A scalar, or any nalgebra value whose `approx` impls have `Epsilon = T`.
macro_rules! close_via_approx {
    ($($ty:ty),*) => {$(
        impl<T: Real> Close<T> for $ty {
            #[inline]
            fn close(&self, other: &Self, tol: Tol<T>) -> bool {
                match tol {
                    Tol::Abs(e) => self.abs_diff_eq(other, e),
                    Tol::Rel(e, r) => self.relative_eq(other, e, r),
                    Tol::Ulps(e, u) => self.ulps_eq(other, e, u),
                }
            }
        }
    )*};
}

close_via_approx!(
    nalgebra::Vector2<T>,
    nalgebra::Vector3<T>,
    nalgebra::Unit<nalgebra::Vector3<T>>,
    nalgebra::UnitQuaternion<T>,
    nalgebra::Matrix6<T>
);

/// A scalar under one [`Tol`].
#[inline]
fn s<T: Real>(a: T, b: T, tol: Tol<T>) -> bool {
    match tol {
        Tol::Abs(e) => a.abs_diff_eq(&b, e),
        Tol::Rel(e, r) => a.relative_eq(&b, e, r),
        Tol::Ulps(e, u) => a.ulps_eq(&b, e, u),
    }
}

/// An optional scalar: absent in both, or present in both and close.
#[inline]
fn so<T: Real>(a: Option<T>, b: Option<T>, tol: Tol<T>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => s(a, b, tol),
        (None, None) => true,
        _ => false,
    }
}

impl<T: Real, C: Close<T>> Close<T> for Option<C> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        match (self, other) {
            (Some(a), Some(b)) => a.close(b, tol),
            (None, None) => true,
            _ => false,
        }
    }
}

#[cfg(feature = "alloc")]
impl<T: Real, C: Close<T>> Close<T> for alloc::vec::Vec<C> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.len() == other.len() && self.iter().zip(other).all(|(a, b)| a.close(b, tol))
    }
}

impl<T: Real> Close<T> for Time<T> {
    /// Absolute and relative tests use the compensated difference [`Time::since`], so a
    /// difference held only in the low parts counts; the ulps test compares both parts.
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        let d = self.since(*other).abs();
        match tol {
            Tol::Abs(e) => d <= e,
            Tol::Rel(e, r) => {
                let scale = self.value().abs().max(other.value().abs());
                d <= e || d <= scale * r
            }
            Tol::Ulps(e, u) => self.hi().ulps_eq(&other.hi(), e, u) && self.lo().ulps_eq(&other.lo(), e, u),
        }
    }
}

/// Implements the three `approx` traits for `$ty` from its [`Close`] impl.
macro_rules! approx_from_close {
    ($(#[$doc:meta])* impl[$($g:tt)*] $ty:ty) => {
        $(#[$doc])*
        impl<$($g)*> AbsDiffEq for $ty {
            type Epsilon = T;
            #[inline]
            fn default_epsilon() -> T {
                T::default_epsilon()
            }
            #[inline]
            fn abs_diff_eq(&self, other: &Self, epsilon: T) -> bool {
                self.close(other, Tol::Abs(epsilon))
            }
        }

        /// Relative comparison of the same fields as the [`AbsDiffEq`] impl.
        impl<$($g)*> RelativeEq for $ty {
            #[inline]
            fn default_max_relative() -> T {
                T::default_max_relative()
            }
            #[inline]
            fn relative_eq(&self, other: &Self, epsilon: T, max_relative: T) -> bool {
                self.close(other, Tol::Rel(epsilon, max_relative))
            }
        }

        /// Ulps comparison of the same fields as the [`AbsDiffEq`] impl.
        impl<$($g)*> UlpsEq for $ty {
            #[inline]
            fn default_max_ulps() -> u32 {
                4
            }
            #[inline]
            fn ulps_eq(&self, other: &Self, epsilon: T, max_ulps: u32) -> bool {
                self.close(other, Tol::Ulps(epsilon, max_ulps))
            }
        }
    };
}

approx_from_close!(
    /// Compares times through their compensated difference (absolute, relative) or both parts
    /// (ulps).
    ///
    /// ```
    /// use approx::{assert_abs_diff_eq, assert_abs_diff_ne};
    /// use pseudonoise::Time;
    /// let t = Time::on_grid(0.0_f64, 0.1, 1_000_000_000);
    /// assert_abs_diff_eq!(t, t.offset(1e-12), epsilon = 1e-11);
    /// assert_abs_diff_ne!(t, t.offset(1e-9), epsilon = 1e-11);
    /// ```
    impl[T: Real] Time<T>
);

impl<T: Real> Close<T> for Sinusoid<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        s(self.amplitude(), other.amplitude(), tol)
            && s(self.frequency(), other.frequency(), tol)
            && s(self.phase(), other.phase(), tol)
    }
}

approx_from_close!(
    /// Compares amplitude, frequency and phase (the phase as given, not reduced modulo 2π).
    ///
    /// ```
    /// use approx::{assert_relative_eq, assert_relative_ne};
    /// use pseudonoise::Sinusoid;
    /// let a = Sinusoid::new(1.0_f64, 2.0, 0.5)?;
    /// assert_relative_eq!(a, Sinusoid::new(1.0, 2.0 + 1e-15, 0.5)?, max_relative = 1e-12);
    /// assert_relative_ne!(a, Sinusoid::new(1.0, 2.0, 0.5 + 1e-9)?);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    impl[T: Real] Sinusoid<T>
);

impl<T: Real> Close<T> for Statistics<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.count == other.count
            && s(self.mean, other.mean, tol)
            && s(self.std, other.std, tol)
            && s(self.rms, other.rms, tol)
            && s(self.min, other.min, tol)
            && s(self.max, other.max, tol)
    }
}

approx_from_close!(
    /// Equal counts; mean, std, RMS, minimum and maximum close.
    ///
    /// ```
    /// use approx::assert_abs_diff_eq;
    /// use pseudonoise::Summary;
    /// let a: Summary<f64> = [1.0, 2.0, 4.0].into_iter().collect();
    /// let b: Summary<f64> = [1.0, 2.0, 4.0 + 1e-13].into_iter().collect();
    /// assert_abs_diff_eq!(a.statistics().unwrap(), b.statistics().unwrap(), epsilon = 1e-12);
    /// ```
    impl[T: Real] Statistics<T>
);

impl<T: Real> Close<T> for Summary<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.count() == other.count()
            && so(self.mean(), other.mean(), tol)
            && so(self.std(), other.std(), tol)
            && so(self.rms(), other.rms(), tol)
            && so(self.min(), other.min(), tol)
            && so(self.max(), other.max(), tol)
    }
}

approx_from_close!(
    /// Equal counts; mean, std, RMS, minimum and maximum close (each absent in both, or present
    /// in both and close).
    ///
    /// ```
    /// use approx::{assert_ulps_eq, assert_ulps_ne};
    /// use pseudonoise::Summary;
    /// let a: Summary<f64> = [0.1, 0.2, 0.3].into_iter().collect();
    /// let b: Summary<f64> = [0.3, 0.2, 0.1].into_iter().collect();
    /// assert_ulps_eq!(a, b, max_ulps = 8);
    /// assert_ulps_ne!(a, Summary::new());
    /// ```
    impl[T: Real] Summary<T>
);

impl<T: Real> Close<T> for Moments<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        s(self.mean, other.mean, tol) && s(self.std, other.std, tol)
    }
}

approx_from_close!(
    /// Mean and standard deviation close.
    ///
    /// ```
    /// use approx::assert_abs_diff_eq;
    /// use pseudonoise::analytic::Moments;
    /// let m = Moments { mean: 0.0_f64, std: 0.5 };
    /// assert_abs_diff_eq!(m, Moments { mean: 1e-17, std: 0.5 });
    /// ```
    impl[T: Real] Moments<T>
);

impl<T: Real> Close<T> for Resonance<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.nearest() == other.nearest()
            && self.verdict() == other.verdict()
            && s(self.detuning(), other.detuning(), tol)
            && s(self.interval(), other.interval(), tol)
    }
}

approx_from_close!(
    /// Equal nearest ratio and verdict; detuning and interval close.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use pseudonoise::analytic::{classify, Window};
    /// let a = classify(0.5_f64 + 1e-9, 0.5, Window::Duration(100.0))?;
    /// let b = classify(0.5_f64 + 1e-9 * (1.0 + 1e-14), 0.5, Window::Duration(100.0))?;
    /// assert_relative_eq!(a, b, max_relative = 1e-12);
    /// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
    /// ```
    impl[T: Real] Resonance<T>
);

impl<T: Real> Close<T> for Prediction<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.method == other.method
            && s(self.mean, other.mean, tol)
            && s(self.std, other.std, tol)
            && self.rate_resonance.close(&other.rate_resonance, tol)
            && self.sensor_resonance.close(&other.sensor_resonance, tol)
    }
}

approx_from_close!(
    /// Equal method; mean, std and both resonance classifications close.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use pseudonoise::analytic::{predict, Window};
    /// use pseudonoise::{Propagation, Schedule, Sinusoid};
    /// let vib = Sinusoid::new(1.0_f64, 1.0, 0.0)?;
    /// let a = predict(&vib, &Schedule::new(0.0, 0.37)?, None, Propagation::Interpolate, Window::Unbounded)?;
    /// let b = predict(&vib, &Schedule::new(0.0, 0.37)?, None, Propagation::Interpolate, Window::Unbounded)?;
    /// assert_relative_eq!(a, b);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    impl[T: Real] Prediction<T>
);

impl<T: Real> Close<T> for GyroSample<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.index == other.index && self.time.close(&other.time, tol) && s(self.angle, other.angle, tol)
    }
}

approx_from_close!(
    /// Equal index; time tag and angle close.
    ///
    /// ```
    /// use approx::{assert_abs_diff_eq, assert_abs_diff_ne};
    /// use pseudonoise::{GyroSample, Time};
    /// let a = GyroSample { index: 3, time: Time::new(1.5_f64), angle: 0.25 };
    /// assert_abs_diff_eq!(a, GyroSample { angle: 0.25 + 1e-17, ..a });
    /// assert_abs_diff_ne!(a, GyroSample { index: 4, ..a });
    /// ```
    impl[T: Real] GyroSample<T>
);

impl<T: Real> Close<T> for Measurement<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.index == other.index && self.time.close(&other.time, tol) && s(self.value, other.value, tol)
    }
}

approx_from_close!(
    /// Equal index; time tag and value close.
    ///
    /// ```
    /// use approx::assert_abs_diff_ne;
    /// use pseudonoise::{Measurement, Time};
    /// let a = Measurement { index: 0, time: Time::new(0.0_f64), value: 1.0 };
    /// assert_abs_diff_ne!(a, Measurement { value: 1.1, ..a }, epsilon = 0.01);
    /// ```
    impl[T: Real] Measurement<T>
);

impl<T: Real> Close<T> for Residual<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.index == other.index
            && self.time.close(&other.time, tol)
            && s(self.measured, other.measured, tol)
            && s(self.expected, other.expected, tol)
            && s(self.pseudonoise, other.pseudonoise, tol)
    }
}

approx_from_close!(
    /// Equal index; time tag, measured, expected and pseudonoise values close.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use pseudonoise::{Residual, Time};
    /// let r = Residual { index: 2, time: Time::new(0.4_f64), measured: 0.3, expected: 0.1, pseudonoise: 0.2 };
    /// assert_relative_eq!(r, Residual { pseudonoise: 0.3 - 0.1, ..r }, max_relative = 1e-15);
    /// ```
    impl[T: Real] Residual<T>
);

impl<T: Real> Close<T> for GyroSample3<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.index == other.index
            && self.time.close(&other.time, tol)
            && self.rotation.close(&other.rotation, tol)
    }
}

approx_from_close!(
    /// Equal index; time tag and rotation close (nalgebra's quaternion comparison, `q ≡ −q`).
    ///
    /// ```
    /// use approx::{assert_abs_diff_eq, assert_abs_diff_ne};
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::Time;
    /// use pseudonoise::three_axis::GyroSample3;
    /// let a = GyroSample3 { index: 1, time: Time::new(0.5_f64), rotation: UnitQuaternion::identity() };
    /// let turned = UnitQuaternion::from_scaled_axis(Vector3::new(1e-6, 0.0, 0.0));
    /// assert_abs_diff_eq!(a, GyroSample3 { rotation: turned, ..a }, epsilon = 1e-6);
    /// assert_abs_diff_ne!(a, GyroSample3 { rotation: turned, ..a }, epsilon = 1e-8);
    /// ```
    impl[T: Real] GyroSample3<T>
);

impl<T: Real> Close<T> for StarObservation<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.tracker == other.tracker
            && self.star == other.star
            && self.time.close(&other.time, tol)
            && self.measured.close(&other.measured, tol)
            && self.reference.close(&other.reference, tol)
    }
}

approx_from_close!(
    /// Equal tracker and star; time tag, measured and reference directions close.
    ///
    /// ```
    /// use approx::assert_abs_diff_ne;
    /// use nalgebra::{Unit, Vector3};
    /// use pseudonoise::Time;
    /// use pseudonoise::three_axis::StarObservation;
    /// let z = Vector3::z_axis();
    /// let a = StarObservation { time: Time::new(0.0_f64), tracker: 0, star: 0, measured: z, reference: z };
    /// let tilted = Unit::new_normalize(Vector3::new(1e-5, 0.0, 1.0));
    /// assert_abs_diff_ne!(a, StarObservation { measured: tilted, ..a }, epsilon = 1e-7);
    /// ```
    impl[T: Real] StarObservation<T>
);

impl<T: Real> Close<T> for StarResidual<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.exposure == other.exposure
            && self.observation.close(&other.observation, tol)
            && self.predicted.close(&other.predicted, tol)
            && self.residual_arcsec.close(&other.residual_arcsec, tol)
            && self.attitude_error_arcsec.close(&other.attitude_error_arcsec, tol)
    }
}

approx_from_close!(
    /// Equal exposure indices; observation, predicted direction, focal-plane residuals and
    /// attitude error (both absent, or both present and close) close (residual tolerances are
    /// in arcseconds).
    ///
    /// ```
    /// use approx::{assert_abs_diff_eq, assert_abs_diff_ne};
    /// use nalgebra::{Vector2, Vector3};
    /// use pseudonoise::Time;
    /// use pseudonoise::three_axis::{StarObservation, StarResidual};
    /// let d = Vector3::z_axis();
    /// let observation = StarObservation { time: Time::new(2.0_f64), tracker: 1, star: 4, measured: d, reference: d };
    /// let r = StarResidual { observation, exposure: None, predicted: d, residual_arcsec: Vector2::new(0.5, -0.2), attitude_error_arcsec: None };
    /// assert_abs_diff_eq!(r, StarResidual { residual_arcsec: Vector2::new(0.5001, -0.2), ..r }, epsilon = 1e-3);
    /// assert_abs_diff_ne!(r, StarResidual { exposure: Some(1), ..r }, epsilon = 1e-3);
    /// ```
    impl[T: Real] StarResidual<T>
);

impl<T: Real> Close<T> for ResidualSummary<T> {
    fn close(&self, other: &Self, tol: Tol<T>) -> bool {
        self.focal_plane.iter().zip(&other.focal_plane).all(|(a, b)| a.close(b, tol))
            && self.attitude_error.iter().zip(&other.attitude_error).all(|(a, b)| a.close(b, tol))
    }
}

approx_from_close!(
    /// Every axis's summary close.
    ///
    /// ```
    /// use approx::assert_abs_diff_ne;
    /// use pseudonoise::Summary;
    /// use pseudonoise::three_axis::ResidualSummary;
    /// let x: Summary<f64> = [1.0, 2.0].into_iter().collect();
    /// let y: Summary<f64> = [1.0, 3.0].into_iter().collect();
    /// let a = ResidualSummary { focal_plane: [x, x], attitude_error: [Summary::new(); 3] };
    /// assert_abs_diff_ne!(a, ResidualSummary { focal_plane: [x, y], ..a });
    /// ```
    impl[T: Real] ResidualSummary<T>
);

#[cfg(feature = "alloc")]
mod estimation {
    use super::{Close, Tol, s};
    use crate::estimation::{BlsSolution, MekfState};
    use crate::real::Real;
    use approx::{AbsDiffEq, RelativeEq, UlpsEq};

    impl<T: Real> Close<T> for BlsSolution<T> {
        fn close(&self, other: &Self, tol: Tol<T>) -> bool {
            self.iterations == other.iterations
                && self.parameters == other.parameters
                && self.epoch.close(&other.epoch, tol)
                && self.attitude.close(&other.attitude, tol)
                && self.bias.close(&other.bias, tol)
                && self.covariance.close(&other.covariance, tol)
                && s(self.condition, other.condition, tol)
                && self.residuals.close(&other.residuals, tol)
                && self.statistics.close(&other.statistics, tol)
        }
    }

    approx_from_close!(
        /// Equal iteration and parameter counts; epoch, attitude, bias, covariance, condition
        /// number, every residual and every statistic close (one tolerance for all, so choose it
        /// for the least precise field compared).
        ///
        /// ```
        /// use approx::assert_relative_eq;
        /// use nalgebra::{Unit, UnitQuaternion, Vector3};
        /// use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
        /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
        /// use pseudonoise::{Propagation, Time};
        /// let gyro: Vec<_> = (0..4)
        ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
        ///     .collect();
        /// let stars = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(0.05, 0.0, 1.0)), Unit::new_normalize(Vector3::new(0.0, 0.05, 1.0))];
        /// let obs: Vec<_> = stars.iter().enumerate()
        ///     .map(|(i, &s)| StarObservation { time: Time::new(1.5), tracker: 0, star: i, measured: s, reference: s })
        ///     .collect();
        /// let p = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
        /// let bls = Bls::new(MeasurementNoise::new(1.0)?);
        /// let a = bls.solve(&p, UnitQuaternion::identity(), Vector3::zeros())?;
        /// let b = bls.solve(&p, UnitQuaternion::from_scaled_axis(Vector3::new(1e-6, 0.0, 0.0)), Vector3::zeros())?;
        /// assert_relative_eq!(a.attitude, b.attitude, epsilon = 1e-12);
        /// assert_relative_eq!(a, a.clone());
        /// # Ok::<(), Box<dyn std::error::Error>>(())
        /// ```
        impl[T: Real] BlsSolution<T>
    );

    impl<T: Real> Close<T> for MekfState<T> {
        fn close(&self, other: &Self, tol: Tol<T>) -> bool {
            self.time.close(&other.time, tol)
                && self.attitude.close(&other.attitude, tol)
                && self.bias.close(&other.bias, tol)
                && self.covariance.close(&other.covariance, tol)
        }
    }

    approx_from_close!(
        /// Time, attitude, bias and covariance close.
        ///
        /// ```
        /// use approx::{assert_abs_diff_eq, assert_abs_diff_ne};
        /// use nalgebra::{Matrix6, UnitQuaternion, Vector3};
        /// use pseudonoise::Time;
        /// use pseudonoise::estimation::MekfState;
        /// let s = MekfState {
        ///     time: Time::new(1.0_f64),
        ///     attitude: UnitQuaternion::identity(),
        ///     bias: Vector3::zeros(),
        ///     covariance: Matrix6::identity(),
        /// };
        /// assert_abs_diff_eq!(s, MekfState { bias: Vector3::new(1e-18, 0.0, 0.0), ..s });
        /// assert_abs_diff_ne!(s, MekfState { covariance: Matrix6::identity() * 2.0, ..s });
        /// ```
        impl[T: Real] MekfState<T>
    );
}
