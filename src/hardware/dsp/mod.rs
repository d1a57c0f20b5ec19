//! The TMS320-style DSP model: the chip-file description of the part
//! ([`DspSpec`]), the fixed-point plan of a deployment (quantised weights,
//! Q formats per layer, sigmoid table: [`plan`]), two independent
//! evaluators of the whole predictor step in that arithmetic (the direct
//! evaluator [`direct`] and the instruction-level model: [`core`] executing
//! what [`compile`] generates for a subset of the TMS320C25 instruction set),
//! the 32-bit float model of the C30/C40 ([`float`]), and the
//! [`Implementation`] the planner builds ([`model`]).
//!
//! The arithmetic is specified step by step in `docs/dsp.md`; both fixed-point
//! evaluators follow it and are checked against each other bit for bit.

pub mod arith;
pub mod asm;
pub mod compile;
pub mod core;
pub mod direct;
pub mod float;
pub mod model;
pub mod plan;
pub mod vectors;

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Implementation;
use super::chip_file::{ChipFile, check};
use super::planner::Deployment;
use crate::{Error, Result};

pub use arith::{Overflow, Rounding};
pub use model::{DspModel, FloatDspModel};
pub use plan::FixedPlan;
pub use vectors::{default_path, write_vectors};

/// Fixed point (TMS320C2x/C5x) or 32-bit float (TMS320C3x/C4x).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Arithmetic {
    /// 16-bit words, 32-bit accumulator; run on the instruction-level model.
    Fixed,
    /// 32-bit floating point, costed per operation.
    Float32,
}

/// How the postconditioning divides by `T` and `T^2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Division {
    /// Multiply by a precomputed 16-bit reciprocal (32 x 16 bits, `MPYU` + `MPY`).
    Reciprocal,
    /// Conditional-subtract steps (`RPTK 15 / SUBC`). Not available in this
    /// build of the fixed-point compiler: refused with a clear error.
    Subc,
}

/// Fixed-point formats (number of fraction bits) of a fixed-point part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Formats {
    /// Samples are 32-bit integers in units of `2^-sample_frac_bits` (mm or degrees).
    pub sample_frac_bits: u32,
    /// Fraction bits of the normalised network inputs (16-bit words).
    pub input_frac_bits: u32,
    /// Fraction bits of the weights and biases of each layer; `None`
    /// chooses them per layer from the weight ranges.
    #[serde(default)]
    pub weight_frac_bits: Option<Vec<u32>>,
    /// Product shift (PM mode: 0, 1, 4 or -6) of each layer; `None` chooses
    /// per layer the shift that keeps every sum in the accumulator.
    #[serde(default)]
    pub product_shift: Option<Vec<i32>>,
    /// Whether weights out of their format's range are saturated (else refused).
    #[serde(default)]
    pub saturate_weights: bool,
}

/// The bipolar sigmoid table: `entries + 1` Q15 values of `f(k * range / entries)`,
/// `k = 0..=entries`, read with linear interpolation and the odd symmetry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SigmoidTable {
    /// Intervals of the table (a power of two).
    pub entries: u32,
    /// Largest |x| it covers (`entries / range` must be a power of two).
    pub range: f64,
}

/// On-chip memory the program must fit in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Memory {
    /// Data memory words (RAM).
    pub data_words: u32,
    /// Program memory words (code plus the coefficient and sigmoid tables).
    pub program_words: u32,
}

/// Cycles per instruction class of the fixed-point core (see `docs/dsp.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cycles {
    /// One-word ALU, load, store, multiply and register instructions.
    pub basic: u32,
    /// Two-word instructions with a long immediate (`ANDK`, `LALK`, `LRLK`).
    pub long_immediate: u32,
    /// Branches, taken or not (`B`, `BANZ`, `BGEZ`, `BLZ`...).
    pub branch: u32,
    /// `CALL` and `RET`.
    pub call: u32,
    /// `TBLR` (program-memory read).
    pub table_read: u32,
    /// A `MAC`/`MACD` on its own, or the first of a repeated block.
    pub mac_first: u32,
    /// Each further repetition of a repeated `MAC`/`MACD`.
    pub mac_repeat: u32,
}

/// Operation costs of a float part (cycles).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloatCycles {
    /// One multiply-accumulate tap (parallel `MPYF3 || ADDF3` under `RPTS`).
    pub mac: u32,
    /// Overhead per unit (repeat setup, bias load, store).
    pub unit_overhead: u32,
    /// One sigmoid evaluation.
    pub sigmoid: u32,
    /// A float add, subtract or multiply outside a repeat block.
    pub op: u32,
    /// A load or store.
    pub memory: u32,
    /// Overhead per module (call, return, pointer setup).
    pub module_overhead: u32,
}

/// Parameters of the part, as the chip file gives them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DspSpec {
    /// Fixed point or 32-bit float.
    pub arithmetic: Arithmetic,
    /// Instruction cycle in nanoseconds.
    pub cycle_ns: f64,
    /// Data word width (16 for fixed point, 32 for float).
    pub word_bits: u32,
    /// Accumulator width.
    pub accumulator_bits: u32,
    /// Product register width.
    pub product_bits: u32,
    /// Overflow of the accumulator: saturate (OVM = 1) or wrap (OVM = 0).
    pub overflow: Overflow,
    /// Rounding of narrowing stores.
    pub rounding: Rounding,
    /// Product shift modes of the part (`[0, 1, 4, -6]` on the C25).
    pub product_shifts: Vec<i32>,
    /// Q formats (fixed point only).
    #[serde(default)]
    pub formats: Option<Box<Formats>>,
    /// Sigmoid table (fixed point only).
    #[serde(default)]
    pub sigmoid: Option<SigmoidTable>,
    /// Division by `T` and `T^2`.
    pub division: Division,
    /// Memory sizes.
    pub memory: Memory,
    /// Instruction cycles (fixed point only).
    #[serde(default)]
    pub cycles: Option<Box<Cycles>>,
    /// Operation cycles (float only).
    #[serde(default)]
    pub float_cycles: Option<Box<FloatCycles>>,
}

impl DspSpec {
    /// The cycle time in seconds.
    pub fn cycle_seconds(&self) -> f64 {
        self.cycle_ns * 1e-9
    }

    /// Checks every field; `prefix` is the field path of the part.
    pub fn validate(&self, source: &str, prefix: &str) -> Result<()> {
        let p = |f: &str| format!("{prefix}.{f}");
        check::float_in(source, &p("cycle_ns"), self.cycle_ns, 1e-3, 1e9)?;
        check::int_in(source, &p("word_bits"), self.word_bits as u64, 1, 64)?;
        check::int_in(
            source,
            &p("accumulator_bits"),
            self.accumulator_bits as u64,
            1,
            64,
        )?;
        check::int_in(source, &p("product_bits"), self.product_bits as u64, 1, 64)?;
        check::int_in(
            source,
            &p("memory.data_words"),
            self.memory.data_words as u64,
            1,
            1 << 16,
        )?;
        check::int_in(
            source,
            &p("memory.program_words"),
            self.memory.program_words as u64,
            1,
            1 << 16,
        )?;
        match self.arithmetic {
            Arithmetic::Fixed => self.validate_fixed(source, prefix),
            Arithmetic::Float32 => self.validate_float(source, prefix),
        }
    }

    fn validate_fixed(&self, source: &str, prefix: &str) -> Result<()> {
        let p = |f: &str| format!("{prefix}.{f}");
        if self.word_bits != 16 {
            return Err(Error::invalid(
                source,
                p("word_bits"),
                format!(
                    "{}-bit words: the fixed-point model does the 16-bit words of the TMS320C2x/C5x only",
                    self.word_bits
                ),
            ));
        }
        for (name, v) in [
            ("accumulator_bits", self.accumulator_bits),
            ("product_bits", self.product_bits),
        ] {
            if v != 32 {
                return Err(Error::invalid(
                    source,
                    p(name),
                    format!(
                        "{v} bits: the fixed-point model has a 32-bit accumulator and product register (no guard bits, as the C25/C5x)"
                    ),
                ));
            }
        }
        if self.product_shifts.is_empty() {
            return Err(Error::invalid(
                source,
                p("product_shifts"),
                "empty: at least mode 0 is needed",
            ));
        }
        for (i, &s) in self.product_shifts.iter().enumerate() {
            if ![0, 1, 4, -6].contains(&s) {
                return Err(Error::invalid(
                    source,
                    format!("{prefix}.product_shifts[{i}]"),
                    format!("{s}: the C25 product shifter does 0, 1, 4 or -6"),
                ));
            }
        }
        if !self.product_shifts.contains(&0) {
            return Err(Error::invalid(
                source,
                p("product_shifts"),
                "mode 0 is needed (interpolation and postconditioning use it)",
            ));
        }
        let f = self.formats.as_ref().ok_or_else(|| {
            Error::invalid(
                source,
                p("formats"),
                "missing: a fixed-point part needs its Q formats",
            )
        })?;
        check::int_in(
            source,
            &p("formats.sample_frac_bits"),
            f.sample_frac_bits as u64,
            0,
            24,
        )?;
        check::int_in(
            source,
            &p("formats.input_frac_bits"),
            f.input_frac_bits as u64,
            0,
            15,
        )?;
        if let Some(w) = &f.weight_frac_bits {
            for (i, &b) in w.iter().enumerate() {
                check::int_in(
                    source,
                    &format!("{prefix}.formats.weight_frac_bits[{i}]"),
                    b as u64,
                    0,
                    15,
                )?;
            }
        }
        if let Some(s) = &f.product_shift {
            for (i, v) in s.iter().enumerate() {
                if !self.product_shifts.contains(v) {
                    return Err(Error::invalid(
                        source,
                        format!("{prefix}.formats.product_shift[{i}]"),
                        format!(
                            "{v} is not one of the part's modes {:?}",
                            self.product_shifts
                        ),
                    ));
                }
            }
        }
        let t = self.sigmoid.as_ref().ok_or_else(|| {
            Error::invalid(
                source,
                p("sigmoid"),
                "missing: a fixed-point part needs its sigmoid table",
            )
        })?;
        check::int_in(source, &p("sigmoid.entries"), t.entries as u64, 2, 8192)?;
        if !t.entries.is_power_of_two() {
            return Err(Error::invalid(
                source,
                p("sigmoid.entries"),
                format!("{}: must be a power of two", t.entries),
            ));
        }
        check::float_in(source, &p("sigmoid.range"), t.range, 1.0 / 64.0, 4096.0)?;
        let per_unit = t.entries as f64 / t.range;
        if per_unit.log2().fract() != 0.0 {
            return Err(Error::invalid(
                source,
                p("sigmoid.range"),
                format!(
                    "{}: entries / range = {per_unit} must be a power of two (the index is a bit field of the sum)",
                    t.range
                ),
            ));
        }
        let c = self.cycles.as_ref().ok_or_else(|| {
            Error::invalid(
                source,
                p("cycles"),
                "missing: a fixed-point part needs its cycle table",
            )
        })?;
        for (name, v) in [
            ("basic", c.basic),
            ("long_immediate", c.long_immediate),
            ("branch", c.branch),
            ("call", c.call),
            ("table_read", c.table_read),
            ("mac_first", c.mac_first),
            ("mac_repeat", c.mac_repeat),
        ] {
            check::int_in(
                source,
                &format!("{prefix}.cycles.{name}"),
                v as u64,
                1,
                1000,
            )?;
        }
        Ok(())
    }

    fn validate_float(&self, source: &str, prefix: &str) -> Result<()> {
        let p = |f: &str| format!("{prefix}.{f}");
        if self.word_bits != 32 {
            return Err(Error::invalid(
                source,
                p("word_bits"),
                format!(
                    "{}-bit words: the float model does 32-bit words (TMS320C3x/C4x) only",
                    self.word_bits
                ),
            ));
        }
        if self.division != Division::Reciprocal {
            return Err(Error::invalid(
                source,
                p("division"),
                "the float model divides by a precomputed reciprocal only",
            ));
        }
        let c = self.float_cycles.as_ref().ok_or_else(|| {
            Error::invalid(
                source,
                p("float_cycles"),
                "missing: a float part needs its operation cycles",
            )
        })?;
        // Every operation takes at least a cycle; only overheads may be 0.
        for (name, v, min) in [
            ("mac", c.mac, 1),
            ("unit_overhead", c.unit_overhead, 0),
            ("sigmoid", c.sigmoid, 1),
            ("op", c.op, 1),
            ("memory", c.memory, 1),
            ("module_overhead", c.module_overhead, 0),
        ] {
            check::int_in(
                source,
                &format!("{prefix}.float_cycles.{name}"),
                v as u64,
                min,
                100_000,
            )?;
        }
        Ok(())
    }
}

/// Builds the implementation: the instruction-level model of a fixed-point
/// part, or the float model of a C3x/C4x.
pub fn build(
    spec: &DspSpec,
    chip: &ChipFile,
    path: Option<&Path>,
    deployment: &Deployment,
) -> Result<Box<dyn Implementation>> {
    // Exactly(n) promises n DSPs; with fewer modules than that, some would
    // have nothing to run.
    let modules = deployment.kind.modules();
    if let crate::hardware::chip_file::Parts::Exactly(n) = chip.parts
        && n as usize > modules
    {
        return Err(Error::invalid(
            path.map_or_else(|| chip.name.clone(), |p| p.display().to_string()),
            "parts",
            format!(
                "Exactly({n}) DSPs for the {modules} modules of a {} object: at most one DSP per module",
                deployment.kind.name()
            ),
        ));
    }
    match spec.arithmetic {
        Arithmetic::Fixed => Ok(Box::new(DspModel::new(spec, chip, path, deployment)?)),
        Arithmetic::Float32 => {
            // The float model has no program image; check at least that its
            // data (one copy of the weights, every DOF's six samples, two
            // layer buffers, one result per module) fits the data memory.
            let net = &deployment.network;
            let params: usize = net
                .layers()
                .iter()
                .map(|l| l.inputs() * l.outputs() + l.outputs())
                .sum();
            let dofs = deployment.kind.dofs().len();
            let per_part = deployment
                .kind
                .modules()
                .div_ceil(chip.parts.max().max(1) as usize);
            let needed = params + 6 * dofs + 2 * net.max_width() + 3 * per_part;
            if needed > spec.memory.data_words as usize {
                return Err(Error::Unsupported(format!(
                    "{}: the float model needs {needed} data words (weights {params}, samples {}, buffers {}, results {}), dsp.memory.data_words is {}",
                    chip.name,
                    6 * dofs,
                    2 * net.max_width(),
                    3 * per_part,
                    spec.memory.data_words
                )));
            }
            Ok(Box::new(FloatDspModel::new(spec, chip, path, deployment)?))
        }
    }
}
