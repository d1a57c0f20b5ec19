//! One path an implementation is run over: generated (a scenario's noisy
//! samples with its clean path as the truth) or measured (a file's segments,
//! the later measurement of the same segment as the truth), and the passes
//! that run an implementation or a classical predictor along it and score
//! it: one step ahead against the truth and the f64 network, and at the
//! instant the answer is used (docs/real-data.md).

use std::ops::Range;

use crate::hardware::implementation::{HorizonImplementation, MemoryUse};
use crate::hardware::{Counters, Implementation, ImplementationInfo, StepCost};
use crate::motion::Sampled;
use crate::predict::{
    ClassicalParams, DofSet, FloatPredictor, Method, OnlineConfig, Prediction, Quantity, RhoTable,
    Window,
};
use crate::{Error, Result};

use super::metrics;

/// Where the truth of a track comes from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Truth<'a> {
    /// A generated scenario's clean path (position, velocity, acceleration).
    Clean(&'a Sampled),
    /// The measurements themselves: the truth of sample `k + K` is its
    /// measurement (position only; angle differences wrapped).
    Measured,
}

/// A path to run implementations over.
#[derive(Clone, Debug)]
pub(crate) struct Track<'a> {
    /// Scenario or file name, for messages.
    pub name: String,
    /// The DOFs of the samples.
    pub dofs: DofSet,
    /// Sampling period, seconds.
    pub period: f64,
    /// `[sample][dof]` as measured.
    pub measured: &'a [Vec<f64>],
    /// Sampled regularly: no window and no filter state spans two.
    pub segments: Vec<Range<usize>>,
    /// Where the truth comes from.
    pub truth: Truth<'a>,
    /// Position working range of every DOF (mm or degrees).
    pub ranges: Vec<f64>,
    /// Normalisation factors of the paper's modules.
    pub rho: RhoTable,
    /// The factors the DSPs' FIR programs narrow their differences with,
    /// when not `rho` (a measured file: their own, from the fitting data).
    pub fir_rho: Option<RhoTable>,
}

impl Track<'_> {
    fn truth_position(&self, k: usize) -> &[f64] {
        match self.truth {
            Truth::Clean(s) => s.truth(Quantity::Position, k),
            Truth::Measured => &self.measured[k],
        }
    }
}

/// What runs along a track: an implementation (fed windows) or a classical
/// predictor (fed samples, built afresh for each horizon).
// One runner per row and track: its size costs nothing.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Runner {
    /// The f64 references and the chips.
    Implementation(Box<dyn Implementation>),
    /// A predictor a part runs for one horizon (a least-squares FIR program
    /// on a fixed-point DSP): it predicts `K` periods ahead with the weights
    /// of that horizon (rebuilt for it), as its f64 counterpart does, rather
    /// than iterating one period.
    Fir(Box<dyn HorizonImplementation>),
    /// A classical predictor on the host, in f64.
    Classical {
        /// Which.
        method: Method,
        /// Its parameters.
        params: ClassicalParams,
        /// How reports name it.
        info: ImplementationInfo,
    },
}

impl Runner {
    pub(crate) fn info(&self) -> &ImplementationInfo {
        match self {
            Runner::Implementation(imp) => imp.info(),
            Runner::Fir(fir) => fir.info(),
            Runner::Classical { info, .. } => info,
        }
    }
}

/// One prediction made at sample `k` for sample `k + horizon`.
struct Step {
    k: usize,
    prediction: Prediction,
    cost: Option<StepCost>,
}

/// Sums of squared position differences over the linear DOFs, raw and in %
/// of each DOF's range, and over the angle DOFs (degrees).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PositionSums {
    /// Predictions scored.
    pub steps: usize,
    /// Linear differences summed.
    pub linear_n: u64,
    /// Sum of squared linear differences (file unit, mm).
    pub linear_sq: f64,
    /// Sum of squared linear differences in % of range.
    pub linear_pct_sq: f64,
    /// Angle differences summed.
    pub angle_n: u64,
    /// Sum of squared angle differences (degrees).
    pub angle_sq: f64,
}

impl PositionSums {
    fn add(&mut self, track: &Track, got: &[f64], want: &[f64], wrap: bool) {
        self.steps += 1;
        for (i, &dof) in track.dofs.as_slice().iter().enumerate() {
            let mut d = got[i] - want[i];
            if dof.is_angle() {
                if wrap {
                    d = crate::predict::window::wrap_degrees(d);
                }
                self.angle_n += 1;
                self.angle_sq += d * d;
            } else {
                self.linear_n += 1;
                self.linear_sq += d * d;
                let r = track.ranges[i];
                let pct = if r > 0.0 { 100.0 * d / r } else { 0.0 };
                self.linear_pct_sq += pct * pct;
            }
        }
    }

    /// Merges another.
    pub fn merge(&mut self, o: &PositionSums) {
        self.steps += o.steps;
        self.linear_n += o.linear_n;
        self.linear_sq += o.linear_sq;
        self.linear_pct_sq += o.linear_pct_sq;
        self.angle_n += o.angle_n;
        self.angle_sq += o.angle_sq;
    }

    /// RMS of the linear differences (mm).
    pub fn linear_rms(&self) -> f64 {
        rms(self.linear_sq, self.linear_n)
    }

    /// RMS of the linear differences, % of range.
    pub fn linear_rms_pct(&self) -> f64 {
        rms(self.linear_pct_sq, self.linear_n)
    }

    /// RMS of the angle differences (degrees), if there are angles.
    pub fn angle_rms(&self) -> Option<f64> {
        (self.angle_n > 0).then(|| rms(self.angle_sq, self.angle_n))
    }
}

fn rms(sq: f64, n: u64) -> f64 {
    if n == 0 { 0.0 } else { (sq / n as f64).sqrt() }
}

/// One scored step: its sample index and its squared errors (what
/// [`super::bootstrap`] resamples).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ScoredStep {
    /// The sample the prediction was made at.
    pub k: usize,
    /// Its squared differences (one step's sums).
    pub sums: PositionSums,
}

/// What one runner produced on one track.
pub(crate) struct TrackRun {
    /// Against the f64 network, one step ahead.
    pub loss: metrics::AccuracyAccumulator,
    /// Against the truth, one step ahead (% of range).
    pub truth: metrics::AccuracyAccumulator,
    /// Against the truth, one step ahead, raw.
    pub next: PositionSums,
    /// A measured file: each one-step prediction's squared errors, in order
    /// (for the intervals, [`super::bootstrap`]); else empty.
    pub next_steps: Vec<ScoredStep>,
    /// Against the truth at the instant of use.
    pub at_use: PositionSums,
    /// Periods ahead at use.
    pub use_periods: usize,
    /// Cost of each one-step prediction (empty for a classical predictor).
    pub costs: Vec<StepCost>,
    /// Counters of the one-step pass.
    pub counters: Counters,
    /// How reports name it.
    pub info: ImplementationInfo,
    /// Sampling period of the track.
    pub period: f64,
    /// DOFs of the track.
    pub dofs: usize,
    /// The windows of the one-step pass, in order, when they were kept
    /// (what the fixed-point profile observes); else empty.
    pub windows: Vec<Window>,
    /// The memories the implementation was built into.
    pub memory: Vec<MemoryUse>,
}

/// Runs `runner` along `track`: one step ahead (scored against the truth
/// and against `reference`, the f64 network), then, when the answer is
/// used more than one period after its sample (`vision_latency` plus the
/// worst step of the one-step pass), again `K` periods ahead. With
/// `keep_windows`, the one-step pass's windows are kept in the run.
pub(crate) fn run_track(
    mut runner: Runner,
    track: &Track,
    reference: &FloatPredictor<crate::net::Network>,
    vision_latency: f64,
    keep_windows: bool,
) -> Result<TrackRun> {
    match &mut runner {
        Runner::Implementation(imp) => imp.reset_counters(),
        Runner::Fir(fir) => fir.reset_counters(),
        Runner::Classical { .. } => {}
    }
    let mut windows = Vec::new();
    let kept = keep_windows.then_some(&mut windows);
    let steps = pass(&mut runner, track, 1, kept)?;
    let (counters, memory) = match &runner {
        Runner::Implementation(imp) => (imp.counters().clone(), imp.memory()),
        Runner::Fir(fir) => (fir.counters().clone(), fir.memory()),
        Runner::Classical { .. } => (Counters::default(), Vec::new()),
    };
    let dofs = track.dofs.as_slice();
    let mut loss = metrics::AccuracyAccumulator::default();
    let mut truth = metrics::AccuracyAccumulator::default();
    let mut next = PositionSums::default();
    let mut next_steps = Vec::new();
    let mut window = Window::with_dofs(track.dofs);
    let mut expected = Prediction::new(dofs.len());
    let mut costs = Vec::with_capacity(steps.len());
    let measured = matches!(track.truth, Truth::Measured);
    // The reference's window, kept in step with the steps (in sample
    // order; rebuilt where they are not consecutive, at a segment's start).
    let mut at = usize::MAX;
    for s in &steps {
        if at == usize::MAX || at + 1 != s.k {
            window.clear();
            for j in s.k + 1 - crate::predict::WINDOW_LEN..=s.k {
                window.push(&track.measured[j])?;
            }
        } else {
            window.push(&track.measured[s.k])?;
        }
        at = s.k;
        reference.predict(&window, &mut expected)?;
        let p = &s.prediction;
        for q in Quantity::ALL {
            let got = p.get(q);
            let want = expected.get(q);
            for (i, &dof) in dofs.iter().enumerate() {
                let range = track.ranges[i];
                loss.add(q, dof, got[i] - want[i], range, track.period);
                match track.truth {
                    Truth::Clean(sampled) => {
                        let real = sampled.truth(q, s.k + 1);
                        truth.add(q, dof, got[i] - real[i], range, track.period);
                    }
                    Truth::Measured if q == Quantity::Position => {
                        let mut d = got[i] - track.measured[s.k + 1][i];
                        if dof.is_angle() {
                            d = crate::predict::window::wrap_degrees(d);
                        }
                        truth.add(q, dof, d, range, track.period);
                    }
                    Truth::Measured => {}
                }
            }
        }
        let mut one = PositionSums::default();
        one.add(
            track,
            &p.position[..dofs.len()],
            track.truth_position(s.k + 1),
            measured,
        );
        next.merge(&one);
        if measured {
            next_steps.push(ScoredStep { k: s.k, sums: one });
        }
        if let Some(c) = &s.cost {
            costs.push(c.clone());
        }
    }
    let worst = costs.iter().map(|c| c.seconds()).fold(0.0, f64::max);
    let use_periods =
        crate::motion::measurements::periods_at_use(vision_latency + worst, track.period);
    let at_use = if use_periods == 1 {
        next
    } else {
        let mut sums = PositionSums::default();
        for s in pass(&mut runner, track, use_periods, None)? {
            sums.add(
                track,
                &s.prediction.position[..dofs.len()],
                track.truth_position(s.k + use_periods),
                measured,
            );
        }
        sums
    };
    Ok(TrackRun {
        loss,
        truth,
        next,
        next_steps,
        at_use,
        use_periods,
        costs,
        counters,
        info: runner.info().clone(),
        period: track.period,
        dofs: dofs.len(),
        windows,
        memory,
    })
}

/// Every prediction `horizon` periods ahead whose target lies in its
/// segment, in sample order. An implementation iterates its one-period
/// prediction (each predicted position fed back as if measured, as
/// [`FloatPredictor::predict_ahead`] does); a classical predictor, on the
/// host or as a DSP's FIR program, is built for the horizon (and restarted
/// at each segment). `kept` receives every window an implementation
/// predicted from.
fn pass(
    runner: &mut Runner,
    track: &Track,
    horizon: usize,
    kept: Option<&mut Vec<Window>>,
) -> Result<Vec<Step>> {
    let mut steps = Vec::new();
    let non_finite = |name: &str, k: usize, p: &Prediction| -> Result<()> {
        for q in Quantity::ALL {
            if let Some(i) = p.get(q).iter().position(|v| !v.is_finite()) {
                return Err(Error::Unsupported(format!(
                    "{name} gave a non-finite {} of {} on {} at sample {k}",
                    q.name(),
                    track.dofs.as_slice()[i].name(),
                    track.name
                )));
            }
        }
        Ok(())
    };
    match runner {
        Runner::Implementation(imp) => {
            let imp = imp.as_mut();
            window_pass(imp, track, horizon, true, &mut steps, &non_finite, kept)?;
        }
        Runner::Fir(fir) => {
            if fir.horizon() == horizon {
                let fir: &mut dyn Implementation = fir.as_mut();
                window_pass(fir, track, horizon, false, &mut steps, &non_finite, kept)?;
            } else {
                let mut ahead = fir.with_horizon(horizon)?;
                let ahead: &mut dyn Implementation = ahead.as_mut();
                window_pass(ahead, track, horizon, false, &mut steps, &non_finite, kept)?;
            }
        }
        Runner::Classical {
            method,
            params,
            info,
        } => {
            let config = OnlineConfig {
                dofs: track.dofs,
                period: track.period,
                horizon,
                rho: &track.rho,
                classical: *params,
                network: None,
            };
            let mut predictor = crate::predict::online::build(*method, &config)?;
            for segment in &track.segments {
                predictor.restart();
                for k in segment.clone() {
                    let Some(p) = predictor.push(&track.measured[k])? else {
                        continue;
                    };
                    if k + horizon >= segment.end {
                        continue;
                    }
                    non_finite(&info.name, k, &p)?;
                    steps.push(Step {
                        k,
                        prediction: p,
                        cost: None,
                    });
                }
            }
        }
    }
    Ok(steps)
}

/// The windows of `track` through `imp`, `horizon` periods ahead: by its
/// one-period prediction fed back `horizon` times when `iterate`, else by
/// one call (an implementation built for that horizon).
fn window_pass(
    imp: &mut dyn Implementation,
    track: &Track,
    horizon: usize,
    iterate: bool,
    steps: &mut Vec<Step>,
    non_finite: &dyn Fn(&str, usize, &Prediction) -> Result<()>,
    mut kept: Option<&mut Vec<Window>>,
) -> Result<()> {
    let n = track.dofs.len();
    let mut window = Window::with_dofs(track.dofs);
    let mut out = Prediction::new(n);
    for segment in &track.segments {
        window.clear();
        for k in segment.clone() {
            window.push(&track.measured[k])?;
            if !window.is_full() || k + horizon >= segment.end {
                continue;
            }
            let cost = imp.predict(&window, &mut out).map_err(|e| {
                Error::Unsupported(format!("{} on {}: {e}", imp.info().name, track.name))
            })?;
            if iterate && horizon > 1 {
                let mut w = window.clone();
                for _ in 1..horizon {
                    let back: Vec<f64> = (0..n)
                        .map(|i| out.position[i] - window.branch_offset(i))
                        .collect();
                    w.push_unwrapped(&back);
                    imp.predict(&w, &mut out).map_err(|e| {
                        Error::Unsupported(format!("{} on {}: {e}", imp.info().name, track.name))
                    })?;
                }
            }
            // A set padded to its layout: the chip's padded columns are
            // dropped here, never scored (see [`crate::predict::window`]).
            out.dofs = n;
            non_finite(&imp.info().name, k, &out)?;
            if let Some(kept) = kept.as_deref_mut() {
                kept.push(window.clone());
            }
            steps.push(Step {
                k,
                prediction: out,
                cost: Some(cost),
            });
        }
    }
    Ok(())
}
