//! `anticipator compare`: every implementation's accuracy loss against its
//! latency per step, as one table and one plot, with the Pareto front marked
//! and the f64 network and the paper's cubic as reference points.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::Result;
use crate::harness::pareto::pareto_front;
use crate::harness::{Report, sweep::Sweep};
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};

/// One row of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareRow {
    /// Implementation.
    pub name: String,
    /// Chip file.
    pub chip_file: Option<PathBuf>,
    /// Parts used.
    pub parts: usize,
    /// Position RMS accuracy loss against the f64 network, % of range.
    pub accuracy_loss_pct: f64,
    /// Position RMS error against the clean truth, % of range.
    pub error_vs_truth_pct: f64,
    /// Typical latency per step (s), if modelled.
    pub latency_seconds: Option<f64>,
    /// Whether no other implementation is both more accurate and faster.
    pub pareto: bool,
    /// Whether it meets the latency budget.
    pub fits: Option<bool>,
}

/// The comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Rows: references first, then the chips.
    pub rows: Vec<CompareRow>,
    /// Scenarios run.
    pub scenarios: Vec<String>,
    /// Figures written.
    pub figures: Vec<PathBuf>,
}

/// Builds the comparison from a harness report.
pub fn compare(report: &Report) -> Comparison {
    let chips: Vec<usize> = (0..report.implementations.len())
        .filter(|&i| report.implementations[i].latency.modelled)
        .collect();
    let points: Vec<(f64, f64)> = chips
        .iter()
        .map(|&i| {
            let r = &report.implementations[i];
            (r.accuracy_loss.position.rms_pct, r.latency.seconds)
        })
        .collect();
    let front: Vec<usize> = pareto_front(&points)
        .into_iter()
        .map(|k| chips[k])
        .collect();
    let rows = report
        .implementations
        .iter()
        .enumerate()
        .map(|(i, r)| CompareRow {
            name: r.name.clone(),
            chip_file: r.chip_file.clone(),
            parts: r.parts,
            accuracy_loss_pct: r.accuracy_loss.position.rms_pct,
            error_vs_truth_pct: r.error_vs_truth.position.rms_pct,
            latency_seconds: r.latency.modelled.then_some(r.latency.seconds),
            pareto: front.contains(&i),
            fits: r.latency.modelled.then_some(r.budget.fits),
        })
        .collect();
    Comparison {
        rows,
        scenarios: report.scenarios.clone(),
        figures: vec![],
    }
}

impl Comparison {
    /// A Markdown table.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "# Comparison\n\nScenarios: {}. Accuracy loss: position RMS difference from the f64 network predictor; error: from the clean path; both in % of the working range.\n\n| implementation | parts | accuracy loss % | error vs truth % | latency us | Pareto | fits budget |\n|---|---:|---:|---:|---:|---|---|\n",
            self.scenarios.join(", ")
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} | {} | {:.3e} | {:.4} | {} | {} | {} |",
                r.name,
                r.parts,
                r.accuracy_loss_pct,
                r.error_vs_truth_pct,
                r.latency_seconds
                    .map_or("- (reference)".into(), |l| format!("{:.2}", l * 1e6)),
                if r.pareto { "yes" } else { "" },
                r.fits.map_or("-", |f| if f { "yes" } else { "NO" })
            );
        }
        for f in &self.figures {
            let _ = writeln!(s, "\nPlot: `{}`", f.display());
        }
        s
    }

    /// Draws the plot in both formats into `dir`; returns the files.
    pub fn write_plots(&mut self, dir: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
        let palette = [
            (200, 30, 30),
            (0, 90, 200),
            (0, 140, 60),
            (150, 80, 0),
            (120, 0, 160),
            (0, 150, 150),
            (90, 90, 90),
            (220, 120, 0),
            (160, 0, 90),
            (60, 60, 200),
        ];
        let chips: Vec<&CompareRow> = self
            .rows
            .iter()
            .filter(|r| r.latency_seconds.is_some())
            .collect();
        // Log axes need positive values: a bit-exact chip sits at the floor.
        let floor = 1e-9;
        let loss_series: Vec<Series> = chips
            .iter()
            .enumerate()
            .map(|(k, r)| {
                Series::line(
                    format!(
                        "{} ({} part{})",
                        r.name,
                        r.parts,
                        if r.parts == 1 { "" } else { "s" }
                    ),
                    vec![(
                        r.accuracy_loss_pct.max(floor),
                        r.latency_seconds.unwrap_or(0.0) * 1e6,
                    )],
                    LineStyle::Points,
                    palette[k % palette.len()],
                )
            })
            .collect();
        let mut front: Vec<(f64, f64)> = chips
            .iter()
            .filter(|r| r.pareto)
            .map(|r| {
                (
                    r.accuracy_loss_pct.max(floor),
                    r.latency_seconds.unwrap_or(0.0) * 1e6,
                )
            })
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut series = loss_series.clone();
        if !front.is_empty() {
            series.push(Series::line(
                "Pareto front",
                front,
                LineStyle::Dashed,
                colors::REAL,
            ));
        }
        let latencies: Vec<f64> = chips
            .iter()
            .filter_map(|r| r.latency_seconds)
            .map(|l| l * 1e6)
            .collect();
        let (lo, hi) = latencies
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
        let mut truth_series: Vec<Series> = chips
            .iter()
            .enumerate()
            .map(|(k, r)| {
                Series::line(
                    r.name.clone(),
                    vec![(
                        r.error_vs_truth_pct.max(floor),
                        r.latency_seconds.unwrap_or(0.0) * 1e6,
                    )],
                    LineStyle::Points,
                    palette[k % palette.len()],
                )
            })
            .collect();
        if lo.is_finite() {
            for r in self.rows.iter().filter(|r| r.latency_seconds.is_none()) {
                let (style, color) = if r.name.contains("network") {
                    (LineStyle::Solid, colors::NETWORK)
                } else if r.name.contains("paper") {
                    (LineStyle::Dashed, colors::CUBIC)
                } else {
                    (LineStyle::Dotted, colors::EXACT)
                };
                let x = r.error_vs_truth_pct.max(floor);
                truth_series.push(Series::line(
                    format!("{} (reference)", r.name),
                    vec![(x, lo * 0.8), (x, hi * 1.25)],
                    style,
                    color,
                ));
            }
        }
        let panels = vec![
            Panel::chart(
                "Accuracy loss against latency (Pareto front dashed)",
                "position RMS loss vs f64 network (% of range)",
                "latency per step (us)",
                series,
            )
            .with_log_x()
            .with_log_y(),
            Panel::chart(
                "Error against the clean path, with the f64 references",
                "position RMS error vs truth (% of range)",
                "latency per step (us)",
                truth_series,
            )
            .with_log_x()
            .with_log_y(),
        ];
        let figure = Figure::new("anticipator compare", panels, 2, (1600, 700));
        let mut out = Vec::new();
        for format in [FigureFormat::Png, FigureFormat::Svg] {
            out.push(figure.save(&dir.join("compare"), format)?);
        }
        self.figures = out.clone();
        Ok(out)
    }
}

/// Draws a sweep: accuracy loss and latency against the parameter.
pub fn write_sweep_plot(sweep: &Sweep, path: &Path, format: FigureFormat) -> Result<PathBuf> {
    let ok: Vec<_> = sweep.points.iter().filter(|p| p.error.is_none()).collect();
    let loss: Vec<(f64, f64)> = ok
        .iter()
        .map(|p| (p.value, p.position_rms_pct.max(1e-9)))
        .collect();
    let latency: Vec<(f64, f64)> = ok
        .iter()
        .map(|p| (p.value, p.latency_seconds * 1e6))
        .collect();
    let mut loss_series = vec![Series::line(
        "position RMS loss",
        loss,
        LineStyle::Solid,
        colors::NETWORK,
    )];
    if let Some(b) = sweep.budget_pct {
        let (a, z) = (
            ok.first().map_or(0.0, |p| p.value),
            ok.last().map_or(1.0, |p| p.value),
        );
        loss_series.push(Series::line(
            format!("budget {b} %"),
            vec![(a, b), (z, b)],
            LineStyle::Dashed,
            colors::REAL,
        ));
    }
    let panels = vec![
        Panel::chart(
            format!("{}: accuracy loss", sweep.chip),
            sweep.parameter.clone(),
            "position RMS loss vs f64 (% of range)",
            loss_series,
        )
        .with_log_y(),
        Panel::chart(
            format!("{}: latency", sweep.chip),
            sweep.parameter.clone(),
            "latency per step (us)",
            vec![Series::line(
                "latency",
                latency,
                LineStyle::Solid,
                colors::CUBIC,
            )],
        ),
    ];
    Figure::new(
        format!("Sweep of {}", sweep.parameter),
        panels,
        2,
        (1400, 560),
    )
    .save(path, format)
}
