//! The figure of `anticipator compare`: accuracy loss and error against the
//! clean path, each against latency per step, on log-log axes, with the
//! Pareto front ringed and the f64 references as vertical lines.

use crate::plot::{Figure, LineStyle, Panel, Series, colors};
use crate::studies::compare::{CompareRow, Comparison};

/// The two-panel figure of a comparison.
///
/// Left: accuracy loss against latency per step, one marker per chip
/// (the legend gives the parts used), the Pareto front ringed and joined
/// by a dashed staircase, the f64 references as vertical lines (they have
/// no latency model) and the latency budget as a dotted horizontal line.
/// Right: the error against the clean path on the same latency axis, to
/// show that the chips' loss is small beside the predictor's own error.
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
