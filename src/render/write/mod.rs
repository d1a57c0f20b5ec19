//! The writers of a [`Page`]: one module per [`Format`] ([`markdown`],
//! [`html`], [`json`], [`csv`]), each turning any page into its text, and
//! [`render`] / [`write_page`], which pick them. A new format is one module
//! here, one variant of [`Format`] (its name and its writer) and its value
//! of `--format` in the CLI (docs/architecture.md, "How to add an output
//! format").

pub mod csv;
pub mod html;
pub mod json;
pub mod markdown;

use std::path::{Path, PathBuf};

use super::page::{Block, Page};
use crate::{Error, Result};

/// A writer: the text of any page in one format.
pub trait Writer: Sync {
    /// The text of `page`; an error when the page holds nothing this format
    /// can write (a page without data has no JSON).
    fn write(&self, page: &Page) -> Result<String>;
}

/// An output format: one writer each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// Markdown tables, or plain lines where there is no table.
    #[default]
    Markdown,
    /// One self-contained HTML file.
    Html,
    /// The page's data as JSON.
    Json,
    /// The page's records as CSV.
    Csv,
}

impl Format {
    /// Every format, in the order a saved page's files are written.
    pub const ALL: [Format; 4] = [Format::Markdown, Format::Html, Format::Json, Format::Csv];

    /// Its name: the value `--format` takes and a saved page's extension.
    pub fn name(self) -> &'static str {
        match self {
            Format::Markdown => "md",
            Format::Html => "html",
            Format::Json => "json",
            Format::Csv => "csv",
        }
    }

    /// The format named `name` ([`Format::name`]).
    pub fn named(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Its writer.
    pub fn writer(self) -> &'static dyn Writer {
        match self {
            Format::Markdown => &markdown::Markdown,
            Format::Html => &html::Html,
            Format::Json => &json::Json,
            Format::Csv => &csv::Csv,
        }
    }
}

/// The text of `page` in `format`: what a command prints on standard
/// output. An empty page ([`Page::is_empty`]) is no text in every format; a
/// page with a malformed table ([`super::table::Table::check`]) is refused in every format.
pub fn render(page: &Page, format: Format) -> Result<String> {
    if page.is_empty() {
        return Ok(String::new());
    }
    fn check(blocks: &[Block]) -> Result<()> {
        for b in blocks {
            match b {
                Block::Table(t) => t.check()?,
                Block::Section { blocks, .. } => check(blocks)?,
                _ => {}
            }
        }
        Ok(())
    }
    check(&page.blocks)?;
    format.writer().write(page)
}

/// Writes `page` in every format into `dir`, as `NAME.md`, `NAME.html`,
/// `NAME.json`, `NAME.csv` ([`Format::ALL`]); returns the files.
pub fn write_page(dir: &Path, name: &str, page: &Page) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut out = vec![];
    for format in Format::ALL {
        let text = render(page, format)?;
        let p = dir.join(format!("{name}.{}", format.name()));
        crate::io::output::write_file(&p, text)?;
        out.push(p);
    }
    Ok(out)
}

/// The error of a page that holds nothing `format` writes.
fn nothing_to_write(page: &Page, what: &str, format: &str) -> Error {
    Error::Unsupported(format!(
        "{} has no {format} output (no {what} on the page)",
        page.title.as_deref().unwrap_or("this result")
    ))
}
