//! What a predictor is, apart from the list of them: the [`Predictor`]
//! trait each method's type implements (its name, title, host operation
//! count and constructor), the object-safe [`OnlinePredictor`] it builds (fed
//! one sample at a time), what it is built from ([`OnlineConfig`],
//! [`ClassicalParams`], [`GroupParams`]) and its operation count on the host
//! ([`HostOperations`]). The methods' types ([`super::methods`]) import this
//! module; the list of methods ([`super::registry`]) imports both, so no
//! import runs back from a method to the list.
//!
//! All of them give position, velocity and acceleration of every DOF
//! `horizon` periods ahead, from the sixth sample of a segment on, and forget
//! everything on [`OnlinePredictor::restart`] (a gap in the measurements).
//! The window predictors (network, cubic, exact cubic, least squares) see the
//! six latest samples only; the filters carry a state along the segment.

use serde::{Deserialize, Serialize};

use super::kalman::KalmanParams;
use super::{DisplacementMap, DofSet, Prediction, RhoTable};
use crate::Result;

/// One predictor: what the registry knows of it (each method's type in
/// [`super::methods`] implements it; [`super::registry`] lists them).
pub trait Predictor {
    /// The name `--method` takes and the reports print (`ls-line`): the
    /// variant's name in kebab case (a test holds them together).
    const NAME: &'static str;
    /// How a report names its row (`least-squares line`).
    const TITLE: &'static str;
    /// Whether it carries a state along a segment (a filter) rather than
    /// seeing the six-sample window only.
    const FILTER: bool = false;
    /// Whether it runs the paper's conditioning modules with a displacement
    /// map (and so takes the normalisation factors rho).
    const PAPER_MODULE: bool = false;
    /// Whether it needs the trained network.
    const NEEDS_NETWORK: bool = false;
    /// Operations of one step ahead for one DOF on the host, the network of
    /// `network_shape` (`[3, 20, 20, 1]`) where it runs one.
    fn host_operations(network_shape: &[usize]) -> HostOperations;
    /// The predictor for `config` (its horizon already checked).
    fn build<'a>(config: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>>;
}

/// The parameters of the classical predictors for one group of DOFs: the
/// linear DOFs (positions, in the file's unit, mm) or the angles (degrees).
/// Each DOF is filtered on its own, so a group's parameters act on its DOFs
/// only, and each group is fitted on its own error ([`crate::harness::fit`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupParams {
    /// Damping parameter `theta` of the critically damped g-h-k tracker
    /// (0 <= theta <= 1; larger is smoother and slower).
    pub abg_theta: f64,
    /// The constant-velocity Kalman filter.
    pub kalman_cv: KalmanParams,
    /// The constant-acceleration Kalman filter.
    pub kalman_ca: KalmanParams,
}

impl GroupParams {
    /// The a-priori set for positions in millimetres measured to a few
    /// millimetres (the Hawk-Eye file): theta 0.5; R from a 5 mm measurement
    /// sigma; the CV filter's white acceleration of 10 m/s^2 (about g, which
    /// it does not model); the CA filter's change of acceleration of
    /// 1 m/s^2 per period.
    pub const LINEAR: GroupParams = GroupParams {
        abg_theta: 0.5,
        kalman_cv: KalmanParams {
            measurement_sigma: 5.0,
            process_sigma: 10_000.0,
        },
        kalman_ca: KalmanParams {
            measurement_sigma: 5.0,
            process_sigma: 1_000.0,
        },
    };

    /// The a-priori set for angles in degrees measured to about half a
    /// degree (a camera's or an IMU's orientation): theta 0.5; a 0.5 deg
    /// measurement sigma; the CV filter's angular acceleration of
    /// 1,000 deg/s^2 (a hand-held object's turn of 90 deg in a third of a
    /// second); the CA filter's change of 100 deg/s^2 per period.
    pub const ANGLES: GroupParams = GroupParams {
        abg_theta: 0.5,
        kalman_cv: KalmanParams {
            measurement_sigma: 0.5,
            process_sigma: 1_000.0,
        },
        kalman_ca: KalmanParams {
            measurement_sigma: 0.5,
            process_sigma: 100.0,
        },
    };
}

/// The parameters of the classical predictors: one set for the linear DOFs
/// (mm), one for the angles (degrees).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassicalParams {
    /// For positions (the linear DOFs), in the file's unit (mm).
    pub linear: GroupParams,
    /// For the angles, in degrees.
    pub angles: GroupParams,
}

impl ClassicalParams {
    /// One set for every DOF, each read in its own unit: what the generated
    /// scenarios run (their noise is a share of each DOF's range, so no set
    /// in degrees is better founded than the millimetre one there).
    pub const fn uniform(group: GroupParams) -> Self {
        ClassicalParams {
            linear: group,
            angles: group,
        }
    }

    /// The set of the DOF group `angle` (true: the angles).
    pub fn group(&self, angle: bool) -> &GroupParams {
        if angle { &self.angles } else { &self.linear }
    }
}

impl Default for ClassicalParams {
    /// [`GroupParams::LINEAR`] for positions, [`GroupParams::ANGLES`] for
    /// angles: the a-priori sets a measured file starts from when nothing
    /// is fitted (`--no-fit`).
    fn default() -> Self {
        ClassicalParams {
            linear: GroupParams::LINEAR,
            angles: GroupParams::ANGLES,
        }
    }
}

/// A predictor fed one sample of every DOF at a time.
pub trait OnlinePredictor {
    /// Which predictor it is: its `--method` name (`ls-line`).
    fn name(&self) -> &'static str;
    /// The DOFs it predicts, in column order.
    fn dofs(&self) -> DofSet;
    /// How many periods ahead it predicts.
    fn horizon(&self) -> usize;
    /// Forgets every sample and state: the next sample starts a segment.
    fn restart(&mut self);
    /// Takes the next sample (in [`OnlinePredictor::dofs`] order, angles as
    /// measured); writes the prediction `horizon` periods ahead into `out`
    /// and returns `true` from the sixth sample of a segment on (`false`
    /// before, `out` untouched).
    fn push_into(&mut self, values: &[f64], out: &mut Prediction) -> Result<bool>;

    /// [`OnlinePredictor::push_into`] into a new [`Prediction`]: the
    /// prediction, from the sixth sample of a segment on.
    fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        let mut out = Prediction::new(values.len());
        Ok(self.push_into(values, &mut out)?.then_some(out))
    }
}

/// What every predictor is built from.
#[derive(Clone, Copy)]
pub struct OnlineConfig<'a> {
    /// The DOFs of the input.
    pub dofs: DofSet,
    /// The sampling period, seconds.
    pub period: f64,
    /// Periods ahead (1 = the next sample).
    pub horizon: usize,
    /// Normalisation factors of the paper's modules, one per DOF.
    pub rho: &'a RhoTable,
    /// Parameters of the classical predictors.
    pub classical: ClassicalParams,
    /// The trained network, for the methods that run one.
    pub network: Option<&'a dyn DisplacementMap>,
}

/// Arithmetic operations of one prediction step on the host, counted from
/// the formulas the predictor evaluates (f64, one step ahead, every DOF of
/// the object): a count of operations, not a timing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct HostOperations {
    /// Multiplications.
    pub multiplies: usize,
    /// Additions and subtractions.
    pub additions: usize,
    /// Divisions.
    pub divisions: usize,
    /// Bipolar sigmoids (the network only).
    pub activations: usize,
}

impl HostOperations {
    /// `n` times these operations (`n` DOFs, `n` evaluations).
    pub(super) fn scaled(self, n: usize) -> Self {
        HostOperations {
            multiplies: self.multiplies * n,
            additions: self.additions * n,
            divisions: self.divisions * n,
            activations: self.activations * n,
        }
    }

    /// These operations and `o`'s.
    pub(super) fn plus(self, o: Self) -> Self {
        HostOperations {
            multiplies: self.multiplies + o.multiplies,
            additions: self.additions + o.additions,
            divisions: self.divisions + o.divisions,
            activations: self.activations + o.activations,
        }
    }

    /// Every operation (a sigmoid counted as one).
    pub fn total(&self) -> usize {
        self.multiplies + self.additions + self.divisions + self.activations
    }
}
