//! The harness report (`anticipator report`) as Markdown for people, JSON
//! and CSV for programs.

use std::fmt::Write as _;

use super::Format;
use crate::harness::{ImplementationReport, Report};
use crate::{Error, Result};

/// Renders the report.
pub fn render(report: &Report, format: Format) -> Result<String> {
    match format {
        Format::Markdown => Ok(markdown(report)),
        Format::Json => {
            serde_json::to_string_pretty(report).map_err(|e| Error::Unsupported(e.to_string()))
        }
        Format::Csv => csv(report),
    }
}

fn us(seconds: f64) -> String {
    format!("{:.2}", seconds * 1e6)
}

fn pct(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 0.01 {
        format!("{v:.4}")
    } else {
        format!("{v:.2e}")
    }
}

fn latency_cell(r: &ImplementationReport) -> String {
    if r.latency.modelled {
        us(r.latency.seconds)
    } else {
        "-".into()
    }
}

fn markdown(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# anticipator report\n\nObject: {}. Scenarios: {}. Vision latency: {} ms.\n\
         Accuracy loss is the difference from the f64 network predictor, error the difference from the clean path; \
         both in % of the working range (velocity and acceleration as the displacement they make over one period).\n",
        report.object.name(),
        report.scenarios.join(", "),
        report.vision_latency * 1e3
    );
    let _ = writeln!(
        s,
        "| implementation | parts | arithmetic | loss pos RMS % | loss pos max % | loss vel RMS % | loss acc RMS % | error pos RMS % | latency us | worst us | steps/s | slack ms | fits | overflows | clipped |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|"
    );
    for r in &report.implementations {
        let total = r.counters.total();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.name,
            r.parts,
            r.precision,
            match &r.instances {
                Some(i) => format!(
                    "mean {}, p95 {} ({} instances)",
                    pct(i.position_rms_pct.mean),
                    pct(i.position_rms_pct.p95),
                    i.count
                ),
                None => pct(r.accuracy_loss.position.rms_pct),
            },
            pct(r.accuracy_loss.position.max_pct),
            pct(r.accuracy_loss.velocity.rms_pct),
            pct(r.accuracy_loss.acceleration.rms_pct),
            pct(r.error_vs_truth.position.rms_pct),
            latency_cell(r),
            if r.latency.modelled {
                us(r.latency.worst_seconds)
            } else {
                "-".into()
            },
            r.latency
                .steps_per_second
                .map_or("-".into(), |v| format!("{v:.0}")),
            if r.latency.modelled {
                format!("{:.3}", r.budget.slack * 1e3)
            } else {
                "-".into()
            },
            if !r.latency.modelled {
                "-"
            } else if r.budget.fits {
                "yes"
            } else {
                "NO"
            },
            total.overflows(),
            total.clipped,
        );
    }
    s.push_str(&super::latency_figure::markdown(report));
    for r in report.implementations.iter().filter(|r| r.latency.modelled) {
        let _ = writeln!(s, "\n## {}\n", r.name);
        if let Some(p) = &r.chip_file {
            let _ = writeln!(
                s,
                "Chip file: `{}`. Period {} ms.\n",
                p.display(),
                r.budget.period * 1e3
            );
        }
        let _ = writeln!(s, "| stage | unit | cycles | us |\n|---|---|---:|---:|");
        for st in &r.latency.stages {
            let _ = writeln!(
                s,
                "| {} | {} | {:.0} | {} |",
                st.name,
                st.unit,
                st.cycles,
                us(st.seconds)
            );
        }
        let _ = writeln!(
            s,
            "| **total** | | {:.0} | {} |",
            r.latency.cycles,
            us(r.latency.seconds)
        );
        let dirty: Vec<_> = r
            .counters
            .stages
            .iter()
            .filter(|(_, c)| !c.is_clean())
            .collect();
        if !dirty.is_empty() {
            let _ = writeln!(
                s,
                "\nCounters: {}",
                dirty
                    .iter()
                    .map(|(k, c)| format!(
                        "{k}: {} saturated, {} wrapped, {} clipped",
                        c.saturations, c.wraps, c.clipped
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
        for n in &r.notes {
            let _ = writeln!(s, "\n- {n}");
        }
    }
    if !report.failures.is_empty() {
        let _ = writeln!(s, "\n## Failures\n");
        for f in &report.failures {
            let _ = writeln!(s, "- `{}`: {}", f.chip_file.display(), f.error);
        }
    }
    s
}

fn csv(report: &Report) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| Error::Unsupported(e.to_string());
    w.write_record([
        "name",
        "chip_file",
        "parts",
        "precision",
        "loss_position_rms_pct",
        "loss_position_max_pct",
        "loss_velocity_rms_pct",
        "loss_acceleration_rms_pct",
        "error_position_rms_pct",
        "latency_seconds",
        "worst_latency_seconds",
        "latency_cycles",
        "steps_per_second",
        "period",
        "vision_latency",
        "slack",
        "fits",
        "overflows",
        "clipped",
    ])
    .map_err(err)?;
    for r in &report.implementations {
        let t = r.counters.total();
        w.write_record([
            r.name.clone(),
            r.chip_file
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            r.parts.to_string(),
            r.precision.clone(),
            r.accuracy_loss.position.rms_pct.to_string(),
            r.accuracy_loss.position.max_pct.to_string(),
            r.accuracy_loss.velocity.rms_pct.to_string(),
            r.accuracy_loss.acceleration.rms_pct.to_string(),
            r.error_vs_truth.position.rms_pct.to_string(),
            r.latency.seconds.to_string(),
            r.latency.worst_seconds.to_string(),
            r.latency.cycles.to_string(),
            r.latency
                .steps_per_second
                .map(|v| v.to_string())
                .unwrap_or_default(),
            r.budget.period.to_string(),
            r.budget.vision_latency.to_string(),
            r.budget.slack.to_string(),
            r.budget.fits.to_string(),
            t.overflows().to_string(),
            t.clipped.to_string(),
        ])
        .map_err(err)?;
    }
    String::from_utf8(
        w.into_inner()
            .map_err(|e| Error::Unsupported(e.to_string()))?,
    )
    .map_err(|e| Error::Unsupported(e.to_string()))
}
