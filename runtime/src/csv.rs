//! `chassis simulate`'s CSV (cli.md): a header row, then a row per sample;
//! flags as `1` and `0`, numbers in Rust's shortest round-trip form, so a
//! robot held by stiction shows exact zeros. Rows are written as samples
//! come, through the caller's buffered writer, with no allocation per value;
//! the digits come from Ryu ([`number`]), several times faster than
//! `Display` for the same text.

use crate::columns::Column;
use model_dsl::sim::Sample;
use std::io::Write;

/// Appends the header row of `columns` to `line`.
pub fn header(line: &mut Vec<u8>, columns: &[Column]) {
    for (i, c) in columns.iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        line.extend_from_slice(c.name.as_bytes());
    }
    line.push(b'\n');
}

/// Appends the row of `sample`, whose robot-frame velocity is `body`, to
/// `line`.
pub fn row(line: &mut Vec<u8>, columns: &[Column], sample: &Sample, body: &[f64; 3]) {
    for (i, c) in columns.iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        let value = c.quantity.number(sample, body);
        if c.quantity.is_flag() {
            line.push(if value != 0.0 { b'1' } else { b'0' });
        } else {
            number(line, value);
        }
    }
    line.push(b'\n');
}

/// Appends `value` exactly as `Display` writes it (`{}`: the shortest digits
/// that read back to the same `f64`, in plain decimal notation, `-0` for
/// negative zero, `NaN` and `inf` spelled out), from Ryu's shortest digits,
/// or from `Display` itself where the two could differ ([`may_tie`]).
pub fn number(line: &mut Vec<u8>, value: f64) {
    if !value.is_finite() || may_tie(value) {
        let _ = write!(line, "{value}");
        return;
    }
    let mut ryu = ryu::Buffer::new();
    let text = ryu.format_finite(value).as_bytes();
    // Ryu's plain form is `Display`'s but for the `.0` of a whole number.
    if !text.contains(&b'e') {
        line.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    scientific(line, text);
}

/// Appends Ryu's `d.ddde±x` in `Display`'s plain decimal notation.
fn scientific(line: &mut Vec<u8>, text: &[u8]) {
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let e = text.iter().position(|&b| b == b'e').unwrap_or(text.len());
    let exponent: i32 = std::str::from_utf8(&text[(e + 1).min(text.len())..])
        .ok()
        .and_then(|x| x.parse().ok())
        .unwrap_or(0);
    let mantissa = &text[..e];
    let mut digits = [0u8; 24];
    let mut count = 0;
    let mut point = None;
    for &b in mantissa {
        if b == b'.' {
            point = Some(count);
        } else {
            digits[count] = b;
            count += 1;
        }
    }
    let mut point = point.unwrap_or(count) as i32 + exponent;
    // Leading zeros and trailing ones (`d.0e±x`) carry no digit.
    let leading = digits[..count].iter().take_while(|&&d| d == b'0').count();
    let digits_start = leading.min(count);
    point -= digits_start as i32;
    let mut end = count;
    while end > digits_start && digits[end - 1] == b'0' {
        end -= 1;
    }
    let digits = &digits[digits_start..end];
    if negative {
        line.push(b'-');
    }
    if digits.is_empty() {
        line.push(b'0');
        return;
    }
    let n = digits.len() as i32;
    if point <= 0 {
        line.extend_from_slice(b"0.");
        line.resize(line.len() + (-point) as usize, b'0');
        line.extend_from_slice(digits);
    } else if point >= n {
        line.extend_from_slice(digits);
        line.resize(line.len() + (point - n) as usize, b'0');
    } else {
        let (int, frac) = digits.split_at(point as usize);
        line.extend_from_slice(int);
        line.push(b'.');
        line.extend_from_slice(frac);
    }
}

/// Whether `value`'s shortest digits (at most seventeen) may end in a tie:
/// its exact decimal expansion one digit longer, ending in 5, where Ryu
/// rounds half to even and `Display` half up. `value = m 2^-k` (`m` odd) is
/// `m 5^k / 10^k` exactly, whose digits number about `log10 m + k log10 5`:
/// a simulation's values have some fifty, far more than a tie needs, so
/// only values with few significant bits (`0.5`, `1234.25`) and integers
/// from `2^53` take `Display`.
fn may_tie(value: f64) -> bool {
    let bits = value.abs().to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mut m, mut e) = match biased {
        0 => (fraction, -1074),
        _ => (fraction | (1 << 52), biased - 1075),
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    if e >= 0 {
        return value.abs() >= 9_007_199_254_740_992.0;
    }
    if e <= -29 {
        // At least 29 log10(5) > 20 digits: no tie, the common case.
        return false;
    }
    let exact = f64::from(64 - m.leading_zeros()) * std::f64::consts::LOG10_2
        + f64::from(-e) * (1.0 - std::f64::consts::LOG10_2);
    exact < 20.0
}

#[cfg(test)]
mod tests {
    use super::number;

    fn text(value: f64) -> String {
        let mut line = Vec::new();
        number(&mut line, value);
        String::from_utf8(line).unwrap()
    }

    #[test]
    fn numbers_read_as_display_writes_them() {
        let cases = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            10.0,
            100.0,
            1e-7,
            1.5e-7,
            123.456,
            1e15,
            1e16,
            1e21,
            1e22,
            1.7976931348623157e308,
            5e-324,
            -2.2250738585072014e-308,
            0.1,
            0.3,
            2.5e-5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in cases {
            assert_eq!(text(v), format!("{v}"), "{v:e}");
        }
    }

    /// A million doubles of random bits (a xorshift generator), and as many
    /// of the magnitudes a simulation writes, against `Display`.
    #[test]
    fn random_doubles_read_as_display_writes_them() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..1_000_000 {
            let bits = f64::from_bits(next());
            let scaled =
                (next() >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((next() % 24) as i32 - 12);
            for v in [bits, scaled, -scaled] {
                assert_eq!(text(v), format!("{v}"), "{:#x}", v.to_bits());
            }
        }
    }
}
