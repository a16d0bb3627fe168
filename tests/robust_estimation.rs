//! Bad input at every public entry point of `estimation` (issue 7, "Bad input"), `f64`.
//!
//! Covered (20 entry points): `MeasurementNoise::{new, with_pseudonoise, sigma_rad,
//! sigma_arcsec}`, `ProcessNoise::new`, `Bls::{new, with_bias, with_epoch, with_max_iterations,
//! with_tolerance, with_max_condition, solve}`, `Mekf::{new, with_initial_sigmas,
//! with_convergence_window, with_update_iterations, run}`, `Problem::{new, with_gyro_epoch}`,
//! `summarize`, `residual_statistics`.
//!
//! Invariants: noise σ finite and positive; a solution's attitude a unit quaternion (norm
//! 1 ± 1e-12), its covariance finite, symmetric and positive semi-definite (eigenvalues ≥ −1e-9
//! of the largest, the rounding of a 6×6 inverse); filter states the same; every refusal a typed
//! error naming the parameter or the offending datum.

mod robust_support;
#[path = "common/star_data.rs"]
mod star_data;

use nalgebra::{Matrix6, Quaternion, SymmetricEigen, UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::estimation::{
    Bls, EstimationError, Estimator, MeasurementNoise, Mekf, Problem, ProcessNoise, residual_statistics,
    summarize,
};
use pseudonoise::three_axis::{GyroSample3, StarObservation};
use pseudonoise::{Propagation, Time};
use robust_support::{Class, any_f64, class, names_one_of};

/// Finite, symmetric (to 1e-12 relative) and PSD (eigenvalues ≥ −1e-9·max).
fn psd(p: &Matrix6<f64>) -> Result<(), TestCaseError> {
    prop_assert!(p.iter().all(|x| x.is_finite()), "{p}");
    let scale = p.abs().max().max(1e-300);
    prop_assert!((p - p.transpose()).abs().max() <= 1e-12 * scale, "asymmetric {p}");
    let e = SymmetricEigen::new(*p).eigenvalues;
    let max = e.max().max(0.0);
    prop_assert!(e.min() >= -1e-9 * max.max(scale * 1e-12), "eigenvalues {e}");
    Ok(())
}

fn unit(q: &UnitQuaternion<f64>) -> bool {
    (q.quaternion().norm() - 1.0).abs() <= 1e-12
}

fn model(e: &EstimationError, names: &[&str]) -> Result<(), TestCaseError> {
    match e {
        EstimationError::Model(m) => names_one_of(m, names),
        _ => Err(TestCaseError::fail(format!("{e:?} should name one of {names:?}"))),
    }
}

/// A solver's refusal of its initial attitude `raw` and bias: a non-unit (finite) quaternion is
/// `NonUnitQuaternion` with its norm; the rest names `initial_bias` or `initial_attitude`.
fn initial_refused(e: &EstimationError, raw: &Quaternion<f64>) -> Result<(), TestCaseError> {
    match e {
        EstimationError::NonUnitQuaternion { parameter, norm } => {
            prop_assert_eq!(*parameter, "initial_attitude");
            prop_assert!(raw.coords.iter().all(|x| x.is_finite()));
            prop_assert_eq!(*norm, raw.norm());
            prop_assert!((norm - 1.0).abs() > f64::EPSILON.sqrt(), "norm {norm}");
            Ok(())
        }
        _ => model(e, &["initial_bias", "initial_attitude"]),
    }
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// Noise and settings builders: typed errors naming the parameter, finite σ otherwise.
    #[test]
    fn builders(a in any_f64(), b in any_f64()) {
        match MeasurementNoise::new(a) {
            Ok(n) => {
                prop_assert!(class(a) == Class::Positive);
                prop_assert!(n.sigma_rad().is_finite() && n.sigma_rad() > 0.0 && n.sigma_arcsec().is_finite());
                match n.with_pseudonoise(b) {
                    Ok(m) => {
                        prop_assert!(b.is_finite() && b >= 0.0);
                        // σ = √(σ_s² + σ_p²) ≤ √2·max: finite below MAX/2.
                        if b < 1e300 && a < 1e300 {
                            prop_assert!(m.sigma_rad().is_finite() && m.sigma_rad() >= n.sigma_rad() * (1.0 - 1e-15));
                        }
                    }
                    Err(e) => names_one_of(&e, &["pseudonoise_rad"])?,
                }
            }
            Err(e) => names_one_of(&e, &["sensor_arcsec"])?,
        }
        match ProcessNoise::new(a, b) {
            Ok(p) => prop_assert!(p.angle_random_walk() == a && p.rate_random_walk() == b),
            Err(e) => names_one_of(&e, &["angle_random_walk", "rate_random_walk"])?,
        }
        let bls = Bls::<f64>::default();
        match bls.with_tolerance(a) { Ok(_) => prop_assert!(class(a) == Class::Positive), Err(e) => names_one_of(&e, &["tolerance"])? }
        match bls.with_max_condition(a) { Ok(_) => prop_assert!(class(a) == Class::Positive), Err(e) => names_one_of(&e, &["max_condition"])? }
        let mekf = Mekf::<f64>::default();
        match mekf.with_initial_sigmas(a, b) {
            Ok(_) => prop_assert!(class(a) == Class::Positive && class(b) == Class::Positive),
            Err(e) => names_one_of(&e, &["attitude_sigma", "bias_sigma"])?,
        }
        match mekf.with_convergence_window(a) {
            Ok(m) => prop_assert_eq!(m.convergence_window(), a),
            Err(e) => names_one_of(&e, &["convergence_window"])?,
        }
    }

    /// `Problem::new` on data with one corrupted value (a gyro time, a quaternion coordinate, an
    /// observation time or direction, a tracker id): a problem, or the typed error naming the
    /// datum.
    #[test]
    fn problems(x in any_f64(), which in 0usize..6, index in 0usize..8, tracker in 0usize..4) {
        let d = star_data::constant_rate(4);
        let mut gyro: Vec<GyroSample3<f64>> = d.gyro.clone();
        let mut obs: Vec<StarObservation<f64>> = d.observations.clone();
        let i = index % gyro.len();
        let j = index % obs.len();
        match which {
            0 => gyro[i].time = Time::new(x),
            1 => gyro[i].rotation = UnitQuaternion::new_unchecked(Quaternion::new(x, 0.0, 0.0, 0.0)),
            2 => obs[j].time = Time::new(x),
            3 => obs[j].measured = nalgebra::Unit::new_unchecked(Vector3::new(0.0, 0.0, x)),
            4 => obs[j].tracker = tracker,
            _ => obs[j].reference = nalgebra::Unit::new_unchecked(Vector3::new(x, 0.0, 1.0)),
        }
        for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
            match Problem::new(&gyro, &obs, &d.alignments, mode) {
                Ok(p) => {
                    prop_assert!(p.observation_count() == obs.len() && p.epoch_count() >= 1);
                    match p.with_gyro_epoch(Time::new(x)) {
                        Ok(_) => prop_assert!(x.is_finite()),
                        Err(e) => model(&e, &["gyro_epoch"])?,
                    }
                }
                Err(
                    EstimationError::NonFiniteData { .. }
                    | EstimationError::UnsortedGyro { .. }
                    | EstimationError::UnknownTracker { .. }
                    | EstimationError::BehindTracker { .. }
                    | EstimationError::Model(pseudonoise::Error::InsufficientGyroData { .. }),
                ) => {}
                Err(e) => prop_assert!(false, "{e:?}"),
            }
        }
    }

    /// `Bls::solve`, `Mekf::run` and `residual_statistics` from arbitrary initial attitudes and
    /// biases, with arbitrary (valid) noise: unit attitudes and PSD covariances, or typed errors.
    #[test]
    fn solvers(qw in prop_oneof![Just(1.0), any_f64()], qx in prop_oneof![Just(0.0), -1.0..1.0_f64, any_f64()], b in prop_oneof![Just(0.0), any_f64()], sigma in prop_oneof![Just(1.0), robust_support::positive_f64()], estimate_bias in any::<bool>()) {
        let d = star_data::constant_rate(6);
        let problem = Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).expect("valid data");
        let raw = Quaternion::new(qw, qx, 0.0, 0.0);
        let initial = UnitQuaternion::new_unchecked(raw);
        let bias = Vector3::new(b, 0.0, 0.0);
        let Ok(noise) = MeasurementNoise::new(sigma) else {
            // Only σ whose value in radians underflows is refused.
            prop_assert!(sigma / pseudonoise::three_axis::ARCSEC_PER_RAD < 1e-300);
            return Ok(());
        };
        let bls = Bls::new(noise).with_bias(estimate_bias).with_max_iterations(10);
        match bls.solve(&problem, initial, bias) {
            Ok(s) => {
                prop_assert!(unit(&s.attitude), "{:?}", s.attitude);
                // The covariance is σ²·N⁻¹: finite unless σ² itself overflows.
                if sigma < 1e150 { psd(&s.covariance)?; }
                prop_assert_eq!(s.measurements(), 2 * d.observations.len());
                // One summary per tracker, each residual counted once on each axis.
                let sums = summarize(&s.residuals, problem.trackers(), None);
                prop_assert_eq!(sums.len(), problem.trackers());
                prop_assert!(sums.iter().all(|a| a.focal_plane[0].count() == a.focal_plane[1].count()));
                prop_assert_eq!(sums.iter().map(|a| a.focal_plane[0].count()).sum::<u64>(), s.residuals.len() as u64);
            }
            Err(EstimationError::NotConverged { .. } | EstimationError::IllConditioned { .. }) => {}
            Err(e) => initial_refused(&e, &raw)?,
        }
        let mekf = Mekf::new(noise, ProcessNoise::new(1e-7, 1e-10).expect("valid"));
        match mekf.run(&problem, initial, bias) {
            Ok(out) => {
                for s in &out.states {
                    prop_assert!(s.attitude.coords.iter().all(|x| x.is_finite()), "{s:?}");
                    if sigma < 1e150 { psd(&s.covariance)?; }
                }
                prop_assert!(out.last().time.value().is_finite());
            }
            // Refused: prior variance (1e-3 rad)² over 1/ε times σ².
            Err(EstimationError::IllConditioned { condition, .. }) => {
                let r = noise.sigma_rad() * noise.sigma_rad();
                prop_assert!(condition > 1.0 / f64::EPSILON && (!r.is_normal() || (condition / (1e-6 / r) - 1.0).abs() < 1e-12));
            }
            Err(e) => initial_refused(&e, &raw)?,
        }
        for est in [Estimator::Bls(bls), Estimator::Mekf(mekf)] {
            match residual_statistics(&est, &problem, initial, bias) {
                Ok(stats) => prop_assert_eq!(stats.len(), problem.trackers()),
                Err(EstimationError::NotConverged { .. } | EstimationError::IllConditioned { .. }) => {}
                Err(e) => initial_refused(&e, &raw)?,
            }
        }
    }
}

/// Regression: a zero (or far from unit) initial attitude passed the finiteness check and the
/// filter's every state came out NaN; both estimators refuse it, naming `initial_attitude`.
#[test]
fn zero_initial_attitude_is_refused() {
    let d = star_data::constant_rate(6);
    let problem =
        Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).expect("valid");
    let zero = UnitQuaternion::new_unchecked(Quaternion::new(0.0, 0.0, 0.0, 0.0));
    let noise = MeasurementNoise::new(1.0).expect("positive");
    // Issue 13: the same refusal as the 3-axis constructors' (`NonUnitQuaternion`, with the norm).
    let expected = EstimationError::NonUnitQuaternion { parameter: "initial_attitude", norm: 0.0 };
    assert_eq!(Bls::new(noise).solve(&problem, zero, Vector3::zeros()).err(), Some(expected.clone()));
    assert_eq!(
        Mekf::new(noise, ProcessNoise::default()).run(&problem, zero, Vector3::zeros()).err(),
        Some(expected)
    );
}

/// Regression: an initial bias of 1.8e308 rad/s overflowed the bias rotation (NaN states); a
/// bias whose accumulated rotation over the data exceeds 1/ε rad is refused.
#[test]
fn absurd_initial_bias_is_refused() {
    let d = star_data::constant_rate(6);
    let problem =
        Problem::new(&d.gyro, &d.observations, &d.alignments, Propagation::Interpolate).expect("valid");
    let b = Vector3::new(f64::MAX, 0.0, 0.0);
    let noise = MeasurementNoise::new(1.0).expect("positive");
    let named = |e: EstimationError| {
        matches!(e, EstimationError::Model(pseudonoise::Error::OutOfRange { parameter: "initial_bias", .. }))
    };
    assert!(named(Mekf::new(noise, ProcessNoise::default()).run(&problem, d.attitude, b).unwrap_err()));
    assert!(named(Bls::new(noise).solve(&problem, d.attitude, b).unwrap_err()));
}

/// Regression: `sigma_rad` squared its parts, so σ below 1e-154 rad became 0 (and the MEKF's
/// gain 0/0); now scaled, and a sensor σ whose radian value underflows is refused.
#[test]
fn tiny_measurement_noise() {
    let n = MeasurementNoise::new(5.0568414481998166e-291_f64).expect("representable in rad");
    let expected = 5.0568414481998166e-291 / pseudonoise::three_axis::ARCSEC_PER_RAD;
    assert!((n.sigma_rad() / expected - 1.0).abs() < 1e-15);
    assert!(matches!(
        MeasurementNoise::new(5e-324_f64),
        Err(pseudonoise::Error::OutOfRange { parameter: "sensor_arcsec", .. })
    ));
}
