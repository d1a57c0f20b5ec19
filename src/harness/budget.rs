//! The latency budget of one sampling period, stage by stage, ready for a
//! design review: the vision system's time, then every stage of the
//! predictor (transfers, conditioning, layers, activation, conversions), typical
//! and worst case, against the deadline (the sampling period).

use serde::Serialize;

use super::{ImplementationReport, Report};

/// One line of the budget.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BudgetLine {
    /// Stage.
    pub stage: String,
    /// Unit that runs it.
    pub unit: String,
    /// Typical (mean) seconds.
    pub typical_seconds: f64,
    /// Worst-case seconds.
    pub worst_seconds: f64,
}

/// The budget of one implementation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LatencyBudget {
    /// Implementation.
    pub implementation: String,
    /// Its chip file.
    pub chip_file: Option<std::path::PathBuf>,
    /// Deadline: the sampling period (s).
    pub deadline: f64,
    /// The lines, vision first; they add up to the totals.
    pub lines: Vec<BudgetLine>,
    /// Sum of the typical times (s).
    pub total_typical: f64,
    /// Sum of the worst-case times (s): an upper bound, since every stage's
    /// worst case is taken together.
    pub total_worst: f64,
    /// Deadline minus the typical total (s).
    pub slack_typical: f64,
    /// Deadline minus the worst-case total (s).
    pub slack_worst: f64,
    /// Whether the worst case meets the deadline.
    pub fits: bool,
}

/// The budget of one implementation of a report.
pub fn budget_of(r: &ImplementationReport, vision_latency: f64) -> LatencyBudget {
    let mut lines = vec![BudgetLine {
        stage: "sensor and vision".into(),
        unit: "vision system".into(),
        typical_seconds: vision_latency,
        worst_seconds: vision_latency,
    }];
    lines.extend(r.latency.stages.iter().map(|s| BudgetLine {
        stage: s.name.clone(),
        unit: s.unit.clone(),
        typical_seconds: s.seconds,
        worst_seconds: s.worst_seconds,
    }));
    let total_typical: f64 = lines.iter().map(|l| l.typical_seconds).sum();
    let total_worst: f64 = lines.iter().map(|l| l.worst_seconds).sum();
    let deadline = r.budget.period;
    LatencyBudget {
        implementation: r.name.clone(),
        chip_file: r.chip_file.clone(),
        deadline,
        lines,
        total_typical,
        total_worst,
        slack_typical: deadline - total_typical,
        slack_worst: deadline - total_worst,
        fits: total_worst <= deadline,
    }
}

/// The budgets of every implementation with a cost model.
pub fn budgets(report: &Report) -> Vec<LatencyBudget> {
    report
        .implementations
        .iter()
        .filter(|r| r.latency.modelled)
        .map(|r| budget_of(r, report.vision_latency))
        .collect()
}
