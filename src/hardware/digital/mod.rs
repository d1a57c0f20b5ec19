//! The CNU3232S-like cascadable digital neural unit model (being built: see its issue).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Implementation;
use super::chip_file::ChipFile;
use super::planner::Deployment;
use crate::{Error, Result};

/// Parameters of the part, as the chip file gives them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DigitalUnitSpec {}

impl DigitalUnitSpec {
    /// Checks every field; `prefix` is the field path of the part.
    pub fn validate(&self, _source: &str, _prefix: &str) -> Result<()> {
        Ok(())
    }
}

/// Builds the implementation.
pub fn build(
    _spec: &DigitalUnitSpec,
    chip: &ChipFile,
    _path: Option<&Path>,
    _deployment: &Deployment,
) -> Result<Box<dyn Implementation>> {
    Err(Error::Unsupported(format!(
        "{}: the CNU3232S-like cascadable digital neural unit model is not implemented in this build",
        chip.name
    )))
}
