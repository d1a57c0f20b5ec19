//! The f64 reference implementation: the predictor of [`crate::predict`]
//! with the trained network (or a cubic map), exact by definition. Every chip
//! model is measured against it, as RustFFT measures every algorithm
//! against its plain DFT.

use super::cost::{Counters, StepCost};
use super::implementation::{Implementation, ImplementationInfo, ImplementationKind, Tolerance};
use crate::Result;
use crate::predict::{DisplacementMap, FloatPredictor, Prediction, Window};

/// The float predictor as an [`Implementation`]: no modelled cost, no counters.
pub struct FloatReference<M> {
    predictor: FloatPredictor<M>,
    info: ImplementationInfo,
    counters: Counters,
}

impl<M: DisplacementMap> FloatReference<M> {
    /// The reference named `name` (`float reference (network)`).
    pub fn new(name: &str, predictor: FloatPredictor<M>) -> Self {
        FloatReference {
            predictor,
            info: ImplementationInfo {
                name: name.to_string(),
                chip_file: None,
                kind: ImplementationKind::REFERENCE,
                parts: 0,
                precision: "f64".into(),
                tolerance: Tolerance::EXACT,
                notes: vec![],
            },
            counters: Counters::default(),
        }
    }
}

impl<M: DisplacementMap + Send> Implementation for FloatReference<M> {
    fn info(&self) -> &ImplementationInfo {
        &self.info
    }

    fn predict(&mut self, window: &Window, out: &mut Prediction) -> Result<StepCost> {
        self.predictor.predict(window, out)?;
        Ok(StepCost::default())
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset_counters(&mut self) {}
}
