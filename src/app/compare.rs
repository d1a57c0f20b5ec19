//! `anticipator compare`: every implementation's accuracy loss against its
//! latency per step, as one table and one plot, with the Pareto front marked
//! and the f64 network and the paper's cubic as reference points.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::Result;
use crate::harness::Report;
use crate::harness::pareto::pareto_front;
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};
use crate::studies::sweep::Sweep;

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
    /// The latency budget of the predictor: the shortest sampling period
    /// less the vision system's time (s), when a chip was run.
    pub latency_budget_seconds: Option<f64>,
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
        latency_budget_seconds: chips
            .iter()
            .map(|&i| {
                let b = &report.implementations[i].budget;
                b.period - b.vision_latency
            })
            .reduce(f64::min),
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

    /// Draws the plot in both formats into `dir` (`compare.png`,
    /// `compare.svg`); returns the files.
    ///
    /// Left: accuracy loss against latency per step, one marker per chip
    /// (the legend gives the parts used), the Pareto front ringed and joined
    /// by a dashed staircase, the f64 references as vertical lines (they have
    /// no latency model) and the latency budget as a dotted horizontal line.
    /// Right: the error against the clean path on the same latency axis, to
    /// show that the chips' loss is small beside the predictor's own error.
    pub fn write_plots(&mut self, dir: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
        let chips: Vec<&CompareRow> = self
            .rows
            .iter()
            .filter(|r| r.latency_seconds.is_some())
            .collect();
        let references: Vec<&CompareRow> = self
            .rows
            .iter()
            .filter(|r| r.latency_seconds.is_none())
            .collect();
        let us = |r: &CompareRow| r.latency_seconds.unwrap_or(0.0) * 1e6;
        let budget_us = self.latency_budget_seconds.map(|b| b * 1e6);
        let left = scatter_panel(
            "Accuracy loss against latency per step",
            "position RMS accuracy loss vs the f64 network (% of working range, log)",
            chips
                .iter()
                .map(|r| (r.accuracy_loss_pct, us(r), r.pareto))
                .collect(),
            &chips,
            references
                .iter()
                .map(|r| (r.name.as_str(), r.accuracy_loss_pct))
                .collect(),
            budget_us,
            true,
        );
        let right = scatter_panel(
            "Error against the clean path (the predictor's own error)",
            "position RMS error vs the true path (% of working range, log)",
            chips
                .iter()
                .map(|r| (r.error_vs_truth_pct, us(r), false))
                .collect(),
            &chips,
            references
                .iter()
                .map(|r| (r.name.as_str(), r.error_vs_truth_pct))
                .collect(),
            budget_us,
            false,
        );
        let figure = Figure::new(
            format!(
                "anticipator compare: {} scenario{}",
                self.scenarios.join(", "),
                if self.scenarios.len() == 1 { "" } else { "s" }
            ),
            vec![left, right],
            2,
            (1800, 760),
        );
        register_font_for_svg()?;
        let mut out = Vec::new();
        for format in [FigureFormat::Png, FigureFormat::Svg] {
            out.push(figure.save(&dir.join("compare"), format)?);
        }
        self.figures = out.clone();
        Ok(out)
    }
}

/// plotters measures text (legend boxes) even for SVG, with the registered
/// `sans-serif` face; `plot::Figure::save` registers it for PNG only, so an
/// SVG saved first in a process fails with `FontUnavailable`. Registering
/// the same embedded face here keeps the SVG path independent of that.
fn register_font_for_svg() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(crate::Error::Unsupported(
            "the embedded DejaVu Sans font does not parse".into(),
        ))
    }
}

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

/// Approximate plotting area of one panel of the compare figure (pixels),
/// to size markers drawn in data coordinates.
const PLOT_AREA: (f64, f64) = (780.0, 560.0);

/// A polygon of `n` points around `(x, y)` on log-log axes, `radius_px`
/// pixels across, given the decades each axis spans.
fn ring(x: f64, y: f64, radius_px: f64, decades: (f64, f64), n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            (
                x * 10f64.powf(radius_px * decades.0 / PLOT_AREA.0 * a.cos()),
                y * 10f64.powf(radius_px * decades.1 / PLOT_AREA.1 * a.sin()),
            )
        })
        .collect()
}

fn log_span(values: impl Iterator<Item = f64>) -> (f64, f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (1e-3, 1.0, 3.0);
    }
    // The plot module widens a log range by 1.5 each way.
    (lo, hi, (hi * 1.5 / (lo / 1.5)).log10())
}

/// One log-log panel: chips as filled markers (`(x, latency us, on front)`),
/// the front ringed and joined when `front` is set, references as vertical
/// lines, the latency budget as a horizontal line.
fn scatter_panel(
    title: &str,
    x_label: &str,
    points: Vec<(f64, f64, bool)>,
    chips: &[&CompareRow],
    references: Vec<(&str, f64)>,
    budget_us: Option<f64>,
    front: bool,
) -> Panel {
    // Zero (the network against itself) cannot sit on a log axis, and a
    // reference far below every chip (the exact cubic's error on clean data,
    // about 1e-14) would squash them: such values are drawn at the left
    // edge, a third of the smallest chip value, and their label says so.
    let smallest_chip = points
        .iter()
        .map(|p| p.0)
        .filter(|v| *v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let smallest = references
        .iter()
        .map(|r| r.1)
        .filter(|v| *v > 0.0)
        .fold(smallest_chip, f64::min);
    let floor = if smallest_chip.is_finite() {
        smallest.max(smallest_chip / 100.0) / 3.0
    } else if smallest.is_finite() {
        smallest / 3.0
    } else {
        1e-6
    };
    let at_floor = |v: f64| if v > floor { v } else { floor };
    let (y_lo, y_hi, _) = log_span(points.iter().map(|p| p.1).chain(budget_us));
    // Headroom above the data for the legend (upper right): the reference
    // lines reach up to it.
    let entries = (chips.len() + references.len() + 3) as f64;
    let legend_share = (entries * 14.5 + 10.0) / PLOT_AREA.1;
    let data_decades = (y_hi / y_lo).log10().max(0.5) + 2.0 * 1.5f64.log10();
    let top = y_lo / 1.5 * 10f64.powf(data_decades / (1.0 - legend_share).max(0.3)) / 1.5;
    let bottom = y_lo;
    let (_, _, x_decades) = log_span(
        points
            .iter()
            .map(|p| at_floor(p.0))
            .chain(references.iter().map(|r| at_floor(r.1))),
    );
    let y_decades = (top * 1.5 / (bottom / 1.5)).log10();
    let decades = (x_decades, y_decades);
    let mut series = Vec::new();
    for (k, (row, &(x, y, _))) in chips.iter().zip(&points).enumerate() {
        let x = at_floor(x);
        let mut paths = vec![vec![(x, y)]];
        // A filled disc about 8 px across, from rings of small dots.
        paths.push(ring(x, y, 2.5, decades, 8));
        paths.push(ring(x, y, 4.0, decades, 12));
        series.push(Series {
            label: format!(
                "{} ({} part{})",
                row.name,
                row.parts,
                if row.parts == 1 { "" } else { "s" }
            ),
            paths,
            style: LineStyle::Points,
            color: PALETTE[k % PALETTE.len()],
        });
    }
    if front {
        let mut members: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.2)
            .map(|p| (at_floor(p.0), p.1))
            .collect();
        members.sort_by(|a, b| a.0.total_cmp(&b.0));
        if !members.is_empty() {
            series.push(Series {
                label: "on the Pareto front (ringed)".into(),
                paths: members
                    .iter()
                    .map(|&(x, y)| ring(x, y, 9.0, decades, 24))
                    .collect(),
                style: LineStyle::Solid,
                color: colors::REAL,
            });
            // The front as a staircase: from each member, the latency holds
            // until the next (less accurate, faster) member.
            let mut stairs = vec![members[0]];
            for w in members.windows(2) {
                stairs.push((w[1].0, w[0].1));
                stairs.push(w[1]);
            }
            series.push(Series::line(
                "Pareto front",
                stairs,
                LineStyle::Dashed,
                colors::REAL,
            ));
        }
    }
    for (name, x) in references {
        let (style, color) = if name.contains("network") {
            (LineStyle::Solid, colors::NETWORK)
        } else if name.contains("paper") {
            (LineStyle::Dashed, colors::CUBIC)
        } else {
            (LineStyle::Dotted, colors::EXACT)
        };
        let label = if x > floor {
            format!("{name}: reference, no latency model")
        } else if x > 0.0 {
            format!("{name}: reference, {x:.1e} (drawn at the left edge)")
        } else {
            format!("{name}: reference, zero (drawn at the left edge)")
        };
        series.push(Series::line(
            label,
            vec![(at_floor(x), bottom), (at_floor(x), top)],
            style,
            color,
        ));
    }
    if let Some(b) = budget_us {
        let (x0, x1, _) = log_span(
            points
                .iter()
                .map(|p| at_floor(p.0))
                .chain(std::iter::once(floor)),
        );
        series.push(Series::line(
            format!(
                "latency budget: period - vision = {} ms",
                crate::plot::tick_label(b / 1e3)
            ),
            vec![(x0, b), (x1, b)],
            LineStyle::Dotted,
            (120, 120, 120),
        ));
    }
    Panel::chart(title, x_label, "latency per step (µs, log)", series)
        .with_log_x()
        .with_log_y()
}

pub use crate::studies::sweep::field_unit;

/// Draws a sweep: accuracy loss (log) and latency against the parameter,
/// with the accuracy budget, the latency budget and the cheapest setting
/// that meets both when they are known. Values that could not be run are
/// left out (the table says why).
pub fn write_sweep_plot(sweep: &Sweep, path: &Path, format: FigureFormat) -> Result<PathBuf> {
    let ok: Vec<_> = sweep.points.iter().filter(|p| p.error.is_none()).collect();
    let x_label = format!("{} ({})", sweep.parameter, field_unit(&sweep.parameter));
    let (a, z) = (
        ok.first().map_or(0.0, |p| p.value),
        ok.last().map_or(1.0, |p| p.value),
    );
    let positive = |v: f64| v.max(1e-9);
    let mut loss_series = vec![
        Series::line(
            "position RMS loss",
            ok.iter()
                .map(|p| (p.value, positive(p.position_rms_pct)))
                .collect(),
            LineStyle::Solid,
            colors::NETWORK,
        ),
        Series::line(
            "position max loss",
            ok.iter()
                .map(|p| (p.value, positive(p.position_max_pct)))
                .collect(),
            LineStyle::Dashed,
            (200, 120, 120),
        ),
        Series::line(
            "velocity RMS loss (as displacement per period)",
            ok.iter()
                .map(|p| (p.value, positive(p.velocity_rms_pct)))
                .collect(),
            LineStyle::Dotted,
            colors::CUBIC,
        ),
    ];
    let losses = || {
        ok.iter()
            .flat_map(|p| [p.position_rms_pct, p.position_max_pct, p.velocity_rms_pct])
            .map(positive)
    };
    let (lo, hi) = losses().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    if let Some(b) = sweep.budget_pct {
        loss_series.push(Series::line(
            format!("accuracy budget {b} %"),
            vec![(a, positive(b)), (z, positive(b))],
            LineStyle::Dashed,
            colors::REAL,
        ));
    }
    let mut latency_series = vec![Series::line(
        "latency per step",
        ok.iter()
            .map(|p| (p.value, p.latency_seconds * 1e6))
            .collect(),
        LineStyle::Solid,
        colors::EXACT,
    )];
    // The latency budget is drawn when it is near the latencies; far above
    // them it would flatten the curve, so the title gives it instead.
    let slowest = ok.iter().map(|p| p.latency_seconds).fold(0.0, f64::max);
    let mut latency_title = "Latency per step (cost model)".to_string();
    if let Some(b) = sweep.latency_budget_seconds {
        let budget_ms = crate::plot::tick_label(b * 1e3);
        if b <= 3.0 * slowest {
            latency_series.push(Series::line(
                format!("latency budget (period - vision) {budget_ms} ms"),
                vec![(a, b * 1e6), (z, b * 1e6)],
                LineStyle::Dashed,
                colors::REAL,
            ));
        } else {
            latency_title = format!(
                "Latency per step (budget {budget_ms} ms: {})",
                if ok.iter().all(|p| p.fits) {
                    "met at every value"
                } else {
                    "missed at some values"
                }
            );
        }
    }
    if let Some(v) = sweep.cheapest_within_budget {
        let (l0, l1) = if lo.is_finite() {
            let b = sweep.budget_pct.map_or(lo, positive);
            (lo.min(b), hi.max(b))
        } else {
            (1e-6, 1.0)
        };
        loss_series.push(Series::line(
            format!("cheapest within both budgets: {v}"),
            vec![(v, l0), (v, l1)],
            LineStyle::Dotted,
            (120, 0, 160),
        ));
    }
    let panels = vec![
        Panel::chart(
            "Accuracy loss vs the f64 network",
            x_label.clone(),
            "accuracy loss (% of working range, log)",
            loss_series,
        )
        .with_log_y(),
        Panel::chart(
            latency_title,
            x_label,
            "latency per step (µs)",
            latency_series,
        ),
    ];
    if format == FigureFormat::Svg {
        register_font_for_svg()?;
    }
    Figure::new(
        format!("Sweep of {} over {}", sweep.chip, sweep.parameter),
        panels,
        2,
        (1500, 600),
    )
    .save(path, format)
}
