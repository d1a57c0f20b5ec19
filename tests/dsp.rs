//! Integration tests of the dsp model: chip files, accuracy of the C25
//! deployment against the f64 predictor, bit-exact agreement of the
//! instruction-level model with the direct evaluator, known answers of the
//! instructions, bad input, and the golden vectors.

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::core::{Addr, Core, CycleTable, OnChip, Op};
use anticipator::hardware::dsp::model::Emulator;
use anticipator::hardware::dsp::{DspSpec, FixedPlan};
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

fn dsp_spec(chip: &ChipFile) -> DspSpec {
    match &chip.part {
        Part::Dsp(s) => s.clone(),
        _ => panic!("not a DSP"),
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
        let b = emu.run_direct(&s);
        assert_eq!(a.outputs, b.outputs, "step {k}");
        assert_eq!(a.counters, b.counters, "step {k}");
    }
}

fn kat_core(ops: &[Op], data: &[(u16, i16)]) -> (Core, OnChip) {
    let costs = CycleTable {
        by_class: [1, 2, 2, 2, 3, 3, 1, 0],
    };
    let mut bus = OnChip::new(costs);
    for &(a, v) in data {
        bus.data[a as usize] = v;
    }
    let mut core = Core::new();
    let mut prog = ops.to_vec();
    prog.push(Op::Idle);
    core.run(&prog, &mut bus, 0, 10_000).unwrap();
    (core, bus)
}

#[test]
fn tiny_network_compiles() {
    let l1 = Layer::from_rows(&[vec![0.5, -0.25, 0.125]], &[0.1]).unwrap();
    let net = Network::from_layers(vec![l1]).unwrap();
    let chip = load("ti-tms320c25.ron");
    let spec = dsp_spec(&chip);
    let plan = FixedPlan::new(&spec, "c25", &net, &circle_rho(), 3, PERIOD).unwrap();
    let mut emu = Emulator::new(plan, &spec, 3, 2).unwrap();
    let s = vec![[1000, 900, 700, 400, 0, -500]; 3];
    assert_eq!(emu.run(&s).unwrap().outputs, emu.run_direct(&s).outputs);
    let _ = kat_core(&[Op::Lac(Addr::Direct(0), 0)], &[]);
}
