//! Golden vectors of a CNU deployment, through the shared mechanism of
//! [`crate::hardware::vectors`]: the integer program (formats, weights and
//! biases per layer, the activation table), the mapping (which input and
//! node every unit slot carries, and every unit's programmed weights), and,
//! for every step of a path, the input words the host writes, every layer's
//! output words, the output words, the cycles of every stage and the
//! counters. Each step is computed by the mapped, cascaded array and checked
//! against the direct evaluator while the tables are made, so `verify`
//! also re-proves their agreement.

use super::DigitalUnitSpec;
use super::array::{CnuArray, PipelineTiming};
use super::direct::DirectEvaluator;
use super::mapping::Mapping;
use super::program::QuantizedNetwork;
use crate::hardware::cost::Counters;
use crate::hardware::host::{Hosted, NeuralAccelerator};
use crate::hardware::implementation::Implementation;
use crate::hardware::part::{Deployment, Header};
use crate::hardware::vectors::{CType, Define, Table, VectorModel, VectorPath};
use crate::predict::{Prediction, Window};
use crate::{Error, Result};

/// The golden-vector model of a CNU deployment: the part, its chip file's
/// header and the path.
#[derive(Clone, Debug)]
pub struct CnuVectors {
    /// The part.
    pub spec: DigitalUnitSpec,
    /// Its chip file's name, parts and host.
    pub chip: Header,
    /// The network, samples, period and normalisation.
    pub path: VectorPath,
}

/// Owned column names.
fn cols(c: &[&str]) -> Vec<String> {
    c.iter().map(|s| s.to_string()).collect()
}

fn table(name: &str, c_type: CType, columns: &[String]) -> Table {
    let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
    Table::new(name, c_type, &columns)
}

impl VectorModel for CnuVectors {
    fn name(&self) -> String {
        self.chip.name.clone()
    }

    /// The accumulator's overflow and rounding modes and the widths the
    /// tables do not state (docs/cnu.md, "The arithmetic").
    fn defines(&self) -> Result<Vec<Define>> {
        let s = &self.spec;
        let mut d = Define::mode(
            "overflow",
            &["Saturate", "Wrap"],
            &Define::spelling(&s.overflow)?,
            "digital.overflow: an accumulator add that leaves ACCUMULATOR_BITS saturates or keeps the low bits",
        )?;
        d.extend(Define::mode(
            "rounding",
            &["Truncate", "RoundHalfUp", "RoundHalfEven"],
            &Define::spelling(&s.rounding)?,
            "digital.rounding of the accumulator's shift down to the table index",
        )?);
        d.extend(Define::mode(
            "accumulation",
            &["BitSerial", "WordParallel"],
            &Define::spelling(&s.timing.accumulation)?,
            "digital.timing.accumulation: changes cycles.csv only",
        )?);
        let a = &s.activation;
        for (name, v, what) in [
            ("INPUT_BITS", s.input_bits, "an input word"),
            ("WEIGHT_BITS", s.weight_bits, "a weight"),
            ("BIAS_BITS", s.bias_bits, "the bias register"),
            (
                "ACCUMULATOR_BITS",
                s.accumulator_bits,
                "a node's accumulator",
            ),
            (
                "ACTIVATION_INDEX_BITS",
                a.index_bits,
                "the table index (signed)",
            ),
            (
                "ACTIVATION_OUTPUT_BITS",
                a.output_bits,
                "a table entry, a node's output word",
            ),
            (
                "ACTIVATION_SPAN_LOG2",
                a.span_log2,
                "log2 of the span: the table covers pre-activations in +-2^ACTIVATION_SPAN_LOG2",
            ),
            (
                "SATURATE_WEIGHTS",
                u32::from(s.saturate_weights),
                "1: weights past their word were clipped (and counted); 0: refused",
            ),
        ] {
            let comment = if name.ends_with("_BITS") {
                format!("width of {what}, two's complement bits")
            } else {
                what.to_string()
            };
            d.push(Define::value(name, v, &comment));
        }
        Ok(d)
    }

    fn tables(&self) -> Result<Vec<Table>> {
        let spec = &self.spec;
        let kind = self.path.object_kind()?;
        let network = self.path.network.clone();
        let host = self.chip.host.clone().ok_or_else(|| {
            Error::invalid(&self.chip.name, "host", "missing: the CNU needs a host")
        })?;
        let deployment = Deployment {
            network: network.clone(),
            kind,
            period: self.path.period,
            rho: self.path.rho.clone(),
            seed: 0,
        };
        let array = CnuArray::for_vectors(spec, &self.chip, &deployment)?;
        let net = array.network().clone();
        let mapping = array.mapping().clone();
        let timing = array.timing().clone();
        let mut tables = network_tables(&net, &mapping, &timing);
        tables.extend(placement_tables(&array, &mapping));
        let inputs = net.inputs();
        let layers = net.layers.len();
        let (mut in_t, mut layer_t, mut cyc_t, mut cnt_t) = step_tables(&net);

        let direct = DirectEvaluator::new(&net);
        let modules = kind.modules();
        let mut hosted = Hosted::new(array, host, kind, self.path.rho.clone(), self.path.period)?;
        let mut window = Window::new(kind);
        let mut prediction = Prediction::new(kind.dofs().len());
        for (step, row) in self.path.samples.iter().enumerate() {
            window.push(row)?;
            if !window.is_full() {
                continue;
            }
            hosted.reset_counters();
            let cost = hosted.predict(&window, &mut prediction)?;
            let array = hosted.accelerator();
            let step_i = step as i64;
            let mut direct_counters = Counters::default();
            let words = array.bus_words(0);
            for m in 0..modules {
                let x = &words[m * inputs..(m + 1) * inputs];
                let mut r = vec![step_i, m as i64];
                r.extend_from_slice(x);
                in_t.push(r);
                let trace = direct.trace(x, &mut direct_counters)?;
                for (k, y) in trace.iter().enumerate() {
                    let nodes = net.layers[k].nodes;
                    let mapped = &array.bus_words(k + 1)[m * nodes..(m + 1) * nodes];
                    if mapped != y.as_slice() {
                        return Err(Error::Unsupported(format!(
                            "internal: step {step} module {m} layer {}: the mapped array gives {mapped:?}, the direct evaluator {y:?}",
                            k + 1
                        )));
                    }
                    let mut r = vec![step_i, m as i64];
                    r.extend_from_slice(y);
                    layer_t[k].push(r);
                }
            }
            let mut r = vec![step_i];
            r.extend(cost.stages.iter().map(|s| s.cycles as i64));
            r.push(cost.cycles() as i64);
            cyc_t.push(r);
            let counters = array.counters();
            let mut names = vec!["input".to_string()];
            names.extend((1..=layers).map(|k| format!("layer {k}")));
            for (i, name) in names.iter().enumerate() {
                let c = counters.stages.get(name).copied().unwrap_or_default();
                if i > 0
                    && direct_counters
                        .stages
                        .get(name)
                        .copied()
                        .unwrap_or_default()
                        != c
                {
                    return Err(Error::Unsupported(format!(
                        "internal: step {step} {name}: counters differ between the mapped array and the direct evaluator"
                    )));
                }
                cnt_t.push(vec![
                    step_i,
                    i as i64,
                    c.saturations as i64,
                    c.wraps as i64,
                    c.clipped as i64,
                ]);
            }
        }
        tables.push(in_t);
        tables.extend(layer_t);
        tables.push(cyc_t);
        tables.push(cnt_t);
        Ok(tables)
    }
}

/// The tables of the integer program: the formats and placement figures
/// per layer, the weights and biases, the activation table.
fn network_tables(
    net: &QuantizedNetwork,
    mapping: &Mapping,
    timing: &PipelineTiming,
) -> Vec<Table> {
    let mut tables = Vec::new();
    let mut t = table(
        "formats",
        CType::Int32,
        &cols(&[
            "layer",
            "inputs",
            "nodes",
            "input_frac",
            "weight_frac",
            "index_shift",
            "worst_case_bits",
            "units",
            "chains",
            "longest_chain",
            "layer_cycles",
            "bus_cycles",
        ]),
    );
    for (k, (q, l)) in net.layers.iter().zip(&mapping.layers).enumerate() {
        t.push(vec![
            k as i64 + 1,
            q.inputs as i64,
            q.nodes as i64,
            q.input_frac_bits as i64,
            q.weight_frac_bits as i64,
            q.shift as i64,
            q.worst_case_bits as i64,
            l.units() as i64,
            l.chains.len() as i64,
            l.longest_chain() as i64,
            timing.layer_cycles[k] as i64,
            timing.bus_cycles[k] as i64,
        ]);
    }
    tables.push(t);
    for (k, q) in net.layers.iter().enumerate() {
        let mut w = table(
            &format!("weights_l{}", k + 1),
            CType::Int16,
            &cols(&["node", "input", "weight"]),
        );
        let mut b = table(
            &format!("biases_l{}", k + 1),
            CType::Int32,
            &cols(&["node", "bias"]),
        );
        for i in 0..q.nodes {
            for j in 0..q.inputs {
                w.push(vec![i as i64, j as i64, q.weights[i * q.inputs + j]]);
            }
            b.push(vec![i as i64, q.biases[i]]);
        }
        tables.push(w);
        tables.push(b);
    }
    let mut t = table("activation_table", CType::Int16, &cols(&["index", "value"]));
    for (i, &v) in net.table.entries.iter().enumerate() {
        t.push(vec![net.table.index_min() + i as i64, v]);
    }
    tables.push(t);

    tables
}

/// The tables of the mapping: what input every unit slot carries, which
/// node every chain position computes, every unit's programmed weights.
fn placement_tables(array: &CnuArray, mapping: &Mapping) -> [Table; 3] {
    let mut slots_t = table(
        "unit_slots",
        CType::Int32,
        &cols(&[
            "unit", "layer", "chain", "position", "slot", "module", "input",
        ]),
    );
    let mut weights_t = table(
        "unit_weights",
        CType::Int16,
        &cols(&["unit", "node_slot", "slot", "weight"]),
    );
    let mut nodes_t = table(
        "unit_nodes",
        CType::Int32,
        &cols(&["layer", "chain", "node_slot", "module", "node"]),
    );
    for (k, layer) in mapping.layers.iter().enumerate() {
        for (c, chain) in layer.chains.iter().enumerate() {
            for (n, w) in chain.nodes.iter().enumerate() {
                nodes_t.push(vec![
                    k as i64 + 1,
                    c as i64,
                    n as i64,
                    w.module as i64,
                    w.index as i64,
                ]);
            }
            for &id in &chain.units {
                let unit = &mapping.units[id];
                let weights = array.unit_weights(id);
                for (s, slot) in unit.slots.iter().enumerate() {
                    let Some(input) = slot else { continue };
                    slots_t.push(vec![
                        id as i64,
                        k as i64 + 1,
                        c as i64,
                        unit.position as i64,
                        s as i64,
                        input.module as i64,
                        input.index as i64,
                    ]);
                    for (n, node) in chain.nodes.iter().enumerate() {
                        if node.module == input.module {
                            weights_t.push(vec![
                                id as i64,
                                n as i64,
                                s as i64,
                                weights[n * mapping.unit_inputs + s],
                            ]);
                        }
                    }
                }
            }
        }
    }
    [slots_t, nodes_t, weights_t]
}

/// The empty tables of the steps: the input words, every layer's output
/// words, the cycles and the counters of every stage.
fn step_tables(net: &QuantizedNetwork) -> (Table, Vec<Table>, Table, Table) {
    let inputs = net.inputs();
    let mut in_cols = cols(&["step", "module"]);
    in_cols.extend((0..inputs).map(|j| format!("x{j}")));
    let in_t = table("input_words", CType::Int16, &in_cols);
    let layer_t: Vec<Table> = net
        .layers
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let mut c = cols(&["step", "module"]);
            c.extend((0..q.nodes).map(|i| format!("y{i}")));
            table(&format!("layer_{}", k + 1), CType::Int16, &c)
        })
        .collect();
    let layers = net.layers.len();
    let mut stage_cols = cols(&["step", "precondition"]);
    for k in 1..=layers {
        stage_cols.push(format!("bus_{k}"));
        stage_cols.push(format!("layer_{k}"));
    }
    stage_cols.extend(cols(&["bus_out", "postcondition", "total"]));
    let cyc_t = table("cycles", CType::Int32, &stage_cols);
    let cnt_t = table(
        "counters",
        CType::Int32,
        &cols(&["step", "stage", "saturations", "wraps", "clipped"]),
    );

    (in_t, layer_t, cyc_t, cnt_t)
}
