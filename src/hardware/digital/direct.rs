//! A direct evaluator of a [`QuantizedNetwork`]: the integer network
//! computed node by node, input by input, as the arithmetic is defined, with
//! no units, slots, chains or buses, and with its own arithmetic (128-bit
//! sums reduced by Euclidean division rather than the unit model's shifts
//! and masks). The mapped, cascaded array must agree with it bit for bit,
//! and on every overflow count.

use super::arith::{Overflow, Rounding};
use super::program::QuantizedNetwork;
use crate::hardware::cost::Counters;
use crate::{Error, Result};

/// The direct evaluator of one quantised network.
#[derive(Clone, Copy, Debug)]
pub struct DirectEvaluator<'a> {
    net: &'a QuantizedNetwork,
}

impl<'a> DirectEvaluator<'a> {
    /// An evaluator of `net`.
    pub fn new(net: &'a QuantizedNetwork) -> Self {
        DirectEvaluator { net }
    }

    /// Every layer's output words for the input words `input` (one
    /// network); overflows and clipped indices are counted in `counters`
    /// under `layer 1`, `layer 2`, ...
    pub fn trace(&self, input: &[i64], counters: &mut Counters) -> Result<Vec<Vec<i64>>> {
        let net = self.net;
        if input.len() != net.inputs() {
            return Err(Error::invalid(
                "direct evaluator",
                "input",
                format!("{} words for {} inputs", input.len(), net.inputs()),
            ));
        }
        let modulus: i128 = 1i128 << net.accumulator_bits;
        let lo = -modulus / 2;
        let hi = modulus / 2 - 1;
        let table = &net.table;
        let idx_lo = -(1i128 << (table.index_bits - 1));
        let idx_hi = -idx_lo - 1;
        let mut trace = Vec::with_capacity(net.layers.len());
        let mut x: Vec<i64> = input.to_vec();
        for (k, layer) in net.layers.iter().enumerate() {
            let stage = counters.stage(&format!("layer {}", k + 1));
            let divisor: i128 = 1i128 << layer.shift;
            let mut y = Vec::with_capacity(layer.nodes);
            for node in 0..layer.nodes {
                let mut acc = layer.biases[node] as i128;
                for (j, &xj) in x.iter().enumerate() {
                    acc += layer.weights[node * layer.inputs + j] as i128 * xj as i128;
                    if acc < lo || acc > hi {
                        match net.overflow {
                            Overflow::Saturate => {
                                stage.saturations += 1;
                                acc = if acc < lo { lo } else { hi };
                            }
                            Overflow::Wrap => {
                                stage.wraps += 1;
                                acc = (acc - lo).rem_euclid(modulus) + lo;
                            }
                        }
                    }
                }
                let q = acc.div_euclid(divisor);
                let r = acc.rem_euclid(divisor);
                let mut index = match net.rounding {
                    Rounding::Truncate => q,
                    Rounding::RoundHalfUp => q + i128::from(divisor > 1 && 2 * r >= divisor),
                    Rounding::RoundHalfEven => {
                        q + i128::from(
                            divisor > 1 && (2 * r > divisor || (2 * r == divisor && q % 2 != 0)),
                        )
                    }
                };
                if index < idx_lo || index > idx_hi {
                    stage.clipped += 1;
                    index = index.clamp(idx_lo, idx_hi);
                }
                y.push(table.entries[(index - idx_lo) as usize]);
            }
            trace.push(y.clone());
            x = y;
        }
        Ok(trace)
    }

    /// The output words of the network for `input`.
    pub fn evaluate(&self, input: &[i64], counters: &mut Counters) -> Result<Vec<i64>> {
        Ok(self.trace(input, counters)?.pop().unwrap_or_default())
    }
}
