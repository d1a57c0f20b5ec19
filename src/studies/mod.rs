//! Studies above the harness: what is asked of a part beyond one harness
//! run. The analog array's studies over emulated chip instances (Monte
//! Carlo, drift and the reprogramming interval, chip-in-the-loop
//! retraining, the error budget, step latency: [`analog`]) and parameter
//! sweeps of a chip file ([`sweep`]), the effective number of bits of the
//! analog array ([`enob`]). They measure with the harness's own
//! accumulator and metrics, take their paths from `motion`, and reach the
//! analog model only through `hardware::analog::instances`. Their Markdown
//! is in `render::studies`.

pub mod analog;
pub mod compare;
pub mod enob;
pub mod sweep;

pub use analog::{
    AccuracyLoss, DriftPoint, DriftReport, ErrorBudget, HeldOut, IntervalPoint, LatencyReport,
    MAX_INSTANCES, MonteCarloReport, RetrainReport, RetrainSettings, Spread, accuracy_loss,
    drift_family, drift_study, error_budget, instance_seeds, monte_carlo, retrain, step_latency,
};
