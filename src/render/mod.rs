//! Text renderers: what the library's results look like as Markdown.

pub mod studies;
