//! Where measurements come from: CSV files of sampled poses, and generated
//! trajectories (scenarios) with seeded measurement noise.

pub mod measurements;

pub use measurements::{Measurements, read_csv, write_predictions_csv};
