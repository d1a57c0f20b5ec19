//! The fitting protocol of `report --input`: every predictor's free
//! parameters are fitted by one rule on fitting data, and every predictor
//! is scored on other data (docs/real-data.md, "The fitting protocol").
//!
//! The rule: each parameter minimises the one-step-ahead RMS error of its
//! predictor (the prediction made at a sample against the next measurement
//! of the same segment) over the fitting data, per DOF group: the linear
//! DOFs (mm) and the angles (degrees) are filtered and fitted apart, each
//! group on its own error. The search is a grid over the parameter's range
//! (log-spaced for a scale) and a golden-section refinement between the
//! grid points beside the best; it draws nothing at random, so it gives the
//! same bits every run, and its work is bounded ([`GRID_POINTS`] +
//! [`GOLDEN_STEPS`] runs over the fitting data per parameter).
//!
//! The parameters, per method:
//! - alpha-beta-gamma: `theta` per group;
//! - the Kalman filters: their predictions depend on the ratio
//!   `process_sigma / measurement_sigma` only (scaling R, Q and P0 together
//!   changes no gain), so the ratio is what the one-step error fits; the
//!   scale is then the maximum-likelihood one for that ratio, the mean of
//!   the normalised squared innovations `y^2 / S` (1 when R and Q are the
//!   noise's variances). A sigma given by hand fixes the scale instead;
//! - the network (the f64 reference and every chip that runs it): the
//!   position factor `rho` per group. The velocity and acceleration factors
//!   do not enter a position prediction, so no position error can fit them;
//!   they come from the fitting data by the `--rho auto` rule;
//! - the least-squares fits and the cubics have no free parameter: their
//!   window is the paper's six samples, for which the DSPs' FIR programs
//!   are compiled (a longer window would be another predictor, not a
//!   tuning of this one);
//! - the DSPs' FIR programs narrow each difference to 16 bits with a shift
//!   of their own, set from the fitting data: twice the largest five-period
//!   difference seen there must fit ([`fir_rho`]), not the network's rho.
//!
//! Where the data come from ([`FitOn`]): by default a chronological split
//! of the scored file (fit on the first [`DEFAULT_FIT_FRACTION`] of its
//! rows, score on the rest, the split a restart); or another file, whole;
//! or nothing (`--no-fit`: every parameter as given or its a-priori
//! default, the whole file scored). Parameters given by hand (`--params
//! FILE`, RON, or the flags) are used as given and not fitted.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::motion::MeasurementFile;
use crate::net::Network;
use crate::predict::kalman::KalmanTracker;
use crate::predict::{
    AlphaBetaGamma, ClassicalParams, GroupParams, KalmanParams, Method, OnlineConfig, Prediction,
    Rho, RhoTable,
};
use crate::predict::{DisplacementMap, DofSet};
use crate::{Error, Result};

mod given;
pub use given::{GivenAbg, GivenKalman, GivenNetwork, GivenParams, PARAMS_FILE_CAP};

/// The share of a file's rows that its parameters are fitted on by default:
/// half, so that the fitted and the scored part are alike in length and a
/// score rests on as many steps as its fit.
pub const DEFAULT_FIT_FRACTION: f64 = 0.5;

/// Grid points of every search.
pub const GRID_POINTS: usize = 17;

/// Golden-section steps after the grid (each shrinks the bracket by 0.618).
pub const GOLDEN_STEPS: usize = 24;

/// What the parameters are fitted on.
#[derive(Clone, Debug, PartialEq)]
pub enum FitOn {
    /// The first `fraction` of the scored file's rows; scored on the rest.
    Split(f64),
    /// Another file, whole; the scored file is scored whole.
    File(PathBuf),
    /// Nothing: every parameter as given or its default; scored whole.
    Nothing,
}

/// How a run's parameters are chosen: the data they are fitted on, and
/// those given by hand.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FitSpec {
    /// The fitting data.
    pub on: FitOn,
    /// Parameters given by hand (not fitted): the flags'.
    pub given: GivenParams,
    /// A `--params` RON file, read when the run starts; `given` overrides
    /// what it sets.
    pub params_file: Option<PathBuf>,
}

impl FitSpec {
    /// Nothing fitted: every parameter its default (the whole file scored).
    pub fn none() -> Self {
        FitSpec {
            on: FitOn::Nothing,
            ..FitSpec::default()
        }
    }

    /// Every parameter given: the `--params` file's, each overridden by
    /// a flag's where one is given; all checked.
    pub fn resolved_given(&self) -> Result<GivenParams> {
        let file = match &self.params_file {
            Some(path) => GivenParams::read(path)?,
            None => GivenParams::default(),
        };
        let merged = self.given.or(&file);
        merged.validate("options")?;
        Ok(merged)
    }
}

impl Default for FitOn {
    /// The chronological split at [`DEFAULT_FIT_FRACTION`].
    fn default() -> Self {
        FitOn::Split(DEFAULT_FIT_FRACTION)
    }
}

/// How a page names the fitting data of a run that fits nothing.
pub const NOTHING: &str = "nothing (every parameter as given or its default)";

/// Reads `path`, the file a run fits on (`--fit-on`), whole; it must hold
/// the DOFs of the scored file `scored` (`dofs`). Returns it with how the
/// page names it (`FILE (2970 rows)`).
pub fn read_fitting_file(
    path: &Path,
    dofs: DofSet,
    scored: &str,
    options: &crate::motion::ReadOptions,
) -> Result<(MeasurementFile, String)> {
    let other = crate::motion::read_measurements_with(path, options)?;
    if other.dofs != dofs {
        return Err(Error::option(
            &other.source,
            crate::CommandOption::FitOn,
            format!(
                "holds {}, the scored file {scored} holds {dofs}: fit on a file of the same DOFs",
                other.dofs
            ),
        ));
    }
    let on = format!("{} ({} rows)", other.source, other.len());
    Ok((other, on))
}

/// A file split chronologically ([`split`]).
#[derive(Clone, Debug)]
pub struct Split {
    /// Its first part, fitted on.
    pub fitting: MeasurementFile,
    /// The rest, scored (a restart at its start).
    pub scored: MeasurementFile,
    /// How the page names the first part (`the first 50 % of FILE (rows 2-1486)`).
    pub on: String,
    /// How the page names the rest (`the rest of FILE (rows 1487-2970)`).
    pub scored_label: String,
    /// The sample the scored part starts at (dropout rows are not samples).
    pub cut: usize,
}

/// The first scored sample of `samples` split at `fraction` (rounded),
/// refusing a fraction outside 0.05 to 0.95.
pub fn split_at(samples: usize, fraction: f64) -> Result<usize> {
    let f = fraction;
    if !(f.is_finite() && (0.05..=0.95).contains(&f)) {
        return Err(Error::option(
            "options",
            crate::CommandOption::FitFraction,
            format!("{f}: between 0.05 and 0.95 of the rows"),
        ));
    }
    Ok(((samples as f64) * f).round() as usize)
}

/// Splits `file` at `fraction` of its samples (rounded), refusing a
/// fraction outside 0.05 to 0.95 or a part too short to predict over.
pub fn split(file: &MeasurementFile, fraction: f64) -> Result<Split> {
    let name = &file.source;
    let f = fraction;
    let n = file.len();
    let cut = split_at(n, f)?;
    // Rows as the file numbers them: the header is line 1, and the
    // dropout rows skipped count.
    let rows =
        |a: usize, b: usize| format!("rows {}-{}", file.row_of(a), file.row_of(b.max(1) - 1));
    let on = format!("the first {:.0} % of {name} ({})", 100.0 * f, rows(0, cut));
    let scored_label = format!("the rest of {name} ({})", rows(cut, n));
    let part = |r: std::ops::Range<usize>, what: &str| {
        file.part(r, name).map_err(|e| {
            Error::option(
                name,
                crate::CommandOption::FitFraction,
                format!("{f}: the {what} part cannot be predicted over ({e})"),
            )
        })
    };
    Ok(Split {
        fitting: part(0..cut, "fitting")?,
        scored: part(cut..n, "scored")?,
        on,
        scored_label,
        cut,
    })
}

/// How a parameter got its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum How {
    /// Fitted on the fitting data.
    Fitted,
    /// Given by hand (`--params`, a flag, `--rho`).
    Given,
    /// Its a-priori default (`--no-fit`).
    Default,
}

/// One parameter of one method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Param {
    /// Its name, as `--params` and the JSON name it.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// Its unit (`mm`, `deg`, `mm/s^2`, `1`).
    pub unit: &'static str,
    /// Where it came from.
    pub how: How,
}

/// What a report row says of its fit (JSON `fit`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowFit {
    /// The fitting data, `as given` when nothing of the row was fitted, or
    /// `no free parameters`.
    pub on: String,
    /// Every parameter of the row's predictor, by name.
    pub params: BTreeMap<&'static str, f64>,
    /// The names of those given by hand or left at their default.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_fitted: Vec<&'static str>,
}

/// The fitted parameters of every method.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// What they were fitted on (`the first 50 % of FILE (rows 2-1486)`).
    pub on: String,
    /// The scored data (`the rest of FILE (rows 1487-2970)`).
    pub scored: String,
    /// The classical predictors' parameters.
    pub classical: ClassicalParams,
    /// The network's factors, one per DOF.
    pub rho: RhoTable,
    /// The DSP FIR programs' own scaling ([`fir_rho`]).
    pub fir_rho: RhoTable,
    /// Every parameter, per method name (`abg`, `kalman-cv`, `network`, ...).
    pub params: BTreeMap<&'static str, Vec<Param>>,
}

impl Fit {
    /// The fit of a row running `method`; `fir`: a DSP's FIR program.
    pub fn row(&self, method: Method, fir: bool) -> RowFit {
        let key = if fir { "fir" } else { method.name() };
        let Some(params) = self.params.get(key).filter(|p| !p.is_empty()) else {
            return RowFit {
                on: "no free parameters".to_string(),
                params: BTreeMap::new(),
                not_fitted: Vec::new(),
            };
        };
        let fitted = params.iter().any(|p| p.how == How::Fitted);
        RowFit {
            on: if fitted {
                self.on.clone()
            } else {
                "as given".to_string()
            },
            params: params.iter().map(|p| (p.name, p.value)).collect(),
            not_fitted: params
                .iter()
                .filter(|p| p.how != How::Fitted)
                .map(|p| p.name)
                .collect(),
        }
    }
}

/// The minimum of `f` over `[lo, hi]`: the best of [`GRID_POINTS`] evenly
/// spaced points, then [`GOLDEN_STEPS`] golden-section steps between its
/// neighbours. Non-finite values count as worst. Returns `(x, f(x))`.
pub fn minimise(mut f: impl FnMut(f64) -> Result<f64>, lo: f64, hi: f64) -> Result<(f64, f64)> {
    let mut score = |x: f64| -> Result<f64> {
        let v = f(x)?;
        Ok(if v.is_finite() { v } else { f64::INFINITY })
    };
    let step = (hi - lo) / (GRID_POINTS - 1) as f64;
    let mut best = (lo, f64::INFINITY, 0);
    for i in 0..GRID_POINTS {
        let x = lo + step * i as f64;
        let v = score(x)?;
        if v < best.1 {
            best = (x, v, i);
        }
    }
    let (mut a, mut b) = (
        lo + step * best.2.saturating_sub(1) as f64,
        lo + step * (best.2 + 1).min(GRID_POINTS - 1) as f64,
    );
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (score(c)?, score(d)?);
    for _ in 0..GOLDEN_STEPS {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = score(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = score(d)?;
        }
    }
    for (x, v) in [(c, fc), (d, fd)] {
        if v < best.1 {
            best = (x, v, best.2);
        }
    }
    Ok((best.0, best.1))
}

/// One-step RMS errors of a predictor over `file`, per group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupRms {
    /// Over the linear DOFs (mm); NaN without any.
    pub linear: f64,
    /// Over the angles (degrees, differences wrapped); NaN without any.
    pub angles: f64,
}

impl GroupRms {
    fn get(&self, angles: bool) -> f64 {
        if angles { self.angles } else { self.linear }
    }
}

/// Runs a predictor along every segment of `file` (`step(None)` restarts
/// it, `step(Some(sample))` feeds a sample) and scores each prediction
/// against the next measurement of its segment.
pub fn one_step_rms(
    file: &MeasurementFile,
    mut step: impl FnMut(Option<&[f64]>) -> Result<Option<Prediction>>,
) -> Result<GroupRms> {
    let mut sums = [(0.0, 0u64); 2];
    let dofs = file.dofs.as_slice();
    for segment in &file.segments {
        step(None)?;
        for k in segment.clone() {
            let Some(p) = step(Some(&file.samples[k]))? else {
                continue;
            };
            if k + 1 >= segment.end {
                continue;
            }
            for (i, d) in dofs.iter().enumerate() {
                let mut e = p.position[i] - file.samples[k + 1][i];
                if d.is_angle() {
                    e = crate::predict::window::wrap_degrees(e);
                }
                let s = &mut sums[usize::from(d.is_angle())];
                s.0 += e * e;
                s.1 += 1;
            }
        }
    }
    let rms = |(sq, n): (f64, u64)| {
        if n == 0 {
            f64::NAN
        } else {
            (sq / n as f64).sqrt()
        }
    };
    Ok(GroupRms {
        linear: rms(sums[0]),
        angles: rms(sums[1]),
    })
}

/// The groups `dofs` has: `false` for the linear DOFs, `true` for angles.
fn groups(dofs: DofSet) -> Vec<bool> {
    let mut g = Vec::new();
    if dofs.linear().next().is_some() {
        g.push(false);
    }
    if dofs.angles().next().is_some() {
        g.push(true);
    }
    g
}

/// Everything a fit needs besides the data.
pub struct FitInputs<'a> {
    /// What the data are, for the page (`the first 50 % of FILE ...`).
    pub on: String,
    /// What is scored, for the page.
    pub scored: String,
    /// The trained network (needed to fit the network's factors).
    pub network: Option<&'a Network>,
    /// The model's factors (where the data cannot give one).
    pub model_rho: Rho,
    /// The network's factors when given (`--rho`): then not fitted.
    pub rho_given: Option<RhoTable>,
    /// The rest of what was given.
    pub given: GivenParams,
    /// No fitting: every parameter not given keeps its default.
    pub no_fit: bool,
    /// Fit this method's parameters alone (`predict` runs one); `None`:
    /// every method's (the report's rows).
    pub only: Option<Method>,
}

impl FitInputs<'_> {
    /// Whether `method`'s parameters are wanted.
    fn wants(&self, method: Method) -> bool {
        self.only.is_none_or(|m| m == method)
    }
}

/// Fits every method's parameters on `data`.
pub fn fit(data: &MeasurementFile, inputs: &FitInputs) -> Result<Fit> {
    fit_with(data.dofs, Some(data), inputs)
}

/// Every parameter as given or its default, no data read: what a run with
/// nothing to fit on uses (`predict --no-fit`, which streams).
pub fn as_given(dofs: DofSet, inputs: &FitInputs) -> Result<Fit> {
    fit_with(dofs, None, inputs)
}

/// [`fit`] over `dofs`: fitted on `data` unless it is `None` or
/// `inputs.no_fit`; the FIR programs' scaling wherever there are data.
fn fit_with(dofs: DofSet, file: Option<&MeasurementFile>, inputs: &FitInputs) -> Result<Fit> {
    // The data fitted on: none without fitting.
    let data = file.filter(|_| !inputs.no_fit);
    let defaults = ClassicalParams::default();
    // The four fits are independent (each sets its own fields of the
    // classical parameters, from the defaults): they run in parallel, each
    // on its own copy, and are merged in the order they were written, so
    // the first error and every value are as if run one after another.
    type Fitted = Result<Option<(Vec<Param>, ClassicalParams)>>;
    let classical_fit = |method: Method,
                         f: &(dyn Fn(&mut ClassicalParams) -> Result<Vec<Param>> + Sync)|
     -> Fitted {
        if !inputs.wants(method) {
            return Ok(None);
        }
        crate::placement::started(crate::placement::Task::Fit);
        let mut c = defaults;
        Ok(Some((f(&mut c)?, c)))
    };
    let ((abg, cv), (ca, network)): ((Fitted, Fitted), (Fitted, Result<Option<_>>)) = rayon::join(
        || {
            rayon::join(
                || classical_fit(Method::Abg, &|c| fit_abg(dofs, data, inputs, c)),
                || {
                    classical_fit(Method::KalmanCv, &|c| {
                        fit_kalman::<2>(dofs, data, inputs, c)
                    })
                },
            )
        },
        || {
            rayon::join(
                || {
                    classical_fit(Method::KalmanCa, &|c| {
                        fit_kalman::<3>(dofs, data, inputs, c)
                    })
                },
                || {
                    inputs
                        .wants(Method::Network)
                        .then(|| {
                            crate::placement::started(crate::placement::Task::Fit);
                            fit_rho(dofs, data, inputs)
                        })
                        .transpose()
                },
            )
        },
    );
    let mut classical = defaults;
    let mut params = BTreeMap::new();
    if let Some((p, c)) = abg? {
        params.insert("abg", p);
        classical.linear.abg_theta = c.linear.abg_theta;
        classical.angles.abg_theta = c.angles.abg_theta;
    }
    if let Some((p, c)) = cv? {
        params.insert("kalman-cv", p);
        classical.linear.kalman_cv = c.linear.kalman_cv;
        classical.angles.kalman_cv = c.angles.kalman_cv;
    }
    if let Some((p, c)) = ca? {
        params.insert("kalman-ca", p);
        classical.linear.kalman_ca = c.linear.kalman_ca;
        classical.angles.kalman_ca = c.angles.kalman_ca;
    }
    let rho = match network? {
        Some((rho, network)) => {
            params.insert("network", network);
            rho
        }
        None => inputs
            .rho_given
            .clone()
            .unwrap_or_else(|| RhoTable::uniform(dofs.len(), inputs.model_rho)),
    };
    // The FIR programs narrow by the data they run on even when nothing
    // is fitted: their scaling is not a tuning but their word length's.
    let fir_rho = match file {
        Some(file) if inputs.only.is_none() => {
            let fir_rho = fir_rho(file, &rho);
            params.insert("fir", fir_params(dofs, &fir_rho));
            fir_rho
        }
        _ => rho.clone(),
    };
    Ok(Fit {
        on: inputs.on.clone(),
        scored: inputs.scored.clone(),
        classical,
        rho,
        fir_rho,
        params,
    })
}

/// The FIR programs' parameters: the difference span of each group.
fn fir_params(dofs: DofSet, fir_rho: &RhoTable) -> Vec<Param> {
    groups(dofs)
        .into_iter()
        .map(|angles| {
            let i = first_of(dofs, angles);
            Param {
                name: if angles {
                    "difference_span_deg"
                } else {
                    "difference_span_mm"
                },
                value: 5.0 * fir_rho.0[i].position,
                unit: if angles { "deg" } else { "mm" },
                how: How::Fitted,
            }
        })
        .collect()
}

/// The first DOF of a group.
fn first_of(dofs: DofSet, angles: bool) -> usize {
    dofs.as_slice()
        .iter()
        .position(|d| d.is_angle() == angles)
        .expect("a group has a DOF")
}

fn fit_abg(
    dofs: DofSet,
    data: Option<&MeasurementFile>,
    inputs: &FitInputs,
    classical: &mut ClassicalParams,
) -> Result<Vec<Param>> {
    let mut out = Vec::new();
    for angles in groups(dofs) {
        let (name, given) = if angles {
            ("theta_angles", inputs.given.abg.theta_angles)
        } else {
            ("theta_linear", inputs.given.abg.theta_linear)
        };
        let (value, how) = match (given, data) {
            (Some(v), _) => (v, How::Given),
            (None, None) => (classical.group(angles).abg_theta, How::Default),
            (None, Some(data)) => {
                let rms = |theta: f64| -> Result<f64> {
                    let mut t = AlphaBetaGamma::new(theta, data.dofs, data.period, 1)?
                        .with_angle_theta(theta)?;
                    let r = one_step_rms(data, |s| match s {
                        None => {
                            t.restart();
                            Ok(None)
                        }
                        Some(v) => t.push(v),
                    })?;
                    Ok(r.get(angles))
                };
                (minimise(rms, 0.0, 1.0)?.0, How::Fitted)
            }
        };
        group_mut(classical, angles).abg_theta = value;
        out.push(Param {
            name,
            value,
            unit: "1",
            how,
        });
    }
    Ok(out)
}

fn group_mut(c: &mut ClassicalParams, angles: bool) -> &mut GroupParams {
    if angles { &mut c.angles } else { &mut c.linear }
}

/// The CV (`N` = 2) or CA (3) filter's parameters of a group.
fn kalman_mut<const N: usize>(g: &mut GroupParams) -> &mut KalmanParams {
    if N == 2 {
        &mut g.kalman_cv
    } else {
        &mut g.kalman_ca
    }
}

/// The smallest measurement sigma a fit gives (file units): what noise-free
/// data get.
const MIN_SIGMA: f64 = 1e-6;

/// The ratio `process_sigma / measurement_sigma` searched, decades (1/s^2).
const KALMAN_RATIO_DECADES: (f64, f64) = (-2.0, 8.0);

fn fit_kalman<const N: usize>(
    dofs: DofSet,
    data: Option<&MeasurementFile>,
    inputs: &FitInputs,
    classical: &mut ClassicalParams,
) -> Result<Vec<Param>> {
    let given = if N == 2 {
        inputs.given.kalman_cv
    } else {
        inputs.given.kalman_ca
    };
    let mut out = Vec::new();
    for angles in groups(dofs) {
        let (r_given, q_given) = if angles {
            (given.measurement_sigma_deg, given.process_sigma_deg)
        } else {
            (given.measurement_sigma_mm, given.process_sigma_mm)
        };
        let default = *kalman_mut::<N>(group_mut(classical, angles));
        let (chosen, how_r, how_q) = match (r_given, q_given, data) {
            (Some(r), Some(q), _) => (
                KalmanParams {
                    measurement_sigma: r,
                    process_sigma: q,
                },
                How::Given,
                How::Given,
            ),
            (_, _, None) => (
                KalmanParams {
                    measurement_sigma: r_given.unwrap_or(default.measurement_sigma),
                    process_sigma: q_given.unwrap_or(default.process_sigma),
                },
                if r_given.is_some() {
                    How::Given
                } else {
                    How::Default
                },
                if q_given.is_some() {
                    How::Given
                } else {
                    How::Default
                },
            ),
            (_, _, Some(file)) => {
                let group: Vec<usize> = if angles {
                    dofs.angles().collect()
                } else {
                    dofs.linear().collect()
                };
                let run = |p: KalmanParams| -> Result<(GroupRms, f64)> {
                    let mut t = KalmanTracker::<N>::new(p, file.dofs, file.period, 1)?
                        .with_angle_params(p)?;
                    let r = one_step_rms(file, |s| match s {
                        None => {
                            t.restart();
                            Ok(None)
                        }
                        Some(v) => t.push(v),
                    })?;
                    Ok((r, t.innovation_scale(group.iter().copied()).0))
                };
                let unit = |ratio: f64| KalmanParams {
                    measurement_sigma: 1.0,
                    process_sigma: ratio,
                };
                let (decades, _) = minimise(
                    |d| Ok(run(unit(10f64.powf(d)))?.0.get(angles)),
                    KALMAN_RATIO_DECADES.0,
                    KALMAN_RATIO_DECADES.1,
                )?;
                let ratio = 10f64.powf(decades);
                let fitted = match (r_given, q_given) {
                    (Some(r), None) => KalmanParams {
                        measurement_sigma: r,
                        process_sigma: r * ratio,
                    },
                    (None, Some(q)) => KalmanParams {
                        measurement_sigma: q / ratio,
                        process_sigma: q,
                    },
                    _ => {
                        // Noise-free data give a scale of 0, which no filter
                        // takes; any scale predicts the same, so a tiny one
                        // says "no noise seen".
                        let scale = run(unit(ratio))?.1.sqrt();
                        let scale = if scale.is_finite() && scale > MIN_SIGMA {
                            scale
                        } else {
                            MIN_SIGMA
                        };
                        KalmanParams {
                            measurement_sigma: scale,
                            process_sigma: scale * ratio,
                        }
                    }
                };
                let how = |g: Option<f64>| if g.is_some() { How::Given } else { How::Fitted };
                (fitted, how(r_given), how(q_given))
            }
        };
        chosen.validate(if N == 2 { "kalman_cv" } else { "kalman_ca" })?;
        *kalman_mut::<N>(group_mut(classical, angles)) = chosen;
        let (r_name, q_name, unit, rate) = if angles {
            (
                "measurement_sigma_deg",
                "process_sigma_deg",
                "deg",
                "deg/s^2",
            )
        } else {
            ("measurement_sigma_mm", "process_sigma_mm", "mm", "mm/s^2")
        };
        out.push(Param {
            name: r_name,
            value: chosen.measurement_sigma,
            unit,
            how: how_r,
        });
        out.push(Param {
            name: q_name,
            value: chosen.process_sigma,
            unit: rate,
            how: how_q,
        });
    }
    Ok(out)
}

/// How far the network's position factor is searched from the leading
/// samples' (`--rho auto`) value, decades either side.
const RHO_DECADES: f64 = 2.0;

fn fit_rho(
    dofs: DofSet,
    data: Option<&MeasurementFile>,
    inputs: &FitInputs,
) -> Result<(RhoTable, Vec<Param>)> {
    let with = |rho: &RhoTable, angles: bool, position: f64| {
        let mut t = rho.clone();
        for (i, d) in dofs.as_slice().iter().enumerate() {
            if d.is_angle() == angles {
                t.0[i].position = position;
            }
        }
        t
    };
    // The leading samples' factors, where there are data to fit on.
    let lead = data.map(|f| f.auto_rho(inputs.model_rho));
    // What a group's position factor starts from: `--rho` as given, the
    // model's without fitting, else the leading samples' (whose velocity and
    // acceleration factors are kept).
    let mut rho = match (&inputs.rho_given, &lead) {
        (Some(r), _) => r.clone(),
        (None, None) => RhoTable::uniform(dofs.len(), inputs.model_rho),
        (None, Some(lead)) => lead.clone(),
    };
    let mut out = Vec::new();
    for angles in groups(dofs) {
        let given = if angles {
            inputs.given.network.rho_deg
        } else {
            inputs.given.network.rho_mm
        };
        let (value, how) = match (given, &inputs.rho_given, data.zip(lead.as_ref())) {
            (Some(v), ..) => (v, How::Given),
            (None, Some(r), ..) => (r.0[first_of(dofs, angles)].position, How::Given),
            (None, None, Some((file, lead))) => {
                let centre = lead.0[first_of(dofs, angles)].position.log10();
                let score = |d: f64| -> Result<f64> {
                    let table = with(&rho, angles, 10f64.powf(d));
                    let config = OnlineConfig {
                        dofs,
                        period: file.period,
                        horizon: 1,
                        rho: &table,
                        classical: ClassicalParams::default(),
                        network: inputs.network.map(|n| n as &dyn DisplacementMap),
                    };
                    let mut p = crate::predict::online::build(Method::Network, &config)?;
                    Ok(one_step_rms(file, |s| match s {
                        None => {
                            p.restart();
                            Ok(None)
                        }
                        Some(v) => p.push(v),
                    })?
                    .get(angles))
                };
                let (d, _) = minimise(score, centre - RHO_DECADES, centre + RHO_DECADES)?;
                (10f64.powf(d), How::Fitted)
            }
            (None, None, ..) => (inputs.model_rho.position, How::Default),
        };
        rho = with(&rho, angles, value);
        out.push(Param {
            name: if angles { "rho_deg" } else { "rho_mm" },
            value,
            unit: if angles { "deg" } else { "mm" },
            how,
        });
    }
    rho.validate(data.map_or("options", |f| f.source.as_str()))?;
    Ok((rho, out))
}

/// The factors the DSPs' FIR programs narrow their differences with:
/// per DOF, a position factor of a fifth of the largest five-period
/// difference in `data` (so that the program's `10 rho` holds twice that
/// difference, docs/dsp.md), the other factors `network`'s.
pub fn fir_rho(data: &MeasurementFile, network: &RhoTable) -> RhoTable {
    let dofs = data.dofs.as_slice();
    let mut span = vec![0.0f64; dofs.len()];
    for segment in &data.segments {
        for (i, d) in dofs.iter().enumerate() {
            // The segment's values on one branch (angles unwrapped step by step).
            let mut x = Vec::with_capacity(segment.len());
            for k in segment.clone() {
                let v = data.samples[k][i];
                let v = match x.last() {
                    Some(&prev) if d.is_angle() => {
                        prev + crate::predict::window::wrap_degrees(v - prev)
                    }
                    _ => v,
                };
                x.push(v);
            }
            for k in 0..x.len() {
                for j in 1..=5.min(k) {
                    span[i] = span[i].max((x[k - j] - x[k]).abs());
                }
            }
        }
    }
    RhoTable(
        span.iter()
            .zip(&network.0)
            .map(|(s, r)| Rho {
                position: (s / 5.0).max(1e-6),
                ..*r
            })
            .collect(),
    )
}
