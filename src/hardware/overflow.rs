//! The overflow vocabulary every fixed-point model and chip file shares, in
//! the `fixed` crate's spirit: what a register does when a result leaves its
//! range is always said, never implied. Models count every overflow in their
//! [`super::Counters`] whichever behaviour the file picks.

use serde::{Deserialize, Serialize};

/// What a register or accumulator does when a result leaves its range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Overflow {
    /// Clamp to the most positive or most negative value (the C25's OVM = 1).
    Saturate,
    /// Keep the low bits: two's-complement wrap-around (OVM = 0).
    Wrap,
}
