//! Speed of the emulated TMS320C25 core: one prediction step of the default
//! deployment (9 modules of the shipped 3-20-20-1 network) on the
//! instruction-level model, reported in emulated instructions per second
//! (criterion's elements/s). Goal: at least 300 million per second (issue
//! 17). The emulator runs the program it decoded once at load
//! (`Core::run_decoded`), as any caller stepping many times should.

use std::path::Path;

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::model::Emulator;
use anticipator::hardware::dsp::{DspSpec, FixedPlan};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn emulated_core(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron");
    let chip = ChipFile::load(&path).unwrap().chip;
    let Part::Dsp(DspSpec::Fixed(spec)) = &chip.part else {
        panic!("not a DSP")
    };
    let (_, network) = anticipator::net::default_model().unwrap();
    let (samples, period, rho) = anticipator::hardware::dsp::default_path(6);
    let plan = FixedPlan::new(spec, "c25", &network, &rho, 3, period).unwrap();
    let mut emu = Emulator::new(plan, spec, 3, 1).unwrap();
    let s: Vec<[i32; 6]> = (0..3)
        .map(|i| std::array::from_fn(|k| (samples[5 - k][i] * 4096.0).round() as i32))
        .collect();
    let instructions = emu.run(&s).unwrap().instructions;
    let mut g = c.benchmark_group("dsp");
    g.throughput(Throughput::Elements(instructions));
    g.bench_function("c25 step (emulated instructions)", |b| {
        b.iter(|| emu.run(std::hint::black_box(&s)).unwrap().instructions)
    });
    g.throughput(Throughput::Elements(9));
    g.bench_function("c25 step direct evaluator (modules)", |b| {
        b.iter(|| emu.run_direct(std::hint::black_box(&s)).unwrap().outputs[0])
    });
    g.finish();
}

criterion_group!(benches, emulated_core);
criterion_main!(benches);
