//! The figure of `anticipator sweep`: accuracy loss and latency against the
//! varied chip-file parameter.

use std::path::{Path, PathBuf};

use crate::Result;
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};
use crate::studies::sweep::Sweep;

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
    Figure::new(
        format!("Sweep of {} over {}", sweep.chip, sweep.parameter),
        panels,
        2,
        (1500, 600),
    )
    .save(path, format)
}
