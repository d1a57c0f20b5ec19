//! The fixed-point primitives of the direct evaluator: the 32-bit
//! accumulator's add with overflow mode, the product shifter, absolute value,
//! the narrowing store with its rounding, and the saturating network-input
//! store of the preconditioning. Every overflow is saturated or
//! wrapped as the chip file says and counted in the caller's [`CounterSet`].
//!
//! The instruction-level core ([`super::core`]) implements the same
//! semantics instruction by instruction in its own code; the two are checked
//! against each other bit for bit.

use serde::{Deserialize, Serialize};

use crate::hardware::cost::CounterSet;

pub use crate::hardware::overflow::Overflow;

/// Rounding of a narrowing store.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Rounding {
    /// Drop the low bits (floor, as an arithmetic shift).
    Truncate,
    /// Add half an LSB of the result before dropping the low bits (the
    /// `ZALR` / add-half idiom): round half up.
    RoundHalfUp,
}

/// `acc + operand` in the 32-bit ALU: overflow saturates or wraps, counted.
#[inline(always)]
pub fn add(acc: i32, operand: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    let (sum, overflow) = acc.overflowing_add(operand);
    if !overflow {
        return sum;
    }
    match mode {
        Overflow::Wrap => {
            c.wraps += 1;
            sum
        }
        Overflow::Saturate => {
            c.saturations += 1;
            if operand > 0 { i32::MAX } else { i32::MIN }
        }
    }
}

/// `acc - operand` in the 32-bit ALU.
#[inline(always)]
pub fn sub(acc: i32, operand: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    let (diff, overflow) = acc.overflowing_sub(operand);
    if !overflow {
        return diff;
    }
    match mode {
        Overflow::Wrap => {
            c.wraps += 1;
            diff
        }
        Overflow::Saturate => {
            c.saturations += 1;
            if operand < 0 { i32::MAX } else { i32::MIN }
        }
    }
}

/// The product as the ALU sees it: `P << 1`, `P << 4` (bits shifted out are
/// lost; counted as a wrap when they were not sign copies) or `P >> 6`.
#[inline(always)]
pub fn shift_product(p: i32, shift: i32, c: &mut CounterSet) -> i32 {
    match shift {
        0 => p,
        -6 => p >> 6,
        s => {
            let shifted = ((p as u32) << s) as i32;
            if shifted >> s != p {
                c.wraps += 1;
            }
            shifted
        }
    }
}

/// `|acc|`: the most negative value saturates or stays (wraps), counted.
#[inline(always)]
pub fn abs(acc: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    if acc != i32::MIN {
        return acc.abs();
    }
    match mode {
        Overflow::Wrap => {
            c.wraps += 1;
            i32::MIN
        }
        Overflow::Saturate => {
            c.saturations += 1;
            i32::MAX
        }
    }
}

/// `-acc`, as `abs`.
#[inline(always)]
pub fn neg(acc: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    if acc != i32::MIN {
        return -acc;
    }
    match mode {
        Overflow::Wrap => {
            c.wraps += 1;
            i32::MIN
        }
        Overflow::Saturate => {
            c.saturations += 1;
            i32::MAX
        }
    }
}

/// The low 16 bits of `acc >> e` (`acc << -e` for `e < 0`): what the
/// SACH/SACL/SFR sequences of the compiler store. With `checked`, a value
/// that does not fit a signed word is counted as a wrap (the C25 stores the
/// bits as they are).
#[inline(always)]
pub fn narrow(acc: i32, e: i32, checked: bool, c: &mut CounterSet) -> i16 {
    let exact: i64 = if e >= 0 {
        (acc as i64) >> e
    } else {
        (acc as i64) << (-e)
    };
    if checked && (exact < i16::MIN as i64 || exact > i16::MAX as i64) {
        c.wraps += 1;
    }
    exact as i16
}

/// The rounding constant added before a right shift by `e` (0 when truncating).
#[inline(always)]
pub fn half(e: i32, rounding: Rounding) -> i32 {
    match rounding {
        Rounding::RoundHalfUp if e > 0 => 1 << (e - 1),
        _ => 0,
    }
}

/// A rounded narrowing store: add half (an ALU add, overflow handled), then
/// keep the low 16 bits of the shifted value, checked.
#[inline(always)]
pub fn store16(acc: i32, e: i32, rounding: Rounding, mode: Overflow, c: &mut CounterSet) -> i16 {
    let h = half(e, rounding);
    let a = if h != 0 { add(acc, h, mode, c) } else { acc };
    narrow(a, e, true, c)
}

/// A rounded arithmetic right shift of the accumulator by `e >= 0` (kept in
/// 32 bits): add half, then shift.
#[inline(always)]
pub fn shift_right(
    acc: i32,
    e: i32,
    rounding: Rounding,
    mode: Overflow,
    c: &mut CounterSet,
) -> i32 {
    let h = half(e, rounding);
    let a = if h != 0 { add(acc, h, mode, c) } else { acc };
    a >> e
}

/// The network-input store of the preconditioning: `acc >> e` to a word,
/// saturated when the chip file says `Saturate`. On the chip the program
/// compares `acc` with `2^(15 + e)` (`SUB`/`ADD` of the limit, the sign
/// and the difference tested by `BLZ`/`BGEZ`, no ALU overflow possible) and
/// stores 0x7FFF or 0x8000 when it does not fit, counting one saturation;
/// else it stores the shifted value. The value is the one `16 - e`
/// saturating doublings of the accumulator followed by `SACH` give (the
/// earlier program's form); only the count differs (one per clamped store,
/// not one per overflowing doubling). With `Wrap` it is the checked
/// [`narrow`] (the low word, a wrap counted). For `e >= 16` the value always
/// fits and it is a plain narrow.
#[inline(always)]
pub fn narrow_input(acc: i32, e: i32, mode: Overflow, c: &mut CounterSet) -> i16 {
    if mode == Overflow::Wrap || e >= 16 {
        return narrow(acc, e, true, c);
    }
    let lim = 1i64 << (15 + e);
    let v = acc as i64;
    if v >= lim {
        c.saturations += 1;
        i16::MAX
    } else if v < -lim {
        c.saturations += 1;
        i16::MIN
    } else {
        narrow(acc, e, true, c)
    }
}

/// A rounded network-input store: add half, then [`narrow_input`].
#[inline(always)]
pub fn store_input(
    acc: i32,
    e: i32,
    rounding: Rounding,
    mode: Overflow,
    c: &mut CounterSet,
) -> i16 {
    let h = half(e, rounding);
    let a = if h != 0 { add(acc, h, mode, c) } else { acc };
    narrow_input(a, e, mode, c)
}

/// A 32-bit value (two words on the chip: high then unsigned low) added to
/// the accumulator the way `ADDH hi` then `ADDS lo` do it: two ALU adds, each
/// with its own overflow handling.
#[inline(always)]
pub fn add_double(acc: i32, v: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    let hi = (v >> 16) << 16;
    let lo = v & 0xFFFF;
    let a = add(acc, hi, mode, c);
    add(a, lo, mode, c)
}

/// `SUBH hi` then `SUBS lo`.
#[inline(always)]
pub fn sub_double(acc: i32, v: i32, mode: Overflow, c: &mut CounterSet) -> i32 {
    let hi = (v >> 16) << 16;
    let lo = v & 0xFFFF;
    let a = sub(acc, hi, mode, c);
    sub(a, lo, mode, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn add_saturates_or_wraps_and_counts() {
        let mut c = CounterSet::default();
        assert_eq!(add(i32::MAX, 1, Overflow::Saturate, &mut c), i32::MAX);
        assert_eq!(add(i32::MAX, 1, Overflow::Wrap, &mut c), i32::MIN);
        assert_eq!(sub(i32::MIN, 1, Overflow::Saturate, &mut c), i32::MIN);
        assert_eq!((c.saturations, c.wraps), (2, 1));
    }

    #[test]
    fn narrow_truncates_toward_minus_infinity_and_rounds_half_up() {
        let mut c = CounterSet::default();
        assert_eq!(narrow(-3, 1, true, &mut c), -2);
        assert_eq!(
            store16(3, 1, Rounding::RoundHalfUp, Overflow::Wrap, &mut c),
            2
        );
        assert_eq!(
            store16(0x18000, 1, Rounding::Truncate, Overflow::Wrap, &mut c),
            -16384
        );
        assert_eq!(c.wraps, 1);
    }

    #[test]
    fn input_store_saturates_in_the_high_word_or_wraps_as_today() {
        let mut c = CounterSet::default();
        // In range: the same bits as the plain narrow, nothing counted.
        assert_eq!(
            narrow_input(-12345 << 3, 3, Overflow::Saturate, &mut c),
            -12345
        );
        assert_eq!(
            narrow_input(0x7FFF << 3, 3, Overflow::Saturate, &mut c),
            0x7FFF
        );
        assert_eq!(c, CounterSet::default());
        assert_eq!(
            narrow_input(0x8000 << 3, 3, Overflow::Saturate, &mut c),
            i16::MAX
        );
        assert_eq!(
            narrow_input(-0x8001 << 3, 3, Overflow::Saturate, &mut c),
            i16::MIN
        );
        assert_eq!(
            narrow_input(i32::MIN, 0, Overflow::Saturate, &mut c),
            i16::MIN
        );
        assert!(c.saturations >= 3 && c.wraps == 0);
        let mut w = CounterSet::default();
        assert_eq!(
            narrow_input(0x8000 << 3, 3, Overflow::Wrap, &mut w),
            i16::MIN
        );
        assert_eq!((w.wraps, w.saturations), (1, 0));
    }
}
