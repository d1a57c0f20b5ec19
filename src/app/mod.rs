//! The commands of the command-line tool, as library functions: the binary
//! parses flags into a [`Job`], [`run`] carries it out and returns an
//! [`Outcome`], and [`crate::render`] turns that into text.

pub mod analog;
mod job;
pub mod predict;
pub mod train;
pub mod vectors;

pub use job::{
    AnalogStudy, Job, MeasuredInput, MeasuredRho, Outcome, Output, Progress, Quiet, RunSpec,
    failure_text, run, scenarios_for,
};
