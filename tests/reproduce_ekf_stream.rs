//! `examples/common/estimate3.rs::ekf_stream`, the EKF run of the `reproduce` example (the
//! streaming MEKF fed observation group by observation group, without the residual vectors),
//! against the library's batch run `Mekf::run_with_axis_noise` on the same data: the two are
//! separate code paths (the batch run walks the `Problem`'s epochs and gyro brackets, the
//! example finds its own groups and gyro samples), and the example's figures rely on them giving
//! the same numbers, so states, statistics and kept residuals must agree bit for bit.

#[path = "../examples/common/estimate3.rs"]
mod estimate3;

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::estimation::{MeasurementNoise, Mekf, ProcessNoise};
use pseudonoise::three_axis::{Gyro3, SingleAxisOscillation, paper_trackers};
use pseudonoise::{Propagation, Schedule, Sinusoid};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The paper's configuration (15″ at π/3 Hz about body x, two trackers × five stars every 2 s)
/// over `exposures` exposures, with an ideal gyro at rate cadence `c` (on a 1 ms clock when
/// `clock`), optionally with star noise.
fn data(c: f64, clock: bool, star_noise_arcsec: f64, exposures: u64) -> estimate3::Data {
    let vibration = Sinusoid::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap();
    let base = UnitQuaternion::identity();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vibration).unwrap();
    let interval = c * vibration.period();
    let schedule =
        if clock { Schedule::on_clock(0.0, interval, 1e-3) } else { Schedule::new(0.0, interval) }.unwrap();
    let gyro = Gyro3::ideal(schedule).with_reference(0.0).unwrap();
    let stars = Schedule::new(0.0, 2.0).unwrap();
    let mut trackers = paper_trackers(&base, &Vector3::x(), stars, 8.0 * DEG, 3.0 * DEG).unwrap();
    if star_noise_arcsec > 0.0 {
        for t in trackers.iter_mut() {
            *t = (*t).with_noise_arcsec(star_noise_arcsec, 1).unwrap();
        }
    }
    estimate3::collect(&motion, &gyro, &trackers, exposures).unwrap()
}

#[test]
fn ekf_stream_is_the_batch_run_bit_for_bit() {
    let one = MeasurementNoise::new(1.0).unwrap();
    let default = estimate3::ekf(one);
    // A tuning away from the defaults and a σ per tracker axis, as `figure10_tuning` uses.
    let tuned = Mekf::new(one, ProcessNoise::new(10f64.sqrt() * 1e-7, 10f64.sqrt() * 1e-10).unwrap())
        .with_initial_sigmas(30.0 * ARCSEC, 1e-7)
        .unwrap();
    let axis = [[MeasurementNoise::new(1.5).unwrap(), one], [one, MeasurementNoise::new(15.0).unwrap()]];
    // 300 exposures (600 s, past the 200 s window); cadences below and above 1, one on the
    // clock (near resonance), one with noisy trackers; both straight-line modes.
    for (c, clock, star_noise) in [(0.37, false, 0.0), (1.0, true, 0.0), (3.3, false, 5.0)] {
        let d = data(c, clock, star_noise, 300);
        let start = estimate3::perturbed_start(&d.truth_at_start);
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            let problem = d.simulated.problem(mode).unwrap();
            for (filter, noise) in [(&default, [[one; 2]; 2]), (&tuned, axis)] {
                let batch = filter.run_with_axis_noise(&problem, &noise, start, Vector3::zeros()).unwrap();
                let stream = estimate3::ekf_stream(&d, mode, start, filter, &noise, true).unwrap();
                let case = format!("c = {c}, clock {clock}, noise {star_noise}, {mode:?}");
                assert_eq!(stream.states, batch.states, "{case}: states");
                assert_eq!(stream.statistics, batch.pre_update_statistics, "{case}: statistics");
                let from = problem.first_time().offset(filter.convergence_window());
                let kept: Vec<_> =
                    batch.pre_update.into_iter().filter(|r| from.le(r.observation.time)).collect();
                // Exposures at 200, 202, …, 598 s: 200 of them, ten stars each.
                assert_eq!(kept.len(), 2000, "{case}: residuals after the window");
                assert_eq!(stream.residuals, kept, "{case}: residuals");
                // Without `keep`, the same statistics and no residuals.
                let lean = estimate3::ekf_stream(&d, mode, start, filter, &noise, false).unwrap();
                assert!(lean.residuals.is_empty());
                assert_eq!(lean.statistics, stream.statistics, "{case}: statistics without keep");
            }
        }
    }
}

#[test]
fn ekf_stream_refuses_a_wrong_noise_count() {
    let d = data(0.37, false, 0.0, 20);
    let one = MeasurementNoise::new(1.0).unwrap();
    let start = estimate3::perturbed_start(&d.truth_at_start);
    let err =
        estimate3::ekf_stream(&d, Propagation::Interpolate, start, &estimate3::ekf(one), &[[one; 2]], false)
            .err()
            .unwrap();
    assert!(err.contains("1 noises for 2 trackers"), "{err}");
}
