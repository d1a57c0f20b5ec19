//! The paper's experiments: `experiment table1`, `experiment docs` and
//! `figures`.

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::{Outcome, Progress};
use crate::experiments::table1::Table1Config;
use crate::plot::FigureFormat;

/// `experiment table1`: Table I of the paper.
#[derive(Clone, Debug)]
pub struct Table1(pub Table1Config);

impl Command for Table1 {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        progress.begin("table 1", None);
        let table = crate::experiments::table1::table1(&self.0);
        progress.end();
        Ok(Outcome::ok(crate::render::output::table1(table?)))
    }
}

/// `experiment docs`: regenerate the reproduction document.
#[derive(Clone, Debug)]
pub struct Docs {
    /// The docs directory.
    pub dir: PathBuf,
}

impl Command for Docs {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        progress.begin("regenerating docs", None);
        let done = crate::experiments::docs::regenerate(&self.dir);
        progress.end();
        Ok(Outcome::ok(crate::render::output::text(
            done?.summary(&self.dir),
        )))
    }
}

/// `figures`: Figures 5-10 of the paper.
#[derive(Clone, Debug)]
pub struct Figures {
    /// Directory to write to.
    pub out: PathBuf,
    /// PNG or SVG.
    pub format: FigureFormat,
}

impl Command for Figures {
    fn run(self, _: &dyn Progress) -> Result<Outcome> {
        let figures = crate::experiments::write_figures(&self.out, self.format)?;
        // Last: the list of what this run wrote (crate::io::output); the
        // output stays the figures, one a line, as scripts read it.
        crate::io::output::write_listing(&self.out, &figures)?;
        Ok(Outcome::ok(crate::render::output::files(&figures)))
    }
}
