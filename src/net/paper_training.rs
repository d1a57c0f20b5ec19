//! Training the paper's network on its 333 patterns (Appendix C): the one
//! function every caller that needs a freshly trained model goes through
//! (`anticipator train`, the reproduction document, the tests).

use super::{EpochStats, ModelFile, TrainConfig, TrainOutcome, Trainer, TrainingInfo, TrainingSet};
use std::path::PathBuf;

use serde::Serialize;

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

/// What `train --json` prints.
#[derive(Clone, Debug, Serialize)]
pub struct TrainSummary {
    /// Training patterns (333).
    pub patterns: usize,
    /// Epochs run.
    pub epochs: usize,
    /// Final maximum absolute normalised error.
    pub max_error: f64,
    /// Final RMS normalised error.
    pub rms_error: f64,
    /// Whether the maximum error reached the target.
    pub reached_target: bool,
    /// Host wall-clock seconds spent training.
    pub seconds: f64,
    /// Where the model was written, if anywhere.
    pub model_path: Option<PathBuf>,
    /// The model itself.
    pub model: ModelFile,
}
