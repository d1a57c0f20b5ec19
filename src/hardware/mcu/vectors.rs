//! Golden vectors of an int8 Cortex-M deployment, through the shared
//! mechanism of [`crate::hardware::vectors`]: the quantised model (per layer
//! its zero points, TANH parameters, int8 weights, int32 biases and
//! per-channel multipliers and shifts), and for every step of a path the
//! int8 input tensor of every invocation, every layer's int8 outputs, the
//! output tensor, the cycles of every stage and the counters; beside them
//! `model.tflite` (the exported flatbuffer, one model shared by every
//! module) and the manifest's `tflite` block naming it, its SHA-256, its
//! input and output quantisation and the two tables `tflite_inputs.csv` and
//! `tflite_outputs.csv`, one row per invocation, so that anyone can replay
//! them through TFLite-Micro's interpreter. Each layer's outputs are
//! recomputed here from the quantised constants and checked against the
//! network's own forward pass while the tables are made, so `verify` also
//! re-proves their agreement.

use super::McuSpec;
use super::arith::multiply_by_quantized_multiplier;
use super::int8_net::Int8Network;
use super::model::McuModel;
use crate::hardware::implementation::Implementation;
use crate::hardware::part::{Deployment, Header};
use crate::hardware::vectors::{CType, Define, Table, VectorModel, VectorPath};
use crate::predict::{Prediction, Window};
use crate::{Error, Result};

/// The exported model's file name.
pub const TFLITE_FILE: &str = "model.tflite";

/// The golden-vector model of an MCU deployment.
#[derive(Clone, Debug)]
pub struct McuVectors {
    /// The part.
    pub spec: McuSpec,
    /// Its chip file's header.
    pub chip: Header,
    /// The network, samples, period and normalisation.
    pub path: VectorPath,
}

/// Every layer's int8 outputs for the int8 input `x`, recomputed from the
/// layer's constants (the int32 sum, `MultiplyByQuantizedMultiplier`, the
/// output zero point, the clamp, the TANH read from its 256 outputs).
pub fn layer_outputs(net: &Int8Network, x: [i8; 3]) -> Vec<Vec<i8>> {
    let mut outs = Vec::with_capacity(net.layers().len());
    let mut input: Vec<i8> = x.to_vec();
    for l in net.layers() {
        let out: Vec<i8> = (0..l.outputs())
            .map(|unit| {
                let row = &l.weights()[unit * l.inputs()..(unit + 1) * l.inputs()];
                let mut acc = l.biases()[unit];
                for (&w, &xj) in row.iter().zip(&input) {
                    acc += i32::from(w) * (i32::from(xj) - l.input().zero_point);
                }
                let scaled = multiply_by_quantized_multiplier(acc, l.multipliers()[unit])
                    + l.pre_activation().zero_point;
                let pre = scaled.clamp(-128, 127);
                l.tanh_table[(pre + 128) as usize]
            })
            .collect();
        input = out.clone();
        outs.push(out);
    }
    outs
}

/// SHA-256 of `bytes`, lower-case hex.
fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn table(name: &str, c_type: CType, columns: &[String]) -> Table {
    let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
    Table::new(name, c_type, &columns)
}

fn cols(c: &[&str]) -> Vec<String> {
    c.iter().map(|s| s.to_string()).collect()
}

impl McuVectors {
    fn model(&self) -> Result<McuModel> {
        let deployment = Deployment {
            network: self.path.network.clone(),
            kind: self.path.object_kind()?,
            period: self.path.period,
            rho: self.path.rho.clone(),
            seed: 0,
        };
        McuModel::new(&self.spec, &self.chip, None, &deployment)
    }
}

impl VectorModel for McuVectors {
    fn name(&self) -> String {
        self.chip.name.clone()
    }

    /// The modes the tables do not state: the conditioning's float
    /// precision (it rounds the int8 inputs), the requantisation's rounding
    /// (TFLite-Micro's default double rounding: a firmware build must not
    /// set TFLITE_SINGLE_ROUNDING), the weights' placement and the core
    /// (cycles only).
    fn defines(&self) -> Result<Vec<Define>> {
        let s = &self.spec;
        let mut d = Define::mode(
            "conditioning",
            &["F32", "F64"],
            &Define::spelling(&s.conditioning)?,
            "mcu.conditioning: the differences, the normalisation by 1/rho, the de-normalisation and the division by T or T^2 run in binary32 or binary64",
        )?;
        d.extend(Define::mode(
            "requantisation",
            &["DoubleRounding", "SingleRounding"],
            "DoubleRounding",
            "MultiplyByQuantizedMultiplier as TFLite-Micro's default build: the doubling high multiply, then the rounding divide by 2^-shift; TFLITE_SINGLE_ROUNDING is not what the tables hold",
        )?);
        d.extend(Define::mode(
            "weights",
            &["Flash", "Ram"],
            &Define::spelling(&s.memory.weights)?,
            "mcu.memory.weights: changes cycles.csv only",
        )?);
        d.extend(Define::mode(
            "core",
            &["CortexM4", "CortexM7"],
            &Define::spelling(&s.core)?,
            "mcu.core: changes cycles.csv only",
        )?);
        Ok(d)
    }

    fn tables(&self) -> Result<Vec<Table>> {
        let kind = self.path.object_kind()?;
        let mut model = self.model()?;
        let net = model.network().clone();
        let mut tables = Vec::new();
        let mut q = table(
            "quantisation",
            CType::Int32,
            &cols(&[
                "layer",
                "inputs",
                "outputs",
                "input_zero_point",
                "pre_activation_zero_point",
                "tanh_input_range_radius",
                "tanh_input_multiplier",
                "tanh_input_left_shift",
            ]),
        );
        for (k, l) in net.layers().iter().enumerate() {
            let t = l.tanh();
            q.push(vec![
                k as i64 + 1,
                l.inputs() as i64,
                l.outputs() as i64,
                l.input().zero_point.into(),
                l.pre_activation().zero_point.into(),
                t.input_range_radius.into(),
                t.input_multiplier.into(),
                t.input_left_shift.into(),
            ]);
        }
        tables.push(q);
        for (k, l) in net.layers().iter().enumerate() {
            let mut w = table(
                &format!("weights_l{}", k + 1),
                CType::Int16,
                &cols(&["unit", "input", "weight"]),
            );
            let mut b = table(
                &format!("biases_l{}", k + 1),
                CType::Int32,
                &cols(&["unit", "bias", "multiplier", "shift"]),
            );
            for unit in 0..l.outputs() {
                for j in 0..l.inputs() {
                    w.push(vec![
                        unit as i64,
                        j as i64,
                        l.weights()[unit * l.inputs() + j].into(),
                    ]);
                }
                let m = l.multipliers()[unit];
                b.push(vec![
                    unit as i64,
                    l.biases()[unit].into(),
                    m.multiplier.into(),
                    m.shift.into(),
                ]);
            }
            tables.push(w);
            tables.push(b);
        }
        let mut invocations = table("invocations", CType::Int32, &cols(&["step", "module"]));
        let mut tfl_in = table("tflite_inputs", CType::Int16, &cols(&["x0", "x1", "x2"]));
        let mut tfl_out = table("tflite_outputs", CType::Int16, &cols(&["y0"]));
        let mut layer_t: Vec<Table> = net
            .layers()
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let mut c = cols(&["step", "module"]);
                c.extend((0..l.outputs()).map(|i| format!("y{i}")));
                table(&format!("layer_{}", k + 1), CType::Int16, &c)
            })
            .collect();
        let stage_names = super::model::stage_names(net.layers().len());
        let mut stage_cols = cols(&["step"]);
        stage_cols.extend(stage_names.iter().map(|s| s.replace(' ', "_")));
        stage_cols.push("total".into());
        let mut cyc_t = table("cycles", CType::Int32, &stage_cols);
        let mut cnt_t = table(
            "counters",
            CType::Int32,
            &cols(&["step", "stage", "saturations", "wraps", "clipped"]),
        );
        let mut window = Window::new(kind);
        let mut prediction = Prediction::new(kind.dofs().len());
        for (step, row) in self.path.samples.iter().enumerate() {
            window.push(row)?;
            if !window.is_full() {
                continue;
            }
            model.reset_counters();
            let mut ignored = net.counters();
            let inputs = model.module_inputs(&window, &mut ignored);
            let cost = model.predict(&window, &mut prediction)?;
            for (m, &x) in inputs.iter().enumerate() {
                let outs = layer_outputs(&net, x);
                let mut c = net.counters();
                let y = net.forward(x, &mut c);
                if outs.last().and_then(|o| o.first()) != Some(&y) {
                    return Err(Error::Unsupported(format!(
                        "internal: step {step} module {m}: the layers recomputed give {:?}, the network {y}",
                        outs.last()
                    )));
                }
                invocations.push(vec![step as i64, m as i64]);
                tfl_in.push(x.iter().map(|&v| v.into()).collect());
                tfl_out.push(vec![y.into()]);
                for (k, o) in outs.iter().enumerate() {
                    let mut r = vec![step as i64, m as i64];
                    r.extend(o.iter().map(|&v| i64::from(v)));
                    layer_t[k].push(r);
                }
            }
            let mut r = vec![step as i64];
            r.extend(cost.stages.iter().map(|s| s.cycles as i64));
            r.push(cost.cycles() as i64);
            cyc_t.push(r);
            for (i, name) in stage_names.iter().enumerate() {
                let c = model
                    .counters()
                    .stages
                    .get(name)
                    .copied()
                    .unwrap_or_default();
                cnt_t.push(vec![
                    step as i64,
                    i as i64,
                    c.saturations as i64,
                    c.wraps as i64,
                    c.clipped as i64,
                ]);
            }
        }
        tables.push(invocations);
        tables.push(tfl_in);
        tables.push(tfl_out);
        tables.extend(layer_t);
        tables.push(cyc_t);
        tables.push(cnt_t);
        Ok(tables)
    }

    fn binaries(&self) -> Result<Vec<(String, Vec<u8>)>> {
        let model = self.model()?;
        Ok(vec![(
            TFLITE_FILE.to_string(),
            super::tflite::write(model.network()),
        )])
    }

    fn tflite(&self) -> Result<Option<serde_json::Value>> {
        let model = self.model()?;
        let net = model.network();
        let bytes = super::tflite::write(net);
        let q = |p: super::int8_net::QuantParams| serde_json::json!({"scale": f64::from(p.scale), "zero_point": p.zero_point});
        Ok(Some(serde_json::json!({
            "file": TFLITE_FILE,
            "sha256": sha256_hex(&bytes),
            "input": q(net.input()),
            "output": q(net.output()),
            "inputs": "tflite_inputs.csv",
            "outputs": "tflite_outputs.csv",
        })))
    }
}
