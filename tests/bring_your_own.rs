//! A user's own vibration, gyro, tracker and estimator, each implemented ONCE (generic over the attitude
//! representation), driven through the 1-D residuals and the 3-axis star residuals, through the
//! public API only. Expected values are hand derivations from the definitions (eq. 2 and eq. 4
//! of the paper, evaluated at the gyro tags where eq. 4 reproduces a sample exactly), computed
//! here with `f64::sin`, not with the crate's formulas.

use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    AttitudeMotion, CatalogTracker, GyroPropagated, SingleAxisOscillation, StarSensor, paper_trackers,
    star_residuals,
};
use pseudonoise::{
    AttitudeSensor, Measurement, Propagation, RateSensor, Sampled, Schedule, Sinusoid, Span, residuals,
};

#[path = "common/example_bin.rs"]
mod example_bin;
#[path = "common/user_sensors.rs"]
mod user_sensors;
use user_sensors::LateGyro;

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;

/// A tracker with a constant bias about the first body axis (rad).
struct BiasedTracker {
    schedule: Schedule<f64>,
    bias: f64,
}

impl Sampled<f64> for BiasedTracker {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
}

impl<A: Attitude<f64>> AttitudeSensor<f64, A> for BiasedTracker {
    fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
        let tag = self.schedule.tag(j);
        Measurement { index: j, time: tag, value: truth.attitude_at(tag).perturbed([self.bias, 0.0, 0.0]) }
    }
}

/// 1-D: measured at the gyro tags, eq. 4 returns the sample itself, so p = θ(t) − θ(t − D)
/// (the latency alone) for the late gyro, and p = b for the biased tracker.
#[test]
fn one_dimensional_residuals_are_the_declared_errors() {
    let (a, f, phi) = (2.0e-5, 0.37, 0.4);
    let v = Sinusoid::new(a, f, phi).expect("valid tone");
    let theta = |t: f64| a * (2.0 * std::f64::consts::PI * f * t + phi).sin();
    let h = 0.25;
    let gyro = LateGyro { schedule: Schedule::new(0.0, h).expect("valid"), delay: 0.03 };
    let exact = Schedule::new(0.0, h).expect("valid"); // a schedule is the exact sensor
    let mut n = 0;
    for r in residuals(&v, &gyro, &exact, Propagation::Interpolate, Span::first(400)).expect("covered") {
        let t = r.time.value();
        // Amplitude 2e-5 rad: rounding of θ is ~1e-21, the phase of t ≤ 100 s adds ~1e-19.
        assert!((r.pseudonoise - (theta(t) - theta(t - 0.03))).abs() < 1e-17, "t = {t}");
        n += 1;
    }
    assert_eq!(n, 400);
    let tracker = BiasedTracker { schedule: Schedule::new(0.0, h).expect("valid"), bias: 3.0e-6 };
    let ideal = Schedule::new(0.0, h).expect("valid");
    for r in residuals(&v, &ideal, &tracker, Propagation::Extrapolate, Span::first(400)).expect("covered") {
        assert!((r.pseudonoise - 3.0e-6).abs() < 1e-18);
    }
}

/// 3-axis, the same two types: the late gyro propagates the estimate (GyroPropagated::exact) and
/// the biased tracker, seen through tracker 0's optics, observes the stars. Exposures fall on
/// gyro tags, so the estimate is the truth at t − D about body x, and the boresight star's
/// y angle residual (tracker 0 sees body-x rotations on its y angle) is
/// [θ(t) − θ(t − D)] + b, up to second-order terms of order A (≈ 1e-4 relative here).
#[test]
fn three_axis_residuals_from_the_same_types() {
    let (a, f) = (20.0 * ARCSEC, 0.23);
    let v = Sinusoid::new(a, f, 0.0).expect("valid tone");
    let theta = |t: f64| a * (2.0 * std::f64::consts::PI * f * t).sin();
    let base = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let m = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid motion");
    let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 0.5).expect("valid"), 0.07, 0.05)
        .expect("valid layout");
    let gyro = LateGyro { schedule: Schedule::new(0.0, 0.25).expect("valid"), delay: 0.05 };
    let bias = 1.5 * ARCSEC;
    let tracker = CatalogTracker::new(BiasedTracker { schedule: *t0.schedule(), bias }, t0);
    assert_eq!(tracker.id(), 0);
    let estimate = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    let mut checked = 0;
    for r in star_residuals(&m, &tracker, estimate, Span::first(200)).expect("covered") {
        if r.observation.star != 0 {
            continue;
        }
        let t = r.observation.time.value();
        let expected = (theta(t) - theta(t - 0.05) + bias) / ARCSEC;
        // Second order: |θ|·|e| ≈ 1e-4 rad · 20″ ≈ 2e-3″ at worst.
        assert!(
            (r.residual_arcsec.y - expected).abs() < 3e-3,
            "t = {t}: {} vs {expected}",
            r.residual_arcsec.y
        );
        // The attitude error is the truth's, not the biased measurement's: no bias in it.
        let e_x = (theta(t) - theta(t - 0.05)) / ARCSEC;
        assert!((r.attitude_error_arcsec.expect("a simulated residual").x - e_x).abs() < 3e-3);
        checked += 1;
    }
    assert_eq!(checked, 200);
    // The truth really is the crate's motion at the exposure (the sensor saw it perturbed).
    let e = tracker.expose(&m, 3);
    let truth = m.attitude(t0.schedule().time(3));
    assert!((e.attitude.angle_to(&truth) - bias).abs() < 1e-15);
}

/// The `bring_your_own` example (a user vibration with three tones, the late gyro, the biased
/// tracker, a user estimator): its 1-D simulation agrees with the analytic prediction, which
/// accounts for the declared delay and bias, and the 3-axis gyro-propagation residuals of the
/// perturbed axis agree with the 3-axis prediction. The run is deterministic (no noise); what
/// separates simulation from prediction is the finite window (1000 vibration periods, 60
/// modulation periods), measured at 1.6e-4 relative on the std and 0.006″ on the mean
/// (interpolation, the default). The bounds (0.3% and 0.05″) leave room for that and fail for a
/// prediction that ignores the 0.1 s delay (the ideal-sensor std printed beside it is 0.9% lower)
/// or the 1.5″ bias.
#[test]
fn the_example_compares_prediction_and_simulation() {
    let out = std::process::Command::new(example_bin::locate("bring_your_own")).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let numbers = |prefix: &str| -> Vec<[f64; 2]> {
        text.lines()
            .filter(|l| l.trim_start().starts_with(prefix))
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
                // The last two numbers of a row are its mean and std.
                [v[v.len() - 2], v[v.len() - 1]]
            })
            .collect()
    };
    let sim = numbers("simulated");
    let pred = numbers("predicted");
    assert_eq!((sim.len(), pred.len()), (1, 1), "{text}");
    let ([sm, ss], [pm, ps]) = (sim[0], pred[0]);
    assert!((ss / ps - 1.0).abs() < 3e-3 && (sm - pm).abs() < 0.05, "{text}");
    let ideal = numbers("ideal sensors");
    assert!((ideal[0][1] / ps - 1.0).abs() > 3e-3, "the delay must matter at this tolerance: {text}");
    assert!((pm - 1.5).abs() < 1e-9, "the declared 1.5″ bias is the predicted mean: {text}");
    for id in 0..2 {
        let row = |what: &str| {
            let line = text
                .lines()
                .find(|l| l.contains(&format!("tracker {id} {what}")))
                .unwrap_or_else(|| panic!("no {what} row: {text}"));
            let v: Vec<f64> = line.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            [v[v.len() - 2], v[v.len() - 1]]
        };
        let ([gm, gs], [qm, qs]) = (row("gyro propagation"), row("predicted"));
        assert!((gs / qs - 1.0).abs() < 3e-3 && (gm.abs() - qm.abs()).abs() < 0.05, "tracker {id}: {text}");
        assert!((qm.abs() - 1.5).abs() < 1e-3, "the bias projects with a gain of ±1 (ρ²/2 ≲ 1e-3): {text}");
    }
}

/// A user's vibration: one tone written out by hand (not the crate's `Sinusoid`), declaring it.
struct Tone {
    amplitude: f64,
    frequency: f64,
    phase: f64,
    tones: [Sinusoid<f64>; 1],
}

impl Tone {
    fn new(amplitude: f64, frequency: f64, phase: f64) -> Self {
        let tones = [Sinusoid::new(amplitude, frequency, phase).expect("valid tone")];
        Self { amplitude, frequency, phase, tones }
    }
    fn at(&self, t: f64) -> f64 {
        self.amplitude * (2.0 * std::f64::consts::PI * self.frequency * t + self.phase).sin()
    }
}

impl pseudonoise::Vibration<f64> for Tone {
    fn displacement(&self, t: f64) -> f64 {
        self.at(t)
    }
    fn tones(&self) -> Option<&[Sinusoid<f64>]> {
        Some(&self.tones)
    }
}

/// A user's estimator: the attitude of the last gyro sample at or before `t` (a zero-order hold).
struct HoldLast<'a, M> {
    motion: &'a M,
    gyro: &'a LateGyro,
}

impl<M: AttitudeMotion<f64>> pseudonoise::three_axis::AttitudeEstimate<f64> for HoldLast<'_, M> {
    fn attitude(&mut self, t: pseudonoise::Time<f64>) -> UnitQuaternion<f64> {
        let k = self.gyro.schedule().last_tag_at_or_before(t);
        RateSensor::<f64, UnitQuaternion<f64>>::sample(self.gyro, self.motion, k).angle
    }
}

/// All four user roles through every layer, against values computed here from the definitions.
#[test]
fn every_layer_with_a_user_vibration_gyro_tracker_and_estimator() {
    use pseudonoise::analytic::{Window, classify_schedule, predict_sensors};
    use pseudonoise::estimation::{Bls, MeasurementNoise, SimulatedData};
    let period = 6.0; // s
    let tone = Tone::new(20.0 * ARCSEC, 1.0 / period, 0.3);
    let (h, delay) = (0.4871 * period, 0.35); // gyro cadence 0.4871, 0.35 s late
    let gyro = LateGyro { schedule: Schedule::new(0.0, h).expect("valid"), delay };
    let sensor = Schedule::new(0.05, 0.5).expect("valid"); // exact, 12 per period

    // Prediction (closed form with the declared delay) against a direct evaluation of eqs. 2–4
    // with the delayed gyro over 4·10⁵ measurements (incommensurate: equidistributed phases,
    // whose averages converge like 1/N, far inside the bound).
    let p = predict_sensors(&tone, &gyro, &sensor, Propagation::Interpolate, Window::Unbounded)
        .expect("predicts");
    let (mut s1, mut s2, n) = (0.0, 0.0, 400_000);
    for j in 0..n {
        let t = 0.05 + 0.5 * j as f64;
        let k = (t / h).floor();
        let (t0, t1) = (k * h, (k + 1.0) * h);
        let (a0, a1) = (tone.at(t0 - delay), tone.at(t1 - delay));
        let pn = tone.at(t) - (a0 + (a1 - a0) * (t - t0) / h);
        s1 += pn;
        s2 += pn * pn;
    }
    let mean = s1 / n as f64;
    let std = (s2 / n as f64 - mean * mean).sqrt();
    assert!((p.std - std).abs() < 1e-3 * tone.amplitude, "{} vs {std}", p.std / ARCSEC);
    assert!(p.mean.abs() < 1e-3 * tone.amplitude);
    // And the delay matters at that precision: the ideal-gyro prediction is farther off.
    let ideal = predict_sensors(&tone, gyro.schedule(), &sensor, Propagation::Interpolate, Window::Unbounded)
        .expect("predicts");
    assert!((ideal.std - std).abs() > 1e-2 * tone.amplitude);

    // Classification: cadence 0.4871 is 0.0129 below 1/2; q·|detuning| = 0.0258 > 0.01: no
    // resonance (the threshold of docs/theory.md), nearest 1/2.
    let r = classify_schedule(&tone, &gyro, Window::Unbounded).expect("classifies");
    assert_eq!((r.nearest().p, r.nearest().q), (1, 2));
    assert!((r.detuning() + 0.0129).abs() < 1e-12);

    // 3-axis with the user's estimator: the boresight star of tracker 0 reads θ(t) on its y
    // angle; the hold predicts θ at the last gyro sample's instant minus the delay.
    let base = UnitQuaternion::identity();
    let m = SingleAxisOscillation::new(base, Vector3::x(), tone).expect("valid motion");
    let [t0, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 2.0).expect("valid"), 0.07, 0.05)
        .expect("valid layout");
    let span = Span::first(600);
    let hold = HoldLast { motion: &m, gyro: &gyro };
    let mut checked = 0;
    for r in star_residuals(&m, &t0, hold, span).expect("covered") {
        if r.observation.star == 0 {
            let t = r.observation.time.value();
            let held = m.vibration().at((t / h).floor() * h - delay);
            let expected = (m.vibration().at(t) - held) / ARCSEC;
            // Second order in the ~40″ angles: ≲ 1e-4 relative of 40″.
            assert!((r.residual_arcsec.y - expected).abs() < 5e-3, "t = {t}");
            checked += 1;
        }
    }
    assert_eq!(checked, 600);

    // Estimation from the same types: the BLS propagates with the late gyro, whose rotations
    // follow the truth D = 0.35 s behind, and fits the attitude the biased trackers measure. So
    // its epoch attitude is the truth D before the epoch, turned by the 1.5″ bias about body x,
    // up to the average of the zero-mean oscillation θ(t) − θ(t − D) over 200 periods; its
    // residuals then have no mean left. (At the epoch itself the truth differs from that by up to
    // A·ω·D ≈ 7″.)
    let bias = 1.5 * ARCSEC;
    let trackers = [t0, t1].map(|t| CatalogTracker::new(BiasedTracker { schedule: *t.schedule(), bias }, t));
    let data = SimulatedData::new(&m, &gyro, &trackers, span).expect("data");
    let problem = data.problem(Propagation::Interpolate).expect("problem");
    let truth0 = m.attitude(problem.first_time());
    let bls =
        Bls::new(MeasurementNoise::default()).solve(&problem, truth0, Vector3::zeros()).expect("solves");
    let fitted = m.attitude(bls.epoch.offset(-delay)).perturbed([bias, 0.0, 0.0]);
    let off = bls.attitude.angle_to(&fitted) / ARCSEC;
    // Measured 0.012″; the window average of a zero-mean sinusoid of amplitude ≲ 7″ over 200
    // periods stays well inside 0.05″.
    assert!(off < 0.05, "BLS attitude {off}″ from the biased, delayed truth");
    let s = star_residuals(&m, &trackers[0], bls.estimate(&problem).expect("estimate"), span)
        .expect("covered")
        .summary();
    // Least squares leaves no mean on the axis the bias moves (measured 1e-9″); the gyro-only
    // estimate would show the full 1.5″.
    assert!(s.focal_plane[1].mean().is_some_and(|x| x.abs() < 0.01), "{:?}", s.focal_plane[1].mean());
}
