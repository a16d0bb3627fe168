//! Figure 10 under four EKF tunings (issue 14, `docs/estimation.md` "Pseudonoise-aware tuning"):
//! the perturbed-axis residual std of set-1 cadences ([`applies`]) against the 1-D closed form, and the
//! near-resonance band of the paper's third observation (the detuning scan next to c = 1).
//!
//! The points are those of `figure9_10` (the same simulated data, start and convergence window):
//! its sweep runs the three extra tunings on the cases where [`applies`] holds and hands the
//! default run over, so this module only adds three filter runs per case. Tunings ([`NAMES`]):
//! - `default`: the library's (σ = 1″, ARW 3·10⁻⁷ rad/√s, RRW 3·10⁻¹⁰ rad/s^{3/2}, initial σ
//!   10⁻³ rad and 10⁻⁶ rad/s), Figure 10 itself;
//! - `auto`: the default with the pseudonoise-aware σ per tracker axis,
//!   √(1″² + σ_pseudonoise²) from `predict_star_tracker` over the 3-hour span (`three_axis
//!   --ekf-sigma-arcsec auto`);
//! - `issue`: σ = 15″, ARW √10·10⁻⁷, RRW √10·10⁻¹⁰, initial σ 30″ and 10⁻⁷ rad/s (issue 14);
//! - `auto-arw`: the default with the pseudonoise put into the gyro model instead of the star
//!   model: ARW [`auto_arw`] = √(σ_v² + σ_pn²/Δ), σ_pn the largest predicted pseudonoise std of
//!   the trackers' axes (the same prediction as `auto`) and Δ the 2 s exposure interval, so
//!   the filter's attitude variance grows by σ_pn² between exposures (`three_axis --ekf-arw`).
//!
//! Besides the residual std, each tuning's attitude error against the truth is measured: the RMS
//! of the rotation angle between the post-update estimate and the true attitude at every
//! observation time from 200 s on, in units of the amplitude. The residual std tells how much
//! of the pseudonoise the filter leaves in its residuals; the error tells how well it knows the
//! attitude, which is what a user tunes for.

use crate::figure9_10::estimate3::{self, EkfRun, EkfTuning, Sigma};
use crate::figure9_10::{
    AMPLITUDE_ARCSEC, Case, NoisyPoint, Point, SPAN, STAR_INTERVAL, Setup, Timing, analytic_std, focal_plane,
    result, setup,
};
use crate::{Options, Report, plot};
use nalgebra::UnitQuaternion;
use pseudonoise::Propagation;
use pseudonoise::estimation::{MeasurementNoise, ProcessNoise};
use pseudonoise::three_axis::{ARCSEC_PER_RAD, AttitudeMotion};

/// Number of tunings compared.
pub const TUNINGS: usize = 4;
/// Their names, in the order of [`tunings`] (CSV column prefixes).
pub const NAMES: [&str; TUNINGS] = ["default", "auto", "issue", "auto-arw"];

/// The tunings compared (see the module docs); `pseudonoise_rad` is the largest predicted
/// pseudonoise std over the trackers' focal-plane axes, which `auto-arw` puts into the ARW.
pub fn tunings(pseudonoise_rad: f64) -> [EkfTuning; TUNINGS] {
    let issue = EkfTuning {
        sigma: Sigma::Fixed(15.0),
        arw: Some(10f64.sqrt() * 1e-7),
        rrw: Some(10f64.sqrt() * 1e-10),
        initial_sigma_arcsec: Some(30.0),
        initial_bias_sigma: Some(1e-7),
        window_s: None,
    };
    [
        EkfTuning::default(),
        EkfTuning { sigma: Sigma::Auto, ..EkfTuning::default() },
        issue,
        EkfTuning { arw: Some(auto_arw(pseudonoise_rad)), ..EkfTuning::default() },
    ]
}

/// The `auto-arw` angle random walk: the default ARW and a white-rate term that grows the
/// attitude variance by the predicted pseudonoise variance over one exposure interval,
/// `√(σ_v² + σ_pn² / Δ)`, rad/√s.
pub fn auto_arw(pseudonoise_rad: f64) -> f64 {
    let d = ProcessNoise::<f64>::default().angle_random_walk();
    (d * d + pseudonoise_rad * pseudonoise_rad / STAR_INTERVAL).sqrt()
}

/// `true` for the cases compared here: every other cadence of set 1 (the log-spaced Figure 10
/// cadences, log10 c = −1, −0.9, …, 1: 21 of 41, c = 0.1, 1 and 10 among them, which keeps the
/// extra runs to about a second of CPU time) and the detuning scan next to c = 1.
pub fn applies(case: &Case) -> bool {
    let step = ((case.nominal.log10() + 1.0) * 20.0).round();
    (case.set == "set1" && step.rem_euclid(2.0) == 0.0)
        || (case.set == "detuning-scan" && case.nominal > 0.75)
}

/// One tuning at one cadence.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tuned {
    /// Mean over the two trackers of the perturbed-axis pre-update residual std / amplitude.
    pub perturbed: f64,
    /// RMS attitude error of the post-update estimate against the truth / amplitude.
    pub error: f64,
    /// The error the filter claims for the same estimates: RMS of `√(tr P_θθ)` / amplitude.
    pub claimed: f64,
    /// Mean over the two trackers of the σ assumed on the perturbed axis, arcsec.
    pub sigma_arcsec: f64,
}

/// Runs the tunings on one case's data from the attitude `initial` (`estimate3::ekf_stream`),
/// the data simulated with trackers of `star_noise_arcsec` white noise; `default`, when given,
/// is the default tuning's run (statistics of the pre-update residuals after the window, and
/// states) from `figure9_10`, which is then not run again.
pub fn evaluate(
    setup: &Setup,
    data: &estimate3::Data,
    initial: UnitQuaternion<f64>,
    star_noise_arcsec: f64,
    default: Option<&EkfRun>,
) -> Result<[Tuned; TUNINGS], String> {
    let Setup { motion, gyro, trackers, perturbed, .. } = setup;
    let noise = estimate3::measurement_noise(star_noise_arcsec)?;
    let mut out = [Tuned::default(); TUNINGS];
    // The prediction, once per case: the `auto` σ and the `auto-arw` ARW both come from it.
    let auto = EkfTuning { sigma: Sigma::Auto, ..EkfTuning::default() };
    let auto_noises = auto.axis_noise(noise, motion, gyro, trackers, Propagation::Interpolate, SPAN)?;
    let pn = auto_noises.iter().flatten().map(MeasurementNoise::pseudonoise_rad).fold(0.0, f64::max);
    for (slot, tuning) in out.iter_mut().zip(tunings(pn)) {
        let filter = tuning.filter(noise)?;
        let noises = match tuning.sigma {
            Sigma::Auto => auto_noises.clone(),
            _ => tuning.axis_noise(noise, motion, gyro, trackers, Propagation::Interpolate, SPAN)?,
        };
        let own;
        let run = match default {
            Some(run) if tuning == EkfTuning::default() => run,
            _ => {
                own =
                    estimate3::ekf_stream(data, Propagation::Interpolate, initial, &filter, &noises, false)?;
                &own
            }
        };
        let states = &run.states;
        let start = states.first().map(|s| s.time).ok_or("the EKF made no update")?;
        let after = start.offset(filter.convergence_window());
        let (mut sum, mut claimed) = (0.0, 0.0);
        let mut n = 0usize;
        for s in states.iter().filter(|s| after.le(s.time)) {
            let e = (s.attitude * motion.attitude(s.time).inverse()).angle() * ARCSEC_PER_RAD;
            sum += e * e;
            claimed +=
                (s.covariance[(0, 0)] + s.covariance[(1, 1)] + s.covariance[(2, 2)]) * ARCSEC_PER_RAD.powi(2);
            n += 1;
        }
        *slot = Tuned {
            perturbed: result(&focal_plane(&run.statistics), perturbed)?.perturbed,
            error: (sum / n.max(1) as f64).sqrt() / AMPLITUDE_ARCSEC,
            claimed: (claimed / n.max(1) as f64).sqrt() / AMPLITUDE_ARCSEC,
            sigma_arcsec: sigma_on(&noises, perturbed),
        };
    }
    Ok(out)
}

/// White star-tracker noise of the noisy-tracker comparison, arcsec per focal-plane axis.
pub const NOISY_ARCSEC: f64 = 5.0;
/// Its cadences (interval c·P exactly, non-resonant).
pub const NOISY_CADENCES: [f64; 3] = [0.37, 1.53, 3.3];

/// The tunings at one of the [`NOISY_CADENCES`] with trackers of [`NOISY_ARCSEC`] noise (seed 1):
/// the default then assumes σ = 5″ (the star noise, as `three_axis` does), `auto` √(5² + σ_pn²).
/// `figure9_10`'s sweep runs these next to its own cases.
pub fn noisy(c: f64) -> Result<[Tuned; TUNINGS], String> {
    let mut s = setup(&Case { set: "noisy", nominal: c, timing: Timing::Exact })?;
    for t in s.trackers.iter_mut() {
        *t = (*t).with_noise_arcsec(NOISY_ARCSEC, 1).map_err(|e| e.to_string())?;
    }
    let data = estimate3::collect(&s.motion, &s.gyro, &s.trackers, s.exposures)?;
    evaluate(&s, &data, estimate3::perturbed_start(&data.truth_at_start), NOISY_ARCSEC, None)
}

/// Mean over trackers of the σ (arcsec) on each tracker's perturbed axis.
fn sigma_on(noises: &[[MeasurementNoise<f64>; 2]], perturbed: &[usize; 2]) -> f64 {
    noises.iter().zip(perturbed).map(|(n, &p)| n[p].sigma_arcsec()).sum::<f64>() / noises.len() as f64
}

/// Median and maximum of `values` (`NaN` for none).
fn median_max(mut values: Vec<f64>) -> (f64, f64) {
    values.sort_by(f64::total_cmp);
    let max = values.last().copied().unwrap_or(f64::NAN);
    (values.get(values.len() / 2).copied().unwrap_or(f64::NAN), max)
}

/// Writes `figure10_tuning.csv`, `figure10_tuning.svg` (set 1) and
/// `figure10_tuning_detuning.svg` (the scan next to c = 1), prints the comparison.
pub fn write(
    options: &Options,
    points: &[Point],
    noisy: &[NoisyPoint],
    report: &mut Report,
) -> Result<(), String> {
    let tuned: Vec<(&Point, &[Tuned; TUNINGS])> =
        points.iter().filter_map(|p| p.tuned.as_ref().map(|t| (p, t))).collect();
    let mut header =
        vec!["set", "rate_cadence", "detuning", "beat_period_s", "analytic_std", "bls_std", "none_std"];
    let columns: Vec<String> = NAMES
        .iter()
        .flat_map(|n| {
            [
                format!("{n}_std"),
                format!("{n}_error_rms"),
                format!("{n}_claimed_rms"),
                format!("{n}_sigma_arcsec"),
            ]
        })
        .collect();
    header.extend(columns.iter().map(String::as_str));
    let mut table = plot::Table::new(&header);
    for (p, t) in &tuned {
        let mut row = vec![
            p.case.set.to_string(),
            plot::num(p.cadence),
            plot::num(p.beat.detuning),
            plot::num(p.beat.beat_period),
            plot::num(analytic_std(p.cadence)),
            plot::num(p.bls.perturbed),
            plot::num(p.none.perturbed),
        ];
        for x in t.iter() {
            row.extend([
                plot::num(x.perturbed),
                plot::num(x.error),
                plot::num(x.claimed),
                plot::num(x.sigma_arcsec),
            ]);
        }
        table.push(row)?;
    }

    let set1: Vec<_> = tuned.iter().filter(|(p, _)| p.case.set == "set1").collect();
    let scan: Vec<_> = tuned.iter().filter(|(p, _)| p.case.set == "detuning-scan").collect();
    let analytic: Vec<(f64, f64)> =
        (0..=400).map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / 400.0)).map(|c| (c, analytic_std(c))).collect();
    let mut fig = plot::LinePlot::new(
        "Figure 10 under four EKF tunings: set 1, interpolated rates, 3 h, after 200 s",
        "rate cadence c = gyro interval / vibration period",
        "pre-update residual std on the perturbed axis / amplitude",
    )
    .log_x()
    .x_range(0.1, 10.0)
    .y_range(0.0, 1.2)
    .series(plot::Series::line("1-D analytic, interpolation (incommensurate)", analytic));
    for (i, name) in NAMES.iter().enumerate() {
        let pts = set1.iter().map(|(p, t)| (p.cadence, t[i].perturbed)).collect();
        fig = fig.series(if i == 0 {
            plot::Series::points(format!("EKF, {name} tuning"), pts)
        } else {
            plot::Series::open_points(format!("EKF, {name} tuning"), pts)
        });
    }
    fig.write_svg(&options.out.join("figure10_tuning.svg"))?;

    let mut fig = plot::LinePlot::new(
        "Near resonance (c = 1 + δ, exact intervals, 3 h): residual std by tuning",
        "detuning δ = c − 1",
        "pre-update residual std on the perturbed axis / amplitude",
    )
    .log_x()
    .x_range(5e-6, 2e-2)
    .y_range(0.3, 1.1)
    .series(plot::Series::line(
        "BLS (post-fit)",
        scan.iter().map(|(p, _)| (p.beat.detuning, p.bls.perturbed)).collect(),
    ));
    for (i, name) in NAMES.iter().enumerate() {
        let pts = scan.iter().map(|(p, t)| (p.beat.detuning, t[i].perturbed)).collect();
        fig = fig.series(plot::Series::line(format!("EKF, {name} tuning"), pts));
    }
    fig.write_svg(&options.out.join("figure10_tuning_detuning.svg"))?;

    say!(
        report,
        "Figure 10 tunings — set 1 ({} cadences): |EKF std / analytic − 1| median / max; attitude error RMS / A \
         median / max; error / claimed σ median; residual std / assumed σ median; σ on the perturbed axis \
         (mean over trackers, arcsec) min … max",
        set1.len()
    );
    for (i, name) in NAMES.iter().enumerate() {
        let (dm, dx) = median_max(
            set1.iter().map(|(p, t)| (t[i].perturbed / analytic_std(p.cadence) - 1.0).abs()).collect(),
        );
        let (em, ex) = median_max(set1.iter().map(|(_, t)| t[i].error).collect());
        let (cm, _) = median_max(set1.iter().map(|(_, t)| t[i].error / t[i].claimed).collect());
        let (nm, _) = median_max(
            set1.iter().map(|(_, t)| t[i].perturbed * AMPLITUDE_ARCSEC / t[i].sigma_arcsec).collect(),
        );
        let s: pseudonoise::Summary<f64> = set1.iter().map(|(_, t)| t[i].sigma_arcsec).collect();
        say!(
            report,
            "  {name:<10} std {dm:.4} / {dx:.4}   error {em:.4} / {ex:.4}   error/claimed {cm:.2}   \
             residual/σ {nm:.2}   σ {:.2} … {:.2}",
            s.min().unwrap_or(f64::NAN),
            s.max().unwrap_or(f64::NAN)
        );
    }
    say!(report, "  detuning scan next to c = 1: residual std / A (attitude error RMS / A)");
    say!(report, "  {:>8} {:>8} {:>7} {}", "δ", "beat_s", "BLS", NAMES.map(|n| format!("{n:>17}")).join(""));
    for (p, t) in &scan {
        let cells: String = t.iter().map(|x| format!("{:>8.4} ({:.4})", x.perturbed, x.error)).collect();
        say!(
            report,
            "  {:>8.0e} {:>8.0} {:>7.4} {cells}",
            p.beat.detuning,
            p.beat.beat_period,
            p.bls.perturbed
        );
    }
    say!(
        report,
        "  trackers with {NOISY_ARCSEC}″ white noise: residual std / A (attitude error RMS / A, error / claimed σ)"
    );
    for (c, t) in noisy {
        let cells: String = t
            .iter()
            .map(|x| format!("{:>8.4} ({:.4}, {:.2})", x.perturbed, x.error, x.error / x.claimed))
            .collect();
        say!(report, "  c = {c:<5} {cells}");
        let mut row = vec![
            "noisy-5arcsec".to_string(),
            plot::num(*c),
            String::new(),
            String::new(),
            plot::num(analytic_std(*c)),
            String::new(),
            String::new(),
        ];
        for x in t.iter() {
            row.extend([
                plot::num(x.perturbed),
                plot::num(x.error),
                plot::num(x.claimed),
                plot::num(x.sigma_arcsec),
            ]);
        }
        table.push(row)?;
    }
    table.write_csv(&options.out.join("figure10_tuning.csv"))?;
    say!(
        report,
        "  wrote figure10_tuning.csv/svg, figure10_tuning_detuning.svg in {}",
        options.out.display()
    );
    Ok(())
}
