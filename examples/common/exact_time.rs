//! Exact time units shared by the `simulate` and `predict` examples.
//!
//! When every number on the command line is a decimal with few enough digits, time is measured
//! in exact integer units of `1/(360·10^m)` vibration period (`m` = the largest number of
//! decimals of the cadences, phases and gyro delay), in which every sample time is an exact
//! integer, so that a measurement falling on a gyro sample is decided exactly
//! (`examples/simulate.rs` explains why that matters for extrapolation).

#![allow(dead_code)] // each example uses part of it

/// A decimal number `mantissa · 10^exponent`, read exactly from its spelling.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Decimal {
    mantissa: i128,
    exponent: i32,
}

/// Reads `[+-]digits[.digits][e[+-]digits]` exactly; `None` for anything else (or too long).
fn parse_decimal(s: &str) -> Option<Decimal> {
    let s = s.trim();
    let (negative, rest) = match s.as_bytes().first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    let (number, exp) = match rest.find(['e', 'E']) {
        Some(i) => (&rest[..i], rest[i + 1..].parse::<i32>().ok()?),
        None => (rest, 0),
    };
    let (int, frac) = number.split_once('.').unwrap_or((number, ""));
    if (int.is_empty() && frac.is_empty()) || !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit()) {
        return None;
    }
    let digits = format!("{int}{frac}");
    let digits = digits.trim_start_matches('0');
    if digits.len() > 30 {
        return None;
    }
    let mut mantissa: i128 = if digits.is_empty() { 0 } else { digits.parse().ok()? };
    let mut exponent = exp.checked_sub(i32::try_from(frac.len()).ok()?)?;
    if mantissa == 0 {
        exponent = 0;
    } else {
        while mantissa % 10 == 0 {
            mantissa /= 10;
            exponent += 1;
        }
    }
    Some(Decimal { mantissa: if negative { -mantissa } else { mantissa }, exponent })
}

/// `d · 10^shift · factor` as an integer, `None` on overflow or when not an integer.
fn scaled(d: Decimal, shift: i32, factor: i128) -> Option<i128> {
    let e = u32::try_from(d.exponent.checked_add(shift)?).ok()?;
    d.mantissa.checked_mul(10_i128.checked_pow(e)?)?.checked_mul(factor)
}

/// The vibration frequency and the two schedules' start and interval, in one time unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Vibration frequency in cycles per time unit.
    pub frequency: f64,
    pub rate_start: f64,
    pub rate_interval: f64,
    pub sensor_start: f64,
    pub sensor_interval: f64,
    pub gyro_delay: f64,
}

/// Largest integer below which every integer is an exact `f64`.
const EXACT_INTEGERS: i128 = 1 << 53;

/// Time in exact integer units of `1/(360·10^m)` period, when the numbers allow it.
pub fn exact_setup(texts: [&str; 5], count: u64) -> Option<Setup> {
    let [rc, sc, rp, sp, gd] = texts.map(parse_decimal);
    let (rc, sc, rp, sp, gd) = (rc?, sc?, rp?, sp?, gd?);
    let m = [rc, sc, rp, sp, gd].iter().map(|d| -d.exponent).max().unwrap_or(0).max(0);
    // One period = 360·10^m units: a cadence C is C·360·10^m units, a phase of D degrees is
    // D/360 period = D·10^m units.
    let per_period = scaled(Decimal { mantissa: 360, exponent: 0 }, m, 1)?;
    let rate_interval = scaled(rc, m, 360)?;
    let sensor_interval = scaled(sc, m, 360)?;
    let rate_start = scaled(rp, m, 1)?;
    let sensor_start = scaled(sp, m, 1)?;
    let gyro_delay = scaled(gd, m, 360)?;
    // Every time the run touches: measurements up to start + (N−1)·S, gyro samples one interval
    // beyond (interpolation) and two before (extrapolation), read a delay earlier.
    let span = i128::from(count - 1).checked_mul(sensor_interval)?;
    let bound = sensor_start
        .checked_abs()?
        .checked_add(span)?
        .checked_add(rate_start.checked_abs()?)?
        .checked_add(rate_interval.checked_mul(2)?)?
        .checked_add(gyro_delay.checked_abs()?)?;
    if bound >= EXACT_INTEGERS || per_period >= EXACT_INTEGERS {
        return None;
    }
    Some(Setup {
        frequency: 1.0 / per_period as f64,
        rate_start: rate_start as f64,
        rate_interval: rate_interval as f64,
        sensor_start: sensor_start as f64,
        sensor_interval: sensor_interval as f64,
        gyro_delay: gyro_delay as f64,
    })
}
