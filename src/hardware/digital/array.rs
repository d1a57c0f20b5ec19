//! The mapped, cascaded array of units: each unit's 32 x 32 weight array
//! and bias preload programmed from the [`QuantizedNetwork`] by the
//! [`Mapping`], simulated unit by unit (load the input slots from the
//! layer's bus, accumulate every slot into every node, pass partial sums
//! down the chain, look the tail's sums up in the table, put the outputs on
//! the next bus), with the timing of one step and of a full pipeline.
//!
//! Timing (all in unit clocks, from the chip file):
//! - a unit takes `slots x cycles_per_input + pattern_overhead_cycles` per
//!   pattern (`slots` = every input slot if the sequencer steps through all
//!   of them, else the slots used; `cycles_per_input` = `input_bits` when
//!   bit-serial, 1 when word-parallel);
//! - a bus moves `bus_word_cycles` per word; each distinct word is written
//!   once and every unit that needs it listens (broadcast);
//! - a chain link passes `partial_sum_word_cycles` per node slot in use.
//!
//! The latency of one step is every bus plus, per layer, the slowest chain
//! (its units one after the other, with the partial-sum transfers between
//! them). With the pipeline full (units, buses and links double-buffered,
//! an assumption) a new step starts every `max(unit, bus, link)` cycles.

use std::path::Path;

use super::DigitalUnitSpec;
use super::arith::{Register, shift_round};
use super::mapping::{Mapping, Wire};
use super::program::QuantizedNetwork;
use crate::hardware::cost::{Counters, Stage, StepCost};
use crate::hardware::host::NeuralAccelerator;
use crate::hardware::implementation::{ImplementationInfo, Tolerance};
use crate::hardware::part::{ChipHeader, Deployment, PartKind, Parts};
use crate::net::Network;
use crate::{Error, Result};

/// The tolerance the model declares against the f64 reference on smooth,
/// noise-free scenarios with the paper-like file (8-bit words, 256-entry
/// table). Measured on circle, modulated circle, sinusoid and line paths
/// (rho = 22.5 max|D1| / 18): at most 0.09 % RMS and 0.23 % max of the
/// range; declared with a margin of about 3 to 4 (see `docs/cnu.md`). Other
/// widths declare it scaled by [`scaled_tolerance`].
pub const PAPER_LIKE_TOLERANCE: Tolerance = Tolerance {
    position_rms_pct: 0.3,
    position_max_pct: 1.0,
    exact: false,
};

/// Network output error of the paper-like file with the default model on
/// the 333 training inputs (RMS, max; normalised units), measured: the
/// reference that [`PAPER_LIKE_TOLERANCE`] goes with.
pub const PAPER_LIKE_NETWORK_ERROR: (f64, f64) = (0.0201, 0.0612);

/// The tolerance declared for a network whose output error on the training
/// inputs is `(rms, max)`: the paper-like tolerance, widened in proportion
/// when the chip file's widths (or the model) make the network less exact,
/// never narrowed.
pub fn scaled_tolerance(rms: f64, max: f64) -> Tolerance {
    let (ref_rms, ref_max) = PAPER_LIKE_NETWORK_ERROR;
    let scale = (rms / ref_rms).max(max / ref_max).max(1.0);
    Tolerance {
        position_rms_pct: PAPER_LIKE_TOLERANCE.position_rms_pct * scale,
        position_max_pct: PAPER_LIKE_TOLERANCE.position_max_pct * scale,
        exact: false,
    }
}

/// RMS and largest difference between the integer network (direct
/// evaluator) and the f64 network on the inputs of the paper's training set.
pub fn training_set_error(net: &QuantizedNetwork, network: &Network) -> Result<(f64, f64)> {
    if net.inputs() != 3 || net.outputs() != 1 {
        return Ok((0.0, 0.0));
    }
    let direct = super::direct::DirectEvaluator::new(net);
    let mut counters = Counters::default();
    let mut clipped = 0;
    let (mut sum2, mut max) = (0.0f64, 0.0f64);
    let set = crate::net::TrainingSet::paper();
    for p in &set.patterns {
        let words: Vec<i64> = p
            .inputs
            .iter()
            .map(|&x| net.quantize_input(x, &mut clipped))
            .collect();
        let y = net.output_value(direct.evaluate(&words, &mut counters)?[0]);
        let e = (y - network.forward(p.inputs)).abs();
        sum2 += e * e;
        max = max.max(e);
    }
    Ok(((sum2 / set.len() as f64).sqrt(), max))
}

/// One unit's program.
#[derive(Clone, Debug)]
struct UnitProgram {
    /// `weights[node_slot * unit_inputs + slot]`.
    weights: Vec<i64>,
    /// For each input slot, the position of its word on the layer's bus.
    sources: Vec<Option<usize>>,
    /// Clocks per pattern.
    cycles: u64,
}

/// Timing of the mapped array, in unit clocks.
#[derive(Clone, Debug, PartialEq)]
pub struct PipelineTiming {
    /// Unit clock, hertz.
    pub clock_hz: f64,
    /// Clocks of the bus in front of each layer, and (last) of the output bus.
    pub bus_cycles: Vec<u64>,
    /// Clocks of each layer: its slowest chain, partial-sum transfers included.
    pub layer_cycles: Vec<u64>,
    /// Clocks of the busiest resource (unit, bus or chain link) per step.
    pub interval_cycles: u64,
    /// What limits the interval.
    pub bottleneck: String,
}

impl PipelineTiming {
    /// Clocks from the first input word to the last output word of a step.
    pub fn latency_cycles(&self) -> u64 {
        self.bus_cycles.iter().sum::<u64>() + self.layer_cycles.iter().sum::<u64>()
    }

    /// Seconds of one step through the array.
    pub fn latency_seconds(&self) -> f64 {
        self.latency_cycles() as f64 / self.clock_hz
    }

    /// Steps per second with the pipeline full.
    pub fn steps_per_second(&self) -> f64 {
        self.clock_hz / self.interval_cycles as f64
    }
}

/// The mapped, cascaded array of units as a [`NeuralAccelerator`].
#[derive(Clone, Debug)]
pub struct CnuArray {
    spec: DigitalUnitSpec,
    net: QuantizedNetwork,
    mapping: Mapping,
    programs: Vec<UnitProgram>,
    /// For each layer and chain, the head's preload per node slot.
    preloads: Vec<Vec<Vec<i64>>>,
    timing: PipelineTiming,
    accumulator: Register,
    layer_names: Vec<String>,
    info: ImplementationInfo,
    counters: Counters,
    // Scratch, reused every step.
    buses: Vec<Vec<i64>>,
}

impl CnuArray {
    /// The array for `deployment` on the part of `chip` (read from `path`).
    pub fn new(
        spec: &DigitalUnitSpec,
        chip: &dyn ChipHeader,
        path: Option<&Path>,
        deployment: &Deployment,
    ) -> Result<Self> {
        let mut a = Self::with_network(
            spec,
            &deployment.network,
            deployment.kind.modules(),
            chip.parts(),
        )?;
        a.info.name = chip.name().to_string();
        a.info.chip_file = path.map(Path::to_path_buf);
        Ok(a)
    }

    /// The array for `modules` copies of `network` on at most `parts` units.
    pub fn with_network(
        spec: &DigitalUnitSpec,
        network: &Network,
        modules: usize,
        parts: Parts,
    ) -> Result<Self> {
        Self::build(spec, network, modules, parts, true)
    }

    /// [`CnuArray::new`] without the training-set accuracy note (333
    /// evaluations of the integer network): what golden vectors need, which
    /// never read the report notes.
    pub fn for_vectors(
        spec: &DigitalUnitSpec,
        chip: &dyn ChipHeader,
        deployment: &Deployment,
    ) -> Result<Self> {
        let mut a = Self::build(
            spec,
            &deployment.network,
            deployment.kind.modules(),
            chip.parts(),
            false,
        )?;
        a.info.name = chip.name().to_string();
        Ok(a)
    }

    fn build(
        spec: &DigitalUnitSpec,
        network: &Network,
        modules: usize,
        parts: Parts,
        accuracy: bool,
    ) -> Result<Self> {
        spec.validate("digital unit", "digital")?;
        let net = QuantizedNetwork::new(spec, network)?;
        let mapping = Mapping::new(
            modules,
            &network.shape(),
            spec.inputs as usize,
            spec.nodes as usize,
        )?;
        let used = mapping.unit_count();
        if used > parts.max() as usize {
            return Err(Error::Unsupported(format!(
                "the {modules} modules need {used} units ({}), but the chip file allows {} (parts: {parts:?})",
                mapping
                    .layers
                    .iter()
                    .enumerate()
                    .map(|(k, l)| format!("layer {}: {}", k + 1, l.units()))
                    .collect::<Vec<_>>()
                    .join(", "),
                parts.max()
            )));
        }
        let (ui, un) = (mapping.unit_inputs, mapping.unit_nodes);
        let mut programs = Vec::with_capacity(used);
        let mut preloads = Vec::new();
        for (k, layer) in mapping.layers.iter().enumerate() {
            let q = &net.layers[k];
            let mut layer_preloads = Vec::new();
            for chain in &layer.chains {
                let mut preload = vec![0i64; un];
                for (n, w) in chain.nodes.iter().enumerate() {
                    preload[n] = q.biases[w.index];
                }
                layer_preloads.push(preload);
                for &id in &chain.units {
                    let unit = &mapping.units[id];
                    let mut weights = vec![0i64; un * ui];
                    for (n, node) in chain.nodes.iter().enumerate() {
                        for (s, slot) in unit.slots.iter().enumerate() {
                            if let Some(input) = slot
                                && input.module == node.module
                            {
                                weights[n * ui + s] =
                                    q.weights[node.index * q.inputs + input.index];
                            }
                        }
                    }
                    let sources = unit
                        .slots
                        .iter()
                        .map(|s| s.map(|w| bus_position(w, layer.inputs)))
                        .collect();
                    programs.push(UnitProgram {
                        weights,
                        sources,
                        cycles: spec.unit_pattern_cycles(unit.slots_used()),
                    });
                }
            }
            preloads.push(layer_preloads);
        }
        let timing = timing(spec, &mapping, &programs);
        let (err_rms, err_max) = if accuracy {
            training_set_error(&net, network)?
        } else {
            (0.0, 0.0)
        };
        let mut notes = mapping.summary();
        if accuracy {
            notes.push(format!(
                "network output vs f64 on the 333 training inputs: rms {err_rms:.5}, max {err_max:.5} (normalised units)"
            ));
        }
        notes.push(format!(
            "{used} units of {} allowed; the array alone takes {} cycles = {:.2} us per step (the row's latency adds the host's conditioning and the transfers, see the stage table); full pipeline {:.0} steps/s (limited by {}); one unit rated {:.0} patterns/s",
            parts.max(),
            timing.latency_cycles(),
            timing.latency_seconds() * 1e6,
            timing.steps_per_second(),
            timing.bottleneck,
            spec.rated_patterns_per_second()
        ));
        for (k, l) in net.layers.iter().enumerate() {
            notes.push(format!(
                "layer {}: weights x 2^{}, inputs x 2^{}, index shift {}, worst-case sum {} ({} bits of {})",
                k + 1,
                l.weight_frac_bits,
                l.input_frac_bits,
                l.shift,
                l.worst_case_sum,
                l.worst_case_bits,
                spec.accumulator_bits
            ));
        }
        notes.extend(net.warnings.iter().cloned());
        if let Parts::Exactly(n) = parts
            && (n as usize) > used
        {
            notes.push(format!("{} of the {n} units are idle", n as usize - used));
        }
        let info = ImplementationInfo {
            name: "CNU3232S-like digital neural unit".into(),
            chip_file: None,
            kind: DigitalUnitSpec::IMPLEMENTATION,
            parts: used,
            precision: spec.precision(),
            tolerance: scaled_tolerance(err_rms, err_max),
            notes,
        };
        let buses = network
            .shape()
            .iter()
            .map(|&w| vec![0; w * modules])
            .collect();
        let layer_names: Vec<String> = (1..=net.layers.len())
            .map(|k| format!("layer {k}"))
            .collect();
        let mut counters = Counters::default();
        counters.stage("input");
        for name in &layer_names {
            counters.stage(name);
        }
        Ok(CnuArray {
            accumulator: Register::new(spec.accumulator_bits),
            spec: spec.clone(),
            net,
            mapping,
            programs,
            preloads,
            timing,
            layer_names,
            info,
            counters,
            buses,
        })
    }

    /// The integer network the units run.
    pub fn network(&self) -> &QuantizedNetwork {
        &self.net
    }

    /// Where everything runs.
    pub fn mapping(&self) -> &Mapping {
        &self.mapping
    }

    /// The timing of a step and of the full pipeline.
    pub fn timing(&self) -> &PipelineTiming {
        &self.timing
    }

    /// The part's parameters.
    pub fn spec(&self) -> &DigitalUnitSpec {
        &self.spec
    }

    /// Modules served.
    pub fn modules(&self) -> usize {
        self.mapping.modules
    }

    /// Sets the tolerance the implementation declares (for chip files far
    /// from the paper-like one, whose accuracy was measured otherwise).
    pub fn set_tolerance(&mut self, tolerance: Tolerance) {
        self.info.tolerance = tolerance;
    }

    /// The words on the bus in front of layer `k + 1` at the last step
    /// (`k = 0`: the input words; `k = layers`: the output words), module by
    /// module.
    pub fn bus_words(&self, k: usize) -> &[i64] {
        self.buses.get(k).map_or(&[], Vec::as_slice)
    }

    /// The weight array of unit `unit`, `[node_slot * unit_inputs + slot]`
    /// (empty for an unknown unit).
    pub fn unit_weights(&self, unit: usize) -> &[i64] {
        self.programs
            .get(unit)
            .map_or(&[], |p| p.weights.as_slice())
    }

    /// Runs one step on input words: `inputs[m * I + j]` is input `j` of
    /// module `m`; the outputs come out the same way (`outputs[m * O + i]`).
    pub fn run_words(&mut self, inputs: &[i64], outputs: &mut Vec<i64>) -> Result<()> {
        if inputs.len() != self.buses[0].len() {
            return Err(Error::invalid(
                "cnu array",
                "inputs",
                format!(
                    "{} words for {} modules x {} inputs",
                    inputs.len(),
                    self.mapping.modules,
                    self.net.inputs()
                ),
            ));
        }
        self.buses[0].copy_from_slice(inputs);
        let (ui, un) = (self.mapping.unit_inputs, self.mapping.unit_nodes);
        let table = &self.net.table;
        let (idx_min, idx_max) = (table.index_min(), table.index_max());
        let mut slot_values = vec![0i64; ui];
        let mut acc = vec![0i64; un];
        for (k, layer) in self.mapping.layers.iter().enumerate() {
            let (before, after) = self.buses.split_at_mut(k + 1);
            let bus_in = &before[k];
            let bus_out = &mut after[0];
            let stage = self
                .counters
                .stages
                .get_mut(&self.layer_names[k])
                .expect("created with the array");
            let shift = self.net.layers[k].shift;
            for (c, chain) in layer.chains.iter().enumerate() {
                acc.copy_from_slice(&self.preloads[k][c]);
                for &id in &chain.units {
                    let program = &self.programs[id];
                    for (v, src) in slot_values.iter_mut().zip(&program.sources) {
                        *v = src.map_or(0, |p| bus_in[p]);
                    }
                    for (n, a) in acc.iter_mut().enumerate() {
                        let row = &program.weights[n * ui..(n + 1) * ui];
                        for (&w, &x) in row.iter().zip(&slot_values) {
                            *a = self.accumulator.add(*a, w * x, self.spec.overflow, stage);
                        }
                    }
                }
                for (n, node) in chain.nodes.iter().enumerate() {
                    let mut index = shift_round(acc[n], shift, self.spec.rounding);
                    if index < idx_min || index > idx_max {
                        stage.clipped += 1;
                        index = index.clamp(idx_min, idx_max);
                    }
                    bus_out[bus_position(*node, layer.nodes)] =
                        table.entries[(index - idx_min) as usize];
                }
            }
        }
        outputs.clear();
        outputs.extend_from_slice(self.buses.last().expect("at least one layer"));
        Ok(())
    }
}

/// Position of a module's value on a bus of `width` words per module.
fn bus_position(w: Wire, width: usize) -> usize {
    w.module * width + w.index
}

fn timing(spec: &DigitalUnitSpec, mapping: &Mapping, programs: &[UnitProgram]) -> PipelineTiming {
    let t = &spec.timing;
    let bus_word = t.bus_word_cycles as u64;
    let link_word = t.partial_sum_word_cycles as u64;
    let modules = mapping.modules as u64;
    let mut bus_cycles: Vec<u64> = mapping
        .layers
        .iter()
        .map(|l| modules * l.inputs as u64 * bus_word)
        .collect();
    let last = mapping.layers.last().map_or(0, |l| l.nodes as u64);
    bus_cycles.push(modules * last * bus_word);
    let mut layer_cycles = Vec::new();
    let mut interval = (0u64, String::new());
    let mut consider = |cycles: u64, what: String| {
        if cycles > interval.0 {
            interval = (cycles, what);
        }
    };
    for (k, &b) in bus_cycles.iter().enumerate() {
        let name = if k == mapping.layers.len() {
            "the output bus".to_string()
        } else {
            format!("the bus into layer {}", k + 1)
        };
        consider(b, name);
    }
    for (k, layer) in mapping.layers.iter().enumerate() {
        let mut slowest = 0;
        for chain in &layer.chains {
            let link = chain.nodes.len() as u64 * link_word;
            let units: u64 = chain.units.iter().map(|&u| programs[u].cycles).sum();
            slowest = slowest.max(units + (chain.units.len() as u64 - 1) * link);
            for &u in &chain.units {
                consider(
                    programs[u].cycles,
                    format!("unit accumulation ({} cycles)", programs[u].cycles),
                );
            }
            if chain.units.len() > 1 {
                consider(link, format!("a partial-sum link in layer {}", k + 1));
            }
        }
        layer_cycles.push(slowest);
    }
    PipelineTiming {
        clock_hz: t.clock_hz,
        bus_cycles,
        layer_cycles,
        interval_cycles: interval.0.max(1),
        bottleneck: interval.1,
    }
}

impl NeuralAccelerator for CnuArray {
    fn info(&self) -> &ImplementationInfo {
        &self.info
    }

    fn modules(&self) -> usize {
        self.mapping.modules
    }

    fn evaluate(
        &mut self,
        inputs: &[[f64; 3]],
        outputs: &mut [f64],
        cost: &mut StepCost,
    ) -> Result<()> {
        let modules = self.mapping.modules;
        let mut words = Vec::with_capacity(3 * modules);
        let clipped = &mut self.counters.stage("input").clipped;
        for triplet in inputs {
            for &x in triplet {
                words.push(self.net.quantize_input(x, clipped));
            }
        }
        let mut out_words = Vec::with_capacity(modules);
        self.run_words(&words, &mut out_words)?;
        let per_module = self.net.outputs();
        for (m, o) in outputs.iter_mut().enumerate() {
            *o = self.net.output_value(out_words[m * per_module]);
        }
        let clock = self.timing.clock_hz;
        for (k, &cycles) in self.timing.layer_cycles.iter().enumerate() {
            cost.push(Stage::from_cycles(
                format!("bus {}", k + 1),
                "cnu bus",
                self.timing.bus_cycles[k],
                clock,
            ));
            cost.push(Stage::from_cycles(
                self.layer_names[k].clone(),
                "cnu",
                cycles,
                clock,
            ));
        }
        cost.push(Stage::from_cycles(
            "bus out",
            "cnu bus",
            *self.timing.bus_cycles.last().unwrap_or(&0),
            clock,
        ));
        Ok(())
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset_counters(&mut self) {
        self.counters.reset();
    }
}
