//! Turns a chip file and a trained model into an [`Implementation`]: the
//! registry resolves the part's kind, whose module quantises or programs
//! the weights, maps the networks onto the parts, and generates what the
//! part runs.

use std::path::Path;

use super::chip_file::ChipFile;
use super::implementation::Implementation;
pub use super::part::Deployment;
use crate::Result;

/// Builds the implementation of `chip` (read from `path`) for `deployment`.
pub fn build(
    chip: &ChipFile,
    path: Option<&Path>,
    deployment: &Deployment,
) -> Result<Box<dyn Implementation>> {
    chip.part.build(chip, path, deployment)
}
