//! Bring your own vibration, gyro, tracker and estimator: four user types, each implementing its
//! role trait once, driven through every layer of the crate.
//!
//! `cargo run --release --example bring_your_own -- ARGS`; the arguments are [`USAGE`], which
//! `--help` prints.
//!
//! - the vibration: an amplitude-modulated tone θ(t) = A (1 + m cos 2πF t) sin 2πf t, which
//!   declares its three tones (the carrier and two side bands) so that the analytic layer can use
//!   it;
//! - the gyro: samples `delay` seconds late (a time-tag latency), written once for any attitude
//!   representation and declaring its delay;
//! - the tracker: a constant bias about body x, written once likewise, declaring its bias; in
//!   3-axis it sees the paper's star catalogs through `three_axis::CatalogTracker`;
//! - the estimator: a zero-order hold of the gyro (the attitude of the last gyro sample), an
//!   `AttitudeEstimate` of the user's own, beside the crate's gyro propagation and its BLS.
//!
//! The output is a plain-text report: the 1-D simulation beside the analytic prediction (which
//! accounts for the declared delay and bias), the resonance classification of the gyro cadence,
//! and the 3-axis star residuals of each estimator beside the 3-axis prediction for the gyro
//! propagation. All angles are arcseconds.

#[path = "common/args.rs"]
mod args;

use pseudonoise::analytic::{Window, classify_schedule, predict, predict_sensors};
use pseudonoise::attitude::{Attitude, Motion};
use pseudonoise::estimation::{Bls, MeasurementNoise, SimulatedData};
use pseudonoise::nalgebra::{UnitQuaternion, Vector3};
use pseudonoise::three_axis::{
    AttitudeEstimate, CatalogTracker, GyroPropagated, ResidualSummary, SingleAxisOscillation,
    TrackerGeometry, paper_trackers, star_residuals,
};
use pseudonoise::{
    AttitudeSensor, Declared, GyroSample, Measurement, Propagation, RateSensor, Sampled, Schedule, Sinusoid,
    Span, Time, Vibration, residuals,
};

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: bring_your_own [--mode interpolate|extrapolate] [--exposures N]

Runs a user-defined vibration, gyro, tracker and estimator through the 1-D model, the analytic
prediction, the resonance classifier, the 3-axis star residuals and the estimators, and prints
the simulated statistics beside the predicted ones (arcseconds).

Options:
  --mode M        gyro propagation: interpolate or extrapolate (default interpolate)
  --exposures N   tracker exposures (every 2 s) simulated (default 3000, at least 10)
  -h, --help      print this help and exit
";

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;

/// θ(t) = A (1 + m cos 2πF t) sin 2πf t = A sin 2πf t + (Am/2)[sin 2π(f+F)t + sin 2π(f−F)t].
struct Modulated {
    amplitude: f64,
    frequency: f64,
    depth: f64,
    modulation: f64,
    tones: [Sinusoid<f64>; 3],
}

impl Modulated {
    fn new(amplitude: f64, frequency: f64, depth: f64, modulation: f64) -> Result<Self, pseudonoise::Error> {
        let side = amplitude * depth / 2.0;
        let tones = [
            Sinusoid::new(amplitude, frequency, 0.0)?,
            Sinusoid::new(side, frequency + modulation, 0.0)?,
            Sinusoid::new(side, frequency - modulation, 0.0)?,
        ];
        Ok(Self { amplitude, frequency, depth, modulation, tones })
    }
}

impl Vibration<f64> for Modulated {
    fn displacement(&self, t: f64) -> f64 {
        let tau = std::f64::consts::TAU;
        self.amplitude
            * (1.0 + self.depth * (tau * self.modulation * t).cos())
            * (tau * self.frequency * t).sin()
    }
    fn tones(&self) -> Option<&[Sinusoid<f64>]> {
        Some(&self.tones)
    }
}

/// A gyro whose sample tagged `t` carries the truth at `t − delay`.
struct LateGyro {
    schedule: Schedule<f64>,
    delay: f64,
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
        let tag = self.schedule.tag(k);
        GyroSample {
            index: k,
            time: tag,
            angle: truth.attitude_at(self.schedule.time(k).offset(-self.delay)),
        }
    }
}

/// A tracker that measures the attitude turned by a constant `bias` (rad) about body x.
struct BiasedTracker {
    schedule: Schedule<f64>,
    bias: f64,
}

impl Sampled<f64> for BiasedTracker {
    fn schedule(&self) -> &Schedule<f64> {
        &self.schedule
    }
    fn declared(&self) -> Option<Declared<f64>> {
        Declared::new(0.0, self.bias, 0.0, 0.0, None).ok()
    }
}

impl<A: Attitude<f64>> AttitudeSensor<f64, A> for BiasedTracker {
    fn measure<M: Motion<f64, A> + ?Sized>(&self, truth: &M, j: i64) -> Measurement<f64, A> {
        let tag = self.schedule.tag(j);
        Measurement {
            index: j,
            time: tag,
            value: truth.attitude_at(self.schedule.time(j)).perturbed([self.bias, 0.0, 0.0]),
        }
    }
}

/// The user's estimator: the attitude of the last gyro sample at or before `t` (no propagation).
struct HoldLast<'a, M> {
    motion: &'a M,
    gyro: &'a LateGyro,
}

impl<M: Motion<f64, UnitQuaternion<f64>>> AttitudeEstimate<f64> for HoldLast<'_, M> {
    fn attitude(&mut self, t: Time<f64>) -> UnitQuaternion<f64> {
        let k = self.gyro.schedule.last_tag_at_or_before(t);
        self.gyro.sample(self.motion, k).angle
    }
}

fn main() {
    if let Err(e) = run() {
        args::fail(e);
    }
}

fn run() -> Result<(), String> {
    let a = args::Args::from_env(USAGE)?;
    let mode = match a.choice("mode", &["interpolate", "extrapolate"])?.unwrap_or("interpolate") {
        "extrapolate" => Propagation::Extrapolate,
        _ => Propagation::Interpolate,
    };
    let exposures = a.u64("exposures")?.unwrap_or(3000);
    if exposures < 10 {
        return Err("--exposures must be at least 10".into());
    }
    let e = |x: &dyn std::fmt::Display| x.to_string();

    // 15″ at π/3 Hz, modulated at 40% depth by 0.01 Hz; gyro every 0.74 s, 0.1 s late; tracker
    // exposures every 2 s with a 1.5″ bias.
    let vibration =
        Modulated::new(15.0 * ARCSEC, std::f64::consts::PI / 3.0, 0.4, 0.01).map_err(|x| e(&x))?;
    let gyro = LateGyro { schedule: Schedule::new(0.0, 0.74).map_err(|x| e(&x))?, delay: 0.1 };
    let exposure_schedule = Schedule::new(0.0, 2.0).map_err(|x| e(&x))?;
    let tracker = BiasedTracker { schedule: exposure_schedule, bias: 1.5 * ARCSEC };
    let span = Span::first(exposures);
    let duration = 2.0 * exposures as f64;
    println!("mode: {}, {exposures} exposures ({duration} s)", mode.name());

    // 1-D: the simulated residuals of the user's gyro and tracker, and the prediction.
    let simulated = residuals(&vibration, &gyro, &tracker, mode, span).map_err(|x| e(&x))?.summary();
    let predicted =
        predict_sensors(&vibration, &gyro, &tracker, mode, Window::Duration(duration)).map_err(|x| e(&x))?;
    let (sim_mean, sim_std) = (simulated.mean().unwrap_or(f64::NAN), simulated.std().unwrap_or(f64::NAN));
    println!("1-D pseudonoise        mean      std   (arcsec)");
    println!("  simulated        {:>8.4} {:>8.4}", sim_mean / ARCSEC, sim_std / ARCSEC);
    println!("  predicted        {:>8.4} {:>8.4}", predicted.mean / ARCSEC, predicted.std / ARCSEC);
    println!("  (prediction method: {:?})", predicted.method);
    // What the same schedules give for ideal sensors: the delay and the bias make the difference.
    let ideal =
        predict(&vibration, gyro.schedule(), Some(tracker.schedule()), mode, Window::Duration(duration))
            .map_err(|x| e(&x))?;
    println!("  ideal sensors    {:>8.4} {:>8.4}", ideal.mean / ARCSEC, ideal.std / ARCSEC);
    let resonance = classify_schedule(&vibration, &gyro, Window::Duration(duration)).map_err(|x| e(&x))?;
    let nearest = resonance.nearest();
    println!(
        "gyro vs the most affected tone: nearest resonance {}/{}, detuning {:.4}, verdict {:?}",
        nearest.p,
        nearest.q,
        resonance.detuning(),
        resonance.verdict()
    );

    // 3-axis: the same types, the paper's two trackers seeing their catalogs through the biased
    // tracker, about body x on a tilted base attitude.
    let base = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
    let motion = SingleAxisOscillation::new(base, Vector3::x(), vibration).map_err(|x| e(&x))?;
    let deg = std::f64::consts::PI / 180.0;
    let optics =
        paper_trackers(&base, &Vector3::x(), exposure_schedule, 8.0 * deg, 3.0 * deg).map_err(|x| e(&x))?;
    let trackers = optics
        .map(|t| CatalogTracker::new(BiasedTracker { schedule: exposure_schedule, bias: 1.5 * ARCSEC }, t));
    let data = SimulatedData::new(&motion, &gyro, &trackers, span).map_err(|x| e(&x))?;
    let problem = data.problem(mode).map_err(|x| e(&x))?;
    let start = motion.attitude_at(Time::new(0.0));
    let bls = Bls::new(MeasurementNoise::default())
        .with_bias(true)
        .solve(&problem, start, Vector3::zeros())
        .map_err(|x| e(&x))?;
    println!("3-axis star residuals, perturbed focal-plane axis   mean      std   (arcsec)");
    for (id, tracker) in trackers.iter().enumerate() {
        let geometry = TrackerGeometry::of_tracker(tracker.optics(), &base).map_err(|x| e(&x))?;
        let prediction = geometry.project(motion.axis(), &predicted).map_err(|x| e(&x))?;
        let axis = if prediction.std_arcsec.x > prediction.std_arcsec.y { 0 } else { 1 };
        let row = |name: &str, s: &ResidualSummary<f64>| {
            let a = &s.focal_plane[axis];
            println!(
                "  tracker {id} {name:<22} {:>8.4} {:>8.4}",
                a.mean().unwrap_or(f64::NAN),
                a.std().unwrap_or(f64::NAN)
            );
        };
        let gyro_only = star_residuals(&motion, tracker, GyroPropagated::exact(&motion, &gyro, mode), span)
            .map_err(|x| e(&x))?
            .summary();
        row("gyro propagation", &gyro_only);
        let hold = star_residuals(&motion, tracker, HoldLast { motion: &motion, gyro: &gyro }, span)
            .map_err(|x| e(&x))?
            .summary();
        row("user's zero-order hold", &hold);
        let estimate = bls.estimate(&problem).map_err(|x| e(&x))?;
        let bls_stats = star_residuals(&motion, tracker, estimate, span).map_err(|x| e(&x))?.summary();
        row("BLS", &bls_stats);
        println!(
            "  tracker {id} {:<22} {:>8.4} {:>8.4}   (gyro propagation)",
            "predicted",
            [prediction.mean_arcsec.x, prediction.mean_arcsec.y][axis],
            [prediction.std_arcsec.x, prediction.std_arcsec.y][axis]
        );
    }
    Ok(())
}
