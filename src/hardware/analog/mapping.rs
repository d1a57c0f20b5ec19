//! Placement of the modules' networks on the neurons and synapse arrays of
//! as many chips as needed (or as the chip file allows).
//!
//! Each chip has an input array (external inputs x neurons) and a feedback
//! array (held neuron outputs x neurons), each with bias rows. A network of
//! layers `L1 .. Lk` runs in `k` phases, all chips and all networks in
//! lockstep: phase 1 settles the input array (layer 1 from the DACs), then
//! the neuron outputs are held and phase 2 settles the feedback array
//! (layer 2 from the held layer-1 outputs), phase 3 the feedback array
//! again (layer 3 from the held layer-2 outputs), and so on.
//!
//! A neuron column can therefore carry one layer through the input array
//! and one more through the feedback array, never two through the feedback
//! array (they would read each other's rows in every feedback phase). So a
//! network takes `n1` columns for layer 1, layer 2 re-uses them (the paper's
//! "effectively 128 neurons"), and every later layer takes columns of its
//! own: the paper's 3-20-20-1 takes 20 + 1 = 21 columns, 3 networks a chip.
//! Neurons computing in a phase that is not theirs give outputs nobody
//! reads, and the rows they would drive carry no programmed weight of the
//! columns that are read.

use serde::Serialize;

use super::AnalogArraySpec;
use crate::hardware::part::Parts;
use crate::{Error, Result};

/// Which of a chip's two synapse arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ArrayKind {
    /// External inputs (from the DACs) x neurons.
    Input,
    /// Held neuron outputs x neurons.
    Feedback,
}

/// One physical synapse: chip, array, row, column. Rows
/// `0..signal_rows` are signal rows, `signal_rows..` bias rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Synapse {
    /// Chip index.
    pub chip: usize,
    /// Array.
    pub array: ArrayKind,
    /// Row.
    pub row: usize,
    /// Column (neuron).
    pub column: usize,
}

/// One layer of one module as placed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlacedLayer {
    /// The array its weights are in (input for layer 1, feedback after).
    pub array: ArrayKind,
    /// Phase in which it settles (1 for layer 1).
    pub phase: usize,
    /// Column of each unit.
    pub columns: Vec<usize>,
    /// Signal row of each input (an external input row, or the column of
    /// the previous layer's unit whose held output drives it).
    pub rows: Vec<usize>,
}

/// One module's network as placed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ModulePlacement {
    /// Chip index.
    pub chip: usize,
    /// Layers in order.
    pub layers: Vec<PlacedLayer>,
}

/// The placement of every module.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Mapping {
    /// Chips used.
    pub chips: usize,
    /// Analog phases (array settles) per step: the network's depth.
    pub phases: usize,
    /// Per module, in module order.
    pub modules: Vec<ModulePlacement>,
    /// Neuron columns used on each chip.
    pub columns_used: Vec<usize>,
    /// External input rows used on each chip (DAC channels to load).
    pub input_rows_used: Vec<usize>,
    /// Network outputs read on each chip (ADC conversions).
    pub outputs_read: Vec<usize>,
    /// Columns one network takes.
    pub columns_per_network: usize,
    /// Networks one chip holds at most.
    pub networks_per_chip: usize,
}

/// Which weight of which module a synapse holds; `input == None` is the bias.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct WeightRef {
    /// Module.
    pub module: usize,
    /// Layer (0-based).
    pub layer: usize,
    /// Unit of the layer.
    pub unit: usize,
    /// Input of the unit, `None` for the bias.
    pub input: Option<usize>,
}

/// Where a weight sits: a signal synapse, or the bias rows of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Site {
    /// A signal synapse.
    Signal(Synapse),
    /// The bias rows of `column` in `array` of `chip`.
    Bias {
        /// Chip.
        chip: usize,
        /// Array.
        array: ArrayKind,
        /// Column.
        column: usize,
    },
}

impl Mapping {
    /// Every weight and bias of every module with the site it is programmed at.
    pub fn placed_weights(&self) -> Vec<(WeightRef, Site)> {
        let mut out = Vec::new();
        for (m, p) in self.modules.iter().enumerate() {
            for (l, layer) in p.layers.iter().enumerate() {
                for (i, &column) in layer.columns.iter().enumerate() {
                    for (j, &row) in layer.rows.iter().enumerate() {
                        out.push((
                            WeightRef {
                                module: m,
                                layer: l,
                                unit: i,
                                input: Some(j),
                            },
                            Site::Signal(Synapse {
                                chip: p.chip,
                                array: layer.array,
                                row,
                                column,
                            }),
                        ));
                    }
                    out.push((
                        WeightRef {
                            module: m,
                            layer: l,
                            unit: i,
                            input: None,
                        },
                        Site::Bias {
                            chip: p.chip,
                            array: layer.array,
                            column,
                        },
                    ));
                }
            }
        }
        out
    }

    /// One line for reports.
    pub fn summary(&self) -> String {
        format!(
            "{} modules on {} chip(s), {} network(s) of {} neuron columns per chip, {} array settles per step",
            self.modules.len(),
            self.chips,
            self.networks_per_chip,
            self.columns_per_network,
            self.phases
        )
    }
}

/// The columns one network of `shape` (inputs first) takes, relative to its
/// first column: `columns[l][i]` for unit `i` of layer `l`, and the total.
fn template(shape: &[usize]) -> (Vec<Vec<usize>>, usize) {
    let layer_sizes = &shape[1..];
    let mut columns = Vec::with_capacity(layer_sizes.len());
    let n1 = layer_sizes[0];
    columns.push((0..n1).collect::<Vec<_>>());
    // Columns whose feedback slot is still free: layer 1's, then new ones.
    let mut free_feedback: std::collections::VecDeque<usize> = (0..n1).collect();
    let mut next_new = n1;
    for &n in &layer_sizes[1..] {
        let mut cols = Vec::with_capacity(n);
        for _ in 0..n {
            let c = free_feedback.pop_front().unwrap_or_else(|| {
                next_new += 1;
                next_new - 1
            });
            cols.push(c);
        }
        columns.push(cols);
    }
    (columns, next_new)
}

/// Places `modules` copies of a network of layer sizes `shape` (inputs
/// first) on chips of `spec`, within `parts`; refuses, saying why, what
/// cannot be placed.
pub fn plan(
    shape: &[usize],
    modules: usize,
    spec: &AnalogArraySpec,
    parts: Parts,
) -> Result<Mapping> {
    if shape.len() < 2 || shape.contains(&0) {
        return Err(Error::Unsupported(format!(
            "network shape {shape:?}: needs an input and at least one layer, none empty"
        )));
    }
    if modules == 0 {
        return Err(Error::Unsupported("no modules to place".into()));
    }
    let neurons = spec.neurons as usize;
    let signal_rows = spec.signal_rows as usize;
    let inputs = shape[0];
    for (l, &n) in shape[1..].iter().enumerate() {
        if n > neurons {
            return Err(Error::Unsupported(format!(
                "layer {} has {n} units but the part has {neurons} neurons, and a layer cannot be split across chips (its inputs are held on one chip)",
                l + 1
            )));
        }
    }
    if inputs > signal_rows {
        return Err(Error::Unsupported(format!(
            "the network has {inputs} inputs but the input array has {signal_rows} signal rows"
        )));
    }
    let (cols, per_net) = template(shape);
    if per_net > neurons {
        return Err(Error::Unsupported(format!(
            "one {shape:?} network needs {per_net} neuron columns (layer 1, layer 2 on the same columns through the feedback array, one new column per unit of every later layer) but the part has {neurons}"
        )));
    }
    let deep = shape.len() > 2;
    if deep && per_net > signal_rows {
        return Err(Error::Unsupported(format!(
            "one network needs {per_net} held outputs fed back but the feedback array has {signal_rows} signal rows"
        )));
    }
    let mut per_chip = (neurons / per_net).min(signal_rows / inputs);
    if deep {
        per_chip = per_chip.min(signal_rows / per_net);
    }
    let needed = modules.div_ceil(per_chip);
    let chips = match parts {
        Parts::AsNeeded(max) => {
            if needed > max as usize {
                return Err(Error::Unsupported(format!(
                    "{modules} networks {shape:?} need {needed} chips ({per_chip} per chip of {neurons} neurons, {per_net} columns each) but the chip file allows at most {max}"
                )));
            }
            needed
        }
        Parts::Exactly(n) => {
            if needed > n as usize {
                return Err(Error::Unsupported(format!(
                    "{modules} networks {shape:?} need {needed} chips ({per_chip} per chip of {neurons} neurons, {per_net} columns each) but the chip file has exactly {n}"
                )));
            }
            n as usize
        }
    };
    // Balanced contiguous blocks: chip k holds modules [k*M/C, (k+1)*M/C).
    let mut placements = Vec::with_capacity(modules);
    let mut columns_used = vec![0; chips];
    let mut input_rows_used = vec![0; chips];
    let mut outputs_read = vec![0; chips];
    for m in 0..modules {
        let chip = (m * chips) / modules;
        let slot = m - (chip * modules).div_ceil(chips);
        let base_col = slot * per_net;
        let base_row = slot * inputs;
        let mut layers = Vec::with_capacity(cols.len());
        for (l, lc) in cols.iter().enumerate() {
            let columns: Vec<usize> = lc.iter().map(|c| base_col + c).collect();
            let (array, rows) = if l == 0 {
                (
                    ArrayKind::Input,
                    (0..inputs).map(|j| base_row + j).collect(),
                )
            } else {
                (ArrayKind::Feedback, layers_last_columns(&layers))
            };
            layers.push(PlacedLayer {
                array,
                phase: l + 1,
                columns,
                rows,
            });
        }
        columns_used[chip] += per_net;
        input_rows_used[chip] += inputs;
        outputs_read[chip] += shape[shape.len() - 1];
        placements.push(ModulePlacement { chip, layers });
    }
    Ok(Mapping {
        chips,
        phases: shape.len() - 1,
        modules: placements,
        columns_used,
        input_rows_used,
        outputs_read,
        columns_per_network: per_net,
        networks_per_chip: per_chip,
    })
}

fn layers_last_columns(layers: &[PlacedLayer]) -> Vec<usize> {
    layers.last().map(|l| l.columns.clone()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_network_takes_21_columns_and_3_per_chip() {
        let (cols, n) = template(&[3, 20, 20, 1]);
        assert_eq!(n, 21);
        assert_eq!(cols[1], cols[0]);
        assert_eq!(cols[2], vec![20]);
    }

    #[test]
    fn modules_are_spread_in_balanced_blocks() {
        let spec = crate::hardware::analog::board::tests::spec();
        let m = plan(&[3, 20, 20, 1], 9, &spec, Parts::Exactly(4)).unwrap();
        let per_chip: Vec<usize> = (0..4)
            .map(|c| m.modules.iter().filter(|p| p.chip == c).count())
            .collect();
        assert_eq!(per_chip.iter().sum::<usize>(), 9);
        assert!(
            per_chip.iter().all(|&k| (2..=3).contains(&k)),
            "{per_chip:?}"
        );
    }
}
