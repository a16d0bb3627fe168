//! The streaming MEKF (`pseudonoise::estimation::StreamingMekf`) behind an opaque handle.
//!
//! The handle owns the filter and the tracker frames given at creation (alignment and assumed
//! noise per focal-plane axis), so an update takes only the exposure's observations. Nothing is
//! allocated per step once the handle's observation buffer has grown to the largest exposure
//! (64 observations are reserved at creation); the residuals are written into the caller's
//! arrays.

use pseudonoise::estimation::{
    EstimationError, MeasurementNoise, Mekf, MekfState, ProcessNoise, StreamingMekf, TrackerFrame, Update,
};
use pseudonoise::nalgebra::{Matrix6, Quaternion, Unit, UnitQuaternion, Vector3};
use pseudonoise::three_axis::{GyroSample3, StarObservation};
use pseudonoise::{Propagation, Time};

use crate::error::{Failure, PN_ERR_BUFFER, finite, guard, non_finite, non_null, read, write};
use crate::residual::mode;

/// A unit quaternion `w + x·i + y·j + z·k` (scalar first; the crate's passive GCI → body
/// convention, `docs/conventions.md`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnQuaternion {
    /// Scalar part.
    pub w: f64,
    /// i component.
    pub x: f64,
    /// j component.
    pub y: f64,
    /// k component.
    pub z: f64,
}

/// The MEKF's tuning (`pseudonoise::estimation::Mekf` without its statistics window).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnMekfTuning {
    /// Gyro angle random walk, rad/√s (> 0).
    pub angle_random_walk: f64,
    /// Gyro rate random walk, rad/s^{3/2} (> 0).
    pub rate_random_walk: f64,
    /// Initial attitude 1σ per axis, rad (> 0).
    pub initial_attitude_sigma_rad: f64,
    /// Initial bias 1σ per axis, rad/s (> 0).
    pub initial_bias_sigma: f64,
    /// Update passes per exposure (1: the standard EKF; 0 counts as 1).
    pub update_iterations: u32,
}

/// One tracker as the filter sees it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnTrackerFrame {
    /// Alignment, body → tracker (`v_tracker = S · v_body`).
    pub alignment: PnQuaternion,
    /// Assumed measurement noise on the focal-plane angles x and y, arcsec (> 0).
    pub sigma_arcsec: [f64; 2],
}

/// Where a filter starts (at creation and at reset): the estimates that hold at the next
/// update's time.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnMekfStart {
    /// Attitude estimate, GCI → body.
    pub attitude: PnQuaternion,
    /// Gyro bias estimate, rad/s.
    pub bias: [f64; 3],
    /// 0: the tuning's initial covariance; 1: `covariance` below.
    pub use_covariance: i32,
    /// Covariance of (δθ, δb), row-major 6×6 (rad², rad²/s, rad²/s²): finite, symmetric,
    /// positive definite.
    pub covariance: [f64; 36],
}

/// A gyro sample: the accumulated rotation body(t_ref) → body(t_k) of an integrating gyro.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnGyroSample {
    /// Sample index k.
    pub index: i64,
    /// Time tag, s.
    pub time_s: f64,
    /// Accumulated rotation (unit quaternion).
    pub rotation: PnQuaternion,
}

/// One star observation.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnStarObservation {
    /// Exposure time tag, s (the same for every observation of one update).
    pub time_s: f64,
    /// Tracker index into the frames given at creation.
    pub tracker: u32,
    /// Star index (the caller's catalogue numbering; reported back, not used).
    pub star: u32,
    /// Measured direction in the tracker frame (unit vector, z > 0).
    pub measured: [f64; 3],
    /// Reference direction in GCI (unit vector).
    pub reference: [f64; 3],
}

/// One residual: measured minus predicted focal-plane angles `atan2(x, z)`, `atan2(y, z)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnStarResidual {
    /// Residual of the focal-plane angles x and y, arcsec.
    pub residual_arcsec: [f64; 2],
    /// Predicted direction in the tracker frame (unit vector).
    pub predicted: [f64; 3],
}

/// A filter state.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnMekfState {
    /// 1 when `time_s` is the time of an update (or of a prediction); 0 before the first update
    /// and after a reset, where the estimates are the starting ones and `time_s` is 0.
    pub has_time: i32,
    /// Time of the state, s.
    pub time_s: f64,
    /// Attitude estimate, GCI → body.
    pub attitude: PnQuaternion,
    /// Gyro bias estimate, rad/s.
    pub bias: [f64; 3],
    /// Covariance of (δθ, δb), row-major 6×6.
    pub covariance: [f64; 36],
    /// Updates since creation.
    pub updates: u64,
}

/// The opaque filter handle (`pn_mekf` in C): created by [`pn_mekf_create`], freed by
/// [`pn_mekf_destroy`].
pub struct PnMekf {
    filter: StreamingMekf<f64>,
    frames: Vec<TrackerFrame<f64>>,
    tuning: Mekf<f64>,
    /// The observations of the update in progress, converted (capacity kept between updates).
    scratch: Vec<StarObservation<f64>>,
}

/// Accepted departure of a quaternion's or a direction's norm from 1: `√ε` (1.5e-8), the
/// library's own tolerance for unit quaternions. Values within it are passed on as given, so a
/// C caller gets exactly the numbers a Rust caller passing the same values gets (the library
/// renormalises attitudes and alignments itself; gyro rotations and directions are used as
/// they are, as in Rust).
fn unit_tolerance() -> f64 {
    f64::EPSILON.sqrt()
}

/// `|‖·‖ − 1| ≤ tol` from the squared norm, without a square root on the accepting path:
/// `‖·‖ = √n²` lies within `tol` of 1 exactly when `n²` lies within `[(1 − tol)², (1 + tol)²]`.
fn is_unit(norm_squared: f64) -> bool {
    let tol = unit_tolerance();
    norm_squared >= (1.0 - tol) * (1.0 - tol) && norm_squared <= (1.0 + tol) * (1.0 + tol)
}

/// A quaternion checked as finite and unit (to [`unit_tolerance`]). `name` is only evaluated
/// on failure, so a valid call allocates nothing.
fn quaternion(name: impl Fn() -> String, q: PnQuaternion) -> Result<UnitQuaternion<f64>, Failure> {
    for (c, v) in [("w", q.w), ("x", q.x), ("y", q.y), ("z", q.z)] {
        if !v.is_finite() {
            return Err(non_finite(&format!("{}.{c}", name()), v));
        }
    }
    let q = Quaternion::new(q.w, q.x, q.y, q.z);
    if !is_unit(q.norm_squared()) {
        let norm = q.norm();
        return Err(Failure::invalid(format!(
            "argument `{}` must be a unit quaternion (to 1.5e-8), its norm is {norm}",
            name()
        )));
    }
    Ok(UnitQuaternion::new_unchecked(q))
}

/// A direction checked as finite and unit, `name` evaluated only on failure.
fn direction(name: impl Fn() -> String, v: [f64; 3]) -> Result<Unit<Vector3<f64>>, Failure> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(non_finite(&format!("{}[{i}]", name()), *x));
        }
    }
    let v = Vector3::from(v);
    if !is_unit(v.norm_squared()) {
        let norm = v.norm();
        return Err(Failure::invalid(format!(
            "argument `{}` must be a unit vector (to 1.5e-8), its norm is {norm}",
            name()
        )));
    }
    Ok(Unit::new_unchecked(v))
}

/// A filter step's error: `PN_ERR_FAILED` when the numbers went wrong for valid input (the
/// update diverged or was ill-conditioned), `PN_ERR_INVALID` for input the filter refuses
/// (observations out of order or of mixed times, an unknown tracker, a star behind the
/// tracker, gyro samples that do not cover the time yet or any more, …).
fn step_failure(e: EstimationError) -> Failure {
    match e {
        EstimationError::Diverged { .. }
        | EstimationError::IllConditioned { .. }
        | EstimationError::NotConverged { .. }
        | EstimationError::CollinearStars => Failure::failed(e),
        _ => Failure::invalid(e),
    }
}

fn to_c_quaternion(q: &UnitQuaternion<f64>) -> PnQuaternion {
    PnQuaternion { w: q.w, x: q.i, y: q.j, z: q.k }
}

fn to_row_major(p: &Matrix6<f64>) -> [f64; 36] {
    let mut out = [0.0; 36];
    for r in 0..6 {
        for c in 0..6 {
            out[6 * r + c] = p[(r, c)];
        }
    }
    out
}

fn tuning(t: PnMekfTuning) -> Result<Mekf<f64>, Failure> {
    let process = ProcessNoise::new(
        finite("tuning.angle_random_walk", t.angle_random_walk)?,
        finite("tuning.rate_random_walk", t.rate_random_walk)?,
    )
    .map_err(|e| Failure::invalid(format!("argument `tuning`: {e}")))?;
    Mekf::new(MeasurementNoise::default(), process)
        .with_initial_sigmas(
            finite("tuning.initial_attitude_sigma_rad", t.initial_attitude_sigma_rad)?,
            finite("tuning.initial_bias_sigma", t.initial_bias_sigma)?,
        )
        .map(|m| m.with_update_iterations(t.update_iterations as usize))
        .map_err(|e| Failure::invalid(format!("argument `tuning`: {e}")))
}

/// A validated start: attitude, bias, covariance.
type Start = (UnitQuaternion<f64>, Vector3<f64>, Matrix6<f64>);

/// The start's attitude, bias and covariance (the tuning's when `use_covariance` is 0).
fn start(s: PnMekfStart, tuning: &Mekf<f64>) -> Result<Start, Failure> {
    let attitude = quaternion(|| "start.attitude".to_owned(), s.attitude)?;
    for (i, b) in s.bias.iter().enumerate() {
        finite(&format!("start.bias[{i}]"), *b)?;
    }
    let covariance = match s.use_covariance {
        0 => tuning.initial_covariance(),
        1 => {
            for (i, x) in s.covariance.iter().enumerate() {
                finite(&format!("start.covariance[{i}]"), *x)?;
            }
            Matrix6::from_row_slice(&s.covariance)
        }
        other => {
            return Err(Failure::invalid(format!(
                "argument `start.use_covariance` must be 0 or 1, got {other}"
            )));
        }
    };
    Ok((attitude, Vector3::from(s.bias), covariance))
}

fn state(s: Option<MekfState<f64>>, filter: &StreamingMekf<f64>) -> PnMekfState {
    let (has_time, time_s, attitude, bias, covariance) = match s {
        Some(s) => (1, s.time.value(), s.attitude, s.bias, s.covariance),
        None => (0, 0.0, filter.attitude_estimate(), filter.bias_estimate(), filter.covariance()),
    };
    PnMekfState {
        has_time,
        time_s,
        attitude: to_c_quaternion(&attitude),
        bias: bias.into(),
        covariance: to_row_major(&covariance),
        updates: filter.updates(),
    }
}

/// Writes the library's default tuning (ARW 3·10⁻⁷ rad/√s, RRW 3·10⁻¹⁰ rad/s^{3/2}, initial σ
/// 10⁻³ rad and 10⁻⁶ rad/s, one update pass) to `*out`.
///
/// # Safety
/// `out` is null or a valid, aligned pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_default_tuning(out: *mut PnMekfTuning) -> i32 {
    guard(|| {
        let m = Mekf::<f64>::default();
        let (a, b) = m.initial_sigmas();
        let value = PnMekfTuning {
            angle_random_walk: m.process_noise().angle_random_walk(),
            rate_random_walk: m.process_noise().rate_random_walk(),
            initial_attitude_sigma_rad: a,
            initial_bias_sigma: b,
            update_iterations: u32::try_from(m.update_iterations()).unwrap_or(u32::MAX),
        };
        // SAFETY: null or valid per the function's contract (`write` refuses null).
        unsafe { write("out", out, value) }
    })
}

/// Creates a filter with `*tuning`, propagating by `mode`, for a gyro whose accumulated
/// rotations start at `gyro_epoch_s`, from `*start`, for the `tracker_count` trackers of the
/// array `trackers` (observation `tracker` indices refer to it). On success `*out` is a new
/// handle the caller must free with `pn_mekf_destroy`; on failure `*out` is not written.
///
/// # Safety
/// `tuning`, `start` and `out` are null or valid, aligned pointers; `trackers` is null or valid
/// for reads of `tracker_count` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_create(
    tuning: *const PnMekfTuning,
    mode: i32,
    gyro_epoch_s: f64,
    start: *const PnMekfStart,
    trackers: *const PnTrackerFrame,
    tracker_count: usize,
    out: *mut *mut PnMekf,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: null or valid per the function's contract.
        let t = self::tuning(unsafe { read("tuning", tuning) }?)?;
        let m: Propagation = self::mode(mode)?;
        let epoch = finite("gyro_epoch_s", gyro_epoch_s)?;
        // SAFETY: as above.
        let (attitude, bias, covariance) = self::start(unsafe { read("start", start) }?, &t)?;
        non_null("trackers", trackers)?;
        if tracker_count == 0 {
            return Err(Failure::invalid("argument `tracker_count` must be at least 1"));
        }
        // SAFETY: non-null, and valid for `tracker_count` reads per the contract.
        let given = unsafe { std::slice::from_raw_parts(trackers, tracker_count) };
        let mut frames = Vec::with_capacity(tracker_count);
        for (j, f) in given.iter().enumerate() {
            let alignment = quaternion(|| format!("trackers[{j}].alignment"), f.alignment)?;
            let mut noise = [MeasurementNoise::default(); 2];
            for (a, n) in noise.iter_mut().enumerate() {
                let sigma = finite(&format!("trackers[{j}].sigma_arcsec[{a}]"), f.sigma_arcsec[a])?;
                *n = MeasurementNoise::new(sigma).map_err(|e| {
                    Failure::invalid(format!("argument `trackers[{j}].sigma_arcsec[{a}]`: {e}"))
                })?;
            }
            frames.push(
                TrackerFrame::with_axis_noise(alignment, noise)
                    .map_err(|e| Failure::invalid(format!("argument `trackers[{j}]`: {e}")))?,
            );
        }
        let filter = StreamingMekf::new(&t, m, Time::new(epoch), attitude, bias)
            .and_then(|f| f.with_covariance(covariance))
            .map_err(|e| Failure::invalid(format!("argument `start`: {e}")))?;
        let handle =
            Box::into_raw(Box::new(PnMekf { filter, frames, tuning: t, scratch: Vec::with_capacity(64) }));
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, handle) }
    })
}

/// Frees a filter created by `pn_mekf_create`. A null `filter` is ignored.
///
/// # Safety
/// `filter` is null or a handle from `pn_mekf_create` not yet destroyed; it must not be used
/// afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_destroy(filter: *mut PnMekf) {
    if !filter.is_null() {
        // Dropping a `Vec` and plain values cannot panic; `catch_unwind` guards it regardless.
        let _ = std::panic::catch_unwind(|| {
            // SAFETY: a live handle from `Box::into_raw` in `pn_mekf_create` (caller contract),
            // freed exactly once here.
            drop(unsafe { Box::from_raw(filter) });
        });
    }
}

/// The handle as a mutable reference.
///
/// # Safety
/// `filter` is null or a live handle not used by another thread during the call.
unsafe fn handle<'a>(filter: *mut PnMekf) -> Result<&'a mut PnMekf, Failure> {
    // SAFETY: per this function's contract.
    unsafe { filter.as_mut() }
        .ok_or_else(|| Failure::new(crate::PN_ERR_NULL, "argument `filter` is a null pointer"))
}

/// Feeds the next gyro sample (time tags strictly increasing). On failure the filter is
/// unchanged.
///
/// # Safety
/// `filter` is null or a live handle; `sample` is null or a valid pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_propagate(filter: *mut PnMekf, sample: *const PnGyroSample) -> i32 {
    guard(|| {
        // SAFETY: per the function's contract.
        let h = unsafe { handle(filter) }?;
        // SAFETY: as above.
        let s = unsafe { read("sample", sample) }?;
        let time = finite("sample.time_s", s.time_s)?;
        let rotation = quaternion(|| "sample.rotation".to_owned(), s.rotation)?;
        h.filter
            .propagate(GyroSample3 { index: s.index, time: Time::new(time), rotation })
            .map_err(step_failure)
    })
}

/// Processes the `count` star observations of one exposure (all with the same time tag, later
/// than the last update's; one or several trackers). Writes the residual of observation `i`
/// before the update (the innovation) to `pre[i]` and after it to `post[i]`, for `i < count`;
/// either array may be null when not wanted, otherwise it must hold `capacity ≥ count`
/// elements (else `PN_ERR_BUFFER`). Writes the new state to `*state` unless it is null. On
/// failure nothing is written and the filter is unchanged.
///
/// # Safety
/// `filter` is null or a live handle; `observations` null or valid for `count` reads; `pre` and
/// `post` null or valid for `capacity` writes; `state` null or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_update(
    filter: *mut PnMekf,
    observations: *const PnStarObservation,
    count: usize,
    pre: *mut PnStarResidual,
    post: *mut PnStarResidual,
    capacity: usize,
    state: *mut PnMekfState,
) -> i32 {
    guard(|| {
        // SAFETY: per the function's contract.
        let h = unsafe { handle(filter) }?;
        non_null("observations", observations)?;
        if count == 0 {
            return Err(Failure::invalid("argument `count` must be at least 1"));
        }
        if (!pre.is_null() || !post.is_null()) && capacity < count {
            return Err(Failure::new(
                PN_ERR_BUFFER,
                format!("the residual arrays hold {capacity} elements, the update has {count} observations"),
            ));
        }
        // SAFETY: non-null and valid for `count` reads per the contract.
        let given = unsafe { std::slice::from_raw_parts(observations, count) };
        // Validate and convert every observation before the filter sees any (the filter checks
        // the rest: trackers, geometry, times). The handle's buffer keeps its capacity between
        // updates, so an update allocates only when an exposure is larger than every earlier
        // one (and 64 observations are reserved at creation).
        h.scratch.clear();
        for (i, o) in given.iter().enumerate() {
            h.scratch.push(StarObservation {
                time: Time::new(if o.time_s.is_finite() {
                    o.time_s
                } else {
                    return Err(non_finite(&format!("observations[{i}].time_s"), o.time_s));
                }),
                tracker: o.tracker as usize,
                star: o.star as usize,
                measured: direction(|| format!("observations[{i}].measured"), o.measured)?,
                reference: direction(|| format!("observations[{i}].reference"), o.reference)?,
            });
        }
        let mut counters = [0_usize; 2];
        let new_state = h
            .filter
            .update(&h.scratch, &h.frames, |phase, r| {
                let (array, n) = match phase {
                    Update::Before => (pre, &mut counters[0]),
                    Update::After => (post, &mut counters[1]),
                };
                if !array.is_null() && *n < count {
                    let value = PnStarResidual {
                        residual_arcsec: [r.residual_arcsec.x, r.residual_arcsec.y],
                        predicted: r.predicted.into_inner().into(),
                    };
                    // SAFETY: non-null, `*n < count ≤ capacity` and valid for `capacity`
                    // writes per the contract.
                    unsafe { array.add(*n).write(value) };
                }
                *n += 1;
            })
            .map_err(step_failure)?;
        if !state.is_null() {
            let value = self::state(Some(new_state), &h.filter);
            // SAFETY: non-null, and valid per the contract.
            unsafe { write("state", state, value) }?;
        }
        Ok(())
    })
}

/// The state after the last update (`has_time` = 1), or the starting estimates before the first
/// update and after a reset (`has_time` = 0).
///
/// # Safety
/// `filter` is null or a live handle; `out` null or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_get_state(filter: *const PnMekf, out: *mut PnMekfState) -> i32 {
    guard(|| {
        // SAFETY: per the function's contract (read only).
        let h = unsafe { handle(filter.cast_mut()) }?;
        let value = state(h.filter.state(), &h.filter);
        // SAFETY: null or valid per the contract.
        unsafe { write("out", out, value) }
    })
}

/// The estimate at `time_s` (not before the last update) as the next update at that time would
/// start from; the filter is not changed.
///
/// # Safety
/// `filter` is null or a live handle; `out` null or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_predict(filter: *const PnMekf, time_s: f64, out: *mut PnMekfState) -> i32 {
    guard(|| {
        // SAFETY: per the function's contract (read only).
        let h = unsafe { handle(filter.cast_mut()) }?;
        non_null("out", out)?;
        let t = finite("time_s", time_s)?;
        let s = h.filter.predict(Time::new(t)).map_err(step_failure)?;
        let value = state(Some(s), &h.filter);
        // SAFETY: non-null (checked above) and valid per the contract.
        unsafe { write("out", out, value) }
    })
}

/// Starts over from `*start` (the tuning's initial covariance when `use_covariance` is 0);
/// the gyro samples held are kept. On failure the filter is unchanged.
///
/// # Safety
/// `filter` is null or a live handle; `start` null or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_mekf_reset(filter: *mut PnMekf, start: *const PnMekfStart) -> i32 {
    guard(|| {
        // SAFETY: per the function's contract.
        let h = unsafe { handle(filter) }?;
        // SAFETY: as above.
        let (attitude, bias, covariance) = self::start(unsafe { read("start", start) }?, &h.tuning)?;
        h.filter
            .reset(attitude, bias, covariance)
            .map_err(|e| Failure::invalid(format!("argument `start`: {e}")))
    })
}
