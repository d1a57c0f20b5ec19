//! The metadata header of every saved report: what was run, from which
//! files (with their SHA-256), by which build, when. Two saved runs can be
//! told apart and a file checked against the one a report used.

use std::path::Path;

use serde::Serialize;

use crate::harness::ChipSet;
pub use crate::io::sha256_hex;
use crate::motion::{NoiseDistribution, Scenario};
use crate::predict::ObjectKind;
use crate::{Error, Result};

/// The git revision the binary was built from (recorded by the build
/// script), or `unknown` when it was built outside a repository.
pub const REVISION: &str = match option_env!("ANTICIPATOR_REVISION") {
    Some(r) => r,
    None => "unknown",
};

/// A file and its SHA-256 (lower-case hex).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FileHash {
    /// The file as given (the built-in model: `built-in default_model.json`).
    pub file: String,
    /// SHA-256 of its bytes.
    pub sha256: String,
}

/// The noise of the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NoiseMeta {
    /// `none`, `uniform` or `gaussian`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Largest noise on positions, % of each scenario's working range
    /// (`0` without noise), in scenario order.
    pub position_pct: Vec<f64>,
    /// Largest noise on orientations, % of range, in scenario order.
    pub orientation_pct: Vec<f64>,
}

/// The metadata block of a saved report (`"metadata"` in its JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metadata {
    /// The tool's version (`Cargo.toml`).
    pub version: String,
    /// Git revision of the build, or `unknown`.
    pub revision: String,
    /// The command line.
    pub command: String,
    /// When the report was made: UTC, ISO 8601.
    pub date: String,
    /// Seed of the noise and of the chip instances.
    pub seed: u64,
    /// Object kind: null when the run has neither an object nor a
    /// scenario (the header then leaves the line out).
    pub object: Option<String>,
    /// Every scenario with its parameters, as a scenario file spells them.
    pub scenarios: Vec<serde_json::Value>,
    /// Noise type and level.
    pub noise: NoiseMeta,
    /// Sampling period (s) when every scenario has the same, else `null`
    /// (each scenario's own is in `scenarios`).
    pub period: Option<f64>,
    /// The vision system's time per sample (s).
    pub vision_latency: f64,
    /// The trained model.
    pub model: FileHash,
    /// Every chip file run, in order.
    pub chips: Vec<FileHash>,
    /// The measured file a `report --input` ran on, from the file itself.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input: Option<InputMeta>,
}

/// The measured file of a run, as read: what the header shows of it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputMeta {
    /// The file, as given.
    pub file: String,
    /// SHA-256 of its bytes (hashed as it was read).
    pub sha256: Option<String>,
    /// What its DOFs describe (`point in space`, `planar`, `spatial`, ...).
    pub object: String,
    /// Its DOFs (`x,y,z`).
    pub dofs: String,
    /// Its period, seconds: the median step.
    pub period: f64,
    /// Rows read.
    pub rows: usize,
    /// Gaps (steps over 1.5 periods).
    pub gaps: usize,
    /// Restarts of every predictor (gaps, irregular steps, dropouts).
    pub restarts: usize,
    /// Dropout rows (an empty or NaN value), skipped.
    pub dropouts: usize,
}

/// The command line with the program as its file name (`anticipator
/// report ...`, not the absolute path of the binary on the machine it ran
/// on); the arguments as typed.
fn program_by_name(command: &str) -> String {
    let (program, args) = command.split_once(' ').unwrap_or((command, ""));
    let name = Path::new(program)
        .file_name()
        .map_or(program.to_string(), |n| n.to_string_lossy().into_owned());
    if args.is_empty() {
        name
    } else {
        format!("{name} {args}")
    }
}

/// What a command knows of its run, for [`Metadata::new`].
#[derive(Clone, Debug, Default)]
pub struct RunFacts<'a> {
    /// The command line.
    pub command: String,
    /// Seed.
    pub seed: u64,
    /// Object kind.
    pub object: Option<ObjectKind>,
    /// The scenarios as run (after a period override).
    pub scenarios: &'a [Scenario],
    /// The noise distribution, if any.
    pub noise: Option<NoiseDistribution>,
    /// Vision latency (s).
    pub vision_latency: f64,
    /// Model file; `None`: the built-in model.
    pub model: Option<&'a Path>,
    /// Chip files with their hashes ([`chip_hashes`]).
    pub chips: &'a [FileHash],
}

/// The file at `path` and the SHA-256 of its bytes, read through the cap
/// of a chip or model file ([`crate::io::read_capped_bytes`]): a file past
/// it (`/dev/zero`, an endless pipe) is refused, not read whole.
pub fn hash_file(path: &Path) -> Result<FileHash> {
    let bytes = crate::io::read_capped_bytes(path, crate::io::MAX_TEXT_FILE, "chip or model file")?;
    Ok(FileHash {
        file: super::path::shown(path),
        sha256: sha256_hex(&bytes),
    })
}

/// Every chip file of `chips` with the SHA-256 of the bytes the run read.
/// A file whose bytes could not be read as text is hashed from the disk as
/// it is (a file not UTF-8 still has a hash) or, when it cannot be read
/// within the cap (a file past it, `/dev/zero`) or at all, says so: it is a
/// failure of the report itself (listed there), not a second one.
pub fn chip_hashes(chips: &ChipSet) -> Vec<FileHash> {
    chips
        .entries
        .iter()
        .map(|e| match &e.sha256 {
            Some(sha256) => FileHash {
                file: super::path::shown(&e.path),
                sha256: sha256.clone(),
            },
            None => hash_file(&e.path).unwrap_or_else(|_| FileHash {
                file: super::path::shown(&e.path),
                sha256: "unreadable".into(),
            }),
        })
        .collect()
}

/// `secs` seconds after 1970-01-01 UTC as `YYYY-MM-DDTHH:MM:SSZ` (the
/// civil-from-days algorithm of H. Hinnant's date library).
pub fn iso8601(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Now, or `SOURCE_DATE_EPOCH` when set (reproducible reports).
pub fn now() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        });
    iso8601(secs)
}

impl Metadata {
    /// This metadata for a run on the measured file `input`: its object,
    /// period and hash come from the file, not from scenarios.
    pub fn with_input(mut self, input: &crate::harness::measured::InputSummary) -> Metadata {
        self.object = Some(input.object.to_string());
        self.period = Some(input.period);
        self.input = Some(InputMeta {
            file: input.file.clone(),
            sha256: input.sha256.clone(),
            object: input.object.to_string(),
            dofs: input.dofs.clone(),
            period: input.period,
            rows: input.samples,
            gaps: input.gaps,
            restarts: input.restarts,
            dropouts: input.dropouts,
        });
        self
    }

    /// The metadata of a run: hashes the model; the chip files come hashed
    /// as the run read them.
    pub fn new(facts: &RunFacts) -> Result<Metadata> {
        let model = match facts.model {
            Some(p) => hash_file(p)?,
            None => FileHash {
                file: "built-in default_model.json".into(),
                sha256: sha256_hex(crate::net::DEFAULT_MODEL_JSON.as_bytes()),
            },
        };
        let chips = facts.chips.to_vec();
        let scenarios = facts
            .scenarios
            .iter()
            .map(|s| serde_json::to_value(s).map_err(|e| Error::Unsupported(e.to_string())))
            .collect::<Result<Vec<_>>>()?;
        let level = |f: fn(&Scenario) -> f64| {
            facts
                .scenarios
                .iter()
                .map(|s| if facts.noise.is_some() { f(s) } else { 0.0 })
                .collect()
        };
        let period = facts.scenarios.first().map(|s| s.period).filter(|p| {
            facts
                .scenarios
                .iter()
                .all(|s| (s.period - p).abs() <= 1e-12 * p)
        });
        Ok(Metadata {
            version: env!("CARGO_PKG_VERSION").into(),
            revision: REVISION.into(),
            command: program_by_name(&facts.command),
            date: now(),
            seed: facts.seed,
            object: facts
                .object
                .or(facts.scenarios.first().map(|s| s.object))
                .map(|o| o.name().into()),
            scenarios,
            noise: NoiseMeta {
                kind: facts.noise.map_or("none".into(), |n| n.name().into()),
                position_pct: level(|s| s.noise.position_pct),
                orientation_pct: level(|s| s.noise.orientation_pct),
            },
            period,
            vision_latency: facts.vision_latency,
            model,
            chips,
            input: None,
        })
    }

    /// The header lines of a page, `(key, value)`: what was run, short;
    /// the files read and the scenarios' descriptions are [`Self::files`].
    pub fn header(&self) -> Vec<(String, String)> {
        let names: Vec<&str> = self
            .scenarios
            .iter()
            .map(|s| s["name"].as_str().unwrap_or("?"))
            .collect();
        let noise = if self.noise.kind == "none" {
            "none (clean measurements)".to_string()
        } else {
            let levels: Vec<String> = self
                .noise
                .position_pct
                .iter()
                .zip(&self.noise.orientation_pct)
                .zip(&self.scenarios)
                .map(|((p, o), s)| {
                    format!(
                        "{}: {p} % position, {o} % orientation",
                        s["name"].as_str().unwrap_or("?")
                    )
                })
                .collect();
            format!(
                "{}, largest value in % of the working range ({})",
                self.noise.kind,
                levels.join("; ")
            )
        };
        let mut lines = vec![
            (
                "tool".to_string(),
                format!("anticipator {} (revision {})", self.version, self.revision),
            ),
            ("command".into(), self.command.clone()),
            ("date".into(), self.date.clone()),
            ("seed".into(), self.seed.to_string()),
        ];
        if let Some(o) = &self.object {
            lines.push(("object".into(), o.clone()));
        }
        match &self.input {
            Some(i) => lines.push((
                "input".into(),
                format!(
                    "{} (SHA-256 {}; DOFs {}; {} rows, {} gaps, {} dropouts, {} restarts)",
                    i.file,
                    i.sha256.as_deref().unwrap_or("not hashed"),
                    i.dofs,
                    i.rows,
                    i.gaps,
                    i.dropouts,
                    i.restarts
                ),
            )),
            None if !names.is_empty() => lines.push(("scenarios".into(), names.join(", "))),
            None => {}
        }
        lines.push(("noise".into(), noise));
        let period = match (&self.input, self.period) {
            (Some(_), Some(p)) => Some(format!(
                "{}, the file's median step",
                super::number::seconds(p, 5)
            )),
            (_, Some(p)) => Some(super::number::seconds(p, 5)),
            // Scenarios of different periods; with none, there is no period.
            (_, None) => (!names.is_empty()).then(|| "each scenario's own".into()),
        };
        if let Some(p) = period {
            lines.push(("period".into(), p));
        }
        lines.extend([
            (
                "vision latency".into(),
                super::number::seconds(self.vision_latency, 5),
            ),
            (
                "files".into(),
                format!(
                    "the model and {} chip file(s), with their SHA-256 under Files read",
                    self.chips.len()
                ),
            ),
        ]);
        lines
    }

    /// The header's long entries as the page's last section, "Files read":
    /// each scenario with its parameters, the model and every chip file
    /// with its SHA-256 (after the page's front, folded in HTML).
    pub fn files_section(&self) -> super::page::Block {
        super::page::Block::Section {
            title: "Files read".into(),
            blocks: vec![super::page::Block::List(
                self.files()
                    .into_iter()
                    .map(|(k, v)| format!("{k}: {v}"))
                    .collect(),
            )],
        }
    }

    /// The header's long entries, `(key, value)`.
    fn files(&self) -> Vec<(String, String)> {
        let mut h: Vec<(String, String)> = self
            .scenarios
            .iter()
            .map(|s| {
                (
                    "scenario".to_string(),
                    format!(
                        "{} ({} samples at {} s, {})",
                        s["name"].as_str().unwrap_or("?"),
                        s["samples"],
                        s["period"],
                        s["description"].as_str().unwrap_or("")
                    ),
                )
            })
            .collect();
        h.push((
            "model".into(),
            format!("{} (SHA-256 {})", self.model.file, self.model.sha256),
        ));
        for c in &self.chips {
            h.push((
                "chip file".into(),
                format!("{} (SHA-256 {})", c.file, c.sha256),
            ));
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(m: &Metadata) -> Vec<String> {
        m.header().into_iter().map(|(k, _)| k).collect()
    }

    /// A run with neither an object nor a scenario says nothing of them:
    /// no `object: -`, no empty scenario list, no "each scenario's own"
    /// period; its JSON's object is null. The broken case, a run with a
    /// scenario, must have all three lines.
    #[test]
    fn a_run_without_object_or_scenario_leaves_their_lines_out() {
        let none = Metadata::new(&RunFacts {
            command: "anticipator analog enob".into(),
            ..RunFacts::default()
        })
        .unwrap();
        let k = keys(&none);
        for absent in ["object", "scenarios", "period"] {
            assert!(!k.iter().any(|x| x == absent), "{absent} in {k:?}");
        }
        let blank = none
            .header()
            .into_iter()
            .find(|(_, v)| v == "-" || v.is_empty());
        assert_eq!(blank, None);
        let json = serde_json::to_value(&none).unwrap();
        assert!(json["object"].is_null(), "{json}");

        let scenario = [Scenario::builtin("packaging").unwrap()];
        let some = Metadata::new(&RunFacts {
            scenarios: &scenario,
            ..RunFacts::default()
        })
        .unwrap();
        let k = keys(&some);
        for present in ["object", "scenarios", "period"] {
            assert!(k.iter().any(|x| x == present), "{present} not in {k:?}");
        }
        assert_eq!(serde_json::to_value(&some).unwrap()["object"], "planar");
    }
}
