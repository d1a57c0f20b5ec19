//! A fully connected perceptron with the bipolar sigmoid on every layer.
//!
//! Weights are stored by input (`w[j * outputs + i]` is the weight from input
//! `j` to unit `i`) so that the inner loop of the forward pass and of the
//! weight update runs over contiguous units and vectorises; every sum is
//! still accumulated in the same order as the textbook row-by-row dot
//! product `b_i + w_i0 x_0 + w_i1 x_1 + ...`, so the layout does not change
//! a single bit of the result.

use super::activation::bipolar_sigmoid;
use crate::predict::DisplacementMap;
use crate::{Error, Result};

/// Widest layer a network may have (the paper's are 20 wide).
pub const MAX_LAYER_WIDTH: usize = 4096;

/// Widest layer the allocation-free forward pass handles on the stack.
const STACK_WIDTH: usize = 64;

/// One layer: `outputs` units, each with `inputs` weights and a bias.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    inputs: usize,
    outputs: usize,
    /// By input: `by_input[j * outputs + i]` = weight from input `j` to unit `i`.
    by_input: Vec<f64>,
    biases: Vec<f64>,
}

impl Layer {
    /// A layer of zeros.
    pub fn zeros(inputs: usize, outputs: usize) -> Self {
        Layer {
            inputs,
            outputs,
            by_input: vec![0.0; inputs * outputs],
            biases: vec![0.0; outputs],
        }
    }

    /// A layer from `rows[i][j]` (weight from input `j` to unit `i`) and biases.
    pub fn from_rows(rows: &[Vec<f64>], biases: &[f64]) -> Result<Self> {
        let outputs = rows.len();
        let inputs = rows.first().map_or(0, Vec::len);
        if outputs == 0 || inputs == 0 {
            return Err(Error::invalid(
                "layer",
                "weights",
                "a layer needs at least one unit and one input",
            ));
        }
        if biases.len() != outputs {
            return Err(Error::invalid(
                "layer",
                "biases",
                format!("{} biases for {outputs} units", biases.len()),
            ));
        }
        let mut layer = Layer::zeros(inputs, outputs);
        for (i, row) in rows.iter().enumerate() {
            if row.len() != inputs {
                return Err(Error::invalid(
                    "layer",
                    format!("weights[{i}]"),
                    format!("{} weights, row 0 has {inputs}", row.len()),
                ));
            }
            for (j, &w) in row.iter().enumerate() {
                layer.set_weight(i, j, w);
            }
        }
        layer.biases.copy_from_slice(biases);
        Ok(layer)
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of units.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Weight from input `j` to unit `i`.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.by_input[j * self.outputs + i]
    }

    /// Sets the weight from input `j` to unit `i`.
    pub fn set_weight(&mut self, i: usize, j: usize, w: f64) {
        self.by_input[j * self.outputs + i] = w;
    }

    /// Bias of unit `i`.
    pub fn bias(&self, i: usize) -> f64 {
        self.biases[i]
    }

    /// All biases.
    pub fn biases(&self) -> &[f64] {
        &self.biases
    }

    /// Mutable biases.
    pub fn biases_mut(&mut self) -> &mut [f64] {
        &mut self.biases
    }

    /// Weights by input (`[j * outputs + i]`).
    pub fn weights_by_input(&self) -> &[f64] {
        &self.by_input
    }

    /// Mutable weights by input.
    pub fn weights_by_input_mut(&mut self) -> &mut [f64] {
        &mut self.by_input
    }

    /// Mutable weights by input and mutable biases at once.
    pub fn parts_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        (&mut self.by_input, &mut self.biases)
    }

    /// The weights as rows: `rows()[i][j]` from input `j` to unit `i`.
    pub fn rows(&self) -> Vec<Vec<f64>> {
        (0..self.outputs)
            .map(|i| (0..self.inputs).map(|j| self.weight(i, j)).collect())
            .collect()
    }

    /// Pre-activations `b_i + sum_j w_ij x_j` into `out`.
    #[inline(always)]
    pub fn pre_activation(&self, input: &[f64], out: &mut [f64]) {
        match (self.inputs, self.outputs) {
            (3, 20) => dense::<3, 20>(&self.by_input, &self.biases, input, out),
            (20, 20) => dense::<20, 20>(&self.by_input, &self.biases, input, out),
            (20, 1) => dense::<20, 1>(&self.by_input, &self.biases, input, out),
            _ => dense_any(
                self.inputs,
                self.outputs,
                &self.by_input,
                &self.biases,
                input,
                out,
            ),
        }
    }

    /// Activations `f(b_i + sum_j w_ij x_j)` into `out`.
    #[inline(always)]
    pub fn forward(&self, input: &[f64], out: &mut [f64]) {
        self.pre_activation(input, out);
        for s in &mut out[..self.outputs] {
            *s = bipolar_sigmoid(*s);
        }
    }
}

/// `out = b + W x` for the common sizes: fixed bounds let the compiler
/// unroll and vectorise across units without bounds checks. The sum of each
/// unit is still `b_i + w_i0 x_0 + w_i1 x_1 + ...` in that order.
#[inline(always)]
fn dense<const I: usize, const O: usize>(
    by_input: &[f64],
    biases: &[f64],
    input: &[f64],
    out: &mut [f64],
) {
    let (columns, _) = by_input.as_chunks::<O>();
    let mut s: [f64; O] = match biases.try_into() {
        Ok(b) => b,
        Err(_) => return dense_any(I, O, by_input, biases, input, out),
    };
    for (column, &x) in columns[..I].iter().zip(&input[..I]) {
        for (si, &w) in s.iter_mut().zip(column) {
            *si += w * x;
        }
    }
    out[..O].copy_from_slice(&s);
}

#[inline(always)]
fn dense_any(
    inputs: usize,
    outputs: usize,
    by_input: &[f64],
    biases: &[f64],
    input: &[f64],
    out: &mut [f64],
) {
    let out = &mut out[..outputs];
    out.copy_from_slice(biases);
    for (column, &x) in by_input.chunks_exact(outputs).zip(&input[..inputs]) {
        for (s, &w) in out.iter_mut().zip(column) {
            *s += w * x;
        }
    }
}

/// The network: layers in order, the last with one unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    layers: Vec<Layer>,
}

impl Network {
    /// The paper's shape: 3 inputs, hidden layers of 20 and 20, 1 output.
    pub const PAPER_SHAPE: [usize; 4] = [3, 20, 20, 1];

    /// A network of zeros with layer sizes `shape` (inputs first).
    pub fn zeros(shape: &[usize]) -> Result<Self> {
        check_shape(shape)?;
        Ok(Network {
            layers: shape.windows(2).map(|w| Layer::zeros(w[0], w[1])).collect(),
        })
    }

    /// A network from its layers; checks that they chain, that the input is 3
    /// wide and the output 1.
    pub fn from_layers(layers: Vec<Layer>) -> Result<Self> {
        let mut shape = vec![layers.first().map_or(0, Layer::inputs)];
        for (k, l) in layers.iter().enumerate() {
            if l.inputs() != *shape.last().unwrap_or(&0) {
                return Err(Error::invalid(
                    "network",
                    format!("layers[{k}]"),
                    format!(
                        "{} inputs, the layer before has {} units",
                        l.inputs(),
                        shape.last().unwrap_or(&0)
                    ),
                ));
            }
            shape.push(l.outputs());
        }
        check_shape(&shape)?;
        Ok(Network { layers })
    }

    /// The layers.
    pub fn layers(&self) -> &[Layer] {
        &self.layers
    }

    /// Mutable layers (shapes stay fixed).
    pub fn layers_mut(&mut self) -> &mut [Layer] {
        &mut self.layers
    }

    /// Layer sizes, inputs first (`[3, 20, 20, 1]`).
    pub fn shape(&self) -> Vec<usize> {
        std::iter::once(self.layers[0].inputs())
            .chain(self.layers.iter().map(Layer::outputs))
            .collect()
    }

    /// The widest layer.
    pub fn max_width(&self) -> usize {
        self.layers
            .iter()
            .map(Layer::outputs)
            .max()
            .unwrap_or(1)
            .max(self.layers[0].inputs())
    }

    /// The network's output for three normalised inputs.
    ///
    /// On x86-64 machines with AVX2 the same code runs compiled for AVX2
    /// (chosen at run time); it has no fused multiply-add, so the result is
    /// the same to the bit either way.
    #[inline]
    pub fn forward(&self, input: [f64; 3]) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has just been checked for AVX2.
            return unsafe { self.forward_avx2(input) };
        }
        self.forward_portable(input)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn forward_avx2(&self, input: [f64; 3]) -> f64 {
        self.forward_portable(input)
    }

    #[inline(always)]
    fn forward_portable(&self, input: [f64; 3]) -> f64 {
        if let Some(p) = self.paper() {
            return p.forward(&input);
        }
        if self.max_width() <= STACK_WIDTH {
            let mut a = [0.0; STACK_WIDTH];
            let mut b = [0.0; STACK_WIDTH];
            self.forward_buffers(&input, &mut a, &mut b)
        } else {
            let w = self.max_width();
            self.forward_buffers(&input, &mut vec![0.0; w], &mut vec![0.0; w])
        }
    }

    #[inline(always)]
    fn forward_buffers(&self, input: &[f64; 3], a: &mut [f64], b: &mut [f64]) -> f64 {
        a[..3].copy_from_slice(input);
        let (mut cur, mut next) = (a, b);
        for layer in &self.layers {
            layer.forward(cur, next);
            std::mem::swap(&mut cur, &mut next);
        }
        cur[0]
    }

    /// The weights as fixed-size arrays when the shape is the paper's 3-20-20-1.
    #[inline(always)]
    pub(crate) fn paper(&self) -> Option<paper::Weights<'_>> {
        match &self.layers[..] {
            [l1, l2, l3] => paper::Weights::new(l1, l2, l3),
            _ => None,
        }
    }

    /// The outputs for four inputs at once: the same bits as four calls of
    /// [`Network::forward`] (the four passes run side by side in the lanes of
    /// one vector for the paper's shape; each lane does the same operations
    /// in the same order as one pass).
    #[inline]
    pub fn forward4(&self, inputs: &[[f64; 3]; 4]) -> [f64; 4] {
        self.forward_lanes(inputs)
    }

    /// The outputs for `B` inputs at once, the same bits as `B` calls of
    /// [`Network::forward`]: for the paper's shape the passes run side by
    /// side in vector lanes, compiled for AVX-512 or AVX2 where the CPU has
    /// them (no fused multiply-add either way), else for baseline x86-64.
    #[inline]
    pub fn forward_lanes<const B: usize>(&self, inputs: &[[f64; 3]; B]) -> [f64; B] {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                // SAFETY: the CPU has just been checked for AVX-512F and VL.
                return unsafe { self.forward_lanes_avx512(inputs) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has just been checked for AVX2.
                return unsafe { self.forward_lanes_avx2(inputs) };
            }
        }
        self.forward_lanes_portable(inputs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx512f,avx512vl")]
    fn forward_lanes_avx512<const B: usize>(&self, inputs: &[[f64; 3]; B]) -> [f64; B] {
        self.forward_lanes_portable(inputs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn forward_lanes_avx2<const B: usize>(&self, inputs: &[[f64; 3]; B]) -> [f64; B] {
        self.forward_lanes_portable(inputs)
    }

    #[inline(always)]
    fn forward_lanes_portable<const B: usize>(&self, inputs: &[[f64; 3]; B]) -> [f64; B] {
        match self.paper() {
            Some(p) => p.forward_lanes(inputs),
            None => inputs.map(|x| self.forward_portable(x)),
        }
    }

    /// Every activation of every layer for one input, for inspection and for
    /// the golden vectors of the hardware models: `result[k]` is layer `k`'s
    /// output.
    pub fn forward_trace(&self, input: [f64; 3]) -> Vec<Vec<f64>> {
        let mut trace = Vec::with_capacity(self.layers.len());
        let mut cur = input.to_vec();
        for layer in &self.layers {
            let mut out = vec![0.0; layer.outputs()];
            layer.forward(&cur, &mut out);
            trace.push(out.clone());
            cur = out;
        }
        trace
    }
}

fn check_shape(shape: &[usize]) -> Result<()> {
    if shape.len() < 2 {
        return Err(Error::invalid(
            "network",
            "shape",
            "at least an input and an output layer are needed",
        ));
    }
    if shape[0] != 3 {
        return Err(Error::invalid(
            "network",
            "shape",
            format!("{} inputs: the conditioning modules give 3", shape[0]),
        ));
    }
    if *shape.last().unwrap_or(&0) != 1 {
        return Err(Error::invalid(
            "network",
            "shape",
            format!(
                "{} outputs: the conditioning modules take 1",
                shape.last().unwrap_or(&0)
            ),
        ));
    }
    if let Some(k) = shape.iter().position(|&n| n == 0) {
        return Err(Error::invalid(
            "network",
            format!("shape[{k}]"),
            "a layer of 0 units",
        ));
    }
    if let Some(k) = shape.iter().position(|&n| n > MAX_LAYER_WIDTH) {
        return Err(Error::invalid(
            "network",
            format!("shape[{k}]"),
            format!("{} units: at most {MAX_LAYER_WIDTH} per layer", shape[k]),
        ));
    }
    Ok(())
}

impl DisplacementMap for Network {
    fn displacement(&self, inputs: [f64; 3]) -> f64 {
        self.forward(inputs)
    }
}

/// Fixed-size kernels for the paper's 3-20-20-1 shape: with every bound a
/// constant the compiler keeps the layers in vector registers, unrolls and
/// vectorises across the 20 units, and checks no bound. Every sum keeps the
/// order `b_i + w_i0 x_0 + w_i1 x_1 + ...` of the general code.
pub(crate) mod paper {
    use super::super::activation::bipolar_sigmoid;
    use super::Layer;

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

    fn columns<const I: usize>(w: &[f64]) -> Option<&[[f64; H]; I]> {
        w.as_chunks::<H>().0.try_into().ok()
    }

    fn columns_mut<const I: usize>(w: &mut [f64]) -> Option<&mut [[f64; H]; I]> {
        w.as_chunks_mut::<H>().0.try_into().ok()
    }

    impl<'a> Weights<'a> {
        /// The three layers as arrays, if their sizes are 3x20, 20x20, 20x1.
        #[inline(always)]
        pub fn new(l1: &'a Layer, l2: &'a Layer, l3: &'a Layer) -> Option<Self> {
            if l1.inputs != 3 || l1.outputs != H || l2.outputs != H || l3.outputs != 1 {
                return None;
            }
            Some(Weights {
                w1: columns(&l1.by_input)?,
                b1: l1.biases.as_slice().try_into().ok()?,
                w2: columns(&l2.by_input)?,
                b2: l2.biases.as_slice().try_into().ok()?,
                w3: l3.by_input.as_slice().try_into().ok()?,
                b3: *l3.biases.first()?,
            })
        }

        /// Both hidden layers' activations and the output for one input.
        #[inline(always)]
        pub fn forward_all(&self, x: &[f64; 3]) -> ([f64; H], [f64; H], f64) {
            let mut h1 = *self.b1;
            for (column, &xj) in self.w1.iter().zip(x) {
                for (s, &w) in h1.iter_mut().zip(column) {
                    *s += w * xj;
                }
            }
            sigmoid_all(&mut h1);
            let mut h2 = *self.b2;
            for (column, &xj) in self.w2.iter().zip(&h1) {
                for (s, &w) in h2.iter_mut().zip(column) {
                    *s += w * xj;
                }
            }
            sigmoid_all(&mut h2);
            let mut s = self.b3;
            for (&w, &xj) in self.w3.iter().zip(&h2) {
                s += w * xj;
            }
            (h1, h2, bipolar_sigmoid(s))
        }

        /// The output for one input.
        #[inline(always)]
        pub fn forward(&self, x: &[f64; 3]) -> f64 {
            self.forward_all(x).2
        }

        /// The outputs for `B` inputs, the passes side by side (lane `p`
        /// of every vector belongs to input `p`).
        #[inline(always)]
        pub fn forward_lanes<const B: usize>(&self, x: &[[f64; 3]; B]) -> [f64; B] {
            // h[i][p]: unit i, input p.
            let mut h1 = [[0.0; B]; H];
            for (i, s) in h1.iter_mut().enumerate() {
                *s = [self.b1[i]; B];
                for (j, column) in self.w1.iter().enumerate() {
                    for (sp, xp) in s.iter_mut().zip(x) {
                        *sp += column[i] * xp[j];
                    }
                }
            }
            sigmoid_all(h1.as_flattened_mut());
            let mut h2 = [[0.0; B]; H];
            for (i, s) in h2.iter_mut().enumerate() {
                *s = [self.b2[i]; B];
                for (column, xj) in self.w2.iter().zip(&h1) {
                    for (sp, &xp) in s.iter_mut().zip(xj) {
                        *sp += column[i] * xp;
                    }
                }
            }
            sigmoid_all(h2.as_flattened_mut());
            let mut s = [self.b3; B];
            for (&w, xj) in self.w3.iter().zip(&h2) {
                for (sp, &xp) in s.iter_mut().zip(xj) {
                    *sp += w * xp;
                }
            }
            sigmoid_all(&mut s);
            s
        }
    }

    impl<'a> WeightsMut<'a> {
        /// The three layers as mutable arrays, if their sizes are 3x20,
        /// 20x20, 20x1.
        #[inline(always)]
        pub fn new(l1: &'a mut Layer, l2: &'a mut Layer, l3: &'a mut Layer) -> Option<Self> {
            if l1.inputs != 3 || l1.outputs != H || l2.outputs != H || l3.outputs != 1 {
                return None;
            }
            Some(WeightsMut {
                w1: columns_mut(&mut l1.by_input)?,
                b1: l1.biases.as_mut_slice().try_into().ok()?,
                w2: columns_mut(&mut l2.by_input)?,
                b2: l2.biases.as_mut_slice().try_into().ok()?,
                w3: l3.by_input.as_mut_slice().try_into().ok()?,
                b3: l3.biases.first_mut()?,
            })
        }

        /// Read-only view.
        #[inline(always)]
        pub fn view(&self) -> Weights<'_> {
            Weights {
                w1: self.w1,
                b1: self.b1,
                w2: self.w2,
                b2: self.b2,
                w3: self.w3,
                b3: *self.b3,
            }
        }
    }

    /// The sigmoid of every element (fixed length: vectorised with the
    /// constants held in registers).
    #[inline(always)]
    pub fn sigmoid_all(v: &mut [f64]) {
        for x in v.iter_mut() {
            *x = bipolar_sigmoid(*x);
        }
    }
}
