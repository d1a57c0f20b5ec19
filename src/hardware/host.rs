//! The host processor beside a neural chip, and the adapter that makes any
//! neural accelerator a whole [`Implementation`]: the host does the
//! conditioning modules in floating point, the accelerator the networks.
//!
//! Host cost is counted per arithmetic operation of the conditioning formulas
//! (see [`conditioning_ops`]), at the cycle costs the chip file gives.

use serde::{Deserialize, Serialize};

use super::check;
use super::cost::{Counters, Label, Stage, StepCost};
use super::implementation::{Implementation, ImplementationInfo};
use crate::predict::{ObjectKind, Prediction, Quantity, RhoTable, Window};
use crate::{Error, Result};

/// A host processor: its clock and the cycles of the operations the
/// conditioning modules need.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HostSpec {
    /// Name (`Intel 80486DX-33`).
    pub name: String,
    /// Clock in hertz.
    pub clock_hz: f64,
    /// Cycles of a floating-point add or subtract (operands in registers).
    pub add_cycles: u32,
    /// Cycles of a floating-point multiply.
    pub mul_cycles: u32,
    /// Cycles of a load or store of one operand from memory.
    pub memory_cycles: u32,
    /// Fixed cycles per module (call, loop and addressing overhead).
    pub module_overhead_cycles: u32,
}

impl HostSpec {
    /// Checks the ranges; `prefix` is the field path (`host`).
    pub fn validate(&self, source: &str, prefix: &str) -> Result<()> {
        check::float_in(
            source,
            &format!("{prefix}.clock_hz"),
            self.clock_hz,
            1e3,
            1e11,
        )?;
        for (name, v) in [
            ("add_cycles", self.add_cycles),
            ("mul_cycles", self.mul_cycles),
            ("memory_cycles", self.memory_cycles),
        ] {
            check::int_in(source, &format!("{prefix}.{name}"), v as u64, 1, 10_000)?;
        }
        check::int_in(
            source,
            &format!("{prefix}.module_overhead_cycles"),
            self.module_overhead_cycles as u64,
            0,
            1_000_000,
        )
    }

    /// Cycles of `ops`.
    pub fn cycles(&self, ops: Ops) -> u64 {
        ops.adds as u64 * self.add_cycles as u64
            + ops.muls as u64 * self.mul_cycles as u64
            + ops.memory as u64 * self.memory_cycles as u64
            + ops.modules as u64 * self.module_overhead_cycles as u64
    }
}

/// Operation counts of some host work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ops {
    /// Adds and subtracts.
    pub adds: u32,
    /// Multiplies (divisions by `rho`, `T` and `T^2` are multiplies by
    /// precomputed reciprocals).
    pub muls: u32,
    /// Loads and stores.
    pub memory: u32,
    /// Modules (for the per-module overhead).
    pub modules: u32,
}

impl std::ops::Add for Ops {
    type Output = Ops;
    fn add(self, o: Ops) -> Ops {
        Ops {
            adds: self.adds + o.adds,
            muls: self.muls + o.muls,
            memory: self.memory + o.memory,
            modules: self.modules + o.modules,
        }
    }
}

/// The host operations of one module: `(preconditioning, postconditioning)`.
///
/// Preconditioning forms the three differences from the window (loads of the
/// 4, 5 or 6 samples; 3, 6 or 9 subtractions, with `2 p` and `3 p` as adds)
/// and scales them by `1/rho` (3 multiplies, 3 stores to the chip's input
/// buffer). Postconditioning scales the map output by `rho`, adds back the
/// latest value(s) and, for velocity and acceleration, multiplies by `1/T` or
/// `1/T^2`.
pub fn conditioning_ops(q: Quantity) -> (Ops, Ops) {
    let loads = q.samples_needed() as u32;
    let pre_adds = match q {
        Quantity::Position => 3,
        Quantity::Velocity => 9,
        Quantity::Acceleration => 18,
    };
    let pre = Ops {
        adds: pre_adds,
        muls: 3,
        memory: loads + 3,
        modules: 1,
    };
    let post = match q {
        Quantity::Position => Ops {
            adds: 1,
            muls: 1,
            memory: 3,
            modules: 0,
        },
        Quantity::Velocity => Ops {
            adds: 2,
            muls: 2,
            memory: 4,
            modules: 0,
        },
        Quantity::Acceleration => Ops {
            adds: 4,
            muls: 2,
            memory: 5,
            modules: 0,
        },
    };
    (pre, post)
}

/// A neural chip (or array of them) that evaluates the network on the
/// normalised input triplets of every module at once.
pub trait NeuralAccelerator: Send {
    /// What it is.
    fn info(&self) -> &ImplementationInfo;

    /// The modules it was programmed for.
    fn modules(&self) -> usize;

    /// Runs the network on `inputs` (one normalised triplet per module, in
    /// module order: DOF by DOF, position, velocity, acceleration) into
    /// `outputs`, appending the stages it takes (transfers, layers,
    /// conversions) to `cost`. Both hold [`NeuralAccelerator::modules`]
    /// entries: [`Hosted`] checks, when it is built, that the accelerator
    /// serves every module of the object.
    fn evaluate(
        &mut self,
        inputs: &[[f64; 3]],
        outputs: &mut [f64],
        cost: &mut StepCost,
    ) -> Result<()>;

    /// Counters since the last reset.
    fn counters(&self) -> &Counters;

    /// Sets every counter back to zero.
    fn reset_counters(&mut self);
}

/// A neural accelerator with a host processor doing the conditioning.
pub struct Hosted<A> {
    accelerator: A,
    host: HostSpec,
    kind: ObjectKind,
    rho: RhoTable,
    period: f64,
    inputs: Vec<[f64; 3]>,
    outputs: Vec<f64>,
    counters: Counters,
    /// `precondition`, `postcondition` and `host`, made once: every step
    /// pushes them.
    labels: [Label; 3],
}

impl<A: NeuralAccelerator> Hosted<A> {
    /// The accelerator with `host` conditioning for a `kind` object.
    pub fn new(
        accelerator: A,
        host: HostSpec,
        kind: ObjectKind,
        rho: RhoTable,
        period: f64,
    ) -> Result<Self> {
        rho.validate("deployment")?;
        if rho.0.len() < kind.dofs().len() {
            return Err(Error::invalid(
                "deployment",
                "rho",
                format!("{} entries for {} DOFs", rho.0.len(), kind.dofs().len()),
            ));
        }
        let modules = kind.modules();
        if accelerator.modules() != modules {
            return Err(Error::invalid(
                accelerator.info().name.as_str(),
                "modules",
                format!(
                    "programmed for {} modules, the {} object has {modules}",
                    accelerator.modules(),
                    kind.name()
                ),
            ));
        }
        Ok(Hosted {
            accelerator,
            host,
            kind,
            rho,
            period,
            inputs: vec![[0.0; 3]; modules],
            outputs: vec![0.0; modules],
            counters: Counters::default(),
            labels: ["precondition".into(), "postcondition".into(), "host".into()],
        })
    }

    /// The accelerator.
    pub fn accelerator(&self) -> &A {
        &self.accelerator
    }

    /// Mutable access to the accelerator.
    pub fn accelerator_mut(&mut self) -> &mut A {
        &mut self.accelerator
    }
}

impl<A: NeuralAccelerator> Implementation for Hosted<A> {
    fn info(&self) -> &ImplementationInfo {
        self.accelerator.info()
    }

    fn predict(&mut self, window: &Window, out: &mut Prediction) -> Result<StepCost> {
        if !window.is_full() || window.kind() != self.kind {
            return Err(Error::invalid(
                "window",
                "samples",
                "a full window of the deployment's object kind is needed",
            ));
        }
        let dofs = self.kind.dofs().len();
        let mut pre_ops = Ops::default();
        let mut post_ops = Ops::default();
        for i in 0..dofs {
            let p = window.history(i);
            for (qi, q) in Quantity::ALL.into_iter().enumerate() {
                let rho = self.rho.0[i].get(q);
                let [a, b, c] = q.precondition(p);
                self.inputs[3 * i + qi] = [a / rho, b / rho, c / rho];
                let (pre, post) = conditioning_ops(q);
                pre_ops = pre_ops + pre;
                post_ops = post_ops + post;
            }
        }
        let mut cost = StepCost::default();
        let [pre, post, host] = &self.labels;
        cost.push(Stage::from_cycles(
            pre.clone(),
            host.clone(),
            self.host.cycles(pre_ops),
            self.host.clock_hz,
        ));
        self.accelerator
            .evaluate(&self.inputs, &mut self.outputs, &mut cost)?;
        out.dofs = dofs;
        for i in 0..dofs {
            let p = window.history(i);
            for (qi, q) in Quantity::ALL.into_iter().enumerate() {
                let next = self.outputs[3 * i + qi] * self.rho.0[i].get(q);
                let mut v = q.postcondition(p, next, self.period);
                if q == Quantity::Position {
                    v += window.branch_offset(i);
                }
                out.get_mut(q)[i] = v;
            }
        }
        cost.push(Stage::from_cycles(
            post.clone(),
            host.clone(),
            self.host.cycles(post_ops),
            self.host.clock_hz,
        ));
        self.counters.copy_from(self.accelerator.counters());
        Ok(cost)
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset_counters(&mut self) {
        self.accelerator.reset_counters();
        self.counters.reset();
    }
}
