//! The estimation problem: data, alignments, propagation mode, and the measurement model shared by
//! both estimators.

use super::error::EstimationError;
use super::math;
#[cfg(test)]
use super::math::angle_difference;
pub(crate) use super::math::{focal_plane, initial_attitude, left_jacobian};
use crate::error::{self, Error};
use crate::propagation::Propagation;
use crate::real::Real;
use crate::three_axis::{GyroSample3, ResidualSummary, StarObservation, StarResidual, propagate_rotation};
use crate::time::Time;
use alloc::vec::Vec;
use core::cmp::Ordering;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Summarises an estimator's residuals per tracker, keeping only those at or after `from` (all
/// when `None`): one [`ResidualSummary`] per tracker (index = tracker, `trackers` entries in
/// all), its [`focal_plane`](ResidualSummary::focal_plane) axes `[x, y]` filled (arcseconds) and,
/// as the data carry no truth, its attitude-error axes left empty unless the residuals have one.
///
/// The residuals are [`StarResidual`]s, measured minus predicted focal-plane angles
/// `atan2(x, z)`, `atan2(y, z)` of the tracker-frame directions (the 3-axis residual
/// definition), each difference reduced to `(−π, π]`.
///
/// # Example
/// ```
/// use nalgebra::{Unit, UnitQuaternion, Vector3};
/// use pseudonoise::estimation::*;
/// use pseudonoise::three_axis::ARCSEC_PER_RAD;
/// use pseudonoise::three_axis::{GyroSample3, StarObservation, StarResidual};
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
/// // Predict from an estimate turned by −1e-5 rad about body (= tracker) x: that shifts
/// // atan2(y, z) of every star by exactly +1e-5 rad, so each residual is −1e-5 rad ≈ −2.06″ on
/// // y, and on x at most second order (0.05 · (1e-5)²/2 rad ≈ 5e-7″).
/// let off = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -1e-5);
/// let ekf = Mekf::new(MeasurementNoise::new(1.0)?, ProcessNoise::default());
/// let out = ekf.run(&problem, off, Vector3::zeros())?;
/// let first: &[StarResidual<f64>] = &out.pre_update[..3]; // time 0, before any update
/// let s = summarize(first, 1, None);
/// assert_eq!((s[0].count(), s[0].attitude_error[0].count()), (3, 0)); // no truth in the data
/// for (n, r) in first.iter().enumerate() {
///     let o = &r.observation;
///     assert_eq!((o.tracker, o.star, o.time, r.exposure), (0, n, Time::new(0.0), None));
///     let [x, y] = [r.residual_arcsec.x, r.residual_arcsec.y];
///     assert!((y + 1e-5 * ARCSEC_PER_RAD).abs() < 1e-8 && x.abs() < 1e-5);
/// }
/// # Ok::<(), EstimationError>(())
/// ```
pub fn summarize<T: Real>(
    residuals: &[StarResidual<T>],
    trackers: usize,
    from: Option<Time<T>>,
) -> Vec<ResidualSummary<T>> {
    let mut out = alloc::vec![ResidualSummary::new(); trackers];
    for r in residuals {
        if let Some(start) = from
            && !start.le(r.observation.time)
        {
            continue;
        }
        if let Some(s) = out.get_mut(r.observation.tracker) {
            s.push(r);
        }
    }
    out
}

/// Observations sharing one time tag, with the gyro samples that propagate to it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Epoch<T> {
    pub time: Time<T>,
    /// The two gyro samples the propagation mode uses.
    pub k0: usize,
    pub k1: usize,
    /// `(t − t₀)/(t₁ − t₀)`.
    pub u: T,
    /// Range into `Problem::order`.
    pub start: usize,
    pub end: usize,
}

/// An estimation problem: gyro samples, star observations, tracker alignments and the propagation
/// mode, validated once.
///
/// - `gyro`: 3-axis integrating-gyro samples ([`GyroSample3`], its bias model included), in
///   strictly increasing time order.
/// - `observations`: star observations in any order (they are processed in time order; ties keep
///   the given order).
/// - `alignments[j]`: the rotation from body to tracker `j` frame (`v_tracker = S_j · v_body`,
///   nalgebra's `q * v`).
/// - `mode`: how the attitude between gyro samples is formed ([`Propagation`]); for the filter,
///   interpolation means each observation is processed once the gyro sample after it has arrived.
///
/// The attitude at time `t` (GCI → body, passive, the paper's `M(t)`) is modelled as
/// `A(t) = R̃(t) · R̃(t_e)ᵀ · A(t_e)` where `R̃(t)` is [`propagate_rotation`] between the two
/// gyro samples the mode selects, each first corrected for the bias estimate `b̂` by the gyro data
/// model: `exp(b̂ (t_k − t_ref)) · R_k` (see `docs/estimation.md`).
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
/// assert_eq!((problem.trackers(), problem.observation_count(), problem.epoch_count()), (1, 15, 5));
/// // Interpolation needs a gyro sample after each observation: one at 10.5 s has none.
/// let late = [StarObservation { time: Time::new(10.5), ..obs[0] }];
/// let refused = Problem::new(&gyro, &late, &[UnitQuaternion::identity()], Propagation::Interpolate);
/// assert!(matches!(refused, Err(EstimationError::Model(pseudonoise::Error::InsufficientGyroData { .. }))));
/// // Extrapolation reaches up to one gyro interval past the last sample.
/// assert!(Problem::new(&gyro, &late, &[UnitQuaternion::identity()], Propagation::Extrapolate).is_ok());
/// # Ok::<(), EstimationError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Problem<'a, T: Real> {
    pub(crate) gyro: &'a [GyroSample3<T>],
    pub(crate) observations: &'a [StarObservation<T>],
    pub(crate) alignments: Vec<Matrix3<T>>,
    pub(crate) mode: Propagation,
    pub(crate) gyro_epoch: Time<T>,
    pub(crate) order: Vec<usize>,
    pub(crate) epochs: Vec<Epoch<T>>,
}

fn finite3<T: Real>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| x.finite())
}

impl<'a, T: Real> Problem<'a, T> {
    /// Validates the data and indexes the observations by time.
    ///
    /// The gyro's reference epoch `t_ref` (the instant its accumulated rotation starts from, used
    /// by the bias model) defaults to the first gyro sample's time tag; see
    /// [`with_gyro_epoch`](Self::with_gyro_epoch).
    ///
    /// # Errors
    /// - [`EstimationError::TooFewGyroSamples`], [`EstimationError::UnsortedGyro`],
    ///   [`EstimationError::NonFiniteData`] for unusable gyro data;
    /// - [`EstimationError::NonFiniteData`], [`EstimationError::UnknownTracker`],
    ///   [`EstimationError::BehindTracker`] for unusable observations;
    /// - [`EstimationError::TooFewObservations`] with no observation at all;
    /// - [`Error::InsufficientGyroData`] (in [`EstimationError::Model`]) when an observation lies
    ///   outside the gyro coverage the mode needs: interpolation needs `t₀ ≤ t ≤ t_last`,
    ///   extrapolation needs two samples at or before `t` and `t` no later than one interval after
    ///   the last of them (`u ≤ 2`).
    ///
    /// # Example
    /// ```
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::Problem;
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// let gyro: Vec<_> = (0..3)
    ///     .map(|k| GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() })
    ///     .collect();
    /// let star = Vector3::z_axis();
    /// let obs = [StarObservation { time: Time::new(0.5), tracker: 0, star: 0, measured: star, reference: star }];
    /// let p = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// assert_eq!(p.epoch_count(), 1);
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn new(
        gyro: &'a [GyroSample3<T>],
        observations: &'a [StarObservation<T>],
        alignments: &[UnitQuaternion<T>],
        mode: Propagation,
    ) -> Result<Self, EstimationError> {
        if !mode.is_linear() {
            return Err(EstimationError::Model(Error::UnsupportedPropagation {
                mode,
                context: "the estimation problem",
            }));
        }
        if gyro.len() < 2 {
            return Err(EstimationError::TooFewGyroSamples { count: gyro.len() });
        }
        for (i, g) in gyro.iter().enumerate() {
            let q = g.rotation.coords;
            if !(g.time.value().finite() && q.iter().all(|x| x.finite())) {
                return Err(EstimationError::NonFiniteData { what: "gyro sample", index: i });
            }
            // Times are finite here, so `<=` also catches equal tags.
            if i > 0 && g.time.since(gyro[i - 1].time) <= T::zero() {
                return Err(EstimationError::UnsortedGyro { index: i });
            }
        }
        for (i, o) in observations.iter().enumerate() {
            if !(o.time.value().finite() && finite3(&o.measured) && finite3(&o.reference)) {
                return Err(EstimationError::NonFiniteData { what: "star observation", index: i });
            }
            if o.tracker >= alignments.len() {
                return Err(EstimationError::UnknownTracker {
                    index: i,
                    tracker: o.tracker,
                    trackers: alignments.len(),
                });
            }
            if o.measured.z <= T::zero() {
                return Err(EstimationError::BehindTracker { index: i, z: o.measured.z.as_f64() });
            }
        }
        if observations.is_empty() {
            return Err(EstimationError::TooFewObservations { measurements: 0, parameters: 3 });
        }
        for (i, a) in alignments.iter().enumerate() {
            if !a.coords.iter().all(|x| x.finite()) {
                return Err(EstimationError::NonFiniteData { what: "alignment", index: i });
            }
        }
        let mut order: Vec<usize> = (0..observations.len()).collect();
        order.sort_by(|&a, &b| {
            let d = observations[a].time.since(observations[b].time);
            d.partial_cmp(&T::zero()).unwrap_or(Ordering::Equal)
        });
        let mut epochs = Vec::new();
        let mut start = 0;
        while start < order.len() {
            let time = observations[order[start]].time;
            let mut end = start + 1;
            while end < order.len() && observations[order[end]].time.since(time) == T::zero() {
                end += 1;
            }
            let (k0, k1, u) = bracket(gyro, mode, time)?;
            epochs.push(Epoch { time, k0, k1, u, start, end });
            start = end;
        }
        Ok(Self {
            gyro,
            observations,
            alignments: alignments.iter().map(|a| a.to_rotation_matrix().into_inner()).collect(),
            mode,
            gyro_epoch: gyro[0].time,
            order,
            epochs,
        })
    }

    /// Sets the gyro's reference epoch `t_ref` (seconds): the bias model of [`GyroSample3`]
    /// accumulates the bias rotation from this instant.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite time.
    ///
    /// # Example
    /// ```
    /// use nalgebra::{Unit, UnitQuaternion, Vector3};
    /// use pseudonoise::estimation::{Bls, MeasurementNoise, Problem};
    /// use pseudonoise::three_axis::{GyroSample3, StarObservation};
    /// use pseudonoise::{Propagation, Time};
    /// // At rest; the gyro's rotations accumulate from t_ref = −5 s with a bias b: exp(−b (t − t_ref)).
    /// let b = Vector3::new(0.0, 3e-6, 0.0); // rad/s
    /// let gyro: Vec<_> = (0..=10)
    ///     .map(|k| {
    ///         let t = k as f64;
    ///         GyroSample3 { index: k, time: Time::new(t), rotation: UnitQuaternion::from_scaled_axis(-b * (t + 5.0)) }
    ///     })
    ///     .collect();
    /// let stars = [Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)];
    /// let mut obs = Vec::new();
    /// for k in 0..5 {
    ///     for (n, s) in stars.iter().enumerate() {
    ///         let d = Unit::new_normalize(*s);
    ///         obs.push(StarObservation { time: Time::new(2.0 * k as f64), tracker: 0, star: n, measured: d, reference: d });
    ///     }
    /// }
    /// let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)?
    ///     .with_gyro_epoch(Time::new(-5.0))?;
    /// let sol = Bls::new(MeasurementNoise::new(1.0)?).with_bias(true).solve(&problem, UnitQuaternion::identity(), Vector3::zeros())?;
    /// assert!((sol.bias - b).norm() < 1e-12); // noise-free: recovered to rounding
    /// # Ok::<(), pseudonoise::estimation::EstimationError>(())
    /// ```
    pub fn with_gyro_epoch(mut self, t_ref: Time<T>) -> Result<Self, EstimationError> {
        error::finite("gyro_epoch", t_ref.value())?;
        self.gyro_epoch = t_ref;
        Ok(self)
    }

    /// The propagation mode.
    pub fn mode(&self) -> Propagation {
        self.mode
    }

    /// Number of trackers (alignments given).
    pub fn trackers(&self) -> usize {
        self.alignments.len()
    }

    /// Number of star observations.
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
    /// // Three stars at each of five times.
    /// assert_eq!(problem.observation_count(), 15);
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn observation_count(&self) -> usize {
        self.observations.len()
    }

    /// Number of distinct observation times.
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
    /// // Observations at 0, 2, 4, 6 and 8 s: five distinct time tags.
    /// assert_eq!(problem.epoch_count(), 5);
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn epoch_count(&self) -> usize {
        self.epochs.len()
    }

    /// Time tag of the earliest observation.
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
    /// // The earliest tag, whatever the order of the observations given.
    /// let mut reversed = obs.clone();
    /// reversed.reverse();
    /// let p = Problem::new(&gyro, &reversed, &[UnitQuaternion::identity()], Propagation::Interpolate)?;
    /// assert_eq!((problem.first_time(), p.first_time()), (Time::new(0.0), Time::new(0.0)));
    /// # Ok::<(), EstimationError>(())
    /// ```
    pub fn first_time(&self) -> Time<T> {
        self.epochs[0].time
    }

    /// An epoch record (gyro bracket, no observations) for an arbitrary time.
    pub(crate) fn epoch_at(&self, time: Time<T>) -> Result<Epoch<T>, EstimationError> {
        error::finite("epoch", time.value())?;
        let (k0, k1, u) = bracket(self.gyro, self.mode, time)?;
        Ok(Epoch { time, k0, k1, u, start: 0, end: 0 })
    }

    /// The epoch record for `time` as [`Self::epoch_at`] brackets it; outside the coverage of
    /// the mode, the nearest two gyro samples (extrapolating from them). Never fails.
    pub(crate) fn epoch_or_nearest(&self, time: Time<T>) -> Epoch<T> {
        if let Ok((k0, k1, u)) = bracket(self.gyro, self.mode, time) {
            return Epoch { time, k0, k1, u, start: 0, end: 0 };
        }
        let n = self.gyro.len();
        let at_or_before = self.gyro.partition_point(|g| g.time.le(time));
        let (k0, k1) = match self.mode {
            Propagation::Interpolate => {
                let k = at_or_before.clamp(1, n - 1);
                (k - 1, k)
            }
            // `Problem::new` refuses the other schemes.
            Propagation::Extrapolate | Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
                let k = at_or_before.clamp(2, n);
                (k - 2, k - 1)
            }
        };
        let u = time.since(self.gyro[k0].time) / self.gyro[k1].time.since(self.gyro[k0].time);
        Epoch { time, k0, k1, u, start: 0, end: 0 }
    }

    /// Checks an initial bias (rad/s): the rotation it accumulates over the data, `|b|·T`, must
    /// stay below `1/ε` rad (beyond, its rounding alone exceeds a turn and the rotation vector's
    /// squared norm nears overflow).
    pub(crate) fn check_bias(&self, bias: &Vector3<T>) -> Result<(), EstimationError> {
        let first = self.gyro[0].time;
        let last = self.gyro[self.gyro.len() - 1].time;
        let end = self.epochs.iter().fold(last, |a, e| if a.le(e.time) { e.time } else { a });
        let span = end.since(first).max(T::one());
        let max = T::one() / T::epsilon() / span;
        for &b in bias.iter() {
            if b.abs() > max {
                return Err(Error::OutOfRange {
                    parameter: "initial_bias",
                    value: b.as_f64(),
                    min: -max.as_f64(),
                    max: max.as_f64(),
                }
                .into());
            }
        }
        Ok(())
    }

    /// `true` when every reference direction is parallel or antiparallel to the first.
    pub(crate) fn references_collinear(&self) -> bool {
        let r0 = self.observations[0].reference.into_inner();
        let tol = T::of(1e3) * T::epsilon();
        self.observations.iter().all(|o| o.reference.cross(&r0).norm() <= tol)
    }

    /// Bias-corrected gyro sample `k`: `exp(b̂ (t_k − t_ref)) · R_k` (the data model's inverse).
    #[inline]
    pub(crate) fn corrected(&self, k: usize, bias: &Vector3<T>) -> GyroSample3<T> {
        math::corrected(&self.gyro[k], self.gyro_epoch, bias)
    }

    /// Propagated, bias-corrected gyro rotation `R̃(t)` at an epoch.
    #[inline]
    pub(crate) fn rotation(&self, e: &Epoch<T>, bias: &Vector3<T>) -> UnitQuaternion<T> {
        math::corrected_rotation(&self.gyro[e.k0], &self.gyro[e.k1], e.time, self.gyro_epoch, bias)
    }

    /// The first-order sensitivity `G` of `R̃(t)` to a bias error: `δb` rotates `R̃(t)` by
    /// `exp(G δb)`, with
    /// `G = (1 − u) J(b̂τ₀) τ₀ + u J(b̂τ₁) τ₁`, `J` the left Jacobian of SO(3): each corrected
    /// sample moves by `exp(J(b̂τ_k) τ_k δb)` and the geodesic through them moves by the
    /// `u`-weighted mean to first order in the (small) rotation between samples.
    pub(crate) fn bias_sensitivity(&self, e: &Epoch<T>, bias: &Vector3<T>) -> Matrix3<T> {
        math::bias_sensitivity(self.gyro[e.k0].time, self.gyro[e.k1].time, e.u, self.gyro_epoch, bias)
    }

    /// The residual record of observation `i` from residuals in radians and the predicted
    /// tracker-frame direction `v` (not necessarily of unit norm).
    pub(crate) fn record(&self, i: usize, r: [T; 2], v: &Vector3<T>) -> StarResidual<T> {
        super::stream::record(&self.observations[i], r, v)
    }
}

/// One bias-corrected gyro sample of a [`Corrections`] cache, with the left Jacobian of its bias
/// rotation (identity when not requested) and its time since the gyro epoch.
#[derive(Clone, Copy, Debug)]
struct Corrected<T: Real> {
    k: usize,
    sample: GyroSample3<T>,
    jacobian: Matrix3<T>,
    tau: T,
}

/// [`Problem::rotation`] and [`Problem::bias_sensitivity`] over the epochs of one pass at a fixed
/// bias estimate, with the last two bias-corrected gyro samples (and their left Jacobians)
/// cached: consecutive epochs that share a gyro sample (a gyro slower than the exposures, or
/// several exposures between two samples) correct it once. The same operations on the same
/// values as the uncached methods, so the results are identical bit for bit.
#[derive(Clone, Debug)]
pub(crate) struct Corrections<'p, 'a, T: Real> {
    problem: &'p Problem<'a, T>,
    bias: Vector3<T>,
    jacobians: bool,
    slots: [Option<Corrected<T>>; 2],
}

impl<'p, 'a, T: Real> Corrections<'p, 'a, T> {
    /// A cache for `problem` at `bias`; `jacobians` when [`Self::bias_sensitivity`] will be
    /// called.
    pub(crate) fn new(problem: &'p Problem<'a, T>, bias: Vector3<T>, jacobians: bool) -> Self {
        Self { problem, bias, jacobians, slots: [None, None] }
    }

    #[inline(always)]
    fn get(&mut self, k: usize) -> Corrected<T> {
        for c in self.slots.iter().flatten() {
            if c.k == k {
                return *c;
            }
        }
        let tau = self.problem.gyro[k].time.since(self.problem.gyro_epoch);
        let jacobian = if self.jacobians { left_jacobian(&(self.bias * tau)) } else { Matrix3::identity() };
        let c = Corrected { k, sample: self.problem.corrected(k, &self.bias), jacobian, tau };
        // Replace the older (smaller index) entry: epochs advance in time.
        let slot = match (&self.slots[0], &self.slots[1]) {
            (None, _) => 0,
            (_, None) => 1,
            (Some(a), Some(b)) => usize::from(a.k > b.k),
        };
        self.slots[slot] = Some(c);
        c
    }

    /// [`Problem::rotation`] at epoch `e`.
    #[inline]
    pub(crate) fn rotation(&mut self, e: &Epoch<T>) -> UnitQuaternion<T> {
        let s0 = self.get(e.k0).sample;
        let s1 = self.get(e.k1).sample;
        propagate_rotation(&s0, &s1, e.time)
    }

    /// [`Self::rotation`] and [`Self::bias_sensitivity`] at epoch `e` (built with
    /// `jacobians`), each of the two gyro samples looked up once: the same values.
    #[inline]
    pub(crate) fn rotation_and_sensitivity(&mut self, e: &Epoch<T>) -> (UnitQuaternion<T>, Matrix3<T>) {
        let a = self.get(e.k0);
        let b = self.get(e.k1);
        let rotation = propagate_rotation(&a.sample, &b.sample, e.time);
        (rotation, a.jacobian * (a.tau * (T::one() - e.u)) + b.jacobian * (b.tau * e.u))
    }

    /// [`Problem::bias_sensitivity`] at epoch `e` (built with `jacobians`); the BLS takes it
    /// with the rotation, [`Self::rotation_and_sensitivity`].
    #[cfg(test)]
    pub(crate) fn bias_sensitivity(&mut self, e: &Epoch<T>) -> Matrix3<T> {
        let a = self.get(e.k0);
        let b = self.get(e.k1);
        a.jacobian * (a.tau * (T::one() - e.u)) + b.jacobian * (b.tau * e.u)
    }
}

/// The two gyro samples and the fraction `u` the mode uses at time `t`.
fn bracket<T: Real>(
    gyro: &[GyroSample3<T>],
    mode: Propagation,
    t: Time<T>,
) -> Result<(usize, usize, T), EstimationError> {
    let missing = EstimationError::Model(Error::InsufficientGyroData { mode, time: t.value().as_f64() });
    let n = gyro.len();
    // Number of samples at or before t.
    let at_or_before = gyro.partition_point(|g| g.time.le(t));
    let (k0, k1) = match mode {
        Propagation::Interpolate => {
            if at_or_before == 0 {
                return Err(missing);
            }
            let k = at_or_before - 1;
            if k + 1 < n {
                (k, k + 1)
            } else if gyro[k].time.since(t) == T::zero() {
                (k - 1, k)
            } else {
                return Err(missing);
            }
        }
        Propagation::Extrapolate => {
            if at_or_before < 2 {
                return Err(missing);
            }
            (at_or_before - 2, at_or_before - 1)
        }
        Propagation::CubicInterpolate | Propagation::QuadraticExtrapolate => {
            return Err(EstimationError::Model(Error::UnsupportedPropagation {
                mode,
                context: "the estimation problem",
            }));
        }
    };
    let u = t.since(gyro[k0].time) / gyro[k1].time.since(gyro[k0].time);
    if mode == Propagation::Extrapolate && u > T::of(2.0) {
        return Err(missing);
    }
    Ok((k0, k1, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn left_jacobian_matches_finite_difference() {
        // exp(θ+hδ)exp(θ)ᵀ ≈ exp(h J δ): central difference with h = 1e-6 has error O(h²) ≈ 1e-12.
        for theta in [Vector3::new(0.3, -1.2, 0.7), Vector3::new(1e-5, 2e-5, -1e-5), Vector3::zeros()] {
            let j = left_jacobian(&theta);
            for axis in 0..3 {
                let mut d = Vector3::zeros();
                d[axis] = 1.0;
                let h = 1e-6;
                let plus = UnitQuaternion::from_scaled_axis(theta + d * h)
                    * UnitQuaternion::from_scaled_axis(theta).inverse();
                let minus = UnitQuaternion::from_scaled_axis(theta - d * h)
                    * UnitQuaternion::from_scaled_axis(theta).inverse();
                let fd = (plus.scaled_axis() - minus.scaled_axis()) / (2.0 * h);
                assert!((fd - j.column(axis)).norm() < 1e-8, "{fd} vs {}", j.column(axis));
            }
        }
    }

    #[test]
    fn angle_difference_matches_atan2() {
        // Direct subtraction of two atan2 values is the reference; each is correctly rounded to
        // about half an ulp, so the reference is good to ~2 ulp of the larger angle: allow 4.
        for (am, zm, ap, zp) in [(0.1, 1.0, 0.1000001, 1.0), (0.3, 0.9, -0.2, 1.1), (1e-9, 1.0, -1e-9, 1.0)] {
            let d: f64 = angle_difference(am, zm, ap, zp);
            let (a, b) = (f64::atan2(am, zm), f64::atan2(ap, zp));
            let exact = a - b;
            let tol = 4.0 * f64::EPSILON * a.abs().max(b.abs());
            assert!((d - exact).abs() <= tol, "{d} vs {exact}");
        }
    }

    #[test]
    fn cached_corrections_are_the_uncached_methods() {
        // Gyro every 0.7 s, stars every 0.25 s (epochs share gyro samples) and then every 1.9 s
        // (epochs skip samples): the cache must return exactly what `rotation` and
        // `bias_sensitivity` compute (same operations on the same values: bit for bit).
        use crate::three_axis::StarObservation;
        let w = Vector3::new(0.01, -0.02, 0.03);
        let gyro: Vec<_> = (0..45)
            .map(|k| {
                let t = 0.1 + 0.7 * k as f64;
                GyroSample3 {
                    index: k,
                    time: Time::new(t),
                    rotation: UnitQuaternion::from_scaled_axis(w * t),
                }
            })
            .collect();
        let r = nalgebra::Unit::new_normalize(Vector3::new(0.01, 0.02, 1.0));
        let times = (0..40).map(|j| 0.2 + 0.25 * j as f64).chain((0..10).map(|j| 10.5 + 1.9 * j as f64));
        let obs: Vec<_> = times
            .map(|t| StarObservation { time: Time::new(t), tracker: 0, star: 0, measured: r, reference: r })
            .collect();
        let p = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)
            .unwrap()
            .with_gyro_epoch(Time::new(-3.0))
            .unwrap();
        let bias = Vector3::new(2e-4, -1e-4, 3e-4);
        let mut cache = Corrections::new(&p, bias, true);
        for e in &p.epochs {
            assert_eq!(cache.rotation(e), p.rotation(e, &bias));
            assert_eq!(cache.bias_sensitivity(e), p.bias_sensitivity(e, &bias));
        }
        // The combined lookup the BLS uses gives the same pair.
        let mut combined = Corrections::new(&p, bias, true);
        for e in &p.epochs {
            assert_eq!(
                combined.rotation_and_sensitivity(e),
                (p.rotation(e, &bias), p.bias_sensitivity(e, &bias))
            );
        }
        assert_eq!(p.epochs.len(), 50);
    }
}
