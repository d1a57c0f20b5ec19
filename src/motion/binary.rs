//! The binary record format of streaming `predict` (`--input-format
//! binary`, `--output-format binary`; docs/streaming.md): a short text
//! header, then fixed-width records of little-endian IEEE 754 doubles.
//!
//! ```text
//! anticipator-f64-le 1\n        the magic line: the format and its version
//! t,x,y,theta\n                 the column names, as a CSV header names them
//! record 0: 4 x 8 bytes         one f64 per column, little-endian, no padding
//! record 1: ...
//! ```
//!
//! Record `k` starts at byte `header + 8 * columns * k`. The input ends at a
//! record boundary; a truncated record, a wrong magic line, a header without
//! its column line or longer than [`MAX_HEADER`] bytes are refused with the
//! byte offset. The doubles are the bits of the CSV path's numbers: text
//! written by `predict` reads back to the same bits, so the two formats
//! carry the same values.

use std::io::Read;

use crate::{Error, Result};

/// The first line of a binary record stream, without its `\n`.
pub const MAGIC: &str = "anticipator-f64-le 1";

/// The longest header accepted (the magic line and the column line, with
/// their `\n`): 4 KiB.
pub const MAX_HEADER: usize = 4 << 10;

/// The most columns a record may have.
pub const MAX_COLUMNS: usize = 64;

/// How bytes of many records are read at once: 64 KiB.
const CHUNK: usize = 64 << 10;

/// The format of `predict`'s input or output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StreamFormat {
    /// CSV text (the default).
    #[default]
    Csv,
    /// The binary record format of this module.
    Binary,
}

/// The header of a binary stream with the columns `names`.
pub fn header(names: &[String]) -> Vec<u8> {
    let mut h = Vec::with_capacity(MAGIC.len() + 64);
    h.extend_from_slice(MAGIC.as_bytes());
    h.push(b'\n');
    h.extend_from_slice(names.join(",").as_bytes());
    h.push(b'\n');
    h
}

/// Appends one record (`values`, little-endian) to `out`.
pub fn push_record(out: &mut Vec<u8>, values: impl IntoIterator<Item = f64>) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Records of a binary stream, one at a time.
pub struct BinaryRecords<R> {
    source: String,
    input: R,
    buf: Box<[u8]>,
    pos: usize,
    end: usize,
    eof: bool,
    columns: usize,
    /// Byte offset of `buf[0]` in the input.
    offset: u64,
    record: u64,
}

fn refuse(source: &str, field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::invalid(source, field, message)
}

/// One `read` of `input` into `buf`, again when interrupted: the bytes
/// read, 0 at the end.
fn read_some(input: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match input.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            done => return done,
        }
    }
}

impl<R: Read> BinaryRecords<R> {
    /// Reads and checks the header of `input` (`source` names it in
    /// errors); returns the reader and the column names.
    pub fn new(mut input: R, source: &str) -> Result<(Self, Vec<String>)> {
        let io = |e: std::io::Error| refuse(source, "file", e.to_string());
        let mut buf = vec![0u8; CHUNK].into_boxed_slice();
        let mut end = 0;
        let mut eof = false;
        // Read until both header lines are in, or the cap, or the end.
        let newlines = |b: &[u8]| b.iter().filter(|&&c| c == b'\n').count();
        while newlines(&buf[..end.min(MAX_HEADER)]) < 2 && end < MAX_HEADER && !eof {
            let n = read_some(&mut input, &mut buf[end..]).map_err(io)?;
            if n == 0 {
                eof = true;
            }
            end += n;
        }
        let head = &buf[..end.min(MAX_HEADER)];
        let first = head.iter().position(|&c| c == b'\n');
        let magic_ok = first.is_some_and(|i| &head[..i] == MAGIC.as_bytes());
        if !magic_ok {
            let shown = &head[..first.unwrap_or(head.len()).min(48)];
            return Err(refuse(
                source,
                "header",
                format!(
                    "byte 0: the first line {:?} is not {MAGIC:?}: not the binary record format (docs/streaming.md)",
                    String::from_utf8_lossy(shown)
                ),
            ));
        }
        let names_from = first.unwrap_or(0) + 1;
        let Some(len) = head[names_from..].iter().position(|&c| c == b'\n') else {
            return Err(refuse(
                source,
                "header",
                format!(
                    "byte {names_from}: {}",
                    if end >= MAX_HEADER {
                        format!("no end to the column line within the {MAX_HEADER}-byte header cap")
                    } else {
                        "the input ends before the end of the column line".to_string()
                    }
                ),
            ));
        };
        let line = &head[names_from..names_from + len];
        let text = std::str::from_utf8(line).map_err(|e| {
            refuse(
                source,
                "header",
                format!(
                    "byte {}: the column line is not UTF-8",
                    names_from + e.valid_up_to()
                ),
            )
        })?;
        let names: Vec<String> = text.split(',').map(|s| s.trim().to_string()).collect();
        if names.len() > MAX_COLUMNS || names.iter().any(String::is_empty) {
            return Err(refuse(
                source,
                "header",
                format!(
                    "byte {names_from}: the column line {text:?} must name 1 to {MAX_COLUMNS} columns, none empty"
                ),
            ));
        }
        let pos = names_from + len + 1;
        Ok((
            BinaryRecords {
                source: source.to_string(),
                input,
                buf,
                pos,
                end,
                eof,
                columns: names.len(),
                offset: 0,
                record: 0,
            },
            names,
        ))
    }

    /// Columns of a record.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Reads the next record into `out[..columns]`; `false` at the end of
    /// the input (at a record boundary).
    pub fn next_record(&mut self, out: &mut [f64]) -> Result<bool> {
        let (first, rest) = out[..self.columns]
            .split_first_mut()
            .expect("a header has at least the t column");
        self.next_record_split(first, rest)
    }

    /// [`Self::next_record`] with the first column into `first` and the
    /// others into `rest[..columns - 1]`: a record decoded straight into
    /// its time and values.
    #[inline]
    pub fn next_record_split(&mut self, first: &mut f64, rest: &mut [f64]) -> Result<bool> {
        let width = 8 * self.columns;
        if self.end - self.pos < width && !self.refill(width)? {
            return Ok(false);
        }
        let bytes = &self.buf[self.pos..self.pos + width];
        let (head, tail) = bytes.split_at(8);
        *first = f64::from_le_bytes(head.try_into().expect("8 bytes"));
        for (v, b) in rest[..self.columns - 1]
            .iter_mut()
            .zip(tail.chunks_exact(8))
        {
            *v = f64::from_le_bytes(b.try_into().expect("8 bytes"));
        }
        self.pos += width;
        self.record += 1;
        Ok(true)
    }

    /// Moves the rest to the front and reads until a whole record of
    /// `width` bytes is in; `false` at a clean end.
    #[cold]
    fn refill(&mut self, width: usize) -> Result<bool> {
        let rest = self.end - self.pos;
        self.buf.copy_within(self.pos..self.end, 0);
        self.offset += self.pos as u64;
        self.pos = 0;
        self.end = rest;
        while self.end < width && !self.eof {
            let n = read_some(&mut self.input, &mut self.buf[self.end..])
                .map_err(|e| refuse(&self.source, "file", e.to_string()))?;
            if n == 0 {
                self.eof = true;
            }
            self.end += n;
        }
        if self.end == 0 {
            return Ok(false);
        }
        if self.end < width {
            return Err(refuse(
                &self.source,
                format!("record {}", self.record),
                format!(
                    "truncated at byte offset {}: the input ends {} bytes into a record of {width} ({} columns of 8 bytes)",
                    self.offset + self.end as u64,
                    self.end,
                    self.columns
                ),
            ));
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stream(names: &str, records: &[&[f64]]) -> Vec<u8> {
        let names: Vec<String> = names.split(',').map(str::to_string).collect();
        let mut v = header(&names);
        for r in records {
            push_record(&mut v, r.iter().copied());
        }
        v
    }

    fn read_all(bytes: &[u8]) -> Result<(Vec<String>, Vec<Vec<u64>>)> {
        let (mut r, names) = BinaryRecords::new(bytes, "in")?;
        let mut out = Vec::new();
        let mut row = [0.0; MAX_COLUMNS];
        while r.next_record(&mut row)? {
            out.push(row[..r.columns()].iter().map(|v| v.to_bits()).collect());
        }
        Ok((names, out))
    }

    #[test]
    fn records_read_back_bit_for_bit() {
        let values: &[&[f64]] = &[
            &[0.0, -0.0, 1.5, f64::MIN_POSITIVE],
            &[f64::NAN, f64::INFINITY, 5e-324, -1e308],
        ];
        let bytes = stream("t,x,y,theta", values);
        // The layout by hand: magic, names, then little-endian doubles.
        assert_eq!(&bytes[..21], b"anticipator-f64-le 1\n");
        assert_eq!(&bytes[21..33], b"t,x,y,theta\n");
        assert_eq!(&bytes[33 + 16..33 + 24], &[0, 0, 0, 0, 0, 0, 0xf8, 0x3f]);
        let (names, rows) = read_all(&bytes).unwrap();
        assert_eq!(names, ["t", "x", "y", "theta"]);
        let want: Vec<Vec<u64>> = values
            .iter()
            .map(|r| r.iter().map(|v| v.to_bits()).collect())
            .collect();
        assert_eq!(rows, want);
        // Across the 64 KiB reads, in pieces of 3 bytes.
        let many: Vec<Vec<f64>> = (0..5000)
            .map(|k| (0..4).map(|c| (k * 4 + c) as f64 * 0.1).collect())
            .collect();
        let refs: Vec<&[f64]> = many.iter().map(Vec::as_slice).collect();
        let bytes = stream("t,x,y,theta", &refs);
        struct Trickle<'a>(&'a [u8]);
        impl Read for Trickle<'_> {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                let n = buf.len().min(3).min(self.0.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let (mut r, _) = BinaryRecords::new(Trickle(&bytes), "in").unwrap();
        let mut row = [0.0; 4];
        for want in &many {
            assert!(r.next_record(&mut row).unwrap());
            assert_eq!(&row[..], &want[..]);
        }
        assert!(!r.next_record(&mut row).unwrap());
    }

    #[test]
    fn bad_headers_and_truncated_records_are_refused_with_the_offset() {
        let err = |b: &[u8]| read_all(b).unwrap_err().to_string();
        let e = err(b"t,x,y,theta\n0,1,2,3\n");
        assert!(
            e.contains("byte 0") && e.contains("not the binary record format"),
            "{e}"
        );
        let e = err(b"anticipator-f64-le 2\nt,x\n");
        assert!(e.contains("not the binary record format"), "{e}");
        let e = err(b"");
        assert!(e.contains("not the binary record format"), "{e}");
        let e = err(b"anticipator-f64-le 1\nt,x,y");
        assert!(e.contains("byte 21") && e.contains("ends before"), "{e}");
        let e = err(b"anticipator-f64-le 1\nt,,y\n");
        assert!(e.contains("none empty"), "{e}");
        let mut long = b"anticipator-f64-le 1\n".to_vec();
        long.extend(std::iter::repeat_n(b'x', 2 * MAX_HEADER));
        let e = err(&long);
        assert!(e.contains("4096-byte header cap"), "{e}");
        let mut bytes = stream("t,x", &[&[1.0, 2.0], &[3.0, 4.0]]);
        bytes.truncate(bytes.len() - 3);
        let e = err(&bytes);
        // Header 25 bytes, record 0 of 16, record 1 cut after 13.
        assert!(
            e.contains("record 1") && e.contains("byte offset 54"),
            "{e}"
        );
        assert!(e.contains("13 bytes into a record of 16"), "{e}");
        // The broken case: the same bytes whole are accepted.
        bytes.extend_from_slice(&[0, 0, 0]);
        assert_eq!(read_all(&bytes).unwrap().1.len(), 2);
    }
}
