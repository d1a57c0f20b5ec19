//! The board: the chips of a [`Mapping`] with their DACs and ADCs, as a
//! [`NeuralAccelerator`] that the host adapter turns into an
//! [`Implementation`](crate::hardware::Implementation).
//!
//! Timing of one step (every chip works in parallel, all in lockstep, so a
//! stage lasts as long as on the busiest chip):
//! ```text
//! dac load   host writes every DAC code over the bus   words x host_io_cycles_per_word
//! dac        conversions, dac.channels at a time        ceil(inputs/chip / channels) x conversion_time
//! layer 1    input array settles                        layer_time
//! hold 1     outputs into the sample-and-hold buffers   hold_time
//! layer 2    feedback array settles                     layer_time
//! ...        (one hold and one feedback settle per further layer)
//! adc        conversions, adc.channels at a time        ceil(outputs/chip / channels) x conversion_time
//! adc read   host reads every result over the bus       words x host_io_cycles_per_word
//! ```
//! The host's conditioning stages come before and after (see
//! [`crate::hardware::host`]).

use std::path::Path;

use super::AnalogArraySpec;
use super::circuit::ChipInstance;
use super::mapping::{Mapping, plan};
use crate::hardware::cost::{Counters, Stage, StepCost};
use crate::hardware::host::{HostSpec, Hosted, NeuralAccelerator};
use crate::hardware::implementation::{ImplementationInfo, Tolerance};
use crate::hardware::part::{ChipHeader, Deployment};
use crate::net::{Network, TrainingSet};
use crate::{Error, Result};

/// The chips of a deployment on their board.
#[derive(Clone, Debug)]
pub struct EtannBoard {
    info: ImplementationInfo,
    mapping: Mapping,
    instance: ChipInstance,
    stages: Vec<Stage>,
    counters: Counters,
}

/// The stages of one step for `mapping` on `spec` with `host` moving the
/// words (see the module documentation).
pub fn step_stages(spec: &AnalogArraySpec, mapping: &Mapping, host: &HostSpec) -> Vec<Stage> {
    let inputs: usize = mapping.input_rows_used.iter().sum();
    let outputs: usize = mapping.outputs_read.iter().sum();
    let max_in = mapping.input_rows_used.iter().copied().max().unwrap_or(0);
    let max_out = mapping.outputs_read.iter().copied().max().unwrap_or(0);
    let io = spec.host_io_cycles_per_word as u64;
    let mut stages = vec![
        Stage::from_cycles("dac load", "host", io * inputs as u64, host.clock_hz),
        Stage::from_seconds(
            "dac",
            "board",
            max_in.div_ceil(spec.dac.channels as usize) as f64 * spec.dac.conversion_time_s,
            0,
        ),
    ];
    for phase in 1..=mapping.phases {
        if phase > 1 {
            stages.push(Stage::from_seconds(
                format!("hold {}", phase - 1),
                "etann",
                spec.hold_time_s,
                0,
            ));
        }
        stages.push(Stage::from_seconds(
            format!("layer {phase}"),
            "etann",
            spec.layer_time_s,
            0,
        ));
    }
    stages.push(Stage::from_seconds(
        "adc",
        "board",
        max_out.div_ceil(spec.adc.channels as usize) as f64 * spec.adc.conversion_time_s,
        0,
    ));
    stages.push(Stage::from_cycles(
        "adc read",
        "host",
        io * outputs as u64,
        host.clock_hz,
    ));
    stages
}

/// The tolerance the model declares against the f64 reference on
/// noise-free scenarios, from the chip file's precision and non-idealities.
///
/// The network's output error is measured on the paper's 333 training
/// inputs for this instance (quantisation, mismatch, read noise; RMS and
/// maximum over three noise draws) and doubled. A position error is that
/// output error times `rho`; in % of a working range of at least
/// `MIN_RANGE_IN_RHO = 16` times `rho` it is at most
/// `2 * err * 100 / 16`. The assumption holds with room to spare for the
/// project's scenarios (their working ranges are 28 to 720 times the
/// position `rho` their inputs need); a scenario spanning less can exceed
/// the tolerance. Floors of 1e-6 % cover the ideal settings.
fn declared_tolerance(instance: &mut ChipInstance, network: &Network) -> Tolerance {
    let set = TrainingSet::paper();
    let (mut sum_sq, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
    for draw in 0..3u64 {
        instance.reseed_noise(0x7E57 + draw);
        for p in &set.patterns {
            let e = (instance.forward(0, p.inputs, None) - network.forward(p.inputs)).abs();
            sum_sq += e * e;
            max = max.max(e);
            n += 1;
        }
    }
    instance.reset_noise();
    instance.reset_counters();
    let rms = (sum_sq / n as f64).sqrt();
    const MIN_RANGE_IN_RHO: f64 = 16.0;
    Tolerance {
        position_rms_pct: (2.0 * rms / MIN_RANGE_IN_RHO * 100.0).max(1e-6),
        position_max_pct: (2.0 * max / MIN_RANGE_IN_RHO * 100.0).max(1e-6),
        exact: false,
    }
}

impl EtannBoard {
    /// Plans, draws the instance of `seed` and programs `network` for
    /// `modules` modules.
    pub fn new(
        spec: &AnalogArraySpec,
        chip: &dyn ChipHeader,
        path: Option<&Path>,
        network: &Network,
        modules: usize,
        seed: u64,
        host: &HostSpec,
    ) -> Result<Self> {
        let mapping = plan(&network.shape(), modules, spec, chip.parts())?;
        let mut instance = ChipInstance::new(spec, network, &mapping, seed)?;
        let tolerance = declared_tolerance(&mut instance, network);
        let mut notes = vec![mapping.summary()];
        let synapses = network
            .layers()
            .iter()
            .map(|l| l.inputs() * l.outputs())
            .sum::<usize>()
            * modules;
        notes.push(format!(
            "programming {synapses} signal synapses takes {:.3} s at {} s per write/verify (not part of a step)",
            synapses as f64 * spec.weight_write_time_s,
            spec.weight_write_time_s
        ));
        let clips = instance.programming_clips();
        if clips.at_programming() > 0 {
            notes.push(format!(
                "warning: {} weights or biases could not be stored when programmed ({} targets past the grid of weight_max {} at sigmoid gain {}, {} biases past the {} bias rows, {} weights taken past full scale by programming error); build-time clips, not counted with the run-time saturations",
                clips.at_programming(),
                clips.targets_clipped,
                spec.weight_max,
                spec.sigmoid_gain,
                clips.biases_clipped,
                spec.bias_rows,
                clips.programming_clipped
            ));
        }
        let trained_range = TrainingSet::paper()
            .patterns
            .iter()
            .flat_map(|p| p.inputs)
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let (used, levels) = instance.levels_used(0);
        let volts = instance.layer1_volts();
        notes.push(format!(
            "layer-1 input scale: conditioned inputs of +-{} (the DAC full scale) reach the chip as +-{volts:.4} of its +-{} input range, so the largest layer-1 weight uses {used} of {levels} levels; the +-{trained_range:.4} the network was trained on spans +-{:.4}",
            spec.dac.range,
            spec.input_range,
            trained_range * volts / spec.dac.range
        ));
        if spec.dac.range < trained_range {
            notes.push(format!(
                "warning: the DAC range +-{} is smaller than the +-{trained_range} the network was trained on: larger conditioned inputs are clipped (counted under 'dac'; the studies report the clipped fraction)",
                spec.dac.range
            ));
        }
        let info = ImplementationInfo {
            name: chip.name().to_string(),
            chip_file: path.map(Path::to_path_buf),
            kind: AnalogArraySpec::IMPLEMENTATION,
            parts: mapping.chips,
            precision: format!(
                "analog sums; {}-bit weights (+-{}), {}-bit DAC (+-{}), {}-bit ADC ({}..{}); programming error {} + column {} of full scale, read noise {} of the swing, gain sigma {}, input offset {} of the input range, multiplier compression {}",
                spec.weight_bits,
                spec.weight_max,
                spec.dac.bits,
                spec.dac.range,
                spec.adc.bits,
                spec.adc.low,
                spec.adc.high,
                spec.programming_error_sigma_fs,
                spec.programming_error_column_sigma_fs,
                spec.read_noise_sigma_swing,
                spec.neuron_gain_sigma,
                spec.input_offset_sigma,
                spec.multiplier_nonlinearity
            ),
            tolerance,
            notes,
        };
        let stages = step_stages(spec, &mapping, host);
        Ok(EtannBoard {
            info,
            mapping,
            instance,
            stages,
            counters: Counters::default(),
        })
    }

    /// The placement.
    pub fn mapping(&self) -> &Mapping {
        &self.mapping
    }

    /// The emulated chips.
    pub fn instance(&self) -> &ChipInstance {
        &self.instance
    }

    /// Mutable access to the emulated chips (age, re-programming).
    pub fn instance_mut(&mut self) -> &mut ChipInstance {
        &mut self.instance
    }

    /// What programming (and the current drift) could not store:
    /// build-time events, apart from the run-time counters.
    pub fn programming_clips(&self) -> super::circuit::ProgrammingClips {
        self.instance.programming_clips()
    }

    /// The fraction of DAC conversions clipped since the last reset.
    pub fn dac_clipped_fraction(&self) -> f64 {
        let (n, c) = self.instance.dac_clipping();
        if n == 0 { 0.0 } else { c as f64 / n as f64 }
    }

    /// The stages of one step.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }
}

impl NeuralAccelerator for EtannBoard {
    fn info(&self) -> &ImplementationInfo {
        &self.info
    }

    fn modules(&self) -> usize {
        self.instance.modules()
    }

    fn evaluate(
        &mut self,
        inputs: &[[f64; 3]],
        outputs: &mut [f64],
        cost: &mut StepCost,
    ) -> Result<()> {
        for (m, (x, y)) in inputs.iter().zip(outputs.iter_mut()).enumerate() {
            *y = self.instance.forward(m, *x, None);
        }
        for s in &self.stages {
            cost.push(s.clone());
        }
        self.instance.tally.write_counters(&mut self.counters);
        Ok(())
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset_counters(&mut self) {
        self.instance.reset_counters();
        self.counters = self.instance.counters();
    }
}

/// The board for `deployment` with the chip file's host doing the
/// conditioning; the instance is drawn from `deployment.seed`.
pub fn build_board(
    spec: &AnalogArraySpec,
    chip: &dyn ChipHeader,
    path: Option<&Path>,
    deployment: &Deployment,
) -> Result<Hosted<EtannBoard>> {
    let host = chip.host().cloned().ok_or_else(|| {
        Error::invalid(
            path.map_or(chip.name().to_string(), |p| p.display().to_string()),
            "host",
            "the analog array needs a host processor for the conditioning modules: add `host: Some((...))`",
        )
    })?;
    let board = EtannBoard::new(
        spec,
        chip,
        path,
        &deployment.network,
        deployment.kind.modules(),
        deployment.seed,
        &host,
    )?;
    Hosted::new(
        board,
        host,
        deployment.kind,
        deployment.rho.clone(),
        deployment.period,
    )
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The shipped chip file's numbers, for unit tests.
    pub(crate) fn spec() -> AnalogArraySpec {
        let chip = crate::hardware::chip_file::ChipFile::parse(
            include_str!("../../../chips/intel-80170nx.ron"),
            std::path::Path::new("intel-80170nx.ron"),
        )
        .expect("the shipped chip file parses");
        match chip.part {
            crate::hardware::chip_file::Part::AnalogArray(s) => s,
            _ => panic!("the shipped ETANN file is an analog array"),
        }
    }

    #[test]
    fn stages_follow_the_mapping() {
        let s = spec();
        let m = plan(
            &[3, 20, 20, 1],
            9,
            &s,
            crate::hardware::part::Parts::AsNeeded(8),
        )
        .unwrap();
        let host = HostSpec {
            name: "h".into(),
            clock_hz: 33e6,
            add_cycles: 10,
            mul_cycles: 16,
            memory_cycles: 4,
            module_overhead_cycles: 30,
        };
        let st = step_stages(&s, &m, &host);
        let names: Vec<&str> = st.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "dac load", "dac", "layer 1", "hold 1", "layer 2", "hold 2", "layer 3", "adc",
                "adc read"
            ]
        );
        assert_eq!(m.chips, 3);
        // 3 outputs per chip through one ADC.
        assert!((st[7].seconds - 30e-6).abs() < 1e-15);
    }
}
