//! One run: a scenario sampled with seeded noise, and every module of every
//! DOF predicted one period ahead by the three displacement maps from the
//! same measured samples.

use crate::motion::Sampled;
use crate::net::Network;
use crate::predict::{DisplacementMap, ExactCubic, PaperCubic, Quantity, RhoTable, WINDOW_LEN};

/// Largest normalised input of the 333 training triplets (18 / 22.5).
pub const TRAINING_INPUT_MAX: f64 = 0.8;
/// Largest normalised change between successive training inputs (1 / 22.5).
pub const TRAINING_STEP_MAX: f64 = 1.0 / 22.5;

/// A displacement map of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// The paper's cubic polynomial ("CP").
    Cubic,
    /// The trained network ("NN").
    Network,
    /// Exact cubic (Newton backward) extrapolation.
    ExactCubic,
}

impl Method {
    /// The three methods, in report order.
    pub const ALL: [Method; 3] = [Method::Cubic, Method::Network, Method::ExactCubic];

    /// The JSON key (`cp`, `nn`, `exact_cubic`).
    pub fn key(self) -> &'static str {
        match self {
            Method::Cubic => "cp",
            Method::Network => "nn",
            Method::ExactCubic => "exact_cubic",
        }
    }

    /// A label for tables and legends.
    pub fn label(self) -> &'static str {
        match self {
            Method::Cubic => "CP (paper's cubic)",
            Method::Network => "NN (network)",
            Method::ExactCubic => "exact cubic",
        }
    }
}

/// The predictions of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The samples (measured and true).
    pub sampled: Sampled,
    /// `predicted[method][quantity][dof][j]`: the prediction for sample `j`
    /// made at sample `j - 1`; NaN where the module did not have enough
    /// samples yet (position from `j = 4`, velocity 5, acceleration 6).
    pub predicted: [[Vec<Vec<f64>>; 3]; 3],
    /// Network input triplets (all modules, all DOFs) outside the training
    /// domain, per quantity, and the number of triplets seen.
    pub outside_domain: [(usize, usize); 3],
}

/// Whether a normalised input triplet lies outside the domain the network
/// was trained on (inputs up to 0.8, successive changes up to 1/22.5).
pub fn outside_training_domain(x: [f64; 3]) -> bool {
    let tol = 1e-9;
    x.iter().any(|v| v.abs() > TRAINING_INPUT_MAX + tol)
        || (x[0] - x[1]).abs() > TRAINING_STEP_MAX + tol
        || (x[1] - x[2]).abs() > TRAINING_STEP_MAX + tol
}

fn index(m: Method) -> usize {
    match m {
        Method::Cubic => 0,
        Method::Network => 1,
        Method::ExactCubic => 2,
    }
}

fn qindex(q: Quantity) -> usize {
    match q {
        Quantity::Position => 0,
        Quantity::Velocity => 1,
        Quantity::Acceleration => 2,
    }
}

impl Trace {
    /// The predictions of `method` for `quantity` of DOF `dof`, by target
    /// sample.
    pub fn predictions(&self, method: Method, quantity: Quantity, dof: usize) -> &[f64] {
        &self.predicted[index(method)][qindex(quantity)][dof]
    }
}

/// Predicts every sample of `sampled` that the modules can reach, with
/// normalisation `rho` and sampling period `period`.
pub fn trace(sampled: Sampled, rho: &RhoTable, period: f64, network: &Network) -> Trace {
    let n = sampled.measured.len();
    let dofs = sampled.measured.first().map_or(0, Vec::len);
    let empty = || vec![vec![f64::NAN; n]; dofs];
    let mut predicted: [[Vec<Vec<f64>>; 3]; 3] =
        std::array::from_fn(|_| std::array::from_fn(|_| empty()));
    let mut outside = [(0usize, 0usize); 3];
    #[allow(clippy::needless_range_loop)] // i indexes the DOF in four arrays
    for i in 0..dofs {
        let r = &rho.0[i];
        for k in 0..n.saturating_sub(1) {
            // p[j] = measured sample k - j; missing ones are NaN and never
            // read by a module that has enough samples.
            let p: [f64; WINDOW_LEN] = std::array::from_fn(|j| {
                if j <= k {
                    sampled.measured[k - j][i]
                } else {
                    f64::NAN
                }
            });
            for q in Quantity::ALL {
                if k + 1 < q.samples_needed() {
                    continue;
                }
                let qi = qindex(q);
                let rq = r.get(q);
                let [a, b, c] = q.precondition(&p);
                let x = [a / rq, b / rq, c / rq];
                outside[qi].1 += 1;
                if outside_training_domain(x) {
                    outside[qi].0 += 1;
                }
                let maps: [&dyn DisplacementMap; 3] = [&PaperCubic, network, &ExactCubic];
                for (mi, map) in maps.into_iter().enumerate() {
                    let next = map.displacement(x) * rq;
                    predicted[mi][qi][i][k + 1] = q.postcondition(&p, next, period);
                }
            }
        }
    }
    Trace {
        sampled,
        predicted,
        outside_domain: outside,
    }
}
