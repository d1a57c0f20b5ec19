//! `anticipator budget`: the latency budget of one sampling period, stage
//! by stage, failing with `--strict` when one is missed.

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::shared::{check_work, failures, harness_run, with_period_hint};
use crate::app::{Outcome, Progress, RunSpec};
use crate::harness::{self, ChipSet};
use crate::render::budget::BudgetPage;
use crate::studies::decision::RequirementOptions;

/// `budget`: the command's options.
#[derive(Clone, Debug)]
pub struct Budget {
    /// Scenarios, model, noise, seed.
    pub run: RunSpec,
    /// One chip file (default: every file in `chips/`).
    pub chip: Option<PathBuf>,
    /// Sampling period (s).
    pub period: f64,
    /// The vision system's time per sample (s).
    pub vision_latency: f64,
    /// A missed budget fails the command.
    pub strict: bool,
    /// Write the saved page (`budget.md`, `.html`, `.json`, `.csv`) here.
    pub out: Option<PathBuf>,
    /// What the decision the page opens with requires and prefers.
    pub requirements: RequirementOptions,
}

impl Command for Budget {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        let Budget {
            run,
            chip,
            period,
            vision_latency,
            strict,
            out,
            requirements,
        } = self;
        // Checked before the run: a bad requirement fails at once.
        let requirements = requirements.requirements()?;
        let paths = match chip {
            Some(c) => vec![c],
            None => harness::expand_chip_paths(&[harness::default_chip_dir()])?,
        };
        let chips = ChipSet::load(&paths);
        let hint = |e| with_period_hint(e, Some(period));
        let config = run
            .config(paths, Some(period), vision_latency, false)
            .map_err(hint)?;
        check_work("budget", &config, &chips).map_err(hint)?;
        let report = harness_run(&config, &chips, false, progress).map_err(hint)?;
        let budgets = harness::budget::budgets(&report);
        let candidates = crate::studies::decision::candidates(&report);
        let decision =
            crate::studies::decision::decide(&candidates, &requirements.for_run(&report));
        let page = BudgetPage {
            budgets,
            decision,
            candidates,
        };
        let budgets = &page.budgets;
        let mut diagnostics = failures(&report);
        let mut failed = !report.failures.is_empty();
        if budgets.is_empty() && report.failures.is_empty() {
            diagnostics.push("error: no chip file with a cost model to budget".into());
            failed = true;
        } else {
            let missed: Vec<&str> = budgets
                .iter()
                .filter(|b| !b.fits)
                .map(|b| b.implementation.as_str())
                .collect();
            if strict && !missed.is_empty() {
                diagnostics.push(format!("budget not met: {}", missed.join(", ")));
                failed = true;
            }
        }
        let mut notes = vec![];
        if let Some(dir) = &out {
            let metadata = run.metadata(&config, &chips)?;
            let mut files = crate::render::pages::write_budget(dir, &metadata, &page)?;
            // Last: the list of what this run wrote (crate::io::output).
            files.push(crate::io::output::write_listing(dir, &files)?);
            notes.extend(files.iter().map(|f| format!("wrote {}", f.display())));
        }
        Ok(Outcome {
            page: crate::render::budget::page(&page),
            notes,
            diagnostics,
            failed,
        })
    }
}
