//! The compiler from a [`FixedPlan`] to a TMS320C25 program: the data
//! memory layout (samples, outputs, the network's per-unit words on one data
//! page, the sigmoid table, constants, temporaries), the program-memory
//! tables (the sigmoid table, copied to data RAM at reset, and the weights
//! for `MAC`), and the code: the initialisation, one block per module
//! (preconditioning, `CALL` of the network, postconditioning), the shared
//! saturating-store subroutines, and the network subroutine (per unit a
//! repeated `MAC`, then the sigmoid inlined on each sign's path: docs/dsp.md,
//! "The program").
//!
//! The program must fit the chip file's memory sizes; if it does not, the
//! error says which part does not fit and by how much.

use std::collections::BTreeMap;

use super::buffers::{Code, Data};
use super::plan::FixedPlan;
use super::{constants, emit, layout};
use crate::hardware::dsp::Memory;
use crate::hardware::dsp::core::{Addr, Op};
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
        use crate::hardware::dsp::asm::{self, BranchOp, Context, Ind, Instr};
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

impl Program {
    /// The stage marks as program addresses, in address order: `(address,
    /// stage)` for every `Mark` of the code, the address being that of the
    /// instruction after it (a mark takes no word). An instruction's cycles
    /// go to the stage of the last mark executed before it (the manifest's
    /// `io.stages`, docs/dsp.md).
    pub fn stage_marks(&self) -> Vec<(u16, u8)> {
        let mut at = self.layout.code_origin as u32;
        let mut marks = Vec::new();
        for op in &self.ops {
            if let Op::Mark(k) = op {
                marks.push((at as u16, *k));
            }
            at += op.words();
        }
        marks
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
    /// Program words: the sigmoid table when it stays in program memory
    /// (read by `TBLR`), then the weights (read by `MAC`).
    pub table_words: u32,
    /// Program address of those tables: just past the reset and interrupt
    /// vectors.
    pub table_origin: u16,
    /// Data address of the sigmoid table (`entries + 1` words, read through
    /// AR1 by the inlined sigmoid); 0 when the table stays in program
    /// memory.
    pub sigmoid_table: u16,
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

/// Compiles the modules `modules` (indices into `plan.modules`) for a part
/// with the memory `memory`: data in the map's RAM blocks (never on a
/// register or reserved address), the tables in program memory past the
/// vectors, the code after them. The sigmoid table goes to data RAM (read
/// through AR1) when everything fits there, else to program memory (read
/// by `TBLR`).
pub fn compile(
    plan: &FixedPlan,
    modules: &[usize],
    dofs: usize,
    memory: &Memory,
) -> Result<Program> {
    // Fastest first: the table in data RAM and each sign on its own path;
    // then one shared path (smaller code), then the table in program memory.
    let mut first = None;
    for (table_in_data, compact) in [(true, false), (true, true), (false, false), (false, true)] {
        let mut short = false;
        match compile_with(
            plan,
            modules,
            dofs,
            memory,
            table_in_data,
            compact,
            &mut short,
        ) {
            Ok(p) => return Ok(p),
            Err(e) => {
                let retry = short;
                first.get_or_insert(e);
                if !retry {
                    break;
                }
            }
        }
    }
    Err(first.expect("one attempt ran"))
}

/// One attempt of [`compile`]: the passes in order (the checks, the data
/// layout, the unit constants, the conditioning temporaries, the program
/// tables, the code), then the fit against the chip's memories. `short` is
/// set when the attempt failed for want of room that another attempt might
/// find.
fn compile_with(
    plan: &FixedPlan,
    modules: &[usize],
    dofs: usize,
    memory: &Memory,
    table_in_data: bool,
    compact: bool,
    short: &mut bool,
) -> Result<Program> {
    check_limits(plan)?;
    let map = memory.map.as_deref();
    let mut d = Data::new(map, memory.data_words);
    let vector_words = crate::hardware::dsp::MemoryMap::vector_words_of(map);
    let mut words = layout::network_words(plan, &mut d, dofs, table_in_data, vector_words);
    let consts = constants::unit_constants(plan, &mut d, &mut words, table_in_data);
    let temps = layout::conditioning_temps(plan, modules, &mut d);
    let tables = layout::program_tables(plan, &words.table, vector_words)?;

    let mut c = Code::new();
    emit::emit_init(&mut c, &mut d, plan, &words, table_in_data);
    let entry = c.here();
    let net = c.label();
    let mut stubs = BTreeMap::new();
    let block = emit::ModuleBlock {
        plan,
        words: &words,
        temps: &temps,
        net,
    };
    for &mi in modules {
        block.emit(&mut c, &mut d, mi, &mut stubs);
    }
    c.push(Op::Idle);
    c.saturating_stores(&mut d, &stubs, temps.tmp);
    c.bind(net);
    emit::Network {
        plan,
        words: &words,
        consts: &consts,
        weight_base: &tables.weight_base,
        table_in_data,
        compact,
    }
    .emit(&mut c);
    c.resolve();
    let (ops, entry) = paged(c.ops, entry)?;
    let fit = Fit {
        plan,
        dofs,
        memory,
        table_in_data,
        compact,
    };
    fit.program(d, ops, entry, words, tables, modules, short)
}

/// The limits of the compiler: the stages the core keeps apart, the inputs
/// one `RPTK` repeats, the table entries the inlined lookup compares.
fn check_limits(plan: &FixedPlan) -> Result<()> {
    let n_layers = plan.layers.len();
    if n_layers + 2 > crate::hardware::dsp::core::MAX_STAGES {
        return Err(Error::Unsupported(format!(
            "a network of {n_layers} layers: the DSP compiler handles at most {}",
            crate::hardware::dsp::core::MAX_STAGES - 2
        )));
    }
    for (k, l) in plan.layers.iter().enumerate() {
        if l.inputs > 256 {
            return Err(Error::Unsupported(format!(
                "layer {}: {} inputs, RPTK repeats at most 256",
                k + 1,
                l.inputs
            )));
        }
    }
    let n = plan.table_entries();
    if n > 32767 {
        return Err(Error::Unsupported(format!(
            "a sigmoid table of {n} entries: the inlined lookup compares the index in the accumulator's high word, at most 32767"
        )));
    }
    Ok(())
}

/// The last step of an attempt: the program checked against the chip's
/// data and program memories, and assembled with its layout.
struct Fit<'a> {
    plan: &'a FixedPlan,
    dofs: usize,
    memory: &'a Memory,
    table_in_data: bool,
    compact: bool,
}

impl Fit<'_> {
    /// The program of `ops` (the step from `entry`) with the data `d`, the
    /// words `words` and the tables `tables`; an error saying what does not
    /// fit and by how much otherwise (`short` set as [`compile_with`] says).
    #[allow(clippy::too_many_arguments)]
    fn program(
        &self,
        d: Data,
        ops: Vec<Op>,
        entry: u16,
        words: layout::NetWords,
        tables: layout::Tables,
        modules: &[usize],
        short: &mut bool,
    ) -> Result<Program> {
        let (plan, dofs, table_in_data) = (self.plan, self.dofs, self.table_in_data);
        let (data_words, program_words) = (self.memory.data_words, self.memory.program_words);
        let map = self.memory.map.as_deref();
        let layout::Tables {
            program_init,
            table_origin,
            table_words,
            ..
        } = tables;
        let table = &words.table;
        let code_words: u32 = ops.iter().map(Op::words).sum();
        let entry_address = ((table_origin + table_words) as u16)
            + ops[..entry as usize].iter().map(Op::words).sum::<u32>() as u16;
        let data_used = d.used + d.missing;
        let capacity: u32 = d.regions.iter().map(|r| r.1 - r.0).sum();
        if d.missing > 0 || data_used > data_words {
            *short = table_in_data || !self.compact;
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
                "the DSP program needs {data_used} data words (samples {}, outputs {}, activations {}, sigmoid table {}, biases, constants and temporaries); dsp.memory.data_words and the RAM of dsp.memory.map ({where_}) hold {room}: {} too many, the model does not fit",
                12 * dofs,
                2 * plan.modules.len(),
                3 + plan.layers.iter().map(|l| l.outputs).sum::<usize>(),
                if table_in_data { table.len() } else { 0 },
                data_used.saturating_sub(room)
            )));
        }
        let vector_words = table_origin;
        if vector_words + code_words + table_words > program_words {
            *short = table_in_data || !self.compact;
            return Err(Error::Unsupported(format!(
                "the DSP program needs {} program words (vectors {vector_words}, code {code_words}, sigmoid table {}, weights {}), dsp.memory.program_words is {program_words}: {} too many",
                vector_words + code_words + table_words,
                table.len(),
                table_words as usize - table.len(),
                vector_words + code_words + table_words - program_words
            )));
        }
        Ok(Program {
            ops,
            entry,
            data_init: d.init,
            program_init,
            layout: Layout {
                samples: words.samples,
                outputs: words.outputs,
                layer_buffers: words.layer_buffers,
                data_words: data_used,
                code_words,
                table_words,
                table_origin: table_origin as u16,
                sigmoid_table: if table_in_data { words.table_base } else { 0 },
                code_origin: ((table_origin + table_words) as u16),
                entry: entry_address,
            },
            modules: modules.to_vec(),
        })
    }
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
        | Op::Tblr(a)
        | Op::Lar(_, a) => Some(a),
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
