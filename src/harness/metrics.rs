//! Accuracy statistics: RMS and maximum differences per DOF and pooled, in %
//! of the working range.
//!
//! Velocity and acceleration differences are expressed as the displacement
//! they make over one sampling period (multiplied by `T` and `T^2`), in % of
//! the position working range of the DOF: that is what the displacement map
//! actually got wrong, and it keeps constant-rate DOFs (whose velocity range
//! is zero) meaningful.

use serde::Serialize;

use crate::predict::{Dof, Quantity};

/// A position difference `diff` as a share of the working range `range`, in
/// % (absolute): `|diff| / range * 100`, in that order of operations, as
/// every study over chip instances has measured it.
pub fn position_pct(diff: f64, range: f64) -> f64 {
    diff.abs() / range * 100.0
}

/// Running sums for one DOF.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sums {
    n: u64,
    sum_sq: f64,
    max: f64,
}

/// Accumulates differences of one quantity over DOFs and scenarios.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accumulator {
    dofs: Vec<(Dof, Sums)>,
}

impl Accumulator {
    /// Adds one difference `diff_pct` (already in % of range) of `dof`.
    pub fn add(&mut self, dof: Dof, diff_pct: f64) {
        let i = match self.dofs.iter().position(|(d, _)| *d == dof) {
            Some(i) => i,
            None => {
                self.dofs.push((dof, Sums::default()));
                self.dofs.len() - 1
            }
        };
        let s = &mut self.dofs[i].1;
        s.n += 1;
        s.sum_sq += diff_pct * diff_pct;
        s.max = s.max.max(diff_pct.abs());
    }

    /// Merges another accumulator (in a fixed order for reproducibility).
    pub fn merge(&mut self, other: &Accumulator) {
        for (d, s) in &other.dofs {
            match self.dofs.iter_mut().find(|(e, _)| e == d) {
                Some((_, t)) => {
                    t.n += s.n;
                    t.sum_sq += s.sum_sq;
                    t.max = t.max.max(s.max);
                }
                None => self.dofs.push((*d, *s)),
            }
        }
    }

    /// The statistics so far.
    pub fn stats(&self) -> QuantityStats {
        let mut dofs: Vec<(Dof, Sums)> = self.dofs.clone();
        dofs.sort_by_key(|(d, _)| *d);
        let (n, sq, max) = dofs.iter().fold((0, 0.0, 0.0f64), |(n, sq, m), (_, s)| {
            (n + s.n, sq + s.sum_sq, m.max(s.max))
        });
        QuantityStats {
            rms_pct: if n == 0 { 0.0 } else { (sq / n as f64).sqrt() },
            max_pct: max,
            per_dof: dofs
                .iter()
                .map(|(d, s)| DofStats {
                    dof: d.name().to_string(),
                    rms_pct: if s.n == 0 {
                        0.0
                    } else {
                        (s.sum_sq / s.n as f64).sqrt()
                    },
                    max_pct: s.max,
                })
                .collect(),
        }
    }
}

/// RMS and maximum of one DOF.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DofStats {
    /// `x`, `theta`, ...
    pub dof: String,
    /// RMS, % of the working range.
    pub rms_pct: f64,
    /// Largest absolute value, % of the working range.
    pub max_pct: f64,
}

/// RMS and maximum of one quantity, pooled over DOFs and per DOF.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct QuantityStats {
    /// Pooled RMS, % of range.
    pub rms_pct: f64,
    /// Pooled maximum, % of range.
    pub max_pct: f64,
    /// Per DOF.
    pub per_dof: Vec<DofStats>,
}

/// Position, velocity and acceleration statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AccuracyStats {
    /// Positions and orientations.
    pub position: QuantityStats,
    /// Velocities (as displacement over one period).
    pub velocity: QuantityStats,
    /// Accelerations (as displacement over one period).
    pub acceleration: QuantityStats,
}

/// Accumulators for the three quantities.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AccuracyAccumulator {
    /// Per quantity.
    pub quantities: [Accumulator; 3],
}

impl AccuracyAccumulator {
    /// Adds the difference `diff` (in the quantity's own units) of `dof`
    /// with position working range `range` and period `period`.
    pub fn add(&mut self, q: Quantity, dof: Dof, diff: f64, range: f64, period: f64) {
        let scale = match q {
            Quantity::Position => 1.0,
            Quantity::Velocity => period,
            Quantity::Acceleration => period * period,
        };
        let i = Quantity::ALL.iter().position(|&x| x == q).unwrap_or(0);
        self.quantities[i].add(dof, 100.0 * diff * scale / range);
    }

    /// Merges another.
    pub fn merge(&mut self, other: &AccuracyAccumulator) {
        for (a, b) in self.quantities.iter_mut().zip(&other.quantities) {
            a.merge(b);
        }
    }

    /// The statistics.
    pub fn stats(&self) -> AccuracyStats {
        AccuracyStats {
            position: self.quantities[0].stats(),
            velocity: self.quantities[1].stats(),
            acceleration: self.quantities[2].stats(),
        }
    }
}
