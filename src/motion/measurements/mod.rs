//! Sampled poses of one object from a CSV file whose header names the DOFs
//! present: `t` and one to six distinct names of `x,y,z,theta,phi,psi` in
//! any order (`t,x,y,theta` planar, `t,x,y,z,theta,phi,psi` spatial,
//! `t,x,y,z` a point in space, `t,x,y` a point in a plane, `t,theta` an
//! orientation alone: [`crate::predict::DofSet::object`]).
//!
//! Two readers:
//! - [`read_csv`] / [`Measurements`]: planar or spatial files sampled
//!   uniformly to one part in a million, refused otherwise (the generated
//!   scenarios and the paper's experiments);
//! - [`read_measurements`] / [`MeasurementFile`]: measurements as they come.
//!   The period is the median step between rows. A step within the jitter
//!   tolerance of it (default 1 % of the period) is accepted as it is; a
//!   larger irregularity, a gap (a step over [`GAP_PERIODS`] periods) or time
//!   that does not increase breaks the file into segments. Each break is
//!   counted and reported ([`Break`]); every predictor restarts its window
//!   (and its state) at the first row after a break, so nothing is ever
//!   predicted from samples on both sides of one, and a prediction is scored
//!   only against a measurement of its own segment. A row with an empty or
//!   NaN value (a tracker's dropout) is skipped and counted, and the next
//!   row starts a new segment ([`BreakKind::Dropout`]), unless
//!   [`ReadOptions::strict`] refuses it. The `t` column is converted to
//!   seconds from its unit ([`TimeUnit`]); a period outside
//!   [`PERIOD_MIN`]..[`PERIOD_MAX`] (0.1 ms to 10 s) is refused, naming the
//!   time-unit option.
//!
//! The seams: [`uniform`] owns the uniform reader; [`rows`] the row parser
//! every non-uniform reader shares; [`sampling`] the sampling rules (period,
//! breaks) and their statistics, counted once per sample by one tally;
//! [`stream`] the constant-memory reader; [`file`] the whole file, which is
//! the stream's rows collected and counted by the same tally; [`score`] the
//! errors of predictions against measurements and the training-domain
//! counts; [`predictions`] the CSV of predictions.

pub mod file;
pub mod predictions;
pub mod rows;
pub mod sampling;
pub mod score;
pub mod stream;
pub mod uniform;

pub use file::{
    MeasurementFile, PredictedRow, parse_measurements, parse_measurements_with, read_measurements,
    read_measurements_with,
};
pub use predictions::{
    prediction_header, prediction_header_for, write_predictions_csv, write_predictions_csv_for,
};
pub use rows::RowReader;
pub use sampling::{
    AUTO_RHO_SAMPLES, Break, BreakKind, DEFAULT_JITTER_TOLERANCE, GAP_PERIODS, PERIOD_MAX,
    PERIOD_MIN, ReadOptions, TRAINING_DOMAIN, TimeUnit, decimal_scale, round_time, round_time_by,
    time_decimals,
};
pub use score::{
    DomainCounter, DomainShare, ErrorAtUse, ErrorVsMeasured, ScoreCounter, periods_at_use,
};
pub use stream::{LEAD_ROWS, MeasurementStream, StreamSample};
pub use uniform::{Measurements, parse_csv, read_csv};
