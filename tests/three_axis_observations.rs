//! The paper's three observations on its 3-axis runs (issue 5, `docs/reproduction.md`), checked
//! on the paper's configuration through the library: 15″ at π/3 Hz about body x, `paper_trackers`
//! (8° field, 3° spread), exposures every 2 s for 3 hours, an ideal gyro with its first sample at
//! phase 0, BLS (attitude + bias, post-fit residuals) and MEKF (default tuning, pre-update
//! residuals after 200 s), interpolated rates, both started 100″ off the truth.

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::analytic::{self, Verdict, Window, classify_schedule};
use pseudonoise::estimation::{
    Bls, Estimator, MeasurementNoise, Mekf, Problem, ProcessNoise, residual_statistics,
};
use pseudonoise::three_axis::{AttitudeMotion, Gyro3, SingleAxisOscillation, paper_trackers};
use pseudonoise::three_axis::{ResidualSummary, StarSensor};
use pseudonoise::{Propagation, Schedule, Sinusoid, Time};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
const AMPLITUDE_ARCSEC: f64 = 15.0;
const SPAN: f64 = 3.0 * 3600.0;
const EXPOSURES: i64 = 5400;

fn vibration() -> Sinusoid<f64> {
    Sinusoid::new(AMPLITUDE_ARCSEC * ARCSEC, std::f64::consts::PI / 3.0, 0.0).unwrap()
}

/// Residual statistics per tracker (BLS, EKF) and each tracker's catalog directions in its own
/// frame at the base attitude.
type Runs = (Vec<ResidualSummary<f64>>, Vec<ResidualSummary<f64>>, Vec<Vec<Vector3<f64>>>);

/// The BLS and EKF statistics for a gyro on `schedule`, and the catalogs.
fn run(schedule: Schedule<f64>) -> Runs {
    let base = UnitQuaternion::identity();
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vibration()).unwrap();
    let gyro = Gyro3::ideal(schedule).with_reference(0.0).unwrap();
    let trackers =
        paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * DEG, 3.0 * DEG).unwrap();
    let last = (SPAN / schedule.interval()).ceil() as i64 + 1;
    let samples: Vec<_> = (-1..=last).map(|k| gyro.relative_sample(&motion, k)).collect();
    let mut observations = Vec::new();
    for j in 0..EXPOSURES {
        for t in &trackers {
            observations.extend(t.observations(&t.expose(&motion, j)));
        }
    }
    let alignments: Vec<_> = trackers.iter().map(|t| *t.alignment()).collect();
    let problem = Problem::new(&samples, &observations, &alignments, Propagation::Interpolate)
        .unwrap()
        .with_gyro_epoch(Time::new(0.0))
        .unwrap();
    let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let start = UnitQuaternion::from_scaled_axis(axis * 100.0 * ARCSEC) * motion.attitude(Time::new(0.0));
    let bls = Estimator::Bls(Bls::new(MeasurementNoise::default()).with_bias(true));
    let ekf = Estimator::Mekf(Mekf::new(MeasurementNoise::default(), ProcessNoise::default()));
    let catalogs = trackers
        .iter()
        .map(|t| t.catalog().iter().map(|r| t.tracker_direction(&base, r)).collect())
        .collect();
    (
        residual_statistics(&bls, &problem, start, Vector3::zeros()).unwrap(),
        residual_statistics(&ekf, &problem, start, Vector3::zeros()).unwrap(),
        catalogs,
    )
}

/// Perturbed-axis std / amplitude, mean over trackers (tracker 0: axis y, tracker 1: axis x,
/// `StarTracker::focal_plane_motion`), and the largest off-axis / perturbed-axis std ratio.
fn ratios(s: &[ResidualSummary<f64>]) -> (f64, f64) {
    let on = [s[0].focal_plane[1].std().unwrap(), s[1].focal_plane[0].std().unwrap()];
    let off = [s[0].focal_plane[0].std().unwrap(), s[1].focal_plane[1].std().unwrap()];
    let r = (on[0] + on[1]) / 2.0 / AMPLITUDE_ARCSEC;
    (r, (off[0] / on[0]).max(off[1] / on[1]))
}

fn interval(c: f64) -> f64 {
    c * vibration().period()
}

/// Observation 1. At c = 0.5 exactly (gyro phase 0) the 1-D resonance value 1/√2 (docs/theory.md,
/// q = 2 at φ = 0) appears in the BLS residuals; on a 1 ms clock the interval becomes 0.477 s,
/// the classifier calls it a near resonance with a beat of ≈ 490 s, and over 3 h (22 beats) the
/// BLS std is the incommensurate closed form (0.5105). Measured 0.7070 and 0.5108; the star
/// sampling of 27 000 residuals per tracker at quasi-random positions gives these to a few
/// 0.1 % (the BLS matches the closed form to 0.15 % over the non-resonant set-1 cadences), so
/// 1 % is allowed.
#[test]
fn half_cadence_resonance_is_exact_only_without_a_clock() {
    let exact = Schedule::new(0.0, interval(0.5)).unwrap();
    let clock = Schedule::on_clock(0.0, interval(0.5), 1e-3).unwrap();
    assert_eq!(
        classify_schedule(&vibration(), &exact, Window::Duration(SPAN)).unwrap().verdict(),
        Verdict::Exact
    );
    let near = classify_schedule(&vibration(), &clock, Window::Duration(SPAN)).unwrap();
    assert_eq!(near.verdict(), Verdict::Near);
    let beat = near.beat_period().unwrap();
    assert!(beat > 480.0 && beat < 500.0, "{beat}");

    let (bls, _, _) = run(exact);
    let (r, _) = ratios(&bls);
    assert!((r / 0.5f64.sqrt() - 1.0).abs() < 0.01, "exact: {r}");
    let (bls, _, _) = run(clock);
    let (r, _) = ratios(&bls);
    let c = clock.interval() / vibration().period();
    let curve = analytic::incommensurate_std(c, Propagation::Interpolate).unwrap();
    assert!((r / curve - 1.0).abs() < 0.01, "clock: {r} vs {curve}");
}

/// Observations 2 and 3 at c = 1.003 (exact interval; beat ≈ 319 s, much shorter than the 3 h
/// span and much longer than the EKF's ≈ 6 s memory).
///
/// 3: the BLS averages over ≈ 34 beats and follows the incommensurate closed form (1.0000;
/// measured 1.0004, 1 % allowed as above); the EKF follows the drifting offset −sin φ into its
/// attitude and shows the resonance (measured 0.7432, near its exact-resonance 0.7344): it must
/// be at least 20 % below the BLS (a wrong filter memory or a BLS absorbing the drift would
/// bring them together).
///
/// 2: the non-perturbed axis carries the cross term −xy/(x² + z²) of each star (tracker-frame
/// direction (x, y, z), tracker 0; the mirror term for tracker 1) times the common attitude error,
/// so the ratio of stds is the RMS of that factor over the catalog, computed here from the
/// directions (7.165e-4). The ratio is exact up to second-order terms in the 15″ amplitude and
/// star-to-star mean differences: 2 % allowed for both estimators (measured within 0.1 % for the
/// BLS, 1.5 % for the EKF elsewhere in the sweep).
#[test]
fn ekf_follows_a_near_integer_resonance_and_offaxis_is_geometry() {
    let (bls, ekf, catalogs) = run(Schedule::new(0.0, interval(1.003)).unwrap());
    let (rb, qb) = ratios(&bls);
    let (re, qe) = ratios(&ekf);
    let curve = analytic::incommensurate_std(1.003, Propagation::Interpolate).unwrap();
    assert!((rb / curve - 1.0).abs() < 0.01, "BLS {rb} vs {curve}");
    assert!(re < 0.8 * rb, "EKF {re} vs BLS {rb}");
    assert!(re > 0.5f64.sqrt() * 0.99, "EKF {re} below the resonant 1/√2");

    let factor = |v: &Vector3<f64>, tracker: usize| {
        if tracker == 0 { v.x * v.y / (v.x * v.x + v.z * v.z) } else { v.x * v.y / (v.y * v.y + v.z * v.z) }
    };
    let rms: Vec<f64> = catalogs
        .iter()
        .enumerate()
        .map(|(j, c)| (c.iter().map(|v| factor(v, j).powi(2)).sum::<f64>() / c.len() as f64).sqrt())
        .collect();
    let expected = rms[0].max(rms[1]);
    assert!((expected - 7.165e-4).abs() < 1e-6, "{expected}");
    for (name, q) in [("BLS", qb), ("EKF", qe)] {
        assert!((q / expected - 1.0).abs() < 0.02, "{name}: off-axis ratio {q} vs {expected}");
        assert!(q < 0.01, "{name}: the paper's < 1 %");
    }
}
