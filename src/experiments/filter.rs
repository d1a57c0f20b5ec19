//! The cubic predictors seen as linear filters, and the error variance that
//! measurement noise causes through them.
//!
//! With a linear displacement map every module output is a fixed linear
//! combination of the six latest samples: `out = sum_j c_j p_j`. For the
//! paper's cubic position module
//! `p0 + 5/3 D1 - 5/6 D2 + 1/6 D3 = 8/3 p0 - 5/2 p1 + p2 - 1/6 p3`,
//! so independent noise of variance `s^2` on every sample gives the
//! prediction a noise variance of `(64/9 + 25/4 + 1 + 1/36) s^2 = 14.39 s^2`
//! (`518/36`). The truth side (the clean path) carries no noise, so the error
//! variance is that plus the variance of the noise-free model error along the
//! path. Uniform noise on `[-A, A]` has `s^2 = A^2 / 3`.

use crate::motion::NoiseDistribution;
use crate::predict::{DisplacementMap, Quantity};

/// The coefficients `c_j` on `p_j` (`p0` latest) of a module with a linear
/// map: found by running the module on unit samples (rho does not matter for
/// a linear map). Velocity coefficients are per second, acceleration ones per
/// second squared.
pub fn filter_coefficients(
    quantity: Quantity,
    map: &impl DisplacementMap,
    period: f64,
) -> [f64; 6] {
    let zero = quantity.run(&[0.0; 6], 1.0, period, map);
    std::array::from_fn(|j| {
        let mut p = [0.0; 6];
        p[j] = 1.0;
        quantity.run(&p, 1.0, period, map) - zero
    })
}

/// `sum_j c_j^2`: the factor by which a module multiplies the variance of
/// independent per-sample noise.
pub fn noise_gain(quantity: Quantity, map: &impl DisplacementMap, period: f64) -> f64 {
    filter_coefficients(quantity, map, period)
        .iter()
        .map(|c| c * c)
        .sum()
}

/// The error variance that noise of maximum `amplitude` (any unit) adds to
/// the paper's cubic module for `quantity`, in that unit squared (per second
/// squared for velocity, per second to the fourth for acceleration).
pub fn cp_noise_variance(
    quantity: Quantity,
    distribution: NoiseDistribution,
    amplitude: f64,
    period: f64,
) -> f64 {
    noise_gain(quantity, &crate::predict::PaperCubic, period) * distribution.variance(amplitude)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::{ExactCubic, PaperCubic};

    #[test]
    fn paper_cubic_position_coefficients_are_the_derived_fractions() {
        let c = filter_coefficients(Quantity::Position, &PaperCubic, 0.04);
        let expected = [8.0 / 3.0, -2.5, 1.0, -1.0 / 6.0, 0.0, 0.0];
        for (a, b) in c.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{c:?}");
        }
        let gain = noise_gain(Quantity::Position, &PaperCubic, 0.04);
        assert!((gain - 518.0 / 36.0).abs() < 1e-12);
        assert!((noise_gain(Quantity::Position, &ExactCubic, 0.04) - 69.0).abs() < 1e-12);
    }

    #[test]
    fn velocity_coefficients_sum_to_zero() {
        let t = 0.04;
        let c = filter_coefficients(Quantity::Velocity, &PaperCubic, t);
        let expected = [8.0 / 3.0, -31.0 / 6.0, 3.5, -7.0 / 6.0, 1.0 / 6.0, 0.0];
        for (a, b) in c.iter().zip(expected) {
            assert!((a * t - b).abs() < 1e-9, "{c:?}");
        }
    }
}
