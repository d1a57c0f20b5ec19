//! Speed of the experiments: the whole Table I at its default 200 runs per
//! row (uniform noise) and Figures 5-10 as PNG. The goal is a few seconds
//! for both on two cores, not minutes.

use criterion::{Criterion, criterion_group, criterion_main};

use anticipator::experiments::{Table1Config, table1, write_figures};
use anticipator::plot::FigureFormat;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("experiments");
    group.sample_size(10);
    group.bench_function("table1_default_200_runs", |b| {
        b.iter(|| table1(&Table1Config::default()).unwrap())
    });
    let dir = std::env::temp_dir().join(format!("anticipator-bench-{}", std::process::id()));
    group.bench_function("figures_5_10_png", |b| {
        b.iter(|| write_figures(&dir, FigureFormat::Png).unwrap())
    });
    group.bench_function("figures_5_10_svg", |b| {
        b.iter(|| write_figures(&dir, FigureFormat::Svg).unwrap())
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
