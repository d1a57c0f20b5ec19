//! `anticipator compare`: accuracy loss against latency for every
//! implementation, the Pareto front and its plots.

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::shared::{check_work, failures, harness_run, with_period_hint};
use crate::app::{Outcome, Progress, RunSpec};
use crate::harness::{self, ChipSet};
use crate::studies::decision::RequirementOptions;

/// `compare`: the command's options.
#[derive(Clone, Debug)]
pub struct Compare {
    /// Scenarios, model, noise, seed.
    pub run: RunSpec,
    /// Chip files or directories (empty: `chips/`).
    pub chips: Vec<PathBuf>,
    /// Sampling period (default: each scenario's own).
    pub period: Option<f64>,
    /// The vision system's time per sample (s).
    pub vision_latency: f64,
    /// Write the plots (`compare.png`, `.svg`) and the saved page
    /// (`compare.md`, `.html`, `.json`, `.csv`) here.
    pub out: Option<PathBuf>,
    /// What the verdict requires (accuracy at use, power) and prefers.
    pub requirements: RequirementOptions,
}

impl Command for Compare {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        let Compare {
            run,
            chips,
            period,
            vision_latency,
            out,
            requirements,
        } = self;
        let requirements = requirements.requirements()?;
        let paths = harness::chip_paths_or_default(&chips)?;
        let chips = ChipSet::load(&paths);
        let hint = |e| with_period_hint(e, period);
        let config = run
            .config(paths, period, vision_latency, true)
            .map_err(hint)?;
        check_work("compare", &config, &chips).map_err(hint)?;
        let report = harness_run(&config, &chips, false, progress).map_err(hint)?;
        let mut comparison = crate::studies::compare::compare_and_decide(&report, requirements);
        let mut notes = vec![];
        if let Some(dir) = &out {
            let mut files = comparison.write_plots(dir)?;
            let latency = crate::render::latency_figure::write(&report, dir)?;
            comparison.figures.extend(latency.iter().cloned());
            files.extend(latency);
            let metadata = run.metadata(&config, &chips)?;
            files.extend(crate::render::pages::write_compare(
                dir,
                &metadata,
                &comparison,
            )?);
            // Last: the list of what this run wrote (crate::io::output).
            files.push(crate::io::output::write_listing(dir, &files)?);
            notes.extend(files.iter().map(|f| format!("wrote {}", f.display())));
        }
        let diagnostics = failures(&report);
        Ok(Outcome {
            failed: !diagnostics.is_empty(),
            diagnostics,
            notes,
            page: crate::render::compare::page(&comparison),
        })
    }
}
