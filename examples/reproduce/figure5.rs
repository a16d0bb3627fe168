//! Figure 5: pseudonoise standard deviation against rate cadence, 0.1 … 10, for interpolated and
//! extrapolated gyro data, by time-domain simulation of the 1-D model.
//!
//! Setup (time in vibration periods, the paper's unit vibration θ = sin 2πt):
//! - rate cadences: `--points` log-spaced values from 0.1 to 10, plus 0.57 (the paper's
//!   extrapolation peak), leaving out the exact resonances `c = k/2`; those twenty are simulated
//!   separately, with the first gyro sample at phase 0, and drawn as markers;
//! - gyro: ideal, samples at `t = k·c` for every integer `k` (phase 0 at `k = 0`);
//! - sensor: exact, interval [`SENSOR_RATIO`] times the gyro interval (about 16 measurements per
//!   gyro interval), first measurement at `t = 0`, as many measurements as span `--cycles`
//!   vibration periods.

use crate::{Options, Report, plot};
use pseudonoise::analytic::incommensurate_std;
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Statistics, residuals};

/// Sensor interval / gyro interval: `(√5 − 1)/20 ≈ 0.0618`, about 16 measurements per gyro
/// interval, so the sensor cadence is `0.0618·c`.
///
/// The pseudonoise of a measurement depends on the gyro phase and on the measurement's position
/// `u` inside its gyro interval. An irrational ratio makes the sensor incommensurate with the gyro
/// at every rate cadence, and this one (a tenth of the golden ratio's reciprocal, whose continued
/// fraction has the smallest possible terms) spreads the positions `u` over the interval as evenly
/// as any uniformly spaced sequence can. A *fixed* sensor cadence would not do: wherever the rate
/// cadence comes close to a small multiple of it (for 0.0618: c ≈ 0.124, 0.185, 0.247, 0.309, …)
/// the measurements would sit at only a few positions inside each gyro interval and the curve
/// would show spikes that are sensor–gyro resonances, not features of Figure 5.
pub const SENSOR_RATIO: f64 = 0.061_803_398_874_989_485;

/// The statistics of one rate cadence, for both propagation modes.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// Rate cadence `c` (gyro interval / vibration period).
    pub cadence: f64,
    /// Interpolated (post-processing, BLS) pseudonoise statistics.
    pub interpolate: Statistics<f64>,
    /// Extrapolated (real-time, EKF) pseudonoise statistics.
    pub extrapolate: Statistics<f64>,
}

/// Simulates one rate cadence over `cycles` vibration periods.
pub fn simulate(cadence: f64, cycles: f64) -> Result<Point, String> {
    let vibration = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
    let gyro = Gyro::ideal(Schedule::new(0.0, cadence).map_err(|e| format!("rate cadence: {e}"))?);
    let interval = SENSOR_RATIO * cadence;
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, interval).map_err(|e| e.to_string())?);
    let count = (cycles / interval).ceil().max(2.0) as u64;
    let stats = |mode| -> Result<Statistics<f64>, String> {
        residuals(&vibration, &gyro, &sensor, mode, Span::first(count))
            .map_err(|e| e.to_string())?
            .summary()
            .statistics()
            .ok_or_else(|| "no measurement".to_string())
    };
    Ok(Point {
        cadence,
        interpolate: stats(Propagation::Interpolate)?,
        extrapolate: stats(Propagation::Extrapolate)?,
    })
}

/// `true` when `2c` is a whole number: an exact rate-cadence resonance.
fn is_half_integer(c: f64) -> bool {
    let twice = 2.0 * c;
    (twice - twice.round()).abs() <= 1e-12 * twice
}

/// The log-spaced sweep cadences (without the exact resonances) plus the paper's 0.57.
pub fn sweep_cadences(points: usize) -> Vec<f64> {
    let n = points.max(2);
    let mut c: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / (n - 1) as f64))
        .chain([0.57])
        .filter(|&c| !is_half_integer(c))
        .collect();
    c.sort_by(f64::total_cmp);
    c.dedup();
    c
}

/// The exact resonances `c = k/2`, `k = 1 … 20`.
pub fn resonant_cadences() -> Vec<f64> {
    (1..=20).map(|k| k as f64 / 2.0).collect()
}

/// Smallest and largest std of the points with cadence in `[lo, hi]`.
fn range_of(points: &[Point], lo: f64, hi: f64, pick: fn(&Point) -> f64) -> (f64, f64) {
    points
        .iter()
        .filter(|p| p.cadence >= lo && p.cadence <= hi)
        .map(pick)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)))
}

/// The point whose cadence is nearest `c` (in ratio).
fn nearest(points: &[Point], c: f64) -> &Point {
    points
        .iter()
        .min_by(|a, b| (a.cadence / c).ln().abs().total_cmp(&(b.cadence / c).ln().abs()))
        .expect("the sweep has at least two points")
}

/// Makes `figure5.csv` and `figure5.svg` and prints the table and the curve's features.
pub fn run(options: &Options, report: &mut Report) -> Result<(), String> {
    // One sweep over both sets; a point's work is proportional to its number of measurements,
    // `cycles / (SENSOR_RATIO · c)`.
    let smooth_cadences = sweep_cadences(options.points);
    let all: Vec<f64> = smooth_cadences.iter().chain(&resonant_cadences()).copied().collect();
    let mut smooth = crate::pool::map(&all, |&c| 1.0 / c, |&c| simulate(c, options.cycles))?;
    let resonant = smooth.split_off(smooth_cadences.len());
    let total: u64 = smooth.iter().chain(&resonant).map(|p| 2 * p.interpolate.count).sum();

    let mut table = plot::Table::new(&[
        "set",
        "rate_cadence",
        "interpolate_std",
        "extrapolate_std",
        "interpolate_mean",
        "extrapolate_mean",
        "measurements",
        "interpolate_std_analytic",
        "extrapolate_std_analytic",
    ]);
    let analytic = |c: f64, mode| incommensurate_std(c, mode).map_err(|e| e.to_string());
    for (set, points) in [("sweep", &smooth), ("resonant", &resonant)] {
        for p in points.iter() {
            table.push(vec![
                set.to_string(),
                plot::num(p.cadence),
                plot::num(p.interpolate.std),
                plot::num(p.extrapolate.std),
                plot::num(p.interpolate.mean),
                plot::num(p.extrapolate.mean),
                p.interpolate.count.to_string(),
                plot::num(analytic(p.cadence, Propagation::Interpolate)?),
                plot::num(analytic(p.cadence, Propagation::Extrapolate)?),
            ])?;
        }
    }
    table.write_csv(&options.out.join("figure5.csv"))?;

    let curve = |pts: &[Point], pick: fn(&Point) -> f64| pts.iter().map(|p| (p.cadence, pick(p))).collect();
    let interp = |p: &Point| p.interpolate.std;
    let extrap = |p: &Point| p.extrapolate.std;
    // The closed form on a fine log grid (docs/theory.md, "Incommensurate cadences").
    let fine = |mode| -> Result<Vec<(f64, f64)>, String> {
        (0..=2000)
            .map(|i| {
                let c = 10f64.powf(-1.0 + 2.0 * i as f64 / 2000.0);
                Ok((c, analytic(c, mode)?))
            })
            .collect()
    };
    let mut worst = (0.0_f64, 0.0_f64);
    let mut deviations = Vec::with_capacity(2 * smooth.len());
    for p in &smooth {
        for (sim, mode) in
            [(p.interpolate.std, Propagation::Interpolate), (p.extrapolate.std, Propagation::Extrapolate)]
        {
            let d = (sim - analytic(p.cadence, mode)?).abs();
            deviations.push(d);
            if d > worst.0 {
                worst = (d, p.cadence);
            }
        }
    }
    deviations.sort_by(f64::total_cmp);
    let median = deviations[deviations.len() / 2];
    let figure = plot::LinePlot::new(
        "Figure 5: pseudonoise vs rate cadence (1-D model: simulated points, closed-form lines)",
        "rate cadence c = gyro interval / vibration period",
        "pseudonoise std / vibration amplitude",
    )
    .log_x()
    .x_range(0.1, 10.0)
    .y_range(0.0, 2.0)
    .series(plot::Series::line("interpolation, closed form", fine(Propagation::Interpolate)?))
    .series(plot::Series::line("extrapolation, closed form", fine(Propagation::Extrapolate)?))
    .series(plot::Series::points("interpolation (post-processing, BLS), simulated", curve(&smooth, interp)))
    .series(plot::Series::points("extrapolation (real time, EKF), simulated", curve(&smooth, extrap)))
    .series(plot::Series::open_points("interpolation, c = k/2, gyro phase 0", curve(&resonant, interp)))
    .series(plot::Series::points("extrapolation, c = k/2, gyro phase 0", curve(&resonant, extrap)));
    figure.write_svg(&options.out.join("figure5.svg"))?;

    say!(
        report,
        "Figure 5 — pseudonoise std (units of the amplitude) vs rate cadence: {} cadences, {} cycles \
         each, sensor interval {SENSOR_RATIO:.6} × gyro interval, {total} residuals",
        smooth.len() + resonant.len(),
        options.cycles
    );
    say!(report, "{:>10}  {:>12}  {:>12}", "cadence", "interpolate", "extrapolate");
    for target in [0.1, 0.2, 0.3, 0.4, 0.57, 0.7, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 5.0, 7.5, 10.0] {
        let p = nearest(&smooth, target);
        say!(report, "{:>10.4}  {:>12.4}  {:>12.4}", p.cadence, p.interpolate.std, p.extrapolate.std);
    }
    let (peak_c, peak) = smooth
        .iter()
        .map(|p| (p.cadence, p.extrapolate.std))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the sweep has points");
    let (ilo, ihi) = range_of(&smooth, 1.0, 10.0, interp);
    let (elo, ehi) = range_of(&smooth, 1.0, 10.0, extrap);
    let below = smooth.iter().rfind(|p| p.cadence < 1.0).expect("cadences below 1");
    let above = smooth.iter().find(|p| p.cadence > 1.0).expect("cadences above 1");
    let (rlo, rhi) = resonant
        .iter()
        .flat_map(|p| [p.interpolate.std, p.extrapolate.std])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    say!(
        report,
        "simulated vs closed form over the sweep: median |difference| {median:.4}, largest {:.4} at c = {:.4}",
        worst.0,
        worst.1
    );
    say!(report, "features (paper's values in brackets):");
    say!(
        report,
        "  interpolation next to c = 1: {:.4} at c = {:.4}, {:.4} at c = {:.4}   [1]",
        below.interpolate.std,
        below.cadence,
        above.interpolate.std,
        above.cadence
    );
    say!(report, "  interpolation for 1 < c ≤ 10: between {ilo:.4} and {ihi:.4}   [≈0.8 and 1]");
    say!(report, "  extrapolation peak: {peak:.4} at c = {peak_c:.4}   [≈1.82 at 0.57]");
    say!(report, "  extrapolation for 1 < c ≤ 10: between {elo:.4} and {ehi:.4}   [1 and ≈1.7]");
    say!(
        report,
        "  exact resonances c = k/2 (gyro phase 0), both modes: {rlo:.4} … {rhi:.4}   [1/√2 = 0.7071]"
    );
    say!(
        report,
        "  wrote {} and {}",
        options.out.join("figure5.csv").display(),
        options.out.join("figure5.svg").display()
    );
    Ok(())
}
