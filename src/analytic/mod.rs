//! Analytic pseudonoise: closed forms, resonances, a classifier, spectra and evaluation helpers.
//!
//! This layer predicts what the time-domain engine ([`crate::residuals`]) would measure, without
//! simulating, for the paper's 1-D model: a vibration made of tones ([`crate::Vibration::tones`]),
//! a gyro and a sensor on uniform [`Schedule`](crate::Schedule)s, ideal or with the errors they
//! declare ([`crate::Sampled::declared`]). Every formula is
//! derived in `docs/theory.md` and checked against the engine in `tests/analytic*.rs`.
//!
//! - [`predict`]: mean and std of the pseudonoise plus the resonance classification of both
//!   cadences, for a vibration, a gyro, an optional sensor schedule and a data window;
//!   [`predict_sensors`] and [`predict_unsampled`] for sensors with declared errors (delay,
//!   bias, drift, white noise in closed form; quantization and undeclared sensors simulated).
//! - [`Batch`]: [`predict`] for a sweep of gyro intervals against one tone, bit for bit, with
//!   the shared set-up done once (into caller slices or a callback; no allocation).
//! - [`incommensurate_std`] and its asymptotes: the smooth curve of the paper's Figure 5.
//! - [`PhaseLaw`]: the phase-dependent statistics at the resonances that matter (`c = p/q`,
//!   `q ∈ {1, 2}`, rate or sensor; the paper's Figure 8 is [`PhaseLaw::rate`]`(1, 2, mode)`).
//! - [`classify`]: nearest resonance, detuning, beat period and an exact/near/none verdict.
//! - [`predict_count`]: the statistics of exactly the first `N` measurements, in closed form, and
//!   [`joint_resonance`]: the relation `j·f + K·f_g ≈ m·f_s` between vibration, gyro and sensor
//!   that changes them most over the span, with its beat and size.
//! - [`transfer`] and [`psd_std`]: the single-tone response as a function of frequency and its
//!   integral against a power spectral density.
//! - [`sensor_noise`], [`ekf_measurement_noise`], [`longest_interval`]: sensor-evaluation helpers.
//! - [`interpolated_rms`]: the paper's Figure 4 surface.
//!
//! Results are in units of the vibration amplitude where the function takes only a cadence, and
//! in radians where it takes a vibration. See `docs/conventions.md` for cadence and phase.
//!
//! # Example
//! ```
//! use pseudonoise::analytic::{predict, Verdict, Window};
//! use pseudonoise::{Propagation, Schedule, Sinusoid};
//! // Unit vibration (time in periods); gyro every half period: the paper's Figure 8 case.
//! let v = Sinusoid::unit(0.0_f64)?;
//! let gyro = Schedule::new(0.25, 0.5)?; // samples at phases π/2 + kπ
//! let p = predict(&v, &gyro, None, Propagation::Interpolate, Window::Unbounded)?;
//! let r = p.rate_resonance.unwrap();
//! assert_eq!((r.nearest().p, r.nearest().q, r.verdict()), (1, 2, Verdict::Exact));
//! assert!((p.std - (5.0 / 6.0 - 8.0 / std::f64::consts::PI.powi(2)).sqrt()).abs() < 1e-12);
//! # Ok::<(), pseudonoise::analytic::AnalyticError>(())
//! ```

mod batch;
mod closed_form;
mod complex;
mod error;
mod evaluation;
mod joint;
mod law;
mod predict;
mod resonance;
mod scheme;
mod spectrum;

pub use batch::{Batch, BatchError};
pub use closed_form::{
    SERIES_SWITCH, delayed_incommensurate_std, high_cadence_asymptote, incommensurate_std,
    incommensurate_variance, interpolated_rms, low_cadence_limit, pseudonoise, scheme_pseudonoise,
};
pub use error::AnalyticError;
pub use evaluation::{MaxInterval, ekf_measurement_noise, longest_interval, sensor_noise};
pub use joint::{
    CountMethod, CountPrediction, FINITE_SPAN_MIN_STD, FOURIER_TERMS, JOINT_MIN_AMPLITUDE, JOINT_MIN_STD,
    JointResonance, Relation, joint_resonance, predict_count,
};
pub use law::{LawKind, Moments, PhaseLaw};
pub use predict::{
    ENUMERATION_MAX, Method, Prediction, predict, predict_sensors, predict_unsampled, predict_window,
};
pub use resonance::{
    EXACT_DRIFT, NEAR_DRIFT_PER_SAMPLE, Ratio, Resonance, Verdict, Window, classify, classify_schedule,
};
pub use spectrum::{PsdOptions, psd_std, transfer};
