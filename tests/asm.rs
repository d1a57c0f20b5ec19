//! Integration tests of the C25 assembler and disassembler
//! (`hardware::dsp::asm`): a known-answer table of encodings with their
//! sources (and a deliberately wrong row the comparator must reject), an
//! exhaustive decode of every first word, property round trips of every
//! encodable instruction, the compiler's whole listing for the shipped C25
//! chip file parsed back and encoded, and errors on reserved words and on
//! direct addresses with no data page.

use std::path::Path;

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::asm::{
    self, ArOp, BranchOp, Context, ImmOp, Ind, Instr, LongOp, Mem, MemOp, PlainOp, PmOp, PortOp,
    ShiftOp, Source, StoreOp, Target,
};
use anticipator::hardware::dsp::core::{Addr, Op};
use anticipator::hardware::dsp::model::Emulator;
use anticipator::hardware::dsp::{DspSpec, FixedPlan};
use anticipator::net::default_model;
use anticipator::predict::{Rho, RhoTable};

// ---- Known-answer table ----

/// Where an encoding comes from: the opcode pattern in
/// `docs/c25-encoding.md` section 2, taken from the C25 opcode map as three
/// independent transcriptions give it (MAME `32025dsm.cpp`, libasm
/// `table_tms320.cpp`, the Ghidra TMS320C2x module written from TI SPRU014C);
/// TI's SPRU014 itself could not be read (see that document, "Sources").
const MAP: &str = "docs/c25-encoding.md s.2 (MAME 32025dsm.cpp, libasm table_tms320.cpp, Ghidra TMS320C2x after SPRU014C)";
/// The addressing byte (bit 7 direct/indirect, 6-4 modify, 3 ARP change, 2-0 next ARP).
const ADDR: &str =
    "docs/c25-encoding.md s.1 addressing byte (MAME 32025dsm.cpp arith/nextar tables; Ghidra)";

/// One row: the instruction as text (canonical, so it also disassembles
/// back), the expected words (worked out by hand from the bit pattern named
/// in the source), and the source.
struct Row {
    text: &'static str,
    words: &'static [u16],
    source: &'static str,
}

const fn r(text: &'static str, words: &'static [u16], source: &'static str) -> Row {
    Row {
        text,
        words,
        source,
    }
}

const TABLE: &[Row] = &[
    // Accumulator loads: LAC 0010 ssss A, LACK CAkk, LALK Ds01 + k, ZAC CA00.
    r("LAC 0x0012,4", &[0x2412], MAP),
    r("LAC 0x007F", &[0x207F], MAP),
    r("LAC *+,0,AR3", &[0x20AB], ADDR),
    r("LACK 255", &[0xCAFF], MAP),
    r("LALK 0x1234,3", &[0xD301, 0x1234], MAP),
    r("ZAC", &[0xCA00], MAP),
    r("ZALH 0x0010", &[0x4010], MAP),
    r("ZALS *", &[0x4180], ADDR),
    r("ZALR 0x0001", &[0x7B01], MAP),
    // Add / subtract: ADD 0000 ssss A, SUB 0001 ssss A, ADDH 48, SUBH 44, ADDS 49, SUBS 45.
    r("ADD 0x0001,15", &[0x0F01], MAP),
    r("ADD *-", &[0x0090], ADDR),
    r("ADDH 0x0005", &[0x4805], MAP),
    r("ADDS 0x0006", &[0x4906], MAP),
    r("ADDK 7", &[0xCC07], MAP),
    r("ADLK 0x8000,1", &[0xD102, 0x8000], MAP),
    r("SUB *0+,2,AR1", &[0x12E9], ADDR),
    r("SUBH 0x0010", &[0x4410], MAP),
    r("SUBS 0x0011", &[0x4511], MAP),
    r("SUBK 1", &[0xCD01], MAP),
    r("SBLK 0x00FF", &[0xD003, 0x00FF], MAP),
    r("SUBC 0x0007", &[0x4707], MAP),
    // Stores: SACL 0110 0xxx A, SACH 0110 1xxx A.
    r("SACL 0x0020,7", &[0x6720], MAP),
    r("SACL 0x0021", &[0x6021], MAP),
    r("SACH *,1", &[0x6980], ADDR),
    r("SACH 0x0030", &[0x6830], MAP),
    // T register and multiplier: LT 3C, LTA 3D, LTP 3E, LTD 3F, LTS 5B, MPY 38,
    // MPYK 101k(13), MPYU CF, SQRA 39, PAC/APAC/SPAC CE14-16.
    r("LT *+", &[0x3CA0], ADDR),
    r("LTA 0x0002", &[0x3D02], MAP),
    r("LTP *", &[0x3E80], ADDR),
    r("LTD *-,AR0", &[0x3F98], ADDR),
    r("LTS 0x0003", &[0x5B03], MAP),
    r("MPY *BR0+", &[0x38F0], ADDR),
    r("MPY 0x0040", &[0x3840], MAP),
    r("MPYK -1", &[0xBFFF], MAP),
    r("MPYK 4095", &[0xAFFF], MAP),
    r("MPYK -4096", &[0xB000], MAP),
    r("MPYU 0x0004", &[0xCF04], MAP),
    r("SQRA 0x0009", &[0x3909], MAP),
    r("PAC", &[0xCE14], MAP),
    r("APAC", &[0xCE15], MAP),
    r("SPAC", &[0xCE16], MAP),
    // MAC 5D + pma, MACD 5C + pma.
    r("MAC 0xFF00,*+", &[0x5DA0, 0xFF00], MAP),
    r("MACD 0xFF00,*-,AR2", &[0x5C9A, 0xFF00], MAP),
    // Repeats: RPT 4B, RPTK CB.
    r("RPT 0x0006", &[0x4B06], MAP),
    r("RPTK 15", &[0xCB0F], MAP),
    // Auxiliary registers: LAR 0011 0rrr A, LARK 1100 0rrr k, LRLK Dr00 + k,
    // SAR 0111 0rrr A, MAR 55, LARP 5588+k, ADRK 7E, SBRK 7F, NOP 5500.
    r("LAR AR1,0x0010", &[0x3110], MAP),
    r("LARK AR7,200", &[0xC7C8], MAP),
    r("LRLK AR1,0x0300", &[0xD100, 0x0300], MAP),
    r("SAR AR2,*+,AR4", &[0x72AC], ADDR),
    r("MAR *0-", &[0x55D0], ADDR),
    r("MAR *+,AR5", &[0x55AD], ADDR),
    r("LARP 1", &[0x5589], MAP),
    r("NOP", &[0x5500], MAP),
    r("ADRK 5", &[0x7E05], MAP),
    r("SBRK 128", &[0x7F80], MAP),
    // Branches: 1111 cccc 1 mmm n nnn + pma (B FF, CALL FE, BANZ FB, BZ F6, BNZ F5,
    // BGEZ F4, BLZ F3, BLEZ F2, BGZ F1, BV F0, BBZ F8, BBNZ F9, BC 5E), RET CE26.
    r("B 0x1234", &[0xFF80, 0x1234], MAP),
    r("BANZ 0x0010,*-", &[0xFB90, 0x0010], MAP),
    r("BANZ 0x0011,*-,AR1", &[0xFB99, 0x0011], MAP),
    r("BZ 0x0000", &[0xF680, 0x0000], MAP),
    r("BNZ 0x0001", &[0xF580, 0x0001], MAP),
    r("BGEZ 0x0002", &[0xF480, 0x0002], MAP),
    r("BGZ 0x0003", &[0xF180, 0x0003], MAP),
    r("BLZ 0x0004", &[0xF380, 0x0004], MAP),
    r("BLEZ 0x0005", &[0xF280, 0x0005], MAP),
    r("BV 0x0006", &[0xF080, 0x0006], MAP),
    r("BBZ 0x0007", &[0xF880, 0x0007], MAP),
    r("BBNZ 0x0008", &[0xF980, 0x0008], MAP),
    r("BC 0x0100", &[0x5E80, 0x0100], MAP),
    r("CALL 0x0042", &[0xFE80, 0x0042], MAP),
    r("RET", &[0xCE26], MAP),
    // Bit tests: BIT 1001 bbbb A, BITT 57.
    r("BIT 0x0001,15", &[0x9F01], MAP),
    r("BITT *", &[0x5780], ADDR),
    // Tables and block moves: TBLR 58, TBLW 59, BLKP FC + pma, BLKD FD + dma.
    r("TBLR 0x0005", &[0x5805], MAP),
    r("TBLW *+", &[0x59A0], ADDR),
    r("BLKP 0xFF00,0x0060", &[0xFC60, 0xFF00], MAP),
    r("BLKD 0x0300,*+", &[0xFDA0, 0x0300], MAP),
    r("TBLW 0x0060", &[0x5960], MAP),
    r("BLKP 0x0020,*+", &[0xFCA0, 0x0020], MAP),
    r("BLKP 0x0120,*-,AR2", &[0xFC9A, 0x0120], MAP),
    r("DMOV *-", &[0x5690], ADDR),
    // Data page: LDPK 1100 100k kkkk kkkk, LDP 52.
    r("LDPK 511", &[0xC9FF], MAP),
    r("LDPK 6", &[0xC806], MAP),
    r("LDP 0x0001", &[0x5201], MAP),
    // Modes: SPM CE08-0B, SOVM CE03, ROVM CE02, SSXM CE07, RSXM CE06, CNFD CE04, CNFP CE05.
    r("SPM 3", &[0xCE0B], MAP),
    r("SPM 0", &[0xCE08], MAP),
    r("SOVM", &[0xCE03], MAP),
    r("ROVM", &[0xCE02], MAP),
    r("SSXM", &[0xCE07], MAP),
    r("RSXM", &[0xCE06], MAP),
    r("CNFD", &[0xCE04], MAP),
    r("CNFP", &[0xCE05], MAP),
    r("IDLE", &[0xCE1F], MAP),
    // Accumulator operations: ABS CE1B, NEG CE23, SFL CE18, SFR CE19.
    r("ABS", &[0xCE1B], MAP),
    r("NEG", &[0xCE23], MAP),
    r("SFL", &[0xCE18], MAP),
    r("SFR", &[0xCE19], MAP),
    // Logic: AND 4E, OR 4D, XOR 4C, ANDK/ORK/XORK Ds04/05/06 + k.
    r("AND 0x0001", &[0x4E01], MAP),
    r("ANDK 0x7FFF", &[0xD004, 0x7FFF], MAP),
    r("OR *", &[0x4D80], ADDR),
    r("ORK 0x0F0F,4", &[0xD405, 0x0F0F], MAP),
    r("XOR 0x0002", &[0x4C02], MAP),
    r("XORK 0xFFFF", &[0xD006, 0xFFFF], MAP),
    // P register: LPH 53, SPH 7D, SPL 7C.
    r("LPH 0x0003", &[0x5303], MAP),
    r("SPH 0x0004", &[0x7D04], MAP),
    r("SPL *+", &[0x7CA0], ADDR),
    // Stack: PSHD 54, POPD 7A, PUSH CE1C, POP CE1D.
    r("PSHD 0x0001", &[0x5401], MAP),
    r("POPD *-", &[0x7A90], ADDR),
    r("PUSH", &[0xCE1C], MAP),
    r("POP", &[0xCE1D], MAP),
    // Status: SST 78, SST1 79, LST 50, LST1 51.
    r("SST 0x0060", &[0x7860], MAP),
    r("SST1 0x0061", &[0x7961], MAP),
    r("LST 0x0060", &[0x5060], MAP),
    r("LST1 0x0061", &[0x5161], MAP),
    // Others: NORM 1100 1110 1mmm 0010, IN 1000 pppp A, OUT 1110 pppp A, CMPR CE50-53.
    r("NORM *+", &[0xCEA2], MAP),
    r("IN 0x0010,3", &[0x8310], MAP),
    r("OUT *,15", &[0xEF80], ADDR),
    r("CMPR 2", &[0xCE52], MAP),
];

fn norm(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The comparator: the row's text assembles (data page 0) to its words, and
/// its words disassemble to its text.
fn check(row: &Row) -> Result<(), String> {
    let ctx = Context::page(0);
    // Column 0 holds a label: the instruction is indented.
    let words = asm::assemble_words(&format!("        {}", row.text), &ctx)
        .map_err(|e| format!("{}: {e}", row.text))?
        .ok_or_else(|| format!("{}: no instruction", row.text))?;
    if words.as_slice() != row.words {
        return Err(format!(
            "{}: assembled {:04X?}, the table says {:04X?} ({})",
            row.text,
            words.as_slice(),
            row.words,
            row.source
        ));
    }
    let (text, used) =
        asm::disassemble(row.words, &ctx).map_err(|e| format!("{:04X?}: {e}", row.words))?;
    if used != row.words.len() || norm(&text) != norm(row.text) {
        return Err(format!(
            "{:04X?}: disassembled '{text}' ({used} words), the table says '{}' ({})",
            row.words, row.text, row.source
        ));
    }
    Ok(())
}

#[test]
fn known_answer_table_encodes_and_decodes() {
    let failures: Vec<String> = TABLE.iter().filter_map(|r| check(r).err()).collect();
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(TABLE.len() >= 100, "{} rows", TABLE.len());
}

#[test]
fn a_wrong_table_row_is_caught() {
    // The same row as "LALK 0x1234,3" with one bit of each word flipped in turn.
    for k in 0..2 {
        let mut words = [0xD301u16, 0x1234];
        words[k] ^= 0x0001;
        let words: &'static [u16] = Box::leak(Box::new(words));
        let wrong = Row {
            text: "LALK 0x1234,3",
            words,
            source: "mutated",
        };
        assert!(check(&wrong).is_err(), "word {k} mutated passed");
    }
    // A wrong shift in the text.
    let wrong = r("SACL 0x0020,6", &[0x6720], "mutated");
    assert!(check(&wrong).is_err());
}

#[test]
fn the_table_covers_every_instruction_the_core_models() {
    let ops = [
        Op::Lac(Addr::Ind, 0),
        Op::Add(Addr::Ind, 0),
        Op::Sub(Addr::Ind, 0),
        Op::Addh(Addr::Ind),
        Op::Subh(Addr::Ind),
        Op::Adds(Addr::Ind),
        Op::Subs(Addr::Ind),
        Op::Zalh(Addr::Ind),
        Op::Zalr(Addr::Ind),
        Op::Sach(Addr::Ind, 0, false),
        Op::Sacl(Addr::Ind, 0, false),
        Op::Lack(1),
        Op::Addk(1),
        Op::Subk(1),
        Op::Andk(1),
        Op::Zac,
        Op::Abs,
        Op::Neg,
        Op::Sfl,
        Op::Sfr,
        Op::Lt(Addr::Ind),
        Op::Lta(Addr::Ind),
        Op::Mpy(Addr::Ind),
        Op::Mpyk(1),
        Op::Mpyu(Addr::Ind),
        Op::Mac(0, Addr::Ind),
        Op::Macd(0, Addr::Ind),
        Op::Apac,
        Op::Pac,
        Op::Spac,
        Op::Spm(0),
        Op::Sovm,
        Op::Rovm,
        Op::Lark(0, 0),
        Op::Lrlk(0, 0),
        Op::Larp(0),
        Op::Rptk(0),
        Op::Rpt(Addr::Ind),
        Op::Subc(Addr::Ind),
        Op::Tblr(Addr::Ind),
        Op::Tblw(Addr::Ind),
        Op::Blkp(0, Addr::Ind),
        Op::B(0),
        Op::Banz(0),
        Op::Bgez(0),
        Op::Blz(0),
        Op::Bz(0),
        Op::Bnz(0),
        Op::Call(0),
        Op::Ret,
        Op::Idle,
    ];
    for op in ops {
        let s = asm::from_core(&op).expect("an instruction");
        let m = s.mnemonic();
        assert!(
            TABLE
                .iter()
                .any(|r| r.text.split_whitespace().next() == Some(m)),
            "{m} has no known-answer row"
        );
    }
}

// ---- Exhaustive decode ----

#[test]
fn every_first_word_decodes_and_reencodes_or_is_refused() {
    let mut valid = 0u32;
    for w in 0..=0xFFFFu16 {
        match asm::decode(&[w, 0xBEEF]) {
            Ok((i, n)) => {
                valid += 1;
                let e = asm::encode(&i).unwrap_or_else(|e| panic!("{w:04X} {i}: {e}"));
                let e0 = e.as_slice()[0];
                // Bits 2-0 are unused when an indirect operand keeps ARP (bit 3 clear).
                let same = e0 == w || (w & 0x88 == 0x80 && e0 == w & !7);
                assert!(same, "{w:04X} -> {i} -> {e0:04X}");
                assert_eq!(n, e.len(), "{w:04X}");
                if n == 2 {
                    assert_eq!(e.as_slice()[1], 0xBEEF, "{w:04X}");
                }
                assert_eq!(asm::decode(e.as_slice()).unwrap(), (i, n), "{w:04X}");
            }
            Err(e) => assert!(e.to_string().contains(&format!("0x{w:04X}")), "{e}"),
        }
    }
    // The reserved words by group (docs/c25-encoding.md):
    // - modify code 011 under the 175 memory-reference high bytes (00-2F ADD/SUB/LAC,
    //   30-37 LAR, 38-54, 55 MAR, 56-5B, 5C-5D MACD/MAC, 60-6F SACL/SACH, 70-77 SAR,
    //   78-7D, 80-8F IN, 90-9F BIT, CF MPYU, E0-EF OUT, FC-FD BLKP/BLKD): 16 words each;
    // - the 16 branch high bytes (5E, 5F, F0-FB, FE, FF): 128 with bit 7 clear and
    //   16 with modify 011 each;
    // - the D page: all 4096 words but LRLK (8) and LALK..XORK (6 x 16 shifts);
    // - the CE page: all 256 words but 37 operand-less, SPM 4, FORT 2, CMPR 4, NORM 7.
    let memory_bytes = 48 + 8 + 29 + 1 + 6 + 2 + 16 + 8 + 6 + 16 + 16 + 1 + 16 + 2;
    assert_eq!(memory_bytes, 175);
    let reserved = memory_bytes * 16 + 16 * (128 + 16) + (4096 - 8 - 6 * 16) + (256 - 54);
    assert_eq!(valid, 65536 - reserved);
}

#[test]
fn reserved_words_are_refused() {
    let reserved = [
        (0x00B0, "011"),       // ADD with modify code 011
        (0x55B5, "011"),       // MAR ??
        (0xCE10, "CExx"),      // unassigned
        (0xCE17, "CExx"),      // unassigned
        (0xCE1A, "CExx"),      // unassigned
        (0xCE22, "CExx"),      // unassigned
        (0xCE28, "CExx"),      // unassigned
        (0xCE3C, "TMS320C26"), // CONF
        (0xCE3F, "TMS320C26"), // CONF
        (0xCE54, "CExx"),      // past CMPR
        (0xCE83, "CExx"),      // not NORM (low nibble 3)
        (0xCEB2, "011"),       // NORM with 011
        (0xD007, "long-immediate"),
        (0xD0FF, "long-immediate"),
        (0xD800, "long-immediate"), // LRLK with bit 11 set
        (0xF000, "bit 7"),          // BV with a direct byte
        (0xFE7F, "bit 7"),          // CALL with a direct byte
        (0xFF00, "bit 7"),          // B with a direct byte
        (0x5E00, "bit 7"),          // BC with a direct byte
    ];
    for (w, why) in reserved {
        let e = asm::decode(&[w, 0]).expect_err(&format!("{w:04X} decoded"));
        let s = e.to_string();
        assert!(
            s.contains(why) && s.contains(&format!("0x{w:04X}")),
            "{w:04X}: {s}"
        );
    }
    // In the CE page exactly the documented codes decode: 37 operand-less,
    // SPM 4, FORT 2, CMPR 4, NORM 7 (modify codes but 011).
    let ce = (0..=0xFFu16)
        .filter(|lo| asm::decode(&[0xCE00 | lo]).is_ok())
        .count();
    assert_eq!(ce, 37 + 4 + 2 + 4 + 7);
    // A two-word instruction cut short.
    let e = asm::decode(&[0xFF80]).unwrap_err().to_string();
    assert!(e.contains("second word"), "{e}");
    assert!(asm::decode(&[]).is_err());
}

// ---- Property round trips ----

mod props {
    use super::*;
    use proptest::prelude::*;
    use proptest::sample::select;

    fn mem() -> impl Strategy<Value = Mem> {
        prop_oneof![
            (0u8..=0x7F).prop_map(Mem::Direct),
            (select(Ind::ALL), proptest::option::of(0u8..8))
                .prop_map(|(modify, next_arp)| Mem::Indirect { modify, next_arp }),
        ]
    }

    fn instr() -> impl Strategy<Value = Instr> {
        prop_oneof![
            (select(MemOp::ALL), mem()).prop_map(|(o, m)| Instr::Mem(o, m)),
            (select(ShiftOp::ALL), mem(), 0u8..16).prop_map(|(o, m, s)| Instr::Shift(o, m, s)),
            (select(StoreOp::ALL), mem(), 0u8..8).prop_map(|(o, m, s)| Instr::Store(o, m, s)),
            (select(ArOp::ALL), 0u8..8, mem()).prop_map(|(o, r, m)| Instr::Ar(o, r, m)),
            (mem(), 0u8..16).prop_map(|(m, b)| Instr::Bit(m, b)),
            (select(PortOp::ALL), mem(), 0u8..16).prop_map(|(o, m, p)| Instr::Port(o, m, p)),
            (select(PmOp::ALL), any::<u16>(), mem()).prop_map(|(o, p, m)| Instr::Pm(o, p, m)),
            (select(LongOp::ALL), any::<u16>(), 0u8..16).prop_map(|(o, k, s)| Instr::Long(o, k, s)),
            (0u8..8, any::<u16>()).prop_map(|(r, k)| Instr::Lrlk(r, k)),
            (0u8..8, any::<u8>()).prop_map(|(r, k)| Instr::Lark(r, k)),
            (select(ImmOp::ALL), any::<u8>()).prop_map(|(o, k)| Instr::Imm(o, k)),
            (0u16..512).prop_map(Instr::Ldpk),
            (-4096i16..4096).prop_map(Instr::Mpyk),
            (0u8..4).prop_map(Instr::Spm),
            (0u8..2).prop_map(Instr::Fort),
            (0u8..4).prop_map(Instr::Cmpr),
            (0u8..8).prop_map(Instr::Larp),
            select(Ind::ALL).prop_map(Instr::Norm),
            select(PlainOp::ALL).prop_map(Instr::Plain),
            (
                select(BranchOp::ALL),
                any::<u16>(),
                select(Ind::ALL),
                proptest::option::of(0u8..8)
            )
                .prop_map(|(o, t, i, n)| Instr::Branch(o, t, i, n)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        /// Encode then decode gives the instruction back (its canonical form
        /// for the three aliases), in as many words as it says.
        #[test]
        fn every_encodable_instruction_decodes_to_itself(i in instr(), tail in any::<u16>()) {
            let e = asm::encode(&i).unwrap();
            prop_assert_eq!(e.len(), i.words());
            let mut words = e.as_slice().to_vec();
            words.push(tail);
            prop_assert_eq!(asm::decode(&words).unwrap(), (i.canonical(), i.words()));
        }

        /// The text of an instruction (on any data page) assembles back to it.
        #[test]
        fn every_instruction_text_assembles_back(i in instr(), dp in 0u16..512) {
            let ctx = Context::page(dp);
            let text = asm::to_source(&i, &ctx).to_string();
            let line = asm::assemble(&format!("        {text}")).unwrap();
            prop_assert_eq!(line.to_string(), format!("        {text}"));
            let back = asm::resolve(line.instr.as_ref().unwrap(), &ctx).unwrap();
            prop_assert_eq!(back, i);
        }
    }
}

// ---- The compiler's listing ----

fn c25_program(division: &str) -> anticipator::hardware::dsp::compile::Program {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("division: Reciprocal"));
    let text = text.replace("division: Reciprocal", division);
    let chip = ChipFile::parse(&text, &path).unwrap();
    chip.validate("ti-tms320c25.ron").unwrap();
    let Part::Dsp(DspSpec::Fixed(spec)) = &chip.part else {
        panic!("not a fixed-point DSP")
    };
    let (_, network) = default_model().unwrap();
    // rho as the DSP tests use: 22.5 * max|D1| / 18 for the 100 mm circle at 0.04 s.
    let (period, radius, omega) = (0.04, 100.0, std::f64::consts::TAU / 4.0);
    let r = |d: f64| Rho::uniform(22.5 * d / 18.0);
    let rho = RhoTable(vec![
        r(radius * omega * period),
        r(radius * omega * period),
        r(45.0 * period),
    ]);
    let plan = FixedPlan::new(spec, "c25", &network, &rho, 3, period).unwrap();
    let emu = Emulator::new(plan, spec, 3, 1).unwrap();
    emu.units[0].program.clone()
}

fn direct_page(s: &Source) -> Option<u16> {
    let m = match s {
        Instr::Mem(_, m)
        | Instr::Shift(_, m, _)
        | Instr::Store(_, m, _)
        | Instr::Ar(_, _, m)
        | Instr::Bit(m, _)
        | Instr::Port(_, m, _)
        | Instr::Pm(_, _, m) => m,
        _ => return None,
    };
    match m {
        Mem::Direct(a) => Some(a >> 7),
        Mem::Indirect { .. } => None,
    }
}

fn check_listing(division: &str) {
    let program = c25_program(division);
    let listing = program.listing();
    // Text: every line parses and prints back the same.
    let mut lines = listing.lines();
    let header = lines.next().unwrap();
    assert_eq!(asm::assemble(header).unwrap().to_string(), header);
    let mut n_instr = 0;
    for (line, op) in lines.zip(&program.ops) {
        let parsed = asm::assemble(line).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert_eq!(parsed.to_string(), line);
        assert_eq!(parsed.instr, asm::from_core(op), "{line}");
        n_instr += parsed.instr.is_some() as usize;
    }
    assert_eq!(listing.lines().count(), program.ops.len() + 1);
    assert!(n_instr > 100, "{n_instr}");

    // Machine: every instruction encodes (on the data page of its direct
    // operand: the generator emits no LDPK yet) and disassembles to its line.
    let base = Context::for_ops(&program.ops, 0x0100, None).unwrap();
    let mut words = 0usize;
    let mut ambiguous = 0;
    let mut off_page_0 = 0;
    for op in &program.ops {
        let Some(source) = asm::from_core(op) else {
            assert_eq!(asm::encode_core(op, &base).unwrap(), None);
            continue;
        };
        off_page_0 += (direct_page(&source).unwrap_or(0) != 0) as usize;
        let ctx = Context {
            dp: direct_page(&source).or(Some(0)),
            ..base.clone()
        };
        let machine = asm::resolve(&source, &ctx).unwrap_or_else(|e| panic!("{op}: {e}"));
        let e = asm::encode(&machine).unwrap_or_else(|e| panic!("{op}: {e}"));
        assert_eq!(asm::encode_core(op, &ctx).unwrap(), Some(e));
        assert_eq!(e.len() as u32, op.words(), "{op}");
        words += e.len();
        let (text, used) = asm::disassemble(e.as_slice(), &ctx).unwrap();
        assert_eq!(used, e.len());
        if text != op.to_string() {
            // Only a target with two labels at one address (one on an
            // annotation) may print as its address; it must be that address.
            let Instr::Branch(_, Target::Label(l), ..) = &source else {
                panic!("{op} disassembled as {text}");
            };
            assert_eq!(
                text,
                op.to_string()
                    .replace(l, &format!("0x{:04X}", ctx.labels[l]))
            );
            ambiguous += 1;
        }
    }
    assert_eq!(words as u32, program.layout.code_words);
    assert!(ambiguous < n_instr, "{ambiguous}");
    // The generator places data above 7Fh without setting DP: with no page
    // given those instructions are refused (the rewrite will add paging).
    assert!(off_page_0 > 0);
    let refused = program
        .ops
        .iter()
        .filter(|op| asm::encode_core(op, &base).is_err())
        .count();
    assert_eq!(refused, off_page_0);
}

#[test]
fn the_c25_listing_assembles_and_disassembles_back() {
    check_listing("division: Reciprocal");
}

#[test]
fn the_c25_listing_with_subc_division_assembles_too() {
    check_listing("division: Subc");
}

// ---- Errors ----

#[test]
fn a_direct_address_off_the_page_is_refused_naming_the_instruction() {
    let line = asm::assemble("        LAC   0x0212,3").unwrap();
    let s = line.instr.unwrap();
    let e = asm::resolve(&s, &Context::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("LAC   0x0212,3") && e.contains("no data page"),
        "{e}"
    );
    let e = asm::resolve(&s, &Context::page(3)).unwrap_err().to_string();
    assert!(e.contains("page 4") && e.contains("DP = 3"), "{e}");
    assert_eq!(
        asm::encode(&asm::resolve(&s, &Context::page(4)).unwrap())
            .unwrap()
            .as_slice(),
        &[0x2312]
    );
    // The same through the core's instruction.
    let e = asm::encode_core(
        &Op::Sacl(Addr::Direct(0x0180), 0, true),
        &Context::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("SACL  0x0180"), "{e}");
}

#[test]
fn out_of_range_operands_and_bad_text_are_refused() {
    let bad = [
        (Instr::Mpyk(4096), "13 signed bits"),
        (Instr::Spm(4), "product mode"),
        (Instr::Larp(8), "ARP"),
        (Instr::Store(StoreOp::Sacl, Mem::Direct(0), 8), "shift"),
        (Instr::Mem(MemOp::Lt, Mem::Direct(0x80)), "7 bits"),
        (
            Instr::Mem(
                MemOp::Lt,
                Mem::Indirect {
                    modify: Ind::Inc,
                    next_arp: Some(8),
                },
            ),
            "next ARP",
        ),
        (Instr::Ldpk(512), "data page"),
    ];
    for (i, why) in bad {
        let e = asm::encode(&i).unwrap_err().to_string();
        assert!(e.contains(why), "{i}: {e}");
    }
    for (text, why) in [
        ("        FOO   1", "unknown mnemonic"),
        ("        LAC   *++", "indirect"),
        ("        SACL  0x0010,8", "out of range"),
        ("        BANZ  L1", "AR modify"),
        ("        CONF  1", "TMS320C26"),
        ("        ZAC   1", "no operand"),
        ("        LACK", "needs"),
        ("        MPYK  5000", "out of range"),
        ("        B     L1", ""),
    ] {
        match asm::assemble(text) {
            Err(e) => assert!(
                !why.is_empty() && e.to_string().contains(why),
                "{text}: {e}"
            ),
            Ok(l) => {
                assert!(why.is_empty(), "{text} parsed");
                // A label not defined is refused when resolving.
                let e = asm::resolve(&l.instr.unwrap(), &Context::default()).unwrap_err();
                assert!(e.to_string().contains("L1 is not defined"), "{e}");
            }
        }
    }
    assert_eq!(
        asm::assemble("        B     L1").unwrap().instr,
        Some(Instr::Branch(
            BranchOp::B,
            Target::Label("L1".into()),
            Ind::Plain,
            None
        ))
    );
}

// ---- The loadable image ----

/// `program.img` read back: (program words, data words), by address.
fn read_image(text: &str) -> Result<(Vec<u16>, Vec<u16>), String> {
    let (mut pm, mut dm) = (vec![0u16; 0x1_0000], vec![0u16; 0x1_0000]);
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap().trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let hex = |s: &str| {
            (s.len() == 4)
                .then(|| u16::from_str_radix(s, 16).ok())
                .flatten()
                .ok_or(format!("line {}: {s} is not 4 hex digits", n + 1))
        };
        match f.as_slice() {
            ["p", a, w] => pm[hex(a)? as usize] = hex(w)?,
            ["d", a, w] => dm[hex(a)? as usize] = hex(w)?,
            _ => return Err(format!("line {}: {line}", n + 1)),
        }
    }
    Ok((pm, dm))
}

/// The image's code, decoded from `origin`, against the program's
/// instructions: the first address where they differ.
fn first_difference(
    program: &anticipator::hardware::dsp::compile::Program,
    pm: &[u16],
) -> Option<usize> {
    let origin = program.layout.code_origin;
    let base = Context::for_ops(&program.ops, origin, None).unwrap();
    let mut at = origin as usize;
    for op in &program.ops {
        let Some(source) = asm::from_core(op) else {
            continue;
        };
        let ctx = Context {
            dp: direct_page(&source).or(Some(0)),
            ..base.clone()
        };
        let want = asm::resolve(&source, &ctx).unwrap();
        match asm::decode(&pm[at..]) {
            Ok((got, n)) if got == want => at += n,
            _ => return Some(at),
        }
    }
    None
}

#[test]
fn the_image_holds_the_reset_vector_tables_code_and_data() {
    let program = c25_program("division: Reciprocal");
    let text = program.image().unwrap();
    let (pm, dm) = read_image(&text).unwrap();
    // Reset vector: B to the code (B is FF80h, then the address: SPRU014).
    let origin = program.layout.code_origin;
    assert_eq!(&pm[0..2], &[0xFF80, origin]);
    // The interrupt vectors 0002h-001Fh stay free.
    assert!(pm[2..0x20].iter().all(|&w| w == 0));
    for &(a, v) in &program.program_init {
        assert_eq!(pm[a as usize], v as u16, "p {a:04X}");
    }
    for &(a, v) in &program.data_init {
        assert_eq!(dm[a as usize], v as u16, "d {a:04X}");
    }
    assert_eq!(first_difference(&program, &pm), None);
    // Words past the code are 0.
    let end = origin as usize + program.layout.code_words as usize;
    assert!(pm[end..].iter().all(|&w| w == 0));
    // An edited word is found at its address.
    let mut edited = pm.clone();
    edited[origin as usize + 7] ^= 0x0100;
    let at = first_difference(&program, &edited).unwrap();
    assert!(
        at <= origin as usize + 7 && at + 1 >= origin as usize + 6,
        "{at:04X}"
    );
    // Bad lines are refused.
    assert!(read_image("p 12 0000").is_err());
    assert!(read_image("x 0012 0000").is_err());
}

// ---- The loader protocol: program.img run from the manifest's io block ----

use crate::common::read_vectors_csv as read_csv;

/// The words of each step: `(step, words)` per row.
type StepWords = Vec<(i64, Vec<u16>)>;

/// The words of `entry` (an io input or output) for each step: its file's
/// columns, in order, one word per column, a row per step.
fn io_words(dir: &Path, entry: &serde_json::Value) -> StepWords {
    let (cols, rows) = read_csv(&dir.join(entry["file"].as_str().unwrap()));
    let pick: Vec<usize> = entry["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| cols.iter().position(|k| k == c.as_str().unwrap()).unwrap())
        .collect();
    assert_eq!(pick.len() as u64, entry["words"].as_u64().unwrap());
    let step = cols.iter().position(|k| k == "step").unwrap();
    rows.iter()
        .map(|r| (r[step], pick.iter().map(|&c| r[c] as u16).collect()))
        .collect()
}

/// Runs the image of `dir` by its manifest's io block on the core (loaded
/// from the text of `program.img` only) and returns, per step, the 32-bit
/// value of every output entry, with the cycles of the step.
fn run_image(dir: &Path, image_text: &str) -> Vec<(i64, Vec<i32>, u64)> {
    use anticipator::hardware::dsp::image::Image;
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let io = &manifest["io"];
    assert_eq!(io["stop"], "idle");
    assert_eq!(io["reset"], 0);
    assert!(
        io["word_order"]
            .as_str()
            .unwrap()
            .starts_with("high word first"),
        "{io}"
    );
    let chip =
        ChipFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron"))
            .unwrap();
    let Part::Dsp(DspSpec::Fixed(spec)) = &chip.chip.part else {
        panic!("not a fixed-point DSP")
    };
    let image = Image::parse(image_text, "program.img").unwrap();
    let entry = io["entry"].as_u64().unwrap() as u16;
    let mut core = image
        .load(
            entry,
            anticipator::hardware::dsp::core::CycleTable::from_spec(&spec.cycles),
        )
        .unwrap();
    core.reset().unwrap();
    let inputs: Vec<(u16, StepWords)> = io["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| (e["address"].as_u64().unwrap() as u16, io_words(dir, e)))
        .collect();
    let outputs: Vec<(u16, usize)> = io["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            assert_eq!(e["words"], 2, "{e}");
            (
                e["address"].as_u64().unwrap() as u16,
                e["words"].as_u64().unwrap() as usize,
            )
        })
        .collect();
    let steps = inputs[0].1.len();
    (0..steps)
        .map(|k| {
            let step = inputs[0].1[k].0;
            let writes: Vec<(u16, Vec<u16>)> = inputs
                .iter()
                .map(|(a, rows)| {
                    assert_eq!(rows[k].0, step);
                    (*a, rows[k].1.clone())
                })
                .collect();
            let cycles = core.step(&writes).unwrap();
            let values = outputs
                .iter()
                .map(|&(a, n)| {
                    let w = core.read(a, n);
                    // High word first, as the manifest says.
                    ((w[0] as u32) << 16 | w[1] as u32) as i32
                })
                .collect();
            (step, values, cycles)
        })
        .collect()
}

#[test]
fn the_image_run_by_its_io_block_reproduces_outputs_csv_and_an_edit_is_named() {
    let (_, network) = default_model().unwrap();
    let chip = anticipator::hardware::chip_file::ChipFile::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron"),
    )
    .unwrap();
    let (samples, period, rho) = anticipator::hardware::dsp::default_path(40);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c25");
    anticipator::hardware::golden::write(&chip, &network, &samples, period, &rho, &out).unwrap();
    let text = std::fs::read_to_string(out.join("program.img")).unwrap();
    let run = run_image(&out, &text);

    // outputs.csv: step, module, value; the io outputs are the modules in order.
    let (cols, rows) = read_csv(&out.join("outputs.csv"));
    assert_eq!(cols, ["step", "module", "value"]);
    let modules = run[0].1.len();
    assert_eq!(modules, 9);
    assert_eq!(rows.len(), run.len() * modules);
    for (k, (step, values, _)) in run.iter().enumerate() {
        for (m, &v) in values.iter().enumerate() {
            let row = &rows[k * modules + m];
            assert_eq!((row[0], row[1]), (*step, m as i64));
            assert_eq!(v as i64, row[2], "step {step} module {m}");
        }
    }
    // The steps' cycles are the emulated program's (cycles.csv total).
    let (cols, cyc) = read_csv(&out.join("cycles.csv"));
    let total = cols.iter().position(|c| c == "total").unwrap();
    for ((_, _, c), row) in run.iter().zip(&cyc) {
        assert_eq!(*c as i64, row[total]);
    }

    // The broken case: one code word edited (ADD's shift field of the first
    // instruction that has one) changes the outputs the image gives...
    let image = anticipator::hardware::dsp::image::Image::parse(&text, "img").unwrap();
    let entry = {
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                .unwrap();
        m["io"]["entry"].as_u64().unwrap() as usize
    };
    let at = (entry..0x1_0000)
        .find(|&a| image.program[a] >> 12 == 0x1)
        .unwrap();
    let word = image.program[at];
    let edited = text.replace(
        &format!("p {at:04X} {word:04X}"),
        &format!("p {at:04X} {:04X}", word ^ 0x0100),
    );
    assert_ne!(edited, text);
    let bad = run_image(&out, &edited);
    assert!(bad.iter().zip(&run).any(|(a, b)| a.1 != b.1));
    // ... and verify names its address.
    anticipator::hardware::golden::verify(&out).unwrap();
    std::fs::write(out.join("program.img"), &edited).unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("program.img") && e.contains(&format!("p {at:04X}")),
        "{e}"
    );
    // A data word too.
    let (da, dw) = text
        .lines()
        .find_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f.first() == Some(&"d")).then(|| (f[1].to_string(), f[2].to_string()))
        })
        .unwrap();
    let edited = text.replace(&format!("d {da} {dw}"), &format!("d {da} 7EED"));
    std::fs::write(out.join("program.img"), &edited).unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(e.contains(&format!("d {da}")), "{e}");
    // A line that is not an image line is named.
    std::fs::write(out.join("program.img"), text.clone() + "p 12 0000\n").unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("program.img") && e.contains("line"), "{e}");
    std::fs::write(out.join("program.img"), &text).unwrap();
    anticipator::hardware::golden::verify(&out).unwrap();
}

#[test]
fn tblw_and_blkp_load_from_the_image_and_run_with_their_cycles() {
    use anticipator::hardware::dsp::image::Image;
    let spec =
        match ChipFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron"))
            .unwrap()
            .chip
            .part
        {
            anticipator::hardware::chip_file::Part::Dsp(
                anticipator::hardware::dsp::DspSpec::Fixed(s),
            ) => s,
            _ => panic!("not a fixed-point DSP"),
        };
    // Reset B 0020h: IDLE. Entry 0021h: LACK 40h; TBLW 0060h (pm[40h] =
    // d[60h]); BLKP 0040h,0061h (d[61h] = pm[40h]); IDLE. The words are
    // the known-answer encodings (TBLW 59dd, BLKP FCdd + pma) with the
    // direct addresses dd = 60h and 61h.
    let text = "p 0000 FF80\np 0001 0020\np 0020 CE1F\np 0021 CA40\np 0022 5960\n\
                p 0023 FC61\np 0024 0040\np 0025 CE1F\nd 0060 1234\n";
    let img = Image::parse(text, "t.img").unwrap();
    let mut l = img
        .load(
            0x21,
            anticipator::hardware::dsp::core::CycleTable::from_spec(&spec.cycles),
        )
        .unwrap();
    assert_eq!(
        &l.ops[2..5],
        &[
            Op::Lack(0x40),
            Op::Tblw(Addr::Direct(0x60)),
            Op::Blkp(0x40, Addr::Direct(0x61))
        ]
    );
    l.reset().unwrap();
    let cycles = l.step(&[]).unwrap();
    // The word went to program memory and came back: a TBLW that wrote
    // nothing (a broken copy) would leave 0 at 61h.
    assert_eq!(l.read(0x61, 1), [0x1234]);
    assert_ne!(l.read(0x61, 1), [0]);
    // LACK, TBLW, BLKP, IDLE at the chip file's costs.
    let c = &spec.cycles;
    assert_eq!(
        cycles,
        (c.basic + c.table_write + c.block_move + c.basic) as u64
    );
    assert_eq!(cycles, 1 + 2 + 4 + 1);
}

#[test]
fn the_loader_refuses_words_outside_the_modelled_subset_naming_the_address() {
    use anticipator::hardware::dsp::image::Image;
    // Reset vector B 0020h; at 0020h CNFP (CE05h), not modelled.
    let img = Image::parse("p 0000 FF80\np 0001 0020\np 0020 CE05\n", "t.img").unwrap();
    let e = img
        .load(
            0x20,
            anticipator::hardware::dsp::core::CycleTable { by_class: [1; 10] },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("p 0020") && e.contains("CNFP"), "{e}");
    // A minimal program loads and runs: LACK 5, SACL 0060h (DP 0), IDLE.
    let img = Image::parse(
        "p 0000 FF80\np 0001 0020\np 0020 CE1F\np 0021 CA05\np 0022 6060\np 0023 CE1F\n",
        "t.img",
    )
    .unwrap();
    let mut l = img
        .load(
            0x21,
            anticipator::hardware::dsp::core::CycleTable { by_class: [1; 10] },
        )
        .unwrap();
    l.reset().unwrap();
    assert_eq!(l.read(0x60, 1), [0]);
    l.step(&[]).unwrap();
    assert_eq!(l.read(0x60, 1), [5]);
    assert!(Image::parse("p 0000 FF80\np 0000 0020\n", "t.img").is_err());
}
