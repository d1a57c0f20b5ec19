//! The one number format of the pages' prose: a value with the significant
//! digits its quantity needs ([`sig`], the plots' [`crate::plot::significant`]),
//! a time with its SI prefix in the unit and not in the mantissa
//! ([`seconds`]: `15.0 ms`, never `1.50e1 ms` or `0.015 s`), and a value
//! below the arithmetic's resolution as `< 1e-9`, never float noise such as
//! `6.37e-14`. Tables use [`super::table::column`], which applies the same
//! resolution.

/// Below this magnitude a result of f64 arithmetic on pages' quantities
/// (mm, degrees, % of a range) is rounding noise, not a figure: shown as
/// [`BELOW_RESOLUTION`].
pub const RESOLUTION: f64 = 1e-9;

/// How a value below [`RESOLUTION`] is shown.
pub const BELOW_RESOLUTION: &str = "< 1e-9";

/// `v` to `digits` significant digits (fixed point from 1e-3 to 1e5,
/// scientific outside); an exact zero is `0`, a value of a smaller
/// magnitude than [`RESOLUTION`] is [`BELOW_RESOLUTION`].
pub fn sig(v: f64, digits: usize) -> String {
    if v != 0.0 && v.abs() < RESOLUTION {
        return BELOW_RESOLUTION.to_string();
    }
    if v == 0.0 {
        return "0".into();
    }
    crate::plot::significant(v, digits)
}

/// A time of `v` seconds with `digits` significant digits and the prefix
/// that puts its mantissa in [1, 1000): `19.999 ms`, `57.2 us`, `1.50 s`.
pub fn seconds(v: f64, digits: usize) -> String {
    const PREFIXES: [(f64, &str); 4] = [(1.0, "s"), (1e3, "ms"), (1e6, "us"), (1e9, "ns")];
    let a = v.abs();
    let mut i = if a == 0.0 || a >= 1.0 {
        0
    } else if a >= 1e-3 {
        1
    } else if a >= 1e-6 {
        2
    } else {
        3
    };
    let mut shown = sig(v * PREFIXES[i].0, digits);
    // Rounding may carry the mantissa to 1000 (999.96 us): one prefix up.
    if i > 0
        && shown
            .trim_start_matches('-')
            .parse::<f64>()
            .is_ok_and(|x| x >= 1000.0)
    {
        i -= 1;
        shown = sig(v * PREFIXES[i].0, digits);
    }
    format!("{shown} {}", PREFIXES[i].1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_carry_their_prefix_and_no_noise() {
        // The Hawk-Eye file's median step, 19.998999999999878 ms in f64.
        assert_eq!(seconds(0.019998999999999878, 5), "19.999 ms");
        assert_eq!(seconds(0.015, 3), "15.0 ms");
        assert_eq!(seconds(0.02, 3), "20.0 ms");
        assert_eq!(seconds(57.16e-6, 4), "57.16 us");
        assert_eq!(seconds(1.5, 3), "1.50 s");
        assert_eq!(seconds(40e-9, 2), "40 ns");
        assert_eq!(seconds(0.0, 3), "0 s");
        // Carried over a prefix boundary by rounding: 999.96 us is 1.00 ms.
        assert_eq!(seconds(999.96e-6, 3), "1.00 ms");
        // Broken case: a formatter that prints seconds as they come.
        assert_ne!(format!("{} s", 0.015), seconds(0.015, 3));
    }

    #[test]
    fn values_below_the_resolution_are_not_shown_as_figures() {
        assert_eq!(sig(6.37e-14, 3), "< 1e-9");
        assert_eq!(sig(-2.8e-14, 3), "< 1e-9");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(0.8888888888888888, 4), "0.8889");
        assert_eq!(sig(3.94e-4, 3), "3.94e-4");
        assert_eq!(sig(1.5e-9, 2), "1.5e-9");
    }
}
