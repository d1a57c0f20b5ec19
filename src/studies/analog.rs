//! The studies only an analog array needs, run over emulated chip
//! instances: the accuracy loss of one instance ([`accuracy_loss`]), its
//! spread over instances ([`monte_carlo`]), its growth as the weights drift
//! with age and when the chips must be reprogrammed ([`drift_study`]), what
//! chip-in-the-loop retraining wins back ([`super::retrain`], beside it), the output error of
//! each non-ideal effect alone ([`error_budget`]) and the modelled cost of
//! one step ([`step_latency`]).
//!
//! Accuracy loss is measured by the harness ([`harness::position_loss`] over
//! a [`ReferencePath`]) against the f64 predictor with the same network on
//! the same windows: the RMS and the largest difference of the position
//! predictions, in % of each DOF's working range (a scenario's
//! `working_range` when given, else the DOF's span over the path), worst DOF
//! and pooled over DOFs. Paths are given as samples (one `Vec` per instant,
//! in [`ObjectKind::dofs`] order, `deployment.period` apart) so that any
//! scenario can be passed; [`crate::motion::scenario::modulated_circle_path`]
//! generates the paper's generic path. The chips are reached only through
//! [`crate::hardware::analog::instances`].

use rayon::prelude::*;
use serde::Serialize;

use crate::hardware::Deployment;
use crate::hardware::analog::AnalogArraySpec;
use crate::hardware::analog::circuit::{age_for_drift_factor, drift_age_factor};
use crate::hardware::analog::instances::{
    BareInstance, BoardInstance, ChipInLoop, DriftCondition, drift_model, effects_alone,
};
use crate::hardware::chip_file::ChipFile;
use crate::hardware::cost::Stage;
use crate::harness::{self, ReferencePath};
use crate::motion::scenario::modulated_circle_path;
use crate::net::{SplitMix64, TrainingSet};
use crate::predict::{ObjectKind, Prediction, Window};
use crate::{Error, Result};

/// The analog array description of `chip`, or an error if it is another
/// kind of part.
pub fn analog_spec(chip: &ChipFile) -> Result<&AnalogArraySpec> {
    chip.part
        .section::<AnalogArraySpec>()
        .ok_or_else(|| Error::Unsupported(format!("{}: not an analog array chip file", chip.name)))
}

/// Mean, 95th percentile (nearest rank) and worst of a figure over chip
/// instances.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// 95th percentile, nearest rank.
    pub p95: f64,
    /// Largest.
    pub worst: f64,
}

impl Spread {
    /// The spread of `values` (all zero for none).
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Spread {
                mean: 0.0,
                p95: 0.0,
                worst: 0.0,
            };
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = ((0.95 * v.len() as f64).ceil() as usize).clamp(1, v.len());
        Spread {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            p95: v[rank - 1],
            worst: v[v.len() - 1],
        }
    }
}

/// Accuracy of one chip instance on one path, against the f64 predictor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AccuracyLoss {
    /// The instance's seed.
    pub seed: u64,
    /// Prediction steps compared.
    pub steps: usize,
    /// RMS position difference, % of the working range, worst DOF.
    pub position_rms_pct: f64,
    /// Largest position difference, % of the working range, any DOF.
    pub position_max_pct: f64,
    /// RMS position difference pooled over every DOF, % of each one's
    /// range (as the conformance suite measures).
    pub position_rms_pooled_pct: f64,
    /// RMS position difference per DOF, % of its working range.
    pub per_dof_rms_pct: Vec<f64>,
    /// Fraction of DAC conversions clipped (conditioned inputs past the
    /// DAC range).
    pub dac_clipped_fraction: f64,
    /// Counted out-of-range events over the path (all stages).
    pub out_of_range_events: u64,
}

pub(super) fn measure(
    board: &mut BoardInstance,
    path: &ReferencePath,
    seed: u64,
) -> Result<AccuracyLoss> {
    let stats = harness::position_loss(board.implementation(), path)?.stats();
    let per_dof: Vec<f64> = stats.per_dof.iter().map(|d| d.rms_pct).collect();
    let counters = board.implementation().counters();
    let out_of_range_events = {
        let mut c = counters.total();
        // Programming clips are a property of the weights, not of the path.
        if let Some(p) = counters.stages.get("program") {
            c.clipped -= p.clipped;
            c.saturations -= p.saturations;
        }
        c.saturations + c.wraps + c.clipped
    };
    Ok(AccuracyLoss {
        position_rms_pooled_pct: stats.rms_pct,
        seed,
        steps: path.windows.len(),
        position_rms_pct: per_dof.iter().copied().fold(0.0, f64::max),
        position_max_pct: stats.max_pct,
        per_dof_rms_pct: per_dof,
        dac_clipped_fraction: board.dac_clipped_fraction(),
        out_of_range_events,
    })
}

/// The accuracy loss of the chip instance of `deployment.seed` on a path.
pub fn accuracy_loss(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
) -> Result<AccuracyLoss> {
    let path = ReferencePath::new(deployment, samples, working_range)?;
    let mut board = BoardInstance::new(analog_spec(chip)?, chip, deployment, deployment.seed)?;
    measure(&mut board, &path, deployment.seed)
}

/// The most emulated chip instances a study takes.
pub const MAX_INSTANCES: usize = 100_000;

/// The seeds of `n` instances drawn from `seed` (each its own stream).
pub fn instance_seeds(seed: u64, n: usize) -> Vec<u64> {
    let mut r = SplitMix64::new(seed);
    (0..n).map(|_| r.next_u64()).collect()
}

/// Accuracy loss over many emulated chip instances.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarloReport {
    /// Part name.
    pub chip: String,
    /// Planar or spatial.
    pub kind: ObjectKind,
    /// Instances sampled.
    pub chips_sampled: usize,
    /// Chips one deployment uses.
    pub chips_used: usize,
    /// Array settles per step.
    pub passes_per_step: usize,
    /// Modelled latency of one step, seconds.
    pub step_seconds: f64,
    /// The stages of one step.
    pub stages: Vec<Stage>,
    /// RMS position loss over instances, % of range.
    pub position_rms_pct: Spread,
    /// Largest position loss over instances, % of range.
    pub position_max_pct: Spread,
    /// RMS position loss pooled over DOFs, over instances, % of range.
    pub position_rms_pooled_pct: Spread,
    /// Largest DAC clipped fraction over instances.
    pub dac_clipped_fraction: f64,
    /// Every instance.
    pub instances: Vec<AccuracyLoss>,
}

/// `chips_sampled` instances, each from its own seed (drawn from
/// `deployment.seed`), on the path `samples`.
pub fn monte_carlo(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
    chips_sampled: usize,
) -> Result<MonteCarloReport> {
    if chips_sampled == 0 || chips_sampled > MAX_INSTANCES {
        return Err(Error::option(
            "monte carlo",
            crate::CommandOption::ChipsSampled,
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    check_study_work(
        "monte carlo",
        &[("instances", chips_sampled as u64)],
        deployment,
        samples,
    )?;
    let path = ReferencePath::new(deployment, samples, working_range)?;
    let spec = analog_spec(chip)?;
    // The stages and the mapping of one step, from the first instance
    // (every instance has the same).
    let (stages, chips_used, passes) = {
        let seed = instance_seeds(deployment.seed, 1)[0];
        let mut board = BoardInstance::new(spec, chip, deployment, seed)?;
        let mut out = Prediction::new(deployment.kind.dofs().len());
        let stages = board
            .implementation()
            .predict(&path.windows[0], &mut out)?
            .stages;
        (stages, board.chips_used(), board.passes_per_step())
    };
    // One task per instance, each from its own precomputed seed and with
    // its own noise stream; results collected in instance order, so the
    // report has the same bits for any thread count.
    let instances = instance_seeds(deployment.seed, chips_sampled)
        .into_par_iter()
        .map(|seed| {
            crate::placement::task_started();
            let mut board = BoardInstance::new(spec, chip, deployment, seed)?;
            measure(&mut board, &path, seed)
        })
        .collect::<Result<Vec<_>>>()?;
    let rms: Vec<f64> = instances.iter().map(|a| a.position_rms_pct).collect();
    let max: Vec<f64> = instances.iter().map(|a| a.position_max_pct).collect();
    let pooled: Vec<f64> = instances
        .iter()
        .map(|a| a.position_rms_pooled_pct)
        .collect();
    Ok(MonteCarloReport {
        chip: chip.name.clone(),
        kind: deployment.kind,
        chips_sampled,
        chips_used,
        passes_per_step: passes,
        step_seconds: stages.iter().map(|s| s.seconds).sum(),
        stages,
        position_rms_pct: Spread::of(&rms),
        position_max_pct: Spread::of(&max),
        position_rms_pooled_pct: Spread::of(&pooled),
        dac_clipped_fraction: instances
            .iter()
            .map(|a| a.dac_clipped_fraction)
            .fold(0.0, f64::max),
        instances,
    })
}

/// The work budget of an analog study ([`crate::work`]): `factors` (the
/// instances, the evaluations of every instance) x the steps of the path x
/// the networks of a step x their weights x what a weight costs on the
/// emulated array ([`crate::hardware::analog::VISIT_COST`]); the steps are the
/// full windows of the path.
pub(super) fn check_study_work(
    what: &str,
    factors: &[(&str, u64)],
    deployment: &Deployment,
    samples: &[Vec<f64>],
) -> Result<()> {
    let mut all = factors.to_vec();
    all.extend([
        (
            "steps",
            samples.len().saturating_sub(crate::predict::WINDOW_LEN - 1) as u64,
        ),
        ("networks", deployment.kind.modules() as u64),
        (
            "weights",
            crate::work::weights_of(&deployment.network.shape()),
        ),
        (
            "visits per emulated weight",
            crate::hardware::analog::VISIT_COST,
        ),
    ]);
    crate::work::check(what, &all)
}

/// Quarter-decade grid points from one hour to 100 years, ends included.
fn age_grid_points() -> u64 {
    let hour = 1.0 / (365.25 * 24.0);
    ((100.0f64 / hour).log10() * 4.0).ceil() as u64 + 1
}

/// The smallest and largest of `rate_scales` and 1 (the interval's own
/// scale): the scales the factor-space search spans.
fn scale_span(rate_scales: &[f64]) -> (f64, f64) {
    rate_scales
        .iter()
        .fold((1.0f64, 1.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)))
}

/// How many times a drift study measures every instance, at most: each of
/// `ages` ages; then, with no `rate_scales`, the interval search (fresh, a
/// grid of quarter decades from one hour to 100 years, 16 bisections);
/// with them, one search in drift-factor space that gives every scale's
/// curve and the interval (fresh, a quarter-decade grid over the factors
/// from one hour at the smallest scale to 100 years at the largest, 1
/// included, 12 bisections per budget of `budgets` and one for the
/// interval's budget). The grid is bounded by the Linear law's span, the
/// widest of the three laws.
pub fn drift_evaluations(ages: usize, rate_scales: &[f64], budgets: usize) -> u64 {
    let grid = age_grid_points();
    if rate_scales.is_empty() {
        return (ages as u64).saturating_add(1 + grid + 16);
    }
    let (lo, hi) = scale_span(rate_scales);
    let spread = if lo > 0.0 && hi.is_finite() {
        ((hi / lo).log10() * 4.0).ceil().clamp(0.0, 1e6) as u64
    } else {
        0
    };
    let curve = (1 + grid + spread).saturating_add(12u64.saturating_mul(budgets as u64 + 1));
    (ages as u64).saturating_add(curve)
}

/// Accuracy loss at one age.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriftPoint {
    /// Years since programming.
    pub age_years: f64,
    /// RMS position loss over instances, % of range.
    pub position_rms_pct: Spread,
}

/// Accuracy loss as the weights drift, and the reprogramming interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriftReport {
    /// Part name.
    pub chip: String,
    /// Instances sampled.
    pub chips_sampled: usize,
    /// The drift model, in words (from the chip file).
    pub model: String,
    /// Loss at each requested age.
    pub points: Vec<DriftPoint>,
    /// The budget on the worst instance's RMS position loss, % of range.
    pub budget_pct: f64,
    /// First age (years) at which the worst instance exceeds the budget:
    /// the reprogramming interval; `None` if not within 100 years.
    pub reprogramming_interval_years: Option<f64>,
    /// The reprogramming interval over drift rate scales (multiplying the
    /// chip file's decay and drift sigmas, under the file's law and at its
    /// operating temperature) and accuracy budgets.
    pub interval_curve: Vec<IntervalPoint>,
}

/// One point of the reprogramming-interval curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IntervalPoint {
    /// Scale of the chip file's drift rates.
    pub drift_rate_scale: f64,
    /// Budget on the worst instance's position RMS loss, % of range.
    pub budget_pct: f64,
    /// First age at which the worst instance exceeds the budget; `None`
    /// if not within 100 years (0 if already over when fresh).
    pub interval_years: Option<f64>,
}

/// The first value of the drift variable `x` (an age, or a drift factor)
/// at which `worst_at(x)` exceeds each of `budgets`: `x = 0` first, then a
/// log grid of quarter decades from `lo` to `hi` (evaluated once and shared
/// by the budgets), then 12 geometric bisections; `Some(0.0)` when over at
/// 0, `None` when not over by `hi`.
fn intervals(
    budgets: &[f64],
    (lo, hi): (f64, f64),
    worst_at: &mut dyn FnMut(f64) -> Result<f64>,
) -> Result<Vec<Option<f64>>> {
    let mut grid: Vec<(f64, f64)> = vec![(0.0, worst_at(0.0)?)];
    for k in 0..=((hi / lo).log10() * 4.0).ceil() as i32 {
        let a = (lo * 10f64.powf(k as f64 / 4.0)).min(hi);
        grid.push((a, worst_at(a)?));
    }
    let mut out = Vec::new();
    for &b in budgets {
        let Some(i) = grid.iter().position(|&(_, w)| w > b) else {
            out.push(None);
            continue;
        };
        if i == 0 {
            out.push(Some(0.0));
            continue;
        }
        let (mut below, mut above) = (grid[i - 1].0, grid[i].0);
        for _ in 0..12 {
            let mid = if below > 0.0 {
                (below * above).sqrt()
            } else {
                0.5 * above
            };
            if worst_at(mid)? > b {
                above = mid;
            } else {
                below = mid;
            }
        }
        out.push(Some(above));
    }
    Ok(out)
}

/// [`drift_study`] plus the reprogramming-interval curve over every
/// (`rate_scales` x `budgets`) pair, all on the same instances and read
/// noise draws.
#[allow(clippy::too_many_arguments)]
pub fn drift_family(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
    ages_years: &[f64],
    budget_pct: f64,
    rate_scales: &[f64],
    budgets: &[f64],
    chips_sampled: usize,
) -> Result<DriftReport> {
    if let Some(r) = rate_scales.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
        return Err(Error::invalid(
            "drift study",
            "rate_scales",
            format!("{r}: a drift rate scale is positive"),
        ));
    }
    if let Some(b) = budgets.iter().find(|b| !(b.is_finite() && **b > 0.0)) {
        return Err(Error::invalid(
            "drift study",
            "budgets",
            format!("{b} % is not a positive budget"),
        ));
    }
    check_drift_args(ages_years, budget_pct, chips_sampled)?;
    check_study_work(
        "drift study",
        &[
            (
                "evaluations",
                drift_evaluations(ages_years.len(), rate_scales, budgets.len()),
            ),
            ("instances", chips_sampled as u64),
        ],
        deployment,
        samples,
    )?;
    let spec = analog_spec(chip)?;
    let path = ReferencePath::new(deployment, samples, working_range)?;
    let mut boards = drift_boards(chip, deployment, chips_sampled)?;
    let mut report = drift_on(
        chip,
        &mut boards,
        &path,
        ages_years,
        budget_pct,
        chips_sampled,
        rate_scales.is_empty(),
    )?;
    if rate_scales.is_empty() {
        return Ok(report);
    }
    // The weights depend on the age and the rate scale only through the
    // drift factor f = age_factor(age) x scale (see `drifted_weight`), so
    // the worst loss is one function of f for every scale: it is searched
    // once over the factors every scale's one hour to 100 years spans, and
    // each scale's interval is the age whose factor reaches the crossing.
    // The reprogramming interval at `budget_pct` is the same search at
    // scale 1, so 1 is in the span and `budget_pct` among the budgets.
    let temperature = spec.drift.operating_temperature_c;
    let factor = |age: f64, scale: f64| drift_age_factor(&spec.drift, age, temperature) * scale;
    let age_at = |f: f64| age_for_drift_factor(&spec.drift, f, temperature);
    let (smallest, largest) = scale_span(rate_scales);
    let hour = 1.0 / (365.25 * 24.0);
    let span = (factor(hour, smallest), factor(100.0, largest));
    let mut worst_at_factor = |f: f64| -> Result<f64> {
        let age_years = age_at(f);
        let l: Vec<f64> = boards
            .par_iter_mut()
            .map(|b| {
                crate::placement::task_started();
                b.set_drift(DriftCondition {
                    age_years,
                    ..DriftCondition::fresh(spec)
                });
                b.reset_noise();
                let seed = b.seed();
                measure(b, &path, seed).map(|a| a.position_rms_pct)
            })
            .collect::<Result<_>>()?;
        Ok(Spread::of(&l).worst)
    };
    let mut searched = budgets.to_vec();
    if !searched.contains(&budget_pct) {
        searched.push(budget_pct);
    }
    let crossings = intervals(&searched, span, &mut worst_at_factor)?;
    let interval_at = |crossing: Option<f64>, scale: f64| match crossing {
        Some(f) if f > 0.0 => Some(age_at(f / scale)).filter(|&a| a <= 100.0),
        other => other,
    };
    let main = searched.iter().position(|&b| b == budget_pct);
    report.reprogramming_interval_years = main.and_then(|i| interval_at(crossings[i], 1.0));
    for &scale in rate_scales {
        for (&b, &crossing) in budgets.iter().zip(&crossings) {
            report.interval_curve.push(IntervalPoint {
                drift_rate_scale: scale,
                budget_pct: b,
                interval_years: interval_at(crossing, scale),
            });
        }
    }
    Ok(report)
}

fn losses_at(boards: &mut [BoardInstance], path: &ReferencePath, age: f64) -> Result<Vec<f64>> {
    boards
        .par_iter_mut()
        .map(|b| {
            crate::placement::task_started();
            b.set_age(age);
            b.reset_noise();
            let seed = b.seed();
            measure(b, path, seed).map(|a| a.position_rms_pct)
        })
        .collect()
}

/// Accuracy loss at `ages_years` over `chips_sampled` instances, and the
/// first age at which the worst instance's RMS loss exceeds `budget_pct`
/// (found on a log grid from one hour to 100 years, then bisected). The
/// same read-noise draws are used at every age, so the curve moves with the
/// drift only.
pub fn drift_study(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
    ages_years: &[f64],
    budget_pct: f64,
    chips_sampled: usize,
) -> Result<DriftReport> {
    check_drift_args(ages_years, budget_pct, chips_sampled)?;
    check_study_work(
        "drift study",
        &[
            ("evaluations", drift_evaluations(ages_years.len(), &[], 0)),
            ("instances", chips_sampled as u64),
        ],
        deployment,
        samples,
    )?;
    let path = ReferencePath::new(deployment, samples, working_range)?;
    let mut boards = drift_boards(chip, deployment, chips_sampled)?;
    drift_on(
        chip,
        &mut boards,
        &path,
        ages_years,
        budget_pct,
        chips_sampled,
        true,
    )
}

/// The checks [`drift_study`] and [`drift_family`] share.
fn check_drift_args(ages_years: &[f64], budget_pct: f64, chips_sampled: usize) -> Result<()> {
    if chips_sampled == 0 || chips_sampled > MAX_INSTANCES {
        return Err(Error::option(
            "drift study",
            crate::CommandOption::ChipsSampled,
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    if !(budget_pct.is_finite() && budget_pct > 0.0) {
        return Err(Error::option(
            "drift study",
            crate::CommandOption::Budget,
            format!("{budget_pct} % is not a positive budget"),
        ));
    }
    if let Some(a) = ages_years.iter().find(|a| !(a.is_finite() && **a >= 0.0)) {
        return Err(Error::invalid(
            "drift study",
            "ages",
            format!("{a} years is not an age"),
        ));
    }
    Ok(())
}

/// The instances of a drift study, built in parallel (each from its own
/// seed, collected in seed order).
fn drift_boards(
    chip: &ChipFile,
    deployment: &Deployment,
    chips_sampled: usize,
) -> Result<Vec<BoardInstance>> {
    let spec = analog_spec(chip)?;
    instance_seeds(deployment.seed, chips_sampled)
        .into_par_iter()
        .map(|s| {
            crate::placement::task_started();
            BoardInstance::new(spec, chip, deployment, s)
        })
        .collect()
}

/// [`drift_study`] on instances already built (fresh or not: each
/// measurement sets its own age).
fn drift_on(
    chip: &ChipFile,
    boards: &mut [BoardInstance],
    path: &ReferencePath,
    ages_years: &[f64],
    budget_pct: f64,
    chips_sampled: usize,
    search_interval: bool,
) -> Result<DriftReport> {
    let spec = analog_spec(chip)?;
    let mut points = Vec::new();
    for &age in ages_years {
        let l = losses_at(boards, path, age)?;
        points.push(DriftPoint {
            age_years: age,
            position_rms_pct: Spread::of(&l),
        });
    }
    let mut worst_at =
        |age: f64| -> Result<f64> { Ok(Spread::of(&losses_at(boards, path, age)?).worst) };
    let interval = if !search_interval {
        None
    } else if worst_at(0.0)? > budget_pct {
        Some(0.0)
    } else {
        let hour = 1.0 / (365.25 * 24.0);
        let grid: Vec<f64> = (0..=((100.0f64 / hour).log10() * 4.0).ceil() as i32)
            .map(|k| (hour * 10f64.powf(k as f64 / 4.0)).min(100.0))
            .collect();
        let mut below = 0.0;
        let mut found = None;
        for &a in &grid {
            if worst_at(a)? > budget_pct {
                found = Some(a);
                break;
            }
            below = a;
        }
        match found {
            None => None,
            Some(mut above) => {
                for _ in 0..16 {
                    let mid = if below > 0.0 {
                        (below * above).sqrt()
                    } else {
                        0.5 * above
                    };
                    if worst_at(mid)? > budget_pct {
                        above = mid;
                    } else {
                        below = mid;
                    }
                }
                Some(above)
            }
        }
    };
    Ok(DriftReport {
        chip: chip.name.clone(),
        chips_sampled,
        model: drift_model(spec),
        points,
        budget_pct,
        reprogramming_interval_years: interval,
        interval_curve: vec![],
    })
}

/// The network-output error of each non-ideality alone.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorBudget {
    /// Part name.
    pub chip: String,
    /// `(effect, RMS output error, max output error)` against the f64
    /// network on the paper's 333 training inputs, every module of one
    /// instance, normalised units; `all` last.
    pub effects: Vec<(String, f64, f64)>,
}

/// The output error each effect of the chip file causes when it is the only
/// one on (the others ideal: 52-bit weights and converters, no noise, no
/// mismatch), then all together, for the instance of `deployment.seed`.
pub fn error_budget(chip: &ChipFile, deployment: &Deployment) -> Result<ErrorBudget> {
    let spec = analog_spec(chip)?;
    let set = TrainingSet::paper();
    let modules = deployment.kind.modules();
    // One task per effect, collected in the order of `effects_alone`.
    let effects = effects_alone(spec)
        .into_par_iter()
        .map(|(name, s)| {
            let mut inst =
                BareInstance::new(&s, chip, &deployment.network, modules, deployment.seed)?;
            let (mut sq, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
            for m in 0..modules {
                for p in &set.patterns {
                    let e = (inst.forward(m, p.inputs, None)
                        - deployment.network.forward(p.inputs))
                    .abs();
                    sq += e * e;
                    max = max.max(e);
                    n += 1;
                }
            }
            Ok((name.to_string(), (sq / n as f64).sqrt(), max))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ErrorBudget {
        chip: chip.name.clone(),
        effects,
    })
}

/// What one prediction step costs on a chip file, and how the networks map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LatencyReport {
    /// Part name.
    pub chip: String,
    /// Planar or spatial.
    pub kind: ObjectKind,
    /// Chips used.
    pub chips_used: usize,
    /// Array settles per step.
    pub passes_per_step: usize,
    /// The mapping in one line.
    pub mapping: String,
    /// The stages of one step.
    pub stages: Vec<Stage>,
    /// Their sum, seconds.
    pub step_seconds: f64,
}

/// The modelled cost of one step of `deployment` on `chip` (from the chip
/// file, not measured on this machine).
pub fn step_latency(chip: &ChipFile, deployment: &Deployment) -> Result<LatencyReport> {
    let mut board = BoardInstance::new(analog_spec(chip)?, chip, deployment, deployment.seed)?;
    let kind = deployment.kind;
    let mut window = Window::new(kind);
    for s in modulated_circle_path(kind, crate::predict::WINDOW_LEN, deployment.period) {
        window.push(&s)?;
    }
    let cost = board
        .implementation()
        .predict(&window, &mut Prediction::new(kind.dofs().len()))?;
    Ok(LatencyReport {
        chip: chip.name.clone(),
        kind,
        chips_used: board.chips_used(),
        passes_per_step: board.passes_per_step(),
        mapping: board.mapping_summary(),
        step_seconds: cost.seconds(),
        stages: cost.stages,
    })
}
