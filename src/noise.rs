//! Counter-based white noise: the `k`-th draw of a seeded stream is a pure function of
//! `(seed, stream, k)`.
//!
//! Sensors are immutable (`&self`) and sampled in any order (interpolation needs the gyro sample
//! after a measurement before the one after that; sweeps run in parallel), so their noise cannot
//! come from a stateful generator. Each draw hashes its key with the SplitMix64 finaliser
//! (Steele, Lea & Flood 2014, the seeding generator of Java's `SplittableRandom`), turns two
//! hashes into two uniform variates with 53 random bits, and applies the Box–Muller transform.

use crate::real::Real;

/// SplitMix64's output function: a bijective 64-bit mixer with full avalanche.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Uniform in `(0, 1]` from the top 53 bits of a hash (never 0, so `ln` is finite).
#[inline]
fn unit_open0(h: u64) -> f64 {
    ((h >> 11) as f64 + 1.0) * (1.0 / 9_007_199_254_740_992.0)
}

/// A standard normal variate, the `index`-th of stream `stream` under `seed`.
#[inline]
pub(crate) fn standard_normal<T: Real>(seed: u64, stream: u64, index: i64) -> T {
    let key = mix(seed ^ mix(stream.wrapping_mul(0xD6E8_FEB8_6659_FD93))) ^ (index as u64);
    let h1 = mix(key);
    let h2 = mix(h1 ^ 0x5851_F42D_4C95_7F2D);
    let u1 = T::of(unit_open0(h1));
    let u2 = T::of(unit_open0(h2));
    (T::of(-2.0) * u1.ln()).sqrt() * (T::two_pi() * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_the_normal_stream() {
        // 200 000 draws: the sample mean has standard error 1/sqrt(2e5) = 2.2e-3 and the sample
        // variance about 3.2e-3; allow five standard errors.
        let n = 200_000;
        let (mut s, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let x: f64 = standard_normal(42, 7, k);
            s += x;
            s2 += x * x;
            s4 += x * x * x * x;
        }
        let n = n as f64;
        assert!((s / n).abs() < 5.0 * 2.3e-3);
        assert!((s2 / n - 1.0).abs() < 5.0 * 3.2e-3);
        // Kurtosis 3 of the normal: se of the 4th moment ≈ sqrt(96/n) = 0.022.
        assert!((s4 / n - 3.0).abs() < 5.0 * 0.022);
    }

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: f64 = standard_normal(1, 0, 5);
        let b: f64 = standard_normal(1, 0, 5);
        let c: f64 = standard_normal(1, 1, 5);
        let d: f64 = standard_normal(2, 0, 5);
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
    }

    #[test]
    fn neighbouring_draws_are_uncorrelated() {
        // Lag-1 correlation of 100 000 draws: standard error 1/sqrt(n) ≈ 3.2e-3.
        let n = 100_000;
        let mut c = 0.0;
        let mut prev: f64 = standard_normal(9, 3, 0);
        for k in 1..n {
            let x: f64 = standard_normal(9, 3, k);
            c += x * prev;
            prev = x;
        }
        assert!((c / n as f64).abs() < 5.0 * 3.2e-3);
    }
}
