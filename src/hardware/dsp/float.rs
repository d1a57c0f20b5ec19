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
use crate::net::ScalarNetwork;
use crate::predict::Quantity;

/// The network in `f32`: the crate's one forward pass, generic over the
/// scalar ([`crate::net::Scalar`]), with every weight rounded to `f32`.
pub type FloatNetwork = ScalarNetwork<f32>;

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
    let shape = net.shape();
    for (k, pair) in shape.windows(2).enumerate() {
        let (inputs, outputs) = (pair[0] as u64, pair[1] as u64);
        cycles[k + 1] +=
            outputs * (c.unit_overhead as u64 + inputs * c.mac as u64 + c.sigmoid as u64);
    }
    let out = net.forward(d.map(|v| v * inv_rho)) * rho;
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
