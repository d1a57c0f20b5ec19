//! The nine predictors the registry lists ([`super::registry`], which alone
//! imports this module), one type
//! each: its name and title, its host operation count and its constructor
//! over the algorithm's own module (the paper's modules in
//! [`super::predictor`], [`super::least_squares`], [`super::abg`],
//! [`super::kalman`]), and the adapters that put each behind
//! [`OnlinePredictor`].
//!
//! The host counts: the paper's modules per DOF run the three
//! preconditioners (9 multiplications, 18 additions), normalise the nine
//! inputs (9 divisions) and the three outputs (3 multiplications), the
//! postconditioners (2, 6, 2), and three evaluations of the map (paper's
//! cubic 1, 5, 2; exact cubic 2, 2, 0; the network one multiply and one add
//! per weight, bias included, and one sigmoid per unit: 480, 480 and 41 for
//! 3-20-20-1). A least-squares fit: a six-tap FIR filter per output
//! (position and velocity; acceleration too from the quadratic on). The
//! g-h-k tracker: residual, three gain updates, the constant-acceleration
//! prediction over one period and the prediction ahead. The Kalman filters:
//! dense-matrix counts of predict, Joseph-form update and prediction ahead,
//! with 2 (CV) or 3 (CA) states.

use super::abg::AlphaBetaGamma;
use super::least_squares::{FitDegree, LeastSquares};
use super::method::{HostOperations, OnlineConfig, OnlinePredictor, Predictor};
use super::{
    DisplacementMap, DofSet, FloatPredictor, PaperCubic, Prediction, StreamingPredictor, kalman,
};
use crate::{Error, Result};

const fn ops(multiplies: usize, additions: usize, divisions: usize) -> HostOperations {
    HostOperations {
        multiplies,
        additions,
        divisions,
        activations: 0,
    }
}

/// The paper's modules of one DOF around the map (three evaluations of
/// `map` added).
fn module_with(map: HostOperations) -> HostOperations {
    ops(9 + 3 + 2, 18 + 6, 9 + 2).plus(map.scaled(3))
}

/// One evaluation of the network of `shape`: a multiply and an add per
/// weight (the bias taking the place of the first add), a sigmoid per unit.
fn network_ops(shape: &[usize]) -> HostOperations {
    shape
        .windows(2)
        .fold(HostOperations::default(), |sum, layer| {
            let weights = layer[0] * layer[1];
            sum.plus(HostOperations {
                multiplies: weights,
                additions: weights,
                divisions: 0,
                activations: layer[1],
            })
        })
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

/// The paper's modules with a displacement map, behind the trait.
struct Paper<M> {
    name: &'static str,
    stream: StreamingPredictor<M>,
}

impl<M: DisplacementMap> Paper<M> {
    fn boxed<'a>(
        name: &'static str,
        map: M,
        c: &OnlineConfig<'a>,
    ) -> Result<Box<dyn OnlinePredictor + 'a>>
    where
        M: 'a,
    {
        Ok(Box::new(Paper {
            name,
            stream: StreamingPredictor::with_dofs(
                FloatPredictor::new(map, c.rho.clone(), c.period)?,
                c.dofs,
                c.horizon,
            ),
        }))
    }
}

impl<M: DisplacementMap> OnlinePredictor for Paper<M> {
    fn name(&self) -> &'static str {
        self.name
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

/// A classical predictor's algorithm as the adapter drives it.
trait Step {
    fn horizon(&self) -> usize;
    fn restart(&mut self);
    fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>>;
}

macro_rules! step {
    ($($ty:ty),+) => {$(
        impl Step for $ty {
            fn horizon(&self) -> usize {
                <$ty>::horizon(self)
            }
            fn restart(&mut self) {
                <$ty>::restart(self)
            }
            fn push(&mut self, values: &[f64]) -> Result<Option<Prediction>> {
                <$ty>::push(self, values)
            }
        }
    )+};
}

step!(
    LeastSquares,
    AlphaBetaGamma,
    kalman::KalmanCv,
    kalman::KalmanCa
);

/// A classical predictor behind the trait.
struct Classical<T> {
    name: &'static str,
    dofs: DofSet,
    inner: T,
}

impl<T: Step + 'static> Classical<T> {
    fn boxed<'a>(name: &'static str, dofs: DofSet, inner: T) -> Box<dyn OnlinePredictor + 'a> {
        Box::new(Classical { name, dofs, inner })
    }
}

impl<T: Step> OnlinePredictor for Classical<T> {
    fn name(&self) -> &'static str {
        self.name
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
        match self.inner.push(values)? {
            Some(p) => {
                *out = p;
                Ok(true)
            }
            None => Ok(false),
        }
    }
}

/// The paper's modules with the trained network.
pub struct Network;

impl Predictor for Network {
    const NAME: &'static str = "network";
    const TITLE: &'static str = "network";
    const PAPER_MODULE: bool = true;
    const NEEDS_NETWORK: bool = true;
    fn host_operations(network_shape: &[usize]) -> HostOperations {
        module_with(network_ops(network_shape))
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        let net = c.network.ok_or_else(|| {
            Error::invalid("predictor", "network", "the network method needs a model")
        })?;
        Paper::boxed(Network::NAME, net, c)
    }
}

/// The paper's modules with the paper's cubic (Appendix A).
pub struct Cubic;

impl Predictor for Cubic {
    const NAME: &'static str = "cubic";
    const TITLE: &'static str = "paper's cubic";
    const PAPER_MODULE: bool = true;
    fn host_operations(_: &[usize]) -> HostOperations {
        module_with(ops(1, 5, 2))
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        Paper::boxed(Cubic::NAME, PaperCubic, c)
    }
}

/// The paper's modules with exact cubic extrapolation.
pub struct ExactCubic;

impl Predictor for ExactCubic {
    const NAME: &'static str = "exact-cubic";
    const TITLE: &'static str = "exact cubic";
    const PAPER_MODULE: bool = true;
    fn host_operations(_: &[usize]) -> HostOperations {
        module_with(ops(2, 2, 0))
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        Paper::boxed(ExactCubic::NAME, super::ExactCubic, c)
    }
}

/// A least-squares fit of `degree` behind the trait.
fn least_squares<'a>(
    name: &'static str,
    degree: FitDegree,
    c: &OnlineConfig<'a>,
) -> Result<Box<dyn OnlinePredictor + 'a>> {
    let fit = LeastSquares::new(degree, c.dofs, c.period, c.horizon)?;
    Ok(Classical::boxed(name, c.dofs, fit))
}

/// Least-squares line through the six-sample window.
pub struct LsLine;

impl Predictor for LsLine {
    const NAME: &'static str = "ls-line";
    const TITLE: &'static str = "least-squares line";
    fn host_operations(_: &[usize]) -> HostOperations {
        ops(6, 5, 0).scaled(2)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        least_squares(LsLine::NAME, FitDegree::Line, c)
    }
}

/// Least-squares parabola through the six-sample window.
pub struct LsQuadratic;

impl Predictor for LsQuadratic {
    const NAME: &'static str = "ls-quadratic";
    const TITLE: &'static str = "least-squares quadratic";
    fn host_operations(_: &[usize]) -> HostOperations {
        ops(6, 5, 0).scaled(3)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        least_squares(LsQuadratic::NAME, FitDegree::Quadratic, c)
    }
}

/// Least-squares cubic through the six-sample window.
pub struct LsCubic;

impl Predictor for LsCubic {
    const NAME: &'static str = "ls-cubic";
    const TITLE: &'static str = "least-squares cubic";
    fn host_operations(_: &[usize]) -> HostOperations {
        ops(6, 5, 0).scaled(3)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        least_squares(LsCubic::NAME, FitDegree::Cubic, c)
    }
}

/// The critically damped alpha-beta-gamma (g-h-k) tracker.
pub struct Abg;

impl Predictor for Abg {
    const NAME: &'static str = "abg";
    const TITLE: &'static str = "alpha-beta-gamma";
    const FILTER: bool = true;
    fn host_operations(_: &[usize]) -> HostOperations {
        // residual 1 add; x, dx, ddx updated by gain x residual (3 mul,
        // 3 add, the h and k gains divided by T and 2T^2: 2 div);
        // prediction over T: x + dx T + ddx T^2/2 (3 mul, 2 add),
        // dx + ddx T (1, 1); then the same ahead (4 mul, 3 add).
        ops(3 + 4 + 4, 1 + 3 + 3 + 3, 2)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        let (linear, angles) = (c.classical.linear, c.classical.angles);
        let tracker = AlphaBetaGamma::new(linear.abg_theta, c.dofs, c.period, c.horizon)?
            .with_angle_theta(angles.abg_theta)?;
        Ok(Classical::boxed(Abg::NAME, c.dofs, tracker))
    }
}

/// The constant-velocity Kalman filter.
pub struct KalmanCv;

impl Predictor for KalmanCv {
    const NAME: &'static str = "kalman-cv";
    const TITLE: &'static str = "Kalman CV";
    const FILTER: bool = true;
    fn host_operations(_: &[usize]) -> HostOperations {
        kalman_ops(2)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        let (linear, angles) = (c.classical.linear, c.classical.angles);
        let filter = kalman::KalmanCv::new(linear.kalman_cv, c.dofs, c.period, c.horizon)?
            .with_angle_params(angles.kalman_cv)?;
        Ok(Classical::boxed(KalmanCv::NAME, c.dofs, filter))
    }
}

/// The constant-acceleration Kalman filter.
pub struct KalmanCa;

impl Predictor for KalmanCa {
    const NAME: &'static str = "kalman-ca";
    const TITLE: &'static str = "Kalman CA";
    const FILTER: bool = true;
    fn host_operations(_: &[usize]) -> HostOperations {
        kalman_ops(3)
    }
    fn build<'a>(c: &OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>> {
        let (linear, angles) = (c.classical.linear, c.classical.angles);
        let filter = kalman::KalmanCa::new(linear.kalman_ca, c.dofs, c.period, c.horizon)?
            .with_angle_params(angles.kalman_ca)?;
        Ok(Classical::boxed(KalmanCa::NAME, c.dofs, filter))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_networks_host_count_follows_its_shape() {
        // 3-20-20-1 (the paper's): 60 + 400 + 20 weights, 20 + 20 + 1 units,
        // the figures the count was written with before it followed the shape.
        let paper = network_ops(&[3, 20, 20, 1]);
        assert_eq!(
            (paper.multiplies, paper.additions, paper.activations),
            (480, 480, 41)
        );
        // 3-10-1 (`train --hidden 10`): 30 + 10 weights, 11 units.
        let small = network_ops(&[3, 10, 1]);
        assert_eq!(
            (small.multiplies, small.additions, small.activations),
            (40, 40, 11)
        );
        // Per DOF, three evaluations beside the modules' own 14, 24, 11.
        let per_dof = Network::host_operations(&[3, 20, 20, 1]);
        assert_eq!(
            per_dof,
            ops(14 + 1440, 24 + 1440, 11).plus(HostOperations {
                activations: 123,
                ..HostOperations::default()
            })
        );
        // Broken case: a smaller network is not counted as the paper's.
        assert_ne!(Network::host_operations(&[3, 10, 1]), per_dof);
    }
}
