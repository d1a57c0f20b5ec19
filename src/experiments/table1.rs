//! Table I: mean error and error variance of the paper's cubic (CP), the
//! network (NN) and the exact cubic on eight noisy trajectories, per axis
//! (X, Y, around Z), for the position, velocity and acceleration modules.
//!
//! Each row is `runs` independent runs of its scenario (noise seeds derived
//! from the table seed, the row and the run); every run predicts every
//! sample from the sixth on (`k >= 5`, target `k + 1`), so all three modules
//! are judged on the same instants. Statistics are pooled over all
//! predictions of all runs. Runs are computed in parallel and reduced in
//! run order, so a seed gives bit-identical tables on any number of threads.
//!
//! Units: every error is in % of the DOF's working range, variances in the
//! square of that. Velocity and acceleration errors are first multiplied by
//! `T` and `T^2` (the change over one sampling period that the error
//! implies), so that the three modules are on the same scale as the
//! position and the noise; divide by `T` (`T^2`) for %/s (%/s^2), and the
//! variances by `T^2` (`T^4`).
//!
//! `runs` counts runs of a 250-sample scenario; a row with a shorter
//! scenario (the packaging slide has 50 samples) pools proportionally more
//! runs, so every row averages about the same number of predictions.

use rayon::prelude::*;
use serde::Serialize;

use super::filter::cp_noise_variance;
use super::run::{Method, trace};
use crate::motion::{NoiseDistribution, NoiseLevel, Scenario};
use crate::net::{Network, SplitMix64};
use crate::predict::{Quantity, RhoTable, WINDOW_LEN};
use crate::{Error, Result};

/// The eight rows of Table I: scenario and noise maxima (position %,
/// orientation % of the working range), as far as the OCR can be read.
pub const TABLE1_ROWS: [(&str, f64, f64); 8] = [
    ("modulated-circle", 3.1, 2.8),
    ("modulated-circle", 6.3, 5.5),
    ("modulated-circle", 11.1, 5.5),
    ("sinusoid", 6.3, 5.5),
    ("circle", 6.3, 5.5),
    ("straight-line", 11.1, 5.5),
    ("packaging", 2.8, 2.8),
    ("packaging", 5.5, 5.5),
];

/// The paper's Table I as the OCR gives it, per row: mean errors then
/// variances, each `[X CP, X NN, Y CP, Y NN, Z CP, Z NN]`. An empty string is
/// a cell the OCR lost; a trailing `*` marks a reading that cannot be right
/// as printed (a negative variance, a lost decimal point, a stray mark).
pub const PAPER_TABLE1: [([&str; 6], [&str; 6]); 8] = [
    (
        ["-0.05", "-0.05", "0.01", "0.01", "-0.004", "-0.004"],
        ["1.2", "-0.8*", "1.1", "0.8", "0.2", "0.1"],
    ),
    (
        ["0.01", "-0.04", "-0.004", "-0.008", "0.008", "0.002"],
        ["3.5", "2.8", "4.5", "2.8", "0.4", "0.3"],
    ),
    (
        ["0.09", "0.09", "-0.19", "-0.14", "0.03", ""],
        ["", "", "14.2", "11.8", "0.5", "0.04"],
    ),
    (
        ["0.12", "0.11", "-0.05", "-0.03", "", "0.02"],
        ["", "", "5.3", "3.5", "0.6", "0.4"],
    ),
    (
        ["-0.011", "-0.004", "-0.013", "-0.005", "-0.004", "-0.001"],
        ["3.4", "2.5", "3.0", "2.5", "0.5", "0.3"],
    ),
    (
        ["-0.018", "-0.059", "0.1", "0.059", "", "-0.011"],
        ["", "", "10.4", "9.2", "0.5", "0.3*"],
    ),
    (
        ["0.004", "0.013", "-0.004", "-0.013", "0.002", "0.004"],
        ["17*", "0.8", "1.0", "0.8", "9.2*", "0.1"],
    ),
    (
        ["-0.012", "-0.016", "0.016", "0.016", "-0.004", "-0.005"],
        ["4.7", "3.1", "3.4", "3.1", "0.6", "0.4"],
    ),
];

/// What `experiment table1` was asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Table1Config {
    /// Noise shape (uniform on `[-A, A]` by default).
    pub distribution: NoiseDistribution,
    /// Seed of every run's noise.
    pub seed: u64,
    /// Runs per row.
    pub runs: usize,
}

impl Default for Table1Config {
    fn default() -> Self {
        Table1Config {
            distribution: NoiseDistribution::Uniform,
            seed: 1,
            runs: Self::DEFAULT_RUNS,
        }
    }
}

impl Table1Config {
    /// Runs per row by default: enough that every position variance has a
    /// relative standard error below 1 % (about two significant digits).
    pub const DEFAULT_RUNS: usize = 200;

    /// Refuses a run count outside `1..=MAX_RUNS`; every path that runs
    /// rows calls it before it allocates anything from `runs`.
    pub fn check(&self) -> Result<()> {
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(Error::option(
                "table1",
                crate::CommandOption::Runs,
                format!("{}: between 1 and {MAX_RUNS} runs per row", self.runs),
            ));
        }
        Ok(())
    }
}

/// Output format of [`Table1`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Table1Format {
    /// Markdown tables.
    #[default]
    Markdown,
    /// The JSON object (see [`Table1`]).
    Json,
    /// One CSV line per row, quantity and axis.
    Csv,
}

impl Table1Format {
    /// Parses `md`, `json` or `csv`.
    pub fn parse(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "md" | "markdown" => Ok(Table1Format::Markdown),
            "json" => Ok(Table1Format::Json),
            "csv" => Ok(Table1Format::Csv),
            other => Err(Error::option_value(
                crate::CommandOption::Format,
                other,
                "unknown format: md, json or csv",
            )),
        }
    }
}

/// Mean and variance of an error.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Mean error.
    pub mean: f64,
    /// Error variance (around the mean).
    pub variance: f64,
}

/// The three methods on one axis of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct AxisStats {
    /// The paper's cubic.
    pub cp: Stats,
    /// The network.
    pub nn: Stats,
    /// The exact cubic.
    pub exact_cubic: Stats,
    /// `nn.variance / cp.variance`.
    pub nn_cp_variance_ratio: f64,
    /// The CP variance the linear filter predicts: noise gain times the
    /// noise variance, plus the variance of the noise-free model error along
    /// the same path.
    pub cp_variance_theory: f64,
}

/// One quantity on the three axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Axes {
    /// Along X.
    pub x: AxisStats,
    /// Along Y.
    pub y: AxisStats,
    /// Around Z.
    pub theta: AxisStats,
}

/// Share (%) of network input triplets outside the training domain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct OutsideDomain {
    /// Position modules.
    pub position: f64,
    /// Velocity modules.
    pub velocity: f64,
    /// Acceleration modules.
    pub acceleration: f64,
}

/// One row of Table I.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Scenario name.
    pub trajectory: String,
    /// Noise maximum on positions, % of the working range.
    pub noise_position_pct: f64,
    /// Noise maximum on the orientation, % of the working range.
    pub noise_orientation_pct: f64,
    /// Runs pooled.
    pub runs: usize,
    /// Predictions per run and axis.
    pub predictions_per_run: usize,
    /// Position along X.
    pub x: AxisStats,
    /// Position along Y.
    pub y: AxisStats,
    /// Orientation around Z.
    pub theta: AxisStats,
    /// The velocity modules.
    pub velocity: Axes,
    /// The acceleration modules.
    pub acceleration: Axes,
    /// How often the network was fed inputs it was not trained on.
    pub nn_inputs_outside_training_domain_pct: OutsideDomain,
    /// The largest relative standard error (run to run) of the six position
    /// variances (CP and NN on x, y, theta): how many digits are stable.
    pub variance_relative_standard_error: f64,
}

impl Row {
    /// The statistics of `quantity`.
    pub fn axes(&self, quantity: Quantity) -> Axes {
        match quantity {
            Quantity::Position => Axes {
                x: self.x,
                y: self.y,
                theta: self.theta,
            },
            Quantity::Velocity => self.velocity,
            Quantity::Acceleration => self.acceleration,
        }
    }
}

/// Table I as computed here.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table1 {
    /// `uniform` or `gaussian`.
    pub noise: String,
    /// The seed.
    pub seed: u64,
    /// Runs per row of a 250-sample scenario (shorter ones pool more).
    pub runs: usize,
    /// The units of every number.
    pub units: String,
    /// The eight rows.
    pub rows: Vec<Row>,
}

/// Pooled count, mean and sum of squared deviations.
#[derive(Clone, Copy, Debug, Default)]
struct Moments {
    n: f64,
    mean: f64,
    m2: f64,
}

impl Moments {
    fn of(values: impl Iterator<Item = f64> + Clone) -> Moments {
        let (n, sum) = values
            .clone()
            .fold((0.0, 0.0), |(n, s), v| (n + 1.0, s + v));
        if n == 0.0 {
            return Moments::default();
        }
        let mean = sum / n;
        let m2 = values.map(|v| (v - mean) * (v - mean)).sum();
        Moments { n, mean, m2 }
    }

    /// Chan et al.'s pairwise combination.
    fn merge(self, o: Moments) -> Moments {
        if self.n == 0.0 {
            return o;
        }
        if o.n == 0.0 {
            return self;
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        Moments {
            n,
            mean: self.mean + d * o.n / n,
            m2: self.m2 + o.m2 + d * d * self.n * o.n / n,
        }
    }

    fn variance(self) -> f64 {
        if self.n > 0.0 {
            self.m2 / self.n
        } else {
            f64::NAN
        }
    }

    fn stats(self) -> Stats {
        Stats {
            mean: self.mean,
            variance: self.variance(),
        }
    }
}

/// `[method][quantity][dof]`.
type Cells = [[[Moments; 3]; 3]; 3];

/// What one run contributes.
#[derive(Clone, Debug)]
struct RunSummary {
    cells: Cells,
    outside: [(usize, usize); 3],
    predictions: usize,
}

/// A prepared row: scenario, normalisation, noise.
struct Prepared {
    scenario: Scenario,
    rho: RhoTable,
    level: NoiseLevel,
}

/// `T^0`, `T`, `T^2`: turns a position, velocity or acceleration error into
/// the change over one period it implies.
pub fn per_period(quantity: Quantity, period: f64) -> f64 {
    match quantity {
        Quantity::Position => 1.0,
        Quantity::Velocity => period,
        Quantity::Acceleration => period * period,
    }
}

/// Predictions per run of the reference scenario length (250 samples).
const REFERENCE_PREDICTIONS: usize = 250 - WINDOW_LEN;

/// Runs of a row: `runs` scaled up for scenarios shorter than 250 samples.
fn runs_for(scenario: &Scenario, runs: usize) -> usize {
    let predictions = scenario.samples.saturating_sub(WINDOW_LEN).max(1);
    runs * REFERENCE_PREDICTIONS.div_ceil(predictions).max(1)
}

/// The work budget of `runs` runs (crate::work): every run predicts the
/// reference length's steps, each step one network pass per DOF.
fn check_work(runs: u64, network: &Network) -> Result<()> {
    let weights = crate::work::weights_of(&network.shape());
    crate::work::check(
        "table1",
        &[
            ("runs", runs),
            ("predictions", REFERENCE_PREDICTIONS as u64),
            ("DOFs", 3),
            ("weights", weights),
        ],
    )
}

fn run_seed(seed: u64, row: usize, run: usize) -> u64 {
    SplitMix64::new(seed ^ ((row as u64) << 40) ^ (run as u64)).next_u64()
}

/// Errors of one run in % of the working range, pooled per cell.
fn summarise(
    p: &Prepared,
    distribution: NoiseDistribution,
    seed: u64,
    net: &Network,
) -> RunSummary {
    let s = &p.scenario;
    let sampled = s.sample(p.level, distribution, seed);
    let tr = trace(sampled, &p.rho, s.period, net);
    let n = tr.sampled.measured.len();
    let mut cells = Cells::default();
    for (mi, m) in Method::ALL.into_iter().enumerate() {
        for (qi, q) in Quantity::ALL.into_iter().enumerate() {
            for (dof, cell) in cells[mi][qi].iter_mut().enumerate() {
                let scale = 100.0 / s.working_range[dof] * per_period(q, s.period);
                let pred = tr.predictions(m, q, dof);
                let errors =
                    (WINDOW_LEN..n).map(|j| (pred[j] - tr.sampled.truth(q, j)[dof]) * scale);
                *cell = Moments::of(errors);
            }
        }
    }
    RunSummary {
        cells,
        outside: tr.outside_domain,
        predictions: n.saturating_sub(WINDOW_LEN),
    }
}

fn prepare(name: &str, position_pct: f64, orientation_pct: f64) -> Result<Prepared> {
    let scenario = Scenario::builtin(name).ok_or_else(|| {
        Error::invalid(
            "table1",
            "trajectory",
            format!("no built-in scenario {name}"),
        )
    })?;
    if scenario.object.dofs().len() != 3 {
        return Err(Error::Unsupported(format!(
            "table1 rows are planar; {name} is not"
        )));
    }
    let rho = scenario.rho_table();
    Ok(Prepared {
        scenario,
        rho,
        level: NoiseLevel {
            position_pct,
            orientation_pct,
        },
    })
}

/// One row for any planar scenario, normalisation and noise level: `runs`
/// runs (scaled up for short scenarios) in parallel, reduced in run order.
/// `row` only enters the noise seeds (Table I passes its row index).
pub fn evaluate_row(
    scenario: &Scenario,
    rho: &RhoTable,
    level: NoiseLevel,
    config: &Table1Config,
    row: usize,
    network: &Network,
) -> Result<Row> {
    config.check()?;
    if scenario.object.dofs().len() != 3 {
        return Err(Error::Unsupported(format!(
            "table rows are planar; {} is not",
            scenario.name
        )));
    }
    let p = Prepared {
        scenario: scenario.clone(),
        rho: rho.clone(),
        level,
    };
    let n = runs_for(scenario, config.runs);
    check_work(n as u64, network)?;
    let summaries: Vec<RunSummary> = (0..n)
        .into_par_iter()
        .map(|run| {
            summarise(
                &p,
                config.distribution,
                run_seed(config.seed, row, run),
                network,
            )
        })
        .collect();
    Ok(reduce_row(&p, &summaries, config.distribution, network))
}

/// Computes Table I with the shipped default network.
pub fn table1(config: &Table1Config) -> Result<Table1> {
    let (_, network) = crate::net::default_model()?;
    table1_with(config, &network)
}

/// The most runs per row `table1` accepts (its memory grows with them).
pub const MAX_RUNS: usize = 100_000;

/// Computes Table I with `network`.
pub fn table1_with(config: &Table1Config, network: &Network) -> Result<Table1> {
    config.check()?;
    let prepared: Vec<Prepared> = TABLE1_ROWS
        .iter()
        .map(|&(name, pp, op)| prepare(name, pp, op))
        .collect::<Result<_>>()?;
    let row_runs: u64 = prepared
        .iter()
        .map(|p| runs_for(&p.scenario, config.runs) as u64)
        .sum();
    check_work(row_runs, network)?;
    let runs = config.runs;
    let jobs: Vec<(usize, usize)> = prepared
        .iter()
        .enumerate()
        .flat_map(|(row, p)| (0..runs_for(&p.scenario, runs)).map(move |run| (row, run)))
        .collect();
    let summaries: Vec<RunSummary> = jobs
        .par_iter()
        .map(|&(row, run)| {
            summarise(
                &prepared[row],
                config.distribution,
                run_seed(config.seed, row, run),
                network,
            )
        })
        .collect();
    let mut start = 0;
    let rows = prepared
        .iter()
        .map(|p| {
            let n = runs_for(&p.scenario, runs);
            let row = reduce_row(
                p,
                &summaries[start..start + n],
                config.distribution,
                network,
            );
            start += n;
            row
        })
        .collect();
    Ok(Table1 {
        noise: config.distribution.name().into(),
        seed: config.seed,
        runs,
        units: "errors in % of the working range, variances in (% of the working range)^2; \
                velocity errors times T, acceleration errors times T^2 (change over one period); \
                errors against the clean path"
            .into(),
        rows,
    })
}

fn reduce_row(
    p: &Prepared,
    chunk: &[RunSummary],
    distribution: NoiseDistribution,
    net: &Network,
) -> Row {
    let mut total = Cells::default();
    let mut outside = [(0usize, 0usize); 3];
    for s in chunk {
        for (tm, sm) in total.iter_mut().zip(&s.cells) {
            for (tq, sq) in tm.iter_mut().zip(sm) {
                for (t, c) in tq.iter_mut().zip(sq) {
                    *t = t.merge(*c);
                }
            }
        }
        for (o, r) in outside.iter_mut().zip(s.outside) {
            o.0 += r.0;
            o.1 += r.1;
        }
    }
    // The noise-free error of CP along the path, for the theory column.
    let clean = summarise(
        &Prepared {
            scenario: p.scenario.clone(),
            rho: p.rho.clone(),
            level: NoiseLevel::default(),
        },
        distribution,
        0,
        net,
    );
    let amplitudes_pct = [
        p.level.position_pct,
        p.level.position_pct,
        p.level.orientation_pct,
    ];
    let axes = |qi: usize| {
        let q = Quantity::ALL[qi];
        let axis = |d: usize| {
            let cp = total[0][qi][d].stats();
            let nn = total[1][qi][d].stats();
            AxisStats {
                cp,
                nn,
                exact_cubic: total[2][qi][d].stats(),
                nn_cp_variance_ratio: nn.variance / cp.variance,
                cp_variance_theory: clean.cells[0][qi][d].variance()
                    + cp_noise_variance(q, distribution, amplitudes_pct[d], p.scenario.period)
                        * per_period(q, p.scenario.period).powi(2),
            }
        };
        Axes {
            x: axis(0),
            y: axis(1),
            theta: axis(2),
        }
    };
    let position = axes(0);
    // Run-to-run relative standard error of the position variances.
    let mut worst: f64 = 0.0;
    if chunk.len() > 1 {
        for mi in 0..2 {
            for d in 0..3 {
                let v: Vec<f64> = chunk.iter().map(|s| s.cells[mi][0][d].variance()).collect();
                let m = Moments::of(v.iter().copied());
                let sd = (m.m2 / (m.n - 1.0)).sqrt();
                worst = worst.max(sd / m.n.sqrt() / m.mean);
            }
        }
    } else {
        worst = f64::NAN;
    }
    let pct = |(o, n): (usize, usize)| {
        if n > 0 {
            100.0 * o as f64 / n as f64
        } else {
            0.0
        }
    };
    Row {
        trajectory: p.scenario.name.clone(),
        noise_position_pct: p.level.position_pct,
        noise_orientation_pct: p.level.orientation_pct,
        runs: chunk.len(),
        predictions_per_run: chunk.first().map_or(0, |s| s.predictions),
        x: position.x,
        y: position.y,
        theta: position.theta,
        velocity: axes(1),
        acceleration: axes(2),
        nn_inputs_outside_training_domain_pct: OutsideDomain {
            position: pct(outside[0]),
            velocity: pct(outside[1]),
            acceleration: pct(outside[2]),
        },
        variance_relative_standard_error: worst,
    }
}

/// `x` with `digits` significant digits (plain decimal notation).
pub fn sig(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

const AXES: [&str; 3] = ["x", "y", "theta"];

fn axis_of(a: &Axes, d: usize) -> &AxisStats {
    match d {
        0 => &a.x,
        1 => &a.y,
        _ => &a.theta,
    }
}

impl Table1 {
    /// Renders in `format`.
    pub fn render(&self, format: Table1Format) -> Result<String> {
        match format {
            Table1Format::Markdown => Ok(self.to_markdown()),
            Table1Format::Csv => Ok(self.to_csv()),
            Table1Format::Json => serde_json::to_string_pretty(self)
                .map(|s| s + "\n")
                .map_err(|e| Error::Unsupported(format!("table1 JSON: {e}"))),
        }
    }

    /// Markdown: for each quantity a table of mean errors and one of
    /// variances (with the NN/CP ratio and the filter theory for CP), then
    /// how far the network was fed inputs outside its training domain.
    pub fn to_markdown(&self) -> String {
        let mut out = format!(
            "Noise: {}, seed {}, {} runs per row. Errors against the clean path; \
             % of the working range; velocity errors times T and acceleration errors times T^2 \
             (the change over one period they imply); variances in (%)^2. \
             Rows of shorter scenarios pool more runs (see the runs column of the JSON).\n",
            self.noise, self.seed, self.runs
        );
        for q in Quantity::ALL {
            let unit = match q {
                Quantity::Position => "%",
                Quantity::Velocity => "% per period, v T",
                Quantity::Acceleration => "% per period^2, a T^2",
            };
            out += &format!("\n#### {} modules: mean error ({unit})\n\n", q.name());
            out += "| trajectory | noise pos/orient (%) | X CP | X NN | X exact | Y CP | Y NN | Y exact | Z CP | Z NN | Z exact |\n";
            out += "|---|---|---|---|---|---|---|---|---|---|---|\n";
            for r in &self.rows {
                let a = r.axes(q);
                out += &format!(
                    "| {} | {} / {} |",
                    r.trajectory, r.noise_position_pct, r.noise_orientation_pct
                );
                for d in 0..3 {
                    let s = axis_of(&a, d);
                    for st in [s.cp, s.nn, s.exact_cubic] {
                        out += &format!(" {} |", sig(st.mean, 2));
                    }
                }
                out += "\n";
            }
            out += &format!(
                "\n#### {} modules: error variance ((%)^2), NN/CP ratio, CP by the filter theory\n\n",
                q.name()
            );
            out += "| trajectory | noise (%) | X CP | X NN | X NN/CP | X CP theory | Y CP | Y NN | Y NN/CP | Y CP theory | Z CP | Z NN | Z NN/CP | Z CP theory |\n";
            out += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
            for r in &self.rows {
                let a = r.axes(q);
                out += &format!(
                    "| {} | {} / {} |",
                    r.trajectory, r.noise_position_pct, r.noise_orientation_pct
                );
                for d in 0..3 {
                    let s = axis_of(&a, d);
                    out += &format!(
                        " {} | {} | {} | {} |",
                        sig(s.cp.variance, 3),
                        sig(s.nn.variance, 3),
                        sig(s.nn_cp_variance_ratio, 2),
                        sig(s.cp_variance_theory, 3)
                    );
                }
                out += "\n";
            }
        }
        out += "\n#### Exact cubic variance, network inputs outside the training domain, precision\n\n";
        out += "| trajectory | noise (%) | X exact var | Y exact var | Z exact var | NN inputs outside domain: pos / vel / acc (%) | worst relative s.e. of a position variance |\n";
        out += "|---|---|---|---|---|---|---|\n";
        for r in &self.rows {
            let o = r.nn_inputs_outside_training_domain_pct;
            out += &format!(
                "| {} | {} / {} | {} | {} | {} | {} / {} / {} | {} % |\n",
                r.trajectory,
                r.noise_position_pct,
                r.noise_orientation_pct,
                sig(r.x.exact_cubic.variance, 3),
                sig(r.y.exact_cubic.variance, 3),
                sig(r.theta.exact_cubic.variance, 3),
                sig(o.position, 3),
                sig(o.velocity, 3),
                sig(o.acceleration, 3),
                sig(100.0 * r.variance_relative_standard_error, 2)
            );
        }
        out
    }

    /// CSV: one line per row, quantity and axis.
    pub fn to_csv(&self) -> String {
        let (header, rows) = self.csv_records();
        let mut out = header.join(",") + "\n";
        for r in rows {
            out += &r.join(",");
            out += "\n";
        }
        out
    }

    /// The CSV's column names and its records: one per row, quantity and
    /// axis, numbers as Rust prints them.
    pub fn csv_records(&self) -> (&'static [&'static str], Vec<Vec<String>>) {
        const HEADER: [&str; 13] = [
            "trajectory",
            "noise_position_pct",
            "noise_orientation_pct",
            "quantity",
            "axis",
            "cp_mean",
            "cp_variance",
            "nn_mean",
            "nn_variance",
            "exact_cubic_mean",
            "exact_cubic_variance",
            "nn_cp_variance_ratio",
            "cp_variance_theory",
        ];
        let mut rows = vec![];
        for r in &self.rows {
            for q in Quantity::ALL {
                let a = r.axes(q);
                for (d, name) in AXES.iter().enumerate() {
                    let s = axis_of(&a, d);
                    rows.push(vec![
                        r.trajectory.to_string(),
                        r.noise_position_pct.to_string(),
                        r.noise_orientation_pct.to_string(),
                        q.name().to_string(),
                        name.to_string(),
                        s.cp.mean.to_string(),
                        s.cp.variance.to_string(),
                        s.nn.mean.to_string(),
                        s.nn.variance.to_string(),
                        s.exact_cubic.mean.to_string(),
                        s.exact_cubic.variance.to_string(),
                        s.nn_cp_variance_ratio.to_string(),
                        s.cp_variance_theory.to_string(),
                    ]);
                }
            }
        }
        (&HEADER, rows)
    }
}
