//! `anticipator report`: every implementation against the f64 reference,
//! over the scenarios or a measured file, and the one-page report.

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::shared::{
    check_work, failures, harness_run, measured_run, steps_of, with_period_hint,
};
use crate::app::{MeasuredInput, Outcome, Progress, RunSpec};
use crate::harness::{self, ChipSet};
use crate::render::metadata::{Metadata, RunFacts, chip_hashes};
use crate::render::report::ReportDocument;
use crate::studies::decision::RequirementOptions;

/// `report`: the command's options.
#[derive(Clone, Debug)]
pub struct Report {
    /// Scenarios, model, noise, seed.
    pub run: RunSpec,
    /// Chip files or directories (empty: `chips/`).
    pub chips: Vec<PathBuf>,
    /// Sampling period (default: each scenario's own).
    pub period: Option<f64>,
    /// The vision system's time per sample (s).
    pub vision_latency: f64,
    /// Include the cubic reference rows.
    pub cubic: bool,
    /// `--input`: run on this measured file instead of the scenarios.
    pub measured: Option<MeasuredInput>,
    /// Write the one-page report (`report.md`, `.html`, `.json`, `.csv`
    /// and the compare plot) here.
    pub out: Option<PathBuf>,
    /// Add the per-layer fixed-point profile (always on a saved page).
    pub profile: bool,
    /// What the decision requires (accuracy at use, power) and prefers.
    pub requirements: RequirementOptions,
}

impl Command for Report {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        let Report {
            run,
            chips,
            period,
            vision_latency,
            cubic,
            measured,
            out,
            profile,
            requirements,
        } = self;
        // Checked before the run: a bad requirement fails at once.
        let requirements = requirements.requirements()?;
        let paths = harness::chip_paths_or_default(&chips)?;
        // Every chip file read once, for the rows, the metadata, the
        // profile and the decision columns.
        let chips = ChipSet::load(&paths);
        let mut profiled = None;
        let mut warnings = vec![];
        let (report, metadata, steps) = match measured {
            Some(m) => {
                let report = measured_run(&run, &chips, vision_latency, m, progress)?;
                if profile || out.is_some() {
                    profiled = Some(crate::render::profile::unavailable(
                        &report,
                        &format!(
                            "not computed on a measured file ({}): the profile runs over scenarios",
                            crate::CommandOption::Input.shown()
                        ),
                    ));
                }
                let metadata = Metadata::new(&RunFacts {
                    command: run.command.clone(),
                    seed: run.seed,
                    object: run.object,
                    scenarios: &[],
                    noise: None,
                    vision_latency,
                    model: run.model.as_deref(),
                    chips: &chip_hashes(&chips),
                })?;
                let metadata = match &report.input {
                    Some(input) => metadata.with_input(input),
                    None => metadata,
                };
                let steps = report.input.as_ref().map_or(0, |i| i.samples as u64);
                if let Some(input) = &report.input {
                    warnings.extend(input.warnings.iter().cloned());
                }
                (report, metadata, steps)
            }
            None => {
                let hint = |e| with_period_hint(e, period);
                let config = run
                    .config(paths, period, vision_latency, cubic)
                    .map_err(hint)?;
                check_work("report", &config, &chips).map_err(hint)?;
                let wanted = profile || out.is_some();
                let mut report = harness_run(&config, &chips, wanted, progress).map_err(hint)?;
                profiled = report.profile.take();
                (report, run.metadata(&config, &chips)?, steps_of(&config)?)
            }
        };
        let diagnostics = failures(&report);
        let mut doc = ReportDocument::new(metadata, report, steps, requirements);
        doc.profile = profiled;
        let mut notes = warnings;
        if let Some(dir) = &out {
            let mut files = doc.write(dir)?;
            // Last: the list of what this run wrote (crate::io::output).
            files.push(crate::io::output::write_listing(dir, &files)?);
            notes.extend(files.iter().map(|f| format!("wrote {}", f.display())));
        }
        Ok(Outcome {
            failed: !diagnostics.is_empty(),
            diagnostics,
            notes,
            page: doc.page()?,
        })
    }
}
