//! Where measurements come from: CSV files of sampled poses, and generated
//! scenarios (trajectories with their sampling and working range) with
//! seeded measurement noise.

pub mod binary;
pub mod csv_rows;
pub mod measurements;
pub mod noise;
pub mod number;
pub mod scenario;

pub use measurements::{
    Break, BreakKind, ErrorVsMeasured, MeasurementFile, Measurements, PredictedRow, ReadOptions,
    TimeUnit, read_csv, read_measurements, read_measurements_with, write_predictions_csv,
    write_predictions_csv_for,
};
pub use noise::{NoiseDistribution, NoiseSource};
pub use scenario::{NoiseLevel, Sampled, Scenario, Trajectory};
