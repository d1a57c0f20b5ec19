//! The figure of `anticipator compare`: accuracy loss and error against the
//! clean path, each against latency per step, on log-log axes, with the
//! Pareto front ringed and the f64 references as vertical lines. Written as
//! PNG or SVG ([`write`]), or returned as SVG text ([`svg`]) for a
//! self-contained HTML report.

use std::path::{Path, PathBuf};

use crate::Result;
use crate::plot::{Figure, FigureFormat, Legend, LineStyle, Panel, PointLabel, Series, colors};
use crate::studies::compare::{CompareRow, Comparison};

/// The two-panel figure of a comparison.
///
/// Left: accuracy loss against latency per step, one disc per chip
/// labelled with the chip's name, the Pareto front ringed and joined by a
/// dashed staircase, the f64 references as vertical lines (they have no
/// latency model) and the latency budget as a dotted horizontal line.
/// Right: the error against the clean path on the same latency axis, to
/// show that the chips' loss is small beside the predictor's own error.
/// One legend, at the right of the right panel, off the data; the latency
/// axis spans the chips' latencies (and the budget when it lies within a
/// decade of them; farther up, the legend gives it instead).
pub fn figure(comparison: &Comparison) -> Figure {
    let chips: Vec<&CompareRow> = comparison
        .rows
        .iter()
        .filter(|r| r.latency_seconds.is_some())
        .collect();
    let references: Vec<&CompareRow> = comparison
        .rows
        .iter()
        .filter(|r| r.latency_seconds.is_none())
        .collect();
    let us = |r: &CompareRow| r.latency_seconds.unwrap_or(0.0) * 1e6;
    let budget_us = comparison.latency_budget_seconds.map(|b| b * 1e6);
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
    )
    .with_legend(Legend::Hidden);
    let right = scatter_panel(
        "Error against the clean path (the predictor's own error)",
        "position RMS error vs the true path (% of working range, log)",
        chips
            .iter()
            .map(|r| (r.error_vs_truth_pct, us(r), r.pareto))
            .collect(),
        &chips,
        references
            .iter()
            .map(|r| (r.name.as_str(), r.error_vs_truth_pct))
            .collect(),
        budget_us,
        false,
    )
    .with_legend(Legend::Outside);
    Figure::new(
        format!(
            "anticipator compare: {} scenario{}",
            comparison.scenarios.join(", "),
            if comparison.scenarios.len() == 1 {
                ""
            } else {
                "s"
            }
        ),
        vec![left, right],
        2,
        (1800, 760),
    )
}

/// Writes the figure of `comparison` to `path` (extension replaced by the
/// format's); returns the path written.
pub fn write(comparison: &Comparison, path: &Path, format: FigureFormat) -> Result<PathBuf> {
    figure(comparison).save(path, format)
}

/// The figure of `comparison` as SVG text (one `<svg>` element, text as
/// `<text>`), to inline in HTML.
pub fn svg(comparison: &Comparison) -> Result<String> {
    figure(comparison).to_svg()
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

/// Legend text of the Pareto front's staircase.
const FRONT_LABEL: &str = "Pareto front (staircase, left panel)";

/// The text beside a chip's point: its name and how many parts it uses.
pub fn point_label(row: &CompareRow) -> String {
    format!(
        "{}, {} part{}",
        row.name,
        row.parts,
        if row.parts == 1 { "" } else { "s" }
    )
}

/// The positive finite range of `values` (`None` when there is none).
fn positive_span(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    lo.is_finite().then_some((lo, hi))
}

/// One log-log panel: chips as labelled discs (`(x, latency us, on
/// front)`), the front ringed (and joined when `front` is set), references
/// as vertical lines across the latency range, the latency budget as a
/// horizontal line.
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
    // The latency axis: the chips' latencies, and the budget when it is
    // within a decade of them.
    let (lat_lo, lat_hi) = positive_span(points.iter().map(|p| p.1)).unwrap_or((1.0, 1e3));
    let budget_shown = budget_us.filter(|b| *b > 0.0 && *b <= 10.0 * lat_hi && *b >= lat_lo / 10.0);
    let (lat_lo, lat_hi) =
        budget_shown.map_or((lat_lo, lat_hi), |b| (lat_lo.min(b), lat_hi.max(b)));
    // The plot module widens a log range by 1.5 each way: the reference
    // lines run from edge to edge.
    let (bottom, top) = (lat_lo / 1.4, lat_hi * 1.4);
    let mut series = Vec::new();
    let mut labels = Vec::new();
    for (k, (row, &(x, y, _))) in chips.iter().zip(&points).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let at = (at_floor(x), y);
        // The point's label names the chip and its parts, so the chips
        // need no legend entries.
        series.push(Series {
            label: String::new(),
            paths: vec![vec![at]],
            style: LineStyle::Discs,
            color,
        });
        labels.push(PointLabel {
            at,
            text: point_label(row),
            color,
        });
    }
    let mut members: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.2)
        .map(|p| (at_floor(p.0), p.1))
        .collect();
    members.sort_by(|a, b| a.0.total_cmp(&b.0));
    if !members.is_empty() {
        series.push(Series::line(
            "on the Pareto front (loss, latency)",
            members.clone(),
            LineStyle::Rings,
            colors::REAL,
        ));
        if front {
            // The front as a staircase: from each member, the latency holds
            // until the next (less accurate, faster) member.
            let mut stairs = vec![members[0]];
            for w in members.windows(2) {
                stairs.push((w[1].0, w[0].1));
                stairs.push(w[1]);
            }
            series.push(Series::line(
                FRONT_LABEL,
                stairs,
                LineStyle::Dashed,
                colors::REAL,
            ));
        } else {
            // The legend is drawn beside this panel: name the left panel's
            // staircase too.
            series.push(Series {
                label: FRONT_LABEL.into(),
                paths: vec![],
                style: LineStyle::Dashed,
                color: colors::REAL,
            });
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
            format!("{name}: no latency model")
        } else if x > 0.0 {
            format!("{name} = {x:.1e}, at the left edge")
        } else {
            format!("{name} = 0, at the left edge")
        };
        series.push(Series::line(
            label,
            vec![(at_floor(x), bottom), (at_floor(x), top)],
            style,
            color,
        ));
    }
    if let Some(b) = budget_us {
        let ms = crate::plot::tick_label(b / 1e3);
        if budget_shown.is_some() {
            let (x0, x1) = positive_span(
                points
                    .iter()
                    .map(|p| at_floor(p.0))
                    .chain(std::iter::once(floor)),
            )
            .unwrap_or((floor, 1.0));
            series.push(Series::line(
                format!("latency budget (period - vision) {ms} ms"),
                vec![(x0, b), (x1, b)],
                LineStyle::Dotted,
                (120, 120, 120),
            ));
        } else {
            series.push(Series {
                label: format!("latency budget {ms} ms: off the latency axis"),
                paths: vec![],
                style: LineStyle::Dotted,
                color: (120, 120, 120),
            });
        }
    }
    Panel::chart(title, x_label, "latency per step (µs, log)", series)
        .with_log_x()
        .with_log_y()
        .with_point_labels(labels)
}
