//! The conditioning modules of Appendix B: what is fed to a displacement map
//! for each predicted quantity, and how its output becomes a prediction.
//!
//! With `p[0] = p(t0)`, `p[1] = p(t0 - T)`, ... `p[5] = p(t0 - 5T)`:
//! - position: inputs the first differences `(D1, D2, D3)`;
//!   `p(t0 + T) = p0 + map(D1, D2, D3)`;
//! - velocity: inputs the second differences `(A, B, C)` (pseudo-displacements,
//!   not divided by `T`); `v(t0 + T) = (p0 - p1 + map(A, B, C)) / T`;
//! - acceleration: inputs the third differences `(D, E, F)`;
//!   `a(t0 + T) = (p0 - 2 p1 + p2 + map(D, E, F)) / T^2`.
//!
//! Every input is divided by the normalisation factor `rho` before the map and
//! its output multiplied by it.

use serde::{Deserialize, Serialize};

use super::DisplacementMap;

/// The quantity a module predicts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Position or orientation.
    Position,
    /// Linear or angular velocity.
    Velocity,
    /// Linear or angular acceleration.
    Acceleration,
}

impl Quantity {
    /// The three quantities, in report order.
    pub const ALL: [Quantity; 3] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
    ];

    /// How many of the latest samples the module needs (4, 5 or 6).
    pub fn samples_needed(self) -> usize {
        match self {
            Quantity::Position => 4,
            Quantity::Velocity => 5,
            Quantity::Acceleration => 6,
        }
    }

    /// A short lower-case name (`position`, `velocity`, `acceleration`).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
        }
    }

    /// The latest un-normalised input of the module for the history `p`
    /// (latest first): `p0 - p1`, `p0 - 2 p1 + p2` or
    /// `p0 - 3 p1 + 3 p2 - p3`. The module's other two inputs are the same
    /// of `p[1..]` and `p[2..]`: those of the previous sample.
    #[inline(always)]
    pub fn latest_input(self, p: &[f64]) -> f64 {
        match self {
            Quantity::Position => p[0] - p[1],
            Quantity::Velocity => p[0] - 2.0 * p[1] + p[2],
            Quantity::Acceleration => p[0] - 3.0 * p[1] + 3.0 * p[2] - p[3],
        }
    }

    /// The un-normalised inputs of the module, latest first.
    #[inline(always)]
    pub fn precondition(self, p: &[f64; 6]) -> [f64; 3] {
        [
            self.latest_input(&p[0..]),
            self.latest_input(&p[1..]),
            self.latest_input(&p[2..]),
        ]
    }

    /// The prediction at `t0 + T` from the un-normalised map output `next`.
    #[inline(always)]
    pub fn postcondition(self, p: &[f64; 6], next: f64, period: f64) -> f64 {
        match self {
            Quantity::Position => p[0] + next,
            Quantity::Velocity => (p[0] - p[1] + next) / period,
            Quantity::Acceleration => (p[0] - 2.0 * p[1] + p[2] + next) / (period * period),
        }
    }

    /// The first half of a module: the inputs of the map, preconditioned
    /// and normalised by `rho`.
    #[inline(always)]
    pub fn map_inputs(self, p: &[f64; 6], rho: f64) -> [f64; 3] {
        let [a, b, c] = self.precondition(p);
        [a / rho, b / rho, c / rho]
    }

    /// [`Quantity::map_inputs`] one sample on: `previous` are the inputs of
    /// the history before `p[0]` came in, so only the latest is computed
    /// (the others move down unchanged, the same bits).
    #[inline(always)]
    pub fn shift_map_inputs(self, p: &[f64; 6], rho: f64, previous: [f64; 3]) -> [f64; 3] {
        [self.latest_input(p) / rho, previous[0], previous[1]]
    }

    /// The second half of a module: the map's normalised output `next`
    /// de-normalised by `rho` and postconditioned.
    #[inline(always)]
    pub fn from_map_output(self, p: &[f64; 6], next: f64, rho: f64, period: f64) -> f64 {
        self.postcondition(p, next * rho, period)
    }

    /// One whole module: precondition, normalise by `rho`, map, de-normalise,
    /// postcondition ([`Quantity::map_inputs`], the map,
    /// [`Quantity::from_map_output`]).
    pub fn run(self, p: &[f64; 6], rho: f64, period: f64, map: &impl DisplacementMap) -> f64 {
        let next = map.displacement(self.map_inputs(p, rho));
        self.from_map_output(p, next, rho, period)
    }
}

/// Smallest normalisation factor accepted: below it the network sees only
/// saturated inputs.
pub const RHO_MIN: f64 = 1e-9;
/// Largest normalisation factor accepted: above it every input rounds to 0.
pub const RHO_MAX: f64 = 1e9;

/// Normalisation factors of one degree of freedom, one per quantity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rho {
    /// For the first differences of the position modules.
    pub position: f64,
    /// For the second differences of the velocity modules.
    pub velocity: f64,
    /// For the third differences of the acceleration modules.
    pub acceleration: f64,
}

impl Rho {
    /// The same factor for all three quantities.
    pub fn uniform(rho: f64) -> Self {
        Rho {
            position: rho,
            velocity: rho,
            acceleration: rho,
        }
    }

    /// The factor for `quantity`.
    pub fn get(&self, quantity: Quantity) -> f64 {
        match quantity {
            Quantity::Position => self.position,
            Quantity::Velocity => self.velocity,
            Quantity::Acceleration => self.acceleration,
        }
    }
}

/// Normalisation factors for every degree of freedom of an object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RhoTable(pub Vec<Rho>);

impl RhoTable {
    /// `rho` for every quantity of `dofs` degrees of freedom.
    pub fn uniform(dofs: usize, rho: Rho) -> Self {
        RhoTable(vec![rho; dofs])
    }

    /// Checks that every factor is finite and positive.
    pub fn validate(&self, source: &str) -> crate::Result<()> {
        for (i, r) in self.0.iter().enumerate() {
            for q in Quantity::ALL {
                let v = r.get(q);
                if !(v.is_finite() && (RHO_MIN..=RHO_MAX).contains(&v)) {
                    return Err(crate::Error::invalid(
                        source,
                        format!("rho[{i}].{}", q.name()),
                        format!("{v}: must be between {RHO_MIN:e} and {RHO_MAX:e}"),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::{ExactCubic, PaperCubic};

    fn samples(f: impl Fn(f64) -> f64, t: f64) -> [f64; 6] {
        std::array::from_fn(|k| f(-(k as f64) * t))
    }

    #[test]
    fn exact_cubic_modules_reproduce_a_cubic_path() {
        let t = 0.04;
        let f = |s: f64| 1.0 + 2.0 * s - 3.0 * s * s + 5.0 * s * s * s;
        let p = samples(f, t);
        let pos = Quantity::Position.run(&p, 3.0, t, &ExactCubic);
        assert!((pos - f(t)).abs() < 1e-12);
        // Velocity and acceleration are backward-difference estimates of the
        // derivative over the next period: (p(t0+T) - p(t0)) / T and the
        // second difference ending at t0 + T.
        let vel = Quantity::Velocity.run(&p, 3.0, t, &ExactCubic);
        assert!((vel - (f(t) - f(0.0)) / t).abs() < 1e-9);
        let acc = Quantity::Acceleration.run(&p, 3.0, t, &ExactCubic);
        assert!((acc - (f(t) - 2.0 * f(0.0) + f(-t)) / (t * t)).abs() < 1e-6);
    }

    #[test]
    fn paper_cubic_lags_by_half_a_t2_under_constant_acceleration() {
        let (t, a) = (0.1, 4.0);
        let f = |s: f64| 0.5 + 1.5 * s + 0.5 * a * s * s;
        let p = samples(f, t);
        let pos = Quantity::Position.run(&p, 1.0, t, &PaperCubic);
        assert!((f(t) - pos - a * t * t / 2.0).abs() < 1e-12);
    }
}
