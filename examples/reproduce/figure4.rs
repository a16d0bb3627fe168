//! Figure 4: the RMS (about zero, eq. 7's convention) of the displacement interpolated linearly
//! between two gyro samples, as a function of the phase φ0 of the first sample and the phase
//! step Δφ between them — the quantity behind the paper's low-cadence argument.
//!
//! Computed from the closed form `analytic::interpolated_rms` (docs/theory.md, "Figure 4") and
//! checked at a few grid points against a direct average of the interpolated line over 20 001
//! measurement phases.

use crate::{Options, Report, plot};
use pseudonoise::analytic::interpolated_rms;

/// Grid of the surface: φ0 ∈ [0°, 360°] and Δφ ∈ [360°, 720°], both in steps of 5°.
const STEP_DEG: f64 = 5.0;

/// The RMS of the interpolated line by brute force: the line at `n` evenly spaced phases.
fn brute_force(phi0: f64, dphi: f64, n: usize) -> f64 {
    let (a, b) = (phi0.sin(), (phi0 + dphi).sin());
    let s: f64 = (0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            let y = a + (b - a) * u;
            // trapezoid weights
            let w = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
            w * y * y
        })
        .sum();
    (s / (n - 1) as f64).sqrt()
}

/// Makes `figure4.csv` and `figure4.svg`.
pub fn run(options: &Options, report: &mut Report) -> Result<(), String> {
    let n = (360.0 / STEP_DEG) as usize + 1;
    let phi0s: Vec<f64> = (0..n).map(|i| i as f64 * STEP_DEG).collect();
    let dphis: Vec<f64> = (0..n).map(|i| 360.0 + i as f64 * STEP_DEG).collect();
    let mut table = plot::Table::new(&["phi0_deg", "delta_phi_deg", "rms_interpolated"]);
    let mut z = Vec::with_capacity(n);
    let (mut lo, mut hi) = ((f64::INFINITY, 0.0, 0.0), (f64::NEG_INFINITY, 0.0, 0.0));
    for &d in &dphis {
        let mut row = Vec::with_capacity(n);
        for &p in &phi0s {
            let r = interpolated_rms(p.to_radians(), d.to_radians()).map_err(|e| e.to_string())?;
            table.push(vec![plot::num(p), plot::num(d), plot::num(r)])?;
            if r < lo.0 {
                lo = (r, p, d);
            }
            if r > hi.0 {
                hi = (r, p, d);
            }
            row.push(r);
        }
        z.push(row);
    }
    // The closed form against the brute-force average, at a few grid points; the trapezoid rule
    // on a quadratic integrand with 20 000 panels is exact to about 1e-9.
    let mut worst: f64 = 0.0;
    for (p, d) in [(0.0, 360.0), (45.0, 400.0), (90.0, 540.0), (200.0, 650.0), (330.0, 720.0)] {
        let (p, d) = (f64::to_radians(p), f64::to_radians(d));
        let exact = interpolated_rms(p, d).map_err(|e| e.to_string())?;
        worst = worst.max((exact - brute_force(p, d, 20_001)).abs());
    }
    if worst > 1e-8 {
        return Err(format!("closed form and brute force disagree by {worst:e}"));
    }
    table.write_csv(&options.out.join("figure4.csv"))?;
    plot::HeatMap {
        title: "Figure 4: RMS of the interpolated displacement".into(),
        x_label: "phase of the first gyro sample φ0 (deg)".into(),
        y_label: "phase step between gyro samples Δφ (deg)".into(),
        z_label: "RMS / amplitude".into(),
        xs: phi0s,
        ys: dphis,
        z,
        size: (900, 640),
    }
    .write_svg(&options.out.join("figure4.svg"))?;
    say!(report, "Figure 4 — RMS about zero of the interpolated displacement, {n}×{n} grid (5° steps)");
    say!(report, "  minimum {:.4} at φ0 = {:.0}°, Δφ = {:.0}°", lo.0, lo.1, lo.2);
    say!(report, "  maximum {:.4} at φ0 = {:.0}°, Δφ = {:.0}°", hi.0, hi.1, hi.2);
    say!(report, "  closed form vs brute-force average at 5 points: max difference {worst:.1e}");
    say!(report, "  (over a whole cycle of φ0 the mean square is (2 + cos Δφ)/6: between 1/6 and 1/2)");
    Ok(())
}
