//! Shared test support: independent reference values and the tolerances that go with them.

pub mod reference;
pub mod tolerance;
