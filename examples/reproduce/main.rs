//! Reproduces the paper's figures, by time-domain simulation and from the analytic layer.
//!
//! `cargo run --release --example reproduce -- ARGS`; the arguments, their units and defaults
//! are [`USAGE`], which `--help` prints.
//!
//! Each figure is a module with a `run(&Options, &mut Report)` function that writes its CSV and
//! SVG files into `--out` (default `figures/`, created if missing) and puts a short table into its
//! [`Report`]; `main` runs the figures side by side (each on its own thread, its sweep shared out
//! by [`pool`]), prints their reports in the fixed order of [`FIGURES`] with each figure's own
//! time, and then the total wall time. See `docs/reproduction.md` for what each figure shows and
//! how it compares with the paper. Figure 10 under other EKF tunings (`figure10_tuning`) is made
//! from the Figure 9 and 10 sweep (`docs/estimation.md`, "Pseudonoise-aware tuning").
//!
//! Bad input (anything [`args`] refuses, `--cycles` above 10⁶, `--points` outside 4 … 10⁵, an
//! empty `--out`, or a directory that cannot be created or written) prints one line on stderr and
//! exits with status 2 before anything is printed on stdout or written.

/// Appends one line to a [`Report`], with `format!`'s arguments.
macro_rules! say {
    ($report:expr) => {
        $report.line(format_args!(""))
    };
    ($report:expr, $($arg:tt)*) => {
        $report.line(format_args!($($arg)*))
    };
}

#[path = "../common/args.rs"]
mod args;
#[path = "../common/plot.rs"]
mod plot;

mod figure10_tuning;
mod figure4;
mod figure5;
mod figure5_schemes;
mod figure8;
mod figure9_10;
mod pool;

use std::path::PathBuf;
use std::time::Instant;

/// The command line (printed by `--help`; the flags its `Options:` list are the ones accepted).
const USAGE: &str = "\
Usage: reproduce [--out DIR] [--cycles N] [--points N]

Reproduces the paper's figures 4, 5, 8, 9 and 10 by time-domain simulation and from the analytic
layer, and Figure 5 for the higher-order propagation schemes (docs/beyond.md): writes their CSV
and SVG files into the output directory and prints a short table per figure, then the total
wall time (docs/reproduction.md).

Options:
  --out DIR             output directory, created if missing (default figures)
  --cycles N            vibration cycles simulated per point (> 0, at most 1e6; default 1000)
  --points N            log-spaced rate cadences on a sweep's axis, an integer from 4 to 100000
                        (default 601)
  -h, --help            print this help on stdout and exit

Bad arguments or an output directory that cannot be written: one line on stderr, exit status
2, nothing printed or written.
";

/// Settings shared by every figure.
#[derive(Clone, Debug)]
pub struct Options {
    /// Directory the figures are written to.
    pub out: PathBuf,
    /// Vibration cycles simulated per point (the paper used about 1000).
    pub cycles: f64,
    /// Number of log-spaced rate cadences on a sweep's axis.
    pub points: usize,
}

impl Options {
    fn from_args() -> Result<Self, String> {
        let args = args::Args::from_env(USAGE)?;
        let out = match args.raw("out") {
            Some("") => return Err("argument `--out` needs a directory".into()),
            Some(dir) => PathBuf::from(dir),
            None => PathBuf::from("figures"),
        };
        let cycles = args.positive_f64("cycles")?.unwrap_or(1000.0);
        if cycles > MAX_CYCLES {
            return Err(format!("argument `--cycles` must be at most {MAX_CYCLES:e}, got {cycles:e}"));
        }
        let points = args.u64("points")?.unwrap_or(601);
        // Figure 5 needs a sweep cadence on each side of c = 1 that is not a half-integer: the
        // log-spaced grid over [0.1, 10] has one from 4 points on.
        if !(4..=MAX_POINTS).contains(&points) {
            return Err(format!("argument `--points` must be between 4 and {MAX_POINTS}, got {points}"));
        }
        let points =
            usize::try_from(points).map_err(|_| format!("argument `--points` is too large: {points}"))?;
        Ok(Self { out, cycles, points })
    }
}

/// Largest `--cycles`: at the smallest sweep cadence (0.1) a point then simulates 10⁷ samples,
/// for each of the 600 default points; beyond that a run no longer finishes in useful time.
const MAX_CYCLES: f64 = 1e6;
/// Largest `--points`: far finer than any plot resolves.
const MAX_POINTS: u64 = 100_000;

/// What a figure prints, collected while the figures run side by side and printed in order.
#[derive(Debug, Default)]
pub struct Report(String);

impl Report {
    /// Appends `text` and a line break.
    pub fn line(&mut self, text: std::fmt::Arguments<'_>) {
        self.0.push_str(&std::fmt::format(text));
        self.0.push('\n');
    }
}

/// A figure: its name and the function that makes it.
type Figure = (&'static str, fn(&Options, &mut Report) -> Result<(), String>);

const FIGURES: &[Figure] = &[
    ("figure 4", figure4::run),
    ("figure 5", figure5::run),
    ("figure 5 per propagation scheme", figure5_schemes::run),
    ("figure 8", figure8::run),
    ("figures 9 and 10", figure9_10::run),
];

fn main() {
    let options = Options::from_args().unwrap_or_else(|e| args::fail(e));
    if let Err(e) = std::fs::create_dir_all(&options.out) {
        args::fail(format!("argument `--out`: cannot create `{}`: {e}", options.out.display()));
    }
    // Refuse an unwritable directory before any figure prints its table.
    if let Err(e) = plot::write_atomically(&options.out.join(".write-test"), b"")
        .and_then(|()| std::fs::remove_file(options.out.join(".write-test")).map_err(|e| e.to_string()))
    {
        args::fail(format!("argument `--out`: cannot write into `{}`: {e}", options.out.display()));
    }
    let start = Instant::now();
    std::thread::scope(|scope| {
        let options = &options;
        let running: Vec<_> = FIGURES
            .iter()
            .map(|&(name, run)| {
                let handle = scope.spawn(move || {
                    let t = Instant::now();
                    let mut report = Report::default();
                    let result = run(options, &mut report);
                    (result, report, t.elapsed().as_secs_f64())
                });
                (name, handle)
            })
            .collect();
        // In the order of `FIGURES`, whichever finishes first: the output is that of a run of
        // the figures one after the other, except for the times.
        for (name, handle) in running {
            let Ok((result, report, seconds)) = handle.join() else {
                args::fail(format!("{name}: a figure's thread panicked"))
            };
            print!("{}", report.0);
            if let Err(e) = result {
                args::fail(format!("{name}: {e}"));
            }
            println!("{name}: done in {seconds:.2} s\n");
        }
    });
    println!("total wall time: {:.2} s", start.elapsed().as_secs_f64());
}
