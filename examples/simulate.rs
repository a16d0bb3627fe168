//! Pseudonoise statistics of the deterministic 1-D model, as one JSON object.
//!
//! `cargo run --release --example simulate -- ARGS`; the arguments, their units and defaults are
//! [`USAGE`], which `--help` prints.
//!
//! The model is the paper's unit vibration θ = sin φ (eq. 1), everything in units of the
//! vibration amplitude. Gyro samples are taken at the phases `rate_phase + 2π·C·k` for every
//! integer `k` (so samples exist before and after the measurements, and every measurement has
//! the ones its propagation needs); the measurements are taken at the phases
//! `sensor_phase + 2π·S·j`, `j = 0 … N−1`. Both phases are given in degrees and default to 0, so
//! by default measurement 0 coincides with gyro sample 0: it then counts as available, and both
//! interpolation and extrapolation reproduce that measurement exactly (p = 0).
//!
//! Optional sensor errors (all absent by default, leaving the model above unchanged):
//! `--gyro-delay D` tags every gyro sample taken at time t with t + D, i.e. the sample tagged t
//! carries the angle at t − D (a time-tag latency, D ≥ 0 in vibration periods);
//! `--sensor-bias B` adds the constant B to every measurement and `--sensor-noise S` white
//! Gaussian noise of standard deviation S (both in units of the amplitude), drawn reproducibly
//! from `--seed N` (default 0).
//!
//! Output, on one line of stdout:
//! `{"count":N,"mean":…,"std":…,"rms":…,"min":…,"max":…}` — the pseudonoise p = θ_m − θ_expected
//! (eqs. 2–4); `std` is about the mean with N−1 (reported as 0 when N = 1), `rms = √(Σp²/N)`.
//!
//! Coincident samples are decided exactly. Extrapolated pseudonoise jumps at every gyro sample
//! time, so a measurement that falls exactly on a gyro sample must not be pushed to one side by
//! the rounding of `0.3` or `0.1` to binary. When every number on the command line is a decimal
//! with few enough digits, the example therefore measures time in exact integer units of
//! `1/(360·10^m)` vibration period (`m` = the largest number of decimals of the cadences, phases
//! and gyro delay), in which all
//! sample times are exact integers; otherwise (or when the span would exceed 2⁵³ units) it
//! measures time in vibration periods. The two agree except at such coincidences.
//!
//! Bad arguments (missing, unknown, repeated, unparsable, non-finite, a cadence ≤ 0, an unknown
//! mode, a count of 0, or a span the library cannot index exactly: phases beyond 2⁵² periods,
//! more than 2⁵² gyro samples) print one line on stderr naming the argument and exit with
//! status 2; nothing is written on stdout.

#[path = "common/args.rs"]
mod args;
#[path = "common/exact_time.rs"]
mod exact_time;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: simulate --rate-cadence C --sensor-cadence S [--rate-phase DEG] [--sensor-phase DEG]
                --mode interpolate|extrapolate --count N [--gyro-delay D] [--sensor-bias B]
                [--sensor-noise S] [--seed N]

Pseudonoise statistics of the deterministic 1-D model: the unit vibration theta = sin(phi),
gyro samples at the phases rate_phase + 2*pi*C*k (every integer k), measurements at the phases
sensor_phase + 2*pi*S*j (j = 0 .. N-1). Everything is in units of the vibration amplitude.
Prints one line: {\"count\":N,\"mean\":..,\"std\":..,\"rms\":..,\"min\":..,\"max\":..}
(std about the mean with N-1, 0 when N = 1; rms about zero).

Options:
  --rate-cadence C      gyro sample interval, vibration periods (> 0; required)
  --sensor-cadence S    measurement interval, vibration periods (> 0; required)
  --rate-phase DEG      vibration phase at gyro sample 0, degrees (default 0)
  --sensor-phase DEG    vibration phase at measurement 0, degrees (default 0)
  --mode interpolate|extrapolate
                        how the attitude between gyro samples is formed (required)
  --count N             number of measurements, an integer >= 1 (required)
  --gyro-delay D        gyro time-tag latency, vibration periods (>= 0; default 0): the gyro
                        sample tagged t carries the angle at t - D
  --sensor-bias B       constant added to every measurement, amplitudes (default 0)
  --sensor-noise S      standard deviation of white Gaussian noise added to every measurement,
                        amplitudes (>= 0; default 0)
  --seed N              seed of the sensor noise, an integer (default 0)
  -h, --help            print this help on stdout and exit

Bad arguments: one line on stderr, exit status 2, nothing on stdout.
";

use exact_time::{Setup, exact_setup};
use pseudonoise::{DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, residuals};
use serde::Serialize;

/// The JSON object printed on stdout (field order is the contract's).
#[derive(Serialize)]
struct Output {
    count: u64,
    mean: f64,
    std: f64,
    rms: f64,
    min: f64,
    max: f64,
}

fn run() -> Result<String, String> {
    let args = args::Args::from_env(USAGE)?;
    let rate_cadence = args.required_positive_f64("rate-cadence")?;
    let sensor_cadence = args.required_positive_f64("sensor-cadence")?;
    let rate_phase = args.f64("rate-phase")?.unwrap_or(0.0);
    let sensor_phase = args.f64("sensor-phase")?.unwrap_or(0.0);
    let mode = match args.choice("mode", &["interpolate", "extrapolate"])? {
        Some("interpolate") => Propagation::Interpolate,
        Some(_) => Propagation::Extrapolate,
        None => return Err("missing required argument `--mode`".into()),
    };
    let count = args.u64("count")?.ok_or("missing required argument `--count`")?;
    if count == 0 {
        return Err("argument `--count` must be at least 1, got 0".into());
    }
    let gyro_delay = args.f64("gyro-delay")?.unwrap_or(0.0);
    if gyro_delay < 0.0 {
        let text = args.raw("gyro-delay").unwrap_or_default();
        return Err(format!("argument `--gyro-delay` must be >= 0, got `{}`", args::shown(text)));
    }
    let sensor_bias = args.f64("sensor-bias")?.unwrap_or(0.0);
    let sensor_noise = args.f64("sensor-noise")?.unwrap_or(0.0);
    if sensor_noise < 0.0 {
        let text = args.raw("sensor-noise").unwrap_or_default();
        return Err(format!("argument `--sensor-noise` must be >= 0, got `{}`", args::shown(text)));
    }
    let seed = args.u64("seed")?.unwrap_or(0);

    // The library indexes samples with i64 and converts indices to floats: keep the span where
    // both are exact, and say which argument put it out of reach.
    const LIMIT: f64 = (1u64 << 52) as f64;
    for (name, deg) in [("rate-phase", rate_phase), ("sensor-phase", sensor_phase)] {
        if (deg / 360.0).abs() > LIMIT {
            let text = args.raw(name).unwrap_or_default();
            return Err(format!("argument `--{name}` is too large: `{text}` degrees exceeds 2^52 periods"));
        }
    }
    if gyro_delay > LIMIT {
        let text = args.raw("gyro-delay").unwrap_or_default();
        return Err(format!(
            "argument `--gyro-delay` is too large: `{}` exceeds 2^52 periods",
            args::shown(text)
        ));
    }
    let span = (sensor_phase - rate_phase).abs() / 360.0 + gyro_delay + count as f64 * sensor_cadence;
    if span / rate_cadence > LIMIT {
        return Err(format!(
            "arguments `--rate-cadence` and `--count`: a rate cadence of `{}` over {count} measurements \
             would need more than 2^52 gyro samples",
            args.raw("rate-cadence").unwrap_or_default()
        ));
    }

    let texts = [
        args.raw("rate-cadence").unwrap_or("1"),
        args.raw("sensor-cadence").unwrap_or("1"),
        args.raw("rate-phase").unwrap_or("0"),
        args.raw("sensor-phase").unwrap_or("0"),
        args.raw("gyro-delay").unwrap_or("0"),
    ];
    let setup = exact_setup(texts, count).unwrap_or(Setup {
        frequency: 1.0,
        rate_start: rate_phase / 360.0,
        rate_interval: rate_cadence,
        sensor_start: sensor_phase / 360.0,
        sensor_interval: sensor_cadence,
        gyro_delay,
    });

    let vibration = Sinusoid::new(1.0, setup.frequency, 0.0).map_err(|e| format!("vibration: {e}"))?;
    let mut gyro = Schedule::new(setup.rate_start, setup.rate_interval)
        .map(Gyro::ideal)
        .map_err(|e| format!("argument `--rate-cadence`/`--rate-phase`: {e}"))?;
    if setup.gyro_delay != 0.0 {
        gyro = gyro.with_delay(setup.gyro_delay).map_err(|e| format!("argument `--gyro-delay`: {e}"))?;
    }
    let mut sensor = Schedule::new(setup.sensor_start, setup.sensor_interval)
        .map(DisplacementSensor::exact)
        .map_err(|e| format!("argument `--sensor-cadence`/`--sensor-phase`: {e}"))?;
    if sensor_bias != 0.0 {
        sensor = sensor.with_bias(sensor_bias).map_err(|e| format!("argument `--sensor-bias`: {e}"))?;
    }
    if sensor_noise != 0.0 {
        sensor =
            sensor.with_noise(sensor_noise, seed).map_err(|e| format!("argument `--sensor-noise`: {e}"))?;
    }
    let stats = residuals(&vibration, &gyro, &sensor, mode, Span::first(count))
        .map_err(|e| format!("argument `--count`: {e}"))?
        .summary()
        .statistics()
        .ok_or("argument `--count`: no measurement was simulated")?;
    let out = Output {
        count: stats.count,
        mean: stats.mean,
        std: stats.std,
        rms: stats.rms,
        min: stats.min,
        max: stats.max,
    };
    serde_json::to_string(&out).map_err(|e| format!("cannot format the result: {e}"))
}

fn main() {
    match run() {
        Ok(json) => println!("{json}"),
        Err(message) => args::fail(message),
    }
}
