//! Checks of the 3-axis model (issue 4): the equivalence with the 1-D model to first order in the
//! amplitude, the long-run std against the closed forms, rotation laws, and bad input.

use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector2, Vector3};
use pseudonoise::three_axis::*;
use pseudonoise::{
    DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Summary, Time, residuals,
};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// The paper's frequency, π/3 Hz (section "Simulations").
const F: f64 = std::f64::consts::PI / 3.0;
const MODES: [Propagation; 2] = [Propagation::Interpolate, Propagation::Extrapolate];

/// The 1-D pseudonoise series (rad) for the same vibration, gyro and star schedules.
fn pseudonoise_1d(
    v: &Sinusoid<f64>,
    gyro: Schedule<f64>,
    stars: Schedule<f64>,
    mode: Propagation,
    n: u64,
) -> Vec<f64> {
    residuals(v, Gyro::ideal(gyro), DisplacementSensor::exact(stars), mode, Span::first(n))
        .expect("valid span")
        .map(|r| r.pseudonoise)
        .collect()
}

/// ∂(atan2(x, z), atan2(y, z))/∂v applied to `dv`: the first-order change of the focal-plane
/// angles of the direction `v` (derivatives of atan2, written out independently of the library).
fn angle_jacobian(v: &Vector3<f64>, dv: &Vector3<f64>) -> Vector2<f64> {
    let rxz = v.x * v.x + v.z * v.z;
    let ryz = v.y * v.y + v.z * v.z;
    Vector2::new((v.z * dv.x - v.x * dv.z) / rxz, (v.z * dv.y - v.y * dv.z) / ryz)
}

/// A tracker of arbitrary alignment, five stars within 2.5° of its boresight (one on it).
fn rolled_tracker(
    base: &UnitQuaternion<f64>,
    alignment: Matrix3<f64>,
    schedule: Schedule<f64>,
) -> StarTracker<f64, Vec<Unit<Vector3<f64>>>> {
    let a = UnitQuaternion::from_matrix(&alignment);
    let to_gci = (a * base).inverse();
    let stars = [(0.0, 0.0), (2.5, 10.0), (1.0, 100.0), (2.0, 200.0), (1.7, 300.0)]
        .iter()
        .map(|&(rho, psi): &(f64, f64)| {
            let (rho, psi) = (rho * DEG, psi * DEG);
            Unit::new_normalize(
                to_gci * Vector3::new(rho.sin() * psi.cos(), rho.sin() * psi.sin(), rho.cos()),
            )
        })
        .collect();
    StarTracker::new(schedule, alignment, 4.0 * DEG, stars, base).expect("valid tracker")
}

/// Largest |3-axis residual − first-order prediction from the 1-D series| (arcsec) over a run,
/// and the std (arcsec) of the first-order prediction on each axis for the star on the boresight.
fn first_order_error(
    amplitude: f64,
    base: UnitQuaternion<f64>,
    axis: Vector3<f64>,
    alignment: Matrix3<f64>,
    cadence: f64,
    mode: Propagation,
    n: u64,
) -> f64 {
    let v = Sinusoid::new(amplitude, F, 0.4).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, v).unwrap();
    let gyro_schedule = Schedule::new(0.13, cadence * v.period()).unwrap();
    let star_schedule = Schedule::new(0.0, 2.0).unwrap();
    let tracker = rolled_tracker(&base, alignment, star_schedule);
    let gyro = Gyro3::ideal(gyro_schedule).with_reference(0.13).unwrap();
    let est = GyroPropagated::exact(&motion, gyro, mode);
    let p = pseudonoise_1d(&v, gyro_schedule, star_schedule, mode, n);
    let a_t = tracker.alignment() * Unit::new_normalize(axis).into_inner();
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for r in star_residuals(&motion, &tracker, est, Span::first(n)).unwrap() {
        let pj = p[r.exposure.expect("a simulated residual") as usize];
        // Tracker-frame direction at the base attitude; a body rotation δ about a moves it by
        // −δ a_t × v (docs/conventions.md, "Perturbed axis").
        let v0 = tracker.tracker_direction(&base, &r.observation.reference);
        let predicted = angle_jacobian(&v0, &(-pj * a_t.cross(&v0))) / ARCSEC;
        worst = worst.max((r.residual_arcsec - predicted).amax());
        // The attitude error is the 1-D pseudonoise along the axis, to first order.
        let e = r.attitude_error_arcsec.expect("a simulated residual") - axis.normalize() * (pj / ARCSEC);
        worst = worst.max(e.amax());
        count += 1;
    }
    assert_eq!(count, 5 * n, "every star stays in view");
    worst
}

/// The alignment of a tracker looking along `axis × z` (perpendicular to the oscillation axis),
/// rolled by `roll` rad about its boresight from the orientation with tracker x along the axis.
fn perpendicular_alignment(axis: Vector3<f64>, roll: f64) -> Matrix3<f64> {
    let b = axis.cross(&Vector3::z()).normalize();
    let x0 = axis.normalize();
    let y0 = b.cross(&x0);
    let (x, y) = (x0 * roll.cos() + y0 * roll.sin(), -x0 * roll.sin() + y0 * roll.cos());
    Matrix3::from_rows(&[x.transpose(), y.transpose(), b.transpose()])
}

/// The residual along the motion equals the 1-D pseudonoise series to first order in the
/// amplitude, for an arbitrary base attitude, oscillation axis and tracker roll (so both
/// focal-plane axes carry part of the motion), at the paper's amplitudes, both modes.
///
/// Reference: the 1-D series from the crate's 1-D engine, mapped to the focal plane by the
/// derivative of the focal-plane angles (written out here). The difference is of second order:
/// terms ∝ A², so its largest value over the run, divided by A, is ≈ A (rad) times a factor of
/// order one; we require ≤ 20·A_rad·A (≈ 2e-3 of the amplitude at 20″), and check it scales as A²
/// by doubling A (ratio 4 within ±25 %, the spread of the second-order coefficient's sampling).
#[test]
fn first_order_equivalence_with_the_1d_model() {
    let base = UnitQuaternion::from_euler_angles(0.7, -0.3, 2.1);
    let axis = Vector3::new(0.3, -0.8, 0.5).normalize();
    let alignment = perpendicular_alignment(axis, 30.0 * DEG);
    for mode in MODES {
        for cadence in [0.37, 1.53] {
            for a_arcsec in [10.0, 15.0, 20.0] {
                let a = a_arcsec * ARCSEC;
                let err = first_order_error(a, base, axis, alignment, cadence, mode, 2000);
                let err2 = first_order_error(2.0 * a, base, axis, alignment, cadence, mode, 2000);
                assert!(err <= 20.0 * a * a_arcsec, "{mode:?} c={cadence} A={a_arcsec}: {err}″");
                let ratio = err2 / err;
                assert!((3.0..=5.0).contains(&ratio), "{mode:?} c={cadence} A={a_arcsec}: ratio {ratio}");
            }
        }
    }
}

/// How the first-order equivalence degrades at large amplitude: prints the largest deviation
/// from the first-order prediction relative to the amplitude, for A from 15″ to 1° (stars 2.5°
/// off a 4° half-angle boresight stay in view up to 1.5°), tracker rolled 30° so both axes carry
/// motion. Measured (cadence 0.37, 2000 exposures): interpolation 1.08e-6 at 15″, 4.3e-6 at 60″,
/// 2.6e-5 at 360″, 1.4e-4 at 0.5°, 3.0e-4 at 1°; extrapolation 9.7e-6, 3.9e-5, 2.4e-4, 1.4e-3,
/// 3.1e-3 — linear in A (the deviation itself ∝ A²), about 0.02·A_rad and 0.18·A_rad.
/// Run with `cargo test --test three_axis -- --ignored --nocapture degradation`.
#[test]
#[ignore]
fn degradation_at_large_amplitude() {
    let base = UnitQuaternion::from_euler_angles(0.7, -0.3, 2.1);
    let axis = Vector3::x();
    let alignment = perpendicular_alignment(axis, 30.0 * DEG);
    for mode in MODES {
        for a_arcsec in [15.0, 60.0, 360.0, 1800.0, 3600.0] {
            let a = a_arcsec * ARCSEC;
            let err = first_order_error(a, base, axis, alignment, 0.37, mode, 2000);
            println!("{mode:?} A = {a_arcsec}″: max deviation / A = {:.3e}", err / a_arcsec);
        }
    }
}

/// The paper's layout: the perturbed axis carries ±p for every star (exactly, up to rounding:
/// a rotation about the tracker's own x or y axis shifts the corresponding focal-plane angle by
/// the rotation angle, docs/conventions.md), and the other axis only the cross term
/// `x·y/(x² + z²)·p` of an off-boresight star (first order in A, but ≤ ρ²/2 ≈ 1.4e-3 of p for
/// ρ = 3°: the paper's "less than 1 percent on the non-perturbed axes").
#[test]
fn paper_layout_perturbed_axis_is_the_1d_series() {
    let base = UnitQuaternion::from_euler_angles(-1.1, 0.4, 0.2);
    let axis = Vector3::x();
    let a = 15.0 * ARCSEC;
    let v = Sinusoid::new(a, F, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, v).unwrap();
    let stars = Schedule::new(0.0, 2.0).unwrap();
    let trackers = paper_trackers(&base, &axis, stars, 4.0 * DEG, 3.0 * DEG).unwrap();
    // Exact tags, and tags rounded to a 10 ms clock (the propagation then uses the tags, not the
    // sampling instants, in both models).
    let exact = Schedule::new(0.0, 0.57 * v.period()).unwrap();
    let ticked = exact.with_tag_resolution(0.01).unwrap();
    for (mode, gyro_schedule) in
        [(MODES[0], exact), (MODES[1], exact), (MODES[0], ticked), (MODES[1], ticked)]
    {
        let p = pseudonoise_1d(&v, gyro_schedule, stars, mode, 3000);
        for tracker in &trackers {
            let gain = tracker.focal_plane_motion(&Unit::new_normalize(axis));
            let (k, other) = if gain.x.abs() > gain.y.abs() { (0, 1) } else { (1, 0) };
            let est = GyroPropagated::exact(
                &motion,
                Gyro3::ideal(gyro_schedule).with_reference(0.0).unwrap(),
                mode,
            );
            let (mut on, mut off) = (Summary::new(), Summary::new());
            for r in star_residuals(&motion, tracker, est, Span::first(3000)).unwrap() {
                let pj = p[r.exposure.expect("a simulated residual") as usize] / ARCSEC;
                // Rounding: quaternion products and atan2 at ~1e-16 rad ≈ 2e-11″, times a few.
                assert!(
                    (r.residual_arcsec[k] - gain[k] * pj).abs() < 1e-8,
                    "{} vs {}",
                    r.residual_arcsec[k],
                    pj
                );
                on.push(r.residual_arcsec[k]);
                off.push(r.residual_arcsec[other]);
                // Cross term, plus 1e-3″ for the second-order terms (A_rad · 2A ≈ 2e-3″ at most).
                let v0 = tracker.tracker_direction(&base, &r.observation.reference);
                let cross = (v0.x * v0.y).abs() / (v0[other] * v0[other] + v0.z * v0.z);
                assert!(
                    r.residual_arcsec[other].abs() <= cross * pj.abs() + 1e-3,
                    "{}",
                    r.residual_arcsec[other]
                );
                if r.observation.star == 0 {
                    // On the boresight the cross term vanishes: second order only.
                    assert!(r.residual_arcsec[other].abs() < 1e-3);
                }
            }
            let q = off.std().unwrap() / on.std().unwrap();
            assert!(q > 1e-5 && q < 1.4e-3, "{q}");
        }
    }
}

/// Closed-form variance of the 1-D pseudonoise for incommensurate cadences, in units of A²
/// (docs/theory.md; the brief's "key facts", derived from |g(u)|² averaged over u and φ0).
fn closed_form_std(mode: Propagation, c: f64) -> f64 {
    let d = 2.0 * std::f64::consts::PI * c;
    let var = match mode {
        Propagation::Interpolate => 0.5 * (5.0 / 3.0 + d.cos() / 3.0 - 4.0 * (1.0 - d.cos()) / (d * d)),
        Propagation::Extrapolate => {
            0.5 * (11.0 / 3.0 - 5.0 / 3.0 * d.cos()
                + (2.0 * (2.0 * d).sin() - 4.0 * d.sin()) / d
                + (2.0 - 4.0 * d.cos() + 2.0 * (2.0 * d).cos()) / (d * d))
        }
        // `Propagation` is `#[non_exhaustive]`; this helper is only called with the two above.
        other => panic!("no closed form in this test for {other:?}"),
    };
    var.sqrt()
}

/// The perturbed-axis std over a long non-resonant run matches the closed forms, both modes.
///
/// 20 000 exposures (11.1 h at 2 s). For independent samples the relative standard error of a
/// sample std is √((κ − 1)/(4n)), κ ≤ 3 the kurtosis of a sum of sinusoids, so ≤ 0.5 % here;
/// the samples are a deterministic quasi-periodic sequence, whose averages converge at least
/// that fast for these irrational cadence ratios. Tolerance 2 % (four standard errors).
#[test]
fn perturbed_std_matches_closed_form() {
    let base = UnitQuaternion::identity();
    let axis = Vector3::x();
    let a = 15.0 * ARCSEC;
    let v = Sinusoid::new(a, F, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, v).unwrap();
    let stars = Schedule::new(0.0, 2.0).unwrap();
    let [t0, t1] = paper_trackers(&base, &axis, stars, 4.0 * DEG, 3.0 * DEG).unwrap();
    for mode in MODES {
        for c in [0.2317, 0.57, 1.3711, 3.3] {
            let gyro = Gyro3::ideal(Schedule::new(0.0, c * v.period()).unwrap()).with_reference(0.0).unwrap();
            let s0 =
                star_residuals(&motion, &t0, GyroPropagated::exact(&motion, gyro, mode), Span::first(20_000))
                    .unwrap()
                    .summary();
            let s1 =
                star_residuals(&motion, &t1, GyroPropagated::exact(&motion, gyro, mode), Span::first(20_000))
                    .unwrap()
                    .summary();
            let expected = closed_form_std(mode, c);
            for got in [s0.focal_plane[1].std().unwrap(), s1.focal_plane[0].std().unwrap()] {
                let r = got / 15.0;
                assert!((r / expected - 1.0).abs() < 0.02, "{mode:?} c={c}: {r} vs {expected}");
            }
            // The body x attitude error is the same series.
            let ex = s0.attitude_error[0].std().unwrap() / 15.0;
            assert!((ex / expected - 1.0).abs() < 0.02);
            assert!(s0.attitude_error[1].std().unwrap() < 1e-9 && s0.attitude_error[2].std().unwrap() < 1e-9);
        }
    }
}

/// A constant body rate ω: M(t) = exp(−ω t) · M0.
struct ConstantRate {
    rate: Vector3<f64>,
    m0: UnitQuaternion<f64>,
}

impl AttitudeMotion<f64> for ConstantRate {
    fn attitude(&self, t: Time<f64>) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(-self.rate * t.value()) * self.m0
    }
}

/// A constant-rate rotation is propagated exactly by both modes (the body rate between samples
/// is then truly constant), and propagated attitudes keep unit norm; both are exact laws, so the
/// tolerance is rounding: ~1e-16 rad per quaternion product, times a few.
#[test]
fn constant_rate_is_propagated_exactly() {
    let m = ConstantRate {
        rate: Vector3::new(0.011, -0.023, 0.007),
        m0: UnitQuaternion::from_euler_angles(0.2, 1.3, -2.2),
    };
    let g = Gyro3::ideal(Schedule::new(-0.3, 0.71).unwrap()).with_reference(1.9).unwrap();
    for mode in MODES {
        let mut est = GyroPropagated::exact(&m, g, mode);
        for j in 0..2000 {
            let t = Time::new(j as f64 * 0.0937);
            let q = est.attitude(t);
            assert!(q.angle_to(&m.attitude(t)) < 1e-13, "{mode:?} t={}", t.value());
            assert!((q.quaternion().norm() - 1.0).abs() < 1e-14);
        }
    }
}

/// The interpolated estimate is exact at gyro sample times (the gyro reports the truth there),
/// for an oscillation about an arbitrary axis on an arbitrary base attitude; the extrapolated one
/// is exact there too (at a sample's own tag the propagation starts from that sample).
#[test]
fn exact_at_gyro_samples() {
    let base = UnitQuaternion::from_euler_angles(2.0, -0.6, 0.9);
    let axis = Vector3::new(-0.2, 0.4, 0.9).normalize();
    let motion = SingleAxisOscillation::new(base, axis, Sinusoid::new(0.05, 0.4, 1.0).unwrap()).unwrap();
    let sched = Schedule::new(0.05, 0.83).unwrap();
    let g = Gyro3::ideal(sched).with_reference(0.05).unwrap();
    for mode in MODES {
        let mut est = GyroPropagated::exact(&motion, g, mode);
        for k in 0..500 {
            let t = sched.tag(k);
            assert!(est.attitude(t).angle_to(&motion.attitude(t)) < 1e-14, "{mode:?} k={k}");
        }
    }
}

/// A boresight parallel to the oscillation axis is valid: the first-order gain at the boresight
/// is zero, a star on the boresight shows no residual at all (it only rolls in place), and the
/// others move by the roll, ≈ ρ·p for a star ρ rad off the boresight (first order in A times ρ).
#[test]
fn boresight_parallel_to_the_axis() {
    let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let axis = Vector3::x();
    let a = 15.0 * ARCSEC;
    let v = Sinusoid::new(a, F, 0.0).unwrap();
    let motion = SingleAxisOscillation::new(base, axis, v).unwrap();
    // Tracker z along body x.
    let alignment = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0);
    let tracker = rolled_tracker(&base, alignment, Schedule::new(0.0, 2.0).unwrap());
    assert!(tracker.focal_plane_motion(&Vector3::x_axis()).norm() < 1e-15);
    let gyro = Gyro3::ideal(Schedule::new(0.0, 0.37 * v.period()).unwrap()).with_reference(0.0).unwrap();
    let est = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
    let mut on_axis = Summary::new();
    let mut worst_ratio: f64 = 0.0;
    for r in star_residuals(&motion, &tracker, est, Span::first(2000)).unwrap() {
        let v0 = tracker.tracker_direction(&base, &r.observation.reference);
        let rho = v0.xy().norm();
        if r.observation.star == 0 {
            on_axis.push(r.residual_arcsec.amax());
        } else {
            let p = r.attitude_error_arcsec.expect("a simulated residual").x;
            // Rolling by p moves the star by ρ·|p| in the focal plane (up to 1/cos² ≈ 1.002).
            let moved = r.residual_arcsec.norm();
            if p.abs() > 1.0 {
                worst_ratio = worst_ratio.max((moved / (rho * p.abs()) - 1.0).abs());
            }
        }
    }
    assert!(on_axis.max().unwrap() < 1e-9);
    assert!(worst_ratio < 3e-3, "{worst_ratio}");
}

/// Bad input gives errors, never a panic.
#[test]
fn bad_input_errors() {
    let base = UnitQuaternion::identity();
    let s = Schedule::new(0.0, 2.0).unwrap();
    let none: Vec<Unit<Vector3<f64>>> = vec![];
    assert_eq!(
        StarTracker::new(s, Matrix3::identity(), 0.1, none, &base).err(),
        Some(ThreeAxisError::NoStars)
    );
    let outside = vec![Unit::new_normalize(Vector3::new(0.0, 0.5, 1.0))];
    assert!(matches!(
        StarTracker::new(s, Matrix3::identity(), 0.1, outside, &base),
        Err(ThreeAxisError::StarOutsideFieldOfView { star: 0, .. })
    ));
    let zero = vec![Unit::new_unchecked(Vector3::zeros())];
    assert!(matches!(
        StarTracker::new(s, Matrix3::identity(), 0.1, zero, &base),
        Err(ThreeAxisError::ZeroVector { .. })
    ));
    let non_unit = vec![Unit::new_unchecked(Vector3::new(0.0, 0.0, 0.9))];
    assert!(matches!(
        StarTracker::new(s, Matrix3::identity(), 0.1, non_unit, &base),
        Err(ThreeAxisError::NonUnitVector { norm, .. }) if (norm - 0.9).abs() < 1e-15
    ));
    let scaled = Matrix3::identity() * 1.01;
    assert!(matches!(
        StarTracker::new(s, scaled, 0.1, vec![Vector3::z_axis()], &base),
        Err(ThreeAxisError::NonOrthonormal { .. })
    ));
    let v = Sinusoid::unit(0.0_f64).unwrap();
    assert!(matches!(
        SingleAxisOscillation::new(base, Vector3::new(0.0, 0.0, 0.0), v),
        Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
    ));
    assert!(matches!(
        paper_trackers(&base, &Vector3::new(2.0, 0.0, 0.0), s, 0.07, 0.05),
        Err(ThreeAxisError::NonUnitVector { parameter: "axis", .. })
    ));
    // Errors print one clear line.
    let msg = ThreeAxisError::StarOutsideFieldOfView { star: 3, angle: 0.2, half_angle: 0.1 }.to_string();
    assert_eq!(msg, "star 3 lies 0.2 rad from the boresight, outside the half-angle 0.1 rad");
}

/// The whole chain also runs in `f32` (15″ ≈ 7.3e-5 rad against f32's ε ≈ 1.2e-7 rad ≈ 0.025″):
/// the std matches the `f64` run to about 1 %.
#[test]
fn runs_in_f32() {
    let a = 15.0 * ARCSEC;
    let run = |mode| -> (f64, f64) {
        let v32 = Sinusoid::new(a as f32, F as f32, 0.0).unwrap();
        let m32 = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v32).unwrap();
        let [t32, _] = paper_trackers(
            &UnitQuaternion::identity(),
            &Vector3::x(),
            Schedule::new(0.0f32, 2.0).unwrap(),
            0.07,
            0.05,
        )
        .unwrap();
        let g32 =
            Gyro3::ideal(Schedule::new(0.0f32, 0.37 * v32.period()).unwrap()).with_reference(0.0).unwrap();
        let s32 = star_residuals(&m32, &t32, GyroPropagated::exact(&m32, g32, mode), Span::first(2000))
            .unwrap()
            .summary();
        let v = Sinusoid::new(a, F, 0.0).unwrap();
        let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).unwrap();
        let [t, _] = paper_trackers(
            &UnitQuaternion::identity(),
            &Vector3::x(),
            Schedule::new(0.0, 2.0).unwrap(),
            0.07,
            0.05,
        )
        .unwrap();
        let g = Gyro3::ideal(Schedule::new(0.0, 0.37 * v.period()).unwrap()).with_reference(0.0).unwrap();
        let s =
            star_residuals(&m, &t, GyroPropagated::exact(&m, g, mode), Span::first(2000)).unwrap().summary();
        (s32.focal_plane[1].std().unwrap() as f64, s.focal_plane[1].std().unwrap())
    };
    for mode in MODES {
        let (x32, x64) = run(mode);
        assert!((x32 / x64 - 1.0).abs() < 0.01, "{mode:?}: {x32} vs {x64}");
    }
}
