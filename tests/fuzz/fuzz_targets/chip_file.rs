//! Chip-file loader: any bytes through `ChipFile::parse` and `validate` must
//! give a value or an error, never a panic, an abort or unbounded memory.
#![no_main]
use anticipator::hardware::chip_file::ChipFile;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(chip) = ChipFile::parse(text, Path::new("fuzz.ron")) {
        let _ = chip.validate("fuzz.ron");
    }
});
