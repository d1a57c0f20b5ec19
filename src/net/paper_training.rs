//! Training the paper's network on its 333 patterns (Appendix C): the one
//! function every caller that needs a freshly trained model goes through
//! (`anticipator train`, the reproduction document, the tests).

use super::{EpochStats, ModelFile, TrainConfig, TrainOutcome, Trainer, TrainingInfo, TrainingSet};
use crate::Result;

/// Trains the paper's network; `progress` is called after every epoch.
pub fn train_paper_network(
    config: &TrainConfig,
    progress: impl FnMut(&EpochStats),
) -> Result<(ModelFile, TrainOutcome)> {
    let set = TrainingSet::paper();
    let trainer = Trainer::new(config.clone())?;
    let outcome = trainer.run(&set, progress);
    let info = TrainingInfo {
        seed: config.seed,
        epochs: outcome.epochs as u64,
        max_error: outcome.max_error,
        rms_error: outcome.rms_error,
        learning_rate: Some(config.learning_rate),
        target_error: Some(config.target_error),
        init_scale: Some(config.init_scale),
        patterns: Some(set.len() as u64),
        generator: Some("splitmix64".into()),
    };
    let file = ModelFile::new(&outcome.network, set.rho, Some(info));
    Ok((file, outcome))
}
