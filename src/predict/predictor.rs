//! The float predictor: every conditioning module of an object, for one
//! sampling instant, with any displacement map; and a streaming wrapper that
//! takes one sample at a time.

use super::{DisplacementMap, Quantity, RhoTable, Window};
use crate::{Error, Result};

/// Position, velocity and acceleration of every DOF at `t0 + T` (or
/// `t0 + K T` when iterated), in [`super::ObjectKind::dofs`] order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prediction {
    /// Number of DOFs in use (1 to 6).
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

    /// Checks that every module of `window` can run: the window is full
    /// and there is a factor for every DOF.
    fn check(&self, window: &Window) -> Result<()> {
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
        self.predict_conditioned(window, &mut [[[0.0; 3]; 3]; 6], false, horizon, out)
    }

    /// [`FloatPredictor::predict_ahead`] with the map inputs of `window`'s
    /// modules kept in `inputs` (`[dof][quantity]`, normalised) for the
    /// next call: `shift`: `inputs` holds those of the window one sample
    /// earlier (the window was full then and one sample came in since), so
    /// only each module's latest input is computed. The same bits either way.
    fn predict_conditioned(
        &self,
        window: &Window,
        inputs: &mut Inputs,
        shift: bool,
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
        self.check(window)?;
        // A fixed count lets every loop unroll and the divisions pair up; a
        // set runs its own modules only (they are independent of each
        // other: no padded column, see [`super::window`]).
        match window.dofs().len() {
            1 => self.ahead::<1>(window, inputs, shift, horizon, out),
            2 => self.ahead::<2>(window, inputs, shift, horizon, out),
            3 => self.ahead::<3>(window, inputs, shift, horizon, out),
            4 => self.ahead::<4>(window, inputs, shift, horizon, out),
            5 => self.ahead::<5>(window, inputs, shift, horizon, out),
            _ => self.ahead::<6>(window, inputs, shift, horizon, out),
        }
        Ok(())
    }

    /// [`FloatPredictor::predict_conditioned`] for `N` DOFs.
    #[inline(always)]
    fn ahead<const N: usize>(
        &self,
        window: &Window,
        inputs: &mut Inputs,
        shift: bool,
        horizon: usize,
        out: &mut Prediction,
    ) {
        out.dofs = N;
        self.condition::<N>(window, inputs, shift);
        self.modules::<N>(window, inputs, out);
        if horizon > 1 {
            let mut w = window.clone();
            let mut x = *inputs;
            for _ in 1..horizon {
                w.push_unwrapped(&out.position[..N]);
                self.condition::<N>(&w, &mut x, true);
                self.modules::<N>(&w, &x, out);
            }
        }
        for i in 0..N {
            out.position[i] += window.branch_offset(i);
        }
    }

    /// The first half of every module of `window` ([`Quantity::map_inputs`],
    /// or [`Quantity::shift_map_inputs`] when `shift`) into `inputs`.
    #[inline(always)]
    fn condition<const N: usize>(&self, window: &Window, inputs: &mut Inputs, shift: bool) {
        let rho: &[super::Rho; N] = self.rho.0[..N].try_into().expect("N factors");
        for (i, x) in inputs[..N].iter_mut().enumerate() {
            let p = window.history(i);
            for (k, q) in Q.into_iter().enumerate() {
                x[k] = if shift {
                    q.shift_map_inputs(p, rho[i].get(q), x[k])
                } else {
                    q.map_inputs(p, rho[i].get(q))
                };
            }
        }
    }

    /// The map over every module's `inputs` at once (side by side where
    /// the map can), then the second half of every module
    /// ([`Quantity::from_map_output`]): with [`FloatPredictor::condition`],
    /// [`Quantity::run`] of each module. Positions on the unwrapped branch.
    #[inline(always)]
    fn modules<const N: usize>(&self, window: &Window, inputs: &Inputs, out: &mut Prediction) {
        let rho: &[super::Rho; N] = self.rho.0[..N].try_into().expect("N factors");
        let mut next = [[0.0; 3]; N];
        self.map
            .displacements(inputs[..N].as_flattened(), next.as_flattened_mut());
        for (i, y) in next.iter().enumerate() {
            let p = window.history(i);
            out.position[i] = Q[0].from_map_output(p, y[0], rho[i].position, self.period);
            out.velocity[i] = Q[1].from_map_output(p, y[1], rho[i].velocity, self.period);
            out.acceleration[i] = Q[2].from_map_output(p, y[2], rho[i].acceleration, self.period);
        }
    }
}

/// The normalised map inputs of every module of a window, `[dof][quantity]`.
type Inputs = [[[f64; 3]; 3]; 6];

/// The quantities, in module order.
const Q: [Quantity; 3] = Quantity::ALL;

/// A predictor fed one sample at a time: it predicts once six samples are
/// in. It keeps the map inputs of its modules from one sample to the next,
/// so that each sample computes only the newest input of each module.
#[derive(Clone, Debug)]
pub struct StreamingPredictor<M> {
    predictor: FloatPredictor<M>,
    window: Window,
    horizon: usize,
    /// The normalised map inputs of the latest prediction's window.
    inputs: Inputs,
    /// Whether `inputs` are those of the window one sample ago (it was
    /// full and predicted from, and no restart since).
    primed: bool,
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
            inputs: [[[0.0; 3]; 3]; 6],
            primed: false,
        }
    }

    /// Forgets every sample: the window refills from the next one.
    pub fn restart(&mut self) {
        self.window.clear();
        self.primed = false;
    }

    /// How many periods ahead it predicts.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The float predictor it runs.
    pub fn predictor(&self) -> &FloatPredictor<M> {
        &self.predictor
    }

    /// Pushes one sample; returns the prediction once the window is full
    /// ([`StreamingPredictor::push_into`] into a new [`Prediction`]).
    pub fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        let mut out = Prediction::new(values.len());
        Ok(self.push_into(values, &mut out)?.then_some(out))
    }

    /// Pushes one sample; once the window is full, writes the prediction
    /// into `out` and returns `true` (`false`, `out` untouched, before).
    #[inline]
    pub fn push_into(&mut self, values: &[f64], out: &mut Prediction) -> Result<bool> {
        let shift = std::mem::replace(&mut self.primed, false);
        self.window.push(values)?;
        if !self.window.is_full() {
            return Ok(false);
        }
        self.predictor.predict_conditioned(
            &self.window,
            &mut self.inputs,
            shift,
            self.horizon,
            out,
        )?;
        self.primed = true;
        Ok(true)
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
