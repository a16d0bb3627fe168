//! Tests of the batch least-squares estimator and the multiplicative EKF on synthetic data built
//! here from the data types (constant-rate truth, known stars, seeded white noise).

use nalgebra::{Matrix6, SymmetricEigen, Unit, UnitQuaternion, Vector3, Vector6};
use pseudonoise::estimation::{Bls, EstimationError, MeasurementNoise, Mekf, Problem, ProcessNoise};
use pseudonoise::three_axis::ARCSEC_PER_RAD;
use pseudonoise::three_axis::{GyroSample3, StarObservation};
use pseudonoise::{Error, Propagation, Time};
use std::f64::consts::FRAC_PI_2;

#[path = "common/star_data.rs"]
mod star_data;

/// SplitMix64 + Box–Muller: a small seeded normal generator, independent of the crate's.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / 9_007_199_254_740_992.0
    }
    fn normal(&mut self) -> f64 {
        (-2.0 * self.uniform().ln()).sqrt() * (std::f64::consts::TAU * self.uniform()).cos()
    }
    fn vector(&mut self, sigma: f64) -> Vector3<f64> {
        Vector3::new(self.normal(), self.normal(), self.normal()) * sigma
    }
}

/// A synthetic data set: two trackers with boresights perpendicular to body x and to each other
/// (the paper's geometry), five stars each, observations every `obs_dt` s.
struct Scenario {
    rate: Vector3<f64>,
    bias: Vector3<f64>,
    attitude0: UnitQuaternion<f64>,
    alignments: Vec<UnitQuaternion<f64>>,
    gyro: Vec<GyroSample3<f64>>,
    observations: Vec<StarObservation<f64>>,
}

struct Setup {
    span: f64,
    obs_dt: f64,
    gyro_dt: f64,
    star_sigma: f64,
    arw: f64,
    rate: Vector3<f64>,
    bias: Vector3<f64>,
    seed: u64,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            span: 600.0,
            obs_dt: 2.0,
            gyro_dt: 0.37,
            star_sigma: 0.0,
            arw: 0.0,
            rate: Vector3::new(2e-5, -1e-5, 3e-5),
            bias: Vector3::new(2e-6, -1e-6, 1.5e-6),
            seed: 1,
        }
    }
}

/// True attitude (GCI → body) at time t: constant body rate, `A(t) = exp(−ω t) A₀` (the gyro
/// convention of `GyroSample3`: a body turning at rate ω has increment `exp(−ω dt)`).
fn truth(s: &Scenario, t: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(-s.rate * t) * s.attitude0
}

fn build(setup: &Setup) -> Scenario {
    let mut rng = Rng(setup.seed);
    let attitude0 = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3);
    let alignments = vec![
        UnitQuaternion::from_euler_angles(0.01, -0.02, 0.3),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2)
            * UnitQuaternion::from_euler_angles(-0.015, 0.01, -0.7),
    ];
    let mut s = Scenario {
        rate: setup.rate,
        bias: setup.bias,
        attitude0,
        alignments,
        gyro: Vec::new(),
        observations: Vec::new(),
    };
    // Gyro: reference epoch t_ref = first sample; ARW as a random walk of small rotation vectors.
    let t_ref = -1.0;
    let mut walk = Vector3::zeros();
    let n_gyro = ((setup.span + 2.0) / setup.gyro_dt).ceil() as i64 + 1;
    for k in 0..n_gyro {
        let t = t_ref + k as f64 * setup.gyro_dt;
        if k > 0 {
            walk += rng.vector(setup.arw * setup.gyro_dt.sqrt());
        }
        let r_true = truth(&s, t) * truth(&s, t_ref).inverse();
        let tau = t - t_ref;
        let rotation = UnitQuaternion::from_scaled_axis(-s.bias * tau - walk) * r_true;
        s.gyro.push(GyroSample3 { index: k, time: Time::new(t), rotation });
    }
    // Stars: fixed GCI directions that start inside ±3° of each boresight.
    let offsets = [(0.0, 0.0), (0.03, 0.02), (-0.04, 0.01), (0.02, -0.05), (-0.01, -0.03)];
    let mut stars = Vec::new();
    for (j, a) in s.alignments.iter().enumerate() {
        for (n, &(x, y)) in offsets.iter().enumerate() {
            let d = Unit::new_normalize(Vector3::new(x, y, 1.0));
            let reference = Unit::new_normalize((a * attitude0).inverse() * d.into_inner());
            stars.push((j, n, reference));
        }
    }
    let n_obs = (setup.span / setup.obs_dt).floor() as i64 + 1;
    for k in 0..n_obs {
        let t = k as f64 * setup.obs_dt;
        let att = truth(&s, t);
        for &(j, n, reference) in &stars {
            let v = s.alignments[j] * (att * reference.into_inner());
            let ax = v.x.atan2(v.z) + setup.star_sigma * rng.normal();
            let ay = v.y.atan2(v.z) + setup.star_sigma * rng.normal();
            let measured = Unit::new_normalize(Vector3::new(ax.tan(), ay.tan(), 1.0));
            s.observations.push(StarObservation {
                time: Time::new(t),
                tracker: j,
                star: n,
                measured,
                reference,
            });
        }
    }
    s
}

fn problem(s: &Scenario, mode: Propagation) -> Problem<'_, f64> {
    Problem::new(&s.gyro, &s.observations, &s.alignments, mode).expect("valid synthetic data")
}

/// Error state `(δθ, δb)` of an estimate: `A_true = exp(δθ) Â`, `δb = b − b̂`.
fn error_state(
    truth: &UnitQuaternion<f64>,
    est: &UnitQuaternion<f64>,
    bias: &Vector3<f64>,
    est_bias: &Vector3<f64>,
) -> Vector6<f64> {
    let d = (truth * est.inverse()).scaled_axis();
    let db = bias - est_bias;
    Vector6::new(d.x, d.y, d.z, db.x, db.y, db.z)
}

fn nees(e: &Vector6<f64>, p: &Matrix6<f64>) -> f64 {
    (e.transpose() * p.try_inverse().expect("covariance invertible") * e)[0]
}

/// Wilson–Hilferty quantile of χ²(k) for a standard-normal quantile z (relative error < 1e-3 for
/// k ≥ 30, far inside the margins used here).
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

fn perturbed(q: UnitQuaternion<f64>, angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(Vector3::new(0.6, -0.48, 0.64) * angle) * q
}

fn noise(arcsec: f64) -> MeasurementNoise<f64> {
    MeasurementNoise::new(arcsec).expect("positive noise")
}

// ---------------------------------------------------------------- BLS

/// Noise-free data, no vibration, constant rate and bias: the BLS recovers attitude and bias from
/// a start 0.01 rad and 2.7e-6 rad/s off. The truth is an exact solution of the model (constant-
/// rate propagation is exact for either mode), so the only error left is rounding: attitude
/// ~1e-16 rad per evaluation, bias that divided by the 600 s span; tolerances are 100× those.
#[test]
fn bls_noise_free_recovers_attitude_and_bias() {
    let s = build(&Setup::default());
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let p = problem(&s, mode);
        let sol = Bls::new(noise(1.0))
            .with_bias(true)
            .solve(&p, perturbed(truth(&s, 0.0), 0.01), Vector3::zeros())
            .expect("converges");
        let e = error_state(&truth(&s, 0.0), &sol.attitude, &s.bias, &sol.bias);
        assert!(e.fixed_rows::<3>(0).norm() < 1e-13, "{mode:?}: attitude error {e}");
        assert!(e.fixed_rows::<3>(3).norm() < 1e-16, "{mode:?}: bias error {e}");
        assert!(sol.iterations <= 8, "quadratic convergence expected, took {}", sol.iterations);
        let worst = sol.residuals.iter().map(|r| r.residual_arcsec.amax()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "post-fit residual {worst} arcsec");
    }
}

/// Attitude only, at a later epoch, with the true bias supplied: recovers the epoch attitude.
#[test]
fn bls_attitude_only_at_an_epoch() {
    let s = build(&Setup::default());
    let p = problem(&s, Propagation::Interpolate);
    let epoch = Time::new(300.0);
    let sol =
        Bls::new(noise(1.0)).with_epoch(epoch).solve(&p, perturbed(truth(&s, 300.0), 0.05), s.bias).unwrap();
    assert_eq!(sol.parameters, 3);
    assert!(truth(&s, 300.0).angle_to(&sol.attitude) < 1e-13);
    assert_eq!(sol.covariance.fixed_view::<3, 3>(3, 3).norm(), 0.0);
}

/// White star noise only (σ = 2 arcsec): the post-fit residuals satisfy E[Σr²] = σ²(n − p)
/// (linear least-squares theory). Pooled over 200 seeded runs with n = 40 scalars each, so the
/// factor (1 − p/n) = 0.85 (p = 6) or 0.925 (p = 3) is far from 1; the pooled sum is χ²(200·(n−p))
/// to first order, and the bounds are its 99.99 % quantiles (z = ±3.9).
#[test]
fn bls_post_fit_residuals_match_sigma_sqrt_one_minus_p_over_n() {
    let sigma = 2.0;
    for bias in [true, false] {
        let mut sum = 0.0;
        let mut dof = 0.0;
        let mut nees_sum = 0.0;
        let runs = 200;
        for seed in 0..runs {
            let setup = Setup {
                span: 20.0,
                obs_dt: 20.0,
                star_sigma: sigma / ARCSEC_PER_RAD,
                seed,
                ..Setup::default()
            };
            let s = build(&setup);
            let p = problem(&s, Propagation::Interpolate);
            let start_bias = if bias { Vector3::zeros() } else { s.bias };
            let sol = Bls::new(noise(sigma))
                .with_bias(bias)
                .solve(&p, perturbed(truth(&s, 0.0), 1e-3), start_bias)
                .unwrap();
            let n = sol.measurements() as f64;
            assert_eq!(n, 40.0);
            sum +=
                sol.residuals.iter().map(|r| r.residual_arcsec.norm_squared()).sum::<f64>() / (sigma * sigma);
            dof += n - sol.parameters as f64;
            // Covariance consistency: the estimate error against the reported covariance.
            let e = error_state(&truth(&s, 0.0), &sol.attitude, &s.bias, &sol.bias);
            let k = sol.parameters;
            let c = sol.covariance.view((0, 0), (k, k)).into_owned();
            let ek = e.rows(0, k).into_owned();
            nees_sum += (ek.transpose() * c.try_inverse().unwrap() * &ek)[0];
        }
        let (lo, hi) = (chi2_quantile(dof, -3.9), chi2_quantile(dof, 3.9));
        assert!(sum > lo && sum < hi, "bias={bias}: Σr²/σ² = {sum}, dof {dof}, bounds [{lo}, {hi}]");
        // Without the (1 − p/n) factor the expectation would be 200·40 = 8000, outside the bounds.
        assert!(hi < 8000.0);
        let k = if bias { 6.0 } else { 3.0 } * runs as f64;
        let (lo, hi) = (chi2_quantile(k, -3.9), chi2_quantile(k, 3.9));
        assert!(nees_sum > lo && nees_sum < hi, "bias={bias}: Σ NEES = {nees_sum}, bounds [{lo}, {hi}]");
    }
}

/// Post-fit statistics are reported per tracker and axis, and match the residual list.
#[test]
fn bls_statistics_per_tracker_axis() {
    let s = build(&Setup { star_sigma: 1.0 / ARCSEC_PER_RAD, span: 100.0, ..Setup::default() });
    let p = problem(&s, Propagation::Interpolate);
    let sol = Bls::new(noise(1.0)).with_bias(true).solve(&p, truth(&s, 0.0), Vector3::zeros()).unwrap();
    assert_eq!(sol.statistics.len(), 2);
    for (j, st) in sol.statistics.iter().enumerate() {
        let xs: Vec<f64> = sol
            .residuals
            .iter()
            .filter(|r| r.observation.tracker == j)
            .map(|r| r.residual_arcsec.x)
            .collect();
        assert_eq!(st.focal_plane[0].count() as usize, xs.len());
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((st.focal_plane[0].mean().unwrap() - mean).abs() < 1e-12);
        // σ = 1 arcsec; 255 samples give the std to ≈ 5 %.
        assert!(
            (st.focal_plane[1].std().unwrap() - 1.0).abs() < 0.25,
            "{}",
            st.focal_plane[1].std().unwrap()
        );
    }
}

#[test]
fn bls_rejects_unobservable_problems() {
    let s = build(&Setup { span: 10.0, ..Setup::default() });
    let start = truth(&s, 0.0);
    // One observation: 2 scalar measurements for 3 parameters.
    let one = &s.observations[..1];
    let p = Problem::new(&s.gyro, one, &s.alignments, Propagation::Interpolate).unwrap();
    assert_eq!(
        Bls::new(noise(1.0)).solve(&p, start, s.bias),
        Err(EstimationError::TooFewObservations { measurements: 2, parameters: 3 })
    );
    // Ten stars at a single time: attitude fine, bias not.
    let single = &s.observations[..10];
    let p = Problem::new(&s.gyro, single, &s.alignments, Propagation::Interpolate).unwrap();
    assert!(Bls::new(noise(1.0)).solve(&p, start, s.bias).is_ok());
    assert_eq!(
        Bls::new(noise(1.0)).with_bias(true).solve(&p, start, s.bias),
        Err(EstimationError::TooFewEpochs { epochs: 1 })
    );
    // The same star at every time: the rotation about its direction is unobservable.
    let same: Vec<_> = s.observations.iter().filter(|o| o.tracker == 0 && o.star == 1).copied().collect();
    let p = Problem::new(&s.gyro, &same, &s.alignments, Propagation::Interpolate).unwrap();
    assert_eq!(Bls::new(noise(1.0)).solve(&p, start, s.bias), Err(EstimationError::CollinearStars));
    // Condition limit: a well-posed problem rejected by an absurdly strict limit.
    let p = problem(&s, Propagation::Interpolate);
    let strict = Bls::new(noise(1.0)).with_bias(true).with_max_condition(1.0).unwrap();
    assert!(matches!(strict.solve(&p, start, s.bias), Err(EstimationError::IllConditioned { .. })));
    // Two stars 1e-9 rad apart: not collinear to rounding, but the normal matrix is near-singular.
    let mut near = vec![s.observations[0], s.observations[0]];
    let r = near[1].reference.into_inner() + Vector3::new(1e-9, 0.0, 0.0);
    near[1].reference = Unit::new_normalize(r);
    let p = Problem::new(&s.gyro, &near, &s.alignments, Propagation::Interpolate).unwrap();
    assert!(matches!(
        Bls::new(noise(1.0)).solve(&p, start, s.bias),
        Err(EstimationError::IllConditioned { .. })
    ));
    // Iteration limit.
    let p = problem(&s, Propagation::Interpolate);
    let short = Bls::new(noise(1.0)).with_max_iterations(1);
    assert!(matches!(
        short.solve(&p, perturbed(start, 0.1), s.bias),
        Err(EstimationError::NotConverged { iterations: 1, .. })
    ));
    // Bad settings.
    assert!(matches!(Bls::<f64>::default().with_tolerance(0.0), Err(Error::NonPositive { .. })));
    assert!(matches!(MeasurementNoise::new(f64::NAN), Err(Error::NonFinite { .. })));
}

#[test]
fn problem_rejects_bad_data() {
    let s = build(&Setup { span: 10.0, ..Setup::default() });
    let mode = Propagation::Interpolate;
    let al = &s.alignments;
    assert_eq!(
        Problem::new(&s.gyro[..1], &s.observations, al, mode).unwrap_err(),
        EstimationError::TooFewGyroSamples { count: 1 }
    );
    let mut g = s.gyro.clone();
    g.swap(3, 4);
    assert_eq!(
        Problem::new(&g, &s.observations, al, mode).unwrap_err(),
        EstimationError::UnsortedGyro { index: 4 }
    );
    let mut g = s.gyro.clone();
    g[2].time = Time::new(f64::NAN);
    assert!(matches!(
        Problem::new(&g, &s.observations, al, mode),
        Err(EstimationError::NonFiniteData { .. })
    ));
    assert!(matches!(
        Problem::new(&s.gyro, &s.observations, &al[..1], mode),
        Err(EstimationError::UnknownTracker { tracker: 1, trackers: 1, .. })
    ));
    let mut o = s.observations.clone();
    o[0].measured = -o[0].measured;
    assert!(matches!(
        Problem::new(&s.gyro, &o, al, mode),
        Err(EstimationError::BehindTracker { index: 0, .. })
    ));
    assert!(matches!(
        Problem::new(&s.gyro, &[], al, mode),
        Err(EstimationError::TooFewObservations { measurements: 0, .. })
    ));
    // Gyro coverage: interpolation needs a sample at or before the observation; extrapolation
    // needs two.
    let late = &s.gyro[3..];
    assert!(matches!(
        Problem::new(late, &s.observations, al, mode),
        Err(EstimationError::Model(Error::InsufficientGyroData { mode: Propagation::Interpolate, .. }))
    ));
    let early = &s.gyro[..4]; // up to t = 0.11 s, observations up to 10 s
    assert!(matches!(
        Problem::new(early, &s.observations, al, Propagation::Extrapolate),
        Err(EstimationError::Model(Error::InsufficientGyroData { mode: Propagation::Extrapolate, .. }))
    ));
}

// ---------------------------------------------------------------- MEKF

fn mekf(arcsec: f64, arw: f64, att_sigma: f64, bias_sigma: f64) -> Mekf<f64> {
    Mekf::new(noise(arcsec), ProcessNoise::new(arw, 0.0).unwrap())
        .with_initial_sigmas(att_sigma, bias_sigma)
        .unwrap()
}

/// Noise-free data, no vibration: from a start 0.01 rad and 2.7e-6 rad/s off, the filter (with
/// iterated updates, so the first update's measurement linearisation error is not frozen in) ends
/// at the truth to ~1e-12 rad and ~5e-15 rad/s after 600 s (measured: 1.1e-12 rad, 5.6e-15 rad/s
/// interpolating). What remains is not rounding but the propagation's linearisation in the first
/// epochs, while the bias is still unknown (second order in δb·Δt ≈ 5e-6 rad), decaying as the
/// gain does (measured: attitude error ∝ 1/T, bias error ∝ 1/T² over spans of 300–2400 s); the
/// tolerances are 10× the measured values, ten orders of magnitude below the initial error.
#[test]
fn mekf_noise_free_recovers_attitude_and_bias() {
    let s = build(&Setup::default());
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let p = problem(&s, mode);
        let out = mekf(1e-3, 0.0, 0.02, 1e-5)
            .with_update_iterations(3)
            .run(&p, perturbed(truth(&s, 0.0), 0.01), Vector3::zeros())
            .unwrap();
        let last = out.last();
        let e = error_state(&truth(&s, last.time.value()), &last.attitude, &s.bias, &last.bias);
        println!(
            "{mode:?}: attitude {:e} rad, bias {:e} rad/s",
            e.fixed_rows::<3>(0).norm(),
            e.fixed_rows::<3>(3).norm()
        );
        assert!(e.fixed_rows::<3>(0).norm() < 1e-11, "{mode:?}: {e}");
        assert!(e.fixed_rows::<3>(3).norm() < 5e-14, "{mode:?}: {e}");
    }
}

/// White star noise (1 arcsec) and angle random walk in the gyro: the filter is consistent. Over
/// 40 seeded runs whose initial errors are drawn from P₀, the summed NEES at three times is
/// χ²(6·40) distributed; the bounds are its 99.99 % quantiles (z = ±3.9). A filter whose
/// covariance were off by a factor 1.5 would fail them (Σ NEES ≈ 160 or 360 vs [164, 335]).
#[test]
fn mekf_is_consistent_nees_within_chi2_bounds() {
    run_nees(40, 300.0);
}

/// The same consistency check with 400 runs over 1200 s each (about 3 s in the dev profile; measured
/// Σ NEES 2449, 2441, 2404 at 10, 600, 1200 s against the χ²(2400) bounds [2139, 2680]):
/// `cargo test --test estimation -- --ignored mekf_nees_large_monte_carlo`.
#[test]
#[ignore]
fn mekf_nees_large_monte_carlo() {
    run_nees(400, 1200.0);
}

fn run_nees(runs: u64, span: f64) {
    let sigma = 1.0;
    let arw = 1e-6;
    let (att0, bias0) = (1e-3, 1e-6);
    let checkpoints = [10.0, span / 2.0, span];
    let mut sums = [0.0; 3];
    for seed in 0..runs {
        let setup = Setup {
            span,
            star_sigma: sigma / ARCSEC_PER_RAD,
            arw,
            seed: 1000 + seed,
            gyro_dt: 1.0,
            ..Setup::default()
        };
        let s = build(&setup);
        let p = problem(&s, Propagation::Interpolate);
        let mut rng = Rng(77 + seed);
        let start = UnitQuaternion::from_scaled_axis(-rng.vector(att0)) * truth(&s, 0.0);
        let b0 = s.bias + rng.vector(bias0);
        let out = mekf(sigma, arw, att0, bias0).run(&p, start, b0).unwrap();
        for (c, sum) in checkpoints.iter().zip(sums.iter_mut()) {
            let st = out.states.iter().find(|st| (st.time.value() - c).abs() <= 1.0).unwrap();
            // The gyro walk shifts the truth seen through the gyro; compare with the attitude
            // truth itself, which is what the filter estimates.
            let e = error_state(&truth(&s, st.time.value()), &st.attitude, &s.bias, &st.bias);
            *sum += nees(&e, &st.covariance);
        }
    }
    let k = 6.0 * runs as f64;
    let (lo, hi) = (chi2_quantile(k, -3.9), chi2_quantile(k, 3.9));
    for (c, sum) in checkpoints.iter().zip(sums) {
        println!("t = {c}: Σ NEES = {sum:.1} over {runs} runs, bounds [{lo:.1}, {hi:.1}]");
        assert!(sum > lo && sum < hi, "t = {c}: Σ NEES = {sum}, bounds [{lo}, {hi}]");
    }
}

/// Bias recovered within its predicted covariance: one 1800 s run with star noise and ARW; the
/// bias error's Mahalanobis distance is below the χ²(3) 99.9 % point (16.27).
#[test]
fn mekf_recovers_bias_within_covariance() {
    let setup =
        Setup { span: 1800.0, star_sigma: 1.0 / ARCSEC_PER_RAD, arw: 1e-6, gyro_dt: 1.0, ..Setup::default() };
    let s = build(&setup);
    let p = problem(&s, Propagation::Interpolate);
    let out = mekf(1.0, 1e-6, 1e-3, 1e-5).run(&p, perturbed(truth(&s, 0.0), 1e-3), Vector3::zeros()).unwrap();
    let last = out.last();
    let db = s.bias - last.bias;
    let pb = last.covariance.fixed_view::<3, 3>(3, 3).into_owned();
    let d2 = (db.transpose() * pb.try_inverse().unwrap() * db)[0];
    assert!(d2 < 16.27, "bias Mahalanobis² {d2}, error {db}");
    // And the bias is actually learned: its σ shrank far below the initial 1e-5 rad/s.
    assert!(pb.diagonal().max().sqrt() < 1e-7);
}

/// Over three hours (the paper's span: 5400 times × 10 stars) the covariance stays exactly
/// symmetric and positive definite, and the statistics omit the 200 s convergence window.
#[test]
fn mekf_covariance_stays_symmetric_positive_definite() {
    let setup = Setup {
        span: 10_800.0,
        star_sigma: 1.0 / ARCSEC_PER_RAD,
        arw: 1e-7,
        gyro_dt: 0.5,
        ..Setup::default()
    };
    let s = build(&setup);
    let p = problem(&s, Propagation::Interpolate);
    let out = Mekf::new(noise(1.0), ProcessNoise::new(1e-7, 1e-11).unwrap())
        .run(&p, perturbed(truth(&s, 0.0), 1e-3), Vector3::zeros())
        .unwrap();
    for st in out.states.iter().step_by(97).chain(std::iter::once(out.last())) {
        let c = st.covariance;
        assert_eq!(c, c.transpose(), "exactly symmetric at t = {}", st.time.value());
        let min = SymmetricEigen::new(c).eigenvalues.min();
        assert!(min > 0.0, "positive definite at t = {}: λmin {min}", st.time.value());
    }
    // Window: observations at t < 200 s are omitted, 100 times × 5 stars per tracker.
    let total = s.observations.iter().filter(|o| o.tracker == 0).count() as u64;
    assert_eq!(out.pre_update_statistics[0].focal_plane[0].count(), total - 500);
    assert_eq!(out.post_update_statistics[1].focal_plane[1].count(), total - 500);
    // With 1 arcsec white noise, pre-update residuals are a little larger than σ, post-update a
    // little smaller (the update fits part of the noise); 26 000 samples give each std to 0.5 %.
    let pre = out.pre_update_statistics[0].focal_plane[0].std().unwrap();
    let post = out.post_update_statistics[0].focal_plane[0].std().unwrap();
    assert!(post < 1.0 && pre > 1.0 && pre < 1.1, "pre {pre}, post {post}");
}

#[test]
fn mekf_rejects_bad_settings() {
    assert!(matches!(ProcessNoise::new(-1.0, 0.0), Err(Error::Negative { .. })));
    assert!(matches!(Mekf::<f64>::default().with_initial_sigmas(0.0, 1.0), Err(Error::NonPositive { .. })));
    assert!(matches!(
        Mekf::<f64>::default().with_convergence_window(f64::INFINITY),
        Err(Error::NonFinite { .. })
    ));
}

/// The one-call entry point returns the estimators' own statistics.
#[test]
fn residual_statistics_matches_the_estimators() {
    use pseudonoise::estimation::{Estimator, residual_statistics};
    let s = build(&Setup { span: 400.0, star_sigma: 1.0 / ARCSEC_PER_RAD, ..Setup::default() });
    let p = problem(&s, Propagation::Interpolate);
    let start = perturbed(truth(&s, 0.0), 1e-3);
    let ekf = Mekf::new(noise(1.0), ProcessNoise::default());
    let direct = ekf.run(&p, start, Vector3::zeros()).unwrap().pre_update_statistics;
    assert_eq!(residual_statistics(&Estimator::Mekf(ekf), &p, start, Vector3::zeros()).unwrap(), direct);
    let bls = Bls::new(noise(1.0)).with_bias(true);
    let direct = bls.solve(&p, start, Vector3::zeros()).unwrap().statistics;
    assert_eq!(residual_statistics(&Estimator::Bls(bls), &p, start, Vector3::zeros()).unwrap(), direct);
    // The first 200 s are omitted for the filter: 101 of 201 times remain (t = 200 … 400 s).
    assert_eq!(
        residual_statistics(&Estimator::Mekf(ekf), &p, start, Vector3::zeros()).unwrap()[0].focal_plane[0]
            .count(),
        505
    );
}

/// With vibration: a sinusoidal oscillation about body x (A = 10 arcsec, f = π/3 Hz, the paper's),
/// ideal gyro and stars, observations every 2 s for 3 hours, BLS (attitude only) with interpolated
/// rates. The post-fit residual std on the perturbed focal-plane axis (`atan2(y, z)` for both
/// trackers, whose x axes are body x) follows the 1-D analytic curve for interpolation,
/// `σ²/A² = ½[5/3 + (1/3)cos Δ − 4(1 − cos Δ)/Δ²]`, `Δ = 2πc` (docs/theory.md; the common brief's
/// derivation), at cadences away from resonance. 5400 random phases would give the std to 1 %
/// (1/√(2n)); these quasi-random ones agree to 0.03 % (measured), and the tolerance is 1 %.
/// (Figure 9's similarity to Figure 5.) The non-perturbed axis carries 1–5·10⁻⁴ A (printed).
#[test]
fn bls_residuals_with_vibration_follow_the_analytic_curve() {
    let amp = 10.0 / ARCSEC_PER_RAD;
    let omega = 2.0 * std::f64::consts::PI * (std::f64::consts::PI / 3.0);
    let period = 2.0 * std::f64::consts::PI / omega;
    let theta = |t: f64| amp * (omega * t + 0.3).sin();
    let attitude0 = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.3);
    // Passive rotation by θ about x (eq. 9) composed with the constant attitude.
    let at = |t: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -theta(t)) * attitude0;
    let alignments = star_data::alignments();
    for c in [0.3, 0.77, 1.6, 3.3] {
        let dt = c * period;
        let span = 10_800.0;
        let gyro = star_data::gyro(at, -dt, dt, ((span + 2.0 * dt) / dt) as i64 + 2);
        let observations = star_data::observations(at, attitude0, &alignments, 5400);
        let p = Problem::new(&gyro, &observations, &alignments, Propagation::Interpolate).unwrap();
        let sol = Bls::new(noise(1.0)).solve(&p, perturbed(attitude0, 1e-4), Vector3::zeros()).unwrap();
        let delta = 2.0 * std::f64::consts::PI * c;
        let analytic =
            (0.5 * (5.0 / 3.0 + delta.cos() / 3.0 - 4.0 * (1.0 - delta.cos()) / (delta * delta))).sqrt();
        for (j, st) in sol.statistics.iter().enumerate() {
            let std = st.focal_plane[1].std().unwrap() / 10.0;
            let other = st.focal_plane[0].std().unwrap() / 10.0;
            println!(
                "c = {c}: tracker {j}: perturbed-axis std {std:.4} A (analytic {analytic:.4}), other axis {other:.2e} A"
            );
            assert!((std / analytic - 1.0).abs() < 0.01, "c = {c}, tracker {j}: {std} vs {analytic}");
        }
    }
}
