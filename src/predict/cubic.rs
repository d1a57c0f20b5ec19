//! The two cubic displacement maps of Appendix A.
//!
//! With backward differences `D1 = p0 - p1`, `D2 = p1 - p2`, `D3 = p2 - p3`
//! the paper estimates `gamma0 = D1/T`, `beta0 = (D1 - D2)/T^2` and
//! `alpha0 = (D1 - 2 D2 + D3)/T^3` and evaluates its cubic one period ahead:
//! `D_next = D1 + (D1 - D2)/2 + (D1 - 2 D2 + D3)/6 = 5/3 D1 - 5/6 D2 + 1/6 D3`.
//! Backward differences estimate the derivatives half a period back, so this
//! lags under acceleration (by `a T^2 / 2`). Exact cubic (Newton backward)
//! extrapolation through the same four points is `3 D1 - 3 D2 + D3`.

use super::DisplacementMap;

/// The paper's cubic predictor: `D_next = D1 + (D1 - D2)/2 + (D1 - 2 D2 + D3)/6`.
///
/// This is what the network is trained to reproduce (Appendix C).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PaperCubic;

impl PaperCubic {
    /// The map written the way the paper writes it, term by term.
    pub fn next_difference(d1: f64, d2: f64, d3: f64) -> f64 {
        d1 + (d1 - d2) / 2.0 + (d1 - 2.0 * d2 + d3) / 6.0
    }
}

impl DisplacementMap for PaperCubic {
    fn displacement(&self, [d1, d2, d3]: [f64; 3]) -> f64 {
        Self::next_difference(d1, d2, d3)
    }
}

/// Exact cubic extrapolation through the four latest points:
/// `D_next = 3 D1 - 3 D2 + D3` (the third difference is held constant).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExactCubic;

impl DisplacementMap for ExactCubic {
    fn displacement(&self, [d1, d2, d3]: [f64; 3]) -> f64 {
        3.0 * d1 - 3.0 * d2 + d3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_cubic_has_the_coefficients_of_the_notes() {
        let (d1, d2, d3) = (0.3, -0.7, 1.9);
        let direct = 5.0 / 3.0 * d1 - 5.0 / 6.0 * d2 + 1.0 / 6.0 * d3;
        assert!((PaperCubic.displacement([d1, d2, d3]) - direct).abs() < 1e-15);
    }

    #[test]
    fn exact_cubic_holds_the_third_difference() {
        // D = 1, 4, 9 (p = n^3 / 3-ish): second differences 3, 5 -> third 2 held.
        let next = ExactCubic.displacement([9.0, 4.0, 1.0]);
        assert_eq!(next, 16.0);
    }
}
