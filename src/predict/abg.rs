//! The alpha-beta-gamma tracker in its g-h-k form, one per DOF, with the
//! critically damped gains of one parameter `theta`, exactly as
//! `filterpy.gh.GHKFilter` and `filterpy.common.critical_damping_parameters`
//! define them (the fixtures in `tests/data/classical/` record the version
//! they were checked against):
//!
//! ```text
//! g = 1 - theta^3,  h = 1.5 (1 - theta^2) (1 - theta),  k = 0.5 (1 - theta)^3
//!
//! predict:  ddx_p = ddx
//!           dx_p  = dx + ddx T
//!           x_p   = x + dx T + 0.5 ddx T^2
//! update:   y     = z - x_p
//!           ddx   = ddx_p + 2 k y / T^2
//!           dx    = dx_p + h y / T
//!           x     = x_p + g y
//! ```
//!
//! The state of each DOF starts from the first three samples of a segment
//! (`x = z2`, `dx = (z2 - z1)/T`, `ddx = (z2 - 2 z1 + z0)/T^2`) and is updated
//! with every later sample; the prediction `K` periods ahead is the
//! predict step with `K T`. It predicts from the sixth sample of a segment
//! on, like the paper's window. Angles are filtered on their unwrapped branch,
//! with a `theta` of their own when one is given
//! ([`AlphaBetaGamma::with_angle_theta`]).

use super::{DofSet, Prediction, WINDOW_LEN, Window};
use crate::{Error, Result};

/// The critically damped g-h-k gains of `theta` (0 <= theta <= 1), as
/// `filterpy.common.critical_damping_parameters(theta, order=3)`.
pub fn critical_damping_gains(theta: f64) -> Result<(f64, f64, f64)> {
    if !(0.0..=1.0).contains(&theta) {
        return Err(Error::invalid(
            "abg",
            "theta",
            format!("{theta}: must be between 0 and 1"),
        ));
    }
    Ok((
        1.0 - theta.powf(3.0),
        1.5 * (1.0 - theta.powf(2.0)) * (1.0 - theta),
        0.5 * (1.0 - theta).powf(3.0),
    ))
}

/// The state of one g-h-k filter: position, velocity, acceleration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GhkState {
    /// Position estimate.
    pub x: f64,
    /// Velocity estimate, per second.
    pub dx: f64,
    /// Acceleration estimate, per second squared.
    pub ddx: f64,
}

impl GhkState {
    /// The state three samples give (`z0` oldest, `z2` latest).
    pub fn from_three(z0: f64, z1: f64, z2: f64, period: f64) -> Self {
        GhkState {
            x: z2,
            dx: (z2 - z1) / period,
            ddx: (z2 - 2.0 * z1 + z0) / (period * period),
        }
    }

    /// The predicted state `dt` seconds ahead (filterpy's prediction step).
    pub fn predicted(&self, dt: f64) -> GhkState {
        let dt_sqr = dt * dt;
        GhkState {
            ddx: self.ddx,
            dx: self.dx + self.ddx * dt,
            x: self.x + self.dx * dt + 0.5 * self.ddx * dt_sqr,
        }
    }

    /// One `GHKFilter.update(z)` with gains `(g, h, k)` and period `dt`.
    pub fn update(&mut self, z: f64, (g, h, k): (f64, f64, f64), dt: f64) {
        let dt_sqr = dt * dt;
        let p = self.predicted(dt);
        let y = z - p.x;
        self.ddx = p.ddx + 2.0 * k * y / dt_sqr;
        self.dx = p.dx + h * y / dt;
        self.x = p.x + g * y;
    }
}

/// The g-h-k tracker of every DOF, fed one sample at a time.
#[derive(Clone, Debug)]
pub struct AlphaBetaGamma {
    theta: f64,
    gains: (f64, f64, f64),
    /// The gains of each DOF: `gains`, or an angle's own
    /// ([`AlphaBetaGamma::with_angle_theta`]).
    dof_gains: [(f64, f64, f64); 6],
    angle_theta: f64,
    period: f64,
    horizon: usize,
    window: Window,
    seen: usize,
    state: [GhkState; 6],
}

impl AlphaBetaGamma {
    /// A critically damped tracker of `theta` for `dofs` at `period` seconds,
    /// predicting `horizon` periods ahead.
    pub fn new(theta: f64, dofs: DofSet, period: f64, horizon: usize) -> Result<Self> {
        let gains = critical_damping_gains(theta)?;
        check_period_horizon("abg", period, horizon)?;
        Ok(AlphaBetaGamma {
            theta,
            gains,
            dof_gains: [gains; 6],
            angle_theta: theta,
            period,
            horizon,
            window: Window::with_dofs(dofs),
            seen: 0,
            state: [GhkState::default(); 6],
        })
    }

    /// The same tracker with `theta` for its angle DOFs (the linear ones
    /// keep theirs): each DOF is filtered on its own, in its own unit.
    pub fn with_angle_theta(mut self, theta: f64) -> Result<Self> {
        let gains = critical_damping_gains(theta)?;
        for i in self.window.dofs().angles() {
            self.dof_gains[i] = gains;
        }
        self.angle_theta = theta;
        Ok(self)
    }

    /// The damping parameter (of the linear DOFs).
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// The damping parameter of the angle DOFs.
    pub fn angle_theta(&self) -> f64 {
        self.angle_theta
    }

    /// The gains `(g, h, k)`.
    pub fn gains(&self) -> (f64, f64, f64) {
        self.gains
    }

    /// The state of DOF `i` after the latest sample (unwrapped branch).
    pub fn state(&self, i: usize) -> GhkState {
        self.state[i]
    }

    /// How many periods ahead it predicts.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// Forgets every sample and state.
    pub fn restart(&mut self) {
        self.window.clear();
        self.seen = 0;
    }

    /// Pushes one sample; returns the prediction from the sixth sample of the
    /// segment on.
    pub fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        self.window.push(values)?;
        self.seen += 1;
        let n = self.window.dofs().len();
        for i in 0..n {
            let h = self.window.history(i);
            if self.seen == 3 {
                self.state[i] = GhkState::from_three(h[2], h[1], h[0], self.period);
            } else if self.seen > 3 {
                self.state[i].update(h[0], self.dof_gains[i], self.period);
            }
        }
        if self.seen < WINDOW_LEN {
            return Ok(None);
        }
        let dt = self.horizon as f64 * self.period;
        let mut out = Prediction::new(n);
        for i in 0..n {
            let p = self.state[i].predicted(dt);
            out.position[i] = p.x + self.window.branch_offset(i);
            out.velocity[i] = p.dx;
            out.acceleration[i] = p.ddx;
        }
        Ok(Some(out))
    }
}

pub(crate) fn check_period_horizon(what: &str, period: f64, horizon: usize) -> Result<()> {
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::invalid(
            what,
            "period",
            format!("{period} s is not a positive sampling period"),
        ));
    }
    if horizon == 0 {
        return Err(Error::invalid(
            what,
            "horizon",
            "0 periods: must be at least 1",
        ));
    }
    Ok(())
}
