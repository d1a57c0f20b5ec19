//! The emulated TMS320C25 core: the registers (32-bit ACC, 32-bit P, 16-bit
//! T, eight auxiliary registers, ARP, PM, OVM, OV), a documented subset of the
//! instruction set (see `docs/dsp.md`), and the execution loop, generic over
//! a [`Bus`] that gives data and program memory and the cycles of each
//! instruction class (in the spirit of rustboyadvance-ng's `Bus` trait), so
//! that another memory map or timing plugs in without touching the core.
//!
//! Instructions are held decoded (an enum, not 16-bit opcodes); each knows
//! its size in program words for the memory check. Annotations that are
//! not C25 instructions and take no cycle carry the emulator's bookkeeping:
//! [`Op::Mark`] (the stage that the following instructions belong to, for the
//! per-stage cycles and counters) and [`Op::CountClip`] (a table read past
//! its end). Stores carry a `checked` flag: a narrowing store of a value
//! that does not fit a word is counted as a wrap (the C25 itself stores the
//! bits without a flag); the halves of a double word are stored unchecked.

use crate::hardware::cost::CounterSet;
use crate::{Error, Result};

/// Largest number of stages the core keeps apart.
pub const MAX_STAGES: usize = 8;

/// An operand in data memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Addr {
    /// Direct: the data address the compiler means, a full 16-bit address.
    /// The core addresses `DP : low 7 bits` as the chip does, so the
    /// program must have loaded DP with the address's page (`LDPK`).
    Direct(u16),
    /// `*`: the address in the current auxiliary register.
    Ind,
    /// `*+`: the same, then the register is incremented.
    IndInc,
    /// `*-`: the same, then the register is decremented.
    IndDec,
}

/// The instructions of the subset (operands decoded).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `LAC dma, shift`: ACC = sign-extended word << shift (0..=15).
    Lac(Addr, u8),
    /// `ADD dma, shift`: ACC += word << shift.
    Add(Addr, u8),
    /// `SUB dma, shift`: ACC -= word << shift.
    Sub(Addr, u8),
    /// `ADDH dma`: ACC += word << 16.
    Addh(Addr),
    /// `SUBH dma`: ACC -= word << 16.
    Subh(Addr),
    /// `ADDS dma`: ACC += zero-extended word.
    Adds(Addr),
    /// `SUBS dma`: ACC -= zero-extended word.
    Subs(Addr),
    /// `ZALH dma`: ACC = word << 16.
    Zalh(Addr),
    /// `ZALR dma`: ACC = word << 16 | 0x8000 (load with rounding).
    Zalr(Addr),
    /// `SACH dma, shift`: word = high half of (ACC << shift), shift 0..=7.
    Sach(Addr, u8, bool),
    /// `SACL dma, shift`: word = low half of (ACC << shift), shift 0..=7.
    Sacl(Addr, u8, bool),
    /// `LACK k`: ACC = k (8 bits, unsigned).
    Lack(u8),
    /// `ADDK k`: ACC += k.
    Addk(u8),
    /// `SUBK k`: ACC -= k.
    Subk(u8),
    /// `ANDK k`: ACC &= k (16 bits, zero-extended; two words).
    Andk(u16),
    /// `ZAC`: ACC = 0.
    Zac,
    /// `ABS`: ACC = |ACC|.
    Abs,
    /// `NEG`: ACC = -ACC.
    Neg,
    /// `SFL`: ACC <<= 1.
    Sfl,
    /// `SFR`: ACC >>= 1 (arithmetic: SXM = 1).
    Sfr,
    /// `LT dma`: T = word.
    Lt(Addr),
    /// `LTA dma`: T = word, ACC += shifted P.
    Lta(Addr),
    /// `MPY dma`: P = T * word (signed).
    Mpy(Addr),
    /// `MPYK k`: P = T * k (13-bit signed immediate).
    Mpyk(i16),
    /// `MPYU dma`: P = T * word (both unsigned).
    Mpyu(Addr),
    /// `MAC pma, dma`: ACC += shifted P, T = word, P = T * pm[pma] (pma advances when repeated).
    Mac(u16, Addr),
    /// `MACD pma, dma`: as MAC, and the word is copied to the next address.
    Macd(u16, Addr),
    /// `APAC`: ACC += shifted P.
    Apac,
    /// `PAC`: ACC = shifted P.
    Pac,
    /// `SPAC`: ACC -= shifted P.
    Spac,
    /// `SPM k`: product shift mode (0: none, 1: <<1, 2: <<4, 3: >>6).
    Spm(u8),
    /// `SOVM`: overflow mode on (saturate).
    Sovm,
    /// `ROVM`: overflow mode off (wrap).
    Rovm,
    /// `LARK ar, k`: AR = k (8 bits).
    Lark(u8, u8),
    /// `LRLK ar, k`: AR = k (16 bits; two words).
    Lrlk(u8, u16),
    /// `LAR ar, dma`: AR = word (the table pointer of the inlined sigmoid).
    Lar(u8, Addr),
    /// `LARP k`: ARP = k.
    Larp(u8),
    /// `LDPK k`: DP = k (9 bits: the data page of direct operands).
    Ldpk(u16),
    /// `RPTK k`: the next instruction runs k + 1 times.
    Rptk(u8),
    /// `RPT dma`: the next instruction runs (low 8 bits of word) + 1 times.
    Rpt(Addr),
    /// `SUBC dma`: one conditional subtract-and-shift division step.
    Subc(Addr),
    /// `TBLR dma`: word = pm[low 16 bits of ACC].
    Tblr(Addr),
    /// `B target`.
    B(u16),
    /// `BANZ target, *-`: branch if AR(ARP) != 0; AR decremented.
    Banz(u16),
    /// `BGEZ target`.
    Bgez(u16),
    /// `BLZ target`.
    Blz(u16),
    /// `BZ target`.
    Bz(u16),
    /// `BNZ target`.
    Bnz(u16),
    /// `CALL target`.
    Call(u16),
    /// `RET`.
    Ret,
    /// `IDLE`: the end of the program.
    Idle,
    /// Annotation (no cycle): the following instructions belong to stage k.
    Mark(u8),
    /// Annotation (no cycle): count a clipped table read.
    CountClip,
    /// Annotation (no cycle): count a wrap the program detected (a quotient
    /// too large for its word).
    CountWrap,
    /// Annotation (no cycle): count a saturation the program detected (a
    /// network input clamped by the compare-and-branch store).
    CountSat,
}

/// Cost classes of the chip file's cycle table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// One-word instructions.
    Basic,
    /// Two-word instructions with a long immediate.
    LongImmediate,
    /// Branches.
    Branch,
    /// CALL and RET.
    Call,
    /// TBLR.
    TableRead,
    /// The first MAC of a repeat (or a lone one).
    MacFirst,
    /// Each further MAC of a repeat.
    MacRepeat,
    /// Annotations: no cycle.
    Free,
}

impl Op {
    /// Size in program words.
    pub fn words(&self) -> u32 {
        match self {
            Op::Andk(_)
            | Op::Lrlk(..)
            | Op::Mac(..)
            | Op::Macd(..)
            | Op::B(_)
            | Op::Banz(_)
            | Op::Bgez(_)
            | Op::Blz(_)
            | Op::Bz(_)
            | Op::Bnz(_)
            | Op::Call(_) => 2,
            Op::Mark(_) | Op::CountClip | Op::CountWrap | Op::CountSat => 0,
            _ => 1,
        }
    }

    /// The cost class of one execution.
    pub fn class(&self) -> Class {
        match self {
            Op::Andk(_) | Op::Lrlk(..) => Class::LongImmediate,
            Op::B(_) | Op::Banz(_) | Op::Bgez(_) | Op::Blz(_) | Op::Bz(_) | Op::Bnz(_) => {
                Class::Branch
            }
            Op::Call(_) | Op::Ret => Class::Call,
            Op::Tblr(_) => Class::TableRead,
            Op::Mac(..) | Op::Macd(..) => Class::MacFirst,
            Op::Mark(_) | Op::CountClip | Op::CountWrap | Op::CountSat => Class::Free,
            _ => Class::Basic,
        }
    }
}

/// Memory and timing the core runs against.
pub trait Bus {
    /// A data word.
    fn read(&self, addr: u16) -> i16;
    /// Writes a data word.
    fn write(&mut self, addr: u16, value: i16);
    /// A program-memory word (coefficients, tables).
    fn program(&self, addr: u16) -> i16;
    /// Cycles of one execution of an instruction of `class`.
    fn cycles(&self, class: Class) -> u32;
}

/// Cycle costs per class, from the chip file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CycleTable {
    /// Indexed by `Class as usize`.
    pub by_class: [u32; 8],
}

impl CycleTable {
    /// From the chip file's table.
    pub fn from_spec(c: &super::Cycles) -> Self {
        CycleTable {
            by_class: [
                c.basic,
                c.long_immediate,
                c.branch,
                c.call,
                c.table_read,
                c.mac_first,
                c.mac_repeat,
                0,
            ],
        }
    }
}

/// Zero-wait-state on-chip memory: the whole 64K data and program spaces
/// (the compiler checks that its layout fits the chip file's sizes; a
/// 16-bit address always indexes in bounds).
#[derive(Clone)]
pub struct OnChip {
    /// Data memory.
    pub data: Box<[i16; 65536]>,
    /// Program memory (the data part: coefficients and tables).
    pub program: Box<[i16; 65536]>,
    /// Cycle table.
    pub costs: CycleTable,
}

impl OnChip {
    /// Empty memory with `costs`.
    pub fn new(costs: CycleTable) -> Self {
        OnChip {
            data: Box::new([0; 65536]),
            program: Box::new([0; 65536]),
            costs,
        }
    }
}

impl Bus for OnChip {
    #[inline(always)]
    fn read(&self, addr: u16) -> i16 {
        self.data[addr as usize]
    }
    #[inline(always)]
    fn write(&mut self, addr: u16, value: i16) {
        self.data[addr as usize] = value;
    }
    #[inline(always)]
    fn program(&self, addr: u16) -> i16 {
        self.program[addr as usize]
    }
    #[inline(always)]
    fn cycles(&self, class: Class) -> u32 {
        self.costs.by_class[class as usize]
    }
}

/// Registers, mode bits and the emulator's per-stage tallies.
#[derive(Clone, Debug, Default)]
pub struct Core {
    /// Accumulator.
    pub acc: i32,
    /// Product register.
    pub p: i32,
    /// Multiplicand register.
    pub t: i16,
    /// Auxiliary registers.
    pub ar: [u16; 8],
    /// Auxiliary register pointer.
    pub arp: u8,
    /// Data page pointer (9 bits): direct operands address `DP << 7 | dma`.
    pub dp: u16,
    /// Product shift mode (0..=3).
    pub pm: u8,
    /// Overflow mode: saturate when set.
    pub ovm: bool,
    /// Sticky overflow flag.
    pub ov: bool,
    /// Program counter (index of the next instruction).
    pub pc: u16,
    /// Return stack (8 levels).
    pub stack: Vec<u16>,
    /// Current stage.
    pub stage: usize,
    /// Cycles per stage.
    pub cycles: [u64; MAX_STAGES],
    /// Counters per stage.
    pub counters: [CounterSet; MAX_STAGES],
    /// Instructions executed (repetitions included, annotations not).
    pub instructions: u64,
}

impl Core {
    /// A core after reset (OVM off, PM 0, ARP 0).
    pub fn new() -> Self {
        Core::default()
    }

    /// Zeroes the cycle, instruction and counter tallies.
    pub fn clear_tallies(&mut self) {
        self.cycles = [0; MAX_STAGES];
        self.counters = [CounterSet::default(); MAX_STAGES];
        self.instructions = 0;
    }

    #[inline(always)]
    fn overflowed(&mut self, exact: i64) -> i32 {
        if exact >= i32::MIN as i64 && exact <= i32::MAX as i64 {
            return exact as i32;
        }
        self.ov = true;
        let c = &mut self.counters[self.stage];
        if self.ovm {
            c.saturations += 1;
            if exact > 0 { i32::MAX } else { i32::MIN }
        } else {
            c.wraps += 1;
            exact as i32
        }
    }

    #[inline(always)]
    fn alu_add(&mut self, v: i64) {
        let exact = self.acc as i64 + v;
        self.acc = self.overflowed(exact);
    }

    #[inline(always)]
    fn shifted_p(&mut self) -> i32 {
        match self.pm {
            0 => self.p,
            3 => self.p >> 6,
            m => {
                let s = if m == 1 { 1 } else { 4 };
                let v = ((self.p as u32) << s) as i32;
                if v >> s != self.p {
                    self.counters[self.stage].wraps += 1;
                }
                v
            }
        }
    }

    #[inline(always)]
    fn address(&mut self, a: Addr) -> u16 {
        match a {
            Addr::Direct(x) => (self.dp << 7) | (x & 0x7F),
            Addr::Ind => self.ar[self.arp as usize & 7],
            Addr::IndInc => {
                let r = &mut self.ar[self.arp as usize & 7];
                let x = *r;
                *r = x.wrapping_add(1);
                x
            }
            Addr::IndDec => {
                let r = &mut self.ar[self.arp as usize & 7];
                let x = *r;
                *r = x.wrapping_sub(1);
                x
            }
        }
    }

    #[inline(always)]
    fn store_check(&mut self, exact: i64, checked: bool) {
        if checked && (exact < i16::MIN as i64 || exact > i16::MAX as i64) {
            self.counters[self.stage].wraps += 1;
        }
    }

    /// Runs `program` from instruction `start` until `IDLE`; at most
    /// `max_instructions` are executed (a guard against a runaway program).
    pub fn run<B: Bus>(
        &mut self,
        program: &[Op],
        bus: &mut B,
        start: u16,
        max_instructions: u64,
    ) -> Result<()> {
        // The program counter and the tallies of the current stage live in
        // locals (registers) and are written back at stage marks and at the end.
        let mut pc = start;
        let mut cycles = 0u64;
        let mut executed = 0u64;
        let result = 'run: loop {
            let Some(&op) = program.get(pc as usize) else {
                break Err(Error::Unsupported(format!(
                    "DSP program ran off its end at instruction {pc}"
                )));
            };
            pc = pc.wrapping_add(1);
            match op {
                Op::Rptk(_) | Op::Rpt(_) => {
                    let repeat = match op {
                        Op::Rptk(k) => k as u32 + 1,
                        Op::Rpt(a) => {
                            let a = self.address(a);
                            (bus.read(a) as u16 & 0xFF) as u32 + 1
                        }
                        _ => 1,
                    };
                    cycles += bus.cycles(Class::Basic) as u64;
                    executed += 1;
                    let Some(&next) = program.get(pc as usize) else {
                        break Err(Error::Unsupported("RPT at the end of the program".into()));
                    };
                    pc = pc.wrapping_add(1);
                    match next {
                        Op::Mac(..) | Op::Macd(..) => {
                            cycles += self.mac(next, repeat, bus);
                        }
                        Op::Tblr(a) => {
                            // The program address advances per repetition
                            // (held in the prefetch counter); ACC is read once.
                            cycles += bus.cycles(Class::TableRead) as u64
                                + bus.cycles(Class::MacRepeat) as u64 * (repeat as u64 - 1);
                            let base = self.acc as u16;
                            for r in 0..repeat {
                                let d = self.address(a);
                                let v = bus.program(base.wrapping_add(r as u16));
                                bus.write(d, v);
                            }
                        }
                        Op::Sfr | Op::Sfl => {
                            // A repeated shift in one go (the same as `repeat` single shifts).
                            cycles += bus.cycles(Class::Basic) as u64 * repeat as u64;
                            let n = repeat.min(32);
                            self.acc = if next == Op::Sfr {
                                ((self.acc as i64) >> n) as i32
                            } else {
                                ((self.acc as u32 as u64) << n) as u32 as i32
                            };
                        }
                        _ => {
                            cycles += bus.cycles(next.class()) as u64 * repeat as u64;
                            for _ in 0..repeat {
                                if let Err(e) = self.step(next, bus, &mut pc) {
                                    break 'run Err(e);
                                }
                            }
                        }
                    }
                    executed += repeat as u64;
                }
                Op::Idle => {
                    executed += 1;
                    cycles += bus.cycles(Class::Basic) as u64;
                    break Ok(());
                }
                Op::Mac(..) | Op::Macd(..) => {
                    cycles += self.mac(op, 1, bus);
                    executed += 1;
                }
                Op::Mark(k) => {
                    self.cycles[self.stage] += cycles;
                    cycles = 0;
                    self.stage = (k as usize).min(MAX_STAGES - 1);
                }
                Op::CountClip => self.counters[self.stage].clipped += 1,
                Op::CountWrap => self.counters[self.stage].wraps += 1,
                Op::CountSat => self.counters[self.stage].saturations += 1,
                _ => {
                    cycles += bus.cycles(op.class()) as u64;
                    executed += 1;
                    if let Err(e) = self.step(op, bus, &mut pc) {
                        break Err(e);
                    }
                    if executed > max_instructions {
                        break Err(Error::Unsupported(format!(
                            "DSP program did not reach IDLE within {max_instructions} instructions"
                        )));
                    }
                }
            }
        };
        self.pc = pc;
        self.cycles[self.stage] += cycles;
        self.instructions += executed;
        result
    }

    /// `repeat` executions of a MAC or MACD; returns their cycles.
    #[inline(always)]
    fn mac<B: Bus>(&mut self, op: Op, repeat: u32, bus: &mut B) -> u64 {
        let (Op::Mac(pma, a) | Op::Macd(pma, a)) = op else {
            return 0;
        };
        let data_move = matches!(op, Op::Macd(..));
        for r in 0..repeat {
            let sp = self.shifted_p() as i64;
            self.alu_add(sp);
            let addr = self.address(a);
            let w = bus.read(addr);
            self.t = w;
            self.p = w as i32 * bus.program(pma.wrapping_add(r as u16)) as i32;
            if data_move {
                bus.write(addr.wrapping_add(1), w);
            }
        }
        bus.cycles(Class::MacFirst) as u64
            + bus.cycles(Class::MacRepeat) as u64 * (repeat as u64 - 1)
    }

    /// Executes one (non-repeat, non-MAC) instruction.
    #[inline(always)]
    fn step<B: Bus>(&mut self, op: Op, bus: &mut B, pc: &mut u16) -> Result<()> {
        match op {
            Op::Lac(a, s) => {
                let a = self.address(a);
                self.acc = (bus.read(a) as i32) << s;
            }
            Op::Add(a, s) => {
                let a = self.address(a);
                self.alu_add((bus.read(a) as i64) << s);
            }
            Op::Sub(a, s) => {
                let a = self.address(a);
                self.alu_add(-((bus.read(a) as i64) << s));
            }
            Op::Addh(a) => {
                let a = self.address(a);
                self.alu_add((bus.read(a) as i64) << 16);
            }
            Op::Subh(a) => {
                let a = self.address(a);
                self.alu_add(-((bus.read(a) as i64) << 16));
            }
            Op::Adds(a) => {
                let a = self.address(a);
                self.alu_add(bus.read(a) as u16 as i64);
            }
            Op::Subs(a) => {
                let a = self.address(a);
                self.alu_add(-(bus.read(a) as u16 as i64));
            }
            Op::Zalh(a) => {
                let a = self.address(a);
                self.acc = (bus.read(a) as i32) << 16;
            }
            Op::Zalr(a) => {
                let a = self.address(a);
                self.acc = ((bus.read(a) as i32) << 16) | 0x8000;
            }
            Op::Sach(a, s, checked) => {
                let a = self.address(a);
                let exact = ((self.acc as i64) << s) >> 16;
                self.store_check(exact, checked);
                bus.write(a, (((self.acc as u32) << s) >> 16) as u16 as i16);
            }
            Op::Sacl(a, s, checked) => {
                let a = self.address(a);
                let exact = (self.acc as i64) << s;
                self.store_check(exact, checked);
                bus.write(a, ((self.acc as u32) << s) as u16 as i16);
            }
            Op::Lack(k) => self.acc = k as i32,
            Op::Addk(k) => self.alu_add(k as i64),
            Op::Subk(k) => self.alu_add(-(k as i64)),
            Op::Andk(k) => self.acc &= k as i32,
            Op::Zac => self.acc = 0,
            Op::Abs => {
                if self.acc < 0 {
                    self.acc = self.overflowed(-(self.acc as i64));
                }
            }
            Op::Neg => self.acc = self.overflowed(-(self.acc as i64)),
            Op::Sfl => self.acc = ((self.acc as u32) << 1) as i32,
            Op::Sfr => self.acc >>= 1,
            Op::Lt(a) => {
                let a = self.address(a);
                self.t = bus.read(a);
            }
            Op::Lta(a) => {
                let a = self.address(a);
                self.t = bus.read(a);
                let sp = self.shifted_p() as i64;
                self.alu_add(sp);
            }
            Op::Mpy(a) => {
                let a = self.address(a);
                self.p = self.t as i32 * bus.read(a) as i32;
            }
            Op::Mpyk(k) => self.p = self.t as i32 * k as i32,
            Op::Mpyu(a) => {
                let a = self.address(a);
                self.p = (self.t as u16 as u32).wrapping_mul(bus.read(a) as u16 as u32) as i32;
            }
            Op::Apac => {
                let sp = self.shifted_p() as i64;
                self.alu_add(sp);
            }
            Op::Pac => self.acc = self.shifted_p(),
            Op::Spac => {
                let sp = self.shifted_p() as i64;
                self.alu_add(-sp);
            }
            Op::Spm(k) => self.pm = k & 3,
            Op::Sovm => self.ovm = true,
            Op::Rovm => self.ovm = false,
            Op::Lark(r, k) => self.ar[r as usize & 7] = k as u16,
            Op::Lrlk(r, k) => self.ar[r as usize & 7] = k,
            Op::Lar(r, a) => {
                let a = self.address(a);
                self.ar[r as usize & 7] = bus.read(a) as u16;
            }
            Op::Larp(k) => self.arp = k & 7,
            Op::Ldpk(k) => self.dp = k & 0x1FF,
            Op::Subc(a) => {
                let a = self.address(a);
                let d = ((bus.read(a) as u16 as u32) << 15) as i32;
                let diff = self.acc.wrapping_sub(d);
                self.acc = if diff >= 0 {
                    diff.wrapping_shl(1).wrapping_add(1)
                } else {
                    self.acc.wrapping_shl(1)
                };
            }
            Op::Tblr(a) => {
                let a = self.address(a);
                let v = bus.program(self.acc as u16);
                bus.write(a, v);
            }
            Op::B(t) => *pc = t,
            Op::Banz(t) => {
                let r = self.arp as usize & 7;
                let v = self.ar[r];
                self.ar[r] = v.wrapping_sub(1);
                if v != 0 {
                    *pc = t;
                }
            }
            Op::Bgez(t) => {
                if self.acc >= 0 {
                    *pc = t
                }
            }
            Op::Blz(t) => {
                if self.acc < 0 {
                    *pc = t
                }
            }
            Op::Bz(t) => {
                if self.acc == 0 {
                    *pc = t
                }
            }
            Op::Bnz(t) => {
                if self.acc != 0 {
                    *pc = t
                }
            }
            Op::Call(t) => {
                if self.stack.len() >= 8 {
                    return Err(Error::Unsupported(
                        "DSP hardware stack overflow (8 levels)".into(),
                    ));
                }
                self.stack.push(*pc);
                *pc = t;
            }
            Op::Ret => {
                *pc = self
                    .stack
                    .pop()
                    .ok_or_else(|| Error::Unsupported("DSP RET with an empty stack".into()))?;
            }
            Op::Mark(k) => self.stage = (k as usize).min(MAX_STAGES - 1),
            Op::CountClip => self.counters[self.stage].clipped += 1,
            Op::CountWrap => self.counters[self.stage].wraps += 1,
            Op::CountSat => self.counters[self.stage].saturations += 1,
            Op::Rptk(_) | Op::Rpt(_) | Op::Mac(..) | Op::Macd(..) | Op::Idle => {}
        }
        Ok(())
    }
}

impl std::fmt::Display for Addr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Addr::Direct(a) => write!(f, "0x{a:04X}"),
            Addr::Ind => write!(f, "*"),
            Addr::IndInc => write!(f, "*+"),
            Addr::IndDec => write!(f, "*-"),
        }
    }
}

impl std::fmt::Display for Op {
    /// TI assembler syntax; branch targets as `L<index>`; annotations as comments.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shift = |s: &u8| {
            if *s == 0 {
                String::new()
            } else {
                format!(",{s}")
            }
        };
        match self {
            Op::Lac(a, s) => write!(f, "LAC   {a}{}", shift(s)),
            Op::Add(a, s) => write!(f, "ADD   {a}{}", shift(s)),
            Op::Sub(a, s) => write!(f, "SUB   {a}{}", shift(s)),
            Op::Addh(a) => write!(f, "ADDH  {a}"),
            Op::Subh(a) => write!(f, "SUBH  {a}"),
            Op::Adds(a) => write!(f, "ADDS  {a}"),
            Op::Subs(a) => write!(f, "SUBS  {a}"),
            Op::Zalh(a) => write!(f, "ZALH  {a}"),
            Op::Zalr(a) => write!(f, "ZALR  {a}"),
            Op::Sach(a, s, _) => write!(f, "SACH  {a}{}", shift(s)),
            Op::Sacl(a, s, _) => write!(f, "SACL  {a}{}", shift(s)),
            Op::Lack(k) => write!(f, "LACK  {k}"),
            Op::Addk(k) => write!(f, "ADDK  {k}"),
            Op::Subk(k) => write!(f, "SUBK  {k}"),
            Op::Andk(k) => write!(f, "ANDK  0x{k:04X}"),
            Op::Zac => write!(f, "ZAC"),
            Op::Abs => write!(f, "ABS"),
            Op::Neg => write!(f, "NEG"),
            Op::Sfl => write!(f, "SFL"),
            Op::Sfr => write!(f, "SFR"),
            Op::Lt(a) => write!(f, "LT    {a}"),
            Op::Lta(a) => write!(f, "LTA   {a}"),
            Op::Mpy(a) => write!(f, "MPY   {a}"),
            Op::Mpyk(k) => write!(f, "MPYK  {k}"),
            Op::Mpyu(a) => write!(f, "MPYU  {a}"),
            Op::Mac(p, a) => write!(f, "MAC   0x{p:04X},{a}"),
            Op::Macd(p, a) => write!(f, "MACD  0x{p:04X},{a}"),
            Op::Apac => write!(f, "APAC"),
            Op::Pac => write!(f, "PAC"),
            Op::Spac => write!(f, "SPAC"),
            Op::Spm(k) => write!(f, "SPM   {k}"),
            Op::Sovm => write!(f, "SOVM"),
            Op::Rovm => write!(f, "ROVM"),
            Op::Lark(r, k) => write!(f, "LARK  AR{r},{k}"),
            Op::Lrlk(r, k) => write!(f, "LRLK  AR{r},0x{k:04X}"),
            Op::Lar(r, a) => write!(f, "LAR   AR{r},{a}"),
            Op::Larp(k) => write!(f, "LARP  {k}"),
            Op::Ldpk(k) => write!(f, "LDPK  {k}"),
            Op::Rptk(k) => write!(f, "RPTK  {k}"),
            Op::Rpt(a) => write!(f, "RPT   {a}"),
            Op::Subc(a) => write!(f, "SUBC  {a}"),
            Op::Tblr(a) => write!(f, "TBLR  {a}"),
            Op::B(t) => write!(f, "B     L{t}"),
            Op::Banz(t) => write!(f, "BANZ  L{t},*-"),
            Op::Bgez(t) => write!(f, "BGEZ  L{t}"),
            Op::Blz(t) => write!(f, "BLZ   L{t}"),
            Op::Bz(t) => write!(f, "BZ    L{t}"),
            Op::Bnz(t) => write!(f, "BNZ   L{t}"),
            Op::Call(t) => write!(f, "CALL  L{t}"),
            Op::Ret => write!(f, "RET"),
            Op::Idle => write!(f, "IDLE"),
            Op::Mark(k) => write!(f, "; --- stage {k}"),
            Op::CountClip => write!(f, "; (emulator: count a clipped table read)"),
            Op::CountWrap => write!(f, "; (emulator: count a quotient overflow)"),
            Op::CountSat => write!(f, "; (emulator: count a clamped input)"),
        }
    }
}
