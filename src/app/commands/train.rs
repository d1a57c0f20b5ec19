//! `anticipator train`: trains the network ([`crate::app::train`]) with a
//! progress bar over the epochs.

use super::Command;
use crate::Result;
use crate::app::train::TrainJob;
use crate::app::{Outcome, Progress};

/// `train`: the training configuration and where to write.
#[derive(Clone, Debug)]
pub struct Train(pub TrainJob);

impl Command for Train {
    fn run(self, progress: &dyn Progress) -> Result<Outcome> {
        let job = self.0;
        progress.begin("training", Some(job.config.max_epochs as u64));
        let summary = crate::app::train::run(&job, |s| {
            if s.epoch % 64 == 0 {
                progress.step(
                    s.epoch as u64,
                    Some(format!("max {:.4} rms {:.4}", s.max, s.rms)),
                );
            }
        });
        progress.end();
        Ok(Outcome::ok(crate::render::output::trained(
            summary?,
            job.config.target_error,
        )))
    }
}
