//! The latency budget (`anticipator budget`) as Markdown for a design
//! review: one table per implementation, stage by stage, and the verdict;
//! the page `budget` prints ([`page`]).

use serde::Serialize;

use super::page::{Block, Data, Page};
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
/// ([`super::pages::budget_tables`], as the saved page has them); its
/// JSON stays the array of budgets scripts read (the saved page's adds the
/// decision, [`super::pages::write_budget`]).
pub fn page(page: &BudgetPage) -> Page {
    let mut blocks = super::decision::blocks(&page.decision, &page.candidates);
    blocks.extend(super::pages::budget_tables(&page.budgets));
    blocks.push(Block::Data(Data::pretty(page.budgets.clone())));
    Page::of(blocks)
}

/// The page as Markdown ([`page`]).
pub fn page_markdown(p: &BudgetPage) -> String {
    super::write::markdown::page_text(&page(p))
}

/// The budgets as Markdown for a design review: the tables of
/// [`super::pages::budget_tables`], which the saved page shows in its
/// sections.
pub fn to_markdown(budgets: &[LatencyBudget]) -> String {
    super::write::markdown::page_text(&Page::of(super::pages::budget_tables(budgets)))
}
