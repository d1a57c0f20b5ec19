//! The 32-bit float model of the TMS320C30/C40: every operation of the
//! predictor step in IEEE-754 binary32 (`f32`), in the order of the f64
//! reference, and its cost from the chip file's operation cycles.
//!
//! TI's C3x/C4x float is not IEEE: an 8-bit two's-complement exponent and a
//! 24-bit two's-complement mantissa (32-bit word), computed in 40-bit
//! extended registers (32-bit mantissa) and truncated, not rounded to
//! nearest, when stored. Modelling binary32 with round-to-nearest gives
//! about one bit less error per operation than the stored TI format would
//! have in memory and about eight bits more than the registers keep; both
//! are far below the network's own error (see `docs/dsp.md`).

use super::FloatCycles;
use crate::net::Network;
use crate::predict::Quantity;

/// The network in `f32`.
#[derive(Clone, Debug)]
pub struct FloatNetwork {
    /// Per layer: `(inputs, outputs, weights row-major, biases)`.
    pub layers: Vec<(usize, usize, Vec<f32>, Vec<f32>)>,
}

impl FloatNetwork {
    /// Rounds every weight to `f32`.
    pub fn new(network: &Network) -> Self {
        FloatNetwork {
            layers: network
                .layers()
                .iter()
                .map(|l| {
                    let w = (0..l.outputs())
                        .flat_map(|i| (0..l.inputs()).map(move |j| l.weight(i, j) as f32))
                        .collect();
                    let b = l.biases().iter().map(|&b| b as f32).collect();
                    (l.inputs(), l.outputs(), w, b)
                })
                .collect(),
        }
    }
}

/// The bipolar sigmoid in `f32`: `-m / (2 + m)` with `m = expm1(-|x|)`, sign of `x`.
pub fn sigmoid_f32(x: f32) -> f32 {
    let m = (-x.abs().min(40.0)).exp_m1();
    (-m / (2.0 + m)).copysign(x)
}

/// One module in `f32`; adds its cycles to `cycles` (per stage).
pub fn run_module(
    net: &FloatNetwork,
    q: Quantity,
    history: &[f64; 6],
    rho: f64,
    period: f64,
    c: &FloatCycles,
    cycles: &mut [u64],
) -> f64 {
    let p: [f32; 6] = std::array::from_fn(|k| history[k] as f32);
    let inv_rho = (1.0 / rho) as f32;
    let rho = rho as f32;
    let n = q.samples_needed() as u64;
    let d: [f32; 3] = match q {
        Quantity::Position => [p[0] - p[1], p[1] - p[2], p[2] - p[3]],
        Quantity::Velocity => std::array::from_fn(|j| p[j] - 2.0 * p[j + 1] + p[j + 2]),
        Quantity::Acceleration => {
            std::array::from_fn(|j| p[j] - 3.0 * p[j + 1] + 3.0 * p[j + 2] - p[j + 3])
        }
    };
    let adds = match q {
        Quantity::Position => 3,
        Quantity::Velocity => 9,
        Quantity::Acceleration => 18,
    };
    cycles[0] += c.module_overhead as u64 + (n + 3) * c.memory as u64 + (adds + 3) * c.op as u64;
    let mut x: Vec<f32> = d.iter().map(|&v| v * inv_rho).collect();
    for (k, (inputs, outputs, w, b)) in net.layers.iter().enumerate() {
        let mut y = Vec::with_capacity(*outputs);
        for i in 0..*outputs {
            let mut s = b[i];
            for j in 0..*inputs {
                s += w[i * inputs + j] * x[j];
            }
            y.push(sigmoid_f32(s));
        }
        cycles[k + 1] += *outputs as u64
            * (c.unit_overhead as u64 + *inputs as u64 * c.mac as u64 + c.sigmoid as u64);
        x = y;
    }
    let out = x[0] * rho;
    let post = cycles.len() - 1;
    let v = match q {
        Quantity::Position => {
            cycles[post] += 2 * c.op as u64 + 2 * c.memory as u64;
            p[0] + out
        }
        Quantity::Velocity => {
            cycles[post] += 3 * c.op as u64 + 3 * c.memory as u64;
            (p[0] - p[1] + out) * (1.0 / period) as f32
        }
        Quantity::Acceleration => {
            cycles[post] += 5 * c.op as u64 + 4 * c.memory as u64;
            (p[0] - 2.0 * p[1] + p[2] + out) * (1.0 / (period * period)) as f32
        }
    };
    v as f64
}
