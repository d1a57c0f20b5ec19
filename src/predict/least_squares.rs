//! Least-squares polynomial predictors over the paper's six-sample window:
//! fit a line, a quadratic or a cubic to the six latest samples and evaluate
//! the fit (and its derivatives) `K` periods ahead. Each is a fixed six-tap
//! FIR filter per DOF and per quantity.
//!
//! # Derivation
//! Time is counted in periods from the latest sample: sample `k` (`k = 0` the
//! latest, `k = 5` the oldest) is at `s_k = -k`. A polynomial of degree `d`,
//! `q(s) = c_0 + c_1 s + ... + c_d s^d`, fitted by least squares to the
//! values `p_k`, has coefficients `c = (V^T V)^-1 V^T p` with the Vandermonde
//! matrix `V[k][j] = s_k^j`. The matrix `C = (V^T V)^-1 V^T` depends only on the
//! six abscissae, so every coefficient is a fixed linear combination (an FIR
//! filter) of the window: [`coefficient_filters`] gives `C` with the exact
//! rational entries (computed in exact arithmetic; the line's are
//! `c_1 = sum_k (2.5 - k) p_k / 17.5` and `c_0 = mean(p) - 2.5 c_1` from the
//! textbook formula). The prediction `K` periods ahead is `q(K)`, so its
//! weights are `w_k = sum_j K^j C[j][k]`; the velocity `q'(K) / T` has weights
//! `sum_j j K^(j-1) C[j][k] / T`, the acceleration `q''(K) / T^2`
//! `sum_j j (j-1) K^(j-2) C[j][k] / T^2`. One period ahead, the position
//! weights (latest sample first) are
//!
//! | fit | `w_0 .. w_5` |
//! |---|---|
//! | line | 2/3, 7/15, 4/15, 1/15, -2/15, -1/3 |
//! | quadratic | 3/2, 3/10, -2/5, -3/5, -3/10, 1/2 |
//! | cubic | 8/3, -4/3, -4/3, 1/3, 4/3, -2/3 |
//!
//! Each row sums to 1 and reproduces every polynomial of its degree exactly
//! (`sum_k w_k (-k)^j = 1` for `j <= d`), and no polynomial of degree `d + 1`
//! (`sum_k w_k (-k)^(d+1) != 1`): the line gives `-25/3` against 1 for
//! `s^2`, the quadratic `-121/5` for `s^3`, the cubic `-71` for `s^4`.
//!
//! Velocity and acceleration are the fitted polynomial's derivatives at the
//! predicted instant, not the backward differences of the paper's modules; a
//! line predicts zero acceleration.

use super::{DofSet, Prediction, WINDOW_LEN, Window};
use crate::{Error, Result};

/// Degree of the fitted polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FitDegree {
    /// A straight line (degree 1).
    Line,
    /// A parabola (degree 2).
    Quadratic,
    /// A cubic (degree 3).
    Cubic,
}

impl FitDegree {
    /// The degree as a number (1, 2 or 3).
    pub fn degree(self) -> usize {
        match self {
            FitDegree::Line => 1,
            FitDegree::Quadratic => 2,
            FitDegree::Cubic => 3,
        }
    }
}

const LINE: [[f64; 6]; 2] = [
    [
        11.0 / 21.0,
        8.0 / 21.0,
        5.0 / 21.0,
        2.0 / 21.0,
        -1.0 / 21.0,
        -4.0 / 21.0,
    ],
    [
        1.0 / 7.0,
        3.0 / 35.0,
        1.0 / 35.0,
        -1.0 / 35.0,
        -3.0 / 35.0,
        -1.0 / 7.0,
    ],
];

const QUADRATIC: [[f64; 6]; 3] = [
    [
        23.0 / 28.0,
        9.0 / 28.0,
        0.0,
        -1.0 / 7.0,
        -3.0 / 28.0,
        3.0 / 28.0,
    ],
    [
        33.0 / 56.0,
        -1.0 / 280.0,
        -23.0 / 70.0,
        -27.0 / 70.0,
        -7.0 / 40.0,
        17.0 / 56.0,
    ],
    [
        5.0 / 56.0,
        -1.0 / 56.0,
        -1.0 / 14.0,
        -1.0 / 14.0,
        -1.0 / 56.0,
        5.0 / 56.0,
    ],
];

const CUBIC: [[f64; 6]; 4] = [
    [
        121.0 / 126.0,
        8.0 / 63.0,
        -1.0 / 9.0,
        -2.0 / 63.0,
        11.0 / 126.0,
        -2.0 / 63.0,
    ],
    [
        925.0 / 756.0,
        -337.0 / 378.0,
        -158.0 / 189.0,
        23.0 / 189.0,
        77.0 / 108.0,
        -125.0 / 378.0,
    ],
    [
        55.0 / 126.0,
        -127.0 / 252.0,
        -22.0 / 63.0,
        13.0 / 63.0,
        59.0 / 126.0,
        -65.0 / 252.0,
    ],
    [
        5.0 / 108.0,
        -7.0 / 108.0,
        -1.0 / 27.0,
        1.0 / 27.0,
        7.0 / 108.0,
        -5.0 / 108.0,
    ],
];

/// The rows of `C = (V^T V)^-1 V^T` for `degree`: row `j` maps the window
/// (latest sample first) to the coefficient of `s^j` of the fit, with `s` in
/// periods from the latest sample.
pub fn coefficient_filters(degree: FitDegree) -> &'static [[f64; 6]] {
    match degree {
        FitDegree::Line => &LINE,
        FitDegree::Quadratic => &QUADRATIC,
        FitDegree::Cubic => &CUBIC,
    }
}

/// The six-tap FIR weights (latest sample first) of one fit `K` periods
/// ahead: position, velocity (per second) and acceleration (per second
/// squared).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirWeights {
    /// `p(t0 + K T) = sum_k position[k] p_k`.
    pub position: [f64; 6],
    /// `v(t0 + K T) = sum_k velocity[k] p_k`.
    pub velocity: [f64; 6],
    /// `a(t0 + K T) = sum_k acceleration[k] p_k`.
    pub acceleration: [f64; 6],
}

impl FirWeights {
    /// The weights of the `degree` fit `horizon` periods ahead at a sampling
    /// period of `period` seconds.
    pub fn new(degree: FitDegree, horizon: usize, period: f64) -> Result<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid(
                "least-squares predictor",
                "period",
                format!("{period} s is not a positive sampling period"),
            ));
        }
        if horizon == 0 {
            return Err(Error::invalid(
                "least-squares predictor",
                "horizon",
                "0 periods: must be at least 1",
            ));
        }
        let c = coefficient_filters(degree);
        let s = horizon as f64;
        let mut w = FirWeights {
            position: [0.0; 6],
            velocity: [0.0; 6],
            acceleration: [0.0; 6],
        };
        for k in 0..WINDOW_LEN {
            let (mut pos, mut vel, mut acc) = (0.0, 0.0, 0.0);
            for (j, row) in c.iter().enumerate() {
                let jf = j as f64;
                pos += s.powi(j as i32) * row[k];
                if j >= 1 {
                    vel += jf * s.powi(j as i32 - 1) * row[k];
                }
                if j >= 2 {
                    acc += jf * (jf - 1.0) * s.powi(j as i32 - 2) * row[k];
                }
            }
            w.position[k] = pos;
            w.velocity[k] = vel / period;
            w.acceleration[k] = acc / (period * period);
        }
        Ok(w)
    }
}

fn dot(w: &[f64; 6], p: &[f64; 6]) -> f64 {
    w.iter().zip(p).map(|(a, b)| a * b).sum()
}

/// A least-squares polynomial predictor fed one sample at a time: it predicts
/// once the six samples of its window are in.
#[derive(Clone, Debug)]
pub struct LeastSquares {
    degree: FitDegree,
    weights: FirWeights,
    window: Window,
    horizon: usize,
}

impl LeastSquares {
    /// A `degree` fit over the window of `dofs`, `horizon` periods ahead at
    /// `period` seconds.
    pub fn new(degree: FitDegree, dofs: DofSet, period: f64, horizon: usize) -> Result<Self> {
        Ok(LeastSquares {
            degree,
            weights: FirWeights::new(degree, horizon, period)?,
            window: Window::with_dofs(dofs),
            horizon,
        })
    }

    /// The degree of the fit.
    pub fn degree(&self) -> FitDegree {
        self.degree
    }

    /// The FIR weights it applies.
    pub fn weights(&self) -> &FirWeights {
        &self.weights
    }

    /// How many periods ahead it predicts.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The window as it stands.
    pub fn window(&self) -> &Window {
        &self.window
    }

    /// The prediction from a full window (angles on the branch of the latest
    /// sample).
    pub fn predict(&self, window: &Window, out: &mut Prediction) -> Result<()> {
        if !window.is_full() {
            return Err(Error::invalid(
                "window",
                "samples",
                format!("{} samples in, 6 needed", window.len()),
            ));
        }
        out.dofs = window.dofs().len();
        for i in 0..out.dofs {
            let p = window.history(i);
            out.position[i] = dot(&self.weights.position, p) + window.branch_offset(i);
            out.velocity[i] = dot(&self.weights.velocity, p);
            out.acceleration[i] = dot(&self.weights.acceleration, p);
        }
        Ok(())
    }

    /// Forgets every sample.
    pub fn restart(&mut self) {
        self.window.clear();
    }

    /// Pushes one sample; returns the prediction once the window is full.
    pub fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        self.window.push(values)?;
        if !self.window.is_full() {
            return Ok(None);
        }
        let mut out = Prediction::new(values.len());
        self.predict(&self.window, &mut out)?;
        Ok(Some(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_step_weights_are_the_rationals_of_the_table() {
        let want: [[f64; 6]; 3] = [
            [
                2.0 / 3.0,
                7.0 / 15.0,
                4.0 / 15.0,
                1.0 / 15.0,
                -2.0 / 15.0,
                -1.0 / 3.0,
            ],
            [1.5, 0.3, -0.4, -0.6, -0.3, 0.5],
            [
                8.0 / 3.0,
                -4.0 / 3.0,
                -4.0 / 3.0,
                1.0 / 3.0,
                4.0 / 3.0,
                -2.0 / 3.0,
            ],
        ];
        for (d, w) in [FitDegree::Line, FitDegree::Quadratic, FitDegree::Cubic]
            .into_iter()
            .zip(want)
        {
            let got = FirWeights::new(d, 1, 0.02).unwrap().position;
            for k in 0..6 {
                assert!((got[k] - w[k]).abs() < 1e-14, "{d:?} w{k}: {}", got[k]);
            }
        }
    }
}
