//! The overflow vocabulary every fixed-point model and chip file shares, in
//! the `fixed` crate's spirit: what a register does when a result leaves its
//! range is always said, never implied. Models count every overflow in their
//! [`super::Counters`] whichever behaviour the file picks.

use serde::{Deserialize, Serialize};

/// The largest magnitude, in LSBs of a word's format, that a weight or bias
/// may have before any clipping rule applies: 2^53, where f64 stops holding
/// every integer, so a value past it says nothing a word could keep. Every
/// part with word formats (the CNU, the DSPs) refuses such a value whatever
/// its `saturate_weights` says.
pub const EXACT_LSBS: f64 = 9_007_199_254_740_992.0;

/// What a register or accumulator does when a result leaves its range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Overflow {
    /// Clamp to the most positive or most negative value (the C25's OVM = 1).
    Saturate,
    /// Keep the low bits: two's-complement wrap-around (OVM = 0).
    Wrap,
}
