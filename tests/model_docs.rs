//! The model docs that quote the binary's output (`docs/float-dsp.md`,
//! `docs/cnu.md`, `docs/mcu.md`; `docs/dsp.md` is tests/dsp_docs.rs): each
//! quoted latency, cycle count, unit count and loss is recomputed here from
//! `anticipator report --format json` (and `vectors`) runs, so a page fails
//! this test when it goes stale (issue 29).

use serde_json::Value;

use crate::common::{check_page, chip_text, commas, quote, run_cli, stderr, stdout, temp_dir};

/// `report --no-cubic --format json` over `chips` (paths or chip texts
/// written to a temporary file), with `extra` arguments.
pub(crate) fn report(chips: &[&str], extra: &[&str]) -> Value {
    let dir = temp_dir();
    let mut args = vec!["report".to_string(), "--chips".to_string()];
    for (k, c) in chips.iter().enumerate() {
        if c.starts_with("chips/") {
            args.push(c.to_string());
        } else {
            let p = dir.path().join(format!("chip{k}.ron"));
            std::fs::write(&p, c).unwrap();
            args.push(p.to_str().unwrap().to_string());
        }
    }
    args.extend(["--no-cubic", "--format", "json"].map(String::from));
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run_cli(&args);
    assert!(o.status.success(), "report: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// The implementation row of `report` named `name` (a prefix).
pub(crate) fn row<'r>(r: &'r Value, name: &str) -> &'r Value {
    r["implementations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["name"].as_str().unwrap().starts_with(name))
        .unwrap_or_else(|| panic!("no row {name}"))
}

pub(crate) fn cycles(im: &Value) -> u64 {
    im["latency"]["cycles"].as_f64().unwrap().round() as u64
}

pub(crate) fn seconds(im: &Value) -> f64 {
    im["latency"]["seconds"].as_f64().unwrap()
}

pub(crate) fn stage(im: &Value, name: &str, what: &str) -> f64 {
    im["latency"]["stages"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("no stage {name}"))[what]
        .as_f64()
        .unwrap()
}

fn stage_cycles(im: &Value, name: &str) -> u64 {
    stage(im, name, "cycles").round() as u64
}

pub(crate) fn loss(im: &Value, q: &str, what: &str) -> f64 {
    im["accuracy_loss"][q][what].as_f64().unwrap()
}

/// The numbers after `after` in the row's notes, note by note.
fn note_numbers(im: &Value, after: &str) -> Vec<f64> {
    im["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| {
            let n = n.as_str().unwrap();
            let rest = &n[n.find(after)? + after.len()..];
            let num: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            num.parse().ok()
        })
        .collect()
}

/// The first number after `after` in one of the row's notes.
fn note_number(im: &Value, after: &str) -> f64 {
    *note_numbers(im, after)
        .first()
        .unwrap_or_else(|| panic!("no note with {after:?}: {}", im["notes"]))
}

/// `text` without its `float_cycles.sigmoid_table` block: the exact sigmoid.
fn without_table(text: &str) -> String {
    let start = text.find("            sigmoid_table: Some((").unwrap();
    let end = text[start..].find("            )),\n").unwrap() + start + 16;
    format!("{}{}", &text[..start], &text[end..])
}

#[test]
fn the_numbers_docs_float_dsp_md_quotes_are_what_the_binary_reports() {
    let r = report(
        &[
            "chips/ti-tms320c30.ron",
            "chips/ti-tms320c40.ron",
            "chips/motorola-dsp96002.ron",
        ],
        &[],
    );
    let mut quotes = Vec::new();
    for name in ["TI TMS320C30", "TI TMS320C40", "Motorola DSP96002"] {
        let im = row(&r, name);
        let (c, s) = (cycles(im), seconds(im));
        quotes.push(quote(
            &format!("| {name} | "),
            &[format!(
                "{:.2} us ({} cycles x {} ns) | {} | {:.2e} |",
                s * 1e6,
                commas(c),
                (s / c as f64 * 1e9).round(),
                (1.0 / s).round(),
                loss(im, "position", "rms_pct")
            )],
        ));
    }
    let c30 = row(&r, "TI TMS320C30");
    let split: Vec<String> = ["layer 1", "layer 2", "layer 3", "postcondition"]
        .iter()
        .map(|s| format!("{s} {}", commas(stage_cycles(c30, s))))
        .collect();
    quotes.push(quote(
        "Per planar step and stage with the table: precondition ",
        &[format!(
            "{}, {} cycles",
            commas(stage_cycles(c30, "precondition")),
            split.join(", ")
        )],
    ));
    // The exact sigmoid's cycles: each file without its table.
    let exact = report(
        &[
            &without_table(&chip_text("ti-tms320c30.ron")),
            &without_table(&chip_text("ti-tms320c40.ron")),
        ],
        &[],
    );
    for (label, name) in [
        ("C30 (sigmoid 40", "TI TMS320C30"),
        ("C40 (sigmoid 25", "TI TMS320C40"),
    ] {
        quotes.push(quote(
            &format!("| exact, {label} cycles) | a few f32 ulps | 3.46e-6 % | "),
            &[format!("{} |", commas(cycles(row(&exact, name))))],
        ));
    }
    quotes.push(quote(
        "| 1.00e-5 % | ",
        &[format!("{} |", commas(cycles(c30)))],
    ));
    check_page(
        "float-dsp.md",
        &quotes,
        &[
            ("766.44 us", "766.45 us"),
            ("| 21,999 |", "| 21,998 |"),
            ("postcondition 57 cycles", "postcondition 58 cycles"),
        ],
    );
}

#[test]
fn the_numbers_docs_cnu_md_quotes_are_what_the_binary_reports() {
    let cnu = "chips/ns-cnu3232s.ron";
    let planar = report(&[cnu], &[]);
    let spatial = report(&[cnu], &["--object", "spatial"]);
    let (p, s) = (row(&planar, "Neural"), row(&spatial, "Neural"));
    let c = |im: &Value, st: &str| stage_cycles(im, st);
    let us = |im: &Value, st: &str| stage(im, st, "seconds") * 1e6;
    let buses = |im: &Value| {
        ["bus 1", "bus 2", "bus 3", "bus out"]
            .map(|b| c(im, b).to_string())
            .join(", ")
    };
    let layers = |im: &Value| {
        ["layer 1", "layer 2", "layer 3"]
            .map(|l| c(im, l).to_string())
            .join(", ")
    };
    let array = |im: &Value| -> u64 {
        [
            "bus 1", "layer 1", "bus 2", "layer 2", "bus 3", "layer 3", "bus out",
        ]
        .iter()
        .map(|st| c(im, st))
        .sum()
    };
    let clock = c(p, "layer 1") as f64 / us(p, "layer 1"); // cycles per us
    // "layer 1 (9 x 3-20 per module): 6 units in ...": the count after "): ".
    let layer_units = |im: &Value, layer: usize| -> u64 {
        let notes = im["notes"].as_array().unwrap();
        let n = notes
            .iter()
            .map(|n| n.as_str().unwrap())
            .find(|n| n.starts_with(&format!("layer {layer} (")))
            .unwrap();
        let rest = &n[n.find("): ").unwrap() + 3..];
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    let l3_transfers = c(p, "layer 3") - 2 * c(p, "layer 1");
    let formats = {
        let dir = temp_dir();
        let out = dir.path().join("v");
        let o = run_cli(&[
            "vectors",
            "--chip",
            cnu,
            "--samples",
            "6",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(out.join("formats.csv")).unwrap()
    };
    // The worst-case sums from the notes, their widths from formats.csv.
    let sums = note_numbers(p, "worst-case sum ");
    let worst: Vec<String> = formats
        .lines()
        .skip(1)
        .zip(&sums)
        .enumerate()
        .map(|(k, (l, sum))| {
            let bits = l.split(',').nth(6).unwrap();
            format!("layer {} {} ({bits} bits)", k + 1, commas(*sum as u64))
        })
        .collect();
    assert_eq!(worst.len(), 3);
    let quotes = vec![
        quote(
            "| buses (in, 2, 3, out), clocks | ",
            &[format!("{} | {} |", buses(p), buses(s))],
        ),
        quote(
            "| layers, clocks | ",
            &[format!(
                "{} (2 x {} + 3 x {}) | {} |",
                layers(p),
                c(p, "layer 1"),
                l3_transfers / 3,
                layers(s)
            )],
        ),
        quote(
            "| array latency | ",
            &[format!(
                "{} clocks = **{:.1} us** | {} clocks = **{:.1} us** |",
                commas(array(p)),
                array(p) as f64 / clock,
                commas(array(s)),
                array(s) as f64 / clock
            )],
        ),
        quote(
            "| full-pipeline throughput | **",
            &[format!(
                "{} steps/s** (units) | **{} steps/s**",
                commas(note_number(p, "full pipeline ") as u64),
                commas(note_number(s, "full pipeline ") as u64)
            )],
        ),
        quote(
            "| host (486DX-33) pre + post | ",
            &[format!(
                "{:.1} + {:.1} us | {:.1} + {:.1} us |",
                us(p, "precondition"),
                us(p, "postcondition"),
                us(s, "precondition"),
                us(s, "postcondition")
            )],
        ),
        quote(
            "| whole step (sequential) | ",
            &[format!(
                "{:.1} us | {:.1} us |",
                seconds(p) * 1e6,
                seconds(s) * 1e6
            )],
        ),
        quote(
            "| planar, 9 modules | ",
            &[format!("{} units (", layer_units(p, 1))],
        ),
        quote(
            "6 (3 chains of 2, 3 modules each) | **",
            &[format!("{}** |", p["parts"])],
        ),
        quote(
            "| spatial, 18 modules | ",
            &[format!(
                "{} | {} | {} (6 chains of 2) | **{}** |",
                layer_units(s, 1),
                layer_units(s, 2),
                layer_units(s, 3),
                s["parts"]
            )],
        ),
        quote(
            "with the default model: layer 1 ",
            &[format!(
                "{}, all within {} bits",
                &worst.join(", ")["layer 1 ".len()..],
                note_number(p, " bits of ")
            )],
        ),
        quote(
            "Shipped file: RMS ",
            &[format!(
                "{:.4}, max {:.4} in normalised units",
                note_number(p, "training inputs: rms "),
                note_number(p, ", max ")
            )],
        ),
        quote(
            "**One unit**: 25 MHz / (32 x 8) = **",
            &[format!(
                "{} patterns/s**",
                commas(note_number(p, "one unit rated ") as u64)
            )],
        ),
    ];
    check_page(
        "cnu.md",
        &quotes,
        &[
            ("**57.2 us**", "**57.3 us**"),
            ("| 129.2 us |", "| 129.0 us |"),
            ("layer 2 110,937 (18 bits)", "layer 2 110,938 (18 bits)"),
        ],
    );
}

#[test]
fn the_numbers_docs_mcu_md_quotes_are_what_the_binary_reports() {
    let r = report(
        &[
            "chips/arm-cortex-m4-stm32f407.ron",
            "chips/arm-cortex-m7-stm32h743.ron",
            "chips/ti-tms320c25.ron",
            "chips/ns-cnu3232s.ron",
        ],
        &[],
    );
    let f407 = row(&r, "ST STM32F407");
    let h743 = row(&r, "ST STM32H743");
    let (c25, cnu) = (row(&r, "TI TMS320C25"), row(&r, "Neural"));
    let reference = row(&r, "float reference");
    let ms = |im: &Value| seconds(im) * 1e3;
    let truth = |im: &Value| {
        im["error_vs_truth"]["position"]["rms_pct"]
            .as_f64()
            .unwrap()
    };
    let quotes = vec![
        quote(
            "the F407 file gives ",
            &[format!(
                "{} cycles a step, {:.3} ms at 168 MHz",
                commas(cycles(f407)),
                ms(f407)
            )],
        ),
        quote(
            "The H743 file gives ",
            &[format!("{:.1} us", seconds(h743) * 1e6)],
        ),
        quote(
            "one F407 at ",
            &[format!(
                "{:.2} ms a step or one H743 at {:.2} ms, against {:.2} ms for the C25 and {:.2} ms for {} CNU3232S units",
                ms(f407),
                ms(h743),
                ms(c25),
                ms(cnu),
                cnu["parts"]
            )],
        ),
        quote(
            "| `report` default set (packaging, modulated-circle, circle) | ",
            &[format!(
                "{:.4} | {:.3} | {:.2e} | {:.4} ({:.4}) |",
                loss(f407, "position", "rms_pct"),
                loss(f407, "position", "max_pct"),
                loss(f407, "velocity", "rms_pct"),
                truth(f407),
                truth(reference)
            )],
        ),
    ];
    check_page(
        "mcu.md",
        &quotes,
        &[
            ("168,183 cycles", "168,184 cycles"),
            ("0.18 ms, against", "0.19 ms, against"),
        ],
    );
}
