//! Vectors manifest with `verify`: any bytes as the `manifest.json` of a
//! vectors directory held in memory (the CNU's, or the C25's when the bytes
//! name the "dsp" kind) must verify or fail with an error, never panic, and
//! never name a file outside the directory. Nothing touches the file system
//! per input: `golden::verify_bytes` over `vectors::InMemory`, the checker
//! `verify` runs over a directory.
//!
//! The directories are recomputed once, at start, from the seed manifests'
//! configurations (`golden::render`), so they are current with this build
//! whatever the seed directories' tables say. The seeds are small on
//! purpose (a 3-2-2-1 network, 6 samples; docs/reliability.md): every code
//! path of a full verify is the same as with the paper's network, at a
//! fraction of the cost per input.
#![no_main]
use anticipator::hardware::golden::{render, verify_bytes};
use anticipator::hardware::vectors::{InMemory, read_manifest};
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use std::sync::OnceLock;

fn load(seed: &str) -> InMemory {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("seeds")
        .join(seed);
    let manifest = read_manifest(&dir).expect("the seed manifest is readable");
    render(&manifest)
        .expect("the seed manifest's configuration renders")
        .in_memory(seed)
}

fn dirs() -> &'static (InMemory, InMemory) {
    static DIRS: OnceLock<(InMemory, InMemory)> = OnceLock::new();
    DIRS.get_or_init(|| (load("vectors-cnu"), load("vectors-c25")))
}

fuzz_target!(|data: &[u8]| {
    let (cnu, c25) = dirs();
    let dsp = data.windows(5).any(|w| w == b"\"dsp\"");
    let files = if dsp { c25 } else { cnu };
    let _ = verify_bytes(files, data);
});
