//! Golden vectors of a fixed-point DSP deployment (see
//! [`crate::hardware::vectors`] for the files): formats, quantised weights
//! and biases, the sigmoid table, per-module constants, the 32-bit samples,
//! the preconditioned differences and network inputs, every layer's
//! outputs, the module outputs, and the emulated program's cycles and
//! counters per stage, for every step of a path.

use super::FixedSpec;
use super::direct::{self, ModuleTrace};
use super::model::{Emulator, window_samples};
use super::plan::{FixedPlan, stage_names};
use crate::hardware::cost::CounterSet;
use crate::hardware::part::Header;
use crate::hardware::vectors::{CType, Define, Table, VectorModel, VectorPath};
use crate::net::PAPER_RHO;
use crate::predict::{Rho, RhoTable, Window};
use crate::{Error, Result};

use super::image::Image;

/// The golden-vector model of a fixed-point deployment: the part, its chip
/// file's header and the path.
#[derive(Clone, Debug)]
pub struct DspVectors {
    /// The part.
    pub spec: FixedSpec,
    /// Its chip file's name, parts and host.
    pub chip: Header,
    /// The network, samples, period and normalisation.
    pub path: VectorPath,
}

/// The built-in path: a circle of radius 100 mm sampled every 0.04 s (one
/// turn in 4 s) with theta turning at 45 deg/s, and `rho = 22.5 max|D1| / 18`.
pub fn default_path(steps: usize) -> (Vec<Vec<f64>>, f64, RhoTable) {
    let period = 0.04;
    let omega = std::f64::consts::TAU / 4.0;
    let samples = (0..steps)
        .map(|k| {
            let t = k as f64 * period;
            vec![
                100.0 * (omega * t).cos(),
                100.0 * (omega * t).sin(),
                45.0 * t,
            ]
        })
        .collect();
    let r = |d: f64| Rho::uniform(PAPER_RHO * d / 18.0);
    let d_xy = 100.0 * omega * period;
    (
        samples,
        period,
        RhoTable(vec![r(d_xy), r(d_xy), r(45.0 * period)]),
    )
}

/// How the io block says a 32-bit quantity is laid out in words.
const WORD_ORDER: &str = "high word first: a 32-bit value takes two consecutive words, bits 31-16 at the lower address, bits 15-0 at the next; each CSV value is the 16-bit word as a signed int16";

/// How the io block says a step's cycles split by stage.
const STAGE_RULE: &str = "each executed instruction's cycles go to the stage of the last mark executed before it: a mark is reached when the instruction at its address executes (a mark takes no word); the step starts at entry, on a mark of stage 0; columns[stage] is the stage's column of cycles.csv (and its row of counters.csv); subroutines without marks of their own count to the stage that called them";

/// The stages' `cycles.csv` columns, in stage order.
fn stage_columns(layers: usize) -> Vec<String> {
    stage_names(layers)
        .iter()
        .map(|s| s.replace(' ', "_"))
        .collect()
}

fn image_name(k: usize, units: usize) -> String {
    if units == 1 {
        "program.img".to_string()
    } else {
        format!("program_{k}.img")
    }
}

/// The `image_inputs` columns of DOF `i`: `d<i>_s<k>_hi`, `d<i>_s<k>_lo`.
fn sample_columns(i: usize) -> Vec<String> {
    (0..6)
        .flat_map(|k| [format!("d{i}_s{k}_hi"), format!("d{i}_s{k}_lo")])
        .collect()
}

impl DspVectors {
    /// The compiled programs, after reset.
    fn emulator(&self) -> Result<Emulator> {
        let dofs = self.path.object_kind()?.dofs().len();
        Emulator::new(
            self.plan()?,
            &self.spec,
            dofs,
            self.chip.parts.max() as usize,
        )
    }

    /// The plan of the path's network on the part.
    fn plan(&self) -> Result<FixedPlan> {
        FixedPlan::new(
            &self.spec,
            &self.chip.name,
            &self.path.network,
            &self.path.rho,
            self.path.object_kind()?.dofs().len(),
            self.path.period,
        )
    }
}

impl VectorModel for DspVectors {
    fn name(&self) -> String {
        self.chip.name.clone()
    }

    /// `program_<n>.asm`: the program of DSP `n`, for reading.
    fn listings(&self) -> Result<Vec<(String, String)>> {
        let emu = self.emulator()?;
        Ok(emu
            .units
            .iter()
            .enumerate()
            .map(|(n, unit)| (format!("program_{n}.asm"), unit.program.listing()))
            .collect())
    }

    /// The loadable image `program.img` (`program_<n>.img` with several
    /// DSPs), verified word by word.
    fn images(&self) -> Result<Vec<(String, String)>> {
        let emu = self.emulator()?;
        let n = emu.units.len();
        emu.units
            .iter()
            .enumerate()
            .map(|(k, unit)| Ok((image_name(k, n), unit.program.image()?)))
            .collect()
    }

    /// An edited image fails naming the first address whose word differs.
    fn compare_image(&self, path: &str, file: &str, expected: &str) -> Result<()> {
        let got = Image::parse(file, path)?;
        let want = Image::parse(expected, "recomputed image")?;
        match got.first_difference(&want) {
            None => Ok(()),
            Some((data, a, g, w)) => Err(Error::invalid(
                path,
                format!("{} {a:04X}", if data { "d" } else { "p" }),
                format!(
                    "{} address 0x{a:04X}: the file has {g:04X}, recomputed {w:04X}",
                    if data { "data" } else { "program" }
                ),
            )),
        }
    }

    /// The modes (`overflow`, `rounding`, `division`) and what `division`
    /// makes `modules.csv`'s `recip` mean, the samples' format and each
    /// image's entry: what a firmware test needs beyond the tables.
    fn defines(&self) -> Result<Vec<Define>> {
        let s = &self.spec;
        let mut d = Define::mode(
            "overflow",
            &["Saturate", "Wrap"],
            &Define::spelling(&s.overflow)?,
            "dsp.overflow: every accumulator add saturates (OVM = 1) or wraps (OVM = 0)",
        )?;
        d.extend(Define::mode(
            "rounding",
            &["Truncate", "RoundHalfUp"],
            &Define::spelling(&s.rounding)?,
            "dsp.rounding of every narrowing store",
        )?);
        let division = Define::spelling(&s.division)?;
        d.extend(Define::mode(
            "division",
            &["Reciprocal", "Subc"],
            &division,
            "dsp.division: Reciprocal, modules.csv recip = round_even((2^recip_frac) / tau); Subc, recip = the divisor round_even(tau * (2^recip_frac))",
        )?);
        d.push(Define::value(
            "MODULES_RECIP_IS_DIVISOR",
            u8::from(division == "Subc"),
            "1: modules.csv recip holds the SUBC divisor; 0: the reciprocal",
        ));
        d.push(Define::value(
            "SAMPLE_FRAC_BITS",
            s.formats.sample_frac_bits,
            "samples.csv and image_inputs.csv hold round(p * 2^SAMPLE_FRAC_BITS)",
        ));
        let emu = self.emulator()?;
        let n = emu.units.len();
        for (k, unit) in emu.units.iter().enumerate() {
            let name = if n == 1 {
                "IMAGE_ENTRY".to_string()
            } else {
                format!("IMAGE_{k}_ENTRY")
            };
            d.push(Define::value(
                &name,
                unit.program.layout.entry,
                &format!(
                    "{}: the step's program address (manifest io.entry)",
                    image_name(k, n)
                ),
            ));
        }
        Ok(d)
    }

    /// The loader protocol of each image (docs/dsp.md): an object with one
    /// DSP, a list with several.
    fn io(&self) -> Result<Option<serde_json::Value>> {
        let emu = self.emulator()?;
        let plan = &emu.plan;
        let dofs = self.path.object_kind()?.dofs().len();
        let n = emu.units.len();
        let quantities = ["position", "velocity", "acceleration"];
        let mut blocks = Vec::new();
        for (k, unit) in emu.units.iter().enumerate() {
            let l = &unit.program.layout;
            let inputs: Vec<serde_json::Value> = (0..dofs)
                .map(|i| {
                    serde_json::json!({
                        "name": format!("samples of DOF {i}: s0..s5 (latest first), 32 bits each"),
                        "address": l.samples as u32 + 12 * i as u32,
                        "words": 12,
                        "file": "image_inputs.csv",
                        "columns": sample_columns(i),
                    })
                })
                .collect();
            let outputs: Vec<serde_json::Value> = unit
                .program
                .modules
                .iter()
                .map(|&m| {
                    let module = &plan.modules[m];
                    let q = crate::predict::Quantity::ALL
                        .iter()
                        .position(|&q| q == module.quantity)
                        .unwrap_or(0);
                    serde_json::json!({
                        "name": format!(
                            "module {m}: DOF {} {}, 32 bits (outputs.csv value)",
                            module.dof, quantities[q]
                        ),
                        "address": l.outputs as u32 + 2 * m as u32,
                        "words": 2,
                        "file": "image_outputs.csv",
                        "columns": [format!("m{m}_hi"), format!("m{m}_lo")],
                    })
                })
                .collect();
            let marks: Vec<serde_json::Value> = unit
                .program
                .stage_marks()
                .into_iter()
                .map(|(address, stage)| serde_json::json!({"address": address, "stage": stage}))
                .collect();
            blocks.push(serde_json::json!({
                "image": image_name(k, n),
                "reset": 0,
                "entry": l.entry,
                "word_order": WORD_ORDER,
                "stop": "idle",
                "inputs": inputs,
                "outputs": outputs,
                "stages": {
                    "rule": STAGE_RULE,
                    "columns": stage_columns(plan.layers.len()),
                    "marks": marks,
                },
            }));
        }
        Ok(Some(if blocks.len() == 1 {
            blocks.remove(0)
        } else {
            serde_json::Value::Array(blocks)
        }))
    }

    fn tables(&self) -> Result<Vec<Table>> {
        let spec = &self.spec;
        let kind = self.path.object_kind()?;
        let dofs = kind.dofs().len();
        let plan = self.plan()?;
        let mut emu = Emulator::new(plan.clone(), spec, dofs, self.chip.parts.max() as usize)?;
        let stages = stage_names(plan.layers.len());
        let mut tables = plan_tables(&plan);
        let mut steps = StepTables::new(&plan, dofs, &stages);
        let mut window = Window::new(kind);
        let mut trace = ModuleTrace::default();
        for (step, row) in self.path.samples.iter().enumerate() {
            window.push(row)?;
            if !window.is_full() {
                continue;
            }
            steps.push_step(&plan, &mut emu, &window, step, &mut trace)?;
        }
        tables.extend(steps.into_tables());
        Ok(tables)
    }
}

/// The tables of the plan itself: the Q formats per layer, the weights and
/// biases, the sigmoid table, the modules' constants.
fn plan_tables(plan: &FixedPlan) -> Vec<Table> {
    let mut tables = Vec::new();
    let mut t = Table::new(
        "formats",
        CType::Int32,
        &[
            "layer",
            "inputs",
            "outputs",
            "input_frac",
            "weight_frac",
            "product_shift",
            "bias_shift",
            "acc_frac",
            "index_shift",
        ],
    );
    for (k, l) in plan.layers.iter().enumerate() {
        t.push(vec![
            k as i64 + 1,
            l.inputs as i64,
            l.outputs as i64,
            l.input_frac as i64,
            l.weight_frac as i64,
            l.product_shift as i64,
            l.bias_shift as i64,
            l.acc_frac as i64,
            l.index_shift as i64,
        ]);
    }
    tables.push(t);
    for (k, l) in plan.layers.iter().enumerate() {
        let mut w = Table::new(
            &format!("weights_l{}", k + 1),
            CType::Int16,
            &["unit", "input", "weight"],
        );
        let mut b = Table::new(
            &format!("biases_l{}", k + 1),
            CType::Int16,
            &["unit", "bias"],
        );
        for i in 0..l.outputs {
            for j in 0..l.inputs {
                w.push(vec![i as i64, j as i64, l.weight(i, j) as i64]);
            }
            b.push(vec![i as i64, l.biases[i] as i64]);
        }
        tables.push(w);
        tables.push(b);
    }
    let mut t = Table::new("sigmoid_table", CType::Int16, &["index", "value"]);
    for (k, &v) in plan.table.iter().enumerate() {
        t.push(vec![k as i64, v as i64]);
    }
    tables.push(t);
    let mut t = Table::new(
        "modules",
        CType::Int32,
        &[
            "module",
            "dof",
            "quantity",
            "diff_shift",
            "scale",
            "scale_frac",
            "rho",
            "rho_frac",
            "post_shift",
            "recip",
            "recip_frac",
            "out_frac",
        ],
    );
    for (k, m) in plan.modules.iter().enumerate() {
        let q = crate::predict::Quantity::ALL
            .iter()
            .position(|&q| q == m.quantity)
            .unwrap_or(0);
        t.push(vec![
            k as i64,
            m.dof as i64,
            q as i64,
            m.diff_shift as i64,
            m.scale as i64,
            m.scale_frac as i64,
            m.rho as i64,
            m.rho_frac as i64,
            m.post_shift as i64,
            m.recip as i64,
            m.recip_frac as i64,
            m.out_frac as i64,
        ]);
    }
    tables.push(t);

    tables
}

/// The tables of the steps, a row per step (and module, and stage): the
/// samples, the preconditioned inputs, each layer's outputs, the outputs,
/// the cycles and counters per stage, the words a host writes into and
/// reads from the image.
struct StepTables<'s> {
    stages: &'s [String],
    dofs: usize,
    samples_t: Table,
    pre_t: Table,
    layer_t: Vec<Table>,
    out_t: Table,
    cyc_t: Table,
    cnt_t: Table,
    img_in_t: Table,
    img_out_t: Table,
}

impl<'s> StepTables<'s> {
    /// The empty tables of `plan` for `dofs` DOFs and the stages `stages`.
    fn new(plan: &FixedPlan, dofs: usize, stages: &'s [String]) -> Self {
        let samples_t = Table::new(
            "samples",
            CType::Int32,
            &["step", "dof", "s0", "s1", "s2", "s3", "s4", "s5"],
        );
        let pre_t = Table::new(
            "precondition",
            CType::Int16,
            &["step", "module", "d0", "d1", "d2", "x0", "x1", "x2"],
        );
        let layer_t: Vec<Table> = plan
            .layers
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let mut cols = vec!["step".to_string(), "module".to_string()];
                cols.extend((0..l.outputs).map(|i| format!("y{i}")));
                let cols: Vec<&str> = cols.iter().map(String::as_str).collect();
                Table::new(&format!("layer_{}", k + 1), CType::Int16, &cols)
            })
            .collect();
        let out_t = Table::new("outputs", CType::Int32, &["step", "module", "value"]);
        let mut cyc_cols = vec!["step".to_string()];
        cyc_cols.extend(stage_columns(plan.layers.len()));
        cyc_cols.push("total".into());
        let cyc_cols: Vec<&str> = cyc_cols.iter().map(String::as_str).collect();
        let cyc_t = Table::new("cycles", CType::Int32, &cyc_cols);
        let cnt_t = Table::new(
            "counters",
            CType::Int32,
            &["step", "stage", "saturations", "wraps", "clipped"],
        );

        // The words a host writes into and reads from the image, a step a row.
        let mut in_cols = vec!["step".to_string()];
        for i in 0..dofs {
            in_cols.extend(sample_columns(i));
        }
        let in_cols: Vec<&str> = in_cols.iter().map(String::as_str).collect();
        let img_in_t = Table::new("image_inputs", CType::Int16, &in_cols);
        let mut out_cols = vec!["step".to_string()];
        for m in 0..plan.modules.len() {
            out_cols.push(format!("m{m}_hi"));
            out_cols.push(format!("m{m}_lo"));
        }
        let out_cols: Vec<&str> = out_cols.iter().map(String::as_str).collect();
        let img_out_t = Table::new("image_outputs", CType::Int16, &out_cols);

        StepTables {
            stages,
            dofs,
            samples_t,
            pre_t,
            layer_t,
            out_t,
            cyc_t,
            cnt_t,
            img_in_t,
            img_out_t,
        }
    }

    /// The rows of step `step` (the window full): the program emulated on
    /// `emu` and checked against the direct evaluator, output for output
    /// and counter for counter.
    fn push_step(
        &mut self,
        plan: &FixedPlan,
        emu: &mut Emulator,
        window: &Window,
        step: usize,
        trace: &mut ModuleTrace,
    ) -> Result<()> {
        let (dofs, stages) = (self.dofs, self.stages);
        let mut host = CounterSet::default();
        let s = window_samples(window, dofs, plan.sample_frac, &mut host);
        let step_i = step as i64;
        let hi = |v: i32| (v >> 16) as i16 as i64;
        let lo = |v: i32| v as i16 as i64;
        let mut r = vec![step_i];
        for si in s.iter().take(dofs) {
            for &v in si {
                r.push(hi(v));
                r.push(lo(v));
            }
        }
        self.img_in_t.push(r);
        for (i, si) in s.iter().enumerate() {
            let mut r = vec![step_i, i as i64];
            r.extend(si.iter().map(|&v| v as i64));
            self.samples_t.push(r);
        }
        let mut counters = vec![CounterSet::default(); stages.len()];
        counters[0].add(&host);
        let emulated = emu.run(&s)?;
        let mut r = vec![step_i];
        for &v in &emulated.outputs {
            r.push(hi(v));
            r.push(lo(v));
        }
        self.img_out_t.push(r);
        for (k, m) in plan.modules.iter().enumerate() {
            let o = direct::run_module(plan, m, &s[m.dof], &mut counters, trace);
            if o != emulated.outputs[k] {
                return Err(Error::Unsupported(format!(
                    "internal: step {step} module {k}: the emulated program gives {}, the direct evaluator {o}",
                    emulated.outputs[k]
                )));
            }
            let mut r = vec![step_i, k as i64];
            r.extend(trace.differences.iter().map(|&v| v as i64));
            r.extend(trace.inputs.iter().map(|&v| v as i64));
            self.pre_t.push(r);
            for (l, y) in trace.layers.iter().enumerate() {
                let mut r = vec![step_i, k as i64];
                r.extend(y.iter().map(|&v| v as i64));
                self.layer_t[l].push(r);
            }
            self.out_t.push(vec![step_i, k as i64, o as i64]);
        }
        let mut r = vec![step_i];
        r.extend(emulated.cycles.iter().map(|&c| c as i64));
        r.push(emulated.cycles.iter().sum::<u64>() as i64);
        self.cyc_t.push(r);
        for (k, c) in counters.iter().enumerate() {
            let mut e = emulated.counters[k];
            if k == 0 {
                e.add(&host);
            }
            if e != *c {
                return Err(Error::Unsupported(format!(
                    "internal: step {step} stage {}: counters differ between the program and the direct evaluator",
                    stages[k]
                )));
            }
            self.cnt_t.push(vec![
                step_i,
                k as i64,
                c.saturations as i64,
                c.wraps as i64,
                c.clipped as i64,
            ]);
        }
        Ok(())
    }

    /// Every table, in the order of the vectors file.
    fn into_tables(self) -> Vec<Table> {
        let mut tables = vec![self.samples_t, self.pre_t];
        tables.extend(self.layer_t);
        tables.extend([
            self.out_t,
            self.cyc_t,
            self.cnt_t,
            self.img_in_t,
            self.img_out_t,
        ]);
        tables
    }
}
