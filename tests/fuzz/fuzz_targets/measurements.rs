//! Measurement CSV readers: any bytes read from memory (no file) with the
//! streaming reader `predict` uses, the tolerant `parse_measurements` and
//! the strict `parse_csv` (what `read_measurements` and `read_csv` run on a
//! file's bytes), and the streaming reader of binary records
//! (`predict --input-format binary`), must give a value or an error, never
//! a panic.
#![no_main]
use anticipator::io::{LineCapped, MAX_CSV_LINE};
use anticipator::motion::binary::StreamFormat;
use anticipator::motion::measurements::{MeasurementStream, parse_csv, parse_measurements};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(stream) = MeasurementStream::new(LineCapped::new(data, MAX_CSV_LINE), "fuzz", 0.25) {
        for sample in stream {
            if sample.is_err() {
                break;
            }
        }
    }
    if let Ok(file) = parse_measurements(LineCapped::new(data, MAX_CSV_LINE), "fuzz", 0.25) {
        let _ = (file.len(), file.gaps(), file.restarts(), file.max_jitter());
    }
    let _ = parse_csv(LineCapped::new(data, MAX_CSV_LINE), "fuzz");
    if let Ok(stream) = MeasurementStream::with_format(data, "fuzz", 0.25, StreamFormat::Binary) {
        for sample in stream {
            if sample.is_err() {
                break;
            }
        }
    }
});
