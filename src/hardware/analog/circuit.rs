//! One emulated chip instance (or board of them) with a network programmed
//! on it: the fixed-pattern effects drawn once from the instance's seed
//! (weight programming error per synapse and per column, per-neuron gain
//! and input-referred offset, the directions each synapse and column drift
//! in), the programmed weights at a given age and temperature, the read
//! noise and converter noise drawn at every evaluation, and the DAC and ADC
//! at the board boundary.
//!
//! Arithmetic of one layer (normalised volts, see `docs/etann.md`; every
//! sigma is in physical units, none in weight LSBs):
//! ```text
//! m(v)  = v (1 - k (v / input_range)^2)                 synapse multiplier
//! s_i   = sum_j W_ij m(v_j) + sum_r B_ir m(bias_input)
//! x_i   = gain (1 + e_i) (s_i + o_i)
//! u_i   = low + (high - low) (T(x_i) + r z),   z ~ N(0, 1) at every read
//! W     = clamp(Q(target) + weight_max (p z_s + p_c z_c))   at programming
//! W(t)  = clamp(W (1 - decay f(t)) + weight_max (d z_d + d_c z_dc) f(t))
//! ```
//! with `Q` the weight grid of `weight_bits`, `T` the chip file's transfer
//! curve, `e_i ~ N(0, neuron_gain_sigma^2)`, `o_i = input_offset_sigma *
//! input_range * weight_max * z_o` (input-referred), `r` =
//! `read_noise_sigma_swing`, `p`, `p_c` the programming sigmas per synapse
//! and per column, `d`, `d_c` the drift sigmas at one year, `f(t)` the
//! drift law's age factor ([`drift_age_factor`]). The network's bipolar
//! activation is recovered as `y = a u + c` with `a = 2 / (high - low)`,
//! `c = -1 - a low`; the mapping folds `a` and `c` into the next layer's
//! weights and biases, so the chip computes `f(x)` exactly when everything
//! is ideal (logistic curve, no noise, no mismatch, fine grids).
//!
//! Build-time events (targets past the grid, biases past the bias rows,
//! programming error past full scale, drift past full scale at the current
//! age) are kept in [`ProgrammingClips`], apart from the run-time counters
//! (DAC, ADC, layer saturations) that [`ChipInstance::counters`] gives.
//!
//! Fixed-pattern draws are counter-based: the draw for a synapse depends
//! only on the instance seed and the synapse's chip, array, row and column,
//! so it does not change with the order of programming or evaluation.

use serde::Serialize;

use super::mapping::{ArrayKind, Mapping, Synapse};
use super::{AnalogArraySpec, DriftLaw, DriftSpec, TransferCurve, levels_per_side};
use crate::hardware::cost::Counters;
use crate::net::{Network, SplitMix64, TrainingSet};
use crate::{Error, Result};

mod curve;
mod kernel;
mod physics;

pub use curve::Curve;
use physics::*;
pub use physics::{
    BOLTZMANN_EV_PER_K, DriftCondition, FixedPattern, PROGRAM_HEADROOM_SIGMAS,
    age_for_drift_factor, arrhenius_factor, drift_age_factor, drifted_weight, gaussian,
    program_headroom, quantise_symmetric,
};

/// (target plus programming error, clamped) and its drift draws.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cell {
    target: f64,
    programmed: f64,
    drift_z: f64,
    drift_column_z: f64,
}

/// The standard-normal draws of one synapse: programming (own, column),
/// drift (own, column).
type Draws = [f64; 4];

impl Cell {
    /// Programs `target` with the draws `z`; whether programming error took
    /// it past full scale.
    fn new(spec: &AnalogArraySpec, target: f64, z: Draws) -> (Self, bool) {
        let raw = target
            + spec.weight_max
                * (spec.programming_error_sigma_fs * z[0]
                    + spec.programming_error_column_sigma_fs * z[1]);
        let programmed = raw.clamp(-spec.weight_max, spec.weight_max);
        (
            Cell {
                target,
                programmed,
                drift_z: z[2],
                drift_column_z: z[3],
            },
            programmed != raw,
        )
    }

    /// The weight at age factor `f`, and whether drift took it past full
    /// scale (the floating-gate pair cannot store more).
    fn at(&self, spec: &AnalogArraySpec, f: f64) -> (f64, bool) {
        if f == 0.0 {
            return (self.programmed, false);
        }
        let w = drifted_weight(spec, self.programmed, self.drift_z, self.drift_column_z, f);
        let c = w.clamp(-spec.weight_max, spec.weight_max);
        (c, c != w)
    }
}

/// One layer of one module on the array.
#[derive(Clone, Debug, PartialEq)]
struct CircuitLayer {
    inputs: usize,
    outputs: usize,
    cells: Vec<Cell>,
    bias_cells: Vec<Vec<Cell>>,
    /// Draws of every signal synapse, by unit (`[i * inputs + j]`).
    signal_z: Vec<Draws>,
    /// The same for every bias row of every unit.
    bias_z: Vec<Vec<Draws>>,
    /// Effective weights at the current drift, by unit (`[i * inputs + j]`).
    weights: Vec<f64>,
    /// The same by input (`[j * outputs + i]`): the summing loop runs over
    /// the units of one input, which the compiler vectorises while each
    /// unit's sum keeps its order (bias, then input 0, 1, ...).
    weights_by_input: Vec<f64>,
    /// `sum_r B_ir m(bias_input)` at the current drift.
    bias: Vec<f64>,
    /// `gain (1 + e_i)` of every unit's neuron.
    gain: Vec<f64>,
    /// Input-referred offset `o_i` of every unit's neuron, on the summed input.
    offset: Vec<f64>,
}

/// Out-of-range events at run time, counted without string look-ups in
/// the hot loop.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Tally {
    pub dac_clipped: u64,
    pub dac_conversions: u64,
    pub adc_clipped: u64,
    pub adc_conversions: u64,
    pub layer_saturations: Vec<u64>,
    /// `layer 1`, `layer 2`, ...: the counters' stage names, made once.
    pub layer_names: Vec<String>,
}

impl Tally {
    fn new(layers: usize) -> Self {
        Tally {
            layer_saturations: vec![0; layers],
            layer_names: (1..=layers).map(|l| format!("layer {l}")).collect(),
            ..Tally::default()
        }
    }

    pub(crate) fn counters(&self) -> Counters {
        let mut c = Counters::default();
        self.write_counters(&mut c);
        c
    }

    /// Writes the counters into `c` in place (no allocation once `c` has
    /// the stages).
    pub(crate) fn write_counters(&self, c: &mut Counters) {
        c.stage("dac").clipped = self.dac_clipped;
        c.stage("adc").clipped = self.adc_clipped;
        for (name, &s) in self.layer_names.iter().zip(&self.layer_saturations) {
            c.stage(name).saturations = s;
        }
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

/// What programming (and drift) could not store: build-time events, kept
/// apart from the run-time counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ProgrammingClips {
    /// Weights whose target lies past the weight grid (the network asks for
    /// more than full scale at this gain).
    pub targets_clipped: u64,
    /// Biases needing more than the column's bias rows hold.
    pub biases_clipped: u64,
    /// Weights the programming error took past full scale.
    pub programming_clipped: u64,
    /// Weights the drift at the current age took past full scale.
    pub drift_saturated: u64,
}

impl ProgrammingClips {
    /// Clips made when programming (not counting drift).
    pub fn at_programming(&self) -> u64 {
        self.targets_clipped + self.biases_clipped + self.programming_clipped
    }
}

/// A board of emulated chips with every module's network programmed on it.
#[derive(Clone, Debug)]
pub struct ChipInstance {
    spec: AnalogArraySpec,
    seed: u64,
    pattern: FixedPattern,
    curve: Curve,
    noise: SplitMix64,
    drift: DriftCondition,
    layer1_volts: f64,
    modules: Vec<Vec<CircuitLayer>>,
    pub(crate) tally: Tally,
    clips: ProgrammingClips,
    /// Scratch: chip-side values of the current layer's inputs and outputs,
    /// the multiplier outputs of its inputs and its read-noise draws.
    scratch_in: Vec<f64>,
    scratch_out: Vec<f64>,
    scratch_m: Vec<f64>,
    scratch_z: Vec<f64>,
    /// The synapse multiplier and the converters' constants, from `spec`.
    mul: kernel::Multiplier,
    conv: Converters,
}

/// The DAC's and ADC's constants, computed once from the spec with the
/// expressions [`ChipInstance::dac`] and [`ChipInstance::adc`] define.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Converters {
    dac_step: f64,
    dac_levels: f64,
    adc_step: f64,
    adc_codes: f64,
    adc_low: f64,
}

impl Converters {
    fn new(spec: &AnalogArraySpec) -> Self {
        Converters {
            dac_step: spec.dac_step(),
            dac_levels: levels_per_side(spec.dac.bits),
            adc_step: spec.adc_step(),
            adc_codes: (2f64).powi(spec.adc.bits as i32) - 1.0,
            adc_low: spec.adc.low,
        }
    }

    fn dac(&self, x: f64, noise_lsb: f64) -> (f64, bool) {
        let step = self.dac_step;
        quantise_symmetric(x + noise_lsb * step, step, self.dac_levels)
    }

    fn adc(&self, u: f64, noise_lsb: f64) -> (f64, bool) {
        let (step, codes, low) = (self.adc_step, self.adc_codes, self.adc_low);
        let k = round_half_away((u - low) / step + noise_lsb);
        if k < 0.0 {
            (low, true)
        } else if k > codes {
            (low + codes * step, true)
        } else {
            (low + k * step, false)
        }
    }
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
/// network's activations: the DAC scaling for layer 1 (its full-scale code
/// gives `layer1_volts`), the unipolar-to-bipolar map of the sigmoid after.
pub fn input_affine(spec: &AnalogArraySpec, layer: usize, layer1_volts: f64) -> (f64, f64) {
    if layer == 0 {
        (spec.dac.range / layer1_volts, 0.0)
    } else {
        let a = 2.0 / (spec.output_high - spec.output_low);
        (a, -1.0 - a * spec.output_low)
    }
}

/// The chip voltage the DAC's full scale is set to for `network`: the
/// smallest that lets the largest layer-1 weight reach `weight_max` minus
/// the programming headroom (so layer 1 uses the weight levels), at most
/// `input_range`.
pub fn layer1_volts(spec: &AnalogArraySpec, network: &Network) -> f64 {
    let largest = network
        .layers()
        .first()
        .map(|l| {
            l.weights_by_input()
                .iter()
                .fold(0.0f64, |m, w| m.max(w.abs()))
        })
        .unwrap_or(0.0);
    let usable = spec.weight_max - program_headroom(spec);
    let v = spec.dac.range * largest / (spec.sigmoid_gain * usable);
    if v > 0.0 && v.is_finite() {
        v.min(spec.input_range)
    } else {
        spec.input_range
    }
}

/// The refusal of weight `[i][j]` of layer `l` (0-based), `w` in network
/// units, whose target `a w / sigmoid_gain` lies past the weight grid.
fn weight_refused(
    spec: &AnalogArraySpec,
    l: usize,
    i: usize,
    j: usize,
    w: f64,
    a: f64,
    v1: f64,
) -> Error {
    let top = spec.weight_max * spec.sigmoid_gain / a;
    let scale = if l == 0 {
        format!("the DAC's range {} at {} chip volts", spec.dac.range, v1)
    } else {
        format!(
            "the previous layer's outputs {}..{} mapped to -1..1",
            spec.output_low, spec.output_high
        )
    };
    Error::invalid(
        "network",
        format!("layers[{l}].weights[{i}][{j}]"),
        format!(
            "{w}: past the analog weight grid at layer {}, unit {i}, input {j} (|w| at most {top}: weight_max {} x sigmoid_gain {} / {a} for {scale}); refused, not clipped (analog.saturate_weights: true clips it)",
            l + 1,
            spec.weight_max,
            spec.sigmoid_gain
        ),
    )
}

/// The refusal of bias `i` of layer `l` (0-based): the bias plus the
/// `correction` programming folds into it needs more than the `held` cell
/// units the bias rows hold.
fn bias_refused(
    spec: &AnalogArraySpec,
    l: usize,
    i: usize,
    bias: f64,
    correction: f64,
    held: f64,
) -> Error {
    let top = held * spec.sigmoid_gain * spec.bias_input;
    Error::invalid(
        "network",
        format!("layers[{l}].biases[{i}]"),
        format!(
            "{bias}: past what the {} bias rows hold at layer {}, unit {i} (the bias plus the folded correction {correction} must be within +-{top}: {held} x sigmoid_gain {} x bias_input {}); refused, not clipped (analog.saturate_weights: true clips it)",
            spec.bias_rows,
            l + 1,
            spec.sigmoid_gain,
            spec.bias_input
        ),
    )
}

impl ChipInstance {
    /// Programs `network` for every module placed by `mapping` on an
    /// instance drawn from `seed`, freshly programmed.
    pub fn new(
        spec: &AnalogArraySpec,
        network: &Network,
        mapping: &Mapping,
        seed: u64,
    ) -> Result<Self> {
        let shape = network.shape();
        let mut modules = Vec::with_capacity(mapping.modules.len());
        let pattern = FixedPattern::new(seed);
        let offset_scale = spec.input_offset_sigma * spec.input_range * spec.weight_max;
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
                    .map(|&c| offset_scale * pattern.neuron_offset(p.chip, c))
                    .collect();
                let mut signal_z = Vec::with_capacity(pl.columns.len() * pl.rows.len());
                let mut bias_z = Vec::with_capacity(pl.columns.len());
                for &column in &pl.columns {
                    let pc = pattern.programming_column(p.chip, pl.array, column);
                    let dc = pattern.drift_column(p.chip, pl.array, column);
                    let z = |row| {
                        let s = Synapse {
                            chip: p.chip,
                            array: pl.array,
                            row,
                            column,
                        };
                        [
                            pattern.programming_error(s),
                            pc,
                            pattern.drift_direction(s),
                            dc,
                        ]
                    };
                    signal_z.extend(pl.rows.iter().map(|&r| z(r)));
                    bias_z.push(
                        (0..spec.bias_rows as usize)
                            .map(|r| z(spec.signal_rows as usize + r))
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
                    weights_by_input: Vec::new(),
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
            curve: Curve::new(&spec.transfer_curve),
            noise: SplitMix64::new(hash(&[seed, 0x4E4F_4953])),
            drift: DriftCondition::fresh(spec),
            layer1_volts: spec.input_range,
            modules,
            tally: Tally::new(shape.len() - 1),
            clips: ProgrammingClips::default(),
            scratch_in: vec![0.0; network.max_width()],
            scratch_out: vec![0.0; network.max_width()],
            scratch_m: vec![0.0; network.max_width()],
            scratch_z: vec![0.0; network.max_width()],
            mul: kernel::Multiplier::new(spec.input_range, spec.multiplier_nonlinearity),
            conv: Converters::new(spec),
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

    /// The chip voltage of the DAC's full-scale code, chosen at programming
    /// by [`layer1_volts`] (at most `input_range`): conditioned inputs of
    /// `+-dac.range` reach the chip as `+-layer1_volts`.
    pub fn layer1_volts(&self) -> f64 {
        self.layer1_volts
    }

    /// Programs (or re-programs) `network` into every module: the targets
    /// are the network's weights folded with the affine maps and divided by
    /// the nominal gain, quantised to the weight grid, then written with
    /// the instance's programming error. The bias of a column is split
    /// over its bias rows, each at most `weight_max` minus the headroom
    /// ([`program_headroom`]) so that programming error cannot clip it.
    /// Keeps the instance's fixed pattern and drift condition. A weight
    /// past the grid or a bias past the bias rows is refused unless the
    /// spec's `saturate_weights` is set; then it is clipped, and what could
    /// not be stored is in [`ChipInstance::programming_clips`] (as are the
    /// weights the programming error took past full scale, never refused).
    pub fn program(&mut self, network: &Network) -> Result<()> {
        let spec = self.spec.clone();
        let lsb = spec.weight_lsb();
        let levels = levels_per_side(spec.weight_bits);
        let usable = spec.weight_max - program_headroom(&spec);
        // The largest level a bias row is given: below the headroom, at
        // least one step.
        let row_max = ((usable / lsb).floor().min(levels)).max(1.0) * lsb;
        let mut clips = ProgrammingClips::default();
        let means = input_means(network);
        let v1 = layer1_volts(&spec, network);
        let g = spec.sigmoid_gain;
        for (module, layers) in self.modules.iter_mut().enumerate() {
            // Every module holds the same network: the refusals are checked
            // on the first.
            let refuse = module == 0 && !spec.saturate_weights;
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
                let (a, c) = input_affine(&spec, l, v1);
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
                        if clip && refuse {
                            return Err(weight_refused(&spec, l, i, j, w, a, v1));
                        }
                        let programmed = target * g / a;
                        correction += c * programmed - (programmed - w) * mean;
                        clips.targets_clipped += clip as u64;
                        let (cell, pclip) =
                            Cell::new(&spec, target, cl.signal_z[i * cl.inputs + j]);
                        clips.programming_clipped += pclip as u64;
                        cl.cells.push(cell);
                    }
                    // The bias, split over bias rows: rows at the largest
                    // level below the headroom, then the remainder, so
                    // quantisation touches one row only.
                    let bias = (nl.bias(i) + correction) / g / spec.bias_input;
                    let mut rest = bias;
                    let mut cells = Vec::new();
                    for r in 0..spec.bias_rows as usize {
                        if rest.abs() <= 0.5 * lsb {
                            break; // nothing left the grid can hold
                        }
                        let (target, _) =
                            quantise_symmetric(rest.clamp(-row_max, row_max), lsb, levels);
                        rest -= target;
                        let (cell, pclip) = Cell::new(&spec, target, cl.bias_z[i][r]);
                        clips.programming_clipped += pclip as u64;
                        cells.push(cell);
                    }
                    if rest.abs() > 0.5 * lsb {
                        if refuse {
                            let held = f64::from(spec.bias_rows) * row_max;
                            return Err(bias_refused(&spec, l, i, nl.bias(i), correction, held));
                        }
                        clips.biases_clipped += 1;
                    }
                    cl.bias_cells.push(cells);
                }
            }
        }
        self.layer1_volts = v1;
        self.clips = clips;
        let drift = self.drift;
        self.set_drift(drift);
        Ok(())
    }

    /// Sets the time since programming, in years, at the chip file's
    /// operating temperature and drift rates, and recomputes the effective
    /// weights (see [`ChipInstance::set_drift`]).
    pub fn set_age(&mut self, age_years: f64) {
        self.set_drift(DriftCondition {
            age_years,
            ..DriftCondition::fresh(&self.spec)
        });
    }

    /// Sets the drift condition (age, temperature, rate scale) and
    /// recomputes the effective weights; weights driven past full scale
    /// are counted in [`ProgrammingClips::drift_saturated`]. A negative or
    /// non-finite age counts as fresh, a negative scale as none.
    pub fn set_drift(&mut self, condition: DriftCondition) {
        let mut condition = condition;
        if !(condition.age_years.is_finite() && condition.age_years > 0.0) {
            condition.age_years = 0.0;
        }
        if !(condition.rate_scale.is_finite() && condition.rate_scale > 0.0) {
            condition.rate_scale = 0.0;
        }
        if !condition.temperature_c.is_finite() {
            condition.temperature_c = self.spec.drift.operating_temperature_c;
        }
        self.drift = condition;
        let f = drift_age_factor(
            &self.spec.drift,
            condition.age_years,
            condition.temperature_c,
        ) * condition.rate_scale;
        let bias_m = self.multiplier(self.spec.bias_input);
        let mut saturated = 0u64;
        for layers in &mut self.modules {
            for cl in layers.iter_mut() {
                cl.weights.clear();
                for cell in &cl.cells {
                    let (w, s) = cell.at(&self.spec, f);
                    saturated += s as u64;
                    cl.weights.push(w);
                }
                cl.weights_by_input.clear();
                for j in 0..cl.inputs {
                    cl.weights_by_input
                        .extend((0..cl.outputs).map(|i| cl.weights[i * cl.inputs + j]));
                }
                cl.bias.clear();
                for cells in &cl.bias_cells {
                    let mut b = 0.0;
                    for cell in cells {
                        let (w, s) = cell.at(&self.spec, f);
                        saturated += s as u64;
                        b += w;
                    }
                    cl.bias.push(b * bias_m);
                }
            }
        }
        self.clips.drift_saturated = saturated;
    }

    /// The age set by [`ChipInstance::set_age`] or
    /// [`ChipInstance::set_drift`].
    pub fn age_years(&self) -> f64 {
        self.drift.age_years
    }

    /// The current drift condition.
    pub fn drift_condition(&self) -> DriftCondition {
        self.drift
    }

    /// Restarts the noise stream (read noise, converter noise) from the
    /// instance's seed.
    pub fn reset_noise(&mut self) {
        self.noise = SplitMix64::new(hash(&[self.seed, 0x4E4F_4953]));
    }

    /// Restarts the noise stream from `seed` mixed with the instance's.
    pub fn reseed_noise(&mut self, seed: u64) {
        self.noise = SplitMix64::new(hash(&[self.seed, 0x4E4F_4953, seed]));
    }

    /// The synapse multiplier's output for an input of `v` volts and a unit
    /// weight: `v (1 - k (v / input_range)^2)`.
    pub fn multiplier(&self, v: f64) -> f64 {
        self.mul.eval(v)
    }

    /// The DAC: a conditioned network input, with `noise_lsb` DAC LSBs of
    /// noise added before rounding, to the quantised input in the same
    /// units, and whether it was clipped. The chip sees it times
    /// `layer1_volts / dac.range`.
    pub fn dac(spec: &AnalogArraySpec, x: f64, noise_lsb: f64) -> (f64, bool) {
        Converters::new(spec).dac(x, noise_lsb)
    }

    /// The ADC: a neuron output voltage, with `noise_lsb` ADC LSBs of noise
    /// added before rounding, to the converted voltage, and whether it was
    /// clipped.
    pub fn adc(spec: &AnalogArraySpec, u: f64, noise_lsb: f64) -> (f64, bool) {
        Converters::new(spec).adc(u, noise_lsb)
    }

    fn draw(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            sigma * gaussian(&mut self.noise)
        } else {
            0.0
        }
    }

    /// Standard deviation of a neuron's output noise, volts.
    pub fn read_noise_sigma(&self) -> f64 {
        self.spec.read_noise_sigma_swing * (self.spec.output_high - self.spec.output_low)
    }

    /// Summed inputs `s_i` (before offset and gain) of `layer` of `module`
    /// for chip-side inputs `v`, into `out`.
    pub fn summed_inputs(&mut self, module: usize, layer: usize, v: &[f64], out: &mut [f64]) {
        let m = &mut self.scratch_m[..v.len()];
        kernel::multipliers(v, m, &self.mul);
        let cl = &self.modules[module][layer];
        let n = cl.outputs;
        kernel::layer_sums(&cl.bias[..n], &cl.weights_by_input, m, &mut out[..n]);
    }

    /// Neuron outputs `u_i` (volts, read noise included) of `layer` of
    /// `module` from chip-side inputs `v`, into `out`; outputs past the
    /// rails are clamped and counted.
    pub fn neuron_outputs(&mut self, module: usize, layer: usize, v: &[f64], out: &mut [f64]) {
        self.summed_inputs(module, layer, v, out);
        let (lo, hi) = (self.spec.output_low, self.spec.output_high);
        let noise = self.spec.read_noise_sigma_swing;
        let cl = &self.modules[module][layer];
        let n = cl.outputs;
        let (out, gain, offset) = (&mut out[..n], &cl.gain[..n], &cl.offset[..n]);
        // In passes, so that each loop is one kind of work: the curve's
        // evaluations are independent of each other, the noise draws one
        // chain through the stream (in the units' order, as before).
        self.curve.eval_layer(gain, offset, out);
        let z = &mut self.scratch_z[..n];
        kernel::fill_noise(&mut self.noise, noise, z);
        let saturated = kernel::read_out(lo, hi, z, out);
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
        let mut v = std::mem::take(&mut self.scratch_in);
        let mut u = std::mem::take(&mut self.scratch_out);
        let to_volts = self.layer1_volts / self.spec.dac.range;
        for (k, &x) in inputs.iter().enumerate() {
            let z = self.draw(self.spec.dac.noise_sigma_lsb);
            let (q, clip) = self.conv.dac(x, z);
            self.tally.dac_clipped += clip as u64;
            v[k] = q * to_volts;
        }
        self.tally.dac_conversions += 3;
        let layers = self.modules[module].len();
        let mut n_in = 3;
        let mut trace = trace;
        let (a, c) = input_affine(&self.spec, 1, self.layer1_volts);
        for l in 0..layers {
            let n_out = self.modules[module][l].outputs;
            self.neuron_outputs(module, l, &v[..n_in], &mut u[..n_out]);
            if let Some(t) = trace.as_deref_mut() {
                let mut row = Vec::with_capacity(n_out);
                for &x in &u[..n_out] {
                    let z = self.draw(self.spec.adc.noise_sigma_lsb);
                    row.push(a * self.conv.adc(x, z).0 + c);
                }
                t.push(row);
            }
            std::mem::swap(&mut v, &mut u);
            n_in = n_out;
        }
        let z = self.draw(self.spec.adc.noise_sigma_lsb);
        let (volts, clip) = self.conv.adc(v[0], z);
        self.tally.adc_clipped += clip as u64;
        self.tally.adc_conversions += 1;
        let y = a * volts + c;
        self.scratch_in = v;
        self.scratch_out = u;
        y
    }

    /// The quantised targets of `layer` of `module` in chip units, by unit
    /// (`[i * inputs + j]`), and the quantised bias-row sums times
    /// `bias_input`.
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

    /// The quantised targets of every bias row of every unit of `layer` of
    /// `module`, chip units.
    pub fn bias_row_targets(&self, module: usize, layer: usize) -> Vec<Vec<f64>> {
        self.modules[module][layer]
            .bias_cells
            .iter()
            .map(|cells| cells.iter().map(|c| c.target).collect())
            .collect()
    }

    /// The effective signal weights of `layer` of `module` at the current
    /// drift, chip units, by unit (`[i * inputs + j]`).
    pub fn chip_weights(&self, module: usize, layer: usize) -> &[f64] {
        &self.modules[module][layer].weights
    }

    /// The effective weight of every bias row of every unit of `layer` of
    /// `module` at the current drift, chip units.
    pub fn bias_row_weights(&self, module: usize, layer: usize) -> Vec<Vec<f64>> {
        let f = drift_age_factor(
            &self.spec.drift,
            self.drift.age_years,
            self.drift.temperature_c,
        ) * self.drift.rate_scale;
        self.modules[module][layer]
            .bias_cells
            .iter()
            .map(|cells| cells.iter().map(|c| c.at(&self.spec, f).0).collect())
            .collect()
    }

    /// The gains `gain (1 + e_i)` of the neurons of `layer` of `module`.
    pub fn neuron_gains(&self, module: usize, layer: usize) -> &[f64] {
        &self.modules[module][layer].gain
    }

    /// The input-referred offsets `o_i` of the neurons of `layer` of
    /// `module`, on the summed input (chip units).
    pub fn neuron_offsets(&self, module: usize, layer: usize) -> &[f64] {
        &self.modules[module][layer].offset
    }

    /// The weights of `layer` of `module` as the network sees them: the
    /// effective chip weights unfolded (`g W / a`); for tests and reports.
    pub fn network_weights(&self, module: usize, layer: usize) -> Vec<f64> {
        let (a, _) = input_affine(&self.spec, layer, self.layer1_volts);
        self.modules[module][layer]
            .weights
            .iter()
            .map(|w| w * self.spec.sigmoid_gain / a)
            .collect()
    }

    /// Run-time counters since the last reset (DAC, ADC, layers); the
    /// build-time clips are in [`ChipInstance::programming_clips`].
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

    /// What programming and the current drift could not store.
    pub fn programming_clips(&self) -> ProgrammingClips {
        self.clips
    }

    /// Weights clipped when programmed (targets past the grid, biases past
    /// the bias rows, programming error past full scale), drift not
    /// counted.
    pub fn program_clipped(&self) -> u64 {
        self.clips.at_programming()
    }

    /// The largest number of weight levels a signal weight of `layer` uses
    /// over every module, against the levels per side of the grid.
    pub fn levels_used(&self, layer: usize) -> (u64, u64) {
        let lsb = self.spec.weight_lsb();
        let used = self
            .modules
            .iter()
            .flat_map(|m| m[layer].cells.iter())
            .map(|c| (c.target.abs() / lsb).round() as u64)
            .max()
            .unwrap_or(0);
        (used, levels_per_side(self.spec.weight_bits) as u64)
    }
}

#[cfg(test)]
mod tests;
