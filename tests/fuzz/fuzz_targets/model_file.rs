//! Model loader: any bytes parsed as a JSON and as a RON model file, then
//! turned into a network, must give a value or an error, never a panic.
#![no_main]
use anticipator::net::model_file::ModelFile;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for name in ["fuzz.json", "fuzz.ron"] {
        if let Ok(file) = ModelFile::parse(text, Path::new(name)) {
            let _ = file.network(name);
        }
    }
});
