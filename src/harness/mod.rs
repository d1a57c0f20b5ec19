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

mod bootstrap;
pub mod budget;
pub mod fit;
mod latency;
pub mod loaded;
pub mod measured;
pub mod metrics;
mod observe;
pub mod pareto;
mod sources;
pub(crate) mod track;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use crate::hardware::chip_file::LoadedChip;
use crate::hardware::implementation::MemoryUse;
use crate::hardware::profile::Profile;
use crate::hardware::{
    self, Counters, Deployment, FloatReference, Implementation, ImplementationInfo, StepCost,
};
pub use crate::motion::measurements::ErrorAtUse;
use crate::motion::{NoiseDistribution, NoiseLevel, Scenario};
use crate::net::Network;
use crate::predict::{
    ClassicalParams, ExactCubic, FloatPredictor, GroupParams, HostOperations, Method, ObjectKind,
    PaperCubic, Prediction, Window,
};
use crate::{Error, Result};
use observe::deployment_of;
pub(crate) use sources::run_sources;

pub use loaded::{ChipEntry, ChipSet};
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
    /// The predictor it runs, named as `--method` names it (every chip
    /// runs `network`; a fixed-point DSP's FIR rows their `ls-*` fit).
    pub method: String,
    /// Difference from the f64 network reference.
    pub accuracy_loss: AccuracyStats,
    /// Error against the clean truth (on a measured file: against the next
    /// measurement, positions only).
    pub error_vs_truth: AccuracyStats,
    /// RMS one step ahead of the position error against the truth over
    /// every scored step and every linear DOF, mm (`None` without one).
    pub position_rms_mm: Option<f64>,
    /// The same in % of the linear DOFs' range (`None` without one), never
    /// pooled with the angles as `error_vs_truth.position` is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_rms_pct: Option<f64>,
    /// The same over the angle DOFs, degrees (`None` without angles).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_rms_deg: Option<f64>,
    /// A measured file: the error against the next measurement.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_vs_next: Option<ErrorVsNext>,
    /// A measured file: how the row's parameters were set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit: Option<fit::RowFit>,
    /// A measured file: each scored step's squared errors (the instances
    /// summed), for the paired intervals ([`bootstrap::versus`]).
    #[serde(skip)]
    pub(crate) scored_steps: Vec<(usize, track::PositionSums)>,
    /// The error at the instant the answer is used (docs/real-data.md): the
    /// prediction `K = ceil((vision + worst latency) / T)` periods ahead
    /// (at least 1) against the truth then; the f64 references and the
    /// classical predictors take no latency of their own.
    pub error_at_use: ErrorAtUse,
    /// Arithmetic operations per step counted on the host (the references
    /// and classical predictors; a chip's cost is its latency).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub host_operations: Option<HostOperations>,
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
    /// The chip file the row was built from, as the run loaded it (shared
    /// with the run's other rows of the same file; `None` for a reference).
    #[serde(skip)]
    pub chip: Option<Arc<LoadedChip>>,
    /// The memories the implementation was built into (instance 0's).
    #[serde(skip)]
    pub memory: Vec<MemoryUse>,
}

impl ImplementationReport {
    /// The one-step position error in % of the working range over the
    /// linear DOFs (as the mm), else over the angles (orientation only).
    pub fn error_position_pct(&self) -> f64 {
        self.position_rms_pct
            .unwrap_or(self.error_vs_truth.position.rms_pct)
    }

    /// Whether it runs the network (every chip does; a DSP's FIR rows run
    /// their `ls-*` fit): the rows whose loss is what a part's arithmetic
    /// costs, which the Pareto front and the verdict weigh.
    pub fn runs_network(&self) -> bool {
        self.method == Method::Network.name()
    }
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
    /// What the object is: a scenario's kind (`planar`, `spatial`), or on a
    /// measured file what its DOFs describe (`point in space`, ...:
    /// [`crate::predict::DofSet::object`]).
    pub object: String,
    /// On a measured file, the chips' module layout its DOFs run on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layout: Option<ObjectKind>,
    /// Scenario names.
    pub scenarios: Vec<String>,
    /// Vision latency used for every budget.
    pub vision_latency: f64,
    /// One entry per implementation: the float reference first, then the
    /// cubic references, the chips, the classical predictors, and last the
    /// least-squares FIR programs of each fixed-point DSP.
    pub implementations: Vec<ImplementationReport>,
    /// Chip files that failed, with the reason.
    pub failures: Vec<Failure>,
    /// `report --input`: the measured file run instead of scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input: Option<measured::InputSummary>,
    /// The fixed-point profile observed over the run's windows, when it was
    /// asked for ([`run_loaded`]); the report's page shows it.
    #[serde(skip)]
    pub profile: Option<Profile>,
}

/// Error against the next measurement of a measured file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorVsNext {
    /// RMS over every scored step and every position (linear) DOF of the
    /// prediction minus the next measurement, in the file's unit (mm).
    pub position_rms_mm: f64,
    /// The 95 % interval of `position_rms_mm` (a block bootstrap over the
    /// scored steps, [`bootstrap`]); `None` without a linear DOF.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_rms_mm_ci95: Option<[f64; 2]>,
    /// The same in % of the working range.
    pub position_rms_pct: f64,
    /// RMS over the angle DOFs, degrees (differences wrapped).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_rms_deg: Option<f64>,
    /// Its 95 % interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_rms_deg_ci95: Option<[f64; 2]>,
    /// Steps scored (a prediction whose next sample lies past a break is not).
    pub steps: usize,
    /// The paired comparison with the report's best row (the lowest
    /// position RMS, or orientation RMS without a linear DOF) on a
    /// measured file; `None` for the best row itself and on scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub versus_best: Option<VersusBest>,
}

/// How far a row's one-step RMS lies above the best row's, as a 95 %
/// interval of the paired difference (both rows resampled on the same
/// blocks of steps, [`bootstrap::versus`]): an interval wholly above 0
/// means the best row beats this one on this file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VersusBest {
    /// The best row's name.
    pub best: String,
    /// The interval of this row's position RMS minus the best's, mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_rms_mm_diff_ci95: Option<[f64; 2]>,
    /// The same for the orientation RMS, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_rms_deg_diff_ci95: Option<[f64; 2]>,
}

/// How to build an implementation for a track.
#[derive(Clone, Debug)]
pub(crate) enum Source {
    NetworkReference,
    PaperCubic,
    ExactCubic,
    /// A classical predictor other than the paper's modules, in f64 on the host.
    Classical(Method),
    Chip(Arc<LoadedChip>),
    /// A predictor other than the network that the part programs for
    /// itself (a fixed-point DSP's least-squares FIR programs): one of its
    /// kind's `PartKind::predictors`.
    ChipMethod(Arc<LoadedChip>, Method),
}

/// The rows of the predictors other than the network that the parts of
/// `chips` run themselves (a fixed-point DSP's FIR programs), chip by chip,
/// in the order their kinds list them.
pub(crate) fn own_predictor_sources(chips: &[Source]) -> Vec<Source> {
    chips
        .iter()
        .filter_map(|s| match s {
            Source::Chip(c) => Some(c),
            _ => None,
        })
        .flat_map(|c| {
            c.chip
                .part
                .kind()
                .predictors()
                .into_iter()
                .filter(|&m| m != Method::Network)
                .map(|m| Source::ChipMethod(c.clone(), m))
        })
        .collect()
}

/// The classical predictors a report shows beside the paper's cubic and the
/// exact cubic (which run as f64 references): the registry's
/// ([`Method::CLASSICAL`]).
pub const CLASSICAL_ROWS: [Method; Method::CLASSICAL.len()] = Method::CLASSICAL;

impl HarnessConfig {
    /// Each scenario at the run's period (when one is set, else its own):
    /// the one place the period is applied, for the run, its work estimate,
    /// its step count and its metadata.
    pub fn scenarios_as_run(&self) -> Result<Vec<Scenario>> {
        self.scenarios
            .iter()
            .map(|s| {
                self.period
                    .map_or_else(|| Ok(s.clone()), |p| s.with_period(p))
            })
            .collect()
    }

    /// Each scenario as the run predicts from it: [`Self::scenarios_as_run`],
    /// sampled with the run's noise (none by default) and seed.
    pub fn sampled_scenarios(&self) -> Result<Vec<(Scenario, crate::motion::Sampled)>> {
        self.scenarios_as_run()?
            .into_iter()
            .map(|s| {
                let (level, distribution) = match self.noise {
                    Some(d) => (s.noise, d),
                    None => (NoiseLevel::default(), NoiseDistribution::default()),
                };
                let sampled = s.sample(level, distribution, self.seed);
                Ok((s, sampled))
            })
            .collect()
    }

    /// Checks the configuration.
    pub fn validate(&self) -> Result<ObjectKind> {
        let first = self.scenarios.first().ok_or_else(|| {
            Error::option(
                "options",
                crate::CommandOption::Scenario,
                "no scenario to run",
            )
        })?;
        for s in &self.scenarios {
            if s.object != first.object {
                return Err(Error::option(
                    "options",
                    crate::CommandOption::Scenario,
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
            return Err(Error::option(
                "options",
                crate::CommandOption::Period,
                format!("{p}: must be positive"),
            ));
        }
        // Up to an hour: beyond it the figure is a typo, not a camera.
        if !(self.vision_latency.is_finite() && (0.0..=3600.0).contains(&self.vision_latency)) {
            return Err(Error::option(
                "options",
                crate::CommandOption::VisionLatency,
                format!("{} s: must be between 0 and 3600", self.vision_latency),
            ));
        }
        if !(1..=MAX_CHIPS_SAMPLED).contains(&self.chips_sampled) {
            return Err(Error::option(
                "options",
                crate::CommandOption::ChipsSampled,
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
    /// Instances to run: as many as the part's kind draws of
    /// `chips_sampled` (a reference, and a part's own predictor, run once).
    fn instances(&self, chips_sampled: usize) -> usize {
        match self {
            Source::Chip(c) => c.chip.part.kind().instances(chips_sampled),
            _ => 1,
        }
    }

    /// The chip file the source was built from, if any.
    fn chip(&self) -> Option<&Arc<LoadedChip>> {
        match self {
            Source::Chip(c) | Source::ChipMethod(c, _) => Some(c),
            _ => None,
        }
    }
}

/// Runs the harness over `config`'s chip files, read here. Chip files that
/// fail are listed in [`Report::failures`]; the others are still reported.
pub fn run(config: &HarnessConfig) -> Result<Report> {
    run_loaded(config, &ChipSet::load(&config.chips), false)
}

/// [`run`] with `config`'s chip files already read into `chips` (the
/// command's one read of them); with `profile`, the fixed-point profile of
/// every chip row is observed over the windows the run predicts from
/// ([`Report::profile`]).
pub fn run_loaded(config: &HarnessConfig, chips: &ChipSet, profile: bool) -> Result<Report> {
    let object = config.validate()?;
    let (scenarios, sampled): (Vec<Scenario>, Vec<crate::motion::Sampled>) =
        config.sampled_scenarios()?.into_iter().unzip();
    let tracks: Vec<track::Track> = scenarios
        .iter()
        .zip(&sampled)
        .map(|(s, sampled)| track::Track {
            name: s.name.clone(),
            dofs: s.object.into(),
            period: s.period,
            measured: &sampled.measured,
            segments: std::iter::once(0..sampled.measured.len()).collect(),
            truth: track::Truth::Clean(sampled),
            ranges: s.working_range.clone(),
            rho: s.rho_table(),
            fir_rho: None,
        })
        .collect();
    let mut sources = vec![Source::NetworkReference];
    if config.include_cubic_references {
        sources.push(Source::PaperCubic);
        sources.push(Source::ExactCubic);
    }
    let mut failures = chips.failures();
    sources.extend(chips.loaded().cloned().map(Source::Chip));
    sources.extend(
        config
            .loaded_chips
            .iter()
            .cloned()
            .map(|c| Source::Chip(Arc::new(c))),
    );
    if config.include_cubic_references {
        // After the chips, so the rows before them stay where they were;
        // the parts' own predictors (the DSPs' FIR programs) last.
        let own = own_predictor_sources(&sources);
        sources.extend(CLASSICAL_ROWS.map(Source::Classical));
        sources.extend(own);
    }
    let common = Common {
        network: &config.network,
        vision_latency: config.vision_latency,
        seed: config.seed,
        chips_sampled: config.chips_sampled,
        // The generated scenarios keep one set for every DOF.
        classical: ClassicalParams::uniform(GroupParams::LINEAR),
        profile,
    };
    let (mut implementations, profile) = run_sources(&sources, &tracks, &common, &mut failures)?;
    for r in &mut implementations {
        // The truth here is the clean path, not a next measurement.
        r.error_vs_next = None;
    }
    failures.sort_by(|a, b| a.chip_file.cmp(&b.chip_file));
    Ok(Report {
        object: object.name().to_string(),
        layout: None,
        scenarios: scenarios.iter().map(|s| s.name.clone()).collect(),
        vision_latency: config.vision_latency,
        implementations,
        failures,
        input: None,
        profile,
    })
}

/// What every run of a report shares.
pub(crate) struct Common<'a> {
    pub network: &'a Network,
    pub vision_latency: f64,
    pub seed: u64,
    pub chips_sampled: usize,
    pub classical: ClassicalParams,
    /// Observe the fixed-point profile of every chip row.
    pub profile: bool,
}

impl Source {
    /// The predictor it runs, as `--method` names it (a chip runs the network).
    fn method(&self) -> Method {
        match self {
            Source::NetworkReference | Source::Chip(_) => Method::Network,
            Source::PaperCubic => Method::Cubic,
            Source::ExactCubic => Method::ExactCubic,
            Source::Classical(m) | Source::ChipMethod(_, m) => *m,
        }
    }
}

fn build(
    source: &Source,
    track: &track::Track,
    common: &Common,
    seed: u64,
) -> Result<track::Runner> {
    let rho = track.rho.clone();
    let period = track.period;
    let imp: Box<dyn Implementation> = match source {
        Source::NetworkReference => Box::new(FloatReference::new(
            "float reference (network, f64)",
            FloatPredictor::new(common.network.clone(), rho, period)?,
        )),
        Source::PaperCubic => Box::new(FloatReference::new(
            "paper's cubic (f64)",
            FloatPredictor::new(PaperCubic, rho, period)?,
        )),
        Source::ExactCubic => Box::new(FloatReference::new(
            "exact cubic (f64)",
            FloatPredictor::new(ExactCubic, rho, period)?,
        )),
        Source::Classical(method) => {
            return Ok(track::Runner::Classical {
                method: *method,
                params: common.classical,
                info: ImplementationInfo {
                    name: format!("{} (f64, host)", method.title()),
                    chip_file: None,
                    kind: hardware::ImplementationKind::REFERENCE,
                    parts: 0,
                    precision: "f64".into(),
                    tolerance: hardware::Tolerance::EXACT,
                    notes: vec![],
                },
            });
        }
        Source::ChipMethod(c, method) => {
            let mut deployment = deployment_of(track, common, seed);
            if let Some(rho) = &track.fir_rho {
                deployment.rho = observe::padded_rho(rho, deployment.kind);
            }
            let own =
                c.chip
                    .part
                    .kind()
                    .build_predictor(&c.chip, Some(&c.path), *method, &deployment)?;
            return Ok(track::Runner::Fir(own));
        }
        Source::Chip(c) => {
            let deployment = deployment_of(track, common, seed);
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
    };
    Ok(track::Runner::Implementation(imp))
}

/// `source` over `track`; `observe`: keep the windows of its one-step pass
/// (for the profile).
fn run_one(
    source: &Source,
    track: &track::Track,
    common: &Common,
    instance_seed: u64,
    observe: bool,
) -> Result<track::TrackRun> {
    let runner = build(source, track, common, instance_seed)?;
    let reference = FloatPredictor::new(common.network.clone(), track.rho.clone(), track.period)?;
    track::run_track(runner, track, &reference, common.vision_latency, observe)
}

fn summarise(
    runs: &[&track::TrackRun],
    vision_latency: f64,
    method: Method,
    network_shape: &[usize],
) -> ImplementationReport {
    let info = runs[0].info.clone();
    let mut loss = metrics::AccuracyAccumulator::default();
    let mut truth = metrics::AccuracyAccumulator::default();
    let mut counters = Counters::default();
    let mut next = track::PositionSums::default();
    let mut at_use = track::PositionSums::default();
    for r in runs {
        loss.merge(&r.loss);
        truth.merge(&r.truth);
        counters.add(&r.counters);
        next.merge(&r.next);
        at_use.merge(&r.at_use);
    }
    let costs: Vec<&StepCost> = runs.iter().flat_map(|r| r.costs.iter()).collect();
    let latency = latency::latency_of(&costs);
    let period = runs.iter().map(|r| r.period).fold(f64::INFINITY, f64::min);
    let slack = period - vision_latency - latency.worst_seconds;
    let has_linear = next.linear_n > 0;
    ImplementationReport {
        name: info.name.clone(),
        chip_file: info.chip_file.clone(),
        kind: info.kind,
        parts: info.parts,
        precision: info.precision.clone(),
        method: method.name().to_string(),
        accuracy_loss: loss.stats(),
        error_vs_truth: truth.stats(),
        position_rms_mm: has_linear.then(|| next.linear_rms()),
        position_rms_pct: has_linear.then(|| next.linear_rms_pct()),
        orientation_rms_deg: next.angle_rms(),
        fit: None,
        scored_steps: Vec::new(),
        error_vs_next: Some(ErrorVsNext {
            position_rms_mm: next.linear_rms(),
            position_rms_mm_ci95: None,
            position_rms_pct: next.linear_rms_pct(),
            orientation_rms_deg: next.angle_rms(),
            orientation_rms_deg_ci95: None,
            versus_best: None,
            steps: next.steps,
        }),
        error_at_use: ErrorAtUse {
            delay_seconds: runs
                .iter()
                .map(|r| r.use_periods as f64 * r.period)
                .fold(0.0, f64::max),
            position_rms_mm: at_use.linear_rms(),
            position_rms_pct: at_use.linear_rms_pct(),
            orientation_rms_deg: at_use.angle_rms(),
        },
        // The f64 rows count their operations on the host; a chip's cost
        // (a network or a FIR program) is its latency.
        host_operations: (info.kind == hardware::ImplementationKind::REFERENCE)
            .then(|| method.host_operations(network_shape, runs[0].dofs)),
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
        chip: None,
        memory: runs[0].memory.clone(),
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
    shipped_chip_dir()
}

/// The chip directory of the checkout the binary was built from: where
/// [`default_chip_dir`] looks when the working directory has no `chips/`,
/// and what a page names as `chips/`.
pub fn shipped_chip_dir() -> PathBuf {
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
