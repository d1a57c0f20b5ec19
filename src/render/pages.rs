//! The saved pages of `compare --out`, `sweep --out` and `budget --out`:
//! each the metadata header ([`super::metadata`]) and the command's tables
//! and plots, their JSON (`"metadata"` and the command's own fields) and
//! CSV records: one page each, which [`write_page`] writes in every format
//! (`NAME.md`, a self-contained `NAME.html`, `NAME.json`, `NAME.csv`). And
//! the page `sweep` prints.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::metadata::Metadata;
use super::page::{Block, Data, Page, Records, sections};
use super::table::{Align, Table, column};
use super::write::write_page;
use crate::studies::compare::Comparison;
use crate::studies::sweep::Sweep;
use crate::{Error, Result};

/// `{"metadata": ..., ...value's fields}`: a saved page's JSON (its keys
/// in the order of a `serde_json` map).
pub fn with_metadata<T: Serialize>(metadata: &Metadata, value: &T) -> Result<serde_json::Value> {
    let err = |e: serde_json::Error| Error::Unsupported(e.to_string());
    let mut doc = serde_json::Map::new();
    doc.insert(
        "metadata".into(),
        serde_json::to_value(metadata).map_err(err)?,
    );
    let mut value = serde_json::to_value(value).map_err(err)?;
    super::path::shown_chip_files(&mut value);
    match value {
        serde_json::Value::Object(m) => doc.extend(m),
        other => {
            doc.insert("result".into(), other);
        }
    }
    Ok(serde_json::Value::Object(doc))
}

fn svg_block(path: &Path, title: &str) -> Result<Block> {
    let svg = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    Ok(Block::Svg {
        title: title.into(),
        svg,
        file: path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
    })
}

/// Writes the comparison's page (`compare.md`, `.html`, `.json`, `.csv`)
/// into `dir`, its plots already written there. Its front, what prints on
/// the first sheet: the decision with its candidate table and the compare
/// plot (without a decision, the comparison's table); the rest in
/// sections after a page break, the files read last.
pub fn write_compare(dir: &Path, metadata: &Metadata, c: &Comparison) -> Result<Vec<PathBuf>> {
    let table = vec![
        Block::Paragraph(super::compare::TABLE_NOTE.into()),
        Block::Table(super::compare::compare_table(c)),
    ];
    let mut rest = vec![];
    let mut front = match &c.decision {
        Some(d) => {
            rest.push(Block::Heading(2, "Comparison".into()));
            rest.extend(table);
            super::decision::blocks(d, &c.candidates)
        }
        None => table,
    };
    if let Some(svg) = c
        .figures
        .iter()
        .find(|f| f.extension().is_some_and(|e| e == "svg"))
    {
        front.push(svg_block(
            svg,
            "Accuracy loss against latency per step; the Pareto front marked",
        )?);
    }
    rest.extend(super::latency_figure::compare_blocks(c));
    front.extend(sections(rest));
    front.push(metadata.files_section());
    front.push(Block::Data(Data::pretty(with_metadata(metadata, c)?)));
    front.push(Block::Records(super::compare::records(c)));
    let page = Page {
        title: Some("anticipator compare".into()),
        header: metadata.header(),
        blocks: front,
    };
    write_page(dir, "compare", &page)
}

/// The sweep as a table: one number format per column, the parameter named
/// in the first column, a value that could not be built or run marked
/// `failed` (with the reason), not `NaN`.
pub fn sweep_table(s: &Sweep) -> Table {
    let p = &s.points;
    let ok = |f: &dyn Fn(&crate::studies::sweep::SweepPoint) -> f64| {
        column(
            &p.iter()
                .map(|x| Some(if x.error.is_some() { f64::NAN } else { f(x) }))
                .collect::<Vec<_>>(),
        )
    };
    let value = if p
        .iter()
        .all(|x| x.value.fract() == 0.0 && x.value.abs() < 1e7)
    {
        p.iter().map(|x| format!("{}", x.value)).collect()
    } else {
        column(&p.iter().map(|x| Some(x.value)).collect::<Vec<_>>())
    };
    Table::from_columns(vec![
        (s.parameter.clone(), Align::Right, value),
        (
            "loss pos RMS %".into(),
            Align::Right,
            ok(&|x| x.position_rms_pct),
        ),
        (
            "loss pos max %".into(),
            Align::Right,
            ok(&|x| x.position_max_pct),
        ),
        (
            "loss vel RMS %".into(),
            Align::Right,
            ok(&|x| x.velocity_rms_pct),
        ),
        (
            "latency us".into(),
            Align::Right,
            ok(&|x| x.latency_seconds * 1e6),
        ),
        (
            "parts".into(),
            Align::Right,
            p.iter()
                .map(|x| {
                    if x.error.is_some() {
                        "failed".into()
                    } else {
                        x.parts.to_string()
                    }
                })
                .collect(),
        ),
        (
            "overflows".into(),
            Align::Right,
            p.iter().map(|x| x.overflows.to_string()).collect(),
        ),
        (
            "clipped".into(),
            Align::Right,
            p.iter().map(|x| x.clipped.to_string()).collect(),
        ),
        (
            "fits".into(),
            Align::Left,
            p.iter()
                .map(|x| match (&x.error, x.fits) {
                    (Some(_), _) => "failed".into(),
                    (None, true) => "yes".into(),
                    (None, false) => "no".into(),
                })
                .collect(),
        ),
        (
            "note".into(),
            Align::Left,
            p.iter()
                .map(|x| x.error.clone().unwrap_or_default())
                .collect(),
        ),
    ])
}

/// The budget sentence of a sweep, if it has a budget.
fn sweep_budget_line(s: &Sweep) -> Option<String> {
    let b = s.budget_pct?;
    Some(format!(
        "Budget: position RMS loss at most {b} % of the working range, within the latency budget. \
         Cheapest setting ({} value) from which every more expensive value also meets it: {}.",
        if s.larger_is_cheaper {
            "largest"
        } else {
            "smallest"
        },
        s.cheapest_within_budget
            .map_or("none of the values meets it".to_string(), |v| format!(
                "`{} = {v}`",
                s.parameter
            ))
    ))
}

/// What `sweep` prints: the table and the budget sentence, the sweep's
/// JSON and its CSV ([`sweep_records`]).
pub fn sweep_page(s: &Sweep) -> Page {
    let mut page = Page::titled(
        format!("Sweep of {} over `{}`", s.chip, s.parameter),
        vec![],
    )
    .with(Block::Table(sweep_table(s)));
    if let Some(b) = sweep_budget_line(s) {
        page.blocks.push(Block::Paragraph(b));
    }
    page.with(Block::Data(Data::pretty(s.clone())))
        .with(Block::Records(sweep_records(s)))
}

/// The sweep as Markdown (what `sweep` prints).
pub fn sweep_markdown(s: &Sweep) -> String {
    super::write::markdown::page_text(&sweep_page(s))
}

/// The sweep's CSV records with the parameter's name as the first
/// column's heading; a failed value's numbers are empty and `error` says
/// why.
pub fn sweep_records(s: &Sweep) -> Records {
    let mut out = Records::new([
        s.parameter.as_str(),
        "position_rms_pct",
        "position_max_pct",
        "velocity_rms_pct",
        "acceleration_rms_pct",
        "latency_seconds",
        "parts",
        "overflows",
        "clipped",
        "fits",
        "error",
    ]);
    for p in &s.points {
        let f = |v: f64| {
            if p.error.is_some() {
                String::new()
            } else {
                v.to_string()
            }
        };
        out.rows.push(vec![
            p.value.to_string(),
            f(p.position_rms_pct),
            f(p.position_max_pct),
            f(p.velocity_rms_pct),
            f(p.acceleration_rms_pct),
            f(p.latency_seconds),
            p.parts.to_string(),
            p.overflows.to_string(),
            p.clipped.to_string(),
            if p.error.is_some() {
                String::new()
            } else {
                p.fits.to_string()
            },
            p.error.clone().unwrap_or_default(),
        ]);
    }
    out
}

/// Writes the sweep's page (`sweep-PARAM.md`, `.html`, `.json`, `.csv`)
/// into `dir`; `svg` is its plot, already written.
pub fn write_sweep(
    dir: &Path,
    metadata: &Metadata,
    s: &Sweep,
    svg: Option<&Path>,
) -> Result<Vec<PathBuf>> {
    let mut blocks = vec![
        Block::Heading(2, format!("{} over {}", s.chip, s.parameter)),
        Block::Table(sweep_table(s)),
    ];
    if let Some(b) = sweep_budget_line(s) {
        blocks.push(Block::Paragraph(b));
    }
    if let Some(p) = svg {
        blocks.push(svg_block(
            p,
            "Accuracy loss and latency against the parameter",
        )?);
    }
    blocks.push(metadata.files_section());
    blocks.push(Block::Data(Data::pretty(with_metadata(metadata, s)?)));
    blocks.push(Block::Records(sweep_records(s)));
    let page = Page {
        title: Some(format!("anticipator sweep of {}", s.parameter)),
        header: metadata.header(),
        blocks,
    };
    write_page(dir, &sweep_stem(s), &page)
}

/// `sweep-` and the swept field's leaf name (`sweep-weight_frac_bits`):
/// the stem of every file `sweep --out` writes.
pub fn sweep_stem(s: &Sweep) -> String {
    super::sweep_figure::file_stem(s)
}

/// Writes the budget's page (`budget.md`, `.html`, `.json`, `.csv`) into
/// `dir`: its front the decision with its candidate table, then, after a
/// page break, each part's budget in a section, the files read last.
pub fn write_budget(
    dir: &Path,
    metadata: &Metadata,
    page: &super::budget::BudgetPage,
) -> Result<Vec<PathBuf>> {
    let mut blocks = super::decision::blocks(&page.decision, &page.candidates);
    blocks.extend(sections(super::budget::budget_tables(&page.budgets)));
    blocks.push(metadata.files_section());
    blocks.push(Block::Data(Data::pretty(with_metadata(metadata, page)?)));
    blocks.push(Block::Records(super::budget::budget_records(&page.budgets)));
    let doc = Page {
        title: Some("anticipator budget".into()),
        header: metadata.header(),
        blocks,
    };
    write_page(dir, "budget", &doc)
}
