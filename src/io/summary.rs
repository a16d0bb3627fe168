//! What a data set should show, beside what it shows: the analytic prediction per tracker axis,
//! the resonance classification and the realised statistics, as a plain struct for JSON.

use crate::analytic::{Prediction, Window};
use crate::propagation::Propagation;
use crate::sensor::Schedule;
use crate::stats::Summary;
use crate::three_axis::{
    ARCSEC_PER_RAD, SingleAxisOscillation, StarTracker, TrackerGeometry, TrackerPredictionError,
    predict_star_tracker,
};
use crate::vibration::Vibration;
use nalgebra::{Unit, Vector3};

/// Realised statistics of one focal-plane axis (arcsec; std about the mean with `n − 1`, RMS
/// about zero). All `None` without data.
///
/// The JSON form of one axis's [`Summary`] (the crate's per-axis statistics, as in
/// [`ResidualSummary::focal_plane`](crate::three_axis::ResidualSummary::focal_plane)): the
/// accumulator state of a `Summary` is not the fixed JSON contract, these four fields are.
/// [`TrackerSummary::realised`] keeps the same `[x, y]` order.
///
/// # Example
/// ```
/// use pseudonoise::Summary;
/// use pseudonoise::io::AxisStatistics;
/// let mut s = Summary::new();
/// for x in [1.0, 2.0, 3.0] {
///     s.push(x);
/// }
/// let a = AxisStatistics::from(&s);
/// assert_eq!((a.count, a.mean_arcsec, a.std_arcsec), (3, Some(2.0), Some(1.0))); // std with n − 1
/// assert!((a.rms_arcsec.unwrap_or(0.0) - (14.0_f64 / 3.0).sqrt()).abs() < 1e-15);
/// assert_eq!(AxisStatistics::from(&Summary::new()).mean_arcsec, None);
/// ```
///
/// With the `serde` feature it serialises with these field names; deserialisation checks the
/// shape [`From<&Summary>`] gives (mean and RMS present exactly when `count ≥ 1`, std exactly
/// when `count ≥ 2`), a finite mean and a finite, non-negative std and RMS.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::AxisStatisticsRepr"))]
pub struct AxisStatistics {
    /// Number of residuals.
    pub count: u64,
    /// Mean, arcsec.
    pub mean_arcsec: Option<f64>,
    /// Standard deviation, arcsec.
    pub std_arcsec: Option<f64>,
    /// RMS, arcsec.
    pub rms_arcsec: Option<f64>,
}

impl From<&Summary<f64>> for AxisStatistics {
    fn from(s: &Summary<f64>) -> Self {
        Self { count: s.count(), mean_arcsec: s.mean(), std_arcsec: s.std(), rms_arcsec: s.rms() }
    }
}

/// The summary of one tracker's residuals.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::io::{TrackerSummary, tracker_summary};
/// use pseudonoise::three_axis::{SingleAxisOscillation, paper_trackers};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Summary};
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// let v = Sinusoid::new(15.0 * arcsec, 1.0 / 6.0, 0.0)?;
/// let m = SingleAxisOscillation::new(base, Vector3::x(), v)?;
/// let gyro = Schedule::new(0.0, 0.37 * v.period())?;
/// let [_, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.1, 0.05)?;
/// let s: TrackerSummary = tracker_summary(&m, &gyro, Propagation::Interpolate, &t1, 10_800.0, [Summary::new(); 2])?;
/// // Tracker 1 has its y axis along the oscillation axis: stars move on its x angle, gain −1.
/// assert_eq!((s.tracker, s.perturbed_axis), (1, 0));
/// assert!((s.gain[0] + 1.0).abs() < 1e-15 && s.gain[1].abs() < 1e-15);
/// // Every star has gain −1 there, so the predicted std is the 1-D prediction, in arcsec.
/// assert!((s.predicted_std_arcsec[0] - s.prediction.std / arcsec).abs() < 1e-9);
/// assert_eq!(s.realised[0].count, 0); // nothing realised yet
/// // An exact tracker: no noise, the pseudonoise part is the whole prediction.
/// assert_eq!((s.noise_arcsec, s.predicted_pseudonoise_std_arcsec), (0.0, s.predicted_std_arcsec));
/// // With 2″ of noise the pseudonoise part is unchanged and the parts add in quadrature.
/// let noisy = tracker_summary(&m, &gyro, Propagation::Interpolate, &t1.with_noise_arcsec(2.0, 1)?, 10_800.0, [Summary::new(); 2])?;
/// assert_eq!(noisy.predicted_pseudonoise_std_arcsec, s.predicted_std_arcsec);
/// assert!((noisy.noise_arcsec - 2.0).abs() < 1e-12);
/// for i in 0..2 {
///     assert!((noisy.predicted_std_arcsec[i] - s.predicted_std_arcsec[i].hypot(2.0)).abs() < 1e-12);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// With the `serde` feature it serialises with these field names (the prediction as
/// [`Prediction`]'s serde form); on input the derived fields (`perturbed_axis`,
/// `predicted_std_arcsec`, `predicted_mean_arcsec`) are ignored and recomputed from `gain` and
/// `prediction`, as [`tracker_summary`] computes them, and `gain` must be finite;
/// `predicted_pseudonoise_std_arcsec` and `noise_arcsec` may be absent (the form 0.2.0 wrote:
/// then the noise is 0 and the pseudonoise part is `predicted_std_arcsec`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::TrackerSummaryRepr"))]
pub struct TrackerSummary {
    /// Tracker id.
    pub tracker: usize,
    /// Focal-plane motion of a star on the boresight per unit rotation about the oscillation
    /// axis, [`StarTracker::focal_plane_motion`] (rad per rad, `[x angle, y angle]`).
    pub gain: [f64; 2],
    /// The axis (0 = `atan2(x, z)`, 1 = `atan2(y, z)`) with the larger gain: the perturbed axis.
    pub perturbed_axis: usize,
    /// Predicted residual std per focal-plane axis, arcsec: the 1-D prediction projected on
    /// every catalog star and pooled, with the tracker noise in quadrature
    /// ([`TrackerPrediction::std_arcsec`](crate::three_axis::TrackerPrediction::std_arcsec); first order in the amplitude, docs/theory.md,
    /// "3-axis prediction per tracker axis").
    pub predicted_std_arcsec: [f64; 2],
    /// The pseudonoise part of [`predicted_std_arcsec`](Self::predicted_std_arcsec) per axis,
    /// arcsec: the same projection without the tracker noise, `√(⟨g²⟩σ_p² + Var(g)m_p²)`.
    pub predicted_pseudonoise_std_arcsec: [f64; 2],
    /// The tracker's configured white noise per focal-plane angle (1σ), arcsec:
    /// `predicted_std_arcsec[i] = √(predicted_pseudonoise_std_arcsec[i]² + noise_arcsec²)`.
    pub noise_arcsec: f64,
    /// Predicted mean per axis, arcsec: the catalog's mean gain times the 1-D mean
    /// ([`TrackerPrediction::mean_arcsec`](crate::three_axis::TrackerPrediction::mean_arcsec)).
    pub predicted_mean_arcsec: [f64; 2],
    /// The analytic layer's prediction for this tracker's schedule (radians; includes the rate
    /// and sensor resonance classifications and the method used).
    pub prediction: Prediction<f64>,
    /// Realised statistics per focal-plane axis.
    pub realised: [AxisStatistics; 2],
}

/// Summarises one tracker observing the oscillation `motion`: the 3-axis prediction
/// ([`predict_star_tracker`]: [`predict`](crate::analytic::predict) for the vibration, the gyro
/// schedule and this tracker's schedule over a span of `span_s` seconds, projected on the
/// tracker's stars, with its noise) beside the realised statistics `realised` (arcsec,
/// `[x angle, y angle]`, the `ResidualSummary::focal_plane` of the generator's or an
/// estimator's residuals).
///
/// # Errors
/// Those of [`predict_star_tracker`]: the analytic layer's (e.g. a non-positive span) and the
/// geometry's (a catalog star behind the tracker at the motion's base attitude).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use pseudonoise::io::tracker_summary;
/// use pseudonoise::three_axis::{SingleAxisOscillation, paper_trackers};
/// use pseudonoise::{Propagation, Schedule, Sinusoid, Summary};
/// let arcsec = std::f64::consts::PI / 648_000.0;
/// let base = UnitQuaternion::identity();
/// let v = Sinusoid::new(15.0 * arcsec, std::f64::consts::PI / 3.0, 0.0)?;
/// let m = SingleAxisOscillation::new(base, Vector3::x(), v)?;
/// let gyro = Schedule::new(0.0, 0.37 * v.period())?;
/// let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0)?, 0.1, 0.05)?;
/// let s = tracker_summary(&m, &gyro, Propagation::Interpolate, &t0, 10_800.0, [Summary::new(); 2])?;
/// assert_eq!(s.perturbed_axis, 1);
/// // Close to 0.3096 · 15″ (docs/theory.md, incommensurate interpolation at c = 0.37).
/// assert!((s.predicted_std_arcsec[1] / 15.0 - 0.3096).abs() < 2e-3);
/// // The other axis sees only the cross terms of the off-boresight stars, ≤ ρ²/2 ≈ 1.3e-3 of it.
/// assert!(s.predicted_std_arcsec[0] > 0.0 && s.predicted_std_arcsec[0] < 1.3e-3 * s.predicted_std_arcsec[1]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tracker_summary<V, C>(
    motion: &SingleAxisOscillation<f64, V>,
    gyro: &Schedule<f64>,
    mode: Propagation,
    tracker: &StarTracker<f64, C>,
    span_s: f64,
    realised: [Summary<f64>; 2],
) -> Result<TrackerSummary, TrackerPredictionError>
where
    V: Vibration<f64>,
    C: AsRef<[Unit<Vector3<f64>>]>,
{
    let p = predict_star_tracker(motion, gyro, mode, Window::Duration(span_s), tracker)?;
    // The same projection of the same 1-D prediction without the tracker noise: the pseudonoise
    // part on its own (not the difference of squares, which would cancel for a noisy tracker).
    let quiet = TrackerGeometry::new(tracker.alignment(), motion.base(), tracker.catalog(), 0.0)
        .and_then(|g| g.project(motion.axis(), &p.pseudonoise))?;
    let g = p.boresight_gain;
    Ok(TrackerSummary {
        tracker: tracker.id(),
        gain: [g.x, g.y],
        perturbed_axis: if g.x.abs() > g.y.abs() { 0 } else { 1 },
        predicted_std_arcsec: [p.std_arcsec.x, p.std_arcsec.y],
        predicted_pseudonoise_std_arcsec: [quiet.std_arcsec.x, quiet.std_arcsec.y],
        noise_arcsec: tracker.noise() * ARCSEC_PER_RAD,
        predicted_mean_arcsec: [p.mean_arcsec.x, p.mean_arcsec.y],
        prediction: p.pseudonoise,
        realised: [AxisStatistics::from(&realised[0]), AxisStatistics::from(&realised[1])],
    })
}
