//! Parameter sweeps over a chip file: set one field (named as the chip file
//! spells it, bare when unique, or as a dotted path) to each value of a range
//! and rebuild the part.

use rayon::prelude::*;
use serde_json::Value;

use crate::hardware::chip_file::ChipFile;
use crate::{Error, Result};

/// `FROM..TO[:STEP]`, inclusive of `TO` when the steps land on it; a step
/// `xF` (or `*F`) multiplies by `F` instead (`entries=64..1024:x2`).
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
    /// Parses `NAME=FROM..TO[:STEP]` (step 1 by default; `:xF` for a factor).
    pub fn parse(spec: &str) -> Result<SweepRange> {
        let bad = |m: String| Error::option_value(crate::CommandOption::SweepParameter, spec, m);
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
        if !(from.is_finite() && to.is_finite()) || to < from {
            return Err(bad("FROM <= TO and STEP > 0 are needed".into()));
        }
        // `:x2` (or `:*2`) multiplies instead of adding: power-of-two table
        // sizes, clock rates by decades.
        if let Some(factor) = step.and_then(|s| s.trim().strip_prefix(['x', '*'])) {
            let factor = num(factor)?;
            if !(factor.is_finite() && factor > 1.0 && from > 0.0) {
                return Err(bad("a factor step :xF needs F > 1 and FROM > 0".into()));
            }
            let mut values = vec![from];
            while let Some(&last) = values.last() {
                let next = last * factor;
                if next > to * (1.0 + 1e-9) {
                    break;
                }
                if values.len() >= MAX_POINTS {
                    return Err(bad(format!("more than {MAX_POINTS} points")));
                }
                values.push(next);
            }
            let integers = values.iter().all(|v| v.fract() == 0.0);
            return Ok(SweepRange {
                name: name.trim().to_string(),
                values,
                integers,
            });
        }
        let step = match step {
            Some(s) => num(s)?,
            None => 1.0,
        };
        if !step.is_finite() || step <= 0.0 {
            return Err(bad("FROM <= TO and STEP > 0 are needed".into()));
        }
        let count = ((to - from) / step + 1e-9).floor() + 1.0;
        if !count.is_finite() || count > MAX_POINTS as f64 {
            return Err(bad(format!("{count} points: at most {MAX_POINTS}")));
        }
        let n = count as usize;
        let values: Vec<f64> = (0..n).map(|k| from + k as f64 * step).collect();
        let integers = values.iter().all(|v| v.fract() == 0.0);
        Ok(SweepRange {
            name: name.trim().to_string(),
            values,
            integers,
        })
    }
}

/// One step of the way to a value inside the chip file's JSON form.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// What a sweepable field holds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    /// A number.
    Number,
    /// A list of numbers (one per layer, say): a sweep value sets them all.
    List,
    /// An optional field left unset (`None`): a sweep value sets it, as a
    /// number or, when the field is a list, as one value per layer.
    Unset,
}

/// A sweepable field: its dotted path as the chip file spells it, the way to
/// it in the JSON form, and what it holds.
#[derive(Clone, Debug)]
struct Field {
    path: String,
    raw: Vec<Step>,
    slot: Slot,
}

/// Collects the sweepable fields under `v`. Enum variant names (capitalised
/// keys such as `Dsp`) are not part of the chip file's paths.
fn leaves(v: &Value, path: String, raw: Vec<Step>, out: &mut Vec<Field>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let mut r = raw.clone();
                r.push(Step::Key(k.clone()));
                let child = if k.chars().next().is_some_and(char::is_uppercase) {
                    path.clone()
                } else if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, child, r, out);
            }
        }
        Value::Array(items) if !items.is_empty() && items.iter().all(Value::is_number) => {
            out.push(Field {
                path: path.clone(),
                raw: raw.clone(),
                slot: Slot::List,
            });
            for i in 0..items.len() {
                let mut r = raw.clone();
                r.push(Step::Index(i));
                out.push(Field {
                    path: format!("{path}[{i}]"),
                    raw: r,
                    slot: Slot::Number,
                });
            }
        }
        Value::Number(_) => out.push(Field {
            path,
            raw,
            slot: Slot::Number,
        }),
        Value::Null => out.push(Field {
            path,
            raw,
            slot: Slot::Unset,
        }),
        _ => {}
    }
}

/// Every sweepable field of the chip file's part and host by its dotted path
/// (`dsp.word_bits`, `host.clock_hz`, `dsp.formats.weight_frac_bits`).
fn sweepable_fields(chip: &ChipFile) -> Result<Vec<Field>> {
    let v = serde_json::to_value(chip).map_err(|e| Error::Unsupported(e.to_string()))?;
    let mut out = Vec::new();
    if let Some(part) = v.get("part") {
        leaves(
            part,
            chip.part.path_prefix().to_string(),
            vec![Step::Key("part".into())],
            &mut out,
        );
    }
    if let Some(host) = v.get("host")
        && !host.is_null()
    {
        leaves(
            host,
            "host".into(),
            vec![Step::Key("host".into())],
            &mut out,
        );
    }
    Ok(out)
}

fn field_list(fields: &[Field]) -> String {
    fields
        .iter()
        .filter(|f| !f.path.ends_with(']'))
        .map(|f| match f.slot {
            Slot::Number => f.path.clone(),
            Slot::List => format!("{} (list)", f.path),
            Slot::Unset => format!("{} (unset)", f.path),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Resolves `name` to a field path: an exact dotted path (`dsp.word_bits`,
/// `dsp.formats.weight_frac_bits[0]`), or a bare field name that appears
/// once (`weight_bits`).
pub fn resolve_field(chip: &ChipFile, name: &str) -> Result<String> {
    let fields = sweepable_fields(chip)?;
    if name.is_empty() {
        return Err(Error::option_value(
            crate::CommandOption::SweepParameter,
            name,
            format!(
                "no field named; fields of {}: {}",
                chip.name,
                field_list(&fields)
            ),
        ));
    }
    if fields.iter().any(|f| f.path == name) {
        return Ok(name.to_string());
    }
    let matches: Vec<&String> = fields
        .iter()
        .map(|f| &f.path)
        .filter(|p| p.ends_with(&format!(".{name}")))
        .collect();
    match matches.as_slice() {
        [one] => Ok((*one).clone()),
        [] => Err(Error::option_value(
            crate::CommandOption::SweepParameter,
            name,
            format!(
                "no numeric field of that name in {}; fields: {}",
                chip.name,
                field_list(&fields)
            ),
        )),
        many => Err(Error::option_value(
            crate::CommandOption::SweepParameter,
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

/// The JSON number for `value` in a field that held `old`: whole-number
/// fields refuse fractions; the chip file's types refuse the rest (a
/// negative count, say) when it is read back.
fn number_like(old: Option<&Value>, value: f64, integer: bool, path: &str) -> Result<Value> {
    let was_whole = old.is_some_and(|v| v.is_i64() || v.is_u64());
    // Judged value by value: 2.0 of the range 2..3:0.5 suits a whole field.
    let integer = integer || (was_whole && value.fract() == 0.0);
    if was_whole && !integer {
        return Err(Error::option_value(
            crate::CommandOption::SweepParameter,
            path,
            format!("{value}: this field takes whole numbers"),
        ));
    }
    // Beyond 2^53 a float no longer holds every whole number; a cast would
    // saturate in silence.
    if integer && value.abs() > 9_007_199_254_740_992.0 {
        return Err(Error::option_value(
            crate::CommandOption::SweepParameter,
            path,
            format!("{value}: too large for a whole-number field"),
        ));
    }
    // An unset field takes whole values as integers too (an integer field
    // would refuse 4.0).
    Ok(if integer && (was_whole || old.is_none()) {
        if value < 0.0 {
            Value::from(value as i64)
        } else {
            Value::from(value as u64)
        }
    } else {
        Value::from(value)
    })
}

fn slot_mut<'a>(v: &'a mut Value, raw: &[Step], path: &str) -> Result<&'a mut Value> {
    let mut slot = v;
    for step in raw {
        slot = match step {
            Step::Key(k) => slot.get_mut(k.as_str()),
            Step::Index(i) => slot.get_mut(*i),
        }
        .ok_or_else(|| {
            Error::option_value(crate::CommandOption::SweepParameter, path, "no such field")
        })?;
    }
    Ok(slot)
}

/// The chip file with the field at `path` set to `value` (validated). A list
/// field gets `value` in every entry; an unset optional field is set to the
/// number or, if it is a list, to `list_len` copies of it (one per layer).
pub fn with_value(
    chip: &ChipFile,
    path: &str,
    value: f64,
    integer: bool,
    list_len: usize,
) -> Result<ChipFile> {
    let field = sweepable_fields(chip)?
        .into_iter()
        .find(|f| f.path == path)
        .ok_or_else(|| {
            Error::option_value(
                crate::CommandOption::SweepParameter,
                path,
                "no such numeric field",
            )
        })?;
    let base = serde_json::to_value(chip).map_err(|e| Error::Unsupported(e.to_string()))?;
    let mut candidates = Vec::new();
    match field.slot {
        Slot::Number => {
            let mut v = base.clone();
            let slot = slot_mut(&mut v, &field.raw, path)?;
            *slot = number_like(Some(slot), value, integer, path)?;
            candidates.push(v);
        }
        Slot::List => {
            let mut v = base.clone();
            let slot = slot_mut(&mut v, &field.raw, path)?;
            if let Value::Array(items) = slot {
                for item in items.iter_mut() {
                    *item = number_like(Some(item), value, integer, path)?;
                }
            }
            candidates.push(v);
        }
        Slot::Unset => {
            let n = number_like(None, value, integer, path)?;
            for set in [n.clone(), Value::Array(vec![n; list_len.max(1)])] {
                let mut v = base.clone();
                *slot_mut(&mut v, &field.raw, path)? = set;
                candidates.push(v);
            }
        }
    }
    let mut first_error = None;
    for v in candidates {
        match serde_json::from_value::<ChipFile>(v) {
            Ok(out) => {
                out.validate(&format!("{} with {path} = {value}", chip.name))?;
                return Ok(out);
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    Err(Error::option_value(
        crate::CommandOption::SweepParameter,
        path,
        format!(
            "{value}: {}",
            first_error.map_or("not accepted".to_string(), |e| e.to_string())
        ),
    ))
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
        let r = SweepRange::parse("entries=64..1024:x2").unwrap();
        assert_eq!(r.values, vec![64.0, 128.0, 256.0, 512.0, 1024.0]);
        assert!(r.integers);
        let r = SweepRange::parse("clock_hz=1e6..1e8:*10").unwrap();
        assert_eq!(r.values, vec![1e6, 1e7, 1e8]);
        for bad in [
            "x",
            "x=1",
            "x=3..1",
            "x=1..2:0",
            "x=a..2",
            "x=0..8:x2",
            "x=1..8:x1",
            "x=1..8:xq",
        ] {
            assert!(SweepRange::parse(bad).is_err(), "{bad}");
        }
    }

    /// Units and cost direction by name, written out by hand from what
    /// each field is (the chip-file schema in `docs/`); a wrong row, or a
    /// unit looked up by "any" instead of "first", fails here.
    #[test]
    fn field_kinds_give_units_and_cost_direction() {
        for (path, unit, cheaper) in [
            ("dsp.word_bits", "bits", false),
            ("digital.weight_bits", "bits", false),
            ("dsp.cycle_ns", "ns", true),
            ("host.clock_hz", "Hz", false),
            ("analog.layer_time_s", "s", true),
            ("dsp.cycles_per_mac", "cycles", true),
            // Only the leaf is matched: a field under `cycles` is not
            // recognised by its parent's name.
            ("dsp.cycles.mac_first", "as in the chip file", false),
            ("dsp.float_cycles", "cycles", true),
            ("analog.programming_error_sigma_lsb", "LSB", true),
            ("analog.read_noise_sigma_lsb", "LSB", true),
            ("analog.drift.decay_per_year", "per year", true),
            ("analog.drift.random_sigma_per_year", "per year", true),
            ("dsp.sigmoid.entries", "table entries", false),
            ("dsp.memory.data_words", "words", false),
            ("analog.neuron_gain_sigma", "as in the chip file", true),
            ("dsp.product_shifts[1]", "as in the chip file", false),
            ("dsp.sigmoid.range", "as in the chip file", false),
        ] {
            assert_eq!(field_unit(path), unit, "{path}");
            assert_eq!(larger_is_cheaper(path), cheaper, "{path}");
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
    /// The latency budget: the sampling period less the vision system's
    /// time (s), from the first point that ran.
    pub latency_budget_seconds: Option<f64>,
    /// Whether the largest value is the cheapest (times, cycle counts, noise)
    /// rather than the smallest (bits, entries, clock rates).
    pub larger_is_cheaper: bool,
    /// The cheapest value whose position RMS loss is within the budget and
    /// whose latency meets the deadline, and from which every more expensive
    /// value of the sweep does too.
    pub cheapest_within_budget: Option<f64>,
}

/// How a field's name is matched by a [`FIELD_KINDS`] row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameMatch {
    /// The leaf name ends with this.
    EndsWith(&'static str),
    /// The leaf name contains this.
    Contains(&'static str),
    /// The leaf name is this.
    Is(&'static str),
}

impl NameMatch {
    fn matches(self, leaf: &str) -> bool {
        match self {
            NameMatch::EndsWith(s) => leaf.ends_with(s),
            NameMatch::Contains(s) => leaf.contains(s),
            NameMatch::Is(s) => leaf == s,
        }
    }
}

/// What a chip-file field's name says about it: its unit (the first row
/// whose name matches and that gives one) and whether a larger value is the
/// cheaper setting (any matching row that says so).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldKind {
    /// The name this row matches.
    pub name: NameMatch,
    /// The unit of such a field, if this row gives it.
    pub unit: Option<&'static str>,
    /// Whether a larger value of such a field is cheaper.
    pub larger_is_cheaper: bool,
}

const fn kind(name: NameMatch, unit: Option<&'static str>, larger_is_cheaper: bool) -> FieldKind {
    FieldKind {
        name,
        unit,
        larger_is_cheaper,
    }
}

/// The one table of field-name suffixes: units, and which fields are
/// cheaper when larger (times, cycle counts and error magnitudes: a slower
/// clock or a noisier part is the cheaper one; for everything else - bits,
/// table entries, clock rates, parts - the smaller value is).
pub const FIELD_KINDS: &[FieldKind] = {
    use NameMatch::{Contains, EndsWith, Is};
    &[
        kind(EndsWith("bits"), Some("bits"), false),
        kind(EndsWith("_log2"), Some("bits"), false),
        kind(EndsWith("_ns"), Some("ns"), true),
        kind(EndsWith("_hz"), Some("Hz"), false),
        kind(EndsWith("_s"), Some("s"), true),
        kind(Contains("cycles"), Some("cycles"), true),
        kind(EndsWith("_lsb"), Some("LSB"), false),
        kind(EndsWith("_per_year"), Some("per year"), false),
        kind(Is("entries"), Some("table entries"), false),
        kind(EndsWith("words"), Some("words"), false),
        kind(Contains("sigma"), None, true),
        kind(Contains("noise"), None, true),
        kind(Contains("error"), None, true),
        kind(Contains("decay"), None, true),
    ]
};

/// The leaf of a field path (`dsp.cycles.mac_first` -> `mac_first`,
/// `product_shifts[1]` -> `product_shifts`).
fn leaf(path: &str) -> &str {
    let leaf = path.rsplit('.').next().unwrap_or(path);
    leaf.split('[').next().unwrap_or(leaf)
}

/// Whether a larger value of the field is the cheaper setting, by
/// [`FIELD_KINDS`].
pub fn larger_is_cheaper(path: &str) -> bool {
    let leaf = leaf(path);
    FIELD_KINDS
        .iter()
        .any(|k| k.larger_is_cheaper && k.name.matches(leaf))
}

/// The unit of a chip-file field, by [`FIELD_KINDS`] (`weight_bits` ->
/// bits; "as in the chip file" when no row gives one).
pub fn field_unit(path: &str) -> &'static str {
    let leaf = leaf(path);
    FIELD_KINDS
        .iter()
        .find_map(|k| k.unit.filter(|_| k.name.matches(leaf)))
        .unwrap_or("as in the chip file")
}

/// Runs `base` with the harness configuration `config` (its chip lists are
/// replaced) at every value of `range`.
///
/// Every value is first written into the chip file and validated: a value
/// the chip file refuses (out of its range, a fraction for a whole-number
/// field) is an error before anything runs. A valid value that the model
/// cannot build or run becomes a point with its `error`; if no value runs at
/// all, that is an error too.
pub fn run_sweep(
    base: &crate::hardware::chip_file::LoadedChip,
    range: &SweepRange,
    budget_pct: Option<f64>,
    config: &crate::harness::HarnessConfig,
    progress: impl FnMut(usize) + Send,
) -> Result<Sweep> {
    if let Some(b) = budget_pct
        && !(b.is_finite() && b >= 0.0)
    {
        return Err(Error::option(
            "sweep",
            crate::CommandOption::Budget,
            format!("{b}: an accuracy budget is a percentage >= 0"),
        ));
    }
    let path = resolve_field(&base.chip, &range.name)?;
    let layers = config.network.layers().len();
    // Each value's chip file is built and validated on the pool (a few ms
    // for a dozen values, all before any point runs); the first error in
    // the range's order is the one reported.
    let variants: Vec<Result<ChipFile>> = range
        .values
        .par_iter()
        .map(|&v| with_value(&base.chip, &path, v, range.integers, layers))
        .collect();
    let variants: Vec<ChipFile> = variants.into_iter().collect::<Result<_>>()?;
    // The work budget (crate::work): every point is one harness run of the
    // chip (all its instances) and the f64 reference.
    let base_config = crate::harness::HarnessConfig {
        chips: vec![],
        loaded_chips: vec![],
        include_cubic_references: false,
        ..config.clone()
    };
    super::check_harness_work("sweep", &base_config, &[&base.chip], variants.len() as u64)?;
    // The points are independent runs: they go to the cores a chunk at a
    // time (one point per thread), each chunk collected in order, so the
    // result is the same bits on any thread count and the progress bar still
    // moves.
    let run_point = |value: f64, chip: ChipFile| -> Result<(SweepPoint, Option<f64>)> {
        let cfg = crate::harness::HarnessConfig {
            chips: vec![],
            loaded_chips: vec![crate::hardware::chip_file::LoadedChip::in_memory(
                base.path.clone(),
                chip,
            )],
            include_cubic_references: false,
            ..config.clone()
        };
        let report = crate::harness::run(&cfg)?;
        Ok(
            match (report.implementations.get(1), report.failures.first()) {
                (Some(r), _) => {
                    let t = r.counters.total();
                    (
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
                        },
                        Some(r.budget.period - r.budget.vision_latency),
                    )
                }
                (None, Some(f)) => (failed(value, f.error.clone()), None),
                (None, None) => (failed(value, "no result".into()), None),
            },
        )
    };
    // All the points at once, each point's runs spread over the threads
    // too (the harness's own parallel map): a point waits for no other, so
    // no thread idles at the end of a batch of points while the other
    // finishes its last run. Collected in order: the same bits on any
    // thread count. The progress counts points as they finish.
    let finished = std::sync::Mutex::new((0usize, progress));
    let done: Vec<Result<(SweepPoint, Option<f64>)>> = range
        .values
        .par_iter()
        .zip(variants)
        .with_max_len(1)
        .map(|(&value, chip)| {
            crate::placement::started(crate::placement::Task::SweepPoint);
            let point = run_point(value, chip);
            let mut finished = finished.lock().unwrap_or_else(|e| e.into_inner());
            finished.0 += 1;
            let n = finished.0;
            (finished.1)(n);
            point
        })
        .collect();
    let mut points = Vec::with_capacity(done.len());
    let mut latency_budget_seconds = None;
    for result in done {
        let (point, latency_budget) = result?;
        if latency_budget_seconds.is_none() {
            latency_budget_seconds = latency_budget;
        }
        points.push(point);
    }
    if points.iter().all(|p| p.error.is_some()) {
        return Err(Error::Unsupported(format!(
            "no value of {path} in {}..{} could be run; first: {}",
            range.values[0],
            range.values[range.values.len() - 1],
            points[0].error.as_deref().unwrap_or("")
        )));
    }
    let larger_cheaper = larger_is_cheaper(&path);
    let cheapest_within_budget =
        budget_pct.and_then(|b| cheapest_robust(&points, b, larger_cheaper));
    Ok(Sweep {
        chip: base.chip.name.clone(),
        parameter: path,
        points,
        budget_pct,
        latency_budget_seconds,
        larger_is_cheaper: larger_cheaper,
        cheapest_within_budget,
    })
}

/// The cheapest value that meets both budgets and from which every more
/// expensive value meets them too. A value that meets the accuracy budget
/// by a lucky draw of its rounding errors while the next more expensive one
/// does not (the loss is not monotone one bit at a time) is not a setting to
/// build on: a retrained network draws again.
fn cheapest_robust(points: &[SweepPoint], budget: f64, larger_cheaper: bool) -> Option<f64> {
    let meets = |p: &SweepPoint| p.error.is_none() && p.fits && p.position_rms_pct <= budget;
    // From the most expensive end, walk towards the cheap end while every
    // point meets.
    let mut order: Vec<&SweepPoint> = points.iter().collect();
    order.sort_by(|a, b| a.value.total_cmp(&b.value));
    if !larger_cheaper {
        order.reverse();
    }
    order
        .iter()
        .take_while(|p| meets(p))
        .last()
        .map(|p| p.value)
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
