//! Sampled poses of one object: a CSV file with header `t,x,y,theta`
//! (planar) or `t,x,y,z,theta,phi,psi` (spatial), uniformly sampled in time.

use std::path::Path;

use crate::predict::{ObjectKind, Prediction, Quantity};
use crate::{Error, Result};

/// Relative tolerance on the sampling period between rows.
const PERIOD_TOLERANCE: f64 = 1e-6;

/// Uniformly sampled poses.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurements {
    /// Planar or spatial.
    pub kind: ObjectKind,
    /// Time of every sample, seconds.
    pub times: Vec<f64>,
    /// `samples[k]`: the DOF values of sample `k`, in [`ObjectKind::dofs`] order.
    pub samples: Vec<Vec<f64>>,
    /// The sampling period, seconds.
    pub period: f64,
}

impl Measurements {
    /// Checks that there are at least six samples, that every value is
    /// finite and that time increases uniformly; `source` names the input.
    pub fn new(
        kind: ObjectKind,
        times: Vec<f64>,
        samples: Vec<Vec<f64>>,
        source: &str,
    ) -> Result<Self> {
        let row = |k: usize| format!("row {}", k + 2);
        if times.len() < 6 {
            return Err(Error::invalid(
                source,
                "rows",
                format!("{} samples: at least 6 are needed to predict", times.len()),
            ));
        }
        for (k, (t, s)) in times.iter().zip(&samples).enumerate() {
            if !t.is_finite() {
                return Err(Error::invalid(
                    source,
                    format!("{}, column t", row(k)),
                    format!("{t} is not finite"),
                ));
            }
            if s.len() != kind.dofs().len() {
                return Err(Error::invalid(
                    source,
                    row(k),
                    format!("{} values, expected {}", s.len(), kind.dofs().len()),
                ));
            }
            for (v, d) in s.iter().zip(kind.dofs()) {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        source,
                        format!("{}, column {}", row(k), d.name()),
                        format!("{v} is not finite"),
                    ));
                }
            }
        }
        let period = times[1] - times[0];
        for k in 1..times.len() {
            let dt = times[k] - times[k - 1];
            if dt <= 0.0 {
                return Err(Error::invalid(
                    source,
                    format!("{}, column t", row(k)),
                    format!(
                        "time {} does not increase (previous row {})",
                        times[k],
                        times[k - 1]
                    ),
                ));
            }
            if (dt - period).abs() > PERIOD_TOLERANCE * period.abs().max(1e-300) + 1e-12 {
                return Err(Error::invalid(
                    source,
                    format!("{}, column t", row(k)),
                    format!(
                        "step {dt} s differs from the first step {period} s: sampling must be uniform"
                    ),
                ));
            }
        }
        Ok(Measurements {
            kind,
            times,
            samples,
            period,
        })
    }
}

/// Reads a measurement CSV; errors name the file, the row and the column.
pub fn read_csv(path: &Path) -> Result<Measurements> {
    let source = path.display().to_string();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| csv_error(&source, e))?;
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| csv_error(&source, e))?
        .iter()
        .map(str::to_string)
        .collect();
    if headers.first().map(String::as_str) != Some("t") {
        return Err(Error::invalid(
            &source,
            "header",
            format!(
                "{:?}: the first column must be t",
                headers.first().map(String::as_str).unwrap_or("")
            ),
        ));
    }
    let names: Vec<&str> = headers[1..].iter().map(String::as_str).collect();
    let kind = ObjectKind::from_columns(&names).ok_or_else(|| {
        let known = ["t", "x", "y", "z", "theta", "phi", "psi"];
        let unknown: Vec<&str> = names.iter().copied().filter(|n| !known.contains(n)).collect();
        let detail = if unknown.is_empty() {
            "missing or misplaced columns".to_string()
        } else {
            format!("unknown column(s) {unknown:?}")
        };
        Error::invalid(
            &source,
            "header",
            format!("{headers:?}: {detail}; expected t,x,y,theta (planar) or t,x,y,z,theta,phi,psi (spatial)"),
        )
    })?;
    let mut times = Vec::new();
    let mut samples = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| csv_error(&source, e))?;
        let row = k + 2;
        let mut values = Vec::with_capacity(headers.len());
        for (field, name) in record.iter().zip(&headers) {
            let v: f64 = field.parse().map_err(|_| {
                Error::invalid(
                    &source,
                    format!("row {row}, column {name}"),
                    format!("{field:?} is not a number"),
                )
            })?;
            values.push(v);
        }
        times.push(values[0]);
        samples.push(values[1..].to_vec());
    }
    Measurements::new(kind, times, samples, &source)
}

fn csv_error(source: &str, e: csv::Error) -> Error {
    let location = e
        .position()
        .map(|p| format!("row {}", p.line()))
        .unwrap_or_else(|| "file".to_string());
    match e.kind() {
        csv::ErrorKind::Io(_) => Error::invalid(source, "file", e.to_string()),
        _ => Error::invalid(source, location, e.to_string()),
    }
}

/// The header of a prediction CSV: `t`, positions, `v_` velocities, `a_` accelerations.
pub fn prediction_header(kind: ObjectKind) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for q in Quantity::ALL {
        let prefix = match q {
            Quantity::Position => "",
            Quantity::Velocity => "v_",
            Quantity::Acceleration => "a_",
        };
        h.extend(kind.dofs().iter().map(|d| format!("{prefix}{}", d.name())));
    }
    h
}

/// Writes predictions (`(predicted instant, prediction)`) as CSV.
pub fn write_predictions_csv<W: std::io::Write>(
    writer: W,
    kind: ObjectKind,
    rows: &[(f64, Prediction)],
) -> Result<()> {
    let mut w = csv::Writer::from_writer(writer);
    let io = |e: csv::Error| Error::Unsupported(format!("writing predictions: {e}"));
    w.write_record(prediction_header(kind)).map_err(io)?;
    for (t, p) in rows {
        let mut record = vec![t.to_string()];
        for q in Quantity::ALL {
            record.extend(p.get(q).iter().map(|v| v.to_string()));
        }
        w.write_record(&record).map_err(io)?;
    }
    w.flush()
        .map_err(|e| Error::Unsupported(format!("writing predictions: {e}")))?;
    Ok(())
}
