//! The estimators' outputs as `three_axis::AttitudeEstimate`s, and the one-call data set from a
//! simulation (`estimation::SimulatedData`), through the public API only.
//!
//! The residuals the common generator (`three_axis::star_residuals`) takes against the BLS or
//! MEKF estimate are compared with the ones each estimator reports itself. The two computations
//! share no residual code: the generator rotates the catalog star by `(A·M̂)` as a matrix,
//! renormalises and takes a series/`atan2` of the projections; the estimators form `S·C` from
//! rotation matrices and use their own angle difference. Equal residuals therefore check that the
//! estimate returns, at every exposure, the attitude the estimator predicted that observation
//! from.

use nalgebra::{Unit, UnitQuaternion, Vector3};
use pseudonoise::estimation::{
    Bls, EstimationError, MeasurementNoise, Mekf, ProcessNoise, SimulatedData, Update,
};
use pseudonoise::three_axis::ARCSEC_PER_RAD;
use pseudonoise::three_axis::{
    AttitudeEstimate, AttitudeMotion, Gyro3, GyroPropagated, GyroSample3, SingleAxisOscillation,
    StarObservation, StarResidual, StarSensor, StarTracker, paper_trackers, star_residuals,
};
use pseudonoise::{Error, Propagation, Schedule, Sinusoid, Span, Time};
use std::collections::HashMap;

/// Residual differences between the two formulas: each side rounds a rotated unit vector
/// (a few ulps, ≲ 1e-15 rad) and an angle difference (≲ 1e-16 rad relative to a residual of a
/// few arcsec), so both agree to ~2e-10″ (measured: at most 8e-11″ over the 1500 residuals
/// of each case below). 1e-8″ leaves a factor 50 of margin and is still 10⁸
/// below the residuals themselves (arcseconds), far below the effect of any wrong attitude
/// (a bias left out moves them by 1e-6 rad/s × 100 s ≈ 20″).
const TOL_ARCSEC: f64 = 1e-8;

type Tracker = StarTracker<f64, [Unit<Vector3<f64>>; 5]>;

/// A 3-axis scenario with something for the estimators to estimate: a 15″ vibration about body
/// x at 1/7 Hz, a gyro with a bias, white angle noise and a reference epoch before the data,
/// trackers with 2″ of white noise, exposures every 2 s (the paper's geometry).
fn scenario() -> (SingleAxisOscillation<f64, Sinusoid<f64>>, Gyro3<f64>, Vec<Tracker>) {
    let base = UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1);
    let amplitude = 15.0 / ARCSEC_PER_RAD;
    let m = SingleAxisOscillation::new(base, Vector3::x(), Sinusoid::new(amplitude, 1.0 / 7.0, 0.3).unwrap())
        .unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.05, 0.55).unwrap())
        .with_reference(-3.0)
        .unwrap()
        .with_bias(Vector3::new(1e-6, -2e-6, 5e-7))
        .unwrap()
        .with_angle_noise(2e-7, 11)
        .unwrap();
    let trackers = paper_trackers(&base, &Vector3::x(), Schedule::new(0.3, 2.0).unwrap(), 0.07, 0.05)
        .unwrap()
        .into_iter()
        .map(|t| t.with_noise_arcsec(2.0, 5).unwrap())
        .collect();
    (m, gyro, trackers)
}

/// The start both estimators get: the truth at the first exposure turned by 30″.
fn start(m: &impl AttitudeMotion<f64>, t: Time<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(Vector3::new(2.0, -1.0, 2.0) / 3.0 * (30.0 / ARCSEC_PER_RAD))
        * m.attitude(t)
}

fn key(time: Time<f64>, tracker: usize, star: usize) -> (u64, usize, usize) {
    (time.value().to_bits(), tracker, star)
}

/// Compares the generator's residuals of every tracker (exposures of `span`) against `estimate`
/// with an estimator's own residuals, one for one; returns the largest difference (arcsec).
fn compare<E: AttitudeEstimate<f64> + Clone>(
    m: &SingleAxisOscillation<f64, Sinusoid<f64>>,
    trackers: &[Tracker],
    estimate: &E,
    span: Span<f64>,
    reported: &[StarResidual<f64>],
) -> f64 {
    let mut own: HashMap<_, _> = reported
        .iter()
        .map(|r| (key(r.observation.time, r.observation.tracker, r.observation.star), r.residual_arcsec))
        .collect();
    assert_eq!(own.len(), reported.len(), "one residual per (time, tracker, star)");
    let mut worst = 0.0_f64;
    let mut matched = 0;
    for tracker in trackers {
        for r in star_residuals(m, tracker, estimate.clone(), span).unwrap() {
            let o = &r.observation;
            let theirs =
                own.remove(&key(o.time, o.tracker, o.star)).expect("the estimator reported this star");
            worst = worst.max((r.residual_arcsec - theirs).amax());
            matched += 1;
        }
    }
    assert!(own.is_empty(), "{} residuals the generator did not produce", own.len());
    assert_eq!(matched, reported.len());
    worst
}

#[test]
fn bls_residuals_through_the_common_generator_equal_its_own() {
    let (m, gyro, trackers) = scenario();
    let span = Span::first(150);
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, span).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let problem = data.problem(mode).unwrap();
        let noise = MeasurementNoise::new(2.0).unwrap();
        let sol = Bls::new(noise)
            .with_bias(true)
            .solve(&problem, start(&m, problem.first_time()), Vector3::zeros())
            .unwrap();
        // The fit found the bias (the data model is exp(b̂τ)·R, so b̂ ≈ the gyro's bias).
        assert!((sol.bias - Vector3::new(1e-6, -2e-6, 5e-7)).norm() < 1e-7, "{mode:?}: {}", sol.bias);
        let estimate = sol.estimate(&problem).unwrap();
        let worst = compare(&m, &trackers, &estimate, span, &sol.residuals);
        assert!(worst < TOL_ARCSEC, "{mode:?}: {worst}″");
        // The statistics agree too (same residuals, same accumulation per tracker and axis).
        for (t, own) in trackers.iter().zip(&sol.statistics) {
            let s = star_residuals(&m, t, estimate.clone(), span).unwrap().summary();
            assert_eq!(s.count(), own.focal_plane[0].count());
            let d = (s.focal_plane[0].std().unwrap() - own.focal_plane[0].std().unwrap()).abs();
            assert!(d < TOL_ARCSEC, "{d}");
        }
    }
}

#[test]
fn a_bls_estimate_without_its_bias_gives_other_residuals() {
    // The comparison above has teeth: the same epoch attitude carried by the uncorrected gyro
    // (the bias left out) predicts residuals that drift by |b|·(t − t_e), tens of arcseconds.
    let (m, gyro, trackers) = scenario();
    let span = Span::first(150);
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, span).unwrap();
    let problem = data.problem(Propagation::Interpolate).unwrap();
    let bls = Bls::new(MeasurementNoise::new(2.0).unwrap());
    let with =
        bls.with_bias(true).solve(&problem, start(&m, problem.first_time()), Vector3::zeros()).unwrap();
    let mut without = with.clone();
    without.bias = Vector3::zeros();
    let worst = compare(&m, &trackers, &without.estimate(&problem).unwrap(), span, &with.residuals);
    assert!(worst > 10.0, "{worst}″");
}

#[test]
fn mekf_residuals_through_the_common_generator_equal_its_own() {
    let (m, gyro, trackers) = scenario();
    let span = Span::first(150);
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, span).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let problem = data.problem(mode).unwrap();
        let f = Mekf::new(MeasurementNoise::new(2.0).unwrap(), ProcessNoise::default());
        let out = f.run(&problem, start(&m, problem.first_time()), Vector3::zeros()).unwrap();
        // Before the update: the filter's innovations; after: its post-update residuals.
        for (update, reported) in [(Update::Before, &out.pre_update), (Update::After, &out.post_update)] {
            let estimate = out.estimate(&problem, update).unwrap();
            let worst = compare(&m, &trackers, &estimate, span, reported);
            assert!(worst < TOL_ARCSEC, "{mode:?} {update:?}: {worst}″");
        }
        // The two conventions differ: the update moves the attitude by arcseconds at the start.
        let (pre, post) = (&out.pre_update[0], &out.post_update[0]);
        assert!((pre.residual_arcsec - post.residual_arcsec).amax() > 0.5);
    }
}

#[test]
fn mekf_estimate_between_observations_is_the_filter_propagation() {
    // Halfway between two observation times both conventions give the posterior of the earlier
    // one carried by the gyro; the filter's next prior is that same propagation at the later
    // time, so `Before` at t_{i+1} equals `After` propagated to t_{i+1}, and both move smoothly:
    // at t_i + 1 µs the estimate is within the gyro rate × 1 µs of `After` at t_i.
    let (m, gyro, trackers) = scenario();
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(40)).unwrap();
    let problem = data.problem(Propagation::Interpolate).unwrap();
    let out = Mekf::default().run(&problem, start(&m, problem.first_time()), Vector3::zeros()).unwrap();
    let mut before = out.estimate(&problem, Update::Before).unwrap();
    let mut after = out.estimate(&problem, Update::After).unwrap();
    for w in out.states.windows(2) {
        let mid = Time::new(0.5 * (w[0].time.value() + w[1].time.value()));
        assert_eq!(before.attitude(mid), after.attitude(mid));
        let near = w[0].time.offset(1e-6);
        // The vibration's rate is at most 2π·15″/7 s ≈ 7e-5 rad/s, the bias 2e-6 rad/s.
        assert!(after.attitude(near).angle_to(&w[0].attitude) < 1e-10);
        assert_eq!(after.attitude(w[0].time), w[0].attitude);
    }
    assert_eq!(before.attitude(out.initial.time), out.initial.attitude);
}

#[test]
fn estimates_refuse_spans_the_gyro_data_do_not_cover() {
    let (m, gyro, trackers) = scenario();
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(20)).unwrap();
    let problem = data.problem(Propagation::Interpolate).unwrap();
    let first = problem.first_time();
    let sol = Bls::new(MeasurementNoise::new(2.0).unwrap())
        .solve(&problem, start(&m, first), Vector3::zeros())
        .unwrap();
    let last_gyro = data.gyro().last().unwrap().time;
    let est = sol.estimate(&problem).unwrap();
    assert!(est.check_coverage(first, last_gyro).is_ok());
    let late = est.check_coverage(first, last_gyro.offset(0.01));
    assert!(matches!(
        late,
        Err(pseudonoise::three_axis::ThreeAxisError::Model(Error::InsufficientGyroData { .. }))
    ));
    // Through the generator: 30 exposures need gyro data past the 20 the data set covers.
    assert!(star_residuals(&m, &trackers[0], est.clone(), Span::first(30)).is_err());
    // Out of coverage, the attitude is still a finite, unit quaternion (extrapolated).
    let mut e = est;
    assert!(e.attitude(last_gyro.offset(5.0)).coords.iter().all(|x| x.is_finite()));
    let out = Mekf::default().run(&problem, start(&m, first), Vector3::zeros()).unwrap();
    let mekf = out.estimate(&problem, Update::After).unwrap();
    assert!(mekf.check_coverage(first.offset(-10.0), first).is_err());
}

/// The hand wiring `examples/common/estimate3.rs` did before `SimulatedData` existed: gyro
/// telemetry from two samples before the first exposure to two after the last, observations
/// exposure by exposure, tracker by tracker.
fn hand_wired(
    m: &SingleAxisOscillation<f64, Sinusoid<f64>>,
    gyro: &Gyro3<f64>,
    trackers: &[Tracker],
    exposures: i64,
) -> (Vec<GyroSample3<f64>>, Vec<StarObservation<f64>>) {
    let t_first = trackers.iter().map(|t| t.schedule().tag(0).value()).fold(f64::INFINITY, f64::min);
    let t_last =
        trackers.iter().map(|t| t.schedule().tag(exposures - 1).value()).fold(f64::NEG_INFINITY, f64::max);
    let gs = gyro.schedule();
    let k0 = gs.last_tag_at_or_before(Time::new(t_first)) - 2;
    let k1 = gs.last_tag_at_or_before(Time::new(t_last)) + 2;
    let samples = (k0..=k1).map(|k| gyro.relative_sample(m, k)).collect();
    let mut observations = Vec::new();
    for j in 0..exposures {
        for t in trackers {
            observations.extend(t.observations(&t.expose(m, j)));
        }
    }
    (samples, observations)
}

#[test]
fn simulated_data_from_gyro3_is_the_hand_wired_data() {
    let (m, gyro, trackers) = scenario();
    let data = SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(60)).unwrap();
    let (samples, observations) = hand_wired(&m, &gyro, &trackers, 60);
    assert_eq!(data.gyro(), &samples[..]);
    assert_eq!(data.observations(), &observations[..]);
    let alignments: Vec<_> = trackers.iter().map(|t| *t.alignment()).collect();
    assert_eq!(data.alignments(), &alignments[..]);
    assert_eq!(data.gyro_epoch(), gyro.reference());
    // A span by time selects the same exposures: tags 0.3 + 2j for j = 0 … 59.
    let by_time =
        SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::Times { start: 0.0, end: 119.0 }).unwrap();
    assert_eq!(by_time, data);
}

#[test]
fn simulated_data_from_any_rate_sensor_is_relative_to_its_first_sample() {
    // An ideal gyro as a plain RateSensor reports the true attitude M(t_k); stored relative to
    // the first sample, R_k · M(t_first) must give back M(t_k), to a few ulps of the products.
    let (m, _, trackers) = scenario();
    let ideal = Gyro3::ideal(Schedule::new(0.05, 0.55).unwrap()).with_reference(-3.0).unwrap();
    let data = SimulatedData::new(&m, &ideal, &trackers, Span::first(30)).unwrap();
    let first = data.gyro()[0];
    assert_eq!(data.gyro_epoch(), first.time);
    for g in data.gyro() {
        assert!((g.rotation * m.attitude(first.time)).angle_to(&m.attitude(g.time)) < 1e-15);
    }
    // Both forms lead the estimators to the same solution (the BLS attitude at its epoch agrees
    // to 1e-12 rad, far below the 2″ ≈ 1e-5 rad noise, far above rounding differences).
    let telemetry = SimulatedData::from_gyro3(&m, &ideal, &trackers, Span::first(30)).unwrap();
    assert_eq!(data.observations(), telemetry.observations());
    let bls = Bls::new(MeasurementNoise::new(2.0).unwrap());
    let solve = |d: &SimulatedData<f64>| {
        let p = d.problem(Propagation::Interpolate).unwrap();
        bls.solve(&p, start(&m, p.first_time()), Vector3::zeros()).unwrap()
    };
    let (a, b) = (solve(&data), solve(&telemetry));
    assert!(a.attitude.angle_to(&b.attitude) < 1e-12);
}

#[test]
fn simulated_data_refusals() {
    let (m, gyro, trackers) = scenario();
    let none: [Tracker; 0] = [];
    assert!(matches!(
        SimulatedData::from_gyro3(&m, &gyro, &none, Span::first(3)),
        Err(EstimationError::TooFewObservations { .. })
    ));
    assert!(matches!(
        SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(0)),
        Err(EstimationError::Model(Error::EmptySpan))
    ));
    // A gyro schedule that ends early: the data set is built, the problem refuses it.
    let short =
        Gyro3::ideal(Schedule::new(0.05, 0.55).unwrap().with_count(20).unwrap()).with_reference(0.0).unwrap();
    let data = SimulatedData::from_gyro3(&m, &short, &trackers, Span::first(30)).unwrap();
    assert!(matches!(
        data.problem(Propagation::Interpolate),
        Err(EstimationError::Model(Error::InsufficientGyroData { .. }))
    ));
    // The GyroPropagated estimate and the estimators' go through the same generator.
    let est = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    assert_eq!(star_residuals(&m, &trackers[0], est, Span::first(3)).unwrap().count(), 15);
}
