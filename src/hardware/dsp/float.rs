//! The 32-bit float model of the TMS320C30/C40 and the Motorola DSP96002:
//! every operation of the predictor step in IEEE-754 binary32 (`f32`), in
//! the order of the f64 reference, and its cost from the chip file's
//! operation cycles: per unit, from the explicit instruction sequence the
//! chip file lists ([`FloatInstruction`]), per sigmoid either the exact
//! evaluation's cycles or a table-driven sigmoid ([`FloatSigmoidTable`]).
//!
//! TI's C3x/C4x float is not IEEE: an 8-bit two's-complement exponent and a
//! 24-bit two's-complement mantissa (32-bit word), computed in 40-bit
//! extended registers (32-bit mantissa) and truncated, not rounded to
//! nearest, when stored. Modelling binary32 with round-to-nearest gives
//! about one bit less error per operation than the stored TI format would
//! have in memory and about eight bits more than the registers keep; both
//! are far below the network's own error (see `docs/float-dsp.md`). The
//! DSP96002 computes IEEE single precision natively (its registers keep
//! more bits: single-extended); binary32 is the format it stores.

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::FloatCycles;
use crate::Result;
use crate::hardware::check;
use crate::net::ScalarNetwork;
use crate::predict::Quantity;

/// The network in `f32`: the crate's one forward pass, generic over the
/// scalar ([`crate::net::Scalar`]), with every weight rounded to `f32`.
pub type FloatNetwork = ScalarNetwork<f32>;

/// How many times an instruction of a unit's sequence runs for a unit of
/// `n` inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Times {
    /// Once per unit.
    Once,
    /// `n` times (one per input).
    PerInput,
    /// `n - 1` times: the repeated body of an inner product whose first
    /// product is computed before the repeat (`RPTS n-2` on the C3x/C4x,
    /// `REP #n-1` on the DSP96002).
    InputsMinusOne,
}

impl Times {
    /// Executions for a unit of `inputs` inputs.
    pub fn count(self, inputs: u64) -> u64 {
        match self {
            Times::Once => 1,
            Times::PerInput => inputs,
            Times::InputsMinusOne => inputs.saturating_sub(1),
        }
    }
}

/// One instruction of a unit's sequence or of the table sigmoid, as the
/// part's assembler would write it, with its cycles (each sourced in the
/// chip file under `dsp.float_cycles.<list>[k]`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloatInstruction {
    /// The instruction in the part's assembly syntax (documentation only).
    pub asm: String,
    /// Cycles per execution.
    pub cycles: u32,
    /// Executions per unit (`Once` where not given).
    #[serde(default = "once")]
    pub times: Times,
}

fn once() -> Times {
    Times::Once
}

/// A table-driven bipolar sigmoid in binary32: `entries` values of
/// `f(x_k)`, `x_k = k * range / (entries - 1)`, linear interpolation
/// between them, `f` odd, `+-f(range)` beyond `range`.
///
/// The arithmetic, each step rounded to `f32` (round to nearest):
/// `a = |s|`, `t = min(a * inv_h, entries - 1)` with
/// `inv_h = f32((entries - 1) / range)`, `k = floor(t)`, `u = t - k`,
/// `y = T[k] + u * (T[k+1] - T[k])`, result `y` with the sign of `s`;
/// `T[k] = f32(f64 sigmoid(x_k))` and a guard `T[entries] = T[entries-1]`
/// (so `t = entries - 1` reads `T[entries-1]` exactly).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloatSigmoidTable {
    /// Table entries (nodes from 0 to `range`; one guard word is added).
    pub entries: u32,
    /// Largest tabulated `|x|`.
    pub range: f64,
    /// The instructions of one table sigmoid, each run once.
    pub sequence: Vec<FloatInstruction>,
    #[serde(skip)]
    values: OnceLock<Vec<f32>>,
}

impl PartialEq for FloatSigmoidTable {
    fn eq(&self, other: &Self) -> bool {
        self.entries == other.entries
            && self.range == other.range
            && self.sequence == other.sequence
    }
}

impl FloatSigmoidTable {
    /// A table of `entries` nodes over `[0, range]` costing `sequence`.
    pub fn new(entries: u32, range: f64, sequence: Vec<FloatInstruction>) -> Self {
        FloatSigmoidTable {
            entries,
            range,
            sequence,
            values: OnceLock::new(),
        }
    }

    /// The table's words (`entries + 1`, the last a guard).
    pub fn values(&self) -> &[f32] {
        self.values.get_or_init(|| {
            let n = self.entries.max(2) as usize;
            let h = self.range / (n - 1) as f64;
            let mut t: Vec<f32> = (0..n)
                .map(|k| crate::net::bipolar_sigmoid(k as f64 * h) as f32)
                .collect();
            t.push(t[n - 1]);
            t
        })
    }

    /// Data words the table takes.
    pub fn words(&self) -> usize {
        self.entries as usize + 1
    }

    /// The table sigmoid of `s` (see the type's documentation).
    #[inline]
    pub fn eval(&self, s: f32) -> f32 {
        let t = self.values();
        let n = self.entries.max(2);
        let inv_h = ((n - 1) as f64 / self.range) as f32;
        let x = (s.abs() * inv_h).min((n - 1) as f32);
        let k = x as usize; // x >= 0: truncation is floor (the C3x FIX)
        let u = x - k as f32;
        let y = t[k] + u * (t[k + 1] - t[k]);
        y.copysign(s)
    }

    /// The largest `|table(x) - f(x)|` against the f64 sigmoid over
    /// `[-limit, limit]` in `steps` equal steps, and where it occurs.
    pub fn max_error(&self, limit: f64, steps: usize) -> (f64, f64) {
        let mut worst = (0.0, 0.0);
        for i in 0..=steps {
            let x = -limit + 2.0 * limit * i as f64 / steps as f64;
            let x32 = x as f32;
            let e = (self.eval(x32) as f64 - crate::net::bipolar_sigmoid(x32 as f64)).abs();
            if e > worst.0 {
                worst = (e, x32 as f64);
            }
        }
        worst
    }

    /// Cycles of one table sigmoid.
    pub fn cycles(&self) -> u64 {
        self.sequence.iter().map(|i| i.cycles as u64).sum()
    }
}

/// Cycles of one unit of `inputs` inputs, the sigmoid excluded: from the
/// chip file's `unit_sequence` where it gives one, else
/// `unit_overhead + inputs * mac`.
pub fn unit_cycles(c: &FloatCycles, inputs: u64) -> u64 {
    if c.unit_sequence.is_empty() {
        c.unit_overhead as u64 + inputs * c.mac as u64
    } else {
        c.unit_sequence
            .iter()
            .map(|i| i.cycles as u64 * i.times.count(inputs))
            .sum()
    }
}

/// Cycles of one sigmoid: the table's sequence where the chip file chooses
/// the table, else the exact evaluation's `sigmoid`.
pub fn sigmoid_cycles(c: &FloatCycles) -> u64 {
    match &c.sigmoid_table {
        Some(t) => t.cycles(),
        None => c.sigmoid as u64,
    }
}

/// Data words the sigmoid table takes (0 without one).
pub fn table_words(c: &FloatCycles) -> usize {
    c.sigmoid_table.as_ref().map_or(0, FloatSigmoidTable::words)
}

/// Checks the instruction sequences and the table of `c`; `prefix` is the
/// field path of the part. A unit sequence must agree with the scalar
/// `unit_overhead` and `mac` it replaces (cost `unit_overhead + n * mac`
/// for every `n`).
pub fn validate_cycles(c: &FloatCycles, source: &str, prefix: &str) -> Result<()> {
    let p = |f: &str| format!("{prefix}.float_cycles.{f}");
    for (k, i) in c.unit_sequence.iter().enumerate() {
        check::int_in(
            source,
            &p(&format!("unit_sequence[{k}].cycles")),
            i.cycles as u64,
            0,
            10_000,
        )?;
    }
    if !c.unit_sequence.is_empty() {
        let at = |n| unit_cycles(c, n);
        let mac = at(2) - at(1);
        let overhead = at(1) as i64 - mac as i64;
        if mac != c.mac as u64 {
            return Err(crate::Error::invalid(
                source,
                p("mac"),
                format!(
                    "{}: the unit_sequence costs {mac} cycles per further input",
                    c.mac
                ),
            ));
        }
        if overhead != c.unit_overhead as i64 {
            return Err(crate::Error::invalid(
                source,
                p("unit_overhead"),
                format!(
                    "{}: the unit_sequence costs {overhead} cycles beside its {mac} per input",
                    c.unit_overhead
                ),
            ));
        }
    }
    if let Some(t) = &c.sigmoid_table {
        check::int_in(
            source,
            &p("sigmoid_table.entries"),
            t.entries as u64,
            2,
            1 << 16,
        )?;
        check::float_in(source, &p("sigmoid_table.range"), t.range, 0.5, 64.0)?;
        if t.sequence.is_empty() {
            return Err(crate::Error::invalid(
                source,
                p("sigmoid_table.sequence"),
                "empty: the table sigmoid's instructions give its cycles",
            ));
        }
        for (k, i) in t.sequence.iter().enumerate() {
            if i.times != Times::Once {
                return Err(crate::Error::invalid(
                    source,
                    p(&format!("sigmoid_table.sequence[{k}].times")),
                    format!("{:?}: each instruction of a sigmoid runs once", i.times),
                ));
            }
            check::int_in(
                source,
                &p(&format!("sigmoid_table.sequence[{k}].cycles")),
                i.cycles as u64,
                0,
                10_000,
            )?;
        }
    }
    Ok(())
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
    let shape = net.shape();
    let sigmoid = sigmoid_cycles(c);
    for (k, pair) in shape.windows(2).enumerate() {
        let (inputs, outputs) = (pair[0] as u64, pair[1] as u64);
        cycles[k + 1] += outputs * (unit_cycles(c, inputs) + sigmoid);
    }
    let x = d.map(|v| v * inv_rho);
    let out = match &c.sigmoid_table {
        Some(t) => net.forward_with_sigmoid(x, |s| t.eval(s)),
        None => net.forward(x),
    } * rho;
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
