//! The transfer curve of the chip file, ready to evaluate.

use super::*;

/// The transfer curve of the chip file, ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    table: Option<CurveTable>,
}

/// The interpolant as one cubic per interval in the local coordinate
/// `s` in [0, 1): `u(s) = c[0] + s (c[1] + s (c[2] + s c[3]))`, the Hermite
/// form expanded once at build time so that an evaluation is an index and
/// a Horner step.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CurveTable {
    x0: f64,
    inv_h: f64,
    first: f64,
    last: f64,
    cubics: Vec<[f64; 4]>,
}

impl Curve {
    /// Prepares `curve` (for a table, the Fritsch-Carlson slopes).
    pub fn new(curve: &TransferCurve) -> Self {
        match curve {
            TransferCurve::Logistic => Curve { table: None },
            TransferCurve::Table { x_max, u } => {
                let n = u.len();
                let h = 2.0 * x_max / (n - 1) as f64;
                let delta: Vec<f64> = u.windows(2).map(|w| (w[1] - w[0]) / h).collect();
                let mut m = vec![0.0; n];
                m[0] = delta[0];
                m[n - 1] = delta[n - 2];
                for k in 1..n - 1 {
                    let (a, b) = (delta[k - 1], delta[k]);
                    // Harmonic mean of the neighbouring secants (equal
                    // spacing); zero at a flat step or an extremum keeps
                    // the interpolant monotone.
                    m[k] = if a * b <= 0.0 {
                        0.0
                    } else {
                        2.0 * a * b / (a + b)
                    };
                }
                // Hermite basis h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s,
                // h01 = -2s^3 + 3s^2, h11 = s^3 - s^2, collected by power.
                let cubics = (0..n - 1)
                    .map(|k| {
                        let (u0, u1) = (u[k], u[k + 1]);
                        let (d0, d1) = (h * m[k], h * m[k + 1]);
                        [
                            u0,
                            d0,
                            -3.0 * u0 - 2.0 * d0 + 3.0 * u1 - d1,
                            2.0 * u0 + d0 - 2.0 * u1 + d1,
                        ]
                    })
                    .collect();
                Curve {
                    table: Some(CurveTable {
                        x0: -x_max,
                        inv_h: 1.0 / h,
                        first: u[0],
                        last: u[n - 1],
                        cubics,
                    }),
                }
            }
        }
    }

    /// The output fraction of the swing at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match &self.table {
            None => 1.0 / (1.0 + (-x).exp()),
            Some(t) => t.view().eval(x),
        }
    }

    /// `out[i] = eval(gain[i] (out[i] + offset[i]))` for every unit of a
    /// layer (the same bits, four units at a time where AVX2 runs).
    pub fn eval_layer(&self, gain: &[f64], offset: &[f64], out: &mut [f64]) {
        match &self.table {
            None => {
                for ((o, &g), &off) in out.iter_mut().zip(gain).zip(offset) {
                    *o = self.eval(g * (*o + off));
                }
            }
            Some(t) => t.view().eval_layer(gain, offset, out),
        }
    }
}

impl CurveTable {
    fn view(&self) -> kernel::Table<'_> {
        kernel::Table {
            x0: self.x0,
            inv_h: self.inv_h,
            first: self.first,
            last: self.last,
            cubics: &self.cubics,
        }
    }
}
