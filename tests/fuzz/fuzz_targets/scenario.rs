//! Scenario files: any bytes parsed from memory with `Scenario::parse`
//! (what `Scenario::load` runs on a file's text) must give a value or an
//! error, never a panic.
#![no_main]
use anticipator::motion::scenario::Scenario;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = Scenario::parse(text, Path::new("fuzz.ron"));
});
