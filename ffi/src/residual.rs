//! 1-D residual statistics by simulation (`pseudonoise::residuals`).

use pseudonoise::{Propagation, Span, residuals};

use crate::analytic::{PnSchedule, PnTone, schedule, tone};
use crate::error::{Failure, guard, non_null, read, write};

/// Propagation: interpolate between gyro samples (post-processing, batch estimators).
pub const PN_MODE_INTERPOLATE: i32 = 0;
/// Propagation: extrapolate from the last gyro sample (real time, Kalman filters).
pub const PN_MODE_EXTRAPOLATE: i32 = 1;

pub(crate) fn mode(mode: i32) -> Result<Propagation, Failure> {
    match mode {
        PN_MODE_INTERPOLATE => Ok(Propagation::Interpolate),
        PN_MODE_EXTRAPOLATE => Ok(Propagation::Extrapolate),
        other => Err(Failure::invalid(format!(
            "argument `mode` must be PN_MODE_INTERPOLATE (0) or PN_MODE_EXTRAPOLATE (1), got {other}"
        ))),
    }
}

/// Statistics of a residual series (rad): std about the mean with n − 1 (0 for one sample),
/// rms about zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnStatistics {
    /// Number of residuals.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation about the mean (n − 1).
    pub std: f64,
    /// Root mean square about zero.
    pub rms: f64,
    /// Smallest residual.
    pub min: f64,
    /// Largest residual.
    pub max: f64,
}

/// Simulates `count` measurements of an exact sensor on `sensor` (measurements 0 … count − 1)
/// of a tone, against the attitude propagated by `mode` from an ideal gyro on `gyro`, and writes
/// the statistics of the pseudonoise p = θ_measured − θ_expected (eq. 2) to `*out`.
///
/// # Safety
/// `tone`, `gyro`, `sensor` and `out` are null or valid, aligned pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pn_residual_statistics(
    tone: *const PnTone,
    gyro: *const PnSchedule,
    sensor: *const PnSchedule,
    mode: i32,
    count: u64,
    out: *mut PnStatistics,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: null or valid per the function's contract.
        let v = self::tone("tone", unsafe { read("tone", tone) }?)?;
        // SAFETY: as above.
        let g = schedule("gyro", unsafe { read("gyro", gyro) }?)?;
        // SAFETY: as above.
        let s = schedule("sensor", unsafe { read("sensor", sensor) }?)?;
        let m = self::mode(mode)?;
        if count == 0 {
            return Err(Failure::invalid("argument `count` must be at least 1, got 0"));
        }
        let stats = residuals(&v, &g, &s, m, Span::first(count))
            .map_err(Failure::invalid)?
            .summary()
            .statistics()
            .ok_or_else(|| Failure::failed("no residual was produced"))?;
        let value = PnStatistics {
            count: stats.count,
            mean: stats.mean,
            std: stats.std,
            rms: stats.rms,
            min: stats.min,
            max: stats.max,
        };
        // SAFETY: `out` is non-null (checked above) and valid per the contract.
        unsafe { write("out", out, value) }
    })
}
