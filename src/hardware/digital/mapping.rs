//! Placement of the module networks onto units, layer by layer, as one
//! pipeline (layer `k` of every module on the units of stage `k`).
//!
//! Within a layer, nodes are grouped into *chains*: a chain of `K` units
//! serves up to `nodes` node slots over `K * inputs` input slots; the head
//! unit preloads the biases, each unit adds the products of its own slots
//! and passes its partial sums to the next (cascading for more than 32
//! inputs), and the tail applies the table. Chains side by side listen to
//! the same broadcast bus (cascading for more than 32 nodes). Several
//! modules share a chain when their inputs and nodes both fit, and a
//! module's nodes may be split over chains side by side (the same inputs
//! broadcast to both).
//!
//! A layer is packed by next fit for every chain capacity from the
//! smallest that holds one module's inputs up to the one that holds every
//! module's, and by one module per chain; the packing with the fewest units
//! wins (ties: the shortest chains, for latency).

use crate::{Error, Result};

/// One value of one module: input `index` of a layer, or its node `index`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Wire {
    /// The module (network copy).
    pub module: usize,
    /// The input or node within the module's layer.
    pub index: usize,
}

/// One unit of the mapping.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitPlacement {
    /// Position in [`Mapping::units`].
    pub id: usize,
    /// Layer (pipeline stage) it serves, from 0.
    pub layer: usize,
    /// Chain within the layer.
    pub chain: usize,
    /// Position in the chain (0: the head, which preloads the biases).
    pub position: usize,
    /// What each input slot carries (`None`: unused, weights zero).
    pub slots: Vec<Option<Wire>>,
}

impl UnitPlacement {
    /// Input slots that carry an input.
    pub fn slots_used(&self) -> usize {
        self.slots.iter().filter(|s| s.is_some()).count()
    }
}

/// A chain of units computing the same node slots.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainPlacement {
    /// Unit ids, head first.
    pub units: Vec<usize>,
    /// What each node slot computes (slots past the end are unused).
    pub nodes: Vec<Wire>,
}

/// The units of one layer.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerPlacement {
    /// Inputs per module.
    pub inputs: usize,
    /// Nodes per module.
    pub nodes: usize,
    /// Chains side by side.
    pub chains: Vec<ChainPlacement>,
}

impl LayerPlacement {
    /// Units of the layer.
    pub fn units(&self) -> usize {
        self.chains.iter().map(|c| c.units.len()).sum()
    }

    /// Longest chain.
    pub fn longest_chain(&self) -> usize {
        self.chains.iter().map(|c| c.units.len()).max().unwrap_or(0)
    }
}

/// Where every module's every layer runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapping {
    /// Input slots of a unit.
    pub unit_inputs: usize,
    /// Node slots of a unit.
    pub unit_nodes: usize,
    /// Modules (copies of the network).
    pub modules: usize,
    /// Layers in pipeline order.
    pub layers: Vec<LayerPlacement>,
    /// Every unit.
    pub units: Vec<UnitPlacement>,
}

/// A chain being packed: which module's nodes it holds and whose inputs.
#[derive(Clone, Debug, Default)]
struct ChainPlan {
    /// `(module, first node, nodes)`.
    members: Vec<(usize, usize, usize)>,
    /// Modules whose inputs are in the chain, in slot order.
    input_modules: Vec<usize>,
    nodes_used: usize,
}

impl ChainPlan {
    fn input_slots(&self, inputs: usize) -> usize {
        self.input_modules.len() * inputs
    }

    fn units(&self, inputs: usize, unit_inputs: usize) -> usize {
        self.input_slots(inputs).div_ceil(unit_inputs).max(1)
    }
}

/// Next fit with node splitting into chains of at most `capacity` input
/// slots; `None` if one module's inputs do not fit.
fn next_fit(
    modules: usize,
    inputs: usize,
    nodes: usize,
    capacity: usize,
    unit_nodes: usize,
) -> Option<Vec<ChainPlan>> {
    if inputs > capacity {
        return None;
    }
    let mut chains = Vec::new();
    let mut cur = ChainPlan::default();
    for m in 0..modules {
        let mut start = 0;
        while start < nodes {
            let has_inputs = cur.input_modules.last() == Some(&m);
            let need = if has_inputs { 0 } else { inputs };
            if cur.nodes_used == unit_nodes || cur.input_slots(inputs) + need > capacity {
                chains.push(std::mem::take(&mut cur));
                continue;
            }
            if !has_inputs {
                cur.input_modules.push(m);
            }
            let take = (nodes - start).min(unit_nodes - cur.nodes_used);
            cur.members.push((m, start, take));
            cur.nodes_used += take;
            start += take;
        }
    }
    if !cur.members.is_empty() {
        chains.push(cur);
    }
    Some(chains)
}

/// Every module in chains of its own.
fn one_module_per_chain(modules: usize, nodes: usize, unit_nodes: usize) -> Vec<ChainPlan> {
    let mut chains = Vec::new();
    for m in 0..modules {
        let mut start = 0;
        while start < nodes {
            let take = (nodes - start).min(unit_nodes);
            chains.push(ChainPlan {
                members: vec![(m, start, take)],
                input_modules: vec![m],
                nodes_used: take,
            });
            start += take;
        }
    }
    chains
}

fn pack_layer(
    modules: usize,
    inputs: usize,
    nodes: usize,
    unit_inputs: usize,
    unit_nodes: usize,
) -> Vec<ChainPlan> {
    let cost = |c: &[ChainPlan]| {
        let units: usize = c.iter().map(|p| p.units(inputs, unit_inputs)).sum();
        let longest = c
            .iter()
            .map(|p| p.units(inputs, unit_inputs))
            .max()
            .unwrap_or(0);
        (units, longest)
    };
    let mut best = one_module_per_chain(modules, nodes, unit_nodes);
    let k_min = inputs.div_ceil(unit_inputs).max(1);
    let k_max = (modules * inputs).div_ceil(unit_inputs).max(k_min);
    for k in k_min..=k_max {
        if let Some(c) = next_fit(modules, inputs, nodes, k * unit_inputs, unit_nodes)
            && cost(&c) < cost(&best)
        {
            best = c;
        }
    }
    best
}

impl Mapping {
    /// Maps `modules` copies of a network of layer sizes `shape` (inputs
    /// first) onto units of `unit_inputs` x `unit_nodes`.
    pub fn new(
        modules: usize,
        shape: &[usize],
        unit_inputs: usize,
        unit_nodes: usize,
    ) -> Result<Self> {
        if modules == 0 || shape.len() < 2 || shape.contains(&0) {
            return Err(Error::invalid(
                "mapping",
                "network",
                format!("{modules} modules of shape {shape:?}: nothing to map"),
            ));
        }
        if unit_inputs == 0 || unit_nodes == 0 {
            return Err(Error::invalid(
                "mapping",
                "unit",
                "a unit needs at least one input and one node",
            ));
        }
        let mut layers = Vec::new();
        let mut units = Vec::new();
        for (layer, w) in shape.windows(2).enumerate() {
            let (inputs, nodes) = (w[0], w[1]);
            let plans = pack_layer(modules, inputs, nodes, unit_inputs, unit_nodes);
            let mut chains = Vec::new();
            for (chain, plan) in plans.iter().enumerate() {
                let k = plan.units(inputs, unit_inputs);
                let mut slots = vec![None; k * unit_inputs];
                for (i, &m) in plan.input_modules.iter().enumerate() {
                    for j in 0..inputs {
                        slots[i * inputs + j] = Some(Wire {
                            module: m,
                            index: j,
                        });
                    }
                }
                let mut ids = Vec::with_capacity(k);
                for (position, unit_slots) in slots.chunks(unit_inputs).enumerate() {
                    ids.push(units.len());
                    units.push(UnitPlacement {
                        id: units.len(),
                        layer,
                        chain,
                        position,
                        slots: unit_slots.to_vec(),
                    });
                }
                let node_slots = plan
                    .members
                    .iter()
                    .flat_map(|&(m, start, n)| {
                        (start..start + n).map(move |index| Wire { module: m, index })
                    })
                    .collect();
                chains.push(ChainPlacement {
                    units: ids,
                    nodes: node_slots,
                });
            }
            layers.push(LayerPlacement {
                inputs,
                nodes,
                chains,
            });
        }
        Ok(Mapping {
            unit_inputs,
            unit_nodes,
            modules,
            layers,
            units,
        })
    }

    /// Units in total.
    pub fn unit_count(&self) -> usize {
        self.units.len()
    }

    /// A bound no mapping may exceed: every module's layer alone, in
    /// `ceil(inputs / unit_inputs) x ceil(nodes / unit_nodes)` units.
    pub fn unshared_bound(&self) -> usize {
        self.layers
            .iter()
            .map(|l| {
                self.modules
                    * l.inputs.div_ceil(self.unit_inputs)
                    * l.nodes.div_ceil(self.unit_nodes)
            })
            .sum()
    }

    /// A bound no mapping can beat: the weights of each layer over the
    /// weights of a unit.
    pub fn weight_bound(&self) -> usize {
        self.layers
            .iter()
            .map(|l| {
                (self.modules * l.inputs * l.nodes).div_ceil(self.unit_inputs * self.unit_nodes)
            })
            .sum()
    }

    /// One line per layer: units and chains.
    pub fn summary(&self) -> Vec<String> {
        self.layers
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let shared = l
                    .chains
                    .iter()
                    .filter(|c| {
                        let mut m: Vec<usize> = c.nodes.iter().map(|w| w.module).collect();
                        m.dedup();
                        m.len() > 1
                    })
                    .count();
                format!(
                    "layer {} ({} x {}-{} per module): {} units in {} chains (longest {}), {} chains shared by several modules",
                    k + 1,
                    self.modules,
                    l.inputs,
                    l.nodes,
                    l.units(),
                    l.chains.len(),
                    l.longest_chain(),
                    shared
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_network_planar_and_spatial() {
        let m = Mapping::new(9, &[3, 20, 20, 1], 32, 32).unwrap();
        let per_layer: Vec<usize> = m.layers.iter().map(LayerPlacement::units).collect();
        assert_eq!(per_layer, [6, 9, 6]);
        assert_eq!(m.layers[2].longest_chain(), 2);
        let m = Mapping::new(18, &[3, 20, 20, 1], 32, 32).unwrap();
        let per_layer: Vec<usize> = m.layers.iter().map(LayerPlacement::units).collect();
        assert_eq!(per_layer, [12, 18, 12]);
    }

    #[test]
    fn wide_layers_chain_and_broadcast() {
        // 70 inputs need chains of 3; 40 nodes need two chains side by side.
        let m = Mapping::new(1, &[3, 70, 40, 1], 32, 32).unwrap();
        assert_eq!(m.layers[1].longest_chain(), 3);
        assert_eq!(m.layers[1].chains.len(), 2);
        assert_eq!(m.layers[0].units(), 3);
    }
}
