//! The paper's experiments (Section V): runs of the predictor on the
//! generated scenarios with seeded measurement noise, Table I with its
//! statistics, Figures 5-10, the analytic noise gain of the cubic
//! predictor's linear filter, and the regeneration of
//! `docs/reproduction.md`.
//!
//! Every prediction is one period ahead, made at sample `k` from the
//! measured (noisy) samples `k, k-1, ...` and compared with the clean path at
//! sample `k + 1`; errors are in % of the DOF's working range. The three
//! displacement maps (the paper's cubic "CP", the network "NN", the exact
//! cubic) see the same noisy samples, as in the paper.

pub mod docs;
pub mod figures;
pub mod filter;
pub mod run;
pub mod table1;

pub use figures::{write_figures, write_noise_sweep_figure, write_training_curve_figure};
pub use filter::{cp_noise_variance, filter_coefficients, noise_gain};
pub use run::{Method, Trace, trace};
pub use table1::{
    Axes, AxisStats, PAPER_TABLE1, Row, Stats, TABLE1_ROWS, Table1, Table1Config, Table1Format,
    evaluate_row, table1, table1_with,
};
