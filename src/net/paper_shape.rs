//! The paper's 3-20-20-1 network seen as fixed-size arrays: the hidden
//! width and borrowed views of the weights, by input. Its own module so that
//! the fixed-size kernels (`network::paper`, the trainer) and the
//! hand-vectorised pass (`simd`) share the views without `simd` depending on
//! `network`, which calls it.

/// Hidden-layer width.
pub const H: usize = 20;

/// The weights of a 3-20-20-1 network, by input.
#[derive(Clone, Copy)]
pub struct Weights<'a> {
    pub w1: &'a [[f64; H]; 3],
    pub b1: &'a [f64; H],
    pub w2: &'a [[f64; H]; H],
    pub b2: &'a [f64; H],
    pub w3: &'a [f64; H],
    pub b3: f64,
}

/// Mutable weights of a 3-20-20-1 network, by input.
pub struct WeightsMut<'a> {
    pub w1: &'a mut [[f64; H]; 3],
    pub b1: &'a mut [f64; H],
    pub w2: &'a mut [[f64; H]; H],
    pub b2: &'a mut [f64; H],
    pub w3: &'a mut [f64; H],
    pub b3: &'a mut f64,
}
