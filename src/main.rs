//! The `anticipator` command line: parses flags into the library's validated
//! jobs, runs them, prints the result. No logic of its own lives here.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};

use anticipator::app;

/// `println!` that returns the write error (a closed pipe, `| head`) instead
/// of panicking; `main` turns a broken pipe into a quiet exit.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

/// `print!` likewise.
macro_rules! outp {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)?
    }};
}
use anticipator::net::{ModelFile, TrainConfig};
use anticipator::predict::Rho;

#[derive(Parser, Debug)]
#[command(
    name = "anticipator",
    version,
    about = "Trajectory prediction (Payeur et al. 1995) and neural-chip emulation"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Train the 3-20-20-1 network on the paper's 333 patterns.
    Train(TrainArgs),
    /// Predict position, velocity and acceleration from a measurement CSV.
    Predict(PredictArgs),
    /// Run every implementation (the f64 reference and each chip file) over
    /// the scenarios: accuracy loss, latency, budget, counters.
    Report(ReportArgs),
    /// The latency budget of one sampling period, stage by stage.
    Budget(BudgetArgs),
    /// Vary one chip-file parameter and report accuracy loss and latency.
    Sweep(SweepArgs),
    /// Accuracy loss against latency for every implementation, with the Pareto front.
    Compare(CompareArgs),
    /// The paper's experiments.
    #[command(subcommand)]
    Experiment(ExperimentCommand),
    /// Figures 5-10 of the paper, redrawn from our runs.
    Figures(FiguresArgs),
    /// Golden vectors of a bit-exact part (fixed-point DSP, digital neural unit) for firmware tests.
    Vectors(VectorsArgs),
    /// Recompute a vectors directory and fail at the first mismatch.
    Verify(VerifyArgs),
    /// Studies of an analog array: chip-to-chip spread, drift, retraining, error budget.
    #[command(subcommand)]
    Analog(AnalogCommand),
}

#[derive(clap::Args, Debug)]
struct VectorsArgs {
    /// The chip file of a bit-exact part.
    #[arg(long)]
    chip: PathBuf,
    /// Trained model (default: the built-in model).
    #[arg(long)]
    model: Option<PathBuf>,
    /// Built-in scenario name or scenario RON file whose clean samples are the inputs.
    #[arg(long, default_value = "modulated-circle")]
    scenario: String,
    /// How many samples of the scenario (at least 6).
    #[arg(long, default_value_t = 32)]
    samples: usize,
    /// Directory to write the vectors to.
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args, Debug)]
struct VerifyArgs {
    /// A directory written by `vectors`.
    dir: PathBuf,
}

#[derive(clap::Args, Debug)]
struct AnalogArgs {
    /// The analog array's chip file (default: chips/intel-80170nx.ron).
    #[arg(long)]
    chip: Option<PathBuf>,
    /// Trained model (default: the built-in model).
    #[arg(long)]
    model: Option<PathBuf>,
    /// Built-in scenario name or scenario RON file.
    #[arg(long, default_value = "modulated-circle")]
    scenario: String,
    /// Seed from which every instance's seed is drawn.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: TextFormatArg,
}

#[derive(Subcommand, Debug)]
enum AnalogCommand {
    /// Accuracy loss over emulated chip instances: mean, p95, worst.
    MonteCarlo {
        #[command(flatten)]
        common: AnalogArgs,
        /// Emulated chip instances, each from its own seed.
        #[arg(long, default_value_t = 100)]
        chips_sampled: usize,
    },
    /// Accuracy loss at given ages, and the reprogramming interval.
    Drift {
        #[command(flatten)]
        common: AnalogArgs,
        /// Ages in years, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "0,0.25,0.5,1,2,5,10")]
        ages: Vec<f64>,
        /// Accuracy budget: largest position RMS loss of the worst instance, % of range.
        #[arg(long, default_value_t = 3.0)]
        budget: f64,
        /// Emulated chip instances.
        #[arg(long, default_value_t = 20)]
        chips_sampled: usize,
    },
    /// Chip-in-the-loop retraining, measured on instances not used for it.
    Retrain {
        #[command(flatten)]
        common: AnalogArgs,
        /// Instances the tuning runs through.
        #[arg(long, default_value_t = 4)]
        tuning_chips: usize,
        /// Other instances the result is measured on.
        #[arg(long, default_value_t = 8)]
        held_out_chips: usize,
        /// Passes over the 333 training patterns.
        #[arg(long, default_value_t = 40)]
        epochs: usize,
        /// Write the retrained model here (.ron or .json).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The error each non-ideal effect causes alone.
    ErrorBudget {
        #[command(flatten)]
        common: AnalogArgs,
    },
}

#[derive(Subcommand, Debug)]
enum ExperimentCommand {
    /// Table I: mean error and variance of CP, NN and the exact cubic under noise.
    Table1(Table1Args),
    /// Regenerate docs/reproduction.md's tables, data and figures.
    Docs(DocsArgs),
}

#[derive(clap::Args, Debug)]
struct Table1Args {
    /// Noise distribution.
    #[arg(long, default_value = "uniform")]
    noise: String,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Noisy runs per row.
    #[arg(long, default_value_t = 200)]
    runs: usize,
    /// Output format: md, json or csv.
    #[arg(long, default_value = "md")]
    format: String,
}

#[derive(clap::Args, Debug)]
struct DocsArgs {
    /// The docs directory.
    #[arg(long, default_value = "docs")]
    dir: PathBuf,
}

#[derive(clap::Args, Debug)]
struct FiguresArgs {
    /// Directory to write the figures to.
    #[arg(long)]
    out: PathBuf,
    /// png or svg.
    #[arg(long, default_value = "png")]
    format: String,
}

/// What every command that runs the harness shares: the scenarios, the
/// model, noise and the seed.
#[derive(clap::Args, Debug)]
struct RunArgs {
    /// Built-in scenario names or scenario RON files (default: the object's default set).
    #[arg(long, num_args = 1..)]
    scenario: Vec<String>,
    /// Object kind (default planar; with --scenario, the scenarios' own, checked against this).
    #[arg(long, value_enum)]
    object: Option<ObjectArg>,
    /// Add measurement noise, each scenario at its own Table I level.
    #[arg(long)]
    noise: Option<NoiseArg>,
    /// Seed of chip instances (analog mismatch) and of noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Trained model (default: the built-in model).
    #[arg(long)]
    model: Option<PathBuf>,
}

impl RunArgs {
    /// The harness configuration for these scenarios and `chips`.
    fn config(
        &self,
        chips: Vec<PathBuf>,
        period: Option<f64>,
        vision_latency: f64,
        include_cubic_references: bool,
    ) -> Result<anticipator::harness::HarnessConfig> {
        Ok(anticipator::harness::HarnessConfig {
            chips,
            loaded_chips: vec![],
            scenarios: scenarios_for(&self.scenario, self.object)?,
            network: anticipator::net::load_model(self.model.as_deref())?.1,
            period,
            vision_latency,
            seed: self.seed,
            noise: noise_for(self.noise),
            include_cubic_references,
        })
    }
}

#[derive(clap::Args, Debug)]
struct CompareArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Chip files or directories of them (default: every file in chips/).
    #[arg(long, num_args = 1..)]
    chips: Vec<PathBuf>,
    /// Write compare.png and compare.svg here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Output format of the table.
    #[arg(long, value_enum, default_value = "md")]
    format: FormatArg,
    /// Time the vision system takes per sample, in seconds.
    #[arg(long, default_value_t = 0.02)]
    vision_latency: f64,
}

#[derive(clap::Args, Debug)]
struct BudgetArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Chip file (default: every file in chips/).
    #[arg(long)]
    chip: Option<PathBuf>,
    /// Sampling period in seconds: the deadline.
    #[arg(long)]
    period: f64,
    /// Time the vision system takes per sample, in seconds.
    #[arg(long)]
    vision_latency: f64,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: TextFormatArg,
    /// Exit non-zero when a budget is not met (for CI).
    #[arg(long)]
    strict: bool,
}

#[derive(clap::Args, Debug)]
struct SweepArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Write sweep.png and sweep.svg here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The chip file to vary.
    #[arg(long)]
    chip: PathBuf,
    /// NAME=FROM..TO[:STEP], NAME a field as the chip file spells it (bare when unique, or a dotted path).
    #[arg(long)]
    param: String,
    /// Accuracy budget: largest position RMS loss, in % of the working range.
    #[arg(long)]
    budget: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: FormatArg,
    /// Sampling period in seconds (default: each scenario's own).
    #[arg(long)]
    period: Option<f64>,
    /// Time the vision system takes per sample, in seconds.
    #[arg(long, default_value_t = 0.02)]
    vision_latency: f64,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ObjectArg {
    Planar,
    Spatial,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum FormatArg {
    Md,
    Json,
    Csv,
}

/// Formats of reports that have no single table to put in CSV.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum TextFormatArg {
    Md,
    Json,
}

#[derive(clap::Args, Debug)]
struct ReportArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Chip files or directories of them (default: every file in chips/).
    #[arg(long, num_args = 1..)]
    chips: Vec<PathBuf>,
    /// Sampling period in seconds (default: each scenario's own, 0.04 s for the built-ins).
    #[arg(long)]
    period: Option<f64>,
    /// Time the vision system takes per sample, in seconds.
    #[arg(long, default_value_t = 0.02)]
    vision_latency: f64,
    /// Output format.
    #[arg(long, value_enum, default_value = "md")]
    format: FormatArg,
    /// Leave out the paper's cubic and exact cubic reference rows.
    #[arg(long)]
    no_cubic: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum NoiseArg {
    Uniform,
    Gaussian,
}

#[derive(clap::Args, Debug)]
struct TrainArgs {
    /// Seed of the initial weights and presentation orders.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop when the maximum absolute normalised error is at most this.
    #[arg(long, default_value_t = 0.02)]
    target_error: f64,
    /// Stop after this many epochs at the latest.
    #[arg(long, default_value_t = 22_000)]
    max_epochs: usize,
    /// Learning rate of the per-pattern updates.
    #[arg(long, default_value_t = 0.1)]
    learning_rate: f64,
    /// Initial weights are uniform in [-init-scale, init-scale).
    #[arg(long, default_value_t = 1.0)]
    init_scale: f64,
    /// Hidden layer sizes, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "20,20")]
    hidden: Vec<usize>,
    /// Write the model here (.ron or .json).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the training curve (epoch,rms,max) here as CSV.
    #[arg(long)]
    curve: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum MethodArg {
    Network,
    Cubic,
    ExactCubic,
}

#[derive(clap::Args, Debug)]
struct PredictArgs {
    /// The trained model (.ron or .json); the built-in default model if omitted.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Measurement CSV: t,x,y,theta or t,x,y,z,theta,phi,psi.
    #[arg(long)]
    input: PathBuf,
    /// Write predictions here instead of standard output.
    #[arg(long)]
    output: Option<PathBuf>,
    /// The displacement map.
    #[arg(long, value_enum, default_value = "network")]
    method: MethodArg,
    /// Periods ahead, by iterating the one-period prediction.
    #[arg(long, default_value_t = 1)]
    horizon: usize,
    /// Normalisation of the position modules' inputs (default: the model's rho).
    #[arg(long)]
    rho_position: Option<f64>,
    /// Normalisation of the velocity modules' inputs (default: the model's rho).
    #[arg(long)]
    rho_velocity: Option<f64>,
    /// Normalisation of the acceleration modules' inputs (default: the model's rho).
    #[arg(long)]
    rho_acceleration: Option<f64>,
}

/// A spinner with the elapsed time, for work whose length is not known in
/// steps; hidden when standard error is not a terminal.
fn spinner(what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    if let Ok(style) =
        indicatif::ProgressStyle::with_template(&format!("{{spinner}} {what} {{elapsed}}"))
    {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{what} {{bar:40}} {{pos}}/{{len}} {{msg}} eta {{eta}}"
    )) {
        bar.set_style(style);
    }
    bar
}

fn train(args: TrainArgs) -> Result<()> {
    let mut shape = vec![3];
    shape.extend(&args.hidden);
    shape.push(1);
    let job = app::train::TrainJob {
        config: TrainConfig {
            shape,
            seed: args.seed,
            learning_rate: args.learning_rate,
            target_error: args.target_error,
            max_epochs: args.max_epochs,
            init_scale: args.init_scale,
        },
        out: args.out,
        curve: args.curve,
    };
    let bar = progress_bar(args.max_epochs as u64, "training");
    let summary = app::train::run(&job, |s| {
        if s.epoch % 64 == 0 {
            bar.set_position(s.epoch as u64);
            bar.set_message(format!("max {:.4} rms {:.4}", s.max, s.rms));
        }
    })?;
    bar.finish_and_clear();
    if args.json {
        out!("{}", serde_json::to_string(&summary)?);
    } else {
        out!(
            "{} patterns, {} epochs, max error {:.6}, rms error {:.6}, target {} {}, {:.2} s",
            summary.patterns,
            summary.epochs,
            summary.max_error,
            summary.rms_error,
            job.config.target_error,
            if summary.reached_target {
                "reached"
            } else {
                "NOT reached"
            },
            summary.seconds
        );
        if let Some(p) = &summary.model_path {
            out!("model written to {}", p.display());
        }
    }
    Ok(())
}

fn predict(args: PredictArgs) -> Result<()> {
    let (file, network) = anticipator::net::load_model(args.model.as_deref())?;
    let rho = Rho {
        position: args.rho_position.unwrap_or(file.rho),
        velocity: args.rho_velocity.unwrap_or(file.rho),
        acceleration: args.rho_acceleration.unwrap_or(file.rho),
    };
    let job = app::predict::PredictJob {
        input: args.input,
        method: match args.method {
            MethodArg::Network => app::predict::Method::Network,
            MethodArg::Cubic => app::predict::Method::Cubic,
            MethodArg::ExactCubic => app::predict::Method::ExactCubic,
        },
        network: Some(network),
        rho,
        horizon: args.horizon,
    };
    let (m, rows) = app::predict::run(&job)?;
    match &args.output {
        Some(path) => {
            let f = std::fs::File::create(path)
                .with_context(|| format!("creating {}", path.display()))?;
            anticipator::motion::write_predictions_csv(std::io::BufWriter::new(f), m.kind, &rows)?;
        }
        None => {
            anticipator::motion::write_predictions_csv(std::io::stdout().lock(), m.kind, &rows)?
        }
    }
    Ok(())
}

fn report(args: ReportArgs) -> Result<bool> {
    use anticipator::harness;
    let chips = harness::chip_paths_or_default(&args.chips)?;
    let config = args
        .run
        .config(chips, args.period, args.vision_latency, !args.no_cubic)?;
    let bar = spinner("running implementations");
    let report = harness::run(&config)?;
    bar.finish_and_clear();
    let format = match args.format {
        FormatArg::Md => harness::render::Format::Markdown,
        FormatArg::Json => harness::render::Format::Json,
        FormatArg::Csv => harness::render::Format::Csv,
    };
    outp!("{}", harness::render::render(&report, format)?);
    for f in &report.failures {
        eprintln!("error: {}", failure_text(f));
    }
    Ok(report.failures.is_empty())
}

/// The noise distribution of `--noise` (each scenario at its own Table I level).
fn noise_for(noise: Option<NoiseArg>) -> Option<anticipator::motion::NoiseDistribution> {
    use anticipator::motion::NoiseDistribution;
    noise.map(|n| match n {
        NoiseArg::Uniform => NoiseDistribution::Uniform,
        NoiseArg::Gaussian => NoiseDistribution::Gaussian,
    })
}

fn scenarios_for(
    names: &[String],
    object: Option<ObjectArg>,
) -> Result<Vec<anticipator::motion::Scenario>> {
    use anticipator::motion::Scenario;
    let kind = object.map(|o| match o {
        ObjectArg::Planar => anticipator::predict::ObjectKind::Planar,
        ObjectArg::Spatial => anticipator::predict::ObjectKind::Spatial,
    });
    if names.is_empty() {
        return Ok(Scenario::default_set(
            kind.unwrap_or(anticipator::predict::ObjectKind::Planar),
        ));
    }
    let scenarios = names
        .iter()
        .map(|s| Scenario::resolve(s))
        .collect::<anticipator::Result<Vec<_>>>()?;
    if let Some(k) = kind
        && let Some(s) = scenarios.iter().find(|s| s.object != k)
    {
        anyhow::bail!(
            "--object {} but scenario {} is {}",
            k.name(),
            s.name,
            s.object.name()
        );
    }
    Ok(scenarios)
}

fn budget(args: BudgetArgs) -> Result<bool> {
    use anticipator::harness::{self, budget};
    let chips = match &args.chip {
        Some(c) => vec![c.clone()],
        None => harness::expand_chip_paths(&[harness::default_chip_dir()])?,
    };
    let config = args
        .run
        .config(chips, Some(args.period), args.vision_latency, false)?;
    let bar = spinner("running implementations");
    let report = harness::run(&config)?;
    bar.finish_and_clear();
    let budgets = budget::budgets(&report);
    match args.format {
        TextFormatArg::Json => out!("{}", serde_json::to_string_pretty(&budgets)?),
        TextFormatArg::Md => outp!("{}", budget::to_markdown(&budgets)),
    }
    for f in &report.failures {
        eprintln!("error: {}", failure_text(f));
    }
    if budgets.is_empty() && report.failures.is_empty() {
        anyhow::bail!("no chip file with a cost model to budget");
    }
    let missed: Vec<&str> = budgets
        .iter()
        .filter(|b| !b.fits)
        .map(|b| b.implementation.as_str())
        .collect();
    if args.strict && !missed.is_empty() {
        eprintln!("budget not met: {}", missed.join(", "));
        return Ok(false);
    }
    Ok(report.failures.is_empty())
}

/// The sweep's errors in the command line's terms: its field names become
/// the flags that set them.
fn sweep_flags(e: anticipator::Error) -> anticipator::Error {
    match e {
        anticipator::Error::Invalid {
            source_name,
            field,
            message,
        } if source_name == anticipator::studies::sweep::SWEEP_PARAMETER => {
            anticipator::Error::Invalid {
                source_name: "--param".into(),
                field,
                message,
            }
        }
        anticipator::Error::Invalid {
            source_name,
            field,
            message,
        } if source_name == "sweep" && field == "budget_pct" => anticipator::Error::Invalid {
            source_name,
            field: "--budget".into(),
            message,
        },
        e => e,
    }
}

fn sweep(args: SweepArgs) -> Result<bool> {
    use anticipator::studies::sweep;
    let base = anticipator::hardware::chip_file::ChipFile::load(&args.chip)?;
    let range = sweep::SweepRange::parse(&args.param).map_err(sweep_flags)?;
    let config = args
        .run
        .config(vec![], args.period, args.vision_latency, false)?;
    let bar = progress_bar(range.values.len() as u64, "sweep");
    let result = sweep::run_sweep(&base, &range, args.budget, &config, |k| {
        bar.set_position(k as u64)
    })
    .map_err(sweep_flags)?;
    bar.finish_and_clear();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for f in [
            anticipator::plot::FigureFormat::Png,
            anticipator::plot::FigureFormat::Svg,
        ] {
            let p = app::compare::write_sweep_plot(&result, &dir.join("sweep"), f)?;
            eprintln!("wrote {}", p.display());
        }
    }
    match args.format {
        FormatArg::Json => out!("{}", serde_json::to_string_pretty(&result)?),
        FormatArg::Md => outp!("{}", result.to_markdown()),
        FormatArg::Csv => {
            let mut w = csv::Writer::from_writer(std::io::stdout().lock());
            for p in &result.points {
                w.serialize(p)?;
            }
            w.flush()?;
        }
    }
    let failed = result.points.iter().filter(|p| p.error.is_some()).count();
    if failed == result.points.len() {
        eprintln!(
            "error: no value of {} could be built or run",
            result.parameter
        );
        return Ok(false);
    }
    Ok(true)
}

fn compare(args: CompareArgs) -> Result<bool> {
    use anticipator::harness;
    let chips = harness::chip_paths_or_default(&args.chips)?;
    let config = args.run.config(chips, None, args.vision_latency, true)?;
    let bar = spinner("running implementations");
    let report = harness::run(&config)?;
    bar.finish_and_clear();
    let mut comparison = app::compare::compare(&report);
    if let Some(dir) = &args.out {
        comparison.write_plots(dir)?;
    }
    match args.format {
        FormatArg::Json => out!("{}", serde_json::to_string_pretty(&comparison)?),
        FormatArg::Md => outp!("{}", comparison.to_markdown()),
        FormatArg::Csv => {
            let mut w = csv::Writer::from_writer(std::io::stdout().lock());
            w.write_record([
                "name",
                "chip_file",
                "parts",
                "accuracy_loss_pct",
                "error_vs_truth_pct",
                "latency_seconds",
                "pareto",
                "fits",
            ])?;
            for r in &comparison.rows {
                w.write_record([
                    r.name.clone(),
                    r.chip_file
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default(),
                    r.parts.to_string(),
                    r.accuracy_loss_pct.to_string(),
                    r.error_vs_truth_pct.to_string(),
                    r.latency_seconds.map(|v| v.to_string()).unwrap_or_default(),
                    r.pareto.to_string(),
                    r.fits.map(|v| v.to_string()).unwrap_or_default(),
                ])?;
            }
            w.flush()?;
        }
    }
    for f in &report.failures {
        eprintln!("error: {}", failure_text(f));
    }
    Ok(report.failures.is_empty())
}

fn experiment(cmd: ExperimentCommand) -> Result<bool> {
    use anticipator::experiments;
    match cmd {
        ExperimentCommand::Table1(a) => {
            let config = experiments::table1::Table1Config {
                distribution: anticipator::motion::NoiseDistribution::parse(&a.noise)?,
                seed: a.seed,
                runs: a.runs,
            };
            let format = experiments::table1::Table1Format::parse(&a.format)?;
            let bar = spinner("table 1");
            let table = experiments::table1::table1(&config)?;
            bar.finish_and_clear();
            outp!("{}", table.render(format)?);
        }
        ExperimentCommand::Docs(a) => {
            let bar = spinner("regenerating docs");
            let done = experiments::docs::regenerate(&a.dir)?;
            bar.finish_and_clear();
            out!("{done:?}");
        }
    }
    Ok(true)
}

fn figures(args: FiguresArgs) -> Result<bool> {
    let format = anticipator::plot::FigureFormat::parse(&args.format)?;
    for f in anticipator::experiments::write_figures(&args.out, format)? {
        out!("{}", f.display());
    }
    Ok(true)
}

fn vectors(args: VectorsArgs) -> Result<bool> {
    let network = anticipator::net::load_model(args.model.as_deref())?.1;
    let job = app::vectors::VectorsJob {
        chip: args.chip,
        network,
        scenario: anticipator::motion::Scenario::resolve(&args.scenario)?,
        samples: args.samples,
        out: args.out,
    };
    let summary = app::vectors::write(&job)?;
    out!("{}", serde_json::to_string_pretty(&summary)?);
    Ok(true)
}

fn verify(args: VerifyArgs) -> Result<bool> {
    let summary = app::vectors::verify(&args.dir)?;
    out!("{}", serde_json::to_string_pretty(&summary)?);
    Ok(true)
}

fn analog(cmd: AnalogCommand) -> Result<bool> {
    let setup = |c: &AnalogArgs| -> Result<app::analog::AnalogSetup> {
        Ok(app::analog::AnalogSetup {
            chip: c.chip.clone().unwrap_or_else(|| {
                anticipator::harness::default_chip_dir().join("intel-80170nx.ron")
            }),
            network: anticipator::net::load_model(c.model.as_deref())?.1,
            scenario: anticipator::motion::Scenario::resolve(&c.scenario)?,
            seed: c.seed,
        })
    };
    fn emit<T: serde::Serialize>(format: TextFormatArg, value: &T, markdown: String) -> Result<()> {
        match format {
            TextFormatArg::Json => out!("{}", serde_json::to_string_pretty(value)?),
            TextFormatArg::Md => outp!("{markdown}"),
        }
        Ok(())
    }
    let bar = spinner("emulating chip instances");
    let result = match cmd {
        AnalogCommand::MonteCarlo {
            common,
            chips_sampled,
        } => {
            let r = app::analog::monte_carlo(&setup(&common)?, chips_sampled)?;
            bar.finish_and_clear();
            emit(common.format, &r, r.to_markdown())
        }
        AnalogCommand::Drift {
            common,
            ages,
            budget,
            chips_sampled,
        } => {
            let r = app::analog::drift(&setup(&common)?, &ages, budget, chips_sampled)?;
            bar.finish_and_clear();
            emit(common.format, &r, r.to_markdown())
        }
        AnalogCommand::Retrain {
            common,
            tuning_chips,
            held_out_chips,
            epochs,
            out,
        } => {
            let settings = anticipator::studies::RetrainSettings {
                tuning_chips,
                held_out_chips,
                epochs,
                seed: common.seed,
                ..Default::default()
            };
            let s = setup(&common)?;
            let (r, net) = app::analog::retrain(&s, &settings)?;
            bar.finish_and_clear();
            if let Some(path) = &out {
                ModelFile::new(&net, anticipator::net::PAPER_RHO, None).save(path)?;
                eprintln!("retrained model written to {}", path.display());
            }
            emit(common.format, &r, r.to_markdown())
        }
        AnalogCommand::ErrorBudget { common } => {
            let r = app::analog::error_budget(&setup(&common)?)?;
            bar.finish_and_clear();
            emit(common.format, &r, r.to_markdown())
        }
    };
    result.map(|()| true)
}

/// A failed chip file's message, naming the file once.
fn failure_text(f: &anticipator::harness::Failure) -> String {
    let path = f.chip_file.display().to_string();
    if f.error.contains(&path) {
        f.error.clone()
    } else {
        format!("{path}: {}", f.error)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Train(a) => train(a).map(|()| true),
        Command::Predict(a) => predict(a).map(|()| true),
        Command::Report(a) => report(a),
        Command::Budget(a) => budget(a),
        Command::Sweep(a) => sweep(a),
        Command::Compare(a) => compare(a),
        Command::Experiment(c) => experiment(c),
        Command::Figures(a) => figures(a),
        Command::Vectors(a) => vectors(a),
        Command::Verify(a) => verify(a),
        Command::Analog(c) => analog(c),
    };
    let result = match result {
        Ok(true) => Ok(()),
        Ok(false) => return ExitCode::FAILURE,
        Err(e) => Err(e),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(io) = e.downcast_ref::<std::io::Error>()
                && io.kind() == std::io::ErrorKind::BrokenPipe
            {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
