//! The pages of the commands whose result is one object: `train` (a line
//! of text, or the summary as one line of JSON), `experiment docs` and
//! `figures` (lines of text), `vectors` and `verify` (their summary as
//! JSON), `experiment table1` and the analog studies (their Markdown, their
//! JSON and, for Table I, its CSV). The other commands' pages are built
//! beside their tables ([`super::report`], [`super::pages`]).

use std::fmt::Debug;
use std::path::PathBuf;

use serde::Serialize;

use super::page::{Block, Data, Page, Records};
use crate::experiments::table1::Table1;
use crate::net::paper_training::TrainSummary;

/// `train`: the summary in one line of text (and where the model went),
/// or as one line of JSON.
pub fn trained(summary: TrainSummary, target_error: f64) -> Page {
    let mut s = format!(
        "{} patterns, {} epochs, max error {:.6}, rms error {:.6}, target {} {}, {:.2} s\n",
        summary.patterns,
        summary.epochs,
        summary.max_error,
        summary.rms_error,
        target_error,
        if summary.reached_target {
            "reached"
        } else {
            "NOT reached"
        },
        summary.seconds
    );
    if let Some(p) = &summary.model_path {
        s.push_str(&format!("model written to {}\n", p.display()));
    }
    Page::of(vec![Block::Text(s), Block::Data(Data::line(summary))])
}

/// Lines of text, as they are (`experiment docs`'s summary).
pub fn text(text: String) -> Page {
    Page::of(vec![Block::Text(text)])
}

/// The files written, one a line (`figures`).
pub fn files(files: &[PathBuf]) -> Page {
    text(files.iter().map(|f| format!("{}\n", f.display())).collect())
}

/// A result for programs only (`vectors`, `verify`): its JSON.
pub fn data<T: Serialize + Debug + Send + Sync + 'static>(value: T) -> Page {
    Page::of(vec![Block::Data(Data::pretty(value))])
}

/// A study (the analog array's): its Markdown as laid out by the study and
/// its JSON.
pub fn study<T: Serialize + Debug + Send + Sync + 'static>(markdown: String, value: T) -> Page {
    Page::of(vec![
        Block::Text(markdown),
        Block::Data(Data::pretty(value)),
    ])
}

/// `experiment table1`: the tables, the JSON object and one CSV line per
/// row, quantity and axis.
pub fn table1(t: Table1) -> Page {
    let (header, rows) = t.csv_records();
    Page::of(vec![
        Block::Text(t.to_markdown()),
        Block::Records(Records {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows,
        }),
        Block::Data(Data::pretty(t)),
    ])
}
