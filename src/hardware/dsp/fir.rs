//! The least-squares window predictors (`ls-line`, `ls-quadratic`,
//! `ls-cubic`) on a fixed-point TMS320C2x/C5x, through the same
//! instruction-level path as the networks: a fixed-point design of the
//! six-tap FIR filters of [`crate::predict::least_squares`] ([`FirDesign`]),
//! the C25 program a programmer would write for it ([`compile`]), run on the
//! emulated [`Core`] with the chip file's cycle table and memory map
//! ([`FirDsp`], an [`Implementation`]).
//!
//! # Arithmetic (per DOF, every step)
//! The host converts the six samples to the chip file's 32-bit sample
//! format (`p_k` in units of `2^-F_s`, `F_s = formats.sample_frac_bits`,
//! rounded, clipped and counted as for the networks). On the DSP:
//! 1. differences from the newest sample, `e_k = p_k - p_0` (`k = 1..5`),
//!    in the 32-bit ALU (the chip file's overflow mode), then narrowed to
//!    16 bits: `d_k = (e_k + 2^(s-1)) >> s` (the `2^(s-1)` only with
//!    `rounding: RoundHalfUp`), and, with `overflow: Saturate`, clamped to
//!    `[-32768, 32767]` by a compare-and-branch that counts each clamp in a
//!    data word (the C25 has no saturating store); with `Wrap`, the low 16
//!    bits are stored and each store that does not fit is counted. The
//!    shift `s` of a DOF is the smallest that holds `10 rho_position` (five
//!    periods at up to twice the conditioning scale per period) in 15 bits,
//!    at most the position coefficients' fraction bits.
//! 2. each quantity's weights `w_k` (position: `p(t0 + K T) = p_0 + sum_k
//!    w_k e_k`, since the weights sum to 1; velocity and acceleration:
//!    `sum_k w_k e_k`, since theirs sum to 0) as 16-bit coefficients
//!    `c_k = round(w_k 2^F)`, `F` the largest (at most 15) for which the
//!    largest `|c_k|` fits; a quantity whose weights are all zero (a line's
//!    acceleration) has no code and gives 0.
//! 3. `acc = sum_k c_k d_k` by `RPTK 4 / MAC` over the coefficients in
//!    program memory (product shift 0, the 32-bit accumulator in the chip
//!    file's overflow mode).
//! 4. position: `(acc + 2^(n-1)) >> n` with `n = F - s` (rounding as the
//!    chip file says), plus `p_0` in 32 bits: the prediction in the sample
//!    format; velocity and acceleration: `acc` itself, in units of
//!    `2^(s - F_s - F)` per second (squared), which the host converts.
//!
//! # Memory
//! Each DOF has a 32-word block in one data page (samples, differences,
//! outputs, its constants and its clamp counter), placed in the map's RAM
//! blocks (never over a register); the coefficient table (5 words per
//! quantity that has code) follows the vectors in program memory and the
//! code follows it. A program that does not fit is refused.

use std::fmt::Write as _;
use std::path::Path;

use super::codegen::buffers::{Code, Data};
use super::core::{Addr, Core, CycleTable, Decoded, OnChip, Op};
use super::model::{boot, split_modules, window_samples};
use super::{FixedSpec, Memory, Overflow, Rounding};
use crate::hardware::cost::{CounterSet, Counters, Stage, StepCost};
use crate::hardware::implementation::{
    Implementation, ImplementationInfo, MemoryRole, MemoryUnit, MemoryUse, Tolerance,
};
use crate::hardware::part::ChipHeader;
use crate::predict::{FirWeights, FitDegree, Method, Prediction, Quantity, RhoTable, Window};
use crate::{Error, Result};

/// Words of one DOF's data block (a power of two, so a block never spans
/// two data pages).
pub const BLOCK_WORDS: u32 = 32;

/// Offsets inside a DOF's data block.
pub mod offset {
    /// `p_k` high word at `SAMPLES + 2 k`, low word at `SAMPLES + 2 k + 1`.
    pub const SAMPLES: u16 = 0;
    /// `d_1 .. d_5`.
    pub const DIFFS: u16 = 12;
    /// Outputs: position, velocity, acceleration, each high word then low.
    pub const OUTPUTS: u16 = 17;
    /// The constant 1 (for the shifted rounding adds).
    pub const ONE: u16 = 23;
    /// The constant 32767.
    pub const MAX: u16 = 24;
    /// The constant -32768.
    pub const MIN: u16 = 25;
    /// Differences clamped this step (the program increments it).
    pub const CLAMPS: u16 = 26;
    /// A temporary.
    pub const TMP: u16 = 27;
    /// Words used.
    pub const USED: u16 = 28;
}

/// The stages the program marks, in order.
pub const STAGES: [&str; 4] = ["differences", "position", "velocity", "acceleration"];

/// The fit of a least-squares method (`None` for another method).
pub fn fit_of(method: Method) -> Option<FitDegree> {
    match method {
        Method::LsLine => Some(FitDegree::Line),
        Method::LsQuadratic => Some(FitDegree::Quadratic),
        Method::LsCubic => Some(FitDegree::Cubic),
        _ => None,
    }
}

/// The 16-bit coefficients of one quantity.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QuantityCoefficients {
    /// `c_k` for `k = 1..5` (weights of `e_1 .. e_5`).
    pub taps: [i16; 5],
    /// `F`: `c_k = round(w_k 2^F)`.
    pub frac: i32,
}

/// The fixed-point design of one least-squares predictor on a part.
#[derive(Clone, Debug, PartialEq)]
pub struct FirDesign {
    /// The method (`ls-line`, `ls-quadratic`, `ls-cubic`).
    pub method: Method,
    /// Periods ahead.
    pub horizon: usize,
    /// Sampling period, seconds.
    pub period: f64,
    /// `F_s`: fraction bits of the 32-bit samples.
    pub sample_frac: u32,
    /// Per DOF, the right shift `s` of the 16-bit differences.
    pub diff_shift: Vec<u32>,
    /// Position, velocity, acceleration coefficients (`None`: all weights 0).
    pub coefficients: [Option<QuantityCoefficients>; 3],
    /// The chip file's overflow mode.
    pub overflow: Overflow,
    /// The chip file's rounding of narrowing steps.
    pub rounding: Rounding,
}

/// The fraction bits `F <= 15` for which the largest `|round(w 2^F)|` is
/// at most 32767, and the coefficients; `None` when every weight is 0.
pub fn quantise_weights(w: &[f64; 5]) -> Result<Option<QuantityCoefficients>> {
    let max = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if max == 0.0 {
        return Ok(None);
    }
    if !max.is_finite() {
        return Err(Error::invalid(
            "least-squares FIR",
            "weights",
            format!("{max} is not a finite weight"),
        ));
    }
    let mut frac = 15i32;
    while frac > -64 && (max * (frac as f64).exp2()).round() > 32767.0 {
        frac -= 1;
    }
    if frac <= -64 {
        return Err(Error::invalid(
            "least-squares FIR",
            "weights",
            format!("{max}: too large for a 16-bit coefficient"),
        ));
    }
    let scale = (frac as f64).exp2();
    Ok(Some(QuantityCoefficients {
        taps: std::array::from_fn(|k| (w[k] * scale).round() as i16),
        frac,
    }))
}

impl FirDesign {
    /// The design of `method` `horizon` periods ahead at `period` seconds on
    /// `spec`, for the DOFs whose conditioning factors are `rho` (one entry
    /// per DOF: the difference format of each DOF comes from its position
    /// factor).
    pub fn new(
        spec: &FixedSpec,
        method: Method,
        horizon: usize,
        period: f64,
        rho: &RhoTable,
    ) -> Result<Self> {
        let degree = ls_degree(method)?;
        let weights = FirWeights::new(degree, horizon, period)?;
        let tail = |w: &[f64; 6]| -> [f64; 5] { std::array::from_fn(|k| w[k + 1]) };
        let coefficients = [
            quantise_weights(&tail(&weights.position))?,
            quantise_weights(&tail(&weights.velocity))?,
            quantise_weights(&tail(&weights.acceleration))?,
        ];
        if let Some(c) = &coefficients[0]
            && c.frac < 0
        {
            return Err(Error::invalid(
                "least-squares FIR",
                "horizon",
                format!(
                    "{horizon} periods: the position weights need Q{} coefficients; the program handles Q0 to Q15",
                    c.frac
                ),
            ));
        }
        let sample_frac = spec.formats.sample_frac_bits;
        let max_shift = coefficients[0].as_ref().map_or(15, |c| c.frac.clamp(0, 15)) as u32;
        let diff_shift = rho
            .0
            .iter()
            .map(|r| diff_shift_for(r.position, sample_frac, max_shift))
            .collect();
        Ok(FirDesign {
            method,
            horizon,
            period,
            sample_frac,
            diff_shift,
            coefficients,
            overflow: spec.overflow,
            rounding: spec.rounding,
        })
    }

    /// The same design `horizon` periods ahead.
    pub fn with_horizon(&self, spec: &FixedSpec, horizon: usize, rho: &RhoTable) -> Result<Self> {
        FirDesign::new(spec, self.method, horizon, self.period, rho)
    }

    /// Units (of the quantity per LSB) of output `q` of DOF `dof`.
    pub fn output_lsb(&self, q: Quantity, dof: usize) -> f64 {
        let s = self.diff_shift[dof] as i32;
        match q {
            Quantity::Position => (-(self.sample_frac as f64)).exp2(),
            _ => {
                let f = self.coefficients[q as usize].as_ref().map_or(0, |c| c.frac);
                ((s - self.sample_frac as i32 - f) as f64).exp2()
            }
        }
    }

    /// A line for reports: the formats.
    pub fn describe(&self) -> String {
        let f: Vec<String> = self
            .coefficients
            .iter()
            .zip(["position", "velocity", "acceleration"])
            .map(|(c, n)| match c {
                Some(c) => format!("{n} Q{}", c.frac),
                None => format!("{n} none (zero weights)"),
            })
            .collect();
        format!(
            "32-bit samples (2^-{} units), 16-bit differences >> {:?}, coefficients {}, 32-bit accumulator ({:?})",
            self.sample_frac,
            self.diff_shift,
            f.join(", "),
            self.overflow
        )
    }
}

fn ls_degree(method: Method) -> Result<FitDegree> {
    fit_of(method).ok_or_else(|| {
        Error::invalid(
            "least-squares FIR",
            "method",
            format!(
                "{}: only ls-line, ls-quadratic and ls-cubic run as FIR programs on a fixed-point DSP",
                method.name()
            ),
        )
    })
}

/// The smallest shift `s <= max_shift` for which `10 rho` (in sample units)
/// fits in 15 bits.
pub fn diff_shift_for(rho_position: f64, sample_frac: u32, max_shift: u32) -> u32 {
    let span = 10.0 * rho_position.abs() * (sample_frac as f64).exp2();
    let mut s = 0;
    while s < max_shift && span / (s as f64).exp2() > 32767.0 {
        s += 1;
    }
    s
}

/// The compiled program of one DSP.
#[derive(Clone, Debug)]
pub struct FirProgram {
    /// Instructions (index 0: the initialisation, ending in `IDLE`; the
    /// step from `entry`).
    pub ops: Vec<Op>,
    /// Instruction index of the step.
    pub entry: u16,
    /// Program-memory words to load (the coefficient table).
    pub program_init: Vec<(u16, i16)>,
    /// Data words to load (the constants of every block).
    pub data_init: Vec<(u16, i16)>,
    /// The DOFs this DSP runs, with the data address of each one's block.
    pub blocks: Vec<(usize, u16)>,
    /// Data words used.
    pub data_words: u32,
    /// Program words of code.
    pub code_words: u32,
    /// Program words of coefficients.
    pub table_words: u32,
    /// Program words of vectors.
    pub vector_words: u32,
}

/// Data addresses of `count` 32-word blocks in the part's RAM (the map's
/// RAM, or one flat RAM from 0), each the first free one aligned so none
/// spans a page, by the network compiler's allocator.
fn place_blocks(memory: &Memory, count: usize) -> Result<Vec<u16>> {
    let mut data = Data::new(memory.map.as_deref(), memory.data_words);
    let mut out = Vec::new();
    while out.len() < count && data.used + BLOCK_WORDS <= memory.data_words {
        match data.alloc_aligned(BLOCK_WORDS, BLOCK_WORDS) {
            Some(a) => out.push(a),
            None => break,
        }
    }
    if out.len() < count {
        let where_: Vec<String> = match &memory.map {
            Some(m) => m
                .usable()
                .iter()
                .map(|b| format!("{} 0x{:04X}..0x{:04X}", b.name, b.start, b.start + b.words))
                .collect(),
            None => vec![format!("data RAM 0x0000..0x{:04X}", memory.data_words)],
        };
        return Err(Error::Unsupported(format!(
            "the least-squares FIR program needs {} data words ({count} DOF blocks of {BLOCK_WORDS} words: samples, differences, outputs, constants), dsp.memory.data_words ({}) and the RAM of dsp.memory.map ({}) hold {} such blocks: the model does not fit",
            count as u32 * BLOCK_WORDS,
            memory.data_words,
            where_.join(", "),
            out.len()
        )));
    }
    Ok(out)
}

/// ACC = ACC >> n, adding half an LSB (the word at `one`) first when rounding.
fn shift_right(c: &mut Code, one: u16, n: u32, rounding: Rounding) {
    if n == 0 {
        return;
    }
    if rounding == Rounding::RoundHalfUp {
        c.push(Op::Add(Addr::Direct(one), (n - 1) as u8));
    }
    c.push(Op::Rptk((n - 1) as u8));
    c.push(Op::Sfr);
}

/// Compiles `design` for the DOFs `dofs` of one DSP with `memory`.
pub fn compile(design: &FirDesign, dofs: &[usize], memory: &Memory) -> Result<FirProgram> {
    if let Some(&d) = dofs.iter().find(|&&d| d >= design.diff_shift.len()) {
        return Err(Error::invalid(
            "least-squares FIR",
            "dofs",
            format!("DOF {d}: the design has {}", design.diff_shift.len()),
        ));
    }
    let addresses = place_blocks(memory, dofs.len())?;
    let vector_words = super::MemoryMap::vector_words_of(memory.map.as_deref());
    // Coefficient table: 5 words per quantity that has code.
    let mut program_init = Vec::new();
    let mut table_base = [0u16; 3];
    let mut next = vector_words;
    for (q, c) in design.coefficients.iter().enumerate() {
        if let Some(c) = c {
            table_base[q] = next as u16;
            for (k, &t) in c.taps.iter().enumerate() {
                program_init.push(((next + k as u32) as u16, t));
            }
            next += 5;
        }
    }
    let table_words = next - vector_words;
    let mut data_init = Vec::new();
    for &b in &addresses {
        data_init.push((b + offset::ONE, 1));
        data_init.push((b + offset::MAX, i16::MAX));
        data_init.push((b + offset::MIN, i16::MIN));
    }

    let mut c = Code::new();
    c.push(match design.overflow {
        Overflow::Saturate => Op::Sovm,
        Overflow::Wrap => Op::Rovm,
    });
    c.push(Op::Spm(0));
    c.push(Op::Larp(1));
    c.push(Op::Idle);
    let entry = c.here();
    let rounding = design.rounding;
    for (&dof, &b) in dofs.iter().zip(&addresses) {
        let s = design.diff_shift[dof];
        let at = |o: u16| Addr::Direct(b + o);
        let one = b + offset::ONE;
        c.push(Op::Mark(0));
        c.push(Op::Ldpk(b >> 7));
        for k in 1..=5u16 {
            let dk = at(offset::DIFFS + k - 1);
            c.push(Op::Zalh(at(offset::SAMPLES + 2 * k)));
            c.push(Op::Adds(at(offset::SAMPLES + 2 * k + 1)));
            c.push(Op::Subh(at(offset::SAMPLES)));
            c.push(Op::Subs(at(offset::SAMPLES + 1)));
            shift_right(&mut c, one, s, rounding);
            match design.overflow {
                Overflow::Wrap => {
                    c.push(Op::Sacl(dk, 0, true));
                }
                Overflow::Saturate => {
                    c.push(Op::Sacl(dk, 0, false));
                    c.push(Op::Add(Addr::Direct(one), 15));
                    c.push(Op::Sach(at(offset::TMP), 0, false));
                    c.push(Op::Lac(at(offset::TMP), 0));
                    let (done, neg, store) = (c.label(), c.label(), c.label());
                    c.branch(Op::Bz, done);
                    c.branch(Op::Blz, neg);
                    c.push(Op::Lac(at(offset::MAX), 0));
                    c.branch(Op::B, store);
                    c.bind(neg);
                    c.push(Op::Lac(at(offset::MIN), 0));
                    c.bind(store);
                    c.push(Op::Sacl(dk, 0, false));
                    c.push(Op::Lac(at(offset::CLAMPS), 0));
                    c.push(Op::Addk(1));
                    c.push(Op::Sacl(at(offset::CLAMPS), 0, false));
                    c.bind(done);
                }
            }
        }
        for (q, coef) in design.coefficients.iter().enumerate() {
            let Some(coef) = coef else { continue };
            c.push(Op::Mark(q as u8 + 1));
            c.push(Op::Lrlk(1, b + offset::DIFFS));
            c.push(Op::Zac);
            c.push(Op::Mpyk(0));
            c.push(Op::Rptk(4));
            c.push(Op::Mac(table_base[q], Addr::IndInc));
            c.push(Op::Apac);
            let out = offset::OUTPUTS + 2 * q as u16;
            if q == 0 {
                let n = (coef.frac - s as i32).max(0) as u32;
                shift_right(&mut c, one, n, rounding);
                c.push(Op::Addh(at(offset::SAMPLES)));
                c.push(Op::Adds(at(offset::SAMPLES + 1)));
            }
            c.push(Op::Sach(at(out), 0, false));
            c.push(Op::Sacl(at(out + 1), 0, false));
        }
    }
    c.push(Op::Idle);
    c.resolve();
    let code_words: u32 = c.ops.iter().map(Op::words).sum();
    let program_words = vector_words + table_words + code_words;
    if program_words > memory.program_words {
        return Err(Error::Unsupported(format!(
            "the least-squares FIR program needs {program_words} program words (vectors {vector_words}, coefficients {table_words}, code {code_words}), dsp.memory.program_words is {}: {} too many, the model does not fit",
            memory.program_words,
            program_words - memory.program_words
        )));
    }
    Ok(FirProgram {
        ops: c.ops,
        entry,
        program_init,
        data_init,
        blocks: dofs.iter().copied().zip(addresses).collect(),
        data_words: dofs.len() as u32 * BLOCK_WORDS,
        code_words,
        table_words,
        vector_words,
    })
}

impl FirProgram {
    /// The program in TI assembler syntax (instruction indices as labels).
    pub fn listing(&self) -> String {
        let mut s = String::new();
        for (i, op) in self.ops.iter().enumerate() {
            let label = if i == self.entry as usize {
                " ; step entry"
            } else {
                ""
            };
            let _ = writeln!(s, "L{i:<5} {op}{label}");
        }
        s
    }
}

/// One emulated DSP running the FIR program.
#[derive(Clone)]
struct Unit {
    program: FirProgram,
    /// `program.ops` decoded once, with the bus's costs (every step runs it).
    decoded: Decoded,
    core: Core,
    bus: OnChip,
}

/// What one step gave on the emulated cores.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FirStep {
    /// Per DOF, the 32-bit outputs: position (sample format), velocity and
    /// acceleration (units of [`FirDesign::output_lsb`]); 0 where a
    /// quantity has no code.
    pub outputs: Vec<[i32; 3]>,
    /// Counters per stage ([`STAGES`]), summed over the DSPs; the clamps
    /// the program counted are saturations of `differences`.
    pub counters: [CounterSet; 4],
    /// Cycles per stage of the busiest DSP.
    pub cycles: [u64; 4],
    /// Instructions executed over every DSP.
    pub instructions: u64,
}

/// A least-squares predictor compiled onto one or several emulated
/// fixed-point DSPs.
#[derive(Clone)]
pub struct FirEmulator {
    design: FirDesign,
    units: Vec<Unit>,
    dofs: usize,
}

impl FirEmulator {
    /// Compiles `design` for `dofs` DOFs on `parts` DSPs of `spec` and runs
    /// each one's initialisation.
    pub fn new(design: FirDesign, spec: &FixedSpec, dofs: usize, parts: usize) -> Result<Self> {
        let costs = CycleTable::from_spec(&spec.cycles);
        let mut units = Vec::new();
        for group in split_modules(dofs, parts) {
            let program = compile(&design, &group, &spec.memory)?;
            let (decoded, core, bus) = boot(
                &program.ops,
                &program.data_init,
                &program.program_init,
                costs,
                1_000,
            )?;
            units.push(Unit {
                program,
                decoded,
                core,
                bus,
            });
        }
        Ok(FirEmulator {
            design,
            units,
            dofs,
        })
    }

    /// The design.
    pub fn design(&self) -> &FirDesign {
        &self.design
    }

    /// The program of DSP `k`.
    pub fn program(&self, k: usize) -> Option<&FirProgram> {
        self.units.get(k).map(|u| &u.program)
    }

    /// DSPs used.
    pub fn parts(&self) -> usize {
        self.units.len()
    }

    /// Runs one step on the 32-bit samples of each DOF (latest first).
    pub fn run(&mut self, samples: &[[i32; 6]]) -> Result<FirStep> {
        if samples.len() != self.dofs {
            return Err(Error::invalid(
                "dsp",
                "samples",
                format!(
                    "{} DOFs given, the deployment has {}",
                    samples.len(),
                    self.dofs
                ),
            ));
        }
        let mut step = FirStep {
            outputs: vec![[0; 3]; self.dofs],
            ..FirStep::default()
        };
        let mut busiest = 0u64;
        for unit in &mut self.units {
            for &(dof, b) in &unit.program.blocks {
                let b = b as usize;
                for (k, &v) in samples[dof].iter().enumerate() {
                    unit.bus.data[b + 2 * k] = (v >> 16) as i16;
                    unit.bus.data[b + 2 * k + 1] = v as i16;
                }
                unit.bus.data[b + offset::CLAMPS as usize] = 0;
            }
            unit.core.clear_tallies();
            unit.core
                .run_decoded(&unit.decoded, &mut unit.bus, unit.program.entry, 100_000)?;
            for &(dof, b) in &unit.program.blocks {
                let out = b as usize + offset::OUTPUTS as usize;
                for q in 0..3 {
                    if self.design.coefficients[q].is_some() {
                        let hi = unit.bus.data[out + 2 * q] as i32;
                        let lo = unit.bus.data[out + 2 * q + 1] as u16 as i32;
                        step.outputs[dof][q] = (hi << 16) | lo;
                    }
                }
                let clamps = unit.bus.data[b as usize + offset::CLAMPS as usize];
                step.counters[0].saturations += clamps as u16 as u64;
            }
            for k in 0..4 {
                step.counters[k].add(&unit.core.counters[k]);
            }
            step.instructions += unit.core.instructions;
            let total: u64 = unit.core.cycles[..4].iter().sum();
            if total >= busiest {
                busiest = total;
                step.cycles.copy_from_slice(&unit.core.cycles[..4]);
            }
        }
        Ok(step)
    }
}

/// What the fixed-point FIR promises against the f64 least-squares
/// predictor it implements (not the network): the rounding of the
/// differences and coefficients only, on paths whose differences stay in
/// their format.
pub const FIR_TOLERANCE: Tolerance = Tolerance {
    position_rms_pct: 0.01,
    position_max_pct: 0.03,
    exact: false,
};

/// A least-squares window predictor on a fixed-point TMS320C2x/C5x, behind
/// the [`Implementation`] trait (rows `TI TMS320C25 ls-cubic` of `report`
/// and `compare`).
pub struct FirDsp {
    info: ImplementationInfo,
    spec: FixedSpec,
    chip_name: String,
    parts: usize,
    rho: RhoTable,
    emulator: FirEmulator,
    counters: Counters,
    cycle_seconds: f64,
}

impl FirDsp {
    /// `method` (`ls-line`, `ls-quadratic` or `ls-cubic`) `horizon` periods
    /// ahead at `period` seconds for the DOFs of `rho` (one entry each), on
    /// the part(s) of `chip` with the fixed-point section `spec`.
    pub fn new(
        spec: &FixedSpec,
        chip: &dyn ChipHeader,
        path: Option<&Path>,
        method: Method,
        horizon: usize,
        period: f64,
        rho: &RhoTable,
    ) -> Result<Self> {
        let source = path.map_or(chip.name().to_string(), |p| p.display().to_string());
        let design = FirDesign::new(spec, method, horizon, period, rho)?;
        let dofs = rho.0.len();
        let parts = chip.parts().max().max(1) as usize;
        let emulator = FirEmulator::new(design, spec, dofs, parts)
            .map_err(|e| Error::Unsupported(format!("{source}: {e}")))?;
        let mut counters = Counters::default();
        for s in STAGES {
            counters.stage(s);
        }
        let p = emulator.program(0).expect("at least one DSP");
        let info = ImplementationInfo {
            name: format!("{} {}", chip.name(), method.name()),
            chip_file: path.map(Path::to_path_buf),
            kind: super::DspSpec::IMPLEMENTATION,
            parts: emulator.parts(),
            precision: emulator.design().describe(),
            tolerance: FIR_TOLERANCE,
            notes: vec![format!(
                "least-squares FIR on the instruction-level model, {} DSP(s); per DSP: {} data words of {}, {} program words (vectors {}, coefficients {}, code {}) of {}",
                emulator.parts(),
                p.data_words,
                spec.memory.data_words,
                p.vector_words + p.table_words + p.code_words,
                p.vector_words,
                p.table_words,
                p.code_words,
                spec.memory.program_words
            )],
        };
        Ok(FirDsp {
            info,
            spec: spec.clone(),
            chip_name: chip.name().to_string(),
            parts,
            rho: rho.clone(),
            emulator,
            counters,
            cycle_seconds: spec.cycle_seconds(),
        })
    }

    /// The same predictor `horizon` periods ahead (a new program with the
    /// same instructions and other coefficients).
    pub fn with_horizon(&self, horizon: usize) -> Result<FirDsp> {
        let design = self
            .emulator
            .design()
            .with_horizon(&self.spec, horizon, &self.rho)?;
        let emulator = FirEmulator::new(design, &self.spec, self.rho.0.len(), self.parts)?;
        Ok(FirDsp {
            info: self.info.clone(),
            spec: self.spec.clone(),
            chip_name: self.chip_name.clone(),
            parts: self.parts,
            rho: self.rho.clone(),
            emulator,
            counters: self.counters.clone(),
            cycle_seconds: self.cycle_seconds,
        })
    }

    /// How many periods ahead it predicts.
    pub fn horizon(&self) -> usize {
        self.emulator.design().horizon
    }

    /// The emulator (design and programs).
    pub fn emulator(&self) -> &FirEmulator {
        &self.emulator
    }
}

impl Implementation for FirDsp {
    fn info(&self) -> &ImplementationInfo {
        &self.info
    }

    fn predict(&mut self, window: &Window, out: &mut Prediction) -> Result<StepCost> {
        let dofs = self.rho.0.len();
        // The window's layout (a set padded to it: crate::predict::window).
        let layout = window.kind().dofs().len();
        if !window.is_full() || layout != dofs {
            return Err(Error::invalid(
                "window",
                "samples",
                format!(
                    "{} samples of {layout} DOFs: a full window of {dofs} DOFs is needed",
                    window.len(),
                ),
            ));
        }
        let mut host = CounterSet::default();
        let samples = window_samples(window, dofs, self.emulator.design().sample_frac, &mut host);
        let step = self.emulator.run(&samples)?;
        let design = self.emulator.design();
        out.dofs = dofs;
        for (i, o) in step.outputs.iter().enumerate() {
            out.position[i] =
                o[0] as f64 * design.output_lsb(Quantity::Position, i) + window.branch_offset(i);
            out.velocity[i] = o[1] as f64 * design.output_lsb(Quantity::Velocity, i);
            out.acceleration[i] = o[2] as f64 * design.output_lsb(Quantity::Acceleration, i);
        }
        self.counters.stage(STAGES[0]).add(&host);
        let mut cost = StepCost::default();
        for (k, name) in STAGES.iter().enumerate() {
            self.counters.stage(name).add(&step.counters[k]);
            // A quantity without code (a line's acceleration) has no stage.
            if k > 0 && self.emulator.design().coefficients[k - 1].is_none() {
                continue;
            }
            cost.push(Stage::from_cycles(
                *name,
                "dsp",
                step.cycles[k],
                1.0 / self.cycle_seconds,
            ));
        }
        Ok(cost)
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset_counters(&mut self) {
        self.counters.reset();
    }

    /// Per DSP, as the note says: vectors, coefficients and code of
    /// program memory, the DOF blocks of data memory.
    fn memory(&self) -> Vec<MemoryUse> {
        let Some(p) = self.emulator.program(0) else {
            return Vec::new();
        };
        let words = |role, used: u32, available: u32| MemoryUse {
            role,
            unit: MemoryUnit::Words,
            used: Some(u64::from(used)),
            available: Some(u64::from(available)),
        };
        vec![
            words(
                MemoryRole::Program,
                p.vector_words + p.table_words + p.code_words,
                self.spec.memory.program_words,
            ),
            words(MemoryRole::Data, p.data_words, self.spec.memory.data_words),
        ]
    }
}
