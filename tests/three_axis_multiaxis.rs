//! Vibration on several body axes (`three_axis::MultiAxisOscillation`) and its prediction per
//! tracker and focal-plane axis (`predict_multi_axis_tracker`, docs/theory.md, "Vibration on
//! several axes"), against the library's 3-axis simulation: `star_residuals` with the exact
//! propagation of an ideal gyro on the rotation group (`GyroPropagated::exact`), an independent
//! path (it never forms the first-order sum `Σ gᵢ pᵢ` the prediction is built on).
//!
//! Tolerances. Each check compares pooled sample statistics over `n` exposures (each with all six
//! stars) with the prediction. Counting exposures, not residuals, as the independent draws (the
//! stars of one exposure share the attitude error), the sample std has standard error at most
//! `s·√((κ − 1)/(4n))` and the sample mean at most `s/√n` (`s` the sample std, `κ` the sample
//! kurtosis). The checks allow five of those plus the second-order terms the prediction leaves
//! out, bounded by `A·σ_p` with `A` the summed amplitudes in radians (docs/theory.md §12 and
//! "Vibration on several axes": about 1e-4 of the pseudonoise here). Where a cross-axis term
//! matters, the test also shows that the model without it lies outside that tolerance.

use nalgebra::{Unit, UnitQuaternion, Vector2, Vector3};
use pseudonoise::analytic::{Window, incommensurate_std};
use pseudonoise::three_axis::*;
use pseudonoise::{MultiTone, Propagation, Schedule, Sinusoid, Span, Time, Vibration};

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
/// The paper's frequency, π/3 Hz.
const F1: f64 = std::f64::consts::PI / 3.0;
/// A second frequency, incommensurate with F1, the gyro and the tracker used below.
const F2: f64 = 0.71;
/// Star exposure interval, s.
const STAR_INTERVAL: f64 = 2.0;

/// Star directions in the tracker frame by their focal-plane angles (rad): one on the boresight,
/// five spread up to 0.1 rad from it.
const PATTERN: [(f64, f64); 6] =
    [(0.0, 0.0), (0.08, 0.03), (-0.06, 0.09), (0.02, -0.1), (-0.09, -0.05), (0.1, 0.1)];

type Tracker = StarTracker<f64, [Unit<Vector3<f64>>; 6]>;
type Components = Vec<AxisVibration<f64, Sinusoid<f64>>>;

fn base() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.4, -0.3, 1.2)
}

/// A tracker of alignment `alignment` (body → tracker) seeing `PATTERN` at the base attitude.
fn tracker(alignment: UnitQuaternion<f64>, noise_arcsec: f64) -> Tracker {
    let to_gci = (alignment * base()).inverse();
    let stars = PATTERN.map(|(a, b)| Unit::new_normalize(to_gci * Vector3::new(a.tan(), b.tan(), 1.0)));
    let matrix = alignment.to_rotation_matrix().into_inner();
    StarTracker::new(Schedule::new(0.0, STAR_INTERVAL).unwrap(), matrix, 0.2, stars, &base())
        .unwrap()
        .with_noise_arcsec(noise_arcsec, 5)
        .unwrap()
}

/// An oblique tracker: every body axis has a component on both focal-plane angles and along the
/// boresight.
fn oblique() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.3, -0.4, 0.7)
}

fn tone(amplitude_arcsec: f64, frequency: f64, phase: f64) -> Sinusoid<f64> {
    Sinusoid::new(amplitude_arcsec * ARCSEC, frequency, phase).unwrap()
}

fn component(axis: Vector3<f64>, v: Sinusoid<f64>) -> AxisVibration<f64, Sinusoid<f64>> {
    AxisVibration::new(axis.normalize(), v).unwrap()
}

#[derive(Debug)]
struct Pooled {
    mean: f64,
    std: f64,
    kurtosis: f64,
}

/// Mean, std (n − 1) and kurtosis per focal-plane axis of the residuals (arcsec) over `n`
/// exposures.
fn simulate(
    motion: &MultiAxisOscillation<f64, Sinusoid<f64>, Components>,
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

fn span(n: u64) -> Window<f64> {
    Window::Duration(n as f64 * STAR_INTERVAL)
}

/// Summed amplitude of the components, rad.
fn amplitude(c: &Components) -> f64 {
    c.iter().map(|c| c.vibration().amplitude()).sum()
}

/// Checks mean and std on both axes; returns the std tolerances.
fn check(p: &MultiAxisPrediction<f64>, s: &[Pooled; 2], n: u64, amplitude: f64) -> [f64; 2] {
    [0, 1].map(|i| {
        let second_order = amplitude * p.pseudonoise_std_arcsec[i].max(p.mean_arcsec[i].abs());
        let tol = 5.0 * s[i].std * ((s[i].kurtosis - 1.0) / (4.0 * n as f64)).sqrt() + second_order;
        let mtol = 5.0 * s[i].std / (n as f64).sqrt() + second_order;
        let (ds, dm) = ((s[i].std - p.std_arcsec[i]).abs(), (s[i].mean - p.mean_arcsec[i]).abs());
        println!(
            "axis {i}: std sim {:.6} pred {:.6} (rel {:.2e}, tol {:.2e}); mean sim {:.6} pred {:.6} (tol {:.2e})",
            s[i].std,
            p.std_arcsec[i],
            ds / p.std_arcsec[i],
            tol / p.std_arcsec[i],
            s[i].mean,
            p.mean_arcsec[i],
            mtol
        );
        assert!(ds < tol, "axis {i}: realised std {} vs predicted {} (tolerance {tol})", s[i].std, p.std_arcsec[i]);
        assert!(dm < mtol, "axis {i}: realised mean {} vs predicted {} (tolerance {mtol})", s[i].mean, p.mean_arcsec[i]);
        tol
    })
}

/// Runs prediction and simulation for `components` on `tracker`, gyro interval `dt`.
fn run(
    components: Components,
    tracker: &Tracker,
    dt: f64,
    mode: Propagation,
    n: u64,
) -> (MultiAxisPrediction<f64>, [Pooled; 2], [f64; 2]) {
    let a = amplitude(&components);
    let motion = MultiAxisOscillation::new(base(), components).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, dt).unwrap()).with_reference(0.0).unwrap();
    let p = predict_multi_axis_star_tracker(&motion, gyro.schedule(), mode, span(n), tracker).unwrap();
    let s = simulate(&motion, tracker, &gyro, mode, n);
    let tol = check(&p, &s, n, a);
    (p, s, tol)
}

/// The statistics without cross terms between components: each component predicted alone, the
/// pooled variances added (means zero in the cases that use it).
fn without_cross_terms(
    components: &Components,
    tracker: &Tracker,
    dt: f64,
    mode: Propagation,
    n: u64,
) -> Vector2<f64> {
    let gyro = Schedule::new(0.0, dt).unwrap();
    let var = components.iter().fold(Vector2::zeros(), |acc, c| {
        let motion = MultiAxisOscillation::new(base(), vec![*c]).unwrap();
        let p = predict_multi_axis_star_tracker(&motion, &gyro, mode, span(n), tracker).unwrap();
        acc + p.pseudonoise_std_arcsec.component_mul(&p.pseudonoise_std_arcsec)
    });
    var.map(f64::sqrt)
}

#[test]
fn one_component_is_the_single_axis_oscillation() {
    // Two constructions of M(t) for one component: the rotation-vector exponential here and
    // `from_axis_angle(a, −θ)·base` in SingleAxisOscillation (eq. 9 on a base attitude).
    let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
    let v = Sinusoid::new(0.3, 0.7, 0.4).unwrap(); // large enough to exercise the libm branch
    let single = SingleAxisOscillation::new(base(), axis, v).unwrap();
    let multi = MultiAxisOscillation::new(base(), [AxisVibration::new(axis, v).unwrap()]).unwrap();
    let small = Sinusoid::new(15.0 * ARCSEC, 0.7, 0.4).unwrap();
    let single_small = SingleAxisOscillation::new(base(), axis, small).unwrap();
    let multi_small = MultiAxisOscillation::new(base(), [AxisVibration::new(axis, small).unwrap()]).unwrap();
    for k in 0..200 {
        let t = Time::new(0.0173 * k as f64);
        assert!(single.attitude(t).angle_to(&multi.attitude(t)) < 1e-15, "t = {t:?}");
        assert!(single_small.attitude(t).angle_to(&multi_small.attitude(t)) < 1e-15, "t = {t:?}");
    }
    // No components: the base attitude.
    let none = MultiAxisOscillation::<f64, Sinusoid<f64>, _>::new(base(), []).unwrap();
    assert_eq!(none.attitude(Time::new(3.0)), base());
}

#[test]
fn components_add_in_the_rotation_vector_in_any_order() {
    let x = component(Vector3::x(), Sinusoid::new(0.01, 1.0, 0.0).unwrap());
    let y = component(Vector3::new(0.0, 1.0, 1.0), Sinusoid::new(0.02, 1.7, 1.0).unwrap());
    let xy = MultiAxisOscillation::new(base(), [x, y]).unwrap();
    let yx = MultiAxisOscillation::new(base(), [y, x]).unwrap();
    for k in 0..50 {
        let t = Time::new(0.041 * k as f64);
        let phi = x.axis().into_inner() * x.vibration().displacement_at(t)
            + y.axis().into_inner() * y.vibration().displacement_at(t);
        // M = exp(−φ)·base, so M·baseᵀ is the rotation of scaled axis −φ.
        let rel = xy.attitude(t) * base().inverse();
        // Rounding of the products with the base: a few ulps of 1.
        assert!((rel.scaled_axis() + phi).norm() < 1e-15, "t = {t:?}");
        assert!(xy.attitude(t).angle_to(&yx.attitude(t)) < 1e-15);
    }
}

#[test]
fn body_rate_is_the_rotation_vector_rate_plus_the_second_order_cross_term() {
    // docs: ω = φ̇ − ½ φ × φ̇ + O(|φ|²|φ̇|). The body rate from a central difference of M:
    // Ṁ = −[ω]ₓ M, so M(t + h)·M(t − h)ᵀ = exp(−2h ω) + O(h³).
    let (a, b) = (0.02, 0.015); // rad: the cross term is ~1e-2 of the rate, the cubic ~1e-4
    let x = component(Vector3::x(), Sinusoid::new(a, 1.0, 0.0).unwrap());
    let y = component(Vector3::y(), Sinusoid::new(b, 1.6, 0.7).unwrap());
    let m = MultiAxisOscillation::new(UnitQuaternion::identity(), [x, y]).unwrap();
    let h = 1e-5;
    let mut largest_cross: f64 = 0.0;
    for k in 1..40 {
        let t = 0.037 * k as f64;
        let d = m.attitude(Time::new(t + h)) * m.attitude(Time::new(t - h)).inverse();
        let omega = -d.scaled_axis() / (2.0 * h);
        let phi = m.rotation_vector(Time::new(t));
        let rate = |v: &Sinusoid<f64>| v.amplitude() * v.angular_frequency() * v.phase_at(Time::new(t)).cos();
        let phi_dot = Vector3::new(rate(x.vibration()), rate(y.vibration()), 0.0);
        let cross = -0.5 * phi.cross(&phi_dot);
        let cubic_bound = phi.norm().powi(2) * phi_dot.norm() / 6.0 + 1e-9;
        assert!((omega - phi_dot - cross).norm() < cubic_bound, "t = {t}");
        largest_cross = largest_cross.max(cross.norm() / cubic_bound);
    }
    // The cross term is really there: much larger than what the check tolerates.
    assert!(largest_cross > 20.0, "{largest_cross}");
}

#[test]
fn two_axes_two_tones_away_from_resonance() {
    // 15″ at π/3 Hz about body x and 8″ at 0.71 Hz about (0, 1, 1)/√2; gyro at cadence 0.37 of
    // the first tone (0.262 of the second), interpolation and extrapolation.
    let n = 20_000;
    let dt = 0.37 / F1;
    let c = || {
        vec![
            component(Vector3::x(), tone(15.0, F1, 0.3)),
            component(Vector3::new(0.0, 1.0, 1.0), tone(8.0, F2, 1.1)),
        ]
    };
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        println!("two axes, two tones, c = 0.37, {mode:?}");
        let (p, s, tol) = run(c(), &tracker(oblique(), 0.0), dt, mode, n);
        assert_eq!((p.tones, p.frequencies), (2, 2));
        // Distinct incommensurate frequencies: no cross term, the variances add.
        let plain = without_cross_terms(&c(), &tracker(oblique(), 0.0), dt, mode, n);
        for i in 0..2 {
            assert!((p.std_arcsec[i] - plain[i]).abs() < 1e-9 * plain[i]);
            assert!(p.mean_arcsec[i].abs() < 1e-9 && s[i].std > 10.0 * tol[i]);
        }
    }
}

#[test]
fn two_axes_with_one_tone_at_an_exact_gyro_resonance() {
    // The gyro interval is the period of the first tone (c = 1), whose phase at the gyro samples
    // is π/6: its pseudonoise has mean −A/2 and std A/√2 (docs/theory.md §3), spread over the
    // stars by their gains; the second tone (c = 0.68) adds its incommensurate variance.
    let n = 20_000;
    let dt = 1.0 / F1;
    let c = vec![
        component(Vector3::x(), tone(15.0, F1, std::f64::consts::FRAC_PI_6)),
        component(Vector3::new(0.0, 1.0, 1.0), tone(8.0, F2, 1.1)),
    ];
    println!("two axes, two tones, first at c = 1 (phase π/6)");
    let (p, s, _) = run(c, &tracker(oblique(), 0.0), dt, Propagation::Interpolate, n);
    assert_eq!(p.rate_resonance.map(|r| r.verdict()), Some(pseudonoise::analytic::Verdict::Exact));
    // The resonant means (checked against the simulation above) are far from zero.
    for (sim, pred) in s.iter().zip(p.mean_arcsec.iter()) {
        assert!(sim.mean.abs() > 0.1 && pred.abs() > 0.1, "the resonant mean shows: {}", sim.mean);
    }
    // At c = 1/2 with the first tone at phase π/3 (interpolation, docs/theory.md §3's law),
    // with tracker noise.
    let dt = 0.5 / F1;
    let c = vec![
        component(Vector3::x(), tone(15.0, F1, std::f64::consts::FRAC_PI_3)),
        component(Vector3::z(), tone(8.0, F2, 0.2)),
    ];
    let t = tracker(oblique(), 2.0);
    println!("two axes, two tones, first at c = 1/2 (phase π/3), 2″ noise");
    let (p, s, tol) = run(c.clone(), &t, dt, Propagation::Interpolate, n);
    assert_eq!(p.frequencies, 2);
    // The phase-averaged (incommensurate) statistics, from the same prediction over an unbounded
    // record with the gyro detuned by 1e-3 (a near resonance averages out there): the resonant
    // law at the actual phase is what the simulation shows, far outside the tolerance of it.
    let motion = MultiAxisOscillation::new(base(), c).unwrap();
    let detuned = Schedule::new(0.0, dt * (1.0 + 1e-3)).unwrap();
    let averaged =
        predict_multi_axis_star_tracker(&motion, &detuned, Propagation::Interpolate, Window::Unbounded, &t)
            .unwrap();
    for i in 0..2 {
        println!(
            "  phase-averaged: {:.6} (off by {:.1} tolerances)",
            averaged.std_arcsec[i],
            (s[i].std - averaged.std_arcsec[i]).abs() / tol[i]
        );
        assert!(
            (s[i].std - averaged.std_arcsec[i]).abs() > 5.0 * tol[i],
            "axis {i}: {} vs {}",
            s[i].std,
            averaged.std_arcsec[i]
        );
    }
}

#[test]
fn same_frequency_in_phase_and_in_quadrature() {
    // 12″ about body x and 9″ about body y at the same frequency, seen by a tracker whose
    // boresight is body z and whose axes are turned 45° about it: each focal-plane angle sees
    // (p_x ± p_y)/√2 on the boresight. In phase the two tones add coherently on one angle and
    // cancel partly on the other — the cross term ½ AₓA_y H² cos(φₓ − φ_y) of docs/theory.md;
    // in quadrature the cross term vanishes and the variances add.
    let n = 20_000;
    let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    let t = tracker(turned, 0.0);
    let c = |phase_y: f64| {
        vec![
            component(Vector3::x(), tone(12.0, F1, 0.4)),
            component(Vector3::y(), tone(9.0, F1, 0.4 + phase_y)),
        ]
    };
    for (dt, what) in [(0.37 / F1, "incommensurate"), (0.5 / F1, "c = 1/2"), (1.0 / F1, "c = 1")] {
        println!("{what}, in phase");
        let (p, s, tol) = run(c(0.0), &t, dt, Propagation::Interpolate, n);
        assert_eq!(p.frequencies, 1);
        let plain = without_cross_terms(&c(0.0), &t, dt, Propagation::Interpolate, n);
        for i in 0..2 {
            println!(
                "  without the cross term: {:.6} (off by {:.1} tolerances)",
                plain[i],
                (s[i].std - plain[i]).abs() / tol[i]
            );
            assert!(
                (s[i].std - plain[i]).abs() > 5.0 * tol[i],
                "{what}, axis {i}: the cross term shows ({} vs {})",
                s[i].std,
                plain[i]
            );
        }
        println!("{what}, in quadrature");
        let quadrature = c(std::f64::consts::FRAC_PI_2);
        let (_, s, tol) = run(quadrature.clone(), &t, dt, Propagation::Interpolate, n);
        let plain = without_cross_terms(&quadrature, &t, dt, Propagation::Interpolate, n);
        for i in 0..2 {
            let off = (s[i].std - plain[i]).abs();
            println!("  without the cross term: {:.6} (off by {:.1} tolerances)", plain[i], off / tol[i]);
            // In quadrature the a·cos(φₓ − φ_y) part vanishes; at c = 1/2 the phase-law part
            // −Re(e^{i(φₓ+φ_y)} ℓ) remains (docs/theory.md), elsewhere ℓ = 0 and the variances add.
            if what == "c = 1/2" {
                assert!(off > 5.0 * tol[i], "{what}, axis {i}: {} vs {}", s[i].std, plain[i]);
            } else {
                assert!(off < tol[i], "{what}, axis {i}: {} vs {}", s[i].std, plain[i]);
            }
        }
    }
    // Away from resonance the in-phase std of a boresight star is exactly the coherent sum:
    // (12 ± 9)/√2 · σ(c) on the two angles (docs/theory.md §2 for σ(c)).
    let q = UnitQuaternion::identity();
    let boresight = [turned.inverse() * Vector3::z_axis()];
    let g = TrackerGeometry::new(&turned, &q, &boresight, 0.0).unwrap();
    let gyro = Schedule::new(0.0, 0.37 / F1).unwrap();
    let c0: Components =
        vec![component(Vector3::x(), tone(12.0, F1, 0.4)), component(Vector3::y(), tone(9.0, F1, 0.4))];
    let p = predict_multi_axis_tracker(&c0, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)
        .unwrap();
    let sigma = incommensurate_std(0.37, Propagation::Interpolate).unwrap();
    let mut got = [p.std_arcsec.x, p.std_arcsec.y];
    got.sort_by(f64::total_cmp);
    assert!(
        (got[0] - 3.0 / 2f64.sqrt() * sigma).abs() < 1e-9
            && (got[1] - 21.0 / 2f64.sqrt() * sigma).abs() < 1e-9,
        "{got:?}"
    );
}

#[test]
fn several_tones_about_one_axis_through_a_multi_tone() {
    // A component may carry any vibration with tones: two tones about x in one MultiTone, one
    // about z, three distinct frequencies.
    let n = 10_000;
    let dt = 0.37 / F1;
    let x = MultiTone::new(vec![tone(10.0, F1, 0.0), tone(6.0, 1.93, 0.5)]).unwrap();
    let z = MultiTone::new(vec![tone(7.0, F2, 0.8)]).unwrap();
    let c = vec![AxisVibration::new(Vector3::x(), x).unwrap(), AxisVibration::new(Vector3::z(), z).unwrap()];
    let motion = MultiAxisOscillation::new(base(), c).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, dt).unwrap()).with_reference(0.0).unwrap();
    let t = tracker(oblique(), 0.0);
    let p = predict_multi_axis_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &t)
        .unwrap();
    assert_eq!((p.tones, p.frequencies), (3, 3));
    let est = GyroPropagated::exact(&motion, gyro, Propagation::Interpolate);
    let s = star_residuals(&motion, &t, est, Span::first(n)).unwrap().summary();
    for i in 0..2 {
        let std = s.focal_plane[i].std().unwrap();
        // Five standard errors of a std over 10⁴ exposures at kurtosis ≤ 3: 5·√(2/4·10⁻⁴) = 3.5e-2.
        assert!((std / p.std_arcsec[i] - 1.0).abs() < 0.035, "axis {i}: {std} vs {}", p.std_arcsec[i]);
    }
}

#[test]
fn a_resonant_sum_frequency_is_refused_and_would_be_wrong() {
    // 0.2 Hz and 0.3 Hz with 2 s exposures: the sum frequency completes exactly one cycle per
    // exposure, so the product of the two tones' pseudonoise does not average out. The
    // prediction refuses; the simulation shows the variance-add value is indeed wrong there.
    let n = 20_000;
    let dt = 0.37 / F1;
    let c =
        vec![component(Vector3::x(), tone(12.0, 0.2, 0.0)), component(Vector3::y(), tone(12.0, 0.3, 0.0))];
    let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    let t = tracker(turned, 0.0);
    let motion = MultiAxisOscillation::new(base(), c.clone()).unwrap();
    let gyro = Gyro3::ideal(Schedule::new(0.0, dt).unwrap()).with_reference(0.0).unwrap();
    let e = predict_multi_axis_star_tracker(&motion, gyro.schedule(), Propagation::Interpolate, span(n), &t)
        .unwrap_err();
    assert!(
        matches!(e, TrackerPredictionError::CrossResonance { harmonic: 0, sum: true, first_hz, second_hz } if first_hz == 0.2 && second_hz == 0.3),
        "{e:?}"
    );
    assert!(e.to_string().contains("sum frequency"), "{e}");
    let plain = without_cross_terms(&c, &t, dt, Propagation::Interpolate, n);
    let s = simulate(&motion, &t, &gyro, Propagation::Interpolate, n);
    let worst = (0..2).map(|i| (s[i].std / plain[i] - 1.0).abs()).fold(0.0, f64::max);
    println!("variance-add model off by {worst:.3} relative at the resonant sum frequency");
    assert!(worst > 0.05, "the cross term is large: {worst}");
    // Detuned so that the sum drifts through many cycles over the span: predicted again.
    println!("0.2 Hz + 0.3137 Hz (sum detuned by 0.027 cycles per exposure)");
    let c =
        vec![component(Vector3::x(), tone(12.0, 0.2, 0.0)), component(Vector3::y(), tone(12.0, 0.3137, 0.0))];
    run(c, &t, dt, Propagation::Interpolate, n);
}

#[test]
fn bad_input_is_refused() {
    struct Drift;
    impl Vibration<f64> for Drift {
        fn displacement(&self, t: f64) -> f64 {
            1e-6 * t
        }
    }
    let q = UnitQuaternion::identity();
    let stars = [Vector3::z_axis()];
    let g = TrackerGeometry::new(&q, &q, &stars, 0.0).unwrap();
    let gyro = Schedule::new(0.0, 0.3).unwrap();
    let c = [AxisVibration::new(Vector3::x(), Drift).unwrap()];
    let e = predict_multi_axis_tracker(&c, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)
        .unwrap_err();
    assert_eq!(e, TrackerPredictionError::Toneless { component: 0 });
    let many: Vec<_> = (0..=MULTI_AXIS_MAX_FREQUENCIES)
        .map(|k| component(Vector3::x(), tone(1.0, 1.0 + 0.01 * k as f64, 0.0)))
        .collect();
    let e = predict_multi_axis_tracker(&many, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)
        .unwrap_err();
    assert_eq!(e, TrackerPredictionError::TooManyFrequencies { max: MULTI_AXIS_MAX_FREQUENCIES });
    // Equal frequencies count once: 40 tones at two frequencies are fine.
    let equal: Vec<_> =
        (0..40).map(|k| component(Vector3::y(), tone(1.0, 1.0 + (k % 2) as f64, 0.1 * k as f64))).collect();
    let p = predict_multi_axis_tracker(&equal, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)
        .unwrap();
    assert_eq!((p.tones, p.frequencies), (40, 2));
    // A non-positive span is the 1-D layer's refusal.
    let e =
        predict_multi_axis_tracker(&equal, &gyro, None, Propagation::Interpolate, Window::Duration(0.0), &g)
            .unwrap_err();
    assert!(matches!(e, TrackerPredictionError::Analytic(_)), "{e:?}");
    // Axes are checked.
    assert!(matches!(
        AxisVibration::new(Vector3::new(1.0, 1.0, 0.0), Drift),
        Err(ThreeAxisError::NonUnitVector { parameter: "axis", .. })
    ));
    assert!(matches!(
        AxisVibration::new(Vector3::new(f64::NAN, 0.0, 0.0), Drift),
        Err(ThreeAxisError::ZeroVector { parameter: "axis", .. })
    ));
    // No components: no pseudonoise, the tracker noise alone.
    let g = TrackerGeometry::new(&q, &q, &stars, 3.0).unwrap();
    let none: [AxisVibration<f64, Sinusoid<f64>>; 0] = [];
    let p = predict_multi_axis_tracker(&none, &gyro, None, Propagation::Interpolate, Window::Unbounded, &g)
        .unwrap();
    assert_eq!(p.pseudonoise_std_arcsec, Vector2::zeros());
    assert!((p.std_arcsec - Vector2::new(3.0, 3.0)).norm() < 1e-12 && p.rate_resonance.is_none());
}

mod robust_support;

use proptest::prelude::*;
use robust_support::{any_f64, config, positive_f64};

/// A window: unbounded, or a span of any float (the 1-D layer refuses the non-positive and
/// non-finite ones).
fn any_window() -> impl Strategy<Value = Window<f64>> {
    prop_oneof![Just(Window::Unbounded), any_f64().prop_map(Window::Duration)]
}

proptest! {
    #![proptest_config(config())]

    /// Bad input at the new entry points (issue 13's rule: no public entry point panics): any
    /// axis, tone, gyro and exposure intervals and window give `Ok` with finite, non-negative
    /// statistics at least the tracker noise (for amplitudes up to 1 rad: beyond ~1e150 rad the
    /// squares overflow, documented), or a typed error naming what was refused.
    #[test]
    fn multi_axis_entry_points_never_panic(
        axis in (any_f64(), any_f64(), any_f64()),
        amplitude in positive_f64(),
        frequency in positive_f64(),
        second in positive_f64(),
        phase in any_f64(),
        dt in positive_f64(),
        hs in positive_f64(),
        window in any_window(),
        extrapolate in any::<bool>(),
    ) {
        let axis = Vector3::new(axis.0, axis.1, axis.2);
        let component = match (AxisVibration::new(axis, Sinusoid::unit(0.0).unwrap()), Sinusoid::new(amplitude, frequency, phase)) {
            (Err(e), _) => {
                prop_assert!(matches!(e, ThreeAxisError::ZeroVector { parameter: "axis", .. } | ThreeAxisError::NonUnitVector { parameter: "axis", .. }), "{e:?}");
                return Ok(());
            }
            (_, Err(_)) => return Ok(()), // the 1-D layer's refusal, tested in robust_1d
            (Ok(_), Ok(v)) => AxisVibration::new(axis, v).unwrap(),
        };
        let Ok(other) = Sinusoid::new(amplitude.min(1e-3), second, 0.3) else { return Ok(()) };
        let components = [component, AxisVibration::new(Vector3::y(), other).unwrap()];
        let (Ok(gyro), Ok(exposures)) = (Schedule::new(0.0, dt), Schedule::new(0.0, hs)) else { return Ok(()) };
        let q = UnitQuaternion::identity();
        let stars = [Vector3::z_axis(), Unit::new_normalize(Vector3::new(0.05, -0.02, 1.0))];
        let g = TrackerGeometry::new(&q, &q, &stars, 1.5).unwrap();
        let mode = if extrapolate { Propagation::Extrapolate } else { Propagation::Interpolate };
        for sensor in [None, Some(&exposures)] {
            match predict_multi_axis_tracker(&components, &gyro, sensor, mode, window, &g) {
                Ok(p) => {
                    prop_assert!(p.std_arcsec.iter().all(|&s| s.is_nan() || s >= 1.5 - 1e-12), "{p:?}");
                    if amplitude <= 1.0 {
                        let all = p.std_arcsec.iter().chain(p.mean_arcsec.iter()).chain(p.pseudonoise_std_arcsec.iter());
                        prop_assert!(all.clone().all(|x| x.is_finite()), "{p:?}");
                    }
                    prop_assert_eq!((p.tones, p.frequencies), (2, if second == frequency { 1 } else { 2 }));
                }
                Err(TrackerPredictionError::Analytic(_)) => {}
                Err(TrackerPredictionError::CrossResonance { .. }) => prop_assert!(sensor.is_some()),
                Err(e) => prop_assert!(false, "undocumented {e:?}"),
            }
        }
        let motion = MultiAxisOscillation::new(q, components).unwrap();
        let t = motion.attitude(Time::new(phase));
        prop_assert!(t.quaternion().coords.iter().all(|x| x.is_finite()) || !phase.is_finite() || amplitude > 1.0);
    }
}
