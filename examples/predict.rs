//! Analytic prediction of the 1-D model's pseudonoise statistics (the `simulate` example's model,
//! unbounded data span), as one JSON object.
//!
//! `cargo run --release --example predict -- ARGS`; the arguments, their units and defaults are
//! [`USAGE`], which `--help` prints.
//!
//! Model (as `simulate`): θ = sin φ; gyro samples at phases `rate_phase + 2π·C·k`, measurements at
//! `sensor_phase + 2π·S·j`; without `--sensor-cadence` the measurement phases are uniformly
//! distributed (a sensor incommensurate with the vibration). Optional sensor errors, as in
//! `simulate` (all absent by default, leaving the model unchanged): `--gyro-delay D` (the gyro
//! sample tagged t carries the angle at t − D, D ≥ 0 in vibration periods), `--sensor-bias B`
//! and `--sensor-noise S` (a constant and white Gaussian noise of standard deviation S added to
//! every measurement, in units of the amplitude). Output, in units of the amplitude:
//!
//! ```text
//! {"std": …, "mean": …, "method": "closed_form"|"enumeration"|"simulation",
//!  "rate_resonance": {"kind": "none"|"exact"|"near", "p": …, "q": …}, "sensor_resonance": {…}}
//! ```
//!
//! - `std` is the long-run standard deviation (the limit of `simulate`'s std as the count grows),
//!   `mean` the long-run mean; both include the delay (a phase shift of the measured term), the
//!   bias (added to the mean) and the noise (its variance added).
//! - `method` says how they were obtained: `closed_form` (incommensurate or resonant cadences,
//!   `docs/theory.md`), `enumeration` (both cadences rational: the time-domain engine over one
//!   joint period) or `simulation`.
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
               --mode MODE [--gyro-delay D] [--sensor-bias B]
               [--sensor-noise S]

Analytic long-run statistics of the pseudonoise of the 1-D model of the simulate example
(unbounded data span), in units of the vibration amplitude. Prints one line:
{\"mean\":..,\"method\":\"closed_form\"|\"enumeration\"|\"simulation\",
 \"rate_resonance\":{\"kind\":\"none\"|\"exact\"|\"near\",\"p\":..,\"q\":..},
 \"sensor_resonance\":{..},\"std\":..}

Options:
  --rate-cadence C      gyro sample interval, vibration periods (> 0; required)
  --sensor-cadence S    measurement interval, vibration periods (> 0; default: none, the
                        measurement phases are then uniformly distributed)
  --rate-phase DEG      vibration phase at gyro sample 0, degrees (default 0)
  --sensor-phase DEG    vibration phase at measurement 0, degrees (default 0)
  --mode interpolate|extrapolate|cubic-interpolate|quadratic-extrapolate
                        how the attitude between gyro samples is formed (required): the
                        paper's straight lines, or the cubic through 4 / the quadratic
                        through the last 3 gyro samples (docs/theory.md section 14)
  --gyro-delay D        gyro time-tag latency, vibration periods (>= 0; default 0): the gyro
                        sample tagged t carries the angle at t - D
  --sensor-bias B       constant added to every measurement, amplitudes (default 0)
  --sensor-noise S      standard deviation of white Gaussian noise added to every measurement,
                        amplitudes (>= 0; default 0)
  -h, --help            print this help on stdout and exit

Phases the case does not need are ignored. Bad arguments: one line on stderr, exit status 2,
nothing on stdout.
";

use pseudonoise::analytic::{
    Method, Prediction, Resonance, Verdict, Window, predict_sensors, predict_unsampled,
};
use pseudonoise::{Declared, DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid};
use serde::Serialize;

/// The JSON object printed on stdout (keys in alphabetical order, as the output has always had
/// them).
#[derive(Serialize)]
struct Output {
    mean: f64,
    method: &'static str,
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
    let names = Propagation::ALL.map(Propagation::name);
    let mode = match a.choice("mode", &names)? {
        Some(name) => name.parse::<Propagation>().map_err(|e| e.to_string())?,
        None => return Err("missing required argument `--mode`".into()),
    };
    let gyro_delay = a.f64("gyro-delay")?.unwrap_or(0.0);
    if gyro_delay < 0.0 {
        let text = a.raw("gyro-delay").unwrap_or_default();
        return Err(format!("argument `--gyro-delay` must be >= 0, got `{}`", args::shown(text)));
    }
    let bias = a.f64("sensor-bias")?.unwrap_or(0.0);
    let noise = a.f64("sensor-noise")?.unwrap_or(0.0);
    if noise < 0.0 {
        let text = a.raw("sensor-noise").unwrap_or_default();
        return Err(format!("argument `--sensor-noise` must be >= 0, got `{}`", args::shown(text)));
    }
    // Unit vibration: time in periods, so a phase of DEG degrees is a start time of DEG/360.
    let v = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
    let schedule =
        Schedule::new(rate_phase / 360.0, c).map_err(|e| format!("argument `--rate-cadence`: {e}"))?;
    let gyro =
        Gyro::ideal(schedule).with_delay(gyro_delay).map_err(|e| format!("argument `--gyro-delay`: {e}"))?;
    let w = Window::Unbounded;
    match s {
        Some(s) => {
            let schedule = Schedule::new(sensor_phase / 360.0, s)
                .map_err(|e| format!("argument `--sensor-cadence`: {e}"))?;
            let sensor = DisplacementSensor::exact(schedule)
                .with_bias(bias)
                .map_err(|e| format!("argument `--sensor-bias`: {e}"))?
                .with_noise(noise, 0)
                .map_err(|e| format!("argument `--sensor-noise`: {e}"))?;
            predict_sensors(&v, &gyro, &sensor, mode, w)
        }
        None => {
            let declared = Declared::new(0.0, bias, 0.0, noise, None)
                .map_err(|e| format!("argument `--sensor-noise`: {e}"))?;
            predict_unsampled(&v, &gyro, declared, mode, w)
        }
    }
    .map_err(|e| e.to_string())
}

/// The `method` key: how the numbers were obtained.
fn method_name(m: Method) -> &'static str {
    match m {
        Method::Enumeration { .. } => "enumeration",
        Method::Simulation { .. } => "simulation",
        // Incommensurate, the resonance laws, the gyro–sensor lock and sums of tones.
        _ => "closed_form",
    }
}

fn main() {
    match run() {
        Ok(p) => {
            let out = Output {
                mean: p.mean,
                method: method_name(p.method),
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
