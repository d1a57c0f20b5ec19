//! The float predictor: every conditioning module of an object, for one
//! sampling instant, with any displacement map; and a streaming wrapper that
//! takes one sample at a time.

use super::{DisplacementMap, Quantity, RhoTable, Window};
use crate::{Error, Result};

/// Position, velocity and acceleration of every DOF at `t0 + T` (or
/// `t0 + K T` when iterated), in [`super::ObjectKind::dofs`] order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prediction {
    /// Number of DOFs in use (3 or 6).
    pub dofs: usize,
    /// Positions and orientations (angles on the branch of the latest input).
    pub position: [f64; 6],
    /// Velocities, per second.
    pub velocity: [f64; 6],
    /// Accelerations, per second squared.
    pub acceleration: [f64; 6],
}

impl Prediction {
    /// An empty prediction for `dofs` DOFs.
    pub fn new(dofs: usize) -> Self {
        Prediction {
            dofs,
            ..Default::default()
        }
    }

    /// The predicted values of `quantity`, one per DOF.
    pub fn get(&self, quantity: Quantity) -> &[f64] {
        let all = match quantity {
            Quantity::Position => &self.position,
            Quantity::Velocity => &self.velocity,
            Quantity::Acceleration => &self.acceleration,
        };
        &all[..self.dofs]
    }

    /// Mutable access to the values of `quantity`.
    pub fn get_mut(&mut self, quantity: Quantity) -> &mut [f64] {
        let all = match quantity {
            Quantity::Position => &mut self.position,
            Quantity::Velocity => &mut self.velocity,
            Quantity::Acceleration => &mut self.acceleration,
        };
        &mut all[..self.dofs]
    }
}

/// The predictor of the paper in `f64`, with any displacement map.
#[derive(Clone, Debug)]
pub struct FloatPredictor<M> {
    map: M,
    rho: RhoTable,
    period: f64,
}

impl<M: DisplacementMap> FloatPredictor<M> {
    /// A predictor with normalisation factors `rho` (one entry per DOF) and
    /// sampling period `period` seconds.
    pub fn new(map: M, rho: RhoTable, period: f64) -> Result<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid(
                "predictor",
                "period",
                format!("{period} s is not a positive sampling period"),
            ));
        }
        rho.validate("predictor")?;
        Ok(FloatPredictor { map, rho, period })
    }

    /// The displacement map.
    pub fn map(&self) -> &M {
        &self.map
    }

    /// The normalisation factors.
    pub fn rho(&self) -> &RhoTable {
        &self.rho
    }

    /// The sampling period in seconds.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Runs every module on a full window; positions are given on the
    /// unwrapped branch of the window.
    fn predict_unwrapped(&self, window: &Window, out: &mut Prediction) -> Result<()> {
        let dofs = window.dofs().len();
        if !window.is_full() {
            return Err(Error::invalid(
                "window",
                "samples",
                format!("{} samples in, 6 needed", window.len()),
            ));
        }
        if self.rho.0.len() < dofs {
            return Err(Error::invalid(
                "predictor",
                "rho",
                format!("{} entries for {dofs} DOFs", self.rho.0.len()),
            ));
        }
        out.dofs = dofs;
        // Every module of the instant, as `Quantity::run` computes it, with
        // the map evaluated for all of them at once (side by side where
        // the map can): precondition and normalise, map, de-normalise and
        // postcondition.
        let mut inputs = [[0.0; 3]; 18];
        let mut next = [0.0; 18];
        for i in 0..dofs {
            let p = window.history(i);
            let rho = &self.rho.0[i];
            for (k, q) in Quantity::ALL.into_iter().enumerate() {
                let r = rho.get(q);
                let [a, b, c] = q.precondition(p);
                inputs[3 * i + k] = [a / r, b / r, c / r];
            }
        }
        self.map
            .displacements(&inputs[..3 * dofs], &mut next[..3 * dofs]);
        for i in 0..dofs {
            let p = window.history(i);
            let rho = &self.rho.0[i];
            for (k, q) in Quantity::ALL.into_iter().enumerate() {
                let r = rho.get(q);
                out.get_mut(q)[i] = q.postcondition(p, next[3 * i + k] * r, self.period);
            }
        }
        Ok(())
    }

    /// One sampling instant: the prediction at `t0 + T`.
    pub fn predict(&self, window: &Window, out: &mut Prediction) -> Result<()> {
        self.predict_ahead(window, 1, out)
    }

    /// The prediction `horizon` periods ahead, by feeding each predicted
    /// position back as if it had been measured (Section V).
    pub fn predict_ahead(
        &self,
        window: &Window,
        horizon: usize,
        out: &mut Prediction,
    ) -> Result<()> {
        if horizon == 0 {
            return Err(Error::invalid(
                "predictor",
                "horizon",
                "0 periods: must be at least 1",
            ));
        }
        self.predict_unwrapped(window, out)?;
        if horizon > 1 {
            let mut w = window.clone();
            for _ in 1..horizon {
                w.push_unwrapped(&out.position[..out.dofs]);
                self.predict_unwrapped(&w, out)?;
            }
        }
        for i in 0..out.dofs {
            out.position[i] += window.branch_offset(i);
        }
        Ok(())
    }
}

/// A predictor fed one sample at a time: it predicts once six samples are in.
#[derive(Clone, Debug)]
pub struct StreamingPredictor<M> {
    predictor: FloatPredictor<M>,
    window: Window,
    horizon: usize,
}

impl<M: DisplacementMap> StreamingPredictor<M> {
    /// A streaming predictor for `kind`, predicting `horizon` periods ahead.
    pub fn new(predictor: FloatPredictor<M>, kind: super::ObjectKind, horizon: usize) -> Self {
        Self::with_dofs(predictor, kind.into(), horizon)
    }

    /// A streaming predictor for the DOFs of `dofs` (`x,y,z`, ...),
    /// predicting `horizon` periods ahead.
    pub fn with_dofs(predictor: FloatPredictor<M>, dofs: super::DofSet, horizon: usize) -> Self {
        StreamingPredictor {
            predictor,
            window: Window::with_dofs(dofs),
            horizon,
        }
    }

    /// Forgets every sample: the window refills from the next one.
    pub fn restart(&mut self) {
        self.window.clear();
    }

    /// How many periods ahead it predicts.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The float predictor it runs.
    pub fn predictor(&self) -> &FloatPredictor<M> {
        &self.predictor
    }

    /// Pushes one sample; returns the prediction once the window is full.
    pub fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        self.window.push(values)?;
        if !self.window.is_full() {
            return Ok(None);
        }
        let mut out = Prediction::new(values.len());
        self.predictor
            .predict_ahead(&self.window, self.horizon, &mut out)?;
        Ok(Some(out))
    }

    /// The window as it stands.
    pub fn window(&self) -> &Window {
        &self.window
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::{ExactCubic, ObjectKind, Rho};

    #[test]
    fn iterating_the_exact_cubic_extrapolates_a_cubic() {
        let t = 0.1;
        let f = |s: f64| 2.0 - s + 0.5 * s * s * s;
        let p =
            FloatPredictor::new(ExactCubic, RhoTable::uniform(3, Rho::uniform(10.0)), t).unwrap();
        let mut s = StreamingPredictor::new(p, ObjectKind::Planar, 3);
        let mut last = None;
        for k in 0..6 {
            let v = f(k as f64 * t);
            last = s.push(&[v, v, v]).unwrap();
        }
        let pred = last.unwrap();
        assert!((pred.position[0] - f(8.0 * t)).abs() < 1e-12);
    }
}
