//! The streaming pseudonoise generator of the 1-D model.

use crate::error::Error;
use crate::propagation::{propagate, Propagation};
use crate::real::Real;
use crate::sensor::{AttitudeSensor, GyroSample, Measurement, RateSensor, Schedule};
use crate::stats::Summary;
use crate::time::Time;
use crate::vibration::Vibration;
use core::marker::PhantomData;

/// The measurements a residual stream covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Span<T> {
    /// Measurements `first, first+1, …, first+count−1` of the sensor schedule.
    Indices {
        /// Index of the first measurement.
        first: i64,
        /// Number of measurements (> 0).
        count: u64,
    },
    /// Measurements whose time tags lie in `[start, end)` (seconds).
    Window {
        /// Inclusive start in seconds.
        start: T,
        /// Exclusive end in seconds.
        end: T,
    },
}

impl<T: Real> Span<T> {
    /// The first `count` measurements, `j = 0 … count−1`.
    pub fn first(count: u64) -> Self {
        Span::Indices { first: 0, count }
    }

    /// Resolves the span to an index range `[first, last]` of `schedule`.
    pub(crate) fn resolve(self, schedule: &Schedule<T>) -> Result<(i64, i64), Error> {
        let (first, last) = match self {
            Span::Indices { first, count } => {
                if count == 0 {
                    return Err(Error::EmptySpan);
                }
                let last = i64::try_from(count - 1)
                    .ok()
                    .and_then(|c| first.checked_add(c))
                    .ok_or(Error::OutsideSchedule { index: i64::MAX, count })?;
                (first, last)
            }
            Span::Window { start, end } => {
                let start = crate::error::finite("start", start)?;
                let end = crate::error::finite("end", end)?;
                if end <= start {
                    return Err(Error::InvertedSpan { start: start.as_f64(), end: end.as_f64() });
                }
                let (ts, te) = (Time::new(start), Time::new(end));
                let mut first = schedule.last_tag_at_or_before(ts);
                if schedule.tag(first) != ts {
                    first += 1;
                }
                let mut last = schedule.last_tag_at_or_before(te);
                if schedule.tag(last) == te {
                    last -= 1;
                }
                if let Some(n) = schedule.count() {
                    first = first.max(0);
                    last = last.min(n as i64 - 1);
                }
                if last < first {
                    return Err(Error::EmptySpan);
                }
                (first, last)
            }
        };
        if let Some(n) = schedule.count() {
            for index in [first, last] {
                if !schedule.contains(index) {
                    return Err(Error::OutsideSchedule { index, count: n });
                }
            }
        }
        Ok((first, last))
    }
}

/// One pseudonoise residual `p = θ_measured − θ_expected` (the paper's eq. 2), radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual<T> {
    /// Index of the measurement in the sensor schedule.
    pub index: i64,
    /// Time tag of the measurement (seconds).
    pub time: Time<T>,
    /// The measured displacement θ_m.
    pub measured: T,
    /// The displacement expected from the propagated gyro data, θ_m,expected (eq. 4).
    pub expected: T,
    /// `measured − expected`.
    pub pseudonoise: T,
}

/// An iterator over the pseudonoise residuals of a span: O(1) memory, no allocation.
///
/// Each gyro sample is evaluated once while the measurements advance through it (a cache of the
/// two samples in use), so the cost per residual is one sensor evaluation plus the gyro samples
/// the measurement step crosses.
///
/// Built by [`residuals`]; `V`, `G` and `S` may be references (the traits have blanket
/// implementations for `&T`).
#[derive(Clone, Debug)]
pub struct Residuals<T, V, G, S> {
    vibration: V,
    gyro: G,
    sensor: S,
    mode: Propagation,
    next: i64,
    last: i64,
    done: bool,
    cache: Option<(GyroSample<T>, GyroSample<T>)>,
    _t: PhantomData<T>,
}

/// The pseudonoise residuals of `sensor`'s measurements over `span`, with the attitude propagated
/// from `gyro` by `mode`.
///
/// # Errors
/// [`Error::EmptySpan`], [`Error::InvertedSpan`] or [`Error::OutsideSchedule`] for a span that
/// selects no measurement or one the sensor's schedule lacks; [`Error::InsufficientGyroData`] when
/// a bounded gyro schedule lacks the samples a measurement needs (for extrapolation: two samples
/// at or before the first measurement; for interpolation: one at or before the first and one at or
/// after the last).
///
/// # Example
/// ```
/// use pseudonoise::*;
/// // Unit vibration (time in periods), gyro every 0.3 periods, sensor every 0.0731 periods.
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
/// let stream = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(10_000))?;
/// let stats = stream.summary().statistics().unwrap();
/// assert_eq!(stats.count, 10_000);
/// // The closed form for interpolation at cadence 0.3 gives 0.2121 (docs/theory.md).
/// assert!((stats.std - 0.2121).abs() < 0.002);
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub fn residuals<T, V, G, S>(
    vibration: V,
    gyro: G,
    sensor: S,
    mode: Propagation,
    span: Span<T>,
) -> Result<Residuals<T, V, G, S>, Error>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T, V, Sample = GyroSample<T>>,
    S: AttitudeSensor<T, V, Measurement = Measurement<T>>,
{
    let (first, last) = span.resolve(sensor.schedule())?;
    let gs = gyro.schedule();
    if gs.count().is_some() {
        for j in [first, last] {
            let t = sensor.schedule().tag(j);
            let (k0, k1) = mode.sample_indices(gs, t);
            if !(gs.contains(k0) && gs.contains(k1)) {
                return Err(Error::InsufficientGyroData { mode, time: t.value().as_f64() });
            }
        }
    }
    Ok(Residuals {
        vibration,
        gyro,
        sensor,
        mode,
        next: first,
        last,
        done: false,
        cache: None,
        _t: PhantomData,
    })
}

impl<T, V, G, S> Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T, V, Sample = GyroSample<T>>,
    S: AttitudeSensor<T, V, Measurement = Measurement<T>>,
{
    /// The propagation mode in use.
    pub fn mode(&self) -> Propagation {
        self.mode
    }

    /// Consumes the stream into a [`Summary`] of the pseudonoise values.
    pub fn summary(self) -> Summary<T> {
        self.map(|r| r.pseudonoise).collect()
    }

    #[inline]
    fn samples(&mut self, k0: i64) -> (GyroSample<T>, GyroSample<T>) {
        let pair = match self.cache {
            Some((a, b)) if a.index == k0 => (a, b),
            Some((_, b)) if b.index == k0 => (b, self.gyro.sample(&self.vibration, k0.saturating_add(1))),
            _ => (
                self.gyro.sample(&self.vibration, k0),
                self.gyro.sample(&self.vibration, k0.saturating_add(1)),
            ),
        };
        self.cache = Some(pair);
        pair
    }
}

impl<T, V, G, S> Iterator for Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T, V, Sample = GyroSample<T>>,
    S: AttitudeSensor<T, V, Measurement = Measurement<T>>,
{
    type Item = Residual<T>;

    #[inline]
    fn next(&mut self) -> Option<Residual<T>> {
        if self.done {
            return None;
        }
        let j = self.next;
        if j == self.last {
            self.done = true;
        } else {
            self.next += 1;
        }
        let m = self.sensor.measure(&self.vibration, j);
        let (k0, _) = self.mode.sample_indices(self.gyro.schedule(), m.time);
        let (s0, s1) = self.samples(k0);
        let expected = propagate(&s0, &s1, m.time);
        Some(Residual {
            index: j,
            time: m.time,
            measured: m.value,
            expected,
            pseudonoise: m.value - expected,
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        if self.done {
            return (0, Some(0));
        }
        let n = (self.last - self.next) as u64 + 1;
        match usize::try_from(n) {
            Ok(n) => (n, Some(n)),
            Err(_) => (usize::MAX, None),
        }
    }
}

impl<T, V, G, S> core::iter::FusedIterator for Residuals<T, V, G, S>
where
    T: Real,
    V: Vibration<T>,
    G: RateSensor<T, V, Sample = GyroSample<T>>,
    S: AttitudeSensor<T, V, Measurement = Measurement<T>>,
{
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DisplacementSensor, Gyro, Sinusoid};

    fn unit() -> Sinusoid<f64> {
        Sinusoid::unit(0.3).unwrap()
    }

    #[test]
    fn eq4_by_hand() {
        // Gyro at phases 0, π/2 (cadence 0.25); a measurement at phase π/4.
        let v = Sinusoid::unit(0.0_f64).unwrap();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.125, 1.0).unwrap());
        let r = residuals(&v, &g, &s, Propagation::Interpolate, Span::first(1)).unwrap().next().unwrap();
        // θ_m = sin(π/4); expected = midpoint of sin 0 and sin π/2 = 0.5.
        assert!((r.pseudonoise - (core::f64::consts::FRAC_1_SQRT_2 - 0.5)).abs() < 1e-15);
        let r = residuals(&v, &g, &s, Propagation::Extrapolate, Span::first(1)).unwrap().next().unwrap();
        // Extrapolate from phases −π/2 and 0: slope 1/0.25 → expected = 0 + 4·0.125 = 0.5... sin(0)-sin(-π/2)=1.
        assert!((r.expected - 0.5).abs() < 1e-15);
    }

    #[test]
    fn span_errors() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.1).unwrap());
        assert_eq!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::first(0)).err(),
            Some(Error::EmptySpan)
        );
        assert!(matches!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Window { start: 1.0, end: 1.0 }),
            Err(Error::InvertedSpan { .. })
        ));
        assert!(matches!(
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Window { start: 1.01, end: 1.02 }),
            Err(Error::EmptySpan)
        ));
        // A bounded gyro starting at t = 0 cannot extrapolate to t = 0.
        let gb = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap().with_count(100).unwrap());
        assert!(matches!(
            residuals(&v, &gb, &s, Propagation::Extrapolate, Span::first(10)),
            Err(Error::InsufficientGyroData { mode: Propagation::Extrapolate, .. })
        ));
        assert!(residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(10)).is_ok());
        // ... nor interpolate past its last sample (t = 24.75 s).
        assert!(matches!(
            residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(249)),
            Err(Error::InsufficientGyroData { .. })
        ));
        assert!(residuals(&v, &gb, &s, Propagation::Interpolate, Span::first(248)).is_ok());
        let sb = DisplacementSensor::exact(Schedule::new(0.0, 0.1).unwrap().with_count(5).unwrap());
        assert!(matches!(
            residuals(&v, &g, &sb, Propagation::Interpolate, Span::first(6)),
            Err(Error::OutsideSchedule { index: 5, count: 5 })
        ));
    }

    #[test]
    fn window_selects_half_open_range() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.0, 0.25).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.5).unwrap());
        let idx: Vec<i64> =
            residuals(&v, &g, &s, Propagation::Interpolate, Span::Window { start: 1.0, end: 3.0 })
                .unwrap()
                .map(|r| r.index)
                .collect();
        assert_eq!(idx, vec![2, 3, 4, 5]);
    }

    #[test]
    fn cache_gives_same_result_as_fresh_samples() {
        let v = unit();
        let g = Gyro::ideal(Schedule::new(0.01, 0.37).unwrap());
        let s = DisplacementSensor::exact(Schedule::new(0.0, 0.05).unwrap());
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            for r in residuals(&v, &g, &s, mode, Span::first(500)).unwrap() {
                let (k0, k1) = mode.sample_indices(g.schedule(), r.time);
                let e = propagate(&g.sample(&v, k0), &g.sample(&v, k1), r.time);
                assert_eq!(e, r.expected);
            }
        }
    }
}
