//! Figure 5 beyond the paper: pseudonoise standard deviation against rate cadence, 0.01 … 10, for
//! the four propagation schemes (the paper's linear interpolation and extrapolation, cubic
//! interpolation through four gyro samples, quadratic extrapolation through the last three), by
//! time-domain simulation of the 1-D model and from the closed forms (`docs/theory.md`
//! section 15); and the longest gyro interval that meets a pseudonoise budget, per scheme.
//!
//! Setup as for Figure 5 (`figure5.rs`): unit vibration, ideal gyro from phase 0, exact sensor
//! every [`SENSOR_RATIO`] gyro intervals, `--cycles` vibration periods per point; the cadences are
//! `SWEEP` log-spaced values from 0.01 to 10 without the exact resonances `k/2`, on a log–log plot
//! (the high-cadence slopes are the schemes' orders: `c²`, `c²`, `c⁴`, `c³`).

use crate::figure5::SENSOR_RATIO;
use crate::{Options, Report, plot};
use pseudonoise::analytic::{MaxInterval, incommensurate_std, longest_interval};
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, residuals};

/// Number of simulated cadences (log-spaced over three decades).
const SWEEP: usize = 46;

/// The schemes, in the order of the CSV columns.
const SCHEMES: [Propagation; 4] = Propagation::ALL;

/// The log-spaced cadences from 0.01 to 10, without the half-integers.
fn cadences() -> Vec<f64> {
    (0..SWEEP)
        .map(|i| 10f64.powf(-2.0 + 3.0 * i as f64 / (SWEEP - 1) as f64))
        .filter(|&c| {
            let twice = 2.0 * c;
            (twice - twice.round()).abs() > 1e-9 * twice
        })
        .collect()
}

/// Simulated std of one scheme at one cadence.
fn simulate(cadence: f64, mode: Propagation, cycles: f64) -> Result<f64, String> {
    let vibration = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
    let gyro = Gyro::ideal(Schedule::new(0.0, cadence).map_err(|e| format!("rate cadence: {e}"))?);
    let interval = SENSOR_RATIO * cadence;
    // Start one stencil into the gyro data (the cubic scheme needs a sample before the first
    // measurement's interval; quadratic extrapolation three samples at or before it).
    let start = 2.0 * cadence;
    let sensor = DisplacementSensor::exact(Schedule::new(start, interval).map_err(|e| e.to_string())?);
    let count = (cycles / interval).ceil().max(2.0) as u64;
    let summary =
        residuals(&vibration, &gyro, &sensor, mode, Span::first(count)).map_err(|e| e.to_string())?.summary();
    summary.std().ok_or_else(|| "no measurement".to_string())
}

/// Simulates every scheme at every cadence on the available cores, in order: one job per cadence
/// and scheme, the work of a job being its number of measurements (`∝ 1/c`), about three times
/// as much per measurement for the higher-order schemes (no incremental path).
fn sweep(cadences: &[f64], cycles: f64) -> Result<Vec<[f64; 4]>, String> {
    let jobs: Vec<(f64, Propagation)> = cadences.iter().flat_map(|&c| SCHEMES.map(|m| (c, m))).collect();
    let cost = |&(c, m): &(f64, Propagation)| if m.is_linear() { 1.0 / c } else { 3.0 / c };
    let stds = crate::pool::map(&jobs, cost, |&(c, m)| simulate(c, m, cycles))?;
    Ok(stds.chunks(SCHEMES.len()).map(|s| [s[0], s[1], s[2], s[3]]).collect())
}

/// Makes `figure5_schemes.csv`, `figure5_schemes.svg` and `figure5_schemes_budget.csv`, and
/// prints the tables.
pub fn run(options: &Options, report: &mut Report) -> Result<(), String> {
    let cs = cadences();
    let simulated = sweep(&cs, options.cycles)?;
    let analytic = |c: f64, mode| incommensurate_std(c, mode).map_err(|e| e.to_string());

    let mut header = vec!["rate_cadence".to_string()];
    for mode in SCHEMES {
        header.push(format!("{}_std", mode.name()));
        header.push(format!("{}_std_analytic", mode.name()));
    }
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = plot::Table::new(&names);
    let mut worst = 0.0_f64;
    for (&c, sims) in cs.iter().zip(&simulated) {
        let mut row = vec![plot::num(c)];
        for (&sim, mode) in sims.iter().zip(SCHEMES) {
            let a = analytic(c, mode)?;
            worst = worst.max((sim / a - 1.0).abs());
            row.push(plot::num(sim));
            row.push(plot::num(a));
        }
        table.push(row)?;
    }
    table.write_csv(&options.out.join("figure5_schemes.csv"))?;

    let labels = [
        "linear interpolation (paper)",
        "linear extrapolation (paper)",
        "cubic interpolation, 4 samples",
        "quadratic extrapolation, 3 samples",
    ];
    let mut figure = plot::LinePlot::new(
        "Figure 5 per propagation scheme (1-D model: simulated points, closed-form lines)",
        "rate cadence c = gyro interval / vibration period",
        "pseudonoise std / vibration amplitude",
    )
    .log_x()
    .log_y()
    .x_range(0.01, 10.0)
    .y_range(1e-9, 5.0);
    for (i, (mode, label)) in SCHEMES.iter().zip(labels).enumerate() {
        let fine: Vec<(f64, f64)> = (0..=3000)
            .map(|k| {
                let c = 10f64.powf(-2.0 + 3.0 * k as f64 / 3000.0);
                Ok((c, analytic(c, *mode)?))
            })
            .collect::<Result<_, String>>()?;
        let points: Vec<(f64, f64)> = cs.iter().zip(&simulated).map(|(&c, s)| (c, s[i])).collect();
        figure = figure
            .series(plot::Series::line(format!("{label}, closed form"), fine))
            .series(plot::Series::points(format!("{label}, simulated"), points));
    }
    figure.write_svg(&options.out.join("figure5_schemes.svg"))?;

    say!(
        report,
        "Figure 5 per scheme — pseudonoise std (units of the amplitude) vs rate cadence: {} cadences, \
         {} cycles each",
        cs.len(),
        options.cycles
    );
    say!(
        report,
        "{:>10}  {:>12}  {:>12}  {:>12}  {:>12}",
        "cadence",
        "linear-int",
        "linear-ext",
        "cubic-int",
        "quad-ext"
    );
    for target in [0.01, 0.03, 0.1, 0.2, 0.3, 0.5, 1.0, 3.0, 10.0] {
        let i = (0..cs.len())
            .min_by(|&a, &b| (cs[a] / target).ln().abs().total_cmp(&(cs[b] / target).ln().abs()))
            .ok_or("no cadence")?;
        let s = simulated[i];
        say!(report, "{:>10.4}  {:>12.4e}  {:>12.4e}  {:>12.4e}  {:>12.4e}", cs[i], s[0], s[1], s[2], s[3]);
    }
    say!(report, "simulated vs closed form: largest relative difference {worst:.2e}");

    // The budget question: a 15 arcsec vibration (the paper's 10–20 arcsec) at 1 Hz; the longest
    // gyro interval keeping the incommensurate pseudonoise std within each budget.
    let arcsec = std::f64::consts::PI / 648_000.0;
    let tone = Sinusoid::new(15.0 * arcsec, 1.0, 0.0).map_err(|e| e.to_string())?;
    let mut budget_table = plot::Table::new(&["budget_arcsec", "scheme", "longest_interval_s"]);
    say!(report, "longest gyro interval (s) for a 15 arcsec, 1 Hz vibration:");
    say!(
        report,
        "{:>14}  {:>12}  {:>12}  {:>12}  {:>12}",
        "budget arcsec",
        "linear-int",
        "linear-ext",
        "cubic-int",
        "quad-ext"
    );
    for budget in [0.01, 0.1, 1.0, 5.0] {
        let mut cells = Vec::new();
        for mode in SCHEMES {
            let answer = longest_interval(&tone, budget * arcsec, mode).map_err(|e| e.to_string())?;
            let text = match answer {
                MaxInterval::Limited(dt) => plot::num(dt),
                MaxInterval::Unlimited => "unlimited".to_string(),
            };
            budget_table.push(vec![plot::num(budget), mode.name().to_string(), text.clone()])?;
            cells.push(match answer {
                MaxInterval::Limited(dt) => format!("{dt:.5}"),
                MaxInterval::Unlimited => "unlimited".to_string(),
            });
        }
        say!(report, "{budget:>14}  {:>12}  {:>12}  {:>12}  {:>12}", cells[0], cells[1], cells[2], cells[3]);
    }
    budget_table.write_csv(&options.out.join("figure5_schemes_budget.csv"))?;
    say!(
        report,
        "  wrote {}, {} and {}",
        options.out.join("figure5_schemes.csv").display(),
        options.out.join("figure5_schemes.svg").display(),
        options.out.join("figure5_schemes_budget.csv").display()
    );
    Ok(())
}
