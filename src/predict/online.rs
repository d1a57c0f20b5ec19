//! Every predictor the tool runs, as one choice: the paper's network and
//! cubic, the exact cubic, the least-squares window fits, the alpha-beta-gamma
//! tracker and the Kalman filters ([`Method`]), behind one object-safe trait
//! fed one sample at a time ([`OnlinePredictor`]).
//!
//! All of them give position, velocity and acceleration of every DOF
//! `horizon` periods ahead, from the sixth sample of a segment on, and forget
//! everything on [`OnlinePredictor::restart`] (a gap in the measurements).
//! The window predictors (network, cubic, exact cubic, least squares) see the
//! six latest samples only; the filters carry a state along the segment.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::abg::AlphaBetaGamma;
use super::kalman::{KalmanCa, KalmanCv, KalmanParams};
use super::least_squares::{FitDegree, LeastSquares};
use super::{
    DisplacementMap, DofSet, ExactCubic, FloatPredictor, PaperCubic, Prediction, RhoTable,
    StreamingPredictor,
};
use crate::{Error, Result};

/// A predictor, named as `--method` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's conditioning modules with the trained network.
    Network,
    /// The paper's conditioning modules with the paper's cubic (Appendix A).
    Cubic,
    /// The paper's conditioning modules with exact cubic extrapolation.
    ExactCubic,
    /// Least-squares line through the six-sample window.
    LsLine,
    /// Least-squares parabola through the six-sample window.
    LsQuadratic,
    /// Least-squares cubic through the six-sample window.
    LsCubic,
    /// The critically damped alpha-beta-gamma (g-h-k) tracker.
    Abg,
    /// The constant-velocity Kalman filter.
    KalmanCv,
    /// The constant-acceleration Kalman filter.
    KalmanCa,
}

impl Method {
    /// Every method, in report order.
    pub const ALL: [Method; 9] = [
        Method::Network,
        Method::Cubic,
        Method::ExactCubic,
        Method::LsLine,
        Method::LsQuadratic,
        Method::LsCubic,
        Method::Abg,
        Method::KalmanCv,
        Method::KalmanCa,
    ];

    /// The name `--method` takes (`ls-line`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Method::Network => "network",
            Method::Cubic => "cubic",
            Method::ExactCubic => "exact-cubic",
            Method::LsLine => "ls-line",
            Method::LsQuadratic => "ls-quadratic",
            Method::LsCubic => "ls-cubic",
            Method::Abg => "abg",
            Method::KalmanCv => "kalman-cv",
            Method::KalmanCa => "kalman-ca",
        }
    }

    /// Whether it runs the paper's conditioning modules with a displacement
    /// map (and so takes the normalisation factors rho).
    pub fn is_paper_module(self) -> bool {
        matches!(self, Method::Network | Method::Cubic | Method::ExactCubic)
    }

    /// Whether it needs the trained network.
    pub fn needs_network(self) -> bool {
        self == Method::Network
    }

    /// Whether it carries a state along a segment (a filter) rather than
    /// seeing the six-sample window only.
    pub fn is_filter(self) -> bool {
        matches!(self, Method::Abg | Method::KalmanCv | Method::KalmanCa)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
                Error::invalid(
                    "method",
                    "--method",
                    format!("{s:?}: expected one of {}", names.join(", ")),
                )
            })
    }
}

/// The parameters of the classical predictors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassicalParams {
    /// Damping parameter `theta` of the critically damped g-h-k tracker
    /// (0 <= theta <= 1; larger is smoother and slower).
    pub abg_theta: f64,
    /// The constant-velocity Kalman filter.
    pub kalman_cv: KalmanParams,
    /// The constant-acceleration Kalman filter.
    pub kalman_ca: KalmanParams,
}

impl Default for ClassicalParams {
    /// Defaults for positions in millimetres measured to a few millimetres
    /// (the Hawk-Eye file): theta 0.5; R from a 5 mm measurement sigma; the
    /// CV filter's white acceleration of 10 m/s^2 (about g, which it does not
    /// model); the CA filter's change of acceleration of 1 m/s^2 per period.
    fn default() -> Self {
        ClassicalParams {
            abg_theta: 0.5,
            kalman_cv: KalmanParams {
                measurement_sigma: 5.0,
                process_sigma: 10_000.0,
            },
            kalman_ca: KalmanParams {
                measurement_sigma: 5.0,
                process_sigma: 1_000.0,
            },
        }
    }
}

/// A predictor fed one sample of every DOF at a time.
pub trait OnlinePredictor {
    /// Which predictor it is.
    fn method(&self) -> Method;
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

/// A prediction made as a new value, written into `out`.
fn into_place(made: Option<Prediction>, out: &mut Prediction) -> bool {
    match made {
        Some(p) => {
            *out = p;
            true
        }
        None => false,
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
    /// The trained network, for [`Method::Network`].
    pub network: Option<&'a dyn DisplacementMap>,
}

struct Paper<M> {
    method: Method,
    stream: StreamingPredictor<M>,
}

impl<M: DisplacementMap> OnlinePredictor for Paper<M> {
    fn method(&self) -> Method {
        self.method
    }
    fn dofs(&self) -> DofSet {
        self.stream.window().dofs()
    }
    fn horizon(&self) -> usize {
        self.stream.horizon()
    }
    fn restart(&mut self) {
        self.stream.restart();
    }
    fn push_into(&mut self, values: &[f64], out: &mut Prediction) -> Result<bool> {
        self.stream.push_into(values, out)
    }
}

impl OnlinePredictor for LeastSquares {
    fn method(&self) -> Method {
        match self.degree() {
            FitDegree::Line => Method::LsLine,
            FitDegree::Quadratic => Method::LsQuadratic,
            FitDegree::Cubic => Method::LsCubic,
        }
    }
    fn dofs(&self) -> DofSet {
        self.window().dofs()
    }
    fn horizon(&self) -> usize {
        LeastSquares::horizon(self)
    }
    fn restart(&mut self) {
        LeastSquares::restart(self)
    }
    fn push_into(&mut self, values: &[f64], out: &mut Prediction) -> Result<bool> {
        Ok(into_place(LeastSquares::push(self, values)?, out))
    }
}

struct Tracker<T> {
    method: Method,
    dofs: DofSet,
    inner: T,
}

macro_rules! tracker {
    ($ty:ty) => {
        impl OnlinePredictor for Tracker<$ty> {
            fn method(&self) -> Method {
                self.method
            }
            fn dofs(&self) -> DofSet {
                self.dofs
            }
            fn horizon(&self) -> usize {
                self.inner.horizon()
            }
            fn restart(&mut self) {
                self.inner.restart()
            }
            fn push_into(&mut self, values: &[f64], out: &mut Prediction) -> Result<bool> {
                Ok(into_place(self.inner.push(values)?, out))
            }
        }
    };
}

tracker!(AlphaBetaGamma);
tracker!(KalmanCv);
tracker!(KalmanCa);

/// Builds the predictor `method` for `config`.
pub fn build<'a>(
    method: Method,
    config: &OnlineConfig<'a>,
) -> Result<Box<dyn OnlinePredictor + 'a>> {
    let c = config;
    if c.horizon == 0 {
        return Err(Error::invalid(
            "predictor",
            "horizon",
            "0 periods: must be at least 1",
        ));
    }
    Ok(match method {
        Method::Network => {
            let net = c.network.ok_or_else(|| {
                Error::invalid("predictor", "--model", "the network method needs a model")
            })?;
            Box::new(Paper {
                method,
                stream: StreamingPredictor::with_dofs(
                    FloatPredictor::new(net, c.rho.clone(), c.period)?,
                    c.dofs,
                    c.horizon,
                ),
            })
        }
        Method::Cubic => Box::new(Paper {
            method,
            stream: StreamingPredictor::with_dofs(
                FloatPredictor::new(PaperCubic, c.rho.clone(), c.period)?,
                c.dofs,
                c.horizon,
            ),
        }),
        Method::ExactCubic => Box::new(Paper {
            method,
            stream: StreamingPredictor::with_dofs(
                FloatPredictor::new(ExactCubic, c.rho.clone(), c.period)?,
                c.dofs,
                c.horizon,
            ),
        }),
        Method::LsLine => Box::new(LeastSquares::new(
            FitDegree::Line,
            c.dofs,
            c.period,
            c.horizon,
        )?),
        Method::LsQuadratic => Box::new(LeastSquares::new(
            FitDegree::Quadratic,
            c.dofs,
            c.period,
            c.horizon,
        )?),
        Method::LsCubic => Box::new(LeastSquares::new(
            FitDegree::Cubic,
            c.dofs,
            c.period,
            c.horizon,
        )?),
        Method::Abg => Box::new(Tracker {
            method,
            dofs: c.dofs,
            inner: AlphaBetaGamma::new(c.classical.abg_theta, c.dofs, c.period, c.horizon)?,
        }),
        Method::KalmanCv => Box::new(Tracker {
            method,
            dofs: c.dofs,
            inner: KalmanCv::new(c.classical.kalman_cv, c.dofs, c.period, c.horizon)?,
        }),
        Method::KalmanCa => Box::new(Tracker {
            method,
            dofs: c.dofs,
            inner: KalmanCa::new(c.classical.kalman_ca, c.dofs, c.period, c.horizon)?,
        }),
    })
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
    fn scaled(self, n: usize) -> Self {
        HostOperations {
            multiplies: self.multiplies * n,
            additions: self.additions * n,
            divisions: self.divisions * n,
            activations: self.activations * n,
        }
    }

    fn plus(self, o: Self) -> Self {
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

const fn ops(multiplies: usize, additions: usize, divisions: usize) -> HostOperations {
    HostOperations {
        multiplies,
        additions,
        divisions,
        activations: 0,
    }
}

/// The Kalman filter with `n` states and one measurement per DOF, dense
/// matrices as written: predict `x = F x`, `P = F P F^T + Q`; update
/// `S = H P H^T + R`, `K = P H^T / S`, `x += K (z - H x)` and the Joseph form
/// `P = (I - K H) P (I - K H)^T + K R K^T`; then `x_ahead = F x`.
fn kalman_ops(n: usize) -> HostOperations {
    let matvec = ops(n * n, n * (n - 1), 0);
    let matmul = ops(n * n * n, n * n * (n - 1), 0);
    let predict = matvec.plus(matmul.scaled(2)).plus(ops(0, n * n, 0)); // + Q
    let update = ops(0, 1, n) // S = P00 + R, K = P[.,0] / S
        .plus(ops(n, n + 1, 0)) // y = z - x0, x += K y
        .plus(ops(n, n, 0)) // I - K H
        .plus(matmul.scaled(2))
        .plus(ops(n * n + n, n * n, 0)); // + K R K^T
    predict.plus(update).plus(matvec)
}

impl Method {
    /// Operations of one step ahead for an object of `dofs` DOFs on the
    /// host ([`HostOperations`]). The paper's modules per DOF: the three
    /// preconditioners (9 multiplications, 18 additions), normalising the
    /// nine inputs (9 divisions) and the three outputs (3 multiplications),
    /// the postconditioners (2, 6, 2), and three evaluations of the map
    /// (paper's cubic 1, 5, 2; exact cubic 2, 2, 0; the 3-20-20-1 network
    /// 480 multiply-adds and 41 sigmoids). A least-squares fit: a six-tap
    /// FIR filter per output (position and velocity; acceleration too from
    /// the quadratic on). The g-h-k tracker: residual, three gain updates,
    /// the constant-acceleration prediction over one period and the
    /// prediction ahead. The Kalman filters: dense-matrix counts of predict,
    /// Joseph-form update and prediction ahead, with 2 (CV) or 3 (CA) states.
    pub fn host_operations(self, dofs: usize) -> HostOperations {
        let module = ops(9 + 3 + 2, 18 + 6, 9 + 2);
        let per_dof = match self {
            Method::Network => module.plus(HostOperations {
                multiplies: 3 * 480,
                additions: 3 * 480,
                divisions: 0,
                activations: 3 * 41,
            }),
            Method::Cubic => module.plus(ops(1, 5, 2).scaled(3)),
            Method::ExactCubic => module.plus(ops(2, 2, 0).scaled(3)),
            Method::LsLine => ops(6, 5, 0).scaled(2),
            Method::LsQuadratic | Method::LsCubic => ops(6, 5, 0).scaled(3),
            // residual 1 add; x, dx, ddx updated by gain x residual (3 mul,
            // 3 add, the h and k gains divided by T and 2T^2: 2 div);
            // prediction over T: x + dx T + ddx T^2/2 (3 mul, 2 add),
            // dx + ddx T (1, 1); then the same ahead (4 mul, 3 add).
            Method::Abg => ops(3 + 4 + 4, 1 + 3 + 3 + 3, 2),
            Method::KalmanCv => kalman_ops(2),
            Method::KalmanCa => kalman_ops(3),
        };
        per_dof.scaled(dofs)
    }
}
