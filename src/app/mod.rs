//! The commands of the command-line tool, as library functions: the binary
//! parses flags into a [`Job`] (one of [`commands`], each a struct with its
//! own `run`), [`run`] dispatches it and returns an [`Outcome`], and
//! [`crate::render`]'s writers turn its page into text. Beside the commands, the library
//! functions some of them share a name with (`predict`, `train`, `vectors`,
//! `analog`).

pub mod analog;
pub mod commands;
mod dispatch;
pub mod predict;
mod shared;
pub mod train;
pub mod vectors;

pub use commands::analog::AnalogStudy;
pub use dispatch::{Job, run};
pub use shared::{
    MeasuredInput, MeasuredRho, Outcome, Page, Progress, Quiet, RunSpec, failure_text,
    scenarios_for,
};
