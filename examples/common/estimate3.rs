//! The paper's 3-axis configuration run through an estimator: shared by the `three_axis` example
//! (`--estimator bls|ekf`) and the `reproduce` example (Figures 9 and 10).
//!
//! The simulator's sensors are sampled into plain data (gyro samples, star observations, tracker
//! alignments), exactly as a user with telemetry would hold it, by
//! `pseudonoise::estimation::SimulatedData`, and handed to the estimators through its `Problem`. Both estimators start from the true attitude at
//! the first observation rotated by [`START_ERROR_ARCSEC`] about a fixed skew axis, and from a
//! zero gyro bias estimate (the simulated gyro has no bias).

#![allow(dead_code)] // each example uses part of it

use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::analytic::Window;
use pseudonoise::estimation::{
    Bls, EstimationError, MeasurementNoise, Mekf, MekfState, Problem, ProcessNoise, SimulatedData,
    StreamingMekf, TrackerFrame, Update, axis_noise,
};
use pseudonoise::three_axis::{
    ARCSEC_PER_RAD, AttitudeMotion, Gyro3, ResidualSummary, SingleAxisOscillation, StarResidual, StarSensor,
    StarTracker, predict_star_tracker,
};
use pseudonoise::{Propagation, Span, Time, Vibration};

/// Size of the initial attitude error given to both estimators, arcseconds.
pub const START_ERROR_ARCSEC: f64 = 100.0;

/// Which estimator forms the attitude the residuals are taken against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Batch least squares, attitude at the first observation and a constant gyro bias:
    /// post-fit residuals.
    Bls,
    /// Multiplicative EKF: pre-update residuals after its 200 s convergence window.
    Ekf,
}

impl Kind {
    /// The command-line spelling.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Bls => "bls",
            Kind::Ekf => "ekf",
        }
    }
}

/// The estimator inputs gathered from the simulator, and the truth the estimators start near.
pub struct Data {
    /// Gyro telemetry, star observations and alignments (`pseudonoise::estimation::SimulatedData`).
    pub simulated: SimulatedData<f64>,
    /// The true attitude (GCI → body) at the first observation time.
    pub truth_at_start: UnitQuaternion<f64>,
}

/// Samples `gyro` and `trackers` over the tracker exposures `0 … exposures − 1`.
///
/// Tracker `j` of the slice must have id `j` (as `paper_trackers` builds them). The gyro samples
/// run from two before the first observation to two after the last, which covers both
/// propagation modes.
pub fn collect<M, C>(
    motion: &M,
    gyro: &Gyro3<f64>,
    trackers: &[StarTracker<f64, C>],
    exposures: u64,
) -> Result<Data, String>
where
    M: AttitudeMotion<f64>,
    C: AsRef<[Unit<Vector3<f64>>]>,
{
    let first = trackers.first().ok_or("no tracker")?;
    if exposures == 0 {
        return Err("no exposure".into());
    }
    if let Some((id, t)) = trackers.iter().enumerate().find(|(id, t)| t.id() != *id) {
        return Err(format!("tracker {id} has id {}", t.id()));
    }
    let simulated = SimulatedData::from_gyro3(motion, gyro, trackers, Span::first(exposures))
        .map_err(|e| format!("estimation data: {e}"))?;
    let t_first = trackers.iter().map(|t| t.schedule().tag(0)).fold(first.schedule().tag(0), earlier);
    Ok(Data { simulated, truth_at_start: motion.attitude(t_first) })
}

fn earlier(a: Time<f64>, b: Time<f64>) -> Time<f64> {
    if a.le(b) { a } else { b }
}

/// The estimators' starting attitude: `truth` turned by [`START_ERROR_ARCSEC`] about the body
/// axis `(1, −2, 2)/3`.
pub fn perturbed_start(truth: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    UnitQuaternion::from_scaled_axis(axis * (START_ERROR_ARCSEC / ARCSEC_PER_RAD)) * truth
}

/// The measurement noise both estimators assume: the star noise when there is any, otherwise
/// the library default (1 arcsec per focal-plane angle).
pub fn measurement_noise(star_noise_arcsec: f64) -> Result<MeasurementNoise<f64>, String> {
    if star_noise_arcsec > 0.0 {
        MeasurementNoise::new(star_noise_arcsec).map_err(|e| e.to_string())
    } else {
        Ok(MeasurementNoise::default())
    }
}

/// The BLS used here: attitude and gyro bias, library defaults otherwise.
pub fn bls(noise: MeasurementNoise<f64>) -> Bls<f64> {
    Bls::new(noise).with_bias(true)
}

/// The MEKF used here: library defaults (ARW 3e-7 rad/√s, rate random walk 3e-10 rad/s^1.5,
/// initial σ 1e-3 rad and 1e-6 rad/s, 200 s convergence window, one update pass).
pub fn ekf(noise: MeasurementNoise<f64>) -> Mekf<f64> {
    Mekf::new(noise, ProcessNoise::default())
}

/// The measurement σ of an EKF tuning (`three_axis --ekf-sigma-arcsec`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sigma {
    /// The noise both estimators assume ([`measurement_noise`]): the star noise, else 1″.
    Default,
    /// This σ per focal-plane angle, arcsec, on every tracker axis.
    Fixed(f64),
    /// Per tracker axis `√(σ_sensor² + σ_pseudonoise²)`, σ_pseudonoise from the 3-axis
    /// prediction (`predict_star_tracker`, then `estimation::axis_noise`).
    Auto,
}

/// The MEKF tuning: `None` (and [`Sigma::Default`]) keep the library default of that setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfTuning {
    /// Measurement σ.
    pub sigma: Sigma,
    /// Angle random walk, rad/√s.
    pub arw: Option<f64>,
    /// Rate random walk, rad/s^{3/2}.
    pub rrw: Option<f64>,
    /// Initial attitude σ per axis, arcsec.
    pub initial_sigma_arcsec: Option<f64>,
    /// Initial bias σ per axis, rad/s.
    pub initial_bias_sigma: Option<f64>,
    /// Seconds after the first observation left out of the statistics.
    pub window_s: Option<f64>,
}

impl Default for EkfTuning {
    /// The library default in every setting: [`ekf`] with [`measurement_noise`].
    fn default() -> Self {
        Self {
            sigma: Sigma::Default,
            arw: None,
            rrw: None,
            initial_sigma_arcsec: None,
            initial_bias_sigma: None,
            window_s: None,
        }
    }
}

impl EkfTuning {
    /// The filter these settings give on top of [`ekf`]`(noise)`: only the settings given are
    /// changed, so the default tuning is [`ekf`] itself, bit for bit.
    pub fn filter(&self, noise: MeasurementNoise<f64>) -> Result<Mekf<f64>, String> {
        let mut f = ekf(noise);
        if self.arw.is_some() || self.rrw.is_some() {
            let d = ProcessNoise::<f64>::default();
            let q = ProcessNoise::new(
                self.arw.unwrap_or(d.angle_random_walk()),
                self.rrw.unwrap_or(d.rate_random_walk()),
            )
            .map_err(|e| e.to_string())?;
            f = Mekf::new(noise, q);
        }
        if self.initial_sigma_arcsec.is_some() || self.initial_bias_sigma.is_some() {
            let (a, b) = f.initial_sigmas();
            let a = self.initial_sigma_arcsec.map_or(a, |s| s / ARCSEC_PER_RAD);
            f = f.with_initial_sigmas(a, self.initial_bias_sigma.unwrap_or(b)).map_err(|e| e.to_string())?;
        }
        if let Some(w) = self.window_s {
            f = f.with_convergence_window(w).map_err(|e| e.to_string())?;
        }
        Ok(f)
    }

    /// The measurement noise per tracker and focal-plane axis `[x, y]` for `trackers` observing
    /// `motion` through `gyro` with `mode` over `span` seconds; `noise` is what
    /// [`Sigma::Default`] uses and the sensor part of [`Sigma::Auto`].
    pub fn axis_noise<V, C>(
        &self,
        noise: MeasurementNoise<f64>,
        motion: &SingleAxisOscillation<f64, V>,
        gyro: &Gyro3<f64>,
        trackers: &[StarTracker<f64, C>],
        mode: Propagation,
        span: f64,
    ) -> Result<Vec<[MeasurementNoise<f64>; 2]>, String>
    where
        V: Vibration<f64>,
        C: AsRef<[Unit<Vector3<f64>>]>,
    {
        match self.sigma {
            Sigma::Default => Ok(vec![[noise; 2]; trackers.len()]),
            Sigma::Fixed(s) => {
                let n = MeasurementNoise::new(s).map_err(|e| format!("--ekf-sigma-arcsec: {e}"))?;
                Ok(vec![[n; 2]; trackers.len()])
            }
            Sigma::Auto => trackers
                .iter()
                .map(|t| {
                    let p = predict_star_tracker(motion, gyro.schedule(), mode, Window::Duration(span), t)
                        .map_err(|e| {
                            format!("--ekf-sigma-arcsec auto: prediction for tracker {}: {e}", t.id())
                        })?;
                    axis_noise(noise, &p)
                        .map_err(|e| format!("--ekf-sigma-arcsec auto: tracker {}: {e}", t.id()))
                })
                .collect(),
        }
    }
}

/// What [`ekf_residuals`] returns.
pub struct EkfRun {
    /// Pre-update residuals at or after the convergence window, in time order per tracker.
    pub residuals: Vec<StarResidual<f64>>,
    /// Their statistics per tracker (`MekfOutput::pre_update_statistics`: the same residuals).
    pub statistics: Vec<ResidualSummary<f64>>,
    /// The post-update state at every observation time.
    pub states: Vec<MekfState<f64>>,
}

/// The EKF's residuals the statistics use: `filter` run with measurement noise `noise` per
/// tracker and axis (`Mekf::run_with_axis_noise`), and its states ([`EkfRun`]).
pub fn ekf_residuals(
    data: &Data,
    mode: Propagation,
    filter: &Mekf<f64>,
    noise: &[[MeasurementNoise<f64>; 2]],
) -> Result<EkfRun, String> {
    let problem = data.simulated.problem(mode).map_err(|e| format!("estimation problem: {e}"))?;
    ekf_run(&problem, perturbed_start(&data.truth_at_start), filter, noise)
}

/// [`ekf_residuals`] on a problem already built, from the attitude `start` and a zero bias.
pub fn ekf_run(
    problem: &Problem<'_, f64>,
    start: UnitQuaternion<f64>,
    filter: &Mekf<f64>,
    noise: &[[MeasurementNoise<f64>; 2]],
) -> Result<EkfRun, String> {
    let out = filter
        .run_with_axis_noise(problem, noise, start, Vector3::zeros())
        .map_err(|e| format!("ekf: {e}"))?;
    let from = problem.first_time().offset(filter.convergence_window());
    let residuals = out.pre_update.into_iter().filter(|r| from.le(r.observation.time)).collect();
    Ok(EkfRun { residuals, statistics: out.pre_update_statistics, states: out.states })
}

/// One estimator run: the residuals its statistics are computed from (post-fit for the BLS,
/// pre-update at or after the convergence window for the EKF), in time order per tracker.
pub fn residuals(
    kind: Kind,
    data: &Data,
    mode: Propagation,
    noise: MeasurementNoise<f64>,
) -> Result<Vec<StarResidual<f64>>, String> {
    let problem = data.simulated.problem(mode).map_err(|e| format!("estimation problem: {e}"))?;
    let start = perturbed_start(&data.truth_at_start);
    match kind {
        Kind::Bls => {
            let sol = bls(noise).solve(&problem, start, Vector3::zeros()).map_err(|e| format!("bls: {e}"))?;
            Ok(sol.residuals)
        }
        Kind::Ekf => {
            let f = ekf(noise);
            let out = f.run(&problem, start, Vector3::zeros()).map_err(|e| format!("ekf: {e}"))?;
            let from = problem.first_time().offset(f.convergence_window());
            Ok(out.pre_update.into_iter().filter(|r| from.le(r.observation.time)).collect())
        }
    }
}

/// [`ekf_run`] through the streaming filter (`StreamingMekf`) without holding every residual:
/// the filter is fed as `Mekf::run_with_axis_noise` feeds it (the observations in time order,
/// grouped by time tag, and before each group the gyro samples up to the one the mode needs),
/// so the states and statistics are the batch run's, bit for bit; the statistics of the
/// pre-update residuals at or after the convergence window are accumulated as they come, the
/// residuals themselves are kept only with `keep`, and the post-update ones not at all (the
/// batch run holds both, about 8.6 MB each for the paper's 54 000 observations).
///
/// The observations must be in time order, as `SimulatedData` builds them from trackers on
/// one schedule.
pub fn ekf_stream(
    data: &Data,
    mode: Propagation,
    start: UnitQuaternion<f64>,
    filter: &Mekf<f64>,
    noise: &[[MeasurementNoise<f64>; 2]],
    keep: bool,
) -> Result<EkfRun, String> {
    let sim = &data.simulated;
    let e = |e: EstimationError| format!("ekf: {e}");
    if noise.len() != sim.alignments().len() {
        return Err(format!("ekf: {} noises for {} trackers", noise.len(), sim.alignments().len()));
    }
    let frames = sim
        .alignments()
        .iter()
        .zip(noise)
        .map(|(a, n)| TrackerFrame::with_axis_noise(*a, *n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(e)?;
    let (gyro, obs) = (sim.gyro(), sim.observations());
    if obs.windows(2).any(|w| !w[0].time.le(w[1].time)) {
        return Err("ekf: the observations are not in time order".into());
    }
    let first = obs.first().ok_or("ekf: no observation")?.time;
    let from = first.offset(filter.convergence_window());
    // The batch run checks (and so normalises) the start once before the filter does again.
    let start = UnitQuaternion::new_normalize(start.into_inner());
    let mut f = StreamingMekf::new(filter, mode, sim.gyro_epoch(), start, Vector3::zeros()).map_err(e)?;
    let mut statistics = vec![ResidualSummary::new(); frames.len()];
    let mut residuals = Vec::new();
    let mut states = Vec::new();
    let (mut fed, mut i) = (0, 0);
    while let Some(o) = obs.get(i) {
        let t = o.time;
        let end = i + obs[i..].iter().take_while(|p| p.time.since(t) == 0.0).count();
        // Every sample at or before `t`; interpolation also needs the one after it, if any.
        let at_or_before = gyro.partition_point(|g| g.time.le(t));
        let need = if mode.interpolates() { (at_or_before + 1).min(gyro.len()) } else { at_or_before };
        while let Some(g) = gyro.get(fed).filter(|_| fed < need) {
            f.propagate(*g).map_err(e)?;
            fed += 1;
        }
        let counted = from.le(t);
        let state = f
            .update(&obs[i..end], &frames, |phase, r| {
                if counted && phase == Update::Before {
                    if let Some(s) = statistics.get_mut(r.observation.tracker) {
                        s.push(r);
                    }
                    if keep {
                        residuals.push(*r);
                    }
                }
            })
            .map_err(e)?;
        states.push(state);
        i = end;
    }
    Ok(EkfRun { residuals, statistics, states })
}
