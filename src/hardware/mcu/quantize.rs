//! Post-training quantisation of the f64 network to int8, following
//! TFLite's int8 quantisation spec: weights symmetric per output channel in
//! [-127, 127], activations asymmetric int8 from calibrated ranges (which
//! always include 0, the zero point "nudged" to an integer as TensorFlow
//! does), int32 biases at scale `s_in * s_w`, every scale float32 as the
//! file stores it, and each requantisation multiplier computed as
//! TFLite-Micro's `Prepare` computes it from those float32 scales.
//!
//! The bipolar sigmoid is `tanh(x / 2)`: the 1/2 is folded into the weight
//! scales (halved; the int8 weights and int32 biases do not change), so
//! each layer is a plain FULLY_CONNECTED -> TANH.
//!
//! Calibration runs the f64 network over a set of inputs and records, per
//! layer, the range of the TANH argument. The default is a grid over the
//! cube [-1, 1]^3, the whole normalised input domain: calibrating on the
//! training patterns alone leaves inputs outside them saturating
//! (`docs/mcu.md` gives the measured errors of both).

use super::arith::{TanhParams, TanhPrepareError, quantize_multiplier};
use super::int8_net::{Int8Layer, Int8Network, QuantParams};
use crate::net::Network;
use crate::{Error, Result};

/// The inputs the activation ranges are calibrated on.
#[derive(Clone, Debug, PartialEq)]
pub enum Calibration {
    /// A grid of `points_per_axis` values from `low` to `high` on each of
    /// the three inputs.
    Cube {
        /// Lowest value of each input.
        low: f64,
        /// Highest value of each input.
        high: f64,
        /// Grid points per input (at least 2).
        points_per_axis: usize,
    },
    /// These inputs (for example the training patterns).
    Points(Vec<[f64; 3]>),
}

impl Default for Calibration {
    /// The cube [-1, 1]^3 on a 41-point grid per axis (68,921 inputs).
    fn default() -> Self {
        Calibration::Cube {
            low: -1.0,
            high: 1.0,
            points_per_axis: 41,
        }
    }
}

const SOURCE: &str = "int8 quantisation";

impl Calibration {
    /// The calibration inputs, checked.
    fn inputs(&self) -> Result<Vec<[f64; 3]>> {
        match *self {
            Calibration::Cube {
                low,
                high,
                points_per_axis,
            } => {
                if !(low.is_finite() && high.is_finite()) {
                    return Err(Error::invalid(
                        SOURCE,
                        "calibration.range",
                        format!("[{low}, {high}] is not finite"),
                    ));
                }
                if high <= low {
                    return Err(Error::invalid(
                        SOURCE,
                        "calibration.range",
                        format!("[{low}, {high}] has no width; the high end must exceed the low"),
                    ));
                }
                if !(2..=1001).contains(&points_per_axis) {
                    return Err(Error::invalid(
                        SOURCE,
                        "calibration.points_per_axis",
                        format!("{points_per_axis}: must be 2 to 1001"),
                    ));
                }
                let step = (high - low) / (points_per_axis - 1) as f64;
                let axis: Vec<f64> = (0..points_per_axis)
                    .map(|i| {
                        if i + 1 == points_per_axis {
                            high
                        } else {
                            low + step * i as f64
                        }
                    })
                    .collect();
                let mut points = Vec::with_capacity(points_per_axis.pow(3));
                for &a in &axis {
                    for &b in &axis {
                        for &c in &axis {
                            points.push([a, b, c]);
                        }
                    }
                }
                Ok(points)
            }
            Calibration::Points(ref points) => {
                if points.is_empty() {
                    return Err(Error::invalid(
                        SOURCE,
                        "calibration.points",
                        "no calibration inputs",
                    ));
                }
                if let Some((i, p)) = points
                    .iter()
                    .enumerate()
                    .find(|(_, p)| p.iter().any(|v| !v.is_finite()))
                {
                    return Err(Error::invalid(
                        SOURCE,
                        format!("calibration.points[{i}]"),
                        format!("{p:?} is not finite"),
                    ));
                }
                Ok(points.clone())
            }
        }
    }
}

/// Asymmetric int8 parameters for the real range `[min, max]`, widened to
/// include 0: scale `(max - min) / 255` as float32, zero point
/// `-128 - min / scale` rounded half away from zero and clamped (the
/// "nudged" zero point of TensorFlow's quantiser, so that 0 is exact).
fn asymmetric(min: f64, max: f64, field: &str) -> Result<QuantParams> {
    let (min, max) = (min.min(0.0), max.max(0.0));
    let scale = ((max - min) / 255.0) as f32;
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(Error::invalid(
            SOURCE,
            field,
            format!(
                "range [{min}, {max}] gives the scale {scale}; int8 needs a positive, finite one"
            ),
        ));
    }
    let zero_point = (-128.0 - min / f64::from(scale))
        .round()
        .clamp(-128.0, 127.0) as i32;
    Ok(QuantParams { scale, zero_point })
}

/// Quantises `network` (its last layer must have one unit) with activation
/// ranges calibrated on `calibration`. Refused, naming the layer and field:
/// a non-finite weight, an all-zero weight row (zero scale), a bias out of
/// int32, a calibrated range of zero width, an accumulator or a
/// requantisation that could overflow int32, a TANH input scale
/// TFLite-Micro cannot prepare.
pub fn quantise(network: &Network, calibration: &Calibration) -> Result<Int8Network> {
    let shape = network.shape();
    if shape[0] != 3 || shape.last() != Some(&1) {
        return Err(Error::invalid(
            SOURCE,
            "network.shape",
            format!("{shape:?}: the int8 model takes 3 inputs and gives 1 output"),
        ));
    }
    for (k, layer) in network.layers().iter().enumerate() {
        if let Some(pos) = layer.weights_by_input().iter().position(|w| !w.is_finite()) {
            return Err(Error::invalid(
                SOURCE,
                format!(
                    "layers[{k}].weights[{}][{}]",
                    pos % layer.outputs(),
                    pos / layer.outputs()
                ),
                "not finite",
            ));
        }
        if let Some(i) = layer.biases().iter().position(|b| !b.is_finite()) {
            return Err(Error::invalid(
                SOURCE,
                format!("layers[{k}].biases[{i}]"),
                "not finite",
            ));
        }
    }
    let inputs = calibration.inputs()?;
    let ranges = calibrate(network, &inputs);
    let (input_min, input_max) = inputs
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if input_max <= input_min {
        return Err(Error::invalid(
            SOURCE,
            "calibration.points",
            format!("every input is {input_min}: the input range has no width"),
        ));
    }
    let model_input = asymmetric(input_min, input_max, "input")?;
    let mut layer_input = model_input;
    let mut layers = Vec::with_capacity(network.layers().len());
    for (k, (layer, &(lo, hi))) in network.layers().iter().zip(&ranges).enumerate() {
        if hi <= lo {
            return Err(Error::invalid(
                SOURCE,
                format!("layers[{k}].calibration"),
                format!("every TANH input is {lo}: the calibrated range has no width"),
            ));
        }
        let pre_activation = asymmetric(lo, hi, &format!("layers[{k}].pre_activation"))?;
        let q = quantise_layer(k, layer, layer_input, pre_activation)?;
        layers.push(q);
        layer_input = QuantParams::TANH_OUTPUT;
    }
    Ok(Int8Network {
        layers,
        input: model_input,
        output: QuantParams::TANH_OUTPUT,
    })
}

/// Per layer, the range of the TANH argument (half the f64 pre-activation)
/// over `inputs`.
fn calibrate(network: &Network, inputs: &[[f64; 3]]) -> Vec<(f64, f64)> {
    let mut ranges = vec![(f64::INFINITY, f64::NEG_INFINITY); network.layers().len()];
    let width = network.max_width();
    let (mut a, mut b) = (vec![0.0; width], vec![0.0; width]);
    for input in inputs {
        a[..3].copy_from_slice(input);
        for (layer, range) in network.layers().iter().zip(&mut ranges) {
            layer.pre_activation(&a[..layer.inputs()], &mut b);
            for s in &b[..layer.outputs()] {
                let half = s / 2.0;
                range.0 = range.0.min(half);
                range.1 = range.1.max(half);
            }
            layer.forward(&a[..layer.inputs()], &mut b);
            std::mem::swap(&mut a, &mut b);
        }
    }
    ranges
}

fn quantise_layer(
    k: usize,
    layer: &crate::net::Layer,
    input: QuantParams,
    pre_activation: QuantParams,
) -> Result<Int8Layer> {
    let (inputs, outputs) = (layer.inputs(), layer.outputs());
    let mut weights = Vec::with_capacity(inputs * outputs);
    let mut weight_scales = Vec::with_capacity(outputs);
    let mut biases = Vec::with_capacity(outputs);
    let mut bias_scales = Vec::with_capacity(outputs);
    let mut multipliers = Vec::with_capacity(outputs);
    for unit in 0..outputs {
        let row: Vec<f64> = (0..inputs).map(|j| layer.weight(unit, j)).collect();
        let max_abs = row.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
        // Symmetric: the largest magnitude maps to 127. The folded scale
        // is half of it (exact in float32), the int8 weights are the same.
        let scale = (max_abs / 127.0) as f32;
        let folded = scale / 2.0;
        if !(folded > 0.0 && folded.is_finite()) {
            return Err(Error::invalid(
                SOURCE,
                format!("layers[{k}].weights[{unit}]"),
                format!(
                    "largest magnitude {max_abs} gives the weight scale {folded}; a row of zeros has no symmetric int8 scale"
                ),
            ));
        }
        for &w in &row {
            weights.push((w / f64::from(scale)).round().clamp(-127.0, 127.0) as i8);
        }
        let bias_scale = input.scale * folded;
        let q_bias = (layer.bias(unit) / 2.0 / f64::from(bias_scale)).round();
        if !(q_bias >= f64::from(i32::MIN) && q_bias <= f64::from(i32::MAX)) {
            return Err(Error::invalid(
                SOURCE,
                format!("layers[{k}].biases[{unit}]"),
                format!(
                    "{} at scale {bias_scale} is {q_bias}, outside int32",
                    layer.bias(unit)
                ),
            ));
        }
        weight_scales.push(folded);
        bias_scales.push(bias_scale);
        biases.push(q_bias as i32);
    }
    // TFLite-Micro's two paths: one scale per channel computes the real
    // multiplier in double from the two float32 scales; one per tensor
    // (a single unit here) multiplies the float32 scales in float32 first.
    for &weight_scale in &weight_scales {
        let real = if outputs > 1 {
            f64::from(input.scale) * f64::from(weight_scale) / f64::from(pre_activation.scale)
        } else {
            f64::from(input.scale * weight_scale) / f64::from(pre_activation.scale)
        };
        multipliers.push(quantize_multiplier(real));
    }
    // The worst |accumulator| of each unit must fit int32, and so must its
    // left shift before the doubling high multiply.
    let max_offset_input = i64::from(127 - input.zero_point).max(i64::from(input.zero_point + 128));
    for unit in 0..outputs {
        let row = &weights[unit * inputs..(unit + 1) * inputs];
        let worst: i64 = row
            .iter()
            .map(|&w| i64::from(w).abs() * max_offset_input)
            .sum::<i64>()
            + i64::from(biases[unit]).abs();
        let shifted = worst << multipliers[unit].shift.clamp(0, 31);
        if worst > i64::from(i32::MAX) || shifted > i64::from(i32::MAX) {
            return Err(Error::invalid(
                SOURCE,
                format!("layers[{k}].accumulator[{unit}]"),
                format!(
                    "the worst-case accumulator {worst} (shifted left by {}) overflows int32",
                    multipliers[unit].shift.max(0)
                ),
            ));
        }
    }
    let tanh =
        TanhParams::prepare(pre_activation.scale, pre_activation.zero_point).map_err(|e| {
            let why = match e {
                TanhPrepareError::NotPositive => "is not positive",
                TanhPrepareError::TooSmall => "is below 2^-28, too small for the Q4.27 input",
                TanhPrepareError::TooLarge => "is 8 or more, too large for the Q4.27 input",
            };
            Error::invalid(
                SOURCE,
                format!("layers[{k}].pre_activation.scale"),
                format!("{} {why}", pre_activation.scale),
            )
        })?;
    let mut tanh_table = [0_i8; 256];
    for (i, entry) in tanh_table.iter_mut().enumerate() {
        *entry = tanh.eval((i as i32 - 128) as i8);
    }
    Ok(Int8Layer {
        inputs,
        outputs,
        weights,
        weight_scales,
        biases,
        bias_scales,
        input,
        pre_activation,
        multipliers,
        tanh,
        tanh_table,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::net::{Layer, TrainingSet, default_model};

    /// Max and RMS of `|int8 - f64|` over a `points`^3 grid of [-1, 1]^3.
    fn error_against_f64(network: &Network, int8: &Int8Network, points: usize) -> (f64, f64) {
        let mut counters = int8.counters();
        let (mut max, mut sum_sq, mut n) = (0.0_f64, 0.0, 0);
        let axis: Vec<f64> = (0..points)
            .map(|i| -1.0 + 2.0 * i as f64 / (points - 1) as f64)
            .collect();
        for &a in &axis {
            for &b in &axis {
                for &c in &axis {
                    let e = (int8.forward_f64([a, b, c], &mut counters)
                        - network.forward([a, b, c]))
                    .abs();
                    max = max.max(e);
                    sum_sq += e * e;
                    n += 1;
                }
            }
        }
        (max, (sum_sq / f64::from(n)).sqrt())
    }

    #[test]
    fn cube_calibration_beats_the_training_patterns() {
        let (_, network) = default_model().unwrap();
        let cube = quantise(&network, &Calibration::default()).unwrap();
        let patterns = Calibration::Points(
            TrainingSet::paper()
                .patterns
                .iter()
                .map(|p| p.inputs)
                .collect(),
        );
        let on_patterns = quantise(&network, &patterns).unwrap();
        let (cube_max, cube_rms) = error_against_f64(&network, &cube, 41);
        let (patterns_max, patterns_rms) = error_against_f64(&network, &on_patterns, 41);
        eprintln!(
            "41^3 grid: cube calibration max {cube_max:.4} rms {cube_rms:.5}; \
             training patterns max {patterns_max:.4} rms {patterns_rms:.5}"
        );
        // docs/mcu.md's table is this measurement (issue 29: the model
        // docs' numbers come from the binary); a digit changed fails.
        let rows = [
            format!("| cube [-1, 1]^3, 41^3 grid (default) | {cube_max:.4} | {cube_rms:.4} |"),
            format!("| the 333 training patterns only | {patterns_max:.3} | {patterns_rms:.3} |"),
        ];
        let page = include_str!("../../../docs/mcu.md");
        for row in &rows {
            assert!(page.contains(row.as_str()), "docs/mcu.md lacks {row}");
            let broken = row.replacen("| 0.", "| 1.", 1);
            assert!(!page.contains(broken.as_str()), "{broken}");
        }
        assert!(cube_max < 0.07, "{cube_max}");
        assert!(
            patterns_max > 2.0 * cube_max,
            "{patterns_max} vs {cube_max}"
        );
    }

    #[test]
    fn weights_biases_and_scales_follow_the_spec() {
        let (_, network) = default_model().unwrap();
        let q = quantise(&network, &Calibration::default()).unwrap();
        // Input over [-1, 1]: scale 2/255 in float32, zero point
        // round(-128 + 127.5) = -1 (half away from zero).
        assert_eq!(q.input().scale, (2.0_f64 / 255.0) as f32);
        assert_eq!(q.input().zero_point, -1);
        for (k, (l, f)) in q.layers().iter().zip(network.layers()).enumerate() {
            assert_eq!(l.per_channel(), f.outputs() > 1, "layer {k}");
            for unit in 0..l.outputs() {
                let row = &l.weights()[unit * l.inputs()..(unit + 1) * l.inputs()];
                // The largest magnitude maps to +-127 (symmetric).
                assert_eq!(
                    row.iter().map(|w| w.unsigned_abs()).max(),
                    Some(127),
                    "layer {k} unit {unit}"
                );
                // The folded scale is half the weight's: each int8 weight
                // times twice the scale is the f64 weight within half a step.
                let step = 2.0 * f64::from(l.weight_scales()[unit]);
                for (j, &w) in row.iter().enumerate() {
                    assert!((f64::from(w) * step - f.weight(unit, j)).abs() <= step / 2.0 + 1e-12);
                }
                assert_eq!(
                    l.bias_scales()[unit],
                    l.input().scale * l.weight_scales()[unit]
                );
                let b = f64::from(l.biases()[unit]) * f64::from(l.bias_scales()[unit]);
                assert!(
                    (b - f.bias(unit) / 2.0).abs()
                        <= f64::from(l.bias_scales()[unit]) / 2.0 + 1e-12
                );
            }
        }
        // Broken: without the fold the weight scales would be twice these.
        assert_ne!(
            q.layers()[0].weight_scales()[0],
            (network.layers()[0].rows()[0]
                .iter()
                .fold(0.0_f64, |m, w| m.max(w.abs()))
                / 127.0) as f32
        );
    }

    #[test]
    fn the_input_rule_rounds_half_away_and_clamps_beyond_the_range() {
        let p = QuantParams {
            scale: (2.0_f64 / 255.0) as f32,
            zero_point: -1,
        };
        // The float32 scale is a little above 2/255, so -1 / scale =
        // -127.49999.. -> -127, plus -1 = -128: no clamp, dequantised
        // -127 * scale = -0.996; +1 -> 127 - 1 = 126, also 0.996.
        assert_eq!(p.quantize(-1.0), (-128, false));
        assert!((p.dequantize(-128) - (-127.0 * 2.0 / 255.0)).abs() < 1e-7);
        assert_eq!(p.quantize(1.0), (126, false));
        // Beyond the representable [-0.996, 1.004] the clamp counts.
        assert_eq!(p.quantize(-1.01), (-128, true));
        assert_eq!(p.quantize(1.01), (127, true));
        // A tie: x / scale = 0.5 exactly -> 1 (away), + -1 = 0; ties to
        // even would give 0 + -1 = -1.
        let half_step = 0.5 * f64::from(p.scale);
        assert_eq!(p.quantize(half_step), (0, false));
        assert_eq!(
            (half_step / f64::from(p.scale)).round_ties_even() as i32 - 1,
            -1
        );
        assert_eq!(p.quantize(-half_step), (-2, false));
    }

    fn small_network(w: f64, b: f64) -> Network {
        let l1 = Layer::from_rows(&[vec![w, 0.5, -0.25], vec![0.1, -0.2, 0.3]], &[b, 0.0]).unwrap();
        let l2 = Layer::from_rows(&[vec![0.7, -0.4]], &[0.05]).unwrap();
        Network::from_layers(vec![l1, l2]).unwrap()
    }

    fn message(r: Result<Int8Network>) -> String {
        r.expect_err("must be refused").to_string()
    }

    #[test]
    fn bad_inputs_are_refused_naming_the_field() {
        let good = small_network(1.0, 0.1);
        assert!(quantise(&good, &Calibration::default()).is_ok());
        let zero_width = Calibration::Cube {
            low: 0.5,
            high: 0.5,
            points_per_axis: 5,
        };
        assert!(message(quantise(&good, &zero_width)).contains("calibration.range"));
        let one_point = Calibration::Points(vec![[0.25; 3]]);
        assert!(message(quantise(&good, &one_point)).contains("no width"));
        let zero_row = Network::from_layers(vec![
            Layer::from_rows(&[vec![0.0, 0.0, 0.0], vec![0.1, -0.2, 0.3]], &[0.0, 0.1]).unwrap(),
            Layer::from_rows(&[vec![0.7, -0.4]], &[0.05]).unwrap(),
        ])
        .unwrap();
        assert!(
            message(quantise(&zero_row, &Calibration::default())).contains("layers[0].weights[0]")
        );
        assert!(
            message(quantise(
                &small_network(f64::NAN, 0.0),
                &Calibration::default()
            ))
            .contains("layers[0].weights[0][0]")
        );
        // A bias of 1e9 at scale (2/255) * (1/254) is far outside int32.
        assert!(
            message(quantise(&small_network(1.0, 1e9), &Calibration::default()))
                .contains("layers[0].biases[0]")
        );
        let points = Calibration::Cube {
            low: -1.0,
            high: 1.0,
            points_per_axis: 1,
        };
        assert!(message(quantise(&good, &points)).contains("calibration.points_per_axis"));
    }

    #[test]
    fn the_kernel_table_is_the_kernel() {
        let (_, network) = default_model().unwrap();
        let q = quantise(&network, &Calibration::default()).unwrap();
        for l in q.layers() {
            for x in -128..=127_i8 {
                assert_eq!(
                    l.tanh_table[(i32::from(x) + 128) as usize],
                    l.tanh().eval(x)
                );
            }
        }
    }
}
