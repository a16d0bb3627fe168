//! Shared strategies and checks of the `robust_*` test targets (issue 7, "Bad input").
//!
//! Every float strategy here mixes `proptest::num::f64::ANY` (all classes: normal, subnormal,
//! ±0, ±∞, NaN, any magnitude) with a list of special values and with ordinary magnitudes, so
//! that each class is drawn often enough in a 256-case run (an `ANY` draw alone is mostly huge or
//! tiny normal numbers).

#![allow(dead_code)] // each test target uses part of it

use proptest::prelude::*;
use pseudonoise::Error;
use pseudonoise::analytic::AnalyticError;

/// Cases per property: enough to hit every special value several times, small enough that each
/// `robust_*` target runs in a few seconds in the dev profile.
pub const CASES: u32 = 256;

/// Proptest configuration of the `robust_*` targets: [`CASES`] cases, failures reported (with
/// the shrunk input) but not persisted to regression files.
pub fn config() -> ProptestConfig {
    ProptestConfig { cases: CASES, failure_persistence: None, ..ProptestConfig::default() }
}

/// `m · 10^e` without the intermediate `10^e` under- or overflowing (`powi(-323)` is 0).
pub fn pow10_f64(m: f64, e: i32) -> f64 {
    let h = e / 2;
    m * 10f64.powi(h) * 10f64.powi(e - h)
}

/// `m · 10^e` in `f32`, as [`pow10_f64`] (computed in `f64`, rounded once).
pub fn pow10_f32(m: f32, e: i32) -> f32 {
    pow10_f64(f64::from(m), e) as f32
}

/// The special `f64` values every strategy hits often.
pub const SPECIAL_F64: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    f64::MAX,
    -f64::MAX,
    1e300,
    -1e300,
    1e-300,
    1.0,
    -1.0,
];

/// The special `f32` values every strategy hits often.
pub const SPECIAL_F32: [f32; 14] = [
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    0.0,
    -0.0,
    f32::MIN_POSITIVE,
    -f32::MIN_POSITIVE,
    1e-45,
    -1e-45,
    f32::MAX,
    -f32::MAX,
    1e30,
    1e-30,
    1.0,
];

/// Any `f64`: all classes, special values, ordinary magnitudes and log-uniform magnitudes.
pub fn any_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        3 => proptest::num::f64::ANY,
        2 => proptest::sample::select(SPECIAL_F64.to_vec()),
        2 => -10.0..10.0_f64,
        2 => (-320i32..308, any::<bool>(), 1.0..10.0_f64)
            .prop_map(|(e, neg, m)| if neg { -pow10_f64(m, e) } else { pow10_f64(m, e) }),
    ]
}

/// Any `f32`, as [`any_f64`].
pub fn any_f32() -> impl Strategy<Value = f32> + Clone {
    prop_oneof![
        3 => proptest::num::f32::ANY,
        2 => proptest::sample::select(SPECIAL_F32.to_vec()),
        2 => -10.0..10.0_f32,
        2 => (-45i32..38, any::<bool>(), 1.0..10.0_f32)
            .prop_map(|(e, neg, m)| if neg { -pow10_f32(m, e) } else { pow10_f32(m, e) }),
    ]
}

/// A finite, positive `f64` of any magnitude, subnormals included (valid for any "positive"
/// parameter).
pub fn positive_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        2 => proptest::sample::select(vec![5e-324, f64::MIN_POSITIVE, 1e-300, 1.0, 1e300, f64::MAX]),
        2 => 1e-3..1e3_f64,
        3 => (-323i32..308, 1.0..9.9_f64).prop_map(|(e, m)| pow10_f64(m, e)),
    ]
}

/// An error that may wrap a model [`Error`] (the model error itself, or a layer's error whose
/// `Model` variant wraps one).
pub trait ModelError: std::fmt::Debug {
    /// The wrapped model error, if any.
    fn model(&self) -> Option<&Error>;
}

impl ModelError for Error {
    fn model(&self) -> Option<&Error> {
        Some(self)
    }
}

impl ModelError for AnalyticError {
    fn model(&self) -> Option<&Error> {
        match self {
            AnalyticError::Model(e) => Some(e),
            _ => None,
        }
    }
}

/// The parameter a (wrapped) [`Error`] names, if it is one of the per-parameter variants.
pub fn named<E: ModelError>(e: &E) -> Option<&'static str> {
    match e.model()? {
        Error::NonFinite { parameter, .. }
        | Error::NonPositive { parameter, .. }
        | Error::Negative { parameter, .. }
        | Error::OutOfRange { parameter, .. } => Some(parameter),
        _ => None,
    }
}

/// `Ok(())` when `e` names one of `expected`; the reason otherwise.
pub fn names_one_of<E: ModelError>(e: &E, expected: &[&str]) -> Result<(), TestCaseError> {
    match named(e) {
        Some(p) if expected.contains(&p) => Ok(()),
        _ => Err(TestCaseError::fail(format!("error {e:?} should name one of {expected:?}"))),
    }
}

/// Classification of a scalar parameter, to predict which error a constructor must return.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// NaN or ±∞.
    NonFinite,
    /// Finite and < 0.
    Negative,
    /// ±0.
    Zero,
    /// Finite and > 0.
    Positive,
}

/// The class of `x`.
pub fn class(x: f64) -> Class {
    if !x.is_finite() {
        Class::NonFinite
    } else if x < 0.0 {
        Class::Negative
    } else if x == 0.0 {
        Class::Zero
    } else {
        Class::Positive
    }
}
