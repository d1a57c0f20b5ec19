//! `anticipator predict`: run the predictor over a measurement CSV.

use std::path::PathBuf;

use crate::Result;
use crate::predict::Quantity;

/// The furthest `predict` iterates ahead.
pub const MAX_HORIZON: usize = 10_000;
use crate::motion::{Measurements, read_csv};
use crate::net::Network;
use crate::predict::{
    DisplacementMap, ExactCubic, FloatPredictor, PaperCubic, Prediction, Rho, RhoTable,
    StreamingPredictor,
};

/// Which displacement map to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The trained network.
    Network,
    /// The paper's cubic model.
    Cubic,
    /// Exact cubic extrapolation.
    ExactCubic,
}

/// What `predict` was asked to do.
#[derive(Clone, Debug)]
pub struct PredictJob {
    /// The measurement CSV.
    pub input: PathBuf,
    /// The displacement map.
    pub method: Method,
    /// The network (for [`Method::Network`]).
    pub network: Option<Network>,
    /// Normalisation factors, applied to every DOF.
    pub rho: Rho,
    /// Periods ahead (1 = the next sample).
    pub horizon: usize,
}

/// Predictions for every row from the sixth on: `(predicted instant, prediction)`.
pub fn predict_measurements(
    m: &Measurements,
    map: impl DisplacementMap,
    rho: Rho,
    horizon: usize,
) -> Result<Vec<(f64, Prediction)>> {
    if !(1..=MAX_HORIZON).contains(&horizon) {
        return Err(crate::Error::invalid(
            "predict",
            "horizon",
            format!("{horizon} periods: between 1 and {MAX_HORIZON}"),
        ));
    }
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
            rows.push((t + horizon as f64 * m.period, p));
        }
    }
    Ok(rows)
}

/// Runs the job.
pub fn run(job: &PredictJob) -> Result<(Measurements, Vec<(f64, Prediction)>)> {
    let m = read_csv(&job.input)?;
    // Errors of the prediction name the input file.
    let named = |e: crate::Error| match e {
        crate::Error::Invalid { field, message, .. } if field.starts_with("row ") => {
            crate::Error::invalid(job.input.display().to_string(), field, message)
        }
        other => other,
    };
    let rows = match job.method {
        Method::Cubic => {
            predict_measurements(&m, PaperCubic, job.rho, job.horizon).map_err(named)?
        }
        Method::ExactCubic => {
            predict_measurements(&m, ExactCubic, job.rho, job.horizon).map_err(named)?
        }
        Method::Network => {
            let net = job.network.as_ref().ok_or_else(|| {
                crate::Error::invalid("predict", "model", "the network method needs a model file")
            })?;
            predict_measurements(&m, net, job.rho, job.horizon).map_err(named)?
        }
    };
    Ok((m, rows))
}
