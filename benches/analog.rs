//! Host speed of the analog model: one planar step (9 modules on 3
//! emulated chips, read noise on) and one Monte Carlo instance of a short
//! path. Emulated time comes from the chip file; this only says how fast
//! the emulator runs on the host.

use std::hint::black_box;
use std::path::Path;

use anticipator::hardware::chip_file::ChipFile;
use anticipator::hardware::{Deployment, build};
use anticipator::motion::scenario::modulated_circle_path;
use anticipator::net::default_model;
use anticipator::predict::{ObjectKind, Prediction, Rho, RhoTable, Window};
use anticipator::studies::analog as studies;
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/intel-80170nx.ron");
    let chip = ChipFile::load(&path).expect("chip file").chip;
    let (_, network) = default_model().expect("model");
    let d = Deployment {
        network,
        kind: ObjectKind::Planar,
        period: 0.04,
        rho: RhoTable::uniform(3, Rho::uniform(22.5)),
        seed: 1,
    };
    let mut imp = build(&chip, None, &d).expect("builds");
    let samples = modulated_circle_path(ObjectKind::Planar, 6, 0.04);
    let mut w = Window::new(ObjectKind::Planar);
    for s in &samples {
        w.push(s).expect("sample");
    }
    let mut out = Prediction::new(3);
    c.bench_function("analog planar step", |b| {
        b.iter(|| imp.predict(black_box(&w), &mut out).expect("step"))
    });
    let path = modulated_circle_path(ObjectKind::Planar, 256, 0.04);
    c.bench_function("analog monte carlo, 1 instance x 250 steps", |b| {
        b.iter(|| studies::monte_carlo(&chip, &d, black_box(&path), None, 1).expect("runs"))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
