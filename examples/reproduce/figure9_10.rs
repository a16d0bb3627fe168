//! Figures 9 and 10: star-tracker residual std on the perturbed axis against rate cadence for the
//! paper's 3-axis simulation, through the batch least-squares estimator (Figure 9) and the
//! multiplicative EKF (Figure 10), both with interpolated rates.
//!
//! Setup (the paper's "Simulations" section, `docs/reproduction.md`):
//! - θ(t) = 15″ sin(ωt) about body x, f = π/3 Hz (period P = 3/π s), identity base attitude;
//! - two trackers × five stars from `paper_trackers` (8° field, stars within 3° of the
//!   boresight), exposures every 2 s for 3 hours (5400 exposures, 54 000 star observations);
//! - an ideal gyro with its first sample at t = 0 (vibration phase 0), cadences:
//!   - set 1: [`SET1_POINTS`] values with log10 c uniform in [−1, 1], interval c·P exactly;
//!   - set 2: c = 0.1 … 1 step 0.1 and 1.5 … 10 step 0.5, run twice: `clock`, the sampler on a
//!     [`CLOCK`] = 1 ms clock (`Schedule::on_clock`, so the interval is c·P rounded to whole
//!     milliseconds and the cadence becomes near-resonant), and `exact`, interval c·P in f64;
//! - estimators from `examples/common/estimate3.rs` (BLS attitude + bias, post-fit residuals;
//!   MEKF with default tuning, pre-update residuals from 200 s on), starting 100″ off the truth;
//!   for reference also the gyro-propagated attitude from the exact start (no estimator).
//!
//! Every point is classified against the resonances p/q, q ∈ {1, 2} (the only ones that change
//! the pseudonoise's first two moments): detuning and beat period `interval / (q·|c − p/q|)`.
//! At c = 1 and c = 0.5 on the clock the residuals are also summarised in [`WINDOW`]-second
//! windows for BLS and EKF (the paper's third observation), written to `figure10_windows.csv`,
//! `figure10_windows_c1.svg` and `figure10_windows_c05.svg`; a detuning scan next to c = 1 and
//! c = 0.5 (set `detuning-scan` in the CSV) shows over which band of beat periods each estimator
//! sees a resonance.

#[path = "../common/estimate3.rs"]
pub mod estimate3;

use crate::{Options, Report, plot};
use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::analytic::{self, Verdict, Window};
use pseudonoise::three_axis::{
    Gyro3, GyroPropagated, SingleAxisOscillation, StarTracker, paper_trackers, star_residuals,
};
use pseudonoise::three_axis::{ResidualSummary, StarResidual};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Summary};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// Oscillation amplitude, arcseconds (the paper: 10–20).
pub const AMPLITUDE_ARCSEC: f64 = 15.0;
/// Span simulated, seconds (3 hours).
pub const SPAN: f64 = 3.0 * 3600.0;
/// Star exposures every 2 s.
pub const STAR_INTERVAL: f64 = 2.0;
/// Number of set-1 cadences.
pub const SET1_POINTS: usize = 41;
/// Resolution of the realistic gyro clock, seconds.
pub const CLOCK: f64 = 1e-3;
/// Window length for the windowed statistics, seconds.
pub const WINDOW: f64 = 60.0;

/// How the gyro schedule of a point is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timing {
    /// Interval `c·P` exactly (in f64).
    Exact,
    /// Interval `c·P` rounded to the [`CLOCK`].
    Clock,
}

/// One cadence to simulate.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// `set1`, `set2-clock` or `set2-exact`.
    pub set: &'static str,
    /// The nominal cadence (gyro interval / period before any clock rounding).
    pub nominal: f64,
    /// Gyro timing.
    pub timing: Timing,
}

/// Residual statistics of one estimator at one cadence.
#[derive(Clone, Copy, Debug, Default)]
pub struct Result1 {
    /// Mean over the two trackers of the perturbed-axis std, in units of the amplitude.
    pub perturbed: f64,
    /// Largest over trackers of (other-axis std / perturbed-axis std).
    pub offaxis: f64,
    /// Residuals per tracker.
    pub count: u64,
}

/// One simulated point.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// What was simulated.
    pub case: Case,
    /// Actual cadence: gyro interval / vibration period.
    pub cadence: f64,
    /// Gyro interval, seconds.
    pub interval: f64,
    /// Nearest resonance and beat.
    pub beat: Beat,
    /// Batch least squares.
    pub bls: Result1,
    /// Multiplicative EKF.
    pub ekf: Result1,
    /// Gyro-propagated attitude from the exact start (no estimator).
    pub none: Result1,
    /// The EKF under the tunings of `figure10_tuning` (only where it [`applies`](crate::figure10_tuning::applies)).
    pub tuned: Option<[crate::figure10_tuning::Tuned; crate::figure10_tuning::TUNINGS]>,
}

/// The 1-D closed form of the pseudonoise std for interpolated rates and incommensurate
/// cadences (`analytic::incommensurate_std`, docs/theory.md), in units of the amplitude.
pub fn analytic_std(c: f64) -> f64 {
    analytic::incommensurate_std(c, Propagation::Interpolate).expect("cadences here are positive and finite")
}

/// The resonance classification of a point over the 3-hour span (`analytic::classify_schedule`).
#[derive(Clone, Copy, Debug)]
pub struct Beat {
    /// Numerator of the nearest resonance p/q with q ∈ {1, 2}.
    pub p: u64,
    /// Its denominator.
    pub q: u64,
    /// `c − p/q`.
    pub detuning: f64,
    /// `interval / (q |c − p/q|)`, seconds; infinite at zero detuning.
    pub beat_period: f64,
    /// The classifier's verdict for the 3-hour span.
    pub verdict: Verdict,
}

/// A verdict as the CSV and the table spell it.
fn verdict_name(v: Verdict) -> &'static str {
    match v {
        Verdict::None => "none",
        Verdict::Near => "near",
        Verdict::Exact => "exact",
    }
}

fn beat(vibration: &Sinusoid<f64>, schedule: &Schedule<f64>) -> Result<Beat, String> {
    let r = analytic::classify_schedule(vibration, schedule, Window::Duration(SPAN))
        .map_err(|e| e.to_string())?;
    Ok(Beat {
        p: r.nearest().p,
        q: r.nearest().q,
        detuning: r.detuning(),
        beat_period: r.beat_period().unwrap_or(f64::INFINITY),
        verdict: r.verdict(),
    })
}

/// The paper's configuration with the gyro of a [`Case`] ([`setup`]).
pub struct Setup {
    /// The vibration about body x.
    pub motion: SingleAxisOscillation<f64, Sinusoid<f64>>,
    /// The ideal gyro.
    pub gyro: Gyro3<f64>,
    /// The two trackers (exact).
    pub trackers: [StarTracker<f64, [Unit<Vector3<f64>>; 5]>; 2],
    /// Index of each tracker's perturbed focal-plane axis.
    pub perturbed: [usize; 2],
    /// Exposures over the span.
    pub exposures: u64,
}

/// The paper's configuration with the gyro of `case`.
pub fn setup(case: &Case) -> Result<Setup, String> {
    let e = |e: pseudonoise::three_axis::ThreeAxisError| e.to_string();
    let vibration = Sinusoid::new(AMPLITUDE_ARCSEC * ARCSEC, std::f64::consts::PI / 3.0, 0.0)
        .map_err(|e| e.to_string())?;
    let base = UnitQuaternion::identity();
    let axis = Vector3::x_axis();
    let motion = SingleAxisOscillation::new(base, axis.into_inner(), vibration).map_err(e)?;
    let nominal = case.nominal * vibration.period();
    let schedule = match case.timing {
        Timing::Exact => Schedule::new(0.0, nominal),
        Timing::Clock => Schedule::on_clock(0.0, nominal, CLOCK),
    }
    .map_err(|e| format!("gyro schedule: {e}"))?;
    let gyro = Gyro3::ideal(schedule).with_reference(0.0).map_err(e)?;
    let stars = Schedule::new(0.0, STAR_INTERVAL).map_err(|e| e.to_string())?;
    let trackers = paper_trackers(&base, &axis.into_inner(), stars, 8.0 * DEG, 3.0 * DEG).map_err(e)?;
    let perturbed = trackers.each_ref().map(|t| {
        let g = t.focal_plane_motion(&axis);
        if g.x.abs() > g.y.abs() { 0 } else { 1 }
    });
    let exposures = (SPAN / STAR_INTERVAL).round() as u64;
    Ok(Setup { motion, gyro, trackers, perturbed, exposures })
}

/// Perturbed-axis and off-axis statistics from per-tracker `[x, y]` summaries.
pub fn result(summaries: &[[Summary<f64>; 2]], perturbed: &[usize; 2]) -> Result<Result1, String> {
    let mut r = Result1::default();
    for (s, &p) in summaries.iter().zip(perturbed) {
        let on = s[p].std().ok_or("no residual")?;
        let off = s[1 - p].std().ok_or("no residual")?;
        r.perturbed += on / AMPLITUDE_ARCSEC / summaries.len() as f64;
        r.offaxis = r.offaxis.max(off / on);
        r.count = s[p].count();
    }
    Ok(r)
}

/// What [`simulate`] keeps of a point besides its statistics, for the windowed analysis: the
/// [`windows`] of the BLS and EKF residuals (computed as soon as the residuals are there, so
/// that the sweep does not hold them: about 17 MB per point) and the EKF's attitude time
/// constant about body x ([`ekf_time_constant`]).
struct Kept {
    bls: Vec<(f64, f64, f64)>,
    ekf: Vec<(f64, f64, f64)>,
    tau: f64,
}

/// `true` for the two points whose residuals [`windowed`] analyses: c = 1 and c = 0.5 on the
/// 1 ms clock.
fn windowed_case(case: &Case) -> bool {
    case.set == "set2-clock" && (case.nominal == 1.0 || case.nominal == 0.5)
}

/// A simulated point and what was kept of it.
type Simulated = (Point, Option<Kept>);

/// Simulates one point; with `keep`, also returns the BLS and EKF residuals and the EKF time
/// constant. The statistics are the estimators' own (`BlsSolution::statistics`, and those
/// `estimate3::ekf_stream` accumulates while the streaming filter runs: the same residuals pushed
/// in the same order as a loop over them would); residuals are kept only where [`windowed`]
/// needs them.
fn simulate(case: &Case, keep: bool) -> Result<Simulated, String> {
    let s = setup(case)?;
    let period = s.motion.vibration().period();
    let interval = s.gyro.schedule().interval();
    let cadence = interval / period;
    let data = estimate3::collect(&s.motion, &s.gyro, &s.trackers, s.exposures)?;
    let noise = estimate3::measurement_noise(0.0)?;
    let problem =
        data.simulated.problem(Propagation::Interpolate).map_err(|e| format!("estimation problem: {e}"))?;
    let start = estimate3::perturbed_start(&data.truth_at_start);
    let sol =
        estimate3::bls(noise).solve(&problem, start, Vector3::zeros()).map_err(|e| format!("bls: {e}"))?;
    let bls_stats = result(&focal_plane(&sol.statistics), &s.perturbed)?;
    // The windows right away: the residuals (8.6 MB) are not held while the EKF runs.
    let bls_windows = keep.then(|| windows(&sol.residuals, &s.perturbed));
    drop(sol);
    drop(problem);
    // The default tuning (`Mekf::run` is `run_with_axis_noise` with its one noise everywhere).
    let f = estimate3::ekf(noise);
    let mut run = estimate3::ekf_stream(&data, Propagation::Interpolate, start, &f, &[[noise; 2]; 2], keep)?;
    let ekf_windows = keep.then(|| windows(&run.residuals, &s.perturbed));
    run.residuals = Vec::new();
    let tau = ekf_time_constant(&f, run.states.last().map_or(f64::NAN, |s| s.covariance[(0, 0)]));
    let ekf_stats = result(&focal_plane(&run.statistics), &s.perturbed)?;
    let tuned = if crate::figure10_tuning::applies(case) {
        Some(crate::figure10_tuning::evaluate(&s, &data, start, 0.0, Some(&run))?)
    } else {
        None
    };
    drop(run);
    let mut none = [[Summary::new(); 2]; 2];
    for (t, n) in s.trackers.iter().zip(none.iter_mut()) {
        let est = GyroPropagated::exact(&s.motion, s.gyro, Propagation::Interpolate);
        let stream =
            star_residuals(&s.motion, t, est, Span::first(s.exposures)).map_err(|e| e.to_string())?;
        // Only the focal-plane statistics are used: push those alone (the same values in the same
        // order as `summary().focal_plane`).
        *n = stream.fold([Summary::new(); 2], |mut acc, r| {
            acc[0].push(r.residual_arcsec.x);
            acc[1].push(r.residual_arcsec.y);
            acc
        });
    }
    let point = Point {
        case: *case,
        cadence,
        interval,
        beat: beat(s.motion.vibration(), s.gyro.schedule())?,
        bls: bls_stats,
        ekf: ekf_stats,
        none: result(&none, &s.perturbed)?,
        tuned,
    };
    let kept = bls_windows.zip(ekf_windows).map(|(bls, ekf)| Kept { bls, ekf, tau });
    Ok((point, kept))
}

/// The focal-plane `[x, y]` statistics of per-tracker residual summaries, for [`result`].
pub fn focal_plane(statistics: &[ResidualSummary<f64>]) -> Vec<[Summary<f64>; 2]> {
    statistics.iter().map(|s| s.focal_plane).collect()
}

/// One job of the sweep: a Figure 9/10 case, or one cadence of `figure10_tuning`'s comparison
/// with noisy trackers (run here, so that the whole figure shares the sweep's threads).
enum Job {
    Case(Case),
    Noisy(f64),
}

/// A noisy-tracker cadence of `figure10_tuning` and its tunings' results.
pub type NoisyPoint = (f64, [crate::figure10_tuning::Tuned; crate::figure10_tuning::TUNINGS]);

/// What a [`Job`] gives (a case's result boxed: it is the larger by far).
enum Done {
    Case(Box<Simulated>),
    Noisy(NoisyPoint),
}

/// Relative work of a job, for the order the sweep starts them in (the outputs do not depend on
/// it): 54 000 observations through BLS and EKF, plus the gyro samples (`∝ 1/c`), plus three
/// more EKF runs where the tunings apply and four for the noisy-tracker cases.
fn cost(job: &Job) -> f64 {
    match job {
        Job::Case(c) => {
            let tuned = if crate::figure10_tuning::applies(c) { 1.5 } else { 0.0 };
            1.0 + tuned + 0.2 / c.nominal
        }
        Job::Noisy(c) => 3.0 + 0.2 / c,
    }
}

/// Simulates every case and the noisy-tracker cadences on all available cores
/// ([`crate::pool::map`]), the results in the order given, so the output does not depend on the
/// number of threads. The [`windowed_case`] points also keep their residuals.
fn sweep(cases: &[Case]) -> Result<(Vec<Simulated>, Vec<NoisyPoint>), String> {
    let jobs: Vec<Job> = cases
        .iter()
        .map(|c| Job::Case(*c))
        .chain(crate::figure10_tuning::NOISY_CADENCES.iter().map(|&c| Job::Noisy(c)))
        .collect();
    let done = crate::pool::map(&jobs, cost, |job| match job {
        Job::Case(c) => simulate(c, windowed_case(c)).map(|s| Done::Case(Box::new(s))),
        Job::Noisy(c) => crate::figure10_tuning::noisy(*c).map(|t| Done::Noisy((*c, t))),
    })?;
    let (mut simulated, mut noisy) = (Vec::new(), Vec::new());
    for d in done {
        match d {
            Done::Case(s) => simulated.push(*s),
            Done::Noisy(n) => noisy.push(n),
        }
    }
    Ok((simulated, noisy))
}

/// The set-2 factors: 0.1 … 1 step 0.1 and 1.5 … 10 step 0.5 (computed from integers, so 0.5
/// is exactly 0.5).
pub fn set2() -> Vec<f64> {
    (1..=10).map(|k| k as f64 / 10.0).chain((3..=20).map(|k| k as f64 / 2.0)).collect()
}

/// All cases: set 1, then set 2 on the clock, then set 2 exact.
pub fn cases() -> Vec<Case> {
    let n = SET1_POINTS;
    let set1 = (0..n).map(|i| Case {
        set: "set1",
        nominal: 10f64.powf(-1.0 + 2.0 * i as f64 / (n - 1) as f64),
        timing: Timing::Exact,
    });
    let clock = set2().into_iter().map(|c| Case { set: "set2-clock", nominal: c, timing: Timing::Clock });
    let exact = set2().into_iter().map(|c| Case { set: "set2-exact", nominal: c, timing: Timing::Exact });
    let scan = DETUNINGS.iter().flat_map(|&d| {
        [1.0, 0.5].map(|c| Case { set: "detuning-scan", nominal: c + d, timing: Timing::Exact })
    });
    set1.chain(clock).chain(exact).chain(scan).collect()
}

/// Detunings of the scan next to the resonances c = 1 (q = 1) and c = 0.5 (q = 2): beat periods
/// from about a day down to about a minute (not drawn in Figures 9 and 10).
pub const DETUNINGS: [f64; 6] = [1e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2];

/// Per window of [`WINDOW`] seconds: `(window centre, RMS, std)` of the perturbed-axis
/// residuals, mean over the two trackers, in units of the amplitude. Only full windows.
fn windows(residuals: &[StarResidual<f64>], perturbed: &[usize; 2]) -> Vec<(f64, f64, f64)> {
    let mut bins: std::collections::BTreeMap<i64, [Summary<f64>; 2]> = Default::default();
    for r in residuals {
        let k = (r.observation.time.value() / WINDOW).floor() as i64;
        let v = if perturbed[r.observation.tracker] == 0 { r.residual_arcsec.x } else { r.residual_arcsec.y };
        bins.entry(k).or_insert([Summary::new(); 2])[r.observation.tracker].push(v);
    }
    let full = 0.9 * 5.0 * WINDOW / STAR_INTERVAL;
    bins.into_iter()
        .filter(|(_, s)| s.iter().all(|s| s.count() as f64 >= full))
        .filter_map(|(k, s)| {
            let rms = 0.5 * (s[0].rms()? + s[1].rms()?) / AMPLITUDE_ARCSEC;
            let std = 0.5 * (s[0].std()? + s[1].std()?) / AMPLITUDE_ARCSEC;
            Some(((k as f64 + 0.5) * WINDOW, rms, std))
        })
        .collect()
}

/// The 1-D model at an exact resonance p/q, q ∈ {1, 2}, for the gyro phase φ (docs/theory.md):
/// `(RMS, std)` about zero and about the mean. q = 1: mean −sin φ, std 1/√2, RMS √(½ + sin²φ);
/// q = 2 (interpolation): mean 0, RMS = std = √(½ + sin²φ (1/3 − 8/Δ²)), Δ = 2πc. At a near
/// resonance the phase drifts as `φ(t) = 2π (c − p/q) t / interval` (φ = 0 at t = 0 here).
fn resonant_1d(c: f64, interval: f64, b: &Beat, t: f64) -> (f64, f64) {
    let phi = 2.0 * std::f64::consts::PI * b.detuning * t / interval;
    let s2 = phi.sin().powi(2);
    if b.q == 1 {
        ((0.5 + s2).sqrt(), 0.5f64.sqrt())
    } else {
        let d = 2.0 * std::f64::consts::PI * c;
        let v = (0.5 + s2 * (1.0 / 3.0 - 8.0 / (d * d))).max(0.0).sqrt();
        (v, v)
    }
}

/// The EKF's attitude time constant about body x, from its covariance `p_xx` (rad²) at the end
/// of the run: for an attitude driven by angle random walk σ_v (rad/√s) and observed at a rate of
/// ρ scalar measurements of variance σ_m² per second, the steady state of the Riccati equation
/// `Ṗ = σ_v² − P² ρ/σ_m²` is `P = σ_v σ_m/√ρ`, the gain `K = P ρ/σ_m²`, and the filter forgets
/// with the time constant `τ = 1/K = P/σ_v²`.
fn ekf_time_constant(f: &pseudonoise::estimation::Mekf<f64>, p_xx: f64) -> f64 {
    let arw = f.process_noise().angle_random_walk();
    p_xx / (arw * arw)
}

/// Makes `figure9.csv/svg`, `figure10.csv/svg` and the windowed files, prints tables.
pub fn run(options: &Options, report: &mut Report) -> Result<(), String> {
    let all = cases();
    let mut kept = Vec::new();
    let mut points = Vec::with_capacity(all.len());
    let (simulated, noisy) = sweep(&all)?;
    for (p, k) in simulated {
        if let Some(k) = k {
            kept.push((p, k));
        }
        points.push(p);
    }

    let mut table = plot::Table::new(&[
        "set",
        "nominal_cadence",
        "rate_cadence",
        "gyro_interval_s",
        "resonance_p",
        "resonance_q",
        "detuning",
        "beat_period_s",
        "verdict_3h",
        "analytic_std",
        "bls_std",
        "ekf_std",
        "none_std",
        "bls_offaxis_ratio",
        "ekf_offaxis_ratio",
        "none_offaxis_ratio",
        "bls_count",
        "ekf_count",
    ]);
    for p in &points {
        table.push(vec![
            p.case.set.to_string(),
            plot::num(p.case.nominal),
            plot::num(p.cadence),
            plot::num(p.interval),
            p.beat.p.to_string(),
            p.beat.q.to_string(),
            plot::num(p.beat.detuning),
            plot::num(p.beat.beat_period),
            verdict_name(p.beat.verdict).to_string(),
            plot::num(analytic_std(p.cadence)),
            plot::num(p.bls.perturbed),
            plot::num(p.ekf.perturbed),
            plot::num(p.none.perturbed),
            plot::num(p.bls.offaxis),
            plot::num(p.ekf.offaxis),
            plot::num(p.none.offaxis),
            p.bls.count.to_string(),
            p.ekf.count.to_string(),
        ])?;
    }
    // One table holds both figures' numbers; each figure gets its own copy under its name.
    table.write_csv(&options.out.join("figure9.csv"))?;
    table.write_csv(&options.out.join("figure10.csv"))?;

    let analytic: Vec<(f64, f64)> =
        (0..=400).map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / 400.0)).map(|c| (c, analytic_std(c))).collect();
    for (fig, name, pick) in [
        (
            "figure9",
            "Figure 9: BLS (attitude + bias), interpolated rates",
            (|p: &Point| p.bls.perturbed) as fn(&Point) -> f64,
        ),
        ("figure10", "Figure 10: EKF, interpolated rates, after 200 s", |p: &Point| p.ekf.perturbed),
    ] {
        let of = |set: &str| -> Vec<(f64, f64)> {
            points.iter().filter(|p| p.case.set == set).map(|p| (p.cadence, pick(p))).collect()
        };
        plot::LinePlot::new(
            format!("{name}, 3 h"),
            "rate cadence c = gyro interval / vibration period",
            "residual std on the perturbed axis / amplitude",
        )
        .log_x()
        .x_range(0.1, 10.0)
        .y_range(0.0, 1.2)
        .series(plot::Series::line("1-D analytic, interpolation (incommensurate)", analytic.clone()))
        .series(plot::Series::points("set 1: log-spaced cadences", of("set1")))
        .series(plot::Series::open_points("set 2 on a 1 ms clock (near resonance)", of("set2-clock")))
        .series(plot::Series::points("set 2 exact (c = k/10, k/2; gyro phase 0)", of("set2-exact")))
        .write_svg(&options.out.join(format!("{fig}.svg")))?;
    }

    print_tables(&points, report);
    windowed(options, &kept, report)?;
    crate::figure10_tuning::write(options, &points, &noisy, report)?;
    say!(
        report,
        "  wrote figure9.csv/svg, figure10.csv/svg, figure10_windows.csv, figure10_windows_c1.svg, \
         figure10_windows_c05.svg in {}",
        options.out.display()
    );
    Ok(())
}

fn print_tables(points: &[Point], report: &mut Report) {
    say!(
        report,
        "Figures 9 and 10 — perturbed-axis residual std / amplitude ({} cadences, 3 h, 54 000 star \
         observations each; BLS post-fit, EKF pre-update after 200 s, none = gyro-propagated from truth)",
        points.len()
    );
    let dev = |pick: fn(&Point) -> f64, set: &str| -> (f64, f64) {
        let d: Vec<f64> = points
            .iter()
            .filter(|p| p.case.set == set)
            .map(|p| (pick(p) / analytic_std(p.cadence) - 1.0).abs())
            .collect();
        let max = d.iter().copied().fold(0.0, f64::max);
        let mut s = d.clone();
        s.sort_by(f64::total_cmp);
        (s[s.len() / 2], max)
    };
    for set in ["set1", "set2-clock", "set2-exact", "detuning-scan"] {
        let (bm, bx) = dev(|p| p.bls.perturbed, set);
        let (em, ex) = dev(|p| p.ekf.perturbed, set);
        say!(
            report,
            "  {set:<11} |std/analytic − 1|: BLS median {bm:.4} max {bx:.4}; EKF median {em:.4} max {ex:.4}"
        );
    }
    say!(
        report,
        "{:>11} {:>8} {:>10} {:>5} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9}",
        "set",
        "c_nom",
        "c",
        "p/q",
        "detuning",
        "beat_s",
        "analytic",
        "BLS",
        "EKF",
        "none",
        "BLS_off",
        "EKF_off"
    );
    let listed =
        |p: &&Point| p.case.set != "set1" || (p.bls.perturbed / analytic_std(p.cadence) - 1.0).abs() > 0.02;
    say!(report, "  (set-1 points listed only where BLS is more than 2 % off the analytic curve)");
    for p in points.iter().filter(listed) {
        say!(
            report,
            "{:>13} {:>8.5} {:>10.7} {:>5} {:>10.3e} {:>10.0} {:>6} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>9.2e} {:>9.2e}",
            p.case.set,
            p.case.nominal,
            p.cadence,
            format!("{}/{}", p.beat.p, p.beat.q),
            p.beat.detuning,
            p.beat.beat_period,
            verdict_name(p.beat.verdict),
            analytic_std(p.cadence),
            p.bls.perturbed,
            p.ekf.perturbed,
            p.none.perturbed,
            p.bls.offaxis,
            p.ekf.offaxis
        );
    }
    let off: Vec<f64> = points.iter().flat_map(|p| [p.bls.offaxis, p.ekf.offaxis, p.none.offaxis]).collect();
    say!(
        report,
        "  off-axis std / perturbed std over all points and estimators: {:.2e} … {:.2e}",
        off.iter().copied().fold(f64::INFINITY, f64::min),
        off.iter().copied().fold(0.0, f64::max)
    );
}

/// The windowed statistics at c = 1 and c = 0.5 on the 1 ms clock (observation 3), from the
/// residuals the sweep kept for those points.
fn windowed(options: &Options, kept: &[(Point, Kept)], report: &mut Report) -> Result<(), String> {
    let mut table = plot::Table::new(&[
        "nominal_cadence",
        "window_centre_s",
        "bls_rms",
        "ekf_rms",
        "bls_std",
        "ekf_std",
        "resonant_1d_rms",
        "resonant_1d_std",
    ]);
    for nominal in [1.0, 0.5] {
        let (point, Kept { bls: wb, ekf: we, .. }) = kept
            .iter()
            .find(|(p, _)| p.case.set == "set2-clock" && p.case.nominal == nominal)
            .ok_or_else(|| format!("the sweep has no point at c = {nominal} on the clock"))?;
        let (c, i, b) = (point.cadence, point.interval, point.beat);
        for (x, y) in wb.iter().zip(we.iter()).filter(|(x, y)| x.0 == y.0) {
            let (rms, std) = resonant_1d(c, i, &b, x.0);
            table.push(vec![
                plot::num(nominal),
                plot::num(x.0),
                plot::num(x.1),
                plot::num(y.1),
                plot::num(x.2),
                plot::num(y.2),
                plot::num(rms),
                plot::num(std),
            ])?;
        }
        let curve = |pick: fn((f64, f64)) -> f64| -> Vec<(f64, f64)> {
            (0..=1080).map(|k| 10.0 * k as f64).map(|t| (t, pick(resonant_1d(c, i, &b, t)))).collect()
        };
        let tag = if nominal == 1.0 { "c1" } else { "c05" };
        // At q = 1 the RMS about zero shows the drifting offset −sin φ; at q = 2 the mean is 0.
        let rms = b.q == 1;
        let what = if rms { "RMS about zero" } else { "std" };
        let pick_w: fn(&(f64, f64, f64)) -> f64 = if rms { |w| w.1 } else { |w| w.2 };
        let pick_1d: fn((f64, f64)) -> f64 = if rms { |r| r.0 } else { |r| r.1 };
        let mut fig = plot::LinePlot::new(
            format!(
                "Residual {what} in {WINDOW:.0} s windows, c = {c:.7} ({nominal} on a 1 ms clock), beat {:.0} s",
                b.beat_period
            ),
            "time, s",
            format!("perturbed-axis residual {what} / amplitude"),
        )
        .x_range(0.0, SPAN)
        .y_range(0.0, 1.3)
        .series(plot::Series::line("1-D resonance at the drifting phase, no estimator", curve(pick_1d)));
        if b.q == 1 {
            fig = fig.series(plot::Series::line("1-D resonance, mean removed (1/√2)", curve(|r| r.1)));
        }
        fig.series(plot::Series::points("BLS (post-fit)", wb.iter().map(|w| (w.0, pick_w(w))).collect()))
            .series(plot::Series::open_points(
                "EKF (pre-update)",
                we.iter().map(|w| (w.0, pick_w(w))).collect(),
            ))
            .write_svg(&options.out.join(format!("figure10_windows_{tag}.svg")))?;

        let spread = |w: &[(f64, f64, f64)]| {
            let s: Summary<f64> = w.iter().map(pick_w).collect();
            (s.min().unwrap_or(f64::NAN), s.max().unwrap_or(f64::NAN), s.std().unwrap_or(f64::NAN))
        };
        let (bmin, bmax, bstd) = spread(wb);
        let (emin, emax, estd) = spread(we);
        say!(
            report,
            "  c = {c:.7} ({nominal} on the 1 ms clock), {what} in {WINDOW:.0} s windows, beat {:.0} s: \
             BLS {bmin:.3} … {bmax:.3} (spread {bstd:.3}), EKF {emin:.3} … {emax:.3} (spread {estd:.3}); \
             whole span BLS {:.4}, EKF {:.4}",
            b.beat_period,
            point.bls.perturbed,
            point.ekf.perturbed
        );
    }
    table.write_csv(&options.out.join("figure10_windows.csv"))?;
    let tau = kept
        .iter()
        .find(|(p, _)| p.case.nominal == 0.5)
        .map(|(_, k)| k.tau)
        .ok_or("the sweep has no point at c = 0.5 on the clock")?;
    say!(report, "  EKF attitude time constant about body x (P_xx / σ_v² at the end of the run): {tau:.2} s");
    Ok(())
}
