//! The `serde` feature: JSON round trips are bit-exact, and deserialisation refuses what the
//! constructors refuse, with the constructors' error messages.
//!
//! Run with `cargo test --features serde --test serde`.
//!
//! Bit-exactness relies on `serde_json`'s `float_roundtrip` feature (enabled in the
//! dev-dependency): `serde_json` writes the shortest decimal that parses back to the same float,
//! and with that feature it parses every decimal correctly rounded. Equality is `PartialEq` on the
//! whole value (which compares every field, derived ones included) plus, for floats, a comparison
//! of the bit patterns of the re-serialised text: two values that serialise to the same JSON text
//! have the same bits, because the shortest-round-trip decimal determines the float.

#[path = "common/star_data.rs"]
mod star_data;

use nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::analytic::{self, Method, PsdOptions, Verdict, Window};
use pseudonoise::estimation::{Bls, Estimator, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::io::{
    AxisStatistics, RunConfig, TrackerConfig, TrackerSummary, read_config_csv, tracker_summary,
    write_config_csv,
};
use pseudonoise::three_axis::{
    Gyro3, GyroPropagated, GyroSample3, SingleAxisOscillation, StarObservation, ThreeAxisError,
    paper_trackers, star_residuals,
};
use pseudonoise::{
    DisplacementSensor, Error, Gyro, GyroSample, Measurement, MultiTone, Propagation, Residual, Schedule,
    Sinusoid, Span, Statistics, Summary, Time, residuals,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Serialises, deserialises, and checks the value and its JSON text are unchanged.
fn round_trip<V: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &V) -> String {
    let json = serde_json::to_string(value).expect("serialises");
    let back: V = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json} does not deserialise: {e}"));
    assert_eq!(&back, value, "round trip of {json}");
    assert_eq!(serde_json::to_string(&back).expect("serialises"), json, "re-serialised text differs");
    json
}

/// Deserialises `json` as `V`, expecting a refusal whose message contains `message`.
fn refused<V: DeserializeOwned + std::fmt::Debug>(json: &str, message: &str) {
    match serde_json::from_str::<V>(json) {
        Ok(v) => panic!("{json} was accepted as {v:?}"),
        Err(e) => assert!(e.to_string().contains(message), "{json}: error `{e}` lacks `{message}`"),
    }
}

/// Values whose shortest decimal has 17 significant digits (the hardest case for a parser).
const AWKWARD: [f64; 4] = [0.1 + 0.2, std::f64::consts::PI / 3.0, 1.0 / 3.0, std::f64::consts::SQRT_2 * 1e-7];

#[test]
fn one_dimensional_configurations_round_trip() {
    for &x in &AWKWARD {
        let s = Sinusoid::new(x, x * 7.0, -x).unwrap();
        round_trip(&s);
        round_trip(&MultiTone::new(vec![s, Sinusoid::new(2.0 * x, 1.0 + x, 3.0).unwrap()]).unwrap());
        let schedule =
            Schedule::new(-x, x).unwrap().with_count(17).unwrap().with_tag_resolution(x / 4.0).unwrap();
        round_trip(&schedule);
        round_trip(&Schedule::on_clock(x, 3.0 * x, x / 8.0).unwrap());
        let gyro = Gyro::ideal(schedule)
            .with_bias(-x * 1e-6)
            .unwrap()
            .with_angle_noise(x * 1e-3, 0xdead_beef_cafe)
            .unwrap()
            .with_angle_quantum(x * 1e-5)
            .unwrap()
            .with_delay(x * 1e-2)
            .unwrap();
        round_trip(&gyro);
        round_trip(&DisplacementSensor::exact(schedule).with_noise(x, u64::MAX).unwrap());
        let declared = DisplacementSensor::exact(schedule)
            .with_bias(-x * 1e-3)
            .and_then(|s| s.with_delay(x * 1e-2))
            .and_then(|s| s.with_quantum(x * 1e-4))
            .unwrap();
        round_trip(&declared);
        round_trip(&Time::on_grid(x, 0.1, 1_000_000_007));
    }
    // Files from before 0.2.0 (no delay, bias or quantum fields) still read, as error-free.
    let old = r#"{"schedule":{"start":0.0,"interval":0.5,"count":null,"tag_resolution":null},"noise":0.0,"seed":0}"#;
    let s: DisplacementSensor<f64> = serde_json::from_str(old).unwrap();
    assert!(s.is_exact());
    // f32 models round-trip too (serde_json writes f32 with its own shortest form).
    round_trip(&Sinusoid::new(0.1_f32, 0.3, 1.0 / 3.0).unwrap());
    round_trip(&Time::on_grid(0.25_f32, 0.1, 1_000_007));
    // A reduced phase is recomputed on input, identical to the constructor's.
    let json = round_trip(&Sinusoid::new(1.0, 1.0, 100.0).unwrap());
    assert!(json.contains("phase_cycles"), "{json}");
    for p in [Propagation::Interpolate, Propagation::Extrapolate] {
        round_trip(&p);
    }
    round_trip(&Span::<f64>::Indices { first: -3, count: 9 });
    round_trip(&Span::Times { start: 0.1, end: 0.3 });
}

#[test]
fn one_dimensional_results_round_trip() {
    let vib = Sinusoid::new(1.0, 1.0, 0.3).unwrap();
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.37).unwrap());
    let sensor = DisplacementSensor::exact(Schedule::new(0.05, 0.61).unwrap());
    let rs: Vec<Residual<f64>> =
        residuals(vib, gyro, sensor, Propagation::Interpolate, Span::first(50)).unwrap().collect();
    assert_eq!(rs.len(), 50);
    round_trip(&rs);
    let summary: Summary<f64> = rs.iter().map(|r| r.pseudonoise).collect();
    round_trip(&summary);
    let stats: Statistics<f64> = summary.statistics().unwrap();
    round_trip(&stats);
    round_trip(&GyroSample { index: -4, time: Time::on_grid(0.3, 0.37, 1 << 40), angle: AWKWARD[0] });
    round_trip(&Measurement { index: 9, time: Time::new(AWKWARD[1]), value: AWKWARD[2] });
}

#[test]
fn analytic_results_round_trip() {
    let vib = Sinusoid::new(1.0, 1.0, 0.0).unwrap();
    let gyro = Schedule::new(0.0, 0.5).unwrap();
    let sensor = Schedule::new(0.01, 0.7).unwrap();
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for window in [Window::Unbounded, Window::Duration(100.0)] {
            let p = analytic::predict(&vib, &gyro, Some(&sensor), mode, window).unwrap();
            let json = round_trip(&p);
            assert!(p.rate_resonance.is_some(), "{json}");
        }
        round_trip(
            &analytic::predict(&vib, &Schedule::new(0.0, 0.37).unwrap(), None, mode, Window::Unbounded)
                .unwrap(),
        );
    }
    for v in [Verdict::None, Verdict::Near, Verdict::Exact] {
        round_trip(&v);
    }
    for m in [Method::Incommensurate, Method::Enumeration { count: 12 }, Method::MultiTone { tones: 3 }] {
        round_trip(&m);
    }
    round_trip(&Window::Duration(AWKWARD[3]));
    round_trip(&PsdOptions::<f64>::default());
    let resonance = analytic::classify(0.5 + 1e-9, 0.5, Window::Duration(1e3)).unwrap();
    round_trip(&resonance);
}

/// The 3-axis scenario of the `three_axis` module docs, shortened.
fn three_axis_scenario() -> (SingleAxisOscillation<f64, Sinusoid<f64>>, Gyro3<f64>) {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let vib = Sinusoid::new(15.0 * arcsec, std::f64::consts::PI / 3.0, 0.2).unwrap();
    let base = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3);
    let motion = SingleAxisOscillation::new(base, Vector3::new(0.6, 0.8, 0.0), vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap())
        .with_reference(0.1)
        .unwrap()
        .with_bias(Vector3::new(1e-6, -2e-6, AWKWARD[3]))
        .unwrap()
        .with_angle_noise(1e-7, 7)
        .unwrap()
        .with_angle_quantum(AWKWARD[3])
        .unwrap();
    (motion, gyro)
}

#[test]
fn three_axis_values_round_trip() {
    let (motion, gyro) = three_axis_scenario();
    round_trip(&gyro);
    // The constructor renormalises the axis and the base; for this axis and base a second
    // renormalisation is bit-identical (in general it is within a few ulps, see below).
    round_trip(&motion);
    let deg = std::f64::consts::PI / 180.0;
    let trackers =
        paper_trackers(motion.base(), &Vector3::x(), Schedule::new(0.0, 2.0).unwrap(), 4.0 * deg, 3.0 * deg)
            .unwrap();
    let ideal = Gyro3::ideal(*gyro.schedule()).with_reference(0.0).unwrap();
    let estimate = GyroPropagated::exact(&motion, ideal, Propagation::Interpolate);
    let residuals: Vec<_> =
        star_residuals(&motion, &trackers[0], estimate, Span::first(6)).unwrap().collect();
    assert!(!residuals.is_empty());
    round_trip(&residuals);
    let estimate = GyroPropagated::exact(&motion, ideal, Propagation::Extrapolate);
    round_trip(&star_residuals(&motion, &trackers[1], estimate, Span::first(20)).unwrap().summary());
    // A tracker serialises (it is written out with a run's configuration)...
    let json = serde_json::to_string(&trackers[0]).unwrap();
    assert!(json.contains("half_fov"), "{json}");
    // ... and so does every error enum.
    let e = ThreeAxisError::NonUnitVector { parameter: "axis", norm: 2.0 };
    assert_eq!(serde_json::to_string(&e).unwrap(), r#"{"NonUnitVector":{"parameter":"axis","norm":2.0}}"#);
    let e = Error::NonPositive { parameter: "interval", value: -1.0 };
    assert_eq!(
        serde_json::to_string(&e).unwrap(),
        r#"{"NonPositive":{"parameter":"interval","value":-1.0}}"#
    );
}

#[test]
fn estimation_values_round_trip() {
    let data = star_data::constant_rate(12);
    round_trip(&data.gyro);
    round_trip(&data.observations);
    let noise = MeasurementNoise::new(AWKWARD[0]).unwrap().with_pseudonoise(AWKWARD[3]).unwrap();
    round_trip(&noise);
    let process = ProcessNoise::new(1e-7, AWKWARD[3]).unwrap();
    round_trip(&process);
    let bls = Bls::new(noise)
        .with_bias(true)
        .with_epoch(Time::on_grid(0.0, 0.37, 3))
        .with_max_iterations(7)
        .with_tolerance(1e-11)
        .unwrap()
        .with_max_condition(1e12)
        .unwrap();
    round_trip(&bls);
    round_trip(&Bls::new(noise));
    let mekf = Mekf::new(noise, process)
        .with_initial_sigmas(2e-3, 3e-6)
        .unwrap()
        .with_convergence_window(AWKWARD[1])
        .unwrap()
        .with_update_iterations(3);
    round_trip(&mekf);
    round_trip(&Estimator::Bls(bls));
    round_trip(&Estimator::Mekf(mekf));

    let problem =
        Problem::new(&data.gyro, &data.observations, &data.alignments, Propagation::Interpolate).unwrap();
    let solution = Bls::new(noise).with_bias(true).solve(&problem, data.attitude, Vector3::zeros()).unwrap();
    round_trip(&solution);
    let output = Mekf::new(noise, process).run(&problem, data.attitude, Vector3::zeros()).unwrap();
    round_trip(&output);
}

#[test]
fn invalid_configurations_are_refused_with_the_constructor_message() {
    // Each message is the `Display` of the error the constructor returns for the same input.
    let msg = |e: Error| e.to_string();
    refused::<Sinusoid<f64>>(
        r#"{"amplitude":1.0,"frequency":-2.0,"phase":0.0}"#,
        &msg(Sinusoid::new(1.0, -2.0, 0.0).unwrap_err()),
    );
    refused::<Sinusoid<f64>>(
        r#"{"amplitude":-1.0,"frequency":2.0,"phase":0.0}"#,
        &msg(Sinusoid::new(-1.0, 2.0, 0.0).unwrap_err()),
    );
    refused::<Sinusoid<f64>>(r#"{"amplitude":1.0,"phase":0.0}"#, "missing field `frequency`");
    refused::<MultiTone<f64>>(r#"{"tones":[]}"#, &msg(Error::NoTones));
    refused::<MultiTone<f64>>(
        r#"{"tones":[{"amplitude":1.0,"frequency":0.0,"phase":0.0}]}"#,
        &msg(Sinusoid::new(1.0, 0.0, 0.0).unwrap_err()),
    );
    let schedule = |json: &str| format!(r#"{{"start":0.0,{json}}}"#);
    refused::<Schedule<f64>>(
        &schedule(r#""interval":0.0,"count":null,"tag_resolution":null"#),
        &msg(Schedule::new(0.0, 0.0).unwrap_err()),
    );
    refused::<Schedule<f64>>(
        &schedule(r#""interval":1.0,"count":0,"tag_resolution":null"#),
        &msg(Schedule::new(0.0, 1.0).unwrap().with_count(0).unwrap_err()),
    );
    refused::<Schedule<f64>>(
        &schedule(r#""interval":1.0,"count":null,"tag_resolution":2.0"#),
        &msg(Schedule::new(0.0, 1.0).unwrap().with_tag_resolution(2.0).unwrap_err()),
    );
    let s = r#"{"start":0.0,"interval":1.0,"count":null,"tag_resolution":null}"#;
    let ok = Schedule::new(0.0, 1.0).unwrap();
    refused::<Gyro<f64>>(
        &format!(r#"{{"schedule":{s},"bias":0.0,"angle_noise":-1.0,"angle_quantum":null,"seed":1}}"#),
        &msg(Gyro::ideal(ok).with_angle_noise(-1.0, 1).unwrap_err()),
    );
    refused::<Gyro<f64>>(
        &format!(r#"{{"schedule":{s},"bias":0.0,"angle_noise":0.0,"angle_quantum":-0.5,"seed":1}}"#),
        &msg(Gyro::ideal(ok).with_angle_quantum(-0.5).unwrap_err()),
    );
    refused::<DisplacementSensor<f64>>(
        &format!(r#"{{"schedule":{s},"noise":-3.0,"seed":1}}"#),
        &msg(DisplacementSensor::exact(ok).with_noise(-3.0, 1).unwrap_err()),
    );
    // A nested invalid schedule is refused too.
    refused::<Gyro<f64>>(
        r#"{"schedule":{"start":0.0,"interval":-1.0,"count":null,"tag_resolution":null},"bias":0.0,"angle_noise":0.0,"angle_quantum":null,"seed":1}"#,
        &msg(Schedule::new(0.0, -1.0).unwrap_err()),
    );
    // A time whose low part is not below half an ulp of the high part.
    refused::<Time<f64>>(r#"{"hi":1.0,"lo":0.5}"#, "not a normalised compensated sum");
    // ulp(1) = 2.2e-16: a low part of 2.3e-16 would change the high part when added.
    refused::<Time<f64>>(r#"{"hi":1.0,"lo":2.3e-16}"#, "not a normalised compensated sum");
    // Issue 13: the parts print compactly (shortest round trip, exponent when small or large).
    refused::<Time<f64>>(r#"{"hi":1e300,"lo":1e290}"#, "time parts hi = 1e300 s, lo = 1e290 s are not");
    // A tiny low part is a normalised pair, and accepted.
    let tiny: Time<f64> = serde_json::from_str(r#"{"hi":1.0,"lo":1e-300}"#).unwrap();
    assert_eq!((tiny.hi(), tiny.lo()), (1.0, 1e-300));
}

#[test]
fn invalid_three_axis_and_estimation_values_are_refused() {
    let t = r#"{"hi":0.0,"lo":0.0}"#;
    refused::<GyroSample3<f64>>(
        &format!(r#"{{"index":0,"time":{t},"rotation":[0.0,0.0,0.0,2.0]}}"#),
        &ThreeAxisError::NonUnitQuaternion { parameter: "rotation", norm: 2.0 }.to_string(),
    );
    refused::<StarObservation<f64>>(
        &format!(r#"{{"time":{t},"tracker":0,"star":0,"measured":[0.0,0.0,1.0],"reference":[0.0,3.0,4.0]}}"#),
        &ThreeAxisError::NonUnitVector { parameter: "reference", norm: 5.0 }.to_string(),
    );
    refused::<StarObservation<f64>>(
        &format!(r#"{{"time":{t},"tracker":0,"star":0,"measured":[0.0,0.0,0.0],"reference":[0.0,0.0,1.0]}}"#),
        &ThreeAxisError::ZeroVector { parameter: "measured", norm: 0.0 }.to_string(),
    );
    let vib = r#"{"amplitude":1.0,"frequency":1.0,"phase":0.0}"#;
    let axis_error = SingleAxisOscillation::new(
        UnitQuaternion::identity(),
        Vector3::new(0.0, 2.0, 0.0),
        Sinusoid::new(1.0, 1.0, 0.0).unwrap(),
    )
    .unwrap_err();
    refused::<SingleAxisOscillation<f64, Sinusoid<f64>>>(
        &format!(r#"{{"base":[0.0,0.0,0.0,1.0],"axis":[0.0,2.0,0.0],"vibration":{vib}}}"#),
        &axis_error.to_string(),
    );
    refused::<SingleAxisOscillation<f64, Sinusoid<f64>>>(
        &format!(r#"{{"base":[0.0,0.0,0.0,3.0],"axis":[1.0,0.0,0.0],"vibration":{vib}}}"#),
        &ThreeAxisError::NonUnitQuaternion { parameter: "base", norm: 3.0 }.to_string(),
    );
    let s = r#"{"start":0.0,"interval":1.0,"count":null,"tag_resolution":null}"#;
    let ok = Schedule::new(0.0, 1.0).unwrap();
    refused::<Gyro3<f64>>(
        &format!(
            r#"{{"schedule":{s},"reference":{t},"bias":[0,0,0],"angle_noise":-1.0,"angle_quantum":null,"seed":0}}"#
        ),
        &Gyro3::ideal(ok).with_reference(0.0).unwrap().with_angle_noise(-1.0, 0).unwrap_err().to_string(),
    );

    refused::<MeasurementNoise<f64>>(
        r#"{"sensor_arcsec":0.0,"pseudonoise_rad":0.0}"#,
        &MeasurementNoise::new(0.0).unwrap_err().to_string(),
    );
    let noise = MeasurementNoise::new(1.0).unwrap();
    refused::<MeasurementNoise<f64>>(
        r#"{"sensor_arcsec":1.0,"pseudonoise_rad":-1e-6}"#,
        &noise.with_pseudonoise(-1e-6).unwrap_err().to_string(),
    );
    refused::<ProcessNoise<f64>>(
        r#"{"arw":-1.0,"rrw":0.0}"#,
        &ProcessNoise::new(-1.0, 0.0).unwrap_err().to_string(),
    );
    let n = r#"{"sensor_arcsec":1.0,"pseudonoise_rad":0.0}"#;
    refused::<Bls<f64>>(
        &format!(
            r#"{{"noise":{n},"bias":false,"epoch":null,"max_iterations":20,"tolerance":0.0,"max_condition":1e10}}"#
        ),
        &Bls::new(noise).with_tolerance(0.0).unwrap_err().to_string(),
    );
    let p = r#"{"arw":0.0,"rrw":0.0}"#;
    refused::<Mekf<f64>>(
        &format!(
            r#"{{"noise":{n},"process":{p},"attitude_sigma":1e-3,"bias_sigma":1e-6,"window":-1.0,"iterations":1}}"#
        ),
        &Mekf::new(noise, ProcessNoise::new(0.0, 0.0).unwrap())
            .with_convergence_window(-1.0)
            .unwrap_err()
            .to_string(),
    );
    refused::<Estimator<f64>>(
        &format!(
            r#"{{"Mekf":{{"noise":{n},"process":{p},"attitude_sigma":0.0,"bias_sigma":1e-6,"window":1.0,"iterations":1}}}}"#
        ),
        &Mekf::new(noise, ProcessNoise::new(0.0, 0.0).unwrap())
            .with_initial_sigmas(0.0, 1e-6)
            .unwrap_err()
            .to_string(),
    );
}

/// The constructor renormalises the axis and the base quaternion, and deserialisation re-runs it
/// on the stored (already normalised) values. Normalising twice is not always bit-identical, so an
/// oscillation's round trip is exact in its vibration but only to a few ulps in the axis and base
/// components. Measured here over 500 pseudo-random axes and bases (a fixed linear-congruential
/// sequence, so reproducible): 471 of 500 came back bit-exact, the worst component moved 2 ulps;
/// `MAX_ULPS` = 4 leaves a margin.
#[test]
fn oscillation_round_trips_within_the_renormalisation() {
    const MAX_ULPS: u64 = 4;
    let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let vib = Sinusoid::new(1e-4, 0.7, 0.0).unwrap();
    let (mut worst, mut exact, mut count) = (0, 0, 0);
    for _ in 0..500 {
        let axis = Vector3::new(next(), next(), next());
        let base = UnitQuaternion::from_euler_angles(3.0 * next(), 1.5 * next(), 3.0 * next());
        let Ok(motion) = SingleAxisOscillation::new(base, axis / axis.norm(), vib) else { continue };
        let json = serde_json::to_string(&motion).unwrap();
        let back: SingleAxisOscillation<f64, Sinusoid<f64>> = serde_json::from_str(&json).unwrap();
        assert_eq!(back.vibration(), motion.vibration());
        let pairs = back
            .axis()
            .iter()
            .zip(motion.axis().iter())
            .chain(back.base().coords.iter().zip(motion.base().coords.iter()));
        let d = pairs.map(|(a, b)| ulps(*a, *b)).max().unwrap();
        worst = worst.max(d);
        exact += usize::from(back == motion);
        count += 1;
    }
    assert!(count > 400);
    assert!(worst <= MAX_ULPS, "renormalisation moved a component by {worst} ulps");
    println!("{exact} of {count} oscillations round-trip bit-exactly; worst component {worst} ulps");
}

/// A run configuration with awkward numbers in every field (two trackers, a tilted base, a
/// non-axis-aligned oscillation axis and a bias on every axis).
fn run_config() -> RunConfig {
    let [x, y, z, w] = AWKWARD;
    let axis = Vector3::new(0.6, 0.8, 0.0);
    RunConfig {
        amplitude_rad: 15.0 * std::f64::consts::PI / 648_000.0,
        frequency_hz: y,
        phase_rad: -x,
        axis,
        base_attitude: UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3),
        mode: Propagation::Extrapolate,
        gyro_start_s: -z,
        gyro_interval_s: 0.37 / y,
        gyro_reference_s: z,
        gyro_bias_rad_s: Vector3::new(w, -w, 1e-6),
        gyro_angle_noise_rad: w * 1e-2,
        gyro_angle_quantum_rad: w * 1e-3,
        star_start_s: 0.0,
        star_interval_s: 2.0,
        span_s: 10_800.0,
        seed: u64::MAX,
        trackers: vec![
            TrackerConfig {
                alignment: UnitQuaternion::from_euler_angles(x, -y, z),
                half_fov_rad: 8f64.to_radians(),
                noise_arcsec: 0.0,
            },
            TrackerConfig {
                alignment: UnitQuaternion::from_euler_angles(-0.3, 1.2, -2.9),
                half_fov_rad: x / 10.0,
                noise_arcsec: w * 1e7,
            },
        ],
    }
}

#[test]
fn io_configurations_round_trip() {
    let config = run_config();
    let json = round_trip(&config);
    // The fields keep their Rust names (the primary values only: the derived cadences and
    // phases are methods, not written).
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys.len(), 17, "{keys:?}");
    for k in ["amplitude_rad", "axis", "base_attitude", "mode", "gyro_bias_rad_s", "seed", "trackers"] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    assert_eq!(v["seed"], u64::MAX);
    // Both trackers round-trip on their own too; the quaternions come back bit for bit.
    for t in &config.trackers {
        round_trip(t);
    }
    let back: RunConfig = serde_json::from_str(&json).unwrap();
    for (a, b) in back.trackers.iter().zip(&config.trackers) {
        assert_eq!(a.alignment.coords.map(f64::to_bits), b.alignment.coords.map(f64::to_bits));
    }
    // The serde form carries the same configuration as the CSV form: reading the CSV of the
    // deserialised value gives the original back.
    let mut csv = Vec::new();
    write_config_csv(&mut csv, &back).unwrap();
    assert_eq!(read_config_csv(csv.as_slice()).unwrap(), config);
}

#[test]
fn io_summaries_round_trip() {
    // Axis statistics of 0, 1, 2 and many residuals (std needs two, mean and RMS one).
    let mut s = Summary::new();
    round_trip(&AxisStatistics::from(&s));
    for (i, x) in AWKWARD.iter().enumerate() {
        s.push(*x);
        let a = AxisStatistics::from(&s);
        let json = round_trip(&a);
        assert_eq!(a.std_arcsec.is_some(), i >= 1, "{json}");
    }
    // A tracker summary of the paper layout (rate cadence 0.37, 15″, 3 h span), with realised
    // statistics from a short simulation.
    let (motion, gyro) = three_axis_scenario();
    let deg = std::f64::consts::PI / 180.0;
    let trackers =
        paper_trackers(motion.base(), motion.axis(), Schedule::new(0.0, 2.0).unwrap(), 8.0 * deg, 3.0 * deg)
            .unwrap();
    for t in &trackers {
        let estimate = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
        let realised = star_residuals(&motion, t, estimate, Span::first(50)).unwrap().summary().focal_plane;
        let summary =
            tracker_summary(&motion, gyro.schedule(), Propagation::Interpolate, t, 10_800.0, realised)
                .unwrap();
        // 50 exposures of the five stars of a paper tracker.
        assert_eq!(summary.realised[summary.perturbed_axis].count, 250);
        let json = round_trip(&summary);
        // The predictions depend on the catalog, which the summary does not carry: they are
        // checked, not recomputed. A perturbed axis against the gains and a negative std are refused.
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let mut axis = v.clone();
        axis["perturbed_axis"] = serde_json::json!(1 - summary.perturbed_axis);
        let e = serde_json::from_value::<TrackerSummary>(axis).unwrap_err().to_string();
        assert!(e.contains("`perturbed_axis` contradicts the other fields"), "{e}");
        let mut std = v.clone();
        std["predicted_std_arcsec"] = serde_json::json!([-1.0, 2.0]);
        let e = serde_json::from_value::<TrackerSummary>(std).unwrap_err().to_string();
        assert!(e.contains("predicted_std_arcsec"), "{e}");
        // The form 0.2.0 wrote, without the two parts: an exact tracker (noise 0), whose
        // pseudonoise part is the whole predicted std. The paper trackers here are exact, so
        // that is also the summary itself.
        let mut old = v.clone();
        let fields = old.as_object_mut().unwrap();
        assert!(
            fields.remove("predicted_pseudonoise_std_arcsec").is_some()
                && fields.remove("noise_arcsec").is_some()
        );
        let back: TrackerSummary = serde_json::from_value(old).unwrap();
        assert_eq!(
            (back.noise_arcsec, back.predicted_pseudonoise_std_arcsec),
            (0.0, summary.predicted_std_arcsec)
        );
        assert_eq!(back, summary);
        let mut noise = v.clone();
        noise["noise_arcsec"] = serde_json::json!(-2.0);
        let e = serde_json::from_value::<TrackerSummary>(noise).unwrap_err().to_string();
        assert!(e.contains("noise_arcsec"), "{e}");
    }
}

#[test]
fn invalid_io_values_are_refused() {
    let config = serde_json::to_value(run_config()).unwrap();
    let edited = |path: &[&str], value: serde_json::Value| {
        let mut v = config.clone();
        let mut at = &mut v;
        for p in path {
            at = match p.parse::<usize>() {
                Ok(i) => &mut at[i],
                Err(_) => &mut at[*p],
            };
        }
        *at = value;
        v.to_string()
    };
    // Not unit: the messages are those of the 3-axis constructors' errors.
    let norm2 = ThreeAxisError::NonUnitVector { parameter: "axis", norm: 2.0 }.to_string();
    refused::<RunConfig>(&edited(&["axis"], serde_json::json!([1.2, 1.6, 0.0])), &norm2);
    let q = ThreeAxisError::NonUnitQuaternion { parameter: "base_attitude", norm: 2.0 }.to_string();
    refused::<RunConfig>(&edited(&["base_attitude"], serde_json::json!([0.0, 0.0, 0.0, 2.0])), &q);
    let q = ThreeAxisError::NonUnitQuaternion { parameter: "alignment", norm: 0.5 }.to_string();
    refused::<RunConfig>(
        &edited(&["trackers", "1", "alignment"], serde_json::json!([0.0, 0.0, 0.0, 0.5])),
        &q,
    );
    refused::<RunConfig>(&edited(&["mode"], serde_json::json!("Spline")), "unknown variant `Spline`");
    refused::<RunConfig>(&edited(&["seed"], serde_json::json!(-1)), "invalid value");
    refused::<RunConfig>(&edited(&["span_s"], serde_json::Value::Null), "invalid type: null");
    // JSON has no NaN or infinity; a number too large for an f64 is refused by the parser.
    refused::<RunConfig>(&edited(&["frequency_hz"], serde_json::json!("inf")), "invalid type: string");
    refused::<TrackerConfig>(
        r#"{"alignment":[0.0,0.0,0.0,1.0],"half_fov_rad":1e999,"noise_arcsec":0.0}"#,
        "number out of range",
    );

    // Axis statistics whose shape no summary has, or negative spreads.
    let axis = |count: u64, mean: &str, std: &str, rms: &str| {
        format!(r#"{{"count":{count},"mean_arcsec":{mean},"std_arcsec":{std},"rms_arcsec":{rms}}}"#)
    };
    let shape = "axis statistics of";
    refused::<AxisStatistics>(&axis(0, "1.0", "null", "null"), shape); // mean without data
    refused::<AxisStatistics>(&axis(1, "1.0", "0.0", "1.0"), "`std_arcsec` must be absent");
    refused::<AxisStatistics>(&axis(2, "1.0", "null", "1.0"), "`std_arcsec` must be present");
    refused::<AxisStatistics>(&axis(3, "null", "1.0", "1.0"), "`mean_arcsec` must be present");
    refused::<AxisStatistics>(&axis(3, "1.0", "1.0", "null"), "`rms_arcsec` must be present");
    let negative = |p: &'static str| Error::Negative { parameter: p, value: -1.0 }.to_string();
    refused::<AxisStatistics>(&axis(3, "1.0", "-1.0", "1.0"), &negative("std_arcsec"));
    refused::<AxisStatistics>(&axis(3, "1.0", "1.0", "-1.0"), &negative("rms_arcsec"));
    // The accepted shapes, as `From<&Summary>` gives them.
    let ok = |json: &str| serde_json::from_str::<AxisStatistics>(json).unwrap();
    assert_eq!(ok(&axis(0, "null", "null", "null")), AxisStatistics::from(&Summary::new()));
    let one: Summary<f64> = [-2.0].into_iter().collect();
    assert_eq!(ok(&axis(1, "-2.0", "null", "2.0")), AxisStatistics::from(&one));
}
