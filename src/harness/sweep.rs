//! Parameter sweeps over a chip file: set one field (named as the chip file
//! spells it, bare when unique, or as a dotted path) to each value of a range
//! and rebuild the part.

use serde_json::Value;

use crate::hardware::chip_file::ChipFile;
use crate::{Error, Result};

/// `FROM..TO[:STEP]`, inclusive of `TO` when the steps land on it.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRange {
    /// The field, as given.
    pub name: String,
    /// The values, in order.
    pub values: Vec<f64>,
    /// Whether every value is a whole number (so integer fields can take them).
    pub integers: bool,
}

/// The most points a sweep may have.
pub const MAX_POINTS: usize = 10_000;

impl SweepRange {
    /// Parses `NAME=FROM..TO[:STEP]` (step 1 by default).
    pub fn parse(spec: &str) -> Result<SweepRange> {
        let bad = |m: String| Error::invalid("--param", spec, m);
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=FROM..TO[:STEP]".into()))?;
        let (range, step) = match range.split_once(':') {
            Some((r, s)) => (r, Some(s)),
            None => (range, None),
        };
        let (from, to) = range
            .split_once("..")
            .ok_or_else(|| bad("expected FROM..TO".into()))?;
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad(format!("{s:?} is not a number")))
        };
        let (from, to) = (num(from)?, num(to)?);
        let step = match step {
            Some(s) => num(s)?,
            None => 1.0,
        };
        if !(from.is_finite() && to.is_finite() && step.is_finite()) || step <= 0.0 || to < from {
            return Err(bad("FROM <= TO and STEP > 0 are needed".into()));
        }
        let n = ((to - from) / step + 1e-9).floor() as usize + 1;
        if n > MAX_POINTS {
            return Err(bad(format!("{n} points: at most {MAX_POINTS}")));
        }
        let values: Vec<f64> = (0..n).map(|k| from + k as f64 * step).collect();
        let integers = values.iter().all(|v| v.fract() == 0.0);
        Ok(SweepRange {
            name: name.trim().to_string(),
            values,
            integers,
        })
    }
}

/// The chip file as JSON, with the part's variant lowered to its path prefix:
/// `{"dsp": {...}, "host": ..., "parts": ...}` for path lookup.
fn leaves(v: &Value, path: String, out: &mut Vec<(String, Vec<String>)>, raw: Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let mut r = raw.clone();
                r.push(k.clone());
                let child = if k.chars().next().is_some_and(char::is_uppercase) {
                    path.clone()
                } else if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, child, out, r);
            }
        }
        Value::Number(_) => out.push((path, raw)),
        _ => {}
    }
}

/// Every numeric field of the chip file by its dotted path (`dsp.word_bits`,
/// `host.clock_hz`), with the raw JSON path to reach it.
fn numeric_fields(chip: &ChipFile) -> Result<Vec<(String, Vec<String>)>> {
    let mut v = serde_json::to_value(chip).map_err(|e| Error::Unsupported(e.to_string()))?;
    let mut out = Vec::new();
    if let Some(part) = v.get_mut("part") {
        leaves(
            part,
            chip.part.path_prefix().to_string(),
            &mut out,
            vec!["part".into()],
        );
    }
    if let Some(host) = v.get("host") {
        leaves(host, "host".into(), &mut out, vec!["host".into()]);
    }
    Ok(out)
}

/// Resolves `name` to a field path: an exact dotted path, or a bare field
/// name that appears once.
pub fn resolve_field(chip: &ChipFile, name: &str) -> Result<String> {
    let fields = numeric_fields(chip)?;
    if fields.iter().any(|(p, _)| p == name) {
        return Ok(name.to_string());
    }
    let matches: Vec<&String> = fields
        .iter()
        .map(|(p, _)| p)
        .filter(|p| p.rsplit('.').next() == Some(name) || p.ends_with(&format!(".{name}")))
        .collect();
    match matches.as_slice() {
        [one] => Ok((*one).clone()),
        [] => Err(Error::invalid(
            "--param",
            name,
            format!(
                "no numeric field of that name in {}; fields: {}",
                chip.name,
                fields
                    .iter()
                    .map(|(p, _)| p.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
        many => Err(Error::invalid(
            "--param",
            name,
            format!(
                "ambiguous; say which: {}",
                many.iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

/// The chip file with the field at `path` set to `value` (validated).
pub fn with_value(chip: &ChipFile, path: &str, value: f64, integer: bool) -> Result<ChipFile> {
    let fields = numeric_fields(chip)?;
    let raw = fields
        .iter()
        .find(|(p, _)| p == path)
        .map(|(_, r)| r.clone())
        .ok_or_else(|| Error::invalid("--param", path, "no such numeric field"))?;
    let mut v = serde_json::to_value(chip).map_err(|e| Error::Unsupported(e.to_string()))?;
    let mut slot = &mut v;
    for k in &raw {
        slot = slot
            .get_mut(k.as_str())
            .ok_or_else(|| Error::invalid("--param", path, "no such field"))?;
    }
    let was_integer = slot.is_i64() || slot.is_u64();
    *slot = if was_integer {
        if !integer || value < 0.0 {
            return Err(Error::invalid(
                "--param",
                path,
                format!("{value}: this field takes whole numbers >= 0"),
            ));
        }
        Value::from(value as u64)
    } else {
        Value::from(value)
    };
    let out: ChipFile = serde_json::from_value(v)
        .map_err(|e| Error::invalid("--param", path, format!("{value}: {e}")))?;
    out.validate(&format!("{} with {path} = {value}", chip.name))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_inclusively() {
        let r = SweepRange::parse("weight_bits=4..16").unwrap();
        assert_eq!(r.values.len(), 13);
        assert!(r.integers);
        let r = SweepRange::parse("noise=0..0.1:0.025").unwrap();
        assert_eq!(r.values.len(), 5);
        assert!(!r.integers);
        for bad in ["x", "x=1", "x=3..1", "x=1..2:0", "x=a..2"] {
            assert!(SweepRange::parse(bad).is_err(), "{bad}");
        }
    }
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    /// The parameter's value.
    pub value: f64,
    /// Pooled RMS position accuracy loss, % of range.
    pub position_rms_pct: f64,
    /// Largest position accuracy loss, % of range.
    pub position_max_pct: f64,
    /// Pooled RMS velocity accuracy loss (as displacement over one period), % of range.
    pub velocity_rms_pct: f64,
    /// Pooled RMS acceleration accuracy loss (as displacement over one period), % of range.
    pub acceleration_rms_pct: f64,
    /// Typical latency per step (s).
    pub latency_seconds: f64,
    /// Parts used.
    pub parts: usize,
    /// Overflows (saturated or wrapped) over the run.
    pub overflows: u64,
    /// Clipped conversions over the run.
    pub clipped: u64,
    /// Whether the latency budget is met.
    pub fits: bool,
    /// Why this value could not be built or run, if it could not.
    pub error: Option<String>,
}

/// A whole sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sweep {
    /// The part.
    pub chip: String,
    /// The field path swept.
    pub parameter: String,
    /// Points in order of value.
    pub points: Vec<SweepPoint>,
    /// The accuracy budget (position RMS loss, % of range), if given.
    pub budget_pct: Option<f64>,
    /// The smallest value whose position RMS loss is within the budget.
    pub cheapest_within_budget: Option<f64>,
}

/// Runs `base` with the harness configuration `config` (its chip lists are
/// replaced) at every value of `range`.
pub fn run_sweep(
    base: &crate::hardware::chip_file::LoadedChip,
    range: &SweepRange,
    budget_pct: Option<f64>,
    config: &super::HarnessConfig,
    mut progress: impl FnMut(usize),
) -> Result<Sweep> {
    let path = resolve_field(&base.chip, &range.name)?;
    let mut points = Vec::with_capacity(range.values.len());
    for (k, &value) in range.values.iter().enumerate() {
        let point = match with_value(&base.chip, &path, value, range.integers) {
            Err(e) => failed(value, e.to_string()),
            Ok(chip) => {
                let cfg = super::HarnessConfig {
                    chips: vec![],
                    loaded_chips: vec![crate::hardware::chip_file::LoadedChip {
                        path: base.path.clone(),
                        chip,
                    }],
                    include_cubic_references: false,
                    ..config.clone()
                };
                let report = super::run(&cfg)?;
                match (report.implementations.get(1), report.failures.first()) {
                    (Some(r), _) => {
                        let t = r.counters.total();
                        SweepPoint {
                            value,
                            position_rms_pct: r.accuracy_loss.position.rms_pct,
                            position_max_pct: r.accuracy_loss.position.max_pct,
                            velocity_rms_pct: r.accuracy_loss.velocity.rms_pct,
                            acceleration_rms_pct: r.accuracy_loss.acceleration.rms_pct,
                            latency_seconds: r.latency.seconds,
                            parts: r.parts,
                            overflows: t.overflows(),
                            clipped: t.clipped,
                            fits: r.budget.fits,
                            error: None,
                        }
                    }
                    (None, Some(f)) => failed(value, f.error.clone()),
                    (None, None) => failed(value, "no result".into()),
                }
            }
        };
        points.push(point);
        progress(k + 1);
    }
    let cheapest_within_budget = budget_pct.and_then(|b| {
        points
            .iter()
            .filter(|p| p.error.is_none() && p.position_rms_pct <= b)
            .map(|p| p.value)
            .reduce(f64::min)
    });
    Ok(Sweep {
        chip: base.chip.name.clone(),
        parameter: path,
        points,
        budget_pct,
        cheapest_within_budget,
    })
}

fn failed(value: f64, error: String) -> SweepPoint {
    SweepPoint {
        value,
        position_rms_pct: f64::NAN,
        position_max_pct: f64::NAN,
        velocity_rms_pct: f64::NAN,
        acceleration_rms_pct: f64::NAN,
        latency_seconds: f64::NAN,
        parts: 0,
        overflows: 0,
        clipped: 0,
        fits: false,
        error: Some(error),
    }
}

impl Sweep {
    /// A Markdown table.
    pub fn to_markdown(&self) -> String {
        use std::fmt::Write as _;
        let mut s = format!(
            "# Sweep of {} over `{}`\n\n| {} | loss pos RMS % | loss pos max % | loss vel RMS % | latency us | parts | overflows | clipped | fits | note |\n|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n",
            self.chip, self.parameter, self.parameter
        );
        for p in &self.points {
            let _ = writeln!(
                s,
                "| {} | {:.3e} | {:.3e} | {:.3e} | {:.2} | {} | {} | {} | {} | {} |",
                p.value,
                p.position_rms_pct,
                p.position_max_pct,
                p.velocity_rms_pct,
                p.latency_seconds * 1e6,
                p.parts,
                p.overflows,
                p.clipped,
                if p.fits { "yes" } else { "no" },
                p.error.as_deref().unwrap_or("")
            );
        }
        if let Some(b) = self.budget_pct {
            let _ = writeln!(
                s,
                "\nBudget: position RMS loss at most {b} % of the working range. Cheapest setting: {}.",
                self.cheapest_within_budget.map_or(
                    "none of the values meets it".to_string(),
                    |v| format!("`{} = {v}`", self.parameter)
                )
            );
        }
        s
    }
}
