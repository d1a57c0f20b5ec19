//! Range checks shared by every section of a chip file (each kind's part,
//! the host): `path` is the dotted field path an error names
//! (`dsp.accumulator_bits`), `source` the file.

use crate::{Error, Result};

/// `value` must lie in `lo..=hi`.
pub fn int_in(source: &str, path: &str, value: u64, lo: u64, hi: u64) -> Result<()> {
    if value < lo || value > hi {
        return Err(Error::invalid(
            source,
            path,
            format!("{value} is out of range {lo}..={hi}"),
        ));
    }
    Ok(())
}

/// `value` must be finite and strictly positive.
pub fn positive(source: &str, path: &str, value: f64) -> Result<()> {
    if !(value.is_finite() && value > 0.0) {
        return Err(Error::invalid(
            source,
            path,
            format!("{value} must be a positive finite number"),
        ));
    }
    Ok(())
}

/// `value` must be finite and not negative.
pub fn non_negative(source: &str, path: &str, value: f64) -> Result<()> {
    if !(value.is_finite() && value >= 0.0) {
        return Err(Error::invalid(
            source,
            path,
            format!("{value} must be a finite number >= 0"),
        ));
    }
    Ok(())
}

/// `value` must lie in `lo..=hi` and be finite.
pub fn float_in(source: &str, path: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if !(value.is_finite() && value >= lo && value <= hi) {
        return Err(Error::invalid(
            source,
            path,
            format!("{value} is out of range {lo}..={hi}"),
        ));
    }
    Ok(())
}

/// Refuses a list at `path` longer than `max` entries (bounded before
/// anything walks or copies it; issue 16).
pub fn list_len(source: &str, path: &str, len: usize, max: usize) -> Result<()> {
    if len > max {
        return Err(Error::invalid(
            source,
            path,
            format!("{len} entries: at most {max}"),
        ));
    }
    Ok(())
}
