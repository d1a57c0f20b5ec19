//! The paper's mathematics: the window of the six latest samples, the
//! conditioning modules of Appendix B, the cubic displacement maps of
//! Appendix A, and the predictor that runs them over every degree of freedom;
//! beside them the classical predictors it is compared with (least-squares
//! window fits, the alpha-beta-gamma tracker, Kalman filters), the registry
//! that lists them ([`registry`]: one line and one type per [`Method`]) and
//! the trait that runs any of them sample by sample ([`OnlinePredictor`]).
//!
//! Everything here is plain `f64`: it is the reference against which every
//! hardware model is measured. The network lives in [`crate::net`] and plugs
//! in through [`DisplacementMap`]; nothing here knows about it.

pub mod abg;
pub mod conditioning;
pub mod cubic;
pub mod kalman;
pub mod least_squares;
pub mod method;
pub mod methods;
pub mod online;
pub mod predictor;
pub mod registry;
pub mod window;

pub use abg::AlphaBetaGamma;
pub use conditioning::{Quantity, Rho, RhoTable};
pub use cubic::{ExactCubic, PaperCubic};
pub use kalman::{KalmanCa, KalmanCv, KalmanParams};
pub use least_squares::{FirWeights, FitDegree, LeastSquares};
pub use online::{
    ClassicalParams, GroupParams, HostOperations, Method, OnlineConfig, OnlinePredictor,
};
pub use predictor::{FloatPredictor, Prediction, StreamingPredictor};
pub use window::{Dof, DofSet, ObjectKind, WINDOW_LEN, Window};

/// A map from three normalised differences `(d1, d2, d3)` (latest first) to
/// the normalised difference expected over the next sampling period.
///
/// The paper's cubic model, the exact cubic extrapolation and the trained
/// network all implement it, so one conditioning module serves them all.
pub trait DisplacementMap {
    /// The predicted next difference, in the same normalised units as the inputs.
    fn displacement(&self, inputs: [f64; 3]) -> f64;

    /// [`DisplacementMap::displacement`] of every input (`out[k]` for
    /// `inputs[k]`, as many as the shorter of the two holds), to the bit:
    /// a map may evaluate them side by side (the network does, in the
    /// lanes of a vector; one sample's modules are independent).
    #[inline]
    fn displacements(&self, inputs: &[[f64; 3]], out: &mut [f64]) {
        for (o, x) in out.iter_mut().zip(inputs) {
            *o = self.displacement(*x);
        }
    }
}

impl<M: DisplacementMap + ?Sized> DisplacementMap for &M {
    fn displacement(&self, inputs: [f64; 3]) -> f64 {
        (**self).displacement(inputs)
    }
    fn displacements(&self, inputs: &[[f64; 3]], out: &mut [f64]) {
        (**self).displacements(inputs, out)
    }
}

impl<M: DisplacementMap + ?Sized> DisplacementMap for Box<M> {
    fn displacement(&self, inputs: [f64; 3]) -> f64 {
        (**self).displacement(inputs)
    }
    fn displacements(&self, inputs: &[[f64; 3]], out: &mut [f64]) {
        (**self).displacements(inputs, out)
    }
}
