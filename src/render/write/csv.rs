//! The CSV writer: the page's [`Records`] block, its header line (when it
//! has one) and one line per record, quoted where a field needs it. The
//! rest of the page is for people.

use super::{Writer, nothing_to_write};
use crate::render::page::{Page, Records};
use crate::{Error, Result};

/// The CSV writer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Csv;

impl Writer for Csv {
    fn write(&self, page: &Page) -> Result<String> {
        let records = page
            .records()
            .ok_or_else(|| nothing_to_write(page, "records", "CSV"))?;
        text(records)
    }
}

/// The records as CSV; a record whose length is not the header's is
/// refused, naming it.
pub fn text(records: &Records) -> Result<String> {
    let err = |e: csv::Error| Error::Unsupported(format!("CSV: {e}"));
    let width = records.header.len();
    let mut w = csv::Writer::from_writer(vec![]);
    if width > 0 {
        w.write_record(&records.header).map_err(err)?;
    }
    for (i, r) in records.rows.iter().enumerate() {
        if width > 0 && r.len() != width {
            return Err(Error::Unsupported(format!(
                "CSV: record {} has {} fields, the header {width}",
                i + 1,
                r.len()
            )));
        }
        w.write_record(r).map_err(err)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::Unsupported(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| Error::Unsupported(e.to_string()))
}
