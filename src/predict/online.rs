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
    /// measured); gives the prediction `horizon` periods ahead from the
    /// sixth sample of a segment on.
    fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>>;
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
    fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        self.stream.push(values)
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
    fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
        LeastSquares::push(self, values)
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
            fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
                self.inner.push(values)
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
