//! C interface to `pseudonoise` (header `ffi/include/pseudonoise.h`, guide `docs/c-api.md`).
//!
//! Every exported function returns a status code (`PN_OK` or one of the `PN_ERR_*` values),
//! writes its results through caller-owned pointers and, on failure, leaves a message the caller
//! reads with [`pn_last_error`]. No panic crosses the boundary: every entry runs under
//! [`std::panic::catch_unwind`] and reports `PN_ERR_PANIC` instead. Null pointers and
//! non-finite numbers are refused with `PN_ERR_NULL` and `PN_ERR_NON_FINITE` before the library
//! sees them.
//!
//! The header is written by hand; `tests/header.rs` parses it and this crate's sources and fails
//! when a prototype, a struct or a constant differs, and `tests/c_program.rs` compiles the C test
//! program against it with `-Werror`.
//!
//! This is the only crate of the workspace with `unsafe` code: reading the caller's pointers.
//! Every block states why it is sound.

mod analytic;
mod error;
mod mekf;
mod residual;
mod three_axis;

pub use analytic::{
    PN_METHOD_ENUMERATION, PN_METHOD_GYRO_SENSOR_LOCK, PN_METHOD_INCOMMENSURATE, PN_METHOD_MULTI_TONE,
    PN_METHOD_OTHER, PN_METHOD_RATE_RESONANCE, PN_METHOD_SENSOR_RESONANCE, PN_METHOD_SIMULATION,
    PN_VERDICT_EXACT, PN_VERDICT_NEAR, PN_VERDICT_NONE, PnDeclared, PnPrediction, PnResonance, PnSchedule,
    PnTone, pn_classify, pn_predict, pn_predict_unsampled,
};
pub use error::{
    PN_ERR_BUFFER, PN_ERR_FAILED, PN_ERR_INVALID, PN_ERR_NON_FINITE, PN_ERR_NULL, PN_ERR_PANIC, PN_OK,
    pn_last_error, pn_status_name,
};
pub use mekf::{
    PnGyroSample, PnMekf, PnMekfStart, PnMekfState, PnMekfTuning, PnQuaternion, PnStarObservation,
    PnStarResidual, PnTrackerFrame, pn_mekf_create, pn_mekf_default_tuning, pn_mekf_destroy,
    pn_mekf_get_state, pn_mekf_predict, pn_mekf_propagate, pn_mekf_reset, pn_mekf_update,
};
pub use residual::{PN_MODE_EXTRAPOLATE, PN_MODE_INTERPOLATE, PnStatistics, pn_residual_statistics};
pub use three_axis::{
    PN_ESTIMATOR_BLS, PN_ESTIMATOR_EKF, PN_ESTIMATOR_NONE, PnThreeAxisConfig, PnThreeAxisSummary,
    PnTrackerSummary, pn_three_axis_run,
};
