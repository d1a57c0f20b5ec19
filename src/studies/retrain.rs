//! Chip-in-the-loop retraining of an analog array ([`retrain`]): the f64
//! weights trained by backpropagation through the emulated chips'
//! activations (the straight-through rule), the chips reprogrammed after
//! every batch, the result measured on held-out instances; and the work it
//! is budgeted for before it starts (its training, the programming of every
//! tuning instance, the synapses held in memory, the measurements).

use rayon::prelude::*;
use serde::Serialize;

use super::analog::{
    MAX_INSTANCES, Spread, analog_spec, check_study_work, instance_seeds, measure,
};
use crate::hardware::Deployment;
use crate::hardware::analog::instances::{BareInstance, BoardInstance, ChipInLoop};
use crate::hardware::chip_file::ChipFile;
use crate::harness::ReferencePath;
use crate::net::{Network, SplitMix64, TrainingSet};
use crate::{Error, Result};

/// Weight visits ([`crate::work`]) one synapse of one instance costs each
/// time retraining draws and programs it: measured, `analog retrain
/// --tuning-chips 4000 --epochs 1` (10 programmings of the 15,360 synapses
/// of an instance's three ETANNs) took 21.5 s, 35 ns or about 53 visits a
/// synapse at the 0.66 ns a visit the limit is calibrated on; rounded up.
pub const PROGRAMMING_VISIT_COST: u64 = 64;

/// Synapses retraining holds in memory at once over its tuning instances:
/// 5e7, about 2.1 GB at the 42 bytes a synapse measured (`/usr/bin/time`:
/// 2.56 GB peak for 4,000 instances of 15,360).
pub const MAX_HELD_SYNAPSES: u64 = 50_000_000;

/// How to retrain with the chip in the loop.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RetrainSettings {
    /// Chip instances whose forward pass the tuning runs through.
    pub tuning_chips: usize,
    /// Other instances the result is measured on.
    pub held_out_chips: usize,
    /// Passes over the paper's 333 training patterns.
    pub epochs: usize,
    /// Learning rate of the mean gradient of a batch at the first epoch;
    /// it falls linearly to zero over the epochs.
    pub learning_rate: f64,
    /// Patterns between two re-programmings of the chips.
    pub batch: usize,
    /// Seed of the presentation order (instances come from the deployment's).
    pub seed: u64,
}

impl Default for RetrainSettings {
    fn default() -> Self {
        RetrainSettings {
            tuning_chips: 4,
            held_out_chips: 8,
            epochs: 40,
            learning_rate: 0.1,
            batch: 37,
            seed: 1,
        }
    }
}

/// Accuracy of a network on held-out instances.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeldOut {
    /// RMS error against the training targets (normalised units), over
    /// instances.
    pub training_rms: Spread,
    /// RMS position loss on the path against the f64 predictor with the
    /// original network, % of range, over instances.
    pub path_rms_pct: Spread,
}

/// Before and after chip-in-the-loop retraining.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RetrainReport {
    /// Part name.
    pub chip: String,
    /// The settings.
    pub settings: RetrainSettings,
    /// The f64 network's own RMS error on the training targets.
    pub float_training_rms: f64,
    /// The original network on the held-out instances.
    pub before: HeldOut,
    /// The retrained network on the same held-out instances.
    pub after: HeldOut,
    /// Times every tuning chip was re-programmed.
    pub reprogrammings: usize,
    /// Those re-programmings as a share of the chip file's write endurance, %.
    pub endurance_used_pct: f64,
}

/// RMS error of every module of `instance` against the training targets.
fn training_rms(instance: &mut dyn ChipInLoop, set: &TrainingSet) -> f64 {
    let mut sum = 0.0;
    let mut n = 0;
    for m in 0..instance.modules() {
        for p in &set.patterns {
            let e = instance.forward(m, p.inputs, None) - p.target;
            sum += e * e;
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

fn held_out(
    chip: &ChipFile,
    deployment: &Deployment,
    network: &Network,
    path: &ReferencePath,
    seeds: &[u64],
    set: &TrainingSet,
) -> Result<HeldOut> {
    let (path_loss, train): (Vec<f64>, Vec<f64>) = seeds
        .par_iter()
        .map(|&seed| {
            crate::placement::task_started();
            let mut board = BoardInstance::new(analog_spec(chip)?, chip, deployment, seed)?;
            board.program(network)?;
            let loss = measure(&mut board, path, seed)?.position_rms_pct;
            board.reset_noise();
            Ok((loss, training_rms(&mut board, set)))
        })
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .unzip();
    Ok(HeldOut {
        training_rms: Spread::of(&train),
        path_rms_pct: Spread::of(&path_loss),
    })
}

/// Fine-tunes `deployment.network` through the emulated forward pass of
/// `tuning_chips` instances (their quantisation, mismatch and read noise;
/// hidden activations read through the ADC), by backpropagation on the host
/// with the host's f64 copy of the weights (the straight-through rule:
/// gradients from the chip's activations, updates to the f64 weights, the
/// chips re-programmed after every batch), on the paper's training set.
/// Returns the report (measured on `held_out_chips` other instances) and
/// the retrained network.
pub fn retrain(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
    settings: &RetrainSettings,
) -> Result<(RetrainReport, Network)> {
    check_retrain_settings(chip, deployment, settings)?;
    // Measuring: every held-out instance over the path, before and after.
    check_study_work(
        "retraining",
        &[
            ("measurements", 2),
            ("held-out instances", settings.held_out_chips as u64),
        ],
        deployment,
        samples,
    )?;
    let spec = analog_spec(chip)?;
    let set = TrainingSet::paper();
    let path = ReferencePath::new(deployment, samples, working_range)?;
    let modules = deployment.kind.modules();
    let seeds = instance_seeds(
        deployment.seed,
        settings.tuning_chips + settings.held_out_chips,
    );
    let (tune_seeds, held_seeds) = seeds.split_at(settings.tuning_chips);

    let original = deployment.network.clone();
    let before = held_out(chip, deployment, &original, &path, held_seeds, &set)?;

    let mut net = original.clone();
    let mut chips = tune_seeds
        .iter()
        .map(|&s| BareInstance::new(spec, chip, &net, modules, s))
        .collect::<Result<Vec<_>>>()?;
    let mut rng = SplitMix64::new(settings.seed);
    let mut order: Vec<usize> = (0..set.len()).collect();
    let layers = net.layers().len();
    let mut grads: Vec<(Vec<f64>, Vec<f64>)> = net
        .layers()
        .iter()
        .map(|l| (vec![0.0; l.inputs() * l.outputs()], vec![0.0; l.outputs()]))
        .collect();
    let mut trace = Vec::with_capacity(layers);
    let mut reprogrammings = 0;
    let mut presented = 0usize;
    let mut in_batch = 0usize;
    for epoch in 0..settings.epochs {
        // The rate falls linearly to zero over the epochs: the gradients
        // carry the chips' read noise, and a constant rate leaves the
        // weights wherever the last noisy batches took them.
        let rate = settings.learning_rate * (1.0 - epoch as f64 / settings.epochs as f64);
        rng.shuffle(&mut order);
        for &pi in &order {
            let p = set.patterns[pi];
            let k = presented % chips.len();
            let m = (presented / chips.len()) % modules;
            presented += 1;
            trace.clear();
            chips[k].forward(m, p.inputs, Some(&mut trace));
            accumulate_gradients(&net, &trace, p.inputs, p.target, &mut grads);
            in_batch += 1;
            if in_batch == settings.batch {
                apply(&mut net, &mut grads, rate / in_batch as f64);
                for c in &mut chips {
                    c.program(&net)?;
                }
                reprogrammings += 1;
                in_batch = 0;
            }
        }
    }
    if in_batch > 0 {
        let last = settings.learning_rate / settings.epochs.max(1) as f64;
        apply(&mut net, &mut grads, last / in_batch as f64);
        reprogrammings += 1;
    }
    let after = held_out(chip, deployment, &net, &path, held_seeds, &set)?;
    let float_training_rms = {
        let s: f64 = set
            .patterns
            .iter()
            .map(|p| (original.forward(p.inputs) - p.target).powi(2))
            .sum();
        (s / set.len() as f64).sqrt()
    };
    Ok((
        RetrainReport {
            chip: chip.name.clone(),
            settings: settings.clone(),
            float_training_rms,
            before,
            after,
            reprogrammings,
            endurance_used_pct: 100.0 * reprogrammings as f64 / spec.write_endurance_cycles as f64,
        },
        net,
    ))
}

/// Refuses retraining settings that cannot run or are past the work budget
/// (`crate::work`), before anything is built.
fn check_retrain_settings(
    chip: &ChipFile,
    deployment: &Deployment,
    settings: &RetrainSettings,
) -> Result<()> {
    use crate::CommandOption;
    let bad = |f: &str, m: &str| Err(Error::invalid("retraining", f, m.to_string()));
    let bad_option = |o, m: &str| Err(Error::option("retraining", o, m.to_string()));
    if settings.tuning_chips == 0 {
        return bad_option(
            CommandOption::TuningChips,
            "0: tune through at least one instance",
        );
    }
    if settings.held_out_chips == 0 {
        return bad_option(
            CommandOption::HeldOutChips,
            "0: measure on at least one instance",
        );
    }
    for (option, n) in [
        (CommandOption::TuningChips, settings.tuning_chips),
        (CommandOption::HeldOutChips, settings.held_out_chips),
    ] {
        if n > MAX_INSTANCES {
            return Err(Error::option(
                "retraining",
                option,
                format!("{n}: at most {MAX_INSTANCES} instances"),
            ));
        }
    }
    // The work budget (crate::work): every epoch runs every pattern through
    // every tuning instance; measuring runs them through the held-out ones.
    let weights = crate::work::weights_of(&deployment.network.shape());
    let patterns = TrainingSet::paper().len() as u64;
    crate::work::check(
        "retraining",
        &[
            ("epochs", settings.epochs as u64),
            ("patterns", patterns),
            ("tuning instances", settings.tuning_chips as u64),
            ("weights", weights),
        ],
    )?;
    if settings.batch == 0 {
        return bad("batch", "0 patterns per batch");
    }
    // Every batch reprograms every tuning instance, and all of them are held
    // at once: the synapses of the arrays the mapping uses, each drawn and
    // programmed (PROGRAMMING_VISIT_COST visits a synapse), and kept in
    // memory (MAX_HELD_SYNAPSES).
    let spec = analog_spec(chip)?;
    let mapping = crate::hardware::analog::mapping::plan(
        &deployment.network.shape(),
        deployment.kind.modules(),
        spec,
        chip.parts,
    )?;
    let synapses = mapping.chips as u64
        * u64::from(spec.neurons)
        * (u64::from(spec.signal_rows) + u64::from(spec.bias_rows));
    let programmings = (settings.epochs as u64 * patterns).div_ceil(settings.batch as u64) + 1;
    crate::work::check(
        "retraining",
        &[
            ("programmings", programmings),
            ("tuning instances", settings.tuning_chips as u64),
            ("synapses", synapses),
            ("visits per synapse", PROGRAMMING_VISIT_COST),
        ],
    )?;
    let held = settings.tuning_chips as u64 * synapses;
    if held > MAX_HELD_SYNAPSES {
        return Err(Error::option(
            "retraining",
            CommandOption::TuningChips,
            format!(
                "{}: {} instances of {synapses} synapses each are {held} synapses held at once, past the {MAX_HELD_SYNAPSES} the study keeps in memory (about 42 bytes a synapse); at most {}",
                settings.tuning_chips,
                settings.tuning_chips,
                MAX_HELD_SYNAPSES / synapses.max(1)
            ),
        ));
    }
    if !(settings.learning_rate.is_finite() && settings.learning_rate > 0.0) {
        return bad("learning_rate", "must be a positive number");
    }
    Ok(())
}

/// Adds one pattern's gradients to `grads` by backpropagation through the
/// chip's activations `trace` (the straight-through rule: the f64 weights'
/// derivatives, the chip's outputs).
fn accumulate_gradients(
    net: &Network,
    trace: &[Vec<f64>],
    inputs: [f64; 3],
    target: f64,
    grads: &mut [(Vec<f64>, Vec<f64>)],
) {
    let layers = net.layers().len();
    let mut delta: Vec<f64> = {
        let y = trace[layers - 1][0];
        vec![(y - target) * 0.5 * (1.0 - y * y)]
    };
    for l in (0..layers).rev() {
        let layer = &net.layers()[l];
        let prev: Vec<f64> = if l == 0 {
            inputs.to_vec()
        } else {
            trace[l - 1].clone()
        };
        let (gw, gb) = &mut grads[l];
        for i in 0..layer.outputs() {
            gb[i] += delta[i];
            for j in 0..layer.inputs() {
                gw[i * layer.inputs() + j] += delta[i] * prev[j];
            }
        }
        if l > 0 {
            delta = (0..layer.inputs())
                .map(|j| {
                    let s: f64 = (0..layer.outputs())
                        .map(|i| layer.weight(i, j) * delta[i])
                        .sum();
                    s * 0.5 * (1.0 - prev[j] * prev[j])
                })
                .collect();
        }
    }
}

fn apply(net: &mut Network, grads: &mut [(Vec<f64>, Vec<f64>)], rate: f64) {
    for (layer, (gw, gb)) in net.layers_mut().iter_mut().zip(grads.iter_mut()) {
        let (ins, outs) = (layer.inputs(), layer.outputs());
        for i in 0..outs {
            for j in 0..ins {
                let w = layer.weight(i, j) - rate * gw[i * ins + j];
                layer.set_weight(i, j, w);
            }
            layer.biases_mut()[i] -= rate * gb[i];
        }
        gw.iter_mut().for_each(|g| *g = 0.0);
        gb.iter_mut().for_each(|g| *g = 0.0);
    }
}
