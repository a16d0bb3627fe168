//! Angular vibration about one axis: the [`Vibration`] trait, [`Sinusoid`] and [`MultiTone`].

use crate::error::{self, Error};
use crate::real::Real;
use crate::time::{Time, wrap_unit};

/// Angular displacement about one axis as a function of time: the truth every sensor samples.
///
/// Implement [`displacement`](Vibration::displacement) for your own motion. A NaN or infinite
/// displacement is not hidden: the residual summaries count what it spoils
/// ([`Summary::non_finite`](crate::Summary::non_finite), their statistics NaN), and
/// `analytic::predict` refuses it (`AnalyticError::NonFiniteVibration`). Implementations whose
/// phase can be reduced exactly at large times (the tones) also override
/// [`displacement_at`](Vibration::displacement_at); implementations that are sums of sinusoids
/// expose them through [`tones`](Vibration::tones), which is what lets the analytic layer predict
/// their pseudonoise in closed form instead of simulating.
///
/// # Example
/// ```
/// use pseudonoise::{Vibration, Time};
///
/// /// A slow linear drift: no tones, so analytic prediction falls back to simulation.
/// struct Drift { rate: f64 }
/// impl Vibration<f64> for Drift {
///     fn displacement(&self, t: f64) -> f64 { self.rate * t }
/// }
/// let d = Drift { rate: 1e-6 };
/// assert_eq!(d.displacement_at(Time::new(2.0)), 2e-6);
/// assert!(d.tones().is_none());
/// ```
pub trait Vibration<T: Real> {
    /// Angular displacement θ(t) in radians at time `t` in seconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Vibration};
    /// use std::f64::consts::FRAC_PI_2;
    /// // 10 µrad at 2 Hz starting at its crest: θ(t) = A sin(4πt + π/2) = A cos 4πt.
    /// let v = Sinusoid::new(1e-5_f64, 2.0, FRAC_PI_2)?;
    /// assert!((v.displacement(0.0) - 1e-5).abs() < 1e-20);
    /// assert!((v.displacement(0.25) + 1e-5).abs() < 1e-20); // half a cycle later: the trough
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    fn displacement(&self, t: T) -> T;

    /// θ at a compensated time. The default rounds `t` to one float; override it when the phase
    /// can be reduced exactly (as [`Sinusoid`] does).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Time, Vibration};
    /// // Unit tone (f = 1 Hz) 10 ns after t = 10⁹ s: the 10 ns are below half an ulp of 10⁹ s.
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// let t = Time::new(1e9).offset(1e-8);
    /// let expected = (2.0 * std::f64::consts::PI * 1e-8).sin(); // 10⁹ whole cycles, then 1e-8 of one
    /// assert!((v.displacement_at(t) - expected).abs() < 1e-20);
    /// assert_eq!(v.displacement(t.value()), 0.0); // one float loses the 10 ns
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    fn displacement_at(&self, t: Time<T>) -> T {
        self.displacement(t.value())
    }

    /// The sinusoidal components when the vibration is a finite sum of them, `None` otherwise.
    ///
    /// The list should not be empty (a vibration without motion has no tone to describe it):
    /// the analytic layer refuses `Some(&[])` with [`Error::NoTones`] rather than guess.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{MultiTone, Sinusoid, Vibration};
    /// let a = Sinusoid::new(1e-5_f64, 2.0, 0.0)?;
    /// let b = Sinusoid::new(3e-6, 7.3, 1.0)?;
    /// assert_eq!(a.tones(), Some(&[a][..]));
    /// let both = MultiTone::new(vec![a, b])?;
    /// assert_eq!(both.tones(), Some(&[a, b][..]));
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    fn tones(&self) -> Option<&[Sinusoid<T>]> {
        None
    }
}

impl<T: Real, V: Vibration<T> + ?Sized> Vibration<T> for &V {
    #[inline]
    fn displacement(&self, t: T) -> T {
        (**self).displacement(t)
    }
    #[inline]
    fn displacement_at(&self, t: Time<T>) -> T {
        (**self).displacement_at(t)
    }
    #[inline]
    fn tones(&self) -> Option<&[Sinusoid<T>]> {
        (**self).tones()
    }
}

#[cfg(feature = "alloc")]
impl<T: Real, V: Vibration<T> + ?Sized> Vibration<T> for alloc::boxed::Box<V> {
    #[inline]
    fn displacement(&self, t: T) -> T {
        (**self).displacement(t)
    }
    #[inline]
    fn displacement_at(&self, t: Time<T>) -> T {
        (**self).displacement_at(t)
    }
    #[inline]
    fn tones(&self) -> Option<&[Sinusoid<T>]> {
        (**self).tones()
    }
}

/// A single tone θ(t) = A sin(ωt + φ0), ω = 2πf (the paper's eq. 8).
///
/// Amplitude `A` in radians (≥ 0), frequency `f` in hertz (> 0), phase `φ0` in radians at
/// `t = 0`. The phase at any time is reduced exactly (see [`Time::cycles_fraction`]), so θ stays
/// accurate after 10⁹ cycles.
///
/// # Example
/// ```
/// use pseudonoise::{Sinusoid, Vibration};
/// let v = Sinusoid::new(2.0_f64, 0.5, 0.0)?;
/// assert!((v.displacement(0.5) - 2.0).abs() < 1e-15); // a quarter cycle
/// assert!((v.period() - 2.0).abs() < 1e-15);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::SinusoidRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Sinusoid<T> {
    amplitude: T,
    frequency: T,
    phase: T,
    /// `phase / 2π` reduced to `[0, 1)`.
    phase_cycles: T,
}

impl<T: Real> Sinusoid<T> {
    /// A tone of amplitude `amplitude` (rad), frequency `frequency_hz` (Hz) and phase
    /// `phase` (rad) at t = 0.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite parameter, [`Error::Negative`] for a negative
    /// amplitude, [`Error::NonPositive`] for a frequency ≤ 0, [`Error::OutOfRange`] for a frequency
    /// whose period `1/f` or angular frequency `2πf` overflows (below `1/MAX` or above `MAX/2π`
    /// of the float type).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Sinusoid, Vibration};
    /// let v = Sinusoid::new(1e-5_f64, 2.0, 0.0)?; // 10 µrad at 2 Hz
    /// assert!((v.displacement(0.125) - 1e-5).abs() < 1e-20); // a quarter cycle in
    /// let negative = Sinusoid::new(-1e-5_f64, 2.0, 0.0);
    /// assert_eq!(negative, Err(Error::Negative { parameter: "amplitude", value: -1e-5 }));
    /// let zero_frequency = Sinusoid::new(1e-5_f64, 0.0, 0.0);
    /// assert_eq!(zero_frequency, Err(Error::NonPositive { parameter: "frequency_hz", value: 0.0 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(amplitude: T, frequency_hz: T, phase: T) -> Result<Self, Error> {
        let amplitude = error::non_negative("amplitude", amplitude)?;
        let frequency = error::positive("frequency_hz", frequency_hz)?;
        // The period 1/f and the angular frequency 2πf must be representable too.
        let (min, max) = (T::one() / T::max_finite(), T::max_finite() / T::two_pi());
        if !(frequency >= min && frequency <= max) {
            return Err(Error::OutOfRange {
                parameter: "frequency_hz",
                value: frequency.as_f64(),
                min: min.as_f64(),
                max: max.as_f64(),
            });
        }
        let phase = error::finite("phase", phase)?;
        let phase_cycles = wrap_unit(phase / T::two_pi());
        Ok(Self { amplitude, frequency, phase, phase_cycles })
    }

    /// A tone given its angular frequency ω in rad/s instead of hertz.
    ///
    /// # Errors
    /// As [`Sinusoid::new`], naming `angular_frequency`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Sinusoid};
    /// use std::f64::consts::PI;
    /// let v = Sinusoid::with_angular_frequency(1e-5_f64, 4.0 * PI, 0.0)?; // ω = 4π rad/s
    /// assert!((v.frequency() - 2.0).abs() < 1e-15);
    /// assert!(matches!(
    ///     Sinusoid::with_angular_frequency(1e-5_f64, -1.0, 0.0),
    ///     Err(Error::NonPositive { parameter: "angular_frequency", .. })
    /// ));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn with_angular_frequency(amplitude: T, angular_frequency: T, phase: T) -> Result<Self, Error> {
        let w = error::positive("angular_frequency", angular_frequency)?;
        Self::new(amplitude, w / T::two_pi(), phase)
    }

    /// The unit-amplitude, unit-frequency tone sin(2πt + φ0) of the paper's 1-D model (eq. 1):
    /// time is then measured in vibration periods.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite phase.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Vibration};
    /// let v = Sinusoid::unit(std::f64::consts::FRAC_PI_2)?; // θ = cos 2πt
    /// assert_eq!((v.amplitude(), v.frequency(), v.period()), (1.0, 1.0, 1.0));
    /// assert!((v.displacement(0.0) - 1.0).abs() < 1e-15);
    /// assert!((v.displacement(0.5) + 1.0).abs() < 1e-15); // t = half a period
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn unit(phase: T) -> Result<Self, Error> {
        Self::new(T::one(), T::one(), phase)
    }

    /// Amplitude A in radians.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Sinusoid;
    /// let v = Sinusoid::new(15e-6_f64, 2.0, 0.0)?;
    /// assert_eq!(v.amplitude(), 15e-6);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn amplitude(&self) -> T {
        self.amplitude
    }
    /// Frequency f in hertz.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Sinusoid;
    /// let v = Sinusoid::new(15e-6_f64, 2.0, 0.0)?;
    /// assert_eq!(v.frequency(), 2.0);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn frequency(&self) -> T {
        self.frequency
    }
    /// Angular frequency ω = 2πf in rad/s.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Sinusoid;
    /// let v = Sinusoid::new(1.0_f64, 0.5, 0.0)?;
    /// assert_eq!(v.angular_frequency(), std::f64::consts::PI); // 2π · 0.5 Hz
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn angular_frequency(&self) -> T {
        self.frequency * T::two_pi()
    }
    /// Period 1/f in seconds.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Sinusoid;
    /// let v = Sinusoid::new(1.0_f64, 4.0, 0.0)?;
    /// assert_eq!(v.period(), 0.25); // 1/f
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn period(&self) -> T {
        T::one() / self.frequency
    }
    /// Phase φ0 at t = 0 in radians, as given.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Time};
    /// let v = Sinusoid::new(1.0_f64, 1.0, 7.0)?;
    /// assert_eq!(v.phase(), 7.0); // as given, not reduced
    /// let reduced = v.phase_at(Time::new(0.0)); // reduced to [0, 2π)
    /// assert!((reduced - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-14);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn phase(&self) -> T {
        self.phase
    }

    /// The vibration phase ωt + φ0 at time `t`, reduced to `[0, 2π)` (radians).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Time};
    /// use std::f64::consts::FRAC_PI_2;
    /// // 1 Hz tone, a quarter second after 10⁹ whole cycles: phase π/2.
    /// let v = Sinusoid::unit(0.0_f64)?;
    /// assert!((v.phase_at(Time::new(1e9 + 0.25)) - FRAC_PI_2).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn phase_at(&self, t: Time<T>) -> T {
        self.phase_cycles_at(t) * T::two_pi()
    }

    /// The vibration phase at `t` in cycles, reduced to `[0, 1)`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Time};
    /// // 0.5 Hz, starting half a cycle in (φ0 = π): at t = 1.5 s, 0.75 + 0.5 = 1.25 cycles → 0.25.
    /// let v = Sinusoid::new(1.0_f64, 0.5, std::f64::consts::PI)?;
    /// assert!((v.phase_cycles_at(Time::new(1.5)) - 0.25).abs() < 1e-15);
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    #[inline]
    pub fn phase_cycles_at(&self, t: Time<T>) -> T {
        wrap_unit(t.cycles_fraction(self.frequency) + self.phase_cycles)
    }

    /// The cadence of a sampler with interval `interval` seconds against this tone: interval
    /// divided by the vibration period (the paper's Figure 5 abscissa), `interval · f`.
    ///
    /// It accepts exactly the intervals the free [`cadence`] accepts (finite and positive), so
    /// `tone.cadence(dt)` and `cadence(dt, tone.period())` succeed or fail together.
    ///
    /// A product beyond the float range saturates at the largest float: the exact product of two
    /// floats that large is a whole number, and so is every float that large, so the cadence keeps
    /// its one property that matters there (an integer number of cycles per sample). A positive
    /// product that underflows to 0 saturates at `1/MAX` (where every statistic is 0 anyway,
    /// pseudonoise vanishing as `c²`), so a positive interval always has a positive cadence.
    ///
    /// # Errors
    /// [`Error::NonPositive`] / [`Error::NonFinite`] naming `interval`.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, Sinusoid};
    /// // A 2 Hz vibration and a 10 Hz gyro: one gyro interval is a fifth of a period.
    /// let v = Sinusoid::new(1e-5_f64, 2.0, 0.0)?;
    /// assert!((v.cadence(0.1)? - 0.2).abs() < 1e-15);
    /// assert_eq!(v.cadence(v.period())?, 1.0);
    /// // A negative interval is refused, as by the free `cadence`.
    /// assert_eq!(v.cadence(-0.256), Err(Error::NonPositive { parameter: "interval", value: -0.256 }));
    /// assert_eq!(pseudonoise::cadence(-0.256, v.period()), v.cadence(-0.256));
    /// # Ok::<(), Error>(())
    /// ```
    #[inline]
    pub fn cadence(&self, interval: T) -> Result<T, Error> {
        let interval = error::positive("interval", interval)?;
        Ok(self.cadence_unchecked(interval))
    }

    /// [`Sinusoid::cadence`] without the check: for an interval known to be finite and positive
    /// (a schedule's), or 0 (cadence 0).
    #[inline]
    pub(crate) fn cadence_unchecked(&self, interval: T) -> T {
        let c = interval * self.frequency;
        let max = T::max_finite();
        if !c.finite() && interval.finite() {
            max
        } else if c == T::zero() && interval > T::zero() {
            T::one() / max
        } else {
            c
        }
    }

    /// A copy with the amplitude replaced.
    ///
    /// # Errors
    /// As [`Sinusoid::new`].
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Sinusoid, Vibration};
    /// let v = Sinusoid::new(1e-5_f64, 2.0, 0.3)?;
    /// let doubled = v.with_amplitude(2e-5)?;
    /// assert_eq!((doubled.amplitude(), doubled.frequency(), doubled.phase()), (2e-5, 2.0, 0.3));
    /// assert_eq!(doubled.displacement(0.7), 2.0 * v.displacement(0.7)); // times a power of 2: exact
    /// assert!(v.with_amplitude(-1.0).is_err());
    /// # Ok::<(), pseudonoise::Error>(())
    /// ```
    pub fn with_amplitude(&self, amplitude: T) -> Result<Self, Error> {
        Self::new(amplitude, self.frequency, self.phase)
    }
}

/// `sin(2π x)` for `x` in `[0, 1)`, evaluated on the reduced argument `2π(x − round(x))` so
/// that the argument never exceeds π in magnitude.
#[inline]
pub(crate) fn sin_cycles<T: Real>(x: T) -> T {
    let r = x - x.round();
    (r * T::two_pi()).sin()
}

impl<T: Real> Vibration<T> for Sinusoid<T> {
    #[inline]
    fn displacement(&self, t: T) -> T {
        self.displacement_at(Time::new(t))
    }
    #[inline]
    fn displacement_at(&self, t: Time<T>) -> T {
        self.amplitude * sin_cycles(self.phase_cycles_at(t))
    }
    #[inline]
    fn tones(&self) -> Option<&[Sinusoid<T>]> {
        Some(core::slice::from_ref(self))
    }
}

/// A sum of sinusoids θ(t) = Σ Aᵢ sin(ωᵢt + φᵢ).
///
/// Pseudonoise is linear in the displacement, so a multi-tone vibration's pseudonoise is the sum
/// of its tones' (and, for incommensurate tones, so are the variances; see `docs/theory.md`).
///
/// # Example
/// ```
/// use pseudonoise::{MultiTone, Sinusoid, Vibration};
/// let v = MultiTone::new(vec![
///     Sinusoid::new(1.0_f64, 1.0, 0.0)?,
///     Sinusoid::new(0.5, 3.0, 0.0)?,
/// ])?;
/// assert_eq!(v.tones().unwrap().len(), 2);
/// assert!((v.displacement(0.25) - (1.0 - 0.5)).abs() < 1e-15);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::MultiToneRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct MultiTone<T> {
    tones: alloc::vec::Vec<Sinusoid<T>>,
}

#[cfg(feature = "alloc")]
impl<T: Real> MultiTone<T> {
    /// A sum of the given tones.
    ///
    /// # Errors
    /// [`Error::NoTones`] for an empty list.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::{Error, MultiTone, Sinusoid, Vibration};
    /// // A 2 Hz fundamental and its third harmonic.
    /// let v = MultiTone::new(vec![Sinusoid::new(1e-5_f64, 2.0, 0.0)?, Sinusoid::new(2e-6, 6.0, 0.0)?])?;
    /// // At t = 1/8 s: sin(π/2) = 1 and sin(3π/2) = −1.
    /// assert!((v.displacement(0.125) - (1e-5 - 2e-6)).abs() < 1e-20);
    /// assert_eq!(MultiTone::<f64>::new(vec![]), Err(Error::NoTones));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(tones: alloc::vec::Vec<Sinusoid<T>>) -> Result<Self, Error> {
        if tones.is_empty() {
            return Err(Error::NoTones);
        }
        Ok(Self { tones })
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> Vibration<T> for MultiTone<T> {
    #[inline]
    fn displacement(&self, t: T) -> T {
        self.displacement_at(Time::new(t))
    }
    #[inline]
    fn displacement_at(&self, t: Time<T>) -> T {
        self.tones.iter().fold(T::zero(), |acc, s| acc + s.displacement_at(t))
    }
    #[inline]
    fn tones(&self) -> Option<&[Sinusoid<T>]> {
        Some(&self.tones)
    }
}

/// Cadence of a sampler: `interval / period`, both in seconds (the paper's Figure 5 abscissa).
///
/// The paper's prose also speaks of "measurements per vibration period", which is the reciprocal
/// `period / interval`; see `docs/conventions.md`.
///
/// # Errors
/// [`Error::NonPositive`] / [`Error::NonFinite`] naming `interval` or `period`.
///
/// # Example
/// ```
/// assert_eq!(pseudonoise::cadence(0.5_f64, 2.0)?, 0.25);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub fn cadence<T: Real>(interval: T, period: T) -> Result<T, Error> {
    let interval = error::positive("interval", interval)?;
    let period = error::positive("period", period)?;
    Ok(interval / period)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_matches_eq8() {
        let v = Sinusoid::new(3.0_f64, 0.2, 0.7).unwrap();
        for &t in &[0.0, 0.3, 1.7, 11.0, -4.2] {
            let direct = 3.0 * (2.0 * core::f64::consts::PI * 0.2 * t + 0.7).sin();
            assert!((v.displacement(t) - direct).abs() < 1e-13, "t={t}");
        }
    }

    #[test]
    fn phase_after_a_billion_cycles() {
        // f = 1 Hz, t = 1e9 + 0.125 s: the phase is exactly 0.125 cycles past the start phase.
        let v = Sinusoid::unit(0.0_f64).unwrap();
        let t = Time::new(1.0e9).offset(0.125);
        assert!((v.phase_cycles_at(t) - 0.125).abs() < 1e-15);
        assert!((v.displacement_at(t) - (core::f64::consts::FRAC_1_SQRT_2)).abs() < 1e-15);
    }

    #[test]
    fn errors_name_the_parameter() {
        assert_eq!(
            Sinusoid::new(-1.0_f64, 1.0, 0.0),
            Err(Error::Negative { parameter: "amplitude", value: -1.0 })
        );
        assert_eq!(
            Sinusoid::new(1.0_f64, 0.0, 0.0),
            Err(Error::NonPositive { parameter: "frequency_hz", value: 0.0 })
        );
        assert!(matches!(
            Sinusoid::new(1.0_f64, f64::NAN, 0.0),
            Err(Error::NonFinite { parameter: "frequency_hz", .. })
        ));
        assert!(matches!(
            Sinusoid::new(1.0_f64, 1.0, f64::INFINITY),
            Err(Error::NonFinite { parameter: "phase", .. })
        ));
        assert_eq!(MultiTone::<f64>::new(vec![]), Err(Error::NoTones));
        assert!(matches!(cadence(0.0_f64, 1.0), Err(Error::NonPositive { parameter: "interval", .. })));
    }
}
