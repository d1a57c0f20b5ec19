//! What the commands ([`super::commands`]) share: the [`Outcome`] (the
//! result's page, the lines for standard error and whether the command
//! failed), [`Progress`], the harness options ([`RunSpec`]) and the harness
//! run with its work check. The choice of a command and its dispatch are
//! [`super::dispatch`], above the commands.

pub use crate::render::Page;
use std::path::PathBuf;

use crate::hardware::chip_file::ChipFile;
use crate::harness::{self, ChipSet, Failure, HarnessConfig, Report};
use crate::motion::{NoiseDistribution, NoiseLevel, Scenario};
use crate::predict::ObjectKind;
use crate::render::metadata::{Metadata, RunFacts, chip_hashes};
use crate::{Error, Result};

/// What every command that runs the harness shares.
#[derive(Clone, Debug, Default)]
pub struct RunSpec {
    /// Built-in scenario names or scenario files; empty: the object's default set.
    pub scenarios: Vec<String>,
    /// The object kind asked for: the default set's, or checked against the scenarios'.
    pub object: Option<ObjectKind>,
    /// Measurement noise, each scenario at its own Table I level.
    pub noise: Option<NoiseDistribution>,
    /// Seed of chip instances and of noise.
    pub seed: u64,
    /// Trained model file (default: the built-in model).
    pub model: Option<PathBuf>,
    /// Emulated instances of each analog part (1: the single draw of `seed`).
    pub chips_sampled: usize,
    /// Largest noise in % of the working range on every DOF, replacing
    /// each scenario's Table I level (uniform noise unless `noise` says).
    pub noise_level: Option<f64>,
    /// The command line, for the report's metadata.
    pub command: String,
}

impl RunSpec {
    /// The harness configuration for `chips`, checked.
    pub fn config(
        &self,
        chips: Vec<PathBuf>,
        period: Option<f64>,
        vision_latency: f64,
        include_cubic_references: bool,
    ) -> Result<HarnessConfig> {
        let mut scenarios = scenarios_for(&self.scenarios, self.object)?;
        if let Some(pct) = self.noise_level {
            if !(pct.is_finite() && (0.0..=100.0).contains(&pct)) {
                return Err(Error::option(
                    "options",
                    crate::CommandOption::NoiseLevel,
                    format!("{pct} %: must be between 0 and 100 (% of the working range)"),
                ));
            }
            for s in &mut scenarios {
                s.noise = NoiseLevel {
                    position_pct: pct,
                    orientation_pct: pct,
                };
            }
        }
        let noise = self
            .noise
            .or(self.noise_level.map(|_| NoiseDistribution::Uniform));
        let config = HarnessConfig {
            chips,
            loaded_chips: vec![],
            scenarios,
            network: crate::net::load_model(self.model.as_deref())?.1,
            period,
            vision_latency,
            seed: self.seed,
            noise,
            include_cubic_references,
            chips_sampled: self.chips_sampled,
        };
        Ok(config)
    }

    /// The metadata of a run of `config` over `chips` (hashed as the run
    /// read them).
    pub fn metadata(&self, config: &HarnessConfig, chips: &ChipSet) -> Result<Metadata> {
        let scenarios = config.scenarios_as_run()?;
        Metadata::new(&RunFacts {
            command: self.command.clone(),
            seed: self.seed,
            object: self.object,
            scenarios: &scenarios,
            noise: config.noise,
            vision_latency: config.vision_latency,
            model: self.model.as_deref(),
            chips: &chip_hashes(chips),
        })
    }
}

/// `e` with a hint when `period` looks like milliseconds (1 s or more):
/// `seconds: did you mean 0.04?`.
pub fn with_period_hint(e: Error, period: Option<f64>) -> Error {
    match period {
        Some(p) if p >= 1.0 && p.is_finite() => e.with_message_suffix(&format!(
            " (the period is in seconds: did you mean {}?)",
            p / 1e3
        )),
        _ => e,
    }
}

/// Prediction steps one instance runs over `config`'s scenarios: every
/// sample from the window's last to the one before the end (the harness
/// compares each prediction with the next sample).
pub fn steps_of(config: &HarnessConfig) -> Result<u64> {
    Ok(config
        .scenarios_as_run()?
        .iter()
        .map(|s| s.samples.saturating_sub(crate::predict::WINDOW_LEN) as u64)
        .sum())
}

/// `report --input`: a measured file and how to read and normalise it.
#[derive(Clone, Debug)]
pub struct MeasuredInput {
    /// The CSV file.
    pub input: PathBuf,
    /// Normalisation of the paper's modules.
    pub rho: MeasuredRho,
    /// Accepted sampling jitter, as a fraction of the period.
    pub jitter_tolerance: f64,
    /// The unit of `t` when given (`None`: seconds).
    pub time_unit: Option<crate::motion::TimeUnit>,
    /// Refuse dropout rows instead of skipping them.
    pub strict: bool,
    /// What the parameters are fitted on and which are given.
    pub fit: harness::fit::FitSpec,
}

/// `--rho` of `report --input`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeasuredRho {
    /// Fitted by the protocol (the model's factor without fitting).
    Fitted,
    /// One factor for every module.
    Value(f64),
    /// Each DOF's factors from the leading samples.
    Auto,
}

/// The scenarios `names` (built-in names or files), or the default set of
/// `object` when there are none. With both, every scenario must be of kind
/// `object`: the error names the option `object`, the kind asked for and
/// the first scenario of another kind.
pub fn scenarios_for(names: &[String], object: Option<ObjectKind>) -> Result<Vec<Scenario>> {
    if names.is_empty() {
        return Ok(Scenario::default_set(object.unwrap_or(ObjectKind::Planar)));
    }
    let scenarios = names
        .iter()
        .map(|s| Scenario::resolve(s))
        .collect::<Result<Vec<_>>>()?;
    if let Some(k) = object
        && let Some(s) = scenarios.iter().find(|s| s.object != k)
    {
        return Err(Error::option(
            "options",
            crate::CommandOption::Object,
            format!(
                "{} but scenario {} is {}",
                k.name(),
                s.name,
                s.object.name()
            ),
        ));
    }
    Ok(scenarios)
}

/// What a job produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The result: the page the binary writes in the format asked for.
    pub page: Page,
    /// Lines for standard error before the result (files written).
    pub notes: Vec<String>,
    /// Lines for standard error after the result (failed chip files, missed budgets).
    pub diagnostics: Vec<String>,
    /// Whether the command failed (exit status 1) although it produced a result.
    pub failed: bool,
}

impl Outcome {
    /// A result with nothing for standard error.
    pub(crate) fn ok(page: Page) -> Self {
        Outcome {
            page,
            notes: vec![],
            diagnostics: vec![],
            failed: false,
        }
    }
}

/// How a job reports progress: the binary draws bars and spinners, tests
/// pass [`Quiet`].
pub trait Progress: Sync {
    /// Work named `what` begins: `steps` of it, or of unknown length.
    fn begin(&self, what: &str, steps: Option<u64>);
    /// `done` steps are done; `message` says how it goes.
    fn step(&self, done: u64, message: Option<String>);
    /// The work is over.
    fn end(&self);
}

/// Progress that shows nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Progress for Quiet {
    fn begin(&self, _: &str, _: Option<u64>) {}
    fn step(&self, _: u64, _: Option<String>) {}
    fn end(&self) {}
}

/// A failed chip file's message, naming the file once.
pub fn failure_text(f: &Failure) -> String {
    let path = f.chip_file.display().to_string();
    if f.error.contains(&path) {
        f.error.clone()
    } else {
        format!("{path}: {}", f.error)
    }
}

/// The lines of a report's failed chip files.
pub(crate) fn failures(report: &Report) -> Vec<String> {
    report
        .failures
        .iter()
        .map(|f| format!("error: {}", failure_text(f)))
        .collect()
}

/// The work budget of one harness run of `config` over `chips` (its chip
/// files as read; `what` names the command), before it starts: see
/// [`crate::studies::check_harness_work`]. A file that failed to load is
/// left to the run to report.
pub fn check_work(what: &str, config: &HarnessConfig, chips: &ChipSet) -> Result<()> {
    let chips: Vec<&ChipFile> = chips
        .loaded()
        .map(|c| &c.chip)
        .chain(config.loaded_chips.iter().map(|c| &c.chip))
        .collect();
    crate::studies::check_harness_work(what, config, &chips, 1)
}

/// One harness run of `config` over `chips` (`config`'s files as read),
/// with a spinner; with `profile`, the fixed-point profile observed over
/// the same pass.
pub(crate) fn harness_run(
    config: &HarnessConfig,
    chips: &ChipSet,
    profile: bool,
    progress: &dyn Progress,
) -> Result<Report> {
    progress.begin("running implementations", None);
    let report = harness::run_loaded(config, chips, profile);
    progress.end();
    report
}

/// One harness run over the measured file `m` (`report --input`).
pub(crate) fn measured_run(
    run: &RunSpec,
    chips: &ChipSet,
    vision_latency: f64,
    m: MeasuredInput,
    progress: &dyn Progress,
) -> Result<Report> {
    let (file, network) = crate::net::load_model(run.model.as_deref())?;
    let model = crate::predict::Rho {
        position: file.rho,
        velocity: file.rho,
        acceleration: file.rho,
    };
    let rho = match m.rho {
        MeasuredRho::Fitted => harness::measured::RhoSpec::Fitted(model),
        MeasuredRho::Value(v) => harness::measured::RhoSpec::Fixed(crate::predict::Rho {
            position: v,
            velocity: v,
            acceleration: v,
        }),
        MeasuredRho::Auto => harness::measured::RhoSpec::Auto(model),
    };
    let config = harness::measured::MeasuredConfig {
        input: m.input,
        jitter_tolerance: m.jitter_tolerance,
        time_unit: m.time_unit,
        strict: m.strict,
        rho,
        chips: chips.paths(),
        loaded_chips: vec![],
        network,
        vision_latency,
        seed: run.seed,
        chips_sampled: run.chips_sampled,
        fit: m.fit,
    };
    check_measured_work(&config, chips)?;
    progress.begin("running implementations on the measured file", None);
    let report = harness::measured::run_loaded(&config, chips);
    progress.end();
    report
}

/// The work budget of `report --input` before the file is parsed: its rows
/// (counted in one pass of constant memory) x 3 networks per DOF of its
/// header x the weights x the cost of the rows and instances, as for the
/// scenarios ([`crate::studies::check_harness_work`]; the f64 rows, the
/// cubics and the classical predictors count 1 each).
fn check_measured_work(config: &harness::measured::MeasuredConfig, chips: &ChipSet) -> Result<()> {
    use std::io::Read;
    let path = &config.input;
    let mut input = crate::io::LineCapped::open(path)?;
    let (mut rows, mut columns, mut first_line) = (0u64, 1u64, true);
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = match input.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            // The reader itself names the problem (a line past the cap).
            Err(_) => return Ok(()),
        };
        for &b in &buf[..n] {
            if first_line && b == b',' {
                columns += 1;
            }
            if b == b'\n' {
                rows += 1;
                first_line = false;
            }
        }
    }
    // One f64 row per predictor of the registry.
    let reference_rows = crate::predict::Method::ALL.len() as u64;
    let cost = crate::studies::sources_cost(
        reference_rows,
        chips.loaded().map(|c| &c.chip.part),
        config.chips_sampled,
    );
    crate::work::check(
        "report",
        &[
            ("rows", rows.saturating_sub(1)),
            ("networks", 3 * columns.saturating_sub(1)),
            ("weights", crate::work::weights_of(&config.network.shape())),
            ("visits per weight over the rows and instances", cost),
        ],
    )
}
