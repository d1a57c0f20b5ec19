//! The six latest samples of every degree of freedom (DOF), latest first,
//! with angles unwrapped across +-180 degrees so that differences stay small.

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// How many samples a window holds: enough for the acceleration module.
pub const WINDOW_LEN: usize = 6;

/// A degree of freedom of the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Position along X.
    X,
    /// Position along Y.
    Y,
    /// Position along Z.
    Z,
    /// Rotation about Z (planar) or the first Euler angle (spatial), degrees.
    Theta,
    /// Second Euler angle, degrees.
    Phi,
    /// Third Euler angle, degrees.
    Psi,
}

impl Dof {
    /// The column name used in CSV files (`x`, `theta`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Dof::X => "x",
            Dof::Y => "y",
            Dof::Z => "z",
            Dof::Theta => "theta",
            Dof::Phi => "phi",
            Dof::Psi => "psi",
        }
    }

    /// Whether this DOF is an angle in degrees (unwrapped across +-180).
    pub fn is_angle(self) -> bool {
        matches!(self, Dof::Theta | Dof::Phi | Dof::Psi)
    }
}

/// Planar (x, y, theta: 9 modules) or spatial (6 DOF: 18 modules) object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectKind {
    /// x, y and the rotation theta about Z.
    Planar,
    /// x, y, z and the three angles theta, phi, psi.
    Spatial,
}

impl ObjectKind {
    /// The DOFs of the object, in column order.
    pub fn dofs(self) -> &'static [Dof] {
        match self {
            ObjectKind::Planar => &[Dof::X, Dof::Y, Dof::Theta],
            ObjectKind::Spatial => &[Dof::X, Dof::Y, Dof::Z, Dof::Theta, Dof::Phi, Dof::Psi],
        }
    }

    /// The number of conditioning modules (3 per DOF).
    pub fn modules(self) -> usize {
        3 * self.dofs().len()
    }

    /// The kind whose columns are exactly `names` (in order), if any.
    pub fn from_columns(names: &[&str]) -> Option<Self> {
        [ObjectKind::Planar, ObjectKind::Spatial]
            .into_iter()
            .find(|k| k.dofs().iter().map(|d| d.name()).eq(names.iter().copied()))
    }

    /// `planar` or `spatial`.
    pub fn name(self) -> &'static str {
        match self {
            ObjectKind::Planar => "planar",
            ObjectKind::Spatial => "spatial",
        }
    }
}

/// The latest samples of every DOF of one object, latest first.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    kind: ObjectKind,
    /// `history[dof][k]` = sample `k` periods ago, angles unwrapped.
    history: [[f64; WINDOW_LEN]; 6],
    /// Raw minus unwrapped value of the latest sample of each DOF (a multiple
    /// of 360 for angles, 0 otherwise), so predictions can be given on the
    /// input's own branch.
    branch: [f64; 6],
    filled: usize,
}

impl Window {
    /// An empty window for `kind`.
    pub fn new(kind: ObjectKind) -> Self {
        Window {
            kind,
            history: [[0.0; WINDOW_LEN]; 6],
            branch: [0.0; 6],
            filled: 0,
        }
    }

    /// The kind of object.
    pub fn kind(&self) -> ObjectKind {
        self.kind
    }

    /// Pushes one sample of every DOF (in [`ObjectKind::dofs`] order).
    ///
    /// Angles are unwrapped: the new angle is moved by a multiple of 360
    /// degrees to the branch closest to the previous one.
    pub fn push(&mut self, values: &[f64]) -> Result<()> {
        let dofs = self.kind.dofs();
        if values.len() != dofs.len() {
            return Err(Error::invalid(
                "sample",
                "values",
                format!(
                    "{} values given, a {} object has {}",
                    values.len(),
                    self.kind.name(),
                    dofs.len()
                ),
            ));
        }
        for (i, (&dof, &raw)) in dofs.iter().zip(values).enumerate() {
            if !raw.is_finite() {
                return Err(Error::invalid(
                    "sample",
                    dof.name(),
                    format!("{raw} is not a finite number"),
                ));
            }
            let h = &mut self.history[i];
            h.copy_within(0..WINDOW_LEN - 1, 1);
            let value = if dof.is_angle() && self.filled > 0 {
                let previous = h[1];
                previous + wrap_degrees(raw - previous)
            } else {
                raw
            };
            h[0] = value;
            self.branch[i] = raw - value;
        }
        self.filled = (self.filled + 1).min(WINDOW_LEN);
        Ok(())
    }

    /// Pushes a predicted sample already on the unwrapped branch (used to
    /// iterate predictions several periods ahead).
    pub(crate) fn push_unwrapped(&mut self, values: &[f64]) {
        for (i, &v) in values.iter().enumerate().take(self.kind.dofs().len()) {
            let h = &mut self.history[i];
            h.copy_within(0..WINDOW_LEN - 1, 1);
            h[0] = v;
        }
        self.filled = (self.filled + 1).min(WINDOW_LEN);
    }

    /// Whether six samples are in, so that every module can run.
    pub fn is_full(&self) -> bool {
        self.filled == WINDOW_LEN
    }

    /// How many samples are in (at most six).
    pub fn len(&self) -> usize {
        self.filled
    }

    /// Whether no sample is in yet.
    pub fn is_empty(&self) -> bool {
        self.filled == 0
    }

    /// The unwrapped history of DOF `index`, latest first.
    pub fn history(&self, index: usize) -> &[f64; WINDOW_LEN] {
        &self.history[index]
    }

    /// Raw minus unwrapped latest value of DOF `index`.
    pub fn branch_offset(&self, index: usize) -> f64 {
        self.branch[index]
    }
}

/// `x` moved by a multiple of 360 into `[-180, 180)`.
pub fn wrap_degrees(x: f64) -> f64 {
    x - 360.0 * ((x + 180.0) / 360.0).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_are_unwrapped_across_180() {
        let mut w = Window::new(ObjectKind::Planar);
        for theta in [170.0, 178.0, -174.0, -166.0] {
            w.push(&[0.0, 0.0, theta]).unwrap();
        }
        assert_eq!(&w.history(2)[..4], &[194.0, 186.0, 178.0, 170.0]);
        assert_eq!(w.branch_offset(2), -360.0);
    }

    #[test]
    fn nan_is_refused_with_its_column() {
        let mut w = Window::new(ObjectKind::Planar);
        let e = w.push(&[0.0, f64::NAN, 0.0]).unwrap_err().to_string();
        assert!(e.contains('y') && e.contains("NaN"), "{e}");
    }
}
