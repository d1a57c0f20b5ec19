//! The row parser every non-uniform reader shares (the header checked
//! against the named DOF sets, CSV or binary records, one row at a time)
//! and the header and field errors of every reader.

use super::sampling::{ReadOptions, TimeUnit};
use crate::motion::binary::{BinaryRecords, StreamFormat};
use crate::motion::csv_rows::{RecordError, Records, trimmed_text};
use crate::predict::{Dof, DofSet};
use crate::{Error, Result};

/// The row parser of [`super::read_measurements`] and [`super::MeasurementStream`]: the
/// header checked against the named DOF sets, then one row at a time into
/// a reused record (no allocation per row), split by
/// [`crate::motion::csv_rows::Records`].
pub struct RowReader<R: std::io::Read> {
    source: String,
    /// The DOFs the header names, in column order.
    pub dofs: DofSet,
    input: Rows<R>,
    headers: Vec<String>,
    rows: usize,
    /// Refuse an empty DOF field (else read as NaN: a dropout).
    strict: bool,
    /// The unit of `t`.
    unit: TimeUnit,
}

/// Where a [`RowReader`]'s rows come from.
enum Rows<R> {
    Csv(Records<R>),
    Binary(BinaryRecords<R>),
}

impl<R: std::io::Read> RowReader<R> {
    /// The input's name, for messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Reads and checks the header of `input`; `source` names it in errors.
    pub fn new(input: R, source: &str) -> Result<Self> {
        let (records, headers) = records_with_t_header(input, source)?;
        let dofs = named_dofs(source, &headers)?;
        Ok(RowReader {
            source: source.to_string(),
            dofs,
            input: Rows::Csv(records),
            headers,
            rows: 0,
            strict: true,
            unit: TimeUnit::Seconds,
        })
    }

    /// [`RowReader::new`] of `input` in `format`: a binary record stream
    /// ([`crate::motion::binary`]) names its columns as a CSV header does.
    pub fn with_format(input: R, source: &str, format: StreamFormat) -> Result<Self> {
        if format == StreamFormat::Csv {
            return RowReader::new(input, source);
        }
        let (binary, headers) = BinaryRecords::new(input, source)?;
        check_t_header(source, &headers)?;
        let dofs = named_dofs(source, &headers)?;
        Ok(RowReader {
            source: source.to_string(),
            dofs,
            input: Rows::Binary(binary),
            headers,
            rows: 0,
            strict: true,
            unit: TimeUnit::Seconds,
        })
    }

    /// Reads the rows by `options`: `t` in its unit, converted to seconds;
    /// unless `strict`, an empty DOF field read as NaN (a dropout, which
    /// the reader skips). A new reader takes `t` in seconds and refuses an
    /// empty field.
    pub fn configure(&mut self, options: &ReadOptions) {
        self.strict = options.strict;
        self.unit = options.unit();
    }

    /// The next row: its time and its DOF values (the first
    /// `dofs.len()` of the array), or `None` at the end of the input.
    pub fn next_row(&mut self) -> Result<Option<(f64, [f64; 6])>> {
        let mut t = 0.0;
        let mut values = [0.0; 6];
        Ok(self.read_row(&mut t, &mut values)?.then_some((t, values)))
    }

    /// [`Self::next_row`] written in place: the time into `time`, the DOF
    /// values into `values[..dofs.len()]` (the rest untouched); `false` at
    /// the end of the input. A binary record is decoded straight into them.
    #[inline]
    pub fn read_row(&mut self, time: &mut f64, values: &mut [f64; 6]) -> Result<bool> {
        let records = match &mut self.input {
            Rows::Csv(records) => records,
            Rows::Binary(binary) => {
                if !binary.next_record_split(time, &mut values[..])? {
                    return Ok(false);
                }
                *time = self.unit.to_seconds(*time);
                self.rows += 1;
                return Ok(true);
            }
        };
        if !records
            .next_record()
            .map_err(|e| row_error(&self.source, records, &self.headers, e))?
        {
            return Ok(false);
        }
        self.rows += 1;
        let row = self.rows + 1;
        let rules = (self.strict, self.unit);
        if !records.as_slice().is_ascii() {
            let (t, v) = text_row(&self.source, records, &self.headers, row, rules)?;
            *time = t;
            let n = self.dofs.len();
            values[..n].copy_from_slice(&v[..n]);
            return Ok(true);
        }
        for (c, (field, name)) in records.iter().zip(&self.headers).enumerate() {
            let field = field.trim_ascii();
            let v = field_value(field, c, rules).ok_or_else(|| {
                not_a_number(&self.source, row, name, &String::from_utf8_lossy(field))
            })?;
            if c == 0 {
                *time = v;
            } else {
                values[c - 1] = v;
            }
        }
        Ok(true)
    }
}

/// A record that is not ASCII, read as the `csv` crate's trimming text
/// records read it: ASCII-trimmed, checked for UTF-8 (the same error, word
/// for word), trimmed of Unicode white space, each field by `str::parse`.
#[cold]
fn text_row<R: std::io::Read>(
    source: &str,
    records: &Records<R>,
    headers: &[String],
    row: usize,
    rules: (bool, TimeUnit),
) -> Result<(f64, [f64; 6])> {
    let fields = text_fields(source, records)?;
    let mut t = 0.0;
    let mut values = [0.0; 6];
    for (c, (field, name)) in fields.iter().zip(headers).enumerate() {
        let v: f64 = field_text_value(field, c, rules)
            .ok_or_else(|| not_a_number(source, row, name, field))?;
        if c == 0 {
            t = v;
        } else {
            values[c - 1] = v;
        }
    }
    Ok((t, values))
}

/// The value of the (trimmed) ASCII field `field` of column `c` (0 is
/// `t`) under `(strict, unit)`: `t` converted from `unit` to seconds in its
/// text ([`scaled_time`]), an empty DOF field NaN unless `strict` (a
/// dropout); `None` where the text is not a number.
#[inline]
fn field_value(field: &[u8], c: usize, (strict, unit): (bool, TimeUnit)) -> Option<f64> {
    if c == 0 && unit != TimeUnit::Seconds {
        return scaled_time(std::str::from_utf8(field).ok()?, unit);
    }
    if c > 0 && field.is_empty() && !strict {
        return Some(f64::NAN);
    }
    crate::motion::number::parse_f64(field)
}

/// [`field_value`] of a field read as text (`str::parse`).
fn field_text_value(field: &str, c: usize, (strict, unit): (bool, TimeUnit)) -> Option<f64> {
    if c == 0 && unit != TimeUnit::Seconds {
        return scaled_time(field, unit);
    }
    if c > 0 && field.is_empty() && !strict {
        return Some(f64::NAN);
    }
    field.parse().ok()
}

/// The time `text` (in `unit`) in seconds: the decimal text with its
/// exponent lowered by the unit's (`20.079` ms read as `20.079e-3`), so the
/// value is the double nearest the exact time in seconds, the one the same
/// time written in seconds reads as. `None` where `text` is not a number.
fn scaled_time(text: &str, unit: TimeUnit) -> Option<f64> {
    let v: f64 = text.parse().ok()?;
    if !v.is_finite() {
        return Some(v);
    }
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
        None => (text, 0),
    };
    format!("{mantissa}e{}", exponent - i64::from(unit.exponent()))
        .parse()
        .ok()
}

/// The DOF set whose columns follow `t` in `headers`: one to six distinct
/// names of x, y, z, theta, phi, psi, in any order; an unknown, repeated
/// or empty name is refused, naming the column.
fn named_dofs(source: &str, headers: &[String]) -> Result<DofSet> {
    const KNOWN: &str = "the columns after t are one to six distinct names of x, y, z, theta, phi, psi, in any order";
    let refuse = |what: String| {
        Error::invalid(
            source,
            "header",
            format!("{}: {what}; {KNOWN}", headers.join(",")),
        )
    };
    let mut dofs = Vec::with_capacity(headers.len());
    for (c, name) in headers.iter().enumerate().skip(1) {
        if name.is_empty() {
            return Err(refuse(if c + 1 == headers.len() {
                format!(
                    "the header ends with a comma: an empty {} field",
                    ordinal(c + 1)
                )
            } else {
                format!("the {} column has no name", ordinal(c + 1))
            }));
        }
        let Some(d) = Dof::ALL.into_iter().find(|d| d.name() == name) else {
            return Err(refuse(format!("unknown column {name:?}")));
        };
        if dofs.contains(&d) {
            return Err(refuse(format!("column {name:?} appears twice")));
        }
        dofs.push(d);
    }
    if dofs.is_empty() {
        return Err(refuse("no DOF column".to_string()));
    }
    DofSet::new(&dofs)
}

/// `1st`, `2nd`, `3rd`, `4th`, ... `11th`, `12th`, `13th`, `21st`.
pub(super) fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// The fields of the current record as the `csv` crate's trimming text
/// reader gives them (see [`crate::motion::csv_rows::trimmed_text`]); a UTF-8
/// failure names the record's line, in the crate's words.
fn text_fields<'a, R: std::io::Read>(
    source: &str,
    records: &'a Records<R>,
) -> Result<Vec<&'a str>> {
    trimmed_text(records.iter()).map_err(|(field, valid)| utf8_error(source, records, field, valid))
}

/// The error of field `field` of the current record of `records`, not
/// UTF-8 past byte `valid`: at the record's line, in the `csv` crate's
/// words ([`crate::motion::csv_rows::utf8_message`]).
#[cold]
fn utf8_error<R: std::io::Read>(
    source: &str,
    records: &Records<R>,
    field: usize,
    valid: usize,
) -> Error {
    let pos = records.position();
    Error::invalid(
        source,
        format!("row {}", pos.line),
        crate::motion::csv_rows::utf8_message(pos, field, valid),
    )
}

pub(super) fn header_error(source: &str, headers: &[String], expected: &str) -> Error {
    let names: Vec<&str> = headers.iter().skip(1).map(String::as_str).collect();
    let unknown: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !Dof::ALL.iter().any(|d| d.name() == *n))
        .collect();
    let detail = if unknown.is_empty() {
        "missing or misplaced columns".to_string()
    } else {
        format!("unknown column(s) {unknown:?}")
    };
    Error::invalid(
        source,
        "header",
        format!("{headers:?}: {detail}; expected {expected}"),
    )
}

/// What `header` made of the header, the times and the DOF values of a CSV
/// whose first column is `t`; the header is checked before any row is read.
/// Fields are trimmed, checked and parsed as the `csv` crate's trimming
/// text reader and `str::parse` take them.
pub(super) fn read_columns<T>(
    input: impl std::io::Read,
    source: &str,
    header: impl FnOnce(&[String]) -> Result<T>,
) -> Result<(T, Vec<f64>, Vec<Vec<f64>>)> {
    let (mut records, headers) = records_with_t_header(input, source)?;
    let checked = header(&headers)?;
    let mut times = Vec::new();
    let mut samples = Vec::new();
    let mut k = 0;
    while records
        .next_record()
        .map_err(|e| row_error(source, &records, &headers, e))?
    {
        let row = k + 2;
        k += 1;
        let fields = text_fields(source, &records)?;
        let mut values = Vec::with_capacity(headers.len());
        for (field, name) in fields.iter().zip(&headers) {
            let v: f64 = field
                .parse()
                .map_err(|_| not_a_number(source, row, name, field))?;
            values.push(v);
        }
        times.push(values[0]);
        samples.push(values[1..].to_vec());
    }
    Ok((checked, times, samples))
}

/// The records of `input` and its header (trimmed of Unicode white space,
/// as the `csv` crate trims a header; refused when it is not UTF-8, in the
/// crate's words), which must start with `t`: what every measurement reader
/// opens with.
fn records_with_t_header<R: std::io::Read>(
    input: R,
    source: &str,
) -> Result<(Records<R>, Vec<String>)> {
    let mut records = Records::new(input);
    records.next_record().map_err(|e| record_error(source, e))?;
    let mut headers = Vec::with_capacity(records.len());
    for (i, field) in records.iter().enumerate() {
        let text = std::str::from_utf8(field)
            .map_err(|e| utf8_error(source, &records, i, e.valid_up_to()))?;
        headers.push(text.trim().to_string());
    }
    check_t_header(source, &headers)?;
    Ok((records, headers))
}

/// Refuses a header whose first column is not `t` (an empty header names
/// `""`): what every measurement reader, CSV or binary, requires.
fn check_t_header(source: &str, headers: &[String]) -> Result<()> {
    let first = headers.first().map(String::as_str);
    if first == Some("t") {
        return Ok(());
    }
    Err(Error::invalid(
        source,
        "header",
        format!("{:?}: the first column must be t", first.unwrap_or("")),
    ))
}

/// The error of a field that does not parse as a number: row `row` (1 is
/// the header), column `name`, the field's text quoted.
#[cold]
fn not_a_number(source: &str, row: usize, name: &str, field: &str) -> Error {
    Error::invalid(
        source,
        format!("row {row}, column {name}"),
        format!("{field:?} is not a number"),
    )
}

fn record_error(source: &str, e: RecordError) -> Error {
    Error::invalid(source, e.location(), e.to_string())
}

/// The error of a data row `records` could not read: a row with more or
/// fewer fields than the header says in our words (`line 7 ends with a
/// comma: an empty 5th field`, `line 7 has 3 fields, the header names 4
/// (t,x,y,theta)`), any other as [`record_error`].
#[cold]
fn row_error<R: std::io::Read>(
    source: &str,
    records: &Records<R>,
    headers: &[String],
    e: RecordError,
) -> Error {
    let RecordError::UnequalLengths { pos, expected, len } = e else {
        return record_error(source, e);
    };
    let line = pos.line;
    let message = if len == expected + 1 && records.field(len - 1).trim_ascii().is_empty() {
        format!(
            "line {line} ends with a comma: an empty {} field (the header names {expected}: {})",
            ordinal(len),
            headers.join(",")
        )
    } else {
        format!(
            "line {line} has {len} fields, the header names {expected} ({})",
            headers.join(",")
        )
    };
    Error::invalid(source, format!("row {line}"), message)
}
