//! What users ask of the analog part: how much accuracy the predictor loses
//! on it ([`accuracy_loss`]), how that spreads over chip instances
//! ([`monte_carlo`]), how it grows as the weights drift with age and when
//! the chips must be reprogrammed ([`drift_study`]), and how much
//! chip-in-the-loop retraining wins back ([`retrain`]).
//!
//! Accuracy loss is measured against the f64 predictor with the same
//! network on the same windows: the RMS and the largest difference of the
//! position predictions, in % of each DOF's working range (a scenario's
//! `working_range` when given, else the DOF's span over the path), worst DOF
//! and pooled over DOFs. Paths are given as samples (one `Vec` per instant,
//! in [`ObjectKind::dofs`] order, `deployment.period` apart) so that any
//! scenario can be passed; [`modulated_circle`] generates the paper's
//! generic path.

use serde::Serialize;

use super::AnalogArraySpec;
use super::board::{EtannBoard, build_board};
use super::circuit::ChipInstance;
use super::mapping::plan;
use crate::hardware::Implementation;
use crate::hardware::chip_file::{ChipFile, Part};
use crate::hardware::cost::Stage;
use crate::hardware::host::Hosted;
use crate::hardware::planner::Deployment;
use crate::net::{Network, SplitMix64, TrainingSet};
use crate::predict::{FloatPredictor, ObjectKind, Prediction, Window};
use crate::{Error, Result};

/// The paper's planar generic path (Fig. 6), `steps` samples `period` apart:
/// `x = r cos th`, `y = r sin th`, `r = R cos 2 th`, `R = 200 mm`, `th`
/// advancing at 30 degrees per second, the object turning at the same rate.
/// Spatial adds `z = -r sin th` and turns about its other two axes at 20
/// and 10 degrees per second.
pub fn modulated_circle(kind: ObjectKind, steps: usize, period: f64) -> Vec<Vec<f64>> {
    const R_MM: f64 = 200.0;
    const RATE_DEG_S: f64 = 30.0;
    (0..steps)
        .map(|k| {
            let t = k as f64 * period;
            let th_deg = RATE_DEG_S * t;
            let th = th_deg.to_radians();
            let r = R_MM * (2.0 * th).cos();
            match kind {
                ObjectKind::Planar => vec![r * th.cos(), r * th.sin(), th_deg],
                ObjectKind::Spatial => vec![
                    r * th.cos(),
                    r * th.sin(),
                    -r * th.sin(),
                    th_deg,
                    20.0 * t,
                    10.0 * t,
                ],
            }
        })
        .collect()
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

impl AccuracyLoss {
    /// The figures as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Instance {}: {} steps, position loss vs f64 {:.4} % RMS (worst DOF), {:.4} % max of the range; per DOF RMS {:?} %.\n",
            self.seed,
            self.steps,
            self.position_rms_pct,
            self.position_max_pct,
            self.per_dof_rms_pct
                .iter()
                .map(|x| (x * 1e4).round() / 1e4)
                .collect::<Vec<_>>()
        );
        if self.dac_clipped_fraction > 0.0 {
            s += &format!(
                "Warning: {:.2} % of DAC conversions clipped (conditioned inputs past the DAC range).\n",
                self.dac_clipped_fraction * 100.0
            );
        }
        s
    }
}

/// A path prepared for repeated measurement: its windows and the float
/// predictor's predictions on them.
struct PreparedPath {
    windows: Vec<Window>,
    reference: Vec<Prediction>,
    ranges: Vec<f64>,
}

fn prepare(
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
) -> Result<PreparedPath> {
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
    Ok(PreparedPath {
        windows,
        reference,
        ranges,
    })
}

fn measure(board: &mut Hosted<EtannBoard>, path: &PreparedPath, seed: u64) -> Result<AccuracyLoss> {
    board.reset_counters();
    let dofs = path.ranges.len();
    let mut sum_sq = vec![0.0; dofs];
    let mut max_pct = 0.0f64;
    let mut out = Prediction::new(dofs);
    for (w, r) in path.windows.iter().zip(&path.reference) {
        board.predict(w, &mut out)?;
        for (i, (sq, &range)) in sum_sq.iter_mut().zip(&path.ranges).enumerate() {
            if range > 0.0 {
                let pct = (out.position[i] - r.position[i]).abs() / range * 100.0;
                *sq += pct * pct;
                max_pct = max_pct.max(pct);
            }
        }
    }
    let n = path.windows.len() as f64;
    let per_dof: Vec<f64> = sum_sq.iter().map(|s| (s / n).sqrt()).collect();
    let pooled = (sum_sq.iter().sum::<f64>() / (n * dofs as f64)).sqrt();
    Ok(AccuracyLoss {
        position_rms_pooled_pct: pooled,
        seed,
        steps: path.windows.len(),
        position_rms_pct: per_dof.iter().copied().fold(0.0, f64::max),
        position_max_pct: max_pct,
        per_dof_rms_pct: per_dof,
        dac_clipped_fraction: board.accelerator().dac_clipped_fraction(),
        out_of_range_events: {
            let mut c = board.counters().total();
            // Programming clips are a property of the weights, not of the path.
            if let Some(p) = board.counters().stages.get("program") {
                c.clipped -= p.clipped;
                c.saturations -= p.saturations;
            }
            c.saturations + c.wraps + c.clipped
        },
    })
}

fn spec_of(chip: &ChipFile) -> Result<&AnalogArraySpec> {
    match &chip.part {
        Part::AnalogArray(s) => Ok(s),
        _ => Err(Error::Unsupported(format!(
            "{}: not an analog array chip file",
            chip.name
        ))),
    }
}

fn board_for(chip: &ChipFile, deployment: &Deployment, seed: u64) -> Result<Hosted<EtannBoard>> {
    let d = Deployment {
        seed,
        ..deployment.clone()
    };
    build_board(spec_of(chip)?, chip, None, &d)
}

/// The accuracy loss of the chip instance of `deployment.seed` on a path.
pub fn accuracy_loss(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
) -> Result<AccuracyLoss> {
    let path = prepare(deployment, samples, working_range)?;
    let mut board = board_for(chip, deployment, deployment.seed)?;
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
        return Err(Error::invalid(
            "monte carlo",
            "chips_sampled",
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    let path = prepare(deployment, samples, working_range)?;
    let mut instances = Vec::with_capacity(chips_sampled);
    let mut stages = Vec::new();
    let mut chips_used = 0;
    let mut passes = 0;
    for seed in instance_seeds(deployment.seed, chips_sampled) {
        let mut board = board_for(chip, deployment, seed)?;
        if stages.is_empty() {
            let mut out = Prediction::new(deployment.kind.dofs().len());
            stages = board.predict(&path.windows[0], &mut out)?.stages;
            chips_used = board.accelerator().mapping().chips;
            passes = board.accelerator().mapping().phases;
        }
        instances.push(measure(&mut board, &path, seed)?);
    }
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

impl MonteCarloReport {
    /// The report as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "## {}: accuracy loss over {} emulated chip instances ({})\n\n",
            self.chip,
            self.chips_sampled,
            self.kind.name()
        );
        s += &format!(
            "{} chip(s), {} array settles per step, {:.1} us per step.\n\n",
            self.chips_used,
            self.passes_per_step,
            self.step_seconds * 1e6
        );
        s += "| position loss vs f64, % of range | mean | p95 | worst |\n|---|---|---|---|\n";
        for (name, sp) in [
            ("RMS (worst DOF)", &self.position_rms_pct),
            ("RMS (pooled over DOFs)", &self.position_rms_pooled_pct),
            ("max", &self.position_max_pct),
        ] {
            s += &format!(
                "| {name} | {:.4} | {:.4} | {:.4} |\n",
                sp.mean, sp.p95, sp.worst
            );
        }
        if self.dac_clipped_fraction > 0.0 {
            s += &format!(
                "\nWarning: up to {:.2} % of DAC conversions clipped.\n",
                self.dac_clipped_fraction * 100.0
            );
        }
        s += "\n| stage | unit | seconds |\n|---|---|---|\n";
        for st in &self.stages {
            s += &format!("| {} | {} | {:.3e} |\n", st.name, st.unit, st.seconds);
        }
        s
    }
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
}

fn losses_at(boards: &mut [Hosted<EtannBoard>], path: &PreparedPath, age: f64) -> Result<Vec<f64>> {
    boards
        .iter_mut()
        .map(|b| {
            let inst = b.accelerator_mut().instance_mut();
            inst.set_age(age);
            inst.reset_noise();
            let seed = inst.seed();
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
    if chips_sampled == 0 || chips_sampled > MAX_INSTANCES {
        return Err(Error::invalid(
            "drift study",
            "chips_sampled",
            format!("{chips_sampled} instances: between 1 and {MAX_INSTANCES}"),
        ));
    }
    if !(budget_pct.is_finite() && budget_pct > 0.0) {
        return Err(Error::invalid(
            "drift study",
            "budget",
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
    let spec = spec_of(chip)?;
    let path = prepare(deployment, samples, working_range)?;
    let mut boards = instance_seeds(deployment.seed, chips_sampled)
        .into_iter()
        .map(|s| board_for(chip, deployment, s))
        .collect::<Result<Vec<_>>>()?;
    let mut points = Vec::new();
    for &age in ages_years {
        let l = losses_at(&mut boards, &path, age)?;
        points.push(DriftPoint {
            age_years: age,
            position_rms_pct: Spread::of(&l),
        });
    }
    let mut worst_at =
        |age: f64| -> Result<f64> { Ok(Spread::of(&losses_at(&mut boards, &path, age)?).worst) };
    let interval = if worst_at(0.0)? > budget_pct {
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
        model: format!(
            "{:?}: weights shrink by {} and shift randomly by sigma {} (per synapse) and {} (per column) of full scale at one year",
            spec.drift.law,
            spec.drift.decay_at_one_year,
            spec.drift.synapse_sigma_fs_at_one_year,
            spec.drift.column_sigma_fs_at_one_year,
        ),
        points,
        budget_pct,
        reprogramming_interval_years: interval,
    })
}

impl DriftReport {
    /// The report as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "## {}: weight drift over {} chip instances\n\nModel (assumed): {}.\n\n| age (years) | mean RMS loss % | p95 | worst |\n|---|---|---|---|\n",
            self.chip, self.chips_sampled, self.model
        );
        for p in &self.points {
            s += &format!(
                "| {} | {:.4} | {:.4} | {:.4} |\n",
                p.age_years,
                p.position_rms_pct.mean,
                p.position_rms_pct.p95,
                p.position_rms_pct.worst
            );
        }
        s += &match self.reprogramming_interval_years {
            Some(0.0) => format!(
                "\nAlready over the {:.3} % budget when freshly programmed.\n",
                self.budget_pct
            ),
            Some(a) => format!(
                "\nReprogram every {:.3} years ({:.1} days): the worst instance's RMS loss first exceeds {:.3} % then.\n",
                a,
                a * 365.25,
                self.budget_pct
            ),
            None => format!(
                "\nThe worst instance stays within {:.3} % for 100 years.\n",
                self.budget_pct
            ),
        };
        s
    }
}

/// How to retrain with the chip in the loop.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RetrainSettings {
    /// Chip instances whose forward pass the tuning runs through.
    pub tuning_chips: usize,
    /// Other instances the result is measured on.
    pub held_out_chips: usize,
    /// Passes over the paper's 333 training patterns.
    pub epochs: usize,
    /// Learning rate of the mean gradient of a batch.
    pub learning_rate: f64,
    /// Patterns between two re-programmings of the chips.
    pub batch: usize,
    /// Seed of the presentation order (instances come from the deployment's).
    pub seed: u64,
}

impl Default for RetrainSettings {
    fn default() -> Self {
        RetrainSettings {
            tuning_chips: 4,
            held_out_chips: 8,
            epochs: 40,
            learning_rate: 1.0,
            batch: 37,
            seed: 1,
        }
    }
}

/// Accuracy of a network on held-out instances.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeldOut {
    /// RMS error against the training targets (normalised units), over
    /// instances.
    pub training_rms: Spread,
    /// RMS position loss on the path against the f64 predictor with the
    /// original network, % of range, over instances.
    pub path_rms_pct: Spread,
}

/// Before and after chip-in-the-loop retraining.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RetrainReport {
    /// Part name.
    pub chip: String,
    /// The settings.
    pub settings: RetrainSettings,
    /// The f64 network's own RMS error on the training targets.
    pub float_training_rms: f64,
    /// The original network on the held-out instances.
    pub before: HeldOut,
    /// The retrained network on the same held-out instances.
    pub after: HeldOut,
    /// Times every tuning chip was re-programmed.
    pub reprogrammings: usize,
    /// Those re-programmings as a share of the chip file's write endurance, %.
    pub endurance_used_pct: f64,
}

impl RetrainReport {
    /// The report as Markdown.
    pub fn to_markdown(&self) -> String {
        let s = &self.settings;
        let mut m = format!(
            "## {}: chip-in-the-loop retraining\n\nTuned through {} instances for {} epochs (batch {}, learning rate {}, {} re-programmings per chip, {:.1} % of the write endurance); measured on {} other instances. The f64 network's RMS training error is {:.5}.\n\n| held-out instances | training RMS mean | p95 | worst | path RMS loss % mean | p95 | worst |\n|---|---|---|---|---|---|---|\n",
            self.chip,
            s.tuning_chips,
            s.epochs,
            s.batch,
            s.learning_rate,
            self.reprogrammings,
            self.endurance_used_pct,
            s.held_out_chips,
            self.float_training_rms
        );
        for (name, h) in [("before", &self.before), ("after", &self.after)] {
            m += &format!(
                "| {name} | {:.5} | {:.5} | {:.5} | {:.4} | {:.4} | {:.4} |\n",
                h.training_rms.mean,
                h.training_rms.p95,
                h.training_rms.worst,
                h.path_rms_pct.mean,
                h.path_rms_pct.p95,
                h.path_rms_pct.worst
            );
        }
        m
    }
}

/// RMS error of every module of `instance` against the training targets.
fn training_rms(instance: &mut ChipInstance, set: &TrainingSet) -> f64 {
    let mut sum = 0.0;
    let mut n = 0;
    for m in 0..instance.modules() {
        for p in &set.patterns {
            let e = instance.forward(m, p.inputs, None) - p.target;
            sum += e * e;
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

fn held_out(
    chip: &ChipFile,
    deployment: &Deployment,
    network: &Network,
    path: &PreparedPath,
    seeds: &[u64],
    set: &TrainingSet,
) -> Result<HeldOut> {
    let mut train = Vec::new();
    let mut path_loss = Vec::new();
    for &seed in seeds {
        let mut board = board_for(chip, deployment, seed)?;
        board.accelerator_mut().instance_mut().program(network)?;
        path_loss.push(measure(&mut board, path, seed)?.position_rms_pct);
        let inst = board.accelerator_mut().instance_mut();
        inst.reset_noise();
        train.push(training_rms(inst, set));
    }
    Ok(HeldOut {
        training_rms: Spread::of(&train),
        path_rms_pct: Spread::of(&path_loss),
    })
}

/// Fine-tunes `deployment.network` through the emulated forward pass of
/// `tuning_chips` instances (their quantisation, mismatch and read noise;
/// hidden activations read through the ADC), by backpropagation on the host
/// with the host's f64 copy of the weights (the straight-through rule:
/// gradients from the chip's activations, updates to the f64 weights, the
/// chips re-programmed after every batch), on the paper's training set.
/// Returns the report (measured on `held_out_chips` other instances) and
/// the retrained network.
pub fn retrain(
    chip: &ChipFile,
    deployment: &Deployment,
    samples: &[Vec<f64>],
    working_range: Option<&[f64]>,
    settings: &RetrainSettings,
) -> Result<(RetrainReport, Network)> {
    let bad = |f: &str, m: &str| Err(Error::invalid("retraining", f, m.to_string()));
    if settings.tuning_chips == 0 {
        return bad("tuning_chips", "0: tune through at least one instance");
    }
    if settings.held_out_chips == 0 {
        return bad("held_out_chips", "0: measure on at least one instance");
    }
    if settings.tuning_chips > MAX_INSTANCES || settings.held_out_chips > MAX_INSTANCES {
        return bad("tuning_chips", "too many instances: at most 100000 each");
    }
    if settings.batch == 0 {
        return bad("batch", "0 patterns per batch");
    }
    if !(settings.learning_rate.is_finite() && settings.learning_rate > 0.0) {
        return bad("learning_rate", "must be a positive number");
    }
    let spec = spec_of(chip)?;
    let set = TrainingSet::paper();
    let path = prepare(deployment, samples, working_range)?;
    let modules = deployment.kind.modules();
    let mapping = plan(&deployment.network.shape(), modules, spec, chip.parts)?;
    let seeds = instance_seeds(
        deployment.seed,
        settings.tuning_chips + settings.held_out_chips,
    );
    let (tune_seeds, held_seeds) = seeds.split_at(settings.tuning_chips);

    let original = deployment.network.clone();
    let before = held_out(chip, deployment, &original, &path, held_seeds, &set)?;

    let mut net = original.clone();
    let mut chips = tune_seeds
        .iter()
        .map(|&s| ChipInstance::new(spec, &net, &mapping, s))
        .collect::<Result<Vec<_>>>()?;
    let mut rng = SplitMix64::new(settings.seed);
    let mut order: Vec<usize> = (0..set.len()).collect();
    let layers = net.layers().len();
    let mut grads: Vec<(Vec<f64>, Vec<f64>)> = net
        .layers()
        .iter()
        .map(|l| (vec![0.0; l.inputs() * l.outputs()], vec![0.0; l.outputs()]))
        .collect();
    let mut trace = Vec::with_capacity(layers);
    let mut reprogrammings = 0;
    let mut presented = 0usize;
    let mut in_batch = 0usize;
    for _ in 0..settings.epochs {
        rng.shuffle(&mut order);
        for &pi in &order {
            let p = set.patterns[pi];
            let k = presented % chips.len();
            let m = (presented / chips.len()) % modules;
            presented += 1;
            trace.clear();
            chips[k].forward(m, p.inputs, Some(&mut trace));
            // Backpropagation with the chip's activations.
            let mut delta: Vec<f64> = {
                let y = trace[layers - 1][0];
                vec![(y - p.target) * 0.5 * (1.0 - y * y)]
            };
            for l in (0..layers).rev() {
                let layer = &net.layers()[l];
                let prev: Vec<f64> = if l == 0 {
                    p.inputs.to_vec()
                } else {
                    trace[l - 1].clone()
                };
                let (gw, gb) = &mut grads[l];
                for i in 0..layer.outputs() {
                    gb[i] += delta[i];
                    for j in 0..layer.inputs() {
                        gw[i * layer.inputs() + j] += delta[i] * prev[j];
                    }
                }
                if l > 0 {
                    delta = (0..layer.inputs())
                        .map(|j| {
                            let s: f64 = (0..layer.outputs())
                                .map(|i| layer.weight(i, j) * delta[i])
                                .sum();
                            s * 0.5 * (1.0 - prev[j] * prev[j])
                        })
                        .collect();
                }
            }
            in_batch += 1;
            if in_batch == settings.batch {
                apply(
                    &mut net,
                    &mut grads,
                    settings.learning_rate / in_batch as f64,
                );
                for c in &mut chips {
                    c.program(&net)?;
                }
                reprogrammings += 1;
                in_batch = 0;
            }
        }
    }
    if in_batch > 0 {
        apply(
            &mut net,
            &mut grads,
            settings.learning_rate / in_batch as f64,
        );
        reprogrammings += 1;
    }
    let after = held_out(chip, deployment, &net, &path, held_seeds, &set)?;
    let float_training_rms = {
        let s: f64 = set
            .patterns
            .iter()
            .map(|p| (original.forward(p.inputs) - p.target).powi(2))
            .sum();
        (s / set.len() as f64).sqrt()
    };
    Ok((
        RetrainReport {
            chip: chip.name.clone(),
            settings: settings.clone(),
            float_training_rms,
            before,
            after,
            reprogrammings,
            endurance_used_pct: 100.0 * reprogrammings as f64 / spec.write_endurance_cycles as f64,
        },
        net,
    ))
}

fn apply(net: &mut Network, grads: &mut [(Vec<f64>, Vec<f64>)], rate: f64) {
    for (layer, (gw, gb)) in net.layers_mut().iter_mut().zip(grads.iter_mut()) {
        let (ins, outs) = (layer.inputs(), layer.outputs());
        for i in 0..outs {
            for j in 0..ins {
                let w = layer.weight(i, j) - rate * gw[i * ins + j];
                layer.set_weight(i, j, w);
            }
            layer.biases_mut()[i] -= rate * gb[i];
        }
        gw.iter_mut().for_each(|g| *g = 0.0);
        gb.iter_mut().for_each(|g| *g = 0.0);
    }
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

impl ErrorBudget {
    /// The budget as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "## {}: network output error by effect (alone)\n\n| effect | RMS | max |\n|---|---|---|\n",
            self.chip
        );
        for (name, rms, max) in &self.effects {
            s += &format!("| {name} | {rms:.5} | {max:.5} |\n");
        }
        s
    }
}

/// The output error each effect of the chip file causes when it is the only
/// one on (the others ideal: 52-bit weights and converters, no noise, no
/// mismatch), then all together, for the instance of `deployment.seed`.
pub fn error_budget(chip: &ChipFile, deployment: &Deployment) -> Result<ErrorBudget> {
    let spec = spec_of(chip)?;
    let mut ideal = spec.clone();
    ideal.weight_bits = 52;
    ideal.programming_error_sigma_fs = 0.0;
    ideal.programming_error_column_sigma_fs = 0.0;
    ideal.read_noise_sigma_swing = 0.0;
    ideal.neuron_gain_sigma = 0.0;
    ideal.input_offset_sigma = 0.0;
    ideal.multiplier_nonlinearity = 0.0;
    *ideal.transfer_curve = super::TransferCurve::Logistic;
    ideal.dac.noise_sigma_lsb = 0.0;
    ideal.adc.noise_sigma_lsb = 0.0;
    ideal.dac.bits = 52;
    ideal.adc.bits = 52;
    let with = |f: &dyn Fn(&mut AnalogArraySpec)| {
        let mut s = ideal.clone();
        f(&mut s);
        s
    };
    let cases: Vec<(&str, AnalogArraySpec)> = vec![
        (
            "weight quantisation",
            with(&|s| s.weight_bits = spec.weight_bits),
        ),
        (
            "programming error",
            with(&|s| {
                s.programming_error_sigma_fs = spec.programming_error_sigma_fs;
                s.programming_error_column_sigma_fs = spec.programming_error_column_sigma_fs;
            }),
        ),
        (
            "read noise",
            with(&|s| s.read_noise_sigma_swing = spec.read_noise_sigma_swing),
        ),
        (
            "neuron gain",
            with(&|s| s.neuron_gain_sigma = spec.neuron_gain_sigma),
        ),
        (
            "neuron offset",
            with(&|s| s.input_offset_sigma = spec.input_offset_sigma),
        ),
        ("dac", with(&|s| s.dac.bits = spec.dac.bits)),
        ("adc", with(&|s| s.adc.bits = spec.adc.bits)),
        ("all", spec.clone()),
    ];
    let set = TrainingSet::paper();
    let modules = deployment.kind.modules();
    let mut effects = Vec::new();
    for (name, s) in cases {
        let mapping = plan(&deployment.network.shape(), modules, &s, chip.parts)?;
        let mut inst = ChipInstance::new(&s, &deployment.network, &mapping, deployment.seed)?;
        let (mut sq, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
        for m in 0..modules {
            for p in &set.patterns {
                let e =
                    (inst.forward(m, p.inputs, None) - deployment.network.forward(p.inputs)).abs();
                sq += e * e;
                max = max.max(e);
                n += 1;
            }
        }
        effects.push((name.to_string(), (sq / n as f64).sqrt(), max));
    }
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

impl LatencyReport {
    /// The report as Markdown.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "## {}: one {} step\n\n{}.\n\n| stage | unit | cycles | seconds |\n|---|---|---|---|\n",
            self.chip,
            self.kind.name(),
            self.mapping
        );
        for st in &self.stages {
            s += &format!(
                "| {} | {} | {} | {:.3e} |\n",
                st.name, st.unit, st.cycles, st.seconds
            );
        }
        s += &format!(
            "| total | | | {:.3e} ({:.1} us) |\n",
            self.step_seconds,
            self.step_seconds * 1e6
        );
        s
    }
}

/// The modelled cost of one step of `deployment` on `chip` (from the chip
/// file, not measured on this machine).
pub fn step_latency(chip: &ChipFile, deployment: &Deployment) -> Result<LatencyReport> {
    let mut board = board_for(chip, deployment, deployment.seed)?;
    let kind = deployment.kind;
    let mut window = Window::new(kind);
    for s in modulated_circle(kind, crate::predict::WINDOW_LEN, deployment.period) {
        window.push(&s)?;
    }
    let cost = board.predict(&window, &mut Prediction::new(kind.dofs().len()))?;
    let mapping = board.accelerator().mapping();
    Ok(LatencyReport {
        chip: chip.name.clone(),
        kind,
        chips_used: mapping.chips,
        passes_per_step: mapping.phases,
        mapping: mapping.summary(),
        step_seconds: cost.seconds(),
        stages: cost.stages,
    })
}
