//! `anticipator predict`: run any of the nine predictors over measurements
//! as they come ([`read_measurements`]): the DOFs the header names, sampling
//! jitter within a tolerance, restarts at every break, `--rho auto`, and the
//! share of the network's inputs that left its training domain.

use std::path::PathBuf;

use crate::Result;
use crate::motion::measurements::{DomainShare, round_time, time_decimals};
use crate::motion::{MeasurementFile, Measurements, read_measurements};
use crate::net::Network;
use crate::predict::{
    ClassicalParams, DisplacementMap, FloatPredictor, Prediction, Quantity, Rho, RhoTable,
    StreamingPredictor,
};

pub use crate::predict::Method;

/// The furthest `predict` iterates ahead.
pub const MAX_HORIZON: usize = 10_000;

/// A share of out-of-domain inputs above this draws a warning (1 %).
pub const DOMAIN_WARNING: f64 = 0.01;

/// The one-step (or `--horizon K`) error of the predictions against the
/// measurements they predicted is in [`PredictOutcome::notes`].
pub type Score = crate::motion::ErrorVsMeasured;

/// How the paper's modules are normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RhoChoice {
    /// These factors for every DOF.
    Fixed(Rho),
    /// Each DOF's factors from the leading samples ([`MeasurementFile::auto_rho`]);
    /// the given factors where a quantity does not move there.
    Auto(Rho),
}

impl RhoChoice {
    /// The factors for `file`.
    pub fn table(&self, file: &MeasurementFile) -> RhoTable {
        match *self {
            RhoChoice::Fixed(r) => RhoTable::uniform(file.dofs.len(), r),
            RhoChoice::Auto(r) => file.auto_rho(r),
        }
    }
}

/// What `predict` was asked to do.
#[derive(Clone, Debug)]
pub struct PredictJob {
    /// The measurement CSV.
    pub input: PathBuf,
    /// The predictor.
    pub method: Method,
    /// The network (for [`Method::Network`]).
    pub network: Option<Network>,
    /// Normalisation factors of the paper's modules.
    pub rho: RhoChoice,
    /// Periods ahead (1 = the next sample).
    pub horizon: usize,
    /// Accepted sampling jitter, as a fraction of the period.
    pub jitter_tolerance: f64,
}

/// What `predict` made of the file.
#[derive(Clone, Debug)]
pub struct PredictOutcome {
    /// The file as read.
    pub file: MeasurementFile,
    /// `(predicted instant at the input's precision, prediction)` rows.
    pub rows: Vec<(f64, Prediction)>,
    /// The factors used, one per DOF.
    pub rho: RhoTable,
    /// Per DOF, the network's inputs outside its training domain (network only).
    pub domain: Option<Vec<DomainShare>>,
    /// Lines for standard error: sampling, restarts, error, rho, domain warnings.
    pub notes: Vec<String>,
    /// The error against the measurement `horizon` rows later.
    pub score: Score,
}

/// Predictions for every row from the sixth on of uniformly sampled
/// measurements: `(predicted instant, prediction)`, the instant rounded to
/// the precision of the input's times ([`time_decimals`]).
pub fn predict_measurements(
    m: &Measurements,
    map: impl DisplacementMap,
    rho: Rho,
    horizon: usize,
) -> Result<Vec<(f64, Prediction)>> {
    check_horizon(horizon)?;
    let decimals = time_decimals(&m.times);
    let predictor =
        FloatPredictor::new(map, RhoTable::uniform(m.kind.dofs().len(), rho), m.period)?;
    let mut stream = StreamingPredictor::new(predictor, m.kind, horizon);
    let mut rows = Vec::new();
    for (k, (t, s)) in m.times.iter().zip(&m.samples).enumerate() {
        if let Some(p) = stream.push(s)? {
            for q in Quantity::ALL {
                if let Some(i) = p.get(q).iter().position(|v| !v.is_finite()) {
                    return Err(crate::Error::invalid(
                        "predict",
                        format!("row {}", k + 2),
                        format!(
                            "the predicted {} of {} is {}: the measurements are too large for double precision at this period",
                            q.name(),
                            m.kind.dofs()[i].name(),
                            p.get(q)[i]
                        ),
                    ));
                }
            }
            rows.push((round_time(t + horizon as f64 * m.period, decimals), p));
        }
    }
    Ok(rows)
}

fn check_horizon(horizon: usize) -> Result<()> {
    if !(1..=MAX_HORIZON).contains(&horizon) {
        return Err(crate::Error::invalid(
            "predict",
            "horizon",
            format!("{horizon} periods: between 1 and {MAX_HORIZON}"),
        ));
    }
    Ok(())
}

/// The notes on the network's out-of-domain inputs: one line per DOF, and
/// a warning for each DOF over [`DOMAIN_WARNING`].
/// `auto`: the factors came from `--rho auto`.
pub fn domain_notes(domain: &[DomainShare], rho: &RhoTable, auto: bool) -> Vec<String> {
    let mut notes = Vec::new();
    for (d, r) in domain.iter().zip(&rho.0) {
        notes.push(format!(
            "  {}: rho position {:.4} velocity {:.4} acceleration {:.4}; {:.2} % of {} conditioned inputs outside the training domain (|input| > {:.1})",
            d.dof,
            r.position,
            r.velocity,
            r.acceleration,
            100.0 * d.fraction,
            d.inputs,
            crate::motion::measurements::TRAINING_DOMAIN
        ));
    }
    for d in domain.iter().filter(|d| d.fraction > DOMAIN_WARNING) {
        notes.push(format!(
            "warning: {:.1} % of the network's inputs for {} are outside its training domain: the network saturates there; {}",
            100.0 * d.fraction,
            d.dof,
            if auto {
                "the leading samples did not hold the fastest motion: give larger --rho-* factors"
            } else {
                "try --rho auto or larger --rho-* factors"
            }
        ));
    }
    notes
}

/// Runs the job.
pub fn run(job: &PredictJob) -> Result<PredictOutcome> {
    check_horizon(job.horizon)?;
    let file = read_measurements(&job.input, job.jitter_tolerance)?;
    let rho = job.rho.table(&file);
    rho.validate("rho")?;
    let net: Option<&dyn DisplacementMap> = match job.method {
        Method::Network => Some(job.network.as_ref().ok_or_else(|| {
            crate::Error::invalid("predict", "model", "the network method needs a model file")
        })? as &dyn DisplacementMap),
        _ => None,
    };
    let config = crate::predict::OnlineConfig {
        dofs: file.dofs,
        period: file.period,
        horizon: job.horizon,
        rho: &rho,
        classical: ClassicalParams::default(),
        network: net,
    };
    let mut predictor = crate::predict::online::build(job.method, &config)?;
    let predicted = file.predict(predictor.as_mut())?;
    drop(predictor);
    let score = file.error_vs_measured(&predicted, job.horizon);
    let decimals = file.time_decimals();
    let mut notes = file.sampling_notes();
    notes.push(format!(
        "{} {} period(s) ahead against the measurement then: position RMS {:.3} (the file's unit; {:.3} % of the working range {:.1}), max {:.3}{} over {} scored steps",
        job.method,
        job.horizon,
        score.position_rms,
        score.position_rms_pct,
        file.working_range(),
        score.position_max,
        score
            .angle_rms
            .map(|a| format!(", angle RMS {a:.3} deg"))
            .unwrap_or_default(),
        score.steps
    ));
    let rows = predicted
        .into_iter()
        .map(|r| (round_time(r.time, decimals), r.prediction))
        .collect();
    let domain = (job.method == Method::Network).then(|| file.out_of_domain(&rho));
    if let Some(d) = &domain {
        notes.push(format!(
            "rho {}:",
            match job.rho {
                RhoChoice::Auto(_) => format!(
                    "auto (largest input of the first {} samples -> {:.1})",
                    crate::motion::measurements::AUTO_RHO_SAMPLES,
                    crate::motion::measurements::TRAINING_DOMAIN
                ),
                RhoChoice::Fixed(_) => "as given".to_string(),
            }
        ));
        notes.extend(domain_notes(d, &rho, matches!(job.rho, RhoChoice::Auto(_))));
    }
    Ok(PredictOutcome {
        file,
        rows,
        rho,
        domain,
        notes,
        score,
    })
}
