//! Streaming statistics: count, mean, standard deviation (n−1), RMS about zero, min, max.

use crate::real::Real;

/// A streaming accumulator of sample statistics in O(1) memory.
///
/// [`Summary::push`] is Welford's update with Kahan–Babuška (Neumaier) compensation of both the
/// running mean and the running sum of squared deviations, so the rounding error of the mean and
/// variance stays at a few ulps after 10⁹ samples instead of growing with `n`. Two summaries
/// merge exactly (Chan, Golub & LeVeque's pairwise formula), which is how parallel sweeps
/// combine.
///
/// Whole sequences ([`Summary::of`], `collect`, `extend`, [`Residuals::summary`]) take a faster
/// block path with the same accuracy class: blocks of 256 values (16 in `f32`) are summed as
/// plain sums of `x − x₀` and `(x − x₀)²`, `x₀` the block's first value, and each block is folded
/// into the running state by the compensated pairwise formula: about four flops per value and
/// one division per block instead of one per value. Results agree with repeated `push` calls to
/// rounding (the relative error of the variance is bounded by about the block length times the
/// unit roundoff; see the tests of this module for the derivation), not bit for bit.
///
/// [`Residuals::summary`]: crate::Residuals::summary
///
/// Conventions (see `docs/conventions.md`): the standard deviation is about the mean with `n − 1`
/// in the denominator; the RMS is about zero, `√(Σx²/n)`.
///
/// Non-finite samples (NaN, ±∞, e.g. from a user [`Vibration`](crate::Vibration) that returns
/// NaN) are counted ([`Summary::non_finite`]) and make every statistic NaN, so that they cannot
/// pass unnoticed.
///
/// # Example
/// ```
/// use pseudonoise::Summary;
/// let s: Summary<f64> = [1.0, 2.0, 3.0, 4.0].into_iter().collect();
/// assert_eq!(s.count(), 4);
/// assert_eq!(s.mean(), Some(2.5));
/// assert!((s.std().unwrap() - (5.0_f64 / 3.0).sqrt()).abs() < 1e-15);
/// assert!((s.rms().unwrap() - 7.5_f64.sqrt()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Summary<T> {
    count: u64,
    /// How many of the `count` values were NaN or infinite.
    #[cfg_attr(feature = "serde", serde(default))]
    non_finite: u64,
    mean: T,
    mean_c: T,
    m2: T,
    m2_c: T,
    min: T,
    max: T,
}

/// The finished statistics of a non-empty sample.
///
/// # Example
/// ```
/// use pseudonoise::Summary;
/// let s: Summary<f64> = [1.0, -1.0, 1.0, -1.0].into_iter().collect();
/// let st = s.statistics().ok_or("empty")?;
/// assert_eq!((st.count, st.mean, st.min, st.max), (4, 0.0, -1.0, 1.0));
/// assert_eq!(st.rms, 1.0); // about zero, /n
/// assert!((st.std - (4.0_f64 / 3.0).sqrt()).abs() < 1e-15); // about the mean, /(n − 1)
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Statistics<T> {
    /// Number of samples.
    pub count: u64,
    /// Arithmetic mean.
    pub mean: T,
    /// Standard deviation about the mean with `n − 1` (0 for a single sample).
    pub std: T,
    /// Root mean square about zero, `√(Σx²/n)`.
    pub rms: T,
    /// Smallest sample.
    pub min: T,
    /// Largest sample.
    pub max: T,
}

/// Values per block of the block path: the plain sums of a block carry a relative error of up to
/// about the block length times the unit roundoff, kept near 3e-14 in `f64` and 1e-6 in `f32`.
pub(crate) fn block_len<T: Real>() -> u32 {
    if T::epsilon().as_f64() <= 2.3e-16 { 256 } else { 16 }
}

/// Plain sums of one block of values, shifted by the block's first value.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Block<T> {
    /// Number of values (0 for an empty block).
    pub(crate) n: u32,
    /// How many of them are NaN or infinite.
    bad: u32,
    /// The first value, `x₀`.
    shift: T,
    /// `Σ (x − x₀)`.
    s1: T,
    /// `Σ (x − x₀)²`.
    s2: T,
    min: T,
    max: T,
}

impl<T: Real> Block<T> {
    /// A block holding no value.
    #[inline]
    pub(crate) fn empty() -> Self {
        let zero = T::zero();
        Self { n: 0, bad: 0, shift: zero, s1: zero, s2: zero, min: zero, max: zero }
    }

    /// A block holding `x` alone.
    #[inline]
    pub(crate) fn start(x: T) -> Self {
        Self { n: 1, bad: u32::from(!x.finite()), shift: x, s1: T::zero(), s2: T::zero(), min: x, max: x }
    }

    /// Adds a value to a non-empty block.
    #[inline(always)]
    pub(crate) fn push(&mut self, x: T) {
        self.push_uncounted(x);
        // Branch-free: a compare and an integer add, off the sums' floating-point dependency
        // chains (a float flag such as `Σ(x − x)` would lengthen one; a call would spill the
        // block to memory).
        self.bad += u32::from(!x.finite());
    }

    /// [`Block::push`] without the count of non-finite values, for a caller that counts them
    /// another way: a non-finite value makes `s1` non-finite (the shift is finite in a block
    /// whose first value is, and `±∞` or NaN stays so under additions), so a block whose `s1`
    /// is finite after the pushes held none; otherwise the caller recounts.
    #[inline(always)]
    pub(crate) fn push_uncounted(&mut self, x: T) {
        let d = x - self.shift;
        self.s1 += d;
        self.s2 += d * d;
        if x < self.min {
            self.min = x;
        }
        if x > self.max {
            self.max = x;
        }
        self.n += 1;
    }

    /// The running `Σ (x − x₀)`: non-finite once a non-finite value was added (or the sum
    /// overflowed).
    #[inline]
    pub(crate) fn sum_is_finite(&self) -> bool {
        self.s1.finite()
    }
}

#[inline]
fn neumaier<T: Real>(sum: &mut T, comp: &mut T, x: T) {
    let t = *sum + x;
    if sum.abs() >= x.abs() {
        *comp += (*sum - t) + x;
    } else {
        *comp += (x - t) + *sum;
    }
    *sum = t;
}

impl<T: Real> Default for Summary<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> Summary<T> {
    /// An empty summary.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s = Summary::<f64>::new();
    /// assert_eq!(s.count(), 0);
    /// assert_eq!((s.mean(), s.std(), s.statistics()), (None, None, None));
    /// ```
    pub fn new() -> Self {
        Self {
            count: 0,
            non_finite: 0,
            mean: T::zero(),
            mean_c: T::zero(),
            m2: T::zero(),
            m2_c: T::zero(),
            min: T::zero(),
            max: T::zero(),
        }
    }

    /// Adds one sample.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let mut s = Summary::new();
    /// for x in [2.0_f64, 4.0, 9.0] {
    ///     s.push(x);
    /// }
    /// assert_eq!((s.count(), s.mean(), s.min(), s.max()), (3, Some(5.0), Some(2.0), Some(9.0)));
    /// ```
    #[inline]
    pub fn push(&mut self, x: T) {
        if self.count == 0 {
            self.min = x;
            self.max = x;
        } else {
            if x < self.min {
                self.min = x;
            }
            if x > self.max {
                self.max = x;
            }
        }
        self.count += 1;
        // Branch-free: a compare and an add beside the update's floating-point work.
        self.non_finite += u64::from(!x.finite());
        let n = T::of(self.count as f64);
        let mean = self.mean + self.mean_c;
        let delta = x - mean;
        neumaier(&mut self.mean, &mut self.mean_c, delta / n);
        let new_mean = self.mean + self.mean_c;
        neumaier(&mut self.m2, &mut self.m2_c, delta * (x - new_mean));
    }

    /// The summary of every value of `values`, by the block path (see [`Summary`]): several times
    /// faster than a `push` per value, accurate to rounding.
    ///
    /// Drives the iterator with `fold`, so an iterator that implements `fold` better than
    /// `next` (such as [`Residuals`](crate::Residuals)) runs at its full speed.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// // 10⁴ values alternating between 10⁸ and the float next to 10⁸ + 10⁻³: a large offset
    /// // with a tiny spread costs no digits of the variance.
    /// let (lo, hi) = (1e8_f64, 1e8 + 1e-3);
    /// let s = Summary::of((0..10_000).map(|i| if i % 2 == 0 { lo } else { hi }));
    /// assert_eq!(s.count(), 10_000);
    /// // Exact: half the values at each end, so Σ(x − mean)² = n·(d/2)², d = hi − lo exactly.
    /// let d = hi - lo;
    /// let exact = 10_000.0 * (d / 2.0) * (d / 2.0) / 9_999.0;
    /// assert!((s.variance().unwrap() / exact - 1.0).abs() < 1e-12);
    /// assert_eq!((s.min(), s.max()), (Some(lo), Some(hi)));
    /// ```
    pub fn of<I: IntoIterator<Item = T>>(values: I) -> Self {
        let mut s = Self::new();
        s.extend(values);
        s
    }

    /// Folds a block of plain shifted sums into the running state: Chan, Golub & LeVeque's
    /// pairwise update with the difference of the means taken without rounding the running mean
    /// first, and both running sums Neumaier-compensated as in [`Summary::push`]. By value, out
    /// of line: the caller's state stays in registers (a `&mut` to it would keep it in memory).
    #[inline(never)]
    pub(crate) fn with_block(mut self, b: Block<T>) -> Self {
        if b.n == 0 {
            return self;
        }
        self.non_finite += u64::from(b.bad);
        let nb = T::of(f64::from(b.n));
        // The block's mean minus its shift, and its sum of squared deviations from its mean.
        let offset = b.s1 / nb;
        // Clamp rounding below zero, but let an overflow show as NaN/∞ (as `Summary::m2` does).
        let m2b = b.s2 - b.s1 * offset;
        let m2b = if m2b < T::zero() { T::zero() } else { m2b };
        if self.count == 0 {
            self.mean = b.shift;
            self.mean_c = T::zero();
            neumaier(&mut self.mean, &mut self.mean_c, offset);
            self.m2 = m2b;
            self.m2_c = T::zero();
            self.min = b.min;
            self.max = b.max;
            self.count = u64::from(b.n);
            return self;
        }
        let na = T::of(self.count as f64);
        let n = na + nb;
        // δ = block mean − running mean = (x₀ − mean − mean_c) + offset, with x₀ − mean exact.
        let (t, e) = crate::time::two_sum(b.shift, -self.mean);
        let delta = t + ((e - self.mean_c) + offset);
        neumaier(&mut self.mean, &mut self.mean_c, delta * (nb / n));
        neumaier(&mut self.m2, &mut self.m2_c, m2b + delta * delta * (na * nb / n));
        self.count += u64::from(b.n);
        if b.min < self.min {
            self.min = b.min;
        }
        if b.max > self.max {
            self.max = b.max;
        }
        self
    }

    /// Combines another summary into this one, as if its samples had been pushed here.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// // Two halves of a record summarised apart (e.g. on two threads), then combined.
    /// let xs: Vec<f64> = (0..1000).map(|i| (0.37 * i as f64).sin()).collect();
    /// let all: Summary<f64> = xs.iter().copied().collect();
    /// let mut a: Summary<f64> = xs[..300].iter().copied().collect();
    /// a.merge(&xs[300..].iter().copied().collect());
    /// assert_eq!((a.count(), a.min(), a.max()), (all.count(), all.min(), all.max()));
    /// let (sa, s) = (a.std().unwrap_or(0.0), all.std().unwrap_or(1.0));
    /// assert!((sa - s).abs() < 1e-14); // the same statistics to rounding
    /// ```
    pub fn merge(&mut self, other: &Self) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let na = T::of(self.count as f64);
        let nb = T::of(other.count as f64);
        let n = na + nb;
        let ma = self.mean + self.mean_c;
        let mb = other.mean + other.mean_c;
        let delta = mb - ma;
        let m2 = (self.m2 + self.m2_c) + (other.m2 + other.m2_c) + delta * delta * na * nb / n;
        let mean = ma + delta * nb / n;
        self.count += other.count;
        self.non_finite += other.non_finite;
        self.mean = mean;
        self.mean_c = T::zero();
        self.m2 = m2;
        self.m2_c = T::zero();
        if other.min < self.min {
            self.min = other.min;
        }
        if other.max > self.max {
            self.max = other.max;
        }
    }

    /// Number of samples.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s: Summary<f64> = (0..25).map(f64::from).collect();
    /// assert_eq!(s.count(), 25);
    /// ```
    #[inline]
    pub fn count(&self) -> u64 {
        self.count
    }

    /// How many of the samples were NaN or infinite (0 for finite data).
    ///
    /// A non-finite sample makes every statistic of the summary NaN ([`mean`](Self::mean),
    /// [`variance`](Self::variance), [`std`](Self::std), [`rms`](Self::rms), [`min`](Self::min),
    /// [`max`](Self::max), [`statistics`](Self::statistics)): none of them describes the data
    /// then, and this count says why. It is kept by [`push`](Self::push), the block path and
    /// [`merge`](Self::merge) alike, at the cost of one compare and one integer add per value.
    /// (A statistic can also overflow to ±∞ or NaN from finite samples beyond about `√MAX`;
    /// this count is 0 then.)
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s: Summary<f64> = [1.0, f64::NAN, 3.0, f64::INFINITY].into_iter().collect();
    /// assert_eq!((s.count(), s.non_finite()), (4, 2));
    /// assert!(s.mean().is_some_and(f64::is_nan) && s.std().is_some_and(f64::is_nan));
    /// let clean: Summary<f64> = [1.0, 3.0].into_iter().collect();
    /// assert_eq!((clean.non_finite(), clean.mean()), (0, Some(2.0)));
    /// ```
    #[inline]
    pub fn non_finite(&self) -> u64 {
        self.non_finite
    }

    /// `NaN` once a non-finite sample was pushed, `x` otherwise.
    #[inline]
    fn reported(&self, x: T) -> T {
        if self.non_finite > 0 { T::zero() / T::zero() } else { x }
    }

    /// Mean, `None` when empty (NaN after a non-finite sample: see [`non_finite`](Self::non_finite)).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// // 10⁹ + {0, 1, 2, 3}: the mean keeps the 1.5 although the values are large.
    /// let s: Summary<f64> = (0..1000).map(|i| 1e9 + (i % 4) as f64).collect();
    /// assert!((s.mean().unwrap_or(0.0) - (1e9 + 1.5)).abs() < 1e-6); // a few ulps of 1e9
    /// assert_eq!(Summary::<f64>::new().mean(), None);
    /// ```
    pub fn mean(&self) -> Option<T> {
        (self.count > 0).then(|| self.reported(self.mean + self.mean_c))
    }

    /// Sum of squared deviations from the mean.
    fn m2(&self) -> T {
        // Clamp rounding below zero, but let an overflow (samples beyond ~√MAX) show as NaN/∞
        // instead of a silent 0.
        let m2 = self.m2 + self.m2_c;
        if m2 < T::zero() { T::zero() } else { m2 }
    }

    /// Variance about the mean with `n − 1`, `None` with fewer than two samples (NaN after a
    /// non-finite sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s: Summary<f64> = [1.0, 2.0, 3.0, 4.0].into_iter().collect();
    /// // Squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5, over n − 1 = 3.
    /// assert!((s.variance().unwrap_or(0.0) - 5.0 / 3.0).abs() < 1e-15);
    /// assert_eq!([1.0_f64].into_iter().collect::<Summary<f64>>().variance(), None);
    /// ```
    pub fn variance(&self) -> Option<T> {
        (self.count > 1).then(|| self.reported(self.m2() / T::of((self.count - 1) as f64)))
    }

    /// Standard deviation about the mean with `n − 1`, `None` with fewer than two samples (NaN
    /// after a non-finite sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// // 10⁹ + {0, 1, 2, 3}, each 250 times: variance 1.25·1000/999, where Σx² − n·mean² would
    /// // cancel every digit.
    /// let s: Summary<f64> = (0..1000).map(|i| 1e9 + (i % 4) as f64).collect();
    /// let exact = (1.25_f64 * 1000.0 / 999.0).sqrt();
    /// assert!((s.std().unwrap_or(0.0) - exact).abs() < 1e-9);
    /// ```
    pub fn std(&self) -> Option<T> {
        self.variance().map(|v| v.sqrt())
    }

    /// Root mean square about zero, `None` when empty (NaN after a non-finite sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// // RMS about zero: a constant offset counts (unlike the std).
    /// let s: Summary<f64> = [3.0, 3.0, 3.0].into_iter().collect();
    /// assert_eq!(s.rms(), Some(3.0));
    /// assert_eq!(s.std(), Some(0.0));
    /// ```
    pub fn rms(&self) -> Option<T> {
        self.mean().map(|m| {
            let n = T::of(self.count as f64);
            (self.m2() / n + m * m).sqrt()
        })
    }

    /// Smallest sample, `None` when empty (NaN after a non-finite sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s: Summary<f64> = [0.5, -2.0, 7.0].into_iter().collect();
    /// assert_eq!(s.min(), Some(-2.0));
    /// assert_eq!(Summary::<f64>::new().min(), None);
    /// ```
    pub fn min(&self) -> Option<T> {
        (self.count > 0).then(|| self.reported(self.min))
    }

    /// Largest sample, `None` when empty (NaN after a non-finite sample).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let s: Summary<f64> = [0.5, -2.0, 7.0].into_iter().collect();
    /// assert_eq!(s.max(), Some(7.0));
    /// assert_eq!(Summary::<f64>::new().max(), None);
    /// ```
    pub fn max(&self) -> Option<T> {
        (self.count > 0).then(|| self.reported(self.max))
    }

    /// All statistics at once, `None` when empty (the std of a single sample is reported as 0, or
    /// NaN when that sample is not finite).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Summary;
    /// let one: Summary<f64> = [2.0].into_iter().collect();
    /// let st = one.statistics().ok_or("empty")?;
    /// assert_eq!((st.count, st.mean, st.std, st.rms), (1, 2.0, 0.0, 2.0)); // std of one sample: 0
    /// assert_eq!(Summary::<f64>::new().statistics(), None);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn statistics(&self) -> Option<Statistics<T>> {
        Some(Statistics {
            count: self.count,
            mean: self.mean()?,
            // One sample has no spread (0), unless it is non-finite: then the std is NaN like
            // every other statistic.
            std: self
                .std()
                .unwrap_or_else(|| if self.non_finite() > 0 { T::of(f64::NAN) } else { T::zero() }),
            rms: self.rms()?,
            min: self.min()?,
            max: self.max()?,
        })
    }
}

/// By the block path (see [`Summary`]), driving the iterator with `fold`.
impl<T: Real> Extend<T> for Summary<T> {
    fn extend<I: IntoIterator<Item = T>>(&mut self, iter: I) {
        let empty = Block::empty();
        let len = block_len::<T>();
        // Only the block is the fold's state (it stays in registers); the summary is touched once
        // per block.
        let mut summary = *self;
        let last = iter.into_iter().fold(empty, |mut block, x| {
            // One test for both "no block yet" (n = 0 wraps to u32::MAX) and "block full".
            if block.n.wrapping_sub(1) >= len - 1 {
                summary = summary.with_block(block);
                Block::start(x)
            } else {
                block.push(x);
                block
            }
        });
        *self = summary.with_block(last);
    }
}

/// By the block path (see [`Summary`]), as [`Summary::of`].
impl<T: Real> FromIterator<T> for Summary<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        Self::of(iter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_and_single() {
        let s = Summary::<f64>::new();
        assert_eq!(s.mean(), None);
        assert_eq!(s.std(), None);
        assert_eq!(s.statistics(), None);
        let s: Summary<f64> = [2.0].into_iter().collect();
        assert_eq!(s.std(), None);
        assert_eq!(s.statistics().unwrap().std, 0.0);
        assert_eq!(s.rms(), Some(2.0));
    }

    #[test]
    fn large_offset_does_not_cancel() {
        // Samples 1e9 + {0, 1, 2, ...}: a naive Σx² − n·mean² loses every digit in f64.
        let s: Summary<f64> = (0..1000).map(|i| 1.0e9 + (i % 4) as f64).collect();
        // Exact: values 0..3 each 250 times, variance about the mean = 1.25·1000/999.
        let exact = (1.25_f64 * 1000.0 / 999.0).sqrt();
        assert!((s.std().unwrap() - exact).abs() < 1e-9, "{}", s.std().unwrap());
    }

    #[test]
    fn merge_equals_sequential() {
        let xs: Vec<f64> = (0..1001).map(|i| ((i * 37) % 101) as f64 * 0.37 - 3.0).collect();
        let all: Summary<f64> = xs.iter().copied().collect();
        let mut a: Summary<f64> = xs[..400].iter().copied().collect();
        let b: Summary<f64> = xs[400..].iter().copied().collect();
        a.merge(&b);
        assert_eq!(a.count(), all.count());
        assert!((a.mean().unwrap() - all.mean().unwrap()).abs() < 1e-13);
        assert!((a.std().unwrap() - all.std().unwrap()).abs() < 1e-13);
        assert_eq!(a.min(), all.min());
        assert_eq!(a.max(), all.max());
    }

    /// A reproducible stream of integers uniform in `[−q, q]` (xorshift64*).
    fn uniform_ints(n: usize, q: i64, seed: u64) -> impl Iterator<Item = i64> {
        let mut state = seed;
        (0..n).map(move |_| {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let r = state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            (r % (2 * q as u64 + 1)) as i64 - q
        })
    }

    /// Exact reference statistics of values `base + k·scale` for integers `k` (`scale` a power of
    /// two, so every value and the sums below are exact): mean `base + Σk/n·scale` and variance
    /// `(nΣk² − (Σk)²)/(n(n−1))·scale²`, both sums in `i128`, rounded a few times at the end
    /// (variance: relative error ≤ 3 ulps; mean: ≤ 1 ulp of `base` plus 2 of the rest).
    fn exact_reference(ks: &[i128], base: f64, scale: f64) -> (f64, f64) {
        let n = ks.len() as i128;
        let s1: i128 = ks.iter().sum();
        let s2: i128 = ks.iter().map(|k| k * k).sum();
        let num = n * s2 - s1 * s1;
        let mean = base + (s1 as f64 / n as f64) * scale;
        let var = num as f64 / (n as f64 * (n - 1) as f64) * scale * scale;
        (mean, var)
    }

    /// Unit roundoff of `f64`.
    const U: f64 = f64::EPSILON / 2.0;

    /// Worst-case relative error of the block path's variance for data whose block first values lie
    /// within `z` block standard deviations of the block means. In a block of `B` values with
    /// exact shifted values `d = x − x₀` (both tests' values share a binade with `x₀`, or their
    /// difference fits the significand), the plain sums carry errors `|δs1| ≤ B·u·Σ|d|` and
    /// `|δs2| ≤ (B+1)·u·Σd²`; in `M2_b = s2 − s1·(s1/n)` the first-order error is
    /// `|δs2| + 2|s1/n|·|δs1| ≤ (3B+1)·u·Σd²` (Cauchy–Schwarz: `|s1/n|·Σ|d| ≤ Σd²`), plus one rounding,
    /// and `Σd² = M2_b·(1 + z²·n/(n−1))`. The compensated merges add O(u) relative.
    fn block_bound(z: f64) -> f64 {
        let b = f64::from(block_len::<f64>());
        (3.0 * b + 2.0) * U * (1.0 + z * z * 1.01) + 16.0 * U
    }

    /// Mean 10⁸, standard deviation 10⁻³ (integers up to ±116 235 on the 2⁻²⁶ grid, the ulp of
    /// 10⁸: uniform, σ = 116 235·2⁻²⁶/√3 ≈ 1.0e-3), 10⁷ values, against the exact integer
    /// reference. Block first values lie within √3 σ (z² ≤ 3) of a block mean up to the
    /// block's sampling spread, so the variance must be within `block_bound(2)` relative; the
    /// mean within one ulp of 10⁸ plus the block sums' error `B·u·max|d|`.
    #[test]
    fn block_path_large_offset_tiny_variance() {
        let scale = (2.0_f64).powi(-26);
        let ks: Vec<i128> = uniform_ints(10_000_000, 116_235, 7).map(i128::from).collect();
        let (mean, var) = exact_reference(&ks, 1e8, scale);
        // 10⁸ + k·2⁻²⁶ is exact: 10⁸ is a multiple of 2⁻²⁶ and the sum stays in [2²⁶, 2²⁷).
        let value = |k: i128| 1e8 + k as f64 * scale;
        let s = Summary::of(ks.iter().map(|&k| value(k)));
        assert_eq!(s.count(), 10_000_000);
        let rel = (s.variance().unwrap() / var - 1.0).abs();
        assert!(rel <= block_bound(2.0), "variance relative error {rel:e}");
        let d_max = 2.0 * 116_235.0 * scale;
        let mean_err = (s.mean().unwrap() - mean).abs();
        assert!(mean_err <= 2.0 * U * 1e8 + 256.0 * U * d_max, "mean error {mean_err:e}");
        // The per-value Welford path, against the same reference. Its deviation from the running
        // mean is formed from the mean rounded to one float (error ≤ ulp(10⁸)/2 ≈ 7e-9, 7e-6 σ),
        // a random error per value that averages down to ~7e-6/√n relative; allowed 1e-7.
        let mut w = Summary::new();
        for &k in &ks {
            w.push(value(k));
        }
        assert!((w.variance().unwrap() / var - 1.0).abs() < 1e-7);
        assert_eq!((s.min(), s.max()), (w.min(), w.max()));
    }

    /// Alternating signs, `±(1 + k·2⁻⁴⁰)`: mean near 0, std near 1, where naive sums cancel.
    /// `x − x₀` is either `(k − k₀)·2⁻⁴⁰` or `−(2 + (k + k₀)·2⁻⁴⁰)`, exact in 53 bits. Half the
    /// shifted values are ≈ −2 or ≈ +2 from x₀ = ±1: z = 1, so `block_bound(1)` relative for the
    /// variance and `B·u·2` absolute for the mean.
    #[test]
    fn block_path_alternating_signs() {
        let one = 1_i128 << 40;
        let scale = (2.0_f64).powi(-40);
        let ks: Vec<i128> = uniform_ints(1_000_001, 1 << 20, 11)
            .enumerate()
            .map(|(i, k)| if i % 2 == 0 { one + i128::from(k) } else { -(one + i128::from(k)) })
            .collect();
        let (mean, var) = exact_reference(&ks, 0.0, scale);
        let s: Summary<f64> = ks.iter().map(|&k| k as f64 * scale).collect();
        let rel = (s.variance().unwrap() / var - 1.0).abs();
        assert!(rel <= block_bound(1.0), "variance relative error {rel:e}");
        assert!((s.mean().unwrap() - mean).abs() <= 256.0 * U * 2.1, "{} vs {mean}", s.mean().unwrap());
        let rms = (s.rms().unwrap() - (var * 1_000_000.0 / 1_000_001.0 + mean * mean).sqrt()).abs();
        assert!(rms <= block_bound(1.0));
    }

    /// An outlier as a block's first value costs `1 + z²` in the variance's bound (z = 10⁴ σ
    /// here: 1e8 ⋅ u·3B ≈ 2.6e-6 worst case) but never the sign of the variance or the min/max.
    /// Values 1e6 followed by 10⁵ integers uniform in ±1000: exact reference as above.
    #[test]
    fn block_path_outlier_first() {
        let mut ks: Vec<i128> = vec![1_000_000];
        ks.extend(uniform_ints(100_000, 1000, 3).map(i128::from));
        let (mean, var) = exact_reference(&ks, 0.0, 1.0);
        let s = Summary::of(ks.iter().map(|&k| k as f64));
        let rel = (s.variance().unwrap() / var - 1.0).abs();
        assert!(rel <= block_bound(1e4 / 256.0), "variance relative error {rel:e}");
        assert!((s.mean().unwrap() - mean).abs() < 1e-9);
        assert_eq!(s.max(), Some(1e6));
    }

    /// `extend` on a non-empty summary, partial blocks, and lengths around the block size give the
    /// same statistics as Welford pushes (to the rounding of a few blocks: 1e-14 relative on data
    /// of unit spread), with identical count, min and max.
    #[test]
    fn block_path_matches_push() {
        for n in [1_usize, 2, 255, 256, 257, 512, 1000] {
            let xs: Vec<f64> =
                uniform_ints(n, 1 << 30, n as u64).map(|k| k as f64 / (1 << 30) as f64 + 3.0).collect();
            let mut pushed = Summary::new();
            xs.iter().for_each(|&x| pushed.push(x));
            let mut blocked = Summary::new();
            blocked.push(xs[0]);
            blocked.extend(xs[1..].iter().copied());
            for s in [blocked, Summary::of(xs.iter().copied())] {
                assert_eq!((s.count(), s.min(), s.max()), (pushed.count(), pushed.min(), pushed.max()));
                assert!((s.mean().unwrap() - pushed.mean().unwrap()).abs() < 1e-14 * 3.0);
                if n > 1 {
                    assert!(
                        (s.variance().unwrap() / pushed.variance().unwrap() - 1.0).abs() < 1e-13,
                        "n = {n}"
                    );
                }
            }
        }
        assert_eq!(Summary::<f64>::of(core::iter::empty()), Summary::new());
    }

    /// `f32` uses 16-value blocks: bound `(3·16+2)·u₃₂·(1 + z²)` with z² ≤ 3 for uniform data,
    /// ≈ 1.2e-5, against the exact reference of values `k·2⁻¹⁰` (exact in `f32` for |k| < 2²⁴).
    #[test]
    fn block_path_f32() {
        let ks: Vec<i128> = uniform_ints(100_000, 4000, 5).map(|k| i128::from(k) + 20_000).collect();
        let scale = 1.0 / 1024.0;
        let (mean, var) = exact_reference(&ks, 0.0, scale);
        let s = Summary::<f32>::of(ks.iter().map(|&k| k as f32 * scale as f32));
        let bound = 50.0 * f64::from(f32::EPSILON) / 2.0 * 4.04 + 16.0 * f64::from(f32::EPSILON);
        let rel = (f64::from(s.variance().unwrap()) / var - 1.0).abs();
        assert!(rel <= bound, "{rel:e} > {bound:e}");
        assert!((f64::from(s.mean().unwrap()) - mean).abs() <= mean * f64::from(f32::EPSILON) * 20.0);
    }
}
