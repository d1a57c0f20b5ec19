//! The float DSP models (TMS320C30/C40, Motorola DSP96002): the table
//! sigmoid against an independent computation and the f64 sigmoid, unit
//! cycles counted from the chip files' instruction sequences, the
//! position loss of the table and of the exact evaluation, and bad input.

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::float::{FloatSigmoidTable, Times};
use anticipator::hardware::dsp::{DspSpec, FloatSpec};
use anticipator::hardware::{Deployment, Implementation, build};
use anticipator::net::{Network, default_model};
use anticipator::predict::{FloatPredictor, ObjectKind, Prediction, Rho, RhoTable, Window};

use crate::common::{chip_text, load_chip_text, run_cli, stdout};

const FLOAT_CHIPS: [&str; 3] = [
    "ti-tms320c30.ron",
    "ti-tms320c40.ron",
    "motorola-dsp96002.ron",
];
const PERIOD: f64 = 0.04;
const RADIUS: f64 = 100.0;

fn chip_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("chips")
        .join(name)
}

fn float_spec(chip: &ChipFile) -> FloatSpec {
    match &chip.part {
        Part::Dsp(DspSpec::Float(s)) => s.clone(),
        _ => panic!("not a float DSP"),
    }
}

fn circle(k: usize) -> [f64; 3] {
    let t = k as f64 * PERIOD;
    let w = std::f64::consts::TAU / 4.0;
    [RADIUS * (w * t).cos(), RADIUS * (w * t).sin(), 45.0 * t]
}

fn circle_rho() -> RhoTable {
    let d_xy = RADIUS * std::f64::consts::TAU / 4.0 * PERIOD;
    let r = |d: f64| Rho::uniform(22.5 * d / 18.0);
    RhoTable(vec![r(d_xy), r(d_xy), r(45.0 * PERIOD)])
}

fn deployment(network: Network) -> Deployment {
    Deployment {
        network,
        kind: ObjectKind::Planar,
        period: PERIOD,
        rho: circle_rho(),
        seed: 1,
    }
}

/// Position RMS loss (% of the 200 mm range) against the f64 predictor over
/// a circle, and the per-stage cycles of the last step.
fn loss(imp: &mut dyn Implementation, network: &Network, steps: usize) -> (f64, Vec<u64>) {
    let reference = FloatPredictor::new(network.clone(), circle_rho(), PERIOD).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    let (mut sum2, mut n, mut stages) = (0.0, 0usize, Vec::new());
    for k in 0..steps {
        w.push(&circle(k)).unwrap();
        if !w.is_full() {
            continue;
        }
        let (mut a, mut b) = (Prediction::new(3), Prediction::new(3));
        reference.predict(&w, &mut a).unwrap();
        let cost = imp.predict(&w, &mut b).unwrap();
        stages = cost.stages.iter().map(|s| s.cycles).collect();
        for i in 0..2 {
            let e = (a.position[i] - b.position[i]) / (2.0 * RADIUS) * 100.0;
            sum2 += e * e;
            n += 1;
        }
    }
    ((sum2 / n as f64).sqrt(), stages)
}

/// The table sigmoid written out from docs/float-dsp.md alone: nodes
/// `tanh(x_k / 2)` (libm, not the crate's sigmoid) rounded to f32, a guard
/// word, index `floor(min(|s| inv_h, N - 1))`, linear interpolation in f32.
fn table_sigmoid_from_docs(entries: usize, range: f64, s: f32) -> f32 {
    let h = range / (entries - 1) as f64;
    let node = |k: usize| ((k.min(entries - 1) as f64 * h) * 0.5).tanh() as f32;
    let inv_h = ((entries - 1) as f64 / range) as f32;
    let t = (s.abs() * inv_h).min((entries - 1) as f32);
    let k = t.floor() as usize;
    let u = t - k as f32;
    let (a, b) = (node(k), node(k + 1));
    let y = a + u * (b - a);
    if s < 0.0 { -y } else { y }
}

fn inputs() -> impl Iterator<Item = f32> {
    (0..=40_000).map(|i| -20.0 + i as f32 * 0.001)
}

#[test]
fn the_table_sigmoid_is_the_documented_computation() {
    for f in ["ti-tms320c30.ron", "ti-tms320c40.ron"] {
        let chip = ChipFile::load(&chip_path(f)).unwrap().chip;
        let spec = float_spec(&chip);
        let t = spec.float_cycles.sigmoid_table.as_ref().expect("a table");
        let (n, r) = (t.entries as usize, t.range);
        let mut worst: f32 = 0.0;
        for s in inputs() {
            let d = (t.eval(s) - table_sigmoid_from_docs(n, r, s)).abs();
            worst = worst.max(d);
        }
        // libm's tanh and the crate's sigmoid may round a node differently
        // by one f64 ulp, rarely a f32 ulp: within 2^-23 of each other.
        assert!(worst <= 2f32.powi(-23), "{f}: {worst:e}");
        // Sharp: a table with one node fewer is another function.
        let other = FloatSigmoidTable::new(t.entries - 1, t.range, t.sequence.clone());
        let off = inputs()
            .map(|s| (other.eval(s) - table_sigmoid_from_docs(n, r, s)).abs())
            .fold(0.0f32, f32::max);
        assert!(off > 4.0 * 2f32.powi(-23), "{off:e}");
    }
}

#[test]
fn the_table_sigmoid_is_within_its_documented_error_of_the_f64_sigmoid() {
    let chip = ChipFile::load(&chip_path("ti-tms320c30.ron")).unwrap().chip;
    let t = float_spec(&chip).float_cycles.sigmoid_table.unwrap();
    // Interpolation h^2/8 max|f''| with max|f''| = 0.19245 (tanh(x/2) at
    // x = 1.317), saturation 1 - tanh(range / 2), plus f32 rounding.
    let h = t.range / (t.entries - 1) as f64;
    let interpolation = h * h / 8.0 * 0.19245;
    let saturation = 1.0 - (t.range / 2.0).tanh();
    let bound = interpolation.max(saturation) + 2.0 * 2f64.powi(-24);
    let (worst, at) = t.max_error(20.0, 200_000);
    eprintln!(
        "table {} x {}: max |error| {worst:.3e} at {at:.4} (bound {bound:.3e})",
        t.entries, t.range
    );
    assert!(worst <= bound, "{worst:e} > {bound:e}");
    // It is a table: far from the exact binary32 sigmoid's few ulps.
    assert!(worst > 1e-6, "{worst:e}");
}

/// Cycles of one unit of `n` inputs counted from the chip file's list.
fn unit_from_list(spec: &FloatSpec, n: u64) -> u64 {
    let c = &spec.float_cycles;
    let mut total = 0;
    for i in &c.unit_sequence {
        let times = match i.times {
            Times::Once => 1,
            Times::PerInput => n,
            Times::InputsMinusOne => n - 1,
        };
        total += i.cycles as u64 * times;
    }
    let sigmoid = match &c.sigmoid_table {
        Some(t) => t.sequence.iter().map(|i| i.cycles as u64).sum(),
        None => c.sigmoid as u64,
    };
    total + sigmoid
}

#[test]
fn layer_cycles_are_counted_from_the_instruction_sequences() {
    let (_, network) = default_model().unwrap();
    for f in FLOAT_CHIPS {
        let chip = ChipFile::load(&chip_path(f)).unwrap().chip;
        let spec = float_spec(&chip);
        assert!(!spec.float_cycles.unit_sequence.is_empty(), "{f}");
        let mut imp = build(&chip, None, &deployment(network.clone())).unwrap();
        let (rms, stages) = loss(imp.as_mut(), &network, 40);
        // Planar: 9 modules on one DSP; 3-20-20-1.
        let modules = 9;
        assert_eq!(stages[1], modules * 20 * unit_from_list(&spec, 3), "{f}");
        assert_eq!(stages[2], modules * 20 * unit_from_list(&spec, 20), "{f}");
        assert_eq!(stages[3], modules * unit_from_list(&spec, 20), "{f}");
        let total: u64 = stages.iter().sum();
        eprintln!(
            "{f}: {total} cycles = {:.1} us per planar step, position RMS {rms:.2e} %",
            total as f64 * spec.cycle_ns * 1e-3
        );
    }
}

#[test]
fn table_and_exact_sigmoid_position_losses_are_within_the_float_tolerance() {
    let (_, network) = default_model().unwrap();
    for f in ["ti-tms320c30.ron", "ti-tms320c40.ron"] {
        let text = chip_text(f);
        let table_chip = load_chip_text(&text).unwrap();
        let start = text.find("            sigmoid_table: Some((").unwrap();
        let end = text[start..].find("            )),\n").unwrap() + start + 16;
        let exact_chip = load_chip_text(&format!("{}{}", &text[..start], &text[end..])).unwrap();
        assert!(float_spec(&exact_chip).float_cycles.sigmoid_table.is_none());
        let mut table = build(&table_chip, None, &deployment(network.clone())).unwrap();
        let mut exact = build(&exact_chip, None, &deployment(network.clone())).unwrap();
        let (lt, ct) = loss(table.as_mut(), &network, 400);
        let (le, ce) = loss(exact.as_mut(), &network, 400);
        let (st, se): (u64, u64) = (ct.iter().sum(), ce.iter().sum());
        eprintln!("{f}: table RMS {lt:.3e} % ({st} cycles), exact RMS {le:.3e} % ({se} cycles)");
        let tol = table.info().tolerance.position_rms_pct;
        assert!(lt <= tol && le <= tol, "{f}: {lt} {le}");
        // The choice is real: other outputs, fewer cycles.
        assert!(lt != le, "{f}");
        let spec = float_spec(&table_chip);
        let t = spec.float_cycles.sigmoid_table.as_ref().unwrap();
        let saved: u64 = t.sequence.iter().map(|i| i.cycles as u64).sum::<u64>();
        let units = 9 * (20 + 20 + 1);
        assert_eq!(se - st, units * (spec.float_cycles.sigmoid as u64 - saved));
    }
}

#[test]
fn a_unit_sequence_that_disagrees_with_its_overhead_is_refused() {
    let text = chip_text("ti-tms320c30.ron");
    let e = load_chip_text(&text.replacen("unit_overhead: 7,", "unit_overhead: 4,", 1))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("dsp.float_cycles.unit_overhead") && e.contains("7"),
        "{e}"
    );
    let e = load_chip_text(&text.replacen(
        "(asm: \"RPTS n-2\", cycles: 4),",
        "(asm: \"RPTS n-2\", cycles: 4, times: PerInput),",
        1,
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("dsp.float_cycles.mac"), "{e}");
    // The shipped file as it is: accepted.
    load_chip_text(&text).unwrap();
}

#[test]
fn bad_table_fields_are_refused_by_name() {
    let text = chip_text("ti-tms320c40.ron");
    for (from, to, field) in [
        ("entries: 1024,", "entries: 1,", "sigmoid_table.entries"),
        ("range: 13.0,", "range: 0.0,", "sigmoid_table.range"),
        (
            "(asm: \"ABSF R2, R1\", cycles: 1),",
            "(asm: \"ABSF R2, R1\", cycles: 1, times: PerInput),",
            "sigmoid_table.sequence[0].times",
        ),
    ] {
        let e = load_chip_text(&text.replacen(from, to, 1))
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{to}: {e}");
    }
    // A number of the sequence without a source: refused, naming its path.
    let e = load_chip_text(&text.replacen("\"dsp.float_cycles.unit_sequence[2]\"", "\"x\"", 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("dsp.float_cycles.unit_sequence[2]"), "{e}");
}

#[test]
fn a_table_too_large_for_the_data_memory_is_refused() {
    let (_, network) = default_model().unwrap();
    let text = chip_text("ti-tms320c30.ron").replacen("entries: 1024,", "entries: 1500,", 1);
    let chip = load_chip_text(&text).unwrap();
    let e = build(&chip, None, &deployment(network))
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains("sigmoid table 1501") && e.contains("data_words"),
        "{e}"
    );
}

#[test]
fn the_dsp96002_loads_with_its_sources_and_is_in_the_report() {
    let loaded = ChipFile::load(&chip_path("motorola-dsp96002.ron")).unwrap();
    let spec = float_spec(&loaded.chip);
    // DSP96002UM section 1: two 512-word data RAMs; 40 MHz / 2 clocks.
    assert_eq!(spec.data_words, 1024);
    assert_eq!(spec.cycle_ns, 2.0 / 40e6 * 1e9);
    assert!(
        loaded
            .chip
            .has_source("dsp.float_cycles.unit_sequence[4].cycles")
    );
    let out = run_cli(&["report", "--no-cubic", "--chips", "chips"]);
    assert!(out.status.success(), "{out:?}");
    let text = stdout(&out);
    assert!(text.contains("Motorola DSP96002"), "{text}");
    assert!(
        text.contains("TI TMS320C30") && text.contains("TI TMS320C40"),
        "{text}"
    );
}

/// docs/float-dsp.md's own studies, recomputed (issue 29: the model docs'
/// numbers come from the binary): the bound's constants from calculus, the
/// table's error scanned here against libm's `tanh`, the losses on the
/// 400-step circle above, the data words from the refusal of a file too
/// small, the unit costs from the chip files' sequences.
#[test]
fn the_studies_docs_float_dsp_md_quotes_are_what_this_file_measures() {
    use crate::common::{check_page, commas, quote};
    let (_, network) = default_model().unwrap();
    let c30 = ChipFile::load(&chip_path("ti-tms320c30.ron")).unwrap().chip;
    let t = float_spec(&c30).float_cycles.sigmoid_table.unwrap();
    // f = tanh(x/2): |f''| = t (1 - t^2) / 2 with t = tanh(x/2), largest at
    // t = 1/sqrt(3): 1 / (3 sqrt 3) at x = 2 atanh(1/sqrt 3).
    let peak = 1.0 / (3.0 * 3f64.sqrt());
    let at_peak = 2.0 * (1.0 / 3f64.sqrt()).atanh();
    let h = t.range / (t.entries - 1) as f64;
    let interpolation = h * h / 8.0 * peak;
    let saturation = 1.0 - (t.range / 2.0).tanh();
    // The table's largest error against the f64 sigmoid, and where.
    let (mut worst, mut worst_at) = (0.0f64, 0.0f32);
    for i in 0..=400_000 {
        let s = -20.0 + i as f32 * 1e-4;
        let e = (f64::from(t.eval(s)) - (f64::from(s) / 2.0).tanh()).abs();
        if e > worst {
            (worst, worst_at) = (e, s);
        }
    }
    assert!(f64::from(worst_at.abs()) > t.range, "{worst_at}");
    // The losses on the 400-step circle, with the table and without.
    let text = chip_text("ti-tms320c30.ron");
    let start = text.find("            sigmoid_table: Some((").unwrap();
    let end = text[start..].find("            )),\n").unwrap() + start + 16;
    let exact_text = format!("{}{}", &text[..start], &text[end..]);
    let loss_of = |text: &str| {
        let chip = load_chip_text(text).unwrap();
        let mut imp = build(&chip, None, &deployment(network.clone())).unwrap();
        let tol = imp.info().tolerance.position_rms_pct;
        (loss(imp.as_mut(), &network, 400).0, tol)
    };
    let (table_loss, tolerance) = loss_of(&text);
    let (c30_exact, _) = loss_of(&exact_text);
    let c40 = chip_text("ti-tms320c40.ron");
    let start = c40.find("            sigmoid_table: Some((").unwrap();
    let end = c40[start..].find("            )),\n").unwrap() + start + 16;
    let (c40_exact, _) = loss_of(&format!("{}{}", &c40[..start], &c40[end..]));
    // The data words a planar deployment needs: the refusal of a file
    // with too few names each part.
    let small = text.replacen("data_words: 2048", "data_words: 1000", 1);
    let chip = load_chip_text(&small).unwrap();
    let e = build(&chip, None, &deployment(network.clone()))
        .err()
        .expect("refused")
        .to_string();
    let needs = &e[e.find("data words (").expect(&e) + "data words (".len()..];
    let needs = &needs[..needs.find(')').unwrap()];
    let table_words = needs.rsplit(' ').next().unwrap();
    let rest = needs[..needs.rfind(", sigmoid table").unwrap()].to_string();
    let rest_words: u64 = rest
        .split(", ")
        .map(|p| p.rsplit(' ').next().unwrap().parse::<u64>().unwrap())
        .sum();
    let weights = rest.split(", ").next().unwrap().rsplit(' ').next().unwrap();
    let m96 = float_spec(
        &ChipFile::load(&chip_path("motorola-dsp96002.ron"))
            .unwrap()
            .chip,
    );
    assert!(rest_words + t.entries as u64 + 1 > m96.data_words as u64);
    // A unit's cost beside its sigmoid, from each file's sequence.
    let spec = |f: &str| float_spec(&ChipFile::load(&chip_path(f)).unwrap().chip);
    let base = |s: &FloatSpec| {
        let mut s = s.clone();
        s.float_cycles.sigmoid_table = None;
        s.float_cycles.sigmoid = 0;
        let per_unit = unit_from_list(&s, 3) - 3;
        assert_eq!(unit_from_list(&s, 20) - 20, per_unit, "one cycle per input");
        per_unit
    };
    let (s30, s40) = (spec("ti-tms320c30.ron"), spec("ti-tms320c40.ron"));
    let cycles_of = |s: &FloatSpec, asm: &str| {
        s.float_cycles
            .unit_sequence
            .iter()
            .find(|i| i.asm.starts_with(asm))
            .unwrap_or_else(|| panic!("no {asm}"))
            .cycles
    };
    let quotes = vec![
        quote(
            "`max|f''| = ",
            &[format!(
                "{peak:.5}` for `f(x) = tanh(x/2)`, at `x = {at_peak:.3}`"
            )],
        ),
        quote(
            "balances the two: interpolation ",
            &[format!("{interpolation:.1e}, saturation {saturation:.1e}.")],
        ),
        quote(
            "RAM blocks beside the weights (",
            &[format!(
                "{table_words} + {rest_words} words for a planar deployment: {rest};"
            )],
        ),
        quote(
            "The DSP96002's ",
            &[format!(
                "{} data words (512 X + 512 Y) leave no room for it beside the {weights} weights",
                m96.data_words
            )],
        ),
        quote(
            "| table, N = 1024, R = 13 (C30, C40) | ",
            &[format!(
                "{worst:.2e} (at \\|x\\| beyond R) | {table_loss:.2e} % |"
            )],
        ),
        quote(
            &format!(
                "| exact, C30 (sigmoid {} cycles) | a few f32 ulps | ",
                s30.float_cycles.sigmoid
            ),
            &[format!("{c30_exact:.2e} % |")],
        ),
        quote(
            &format!(
                "| exact, C40 (sigmoid {} cycles) | a few f32 ulps | ",
                s40.float_cycles.sigmoid
            ),
            &[format!("{c40_exact:.2e} % |")],
        ),
        quote(
            "Both are far inside the float tolerance (",
            &[format!("{tolerance} % RMS)")],
        ),
        quote(
            "so a unit costs ",
            &[format!(
                "`{} + n` plus the sigmoid. The table sigmoid:",
                base(&s30)
            )],
        ),
        quote(
            "(table: ",
            &[format!(
                "{} instructions below; exact: {} C30, {} C40) | once | {} |",
                t.sequence.len(),
                s30.float_cycles.sigmoid,
                s40.float_cycles.sigmoid,
                t.sequence.iter().map(|i| i.cycles).sum::<u32>()
            )],
        ),
        quote(
            "`CMPF 0.0, R2`, `LDFGE`, `LDFLT`: ",
            &[format!(
                "{} single-cycle instructions.",
                commas(t.sequence.len() as u64)
            )],
        ),
        quote(
            "`move d0.s,y:(r3)+` (1): ",
            &[format!("`{} + n` plus the sigmoid.", base(&m96))],
        ),
        quote(
            "the sigmoid (",
            &[format!("{}, Derived", m96.float_cycles.sigmoid)],
        ),
        quote(
            "The Assumed cycle counts (RPTS ",
            &[format!(
                "{}, REP {}, `FIX`/`FLOAT`/ conditional loads 1, module overheads {})",
                cycles_of(&s30, "RPTS"),
                cycles_of(&m96, "rep"),
                s30.float_cycles.module_overhead
            )],
        ),
    ];
    assert_eq!(base(&s30), base(&s40));
    assert!(t.sequence.iter().all(|i| i.cycles == 1));
    assert_eq!(
        s30.float_cycles.module_overhead,
        m96.float_cycles.module_overhead
    );
    check_page(
        "float-dsp.md",
        &quotes,
        &[
            ("4.53e-6 (at", "4.54e-6 (at"),
            ("| 3.46e-6 % | 21,999", "| 3.47e-6 % | 21,999"),
            ("interpolation 3.9e-6", "interpolation 3.8e-6"),
            ("0.19245", "0.19246"),
            ("1025 + 606", "1025 + 651"),
            ("costs `7 + n`", "costs `8 + n`"),
            ("(RPTS 4,", "(RPTS 3,"),
        ],
    );
}
