//! A test hook, private to the package: `pseudonoise._native._panic_for_test`.
//!
//! No input reaches a panic in the library (its public entry points return typed errors), so
//! the wrapper that turns a panic into a `PseudonoiseError` ([`crate::guarded`]) can only be
//! tested by panicking on purpose. This function does so inside that same wrapper, with the
//! GIL released as the long calls release it, so the pytest suite checks the very path every
//! binding takes. It is not exported by `pseudonoise` (not in `__all__`, not in the stubs); the
//! leading underscore marks it private. A cargo feature would keep it out of the wheel, but
//! then the wheel `.ci/run` builds with `pip install ./python` could not be tested, and the
//! crate's Rust tests cannot link without an interpreter (`test = false` in Cargo.toml).

use pyo3::prelude::*;

use crate::{Failure, guarded, raise};

/// Panics with `message` inside [`guarded`] (without the GIL when `detached`); always raises
/// `PseudonoiseError("internal error in pseudonoise (please report it): {message}")`.
#[pyfunction(name = "_panic_for_test")]
#[pyo3(signature = (message, detached))]
pub(crate) fn panic_for_test(py: Python<'_>, message: String, detached: bool) -> PyResult<()> {
    let run = || {
        guarded(|| -> Result<(), Failure> {
            // A formatted message (a `String` payload) and a literal one (`&str`) are both
            // reported; the hook uses the first.
            panic!("{message}")
        })
    };
    let r = if detached { py.detach(run) } else { run() };
    r.map_err(raise)
}
