//! What the mapping of a deployment onto CNU units comes to, for the CLI and
//! reports: units per layer, chains, the latency of a step, the throughput
//! of a full pipeline and what limits it, the rated figure of one unit, and
//! the worst-case accumulator sums.

use serde::Serialize;

use super::DigitalUnitSpec;
use super::array::CnuArray;
use crate::Result;
use crate::hardware::chip_file::ChipFile;
use crate::hardware::planner::Deployment;

/// One layer of the mapping.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LayerReport {
    /// Layer, from 1.
    pub layer: usize,
    /// Inputs and nodes per module.
    pub shape: (usize, usize),
    /// Units of the layer.
    pub units: usize,
    /// Chains side by side.
    pub chains: usize,
    /// Units in the longest chain.
    pub longest_chain: usize,
    /// Clocks of the layer (its slowest chain, partial sums included).
    pub cycles: u64,
    /// Clocks of the bus in front of it.
    pub bus_cycles: u64,
    /// Largest magnitude a partial sum can reach, and the bits it needs.
    pub worst_case_sum: (i64, u32),
}

/// The mapping of a deployment onto units and its timing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MappingReport {
    /// Part name.
    pub part: String,
    /// Modules mapped.
    pub modules: usize,
    /// Units used.
    pub units: usize,
    /// Units the chip file allows.
    pub units_allowed: u32,
    /// Per layer.
    pub layers: Vec<LayerReport>,
    /// Clocks of the output bus.
    pub output_bus_cycles: u64,
    /// Clocks of one step through the array.
    pub latency_cycles: u64,
    /// Seconds of one step through the array.
    pub latency_seconds: f64,
    /// Steps per second with the pipeline full.
    pub steps_per_second: f64,
    /// What limits the full pipeline.
    pub bottleneck: String,
    /// Patterns per second of one unit using all its inputs.
    pub rated_patterns_per_second: f64,
    /// Accumulator width of the part.
    pub accumulator_bits: u32,
    /// Build-time warnings.
    pub warnings: Vec<String>,
}

/// Maps `deployment` onto the units of `chip` (refusing, with the reason,
/// what does not fit) and reports the result.
pub fn mapping_report(
    spec: &DigitalUnitSpec,
    chip: &ChipFile,
    deployment: &Deployment,
) -> Result<MappingReport> {
    let array = CnuArray::new(spec, chip, None, deployment)?;
    Ok(report_of(&array, chip))
}

/// The report of an array already built.
pub fn report_of(array: &CnuArray, chip: &ChipFile) -> MappingReport {
    let t = array.timing();
    let layers = array
        .mapping()
        .layers
        .iter()
        .zip(&array.network().layers)
        .enumerate()
        .map(|(k, (l, q))| LayerReport {
            layer: k + 1,
            shape: (l.inputs, l.nodes),
            units: l.units(),
            chains: l.chains.len(),
            longest_chain: l.longest_chain(),
            cycles: t.layer_cycles[k],
            bus_cycles: t.bus_cycles[k],
            worst_case_sum: (q.worst_case_sum, q.worst_case_bits),
        })
        .collect();
    MappingReport {
        part: chip.name.clone(),
        modules: array.modules(),
        units: array.mapping().unit_count(),
        units_allowed: chip.parts.max(),
        layers,
        output_bus_cycles: *t.bus_cycles.last().unwrap_or(&0),
        latency_cycles: t.latency_cycles(),
        latency_seconds: t.latency_seconds(),
        steps_per_second: t.steps_per_second(),
        bottleneck: t.bottleneck.clone(),
        rated_patterns_per_second: array.spec().rated_patterns_per_second(),
        accumulator_bits: array.spec().accumulator_bits,
        warnings: array.network().warnings.clone(),
    }
}
