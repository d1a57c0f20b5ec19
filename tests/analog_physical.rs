//! The analog model in physical units (issue 12): the sample spread of
//! every built instance against the chip file's sigmas, quantisation
//! levels computed from the file's numbers, noise independent of the
//! weight bits, the shipped file's effective bits, the transfer curve, the
//! drift family, build-time clips apart from run-time counters. Every
//! comparator is also run on a deliberately broken case that must fail.
//! Expected values are computed here from the chip file's numbers, never
//! from the model's helpers.

use std::path::{Path, PathBuf};

use anticipator::hardware::Deployment;
use anticipator::hardware::analog::circuit::{
    ChipInstance, Curve, DriftCondition, arrhenius_factor, drift_age_factor,
};
use anticipator::hardware::analog::mapping::plan;
use anticipator::hardware::analog::{AnalogArraySpec, DriftLaw, TransferCurve};
use anticipator::hardware::chip_file::ChipFile;
use anticipator::hardware::{Part, build};
use anticipator::net::{Layer, Network, SplitMix64, TrainingSet, default_model};
use anticipator::predict::{ObjectKind, Rho, RhoTable};
use anticipator::studies::enob;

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

fn spec(chip: &ChipFile) -> &AnalogArraySpec {
    match &chip.part {
        Part::AnalogArray(s) => s,
        _ => panic!("not analog"),
    }
}

fn with_spec(chip: &ChipFile, s: AnalogArraySpec) -> ChipFile {
    let mut c = chip.clone();
    c.part = Part::AnalogArray(s);
    c
}

fn network() -> Network {
    default_model().unwrap().1
}

/// Every non-ideality off, written out here (not the model's helper).
fn ideal(s: &AnalogArraySpec) -> AnalogArraySpec {
    let mut s = s.clone();
    s.weight_bits = 52;
    *s.transfer_curve = TransferCurve::Logistic;
    s.programming_error_sigma_fs = 0.0;
    s.programming_error_column_sigma_fs = 0.0;
    s.read_noise_sigma_swing = 0.0;
    s.neuron_gain_sigma = 0.0;
    s.input_offset_sigma = 0.0;
    s.multiplier_nonlinearity = 0.0;
    s.dac.bits = 52;
    s.dac.noise_sigma_lsb = 0.0;
    s.adc.bits = 52;
    s.adc.noise_sigma_lsb = 0.0;
    s
}

fn instance(s: &AnalogArraySpec, net: &Network, modules: usize, seed: u64) -> ChipInstance {
    let chip = etann();
    let mapping = plan(&net.shape(), modules, s, chip.parts).unwrap();
    ChipInstance::new(s, net, &mapping, seed).unwrap()
}

/// Largest network-output difference, as % of the output range (2), over
/// every module and the paper's 333 inputs.
fn max_output_diff_pct(inst: &mut ChipInstance, net: &Network) -> f64 {
    let mut worst = 0.0f64;
    for m in 0..inst.modules() {
        for p in &TrainingSet::paper().patterns {
            let d = (inst.forward(m, p.inputs, None) - net.forward(p.inputs)).abs();
            worst = worst.max(d / 2.0 * 100.0);
        }
    }
    worst
}

#[test]
fn an_ideal_chip_file_matches_the_f64_network_to_1e_12_percent() {
    let net = network();
    let s = ideal(spec(&etann()));
    let mut inst = instance(&s, &net, 9, 3);
    let d = max_output_diff_pct(&mut inst, &net);
    assert!(d < 1e-12, "{d} %");
    assert!(inst.counters().total().is_clean());
    assert_eq!(inst.programming_clips().at_programming(), 0);
    // The broken case: the shipped (non-logistic) curve on the otherwise
    // ideal chip must break the same comparator.
    let mut curved = s.clone();
    curved.transfer_curve = spec(&etann()).transfer_curve.clone();
    let d = max_output_diff_pct(&mut instance(&curved, &net, 9, 3), &net);
    assert!(d > 1e-3, "the curve's shape must show: {d} %");
}

/// Sample statistics of the programming deviations (effective minus
/// target, chip units, age 0) of every signal synapse and bias row,
/// grouped by column, against the per-synapse and per-column sigmas
/// `sigma_fs`, `column_fs` (fractions of `weight_max`). The bands are five
/// standard errors of each estimator for the sample sizes at hand.
fn check_programming_spread(
    inst: &ChipInstance,
    layers: usize,
    weight_max: f64,
    sigma_fs: f64,
    column_fs: f64,
) -> Result<(), String> {
    let var_s = (sigma_fs * weight_max).powi(2);
    let var_c = (column_fs * weight_max).powi(2);
    let (mut within_ss, mut within_dof) = (0.0f64, 0usize);
    // Column means: E[mean^2] = var_c + var_s / n, Var[mean^2] = 2 E^2.
    let (mut mean_sq_sum, mut expected_sum, mut var_sum) = (0.0f64, 0.0f64, 0.0f64);
    for m in 0..inst.modules() {
        for l in 0..layers {
            let w = inst.chip_weights(m, l);
            let (t, _) = inst.targets(m, l);
            let bw = inst.bias_row_weights(m, l);
            let bt = inst.bias_row_targets(m, l);
            let units = bt.len();
            let inputs = w.len() / units;
            for i in 0..units {
                let mut d: Vec<f64> = (0..inputs)
                    .map(|j| w[i * inputs + j] - t[i * inputs + j])
                    .collect();
                d.extend(bw[i].iter().zip(&bt[i]).map(|(a, b)| a - b));
                // A clipped cell's deviation is not the draw.
                let keep: Vec<f64> = (0..inputs)
                    .map(|j| w[i * inputs + j])
                    .chain(bw[i].iter().copied())
                    .zip(&d)
                    .filter(|(x, _)| x.abs() < weight_max)
                    .map(|(_, &e)| e)
                    .collect();
                let n = keep.len();
                if n < 2 {
                    continue;
                }
                let mean = keep.iter().sum::<f64>() / n as f64;
                within_ss += keep.iter().map(|e| (e - mean).powi(2)).sum::<f64>();
                within_dof += n - 1;
                let e = var_c + var_s / n as f64;
                mean_sq_sum += mean * mean;
                expected_sum += e;
                var_sum += 2.0 * e * e;
            }
        }
    }
    let within = within_ss / within_dof as f64;
    let band = 5.0 * (2.0 / within_dof as f64).sqrt();
    if (within / var_s - 1.0).abs() > band {
        return Err(format!(
            "per-synapse variance {within:.3e} vs {var_s:.3e} from the file (band +-{:.1} %, {within_dof} dof)",
            band * 100.0
        ));
    }
    let band = 5.0 * var_sum.sqrt() / expected_sum;
    if (mean_sq_sum / expected_sum - 1.0).abs() > band {
        return Err(format!(
            "column means: sum of squares {mean_sq_sum:.3e} vs {expected_sum:.3e} expected (band +-{:.1} %)",
            band * 100.0
        ));
    }
    Ok(())
}

/// The neurons' gain errors and input-referred offsets against the file's
/// sigmas (`gain_sigma` relative, `offset_sigma` in the file's unit:
/// fraction of `input_range` through one full-scale synapse). Layers 1
/// and 3 of every module are distinct neurons (layer 2 re-uses layer 1's).
fn check_neuron_spread(
    inst: &ChipInstance,
    s: &AnalogArraySpec,
    gain_sigma: f64,
    offset_sigma: f64,
) -> Result<(), String> {
    let (mut g, mut o) = (Vec::new(), Vec::new());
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
    for (name, xs, sigma) in [("gain", &g, gain_sigma), ("offset", &o, offset_sigma)] {
        // True mean zero: the RMS estimates sigma with n degrees of freedom.
        let n = xs.len() as f64;
        let rms = (xs.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
        let band = 5.0 / (2.0 * n).sqrt();
        if (rms / sigma - 1.0).abs() > band {
            return Err(format!(
                "{name}: sample sigma {rms:.4e} vs {sigma:.4e} from the file over {n} neurons (band +-{:.1} %)",
                band * 100.0
            ));
        }
    }
    Ok(())
}

#[test]
fn every_built_instance_spreads_as_the_chip_file_says() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    for seed in [1u64, 2, 3] {
        let inst = instance(&s, &net, 18, seed);
        check_programming_spread(
            &inst,
            3,
            s.weight_max,
            s.programming_error_sigma_fs,
            s.programming_error_column_sigma_fs,
        )
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        check_neuron_spread(&inst, &s, s.neuron_gain_sigma, s.input_offset_sigma)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
    // Mutations: an instance built with a sigma doubled (or the column
    // part dropped) must fail the comparator held to the file's numbers.
    let mutate = |f: &dyn Fn(&mut AnalogArraySpec)| {
        let mut m = s.clone();
        f(&mut m);
        instance(&m, &net, 18, 1)
    };
    let check_prog = |inst: &ChipInstance| {
        check_programming_spread(
            inst,
            3,
            s.weight_max,
            s.programming_error_sigma_fs,
            s.programming_error_column_sigma_fs,
        )
    };
    assert!(check_prog(&mutate(&|m| m.programming_error_sigma_fs *= 2.0)).is_err());
    assert!(check_prog(&mutate(&|m| m.programming_error_column_sigma_fs *= 2.0)).is_err());
    assert!(check_prog(&mutate(&|m| m.programming_error_column_sigma_fs = 0.0)).is_err());
    let check_neuron = |inst: &ChipInstance| {
        check_neuron_spread(inst, &s, s.neuron_gain_sigma, s.input_offset_sigma)
    };
    assert!(check_neuron(&mutate(&|m| m.neuron_gain_sigma *= 2.0)).is_err());
    assert!(check_neuron(&mutate(&|m| m.input_offset_sigma *= 2.0)).is_err());
    assert!(check_neuron(&mutate(&|m| m.input_offset_sigma *= 0.5)).is_err());
}

#[test]
fn drifted_weights_spread_as_the_drift_sigmas_say() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    // No programming error, so the deviation from the target is the drift
    // alone; no charge loss, so it is the random part.
    let mut q = s.clone();
    q.programming_error_sigma_fs = 0.0;
    q.programming_error_column_sigma_fs = 0.0;
    q.drift.decay_at_one_year = 0.0;
    let mut inst = instance(&q, &net, 18, 5);
    // Linear law at the reference temperature: f = age.
    let age = 0.5;
    inst.set_age(age);
    let sigma = s.drift.synapse_sigma_fs_at_one_year * age;
    let column = s.drift.column_sigma_fs_at_one_year * age;
    check_programming_spread(&inst, 3, s.weight_max, sigma, column).unwrap();
    assert!(check_programming_spread(&inst, 3, s.weight_max, 2.0 * sigma, column).is_err());
    // Twice the age at a quarter of... the same factor by temperature:
    // 85 C ages exp(Ea/k (1/298.15 - 1/358.15)) times faster.
    let k: f64 = 8.617_333_262e-5;
    let af = (s.drift.activation_energy_ev / k * (1.0 / 298.15 - 1.0 / 358.15)).exp();
    inst.set_drift(DriftCondition {
        age_years: age / af,
        temperature_c: 85.0,
        rate_scale: 1.0,
    });
    check_programming_spread(&inst, 3, s.weight_max, sigma, column).unwrap();
    // And a rate scale of 2 is twice the sigma.
    inst.set_drift(DriftCondition {
        age_years: age,
        temperature_c: 25.0,
        rate_scale: 2.0,
    });
    check_programming_spread(&inst, 3, s.weight_max, 2.0 * sigma, 2.0 * column).unwrap();
}

#[test]
fn drift_laws_and_the_arrhenius_factor_follow_their_formulas() {
    let mut d = spec(&etann()).drift.as_ref().clone();
    d.reference_temperature_c = 25.0;
    for law in [DriftLaw::Linear, DriftLaw::SquareRoot, DriftLaw::LogTime] {
        d.law = law;
        assert!(
            (drift_age_factor(&d, 1.0, 25.0) - 1.0).abs() < 1e-12,
            "{law:?}"
        );
        assert_eq!(drift_age_factor(&d, 0.0, 25.0), 0.0, "{law:?}");
    }
    d.law = DriftLaw::Linear;
    assert!((drift_age_factor(&d, 3.0, 25.0) - 3.0).abs() < 1e-12);
    d.law = DriftLaw::SquareRoot;
    assert!((drift_age_factor(&d, 4.0, 25.0) - 2.0).abs() < 1e-12);
    d.law = DriftLaw::LogTime;
    d.log_time_constant_years = 0.1;
    let expected = (1.0f64 + 10.0 / 0.1).ln() / (1.0f64 + 1.0 / 0.1).ln();
    assert!((drift_age_factor(&d, 10.0, 25.0) - expected).abs() < 1e-12);
    // 0.6 eV from 25 to 85 C, computed here: about 50.
    let k: f64 = 8.617_333_262e-5;
    let af = (0.6f64 / k * (1.0 / 298.15 - 1.0 / 358.15)).exp();
    assert!((arrhenius_factor(0.6, 25.0, 85.0) / af - 1.0).abs() < 1e-12);
    assert!((40.0..60.0).contains(&af), "{af}");
    d.law = DriftLaw::Linear;
    d.activation_energy_ev = 0.6;
    assert!((drift_age_factor(&d, 1.0, 85.0) - af).abs() < 1e-9 * af);
}

#[test]
fn quantisation_levels_come_from_the_chip_files_numbers() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    let inst = instance(&s, &net, 9, 1);
    // From the file: a signed symmetric grid of 2^(bits-1) - 1 levels.
    let levels = (2f64).powi(s.weight_bits as i32 - 1) - 1.0;
    let step = s.weight_max / levels;
    let check = |step: f64| -> Result<(), String> {
        for l in 0..3 {
            // Layer 1: the DAC's full scale reaches the chip as the reported
            // layer1_volts (checked against the file below); after: the
            // 0..1 -> -1..1 map of the sigmoid.
            let a = if l == 0 {
                s.dac.range / inst.layer1_volts()
            } else {
                2.0 / (s.output_high - s.output_low)
            };
            let (t, _) = inst.targets(0, l);
            let layer = &net.layers()[l];
            for i in 0..layer.outputs() {
                for j in 0..layer.inputs() {
                    let target = t[i * layer.inputs() + j];
                    let k = target / step;
                    if (k - k.round()).abs() > 1e-9 {
                        return Err(format!("layer {l} weight {target} is {k} steps"));
                    }
                    let exact = a * layer.weight(i, j) / s.sigmoid_gain;
                    if (target - exact).abs() > 0.5 * step + 1e-12 {
                        return Err(format!("layer {l}: {target} for {exact}"));
                    }
                }
            }
        }
        Ok(())
    };
    check(step).unwrap();
    // The broken case: the grid of one bit less is not the one programmed.
    assert!(check(s.weight_max / ((2f64).powi(s.weight_bits as i32 - 2) - 1.0)).is_err());
    // Layer 1 uses the levels: the largest layer-1 target is within the
    // programming headroom (5 total sigmas, plus half a step) of full
    // scale, and the inputs' scale stays within the chip's input range.
    let headroom = 5.0
        * s.weight_max
        * (s.programming_error_sigma_fs.powi(2) + s.programming_error_column_sigma_fs.powi(2))
            .sqrt();
    let largest = inst
        .targets(0, 0)
        .0
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let largest_all = (0..9)
        .map(|m| {
            inst.targets(m, 0)
                .0
                .iter()
                .fold(0.0f64, |a, x| a.max(x.abs()))
        })
        .fold(0.0f64, f64::max);
    assert!(largest <= s.weight_max);
    assert!(
        (largest_all - (s.weight_max - headroom)).abs() <= 0.5 * step + 1e-12,
        "largest layer-1 target {largest_all}, full scale less headroom {}",
        s.weight_max - headroom
    );
    assert!(inst.layer1_volts() <= s.input_range && inst.layer1_volts() > 0.0);
    // The bias rows keep the headroom: none is programmed above it.
    for m in 0..9 {
        for l in 0..3 {
            for rows in inst.bias_row_targets(m, l) {
                assert!(rows.len() <= s.bias_rows as usize);
                for t in rows {
                    assert!(t.abs() <= s.weight_max - headroom + 1e-12, "bias row {t}");
                    assert!(((t / step) - (t / step).round()).abs() < 1e-9);
                }
            }
        }
    }
}

#[test]
fn programming_clips_are_kept_apart_from_run_time_counters() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    // The shipped file over many instances: the headroom means programming
    // error clips nothing.
    for seed in 1..=20u64 {
        let inst = instance(&s, &net, 9, seed);
        assert_eq!(
            inst.programming_clips().at_programming(),
            0,
            "seed {seed}: {:?}",
            inst.programming_clips()
        );
    }
    // A bias that needs more than the 16 rows: counted at build, never in
    // the run-time counters.
    let mut big = net.clone();
    big.layers_mut()[2].biases_mut()[0] = 200.0;
    let mut inst = instance(&s, &big, 9, 1);
    assert_eq!(inst.programming_clips().biases_clipped, 9);
    for p in TrainingSet::paper().patterns.iter().take(10) {
        inst.forward(0, p.inputs, None);
    }
    assert!(!inst.counters().stages.contains_key("program"));
    let d = Deployment {
        network: big,
        kind: ObjectKind::Planar,
        period: 0.04,
        rho: RhoTable::uniform(3, Rho::uniform(22.5)),
        seed: 1,
    };
    let imp = build(&chip, None, &d).unwrap();
    assert!(
        imp.info()
            .notes
            .iter()
            .any(|n| n.contains("9 biases past the 16 bias rows")),
        "{:?}",
        imp.info().notes
    );
    assert!(
        imp.info()
            .notes
            .iter()
            .any(|n| n.contains("layer-1 input scale")),
        "{:?}",
        imp.info().notes
    );
}

/// RMS difference of the network outputs of two instances over every
/// module, the paper's inputs and `draws` noise streams.
fn rms_between(a: &mut ChipInstance, b: &mut ChipInstance, draws: u64) -> f64 {
    let (mut sq, mut n) = (0.0f64, 0usize);
    for k in 0..draws {
        a.reseed_noise(k);
        b.reseed_noise(k);
        for m in 0..a.modules() {
            for p in &TrainingSet::paper().patterns {
                let d = a.forward(m, p.inputs, None) - b.forward(m, p.inputs, None);
                sq += d * d;
                n += 1;
            }
        }
    }
    (sq / n as f64).sqrt()
}

#[test]
fn weight_bits_change_the_loss_only_through_quantisation() {
    let chip = etann();
    let file = spec(&chip).clone();
    let net = network();
    // The output error read noise alone adds (noisy minus noise-free, same
    // instance and grid), at 6 and at 12 weight bits.
    let noise_error = |bits: u32, sigma: f64| {
        let mut q = ideal(&file);
        q.weight_bits = bits;
        let quiet = q.clone();
        q.read_noise_sigma_swing = sigma;
        rms_between(
            &mut instance(&q, &net, 9, 4),
            &mut instance(&quiet, &net, 9, 4),
            4,
        )
    };
    let (e6, e12) = (
        noise_error(6, file.read_noise_sigma_swing),
        noise_error(12, file.read_noise_sigma_swing),
    );
    // Same noise draws at both grids: the ratio's statistical spread is far
    // below 1 %; what remains is the noise propagating through weights one
    // 6-bit step apart. A 5 % band holds both.
    assert!(
        (e6 / e12 - 1.0).abs() < 0.05,
        "{e6} at 6 bits vs {e12} at 12"
    );
    // The broken case: read noise scaled with the weight step (the old
    // LSB-based meaning) breaks the same comparator.
    let lsb_ratio = ((2f64).powi(11) - 1.0) / ((2f64).powi(5) - 1.0);
    let wrong = noise_error(6, file.read_noise_sigma_swing * lsb_ratio);
    assert!((wrong / e12 - 1.0).abs() > 0.05, "{wrong} vs {e12}");
    // Programming error: each weight's deviation is the same draw at both
    // grids, exactly.
    let deviations = |bits: u32| {
        let mut q = ideal(&file);
        q.weight_bits = bits;
        q.programming_error_sigma_fs = file.programming_error_sigma_fs;
        q.programming_error_column_sigma_fs = file.programming_error_column_sigma_fs;
        let inst = instance(&q, &net, 9, 4);
        let (t, _) = inst.targets(3, 1);
        inst.chip_weights(3, 1)
            .iter()
            .zip(&t)
            .map(|(w, t)| w - t)
            .collect::<Vec<f64>>()
    };
    let (d6, d12) = (deviations(6), deviations(12));
    for (a, b) in d6.iter().zip(&d12) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}

#[test]
fn read_noise_is_the_files_fraction_of_the_swing() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    let mut inst = instance(&s, &net, 9, 11);
    let v = vec![0.0; 20];
    let n = 4000;
    let mut out = vec![0.0; 20];
    let mut xs = Vec::with_capacity(n);
    for _ in 0..n {
        inst.neuron_outputs(2, 1, &v, &mut out);
        xs.push(out[5]);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let check = |sigma_swing: f64| {
        let expected = sigma_swing * (s.output_high - s.output_low);
        // The sample sd of n normal draws: relative standard error
        // 1 / sqrt(2 (n - 1)); five of them.
        let band = 5.0 / (2.0 * (n - 1) as f64).sqrt();
        (sd / expected - 1.0).abs() < band
    };
    assert!(
        mean > 0.1 && mean < 0.9,
        "a neuron away from the rails: {mean}"
    );
    assert!(check(s.read_noise_sigma_swing), "{sd}");
    assert!(!check(2.0 * s.read_noise_sigma_swing));
}

#[test]
fn enob_of_read_noise_alone_is_what_the_sigma_predicts() {
    let chip = etann();
    let file = spec(&chip).clone();
    let mut s = ideal(&file);
    s.read_noise_sigma_swing = file.read_noise_sigma_swing;
    let r = enob::enob(&with_spec(&chip, s), &network(), 9, 4, 1).unwrap();
    // Output noise of sigma (fraction of the swing) on a full scale of one
    // swing: ENOB = log2(1 / (sqrt(12) sigma)). Outputs clamped at the
    // rails lose a little noise, so the measured figure may be a little
    // higher; 0.15 bits holds that, a doubled sigma (1 bit) does not.
    let predicted = |sigma: f64| (1.0 / (12f64.sqrt() * sigma)).log2();
    let ok = |sigma: f64| (r.neuron_enob - predicted(sigma)).abs() < 0.15;
    assert!(
        ok(file.read_noise_sigma_swing),
        "{} vs {}",
        r.neuron_enob,
        predicted(file.read_noise_sigma_swing)
    );
    assert!(!ok(2.0 * file.read_noise_sigma_swing));
    // An ideal N-bit quantiser has N effective bits.
    let bits = 6;
    let q = 2.0 / (2f64).powi(bits);
    let mut rng = SplitMix64::new(3);
    let n = 100_000;
    let sq: f64 = (0..n)
        .map(|_| {
            let x = rng.next_symmetric(1.0);
            let e = ((x + 1.0) / q).floor() * q + 0.5 * q - 1.0 - x;
            e * e
        })
        .sum();
    let e = enob::enob_of(2.0, (sq / n as f64).sqrt());
    assert!((e - bits as f64).abs() < 0.01, "{e}");
}

#[test]
fn the_shipped_file_lands_at_6_effective_bits() {
    let chip = etann();
    let r = enob::enob(&chip, &network(), 9, 20, 1).unwrap();
    let in_band = |x: f64| (5.5..=6.5).contains(&x);
    assert!(in_band(r.neuron_enob), "{}", r.to_markdown());
    assert_eq!(r.chips_sampled, 20);
    assert!(r.network_enob > 1.0 && r.network_enob < r.neuron_enob + 1.0);
    let json = serde_json::to_value(&r).unwrap();
    for k in ["neuron_enob", "network_enob", "chips_sampled"] {
        assert!(json.get(k).is_some(), "{k}");
    }
    assert!(r.to_markdown().contains("| one neuron |"));
    // The broken case: the read noise doubled leaves the band.
    let mut s = spec(&chip).clone();
    s.read_noise_sigma_swing *= 2.0;
    let bad = enob::enob(&with_spec(&chip, s), &network(), 9, 20, 1).unwrap();
    assert!(!in_band(bad.neuron_enob), "{}", bad.neuron_enob);
    // Seeded: the same report twice.
    assert_eq!(r, enob::enob(&chip, &network(), 9, 20, 1).unwrap());
}

#[test]
fn the_transfer_curve_table_is_interpolated_monotone_through_its_points() {
    let chip = etann();
    let TransferCurve::Table { x_max, u } = spec(&chip).transfer_curve.as_ref().clone() else {
        panic!("the shipped file has a table");
    };
    let c = Curve::new(&TransferCurve::Table {
        x_max,
        u: u.clone(),
    });
    let n = u.len();
    for (k, &y) in u.iter().enumerate() {
        let x = -x_max + 2.0 * x_max * k as f64 / (n - 1) as f64;
        assert!((c.eval(x) - y).abs() < 1e-12, "point {k}");
    }
    let mut last = c.eval(-x_max - 1.0);
    assert_eq!(last, u[0]);
    for k in 0..=4000 {
        let x = -x_max + 2.0 * x_max * k as f64 / 4000.0;
        let y = c.eval(x);
        assert!(y >= last - 1e-15, "falls at {x}");
        last = y;
    }
    assert_eq!(c.eval(x_max + 1.0), u[n - 1]);
    // Within the stated assumption: at most 0.2 % of the swing from the
    // logistic, with the same slope at 0.
    for k in 0..=400 {
        let x = -x_max + 2.0 * x_max * k as f64 / 400.0;
        let d = c.eval(x) - 1.0 / (1.0 + (-x).exp());
        assert!(d.abs() < 0.002, "{x}: {d}");
    }
    let slope = (c.eval(1e-4) - c.eval(-1e-4)) / 2e-4;
    assert!((slope - 0.25).abs() < 0.01, "{slope}");
    // The logistic curve is exact.
    let l = Curve::new(&TransferCurve::Logistic);
    assert_eq!(l.eval(0.7), 1.0 / (1.0 + (-0.7f64).exp()));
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
    fn the_old_lsb_based_fields_are_refused() {
        let t = text().replace(
            "read_noise_sigma_swing: ",
            "read_noise_sigma_lsb: 0.5, read_noise_sigma_swing: ",
        );
        let e = load_text(&t).unwrap_err().to_string();
        assert!(e.contains("read_noise_sigma_lsb"), "{e}");
    }

    #[test]
    fn sigmas_out_of_range_are_refused_by_field() {
        for (field, bad) in [
            ("read_noise_sigma_swing", "-0.1"),
            ("programming_error_sigma_fs", "2.0"),
            ("input_offset_sigma", "-1.0"),
        ] {
            let start = text().find(&format!("{field}: ")).unwrap();
            let end = start + text()[start..].find(',').unwrap();
            let t = format!("{}{field}: {bad}{}", &text()[..start], &text()[end..]);
            let e = load_text(&t).unwrap_err().to_string();
            assert!(e.contains(&format!("analog.{field}")), "{e}");
        }
    }

    #[test]
    fn a_falling_transfer_curve_is_refused() {
        let t = text().replacen("0.500000, 0.62", "0.500000, 0.42", 1);
        assert_ne!(t, text());
        let e = load_text(&t).unwrap_err().to_string();
        assert!(e.contains("analog.transfer_curve.u[17]"), "{e}");
    }

    #[test]
    fn studies_refuse_zero_instances() {
        assert!(enob::enob(&etann(), &network(), 9, 0, 1).is_err());
        assert!(enob::solve_read_noise(&etann(), 6.0, 0, 1).is_err());
        // A target the other effects cannot reach is refused with a reason.
        let e = enob::solve_read_noise(&etann(), 30.0, 2, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("alone give"), "{e}");
    }
}

#[test]
#[ignore = "prints the calibration of the shipped file (run with --ignored --nocapture)"]
fn calibrate() {
    let chip = etann();
    let t = std::time::Instant::now();
    let b = enob::enob_budget(&chip, &network(), 9, 20, 1).unwrap();
    println!("{}", enob::budget_markdown(&chip.name, &b));
    match enob::solve_read_noise(&chip, 6.0, 20, 1) {
        Ok(sigma) => println!(
            "read_noise_sigma_swing for 6.0 neuron bits (20 instances, seed 1): {sigma:.6}"
        ),
        Err(e) => println!("calibration refused: {e}"),
    }
    let r = enob::enob(&chip, &network(), 9, 20, 1).unwrap();
    println!("{}", r.to_markdown());
    println!("(host time {:?})", t.elapsed());
}

/// `analog enob --sensitivity` (issue 12: every number of docs/etann.md
/// from the CLI): the physics each row must show, not the model's own
/// figures. More read noise, programming error or gain mismatch costs
/// network bits (doubling a noise sigma removes about half a bit from an
/// ENOB that noise dominates, never adds one); converter noise far below
/// the calibrated read noise moves nothing measurable. A table whose halves
/// and doubles were swapped fails the same comparator.
#[test]
fn sensitivity_rows_move_the_figures_the_way_the_physics_says() {
    let chip = etann();
    let t = enob::sensitivity(&chip, &network(), 9, 3, 1, 1).unwrap();
    assert_eq!(t.rows.len(), 12, "every number of the table");
    let row = |name: &str| {
        t.rows
            .iter()
            .find(|r| r.number == name)
            .unwrap_or_else(|| panic!("{name} in the table"))
            .clone()
    };
    let costs_bits = |r: &enob::SensitivityRow| r.double.network_enob < r.half.network_enob;
    for name in [
        "read_noise_sigma_swing",
        "programming_error_sigma_fs",
        "neuron_gain_sigma",
    ] {
        let r = row(name);
        assert!(costs_bits(&r), "{name}: {r:?}");
        let mut swapped = r.clone();
        std::mem::swap(&mut swapped.half, &mut swapped.double);
        assert!(
            !costs_bits(&swapped),
            "the comparator catches a swapped row"
        );
    }
    // Read noise dominates the calibrated neuron: doubling it costs between
    // a quarter of a bit and a bit (a pure-noise ENOB would lose exactly 1).
    let r = row("read_noise_sigma_swing");
    let lost = t.shipped.neuron_enob - r.double.neuron_enob;
    assert!(
        (0.25..=1.0).contains(&lost),
        "read noise x2 costs {lost} bits"
    );
    for name in ["dac.noise_sigma_lsb", "adc.noise_sigma_lsb"] {
        let r = row(name);
        for h in [r.half, r.double] {
            assert!(
                (h.neuron_enob - t.shipped.neuron_enob).abs() < 0.05,
                "{name}: converter noise is far below the read noise: {r:?}"
            );
        }
    }
}

#[test]
fn the_spread_comparators_are_seeded_and_deterministic() {
    let chip = etann();
    let s = spec(&chip).clone();
    let net = network();
    let a = instance(&s, &net, 9, 8);
    let b = instance(&s, &net, 9, 8);
    assert_eq!(a.chip_weights(1, 1), b.chip_weights(1, 1));
    assert_ne!(
        a.chip_weights(1, 1),
        instance(&s, &net, 9, 9).chip_weights(1, 1)
    );
    // A one-layer network is placed and measured too (the ENOB neuron).
    let one = Network::from_layers(vec![
        Layer::from_rows(&[vec![0.5, -0.2, 0.1]], &[0.05]).unwrap(),
    ])
    .unwrap();
    let mut inst = instance(&ideal(&s), &one, 1, 1);
    assert!(max_output_diff_pct(&mut inst, &one) < 1e-12);
}

/// `ChipInstance::new` of `net` on `s` for 9 modules: the instance, or the
/// error as text.
fn try_instance(s: &AnalogArraySpec, net: &Network) -> Result<ChipInstance, String> {
    let mapping = plan(&net.shape(), 9, s, etann().parts).unwrap();
    ChipInstance::new(s, net, &mapping, 1).map_err(|e| e.to_string())
}

#[test]
fn a_weight_past_the_analog_grid_is_refused_unless_the_chip_file_saturates() {
    let chip = etann();
    let shipped = spec(&chip).clone();
    assert!(shipped.saturate_weights, "the shipped ETANN file opts in");
    let mut strict = shipped.clone();
    strict.saturate_weights = false;
    // Layer 2 sees the hidden outputs output_low..output_high mapped to
    // -1..1 (a = 2 / (high - low)); a weight w is stored as a w / gain on a
    // grid of 2^(bits-1) - 1 steps of weight_max / (2^(bits-1) - 1) per
    // side, so it holds |w| up to weight_max gain / a, and a value rounds
    // past the grid from 127.5 steps on. All from the chip file.
    let a = 2.0 / (strict.output_high - strict.output_low);
    let levels = 2f64.powi(strict.weight_bits as i32 - 1) - 1.0;
    let top = strict.weight_max * strict.sigmoid_gain / a;
    let past = (levels + 0.5) / levels * top * (1.0 + 1e-9);
    assert_eq!(top, 2.0, "the shipped numbers: 1 x 4 / 2");
    let net = network();
    // The shipped model needs no clipping at the shipped settings.
    let inst = try_instance(&strict, &net).unwrap();
    assert_eq!(inst.programming_clips().at_programming(), 0);
    let with = |w: f64| {
        let mut n = net.clone();
        n.layers_mut()[1].set_weight(0, 3, w);
        n
    };
    // Just inside: the grid's top, and a value that rounds down to it.
    for w in [top, -top, (levels + 0.49) / levels * top] {
        let inst = try_instance(&strict, &with(w)).unwrap_or_else(|e| panic!("{w}: {e}"));
        assert_eq!(inst.programming_clips().targets_clipped, 0, "{w}");
    }
    // Just past: refused, naming the weight, its value and the range.
    for w in [past, -past] {
        let e = try_instance(&strict, &with(w)).expect_err("refused");
        for part in [
            "network: layers[1].weights[0][3]".to_string(),
            format!("{w}"),
            "layer 2, unit 0, input 3".into(),
            format!("at most {top}"),
            "analog.saturate_weights: true".into(),
        ] {
            assert!(e.contains(&part), "{part:?} not in {e}");
        }
        // Opted in (the shipped file): clipped, once per module, and warned.
        let inst = try_instance(&shipped, &with(w)).unwrap();
        assert_eq!(inst.programming_clips().targets_clipped, 9);
    }
    let d = Deployment {
        network: with(past),
        kind: ObjectKind::Planar,
        period: 0.04,
        rho: RhoTable::uniform(3, Rho::uniform(22.5)),
        seed: 1,
    };
    let notes = build(&chip, None, &d).unwrap().info().notes.clone();
    assert!(
        notes.iter().any(|n| n.contains("9 targets past the grid")),
        "{notes:?}"
    );
    let e = build(&with_spec(&chip, strict.clone()), None, &d)
        .err()
        .expect("refused by the strict file")
        .to_string();
    assert!(e.contains("layers[1].weights[0][3]"), "{e}");
    // A bias past the 16 bias rows: refused the same way.
    let mut big = net.clone();
    big.layers_mut()[2].biases_mut()[0] = 200.0;
    let e = try_instance(&strict, &big).expect_err("refused");
    assert!(
        e.contains("layers[2].biases[0]")
            && e.contains("200")
            && e.contains("16 bias rows")
            && e.contains("saturate_weights"),
        "{e}"
    );
    // Why the shipped file opts in: the ENOB sensitivity study halves
    // sigmoid_gain, and the shipped model's hidden weights then ask for
    // more than the grid holds (weight_max x 2 / 2 = 1).
    let mut half = strict.clone();
    half.sigmoid_gain *= 0.5;
    let e = try_instance(&half, &net).expect_err("refused at half gain");
    assert!(e.contains("at most 1"), "{e}");
    half.saturate_weights = true;
    assert!(
        try_instance(&half, &net)
            .unwrap()
            .programming_clips()
            .targets_clipped
            > 0
    );
}
