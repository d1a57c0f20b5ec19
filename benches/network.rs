//! Speed of the f64 network: one forward pass (goal: at most 150 ns) and one
//! training epoch with the error evaluation the stopping rule needs (goal:
//! 22,000 of them in at most 0.35 x the C peer's time; see docs/performance.md).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use anticipator::net::{TrainConfig, Trainer, TrainingSet, default_model};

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

criterion_group!(benches, forward, epoch);
criterion_main!(benches);
