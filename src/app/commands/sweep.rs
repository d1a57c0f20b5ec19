//! `anticipator sweep`: one chip-file parameter over a range, its plot and
//! saved page.

use std::path::PathBuf;

use super::Command;
use crate::app::{Outcome, Progress, RunSpec};
use crate::hardware::chip_file::ChipFile;
use crate::plot::FigureFormat;
use crate::studies::sweep::{self, SweepRange};
use crate::{Error, Result};

/// `sweep`: the command's options.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Scenarios, model, noise, seed.
    pub run: RunSpec,
    /// The chip file to vary.
    pub chip: PathBuf,
    /// `NAME=FROM..TO[:STEP]`.
    pub param: String,
    /// Accuracy budget (% of range).
    pub budget: Option<f64>,
    /// Sampling period (default: each scenario's own).
    pub period: Option<f64>,
    /// The vision system's time per sample (s).
    pub vision_latency: f64,
    /// Write the plot (`sweep-PARAM.png`, `.svg`) and the saved page
    /// (`sweep-PARAM.md`, `.html`, `.json`, `.csv`) here.
    pub out: Option<PathBuf>,
}

impl Command for Sweep {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        let Sweep {
            run,
            chip,
            param,
            budget,
            period,
            vision_latency,
            out,
        } = self;
        let base = ChipFile::load(&chip)?;
        let range = SweepRange::parse(&param)?;
        let config = run.config(vec![], period, vision_latency, false)?;
        progress.begin("sweep", Some(range.values.len() as u64));
        let result = sweep::run_sweep(&base, &range, budget, &config, |k| {
            progress.step(k as u64, None)
        });
        progress.end();
        let result = result?;
        let mut notes = vec![];
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            let stem = crate::render::pages::sweep_stem(&result);
            let mut svg = None;
            let mut files = vec![];
            for f in [FigureFormat::Png, FigureFormat::Svg] {
                let p =
                    crate::render::sweep_figure::write_sweep_plot(&result, &dir.join(&stem), f)?;
                files.push(p.clone());
                if f == FigureFormat::Svg {
                    svg = Some(p);
                }
            }
            let mut facts = config.clone();
            facts.chips = vec![chip.clone()];
            let metadata =
                run.metadata(&facts, &crate::harness::ChipSet::of_loaded([base.clone()]))?;
            files.extend(crate::render::pages::write_sweep(
                dir,
                &metadata,
                &result,
                svg.as_deref(),
            )?);
            // Last: the list of what this run wrote (crate::io::output).
            files.push(crate::io::output::write_listing(dir, &files)?);
            notes.extend(files.iter().map(|f| format!("wrote {}", f.display())));
        }
        let failed =
            result.points.iter().filter(|p| p.error.is_some()).count() == result.points.len();
        let diagnostics = if failed {
            vec![format!(
                "error: no value of {} could be built or run",
                result.parameter
            )]
        } else {
            vec![]
        };
        Ok(Outcome {
            page: crate::render::pages::sweep_page(&result),
            notes,
            diagnostics,
            failed,
        })
    }
}
