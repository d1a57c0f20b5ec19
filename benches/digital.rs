//! Host speed of the CNU model: one prediction step (9 or 18 modules through
//! the mapped, cascaded array, every unit's full 32 x 32 array simulated),
//! and the direct evaluator on the same integer network for comparison.

use std::path::Path;

use anticipator::hardware::chip_file::ChipFile;
use anticipator::hardware::cost::Counters;
use anticipator::hardware::digital::{CnuArray, DirectEvaluator};
use anticipator::hardware::{Deployment, build};
use anticipator::net::default_model;
use anticipator::predict::{ObjectKind, Prediction, Rho, RhoTable, Window};
use criterion::{Criterion, criterion_group, criterion_main};

fn window(kind: ObjectKind) -> Window {
    let mut w = Window::new(kind);
    for k in 0..6 {
        let a = k as f64 * 0.0628;
        let mut s = vec![100.0 * a.cos(), 100.0 * a.sin(), 3.6 * k as f64];
        if kind == ObjectKind::Spatial {
            s.extend([-50.0 * a.sin(), 1.8 * k as f64, -1.2 * k as f64]);
        }
        w.push(&s).unwrap();
    }
    w
}

fn bench(c: &mut Criterion) {
    let chip = ChipFile::load(Path::new("chips/ns-cnu3232s.ron"))
        .unwrap()
        .chip;
    let network = default_model().unwrap().1;
    for kind in [ObjectKind::Planar, ObjectKind::Spatial] {
        let dofs = kind.dofs().len();
        let deployment = Deployment {
            network: network.clone(),
            kind,
            period: 0.04,
            rho: RhoTable::uniform(dofs, Rho::uniform(8.0)),
            seed: 1,
        };
        let mut imp = build(&chip, None, &deployment).unwrap();
        let w = window(kind);
        let mut p = Prediction::new(dofs);
        c.bench_function(&format!("cnu step {}", kind.name()), |b| {
            b.iter(|| imp.predict(std::hint::black_box(&w), &mut p).unwrap())
        });
    }
    let spec = match &chip.part {
        anticipator::hardware::Part::DigitalNeuralUnit(s) => s.clone(),
        _ => unreachable!(),
    };
    let array = CnuArray::with_network(&spec, &network, 9, chip.parts).unwrap();
    let net = array.network().clone();
    let direct = DirectEvaluator::new(&net);
    let mut counters = Counters::default();
    c.bench_function("cnu direct evaluator, 9 modules", |b| {
        b.iter(|| {
            for m in 0..9i64 {
                direct
                    .evaluate(std::hint::black_box(&[m, -3 * m, 5]), &mut counters)
                    .unwrap();
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
