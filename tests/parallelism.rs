//! The instances of a study run in parallel: in a pool of two named
//! threads, the instance tasks of a Monte Carlo, a drift study, the
//! harness over analog instances and a retraining's held-out measurement,
//! the points of a sweep and the per-method fits of a measured file are
//! observed on both threads ([`anticipator::placement`]). A fact about
//! where the work ran, not a timing. Broken case: the same study in a pool
//! of one thread is observed on one thread only, and the check says so.

use std::path::Path;

use anticipator::hardware::Deployment;
use anticipator::hardware::chip_file::ChipFile;
use anticipator::motion::scenario::modulated_circle_path;
use anticipator::net::default_model;
use anticipator::placement::{Recorder, Task};
use anticipator::predict::{ObjectKind, Rho, RhoTable};
use anticipator::studies::analog as studies;
use anticipator::studies::retrain::{self, RetrainSettings};

fn etann() -> ChipFile {
    ChipFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/intel-80170nx.ron"))
        .unwrap()
        .chip
}

fn deployment() -> Deployment {
    Deployment {
        network: default_model().unwrap().1,
        kind: ObjectKind::Planar,
        period: 0.04,
        rho: RhoTable::uniform(3, Rho::uniform(22.5)),
        seed: 9,
    }
}

/// Runs `study` in a pool of `threads` threads named `<prefix><i>` and
/// returns how many instance tasks each thread of that pool took.
fn tasks_per_thread(prefix: &str, threads: usize, study: impl FnOnce() + Send) -> Vec<usize> {
    of_kind_per_thread(Task::Instance, prefix, threads, study)
}

/// [`tasks_per_thread`] for the tasks of kind `task`.
fn of_kind_per_thread(
    task: Task,
    prefix: &str,
    threads: usize,
    study: impl FnOnce() + Send,
) -> Vec<usize> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name({
            let prefix = prefix.to_string();
            move |i| format!("{prefix}{i}")
        })
        .build()
        .unwrap();
    let recorder = Recorder::start();
    pool.install(study);
    recorder
        .by_thread(task, prefix)
        .into_iter()
        .map(|(_, n)| n)
        .collect()
}

/// Whether the work was spread: every one of `threads` threads took at
/// least one task.
fn spread_over(counts: &[usize], threads: usize) -> bool {
    counts.len() == threads && counts.iter().all(|&n| n > 0)
}

#[test]
fn monte_carlo_instances_run_on_both_threads() {
    let chip = etann();
    let d = deployment();
    let p = modulated_circle_path(ObjectKind::Planar, 30, 0.04);
    let two = tasks_per_thread("mc-two-", 2, || {
        studies::monte_carlo(&chip, &d, &p, None, 16).unwrap();
    });
    assert!(spread_over(&two, 2), "{two:?}");
    assert_eq!(two.iter().sum::<usize>(), 16);
    let one = tasks_per_thread("mc-one-", 1, || {
        studies::monte_carlo(&chip, &d, &p, None, 16).unwrap();
    });
    assert!(!spread_over(&one, 2), "one thread cannot spread: {one:?}");
}

#[test]
fn drift_measurements_run_on_both_threads() {
    let chip = etann();
    let d = deployment();
    let p = modulated_circle_path(ObjectKind::Planar, 20, 0.04);
    let two = tasks_per_thread("drift-two-", 2, || {
        studies::drift_family(&chip, &d, &p, None, &[0.0, 1.0], 3.0, &[1.0], &[3.0], 8).unwrap();
    });
    assert!(spread_over(&two, 2), "{two:?}");
}

#[test]
fn harness_instances_run_on_both_threads() {
    use anticipator::harness::{HarnessConfig, run};
    let config = HarnessConfig {
        chips: vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/intel-80170nx.ron")],
        seed: 4,
        chips_sampled: 8,
        ..packaging_config()
    };
    let two = tasks_per_thread("harness-two-", 2, || {
        run(&config).unwrap();
    });
    assert!(spread_over(&two, 2), "{two:?}");
}

#[test]
fn retraining_held_out_instances_run_on_both_threads() {
    let chip = etann();
    let d = deployment();
    let p = modulated_circle_path(ObjectKind::Planar, 20, 0.04);
    let settings = RetrainSettings {
        tuning_chips: 1,
        held_out_chips: 8,
        epochs: 1,
        ..RetrainSettings::default()
    };
    let two = tasks_per_thread("retrain-two-", 2, || {
        retrain::retrain(&chip, &d, &p, None, &settings).unwrap();
    });
    assert!(spread_over(&two, 2), "{two:?}");
}

/// A sweep's points are independent harness runs: all of them go to the
/// pool at once. Counted are the point tasks (not the harness's own runs
/// inside each point): 13 of them, on both threads of two, on one of one.
#[test]
fn sweep_points_run_on_both_threads() {
    use anticipator::harness::HarnessConfig;
    use anticipator::studies::sweep::{SweepRange, run_sweep};
    let base = anticipator::hardware::chip_file::ChipFile::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("chips/ti-tms320c25.ron"),
    )
    .unwrap();
    let config = HarnessConfig {
        chips: vec![],
        seed: 1,
        chips_sampled: 1,
        ..packaging_config()
    };
    let range = SweepRange::parse("formats.weight_frac_bits=3..15").unwrap();
    let sweep = |seen: &mut usize| {
        let s = run_sweep(&base, &range, None, &config, |k| *seen = k).unwrap();
        assert_eq!(s.points.len(), 13);
    };
    let mut seen = 0;
    let two = of_kind_per_thread(Task::SweepPoint, "sweep-two-", 2, || sweep(&mut seen));
    assert!(spread_over(&two, 2), "{two:?}");
    assert_eq!(two.iter().sum::<usize>(), 13);
    assert_eq!(seen, 13, "the progress counts every point");
    let one = of_kind_per_thread(Task::SweepPoint, "sweep-one-", 1, || sweep(&mut seen));
    assert!(!spread_over(&one, 2), "one thread cannot spread: {one:?}");
}

/// The methods' fits on a measured file (alpha-beta-gamma, the two Kalman
/// filters, the network's factor) are independent searches: the four run
/// in parallel, on both threads of two, on one of one.
#[test]
fn measured_file_fits_run_on_both_threads() {
    use anticipator::harness::fit::{FitInputs, GivenParams, fit};
    use anticipator::motion::measurements::read_measurements;
    let file = read_measurements(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/hawkeye-ball-1.csv"),
        0.1,
    )
    .unwrap();
    let (model, net) = default_model().unwrap();
    let inputs = FitInputs {
        on: "file".into(),
        scored: "file".into(),
        network: Some(&net),
        model_rho: Rho::uniform(model.rho),
        rho_given: None,
        given: GivenParams::default(),
        no_fit: false,
        only: None,
    };
    let two = of_kind_per_thread(Task::Fit, "fit-two-", 2, || {
        fit(&file, &inputs).unwrap();
    });
    assert!(spread_over(&two, 2), "{two:?}");
    assert_eq!(two.iter().sum::<usize>(), 4);
    let one = of_kind_per_thread(Task::Fit, "fit-one-", 1, || {
        fit(&file, &inputs).unwrap();
    });
    assert!(!spread_over(&one, 2), "one thread cannot spread: {one:?}");
}

/// The harness on the packaging scenario with the default model, no chip,
/// no noise: what the tests above vary.
fn packaging_config() -> anticipator::harness::HarnessConfig {
    anticipator::harness::HarnessConfig {
        chips: vec![],
        loaded_chips: vec![],
        scenarios: vec![anticipator::motion::Scenario::resolve("packaging").unwrap()],
        network: default_model().unwrap().1,
        period: None,
        vision_latency: 0.02,
        seed: 1,
        noise: None,
        include_cubic_references: false,
        chips_sampled: 1,
    }
}
