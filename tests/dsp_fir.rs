//! The least-squares window predictors as FIR programs on the fixed-point
//! DSPs (`hardware::dsp::fir`): the instruction-level result against a
//! plain-integer evaluation written here from the arithmetic of
//! `docs/real-data.md` (bit for bit, counters included, in both overflow
//! modes), the fixed-point prediction against the f64 least-squares
//! predictor within a bound derived from the formats' LSBs, the cycles
//! against a count by hand from the chip file's cycle table, a broken case
//! for each of these comparators, the memory checks, and the rows the
//! harness adds to `report --input` and `compare`.

use std::path::PathBuf;

use anticipator::hardware::Implementation;
use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::fir::{FirDesign, FirDsp, FirEmulator};
use anticipator::hardware::dsp::{DspSpec, FixedSpec};
use anticipator::harness::measured::{MeasuredConfig, RhoSpec, run as run_measured};
use anticipator::predict::{
    FitDegree, LeastSquares, Method, ObjectKind, Prediction, Rho, RhoTable, Window,
};

use crate::common::{chip_text, load_chip_text, temp_dir, write};

const PERIOD: f64 = 0.02;
const METHODS: [Method; 3] = [Method::LsLine, Method::LsQuadratic, Method::LsCubic];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixed(chip: &ChipFile) -> FixedSpec {
    match &chip.part {
        Part::Dsp(DspSpec::Fixed(s)) => s.clone(),
        _ => panic!("not a fixed-point DSP"),
    }
}

fn chip(name: &str) -> ChipFile {
    ChipFile::load(&root().join("chips").join(name))
        .unwrap()
        .chip
}

fn degree(m: Method) -> usize {
    match m {
        Method::LsLine => 1,
        Method::LsQuadratic => 2,
        _ => 3,
    }
}

// ---------------------------------------------------------------------------
// The weights, derived here by solving the normal equations (not read from
// the crate), and their quantisation by the documented rule.

/// `(V^T V)^-1 V^T` of a degree-`d` fit over the abscissae `0, -1, .., -5`,
/// by Gauss-Jordan elimination.
fn fit_matrix(d: usize) -> Vec<[f64; 6]> {
    let n = d + 1;
    let s = |k: usize| -(k as f64);
    let mut a = vec![vec![0.0; 2 * n]; n];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().take(n).enumerate() {
            *x = (0..6).map(|k| s(k).powi((i + j) as i32)).sum();
        }
        row[n + i] = 1.0;
    }
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        a.swap(c, p);
        let v = a[c][c];
        for x in a[c].iter_mut() {
            *x /= v;
        }
        for r in 0..n {
            if r != c {
                let f = a[r][c];
                let row = a[c].clone();
                for (x, y) in a[r].iter_mut().zip(row) {
                    *x -= f * y;
                }
            }
        }
    }
    (0..n)
        .map(|j| std::array::from_fn(|k| (0..n).map(|i| a[j][n + i] * s(k).powi(i as i32)).sum()))
        .collect()
}

/// Position, velocity and acceleration weights (latest sample first) of a
/// degree-`d` fit `h` periods ahead.
fn weights(d: usize, h: usize, period: f64) -> [[f64; 6]; 3] {
    let c = fit_matrix(d);
    let x = h as f64;
    let mut w = [[0.0; 6]; 3];
    for k in 0..6 {
        for (j, row) in c.iter().enumerate() {
            let jf = j as f64;
            w[0][k] += x.powi(j as i32) * row[k];
            if j >= 1 {
                w[1][k] += jf * x.powi(j as i32 - 1) * row[k] / period;
            }
            if j >= 2 {
                w[2][k] += jf * (jf - 1.0) * x.powi(j as i32 - 2) * row[k] / (period * period);
            }
        }
    }
    w
}

/// `(c_1..c_5, F)`: the largest `F <= 15` with every `|round(w 2^F)| <=
/// 32767`; `None` for all-zero weights (below 1e-9: the f64 solve's noise).
fn quantise(w: &[f64; 6]) -> Option<([i64; 5], i32)> {
    let max = w[1..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if max < 1e-9 {
        return None;
    }
    let mut f = 15;
    while (max * 2f64.powi(f)).round() > 32767.0 {
        f -= 1;
    }
    Some((
        std::array::from_fn(|k| (w[k + 1] * 2f64.powi(f)).round() as i64),
        f,
    ))
}

/// The documented shift of a DOF's differences: the smallest holding
/// `10 rho` in 15 bits, at most the position coefficients' `F`.
fn shift_for(rho: f64, frac: u32, f_pos: i32) -> u32 {
    let mut s = 0;
    while (s as i32) < f_pos && 10.0 * rho * 2f64.powi(frac as i32) / 2f64.powi(s as i32) > 32767.0
    {
        s += 1;
    }
    s
}

// ---------------------------------------------------------------------------
// The plain-integer evaluation.

#[derive(Default, Debug, PartialEq)]
struct Tally {
    saturations: u64,
    wraps: u64,
}

/// The 32-bit ALU: `v` saturated (or wrapped) into i32, counted.
fn alu(v: i64, saturate: bool, t: &mut Tally) -> i64 {
    if v >= i32::MIN as i64 && v <= i32::MAX as i64 {
        return v;
    }
    if saturate {
        t.saturations += 1;
        v.clamp(i32::MIN as i64, i32::MAX as i64)
    } else {
        t.wraps += 1;
        v as i32 as i64
    }
}

struct Arith {
    saturate: bool,
    round: bool,
}

/// One DOF: the outputs (position in sample units; velocity and
/// acceleration in accumulator units) from the 32-bit samples.
fn integer_dof(
    p: &[i32; 6],
    s: u32,
    coef: &[Option<([i64; 5], i32)>; 3],
    a: &Arith,
    t: &mut Tally,
) -> [i32; 3] {
    let hi = |v: i32| (v >> 16) as i64;
    let lo = |v: i32| (v as u32 & 0xFFFF) as i64;
    let mut d = [0i64; 5];
    for k in 1..6 {
        let mut acc = hi(p[k]) << 16;
        acc = alu(acc + lo(p[k]), a.saturate, t);
        acc = alu(acc - (hi(p[0]) << 16), a.saturate, t);
        acc = alu(acc - lo(p[0]), a.saturate, t);
        if s >= 1 {
            if a.round {
                acc = alu(acc + (1 << (s - 1)), a.saturate, t);
            }
            acc >>= s;
        }
        d[k - 1] = if a.saturate {
            let probe = alu(acc + 0x8000, true, t);
            match (probe >> 16) as i16 {
                0 => acc as i16 as i64,
                h if h < 0 => {
                    t.saturations += 1;
                    -32768
                }
                _ => {
                    t.saturations += 1;
                    32767
                }
            }
        } else {
            if acc != acc as i16 as i64 {
                t.wraps += 1;
            }
            acc as i16 as i64
        };
    }
    let mut out = [0i32; 3];
    for (q, c) in coef.iter().enumerate() {
        let Some((c, f)) = c else { continue };
        let mut acc = 0i64;
        for k in 0..5 {
            acc = alu(acc + c[k] * d[k], a.saturate, t);
        }
        if q == 0 {
            let n = (*f - s as i32).max(0) as u32;
            if n >= 1 {
                if a.round {
                    acc = alu(acc + (1 << (n - 1)), a.saturate, t);
                }
                acc >>= n;
            }
            acc = alu(acc + (hi(p[0]) << 16), a.saturate, t);
            acc = alu(acc + lo(p[0]), a.saturate, t);
        }
        out[q] = acc as i32;
    }
    out
}

/// A tiny seeded generator (SplitMix64) for the windows.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo) as u64) as i64
    }
}

/// Windows of three DOFs: a smooth path, seeded random ones near the
/// format's limits, and jumps that must be clamped both ways.
fn windows(rho: &RhoTable, frac: u32) -> Vec<Vec<[i32; 6]>> {
    let mut rng = Rng(7);
    let mut out = Vec::new();
    let unit = 2f64.powi(frac as i32);
    for n in 0..40 {
        let w: Vec<[i32; 6]> = (0..3)
            .map(|i| {
                let r = rho.0[i].position;
                let base = rng.range(-400_000, 400_000) as f64;
                std::array::from_fn(|k| {
                    let t = -(k as f64);
                    let smooth = base + r * (1.3 * t + 0.2 * t * t - 0.01 * t * t * t);
                    let v = if n % 3 == 0 {
                        // Up to 4 x the format's span: some differences clamp.
                        base + rng.range(-40, 40) as f64 * r
                    } else {
                        smooth
                    };
                    (v * unit).round() as i32
                })
            })
            .collect();
        out.push(w);
    }
    // Jumps: the oldest samples far above, then far below, the newest.
    for sign in [1.0, -1.0] {
        out.push(
            (0..3)
                .map(|i| {
                    std::array::from_fn(|k| {
                        (sign * 30.0 * rho.0[i].position * k as f64 * unit).round() as i32
                    })
                })
                .collect(),
        );
    }
    out
}

fn rho3() -> RhoTable {
    RhoTable(vec![
        Rho::uniform(22.5),
        Rho::uniform(700.0),
        Rho::uniform(3.0),
    ])
}

/// `Err` naming the first output or counter where the emulator and the
/// integer evaluation with coefficients `coef` differ.
fn bit_exact(
    spec: &FixedSpec,
    method: Method,
    coef: &[Option<([i64; 5], i32)>; 3],
) -> Result<(), String> {
    let rho = rho3();
    let design = FirDesign::new(spec, method, 1, PERIOD, &rho).unwrap();
    let mut emu = FirEmulator::new(design, spec, 3, 1).unwrap();
    let frac = spec.formats.sample_frac_bits;
    let f_pos = coef[0].unwrap().1;
    let a = Arith {
        saturate: spec.overflow == anticipator::hardware::dsp::Overflow::Saturate,
        round: spec.rounding == anticipator::hardware::dsp::Rounding::RoundHalfUp,
    };
    let mut clamped = 0u64;
    for (n, w) in windows(&rho, frac).iter().enumerate() {
        let step = emu.run(w).unwrap();
        let mut t = Tally::default();
        for (i, wi) in w.iter().enumerate() {
            let s = shift_for(rho.0[i].position, frac, f_pos);
            let want = integer_dof(wi, s, coef, &a, &mut t);
            if step.outputs[i] != want {
                return Err(format!(
                    "{} window {n} DOF {i}: emulator {:?}, integers {want:?}",
                    method.name(),
                    step.outputs[i]
                ));
            }
        }
        let got = Tally {
            saturations: step.counters.iter().map(|c| c.saturations).sum(),
            wraps: step.counters.iter().map(|c| c.wraps).sum(),
        };
        if got != t {
            return Err(format!(
                "{} window {n}: emulator counted {got:?}, integers {t:?}",
                method.name()
            ));
        }
        clamped += t.saturations + t.wraps;
    }
    if clamped == 0 {
        return Err("no window went out of range: the test lost its edge cases".into());
    }
    Ok(())
}

fn coefficients(method: Method) -> [Option<([i64; 5], i32)>; 3] {
    let w = weights(degree(method), 1, PERIOD);
    [quantise(&w[0]), quantise(&w[1]), quantise(&w[2])]
}

fn wrap_variant(name: &str) -> FixedSpec {
    let text = chip_text(name).replace("overflow: Saturate", "overflow: Wrap");
    assert!(text.contains("overflow: Wrap"));
    fixed(&load_chip_text(&text).unwrap())
}

#[test]
fn the_program_gives_the_integer_evaluations_bits_in_both_overflow_modes() {
    for name in ["ti-tms320c25.ron", "ti-tms320c50.ron"] {
        for spec in [fixed(&chip(name)), wrap_variant(name)] {
            for m in METHODS {
                bit_exact(&spec, m, &coefficients(m)).unwrap_or_else(|e| panic!("{name}: {e}"));
            }
        }
    }
}

#[test]
fn a_perturbed_coefficient_breaks_bit_exactness() {
    let spec = fixed(&chip("ti-tms320c25.ron"));
    for m in METHODS {
        for q in 0..3 {
            let mut c = coefficients(m);
            let Some((taps, _)) = c[q].as_mut() else {
                continue;
            };
            taps[2] += 1;
            assert!(
                bit_exact(&spec, m, &c).is_err(),
                "{} quantity {q}: one LSB more on c_3 went unnoticed",
                m.name()
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Against the f64 least-squares predictor.

/// The documented error bound of the position (mm) on a window whose
/// differences stay in format: the samples' rounding through all six
/// weights, the differences' rounding, the coefficients' rounding and the
/// final rounding to the sample LSB.
fn position_bound(method: Method, window: &[f64; 6], rho: f64, frac: u32) -> f64 {
    let w = weights(degree(method), 1, PERIOD);
    let (_, f) = quantise(&w[0]).unwrap();
    let s = shift_for(rho, frac, f) as i32;
    let lsb = 2f64.powi(-(frac as i32));
    let sum_all: f64 = w[0].iter().map(|v| v.abs()).sum();
    let sum_tail: f64 = w[0][1..].iter().map(|v| v.abs()).sum();
    let max_e = (1..6)
        .map(|k| (window[k] - window[0]).abs())
        .fold(0.0, f64::max);
    let samples = 0.5 * lsb * sum_all;
    let diffs = sum_tail * 0.5 * 2f64.powi(s) * lsb;
    let coefs = 5.0 * 2f64.powi(-f - 1) * (max_e + 2f64.powi(s) * lsb);
    samples + diffs + coefs + 0.5 * lsb
}

/// `Err` unless the DSP's position is within the bound of `reference`'s.
fn within_bound(
    fir: &mut FirDsp,
    reference: &LeastSquares,
    method: Method,
    path: &dyn Fn(f64) -> f64,
    rho: f64,
) -> Result<f64, String> {
    let mut window = Window::new(ObjectKind::Planar);
    let mut worst = 0.0f64;
    for k in 0..200 {
        let t = k as f64 * PERIOD;
        let v = path(t);
        window.push(&[v, 0.5 * v, -v]).unwrap();
        if !window.is_full() {
            continue;
        }
        let (mut got, mut want) = (Prediction::new(3), Prediction::new(3));
        fir.predict(&window, &mut got).unwrap();
        reference.predict(&window, &mut want).unwrap();
        for i in 0..3 {
            let bound = position_bound(method, window.history(i), rho, 12);
            let d = (got.position[i] - want.position[i]).abs();
            if d > bound {
                return Err(format!(
                    "{} at t = {t:.2} DOF {i}: {} vs {} (f64), {d:e} mm > bound {bound:e} mm",
                    method.name(),
                    got.position[i],
                    want.position[i]
                ));
            }
            worst = worst.max(d / bound);
        }
    }
    Ok(worst)
}

/// A cubic in time (mm): 40 mm/period at most over the 4 s.
fn cubic_path(t: f64) -> f64 {
    300.0 + 1500.0 * t - 400.0 * t * t + 30.0 * t * t * t
}

#[test]
fn the_fixed_point_prediction_is_within_the_formats_bound_of_the_f64_fit() {
    let c25 = chip("ti-tms320c25.ron");
    let spec = fixed(&c25);
    let rho = 22.5;
    let table = RhoTable::uniform(3, Rho::uniform(rho));
    for m in METHODS {
        let mut fir = FirDsp::new(&spec, &c25, None, m, 1, PERIOD, &table).unwrap();
        let degree = match m {
            Method::LsLine => FitDegree::Line,
            Method::LsQuadratic => FitDegree::Quadratic,
            _ => FitDegree::Cubic,
        };
        let reference = LeastSquares::new(degree, ObjectKind::Planar.into(), PERIOD, 1).unwrap();
        let worst = within_bound(&mut fir, &reference, m, &cubic_path, rho).unwrap();
        assert!(worst > 0.0, "{}: the DSP gave the f64 bits", m.name());
        // No saturation or wrap on a path that stays in the format.
        assert!(fir.counters().total().is_clean(), "{:?}", fir.counters());
        // The cubic fit is exact on the cubic path: the DSP is within its
        // bound of the path itself one period ahead.
        if m == Method::LsCubic {
            let mut window = Window::new(ObjectKind::Planar);
            for k in 0..6 {
                let v = cubic_path(k as f64 * PERIOD);
                window.push(&[v, 0.5 * v, -v]).unwrap();
            }
            let mut got = Prediction::new(3);
            fir.predict(&window, &mut got).unwrap();
            let truth = cubic_path(6.0 * PERIOD);
            let bound = position_bound(m, window.history(0), rho, 12);
            assert!((got.position[0] - truth).abs() <= bound);
        }
    }
}

#[test]
fn a_different_fit_breaks_the_bound() {
    // The comparator's broken case: the DSP's ls-cubic held against the
    // f64 ls-line on the same curved path is far outside the bound.
    let c25 = chip("ti-tms320c25.ron");
    let spec = fixed(&c25);
    let table = RhoTable::uniform(3, Rho::uniform(22.5));
    let mut fir = FirDsp::new(&spec, &c25, None, Method::LsCubic, 1, PERIOD, &table).unwrap();
    let line = LeastSquares::new(FitDegree::Line, ObjectKind::Planar.into(), PERIOD, 1).unwrap();
    assert!(within_bound(&mut fir, &line, Method::LsCubic, &cubic_path, 22.5).is_err());
}

// ---------------------------------------------------------------------------
// Cycles by hand.

/// Cycles of one step on `spec` for a planar object whose DOFs have the
/// difference shifts `shifts`, with no difference clamped, counted from the
/// chip file's table for the sequence of docs/real-data.md.
fn hand_cycles(spec: &FixedSpec, shifts: &[u32], f: [Option<i32>; 3]) -> u64 {
    let c = &spec.cycles;
    let (basic, li, branch) = (c.basic as u64, c.long_immediate as u64, c.branch as u64);
    let round = spec.rounding == anticipator::hardware::dsp::Rounding::RoundHalfUp;
    let saturate = spec.overflow == anticipator::hardware::dsp::Overflow::Saturate;
    let shift = |n: u64| {
        if n == 0 {
            0
        } else {
            (round as u64) * basic + basic + n * basic
        }
    };
    let mac5 = c.mac_first as u64 + 4 * c.mac_repeat as u64;
    let mut total = 0;
    for &s in shifts {
        total += basic; // LDPK
        for _ in 0..5 {
            total += 4 * basic + shift(s as u64);
            total += if saturate {
                4 * basic + branch // SACL, ADD, SACH, LAC, BZ (taken)
            } else {
                basic // SACL
            };
        }
        for (q, f) in f.iter().enumerate() {
            let Some(f) = f else { continue };
            // LRLK, ZAC, MPYK, RPTK, the five MACs, APAC, SACH, SACL.
            total += li + 3 * basic + mac5 + basic + 2 * basic;
            if q == 0 {
                total += shift((*f - s as i32) as u64) + 2 * basic; // ADDH, ADDS
            }
        }
    }
    total + basic // IDLE
}

fn planar_window(path: &dyn Fn(f64) -> f64) -> Window {
    let mut w = Window::new(ObjectKind::Planar);
    for k in 0..6 {
        let v = path(k as f64 * PERIOD);
        w.push(&[v, 0.5 * v, -v]).unwrap();
    }
    w
}

#[test]
fn the_cycles_are_the_chip_tables_count_of_the_sequence() {
    // Three shifts (5, 10, 6), every difference in its format.
    let rho = RhoTable(vec![
        Rho::uniform(22.5),
        Rho::uniform(700.0),
        Rho::uniform(40.0),
    ]);
    for name in ["ti-tms320c25.ron", "ti-tms320c50.ron"] {
        let c = chip(name);
        for spec in [fixed(&c), wrap_variant(name)] {
            for m in METHODS {
                let coef = coefficients(m);
                let f = [
                    coef[0].map(|c| c.1),
                    coef[1].map(|c| c.1),
                    coef[2].map(|c| c.1),
                ];
                let shifts: Vec<u32> = rho
                    .0
                    .iter()
                    .map(|r| shift_for(r.position, 12, f[0].unwrap()))
                    .collect();
                let mut fir = FirDsp::new(&spec, &c, None, m, 1, PERIOD, &rho).unwrap();
                let mut out = Prediction::new(3);
                let cost = fir.predict(&planar_window(&cubic_path), &mut out).unwrap();
                assert!(fir.counters().total().is_clean(), "{name} {}", m.name());
                assert_eq!(shifts, [5, 10, 6]);
                let want = hand_cycles(&spec, &shifts, f);
                assert_eq!(cost.cycles(), want, "{name} {}", m.name());
                let seconds = want as f64 * spec.cycle_ns * 1e-9;
                assert!((cost.seconds() - seconds).abs() < 1e-15);
                // The broken case: counting the repeated MACs at the cost of
                // the first one gives another number.
                let mut wrong = spec.clone();
                wrong.cycles.mac_repeat = wrong.cycles.mac_first;
                assert_ne!(cost.cycles(), hand_cycles(&wrong, &shifts, f));
            }
        }
    }
}

#[test]
fn a_clamped_difference_costs_the_saturation_branch() {
    // One DOF whose oldest sample is far out: d_5 clamps (positive), the
    // program takes BZ (not), BLZ (not), LAC, B, SACL, LAC, ADDK, SACL.
    let c25 = chip("ti-tms320c25.ron");
    let spec = fixed(&c25);
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    let mut fir = FirDsp::new(&spec, &c25, None, Method::LsCubic, 1, PERIOD, &rho).unwrap();
    let mut out = Prediction::new(3);
    let clean = fir.predict(&planar_window(&cubic_path), &mut out).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    for k in 0..6 {
        let v = cubic_path(k as f64 * PERIOD);
        let x = if k == 0 { v + 5000.0 } else { v };
        w.push(&[x, 0.5 * v, -v]).unwrap();
    }
    fir.reset_counters();
    let clamped = fir.predict(&w, &mut out).unwrap();
    assert_eq!(fir.counters().stages["differences"].saturations, 1);
    let c = &spec.cycles;
    let extra = 2 * c.branch as u64 + 5 * c.basic as u64;
    assert_eq!(clamped.cycles(), clean.cycles() + extra);
}

// ---------------------------------------------------------------------------
// Memory.

#[test]
fn a_program_that_does_not_fit_is_refused_with_the_field_named() {
    let c25 = chip_text("ti-tms320c25.ron");
    // Only B2 (32 words): room for one DOF block of the three.
    let only_b2 = c25
        .replace("(name: \"B0 (CNFD)\", start: 0x0200, words: 256),", "")
        .replace("(name: \"B1\", start: 0x0300, words: 256),", "");
    assert_ne!(only_b2, c25);
    let chip = load_chip_text(&only_b2).unwrap();
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    let e = FirDsp::new(&fixed(&chip), &chip, None, Method::LsCubic, 1, PERIOD, &rho)
        .err()
        .expect("three DOF blocks do not fit in B2")
        .to_string();
    for s in ["96 data words", "dsp.memory.map", "B2", "does not fit"] {
        assert!(e.contains(s), "{s:?} in {e}");
    }
    // Program memory: 40 words hold the 32 vector words and not the rest.
    let small = c25.replace("program_words: 4096", "program_words: 40");
    let chip = load_chip_text(&small).unwrap();
    let e = FirDsp::new(&fixed(&chip), &chip, None, Method::LsLine, 1, PERIOD, &rho)
        .err()
        .expect("the program does not fit 40 words")
        .to_string();
    for s in [
        "program words",
        "dsp.memory.program_words is 40",
        "does not fit",
    ] {
        assert!(e.contains(s), "{s:?} in {e}");
    }
    // The shipped C25 holds a spatial object: six blocks in B0.
    let c = chip_shipped();
    let six = RhoTable::uniform(6, Rho::uniform(22.5));
    let fir = FirDsp::new(&fixed(&c), &c, None, Method::LsCubic, 1, PERIOD, &six).unwrap();
    let p = fir.emulator().program(0).unwrap();
    assert_eq!(p.data_words, 6 * 32);
    assert!(p.blocks.iter().all(|&(_, a)| (0x200..0x400).contains(&a)));
    assert!(p.vector_words + p.table_words + p.code_words <= 4096);
}

fn chip_shipped() -> ChipFile {
    chip("ti-tms320c25.ron")
}

#[test]
fn only_the_least_squares_methods_compile() {
    let c = chip_shipped();
    let rho = RhoTable::uniform(3, Rho::uniform(22.5));
    let e = FirDsp::new(&fixed(&c), &c, None, Method::KalmanCv, 1, PERIOD, &rho)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("kalman-cv") && e.contains("ls-cubic"), "{e}");
}

// ---------------------------------------------------------------------------
// The harness rows.

#[test]
fn report_input_shows_the_fir_rows_beside_the_f64_fits() {
    let dir = temp_dir();
    let text = std::fs::read_to_string(root().join("tests/data/hawkeye-ball-1.csv")).unwrap();
    let slice: Vec<&str> = text.lines().take(401).collect();
    let input = write(&dir, "slice.csv", &(slice.join("\n") + "\n"));
    let r = anticipator::net::default_model().unwrap().0.rho;
    let config = MeasuredConfig {
        input: input.clone(),
        jitter_tolerance: 0.01,
        time_unit: None,
        strict: false,
        rho: RhoSpec::Auto(Rho::uniform(r)),
        chips: vec![
            root().join("chips/ti-tms320c25.ron"),
            root().join("chips/ti-tms320c50.ron"),
            root().join("chips/ti-tms320c30.ron"),
        ],
        loaded_chips: vec![],
        network: anticipator::net::default_model().unwrap().1,
        vision_latency: 0.0,
        seed: 1,
        chips_sampled: 1,
        fit: anticipator::harness::fit::FitSpec::none(),
    };
    let report = run_measured(&config).unwrap();
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    for part in ["TI TMS320C25", "TI TMS320C50"] {
        for m in METHODS {
            let name = format!("{part} {}", m.name());
            let row = report
                .implementations
                .iter()
                .find(|r| r.name == name)
                .unwrap_or_else(|| panic!("no {name} row"));
            assert_eq!(row.method, m.name());
            assert_eq!(row.kind.0, "dsp");
            assert!(row.latency.modelled && row.latency.cycles > 0.0);
            assert!(row.host_operations.is_none());
            let f64_row = report
                .implementations
                .iter()
                .find(|r| r.method == m.name() && r.chip_file.is_none())
                .unwrap();
            let (a, b) = (
                row.error_vs_next.as_ref().unwrap().position_rms_mm,
                f64_row.error_vs_next.as_ref().unwrap().position_rms_mm,
            );
            assert!(
                (a - b).abs() < 0.01 * b,
                "{name}: {a} mm against the f64 fit's {b} mm"
            );
            assert_eq!(
                row.error_vs_next.as_ref().unwrap().steps,
                f64_row.error_vs_next.as_ref().unwrap().steps
            );
            assert!(row.error_at_use.position_rms_mm > 0.0);
        }
    }
    // The float C30 runs no FIR program.
    assert!(
        !report
            .implementations
            .iter()
            .any(|r| r.name.starts_with("TI TMS320C30 ls-"))
    );
    // The C50 (50 ns) is twice as fast as the C25 (100 ns) on the same code.
    let lat = |n: &str| {
        report
            .implementations
            .iter()
            .find(|r| r.name == n)
            .unwrap()
            .latency
            .seconds
    };
    let ratio = lat("TI TMS320C25 ls-cubic") / lat("TI TMS320C50 ls-cubic");
    assert!((ratio - 2.0).abs() < 1e-9, "{ratio}");
}
