//! The analog model as the studies above the harness drive it, and nothing
//! more: a whole board of one chip instance ([`BoardInstance`]: an
//! [`Implementation`] with its own seed, age, read noise and programming),
//! the bare chips of one instance without board or host ([`BareInstance`],
//! for chip-in-the-loop training and the error budget), the forward pass
//! both share ([`ChipInLoop`]), and the part's effects one at a time
//! ([`effects_alone`]). Measuring and rendering live in `studies` and
//! `render`.

use super::AnalogArraySpec;
use super::board::{EtannBoard, build_board};
use super::circuit::ChipInstance;
pub use super::circuit::DriftCondition;
use super::mapping::plan;
use crate::Result;
use crate::hardware::Implementation;
use crate::hardware::host::Hosted;
use crate::hardware::part::ChipHeader;
use crate::hardware::part::Deployment;
use crate::net::Network;

/// The chips of one instance run module by module on conditioned inputs
/// (DAC, every layer, ADC), as chip-in-the-loop training sees them.
pub trait ChipInLoop {
    /// Conditioning modules programmed.
    fn modules(&self) -> usize;
    /// One module's network output (network units) on one conditioned
    /// input triplet; with `trace`, each layer's activations in network
    /// units (hidden ones read through the ADC).
    fn forward(
        &mut self,
        module: usize,
        inputs: [f64; 3],
        trace: Option<&mut Vec<Vec<f64>>>,
    ) -> f64;
    /// Programs `network` into the chips (the instance's own programming
    /// errors apply).
    fn program(&mut self, network: &Network) -> Result<()>;
}

/// A whole emulated board (host conditioning, DACs, chips, ADCs) of the
/// chip instance drawn from its own seed.
pub struct BoardInstance {
    board: Hosted<EtannBoard>,
}

impl BoardInstance {
    /// The board of `chip` for `deployment`, its instance drawn from `seed`
    /// (not `deployment.seed`).
    pub fn new(
        spec: &AnalogArraySpec,
        chip: &dyn ChipHeader,
        deployment: &Deployment,
        seed: u64,
    ) -> Result<Self> {
        let d = Deployment {
            seed,
            ..deployment.clone()
        };
        Ok(BoardInstance {
            board: build_board(spec, chip, None, &d)?,
        })
    }

    /// The board as an implementation the harness can run.
    pub fn implementation(&mut self) -> &mut dyn Implementation {
        &mut self.board
    }

    /// The instance's seed.
    pub fn seed(&self) -> u64 {
        self.board.accelerator().instance().seed()
    }

    /// Chips one deployment uses.
    pub fn chips_used(&self) -> usize {
        self.board.accelerator().mapping().chips
    }

    /// Array settles per step.
    pub fn passes_per_step(&self) -> usize {
        self.board.accelerator().mapping().phases
    }

    /// The placement of the networks, in one line.
    pub fn mapping_summary(&self) -> String {
        self.board.accelerator().mapping().summary()
    }

    /// The fraction of DAC conversions clipped since the counters were last
    /// reset.
    pub fn dac_clipped_fraction(&self) -> f64 {
        self.board.accelerator().dac_clipped_fraction()
    }

    /// Sets the drift condition (age, temperature, scale of the file's
    /// drift rates): the weights drift to it.
    pub fn set_drift(&mut self, condition: DriftCondition) {
        self.board
            .accelerator_mut()
            .instance_mut()
            .set_drift(condition);
    }

    /// Sets the time since programming (years): the weights drift to it.
    pub fn set_age(&mut self, age_years: f64) {
        self.board
            .accelerator_mut()
            .instance_mut()
            .set_age(age_years);
    }

    /// Restarts the read noise from the instance's seed, so that a repeated
    /// run draws the same noise.
    pub fn reset_noise(&mut self) {
        self.board.accelerator_mut().instance_mut().reset_noise();
    }
}

impl ChipInLoop for BoardInstance {
    fn modules(&self) -> usize {
        self.board.accelerator().instance().modules()
    }

    fn forward(
        &mut self,
        module: usize,
        inputs: [f64; 3],
        trace: Option<&mut Vec<Vec<f64>>>,
    ) -> f64 {
        self.board
            .accelerator_mut()
            .instance_mut()
            .forward(module, inputs, trace)
    }

    fn program(&mut self, network: &Network) -> Result<()> {
        self.board.accelerator_mut().instance_mut().program(network)
    }
}

/// The chips of one instance of `spec`, without board or host.
pub struct BareInstance {
    chips: ChipInstance,
}

impl BareInstance {
    /// `network` placed for `modules` modules on chips of `spec` (at most
    /// `chip`'s parts) and programmed into the instance of `seed`.
    pub fn new(
        spec: &AnalogArraySpec,
        chip: &dyn ChipHeader,
        network: &Network,
        modules: usize,
        seed: u64,
    ) -> Result<Self> {
        let mapping = plan(&network.shape(), modules, spec, chip.parts())?;
        Ok(BareInstance {
            chips: ChipInstance::new(spec, network, &mapping, seed)?,
        })
    }
}

impl ChipInLoop for BareInstance {
    fn modules(&self) -> usize {
        self.chips.modules()
    }

    fn forward(
        &mut self,
        module: usize,
        inputs: [f64; 3],
        trace: Option<&mut Vec<Vec<f64>>>,
    ) -> f64 {
        self.chips.forward(module, inputs, trace)
    }

    fn program(&mut self, network: &Network) -> Result<()> {
        self.chips.program(network)
    }
}

/// Each non-ideal effect of `spec` alone, the others ideal
/// ([`ideal_spec`]), then `all` of them (the spec itself): `(effect, spec)`
/// in that order.
pub fn effects_alone(spec: &AnalogArraySpec) -> Vec<(&'static str, AnalogArraySpec)> {
    let ideal = ideal_spec(spec);
    let mut cases: Vec<(&'static str, AnalogArraySpec)> = effects()
        .into_iter()
        .map(|(name, copy)| {
            let mut s = ideal.clone();
            copy(&mut s, spec);
            (name, s)
        })
        .collect();
    cases.push(("all", spec.clone()));
    cases
}

/// The spec with every non-ideality off: logistic curve, 52-bit weights and
/// converters, no noise, no mismatch, no nonlinearity, no drift.
pub fn ideal_spec(spec: &AnalogArraySpec) -> AnalogArraySpec {
    use super::TransferCurve;
    let mut s = spec.clone();
    s.weight_bits = 52;
    *s.transfer_curve = TransferCurve::Logistic;
    s.programming_error_sigma_fs = 0.0;
    s.programming_error_column_sigma_fs = 0.0;
    s.read_noise_sigma_swing = 0.0;
    s.neuron_gain_sigma = 0.0;
    s.input_offset_sigma = 0.0;
    s.multiplier_nonlinearity = 0.0;
    s.drift.decay_at_one_year = 0.0;
    s.drift.synapse_sigma_fs_at_one_year = 0.0;
    s.drift.column_sigma_fs_at_one_year = 0.0;
    s.dac.bits = 52;
    s.dac.noise_sigma_lsb = 0.0;
    s.adc.bits = 52;
    s.adc.noise_sigma_lsb = 0.0;
    s
}

/// Copies one effect from the chip file's spec (second) onto another.
pub type CopyEffect = fn(&mut AnalogArraySpec, &AnalogArraySpec);

/// The effects the ENOB budget and the error budget turns on one at a time: a name and how to
/// copy it from the chip file's spec onto the ideal one.
pub fn effects() -> Vec<(&'static str, CopyEffect)> {
    vec![
        ("weight quantisation", |s, f| s.weight_bits = f.weight_bits),
        ("programming error", |s, f| {
            s.programming_error_sigma_fs = f.programming_error_sigma_fs;
            s.programming_error_column_sigma_fs = f.programming_error_column_sigma_fs;
        }),
        ("read noise", |s, f| {
            s.read_noise_sigma_swing = f.read_noise_sigma_swing
        }),
        ("neuron gain", |s, f| {
            s.neuron_gain_sigma = f.neuron_gain_sigma
        }),
        ("input offset", |s, f| {
            s.input_offset_sigma = f.input_offset_sigma
        }),
        ("transfer curve", |s, f| {
            s.transfer_curve = f.transfer_curve.clone()
        }),
        ("multiplier nonlinearity", |s, f| {
            s.multiplier_nonlinearity = f.multiplier_nonlinearity
        }),
        ("dac", |s, f| s.dac = f.dac.clone()),
        ("adc", |s, f| s.adc = f.adc.clone()),
    ]
}

/// The drift model of `spec`, in words.
pub fn drift_model(spec: &AnalogArraySpec) -> String {
    format!(
        "{:?}: weights shrink by {} and shift randomly by sigma {} (per synapse) and {} (per column) of full scale at one year",
        spec.drift.law,
        spec.drift.decay_at_one_year,
        spec.drift.synapse_sigma_fs_at_one_year,
        spec.drift.column_sigma_fs_at_one_year,
    )
}
