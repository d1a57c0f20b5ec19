//! Scenario files: any bytes written to a `.ron` file and read with
//! `Scenario::load` must give a value or an error, never a panic.
#![no_main]
use anticipator::motion::scenario::Scenario;
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

fn path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        std::env::temp_dir().join(format!("anticipator-fuzz-{}.ron", std::process::id()))
    })
}

fuzz_target!(|data: &[u8]| {
    let path = path();
    std::fs::write(path, data).expect("the temporary file is writable");
    let _ = Scenario::load(path);
});
