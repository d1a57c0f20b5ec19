//! The JSON writer: the page's [`Data`](crate::render::page::Data) block,
//! serialised with its own field order, pretty or on one line as the block
//! says, and a final newline. The rest of the page is for people.

use super::{Writer, nothing_to_write};
use crate::render::page::Page;
use crate::{Error, Result};

/// The JSON writer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Json;

impl Writer for Json {
    fn write(&self, page: &Page) -> Result<String> {
        let data = page
            .data()
            .ok_or_else(|| nothing_to_write(page, "data", "JSON"))?;
        data.value
            .to_json(data.layout)
            .map(|s| s + "\n")
            .map_err(|e| Error::Unsupported(e.to_string()))
    }
}
