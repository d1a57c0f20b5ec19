//! The whole file: the stream's rows ([`RowReader`]) collected, the period
//! taken over all of them, the segments between breaks kept, and the
//! statistics counted by the tally the stream uses ([`SamplingTally`]);
//! predicting along every segment.

use std::ops::Range;
use std::path::Path;

use super::rows::RowReader;
use super::sampling::{
    AUTO_RHO_SAMPLES, Break, BreakKind, ReadOptions, SamplingTally, check_finite, check_period,
    check_row, check_tolerance, lead_rho, period_of, round_time, time_decimals, window_in,
};
use crate::predict::{
    ClassicalParams, DisplacementMap, DofSet, Method, OnlineConfig, OnlinePredictor, Prediction,
    Quantity, Rho, RhoTable, WINDOW_LEN,
};
use crate::{Error, Result};

/// Measurements as they come: the DOFs the header names, the period taken
/// as the median step, and the segments between breaks in the sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasurementFile {
    /// The file (or input) name, for messages.
    pub source: String,
    /// The DOFs of the file, in column order.
    pub dofs: DofSet,
    /// Time of every sample, seconds, as measured.
    pub times: Vec<f64>,
    /// `samples[k]`: the DOF values of sample `k`, in column order.
    pub samples: Vec<Vec<f64>>,
    /// The sampling period, seconds: the median of the positive steps (the
    /// first step when every step is within one part in a million of it).
    pub period: f64,
    /// The jitter tolerance, as a fraction of the period.
    pub tolerance: f64,
    /// Ranges of sample indices sampled regularly, in order; they cover
    /// every sample.
    pub segments: Vec<Range<usize>>,
    /// Every break between segments, in order.
    pub breaks: Vec<Break>,
    /// SHA-256 of the file's bytes, hashed as it was read (`None` for
    /// measurements parsed from memory).
    pub sha256: Option<String>,
    /// The statistics of the sampling, counted once as the file was read.
    tally: SamplingTally,
    /// The dropout rows, in order.
    dropout_rows: Vec<usize>,
    /// The row (1 is the header) the samples start from: 2 for a whole
    /// file, the first row of a part ([`MeasurementFile::part`]).
    first_row: usize,
}

/// The row (1 is the header) of sample `k` of rows counted from
/// `first_row` from which the rows `dropouts` (in order, each after
/// `first_row` but the leading ones of a whole file) were left out.
fn row_with_dropouts(dropouts: &[usize], first_row: usize, k: usize) -> usize {
    let mut row = first_row + k;
    for &d in dropouts {
        if d <= row {
            row += 1;
        } else {
            break;
        }
    }
    row
}

/// A prediction made at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PredictedRow {
    /// Index of the sample it was made at (the latest sample in).
    pub sample: usize,
    /// The instant it is for: that sample's time plus `horizon` periods,
    /// at the precision of the file's times ([`time_decimals`]).
    pub time: f64,
    /// Position, velocity, acceleration of every DOF.
    pub prediction: Prediction,
}

impl MeasurementFile {
    /// Checks the values, takes the period as the median step and splits
    /// the samples into segments; `tolerance` is the accepted jitter as a
    /// fraction of the period, `source` names the input.
    pub fn new(
        dofs: DofSet,
        times: Vec<f64>,
        samples: Vec<Vec<f64>>,
        tolerance: f64,
        source: &str,
    ) -> Result<Self> {
        MeasurementFile::with_options(dofs, times, samples, &ReadOptions::new(tolerance), source)
    }

    /// [`MeasurementFile::new`] by `options`: unless `options.strict`, a
    /// row with a NaN value is a dropout, left out and counted, and the
    /// next sample starts a new segment. `times` are in seconds already
    /// (`options.time_unit` names the unit they were read in, for the
    /// period's check).
    pub fn with_options(
        dofs: DofSet,
        mut times: Vec<f64>,
        mut samples: Vec<Vec<f64>>,
        options: &ReadOptions,
        source: &str,
    ) -> Result<Self> {
        let tolerance = options.tolerance;
        check_tolerance(source, tolerance)?;
        let mut dropout_rows = Vec::new();
        if times.len() == samples.len() {
            for (k, (t, s)) in times.iter().zip(&samples).enumerate() {
                if s.len() == dofs.len() && check_row(source, dofs, k + 2, (*t, s), options.strict)?
                {
                    dropout_rows.push(k + 2);
                }
            }
        }
        if !dropout_rows.is_empty() {
            let keep = |k: usize| dropout_rows.binary_search(&(k + 2)).is_err();
            let mut k = 0;
            times.retain(|_| (keep(k), k += 1).0);
            k = 0;
            samples.retain(|_| (keep(k), k += 1).0);
        }
        let row_of = |k: usize| row_with_dropouts(&dropout_rows, 2, k);
        if times.len() < WINDOW_LEN || times.len() != samples.len() {
            return Err(Error::invalid(
                source,
                "rows",
                format!(
                    "{} samples{}: at least {WINDOW_LEN} are needed to predict",
                    times.len().min(samples.len()),
                    match dropout_rows.len() {
                        0 => String::new(),
                        d => format!(" ({d} dropout row(s) skipped)"),
                    }
                ),
            ));
        }
        for (k, (t, s)) in times.iter().zip(&samples).enumerate() {
            if s.len() != dofs.len() {
                if !t.is_finite() {
                    check_finite(source, dofs, row_of(k), *t, &[])?;
                }
                return Err(Error::invalid(
                    source,
                    format!("row {}", row_of(k)),
                    format!("{} values, expected {}", s.len(), dofs.len()),
                ));
            }
            check_finite(source, dofs, row_of(k), *t, s)?;
        }
        let period = period_of(source, &times)?;
        check_period(source, period, options.time_unit)?;
        Self::with_period(
            dofs,
            (times, samples),
            (period, tolerance),
            (dropout_rows, 2),
            source,
        )
    }

    /// [`MeasurementFile::new`] with the period given (the values already
    /// checked): the segments and breaks that period gives, a new segment
    /// after each of the `dropout_rows` (rows as the input numbers them,
    /// the samples starting at `first_row`).
    fn with_period(
        dofs: DofSet,
        (times, samples): (Vec<f64>, Vec<Vec<f64>>),
        (period, tolerance): (f64, f64),
        (dropout_rows, first_row): (Vec<usize>, usize),
        source: &str,
    ) -> Result<Self> {
        let mut tally = SamplingTally::new(period, tolerance, time_decimals(&times), usize::MAX)
            .from_row(first_row);
        let mut segments = Vec::new();
        let mut start = 0;
        let mut dropouts = dropout_rows.iter().peekable();
        for (k, (t, s)) in times.iter().zip(&samples).enumerate() {
            // The dropout rows before this sample's row, counted in order.
            while dropouts.next_if(|&&r| r <= tally.next_row()).is_some() {
                tally.dropout();
            }
            if tally.take(*t, s).is_some() {
                segments.push(start..k);
                start = k;
            }
        }
        for _ in dropouts {
            tally.dropout();
        }
        segments.push(start..times.len());
        if tally.longest() < WINDOW_LEN {
            return Err(tally.no_run_error(source));
        }
        Ok(MeasurementFile {
            source: source.to_string(),
            dofs,
            times,
            samples,
            period,
            tolerance,
            segments,
            breaks: tally.listed_breaks().to_vec(),
            sha256: None,
            tally,
            dropout_rows,
            first_row,
        })
    }

    /// The rows (1 is the header) that were dropouts, skipped.
    pub fn dropout_rows(&self) -> &[usize] {
        &self.dropout_rows
    }

    /// Dropout rows (an empty or NaN value), skipped.
    pub fn dropouts(&self) -> usize {
        self.dropout_rows.len()
    }

    /// The row in the input (1 is the header) of sample `k`.
    pub fn row_of(&self, k: usize) -> usize {
        row_with_dropouts(&self.dropout_rows, self.first_row, k)
    }

    /// The samples `rows` as a file of their own, named `source`: one part
    /// of a chronological split (fitting on one part, scoring on the
    /// other). It keeps the whole file's period and tolerance, so its
    /// segments and breaks are the whole file's inside `rows` (a dropout
    /// inside it still restarts the window after it), its rows are numbered
    /// as the file numbers them, and its first row starts a segment: no
    /// window or filter state reaches across the split.
    pub fn part(&self, rows: Range<usize>, source: &str) -> Result<MeasurementFile> {
        let first_row = self.row_of(rows.start);
        let last_row = self.row_of(rows.end.max(rows.start + 1) - 1);
        let dropouts = self
            .dropout_rows
            .iter()
            .copied()
            .filter(|&d| d > first_row && d < last_row)
            .collect();
        let mut part = Self::with_period(
            self.dofs,
            (
                self.times[rows.clone()].to_vec(),
                self.samples[rows].to_vec(),
            ),
            (self.period, self.tolerance),
            (dropouts, first_row),
            source,
        )?;
        part.sha256 = self.sha256.clone();
        Ok(part)
    }

    /// The statistics of the sampling (gaps, restarts, jitter, working
    /// range, notes), counted over the whole file by the tally the stream
    /// counts its rows with.
    pub fn tally(&self) -> &SamplingTally {
        &self.tally
    }

    /// How many samples.
    pub fn len(&self) -> usize {
        self.tally.len()
    }

    /// Whether there is no sample (never true of a file that was read).
    pub fn is_empty(&self) -> bool {
        self.tally.is_empty()
    }

    /// Breaks that are gaps.
    pub fn gaps(&self) -> usize {
        self.tally.gaps()
    }

    /// How many times the predictors restart: one per break, whatever its kind.
    pub fn restarts(&self) -> usize {
        self.tally.restarts()
    }

    /// The largest departure of a step from the period inside a segment
    /// (the jitter accepted), seconds.
    pub fn max_jitter(&self) -> f64 {
        self.tally.max_jitter()
    }

    /// The working range: the largest extent (maximum minus minimum) of a
    /// linear DOF over the file, in its length unit; 0 without linear DOFs.
    pub fn working_range(&self) -> f64 {
        self.tally.working_range(self.dofs)
    }

    /// The segment holding sample `k`.
    pub fn segment_of(&self, k: usize) -> Option<&Range<usize>> {
        self.segments.iter().find(|s| s.contains(&k))
    }

    /// Runs `predictor` along every segment, restarting it at each; one row
    /// per prediction (from the sixth sample of each segment on).
    pub fn predict(&self, predictor: &mut dyn OnlinePredictor) -> Result<Vec<PredictedRow>> {
        if predictor.dofs() != self.dofs {
            return Err(Error::invalid(
                &self.source,
                "header",
                format!(
                    "the file holds {}, the {} predictor was built for {}",
                    self.dofs,
                    predictor.name(),
                    predictor.dofs()
                ),
            ));
        }
        let horizon = predictor.horizon() as f64;
        let decimals = self.time_decimals();
        let mut rows = Vec::new();
        for segment in &self.segments {
            predictor.restart();
            for k in segment.clone() {
                let Some(p) = predictor.push(&self.samples[k])? else {
                    continue;
                };
                for q in Quantity::ALL {
                    if let Some(i) = p.get(q).iter().position(|v| !v.is_finite()) {
                        return Err(Error::invalid(
                            &self.source,
                            format!("row {}", self.row_of(k)),
                            format!(
                                "the predicted {} of {} is {}: the measurements are too large for double precision at this period",
                                q.name(),
                                self.dofs.as_slice()[i].name(),
                                p.get(q)[i]
                            ),
                        ));
                    }
                }
                rows.push(PredictedRow {
                    sample: k,
                    time: round_time(self.times[k] + horizon * self.period, decimals),
                    prediction: p,
                });
            }
        }
        Ok(rows)
    }

    /// Builds the predictor `method` for this file (its DOFs and period)
    /// and runs it along every segment: what `predict` needs in one call.
    /// `rho` applies to every DOF of the paper's modules; `network` is
    /// needed by [`Method::Network`] only.
    pub fn predict_with(
        &self,
        method: Method,
        network: Option<&dyn DisplacementMap>,
        rho: Rho,
        classical: ClassicalParams,
        horizon: usize,
    ) -> Result<Vec<PredictedRow>> {
        let rho = RhoTable::uniform(self.dofs.len(), rho);
        let config = OnlineConfig {
            dofs: self.dofs,
            period: self.period,
            horizon,
            rho: &rho,
            classical,
            network,
        };
        let mut predictor = crate::predict::online::build(method, &config)?;
        self.predict(predictor.as_mut())
    }

    /// The six latest values of DOF `i` at sample `k` (latest first), angles
    /// unwrapped across the window, or `None` when the window would reach
    /// back past the start of `k`'s segment.
    pub(super) fn window_at(&self, i: usize, k: usize) -> Option<[f64; 6]> {
        let segment = self.segment_of(k)?;
        let angle = self.dofs.as_slice()[i].is_angle();
        window_in(|j| self.samples[j][i], segment.start, k, angle)
    }

    /// `--rho auto`: the normalisation factors from the first
    /// [`AUTO_RHO_SAMPLES`] samples, so that the largest magnitude of each
    /// module's inputs there (first differences for the position module,
    /// second and third for the velocity and acceleration modules) maps to
    /// [`TRAINING_DOMAIN`](super::TRAINING_DOMAIN), as the paper's 18 maps to 0.8 with rho = 22.5.
    /// The maximum is pooled over the DOFs of one unit (every linear DOF
    /// shares one set of factors, every angle another): a point moves in
    /// any direction, and the fastest axis of the leading samples tells the
    /// speed the others will reach better than each axis alone (on the
    /// Hawk-Eye file, per axis, 4.7 % of the y inputs fall outside the
    /// domain; pooled, 1.2 %). A quantity whose inputs are all zero there
    /// keeps `fallback`.
    pub fn auto_rho(&self, fallback: Rho) -> RhoTable {
        let after_dropout = |k: usize| {
            self.breaks
                .binary_search_by_key(&k, |b| b.index)
                .is_ok_and(|i| self.breaks[i].kind == BreakKind::Dropout)
        };
        lead_rho(
            self.dofs,
            self.len().min(AUTO_RHO_SAMPLES),
            (self.period, self.tolerance),
            fallback,
            (|k| self.times[k], after_dropout),
            |k, i| self.samples[k][i],
        )
    }

    /// The decimals of the input's time column (see [`time_decimals`]).
    pub fn time_decimals(&self) -> usize {
        self.tally.time_decimals()
    }

    /// The lines `predict` writes on standard error about the sampling:
    /// samples, period, jitter accepted, then every break (at most ten listed).
    pub fn sampling_notes(&self) -> Vec<String> {
        self.tally.sampling_notes(&self.source, self.dofs)
    }
}

/// Reads measurements as they come (see [`MeasurementFile`]), accepting
/// jitter up to `tolerance` of the period; errors name the file, the row and
/// the column. The rows come from the streaming reader's parser
/// ([`RowReader`]); the period, the segments and the checks are
/// [`MeasurementFile::new`]'s, over the whole file.
pub fn read_measurements(path: &Path, tolerance: f64) -> Result<MeasurementFile> {
    read_measurements_with(path, &ReadOptions::new(tolerance))
}

/// [`read_measurements`] by `options` (the unit of `t`, dropouts skipped
/// or refused).
pub fn read_measurements_with(path: &Path, options: &ReadOptions) -> Result<MeasurementFile> {
    let source = path.display().to_string();
    let mut input = crate::io::Hashing::new(crate::io::LineCapped::open(path)?);
    let mut file = parse_measurements_with(&mut input, &source, options)?;
    file.sha256 = Some(input.hex());
    Ok(file)
}

/// [`read_measurements`] of any reader (bytes in memory, a pipe); `source`
/// names it in errors. Lines are not capped here: wrap the input in
/// [`crate::io::LineCapped`] when it is not trusted to be bounded.
pub fn parse_measurements(
    input: impl std::io::Read,
    source: &str,
    tolerance: f64,
) -> Result<MeasurementFile> {
    parse_measurements_with(input, source, &ReadOptions::new(tolerance))
}

/// [`parse_measurements`] by `options`.
pub fn parse_measurements_with(
    input: impl std::io::Read,
    source: &str,
    options: &ReadOptions,
) -> Result<MeasurementFile> {
    let source = source.to_string();
    let mut rows = RowReader::new(input, &source)?;
    rows.configure(options);
    let mut times = Vec::new();
    let mut samples = Vec::new();
    while let Some((t, v)) = rows.next_row()? {
        times.push(t);
        samples.push(v[..rows.dofs.len()].to_vec());
    }
    let dofs = rows.dofs;
    MeasurementFile::with_options(dofs, times, samples, options, &source)
}
