//! The constant-memory reader: [`MeasurementFile`](super::MeasurementFile)'s rules applied row by
//! row, the period fixed from the first [`LEAD_ROWS`] rows, the statistics
//! counted by the same [`SamplingTally`] the whole file uses.

use std::path::Path;

use super::rows::RowReader;
use super::sampling::{
    AUTO_RHO_SAMPLES, Break, LISTED_BREAKS, ReadOptions, SamplingTally, check_period, check_row,
    check_tolerance, lead_rho, period_of, time_decimals,
};
use crate::motion::binary::StreamFormat;
use crate::predict::{DofSet, Rho, RhoTable, WINDOW_LEN};
use crate::{Error, Result};

/// How many leading rows [`MeasurementStream`] reads before it yields the
/// first sample: the period (their median step), the precision of the
/// times ([`time_decimals`]) and `--rho auto` come from them, by the rules
/// [`MeasurementFile`](super::MeasurementFile) applies to a whole file. A file of at most this many
/// rows gets exactly the whole-file period; a longer one keeps the period
/// of its first 4,096 rows (82 s at the Hawk-Eye file's 50 Hz), so memory
/// stays constant whatever the row count.
pub const LEAD_ROWS: usize = 4096;

/// One sample from [`MeasurementStream`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StreamSample {
    /// Index of the sample (0 for the first row after the header; dropout
    /// rows are not samples).
    pub index: usize,
    /// Its row in the input (1 is the header).
    pub row: usize,
    /// Its time, seconds, as measured.
    pub time: f64,
    /// Its DOF values in column order (the first `dofs.len()` are used).
    pub values: [f64; 6],
    /// The break before it, when a new segment starts here (never on the
    /// first sample): every predictor restarts at such a sample.
    pub restart: Option<Break>,
}

/// Measurements as they come, in constant memory: [`MeasurementFile`](super::MeasurementFile)'s
/// rules (finite values, the period, jitter within the tolerance, a break
/// at every gap, irregular step or backwards time) applied row by row, the
/// period fixed from the first [`LEAD_ROWS`] rows. An iterator over the
/// samples; the counts (gaps, restarts, jitter, working range) are complete
/// once it has ended. It ends with an error when no segment has
/// [`WINDOW_LEN`] rows (nothing could be predicted).
pub struct MeasurementStream<R: std::io::Read> {
    rows: RowReader<R>,
    lead: Vec<(f64, [f64; 6])>,
    lead_pos: usize,
    tally: SamplingTally,
    ended: bool,
    strict: bool,
}

impl MeasurementStream<crate::io::LineCapped<std::fs::File>> {
    /// Opens the measurement CSV `path` (each line capped at
    /// [`crate::io::MAX_CSV_LINE`]).
    pub fn open(path: &Path, tolerance: f64) -> Result<Self> {
        MeasurementStream::open_with(path, &ReadOptions::new(tolerance))
    }

    /// [`MeasurementStream::open`] read by `options`.
    pub fn open_with(path: &Path, options: &ReadOptions) -> Result<Self> {
        let source = path.display().to_string();
        MeasurementStream::with_options(
            crate::io::LineCapped::open(path)?,
            &source,
            options,
            StreamFormat::Csv,
        )
    }
}

impl<R: std::io::Read> MeasurementStream<R> {
    /// Reads the header and the first [`LEAD_ROWS`] rows of `input` and
    /// fixes the period; `source` names the input in errors.
    pub fn new(input: R, source: &str, tolerance: f64) -> Result<Self> {
        MeasurementStream::with_format(input, source, tolerance, StreamFormat::Csv)
    }

    /// [`MeasurementStream::new`] of `input` in `format` (CSV, or the
    /// binary records of [`crate::motion::binary`]).
    pub fn with_format(
        input: R,
        source: &str,
        tolerance: f64,
        format: StreamFormat,
    ) -> Result<Self> {
        MeasurementStream::with_options(input, source, &ReadOptions::new(tolerance), format)
    }

    /// [`MeasurementStream::with_format`] read by `options` (the unit of
    /// `t`, dropouts skipped or refused). A dropout row (an empty or NaN
    /// value) is skipped and counted, and the next sample restarts every
    /// predictor ([`BreakKind::Dropout`](super::BreakKind::Dropout)).
    pub fn with_options(
        input: R,
        source: &str,
        options: &ReadOptions,
        format: StreamFormat,
    ) -> Result<Self> {
        let mut rows = RowReader::with_format(input, source, format)?;
        rows.configure(options);
        let tolerance = options.tolerance;
        check_tolerance(source, tolerance)?;
        let mut lead = Vec::new();
        while lead.len() < LEAD_ROWS {
            match rows.next_row()? {
                Some(r) => lead.push(r),
                None => break,
            }
        }
        let dofs = rows.dofs;
        let mut samples = 0;
        for (k, (t, s)) in lead.iter().enumerate() {
            let dropout = check_row(source, dofs, k + 2, (*t, &s[..dofs.len()]), options.strict)?;
            samples += usize::from(!dropout);
        }
        if samples < WINDOW_LEN && lead.len() < LEAD_ROWS {
            return Err(Error::invalid(
                source,
                "rows",
                format!(
                    "{samples} samples{}: at least {WINDOW_LEN} are needed to predict",
                    match lead.len() - samples {
                        0 => String::new(),
                        d => format!(" ({d} dropout row(s) skipped)"),
                    }
                ),
            ));
        }
        let times: Vec<f64> = lead.iter().map(|r| r.0).collect();
        let period = period_of(source, &times)?;
        check_period(source, period, options.time_unit)?;
        let decimals = time_decimals(&times);
        Ok(MeasurementStream {
            rows,
            lead,
            lead_pos: 0,
            tally: SamplingTally::new(period, tolerance, decimals, LISTED_BREAKS),
            ended: false,
            strict: options.strict,
        })
    }

    /// The input's name.
    pub fn source(&self) -> &str {
        self.rows.source()
    }

    /// The DOFs of the input, in column order.
    pub fn dofs(&self) -> DofSet {
        self.rows.dofs
    }

    /// The statistics of the samples yielded so far: gaps, restarts, the
    /// jitter accepted, the working range, the sampling notes (complete
    /// once the stream has ended). The period and the decimals of the
    /// times are those of the first [`LEAD_ROWS`] rows.
    pub fn tally(&self) -> &SamplingTally {
        &self.tally
    }

    /// The sampling period, seconds (from the first [`LEAD_ROWS`] rows).
    pub fn period(&self) -> f64 {
        self.tally.period()
    }

    /// The jitter tolerance, as a fraction of the period.
    pub fn tolerance(&self) -> f64 {
        self.tally.tolerance()
    }

    /// The decimals of the time column (of the first [`LEAD_ROWS`] rows).
    pub fn time_decimals(&self) -> usize {
        self.tally.time_decimals()
    }

    /// Samples yielded so far.
    pub fn len(&self) -> usize {
        self.tally.len()
    }

    /// Whether no sample was yielded yet.
    pub fn is_empty(&self) -> bool {
        self.tally.is_empty()
    }

    /// Dropout rows skipped, so far.
    pub fn dropouts(&self) -> usize {
        self.tally.dropouts()
    }

    /// Breaks that are gaps, so far.
    pub fn gaps(&self) -> usize {
        self.tally.gaps()
    }

    /// Restarts (one per break), so far.
    pub fn restarts(&self) -> usize {
        self.tally.restarts()
    }

    /// The first breaks (at most ten), for notes.
    pub fn listed_breaks(&self) -> &[Break] {
        self.tally.listed_breaks()
    }

    /// The largest departure of a step from the period inside a segment,
    /// seconds, so far.
    pub fn max_jitter(&self) -> f64 {
        self.tally.max_jitter()
    }

    /// The largest extent of a linear DOF so far (see
    /// [`MeasurementFile::working_range`](super::MeasurementFile::working_range)).
    pub fn working_range(&self) -> f64 {
        self.tally.working_range(self.dofs())
    }

    /// `--rho auto` over the first [`AUTO_RHO_SAMPLES`] samples, as
    /// [`MeasurementFile::auto_rho`](super::MeasurementFile::auto_rho) computes it.
    pub fn auto_rho(&self, fallback: Rho) -> RhoTable {
        // The leading samples: dropout rows left out, the sample after one
        // starting a new segment.
        let n = self.dofs().len();
        let mut lead = Vec::with_capacity(AUTO_RHO_SAMPLES);
        let mut after_dropout = false;
        for (t, v) in &self.lead {
            if lead.len() == AUTO_RHO_SAMPLES {
                break;
            }
            if v[..n].iter().any(|x| x.is_nan()) {
                after_dropout = true;
                continue;
            }
            lead.push((*t, *v, after_dropout));
            after_dropout = false;
        }
        lead_rho(
            self.dofs(),
            lead.len(),
            (self.tally.period(), self.tally.tolerance()),
            fallback,
            (|k| lead[k].0, |k| lead[k].2),
            |k, i| lead[k].1[i],
        )
    }

    /// The lines `predict` writes on standard error about the sampling
    /// (those of [`MeasurementFile::sampling_notes`](super::MeasurementFile::sampling_notes)); complete once the
    /// stream has ended.
    pub fn sampling_notes(&self) -> Vec<String> {
        self.tally.sampling_notes(self.source(), self.dofs())
    }

    /// The next sample written into `sample` (its values past `dofs.len()`
    /// untouched): `Ok(false)` at the end of a stream that had a run to
    /// predict, the error the iterator would give otherwise. What
    /// [`Iterator::next`] does, without a sample moved per row; after
    /// `false` or an error `sample` is partly overwritten and the stream
    /// gives nothing more.
    #[inline]
    pub fn read_into(&mut self, sample: &mut StreamSample) -> Result<bool> {
        if self.ended {
            return Ok(false);
        }
        match self.advance(sample) {
            Ok(true) => Ok(true),
            Ok(false) => {
                self.ended = true;
                if self.tally.longest() < WINDOW_LEN {
                    Err(self.tally.no_run_error(self.rows.source()))
                } else {
                    Ok(false)
                }
            }
            Err(e) => {
                self.ended = true;
                Err(e)
            }
        }
    }

    #[inline]
    fn advance(&mut self, sample: &mut StreamSample) -> Result<bool> {
        let n = self.rows.dofs.len();
        loop {
            let row = self.tally.next_row();
            if self.lead_pos < self.lead.len() {
                // Checked when the lead was read.
                let (t, v) = &self.lead[self.lead_pos];
                self.lead_pos += 1;
                sample.time = *t;
                sample.values[..n].copy_from_slice(&v[..n]);
            } else {
                if !self.rows.read_row(&mut sample.time, &mut sample.values)? {
                    return Ok(false);
                }
                check_row(
                    self.rows.source(),
                    self.rows.dofs,
                    row,
                    (sample.time, &sample.values[..n]),
                    self.strict,
                )?;
            }
            if sample.values[..n].iter().any(|v| v.is_nan()) {
                self.tally.dropout();
                continue;
            }
            sample.index = self.tally.len();
            sample.row = row;
            sample.restart = self.tally.take(sample.time, &sample.values[..n]);
            return Ok(true);
        }
    }
}

impl<R: std::io::Read> Iterator for MeasurementStream<R> {
    type Item = Result<StreamSample>;

    fn next(&mut self) -> Option<Self::Item> {
        let mut sample = StreamSample::default();
        match self.read_into(&mut sample) {
            Ok(true) => Some(Ok(sample)),
            Ok(false) => None,
            Err(e) => Some(Err(e)),
        }
    }
}
