//! `report --input`: the harness on a measured file instead of generated
//! scenarios. The file is read as it comes ([`read_measurements`]: jitter,
//! gaps, restarts); every implementation (the f64 network, the paper's and
//! the exact cubic, the classical predictors, every chip, and the
//! least-squares FIR programs of the fixed-point DSPs) runs along each
//! segment and is scored one step ahead against the next measurement of
//! the same segment and at the instant its answer is used.

use std::path::{Path, PathBuf};

use serde::Serialize;

use std::sync::Arc;

use super::loaded::ChipSet;
use super::{CLASSICAL_ROWS, Common, Report, Source, run_sources, track};
use crate::hardware::chip_file::LoadedChip;
use crate::motion::MeasurementFile;
use crate::motion::measurements::DomainShare;
use crate::net::Network;
use crate::predict::{ClassicalParams, Rho, RhoTable};
use crate::{Error, Result};

/// How the paper's modules are normalised on a measured file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RhoSpec {
    /// These factors for every DOF.
    Fixed(Rho),
    /// `--rho auto` ([`MeasurementFile::auto_rho`]), these factors where a
    /// quantity does not move in the leading samples.
    Auto(Rho),
}

/// A validated run over a measured file.
#[derive(Clone, Debug)]
pub struct MeasuredConfig {
    /// The CSV file.
    pub input: PathBuf,
    /// Accepted sampling jitter, as a fraction of the period.
    pub jitter_tolerance: f64,
    /// Normalisation of the paper's modules.
    pub rho: RhoSpec,
    /// Chip files to run.
    pub chips: Vec<PathBuf>,
    /// Chip descriptions already in memory, run after the files.
    pub loaded_chips: Vec<LoadedChip>,
    /// The trained network.
    pub network: Network,
    /// Time the vision system takes per sample (s).
    pub vision_latency: f64,
    /// Seed of chip instances.
    pub seed: u64,
    /// Emulated instances of each analog part (at least 1).
    pub chips_sampled: usize,
    /// Parameters of the classical predictors.
    pub classical: ClassicalParams,
    /// The unit of `t` when given (`None`: seconds, range-checked).
    pub time_unit: Option<crate::motion::TimeUnit>,
    /// Refuse dropout rows (an empty or NaN value) instead of skipping them.
    pub strict: bool,
}

/// What a report says of the measured file it ran on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputSummary {
    /// The file, as given.
    pub file: String,
    /// Samples read.
    pub samples: usize,
    /// Gaps (steps over 1.5 periods).
    pub gaps: usize,
    /// Restarts of every predictor: one per break (gap, irregular step,
    /// time not increasing).
    pub restarts: usize,
    /// The sampling period, seconds (the median step).
    pub period: f64,
    /// The DOFs of the header (`x,y,z`).
    pub dofs: String,
    /// What the DOFs describe ([`crate::predict::DofSet::object`]: `point
    /// in a plane`, `point in space`, `planar`, `spatial`, `orientation
    /// only`, `partial pose`).
    pub object: &'static str,
    /// The chips' module layout the DOFs run on (`planar`: 9 modules,
    /// `spatial`: 18), padded with constant columns when the DOFs are
    /// neither three nor six.
    pub layout: crate::predict::ObjectKind,
    /// Dropout rows (an empty or NaN value), skipped, each a restart after it.
    pub dropouts: usize,
    /// Warnings for standard error about the sampling (restarts at
    /// irregular steps that left rows unpredicted).
    #[serde(skip)]
    pub warnings: Vec<String>,
    /// SHA-256 of the file's bytes, hashed as it was read.
    pub sha256: Option<String>,
    /// The working range: the largest extent of a linear DOF (mm).
    pub working_range: f64,
    /// `auto` or `fixed`.
    pub rho_choice: String,
    /// The factors used, one per DOF.
    pub rho: RhoTable,
    /// Per DOF, the share of the network's conditioned inputs outside its
    /// training domain with those factors.
    pub out_of_domain: Vec<DomainShare>,
}

/// What a file's DOFs describe, for its header: [`crate::predict::DofSet::object`].
pub fn object_of(dofs: &crate::predict::DofSet) -> &'static str {
    dofs.object()
}

/// Runs every implementation over the file of `config`, reading its chip
/// files here.
pub fn run(config: &MeasuredConfig) -> Result<Report> {
    run_loaded(config, &ChipSet::load(&config.chips))
}

/// [`run`] with `config`'s chip files already read into `chips`.
pub fn run_loaded(config: &MeasuredConfig, chips: &ChipSet) -> Result<Report> {
    if !(config.vision_latency.is_finite() && (0.0..=3600.0).contains(&config.vision_latency)) {
        return Err(Error::option(
            "options",
            crate::CommandOption::VisionLatency,
            format!("{} s: must be between 0 and 3600", config.vision_latency),
        ));
    }
    if !(1..=super::MAX_CHIPS_SAMPLED).contains(&config.chips_sampled) {
        return Err(Error::option(
            "options",
            crate::CommandOption::ChipsSampled,
            format!(
                "{}: between 1 and {} instances",
                config.chips_sampled,
                super::MAX_CHIPS_SAMPLED
            ),
        ));
    }
    let options = crate::motion::ReadOptions {
        tolerance: config.jitter_tolerance,
        time_unit: config.time_unit,
        strict: config.strict,
    };
    let file = crate::motion::read_measurements_with(&config.input, &options)?;
    run_file_loaded(&file, config, chips)
}

/// [`run`] on a file already read.
pub fn run_file(file: &MeasurementFile, config: &MeasuredConfig) -> Result<Report> {
    run_file_loaded(file, config, &ChipSet::load(&config.chips))
}

/// [`run_file`] with the chip files already read into `chips`.
pub fn run_file_loaded(
    file: &MeasurementFile,
    config: &MeasuredConfig,
    chips: &ChipSet,
) -> Result<Report> {
    let (rho, choice) = match config.rho {
        RhoSpec::Fixed(r) => (RhoTable::uniform(file.dofs.len(), r), "fixed"),
        RhoSpec::Auto(r) => (file.auto_rho(r), "auto"),
    };
    rho.validate(&file.source)?;
    let working = file.working_range();
    let ranges: Vec<f64> = file
        .dofs
        .as_slice()
        .iter()
        .enumerate()
        .map(|(i, d)| {
            if d.is_angle() {
                let (lo, hi) = file
                    .samples
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                        (lo.min(s[i]), hi.max(s[i]))
                    });
                hi - lo
            } else {
                working
            }
        })
        .collect();
    let tracks = vec![track::Track {
        name: file.source.clone(),
        dofs: file.dofs,
        period: file.period,
        measured: &file.samples,
        segments: file.segments.clone(),
        truth: track::Truth::Measured,
        ranges,
        rho: rho.clone(),
    }];
    let mut sources = vec![
        Source::NetworkReference,
        Source::PaperCubic,
        Source::ExactCubic,
    ];
    let mut failures = chips.failures();
    sources.extend(chips.loaded().cloned().map(Source::Chip));
    sources.extend(
        config
            .loaded_chips
            .iter()
            .cloned()
            .map(|c| Source::Chip(Arc::new(c))),
    );
    let own = super::own_predictor_sources(&sources);
    sources.extend(CLASSICAL_ROWS.map(Source::Classical));
    sources.extend(own);
    let common = Common {
        network: &config.network,
        vision_latency: config.vision_latency,
        seed: config.seed,
        chips_sampled: config.chips_sampled,
        classical: config.classical,
        profile: false,
    };
    let (implementations, _) = run_sources(&sources, &tracks, &common, &mut failures)?;
    failures.sort_by(|a, b| a.chip_file.cmp(&b.chip_file));
    Ok(Report {
        object: object_of(&file.dofs).to_string(),
        layout: Some(file.dofs.layout()),
        scenarios: vec![file.source.clone()],
        vision_latency: config.vision_latency,
        implementations,
        failures,
        input: Some(InputSummary {
            file: file.source.clone(),
            samples: file.len(),
            gaps: file.gaps(),
            restarts: file.restarts(),
            period: file.period,
            dofs: file.dofs.name(),
            object: object_of(&file.dofs),
            layout: file.dofs.layout(),
            dropouts: file.dropouts(),
            warnings: file.tally().jitter_warning().into_iter().collect(),
            sha256: file.sha256.clone(),
            working_range: working,
            rho_choice: choice.to_string(),
            out_of_domain: file.out_of_domain(&rho),
            rho,
        }),
        profile: None,
    })
}

/// The file name a report shows for `path`.
pub fn display_name(path: &Path) -> String {
    path.display().to_string()
}
