//! Deterministic sweeps over cadences, phases or any other parameter list, parallel with the
//! `rayon` feature.
//!
//! Every function here returns the same values, bit for bit, whatever the number of threads
//! (including the sequential build without `rayon`): each input is evaluated by its own call of
//! the user's function, results are stored in input order, and reductions merge per-chunk
//! results in chunk order with chunk boundaries fixed by the caller, never by the scheduler.
//! The user's function must itself be deterministic (a pure function of its argument), which
//! every simulation in this crate is: noise is counter-based, keyed by seed and sample index.
//!
//! With the `rayon` feature the work runs on rayon's current thread pool (the global one, or the
//! pool of an enclosing `rayon::ThreadPool::install`); without it, on the calling thread.

use crate::real::Real;
use crate::stats::Summary;
use alloc::vec::Vec;

/// `f` applied to every input, results in input order.
///
/// # Example
/// ```
/// use pseudonoise::{analytic::incommensurate_std, Propagation};
/// let cadences: Vec<f64> = (1..=100).map(|i| 0.01 * i as f64).collect();
/// let stds = pseudonoise::sweep::map(&cadences, |&c| incommensurate_std(c, Propagation::Interpolate));
/// assert_eq!(stds.len(), 100);
/// assert!((stds[99].as_ref().unwrap() - 1.0).abs() < 1e-12); // c = 1: std = A
/// ```
pub fn map<I, O, F>(inputs: &[I], f: F) -> Vec<O>
where
    I: Sync,
    O: Send,
    F: Fn(&I) -> O + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        inputs.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        inputs.iter().map(f).collect()
    }
}

/// `f(i)` for `i = 0 … n−1`, results in index order (a sweep over a computed grid without
/// materialising the grid).
///
/// # Example
/// ```
/// use pseudonoise::{Propagation, analytic::incommensurate_std};
/// // Figure 5's interpolation curve on 1000 cadences c = (i + 1)/100, without building the grid.
/// let stds = pseudonoise::sweep::map_indexed(1000, |i| {
///     incommensurate_std((i + 1) as f64 / 100.0, Propagation::Interpolate)
/// });
/// assert_eq!(stds.len(), 1000);
/// // c = 1 (i = 99) and c = 2 (i = 199): std = the amplitude.
/// assert!((stds[99].clone()? - 1.0).abs() < 1e-12);
/// assert!((stds[199].clone()? - 1.0).abs() < 1e-12);
/// # Ok::<(), pseudonoise::analytic::AnalyticError>(())
/// ```
pub fn map_indexed<O, F>(n: usize, f: F) -> Vec<O>
where
    O: Send,
    F: Fn(usize) -> O + Sync + Send,
{
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        (0..n).map(f).collect()
    }
}

/// Statistics of one long stream split into chunks: `f(first, len)` summarises the `len`
/// samples starting at sample `first` (for a residual stream, `Span::Indices { first, count:
/// len }`), for consecutive chunks of `chunk` samples covering `0 … count−1` (the last chunk may
/// be shorter). Chunk summaries are merged in chunk order with [`Summary::merge`], so the result
/// depends on `chunk` (at the rounding level) but not on the number of threads.
///
/// `chunk = 0` is treated as one chunk of `count` samples; `count = 0` gives an empty summary.
///
/// # Example
/// ```
/// use pseudonoise::*;
/// let v = Sinusoid::unit(0.0_f64)?;
/// let gyro = Gyro::ideal(Schedule::new(0.0, 0.3)?);
/// let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0731)?);
/// let s = sweep::summary_by_chunks(200_000, 50_000, |first, count| {
///     residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::Indices { first, count })
///         .map(|r| r.summary())
///         .unwrap_or_default()
/// });
/// assert_eq!(s.count(), 200_000);
/// assert!((s.std().unwrap() - 0.2121).abs() < 1e-3); // closed form, docs/theory.md
/// # Ok::<(), pseudonoise::Error>(())
/// ```
pub fn summary_by_chunks<T, F>(count: u64, chunk: u64, f: F) -> Summary<T>
where
    T: Real + Send,
    F: Fn(i64, u64) -> Summary<T> + Sync + Send,
{
    if count == 0 {
        return Summary::new();
    }
    let chunk = if chunk == 0 { count } else { chunk.min(count) };
    let chunks = count.div_ceil(chunk);
    let Ok(n) = usize::try_from(chunks) else {
        // More chunks than addressable memory: a single sequential pass is the only option.
        return f(0, count);
    };
    let parts = map_indexed(n, |i| {
        let first = i as u64 * chunk;
        let len = chunk.min(count - first);
        // first < count ≤ u64::MAX; spans start at i64 indices.
        f(i64::try_from(first).unwrap_or(i64::MAX), len)
    });
    let mut total = Summary::new();
    for part in &parts {
        total.merge(part);
    }
    total
}
