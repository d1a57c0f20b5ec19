//! `report --input`: the harness on a measured file instead of generated
//! scenarios. The file is read as it comes ([`read_measurements_with`]:
//! jitter, gaps, dropouts, restarts, the unit of `t`); every implementation (the f64 network, the paper's and
//! the exact cubic, the classical predictors, every chip, and the
//! least-squares FIR programs of the fixed-point DSPs) runs along each
//! segment and is scored one step ahead against the next measurement of
//! the same segment and at the instant its answer is used.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use std::sync::Arc;

use super::fit::{Fit, FitInputs, FitOn, FitSpec, Param};
use super::loaded::ChipSet;
use super::{CLASSICAL_ROWS, Common, Report, Source, run_sources, track};
use crate::hardware::chip_file::LoadedChip;
use crate::motion::measurements::DomainShare;
use crate::motion::{MeasurementFile, ReadOptions, read_measurements_with};
use crate::net::Network;
use crate::predict::{Method, Rho, RhoTable};
use crate::{Error, Result};
use std::collections::BTreeMap;

/// How the paper's modules are normalised on a measured file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RhoSpec {
    /// These factors for every DOF.
    Fixed(Rho),
    /// `--rho auto` ([`MeasurementFile::auto_rho`]), these factors where a
    /// quantity does not move in the leading samples.
    Auto(Rho),
    /// Fitted by the protocol ([`super::fit`]); these factors (the model's)
    /// where nothing is fitted.
    Fitted(Rho),
}

impl RhoSpec {
    /// The model's factors this choice starts from.
    pub fn given(&self) -> Rho {
        match *self {
            RhoSpec::Fixed(r) | RhoSpec::Auto(r) | RhoSpec::Fitted(r) => r,
        }
    }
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
    /// How every predictor's parameters are chosen (fitted on what, or
    /// given).
    pub fit: FitSpec,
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
    /// What the parameters were fitted on and what was scored.
    pub fit: FitSummary,
}

/// What a measured report fitted and scored.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitSummary {
    /// The fitting data (`the first 50 % of FILE (rows 2-1486)`, another
    /// file, or `nothing (--no-fit)`).
    pub on: String,
    /// The scored data.
    pub scored: String,
    /// Samples scored over.
    pub scored_samples: usize,
    /// Every method's parameters: name, value, unit and how each was set.
    pub params: BTreeMap<&'static str, Vec<Param>>,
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
    let file = read_measurements_with(&config.input, &config.read_options())?;
    run_file_loaded(&file, config, chips)
}

impl MeasuredConfig {
    /// How the measured files (the scored one and a `--fit-on` one) are
    /// read: the jitter tolerance, the unit of `t`, dropouts skipped or
    /// refused.
    pub fn read_options(&self) -> ReadOptions {
        ReadOptions {
            tolerance: self.jitter_tolerance,
            time_unit: self.time_unit,
            strict: self.strict,
        }
    }
}

/// [`run`] on a file already read.
pub fn run_file(file: &MeasurementFile, config: &MeasuredConfig) -> Result<Report> {
    run_file_loaded(file, config, &ChipSet::load(&config.chips))
}

/// [`run_file`] with the chip files already read into `chips`: the
/// parameters fitted ([`super::fit`]) on the data `config.fit` names, then
/// every implementation scored on the rest.
pub fn run_file_loaded(
    file: &MeasurementFile,
    config: &MeasuredConfig,
    chips: &ChipSet,
) -> Result<Report> {
    let (fitting, scored, on, scored_label) = fitting_and_scored(file, config)?;
    let (rho_given, model) = match config.rho {
        RhoSpec::Fixed(r) => (Some(RhoTable::uniform(file.dofs.len(), r)), r),
        RhoSpec::Auto(r) => (Some(fitting.auto_rho(r)), r),
        RhoSpec::Fitted(r) => (None, r),
    };
    let no_fit = config.fit.on == FitOn::Nothing;
    let fit = super::fit::fit(
        &fitting,
        &FitInputs {
            on,
            scored: scored_label,
            network: Some(&config.network),
            model_rho: model,
            rho_given,
            given: config.fit.resolved_given()?,
            no_fit,
            only: None,
        },
    )?;
    let choice = match config.rho {
        RhoSpec::Fixed(_) => "fixed",
        RhoSpec::Auto(_) => "auto",
        RhoSpec::Fitted(_) if no_fit => "model",
        RhoSpec::Fitted(_) => "fitted",
    };
    let rho = fit.rho.clone();
    rho.validate(&file.source)?;
    let mut report = run_scored(&scored, config, chips, &fit)?;
    report.input = Some(InputSummary {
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
        working_range: file.working_range(),
        rho_choice: choice.to_string(),
        out_of_domain: scored.out_of_domain(&rho),
        rho,
        fit: FitSummary {
            on: fit.on.clone(),
            scored: fit.scored.clone(),
            scored_samples: scored.len(),
            params: fit.params.clone(),
        },
    });
    Ok(report)
}

/// The fitting data and the scored data of `file` under `config.fit`, with
/// how the page names each.
fn fitting_and_scored(
    file: &MeasurementFile,
    config: &MeasuredConfig,
) -> Result<(MeasurementFile, MeasurementFile, String, String)> {
    let name = &file.source;
    match &config.fit.on {
        FitOn::Nothing => Ok((
            file.clone(),
            file.clone(),
            super::fit::NOTHING.to_string(),
            format!("all of {name}"),
        )),
        FitOn::File(path) => {
            let (other, on) =
                super::fit::read_fitting_file(path, file.dofs, name, &config.read_options())?;
            Ok((other, file.clone(), on, format!("all of {name}")))
        }
        FitOn::Split(fraction) => {
            let s = super::fit::split(file, *fraction)?;
            Ok((s.fitting, s.scored, s.on, s.scored_label))
        }
    }
}

/// Gives every row the paired interval of its one-step RMS minus the best
/// row's (the lowest position RMS; the lowest orientation RMS on a file
/// without a linear DOF), so the page says "beats" only where the
/// difference is resolved.
fn compare_with_best(rows: &mut [super::ImplementationReport], seed: u64) {
    let key = |r: &super::ImplementationReport| {
        let e = r.error_vs_next.as_ref()?;
        if e.position_rms_mm_ci95.is_some() {
            Some(e.position_rms_mm)
        } else {
            e.orientation_rms_deg
        }
    };
    let Some(best) = (0..rows.len())
        .filter(|&i| key(&rows[i]).is_some_and(f64::is_finite))
        .min_by(|&a, &b| key(&rows[a]).unwrap().total_cmp(&key(&rows[b]).unwrap()))
    else {
        return;
    };
    let best_steps = std::mem::take(&mut rows[best].scored_steps);
    let best_name = rows[best].name.clone();
    // Each row's resampling is its own (seeded alike): in parallel, the
    // same bits.
    rows.par_iter_mut().enumerate().for_each(|(i, r)| {
        if i == best {
            return;
        }
        let (linear, angles) = super::bootstrap::versus(&r.scored_steps, &best_steps, seed);
        if let Some(e) = &mut r.error_vs_next {
            e.versus_best = Some(super::VersusBest {
                best: best_name.clone(),
                position_rms_mm_diff_ci95: linear,
                orientation_rms_deg_diff_ci95: angles,
            });
        }
    });
    rows[best].scored_steps = best_steps;
}

/// Every implementation run over `scored` with the parameters of `fit`,
/// each row saying how its parameters were set.
fn run_scored(
    scored: &MeasurementFile,
    config: &MeasuredConfig,
    chips: &ChipSet,
    fit: &Fit,
) -> Result<Report> {
    let working = scored.working_range();
    let ranges: Vec<f64> = scored
        .dofs
        .as_slice()
        .iter()
        .enumerate()
        .map(|(i, d)| {
            if d.is_angle() {
                let (lo, hi) = scored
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
        name: scored.source.clone(),
        dofs: scored.dofs,
        period: scored.period,
        measured: &scored.samples,
        segments: scored.segments.clone(),
        truth: track::Truth::Measured,
        ranges,
        rho: fit.rho.clone(),
        fir_rho: Some(fit.fir_rho.clone()),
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
        classical: fit.classical,
        profile: false,
    };
    let (mut implementations, _) = run_sources(&sources, &tracks, &common, &mut failures)?;
    for r in &mut implementations {
        let method: Method = r.method.parse().unwrap_or(Method::Network);
        let fir = r.chip_file.is_some() && method != Method::Network;
        r.fit = Some(fit.row(method, fir));
    }
    compare_with_best(&mut implementations, config.seed);
    failures.sort_by(|a, b| a.chip_file.cmp(&b.chip_file));
    Ok(Report {
        object: object_of(&scored.dofs).to_string(),
        layout: Some(scored.dofs.layout()),
        scenarios: vec![scored.source.clone()],
        vision_latency: config.vision_latency,
        implementations,
        failures,
        input: None,
        profile: None,
    })
}

/// The file name a report shows for `path`.
pub fn display_name(path: &Path) -> String {
    path.display().to_string()
}
