//! The effective number of bits (ENOB) of the analog array: of one neuron
//! and of the whole network's output, over seeded chip instances, against
//! the ideal (f64) computation; the calibration of the chip file's read
//! noise to a target ENOB ([`solve_read_noise`]); the share of each
//! non-ideality ([`enob_budget`]).
//!
//! Definition: for outputs of full-scale range `FSR` and an RMS error `e`
//! against the ideal, `ENOB = log2(FSR / (sqrt(12) e))`, the bits of an
//! ideal quantiser whose step `FSR / 2^ENOB` gives the same RMS error
//! (`step / sqrt(12)`). Errors and ranges are in the network's bipolar
//! units (`FSR = 2`, the neuron's output swing), so quantisation, offsets,
//! gain errors, the curve's shape, noise and the converters all count.
//!
//! One neuron: a layer-1 neuron of the array (3 signal rows from the DACs
//! plus its bias rows, read through the ADC), as the paper's network uses
//! it. For each of [`NEURON_WEIGHT_SETS`] weight sets, the three weights
//! are drawn uniform over the programmable range `+-(weight_max -
//! headroom)` (the largest set to that bound, so the board scales the
//! inputs to the chip's full input range), the bias uniform over one bias
//! row's range; [`NEURON_INPUTS_PER_SET`] inputs uniform over the DAC's
//! full range. The weights and inputs are the same for every instance
//! (drawn from the study's seed); instances differ in their fixed pattern
//! and noise. Network: every module of the deployed network on the paper's
//! 333 training inputs.

use serde::Serialize;

use crate::hardware::analog::AnalogArraySpec;
use crate::hardware::analog::circuit::{ChipInstance, program_headroom};
use crate::hardware::analog::mapping::plan;
use crate::hardware::chip_file::{ChipFile, Part, Parts};
use crate::net::{Layer, Network, SplitMix64, TrainingSet};
use crate::{Error, Result};

/// Weight sets drawn for one neuron's ENOB.
pub const NEURON_WEIGHT_SETS: usize = 64;
/// Inputs evaluated per weight set.
pub const NEURON_INPUTS_PER_SET: usize = 64;
/// Inputs of the measured neuron (a layer-1 neuron of the paper's network).
pub const NEURON_FAN_IN: usize = 3;
/// The ENOB reported for an error of zero (an ideal chip file).
pub const MAX_ENOB: f64 = 64.0;
/// The most instances one measurement takes.
pub const MAX_INSTANCES: usize = 100_000;

/// `log2(full_scale / (sqrt(12) rms_error))`, at most [`MAX_ENOB`].
pub fn enob_of(full_scale: f64, rms_error: f64) -> f64 {
    if rms_error > 0.0 {
        (full_scale / (12f64.sqrt() * rms_error))
            .log2()
            .min(MAX_ENOB)
    } else {
        MAX_ENOB
    }
}

/// The seeds of `n` instances drawn from `seed` (as the other studies draw
/// them, so instance `k` is the same chip everywhere).
pub fn instance_seeds(seed: u64, n: usize) -> Vec<u64> {
    let mut r = SplitMix64::new(seed);
    (0..n).map(|_| r.next_u64()).collect()
}

/// The analog spec of a chip file, or an error naming the file.
pub fn analog_spec(chip: &ChipFile) -> Result<&AnalogArraySpec> {
    match &chip.part {
        Part::AnalogArray(s) => Ok(s),
        _ => Err(Error::Unsupported(format!(
            "{}: not an analog array chip file",
            chip.name
        ))),
    }
}

/// The RMS error (network units) of one layer-1 neuron of the instance of
/// `instance_seed`, over the weight sets and inputs drawn from
/// `draw_seed` (see the module documentation).
pub fn neuron_rms_error(spec: &AnalogArraySpec, instance_seed: u64, draw_seed: u64) -> Result<f64> {
    let mapping = plan(&[NEURON_FAN_IN, 1], 1, spec, Parts::AsNeeded(1))?;
    let usable = spec.weight_max - program_headroom(spec);
    let g = spec.sigmoid_gain;
    // Network weight of a chip weight W with the DAC's full scale at the
    // chip's full input range: w = g W / a, a = dac.range / input_range.
    let to_net = g * spec.input_range / spec.dac.range;
    let mut rng = SplitMix64::new(draw_seed ^ 0x454E_4F42);
    let mut instance: Option<ChipInstance> = None;
    let (mut sum_sq, mut n) = (0.0f64, 0usize);
    for _ in 0..NEURON_WEIGHT_SETS {
        let mut w: Vec<f64> = (0..NEURON_FAN_IN)
            .map(|_| rng.next_symmetric(usable))
            .collect();
        let (k, _) =
            w.iter().enumerate().fold(
                (0, 0.0f64),
                |(k, m), (j, x)| if x.abs() > m { (j, x.abs()) } else { (k, m) },
            );
        w[k] = usable.copysign(w[k]);
        let b = g * spec.bias_input * rng.next_symmetric(usable);
        let row: Vec<f64> = w.iter().map(|x| x * to_net).collect();
        let net = Network::from_layers(vec![Layer::from_rows(&[row], &[b])?])?;
        let inst = match instance.as_mut() {
            Some(i) => {
                i.program(&net)?;
                i
            }
            None => {
                let mut i = ChipInstance::new(spec, &net, &mapping, instance_seed)?;
                i.reseed_noise(draw_seed);
                instance.insert(i)
            }
        };
        for _ in 0..NEURON_INPUTS_PER_SET {
            let x = [
                rng.next_symmetric(spec.dac.range),
                rng.next_symmetric(spec.dac.range),
                rng.next_symmetric(spec.dac.range),
            ];
            let e = inst.forward(0, x, None) - net.forward(x);
            sum_sq += e * e;
            n += 1;
        }
    }
    Ok((sum_sq / n as f64).sqrt())
}

/// The RMS error (network units) of the output of `network` deployed as
/// `modules` modules on the instance of `instance_seed`, over every module
/// and the paper's 333 training inputs, read noise drawn from `draw_seed`.
pub fn network_rms_error(
    spec: &AnalogArraySpec,
    parts: Parts,
    network: &Network,
    modules: usize,
    instance_seed: u64,
    draw_seed: u64,
) -> Result<f64> {
    let mapping = plan(&network.shape(), modules, spec, parts)?;
    let mut inst = ChipInstance::new(spec, network, &mapping, instance_seed)?;
    inst.reseed_noise(draw_seed);
    let set = TrainingSet::paper();
    let (mut sum_sq, mut n) = (0.0f64, 0usize);
    for m in 0..modules {
        for p in &set.patterns {
            let e = inst.forward(m, p.inputs, None) - network.forward(p.inputs);
            sum_sq += e * e;
            n += 1;
        }
    }
    Ok((sum_sq / n as f64).sqrt())
}

/// The ENOB of one instance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstanceEnob {
    /// The instance's seed.
    pub seed: u64,
    /// One neuron's ENOB.
    pub neuron_enob: f64,
    /// One neuron's RMS error, network units (full scale 2).
    pub neuron_rms_error: f64,
    /// The network output's ENOB.
    pub network_enob: f64,
    /// The network output's RMS error, network units (full scale 2).
    pub network_rms_error: f64,
}

/// The ENOB over instances. `neuron_enob`, `network_enob` and
/// `chips_sampled` are the keys `analog enob --format json` promises.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnobReport {
    /// Part name.
    pub chip: String,
    /// Mean over instances of one neuron's ENOB.
    pub neuron_enob: f64,
    /// Mean over instances of the network output's ENOB.
    pub network_enob: f64,
    /// Instances measured.
    pub chips_sampled: usize,
    /// Lowest and highest neuron ENOB over the instances.
    pub neuron_enob_range: (f64, f64),
    /// Lowest and highest network ENOB over the instances.
    pub network_enob_range: (f64, f64),
    /// Modules the network was deployed as.
    pub modules: usize,
    /// Errors measured per instance for one neuron.
    pub neuron_samples: usize,
    /// Errors measured per instance for the network.
    pub network_samples: usize,
    /// The definition, in words.
    pub definition: String,
    /// Every instance.
    pub instances: Vec<InstanceEnob>,
}

/// The ENOB of one neuron and of `network` (deployed as `modules`
/// modules) over `chips_sampled` instances of `chip` drawn from `seed`.
pub fn enob(
    chip: &ChipFile,
    network: &Network,
    modules: usize,
    chips_sampled: usize,
    seed: u64,
) -> Result<EnobReport> {
    if chips_sampled == 0 || chips_sampled > MAX_INSTANCES {
        return Err(Error::invalid(
            "enob",
            "chips_sampled",
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    let spec = analog_spec(chip)?;
    let mut instances = Vec::with_capacity(chips_sampled);
    for s in instance_seeds(seed, chips_sampled) {
        let ne = neuron_rms_error(spec, s, seed)?;
        let we = network_rms_error(spec, chip.parts, network, modules, s, seed)?;
        instances.push(InstanceEnob {
            seed: s,
            neuron_enob: enob_of(2.0, ne),
            neuron_rms_error: ne,
            network_enob: enob_of(2.0, we),
            network_rms_error: we,
        });
    }
    let n = instances.len() as f64;
    let range = |f: &dyn Fn(&InstanceEnob) -> f64| {
        instances
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    };
    Ok(EnobReport {
        chip: chip.name.clone(),
        neuron_enob: instances.iter().map(|i| i.neuron_enob).sum::<f64>() / n,
        network_enob: instances.iter().map(|i| i.network_enob).sum::<f64>() / n,
        chips_sampled,
        neuron_enob_range: range(&|i| i.neuron_enob),
        network_enob_range: range(&|i| i.network_enob),
        modules,
        neuron_samples: NEURON_WEIGHT_SETS * NEURON_INPUTS_PER_SET,
        network_samples: modules * TrainingSet::paper().len(),
        definition: "ENOB = log2(FSR / (sqrt(12) RMS error)) against the f64 computation, FSR = 2 (the bipolar output range); neuron: a layer-1 neuron (3 DAC inputs and its bias rows, read through the ADC), weights uniform over the programmable range, inputs uniform over the DAC range; network: every module on the paper's 333 training inputs".into(),
        instances,
    })
}

/// The mean neuron ENOB of `spec` over `chips_sampled` instances from
/// `seed`.
pub fn mean_neuron_enob(spec: &AnalogArraySpec, chips_sampled: usize, seed: u64) -> Result<f64> {
    let mut sum = 0.0;
    for s in instance_seeds(seed, chips_sampled) {
        sum += enob_of(2.0, neuron_rms_error(spec, s, seed)?);
    }
    Ok(sum / chips_sampled as f64)
}

/// The `read_noise_sigma_swing` at which the mean neuron ENOB of `chip`
/// (every other number as the file gives it) is `target_enob`, found by
/// bisection to 1e-7 over `0..0.1`; refused, saying why, when the other
/// effects alone are already below the target.
pub fn solve_read_noise(
    chip: &ChipFile,
    target_enob: f64,
    chips_sampled: usize,
    seed: u64,
) -> Result<f64> {
    if chips_sampled == 0 || chips_sampled > MAX_INSTANCES {
        return Err(Error::invalid(
            "enob calibration",
            "chips_sampled",
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    let mut spec = analog_spec(chip)?.clone();
    let mut at = |sigma: f64| {
        spec.read_noise_sigma_swing = sigma;
        mean_neuron_enob(&spec, chips_sampled, seed)
    };
    let floor = at(0.0)?;
    if floor < target_enob {
        return Err(Error::invalid(
            "enob calibration",
            "target",
            format!(
                "{target_enob} bits: the other effects of {} alone give {floor:.3} bits",
                chip.name
            ),
        ));
    }
    let (mut lo, mut hi) = (0.0f64, 0.1f64);
    if at(hi)? > target_enob {
        return Err(Error::invalid(
            "enob calibration",
            "target",
            format!("{target_enob} bits: still above it with a read noise of 0.1 of the swing"),
        ));
    }
    while hi - lo > 1e-7 {
        let mid = 0.5 * (lo + hi);
        if at(mid)? > target_enob {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

pub use crate::hardware::analog::instances::{CopyEffect, effects, ideal_spec};

/// One line of the budget.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BudgetLine {
    /// The effect (`all` for the chip file as it is).
    pub effect: String,
    /// Mean neuron ENOB with only this effect on.
    pub neuron_enob: f64,
    /// Mean network ENOB with only this effect on.
    pub network_enob: f64,
}

/// The ENOB of one neuron and of the network with each effect of the chip
/// file alone (the others ideal), then all together.
pub fn enob_budget(
    chip: &ChipFile,
    network: &Network,
    modules: usize,
    chips_sampled: usize,
    seed: u64,
) -> Result<Vec<BudgetLine>> {
    let spec = analog_spec(chip)?;
    let ideal = ideal_spec(spec);
    let mut lines = Vec::new();
    let mut cases: Vec<(String, AnalogArraySpec)> = effects()
        .into_iter()
        .map(|(name, apply)| {
            let mut s = ideal.clone();
            apply(&mut s, spec);
            (name.to_string(), s)
        })
        .collect();
    cases.push(("all".into(), spec.clone()));
    for (name, s) in cases {
        let mut c = chip.clone();
        c.part = Part::AnalogArray(s);
        let r = enob(&c, network, modules, chips_sampled, seed)?;
        lines.push(BudgetLine {
            effect: name,
            neuron_enob: r.neuron_enob,
            network_enob: r.network_enob,
        });
    }
    Ok(lines)
}

impl EnobReport {
    /// The report as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "## {}: effective number of bits over {} chip instances\n\n{}.\n\n| output | mean ENOB | lowest | highest | samples per instance |\n|---|---|---|---|---|\n",
            self.chip, self.chips_sampled, self.definition
        );
        s += &format!(
            "| one neuron | {:.2} | {:.2} | {:.2} | {} |\n",
            self.neuron_enob,
            self.neuron_enob_range.0,
            self.neuron_enob_range.1,
            self.neuron_samples
        );
        s += &format!(
            "| network ({} modules) | {:.2} | {:.2} | {:.2} | {} |\n",
            self.modules,
            self.network_enob,
            self.network_enob_range.0,
            self.network_enob_range.1,
            self.network_samples
        );
        s
    }
}

/// A budget as Markdown.
pub fn budget_markdown(chip: &str, lines: &[BudgetLine]) -> String {
    let mut s = format!(
        "## {chip}: effective bits with each effect alone\n\n| effect | neuron ENOB | network ENOB |\n|---|---|---|\n"
    );
    for l in lines {
        s += &format!(
            "| {} | {:.2} | {:.2} |\n",
            l.effect, l.neuron_enob, l.network_enob
        );
    }
    s
}
