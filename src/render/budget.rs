//! The latency budget (`anticipator budget`) for a design review: one
//! table per implementation, stage by stage, and the verdict
//! ([`budget_tables`]), its CSV records, and the page `budget` prints
//! ([`page`]); the saved page is [`super::pages::write_budget`].

use serde::Serialize;

use super::page::{Block, Data, Page, Records};
use super::table::{Align, Table};
use crate::harness::budget::LatencyBudget;
use crate::studies::decision::{Candidate, Decision};

/// What `budget` shows: the decision under the command's requirements,
/// then each part's budget.
#[derive(Clone, Debug, Serialize)]
pub struct BudgetPage {
    /// Each part's budget, stage by stage.
    pub budgets: Vec<LatencyBudget>,
    /// Which part to use, why, and the parts that fail.
    pub decision: Decision,
    /// The decision's candidates and their figures.
    #[serde(skip)]
    pub candidates: Vec<Candidate>,
}

/// What `budget` prints: the decision first, then each part's budget
/// ([`budget_tables`], as the saved page has them); its
/// JSON stays the array of budgets scripts read (the saved page's adds the
/// decision, [`super::pages::write_budget`]).
pub fn page(page: &BudgetPage) -> Page {
    let mut blocks = super::decision::blocks(&page.decision, &page.candidates);
    blocks.extend(budget_tables(&page.budgets));
    blocks.push(Block::Data(Data::pretty(page.budgets.clone())));
    Page::of(blocks)
}

/// The page as Markdown ([`page`]).
pub fn page_markdown(p: &BudgetPage) -> String {
    super::write::markdown::page_text(&page(p))
}

/// The budgets as Markdown for a design review: the tables of
/// [`budget_tables`], which the saved page shows in its
/// sections.
pub fn to_markdown(budgets: &[LatencyBudget]) -> String {
    super::write::markdown::page_text(&Page::of(budget_tables(budgets)))
}

/// The budget tables: per implementation, stage by stage, one format per column.
pub fn budget_tables(budgets: &[LatencyBudget]) -> Vec<Block> {
    let mut blocks = vec![];
    for b in budgets {
        blocks.push(Block::Heading(
            2,
            format!("Latency budget: {}", b.implementation),
        ));
        let mut p = String::new();
        if let Some(f) = &b.chip_file {
            p.push_str(&format!("Chip file {}; ", super::path::shown(f)));
        }
        p.push_str(&format!(
            "deadline (sampling period) {}.",
            super::number::seconds(b.deadline, 5)
        ));
        blocks.push(Block::Paragraph(p));
        // Times with their own prefix (15.0 ms of vision beside 804 ns of
        // postconditioning): one column of milliseconds would need four
        // decades.
        let time = |v: f64| super::number::seconds(v, 3);
        let mut typical: Vec<String> = b.lines.iter().map(|l| time(l.typical_seconds)).collect();
        typical.extend([time(b.total_typical), time(b.slack_typical)]);
        let mut worst: Vec<String> = b.lines.iter().map(|l| time(l.worst_seconds)).collect();
        worst.extend([time(b.total_worst), time(b.slack_worst)]);
        let mut share: Vec<Option<f64>> = b
            .lines
            .iter()
            .map(|l| Some(100.0 * l.worst_seconds / b.deadline))
            .collect();
        share.extend([Some(100.0 * b.total_worst / b.deadline), None]);
        let share = share_cells(&share);
        let mut names: Vec<(String, String)> = b
            .lines
            .iter()
            .map(|l| (l.stage.clone(), l.unit.clone()))
            .collect();
        names.push(("total".into(), String::new()));
        names.push(("slack".into(), String::new()));
        let mut t = Table::new(&[
            ("stage", Align::Left),
            ("unit", Align::Left),
            ("typical", Align::Right),
            ("worst case", Align::Right),
            ("share of period %", Align::Right),
        ]);
        for (i, (stage, unit)) in names.into_iter().enumerate() {
            t.rows.push(vec![
                stage,
                unit,
                typical[i].clone(),
                worst[i].clone(),
                share[i].clone(),
            ]);
        }
        blocks.push(Block::Table(t.explain_empty(
            "share of period %",
            "the slack is what the period leaves, not a share of it",
        )));
        blocks.push(Block::Paragraph(format!(
            "Verdict: {}.",
            if b.fits {
                "the worst case meets the deadline".to_string()
            } else {
                format!(
                    "the worst case misses the deadline by {}",
                    super::number::seconds(-b.slack_worst, 3)
                )
            }
        )));
    }
    blocks
}

/// The budget's CSV records: one per stage of each implementation.
pub fn budget_records(budgets: &[LatencyBudget]) -> Records {
    let mut out = Records::new([
        "implementation",
        "stage",
        "unit",
        "typical_seconds",
        "worst_seconds",
        "deadline",
        "fits",
    ]);
    for b in budgets {
        for l in &b.lines {
            out.rows.push(vec![
                b.implementation.clone(),
                l.stage.clone(),
                l.unit.clone(),
                l.typical_seconds.to_string(),
                l.worst_seconds.to_string(),
                b.deadline.to_string(),
                b.fits.to_string(),
            ]);
        }
    }
    out
}

/// The cells of a "share of period %" column: two decimals, a
/// hundredth of a percent of the period being the finest share a budget
/// is read to (4 us of a 40 ms period); a share that rounds below it is
/// `< 0.01`, not `0.00`. The one formatter's rule ([`super::table::column`]) would give
/// every cell of a column spanning 0.002 to 50 five decimals
/// (`50.00000`), digits the quantity does not have.
fn share_cells(values: &[Option<f64>]) -> Vec<String> {
    values
        .iter()
        .map(|v| match v {
            None => String::new(),
            Some(v) if !v.is_finite() => "failed".into(),
            Some(v) if *v == 0.0 => "0".into(),
            Some(v) if v.abs() < 0.005 => "< 0.01".into(),
            Some(v) => format!("{v:.2}"),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::budget::BudgetLine;

    /// A 40 ms period: 20 ms of vision, a 180 us layer, a 2.28 us and an
    /// 804 ns stage. Their shares, computed here: 50 %, 0.45 %, 0.0057 %,
    /// 0.00201 %; the total 50.45849 %.
    fn budget() -> LatencyBudget {
        let line = |stage: &str, s: f64| BudgetLine {
            stage: stage.into(),
            unit: "u".into(),
            typical_seconds: s,
            worst_seconds: s,
        };
        let lines = vec![
            line("sensor and vision", 0.02),
            line("layer 1", 180e-6),
            line("postcondition", 2.28e-6),
            line("tiny", 804e-9),
        ];
        let total: f64 = lines.iter().map(|l| l.worst_seconds).sum();
        LatencyBudget {
            implementation: "part".into(),
            chip_file: None,
            deadline: 0.04,
            lines,
            total_typical: total,
            total_worst: total,
            slack_typical: 0.04 - total,
            slack_worst: 0.04 - total,
            fits: true,
        }
    }

    fn share_column(md: &str) -> Vec<String> {
        md.lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| stage"))
            .map(|l| l.split('|').nth(5).unwrap_or("").trim().to_string())
            .collect()
    }

    /// The shares to two decimals, the smallest as `< 0.01`; the broken
    /// case, the one formatter's column of the same shares, fails.
    #[test]
    fn the_share_of_the_period_has_the_digits_a_budget_is_read_to() {
        let md = to_markdown(&[budget()]);
        let want = ["50.00", "0.45", "0.01", "< 0.01", "50.46", ""];
        assert_eq!(share_column(&md), want, "{md}");
        let shares: Vec<Option<f64>> = [50.0, 0.45, 0.0057, 0.00201, 50.45849]
            .into_iter()
            .map(Some)
            .chain([None])
            .collect();
        assert_ne!(super::super::table::column(&shares), want);
    }
}
