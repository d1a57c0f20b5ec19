//! Fuzz regressions (issue 16): every input a fuzz target under
//! `tests/fuzz/` once crashed on is kept in `tests/fuzz/regressions/<target>/`
//! and replayed here through the same entry points, which must return (a
//! value or an error) without panicking. The targets and their record are
//! in docs/reliability.md.

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::ChipFile;
use anticipator::motion::measurements::{read_csv, read_measurements};
use anticipator::motion::scenario::Scenario;
use anticipator::net::ModelFile;

fn inputs(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz/regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    files
}

/// What the `chip_file` target runs.
fn chip_file(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(chip) = ChipFile::parse(text, Path::new("fuzz.ron"))
    {
        let _ = chip.validate("fuzz.ron");
    }
}

/// What the `model_file` target runs.
fn model_file(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        for name in ["fuzz.json", "fuzz.ron"] {
            if let Ok(file) = ModelFile::parse(text, Path::new(name)) {
                let _ = file.network(name);
            }
        }
    }
}

/// What the `measurements` target runs.
fn measurements(data: &[u8]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.csv");
    std::fs::write(&path, data).unwrap();
    if let Ok(file) = read_measurements(&path, 0.25) {
        let _ = (file.len(), file.gaps(), file.restarts(), file.max_jitter());
    }
    let _ = read_csv(&path);
}

/// What the `scenario` target runs.
fn scenario(data: &[u8]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.ron");
    std::fs::write(&path, data).unwrap();
    let _ = Scenario::load(&path);
}

/// A target's name and what it runs.
type Target = (&'static str, fn(&[u8]));

#[test]
fn every_kept_crash_input_is_handled_without_a_panic() {
    let targets: [Target; 4] = [
        ("chip_file", chip_file),
        ("model_file", model_file),
        ("measurements", measurements),
        ("scenario", scenario),
    ];
    for (target, run) in targets {
        for input in inputs(target) {
            let data = std::fs::read(&input).unwrap();
            let outcome = std::panic::catch_unwind(|| run(&data));
            assert!(outcome.is_ok(), "{} panics", input.display());
        }
    }
}
