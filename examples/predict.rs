//! Analytic prediction of the 1-D model's pseudonoise statistics (the `simulate` example's model),
//! over an unbounded data span or, with `--count N`, over the N measurements `simulate` would
//! evaluate with the same flags, as one JSON object.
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
//!  "rate_resonance": {"kind": "none"|"exact"|"near", "p": …, "q": …}, "sensor_resonance": {…},
//!  "joint_resonance": {"kind": "none"|"exact"|"near", "beat_cycles": …, "relation": [j, K, m],
//!                      "detuning": …, "amplitude": …, "effect": …}}
//! ```
//!
//! With `--count N` the object also has `"count": N` and `"rms"`, and `mean`, `std` (with N − 1)
//! and `rms` are those of the N measurements, in closed form (`analytic::predict_count`: Fourier
//! series in the gyro position, each summed over the span exactly; `docs/theory.md`, "Joint
//! resonances and finite spans"), `method` `closed_form`. Time is measured in the same exact
//! units as `simulate` when the numbers are short decimals, so coincident samples are decided
//! alike. The sensor noise enters as its expected variance (one `simulate` run scatters about it
//! by about `S²/√(2N)` in variance); `--seed` is accepted for the same command line and does not
//! change the prediction.
//!
//! `joint_resonance` classifies the three clocks together: the relation `j·f + K·f_g ≈ m·f_s`
//! (vibration, gyro and sensor rates) whose term changes the statistics most, its beat period
//! `beat_cycles` in vibration periods (`null` when `kind` is `none` or the relation is exact),
//! its `detuning` in cycles per measurement, its `amplitude` (the most it can change the std,
//! relative) and its `effect` over the span (the amplitude times the span's Dirichlet kernel;
//! over the unbounded span 0 unless exact). Without `--sensor-cadence` it is `none`; where the
//! incommensurate std is below `analytic::JOINT_MIN_STD` (10⁻⁷ of the amplitude, rate cadences
//! below about 10⁻⁴) it is not computed and reported `none`.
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
#[path = "common/exact_time.rs"]
mod exact_time;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: predict --rate-cadence C [--sensor-cadence S] [--rate-phase DEG] [--sensor-phase DEG]
               --mode interpolate|extrapolate [--count N] [--gyro-delay D] [--sensor-bias B]
               [--sensor-noise S] [--seed N]

Analytic statistics of the pseudonoise of the 1-D model of the simulate example, in units of
the vibration amplitude: long-run (unbounded data span), or with --count over the N
measurements simulate evaluates with the same flags (closed form, std with N-1). Prints one
line:
{\"mean\":..,\"method\":\"closed_form\"|\"enumeration\"|\"simulation\",
 \"rate_resonance\":{\"kind\":\"none\"|\"exact\"|\"near\",\"p\":..,\"q\":..},
 \"sensor_resonance\":{..},\"joint_resonance\":{\"kind\":..,\"beat_cycles\":..,..},\"std\":..}
(with --count also \"count\" and \"rms\").

Options:
  --rate-cadence C      gyro sample interval, vibration periods (> 0; required)
  --sensor-cadence S    measurement interval, vibration periods (> 0; default: none, the
                        measurement phases are then uniformly distributed)
  --rate-phase DEG      vibration phase at gyro sample 0, degrees (default 0)
  --sensor-phase DEG    vibration phase at measurement 0, degrees (default 0)
  --mode interpolate|extrapolate
                        how the attitude between gyro samples is formed (required)
  --count N             number of measurements, an integer >= 1 (default: none, the unbounded
                        span); needs --sensor-cadence
  --gyro-delay D        gyro time-tag latency, vibration periods (>= 0; default 0): the gyro
                        sample tagged t carries the angle at t - D
  --sensor-bias B       constant added to every measurement, amplitudes (default 0)
  --sensor-noise S      standard deviation of white Gaussian noise added to every measurement,
                        amplitudes (>= 0; default 0); with --count its expected variance
  --seed N              seed of simulate's sensor noise, an integer (default 0): accepted for
                        the same command line, it does not change the prediction
  -h, --help            print this help on stdout and exit

Phases the case does not need are ignored. Bad arguments: one line on stderr, exit status 2,
nothing on stdout.
";

use exact_time::{Setup, exact_setup};
use pseudonoise::analytic::{
    JointResonance, Method, Prediction, Resonance, Verdict, Window, classify, joint_resonance, predict_count,
    predict_sensors, predict_unsampled,
};
use pseudonoise::{Declared, DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid};
use serde::Serialize;

/// The JSON object printed on stdout (keys in alphabetical order, as the output has always had
/// them; `count` and `rms` only with `--count`).
#[derive(Serialize)]
struct Output {
    #[serde(skip_serializing_if = "Option::is_none")]
    count: Option<u64>,
    joint_resonance: JointOut,
    mean: f64,
    method: &'static str,
    rate_resonance: ResonanceOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    rms: Option<f64>,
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

fn kind(v: Verdict) -> &'static str {
    match v {
        Verdict::None => "none",
        Verdict::Exact => "exact",
        Verdict::Near => "near",
    }
}

impl From<Option<Resonance<f64>>> for ResonanceOut {
    fn from(r: Option<Resonance<f64>>) -> Self {
        match r.filter(|r| r.verdict() != Verdict::None) {
            None => Self { kind: "none", p: None, q: None },
            Some(r) => Self { kind: kind(r.verdict()), p: Some(r.nearest().p), q: Some(r.nearest().q) },
        }
    }
}

/// The joint classification: `beat_cycles` (vibration periods) and `relation` `[j, K, m]` are
/// `null` when `kind` is `none`; `beat_cycles` is also `null` exactly at the relation.
#[derive(Serialize)]
struct JointOut {
    amplitude: f64,
    beat_cycles: Option<f64>,
    detuning: f64,
    effect: f64,
    kind: &'static str,
    relation: Option<[i64; 3]>,
}

impl From<Option<JointResonance<f64>>> for JointOut {
    fn from(j: Option<JointResonance<f64>>) -> Self {
        match j.filter(|j| j.verdict() != Verdict::None) {
            None => Self {
                amplitude: 0.0,
                beat_cycles: None,
                detuning: 0.0,
                effect: 0.0,
                kind: "none",
                relation: None,
            },
            Some(j) => Self {
                amplitude: j.amplitude(),
                beat_cycles: j.beat_cycles(),
                detuning: j.detuning(),
                effect: j.effect(),
                kind: kind(j.verdict()),
                relation: j.relation().map(|r| [i64::from(r.vibration), r.gyro, r.sensor]),
            },
        }
    }
}

/// The command line, read and checked.
struct Inputs {
    c: f64,
    s: Option<f64>,
    rate_phase: f64,
    sensor_phase: f64,
    mode: Propagation,
    count: Option<u64>,
    gyro_delay: f64,
    bias: f64,
    noise: f64,
    seed: u64,
    /// The raw spellings of the cadences, phases and delay (for the exact time units).
    texts: [String; 5],
}

fn inputs() -> Result<Inputs, String> {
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
    let count = a.u64("count")?;
    if count == Some(0) {
        return Err("argument `--count` must be at least 1, got 0".into());
    }
    if count.is_some() && s.is_none() {
        return Err("argument `--count` needs `--sensor-cadence` (the measurements it counts)".into());
    }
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
    let seed = a.u64("seed")?.unwrap_or(0);
    let texts = [
        a.raw("rate-cadence").unwrap_or("1"),
        a.raw("sensor-cadence").unwrap_or("1"),
        a.raw("rate-phase").unwrap_or("0"),
        a.raw("sensor-phase").unwrap_or("0"),
        a.raw("gyro-delay").unwrap_or("0"),
    ]
    .map(String::from);
    Ok(Inputs { c, s, rate_phase, sensor_phase, mode, count, gyro_delay, bias, noise, seed, texts })
}

/// The vibration, gyro and sensor of the model.
type Model = (Sinusoid<f64>, Gyro<f64>, DisplacementSensor<f64>);

/// The vibration, gyro and sensor of the model, in `simulate`'s time unit for `count`
/// measurements (exact integer units for short decimals), else in vibration periods.
fn model(inp: &Inputs, s: f64, count: Option<u64>) -> Result<Model, String> {
    let texts = inp.texts.each_ref().map(String::as_str);
    let setup = count.and_then(|n| exact_setup(texts, n)).unwrap_or(Setup {
        frequency: 1.0,
        rate_start: inp.rate_phase / 360.0,
        rate_interval: inp.c,
        sensor_start: inp.sensor_phase / 360.0,
        sensor_interval: s,
        gyro_delay: inp.gyro_delay,
    });
    let v = Sinusoid::new(1.0, setup.frequency, 0.0).map_err(|e| format!("vibration: {e}"))?;
    let schedule = Schedule::new(setup.rate_start, setup.rate_interval)
        .map_err(|e| format!("argument `--rate-cadence`: {e}"))?;
    let gyro = Gyro::ideal(schedule)
        .with_delay(setup.gyro_delay)
        .map_err(|e| format!("argument `--gyro-delay`: {e}"))?;
    let schedule = Schedule::new(setup.sensor_start, setup.sensor_interval)
        .map_err(|e| format!("argument `--sensor-cadence`: {e}"))?;
    let sensor = DisplacementSensor::exact(schedule)
        .with_bias(inp.bias)
        .map_err(|e| format!("argument `--sensor-bias`: {e}"))?
        .with_noise(inp.noise, inp.seed)
        .map_err(|e| format!("argument `--sensor-noise`: {e}"))?;
    Ok((v, gyro, sensor))
}

fn run() -> Result<Output, String> {
    let inp = inputs()?;
    if let (Some(n), Some(s)) = (inp.count, inp.s) {
        let (v, gyro, sensor) = model(&inp, s, Some(n))?;
        let p = predict_count(&v, &gyro, &sensor, inp.mode, n).map_err(|e| e.to_string())?;
        // The cadences classified over the span of the N measurements (in vibration periods).
        let span = Window::Duration(n as f64 * s);
        let classified = |c: f64| classify(c, c, span).ok();
        return Ok(Output {
            count: Some(p.count),
            joint_resonance: Some(p.joint).into(),
            mean: p.mean,
            method: "closed_form",
            rate_resonance: classified(inp.c).into(),
            rms: Some(p.rms),
            sensor_resonance: classified(s).into(),
            std: p.std,
        });
    }
    let (p, joint) = match inp.s {
        Some(s) => {
            let (v, gyro, sensor) = model(&inp, s, None)?;
            let p = predict_sensors(&v, &gyro, &sensor, inp.mode, Window::Unbounded);
            // Not classified below JOINT_MIN_STD (reported `none`, as the module docs say).
            let joint = joint_resonance(&v, &gyro, &sensor, inp.mode, None).ok();
            (p, joint)
        }
        None => {
            let v = Sinusoid::unit(0.0).map_err(|e| e.to_string())?;
            let schedule = Schedule::new(inp.rate_phase / 360.0, inp.c)
                .map_err(|e| format!("argument `--rate-cadence`: {e}"))?;
            let gyro = Gyro::ideal(schedule)
                .with_delay(inp.gyro_delay)
                .map_err(|e| format!("argument `--gyro-delay`: {e}"))?;
            let declared = Declared::new(0.0, inp.bias, 0.0, inp.noise, None)
                .map_err(|e| format!("argument `--sensor-noise`: {e}"))?;
            (predict_unsampled(&v, &gyro, declared, inp.mode, Window::Unbounded), None)
        }
    };
    let p: Prediction<f64> = p.map_err(|e| e.to_string())?;
    Ok(Output {
        count: None,
        joint_resonance: joint.into(),
        mean: p.mean,
        method: method_name(p.method),
        rate_resonance: p.rate_resonance.into(),
        rms: None,
        sensor_resonance: p.sensor_resonance.into(),
        std: p.std,
    })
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
        Ok(out) => match serde_json::to_string(&out) {
            Ok(json) => println!("{json}"),
            Err(e) => args::fail(format!("cannot format the result: {e}")),
        },
        Err(e) => args::fail(e),
    }
}
