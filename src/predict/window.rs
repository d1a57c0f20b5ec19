//! The six latest samples of every degree of freedom (DOF), latest first,
//! with angles unwrapped across +-180 degrees so that differences stay small;
//! and the sets of DOFs a measurement file may hold ([`DofSet`]: any one to
//! six distinct DOFs, in any order).
//!
//! The chips run a fixed module layout: 3 DOFs (planar, 9 modules) or 6
//! (spatial, 18 modules). A set of another size runs on the smallest layout
//! that holds it ([`DofSet::layout`]): the window's columns past the set's
//! own hold a constant zero (a DOF that never moves: every module input
//! there is zero), which a chip computes and nobody reads. That padding is
//! never reported, scored or written: scores, predictions and pages go over
//! the set's own DOFs. The host's f64 predictors run the set's own modules
//! only (their modules are independent of each other, so a padded column
//! would change none of the others' numbers).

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

    /// Every DOF, in the spatial column order.
    pub const ALL: [Dof; 6] = [Dof::X, Dof::Y, Dof::Z, Dof::Theta, Dof::Phi, Dof::Psi];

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

/// The named DOFs an input holds, in column order: any one to six distinct
/// DOFs (`x,y,theta` planar, `x,y,z,theta,phi,psi` spatial, `x,y,z` a point
/// in space, `x,y` a point in a plane, `theta` an orientation alone...).
///
/// Only the angle DOFs (`theta`, `phi`, `psi`) are unwrapped; the linear ones
/// are taken as measured. A set runs on the module layout of the smallest
/// object kind that holds it ([`DofSet::layout`]): up to three DOFs on the
/// planar layout (9 modules), four to six on the spatial one (18 modules),
/// the columns past the set's own padded with zeros (see the module doc).
#[derive(Clone, Copy, Debug, Eq, Serialize, Deserialize)]
#[serde(try_from = "Vec<Dof>", into = "Vec<Dof>")]
pub struct DofSet {
    dofs: [Dof; 6],
    len: u8,
}

impl DofSet {
    /// The planar set `x,y,theta`.
    pub const PLANAR: DofSet = DofSet {
        dofs: [Dof::X, Dof::Y, Dof::Theta, Dof::X, Dof::X, Dof::X],
        len: 3,
    };
    /// The spatial set `x,y,z,theta,phi,psi`.
    pub const SPATIAL: DofSet = DofSet {
        dofs: Dof::ALL,
        len: 6,
    };
    /// A tracked point without orientation, `x,y,z`.
    pub const POINT: DofSet = DofSet {
        dofs: [Dof::X, Dof::Y, Dof::Z, Dof::X, Dof::X, Dof::X],
        len: 3,
    };
    /// The sets a measurement file may name in its header, in that order.
    pub const NAMED: [DofSet; 3] = [DofSet::PLANAR, DofSet::SPATIAL, DofSet::POINT];

    /// The DOFs in `dofs`, in that order: one to six distinct ones.
    pub fn new(dofs: &[Dof]) -> Result<Self> {
        let names = || dofs.iter().map(|d| d.name()).collect::<Vec<_>>().join(",");
        for (i, d) in dofs.iter().enumerate() {
            if dofs[..i].contains(d) {
                return Err(Error::invalid(
                    "dofs",
                    names(),
                    format!("{} appears twice", d.name()),
                ));
            }
        }
        if dofs.is_empty() {
            return Err(Error::invalid(
                "dofs",
                names(),
                "no DOF: name at least one of x, y, z, theta, phi, psi",
            ));
        }
        let mut all = [Dof::X; 6];
        all[..dofs.len()].copy_from_slice(dofs);
        Ok(DofSet {
            dofs: all,
            len: dofs.len() as u8,
        })
    }

    /// The set whose column names are `names` (`x`, `theta`, ...), in order.
    pub fn from_columns(names: &[&str]) -> Result<Self> {
        let mut dofs = Vec::with_capacity(names.len());
        for n in names {
            let d = Dof::ALL
                .into_iter()
                .find(|d| d.name() == *n)
                .ok_or_else(|| {
                    Error::invalid(
                        "dofs",
                        names.join(","),
                        format!(
                            "unknown column {n:?}: the DOF columns are x, y, z, theta, phi, psi"
                        ),
                    )
                })?;
            dofs.push(d);
        }
        DofSet::new(&dofs)
    }

    /// The DOFs, in column order.
    pub fn as_slice(&self) -> &[Dof] {
        &self.dofs[..self.len as usize]
    }

    /// How many DOFs (1 to 6).
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Always false: a set holds at least one DOF.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The object kind whose module layout runs this set: the smallest that
    /// holds it, planar for up to three DOFs, spatial for four to six (the
    /// columns past the set's own padded with zeros, see the module doc).
    pub fn layout(&self) -> ObjectKind {
        if self.len() <= 3 {
            ObjectKind::Planar
        } else {
            ObjectKind::Spatial
        }
    }

    /// Whether the set runs on its layout with padded columns (it has
    /// neither three nor six DOFs).
    pub fn is_padded(&self) -> bool {
        self.len() != self.layout().dofs().len()
    }

    /// What the DOFs describe, whatever their order: `planar` (x, y,
    /// theta), `spatial` (all six), `orientation only` (angles alone),
    /// `point in a plane` (positions without z: x, y, or one of them),
    /// `point in space` (positions with z), and for any other mixture of
    /// positions and angles `partial pose`.
    pub fn object(&self) -> &'static str {
        let has = |d: Dof| self.as_slice().contains(&d);
        let angles = self.angles().count();
        let linear = self.len() - angles;
        if self.len() == 6 {
            "spatial"
        } else if self.len() == 3 && has(Dof::X) && has(Dof::Y) && has(Dof::Theta) {
            "planar"
        } else if linear == 0 {
            "orientation only"
        } else if angles == 0 && has(Dof::Z) {
            "point in space"
        } else if angles == 0 {
            "point in a plane"
        } else {
            "partial pose"
        }
    }

    /// The object kind with exactly these DOFs in this order, if any.
    pub fn kind(&self) -> Option<ObjectKind> {
        [ObjectKind::Planar, ObjectKind::Spatial]
            .into_iter()
            .find(|k| k.dofs() == self.as_slice())
    }

    /// Column names joined by commas (`x,y,z`).
    pub fn name(&self) -> String {
        self.as_slice()
            .iter()
            .map(|d| d.name())
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Indices of the linear DOFs (positions, in the input's length unit).
    pub fn linear(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| !self.dofs[i].is_angle())
    }

    /// Indices of the angle DOFs (degrees).
    pub fn angles(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.dofs[i].is_angle())
    }
}

impl PartialEq for DofSet {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl std::hash::Hash for DofSet {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.as_slice().hash(state);
    }
}

impl From<ObjectKind> for DofSet {
    fn from(kind: ObjectKind) -> Self {
        DofSet::new(kind.dofs()).expect("an object kind has distinct DOFs")
    }
}

impl TryFrom<Vec<Dof>> for DofSet {
    type Error = Error;
    fn try_from(dofs: Vec<Dof>) -> Result<Self> {
        DofSet::new(&dofs)
    }
}

impl From<DofSet> for Vec<Dof> {
    fn from(set: DofSet) -> Self {
        set.as_slice().to_vec()
    }
}

impl std::fmt::Display for DofSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

/// The latest samples of every DOF of one object, latest first.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    dofs: DofSet,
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
        Window::with_dofs(kind.into())
    }

    /// An empty window for the DOFs of `dofs`.
    pub fn with_dofs(dofs: DofSet) -> Self {
        Window {
            dofs,
            history: [[0.0; WINDOW_LEN]; 6],
            branch: [0.0; 6],
            filled: 0,
        }
    }

    /// The object kind whose module layout runs this window
    /// ([`DofSet::layout`]: planar for three DOFs, spatial for six).
    pub fn kind(&self) -> ObjectKind {
        self.dofs.layout()
    }

    /// The DOFs of the window, in column order.
    pub fn dofs(&self) -> DofSet {
        self.dofs
    }

    /// Forgets every sample (a new segment of measurements begins).
    pub fn clear(&mut self) {
        self.filled = 0;
        self.branch = [0.0; 6];
    }

    /// Pushes one sample of every DOF (in [`Window::dofs`] order).
    ///
    /// Angles are unwrapped: the new angle is moved by a multiple of 360
    /// degrees to the branch closest to the previous one.
    pub fn push(&mut self, values: &[f64]) -> Result<()> {
        let set = self.dofs;
        let dofs = set.as_slice();
        if values.len() != dofs.len() {
            let what = match set.kind() {
                Some(kind) => format!("a {} object", kind.name()),
                None => format!("the DOF set {set}"),
            };
            return Err(Error::invalid(
                "sample",
                "values",
                format!("{} values given, {what} has {}", values.len(), dofs.len()),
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
            let value = if dof.is_angle() && self.filled > 0 {
                let previous = h[0];
                previous + wrap_degrees(raw - previous)
            } else {
                raw
            };
            *h = shifted(h, value);
            self.branch[i] = raw - value;
        }
        self.filled = (self.filled + 1).min(WINDOW_LEN);
        Ok(())
    }

    /// Pushes a predicted sample already on the unwrapped branch (used to
    /// iterate predictions several periods ahead).
    pub(crate) fn push_unwrapped(&mut self, values: &[f64]) {
        for (i, &v) in values.iter().enumerate().take(self.dofs.len()) {
            let h = &mut self.history[i];
            *h = shifted(h, v);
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

/// The history `h` one period on: `latest` first, the oldest dropped
/// (register moves, where `copy_within` calls `memmove`).
#[inline(always)]
fn shifted(h: &[f64; WINDOW_LEN], latest: f64) -> [f64; WINDOW_LEN] {
    std::array::from_fn(|k| if k == 0 { latest } else { h[k - 1] })
}

/// `x` moved by a multiple of 360 into `[-180, 180)`.
#[inline]
pub fn wrap_degrees(x: f64) -> f64 {
    // Inside `[-180, 180)` (after the sum's rounding) the quotient is in
    // `[0, 1)`, its floor +0 and `x - 0.0` is `x` to the bit (-0 too): no
    // division for an angle already in range.
    let a = x + 180.0;
    if (0.0..360.0).contains(&a) {
        return x;
    }
    x - 360.0 * floor(a / 360.0)
}

/// [`f64::round`] (half away from zero), to the bit (signed zeros,
/// infinities and NaN included), without the C library call it is on the
/// baseline x86-64 target.
#[inline(always)]
pub(crate) fn round(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    // Below 2^52 the truncation and the fraction `x - t` are exact.
    let t = x as i64 as f64;
    let d = x - t;
    let r = if d >= 0.5 {
        t + 1.0
    } else if d <= -0.5 {
        t - 1.0
    } else {
        t
    };
    if r == 0.0 { 0.0f64.copysign(x) } else { r }
}

/// [`f64::floor`], to the bit (signed zeros, infinities and NaN
/// included), without the call to the C library that `f64::floor` is on
/// the baseline x86-64 target (no SSE4.1 `roundsd`).
#[inline(always)]
fn floor(x: f64) -> f64 {
    // From 2^52 on every double is an integer; infinities and NaN too
    // come back as they are.
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    // Truncation toward zero is exact below 2^52; one less for a negative
    // value with a fraction.
    let t = x as i64 as f64;
    let f = if t > x { t - 1.0 } else { t };
    // The zero of `[0, 1)` is +0, that of -0 is -0.
    if f == 0.0 { 0.0f64.copysign(x) } else { f }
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
    fn wrap_degrees_is_the_bits_of_the_formula() {
        // The formula with the standard library's floor, written out.
        let formula = |x: f64| x - 360.0 * ((x + 180.0) / 360.0).floor();
        let mut values = vec![
            0.0,
            -0.0,
            -180.0,
            180.0,
            -180.0 - 1e-13,
            179.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            540.0,
            -540.0,
            1e300,
        ];
        // Each side of both ends of the shortcut, a few ulps out.
        for edge in [-180.0f64, 180.0, -179.99999999999997] {
            let mut up = edge;
            let mut down = edge;
            for _ in 0..8 {
                up = f64::from_bits(up.to_bits() + 1);
                down = f64::from_bits(down.to_bits() - 1);
                values.extend([up, down]);
            }
        }
        // 180 - 2^-45: the sum rounds to 360, which is out of the shortcut.
        values.push(180.0 - 2f64.powi(-45));
        let mut x = -1000.0;
        while x < 1000.0 {
            values.push(x);
            x += 0.37;
        }
        for v in values {
            assert_eq!(
                wrap_degrees(v).to_bits(),
                formula(v).to_bits(),
                "wrap({v:e})"
            );
        }
        // The broken case: returning every value below 180 as it is.
        assert_ne!(formula(-200.0).to_bits(), (-200.0f64).to_bits());
    }

    #[test]
    fn floor_is_the_bits_of_f64_floor() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            1.0 - f64::EPSILON / 2.0,
            -(1.0 - f64::EPSILON / 2.0),
            0.5 - f64::EPSILON / 4.0,
            -(0.5 - f64::EPSILON / 4.0),
            1.5,
            -1.5,
            2.5,
            -2.5,
            -0.3,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            -4_503_599_627_370_497.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        // A spread of magnitudes, both signs, with and without fractions.
        let mut x = 0.123_456_789_f64;
        for k in 0..4000 {
            x = (x * 1.618_033_988_749_895 + 0.377).fract();
            let v = x * 2f64.powi(k % 70 - 10);
            values.extend([v, -v, v.round(), -v.round(), v.round() + 0.5]);
        }
        for v in values {
            assert_eq!(floor(v).to_bits(), v.floor().to_bits(), "floor({v:e})");
            assert_eq!(round(v).to_bits(), v.round().to_bits(), "round({v:e})");
        }
        // The broken case: rounding toward zero is not the floor.
        assert_ne!((-0.5f64).trunc().to_bits(), floor(-0.5).to_bits());
        // Nor is half to even rounding half away from zero.
        assert_ne!(2.5f64.round_ties_even().to_bits(), round(2.5).to_bits());
    }

    #[test]
    fn nan_is_refused_with_its_column() {
        let mut w = Window::new(ObjectKind::Planar);
        let e = w.push(&[0.0, f64::NAN, 0.0]).unwrap_err().to_string();
        assert!(e.contains('y') && e.contains("NaN"), "{e}");
    }
}
