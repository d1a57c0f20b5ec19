//! The CSV tokenizer of the measurement readers: records of the CSV the
//! `csv` crate's reader accepts with its default settings (`,` between
//! fields, `"` quoting with `""` for a quote, `\r`, `\n` or `\r\n` ending a
//! record, empty lines skipped, a UTF-8 byte order mark skipped at the
//! start, every record as long as the first), split by hand.
//!
//! Why by hand: the crate builds its parser's transition table every time a
//! reader is made (38 us natively, most of the time of a short input, and
//! far more under a fuzzer's compare tracing), and its table-driven loop
//! was 16 % of streaming `predict` with the cubic. [`Records`] reads the
//! same records, with the same positions (byte, line, record index) and the
//! same error messages, and reads its input in the same 8 KiB requests, so
//! an error of the input itself (a line over [`crate::io::LineCapped`]'s
//! cap) shows up at the same row. Unit tests compare it with the crate's
//! reader record by record over generated inputs.

use std::fmt;
use std::io::Read;

/// How many bytes each read of the input asks for: the `csv` crate's
/// buffer, so that the input is read in the same pieces.
const CHUNK: usize = 8 << 10;

/// Where a record starts, as the `csv` crate counts: bytes consumed before
/// it (a byte order mark included), the line (1 plus the `\n` consumed
/// before it) and its index (the header is record 0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Position {
    /// Bytes consumed before the record.
    pub byte: u64,
    /// Its line: 1 plus every `\n` consumed before it.
    pub line: u64,
    /// Its index; the header is record 0.
    pub record: u64,
}

/// Why a record could not be read.
#[derive(Debug)]
pub enum RecordError {
    /// The input failed (a line past its cap, a read error).
    Io(std::io::Error),
    /// A record whose field count differs from the first record's.
    UnequalLengths {
        /// Where the record starts.
        pos: Position,
        /// The first record's field count.
        expected: usize,
        /// This record's.
        len: usize,
    },
}

impl RecordError {
    /// The field of the error: `file` for the input's own failure, else
    /// `row N` (the record's line).
    pub fn location(&self) -> String {
        match self {
            RecordError::Io(_) => "file".to_string(),
            RecordError::UnequalLengths { pos, .. } => format!("row {}", pos.line),
        }
    }
}

impl fmt::Display for RecordError {
    /// The `csv` crate's message for the same error, word for word.
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            RecordError::Io(e) => e.fmt(f),
            RecordError::UnequalLengths { pos, expected, len } => write!(
                f,
                "CSV error: record {} (line: {}, byte: {}): found record with {} fields, but the previous record has {} fields",
                pos.record, pos.line, pos.byte, len, expected
            ),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    StartRecord,
    StartField,
    InField,
    InQuoted,
    /// A quote inside a quoted field: a second quote, or the field's end.
    QuoteInQuoted,
}

/// Records of a CSV input, one at a time into one reused buffer (no
/// allocation per record once the buffers have grown to the longest).
pub struct Records<R> {
    input: R,
    buf: Box<[u8]>,
    pos: usize,
    end: usize,
    read_once: bool,
    eof: bool,
    done: bool,
    byte: u64,
    line: u64,
    record: u64,
    expected: Option<usize>,
    fields: Vec<u8>,
    ends: Vec<usize>,
    start: Position,
}

fn is_term(c: u8) -> bool {
    c == b'\r' || c == b'\n'
}

impl<R: Read> Records<R> {
    /// Records of `input`.
    pub fn new(input: R) -> Self {
        Records {
            input,
            buf: vec![0; CHUNK].into_boxed_slice(),
            pos: 0,
            end: 0,
            read_once: false,
            eof: false,
            done: false,
            byte: 0,
            line: 1,
            record: 0,
            expected: None,
            fields: Vec::with_capacity(256),
            ends: Vec::with_capacity(16),
            start: Position::default(),
        }
    }

    /// Where the current record starts.
    pub fn position(&self) -> Position {
        self.start
    }

    /// The current record's fields.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether the current record has no field (only before the first
    /// record and after the end).
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Field `i` of the current record.
    pub fn field(&self, i: usize) -> &[u8] {
        let from = if i == 0 { 0 } else { self.ends[i - 1] };
        &self.fields[from..self.ends[i]]
    }

    /// The fields of the current record, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u8]> {
        (0..self.ends.len()).map(|i| self.field(i))
    }

    /// Every field of the current record, one after the other.
    pub fn as_slice(&self) -> &[u8] {
        &self.fields
    }

    /// More input; `false` at its end.
    fn fill(&mut self) -> Result<bool, RecordError> {
        if self.eof {
            return Ok(false);
        }
        let n = match self.input.read(&mut self.buf) {
            Ok(n) => n,
            Err(e) => {
                self.done = true;
                return Err(RecordError::Io(e));
            }
        };
        let first = !self.read_once;
        self.read_once = true;
        self.pos = 0;
        self.end = n;
        if n == 0 {
            self.eof = true;
            return Ok(false);
        }
        if first && n >= 3 && self.buf[..3] == *b"\xef\xbb\xbf" {
            self.pos = 3;
            self.byte += 3;
            if n == 3 {
                // The crate's parser takes the empty rest of a first read
                // that held the mark alone for the end of the input.
                self.eof = true;
                return Ok(false);
            }
        }
        Ok(true)
    }

    fn complete(&mut self) -> Result<bool, RecordError> {
        self.record += 1;
        let len = self.ends.len();
        match self.expected {
            None => self.expected = Some(len),
            Some(expected) if expected != len => {
                return Err(RecordError::UnequalLengths {
                    pos: self.start,
                    expected,
                    len,
                });
            }
            Some(_) => {}
        }
        Ok(true)
    }

    /// Reads the next record; `false` at the end of the input.
    pub fn next_record(&mut self) -> Result<bool, RecordError> {
        self.fields.clear();
        self.ends.clear();
        if self.done {
            return Ok(false);
        }
        self.start = Position {
            byte: self.byte,
            line: self.line,
            record: self.record,
        };
        let mut state = State::StartRecord;
        loop {
            if self.pos == self.end && !self.fill()? {
                if state == State::StartRecord {
                    self.done = true;
                    return Ok(false);
                }
                self.ends.push(self.fields.len());
                return self.complete();
            }
            let chunk = &self.buf[self.pos..self.end];
            let mut i = 0;
            let mut record_done = false;
            while i < chunk.len() && !record_done {
                match state {
                    State::StartRecord => {
                        while i < chunk.len() && is_term(chunk[i]) {
                            self.line += (chunk[i] == b'\n') as u64;
                            i += 1;
                        }
                        if i < chunk.len() {
                            state = State::StartField;
                        }
                    }
                    State::StartField => {
                        let c = chunk[i];
                        if c == b'"' {
                            i += 1;
                            state = State::InQuoted;
                        } else if c == b',' {
                            i += 1;
                            self.ends.push(self.fields.len());
                        } else if is_term(c) {
                            i += 1;
                            self.line += (c == b'\n') as u64;
                            self.ends.push(self.fields.len());
                            record_done = true;
                        } else {
                            state = State::InField;
                        }
                    }
                    State::InField => {
                        let from = i;
                        while i < chunk.len() && !matches!(chunk[i], b',' | b'\r' | b'\n') {
                            i += 1;
                        }
                        self.fields.extend_from_slice(&chunk[from..i]);
                        if i < chunk.len() {
                            let c = chunk[i];
                            i += 1;
                            self.ends.push(self.fields.len());
                            if c == b',' {
                                state = State::StartField;
                            } else {
                                self.line += (c == b'\n') as u64;
                                record_done = true;
                            }
                        }
                    }
                    State::InQuoted => {
                        let from = i;
                        while i < chunk.len() && chunk[i] != b'"' {
                            self.line += (chunk[i] == b'\n') as u64;
                            i += 1;
                        }
                        self.fields.extend_from_slice(&chunk[from..i]);
                        if i < chunk.len() {
                            i += 1;
                            state = State::QuoteInQuoted;
                        }
                    }
                    State::QuoteInQuoted => {
                        let c = chunk[i];
                        if c == b'"' {
                            i += 1;
                            self.fields.push(b'"');
                            state = State::InQuoted;
                        } else if c == b',' {
                            i += 1;
                            self.ends.push(self.fields.len());
                            state = State::StartField;
                        } else if is_term(c) {
                            i += 1;
                            self.line += (c == b'\n') as u64;
                            self.ends.push(self.fields.len());
                            record_done = true;
                        } else {
                            // Text after the closing quote joins the field.
                            state = State::InField;
                        }
                    }
                }
            }
            self.pos += i;
            self.byte += i as u64;
            if record_done {
                return self.complete();
            }
        }
    }
}

/// A UTF-8 failure in field `field`, valid up to byte `valid_up_to` of it,
/// as the `csv` crate's message words it for a record at `pos`.
pub fn utf8_message(pos: Position, field: usize, valid_up_to: usize) -> String {
    format!(
        "CSV parse error: record {} (line {}, field: {field}, byte: {}): invalid utf-8: invalid UTF-8 in field {field} near byte index {valid_up_to}",
        pos.record, pos.line, pos.byte
    )
}

/// The fields of `fields` as text, as the `csv` crate's trimming text
/// reader gives them: ASCII white space trimmed, checked for UTF-8 (the
/// failing field and the valid bytes of it in the error, with
/// [`utf8_message`]), then Unicode white space trimmed. The error is
/// `(field, valid_up_to)`.
pub fn trimmed_text<'a>(
    fields: impl Iterator<Item = &'a [u8]>,
) -> Result<Vec<&'a str>, (usize, usize)> {
    let mut out = Vec::new();
    for (i, f) in fields.enumerate() {
        let s = std::str::from_utf8(f.trim_ascii()).map_err(|e| (i, e.valid_up_to()))?;
        out.push(s.trim());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A reader giving at most `step` bytes a read, to move the chunk
    /// boundaries around.
    struct Trickle<'a>(&'a [u8], usize);

    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = buf.len().min(self.1).min(self.0.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    type Outcome = Vec<Result<(Vec<Vec<u8>>, Position), String>>;

    /// Every record (or the first error) of the `csv` crate's byte reader.
    fn reference(input: impl Read) -> Outcome {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(input);
        let mut record = csv::ByteRecord::new();
        let mut out = Vec::new();
        loop {
            match reader.read_byte_record(&mut record) {
                Ok(true) => {
                    let p = record.position().unwrap();
                    out.push(Ok((
                        record.iter().map(<[u8]>::to_vec).collect(),
                        Position {
                            byte: p.byte(),
                            line: p.line(),
                            record: p.record(),
                        },
                    )))
                }
                Ok(false) => return out,
                Err(e) => {
                    let location = e
                        .position()
                        .map(|p| format!("row {}", p.line()))
                        .unwrap_or_else(|| "file".to_string());
                    out.push(Err(format!("{location}: {e}")));
                    return out;
                }
            }
        }
    }

    fn ours(input: impl Read) -> Outcome {
        let mut records = Records::new(input);
        let mut out = Vec::new();
        loop {
            match records.next_record() {
                Ok(true) => out.push(Ok((
                    records.iter().map(<[u8]>::to_vec).collect(),
                    records.position(),
                ))),
                Ok(false) => return out,
                Err(e) => {
                    out.push(Err(format!("{}: {e}", e.location())));
                    return out;
                }
            }
        }
    }

    /// A naive splitter (lines, then commas; no quoting, no position): the
    /// broken case, to show the generated inputs reach what it ignores.
    fn naive(input: &[u8]) -> Vec<Vec<Vec<u8>>> {
        input
            .split(|&c| c == b'\n' || c == b'\r')
            .filter(|l| !l.is_empty())
            .map(|l| l.split(|&c| c == b',').map(<[u8]>::to_vec).collect())
            .collect()
    }

    fn pick(rng: &mut rand::rngs::Xoshiro256PlusPlus, n: usize) -> usize {
        (rng.next_u64() % n as u64) as usize
    }

    fn generated(rng: &mut rand::rngs::Xoshiro256PlusPlus) -> Vec<u8> {
        const ALPHABET: &[&[u8]] = &[
            b",",
            b",",
            b"\"",
            b"\"",
            b"\r",
            b"\n",
            b"\r\n",
            b"1",
            b"2.5",
            b"-",
            b"e",
            b" ",
            b"\t",
            b"x",
            b"\xef\xbb\xbf",
            b"\xc3\xa9",
            b"\xff",
            b"\xc2\xa0",
        ];
        let len = pick(rng, 40);
        let mut v = Vec::new();
        if pick(rng, 10) == 0 {
            v.extend_from_slice(b"\xef\xbb\xbf");
        }
        for _ in 0..len {
            v.extend_from_slice(ALPHABET[pick(rng, ALPHABET.len())]);
        }
        v
    }

    #[test]
    fn records_equal_the_csv_crates_on_generated_inputs() {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(17);
        let mut naive_differs = 0;
        for _ in 0..30_000 {
            let input = generated(&mut rng);
            let want = reference(&input[..]);
            assert_eq!(
                ours(&input[..]),
                want,
                "{:?}",
                String::from_utf8_lossy(&input)
            );
            let step = 1 + pick(&mut rng, 7);
            assert_eq!(
                ours(Trickle(&input, step)),
                reference(Trickle(&input, step)),
                "{:?} in reads of {step}",
                String::from_utf8_lossy(&input)
            );
            let fields: Vec<Vec<Vec<u8>>> = want
                .iter()
                .filter_map(|r| r.as_ref().ok().map(|r| r.0.clone()))
                .collect();
            if want.iter().all(|r| r.is_ok()) && naive(&input) != fields {
                naive_differs += 1;
            }
        }
        assert!(naive_differs > 1000, "{naive_differs}");
    }

    #[test]
    fn records_equal_the_csv_crates_across_chunk_boundaries() {
        // Rows of several lengths, quoted fields spanning the 8 KiB reads.
        let mut input = b"t,x,y,theta\r\n".to_vec();
        let mut k = 0;
        while input.len() < 5 * CHUNK {
            let row = match k % 4 {
                0 => format!("{k},1.5,\"2\r\n\",3\n"),
                1 => format!("\"{k}\",\"a\"\"b\",x\"y,\r\n"),
                2 => format!("{k},,,\r\r\n\n"),
                _ => format!("  {k} , 0.25 ,\"\" ,-7\n"),
            };
            input.extend_from_slice(row.as_bytes());
            k += 1;
        }
        input.extend_from_slice(b"1,2,3");
        let want = reference(&input[..]);
        assert!(want.len() > 500 && want.last().unwrap().is_err());
        assert_eq!(ours(&input[..]), want);
        for step in [1, 7, 4096, 8191, 8193] {
            assert_eq!(
                ours(Trickle(&input, step)),
                reference(Trickle(&input, step))
            );
        }
    }

    #[test]
    fn a_failing_input_fails_at_the_same_record() {
        // A line past the cap, after 8 KiB of good rows: the crate's reader
        // sees the error at the read that holds the long line.
        let mut input = b"t,x\n".to_vec();
        while input.len() < 3 * CHUNK {
            input.extend_from_slice(b"1,2\n");
        }
        input.extend(std::iter::repeat_n(b'9', 200));
        input.extend_from_slice(b"\n1,2\n");
        let want = reference(crate::io::LineCapped::new(&input[..], 100));
        let got = ours(crate::io::LineCapped::new(&input[..], 100));
        assert!(
            want.last()
                .unwrap()
                .as_ref()
                .unwrap_err()
                .contains("100-byte cap")
        );
        assert_eq!(got, want);
    }

    #[test]
    fn trimmed_text_is_the_crates_trimming_text_record() {
        for fields in [
            &[&b" 1.5 "[..], b"\xc2\xa0 2 \t", b"\x0b3\x0b"][..],
            &[b"ok", b" \xff "],
            &[b"\xc3\xa9", b"a\xc3"],
        ] {
            let mut bytes = csv::ByteRecord::from(fields.to_vec());
            bytes.trim();
            let want = csv::StringRecord::from_byte_record(bytes)
                .map(|mut r| {
                    r.trim();
                    r.iter().map(str::to_string).collect::<Vec<_>>()
                })
                .map_err(|e| (e.utf8_error().field(), e.utf8_error().valid_up_to()));
            let got = trimmed_text(fields.iter().copied())
                .map(|v| v.into_iter().map(str::to_string).collect::<Vec<_>>());
            assert_eq!(got, want, "{fields:?}");
        }
    }
}
