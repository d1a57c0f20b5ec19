//! The loader of `program.img` (docs/dsp.md, "The loadable image"): the text
//! image parsed into the 64K program and data words ([`Image::parse`]), the
//! code decoded from the machine words by [`super::asm::decode`] into the
//! core's instructions ([`Image::load`], following the control flow from the
//! reset vector and from the step's entry), and the protocol the manifest's
//! `io` block describes ([`Loaded::reset`], [`Loaded::step`]): after reset
//! the program initialises itself and executes `IDLE`; per step the host
//! writes the inputs, sets PC to the entry, runs until `IDLE` and reads the
//! outputs. Nothing here uses the compiler's in-memory program: what runs is
//! what the words say.

use std::collections::BTreeMap;

use super::asm::{self, ArOp, BranchOp, ImmOp, Ind, Instr, LongOp, Mem, MemOp, PlainOp, PmOp};
use super::asm::{ShiftOp, StoreOp};
use super::core::{Addr, Core, CycleTable, Decoded, OnChip, Op};
use crate::{Error, Result};

/// The whole memory an image describes: every word of the program and data
/// spaces (words the image does not list are 0).
#[derive(Clone)]
pub struct Image {
    /// Program memory.
    pub program: Box<[u16; 65536]>,
    /// Data memory.
    pub data: Box<[u16; 65536]>,
    /// The addresses the image lists: program (`false`) or data (`true`).
    pub listed: Vec<(bool, u16)>,
}

impl std::fmt::Debug for Image {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Image({} words listed)", self.listed.len())
    }
}

fn hex4(s: &str) -> Option<u16> {
    (s.len() == 4 && s.bytes().all(|b| b.is_ascii_hexdigit()))
        .then(|| u16::from_str_radix(s, 16).ok())
        .flatten()
}

impl Image {
    /// Parses the text of an image; `source` names it in errors (a line
    /// that is not `p ADDR WORD` / `d ADDR WORD` with four hex digits each,
    /// or an address listed twice, is refused naming the line).
    pub fn parse(text: &str, source: &str) -> Result<Image> {
        let mut image = Image {
            program: Box::new([0; 65536]),
            data: Box::new([0; 65536]),
            listed: Vec::new(),
        };
        let mut seen = std::collections::HashSet::new();
        for (n, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let at = format!("line {}", n + 1);
            let f: Vec<&str> = line.split_whitespace().collect();
            let (space, a, w) = match f.as_slice() {
                [s @ ("p" | "d"), a, w] => (*s == "d", *a, *w),
                _ => {
                    return Err(Error::invalid(
                        source,
                        at,
                        format!("{line:?}: expected `p ADDR WORD` or `d ADDR WORD`"),
                    ));
                }
            };
            let (Some(a), Some(w)) = (hex4(a), hex4(w)) else {
                return Err(Error::invalid(
                    source,
                    at,
                    format!("{line:?}: address and word are four hex digits each"),
                ));
            };
            if !seen.insert((space, a)) {
                return Err(Error::invalid(
                    source,
                    at,
                    format!("{} {a:04X} is listed twice", if space { "d" } else { "p" }),
                ));
            }
            if space {
                image.data[a as usize] = w;
            } else {
                image.program[a as usize] = w;
            }
            image.listed.push((space, a));
        }
        Ok(image)
    }

    /// The first address (program space first, then data, each in address
    /// order) where `self` and `other` differ: `(data?, address, self's
    /// word, other's word)`.
    pub fn first_difference(&self, other: &Image) -> Option<(bool, u16, u16, u16)> {
        for (space, a, b) in [
            (false, &self.program, &other.program),
            (true, &self.data, &other.data),
        ] {
            if let Some(k) = (0..65536).find(|&k| a[k] != b[k]) {
                return Some((space, k as u16, a[k], b[k]));
            }
        }
        None
    }

    /// Decodes the code reachable from the reset vector (program address 0)
    /// and from `entry`, and loads the words into a memory with `costs`.
    pub fn load(&self, entry: u16, costs: CycleTable) -> Result<Loaded> {
        self.load_marked(entry, costs, &[])
    }

    /// [`Image::load`] with the stage marks `marks` (`(address, stage)`, the
    /// manifest's `io.stages.marks`): a mark goes before the instruction at
    /// its address, so the core splits a step's cycles and counters by
    /// stage as `cycles.csv` does. A mark at an address where no reached
    /// instruction starts is refused naming it.
    pub fn load_marked(
        &self,
        entry: u16,
        costs: CycleTable,
        marks: &[(u16, u8)],
    ) -> Result<Loaded> {
        // Follow the control flow: every reached address is decoded once.
        let mut decoded: BTreeMap<u16, (Instr, u16)> = BTreeMap::new();
        let mut work = vec![0u16, entry];
        while let Some(a) = work.pop() {
            if decoded.contains_key(&a) {
                continue;
            }
            let words = [
                self.program[a as usize],
                self.program[a.wrapping_add(1) as usize],
            ];
            let (instr, n) = asm::decode(&words).map_err(|e| {
                Error::invalid("program image", format!("p {a:04X}"), e.to_string())
            })?;
            decoded.insert(a, (instr, n as u16));
            let next = a.wrapping_add(n as u16);
            match instr {
                Instr::Branch(BranchOp::B, t, ..) => work.push(t),
                Instr::Branch(_, t, ..) => {
                    work.push(t);
                    work.push(next);
                }
                Instr::Plain(PlainOp::Ret | PlainOp::Idle) => {}
                _ => work.push(next),
            }
        }
        // Lay the instructions out in address order; an instruction must not
        // start inside another one.
        let mut at_address: BTreeMap<u16, Vec<u8>> = BTreeMap::new();
        for &(a, stage) in marks {
            if !decoded.contains_key(&a) {
                return Err(Error::invalid(
                    "stage marks",
                    format!("p {a:04X}"),
                    "no instruction the control flow reaches starts at this address",
                ));
            }
            at_address.entry(a).or_default().push(stage);
        }
        let mut index = BTreeMap::new();
        let mut last_end = 0u32;
        let mut slot = 0u16;
        for (k, (&a, &(_, n))) in decoded.iter().enumerate() {
            if (a as u32) < last_end && k > 0 {
                return Err(Error::invalid(
                    "program image",
                    format!("p {a:04X}"),
                    "control reaches an address inside the previous instruction",
                ));
            }
            last_end = a as u32 + n as u32;
            // A branch to a marked address goes through its marks.
            index.insert(a, slot);
            slot += 1 + at_address.get(&a).map_or(0, Vec::len) as u16;
        }
        let target = |t: u16, at: u16| {
            index.get(&t).copied().ok_or_else(|| {
                Error::invalid(
                    "program image",
                    format!("p {at:04X}"),
                    "branch target not decoded",
                )
            })
        };
        let mut ops = Vec::with_capacity(decoded.len());
        let mut addresses = Vec::with_capacity(decoded.len());
        for (&a, &(instr, n)) in &decoded {
            // Fall-through must reach the next instruction of the list.
            let op = to_core(&instr, a, &target)?;
            for &stage in at_address.get(&a).into_iter().flatten() {
                ops.push(Op::Mark(stage));
                addresses.push(a);
            }
            if falls_through(&op) {
                let next = a.wrapping_add(n);
                if decoded.range(a.wrapping_add(1)..).next().map(|(&b, _)| b) != Some(next) {
                    return Err(Error::invalid(
                        "program image",
                        format!("p {a:04X}"),
                        "the next instruction is not where this one ends",
                    ));
                }
            }
            ops.push(op);
            addresses.push(a);
        }
        let mut bus = OnChip::new(costs);
        for k in 0..65536 {
            bus.program[k] = self.program[k] as i16;
            bus.data[k] = self.data[k] as i16;
        }
        let decoded = Decoded::new(&ops, &bus);
        Ok(Loaded {
            reset: index[&0],
            entry: index[&entry],
            ops,
            addresses,
            bus,
            core: Core::new(),
            decoded,
        })
    }
}

fn falls_through(op: &Op) -> bool {
    !matches!(op, Op::B(_) | Op::Ret | Op::Idle)
}

/// The core's form of a decoded instruction at program address `at`; an
/// instruction the core does not model (or an operand form it does not:
/// `*0+`, a next-ARP field) is refused naming the address.
fn to_core(instr: &Instr, at: u16, target: &dyn Fn(u16, u16) -> Result<u16>) -> Result<Op> {
    let refuse = || {
        Err(Error::invalid(
            "program image",
            format!("p {at:04X}"),
            format!("{instr}: not in the instruction subset the core models"),
        ))
    };
    let addr = |m: Mem| -> Option<Addr> {
        Some(match m {
            Mem::Direct(d) => Addr::Direct(d as u16),
            Mem::Indirect {
                modify,
                next_arp: None,
            } => match modify {
                Ind::Plain => Addr::Ind,
                Ind::Inc => Addr::IndInc,
                Ind::Dec => Addr::IndDec,
                _ => return None,
            },
            Mem::Indirect { .. } => return None,
        })
    };
    macro_rules! a {
        ($m:expr) => {
            match addr($m) {
                Some(a) => a,
                None => return refuse(),
            }
        };
    }
    Ok(match *instr {
        Instr::Mem(o, m) => {
            let x = a!(m);
            match o {
                MemOp::Addh => Op::Addh(x),
                MemOp::Subh => Op::Subh(x),
                MemOp::Adds => Op::Adds(x),
                MemOp::Subs => Op::Subs(x),
                MemOp::Zalh => Op::Zalh(x),
                MemOp::Zalr => Op::Zalr(x),
                MemOp::Lt => Op::Lt(x),
                MemOp::Lta => Op::Lta(x),
                MemOp::Mpy => Op::Mpy(x),
                MemOp::Mpyu => Op::Mpyu(x),
                MemOp::Rpt => Op::Rpt(x),
                MemOp::Subc => Op::Subc(x),
                MemOp::Tblr => Op::Tblr(x),
                MemOp::Tblw => Op::Tblw(x),
                _ => return refuse(),
            }
        }
        Instr::Shift(o, m, s) => {
            let x = a!(m);
            match o {
                ShiftOp::Lac => Op::Lac(x, s),
                ShiftOp::Add => Op::Add(x, s),
                ShiftOp::Sub => Op::Sub(x, s),
            }
        }
        Instr::Store(o, m, s) => {
            let x = a!(m);
            match o {
                StoreOp::Sach => Op::Sach(x, s, false),
                StoreOp::Sacl => Op::Sacl(x, s, false),
            }
        }
        Instr::Imm(o, k) => match o {
            ImmOp::Lack => Op::Lack(k),
            ImmOp::Addk => Op::Addk(k),
            ImmOp::Subk => Op::Subk(k),
            ImmOp::Rptk => Op::Rptk(k),
            _ => return refuse(),
        },
        Instr::Long(LongOp::Andk, k, 0) => Op::Andk(k),
        Instr::Pm(PmOp::Mac, p, m) => Op::Mac(p, a!(m)),
        Instr::Pm(PmOp::Macd, p, m) => Op::Macd(p, a!(m)),
        Instr::Pm(PmOp::Blkp, p, m) => Op::Blkp(p, a!(m)),
        Instr::Mpyk(k) => Op::Mpyk(k),
        Instr::Spm(k) => Op::Spm(k),
        Instr::Lark(r, k) => Op::Lark(r, k),
        Instr::Lrlk(r, k) => Op::Lrlk(r, k),
        Instr::Ar(ArOp::Lar, r, m) => Op::Lar(r, a!(m)),
        Instr::Larp(k) => Op::Larp(k),
        Instr::Ldpk(k) => Op::Ldpk(k),
        Instr::Plain(o) => match o {
            PlainOp::Zac => Op::Zac,
            PlainOp::Abs => Op::Abs,
            PlainOp::Neg => Op::Neg,
            PlainOp::Sfl => Op::Sfl,
            PlainOp::Sfr => Op::Sfr,
            PlainOp::Apac => Op::Apac,
            PlainOp::Pac => Op::Pac,
            PlainOp::Spac => Op::Spac,
            PlainOp::Sovm => Op::Sovm,
            PlainOp::Rovm => Op::Rovm,
            PlainOp::Ret => Op::Ret,
            PlainOp::Idle => Op::Idle,
            _ => return refuse(),
        },
        Instr::Branch(o, t, modify, None) => {
            let k = target(t, at)?;
            match (o, modify) {
                (BranchOp::B, Ind::Plain) => Op::B(k),
                (BranchOp::Banz, Ind::Dec) => Op::Banz(k),
                (BranchOp::Bgez, Ind::Plain) => Op::Bgez(k),
                (BranchOp::Blz, Ind::Plain) => Op::Blz(k),
                (BranchOp::Bz, Ind::Plain) => Op::Bz(k),
                (BranchOp::Bnz, Ind::Plain) => Op::Bnz(k),
                (BranchOp::Call, Ind::Plain) => Op::Call(k),
                _ => return refuse(),
            }
        }
        _ => return refuse(),
    })
}

/// An image loaded on the instruction-level core.
#[derive(Clone)]
pub struct Loaded {
    /// The decoded instructions in address order.
    pub ops: Vec<Op>,
    /// The program address of each instruction.
    pub addresses: Vec<u16>,
    /// Index of the instruction at program address 0 (the reset vector).
    pub reset: u16,
    /// Index of the step's entry.
    pub entry: u16,
    /// The memory.
    pub bus: OnChip,
    /// The core.
    pub core: Core,
    /// `ops` decoded for the run loop with the bus's costs, at load and
    /// again at every [`Loaded::reset`] (each step runs it).
    decoded: Decoded,
}

impl std::fmt::Debug for Loaded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Loaded({} instructions)", self.ops.len())
    }
}

/// Most instructions one run may execute (a runaway program is an error).
const MAX_RUN: u64 = 50_000_000;

impl Loaded {
    /// Reset: the core's reset state, then run from program address 0
    /// until `IDLE` (the program's initialisation).
    pub fn reset(&mut self) -> Result<()> {
        self.core = Core::new();
        self.decoded = Decoded::new(&self.ops, &self.bus);
        self.core
            .run_decoded(&self.decoded, &mut self.bus, self.reset, MAX_RUN)
            .map_err(|e| self.at(e))
    }

    /// One step: writes each `(address, words)` of `inputs` into data
    /// memory, runs from the entry until `IDLE`, and returns the cycles the
    /// step took; the host then reads the outputs with [`Loaded::read`].
    pub fn step(&mut self, inputs: &[(u16, Vec<u16>)]) -> Result<u64> {
        for (a, words) in inputs {
            for (k, &w) in words.iter().enumerate() {
                self.bus.data[a.wrapping_add(k as u16) as usize] = w as i16;
            }
        }
        self.core.clear_tallies();
        self.core
            .run_decoded(&self.decoded, &mut self.bus, self.entry, MAX_RUN)
            .map_err(|e| self.at(e))?;
        Ok(self.core.cycles.iter().sum())
    }

    /// `words` data words from `address`.
    pub fn read(&self, address: u16, words: usize) -> Vec<u16> {
        (0..words)
            .map(|k| self.bus.data[address.wrapping_add(k as u16) as usize] as u16)
            .collect()
    }

    fn at(&self, e: Error) -> Error {
        let pc = self.core.pc as usize;
        match self.addresses.get(pc) {
            Some(a) => Error::Unsupported(format!("program image at p {a:04X}: {e}")),
            None => e,
        }
    }
}
