//! Integration tests of the digital model: the chip file, bit-exact agreement
//! of the mapped, cascaded array with the direct evaluator, the mapping's
//! properties, the timing that gives the paper's 100,000 patterns/s, bad
//! input, and accuracy against the float predictor.

use std::collections::HashMap;
use std::path::Path;

use anticipator::hardware::chip_file::{ChipFile, Part, Parts, SourceKind};
use anticipator::hardware::cost::Counters;
use anticipator::hardware::digital::{
    Accumulation, ActivationFunction, CnuArray, DigitalUnitSpec, DirectEvaluator, Mapping,
    Overflow, Rounding,
};
use anticipator::hardware::{Deployment, Implementation, NeuralAccelerator, PartKind, build};
use anticipator::net::{Layer, Network, default_model};
use anticipator::predict::{FloatPredictor, ObjectKind, Prediction, Rho, RhoTable, Window};
use anticipator::{Error, Result};
use proptest::prelude::*;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

const CHIP: &str = "chips/ns-cnu3232s.ron";

pub(crate) fn chip() -> ChipFile {
    ChipFile::load(Path::new(CHIP))
        .expect("the shipped chip file loads")
        .chip
}

pub(crate) fn spec_of(chip: &ChipFile) -> DigitalUnitSpec {
    match &chip.part {
        Part::DigitalNeuralUnit(s) => s.clone(),
        other => panic!("not a digital unit: {other:?}"),
    }
}

/// A circle of radius 100 mm sampled every 0.04 s (a turn in 4 s),
/// rotating at 90 deg/s; spatial adds z and two more angles.
pub(crate) fn circle(kind: ObjectKind, steps: usize) -> Vec<Vec<f64>> {
    let period = 0.04;
    (0..steps)
        .map(|k| {
            let t = k as f64 * period;
            let a = std::f64::consts::TAU * t / 4.0;
            let (x, y, th) = (100.0 * a.cos(), 100.0 * a.sin(), 90.0 * t);
            match kind {
                ObjectKind::Planar => vec![x, y, th],
                ObjectKind::Spatial => vec![x, y, -50.0 * a.sin(), th, 45.0 * t, -30.0 * t],
            }
        })
        .collect()
}

/// rho per DOF = 22.5 * max|D1| / 18, so the largest first difference is 0.8.
pub(crate) fn rho_for(path: &[Vec<f64>]) -> RhoTable {
    let dofs = path[0].len();
    RhoTable(
        (0..dofs)
            .map(|i| {
                let d1 = path
                    .windows(2)
                    .map(|w| (w[1][i] - w[0][i]).abs())
                    .fold(0.0, f64::max);
                Rho::uniform(22.5 * d1 / 18.0)
            })
            .collect(),
    )
}

pub(crate) fn deployment(kind: ObjectKind, rho: RhoTable) -> Deployment {
    Deployment {
        network: default_model().unwrap().1,
        kind,
        period: 0.04,
        rho,
        seed: 1,
    }
}

/// Position differences between `imp` and the float predictor along `path`,
/// in % of each DOF's range: (rms, max).
pub(crate) fn position_error_pct(
    imp: &mut dyn Implementation,
    path: &[Vec<f64>],
    kind: ObjectKind,
) -> (f64, f64) {
    let rho = rho_for(path);
    let reference = FloatPredictor::new(default_model().unwrap().1, rho, 0.04).unwrap();
    let dofs = kind.dofs().len();
    let range: Vec<f64> = (0..dofs)
        .map(|i| {
            let (lo, hi) = path.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
                (lo.min(s[i]), hi.max(s[i]))
            });
            hi - lo
        })
        .collect();
    let mut window = Window::new(kind);
    let (mut sum2, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
    for sample in path {
        window.push(sample).unwrap();
        if !window.is_full() {
            continue;
        }
        let mut a = Prediction::new(dofs);
        let mut b = Prediction::new(dofs);
        imp.predict(&window, &mut a).unwrap();
        reference.predict(&window, &mut b).unwrap();
        for (i, r) in range.iter().enumerate() {
            let e = 100.0 * (a.position[i] - b.position[i]).abs() / r;
            sum2 += e * e;
            max = max.max(e);
            n += 1;
        }
    }
    ((sum2 / n as f64).sqrt(), max)
}

#[test]
fn chip_file_loads_and_maps_planar_and_spatial() {
    let chip = chip();
    for (kind, units) in [(ObjectKind::Planar, 21), (ObjectKind::Spatial, 42)] {
        let path = circle(kind, 20);
        let imp = build(
            &chip,
            Some(Path::new(CHIP)),
            &deployment(kind, rho_for(&path)),
        )
        .unwrap();
        let info = imp.info();
        assert_eq!(info.parts, units, "{kind:?}: {:?}", info.notes);
        assert_eq!(info.chip_file.as_deref(), Some(Path::new(CHIP)));
        assert!(!info.tolerance.exact);
    }
}

#[test]
fn every_number_of_the_chip_file_says_paper_or_assumed() {
    let chip = chip();
    for field in ["inputs", "nodes"] {
        let s = chip.source_of(&format!("digital.{field}")).unwrap();
        assert_eq!(s.kind, SourceKind::Paper);
    }
    for field in [
        "input_bits",
        "accumulator_bits",
        "timing.clock_hz",
        "activation.index_bits",
    ] {
        let s = chip.source_of(&format!("digital.{field}")).unwrap();
        assert_eq!(s.kind, SourceKind::Assumed, "{field}");
    }
}

#[test]
fn the_papers_100000_patterns_per_second_emerge_from_the_file() {
    let chip = chip();
    let spec = spec_of(&chip);
    let network = default_model().unwrap().1;
    let rated = spec.rated_patterns_per_second();
    // 25 MHz / (32 inputs x 8 bit-serial clocks) = 97,656: the paper's round 100,000.
    assert!((rated - 1e5).abs() / 1e5 < 0.03, "{rated}");
    let array = CnuArray::with_network(&spec, &network, 9, chip.parts).unwrap();
    let full = array.timing().steps_per_second();
    assert!(
        (full - rated).abs() < 1e-6,
        "the units limit the pipeline: {full} vs {rated}"
    );

    let mut half = spec.clone();
    half.timing.clock_hz /= 2.0;
    assert!((half.rated_patterns_per_second() - rated / 2.0).abs() < 1e-6);
    let slow = CnuArray::with_network(&half, &network, 9, chip.parts).unwrap();
    assert!((slow.timing().steps_per_second() - full / 2.0).abs() < 1e-6);
    assert!(
        (slow.timing().latency_seconds() - 2.0 * array.timing().latency_seconds()).abs() < 1e-12
    );

    // The other reading of the same figure: word-parallel at 3.2 MHz.
    let mut parallel = spec.clone();
    parallel.timing.accumulation = Accumulation::WordParallel;
    parallel.timing.clock_hz = 3.2e6;
    assert!((parallel.rated_patterns_per_second() - 1e5).abs() < 1e-6);
}

#[test]
fn step_cost_is_the_pipeline_latency_plus_the_host() {
    let chip = chip();
    let path = circle(ObjectKind::Planar, 12);
    let mut imp = build(&chip, None, &deployment(ObjectKind::Planar, rho_for(&path))).unwrap();
    let mut w = Window::new(ObjectKind::Planar);
    for s in &path[..6] {
        w.push(s).unwrap();
    }
    let mut p = Prediction::new(3);
    let cost = imp.predict(&w, &mut p).unwrap();
    let names: Vec<&str> = cost.stages.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "precondition",
            "bus 1",
            "layer 1",
            "bus 2",
            "layer 2",
            "bus 3",
            "layer 3",
            "bus out",
            "postcondition"
        ]
    );
    let spec = spec_of(&chip);
    let array = CnuArray::with_network(&spec, &default_model().unwrap().1, 9, chip.parts).unwrap();
    let cnu: f64 = cost
        .stages
        .iter()
        .filter(|s| s.unit.starts_with("cnu"))
        .map(|s| s.seconds)
        .sum();
    assert!((cnu - array.timing().latency_seconds()).abs() < 1e-15);
    // 27 + 256 + 180 + 256 + 180 + (2 x 256 + 3 partial sums x 3) + 9 clocks
    assert_eq!(
        array.timing().latency_cycles(),
        27 + 256 + 180 + 256 + 180 + 521 + 9
    );
}

#[test]
fn a_mapping_over_the_allowed_units_is_refused_with_its_reason() {
    let mut chip = chip();
    chip.parts = Parts::AsNeeded(20);
    let path = circle(ObjectKind::Planar, 10);
    let e = build(&chip, None, &deployment(ObjectKind::Planar, rho_for(&path)))
        .err()
        .unwrap();
    assert!(matches!(e, Error::Unsupported(_)));
    let msg = e.to_string();
    assert!(
        msg.contains("21 units") && msg.contains("allows 20"),
        "{msg}"
    );
    chip.parts = Parts::Exactly(21);
    assert!(build(&chip, None, &deployment(ObjectKind::Planar, rho_for(&path))).is_ok());
}

type SpecChange = Box<dyn Fn(&mut DigitalUnitSpec)>;

#[test]
fn widths_the_model_cannot_do_are_refused_by_field() {
    let chip = chip();
    let base = spec_of(&chip);
    let cases: Vec<(SpecChange, &str)> = vec![
        (
            Box::new(|s| s.accumulator_bits = 15),
            "digital.accumulator_bits",
        ),
        (
            Box::new(|s| s.accumulator_bits = 60),
            "digital.accumulator_bits",
        ),
        (Box::new(|s| s.input_bits = 20), "digital.input_bits"),
        (Box::new(|s| s.weight_bits = 1), "digital.weight_bits"),
        (
            Box::new(|s| s.activation.output_bits = 9),
            "digital.activation.output_bits",
        ),
        (
            Box::new(|s| s.activation.index_bits = 17),
            "digital.activation.index_bits",
        ),
        (
            Box::new(|s| s.input_frac_bits = 8),
            "digital.input_frac_bits",
        ),
        (Box::new(|s| s.bias_bits = 30), "digital.bias_bits"),
        (
            Box::new(|s| s.timing.clock_hz = f64::NAN),
            "digital.timing.clock_hz",
        ),
        (
            Box::new(|s| s.activation.functions.clear()),
            "digital.activation.functions",
        ),
    ];
    for (change, field) in cases {
        let mut s = base.clone();
        change(&mut s);
        let e = s.validate("test", "digital").unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    // A table that cannot hold the network's function, and a table finer
    // than the accumulator: refused at build time, with the reason.
    let network = default_model().unwrap().1;
    let mut s = base.clone();
    s.activation.functions = vec![ActivationFunction::Threshold];
    let e = CnuArray::with_network(&s, &network, 9, Parts::AsNeeded(64))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bipolar sigmoid"), "{e}");
    let mut s = base.clone();
    s.activation.index_bits = 16;
    s.activation.span_log2 = 0;
    s.input_frac_bits = 0;
    s.weight_bits = 2;
    s.input_bits = 2;
    s.activation.output_bits = 2;
    let e = CnuArray::with_network(&s, &network, 9, Parts::AsNeeded(64))
        .unwrap_err()
        .to_string();
    assert!(e.contains("left shift"), "{e}");
    // The shipped file with the host removed.
    let mut c = chip.clone();
    c.host = None;
    let path = circle(ObjectKind::Planar, 10);
    let e = build(&c, None, &deployment(ObjectKind::Planar, rho_for(&path)))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("host"), "{e}");
}

#[test]
fn a_narrow_accumulator_reports_the_worst_case_and_counts_overflows() {
    let chip = chip();
    let path = circle(ObjectKind::Planar, 120);
    for (overflow, name) in [
        (Overflow::Saturate, "saturated"),
        (Overflow::Wrap, "wrapped"),
    ] {
        let mut c = chip.clone();
        let Part::DigitalNeuralUnit(s) = &mut c.part else {
            unreachable!()
        };
        s.accumulator_bits = 16;
        s.bias_bits = 16;
        s.overflow = overflow;
        let mut imp = build(&c, None, &deployment(ObjectKind::Planar, rho_for(&path))).unwrap();
        let warning = imp
            .info()
            .notes
            .iter()
            .find(|n| n.contains("worst-case sum") && n.contains("16 bits"))
            .cloned();
        assert!(
            warning.as_ref().is_some_and(|w| w.contains(name)),
            "{:?}",
            imp.info().notes
        );
        let (rms, _) = position_error_pct(imp.as_mut(), &path, ObjectKind::Planar);
        assert!(rms.is_finite());
        let total = imp.counters().total();
        match overflow {
            Overflow::Saturate => assert!(total.saturations > 0 && total.wraps == 0, "{total:?}"),
            Overflow::Wrap => assert!(total.wraps > 0 && total.saturations == 0, "{total:?}"),
        }
        imp.reset_counters();
        assert_eq!(imp.counters().total().overflows(), 0);
    }
    // The shipped 24-bit accumulator holds every worst case: nothing to count.
    let mut imp = build(&chip, None, &deployment(ObjectKind::Planar, rho_for(&path))).unwrap();
    assert!(
        !imp.info()
            .notes
            .iter()
            .any(|n| n.contains("overflows are possible"))
    );
    position_error_pct(imp.as_mut(), &path, ObjectKind::Planar);
    assert_eq!(imp.counters().total().overflows(), 0);
}

#[test]
fn accuracy_against_the_float_predictor_is_within_the_declared_tolerance() {
    let chip = chip();
    let tau = std::f64::consts::TAU;
    let sinusoid: Vec<Vec<f64>> = (0..200)
        .map(|k| {
            let t = k as f64 * 0.04;
            vec![
                50.0 * t,
                80.0 * (tau * t / 3.0).sin(),
                20.0 * (tau * t / 5.0).sin(),
            ]
        })
        .collect();
    for (name, kind, path) in [
        (
            "circle",
            ObjectKind::Planar,
            circle(ObjectKind::Planar, 200),
        ),
        (
            "circle",
            ObjectKind::Spatial,
            circle(ObjectKind::Spatial, 200),
        ),
        ("sinusoid", ObjectKind::Planar, sinusoid),
    ] {
        let mut imp = build(&chip, None, &deployment(kind, rho_for(&path))).unwrap();
        let (rms, max) = position_error_pct(imp.as_mut(), &path, kind);
        let tol = imp.info().tolerance;
        eprintln!(
            "{name} {kind:?}: position error vs float: rms {rms:.4} %, max {max:.4} % of range"
        );
        assert_eq!(imp.counters().total().overflows(), 0);
        assert!(
            rms <= tol.position_rms_pct && max <= tol.position_max_pct,
            "{rms} {max}"
        );
        // and not trivially: 8-bit words do lose something
        assert!(rms > 0.0);
    }
}

// ---------------------------------------------------------------------------
// Property tests

fn random_network(shape: &[usize], seed: u64, scale: f64) -> Network {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let layers = shape
        .windows(2)
        .map(|w| {
            let rows: Vec<Vec<f64>> = (0..w[1])
                .map(|_| (0..w[0]).map(|_| rng.random_range(-scale..scale)).collect())
                .collect();
            let biases: Vec<f64> = (0..w[1]).map(|_| rng.random_range(-scale..scale)).collect();
            Layer::from_rows(&rows, &biases).unwrap()
        })
        .collect();
    Network::from_layers(layers).unwrap()
}

fn arb_spec() -> impl Strategy<Value = DigitalUnitSpec> {
    (
        (4u32..=12, 3u32..=12, 0u32..=10, 0u32..=3),
        (2u32..=9, 0u32..=4, 0u32..=2, 0usize..3, any::<bool>()),
        (4u32..=32, 4u32..=32),
    )
        .prop_map(
            |(
                (ib, wb, acc_extra, ob_less),
                (index_bits, span, fx_less, rounding, wrap),
                (ui, un),
            )| {
                let mut s = spec_of(&chip());
                s.input_bits = ib;
                s.weight_bits = wb;
                s.accumulator_bits = ib + wb + acc_extra;
                s.bias_bits = s.accumulator_bits;
                s.activation.output_bits = (ib - ob_less.min(ib - 2)).max(2);
                s.activation.index_bits = index_bits;
                s.activation.span_log2 = span;
                s.input_frac_bits = (ib - 1).saturating_sub(fx_less);
                s.rounding = [
                    Rounding::Truncate,
                    Rounding::RoundHalfUp,
                    Rounding::RoundHalfEven,
                ][rounding];
                s.overflow = if wrap {
                    Overflow::Wrap
                } else {
                    Overflow::Saturate
                };
                s.inputs = ui;
                s.nodes = un;
                s
            },
        )
}

fn arb_shape() -> impl Strategy<Value = Vec<usize>> {
    prop::collection::vec(1usize..=70, 0..=2).prop_map(|hidden| {
        let mut s = vec![3];
        s.extend(hidden);
        s.push(1);
        s
    })
}

/// Runs the mapped array and the direct evaluator on random input words;
/// outputs and every counter must agree. Returns the overflows seen.
fn check_bit_exact(
    spec: &DigitalUnitSpec,
    network: &Network,
    modules: usize,
    seed: u64,
) -> Result<u64> {
    let mut array = CnuArray::with_network(spec, network, modules, Parts::AsNeeded(100_000))?;
    let direct_net = array.network().clone();
    let direct = DirectEvaluator::new(&direct_net);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let top = 1i64 << (spec.input_bits - 1);
    let mut out = Vec::new();
    let mut overflows = 0;
    for _ in 0..4 {
        let words: Vec<i64> = (0..3 * modules)
            .map(|_| rng.random_range(-top..top))
            .collect();
        array.reset_counters();
        array.run_words(&words, &mut out)?;
        let mut counters = Counters::default();
        let mut expected = Vec::new();
        for m in 0..modules {
            expected.extend(direct.evaluate(&words[3 * m..3 * m + 3], &mut counters)?);
        }
        assert_eq!(out, expected, "outputs differ");
        for (stage, c) in &counters.stages {
            assert_eq!(array.counters().stages.get(stage), Some(c), "{stage}");
        }
        overflows += counters.total().overflows();
    }
    Ok(overflows)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_mapped_cascaded_array_agrees_bit_for_bit_with_the_direct_evaluator(
        spec in arb_spec(),
        shape in arb_shape(),
        modules in 1usize..=6,
        scale in prop::sample::select(vec![0.3, 1.0, 4.0, 40.0]),
        seed in any::<u64>(),
    ) {
        let network = random_network(&shape, seed, scale);
        match check_bit_exact(&spec, &network, modules, seed ^ 0x5eed) {
            Ok(_) => {}
            // Refusals are allowed (a table finer than the accumulator), panics are not.
            Err(Error::Unsupported(m)) => prop_assert!(m.contains("shift"), "{}", m),
            Err(e) => prop_assert!(false, "{}", e),
        }
    }

    #[test]
    fn mapping_places_every_weight_once_within_capacity(
        shape in arb_shape(),
        modules in 1usize..=18,
        ui in 1usize..=32,
        un in 1usize..=32,
    ) {
        let m = Mapping::new(modules, &shape, ui, un).unwrap();
        let mut placed: HashMap<(usize, usize, usize, usize), usize> = HashMap::new();
        for (k, layer) in m.layers.iter().enumerate() {
            for chain in &layer.chains {
                prop_assert!(chain.nodes.len() <= un, "chain over its node slots");
                prop_assert!(!chain.units.is_empty());
                for (pos, &id) in chain.units.iter().enumerate() {
                    let unit = &m.units[id];
                    prop_assert_eq!(unit.slots.len(), ui);
                    prop_assert_eq!((unit.layer, unit.position), (k, pos));
                    for node in &chain.nodes {
                        for input in unit.slots.iter().flatten() {
                            if input.module == node.module {
                                *placed.entry((node.module, k, node.index, input.index)).or_default() += 1;
                            }
                        }
                    }
                }
            }
        }
        let weights: usize = shape.windows(2).map(|w| modules * w[0] * w[1]).sum();
        prop_assert_eq!(placed.len(), weights, "every weight placed");
        prop_assert!(placed.values().all(|&n| n == 1), "no weight twice");
        prop_assert!(m.unit_count() <= m.unshared_bound(), "{} > {}", m.unit_count(), m.unshared_bound());
        prop_assert!(m.unit_count() >= m.weight_bound());
    }
}

#[test]
fn a_cascade_wider_than_one_unit_is_bit_exact_with_saturation() {
    // 3-70-40-1: 70 inputs chain three units, 40 nodes two chains; weights
    // large enough that a 16-bit accumulator saturates on the way.
    let mut spec = spec_of(&chip());
    spec.accumulator_bits = 16;
    spec.bias_bits = 16;
    let network = random_network(&[3, 70, 40, 1], 7, 1.5);
    let mut array = CnuArray::with_network(&spec, &network, 5, Parts::AsNeeded(1000)).unwrap();
    assert!(array.mapping().layers[1].longest_chain() >= 3);
    assert!(array.mapping().layers[1].chains.len() >= 2);
    let overflows = check_bit_exact(&spec, &network, 5, 11).unwrap();
    assert!(overflows > 0, "the test must exercise saturation");
    // The array also serves the accelerator interface of the host adapter.
    let mut outputs = vec![0.0; 5];
    let mut cost = Default::default();
    NeuralAccelerator::evaluate(&mut array, &[[0.1, -0.2, 0.3]; 5], &mut outputs, &mut cost)
        .unwrap();
    assert!(outputs.iter().all(|o| o.abs() <= 1.0));
}

/// One layer of a mapping, as [`MappingReport`] sums it up.
#[derive(Debug)]
struct LayerReport {
    units: usize,
    longest_chain: usize,
    bus_cycles: u64,
    /// Largest magnitude a partial sum can reach, and the bits it needs.
    worst_case_sum: (i64, u32),
}

/// What the mapping of a deployment onto CNU units comes to, read from the
/// array's public accessors (mapping, timing, integer network, part).
#[derive(Debug)]
struct MappingReport {
    modules: usize,
    units: usize,
    units_allowed: u32,
    layers: Vec<LayerReport>,
    latency_seconds: f64,
    steps_per_second: f64,
    bottleneck: String,
    rated_patterns_per_second: f64,
    accumulator_bits: u32,
    warnings: Vec<String>,
}

fn mapping_report(
    spec: &DigitalUnitSpec,
    chip: &ChipFile,
    deployment: &Deployment,
) -> Result<MappingReport> {
    let array = CnuArray::new(spec, chip, None, deployment)?;
    let t = array.timing();
    let layers = array
        .mapping()
        .layers
        .iter()
        .zip(&array.network().layers)
        .enumerate()
        .map(|(k, (l, q))| LayerReport {
            units: l.units(),
            longest_chain: l.longest_chain(),
            bus_cycles: t.bus_cycles[k],
            worst_case_sum: (q.worst_case_sum, q.worst_case_bits),
        })
        .collect();
    Ok(MappingReport {
        modules: array.modules(),
        units: array.mapping().unit_count(),
        units_allowed: chip.parts.max(),
        layers,
        latency_seconds: t.latency_seconds(),
        steps_per_second: t.steps_per_second(),
        bottleneck: t.bottleneck.clone(),
        rated_patterns_per_second: array.spec().rated_patterns_per_second(),
        accumulator_bits: array.spec().accumulator_bits,
        warnings: array.network().warnings.clone(),
    })
}

#[test]
fn the_mapping_report_gives_units_latency_and_throughput() {
    let chip = chip();
    let spec = spec_of(&chip);
    let path = circle(ObjectKind::Spatial, 10);
    let r = mapping_report(
        &spec,
        &chip,
        &deployment(ObjectKind::Spatial, rho_for(&path)),
    )
    .unwrap();
    assert_eq!((r.modules, r.units, r.units_allowed), (18, 42, 64));
    let units: Vec<usize> = r.layers.iter().map(|l| l.units).collect();
    assert_eq!(units, [12, 18, 12]);
    assert_eq!(r.layers[2].longest_chain, 2);
    assert!(
        r.layers
            .iter()
            .all(|l| l.worst_case_sum.1 <= r.accumulator_bits)
    );
    // 18 x 20 = 360 words on the bus into layer 2 (one clock each) take
    // longer than a unit's 256 clocks: the shared bus limits the spatial pipeline.
    assert_eq!(r.layers[1].bus_cycles, 360);
    assert!(
        r.bottleneck.contains("bus into layer 2"),
        "{}",
        r.bottleneck
    );
    assert!((r.steps_per_second - spec.timing.clock_hz / 360.0).abs() < 1e-6);
    assert!(r.steps_per_second < r.rated_patterns_per_second);
    assert!(r.latency_seconds > 0.0 && r.warnings.is_empty(), "{r:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Any chip-file values near and beyond the limits: refused by field,
    /// refused at build, or run; never a panic, whatever the inputs.
    #[test]
    fn arbitrary_unit_parameters_never_panic(
        words in (1u32..=17, 1u32..=17, -1i32..=30, 0u32..=4, 0u32..=8),
        table in (1u32..=17, 0u32..=17, 0u32..=3, 0u32..=64),
        sizes in (0u32..=40, 0u32..=40),
        clock in prop::sample::select(vec![0.0, 1e3, 25e6, 25e6, 25e6, f64::INFINITY]),
        x in prop::sample::select(vec![0.0, 0.5, -0.99, 1.0, 7.5, -1e9, f64::INFINITY, f64::NAN]),
    ) {
        let (ib, wb, acc_extra, bias_less, fx_less) = words;
        let (index_bits, span, out_less, shift_max) = table;
        let mut s = spec_of(&chip());
        s.input_bits = ib;
        s.weight_bits = wb;
        s.accumulator_bits = (ib + wb).saturating_add_signed(acc_extra);
        s.bias_bits = s.accumulator_bits.saturating_sub(bias_less);
        s.input_frac_bits = ib.saturating_sub(fx_less);
        s.activation.index_bits = index_bits;
        s.activation.span_log2 = span;
        s.activation.output_bits = (ib + 1).saturating_sub(out_less);
        s.activation.shift_max = shift_max;
        (s.inputs, s.nodes) = sizes;
        s.timing.clock_hz = clock;
        if s.validate("test", "digital").is_err() {
            return Ok(());
        }
        let network = default_model().unwrap().1;
        let Ok(mut array) = CnuArray::with_network(&s, &network, 9, Parts::AsNeeded(10_000)) else {
            return Ok(());
        };
        let mut outputs = vec![0.0; 9];
        let mut cost = Default::default();
        NeuralAccelerator::evaluate(&mut array, &[[x, -x, 0.25]; 9], &mut outputs, &mut cost).unwrap();
        prop_assert!(outputs.iter().all(|o| o.abs() <= 1.0));
        prop_assert!(array.timing().steps_per_second() > 0.0);
    }
}

#[test]
fn the_integer_network_converges_to_the_float_one_as_words_widen() {
    use anticipator::hardware::digital::QuantizedNetwork;
    use anticipator::hardware::digital::array::training_set_error;
    let network = default_model().unwrap().1;
    let mut previous = f64::MAX;
    for bits in [6u32, 8, 10, 12, 16] {
        let mut s = spec_of(&chip());
        s.input_bits = bits;
        s.weight_bits = bits;
        s.activation.output_bits = bits;
        s.activation.index_bits = bits;
        s.input_frac_bits = bits - 1;
        s.accumulator_bits = 40;
        s.bias_bits = 40;
        let q = QuantizedNetwork::new(&s, &network).unwrap();
        let (rms, max) = training_set_error(&q, &network).unwrap();
        assert!(rms < previous, "{bits} bits: {rms} not below {previous}");
        previous = rms;
        if bits == 16 {
            assert!(rms < 2e-4 && max < 1e-3, "{rms} {max}");
        }
    }
}

#[test]
fn narrower_words_declare_a_wider_tolerance_and_keep_it() {
    let path = circle(ObjectKind::Planar, 200);
    let mut c = chip();
    let Part::DigitalNeuralUnit(s) = &mut c.part else {
        unreachable!()
    };
    s.input_bits = 6;
    s.weight_bits = 6;
    s.activation.output_bits = 6;
    s.activation.index_bits = 6;
    s.input_frac_bits = 5;
    let mut imp = build(&c, None, &deployment(ObjectKind::Planar, rho_for(&path))).unwrap();
    let tol = imp.info().tolerance;
    let paper = anticipator::hardware::digital::array::PAPER_LIKE_TOLERANCE;
    assert!(
        tol.position_rms_pct > 2.0 * paper.position_rms_pct,
        "{tol:?}"
    );
    let (rms, max) = position_error_pct(imp.as_mut(), &path, ObjectKind::Planar);
    assert!(rms > 0.1, "6-bit words must lose visibly: {rms}");
    assert!(rms <= tol.position_rms_pct && max <= tol.position_max_pct);
    // The shipped file declares the paper-like tolerance itself.
    let imp = build(
        &chip(),
        None,
        &deployment(ObjectKind::Planar, rho_for(&path)),
    )
    .unwrap();
    assert_eq!(imp.info().tolerance, paper);
}

#[test]
fn golden_vectors_are_written_and_verified_and_a_changed_value_is_found() {
    use anticipator::hardware::golden::{verify, write as write_vectors};
    let chip = ChipFile::load(Path::new(CHIP)).unwrap();
    let path = circle(ObjectKind::Planar, 10);
    let dir = tempfile::tempdir().unwrap();
    let network = default_model().unwrap().1;
    let written = write_vectors(&chip, &network, &path, 0.04, &rho_for(&path), dir.path()).unwrap();
    assert!(written.tables >= 12, "{written:?}");
    let checked = verify(dir.path()).unwrap();
    assert_eq!(checked.tables, written.tables);
    assert_eq!(checked.values, written.values);
    for file in [
        "manifest.json",
        "vectors.h",
        "layer_2.csv",
        "unit_weights.csv",
        "cycles.csv",
    ] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    // 5 full windows x 9 modules of input words; the cycles of every stage.
    let inputs = std::fs::read_to_string(dir.path().join("input_words.csv")).unwrap();
    assert_eq!(inputs.lines().count(), 1 + 5 * 9);
    let cycles = std::fs::read_to_string(dir.path().join("cycles.csv")).unwrap();
    assert!(
        cycles
            .lines()
            .nth(1)
            .unwrap()
            .contains(",27,256,180,256,180,521,9,"),
        "{cycles}"
    );
    // One output word changed: verify names the file, row and column.
    let layer3 = dir.path().join("layer_3.csv");
    let text = std::fs::read_to_string(&layer3).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<i64> = lines[2].split(',').map(|c| c.parse().unwrap()).collect();
    cells[2] += 1;
    lines[2] = cells
        .iter()
        .map(i64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    std::fs::write(&layer3, lines.join("\n") + "\n").unwrap();
    let e = verify(dir.path()).unwrap_err().to_string();
    assert!(
        e.contains("layer_3.csv") && e.contains("row 2") && e.contains("y0"),
        "{e}"
    );
}

#[test]
fn timing_options_of_the_file_change_the_model_as_they_say() {
    let chip = chip();
    let network = default_model().unwrap().1;
    let base = spec_of(&chip);
    // A fixed per-pattern overhead adds to every unit.
    let mut s = base.clone();
    s.timing.pattern_overhead_cycles = 16;
    assert!((s.rated_patterns_per_second() - 25e6 / 272.0).abs() < 1e-6);
    // A sequencer that skips unused slots: layer 1's units (9 of 32 slots
    // used by 3 modules) take 72 clocks; layer 2's (20 slots) 160.
    let mut s = base.clone();
    s.timing.sequence_all_inputs = false;
    let a = CnuArray::with_network(&s, &network, 9, chip.parts).unwrap();
    assert_eq!(a.timing().layer_cycles[0], 9 * 8);
    assert_eq!(a.timing().layer_cycles[1], 20 * 8);
    // Word-parallel at 3.2 MHz: a unit takes 32 clocks, so the 180-word
    // buses limit the pipeline.
    let mut s = base.clone();
    s.timing.accumulation = Accumulation::WordParallel;
    s.timing.clock_hz = 3.2e6;
    let a = CnuArray::with_network(&s, &network, 9, chip.parts).unwrap();
    assert_eq!(a.timing().interval_cycles, 180);
    assert!(a.timing().bottleneck.contains("bus"));
    assert_eq!(
        a.timing().latency_cycles(),
        27 + 32 + 180 + 32 + 180 + (2 * 32 + 9) + 9
    );
    // Slower partial-sum links lengthen the chained layer only.
    let mut s = base.clone();
    s.timing.partial_sum_word_cycles = 10;
    let a = CnuArray::with_network(&s, &network, 9, chip.parts).unwrap();
    assert_eq!(a.timing().layer_cycles, [256, 256, 2 * 256 + 3 * 10]);
}
