//! The deployment harness: scenarios x implementations. For every pair it
//! runs the whole sampled path through the implementation and through the
//! f64 reference, and reports accuracy loss against the reference, error
//! against the clean truth, latency per step from the cost model (with its
//! stages), the latency budget, and the counters.
//!
//! It also owns the measurement the studies above it repeat over chip
//! instances and ages: a [`ReferencePath`] (a path's windows with the f64
//! predictor's predictions on them and each DOF's working range) and
//! [`position_loss`], which runs any [`Implementation`] over it into the
//! harness's own [`metrics::Accumulator`].

pub mod budget;
pub mod metrics;
pub mod pareto;

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use crate::hardware::chip_file::{ChipFile, LoadedChip, Part};
use crate::hardware::{
    self, Counters, Deployment, FloatReference, Implementation, ImplementationInfo, StepCost,
};
use crate::motion::{NoiseDistribution, NoiseLevel, Scenario};
use crate::net::Network;
use crate::predict::{
    ExactCubic, FloatPredictor, ObjectKind, PaperCubic, Prediction, Quantity, Window,
};
use crate::{Error, Result};

pub use metrics::{AccuracyStats, QuantityStats};

/// A path prepared for measuring one implementation after another: every
/// full window of the samples, the f64 predictor's predictions on them, and
/// each DOF's working range.
#[derive(Clone, Debug)]
pub struct ReferencePath {
    /// Every full window, in order.
    pub windows: Vec<Window>,
    /// The f64 predictor's prediction on each window.
    pub reference: Vec<Prediction>,
    /// Position working range of each DOF (mm or degrees).
    pub ranges: Vec<f64>,
}

impl ReferencePath {
    /// Prepares `samples` (one `Vec` per instant, in [`ObjectKind::dofs`]
    /// order, `deployment.period` apart) with `deployment`'s network and
    /// conditioning. The working range is `working_range` when given, else
    /// each DOF's span over the samples.
    pub fn new(
        deployment: &Deployment,
        samples: &[Vec<f64>],
        working_range: Option<&[f64]>,
    ) -> Result<Self> {
        let kind = deployment.kind;
        let dofs = kind.dofs().len();
        if samples.len() < crate::predict::WINDOW_LEN + 1 {
            return Err(Error::invalid(
                "path",
                "samples",
                format!(
                    "{} samples: at least {} are needed for one prediction to compare",
                    samples.len(),
                    crate::predict::WINDOW_LEN + 1
                ),
            ));
        }
        let predictor = FloatPredictor::new(
            &deployment.network,
            deployment.rho.clone(),
            deployment.period,
        )?;
        let mut window = Window::new(kind);
        let mut windows = Vec::new();
        let mut reference = Vec::new();
        let mut lo = vec![f64::INFINITY; dofs];
        let mut hi = vec![f64::NEG_INFINITY; dofs];
        for s in samples {
            window.push(s)?;
            for (i, &v) in s.iter().enumerate() {
                lo[i] = lo[i].min(v);
                hi[i] = hi[i].max(v);
            }
            if window.is_full() {
                let mut p = Prediction::new(dofs);
                predictor.predict(&window, &mut p)?;
                windows.push(window.clone());
                reference.push(p);
            }
        }
        let ranges = match working_range {
            Some(r) if r.len() == dofs => {
                if let Some((i, v)) = r
                    .iter()
                    .enumerate()
                    .find(|(_, v)| !(v.is_finite() && **v > 0.0))
                {
                    return Err(Error::invalid(
                        "path",
                        format!("working_range[{i}]"),
                        format!("{v} is not a positive range"),
                    ));
                }
                r.to_vec()
            }
            Some(r) => {
                return Err(Error::invalid(
                    "path",
                    "working_range",
                    format!("{} ranges for {dofs} DOFs", r.len()),
                ));
            }
            None => lo.iter().zip(&hi).map(|(l, h)| h - l).collect(),
        };
        Ok(ReferencePath {
            windows,
            reference,
            ranges,
        })
    }

    /// The object kind of the windows.
    pub fn kind(&self) -> ObjectKind {
        self.windows[0].kind()
    }
}

/// Runs `imp` over every window of `path` and accumulates its position
/// difference from the f64 reference, in % of each DOF's working range
/// ([`metrics::position_pct`]; a DOF of zero range counts as no
/// difference). The counters are reset first, so afterwards they hold this
/// path's.
pub fn position_loss(
    imp: &mut dyn Implementation,
    path: &ReferencePath,
) -> Result<metrics::Accumulator> {
    imp.reset_counters();
    let dofs = path.kind().dofs();
    let mut acc = metrics::Accumulator::default();
    let mut out = Prediction::new(dofs.len());
    for (w, r) in path.windows.iter().zip(&path.reference) {
        imp.predict(w, &mut out)?;
        for (i, (&dof, &range)) in dofs.iter().zip(&path.ranges).enumerate() {
            let pct = if range > 0.0 {
                metrics::position_pct(out.position[i] - r.position[i], range)
            } else {
                0.0
            };
            acc.add(dof, pct);
        }
    }
    Ok(acc)
}

/// A validated harness run.
#[derive(Clone, Debug)]
pub struct HarnessConfig {
    /// Chip files to run (each becomes one implementation).
    pub chips: Vec<PathBuf>,
    /// Chip descriptions already in memory (a sweep's variants), run after
    /// the files.
    pub loaded_chips: Vec<LoadedChip>,
    /// Scenarios, all of one object kind.
    pub scenarios: Vec<Scenario>,
    /// The trained network.
    pub network: Network,
    /// Sampling period for the run and the budget; each scenario's own when `None`.
    pub period: Option<f64>,
    /// Time the vision system takes per sample (s).
    pub vision_latency: f64,
    /// Seed of chip instances and noise.
    pub seed: u64,
    /// Measurement noise of this distribution, at each scenario's own Table I
    /// level (none by default: accuracy loss is a property of the
    /// arithmetic, measured on clean inputs).
    pub noise: Option<NoiseDistribution>,
    /// Also report the paper's cubic and the exact cubic (in f64) as
    /// reference points.
    pub include_cubic_references: bool,
    /// Emulated instances of each analog part (an `AnalogArray` chip file),
    /// at least 1: instance 0 has `seed` (so 1 gives the single draw), the
    /// others [`instance_seed`]. Digital parts and the references run once.
    pub chips_sampled: usize,
}

/// The most analog instances one harness run takes.
pub const MAX_CHIPS_SAMPLED: usize = 10_000;

/// The seed of analog instance `k` of a run with `seed`: `seed` itself for
/// instance 0, then SplitMix64's output function on `seed + k * golden`
/// (independent streams, the same for any thread count).
pub fn instance_seed(seed: u64, k: usize) -> u64 {
    if k == 0 {
        return seed;
    }
    let mut z = seed.wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The spread of an analog part over its emulated instances.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstanceSpread {
    /// Instances run.
    pub count: usize,
    /// Position RMS loss (pooled over DOFs and scenarios, % of range) of
    /// each instance: mean, 95th percentile (nearest rank) and worst.
    pub position_rms_pct: SpreadStats,
}

/// Mean, 95th percentile (nearest rank) and worst of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpreadStats {
    /// Mean.
    pub mean: f64,
    /// 95th percentile, nearest rank: the `ceil(0.95 n)`-th smallest.
    pub p95: f64,
    /// Largest.
    pub worst: f64,
}

impl SpreadStats {
    /// The statistics of `values` (not empty).
    pub fn of(values: &[f64]) -> SpreadStats {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len().max(1);
        let rank = ((0.95 * n as f64).ceil() as usize).clamp(1, n);
        SpreadStats {
            mean: v.iter().sum::<f64>() / n as f64,
            p95: v.get(rank - 1).copied().unwrap_or(0.0),
            worst: v.last().copied().unwrap_or(0.0),
        }
    }
}

/// One stage of the latency, averaged over the steps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageSummary {
    /// Stage name.
    pub name: String,
    /// Unit that runs it.
    pub unit: String,
    /// Mean cycles per step.
    pub cycles: f64,
    /// Mean seconds per step.
    pub seconds: f64,
    /// Largest seconds in any step.
    pub worst_seconds: f64,
}

/// Latency of one prediction step, from the cost model.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Latency {
    /// Typical (mean) seconds per step.
    pub seconds: f64,
    /// Worst seconds of any step.
    pub worst_seconds: f64,
    /// Mean cycles per step (summed over the units' own clocks).
    pub cycles: f64,
    /// Steps per second at the typical latency.
    pub steps_per_second: Option<f64>,
    /// Whether the implementation has a cost model (the f64 references do not).
    pub modelled: bool,
    /// Stages in order.
    pub stages: Vec<StageSummary>,
}

/// The latency budget of one sampling period.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Budget {
    /// Sampling period (s).
    pub period: f64,
    /// Time the vision system takes (s).
    pub vision_latency: f64,
    /// The predictor's worst-case latency (s).
    pub predictor_latency: f64,
    /// `period - vision_latency - predictor_latency` (s).
    pub slack: f64,
    /// Whether the slack is not negative.
    pub fits: bool,
}

/// Everything measured for one implementation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImplementationReport {
    /// Display name.
    pub name: String,
    /// Chip file it was built from.
    pub chip_file: Option<PathBuf>,
    /// Kind.
    pub kind: hardware::ImplementationKind,
    /// Parts used.
    pub parts: usize,
    /// Arithmetic.
    pub precision: String,
    /// Difference from the f64 network reference.
    pub accuracy_loss: AccuracyStats,
    /// Error against the clean truth.
    pub error_vs_truth: AccuracyStats,
    /// Latency per step.
    pub latency: Latency,
    /// Budget verdict.
    pub budget: Budget,
    /// Counters, summed over every step of every scenario.
    pub counters: Counters,
    /// Notes of the implementation.
    pub notes: Vec<String>,
    /// An analog part run over more than one instance: the spread. The
    /// accuracy keys above then pool every instance's steps (RMS over all
    /// of them, max the largest of any), the counters are summed over the
    /// instances, latency and notes are instance 0's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub instances: Option<InstanceSpread>,
}

/// A chip file that could not be loaded, built or run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// The file.
    pub chip_file: PathBuf,
    /// Why.
    pub error: String,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Object kind.
    pub object: ObjectKind,
    /// Scenario names.
    pub scenarios: Vec<String>,
    /// Vision latency used for every budget.
    pub vision_latency: f64,
    /// One entry per implementation, the float reference first.
    pub implementations: Vec<ImplementationReport>,
    /// Chip files that failed, with the reason.
    pub failures: Vec<Failure>,
}

/// What one implementation produced on one scenario.
struct ScenarioRun {
    loss: metrics::AccuracyAccumulator,
    truth: metrics::AccuracyAccumulator,
    costs: Vec<StepCost>,
    counters: Counters,
    info: ImplementationInfo,
    period: f64,
}

/// How to build an implementation for a scenario.
#[derive(Clone, Debug)]
enum Source {
    NetworkReference,
    PaperCubic,
    ExactCubic,
    Chip(Box<LoadedChip>),
}

impl HarnessConfig {
    /// Checks the configuration.
    pub fn validate(&self) -> Result<ObjectKind> {
        let first = self
            .scenarios
            .first()
            .ok_or_else(|| Error::invalid("options", "scenario", "no scenario to run"))?;
        for s in &self.scenarios {
            if s.object != first.object {
                return Err(Error::invalid(
                    "options",
                    "scenario",
                    format!(
                        "{} is {} but {} is {}: one object kind per report",
                        s.name,
                        s.object.name(),
                        first.name,
                        first.object.name()
                    ),
                ));
            }
        }
        if let Some(p) = self.period
            && !(p.is_finite() && p > 0.0)
        {
            return Err(Error::invalid(
                "options",
                "period",
                format!("{p}: must be positive"),
            ));
        }
        // Up to an hour: beyond it the figure is a typo, not a camera.
        if !(self.vision_latency.is_finite() && (0.0..=3600.0).contains(&self.vision_latency)) {
            return Err(Error::invalid(
                "options",
                "vision_latency",
                format!("{} s: must be between 0 and 3600", self.vision_latency),
            ));
        }
        if !(1..=MAX_CHIPS_SAMPLED).contains(&self.chips_sampled) {
            return Err(Error::invalid(
                "options",
                "chips_sampled",
                format!(
                    "{}: between 1 and {MAX_CHIPS_SAMPLED} instances",
                    self.chips_sampled
                ),
            ));
        }
        Ok(first.object)
    }
}

impl Source {
    /// Instances to run: `chips_sampled` for an analog array, else 1.
    fn instances(&self, chips_sampled: usize) -> usize {
        match self {
            Source::Chip(c) if matches!(c.chip.part, Part::AnalogArray(_)) => chips_sampled,
            _ => 1,
        }
    }
}

/// Runs the harness. Chip files that fail are listed in
/// [`Report::failures`]; the others are still reported.
pub fn run(config: &HarnessConfig) -> Result<Report> {
    let object = config.validate()?;
    let scenarios: Vec<Scenario> = config
        .scenarios
        .iter()
        .map(|s| {
            config
                .period
                .map_or_else(|| Ok(s.clone()), |p| s.with_period(p))
        })
        .collect::<Result<_>>()?;
    let mut sources = vec![Source::NetworkReference];
    if config.include_cubic_references {
        sources.push(Source::PaperCubic);
        sources.push(Source::ExactCubic);
    }
    let mut failures = Vec::new();
    for path in &config.chips {
        match ChipFile::load(path) {
            Ok(c) => sources.push(Source::Chip(Box::new(c))),
            Err(e) => failures.push(Failure {
                chip_file: path.clone(),
                error: e.to_string(),
            }),
        }
    }
    sources.extend(
        config
            .loaded_chips
            .iter()
            .cloned()
            .map(|c| Source::Chip(Box::new(c))),
    );
    // (source, instance, scenario) in a fixed order; the parallel map keeps
    // it, so the result does not depend on the thread count.
    let counts: Vec<usize> = sources
        .iter()
        .map(|s| s.instances(config.chips_sampled))
        .collect();
    let n_scenarios = scenarios.len();
    let triples: Vec<(usize, usize, usize)> = (0..sources.len())
        .flat_map(|i| (0..counts[i]).flat_map(move |k| (0..n_scenarios).map(move |j| (i, k, j))))
        .collect();
    let runs: Vec<Result<ScenarioRun>> = triples
        .par_iter()
        .map(|&(i, k, j)| {
            let seed = instance_seed(config.seed, k);
            run_one(&sources[i], &scenarios[j], config, seed)
        })
        .collect();
    let mut implementations = Vec::new();
    let mut start = 0;
    for (i, source) in sources.iter().enumerate() {
        let len = counts[i] * scenarios.len();
        let mine: Vec<&Result<ScenarioRun>> = runs[start..start + len].iter().collect();
        start += len;
        if let Some(Err(e)) = mine.iter().find(|r| r.is_err()) {
            match source {
                Source::Chip(c) => failures.push(Failure {
                    chip_file: c.path.clone(),
                    error: e.to_string(),
                }),
                _ => {
                    return Err(Error::Unsupported(format!(
                        "the float reference failed: {e}"
                    )));
                }
            }
            continue;
        }
        let ok: Vec<&ScenarioRun> = mine.iter().filter_map(|r| r.as_ref().ok()).collect();
        let mut report = summarise(&ok, config.vision_latency);
        if counts[i] > 1 {
            let per_instance: Vec<f64> = ok
                .chunks(scenarios.len())
                .map(|runs| {
                    let mut loss = metrics::AccuracyAccumulator::default();
                    for r in runs {
                        loss.merge(&r.loss);
                    }
                    loss.stats().position.rms_pct
                })
                .collect();
            let first = summarise(&ok[..scenarios.len()], config.vision_latency);
            report.latency = first.latency;
            report.budget = first.budget;
            report.notes = first.notes;
            report.instances = Some(InstanceSpread {
                count: counts[i],
                position_rms_pct: SpreadStats::of(&per_instance),
            });
        }
        implementations.push(report);
    }
    failures.sort_by(|a, b| a.chip_file.cmp(&b.chip_file));
    Ok(Report {
        object,
        scenarios: scenarios.iter().map(|s| s.name.clone()).collect(),
        vision_latency: config.vision_latency,
        implementations,
        failures,
    })
}

fn build(
    source: &Source,
    scenario: &Scenario,
    config: &HarnessConfig,
    seed: u64,
) -> Result<Box<dyn Implementation>> {
    let rho = scenario.rho_table();
    let period = scenario.period;
    Ok(match source {
        Source::NetworkReference => Box::new(FloatReference::new(
            "float reference (network, f64)",
            FloatPredictor::new(config.network.clone(), rho, period)?,
        )),
        Source::PaperCubic => Box::new(FloatReference::new(
            "paper's cubic (f64)",
            FloatPredictor::new(PaperCubic, rho, period)?,
        )),
        Source::ExactCubic => Box::new(FloatReference::new(
            "exact cubic (f64)",
            FloatPredictor::new(ExactCubic, rho, period)?,
        )),
        Source::Chip(c) => {
            let deployment = Deployment {
                network: config.network.clone(),
                kind: scenario.object,
                period,
                rho,
                seed,
            };
            hardware::build(&c.chip, Some(&c.path), &deployment).map_err(|e| {
                // Name the file once: most models' errors already start with it.
                let path = c.path.display().to_string();
                let text = e.to_string();
                if text.contains(&path) {
                    e
                } else {
                    Error::Unsupported(format!("{path}: {text}"))
                }
            })?
        }
    })
}

fn run_one(
    source: &Source,
    scenario: &Scenario,
    config: &HarnessConfig,
    instance_seed: u64,
) -> Result<ScenarioRun> {
    let mut imp = build(source, scenario, config, instance_seed)?;
    let reference = FloatPredictor::new(
        config.network.clone(),
        scenario.rho_table(),
        scenario.period,
    )?;
    let (level, distribution) = match config.noise {
        Some(d) => (scenario.noise, d),
        None => (NoiseLevel::default(), NoiseDistribution::default()),
    };
    let sampled = scenario.sample(level, distribution, config.seed);
    let dofs = scenario.object.dofs();
    let mut window = Window::new(scenario.object);
    let mut out = Prediction::new(dofs.len());
    let mut expected = Prediction::new(dofs.len());
    let mut loss = metrics::AccuracyAccumulator::default();
    let mut truth = metrics::AccuracyAccumulator::default();
    let mut costs = Vec::new();
    imp.reset_counters();
    for k in 0..sampled.measured.len() {
        window.push(&sampled.measured[k])?;
        if !window.is_full() || k + 1 >= sampled.measured.len() {
            continue;
        }
        let cost = imp.predict(&window, &mut out).map_err(|e| {
            Error::Unsupported(format!("{} on {}: {e}", imp.info().name, scenario.name))
        })?;
        costs.push(cost);
        reference.predict(&window, &mut expected)?;
        for q in Quantity::ALL {
            let got = out.get(q);
            let want = expected.get(q);
            let real = sampled.truth(q, k + 1);
            for (i, &dof) in dofs.iter().enumerate() {
                if !got[i].is_finite() {
                    return Err(Error::Unsupported(format!(
                        "{} gave a non-finite {} of {} on {} at sample {}",
                        imp.info().name,
                        q.name(),
                        dof.name(),
                        scenario.name,
                        k
                    )));
                }
                let range = scenario.working_range[i];
                loss.add(q, dof, got[i] - want[i], range, scenario.period);
                truth.add(q, dof, got[i] - real[i], range, scenario.period);
            }
        }
    }
    Ok(ScenarioRun {
        loss,
        truth,
        costs,
        counters: imp.counters().clone(),
        info: imp.info().clone(),
        period: scenario.period,
    })
}

fn summarise(runs: &[&ScenarioRun], vision_latency: f64) -> ImplementationReport {
    let info = runs[0].info.clone();
    let mut loss = metrics::AccuracyAccumulator::default();
    let mut truth = metrics::AccuracyAccumulator::default();
    let mut counters = Counters::default();
    for r in runs {
        loss.merge(&r.loss);
        truth.merge(&r.truth);
        counters.add(&r.counters);
    }
    let costs: Vec<&StepCost> = runs.iter().flat_map(|r| r.costs.iter()).collect();
    let latency = latency_of(&costs);
    let period = runs.iter().map(|r| r.period).fold(f64::INFINITY, f64::min);
    let slack = period - vision_latency - latency.worst_seconds;
    ImplementationReport {
        name: info.name.clone(),
        chip_file: info.chip_file.clone(),
        kind: info.kind,
        parts: info.parts,
        precision: info.precision.clone(),
        accuracy_loss: loss.stats(),
        error_vs_truth: truth.stats(),
        budget: Budget {
            period,
            vision_latency,
            predictor_latency: latency.worst_seconds,
            slack,
            fits: slack >= 0.0,
        },
        latency,
        counters,
        notes: info.notes,
        instances: None,
    }
}

fn latency_of(costs: &[&StepCost]) -> Latency {
    let n = costs.len().max(1) as f64;
    let modelled = costs.iter().any(|c| !c.stages.is_empty());
    let mut stages: Vec<StageSummary> = Vec::new();
    for c in costs {
        for s in &c.stages {
            match stages
                .iter_mut()
                .find(|x| x.name == s.name && x.unit == s.unit)
            {
                Some(x) => {
                    x.cycles += s.cycles as f64;
                    x.seconds += s.seconds;
                    x.worst_seconds = x.worst_seconds.max(s.seconds);
                }
                None => stages.push(StageSummary {
                    name: s.name.clone(),
                    unit: s.unit.clone(),
                    cycles: s.cycles as f64,
                    seconds: s.seconds,
                    worst_seconds: s.seconds,
                }),
            }
        }
    }
    for s in &mut stages {
        s.cycles /= n;
        s.seconds /= n;
    }
    // (An empty float sum is -0.0; a reference without a cost model takes 0.)
    let seconds = if modelled {
        costs.iter().map(|c| c.seconds()).sum::<f64>() / n
    } else {
        0.0
    };
    let worst_seconds = costs.iter().map(|c| c.seconds()).fold(0.0, f64::max);
    Latency {
        seconds,
        worst_seconds,
        cycles: costs.iter().map(|c| c.cycles() as f64).sum::<f64>() / n,
        steps_per_second: (modelled && seconds > 0.0).then(|| 1.0 / seconds),
        modelled,
        stages,
    }
}

/// The chip files of a directory, or the files given.
pub fn expand_chip_paths(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let files = crate::hardware::chip_file::chip_files_in(p)?;
            if files.is_empty() {
                return Err(Error::invalid(
                    p.display().to_string(),
                    "directory",
                    "holds no .ron chip file",
                ));
            }
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// The default chip directory (`chips/` of the working directory, or of the
/// crate when run from elsewhere with cargo).
pub fn default_chip_dir() -> PathBuf {
    let here = Path::new("chips");
    if here.is_dir() {
        return here.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("chips")
}

/// The chip files named (directories expanded), or every file in the
/// default chip directory when none is named.
pub fn chip_paths_or_default(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    if paths.is_empty() {
        expand_chip_paths(&[default_chip_dir()])
    } else {
        expand_chip_paths(paths)
    }
}
