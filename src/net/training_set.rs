//! The training set of Section IV.B and Appendix C: 333 triplets of
//! successive displacements in degrees, `D1` from 18 down to -18 in steps of
//! one degree, `D2` in `D1 + 1, D1, D1 - 1` and `D3` in `D2 + 1, D2, D2 - 1`
//! (that order), with targets from the paper's cubic model, all divided by
//! `rho = 22.5` so that they lie in about `-0.8 .. 0.8`.

use crate::predict::PaperCubic;

/// The normalisation factor of the paper's training data (degrees).
pub const PAPER_RHO: f64 = 22.5;

/// One training pattern, normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pattern {
    /// `(D1, D2, D3) / rho`, latest first.
    pub inputs: [f64; 3],
    /// `cubic(D1, D2, D3) / rho`.
    pub target: f64,
}

/// The patterns and the normalisation they were made with.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainingSet {
    /// Patterns in Appendix C's order.
    pub patterns: Vec<Pattern>,
    /// The normalisation factor.
    pub rho: f64,
}

impl TrainingSet {
    /// The paper's 333 patterns.
    pub fn paper() -> Self {
        Self::with_range(18, PAPER_RHO)
    }

    /// The same construction for `D1` in `-max_step ..= max_step` degrees.
    pub fn with_range(max_step: i32, rho: f64) -> Self {
        let mut patterns = Vec::with_capacity(9 * (2 * max_step as usize + 1));
        for d1 in (-max_step..=max_step).rev() {
            for a in [1, 0, -1] {
                let d2 = d1 + a;
                for b in [1, 0, -1] {
                    let d3 = d2 + b;
                    let (d1, d2, d3) = (d1 as f64, d2 as f64, d3 as f64);
                    patterns.push(Pattern {
                        inputs: [d1 / rho, d2 / rho, d3 / rho],
                        target: PaperCubic::next_difference(d1, d2, d3) / rho,
                    });
                }
            }
        }
        TrainingSet { patterns, rho }
    }

    /// Number of patterns.
    pub fn len(&self) -> usize {
        self.patterns.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.patterns.is_empty()
    }
}
