//! The fixed-point profile of a TMS320C2x/C5x deployment (see
//! [`crate::hardware::profile`]): every window of every run goes through the
//! direct evaluator ([`super::direct::run_module`]) for its trace and its
//! counters, and each stage's exact value is recomputed here in `i64` from
//! the plan's constants and the traced inputs of the stage:
//!
//! - `samples`: `round(v * 2^sample_frac)` of every window sample against
//!   the 32-bit double word (clipped by the host's conversion);
//! - `differences`: the three differences of each module from the 32-bit
//!   samples, against the double word (the ALU saturates or wraps them);
//! - `difference words`: each difference shifted by the module's
//!   `diff_shift` and rounded, against the 16-bit word (the store saturates
//!   or wraps);
//! - `network inputs`: the traced difference word times the module's
//!   `1/rho` scale, shifted and rounded, against the word;
//! - `layer k sums`: every partial sum `b << bias_shift + sum shift(w x)`
//!   over the traced inputs of the layer, against the 32-bit accumulator;
//! - `layer k outputs`: the sigmoid words; a sum whose table index lies past
//!   the table is counted as clipped (harmless when the table's last entry
//!   is the function's limit);
//! - `module outputs`: `y * rho` shifted, plus the last sample or the
//!   differences, divided by `T` or `T^2` as the plan says, against the
//!   double word.

use super::arith::{Overflow, Rounding};
use super::direct::{ModuleTrace, run_module};
use super::plan::{FixedPlan, stage_names};
use super::{Division, FixedSpec};
use crate::Result;
use crate::hardware::cost::CounterSet;
use crate::hardware::profile::{
    ImplementationProfile, OutOfRange, ProfileRun, StageFormat, Tally, shift_exact,
};
use crate::predict::Quantity;

/// The integer differences of `q` from the samples (latest first), exact.
fn differences(q: Quantity, s: &[i64; 6]) -> [i64; 3] {
    match q {
        Quantity::Position => [s[0] - s[1], s[1] - s[2], s[2] - s[3]],
        Quantity::Velocity => std::array::from_fn(|j| s[j] - 2 * s[j + 1] + s[j + 2]),
        Quantity::Acceleration => {
            std::array::from_fn(|j| s[j] - 3 * s[j + 1] + 3 * s[j + 2] - s[j + 3])
        }
    }
}

/// The stages of one run of `plan`, in data-flow order.
struct Stages {
    samples: Tally,
    differences: Tally,
    words: Tally,
    inputs: Tally,
    sums: Vec<Tally>,
    outputs: Vec<Tally>,
    module_outputs: Tally,
}

impl Stages {
    fn new(spec: &FixedSpec, plan: &FixedPlan) -> Self {
        let mode = match plan.overflow {
            Overflow::Saturate => OutOfRange::Saturate,
            Overflow::Wrap => OutOfRange::Wrap,
        };
        let double = |frac: Option<i32>| StageFormat {
            bits: spec.accumulator_bits,
            frac_bits: frac,
        };
        let word = |frac: Option<i32>| StageFormat {
            bits: spec.word_bits,
            frac_bits: frac,
        };
        let sf = plan.sample_frac as i32;
        let table = if plan.table_saturated {
            OutOfRange::Harmless
        } else {
            OutOfRange::Clip
        };
        Stages {
            samples: Tally::new(
                "samples",
                "precondition",
                double(Some(sf)),
                OutOfRange::Clip,
            ),
            differences: Tally::new("differences", "precondition", double(Some(sf)), mode),
            words: Tally::new(
                "difference words",
                "precondition",
                word(plan.modules.first().map(|m| sf - m.diff_shift)),
                mode,
            ),
            inputs: Tally::new(
                "network inputs",
                "precondition",
                word(Some(plan.input_frac as i32)),
                mode,
            ),
            sums: plan
                .layers
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    Tally::new(
                        &format!("layer {} sums", k + 1),
                        &format!("layer {}", k + 1),
                        double(Some(l.acc_frac)),
                        mode,
                    )
                })
                .collect(),
            outputs: (0..plan.layers.len())
                .map(|k| {
                    Tally::new(
                        &format!("layer {} outputs", k + 1),
                        &format!("layer {}", k + 1),
                        word(Some(15)),
                        table,
                    )
                })
                .collect(),
            module_outputs: Tally::new(
                "module outputs",
                "postcondition",
                double(plan.modules.first().map(|m| m.out_frac)),
                mode,
            ),
        }
    }

    fn all(&self) -> impl Iterator<Item = &Tally> {
        [&self.samples, &self.differences, &self.words, &self.inputs]
            .into_iter()
            .chain(
                self.sums
                    .iter()
                    .zip(&self.outputs)
                    .flat_map(|(s, o)| [s, o]),
            )
            .chain(std::iter::once(&self.module_outputs))
    }

    fn merge(&mut self, other: &Stages) {
        self.samples.merge(&other.samples);
        self.differences.merge(&other.differences);
        self.words.merge(&other.words);
        self.inputs.merge(&other.inputs);
        for (a, b) in self.sums.iter_mut().zip(&other.sums) {
            a.merge(b);
        }
        for (a, b) in self.outputs.iter_mut().zip(&other.outputs) {
            a.merge(b);
        }
        self.module_outputs.merge(&other.module_outputs);
    }
}

/// Records the exact values of one module evaluation.
fn observe_module(plan: &FixedPlan, m: usize, s: &[i64; 6], trace: &ModuleTrace, st: &mut Stages) {
    let mp = &plan.modules[m];
    let half_up = plan.rounding == Rounding::RoundHalfUp;
    let sf = plan.sample_frac as i32;
    let d = differences(mp.quantity, s);
    st.words.note_frac(sf - mp.diff_shift);
    st.module_outputs.note_frac(mp.out_frac);
    for (&dj, &word) in d.iter().zip(&trace.differences) {
        st.differences.observe(dj);
        st.words.observe(shift_exact(dj, mp.diff_shift, half_up));
        let p = word as i64 * mp.scale as i64;
        st.inputs.observe(shift_exact(p, mp.scale_frac, half_up));
    }
    let mut input: Vec<i64> = trace.inputs.iter().map(|&x| x as i64).collect();
    let n = plan.table_entries() as i64;
    for (k, l) in plan.layers.iter().enumerate() {
        for i in 0..l.outputs {
            let mut acc = (l.biases[i] as i64) << l.bias_shift;
            for (j, &x) in input.iter().enumerate().take(l.inputs) {
                let p = l.weight(i, j) as i64 * x;
                acc += if l.product_shift >= 0 {
                    p << l.product_shift
                } else {
                    p >> -l.product_shift
                };
                st.sums[k].observe(acc);
            }
            let y = trace.layers[k][i] as i64;
            // The table is indexed by |sum| >> index_shift; past its last
            // entry the word is that entry (clipped unless it is the limit).
            let past = (acc.abs() >> l.index_shift) >= n;
            st.outputs[k].observe_flagged(y, past);
        }
        input = trace.layers[k].iter().map(|&y| y as i64).collect();
    }
    let y = input[0];
    let mapped = shift_exact(y * mp.rho as i64, mp.post_shift, half_up);
    let d1 = s[0] - s[1];
    let d2 = s[1] - s[2];
    let out = match mp.quantity {
        Quantity::Position => mapped + s[0],
        q => {
            let n = if q == Quantity::Velocity {
                mapped + d1
            } else {
                mapped + d1 - d2
            };
            match plan.division {
                Division::Reciprocal => (n * mp.recip as i64) >> 16,
                Division::Subc => {
                    let quotient = (n.unsigned_abs() << 16) / (mp.recip as u64);
                    let q = quotient.min(i64::MAX as u64) as i64;
                    if n < 0 { -q } else { q }
                }
            }
        }
    };
    st.module_outputs.observe(out);
}

/// The profile of `spec`'s plan of each run's deployment over its windows.
pub fn profile(
    spec: &FixedSpec,
    source: &str,
    runs: &[ProfileRun],
) -> Result<ImplementationProfile> {
    let mut total: Option<Stages> = None;
    let mut counters: Vec<CounterSet> = Vec::new();
    let mut names = Vec::new();
    let mut windows = 0u64;
    let mut evaluations = 0u64;
    let mut notes = Vec::new();
    for run in runs {
        let d = &run.deployment;
        let dofs = d.kind.dofs().len();
        let plan = FixedPlan::new(spec, source, &d.network, &d.rho, dofs, d.period)?;
        for n in &plan.notes {
            if !notes.contains(n) {
                notes.push(n.clone());
            }
        }
        names = stage_names(plan.layers.len());
        names.insert(0, "host conversion".into());
        if counters.is_empty() {
            counters = vec![CounterSet::default(); names.len()];
        }
        let mut st = Stages::new(spec, &plan);
        let mut trace = ModuleTrace::default();
        let scale = (plan.sample_frac as f64).exp2();
        for w in &run.windows {
            windows += 1;
            let mut words = Vec::with_capacity(dofs);
            for i in 0..dofs {
                let h = w.history(i);
                let exact: [i64; 6] = std::array::from_fn(|k| {
                    let q = (h[k] * scale).round();
                    // Beyond i64 the value is far outside any format anyway.
                    q.clamp(i64::MIN as f64, i64::MAX as f64) as i64
                });
                for &v in &exact {
                    st.samples.observe(v);
                }
                let clamped: [i32; 6] = std::array::from_fn(|k| {
                    exact[k].clamp(i32::MIN as i64, i32::MAX as i64) as i32
                });
                counters[0].clipped += exact
                    .iter()
                    .filter(|&&v| v < i32::MIN as i64 || v > i32::MAX as i64)
                    .count() as u64;
                words.push(clamped);
            }
            for (k, m) in plan.modules.iter().enumerate() {
                evaluations += 1;
                let s = &words[m.dof];
                run_module(&plan, m, s, &mut counters[1..], &mut trace);
                let s64: [i64; 6] = std::array::from_fn(|j| s[j] as i64);
                observe_module(&plan, k, &s64, &trace, &mut st);
            }
        }
        match &mut total {
            Some(t) => t.merge(&st),
            None => total = Some(st),
        }
    }
    let stages = total
        .as_ref()
        .map(|t| t.all().map(Tally::profile).collect())
        .unwrap_or_default();
    notes.push(
        "exact values recomputed in i64 from the plan's constants and the traced inputs of each \
         stage; difference words and module outputs have one Q format per module (rho, quantity)"
            .into(),
    );
    Ok(ImplementationProfile {
        name: String::new(),
        chip_file: None,
        windows,
        evaluations,
        stages,
        model_counters: names.into_iter().zip(counters).collect(),
        notes,
    })
}
