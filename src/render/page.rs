//! The document model: every command's output is one [`Page`], a title, a
//! metadata header and [`Block`]s (headings, paragraphs, lists, tables,
//! figures, preformatted text, and the page's data for programs: a JSON
//! [`Data`] block and a CSV [`Records`] block). The writers of
//! [`super::write`] turn any page into Markdown, HTML, JSON or CSV; nothing
//! here knows a format.

use std::fmt;
use std::sync::Arc;

use serde::Serialize;

use super::table::Table;

/// A page: what one command shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Page {
    /// The title (`# title` in Markdown, the `h1` and `title` in HTML), if any.
    pub title: Option<String>,
    /// The metadata header, `key: value`, in order.
    pub header: Vec<(String, String)>,
    /// The body.
    pub blocks: Vec<Block>,
}

impl Page {
    /// A page with `title` and `header` and no blocks.
    pub fn titled(title: impl Into<String>, header: Vec<(String, String)>) -> Page {
        Page {
            title: Some(title.into()),
            header,
            blocks: vec![],
        }
    }

    /// An untitled page of `blocks`.
    pub fn of(blocks: Vec<Block>) -> Page {
        Page {
            title: None,
            header: vec![],
            blocks,
        }
    }

    /// The page with `block` added at the end.
    pub fn with(mut self, block: Block) -> Page {
        self.blocks.push(block);
        self
    }

    /// Whether the page holds nothing at all (no title, header or block):
    /// every writer writes it as no text.
    pub fn is_empty(&self) -> bool {
        self.title.is_none() && self.header.is_empty() && self.blocks.is_empty()
    }

    /// The page's JSON data: its first [`Block::Data`].
    pub fn data(&self) -> Option<&Data> {
        self.blocks.iter().find_map(|b| match b {
            Block::Data(d) => Some(d),
            _ => None,
        })
    }

    /// The page's CSV records: its first [`Block::Records`].
    pub fn records(&self) -> Option<&Records> {
        self.blocks.iter().find_map(|b| match b {
            Block::Records(r) => Some(r),
            _ => None,
        })
    }
}

/// One block of a page.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 2 or more.
    Heading(u8, String),
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table for people (cells formatted).
    Table(Table),
    /// A plot: its title, the SVG text (inlined in HTML) and the file the
    /// Markdown links to.
    Svg {
        /// Caption.
        title: String,
        /// The SVG document.
        svg: String,
        /// File name of the plot beside the page.
        file: String,
    },
    /// A section after the page's front (what a reader needs first: the
    /// decision, the summary, the plot): its heading and blocks. Markdown
    /// writes it as a level-2 heading and its blocks; HTML as a folded
    /// `details` after a print page break, so the front prints on one sheet.
    Section {
        /// The heading.
        title: String,
        /// Its blocks (never [`Block::Data`] or [`Block::Records`], which
        /// stay at the page's top level).
        blocks: Vec<Block>,
    },
    /// Preformatted text, written as it is (lines ending in `\n`): the
    /// text of a result laid out by hand (Markdown or plain lines).
    Text(String),
    /// The page's result for programs, written by the JSON writer (and by
    /// no other).
    Data(Data),
    /// The page's rows for spreadsheets, written by the CSV writer (and by
    /// no other).
    Records(Records),
}

/// `blocks` grouped into [`Block::Section`]s: each level-2 heading starts
/// a section holding the blocks up to the next one; blocks before the
/// first heading, and the data and records blocks, stay as they are.
pub fn sections(blocks: Vec<Block>) -> Vec<Block> {
    let mut out = vec![];
    let mut tail = vec![];
    for b in blocks {
        match b {
            Block::Heading(2, title) => out.push(Block::Section {
                title,
                blocks: vec![],
            }),
            Block::Data(_) | Block::Records(_) => tail.push(b),
            b => match out.last_mut() {
                Some(Block::Section { blocks, .. }) => blocks.push(b),
                _ => out.push(b),
            },
        }
    }
    out.extend(tail);
    out
}

/// How the JSON writer lays out a [`Data`] block.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JsonLayout {
    /// Indented by two spaces, one member a line.
    #[default]
    Pretty,
    /// One line.
    Line,
}

/// A value any serde type can be, held behind the page (object safe: the
/// JSON writer serialises it when it writes the page, with the value's own
/// field order).
pub trait JsonValue: fmt::Debug + Send + Sync {
    /// The value as JSON, laid out as `layout` says (no final newline).
    fn to_json(&self, layout: JsonLayout) -> serde_json::Result<String>;
}

impl<T: Serialize + fmt::Debug + Send + Sync> JsonValue for T {
    fn to_json(&self, layout: JsonLayout) -> serde_json::Result<String> {
        match layout {
            JsonLayout::Pretty => serde_json::to_string_pretty(self),
            JsonLayout::Line => serde_json::to_string(self),
        }
    }
}

/// The JSON result of a page: a typed value and its layout.
#[derive(Clone, Debug)]
pub struct Data {
    /// The value.
    pub value: Arc<dyn JsonValue>,
    /// Its layout.
    pub layout: JsonLayout,
}

impl Data {
    /// `value`, pretty printed.
    pub fn pretty<T: Serialize + fmt::Debug + Send + Sync + 'static>(value: T) -> Data {
        Data {
            value: Arc::new(value),
            layout: JsonLayout::Pretty,
        }
    }

    /// `value` on one line.
    pub fn line<T: Serialize + fmt::Debug + Send + Sync + 'static>(value: T) -> Data {
        Data {
            value: Arc::new(value),
            layout: JsonLayout::Line,
        }
    }
}

impl PartialEq for Data {
    /// The same layout and the same JSON text.
    fn eq(&self, other: &Data) -> bool {
        self.layout == other.layout
            && self.value.to_json(JsonLayout::Line).ok()
                == other.value.to_json(JsonLayout::Line).ok()
    }
}

/// CSV rows: a header line (none when empty) and records of fields, each
/// record as long as the header.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Records {
    /// Column names; empty: no header line.
    pub header: Vec<String>,
    /// The records.
    pub rows: Vec<Vec<String>>,
}

impl Records {
    /// Records with these column names and no rows.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Records {
        Records {
            header: header.into_iter().map(Into::into).collect(),
            rows: vec![],
        }
    }
}
