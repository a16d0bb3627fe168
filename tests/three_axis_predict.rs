//! The 3-axis prediction per tracker axis (`three_axis::predict_tracker`, docs/theory.md, "3-axis
//! prediction per tracker axis") against the 3-axis simulation (`star_residuals` with the exact
//! gyro propagation), at geometries where a star's gain depends on its place in the field of
//! view, and the gain itself against a rotation computed here.
//!
//! Tolerances. Each check compares a pooled sample statistic over `n` exposures (each with all
//! the tracker's stars) with the prediction. Treating the exposures as independent draws (the
//! stars of one exposure share the pseudonoise, so counting exposures rather than residuals is
//! the conservative choice), the sample std has standard error at most `s·√((κ − 1)/(4n))` and the
//! sample mean at most `s/√n`, with `s` the sample std and `κ` the sample kurtosis of the pooled
//! residuals (a variance over exposures of per-exposure averages never exceeds the pooled
//! variance of the terms). The checks allow five of those plus the second-order terms the
//! prediction leaves out, bounded in docs/theory.md by `A·rms(p)` (A in radians; 1e-4 of the
//! pseudonoise at 15″). Each check also shows that the boresight-gain model (`|g₀|·σ_p`, what
//! `io::tracker_summary` printed before) lies outside that tolerance where it matters, so the
//! tolerance can tell the two models apart.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector2, Vector3};
use pseudonoise::analytic::{AnalyticError, Method, Prediction, Window};
use pseudonoise::three_axis::*;
use pseudonoise::{Error, MultiTone, Propagation, Schedule, Sinusoid, Span, Vibration};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// The paper's frequency, π/3 Hz.
const F: f64 = std::f64::consts::PI / 3.0;
/// Star exposure interval, s.
const STAR_INTERVAL: f64 = 2.0;

/// Star directions in the tracker frame by their focal-plane angles (rad): one on the boresight,
/// five spread up to 0.1 rad (5.7°) from it in both angles.
const PATTERN: [(f64, f64); 6] =
    [(0.0, 0.0), (0.08, 0.03), (-0.06, 0.09), (0.02, -0.1), (-0.09, -0.05), (0.1, 0.1)];

/// The trackers of these tests: six stars in a fixed-size catalog.
type Tracker = StarTracker<f64, [Unit<Vector3<f64>>; 6]>;

fn from_angles(a: f64, b: f64) -> Vector3<f64> {
    Vector3::new(a.tan(), b.tan(), 1.0).normalize()
}

/// A tracker whose boresight makes the angle `tilt` with the oscillation axis `axis` (body
/// frame), its x axis turned by `roll` from the plane of boresight and axis, seeing `PATTERN` at
/// the base attitude `base`; returns it with its alignment matrix (rows: tracker axes in body).
fn tilted_tracker(
    axis: &Vector3<f64>,
    tilt: f64,
    roll: f64,
    base: &UnitQuaternion<f64>,
    noise_arcsec: f64,
) -> (Tracker, Matrix3<f64>) {
    let a = axis.normalize();
    let e = a.cross(&Vector3::new(0.3, -0.2, 0.9)).normalize(); // any unit vector ⟂ a
    let b = a * tilt.cos() + e * tilt.sin(); // boresight, `tilt` from a
    // a's direction in the focal plane: a − (a·b)b = sin(tilt)·u (−e when tilt = 0).
    let u = a * tilt.sin() - e * tilt.cos();
    let w = b.cross(&u);
    let x = u * roll.cos() + w * roll.sin();
    let y = b.cross(&x);
    let alignment = Matrix3::from_rows(&[x.transpose(), y.transpose(), b.transpose()]);
    // GCI directions: the tracker-frame directions mapped back through alignment and base.
    let to_gci = base.inverse().to_rotation_matrix().into_inner() * alignment.transpose();
    let stars = PATTERN.map(|(p, q)| Unit::new_normalize(to_gci * from_angles(p, q)));
    let tracker = StarTracker::new(Schedule::new(0.0, STAR_INTERVAL).unwrap(), alignment, 0.2, stars, base)
        .unwrap()
        .with_noise_arcsec(noise_arcsec, 11)
        .unwrap();
    (tracker, alignment)
}

/// Pooled sample statistics of one focal-plane axis.
#[derive(Debug)]
struct Pooled {
    mean: f64,
    std: f64,
    kurtosis: f64,
}

/// Mean, std (n − 1) and kurtosis per axis of the residuals (arcsec) of `tracker` over `n`
/// exposures, against the exact propagation of an ideal gyro on `gyro`.
fn simulate<V: Vibration<f64>>(
    motion: &SingleAxisOscillation<f64, V>,
    tracker: &Tracker,
    gyro: &Gyro3<f64>,
    mode: Propagation,
    n: u64,
) -> [Pooled; 2] {
    let est = GyroPropagated::exact(motion, *gyro, mode);
    let r: Vec<Vector2<f64>> =
        star_residuals(motion, tracker, est, Span::first(n)).unwrap().map(|r| r.residual_arcsec).collect();
    assert_eq!(r.len() as u64, n * 6, "every star stays in the field of view");
    let m = r.len() as f64;
    [0, 1].map(|i| {
        let mean = r.iter().map(|x| x[i]).sum::<f64>() / m;
        let m2 = r.iter().map(|x| (x[i] - mean).powi(2)).sum::<f64>() / m;
        let m4 = r.iter().map(|x| (x[i] - mean).powi(4)).sum::<f64>() / m;
        Pooled { mean, std: (m2 * m / (m - 1.0)).sqrt(), kurtosis: m4 / (m2 * m2) }
    })
}

/// The window of `n` exposures as `io::tracker_summary` and the example compute it.
fn span(n: u64) -> Window<f64> {
    Window::Duration(n as f64 * STAR_INTERVAL)
}

/// Allowed |realised − predicted| std (arcsec): five standard errors over `n` exposures plus the
/// second-order bound `A·σ_p` (module docs).
fn std_tolerance(s: &Pooled, n: u64, amplitude: f64, sigma_p_arcsec: f64) -> f64 {
    5.0 * s.std * ((s.kurtosis - 1.0) / (4.0 * n as f64)).sqrt() + amplitude * sigma_p_arcsec
}

/// Allowed |realised − predicted| mean (arcsec): five standard errors plus the second-order
/// bound.
fn mean_tolerance(s: &Pooled, n: u64, amplitude: f64, sigma_p_arcsec: f64) -> f64 {
    5.0 * s.std / (n as f64).sqrt() + amplitude * sigma_p_arcsec
}

/// Checks both axes; returns the std tolerances for the callers' "would the boresight model
/// pass?" checks.
fn check(p: &TrackerPrediction<f64>, s: &[Pooled; 2], n: u64, amplitude: f64) -> [f64; 2] {
    let sigma_p = p.pseudonoise.std / ARCSEC;
    [0, 1].map(|i| {
        let tol = std_tolerance(&s[i], n, amplitude, sigma_p);
        let mtol = mean_tolerance(&s[i], n, amplitude, sigma_p);
        assert!(
            (s[i].std - p.std_arcsec[i]).abs() < tol,
            "axis {i}: realised std {} vs predicted {} (tolerance {tol})",
            s[i].std,
            p.std_arcsec[i]
        );
        assert!(
            (s[i].mean - p.mean_arcsec[i]).abs() < mtol,
            "axis {i}: realised mean {} vs predicted {} (tolerance {mtol})",
            s[i].mean,
            p.mean_arcsec[i]
        );
        tol
    })
}

/// The oscillation axis of the brief, normalised (1, 2, −0.5): on no body axis.
fn oblique_axis() -> Vector3<f64> {
    Vector3::new(1.0, 2.0, -0.5).normalize()
}

fn base() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.4, -0.3, 1.2)
}

#[test]
fn gain_matches_a_rotation_computed_here() {
    // Geometry: the tilted tracker (60° from the oblique axis, rolled 20°), star (0.08, 0.03).
    // The body turns by ±δ about the axis: by Rodrigues' formula the star's body coordinates
    // turn by ∓δ; the central difference of its focal-plane angles is the gain to O(δ²)
    // (third derivatives are O(1): 1e-8 at δ = 1e-4) plus rounding ε/δ ≈ 1e-12. Allow 1e-7.
    let axis = oblique_axis();
    let (_, alignment) = tilted_tracker(&axis, 60.0 * DEG, 20.0 * DEG, &base(), 0.0);
    let s = from_angles(0.08, 0.03);
    let body = alignment.transpose() * s;
    let turned = |d: f64| {
        let k = axis;
        let v = body * d.cos() - k.cross(&body) * d.sin() + k * k.dot(&body) * (1.0 - d.cos());
        let t = alignment * v;
        Vector2::new(t.x.atan2(t.z), t.y.atan2(t.z))
    };
    let delta = 1e-4;
    let numeric = (turned(delta) - turned(-delta)) / (2.0 * delta);
    let a_t = Unit::new_normalize(alignment * axis);
    let g = focal_plane_gain(&s, &a_t).unwrap();
    assert!((g - numeric).norm() < 1e-7, "{g} vs {numeric}");
    // The gain differs from the boresight gain by far more than that: this star is off-axis.
    let g0 = Vector2::new(-a_t.y, a_t.x);
    assert!((g - g0).norm() > 0.03, "{}", (g - g0).norm());

    // By hand, one more geometry: rotation about tracker y for a star at (α, β) = (0.1, 0.2). The
    // body turns by δ about y, the star's coordinates by −δ: x' = x cos δ − z sin δ, z' = x sin δ
    // + z cos δ, y' = y. So atan2(x', z') = α − δ exactly (gain −1), and only z' moves in
    // atan2(y', z'): its rate is −y·(dz'/dδ)/(y² + z²) = −y·x/(y² + z²) at δ = 0.
    let (al, be) = (0.1_f64, 0.2_f64);
    let s = from_angles(al, be);
    let expected = Vector2::new(-1.0, -s.y * s.x / (s.y * s.y + s.z * s.z));
    let g = focal_plane_gain(&s, &Vector3::y_axis()).unwrap();
    assert!((g - expected).norm() < 1e-15, "{g} vs {expected}");
    // ... which, with s ∝ (tan α, tan β, 1), is −tan α·tan β·cos² β = −tan α sin β cos β.
    assert!((expected.y + al.tan() * be.sin() * be.cos()).abs() < 1e-15);
}

#[test]
fn oblique_axis_and_tilted_tracker_match_the_simulation() {
    // Oscillation about (1, 2, −0.5)/|·| on a turned base attitude, a tracker 60° from it rolled
    // 2° so that its x angle has a boresight gain of only sin 60°·sin 2° = 0.030 while its stars'
    // roll terms (the axis has cos 60° = 0.5 along the boresight) reach ±0.05. Incommensurate
    // interpolation at c = 0.37, 20 000 exposures of six stars.
    let n = 20_000;
    let vib = Sinusoid::new(15.0 * ARCSEC, F, 0.3).unwrap();
    let axis = oblique_axis();
    let motion = SingleAxisOscillation::new(base(), axis, vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let (tracker, _) = tilted_tracker(&axis, 60.0 * DEG, 2.0 * DEG, &base(), 0.0);
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let p = predict_star_tracker(&motion, gyro.schedule(), mode, span(n), &tracker).unwrap();
        assert!(
            (p.boresight_gain
                - Vector2::new(0.75_f64.sqrt() * (2.0 * DEG).sin(), 0.75_f64.sqrt() * (2.0 * DEG).cos()))
            .norm()
                < 1e-12
        );
        let s = simulate(&motion, &tracker, &gyro, mode, n);
        let tol = check(&p, &s, n, vib.amplitude());
        // The boresight-gain model misses the roll terms of the off-axis stars on the x angle.
        let boresight = p.boresight_gain.x.abs() * p.pseudonoise.std / ARCSEC;
        assert!((s[0].std - boresight).abs() > 2.0 * tol[0], "{} vs {boresight}", s[0].std);
    }
}

#[test]
fn roll_about_the_boresight_moves_only_the_off_axis_stars() {
    // Oscillation axis along the boresight: the boresight gain is zero on both axes (the old
    // model's prediction: no pseudonoise), but the other stars move tangentially by ρ per unit
    // rotation.
    let n = 20_000;
    let vib = Sinusoid::new(15.0 * ARCSEC, F, 0.0).unwrap();
    let axis = oblique_axis();
    let motion = SingleAxisOscillation::new(base(), axis, vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 1.53 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let (tracker, _) = tilted_tracker(&axis, 0.0, 0.0, &base(), 0.0);
    let p =
        predict_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &tracker).unwrap();
    assert!(p.boresight_gain.norm() < 1e-15);
    let s = simulate(&motion, &tracker, &gyro, Propagation::Interpolate, n);
    let tol = check(&p, &s, n, vib.amplitude());
    for i in 0..2 {
        assert!(s[i].std > 20.0 * tol[i], "axis {i}: {} vs tolerance {}", s[i].std, tol[i]);
    }
}

#[test]
fn tracker_noise_adds_in_quadrature() {
    // The tilted tracker with 3″ of white noise per focal-plane angle: the y angle carries
    // pseudonoise (gain ≈ 0.87) and noise, the x angle mostly noise. Without the noise term the
    // prediction would miss the x axis by ~3″.
    let n = 20_000;
    let vib = Sinusoid::new(15.0 * ARCSEC, F, 0.0).unwrap();
    let axis = oblique_axis();
    let motion = SingleAxisOscillation::new(base(), axis, vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.57 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let (tracker, _) = tilted_tracker(&axis, 60.0 * DEG, 2.0 * DEG, &base(), 3.0);
    let p =
        predict_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &tracker).unwrap();
    let s = simulate(&motion, &tracker, &gyro, Propagation::Interpolate, n);
    let tol = check(&p, &s, n, vib.amplitude());
    // The same geometry without the noise predicts too little on both axes.
    let quiet = TrackerGeometry::new(tracker.alignment(), &base(), tracker.catalog(), 0.0)
        .unwrap()
        .project(&Unit::new_normalize(axis), &p.pseudonoise)
        .unwrap();
    for i in 0..2 {
        assert!(
            s[i].std - quiet.std_arcsec[i] > 2.0 * tol[i],
            "axis {i}: {} vs {}",
            s[i].std,
            quiet.std_arcsec[i]
        );
    }
}

#[test]
fn two_tone_vibration() {
    // Two incommensurate tones (15″ at π/3 Hz, 6″ at 0.77 Hz) about the oblique axis; the 1-D
    // prediction adds their variances (Method::MultiTone). General (quaternion) residual path.
    let n = 10_000;
    let vib = MultiTone::new(vec![
        Sinusoid::new(15.0 * ARCSEC, F, 0.0).unwrap(),
        Sinusoid::new(6.0 * ARCSEC, 0.77, 1.1).unwrap(),
    ])
    .unwrap();
    let axis = oblique_axis();
    let motion = SingleAxisOscillation::new(base(), axis, vib.clone()).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * 6.0 / std::f64::consts::PI).unwrap())
        .with_reference(0.0)
        .unwrap();
    let (tracker, _) = tilted_tracker(&axis, 60.0 * DEG, 2.0 * DEG, &base(), 0.0);
    let p =
        predict_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &tracker).unwrap();
    assert_eq!(p.pseudonoise.method, Method::MultiTone { tones: 2 });
    let s = simulate(&motion, &tracker, &gyro, Propagation::Interpolate, n);
    let tol = check(&p, &s, n, 21.0 * ARCSEC);
    let boresight = p.boresight_gain.x.abs() * p.pseudonoise.std / ARCSEC;
    assert!((s[0].std - boresight).abs() > 2.0 * tol[0], "{} vs {boresight}", s[0].std);
}

#[test]
fn mean_at_a_rate_resonance_is_spread_by_the_gains() {
    // Gyro interval equal to the vibration period, every sample at phase π/6: the computed rate
    // vanishes, p = θ(t) − A/2 has mean −A/2 and std A/√2 (the 1-D rate resonance). With the
    // axis along the boresight, the stars' gains differ in sign, so the pooled std gets
    // Var(g)·m_p² on top of ⟨g²⟩σ_p²: √(1 + m²/σ²) = √1.5 times the std without it.
    let n = 20_000;
    let vib = Sinusoid::new(15.0 * ARCSEC, F, 0.0).unwrap();
    let axis = oblique_axis();
    let motion = SingleAxisOscillation::new(base(), axis, vib).unwrap();
    let period = vib.period();
    let gyro =
        Gyro3::ideal(Schedule::new(period / 12.0, period).unwrap()).with_reference(period / 12.0).unwrap();
    let (tracker, _) = tilted_tracker(&axis, 0.0, 0.0, &base(), 0.0);
    let p =
        predict_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &tracker).unwrap();
    assert_eq!(p.pseudonoise.method, Method::RateResonance);
    assert!((p.pseudonoise.mean / vib.amplitude() + 0.5).abs() < 1e-9);
    let s = simulate(&motion, &tracker, &gyro, Propagation::Interpolate, n);
    let tol = check(&p, &s, n, vib.amplitude());
    for i in 0..2 {
        let without = p.rms_gain[i] * p.pseudonoise.std / ARCSEC;
        assert!((s[i].std - without).abs() > 2.0 * tol[i], "axis {i}: {} vs {without}", s[i].std);
    }
}

#[test]
fn single_precision() {
    // f32 end to end (the general residual path; rounding of unit vectors ~6e-8 rad = 0.012″,
    // added to the tolerance): the tilted tracker's perturbed y angle.
    let n = 3000_u64;
    let arcsec = std::f32::consts::PI / 648_000.0;
    let base = UnitQuaternion::<f32>::from_euler_angles(0.4, -0.3, 1.2);
    let vib = Sinusoid::new(15.0 * arcsec, std::f32::consts::FRAC_PI_3, 0.0).unwrap();
    let axis = Vector3::new(1.0_f32, 2.0, -0.5).normalize();
    let motion = SingleAxisOscillation::new(base, axis, vib).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * vib.period()).unwrap()).with_reference(0.0).unwrap();
    let (t64, alignment) = tilted_tracker(&oblique_axis(), 60.0 * DEG, 2.0 * DEG, &self::base(), 0.0);
    let stars =
        t64.catalog().iter().map(|r| Unit::new_normalize(r.into_inner().cast::<f32>())).collect::<Vec<_>>();
    let tracker =
        StarTracker::new(Schedule::new(0.0, 2.0_f32).unwrap(), alignment.cast::<f32>(), 0.2, stars, &base)
            .unwrap();
    let p = predict_star_tracker(
        &motion,
        gyro.schedule(),
        Propagation::Interpolate,
        Window::Duration(2.0 * n as f32),
        &tracker,
    )
    .unwrap();
    let est = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
    let r: Vec<f64> = star_residuals(&motion, &tracker, est, Span::first(n))
        .unwrap()
        .map(|r| f64::from(r.residual_arcsec.y))
        .collect();
    let m = r.len() as f64;
    let mean = r.iter().sum::<f64>() / m;
    let m2 = r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / m;
    let m4 = r.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / m;
    let s = Pooled { mean, std: m2.sqrt(), kurtosis: m4 / (m2 * m2) };
    let tol = std_tolerance(&s, n, 15.0 * ARCSEC, f64::from(p.pseudonoise.std / arcsec)) + 0.012;
    assert!((s.std - f64::from(p.std_arcsec.y)).abs() < tol, "{} vs {} ({tol})", s.std, p.std_arcsec.y);
}

#[test]
fn bad_input_is_refused() {
    let q = UnitQuaternion::identity();
    let stars = [Vector3::z_axis()];
    let g = TrackerGeometry::new(&q, &q, &stars, 0.0).unwrap();
    let p = |mean: f64, std: f64| Prediction {
        mean,
        std,
        rate_resonance: None,
        sensor_resonance: None,
        method: Method::Incommensurate,
    };
    let x = Vector3::x_axis();
    assert!(matches!(
        g.project(&x, &p(0.0, f64::NAN)),
        Err(ThreeAxisError::Model(Error::NonFinite { parameter: "pseudonoise.std", .. }))
    ));
    assert!(matches!(
        g.project(&x, &p(0.0, -1.0)),
        Err(ThreeAxisError::Model(Error::Negative { parameter: "pseudonoise.std", .. }))
    ));
    assert!(matches!(
        g.project(&x, &p(f64::INFINITY, 1.0)),
        Err(ThreeAxisError::Model(Error::NonFinite { parameter: "pseudonoise.mean", .. }))
    ));
    assert!(matches!(
        g.project(&Unit::new_unchecked(Vector3::zeros()), &p(0.0, 1.0)),
        Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
    ));
    // Geometry: a bad alignment or base quaternion, a bad star, noise.
    let skewed = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0));
    assert!(matches!(
        TrackerGeometry::new(&skewed, &q, &stars, 0.0),
        Err(ThreeAxisError::NonUnitQuaternion { parameter: "alignment", .. })
    ));
    assert!(matches!(
        TrackerGeometry::new(&q, &skewed, &stars, 0.0),
        Err(ThreeAxisError::NonUnitQuaternion { parameter: "base", .. })
    ));
    let long = [Unit::new_unchecked(Vector3::new(0.0, 0.0, 3.0))];
    assert!(matches!(
        TrackerGeometry::new(&q, &q, &long, 0.0),
        Err(ThreeAxisError::NonUnitVector { parameter: "catalog", .. })
    ));
    assert!(matches!(
        TrackerGeometry::new(&q, &q, &stars, f64::NAN),
        Err(ThreeAxisError::Model(Error::NonFinite { parameter: "noise_arcsec", .. }))
    ));
    // A tracker is checked against the base it was built for; another base may put a star
    // behind it.
    let tracker =
        StarTracker::new(Schedule::new(0.0, 1.0).unwrap(), Matrix3::identity(), 0.1, stars, &q).unwrap();
    let flipped = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    assert!(matches!(
        TrackerGeometry::of_tracker(&tracker, &flipped),
        Err(ThreeAxisError::StarOutsideFieldOfView { star: 0, .. })
    ));
    let m =
        SingleAxisOscillation::new(flipped, Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0).unwrap()).unwrap();
    let gyro = Schedule::new(0.0, 0.37).unwrap();
    assert!(matches!(
        predict_star_tracker(&m, &gyro, Propagation::Interpolate, Window::Unbounded, &tracker),
        Err(TrackerPredictionError::Geometry(ThreeAxisError::StarOutsideFieldOfView { .. }))
    ));
    // The analytic layer's refusals pass through.
    let m = SingleAxisOscillation::new(q, Vector3::x(), Sinusoid::new(1e-4, 1.0, 0.0).unwrap()).unwrap();
    assert!(matches!(
        predict_star_tracker(&m, &gyro, Propagation::Interpolate, Window::Duration(0.0), &tracker),
        Err(TrackerPredictionError::Analytic(AnalyticError::Model(Error::NonPositive {
            parameter: "span",
            ..
        })))
    ));
    // Gains: a star behind the tracker or of zero length.
    assert!(matches!(
        focal_plane_gain(&Vector3::new(0.0, 0.0, -1.0), &x),
        Err(ThreeAxisError::StarOutsideFieldOfView { .. })
    ));
    assert!(matches!(
        focal_plane_gain(&Vector3::zeros(), &x),
        Err(ThreeAxisError::ZeroVector { parameter: "star", .. })
    ));
}
