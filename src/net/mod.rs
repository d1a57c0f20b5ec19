//! The network of the paper: a multilayer perceptron (3-20-20-1 by default)
//! with the bipolar sigmoid on every layer, its training set (Appendix C),
//! per-pattern backpropagation, and the model file format.
//!
//! The network implements [`crate::predict::DisplacementMap`], so it drops
//! into the same conditioning modules as the cubic maps.

pub mod activation;
pub mod model_file;
pub mod network;
mod paper_shape;
pub mod paper_training;
pub mod rng;
#[cfg(target_arch = "x86_64")]
mod simd;
pub mod trainer;
pub mod training_set;

pub use activation::{bipolar_sigmoid, bipolar_sigmoid_derivative_from_output};
pub use model_file::{ModelFile, TrainingInfo};
pub use network::{Isa, Layer, Network};
pub use network::{Scalar, ScalarNetwork};
pub use paper_training::train_paper_network;
pub use rng::SplitMix64;
pub use trainer::{EpochStats, TrainConfig, TrainOutcome, Trainer};
pub use training_set::{PAPER_RHO, Pattern, TrainingSet};

/// The model shipped with the crate: the paper's network trained with the
/// default [`TrainConfig`] (seed 1). A test retrains it and checks every bit.
pub const DEFAULT_MODEL_JSON: &str = include_str!("default_model.json");

/// The shipped default model, checked, and its network.
pub fn default_model() -> crate::Result<(ModelFile, Network)> {
    let path = std::path::Path::new("default_model.json");
    let file = ModelFile::parse(DEFAULT_MODEL_JSON, path)?;
    let network = file.network("built-in default model")?;
    Ok((file, network))
}

/// The model file at `path`, or the shipped default model when `None`.
pub fn load_model(path: Option<&std::path::Path>) -> crate::Result<(ModelFile, Network)> {
    match path {
        Some(p) => ModelFile::load(p),
        None => default_model(),
    }
}
