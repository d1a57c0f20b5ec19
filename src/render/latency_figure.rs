//! The error at the instant the answer is used, against the delay before
//! it is used (the vision system's latency plus the implementation's worst
//! step): its figure (`latency.png`/`.svg`, written by `compare --out` and
//! callable by any command with a [`Report`]) and its Markdown table.
//!
//! The answer for the sample at `t0` is used at the first sampling instant
//! at or after `t0 + L_v + L_c` (docs/real-data.md), so the error is a
//! staircase in the delay: every part whose delay falls between two
//! sampling instants predicts as far ahead and shares the step; a part
//! slow enough to cross one pays a whole period more of prediction.

use std::path::{Path, PathBuf};

use super::page::Block;
use super::table::{Align, Table, column};
use super::write::markdown::blocks as blocks_markdown;
use crate::Result;
use crate::harness::{ErrorAtUse, ImplementationReport, Report};
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};
use crate::predict::HostOperations;
use crate::studies::compare::{CompareRow, Comparison};

const PALETTE: [(u8, u8, u8); 10] = [
    (200, 30, 30),
    (0, 90, 200),
    (0, 140, 60),
    (170, 90, 0),
    (120, 0, 160),
    (0, 150, 150),
    (90, 90, 90),
    (220, 120, 0),
    (160, 0, 90),
    (60, 60, 200),
];

/// The delay before a row's answer is used: vision latency plus its worst
/// step (none for the f64 references and the host's classical predictors).
pub fn delay_of(report: &Report, r: &ImplementationReport) -> f64 {
    report.vision_latency
        + if r.latency.modelled {
            r.latency.worst_seconds
        } else {
            0.0
        }
}

/// The figure: one marker per row at (delay in ms, error at use in mm);
/// the sampling instants the answers wait for as dotted vertical lines.
pub fn figure(report: &Report) -> Figure {
    let rows = &report.implementations;
    let period = rows
        .iter()
        .map(|r| r.budget.period)
        .fold(f64::INFINITY, f64::min);
    let mut series = Vec::new();
    let top = rows
        .iter()
        .map(|r| r.error_at_use.position_rms_mm)
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.1;
    let right = rows
        .iter()
        .map(|r| delay_of(report, r).max(r.error_at_use.delay_seconds))
        .fold(0.0, f64::max);
    if period.is_finite() && period > 0.0 {
        let mut k = 1;
        let mut lines = Vec::new();
        while (k as f64) * period <= right * (1.0 + 1e-9) && k <= 100 {
            let x = k as f64 * period * 1e3;
            lines.push(vec![(x, 0.0), (x, top)]);
            k += 1;
        }
        series.push(Series {
            label: format!(
                "sampling instants (T = {} ms): an answer is used at the next one",
                crate::plot::tick_label(period * 1e3)
            ),
            paths: lines,
            style: LineStyle::Dotted,
            color: colors::MEASURED,
        });
    }
    for (k, r) in rows.iter().enumerate() {
        let x = delay_of(report, r) * 1e3;
        let y = r.error_at_use.position_rms_mm;
        let origin = if r.latency.modelled {
            format!("{} part{}", r.parts, if r.parts == 1 { "" } else { "s" })
        } else {
            "no latency of its own".to_string()
        };
        series.push(Series {
            label: format!(
                "{} [{}], {origin}: {:.1} mm at {} ms",
                r.name,
                r.method,
                y,
                crate::plot::tick_label(r.error_at_use.delay_seconds * 1e3)
            ),
            paths: vec![vec![(x, y)], vec![(x, y * 1.004)], vec![(x, y * 0.996)]],
            style: LineStyle::Points,
            color: PALETTE[k % PALETTE.len()],
        });
    }
    let title = match &report.input {
        Some(i) => format!("Error at use on {}", i.file),
        None => format!("Error at use on {}", report.scenarios.join(", ")),
    };
    let panel = Panel::chart(
        title,
        format!(
            "delay before use: vision {} ms + the part's worst step (ms)",
            crate::plot::tick_label(report.vision_latency * 1e3)
        ),
        "position RMS error at use (mm)",
        series,
    );
    Figure::new(
        "anticipator: the error at the time the answer is used",
        vec![panel],
        1,
        (1400, 900),
    )
}

/// Writes `latency.png` and `latency.svg` into `dir`; returns the paths.
pub fn write(report: &Report, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    let f = figure(report);
    let mut out = Vec::new();
    for format in [FigureFormat::Png, FigureFormat::Svg] {
        out.push(f.save(&dir.join("latency"), format)?);
    }
    Ok(out)
}

/// The sections of a report on the error in mm, against the next
/// measurement (a measured file) and at use, with the host's operation
/// counts of the f64 rows, as page blocks (one number format per column).
pub fn blocks(report: &Report) -> Vec<Block> {
    let mut out = Vec::new();
    if let Some(i) = &report.input {
        out.push(Block::Heading(2, "Measured input".into()));
        out.push(Block::Paragraph(format!(
            "`{}`: {} samples of {} ({}), period {:.6} s, {} gap(s), {} dropout row(s) skipped, {} restart(s); working range {:.1}. \
             Rho {} (position {:.3}, velocity {:.3}, acceleration {:.3} for the first DOF). \
             Conditioned inputs outside the network's training domain: {}.",
            i.file,
            i.samples,
            i.dofs,
            i.object,
            i.period,
            i.gaps,
            i.dropouts,
            i.restarts,
            i.working_range,
            i.rho_choice,
            i.rho.0[0].position,
            i.rho.0[0].velocity,
            i.rho.0[0].acceleration,
            i.out_of_domain
                .iter()
                .map(|d| format!("{} {:.2} %", d.dof, 100.0 * d.fraction))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    out.push(Block::Heading(2, "Error in mm and at use".into()));
    out.push(Block::Paragraph(format!(
        "{} The error at use is the prediction for the first sampling instant at or after \
         vision latency + the part's worst step, against the truth then (docs/real-data.md). Host operations: multiplications, \
         additions, divisions, sigmoids per step, counted from the formulas (not timed).",
        if report.input.is_some() {
            "Error against the next measurement, RMS over every scored step and every position DOF."
        } else {
            "Error against the clean path one step ahead, RMS over every step, linear DOFs in mm, angles in degrees."
        }
    )));
    let rows = &report.implementations;
    let text = |f: &dyn Fn(&ImplementationReport) -> String| rows.iter().map(f).collect::<Vec<_>>();
    let numbers = |f: &dyn Fn(&ImplementationReport) -> Option<f64>| {
        column(&rows.iter().map(f).collect::<Vec<_>>())
    };
    out.push(Block::Table(Table::from_columns(
        vec![
            (
                "implementation".into(),
                Align::Left,
                text(&|r| r.name.clone()),
            ),
            (
                "method".into(),
                Align::Left,
                text(&|r| r.method.to_string()),
            ),
            (
                "error pos RMS mm".into(),
                Align::Right,
                numbers(&|r| match &r.error_vs_next {
                    Some(e) => Some(e.position_rms_mm),
                    None => r.position_rms_mm,
                }),
            ),
            (
                "error pos RMS %".into(),
                Align::Right,
                numbers(&|r| match &r.error_vs_next {
                    Some(e) => Some(e.position_rms_pct),
                    None => Some(r.error_vs_truth.position.rms_pct),
                }),
            ),
            (
                "orient RMS deg".into(),
                Align::Right,
                numbers(&|r| r.orientation_rms_deg),
            ),
            (
                "steps".into(),
                Align::Right,
                text(&|r| {
                    r.error_vs_next
                        .as_ref()
                        .map_or("-".into(), |e| e.steps.to_string())
                }),
            ),
        ]
        .into_iter()
        .chain(at_use_columns(
            &rows.iter().map(|r| r.error_at_use).collect::<Vec<_>>(),
            &rows.iter().map(|r| r.host_operations).collect::<Vec<_>>(),
        ))
        .collect(),
    )));
    out
}

/// The same sections in Markdown.
pub fn markdown(report: &Report) -> String {
    blocks_markdown(&blocks(report))
}

/// The comparison's error at use, per row: the predictor, the error in mm,
/// the delay, the error at use and the host's operation counts.
pub fn compare_blocks(c: &Comparison) -> Vec<Block> {
    let rows = &c.rows;
    let text = |f: &dyn Fn(&CompareRow) -> String| rows.iter().map(f).collect::<Vec<_>>();
    let numbers =
        |f: &dyn Fn(&CompareRow) -> Option<f64>| column(&rows.iter().map(f).collect::<Vec<_>>());
    vec![
        Block::Heading(2, "Error at use".into()),
        Block::Paragraph(
            "The prediction for the first sampling instant at or after vision latency + the worst step, \
             against the clean path then (docs/real-data.md). Host operations per step are counted from \
             the formulas, not timed."
                .into(),
        ),
        Block::Table(Table::from_columns(vec![
            ("implementation".into(), Align::Left, text(&|r| r.name.clone())),
            ("method".into(), Align::Left, text(&|r| r.method.to_string())),
            ("error pos RMS mm".into(), Align::Right, numbers(&|r| r.position_rms_mm)),
        ]
        .into_iter()
        .chain(at_use_columns(
            &rows.iter().map(|r| r.error_at_use).collect::<Vec<_>>(),
            &rows.iter().map(|r| r.host_operations).collect::<Vec<_>>(),
        ))
        .collect())),
    ]
}

/// The columns both tables share: the delay before the answer is used, the
/// error then (mm and %), and the host's operations per step.
fn at_use_columns(
    at_use: &[ErrorAtUse],
    ops: &[Option<HostOperations>],
) -> Vec<(String, Align, Vec<String>)> {
    let numbers = |f: &dyn Fn(&ErrorAtUse) -> f64| {
        column(&at_use.iter().map(|e| Some(f(e))).collect::<Vec<_>>())
    };
    vec![
        (
            "delay ms".into(),
            Align::Right,
            numbers(&|e| e.delay_seconds * 1e3),
        ),
        (
            "at use mm".into(),
            Align::Right,
            numbers(&|e| e.position_rms_mm),
        ),
        (
            "at use %".into(),
            Align::Right,
            numbers(&|e| e.position_rms_pct),
        ),
    ]
    .into_iter()
    // The angles at use in their own unit, never pooled with the mm.
    .chain(
        at_use
            .iter()
            .any(|e| e.orientation_rms_deg.is_some())
            .then(|| {
                (
                    "at use deg".into(),
                    Align::Right,
                    column(
                        &at_use
                            .iter()
                            .map(|e| e.orientation_rms_deg)
                            .collect::<Vec<_>>(),
                    ),
                )
            }),
    )
    .chain([(
        "host ops".into(),
        Align::Left,
        ops.iter()
            .map(|o| {
                o.map_or("-".into(), |o| {
                    format!(
                        "{} x, {} +, {} /, {} sigmoid",
                        o.multiplies, o.additions, o.divisions, o.activations
                    )
                })
            })
            .collect(),
    )])
    .collect()
}
