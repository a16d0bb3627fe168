//! Compensated time tags.
//!
//! A spacecraft clock runs for days while the vibration completes millions of cycles; a plain
//! float time `t` then carries a rounding error of `ulp(t)/2`, and the product `f·t` another, which
//! after 10⁹ samples costs several digits of the vibration phase. [`Time`] stores a time as an
//! unevaluated sum `hi + lo` (a "double-word" number), built with error-free transformations, so
//! that grid times `start + k·interval` and the phase `frac(f·t)` are exact to about one ulp of
//! the *phase* rather than of the time.

use crate::real::Real;

/// A time in seconds, held as the unevaluated sum `hi + lo` with `|lo| ≤ ulp(hi)/2`.
///
/// Most users never build one by hand: schedules produce them. `Time::new(t)` wraps a plain
/// float exactly.
///
/// # Example
/// ```
/// use pseudonoise::Time;
/// let t = Time::on_grid(0.25_f64, 0.1, 1_000_000_000);
/// // 0.25 + 1e9·0.1 is not representable; the compensated sum keeps the lost part.
/// assert_eq!(t.value(), 0.25 + 0.1 * 1e9);
/// assert!(t.lo() != 0.0);
/// ```
///
/// # Order
/// Times compare by value (`PartialOrd`): lexicographically by `(hi, lo)`, which for the
/// normalized pairs every constructor produces (`hi` is the float nearest `hi + lo`) is exactly
/// the order of the sums, down to the trailing part. The order is total on every time that is
/// not NaN (±∞ included: schedule tags beyond the float range saturate there); only a time built
/// from NaN by [`Time::new`] is unordered (`partial_cmp` gives `None`, every comparison `false`).
///
/// ```
/// use pseudonoise::Time;
/// let a = Time::new(1.0_f64);
/// let b = a.offset(1e-20); // later by less than any f64 step near 1
/// assert!(a < b && b > a && a.value() == b.value());
/// assert!(Time::new(f64::NEG_INFINITY) < a && a < Time::new(f64::INFINITY));
/// let nan = Time::new(f64::NAN);
/// assert_eq!(nan.partial_cmp(&a), None);
/// assert_eq!([nan < a, nan > a, nan <= a, nan >= a], [false; 4]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_impls::TimeRepr<T>"))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: crate::Real + serde::Deserialize<'de>")))]
pub struct Time<T> {
    hi: T,
    lo: T,
}

/// Error-free sum: `a + b = s + e` exactly (Knuth's TwoSum).
#[inline]
pub(crate) fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    // Near the overflow threshold `s − a` can round to ±∞ although `s` is finite: the error term
    // is then lost (0) rather than NaN.
    (s, if e.finite() { e } else { T::zero() })
}

/// Dekker's splitting constant `2^⌈p/2⌉ + 1` for a `p`-bit significand (`2^27 + 1` for `f64`,
/// `2^12 + 1` for `f32`), read off the type's epsilon `2^(1−p)` exactly (no libm needed).
#[inline]
fn split_factor<T: Real>() -> T {
    let exponent = ((T::epsilon().as_f64().to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let bits = 1 - exponent;
    let half = (bits + 1) / 2;
    T::of(f64::from_bits(((half + 1023) as u64) << 52) + 1.0)
}

/// Error-free product: `a · b = p + e` exactly (Dekker's TwoProduct, no FMA required).
///
/// Falls back to `(a·b, 0)` when the splitting or the partial products would overflow.
#[inline]
pub(crate) fn two_prod<T: Real>(a: T, b: T) -> (T, T) {
    let p = a * b;
    let split = split_factor::<T>();
    let ca = split * a;
    let cb = split * b;
    if !(ca.finite() && cb.finite() && p.finite()) {
        return (p, T::zero());
    }
    let a_hi = ca - (ca - a);
    let a_lo = a - a_hi;
    let b_hi = cb - (cb - b);
    let b_lo = b - b_hi;
    let e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo;
    // `a_hi · b_hi` can exceed the float range when `p` is just below it.
    (p, if e.finite() { e } else { T::zero() })
}

impl<T: Real> Time<T> {
    /// Wraps a plain time in seconds (exact).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// let t = Time::new(1.5_f64);
    /// assert_eq!((t.hi(), t.lo(), t.value()), (1.5, 0.0, 1.5));
    /// ```
    #[inline]
    pub fn new(t: T) -> Self {
        Self { hi: t, lo: T::zero() }
    }

    /// The grid time `start + index · interval`, rounded once instead of twice.
    ///
    /// `index` is used exactly for every `i64`: beyond `2^53` (`f64`) or `2^24` (`f32`), where it
    /// does not convert to `T` exactly, the remainder is added as further error-free products, so
    /// consecutive indices always give distinct, ordered times.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // Samples 10⁹ and 10⁹ + 1 of a 10 Hz clock started at 0.25 s, about 10⁸ s in.
    /// let t = Time::on_grid(0.25_f64, 0.1, 1_000_000_000);
    /// let next = Time::on_grid(0.25_f64, 0.1, 1_000_000_001);
    /// // They are one interval apart to within rounding of the interval itself...
    /// assert!((next.since(t) - 0.1).abs() < 1e-15);
    /// // ...while plain floats near 1e8 s are 2⁻²⁶ s ≈ 1.5e-8 s apart, and 0.1 s is no multiple of it.
    /// let naive: f64 = (0.25 + 0.1 * 1_000_000_001.0) - (0.25 + 0.1 * 1e9);
    /// assert!((naive - 0.1).abs() > 1e-9);
    /// ```
    #[inline]
    pub fn on_grid(start: T, interval: T, index: i64) -> Self {
        let t = Self::on_grid_exact_index(start, interval, index);
        // Indices below 2^24 convert exactly to any float type: the common, fast case.
        if index.unsigned_abs() < 1 << 24 || !t.hi.finite() {
            return t;
        }
        Self::index_remainder(t, interval, index, T::of(index as f64))
    }

    /// [`Time::on_grid`] for an `index` that converts to `T` exactly (`|index| < 2/ε`): no
    /// remainder to add. For the residual streams' per-sample loops, which check the span's
    /// indices once.
    #[inline(always)]
    pub(crate) fn on_grid_exact_index(start: T, interval: T, index: i64) -> Self {
        let k = T::of(index as f64);
        let (p, ep) = two_prod(interval, k);
        let (s, es) = two_sum(start, p);
        if !s.finite() {
            if !p.finite() && start.finite() && interval.finite() {
                // `k·interval` overflowed although `start` may bring the sum back into range.
                return Self::on_grid_halved(start, interval, k);
            }
            // Beyond the float range the time is ±∞ (the error terms would be ∞ − ∞ = NaN).
            return Self::new(s);
        }
        Self::normalized(s, es + ep)
    }

    /// [`Time::on_grid_exact_index`] for an index whose plain sum `start + index·interval` is
    /// known to be finite (a run of the residual streams checks both ends once: the sum is
    /// monotone in the index). Straight-line arithmetic without the overflow branch, so that a
    /// loop whose consumer ignores the time drops its computation entirely.
    #[inline(always)]
    pub(crate) fn on_grid_in_range(start: T, interval: T, index: i64) -> Self {
        let k = T::of(index as f64);
        let (p, ep) = two_prod(interval, k);
        let (s, es) = two_sum(start, p);
        Self::normalized(s, es + ep)
    }

    /// `start + k·interval` evaluated at half scale and doubled, for a product `k·interval` that
    /// overflows while the sum may not (a start near `−MAX` and a product just beyond `MAX`).
    /// Halving is exact here: the overflowing interval is far from the subnormals, and a start
    /// that halving could round is negligible next to the product.
    #[cold]
    #[inline(never)]
    fn on_grid_halved(start: T, interval: T, k: T) -> Self {
        let half = T::of(0.5);
        let (p, ep) = two_prod(interval * half, k);
        let (s, es) = two_sum(start * half, p);
        let two = T::of(2.0);
        let hi = s * two;
        if !hi.finite() {
            return Self::new(hi);
        }
        Self::normalized(hi, (es + ep) * two)
    }

    /// Adds to `t` what the conversion of `index` to `k` dropped (at most three rounds for
    /// `f32`). Out of line and cold, away from the per-sample loops.
    #[cold]
    #[inline(never)]
    fn index_remainder(mut t: Self, interval: T, index: i64, k: T) -> Self {
        let mut rest = i128::from(index) - k.as_f64() as i128;
        while rest != 0 {
            let r = T::of(rest as f64);
            let (p, e) = two_prod(interval, r);
            t = t.offset(p).offset(e);
            rest -= r.as_f64() as i128;
        }
        t
    }

    #[inline]
    fn normalized(hi: T, lo: T) -> Self {
        let s = hi + lo;
        let e = lo - (s - hi);
        Self { hi: s, lo: e }
    }

    /// The leading part, the nearest float to the time.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // 0.1_f64 is 3602879701896397·2⁻⁵⁵, so 3·0.1 is 10808639105689191·2⁻⁵⁵ exactly: half-way
    /// // between two floats. The leading part is the float it rounds to (up, to the even one).
    /// let t = Time::on_grid(0.0_f64, 0.1, 3);
    /// assert_eq!(t.hi(), 0.1 * 3.0);
    /// assert!(t.hi() > 0.3);
    /// ```
    #[inline]
    pub fn hi(self) -> T {
        self.hi
    }

    /// The trailing correction (`value() = hi()` exactly; `lo` is what rounding dropped).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // 3·0.1_f64 = 10808639105689191·2⁻⁵⁵ exactly (0.1_f64 is 3602879701896397·2⁻⁵⁵); the
    /// // leading part rounds it up by 2⁻⁵⁵, which the trailing part gives back.
    /// let t = Time::on_grid(0.0_f64, 0.1, 3);
    /// assert_eq!(t.lo(), -(2f64.powi(-55)));
    /// assert_eq!(t.hi() + t.lo(), t.hi()); // below half an ulp of hi
    /// ```
    #[inline]
    pub fn lo(self) -> T {
        self.lo
    }

    /// The time rounded to one float.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // One day plus a picosecond: a single float cannot hold the picosecond.
    /// let t = Time::new(86_400.0_f64).offset(1e-12);
    /// assert_eq!(t.value(), 86_400.0);
    /// assert_eq!(t.lo(), 1e-12);
    /// ```
    #[inline]
    pub fn value(self) -> T {
        self.hi + self.lo
    }

    /// `self − earlier` in seconds, computed without cancelling the trailing parts.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // 0.1 µs after 10⁹ s, where plain floats are 2⁻²³ s ≈ 0.12 µs apart.
    /// let start = Time::new(1e9_f64);
    /// let later = start.offset(1e-7);
    /// assert!((later.since(start) - 1e-7).abs() < 1e-22);
    /// assert!(((1e9 + 1e-7) - 1e9 - 1e-7_f64).abs() > 1e-8); // what plain floats give
    /// ```
    #[inline]
    pub fn since(self, earlier: Self) -> T {
        let (d, e) = two_sum(self.hi, -earlier.hi);
        d + (e + (self.lo - earlier.lo))
    }

    /// `self + dt` for a small offset `dt`. A sum beyond the float range is ±∞ (`hi = ±∞`,
    /// `lo = 0`), not NaN.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // A picosecond after one day: below half an ulp of 86 400 s, so it lands in the trailing part.
    /// let t = Time::new(86_400.0_f64).offset(1e-12);
    /// assert_eq!((t.hi(), t.lo()), (86_400.0, 1e-12));
    /// assert_eq!(t.since(Time::new(86_400.0)), 1e-12);
    /// assert_eq!(Time::new(1.0_f64).offset(f64::INFINITY).value(), f64::INFINITY);
    /// ```
    #[inline]
    pub fn offset(self, dt: T) -> Self {
        let (s, e) = two_sum(self.hi, dt);
        if !s.finite() {
            // Beyond the float range the time is ±∞ (its error term would be ∞ − ∞ = NaN).
            return Self::new(s);
        }
        Self::normalized(s, e + self.lo)
    }

    /// The fractional part of `f · self`, in `[0, 1)`: the number of cycles of a frequency `f` (Hz)
    /// elapsed since `t = 0`, reduced exactly before any rounding of the large product.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // 0.75 Hz at t = 4·10⁹ + 1/3 s: 0.75·4·10⁹ is a whole number of cycles, so the fraction is
    /// // 0.75/3 = 0.25 (to the rounding of 1/3). A plain product near 3·10⁹ would be good to only
    /// // about 5e-7 cycles.
    /// let t = Time::new(4.0e9_f64).offset(1.0 / 3.0);
    /// assert!((t.cycles_fraction(0.75) - 0.25).abs() < 1e-14);
    /// ```
    #[inline]
    pub fn cycles_fraction(self, f: T) -> T {
        let (p, e) = two_prod(f, self.hi);
        // A product too large for `T` is an integer (two p-bit significands multiply to at most
        // 2p bits, far fewer than the exponent), so its fraction is 0; the same holds for the
        // trailing part.
        let frac_p = if p.finite() { p - p.floor() } else { T::zero() };
        let rest = e + f * self.lo;
        wrap_unit(frac_p + if rest.finite() { rest } else { T::zero() })
    }

    /// Rounds the time to the nearest multiple of `resolution` (a clock tick), exactly; a time
    /// `2/ε` ticks or more from 0 (the tick below its float resolution) is returned unchanged.
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// // A 0.9 s instant on a quarter-second clock is reported as 1 s.
    /// assert_eq!(Time::new(0.9_f64).quantized(0.25).value(), 1.0);
    /// // On a 1 ms clock, 1.2344 s becomes tick 1234 (to one ulp of 1.234).
    /// assert!((Time::new(1.2344_f64).quantized(1e-3).value() - 1.234).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn quantized(self, resolution: T) -> Self {
        let n = (self.hi / resolution).round();
        // From 2/ε ticks on, the tick count is not exact in `T` and the tick is below the float
        // resolution of the time (within ε/4 of it): the time is already on the clock as far
        // as `T` can tell (converting the count would saturate or collapse distinct ticks).
        let exact_count = n.abs() < T::of(2.0) / T::epsilon();
        if !exact_count {
            return self;
        }
        let mut q = Self::on_grid(T::zero(), resolution, n.as_f64() as i64);
        // Correct a tie misjudged by the rounding of hi/resolution.
        let r = self.since(q) / resolution;
        let half = T::of(0.5);
        if r > half {
            q = q.offset(resolution);
        } else if r < -half {
            q = q.offset(-resolution);
        }
        q
    }

    /// `true` when `self ≤ other`, from the compensated difference: the same as `<=` (the
    /// `PartialOrd` order) for finite times; `false` when either is NaN, or both are the same
    /// infinity (whose difference is NaN).
    ///
    /// # Example
    /// ```
    /// use pseudonoise::Time;
    /// let a = Time::new(1.0_f64);
    /// let b = a.offset(1e-20); // later by less than any f64 step near 1
    /// assert_eq!(a.value(), b.value());
    /// assert!(a.le(b) && !b.le(a));
    /// assert!(a.le(a));
    /// ```
    #[inline]
    pub fn le(self, other: Self) -> bool {
        other.since(self) >= T::zero()
    }
}

/// Maps `x` (within a few units of `[0, 1)`) into `[0, 1)`.
#[inline]
pub(crate) fn wrap_unit<T: Real>(x: T) -> T {
    let y = x - x.floor();
    // `x - floor(x)` can round up to exactly 1 for tiny negative `x`.
    if y >= T::one() { T::zero() } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_prod_is_exact() {
        // 0.1·3 = 0.30000000000000004 in f64; the error term recovers what rounding lost.
        let (p, e) = two_prod(0.1_f64, 3.0);
        assert_eq!(p, 0.1 * 3.0);
        // Exact product of the binary value of 0.1 (0x3FB999999999999A) and 3: computed by hand
        // as p + e must equal 3·0.1000000000000000055511151231257827 = 0.3000000000000000166533...
        assert!((e - (-2.7755575615628914e-17)).abs() < 1e-30);
    }

    #[test]
    fn grid_time_keeps_lost_digits() {
        let t = Time::on_grid(0.0_f64, 0.1, 1_000_000_001);
        // 0.1 (binary) · 1000000001 = 100000000.1000000055511151... exactly; hi+lo must hold it
        // to about 1e-16 relative of the *difference* from the nearest grid point.
        let exact_frac = 0.1000000055511151_f64; // decimal expansion of the exact product's fraction
        let frac = (t.hi() - 100_000_000.0) + t.lo();
        assert!((frac - exact_frac).abs() < 1e-15, "{frac}");
    }

    #[test]
    fn cycles_fraction_of_huge_time() {
        // f = 0.75 Hz at t = 4e9 + 1/3 s: 0.75·(4e9) is an integer, so the fraction is 0.75/3.
        let t = Time::new(4.0e9_f64).offset(1.0 / 3.0);
        let c = t.cycles_fraction(0.75);
        assert!((c - 0.25).abs() < 1e-14, "{c}");
    }

    #[test]
    fn quantized_rounds_to_ticks() {
        let t = Time::new(1.2345_f64);
        let q = t.quantized(0.001);
        assert!((q.value() - 1.234).abs() < 1e-12 || (q.value() - 1.235).abs() < 1e-12);
        let q = Time::new(7.0004_f64).quantized(0.001);
        assert!((q.value() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn wrap_unit_stays_in_range() {
        assert_eq!(wrap_unit(-1e-300_f64), 0.0);
        assert_eq!(wrap_unit(1.0_f64), 0.0);
        assert!((wrap_unit(-0.25_f64) - 0.75).abs() < 1e-16);
    }

    #[test]
    fn split_factors() {
        assert_eq!(split_factor::<f64>(), 134_217_729.0);
        assert_eq!(split_factor::<f32>(), 4097.0);
    }
}
