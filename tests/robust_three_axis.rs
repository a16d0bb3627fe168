//! Bad input at every public entry point of `three_axis` (issue 7, "Bad input"), `f64` (and
//! `f32` for the constructors).
//!
//! Covered (22 entry points): `focal_plane_angles`, `StarTracker::{new, with_noise_arcsec,
//! with_id, focal_plane_motion, to_body, tracker_direction, observations}`, `paper_trackers`,
//! `SingleAxisOscillation::{new, angle}` and its `AttitudeMotion::attitude`, `Gyro3::{ideal,
//! with_bias, with_angle_noise, with_angle_quantum, reference_attitude, sample_with_reference}`,
//! `propagate_rotation`, `GyroPropagated::{new, exact}`, `star_residuals` (and
//! `StarResiduals::summary`), `ResidualSummary::{push, merge, count}`.
//!
//! Invariants: attitudes and rotations are unit quaternions (norm 1 ± 1e-12 in `f64`,
//! 1 ± 1e-5 in `f32`, a few roundings of a normalised quaternion), observed directions are
//! finite unit vectors in front of the tracker, focal-plane angles and residuals are finite,
//! counts are as scheduled; bad input gives the typed error naming the parameter.

mod robust_support;

use nalgebra::{Matrix3, Quaternion, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::three_axis::{
    AttitudeMotion, Exposure, Gyro3, GyroPropagated, GyroSample3, ResidualSummary, SingleAxisOscillation,
    StarTracker, ThreeAxisError, focal_plane_angles, paper_trackers, propagate_rotation, star_residuals,
};
use pseudonoise::{Error, Propagation, RateSensor, Real, Schedule, Sinusoid, Span, Time};
use robust_support::{any_f32, any_f64, names_one_of};

/// Norm tolerance of a unit quaternion built by the crate, per float type.
fn unit_tol<T: Real>() -> f64 {
    1e4 * T::epsilon().as_f64()
}

fn is_unit<T: Real>(q: &UnitQuaternion<T>) -> bool {
    let n = q.quaternion().norm().as_f64();
    n.is_finite() && (n - 1.0).abs() <= unit_tol::<T>()
}

fn vec3<T: Real>(s: impl Strategy<Value = T> + Clone) -> impl Strategy<Value = Vector3<T>> {
    (s.clone(), s.clone(), s).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A unit quaternion from raw (unchecked) coordinates: the strategies below feed arbitrary
/// coordinates, NaN included, to test the constructors' checks.
fn raw_quaternion<T: Real>(w: T, x: T, y: T, z: T) -> UnitQuaternion<T> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

/// The error a three-axis constructor returns names a parameter among `names` (for the
/// `Model` wrapper) or is one of the geometric variants.
fn typed(e: &ThreeAxisError, names: &[&str]) -> Result<(), TestCaseError> {
    match e {
        ThreeAxisError::Model(m) => names_one_of(m, names),
        ThreeAxisError::ZeroVector { parameter, .. }
        | ThreeAxisError::NonUnitVector { parameter, .. }
        | ThreeAxisError::NonUnitQuaternion { parameter, .. }
        | ThreeAxisError::NonOrthonormal { parameter, .. } => {
            prop_assert!(names.contains(parameter), "{e:?} names none of {names:?}");
            Ok(())
        }
        ThreeAxisError::FieldOfView { .. }
        | ThreeAxisError::NoStars
        | ThreeAxisError::StarOutsideFieldOfView { .. }
        | ThreeAxisError::SpreadTooWide { .. } => Ok(()),
        _ => Err(TestCaseError::fail(format!("unexpected {e:?}"))),
    }
}

fn tracker_case<T: Real>(
    perturb: Vector3<T>,
    half_fov: T,
    star: Vector3<T>,
    qw: T,
    sigma: T,
) -> Result<(), TestCaseError> {
    // An alignment near a rotation, perturbed by arbitrary values (NaN included).
    let rot = UnitQuaternion::from_euler_angles(T::of(0.3), T::of(-0.2), T::of(1.1)).to_rotation_matrix();
    let mut m: Matrix3<T> = rot.into_inner();
    m[(0, 0)] += perturb.x;
    m[(1, 2)] += perturb.y;
    let base = raw_quaternion(qw, T::zero(), T::zero(), T::zero());
    let boresight = rot.inverse() * Vector3::z();
    let catalog = [Unit::new_unchecked(boresight), Unit::new_unchecked(star)];
    let schedule = Schedule::new(T::zero(), T::one()).expect("valid");
    match StarTracker::new(schedule, m, half_fov, catalog, &base) {
        Ok(t) => {
            prop_assert!(half_fov > T::zero() && half_fov < T::frac_pi_2());
            let e = Exposure { index: 0, time: Time::new(T::zero()), attitude: UnitQuaternion::identity() };
            for tr in [t, t.with_id(7)] {
                prop_assert_eq!(tr.observations(&e).count(), 2, "both stars lie in the field at base");
                match tr.with_noise_arcsec(sigma, 3) {
                    Ok(noisy) => {
                        // The noise is added to each focal-plane angle; a star of the field has
                        // both angles within half_fov, and the crate's Box–Muller normals are
                        // bounded by √(−2 ln 2⁻⁵³) < 8.58 (uniforms of 53 bits, never 0). So the
                        // noisy direction stays in front of the tracker (both angles below π/2)
                        // whenever half_fov + 8.58σ < π/2; beyond, a noise of ≳ 1 rad may
                        // legitimately wrap an angle past π/2.
                        let sigma_rad = sigma.as_f64() * std::f64::consts::PI / 648_000.0;
                        let in_front = half_fov.as_f64() + 8.58 * sigma_rad < std::f64::consts::FRAC_PI_2;
                        for o in noisy.observations(&e) {
                            let n = o.measured.norm().as_f64();
                            prop_assert!(
                                (n - 1.0).abs() <= unit_tol::<T>() && (!in_front || o.measured.z > T::zero()),
                                "{o:?}"
                            );
                            let a = focal_plane_angles(&o.measured.into_inner());
                            prop_assert!(a.x.finite() && a.y.finite());
                            let back = tr.to_body(&o.measured);
                            prop_assert!(back.into_inner().iter().all(|x| x.finite()));
                        }
                    }
                    Err(e) => typed(&e, &["sigma_arcsec"])?,
                }
                let motion = tr.focal_plane_motion(&Vector3::x_axis());
                prop_assert!(motion.x.finite() && motion.y.finite());
                let d = tr.tracker_direction(&UnitQuaternion::identity(), &Vector3::y_axis());
                prop_assert!(d.iter().all(|x| x.finite()));
            }
        }
        Err(e) => typed(&e, &["alignment", "catalog", "base"])?,
    }
    Ok(())
}

fn motion_case<T: Real>(qw: T, axis: Vector3<T>, amp: T, t: T) -> Result<(), TestCaseError> {
    let Ok(v) = Sinusoid::new(amp, T::of(0.3), T::of(0.1)) else { return Ok(()) };
    let base = raw_quaternion(qw, T::of(0.6), T::zero(), T::zero());
    match SingleAxisOscillation::new(base, axis, v) {
        Ok(m) => {
            if t.finite() {
                use pseudonoise::three_axis::AttitudeMotion;
                let q = m.attitude(Time::new(t));
                // A rotation by θ(t) about the axis: unit for any representable θ.
                prop_assert!(is_unit(&q), "{q:?} at amplitude {amp:?}");
                prop_assert!(m.angle(Time::new(t)).finite());
            }
        }
        Err(e) => typed(&e, &["base", "axis"])?,
    }
    Ok(())
}

fn gyro_case<T: Real>(
    reference: T,
    bias: Vector3<T>,
    sigma: T,
    quantum: T,
    k: i64,
) -> Result<(), TestCaseError> {
    let v = Sinusoid::new(T::of(1e-4), T::of(0.3), T::of(0.1)).expect("valid");
    let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).expect("valid");
    let schedule = Schedule::new(T::zero(), T::of(0.25)).expect("valid");
    let k = k % 100_000;
    let g = match Gyro3::ideal(schedule).with_reference(reference) {
        Ok(g) => g,
        Err(e) => return typed(&e, &["reference"]),
    };
    prop_assert!(reference.finite());
    let m_ref = g.reference_attitude(&m);
    prop_assert!(is_unit(&m_ref));
    // Samples stay unit quaternions whenever the corrupted rotation vector's squared norm is
    // representable (nalgebra's exp forms |φ|²): |b|·|t_k − t_ref| and 40σ below √MAX / 100.
    let root = T::max_value().expect("max").as_f64().sqrt() / 100.0;
    let small = |x: T| x.abs().as_f64() < root / 40.0;
    let elapsed = (reference.as_f64() - k as f64 * 0.25).abs();
    if let Ok(gb) = g.with_bias(bias) {
        prop_assert!(bias.iter().all(|x| x.finite()));
        if bias.iter().all(|&x| x.abs().as_f64() * elapsed < root) {
            let s = gb.relative_sample(&m, k);
            prop_assert!(is_unit(&s.rotation), "bias {bias:?}: {s:?}");
        }
    } else {
        prop_assert!(!bias.iter().all(|x| x.finite()));
    }
    match g.with_angle_noise(sigma, 9) {
        Ok(gn) => {
            if small(sigma) {
                prop_assert!(is_unit(&gn.relative_sample(&m, k).rotation));
            }
        }
        Err(e) => typed(&e, &["sigma"])?,
    }
    match g.with_angle_quantum(quantum) {
        Ok(gq) => {
            let s = gq.relative_sample(&m, k);
            prop_assert!(is_unit(&s.rotation), "quantum {quantum:?}: {s:?}");
            prop_assert_eq!(gq.relative_sample(&m, k), s);
        }
        Err(e) => typed(&e, &["quantum"])?,
    }
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// Focal-plane angles of any finite vector: finite; the angle `a` of the x (y) axis is the
    /// one whose direction in the x–z (y–z) plane is the vector's: `x cos a = z sin a` (to the
    /// rounding of one `atan2` (≤ 1 ulp of |a| ≤ π, times |(x, z)| ≤ √2 after scaling the larger
    /// component to 1), `sin`, `cos`, two products and a difference: < 16ε) and
    /// `z cos a + x sin a = |(x, z)| ≥ 1` (pointing along, not against); unchanged when the
    /// vector is scaled by ½ (exact in binary, away from subnormals) and odd under mirroring of
    /// x or y; and in front of the tracker (`z > 0`) within (−π/2, π/2).
    #[test]
    fn focal_plane_any(v in vec3(any_f64())) {
        let a = focal_plane_angles(&v);
        if v.iter().all(|x| x.is_finite()) {
            prop_assert!(a.x.is_finite() && a.y.is_finite());
            let eps = f64::EPSILON;
            for (c, ang) in [(v.x, a.x), (v.y, a.y)] {
                let size = c.abs().max(v.z.abs());
                if size > 0.0 && size < 1e300 {
                    let (c, z) = (c / size, v.z / size);
                    prop_assert!((c * ang.cos() - z * ang.sin()).abs() <= 16.0 * eps, "{v:?}: angle {ang}");
                    prop_assert!(z * ang.cos() + c * ang.sin() >= 1.0 - 16.0 * eps, "{v:?}: angle {ang} points away");
                }
            }
            if v.iter().all(|x| *x == 0.0 || x.abs() > 1e-300) {
                prop_assert_eq!(focal_plane_angles(&(v * 0.5)), a);
            }
            let m = focal_plane_angles(&Vector3::new(-v.x, -v.y, v.z));
            // A zero component behind the tracker sits on the branch cut (±π): either sign.
            let cut = |c: f64| c == 0.0 && v.z.is_sign_negative();
            prop_assert!(m.x == -a.x || cut(v.x), "{v:?}: mirrored x {} vs {}", m.x, a.x);
            prop_assert!(m.y == -a.y || cut(v.y), "{v:?}: mirrored y {} vs {}", m.y, a.y);
            if v.z > 0.0 {
                prop_assert!(a.x.abs() <= std::f64::consts::FRAC_PI_2 && a.y.abs() <= std::f64::consts::FRAC_PI_2);
            }
        }
    }

    #[test]
    fn trackers_f64(p in vec3(prop_oneof![Just(0.0), any_f64()]), half in any_f64(), star in vec3(any_f64()), qw in prop_oneof![Just(1.0), any_f64()], sigma in any_f64()) {
        tracker_case(p, half, star, qw, sigma)?;
    }

    #[test]
    fn trackers_f32(p in vec3(prop_oneof![Just(0.0), any_f32()]), half in any_f32(), star in vec3(any_f32()), qw in prop_oneof![Just(1.0), any_f32()], sigma in any_f32()) {
        tracker_case(p, half, star, qw, sigma)?;
    }

    /// `paper_trackers` on arbitrary axes, bases, fields and spreads: two trackers of five stars
    /// each, all within the spread of their boresight, or a typed error.
    #[test]
    fn paper_layout(axis in vec3(prop_oneof![-1.0..1.0_f64, any_f64()]), qw in prop_oneof![Just(1.0), any_f64()], half in any_f64(), spread in any_f64()) {
        let base = raw_quaternion(qw, 0.0, 0.0, 0.0);
        let schedule = Schedule::new(0.0, 2.0).expect("valid");
        match paper_trackers(&base, &axis, schedule, half, spread) {
            Ok(trackers) => {
                for t in &trackers {
                    prop_assert_eq!(t.catalog().len(), 5);
                    let e = Exposure { index: 0, time: Time::new(0.0), attitude: UnitQuaternion::identity() };
                    for o in t.observations(&e) {
                        let angle = o.measured.xy().norm().atan2(o.measured.z);
                        prop_assert!(angle <= spread * (1.0 + 1e-9) + 1e-15, "{angle} > {spread}");
                    }
                }
            }
            Err(e) => typed(&e, &["axis", "base"])?,
        }
    }

    #[test]
    fn motions_f64(qw in prop_oneof![Just(0.8), any_f64()], axis in vec3(prop_oneof![Just(0.0), Just(1.0), any_f64()]), amp in prop_oneof![any_f64(), 0.0..4.0_f64], t in any_f64()) {
        motion_case(qw, axis, amp, t)?;
    }

    #[test]
    fn motions_f32(qw in prop_oneof![Just(0.8_f32), any_f32()], axis in vec3(prop_oneof![Just(0.0_f32), Just(1.0), any_f32()]), amp in prop_oneof![any_f32(), 0.0..4.0_f32], t in any_f32()) {
        motion_case(qw, axis, amp, t)?;
    }

    #[test]
    fn gyros_f64(r in any_f64(), b in vec3(prop_oneof![Just(0.0), any_f64()]), s in any_f64(), q in any_f64(), k in any::<i64>()) {
        gyro_case(r, b, s, q, k)?;
    }

    #[test]
    fn gyros_f32(r in any_f32(), b in vec3(prop_oneof![Just(0.0_f32), any_f32()]), s in any_f32(), q in any_f32(), k in any::<i64>()) {
        gyro_case(r, b, s, q, k)?;
    }

    /// `propagate_rotation` between arbitrary unit rotations and tags: a unit quaternion, exact
    /// at both samples.
    #[test]
    fn rotation_propagation(a in vec3(-3.0..3.0_f64), b in vec3(-3.0..3.0_f64), dt in robust_support::positive_f64(), u in 0.0..2.0_f64) {
        let s0 = GyroSample3 { index: 0, time: Time::new(0.0), rotation: UnitQuaternion::from_scaled_axis(a) };
        let s1 = GyroSample3 { index: 1, time: Time::new(dt), rotation: UnitQuaternion::from_scaled_axis(b) };
        let t = Time::new(u * dt);
        prop_assume!(t.value().is_finite());
        let r = propagate_rotation(&s0, &s1, t);
        prop_assert!(is_unit(&r), "{r:?}");
        prop_assert!(propagate_rotation(&s0, &s1, s0.time).angle_to(&s0.rotation) < 1e-12);
        prop_assert!(propagate_rotation(&s0, &s1, s1.time).angle_to(&s1.rotation) < 1e-12);
    }

    /// Residual streams for arbitrary amplitudes (up to 1 rad), frequencies, gyro intervals,
    /// initial attitudes and spans: finite residuals and attitude errors, five per exposure, or a
    /// typed error (non-unit initial attitude, empty or inverted span, missing gyro data).
    #[test]
    fn residual_streams(
        amp in prop_oneof![Just(0.0), 1e-9..1.0_f64],
        f in robust_support::positive_f64(),
        gi in robust_support::positive_f64(),
        qw in prop_oneof![Just(1.0), any_f64()],
        start in prop_oneof![Just(0.0), any_f64()],
        end in prop_oneof![Just(10.0), any_f64()],
        n in 0u64..6,
        interpolate in any::<bool>(),
    ) {
        let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
        let Ok(v) = Sinusoid::new(amp, f, 0.4) else { return Ok(()) };
        let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).expect("valid");
        let [tracker, _] = paper_trackers(&UnitQuaternion::identity(), &Vector3::x(), Schedule::new(0.0, 2.0).expect("valid"), 0.07, 0.05).expect("valid");
        let gyro = Gyro3::ideal(Schedule::new(0.0, gi).expect("valid")).with_reference(0.0).expect("valid");
        let initial = raw_quaternion(qw, 0.0, 0.0, 0.0);
        // Large amplitudes move stars out of the field: an unbounded window could then run
        // through astronomically many empty exposures before 50 residuals, so it is tried
        // only with stars that stay visible.
        let spans = if amp <= 0.01 { vec![Span::first(n), Span::Times { start, end }] } else { vec![Span::first(n)] };
        for span in spans {
            let est = match GyroPropagated::new(&m, gyro, mode, initial) {
                Ok(est) => est,
                Err(e) => { typed(&e, &["initial_error"])?; continue; }
            };
            let exact = GyroPropagated::exact(&m, gyro, mode);
            for which in [0, 1] {
                let stream = if which == 0 {
                    star_residuals(&m, &tracker, est.clone(), span).map(|s| s.take(50).collect::<Vec<_>>())
                } else {
                    star_residuals(&m, &tracker, exact.clone(), span).map(|s| s.take(50).collect::<Vec<_>>())
                };
                match stream {
                    Ok(rs) => {
                        // Five stars per exposure while the oscillation keeps them in the field
                        // (spread 0.05 + amplitude ≤ 0.01 < half-angle 0.07), at most five always.
                        if let Span::Indices { count, .. } = span {
                            prop_assert!(rs.len() as u64 <= 5 * count);
                            if amp <= 0.01 { prop_assert_eq!(rs.len() as u64, 5 * count); }
                        }
                        let mut summary = ResidualSummary::new();
                        for r in &rs {
                            prop_assert!(r.residual_arcsec.iter().all(|x| x.is_finite()), "{r:?}");
                            prop_assert!(r.attitude_error_arcsec.is_some_and(|e| e.iter().all(|x| x.is_finite())), "{r:?}");
                            summary.push(r);
                        }
                        let mut merged = ResidualSummary::new();
                        merged.merge(&summary);
                        prop_assert_eq!(merged.count(), rs.len() as u64);
                    }
                    Err(ThreeAxisError::Model(e)) => {
                        // OutOfReach: the gyro interval is that of this test's unbounded schedule.
                        let ok = matches!(e, Error::EmptySpan | Error::InvertedSpan { .. } | Error::InsufficientGyroData { .. } | Error::OutsideSchedule { .. })
                            || matches!(e, Error::OutOfReach { interval, .. } if interval == gi)
                            || names_one_of(&e, &["start", "end"]).is_ok();
                        prop_assert!(ok, "{e:?}");
                    }
                    Err(e) => prop_assert!(false, "{e:?}"),
                }
            }
        }
    }
}

/// The 3-axis gyro's two outputs agree: the absolute attitude of `RateSensor::sample` is the
/// telemetry rotation of `relative_sample` applied to the true reference attitude, ideal or with
/// every error source (bias, noise, quantum), and is the truth itself for an ideal gyro.
#[test]
fn gyro_sample_paths_agree() {
    let v = Sinusoid::new(1e-4_f64, 0.3, 0.1).expect("valid");
    let base = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9);
    let m = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid");
    let ideal = Gyro3::ideal(Schedule::new(0.0, 0.25).expect("valid")).with_reference(1.0).expect("valid");
    let noisy = ideal
        .with_bias(Vector3::new(1e-6, -2e-6, 5e-7))
        .and_then(|g| g.with_angle_noise(1e-6, 3))
        .and_then(|g| g.with_angle_quantum(1e-8))
        .expect("valid");
    for g in [ideal, noisy] {
        for k in [-5, 0, 3, 77] {
            let absolute = RateSensor::<f64, UnitQuaternion<f64>>::sample(&g, &m, k);
            let relative = g.relative_sample(&m, k);
            assert_eq!((absolute.index, absolute.time), (relative.index, relative.time));
            // Two quaternion products of unit quaternions: a few ulps.
            assert!(absolute.angle.angle_to(&(relative.rotation * g.reference_attitude(&m))) < 1e-15);
        }
    }
    let s = RateSensor::<f64, UnitQuaternion<f64>>::sample(&ideal, &m, 9);
    assert_eq!(s.angle, m.attitude(Schedule::new(0.0, 0.25).expect("valid").time(9)));
}

/// Regression: a 3-axis gyro quantum below a component's resolution (`x/q` overflows) made
/// every sample NaN; such components are left unchanged.
#[test]
fn gyro3_subnormal_quantum() {
    let v = Sinusoid::new(1e-4_f64, 0.3, 0.1).expect("valid");
    let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).expect("valid");
    let g = Gyro3::ideal(Schedule::new(0.0, 0.25).expect("valid")).with_reference(0.0).expect("valid");
    let gq = g.with_angle_quantum(5e-324).expect("positive");
    let (a, b) = (gq.relative_sample(&m, 44_041), g.relative_sample(&m, 44_041));
    assert!(is_unit(&a.rotation) && a.rotation.angle_to(&b.rotation) < 1e-15, "{a:?}");
}

/// Regression: residuals of exposures beyond the reach of an unbounded gyro schedule (i64
/// indices of a subnormal interval) were propagated from saturated indices and came out NaN;
/// `star_residuals` refuses them now, as the 1-D `residuals` does.
#[test]
fn star_residuals_beyond_the_gyro_index_range() {
    let v = Sinusoid::new(0.01_f64, 0.001, 0.4).expect("valid");
    let m = SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).expect("valid");
    let [tracker, _] = paper_trackers(
        &UnitQuaternion::identity(),
        &Vector3::x(),
        Schedule::new(0.0, 2.0).expect("valid"),
        0.07,
        0.05,
    )
    .expect("valid");
    let gyro = Gyro3::ideal(Schedule::new(0.0, 5e-324).expect("valid")).with_reference(0.0).expect("valid");
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        let r = star_residuals(&m, &tracker, GyroPropagated::exact(&m, gyro, mode), Span::first(3));
        // The unbounded schedule lacks nothing (issue 13): the last exposure, t = 4 s, is out of
        // reach of 2⁶³ intervals of 5e-324 s (about 4.6e-305 s); the first, t = 0, is not.
        assert_eq!(r.err(), Some(ThreeAxisError::Model(Error::OutOfReach { time: 4.0, interval: 5e-324 })));
    }
}

/// Regression: `propagate_rotation` with equal tags divided by zero (NaN quaternion); it returns
/// the nearer sample's rotation, as the 1-D `propagate` does.
#[test]
fn propagate_rotation_with_equal_tags() {
    let s0 = GyroSample3 { index: 0, time: Time::new(1.0_f64), rotation: UnitQuaternion::identity() };
    let s1 = GyroSample3 {
        index: 1,
        time: Time::new(1.0),
        rotation: UnitQuaternion::from_scaled_axis(Vector3::x() * 0.2),
    };
    let r = propagate_rotation(&s0, &s1, Time::new(2.0));
    assert!(is_unit(&r) && r.angle_to(&s0.rotation) == 0.0, "{r:?}");
}
