//! One emulated chip instance (or board of them) with a network programmed
//! on it: the fixed-pattern effects drawn once from the instance's seed
//! (weight programming error, per-neuron sigmoid gain and offset, the
//! direction each synapse drifts in), the programmed weights at a given age,
//! the read noise drawn at every evaluation, and the DAC and ADC at the
//! board boundary.
//!
//! Arithmetic of one layer (normalised volts, see `docs/etann.md`):
//! ```text
//! s_i = sum_j W_ij v_j + bias_input * sum_r B_ir + n_i,
//!       n_i ~ N(0, (read_sigma * lsb)^2 * (sum_j v_j^2 + #bias rows * bias_input^2))
//! u_i = low + (high - low) / (1 + exp(-gain * (1 + e_i) * s_i)) + d_i (high - low)
//! ```
//! with `W`, `B` the programmed weights (quantised, plus programming error,
//! drifted, clamped to `+-weight_max`), `e_i`, `d_i` the neuron's gain and
//! offset errors. The network's bipolar activation is recovered as
//! `y = a u + c` with `a = 2 / (high - low)`, `c = -1 - a low`; the mapping
//! folds `a` and `c` into the next layer's weights and biases, so the chip
//! computes `f(x)` exactly when everything is ideal.
//!
//! Fixed-pattern draws are counter-based: the draw for a synapse depends
//! only on the instance seed and the synapse's chip, array, row and column,
//! so it does not change with the order of programming or evaluation.

use super::mapping::{ArrayKind, Mapping, Synapse};
use super::{AnalogArraySpec, DriftLaw, levels_per_side};
use crate::hardware::cost::Counters;
use crate::net::{Network, SplitMix64, TrainingSet};
use crate::{Error, Result};

/// A standard normal from a seeded generator (Box-Muller, cosine branch).
pub fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_unit(); // (0, 1]: ln never sees 0
    let u2 = rng.next_unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A 64-bit hash of `words` (SplitMix64's finaliser, chained).
fn hash(words: &[u64]) -> u64 {
    let mut h = 0x6A09_E667_F3BC_C909u64;
    for &w in words {
        h = SplitMix64::new(h ^ w).next_u64();
    }
    h
}

/// What a fixed-pattern draw is for (part of its hash).
#[derive(Clone, Copy)]
enum Draw {
    Programming = 1,
    Drift = 2,
    NeuronGain = 3,
    NeuronOffset = 4,
}

/// The fixed-pattern effects of one chip instance: standard normal draws,
/// scaled by the chip file's sigmas where they are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedPattern {
    seed: u64,
}

impl FixedPattern {
    /// The pattern of the instance with `seed`.
    pub fn new(seed: u64) -> Self {
        FixedPattern {
            seed: hash(&[seed, 0x5041_5454]),
        }
    }

    fn draw(&self, what: Draw, words: [u64; 4]) -> f64 {
        let mut r = SplitMix64::new(hash(&[
            self.seed,
            what as u64,
            words[0],
            words[1],
            words[2],
            words[3],
        ]));
        gaussian(&mut r)
    }

    fn synapse_words(s: Synapse) -> [u64; 4] {
        let array = match s.array {
            ArrayKind::Input => 0,
            ArrayKind::Feedback => 1,
        };
        [s.chip as u64, array, s.row as u64, s.column as u64]
    }

    /// Programming error of a synapse, in units of its sigma.
    pub fn programming_error(&self, s: Synapse) -> f64 {
        self.draw(Draw::Programming, Self::synapse_words(s))
    }

    /// Direction (and size, in sigmas) of a synapse's random drift.
    pub fn drift_direction(&self, s: Synapse) -> f64 {
        self.draw(Draw::Drift, Self::synapse_words(s))
    }

    /// Gain error of a neuron, in sigmas.
    pub fn neuron_gain(&self, chip: usize, column: usize) -> f64 {
        self.draw(Draw::NeuronGain, [chip as u64, column as u64, 0, 0])
    }

    /// Output offset of a neuron, in sigmas.
    pub fn neuron_offset(&self, chip: usize, column: usize) -> f64 {
        self.draw(Draw::NeuronOffset, [chip as u64, column as u64, 0, 0])
    }
}

/// `x` on the symmetric grid of `step` with `levels` per side: the
/// quantised value and whether it was clipped. Ties round away from zero.
pub fn quantise_symmetric(x: f64, step: f64, levels: f64) -> (f64, bool) {
    let k = (x / step).round();
    if k > levels {
        (levels * step, true)
    } else if k < -levels {
        (-levels * step, true)
    } else {
        (k * step, false)
    }
}

/// The age factor of the drift law at `age_years`.
fn age_factor(law: DriftLaw, age_years: f64) -> f64 {
    match law {
        DriftLaw::Linear => age_years,
        DriftLaw::SquareRoot => age_years.sqrt(),
    }
}

/// One programmed weight: its quantised target and its fixed-pattern draws.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cell {
    target: f64,
    programming_z: f64,
    drift_z: f64,
}

impl Cell {
    fn effective(&self, spec: &AnalogArraySpec, factor: f64) -> (f64, bool) {
        let lsb = spec.weight_lsb();
        let programmed = self.target + spec.programming_error_sigma_lsb * lsb * self.programming_z;
        let w = programmed * (1.0 - spec.drift.decay_per_year * factor)
            + spec.drift.random_sigma_per_year * factor * spec.weight_max * self.drift_z;
        // The floating-gate pair cannot store more than full scale.
        if w > spec.weight_max {
            (spec.weight_max, true)
        } else if w < -spec.weight_max {
            (-spec.weight_max, true)
        } else {
            (w, false)
        }
    }
}

/// One layer of one module on the array.
#[derive(Clone, Debug, PartialEq)]
struct CircuitLayer {
    inputs: usize,
    outputs: usize,
    cells: Vec<Cell>,
    bias_cells: Vec<Vec<Cell>>,
    /// `(programming, drift)` draws of every signal synapse, by unit.
    signal_z: Vec<(f64, f64)>,
    /// The same for every bias row of every unit.
    bias_z: Vec<Vec<(f64, f64)>>,
    /// Effective weights at the current age, by unit (`[i * inputs + j]`).
    weights: Vec<f64>,
    /// `bias_input * sum_r B_ir` at the current age.
    bias: Vec<f64>,
    gain: Vec<f64>,
    offset: Vec<f64>,
}

/// Out-of-range events, counted without string look-ups in the hot loop.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Tally {
    pub dac_clipped: u64,
    pub dac_conversions: u64,
    pub adc_clipped: u64,
    pub adc_conversions: u64,
    pub layer_saturations: Vec<u64>,
    pub program_clipped: u64,
    pub drift_clipped: u64,
}

impl Tally {
    pub(crate) fn counters(&self) -> Counters {
        let mut c = Counters::default();
        c.stage("dac").clipped = self.dac_clipped;
        c.stage("adc").clipped = self.adc_clipped;
        c.stage("program").clipped = self.program_clipped;
        c.stage("program").saturations = self.drift_clipped;
        for (l, &s) in self.layer_saturations.iter().enumerate() {
            c.stage(&format!("layer {}", l + 1)).saturations = s;
        }
        c
    }

    fn reset_run(&mut self) {
        self.dac_clipped = 0;
        self.dac_conversions = 0;
        self.adc_clipped = 0;
        self.adc_conversions = 0;
        for s in &mut self.layer_saturations {
            *s = 0;
        }
    }
}

/// A board of emulated chips with every module's network programmed on it.
#[derive(Clone, Debug)]
pub struct ChipInstance {
    spec: AnalogArraySpec,
    seed: u64,
    pattern: FixedPattern,
    noise: SplitMix64,
    age_years: f64,
    modules: Vec<Vec<CircuitLayer>>,
    pub(crate) tally: Tally,
    /// Scratch: chip-side values of the current layer's inputs and outputs.
    scratch_in: Vec<f64>,
    scratch_out: Vec<f64>,
}

/// The mean of every layer's inputs over the paper's 333 training inputs
/// with the f64 network: `means[l][j]` for input `j` of layer `l`.
fn input_means(network: &Network) -> Vec<Vec<f64>> {
    let set = TrainingSet::paper();
    let mut sums: Vec<Vec<f64>> = network
        .layers()
        .iter()
        .map(|l| vec![0.0; l.inputs()])
        .collect();
    for p in &set.patterns {
        let trace = network.forward_trace(p.inputs);
        for (l, sum) in sums.iter_mut().enumerate() {
            let input: &[f64] = if l == 0 { &p.inputs } else { &trace[l - 1] };
            for (s, x) in sum.iter_mut().zip(input) {
                *s += x;
            }
        }
    }
    let n = set.len() as f64;
    for sum in &mut sums {
        for s in sum.iter_mut() {
            *s /= n;
        }
    }
    sums
}

/// The affine map `y = a v + c` from a layer's chip-side inputs to the
/// network's activations: the DAC scaling for layer 1, the unipolar-to-
/// bipolar map of the sigmoid after.
pub fn input_affine(spec: &AnalogArraySpec, layer: usize) -> (f64, f64) {
    if layer == 0 {
        (spec.dac.range / spec.input_range, 0.0)
    } else {
        let a = 2.0 / (spec.output_high - spec.output_low);
        (a, -1.0 - a * spec.output_low)
    }
}

impl ChipInstance {
    /// Programs `network` for every module placed by `mapping` on an
    /// instance drawn from `seed`, at age 0.
    pub fn new(
        spec: &AnalogArraySpec,
        network: &Network,
        mapping: &Mapping,
        seed: u64,
    ) -> Result<Self> {
        let shape = network.shape();
        let mut modules = Vec::with_capacity(mapping.modules.len());
        let pattern = FixedPattern::new(seed);
        for p in &mapping.modules {
            if p.layers.len() != network.layers().len() {
                return Err(Error::Unsupported(format!(
                    "mapping for {} layers, network {shape:?}",
                    p.layers.len()
                )));
            }
            let mut layers = Vec::with_capacity(p.layers.len());
            for (l, (pl, nl)) in p.layers.iter().zip(network.layers()).enumerate() {
                if pl.columns.len() != nl.outputs() || pl.rows.len() != nl.inputs() {
                    return Err(Error::Unsupported(format!(
                        "mapping of layer {} does not match the network {shape:?}",
                        l + 1
                    )));
                }
                let gain = pl
                    .columns
                    .iter()
                    .map(|&c| {
                        spec.sigmoid_gain
                            * (1.0 + spec.neuron_gain_sigma * pattern.neuron_gain(p.chip, c))
                    })
                    .collect();
                let offset = pl
                    .columns
                    .iter()
                    .map(|&c| {
                        spec.neuron_offset_sigma
                            * (spec.output_high - spec.output_low)
                            * pattern.neuron_offset(p.chip, c)
                    })
                    .collect();
                let z = |s: Synapse| (pattern.programming_error(s), pattern.drift_direction(s));
                let mut signal_z = Vec::with_capacity(pl.columns.len() * pl.rows.len());
                let mut bias_z = Vec::with_capacity(pl.columns.len());
                for &column in &pl.columns {
                    let site = |row| Synapse {
                        chip: p.chip,
                        array: pl.array,
                        row,
                        column,
                    };
                    signal_z.extend(pl.rows.iter().map(|&r| z(site(r))));
                    bias_z.push(
                        (0..spec.bias_rows as usize)
                            .map(|r| z(site(spec.signal_rows as usize + r)))
                            .collect(),
                    );
                }
                layers.push(CircuitLayer {
                    inputs: nl.inputs(),
                    outputs: nl.outputs(),
                    cells: Vec::new(),
                    bias_cells: Vec::new(),
                    signal_z,
                    bias_z,
                    weights: Vec::new(),
                    bias: Vec::new(),
                    gain,
                    offset,
                });
            }
            modules.push(layers);
        }
        let mut instance = ChipInstance {
            spec: spec.clone(),
            seed,
            pattern,
            noise: SplitMix64::new(hash(&[seed, 0x4E4F_4953])),
            age_years: 0.0,
            modules,
            tally: Tally {
                layer_saturations: vec![0; shape.len() - 1],
                ..Tally::default()
            },
            scratch_in: vec![0.0; network.max_width()],
            scratch_out: vec![0.0; network.max_width()],
        };
        instance.program(network)?;
        Ok(instance)
    }

    /// The instance's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Its fixed-pattern draws.
    pub fn pattern(&self) -> &FixedPattern {
        &self.pattern
    }

    /// The spec it was built from.
    pub fn spec(&self) -> &AnalogArraySpec {
        &self.spec
    }

    /// Modules programmed.
    pub fn modules(&self) -> usize {
        self.modules.len()
    }

    /// Programs (or re-programs) `network` into every module: the targets
    /// are the network's weights folded with the affine maps and divided by
    /// the nominal gain, quantised to the weight grid; clipped weights are
    /// counted under `program`. Keeps the instance's fixed pattern and age.
    pub fn program(&mut self, network: &Network) -> Result<()> {
        let spec = self.spec.clone();
        let lsb = spec.weight_lsb();
        let levels = levels_per_side(spec.weight_bits);
        let mut clipped = 0u64;
        let means = input_means(network);
        for layers in &mut self.modules {
            for (l, (cl, nl)) in layers.iter_mut().zip(network.layers()).enumerate() {
                if cl.inputs != nl.inputs() || cl.outputs != nl.outputs() {
                    return Err(Error::Unsupported(format!(
                        "network layer {} is {}x{}, programmed as {}x{}",
                        l + 1,
                        nl.outputs(),
                        nl.inputs(),
                        cl.outputs,
                        cl.inputs
                    )));
                }
                let (a, c) = input_affine(&spec, l);
                let g = spec.sigmoid_gain;
                cl.cells.clear();
                cl.bias_cells.clear();
                let m = &means[l];
                for i in 0..cl.outputs {
                    // The bias cancels `c` times the weights as programmed
                    // and the rounding errors' effect at the inputs' mean
                    // (see `docs/etann.md` section 2): `correction` is
                    // `c sum_j w_q - sum_j (w_q - w) m_j`, in network units.
                    let mut correction = 0.0;
                    for (j, &mean) in m.iter().enumerate().take(cl.inputs) {
                        let w = nl.weight(i, j);
                        let (target, clip) = quantise_symmetric(a * w / g, lsb, levels);
                        let programmed = target * g / a;
                        correction += c * programmed - (programmed - w) * mean;
                        clipped += clip as u64;
                        let (programming_z, drift_z) = cl.signal_z[i * cl.inputs + j];
                        cl.cells.push(Cell {
                            target,
                            programming_z,
                            drift_z,
                        });
                    }
                    // The bias, split over bias rows: full-scale rows, then
                    // the remainder, so quantisation touches one row only.
                    let bias = (nl.bias(i) + correction) / g / spec.bias_input;
                    let full = spec.weight_max;
                    let mut rest = bias;
                    let mut cells = Vec::new();
                    for r in 0..spec.bias_rows as usize {
                        if rest.abs() <= 0.5 * lsb {
                            break; // nothing left the grid can hold
                        }
                        let (target, _) = quantise_symmetric(rest.clamp(-full, full), lsb, levels);
                        rest -= target;
                        let (programming_z, drift_z) = cl.bias_z[i][r];
                        cells.push(Cell {
                            target,
                            programming_z,
                            drift_z,
                        });
                    }
                    if rest.abs() > 0.5 * lsb {
                        clipped += 1;
                    }
                    cl.bias_cells.push(cells);
                }
            }
        }
        self.tally.program_clipped = clipped;
        self.set_age(self.age_years);
        Ok(())
    }

    /// Sets the time since programming, in years, and recomputes the
    /// effective weights; weights driven past full scale are counted under
    /// `program` (saturations).
    pub fn set_age(&mut self, age_years: f64) {
        let age_years = if age_years.is_finite() {
            age_years.max(0.0)
        } else {
            0.0
        };
        self.age_years = age_years;
        let factor = age_factor(self.spec.drift.law, age_years);
        let mut saturated = 0u64;
        for layers in &mut self.modules {
            for cl in layers.iter_mut() {
                cl.weights.clear();
                for cell in &cl.cells {
                    let (w, s) = cell.effective(&self.spec, factor);
                    saturated += s as u64;
                    cl.weights.push(w);
                }
                cl.bias.clear();
                for cells in &cl.bias_cells {
                    let mut b = 0.0;
                    for cell in cells {
                        let (w, s) = cell.effective(&self.spec, factor);
                        saturated += s as u64;
                        b += w;
                    }
                    cl.bias.push(b * self.spec.bias_input);
                }
            }
        }
        self.tally.drift_clipped = saturated;
    }

    /// The age set by [`ChipInstance::set_age`].
    pub fn age_years(&self) -> f64 {
        self.age_years
    }

    /// Restarts the read-noise stream from the instance's seed.
    pub fn reset_noise(&mut self) {
        self.noise = SplitMix64::new(hash(&[self.seed, 0x4E4F_4953]));
    }

    /// Restarts the read-noise stream from `seed` mixed with the instance's.
    pub fn reseed_noise(&mut self, seed: u64) {
        self.noise = SplitMix64::new(hash(&[self.seed, 0x4E4F_4953, seed]));
    }

    /// The DAC: a conditioned network input to the chip-side voltage, and
    /// whether it was clipped.
    pub fn dac(spec: &AnalogArraySpec, x: f64) -> (f64, bool) {
        let (q, clip) = quantise_symmetric(x, spec.dac_step(), levels_per_side(spec.dac.bits));
        (q * spec.input_range / spec.dac.range, clip)
    }

    /// The ADC: a neuron output voltage to the converted voltage, and
    /// whether it was clipped.
    pub fn adc(spec: &AnalogArraySpec, u: f64) -> (f64, bool) {
        let step = spec.adc_step();
        let codes = (2f64).powi(spec.adc.bits as i32) - 1.0;
        let k = ((u - spec.adc.low) / step).round();
        if k < 0.0 {
            (spec.adc.low, true)
        } else if k > codes {
            (spec.adc.low + codes * step, true)
        } else {
            (spec.adc.low + k * step, false)
        }
    }

    /// Standard deviation of the read noise on the summed input of `unit`
    /// of `layer` of `module` for chip-side inputs `v`.
    pub fn read_noise_sigma(&self, module: usize, layer: usize, unit: usize, v: &[f64]) -> f64 {
        let cl = &self.modules[module][layer];
        let rows = cl.bias_cells[unit].len() as f64;
        let power: f64 = v.iter().map(|x| x * x).sum::<f64>()
            + rows * self.spec.bias_input * self.spec.bias_input;
        self.spec.read_noise_sigma_lsb * self.spec.weight_lsb() * power.sqrt()
    }

    /// Summed inputs `s_i` (read noise included) of `layer` of `module` for
    /// chip-side inputs `v`, into `out`.
    pub fn summed_inputs(&mut self, module: usize, layer: usize, v: &[f64], out: &mut [f64]) {
        let spec_noise = self.spec.read_noise_sigma_lsb * self.spec.weight_lsb();
        let bias_power = self.spec.bias_input * self.spec.bias_input;
        let cl = &self.modules[module][layer];
        let input_power: f64 = v.iter().map(|x| x * x).sum();
        for (i, o) in out.iter_mut().enumerate().take(cl.outputs) {
            let w = &cl.weights[i * cl.inputs..(i + 1) * cl.inputs];
            let mut s = cl.bias[i];
            for (wij, vj) in w.iter().zip(v) {
                s += wij * vj;
            }
            if spec_noise > 0.0 {
                // Independent noise on every synapse current sums to one
                // Gaussian of the summed variance.
                let rows = cl.bias_cells[i].len() as f64;
                let sigma = spec_noise * (input_power + rows * bias_power).sqrt();
                s += sigma * gaussian(&mut self.noise);
            }
            *o = s;
        }
    }

    /// Neuron outputs `u_i` (volts) of `layer` of `module` from chip-side
    /// inputs `v`, into `out`; outputs past the rails are clamped and counted.
    fn layer_outputs(&mut self, module: usize, layer: usize, v: &[f64], out: &mut [f64]) {
        self.summed_inputs(module, layer, v, out);
        let (lo, hi) = (self.spec.output_low, self.spec.output_high);
        let cl = &self.modules[module][layer];
        let mut saturated = 0;
        for ((o, &gain), &offset) in out.iter_mut().zip(&cl.gain).zip(&cl.offset) {
            let x = gain * *o;
            let u = lo + (hi - lo) / (1.0 + (-x).exp()) + offset;
            *o = if u > hi {
                saturated += 1;
                hi
            } else if u < lo {
                saturated += 1;
                lo
            } else {
                u
            };
        }
        self.tally.layer_saturations[layer] += saturated;
    }

    /// One module's network on one conditioned input triplet: DAC, every
    /// layer, ADC; the network output in its own units. With `trace`, each
    /// layer's activations in network units are pushed (hidden ones read
    /// through the ADC, as chip-in-the-loop training reads them).
    pub fn forward(
        &mut self,
        module: usize,
        inputs: [f64; 3],
        trace: Option<&mut Vec<Vec<f64>>>,
    ) -> f64 {
        let spec = &self.spec;
        let mut v = std::mem::take(&mut self.scratch_in);
        let mut u = std::mem::take(&mut self.scratch_out);
        for (k, &x) in inputs.iter().enumerate() {
            let (volts, clip) = Self::dac(spec, x);
            self.tally.dac_clipped += clip as u64;
            v[k] = volts;
        }
        self.tally.dac_conversions += 3;
        let layers = self.modules[module].len();
        let mut n_in = 3;
        let mut trace = trace;
        for l in 0..layers {
            let n_out = self.modules[module][l].outputs;
            self.layer_outputs(module, l, &v[..n_in], &mut u[..n_out]);
            if let Some(t) = trace.as_deref_mut() {
                let (a, c) = input_affine(&self.spec, 1);
                t.push(
                    u[..n_out]
                        .iter()
                        .map(|&x| a * Self::adc(&self.spec, x).0 + c)
                        .collect(),
                );
            }
            std::mem::swap(&mut v, &mut u);
            n_in = n_out;
        }
        let (volts, clip) = Self::adc(&self.spec, v[0]);
        self.tally.adc_clipped += clip as u64;
        self.tally.adc_conversions += 1;
        let (a, c) = input_affine(&self.spec, 1);
        let y = a * volts + c;
        self.scratch_in = v;
        self.scratch_out = u;
        y
    }

    /// The programmed (quantised, pre-error) weights of `layer` of `module`
    /// in chip units, by unit, and the quantised bias-row sums.
    pub fn targets(&self, module: usize, layer: usize) -> (Vec<f64>, Vec<f64>) {
        let cl = &self.modules[module][layer];
        (
            cl.cells.iter().map(|c| c.target).collect(),
            cl.bias_cells
                .iter()
                .map(|cells| cells.iter().map(|c| c.target).sum::<f64>() * self.spec.bias_input)
                .collect(),
        )
    }

    /// The weights of `layer` of `module` as the network sees them: the
    /// effective chip weights unfolded (`g W / a`); for tests and reports.
    pub fn network_weights(&self, module: usize, layer: usize) -> Vec<f64> {
        let (a, _) = input_affine(&self.spec, layer);
        self.modules[module][layer]
            .weights
            .iter()
            .map(|w| w * self.spec.sigmoid_gain / a)
            .collect()
    }

    /// Counters since the last reset (programming clips stay until the next
    /// programming).
    pub fn counters(&self) -> Counters {
        self.tally.counters()
    }

    /// Zeroes the run counters (DAC, ADC, layers).
    pub fn reset_counters(&mut self) {
        self.tally.reset_run();
    }

    /// DAC conversions and how many were clipped since the last reset.
    pub fn dac_clipping(&self) -> (u64, u64) {
        (self.tally.dac_conversions, self.tally.dac_clipped)
    }

    /// Weights clipped at programming (past `weight_max`, or a bias past
    /// the bias rows).
    pub fn program_clipped(&self) -> u64 {
        self.tally.program_clipped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiser_rounds_and_clips() {
        assert_eq!(
            quantise_symmetric(0.26, 0.1, 3.0),
            (0.30000000000000004, false)
        );
        assert!(quantise_symmetric(-0.9, 0.1, 3.0).1);
        assert_eq!(quantise_symmetric(0.35, 0.1, 3.0).0, 0.30000000000000004);
    }

    #[test]
    fn gaussian_draws_have_unit_variance() {
        let mut r = SplitMix64::new(7);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| gaussian(&mut r)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
    }

    #[test]
    fn fixed_pattern_depends_only_on_seed_and_site() {
        let s = Synapse {
            chip: 1,
            array: ArrayKind::Feedback,
            row: 3,
            column: 9,
        };
        let a = FixedPattern::new(5);
        assert_eq!(
            a.programming_error(s),
            FixedPattern::new(5).programming_error(s)
        );
        assert_ne!(
            a.programming_error(s),
            FixedPattern::new(6).programming_error(s)
        );
        assert_ne!(a.programming_error(s), a.drift_direction(s));
    }
}
