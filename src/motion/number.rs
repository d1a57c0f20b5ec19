//! Numbers as text on the streaming path (`predict`, issue 17): reading a
//! CSV field into an `f64` and writing an `f64` the way `Display` writes
//! it, both several times faster than the standard library and giving the
//! same result to the bit and to the byte.
//!
//! - [`parse_f64`]: a plain decimal (`-12.345`, at most 19 digits, at most
//!   22 after the point, the digits below 2^53 as an integer) is the exact
//!   quotient `m / 10^f` of two exactly held doubles, rounded once by the
//!   division: the correctly rounded value, which is what `str::parse`
//!   returns (it takes the same shortcut, after more checks). Anything else
//!   (exponents, `inf`, `NaN`, long digit strings, garbage) goes to
//!   `str::parse`, so the accepted language and every value are the
//!   standard library's.
//! - [`write_f64`]: the shortest digits that read back to the same double
//!   (the `zmij` crate, Schubfach), laid out as `Display` lays them out:
//!   never an exponent, no `.0` on integers, `-0` for negative zero. Both
//!   choose the shortest digit string closest to the value, so the text is
//!   `format!("{v}")` byte for byte; tests check it against `Display` over
//!   random bit patterns and typical values. Non-finite values go through
//!   `Display`.

/// Exact powers of ten held by an `f64` (`10^22` is the largest).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The value of the (already trimmed) field `text`, as `str::parse::<f64>`
/// gives it; `None` where `str::parse` fails.
#[inline]
pub fn parse_f64(text: &[u8]) -> Option<f64> {
    match fast_decimal(text) {
        Some(v) => Some(v),
        None => std::str::from_utf8(text).ok()?.parse().ok(),
    }
}

/// The plain-decimal shortcut of [`parse_f64`], `None` when it does not apply.
#[inline]
fn fast_decimal(text: &[u8]) -> Option<f64> {
    let (negative, digits) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, text),
    };
    let mut mantissa: u64 = 0;
    let mut count = 0usize;
    let mut fraction = 0usize;
    let mut point = false;
    for &b in digits {
        match b {
            b'0'..=b'9' => {
                mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(b - b'0'));
                count += 1;
                fraction += usize::from(point);
            }
            b'.' if !point => point = true,
            _ => return None,
        }
    }
    if count == 0 || count > 19 || fraction >= POW10.len() || mantissa > 1 << 53 {
        return None;
    }
    let v = mantissa as f64 / POW10[fraction];
    Some(if negative { -v } else { v })
}

/// Appends `v` as `format!("{v}")` writes it.
#[inline]
pub fn write_f64(out: &mut Vec<u8>, v: f64) {
    if !v.is_finite() {
        use std::io::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    if exact_decimal_is_short(v) {
        // A tie between two shortest digit strings is possible only here
        // (see `exact_decimal_is_short`), and there the crates differ:
        // `Display` breaks it away from zero, zmij to even. Rare values
        // (short binary fractions like 0.5 or 100.000030517578125).
        use std::io::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let s = buffer.format_finite(v).as_bytes();
    // An exponent, if any, is among the last five bytes (`e-324`, `e+21`).
    let tail = s.len().saturating_sub(5);
    match s[tail..].iter().position(|&b| b == b'e') {
        None => match s.strip_suffix(b".0") {
            Some(integer) => out.extend_from_slice(integer),
            None => out.extend_from_slice(s),
        },
        Some(e) => expand_exponent(out, &s[..tail + e], &s[tail + e + 1..]),
    }
}

/// Whether the exact decimal value of `v` has at most 18 significant
/// digits and a fractional part. `v = M 2^E` with `M` odd; for `E < 0` its
/// exact decimal is `N = M 5^-E` times a power of ten, ending in the digit
/// 5. Two shortest candidates of `L` digits are equally close to `v` only
/// when that exact decimal has `L + 1` digits (at most 18, since `L` is at
/// most 17): `N < 10^18`, which needs `-E <= 27`. An integer (`E >= 0`)
/// below 2^53 is printed exactly and above it has at most 16 significant
/// digits before its trailing zeros, so it never ties.
#[inline]
fn exact_decimal_is_short(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, biased - 1075)
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    let (m, e) = (m >> zeros, e + zeros as i32);
    if !(-27..0).contains(&e) {
        return false;
    }
    u128::from(m) * 5u128.pow((-e) as u32) < 10u128.pow(18)
}

/// Writes `mantissa` (`-d.ddd` or `-d`) times ten to `exponent` (`+NN`,
/// `-NN` or `NN`) in positional notation, as `Display` does.
#[cold]
fn expand_exponent(out: &mut Vec<u8>, mantissa: &[u8], exponent: &[u8]) {
    let (negative, mantissa) = match mantissa.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, mantissa),
    };
    let exponent: i32 = std::str::from_utf8(exponent.strip_prefix(b"+").unwrap_or(exponent))
        .ok()
        .and_then(|e| e.parse().ok())
        .unwrap_or(0);
    let mut digits = [0u8; 24];
    let mut n = 0;
    for &b in mantissa
        .iter()
        .filter(|b| b.is_ascii_digit())
        .take(digits.len())
    {
        digits[n] = b;
        n += 1;
    }
    let digits = &digits[..n];
    if negative {
        out.push(b'-');
    }
    // The decimal point sits `point` digits after the first digit.
    let point = exponent + 1;
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-point) as usize, b'0');
        out.extend_from_slice(digits);
    } else if point as usize >= digits.len() {
        out.extend_from_slice(digits);
        out.resize(out.len() + point as usize - digits.len(), b'0');
    } else {
        let (int, frac) = digits.split_at(point as usize);
        out.extend_from_slice(int);
        out.push(b'.');
        out.extend_from_slice(frac);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small seeded generator (xorshift64*), independent of the crate's.
    struct Bits(u64);
    impl Bits {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
    }

    fn text(v: f64) -> String {
        let mut out = Vec::new();
        write_f64(&mut out, v);
        String::from_utf8(out).unwrap()
    }

    fn special_values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            10.0,
            100.0,
            0.1,
            0.24000000000000002,
            1e-5,
            1e-7,
            1.5e-7,
            1e15,
            1e16,
            1.2345e17,
            1e21,
            1e22,
            1e23,
            123456789012345680.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::EPSILON,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for e in -30..30 {
            v.push(10f64.powi(e));
            v.push(-1.25 * 10f64.powi(e));
            v.push(std::f64::consts::PI * 10f64.powi(e));
        }
        v
    }

    #[test]
    fn written_text_is_display_byte_for_byte() {
        for v in special_values() {
            assert_eq!(text(v), format!("{v}"), "{v:e}");
        }
        let mut bits = Bits(0x9E37_79B9_7F4A_7C15);
        for _ in 0..300_000 {
            // Any bit pattern: every exponent, subnormals, NaNs.
            let v = f64::from_bits(bits.next());
            assert_eq!(text(v), format!("{v}"), "{:#x}", v.to_bits());
            // Values like a prediction file's: a few hundred mm with noise.
            let w = (bits.next() >> 11) as f64 / (1u64 << 53) as f64 * 600.0 - 300.0;
            assert_eq!(text(w), format!("{w}"), "{:#x}", w.to_bits());
        }
    }

    #[test]
    fn ties_between_two_shortest_strings_are_broken_as_display_breaks_them() {
        // Exactly halfway between two 17-digit strings: zmij takes the even
        // one, Display the one away from zero; the writer must give Display's.
        let ties = [
            f64::from_bits(0xc2e3_0d42_752c_9404),
            100.0 + 2f64.powi(-15),
        ];
        let mut crate_differs = 0;
        for v in ties {
            assert!(exact_decimal_is_short(v), "{v:e}");
            assert_eq!(text(v), format!("{v}"));
            let raw = zmij::Buffer::new().format_finite(v).to_string();
            crate_differs += usize::from(raw != format!("{v}"));
        }
        // Broken case: without the check the crate's text would be written.
        assert!(crate_differs >= 1, "{crate_differs}");
        // Most values are not short: the fast path is the common one.
        assert!(!exact_decimal_is_short(0.1) && !exact_decimal_is_short(123.456));
        assert!(!exact_decimal_is_short(1e300) && !exact_decimal_is_short(5e-324));
    }

    #[test]
    fn the_comparison_is_sharp_the_crates_own_layout_differs_from_display() {
        // Broken case: zmij's text as it comes (`1.0`, `1e-7`, `1e+21`) is
        // not Display's; the comparison above would catch a writer that
        // skipped the re-layout.
        let mut differ = 0;
        for v in special_values().into_iter().filter(|v| v.is_finite()) {
            let raw = zmij::Buffer::new().format_finite(v).to_string();
            if raw != format!("{v}") {
                differ += 1;
                // It still names the same double.
                assert_eq!(raw.parse::<f64>().unwrap().to_bits(), v.to_bits());
            }
        }
        assert!(differ > 40, "{differ}");
    }

    #[test]
    fn parsed_values_are_the_standard_librarys_to_the_bit() {
        let fixed = [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+.5",
            ".",
            "-",
            "+",
            "",
            "0.02",
            "12.345",
            "-300.125",
            "1e3",
            "1E-3",
            "-2.5e+2",
            "inf",
            "-inf",
            "NaN",
            "infinity",
            "1..2",
            "1.2.3",
            "--1",
            "+-1",
            "1-",
            "0x10",
            " 1",
            "1 ",
            "abc",
            "9007199254740992",
            "9007199254740993",
            "9007199254740993.0",
            "1234567890123456789",
            "12345678901234567890",
            "0.1234567890123456789012",
            "0.12345678901234567890123",
            "0.0000000000000000000001",
            "00000000000000000001.5",
        ];
        for s in fixed {
            let want = s.parse::<f64>().ok().map(f64::to_bits);
            assert_eq!(parse_f64(s.as_bytes()).map(f64::to_bits), want, "{s:?}");
        }
        let mut bits = Bits(0x1234_5678_9ABC_DEF1);
        let mut fast = 0;
        for _ in 0..300_000 {
            let r = bits.next();
            let int = r % 10u64.pow((r >> 60) as u32 % 12);
            let frac = bits.next() % 10u64.pow((r >> 56) as u32 % 16);
            let zeros = (r >> 52) as usize % 4;
            let sign = ["", "-", "+"][(r >> 40) as usize % 3];
            let s = format!("{sign}{int}.{}{frac}", "0".repeat(zeros));
            let want = s.parse::<f64>().unwrap().to_bits();
            assert_eq!(parse_f64(s.as_bytes()).unwrap().to_bits(), want, "{s:?}");
            fast += usize::from(fast_decimal(s.as_bytes()).is_some());
            // The written text of any double reads back to it.
            let v = f64::from_bits(bits.next());
            if v.is_finite() {
                let t = text(v);
                assert_eq!(
                    parse_f64(t.as_bytes()).unwrap().to_bits(),
                    v.to_bits(),
                    "{t}"
                );
            }
        }
        // Most of them took the shortcut, so the shortcut is what was tested.
        assert!(fast > 200_000, "{fast}");
    }

    #[test]
    fn the_parse_comparison_is_sharp_a_truncating_parser_differs() {
        // Broken case: summing digit by digit (m * 0.1^f) instead of one
        // division rounds differently for many inputs.
        let mut bits = Bits(42);
        let mut differ = 0;
        for _ in 0..10_000 {
            let m = bits.next() % 1_000_000_000;
            let s = format!("{}.{:06}", m / 1_000_000, m % 1_000_000);
            let naive = (m as f64) * 0.1f64.powi(6);
            if naive.to_bits() != parse_f64(s.as_bytes()).unwrap().to_bits() {
                differ += 1;
            }
        }
        assert!(differ > 1000, "{differ}");
    }
}
