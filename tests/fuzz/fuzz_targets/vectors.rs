//! Vectors manifest with `verify`: any bytes written as `manifest.json` into
//! a copy of a shipped vectors directory (the CNU's, or the C25's when the
//! bytes name the "dsp" kind) must verify or fail with an error, never
//! panic, and never read outside the directory. The copies live on tmpfs
//! (`/dev/shm`) when the machine has it.
#![no_main]
use anticipator::hardware::golden::verify;
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A tmpfs folder when there is one (no disk write per input), else the
/// temporary directory.
fn tmp() -> PathBuf {
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        shm.to_path_buf()
    } else {
        std::env::temp_dir()
    }
}

fn copy_of(seed: &str) -> PathBuf {
    let from = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("seeds")
        .join(seed);
    let to = std::env::temp_dir().join(format!("anticipator-fuzz-{}-{seed}", std::process::id()));
    std::fs::create_dir_all(&to).expect("the temporary directory is writable");
    for entry in std::fs::read_dir(&from).expect("the seed directory is there") {
        let entry = entry.expect("a readable entry");
        std::fs::copy(entry.path(), to.join(entry.file_name())).expect("copied");
    }
    to
}

fn dirs() -> &'static (PathBuf, PathBuf) {
    static DIRS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    DIRS.get_or_init(|| (copy_of("vectors-cnu"), copy_of("vectors-c25")))
}

fuzz_target!(|data: &[u8]| {
    let (cnu, c25) = dirs();
    let dsp = data.windows(5).any(|w| w == b"\"dsp\"");
    let dir = if dsp { c25 } else { cnu };
    std::fs::write(dir.join("manifest.json"), data).expect("the manifest is writable");
    let _ = verify(dir);
});
