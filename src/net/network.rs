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
