//! Near-degenerate geometry (issue 7, "Numerical accuracy"): stars next to the boresight,
//! nearly collinear star sets in the BLS, a near-singular MEKF covariance. Each test states what
//! "graceful" means for it and why its tolerance is what it is.

#[path = "common/star_data.rs"]
mod star_data;

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
use pseudonoise::estimation::{Bls, EstimationError, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::three_axis::{
    Gyro3, GyroPropagated, SingleAxisOscillation, StarObservation, StarTracker, focal_plane_angles,
    star_residuals,
};
use pseudonoise::{Propagation, Schedule, Sinusoid, Span, Time};

/// Stars 1e-8 … 1e-3 rad from the boresight: the focal-plane angles of the direction
/// `(sin ρ cos α, sin ρ sin α, cos ρ)` are `atan(tan ρ cos α)` and `atan(tan ρ sin α)` (the
/// projections on the x–z and y–z planes, an independent formula: no atan2 of small
/// differences). Graceful = relative error at rounding level: `atan2(x, z)` of correctly
/// rounded `x`, `z` is accurate to a few ulps of the angle, so 1e-14 relative (≈ 50 ulps;
/// measured worst 3.4e-16).
#[test]
fn focal_plane_angles_next_to_the_boresight() {
    let mut worst = 0.0_f64;
    for k in 0..=50 {
        let rho = 10f64.powf(-8.0 + 5.0 * k as f64 / 50.0);
        for j in 0..12 {
            let alpha = 0.1 + j as f64 * std::f64::consts::TAU / 12.0;
            let v = Vector3::new(rho.sin() * alpha.cos(), rho.sin() * alpha.sin(), rho.cos());
            let a = focal_plane_angles(&v);
            let ex = (rho.tan() * alpha.cos()).atan();
            let ey = (rho.tan() * alpha.sin()).atan();
            for (got, want) in [(a.x, ex), (a.y, ey)] {
                let err = (got - want).abs() / rho;
                worst = worst.max(err);
                assert!(err < 1e-14, "ρ={rho:e} α={alpha}: {got:e} vs {want:e}");
            }
        }
    }
    println!("worst relative error {worst:e}");
}

/// Star residuals for stars 1e-8 … 1e-3 rad off the boresight of a tracker looking along body
/// y, the oscillation about body x (so the tracker's y angle is the perturbed axis): the residual
/// on that axis equals the 1-D pseudonoise `p` (attitude error about x) for every star, to first
/// order in the amplitude; the other axis carries `x·y/(x² + z²)·p ≤ ρ²·p` (docs/conventions.md).
/// Graceful = finite and accurate for stars arbitrarily close to the boresight: with amplitude
/// 15″ (7.3e-5 rad) the second-order terms are ≲ A² ≈ 5e-9 of p, so the tolerance on the
/// perturbed axis is 1e-6 of A (in arcsec: 1.5e-5″), and ρ²|p| + 1e-6 A on the other.
#[test]
fn residuals_of_stars_next_to_the_boresight() {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let amp = 15.0 * arcsec;
    let base = UnitQuaternion::identity();
    let v = Sinusoid::new(amp, 1.0 / 6.0, 0.3).expect("valid");
    let m = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid");
    // Tracker axes in body coordinates: x_t = body x, y_t = body z... rows of the alignment.
    // Boresight (third row) = body y; tracker x = body x (the oscillation axis).
    let alignment = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    let to_gci = |t: Vector3<f64>| -> Unit<Vector3<f64>> { Unit::new_normalize(alignment.transpose() * t) };
    let mut catalog = Vec::new();
    for k in 0..6 {
        let rho = 10f64.powi(-8 + k);
        catalog.push(to_gci(Vector3::new(rho.sin() * 0.6, rho.sin() * 0.8, rho.cos())));
    }
    let tracker =
        StarTracker::new(Schedule::new(0.0, 2.0).expect("valid"), alignment, 0.05, catalog.clone(), &base)
            .expect("valid tracker");
    let gyro = Gyro3::ideal(Schedule::new(0.0, 1.37).expect("valid")).with_reference(0.0).expect("valid");
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let est = GyroPropagated::exact(&m, gyro, mode);
        let mut n = 0;
        for r in star_residuals(&m, &tracker, est, Span::first(200)).expect("covered") {
            n += 1;
            let p = r.attitude_error_arcsec.expect("a simulated residual").x;
            assert!(r.residual_arcsec.iter().all(|x| x.is_finite()) && p.is_finite());
            let rho = 10f64.powi(-8 + r.observation.star as i32);
            // Perturbed axis: the y angle moves by ∓p (sign fixed by the layout).
            assert!((r.residual_arcsec.y.abs() - p.abs()).abs() < 1e-6 * 15.0, "{r:?}");
            assert!(r.residual_arcsec.x.abs() <= rho * rho * p.abs() + 1e-6 * 15.0, "{r:?}");
        }
        assert_eq!(n, 6 * 200);
    }
}

/// Stars all within `spread` rad of one direction (two trackers, five stars each, as the
/// estimation data set but squeezed): the rotation about that direction is barely observable.
/// Graceful = the BLS refuses (`CollinearStars` / `IllConditioned` / `NotConverged`, all typed)
/// or returns a solution whose
/// covariance shows it: the true attitude error lies within 6σ of the reported covariance on
/// every axis (noise-free data, so the error is the solver's own), never a confident wrong
/// answer. 6σ: a χ² bound far beyond rounding for the noise-free case.
#[test]
fn nearly_collinear_stars_in_the_bls() {
    let attitude = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3);
    let rate = Vector3::new(2e-5, -1e-5, 3e-5);
    let at = |t: f64| UnitQuaternion::from_scaled_axis(-rate * t) * attitude;
    let gyro = star_data::gyro(at, -1.0, 0.37, 40);
    for spread in [1e-6, 1e-8, 1e-10, 0.0] {
        // One tracker, five stars within `spread` of its boresight.
        let offsets = [(0.0, 0.0), (1.0, 0.3), (-0.7, 0.5), (0.2, -1.0), (-0.4, -0.6)];
        let mut obs = Vec::new();
        for k in 0..5 {
            let t = 2.0 * k as f64;
            for (n, &(x, y)) in offsets.iter().enumerate() {
                let d = Unit::new_normalize(Vector3::new(x * spread, y * spread, 1.0));
                let reference = Unit::new_normalize(attitude.inverse() * d.into_inner());
                let measured = Unit::new_normalize(at(t) * reference.into_inner());
                obs.push(StarObservation { time: Time::new(t), tracker: 0, star: n, measured, reference });
            }
        }
        let problem = Problem::new(&gyro, &obs, &[UnitQuaternion::identity()], Propagation::Interpolate)
            .expect("valid data");
        let start = UnitQuaternion::from_scaled_axis(Vector3::new(1e-4, -2e-4, 3e-4)) * attitude;
        let noise = MeasurementNoise::new(1.0).expect("positive");
        match Bls::new(noise).solve(&problem, start, Vector3::zeros()) {
            Ok(s) => {
                // Error angle φ with truth = exp(φ)·estimate, in body axes at the epoch.
                let err = (at(s.epoch.value()) * s.attitude.inverse()).scaled_axis();
                let c = s.covariance.fixed_view::<3, 3>(0, 0).into_owned();
                let eig = nalgebra::SymmetricEigen::new(c);
                for (i, &lambda) in eig.eigenvalues.iter().enumerate() {
                    let e = eig.eigenvectors.column(i).dot(&err).abs();
                    assert!(
                        lambda >= 0.0 && e <= 6.0 * lambda.sqrt() + 1e-12,
                        "spread {spread:e}: axis error {e:e} vs σ {:e}",
                        lambda.sqrt()
                    );
                }
                println!("spread {spread:e}: solved, largest σ {:e} rad", eig.eigenvalues.max().sqrt());
            }
            // Refusals: collinear references, a scaled condition number beyond the limit, or no
            // convergence (the step about the unobservable axis never shrinks below tolerance).
            Err(
                e @ (EstimationError::CollinearStars
                | EstimationError::IllConditioned { .. }
                | EstimationError::NotConverged { .. }),
            ) => {
                println!("spread {spread:e}: refused, {e}");
            }
            Err(e) => panic!("spread {spread:e}: unexpected {e:?}"),
        }
    }
}

/// A near-singular MEKF: tiny initial covariance, zero process noise, huge measurement noise,
/// or a single star (one axis unobserved at every time). Graceful = every state finite, its
/// covariance symmetric and positive semi-definite (eigenvalues ≥ −1e-9 of the largest: the
/// rounding of the scalar updates) — or a clear refusal (`IllConditioned` when the prior
/// variance exceeds 1/ε times the measurement variance).
#[test]
fn near_singular_mekf_covariance() {
    let d = star_data::constant_rate(20);
    let single: Vec<StarObservation<f64>> =
        d.observations.iter().filter(|o| o.star == 0 && o.tracker == 0).copied().collect();
    let cases: [(&str, f64, f64, f64, f64, bool); 5] = [
        ("tiny prior", 1e-150, 1e-150, 1.0, 0.0, false),
        ("zero process noise", 1e-3, 1e-6, 1.0, 0.0, false),
        ("huge measurement noise", 1e-3, 1e-6, 1e300, 0.0, false),
        ("one star", 1e-3, 1e-6, 1.0, 1e-7, true),
        ("prior ≫ noise", 1.0, 1e-6, 1e-9, 0.0, false),
    ];
    for (name, att, bias, sensor, arw, one_star) in cases {
        let obs = if one_star { &single } else { &d.observations };
        let problem = Problem::new(&d.gyro, obs, &d.alignments, Propagation::Interpolate).expect("valid");
        let mekf = Mekf::new(
            MeasurementNoise::new(sensor).expect("positive"),
            ProcessNoise::new(arw, 0.0).expect("valid"),
        )
        .with_initial_sigmas(att, bias)
        .expect("positive");
        match mekf.run(&problem, d.attitude, Vector3::zeros()) {
            Ok(out) => {
                for s in &out.states {
                    let p = s.covariance;
                    assert!(
                        p.iter().all(|x| x.is_finite()) && s.attitude.coords.iter().all(|x| x.is_finite()),
                        "{name}: {s:?}"
                    );
                    assert_eq!(p, p.transpose(), "{name}: asymmetric");
                    let e = nalgebra::SymmetricEigen::new(p).eigenvalues;
                    assert!(e.min() >= -1e-9 * e.max().max(0.0), "{name}: eigenvalues {e}");
                }
            }
            Err(EstimationError::IllConditioned { condition, limit }) => {
                assert!(condition > limit, "{name}");
                assert_eq!(name, "prior ≫ noise", "only the last case may be refused");
            }
            Err(e) => panic!("{name}: {e:?}"),
        }
    }
}
