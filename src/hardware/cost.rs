//! What one prediction step costs (stages, cycles, seconds) and what went
//! out of range on the way (counters per stage).

use std::collections::BTreeMap;

use serde::Serialize;

/// One stage of a prediction step, run on one unit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stage {
    /// What is done (`precondition`, `layer 1`, `dac`, `adc`, `postcondition`).
    pub name: String,
    /// Which unit does it (`host`, `dsp`, `etann`, `cnu`).
    pub unit: String,
    /// Cycles of that unit's clock (on the slowest of parallel units).
    pub cycles: u64,
    /// Seconds those cycles take.
    pub seconds: f64,
}

impl Stage {
    /// A stage of `cycles` at `clock_hz`.
    pub fn from_cycles(
        name: impl Into<String>,
        unit: impl Into<String>,
        cycles: u64,
        clock_hz: f64,
    ) -> Self {
        Stage {
            name: name.into(),
            unit: unit.into(),
            cycles,
            seconds: cycles as f64 / clock_hz,
        }
    }

    /// A stage given in seconds (an analog settle, a conversion) with the
    /// cycles of a reference clock, if any (0 otherwise).
    pub fn from_seconds(
        name: impl Into<String>,
        unit: impl Into<String>,
        seconds: f64,
        cycles: u64,
    ) -> Self {
        Stage {
            name: name.into(),
            unit: unit.into(),
            cycles,
            seconds,
        }
    }
}

/// The stages of one step, in the order they run; they do not overlap.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct StepCost {
    /// Stages in order.
    pub stages: Vec<Stage>,
}

impl StepCost {
    /// Total seconds of the step.
    pub fn seconds(&self) -> f64 {
        self.stages.iter().fold(0.0, |t, s| t + s.seconds)
    }

    /// Total cycles over every stage (of possibly different clocks).
    pub fn cycles(&self) -> u64 {
        self.stages.iter().map(|s| s.cycles).sum()
    }

    /// Appends a stage.
    pub fn push(&mut self, stage: Stage) {
        self.stages.push(stage);
    }
}

/// Out-of-range events of one stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct CounterSet {
    /// Results that overflowed and were saturated to the limit.
    pub saturations: u64,
    /// Results that overflowed and wrapped around.
    pub wraps: u64,
    /// Conversions (DAC, ADC, quantisers, table indices) clipped to their range.
    pub clipped: u64,
}

impl CounterSet {
    /// Overflows of either kind.
    pub fn overflows(&self) -> u64 {
        self.saturations + self.wraps
    }

    /// Whether nothing went out of range.
    pub fn is_clean(&self) -> bool {
        self.saturations == 0 && self.wraps == 0 && self.clipped == 0
    }

    /// Adds another set.
    pub fn add(&mut self, other: &CounterSet) {
        self.saturations += other.saturations;
        self.wraps += other.wraps;
        self.clipped += other.clipped;
    }
}

/// Counters per stage (`precondition`, `layer 1`, ...), in name order.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counters {
    /// Per stage.
    pub stages: BTreeMap<String, CounterSet>,
}

impl Counters {
    /// The counters of `stage`, created if new.
    pub fn stage(&mut self, stage: &str) -> &mut CounterSet {
        if !self.stages.contains_key(stage) {
            self.stages.insert(stage.to_string(), CounterSet::default());
        }
        self.stages.get_mut(stage).expect("just inserted")
    }

    /// Sum over every stage.
    pub fn total(&self) -> CounterSet {
        let mut t = CounterSet::default();
        for c in self.stages.values() {
            t.add(c);
        }
        t
    }

    /// Sets every counter to zero (stages are kept).
    pub fn reset(&mut self) {
        for c in self.stages.values_mut() {
            *c = CounterSet::default();
        }
    }

    /// Adds another set of counters, stage by stage.
    pub fn add(&mut self, other: &Counters) {
        for (k, v) in &other.stages {
            self.stage(k).add(v);
        }
    }
}
