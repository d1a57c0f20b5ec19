//! `anticipator predict`: run any of the nine predictors over measurements
//! as they come ([`MeasurementStream`]): the DOFs the header names, sampling
//! jitter within a tolerance, restarts at every break, `--rho auto`, and the
//! share of the network's inputs that left its training domain. The
//! method's free parameters are fitted by the report's protocol
//! ([`crate::harness::fit`]: on the first part of the file, scored on the
//! rest; on another file; or as given), so `predict` and `report --input`
//! give one method one set of parameters and one score. It streams: each
//! prediction is written as soon as it is made, in constant memory whatever
//! the row count (the period and the time precision come from the first
//! [`crate::motion::measurements::LEAD_ROWS`] rows); only a fit on the
//! file's own first part reads that part into memory first.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::CommandOption;
use crate::Result;
use crate::harness::fit::{Fit, FitInputs, FitOn, FitSpec};
use crate::motion::MeasurementFile;
use crate::motion::Measurements;
pub use crate::motion::binary::StreamFormat;
use crate::motion::measurements::{
    DomainCounter, DomainShare, MeasurementStream, ReadOptions, ScoreCounter, StreamSample,
    TimeUnit, decimal_scale, prediction_header_for, round_time, round_time_by, time_decimals,
};
use crate::net::Network;
use crate::predict::DofSet;
use crate::predict::{
    DisplacementMap, FloatPredictor, Prediction, Quantity, Rho, RhoTable, StreamingPredictor,
};

pub use crate::predict::Method;

/// The furthest `predict` iterates ahead.
pub const MAX_HORIZON: usize = 10_000;

/// A share of out-of-domain inputs above this draws a warning (1 %).
pub const DOMAIN_WARNING: f64 = 0.01;

/// The network's output at zero input, times rho, above this fraction of
/// the root mean square of the motion per period a module's prediction
/// rests on draws a warning (10 %): there the bias, not the motion, is the
/// prediction.
pub const BIAS_WARNING: f64 = 0.1;

/// The warnings about the network's zero-input bias, one line per DOF: each
/// module whose offset `rho x f(0, 0, 0)` is past [`BIAS_WARNING`] of the
/// motion per period its prediction rests on (`motion_rms(dof, quantity)`:
/// the step for position and velocity, the second difference for the
/// acceleration), with the offset it adds to every prediction in the file's
/// units (a slide at constant velocity predicts an acceleration of
/// `rho f(0) / T^2` where the truth is 0).
pub fn bias_notes(
    net: &dyn DisplacementMap,
    dofs: DofSet,
    rho: &RhoTable,
    period: f64,
    motion_rms: impl Fn(usize, Quantity) -> f64,
) -> Vec<String> {
    let bias = net.displacement([0.0; 3]);
    let mut notes = Vec::new();
    for (i, d) in dofs.as_slice().iter().enumerate() {
        let r = rho.0.get(i).copied().unwrap_or(rho.0[0]);
        let mut parts = Vec::new();
        for (k, q) in Quantity::ALL.into_iter().enumerate() {
            let offset = r.get(q) * bias;
            let rms = motion_rms(i, q);
            if offset == 0.0 || offset.abs() <= BIAS_WARNING * rms {
                continue;
            }
            parts.push(format!(
                "{:.4}{} to every {} prediction ({})",
                offset / period.powi(k as i32),
                ["", "/s", "/s^2"][k],
                q.name(),
                if rms > 0.0 {
                    format!(
                        "{:.0} % of the motion it rests on",
                        100.0 * offset.abs() / rms
                    )
                } else {
                    "the file shows no such motion".to_string()
                }
            ));
        }
        if !parts.is_empty() {
            notes.push(format!(
                "warning: {}: the network's zero-input bias (f(0) = {bias:.3e}, times rho) adds {}; where {} moves slowly the bias is the prediction: try {} cubic or smaller {} factors",
                d.name(),
                parts.join(", "),
                d.name(),
                CommandOption::Method.shown(),
                CommandOption::RhoFactors.shown()
            ));
        }
    }
    notes
}

/// The one-step (or `--horizon K`) error of the predictions against the
/// measurements they predicted is in [`PredictOutcome::notes`].
pub type Score = crate::motion::ErrorVsMeasured;

/// How the paper's modules are normalised: the report's choice
/// ([`crate::harness::measured::RhoSpec`]: fixed, `--rho auto`, or fitted
/// by the protocol), one type for both commands.
pub use crate::harness::measured::RhoSpec as RhoChoice;

/// The factors `rho` gives before any fit: fixed ones for every DOF of
/// `stream`, or from its leading samples with `--rho auto`; `None` when
/// the protocol fits them.
fn rho_before_fit<R: std::io::Read>(
    rho: RhoChoice,
    stream: &MeasurementStream<R>,
) -> Option<RhoTable> {
    match rho {
        RhoChoice::Fixed(r) => Some(RhoTable::uniform(stream.dofs().len(), r)),
        RhoChoice::Auto(r) => Some(stream.auto_rho(r)),
        RhoChoice::Fitted(_) => None,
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
    /// The unit of `t` when it was given (`None`: seconds, and a period
    /// outside 0.1 ms to 10 s is refused naming the option).
    pub time_unit: Option<TimeUnit>,
    /// Refuse a dropout row (an empty or NaN value) instead of skipping it.
    pub strict: bool,
    /// What the method's free parameters are fitted on, and those given by
    /// hand ([`FitSpec`]; [`FitSpec::none`] runs every parameter as given
    /// or its default, as `--no-fit` does).
    pub fit: FitSpec,
}

impl PredictJob {
    /// How the job reads its input.
    pub fn read_options(&self) -> ReadOptions {
        ReadOptions {
            tolerance: self.jitter_tolerance,
            time_unit: self.time_unit,
            strict: self.strict,
        }
    }
}

/// What `predict` made of the file (the predictions went to the writer).
#[derive(Clone, Debug)]
pub struct PredictOutcome {
    /// The DOFs of the input.
    pub dofs: DofSet,
    /// Samples read.
    pub samples: usize,
    /// Prediction rows written.
    pub rows: usize,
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
        return Err(crate::Error::option(
            "predict",
            crate::CommandOption::Horizon,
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
                format!(
                    "the leading samples did not hold the fastest motion: give larger {} factors",
                    CommandOption::RhoFactors.shown()
                )
            } else {
                format!(
                    "try {} auto or larger {} factors",
                    CommandOption::Rho.shown(),
                    CommandOption::RhoFactors.shown()
                )
            }
        ));
    }
    notes
}

/// The formats of `predict`'s input and output (`--input-format`,
/// `--output-format`): CSV unless asked, or the binary records of
/// [`crate::motion::binary`] (docs/streaming.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Formats {
    /// The measurements'.
    pub input: StreamFormat,
    /// The predictions'.
    pub output: StreamFormat,
}

/// Runs the job with the input and output in `formats`, the predictions to
/// standard output (`output` `None`) or to the file `output`, which is
/// replaced only when the run succeeds ([`crate::io::output::OutputFile`]:
/// a failed or killed run leaves the previous file, or none). A write,
/// flush or sync that fails is an [`crate::Error::Write`] naming the output.
pub fn run_to_formats(
    job: &PredictJob,
    output: Option<&Path>,
    formats: Formats,
) -> Result<PredictOutcome> {
    use crate::io::output::{Checked, OutputFile, STANDARD_OUTPUT, write_error};
    match output {
        Some(path) => {
            let file = OutputFile::create(path)?;
            let name = file.name().to_string();
            let mut out = Checked::new(std::io::BufWriter::with_capacity(1 << 16, file), &name);
            let done = run_formats(job, &mut out, formats);
            let (buffered, done) = out.finish(done)?;
            let file = buffered
                .into_inner()
                .map_err(|e| write_error(&name, e.into_error()))?;
            file.commit()?;
            Ok(done)
        }
        None => {
            let stdout = std::io::stdout().lock();
            let mut out = Checked::new(
                std::io::BufWriter::with_capacity(1 << 16, stdout),
                STANDARD_OUTPUT,
            );
            let done = run_formats(job, &mut out, formats);
            let (buffered, done) = out.finish(done)?;
            buffered
                .into_inner()
                .map(drop)
                .map_err(|e| write_error(STANDARD_OUTPUT, e.into_error()))?;
            Ok(done)
        }
    }
}

/// [`run`] with the input and output in `formats`. A binary input is read
/// as it is (no line cap: its records have no lines; its header is capped
/// at [`crate::motion::binary::MAX_HEADER`]).
pub fn run_formats(
    job: &PredictJob,
    out: &mut dyn Write,
    formats: Formats,
) -> Result<PredictOutcome> {
    check_horizon(job.horizon)?;
    match formats.input {
        StreamFormat::Csv => {
            let stream = MeasurementStream::open_with(&job.input, &job.read_options())?;
            let fit = resolve_fit(job, &stream, Some(StreamFormat::Csv))?;
            run_fitted(job, stream, out, formats.output, fit)
        }
        StreamFormat::Binary => {
            let stream = open_binary(&job.input, &job.read_options())?;
            let fit = resolve_fit(job, &stream, Some(StreamFormat::Binary))?;
            run_fitted(job, stream, out, formats.output, fit)
        }
    }
}

/// The parameters a run uses ([`resolve_fit`]).
#[derive(Clone, Debug)]
pub struct ResolvedFit {
    /// Every parameter of the method, with how each got its value (the
    /// classical parameters and the network's factors).
    pub fit: Fit,
    /// The first sample scored: the held-out part's first of a split, else
    /// 0 (every sample). The predictor restarts there, as `report --input`
    /// scores the held-out part on its own.
    pub scored_from: usize,
}

/// Whether the fitting protocol has anything to fit for `job`'s method:
/// the filters' parameters, the network's factors unless given.
fn has_free_parameters(job: &PredictJob) -> bool {
    match job.method {
        Method::Abg | Method::KalmanCv | Method::KalmanCa => true,
        Method::Network => matches!(job.rho, RhoChoice::Fitted(_)),
        _ => false,
    }
}

/// Fits `job`'s method by the report's protocol ([`crate::harness::fit`])
/// on the data `job.fit` names: another file, read whole; the first part
/// of the input, read whole before the stream is predicted over (only when
/// `reread` says the input can be read again, as the `format` it is in);
/// or nothing. Parameters given by hand are kept.
pub fn resolve_fit<R: std::io::Read>(
    job: &PredictJob,
    stream: &MeasurementStream<R>,
    reread: Option<StreamFormat>,
) -> Result<ResolvedFit> {
    use crate::harness::fit;
    let dofs = stream.dofs();
    let name = stream.source();
    let rho_given = rho_before_fit(job.rho, stream);
    let given = job.fit.resolved_given()?;
    let inputs = |on: String, scored: String, no_fit: bool| FitInputs {
        on,
        scored,
        network: job.network.as_ref(),
        model_rho: job.rho.given(),
        rho_given: rho_given.clone(),
        given,
        no_fit,
        only: Some(job.method),
    };
    let whole = || format!("all of {name}");
    // A method with nothing to fit has nothing to hold out: every row is
    // scored, as it streams.
    let on = if has_free_parameters(job) {
        &job.fit.on
    } else {
        &FitOn::Nothing
    };
    match on {
        FitOn::Nothing => Ok(ResolvedFit {
            fit: fit::as_given(dofs, &inputs(fit::NOTHING.to_string(), whole(), true))?,
            scored_from: 0,
        }),
        FitOn::File(path) => {
            let (file, on) = fit::read_fitting_file(path, dofs, name, &job.read_options())?;
            Ok(ResolvedFit {
                fit: fit::fit(&file, &inputs(on, whole(), false))?,
                scored_from: 0,
            })
        }
        FitOn::Split(fraction) => {
            let regular = std::fs::metadata(&job.input).is_ok_and(|m| m.is_file());
            let Some(format) = reread.filter(|_| regular) else {
                return Err(crate::Error::option(
                    name,
                    CommandOption::FitFraction,
                    format!(
                        "the input is read once (not a regular file), and a fit on its first part reads that part before predicting: fit on another file ({} FILE), or give {}'s parameters ({} FILE or the flags) with {}",
                        CommandOption::FitOn.shown(),
                        job.method,
                        CommandOption::Params.shown(),
                        CommandOption::NoFit.shown()
                    ),
                ));
            };
            let file = read_whole(&job.input, &job.read_options(), format)?;
            let split = fit::split(&file, *fraction)?;
            Ok(ResolvedFit {
                fit: fit::fit(&split.fitting, &inputs(split.on, split.scored_label, false))?,
                scored_from: split.cut,
            })
        }
    }
}

/// A stream of the binary records of `path` ([`crate::motion::binary`]).
fn open_binary(
    path: &Path,
    options: &crate::motion::ReadOptions,
) -> Result<MeasurementStream<std::fs::File>> {
    let file = std::fs::File::open(path).map_err(|e| crate::Error::io(path, e))?;
    MeasurementStream::with_options(
        file,
        &path.display().to_string(),
        options,
        StreamFormat::Binary,
    )
}

/// The whole of `path` in memory, in `format`: a CSV as `report --input`
/// reads it; binary records as the stream reads them, each dropout a break.
fn read_whole(
    path: &Path,
    options: &crate::motion::ReadOptions,
    format: StreamFormat,
) -> Result<MeasurementFile> {
    match format {
        StreamFormat::Csv => crate::motion::read_measurements_with(path, options),
        StreamFormat::Binary => {
            let mut stream = open_binary(path, options)?;
            let source = stream.source().to_string();
            let n = stream.dofs().len();
            let (mut times, mut samples) = (Vec::new(), Vec::new());
            let mut sample = StreamSample::default();
            while stream.read_into(&mut sample)? {
                times.push(sample.time);
                samples.push(sample.values[..n].to_vec());
            }
            MeasurementFile::with_options(stream.dofs(), times, samples, options, &source)
        }
    }
}

/// The lines that say what the method's parameters are and where they
/// came from, and what is scored.
fn fit_notes(job: &PredictJob, resolved: &ResolvedFit) -> Vec<String> {
    use crate::harness::fit::How;
    let fit = &resolved.fit;
    let params = fit.params.get(job.method.name()).filter(|p| !p.is_empty());
    let Some(params) = params else {
        return vec![format!(
            "parameters: {} has no free parameters (its window is the paper's six samples), so nothing is held out: scored on {}{}",
            job.method,
            fit.scored,
            if matches!(job.fit.on, FitOn::Split(_)) {
                " (the report scores every method of a split file on its held-out part alone)"
            } else {
                ""
            }
        )];
    };
    let list = params
        .iter()
        .map(|p| {
            format!(
                "{} {}{}{}",
                p.name,
                crate::render::number::sig(p.value, 4),
                if p.unit == "1" {
                    String::new()
                } else {
                    format!(" {}", p.unit)
                },
                match p.how {
                    How::Fitted => "",
                    How::Given => " (as given)",
                    How::Default => " (its default)",
                }
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let fitted = params.iter().any(|p| p.how == How::Fitted);
    let mut notes = vec![if fitted {
        format!(
            "parameters of {}, fitted on {} (the one-step error minimised, as the report fits a measured file's rows): {list}",
            job.method, fit.on
        )
    } else {
        format!("parameters of {}: {list}", job.method)
    }];
    notes.push(if resolved.scored_from > 0 {
        format!(
            "scored on {} alone, by a predictor started afresh there as the report scores a measured file (its first rows are written from the running predictor, unscored; the predictions before it are in-sample)",
            fit.scored
        )
    } else {
        format!("scored on {}", fit.scored)
    });
    notes
}

/// Runs the job, writing the prediction CSV (header, then one row per
/// prediction, as [`crate::motion::write_predictions_csv_for`] writes it)
/// to `out` as the samples come. Nothing is written when the input fails
/// before the first prediction; an error later stops the output there.
pub fn run(job: &PredictJob, out: &mut dyn Write) -> Result<PredictOutcome> {
    run_formats(job, out, Formats::default())
}

/// [`run`] over an open stream (`job.input` is not read): what a caller
/// that has the measurements in memory or from a pipe uses. The stream is
/// read once, so a fit on its own first part is refused: fit on a file or
/// give the parameters.
pub fn run_stream<R: std::io::Read>(
    job: &PredictJob,
    stream: MeasurementStream<R>,
    out: &mut dyn Write,
) -> Result<PredictOutcome> {
    run_stream_as(job, stream, out, StreamFormat::Csv)
}

/// [`run_stream`] writing the predictions in `format`: CSV, or binary
/// records ([`crate::motion::binary`]) of the same columns and the same
/// bits (the CSV text reads back to them).
pub fn run_stream_as<R: std::io::Read>(
    job: &PredictJob,
    stream: MeasurementStream<R>,
    out: &mut dyn Write,
    format: StreamFormat,
) -> Result<PredictOutcome> {
    check_horizon(job.horizon)?;
    let fit = resolve_fit(job, &stream, None)?;
    run_fitted(job, stream, out, format, fit)
}

/// [`run_stream_as`] with the parameters resolved (the horizon checked
/// by both callers, before the fit).
fn run_fitted<R: std::io::Read>(
    job: &PredictJob,
    mut stream: MeasurementStream<R>,
    out: &mut dyn Write,
    format: StreamFormat,
    resolved: ResolvedFit,
) -> Result<PredictOutcome> {
    let dofs = stream.dofs();
    let angles: Vec<usize> = (0..dofs.len())
        .filter(|&i| dofs.as_slice()[i].is_angle())
        .collect();
    let rho = resolved.fit.rho.clone();
    rho.validate("rho")?;
    let net: Option<&dyn DisplacementMap> = if job.method.needs_network() {
        Some(job.network.as_ref().ok_or_else(|| {
            crate::Error::option(
                "predict",
                crate::CommandOption::Model,
                "the network method needs a model file",
            )
        })? as &dyn DisplacementMap)
    } else {
        None
    };
    let period = stream.period();
    let config = crate::predict::OnlineConfig {
        dofs,
        period,
        horizon: job.horizon,
        rho: &rho,
        classical: resolved.fit.classical,
        network: net,
    };
    let mut predictor = crate::predict::online::build(job.method, &config)?;
    // The times' rounding scale, once for the stream.
    let scale = decimal_scale(stream.time_decimals());
    let ahead = job.horizon as f64 * period;
    // The training domain is the network's.
    let mut domain = job
        .method
        .needs_network()
        .then(|| DomainCounter::new(dofs, &rho));
    let mut score = ScoreCounter::new(dofs, job.horizon);
    let mut line = RowWriter::with_format(dofs, format);
    let mut rows = 0usize;
    let io = |e: std::io::Error| crate::Error::Unsupported(format!("writing predictions: {e}"));
    let mut p = Prediction::new(dofs.len());
    // The held-out part of a split is scored on its own by a predictor
    // started afresh at its first sample, as the report scores it; the
    // running one writes the rows until the fresh one has its window, so
    // the output keeps one row per input row from the sixth on.
    let mut fresh = None;
    let mut q = Prediction::new(dofs.len());
    let streamed = (|| -> Result<()> {
        let mut sample = StreamSample::default();
        while stream.read_into(&mut sample)? {
            if resolved.scored_from > 0 && sample.index == resolved.scored_from {
                score = ScoreCounter::new(dofs, job.horizon);
                fresh = Some(crate::predict::online::build(job.method, &config)?);
            }
            let restart = sample.restart.is_some();
            if restart {
                predictor.restart();
                if let Some(f) = fresh.as_mut() {
                    f.restart();
                }
            }
            score.measured(sample.index, &sample.values, restart);
            if let Some(d) = domain.as_mut() {
                d.push(&sample.values, restart);
            }
            let values = &sample.values[..dofs.len()];
            let mut made = predictor.push_into(values, &mut p)?;
            let mut scored = made;
            if let Some(f) = fresh.as_mut() {
                scored = f.push_into(values, &mut q)?;
                if scored {
                    std::mem::swap(&mut p, &mut q);
                    if let Some(f) = fresh.take() {
                        predictor = f;
                    }
                    made = true;
                }
            }
            if !made {
                continue;
            }
            if !all_finite(&p) {
                return Err(not_finite(stream.source(), sample.row, dofs, &p));
            }
            if scored {
                score.predicted(sample.index, &p.position);
            }
            // Angles come out on the branch of the latest input (179.9 can
            // predict 180.4); the output gives them in [-180, 180) (scored
            // above as the whole-file path scores them: differences wrapped).
            for &i in &angles {
                p.position[i] = crate::predict::window::wrap_degrees(p.position[i]);
            }
            if rows == 0 {
                line.push_header();
            }
            rows += 1;
            line.push(round_time_by(sample.time + ahead, scale), &p);
            if line.is_full() {
                line.write_to(out).map_err(io)?;
            }
        }
        Ok(())
    })();
    // The rows made before an error reach the output, as they did when
    // each was written on its own.
    let written = line.write_to(out);
    streamed?;
    written.map_err(io)?;
    out.flush().map_err(io)?;
    drop(predictor);
    drop(fresh);
    let score = score.score(stream.working_range());
    let mut notes = stream.sampling_notes();
    notes.extend(fit_notes(job, &resolved));
    notes.push(score_note(job, &score, stream.working_range()));
    let bias = match (&domain, net) {
        (Some(d), Some(net)) => bias_notes(net, dofs, &rho, period, |i, q| d.input_rms(i, q)),
        _ => vec![],
    };
    let domain = domain.map(|d| d.shares());
    if let Some(d) = &domain {
        notes.extend(rho_notes(job, &resolved, d, &rho));
    }
    notes.extend(bias);
    Ok(PredictOutcome {
        dofs,
        samples: stream.len(),
        rows,
        rho,
        domain,
        notes,
        score,
    })
}

/// The line of the score.
fn score_note(job: &PredictJob, score: &Score, working_range: f64) -> String {
    format!(
        "{} {} period(s) ahead against the measurement then: position RMS {:.3} (the file's unit; {:.3} % of the working range {:.1}), max {:.3}{} over {} scored steps",
        job.method,
        job.horizon,
        score.position_rms,
        score.position_rms_pct,
        working_range,
        score.position_max,
        score
            .angle_rms
            .map(|a| format!(", angle RMS {a:.3} deg"))
            .unwrap_or_default(),
        score.steps
    )
}

/// The lines on the network's factors and its inputs' domain.
fn rho_notes(
    job: &PredictJob,
    resolved: &ResolvedFit,
    domain: &[DomainShare],
    rho: &RhoTable,
) -> Vec<String> {
    let mut notes = vec![format!(
        "rho {}:",
        match job.rho {
            RhoChoice::Auto(_) => format!(
                "auto (largest input of the first {} samples -> {:.1})",
                crate::motion::measurements::AUTO_RHO_SAMPLES,
                crate::motion::measurements::TRAINING_DOMAIN
            ),
            RhoChoice::Fixed(_) => "as given".to_string(),
            RhoChoice::Fitted(_) => match resolved.fit.params.get("network") {
                Some(p) if p.iter().any(|p| p.how == crate::harness::fit::How::Fitted) => {
                    format!("position factor fitted on {}", resolved.fit.on)
                }
                _ => "the model's (nothing fitted)".to_string(),
            },
        }
    )];
    notes.extend(domain_notes(
        domain,
        rho,
        matches!(job.rho, RhoChoice::Auto(_)),
    ));
    notes
}

/// Whether every predicted value of `p` is finite.
#[inline(always)]
fn all_finite(p: &Prediction) -> bool {
    // For a fixed count, every value tested at once (no chain of sums).
    fn each<const N: usize>(p: &Prediction) -> bool {
        let finite = |a: &[f64; 6]| a[..N].iter().fold(true, |ok, v| ok & v.is_finite());
        finite(&p.position) & finite(&p.velocity) & finite(&p.acceleration)
    }
    match p.dofs {
        1 => each::<1>(p),
        2 => each::<2>(p),
        3 => each::<3>(p),
        4 => each::<4>(p),
        5 => each::<5>(p),
        _ => each::<6>(p),
    }
}

/// The error for a prediction made at row `row` with a value that is not
/// finite: the first such, quantity by quantity.
#[cold]
fn not_finite(source: &str, row: usize, dofs: DofSet, p: &Prediction) -> crate::Error {
    for q in Quantity::ALL {
        if let Some(i) = p.get(q).iter().position(|v| !v.is_finite()) {
            return crate::Error::invalid(
                source,
                format!("row {row}"),
                format!(
                    "the predicted {} of {} is {}: the measurements are too large for double precision at this period",
                    q.name(),
                    dofs.as_slice()[i].name(),
                    p.get(q)[i]
                ),
            );
        }
    }
    unreachable!("not_finite is called on a prediction with a value that is not finite")
}

/// The row of `p` at `t` for `N` DOFs: `t`, the positions, velocities and
/// accelerations (the first `1 + 3 N` of the array).
#[inline(always)]
fn record<const N: usize>(t: f64, p: &Prediction) -> [f64; 19] {
    let mut r = [0.0; 19];
    r[0] = t;
    for i in 0..N {
        r[1 + i] = p.position[i];
        r[1 + N + i] = p.velocity[i];
        r[1 + 2 * N + i] = p.acceleration[i];
    }
    r
}

/// How many bytes of rows [`RowWriter`] gathers before it writes them
/// out: 64 KiB, less the longest row.
const ROWS_BUFFER: usize = 64 << 10;
const LONGEST_ROW: usize = 1 << 10;

/// Formats prediction rows as the CSV writer does (`t`, positions,
/// velocities, accelerations; `f64` `Display`, `\n`-terminated), or as
/// binary records, into one reused buffer of [`ROWS_BUFFER`] bytes that
/// is written out when full: no allocation and no write call per row. The
/// numbers are written by [`crate::motion::number::write_f64`],
/// `Display`'s text byte for byte at several times its speed.
pub struct RowWriter {
    dofs: usize,
    names: DofSet,
    buffer: Vec<u8>,
    format: StreamFormat,
}

impl RowWriter {
    /// A writer for predictions of `dofs` in `format`.
    pub fn with_format(dofs: DofSet, format: StreamFormat) -> Self {
        RowWriter {
            dofs: dofs.len(),
            names: dofs,
            buffer: Vec::with_capacity(ROWS_BUFFER),
            format,
        }
    }

    /// The header in the writer's format: the CSV header line, or the
    /// binary stream's magic and column lines.
    pub fn header_bytes(&self) -> Vec<u8> {
        match self.format {
            StreamFormat::Csv => self.header().into_bytes(),
            StreamFormat::Binary => {
                crate::motion::binary::header(&prediction_header_for(self.names))
            }
        }
    }

    /// The header line.
    pub fn header(&self) -> String {
        let mut h = prediction_header_for(self.names).join(",");
        h.push('\n');
        h
    }

    /// Appends [`RowWriter::header_bytes`] to the rows to write.
    pub fn push_header(&mut self) {
        let h = self.header_bytes();
        self.buffer.extend_from_slice(&h);
    }

    /// Appends the line (or binary record) of the prediction `p` for the
    /// instant `t` to the rows to write.
    #[inline]
    pub fn push(&mut self, t: f64, p: &Prediction) {
        use crate::motion::number::write_f64;
        let n = self.dofs;
        // Fixed sizes for each count of DOFs, so that every copy below is a
        // few register moves, not a call to `memcpy`.
        let record = match n {
            1 => record::<1>(t, p),
            2 => record::<2>(t, p),
            3 => record::<3>(t, p),
            4 => record::<4>(t, p),
            5 => record::<5>(t, p),
            _ => record::<6>(t, p),
        };
        if self.format == StreamFormat::Binary {
            let mut bytes = [0u8; 8 * 19];
            for (b, v) in bytes.chunks_exact_mut(8).zip(&record) {
                b.copy_from_slice(&v.to_le_bytes());
            }
            self.buffer.extend_from_slice(&bytes[..8 * (1 + 3 * n)]);
            return;
        }
        let record = &record[..1 + 3 * n];
        write_f64(&mut self.buffer, t);
        for &v in &record[1..] {
            self.buffer.push(b',');
            write_f64(&mut self.buffer, v);
        }
        self.buffer.push(b'\n');
    }

    /// Whether the rows gathered should be written out before the next.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.buffer.len() > ROWS_BUFFER - LONGEST_ROW
    }

    /// Writes the rows gathered to `out` and empties the buffer.
    pub fn write_to(&mut self, out: &mut dyn Write) -> std::io::Result<()> {
        if !self.buffer.is_empty() {
            out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        Ok(())
    }
}
