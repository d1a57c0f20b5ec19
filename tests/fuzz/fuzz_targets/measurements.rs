//! Measurement CSV readers: any bytes written to a file and read with the
//! tolerant `read_measurements` and the strict `read_csv` must give a value
//! or an error, never a panic.
#![no_main]
use anticipator::motion::measurements::{read_csv, read_measurements};
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

fn path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        std::env::temp_dir().join(format!("anticipator-fuzz-{}.csv", std::process::id()))
    })
}

fuzz_target!(|data: &[u8]| {
    let path = path();
    std::fs::write(path, data).expect("the temporary file is writable");
    if let Ok(file) = read_measurements(path, 0.25) {
        let _ = (file.len(), file.gaps(), file.restarts(), file.max_jitter());
    }
    let _ = read_csv(path);
});
