//! [`Job`], the choice of one command ([`super::commands`]), and [`run`],
//! its dispatch: the binary parses flags into a `Job`, shows progress
//! through [`Progress`] and writes the [`Outcome`]'s page with
//! [`crate::render::render`].

use super::commands::{self, Command};
use super::shared::{Outcome, Progress};
use crate::Result;

/// One command and its options, checked by type (the library checks the
/// rest when it runs): one variant per module of [`super::commands`].
#[derive(Clone, Debug)]
// One job per process: its size costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum Job {
    /// Train the paper's network.
    Train(commands::train::Train),
    /// Predict from a measurement file; to a file or standard output.
    Predict(commands::predict::Predict),
    /// Every implementation over the scenarios.
    Report(commands::report::Report),
    /// The latency budget of one period.
    Budget(commands::budget::Budget),
    /// Vary one chip-file parameter.
    Sweep(commands::sweep::Sweep),
    /// Accuracy loss against latency, with the Pareto front.
    Compare(commands::compare::Compare),
    /// Table I of the paper.
    Table1(commands::experiment::Table1),
    /// Regenerate the reproduction document.
    Docs(commands::experiment::Docs),
    /// Figures 5-10 of the paper.
    Figures(commands::experiment::Figures),
    /// Golden vectors of a bit-exact part.
    Vectors(commands::vectors::Vectors),
    /// Recompute a vectors directory.
    Verify(commands::vectors::Verify),
    /// A study of an analog array.
    Analog(commands::analog::Analog),
}

/// Runs `job`: the command's own [`Command::run`].
pub fn run(job: Job, progress: &dyn Progress) -> Result<Outcome> {
    match job {
        Job::Train(c) => c.run(progress),
        Job::Predict(c) => c.run(progress),
        Job::Report(c) => c.run(progress),
        Job::Budget(c) => c.run(progress),
        Job::Sweep(c) => c.run(progress),
        Job::Compare(c) => c.run(progress),
        Job::Table1(c) => c.run(progress),
        Job::Docs(c) => c.run(progress),
        Job::Figures(c) => c.run(progress),
        Job::Vectors(c) => c.run(progress),
        Job::Verify(c) => c.run(progress),
        Job::Analog(c) => c.run(progress),
    }
}
