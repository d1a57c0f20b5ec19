//! What one prediction step costs (stages, cycles, seconds) and what went
//! out of range on the way (counters per stage).

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

use serde::{Serialize, Serializer};

/// The name of a stage or unit: shared text, so that a model that pushes
/// the same stages at every step clones a pointer, not a string.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Label(Arc<str>);

impl Label {
    /// The text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Deref for Label {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<&str> for Label {
    fn from(s: &str) -> Self {
        Label(Arc::from(s))
    }
}

impl From<String> for Label {
    fn from(s: String) -> Self {
        Label(Arc::from(s))
    }
}

impl From<&String> for Label {
    fn from(s: &String) -> Self {
        Label(Arc::from(s.as_str()))
    }
}

impl PartialEq<str> for Label {
    fn eq(&self, other: &str) -> bool {
        &*self.0 == other
    }
}

impl PartialEq<&str> for Label {
    fn eq(&self, other: &&str) -> bool {
        &*self.0 == *other
    }
}

impl PartialEq<String> for Label {
    fn eq(&self, other: &String) -> bool {
        *self.0 == **other
    }
}

impl Serialize for Label {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.0)
    }
}

/// One stage of a prediction step, run on one unit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stage {
    /// What is done (`precondition`, `layer 1`, `dac`, `adc`, `postcondition`).
    pub name: Label,
    /// Which unit does it (`host`, `dsp`, `etann`, `cnu`).
    pub unit: Label,
    /// Cycles of that unit's clock (on the slowest of parallel units).
    pub cycles: u64,
    /// Seconds those cycles take.
    pub seconds: f64,
}

impl Stage {
    /// A stage of `cycles` at `clock_hz`.
    pub fn from_cycles(
        name: impl Into<Label>,
        unit: impl Into<Label>,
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
        name: impl Into<Label>,
        unit: impl Into<Label>,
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

    /// Makes `self` equal to `other`, reusing its entries when both have
    /// the same stages (a model's counters after every step): no
    /// allocation then.
    pub fn copy_from(&mut self, other: &Counters) {
        if self.stages.len() == other.stages.len() && self.stages.keys().eq(other.stages.keys()) {
            for (mine, theirs) in self.stages.values_mut().zip(other.stages.values()) {
                *mine = *theirs;
            }
        } else {
            self.stages.clone_from(&other.stages);
        }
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
