//! Vectors manifest with `verify`: any bytes as the `manifest.json` of a
//! shipped vectors directory held in memory (the CNU's, or the C25's when
//! the bytes name the "dsp" kind) must verify or fail with an error, never
//! panic, and never name a file outside the directory. Nothing touches the
//! file system per input: the directories are read once
//! (`golden::verify_bytes` over `vectors::InMemory`).
#![no_main]
use anticipator::hardware::golden::verify_bytes;
use anticipator::hardware::vectors::InMemory;
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use std::sync::OnceLock;

fn load(seed: &str) -> InMemory {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("seeds")
        .join(seed);
    let mut files = InMemory::load(&dir).expect("the seed directory is readable");
    files.label = seed.to_string();
    files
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
