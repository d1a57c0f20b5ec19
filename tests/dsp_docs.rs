//! `docs/dsp.md` quotes the binary's output (addresses, word counts, cycles,
//! the manifest's `io` block): every such quote is recomputed here from
//! `anticipator vectors` runs, so the page fails this test when it goes
//! stale (issue 29: "docs that quote the binary are checked by it").

use crate::common::{Quote, check_quotes, chip_text, n, quote, run_cli, stderr, temp_dir};
use serde_json::Value;
use std::path::Path;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Runs `vectors` on `chip` (a chip file's text) into a fresh directory.
fn vectors(chip: &str) -> tempfile::TempDir {
    crate::common::run_vectors(chip, &[])
}

/// The first row of `cycles.csv` as (column, value).
fn first_cycles(dir: &Path) -> Vec<(String, u64)> {
    let t = read(dir, "cycles.csv");
    let mut lines = t.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let row: Vec<u64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    head.into_iter().zip(row).collect()
}

fn cycles_of(c: &[(String, u64)], name: &str) -> u64 {
    c.iter().find(|(k, _)| k == name).unwrap().1
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&read(dir, "manifest.json")).unwrap()
}

/// The first operand (hex) of the first `op` after the first stage mark.
fn first_operand(asm: &str, op: &str) -> u32 {
    let body = &asm[asm.find("; --- stage 0").unwrap()..];
    let line = body
        .lines()
        .find(|l| l.split_whitespace().next() == Some(op))
        .unwrap();
    let arg = line.split_whitespace().nth(1).unwrap();
    let hex = arg.split(',').next().unwrap().trim_start_matches("0x");
    u32::from_str_radix(hex, 16).unwrap()
}

/// Every quote of the page, from the binary's runs.
fn quotes_from_the_binary() -> Vec<Quote> {
    let c25 = chip_text("ti-tms320c25.ron");
    let base = vectors(&c25);
    let d = &base.path().join("v");
    let m = manifest(d);
    let io = &m["io"];
    let chip = &m["config"]["chip"]["part"]["Dsp"];
    let entry = io["entry"].as_u64().unwrap();
    let asm = read(d, "program_0.asm");
    // "; anticipator DSP program: 2865 code words, 738 table words in program memory, 448 data words"
    let head: Vec<u64> = asm
        .lines()
        .next()
        .unwrap()
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    let (code, tables, data) = (head[0], head[1], head[2]);
    let table_rows = read(d, "sigmoid_table.csv").lines().count() as u64 - 1;
    let sigmoid = table_rows + 1;
    let weights = tables - sigmoid;
    let vector_words = chip["memory"]["map"]["vector_words"].as_u64().unwrap();
    let data_words = chip["memory"]["data_words"].as_u64().unwrap();
    let program_words = chip["memory"]["program_words"].as_u64().unwrap();
    let code_origin = vector_words + tables;
    let img = read(d, "program.img");
    let p_addr: Vec<u32> = img
        .lines()
        .filter_map(|l| l.strip_prefix("p "))
        .map(|l| u32::from_str_radix(&l[..4], 16).unwrap())
        .collect();
    let d_lines = img.lines().filter(|l| l.starts_with("d ")).count() as u64;
    let low = p_addr.iter().filter(|&&a| a < vector_words as u32).count() as u64;
    let ldpk = asm
        .lines()
        .filter(|l| l.split_whitespace().next() == Some("LDPK"))
        .count();
    let cyc = first_cycles(d);
    let modules = io["outputs"].as_array().unwrap().len() as u64;
    let (in0, out0) = (&io["inputs"][0], &io["outputs"][0]);
    let samples_at = in0["address"].as_u64().unwrap();
    let outputs_at = out0["address"].as_u64().unwrap();
    let temps_at = outputs_at + 2 * modules;
    let units = |k: usize| -> u64 {
        read(d, "formats.csv")
            .lines()
            .nth(k)
            .unwrap()
            .split(',')
            .nth(2)
            .unwrap()
            .parse()
            .unwrap()
    };
    let per =
        |stage: &str, count: u64| (cycles_of(&cyc, stage) as f64 / count as f64).round() as u64;
    let js = |v: &Value| v.to_string();
    let marks: Vec<(u64, u64)> = io["stages"]["marks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["address"].as_u64().unwrap(), m["stage"].as_u64().unwrap()))
        .collect();
    let mark = |k: usize| marks[k];
    let header = read(d, "vectors.h");
    let define = |name: &str| -> String {
        header
            .lines()
            .find_map(|l| l.strip_prefix(&format!("#define {name} ")))
            .unwrap_or_else(|| panic!("vectors.h has no {name}"))
            .to_string()
    };

    // The same part with 400 data words: the table stays in program memory.
    let small = vectors(&c25.replace("data_words: 544", "data_words: 400"));
    let ds = &small.path().join("v");
    let small_entry = manifest(ds)["io"]["entry"].as_u64().unwrap();
    let small_total = cycles_of(&first_cycles(ds), "total");
    // With SUBC: `recip` holds the divisor.
    let subc = vectors(&c25.replace("division: Reciprocal", "division: Subc"));
    let modules_csv = read(&subc.path().join("v"), "modules.csv");
    let velocity: Vec<&str> = modules_csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(
        velocity[2], "1",
        "row 2 of modules.csv is a velocity module"
    );
    let (velocity_divisor, velocity_frac) = (velocity[9].to_string(), velocity[10].to_string());
    // Only a product shift given: the weights are coarsened until the bound holds.
    let shifted = vectors(&c25.replace("product_shift: None", "product_shift: Some([0, 0, 0])"));
    let fw: Vec<String> = read(&shifted.path().join("v"), "formats.csv")
        .lines()
        .skip(1)
        .map(|l| format!("Q{}", l.split(',').nth(4).unwrap()))
        .collect();
    // A list of the wrong length is refused by path.
    let dir = temp_dir();
    let bad = dir.path().join("bad.ron");
    std::fs::write(
        &bad,
        c25.replace("weight_frac_bits: None", "weight_frac_bits: Some([14, 14])"),
    )
    .unwrap();
    let o = run_cli(&[
        "vectors",
        "--chip",
        bad.to_str().unwrap(),
        "--out",
        dir.path().join("v").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let refusal = "dsp.formats.weight_frac_bits: 2 entries for a network of 3 layers";
    assert!(stderr(&o).contains(refusal), "{}", stderr(&o));

    vec![
        quote("\"entry\": ", &[entry.to_string()]),
        quote("\"reset\": ", &[io["reset"].to_string()]),
        quote("\"image\": ", &[js(&io["image"])]),
        quote("\"stop\": ", &[js(&io["stop"])]),
        quote("\"word_order\": ", &[js(&io["word_order"])]),
        quote("\"name\": ", &[js(&in0["name"]), js(&out0["name"])]),
        quote(
            "\"address\": ",
            &[
                samples_at.to_string(),
                outputs_at.to_string(),
                mark(0).0.to_string(),
                mark(1).0.to_string(),
            ],
        ),
        quote(
            "\"stage\": ",
            &[mark(0).1.to_string(), mark(1).1.to_string()],
        ),
        quote(
            "The default C25 has ",
            &[format!(
                "{} marks: the first at `entry` ({}, stage {}), the postcondition's right after the first module's `CALL` ({}, stage {})",
                marks.len(),
                mark(0).0,
                mark(0).1,
                mark(1).0,
                mark(1).1
            )],
        ),
        quote(
            "names an edited mark (`manifest.json: io.stages.marks[2].address: ",
            &[format!(
                "{}, the model computes {}`)",
                mark(2).0 + 1,
                mark(2).0
            )],
        ),
        quote(
            "`#define MODE_OVERFLOW ",
            &[format!("{}`", define("MODE_OVERFLOW"))],
        ),
        quote(
            "`#define MODE_ROUNDING ",
            &[format!("{}`", define("MODE_ROUNDING"))],
        ),
        quote(
            "`#define MODE_DIVISION ",
            &[format!("{}`", define("MODE_DIVISION"))],
        ),
        quote(
            "\"words\": ",
            &[in0["words"].to_string(), out0["words"].to_string()],
        ),
        quote("\"file\": ", &[js(&in0["file"]), js(&out0["file"])]),
        quote("hence ", &[n(cycles_of(&cyc, "total"))]),
        quote(
            "| precondition | 2 989 | ",
            &[format!(
                "{} | {} per module |",
                n(cycles_of(&cyc, "precondition")),
                per("precondition", modules)
            )],
        ),
        quote(
            "| layer 1 (20 units, 3 inputs) | 11 268 | ",
            &[format!(
                "{} | {} per unit |",
                n(cycles_of(&cyc, "layer_1")),
                per("layer_1", modules * units(1))
            )],
        ),
        quote(
            "| layer 2 (20 units, 20 inputs) | 14 930 | ",
            &[format!(
                "{} | {} per unit |",
                n(cycles_of(&cyc, "layer_2")),
                per("layer_2", modules * units(2))
            )],
        ),
        quote(
            "| layer 3 (1 unit, 20 inputs) | 760 | ",
            &[format!(
                "{} | {} per unit |",
                n(cycles_of(&cyc, "layer_3")),
                per("layer_3", modules * units(3))
            )],
        ),
        quote(
            "| postcondition | 335 | ",
            &[format!(
                "{} | {} per module |",
                n(cycles_of(&cyc, "postcondition")),
                per("postcondition", modules)
            )],
        ),
        quote(
            "| total | 30 282 | ",
            &[format!("**{}** |", n(cycles_of(&cyc, "total")))],
        ),
        quote(
            "The C25 program takes ",
            &[format!(
                "{} of the {} data words and {} of the {} program words ({} vectors, {} code, {} tables: {} sigmoid words and {} weights)",
                n(data),
                n(data_words),
                n(vector_words + tables + code),
                n(program_words),
                vector_words,
                n(code),
                n(tables),
                sigmoid,
                weights
            )],
        ),
        quote(
            "The default planar program has ",
            &[format!("{ldpk} `LDPK`s")],
        ),
        quote(
            "in the default C25 image the temporaries start at ",
            &[format!(
                "{temps_at:04X}h, right after the outputs: the ten difference words, then the 16-bit differences at {:04X}h; the first constants follow at {:04X}h",
                first_operand(&asm, "SACL"),
                first_operand(&asm, "MPY")
            )],
        ),
        quote(
            "The default C25: ",
            &[format!(
                "{vector_words} vectors, {sigmoid} table words and {weights} weights, `code_origin` = {code_origin:04X}h ({code_origin}), `entry` = {entry:04X}h ({entry}), {} code words; `program.img` lists {} `p` lines (the {low} vector words and the {} words from {vector_words:04X}h) and {d_lines} `d` lines",
                n(code),
                n(p_addr.len() as u64),
                n(p_addr.len() as u64 - low)
            )],
        ),
        quote(
            "at the first RAM address: ",
            &[format!("{samples_at} = {samples_at:04X}h")],
        ),
        quote(
            "right after the samples: ",
            &[format!("{outputs_at} = {outputs_at:04X}h")],
        ),
        quote(
            "`data_words: 400` is accepted and gives a different, slower program: `entry` ",
            &[format!(
                "{small_entry} and {} cycles per step (against {entry} and {})",
                n(small_total),
                n(cycles_of(&cyc, "total"))
            )],
        ),
        quote(
            "gives `recip` ",
            &[format!(
                "{velocity_divisor} = `round_even({} * 2^{velocity_frac})`",
                m["config"]["period"]
            )],
        ),
        quote(
            "`product_shift: Some([0, 0, 0])` gets ",
            &[format!("{} weights", fw.join(", "))],
        ),
        quote("(another length is refused, `", &[format!("{refusal}`")]),
        quote(
            "the default C25 gives `\"overflow\": ",
            &[format!(
                "{}`, `\"rounding\": {}`, `\"division\": {}`",
                chip["overflow"], chip["rounding"], chip["division"]
            )],
        ),
    ]
}

fn doc() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/dsp.md")).unwrap()
}

#[test]
fn every_number_docs_dsp_md_quotes_from_the_binary_is_what_it_writes() {
    let quotes = quotes_from_the_binary();
    if let Err(e) = check_quotes(&doc(), &quotes) {
        panic!("docs/dsp.md is stale: {e}");
    }
    // The broken case: the stale entry of issue 29, one wrong cycle count,
    // a quote gone missing; each must be caught.
    let page = doc();
    let entry = quotes[0].values[0].clone();
    for broken in [
        page.replace(&format!("\"entry\": {entry}"), "\"entry\": 772"),
        page.replace("**17 340**", "**17 341**"),
        page.replace("The default planar program has", "The planar program has"),
    ] {
        assert_ne!(broken, page, "the broken case edits the page");
        assert!(
            check_quotes(&broken, &quotes).is_err(),
            "a stale page passed"
        );
    }
}

#[test]
fn an_angle_step_of_exactly_180_degrees_is_taken_as_minus_180() {
    use anticipator::predict::window::wrap_degrees;
    assert_eq!(wrap_degrees(180.0), -180.0);
    assert_eq!(wrap_degrees(-180.0), -180.0);
    assert_eq!(wrap_degrees(179.5), 179.5);
    assert_eq!(wrap_degrees(540.0), -180.0);
    let mut w = anticipator::predict::Window::new(anticipator::predict::ObjectKind::Planar);
    for theta in [0.0, 180.0, 0.0] {
        w.push(&[0.0, 0.0, theta]).unwrap();
    }
    // 0, then +180 taken as -180, then +180 again: -360.
    assert_eq!(&w.history(2)[..3], &[-360.0, -180.0, 0.0]);
}
