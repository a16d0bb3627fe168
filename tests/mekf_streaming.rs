//! The streaming MEKF ([`StreamingMekf`]): the whole-`Problem` run is a loop over its step API and
//! reproduces the filter of 0.2.0 bit for bit; a real-time loop written here against the public
//! step API gives the same numbers; errors leave the filter unchanged.

use nalgebra::{Matrix6, Unit, UnitQuaternion, Vector2, Vector3};
use pseudonoise::estimation::{
    EstimationError, MeasurementNoise, Mekf, MekfOutput, MekfState, ProcessNoise, SimulatedData,
    StreamingMekf, TrackerFrame, Update, summarize,
};
use pseudonoise::three_axis::{Gyro3, GyroSample3, SingleAxisOscillation, StarObservation, paper_trackers};
use pseudonoise::{Error, Propagation, Schedule, Sinusoid, Span, Time};

/// FNV-1a over the bit patterns of every number a run returns (states, covariances, residuals,
/// statistics): equal digests mean equal outputs bit for bit (up to a 2⁻⁶⁴ collision chance).
fn digest(out: &MekfOutput<f64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for s in core::iter::once(&out.initial).chain(&out.states) {
        eat(s.time.value());
        s.attitude.coords.iter().for_each(|&x| eat(x));
        s.bias.iter().for_each(|&x| eat(x));
        s.covariance.iter().for_each(|&x| eat(x));
    }
    for r in out.pre_update.iter().chain(&out.post_update) {
        eat(r.observation.time.value());
        r.predicted.iter().for_each(|&x| eat(x));
        r.residual_arcsec.iter().for_each(|&x| eat(x));
    }
    for s in out.pre_update_statistics.iter().chain(&out.post_update_statistics) {
        for a in &s.focal_plane {
            eat(a.count() as f64);
            eat(a.mean().unwrap_or(f64::NAN));
            eat(a.std().unwrap_or(f64::NAN));
        }
    }
    h
}

/// The paper's 3-axis case (two trackers, 1 s exposures) at a vibration of 5e-5 rad, 0.1 Hz about
/// body x, a biased noisy gyro and noisy trackers, `exposures` exposures.
fn data(cadence: f64, exposures: u64) -> SimulatedData<f64> {
    let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let axis = Vector3::x();
    let m = SingleAxisOscillation::new(base, axis, Sinusoid::new(5e-5, 0.1, 0.0).unwrap()).unwrap();
    let [a, b] = paper_trackers(&base, &axis, Schedule::new(0.0, 1.0).unwrap(), 0.14, 0.05).unwrap();
    let trackers = [a.with_noise_arcsec(2.0, 11).unwrap(), b.with_noise_arcsec(2.0, 12).unwrap()];
    let gyro = Gyro3::ideal(Schedule::new(0.0, cadence * 10.0).unwrap())
        .with_bias(Vector3::new(2e-7, -1e-7, 5e-8))
        .unwrap();
    SimulatedData::from_gyro3(&m, &gyro, &trackers, Span::first(exposures)).unwrap()
}

/// Every configuration of the digest table: (name, data, mode, tuning, start).
type Configuration = (String, SimulatedData<f64>, Propagation, Mekf<f64>, UnitQuaternion<f64>);

fn configurations() -> Vec<Configuration> {
    let mut out = Vec::new();
    for (cadence, exposures) in [(0.037, 400), (0.153, 300), (1.7, 250)] {
        let d = data(cadence, exposures);
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            for passes in [1, 3] {
                let ekf = Mekf::new(MeasurementNoise::new(2.0).unwrap(), ProcessNoise::default())
                    .with_update_iterations(passes)
                    .with_convergence_window(50.0)
                    .unwrap();
                // 0.2.0's three_axis example starts 100″ off; here ~77″ off the base attitude.
                let start = UnitQuaternion::from_scaled_axis(Vector3::new(3e-4, -2e-4, 1e-4))
                    * UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
                let name = format!("c={cadence} {} passes={passes}", mode.name());
                out.push((name, d.clone(), mode, ekf, start));
            }
        }
    }
    out
}

fn runs() -> Vec<(String, MekfOutput<f64>)> {
    configurations()
        .into_iter()
        .map(|(name, d, mode, ekf, start)| {
            let problem = d.problem(mode).unwrap();
            (name, ekf.run(&problem, start, Vector3::zeros()).unwrap())
        })
        .collect()
}

/// Digests of `Mekf::run` in version 0.2.0 (commit 431ff9e, before the filter became a loop over
/// `StreamingMekf`), printed by `cargo test --test mekf_streaming -- --ignored print_digests`
/// on that commit: the regression reference for "the same numbers, bit for bit".
const DIGESTS_0_2_0: [(&str, u64); 12] = [
    ("c=0.037 interpolate passes=1", 0x6bd2bcc51169ccc8),
    ("c=0.037 interpolate passes=3", 0xdf71808ffbf2285c),
    ("c=0.037 extrapolate passes=1", 0x3127e8dc1175ee32),
    ("c=0.037 extrapolate passes=3", 0xd3cb8f09194b11b7),
    ("c=0.153 interpolate passes=1", 0x186563c3d9677cf5),
    ("c=0.153 interpolate passes=3", 0xb6bf37ea99f0c938),
    ("c=0.153 extrapolate passes=1", 0x8219ef1d8a7da6fb),
    ("c=0.153 extrapolate passes=3", 0xa148045d60376253),
    ("c=1.7 interpolate passes=1", 0x708368acb59c90b7),
    ("c=1.7 interpolate passes=3", 0x04af159ea92f2896),
    ("c=1.7 extrapolate passes=1", 0xe3b5c5535cc5046b),
    ("c=1.7 extrapolate passes=3", 0xed73a5ddb0dc1b34),
];

#[test]
#[ignore]
fn print_digests() {
    for (name, run) in runs() {
        println!("(\"{name}\", {:#018x}),", digest(&run));
    }
}

#[test]
fn whole_problem_run_is_the_0_2_0_filter_bit_for_bit() {
    let runs = runs();
    assert_eq!(runs.len(), DIGESTS_0_2_0.len());
    for ((name, run), (expected_name, expected)) in runs.iter().zip(DIGESTS_0_2_0) {
        assert_eq!(name, expected_name);
        assert_eq!(digest(run), expected, "{name}");
    }
}

/// A real-time loop over the public step API, written independently of `Mekf::run`'s driver:
/// events in time order (a gyro sample arrives at its time tag, an exposure at its time tag);
/// an exposure is processed as soon as the filter accepts it (extrapolation: on arrival;
/// interpolation: once the next gyro sample is in). Returns the output `Mekf::run` would build.
fn live_loop(
    d: &SimulatedData<f64>,
    mode: Propagation,
    ekf: &Mekf<f64>,
    start: UnitQuaternion<f64>,
) -> MekfOutput<f64> {
    let frames: Vec<_> = d.alignments().iter().map(|a| TrackerFrame::new(*a, ekf.noise()).unwrap()).collect();
    let mut obs = d.observations().to_vec();
    obs.sort_by(|a, b| a.time.since(b.time).total_cmp(&0.0)); // stable: ties keep their order
    let mut groups: Vec<Vec<StarObservation<f64>>> = Vec::new();
    for o in obs {
        match groups.last_mut() {
            Some(g) if g[0].time.since(o.time) == 0.0 => g.push(o),
            _ => groups.push(vec![o]),
        }
    }
    let mut filter = StreamingMekf::new(ekf, mode, d.gyro_epoch(), start, Vector3::zeros()).unwrap();
    let initial = MekfState {
        time: groups[0][0].time,
        attitude: filter.attitude_estimate(),
        bias: filter.bias_estimate(),
        covariance: filter.covariance(),
    };
    let (mut states, mut pre, mut post) = (Vec::new(), Vec::new(), Vec::new());
    let mut pending = groups.iter().peekable();
    // Processes the pending exposures due by `until` (inclusive or not).
    // (Time tags are compared as `Time`s: their double-double value, not the rounded f64.)
    let mut process =
        |filter: &mut StreamingMekf<f64>,
         until: Option<Time<f64>>,
         inclusive: bool,
         pending: &mut std::iter::Peekable<std::slice::Iter<'_, Vec<StarObservation<f64>>>>| {
            while let Some(g) = pending.peek() {
                if let Some(until) = until {
                    let ahead = g[0].time.since(until);
                    if ahead > 0.0 || (ahead == 0.0 && !inclusive) {
                        break;
                    }
                }
                match filter.update(g.iter(), &frames, |phase, r| match phase {
                    Update::Before => pre.push(*r),
                    Update::After => post.push(*r),
                }) {
                    Ok(s) => {
                        states.push(s);
                        pending.next();
                    }
                    Err(EstimationError::Model(Error::InsufficientGyroData { .. })) => break, // wait for the gyro
                    Err(e) => panic!("unexpected refusal: {e}"),
                }
            }
        };
    let gyro = d.gyro();
    for g in gyro {
        // Extrapolation: the exposures strictly before this sample's arrival are due now.
        if mode == Propagation::Extrapolate {
            process(&mut filter, Some(g.time), false, &mut pending);
        }
        filter.propagate(*g).unwrap();
        process(&mut filter, Some(g.time), true, &mut pending);
    }
    process(&mut filter, None, true, &mut pending);
    assert!(pending.peek().is_none(), "every exposure processed");
    let from = Some(initial.time.offset(ekf.convergence_window()));
    MekfOutput {
        initial,
        pre_update_statistics: summarize(&pre, d.alignments().len(), from),
        post_update_statistics: summarize(&post, d.alignments().len(), from),
        states,
        pre_update: pre,
        post_update: post,
    }
}

#[test]
fn a_live_loop_over_the_step_api_gives_the_batch_numbers_bit_for_bit() {
    let runs = runs();
    for ((name, d, mode, ekf, start), (_, batch)) in configurations().iter().zip(&runs) {
        let live = live_loop(d, *mode, ekf, *start);
        assert_eq!(live.states.len(), batch.states.len(), "{name}");
        assert_eq!(digest(&live), digest(batch), "{name}");
        assert_eq!(&live, batch, "{name}");
    }
}

fn at_rest(k: i64) -> GyroSample3<f64> {
    GyroSample3 { index: k, time: Time::new(k as f64), rotation: UnitQuaternion::identity() }
}

/// Three stars of one body-aligned tracker at time `t`, exactly where the catalogue puts them.
fn exposure(t: f64) -> Vec<StarObservation<f64>> {
    [Vector3::z(), Vector3::new(0.05, 0.0, 1.0), Vector3::new(0.0, 0.04, 1.0)]
        .iter()
        .enumerate()
        .map(|(star, d)| {
            let d = Unit::new_normalize(*d);
            StarObservation { time: Time::new(t), tracker: 0, star, measured: d, reference: d }
        })
        .collect()
}

#[test]
fn refused_steps_leave_the_filter_unchanged_and_report_nothing() {
    let tuning = Mekf::new(MeasurementNoise::new(1.0).unwrap(), ProcessNoise::default());
    let frames = [TrackerFrame::new(UnitQuaternion::identity(), tuning.noise()).unwrap()];
    let start = UnitQuaternion::from_euler_angles(1e-4, 0.0, 0.0);
    let mut f =
        StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), start, Vector3::zeros())
            .unwrap();
    for k in 0..=3 {
        f.propagate(at_rest(k)).unwrap();
    }
    // Interpolation holds samples 2 and 3: an exposure at 2.5 s can be processed.
    f.update(&exposure(2.5), &frames, |_, _| {}).unwrap();
    let snapshot = f;
    let mut reported = 0;
    let mut refuse =
        |f: &mut StreamingMekf<f64>, obs: &[StarObservation<f64>], frames: &[TrackerFrame<f64>]| {
            let e = f.update(obs, frames, |_, _| reported += 1).unwrap_err();
            assert_eq!(*f, snapshot, "{e}");
            e
        };
    assert_eq!(refuse(&mut f, &[], &frames), EstimationError::NoObservations);
    // Not later than the last update (2.5 s).
    assert!(matches!(
        refuse(&mut f, &exposure(2.5), &frames),
        EstimationError::NotLater { what: "update", .. }
    ));
    // Beyond the latest gyro sample: interpolation must wait for the next one.
    let e = refuse(&mut f, &exposure(3.5), &frames);
    assert!(matches!(e, EstimationError::Model(Error::InsufficientGyroData { .. })), "{e}");
    let mut mixed = exposure(2.8);
    mixed[2].time = Time::new(2.9);
    assert!(matches!(refuse(&mut f, &mixed, &frames), EstimationError::MixedTimes { index: 2, .. }));
    let mut unknown = exposure(2.8);
    unknown[1].tracker = 1;
    assert!(matches!(
        refuse(&mut f, &unknown, &frames),
        EstimationError::UnknownTracker { index: 1, tracker: 1, trackers: 1 }
    ));
    let mut behind = exposure(2.8);
    behind[0].measured = Unit::new_normalize(Vector3::new(0.0, 0.1, -1.0));
    assert!(matches!(refuse(&mut f, &behind, &frames), EstimationError::BehindTracker { index: 0, .. }));
    let mut nan = exposure(2.8);
    nan[1].reference = Unit::new_unchecked(Vector3::new(f64::NAN, 0.0, 1.0));
    assert!(matches!(refuse(&mut f, &nan, &frames), EstimationError::NonFiniteData { index: 1, .. }));
    // Two more samples displace the pair around 2.8 s.
    f.propagate(at_rest(4)).unwrap();
    f.propagate(at_rest(5)).unwrap();
    let snapshot = f;
    let e = f.update(&exposure(2.8), &frames, |_, _| reported += 1).unwrap_err();
    assert!(matches!(e, EstimationError::GyroPassed { held: [4.0, 5.0], .. }), "{e}");
    assert_eq!(f, snapshot);
    // Refused gyro samples and resets.
    assert!(matches!(f.propagate(at_rest(5)), Err(EstimationError::NotLater { what: "gyro sample", .. })));
    let mut bad = at_rest(6);
    bad.time = Time::new(f64::INFINITY);
    assert!(matches!(f.propagate(bad), Err(EstimationError::NonFiniteInput { .. })));
    let mut p = Matrix6::identity() * 1e-8;
    p[(5, 5)] = -1e-8;
    assert!(matches!(f.reset(start, Vector3::zeros(), p), Err(EstimationError::InvalidCovariance { .. })));
    assert!(matches!(f.predict(Time::new(2.0)), Err(EstimationError::NotLater { what: "prediction", .. })));
    assert_eq!(f, snapshot);
    assert_eq!(reported, 0, "a refused update reports no residual");
    // And the filter still works: the exposure at 4.5 s is processed.
    let mut both = (0, 0);
    f.update(&exposure(4.5), &frames, |phase, _| match phase {
        Update::Before => both.0 += 1,
        Update::After => both.1 += 1,
    })
    .unwrap();
    assert_eq!((both, f.updates()), ((3, 3), 2));
}

#[test]
fn per_axis_noise_enters_the_update_as_the_kalman_gain_says() {
    // One star on the boresight of a body-aligned tracker, prior P = σ₀² I: the x angle
    // measures the rotation about body y (Jacobian row (0, 1, 0)), the y angle the rotation
    // about x (row (−1, 0, 0)). One scalar Kalman update each: the posterior variances are
    // σ₀² r/(σ₀² + r) with r the variance of that axis (Joseph form, exact to rounding).
    let s0 = 1e-4_f64;
    let tuning = Mekf::new(MeasurementNoise::new(1.0).unwrap(), ProcessNoise::default())
        .with_initial_sigmas(s0, 1e-6)
        .unwrap();
    let (sx, sy) =
        (1.0 / pseudonoise::three_axis::ARCSEC_PER_RAD, 5.0 / pseudonoise::three_axis::ARCSEC_PER_RAD);
    let noise = [MeasurementNoise::new(1.0).unwrap(), MeasurementNoise::new(5.0).unwrap()];
    let frames = [TrackerFrame::with_axis_noise(UnitQuaternion::identity(), noise).unwrap()];
    let mut f = StreamingMekf::new(
        &tuning,
        Propagation::Interpolate,
        Time::new(0.0),
        UnitQuaternion::identity(),
        Vector3::zeros(),
    )
    .unwrap();
    f.propagate(at_rest(0)).unwrap();
    let star = Unit::new_normalize(Vector3::z());
    let obs =
        [StarObservation { time: Time::new(0.0), tracker: 0, star: 0, measured: star, reference: star }];
    let p = f.update(&obs, &frames, |_, _| {}).unwrap().covariance;
    let posterior = |r: f64| s0 * s0 * r / (s0 * s0 + r);
    assert!((p[(1, 1)] / posterior(sx * sx) - 1.0).abs() < 1e-12, "about y: {}", p[(1, 1)]);
    assert!((p[(0, 0)] / posterior(sy * sy) - 1.0).abs() < 1e-12, "about x: {}", p[(0, 0)]);
    // The boresight star says nothing about the rotation about the boresight.
    assert_eq!(p[(2, 2)], s0 * s0);
}

#[test]
fn pre_update_residuals_beyond_the_kept_ones_are_the_same_numbers() {
    // `update` keeps the first pass's residuals of the first 32 observations of an exposure and
    // measures the rest again after the update. An exposure of 40 stars whose last 8 repeat the
    // first 8 exactly: both ways must give each repeated star the same pre-update residual, bit
    // for bit (same observation, same prior attitude, same operations).
    let tuning = Mekf::new(MeasurementNoise::new(1.0).unwrap(), ProcessNoise::default());
    let frames = [TrackerFrame::new(UnitQuaternion::identity(), tuning.noise()).unwrap()];
    // 20″ about x and −10″ about y off the truth (identity): residuals of tens of arcseconds.
    let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, -5e-5, 0.0));
    let mut f =
        StreamingMekf::new(&tuning, Propagation::Interpolate, Time::new(0.0), start, Vector3::zeros())
            .unwrap();
    f.propagate(at_rest(0)).unwrap();
    f.propagate(at_rest(1)).unwrap();
    let mut obs: Vec<StarObservation<f64>> = (0..32)
        .map(|n| {
            let (x, y) = (0.002 * (n % 8) as f64 - 0.007, 0.003 * (n / 8) as f64 - 0.005);
            let d = Unit::new_normalize(Vector3::new(x, y, 1.0));
            StarObservation { time: Time::new(0.5), tracker: 0, star: n, measured: d, reference: d }
        })
        .collect();
    obs.extend_from_within(..8);
    let prior = f.predict(Time::new(0.5)).unwrap().attitude;
    let mut before = Vec::new();
    f.update(&obs, &frames, |phase, r| {
        if phase == Update::Before {
            before.push(r.residual_arcsec);
        }
    })
    .unwrap();
    assert_eq!(before.len(), 40);
    for k in 0..8 {
        assert_eq!(before[32 + k], before[k], "star {k}");
    }
    // And they are the residuals against the prior: measured minus predicted focal-plane angles
    // (atan2 of the predicted direction; the filter's difference formula agrees to rounding,
    // far below 1e-9″ at these tens of arcseconds).
    for (o, r) in obs.iter().zip(&before) {
        let v = prior * o.reference.into_inner();
        let m = o.measured;
        let expected = Vector2::new(m.x.atan2(m.z) - v.x.atan2(v.z), m.y.atan2(m.z) - v.y.atan2(v.z))
            * pseudonoise::three_axis::ARCSEC_PER_RAD;
        assert!((r - expected).amax() < 1e-9, "{r} vs {expected}");
    }
    assert!(before.iter().any(|r| r.amax() > 5.0), "the prior is off: residuals of arcseconds");
}
