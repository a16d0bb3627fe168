//! A user's own gyro, written once for every attitude representation, shared by the test targets
//! that drive user types through the public API (`bring_your_own`, `declared_errors`,
//! `robust_api_0_2`).

#![allow(dead_code)] // each test target uses part of it

use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::{Declared, GyroSample, RateSensor, Sampled, Schedule};

/// A gyro whose sample `k`, tagged by the schedule, carries the truth `delay` seconds before the
/// sample's instant (a time-tag latency), and declares exactly that delay (nothing, when the
/// delay is not a valid declaration: negative or not finite).
#[derive(Clone, Copy, Debug)]
pub struct LateGyro {
    pub schedule: Schedule<f64>,
    pub delay: f64,
}

impl Sampled<f64> for LateGyro {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
    fn declared(&self) -> Option<Declared<f64>> {
        Declared::new(self.delay, 0.0, 0.0, 0.0, None).ok()
    }
}

impl<A: Attitude<f64>> RateSensor<f64, A> for LateGyro {
    fn sample<M: Motion<f64, A> + ?Sized>(&self, truth: &M, k: i64) -> GyroSample<f64, A> {
        let instant = self.schedule.time(k).offset(-self.delay);
        GyroSample { index: k, time: self.schedule.tag(k), angle: truth.attitude_at(instant) }
    }
}
