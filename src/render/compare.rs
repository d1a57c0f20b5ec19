//! The comparison (`anticipator compare`) as a page (its table, JSON and
//! CSV records) and as figures (drawn by [`super::compare_figure`]).

use std::path::{Path, PathBuf};

use super::page::{Block, Data, Page, Records};
use super::table::{Align, Table, column};
use crate::Result;
use crate::plot::FigureFormat;
use crate::studies::compare::Comparison;
use crate::studies::decision::Candidate;

/// What the comparison's table measures, said above it on every page.
pub(super) const TABLE_NOTE: &str = "Accuracy loss: position RMS difference from the f64 network \
     predictor; error: from the clean path; both in % of the working range. A reference has no \
     latency model.";

/// What `compare` prints: the decision, the table (one number format per
/// column, a reference's latency `none`), the error at use, the plots
/// written; its JSON and its CSV records ([`records`]).
pub fn page(comparison: &Comparison) -> Page {
    let mut blocks = comparison.decision.as_ref().map_or(vec![], |d| {
        super::decision::blocks(d, &comparison.candidates)
    });
    // The saved page's order: after the decision, its own section.
    if comparison.decision.is_some() {
        blocks.push(Block::Heading(2, "Comparison".into()));
    }
    blocks.push(Block::Paragraph(format!(
        "Scenarios: {}. {}",
        comparison.scenarios.join(", "),
        TABLE_NOTE
    )));
    blocks.push(Block::Table(compare_table(comparison)));
    blocks.extend(super::latency_figure::compare_blocks(comparison));
    for f in &comparison.figures {
        blocks.push(Block::Paragraph(format!("Plot: `{}`", f.display())));
    }
    blocks.push(Block::Data(Data::pretty(comparison.clone())));
    blocks.push(Block::Records(records(comparison)));
    Page {
        title: Some("Comparison".into()),
        header: vec![],
        blocks,
    }
}

/// The comparison as Markdown ([`page`]).
pub fn markdown(comparison: &Comparison) -> String {
    super::write::markdown::page_text(&page(comparison))
}

/// The comparison as CSV ([`records`]).
pub fn csv(comparison: &Comparison) -> Result<String> {
    super::write::csv::text(&records(comparison))
}

/// The comparison's CSV records: the fields of
/// [`crate::studies::compare::CompareRow`], then the decision's columns
/// (what the page's candidate table shows: the error at use in mm and
/// degrees, worst latency, slack, power, the decision on the row), numbers
/// as Rust prints them, absent values as empty fields; no header line
/// when there is no row. An analog row's `accuracy_loss_pct` pools every
/// instance; `accuracy_loss_pct_mean` and `_p95` are the spread the page
/// shows.
pub fn records(comparison: &Comparison) -> Records {
    let o = |v: Option<String>| v.unwrap_or_default();
    let n = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    Records {
        header: if comparison.rows.is_empty() {
            vec![]
        } else {
            [
                "name",
                "chip_file",
                "parts",
                "accuracy_loss_pct",
                "error_vs_truth_pct",
                "latency_seconds",
                "pareto",
                "fits",
                "method",
                "row",
                "accuracy_loss_pct_mean",
                "accuracy_loss_pct_p95",
                "error_vs_truth_mm",
                "error_at_use_delay_seconds",
                "error_at_use_position_mm",
                "error_at_use_orientation_deg",
                "worst_latency_seconds",
                "slack_seconds",
                "power_typical_w",
                "power_max_w",
                "decision",
            ]
            .map(String::from)
            .to_vec()
        },
        rows: comparison
            .rows
            .iter()
            .map(|r| {
                let candidate = comparison.candidates.iter().find(|c| {
                    Some(&c.chip_file) == r.chip_file.as_ref()
                        && c.name == r.name
                        && c.method == r.method
                });
                let spread = r.instances.as_ref().map(|i| i.position_rms_pct);
                let u = &r.error_at_use;
                vec![
                    r.name.clone(),
                    o(r.chip_file.as_ref().map(|p| super::path::shown(p))),
                    r.parts.to_string(),
                    r.accuracy_loss_pct.to_string(),
                    r.error_vs_truth_pct.to_string(),
                    o(r.latency_seconds.map(|l| l.to_string())),
                    r.pareto.to_string(),
                    o(r.fits.map(|f| f.to_string())),
                    r.method.clone(),
                    row_kind(candidate, r.chip_file.is_some()),
                    n(spread.map(|s| s.mean)),
                    n(spread.map(|s| s.p95)),
                    n(r.position_rms_mm),
                    u.delay_seconds.to_string(),
                    // Empty without linear DOFs, as the candidate table.
                    n(r.position_rms_mm.map(|_| u.position_rms_mm)),
                    n(u.orientation_rms_deg),
                    n(candidate.map(|c| c.worst_latency_s)),
                    n(candidate.map(|c| c.slack_s)),
                    n(candidate.and_then(|c| c.power).map(|p| p.typical_w)),
                    n(candidate.and_then(|c| c.power).map(|p| p.max_w)),
                    match (&comparison.decision, candidate) {
                        (Some(d), Some(c)) => super::decision::verdict(d, c),
                        _ => String::new(),
                    },
                ]
            })
            .collect(),
    }
}

/// The `row` field of a CSV line: `network` or `program` for a candidate,
/// `reference` for an f64 row, `not run on a part` for a chip row that is
/// not a candidate (one without a latency model).
pub fn row_kind(candidate: Option<&Candidate>, on_a_part: bool) -> String {
    match candidate {
        Some(c) => c.row.describe().trim_end_matches(" row").to_string(),
        None if on_a_part => "not run on a part".to_string(),
        None => "reference".to_string(),
    }
}

impl Comparison {
    /// A Markdown table: [`markdown`].
    pub fn to_markdown(&self) -> String {
        markdown(self)
    }

    /// Draws the plot in both formats into `dir` (`compare.png`,
    /// `compare.svg`); returns the files.
    /// The figure is [`super::compare_figure::figure`].
    pub fn write_plots(&mut self, dir: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
        let figure = super::compare_figure::figure(self);
        let mut out = Vec::new();
        for format in [FigureFormat::Png, FigureFormat::Svg] {
            out.push(figure.save(&dir.join("compare"), format)?);
        }
        self.figures = out.clone();
        Ok(out)
    }
}

/// The comparison's table: one number format per column; a reference's
/// latency is `none` and it has no verdict.
pub fn compare_table(c: &Comparison) -> Table {
    let rows = &c.rows;
    let n = rows.len();
    let mut loss: Vec<Option<f64>> = rows.iter().map(|r| Some(r.accuracy_loss_pct)).collect();
    loss.extend(
        rows.iter()
            .map(|r| r.instances.as_ref().map(|i| i.position_rms_pct.mean)),
    );
    loss.extend(
        rows.iter()
            .map(|r| r.instances.as_ref().map(|i| i.position_rms_pct.p95)),
    );
    let loss = column(&loss);
    let truth = column(
        &rows
            .iter()
            .map(|r| Some(r.error_vs_truth_pct))
            .collect::<Vec<_>>(),
    );
    let latency = column(
        &rows
            .iter()
            .map(|r| r.latency_seconds.map(|l| l * 1e6))
            .collect::<Vec<_>>(),
    );
    Table::from_columns(vec![
        (
            "implementation".into(),
            Align::Left,
            rows.iter().map(|r| r.name.clone()).collect(),
        ),
        (
            "parts".into(),
            Align::Right,
            rows.iter().map(|r| r.parts.to_string()).collect(),
        ),
        (
            "accuracy loss %".into(),
            Align::Right,
            rows.iter()
                .enumerate()
                .map(|(i, r)| match &r.instances {
                    Some(s) => format!(
                        "mean {}, p95 {} ({} instances)",
                        loss[n + i],
                        loss[2 * n + i],
                        s.count
                    ),
                    None => loss[i].clone(),
                })
                .collect(),
        ),
        ("error vs truth %".into(), Align::Right, truth),
        (
            "latency us".into(),
            Align::Right,
            rows.iter()
                .zip(latency)
                .map(|(r, l)| {
                    if r.latency_seconds.is_some() {
                        l
                    } else {
                        "none".into()
                    }
                })
                .collect(),
        ),
        (
            "Pareto".into(),
            Align::Left,
            rows.iter()
                .map(|r| if r.pareto { "yes" } else { "" }.to_string())
                .collect(),
        ),
        (
            "fits budget".into(),
            Align::Left,
            rows.iter()
                .map(|r| {
                    r.fits
                        .map_or("", |f| if f { "yes" } else { "NO" })
                        .to_string()
                })
                .collect(),
        ),
    ])
    .explain_empty("fits budget", super::report::NO_LATENCY_MODEL)
}
