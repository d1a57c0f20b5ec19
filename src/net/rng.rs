//! The random numbers of training: SplitMix64, the generator the C peer in
//! `docs/peer/train_reference.c` uses, drawn the same way, so that both programs start from
//! the same weights and present the patterns in the same orders for a seed.
//!
//! - `next_u64`: Steele, Lea and Flood's SplitMix64 (2014);
//! - uniform in `[0, 1)`: `(next_u64 >> 11) * 2^-53`;
//! - Fisher-Yates from the last index down, `j = floor(u * (i + 1))`.
//!
//! It is written out here (ten lines) rather than taken from a crate so that
//! the exact draws are part of our documented file format, not of a crate's
//! minor version.

/// SplitMix64: a 64-bit state advanced by the golden-ratio increment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[-scale, scale)`.
    pub fn next_symmetric(&mut self, scale: f64) -> f64 {
        scale * (2.0 * self.next_unit() - 1.0)
    }

    /// Shuffles `items` in place (Fisher-Yates, last index first).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = (self.next_unit() * (i + 1) as f64) as usize;
            items.swap(i, j);
        }
    }
}

/// The generator as a `rand` source, so that `rand_distr`'s samplers
/// (the analog model's ziggurat normal) draw from the same documented
/// stream: a `u64` is one [`SplitMix64::next_u64`], a `u32` its high half.
impl rand::rand_core::TryRng for SplitMix64 {
    type Error = std::convert::Infallible;

    fn try_next_u32(&mut self) -> Result<u32, Self::Error> {
        Ok((SplitMix64::next_u64(self) >> 32) as u32)
    }

    fn try_next_u64(&mut self) -> Result<u64, Self::Error> {
        Ok(SplitMix64::next_u64(self))
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Self::Error> {
        for chunk in dst.chunks_mut(8) {
            let bytes = SplitMix64::next_u64(self).to_le_bytes();
            chunk.copy_from_slice(&bytes[..chunk.len()]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_output_matches_the_published_splitmix64_vector() {
        // Seed 1234567: first output 6457827717110365317 (the reference
        // sequence of Vigna's splitmix64.c).
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
    }
}
