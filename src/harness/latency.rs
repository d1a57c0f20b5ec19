//! A row's latency from the cost of each of its steps: the mean and the
//! worst step, and each stage's share (cycles at each unit's own clock,
//! seconds that add up).

use super::{Latency, StageSummary};
use crate::hardware::StepCost;

/// The latency of the steps that cost `costs`.
pub(super) fn latency_of(costs: &[&StepCost]) -> Latency {
    let n = costs.len().max(1) as f64;
    let modelled = costs.iter().any(|c| !c.stages.is_empty());
    let mut stages: Vec<StageSummary> = Vec::new();
    for c in costs {
        for s in &c.stages {
            match stages
                .iter_mut()
                .find(|x| s.name == x.name && s.unit == x.unit)
            {
                Some(x) => {
                    x.cycles += s.cycles as f64;
                    x.seconds += s.seconds;
                    x.worst_seconds = x.worst_seconds.max(s.seconds);
                }
                None => stages.push(StageSummary {
                    name: s.name.to_string(),
                    unit: s.unit.to_string(),
                    cycles: s.cycles as f64,
                    seconds: s.seconds,
                    worst_seconds: s.seconds,
                }),
            }
        }
    }
    for s in &mut stages {
        s.cycles /= n;
        s.seconds /= n;
    }
    // (An empty float sum is -0.0; a reference without a cost model takes 0.)
    let seconds = if modelled {
        costs.iter().map(|c| c.seconds()).sum::<f64>() / n
    } else {
        0.0
    };
    let worst_seconds = costs.iter().map(|c| c.seconds()).fold(0.0, f64::max);
    Latency {
        seconds,
        worst_seconds,
        cycles: costs.iter().map(|c| c.cycles() as f64).sum::<f64>() / n,
        steps_per_second: (modelled && seconds > 0.0).then(|| 1.0 / seconds),
        modelled,
        stages,
    }
}
