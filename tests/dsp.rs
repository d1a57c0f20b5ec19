//! Integration tests of the dsp model: chip files, accuracy of the C25
//! deployment against the f64 predictor, bit-exact agreement of the
//! instruction-level model with the direct evaluator, known answers of the
//! instructions, bad input, and the golden vectors.

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::core::{Addr, Core, CycleTable, OnChip, Op};
use anticipator::hardware::dsp::model::Emulator;
use anticipator::hardware::dsp::{DspSpec, FixedPlan, FixedSpec};
use anticipator::hardware::{Deployment, Implementation, build};
use anticipator::net::{Layer, Network, default_model};
use anticipator::predict::{FloatPredictor, ObjectKind, Prediction, Rho, RhoTable, Window};

fn chip_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("chips")
        .join(name)
}

fn load(name: &str) -> ChipFile {
    ChipFile::load(&chip_path(name))
        .expect("chip file loads")
        .chip
}

fn dsp_spec(chip: &ChipFile) -> FixedSpec {
    match &chip.part {
        Part::Dsp(DspSpec::Fixed(s)) => s.clone(),
        _ => panic!("not a fixed-point DSP"),
    }
}

const PERIOD: f64 = 0.04;
const RADIUS: f64 = 100.0;
/// Angular speed of the circle: one turn in 4 s.
const OMEGA: f64 = std::f64::consts::TAU / 4.0;

/// A circle of radius 100 mm (x, y) with theta turning at 45 deg/s.
fn circle(k: usize) -> [f64; 3] {
    let t = k as f64 * PERIOD;
    [
        RADIUS * (OMEGA * t).cos(),
        RADIUS * (OMEGA * t).sin(),
        45.0 * t,
    ]
}

/// rho = 22.5 * max|D1| / 18 per DOF, as the training set's range implies.
fn circle_rho() -> RhoTable {
    let d_xy = RADIUS * OMEGA * PERIOD;
    let d_theta = 45.0 * PERIOD;
    let r = |d: f64| Rho::uniform(22.5 * d / 18.0);
    RhoTable(vec![r(d_xy), r(d_xy), r(d_theta)])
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

struct Accuracy {
    rms_pct: f64,
    max_pct: f64,
    cycles: u64,
    seconds: f64,
}

/// Runs `imp` and the float reference over `steps` samples of the circle;
/// position differences in % of the working range (200 mm for x, y).
fn accuracy(imp: &mut dyn Implementation, network: &Network, steps: usize) -> Accuracy {
    let reference = FloatPredictor::new(network.clone(), circle_rho(), PERIOD).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    let (mut sum2, mut n, mut max, mut cycles, mut seconds) = (0.0, 0usize, 0.0f64, 0, 0.0);
    for k in 0..steps {
        w.push(&circle(k)).unwrap();
        if !w.is_full() {
            continue;
        }
        let mut a = Prediction::new(3);
        let mut b = Prediction::new(3);
        reference.predict(&w, &mut a).unwrap();
        let cost = imp.predict(&w, &mut b).unwrap();
        cycles = cost.cycles();
        if k == steps - 1 {
            for st in &cost.stages {
                eprintln!("  stage {:>14}: {:>6} cycles", st.name, st.cycles);
            }
        }
        seconds = cost.seconds();
        for i in 0..2 {
            let e = (a.position[i] - b.position[i]) / (2.0 * RADIUS) * 100.0;
            sum2 += e * e;
            n += 1;
            max = max.max(e.abs());
        }
    }
    Accuracy {
        rms_pct: (sum2 / n as f64).sqrt(),
        max_pct: max,
        cycles,
        seconds,
    }
}

#[test]
fn every_dsp_chip_file_loads() {
    for f in [
        "ti-tms320c25.ron",
        "ti-tms320c50.ron",
        "ti-tms320c30.ron",
        "ti-tms320c40.ron",
    ] {
        let chip = load(f);
        assert!(matches!(chip.part, Part::Dsp(_)), "{f}");
        let (_, network) = default_model().unwrap();
        let imp = build(&chip, Some(&chip_path(f)), &deployment(network)).unwrap();
        assert_eq!(imp.info().parts, 1, "{f}");
    }
}

#[test]
fn c25_deployment_is_within_a_hundredth_of_a_percent_and_saturates_nowhere() {
    let (_, network) = default_model().unwrap();
    let chip = load("ti-tms320c25.ron");
    let mut imp = build(
        &chip,
        Some(&chip_path("ti-tms320c25.ron")),
        &deployment(network.clone()),
    )
    .unwrap();
    let a = accuracy(imp.as_mut(), &network, 400);
    eprintln!(
        "C25: position RMS {:.6} % max {:.6} % of range; {} cycles = {:.1} us per step",
        a.rms_pct,
        a.max_pct,
        a.cycles,
        a.seconds * 1e6
    );
    assert!(a.rms_pct <= 0.01, "RMS {} %", a.rms_pct);
    assert!(a.rms_pct <= imp.info().tolerance.position_rms_pct);
    assert!(a.max_pct <= imp.info().tolerance.position_max_pct);
    let total = imp.counters().total();
    assert!(total.is_clean(), "{:?}", imp.counters());
    assert_eq!(imp.counters().stages.len(), 5);
    assert!((a.seconds - a.cycles as f64 * 100e-9).abs() < 1e-12);
    eprintln!("{}", imp.info().precision);
    for n in &imp.info().notes {
        eprintln!("note: {n}");
    }
}

#[test]
fn c50_runs_the_same_program_twice_as_fast() {
    let (_, network) = default_model().unwrap();
    let mut a = build(
        &load("ti-tms320c25.ron"),
        None,
        &deployment(network.clone()),
    )
    .unwrap();
    let mut b = build(
        &load("ti-tms320c50.ron"),
        None,
        &deployment(network.clone()),
    )
    .unwrap();
    let ra = accuracy(a.as_mut(), &network, 50);
    let rb = accuracy(b.as_mut(), &network, 50);
    assert_eq!(ra.cycles, rb.cycles);
    assert_eq!(ra.rms_pct, rb.rms_pct);
    assert!((ra.seconds - 2.0 * rb.seconds).abs() < 1e-12);
}

#[test]
fn float_parts_are_close_to_the_reference() {
    let (_, network) = default_model().unwrap();
    for f in ["ti-tms320c30.ron", "ti-tms320c40.ron"] {
        let chip = load(f);
        let mut imp = build(&chip, None, &deployment(network.clone())).unwrap();
        let a = accuracy(imp.as_mut(), &network, 200);
        eprintln!(
            "{f}: RMS {:.7} %, {} cycles, {:.1} us",
            a.rms_pct,
            a.cycles,
            a.seconds * 1e6
        );
        assert!(
            a.rms_pct <= imp.info().tolerance.position_rms_pct,
            "{f}: {}",
            a.rms_pct
        );
        assert!(a.cycles > 0);
    }
}

#[test]
fn emulator_and_direct_evaluator_agree_on_the_default_deployment() {
    let (_, network) = default_model().unwrap();
    let chip = load("ti-tms320c25.ron");
    let spec = dsp_spec(&chip);
    let plan = FixedPlan::new(&spec, "c25", &network, &circle_rho(), 3, PERIOD).unwrap();
    let mut emu = Emulator::new(plan, &spec, 3, 1).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    for k in 0..60 {
        w.push(&circle(k)).unwrap();
        if !w.is_full() {
            continue;
        }
        let mut c = Default::default();
        let s = anticipator::hardware::dsp::model::window_samples(&w, 3, 12, &mut c);
        let a = emu.run(&s).unwrap();
        let b = emu.run_direct(&s).unwrap();
        assert_eq!(a.outputs, b.outputs, "step {k}");
        assert_eq!(a.counters, b.counters, "step {k}");
    }
}

fn chip_text_with(replacements: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(chip_path("ti-tms320c25.ron")).unwrap();
    for (a, b) in replacements {
        assert!(text.contains(a), "{a}");
        text = text.replace(a, b);
    }
    text
}

fn validated(replacements: &[(&str, &str)]) -> anticipator::Result<ChipFile> {
    let text = chip_text_with(replacements);
    let chip = ChipFile::parse(&text, Path::new("test.ron"))?;
    chip.validate("test.ron")?;
    Ok(chip)
}

#[test]
fn bad_chip_files_are_refused_with_their_field_path() {
    for (from, to, field) in [
        ("word_bits: 16", "word_bits: 24", "dsp.word_bits"),
        (
            "accumulator_bits: 32",
            "accumulator_bits: 0",
            "dsp.accumulator_bits",
        ),
        (
            "accumulator_bits: 32",
            "accumulator_bits: 65",
            "dsp.accumulator_bits",
        ),
        (
            "accumulator_bits: 32",
            "accumulator_bits: 40",
            "dsp.accumulator_bits",
        ),
        ("cycle_ns: 100.0", "cycle_ns: 0.0", "dsp.cycle_ns"),
        ("entries: 256", "entries: 200", "dsp.sigmoid.entries"),
        (
            "input_frac_bits: 14",
            "input_frac_bits: 16",
            "dsp.formats.input_frac_bits",
        ),
        (
            "product_shifts: [0, 1, 4, -6]",
            "product_shifts: [0, 2]",
            "dsp.product_shifts[1]",
        ),
    ] {
        let e = validated(&[(from, to)]).unwrap_err().to_string();
        assert!(e.contains(field), "{to}: {e}");
    }
}

/// The C25 file with every layer's weights forced to Q15 (which cannot hold
/// the shipped model's weights of about 1.9), saturating them or not.
fn q15_chip(saturate: bool) -> ChipFile {
    let frac = (
        "weight_frac_bits: None",
        "weight_frac_bits: Some([15, 15, 15])",
    );
    let clip = ("saturate_weights: false", "saturate_weights: true");
    let replacements: &[(&str, &str)] = if saturate { &[frac, clip] } else { &[frac] };
    validated(replacements).unwrap()
}

#[test]
fn weights_too_large_for_the_format_are_named_or_saturated_if_asked() {
    let (_, network) = default_model().unwrap();
    let chip = q15_chip(false);
    let e = match build(&chip, None, &deployment(network.clone())) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("Q15 cannot hold weights of 1.8"),
    };
    assert!(
        e.contains("layer 1") && e.contains("over by") && e.contains("weight ["),
        "{e}"
    );
    let chip = q15_chip(true);
    assert!(build(&chip, None, &deployment(network)).is_ok());
}

#[test]
fn weights_clipped_by_saturate_weights_are_counted_in_the_build_notes() {
    // Q15 forced with saturation on: every weight or bias of the shipped
    // model at or past 32767.5 / 32768 cannot be held and is clipped. The
    // count per layer is taken from the model file here, not from the plan.
    let chip = q15_chip(true);
    let (_, network) = default_model().unwrap();
    let limit = 32767.5 / 32768.0;
    let built = build(&chip, None, &deployment(network.clone())).unwrap();
    let notes = &built.info().notes;
    let mut expected_any = false;
    for (k, layer) in network.layers().iter().enumerate() {
        let weights = (0..layer.outputs())
            .flat_map(|i| (0..layer.inputs()).map(move |j| (i, j)))
            .filter(|&(i, j)| layer.weight(i, j).abs() >= limit)
            .count();
        let biases = (0..layer.outputs())
            .filter(|&i| layer.bias(i).abs() >= limit)
            .count();
        for (n, what) in [(weights, "weights"), (biases, "biases")] {
            let note = format!("layer {}: {n} {what} clipped to the 16-bit word", k + 1);
            let found = notes.iter().any(|m| m.starts_with(&note));
            assert_eq!(found, n > 0, "{note:?} in {notes:?}");
            expected_any |= n > 0;
        }
    }
    assert!(
        expected_any,
        "the shipped model has weights past Q15's range"
    );
    // Broken case: without saturation the same formats are refused, so
    // nothing is clipped silently either way.
    let strict = q15_chip(false);
    assert!(build(&strict, None, &deployment(network)).is_err());
}

#[test]
fn a_weight_past_2_pow_53_lsbs_is_refused_even_when_saturating() {
    // Q15 weights (the chip file forces it) with saturation on: a weight
    // of 2^38 is 2^53 LSBs, the last magnitude f64 holds exactly, and is
    // saturated to the word; the next f64 above it is refused (issue 16,
    // the CNU's rule), naming the layer, unit, input and value.
    let chip = q15_chip(true);
    let (_, network) = default_model().unwrap();
    let bound = 2f64.powi(38);
    let past = f64::from_bits(bound.to_bits() + 1);
    assert!(past * 32768.0 > 9_007_199_254_740_992.0);
    let with = |w: f64| {
        let mut n = network.clone();
        n.layers_mut()[1].set_weight(4, 7, w);
        build(&chip, None, &deployment(n))
    };
    for w in [bound, -bound] {
        assert!(with(w).is_ok(), "{w:e} is within 2^53 LSBs: saturated");
    }
    for w in [past, -past, f64::MAX] {
        let e = match with(w) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{w:e} is past 2^53 LSBs: must be refused"),
        };
        assert!(
            e.contains("layers[1].weights[4][7]")
                && e.contains(&format!("{w:e}"))
                && e.contains("2^53"),
            "{e}"
        );
    }
    // The same bound for a bias.
    let mut n = network.clone();
    n.layers_mut()[2].biases_mut()[0] = past;
    let e = match build(&chip, None, &deployment(n)) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a bias past 2^53 LSBs must be refused"),
    };
    assert!(e.contains("layers[2].biases[0]"), "{e}");
}

#[test]
fn a_program_too_large_for_memory_says_what_does_not_fit() {
    let (_, network) = default_model().unwrap();
    for (from, to, what) in [
        (
            "program_words: 4096",
            "program_words: 1000",
            "program words",
        ),
        ("data_words: 544", "data_words: 100", "data words"),
    ] {
        let chip = validated(&[(from, to)]).unwrap();
        let e = match build(&chip, None, &deployment(network.clone())) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{to} should not fit"),
        };
        assert!(e.contains(what) && e.contains("too many"), "{e}");
    }
}

#[test]
fn parallel_dsps_split_the_modules_and_take_the_slowest_time() {
    let (_, network) = default_model().unwrap();
    let one = validated(&[]).unwrap();
    let mut three = one.clone();
    three.parts = anticipator::hardware::chip_file::Parts::Exactly(3);
    let mut a = build(&one, None, &deployment(network.clone())).unwrap();
    let mut b = build(&three, None, &deployment(network.clone())).unwrap();
    assert_eq!(b.info().parts, 3);
    let mut w = Window::new(ObjectKind::Planar);
    for k in 0..6 {
        w.push(&circle(k)).unwrap();
    }
    let (mut pa, mut pb) = (Prediction::new(3), Prediction::new(3));
    let ca = a.predict(&w, &mut pa).unwrap();
    let cb = b.predict(&w, &mut pb).unwrap();
    assert_eq!(pa, pb);
    assert!(
        cb.cycles() * 2 < ca.cycles() && cb.cycles() * 4 > ca.cycles(),
        "{} vs {}",
        cb.cycles(),
        ca.cycles()
    );
}

#[test]
fn subc_division_matches_the_reciprocal_and_costs_more() {
    let (_, network) = default_model().unwrap();
    let recip = validated(&[]).unwrap();
    let subc = validated(&[("division: Reciprocal", "division: Subc")]).unwrap();
    let mut a = build(&recip, None, &deployment(network.clone())).unwrap();
    let mut b = build(&subc, None, &deployment(network.clone())).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    let reference = FloatPredictor::new(network, circle_rho(), PERIOD).unwrap();
    for k in 0..40 {
        w.push(&circle(k)).unwrap();
        if !w.is_full() {
            continue;
        }
        let (mut pa, mut pb, mut pr) = (Prediction::new(3), Prediction::new(3), Prediction::new(3));
        let ca = a.predict(&w, &mut pa).unwrap();
        let cb = b.predict(&w, &mut pb).unwrap();
        reference.predict(&w, &mut pr).unwrap();
        assert_eq!(pa.position, pb.position);
        for i in 0..3 {
            // SUBC keeps more quotient bits: at least as close to the reference.
            let (ea, eb) = (
                (pa.velocity[i] - pr.velocity[i]).abs(),
                (pb.velocity[i] - pr.velocity[i]).abs(),
            );
            assert!(eb <= ea + 0.02, "velocity {i}: {eb} vs {ea}");
            // Acceleration: within the reciprocal's error plus its LSB (0.5 mm/s^2 in Q1).
            let (fa, fb) = (
                (pa.acceleration[i] - pr.acceleration[i]).abs(),
                (pb.acceleration[i] - pr.acceleration[i]).abs(),
            );
            assert!(fb <= fa + 0.5, "acceleration {i}: {fb} vs {fa}");
        }
        let post = |c: &anticipator::hardware::StepCost| c.stages.last().unwrap().cycles;
        assert!(
            post(&cb) > post(&ca) + 6 * 3 * 16,
            "{} vs {}",
            post(&cb),
            post(&ca)
        );
    }
    assert!(b.counters().total().is_clean());
}

// ---- Known answers of the instructions (C25 documented behaviour) ----

fn kat(ops: &[Op], data: &[(u16, i16)]) -> (Core, OnChip) {
    kat_with_program(ops, data, &[])
}

fn kat_with_program(ops: &[Op], data: &[(u16, i16)], pm: &[(u16, i16)]) -> (Core, OnChip) {
    let costs = CycleTable {
        by_class: [1, 2, 2, 2, 3, 3, 1, 0, 2, 4],
    };
    let mut bus = OnChip::new(costs);
    for &(a, v) in data {
        bus.data[a as usize] = v;
    }
    for &(a, v) in pm {
        bus.program[a as usize] = v;
    }
    let mut core = Core::new();
    let mut prog = ops.to_vec();
    prog.push(Op::Idle);
    core.run(&prog, &mut bus, 0, 10_000).unwrap();
    (core, bus)
}

const fn d(a: u16) -> Addr {
    Addr::Direct(a)
}

#[test]
fn kat_loads_sign_extend_and_shift() {
    let (c, _) = kat(&[Op::Lac(d(0), 4)], &[(0, -32767)]);
    assert_eq!(c.acc as u32, 0xFFF8_0010);
    let (c, _) = kat(&[Op::Zalh(d(0)), Op::Adds(d(1))], &[(0, 0x1234), (1, -1)]);
    assert_eq!(c.acc as u32, 0x1234_FFFF, "ADDS zero-extends");
    let (c, _) = kat(&[Op::Zalr(d(0))], &[(0, 0x1234)]);
    assert_eq!(c.acc as u32, 0x1234_8000, "ZALR loads the rounding half");
    let (c, _) = kat(&[Op::Lack(200), Op::Subk(201), Op::Addh(d(0))], &[(0, 2)]);
    assert_eq!(c.acc, (2 << 16) - 1);
    let (c, _) = kat(&[Op::Lac(d(0), 0), Op::Andk(0x0F0F)], &[(0, -1)]);
    assert_eq!(c.acc, 0x0F0F, "ANDK clears the high word");
}

#[test]
fn kat_stores_shift_left_and_take_a_half() {
    let (_, bus) = kat(
        &[
            Op::Zalh(d(0)),
            Op::Adds(d(1)),
            Op::Sach(d(2), 4, false),
            Op::Sacl(d(3), 4, false),
            Op::Sach(d(4), 0, false),
        ],
        &[(0, 0x1234), (1, 0x5678)],
    );
    assert_eq!(bus.data[2] as u16, 0x2345);
    assert_eq!(bus.data[3] as u16, 0x6780);
    assert_eq!(bus.data[4] as u16, 0x1234);
}

#[test]
fn kat_overflow_mode_saturates_or_wraps_and_sets_ov() {
    let prog = |ovm: Op| vec![ovm, Op::Zalh(d(0)), Op::Adds(d(1)), Op::Addk(1)];
    let data = [(0, 0x7FFF), (1, -1)];
    let (c, _) = kat(&prog(Op::Sovm), &data);
    assert_eq!((c.acc, c.ov), (i32::MAX, true));
    assert_eq!(c.counters[0].saturations, 1);
    let (c, _) = kat(&prog(Op::Rovm), &data);
    assert_eq!((c.acc, c.ov), (i32::MIN, true));
    assert_eq!(c.counters[0].wraps, 1);
    // ABS and NEG of the most negative value.
    let min = [Op::Zalh(d(0))];
    let data = [(0, i16::MIN)];
    let (c, _) = kat(&[&[Op::Sovm], &min[..], &[Op::Abs]].concat(), &data);
    assert_eq!(c.acc, i32::MAX);
    let (c, _) = kat(&[&[Op::Rovm], &min[..], &[Op::Neg]].concat(), &data);
    assert_eq!(c.acc, i32::MIN);
}

#[test]
fn kat_product_shift_modes() {
    let data = [(0, 0x4000)];
    let expect = [
        (0u8, 0x1000_0000u32),
        (1, 0x2000_0000),
        (2, 0x0000_0000),
        (3, 0x0040_0000),
    ];
    for (pm, want) in expect {
        let (c, _) = kat(&[Op::Lt(d(0)), Op::Mpy(d(0)), Op::Spm(pm), Op::Pac], &data);
        assert_eq!(c.acc as u32, want, "PM {pm}");
        // <<4 loses set bits: counted as a wrap.
        assert_eq!(c.counters[0].wraps, u64::from(pm == 2));
    }
    let (c, _) = kat(&[Op::Lt(d(0)), Op::Mpyk(-5)], &[(0, 3)]);
    assert_eq!(c.p, -15);
    let (c, _) = kat(&[Op::Lt(d(0)), Op::Mpyu(d(0))], &[(0, -1)]);
    assert_eq!(c.p as u32, 0xFFFE_0001, "MPYU is unsigned");
    let (c, _) = kat(
        &[Op::Lt(d(0)), Op::Mpy(d(0)), Op::Spm(3), Op::Spac],
        &[(0, -128)],
    );
    assert_eq!(c.acc, -(16384 >> 6));
}

#[test]
fn kat_repeated_mac_is_a_dot_product_at_one_cycle_per_tap() {
    // x = [1, 2, 3, 4] in data 10.., w = [5, 6, 7, 8] in program 100..
    let data: Vec<(u16, i16)> = (0..4).map(|k| (10 + k, 1 + k as i16)).collect();
    let pm: Vec<(u16, i16)> = (0..4).map(|k| (100 + k, 5 + k as i16)).collect();
    let ops = [
        Op::Zac,
        Op::Mpyk(0),
        Op::Lrlk(1, 10),
        Op::Larp(1),
        Op::Rptk(3),
        Op::Mac(100, Addr::IndInc),
        Op::Apac,
    ];
    let (c, _) = kat_with_program(&ops, &data, &pm);
    assert_eq!(c.acc, 5 + 12 + 21 + 32);
    // ZAC 1, MPYK 1, LRLK 2, LARP 1, RPTK 1, MAC x4 = 3 + 3, APAC 1, IDLE 1
    assert_eq!(c.cycles[0], 1 + 1 + 2 + 1 + 1 + 6 + 1 + 1);
    assert_eq!(c.ar[1], 14);
    // MACD also moves each word one address up (the delay line of a FIR).
    let ops = [
        Op::Zac,
        Op::Mpyk(0),
        Op::Lrlk(1, 13),
        Op::Larp(1),
        Op::Rptk(3),
        Op::Macd(100, Addr::IndDec),
        Op::Apac,
    ];
    let (c, bus) = kat_with_program(&ops, &data, &pm);
    assert_eq!(c.acc, 4 * 5 + 3 * 6 + 2 * 7 + 8);
    assert_eq!(&bus.data[10..15], &[1, 1, 2, 3, 4]);
}

#[test]
fn kat_subc_divides_in_sixteen_steps() {
    let (c, _) = kat(
        &[Op::Lac(d(0), 0), Op::Rptk(15), Op::Subc(d(1))],
        &[(0, 1000), (1, 7)],
    );
    assert_eq!(c.acc & 0xFFFF, 142, "quotient in the low word");
    assert_eq!(c.acc >> 16, 6, "remainder in the high word");
    assert_eq!(c.cycles[0], 1 + 1 + 16 + 1);
}

#[test]
fn kat_shifts_branches_loops_and_table_reads() {
    let (c, _) = kat(&[Op::Lac(d(0), 0), Op::Sfr], &[(0, -3)]);
    assert_eq!(c.acc, -2, "SFR is arithmetic (SXM = 1)");
    let (c, _) = kat(&[Op::Zalh(d(0)), Op::Sfl], &[(0, 0x4000)]);
    assert_eq!(c.acc, i32::MIN, "SFL drops the top bit without overflow");
    // BANZ: a loop of AR1 + 1 = 4 passes adding 5 each.
    let ops = [
        Op::Zac,
        Op::Lark(1, 3),
        Op::Larp(1),
        Op::Addk(5),
        Op::Banz(3),
    ];
    let (c, _) = kat(&ops, &[]);
    assert_eq!(c.acc, 20);
    // TBLR reads program memory at the accumulator's low word; RPT takes its count from data.
    let ops = [Op::Lack(42), Op::Tblr(d(5)), Op::Rpt(d(6)), Op::Sfr];
    let (c, bus) = kat_with_program(&ops, &[(6, 2)], &[(42, -1234)]);
    assert_eq!(bus.data[5], -1234);
    assert_eq!(c.acc, 42 >> 3);
    assert_eq!(c.cycles[0], 1 + 3 + 1 + 3 + 1);
    // CALL / RET and conditional branches.
    let ops = [
        Op::Call(4),
        Op::Lack(1),
        Op::Bz(7),
        Op::B(8),
        Op::Zac,
        Op::Bgez(6),
        Op::Lack(99),
        Op::Ret,
        Op::Addk(10),
    ];
    let (c, _) = kat(&ops, &[]);
    assert_eq!(c.acc, 11);
}

#[test]
fn kat_lar_points_an_auxiliary_register_and_a_repeated_tblr_copies_a_table() {
    // LAR AR1 from a word (the inlined sigmoid's table pointer); `*-` reads
    // then steps back, `*` reads the word below: T[1] - T[0].
    let ops = [
        Op::Lar(1, d(0x10)),
        Op::Larp(1),
        Op::Lac(Addr::IndDec, 0),
        Op::Sub(Addr::Ind, 0),
    ];
    let (c, _) = kat(&ops, &[(0x10, 0x21), (0x20, 700), (0x21, 950)]);
    assert_eq!(c.ar[1], 0x20);
    assert_eq!(c.acc, 250);
    // RPTK 2; TBLR *+: three program words from ACC's address on, AR1
    // advancing; table_read (3) then 1 per further word, plus the RPTK.
    let ops = [
        Op::Lrlk(1, 0x40),
        Op::Larp(1),
        Op::Lack(0x30),
        Op::Rptk(2),
        Op::Tblr(Addr::IndInc),
    ];
    let (c, bus) = kat_with_program(&ops, &[], &[(0x30, 11), (0x31, -22), (0x32, 33)]);
    assert_eq!(&bus.data[0x40..0x43], &[11, -22, 33]);
    assert_eq!(c.ar[1], 0x43);
    assert_eq!(c.acc, 0x30, "ACC is not stepped");
    assert_eq!(c.cycles[0], 2 + 1 + 1 + 1 + (3 + 2) + 1);
    // A broken copy (the address not advancing) would give three 11s.
    assert_ne!(&bus.data[0x40..0x43], &[11, 11, 11]);
}

#[test]
fn kat_tblw_and_blkp_single_and_repeated() {
    // TBLW: pm[ACC low word] = word; TableWrite costs 2 in kat's table.
    let ops = [Op::Lack(0x30), Op::Tblw(d(5))];
    let (c, bus) = kat(&ops, &[(5, 77)]);
    assert_eq!(bus.program[0x30], 77);
    assert_eq!(c.cycles[0], 1 + 2 + 1);
    // RPTK 2; TBLW *+: three data words to pm[30h..33h], the program
    // address advancing (ACC read once); table_write then 1 per further word.
    let ops = [
        Op::Lrlk(1, 0x40),
        Op::Larp(1),
        Op::Lack(0x30),
        Op::Rptk(2),
        Op::Tblw(Addr::IndInc),
    ];
    let (c, bus) = kat(&ops, &[(0x40, 5), (0x41, -6), (0x42, 7)]);
    assert_eq!(&bus.program[0x30..0x33], &[5, -6, 7]);
    assert_ne!(&bus.program[0x30..0x33], &[7, 0, 0], "a copy not advancing");
    assert_eq!(c.ar[1], 0x43);
    assert_eq!(c.acc, 0x30);
    assert_eq!(c.cycles[0], 2 + 1 + 1 + 1 + (2 + 2) + 1);
    // BLKP pma, dma: word = pm[pma]; BlockMove costs 4.
    let (c, bus) = kat_with_program(&[Op::Blkp(0x31, d(9))], &[], &[(0x31, -99)]);
    assert_eq!(bus.data[9], -99);
    assert_eq!(c.cycles[0], 4 + 1);
    // RPTK 2; BLKP 30h,*+: the source advances per repetition, the
    // destination by AR1; block_move then 1 per further word.
    let ops = [
        Op::Lrlk(1, 0x50),
        Op::Larp(1),
        Op::Rptk(2),
        Op::Blkp(0x30, Addr::IndInc),
    ];
    let (c, bus) = kat_with_program(&ops, &[], &[(0x30, 11), (0x31, -22), (0x32, 33)]);
    assert_eq!(&bus.data[0x50..0x53], &[11, -22, 33]);
    assert_ne!(
        &bus.data[0x50..0x53],
        &[11, 11, 11],
        "a source not advancing"
    );
    assert_eq!(c.ar[1], 0x53);
    assert_eq!(c.instructions, 1 + 1 + 1 + 3 + 1);
    assert_eq!(c.cycles[0], 2 + 1 + 1 + (4 + 2) + 1);
}

mod properties {
    use super::*;
    use anticipator::hardware::dsp::{Overflow, Rounding};
    use proptest::prelude::*;

    fn random_network(seed: u64, hidden: usize, wmax: f64) -> Network {
        let mut rng = anticipator::net::SplitMix64::new(seed);
        let mut u = move || rng.next_symmetric(1.0);
        let mut layer = |n_in: usize, n_out: usize| {
            let rows: Vec<Vec<f64>> = (0..n_out)
                .map(|_| (0..n_in).map(|_| u() * wmax).collect())
                .collect();
            let b: Vec<f64> = (0..n_out).map(|_| u() * wmax).collect();
            Layer::from_rows(&rows, &b).unwrap()
        };
        let l1 = layer(3, hidden);
        let l2 = layer(hidden, hidden);
        let l3 = layer(hidden, 1);
        Network::from_layers(vec![l1, l2, l3]).unwrap()
    }

    #[derive(Debug, Clone)]
    struct Case {
        seed: u64,
        hidden: usize,
        wmax: f64,
        forced: Option<(u32, i32)>,
        saturate: bool,
        round: bool,
        sample_frac: u32,
        input_frac: u32,
        table: (u32, f64),
        rho: f64,
        big: bool,
        subc: bool,
    }

    prop_compose! {
        fn case()(
            seed in any::<u64>(),
            hidden in 1usize..6,
            wmax in prop_oneof![Just(0.5), Just(2.0), Just(6.0), Just(30.0)],
            forced in prop_oneof![
                Just(None),
                (10u32..=15, prop_oneof![Just(0), Just(1), Just(4), Just(-6)]).prop_map(Some)
            ],
            saturate in any::<bool>(),
            round in any::<bool>(),
            sample_frac in 4u32..=16,
            input_frac in 10u32..=15,
            table in prop_oneof![
                Just((256u32, 16.0)),
                Just((64, 8.0)),
                Just((512, 32.0)),
                Just((32, 4.0))
            ],
            rho in prop_oneof![Just(0.5), Just(2.0), Just(7.85), Just(22.5), Just(300.0)],
            big in any::<bool>(),
            subc in any::<bool>(),
        ) -> Case {
            Case { seed, hidden, wmax, forced, saturate, round, sample_frac, input_frac, table, rho, big, subc }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]
        #[test]
        fn instruction_level_model_matches_the_direct_evaluator(c in case(), samples in prop::collection::vec(any::<i32>(), 18)) {
            let network = random_network(c.seed, c.hidden, c.wmax);
            let mut spec = dsp_spec(&load("ti-tms320c25.ron"));
            spec.overflow = if c.saturate { Overflow::Saturate } else { Overflow::Wrap };
            spec.rounding = if c.round { Rounding::RoundHalfUp } else { Rounding::Truncate };
            if c.subc {
                spec.division = anticipator::hardware::dsp::Division::Subc;
            }
            let f = &mut spec.formats;
            f.sample_frac_bits = c.sample_frac;
            f.input_frac_bits = c.input_frac;
            if let Some((wf, ps)) = c.forced {
                f.weight_frac_bits = Some(vec![wf; 3]);
                // Layers after the first take Q15 inputs: only 0 and -6 keep the bias shift <= 15.
                let rest = if ps > 0 { 0 } else { ps };
                f.product_shift = Some(vec![ps, rest, rest]);
                f.saturate_weights = true;
            }
            spec.sigmoid = anticipator::hardware::dsp::SigmoidTable { entries: c.table.0, range: c.table.1 };
            let rho = RhoTable(vec![Rho::uniform(c.rho), Rho { position: c.rho * 3.0, velocity: c.rho, acceleration: c.rho / 4.0 }, Rho::uniform(c.rho)]);
            let plan = match FixedPlan::new(&spec, "prop", &network, &rho, 3, 0.01) {
                Ok(p) => p,
                Err(_) => return Ok(()),
            };
            let mut emu = Emulator::new(plan, &spec, 3, 2).unwrap();
            let s: Vec<[i32; 6]> = (0..3).map(|i| std::array::from_fn(|k| {
                let v = samples[i * 6 + k];
                if c.big { v } else { v >> 12 }
            })).collect();
            let a = emu.run(&s).unwrap();
            let b = emu.run_direct(&s).unwrap();
            prop_assert_eq!(&a.outputs, &b.outputs);
            prop_assert_eq!(&a.counters, &b.counters);
        }
    }

    #[test]
    fn saturation_and_wrap_paths_are_exercised_and_agree() {
        let network = random_network(7, 5, 30.0);
        for overflow in [Overflow::Saturate, Overflow::Wrap] {
            let mut spec = dsp_spec(&load("ti-tms320c25.ron"));
            spec.overflow = overflow;
            let f = &mut spec.formats;
            f.weight_frac_bits = Some(vec![15; 3]);
            f.product_shift = Some(vec![0; 3]);
            f.saturate_weights = true;
            let plan = FixedPlan::new(&spec, "sat", &network, &circle_rho(), 3, PERIOD).unwrap();
            let mut emu = Emulator::new(plan, &spec, 3, 1).unwrap();
            let s = vec![[i32::MAX, 0, i32::MIN, 5, -5, 1 << 30]; 3];
            let a = emu.run(&s).unwrap();
            let b = emu.run_direct(&s).unwrap();
            assert_eq!(a.outputs, b.outputs);
            assert_eq!(a.counters, b.counters);
            let total: u64 = a.counters.iter().map(|c| c.overflows()).sum();
            assert!(total > 10, "{overflow:?}: {:?}", a.counters);
            match overflow {
                Overflow::Saturate => assert!(a.counters.iter().any(|c| c.saturations > 0)),
                Overflow::Wrap => assert!(a.counters.iter().all(|c| c.saturations == 0)),
            }
        }
    }
}

#[test]
fn golden_vectors_verify_fresh_and_fail_on_one_corrupted_value() {
    let (_, network) = default_model().unwrap();
    let chip = ChipFile::load(&chip_path("ti-tms320c25.ron")).unwrap();
    let (samples, period, rho) = anticipator::hardware::dsp::default_path(12);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c25");
    let summary =
        anticipator::hardware::golden::write(&chip, &network, &samples, period, &rho, &out)
            .unwrap();
    assert!(summary.values > 1000, "{summary:?}");
    let header = std::fs::read_to_string(out.join("vectors.h")).unwrap();
    assert!(
        header.contains("static const int16_t weights_l2[1200]"),
        "{}",
        &header[..400]
    );
    assert!(header.contains("static const int32_t outputs["));
    let asm = std::fs::read_to_string(out.join("program_0.asm")).unwrap();
    assert!(
        asm.contains("MAC   ") && asm.contains("RPTK  2") && asm.contains("TBLR"),
        "{}",
        &asm[..500]
    );
    let ok = anticipator::hardware::golden::verify(&out).unwrap();
    assert_eq!(ok.tables, summary.tables);

    // One layer-2 output of one module changed by one LSB.
    let file = out.join("layer_2.csv");
    let text = std::fs::read_to_string(&file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<i64> = lines[3].split(',').map(|c| c.parse().unwrap()).collect();
    let original = cells[4];
    cells[4] += 1;
    lines[3] = cells
        .iter()
        .map(i64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("layer_2.csv") && e.contains("row 3") && e.contains("y2"),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "the file has {}, recomputed {original}",
            original + 1
        )),
        "{e}"
    );
    std::fs::write(&file, text).unwrap();
    anticipator::hardware::golden::verify(&out).unwrap();

    // The C header is checked too.
    let h = out.join("vectors.h");
    std::fs::write(
        &h,
        header.replacen(
            "static const int16_t sigmoid_table",
            "static const int16_t sigmoid_tab1e",
            1,
        ),
    )
    .unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("vectors.h") && e.contains("line"), "{e}");
    std::fs::write(&h, &header).unwrap();

    // A damaged directory is an error, not a panic.
    std::fs::write(out.join("outputs.csv"), "step,module,value\n1,x,3\n").unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("outputs.csv"), "{e}");
    std::fs::remove_file(out.join("outputs.csv")).unwrap();
    let e = anticipator::hardware::golden::verify(&out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("outputs.csv"), "{e}");
    std::fs::write(out.join("manifest.json"), "{").unwrap();
    assert!(anticipator::hardware::golden::verify(&out).is_err());
}

/// Whether `extra` cycles, what the shared-path sigmoid adds to a layer of
/// `units` sigmoids over `modules` modules on the fast path, are the
/// derived figure: per unit, counted
/// from the C25 file's classes (basic 1, branch 2, call 2) over the two
/// sigmoid sequences of docs/dsp.md. The fast path spends `BLZ` (2) and,
/// on the positive side, `B next` (2), on the negative `NEG` (1) and up to
/// one more interpolation word: 4, or 3 to 4. The shared path spends `CALL`
/// (2), `SACH sgn; ABS` (2), the unit's `SACL` after the return (1), `LAC
/// sgn; BGEZ` (3) and `LAC y; RET` (3) or `ZAC; SUB y; RET` (4): 11 or 12.
/// So 7 to 9 per unit, plus one `B` over the shared sigmoid (2) per
/// module.
fn is_the_shared_paths_cost(extra: u64, units: u64, modules: u64) -> bool {
    (7 * units..=9 * units + 2 * modules).contains(&extra)
}

#[test]
fn spatial_objects_run_eighteen_modules_in_the_c25_memory() {
    let (_, network) = default_model().unwrap();
    let chip = load("ti-tms320c25.ron");
    // The same part with program memory to spare: 18 modules compile to
    // the fast path (each sign its own sigmoid path), as 9 do in 4K words.
    let roomy = validated(&[("program_words: 4096", "program_words: 16384")]).unwrap();
    let d = Deployment {
        network: network.clone(),
        kind: ObjectKind::Spatial,
        period: PERIOD,
        rho: RhoTable(vec![Rho::uniform(7.85); 6]),
        seed: 1,
    };
    let mut imp = build(&chip, None, &d).unwrap();
    let mut fast = build(&roomy, None, &d).unwrap();
    let reference = FloatPredictor::new(network, d.rho.clone(), PERIOD).unwrap();
    let mut w = Window::new(ObjectKind::Spatial);
    for k in 0..30 {
        let [x, y, th] = circle(k);
        w.push(&[x, y, 0.5 * x, th, -th, 0.0]).unwrap();
        if !w.is_full() {
            continue;
        }
        let (mut a, mut b, mut f) = (Prediction::new(6), Prediction::new(6), Prediction::new(6));
        reference.predict(&w, &mut a).unwrap();
        let cost = imp.predict(&w, &mut b).unwrap();
        let fast_cost = fast.predict(&w, &mut f).unwrap();
        assert_eq!(b.dofs, 6);
        for i in 0..6 {
            assert!((a.position[i] - b.position[i]).abs() < 0.01, "dof {i}");
        }
        // Both layouts compute the same words.
        assert_eq!(b.position, f.position);
        // 18 modules in 4K words: the fast step plus, in each layer, the
        // shared path's cost per unit; the pre- and postconditioning the same.
        let stage = |c: &anticipator::hardware::StepCost, k: usize| c.stages[k].cycles;
        assert_eq!(cost.stages.len(), 5);
        for k in [0, 4] {
            assert_eq!(stage(&cost, k), stage(&fast_cost, k), "stage {k}");
        }
        for (k, units) in [(1, 18 * 20), (2, 18 * 20), (3, 18)] {
            let extra = stage(&cost, k).checked_sub(stage(&fast_cost, k)).unwrap();
            assert!(
                is_the_shared_paths_cost(extra, units, 18),
                "layer {k}: {} - {} = {extra}",
                stage(&cost, k),
                stage(&fast_cost, k)
            );
            // Broken cases: the fast layer itself, or this layer's cost
            // counted for another layer's units, is not the figure.
            assert!(!is_the_shared_paths_cost(0, units, 18));
            let other = if k == 3 { 18 * 20 } else { 18 };
            assert!(!is_the_shared_paths_cost(extra, other, 18), "layer {k}");
        }
        assert!(cost.cycles() > fast_cost.cycles());
    }
    assert!(imp.counters().total().is_clean());
}

#[test]
fn a_design_without_headroom_saturates_and_the_counters_show_what_it_costs() {
    let (_, network) = default_model().unwrap();
    // Q14 weights with no product shift in the 20-input layers: the sums overflow.
    let chip = validated(&[
        (
            "weight_frac_bits: None",
            "weight_frac_bits: Some([14, 14, 14])",
        ),
        ("product_shift: None", "product_shift: Some([0, 0, 0])"),
    ])
    .unwrap();
    let mut imp = build(&chip, None, &deployment(network.clone())).unwrap();
    assert!(
        imp.info().notes.iter().any(|n| n.contains("may overflow")),
        "{:?}",
        imp.info().notes
    );
    let a = accuracy(imp.as_mut(), &network, 120);
    let c = imp.counters().clone();
    let saturated: u64 = c.stages.values().map(|s| s.saturations).sum();
    eprintln!(
        "no headroom: RMS {:.4} %, counters {:?}",
        a.rms_pct, c.stages
    );
    assert!(saturated > 0);
    assert!(a.rms_pct > 0.01, "{}", a.rms_pct);
}

#[test]
fn slow_paths_with_a_small_rho_still_build_and_track() {
    let (_, network) = default_model().unwrap();
    let chip = load("ti-tms320c25.ron");
    // 0.2 mm/s on a 1 mm circle: |D1| = 0.008 mm per period, rho = 0.01.
    let rho = RhoTable(vec![
        Rho::uniform(0.01),
        Rho::uniform(0.01),
        Rho::uniform(0.5),
    ]);
    let d = Deployment {
        network: network.clone(),
        kind: ObjectKind::Planar,
        period: PERIOD,
        rho: rho.clone(),
        seed: 1,
    };
    let mut imp = build(&chip, None, &d).unwrap();
    let reference = FloatPredictor::new(network, rho, PERIOD).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    for k in 0..40 {
        let t = k as f64 * PERIOD;
        w.push(&[(0.2 * t).cos(), (0.2 * t).sin(), 10.0 * t])
            .unwrap();
        if !w.is_full() {
            continue;
        }
        let (mut a, mut b) = (Prediction::new(3), Prediction::new(3));
        reference.predict(&w, &mut a).unwrap();
        imp.predict(&w, &mut b).unwrap();
        // Within a few sample LSBs (2^-12 mm).
        assert!(
            (a.position[0] - b.position[0]).abs() < 4e-3,
            "{} vs {}",
            a.position[0],
            b.position[0]
        );
    }
    assert!(imp.counters().total().is_clean(), "{:?}", imp.counters());
}

/// Runs the shipped C25 file through the harness on `scenario` with its
/// Table I noise level (uniform), as `report --noise uniform` does.
fn noisy_c25_report(scenario: &str) -> anticipator::harness::ImplementationReport {
    use anticipator::harness::{self, HarnessConfig};
    use anticipator::motion::{NoiseDistribution, Scenario};
    let scenario = Scenario::builtin(scenario).unwrap();
    let cfg = HarnessConfig {
        chips: vec![chip_path("ti-tms320c25.ron")],
        loaded_chips: vec![],
        noise: Some(NoiseDistribution::Uniform),
        scenarios: vec![scenario],
        network: default_model().unwrap().1,
        period: None,
        vision_latency: 0.02,
        seed: 1,
        include_cubic_references: false,
        chips_sampled: 1,
    };
    let report = harness::run(&cfg).unwrap();
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    report
        .implementations
        .into_iter()
        .find(|r| r.chip_file.is_some())
        .expect("the C25 ran")
}

#[test]
fn noisy_inputs_saturate_in_preconditioning_instead_of_wrapping() {
    // Under measurement noise the velocity and acceleration modules'
    // normalised inputs are far beyond the Q14 range. Stored as their low
    // word they flipped sign (1018 wraps, 1.14 % position loss on
    // packaging); the OVM high-word store clamps them as `overflow:
    // Saturate` says (measured: 0.091 % RMS, 0.83 % max).
    let r = noisy_c25_report("packaging");
    let pre = &r.counters.stages["precondition"];
    let loss = &r.accuracy_loss.position;
    eprintln!(
        "noisy packaging: position RMS {:.4} % max {:.4} %; precondition {:?}; {:.0} cycles",
        loss.rms_pct, loss.max_pct, pre, r.latency.cycles
    );
    let wraps: u64 = r.counters.stages.values().map(|c| c.wraps).sum();
    assert_eq!(wraps, 0, "{:?}", r.counters);
    assert!(pre.saturations > 0, "the noise does reach the clamp");
    assert!(loss.rms_pct < 0.15, "RMS {} %", loss.rms_pct);
    assert!(loss.max_pct < 1.5, "max {} %", loss.max_pct);
}

#[test]
fn each_arithmetic_takes_only_the_fields_its_model_uses() {
    // A float file with a fixed-point field: refused by the field's path.
    let float = std::fs::read_to_string(chip_path("ti-tms320c30.ron")).unwrap();
    for (field, line) in [
        ("dsp.overflow", "overflow: Saturate,"),
        ("dsp.accumulator_bits", "accumulator_bits: 40,"),
        ("dsp.product_shifts", "product_shifts: [0],"),
        (
            "dsp.formats",
            "formats: Some((sample_frac_bits: 12, input_frac_bits: 14)),",
        ),
    ] {
        let text = float.replacen(
            "word_bits: 32,",
            &format!("word_bits: 32,\n        {line}"),
            1,
        );
        let e = ChipFile::parse(&text, Path::new("float.ron"))
            .err()
            .unwrap_or_else(|| panic!("{line} should be refused"))
            .to_string();
        assert!(e.contains(field) && e.contains("float.ron"), "{e}");
    }
    let text = float.replacen(
        "memory: (data_words: 2048)",
        "memory: (data_words: 2048, program_words: 4096)",
        1,
    );
    let e = ChipFile::parse(&text, Path::new("float.ron"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("dsp.memory.program_words"), "{e}");
    // A fixed-point file without what its model needs, or with float costs.
    let e = ChipFile::parse(
        &chip_text_with(&[("sigmoid: Some((entries: 256, range: 16.0)),", "")]),
        Path::new("fixed.ron"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("dsp.sigmoid") && e.contains("missing"), "{e}");
    let e = ChipFile::parse(
        &chip_text_with(&[("overflow: Saturate,", "")]),
        Path::new("fixed.ron"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("dsp.overflow") && e.contains("missing"), "{e}");
    let e = ChipFile::parse(
        &chip_text_with(&[(
            "float_cycles: None,",
            "float_cycles: Some((mac: 1, unit_overhead: 4, sigmoid: 40, op: 1, memory: 1, module_overhead: 10)),",
        )]),
        Path::new("fixed.ron"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("dsp.float_cycles"), "{e}");
    // The shipped files parse to the arithmetic they name.
    assert!(matches!(
        load("ti-tms320c25.ron").part,
        Part::Dsp(DspSpec::Fixed(_))
    ));
    assert!(matches!(
        load("ti-tms320c40.ron").part,
        Part::Dsp(DspSpec::Float(_))
    ));
}

// ---- The memory map ----

/// What a compiled program puts where the chip file's map has no RAM (a
/// register, a reserved address) or over the vectors: one line each.
fn misplaced(
    program: &anticipator::hardware::dsp::compile::Program,
    spec: &FixedSpec,
) -> Vec<String> {
    let map = spec.memory.map.as_ref().expect("the chip file has a map");
    // RAM per the chip file, address by address (not the compiler's helper).
    let mut ram = vec![false; 0x1_0000];
    for b in map.data_blocks.iter().chain(map.external_data.iter()) {
        for a in b.start..b.start + b.words {
            ram[a as usize] = true;
        }
    }
    let mut bad = Vec::new();
    for &(a, _) in &program.data_init {
        if !ram[a as usize] {
            bad.push(format!("initial data word at 0x{a:04X}"));
        }
    }
    for op in &program.ops {
        let direct = match anticipator::hardware::dsp::compile::operand(op) {
            Some(Addr::Direct(a)) => Some(a),
            _ => None,
        };
        let pointer = match op {
            Op::Lrlk(_, a) => Some(*a),
            _ => None,
        };
        for a in direct.into_iter().chain(pointer) {
            if !ram[a as usize] {
                bad.push(format!("{op}"));
            }
        }
    }
    for &(a, _) in &program.program_init {
        if (a as u32) < map.vector_words || a as u32 >= spec.memory.program_words {
            bad.push(format!("program word at 0x{a:04X}"));
        }
    }
    let l = &program.layout;
    if (l.code_origin as u32) < map.vector_words
        || l.code_origin as u32 + l.code_words > spec.memory.program_words
    {
        bad.push(format!("code at 0x{:04X}", l.code_origin));
    }
    bad
}

#[test]
fn the_program_keeps_off_the_registers_reserved_space_and_vectors() {
    let (_, network) = default_model().unwrap();
    for chip in ["ti-tms320c25.ron", "ti-tms320c50.ron"] {
        let spec = dsp_spec(&load(chip));
        let plan = FixedPlan::new(&spec, "map", &network, &circle_rho(), 3, PERIOD).unwrap();
        let mut emu = Emulator::new(plan, &spec, 3, 1).unwrap();
        let program = emu.units[0].program.clone();
        assert_eq!(misplaced(&program, &spec), Vec::<String>::new(), "{chip}");
        // The C25's data starts in B0 at 200h (data page 4), past the registers.
        let map = spec.memory.map.as_ref().unwrap();
        assert_eq!(program.layout.samples as u32, map.data_blocks[0].start);
        assert!(program.ops.iter().any(|op| matches!(op, Op::Ldpk(_))));
        // After a run nothing was written outside RAM.
        let s: Vec<[i32; 6]> = (0..3)
            .map(|i| std::array::from_fn(|k| (i + 1) * 4096 * (k as i32 - 2)))
            .collect();
        emu.run(&s).unwrap();
        let bus = &emu.units[0].bus;
        for a in 0..0x1_0000u32 {
            if bus.data[a as usize] != 0 {
                assert!(map.is_data(a), "{chip}: data word 0x{a:04X} written");
            }
        }
        // The checker catches a word on a register, on reserved space and
        // on a vector.
        let mut broken = program.clone();
        broken.data_init.push((0x0004, 1));
        broken.data_init.push((0x0090, 1));
        broken.program_init.push((0x0002, 1));
        assert_eq!(misplaced(&broken, &spec).len(), 3, "{chip}");
    }
}

#[test]
fn a_model_too_large_for_on_chip_ram_is_refused() {
    let spec = dsp_spec(&load("ti-tms320c25.ron"));
    let hidden = 140;
    let rows = |n_in: usize, n_out: usize| {
        let r: Vec<Vec<f64>> = (0..n_out).map(|_| vec![0.01; n_in]).collect();
        Layer::from_rows(&r, &vec![0.0; n_out]).unwrap()
    };
    let network =
        Network::from_layers(vec![rows(3, hidden), rows(hidden, hidden), rows(hidden, 1)]).unwrap();
    let plan = FixedPlan::new(&spec, "big", &network, &circle_rho(), 3, PERIOD).unwrap();
    let e = match Emulator::new(plan, &spec, 3, 1) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("3-{hidden}-{hidden}-1 should not fit the C25's RAM"),
    };
    assert!(
        e.contains("data words") && e.contains("B0") && e.contains("does not fit"),
        "{e}"
    );
}

#[test]
fn a_bad_memory_map_is_refused_naming_the_field() {
    for (from, to, field) in [
        (
            "(name: \"B2\", start: 0x0060, words: 32)",
            "(name: \"B2\", start: 0x0004, words: 32)",
            "dsp.memory.map.data_blocks[2]",
        ),
        (
            "(name: \"B1\", start: 0x0300, words: 256)",
            "(name: \"B1\", start: 0x02F0, words: 256)",
            "dsp.memory.map.data_blocks[1]",
        ),
        (
            "(name: \"B1\", start: 0x0300, words: 256)",
            "(name: \"B1\", start: 0xFF80, words: 256)",
            "dsp.memory.map.data_blocks[1]",
        ),
        (
            "data_wait_states: 0",
            "data_wait_states: 99",
            "dsp.memory.map.data_wait_states",
        ),
        (
            "program_wait_states: 0",
            "program_wait_states: 16",
            "dsp.memory.map.program_wait_states",
        ),
        (
            "vector_words: 32",
            "vector_words: 5000",
            "dsp.memory.map.vector_words",
        ),
    ] {
        let e = validated(&[(from, to)]).unwrap_err().to_string();
        assert!(e.contains(field), "{to}: {e}");
    }
    // Wait states inside the field's range are still refused: the cycle
    // table is for zero-wait-state memory, so they would be ignored.
    for (from, to, field) in [
        (
            "data_wait_states: 0",
            "data_wait_states: 1",
            "data_wait_states",
        ),
        (
            "program_wait_states: 0",
            "program_wait_states: 2",
            "program_wait_states",
        ),
    ] {
        let e = validated(&[(from, to)]).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains("not modelled"), "{to}: {e}");
    }
    // The shipped map is valid, and a program larger than program memory
    // is refused by name.
    assert!(validated(&[]).is_ok());
    let (_, network) = default_model().unwrap();
    let chip = validated(&[("program_words: 4096", "program_words: 2000")]).unwrap();
    let e = match build(&chip, None, &deployment(network)) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("2000 program words should not fit"),
    };
    assert!(e.contains("dsp.memory.program_words"), "{e}");
}
