//! The compiler from a [`FixedPlan`] to a TMS320C25 program: the data
//! memory layout (samples, outputs, activations, biases, constants,
//! temporaries), the program-memory tables (weights for `MAC`, the sigmoid
//! table for `TBLR`), and the code: one block per module (preconditioning,
//! `CALL` of the network, postconditioning), the network subroutine (one
//! repeated `MAC` per unit), one sigmoid subroutine per layer, and (with
//! `Saturate`) the doubling chain that moves each network input into the
//! accumulator's high word so that OVM clamps it before `SACH` stores it.
//!
//! The program must fit the chip file's memory sizes; if it does not, the
//! error says which part does not fit and by how much.

use std::collections::BTreeMap;

use super::arith::{Overflow, Rounding};
use super::core::{Addr, Op};
use super::plan::FixedPlan;
use super::{Memory, MemoryMap};
use crate::predict::Quantity;
use crate::{Error, Result};

impl Program {
    /// The program as TI-style assembly: one instruction per line, labels
    /// `L<index>` where something branches or calls, stage marks as comments.
    pub fn listing(&self) -> String {
        let mut targets = std::collections::BTreeSet::new();
        for op in &self.ops {
            if let Op::B(t)
            | Op::Banz(t)
            | Op::Bgez(t)
            | Op::Blz(t)
            | Op::Bz(t)
            | Op::Bnz(t)
            | Op::Call(t) = op
            {
                targets.insert(*t);
            }
        }
        let mut s = format!(
            "; anticipator DSP program: {} code words, {} table words in program memory, {} data words\n",
            self.layout.code_words, self.layout.table_words, self.layout.data_words
        );
        for (i, op) in self.ops.iter().enumerate() {
            let label = if targets.contains(&(i as u16)) {
                format!("L{i}")
            } else {
                String::new()
            };
            s.push_str(&format!("{label:<8}{op}\n"));
        }
        s
    }
}

impl Program {
    /// The whole memory after loading, as `program.img` (docs/dsp.md): one
    /// word per line, `p ADDR WORD` (program) or `d ADDR WORD` (data), four
    /// hex digits each, `#` comments; a word not listed is 0. Program
    /// address 0 holds the reset vector, `B` to the code (`code_origin`,
    /// the initialisation, which ends in `IDLE`; the step's entry is
    /// `layout.entry`); the tables follow the vectors; the code is
    /// encoded by `asm.rs`, each direct operand on the page its `LDPK` set.
    pub fn image(&self) -> Result<String> {
        use super::asm::{self, BranchOp, Context, Ind, Instr};
        let origin = self.layout.code_origin;
        let entry = self.layout.entry;
        let mut s = format!(
            "# anticipator DSP image: reset vector B {origin:04X} (initialisation, then IDLE); step entry at p {entry:04X}\n\
             # p ADDR WORD: program memory, d ADDR WORD: data memory (hex); words not listed are 0\n"
        );
        let reset = asm::encode(&Instr::Branch(BranchOp::B, origin, Ind::Plain, None))?;
        for (k, w) in reset.as_slice().iter().enumerate() {
            s.push_str(&format!("p {k:04X} {w:04X}\n"));
        }
        let mut pm = self.program_init.clone();
        pm.sort_by_key(|&(a, _)| a);
        for (a, v) in pm {
            s.push_str(&format!("p {a:04X} {:04X}\n", v as u16));
        }
        let base = Context::for_ops(&self.ops, origin, None)?;
        let mut at = origin as u32;
        for op in &self.ops {
            let ctx = Context {
                dp: direct_page(op),
                ..base.clone()
            };
            if let Some(words) = asm::encode_core(op, &ctx)? {
                for w in words.as_slice() {
                    s.push_str(&format!("p {at:04X} {w:04X}\n"));
                    at += 1;
                }
            }
        }
        let mut dm = self.data_init.clone();
        dm.sort_by_key(|&(a, _)| a);
        for (a, v) in dm {
            s.push_str(&format!("d {a:04X} {:04X}\n", v as u16));
        }
        Ok(s)
    }
}

/// Where things are in data memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Samples of DOF `i`: 12 words from `samples + 12 i` (hi, lo of s0..s5).
    pub samples: u16,
    /// Output of module `m` (of the whole plan): hi, lo at `outputs + 2 m`.
    pub outputs: u16,
    /// Network input buffer (3 words), then the layer buffers.
    pub layer_buffers: Vec<u16>,
    /// Data words used.
    pub data_words: u32,
    /// Program words: code.
    pub code_words: u32,
    /// Program words: weights and sigmoid table.
    pub table_words: u32,
    /// Program address of the sigmoid table (the weights follow it): just
    /// past the reset and interrupt vectors.
    pub table_origin: u16,
    /// Program address of the first instruction (after the tables): the
    /// initialisation the reset vector branches to.
    pub code_origin: u16,
    /// Program address of one prediction step (the manifest's `io.entry`).
    pub entry: u16,
}

/// A compiled program and its layout.
#[derive(Clone, Debug)]
pub struct Program {
    /// Instructions (branch targets are indices): the initialisation from
    /// index 0 (ends with `IDLE`), the step from `entry`.
    pub ops: Vec<Op>,
    /// Index in `ops` of the step's first instruction.
    pub entry: u16,
    /// Initial data memory contents `(address, value)` (constants, biases).
    pub data_init: Vec<(u16, i16)>,
    /// Program-memory data `(address, value)` (weights, table).
    pub program_init: Vec<(u16, i16)>,
    /// Layout.
    pub layout: Layout,
    /// The modules (indices into the plan) the program runs, in order.
    pub modules: Vec<usize>,
}

/// The data allocator: fills the map's RAM regions in order (contiguous
/// blocks merged, an allocation never straddles two regions); what does
/// not fit is counted in `missing` and refused at the end.
struct Data {
    regions: Vec<(u32, u32)>,
    region: usize,
    next: u32,
    used: u32,
    missing: u32,
    init: Vec<(u16, i16)>,
    constants: BTreeMap<i16, u16>,
}

impl Data {
    fn new(map: Option<&MemoryMap>, data_words: u32) -> Self {
        let mut regions: Vec<(u32, u32)> = Vec::new();
        match map {
            Some(m) => {
                for b in m.usable() {
                    match regions.last_mut() {
                        Some(last) if last.1 == b.start => last.1 = b.start + b.words,
                        _ => regions.push((b.start, b.start + b.words)),
                    }
                }
            }
            None => regions.push((0, data_words.min(0x1_0000))),
        }
        let next = regions.first().map_or(0, |r| r.0);
        Data {
            regions,
            region: 0,
            next,
            used: 0,
            missing: 0,
            init: Vec::new(),
            constants: BTreeMap::new(),
        }
    }
    fn alloc(&mut self, words: u32) -> u16 {
        while let Some(&(_, end)) = self.regions.get(self.region) {
            if self.next + words <= end {
                let a = self.next;
                self.next += words;
                self.used += words;
                return a as u16;
            }
            self.region += 1;
            if let Some(&(start, _)) = self.regions.get(self.region) {
                self.next = start;
            }
        }
        self.missing += words;
        0
    }
    fn constant(&mut self, v: i16) -> u16 {
        if let Some(&a) = self.constants.get(&v) {
            return a;
        }
        let a = self.alloc(1);
        self.init.push((a, v));
        self.constants.insert(v, a);
        a
    }
    fn word(&mut self, v: i16) -> u16 {
        let a = self.alloc(1);
        self.init.push((a, v));
        a
    }
}

struct Code {
    ops: Vec<Op>,
}

impl Code {
    fn here(&self) -> u16 {
        self.ops.len() as u16
    }
    fn push(&mut self, op: Op) {
        self.ops.push(op);
    }
    /// Adds half an LSB of a right shift by `e` (when rounding).
    fn add_half(&mut self, d: &mut Data, e: i32, rounding: Rounding) {
        if rounding == Rounding::RoundHalfUp && e > 0 {
            if e - 1 <= 15 {
                let one = d.constant(1);
                self.push(Op::Add(Addr::Direct(one), (e - 1) as u8));
            } else {
                let c = d.constant(1 << (e - 17));
                self.push(Op::Addh(Addr::Direct(c)));
            }
        }
    }
    /// Stores the low word of `ACC >> e` (`e` in -7..=31); ACC may be shifted.
    fn narrow(&mut self, dst: u16, e: i32, checked: bool) {
        let a = Addr::Direct(dst);
        match e {
            e if e <= 0 => self.push(Op::Sacl(a, (-e) as u8, checked)),
            1..=8 => {
                self.sfr(e);
                self.push(Op::Sacl(a, 0, checked));
            }
            9..=16 => self.push(Op::Sach(a, (16 - e) as u8, checked)),
            _ => {
                self.sfr(e - 16);
                self.push(Op::Sach(a, 0, checked));
            }
        }
    }
    /// The network-input store: the low word of `ACC >> e` as [`Self::narrow`]
    /// with `Wrap`; with `Saturate` (and `e < 16`) a `CALL` into the
    /// doubling chain (see [`compile`]) doubles ACC `16 - e` times, an ALU
    /// add of ACC to itself saturating under OVM, so that the value sits in
    /// the high word, then `SACH` stores it: an out-of-range input is
    /// clamped to 0x7FFF / 0x8000 instead of losing its sign. The call is
    /// recorded in `calls` (instruction, doublings) to be patched.
    fn narrow_input(&mut self, dst: u16, e: i32, overflow: Overflow, calls: &mut Vec<(u16, u32)>) {
        if overflow == Overflow::Wrap || e >= 16 {
            self.narrow(dst, e, true);
            return;
        }
        calls.push((self.here(), (16 - e) as u32));
        self.push(Op::Call(0));
        self.push(Op::Sach(Addr::Direct(dst), 0, false));
    }
    fn sfr(&mut self, n: i32) {
        match n {
            0 => {}
            1 => self.push(Op::Sfr),
            n => {
                self.push(Op::Rptk((n - 1) as u8));
                self.push(Op::Sfr);
            }
        }
    }
    fn load_double(&mut self, hi: u16) {
        self.push(Op::Zalh(Addr::Direct(hi)));
        self.push(Op::Adds(Addr::Direct(hi + 1)));
    }
    fn add_double(&mut self, hi: u16) {
        self.push(Op::Addh(Addr::Direct(hi)));
        self.push(Op::Adds(Addr::Direct(hi + 1)));
    }
    fn sub_double(&mut self, hi: u16) {
        self.push(Op::Subh(Addr::Direct(hi)));
        self.push(Op::Subs(Addr::Direct(hi + 1)));
    }
    fn store_double(&mut self, hi: u16) {
        self.push(Op::Sach(Addr::Direct(hi), 0, false));
        self.push(Op::Sacl(Addr::Direct(hi + 1), 0, false));
    }
}

fn pm_code(shift: i32) -> u8 {
    match shift {
        0 => 0,
        1 => 1,
        4 => 2,
        _ => 3,
    }
}

/// Compiles the modules `modules` (indices into `plan.modules`) for a part
/// with the memory `memory`: data in the map's RAM blocks (never on a
/// register or reserved address), the tables in program memory past the
/// vectors, the code after them.
pub fn compile(
    plan: &FixedPlan,
    modules: &[usize],
    dofs: usize,
    memory: &Memory,
) -> Result<Program> {
    let data_words = memory.data_words;
    let program_words = memory.program_words;
    let map = memory.map.as_deref();
    let n_layers = plan.layers.len();
    if n_layers + 2 > super::core::MAX_STAGES {
        return Err(Error::Unsupported(format!(
            "a network of {n_layers} layers: the DSP compiler handles at most {}",
            super::core::MAX_STAGES - 2
        )));
    }
    let rounding = plan.rounding;
    let mut d = Data::new(map, data_words);
    let samples = d.alloc(12 * dofs as u32);
    let outputs = d.alloc(2 * plan.modules.len() as u32);
    let mut layer_buffers = vec![d.alloc(3)];
    for l in &plan.layers {
        layer_buffers.push(d.alloc(l.outputs as u32));
    }
    let mut biases = Vec::new();
    for l in &plan.layers {
        let base = d.alloc(l.biases.len() as u32);
        for (k, &b) in l.biases.iter().enumerate() {
            d.init.push((base + k as u16, b));
        }
        biases.push(base);
    }
    // Temporaries.
    let diffs = d.alloc(10);
    let d16 = d.alloc(3);
    let abs_hi = d.alloc(2);
    let [sign, y0, y1, frac, diff, tmp, yabs, nh, nl, idx] = std::array::from_fn(|_| d.alloc(1));
    let [q2, q1, q0, rem, nsign] = std::array::from_fn(|_| d.alloc(1));
    let quotient = d.alloc(2);
    // The saturating input store doubles ACC through these two words.
    let doubling = d.alloc(2);

    // Program memory: the vectors, the sigmoid table, the weights, the code.
    let mut program_init = Vec::new();
    let table_origin: u32 = map.map_or(0, |m| m.vector_words);
    let table_base = table_origin as u16;
    for (k, &v) in plan.table.iter().enumerate() {
        program_init.push((table_base + k as u16, v));
    }
    let mut next_pm = table_origin + plan.table.len() as u32;
    let mut weight_base = Vec::new();
    for l in &plan.layers {
        weight_base.push(next_pm as u16);
        for (k, &w) in l.weights.iter().enumerate() {
            program_init.push(((next_pm + k as u32) as u16, w));
        }
        next_pm += l.weights.len() as u32;
    }
    let table_words = next_pm - table_origin;
    if next_pm > 32767 {
        return Err(Error::Unsupported(format!(
            "the DSP tables take {table_words} program words: more than the 32K TBLR can address with a positive index"
        )));
    }
    let n_tab = d.constant(plan.table_entries() as i16);
    let t_base = d.constant(table_base as i16);
    let t_end = d.constant(plan.table[plan.table_entries()]);

    let mut c = Code { ops: Vec::new() };
    // The initialisation the reset vector reaches: the modes every step
    // relies on (OVM, ARP 1), then IDLE; the step's entry follows.
    c.push(match plan.overflow {
        Overflow::Saturate => Op::Sovm,
        Overflow::Wrap => Op::Rovm,
    });
    c.push(Op::Larp(1));
    c.push(Op::Idle);
    let entry = c.here();
    // Call targets are patched once the subroutines are placed.
    let mut net_calls = Vec::new();
    let mut input_calls: Vec<(u16, u32)> = Vec::new();
    for &mi in modules {
        let m = &plan.modules[mi];
        let s = samples + 12 * m.dof as u16;
        let scale = d.word(m.scale);
        let rho = d.word(m.rho);
        let recip = d.word(m.recip);
        c.push(Op::Mark(0));
        c.push(Op::Spm(0));
        let needed = m.quantity.samples_needed() - 1;
        for k in 0..needed {
            let hi = s + 2 * k as u16;
            c.load_double(hi);
            c.sub_double(hi + 2);
            c.store_double(diffs + 2 * k as u16);
        }
        for j in 0..3u16 {
            let dj = diffs + 2 * j;
            c.load_double(dj);
            match m.quantity {
                Quantity::Position => {}
                Quantity::Velocity => c.sub_double(dj + 2),
                Quantity::Acceleration => {
                    c.sub_double(dj + 2);
                    c.sub_double(dj + 2);
                    c.add_double(dj + 4);
                }
            }
            c.add_half(&mut d, m.diff_shift, rounding);
            c.narrow_input(d16 + j, m.diff_shift, plan.overflow, &mut input_calls);
            c.push(Op::Lt(Addr::Direct(d16 + j)));
            c.push(Op::Mpy(Addr::Direct(scale)));
            c.push(Op::Pac);
            c.add_half(&mut d, m.scale_frac, rounding);
            c.narrow_input(
                layer_buffers[0] + j,
                m.scale_frac,
                plan.overflow,
                &mut input_calls,
            );
        }
        net_calls.push(c.here());
        c.push(Op::Call(0));
        c.push(Op::Mark((n_layers + 1) as u8));
        c.push(Op::Spm(0));
        c.push(Op::Lt(Addr::Direct(layer_buffers[n_layers])));
        c.push(Op::Mpy(Addr::Direct(rho)));
        c.push(Op::Pac);
        c.add_half(&mut d, m.post_shift, rounding);
        c.sfr(m.post_shift);
        let out = outputs + 2 * mi as u16;
        match m.quantity {
            Quantity::Position => c.add_double(s),
            Quantity::Velocity => c.add_double(diffs),
            Quantity::Acceleration => {
                c.add_double(diffs);
                c.sub_double(diffs + 2);
            }
        }
        if m.quantity != Quantity::Position {
            match plan.division {
                super::Division::Reciprocal => {
                    c.push(Op::Sach(Addr::Direct(nh), 0, false));
                    c.push(Op::Sacl(Addr::Direct(nl), 0, false));
                    c.push(Op::Lt(Addr::Direct(recip)));
                    c.push(Op::Mpyu(Addr::Direct(nl)));
                    c.push(Op::Pac);
                    c.push(Op::Sach(Addr::Direct(tmp), 0, false));
                    c.push(Op::Lac(Addr::Direct(tmp), 0));
                    c.push(Op::Mpy(Addr::Direct(nh)));
                    c.push(Op::Apac);
                }
                super::Division::Subc => {
                    let a = Addr::Direct;
                    c.push(Op::Sach(a(nsign), 0, false));
                    c.push(Op::Abs);
                    c.push(Op::Sach(a(nh), 0, false));
                    c.push(Op::Sacl(a(nl), 0, false));
                    // Three 16-step passes over |N| << 16 (words nh, nl, 0).
                    c.push(Op::Zac);
                    c.push(Op::Adds(a(nh)));
                    c.push(Op::Rptk(15));
                    c.push(Op::Subc(a(recip)));
                    c.push(Op::Sacl(a(q2), 0, false));
                    c.push(Op::Sach(a(rem), 0, false));
                    c.push(Op::Zalh(a(rem)));
                    c.push(Op::Adds(a(nl)));
                    c.push(Op::Rptk(15));
                    c.push(Op::Subc(a(recip)));
                    c.push(Op::Sacl(a(q1), 0, false));
                    c.push(Op::Sach(a(rem), 0, false));
                    c.push(Op::Zalh(a(rem)));
                    c.push(Op::Rptk(15));
                    c.push(Op::Subc(a(recip)));
                    c.push(Op::Sacl(a(q0), 0, false));
                    // The quotient must fit 31 bits.
                    c.push(Op::Lac(a(q2), 0));
                    let bnz = c.here();
                    c.push(Op::Bnz(0));
                    c.load_double(q1);
                    let bok = c.here();
                    c.push(Op::Bgez(0));
                    let ovf = c.here();
                    c.push(Op::CountWrap);
                    let ok = c.here();
                    c.ops[bnz as usize] = Op::Bnz(ovf);
                    c.ops[bok as usize] = Op::Bgez(ok);
                    c.load_double(q1);
                    c.store_double(quotient);
                    c.push(Op::Lac(a(nsign), 0));
                    let bpos = c.here();
                    c.push(Op::Bgez(0));
                    c.load_double(quotient);
                    c.push(Op::Neg);
                    let bdone = c.here();
                    c.push(Op::B(0));
                    let pos = c.here();
                    c.load_double(quotient);
                    let done = c.here();
                    c.ops[bpos as usize] = Op::Bgez(pos);
                    c.ops[bdone as usize] = Op::B(done);
                }
            }
        }
        c.store_double(out);
    }
    c.push(Op::Idle);

    // The doubling chain of the saturating input stores: `n` doublings of
    // ACC (`SACH t`, `SACL t+1`, `ADDH t`, `ADDS t+1`: ACC += ACC, saturating
    // under OVM) from the entry `n` links before the RET.
    if let Some(longest) = input_calls.iter().map(|&(_, n)| n).max() {
        let chain = c.here();
        for _ in 0..longest {
            c.store_double(doubling);
            c.add_double(doubling);
        }
        c.push(Op::Ret);
        for &(at, n) in &input_calls {
            c.ops[at as usize] = Op::Call(chain + 4 * (longest - n) as u16);
        }
    }

    // The sigmoid subroutines, one per layer (their index shifts differ).
    let mut sig_entry = Vec::new();
    for l in &plan.layers {
        sig_entry.push(c.here());
        c.push(Op::Sach(Addr::Direct(sign), 0, false));
        c.push(Op::Abs);
        c.store_double(abs_hi);
        // Index and fraction of |s|: index = |s| >> sh, frac = low 15 bits
        // of |s| >> (sh - 15). |s| < 0 only where ABS wrapped the most
        // negative sum. Both paths give the same bits (docs/dsp.md).
        let sh = l.index_shift;
        let blz;
        let mut bgez = None;
        if sh >= 15 {
            // Compare |s| with entries << sh in 32 bits, then one shift by
            // sh - 15 leaves the index above bit 15 and the fraction below.
            blz = c.here();
            c.push(Op::Blz(0));
            let threshold = (plan.table_entries() as i64) << sh;
            if threshold <= i32::MAX as i64 {
                let t_hi = d.constant((threshold >> 16) as i16);
                let t_lo = d.constant((threshold & 0xFFFF) as u16 as i16);
                c.push(Op::Subh(Addr::Direct(t_hi)));
                c.push(Op::Subs(Addr::Direct(t_lo)));
                bgez = Some(c.here());
                c.push(Op::Bgez(0));
                c.load_double(abs_hi);
            }
            c.sfr(sh - 15);
            c.push(Op::Sach(Addr::Direct(idx), 1, false));
            // The fraction's 15 bits stored shifted left by one (bit 15 of
            // the low word, the index's LSB, falls out): 2 frac, unsigned.
            c.push(Op::Sacl(Addr::Direct(frac), 1, false));
            c.push(Op::Lac(Addr::Direct(idx), 0));
            c.push(Op::Add(Addr::Direct(t_base), 0));
            c.push(Op::Tblr(Addr::Direct(y0)));
            c.push(Op::Addk(1));
            c.push(Op::Tblr(Addr::Direct(y1)));
        } else {
            c.sfr(sh);
            blz = c.here();
            c.push(Op::Blz(0));
            c.push(Op::Sub(Addr::Direct(n_tab), 0));
            bgez = Some(c.here());
            c.push(Op::Bgez(0));
            c.push(Op::Add(Addr::Direct(n_tab), 0));
            c.push(Op::Add(Addr::Direct(t_base), 0));
            c.push(Op::Tblr(Addr::Direct(y0)));
            c.push(Op::Addk(1));
            c.push(Op::Tblr(Addr::Direct(y1)));
            c.load_double(abs_hi);
            c.narrow(frac, sh - 15, false);
        }
        // `doubled`: frac holds 2 frac (sh >= 15); the product 2 frac diff
        // (MPYU: the table rises, so diff >= 0) rounded at bit 16 is the
        // same term as frac diff rounded at bit 15.
        let doubled = sh >= 15;
        if !doubled {
            c.push(Op::Lac(Addr::Direct(frac), 0));
            c.push(Op::Andk(0x7FFF));
            c.push(Op::Sacl(Addr::Direct(frac), 0, false));
        }
        c.push(Op::Lac(Addr::Direct(y1), 0));
        c.push(Op::Sub(Addr::Direct(y0), 0));
        c.push(Op::Sacl(Addr::Direct(diff), 0, true));
        if l.product_shift != 0 {
            c.push(Op::Spm(0));
        }
        c.push(Op::Lt(Addr::Direct(frac)));
        if doubled {
            c.push(Op::Mpyu(Addr::Direct(diff)));
            c.push(Op::Pac);
            c.add_half(&mut d, 16, rounding);
            c.narrow(tmp, 16, true);
        } else {
            c.push(Op::Mpy(Addr::Direct(diff)));
            c.push(Op::Pac);
            c.add_half(&mut d, 15, rounding);
            c.narrow(tmp, 15, true);
        }
        c.push(Op::Lac(Addr::Direct(tmp), 0));
        c.push(Op::Add(Addr::Direct(y0), 0));
        let b_fix = c.here();
        c.push(Op::B(0));
        let clamp = c.here();
        if !plan.table_saturated {
            c.push(Op::CountClip);
        }
        c.push(Op::Lac(Addr::Direct(t_end), 0));
        // The sign fix; the result returns in ACC (the caller stores it).
        let fix = c.here();
        c.push(Op::Sacl(Addr::Direct(yabs), 0, false));
        c.push(Op::Lac(Addr::Direct(sign), 0));
        let bpos = c.here();
        c.push(Op::Bgez(0));
        c.push(Op::Lac(Addr::Direct(yabs), 0));
        c.push(Op::Neg);
        c.push(Op::Ret);
        let pos = c.here();
        c.push(Op::Lac(Addr::Direct(yabs), 0));
        c.push(Op::Ret);
        c.ops[blz as usize] = Op::Blz(clamp);
        if let Some(at) = bgez {
            c.ops[at as usize] = Op::Bgez(clamp);
        }
        c.ops[b_fix as usize] = Op::B(fix);
        c.ops[bpos as usize] = Op::Bgez(pos);
    }

    // The network subroutine.
    let net = c.here();
    for (k, l) in plan.layers.iter().enumerate() {
        c.push(Op::Mark((k + 1) as u8));
        // The sigmoid leaves PM alone when the layer's mode is 0: one SPM.
        if l.product_shift == 0 {
            c.push(Op::Spm(0));
        }
        for i in 0..l.outputs {
            if l.product_shift != 0 {
                c.push(Op::Spm(pm_code(l.product_shift)));
            }
            c.push(Op::Lac(
                Addr::Direct(biases[k] + i as u16),
                l.bias_shift as u8,
            ));
            c.push(Op::Mpyk(0));
            c.push(Op::Lrlk(1, layer_buffers[k]));
            if l.inputs > 1 {
                c.push(Op::Rptk((l.inputs - 1) as u8));
            }
            if l.inputs > 256 {
                return Err(Error::Unsupported(format!(
                    "layer {}: {} inputs, RPTK repeats at most 256",
                    k + 1,
                    l.inputs
                )));
            }
            c.push(Op::Mac(
                weight_base[k] + (i * l.inputs) as u16,
                Addr::IndInc,
            ));
            c.push(Op::Apac);
            c.push(Op::Call(sig_entry[k]));
            c.push(Op::Sacl(
                Addr::Direct(layer_buffers[k + 1] + i as u16),
                0,
                true,
            ));
        }
    }
    c.push(Op::Ret);
    for at in net_calls {
        c.ops[at as usize] = Op::Call(net);
    }

    let (ops, entry) = paged(c.ops, entry)?;
    let code_words: u32 = ops.iter().map(Op::words).sum();
    let entry_address = ((table_origin + table_words) as u16)
        + ops[..entry as usize].iter().map(Op::words).sum::<u32>() as u16;
    let data_used = d.used + d.missing;
    let capacity: u32 = d.regions.iter().map(|r| r.1 - r.0).sum();
    if d.missing > 0 || data_used > data_words {
        let room = capacity.min(data_words);
        let where_ = match map {
            Some(m) => m
                .usable()
                .iter()
                .map(|b| format!("{} 0x{:04X}..0x{:04X}", b.name, b.start, b.start + b.words))
                .collect::<Vec<_>>()
                .join(", "),
            None => format!("0x0000..0x{:04X}", data_words),
        };
        return Err(Error::Unsupported(format!(
            "the DSP program needs {data_used} data words (samples {}, outputs {}, activations {}, biases, constants and temporaries); dsp.memory.data_words and the RAM of dsp.memory.map ({where_}) hold {room}: {} too many, the model does not fit",
            12 * dofs,
            2 * plan.modules.len(),
            3 + plan.layers.iter().map(|l| l.outputs).sum::<usize>(),
            data_used.saturating_sub(room)
        )));
    }
    let vector_words = table_origin;
    if vector_words + code_words + table_words > program_words {
        return Err(Error::Unsupported(format!(
            "the DSP program needs {} program words (vectors {vector_words}, code {code_words}, sigmoid table {}, weights {}), dsp.memory.program_words is {program_words}: {} too many",
            vector_words + code_words + table_words,
            plan.table.len(),
            table_words as usize - plan.table.len(),
            vector_words + code_words + table_words - program_words
        )));
    }
    Ok(Program {
        ops,
        entry,
        data_init: d.init,
        program_init,
        layout: Layout {
            samples,
            outputs,
            layer_buffers,
            data_words: data_used,
            code_words,
            table_words,
            table_origin: table_base,
            code_origin: ((table_origin + table_words) as u16),
            entry: entry_address,
        },
        modules: modules.to_vec(),
    })
}

/// The data operand of `op`, if it has one.
pub fn operand(op: &Op) -> Option<Addr> {
    match *op {
        Op::Lac(a, _)
        | Op::Add(a, _)
        | Op::Sub(a, _)
        | Op::Addh(a)
        | Op::Subh(a)
        | Op::Adds(a)
        | Op::Subs(a)
        | Op::Zalh(a)
        | Op::Zalr(a)
        | Op::Sach(a, ..)
        | Op::Sacl(a, ..)
        | Op::Lt(a)
        | Op::Lta(a)
        | Op::Mpy(a)
        | Op::Mpyu(a)
        | Op::Mac(_, a)
        | Op::Macd(_, a)
        | Op::Rpt(a)
        | Op::Subc(a)
        | Op::Tblr(a) => Some(a),
        _ => None,
    }
}

/// The data page (`address >> 7`) a direct operand of `op` needs.
pub fn direct_page(op: &Op) -> Option<u16> {
    match operand(op) {
        Some(Addr::Direct(x)) => Some(x >> 7),
        _ => None,
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Dp {
    Unvisited,
    Known(u16),
    Unknown,
}

fn meet(a: Dp, b: Dp) -> Dp {
    match (a, b) {
        (Dp::Unvisited, x) | (x, Dp::Unvisited) => x,
        (Dp::Known(p), Dp::Known(q)) if p == q => a,
        _ => Dp::Unknown,
    }
}

/// Inserts `LDPK` where a direct operand's page is not the one DP is known
/// to hold: a forward data-flow pass over the control flow (branches meet,
/// a subroutine's entry meets its callers, DP is unknown after a `CALL`
/// returns, at the start and at the step's `entry`). A repeated instruction's page is loaded
/// before its `RPTK`. Branch targets are renumbered.
fn paged(ops: Vec<Op>, entry: u16) -> Result<(Vec<Op>, u16)> {
    let n = ops.len();
    let need = |i: usize| -> Option<u16> {
        match ops[i] {
            Op::Rptk(_) => ops.get(i + 1).and_then(direct_page),
            Op::Rpt(_) => {
                let p = direct_page(&ops[i]);
                match (p, ops.get(i + 1).and_then(direct_page)) {
                    (Some(a), Some(b)) if a != b => None,
                    (a, b) => a.or(b),
                }
            }
            ref op => direct_page(op),
        }
    };
    for (i, op) in ops.iter().enumerate() {
        if let (Op::Rpt(_), Some(a), Some(b)) =
            (op, direct_page(op), ops.get(i + 1).and_then(direct_page))
            && a != b
        {
            return Err(Error::Unsupported(format!(
                "instruction {i}: RPT on data page {a} repeats an instruction on page {b}"
            )));
        }
    }
    let mut state = vec![Dp::Unvisited; n + 1];
    state[0] = Dp::Unknown;
    state[entry as usize] = Dp::Unknown;
    let mut work: Vec<usize> = vec![0, entry as usize];
    let push = |state: &mut Vec<Dp>, work: &mut Vec<usize>, t: usize, v: Dp| {
        if t <= n {
            let m = meet(state[t], v);
            if m != state[t] {
                state[t] = m;
                work.push(t);
            }
        }
    };
    while let Some(i) = work.pop() {
        if i >= n {
            continue;
        }
        let out = match need(i) {
            Some(p) => Dp::Known(p),
            None => state[i],
        };
        match ops[i] {
            Op::B(t) => push(&mut state, &mut work, t as usize, out),
            Op::Banz(t) | Op::Bgez(t) | Op::Blz(t) | Op::Bz(t) | Op::Bnz(t) => {
                push(&mut state, &mut work, t as usize, out);
                push(&mut state, &mut work, i + 1, out);
            }
            Op::Call(t) => {
                push(&mut state, &mut work, t as usize, out);
                push(&mut state, &mut work, i + 1, Dp::Unknown);
            }
            Op::Ret | Op::Idle => {}
            _ => push(&mut state, &mut work, i + 1, out),
        }
    }
    let mut new_index = Vec::with_capacity(n + 1);
    let mut out = Vec::with_capacity(n + n / 4);
    for (i, &op) in ops.iter().enumerate() {
        new_index.push(out.len() as u16);
        if let Some(p) = need(i)
            && state[i] != Dp::Known(p)
        {
            out.push(Op::Ldpk(p));
        }
        out.push(op);
    }
    new_index.push(out.len() as u16);
    let re = |t: u16| new_index[t as usize];
    for op in &mut out {
        *op = match *op {
            Op::B(t) => Op::B(re(t)),
            Op::Banz(t) => Op::Banz(re(t)),
            Op::Bgez(t) => Op::Bgez(re(t)),
            Op::Blz(t) => Op::Blz(re(t)),
            Op::Bz(t) => Op::Bz(re(t)),
            Op::Bnz(t) => Op::Bnz(re(t)),
            Op::Call(t) => Op::Call(re(t)),
            other => other,
        };
    }
    Ok((out, re(entry)))
}
