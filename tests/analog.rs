//! Integration tests of the analog model: the shipped chip files, agreement
//! with the f64 predictor under ideal settings, quantisation and noise
//! statistics, the mapping, timing, the studies, and bad input.

use std::path::{Path, PathBuf};

use anticipator::hardware::analog::circuit::{ChipInstance, FixedPattern};
use anticipator::hardware::analog::mapping::{ArrayKind, Site, Synapse, plan};
use anticipator::hardware::analog::{AnalogArraySpec, build_board};
use anticipator::hardware::chip_file::{ChipFile, Parts};
use anticipator::hardware::{Deployment, Implementation, Part, build};
use anticipator::motion::scenario::modulated_circle_path;
use anticipator::net::{Layer, Network, default_model};
use anticipator::predict::{FloatPredictor, ObjectKind, Prediction, Rho, RhoTable, Window};
use anticipator::studies::analog::{self as studies, Spread};
use anticipator::studies::retrain::{self, RetrainSettings};

fn chip_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("chips")
        .join(name)
}

fn etann() -> ChipFile {
    ChipFile::load(&chip_path("intel-80170nx.ron"))
        .expect("shipped chip file loads")
        .chip
}

fn spec_mut(chip: &mut ChipFile) -> &mut AnalogArraySpec {
    match &mut chip.part {
        Part::AnalogArray(s) => s,
        _ => panic!("not analog"),
    }
}

fn spec(chip: &ChipFile) -> &AnalogArraySpec {
    match &chip.part {
        Part::AnalogArray(s) => s,
        _ => panic!("not analog"),
    }
}

/// No noise, no mismatch, no drift, 52-bit weights and converters.
fn ideal() -> ChipFile {
    let mut chip = etann();
    let s = spec_mut(&mut chip);
    s.weight_bits = 52;
    s.programming_error_sigma_fs = 0.0;
    s.programming_error_column_sigma_fs = 0.0;
    s.read_noise_sigma_swing = 0.0;
    s.neuron_gain_sigma = 0.0;
    s.input_offset_sigma = 0.0;
    s.multiplier_nonlinearity = 0.0;
    *s.transfer_curve = anticipator::hardware::analog::TransferCurve::Logistic;
    s.dac.bits = 52;
    s.dac.noise_sigma_lsb = 0.0;
    s.adc.bits = 52;
    s.adc.noise_sigma_lsb = 0.0;
    chip
}

fn deployment(kind: ObjectKind, seed: u64) -> Deployment {
    let (_, network) = default_model().unwrap();
    Deployment {
        network,
        kind,
        period: 0.04,
        rho: RhoTable::uniform(kind.dofs().len(), Rho::uniform(22.5)),
        seed,
    }
}

fn path(kind: ObjectKind, steps: usize) -> Vec<Vec<f64>> {
    modulated_circle_path(kind, steps, 0.04)
}

#[test]
fn both_chip_files_load_and_differ_only_in_layer_time() {
    let derived = etann();
    let paper = ChipFile::load(&chip_path("intel-80170nx-paper-timing.ron"))
        .unwrap()
        .chip;
    assert_eq!(spec(&derived).layer_time_s, 3e-6);
    assert_eq!(spec(&paper).layer_time_s, 3e-3);
    let mut p = spec(&paper).clone();
    p.layer_time_s = spec(&derived).layer_time_s;
    assert_eq!(&p, spec(&derived));
}

#[test]
fn ideal_settings_match_the_float_predictor_within_1e_9() {
    for kind in [ObjectKind::Planar, ObjectKind::Spatial] {
        let chip = ideal();
        let d = deployment(kind, 3);
        let mut imp = build(&chip, None, &d).unwrap();
        let reference = FloatPredictor::new(&d.network, d.rho.clone(), d.period).unwrap();
        let dofs = kind.dofs().len();
        let mut w = Window::new(kind);
        let (mut a, mut b) = (Prediction::new(dofs), Prediction::new(dofs));
        let mut worst = 0.0f64;
        for s in path(kind, 120) {
            w.push(&s).unwrap();
            if !w.is_full() {
                continue;
            }
            imp.predict(&w, &mut a).unwrap();
            reference.predict(&w, &mut b).unwrap();
            for i in 0..dofs {
                worst = worst
                    .max((a.position[i] - b.position[i]).abs())
                    .max((a.velocity[i] - b.velocity[i]).abs() * d.period)
                    .max((a.acceleration[i] - b.acceleration[i]).abs() * d.period * d.period);
            }
        }
        assert!(worst < 1e-9, "{kind:?}: {worst}");
        assert!(imp.counters().total().is_clean(), "{:?}", imp.counters());
    }
}

#[test]
fn dac_and_adc_quantisation_give_step_over_sqrt_12() {
    let chip = etann();
    let s = spec(&chip);
    let n = 20_000;
    let (mut dac_sq, mut dac_max, mut adc_sq) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..n {
        // An irrational stride covers the steps uniformly.
        let x = -0.9 + 1.8 * ((k as f64 * 0.618_033_988_75) % 1.0);
        let (v, clip) = ChipInstance::dac(s, x, 0.0);
        assert!(!clip);
        let e = v * s.dac.range / s.input_range - x;
        dac_sq += e * e;
        dac_max = dac_max.max(e.abs());
        let u = (k as f64 * 0.618_033_988_75) % 1.0;
        let e = ChipInstance::adc(s, u, 0.0).0 - u;
        adc_sq += e * e;
    }
    let dac_rms = (dac_sq / n as f64).sqrt();
    let predicted = s.dac_step() / 12f64.sqrt();
    assert!(
        (dac_rms / predicted - 1.0).abs() < 0.03,
        "{dac_rms} vs {predicted}"
    );
    assert!(dac_max <= 0.5 * s.dac_step() * (1.0 + 1e-9));
    let adc_rms = (adc_sq / n as f64).sqrt();
    let predicted = s.adc_step() / 12f64.sqrt();
    assert!(
        (adc_rms / predicted - 1.0).abs() < 0.03,
        "{adc_rms} vs {predicted}"
    );
}

#[test]
fn fixed_pattern_draws_over_seeds_match_the_configured_sigmas() {
    let chip = etann();
    let s = spec(&chip);
    let n = 3000;
    let (mut g, mut o, mut p) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 0..n as u64 {
        let f = FixedPattern::new(seed);
        g.push(s.neuron_gain_sigma * f.neuron_gain(0, 7));
        o.push(s.input_offset_sigma * f.neuron_offset(0, 7));
        p.push(
            s.programming_error_sigma_fs
                * f.programming_error(Synapse {
                    chip: 0,
                    array: ArrayKind::Feedback,
                    row: 3,
                    column: 7,
                }),
        );
    }
    let sd = |xs: &[f64]| {
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
    };
    for (name, xs, sigma) in [
        ("gain", &g, s.neuron_gain_sigma),
        ("offset", &o, s.input_offset_sigma),
        ("programming", &p, s.programming_error_sigma_fs),
    ] {
        let r = sd(xs) / sigma;
        assert!((r - 1.0).abs() < 0.06, "{name}: {r}");
    }
    // Every built instance: the deviations of its programmed weights and
    // bias rows from their targets, its neuron gains and offsets, against
    // the sigmas read from the chip file's text.
    let file = FileSigmas::read();
    let insts: Vec<ChipInstance> = (0..4).map(|k| built(s, 18, 300 + k)).collect();
    programming_spread(&insts, s.weight_max, &file).unwrap();
    neuron_spread(&insts, s, &file).unwrap();
    // Mutations: each sigma mis-applied by x1.3 in the built instances must
    // fail the same comparator held to the file's numbers.
    let mutated = |f: &dyn Fn(&mut AnalogArraySpec)| -> Vec<ChipInstance> {
        let mut m = s.clone();
        f(&mut m);
        (0..4).map(|k| built(&m, 18, 300 + k)).collect()
    };
    let e = programming_spread(
        &mutated(&|m| m.programming_error_sigma_fs *= 1.3),
        s.weight_max,
        &file,
    );
    assert!(e.is_err(), "synapse sigma x1.3 passed");
    let e = programming_spread(
        &mutated(&|m| m.programming_error_column_sigma_fs *= 1.3),
        s.weight_max,
        &file,
    );
    assert!(e.is_err(), "column sigma x1.3 passed");
    let e = neuron_spread(&mutated(&|m| m.neuron_gain_sigma *= 1.3), s, &file);
    assert!(e.is_err(), "gain sigma x1.3 passed");
    let e = neuron_spread(&mutated(&|m| m.input_offset_sigma *= 1.3), s, &file);
    assert!(e.is_err(), "offset sigma x1.3 passed");
    let e = neuron_spread(&mutated(&|m| m.input_offset_sigma /= 1.3), s, &file);
    assert!(e.is_err(), "offset sigma / 1.3 passed");
}

/// The sigmas of the shipped chip file, read from its text (not through
/// the model's types), by field name.
struct FileSigmas {
    synapse: f64,
    column: f64,
    gain: f64,
    offset: f64,
    drift_synapse: f64,
    drift_column: f64,
    decay: f64,
    law: String,
}

impl FileSigmas {
    fn read() -> Self {
        let text = std::fs::read_to_string(chip_path("intel-80170nx.ron")).unwrap();
        let field = |name: &str| -> String {
            let key = format!("{name}:");
            let line = text
                .lines()
                .find(|l| l.trim_start().starts_with(&key))
                .unwrap_or_else(|| panic!("{name} not in the chip file"));
            line.trim_start()[key.len()..]
                .trim()
                .trim_end_matches(',')
                .to_string()
        };
        let num = |name: &str| -> f64 { field(name).parse().unwrap() };
        FileSigmas {
            synapse: num("programming_error_sigma_fs"),
            column: num("programming_error_column_sigma_fs"),
            gain: num("neuron_gain_sigma"),
            offset: num("input_offset_sigma"),
            drift_synapse: num("synapse_sigma_fs_at_one_year"),
            drift_column: num("column_sigma_fs_at_one_year"),
            decay: num("decay_at_one_year"),
            law: field("law"),
        }
    }
}

/// `network` placed for `modules` modules and programmed into the instance
/// of `seed` of `s`.
fn built(s: &AnalogArraySpec, modules: usize, seed: u64) -> ChipInstance {
    let (_, network) = default_model().unwrap();
    let mapping = plan(&network.shape(), modules, s, Parts::AsNeeded(8)).unwrap();
    ChipInstance::new(s, &network, &mapping, seed).unwrap()
}

/// The two-sided band of `chi2(dof) / dof` at 4.5 standard deviations
/// (Wilson-Hilferty: `chi2/dof ~ (1 - a + z sqrt(a))^3`, `a = 2 / (9 dof)`;
/// a false failure about once in 150,000 seeds).
fn chi_square_band(dof: f64) -> (f64, f64) {
    let (z, a) = (4.5, 2.0 / (9.0 * dof));
    (
        (1.0 - a - z * a.sqrt()).powi(3),
        (1.0 - a + z * a.sqrt()).powi(3),
    )
}

/// Columns of deviations `d = sigma z_s + column z_c` (one `Vec` per
/// column, clipped cells left out) against a per-synapse sigma and a
/// per-column sigma, both absolute: the within-column sum of squares over
/// `sigma^2` is chi-square with `sum (n - 1)` degrees of freedom, and each
/// column mean over `sqrt(column^2 + sigma^2 / n)` is a unit normal, so
/// their squares sum to a chi-square with one degree per column.
fn column_spread(name: &str, columns: &[Vec<f64>], sigma: f64, column: f64) -> Result<(), String> {
    let (mut within, mut within_dof, mut means, mut cols) = (0.0f64, 0usize, 0.0f64, 0usize);
    for c in columns.iter().filter(|c| c.len() >= 2) {
        let n = c.len();
        let mean = c.iter().sum::<f64>() / n as f64;
        within += c.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        within_dof += n - 1;
        means += mean * mean / (column * column + sigma * sigma / n as f64);
        cols += 1;
    }
    let check = |what: &str, ratio: f64, dof: usize| {
        let (lo, hi) = chi_square_band(dof as f64);
        if ratio < lo || ratio > hi {
            Err(format!(
                "{name} {what}: sample variance / file's = {ratio:.4}, outside {lo:.4}..{hi:.4} ({dof} dof)"
            ))
        } else {
            Ok(())
        }
    };
    check(
        "per synapse",
        within / (sigma * sigma) / within_dof as f64,
        within_dof,
    )?;
    check("per column", means / cols as f64, cols)
}

/// Every signal synapse and bias row of every instance, one column per
/// (module, layer, neuron): programmed minus target (chip units, age 0),
/// against the file's programming sigmas (fractions of `weight_max`).
fn programming_spread(
    insts: &[ChipInstance],
    weight_max: f64,
    file: &FileSigmas,
) -> Result<(), String> {
    let mut columns = Vec::new();
    for inst in insts {
        for m in 0..inst.modules() {
            for l in 0..3 {
                let (w, t) = (inst.chip_weights(m, l), inst.targets(m, l).0);
                let (bw, bt) = (inst.bias_row_weights(m, l), inst.bias_row_targets(m, l));
                let inputs = w.len() / bt.len();
                for i in 0..bt.len() {
                    let cells = (0..inputs)
                        .map(|j| (w[i * inputs + j], t[i * inputs + j]))
                        .chain(bw[i].iter().copied().zip(bt[i].iter().copied()));
                    columns.push(
                        cells
                            .filter(|(x, _)| x.abs() < weight_max)
                            .map(|(x, t)| x - t)
                            .collect(),
                    );
                }
            }
        }
    }
    column_spread(
        "programming error",
        &columns,
        file.synapse * weight_max,
        file.column * weight_max,
    )
}

/// The neurons' gain errors (relative) and input-referred offsets (over
/// `input_range * weight_max`, the file's unit) against the file's sigmas:
/// mean-zero draws, so `sum x^2 / sigma^2` is chi-square with one degree
/// per neuron. Layers 1 and 3 are distinct neurons (2 re-uses 1's).
fn neuron_spread(
    insts: &[ChipInstance],
    s: &AnalogArraySpec,
    file: &FileSigmas,
) -> Result<(), String> {
    let (mut g, mut o) = (Vec::new(), Vec::new());
    for inst in insts {
        for m in 0..inst.modules() {
            for l in [0, 2] {
                g.extend(
                    inst.neuron_gains(m, l)
                        .iter()
                        .map(|x| x / s.sigmoid_gain - 1.0),
                );
                o.extend(
                    inst.neuron_offsets(m, l)
                        .iter()
                        .map(|x| x / (s.input_range * s.weight_max)),
                );
            }
        }
    }
    for (name, xs, sigma) in [("gain", &g, file.gain), ("offset", &o, file.offset)] {
        let ratio = xs.iter().map(|x| (x / sigma).powi(2)).sum::<f64>() / xs.len() as f64;
        let (lo, hi) = chi_square_band(xs.len() as f64);
        if ratio < lo || ratio > hi {
            return Err(format!(
                "{name}: sample variance / file's = {ratio:.4}, outside {lo:.4}..{hi:.4} ({} neurons)",
                xs.len()
            ));
        }
    }
    Ok(())
}

/// The signal weights and the bias rows of one layer, chip units.
type LayerWeights = (Vec<f64>, Vec<Vec<f64>>);

/// The drift of every instance from age 0 to `age` (Linear law at the
/// reference temperature: factor `f = age`): `W(t) - W(0) (1 - decay f)`,
/// cells clipped at either age left out, one column per neuron, against
/// the file's drift sigmas times `f` (fractions of `weight_max`).
fn drift_spread(
    insts: &mut [ChipInstance],
    age: f64,
    weight_max: f64,
    file: &FileSigmas,
) -> Result<(), String> {
    let mut columns = Vec::new();
    for inst in insts.iter_mut() {
        inst.set_age(0.0);
        let fresh: Vec<Vec<LayerWeights>> = (0..inst.modules())
            .map(|m| {
                (0..3)
                    .map(|l| {
                        (
                            inst.chip_weights(m, l).to_vec(),
                            inst.bias_row_weights(m, l),
                        )
                    })
                    .collect()
            })
            .collect();
        inst.set_age(age);
        for (m, layers) in fresh.iter().enumerate() {
            for (l, (w0, b0)) in layers.iter().enumerate() {
                let (w1, b1) = (inst.chip_weights(m, l), inst.bias_row_weights(m, l));
                let inputs = w0.len() / b0.len();
                for i in 0..b0.len() {
                    let cells = (0..inputs)
                        .map(|j| (w0[i * inputs + j], w1[i * inputs + j]))
                        .chain(b0[i].iter().copied().zip(b1[i].iter().copied()));
                    columns.push(
                        cells
                            .filter(|(a, b)| a.abs() < weight_max && b.abs() < weight_max)
                            .map(|(a, b)| b - a * (1.0 - file.decay * age))
                            .collect(),
                    );
                }
            }
        }
        inst.set_age(0.0);
    }
    column_spread(
        "drift",
        &columns,
        file.drift_synapse * age * weight_max,
        file.drift_column * age * weight_max,
    )
}

#[test]
fn drift_moves_weights_by_the_configured_sigma_per_year() {
    let chip = etann();
    let s = spec(&chip);
    let d = deployment(ObjectKind::Spatial, 77);
    let mapping = plan(&d.network.shape(), 18, s, chip.parts).unwrap();
    let mut inst = ChipInstance::new(s, &d.network, &mapping, 77).unwrap();
    let age = 2.0;
    let mut shifts = Vec::new();
    for m in 0..18 {
        for l in 0..3 {
            let (a, _) =
                anticipator::hardware::analog::circuit::input_affine(s, l, inst.layer1_volts());
            let to_chip = a / s.sigmoid_gain;
            inst.set_age(0.0);
            let w0 = inst.network_weights(m, l);
            inst.set_age(age);
            let w1 = inst.network_weights(m, l);
            for (x0, x1) in w0.iter().zip(&w1) {
                // Remove the systematic shrink, keep the random part, in chip units.
                let random = (x1 - x0 * (1.0 - s.drift.decay_at_one_year * age)) * to_chip;
                shifts.push(random);
            }
        }
    }
    let n = shifts.len() as f64;
    let mean = shifts.iter().sum::<f64>() / n;
    let sd = (shifts.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let expected = s.drift.synapse_sigma_fs_at_one_year * age * s.weight_max;
    assert!(
        (sd / expected - 1.0).abs() < 0.05,
        "{sd} vs {expected} over {n} weights"
    );
    assert!(mean.abs() < 4.0 * expected / n.sqrt(), "{mean}");
    // Every synapse and bias row of built instances, against the sigmas
    // read from the chip file's text, per synapse and per column.
    let file = FileSigmas::read();
    assert_eq!(file.law, "Linear", "the comparator assumes f = age");
    let mut insts: Vec<ChipInstance> = (0..4).map(|k| built(s, 18, 500 + k)).collect();
    drift_spread(&mut insts, age, s.weight_max, &file).unwrap();
    for (name, f) in [
        (
            "synapse drift sigma x1.3",
            &(|m: &mut AnalogArraySpec| m.drift.synapse_sigma_fs_at_one_year *= 1.3)
                as &dyn Fn(&mut AnalogArraySpec),
        ),
        ("column drift sigma x1.3", &|m| {
            m.drift.column_sigma_fs_at_one_year *= 1.3
        }),
        ("synapse drift sigma / 1.3", &|m| {
            m.drift.synapse_sigma_fs_at_one_year /= 1.3
        }),
    ] {
        let mut m = s.clone();
        f(&mut m);
        let mut insts: Vec<ChipInstance> = (0..4).map(|k| built(&m, 18, 500 + k)).collect();
        assert!(
            drift_spread(&mut insts, age, s.weight_max, &file).is_err(),
            "{name} passed"
        );
    }
}

#[test]
fn same_seed_same_bits_other_seed_other_chip() {
    let chip = etann();
    let run = |seed| {
        let d = deployment(ObjectKind::Planar, seed);
        studies::accuracy_loss(&chip, &d, &path(ObjectKind::Planar, 60), None).unwrap()
    };
    let (a, b, c) = (run(5), run(5), run(6));
    assert_eq!(a, b);
    assert_ne!(a.position_rms_pct, c.position_rms_pct);
}

#[test]
fn doubling_layer_time_doubles_the_layer_stages_only() {
    let d = deployment(ObjectKind::Planar, 1);
    let stages = |chip: &ChipFile| {
        let mut imp = build(chip, None, &d).unwrap();
        let mut w = Window::new(ObjectKind::Planar);
        for s in path(ObjectKind::Planar, 6) {
            w.push(&s).unwrap();
        }
        imp.predict(&w, &mut Prediction::new(3)).unwrap().stages
    };
    let chip = etann();
    let mut slow = chip.clone();
    spec_mut(&mut slow).layer_time_s *= 2.0;
    let (a, b) = (stages(&chip), stages(&slow));
    assert_eq!(a.len(), b.len());
    let mut layers = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.name, y.name);
        if x.name.starts_with("layer ") {
            layers += 1;
            assert!((y.seconds - 2.0 * x.seconds).abs() < 1e-18, "{}", x.name);
            assert!((x.seconds - 3e-6).abs() < 1e-18);
        } else {
            assert_eq!(x.seconds, y.seconds, "{}", x.name);
        }
    }
    assert_eq!(
        layers, 3,
        "3-20-20-1: input array then two feedback settles"
    );
}

#[test]
fn step_latency_of_both_chip_files() {
    let paper = ChipFile::load(&chip_path("intel-80170nx-paper-timing.ron"))
        .unwrap()
        .chip;
    let d = deployment(ObjectKind::Planar, 1);
    let fast = studies::step_latency(&etann(), &d).unwrap();
    let slow = studies::step_latency(&paper, &d).unwrap();
    // Three settles of 3 us vs 3 ms, all else equal.
    let diff = slow.step_seconds - fast.step_seconds;
    assert!((diff - 3.0 * (3e-3 - 3e-6)).abs() < 1e-12, "{diff}");
    assert!(fast.step_seconds < 1e-3 && slow.step_seconds > 9e-3);
    assert!(fast.to_markdown().contains("| layer 3 | etann |"));
}

#[test]
fn planar_takes_3_chips_and_spatial_6() {
    let chip = etann();
    for (kind, chips) in [(ObjectKind::Planar, 3), (ObjectKind::Spatial, 6)] {
        let imp = build(&chip, None, &deployment(kind, 1)).unwrap();
        assert_eq!(imp.info().parts, chips, "{kind:?}");
        assert!(
            imp.info().notes[0].contains("3 array settles"),
            "{:?}",
            imp.info().notes
        );
    }
}

mod mapping_properties {
    use super::*;
    use proptest::prelude::*;
    use std::collections::{BTreeMap, BTreeSet};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn never_exceeds_the_part_and_places_every_weight_once(
            hidden in proptest::collection::vec(1usize..40, 0..4),
            modules in 1usize..19,
            neurons in 8u32..80,
            rows in 8u32..80,
            max_parts in 1u32..40,
            exactly in proptest::bool::ANY,
        ) {
            let mut chip = etann();
            let s = spec_mut(&mut chip);
            s.neurons = neurons;
            s.signal_rows = rows;
            let s = s.clone();
            let mut shape = vec![3];
            shape.extend(&hidden);
            shape.push(1);
            let parts = if exactly { Parts::Exactly(max_parts) } else { Parts::AsNeeded(max_parts) };
            match plan(&shape, modules, &s, parts) {
                Err(e) => {
                    // Refusals say why.
                    let msg = e.to_string();
                    prop_assert!(msg.contains("neuron") || msg.contains("rows") || msg.contains("chip"), "{}", msg);
                }
                Ok(m) => {
                    prop_assert!(m.chips <= max_parts as usize);
                    if exactly {
                        prop_assert_eq!(m.chips, max_parts as usize);
                    }
                    prop_assert_eq!(m.modules.len(), modules);
                    prop_assert_eq!(m.phases, shape.len() - 1);
                    let placed = m.placed_weights();
                    // Every weight and bias of every module exactly once.
                    let mut refs = BTreeSet::new();
                    for (r, _) in &placed {
                        prop_assert!(refs.insert(*r), "{:?} placed twice", r);
                    }
                    let expected: usize = shape.windows(2).map(|w| (w[0] + 1) * w[1]).sum::<usize>() * modules;
                    prop_assert_eq!(refs.len(), expected);
                    // No synapse holds two weights; rows and columns within the part.
                    let mut sites = BTreeSet::new();
                    let mut columns: BTreeMap<usize, BTreeSet<usize>> = BTreeMap::new();
                    for (_, site) in &placed {
                        prop_assert!(sites.insert(*site), "{:?} used twice", site);
                        match *site {
                            Site::Signal(sy) => {
                                prop_assert!(sy.column < neurons as usize);
                                prop_assert!(sy.row < rows as usize);
                                prop_assert!(sy.chip < m.chips);
                                columns.entry(sy.chip).or_default().insert(sy.column);
                            }
                            Site::Bias { chip, column, .. } => {
                                prop_assert!(column < neurons as usize && chip < m.chips);
                            }
                        }
                    }
                    for cols in columns.values() {
                        prop_assert!(cols.len() <= neurons as usize);
                    }
                    // A column carries at most one feedback layer: in every
                    // feedback phase it reads rows of one layer only.
                    let mut fb_layer: BTreeMap<(usize, usize), (usize, usize)> = BTreeMap::new();
                    for (r, site) in &placed {
                        if let Site::Signal(sy) = site
                            && sy.array == ArrayKind::Feedback
                        {
                            let key = (sy.chip, sy.column);
                            let v = (r.module, r.layer);
                            let old = *fb_layer.entry(key).or_insert(v);
                            prop_assert_eq!(old, v);
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn monte_carlo_reports_mean_p95_worst_over_instances() {
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 42);
    let r = studies::monte_carlo(&chip, &d, &path(ObjectKind::Planar, 80), None, 12).unwrap();
    assert_eq!(r.instances.len(), 12);
    let seeds: std::collections::BTreeSet<u64> = r.instances.iter().map(|a| a.seed).collect();
    assert_eq!(seeds.len(), 12, "each instance from its own seed");
    let rms = &r.position_rms_pct;
    assert!(rms.mean > 0.0 && rms.mean <= rms.p95 && rms.p95 <= rms.worst);
    // With 40 instances the nearest-rank p95 is the 38th of 40, not the
    // worst: the spread is seen.
    let r40 = studies::monte_carlo(&chip, &d, &path(ObjectKind::Planar, 80), None, 40).unwrap();
    let rms = &r40.position_rms_pct;
    assert!(
        rms.mean > 0.0 && rms.mean <= rms.p95 && rms.p95 < rms.worst,
        "{rms:?}"
    );
    let mut v: Vec<f64> = r40.instances.iter().map(|a| a.position_rms_pct).collect();
    v.sort_by(f64::total_cmp);
    assert_eq!((rms.p95, rms.worst), (v[37], v[39]));
    assert_eq!(
        r40.instances[..12],
        r.instances[..],
        "instance k is the same chip"
    );
    assert_eq!(r.chips_used, 3);
    assert_eq!(r.passes_per_step, 3);
    assert!(r.to_markdown().contains("| RMS (worst DOF) |"));
    let json = serde_json::to_string(&r).unwrap();
    assert!(json.contains("\"position_rms_pct\""));
    assert!(r.instances[0].to_markdown().contains("% RMS"));
}

#[test]
fn drift_grows_with_age_and_gives_a_reprogramming_interval() {
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 9);
    let p = path(ObjectKind::Planar, 60);
    let fresh = studies::monte_carlo(&chip, &d, &p, None, 3)
        .unwrap()
        .position_rms_pct
        .worst;
    let budget = 2.0 * fresh;
    let r = studies::drift_study(&chip, &d, &p, None, &[0.0, 1.0, 10.0], budget, 3).unwrap();
    let w: Vec<f64> = r.points.iter().map(|x| x.position_rms_pct.worst).collect();
    assert!(w[2] > w[0], "{w:?}");
    let interval = r
        .reprogramming_interval_years
        .expect("crosses within 100 years");
    assert!(interval > 0.0 && interval < 100.0, "{interval}");
    assert!(r.to_markdown().contains("Reprogram every"));
    assert!(
        serde_json::to_string(&r)
            .unwrap()
            .contains("reprogramming_interval_years")
    );
}

/// The RMS error of `network` programmed on the instance of `seed`
/// against the paper's training targets, every module: measured here with
/// the chip model's own forward pass, apart from the study's bookkeeping.
fn instance_training_rms(chip: &ChipFile, network: &Network, modules: usize, seed: u64) -> f64 {
    use anticipator::hardware::analog::instances::{BareInstance, ChipInLoop};
    let spec = studies::analog_spec(chip).unwrap();
    let mut inst = BareInstance::new(spec, chip, network, modules, seed).unwrap();
    let set = anticipator::net::TrainingSet::paper();
    let (mut sum, mut n) = (0.0, 0usize);
    for m in 0..modules {
        for p in &set.patterns {
            let e = inst.forward(m, p.inputs, None) - p.target;
            sum += e * e;
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

/// Retraining through 3 instances (seed 2024, 30 epochs) at the default
/// rate lowers the mean training RMS of the instances it was tuned through,
/// if only a little (measured: 0.03090 -> 0.03036, 1.7 %; at rate 1.0
/// 0.03024), and stays above the f64 network's own error (0.005). On the
/// held-out instances it does not reliably help (over seeds 1-5 and 2024
/// their change ranges from -4 % to +6 %): each instance's own programming
/// error dominates (`analog error-budget`), so only the report's shape is
/// checked there. Broken case: a rate of 3.0 makes the tuned instances
/// worse (0.03191).
#[test]
fn retraining_through_the_chip_lowers_the_tuned_instances_error() {
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 2024);
    let settings = RetrainSettings {
        tuning_chips: 3,
        held_out_chips: 3,
        epochs: 30,
        ..RetrainSettings::default()
    };
    let p = path(ObjectKind::Planar, 40);
    let modules = d.kind.modules();
    let tuning = studies::instance_seeds(d.seed, 6)[..3].to_vec();
    let mean_rms = |net: &Network| {
        tuning
            .iter()
            .map(|&s| instance_training_rms(&chip, net, modules, s))
            .sum::<f64>()
            / tuning.len() as f64
    };
    let before = mean_rms(&d.network);
    let (r, net) = retrain::retrain(&chip, &d, &p, None, &settings).unwrap();
    let after = mean_rms(&net);
    assert!(after < 0.99 * before, "tuned instances {before} -> {after}");
    assert!(after > r.float_training_rms, "{after} below the f64 floor");
    let overshoot = RetrainSettings {
        learning_rate: 3.0,
        ..settings.clone()
    };
    let (_, bad) = retrain::retrain(&chip, &d, &p, None, &overshoot).unwrap();
    let bad_after = mean_rms(&bad);
    assert!(
        bad_after >= 0.99 * before,
        "rate 3.0 should not help: {before} -> {bad_after}"
    );
    assert!(serde_json::to_string(&r).unwrap().contains("\"after\""));
    let (r2, _) = retrain::retrain(&chip, &d, &p, None, &settings).unwrap();
    assert_eq!(r, r2, "seeded and deterministic");
    // docs/etann.md quotes this measurement (issue 29); a digit changed fails.
    crate::common::check_page(
        "etann.md",
        &[crate::common::quote(
            "retraining lowers the mean training RMS of the 3 instances it was tuned through from ",
            &[format!(
                "{before:.5} to {after:.5} ({:.1} %), and a rate of 3.0 makes them worse ({bad_after:.5};",
                100.0 * (1.0 - after / before)
            )],
        )],
        &[
            ("from 0.03090 to", "from 0.03091 to"),
            ("(1.7 %)", "(1.8 %)"),
        ],
    );
}

#[test]
fn working_range_sets_the_percentages() {
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 4);
    let p = path(ObjectKind::Planar, 60);
    let span = studies::accuracy_loss(&chip, &d, &p, None).unwrap();
    let wide = studies::accuracy_loss(&chip, &d, &p, Some(&[4000.0, 4000.0, 3600.0])).unwrap();
    let narrow = studies::accuracy_loss(&chip, &d, &p, Some(&[400.0, 400.0, 360.0])).unwrap();
    assert!((narrow.position_max_pct / wide.position_max_pct - 10.0).abs() < 1e-9);
    assert!(
        span.position_rms_pct > narrow.position_rms_pct,
        "a 2.4 s path spans less than the working range"
    );
    assert!(narrow.position_rms_pooled_pct <= narrow.position_rms_pct);
}

/// The error budget names the chip file's non-idealities, in order, with
/// `all` last and largest; the converters' lines are what their step and
/// noise predict from the file's numbers. The ADC's error is read directly
/// (network units `2 / (high - low)` per volt): `2 / (2^bits - 1)` steps of
/// the output, RMS `sqrt(1/12 + noise^2)` steps. The DAC's error passes
/// through the network, so it is compared as a ratio to the weight grid's:
/// the DAC step over its half range, `sqrt(1/12 + noise^2)`, against the
/// weight step over `weight_max`, `sqrt(1/12)`. Broken cases: a 10-bit ADC
/// and an 8-bit DAC fail the comparators held to the shipped file's numbers.
#[test]
fn error_budget_names_each_effect_and_all_is_largest() {
    let chip = etann();
    let s = spec(&chip).clone();
    let d = deployment(ObjectKind::Planar, 1);
    let b = studies::error_budget(&chip, &d).unwrap();
    let names: Vec<&str> = b.effects.iter().map(|e| e.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "weight quantisation",
            "programming error",
            "read noise",
            "neuron gain",
            "input offset",
            "transfer curve",
            "multiplier nonlinearity",
            "dac",
            "adc",
            "all"
        ]
    );
    let all = b.effects[9].1;
    for (name, rms, max) in &b.effects[..9] {
        assert!(*rms > 0.0 && *rms < all, "{name}: {rms} vs all {all}");
        assert!(max >= rms, "{name}");
    }
    let rms_of =
        |b: &studies::ErrorBudget, name: &str| b.effects.iter().find(|e| e.0 == name).unwrap().1;
    let adc_expected = 2.0 / ((2f64).powi(s.adc.bits as i32) - 1.0)
        * (1.0 / 12.0 + s.adc.noise_sigma_lsb.powi(2)).sqrt();
    let adc_ok = |b: &studies::ErrorBudget| (rms_of(b, "adc") / adc_expected - 1.0).abs() < 0.15;
    assert!(adc_ok(&b), "adc {} vs {adc_expected}", rms_of(&b, "adc"));
    let dac_step = s.dac.range / ((2f64).powi(s.dac.bits as i32 - 1) - 1.0);
    let weight_step = 1.0 / ((2f64).powi(s.weight_bits as i32 - 1) - 1.0);
    let ratio_expected = dac_step / s.dac.range
        * (1.0 / 12.0 + s.dac.noise_sigma_lsb.powi(2)).sqrt()
        / (weight_step * (1.0 / 12.0f64).sqrt());
    let dac_ok = |b: &studies::ErrorBudget| {
        let r = rms_of(b, "dac") / rms_of(b, "weight quantisation");
        r > 0.5 * ratio_expected && r < 2.0 * ratio_expected
    };
    assert!(
        dac_ok(&b),
        "dac / weights {} vs {ratio_expected}",
        rms_of(&b, "dac") / rms_of(&b, "weight quantisation")
    );
    let mut broken = chip.clone();
    spec_mut(&mut broken).adc.bits = 10;
    spec_mut(&mut broken).dac.bits = 8;
    let bb = studies::error_budget(&broken, &d).unwrap();
    assert!(!adc_ok(&bb), "a 10-bit ADC passed");
    assert!(!dac_ok(&bb), "an 8-bit DAC passed");
}

/// `weight_bits` changes the accuracy loss only through quantisation: with
/// read noise the only non-ideality (logistic curve, no mismatch, 52-bit
/// converters), the loss read noise adds (in quadrature over the
/// quantisation-only loss of the same instance) is the same at 6 and at 12
/// weight bits within the band of its spread over the instances (4.5
/// standard errors of the paired difference). Broken case: read noise in
/// weight LSBs (the old meaning: sigma scaled by the step ratio at 6 bits).
#[test]
fn noise_only_loss_is_the_same_at_6_and_12_weight_bits() {
    let file = spec(&etann()).clone();
    let d = deployment(ObjectKind::Planar, 31);
    let p = path(ObjectKind::Planar, 60);
    let n = 8;
    let losses = |bits: u32, sigma: f64| -> Vec<f64> {
        let mut chip = ideal();
        let s = spec_mut(&mut chip);
        s.weight_bits = bits;
        s.read_noise_sigma_swing = sigma;
        studies::monte_carlo(&chip, &d, &p, None, n)
            .unwrap()
            .instances
            .iter()
            .map(|a| a.position_rms_pooled_pct)
            .collect()
    };
    let noise_part = |bits: u32, sigma: f64| -> Vec<f64> {
        let quiet = losses(bits, 0.0);
        losses(bits, sigma)
            .iter()
            .zip(&quiet)
            .map(|(l, q)| (l * l - q * q).max(0.0).sqrt())
            .collect()
    };
    let within = |a: &[f64], b: &[f64]| -> Result<(), String> {
        let diff: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        let m = diff.iter().sum::<f64>() / n as f64;
        let sd = (diff.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        let band = 4.5 * sd / (n as f64).sqrt();
        if m.abs() <= band {
            Ok(())
        } else {
            Err(format!(
                "mean paired difference {m:.3e} outside +-{band:.3e}"
            ))
        }
    };
    let n12 = noise_part(12, file.read_noise_sigma_swing);
    let n6 = noise_part(6, file.read_noise_sigma_swing);
    assert!(n12.iter().all(|x| *x > 0.0), "{n12:?}");
    within(&n6, &n12).unwrap();
    let lsb_ratio = ((2f64).powi(11) - 1.0) / ((2f64).powi(5) - 1.0);
    let wrong = noise_part(6, file.read_noise_sigma_swing * lsb_ratio);
    assert!(within(&wrong, &n12).is_err(), "LSB-based read noise passed");
}

#[test]
fn spread_uses_nearest_rank() {
    let v: Vec<f64> = (1..=20).map(f64::from).collect();
    let s = Spread::of(&v);
    assert_eq!((s.mean, s.p95, s.worst), (10.5, 19.0, 20.0));
}

mod bad_input {
    use super::*;

    fn text() -> String {
        crate::common::chip_text("intel-80170nx.ron")
    }

    fn load_text(t: &str) -> anticipator::Result<ChipFile> {
        crate::common::load_chip_text(t)
    }

    #[test]
    fn unknown_field_is_refused_with_its_location() {
        let t = text().replace("neurons: 64,", "neurons: 64, synapses: 3,");
        let e = load_text(&t).unwrap_err().to_string();
        assert!(e.contains("test.ron:") && e.contains("synapses"), "{e}");
    }

    #[test]
    fn negative_noise_is_refused_by_field() {
        let t = text().replace("read_noise_sigma_swing: ", "read_noise_sigma_swing: -");
        let e = load_text(&t).unwrap_err().to_string();
        assert!(e.contains("analog.read_noise_sigma_swing"), "{e}");
    }

    #[test]
    fn zero_bits_are_refused_by_field() {
        for (from, to, field) in [
            ("weight_bits: 8", "weight_bits: 0", "analog.weight_bits"),
            (
                "bits: 12,\n            range",
                "bits: 0,\n            range",
                "analog.dac.bits",
            ),
        ] {
            let t = text().replace(from, to);
            assert_ne!(t, text());
            let e = load_text(&t).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }

    #[test]
    fn a_number_without_source_is_refused() {
        let t = text().replace("\"analog.hold_time_s\"", "\"analog.hold_time\"");
        let e = load_text(&t).unwrap_err().to_string();
        assert!(e.contains("analog.hold_time_s"), "{e}");
    }

    #[test]
    fn small_dac_range_warns_and_counts_the_clipped_fraction() {
        let mut chip = etann();
        spec_mut(&mut chip).dac.range = 0.05;
        let d = deployment(ObjectKind::Planar, 1);
        let imp = build_board(spec(&chip), &chip, None, &d).unwrap();
        assert!(
            imp.info()
                .notes
                .iter()
                .any(|n| n.contains("DAC range") && n.contains("clipped")),
            "{:?}",
            imp.info().notes
        );
        let a = studies::accuracy_loss(&chip, &d, &path(ObjectKind::Planar, 60), None).unwrap();
        assert!(
            a.dac_clipped_fraction > 0.1 && a.dac_clipped_fraction < 1.0,
            "{}",
            a.dac_clipped_fraction
        );
        assert!(a.out_of_range_events > 0);
        assert!(a.to_markdown().contains("DAC conversions clipped"));
    }

    #[test]
    fn networks_that_do_not_fit_are_refused_with_a_reason() {
        let chip = etann();
        let wide = Network::from_layers(vec![Layer::zeros(3, 70), Layer::zeros(70, 1)]).unwrap();
        let mut d = deployment(ObjectKind::Planar, 1);
        d.network = wide;
        let e = build(&chip, None, &d).err().expect("refused").to_string();
        assert!(e.contains("70 units") && e.contains("64 neurons"), "{e}");

        let deep = Network::zeros(&[3, 40, 40, 1]).unwrap();
        let mut d2 = deployment(ObjectKind::Planar, 1);
        // 30 + 30 + 30 + 1 columns: more than one chip has.
        d2.network = Network::zeros(&[3, 30, 30, 30, 30, 1]).unwrap();
        let e = build(&chip, None, &d2).err().expect("refused").to_string();
        assert!(
            e.contains("needs 91 neuron columns") && e.contains("has 64"),
            "{e}"
        );
        // 3-40-40-1 takes 41 columns: one network per chip, 9 chips > 8 allowed.
        d2.network = deep;
        let e = build(&chip, None, &d2).err().expect("refused").to_string();
        assert!(e.contains("need 9 chips") && e.contains("at most 8"), "{e}");
    }

    #[test]
    fn missing_host_is_refused() {
        let mut chip = etann();
        chip.host = None;
        let e = build(&chip, None, &deployment(ObjectKind::Planar, 1))
            .err()
            .expect("refused")
            .to_string();
        assert!(e.contains("host"), "{e}");
    }

    #[test]
    fn studies_refuse_bad_arguments() {
        let chip = etann();
        let d = deployment(ObjectKind::Planar, 1);
        let p = path(ObjectKind::Planar, 30);
        assert!(studies::monte_carlo(&chip, &d, &p, None, 0).is_err());
        assert!(studies::monte_carlo(&chip, &d, &p[..3], None, 2).is_err());
        assert!(studies::drift_study(&chip, &d, &p, None, &[-1.0], 1.0, 2).is_err());
        assert!(studies::drift_study(&chip, &d, &p, None, &[1.0], -1.0, 2).is_err());
        let bad_kind = path(ObjectKind::Spatial, 30);
        assert!(studies::accuracy_loss(&chip, &d, &bad_kind, None).is_err());
        assert!(studies::accuracy_loss(&chip, &d, &p, Some(&[400.0, 400.0])).is_err());
        assert!(studies::accuracy_loss(&chip, &d, &p, Some(&[400.0, 0.0, 360.0])).is_err());
    }
}

#[test]
#[ignore = "prints the measured figures of the report (run with --ignored --nocapture)"]
fn print_figures() {
    let chip = etann();
    let paper = ChipFile::load(&chip_path("intel-80170nx-paper-timing.ron"))
        .unwrap()
        .chip;
    // 25 s of the modulated circle at 0.04 s; percentages of the working
    // ranges of the project's modulated-circle scenarios (400 mm, 360 deg).
    for (kind, range) in [
        (ObjectKind::Planar, vec![400.0, 400.0, 360.0]),
        (
            ObjectKind::Spatial,
            vec![400.0, 400.0, 400.0, 360.0, 360.0, 360.0],
        ),
    ] {
        let d = deployment(kind, 1);
        let p = path(kind, 625);
        let t = std::time::Instant::now();
        println!(
            "{}",
            studies::error_budget(&chip, &d).unwrap().to_markdown()
        );
        let r = studies::monte_carlo(&chip, &d, &p, Some(&range), 100).unwrap();
        println!("{}", r.to_markdown());
        for c in [&chip, &paper] {
            println!("{}", studies::step_latency(c, &d).unwrap().to_markdown());
        }
        let imp = build(&chip, None, &d).unwrap();
        println!(
            "declared tolerance {:?}\nnotes {:?}",
            imp.info().tolerance,
            imp.info().notes
        );
        println!("(host time {:?})", t.elapsed());
    }
    let range = [400.0, 400.0, 360.0];
    let d = deployment(ObjectKind::Planar, 1);
    let p = path(ObjectKind::Planar, 625);
    let t = std::time::Instant::now();
    let fresh = studies::monte_carlo(&chip, &d, &p, Some(&range), 20).unwrap();
    let budget = 1.5 * fresh.position_rms_pct.worst;
    let r = studies::drift_study(
        &chip,
        &d,
        &p,
        Some(&range),
        &[0.0, 0.1, 1.0, 5.0, 10.0],
        budget,
        20,
    )
    .unwrap();
    println!("{}\n(host time {:?})", r.to_markdown(), t.elapsed());
    let t = std::time::Instant::now();
    let (r, _) =
        retrain::retrain(&chip, &d, &p, Some(&range), &RetrainSettings::default()).unwrap();
    println!("{}\n(host time {:?})", r.to_markdown(), t.elapsed());
}

/// The harness over `chips_sampled` analog instances on `scenario`.
fn harness_over(
    chips_sampled: usize,
    seed: u64,
    scenario: &str,
) -> anticipator::harness::ImplementationReport {
    use anticipator::harness::{HarnessConfig, run};
    use anticipator::motion::Scenario;
    let config = HarnessConfig {
        chips: vec![chip_path("intel-80170nx.ron")],
        loaded_chips: vec![],
        scenarios: vec![Scenario::resolve(scenario).unwrap()],
        network: default_model().unwrap().1,
        period: None,
        vision_latency: 0.02,
        seed,
        noise: None,
        include_cubic_references: false,
        chips_sampled,
    };
    let r = run(&config).unwrap();
    assert!(r.failures.is_empty(), "{:?}", r.failures);
    r.implementations[1].clone()
}

/// `chips_sampled` in the harness: the spread of 20 instances equals the
/// mean, nearest-rank p95 and worst computed here from 20 single-instance
/// runs (one per instance seed), p95 and worst differ, the pooled RMS is the
/// quadratic mean of the instances' (one scenario, equal step counts), and
/// a run with 1 instance carries no spread. Broken case: the same statistics
/// from the seeds shifted by one instance do not match.
#[test]
fn harness_spread_over_instances_matches_single_instance_runs() {
    use anticipator::harness::instance_seed;
    let n = 20;
    let many = harness_over(n, 3, "packaging");
    let one = harness_over(1, 3, "packaging");
    assert!(one.instances.is_none());
    let spread = many.instances.clone().expect("an analog part has a spread");
    assert_eq!(spread.count, n);
    let stats = |shift: usize| {
        let mut v: Vec<f64> = (0..n)
            .map(|k| {
                harness_over(1, instance_seed(3, k + shift), "packaging")
                    .accuracy_loss
                    .position
                    .rms_pct
            })
            .collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let quad = (v.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        v.sort_by(f64::total_cmp);
        (mean, v[18], v[19], quad)
    };
    let (mean, p95, worst, quad) = stats(0);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    let p = spread.position_rms_pct;
    assert!(
        close(p.mean, mean) && close(p.p95, p95) && close(p.worst, worst),
        "{p:?}"
    );
    assert!(
        p.p95 < p.worst,
        "20 instances: p95 {} and worst {} differ",
        p.p95,
        p.worst
    );
    assert!(close(many.accuracy_loss.position.rms_pct, quad));
    let (bm, bp, bw, _) = stats(1);
    assert!(
        !(close(p.mean, bm) && close(p.p95, bp) && close(p.worst, bw)),
        "shifted seeds must not match"
    );
}

/// The harness's instances give the same bits on one thread and on two.
#[test]
fn harness_instances_are_bit_identical_over_thread_counts() {
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| harness_over(6, 9, "circle"))
    };
    let a = on(1);
    let b = on(2);
    assert_eq!(a, b);
    assert_ne!(a, harness_over(6, 10, "circle"), "another seed differs");
}

/// The interval curve follows the drift law of the chip file: the drifted
/// weights depend on the age factor times the rate scale, so under the
/// Linear law (f = t) doubling the rate halves the interval, and under the
/// SquareRoot law (f = sqrt t) it quarters it (independent of the model:
/// from the law's formula). Broken case: the Linear ratio under the
/// SquareRoot law is off by a factor of two.
#[test]
fn interval_curve_scales_as_the_drift_law_says() {
    use anticipator::hardware::analog::DriftLaw;
    let d = deployment(ObjectKind::Planar, 5);
    let p = path(ObjectKind::Planar, 60);
    let run = |law: DriftLaw| {
        let mut chip = etann();
        spec_mut(&mut chip).drift.law = law;
        let fresh = studies::monte_carlo(&chip, &d, &p, None, 2)
            .unwrap()
            .position_rms_pct
            .worst;
        let b = 2.0 * fresh;
        let r =
            studies::drift_family(&chip, &d, &p, None, &[0.0], b, &[1.0, 2.0], &[b], 2).unwrap();
        assert_eq!(r.interval_curve.len(), 2);
        assert_eq!(r.interval_curve[1].drift_rate_scale, 2.0);
        let j = serde_json::to_value(&r).unwrap();
        assert!(
            j["interval_curve"][0]["interval_years"].as_f64().is_some(),
            "{j}"
        );
        let t1 = r.interval_curve[0]
            .interval_years
            .expect("crosses twice the fresh loss");
        let t2 = r.interval_curve[1]
            .interval_years
            .expect("crosses twice the fresh loss");
        t1 / t2
    };
    let linear = run(DriftLaw::Linear);
    assert!((linear - 2.0).abs() < 0.01 * 2.0, "Linear: ratio {linear}");
    let sqrt = run(DriftLaw::SquareRoot);
    assert!((sqrt - 4.0).abs() < 0.01 * 4.0, "SquareRoot: ratio {sqrt}");
    assert!(
        (sqrt - 2.0).abs() > 0.5,
        "the Linear expectation fails here"
    );
}

/// Monte Carlo, drift and error budget give the same bits on one thread and
/// on two (each instance from its precomputed seed, results in order).
/// Broken case: another seed differs.
#[test]
fn analog_studies_are_bit_identical_over_thread_counts() {
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 12);
    let p = path(ObjectKind::Planar, 40);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let mc = studies::monte_carlo(&chip, &d, &p, None, 6).unwrap();
                let drift =
                    studies::drift_family(&chip, &d, &p, None, &[0.0, 1.0], 5.0, &[1.0], &[5.0], 3)
                        .unwrap();
                let budget = studies::error_budget(&chip, &d).unwrap();
                (
                    serde_json::to_string(&mc).unwrap(),
                    serde_json::to_string(&drift).unwrap(),
                    serde_json::to_string(&budget).unwrap(),
                )
            })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
    let other =
        studies::monte_carlo(&chip, &deployment(ObjectKind::Planar, 13), &p, None, 6).unwrap();
    assert_ne!(
        one.0,
        serde_json::to_string(&other).unwrap(),
        "another seed differs"
    );
}

/// `analog drift --out`: the interval-curve figure is written (PNG and SVG,
/// non-empty) and its series are the JSON's `interval_curve`, point for
/// point: one line per budget, x the rate scale, y the interval. Broken
/// case: a JSON with one interval changed does not match.
#[test]
fn drift_interval_figure_is_written_and_matches_the_json() {
    use anticipator::plot::PanelKind;
    let chip = etann();
    let d = deployment(ObjectKind::Planar, 5);
    let p = path(ObjectKind::Planar, 40);
    let r = studies::drift_family(
        &chip,
        &d,
        &p,
        None,
        &[0.0],
        3.0,
        &[1.0, 2.0],
        // Above the worst fresh instance's loss on this short path (4.38 %),
        // so that the intervals are positive and drawn.
        &[5.0, 8.0],
        2,
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("anticipator-drift-fig-{}", std::process::id()));
    let written = anticipator::app::analog::write_drift_figures(&r, &dir).unwrap();
    assert_eq!(written.len(), 2);
    for f in &written {
        assert!(
            std::fs::metadata(f).unwrap().len() > 1000,
            "{}",
            f.display()
        );
    }
    assert!(written[1].extension().unwrap() == "svg");
    let svg = std::fs::read_to_string(&written[1]).unwrap();
    assert!(svg.contains("budget 5 %") && svg.contains("budget 8 %"));
    std::fs::remove_dir_all(&dir).ok();
    let json = serde_json::to_value(&r).unwrap();
    let matches = |json: &serde_json::Value| -> bool {
        let fig = anticipator::render::studies::interval_figure(&r);
        let PanelKind::Chart2d {
            series,
            log_x,
            log_y,
            ..
        } = &fig.panels[0].kind
        else {
            return false;
        };
        let mut from_json: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for pt in json["interval_curve"].as_array().unwrap() {
            let b = pt["budget_pct"].as_f64().unwrap();
            let label = format!("budget {b} %");
            if !from_json.iter().any(|(l, _)| *l == label) {
                from_json.push((label.clone(), vec![]));
            }
            if let Some(y) = pt["interval_years"].as_f64().filter(|y| *y > 0.0) {
                let x = pt["drift_rate_scale"].as_f64().unwrap();
                from_json
                    .iter_mut()
                    .find(|(l, _)| *l == label)
                    .unwrap()
                    .1
                    .push((x, y));
            }
        }
        *log_x
            && *log_y
            && series.len() == from_json.len()
            && series.iter().zip(&from_json).all(|(s, (label, pts))| {
                s.label.starts_with(label.as_str()) && s.paths == vec![pts.clone()]
            })
    };
    assert!(matches(&json), "{json}");
    assert!(
        json["interval_curve"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["interval_years"].as_f64().is_some_and(|y| y > 0.0)),
        "some interval is drawn"
    );
    // Broken case: a drawn interval (a positive one; 0, already over the
    // budget when fresh, is not drawn on the log axis) changed by 1 %.
    let mut broken = json.clone();
    let first = broken["interval_curve"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|p| p["interval_years"].as_f64().is_some_and(|y| y > 0.0))
        .unwrap();
    let y = first["interval_years"].as_f64().unwrap();
    first["interval_years"] = serde_json::json!(y * 1.01);
    assert!(!matches(&broken));
}
