//! Speed of the f64 network: one forward pass (goal: at most 100 ns), eight
//! passes side by side in vector lanes, and one training epoch with the error
//! evaluation the stopping rule needs (goal: 22,000 of them in at most 0.25 x
//! the C peer's CPU time; see docs/performance.md).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use anticipator::net::{Isa, TrainConfig, Trainer, TrainingSet, default_model};
use anticipator::predict::DisplacementMap;

fn forward(c: &mut Criterion) {
    let (_, net) = default_model().expect("default model");
    let set = TrainingSet::paper();
    let inputs: Vec<[f64; 3]> = set.patterns.iter().map(|p| p.inputs).collect();
    let mut k = 0;
    c.bench_function("forward_3_20_20_1", |b| {
        b.iter(|| {
            k = (k + 1) % inputs.len();
            black_box(net.forward(black_box(inputs[k])))
        })
    });
    // The same pass built for each instruction set, back to back (the
    // machine is shared: compare these with each other, not across runs):
    // the portable pass, and the vector kernel of `net::simd` built for AVX2
    // and for AVX-512VL (256-bit vectors; `forward_3_20_20_1` picks the
    // best the CPU has).
    for (name, isa) in [
        ("forward_isa_portable", Isa::Portable),
        ("forward_isa_avx2", Isa::Avx2),
        ("forward_isa_avx512", Isa::Avx512),
    ] {
        if net.forward_on(isa, inputs[0]).is_none() {
            continue;
        }
        c.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % inputs.len();
                black_box(net.forward_on(isa, black_box(inputs[k])))
            })
        });
    }
}

fn forward_lanes(c: &mut Criterion) {
    let (_, net) = default_model().expect("default model");
    let set = TrainingSet::paper();
    let blocks: Vec<[[f64; 3]; 8]> = set
        .patterns
        .as_chunks::<8>()
        .0
        .iter()
        .map(|q| q.each_ref().map(|p| p.inputs))
        .collect();
    let mut k = 0;
    c.bench_function("forward_lanes_8_patterns", |b| {
        b.iter(|| {
            k = (k + 1) % blocks.len();
            black_box(net.forward_lanes(black_box(&blocks[k])))
        })
    });
    // The nine modules of one planar sample (streaming predict): through
    // `DisplacementMap::displacements` itself (eight in lanes and one
    // alone), against nine in lanes.
    let nines: Vec<[[f64; 3]; 9]> = set
        .patterns
        .as_chunks::<9>()
        .0
        .iter()
        .map(|q| q.each_ref().map(|p| p.inputs))
        .collect();
    c.bench_function("planar_sample_9_passes_8_lanes_plus_1", |b| {
        b.iter(|| {
            k = (k + 1) % nines.len();
            // The streaming path itself: eight in lanes and one alone.
            let mut out = [0.0; 9];
            net.displacements(black_box(&nines[k]), &mut out);
            black_box(out)
        })
    });
    c.bench_function("planar_sample_9_passes_9_lanes", |b| {
        b.iter(|| {
            k = (k + 1) % nines.len();
            black_box(net.forward_lanes(black_box(&nines[k])))
        })
    });
}

fn epoch(c: &mut Criterion) {
    let set = TrainingSet::paper();
    let mut trainer = Trainer::new(TrainConfig::default()).expect("trainer");
    c.bench_function("train_epoch_333_patterns_with_evaluation", |b| {
        b.iter(|| {
            trainer.epoch(&set);
            black_box(trainer.evaluate(&set))
        })
    });
}

criterion_group!(benches, forward, forward_lanes, epoch);
criterion_main!(benches);
