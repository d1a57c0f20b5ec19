//! Issue 29, "a spec one can implement from": what a firmware engineer
//! needs beyond the tables is in the vectors directory itself. The modes
//! (overflow, rounding, division, and each kind's others) are `#define`s of
//! `vectors.h` as well as the manifest's chip, for every kind with modes;
//! the DSP image's manifest splits a step's cycles by stage
//! (`io.stages.marks`), checked here by running `program.img` on the
//! instruction-level core with those marks and comparing with `cycles.csv`
//! (computed from the compiled program, not from the manifest).

use std::path::Path;

use anticipator::hardware::chip_file::{ChipFile, Part};
use anticipator::hardware::dsp::DspSpec;
use anticipator::hardware::dsp::core::CycleTable;
use anticipator::hardware::dsp::image::Image;
use serde_json::Value;

use crate::common::{chip_text, run_cli, stderr, temp_dir};

/// Runs `vectors` on the chip file text `chip`; the directory holding `v/`.
fn vectors(chip: &str, samples: &str) -> tempfile::TempDir {
    crate::common::run_vectors(chip, &["--samples", samples])
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&read(dir, "manifest.json")).unwrap()
}

/// The value of `#define name VALUE` in a header, if there is one.
fn define<'h>(header: &'h str, name: &str) -> Option<&'h str> {
    header.lines().find_map(|l| {
        let mut f = l.split_whitespace();
        (f.next() == Some("#define") && f.next() == Some(name))
            .then(|| f.next())
            .flatten()
    })
}

/// `RoundHalfUp` as the header spells it: `ROUND_HALF_UP`.
fn c_name(v: &str) -> String {
    let mut out = String::new();
    let mut prev_lower = false;
    for c in v.chars() {
        if prev_lower && (c.is_ascii_uppercase() || c.is_ascii_digit()) {
            out.push('_');
        }
        prev_lower = c.is_ascii_lowercase();
        out.push(c.to_ascii_uppercase());
    }
    out
}

/// Every mode `(field, path in the part's config)` of the header against
/// the manifest's chip: `MODE_<FIELD>` names `MODE_<FIELD>_<VALUE>` and
/// that one is defined. The first disagreement as an error.
fn modes_agree(header: &str, part: &Value, modes: Modes) -> Result<(), String> {
    for (field, path) in modes {
        let mut v = part;
        for k in *path {
            v = &v[*k];
        }
        let value = v
            .as_str()
            .ok_or(format!("{path:?} is not in the manifest"))?;
        let base = format!("MODE_{}", field.to_uppercase());
        let want = format!("{base}_{}", c_name(value));
        match define(header, &base) {
            Some(got) if got == want => {}
            got => return Err(format!("{base} is {got:?}, the manifest says {want}")),
        }
        if define(header, &want).is_none() {
            return Err(format!("{want} is not defined"));
        }
    }
    Ok(())
}

/// The modes of a kind: `(field, its path in the part's config)`.
type Modes = &'static [(&'static str, &'static [&'static str])];

/// The stage marks to load image `k` (whose io block is given) with.
type MarksOf<'a> = &'a dyn Fn(usize, &Value) -> Vec<(u16, u8)>;

const DSP_MODES: Modes = &[
    ("overflow", &["overflow"]),
    ("rounding", &["rounding"]),
    ("division", &["division"]),
];

#[test]
fn every_kind_with_modes_writes_them_into_vectors_h_as_the_manifest_has_them() {
    let c25 = chip_text("ti-tms320c25.ron");
    let other = c25
        .replace("overflow: Saturate", "overflow: Wrap")
        .replace("rounding: RoundHalfUp", "rounding: Truncate")
        .replace("division: Reciprocal", "division: Subc");
    assert_ne!(other, c25);
    let kinds: Vec<(String, &str, Modes)> = vec![
        (c25, "Dsp", DSP_MODES),
        (other, "Dsp", DSP_MODES),
        (
            chip_text("ns-cnu3232s.ron"),
            "DigitalNeuralUnit",
            &[
                ("overflow", &["overflow"]),
                ("rounding", &["rounding"]),
                ("accumulation", &["timing", "accumulation"]),
            ],
        ),
        (
            chip_text("arm-cortex-m4-stm32f407.ron"),
            "Mcu",
            &[
                ("conditioning", &["conditioning"]),
                ("weights", &["memory", "weights"]),
                ("core", &["core"]),
            ],
        ),
        (
            chip_text("arm-cortex-m7-stm32h743.ron"),
            "Mcu",
            &[
                ("conditioning", &["conditioning"]),
                ("weights", &["memory", "weights"]),
                ("core", &["core"]),
            ],
        ),
    ];
    for (chip, kind, modes) in kinds {
        let dir = vectors(&chip, "8");
        let d = dir.path().join("v");
        let header = read(&d, "vectors.h");
        let m = manifest(&d);
        let part = &m["config"]["chip"]["part"][kind];
        modes_agree(&header, part, modes).unwrap_or_else(|e| panic!("{kind}: {e}"));
        if kind == "Dsp" {
            // Under SUBC `recip` holds the divisor, and the header says so.
            let subc = part["division"] == "Subc";
            assert_eq!(
                define(&header, "MODULES_RECIP_IS_DIVISOR"),
                Some(if subc { "1" } else { "0" })
            );
            assert_eq!(
                define(&header, "SAMPLE_FRAC_BITS").unwrap(),
                part["formats"]["sample_frac_bits"].to_string()
            );
            assert_eq!(
                define(&header, "IMAGE_ENTRY").unwrap(),
                m["io"]["entry"].to_string()
            );
        }
        if kind == "DigitalNeuralUnit" {
            for (name, field) in [
                ("ACCUMULATOR_BITS", &part["accumulator_bits"]),
                ("INPUT_BITS", &part["input_bits"]),
                ("WEIGHT_BITS", &part["weight_bits"]),
                ("BIAS_BITS", &part["bias_bits"]),
                ("ACTIVATION_INDEX_BITS", &part["activation"]["index_bits"]),
                ("ACTIVATION_OUTPUT_BITS", &part["activation"]["output_bits"]),
                ("ACTIVATION_SPAN_LOG2", &part["activation"]["span_log2"]),
            ] {
                assert_eq!(define(&header, name).unwrap(), field.to_string(), "{name}");
            }
        }
        // The broken case: the header's mode flipped is caught by the
        // comparison and by `verify`, which names the header and the line.
        let (field, _) = modes[0];
        let base = format!("MODE_{}", field.to_uppercase());
        let now = define(&header, &base).unwrap().to_string();
        let variant = header
            .lines()
            .filter_map(|l| l.strip_prefix(&format!("#define {base}_")))
            .map(|l| format!("{base}_{}", l.split_whitespace().next().unwrap()))
            .find(|v| *v != now)
            .unwrap();
        let edited = header.replace(
            &format!("#define {base} {now}"),
            &format!("#define {base} {variant}"),
        );
        assert_ne!(edited, header);
        assert!(modes_agree(&edited, part, modes).is_err(), "{kind}");
        std::fs::write(d.join("vectors.h"), &edited).unwrap();
        let o = run_cli(&["verify", d.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1), "{kind}");
        let e = stderr(&o);
        assert!(
            e.contains("vectors.h") && e.contains(&variant),
            "{kind}: {e}"
        );
    }
}

/// A CSV file: its columns and rows.
fn csv(dir: &Path, name: &str) -> (Vec<String>, Vec<Vec<i64>>) {
    crate::common::read_vectors_csv(&dir.join(name))
}

/// The io blocks of a manifest (one object with one DSP, a list with several).
fn io_blocks(m: &Value) -> Vec<Value> {
    match &m["io"] {
        Value::Array(a) => a.clone(),
        o => vec![o.clone()],
    }
}

/// The marks of an io block as `(address, stage)`.
fn marks(io: &Value) -> Vec<(u16, u8)> {
    io["stages"]["marks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| {
            (
                k["address"].as_u64().unwrap() as u16,
                k["stage"].as_u64().unwrap() as u8,
            )
        })
        .collect()
}

/// Per step, the cycles of each stage of the busiest image, from running
/// each image of `dir` on the core with `marks_of(image index)` as its
/// stage marks and the words of `image_inputs.csv` written as the io block
/// says (the last busiest on a tie, as the emulator takes it).
fn split_by_running_the_images(
    dir: &Path,
    spec_cycles: CycleTable,
    marks_of: MarksOf,
) -> anticipator::Result<Vec<Vec<u64>>> {
    let m = manifest(dir);
    let blocks = io_blocks(&m);
    let (cols, rows) = csv(dir, "image_inputs.csv");
    let mut per_image = Vec::new();
    for (k, io) in blocks.iter().enumerate() {
        let image = Image::parse(&read(dir, io["image"].as_str().unwrap()), "img")?;
        let entry = io["entry"].as_u64().unwrap() as u16;
        let mut core = image.load_marked(entry, spec_cycles, &marks_of(k, io))?;
        core.reset()?;
        let stages = io["stages"]["columns"].as_array().unwrap().len();
        let inputs: Vec<(u16, Vec<usize>)> = io["inputs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| {
                let at = e["address"].as_u64().unwrap() as u16;
                let pick = e["columns"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|c| cols.iter().position(|k| k == c.as_str().unwrap()).unwrap())
                    .collect();
                (at, pick)
            })
            .collect();
        let mut steps = Vec::new();
        for row in &rows {
            let writes: Vec<(u16, Vec<u16>)> = inputs
                .iter()
                .map(|(a, pick)| (*a, pick.iter().map(|&c| row[c] as u16).collect()))
                .collect();
            core.step(&writes)?;
            steps.push(core.core.cycles[..stages].to_vec());
        }
        per_image.push(steps);
    }
    Ok((0..rows.len())
        .map(|s| {
            let mut best: Option<&Vec<u64>> = None;
            for img in &per_image {
                let t: u64 = img[s].iter().sum();
                if best.is_none_or(|b| t >= b.iter().sum::<u64>()) {
                    best = Some(&img[s]);
                }
            }
            best.unwrap().clone()
        })
        .collect())
}

/// The split against `cycles.csv`: the first step and stage that differ.
fn split_agrees(dir: &Path, split: &[Vec<u64>]) -> Result<(), String> {
    let m = manifest(dir);
    let columns: Vec<String> = io_blocks(&m)[0]["stages"]["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let (cols, rows) = csv(dir, "cycles.csv");
    if rows.len() != split.len() {
        return Err(format!(
            "{} steps, cycles.csv has {}",
            split.len(),
            rows.len()
        ));
    }
    let total = cols.iter().position(|c| c == "total").unwrap();
    for (row, got) in rows.iter().zip(split) {
        for (s, name) in columns.iter().enumerate() {
            let c = cols.iter().position(|k| k == name).ok_or(name.clone())?;
            if row[c] as u64 != got[s] {
                return Err(format!(
                    "step {}: {name} {} in cycles.csv, {} from the image",
                    row[0], row[c], got[s]
                ));
            }
        }
        if row[total] as u64 != got.iter().sum::<u64>() {
            return Err(format!("step {}: total", row[0]));
        }
    }
    Ok(())
}

fn cycle_table(chip: &str) -> CycleTable {
    let dir = temp_dir();
    let path = dir.path().join("chip.ron");
    std::fs::write(&path, chip).unwrap();
    let Part::Dsp(DspSpec::Fixed(spec)) = ChipFile::load(&path).unwrap().chip.part else {
        panic!("not a fixed-point DSP")
    };
    CycleTable::from_spec(&spec.cycles)
}

#[test]
fn the_manifests_stage_marks_split_the_images_cycles_as_cycles_csv_does() {
    let c25 = chip_text("ti-tms320c25.ron");
    let three = c25.replace("parts: Exactly(1)", "parts: Exactly(3)");
    assert_ne!(three, c25);
    let c50 = chip_text("ti-tms320c50.ron");
    for (name, chip) in [("C25", &c25), ("C25 x3", &three), ("C50", &c50)] {
        let dir = vectors(chip, "16");
        let d = dir.path().join("v");
        let costs = cycle_table(chip);
        let m = manifest(&d);
        let blocks = io_blocks(&m);
        assert_eq!(blocks.len(), if name == "C25 x3" { 3 } else { 1 }, "{name}");
        for io in &blocks {
            // The marks start the step (stage 0 at the entry) and name
            // every stage.
            let mk = marks(io);
            assert_eq!(mk[0], (io["entry"].as_u64().unwrap() as u16, 0), "{name}");
            let stages = io["stages"]["columns"].as_array().unwrap().len();
            assert!(
                (0..stages as u8).all(|s| mk.iter().any(|m| m.1 == s)),
                "{name}"
            );
        }
        let split = split_by_running_the_images(&d, costs, &|_, io| marks(io)).unwrap();
        split_agrees(&d, &split).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Some stage has cycles in every step: the split is not all zeros.
        assert!(
            split
                .iter()
                .all(|s| s.iter().filter(|&&c| c > 0).count() >= 3)
        );

        // Broken: a mark one instruction late moves cycles between stages.
        let late = split_by_running_the_images(&d, costs, &|_, io| {
            let mut mk = marks(io);
            let image = Image::parse(&read(&d, io["image"].as_str().unwrap()), "img").unwrap();
            let entry = io["entry"].as_u64().unwrap() as u16;
            let loaded = image.load(entry, costs).unwrap();
            let k = loaded.addresses.iter().position(|&a| a == mk[1].0).unwrap();
            mk[1].0 = loaded.addresses[k + 1];
            mk
        })
        .unwrap();
        assert!(
            split_agrees(&d, &late).is_err(),
            "{name}: a late mark passed"
        );
        // Broken: a mark that is not where an instruction starts is refused.
        let e = split_by_running_the_images(&d, costs, &|_, _| vec![(0x0001, 0)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("p 0001"), "{e}");
    }
}

#[test]
fn verify_names_an_edited_stage_mark_of_the_manifest() {
    let dir = vectors(&chip_text("ti-tms320c25.ron"), "8");
    let d = dir.path().join("v");
    let text = read(&d, "manifest.json");
    let mut m: Value = serde_json::from_str(&text).unwrap();
    let a = m["io"]["stages"]["marks"][2]["address"].as_u64().unwrap();
    m["io"]["stages"]["marks"][2]["address"] = serde_json::json!(a + 1);
    std::fs::write(
        d.join("manifest.json"),
        serde_json::to_string_pretty(&m).unwrap(),
    )
    .unwrap();
    let o = run_cli(&["verify", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("io.stages.marks[2].address")
            && e.contains(&format!("{}, the model computes {a}", a + 1)),
        "{e}"
    );
    std::fs::write(d.join("manifest.json"), text).unwrap();
    let o = run_cli(&["verify", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}
