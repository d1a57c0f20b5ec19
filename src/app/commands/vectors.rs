//! `anticipator vectors` and `verify`: golden vectors of a bit-exact part
//! and their recomputation ([`crate::app::vectors`]).

use std::path::PathBuf;

use super::Command;
use crate::Result;
use crate::app::vectors::VectorsJob;
use crate::app::{Outcome, Progress};
use crate::motion::Scenario;

/// `vectors`: the command's options; the network is the model's.
#[derive(Clone, Debug)]
pub struct Vectors {
    /// Model file (default: the built-in model).
    pub model: Option<PathBuf>,
    /// Chip file.
    pub chip: PathBuf,
    /// Scenario name or file.
    pub scenario: String,
    /// Samples of the scenario.
    pub samples: usize,
    /// Output directory.
    pub out: PathBuf,
}

impl Command for Vectors {
    fn run(self, _: &dyn Progress) -> Result<Outcome> {
        let network = crate::net::load_model(self.model.as_deref())?.1;
        let job = VectorsJob {
            chip: self.chip,
            network,
            scenario: Scenario::resolve(&self.scenario)?,
            samples: self.samples,
            out: self.out,
        };
        Ok(Outcome::ok(crate::render::output::data(
            crate::app::vectors::write(&job)?,
        )))
    }
}

/// `verify`: recompute a vectors directory.
#[derive(Clone, Debug)]
pub struct Verify {
    /// The directory `vectors` wrote.
    pub dir: PathBuf,
}

impl Command for Verify {
    fn run(self, _: &dyn Progress) -> Result<Outcome> {
        Ok(Outcome::ok(crate::render::output::data(
            crate::app::vectors::verify(&self.dir)?,
        )))
    }
}
