//! Golden vectors of a CNU deployment, through the shared mechanism of
//! [`crate::hardware::vectors`]: the integer program (formats, weights and
//! biases per layer, the activation table), the mapping (which input and
//! node every unit slot carries, and every unit's programmed weights), and,
//! for every step of a path, the input words the host writes, every layer's
//! output words, the output words, the cycles of every stage and the
//! counters. Each step is computed by the mapped, cascaded array and checked
//! against the direct evaluator while the tables are made, so `verify`
//! also re-proves their agreement.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::DigitalUnitSpec;
use super::array::CnuArray;
use super::direct::DirectEvaluator;
use crate::hardware::Implementation;
use crate::hardware::chip_file::{LoadedChip, Part};
use crate::hardware::cost::Counters;
use crate::hardware::host::{Hosted, NeuralAccelerator};
use crate::hardware::planner::Deployment;
use crate::hardware::vectors::{
    self, CType, Manifest, Table, VectorInputs, VectorModel, VectorsSummary, VerifySummary,
};
use crate::net::Network;
use crate::predict::{Prediction, RhoTable, Window};
use crate::{Error, Result};

/// The kind recorded in the manifest.
pub const KIND: &str = "digital";

/// Everything the vectors are computed from (stored in the manifest).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct CnuVectors(pub VectorInputs);

impl std::ops::Deref for CnuVectors {
    type Target = VectorInputs;
    fn deref(&self) -> &VectorInputs {
        &self.0
    }
}

/// Writes the golden vectors of `network` on the CNU part `chip` over
/// `samples` (rows of 3 or 6 DOF values) into `out` (the same signature as
/// the DSP's, for the CLI).
pub fn write_vectors(
    chip: &LoadedChip,
    network: &Network,
    samples: &[Vec<f64>],
    period: f64,
    rho: &RhoTable,
    out: &Path,
) -> Result<VectorsSummary> {
    let v = CnuVectors(VectorInputs::new(chip, network, samples, period, rho));
    vectors::write(&v, out)
}

/// Rebuilds a CNU vector model from a manifest, or any other kind through
/// the shared [`vectors::rebuild`].
pub fn rebuild(manifest: &Manifest) -> Result<Box<dyn VectorModel>> {
    if manifest.kind == KIND {
        Ok(Box::new(CnuVectors::from_config(&manifest.config)?))
    } else {
        vectors::rebuild(manifest)
    }
}

/// Recomputes and compares the vectors in `dir` (CNU or any kind the shared
/// mechanism knows), failing at the first mismatch.
pub fn verify(dir: &Path) -> Result<VerifySummary> {
    vectors::verify_with(dir, rebuild)
}

impl CnuVectors {
    /// From a manifest's configuration.
    pub fn from_config(config: &serde_json::Value) -> Result<Self> {
        VectorInputs::from_config(config, "CNU").map(CnuVectors)
    }

    fn spec(&self) -> Result<&DigitalUnitSpec> {
        match &self.chip.part {
            Part::DigitalNeuralUnit(s) => Ok(s),
            _ => Err(Error::Unsupported(format!(
                "{}: not a digital neural unit",
                self.chip.name
            ))),
        }
    }
}

fn table(name: &str, c_type: CType, columns: &[String]) -> Table {
    let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
    Table::new(name, c_type, &columns)
}

impl VectorModel for CnuVectors {
    fn kind(&self) -> &'static str {
        KIND
    }

    fn name(&self) -> String {
        self.chip.name.clone()
    }

    fn config(&self) -> Result<serde_json::Value> {
        serde_json::to_value(self).map_err(|e| Error::Unsupported(e.to_string()))
    }

    fn tables(&self) -> Result<Vec<Table>> {
        self.chip.validate(&self.chip.name)?;
        let spec = self.spec()?;
        let kind = self.object_kind()?;
        let network = self.model.network("vectors model")?;
        let host = self.chip.host.clone().ok_or_else(|| {
            Error::invalid(&self.chip.name, "host", "missing: the CNU needs a host")
        })?;
        let deployment = Deployment {
            network: network.clone(),
            kind,
            period: self.period,
            rho: self.rho.clone(),
            seed: 0,
        };
        let array = CnuArray::new(spec, &self.chip, None, &deployment)?;
        let net = array.network().clone();
        let mapping = array.mapping().clone();
        let timing = array.timing().clone();
        let mut tables = Vec::new();

        let cols = |c: &[&str]| c.iter().map(|s| s.to_string()).collect::<Vec<_>>();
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
        tables.push(slots_t);
        tables.push(nodes_t);
        tables.push(weights_t);

        let inputs = net.inputs();
        let mut in_cols = cols(&["step", "module"]);
        in_cols.extend((0..inputs).map(|j| format!("x{j}")));
        let mut in_t = table("input_words", CType::Int16, &in_cols);
        let mut layer_t: Vec<Table> = net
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
        let mut cyc_t = table("cycles", CType::Int32, &stage_cols);
        let mut cnt_t = table(
            "counters",
            CType::Int32,
            &cols(&["step", "stage", "saturations", "wraps", "clipped"]),
        );

        let direct = DirectEvaluator::new(&net);
        let modules = kind.modules();
        let mut hosted = Hosted::new(array, host, kind, self.rho.clone(), self.period)?;
        let mut window = Window::new(kind);
        let mut prediction = Prediction::new(kind.dofs().len());
        for (step, row) in self.samples.iter().enumerate() {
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
