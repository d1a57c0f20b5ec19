//! Speed of the deployment decisions: `compare` over every chip file in
//! `chips/` on the default planar and spatial scenarios (the harness run plus
//! the comparison; the plots separately), and 13-point sweeps over weight
//! bits on the DSP (instruction-level C25) and the CNU. Goal: each within
//! about 10 s on the 2-core machine (issue 8).

use std::path::Path;

use anticipator::hardware::chip_file::ChipFile;
use anticipator::harness::{self, HarnessConfig};
use anticipator::motion::Scenario;
use anticipator::predict::ObjectKind;
use anticipator::studies::compare::compare;
use anticipator::studies::sweep::{SweepRange, run_sweep};
use criterion::{Criterion, criterion_group, criterion_main};

fn config(object: ObjectKind, chips: bool) -> HarnessConfig {
    HarnessConfig {
        chips: if chips {
            harness::expand_chip_paths(&[harness::default_chip_dir()]).unwrap()
        } else {
            vec![]
        },
        loaded_chips: vec![],
        scenarios: Scenario::default_set(object),
        network: anticipator::net::default_model().unwrap().1,
        period: None,
        vision_latency: 0.02,
        seed: 1,
        noise: None,
        include_cubic_references: chips,
        chips_sampled: 1,
    }
}

fn decisions(c: &mut Criterion) {
    let mut g = c.benchmark_group("decisions");
    g.sample_size(10);
    for (name, object) in [
        ("planar", ObjectKind::Planar),
        ("spatial", ObjectKind::Spatial),
    ] {
        let cfg = config(object, true);
        g.bench_function(
            format!("compare every chip file, default {name} scenarios"),
            |b| {
                b.iter(|| {
                    let report = harness::run(&cfg).unwrap();
                    assert!(report.failures.is_empty());
                    compare(&report).rows.len()
                })
            },
        );
    }
    let report = harness::run(&config(ObjectKind::Planar, true)).unwrap();
    let dir = std::env::temp_dir().join(format!("anticipator-bench-{}", std::process::id()));
    g.bench_function("compare plots (PNG + SVG)", |b| {
        b.iter(|| compare(&report).write_plots(&dir).unwrap().len())
    });
    let chips = Path::new(env!("CARGO_MANIFEST_DIR")).join("chips");
    for (file, param) in [
        ("ti-tms320c25.ron", "weight_frac_bits=2..14"),
        ("ns-cnu3232s.ron", "weight_bits=4..16"),
    ] {
        let base = ChipFile::load(&chips.join(file)).unwrap();
        let range = SweepRange::parse(param).unwrap();
        assert_eq!(range.values.len(), 13);
        let cfg = config(ObjectKind::Planar, false);
        g.bench_function(
            format!("13-point sweep {file} {param}, default planar scenarios"),
            |b| {
                b.iter(|| {
                    run_sweep(&base, &range, Some(0.01), &cfg, |_| {})
                        .unwrap()
                        .points
                        .len()
                })
            },
        );
    }
    g.finish();
    std::fs::remove_dir_all(dir).ok();
}

criterion_group!(benches, decisions);
criterion_main!(benches);
