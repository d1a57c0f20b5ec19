//! Turns a chip file and a trained model into an [`Implementation`]: picks
//! the model of the part's kind, which quantises or programs the weights,
//! maps the networks onto the parts, and generates what the part runs.

use std::path::Path;

use super::Implementation;
use super::chip_file::{ChipFile, Part};
use crate::Result;
use crate::net::Network;
use crate::predict::{ObjectKind, RhoTable};

/// What is deployed: the trained network, the object, the sampling period,
/// the normalisation, and the seed of any random draw (chip instances,
/// analog noise).
#[derive(Clone, Debug)]
pub struct Deployment {
    /// The trained network (one serves every module).
    pub network: Network,
    /// Planar (9 modules) or spatial (18).
    pub kind: ObjectKind,
    /// Sampling period, seconds.
    pub period: f64,
    /// Normalisation factors per DOF.
    pub rho: RhoTable,
    /// Seed of the chip instance (fixed-pattern effects) and of read noise.
    pub seed: u64,
}

/// Builds the implementation of `chip` (read from `path`) for `deployment`.
pub fn build(
    chip: &ChipFile,
    path: Option<&Path>,
    deployment: &Deployment,
) -> Result<Box<dyn Implementation>> {
    match &chip.part {
        Part::AnalogArray(spec) => super::analog::build(spec, chip, path, deployment),
        Part::DigitalNeuralUnit(spec) => super::digital::build(spec, chip, path, deployment),
        Part::Dsp(spec) => super::dsp::build(spec, chip, path, deployment),
    }
}
