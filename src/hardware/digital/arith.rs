//! The integer arithmetic of one unit: a signed register of a given width
//! with saturating or wrapping adds (every overflow counted), and the
//! rounding right shift from an accumulator to a table index.
//!
//! Values are held in `i64`; widths are at most 48 bits and a product at
//! most 32, so no host operation here can overflow.

use serde::{Deserialize, Serialize};

use crate::hardware::cost::CounterSet;

pub use crate::hardware::overflow::Overflow;

/// How low bits are dropped when the accumulator is shifted to an index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Rounding {
    /// Drop them (toward minus infinity, an arithmetic shift).
    Truncate,
    /// Add half an LSB, then drop them.
    RoundHalfUp,
    /// To nearest, ties to the even result (convergent rounding).
    RoundHalfEven,
}

/// A signed two's-complement register of `bits` bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Register {
    bits: u32,
    min: i64,
    max: i64,
}

impl Register {
    /// A register of `bits` bits (2..=62).
    pub fn new(bits: u32) -> Self {
        debug_assert!((2..=62).contains(&bits));
        Register {
            bits,
            min: -(1i64 << (bits - 1)),
            max: (1i64 << (bits - 1)) - 1,
        }
    }

    /// Width in bits.
    pub fn bits(&self) -> u32 {
        self.bits
    }

    /// Most negative value.
    pub fn min(&self) -> i64 {
        self.min
    }

    /// Most positive value.
    pub fn max(&self) -> i64 {
        self.max
    }

    /// Whether `v` is representable.
    pub fn holds(&self, v: i64) -> bool {
        v >= self.min && v <= self.max
    }

    /// The low `bits` bits of `v`, sign-extended.
    pub fn wrap(&self, v: i64) -> i64 {
        let s = 64 - self.bits;
        v.wrapping_shl(s).wrapping_shr(s)
    }

    /// `acc + x` (both in range or a product of at most 32 bits) with the
    /// overflow behaviour `mode`; an overflow is counted in `counts`.
    #[inline]
    pub fn add(&self, acc: i64, x: i64, mode: Overflow, counts: &mut CounterSet) -> i64 {
        let s = acc + x;
        if self.holds(s) {
            return s;
        }
        match mode {
            Overflow::Saturate => {
                counts.saturations += 1;
                s.clamp(self.min, self.max)
            }
            Overflow::Wrap => {
                counts.wraps += 1;
                self.wrap(s)
            }
        }
    }
}

/// `v / 2^shift` rounded as `mode` says.
#[inline]
pub fn shift_round(v: i64, shift: u32, mode: Rounding) -> i64 {
    if shift == 0 {
        return v;
    }
    let floor = v >> shift;
    match mode {
        Rounding::Truncate => floor,
        Rounding::RoundHalfUp => (v + (1i64 << (shift - 1))) >> shift,
        Rounding::RoundHalfEven => {
            let rem = v - (floor << shift);
            let half = 1i64 << (shift - 1);
            if rem > half || (rem == half && floor & 1 == 1) {
                floor + 1
            } else {
                floor
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturating_add_clamps_and_counts() {
        let r = Register::new(8);
        let mut c = CounterSet::default();
        assert_eq!(r.add(100, 27, Overflow::Saturate, &mut c), 127);
        assert_eq!(c.saturations, 0);
        assert_eq!(r.add(100, 28, Overflow::Saturate, &mut c), 127);
        assert_eq!(r.add(-100, -29, Overflow::Saturate, &mut c), -128);
        assert_eq!(c.saturations, 2);
    }

    #[test]
    fn wrapping_add_keeps_low_bits_and_counts() {
        let r = Register::new(8);
        let mut c = CounterSet::default();
        assert_eq!(r.add(100, 28, Overflow::Wrap, &mut c), -128);
        assert_eq!(r.add(-128, -1, Overflow::Wrap, &mut c), 127);
        assert_eq!(c.wraps, 2);
        assert_eq!(r.wrap(256 + 5), 5);
    }

    #[test]
    fn rounding_modes_differ_on_ties_and_negatives() {
        // 5 / 2 = 2.5, -5 / 2 = -2.5, 6 / 4 = 1.5, 10 / 4 = 2.5
        assert_eq!(shift_round(5, 1, Rounding::Truncate), 2);
        assert_eq!(shift_round(-5, 1, Rounding::Truncate), -3);
        assert_eq!(shift_round(5, 1, Rounding::RoundHalfUp), 3);
        assert_eq!(shift_round(-5, 1, Rounding::RoundHalfUp), -2);
        assert_eq!(shift_round(5, 1, Rounding::RoundHalfEven), 2);
        assert_eq!(shift_round(-5, 1, Rounding::RoundHalfEven), -2);
        assert_eq!(shift_round(6, 2, Rounding::RoundHalfEven), 2);
        assert_eq!(shift_round(10, 2, Rounding::RoundHalfEven), 2);
        assert_eq!(shift_round(11, 2, Rounding::RoundHalfEven), 3);
        assert_eq!(shift_round(-7, 0, Rounding::Truncate), -7);
    }
}
