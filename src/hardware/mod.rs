//! The deployment side: the [`Implementation`] trait that the f64 reference
//! and every emulated chip implement, the chip files that describe the parts
//! (see [`chip_file`]), the cost and counter types every model reports, and
//! the [`planner`] that turns a chip file and a trained model into an
//! implementation.
//!
//! A new part of a known kind is a new file under `chips/`; a new kind of
//! part is one new module here implementing [`part::PartKind`], one line of
//! [`registry`] and its chip file.
//!
//! Imports run one way: the kind-independent modules ([`part`], [`check`],
//! [`host`], [`cost`], [`overflow`], [`vectors`], [`vector_table`],
//! [`c_header`]) name no kind; the kinds
//! ([`analog`], [`digital`], [`dsp`]) import only those; [`registry`]
//! lists the kinds; [`chip_file`], [`planner`] and [`golden`] reach them
//! through it.
//!
//! Time is modelled, never measured: every stage of a step reports the
//! cycles its unit spends and the seconds those cycles take at the clock the
//! chip file gives.

pub mod analog;
pub mod c_header;
pub mod check;
pub mod chip_file;
pub mod cost;
pub mod deployment;
pub mod digital;
pub mod dsp;
pub mod golden;
pub mod host;
pub mod implementation;
pub mod mcu;
pub mod overflow;
pub mod part;
pub mod planner;
pub mod profile;
pub mod reference;
pub mod registry;
pub mod vector_table;
pub mod vectors;

pub use chip_file::{ChipFile, Part};
pub use cost::{CounterSet, Counters, Stage, StepCost};
pub use host::{HostSpec, Hosted, NeuralAccelerator};
pub use implementation::{Implementation, ImplementationInfo, ImplementationKind, Tolerance};
pub use part::{ChipHeader, Deployment, PartKind};
pub use planner::build;
pub use reference::FloatReference;
