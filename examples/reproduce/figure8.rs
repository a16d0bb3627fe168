//! Figure 8: pseudonoise standard deviation at the exact rate-cadence resonance c = 0.5 as a
//! function of the vibration phase at the gyro samples, both propagation modes.
//!
//! Line: the closed form `analytic::PhaseLaw::rate(1, 2, mode).at(φ)` (docs/theory.md,
//! "Resonances", q = 2). Points: time-domain simulation of the 1-D model over `--cycles` periods,
//! gyro sample 0 at phase φ, sensor incommensurate with the gyro (the Figure 5 sensor).

use crate::figure5::SENSOR_RATIO;
use crate::{Options, Report, plot};
use pseudonoise::analytic::PhaseLaw;
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, residuals};

const CADENCE: f64 = 0.5;

/// Simulated std at gyro phase `phase_deg`.
fn simulate(phase_deg: f64, mode: Propagation, cycles: f64) -> Result<f64, String> {
    let v = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
    let start = phase_deg.to_radians() / std::f64::consts::TAU;
    let gyro = Gyro::ideal(Schedule::new(start, CADENCE).map_err(|e| e.to_string())?);
    let interval = SENSOR_RATIO * CADENCE;
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, interval).map_err(|e| e.to_string())?);
    let count = (cycles / interval).ceil() as u64;
    residuals(&v, &gyro, &sensor, mode, Span::first(count))
        .map_err(|e| e.to_string())?
        .summary()
        .std()
        .ok_or_else(|| "fewer than two measurements".to_string())
}

/// Makes `figure8.csv` and `figure8.svg`.
pub fn run(options: &Options, report: &mut Report) -> Result<(), String> {
    let modes = [Propagation::Interpolate, Propagation::Extrapolate];
    let mut laws = Vec::new();
    for mode in modes {
        laws.push(PhaseLaw::<f64>::rate(1, 2, mode).map_err(|e| e.to_string())?);
    }
    let analytic = |law: &PhaseLaw<f64>| -> Result<Vec<(f64, f64)>, String> {
        (0..=360)
            .map(|d| law.at(f64::from(d).to_radians()).map(|m| (d as f64, m.std)).map_err(|e| e.to_string()))
            .collect()
    };
    let phases: Vec<f64> = (0..=36).map(|i| i as f64 * 10.0).collect();
    let jobs: Vec<(Propagation, f64)> =
        modes.iter().flat_map(|&m| phases.iter().map(move |&p| (m, p))).collect();
    let stds = crate::pool::map(&jobs, |_| 1.0, |&(mode, p)| simulate(p, mode, options.cycles))?;
    let simulated: Vec<Vec<(f64, f64)>> =
        stds.chunks(phases.len()).map(|s| phases.iter().copied().zip(s.iter().copied()).collect()).collect();

    let mut table = plot::Table::new(&[
        "gyro_phase_deg",
        "interpolate_std_simulated",
        "interpolate_std_analytic",
        "extrapolate_std_simulated",
        "extrapolate_std_analytic",
    ]);
    let mut worst: f64 = 0.0;
    for (i, &p) in phases.iter().enumerate() {
        let a = laws
            .iter()
            .map(|l| l.at(p.to_radians()).map(|m| m.std).map_err(|e| e.to_string()))
            .collect::<Result<Vec<f64>, String>>()?;
        worst = worst.max((simulated[0][i].1 - a[0]).abs()).max((simulated[1][i].1 - a[1]).abs());
        table.push(vec![
            plot::num(p),
            plot::num(simulated[0][i].1),
            plot::num(a[0]),
            plot::num(simulated[1][i].1),
            plot::num(a[1]),
        ])?;
    }
    table.write_csv(&options.out.join("figure8.csv"))?;
    plot::LinePlot::new(
        "Figure 8: pseudonoise std at rate cadence 0.5 vs gyro phase",
        "vibration phase at the gyro samples (deg)",
        "pseudonoise std / vibration amplitude",
    )
    .x_range(0.0, 360.0)
    .series(plot::Series::line("interpolation, closed form", analytic(&laws[0])?))
    .series(plot::Series::line("extrapolation, closed form", analytic(&laws[1])?))
    .series(plot::Series::open_points("interpolation, simulated", simulated[0].clone()))
    .series(plot::Series::points("extrapolation, simulated", simulated[1].clone()))
    .write_svg(&options.out.join("figure8.svg"))?;

    say!(report, "Figure 8 — std at rate cadence 0.5 vs gyro phase ({} cycles per point)", options.cycles);
    say!(report, "{:>8}  {:>12}  {:>12}", "phase", "interpolate", "extrapolate");
    for (i, &p) in phases.iter().enumerate().step_by(3) {
        say!(report, "{:>7.0}°  {:>12.4}  {:>12.4}", p, simulated[0][i].1, simulated[1][i].1);
    }
    say!(report, "  simulated vs closed form: max |difference| {worst:.4}");
    Ok(())
}
