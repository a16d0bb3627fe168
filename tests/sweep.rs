//! Deterministic sweeps: the same results, bit for bit, for any number of threads.
//!
//! Without the `rayon` feature the sweeps are sequential and these tests check their outputs,
//! element by element and in order, against independent values (the closed form of
//! tests/common/reference.rs) and chunking against one pass; with it (`cargo test --features
//! rayon --test sweep`) they also run every sweep on pools of 1, 2 and 7 threads and compare the
//! results bit for bit.

mod common;

use common::reference as r;
use pseudonoise::{
    DisplacementSensor, Gyro, Propagation, Schedule, Sinusoid, Span, Summary, residuals, sweep,
};

/// A per-cadence simulation: std of 20 000 interpolation residuals at rate cadence `c`, sensor
/// cadence 0.0031415 (incommensurate with every swept cadence, so no resonance).
fn simulated_std(c: f64) -> f64 {
    let v = Sinusoid::unit(0.4).expect("valid tone");
    let gyro = Gyro::ideal(Schedule::new(0.0, c).expect("valid schedule"));
    let sensor = DisplacementSensor::exact(Schedule::new(0.003, 0.0031415).expect("valid schedule"));
    let s = residuals(&v, &gyro, &sensor, Propagation::Interpolate, Span::first(20_000))
        .expect("valid span")
        .summary();
    s.std().expect("non-empty")
}

fn chunked(count: u64, chunk: u64) -> Summary<f64> {
    let v = Sinusoid::unit(0.1).expect("valid tone");
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.57).expect("valid schedule"));
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0311).expect("valid schedule"));
    sweep::summary_by_chunks(count, chunk, |first, len| {
        residuals(&v, &gyro, &sensor, Propagation::Extrapolate, Span::Indices { first, count: len })
            .expect("valid span")
            .summary()
    })
}

fn cadences() -> Vec<f64> {
    (1..=64).map(|i| 0.0173 * f64::from(i)).collect()
}

/// Checks `stds[i]` (the simulated std at `cadences()[i]`) against the closed form of
/// docs/theory.md as written in tests/common/reference.rs, away from the half-integer resonance
/// (near c = ½ the gyro phase drifts too slowly for 63 periods to average it): 2·10⁴ samples
/// over 63 periods, 2 % allowed for the incomplete averaging. Below c = 0.4 the closed form rises
/// strictly (0.0003 … 0.39 over the 23 cadences there), so an output out of order fails.
fn check_against_closed_form(stds: &[f64]) {
    let cs = cadences();
    assert_eq!(stds.len(), cs.len());
    let mut checked = 0;
    for (&c, &s) in cs.iter().zip(stds).filter(|&(&c, _)| c < 0.4) {
        let closed = r::variance_interpolate(c).sqrt();
        assert!((s - closed).abs() <= 0.02 * closed + 1e-9, "c = {c}: {s} vs {closed}");
        checked += 1;
    }
    assert_eq!(checked, 23);
    assert!(stds[..23].windows(2).all(|w| w[0] < w[1]), "not in input order: {stds:?}");
}

#[test]
fn map_keeps_input_order() {
    let cs = cadences();
    check_against_closed_form(&sweep::map(&cs, |&c| simulated_std(c)));
    assert!(sweep::map(&[] as &[f64], |&c| simulated_std(c)).is_empty());
}

#[test]
fn map_indexed_keeps_indices() {
    let cs = cadences();
    let out = sweep::map_indexed(cs.len(), |i| (i, simulated_std(cs[i])));
    assert!(out.iter().enumerate().all(|(pos, &(i, _))| pos == i), "indices out of place");
    check_against_closed_form(&out.iter().map(|&(_, s)| s).collect::<Vec<_>>());
    assert!(sweep::map_indexed(0, |i| i).is_empty());
}

#[test]
fn chunked_summary_covers_the_span_once() {
    let whole = chunked(100_000, 0);
    let parts = chunked(100_000, 7_777);
    assert_eq!(whole.count(), 100_000);
    assert_eq!(parts.count(), 100_000);
    // Merging is exact in exact arithmetic: only rounding separates the two (values ≤ 2).
    assert!((whole.mean().unwrap() - parts.mean().unwrap()).abs() < 1e-14);
    assert!((whole.std().unwrap() - parts.std().unwrap()).abs() < 1e-14);
    // Each chunk re-anchors the incremental evaluation at its own first sample, so single values
    // differ by rounding (< 1e-12, see residual.rs's long-span test).
    assert!((whole.min().unwrap() - parts.min().unwrap()).abs() < 1e-12);
    assert!((whole.max().unwrap() - parts.max().unwrap()).abs() < 1e-12);
    assert_eq!(chunked(0, 10).count(), 0);
}

/// The long run of `Residuals::summary_by_chunks`: gyro at cadence 0.57 (extrapolation), sensor
/// every 0.0311 periods, `count` measurements from index `first`.
fn long_run(
    first: i64,
    count: u64,
) -> pseudonoise::Residuals<f64, Sinusoid<f64>, Gyro<f64>, DisplacementSensor<f64>> {
    let v = Sinusoid::unit(0.1).expect("valid tone");
    let gyro = Gyro::ideal(Schedule::new(0.0, 0.57).expect("valid schedule"));
    let sensor = DisplacementSensor::exact(Schedule::new(0.0, 0.0311).expect("valid schedule"));
    residuals(v, gyro, sensor, Propagation::Extrapolate, Span::Indices { first, count }).expect("valid span")
}

/// `Residuals::summary_by_chunks` is, bit for bit, the chunked sweep over streams built for each
/// chunk through the public API (`sweep::summary_by_chunks` with `residuals(…, Span::Indices)`),
/// for chunk sizes that divide the span, do not, exceed it, and 0 (one chunk), from index 0 and
/// from a later index, and for a stream partly consumed by `next` (the chunks cover the rest).
#[test]
fn chunked_stream_summary_is_the_chunked_sweep() {
    for (first, count) in [(0_i64, 100_000_u64), (12_345, 54_321)] {
        for chunk in [0, 1_000, 7_777, 50_000, 1_000_000] {
            let by_sweep =
                sweep::summary_by_chunks(count, chunk, |offset, len| long_run(first + offset, len).summary());
            assert_eq!(long_run(first, count).summary_by_chunks(chunk), by_sweep, "{first} {count} {chunk}");
        }
    }
    let mut stream = long_run(0, 30_000);
    for _ in 0..1_234 {
        stream.next();
    }
    let rest = sweep::summary_by_chunks(30_000 - 1_234, 4_096, |offset, len| {
        long_run(1_234 + offset, len).summary()
    });
    assert_eq!(stream.summary_by_chunks(4_096), rest);
    let mut done = long_run(0, 1);
    done.next();
    assert_eq!(done.summary_by_chunks(10), Summary::new());
}

/// Against the one-pass summary of the same run: the chunks re-anchor the incremental evaluation
/// at their first measurements, so single values differ by rounding, at most 1e-12 of the
/// amplitude (the bound of residual.rs's long-span test); the std moves by at most the largest
/// change of one value times √(n/(n−1)) (it is Lipschitz in the values with that constant),
/// the mean by at most that change; the merges add rounding of order 1e-15 on values ≤ 2. Bound
/// asserted: 1.01e-12 + 1e-14.
#[test]
fn chunked_stream_summary_matches_one_pass() {
    for chunk in [1_000, 65_536] {
        let (whole, parts) = (long_run(0, 300_000).summary(), long_run(0, 300_000).summary_by_chunks(chunk));
        assert_eq!((parts.count(), parts.non_finite()), (300_000, 0));
        let bound = 1.01e-12 + 1e-14;
        for (a, b) in [
            (whole.mean(), parts.mean()),
            (whole.std(), parts.std()),
            (whole.min(), parts.min()),
            (whole.max(), parts.max()),
        ] {
            let (a, b) = (a.expect("non-empty"), b.expect("non-empty"));
            assert!((a - b).abs() <= bound, "chunk {chunk}: {a} vs {b}");
        }
        // The statistic itself: the extrapolation closed form at cadence 0.57 (tests/common).
        let closed = r::variance_extrapolate(0.57).sqrt();
        assert!((parts.std().expect("non-empty") / closed - 1.0).abs() < 1e-3);
    }
}

#[cfg(feature = "rayon")]
#[test]
fn identical_for_any_thread_count() {
    let cs = cadences();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
        pool.install(|| {
            let stds = sweep::map(&cs, |&c| simulated_std(c));
            let idx = sweep::map_indexed(cs.len(), |i| simulated_std(cs[i]).to_bits());
            let s = chunked(200_000, 9_999);
            let long = long_run(17, 400_003).summary_by_chunks(65_536);
            (stds, idx, s, long)
        })
    };
    let one = run(1);
    for threads in [2, 7] {
        let many = run(threads);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&one.0), bits(&many.0), "{threads} threads");
        assert_eq!(one.1, many.1, "{threads} threads");
        assert_eq!(one.2, many.2, "{threads} threads");
        assert_eq!(one.3, many.3, "{threads} threads");
    }
}
