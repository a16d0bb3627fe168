//! Bad input at the public entry points release 0.2.0 added or changed (issue 13, "no public
//! entry point may panic on any input"), with arbitrary floats (NaN, ±∞, ±0, subnormals, MAX,
//! 1e±300) and integers; `f64`, and `f32` where the API is generic and cheap.
//!
//! Covered: `Declared::new`; `Gyro::with_delay` and its `sample`;
//! `DisplacementSensor::{with_bias, with_delay, with_quantum}` and its `measure`; `Schedule` as a
//! `RateSensor` / `AttitudeSensor` (1-D and 3-axis); `Attitude::perturbed` (`f64`, `f32`,
//! `UnitQuaternion`); `Gyro3::{ideal, with_reference, relative_sample}` and its `RateSensor`
//! sample; `CatalogTracker` (`expose`, `stars`) and `StarSensor` for `StarTracker`;
//! `GyroPropagated::{exact, new}` with a user gyro; `star_residuals` with a `CatalogTracker`;
//! `analytic::{predict (a Gyro with delay, noise, rate bias), predict_sensors,
//! predict_unsampled, delayed_incommensurate_std, classify_schedule (multi-tone, Gyro)}`;
//! `three_axis::{predict_tracker, predict_star_tracker, TrackerGeometry::{new, of_tracker,
//! project}, focal_plane_gain}`; `estimation::{SimulatedData::{new, from_gyro3, problem},
//! BlsSolution::estimate, MekfOutput::{estimate, last}}`; `io::Epoch as FromStr`.
//!
//! The property of every entry point: either `Ok` with the documented properties (finite
//! values, unit quaternions, counts) or the typed error its `# Errors` section documents, naming
//! the offending parameter; never a panic.
//!
//! Not asserted (known, not panics): a `Gyro3` rotation `exp(−b·(t − t_ref))` whose `|φ|²`
//! overflows is NaN (as in `robust_three_axis`); a simulated prediction whose pseudonoise
//! squares overflow reports a NaN std (`Summary`'s documented overflow behaviour); the MEKF can
//! return NaN states for a gyro epoch ~1e300 s from its data; `SimulatedData` and the simulated
//! predictions allocate or run one step per sample, so the cases here keep spans small.
//!
//! The `regression_*` tests pin the library fixes these properties led to (each fails on the
//! code before its fix).

mod robust_support;
#[path = "common/user_sensors.rs"]
mod user_sensors;
use user_sensors::LateGyro;

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::three_axis::{
    AttitudeEstimate, CatalogTracker, Gyro3, GyroPropagated, SingleAxisOscillation, StarSensor, StarTracker,
    ThreeAxisError, paper_trackers, star_residuals,
};
use pseudonoise::{
    AttitudeSensor, Declared, DisplacementSensor, Error, Gyro, GyroSample, Measurement, Propagation,
    RateSensor, Real, Sampled, Schedule, Sinusoid, Span,
};
use robust_support::{any_f32, any_f64, names_one_of, positive_f64};

/// How a constructor validates one scalar (the crate's `finite`, `non_negative`, `positive`).
#[derive(Clone, Copy, Debug)]
enum Rule {
    Finite,
    NonNegative,
    Positive,
}

/// The exact error a scalar check must return for `x` under `rule`; `None` when `x` passes.
fn rule_error(parameter: &'static str, x: f64, rule: Rule) -> Option<Error> {
    if !x.is_finite() {
        return Some(Error::NonFinite { parameter, value: x });
    }
    match rule {
        Rule::NonNegative if x < 0.0 => Some(Error::Negative { parameter, value: x }),
        Rule::Positive if x <= 0.0 => Some(Error::NonPositive { parameter, value: x }),
        _ => None,
    }
}

/// `got` is exactly `expected` (compared through `Debug`: NaN ≠ NaN, and the bits of the value
/// matter, `-0.0` included).
fn same_error<E: std::fmt::Debug>(got: &E, expected: &E) -> Result<(), TestCaseError> {
    prop_assert_eq!(format!("{got:?}"), format!("{expected:?}"));
    Ok(())
}

/// Norm tolerance of a unit quaternion built by the crate, per float type (as in
/// `robust_three_axis`: a few roundings of a normalised quaternion, with margin).
fn unit_tol<T: Real>() -> f64 {
    1e4 * T::epsilon().as_f64()
}

fn is_unit<T: Real>(q: &UnitQuaternion<T>) -> bool {
    let n = q.quaternion().norm().as_f64();
    n.is_finite() && (n - 1.0).abs() <= unit_tol::<T>()
}

/// A "unit" quaternion from raw (unchecked) coordinates, NaN included, to test the checks.
fn raw_quaternion<T: Real>(w: T, x: T, y: T, z: T) -> UnitQuaternion<T> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

/// The sample instant `start + k·interval − delay` in `f64` (exact enough to tell whether the
/// float type can represent it with room to spare).
fn instant(s: &Schedule<f64>, k: i64, delay: f64) -> f64 {
    s.start() + (k as f64) * s.interval() - delay
}

/// Representable with a margin of two: the crate's compensated time arithmetic is finite there.
fn comfortably_finite<T: Real>(x: f64) -> bool {
    x.is_finite() && x.abs() < T::max_finite().as_f64() / 2.0
}

fn declared_case<T: Real>(
    delay: T,
    bias: T,
    rate: T,
    noise: T,
    quantum: Option<T>,
) -> Result<(), TestCaseError> {
    // Checked in parameter order, as documented.
    let expected = rule_error("delay", delay.as_f64(), Rule::NonNegative)
        .or_else(|| rule_error("bias", bias.as_f64(), Rule::Finite))
        .or_else(|| rule_error("rate_bias", rate.as_f64(), Rule::Finite))
        .or_else(|| rule_error("noise", noise.as_f64(), Rule::NonNegative))
        .or_else(|| quantum.and_then(|q| rule_error("quantum", q.as_f64(), Rule::Positive)));
    match (Declared::new(delay, bias, rate, noise, quantum), expected) {
        (Ok(d), None) => {
            prop_assert!(d.delay == delay && d.bias == bias && d.rate_bias == rate && d.noise == noise);
            prop_assert_eq!(d.quantum, quantum);
            let zero = T::zero();
            let exact = delay == zero && bias == zero && rate == zero && noise == zero && quantum.is_none();
            prop_assert_eq!(d.is_exact(), exact);
        }
        (Err(e), Some(x)) => same_error(&e, &x)?,
        (r, x) => prop_assert!(false, "Declared::new = {r:?}, expected {x:?}"),
    }
    Ok(())
}

/// A valid schedule from arbitrary start and interval, or `None` (`Schedule::new` is covered by
/// `robust_1d`).
fn schedule<T: Real>(start: T, interval: T) -> Option<Schedule<T>> {
    Schedule::new(start, interval).ok()
}

fn gyro_delay_case(start: f64, interval: f64, delay: f64, k: i64) -> Result<(), TestCaseError> {
    let Some(s) = schedule(start, interval) else { return Ok(()) };
    let a = 2e-5;
    let v = Sinusoid::new(a, 0.7, 0.3).expect("valid tone");
    match (Gyro::ideal(s).with_delay(delay), rule_error("delay", delay, Rule::NonNegative)) {
        (Ok(g), None) => {
            prop_assert_eq!(g.delay(), delay);
            prop_assert_eq!(g.is_ideal(), delay == 0.0);
            prop_assert_eq!(g.declared().map(|d| d.delay), Some(delay));
            let out: GyroSample<f64> = g.sample(&v, k);
            prop_assert_eq!((out.index, out.time), (k, s.tag(k)));
            // A sine times A wherever the delayed instant is representable.
            if comfortably_finite::<f64>(instant(&s, k, delay)) {
                prop_assert!(
                    out.angle.is_finite() && out.angle.abs() <= a * (1.0 + 4.0 * f64::EPSILON),
                    "{out:?}"
                );
            }
        }
        (Err(e), Some(x)) => same_error(&e, &x)?,
        (r, x) => prop_assert!(false, "with_delay({delay:?}) = {r:?}, expected {x:?}"),
    }
    Ok(())
}

fn displacement_case(
    start: f64,
    interval: f64,
    bias: f64,
    delay: f64,
    quantum: f64,
    j: i64,
) -> Result<(), TestCaseError> {
    let Some(s) = schedule(start, interval) else { return Ok(()) };
    let a = 3e-5;
    let v = Sinusoid::new(a, 1.3, -0.4).expect("valid tone");
    let exact = DisplacementSensor::exact(s);
    let biased = match (exact.with_bias(bias), rule_error("bias", bias, Rule::Finite)) {
        (Ok(b), None) => b,
        (Err(e), Some(x)) => return same_error(&e, &x),
        (r, x) => return Err(TestCaseError::fail(format!("with_bias({bias:?}) = {r:?}, expected {x:?}"))),
    };
    prop_assert_eq!(biased.bias(), bias);
    let delayed = match (biased.with_delay(delay), rule_error("delay", delay, Rule::NonNegative)) {
        (Ok(d), None) => d,
        (Err(e), Some(x)) => return same_error(&e, &x),
        (r, x) => return Err(TestCaseError::fail(format!("with_delay({delay:?}) = {r:?}, expected {x:?}"))),
    };
    prop_assert_eq!(delayed.delay(), delay);
    prop_assert_eq!(delayed.is_exact(), bias == 0.0 && delay == 0.0);
    let reachable = comfortably_finite::<f64>(instant(&s, j, delay));
    let m: Measurement<f64> = delayed.measure(&v, j);
    prop_assert_eq!((m.index, m.time), (j, s.tag(j)));
    if reachable {
        // θ + bias, with |θ| ≤ A: within A (plus the rounding of the sum) of the bias.
        prop_assert!(m.value.is_finite(), "{m:?}");
        prop_assert!((m.value - bias).abs() <= a * (1.0 + 1e-12) + 2.0 * f64::EPSILON * bias.abs(), "{m:?}");
    }
    match (delayed.with_quantum(quantum), rule_error("quantum", quantum, Rule::Positive)) {
        (Ok(q), None) => {
            prop_assert_eq!(q.quantum(), Some(quantum));
            prop_assert!(!q.is_exact());
            let mq = q.measure(&v, j);
            prop_assert_eq!((mq.index, mq.time), (j, s.tag(j)));
            if reachable {
                // The unquantized value rounded to the nearest multiple of the quantum: within
                // half a quantum of it (plus the rounding of n·q), and finite.
                let x = m.value;
                prop_assert!(mq.value.is_finite(), "quantum {quantum:?}: {x:?} → {mq:?}");
                // When that multiple lies beyond the float range (|x| + q/2 > MAX), the nearest
                // representable one, within a quantum of x and closer to zero.
                let slack = 4.0 * f64::EPSILON * (quantum + x.abs());
                let nearest = (mq.value - x).abs() <= 0.5 * quantum + slack;
                let clipped = x.abs() + 0.5 * quantum > f64::MAX
                    && (mq.value - x).abs() <= quantum + slack
                    && mq.value.abs() <= x.abs();
                prop_assert!(nearest || clipped, "quantum {quantum:?}: {x:?} → {mq:?}");
            }
        }
        (Err(e), Some(x)) => same_error(&e, &x)?,
        (r, x) => prop_assert!(false, "with_quantum({quantum:?}) = {r:?}, expected {x:?}"),
    }
    Ok(())
}

/// A 1-D truth returning whatever the test gives (NaN, ±∞ included): the perfect sensor must
/// pass it through unchanged, whatever it is.
struct Constant(f64);
impl Motion<f64, f64> for Constant {
    fn attitude_at(&self, _: pseudonoise::Time<f64>) -> f64 {
        self.0
    }
}

/// A 3-axis truth returning a fixed (possibly invalid) quaternion.
struct Fixed(UnitQuaternion<f64>);
impl Motion<f64, UnitQuaternion<f64>> for Fixed {
    fn attitude_at(&self, _: pseudonoise::Time<f64>) -> UnitQuaternion<f64> {
        self.0
    }
}

fn bitwise(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

fn schedule_sensor_case(
    start: f64,
    interval: f64,
    value: f64,
    q: [f64; 4],
    k: i64,
) -> Result<(), TestCaseError> {
    let Some(s) = schedule(start, interval) else { return Ok(()) };
    // 1-D: the perfect sensor reports the truth at its tag, bit for bit (NaN payloads too).
    let g: GyroSample<f64> = RateSensor::<f64>::sample(&s, &Constant(value), k);
    prop_assert!(g.index == k && g.time == s.tag(k) && bitwise(g.angle, value), "{g:?}");
    let m: Measurement<f64> = AttitudeSensor::<f64>::measure(&s, &Constant(value), k);
    prop_assert!(m.index == k && m.time == s.tag(k) && bitwise(m.value, value), "{m:?}");
    // 3-axis: the same, for any quaternion the truth returns.
    let truth = raw_quaternion(q[0], q[1], q[2], q[3]);
    let g3: GyroSample<f64, UnitQuaternion<f64>> = RateSensor::sample(&s, &Fixed(truth), k);
    let m3: Measurement<f64, UnitQuaternion<f64>> = AttitudeSensor::measure(&s, &Fixed(truth), k);
    for c in 0..4 {
        prop_assert!(
            bitwise(g3.angle.coords[c], truth.coords[c]) && bitwise(m3.value.coords[c], truth.coords[c])
        );
    }
    prop_assert!(g3.index == k && m3.index == k && g3.time == s.tag(k) && m3.time == s.tag(k));
    // A perfect sensor declares no error.
    prop_assert_eq!(Sampled::declared(&s), Some(Declared::exact()));
    Ok(())
}

fn perturbed_scalar<T: Real + Attitude<T>>(x: T, d: [T; 3]) -> Result<(), TestCaseError> {
    // θ + δ₀ (one IEEE addition: compare bits with the sum computed here), the rest ignored.
    let p = x.perturbed(d);
    prop_assert_eq!(format!("{p:?}"), format!("{:?}", x + d[0]));
    Ok(())
}

fn perturbed_quaternion<T: Real>(q: UnitQuaternion<T>, d: [T; 3]) -> Result<(), TestCaseError> {
    let p = q.perturbed(d);
    // For a finite rotation vector whose squared norm is representable (nalgebra's exp forms
    // |δ|²) the result is a unit quaternion, and turning back by −δ restores `q` (to the rounding
    // of two exponentials and two products: the angle errors are ≲ ε·(1 + |δ|), so 1e3 ε·(1+|δ|)).
    let v = Vector3::from(d);
    let root = T::max_finite().as_f64().sqrt() / 4.0;
    let representable = d.iter().all(|x| x.finite() && x.abs().as_f64() < root);
    if is_unit(&q) && representable {
        prop_assert!(is_unit(&p), "{q:?} perturbed by {d:?}: {p:?}");
        // Large angles lose the fraction of the angle in sin/cos: only check moderate ones.
        let n = v.norm().as_f64();
        if n < 1e3 {
            let back = p.perturbed([-d[0], -d[1], -d[2]]);
            let tol = 1e3 * T::epsilon().as_f64() * (1.0 + n);
            prop_assert!(back.angle_to(&q).as_f64() <= tol, "{q:?} → {p:?} → {back:?}");
        }
    }
    Ok(())
}

fn gyro3_case(start: f64, interval: f64, reference: f64, k: i64, q: [f64; 4]) -> Result<(), TestCaseError> {
    let Some(s) = schedule(start, interval) else { return Ok(()) };
    let ideal = Gyro3::ideal(s);
    // Infallible; its reference is the schedule's start.
    prop_assert_eq!(ideal.reference().value(), start);
    prop_assert!(ideal.is_ideal());
    let g = match (ideal.with_reference(reference), rule_error("reference", reference, Rule::Finite)) {
        (Ok(g), None) => g,
        (Err(e), Some(x)) => return same_error(&e, &ThreeAxisError::Model(x)),
        (r, x) => {
            return Err(TestCaseError::fail(format!(
                "with_reference({reference:?}) = {r:?}, expected {x:?}"
            )));
        }
    };
    prop_assert_eq!(g.reference().value(), reference);
    let v = Sinusoid::new(1e-4, 0.3, 0.1).expect("valid tone");
    let base = UnitQuaternion::from_euler_angles(0.2, -0.5, 1.0);
    let m = SingleAxisOscillation::new(base, Vector3::x(), v).expect("valid motion");
    let reachable = comfortably_finite::<f64>(instant(&s, k, 0.0));
    let rel = g.relative_sample(&m, k);
    prop_assert_eq!((rel.index, rel.time), (k, s.tag(k)));
    if reachable {
        // M(t_k)·M(t_ref)⁻¹: a unit quaternion, a rotation by at most 2A about the body x axis
        // (both attitudes are oscillations of amplitude A about x from the same base).
        prop_assert!(is_unit(&rel.rotation), "{rel:?}");
        prop_assert!(rel.rotation.angle() <= 2e-4 * (1.0 + 1e-9) + 1e-15, "{rel:?}");
    }
    // As a RateSensor: the attitude the rotation reaches, the truth at t_k for an ideal gyro.
    let abs: GyroSample<f64, UnitQuaternion<f64>> = RateSensor::sample(&g, &m, k);
    prop_assert_eq!((abs.index, abs.time), (k, s.tag(k)));
    if reachable {
        prop_assert!(is_unit(&abs.angle));
        prop_assert!(abs.angle.angle_to(&base) <= 1e-4 * (1.0 + 1e-9) + 1e-15, "{abs:?}");
    }
    // Any truth (an invalid quaternion included) passes through the ideal gyro unchanged.
    let truth = raw_quaternion(q[0], q[1], q[2], q[3]);
    let pass: GyroSample<f64, UnitQuaternion<f64>> = RateSensor::sample(&g, &Fixed(truth), k);
    for c in 0..4 {
        prop_assert!(bitwise(pass.angle.coords[c], truth.coords[c]));
    }
    Ok(())
}

/// A user's 3-axis attitude sensor with a constant roll bias and a time-tag delay, implementing
/// the role trait once (as `examples/bring_your_own.rs`).
#[derive(Clone, Copy, Debug)]
struct Biased {
    schedule: Schedule<f64>,
    bias: f64,
    delay: f64,
}
impl Sampled<f64> for Biased {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
}
impl<A: Attitude<f64>> AttitudeSensor<f64, A> for Biased {
    fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
        let time = self.schedule.tag(j);
        let value =
            truth.attitude_at(self.schedule.time(j).offset(-self.delay)).perturbed([0.0, 0.0, self.bias]);
        Measurement { index: j, time, value }
    }
}

/// The oscillation of the 3-axis cases: amplitude 1e-4 rad about body x at the identity base,
/// which `paper_trackers` build their catalogs for.
fn oscillation(amplitude: f64) -> SingleAxisOscillation<f64, Sinusoid<f64>> {
    let v = Sinusoid::new(amplitude, 0.13, 0.4).expect("valid tone");
    SingleAxisOscillation::new(UnitQuaternion::identity(), Vector3::x(), v).expect("valid motion")
}

fn catalog_tracker_case(interval: f64, bias: f64, delay: f64, j: i64) -> Result<(), TestCaseError> {
    let Some(s) = schedule(0.0, interval) else { return Ok(()) };
    let base = UnitQuaternion::identity();
    let [t0, t1] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0).expect("valid"), 0.07, 0.05)
        .expect("the paper's trackers");
    let m = oscillation(1e-4);
    let reachable = comfortably_finite::<f64>(instant(&s, j, delay));
    // The crate's tracker: exposures are the truth, observations in catalog order, unit vectors.
    let e1 = t1.expose(&m, j);
    prop_assert_eq!((e1.index, t1.id()), (j, 1));
    let user = CatalogTracker::new(Biased { schedule: s, bias, delay }, t0);
    prop_assert_eq!(user.schedule(), &s);
    prop_assert_eq!(user.id(), 0);
    prop_assert_eq!(user.alignment(), t0.alignment());
    let e = user.expose(&m, j);
    prop_assert_eq!((e.index, e.time), (j, s.tag(j)));
    // Stars are counted exactly once per catalog entry in the field; each is a unit vector.
    let mut last = None;
    for o in user.stars(&e) {
        prop_assert!(o.star < 5 && last.is_none_or(|l| o.star > l), "catalog order");
        last = Some(o.star);
        prop_assert_eq!(o.tracker, 0);
        if o.measured.iter().all(|x| x.is_finite()) {
            prop_assert!((o.measured.norm() - 1.0).abs() < 1e-12, "{o:?}");
        }
    }
    if reachable && bias.is_finite() && bias.abs() < 1e-3 {
        // A roll below 1e-3 rad and a motion of 1e-4 rad keep the 5 stars (within 0.05 rad of the
        // boresight) inside the 0.07 rad field: all are seen.
        prop_assert!(is_unit(&e.attitude));
        prop_assert_eq!(user.stars(&e).count(), 5);
        prop_assert_eq!(t1.stars(&e1).count(), if comfortably_finite::<f64>(j as f64) { 5 } else { 0 });
    }
    Ok(())
}

fn propagated_case(
    interval: f64,
    delay: f64,
    w: f64,
    x: f64,
    first: i64,
    count: u64,
) -> Result<(), TestCaseError> {
    let Some(gs) = schedule(0.0, interval) else { return Ok(()) };
    let m = oscillation(1e-4);
    let base = UnitQuaternion::identity();
    let [t0, _] = paper_trackers(&base, &Vector3::x(), Schedule::new(0.0, 1.0).expect("valid"), 0.07, 0.05)
        .expect("the paper's trackers");
    // A user's gyro passes NaN delays through as NaN attitudes: only require no panic then.
    let sane = delay.is_finite() && delay.abs() < 1e3;
    let gyro = LateGyro { schedule: gs, delay: delay.abs() };
    let count = count % 6;
    let first = first % 1_000_000;
    let span = Span::Indices { first, count };
    let user = CatalogTracker::new(Biased { schedule: *t0.schedule(), bias: 1e-6, delay: 0.0 }, t0);
    let check = |r: Result<_, ThreeAxisError>| -> Result<(), TestCaseError> {
        match r {
            Ok(rs) => {
                let mut n = 0;
                for res in rs {
                    let res: pseudonoise::three_axis::StarResidual<f64> = res;
                    n += 1;
                    prop_assert!(!sane || res.residual_arcsec.iter().all(|v: &f64| v.is_finite()), "{res:?}");
                }
                prop_assert!(n <= 5 * count as usize);
            }
            Err(ThreeAxisError::Model(
                Error::EmptySpan
                | Error::InvertedSpan { .. }
                | Error::OutsideSchedule { .. }
                | Error::InsufficientGyroData { .. }
                | Error::OutOfReach { .. }
                | Error::OutOfRange { parameter: "count", .. },
            )) => {}
            Err(e) => prop_assert!(false, "star_residuals refused with an undocumented {e:?}"),
        }
        Ok(())
    };
    // `exact` is infallible and accepts a user gyro.
    let exact = GyroPropagated::exact(&m, gyro, Propagation::Interpolate);
    prop_assert_eq!(*exact.initial_error(), UnitQuaternion::identity());
    check(star_residuals(&m, &user, exact, span))?;
    // `new` refuses a non-unit starting error, naming it.
    let q = raw_quaternion(w, x, 0.0, 0.0);
    match GyroPropagated::new(&m, gyro, Propagation::Extrapolate, q) {
        Ok(est) => {
            prop_assert!(is_unit(&q) || (q.norm() - 1.0).abs() < 1e-6, "{q:?} accepted");
            check(star_residuals(&m, &user, est, span))?;
        }
        Err(ThreeAxisError::NonUnitQuaternion { parameter, .. }) => {
            prop_assert_eq!(parameter, "initial_error");
            prop_assert!(!is_unit(&q));
        }
        Err(e) => prop_assert!(false, "GyroPropagated::new refused with {e:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// `Declared::new`: the exact documented error, in parameter order; the fields as given.
    #[test]
    fn declared_new(d in any_f64(), b in any_f64(), r in any_f64(), n in any_f64(), q in proptest::option::of(any_f64())) {
        declared_case(d, b, r, n, q)?;
    }

    #[test]
    fn declared_new_f32(d in any_f32(), b in any_f32(), r in any_f32(), n in any_f32(), q in proptest::option::of(any_f32())) {
        declared_case(d, b, r, n, q)?;
    }

    /// `Gyro::with_delay` then `sample` at any index.
    #[test]
    fn gyro_with_delay_sample(start in any_f64(), interval in any_f64(), delay in any_f64(), k in any::<i64>()) {
        gyro_delay_case(start, interval, delay, k)?;
    }

    /// `DisplacementSensor::{with_bias, with_delay, with_quantum}` then `measure`.
    #[test]
    fn displacement_sensor_errors(
        start in any_f64(), interval in any_f64(), bias in any_f64(), delay in any_f64(),
        quantum in any_f64(), j in any::<i64>(),
    ) {
        displacement_case(start, interval, bias, delay, quantum, j)?;
    }

    /// A bare `Schedule` as a rate and an attitude sensor, 1-D and 3-axis.
    #[test]
    fn schedule_as_sensor(
        start in any_f64(), interval in any_f64(), value in any_f64(),
        q in proptest::array::uniform4(any_f64()), k in any::<i64>(),
    ) {
        schedule_sensor_case(start, interval, value, q, k)?;
    }

    /// `Attitude::perturbed` for `f64`, `f32` and `UnitQuaternion<f64>`/`<f32>`.
    #[test]
    fn attitude_perturbed(
        x in any_f64(), d in proptest::array::uniform3(any_f64()),
        xf in any_f32(), df in proptest::array::uniform3(any_f32()),
        e in proptest::array::uniform3(-3.0..3.0_f64), big in proptest::array::uniform3(any_f64()),
    ) {
        perturbed_scalar(x, d)?;
        perturbed_scalar(xf, df)?;
        let q = UnitQuaternion::from_euler_angles(e[0], e[1], e[2]);
        perturbed_quaternion(q, d)?;
        perturbed_quaternion(q, [d[0] * 1e-3, 0.0, d[2]])?;
        perturbed_quaternion(raw_quaternion(big[0], big[1], big[2], x), d)?;
        let qf = UnitQuaternion::from_euler_angles(e[0] as f32, e[1] as f32, e[2] as f32);
        perturbed_quaternion(qf, df)?;
    }

    /// `Gyro3::{ideal, with_reference, relative_sample}` and its `RateSensor` sample.
    #[test]
    fn gyro3_reference_and_samples(
        start in any_f64(), interval in any_f64(), reference in any_f64(), k in any::<i64>(),
        q in proptest::array::uniform4(any_f64()),
    ) {
        gyro3_case(start, interval, reference, k, q)?;
    }

    /// `CatalogTracker` (`new`, `expose`, `stars`, its `Sampled` and `StarSensor` parts) with a
    /// user sensor, and `StarSensor` for `StarTracker`.
    #[test]
    fn catalog_tracker(interval in any_f64(), bias in any_f64(), delay in any_f64(), j in any::<i64>()) {
        catalog_tracker_case(interval, bias, delay.abs(), j)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..robust_support::config() })]

    /// `GyroPropagated::{exact, new}` with a user gyro, through `star_residuals` with a
    /// `CatalogTracker` (64 cases: each one runs up to 30 star residuals).
    #[test]
    fn propagated_user_gyro_residuals(
        interval in any_f64(), delay in any_f64(), w in any_f64(), x in any_f64(),
        first in any::<i64>(), count in any::<u64>(),
    ) {
        propagated_case(interval, delay, w, x, first, count)?;
    }
}

/// Regression (found writing this file): a quantum near the float range made a measurement
/// infinite, because the nearest multiple of the quantum lay beyond the range (0.9·MAX rounded to
/// multiples of 0.6·MAX is 2·0.6·MAX = 1.2·MAX → +∞). It is now the nearest representable
/// multiple, 0.6·MAX (the exact value below: one multiplication by 1, so no rounding).
#[test]
fn regression_quantum_near_the_float_range() {
    let v = Sinusoid::new(0.0_f64, 1.0, 0.0).expect("at rest");
    let s = Schedule::new(0.0, 0.1).expect("valid");
    let q = 0.6 * f64::MAX;
    let sensor = DisplacementSensor::exact(s).with_bias(0.9 * f64::MAX).and_then(|s| s.with_quantum(q));
    assert_eq!(sensor.map(|s| s.measure(&v, 3).value), Ok(q));
    // The same quantizer serves the gyros: an angle bias·t ≈ 0.95·MAX at t = 3 s (x/q ≈ 1.58,
    // whose nearest multiple 2q is beyond the range).
    let g = Gyro::ideal(s).with_bias(0.95 * f64::MAX / 3.0).and_then(|g| g.with_angle_quantum(q));
    assert_eq!(g.map(|g| g.sample(&v, 30).angle), Ok(q));
    displacement_case(0.0, 0.1, 0.9 * f64::MAX, 0.0, q, 3).expect("property holds");
    displacement_case(0.0, 0.1, -f64::MAX, 0.0, q, 3).expect("property holds");
}

// ---------------------------------------------------------------------------------------------
// analytic

use pseudonoise::MultiTone;
use pseudonoise::analytic::{
    AnalyticError, Method, Prediction, Window, classify_schedule, delayed_incommensurate_std,
    incommensurate_std, predict, predict_sensors, predict_unsampled,
};

/// Most measurements a case lets a simulation run over (the fallback of a quantized sensor runs
/// the time-domain engine measurement by measurement).
const SIMULATION_BUDGET: f64 = 2e4;

/// The window of a prediction case: unbounded, or a duration drawn anywhere (bad ones included).
fn window(span: f64, bounded: bool) -> Window<f64> {
    if bounded { Window::Duration(span) } else { Window::Unbounded }
}

/// What a prediction must be: `Ok` with a finite mean and a finite, non-negative std, or one of
/// the errors `predict_sensors` documents (the span check, a drift over an unbounded window, a
/// simulation that needs a finite window or a sensor schedule, the engine's refusals and the
/// declaration checks).
///
/// `finite`: the declared effects are moderate, so the result must be finite; otherwise a std
/// (or mean) beyond the float range may be ±∞, but never NaN, and the std never negative.
fn check_prediction(
    r: Result<Prediction<f64>, AnalyticError>,
    what: &str,
    finite: bool,
) -> Result<Option<Prediction<f64>>, TestCaseError> {
    match r {
        Ok(p) => {
            // A simulation's `Summary` lets an overflowing sum of squares show as NaN (its
            // documented behaviour): only there, and only for effects beyond the moderate range.
            let simulated = matches!(p.method, Method::Simulation { .. });
            prop_assert!(!p.mean.is_nan() && (!p.std.is_nan() || simulated && !finite), "{what}: {p:?}");
            prop_assert!(p.std.is_nan() || p.std >= 0.0, "{what}: {p:?}");
            prop_assert!(!finite || (p.mean.is_finite() && p.std.is_finite()), "{what}: {p:?}");
            Ok(Some(p))
        }
        Err(AnalyticError::UnboundedDrift { rate }) => {
            prop_assert!(rate.is_finite() && rate != 0.0, "{what}: drift {rate}");
            Ok(None)
        }
        Err(AnalyticError::NeedsSensorSimulation { .. }) => Ok(None),
        // A simulation whose pseudonoise overflows (a drift r·t beyond the float range) names
        // the first such measurement (documented for `predict`, hence `predict_sensors`).
        Err(AnalyticError::NonFiniteVibration { time, value }) if !finite => {
            prop_assert!(!value.is_finite() && !time.is_nan(), "{what}: {time} {value}");
            Ok(None)
        }
        Err(AnalyticError::Model(e)) => {
            let typed = matches!(
                e,
                Error::InvertedSpan { .. }
                    | Error::EmptySpan
                    | Error::InsufficientGyroData { .. }
                    | Error::OutOfReach { .. }
                    | Error::OutsideSchedule { .. }
                    | Error::Unresolvable { .. }
            ) || names_one_of(&e, &["span", "count"]).is_ok();
            prop_assert!(typed, "{what}: {e:?}");
            Ok(None)
        }
        Err(e) => Err(TestCaseError::fail(format!("{what}: undocumented {e:?}"))),
    }
}

/// A gyro with arbitrary delay, angle noise and rate bias; the exact refusal otherwise.
fn gyro_with_errors(
    s: Schedule<f64>,
    delay: f64,
    noise: f64,
    rate: f64,
) -> Result<Option<Gyro<f64>>, TestCaseError> {
    let g = Gyro::ideal(s);
    let g = match (g.with_delay(delay), rule_error("delay", delay, Rule::NonNegative)) {
        (Ok(g), None) => g,
        (Err(e), Some(x)) => return same_error(&e, &x).map(|()| None),
        (r, x) => return Err(TestCaseError::fail(format!("with_delay: {r:?}, expected {x:?}"))),
    };
    let g = match (g.with_angle_noise(noise, 5), rule_error("sigma", noise, Rule::NonNegative)) {
        (Ok(g), None) => g,
        (Err(e), Some(x)) => return same_error(&e, &x).map(|()| None),
        (r, x) => return Err(TestCaseError::fail(format!("with_angle_noise: {r:?}, expected {x:?}"))),
    };
    match (g.with_bias(rate), rule_error("bias", rate, Rule::Finite)) {
        (Ok(g), None) => Ok(Some(g)),
        (Err(e), Some(x)) => same_error(&e, &x).map(|()| None),
        (r, x) => Err(TestCaseError::fail(format!("with_bias: {r:?}, expected {x:?}"))),
    }
}

/// Effect sizes for which every closed-form term is representable: the prediction must then be
/// finite (beyond, a variance σ² or a drift r·T may overflow, which is reported as such).
fn moderate(x: f64) -> bool {
    x.abs() < 1e100
}

#[allow(clippy::too_many_arguments)]
fn predict_case(
    a: f64,
    f: f64,
    gi: f64,
    si: f64,
    errors: [f64; 3],
    sensor_errors: [f64; 4],
    span: f64,
    bounded: bool,
    interpolate: bool,
) -> Result<(), TestCaseError> {
    let Ok(tone) = Sinusoid::new(a, f, 0.2) else { return Ok(()) };
    let (Some(gs), Some(ss)) = (schedule(0.0, gi), schedule(0.1 * gi, si)) else { return Ok(()) };
    let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
    let [delay, noise, rate] = errors;
    let Some(gyro) = gyro_with_errors(gs, delay, noise, rate)? else { return Ok(()) };
    let w = window(span, bounded);
    let bad_span = bounded && rule_error("span", span, Rule::Positive).is_some();
    // The drift r·t reaches t = start + span (the sensor starts at 0.1·gi).
    let reach = 0.1 * gi + span.abs();
    let finite_expected =
        !bad_span && moderate(noise) && moderate(rate) && moderate(rate * reach) && moderate(delay);
    let exact = Gyro::ideal(gs);
    // A gyro with errors through `predict` (exact sensor, or uniform phases).
    for sensor in [None, Some(&ss)] {
        let r = predict(&tone, &gyro, sensor, mode, w);
        if bad_span {
            prop_assert!(matches!(&r, Err(e) if names_one_of(e, &["span"]).is_ok()), "{r:?}");
        }
        if rate != 0.0 && !bounded {
            prop_assert!(matches!(r, Err(AnalyticError::UnboundedDrift { .. })), "{r:?}");
        }
        check_prediction(r, "predict", finite_expected)?;
    }
    // With no errors the gyro is its schedule (a `Schedule` is the ideal gyro).
    let (pe, ps) = (predict(&tone, &exact, Some(&ss), mode, w), predict(&tone, &gs, Some(&ss), mode, w));
    prop_assert_eq!(format!("{pe:?}"), format!("{ps:?}"));
    // A sensor with errors of its own: bias, noise, delay, and (simulated) a quantum.
    let [bias, sigma, sdelay, quantum] = sensor_errors;
    let sensor = DisplacementSensor::exact(ss);
    let sensor = match (sensor.with_bias(bias), sensor.with_noise(sigma, 3), sensor.with_delay(sdelay)) {
        (Ok(_), Ok(_), Ok(_)) => sensor
            .with_bias(bias)
            .and_then(|s| s.with_noise(sigma, 3))
            .and_then(|s| s.with_delay(sdelay))
            .expect("each accepted on its own"),
        (b, n, d) => {
            prop_assert!(b.is_err() == rule_error("bias", bias, Rule::Finite).is_some());
            prop_assert!(n.is_err() == rule_error("sigma", sigma, Rule::NonNegative).is_some());
            prop_assert!(d.is_err() == rule_error("delay", sdelay, Rule::NonNegative).is_some());
            return Ok(());
        }
    };
    let sensor_moderate = moderate(bias) && moderate(sigma) && moderate(sdelay);
    let finite = finite_expected && sensor_moderate;
    check_prediction(predict_sensors(&tone, &gyro, &sensor, mode, w), "predict_sensors", finite)?;
    // The same errors declared for a sensor without a schedule.
    match Declared::new(sdelay, bias, 0.0, sigma, None) {
        Ok(d) => {
            check_prediction(predict_unsampled(&tone, &gyro, d, mode, w), "predict_unsampled", finite)?;
            // A quantum has no closed form and no schedule to simulate with.
            if let Ok(dq) = Declared::new(sdelay, bias, 0.0, sigma, Some(1e-6)) {
                let r = predict_unsampled(&tone, &gyro, dq, mode, w);
                prop_assert!(
                    bad_span && matches!(&r, Err(e) if names_one_of(e, &["span"]).is_ok())
                        || matches!(r, Err(AnalyticError::NeedsSensorSimulation { .. })),
                    "{r:?}"
                );
            }
        }
        Err(e) => prop_assert!(false, "Declared::new refused what the sensor accepted: {e:?}"),
    }
    // A quantized sensor is simulated: only over a window of a bounded number of measurements.
    if let Ok(q) = sensor.with_quantum(quantum) {
        let unbounded = !bounded;
        if unbounded || bad_span || span / si <= SIMULATION_BUDGET && span / gi <= SIMULATION_BUDGET {
            let r = predict_sensors(&tone, &gyro, &q, mode, w);
            if unbounded {
                prop_assert!(
                    matches!(
                        r,
                        Err(AnalyticError::NeedsSensorSimulation { .. }
                            | AnalyticError::UnboundedDrift { .. })
                    ),
                    "{r:?}"
                );
            } else if let Some(p) = check_prediction(r, "quantized predict_sensors", finite)? {
                prop_assert!(matches!(p.method, Method::Simulation { .. }), "{p:?}");
            }
        }
    } else {
        prop_assert!(rule_error("quantum", quantum, Rule::Positive).is_some());
    }
    Ok(())
}

fn delayed_case<T: Real>(c: T, lag: T, interpolate: bool) -> Result<(), TestCaseError> {
    let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
    let expected = rule_error("cadence", c.as_f64(), Rule::Positive)
        .or_else(|| rule_error("lag", lag.as_f64(), Rule::Finite));
    match (delayed_incommensurate_std(c, lag, mode), expected) {
        (Ok(s), None) => {
            // |p| ≤ |θ| + |(1−u)θ₀ + uθ₁| ≤ 1 + 1 interpolating (u ∈ [0, 1]) and ≤ 1 + 3
            // extrapolating (u ∈ [1, 2]), in units of the amplitude: std ≤ max |p|.
            let bound = if interpolate { 2.0 } else { 4.0 };
            let s = s.as_f64();
            prop_assert!(s.is_finite() && (0.0..=bound).contains(&s), "std {s} at c = {c:?}, lag {lag:?}");
            // A whole number of periods of lag is no lag at all (the closed form depends on the
            // lag through cos/sin 2π·lag only): compare with the undelayed closed form.
            if lag == T::zero() {
                let s0 =
                    incommensurate_std(c, mode).map_err(|e| TestCaseError::fail(format!("{e:?}")))?.as_f64();
                prop_assert!((s - s0).abs() <= 1e-6 * (1.0 + s0), "{s} vs {s0}");
            }
        }
        (Err(e), Some(x)) => same_error(&e, &AnalyticError::Model(x))?,
        (r, x) => prop_assert!(false, "delayed_incommensurate_std = {r:?}, expected {x:?}"),
    }
    Ok(())
}

fn classify_case(
    f1: f64,
    f2: f64,
    a2: f64,
    gi: f64,
    delay: f64,
    span: f64,
    bounded: bool,
) -> Result<(), TestCaseError> {
    let (Ok(t1), Ok(t2)) = (Sinusoid::new(1e-5, f1, 0.0), Sinusoid::new(a2, f2, 0.3)) else { return Ok(()) };
    let Some(s) = schedule(0.0, gi) else { return Ok(()) };
    let Ok(g) = Gyro::ideal(s).with_delay(delay) else { return Ok(()) };
    let v = MultiTone::new(vec![t1, t2]).expect("two valid tones");
    let w = window(span, bounded);
    let cadences = [f1 * gi, f2 * gi];
    match classify_schedule(&v, &g, w) {
        Ok(r) => {
            prop_assert_eq!(r.interval(), gi);
            prop_assert!(cadences.iter().all(|c| *c < 2f64.powi(64)), "{r:?}");
            prop_assert!(r.detuning().is_finite(), "{r:?}");
        }
        Err(AnalyticError::ResonanceBeyondRange { cadence, .. }) => {
            prop_assert!(cadence >= 2f64.powi(64), "{cadence}");
        }
        Err(e) => names_one_of(&e, &["span", "cadence"])?,
    }
    // A bare schedule and the delayed gyro share their interval: the same classification.
    let (a, b) = (classify_schedule(&v, &s, w), classify_schedule(&v, &g, w));
    prop_assert_eq!(format!("{a:?}"), format!("{b:?}"));
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// `delayed_incommensurate_std`: the exact documented error, or a std within its bounds.
    #[test]
    fn delayed_std(c in any_f64(), lag in any_f64(), cf in any_f32(), lagf in any_f32(), interpolate in any::<bool>()) {
        delayed_case(c, lag, interpolate)?;
        delayed_case(cf, lagf, interpolate)?;
        delayed_case(c, 0.0, interpolate)?;
    }

    /// `classify_schedule` with a two-tone vibration and a delayed `Gyro`.
    #[test]
    fn classify_multi_tone_gyro(
        f1 in positive_f64(), f2 in positive_f64(), a2 in any_f64(), gi in any_f64(),
        delay in any_f64(), span in any_f64(), bounded in any::<bool>(),
    ) {
        classify_case(f1, f2, a2, gi, delay, span, bounded)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..robust_support::config() })]

    /// `predict` with a `Gyro` carrying delay, noise and rate bias; `predict_sensors`,
    /// `predict_unsampled` (128 cases: the enumeration and the simulations run per case).
    #[test]
    fn predictions_with_declared_errors(
        a in prop_oneof![Just(0.0), 1e-9..10.0_f64],
        f in positive_f64(), gi in positive_f64(), si in positive_f64(),
        errors in proptest::array::uniform3(prop_oneof![3 => Just(0.0), 2 => 0.0..1e-3_f64, 2 => any_f64()]),
        sensor_errors in proptest::array::uniform4(prop_oneof![3 => Just(0.0), 2 => 0.0..1e-3_f64, 2 => any_f64()]),
        span in prop_oneof![1.0..1e4_f64, any_f64()],
        bounded in any::<bool>(), interpolate in any::<bool>(),
    ) {
        predict_case(a, f, gi, si, errors, sensor_errors, span, bounded, interpolate)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions of the analytic fixes found by the properties above.

/// Regression: `delayed_incommensurate_std` was +∞ (and `predict` of a delayed gyro NaN) below a
/// cadence of about 1e-155, where the closed form's `1/Δ²` overflowed. At a vanishing cadence the
/// gyro samples the vibration perfectly and only the lag is seen: `p = sin(φ + α) − sin φ`,
/// variance `1 − cos α` (the function's own documented limit), so a quarter period of lag gives
/// std 1 in both modes. The neglected terms are O(c) = 1e-160: 1e-12 is rounding only.
#[test]
fn regression_delayed_std_at_tiny_cadence() {
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for c in [1e-160_f64, 1e-200, 5e-324] {
            let s = delayed_incommensurate_std(c, 0.25, mode).expect("valid cadence and lag");
            assert!((s - 1.0).abs() < 1e-12, "{mode:?} c = {c}: {s}");
            // Half a period: sin(φ + π) − sin φ = −2 sin φ, std 2/√2 = √2.
            let s = delayed_incommensurate_std(c, 0.5, mode).expect("valid cadence and lag");
            assert!((s - 2f64.sqrt()).abs() < 1e-12, "{mode:?} c = {c}: {s}");
        }
    }
}

/// Regression: a delay whose phase `2πf·D` is beyond the float range (D = MAX s at 389 Hz) gave a
/// NaN phase lag and a NaN prediction. The exact product of two floats that overflows is a whole
/// number of cycles (a multiple of 2^(1024 − 106)), so the lag is no phase shift at all: the
/// prediction equals the undelayed one exactly.
#[test]
fn regression_delay_beyond_the_float_range() {
    let tone = Sinusoid::new(1e-5, 389.0, 0.2).expect("valid tone");
    let gs = Schedule::new(0.0, 0.0137).expect("valid");
    let ss = Schedule::new(0.001, 0.0071).expect("valid");
    let sensor = DisplacementSensor::exact(ss);
    for mode in [Propagation::Interpolate, Propagation::Extrapolate] {
        for w in [Window::Unbounded, Window::Duration(10.0)] {
            let late = DisplacementSensor::exact(ss).with_delay(f64::MAX).expect("finite delay");
            let delayed = predict_sensors(&tone, &gs, &late, mode, w).expect("a prediction");
            let plain = predict_sensors(&tone, &gs, &sensor, mode, w).expect("a prediction");
            assert!(delayed.std.is_finite(), "{delayed:?}");
            assert_eq!((delayed.mean, delayed.std), (plain.mean, plain.std));
            let g = Gyro::ideal(gs).with_delay(f64::MAX).expect("finite delay");
            let p = predict(&tone, &g, Some(&ss), mode, w).expect("a prediction");
            assert_eq!((p.mean, p.std), (plain.mean, plain.std));
        }
    }
}

/// Regression: a drift over a window holding more measurements than `i64` indexes (a sensor
/// interval of 5e-324 s over 1 s) put the mean measurement time at the saturated index (≈ 5e-305 s
/// instead of 0.5 s). For so many measurements the times are uniform over the window: the
/// pseudonoise `−r·t` of a gyro rate bias `r` has mean `−r/2` and std `r/√12` (the moments of a
/// uniform distribution on [0, 1]; a motionless vibration adds nothing). Tolerance: a few roundings.
#[test]
fn regression_drift_over_more_measurements_than_indices() {
    let still = Sinusoid::new(0.0, 0.3, 0.0).expect("valid tone");
    let r = 1e-3_f64;
    let g = Gyro::ideal(Schedule::new(0.0, 0.1).expect("valid")).with_bias(r).expect("finite bias");
    let ss = Schedule::new(0.0, 5e-324).expect("valid");
    let p = predict(&still, &g, Some(&ss), Propagation::Interpolate, Window::Duration(1.0))
        .expect("a prediction");
    assert!((p.mean + r / 2.0).abs() < 1e-15, "{p:?}");
    assert!((p.std - r / 12f64.sqrt()).abs() < 1e-15, "{p:?}");
}

/// Regression: the declared errors were added as a sum of squares, so a gyro angle noise of 1e200
/// rad (σ² = 1e400) gave an infinite std. Now `hypot`: for uniformly distributed positions the
/// gyro noise weight is 8/3 extrapolating (`predict_sensors` docs), so the std of a motionless
/// vibration is σ·√(8/3). The same weight applies when the gyro schedule cannot place the
/// measurements (a 1e-300 s gyro under 1 ms measurements needs indices beyond i64), where the
/// enumerated positions used to be huge and the std infinite. Tolerance: a few roundings.
#[test]
fn regression_noise_beyond_the_square_root_of_the_range() {
    let still = Sinusoid::new(0.0, 0.3, 0.0).expect("valid tone");
    let mode = Propagation::Extrapolate;
    let g = Gyro::ideal(Schedule::new(0.0, 0.1).expect("valid")).with_angle_noise(1e200, 1).expect("σ ≥ 0");
    let p = predict(&still, &g, None, mode, Window::Unbounded).expect("a prediction");
    assert!((p.std / (1e200 * (8.0f64 / 3.0).sqrt()) - 1.0).abs() < 1e-14, "{p:?}");
    let g = Gyro::ideal(Schedule::new(0.0, 1e-300).expect("valid")).with_angle_noise(1e-3, 1).expect("σ ≥ 0");
    let ss = Schedule::new(0.0, 1e-3).expect("valid");
    let p = predict(&still, &g, Some(&ss), mode, Window::Duration(1.0)).expect("a prediction");
    assert!((p.std / (1e-3 * (8.0f64 / 3.0).sqrt()) - 1.0).abs() < 1e-14, "{p:?}");
}

// ---------------------------------------------------------------------------------------------
// three_axis prediction

use pseudonoise::three_axis::{
    TrackerGeometry, TrackerPredictionError, focal_plane_gain, predict_star_tracker, predict_tracker,
};

fn vec3(s: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = Vector3<f64>> {
    (s.clone(), s.clone(), s).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// The error is one `TrackerGeometry::new`/`of_tracker`/`project` or `focal_plane_gain`
/// documents, naming one of `names`.
fn geometry_error(e: &ThreeAxisError, names: &[&str]) -> Result<(), TestCaseError> {
    match e {
        ThreeAxisError::Model(m) => names_one_of(m, names),
        ThreeAxisError::ZeroVector { parameter, .. }
        | ThreeAxisError::NonUnitVector { parameter, .. }
        | ThreeAxisError::NonUnitQuaternion { parameter, .. } => {
            prop_assert!(names.contains(parameter), "{e:?} names none of {names:?}");
            Ok(())
        }
        ThreeAxisError::NoStars => Ok(()),
        ThreeAxisError::StarOutsideFieldOfView { half_angle, .. } => {
            prop_assert_eq!(*half_angle, std::f64::consts::FRAC_PI_2);
            Ok(())
        }
        _ => Err(TestCaseError::fail(format!("undocumented {e:?}"))),
    }
}

fn gain_case(star: Vector3<f64>, axis: Vector3<f64>) -> Result<(), TestCaseError> {
    match focal_plane_gain(&star, &Unit::new_unchecked(axis)) {
        Ok(g) => {
            prop_assert!(star.z > 0.0 && (axis.norm() - 1.0).abs() < 1e-6, "{star:?} {axis:?}");
            // The first-order motion of a direction in front of the tracker: finite, and for a
            // unit rotation at most 1/cos² of the angle off the boresight per axis (the
            // derivative of atan(x/z)); within 60° of the boresight that is 4, plus rounding.
            // Nearly 90° off the boresight the exact gain (∝ 1/z) may exceed the float range.
            let off = (star / star.amax()).xy().norm().atan2(star.z / star.amax());
            prop_assert!(g.iter().all(|x| !x.is_nan()), "{star:?}: {g:?}");
            prop_assert!(off > 1.55 || g.iter().all(|x| x.is_finite()), "{star:?}: {g:?}");
            if off < std::f64::consts::FRAC_PI_3 {
                prop_assert!(g.amax() <= 4.0 * (1.0 + 1e-9), "{star:?}: {g:?}");
            }
            // Scale-invariant: the gain of a direction, not of a vector (compare the same star
            // scaled by a power of two, exact).
            // Scaled by 2 (or ½ for a star beyond 1, so it cannot overflow): the gain of the same
            // direction, to rounding (a subnormal component may lose bits when halved: absolute
            // tolerance).
            let k = if star.amax() > 1.0 { 0.5 } else { 2.0 };
            let g2 = focal_plane_gain(&(star * k), &Unit::new_unchecked(axis));
            if g.iter().all(|x| x.is_finite()) {
                prop_assert!(
                    matches!(g2, Ok(h) if (h - g).amax() <= 1e-12 * (1.0 + g.amax())),
                    "{g:?} vs {g2:?} for {star:?}"
                );
            }
        }
        Err(e) => geometry_error(&e, &["axis", "star"])?,
    }
    Ok(())
}

fn geometry_case(
    q: [f64; 4],
    b: [f64; 4],
    star: Vector3<f64>,
    noise: f64,
    mean: f64,
    std: f64,
    axis: Vector3<f64>,
) -> Result<(), TestCaseError> {
    let alignment = raw_quaternion(q[0], q[1], q[2], q[3]);
    let base = raw_quaternion(b[0], b[1], b[2], b[3]);
    let catalog = [Unit::new_unchecked(star), Unit::new_unchecked(alignment.inverse() * Vector3::z())];
    let p = Prediction {
        mean,
        std,
        rate_resonance: None,
        sensor_resonance: None,
        method: Method::Incommensurate,
    };
    let g = match TrackerGeometry::new(&alignment, &base, &catalog, noise) {
        Ok(g) => g,
        Err(e) => return geometry_error(&e, &["alignment", "base", "catalog", "noise_arcsec"]),
    };
    prop_assert!(is_unit(&alignment) && is_unit(&base) && noise.is_finite() && noise >= 0.0);
    prop_assert_eq!(g.catalog().len(), 2);
    match g.project(&Unit::new_unchecked(axis), &p) {
        Ok(t) => {
            prop_assert!(mean.is_finite() && std.is_finite() && std >= 0.0);
            // Means and gains finite; the std at least the tracker noise (it adds in
            // quadrature) and finite when the inputs' arcsec values are (|x|·206265 < MAX).
            // (An arcsec value is the radian one times 206 265, times gains of at most a few.)
            let moderate = |x: f64| x.abs() < 1e300;
            prop_assert!(t.mean_gain.iter().chain(t.rms_gain.iter()).all(|x| x.is_finite()), "{t:?}");
            if moderate(mean) && moderate(std) && moderate(noise) {
                prop_assert!(t.std_arcsec.iter().chain(t.mean_arcsec.iter()).all(|x| x.is_finite()), "{t:?}");
                // (The noise is stored in radians: a subnormal value there loses bits.)
                prop_assert!(
                    t.std_arcsec.iter().all(|&s| s >= noise * (1.0 - 1e-12) - 1e-300),
                    "{t:?} below noise {noise}"
                );
            }
        }
        Err(e) => geometry_error(&e, &["axis", "pseudonoise.mean", "pseudonoise.std"])?,
    }
    Ok(())
}

fn tracker_prediction_case(
    a: f64,
    f: f64,
    gi: f64,
    ti: f64,
    span: f64,
    bounded: bool,
    noise: f64,
) -> Result<(), TestCaseError> {
    let (Ok(v), Some(gs), Some(ts)) = (Sinusoid::new(a, f, 0.1), schedule(0.0, gi), schedule(0.05, ti))
    else {
        return Ok(());
    };
    let base = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let Ok(m) = SingleAxisOscillation::new(base, Vector3::x(), v) else { return Ok(()) };
    let [t0, t1] = paper_trackers(&base, &Vector3::x(), ts, 0.07, 0.05).expect("the paper's trackers");
    let t1 = match t1.with_noise_arcsec(noise, 3) {
        Ok(t) => t,
        Err(e) => return geometry_error(&e, &["sigma_arcsec"]),
    };
    let w = window(span, bounded);
    let check = |r: Result<pseudonoise::three_axis::TrackerPrediction<f64>, TrackerPredictionError>| -> Result<(), TestCaseError> {
        match r {
            Ok(t) => {
                // The projection of a finite 1-D prediction of amplitude ≤ 10 rad through gains
                // of at most a few: finite, std at least the tracker noise.
                prop_assert!(t.std_arcsec.iter().chain(t.mean_arcsec.iter()).all(|x| x.is_finite()), "{t:?}");
                prop_assert!(t.std_arcsec.iter().all(|&s| s >= 0.0));
            }
            Err(TrackerPredictionError::Analytic(e)) => {
                check_prediction(Err(e), "predict_tracker", true)?;
            }
            Err(TrackerPredictionError::Geometry(e)) => geometry_error(&e, &["base"])?,
            Err(e) => prop_assert!(false, "undocumented {e:?}"),
        }
        Ok(())
    };
    let g0 = TrackerGeometry::of_tracker(&t0, &base).expect("the base the tracker was built for");
    check(predict_tracker(&v, &Vector3::x_axis(), &gs, Some(&ts), Propagation::Interpolate, w, &g0))?;
    check(predict_tracker(&v, &Vector3::y_axis(), &gs, None, Propagation::Extrapolate, w, &g0))?;
    check(predict_star_tracker(&m, &gs, Propagation::Interpolate, w, &t1))?;
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// `focal_plane_gain` of any star and axis.
    #[test]
    fn focal_plane_gain_any(
        star in vec3(any_f64()), axis in vec3(any_f64()),
        near in vec3(-1.0..1.0_f64), scale in any_f64(), theta in -4.0..4.0_f64,
    ) {
        gain_case(star, axis)?;
        gain_case(Vector3::new(near.x, near.y, 1.0) * scale, Vector3::new(theta.cos(), theta.sin(), 0.0))?;
        gain_case(near, Vector3::z())?;
    }

    /// `TrackerGeometry::new` and `project` with arbitrary quaternions, stars, noise, statistics.
    #[test]
    fn tracker_geometry(
        q in proptest::array::uniform4(prop_oneof![Just(0.0), Just(1.0), any_f64()]),
        b in proptest::array::uniform4(prop_oneof![Just(0.0), Just(1.0), any_f64()]),
        e in proptest::array::uniform3(-3.0..3.0_f64),
        star in vec3(any_f64()), noise in any_f64(), mean in any_f64(), std in any_f64(),
        axis in vec3(any_f64()), theta in -4.0..4.0_f64,
    ) {
        geometry_case(q, b, star, noise, mean, std, axis)?;
        // Valid quaternions and a unit axis: the other checks are reached.
        let r = UnitQuaternion::from_euler_angles(e[0], e[1], e[2]);
        let qs = [r.w, r.i, r.j, r.k];
        let unit_axis = Vector3::new(theta.cos(), 0.0, theta.sin());
        geometry_case(qs, [1.0, 0.0, 0.0, 0.0], Unit::new_normalize(r.inverse() * Vector3::new(0.01, 0.02, 1.0)).into_inner(), noise.abs(), mean, std, unit_axis)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..robust_support::config() })]

    /// `predict_tracker` and `predict_star_tracker` (with `TrackerGeometry::of_tracker`).
    #[test]
    fn tracker_predictions(
        a in prop_oneof![Just(0.0), 1e-9..10.0_f64], f in positive_f64(), gi in positive_f64(),
        ti in positive_f64(), span in prop_oneof![1.0..1e4_f64, any_f64()], bounded in any::<bool>(),
        noise in any_f64(),
    ) {
        tracker_prediction_case(a, f, gi, ti, span, bounded, noise)?;
    }
}

/// Regression: `focal_plane_gain` of a star given by a subnormal (or huge) vector was NaN: the
/// squares `x² + z²` underflowed to 0 (overflowed to ∞). The gain is that of the direction. The
/// star `(3, 0, 4)·2^±1000` (exact in binary) lies ρ = atan(3/4) off the boresight along +x:
/// under a roll about the boresight it moves on its y angle by −tan ρ = −0.75 per unit rotation
/// and not on x (the function's documented example); about tracker y, which turns the x–z plane
/// rigidly, its x angle moves by exactly the rotation, with the boresight star's sign (−a_y = −1),
/// and its y angle not at all. Tolerance: rounding.
#[test]
fn regression_focal_plane_gain_of_tiny_and_huge_stars() {
    for scale in [2f64.powi(-1040), 2f64.powi(1000), 1.0] {
        let star = Vector3::new(3.0, 0.0, 4.0) * scale;
        let g = focal_plane_gain(&star, &Vector3::z_axis()).expect("a star in front");
        assert!(g.x.abs() < 1e-16 && (g.y + 0.75).abs() < 1e-15, "scale {scale:e}: {g:?}");
        let g = focal_plane_gain(&star, &Vector3::y_axis()).expect("a star in front");
        assert!((g.x + 1.0).abs() < 1e-15 && g.y.abs() < 1e-16, "scale {scale:e}: {g:?}");
    }
    // A star 90° off the boresight to float precision is not in front.
    let edge = Vector3::new(0.0, f64::MAX, f64::MIN_POSITIVE);
    assert!(matches!(
        focal_plane_gain(&edge, &Vector3::x_axis()),
        Err(ThreeAxisError::StarOutsideFieldOfView { star: 0, .. })
    ));
}

/// Regression: `TrackerGeometry::project` summed the squares of arcsec values, so a tracker noise
/// of 1e200″ gave an infinite std. For the boresight star alone and a pseudonoise of zero the
/// predicted std is the tracker noise itself (added in quadrature); 1e-14 covers its round trip
/// through radians.
#[test]
fn regression_projected_std_above_the_square_root_of_the_range() {
    let q = UnitQuaternion::identity();
    let stars = [Vector3::z_axis()];
    let g = TrackerGeometry::new(&q, &q, &stars, 1e200).expect("valid geometry");
    let p = Prediction {
        mean: 0.0,
        std: 0.0,
        rate_resonance: None,
        sensor_resonance: None,
        method: Method::Incommensurate,
    };
    let t = g.project(&Vector3::x_axis(), &p).expect("valid projection");
    for s in t.std_arcsec.iter() {
        assert!((*s / 1e200_f64 - 1.0).abs() < 1e-14, "{t:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// estimation

use pseudonoise::estimation::{Bls, EstimationError, MeasurementNoise, Mekf, SimulatedData, Update};

/// An error `SimulatedData::{new, from_gyro3}` documents: no tracker, or the span errors of
/// `star_residuals` (a span the trackers' schedules cannot resolve).
fn simulated_error(e: &EstimationError) -> Result<(), TestCaseError> {
    let ok = matches!(
        e,
        EstimationError::TooFewObservations { .. }
            | EstimationError::Model(
                Error::EmptySpan
                    | Error::InvertedSpan { .. }
                    | Error::OutsideSchedule { .. }
                    | Error::OutOfRange { parameter: "count", .. }
                    | Error::NonFinite { parameter: "start" | "end", .. }
            )
    );
    prop_assert!(ok, "SimulatedData refused with an undocumented {e:?}");
    Ok(())
}

/// An error `SimulatedData::problem` documents (those of `Problem::new`).
fn problem_error(e: &EstimationError) -> Result<(), TestCaseError> {
    let ok = matches!(
        e,
        EstimationError::TooFewGyroSamples { .. }
            | EstimationError::UnsortedGyro { .. }
            | EstimationError::NonFiniteData { .. }
            | EstimationError::UnknownTracker { .. }
            | EstimationError::BehindTracker { .. }
            | EstimationError::TooFewObservations { .. }
            | EstimationError::Model(Error::InsufficientGyroData { .. })
    );
    prop_assert!(ok, "problem() refused with an undocumented {e:?}");
    Ok(())
}

/// The data set's invariants: observations labelled by the tracker's position, at most the 5
/// catalog stars per exposure of each tracker, unit directions; gyro samples in time order with
/// unit rotations.
///
/// A biased gyro's rotation `exp(−b·(t − t_ref))` is a unit quaternion only while nalgebra's
/// `|φ|²` is representable (as in `robust_three_axis`): `|b|·|t − t_ref| < √MAX/100`.
fn check_data(
    d: &SimulatedData<f64>,
    trackers: usize,
    exposures: u64,
    bias: f64,
    reference: f64,
    relative: bool,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(d.alignments().len(), trackers);
    prop_assert!(d.observations().len() as u64 <= 5 * trackers as u64 * exposures.max(1));
    for o in d.observations() {
        prop_assert!(o.tracker < trackers);
        prop_assert!(o.time.value().is_finite());
        prop_assert!(
            (o.measured.norm() - 1.0).abs() < 1e-12 && (o.reference.norm() - 1.0).abs() < 1e-12,
            "{o:?}"
        );
    }
    for w in d.gyro().windows(2) {
        prop_assert!(w[0].time.le(w[1].time) && w[0].index < w[1].index);
    }
    let root = f64::MAX.sqrt() / 100.0;
    let representable = |t: f64| t.is_finite() && bias.abs() * (t - reference).abs() < root;
    // `SimulatedData::new` stores rotations relative to the first sample: that one must be
    // representable too.
    let first_ok = !relative || d.gyro().first().is_none_or(|g| representable(g.time.value()));
    for g in d.gyro() {
        if first_ok && representable(g.time.value()) {
            prop_assert!(is_unit(&g.rotation), "{g:?}");
        }
    }
    prop_assert!(!d.gyro_epoch().value().is_nan());
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn estimation_case(
    t_start: f64,
    ti: f64,
    g_start: f64,
    gi: f64,
    reference: f64,
    bias: f64,
    span: Span<f64>,
    interpolate: bool,
) -> Result<(), TestCaseError> {
    let (Some(ts), Some(gs)) = (schedule(t_start, ti), schedule(g_start, gi)) else { return Ok(()) };
    let base = UnitQuaternion::identity();
    let m = oscillation(5e-5);
    let trackers = paper_trackers(&base, &Vector3::x(), ts, 0.07, 0.05).expect("the paper's trackers");
    let g = match Gyro3::ideal(gs).with_reference(reference) {
        Ok(g) => g,
        Err(e) => {
            return same_error(
                &e,
                &ThreeAxisError::Model(rule_error("reference", reference, Rule::Finite).expect("refused")),
            );
        }
    };
    let g = match g.with_bias(Vector3::new(0.0, 0.0, bias)) {
        Ok(g) => g,
        Err(e) => {
            return same_error(
                &e,
                &ThreeAxisError::Model(rule_error("bias", bias, Rule::Finite).expect("refused")),
            );
        }
    };
    // The exposures the span can hold: a time span of length `l` holds at most ⌊l/ti⌋ + 1 tags of
    // the tracker grid (one more allowed for a tag within rounding of either end). (A fixed 40 was
    // wrong for long spans of short intervals: a fresh random draw found 0..22.75 s at 0.5 s, 46
    // exposures.)
    let exposures = match span {
        Span::Indices { count, .. } => count,
        Span::Times { start, end } => {
            let l = (end - start) / ti;
            if l.is_finite() && l >= 0.0 { (l.floor() as u64).saturating_add(2) } else { 0 }
        }
    };
    let mode = if interpolate { Propagation::Interpolate } else { Propagation::Extrapolate };
    // The data set is owned: it holds every exposure's stars and every gyro sample over the span,
    // so a span of 10⁹ gyro samples allocates that many (by design; not a refusal). Keep the
    // allocating cases small: at most 200 exposures and 10⁵ gyro samples (estimated from the
    // span), besides the spans refused before anything is sampled.
    let (lo, hi, n_exp) = match span {
        Span::Indices { first, count } => {
            (t_start + first as f64 * ti, t_start + (first as f64 + count as f64) * ti, count as f64)
        }
        Span::Times { start, end } => (start, end, (end - start) / ti),
    };
    let refused_early = match span {
        Span::Indices { count, .. } => count == 0,
        Span::Times { start, end } => !(start.is_finite() && end.is_finite() && end > start),
    };
    let small = n_exp <= 200.0 && (hi - lo).abs() / gi <= 1e5;
    if !(small || refused_early) {
        return Ok(());
    }
    // No tracker at all.
    let none: [StarTracker<f64, [Unit<Vector3<f64>>; 5]>; 0] = [];
    let (a, b) = (SimulatedData::from_gyro3(&m, &g, &none, span), SimulatedData::new(&m, &g, &none, span));
    prop_assert!(matches!(a, Err(EstimationError::TooFewObservations { .. })), "{a:?}");
    prop_assert!(matches!(b, Err(EstimationError::TooFewObservations { .. })), "{b:?}");
    // The user's catalog tracker beside the crate's, and a user gyro through `new`.
    let user = CatalogTracker::new(Biased { schedule: ts, bias: 1e-6, delay: 0.0 }, trackers[0]);
    let late = LateGyro { schedule: gs, delay: 0.0 };
    let sets = [
        SimulatedData::from_gyro3(&m, &g, &trackers, span),
        SimulatedData::new(&m, &g, &trackers, span),
        SimulatedData::new(&m, &late, &[user], span),
    ];
    for (i, set) in sets.iter().enumerate() {
        let d = match set {
            Ok(d) => d,
            Err(e) => {
                simulated_error(e)?;
                continue;
            }
        };
        // The user gyro of the third set has no bias.
        let b = if i == 2 { 0.0 } else { bias };
        check_data(d, if i == 2 { 1 } else { 2 }, exposures, b, reference, i != 0)?;
        if i == 0 {
            prop_assert_eq!(d.gyro_epoch().value(), reference);
        }
        let problem = match d.problem(mode) {
            Ok(p) => p,
            Err(e) => {
                problem_error(&e)?;
                continue;
            }
        };
        prop_assert_eq!(problem.observation_count(), d.observations().len());
        let start = m.attitude_at(problem.first_time());
        let noise = MeasurementNoise::new(1.0).expect("valid");
        // The estimators may refuse the geometry (too few epochs, ill-conditioned, ...): any
        // typed error; what they return must convert into estimates covering the problem.
        if let Ok(sol) = Bls::new(noise).solve(&problem, start, Vector3::zeros()) {
            match sol.estimate(&problem) {
                Ok(mut est) => {
                    for o in d.observations().iter().take(20) {
                        let q = est.attitude(o.time);
                        prop_assert!(is_unit(&q), "{q:?}");
                    }
                }
                Err(e) => prop_assert!(
                    matches!(e, EstimationError::Model(Error::InsufficientGyroData { .. })),
                    "{e:?}"
                ),
            }
        }
        if let Ok(out) = Mekf::new(noise, Default::default()).run(&problem, start, Vector3::zeros()) {
            // The same state (by address: a covariance may hold NaN, which `==` rejects).
            prop_assert!(std::ptr::eq(out.last(), out.states.last().unwrap_or(&out.initial)));
            // The estimate carries the filter's states by the gyro: unit wherever they are (a
            // gyro epoch ~1e300 s from the data can make the filter itself go NaN: reported to
            // the estimation owner, not asserted here).
            let sane = std::iter::once(&out.initial).chain(&out.states).all(|s| is_unit(&s.attitude));
            for update in [Update::Before, Update::After] {
                match out.estimate(&problem, update) {
                    Ok(mut est) => {
                        for o in d.observations().iter().take(20) {
                            let q = est.attitude(o.time);
                            prop_assert!(!sane || is_unit(&q), "{update:?}: {q:?}");
                        }
                    }
                    Err(e) => prop_assert!(false, "the filter's own problem: {e:?}"),
                }
            }
            // An output without updates (its fields are public) reports its initial state.
            let mut empty = out.clone();
            empty.states.clear();
            prop_assert!(std::ptr::eq(empty.last(), &empty.initial));
            prop_assert!(empty.estimate(&problem, Update::After).is_ok());
        }
    }
    Ok(())
}

fn span_strategy() -> impl Strategy<Value = Span<f64>> {
    prop_oneof![
        3 => (prop_oneof![Just(0i64), -5i64..5, any::<i64>()], prop_oneof![2 => 0u64..30, 1 => any::<u64>()])
            .prop_map(|(first, count)| Span::Indices { first, count }),
        1 => (any_f64(), any_f64()).prop_map(|(start, end)| Span::Times { start, end }),
        1 => (0.0..10.0_f64, 0.0..30.0_f64).prop_map(|(start, l)| Span::Times { start, end: start + l }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..robust_support::config() })]

    /// `SimulatedData::{new, from_gyro3, problem}`, `BlsSolution::estimate`,
    /// `MekfOutput::{estimate, last}` (32 cases: each solves up to three problems twice).
    #[test]
    fn estimation_data_and_estimates(
        t_start in prop_oneof![Just(0.0), any_f64()], ti in prop_oneof![3 => 0.5..3.0_f64, 1 => any_f64()],
        g_start in prop_oneof![Just(0.0), -2.0..0.0_f64, any_f64()], gi in prop_oneof![3 => 0.05..0.5_f64, 1 => any_f64()],
        reference in prop_oneof![Just(0.0), any_f64()], bias in prop_oneof![Just(0.0), -1e-5..1e-5_f64, any_f64()],
        span in span_strategy(), interpolate in any::<bool>(),
    ) {
        estimation_case(t_start, ti, g_start, gi, reference, bias, span, interpolate)?;
    }
}

// ---------------------------------------------------------------------------------------------
// io

use pseudonoise::io::{Epoch, FormatError};

fn epoch_case(text: &str) -> Result<(), TestCaseError> {
    match text.parse::<Epoch>() {
        Ok(e) => {
            // What parses prints in the CCSDS form, which parses back (to the nanosecond).
            let shown = e.to_string();
            prop_assert!(shown.parse::<Epoch>().is_ok(), "{text:?} → {shown:?}");
        }
        Err(FormatError::NotAnEpoch { text: t }) => prop_assert_eq!(t, text),
        // A second of 60 away from a leap second (issue 16): refused with its own variant.
        Err(FormatError::NotALeapSecond { at: None, text: t, .. }) => {
            prop_assert_eq!(&t, text);
            prop_assert!(t.contains(":60"), "{t:?}");
        }
        Err(e) => prop_assert!(false, "{text:?}: undocumented {e:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(robust_support::config())]

    /// `Epoch` as `FromStr`: arbitrary strings, near-epochs with arbitrary fields (non-ASCII,
    /// huge numbers, signs, empty parts).
    #[test]
    fn epoch_from_str(
        any_text in any::<String>(),
        y in prop_oneof![0u64..10_000, any::<u64>()], mo in prop_oneof![0u64..14, any::<u64>()],
        d in prop_oneof![0u64..33, any::<u64>()], h in prop_oneof![0u64..25, any::<u64>()],
        mi in prop_oneof![0u64..61, any::<u64>()], s in prop_oneof![0.0..61.0_f64, any_f64()],
        junk in prop_oneof![Just(String::new()), "[\\PC]{0,3}", "[0-9.:T\\-Zé٣]{0,4}"],
        z in any::<bool>(),
    ) {
        epoch_case(&any_text)?;
        let zone = if z { "Z" } else { "" };
        epoch_case(&format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}{zone}"))?;
        epoch_case(&format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s}{junk}{zone}"))?;
        epoch_case(&format!("{junk}{y}-{mo}-{d}T{h}:{mi}:{s:e}"))?;
        // Valid fields always parse.
        let text = format!("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}", 1 + y % 9999, 1 + mo % 12, 1 + d % 28, h % 24, mi % 60, (s.abs() % 60.0).floor() as u64);
        prop_assert!(text.parse::<Epoch>().is_ok(), "{text:?}");
    }
}

/// Found by a fresh random draw of `estimation_data_and_estimates` (2026-12-16): a time span of
/// 22.75 s at 0.5 s between exposures holds 46 exposures, more than the fixed 40 the check assumed.
#[test]
fn estimation_case_long_time_span() {
    let span = Span::Times { start: 0.0, end: 22.752_891_930_589_38 };
    estimation_case(0.0, 0.5, 0.0, 0.05, 0.0, 0.0, span, false).expect("the data set's invariants hold");
}
