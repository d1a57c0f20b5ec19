//! The fixed-point profile of a digital neural unit deployment (see
//! [`crate::hardware::profile`]). The host conditions in f64 (no
//! fixed-point format there); from the host's normalised inputs on, every
//! window of every run goes through the direct evaluator
//! ([`super::DirectEvaluator::trace`]) for its per-layer words and its
//! counters, and each stage's exact value is recomputed here in `i64` from
//! the quantised network and the traced inputs of the layer:
//!
//! - `network inputs`: `round(x * 2^input_frac)` of each normalised input
//!   against the input word (the host's conversion clips);
//! - `layer k sums`: every partial sum `b + sum w x` over the traced input
//!   words, against the accumulator (saturated or wrapped);
//! - `layer k index`: the final sum shifted to the table index with the
//!   unit's rounding, against the signed index (clipped to the table);
//! - `layer k outputs`: the table's words.

use super::program::QuantizedNetwork;
use super::{DigitalUnitSpec, Overflow, Rounding};
use crate::Result;
use crate::hardware::cost::{CounterSet, Counters};
use crate::hardware::profile::{ImplementationProfile, OutOfRange, ProfileRun, StageFormat, Tally};
use crate::predict::Quantity;

/// `v / 2^shift` rounded as the unit does, by Euclidean division.
fn index_of(v: i64, shift: u32, rounding: Rounding) -> i64 {
    if shift == 0 {
        return v;
    }
    let d = 1i64 << shift;
    let (q, r) = (v.div_euclid(d), v.rem_euclid(d));
    match rounding {
        Rounding::Truncate => q,
        Rounding::RoundHalfUp => q + i64::from(2 * r >= d),
        Rounding::RoundHalfEven => q + i64::from(2 * r > d || (2 * r == d && q % 2 != 0)),
    }
}

/// The profile of the unit's integer network over each run's windows.
pub fn profile(spec: &DigitalUnitSpec, runs: &[ProfileRun]) -> Result<ImplementationProfile> {
    let mode = match spec.overflow {
        Overflow::Saturate => OutOfRange::Saturate,
        Overflow::Wrap => OutOfRange::Wrap,
    };
    let mut tallies: Option<Vec<Tally>> = None;
    let mut counters = Counters::default();
    let mut input_clipped = 0u64;
    let (mut windows, mut evaluations) = (0u64, 0u64);
    for run in runs {
        let d = &run.deployment;
        let net = QuantizedNetwork::new(spec, &d.network)?;
        let eval = super::DirectEvaluator::new(&net);
        let t = tallies.get_or_insert_with(|| {
            let mut v = vec![Tally::new(
                "network inputs",
                "input",
                StageFormat {
                    bits: spec.input_bits,
                    frac_bits: Some(net.layers[0].input_frac_bits as i32),
                },
                OutOfRange::Clip,
            )];
            for (k, l) in net.layers.iter().enumerate() {
                let step = format!("layer {}", k + 1);
                v.push(Tally::new(
                    &format!("layer {} sums", k + 1),
                    &step,
                    StageFormat {
                        bits: net.accumulator_bits,
                        frac_bits: Some((l.input_frac_bits + l.weight_frac_bits) as i32),
                    },
                    mode,
                ));
                v.push(Tally::new(
                    &format!("layer {} index", k + 1),
                    &step,
                    StageFormat {
                        bits: net.table.index_bits,
                        frac_bits: Some(net.table.index_frac_bits),
                    },
                    OutOfRange::Clip,
                ));
                v.push(Tally::new(
                    &format!("layer {} outputs", k + 1),
                    &step,
                    StageFormat {
                        bits: net.table.output_bits,
                        frac_bits: Some(net.table.output_bits as i32 - 1),
                    },
                    OutOfRange::Clip,
                ));
            }
            v
        });
        let frac = (net.layers[0].input_frac_bits as f64).exp2();
        let dofs = d.kind.dofs().len();
        for w in &run.windows {
            windows += 1;
            for i in 0..dofs {
                let p = w.history(i);
                for q in Quantity::ALL {
                    evaluations += 1;
                    let rho = d.rho.0[i].get(q);
                    let words: Vec<i64> = q
                        .precondition(p)
                        .iter()
                        .map(|&a| {
                            let x = a / rho;
                            let exact = (x * frac).round();
                            let exact = if exact.is_nan() {
                                0
                            } else {
                                exact.clamp(i64::MIN as f64, i64::MAX as f64) as i64
                            };
                            t[0].observe(exact);
                            net.quantize_input(x, &mut input_clipped)
                        })
                        .collect();
                    let trace = eval.trace(&words, &mut counters)?;
                    let mut x = words;
                    for (k, l) in net.layers.iter().enumerate() {
                        for (node, &word) in trace[k].iter().enumerate().take(l.nodes) {
                            let mut acc = l.biases[node];
                            for (j, &xj) in x.iter().enumerate() {
                                acc += l.weights[node * l.inputs + j] * xj;
                                t[1 + 3 * k].observe(acc);
                            }
                            t[2 + 3 * k].observe(index_of(acc, l.shift, net.rounding));
                            t[3 + 3 * k].observe(word);
                        }
                        x = trace[k].clone();
                    }
                }
            }
        }
    }
    let mut model_counters = vec![(
        "input".to_string(),
        CounterSet {
            clipped: input_clipped,
            ..Default::default()
        },
    )];
    model_counters.extend(counters.stages.iter().map(|(name, c)| (name.clone(), *c)));
    Ok(ImplementationProfile {
        name: String::new(),
        chip_file: None,
        windows,
        evaluations,
        stages: tallies
            .unwrap_or_default()
            .iter()
            .map(Tally::profile)
            .collect(),
        model_counters,
        notes: vec![
            "the host conditions in f64 (differences, 1/rho, postconditioning): no fixed-point \
             format before the network inputs or after the last layer's words"
                .into(),
            "exact values recomputed in i64 from the quantised network and the traced input words \
             of each layer"
                .into(),
        ],
    })
}
