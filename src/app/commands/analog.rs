//! `anticipator analog ...`: the studies of an analog array
//! ([`crate::app::analog`]): spread over instances, drift, chip-in-the-loop
//! retraining, the error budget and the effective bits.

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::analog::AnalogSetup;
use crate::app::{Outcome, Progress};
use crate::harness;
use crate::net::ModelFile;
use crate::render::output::study as page;
use crate::studies::RetrainSettings;

/// One analog-array study.
#[derive(Clone, Debug)]
pub enum AnalogStudy {
    /// Accuracy loss over `chips_sampled` emulated instances.
    MonteCarlo {
        /// Instances, each from its own seed.
        chips_sampled: usize,
    },
    /// Accuracy at ages and the reprogramming interval.
    Drift {
        /// Ages in years.
        ages: Vec<f64>,
        /// Largest position RMS loss of the worst instance, % of range.
        budget: f64,
        /// Drift rate scales of the interval curve.
        rate_scales: Vec<f64>,
        /// Budgets (%) of the interval curve.
        budgets: Vec<f64>,
        /// Instances.
        chips_sampled: usize,
        /// Where to draw the interval curve (`drift-interval.png`, `.svg`).
        out: Option<PathBuf>,
    },
    /// Chip-in-the-loop retraining.
    Retrain {
        /// The retraining settings.
        settings: RetrainSettings,
        /// Where to write the retrained model.
        out: Option<PathBuf>,
    },
    /// The error of each non-ideal effect alone.
    ErrorBudget,
    /// Effective number of bits of one neuron and of the network.
    Enob {
        /// Instances.
        chips_sampled: usize,
        /// Also the ENOB with each effect alone.
        effects: bool,
        /// Also each number halved and doubled.
        sensitivity: bool,
    },
}

/// `analog STUDY`: the options every study shares, and the study's own.
#[derive(Clone, Debug)]
pub struct Analog {
    /// Chip file (default: `chips/intel-80170nx.ron`).
    pub chip: Option<PathBuf>,
    /// Model file (default: the built-in model).
    pub model: Option<PathBuf>,
    /// Scenario name or file.
    pub scenario: String,
    /// Seed of the instances.
    pub seed: u64,
    /// Which study.
    pub study: AnalogStudy,
}

impl Command for Analog {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        progress.begin("emulating chip instances", None);
        let result = self.study();
        progress.end();
        result
    }
}

impl Analog {
    fn study(self) -> Result<Outcome> {
        let setup = AnalogSetup {
            chip: self
                .chip
                .unwrap_or_else(|| harness::default_chip_dir().join("intel-80170nx.ron")),
            network: crate::net::load_model(self.model.as_deref())?.1,
            scenario: crate::app::analog::resolve_scenario(&self.scenario)?,
            seed: self.seed,
        };
        use crate::app::analog as study;
        Ok(match self.study {
            AnalogStudy::MonteCarlo { chips_sampled } => {
                let r = study::monte_carlo(&setup, chips_sampled)?;
                Outcome::ok(page(r.to_markdown(), r))
            }
            AnalogStudy::Drift {
                ages,
                budget,
                rate_scales,
                budgets,
                chips_sampled,
                out,
            } => {
                let r = study::drift(&setup, &ages, budget, &rate_scales, &budgets, chips_sampled)?;
                let written = match &out {
                    Some(dir) => {
                        let mut files = study::write_drift_figures(&r, dir)?;
                        // Last: the list of what this run wrote (crate::io::output).
                        files.push(crate::io::output::write_listing(dir, &files)?);
                        files
                    }
                    None => vec![],
                };
                let mut outcome = Outcome::ok(page(r.to_markdown(), r));
                for p in written {
                    outcome.notes.push(format!("wrote {}", p.display()));
                }
                outcome
            }
            AnalogStudy::Retrain { settings, out } => {
                let (r, net) = study::retrain(&setup, &settings)?;
                let mut outcome = Outcome::ok(page(r.to_markdown(), r));
                if let Some(path) = &out {
                    ModelFile::new(&net, crate::net::PAPER_RHO, None).save(path)?;
                    outcome
                        .notes
                        .push(format!("retrained model written to {}", path.display()));
                }
                outcome
            }
            AnalogStudy::ErrorBudget => {
                let r = study::error_budget(&setup)?;
                Outcome::ok(page(r.to_markdown(), r))
            }
            AnalogStudy::Enob {
                chips_sampled,
                effects,
                sensitivity,
            } => {
                let r = study::enob(&setup, chips_sampled, effects, sensitivity)?;
                Outcome::ok(page(r.to_markdown(), r))
            }
        })
    }
}
