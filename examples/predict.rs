//! Analytic prediction of the 1-D model's pseudonoise statistics (the `simulate` example's model,
//! unbounded data span), as one JSON object.
//!
//! `cargo run --release --example predict -- ARGS`; the arguments, their units and defaults are
//! [`USAGE`], which `--help` prints.
//!
//! Model (as `simulate`): θ = sin φ; gyro samples at phases `rate_phase + 2π·C·k`, measurements at
//! `sensor_phase + 2π·S·j`; without `--sensor-cadence` the measurement phases are uniformly
//! distributed (a sensor incommensurate with the vibration). Output, in units of the amplitude:
//!
//! ```text
//! {"std": …, "mean": …, "rate_resonance": {"kind": "none"|"exact"|"near", "p": …, "q": …},
//!  "sensor_resonance": {…}}
//! ```
//!
//! - `std` is the long-run standard deviation (the limit of `simulate`'s std as the count grows),
//!   `mean` the long-run mean.
//! - `kind` is `exact` when the cadence equals `p/q`, `q ∈ {1, 2}`, to within floating-point
//!   rounding (8 ulps); `near` when it is not exact but `q·|C − p/q| ≤ 0.01`, i.e. the phase of
//!   the samples drifts by at most 1% of its cycle per sample (a beat period of at least 100
//!   samples). For the unbounded span printed here a near resonance does not change the numbers
//!   (the drift averages it out; they are the incommensurate values), but any finite window of
//!   data shorter than the beat period sees the resonant, phase-dependent statistics instead.
//!   `none` otherwise; `p` and `q` are `null` exactly when `kind` is `none`.
//! - `sensor_resonance` classifies `--sensor-cadence` the same way (`none` without it).
//! - Phases not needed by the case are ignored.
//!
//! Bad input: exit status 2, one line on stderr naming the argument, nothing on stdout.

#[path = "common/args.rs"]
mod args;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: predict --rate-cadence C [--sensor-cadence S] [--rate-phase DEG] [--sensor-phase DEG]
               --mode interpolate|extrapolate

Analytic long-run statistics of the pseudonoise of the 1-D model of the simulate example
(unbounded data span), in units of the vibration amplitude. Prints one line:
{\"mean\":..,\"rate_resonance\":{\"kind\":\"none\"|\"exact\"|\"near\",\"p\":..,\"q\":..},
 \"sensor_resonance\":{..},\"std\":..}

Options:
  --rate-cadence C      gyro sample interval, vibration periods (> 0; required)
  --sensor-cadence S    measurement interval, vibration periods (> 0; default: none, the
                        measurement phases are then uniformly distributed)
  --rate-phase DEG      vibration phase at gyro sample 0, degrees (default 0)
  --sensor-phase DEG    vibration phase at measurement 0, degrees (default 0)
  --mode interpolate|extrapolate
                        how the attitude between gyro samples is formed (required)
  -h, --help            print this help on stdout and exit

Phases the case does not need are ignored. Bad arguments: one line on stderr, exit status 2,
nothing on stdout.
";

use pseudonoise::analytic::{Prediction, Resonance, Verdict, Window, predict};
use pseudonoise::{Propagation, Schedule, Sinusoid};
use serde::Serialize;

/// The JSON object printed on stdout (keys in alphabetical order, as the output has always had
/// them).
#[derive(Serialize)]
struct Output {
    mean: f64,
    rate_resonance: ResonanceOut,
    sensor_resonance: ResonanceOut,
    std: f64,
}

/// A resonance classification: `p` and `q` are `null` exactly when `kind` is `none`.
#[derive(Serialize)]
struct ResonanceOut {
    kind: &'static str,
    p: Option<u64>,
    q: Option<u64>,
}

impl From<Option<Resonance<f64>>> for ResonanceOut {
    fn from(r: Option<Resonance<f64>>) -> Self {
        let kind = match r.map(|r| r.verdict()) {
            None | Some(Verdict::None) => return Self { kind: "none", p: None, q: None },
            Some(Verdict::Exact) => "exact",
            Some(Verdict::Near) => "near",
        };
        let nearest = r.map(|r| r.nearest());
        Self { kind, p: nearest.map(|n| n.p), q: nearest.map(|n| n.q) }
    }
}

fn run() -> Result<Prediction<f64>, String> {
    let a = args::Args::from_env(USAGE)?;
    let c = a.required_positive_f64("rate-cadence")?;
    let s = a.positive_f64("sensor-cadence")?;
    let rate_phase = a.f64("rate-phase")?.unwrap_or(0.0);
    let sensor_phase = a.f64("sensor-phase")?.unwrap_or(0.0);
    let mode = match a.choice("mode", &["interpolate", "extrapolate"])? {
        Some("interpolate") => Propagation::Interpolate,
        Some(_) => Propagation::Extrapolate,
        None => return Err("missing required argument `--mode`".into()),
    };
    // Unit vibration: time in periods, so a phase of DEG degrees is a start time of DEG/360.
    let v = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
    let gyro = Schedule::new(rate_phase / 360.0, c).map_err(|e| format!("argument `--rate-cadence`: {e}"))?;
    let sensor = match s {
        Some(s) => Some(
            Schedule::new(sensor_phase / 360.0, s)
                .map_err(|e| format!("argument `--sensor-cadence`: {e}"))?,
        ),
        None => None,
    };
    predict(&v, &gyro, sensor.as_ref(), mode, Window::Unbounded).map_err(|e| e.to_string())
}

fn main() {
    match run() {
        Ok(p) => {
            let out = Output {
                mean: p.mean,
                rate_resonance: p.rate_resonance.into(),
                sensor_resonance: p.sensor_resonance.into(),
                std: p.std,
            };
            match serde_json::to_string(&out) {
                Ok(json) => println!("{json}"),
                Err(e) => args::fail(format!("cannot format the result: {e}")),
            }
        }
        Err(e) => args::fail(e),
    }
}
