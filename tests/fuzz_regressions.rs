//! Fuzz regressions (issue 16): every input a fuzz target under
//! `tests/fuzz/` once crashed on is kept in `tests/fuzz/regressions/<target>/`
//! and replayed here through the same entry points, which must return (a
//! value or an error) without panicking. The targets and their record are
//! in docs/reliability.md.

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::ChipFile;
use anticipator::hardware::golden::{render, verify_bytes};
use anticipator::hardware::vectors::{InMemory, read_manifest};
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

/// The vectors directories the `vectors` target verifies its inputs
/// against: recomputed from the seed manifests, as it does at start.
fn vector_dirs() -> &'static (InMemory, InMemory) {
    static DIRS: std::sync::OnceLock<(InMemory, InMemory)> = std::sync::OnceLock::new();
    DIRS.get_or_init(|| {
        let load = |seed: &str| {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/fuzz/seeds")
                .join(seed);
            render(&read_manifest(&dir).unwrap())
                .unwrap()
                .in_memory(seed)
        };
        (load("vectors-cnu"), load("vectors-c25"))
    })
}

/// What the `vectors` target runs.
fn vectors(data: &[u8]) {
    let (cnu, c25) = vector_dirs();
    let dsp = data.windows(5).any(|w| w == b"\"dsp\"");
    let _ = verify_bytes(if dsp { c25 } else { cnu }, data);
}

#[test]
fn the_vectors_seeds_verify_in_memory_and_a_changed_one_does_not() {
    let (cnu, c25) = vector_dirs();
    for files in [cnu, c25] {
        let manifest = &files.files["manifest.json"];
        let s = verify_bytes(files, manifest.as_bytes()).unwrap();
        assert_eq!(
            s.tables,
            files.files.keys().filter(|f| f.ends_with(".csv")).count()
        );
        // Deliberately broken: another first sample changes the recomputed
        // inputs.
        let mut m: serde_json::Value = serde_json::from_str(manifest).unwrap();
        let x = m["config"]["samples"][0][0].as_f64().unwrap();
        m["config"]["samples"][0][0] = serde_json::json!(x + 10.0);
        let changed = serde_json::to_string(&m).unwrap();
        let e = verify_bytes(files, changed.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("recomputed"), "{e}");
    }
}

/// A target's name and what it runs.
type Target = (&'static str, fn(&[u8]));

#[test]
fn every_kept_crash_input_is_handled_without_a_panic() {
    let targets: [Target; 5] = [
        ("chip_file", chip_file),
        ("model_file", model_file),
        ("measurements", measurements),
        ("scenario", scenario),
        ("vectors", vectors),
    ];
    for (target, run) in targets {
        for input in inputs(target) {
            let data = std::fs::read(&input).unwrap();
            let outcome = std::panic::catch_unwind(|| run(&data));
            assert!(outcome.is_ok(), "{} panics", input.display());
        }
    }
}
