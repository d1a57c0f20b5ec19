//! The figure of `anticipator sweep`: accuracy loss and latency against the
//! varied chip-file parameter, and the file name that carries the
//! parameter ([`file_stem`]).

use std::path::{Path, PathBuf};

use crate::Result;
use crate::plot::{Figure, FigureFormat, LineStyle, Panel, Series, colors};
use crate::studies::sweep::{Sweep, SweepPoint};

pub use crate::studies::sweep::field_unit;

/// The file stem of a sweep's figure: `sweep-` and the parameter's last
/// path segment (`digital.weight_frac_bits` -> `sweep-weight_frac_bits`),
/// characters other than letters, digits, `_` and `-` replaced by `_`.
pub fn file_stem(sweep: &Sweep) -> String {
    let last = sweep
        .parameter
        .rsplit('.')
        .find(|s| !s.is_empty())
        .unwrap_or("parameter");
    let clean: String = last
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("sweep-{clean}")
}

/// Label of the markers of values that could not be built or run.
pub const FAILED_LABEL: &str = "could not be built or run (see the table)";

/// Draws a sweep: accuracy loss (log) and latency against the parameter,
/// each point marked, with the accuracy budget, the latency budget and the cheapest setting that meets both when they are known.
/// Values that could not be run are marked with crosses at the bottom of
/// both panels, never drawn as numbers.
pub fn write_sweep_plot(sweep: &Sweep, path: &Path, format: FigureFormat) -> Result<PathBuf> {
    figure(sweep).save(path, format)
}

fn finite(p: &SweepPoint) -> bool {
    p.error.is_none()
        && [
            p.position_rms_pct,
            p.position_max_pct,
            p.velocity_rms_pct,
            p.latency_seconds,
        ]
        .iter()
        .all(|v| v.is_finite())
}

/// The figure [`write_sweep_plot`] draws.
pub fn figure(sweep: &Sweep) -> Figure {
    let ok: Vec<&SweepPoint> = sweep.points.iter().filter(|p| finite(p)).collect();
    let failed: Vec<f64> = sweep
        .points
        .iter()
        .filter(|p| !finite(p))
        .map(|p| p.value)
        .collect();
    let x_label = format!("{} ({})", sweep.parameter, field_unit(&sweep.parameter));
    let values = || sweep.points.iter().map(|p| p.value);
    let (a, z) = (
        values().fold(f64::INFINITY, f64::min),
        values().fold(f64::NEG_INFINITY, f64::max),
    );
    let (a, z) = if a.is_finite() { (a, z) } else { (0.0, 1.0) };
    let positive = |v: f64| v.max(1e-9);
    let curve = |f: fn(&SweepPoint) -> f64| -> Vec<(f64, f64)> {
        ok.iter().map(|p| (p.value, positive(f(p)))).collect()
    };
    let markers = |points: Vec<(f64, f64)>, color| Series {
        label: String::new(),
        paths: vec![points],
        style: LineStyle::Points,
        color,
    };
    let mut loss_series = vec![
        Series::line(
            "position RMS loss",
            curve(|p| p.position_rms_pct),
            LineStyle::SolidPoints,
            colors::NETWORK,
        ),
        Series::line(
            "position max loss",
            curve(|p| p.position_max_pct),
            LineStyle::Dashed,
            (200, 120, 120),
        ),
        markers(curve(|p| p.position_max_pct), (200, 120, 120)),
        Series::line(
            "velocity RMS loss (as displacement per period)",
            curve(|p| p.velocity_rms_pct),
            LineStyle::Dotted,
            colors::CUBIC,
        ),
        markers(curve(|p| p.velocity_rms_pct), colors::CUBIC),
    ];
    let losses = || {
        ok.iter()
            .flat_map(|p| [p.position_rms_pct, p.position_max_pct, p.velocity_rms_pct])
            .map(positive)
    };
    let (lo, hi) = losses().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    let (l0, l1) = if lo.is_finite() {
        let b = sweep.budget_pct.map_or(lo, positive);
        (lo.min(b), hi.max(b))
    } else {
        (1e-6, 1.0)
    };
    if let Some(b) = sweep.budget_pct {
        loss_series.push(Series::line(
            format!("accuracy budget {b} %"),
            vec![(a, positive(b)), (z, positive(b))],
            LineStyle::Dashed,
            colors::REAL,
        ));
    }
    let fastest = ok
        .iter()
        .map(|p| p.latency_seconds)
        .fold(f64::INFINITY, f64::min);
    let mut latency_series = vec![Series::line(
        "latency per step",
        ok.iter()
            .map(|p| (p.value, p.latency_seconds * 1e6))
            .collect(),
        LineStyle::SolidPoints,
        colors::EXACT,
    )];
    if let Some(b) = sweep.latency_budget_seconds {
        let budget_ms = crate::plot::tick_label(b * 1e3);
        latency_series.push(Series::line(
            format!(
                "latency budget (period - vision) {budget_ms} ms: {}",
                if ok.iter().all(|p| p.fits) {
                    "met at every value"
                } else {
                    "missed at some values"
                }
            ),
            vec![(a, b * 1e6), (z, b * 1e6)],
            LineStyle::Dashed,
            colors::REAL,
        ));
    }
    if let Some(v) = sweep.cheapest_within_budget {
        loss_series.push(Series::line(
            format!("cheapest within both budgets: {v}"),
            vec![(v, l0), (v, l1)],
            LineStyle::Dotted,
            (120, 0, 160),
        ));
    }
    if !failed.is_empty() {
        loss_series.push(Series::line(
            FAILED_LABEL,
            failed.iter().map(|&v| (v, l0)).collect(),
            LineStyle::Crosses,
            (120, 120, 120),
        ));
        let bottom = if fastest.is_finite() {
            fastest * 1e6
        } else {
            0.0
        };
        latency_series.push(Series::line(
            FAILED_LABEL,
            failed.iter().map(|&v| (v, bottom)).collect(),
            LineStyle::Crosses,
            (120, 120, 120),
        ));
    }
    let latency = latency_panel(
        &ok,
        sweep.latency_budget_seconds,
        x_label.clone(),
        latency_series,
    );
    let panels = vec![
        Panel::chart(
            "Accuracy loss vs the f64 network",
            x_label,
            "accuracy loss (% of working range, log)",
            loss_series,
        )
        .with_log_y(),
        latency,
    ];
    Figure::new(
        format!("Sweep of {} over {}", sweep.chip, sweep.parameter),
        panels,
        2,
        (1200, 600),
    )
}

/// The latency panel. The axis reaches the budget, so the margin to it
/// reads off the plot; when the budget (or the latencies) span more than a
/// factor 20 the axis is logarithmic, so a 129 us line is not flattened to
/// zero under a 20,000 us budget.
fn latency_panel(
    ok: &[&SweepPoint],
    budget_seconds: Option<f64>,
    x_label: String,
    series: Vec<Series>,
) -> Panel {
    let (lat_lo, lat_hi) = ok
        .iter()
        .map(|p| p.latency_seconds * 1e6)
        .filter(|v| *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    let lat_hi = budget_seconds.map_or(lat_hi, |b| lat_hi.max(b * 1e6));
    let log_latency = lat_lo.is_finite() && lat_hi / lat_lo > 20.0;
    let y_label = if log_latency {
        "latency per step (µs, log)"
    } else {
        "latency per step (µs)"
    };
    let panel = Panel::chart("Latency per step (cost model)", x_label, y_label, series);
    if log_latency {
        panel.with_log_y()
    } else {
        panel
    }
}
